""" "One field per entry" for a matrix or vector checked whole: a checkbox, and under it one
text field per entry, row by row, the size of the result chosen (built only when the
checkbox is ticked; rebuilt when another result is chosen).

The fields are plain viser text inputs (viser's ``add_html`` has no input events, so a
single HTML grid cannot be typed in); each is labelled with its (row, column), 1-based as
the course writes them. A grid with at least one field filled is the answer, as a JSON
array of rows would be in the API; otherwise the one-field text is.
"""

from __future__ import annotations

import contextlib
from typing import TYPE_CHECKING, Any

from app.i18n import table

if TYPE_CHECKING:
    import viser


class EntryGrid:
    """The grid of one question's "check my answer" (see the module's docstring)."""

    def __init__(self, gui: viser.GuiApi, shapes: dict[str, tuple[int, int]], lang: str) -> None:
        """``shapes``: the results checked whole that get a grid, by id: (rows, columns)."""
        self.gui = gui
        self.shapes = shapes
        self.cells: list[list[Any]] = []
        self.quantity: str | None = None
        w = table("check_grid", lang)
        self.toggle = gui.add_checkbox(w["toggle"], False, hint=w["help"], visible=False)
        self.box = gui.add_folder(None, visible=False)
        self.toggle.on_update(lambda _: self.show(self.quantity))

    def show(self, quantity: str | None) -> None:
        """Lay out the grid of ``quantity`` (none for a result that is not a matrix)."""
        self.quantity = quantity
        shape = self.shapes.get(quantity or "")
        with contextlib.suppress(Exception):  # the tab may have closed meanwhile
            self.toggle.visible = shape is not None
            wanted = shape if shape is not None and self.toggle.value else None
            current = (len(self.cells), len(self.cells[0])) if self.cells else None
            if wanted == current:
                return
            for row in self.cells:
                for handle in row:
                    handle.remove()
            self.cells = []
            self.box.visible = wanted is not None
            if wanted is None:
                return
            rows, cols = wanted
            with self.box:
                self.cells = [
                    [self.gui.add_text(f"({i + 1}, {j + 1})", "") for j in range(cols)]
                    for i in range(rows)
                ]

    def answer(self) -> list[list[str]] | None:
        """The entries typed, row by row, when the grid is shown and one at least is filled."""
        if not self.cells or not self.toggle.value:
            return None
        grid = [[str(h.value).strip() for h in row] for row in self.cells]
        return grid if any(e for row in grid for e in row) else None
