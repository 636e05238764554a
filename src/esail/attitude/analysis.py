"""The attitude analysis as the registry sees it (:data:`ANALYSIS`)."""

from __future__ import annotations

from ..registry import Analysis

__all__ = ["ANALYSIS"]

ANALYSIS = Analysis(name="attitude", package="esail.attitude", title="Attitude of a spinning E-sail with curved tethers; torque removal",
                    aliases=(), papers=("ATT",))
