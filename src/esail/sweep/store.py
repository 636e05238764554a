"""What a sweep keeps on disk: the manifest ``sweep.json``, one Parquet part per finished task
under ``parts/``, and the final ``table.parquet`` with the esail metadata.

A re-run into the same directory reads the parts back and computes only the missing points; a
directory holding another sweep (another fingerprint) is refused; a damaged part file is
deleted, recomputed and named in the result's message.
"""

from __future__ import annotations

import hashlib
import json
import os
import uuid
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .. import __version__
from ..errors import EsailError, InputError
from .design import Design
from .result import _FLAGS

__all__ = ["read_table"]


def _fingerprint(fn: Callable[..., Any], design: Design, fixed: Mapping[str, Any]) -> str:
    """A hash of what makes a sweep: the function, the esail version, the points and ``fixed``."""
    h = hashlib.sha256()
    h.update(f"{fn.__module__}.{fn.__qualname__}|{__version__}|{design.n}|{design.seed}".encode())
    if design.sampler is not None:
        h.update(f"{design.sampler.__module__}.{getattr(design.sampler, '__qualname__', repr(design.sampler))}".encode())
    for k in sorted(design.params):
        h.update(k.encode())
        h.update(np.ascontiguousarray(design.params[k]).tobytes())
    h.update(repr((design.chains, design.labels)).encode())
    h.update(json.dumps(fixed, sort_keys=True, default=repr).encode())
    return h.hexdigest()


class _Parts:
    """The incremental store: one Parquet file per finished task under ``out/parts``.

    A part that cannot be read back (truncated, garbage, rows that are not this sweep's points)
    is deleted, its points are recomputed, and its name is kept in ``damaged`` for the summary.
    """

    def __init__(self, out: Path | None, fingerprint: str, meta: dict[str, Any], n: int) -> None:
        self.out = out
        self.rows: list[dict[str, Any]] = []
        self.done: set[int] = set()
        self.damaged: list[str] = []
        if out is None:
            return
        self.dir = out / "parts"
        try:
            out.mkdir(parents=True, exist_ok=True)
            self.dir.mkdir(exist_ok=True)
        except FileExistsError:
            raise InputError(f"out = {str(out)!r}: exists and is not a directory") from None
        except OSError as exc:
            raise InputError(f"out = {str(out)!r}: cannot create the sweep directory ({exc.strerror})") from None
        self._check_manifest(out / "sweep.json", fingerprint, meta)
        for tmp in self.dir.glob(".part-*.tmp"):  # a write cut short by an interruption
            tmp.unlink(missing_ok=True)
        for part in sorted(self.dir.glob("part-*.parquet")):
            recs = _read_part(part, n)
            if recs is None:
                self.damaged.append(part.name)
                part.unlink(missing_ok=True)
                continue
            new = [r for r in recs if r["point_id"] not in self.done]
            self.rows.extend(new)
            self.done.update(r["point_id"] for r in new)

    def _check_manifest(self, manifest: Path, fingerprint: str, meta: dict[str, Any]) -> None:
        from ..io import atomic_write

        if manifest.exists():
            try:
                old = json.loads(manifest.read_text())
            except (ValueError, UnicodeDecodeError):
                raise InputError(f"out = {str(self.out)!r}: its sweep.json is damaged, so its parts cannot be "
                                 f"trusted; choose another --out or delete it") from None
            if not isinstance(old, dict) or old.get("fingerprint") != fingerprint:
                raise InputError(
                    f"out = {str(self.out)!r}: holds a different sweep (other function, points, seed or esail "
                    f"version); choose another --out or delete it"
                )
        else:
            text = json.dumps({**meta, "fingerprint": fingerprint}, indent=2, default=repr)
            atomic_write(manifest, lambda tmp: tmp.write_text(text))

    def add(self, rows: list[dict[str, Any]], save: bool = True) -> None:
        """Record finished rows; ``save=False`` keeps them out of the parts (recomputed on resume)."""
        rows = [r for r in rows if r["point_id"] not in self.done]
        if not rows:
            return
        if self.out is not None and save:
            import pandas as pd

            from ..io import atomic_write

            name = f"part-{rows[0]['point_id']:09d}-{uuid.uuid4().hex[:8]}.parquet"
            frame = pd.DataFrame(rows)
            atomic_write(self.dir / name, lambda tmp: frame.to_parquet(tmp, index=False))
        self.rows.extend(rows)
        self.done.update(r["point_id"] for r in rows)

    def table(self, n: int) -> Any:
        """The table of every recorded row: flags last, sorted and indexed by ``point_id``.

        Raises EsailError unless it has ``n`` rows (only a tampered store can have fewer)."""
        import pandas as pd

        table = pd.DataFrame(self.rows)
        if len(table):
            table = table[[c for c in table.columns if c not in _FLAGS] + list(_FLAGS)]
            table = table.sort_values("point_id").set_index("point_id")
        if len(table) != n:
            raise EsailError(f"sweep table has {len(table)} rows for {n} points")
        return table


def _read_part(part: Path, n: int) -> list[dict[str, Any]] | None:
    """The rows of one part file, or None when it is damaged."""
    import pandas as pd

    try:
        df = pd.read_parquet(part)
        ids = df["point_id"]
        ok = (ids.dtype.kind in "iu" and len(df) > 0 and set(_FLAGS) <= set(df.columns)
              and bool(((ids >= 0) & (ids < n)).all()) and ids.is_unique)
    except Exception:  # truncated or garbage: anything the Parquet reader refuses
        return None
    if not ok:
        return None
    recs = df.to_dict("records")
    for r in recs:
        r["point_id"] = int(r["point_id"])
    return recs


def _damaged_note(names: Sequence[str], shown: int = 3) -> str:
    """The part of the summary naming the damaged part files (empty when there are none)."""
    if not names:
        return ""
    listed = ", ".join(names[:shown]) + (f" and {len(names) - shown} more" if len(names) > shown else "")
    return f", {len(names)} damaged part file{'s' if len(names) > 1 else ''} recomputed ({listed})"


def _write_table(table: Any, path: Path, meta: Mapping[str, Any]) -> None:
    """Write ``table`` to the Parquet file ``path`` (atomically) with ``meta`` as esail metadata."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from ..io import atomic_write

    t = pa.Table.from_pandas(table.reset_index())
    md = dict(t.schema.metadata or {})
    md[b"esail"] = json.dumps(meta, default=repr).encode()
    t = t.replace_schema_metadata(md)
    atomic_write(path, lambda tmp: pq.write_table(t, tmp))


def read_table(path: str | os.PathLike[str]) -> tuple[Any, dict[str, Any]]:
    """Read a sweep's ``table.parquet``.

    Parameters
    ----------
    path : str or os.PathLike
        The Parquet file written by :func:`~esail.sweep.run_sweep` (``out/table.parquet``).

    Returns
    -------
    table : pandas.DataFrame
        One row per point, indexed by ``point_id``.
    metadata : dict
        The esail metadata: version, function, points, seed, fixed parameters, failures and
        what the caller added (``esail sweep``: the scenario, the target and its outputs).
    """
    import pyarrow.parquet as pq

    t = pq.read_table(path)
    meta = json.loads((t.schema.metadata or {}).get(b"esail", b"{}"))
    return t.to_pandas().set_index("point_id"), meta
