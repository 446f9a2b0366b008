"""SCARA Lab's model of the Adept Cobra i600: one sympy derivation, one numeric evaluator.

* :func:`derive` — the symbolic derivation of questions 1–3 (:class:`Derivation`).
* :func:`evaluate`, :func:`evaluate_batch` — every quantity, numerically, in SI.
* :func:`forward_dynamics`, :func:`forward_dynamics_batch` — q̈ = H⁻¹(τ − b), in SI.
* :func:`models.motion.inverse_geometric_model.inverse_geometric_model` — both elbows for a target.
* :mod:`models.derivation.robot` — the DH table, limits and (illustrative) mass model.

The numeric entry points import no sympy (they run the code generated from the
derivation), so ``import models; models.evaluate(q)`` is ready in a fraction of a
second; :func:`derive` imports sympy on first use. This package imports no viser,
no FastAPI and nothing of ``app``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from models.numeric.dynamics import forward_dynamics, forward_dynamics_batch
from models.numeric.evaluate import Evaluation, evaluate, evaluate_batch

if TYPE_CHECKING:
    from models.derivation.derive import Derivation, derive

__all__ = [
    "Derivation",
    "Evaluation",
    "derive",
    "evaluate",
    "evaluate_batch",
    "forward_dynamics",
    "forward_dynamics_batch",
]


def __getattr__(name: str) -> Any:
    if name in ("Derivation", "derive"):
        from models.derivation import derive as derivation

        return getattr(derivation, name)
    raise AttributeError(f"module 'models' has no attribute {name!r}")
