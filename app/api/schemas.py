"""Response models of the JSON API (SI units throughout); the requests are in
:mod:`app.requests`."""

from __future__ import annotations

import html
from typing import Any, Literal

from pydantic import BaseModel


class TauTerms(BaseModel):
    inertial: list[float]
    centrifugal: list[float]
    coriolis: list[float]
    gravity: list[float]


class PanelResponse(BaseModel):
    """The fields of ``models.evaluate``, unchanged (SI), plus ``units`` and ``C_pairs``."""

    A04: list[list[float]]
    A: list[list[list[float]]]
    A_theta3_half_pi: list[list[list[float]]]
    J_R0: list[list[float]]
    J_R2: list[list[float]]
    det_J_R0: float
    det_J_R2: float
    singularity_index: float
    singular: bool
    v_E: list[float]
    omega_4: list[float]
    T: float
    T_bodies: list[float]
    V: float
    H: list[list[float]]
    B: list[list[float]]
    C: list[list[float]]
    G: list[float]
    tau: list[float]
    tau_terms: TauTerms
    power: list[float]
    outside_limits: list[str]
    over_speed_limits: list[str]
    units: dict[str, str]
    C_pairs: list[list[int]]


class Health(BaseModel):
    status: Literal["ok", "starting", "down"]
    version: str
    reason: str | None = None


def error_body(field: str, message: str) -> dict[str, Any]:
    """Build the shape of every error the API returns: FastAPI's ``detail`` list.

    Parameters
    ----------
    field : str
        The field, dotted (``"params.m1"``), or ``"body"``.
    message : str
        The sentence; it may quote what the client sent, so its markup characters are
        escaped (``<``, ``>``, ``&``; quotes stay readable in a sentence).

    Returns
    -------
    dict
        ``{"detail": [{"loc": ["body", …], "msg": …, "type": "value_error"}]}``.
    """
    loc = ["body", *field.split(".")] if field and field != "body" else ["body"]
    text = html.escape(message, quote=False)
    return {"detail": [{"loc": loc, "msg": text, "type": "value_error"}]}
