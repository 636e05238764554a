"""MkDocs hooks: pages generated from the code, so they cannot drift from it.

* ``generated/scenarios.md``: the scenario-file reference, from the pydantic models.
* ``generated/tutorials/*.md``: the tutorial scripts (``docs/tutorials/*.py``, jupytext "percent"
  format: ``# %% [markdown]`` cells are text, ``# %%`` cells code), which the test suite executes.
* ``generated/figures/*.png``: the angle-definition figures of the concepts page.
* ``generated/api.md``: the Python API pages, one section per registered analysis
  (:mod:`esail.registry`) after the shared modules.

The docstrings cite each other with Sphinx roles (``:func:`name```); :func:`on_page_content` turns
them into links to the API pages (the role itself is dropped where the target is not rendered).
"""

from __future__ import annotations

import re
from pathlib import Path

DOCS = Path(__file__).resolve().parent
OUT = DOCS / "generated"


def on_pre_build(config, **kwargs) -> None:  # noqa: ARG001 (mkdocs hook signature)
    OUT.mkdir(exist_ok=True)
    (OUT / "tutorials").mkdir(exist_ok=True)
    (OUT / "figures").mkdir(exist_ok=True)
    _scenarios(OUT / "scenarios.md")
    _api(OUT / "api.md")
    for script in sorted((DOCS / "tutorials").glob("*.py")):
        (OUT / "tutorials" / f"{script.stem}.md").write_text(tutorial_markdown(script.read_text()))
    _concept_figures(OUT / "figures")


def tutorial_markdown(text: str) -> str:
    """Percent-format script -> markdown: text cells as they are, code cells fenced."""
    cells = re.split(r"^# %%(.*)$", text, flags=re.M)
    out = []
    head = cells[0].strip()
    if head.startswith('"""'):
        out.append(head.strip('"').strip())
    for marker, body in zip(cells[1::2], cells[2::2]):
        body = body.strip("\n")
        if not body.strip():
            continue
        if "[markdown]" in marker:
            out.append("\n".join(line[2:] if line.startswith("# ") else line.lstrip("#") for line in body.splitlines()))
        else:
            out.append(f"```python\n{body}\n```")
    return "\n\n".join(out) + "\n"


def _type_name(schema: dict, defs: dict) -> str:
    if "$ref" in schema:
        return f"table `{schema['$ref'].split('/')[-1]}`"
    if "anyOf" in schema:
        return " or ".join(_type_name(s, defs) for s in schema["anyOf"] if s.get("type") != "null")
    if "enum" in schema or "const" in schema:
        vals = schema.get("enum") or [schema["const"]]
        return " or ".join(f'`"{v}"`' for v in vals)
    t = schema.get("type", "any")
    if t == "array":
        return f"list of {_type_name(schema.get('items', {}), defs)}"
    if t == "object":
        return "table"
    return {"number": "number", "integer": "integer", "string": "string", "boolean": "true/false"}.get(t, t)


def _scenarios(path: Path) -> None:
    import esail.scenario as sc
    import esail.sweep.scenario  # noqa: F401  (analysis = "sweep")
    from esail.registry import analyses, analysis_module

    for name in analyses():
        analysis_module(name, "scenario")
    lines = ["# Scenario files", "",
             "Generated from the pydantic models that validate the files (`esail.scenario` and the analysis "
             "packages), so it is always the set of keys the code accepts. Every key carries its unit; "
             "unknown keys are errors. Ranges are checked when the file is loaded.", ""]
    seen = set()
    listed = set()
    for kind, model in sc.SCENARIO_TYPES.items():
        if model in listed:  # an older name of an analysis registered beside its name
            continue
        listed.add(model)
        schema = model.model_json_schema()
        defs = schema.get("$defs", {})
        lines += [f"## `analysis = \"{kind}\"`", "", (model.__doc__ or "").strip(), ""]
        tables = [(model.__name__, schema)] + [(n, d) for n, d in defs.items() if n not in seen]
        for name, s in tables:
            seen.add(name)
            lines += [f"### {'top level' if name == model.__name__ else 'table `' + name + '`'}", "",
                      (s.get("description") or "").strip(), "",
                      "| key | type | default | required | meaning and valid range |", "|---|---|---|---|---|"]
            req = set(s.get("required", []))
            for key, prop in s.get("properties", {}).items():
                default = prop.get("default", "")
                default = "" if default is None else f"`{default}`" if not isinstance(default, dict) else "(table)"
                meaning = (prop.get("description") or "").replace("|", "\\|")
                lines.append(f"| `{key}` | {_type_name(prop, defs)} | {default} | {'yes' if key in req else ''} "
                             f"| {meaning} |")
            lines.append("")
    lines += ["The valid range of each number is given by the error message when a value is out of it, e.g. "
              "`model.a_c_mm_s2 = -1: outside the valid range (0, 1000] mm/s^2`; the docstrings of the "
              "models say what each key means. Examples: the `examples/` folder of the repository.", ""]
    path.write_text("\n".join(lines))


