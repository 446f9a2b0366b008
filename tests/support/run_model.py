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


#: The course's velocity term of τ₁ and τ₂, k = a₁ s₂ (m₂ l_G₂ + m₃ a₂).
K = "a1 s2 (m2 lG2 + m3 a2)"
#: A right B (4×4, of [q̇ⱼ²]) as one text, rows by ";" and entries by "&".
RIGHT_B = f"0 & -{K} & 0 & 0; {K} & 0 & 0 & 0; 0 & 0 & 0 & 0; 0 & 0 & 0 & 0"
#: A right C (4×6, of q̇1q̇2, q̇1q̇3, q̇1q̇4, q̇2q̇3, q̇2q̇4, q̇3q̇4) as a grid of texts.
RIGHT_C = [[f"-2 {K}", "0", "0", "0", "0", "0"]] + [["0"] * 6 for _ in range(3)]


def printed_b_and_c() -> tuple[list[list[str]], list[list[str]]]:
    """B and C with the exercise's printed B₁₂, B₂₁ and C₁₁₂ (content/printed_answers.toml),
    every other entry 0 as in the printed τ."""
    by_quantity = {a.quantity: str(a.printed) for a in printed_answers()}
    b = [["0"] * 4 for _ in range(4)]
    b[0][1], b[1][0] = by_quantity["B12"], by_quantity["B21"]
    c = [["0"] * 6 for _ in range(4)]
    c[0][0] = by_quantity["C1_12"]
    return b, c
