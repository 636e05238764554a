"""matplotlib figures drawn from result objects.

Every function takes results computed elsewhere, draws them on ``ax`` (a new figure when
``ax=None``) and returns the axes; none computes anything beyond unit conversion for labels.
Figures are built with :class:`matplotlib.figure.Figure`, so no GUI backend is involved.
:func:`new_axes` (module ``figure``) makes the figures, laid out by matplotlib or by fixed margins.
Names load lazily (SPEC 1): ``from esail.plotting import new_axes`` imports matplotlib but not
the thrust tables (scipy.optimize) that the thrust figures' inputs are computed with.
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach(__name__, submod_attrs={
    "figure": ["new_axes"],
    "thrust": ["plot_cone_angle", "plot_gamma", "plot_locus", "plot_cone_and_gamma", "plot_optimal_pitch"],
})
