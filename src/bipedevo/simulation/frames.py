"""The upper body's attitude on a free base, one scalar routine for both episode loops.

The NumPy loop calls `attitudes` over its rows and the compiled loop `attitude` per robot: one
compiled routine, so that both read the same bits (NumPy's vectorised arctan2 need not round as
the scalar one does). Not cached on disk here: the compiled loop inlines `attitude`, and the
engine's cache folder is named by a digest that covers this file (engine/native.py).
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(nogil=True, inline="always")
def attitude(qw: float, qx: float, qy: float, qz: float) -> tuple[float, float, float]:
    """(roll, pitch, uprightness) of a body of orientation quaternion q: the angles of its z axis
    from the vertical, about x (positive: the top leans toward -y, to the right) and about y
    (positive: it leans toward +x, forward, as the planar models' pitch), and the cosine of its
    whole tilt."""
    zx = 2.0 * (qx * qz + qw * qy)
    zy = 2.0 * (qy * qz - qw * qx)
    zz = 1.0 - 2.0 * (qx * qx + qy * qy)
    return math.atan2(-zy, zz), math.atan2(zx, zz), zz


@numba.njit(nogil=True)
def attitudes(quat: np.ndarray) -> np.ndarray:
    """attitude() of each row of quat (n, 4): (n, 3) roll, pitch, uprightness."""
    out = np.empty((quat.shape[0], 3))
    for i in range(quat.shape[0]):
        roll, pitch, up = attitude(quat[i, 0], quat[i, 1], quat[i, 2], quat[i, 3])
        out[i, 0] = roll
        out[i, 1] = pitch
        out[i, 2] = up
    return out
