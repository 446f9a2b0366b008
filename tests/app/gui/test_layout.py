"""Where the panels go, from the width of the browser's canvas (:class:`Layout`)."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from app.gui.controls import (
    CONTROL_PANEL_WIDTH,
    PHONE_LAYOUT_MAX_WIDTH,
    TABLET_PANEL_SHARE,
    TABLET_PANEL_WIDTH,
    WIDE_LAYOUT_MIN_WIDTH,
    Layout,
)
from app.html.style import PHONE_MAX_WIDTH_PX, page_css


def test_the_phone_layout_is_viser_s_bottom_sheet_and_the_page_css_s() -> None:
    """The server builds a phone's GUI exactly where viser shows its bottom sheet and the
    page's CSS lays it out (one breakpoint, not 700 px here and 576 px there)."""
    assert PHONE_LAYOUT_MAX_WIDTH == PHONE_MAX_WIDTH_PX
    assert Layout.for_width(PHONE_MAX_WIDTH_PX - 1).phone
    assert not Layout.for_width(PHONE_MAX_WIDTH_PX).phone
    assert f"@media (max-width: {PHONE_MAX_WIDTH_PX - 0.02}px)" in page_css()


@given(st.integers(min_value=PHONE_MAX_WIDTH_PX, max_value=WIDE_LAYOUT_MIN_WIDTH - 1))
def test_a_tablet_s_column_is_wider_than_a_desktop_s_and_leaves_the_scene_room(
    width: int,
) -> None:
    layout = Layout.for_width(width)
    assert not layout.wide and not layout.phone
    assert CONTROL_PANEL_WIDTH <= layout.column <= TABLET_PANEL_WIDTH
    if width * TABLET_PANEL_SHARE >= CONTROL_PANEL_WIDTH:  # a column above the minimum
        assert width - layout.column > width / 2


@given(st.integers(min_value=WIDE_LAYOUT_MIN_WIDTH, max_value=8000))
def test_a_wide_screen_keeps_the_desktop_column(width: int) -> None:
    layout = Layout.for_width(width)
    assert layout.wide and layout.column == CONTROL_PANEL_WIDTH
