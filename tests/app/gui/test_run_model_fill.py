""" "Run my model": a τ or an entry of B or C checked above fills its place in the fields, and
keeps what the student typed in the other places."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

from app.gui.run_model_panel import RunModelControls
from models.answers.notation_matrix import split_matrix
from models.answers.student_coefficients import COEFFICIENTS


def controls() -> Any:
    runner: Any = RunModelControls(None, lambda: "", lambda *a: None)  # type: ignore[arg-type]
    runner.fields = [SimpleNamespace(value="") for _ in range(4)]
    runner.matrices = {name: SimpleNamespace(value="") for name in COEFFICIENTS}
    return runner


def test_checked_entries_fill_their_places_and_keep_the_rest() -> None:
    runner = controls()
    runner.fill("C[0,0]", "2 a1 s2 (m2 lG2 + m3 a2)")
    runner.fill("tau2", "H21 th1dd")
    grid = split_matrix(runner.matrices["C"].value)
    assert len(grid) == 4 and {len(r) for r in grid} == {6}
    assert grid[0][0] == "2 a1 s2 (m2 lG2 + m3 a2)" and grid[3][5] == "0"
    assert runner.fields[1].value == "H21 th1dd" and runner.matrices["B"].value == ""
    # The student's own edit of another entry is kept when the next entry is checked.
    runner.matrices["B"].value = "0 & k & 0 & 0; 1 & 0 & 0 & 0; 0 & 0 & 0 & 0; 0 & 0 & 0 & 0"
    runner.fill("B[1,0]", "a1 s2")
    assert split_matrix(runner.matrices["B"].value)[0][1] == "k"
    assert split_matrix(runner.matrices["B"].value)[1][0] == "a1 s2"
    # A grid answer (a whole) or an id out of range fills nothing.
    before = runner.matrices["B"].value
    runner.fill("B[7,7]", "x")
    runner.fill("B[0,0]", [["x"]])
    assert runner.matrices["B"].value == before
