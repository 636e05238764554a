"""What ``esail <command>`` loads at start-up (issue 18: ``esail transfer`` end to end under 2.5 s).

A command imports its own analysis's module and no other command's; a scenario is validated by
its own model; a transfer's figures need matplotlib but not the thrust tables (scipy.optimize).
The timings themselves are measured by bench/bench_cli.py, not here.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from esail.cli import cli
from esail.errors import InputError
from esail.registry import analyses

OTHER_COMMANDS = {f"esail.{name}.cli" for name in analyses() if name != "transfer"} | {"esail.sweep.cli"}


def _modules_after(code: str) -> set[str]:
    out = subprocess.run([sys.executable, "-c", code + "\nimport sys\nprint('\\n'.join(sys.modules))"],
                         capture_output=True, text=True, check=True)
    return set(out.stdout.split())


def test_transfer_loads_no_other_command_nor_other_scenario_model() -> None:
    loaded = _modules_after(
        "from esail.cli import main\n"
        "main(['transfer', '--help'])\n"
        "from esail.scenario import parse_scenario\n"
        "parse_scenario({'analysis': 'transfer', 'transfer': {'r1_au': 1.524, 'a_c_mm_s2': 1.0}})\n"
        "from esail.plotting import new_axes\n"
        "import esail.plotting.transfer\n")
    assert "esail.transfer.cli" in loaded and "esail.transfer.scenario" in loaded
    assert not OTHER_COMMANDS & loaded, sorted(OTHER_COMMANDS & loaded)
    others = {f"esail.{name}.scenario" for name in analyses() if name != "transfer"} | {"esail.sweep.scenario"}
    assert not others & loaded, sorted(others & loaded)
    # esail's own names are looked up without the whole registry (every analysis module)
    modules = {f"esail.{name}.analysis" for name in analyses() if name != "transfer"}
    assert not modules & loaded, sorted(modules & loaded)
    assert "matplotlib" in loaded
    assert not {"scipy", "scipy.optimize", "esail.thrust.tables"} & loaded


def test_a_command_help_needs_no_numerical_library() -> None:
    loaded = _modules_after("from esail.cli import main\nmain(['transfer', '--help'])\n")
    heavy = {"numpy", "heyoka", "pydantic", "matplotlib"}
    assert not heavy & loaded, sorted(heavy & loaded)


def test_every_command_is_still_listed_and_aliases_are_hidden() -> None:
    names = list(cli.commands)
    for a in analyses().values():
        assert a.name in names and not cli.commands[a.name].hidden
        for alias in a.aliases:
            assert cli.commands[alias].hidden and cli.commands[alias].callback is cli.commands[a.name].callback
    assert {"reproduce", "sweep", "cases", "info"} <= set(names)
    assert cli.get_command(None, "no-such-command") is None


def test_an_unknown_analysis_is_refused_with_every_valid_name() -> None:
    from esail.scenario import parse_scenario

    with pytest.raises(InputError) as excinfo:
        parse_scenario({"analysis": "nope"}, "test")
    for name in (*analyses(), "sweep"):
        assert repr(name) in str(excinfo.value)


@pytest.mark.parametrize("ncols", [1, 3])
def test_fixed_layout_keeps_the_margins_in_inches(ncols: int) -> None:
    from esail.plotting import new_axes
    from esail.plotting.figure import _BETWEEN, _BOTTOM, _LEFT, _RIGHT, _TOP

    fig, axes = new_axes(ncols, size=(5.0, 3.8), layout="fixed")
    assert len(axes) == ncols and fig.get_layout_engine() is None
    w, h = fig.get_size_inches()
    boxes = [ax.get_position() for ax in axes]
    assert boxes[0].x0 * w == pytest.approx(_LEFT) and boxes[-1].x1 * w == pytest.approx(w - _RIGHT)
    assert boxes[0].y0 * h == pytest.approx(_BOTTOM) and boxes[0].y1 * h == pytest.approx(h - _TOP)
    for left, right in zip(boxes[:-1], boxes[1:]):
        assert (right.x0 - left.x1) * w == pytest.approx(_BETWEEN)
    assert new_axes(ncols)[0].get_layout_engine() is not None   # the default stays constrained
    with pytest.raises(InputError, match="layout"):
        new_axes(ncols, layout="tight")
