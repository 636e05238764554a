"""The thrust analysis as the registry sees it (:data:`ANALYSIS`)."""

from __future__ import annotations

from ..registry import Analysis

__all__ = ["ANALYSIS"]

ANALYSIS = Analysis(name="thrust", package="esail.thrust", title="Thrust models of the E-sail: thrust against pitch, cone angle, optimal pitch",
                    aliases=(), papers=())
