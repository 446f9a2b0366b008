"""The DH table editor's pure parts: which ghost axis a problem colours, the verdict's HTML
(escaped texts only), and cell labels that no other control of the tab has."""

from __future__ import annotations

from app.gui.dh_table_panel import cell_label, result_html
from app.gui.ghost_frames import broken_axes
from app.values.units import ACC_LABELS, JOINT_LABELS, SPEED_LABELS
from models.answers.dh_cells import COLUMNS


def test_a_problem_colours_the_axis_it_is_about() -> None:
    problems = [
        {"row": 2, "column": "alpha", "rule": "sense_axis"},  # z2′ turned the other way
        {"row": 3, "column": "a", "rule": "axis_position"},  # R3′ beside the quill: x3′
        {"row": 4, "column": "d", "rule": "origin_E"},
    ]
    assert broken_axes(problems) == [None, "z", "x", "z"]
    # a misplaced variable: the axis it turns about, z of the row before
    assert broken_axes([{"row": 2, "column": "theta", "rule": "variable_missing"}]) == [
        "z",
        None,
        None,
        None,
    ]
    assert broken_axes([{"row": 9, "rule": "x"}, {"row": "2", "rule": "origin_E"}]) == [None] * 4


def test_the_verdict_html_carries_the_checkers_escaped_texts_and_escapes_its_own() -> None:
    result = {
        "status": "checked",
        "verdict": "wrong",
        "convention": None,
        "message": "Wrong: &lt;b&gt;",
        "problems": [
            {"row": 2, "column": "alpha", "rule": "sense_axis", "message": "Row 2 &amp; z2"}
        ],
        "choices": [],
        "hints": [],
    }
    page = result_html(result, "en")
    assert 'data-testid="dh-problem" data-row="2" data-column="alpha"' in page
    assert "Wrong: &lt;b&gt;" in page and "<b>" not in page
    hostile = dict(result, verdict='"><img src=x onerror=alert(1)>')
    assert "<img" not in result_html(hostile, "en")


def test_cell_labels_are_the_tables_own() -> None:
    labels = [cell_label(r, c) for r in range(1, 5) for c in COLUMNS]
    assert labels[:4] == ["α₁ (rad)", "a₁ (mm)", "θ₁ (rad)", "d₁ (mm)"]
    others = set(JOINT_LABELS) | set(SPEED_LABELS) | set(ACC_LABELS)
    assert len(set(labels)) == 16 and not set(labels) & others
