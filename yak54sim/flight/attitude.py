"""Quaternion to roll, pitch, yaw (ZYX Euler angles), through the direction cosine matrix.

A unit quaternion q = (w, x, y, z) rotating body (FRD) vectors into NED, as PX4 logs
``vehicle_attitude.q`` and ArduPilot its ``Q1..Q4``. The rotation matrix R (body to NED) has
R[2,1] = 2(yz + wx), R[2,2] = 1 - 2(x^2 + y^2), R[2,0] = 2(xz - wy), R[1,0] = 2(xy + wz),
R[0,0] = 1 - 2(y^2 + z^2), and the 3-2-1 angles are phi = atan2(R[2,1], R[2,2]),
theta = -asin(R[2,0]), psi = atan2(R[1,0], R[0,0]). The quaternion is normalized first (logged
quaternions carry rounding); the tests compare with pyulog's own helper.
"""

from __future__ import annotations

import numpy as np


def euler_from_quaternion(
    w: np.ndarray, x: np.ndarray, y: np.ndarray, z: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(roll, pitch, yaw) in radians; yaw in (-pi, pi]."""
    q = np.vstack([np.asarray(v, dtype=float) for v in (w, x, y, z)])
    norm = np.linalg.norm(q, axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        w, x, y, z = q / np.where(norm > 0.0, norm, np.nan)
    r20 = 2.0 * (x * z - w * y)
    r21 = 2.0 * (y * z + w * x)
    r22 = 1.0 - 2.0 * (x * x + y * y)
    r10 = 2.0 * (x * y + w * z)
    r00 = 1.0 - 2.0 * (y * y + z * z)
    roll = np.arctan2(r21, r22)
    pitch = -np.arcsin(np.clip(r20, -1.0, 1.0))
    yaw = np.arctan2(r10, r00)
    return roll, pitch, yaw
