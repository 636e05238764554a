"""The "add an analysis" checklist of docs/extending.md, followed by a minimal third-party package.

The package lives in a temporary directory with its own ``.dist-info`` (so ``importlib.metadata``
finds its entry point the way it finds an installed package's); esail is not edited. The checks
run in a subprocess, so the registry of this test process is untouched.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

FILES = {
    "esail_demo/__init__.py": '"""A minimal third-party esail analysis: the square of a number."""\n',
    "esail_demo/kernels.py": '''
        def square(x: float) -> float:
            return x * x
    ''',
    "esail_demo/analysis.py": '''
        from dataclasses import dataclass
        from pathlib import Path

        from esail.registry import Analysis

        ANALYSIS = Analysis(name="demo", package="esail_demo", title="the square of a number", aliases=("sq",))


        @dataclass(frozen=True)
        class DemoResult:
            value: float
            success: bool = True
            status: int = 0
            message: str = "computed"


        def run(spec):
            from .kernels import square

            return DemoResult(square(spec.demo.x))


        def write_outputs(result, directory: Path):
            path = directory / "value.txt"
            path.write_text(f"{result.value!r}\\n")
            return [path]
    ''',
    "esail_demo/scenario.py": '''
        from typing import Literal

        from esail.params import Quantity
        from esail.scenario import ScenarioModel, register_scenario

        X = Quantity("x", 1.0, -10.0, 10.0, key="x", doc="The number to square")


        class DemoSpec(ScenarioModel):
            x: X.field() = 2.0


        @register_scenario("demo")
        class DemoScenario(ScenarioModel):
            analysis: Literal["demo"]
            demo: DemoSpec = DemoSpec()
    ''',
    "esail_demo/targets.py": '''
        from esail.sweep.targets import Target, register_target

        from .scenario import X


        def demo_point(x: float) -> dict:
            return {"square": x * x}


        register_target(Target("demo", demo_point, {"x": X}, {"square": "-, x squared"}, "the square of x"))
    ''',
    "esail_demo/cli.py": '''
        from pathlib import Path

        import click

        from .scenario import X


        @click.command("demo")
        @click.argument("scenario", required=False, type=click.Path(path_type=Path))
        @X.option(default_text="2")
        @click.option("--out", type=click.Path(path_type=Path), default=Path("esail-demo"))
        def command(scenario, out, **options):
            """Square a number."""
            from esail.cli_common import scenario_spec
            from esail.io import atomic_output_dir

            from .analysis import run, write_outputs

            spec = scenario_spec("demo", scenario, None, options, table="demo")
            result = run(spec)
            with atomic_output_dir(out) as tmp:
                write_outputs(result, tmp)
            click.echo(f"square = {result.value:g}")
    ''',
    "esail_demo-0.1.dist-info/METADATA": "Metadata-Version: 2.1\nName: esail-demo\nVersion: 0.1\n",
    "esail_demo-0.1.dist-info/entry_points.txt": "[esail.analyses]\ndemo = esail_demo.analysis:ANALYSIS\n",
}


def _package(root: Path) -> None:
    for rel, text in FILES.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text).lstrip("\n"))


def _esail(root: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(root), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run([sys.executable, "-m", "esail.cli", *args], capture_output=True, text=True, env=env,
                          cwd=cwd, timeout=300)


def test_a_third_party_analysis_plugs_in(tmp_path: Path) -> None:
    _package(tmp_path / "pkg")
    root = tmp_path / "pkg"
    r = _esail(root, "--help", cwd=tmp_path)
    assert r.returncode == 0 and "demo" in r.stdout, r.stdout + r.stderr

    r = _esail(root, "demo", "--x", "3", "--out", str(tmp_path / "o1"), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "square = 9" in r.stdout
    assert (tmp_path / "o1" / "value.txt").read_text().strip() == "9.0"

    (tmp_path / "s.toml").write_text('analysis = "sq"\n[demo]\nx = -4.0\n')  # the alias reads too
    r = _esail(root, "demo", str(tmp_path / "s.toml"), "--out", str(tmp_path / "o2"), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "o2" / "value.txt").read_text().strip() == "16.0"

    r = _esail(root, "demo", "--x", "11", "--out", str(tmp_path / "o3"), cwd=tmp_path)
    assert r.returncode == 2 and "x = 11.0" in r.stderr and "[-10, 10]" in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and not (tmp_path / "o3").exists()

    (tmp_path / "sweep.toml").write_text(
        'analysis = "sweep"\ntarget = "demo"\n[grid]\nx = [1.0, 2.0, 3.0]\n')
    r = _esail(root, "sweep", str(tmp_path / "sweep.toml"), "--serial", "--quiet", "--out", str(tmp_path / "o4"),
               cwd=tmp_path)
    assert r.returncode == 0, r.stderr
