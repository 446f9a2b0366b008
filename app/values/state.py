"""The state of one student's session: what every panel is computed from (SI units)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import TypeAlias

ZERO4: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
#: A value per joint: θ1, θ2 (rad), d3 (m), θ4 (rad), or their rates (SI).
Joints: TypeAlias = tuple[float, ...]

#: The two choices of the constant DH angle θ3 the exercise's NB discusses.
THETA3_CHOICES: tuple[str, ...] = ("0", "pi/2")
#: Each choice as the exercise prints it (the NB), and in degrees as the address writes it.
THETA3_LABELS: dict[str, str] = {"0": "0", "pi/2": "π/2"}
THETA3_DEGREES: dict[str, str] = {"0": "0", "pi/2": "90"}


@dataclass(frozen=True)
class StudentState:
    """q, q̇, q̈ ([θ1, θ2, d3, θ4] in rad, m and their rates), parameter overrides (SI),
    the language ("fr" or "en"), the θ3 choice and whether answers are revealed."""

    q: tuple[float, float, float, float] = ZERO4
    qd: tuple[float, float, float, float] = ZERO4
    qdd: tuple[float, float, float, float] = ZERO4
    params: Mapping[str, float] | tuple[tuple[str, float], ...] = ()
    lang: str = "fr"
    theta3: str = "0"
    revealed: frozenset[str] = frozenset()

    def __post_init__(self) -> None:
        # Hashable and canonical, so that equal states share cached panel values.
        items = self.params.items() if isinstance(self.params, Mapping) else self.params
        object.__setattr__(self, "params", tuple(sorted((str(k), v) for k, v in items)))
        for name in ("q", "qd", "qdd"):
            object.__setattr__(self, name, tuple(getattr(self, name)))

    def overrides(self) -> dict[str, float] | None:
        """The parameter overrides as the models take them: a dict, or None for none."""
        return dict(self.params) or None  # type: ignore[arg-type]

    def with_(self, **changes: object) -> StudentState:
        """A copy with some fields changed."""
        return replace(self, **changes)  # type: ignore[arg-type]
