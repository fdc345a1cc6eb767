# SPDX-License-Identifier: MIT
"""Monte Carlo campaigns (``ltsg campaign``): dispersed runs flown in parallel, resumable, with
the same records and ``results_sha256`` as the CLI for the same scenario and seed."""

import collections
import json
import os
import sys

from . import _core
from .readers import read_campaign
from .errors import integer
from .scenario import as_scenario

Progress = collections.namedtuple("Progress", "done total resumed elapsed_s")


def print_progress(p):
    """A progress callback that prints one line per finished run to stderr."""
    rate = (p.done - p.resumed) / p.elapsed_s if p.elapsed_s > 0 else 0.0
    eta = (p.total - p.done) / rate if rate > 0 else float("nan")
    print(f"\r{p.done}/{p.total} runs, {p.elapsed_s:.1f} s, eta {eta:.0f} s", end="",
          file=sys.stderr, flush=True)
    if p.done == p.total:
        print(file=sys.stderr)


def campaign(scenario, runs=100, governor="tsg", jobs=0, seed=1, out=None, resume=False,
             retain=None, models=None, progress=None, format=None, governors=None):
    """Runs (or with resume=True continues) a campaign into ``out`` and returns its
    :class:`ltsg.readers.Campaign`.

    governor: a name, "ltsg,tsg" or a list, as for :func:`ltsg.simulate` (``governors=`` is
    the same, the name of ltsg 0.1). jobs: worker threads (0: every core). out: the campaign
    directory (default out/campaign-<scenario>, as the CLI). retain: "none", "summary" or
    "full" (every run's trajectory, in results.h5; format="csv": one CSV per run). progress: called with a Progress(done, total, resumed,
    elapsed_s) after every record, on the calling thread; ``print_progress`` prints a line.
    Ctrl-C (KeyboardInterrupt, or an exception from progress) stops scheduling runs, lets the
    runs in flight write their records and re-raises: resume=True continues from there.
    """
    sc = as_scenario(scenario)
    chosen = governor if governors is None else governors
    names = chosen.split(",") if isinstance(chosen, str) else list(chosen)
    o = _core.CampaignOptions()
    o.runs = integer("runs", runs, 1, 2**31 - 1)
    o.governors = names
    o.jobs = integer("jobs", jobs, 0, 2**31 - 1)
    o.seed = integer("seed", seed)
    o.out_dir = (os.fspath(out) if out is not None
                 else f"out/campaign-{_core.path_component(sc.name)}")
    o.resume = bool(resume)
    o.retain = retain
    o.format = format
    o.models_dir = os.fspath(models) if models else ""
    o.command = (f"python: ltsg.campaign({sc.source!r}, runs={runs}, governors={names}, "
                 f"seed={seed}, out={o.out_dir!r})")
    callback = None
    if progress is not None:
        def callback(done, total, resumed, elapsed_s):
            progress(Progress(done, total, resumed, elapsed_s))
    r = _core.campaign(sc._core, o, callback)
    if not r["complete"]:
        raise RuntimeError(f"campaign in {r['out_dir']} is not complete ({r['done']} of "
                           f"{r['total']} runs); run again with resume=True")
    return read_campaign(r["out_dir"])
