"""The live MathML of the panel values, typeset when read: a mapping that acts as the dict
it replaced (same keys in the same order, one value per key, a dict when pickled)."""

from __future__ import annotations

import pickle

import pytest

from app.html import typeset
from app.values.panels import compute_panel_values
from app.values.state import StudentState

STATE = StudentState(q=(0.3, 1.1, 0.08, -0.4), qd=(0.5, -0.2, 0.1, 1.0))

KEYS = [
    *("A04", "A", "J_R0", "J_R2", "det_J_R0", "det_J_R2", "v_E", "omega_4", "T_bodies"),
    *("T", "H", "V", "G", "B", "C", "tau", "tau_terms", "tau_radial"),
]


def test_the_keys_in_their_order() -> None:
    live = compute_panel_values(STATE)["live"]
    assert list(live) == KEYS
    assert len(live) == len(KEYS)
    assert "A04" in live and "nothing" not in live
    with pytest.raises(KeyError):
        live["nothing"]


def test_a_value_is_typeset_once_and_kept() -> None:
    live = compute_panel_values(STATE)["live"]
    assert live["H"] is live["H"]
    values = compute_panel_values(STATE)
    assert live["H"] == typeset.numeric(values["numbers"]["H"], r"H")


def test_a_pickled_copy_is_the_plain_dict_of_every_value() -> None:
    live = compute_panel_values(STATE)["live"]
    first = live["A04"]  # one read before pickling, the others not yet
    copy = pickle.loads(pickle.dumps(live))
    assert type(copy) is dict
    assert list(copy) == KEYS
    assert copy["A04"] == first
    assert copy == dict(compute_panel_values(STATE)["live"].items())
