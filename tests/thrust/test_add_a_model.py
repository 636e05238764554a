"""The checklist "Add a thrust model" (docs/extending.md) on a minimal example model.

The model is defined here, with one option of its own, and registered with ``register``; it then
works through ``get_model``, the scenario ``[model]`` table, ``esail thrust`` and the ``thrust``
sweep target, with nothing else edited. The registry is restored afterwards.
"""

import csv
from typing import ClassVar

import numpy as np
import pytest

from esail.cli import main
from esail.errors import InputError
from esail.params import Quantity
from esail.scenario import ScenarioError, parse_scenario
from esail.thrust import REGISTRY, ThrustModel, get_model, model_names, register
from esail.thrust.models import check_option
from esail.thrust.cli import sync_model_options
from esail.thrust.scenario import refresh_model_options

TILT_DEG = Quantity("tilt", np.pi / 180, 0.0, 30.0, "deg", key="tilt_deg", doc="Example model: constant cone angle")


class TiltModel(ThrustModel):
    """Example: a constant cone angle whatever the pitch, magnitude independent of attitude.

    Parameters
    ----------
    a_c : float
        Characteristic acceleration [m/s^2].
    tilt : float
        Cone angle [rad], in [0, pi/6].
    """

    name = "tilt-example"
    label = "example: constant cone angle"
    source = "tests/thrust/test_add_a_model.py"
    OPTIONS: ClassVar[tuple[Quantity, ...]] = (TILT_DEG,)

    def __init__(self, a_c: float, tilt: float = 0.1) -> None:
        super().__init__(a_c)
        self.tilt = check_option(TILT_DEG, tilt, unit="rad")

    def params(self):
        return {**super().params(), "tilt": self.tilt}

    def _cone(self, alpha_n):
        return np.sign(alpha_n) * np.minimum(np.abs(alpha_n), self.tilt)

    def _gamma(self, alpha_n):
        return np.ones_like(alpha_n)


@pytest.fixture
def example_model():
    register(TiltModel)
    yield TiltModel
    REGISTRY.pop(TiltModel.name)
    refresh_model_options()
    sync_model_options()


def test_get_model(example_model):
    assert "tilt-example" in model_names()
    m = get_model("tilt-example", a_c=1e-3, tilt=np.radians(10))
    assert m.cone_angle(np.radians(40)) == pytest.approx(np.radians(10))
    assert m.cone_angle_max == pytest.approx(np.radians(10), rel=1e-6)
    with pytest.raises(InputError, match="tilt"):
        get_model("tilt-example", a_c=1e-3, tilt=1.0)


def test_scenario_table(example_model):
    spec = parse_scenario({"analysis": "thrust", "model": {"name": "tilt-example", "tilt_deg": 20.0}}, "test")
    assert spec.model.build().tilt == pytest.approx(np.radians(20))
    with pytest.raises(ScenarioError, match=r"model.tilt_deg = 40.0: outside the valid range \[0, 30\] deg"):
        parse_scenario({"analysis": "thrust", "model": {"name": "tilt-example", "tilt_deg": 40.0}}, "test")
    with pytest.raises(ScenarioError, match="tilt_deg is not an option of model 'refined'"):
        parse_scenario({"analysis": "thrust", "model": {"name": "refined", "tilt_deg": 4.0}}, "test")
    # the displaced-orbit analysis reads the same [model] table
    spec = parse_scenario({"analysis": "displaced", "model": {"name": "tilt-example", "tilt_deg": 20.0},
                           "orbit": {"r_au": 1.0, "psi_deg": 80.0, "type2": True}}, "test")
    assert spec.model.build().name == "tilt-example"


def test_command(example_model, tmp_path, capsys):
    s = tmp_path / "tilt.toml"
    s.write_text('analysis = "thrust"\n[model]\nname = "tilt-example"\ntilt_deg = 15\n')
    out = tmp_path / "out"
    assert main(["thrust", str(s), "--num", "7", "--out", str(out)]) == 0
    assert "largest cone angle 15.000 deg" in capsys.readouterr().out
    rows = [r for r in csv.reader(line for line in open(out / "thrust.csv") if not line.startswith("#"))]
    assert len(rows) == 1 + 7 and float(rows[-1][1]) == pytest.approx(15.0)
    assert main(["thrust", "--list-models"]) == 0
    assert "tilt-example" in capsys.readouterr().out
    assert main(["thrust", "--model", "tilt-example", "--tilt-deg", "12", "--num", "7", "--out", str(out)]) == 0
    assert "largest cone angle 12.000 deg" in capsys.readouterr().out
    assert main(["thrust", "--model", "tilt-example", "--tilt-deg", "35", "--out", str(tmp_path / "never")]) != 0
    assert "model.tilt_deg = 35.0: outside the valid range [0, 30] deg" in capsys.readouterr().err
    assert main(["thrust", "--help"]) == 0
    assert "--tilt-deg" in capsys.readouterr().out


def test_sweep_target(example_model):
    from esail.sweep import run_sweep

    spec = parse_scenario({"analysis": "sweep", "target": "thrust",
                           "fixed": {"model": "tilt-example", "tilt_deg": 12.0},
                           "grid": {"alpha_n_deg": [5.0, 45.0]}}, "test")
    target, design, fixed = spec.build()
    assert fixed["tilt"] == pytest.approx(np.radians(12))
    table = run_sweep(target.fn, design, fixed=fixed, workers=1, progress=False).table
    assert list(np.degrees(table["alpha"])) == pytest.approx([5.0, 12.0])
    with pytest.raises(ScenarioError, match=r"fixed.tilt_deg = 31.0: outside the valid range \[0, 30\] deg"):
        parse_scenario({"analysis": "sweep", "target": "thrust", "fixed": {"model": "tilt-example", "tilt_deg": 31.0},
                        "grid": {"alpha_n_deg": [5.0]}}, "test")


def test_registry_restored(capsys):
    assert "tilt-example" not in model_names()
    assert main(["thrust", "--help"]) == 0
    assert "--tilt-deg" not in capsys.readouterr().out
    with pytest.raises(ScenarioError, match="unknown key"):
        parse_scenario({"analysis": "thrust", "model": {"name": "refined", "tilt_deg": 4.0}}, "test")
