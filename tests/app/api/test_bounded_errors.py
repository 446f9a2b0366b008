"""``app.requests.bounded_errors``: the first errors, then one count, and every item names a
place in the request (the API's 422s promise a field; schemathesis once found an empty one)."""

from __future__ import annotations

from typing import Any

from hypothesis import given
from hypothesis import strategies as st

from app.requests import MAX_ERRORS, bounded_errors

PART = st.one_of(st.sampled_from(["q", "qd", "params", "", "0"]), st.integers(0, 3))
LOC = st.lists(PART, min_size=1, max_size=4)


def _errors(locs: list[list[Any]]) -> list[dict[str, Any]]:
    return [{"loc": tuple(loc), "msg": "bad", "type": "value_error", "input": 1} for loc in locs]


@given(st.lists(LOC, max_size=30), st.sampled_from([(), ("body",)]))
def test_the_first_errors_then_one_count_at_their_shared_place(
    locs: list[list[Any]], prefix: tuple[str, ...]
) -> None:
    out = bounded_errors(_errors(locs), prefix=prefix)
    whole = [[*prefix, *loc] for loc in locs]
    shown = whole[:MAX_ERRORS]
    assert [e["loc"] for e in out[:MAX_ERRORS]] == shown
    assert all("input" not in e for e in out)
    counted = whole[MAX_ERRORS:]
    if not counted:
        assert len(out) == len(locs)
        return
    assert len(out) == MAX_ERRORS + 1
    count = out[-1]
    noun = "error" if len(counted) == 1 else "errors"
    assert count["msg"] == f"and {len(counted):,} more {noun}"
    assert count["type"] == "too_many_errors"
    where = count["loc"]
    assert where, count  # never an empty place
    shared = all(loc[: len(where)] == where for loc in counted)
    # Either the place they all share (and no longer one is shared by all)…
    if shared:
        longer = [loc[: len(where) + 1] for loc in counted]
        assert len(where) == min(map(len, counted)) or len({tuple(x) for x in longer}) > 1
    else:
        # …or, sharing none, the first one's part of the request.
        assert where == counted[0][:1]
        assert len({loc[0] for loc in counted}) > 1


def test_400_wrong_keys_of_the_body_are_counted_at_the_body() -> None:
    out = bounded_errors(_errors([[f"k{k}"] for k in range(400)]), prefix=("body",))
    assert out[-1] == {
        "loc": ["body"],
        "msg": f"and {400 - MAX_ERRORS} more errors",
        "type": "too_many_errors",
    }


def test_errors_all_in_params_are_counted_at_params() -> None:
    out = bounded_errors(_errors([["body", "params", f"k{k}"] for k in range(12)]))
    assert out[-1]["loc"] == ["body", "params"]
    assert out[-1]["msg"] == f"and {12 - MAX_ERRORS} more errors"
