"""A departure and an arrival both fixed: the smallest a_c that makes them (spatial/fixed_dates.py)."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from esail.constants import DAY, MM_S2
from esail.errors import InputError
from esail.transfer.spatial import fixed_dates as fd
from esail.transfer.spatial.missions import departure_epoch

ROOT = Path(__file__).resolve().parents[2]
DEP, ARR = "2032-03-01", "2034-06-01"
SPAN = departure_epoch(ARR) - departure_epoch(DEP)


class _Fake:
    """A stand-in for a body transfer whose minimum time is T(a_c) = 900 d (1 mm/s^2 / a_c)^0.6."""

    limit = 11 * MM_S2                          # "does not converge" above this a_c

    def __init__(self, a_c, guess):
        self.a_c, self.guess = a_c, guess
        self.success = a_c < self.limit
        self.tof = 900.0 * DAY * (MM_S2 / a_c) ** 0.6 if self.success else math.nan

    def carry(self):
        return ("z", self.a_c)


@pytest.fixture
def fake(monkeypatch):
    calls = []

    def body_transfer(dep, tgt, epoch, a_c, model, guess=None, **kw):
        calls.append((a_c, guess))
        return _Fake(a_c, guess)

    monkeypatch.setattr("esail.transfer.spatial.missions.body_transfer", body_transfer)
    return calls


def _exact_a_req(span):
    return MM_S2 * (900.0 * DAY / span) ** (1 / 0.6)


@pytest.mark.parametrize("a_c_mm_s2", [0.3, 1.0, 3.0])
def test_the_root_is_found_from_either_side(fake, a_c_mm_s2):
    r = fd.required_acceleration("earth", "mars", DEP, ARR, a_c_mm_s2 * MM_S2)
    want = _exact_a_req(SPAN)
    # the root to the arrival tolerance (60 s), through dT/dln(a_c) = -0.6 T
    assert r.a_req == pytest.approx(want, rel=2 * fd.TOLERANCE / (0.6 * SPAN))
    assert abs(r.transfer.tof - SPAN) <= fd.TOLERANCE
    assert r.status == (fd.FixedDatesStatus.OK if a_c_mm_s2 * MM_S2 >= want else fd.FixedDatesStatus.INSUFFICIENT)
    assert r.success == (r.status == fd.FixedDatesStatus.OK)
    assert r.throttle == pytest.approx(r.a_req / (a_c_mm_s2 * MM_S2))
    # every solve after the first starts from a converged neighbour, the nearest in ln a_c
    assert fake[0][1] is None and all(g is not None for _, g in fake[1:])
    assert r.solves == len(fake) and np.all(np.isfinite(r.flight_times))


def test_too_short_below_range_and_not_converged(fake, monkeypatch):
    # 10 days apart: even 10 mm/s^2 cannot
    r = fd.required_acceleration("earth", "mars", DEP, "2032-03-11", 1.0 * MM_S2)
    assert r.status == fd.FixedDatesStatus.TOO_SHORT and not r.success and r.transfer is None
    assert r.accelerations[-1] == pytest.approx(fd.A_C_RANGE[1])
    monkeypatch.setattr(_Fake, "limit", 8 * MM_S2)
    r = fd.required_acceleration("earth", "mars", DEP, "2032-03-11", 1.0 * MM_S2)
    assert r.status == fd.FixedDatesStatus.NOT_CONVERGED and not r.success
    # 18 years apart: even the smallest a_c searched (here 0.1 mm/s^2: 9.8 years) arrives early
    monkeypatch.setattr(fd, "A_C_RANGE", (0.1 * MM_S2, 10 * MM_S2))
    r = fd.required_acceleration("earth", "mars", DEP, "2049-12-01", 1.0 * MM_S2)
    assert r.status == fd.FixedDatesStatus.BELOW_RANGE and "below the range" in r.message
    assert r.accelerations[-1] == pytest.approx(fd.A_C_RANGE[0])


def test_bad_input_names_the_parameter():
    with pytest.raises(InputError, match="arrival_date = '2031-01-01': must come after"):
        fd.required_acceleration("earth", "mars", DEP, "2031-01-01", MM_S2)
    with pytest.raises(InputError, match="a_c"):
        fd.required_acceleration("earth", "mars", DEP, ARR, 20 * MM_S2)
    with pytest.raises(InputError, match="steps"):
        fd.required_acceleration("earth", "mars", DEP, ARR, MM_S2, steps=0)


@pytest.mark.slow  # about six rendezvous solves: 20-60 s
def test_fixed_dates_example_arrives_on_the_date_with_the_throttled_sail(tmp_path, capsys):
    from esail.bodies import BodyTrajectory
    from esail.ccsds import read_oem
    from esail.cli import main
    from esail.scales import HELIO

    out = tmp_path / "fd"
    assert main(["transfer", str(ROOT / "examples" / "transfer_fixed_dates.toml"), "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    search = s["fixed_dates_search"]
    assert search["status"] == "OK" and search["required_a_c_mm_s2"] < 1.2
    assert search["throttle"] == pytest.approx(search["required_a_c_mm_s2"] / 1.2)
    oem = read_oem(out / "trajectory.oem")
    assert abs(oem.epochs[-1] - departure_epoch(ARR)) <= fd.TOLERANCE
    want = BodyTrajectory("mars", 0.0).state_si(oem.epochs[-1] / HELIO.time)
    assert np.linalg.norm(oem.states[-1, :3] - want[:3]) < 1e3
    assert np.linalg.norm(oem.states[-1, 3:] - want[3:]) < 1e-3
    rows = [line.split(",") for line in (out / "attitude.csv").read_text().splitlines()
            if line and not line.startswith("#")]
    tau = np.array([float(r[3]) for r in rows[1:]])
    assert tau.max() == pytest.approx(search["throttle"]) and tau.min() >= 0.0
    # a smaller sail than a_req: one line, exit 1, nothing written
    small = tmp_path / "small.toml"
    small.write_text((ROOT / "examples" / "transfer_fixed_dates.toml").read_text().replace("1.2 ", "1.0 "))
    never = tmp_path / "never"
    assert main(["transfer", str(small), "--out", str(never)]) == 1
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(err) == 1 and "INSUFFICIENT" in err[0] and "needs a_c" in err[0], err
    assert not never.exists()
