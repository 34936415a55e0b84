# SPDX-License-Identifier: Apache-2.0
"""duet.Robot and the cooperative dual task-space, against finite differences and against one another."""
import os

import numpy as np
import pytest

import duet

SOURCE = os.environ.get("DUET_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
LWR4 = os.path.join(SOURCE, "config", "robots", "kuka_lwr4.yaml")


def numerical_jacobian(f, q, h=1e-6):
    cols = []
    for i in range(len(q)):
        dq = np.zeros(len(q))
        dq[i] = h
        cols.append((f(q + dq) - f(q - dq)) / (2 * h))
    return np.stack(cols, axis=1)


@pytest.fixture(scope="module")
def lwr4():
    return duet.load_robot(LWR4)


def test_the_lwr4_loads_with_its_joints_and_limits(lwr4):
    assert lwr4.dof == 7
    assert len(lwr4.joint_names) == 7
    assert np.all(lwr4.lower_limits < lwr4.upper_limits)
    assert np.all(lwr4.velocity_limits > 0)


def test_pose_jacobian_matches_finite_differences(lwr4):
    rng = np.random.default_rng(4)
    for _ in range(10):
        q = rng.uniform(-1.5, 1.5, size=7)
        J = lwr4.pose_jacobian(q)
        J_fd = numerical_jacobian(lambda v: lwr4.fkm(v).vec8(), q)
        assert J.shape == (8, 7)
        assert np.allclose(J, J_fd, atol=1e-8)


def test_task_jacobians_match_finite_differences(lwr4):
    q = np.array([0.1, 0.5, -0.3, 1.1, 0.2, -0.7, 0.4])
    x, J = lwr4.fkm(q), lwr4.pose_jacobian(q)
    Jt = duet.translation_jacobian(J, x)
    assert np.allclose(Jt, numerical_jacobian(lambda v: duet.translation(lwr4.fkm(v)).vec4(), q), atol=1e-8)
    Jd = duet.distance_jacobian(J, x)
    dist2 = lambda v: np.array([np.sum(duet.translation(lwr4.fkm(v)).vec3() ** 2)])
    assert np.allclose(Jd, numerical_jacobian(dist2, q), atol=1e-8)


def test_the_line_jacobian_matches_finite_differences(lwr4):
    q = np.array([0.1, 0.5, -0.3, 1.1, 0.2, -0.7, 0.4])
    x, J = lwr4.fkm(q), lwr4.pose_jacobian(q)
    for axis in ([0, 0, 1], [1, 0, 0], [0.3, -0.2, 0.9]):
        line = duet.frame_line(x, axis)
        assert abs(np.linalg.norm(line.vec8()[:4]) - 1) < 1e-12
        Jl = duet.line_jacobian(J, x, axis)
        assert Jl.shape == (8, 7)
        assert np.allclose(Jl, numerical_jacobian(lambda v: duet.frame_line(lwr4.fkm(v), axis).vec8(), q), atol=1e-8)
    assert duet.frame_line(x) == duet.frame_line(x, [0, 0, 2])  # z by default, any length
    with pytest.raises(ValueError, match="axis"):
        duet.line_jacobian(J, x, [0, 0, 0])
    with pytest.raises(ValueError, match="axis"):
        duet.frame_line(x, [np.nan, 0, 1])


def test_fkm_and_jacobian_in_one_call_equals_the_two_calls(lwr4):
    q = np.array([0.1, 0.5, -0.3, 1.1, 0.2, -0.7, 0.4])
    x, J = lwr4.fkm_and_jacobian(q)
    assert x == lwr4.fkm(q) and np.array_equal(J, lwr4.pose_jacobian(q))
    with pytest.raises(ValueError, match="expected 7"):
        lwr4.fkm_and_jacobian(q[:3])


def test_batches_equal_one_configuration_at_a_time(lwr4):
    rng = np.random.default_rng(5)
    Q = rng.uniform(-2, 2, size=(200, 7))
    X = lwr4.fkm_batch(Q)
    X2, J = lwr4.fkm_and_jacobian_batch(Q)
    assert X.shape == (200, 8) and J.shape == (200, 8, 7)
    for i in (0, 57, 199):
        assert np.array_equal(X[i], lwr4.fkm(Q[i]).vec8())
        assert np.array_equal(X2[i], X[i])
        assert np.array_equal(J[i], lwr4.pose_jacobian(Q[i]))


def test_cdts_jacobians_match_finite_differences(lwr4):
    # Two LWR 4 side by side over one 14-joint vector: each Jacobian embedded with zeros for the other arm.
    right = duet.load_robot(LWR4)
    right.base = duet.from_rotation_translation(duet.DQ([1.0]), duet.DQ([0, 0, -0.6, 0]))

    def arms(v):
        return lwr4.fkm(v[:7]), right.fkm(v[7:])

    def task(v):
        x1, x2 = arms(v)
        return duet.relative_pose(x1, x2).vec8(), duet.absolute_pose(x1, x2).vec8()

    q = np.array([0.3, 0.6, -0.2, -1.2, 0.1, 0.8, 0.0, -0.3, 0.7, 0.2, -1.0, -0.1, 0.6, 0.2])
    x1, x2 = arms(q)
    J1 = np.hstack([lwr4.pose_jacobian(q[:7]), np.zeros((8, 7))])
    J2 = np.hstack([np.zeros((8, 7)), right.pose_jacobian(q[7:])])
    c = duet.cdts(x1, J1, x2, J2)
    assert np.allclose(c["x_r"].vec8(), task(q)[0], atol=1e-12)
    assert np.allclose(c["J_r"], numerical_jacobian(lambda v: task(v)[0], q), atol=1e-7)
    assert np.allclose(c["J_a"], numerical_jacobian(lambda v: task(v)[1], q), atol=1e-7)


def test_bad_input_is_a_clear_error(lwr4, tmp_path):
    with pytest.raises(ValueError, match="7"):
        lwr4.fkm(np.zeros(6))
    with pytest.raises(ValueError, match=r"\(N × 7\)"):
        lwr4.fkm_batch(np.zeros((3, 6)))
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nmodel: dh\n")
    with pytest.raises(ValueError, match="bad.yaml"):
        duet.load_robot(str(bad))
    with pytest.raises(ValueError, match="columns"):
        duet.cdts(duet.DQ([1.0]), np.zeros((8, 3)), duet.DQ([1.0]), np.zeros((8, 4)))


def test_a_whole_body_composes_base_torso_and_arms():
    body = duet.load_body(os.path.join(SOURCE, "config", "robots", "assist_robot.yaml"))
    nb, nt, nl, nr = body.base_dof, body.torso_dof, body.left.dof, body.right.dof
    assert body.dof == nb + nt + nl + nr
    rng = np.random.default_rng(6)
    torso, left, right = rng.uniform(-0.5, 0.5, nt), rng.uniform(-1, 1, nl), rng.uniform(-1, 1, nr)
    base = np.array([0.2, -0.1, 0.3])
    k = body.evaluate(base=base, torso=torso, left=left, right=right)
    assert k["J_r"].shape == (8, body.dof)
    # The trunk (base and torso) cannot change the relative pose: its columns of J_r vanish.
    assert np.allclose(k["J_r"][:, : nb + nt], 0, atol=1e-12)
    # Joint columns (torso and arms) of J_a against central differences of x_a.
    def x_a(v):
        return body.evaluate(base=base, torso=v[:nt], left=v[nt:nt + nl], right=v[nt + nl:])["x_a"].vec8()
    v = np.concatenate([torso, left, right])
    assert np.allclose(k["J_a"][:, nb:], numerical_jacobian(x_a, v), atol=1e-7)
    with pytest.raises(ValueError, match="left"):
        body.evaluate(base=base, torso=torso, left=left[:-1], right=right)
