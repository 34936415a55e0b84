# SPDX-License-Identifier: Apache-2.0
"""`duet sim` from Python: a deployment's components on simulated time, the planners' status streams as arrays."""
import csv
import os
import tempfile

import numpy as np

from . import _duet

_DQ = ("w", "x", "y", "z", "dw", "dx", "dy", "dz")


class StatusStream(dict):
    """One planner's TaskStatus stream: 't_s', 'seq', 'phase_index', 'max_error' (N,), 'x_r', 'x_a' (N × 8),
    'state', 'phase', 'reason' (lists of str), 'errors' (a dict name → (N,) array) and 'csv' (the file's text,
    the CLI's bytes)."""


def read_status_csv(path):
    """Reads a status CSV written by `duet sim --out` into a StatusStream."""
    with open(path, newline="") as f:
        text = f.read()
    rows = list(csv.DictReader(text.splitlines()))
    s = StatusStream()
    s["csv"] = text
    s["t_s"] = np.array([float(r["t_s"]) for r in rows])
    s["seq"] = np.array([int(r["seq"]) for r in rows], dtype=np.uint64)
    s["phase_index"] = np.array([int(r["phase_index"]) for r in rows], dtype=np.int64)
    s["max_error"] = np.array([float(r["max_error"]) for r in rows])
    for v in ("x_r", "x_a"):
        s[v] = np.array([[float(r[f"{v}_{c}"]) for c in _DQ] for r in rows]).reshape(len(rows), 8)
    for k in ("state", "phase", "reason"):
        s[k] = [r[k] for r in rows]
    names = []
    for r in rows:
        for item in filter(None, r["errors"].split(";")):
            name = item.rsplit("=", 1)[0]
            if name not in names:
                names.append(name)
    errors = {n: np.full(len(rows), np.nan) for n in names}
    for i, r in enumerate(rows):
        for item in filter(None, r["errors"].split(";")):
            name, value = item.rsplit("=", 1)
            errors[name][i] = float(value)
    s["errors"] = errors
    return s


def sim(deployment, duration_s=600.0, seed=None, until_task_done=True, delay_ticks=1, out_dir=None, record="", events=()):
    """Runs `deployment` as `duet sim` does and returns a dict: 'exit_code', 'simulated_s', 'wall_s', 'ticks',
    'log' (the CLI's progress lines) and 'status' (planner instance → StatusStream). The CSVs stay in `out_dir`
    when one is given (a temporary folder otherwise); `record` names an MCAP file for every topic. `events` are task
    events as (t_s, name) pairs or "T:NAME" / "T:PLANNER/NAME" strings, as `duet sim --event`."""
    events = [e if isinstance(e, str) else "%r:%s" % (float(e[0]), e[1]) for e in events]
    keep = out_dir is not None
    out_dir = out_dir or tempfile.mkdtemp(prefix="duet_sim_")
    os.makedirs(out_dir, exist_ok=True)
    try:
        r = _duet._run_sim(str(deployment), out_dir, float(duration_s), seed, bool(until_task_done), int(delay_ticks), str(record), events)
        r["status"] = {f[: -len("_status.csv")]: read_status_csv(os.path.join(out_dir, f))
                       for f in sorted(os.listdir(out_dir)) if f.endswith("_status.csv")}
        r["out_dir"] = out_dir if keep else None
        return r
    finally:
        if not keep:
            for f in os.listdir(out_dir):
                os.remove(os.path.join(out_dir, f))
            os.rmdir(out_dir)
