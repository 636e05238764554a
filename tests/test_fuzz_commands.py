"""Generic fuzzing of every ``esail`` subcommand's options, discovered from the click command.

For each command, random combinations of its own options with random values (numbers, NaN,
infinity, huge and tiny values, words, empty strings) and a scenario argument drawn from random
bytes, truncated valid files and the examples. Every run must end with exit 0 (and a complete
output directory if one was asked for) or one line on stderr and a non-zero exit, with no
traceback and no half-written output. ``reproduce`` is left out (its only inputs are choices).
"""

import os
from pathlib import Path

import click
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from esail.cli import cli, main

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))
SKIP = {"reproduce"}
# hidden commands are the older names of analyses: the same command objects, fuzzed once under their name
COMMANDS = sorted(name for name in cli.commands if name not in SKIP and not cli.commands[name].hidden)
# options that would make a run long on purpose, replaced by a fixed cheap value
CHEAP = {"--workers": "1", "--runs": "2", "--samples": "2", "--num": "5"}
# ESAIL_FUZZ_SCALE multiplies the example count (the slow run, tests/test_fuzz_scale.py).
# The transfer search gets a small work budget (integration steps: the same search on any machine)
# and a wall-clock limit that is only the outer guard (either outcome is a valid one); at scale
# both are fixed so that the many runs stay off its long searches
SCALE = float(os.environ.get("ESAIL_FUZZ_SCALE", "1"))
MAX_WORK = "200000"
TIME_LIMIT_S = "10"
if SCALE > 1:
    CHEAP["--max-work"] = MAX_WORK
    CHEAP["--time-limit-s"] = TIME_LIMIT_S

number_words = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr), st.integers(-10**9, 10**9).map(str),
    st.sampled_from(["nan", "inf", "-inf", "1e400", "1e-400", "0", "-0", "-1", "abc", "", "1,5", " 3"]))


def _value_strategy(param: click.Parameter) -> st.SearchStrategy[str]:
    t = param.type
    if isinstance(t, click.Choice):
        return st.one_of(st.sampled_from(list(t.choices)), st.sampled_from(["", "nope", "ALL"]))
    if isinstance(t, click.Path):
        return st.sampled_from(["missing.toml", "/", "."])
    return number_words


def _argv(command: click.Command, data: st.DataObject, tmp_path: Path) -> list[str]:
    argv = [command.name]
    for p in command.params:
        if isinstance(p, click.Argument):
            kind = data.draw(st.sampled_from(["none", "garbage", "example", "truncated"]), label=p.name)
            if kind == "none" and not p.required:
                continue
            path = tmp_path / "in.toml"
            if kind == "garbage":
                path.write_bytes(data.draw(st.binary(max_size=80)))
            elif EXAMPLES:
                text = data.draw(st.sampled_from(EXAMPLES)).read_text()
                if kind == "truncated":
                    text = text[: data.draw(st.integers(0, len(text)))]
                path.write_text(text)
            argv.append(str(path))
    options = [p for p in command.params if isinstance(p, click.Option) and p.name not in ("out", "help")]
    chosen = data.draw(st.lists(st.sampled_from(options), max_size=4, unique_by=lambda p: p.name)) if options else []
    for p in chosen:
        flag = p.opts[0]
        if p.is_flag:
            if flag in ("--list-models",):
                continue
            argv.append(flag)
        elif flag in CHEAP:
            argv += [flag, CHEAP[flag]]
        else:
            argv += [flag, data.draw(_value_strategy(p))]
    for flag in ("--serial", "--quiet"):
        if any(flag in p.opts for p in command.params if isinstance(p, click.Option)) and flag not in argv:
            argv.append(flag)
    # a small search budget (a fixed-angle transfer may otherwise search for minutes)
    for flag, value in (("--max-work", MAX_WORK), ("--time-limit-s", TIME_LIMIT_S)):
        if any(flag in p.opts for p in command.params) and flag not in argv:
            argv += [flag, value]
    return argv


FUZZ = settings(max_examples=round(60 * SCALE), deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


@pytest.mark.parametrize("name", COMMANDS)
def test_command_is_fuzzed(name):
    assert cli.commands[name].params is not None


@pytest.mark.parametrize("name", COMMANDS)
@FUZZ
@given(data=st.data())
def test_fuzz_command(name, data, tmp_path, capsys):
    import shutil

    command = cli.commands[name]
    argv = _argv(command, data, tmp_path)
    out = tmp_path / "out"
    has_out = any("--out" in p.opts for p in command.params if isinstance(p, click.Option))
    code = main(argv + (["--out", str(out)] if has_out else []))
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err, captured.err
    if code != 0:
        lines = [line for line in captured.err.splitlines() if line.strip()]
        assert len(lines) == 1, (argv, captured.err)
        assert lines[0].startswith("esail: error:"), lines[0]
        if name != "sweep":  # a sweep directory holds resumable parts by design
            assert not out.exists(), argv
    leftovers = [p.name for p in tmp_path.iterdir() if p.name.startswith(".out.")]
    assert not leftovers, leftovers
    shutil.rmtree(out, ignore_errors=True)


# --- inputs found by the fuzzing at scale (tests/test_fuzz_scale.py), kept in the default run ---
def _analysis(path: Path) -> str:
    import tomllib

    return tomllib.loads(path.read_text())["analysis"]


SCENARIO_COMMANDS = sorted(name for name in COMMANDS
                           if any(isinstance(p, click.Argument) and p.name == "scenario" for p in cli.commands[name].params))


@pytest.mark.parametrize("name", SCENARIO_COMMANDS)
def test_scenario_of_another_analysis_is_refused(name, tmp_path, capsys):
    """``esail thrust examples/dnko.toml`` (no options) was an AssertionError traceback at scale 2.5
    (example 151 of ``test_fuzz_command[thrust]``): thrust did not check the file's analysis. Every
    command given an example of another analysis now refuses it in one line naming both."""
    from esail.registry import resolve_name

    others = [p for p in EXAMPLES if resolve_name(_analysis(p)) != name]
    assert others
    for path in others:
        out = tmp_path / "out"
        code = main([name, str(path), "--out", str(out)])
        err = capsys.readouterr().err
        lines = [line for line in err.splitlines() if line.strip()]
        assert code != 0 and len(lines) == 1, (name, path.name, err)
        assert lines[0].startswith("esail: error:") and f"analysis = {_analysis(path)!r}" in lines[0], lines[0]
        assert f"esail {name} needs analysis" in lines[0], lines[0]
        assert not out.exists()
