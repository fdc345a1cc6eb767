#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Solves an MPC plan LP with scipy's linprog (HiGHS), the independent oracle of
tests/mpc/linear_program_test.cpp, and writes the test's fixture (the LP and its optimum).

    LTSG_WRITE_MPC_LP=/tmp/lp.json build/tests/mpc_linear_program_test
    /usr/bin/python3 scripts/mpc_lp_oracle.py /tmp/lp.json tests/mpc/fixtures/plan_lp_leo_n4.json

Needs Debian's python3-scipy (offline only: the test reads the fixture, not scipy)."""
import json
import sys

import numpy as np
from scipy.optimize import linprog
from scipy.sparse import csc_matrix


def main(src, dst):
    with open(src) as f:
        lp = json.load(f)
    a = csc_matrix((lp["value"], lp["index"], lp["start"]), shape=(lp["rows"], lp["cols"]))
    inf = np.inf
    rlb = np.array([-inf if x is None else x for x in lp["row_lb"]])
    rub = np.array([inf if x is None else x for x in lp["row_ub"]])
    eq = rlb == rub
    up = ~eq & np.isfinite(rub)
    lo = ~eq & np.isfinite(rlb)
    a_ub = np.vstack([a[up].toarray(), -a[lo].toarray()])
    b_ub = np.concatenate([rub[up], -rlb[lo]])
    bounds = [(l, u) for l, u in zip(lp["col_lb"], lp["col_ub"])]
    r = linprog(lp["obj"], A_ub=a_ub, b_ub=b_ub, A_eq=a[eq].toarray(), b_eq=rlb[eq],
                bounds=bounds, method="highs",
                options={"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10})
    if r.status != 0:
        sys.exit(f"mpc_lp_oracle: linprog failed: {r.message}")
    out = {"generator": "scipy.optimize.linprog(method='highs') via scripts/mpc_lp_oracle.py",
           "objective": r.fun, "x": list(r.x), "lp": lp}
    with open(dst, "w") as f:
        json.dump(out, f, indent=None)
        f.write("\n")
    print(f"objective {r.fun:.12g} with {lp['cols']} columns, {lp['rows']} rows -> {dst}")


if __name__ == "__main__":
    main(*sys.argv[1:3])
