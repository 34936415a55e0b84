# SPDX-License-Identifier: Apache-2.0
"""duet.sim and duet.read_bag against the CLI: the same status CSV bytes as `duet sim`, the same decoded
samples as `duet bag export`, and the broom's two laws side by side."""
import json
import os
import subprocess

import numpy as np
import pytest

import duet

SOURCE = os.environ.get("DUET_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
DUET = os.environ.get("DUET_BINARY", os.path.join(SOURCE, "build", "tools", "duet", "duet"))


def deployment(name):
    return os.path.join(SOURCE, "deployments", name + ".yaml")


def test_sim_gives_the_cli_status_csv_byte_for_byte(tmp_path):
    run = duet.sim(deployment("kuka_setpoint"), seed=3, out_dir=str(tmp_path / "py"))
    assert run["exit_code"] == 0, run["log"]
    assert list(run["status"]) == ["planner"]
    s = run["status"]["planner"]
    assert s["state"][-1] == "done"
    assert s["x_r"].shape == (len(s["t_s"]), 8)
    assert np.all(np.diff(s["t_s"]) > 0)
    cli = subprocess.run([DUET, "sim", deployment("kuka_setpoint"), "--until-task-done", "--seed", "3", "--out",
                          str(tmp_path / "cli")], capture_output=True, text=True, timeout=600)
    assert cli.returncode == 0, cli.stderr
    with open(tmp_path / "cli" / "planner_status.csv") as f:
        assert f.read() == s["csv"]


def test_the_broom_holds_its_grasp_under_the_prioritized_law_only():
    # Thesis examples 3.4-3.5 from Python: the relative translation's peak deviation during the sweep.
    peak = {}  # from the first "running" status of the sweep (before it, x_r is not yet measured)
    for law in ("augmented", "prioritized"):
        run = duet.sim(deployment("broom_" + law))
        assert run["exit_code"] == 0, run["log"]
        s = run["status"]["planner"]
        sweep = [i for i, (p, st) in enumerate(zip(s["phase"], s["state"])) if p == "sweep" and st == "running"]
        assert sweep, set(s["phase"])
        xr = s["x_r"][sweep]
        t = np.array([duet.translation(duet.DQ(v)).vec3() for v in xr])
        peak[law] = np.max(np.linalg.norm(t - t[0], axis=1))
    assert peak["prioritized"] * 10 < peak["augmented"], peak


def test_read_bag_decodes_what_bag_export_decodes(tmp_path):
    rec = tmp_path / "run.mcap"
    run = duet.sim(deployment("kuka_setpoint"), seed=1, record=str(rec), duration_s=3, until_task_done=False)
    assert os.path.getsize(rec) > 0, run["log"]
    bag = duet.read_bag(str(rec))
    state = next(t for n, t in bag.items() if n.endswith("/state"))
    assert state.type == "duet::msg::KinematicState"
    poses = state["pose"]
    assert poses.shape == (len(state), 8)
    assert np.allclose(np.linalg.norm(poses[:, :4], axis=1), 1.0, atol=1e-9)
    assert np.all(np.diff(state["header.seq"]) == 1)
    assert state["q"].shape == (len(state), 7)
    cli = subprocess.run([DUET, "bag", "export", str(rec), "--topics", state.name], capture_output=True, text=True, timeout=120)
    assert cli.returncode == 0, cli.stderr
    lines = [json.loads(line) for line in cli.stdout.splitlines()]
    assert [line["message"] for line in lines] == state.messages
    assert [line["log_time"] for line in lines] == state.log_time.tolist()


def test_events_are_raised_at_their_simulated_time_and_recorded(tmp_path):
    rec = tmp_path / "run.mcap"
    run = duet.sim(deployment("kuka_setpoint"), record=str(rec), events=[(0.5, "mark"), "1.25:planner/mark2"])
    assert run["exit_code"] == 0, run["log"]
    assert "t=    0.500 INFO planner: event 'mark'" in run["log"]
    assert "t=    1.250 INFO planner: event 'mark2'" in run["log"]
    events = duet.read_bag(str(rec))["duet/kuka/planner/event"]
    assert [m["name"] for m in events.messages] == ["mark", "mark2"]
    with pytest.raises(ValueError, match="expected T:NAME"):
        duet.sim(deployment("kuka_setpoint"), events=["mark"])


def test_bad_files_are_clear_errors(tmp_path):
    with pytest.raises(ValueError, match="nope.yaml"):
        duet.sim(str(tmp_path / "nope.yaml"))
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"not an mcap file at all")
    with pytest.raises(Exception, match="bad.mcap"):
        duet.read_bag(str(bad))


def test_the_readme_snippet_runs(capsys):
    """The README's Python snippet, as written, from the checkout's root."""
    with open(os.path.join(SOURCE, "README.md")) as f:
        text = f.read()
    snippet = text.split("```python\n", 1)[1].split("```", 1)[0]
    cwd = os.getcwd()
    os.chdir(SOURCE)
    try:
        exec(compile(snippet, "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
    code, t_end, _ = capsys.readouterr().out.split()
    assert code == "0" and float(t_end) > 3.0
