"""``scara-lab panels``: JSON in, the API's JSON out; bad input is one line on stderr, exit 2."""

from __future__ import annotations

import io
import json
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.api.main import create_app
from app.cli import main, run_panels, run_simulate
from app.requests import MAX_BATCH
from models import evaluate

GOOD = {"q": [0.3, -0.8, 0.1, 1.2], "qd": [0.5, 1.0, -0.2, 2.0], "qdd": [1.0, -2.0, 0.5, 0.0]}
FIELDS = {*evaluate([0.0, 0.0, 0.0, 0.0]), "units", "C_pairs"}


def one_line_error(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err
    assert err.endswith("\n") and err.count("\n") == 1, repr(err)
    assert err.startswith("scara-lab: "), err
    return err.strip()


def test_one_request_prints_the_fields_of_evaluate(capsys: pytest.CaptureFixture[str]) -> None:
    code, out = run_panels(json.dumps(GOOD))
    assert code == 0
    assert capsys.readouterr().err == ""
    got = json.loads(out)
    assert set(got) == FIELDS
    expected = evaluate(GOOD["q"], GOOD["qd"], GOOD["qdd"])
    for name in ("A04", "J_R0", "H", "B", "C", "G", "tau", "v_E", "omega_4", "power"):
        np.testing.assert_allclose(got[name], expected[name], rtol=1e-13, atol=1e-13)
    assert got["singular"] is False and got["outside_limits"] == []


def test_the_output_is_what_the_api_returns() -> None:
    client = TestClient(create_app())
    body = {**GOOD, "params": {"m3": 3.0, "a1": 0.4}}
    code, out = run_panels(json.dumps(body))
    assert code == 0
    assert json.loads(out) == client.post("/api/panels", json=body).json()
    batch = [body, {"q": [0, 0, 0, 0]}]
    code, out = run_panels(json.dumps(batch))
    assert code == 0
    assert json.loads(out) == client.post("/api/panels/batch", json=batch).json()


def test_an_array_gives_one_result_per_request() -> None:
    requests = [{"q": [0, 0, 0, 0]}, GOOD, {"q": [0.1, 3.0, 0.3, 0.0]}]
    code, out = run_panels(json.dumps(requests))
    assert code == 0
    results = json.loads(out)
    assert [json.loads(run_panels(json.dumps(r))[1]) for r in requests] == results
    np.testing.assert_allclose(results[0]["A04"][0][3], 0.6)  # q = 0: a1 + a2 along x0
    assert results[0]["singular"] is True
    assert results[2]["outside_limits"] == ["theta2", "d3"]


def test_bytes_input_and_a_byte_order_mark() -> None:
    code, out = run_panels(b"\xef\xbb\xbf" + json.dumps(GOOD).encode())
    assert code == 0 and set(json.loads(out)) == FIELDS


TOO_MANY = json.dumps([{"q": [0, 0, 0, 0]}] * (MAX_BATCH + 1))
BAD_INPUTS: list[tuple[str, str | bytes, str]] = [
    ("q_too_short", '{"q": [0, 0, 0]}', "q: List should have at least 4 items"),
    ("q_too_long", '{"q": [0, 0, 0, 0, 0]}', "q: List should have at most 4 items"),
    ("qd_too_short", '{"q": [0, 0, 0, 0], "qd": [1]}', "qd: List should have at least 4"),
    ("q_nan_literal", '{"q": [NaN, 0, 0, 0]}', "q.0: Input should be a finite number"),
    ("q_inf_literal", '{"q": [0, Infinity, 0, 0]}', "q.1: Input should be a finite number"),
    ("qdd_minus_inf", '{"q": [0, 0, 0, 0], "qdd": [0, 0, 0, -Infinity]}', "qdd.3: Input should be"),
    ("q_nan_string", '{"q": ["NaN", 0, 0, 0]}', "q.0: Input should be a valid number"),
    ("q_inf_string", '{"q": [0, 0, "inf", 0]}', "q.2: Input should be a valid number"),
    ("q_word", '{"q": [0, "abc", 0, 0]}', "q.1: Input should be a valid number"),
    ("q_entry_null", '{"q": [0, 0, null, 0]}', "q.2: Input should be a valid number"),
    ("q_null", '{"q": null}', "q: Input should be a valid list"),
    ("q_missing", '{"qd": [0, 0, 0, 0]}', "q: Field required"),
    ("q_too_large", '{"q": [0, 0, 1e9, 0]}', "q.2: Input should be less than or equal to 1000"),
    ("unknown_field", '{"q": [0, 0, 0, 0], "lang": "en"}', "lang: Extra inputs are not permitted"),
    ("unknown_param", '{"q": [0, 0, 0, 0], "params": {"mass": 1}}', "params.mass: Extra inputs"),
    ("m1_zero", '{"q": [0, 0, 0, 0], "params": {"m1": 0}}', "params.m1: Input should be greater"),
    ("m3_negative", '{"q": [0, 0, 0, 0], "params": {"m3": -2}}', "params.m3: Input should be"),
    ("a2_zero", '{"q": [0, 0, 0, 0], "params": {"a2": 0.0}}', "params.a2: Input should be greater"),
    (
        "a1_a2_underflow",
        '{"q": [0, 0, 0, 0], "params": {"a1": 1e-200, "a2": 1e-200}}',
        "params.a1: Input should be greater than or equal to 0.000001",
    ),
    ("lG2_negative", '{"q": [0, 0, 0, 0], "params": {"lG2": -0.1}}', "params.lG2: Input should"),
    ("g_negative", '{"q": [0, 0, 0, 0], "params": {"g": -9.81}}', "params.g: Input should be"),
    ("batch_item", '[{"q": [0, 0, 0, 0]}, {"q": [0, 0, 0]}]', "1.q: List should have at least 4"),
    ("batch_item_nan", '[{"q": [0, 0, 0, 0], "qd": [0, NaN, 0, 0]}]', "0.qd.1: Input should be"),
    ("batch_empty", "[]", "expected 1 to 10000 requests, got 0"),
    ("batch_too_long", TOO_MANY, "expected 1 to 10000 requests, got 10001"),
    ("not_an_object", "5", "body: Input should be a valid dictionary"),
    ("null", "null", "body: Input should be a valid dictionary"),
    ("not_json", "q = [0, 0, 0, 0]", "standard input is not JSON: Expecting value"),
    ("empty", "", "standard input is not JSON: Expecting value"),
    ("trailing_garbage", '{"q": [0, 0, 0, 0]} x', "standard input is not JSON: Extra data"),
    ("nested_too_deeply", "[" * 100_000, "standard input is not JSON: nested too deeply"),
    (
        "integer_of_5000_digits",
        '{"q": [' + "1" * 5000 + ", 0, 0, 0]}",
        "standard input is not JSON: Exceeds the limit (4300 digits)",
    ),
    ("not_utf8", b'{"q": [0, 0, 0, "\xff"]}', "standard input is not JSON: 'utf-8' codec"),
]


@pytest.mark.parametrize(
    ("stdin", "message"), [pytest.param(s, m, id=name) for name, s, m in BAD_INPUTS]
)
def test_bad_input_is_one_line_naming_the_field(
    stdin: str | bytes, message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out = run_panels(stdin)
    assert (code, out) == (2, "")
    line = one_line_error(capsys)
    assert line.startswith("scara-lab: " + message), line


def _stdin(data: bytes) -> Any:
    return io.TextIOWrapper(io.BytesIO(data), encoding="utf-8", errors="strict")


def test_main_reads_the_bytes_of_stdin(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Bytes that are not UTF-8 are a message, not a UnicodeDecodeError traceback."""
    monkeypatch.setattr(sys, "stdin", _stdin(b'{"q": [0, 0, 0, 0], "x": "\xff\xfe"}'))
    assert main(["panels"]) == 2
    assert "standard input is not JSON: 'utf-8' codec can't decode" in one_line_error(capsys)
    monkeypatch.setattr(sys, "stdin", _stdin(json.dumps(GOOD).encode()))
    assert main(["panels"]) == 0
    captured = capsys.readouterr()
    assert captured.err == "" and set(json.loads(captured.out)) == FIELDS


def _command() -> list[str]:
    beside = Path(sys.executable).with_name("scara-lab")
    found = str(beside) if beside.exists() else shutil.which("scara-lab")
    assert found, "the scara-lab console script is not installed (pip install -e .)"
    return [found, "panels"]


def test_the_real_command() -> None:
    """``scara-lab panels`` in a subprocess, a good and a bad input (run at the same time)."""
    good = subprocess.Popen(
        _command(), stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    bad = subprocess.Popen(
        _command(), stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    good_out, good_err = good.communicate(json.dumps([GOOD, {"q": [0, 0, 0, 0]}]).encode(), 120)
    bad_out, bad_err = bad.communicate(b'{"q": [0, 0, 0, NaN], "qd": [0, 0, 0, 0]}', 120)

    assert good.returncode == 0, good_err.decode()
    assert good_err == b""
    results = json.loads(good_out)
    assert len(results) == 2 and all(set(r) == FIELDS for r in results)
    np.testing.assert_allclose(
        results[1]["A04"],
        [[1, 0, 0, 0.6], [0, -1, 0, 0], [0, 0, -1, -0.02], [0, 0, 0, 1]],
        atol=1e-12,
    )

    assert bad.returncode == 2
    assert bad_out == b""
    assert bad_err.decode() == "scara-lab: q.3: Input should be a finite number\n"


def test_summary_prints_the_course_notation(capsys: pytest.CaptureFixture[str]) -> None:
    """Velocities read ḋ3 and accelerations d̈3 (never sympy's ddot_3 / dddot_3, which read as
    second and third derivatives), lG2, squares as ², and no French in this English output."""
    assert main(["summary"]) == 0
    out = capsys.readouterr().out
    errata = {line.split()[0]: line for line in out.splitlines() if "ERRATUM" in line}
    assert set(errata) == {"3a.2T3", "3c.tau1", "3c.tau3", "3c.B12", "3c.C1_12"}
    assert errata["3a.2T3"].endswith("= m3 d3² − m3 ḋ3²")
    assert errata["3c.tau3"].endswith("= −d̈3 m3")
    assert errata["3c.B12"].endswith("= 2 a1 s2 (a2 m3 + lG2 m2)")
    results = " ".join(line.split("=", 1)[-1] for line in errata.values())
    for raw in ("ddot", "**", "l_{", "_", "theta"):
        assert raw not in results, raw
    assert "singularités" not in out


def test_simulate_help_gives_every_scenario_field_and_a_valid_example(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from typing import get_args

    from app.cli import SIMULATE_EXAMPLES
    from app.requests import SimulateRequest

    with pytest.raises(SystemExit) as stop:
        main(["simulate", "--help"])
    assert stop.value.code == 0
    out = capsys.readouterr().out
    scenarios = get_args(SimulateRequest.model_fields["scenario"].annotation)
    assert set(SIMULATE_EXAMPLES) == set(scenarios)
    for scenario, body in SIMULATE_EXAMPLES.items():
        request = SimulateRequest.model_validate(body)  # each example is a valid request
        assert request.scenario == scenario
        assert f"echo '{json.dumps(body)}' | scara-lab simulate" in out
        if scenario in SimulateRequest.model_fields:
            model = get_args(SimulateRequest.model_fields[scenario].annotation)[0]
            for field in model.model_fields:
                assert f'    "{field}": ' in out, (scenario, field)
    assert '"width": number in (0, 20], default 0.2' in out
    code, result = run_simulate(json.dumps(SIMULATE_EXAMPLES["statics"]))
    assert code == 0 and json.loads(result)["scenario"] == "statics"


def test_the_readme_gives_each_scenario_object_and_the_help_s_examples() -> None:
    from typing import get_args

    from app.cli import SIMULATE_EXAMPLES
    from app.requests import SimulateRequest

    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text("utf-8")
    for scenario, body in SIMULATE_EXAMPLES.items():
        assert f"echo '{json.dumps(body)}' | scara-lab simulate" in readme
        if scenario in SimulateRequest.model_fields:
            model = get_args(SimulateRequest.model_fields[scenario].annotation)[0]
            row = next(line for line in readme.splitlines() if line.startswith(f"| `{scenario}` |"))
            for field in model.model_fields:
                assert f"`{field}`" in row, (scenario, field)
