#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Hand and elbow heights above the table, and the base's distance to the wall, vs time, from recordings of the
chapter-4 robot (mobile_pouring_constrained, and mobile_pouring without the constraints to compare).

Input: the JSON lines of `duet bag export RUN.mcap` (one file per run, LABEL=FILE) holding the base, torso and both
arms' KinematicState topics, the arms' states carrying the frame named by --frame (their component files:
`frames:`). Hands and elbows are put in the world as the planner composes them: base ⊗ torso mount ⊗ torso ⊗ arm
(the arms sit on the torso's tip; --torso-mount: the planner file's 8 numbers). Every left-arm state is paired with
the other topics' last state at or before it, so the heights are what the published poses say. Prints each run's
lowest hand, lowest elbow and the base's largest x; --plot FILE.png draws the heights with the table's limit
(--table + --d-safe) and the base's x with the wall's (--wall − --wall-d-safe).

  duet sim deployments/mobile_pouring_constrained.yaml --until-task-done --record out/mp.mcap
  duet bag export out/mp.mcap > out/mp.jsonl
  tools/constraints/table_heights.py constrained=out/mp.jsonl --plot out/table.png
"""
import argparse
import bisect
import json
import sys

from dq_json import dq_mul, translation
from recording_runs import parse_run, pyplot, save_figure

# config/planner/mobile_pouring_constrained.yaml: the torso 0.35 m above the base's origin.
TORSO_MOUNT = [1, 0, 0, 0, 0, 0, 0, 0.175]


def read(path, robot, frame):
    """{topic suffix: [(stamp, pose)]} for base, torso, both arms and the arms' frame."""
    topics = {f"duet/{robot}/{name}/state": name for name in ("base", "torso", "arm_left", "arm_right")}
    out = {name: [] for name in ("base", "torso", "arm_left", "arm_right", "arm_left/" + frame, "arm_right/" + frame)}
    try:
        f = open(path, encoding="utf-8")
    except OSError as e:
        sys.exit(f"{path}: cannot read it ({e.strerror})")
    with f:
        for number, line in enumerate(f, 1):
            try:
                m = json.loads(line)
                name = topics.get(m["topic"])
            except (ValueError, KeyError, TypeError) as e:
                sys.exit(f"{path}: line {number}: not a `duet bag export` line ({e})")
            if name is None:
                continue
            s = m["message"]
            stamp = s["header"]["stamp_ns"]
            out[name].append((stamp, s["pose"]))
            if name.startswith("arm_"):
                extra = next((x for x in s.get("frames", []) if x["name"] == frame), None)
                if extra is None:
                    sys.exit(f"{path}: an {name} state without frame '{frame}' (name it in the arm's component file: frames:)")
                out[name + "/" + frame].append((stamp, extra["pose"]))
    for name, v in out.items():
        if not v:
            sys.exit(f"{path}: no states of {name} (topics duet/{robot}/…/state)")
    return out


def heights(path, robot, frame, torso_mount):
    """[(t_s, lowest hand z, lowest elbow z, base x)] for every left-arm state."""
    poses = read(path, robot, frame)
    stamps = {k: [p[0] for p in v] for k, v in poses.items()}

    def at(name, stamp):
        k = bisect.bisect_right(stamps[name], stamp) - 1
        return poses[name][max(k, 0)][1]

    t0 = poses["arm_left"][0][0]
    out = []
    for stamp, _ in poses["arm_left"]:
        base = at("base", stamp)
        chest = dq_mul(dq_mul(base, torso_mount), at("torso", stamp))
        z = lambda name: translation(dq_mul(chest, at(name, stamp)))[2]  # noqa: E731
        out.append(((stamp - t0) * 1e-9, min(z("arm_left"), z("arm_right")),
                    min(z("arm_left/" + frame), z("arm_right/" + frame)), translation(base)[0]))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="LABEL=FILE.jsonl (duet bag export)")
    ap.add_argument("--robot", default="chapter4")
    ap.add_argument("--frame", default="elbow")
    ap.add_argument("--torso-mount", type=float, nargs=8, default=TORSO_MOUNT)
    ap.add_argument("--table", type=float, default=0.78, help="the table top's height (m)")
    ap.add_argument("--d-safe", type=float, default=0.02, help="hands and elbows at least this far above it (m)")
    ap.add_argument("--wall", type=float, default=2.37, help="the wall's x (m)")
    ap.add_argument("--wall-d-safe", type=float, default=0.3, help="the base's origin at least this far from it (m)")
    ap.add_argument("--plot", help="PNG file to draw")
    a = ap.parse_args()
    runs = []
    for arg in a.runs:
        label, path = parse_run(arg)
        h = heights(path, a.robot, a.frame, tuple(a.torso_mount))
        print(f"{label}: lowest hand {min(x[1] for x in h):.5f} m, lowest elbow {min(x[2] for x in h):.5f} m "
              f"(limit {a.table + a.d_safe:.3f}), base x at most {max(x[3] for x in h):.5f} m "
              f"(limit {a.wall - a.wall_d_safe:.3f}; {len(h)} states)")
        runs.append((label, h))
    if a.plot:
        plt = pyplot()
        fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        for i, (label, h) in enumerate(runs):  # one colour per run; hands solid, elbows dotted
            t = [x[0] for x in h]
            top.plot(t, [x[1] for x in h], color=f"C{i}", label=f"{label}: lowest hand")
            top.plot(t, [x[2] for x in h], color=f"C{i}", linestyle=":", label=f"{label}: lowest elbow")
            bottom.plot(t, [x[3] for x in h], color=f"C{i}", label=f"{label}: base x")
        top.axhline(a.table + a.d_safe, color="k", linestyle="--", label=f"table + d_safe = {a.table + a.d_safe:.2f} m")
        bottom.axhline(a.wall - a.wall_d_safe, color="k", linestyle="--", label=f"wall − d_safe = {a.wall - a.wall_d_safe:.2f} m")
        top.set_ylabel("height (m)")
        bottom.set_ylabel("x (m)")
        bottom.set_xlabel("t (s)")
        save_figure(fig, a.plot)


if __name__ == "__main__":
    main()
