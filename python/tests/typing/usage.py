# SPDX-License-Identifier: MIT
# What a user writes, type-checked against the package (tests/test_typing.py): mypy must accept
# it as it stands.
import numpy as np

import ltsg


def fly() -> float:
    sc = ltsg.load_scenario(ltsg.data.scenario("leo"), {"deputy.dr_vnb_km": [-20.0, 0.0, -1.0],
                                                        "deputy.dv_vnb_km_s": [0.0, 0.0, 0.0]})
    m = ltsg.simulate(sc, governor="tsg")          # one name: a Mission
    both = ltsg.simulate(sc, governor=["tsg", "none"])  # a list: a dict of Missions
    rel: np.ndarray = m.trajectory["rel_position_vnb_km"]
    chief = ltsg.frames.elements_to_state(7078.0, 0.012, 1.72, 0.0, 0.0, 0.0)
    x = ltsg.frames.from_vnb(chief, [-20.0, 0.0, -1.0, 0.0, 0.0, 0.0])
    oem = ltsg.read_oem(m.write_oem("mine.oem"))
    states = oem["DEPUTY"].states
    c = ltsg.campaign(sc, runs=2, governor="tsg", out="out/c")
    files = ltsg.report("out/c")
    g = ltsg.Governor(sc, "tsg")
    u = g.control(0, x)
    return float(rel[0, 0] + states[0, 0] + u[0] + both["none"].summary["delta_v_km_s"]
                 + c.table("tsg")["delta_v_km_s"][0] + len(files))
