#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Distance vs time between two arms' forearms (segments from a published frame to the tip), from recordings.

Input: the JSON lines of `duet bag export RUN.mcap` (one file per run, LABEL=FILE) holding both arms' KinematicState
topics, each state carrying the frame named by --frame (an arm's component file: `frames:`). Each forearm runs from
that frame to the tip, both put in the robot's frame by the arm's mount (--left-mount / --right-mount: the planner
file's 8 numbers w x y z w' x' y' z'). Every state of the left arm is paired with the right arm's last state published
at or before it, so the distance is what the published poses say. Prints each run's closest approach; --plot FILE.png
draws distance vs time with the d_safe line.

  duet sim deployments/two_arm_crossing.yaml --until-task-done --record out/cross.mcap
  duet bag export out/cross.mcap > out/cross.jsonl
  tools/constraints/forearm_distance.py constrained=out/cross.jsonl --d-safe 0.05 --plot out/cross.png
"""
import argparse
import bisect
import json
import sys

from dq_json import dq_mul, translation
from recording_runs import parse_run, pyplot, save_figure

# The arms' mounts of config/planner/two_arm_crossing.yaml (two upright LWR 4, 0.3 m apart).
LEFT_MOUNT = [1, 0, 0, 0, 0, 0, 0.15, 0]
RIGHT_MOUNT = [1, 0, 0, 0, 0, 0, -0.15, 0]


def segment_distance(a0, a1, b0, b1, steps=200):
    """Closest distance between segments by sampling one and solving the other exactly (independent of the
    planner's closed form; exact to the sampling step on the first segment)."""
    def sub(u, v):
        return [u[i] - v[i] for i in range(3)]

    def dot(u, v):
        return sum(u[i] * v[i] for i in range(3))

    v = sub(b1, b0)
    vv = dot(v, v)
    best = float("inf")
    for k in range(steps + 1):
        s = k / steps
        p = [a0[i] + s * (a1[i] - a0[i]) for i in range(3)]
        t = 0.0 if vv == 0 else min(1.0, max(0.0, dot(sub(p, b0), v) / vv))
        q = [b0[i] + t * v[i] for i in range(3)]
        e = sub(p, q)
        best = min(best, dot(e, e) ** 0.5)
    return best


def forearm(state, mount, frame):
    """(frame point, tip) of one state in the robot's frame, or None without the frame."""
    elbow = next((f for f in state["frames"] if f["name"] == frame), None)
    if elbow is None:
        return None
    return (translation(dq_mul(mount, elbow["pose"])), translation(dq_mul(mount, state["pose"])))


def run_distances(path, left_topic, right_topic, frame, left_mount, right_mount):
    """[(t_s, distance)] for every left state with a right state published at or before it."""
    left, right = [], []
    with open(path) as f:
        for line in f:
            m = json.loads(line)
            if m["topic"] == left_topic:
                left.append(m["message"])
            elif m["topic"] == right_topic:
                right.append(m["message"])
    if not left or not right:
        sys.exit(f"{path}: no states on {left_topic} and {right_topic}")
    right_stamps = [r["header"]["stamp_ns"] for r in right]
    t0 = left[0]["header"]["stamp_ns"]
    out = []
    for s in left:
        k = bisect.bisect_right(right_stamps, s["header"]["stamp_ns"]) - 1
        if k < 0:
            continue
        a, b = forearm(s, left_mount, frame), forearm(right[k], right_mount, frame)
        if a is None or b is None:
            sys.exit(f"{path}: a state without frame '{frame}' (name it in the arms' component files: frames:)")
        out.append(((s["header"]["stamp_ns"] - t0) * 1e-9, segment_distance(a[0], a[1], b[0], b[1])))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="LABEL=FILE.jsonl (duet bag export)")
    ap.add_argument("--left", default="duet/crossing/arm_left/state")
    ap.add_argument("--right", default="duet/crossing/arm_right/state")
    ap.add_argument("--frame", default="elbow")
    ap.add_argument("--left-mount", type=float, nargs=8, default=LEFT_MOUNT)
    ap.add_argument("--right-mount", type=float, nargs=8, default=RIGHT_MOUNT)
    ap.add_argument("--d-safe", type=float, default=0.05)
    ap.add_argument("--plot", help="PNG file to draw")
    a = ap.parse_args()
    runs = []
    for arg in a.runs:
        label, path = parse_run(arg)
        d = run_distances(path, a.left, a.right, a.frame, tuple(a.left_mount), tuple(a.right_mount))
        closest = min(d, key=lambda x: x[1])
        print(f"{label}: closest forearm distance {closest[1]:.5f} m at t = {closest[0]:.3f} s ({len(d)} states)")
        runs.append((label, d))
    if a.plot:
        plt = pyplot()
        fig, ax = plt.subplots(figsize=(8, 4))
        for label, d in runs:
            ax.plot([x[0] for x in d], [x[1] for x in d], label=label)
        ax.axhline(a.d_safe, color="k", linestyle="--", label=f"d_safe = {a.d_safe} m")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("forearm distance (m)")
        save_figure(fig, a.plot)


if __name__ == "__main__":
    main()
