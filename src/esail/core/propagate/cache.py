"""The compiled-integrator cache: in-process and on disk.

Compiling a heyoka integrator takes ~0.1 s, loading a pickled one a few ms. Integrators are
cached in-process (a dict; each user gets a deep copy) and on disk under ``$ESAIL_CACHE_DIR`` or
``~/.cache/esail/heyoka`` (pickles of ``(key, integrator)`` written atomically; an unreadable or
mismatched entry is counted, recompiled and overwritten). ``ESAIL_NO_CACHE=1`` disables the disk
cache; :func:`clear_cache` clears either cache and :func:`cache_info` reports hits and
compilations. A backend calls :func:`cache_key` and :func:`fetch`.
"""

from __future__ import annotations

import copy
import hashlib
import os
import pickle
import platform
import sys
import tempfile
import threading
from pathlib import Path
from typing import Any, Callable

__all__ = ["cache_dir", "cache_info", "clear_cache", "cache_key", "fetch"]

_CACHE_FORMAT = "esail-propagate-cache-v1"
_MEM_CACHE: dict[str, Any] = {}
_CACHE_LOCK = threading.Lock()
_STATS = {"compiles": 0, "memory_hits": 0, "disk_hits": 0, "disk_writes": 0, "disk_errors": 0}


def cache_dir() -> Path:
    """The disk cache directory.

    Returns
    -------
    pathlib.Path
        ``$ESAIL_CACHE_DIR``, or ``~/.cache/esail/heyoka`` when it is unset.
    """
    env = os.environ.get("ESAIL_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "esail" / "heyoka"


def _disk_cache_enabled() -> bool:
    return os.environ.get("ESAIL_NO_CACHE", "").strip() not in ("1", "true", "yes")


def cache_info() -> dict[str, int]:
    """Counters since start (or the last :func:`clear_cache` with ``reset_counters``).

    Returns
    -------
    dict of str to int
        ``compiles``, ``memory_hits``, ``disk_hits``, ``disk_writes``, ``disk_errors``
        (unreadable entries and failed writes) and ``memory_entries``.
    """
    with _CACHE_LOCK:
        return dict(_STATS, memory_entries=len(_MEM_CACHE))


def clear_cache(memory: bool = True, disk: bool = False, reset_counters: bool = False) -> None:
    """Forget compiled integrators in this process and/or delete the disk cache entries.

    From a shell, ``rm -r ~/.cache/esail/heyoka`` clears the default disk cache.

    Parameters
    ----------
    memory : bool, optional
        Clear the in-process cache (default True).
    disk : bool, optional
        Delete the ``*.pkl`` files of :func:`cache_dir` (default False).
    reset_counters : bool, optional
        Set the counters of :func:`cache_info` to zero (default False).
    """
    with _CACHE_LOCK:
        if memory:
            _MEM_CACHE.clear()
        if reset_counters:
            for k in _STATS:
                _STATS[k] = 0
    if disk:
        d = cache_dir()
        if d.is_dir():
            for f in d.glob("*.pkl"):
                try:
                    f.unlink()
                except OSError:
                    pass


def _cpu_signature() -> str:
    """The host CPU's identity: compiled code loaded on another CPU could use missing
    instructions, so it is part of the key (matters for a cache dir shared across nodes)."""
    parts = [platform.machine(), platform.processor()]
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith(("model name", "flags", "Features")):
                    parts.append(line.strip())
                if len(parts) >= 4:
                    break
    except OSError:
        pass
    return "|".join(parts)


def cache_key(compiler_version: str, *parts: Any) -> str:
    """The key of a compiled integrator.

    Parameters
    ----------
    compiler_version : str
        The version of the library that compiles (heyoka's).
    *parts
        Whatever determines the compiled code (names, printed expressions, tolerance as
        ``float.hex``, options), each with a stable ``repr``.

    Returns
    -------
    str
        A SHA-256 hex digest of the cache format, the compiler, esail and Python versions,
        the CPU and ``parts``.
    """
    from ... import __version__ as esail_version

    text = repr((_CACHE_FORMAT, compiler_version, esail_version, sys.version_info[:2],
                 _cpu_signature(), *parts))
    return hashlib.sha256(text.encode()).hexdigest()


def _safe_name(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name)[:40]


def _load_disk(path: Path, key: str):
    try:
        with open(path, "rb") as f:
            stored_key, ta = pickle.load(f)
        if stored_key != key:
            raise ValueError("key mismatch")
        return ta
    except FileNotFoundError:
        return None
    except Exception:  # corrupt, truncated, other heyoka build: recompile and overwrite
        with _CACHE_LOCK:
            _STATS["disk_errors"] += 1
        return None


def _write_disk(path: Path, key: str, ta) -> None:
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.stem, suffix=".tmp")
        with os.fdopen(fd, "wb") as f:
            pickle.dump((key, ta), f, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(tmp, path)
        tmp = None
        with _CACHE_LOCK:
            _STATS["disk_writes"] += 1
    except Exception:  # a read-only or full disk must not stop a propagation
        with _CACHE_LOCK:
            _STATS["disk_errors"] += 1
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass


def fetch(key: str, label: str, build: Callable[[], Any]) -> tuple[Any, str]:
    """A compiled integrator from memory, from disk, or built (and then stored in both).

    Parameters
    ----------
    key : str
        Its :func:`cache_key`.
    label : str
        A readable name (the system's); the file is ``<label>-<key prefix>.pkl``.
    build : callable
        ``build()`` compiles it; it must pickle.

    Returns
    -------
    tuple of (object, str)
        A deep copy of the integrator (the caller may modify it) and where it came from:
        ``"memory"``, ``"disk"`` or ``"compiled"``.
    """
    with _CACHE_LOCK:
        tmpl = _MEM_CACHE.get(key)
        if tmpl is not None:
            _STATS["memory_hits"] += 1
            return copy.deepcopy(tmpl), "memory"
    path = cache_dir() / f"{_safe_name(label)}-{key[:32]}.pkl"
    use_disk = _disk_cache_enabled()
    ta = _load_disk(path, key) if use_disk else None
    source = "disk"
    if ta is None:
        ta = build()
        source = "compiled"
        if use_disk:
            _write_disk(path, key, ta)
    with _CACHE_LOCK:
        _STATS["compiles" if source == "compiled" else "disk_hits"] += 1
        _MEM_CACHE[key] = ta
    return copy.deepcopy(ta), source
