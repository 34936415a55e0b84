# SPDX-License-Identifier: Apache-2.0
"""duet.DQ against the algebra's own definitions: the Hamilton matrices, the unit norm, log/exp, translation."""
import math
import pickle

import numpy as np
import pytest

import duet


def random_unit(rng):
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    r = duet.rotation_about(rng.uniform(-3, 3), axis)
    t = duet.DQ([0, *rng.normal(size=3)])
    return duet.from_rotation_translation(r, t)


def test_product_is_the_hamilton_matrices_times_vec8():
    rng = np.random.default_rng(1)
    for _ in range(50):
        a, b = duet.DQ(rng.normal(size=8)), duet.DQ(rng.normal(size=8))
        ab = (a * b).vec8()
        assert np.allclose(ab, duet.hamiplus8(a) @ b.vec8(), atol=1e-12)
        assert np.allclose(ab, duet.haminus8(b) @ a.vec8(), atol=1e-12)


def test_unit_dual_quaternions_have_unit_norm_and_conjugate_inverse():
    rng = np.random.default_rng(2)
    for _ in range(50):
        x = random_unit(rng)
        assert x.is_unit()
        assert np.allclose(duet.norm(x).vec8(), [1, 0, 0, 0, 0, 0, 0, 0], atol=1e-12)
        assert np.allclose((x * duet.conj(x)).vec8(), [1, 0, 0, 0, 0, 0, 0, 0], atol=1e-12)


def test_translation_and_rotation_are_recovered():
    r = duet.rotation_about(0.7, [0.0, 0.0, 1.0])
    t = duet.DQ([0, 0.1, -0.2, 0.3])
    x = duet.from_rotation_translation(r, t)
    assert np.allclose(duet.translation(x).vec4(), [0, 0.1, -0.2, 0.3], atol=1e-12)
    assert np.allclose(duet.rotation(x).vec4(), [math.cos(0.35), 0, 0, math.sin(0.35)], atol=1e-12)
    assert x.rotation_angle() == pytest.approx(0.7)


def test_exp_of_log_is_the_identity_map_and_pow_halves_decompositionally():
    # The thesis's log is ½(φ n + ε p) (translation p, not the screw's), so x^t rotates by tφ and translates by t p:
    # two halves compose back under the decompositional product, not under the plain one.
    rng = np.random.default_rng(3)
    for _ in range(50):
        x = random_unit(rng)
        assert np.allclose(duet.exp(duet.log(x)).vec8(), x.vec8(), atol=1e-10)
        h = duet.pow(x, 0.5)
        assert np.allclose(duet.dec_mul(h, h).vec8(), x.vec8(), atol=1e-10)
        assert np.allclose(duet.translation(h).vec4(), 0.5 * duet.translation(x).vec4(), atol=1e-12)


def test_numpy_and_pickle_round_trip():
    x = duet.DQ(np.arange(1.0, 9.0))
    assert np.array_equal(np.asarray(x), np.arange(1.0, 9.0))
    assert pickle.loads(pickle.dumps(x)) == x
    assert (2.0 * x).vec8()[7] == 16.0
    assert np.allclose((x / 2.0).vec8(), np.arange(1.0, 9.0) / 2)
    assert duet.i_ * duet.j_ == duet.k_
    assert (duet.E_ * duet.E_).vec8().tolist() == [0.0] * 8


def test_a_wrong_number_of_coefficients_is_a_clear_error():
    with pytest.raises(ValueError, match="expected 8"):
        duet.DQ([1.0, 2.0, 3.0])