def _concept_figures(folder: Path) -> None:
    import numpy as np
    from matplotlib.figure import Figure

    fig = Figure(figsize=(5.2, 4.2), layout="constrained")
    ax = fig.add_subplot()
    an, al = np.radians(50.0), np.radians(19.0)
    ax.annotate("", (1.0, 0.0), (0, 0), arrowprops=dict(arrowstyle="->", lw=1.5))
    ax.text(1.02, -0.04, r"$\hat r$ (from the Sun)")
    ax.annotate("", (np.cos(an), np.sin(an)), (0, 0), arrowprops=dict(arrowstyle="->", lw=1.5, color="C1"))
    ax.text(np.cos(an) + 0.02, np.sin(an), r"$\hat n$ (sail normal)", color="C1")
    ax.annotate("", (0.85 * np.cos(al), 0.85 * np.sin(al)), (0, 0),
                arrowprops=dict(arrowstyle="->", lw=2, color="C0"))
    ax.text(0.86 * np.cos(al), 0.86 * np.sin(al) + 0.03, r"thrust $\mathbf{a}$", color="C0")
    t = np.linspace(0, an, 50)
    ax.plot(0.35 * np.cos(t), 0.35 * np.sin(t), "C1", lw=0.8)
    ax.text(0.3, 0.33, r"pitch $\alpha_n$", color="C1")
    t = np.linspace(0, al, 50)
    ax.plot(0.55 * np.cos(t), 0.55 * np.sin(t), "C0", lw=0.8)
    ax.text(0.57, 0.07, r"cone $\alpha$", color="C0")
    ax.plot([-0.5 * np.sin(an), 0.5 * np.sin(an)], [0.5 * np.cos(an), -0.5 * np.cos(an)], "k", lw=3, alpha=0.3)
    ax.text(-0.55, 0.42, "sail plane", alpha=0.6)
    ax.plot([0.0], [0.0], "ko", ms=4)
    ax.set_xlim(-0.6, 1.6)
    ax.set_ylim(-0.5, 0.95)
    ax.set_aspect("equal")
    ax.axis("off")
    fig.savefig(folder / "angles.png", dpi=100)

    fig = Figure(figsize=(5.2, 4.2), layout="constrained")
    ax = fig.add_subplot()
    psi = np.radians(30.0)
    ax.plot([0], [0], "o", color="gold", ms=14)
    ax.text(0.03, -0.09, "Sun")
    ax.plot([0, np.cos(psi)], [0, np.sin(psi)], "k-")
    ax.plot([np.cos(psi)], [np.sin(psi)], "ko")
    ax.plot([-1.1, 1.1], [0, 0], "k:", lw=0.8)
    ax.text(-1.1, 0.03, "ecliptic")
    ax.plot([-np.cos(psi), np.cos(psi)], [np.sin(psi), np.sin(psi)], "C0--")
    ax.text(-0.9, np.sin(psi) + 0.04, r"displaced orbit, radius $\rho = r\cos\psi$", color="C0")
    t = np.linspace(0, psi, 30)
    ax.plot(0.3 * np.cos(t), 0.3 * np.sin(t), "C1")
    ax.text(0.32, 0.06, r"elevation $\psi$", color="C1")
    ax.text(0.45 * np.cos(psi) - 0.1, 0.45 * np.sin(psi) + 0.05, r"$r$")
    ax.set_aspect("equal")
    ax.axis("off")
    fig.savefig(folder / "displaced.png", dpi=100)

    fig = Figure(figsize=(6.0, 3.2), layout="constrained")
    ax = fig.add_subplot()
    ax.plot([0.0], [0.0], "o", color="gold", ms=14)
    ax.text(-0.05, -0.18, "Sun (-mu, 0)")
    ax.plot([1.0], [0.0], "o", color="C0", ms=7)
    ax.text(0.93, -0.18, "Earth+Moon (1 - mu, 0)")
    ax.plot([0.8], [0.0], "k^", ms=7)
    ax.text(0.66, 0.1, r"AEP at $\rho_{\odot 0}$")
    ax.annotate("", (0.45, 0.0), (0.05, 0.0), arrowprops=dict(arrowstyle="->"))
    ax.text(0.4, 0.05, r"$\hat x$")
    ax.annotate("", (0.05, 0.4), (0.05, 0.0), arrowprops=dict(arrowstyle="->"))
    ax.text(0.08, 0.36, r"$\hat y$")
    ax.text(-0.25, 0.45, "synodic frame: rotates with the Sun-[Earth+Moon] line,\n"
            "origin at the barycentre, length 1 au, time 1/omega", fontsize="small")
    ax.set_xlim(-0.3, 1.3)
    ax.set_ylim(-0.3, 0.6)
    ax.axis("off")
    fig.savefig(folder / "synodic.png", dpi=100)

    fig = Figure(figsize=(5.0, 4.0), layout="constrained")
    ax = fig.add_subplot()
    an = np.radians(25.0)
    ax.annotate("", (0.0, 1.0), (0, 0), arrowprops=dict(arrowstyle="->", lw=1.5))
    ax.text(0.03, 1.0, r"$\hat r = \hat k_I$ (Sun line)")
    ax.annotate("", (np.sin(an), np.cos(an)), (0, 0), arrowprops=dict(arrowstyle="->", lw=1.5, color="C1"))
    ax.text(np.sin(an) + 0.03, np.cos(an) - 0.05, r"$\hat k$ (spin axis, $z_B$)", color="C1")
    t = np.linspace(0, an, 30)
    ax.plot(0.4 * np.sin(t), 0.4 * np.cos(t), "C1", lw=0.8)
    ax.text(0.08, 0.45, r"$\alpha_n$", color="C1")
    ax.plot([-0.7 * np.cos(an), 0.7 * np.cos(an)], [0.7 * np.sin(an), -0.7 * np.sin(an)], "k", lw=3, alpha=0.3)
    ax.text(-0.75, 0.2, "tethers (body x_B, y_B plane)", alpha=0.7, fontsize="small")
    ax.text(-0.75, -0.45, "body frame: z_B on the spin axis; inertial frame: z_I on the Sun line;\n"
            "3-1-2 Euler angles (psi, phi, theta) or quaternions", fontsize="small")
    ax.set_xlim(-0.8, 1.2)
    ax.set_ylim(-0.55, 1.15)
    ax.set_aspect("equal")
    ax.axis("off")
    fig.savefig(folder / "body.png", dpi=100)


