# SPDX-License-Identifier: Apache-2.0
"""Python kinematics beside C++, in one run: the LWR 4's fkm + pose Jacobian called from Python one configuration at
a time (two calls, and the one-call fkm_and_jacobian), batched over an (N × 7) array (looped in C++), and the same
computation looped natively in C++ in this process. Prints µs per configuration and the overheads.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/kinematics_bench.py [N]
"""
import os
import sys
import time

import numpy as np

import duet

N = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
SOURCE = os.environ.get("DUET_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
robot = duet.load_robot(os.path.join(SOURCE, "config", "robots", "kuka_lwr4.yaml"))
Q = np.random.default_rng(1).uniform(-2, 2, size=(N, 7))


def best_of(f, runs=3):
    t = []
    for _ in range(runs):
        t0 = time.perf_counter()
        f()
        t.append(time.perf_counter() - t0)
    return min(t) / N * 1e6  # µs per configuration


def two_calls():
    for q in Q:
        robot.fkm(q)
        robot.pose_jacobian(q)


def one_call():
    for q in Q:
        robot.fkm_and_jacobian(q)


native = min(robot._native_fkm_and_jacobian_ns(Q[0], N) for _ in range(3)) / 1e3
rows = [("C++ (native loop, this process)", native),
        ("Python: fkm(q) + pose_jacobian(q)", best_of(two_calls)),
        ("Python: fkm_and_jacobian(q)", best_of(one_call)),
        ("Python: fkm_and_jacobian_batch(Q)", best_of(lambda: robot.fkm_and_jacobian_batch(Q)))]
print(f"LWR 4 fkm + pose Jacobian, {N} configurations, best of 3 (us per configuration):")
for name, us in rows:
    print(f"  {name:38s} {us:8.3f}   x{us / native:5.2f} of C++, +{us - native:6.3f} us")
print("DQ Robotics (dqrobotics) beside them: not installable here (not packaged in Debian 12, no PyPI access).")
