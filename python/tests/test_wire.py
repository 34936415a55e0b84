# SPDX-License-Identifier: Apache-2.0
"""duet.Participant on the wire, with other processes: Python → `duet topic echo` (the CLI in its own process),
Python commanding the real duet_arm (both vendors; and secured, with the identities `duet keys issue` makes),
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


ARM = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(DUET))), "components", "arm", "duet_arm")


def start_arm(tmp_path, backend, domain, enclave=None):
    """The real arm component (the LWR 4 on its sim driver, 1 kHz) in its own process."""
    env = dict(os.environ, DUET_DOMAIN=str(domain), DUET_DDS=backend, DUET_INTERFACE="lo")
    if enclave:
        env["DUET_SECURITY"] = enclave
    return subprocess.Popen([ARM, os.path.join(SOURCE, "config", "components", "kuka_arm.yaml")], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def drive_arm(p):
    """Reads the arm's state, commands joint 1 at 0.2 rad/s for 1 s (valid 100 ms each, as a planner would), and
    returns joint 1 before and after."""
    states = p.reader("duet/kuka/arm/state", "KinematicState")
    commands = p.writer("duet/kuka/arm/command", "JointVelocityCommand", qos="reliable")
    first = next(duet.samples(states, timeout_s=30), None)
    assert first is not None, "no state from the arm"
    assert duet.wait_matched(commands, 20), "the arm never read the commands"
    q0 = first["q"][0]
    for seq in range(1, 101):
        now = time.time_ns()
        assert commands.publish({"header": {"stamp_ns": now, "frame_id": "", "seq": seq}, "target": "arm",
                                 "qdot": np.array([0.2, 0, 0, 0, 0, 0, 0]), "valid_until_ns": now + 100_000_000, "cycle": seq})
        time.sleep(0.01)  # the command rate, not a synchronisation
    last = None
    for s in duet.samples(states, timeout_s=1):  # drain to the newest state
        last = s
        if s["header"]["stamp_ns"] > now + 50_000_000:
            break
    return q0, last["q"][0]


@pytest.mark.parametrize("backend,domain", CASES)
def test_a_python_commander_moves_a_cpp_arm(tmp_path, backend, domain):
    arm = start_arm(tmp_path, backend, domain)
    try:
        p = duet.Participant(domain, backend, interface="lo")
        q0, q1 = drive_arm(p)
        assert q1 - q0 == pytest.approx(0.2, abs=0.03), (q0, q1)
    finally:
        arm.terminate()
        out, _ = arm.communicate(timeout=20)
    assert arm.returncode == 0, out


def test_a_security_identity_works_as_for_the_cli(tmp_path):
    """A secured arm (its enclave from `duet keys issue`): Python with the planner's identity reads and commands it;
    a participant without one hears nothing of it."""
    ks = tmp_path / "keystore"
    dep = tmp_path / "pysec.yaml"
    dep.write_text("name: pysec\ndds: {domain: 226, backend: cyclonedds}\nsecurity: {keystore: keystore}\nhosts:\n  - name: h\n"
                   "    components:\n"
                   f"      - {{kind: arm, config: {os.path.join(SOURCE, 'config', 'components', 'kuka_arm.yaml')}}}\n"
                   f"      - {{kind: planner, config: {os.path.join(SOURCE, 'config', 'planner', 'kuka_setpoint.yaml')}}}\n")
    for args in (["keys", "init", str(ks), "--days", "2"], ["keys", "issue", str(ks), str(dep)]):
        r = subprocess.run([DUET] + args, capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
    arm = start_arm(tmp_path, "cyclonedds", 226, enclave=str(ks / "enclaves" / "pysec" / "arm"))
    try:
        secure = duet.Participant(226, "cyclonedds", interface="lo", identity=str(ks / "enclaves" / "pysec" / "planner"))
        q0, q1 = drive_arm(secure)
        assert q1 - q0 == pytest.approx(0.2, abs=0.03), (q0, q1)
        with pytest.raises(ValueError, match="missing"):
            duet.Participant(226, "cyclonedds", interface="lo", identity=str(tmp_path / "no_such_enclave"))
        # Without an identity (in a process of its own: Cyclone DDS fixes a domain's security per process).
        plain = subprocess.run([DUET, "topic", "echo", "duet/kuka/arm/state", "--count", "1", "--wait", "3", "--domain", "226",
                                "--backend", "cyclonedds"], capture_output=True, text=True, timeout=60)
        assert plain.returncode == 1 and "no writer of 'duet/kuka/arm/state' found" in plain.stderr, plain.stdout + plain.stderr
    finally:
        arm.terminate()
        out, _ = arm.communicate(timeout=20)
    assert arm.returncode == 0, out


def test_the_example_supervisor_echoes_and_commands_a_real_arm(tmp_path):
    arm = start_arm(tmp_path, "fastdds", 229)
    try:
        r = subprocess.run(["/usr/bin/python3", os.path.join(SOURCE, "examples", "command_arm.py"), "--robot", "kuka", "--joint", "2",
                            "--rate", "-0.3", "--seconds", "1", "--domain", "229", "--backend", "fastdds", "--interface", "lo"],
                           capture_output=True, text=True, timeout=90, env=dict(os.environ))
        assert r.returncode == 0, r.stdout + r.stderr
        assert "q[2] =" in r.stdout and "joint 2 moved -0.3" in r.stdout, r.stdout
    finally:
        arm.terminate()
        arm.communicate(timeout=20)
