"""Cold starts of the 3-D pure plane change (1 au circular -> 1 au circular inclined)."""

import math

import numpy as np
import pytest

from esail.constants import AU, DEG, MM_S2
from esail.transfer.spatial import circular_orbit, min_time_transfer_3d
from esail.transfer.spatial.symmetric import Midpoint, bisector_frame


def _solve(i_deg, a_mm):
    return min_time_transfer_3d(circular_orbit(AU), circular_orbit(AU, i_deg * DEG, 0.3), a_mm * MM_S2)


def test_bisector_frame_is_orthonormal_and_maps_planes():
    B = bisector_frame(10 * DEG, 0.3)
    assert np.allclose(B @ B.T, np.eye(3))
    for kind in ("antinode", "node"):
        A = Midpoint(kind, tuple(map(tuple, B))).mirror()
        z_dep = np.array([0.0, 0.0, 1.0])
        h_arr = circular_orbit(AU, 10 * DEG, 0.3).normal
        # the image of the departure plane is the arrival plane (normal up to sign)
        assert abs(abs(float((A @ z_dep) @ h_arr)) - 1.0) < 1e-12


@pytest.mark.parametrize("i_deg, a_mm, tof", [(10.0, 1.0, 366.89), (5.0, 1.0, 244.34)])
def test_plane_change_cold_start(i_deg, a_mm, tof):
    res = _solve(i_deg, a_mm)
    assert res.success, res.message
    assert abs(res.tof_days - tof) < 0.05


GRID_I = (5, 10, 20, 30, 45, 60, 90)
GRID_A = (0.3, 0.5, 1.0, 2.0)


@pytest.mark.slow
@pytest.mark.parametrize("a_mm", [
    pytest.param(0.3, marks=pytest.mark.xfail(strict=True, reason=(
        "issue 16, open: at 45-90 deg and 0.3 mm/s^2 the walks end on the budget (the smoothed detour passes "
        "the first kink) or, with 3x the budget, stall at nu1 = 38.6 where a stronger detour gets past; "
        "docs/transfer.md"))),
    *GRID_A[1:]])
def test_plane_change_grid(a_mm):
    tofs = []
    for i_deg in GRID_I:
        res = _solve(i_deg, a_mm)
        assert res.success, f"{i_deg} deg, {a_mm} mm/s^2: {res.message}"
        tofs.append(res.tof_days)
    assert all(b > a for a, b in zip(tofs, tofs[1:])), tofs
