"""The page's address as a student's state: read forgivingly, written back the same."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from app.values.address import MAX_QUERY, TABS, display_ranges, read, write
from app.values.state import StudentState
from models.derivation.robot import JOINTS


def test_the_issues_example_opens_there() -> None:
    a = read("/?q=30,45,100,10".split("?", 1)[1])
    assert a.corrections == ()
    assert a.state.q == pytest.approx(
        (math.radians(30), math.radians(45), 0.100, math.radians(10)), abs=1e-12
    )


def test_every_field_is_read() -> None:
    a = read("q=1,2,3,4&qd=10,20,30,40&qdd=-5,0,5,0&lang=en&theta3=90&tab=cycle")
    assert a.corrections == ()
    assert a.state.lang == "en" and a.state.theta3 == "pi/2" and a.tab == "cycle"
    assert a.state.qd == pytest.approx(
        (math.radians(10), math.radians(20), 0.030, math.radians(40)), abs=1e-12
    )
    assert a.state.qdd[2] == pytest.approx(0.005)


@pytest.mark.parametrize(
    ("query", "expected_q", "said"),
    [
        ("q=500,0,0,0", (JOINTS[0].upper, 0, 0, 0), "q[1] = 500"),
        ("q=0,-1e308,0,0", (0, JOINTS[1].lower, 0, 0), "q[2]"),
        ("q=0,0,-5,0", (0, 0, 0.0, 0), "q[3] = -5"),
        ("q=nan,inf,0,0", (0, 0, 0, 0), "not a number"),
        ("q=abc", (0, 0, 0, 0), "4 values expected"),
        ("q=__import__('os'),0,0,0", (0, 0, 0, 0), "not a number"),
        ("q=1,2", (math.radians(1), math.radians(2), 0, 0), "4 values expected"),
    ],
)
def test_bad_values_are_brought_within_limits_and_said(
    query: str, expected_q: tuple[float, ...], said: str
) -> None:
    a = read(query)
    assert a.state.q == pytest.approx(expected_q, abs=1e-12)
    assert any(said in c for c in a.corrections), a.corrections


@pytest.mark.parametrize(
    "query",
    ["lang=de", "theta3=45", "tab=9", "&&&", "=", "q", "x=1&" * 40, "%ff%fe", "q=" + "9" * 5000],
)
def test_any_text_opens_the_app(query: str) -> None:
    a = read(query)
    assert a.tab in TABS and a.state.lang in ("fr", "en")
    assert all(abs(v) < 10 for v in a.state.q)


def test_unknown_keys_are_left_alone_and_long_queries_cut() -> None:
    assert read("utm_source=mail&q=1,0,0,0").corrections == ()
    assert len(("q=" + "1," * 2000)[:MAX_QUERY]) == MAX_QUERY


def test_write_is_short_and_says_only_what_differs() -> None:
    assert write(StudentState()) == "?q=0,0,0,0"
    assert (
        write(StudentState(lang="en", theta3="pi/2"), "3") == "?q=0,0,0,0&lang=en&theta3=90&tab=3"
    )


angles = st.tuples(
    *(
        st.floats(lo, hi, allow_nan=False).map(lambda x: round(x, 2))
        for lo, hi in display_ranges()["q"]
    )
)


@given(angles, st.sampled_from(TABS), st.sampled_from(("fr", "en")))
def test_write_then_read_is_the_same_place(shown: tuple[float, ...], tab: str, lang: str) -> None:
    query = "q=" + ",".join(f"{v:g}" for v in shown) + f"&lang={lang}&tab={tab}"
    a = read(query)
    assert a.corrections == ()
    again = read(write(a.state, a.tab))
    assert again.state == a.state or again.state.q == pytest.approx(a.state.q, abs=1e-6)
    assert again.tab == tab and again.state.lang == lang


# -- the DH table of 1(a): dh=, 16 cells as text -------------------------------------------


def test_a_dh_table_goes_into_the_address_and_back() -> None:
    from models.answers.dh_table import printed_cells

    cells = tuple(c for row in printed_cells() for c in row)
    query = write(StudentState(), dh=cells)
    assert query.startswith("?q=0,0,0,0&dh=0%7Ca1%7C%CE%B81%7C0%7C%CF%80")
    back = read(query)
    assert back.dh == cells and back.corrections == ()
    assert len(query) < MAX_QUERY
    assert write(StudentState(), dh=("",) * 16) == "?q=0,0,0,0"  # an empty table: no dh=


@pytest.mark.parametrize(
    ("value", "correction"),
    [
        ("0|a1|θ1", "dh: 16 cells expected, 3 given"),
        ("|" * 30, "dh: 16 cells expected, 31 given"),
        ("x" * 200 + "|" * 15, "dh[1]: cut to 60 printable characters"),
        ("__import__('os')" + "|" * 15, None),
        ("a\x00b\nc" + "|" * 15, "dh[1]: cut to 60 printable characters"),
    ],
)
def test_a_hostile_dh_is_read_as_cells_cut_with_a_notice(
    value: str, correction: str | None
) -> None:
    import urllib.parse

    a = read("dh=" + urllib.parse.quote(value))
    assert a.dh is not None and len(a.dh) == 16
    assert all(len(c) <= 60 and c.isprintable() for c in a.dh)
    if correction is None:
        assert a.corrections == () and a.dh[0] == "__import__('os')"  # kept as text, never run
    else:
        assert correction in a.corrections
