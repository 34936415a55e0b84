#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""A small supervisor from Python: echo a running arm's state and command one of its joints.

    build/components/arm/duet_arm config/components/kuka_arm.yaml &          # an arm (sim driver), domain 0
    PYTHONPATH=build/python examples/command_arm.py --robot kuka --arm arm --joint 0 --rate 0.2 --seconds 1

Prints a line per state received (at --echo-hz), sends JointVelocityCommands at 100 Hz (each valid 100 ms, as a
planner's), and prints where the joint went. Exit 0 when the arm moved by rate × seconds within 20 %.
"""
import argparse
import sys
import time

import numpy as np

import duet


def main():
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--robot", required=True, help="the robot_name of the arm's file")
    a.add_argument("--arm", default="arm", help="the arm's instance")
    a.add_argument("--joint", type=int, default=0)
    a.add_argument("--rate", type=float, default=0.1, help="rad/s")
    a.add_argument("--seconds", type=float, default=1.0)
    a.add_argument("--echo-hz", type=float, default=5.0)
    a.add_argument("--domain", type=int, default=0)
    a.add_argument("--backend", default="cyclonedds", choices=["cyclonedds", "fastdds"])
    a.add_argument("--interface", default="", help="the network interface (lo for this machine only)")
    a.add_argument("--identity", default="", help="a security enclave (duet keys issue)")
    o = a.parse_args()
    p = duet.Participant(o.domain, o.backend, interface=o.interface, identity=o.identity)
    states = p.reader(duet.topic(o.robot, o.arm, "state"), "KinematicState")
    commands = p.writer(duet.topic(o.robot, o.arm, "command"), "JointVelocityCommand", qos="reliable")
    first = next(duet.samples(states, timeout_s=30), None)
    if first is None:
        sys.exit(f"no state on {duet.topic(o.robot, o.arm, 'state')} within 30 s (domain {o.domain}, {o.backend})")
    n = len(first["q"])
    if not 0 <= o.joint < n:
        sys.exit(f"--joint {o.joint}: the arm has {n} joints")
    if not duet.wait_matched(commands, 20):
        sys.exit("the arm does not read commands")
    q0, last, next_echo = first["q"][o.joint], first, 0.0
    qdot = np.zeros(n)
    qdot[o.joint] = o.rate
    start = time.monotonic()
    seq = 0
    while time.monotonic() - start < o.seconds:
        seq += 1
        now = time.time_ns()
        commands.publish({"header": {"stamp_ns": now, "frame_id": "", "seq": seq}, "target": o.arm, "qdot": qdot,
                          "valid_until_ns": now + 100_000_000, "cycle": seq})
        while (s := states.take()) is not None:  # everything received so far, the newest last
            last = s
        if time.monotonic() >= next_echo:
            next_echo = time.monotonic() + 1.0 / o.echo_hz
            t = duet.translation(last["pose"]).vec3()
            print(f"seq {last['header']['seq']:6d}  q[{o.joint}] = {last['q'][o.joint]:+.4f} rad  hand at "
                  f"({t[0]:+.3f}, {t[1]:+.3f}, {t[2]:+.3f}) m", flush=True)
        time.sleep(0.01)  # 100 Hz
    deadline = time.monotonic() + 0.2  # the newest state after the last command
    while time.monotonic() < deadline:
        s = states.take()
        if s is not None:
            last = s
        elif not states.wait(0.05):
            break
    moved = last["q"][o.joint] - q0
    print(f"joint {o.joint} moved {moved:+.4f} rad (commanded {o.rate * o.seconds:+.4f})")
    return 0 if abs(moved - o.rate * o.seconds) <= 0.2 * abs(o.rate * o.seconds) + 1e-3 else 1


if __name__ == "__main__":
    sys.exit(main())
