# SPDX-License-Identifier: Apache-2.0
"""Unit dual quaternions as `duet bag export` writes them (dicts w x y z dw dx dy dz), for the plot scripts."""


def qmul(a, b):
    """Hamilton product of quaternions (w, x, y, z)."""
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


def as_tuple(x):
    """(w, x, y, z, w', x', y', z') of an exported dual quaternion (a tuple passes through)."""
    if isinstance(x, dict):
        return (x["w"], x["x"], x["y"], x["z"], x["dw"], x["dx"], x["dy"], x["dz"])
    return tuple(x)


def dq_mul(a, b):
    """(P_a + ε D_a)(P_b + ε D_b) = P_a P_b + ε (P_a D_b + D_a P_b)."""
    a, b = as_tuple(a), as_tuple(b)
    pa, da, pb, db = a[:4], a[4:], b[:4], b[4:]
    return qmul(pa, pb) + tuple(u + v for u, v in zip(qmul(pa, db), qmul(da, pb)))


def translation(x):
    """t = 2 D P* of a unit dual quaternion, as [x, y, z]."""
    x = as_tuple(x)
    t = qmul(x[4:], (x[0], -x[1], -x[2], -x[3]))
    return [2 * t[1], 2 * t[2], 2 * t[3]]
