# SPDX-License-Identifier: Apache-2.0
"""Duet from Python: dual quaternions (DQ), robots and their Jacobians, the cooperative dual task-space.

Names follow DQ Robotics where it has the concept (vec8, P, D, conj, translation, haminus8, fkm,
pose_jacobian); docs/python.md maps one to the other.
"""
from ._duet import *  # noqa: F401,F403
from ._duet import __doc__ as _core_doc  # noqa: F401
from .bag import Topic, read_bag  # noqa: F401
from .sim import read_status_csv, sim  # noqa: F401
from .wire import samples, task_event, wait_matched  # noqa: F401

__all__ = [n for n in dir() if not n.startswith("_")]
