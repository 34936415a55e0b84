# SPDX-License-Identifier: Apache-2.0
"""duet.Participant on the wire, with other processes: Python → `duet topic echo` (the CLI in its own process),
a canonical publisher process (duet_mw_peer) → Python, and Python → Python across the two vendors.
Domains 226 (Cyclone DDS) and 229 (Fast DDS); loopback only (ctest sets DUET_INTERFACE=lo)."""
import json
import os
import subprocess
import time

import numpy as np
import pytest

import duet

SOURCE = os.environ.get("DUET_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
DUET = os.environ.get("DUET_BINARY", os.path.join(SOURCE, "build", "tools", "duet", "duet"))
PEER = os.path.join(os.path.dirname(os.path.dirname(DUET)), "..", "libs", "middleware", "duet_mw_peer")
CASES = [("cyclonedds", 226), ("fastdds", 229)]


def state(seq):
    x = duet.from_rotation_translation(duet.rotation_about(0.3, [0.0, 0.0, 1.0]), duet.DQ([0, 0.1, 0.2, 0.3]))
    return {"header": {"stamp_ns": 1000 + seq, "frame_id": "world", "seq": seq}, "subsystem": "arm", "pose": x,
            "jacobian": np.arange(56.0), "q": np.linspace(-1, 1, 7), "qdot": np.zeros(7), "joint_names": [f"j{i}" for i in range(7)],
            "applied_cycle": seq}


@pytest.mark.parametrize("backend,domain", CASES)
def test_a_python_writer_is_read_by_the_cli(backend, domain):
    topic = "duet/pytest/arm/state"
    echo = subprocess.Popen([DUET, "topic", "echo", topic, "--count", "3", "--json", "--wait", "20", "--domain", str(domain),
                             "--backend", backend], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        p = duet.Participant(domain, backend, interface="lo")
        w = p.writer(topic, "KinematicState", qos="reliable")
        assert duet.wait_matched(w, 20), "the CLI's reader never matched"
        lines = []
        seq = 0
        deadline = time.monotonic() + 30
        while echo.poll() is None and time.monotonic() < deadline:
            seq += 1
            assert w.publish(state(seq))
            time.sleep(0.05)
        out, err = echo.communicate(timeout=10)
        assert echo.returncode == 0, err
        lines = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
        assert len(lines) == 3, out
        m = lines[0].get("message", lines[0])
        assert m["subsystem"] == "arm" and m["joint_names"][6] == "j6"
        assert m["q"][0] == -1.0 and m["jacobian"][55] == 55.0
    finally:
        if echo.poll() is None:
            echo.kill()


@pytest.mark.parametrize("backend,domain", CASES)
def test_a_publisher_process_is_read_by_python(backend, domain):
    topic = "duet/pytest/peer/state"
    p = duet.Participant(domain, backend, interface="lo")
    r = p.reader(topic, "KinematicState")
    peer = subprocess.Popen([PEER, "pub", "--backend", backend, "--domain", str(domain), "--topic", topic, "--type", "KinematicState",
                             "--count", "1000000", "--period-us", "2000", "--qos", "reliable", "--interface", "lo", "--timeout-s", "60"],
                            stdout=subprocess.PIPE, text=True)
    try:
        got = []
        for s in duet.samples(r, timeout_s=20):
            got.append(s)
            if len(got) == 20:
                break
        assert len(got) == 20
        seqs = [s["header"]["seq"] for s in got]
        assert all(b > a for a, b in zip(seqs, seqs[1:])), seqs
        assert isinstance(got[0]["pose"], duet.DQ)
        assert isinstance(got[0]["q"], np.ndarray)
        assert {e["topic"] for e in p.topics() if e["writer"]} >= {topic}
    finally:
        peer.kill()
        peer.wait()


def test_python_to_python_across_the_vendors_is_exact():
    domain = 226
    a = duet.Participant(domain, "cyclonedds", interface="lo")
    b = duet.Participant(domain, "fastdds", interface="lo")
    w = a.writer("duet/pytest/cross/state", "KinematicState")
    r = b.reader("duet/pytest/cross/state", "KinematicState", qos="reliable")
    assert duet.wait_matched(w, 20) and duet.wait_matched(r, 20)
    sent = state(7)
    assert w.publish(sent)
    got = next(duet.samples(r, timeout_s=20))
    assert got["pose"] == sent["pose"]
    assert np.array_equal(got["jacobian"], sent["jacobian"]) and np.array_equal(got["q"], sent["q"])
    assert got["joint_names"] == sent["joint_names"] and got["applied_cycle"] == 7


def test_bad_samples_and_names_are_clear_errors():
    p = duet.Participant(226, "cyclonedds", interface="lo")
    w = p.writer("duet/pytest/bad/state", "KinematicState")
    with pytest.raises(ValueError, match="no field 'posture'"):
        w.publish({"posture": 1})
    with pytest.raises(ValueError, match="header.seq"):
        w.publish({"header": {"seq": "one"}})
    with pytest.raises(ValueError, match="not a Duet type"):
        p.reader("duet/pytest/bad/x", "Kinematic")
    with pytest.raises(ValueError, match="qos"):
        p.writer("duet/pytest/bad/y", "TaskEvent", qos="fast")
