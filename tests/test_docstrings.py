"""Every public function and class has a numpy-style docstring that matches its signature.

Public means listed in a module's ``__all__``. Each object is checked once, in the module that
defines it (``obj.__module__``), with ``numpydoc.validate.validate``; the codes enforced are

* GL08 -- no docstring;
* PR01 -- a parameter of the signature (of a class: of its constructor, for a dataclass its
  fields) not documented;
* PR02 -- a documented parameter that is not in the signature;
* RT01 -- a function that returns a value without a Returns section.

The other codes of numpydoc (summary style, See Also, Examples, ...) are not enforced.
"""

from __future__ import annotations

import ast
import enum
import importlib
import inspect
import pkgutil
import sys
import textwrap
from typing import Any, Iterator

import pytest

numpydoc_validate = pytest.importorskip("numpydoc.validate")

import esail  # noqa: E402

CODES = ("GL08", "PR01", "PR02", "RT01")


def _public_module(name: str) -> bool:
    parts = name.split(".")
    return not any(p.startswith("_") for p in parts[1:])


def _walk_modules() -> tuple[list[Any], list[str]]:
    """Every public module under esail, imported; and the import errors, as readable lines."""
    failures: list[str] = []
    modules = [esail]
    # a package that cannot be imported is reported below, where the loop imports it first
    for info in pkgutil.walk_packages(esail.__path__, prefix="esail.", onerror=lambda name: None):
        if not _public_module(info.name):
            continue
        try:
            modules.append(importlib.import_module(info.name))
        except Exception as exc:  # noqa: BLE001 - reported as an offender
            failures.append(f"{info.name}: cannot be imported ({type(exc).__name__}: {exc})")
    return modules, failures


def _is_checked_callable(obj: Any) -> bool:
    obj = getattr(obj, "py_func", obj)          # a numba dispatcher: the Python function it wraps
    return inspect.isclass(obj) or inspect.isfunction(inspect.unwrap(obj))


def public_callables() -> tuple[dict[str, Any], list[str]]:
    """``{"module.qualname": object}`` of every public esail function and class, by defining module.

    An object named in some ``__all__`` is recorded under the module that defines it, once, also
    where only a package re-exports it.
    """
    modules, problems = _walk_modules()
    found: dict[str, Any] = {}
    for module in modules:
        for name in getattr(module, "__all__", ()):
            try:
                obj = getattr(module, name)
            except Exception as exc:  # noqa: BLE001 - a broken lazy export is an offender too
                problems.append(f"{module.__name__}.{name}: in __all__ but not importable "
                                f"({type(exc).__name__}: {exc})")
                continue
            if not _is_checked_callable(obj):
                continue
            home = getattr(obj, "__module__", None) or ""
            if not (home == "esail" or home.startswith("esail.")) or not _public_module(home):
                continue
            qualname = getattr(obj, "__qualname__", name)
            if "<" in qualname:                      # a lambda or a local object
                continue
            found.setdefault(f"{home}.{qualname}", obj)
    return found, problems


def _returns_none(obj: Any) -> bool:
    """True when a function cannot return a value: annotated ``-> None`` or no ``return <value>``."""
    func = inspect.unwrap(getattr(obj, "py_func", obj))
    annotation = inspect.signature(func, eval_str=False).return_annotation
    if annotation is None or annotation == "None":
        return True
    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(func)))
    except (OSError, TypeError, SyntaxError):
        return False
    node = tree.body[0]

    def returns(n: ast.AST) -> Iterator[ast.Return]:
        for child in ast.iter_child_nodes(n):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)):
                continue
            if isinstance(child, ast.Return):
                yield child
            yield from returns(child)

    return not any(r.value is not None and not (isinstance(r.value, ast.Constant) and r.value.value is None)
                   for r in returns(node))


def _no_constructor(obj: Any) -> bool:
    """Enums and protocols are not built by the user: their members / attributes are documented instead."""
    return inspect.isclass(obj) and (issubclass(obj, enum.Enum) or bool(getattr(obj, "_is_protocol", False)))


