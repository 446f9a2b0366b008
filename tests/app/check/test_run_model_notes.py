"""The notes beside a run of the student's model: a run cut short says so, whichever of the
two runs it is, in both languages."""

from __future__ import annotations

from typing import Any

import pytest

from app.check.run_model import _notes
from app.i18n import table


def run(stopped: dict[str, Any]) -> dict[str, Any]:
    return {
        "default_qd": False,
        "qd0": (0.0, 0.0, 0.0, 0.0),
        "held": [],
        "notes": [],
        "stopped": stopped,
        "t": [0.0, 0.5, 1.25],
    }


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_a_true_run_cut_short_is_said_with_where_both_curves_end(lang: str) -> None:
    w = table("run_model", lang)
    notes = _notes(run({"student": None, "true": {"reason": "budget", "message": ""}}), w)
    assert [n["code"] for n in notes] == ["stopped_true"]
    assert "1.25" in notes[0]["text"]
    assert w["stopped_budget"] in notes[0]["text"]


@pytest.mark.parametrize("lang", ["fr", "en"])
def test_whole_runs_have_no_stop_note(lang: str) -> None:
    assert _notes(run({"student": None, "true": None}), table("run_model", lang)) == []


def test_the_notes_carry_no_html_escapes_of_the_apps_own_words() -> None:
    notes = _notes(run({"student": {"reason": "budget"}, "true": None}), table("run_model", "fr"))
    assert "s'est arrêté" in notes[0]["text"] and "&#x27;" not in notes[0]["text"]
