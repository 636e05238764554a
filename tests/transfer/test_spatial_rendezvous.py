"""Rendezvous and flyby with moving bodies (issue 17): boundary conditions, the cold start on real dates."""

from __future__ import annotations

import numpy as np
import pytest

from esail.constants import MM_S2
from esail.errors import InputError
from esail.scales import HELIO
from esail.transfer.hamiltonian import thrust_scale_nd
from esail.transfer.spatial.boundary import KeplerTrajectory, TargetArrival
from esail.transfer.spatial.laws import spatial_law
from esail.transfer.spatial.missions import body_transfer
from esail.transfer.spatial.orbits import planet_orbit
from esail.transfer.spatial.rendezvous import FlybyArrival, HyperbolicDeparture
from esail.transfer.spatial.shooting import SpatialProblem


def _problem(arrival_kind: str, v_inf: float) -> SpatialProblem:
    law, a_c = spatial_law("refined", None, 1.0 * MM_S2)
    x = planet_orbit("earth").state(0.3)
    dep = HyperbolicDeparture(tuple(x[:3]), tuple(x[3:]), v_inf)
    target = KeplerTrajectory(planet_orbit("mars"), 2.0)
    arr = TargetArrival(target) if arrival_kind == "rendezvous" else FlybyArrival(target, weight=0.6)
    return SpatialProblem(law, thrust_scale_nd(a_c, law.exponent, HELIO), dep, arr)


@pytest.mark.parametrize("arrival_kind, v_inf", [("rendezvous", 2000.0), ("flyby", 0.0), ("flyby", 1500.0)])
def test_jacobian_is_exact_with_excess_speed_and_flyby(arrival_kind: str, v_inf: float) -> None:
    """The excess velocity along lam_v0 and the flyby's conditions enter the exact Jacobian:
    checked against central differences of the residual."""
    prob = _problem(arrival_kind, v_inf)
    z = np.array([0.3, 0.9, 0.05, 0.6, 0.8, 0.02, np.log(9.0)])
    F, J, _ = prob.evaluate(z)
    fd = np.zeros_like(J)
    for j in range(len(z)):
        e = np.zeros(len(z))
        e[j] = 1e-6
        fd[:, j] = (prob.evaluate(z + e, False)[0] - prob.evaluate(z - e, False)[0]) / 2e-6
    assert np.allclose(J, fd, rtol=1e-5, atol=1e-6)


def test_earth_mars_rendezvous_on_a_real_date_meets_the_ephemeris(tmp_path) -> None:
    """A cold start on DE421 dates; the arrival state read back from the OEM file equals Mars's
    ephemeris state to 1 km and 1 mm/s (issue 17)."""
    from esail.bodies import BodyTrajectory
    from esail.ccsds import read_oem, write_oem

    res = body_transfer("earth", "mars", "2032-03-01", 1.0 * MM_S2)
    assert res.success, res.message
    assert 500.0 < res.tof_days < 1500.0
    h = res.transfer.history
    path = write_oem(tmp_path / "t.oem", res.departure_epoch + h.t, np.hstack([h.position, h.velocity]))
    back = read_oem(path)
    mars = BodyTrajectory("mars", 0.0).state_si(back.epochs[-1] / HELIO.time)
    assert np.linalg.norm(back.states[-1, :3] - mars[:3]) < 1e3
    assert np.linalg.norm(back.states[-1, 3:] - mars[3:]) < 1e-3
    earth = BodyTrajectory("earth", 0.0).state_si(back.epochs[0] / HELIO.time)
    assert np.linalg.norm(back.states[0, :3] - earth[:3]) < 1.0     # left with Earth's state (v_inf = 0)
    assert np.linalg.norm(back.states[0, 3:] - earth[3:]) < 1e-3
    assert res.summary()["arrival_date"].startswith("203")


def test_bad_inputs_are_one_clear_error() -> None:
    with pytest.raises(InputError, match="pluto2|unknown"):
        body_transfer("earth", "pluto2", "2032-03-01", MM_S2)
    with pytest.raises(InputError, match="date"):
        body_transfer("earth", "mars", "2032-13-45", MM_S2)
    with pytest.raises(InputError, match="2053|span"):
        body_transfer("earth", "mars", "2060-01-01", MM_S2)
    with pytest.raises(InputError, match="v_inf"):
        body_transfer("earth", "mars", "2032-03-01", MM_S2, v_inf=-1.0)
    with pytest.raises(InputError, match="same body"):
        body_transfer("earth", "earth", "2032-03-01", MM_S2)


def test_window_inputs_are_checked() -> None:
    from esail.transfer.spatial.window import launch_window

    with pytest.raises(InputError, match="after the start"):
        launch_window("earth", "mars", "2032-03-01", "2032-01-01", 4, MM_S2)
    with pytest.raises(InputError, match="dates"):
        launch_window("earth", "mars", "2032-01-01", "2032-03-01", 1, MM_S2)
    with pytest.raises(InputError, match="2053|span"):
        launch_window("earth", "mars", "2052-01-01", "2055-03-01", 4, MM_S2)
    with pytest.raises(InputError, match="time_limit: unknown option.*valid: v_inf, flyby, max_work, alpha_max"):
        launch_window("earth", "mars", "2032-01-01", "2032-03-01", 4, MM_S2, time_limit=10.0)
    with pytest.raises(InputError, match="max_work"):
        launch_window("earth", "mars", "2032-01-01", "2032-03-01", 4, MM_S2, max_work=0.0)


@pytest.mark.slow
def test_window_dates_continue_each_other() -> None:
    """Neighbouring dates start from each other (the chain's guess, rotated with the departure
    plane): every date converges and the flight time varies smoothly between them."""
    from esail.transfer.spatial.window import launch_window

    w = launch_window("earth", "mars", "2032-02-20", "2032-03-10", 4, MM_S2, refine=True)
    assert w.success and w.status == "ok", w.messages
    tof = w.tof / 86400.0
    assert np.all(np.abs(np.diff(tof)) < 0.05 * tof[:-1])
    assert "the guess given" in w.best.transfer.method or w.best.success
    assert w.best.tof <= np.nanmin(w.tof) * (1.0 + 1e-9)
    # without the refinement the best scanned date is solved again (its trajectory for the files)
    plain = launch_window("earth", "mars", "2032-02-20", "2032-03-10", 4, MM_S2, refine=False)
    i = int(np.nanargmin(plain.tof))
    assert plain.best.success and plain.best.tof == pytest.approx(plain.tof[i], rel=1e-9)
    assert plain.best.departure_epoch == pytest.approx(plain.epochs[i])
    assert len(w.table()["departure_date"]) == 4


def test_window_chains_cover_the_dates_in_order_and_share_short_scans():
    from esail.transfer.spatial.window import CHAIN_LENGTH, SPLIT_FROM, _chains

    for n in (2, 9, 10, 37, 100, 1001):
        chains = _chains(n)
        assert [i for c in chains for i in c] == list(range(n))
        assert max(len(c) for c in chains) <= CHAIN_LENGTH
        assert (len(chains) >= 2) == (n >= SPLIT_FROM)
        assert max(len(c) for c in chains) - min(len(c) for c in chains) <= 1     # balanced
