"""Property-based fuzzing of the scenario loader and the CLI (hypothesis).

Every input must end in either a valid result or one clear line on stderr with a non-zero exit:
no traceback, no hang, no half-written output directory.
"""

import math
import os
import string
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from esail.cli import main
from esail.scenario import ScenarioError, load_scenario, parse_scenario

# ESAIL_FUZZ_SCALE multiplies every example count (the slow run, tests/test_fuzz_scale.py)
SCALE = float(os.environ.get("ESAIL_FUZZ_SCALE", "1"))
FUZZ = settings(max_examples=round(600 * SCALE), deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture],
                derandomize=True)
CLI_FUZZ = settings(max_examples=round(120 * SCALE), deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
                    derandomize=True)

KEYS = ["analysis", "model", "name", "a_c_mm_s2", "alpha_max_deg", "exponent", "P", "gamma_90", "table", "num",
        "signed", "target", "fixed", "grid", "monte_carlo", "samples", "params", "run", "seed", "chain",
        "orbit", "r_au", "psi_deg", "period_days", "type2", "map", "w", "start", "stop", "dist", "median",
        "sigma", "unknown_key", "branch"]
WORDS = ["thrust", "sweep", "dnko", "refined", "classical", "circle", "radial", "geometric", "shape", "design",
         "yamaguchy", "lognormal", "uniform", "", "nan", "1", "-1"]

scalars = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**12, 10**12), st.booleans(),
    st.sampled_from(WORDS), st.text(max_size=8),
    st.sampled_from([0.0, -0.0, 1e-300, 1e300, -1e300, 90.0, 90.0000001, 1000.0, 1e7]),
)
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                       st.dictionaries(st.sampled_from(KEYS), inner, max_size=5)),
                      max_leaves=12)
documents = st.dictionaries(st.sampled_from(KEYS), values, max_size=6)
# documents that start from a valid one and break a little
valid = [
    {"analysis": "thrust", "model": {"name": "refined"}},
    {"analysis": "sweep", "target": "thrust", "grid": {"alpha_n_deg": [0.0, 10.0]}},
    {"analysis": "dnko", "orbit": {"r_au": 1.0, "psi_deg": 80.0, "type2": True}},
]


def _assert_clean(exc: BaseException) -> None:
    assert isinstance(exc, ScenarioError), f"{type(exc).__name__}: {exc}"
    assert "\n" not in str(exc) and str(exc)


@FUZZ
@given(doc=documents)
def test_parse_scenario_random_documents(doc):
    try:
        parse_scenario(doc, "fuzz")
    except Exception as exc:
        _assert_clean(exc)


@FUZZ
@given(base=st.sampled_from(valid), path=st.lists(st.sampled_from(KEYS), min_size=1, max_size=3), value=values)
def test_parse_scenario_mutated_valid_documents(base, path, value):
    import copy

    doc = copy.deepcopy(base)
    node = doc
    for key in path[:-1]:
        node = node.setdefault(key, {}) if isinstance(node.get(key, {}), dict) else node
    if isinstance(node, dict):
        node[path[-1]] = value
    try:
        parse_scenario(doc, "fuzz")
    except Exception as exc:
        _assert_clean(exc)


VALID_TEXT = 'analysis = "thrust"\n[model]\nname = "classical"\nalpha_max_deg = 30.0\n[table]\nnum = 11\n'


@FUZZ
@given(data=st.one_of(st.binary(max_size=200), st.text(max_size=200).map(str.encode),
                      st.integers(0, len(VALID_TEXT)).map(lambda n: VALID_TEXT[:n].encode())))
def test_load_scenario_garbage_and_truncated_files(tmp_path, data):
    p = tmp_path / "s.toml"
    p.write_bytes(data)
    try:
        load_scenario(p)
    except Exception as exc:
        _assert_clean(exc)


NUMBERS = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr), st.integers(-10**6, 10**6).map(str),
                    st.sampled_from(["nan", "inf", "-inf", "1e400", "0", "-0", "abc", "", "1,5", "0x10"]))
THRUST_OPTS = ["--a-c-mm-s2", "--alpha-max-deg", "--exponent", "--gamma-90", "--shape-p", "--num"]
DNKO_OPTS = ["--r-au", "--psi-deg", "--period-days", "--omega-deg-day", "--branch"]


def _run_cli(tmp_path: Path, argv: list[str], capsys) -> None:
    out = tmp_path / "out"
    code = main(argv + ["--out", str(out)])
    captured = capsys.readouterr()
    if code == 0:
        assert out.is_dir() or "--out" not in argv
    else:
        lines = [line for line in captured.err.splitlines() if line.strip()]
        assert len(lines) == 1, captured.err
        assert lines[0].startswith("esail: error:")
        assert "Traceback" not in captured.err
        assert not out.exists()
    assert not list(tmp_path.glob(".out.*")), "a temporary output directory was left behind"
    import shutil

    shutil.rmtree(out, ignore_errors=True)


@CLI_FUZZ
@given(opts=st.lists(st.tuples(st.sampled_from(THRUST_OPTS), NUMBERS), max_size=3),
       model=st.sampled_from(["refined", "classical", "circle", "radial", "geometric", "shape", "nope", ""]))
def test_cli_thrust_options(tmp_path, capsys, opts, model):
    argv = ["thrust", "--model", model]
    for k, v in opts:
        argv += [k, v]
    if not any(k == "--num" for k, _ in opts):
        argv += ["--num", "5"]
    _run_cli(tmp_path, argv, capsys)


@CLI_FUZZ
@given(opts=st.lists(st.tuples(st.sampled_from(DNKO_OPTS), NUMBERS), max_size=4), type2=st.booleans())
def test_cli_dnko_options(tmp_path, capsys, opts, type2):
    argv = ["dnko"] + (["--type2"] if type2 else [])
    for k, v in opts:
        argv += [k, v]
    _run_cli(tmp_path, argv, capsys)


@CLI_FUZZ
@given(text=st.one_of(st.binary(max_size=120).map(lambda b: b.decode("latin-1")),
                      st.sampled_from(['analysis = "sweep"\ntarget = "thrust"\n[grid]\nalpha_n_deg = [1.0, 2.0]\n',
                                       'analysis = "sweep"\ntarget = "thrust"\n[grid]\nalpha_n_deg = [1.0, 200.0]\n',
                                       'analysis = "sweep"\ntarget = "design"\n[monte_carlo]\nsamples = 0\n',
                                       'analysis = "sweep"\n']),
                      st.integers(0, 80).map(lambda n: 'analysis = "sweep"\ntarget = "thrust"\n[grid]\nalpha_n_deg = [1.0, 2.0]\n'[:n])))
def test_cli_sweep_files(tmp_path, capsys, text):
    p = tmp_path / "s.toml"
    p.write_text(text, encoding="latin-1")
    out = tmp_path / "out"
    code = main(["sweep", str(p), "--serial", "--quiet", "--out", str(out)])
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    if code != 0:
        assert len(err) == 1 and err[0].startswith("esail: error:"), err
        assert not out.exists()
    import shutil

    shutil.rmtree(out, ignore_errors=True)
