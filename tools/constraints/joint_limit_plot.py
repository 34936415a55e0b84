#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""One joint's position and velocity vs time from recordings, with its limits: how a law approaches a limit.

Input: the JSON lines of `duet bag export RUN.mcap` (one file per run, as LABEL=FILE) of runs that recorded the
subsystem's KinematicState (q, qdot, lower_limits, upper_limits). Prints per run how close the joint came to its
limits and whether it crossed one; --plot FILE.png draws q and q̇ of every run, the limits dashed.

  duet sim deployments/kuka_joint_limits.yaml --until-task-done --record out/vfi.mcap
  duet sim deployments/kuka_joint_limits_lock.yaml --until-task-done --record out/lock.mcap
  duet bag export out/vfi.mcap > out/vfi.jsonl; duet bag export out/lock.mcap > out/lock.jsonl
  tools/constraints/joint_limit_plot.py "qp, VFI=out/vfi.jsonl" "prioritized, lock=out/lock.jsonl" --joint 3 --plot out/limits.png
"""
import argparse
import json
import sys

from recording_runs import parse_run, pyplot, save_figure


def samples(path, topic, joint):
    t, q, qd, lo, hi = [], [], [], None, None
    with (sys.stdin if path == "-" else open(path)) as f:
        for line in f:
            j = json.loads(line)
            m = j.get("message")
            if m is None or j["topic"] != topic:
                continue
            if joint >= len(m["q"]):
                sys.exit(f"{path}: {topic} has {len(m['q'])} joints, no joint {joint}")
            t.append(m["header"]["stamp_ns"])
            q.append(m["q"][joint])
            qd.append(m["qdot"][joint] if joint < len(m["qdot"]) else float("nan"))
            lo, hi = m["lower_limits"][joint], m["upper_limits"][joint]
    if not t:
        sys.exit(f"{path}: no samples of {topic}")
    return [(s - t[0]) * 1e-9 for s in t], q, qd, lo, hi


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="LABEL=FILE (the JSON lines of duet bag export; - for stdin)")
    ap.add_argument("--topic", default="duet/kuka/arm/state", help="the subsystem's KinematicState topic")
    ap.add_argument("--joint", type=int, default=3, help="joint index (0-based)")
    ap.add_argument("--plot", help="write the figure to this PNG")
    a = ap.parse_args()
    series = []
    for run in a.runs:
        label, path = parse_run(run)
        t, q, qd, lo, hi = samples(path, a.topic, a.joint)
        gap = min(min(v - lo for v in q), min(hi - v for v in q))
        crossed = any(v < lo or v > hi for v in q)
        print(f"{label}: joint {a.joint} in [{min(q):.4f}, {max(q):.4f}] rad, limits [{lo}, {hi}]; closest {gap:.4f} rad"
              f"{' — CROSSED' if crossed else ''}; peak |q̇| {max(abs(v) for v in qd):.3f} rad/s")
        series.append((label, t, q, qd, lo, hi))
    if a.plot:
        fig, (top, bottom) = pyplot().subplots(2, 1, figsize=(8, 6), sharex=True)
        for label, t, q, qd, lo, hi in series:
            top.plot(t, q, label=label, lw=1.2)
            bottom.plot(t, qd, label=label, lw=1.2)
        lo, hi = series[0][4], series[0][5]
        for v in (lo, hi):
            top.axhline(v, color="k", ls="--", lw=1)
        top.set_ylabel(f"q[{a.joint}] (rad); limits dashed")
        bottom.set_ylabel(f"q̇[{a.joint}] (rad/s)")
        bottom.set_xlabel("time since the first state (s)")
        save_figure(fig, a.plot)


if __name__ == "__main__":
    main()
