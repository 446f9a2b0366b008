"""The DH table's 16 inputs are GUI values like any other: a hostile websocket value (not
text, 100,000 characters, code, HTML) is refused with a notice naming its row and column,
escaped, and the tab keeps working; typed right, the ghost frames are the figure's.

In-process (:func:`tests.support.classroom_client.in_process_server`), so that the test holds
the tab's Session; the tab is a raw websocket client, as a browser connects.
"""

from __future__ import annotations

import weakref
from typing import Any

import numpy as np

from app.gui.dh_table_panel import cell_label
from models.answers.dh_cells import COLUMNS
from models.answers.dh_table import figure_frames, printed_cells
from tests.support.classroom_client import in_process_server, open_tab, run_in_thread

WAIT = 30.0


def test_hostile_cells_are_refused_and_the_printed_table_draws_the_figures_frames(
    sessions_built: list[weakref.ref[Any]],
) -> None:
    with in_process_server("dh-table-hostile-key-0123") as (url, _room, _viser):

        async def scenario() -> None:
            tab = await open_tab(url, "dh-student")
            try:
                session = sessions_built[-1]()
                assert session is not None
                alpha1 = tab.find(cell_label(1, "alpha"), "GuiTextMessage")
                for value in (12345, None, ["π"]):  # not text: read as an empty cell
                    await tab.set_value(alpha1, value)
                assert await tab.wait_until(lambda: session.dh_table.cells[0] == "", WAIT)
                for value in (
                    "x" * 100_000,
                    "__import__('os').system('id')",
                    "<img src=x onerror=alert(1)>",
                ):
                    await tab.set_value(alpha1, value)
                    assert await tab.wait_until(
                        lambda v=value: session.dh_table.cells[0] == v[:240], WAIT
                    )
                    assert await tab.wait_until(lambda: tab.html("dh-notice") is not None, WAIT)
                    notice = tab.html("dh-notice") or ""
                    assert "Row 1, column α" in notice or "Ligne 1, colonne α" in notice
                    assert "<img" not in notice
                    assert session.dh_table.table is None and not session.dh_table.ghosts.visible
                await tab.move("θ1 (°)", 20.0)  # still a working tab
                assert await tab.wait_until(lambda: tab.theta1() == 20.0, WAIT)
                for r, row in enumerate(printed_cells(), start=1):
                    for column, text in zip(COLUMNS, row, strict=True):
                        await tab.set_value(tab.find(cell_label(r, column), "GuiTextMessage"), text)
                assert await tab.wait_until(lambda: session.dh_table.ghosts.visible, WAIT)
                expected = figure_frames(session.state.q)
                for k, (wxyz, position) in enumerate(session.dh_table.ghosts.poses):
                    assert np.allclose(position, expected[k][:3, 3], atol=1e-12)
                    assert wxyz is not None
                assert await tab.wait_until(lambda: tab.html("dh-notice") is None, WAIT)
            finally:
                await tab.close()

        run_in_thread(scenario)
