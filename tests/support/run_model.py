"""τ₁…τ₄ answers for the tests of "Run my model": a right one, written two ways, and the
exercise's printed one (read from content/, not copied)."""

from __future__ import annotations

from models.answers.printed_answers import printed_answers

#: A right τ as a student writes it, with the names 3(c) allows (τ₃ with d̈3 and G3).
RIGHT = [
    "H11 th1dd + H12 th2dd + H14 th4dd - a1 s2 (m2 lG2 + m3 a2) th2d^2"
    " - 2 a1 s2 (m2 lG2 + m3 a2) th1d th2d + G1",
    "H21 th1dd + H22 th2dd + H24 th4dd + a1 s2 (m2 lG2 + m3 a2) th1d^2 + G2",
    "H33 d3dd + G3",
    "H41 th1dd + H42 th2dd + H44 th4dd + G4",
]
#: The same without any name: every term written out (the expansion of 2(c)'s τ).
RIGHT_EXPANDED = [
    "(I4 + m1 lG1^2 + m2 (a1^2 + lG2^2 + 2 a1 lG2 c2) + m3 (a1^2 + a2^2 + 2 a1 a2 c2)) th1dd"
    " + (I4 + m2 (lG2^2 + a1 lG2 c2) + m3 (a2^2 + a1 a2 c2)) th2dd + I4 th4dd"
    " - a1 s2 (m2 lG2 + m3 a2) (th2d^2 + 2 th1d th2d)",
    "(I4 + m2 (lG2^2 + a1 lG2 c2) + m3 (a2^2 + a1 a2 c2)) th1dd + (I4 + m2 lG2^2 + m3 a2^2) th2dd"
    " + I4 th4dd + a1 s2 (m2 lG2 + m3 a2) th1d^2",
    "m3 d3dd - m3 g",
    "I4 (th1dd + th2dd + th4dd)",
]


def printed_tau() -> list[str]:
    """The exercise's printed τ₁…τ₄ as transcribed in content/printed_answers.toml."""
    by_quantity = {a.quantity: a.printed for a in printed_answers()}
    return [str(by_quantity[f"tau{i}"]) for i in range(1, 5)]
