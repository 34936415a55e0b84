# SPDX-License-Identifier: Apache-2.0
"""duet.Planner stepped from Python on a Python-made plant: the LWR 4 set-point task (example 3.2) converges, the
inputs are checked on the way in as over DDS, and a snapshot of the planner's state restores the run exactly."""
import os

import numpy as np
import pytest

import duet

SOURCE = os.environ.get("DUET_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
PLANNER = os.path.join(SOURCE, "config", "planner", "kuka_setpoint.yaml")
LWR4 = os.path.join(SOURCE, "config", "robots", "kuka_lwr4.yaml")


class Plant:
    def __init__(self, planner):
        self.robot = duet.load_robot(LWR4)
        self.q = np.zeros(7)
        self.q[1], self.q[3] = 0.3, -0.5
        self.qdot = np.zeros(7)
        self.seq = 0
        self.applied = 0
        self.name = planner.subsystems[0]

    def state(self, stamp_ns):
        self.seq += 1
        x, J = self.robot.fkm(self.q), self.robot.pose_jacobian(self.q)
        return {"header": {"stamp_ns": stamp_ns, "seq": self.seq}, "subsystem": self.name, "pose": x,
                "jacobian": J.reshape(-1), "q": self.q, "qdot": self.qdot, "joint_names": self.robot.joint_names,
                "lower_limits": self.robot.lower_limits, "upper_limits": self.robot.upper_limits,
                "velocity_limits": self.robot.velocity_limits, "applied_cycle": self.applied}

    def apply(self, command, dt):
        if command is not None:
            self.qdot = np.array(command["qdot"])
            self.applied = command["cycle"]
        self.q = self.q + self.qdot * dt


def run(planner, plant, now, steps):
    period = int(1e9 / planner.rate_hz)
    outs = []
    for _ in range(steps):
        now += period
        r = planner.step(now, now, {plant.name: plant.state(now)})
        plant.apply(r["commands"].get(plant.name), period * 1e-9)
        outs.append(r)
        if r["verdict"] != "running":
            break
    return now, outs


def test_the_set_point_task_converges_from_python():
    p = duet.Planner(PLANNER)
    plant = Plant(p)
    _, outs = run(p, plant, 10**9, 40000)
    assert outs[-1]["verdict"] == "done", outs[-1]["log"]
    assert any("done in" in line for r in outs for line in r["log"])
    statuses = [r["status"] for r in outs if r["status"] is not None]
    assert statuses[-1]["state"] == "done"
    assert statuses[-2]["errors"][0]["error_norm"] < 2e-3


def test_a_snapshot_restores_the_run_exactly():
    p = duet.Planner(PLANNER)
    plant = Plant(p)
    now, _ = run(p, plant, 10**9, 100)
    snap, saved = p.state(), (plant.q.copy(), plant.qdot.copy(), plant.seq, plant.applied)
    _, first = run(p, plant, now, 300)
    p.restore(snap)
    plant.q, plant.qdot, plant.seq, plant.applied = saved[0].copy(), saved[1].copy(), saved[2], saved[3]
    _, again = run(p, plant, now, 300)
    assert len(first) == len(again)
    for a, b in zip(first, again):
        assert a["commands"].keys() == b["commands"].keys()
        for k in a["commands"]:
            assert np.array_equal(a["commands"][k]["qdot"], b["commands"][k]["qdot"])
            assert a["commands"][k]["header"]["seq"] == b["commands"][k]["header"]["seq"]


def test_a_bad_state_is_refused_as_over_dds():
    p = duet.Planner(PLANNER)
    plant = Plant(p)
    s = plant.state(10**9)
    s["q"] = np.full(7, np.nan)
    r = p.step(10**9, 10**9, {plant.name: s})
    assert r["commands"] == {} or all(not np.any(c["qdot"]) for c in r["commands"].values())
    assert r["status"]["state"] == "stale" and "rejected" in r["status"]["reason"], r["status"]
    with pytest.raises(ValueError, match="not one of the planner's"):
        p.step(10**9, 10**9, {"nobody": s})
