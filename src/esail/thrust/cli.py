"""``esail thrust``: tabulate and plot a thrust model (parse, run, write, print).

Registered into the ``esail`` command by :mod:`esail.cli` (module attribute ``command``). The
model options (inserted before ``--num``) are made from the ``OPTIONS`` the registered models
declare; module-level imports stay light (the models' module imports no more than numpy).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from ..params import A_C_MM_S2
from .models import model_options

#: Flags kept under their earlier spelling (the option of key ``P`` is ``--shape-p``).
FLAGS = {"P": ("--shape-p",)}
TABLE_KEYS = ("num", "signed")
_MODEL_KEYS: set[str] = set()


def _model_option_params() -> list[click.Option]:
    """One click option per declared model option (:func:`esail.thrust.models.model_options`)."""
    def holder() -> None:
        pass

    for key, q in model_options().items():
        q.option(*FLAGS.get(key, ()))(holder)
    return list(holder.__click_params__)  # type: ignore[attr-defined]


def sync_model_options() -> None:
    """Make the command's model options those the registered models declare now (called by
    :func:`esail.thrust.register`, so a model registered later gets its options too)."""
    keys = set(model_options())
    kept = [p for p in command.params if not (p.name in _MODEL_KEYS and p.name not in keys)]
    have = {p.name for p in kept}
    new = [p for p in _model_option_params() if p.name not in have]
    at = next(i for i, p in enumerate(kept) if p.name == "num")
    command.params[:] = kept[:at] + new + kept[at:]
    _MODEL_KEYS.clear()
    _MODEL_KEYS.update(keys)


def _from_case(params: dict[str, Any]) -> dict[str, Any]:
    """The ``[model]`` keys of a thrust case (its SI parameters in the keys' units)."""
    params = dict(params)
    model = {"name": params.pop("model"), "a_c_mm_s2": A_C_MM_S2.from_si(params.pop("a_c"))}
    for key, q in model_options().items():
        if q.si_name in params:
            model[key] = q.from_si(params.pop(q.si_name))
    model.update(params)
    return model


@click.command("thrust")
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@click.option("--model", "name", help="Thrust model name (see --list-models); default refined.")
@click.option("--case", help="A named thrust preset (see `esail cases --kind thrust`).")
@A_C_MM_S2.option()
@click.option("--num", type=int, help="Number of pitch angles [-], [2, 100001]; default 181.")
@click.option("--signed/--unsigned", default=None, help="Pitch angles on [-90, 90] deg instead of [0, 90] deg.")
@click.option("--out", type=click.Path(path_type=Path), default=Path("esail-thrust"), show_default=True,
              help="Output directory (replaced whole when the command succeeds).")
@click.option("--list-models", is_flag=True, help="List the thrust models and exit.")
def command(scenario: Path | None, name: str | None, case: str | None, out: Path, list_models: bool,
            **options: Any) -> None:
    """Tabulate and plot a thrust model: cone angle and gamma against pitch angle [deg],
    and the (a_theta, a_r) locus; writes thrust.csv, cone_gamma.png and locus.png."""
    from .models import REGISTRY

    if list_models:
        for key, cls in REGISTRY.items():
            click.echo(f"{key:10s} {cls.label}  [{cls.source}]")
        return
    from ..cli_common import scenario_data
    from ..constants import DEG
    from ..io import atomic_output_dir, check_output_dir
    from ..scenario import parse_scenario
    from .analysis import OUTPUTS, run, write_outputs

    if name is not None:
        options["name"] = name
    check_output_dir(out)
    data, source = scenario_data("thrust", scenario, case, options, from_case=_from_case, case_table="model",
                                 table=lambda key: "table" if key in TABLE_KEYS else "model")
    data.setdefault("model", {}).setdefault("name", "refined")
    result = run(parse_scenario(data, source))
    with atomic_output_dir(out) as tmp:
        write_outputs(result, tmp)
    table = result.table
    click.echo(f"{result.model!r}")
    click.echo(f"largest cone angle {table.cone_angle_max / DEG:.3f} deg at pitch {table.pitch_at_cone_max / DEG:.3f} deg")
    click.echo(f"wrote {out}/{', '.join(OUTPUTS)}")


sync_model_options()
