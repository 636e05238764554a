"""The package's layout: every registered analysis has all its pieces, public names are exported
from one place, imports at start-up stay light, and no module or function outgrows the limits
of docs/design.md ("Layout")."""

from __future__ import annotations

import ast
import importlib
import importlib.util
import pkgutil
import subprocess
import sys
import types
from pathlib import Path

import click
import pytest

import esail
from esail.errors import InputError
from esail.registry import BUILTIN, analyses, canonical_name, get_analysis
from esail.scenario import SCENARIO_TYPES, parse_scenario

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "esail"
PIECES = ("analysis", "kernels", "scenario", "targets", "cli")

MAX_MODULE_LINES = 600
MAX_FUNCTION_LINES = 80
MAX_PARAMETERS = 10


def _modules() -> list[str]:
    names = ["esail"]
    for info in pkgutil.walk_packages(esail.__path__, "esail."):
        names.append(info.name)
    return names


@pytest.mark.parametrize("name", BUILTIN)
def test_every_analysis_has_every_piece(name: str) -> None:
    a = get_analysis(name)
    assert a.name == name and a.package == f"esail.{name}"
    for piece in PIECES:
        assert importlib.util.find_spec(f"{a.package}.{piece}") is not None, f"{a.package}.{piece} is missing"
    mod = a.module("analysis")
    assert mod.ANALYSIS is a
    assert callable(mod.run) and callable(mod.write_outputs)
    assert isinstance(a.module("cli").command, click.Command)
    a.module("scenario")
    assert SCENARIO_TYPES.get(name) is not None, f"{name}: no scenario model registered under analysis = {name!r}"
    assert (ROOT / "tests" / name).is_dir(), f"tests/{name}/ is missing"
    assert (SRC / "plotting" / f"{name}.py").is_file(), f"plotting/{name}.py is missing"


def test_aliases_name_the_same_analysis() -> None:
    table = analyses()
    seen: dict[str, str] = {}
    for a in table.values():
        for alias in (a.name, *a.aliases):
            assert alias not in seen, f"{alias!r} names both {seen[alias]} and {a.name}"
            seen[alias] = a.name
            assert canonical_name(alias) == a.name


@pytest.mark.parametrize("alias,name", [("aep", "equilibria"), ("dnko", "displaced")])
def test_old_command_and_scenario_names_still_work(alias: str, name: str) -> None:
    from esail.cli import cli

    assert cli.get_command(None, alias) is not None, f"esail {alias} no longer exists"
    assert cli.get_command(None, name) is not None
    assert alias not in cli.list_commands(None) or cli.get_command(None, alias).hidden
    assert canonical_name(alias) == name
    assert alias in get_analysis(name).aliases
    with pytest.raises(InputError) as excinfo:  # the alias reaches the analysis's own model
        parse_scenario({"analysis": alias, "no_such_key": 1}, "test")
    assert "valid values are" not in str(excinfo.value), str(excinfo.value)
    with pytest.raises(InputError) as excinfo:  # an unknown name does not
        parse_scenario({"analysis": alias + "x"}, "test")
    assert "unknown; valid values are" in str(excinfo.value) and repr(name) in str(excinfo.value)


def _exporters() -> dict[int, tuple[object, list[str]]]:
    found: dict[int, tuple[object, list[str]]] = {}
    for modname in _modules():
        mod = importlib.import_module(modname)
        for name in getattr(mod, "__all__", ()):
            obj = getattr(mod, name)
            if isinstance(obj, types.ModuleType) or not (isinstance(obj, type) or callable(obj)):
                continue
            found.setdefault(id(obj), (obj, []))[1].append(modname)
    return found


def test_each_public_name_is_exported_from_one_place() -> None:
    """An object may be listed by the module defining it and by the package above that module;
    any other module listing it is a second home."""
    bad = []
    for obj, where in _exporters().values():
        home = getattr(obj, "__module__", None)
        if home is None or not home.startswith("esail"):
            continue
        others = [m for m in where if m != home and not home.startswith(m + ".")]
        fronts = [m for m in where if m != home]
        if others or len(fronts) > 1:
            bad.append(f"{home}.{getattr(obj, '__qualname__', obj)}: exported by {', '.join(where)}")
    assert not bad, "public names with more than one home:\n" + "\n".join(sorted(bad))


def _imports_after(code: str) -> set[str]:
    out = subprocess.run([sys.executable, "-c", code + "\nimport sys\nprint('\\n'.join(sys.modules))"],
                         capture_output=True, text=True, check=True)
    return set(out.stdout.split())


def test_the_command_starts_without_the_solvers() -> None:
    loaded = _imports_after("import esail.cli")
    heavy = {"heyoka", "scipy", "casadi", "dask", "pandas", "matplotlib", "pydantic", "esail.transfer.solve",
             "esail.core.propagate", "esail.sweep.engine"}
    assert not heavy & loaded, f"import esail.cli loads {sorted(heavy & loaded)}"


@pytest.mark.parametrize("name", BUILTIN)
def test_analysis_packages_import_lazily(name: str) -> None:
    loaded = _imports_after(f"import esail.{name}")
    assert not {"heyoka", "scipy", "casadi", "esail.core.propagate"} & loaded, \
        f"import esail.{name} loads numerical modules"


def _functions(tree: ast.AST):
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            yield node


def test_size_limits() -> None:
    """No module over 600 lines, no function over 80 lines or with more than 10 parameters."""
    bad = []
    for path in sorted(SRC.rglob("*.py")):
        text = path.read_text()
        rel = path.relative_to(ROOT)
        n = len(text.splitlines())
        if n > MAX_MODULE_LINES:
            bad.append(f"{rel}: {n} lines")
        for fn in _functions(ast.parse(text)):
            lines = fn.end_lineno - fn.lineno + 1
            args = fn.args
            n_par = len(args.posonlyargs) + len(args.args) + len(args.kwonlyargs)
            if args.args and args.args[0].arg in ("self", "cls"):
                n_par -= 1
            if lines > MAX_FUNCTION_LINES:
                bad.append(f"{rel}:{fn.lineno} {fn.name}: {lines} lines")
            if n_par > MAX_PARAMETERS:
                bad.append(f"{rel}:{fn.lineno} {fn.name}: {n_par} parameters")
    assert not bad, "over the limits:\n" + "\n".join(bad)
