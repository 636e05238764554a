site_name: esail
site_description: Preliminary mission analysis of Electric Solar Wind Sail spacecraft
repo_name: esail
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  font: false            # no web fonts: the site works offline
  features: [navigation.sections, content.code.copy]
hooks:
  - docs/hooks.py        # generates the scenario reference, the tutorial pages and the concept figures
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            show_source: false
            docstring_style: numpy
            docstring_section_style: table   # Parameters, Returns, Raises as tables
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
markdown_extensions:
  - admonition
  - tables
  - toc: {permalink: true}
  - pymdownx.superfences
  - pymdownx.arithmatex: {generic: true}
exclude_docs: |
  /hooks.py
  /tutorials/
nav:
  - Home: index.md
  - Installation: install.md
  - Concepts and conventions: concepts.md
  - Tutorials:
      - Thrust models: generated/tutorials/thrust_models.md
      - Displaced orbits: generated/tutorials/displaced_orbits.md
      - Sweeps and Monte Carlo (also on a cluster): generated/tutorials/sweeps.md
      - Minimum-time transfers: generated/tutorials/transfers.md
      - Three-dimensional transfers: generated/tutorials/transfers_3d.md
      - Real bodies on real dates: generated/tutorials/real_bodies.md
      - Equilibrium points and Monte Carlo: generated/tutorials/equilibria.md
      - Attitude dynamics: generated/tutorials/attitude.md
      - Flying the steering law: generated/tutorials/fly.md
  - Guides:
      - Propagation layer: propagation.md
      - Minimum-time transfers: transfer.md
      - Artificial equilibrium points: equilibria.md
      - Attitude dynamics and torque removal: attitude.md
      - Real bodies, dates and OEM files: bodies.md
      - Flying the steering law: fly.md
      - Benchmarks: benchmarks.md
  - Reference:
      - Scenario files: generated/scenarios.md
      - Python API: generated/api.md
      - Reproduction report: report.md
      - Notes on the papers: papers-notes.md
  - Extending esail: extending.md
  - Design decisions: design.md