# shared modules documented before the analyses, then each analysis's public package and its
# result and scenario modules, then the layers above
_API_SHARED = ("esail.constants", "esail.scales", "esail.errors", "esail.params", "esail.results",
               "esail.registry", "esail.core.propagate", "esail.solarwind", "esail.scenario", "esail.cases",
               "esail.io", "esail.cli_common")
_API_AFTER = ("esail.sweep", *(f"esail.sweep.{m}" for m in ("design", "result", "engine", "store", "cluster", "targets")),
              "esail.papers", "esail.plotting",
              *(f"esail.plotting.{name}" for name in ("transfer", "displaced", "equilibria", "attitude")))


def _api(path: Path) -> None:
    """The API reference: shared modules, each registered analysis, then sweeps, report, plots."""
    from esail.registry import analyses

    lines = ["# Python API", "", "Generated from the docstrings; the list of analyses comes from the registry "
             "(`esail.registry`), so a new analysis appears here without editing this page.", ""]
    lines += ["## Shared modules", ""] + [f"::: {m}\n" for m in _API_SHARED]
    for a in analyses().values():
        lines += [f"## {a.name}: {a.title}", "", f"::: {a.package}", "", f"::: {a.package}.analysis", ""]
    lines += ["## Sweeps, report and figures", ""] + [f"::: {m}\n" for m in _API_AFTER]
    path.write_text("\n".join(lines))


# --- Sphinx roles in docstrings -> cross-references -----------------------------------------------
_ROLE = re.compile(r":(?:func|class|meth|mod|data|attr|obj|exc):<code>(~?)([\w.]+)</code>")


def _public_index() -> dict[str, str]:
    """Short name -> full path of each public esail object whose short name is unambiguous."""
    import importlib
    import pkgutil

    import esail

    seen: dict[str, set[str]] = {}
    for info in pkgutil.walk_packages(esail.__path__, prefix="esail."):
        if any(part.startswith("_") for part in info.name.split(".")):
            continue
        try:
            module = importlib.import_module(info.name)
        except Exception:  # noqa: BLE001 - a module that cannot be imported gets no links
            continue
        for name in getattr(module, "__all__", ()):
            try:
                obj = getattr(module, name)
            except Exception:  # noqa: BLE001
                continue
            home, qualname = getattr(obj, "__module__", None), getattr(obj, "__qualname__", None)
            path = f"{home}.{qualname}" if home and qualname and str(home).startswith("esail") else \
                f"{module.__name__}.{name}"
            seen.setdefault(name, set()).add(path)
    return {name: next(iter(paths)) for name, paths in seen.items() if len(paths) == 1}


_INDEX: dict[str, str] = {}


def sphinx_roles_to_refs(html: str, index: dict[str, str]) -> str:
    """Replace ``:role:<code>name</code>`` by an optional autorefs cross-reference to ``name``.

    ``esail.``-qualified targets are linked as they are; a short name (or ``Class.method``) is
    looked up in ``index``; ``~`` shows the last component only. autorefs renders a target that
    no page documents as plain code.
    """
    def repl(match: re.Match) -> str:
        tilde, target = match.groups()
        shown = target.rsplit(".", 1)[-1] if tilde else target
        head, _, rest = target.partition(".")
        if target.startswith("esail."):
            identifier = target
        elif head in index:
            identifier = index[head] + (f".{rest}" if rest else "")
        else:
            return f"<code>{shown}</code>"
        return f'<autoref identifier="{identifier}" optional><code>{shown}</code></autoref>'

    return _ROLE.sub(repl, html)


def on_page_content(html: str, page, **kwargs) -> str:  # noqa: ARG001 (mkdocs hook signature)
    if ":<code>" not in html:
        return html
    if not _INDEX:
        _INDEX.update(_public_index())
    return sphinx_roles_to_refs(html, _INDEX)
