"""The committed numeric evaluator is exactly what the derivation generates today."""

from __future__ import annotations

from models.numeric import codegen


def test_generated_evaluator_equals_a_fresh_generation():
    fresh = codegen.generate_source()
    committed = codegen.GENERATED.read_text(encoding="utf-8")
    assert committed == fresh, "run `python -m models.numeric.codegen` and commit the result"


def test_generated_dynamics_equals_a_fresh_generation():
    fresh = codegen.generate_dynamics_source()
    committed = codegen.GENERATED_DYNAMICS.read_text(encoding="utf-8")
    assert committed == fresh, "run `python -m models.numeric.codegen` and commit the result"
