#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Per planner cycle, when each coupled subsystem applied its command and how far the pair drifted.

Input: the JSON lines of `duet bag export RUN.mcap` for a run recorded with `duet record -a` (every topic).
Two subsystems (a pair holding an object) are named with --left/--right; their mounts (the planner file's
`mount:` of each) turn the published x_i into the torso frame, so that the relative pose x_r = x_R* x_L (3.1)
is computed from the *measured* states, paired by stamp — the pair's real drift, not the planner's view of it.

What a command took effect on is read from the state stream: a state carries `applied_cycle` (the planner
cycle of the command in force when it was measured); recordings made before that field existed are matched by
q̇ instead (the simulated driver publishes exactly the q̇ it executes).

Prints a summary (and with --cycles, one line per planner cycle); --plot FILE.png draws the timeline.
"""
import argparse
import json
import math
import sys


def qmul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


def qadd(a, b):
    return tuple(u + v for u, v in zip(a, b))


def dqmul(a, b):  # (p, d)
    return (qmul(a[0], b[0]), qadd(qmul(a[0], b[1]), qmul(a[1], b[0])))


def dqconj(a):
    p, d = a
    return ((p[0], -p[1], -p[2], -p[3]), (d[0], -d[1], -d[2], -d[3]))


def translation(a):
    p, d = a
    t = qmul(d, (p[0], -p[1], -p[2], -p[3]))
    return (2 * t[1], 2 * t[2], 2 * t[3])


def dq_of(m):
    return ((m["w"], m["x"], m["y"], m["z"]), (m["dw"], m["dx"], m["dy"], m["dz"]))


def dq_list(v):
    return ((v[0], v[1], v[2], v[3]), (v[4], v[5], v[6], v[7]))


def percentile(xs, p):
    if not xs:
        return float("nan")
    s = sorted(xs)
    return s[min(len(s) - 1, int(round(p / 100.0 * (len(s) - 1))))]


def load(path, robot, left, right):
    states = {left: [], right: []}
    commands = {left: [], right: []}
    status = []
    with open(path) as f:
        for line in f:
            r = json.loads(line)
            if "message" not in r:
                continue
            t, m = r["topic"], r["message"]
            for s in (left, right):
                if t == "duet/%s/%s/state" % (robot, s):
                    states[s].append(m)
                elif t == "duet/%s/%s/command" % (robot, s):
                    commands[s].append((r["log_time"], m))
            if t.endswith("/status") and r["type"].endswith("TaskStatus"):
                status.append(m)
    return states, commands, status


def cycle_of_command(m):
    # The planner cycle: `cycle` when the wire has it, else the validity deadline (the same on every command of a cycle).
    return m.get("cycle") or m["valid_until_ns"]


def applied(states, commands):
    """For each state: the cycle of the command in force (None = at rest / unknown)."""
    by_qdot = {}
    for _, c in commands:
        by_qdot.setdefault(tuple(c["qdot"]), cycle_of_command(c))
    out = []
    for s in states:
        if "applied_cycle" in s:
            out.append(s["applied_cycle"] or None)
        else:
            out.append(by_qdot.get(tuple(s["qdot"])))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("jsonl", help="output of `duet bag export RUN.mcap`")
    ap.add_argument("--robot", default="broom")
    ap.add_argument("--left", default="arm_left")
    ap.add_argument("--right", default="arm_right")
    ap.add_argument("--mount-left", default="1,0,0,0,0,0,0.15,0", help="8 coefficients, as in the planner file")
    ap.add_argument("--mount-right", default="1,0,0,0,0,0,-0.15,0")
    ap.add_argument("--cycles", action="store_true", help="one line per planner cycle")
    ap.add_argument("--plot", help="PNG of the timeline (matplotlib)")
    ap.add_argument("--json", help="write the summary as JSON here")
    a = ap.parse_args()
    L, R = a.left, a.right
    states, commands, status = load(a.jsonl, a.robot, L, R)
    if not states[L] or not states[R] or not commands[L] or not commands[R]:
        sys.exit("coherence_report: %s has no states or commands of %s and %s on robot %s" % (a.jsonl, L, R, a.robot))
    mounts = {L: dq_list([float(v) for v in a.mount_left.split(",")]), R: dq_list([float(v) for v in a.mount_right.split(",")])}

    # 1. The pair's real relative translation: states paired by stamp (same tick of aligned loops).
    right_by_stamp = {}
    for s in states[R]:
        right_by_stamp[s["header"]["stamp_ns"] // 250000] = s  # 0.25 ms bins
    pairs = []
    for s in states[L]:
        k = s["header"]["stamp_ns"] // 250000
        o = right_by_stamp.get(k) or right_by_stamp.get(k - 1) or right_by_stamp.get(k + 1)
        if o is None:
            continue
        xl = dqmul(mounts[L], dq_of(s["pose"]))
        xr = dqmul(mounts[R], dq_of(o["pose"]))
        pairs.append((s["header"]["stamp_ns"], translation(dqmul(dqconj(xr), xl))))
    # Only while the task moves the arms: from the first command to the last non-zero one.
    t_first = min(c[1]["valid_until_ns"] for c in commands[L]) - 50000000
    moving = [c[1]["valid_until_ns"] for c in commands[L] if any(abs(v) > 0 for v in c[1]["qdot"])]
    t_last = max(moving) if moving else t_first
    pairs = [p for p in pairs if t_first <= p[0] <= t_last]
    if not pairs:
        sys.exit("coherence_report: no paired states while the task ran")
    p0 = pairs[0][1]
    dev = [(t, 1e3 * math.dist(p, p0)) for t, p in pairs]
    peak_t, peak = max(dev, key=lambda d: d[1])

    # 2. Per cycle: when each side applied it (first state measured under it) and what it was computed from.
    ap_l, ap_r = applied(states[L], commands[L]), applied(states[R], commands[R])
    first_applied = {L: {}, R: {}}
    for side, sts, aps in ((L, states[L], ap_l), (R, states[R], ap_r)):
        for s, c in zip(sts, aps):
            if c is not None and c not in first_applied[side]:
                first_applied[side][c] = s["header"]["stamp_ns"]
    cmd_r = {cycle_of_command(c): (lt, c) for lt, c in commands[R]}
    rows = []
    for lt, c in commands[L]:
        k = cycle_of_command(c)
        if k not in cmd_r:
            continue
        lt_r, cr = cmd_r[k]
        planned = c["valid_until_ns"] - 50000000  # the planner's wall time at the cycle
        al, ar = first_applied[L].get(k), first_applied[R].get(k)
        rows.append({
            "cycle": k, "planned_ns": planned,
            "input_skew_ms": (c["header"]["stamp_ns"] - cr["header"]["stamp_ns"]) * 1e-6,  # states it was computed from
            "input_age_left_ms": (planned - c["header"]["stamp_ns"]) * 1e-6,
            "input_age_right_ms": (planned - cr["header"]["stamp_ns"]) * 1e-6,
            "applied_left_ms": None if al is None else (al - planned) * 1e-6,
            "applied_right_ms": None if ar is None else (ar - planned) * 1e-6,
        })
    skew_in = [abs(r["input_skew_ms"]) for r in rows]
    both = [r for r in rows if r["applied_left_ms"] is not None and r["applied_right_ms"] is not None]
    skew_ap = [abs(r["applied_left_ms"] - r["applied_right_ms"]) for r in both]
    never = sum(1 for r in rows if r["applied_left_ms"] is None) + sum(1 for r in rows if r["applied_right_ms"] is None)
    # Ticks where the two sides ran commands of different cycles.
    st_r = {s["header"]["stamp_ns"] // 250000: c for s, c in zip(states[R], ap_r)}
    mixed = total = 0
    for s, c in zip(states[L], ap_l):
        k = s["header"]["stamp_ns"] // 250000
        if not (t_first <= s["header"]["stamp_ns"] <= t_last) or k not in st_r:
            continue
        total += 1
        mixed += c != st_r[k]
    planner_peak = 0.0
    run = [s for s in status if s["state"] == "running"]
    if run:
        q0 = translation(dq_of(run[0]["x_r"]))
        planner_peak = max(1e3 * math.dist(translation(dq_of(s["x_r"])), q0) for s in run)
    summary = {
        "peak_relative_translation_mm": peak, "peak_at_s": (peak_t - t_first) * 1e-9,
        "planner_status_peak_mm": planner_peak,
        "cycles": len(rows), "paired_ticks": total, "ticks_on_different_cycles": mixed,
        "input_skew_ms": {"p50": percentile(skew_in, 50), "p99": percentile(skew_in, 99), "max": max(skew_in, default=0)},
        "applied_skew_ms": {"p50": percentile(skew_ap, 50), "p99": percentile(skew_ap, 99), "max": max(skew_ap, default=0)},
        "commands_never_applied": never,
    }
    print("peak relative-translation deviation %.3f mm at t = %.3f s (planner's status stream: %.3f mm)" %
          (peak, summary["peak_at_s"], planner_peak))
    print("%d planner cycles; input-state skew |t_L - t_R| p50 %.3f / p99 %.3f / max %.3f ms" %
          (len(rows), summary["input_skew_ms"]["p50"], summary["input_skew_ms"]["p99"], summary["input_skew_ms"]["max"]))
    print("application skew p50 %.3f / p99 %.3f / max %.3f ms; %d of %d ticks ran two different cycles; %d commands never applied" %
          (summary["applied_skew_ms"]["p50"], summary["applied_skew_ms"]["p99"], summary["applied_skew_ms"]["max"], mixed, total, never))
    if a.cycles:
        print("cycle t_plan[s] in_skew[ms] age_L[ms] age_R[ms] applied_L[ms] applied_R[ms]")
        f = lambda v: "   -  " if v is None else "%7.3f" % v
        for r in rows:
            print("%s %8.4f %8.3f %8.3f %8.3f %s %s" % (r["cycle"], (r["planned_ns"] - t_first) * 1e-9, r["input_skew_ms"],
                                                      r["input_age_left_ms"], r["input_age_right_ms"], f(r["applied_left_ms"]),
                                                      f(r["applied_right_ms"])))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(summary, f, indent=1)
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(3, 1, sharex=True, figsize=(10, 8))
        ax[0].plot([(t - t_first) * 1e-9 for t, _ in dev], [d for _, d in dev])
        ax[0].set_ylabel("‖p_r − p_r0‖ [mm]")
        ax[0].set_title("relative translation from the measured states")
        ts = [(r["planned_ns"] - t_first) * 1e-9 for r in rows]
        ax[1].plot(ts, [r["input_skew_ms"] for r in rows], ".", ms=2)
        ax[1].set_ylabel("input skew t_L − t_R [ms]")
        ax[2].plot([(r["planned_ns"] - t_first) * 1e-9 for r in both], [r["applied_left_ms"] for r in both], ".", ms=2, label="left")
        ax[2].plot([(r["planned_ns"] - t_first) * 1e-9 for r in both], [r["applied_right_ms"] for r in both], ".", ms=2, label="right")
        ax[2].set_ylabel("applied after the cycle [ms]")
        ax[2].set_xlabel("t [s]")
        ax[2].legend()
        fig.tight_layout()
        fig.savefig(a.plot, dpi=90)


if __name__ == "__main__":
    main()
