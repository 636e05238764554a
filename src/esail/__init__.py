"""esail: preliminary mission analysis of Electric Solar Wind Sail spacecraft.

Conventions (stated once, used everywhere)
-------------------------------------------
* SI float64 in every public signature; a non-SI value carries its unit in its name
  (``a_c_mm_s2``, ``alpha_n_deg``, ``tof_days``) and appears only at the edges (CLI, scenario
  files, report). Units are multiplicative constants in :mod:`esail.constants`.
* ``r_hat`` is the Sun-spacecraft unit vector; ``n_hat`` the unit normal to the sail nominal
  plane on the side away from the Sun (``n_hat . r_hat >= 0``); the pitch angle ``alpha_n`` is
  the angle between them, the cone angle ``alpha`` the angle between ``r_hat`` and the thrust.
  ``gamma`` is the thrust magnitude over its Sun-facing value at the same distance.
* The characteristic acceleration ``a_c`` is the thrust acceleration of the Sun-facing sail at
  r = 1 au, in every thrust model.
* Canonical (non-dimensional) values live only inside solvers (:mod:`esail.scales`).
* Solvers return results with ``success``, ``status``, ``message``; bad input raises
  :class:`esail.errors.InputError` naming the parameter, the value and the valid range.

Map of the package
------------------
``constants``, ``scales``, ``errors``   values with units and sources; canonical units; errors
``params``, ``results``, ``registry``   inputs declared once; the result contract; the analyses
``core``                             the propagation layer (``core.propagate``), shared by every analysis
``thrust``                           thrust models (each declares its options and its control law), sail design
``transfer``, ``displaced``,          the analyses, each a package of one shape: model modules,
``equilibria``, ``attitude``          ``kernels``, ``quantities``/``scenario``, ``targets``, ``cli``, ``analysis``
``sweep``                            parameter sweeps and Monte Carlo, serial or on a Dask cluster
``solarwind``                        solar-wind pressure models and the shipped OMNI data
``cases``, ``scenario``, ``io``       named presets; TOML scenario files (pydantic); output files
``papers``                           the reproduction report, one module per paper
``plotting``                         matplotlib figures drawn from result objects
``cli``, ``cli_common``               the ``esail`` command group and what its commands share

Where a new analysis, thrust model, command or backend goes: docs/design.md ("Layout") and
docs/extending.md.
"""

__version__ = "0.1.0"