def offences(qualified: str, obj: Any) -> list[str]:
    """The enforced numpydoc codes that ``obj`` (importable as ``qualified``) fails, with the message."""
    errors = numpydoc_validate.validate(qualified)["errors"]
    out = []
    for code, message in errors:
        if code not in CODES:
            continue
        if code == "RT01" and (inspect.isclass(obj) or _returns_none(obj)):
            continue
        if code in ("PR01", "PR02") and _no_constructor(obj):
            continue
        out.append(f"{code} {message}")
    return out


def _report(bad: dict[str, list[str]]) -> str:
    lines = [f"{len(bad)} public callables without a complete numpy-style docstring:"]
    for name in sorted(bad):
        lines.append(f"  {name}: {'; '.join(bad[name])}")
    return "\n".join(lines)


def test_every_public_callable_has_a_numpy_docstring():
    found, problems = public_callables()
    assert len(found) > 50, sorted(found)
    bad: dict[str, list[str]] = {}
    for qualified, obj in found.items():
        codes = offences(qualified, obj)
        if codes:
            bad[qualified] = codes
    for line in problems:
        bad.setdefault(line.split(":")[0], []).append(line.partition(": ")[2] or line)
    if bad:
        pytest.fail(_report(bad), pytrace=False)


# --- the check itself catches what it should -----------------------------------------------------
def _undocumented(x, y):
    return x + y


def _wrong_parameters(speed: float, *, scale: float = 1.0) -> float:
    """Scale a speed.

    Parameters
    ----------
    speed : float
        The speed [m/s].
    factor : float
        Not a parameter of the function.

    Returns
    -------
    float
        ``speed * scale`` [m/s].
    """
    return speed * scale


def _no_returns_section(x: float) -> float:
    """Double ``x``.

    Parameters
    ----------
    x : float
        A value.
    """
    return 2.0 * x


def _no_return_value(path: str) -> None:
    """Do nothing with ``path``.

    Parameters
    ----------
    path : str
        A file name.
    """


def _documented(x: float) -> float:
    """Double ``x``.

    Parameters
    ----------
    x : float
        A length [m].

    Returns
    -------
    float
        ``2 x`` [m].
    """
    return 2.0 * x


class _UndocumentedField:
    """A record whose constructor parameter ``b`` is not documented.

    Parameters
    ----------
    a : float
        A length [m].
    """

    def __init__(self, a: float, b: float) -> None:
        self.a, self.b = a, b


@pytest.mark.parametrize(("name", "expected"), [
    ("_undocumented", {"GL08"}),
    ("_wrong_parameters", {"PR01", "PR02"}),
    ("_no_returns_section", {"RT01"}),
    ("_no_return_value", set()),
    ("_documented", set()),
    ("_UndocumentedField", {"PR01"}),
])
def test_the_check_catches_bad_docstrings(name, expected):
    obj = getattr(sys.modules[__name__], name)
    codes = {line.split()[0] for line in offences(f"{__name__}.{name}", obj)}
    assert codes == expected


def test_the_report_names_each_offender():
    text = _report({"esail.x.f": ["GL08 The object does not have a docstring"]})
    assert "esail.x.f: GL08" in text


def test_sphinx_roles_become_cross_references():
    """The API pages turn ``:func:`name``` in docstrings into links (docs/hooks.py)."""
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs"))
    try:
        from hooks import sphinx_roles_to_refs
    finally:
        sys.path.pop(0)
    index = {"check_range": "esail.errors.check_range", "PressureModel": "esail.solarwind.models.PressureModel"}
    html = ("see :func:<code>check_range</code>, :meth:<code>PressureModel.draw</code>, "
            ":class:<code>~esail.scales.Scales</code> and :func:<code>nowhere</code>")
    out = sphinx_roles_to_refs(html, index)
    assert '<autoref identifier="esail.errors.check_range" optional><code>check_range</code></autoref>' in out
    assert 'identifier="esail.solarwind.models.PressureModel.draw"' in out
    assert '<autoref identifier="esail.scales.Scales" optional><code>Scales</code></autoref>' in out
    assert "<code>nowhere</code>" in out and ":func:" not in out
