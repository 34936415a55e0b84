#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Distance vs time between a published robot point and a published person's part, from recordings, with d_safe.

Input: the JSON lines of `duet bag export RUN.mcap` (one file per run, given as LABEL=FILE), for runs that recorded
the robot's KinematicState topic and the person's HumanState topic. Every robot state is compared with the last
sample of the person published at or before its stamp — what the planner could know, and what anyone reading the
recording can check. Prints each run's closest approach; --plot FILE.png draws them with the d_safe line.

  duet sim deployments/hrc_keep_distance.yaml --until-task-done --record out/kd.mcap
  duet bag export out/kd.mcap > out/kd.jsonl
  tools/constraints/distance_plot.py constrained=out/kd.jsonl --d-safe 0.1 --plot out/kd.png
"""
import argparse
import bisect
import json
import math
import sys

from dq_json import translation
from recording_runs import parse_run, pyplot, save_figure


def robot_point(state, frame):
    """The tip's translation, or that of the frame the state carries under that name (its component file's frames:)."""
    if not frame:
        return translation(state["pose"])
    f = next((f for f in state.get("frames", []) if f["name"] == frame), None)
    if f is None:
        sys.exit(f"a robot state without frame '{frame}' (frames it carries: {[f['name'] for f in state.get('frames', [])]})")
    return translation(f["pose"])


def distances(path, robot_topic, person_topic, part, frame=""):
    robot, person = [], []
    with (sys.stdin if path == "-" else open(path)) as f:
        for line in f:
            j = json.loads(line)
            m = j.get("message")
            if m is None:
                continue
            if j["topic"] == robot_topic:
                robot.append((m["header"]["stamp_ns"], robot_point(m, frame)))
            elif j["topic"] == person_topic:
                person.append((m["header"]["stamp_ns"], translation(m[part])))
    if not robot or not person:
        sys.exit(f"{path}: needs samples of {robot_topic} and {person_topic} (found {len(robot)} and {len(person)})")
    person.sort()
    stamps = [s for s, _ in person]
    t0 = robot[0][0]
    out = []
    for s, p in robot:
        k = bisect.bisect_right(stamps, s) - 1
        if k >= 0:
            out.append(((s - t0) * 1e-9, math.dist(p, person[k][1])))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="LABEL=FILE (the JSON lines of duet bag export; - for stdin)")
    ap.add_argument("--robot", default="duet/kuka/arm/state", help="the robot's KinematicState topic (its tip)")
    ap.add_argument("--person", default="duet/kuka/human/state", help="the person's HumanState topic")
    ap.add_argument("--part", default="hand", choices=["hand", "wrist", "elbow"])
    ap.add_argument("--frame", default="", help="a frame the robot's states carry (e.g. elbow) instead of its tip")
    ap.add_argument("--d-safe", type=float, default=0.1, help="m, drawn as a line")
    ap.add_argument("--plot", help="write the figure to this PNG")
    a = ap.parse_args()
    series = []
    for run in a.runs:
        label, path = parse_run(run)
        d = distances(path, a.robot, a.person, a.part, a.frame)
        closest = min(d, key=lambda v: v[1])
        print(f"{label}: closest {closest[1]:.4f} m at t = {closest[0]:.3f} s over {len(d)} robot states (d_safe {a.d_safe} m)")
        series.append((label, d))
    if a.plot:
        fig, ax = pyplot().subplots(figsize=(8, 4))
        for label, d in series:
            ax.plot([t for t, _ in d], [v for _, v in d], label=label, lw=1.2)
        ax.axhline(a.d_safe, color="k", ls="--", lw=1, label=f"d_safe = {a.d_safe} m")
        ax.set_xlabel("time since the first robot state (s)")
        ax.set_ylabel(f"{a.part} to robot {a.frame or 'tip'} (m)")
        ax.set_ylim(bottom=0)
        save_figure(fig, a.plot)


if __name__ == "__main__":
    main()
