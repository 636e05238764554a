"""The transfer analysis as the registry sees it (:data:`ANALYSIS`)."""

from __future__ import annotations

from ..registry import Analysis

__all__ = ["ANALYSIS"]

ANALYSIS = Analysis(name="transfer", package="esail.transfer", title="Minimum-time circle-to-circle transfers by the indirect method",
                    aliases=(), papers=("MT",))
