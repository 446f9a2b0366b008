"""The disk cache of the typeset derivation returns exactly what a fresh computation gives."""

from __future__ import annotations

import json

from app.values import cache
from app.values.panels import typeset_comparisons, typeset_formulas


def test_cached_formulas_equal_a_fresh_derivation(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("SCARA_LAB_CACHE", "on")
    calls = []

    def compute():
        calls.append(1)
        return typeset_formulas("pi/2")

    first = cache.cached("formulas-test", compute)
    second = cache.cached("formulas-test", compute)
    assert len(calls) == 1, "the second call must be read from the file"
    assert list(tmp_path.joinpath("scara-lab").glob("formulas-test-*.json"))
    fresh = json.loads(json.dumps(typeset_formulas("pi/2")))
    assert first == fresh and second == fresh


def test_cached_comparisons_equal_a_fresh_comparison(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    written = cache.cached("exercise-test", typeset_comparisons)
    read = cache.cached("exercise-test", lambda: [])
    assert read == json.loads(json.dumps(written))
    assert [e["id"] for e in read if not e["matches"]] == [
        "3a.2T3",
        "3c.tau1",
        "3c.tau3",
        "3c.B12",
        "3c.C1_12",
    ]


def test_the_key_changes_with_the_sources(tmp_path, monkeypatch):
    key = cache.compute_source_key()
    assert cache.source_key() == key  # taken at import, from the same sources
    monkeypatch.setattr(cache, "_SOURCES", (*cache._SOURCES, "README.md"))
    assert cache.compute_source_key() != key
    assert cache.source_key() == key  # a running process keeps the key of its own code


def test_cache_can_be_switched_off(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("SCARA_LAB_CACHE", "off")
    assert cache.cached("off-test", lambda: {"x": 1}) == {"x": 1}
    assert not tmp_path.joinpath("scara-lab").exists()
