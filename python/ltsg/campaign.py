# SPDX-License-Identifier: MIT
"""Monte Carlo campaigns (``ltsg campaign``): dispersed runs flown in parallel, resumable, with
the same records and ``results_sha256`` as the CLI for the same scenario and seed."""

import json
import os
import sys
from typing import Callable, NamedTuple, Optional, Sequence, Union

from . import _core
from .readers import Campaign, read_campaign
from .errors import integer
from .scenario import PathLike, ScenarioLike, as_scenario

class Progress(NamedTuple):
    """A campaign's progress: runs done (resumed ones included) of total, s since the start."""

    done: int
    total: int
    resumed: int
    elapsed_s: float


def print_progress(p: "Progress") -> None:
    """A progress callback that prints one line per finished run to stderr."""
    rate = (p.done - p.resumed) / p.elapsed_s if p.elapsed_s > 0 else 0.0
    eta = (p.total - p.done) / rate if rate > 0 else float("nan")
    print(f"\r{p.done}/{p.total} runs, {p.elapsed_s:.1f} s, eta {eta:.0f} s", end="",
          file=sys.stderr, flush=True)
    if p.done == p.total:
        print(file=sys.stderr)


def campaign(scenario: ScenarioLike, runs: int = 100, governor: Union[str, Sequence[str]] = "tsg",
             jobs: int = 0, seed: int = 1, out: Optional[PathLike] = None, resume: bool = False,
             retain: Optional[str] = None, models: Optional[PathLike] = None,
             progress: Optional[Callable[["Progress"], None]] = None, format: Optional[str] = None,
             governors: Union[str, Sequence[str], None] = None) -> Campaign:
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
    callback: Optional[Callable[[int, int, int, float], None]] = None
    if progress is not None:
        report = progress

        def forward(done: int, total: int, resumed: int, elapsed_s: float) -> None:
            report(Progress(done, total, resumed, elapsed_s))
        callback = forward
    r = _core.campaign(sc._core, o, callback)
    if not r["complete"]:
        raise RuntimeError(f"campaign in {r['out_dir']} is not complete ({r['done']} of "
                           f"{r['total']} runs); run again with resume=True")
    return read_campaign(r["out_dir"])
