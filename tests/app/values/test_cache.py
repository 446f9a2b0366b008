"""The disk cache of the typeset derivation returns exactly what a fresh computation gives."""

from __future__ import annotations

import json

import pytest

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


def _file(tmp_path, name):
    return tmp_path / "scara-lab" / f"{name}-{cache.source_key()}.json"


SMALL = {
    "tau": [
        {
            "latex": "x",
            "mathml": '<math xmlns="http://www.w3.org/1998/Math/MathML"><mi>x</mi></math>',
        }
    ]
}


def _recomputed(tmp_path, monkeypatch, name, content, valid=lambda v: True):
    """Write ``content`` where the cache file is, ask for the value: recomputed or not."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("SCARA_LAB_CACHE", "on")
    path = _file(tmp_path, name)
    path.parent.mkdir(parents=True, exist_ok=True)
    if content is not None:
        path.write_text(content, encoding="utf-8")
    calls = []

    def compute():
        calls.append(1)
        return SMALL

    assert cache.cached(name, compute, valid) == SMALL
    return bool(calls)


def _envelope(value):
    return json.dumps({"sha256": cache._digest(value), "value": value})


@pytest.mark.parametrize("content", ["{}", "[]", "null", '{"tau": 1}', "{not json", ""])
def test_a_file_of_the_wrong_shape_is_recomputed_and_replaced(tmp_path, monkeypatch, content):
    assert _recomputed(tmp_path, monkeypatch, "shape", content)
    # ...and written again: the next read uses it.
    assert not _recomputed(tmp_path, monkeypatch, "shape", None)
    assert json.loads(_file(tmp_path, "shape").read_text())["value"] == SMALL


def test_a_file_whose_hash_does_not_match_is_recomputed(tmp_path, monkeypatch):
    forged = json.dumps({"sha256": "0" * 64, "value": {"tau": []}})
    assert _recomputed(tmp_path, monkeypatch, "hash", forged)
    assert not _recomputed(tmp_path, monkeypatch, "hash", _envelope(SMALL))


def test_a_value_the_caller_does_not_recognise_is_recomputed(tmp_path, monkeypatch):
    other = {"tau": "not a list"}
    valid = lambda v: isinstance(v, dict) and isinstance(v.get("tau"), list)  # noqa: E731
    assert _recomputed(tmp_path, monkeypatch, "valid", _envelope(other), valid)


@pytest.mark.parametrize(
    "markup",
    [
        "<math><mi>x</mi><script>alert(1)</script></math>",
        '<math><mi onclick="alert(1)">x</mi></math>',
        '<math><mi><img src="x" onerror="alert(1)"/></mi></math>',
        '<math><mi style="background:url(http://evil)">x</mi></math>',
        '<!DOCTYPE m [<!ENTITY a "aaaa">]><math><mi>&a;</mi></math>',
        "<div>not mathml</div>",
        "<math><mi>unclosed</math>",
    ],
)
def test_markup_injected_into_the_cache_is_never_served(tmp_path, monkeypatch, markup):
    value = {"tau": [{"latex": "x", "mathml": markup}]}
    assert _recomputed(tmp_path, monkeypatch, "markup", _envelope(value))


def test_markup_outside_a_mathml_field_is_never_served(tmp_path, monkeypatch):
    value = {"tau": [{"latex": "<b>x</b>", "mathml": SMALL["tau"][0]["mathml"]}]}
    assert _recomputed(tmp_path, monkeypatch, "latex", _envelope(value))


def test_a_directory_in_place_of_the_file_leaves_no_temporary_file(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    path = _file(tmp_path, "dir")
    path.mkdir(parents=True)
    for _ in range(3):
        assert cache.cached("dir", lambda: SMALL) == SMALL
    assert list(path.parent.glob("*.tmp")) == []


def test_the_real_values_pass_their_own_checks():
    from app.values import panels

    for value, valid in (
        (panels.typeset_formulas("0"), panels._typeset_dict),
        (panels.typeset_comparisons(), panels._comparisons),
    ):
        plain = json.loads(json.dumps(value))
        assert valid(plain) and cache._markup_is_safe(plain)
