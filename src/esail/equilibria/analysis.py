"""The equilibria analysis as the registry sees it (:data:`ANALYSIS`)."""

from __future__ import annotations

from ..registry import Analysis

__all__ = ["ANALYSIS"]

ANALYSIS = Analysis(name="equilibria", package="esail.equilibria", title="Artificial equilibrium points near L1 kept by voltage feedback",
                    aliases=("aep",), papers=("AEP",))
