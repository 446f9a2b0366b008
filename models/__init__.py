"""SCARA Lab's model of the Adept Cobra i600: one sympy derivation, one numeric evaluator.

* :func:`derive` — the symbolic derivation of questions 1–3 (:class:`Derivation`).
* :func:`evaluate`, :func:`evaluate_batch` — every quantity, numerically, in SI.
* :func:`inverse_geometric_model` — both elbow solutions for a target pose.
* :mod:`models.robot` — the DH table, limits and (illustrative) mass model.

This package imports no viser, no FastAPI and nothing of ``app``.
"""

from models.derivation import Derivation, derive
from models.evaluate import Evaluation, evaluate, evaluate_batch

__all__ = ["Derivation", "Evaluation", "derive", "evaluate", "evaluate_batch"]
