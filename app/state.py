"""The state of one student's session: what every panel is computed from (SI units)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType

ZERO4: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)

#: The two choices of the constant DH angle θ3 the exercise's NB discusses.
THETA3_CHOICES: tuple[str, ...] = ("0", "pi/2")


@dataclass(frozen=True)
class StudentState:
    """q, q̇, q̈ ([θ1, θ2, d3, θ4] in rad, m and their rates), parameter overrides (SI),
    the language ("fr" or "en"), the θ3 choice and whether answers are revealed."""

    q: tuple[float, float, float, float] = ZERO4
    qd: tuple[float, float, float, float] = ZERO4
    qdd: tuple[float, float, float, float] = ZERO4
    params: Mapping[str, float] = field(default_factory=lambda: MappingProxyType({}))
    lang: str = "fr"
    theta3: str = "0"
    revealed: frozenset[str] = frozenset()

    def with_(self, **changes: object) -> StudentState:
        """A copy with some fields changed."""
        return replace(self, **changes)  # type: ignore[arg-type]
