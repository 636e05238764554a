"""``esail transfer`` for a transfer between real bodies: report, write the files, print.

A body transfer that does not converge, or a window where no date converged, is one line and
exit status 1 with nothing written; a window where some dates failed writes its table (each
date with its status) and the best date's files.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

__all__ = ["finish_bodies"]


def finish_bodies(run_: Any, out: Path) -> None:
    """Write and print a body-transfer run (a transfer or a window), or raise its failure.

    Parameters
    ----------
    run_ : TransferRun
        What :func:`esail.transfer.analysis.run` returned for a scenario with ``[departure].body``.
    out : pathlib.Path
        The output directory (replaced whole when the files are written).

    Raises
    ------
    EsailError
        When the transfer did not converge, or no date of the window did.
    """
    from ..errors import EsailError
    from ..io import atomic_output_dir
    from .analysis import write_outputs

    t, win, res = run_.spec.transfer, run_.window, run_.result
    on_date = win is not None and hasattr(win, "arrival_epoch")      # an arrival-date search
    if on_date and not win.success:
        raise EsailError(f"arrival on {run_.spec.arrival.date}, a_c = {t.a_c_mm_s2:g} mm/s^2: status "
                         f"{int(win.status)} ({win.status.name}), {win.message}")
    if win is not None and not win.success:
        raise EsailError(f"window {win.departure_body} -> {win.target}, a_c = {t.a_c_mm_s2:g} mm/s^2: "
                         f"status {win.status}, {win.message}")
    if win is None and not res.success:
        tr = res.transfer
        tried = "; ".join(f"{a.start}: {a.note or ('converged' if a.converged else 'no')}"
                          for a in ([a for a in tr.attempts if not a.verified] or tr.attempts)[:6])
        raise EsailError(f"transfer {res.departure_body} -> {res.target} leaving {res.summary()['departure_date']}, "
                         f"a_c = {t.a_c_mm_s2:g} mm/s^2 ({tr.law}): status {int(res.status)}, {res.message}"
                         + (f". Tried: {tried}" if tried else ""))
    with atomic_output_dir(out) as tmp:
        files = write_outputs(run_, tmp)
    if on_date:
        click.echo(f"arrival on {run_.spec.arrival.date}: {win.message} ({win.solves} transfers solved)")
        res, win = win.transfer, None
    if win is not None:
        click.echo(f"window {win.departure_body} -> {win.target}, a_c = {t.a_c_mm_s2:g} mm/s^2 ({win.model}): "
                   f"{win.message} in {win.seconds:.1f} s")
        res = win.best
    if res is not None and res.success:
        s = res.summary()
        dr, dv = res.miss()
        click.echo(f"{res.departure_body} -> {res.target} ({'flyby' if res.flyby else 'rendezvous'}), "
                   f"{res.transfer.law}, a_c = {t.a_c_mm_s2:g} mm/s^2")
        click.echo(f"leave {s['departure_date']}, arrive {s['arrival_date']}: {res.tof_days:.2f} days")
        click.echo(f"arrival differs from the target's ephemeris by {dr:.2e} m, {dv:.2e} m/s")
    click.echo(f"wrote {out}/" + ", ".join(f.name for f in files))
