"""What the Simulation part writes about a result: the report under the buttons (the
integrator, its error or tolerances, energy, contacts; the statics' torques; the control
law and its tracking), the notice of a run that stopped early, and the joint-speed bars of
a resolved-rate run. Text and trusted HTML only, from a result of
:func:`app.values.simulation.simulate`; every interface string from content/ui.toml."""

from __future__ import annotations

import math
from html import escape
from typing import Any

import numpy as np

from app.html.style import BAD, BAR_TRACK, NEUTRAL
from app.i18n import t
from app.values.units import DISPLAY_FACTORS, JOINT_NAMES
from models.simulation.budget import DEFAULT_CPU_SECONDS

JOINTS = ("θ1", "θ2", "d3", "θ4")


def fmt(values: Any, digits: int = 3) -> str:
    """(+1.234, +0.000, …), with no "-0.000" for a rounding residue."""
    tiny = 0.5 * 10.0**-digits
    return (
        "(" + ", ".join(f"{0.0 if abs(v) < tiny else float(v):+.{digits}f}" for v in values) + ")"
    )


def stopped_text(r: dict[str, Any], lang: str) -> str | None:
    """What the tab says when the run did not complete, or ran with a step beyond the
    stable one (None when it did neither)."""
    report = r["integration"]
    step, longest = report.get("step"), report.get("stable_step")
    beyond = bool(step and longest and step > longest)
    stopped = not report.get("completed", True) and report.get("stopped")
    reason = report["stopped"]["reason"] if stopped else None
    if beyond and reason in (None, "diverged"):
        return t("sim_stopped_unstable", lang, h=f"{step * 1000:.3g}", hs=f"{longest * 1000:.3g}")
    if reason is None:
        return None
    return t(
        f"sim_stopped_{reason}",
        lang,
        t=f"{report['t_reached']:.3f}",
        duration=f"{float(r['t'][-1]) if r['t'] else 0.0:.3f}",
        cpu=f"{r.get('budget', {}).get('cpu_seconds', DEFAULT_CPU_SECONDS):g}",
    )


def error_text(integration: dict[str, Any], lang: str) -> str:
    """The error estimate and how it was obtained (rk4), or the tolerances (adaptive)."""
    error = integration.get("error_estimate")
    if integration.get("rtol") is not None and integration.get("method") != "rk4":
        rtol, atol = f"{integration['rtol']:g}", f"{integration['atol']:g}"
        return t("sim_tolerances", lang, rtol=rtol, atol=atol)
    if error is None:
        return t("sim_error_estimate", lang, error=t("sim_error_unavailable", lang))
    if integration.get("error_order") is not None:
        order = f"{integration['error_order']:.2f}"
        text = t("sim_error_order", lang, error=f"{error:.1e}", order=order)
    else:
        text = t("sim_error_as_is", lang, error=f"{error:.1e}")
    return t("sim_error_estimate", lang, error=text)


def report_lines(r: dict[str, Any], lang: str) -> list[str]:
    """The report's lines for a result (plain text, escaped by :func:`report_html`)."""
    lines = []
    integration = r["integration"]
    if r["scenario"] == "statics":
        lines.append(t("sim_statics_result", lang, tau=fmt(r["tau_F"]), total=fmt(r["tau"][0])))
        if r["singular"]:
            lines.append(t("sim_radial", lang, tau=fmt(r["tau_radial"], 6)))
    elif r["scenario"] == "resolved_rate":
        step = f"{integration['method']}, {integration['step'] * 1000:g} ms"
        lam = f"{integration['damping_max'] * 1000:g}"
        lines.append(t("sim_report_rate", lang, method=step, lam=lam))
    else:
        lost = r["energy_lost"][-1] if r.get("energy_lost") else 0.0
        lines.append(
            t(
                "sim_report",
                lang,
                method=integration["method"],
                error=error_text(integration, lang) or "—",
                lost=f"{lost:.4f}",
                contacts=len(integration.get("contacts", [])),
            )
        )
    if r["scenario"] == "control":
        offset = f"{r['static_offset'][2] * 1000:+.2f}"
        lines.append(t(f"sim_law_{r['controller']}", lang, offset=offset))
        worst = np.asarray(r["tracking_error_max"]) * DISPLAY_FACTORS
        text = ", ".join(
            f"{n} {v:.3g} {'mm' if n == 'd3' else '°'}" for n, v in zip(JOINTS, worst, strict=True)
        )
        lines.append(t("sim_tracking", lang, errors=text))
    return lines


def report_html(r: dict[str, Any], lang: str) -> str:
    """The report as the part shows it (``data-testid="sim-report"``)."""
    body = "".join(f"<div>{escape(x)}</div>" for x in report_lines(r, lang))
    return f'<div data-testid="sim-report" style="font-size:0.85em">{body}</div>'


def speed_bars_html(r: dict[str, Any], k: int, lang: str) -> str:
    """A resolved-rate run at sample ``k``: each joint's speed over its limit, and what
    limited the motion (the damping near a singularity, a saturated joint, or nothing)."""
    cells = []
    for name, x in zip(JOINTS, np.asarray(r["speed_ratio"][k]), strict=True):
        red = x >= 0.999
        colour = BAD if red else NEUTRAL
        cells.append(
            f'<div style="display:flex;align-items:center;height:14px;font-size:0.75em">'
            f'<span style="width:30px">{name}</span>'
            f'<span style="flex:1;height:9px;background:{BAR_TRACK}">'
            f'<span data-testid="speed-bar-{name}" data-at-limit="{str(red).lower()}" '
            f'style="display:block;width:{min(x, 1.0) * 100:.1f}%;height:9px;'
            f'background:{colour}"></span></span>'
            f'<span style="width:50px;text-align:right">{x * 100:.0f} %</span></div>'
        )
    v = np.asarray(r["v_achieved"][k]) * np.array([1000, 1000, 1000, 180 / math.pi])
    joint = r["saturating"][k] if r.get("saturating") else None
    lam = float(r["damping"][k]) if r.get("damping") else 0.0
    if lam > 0:
        note = t("sim_singular_damped", lang, lam=f"{lam * 1000:.1f}", v=fmt(v, 1))
    elif joint is not None:
        name = JOINT_NAMES.get(joint, joint)
        note = t("sim_saturation", lang, joint=name, scale=f"{r['scale'][k]:.3f}", v=fmt(v, 1))
    else:
        note = t("sim_no_saturation", lang)
    return (
        '<div data-testid="sim-speeds">'
        + "".join(cells)
        + f'<div style="font-size:0.8em">{escape(note)}</div></div>'
    )
