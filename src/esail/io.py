"""Output files: all-or-nothing output directories and files, and CSV tables.

Every command that writes a directory builds it under a temporary name beside the target and
renames it into place only when everything is written, so an error leaves nothing half-done.
Single files are written the same way (:func:`atomic_write`). An output path that cannot be
used (a regular file where the directory should be, a path under a regular file) is refused by
:func:`check_output_dir` before any work is done; a write that fails on the way (the disk full,
no permission) raises :class:`OutputError` naming the path, and removes what it had started.
"""

from __future__ import annotations

import contextlib
import csv
import errno
import os
import shutil
import tempfile
import uuid
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Iterator, Mapping, Sequence

from .errors import EsailError, InputError

if TYPE_CHECKING:  # numpy is imported by write_csv: ``esail <command> --help`` needs none of it
    import numpy as np

__all__ = ["OutputError", "check_output_dir", "atomic_output_dir", "atomic_write", "write_csv"]


class OutputError(EsailError):
    """An output could not be written (the disk full, no permission); the message names the path.

    The CLI reports it on one line of stderr and exits with the failure status; the output
    that was being written is removed, and an existing output is left as it was.
    """


def _reason(exc: OSError) -> str:
    return exc.strerror or type(exc).__name__


def check_output_dir(path: str | os.PathLike[str]) -> Path:
    """Refuse an output directory that cannot be created, before any work is done.

    Parameters
    ----------
    path : str or path-like
        The output directory the command will create or replace.

    Returns
    -------
    Path
        ``path`` with ``~`` expanded.

    Raises
    ------
    InputError
        If ``path`` exists and is not a directory, lies under a regular file, or its nearest
        existing ancestor cannot be written.
    """
    target = Path(path).expanduser()
    try:
        if target.exists() and not target.is_dir():
            raise InputError(f"out = {str(path)!r}: exists and is not a directory")
        ancestor = target.absolute().parent
        while not ancestor.exists():
            ancestor = ancestor.parent
    except OSError as exc:  # e.g. a name too long for the file system
        raise InputError(f"out = {str(path)!r}: not a usable path ({_reason(exc)})") from None
    if not ancestor.is_dir():
        raise InputError(f"out = {str(path)!r}: lies under {str(ancestor)!r}, a regular file, not a directory")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise InputError(f"out = {str(path)!r}: cannot create it, {str(ancestor)!r} is not writable")
    return target


def atomic_write(path: str | os.PathLike[str], write: Callable[[Path], object]) -> None:
    """Write one file whole or not at all: ``write(tmp)`` fills a hidden file renamed to ``path``.

    Parameters
    ----------
    path : str or path-like
        The file to create or replace.
    write : callable
        Called with the temporary path (beside ``path``, same file system) to write into.

    Raises
    ------
    OutputError
        If writing or renaming fails (the disk full, no permission); the temporary file is
        removed and an existing ``path`` is left as it was.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:8]}.tmp")
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        raise OutputError(f"cannot write {str(path)!r} ({_reason(exc)})") from None
    finally:
        if tmp.exists():
            tmp.unlink()


@contextlib.contextmanager
def atomic_output_dir(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a fresh temporary directory that replaces ``path`` when the block succeeds.

    On an exception the temporary directory is removed and ``path`` is left as it was.

    Parameters
    ----------
    path : str or path-like
        The output directory.

    Yields
    ------
    Path
        The temporary directory to write into.

    Raises
    ------
    InputError
        If ``path`` cannot be an output directory (see :func:`check_output_dir`).
    OutputError
        If a write inside the block or the final rename fails with an ``OSError`` (the disk
        full, no permission); nothing is left behind and ``path`` is as it was.
    """
    target = check_output_dir(path).resolve()
    parent = target.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-", dir=parent))
    except OSError as exc:
        cls = OutputError if exc.errno in (errno.ENOSPC, errno.EDQUOT) else InputError
        raise cls(f"out = {str(path)!r}: cannot create the output directory ({_reason(exc)})") from None
    try:
        yield tmp
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        where = f": {exc.filename}" if exc.filename else ""
        raise OutputError(f"out = {str(path)!r}: cannot write the output ({_reason(exc)}{where}); "
                          f"nothing was written") from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    try:
        _replace_dir(tmp, target, parent)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise OutputError(f"out = {str(path)!r}: cannot put the output in place ({_reason(exc)})") from None


def _replace_dir(tmp: Path, target: Path, parent: Path) -> None:
    old = None
    if target.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=parent))
        os.replace(target, old / "previous")
    try:
        os.replace(tmp, target)
    except OSError:
        if old is not None:  # put the previous output back
            os.replace(old / "previous", target)
            shutil.rmtree(old, ignore_errors=True)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def write_csv(
    path: str | os.PathLike[str],
    columns: Mapping[str, Sequence[float] | np.ndarray],
    comments: Sequence[str] = (),
) -> None:
    """Write equal-length ``columns`` to ``path`` as CSV, after ``# comment`` lines.

    Floats are written with 12 significant digits; other values as ``str`` gives them.

    Parameters
    ----------
    path : str or path-like
        The file to create or replace (written directly; wrap the call in
        :func:`atomic_write` or :func:`atomic_output_dir` for an all-or-nothing file).
    columns : mapping of str to array_like
        Column name -> values, all of the same length; the header row lists the names in the
        mapping's order. Values are written in the unit they are given in (SI by convention,
        the unit named in the column name otherwise, as in ``tof_days``).
    comments : sequence of str, optional
        Lines written first, each as ``# line``.

    Raises
    ------
    ValueError
        If the columns do not all have the same length.
    OSError
        If the file cannot be written.
    """
    import numpy as np

    names = list(columns)
    data = [np.asarray(columns[n]) for n in names]
    lengths = {len(d) for d in data}
    if len(lengths) > 1:
        raise ValueError(f"columns of unequal length: {dict(zip(names, map(len, data)))}")
    with open(path, "w", newline="", encoding="utf-8") as fh:
        for line in comments:
            fh.write(f"# {line}\n")
        writer = csv.writer(fh)
        writer.writerow(names)
        for row in zip(*data):
            writer.writerow([f"{v:.12g}" if isinstance(v, (float, np.floating)) else v for v in row])
