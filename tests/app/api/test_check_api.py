"""POST /api/check and GET /api/check/quantities: verdicts, hints, echo, limits, hostility.

The checks run in worker processes (app.check); these tests also make one exceed the
time limit on purpose (the "spin" job, a comparison that never ends) to see the
worker killed, the timeout message, and the pool recover.
"""

from __future__ import annotations

import html
import json
import os
import statistics
import time
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

from app import check
from app.api.main import create_app
from app.check import answer as check_answer_module
from app.check.process import WALL_FACTOR, WALL_GRACE_S
from app.server import readiness

#: The bound the pool guarantees in wall-clock time: the limit is check.TIMEOUT_S of the
#: worker's CPU, and a worker that does not get a core is still stopped after this.
BOUND_S = check.TIMEOUT_S * WALL_FACTOR + WALL_GRACE_S

TIMINGS: list[float] = []


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    with TestClient(create_app()) as c:  # the lifespan warms the pool up
        assert readiness.current().wait(check.STARTUP_TIMEOUT_S), "not warm"
        assert check.pool().wait_ready(), "the check workers did not start"
        yield c


def post(client: TestClient, **body: Any) -> tuple[int, dict[str, Any], float]:
    started = time.perf_counter()
    r = client.post("/api/check", json=body)
    elapsed = time.perf_counter() - started
    TIMINGS.append(elapsed)
    return r.status_code, r.json(), elapsed


def ask(client: TestClient, quantity: str, answer: str, lang: str = "fr") -> dict[str, Any]:
    from models.answers.answer_check import catalogue

    question = catalogue()[quantity].question
    code, body, elapsed = post(
        client, question=question, quantity=quantity, answer=answer, lang=lang
    )
    assert code == 200, body
    assert elapsed < BOUND_S, (answer, elapsed)
    return body


# ---------------------------------------------------------------------------------------------
# Right and wrong, both languages


@pytest.mark.parametrize(
    ("quantity", "answer"),
    [
        ("A04[0,3]", "a1*c1 + a2*c12"),
        ("A04[0,3]", "a1*cos(theta1) + a2*cos(theta1 + theta2)"),
        ("A04[0,3]", "a1·c₁ + a2·c₁₂"),
        ("A04[1,3]", "a1*s1 + a2*s12"),
        ("A04[0,0]", "c124"),
        ("det_J_R2", "a1*a2*sin(θ2)"),
        ("omega_4[2]", "θ̇1 + θ̇2 + θ̇4"),
        ("v_E[2]", "-ḋ3"),
        ("2T4", "I4*(th1d + th2d + th4d)^2"),
        ("H[0,3]", "I4"),
        ("G[2]", "-m3*g"),
        ("C[0,0]", "-2*a1*s2*(m2*lG2 + m3*a2)"),
        ("tau3", "m3*d3dd - m3*g"),
    ],
)
@pytest.mark.parametrize("lang", ["fr", "en"])
def test_right(client: TestClient, quantity: str, answer: str, lang: str) -> None:
    body = ask(client, quantity, answer, lang)
    assert body["status"] == "checked"
    assert body["verdict"] == "right"
    assert body["message"] == ("Juste !" if lang == "fr" else "Right!")
    assert body["echo"]["mathml"].startswith("<math")
    assert body["echo"]["text"] == html.escape(answer)
    assert body["lang"] == lang


@pytest.mark.parametrize(
    ("quantity", "answer", "hint", "fr_word", "en_word"),
    [
        ("G[2]", "m3*g", "gravity_sign", "convention", "convention"),
        ("det_J_R0", "a1*a2*s2", "other_frame", "repère", "frame"),
        ("2T1", "m1*lG1*th1d^2", "missing_square", "carré", "square"),
        ("2T1", "2*m1*lG1^2*th1d^2", "factor", "en trop", "extra factor 2"),
        ("A04[0,3]", "a1*c1 - a2*c12", "sign_terms", "signe", "sign"),
        ("A04[0,3]", "a1*c1", "missing_terms", "manque", "Missing"),
        ("A04[0,3]", "a1*c1 + a2*c12 + d3", "extra_terms", "trop", "Not in the result"),
        ("det_J_R2", "a1*a2*s1", "wrong_variable", "variable", "variable"),
        ("A04[0,3]", "a1*s1 + a2*s12", "sin_cos", "inversés", "swapped"),
        ("2T1", "m1*lG1^2*th1d^2/2", "factor", "facteur", "factor"),
        ("B[0,1]", "-a1*s2*(m2*lG2 + m3*a2)*th2d^2", "coefficient_only", "coefficient", "coeff"),
        ("G[0]", "m3*g", "should_be_zero", "nul", "zero"),
        ("A04[0,0]", "c12", "missing_variable", "dépend", "depends"),
    ],
)
def test_wrong_with_hint(
    client: TestClient, quantity: str, answer: str, hint: str, fr_word: str, en_word: str
) -> None:
    fr = ask(client, quantity, answer, "fr")
    en = ask(client, quantity, answer, "en")
    for body, word in ((fr, fr_word), (en, en_word)):
        assert body["status"] == "checked" and body["verdict"] == "wrong"
        assert body["hint"] == hint
        assert word in body["hints"][0]["text"]
        assert body["hints"][0]["html"]
    assert fr["hints"][0]["text"] != en["hints"][0]["text"]
    assert fr["message"] != en["message"]


def test_hint_terms_are_typeset(client: TestClient) -> None:
    body = ask(client, "A04[0,3]", "a1*c1", "en")
    hint = body["hints"][0]
    assert hint["text"] == "Missing: a2*c12."
    assert "<math" in hint["html"] and "c" in hint["html"]


def test_equal_only_at_some_configurations(client: TestClient) -> None:
    body = ask(client, "A04[0,0]", "c12", "en")
    codes = [h["code"] for h in body["hints"]]
    assert "equal_at_some_configurations" in codes
    text = body["hints"][codes.index("equal_at_some_configurations")]["text"]
    assert "θ4 = 0" in text


def test_printed_2T3_reads_d3_for_its_velocity(client: TestClient) -> None:
    body = ask(
        client,
        "2T3",
        "m3*(a1^2 + a2^2 + 2*a1*a2*c2)*th1d^2 + m3*a2^2*th2d^2 + m3*d3^2"
        " + 2*m3*(a2^2 + a1*a2*c2)*th1d*th2d",
        "fr",
    )
    assert body["hint"] == "wrong_variable"
    assert "d3 à la place de ḋ3" in body["hints"][0]["text"]


def test_echo_shows_what_was_understood(client: TestClient) -> None:
    body = ask(client, "A04[0,3]", "a1*c1 + a2*c12 + th3")  # θ3 is the constant 0
    assert body["verdict"] == "right"
    assert body["echo"]["latex"] == "a_{1} c_{1} + a_{2} c_{12}"


def test_invalid_formula_localised(client: TestClient) -> None:
    fr = ask(client, "A04[0,3]", "a1*c1 +", "fr")
    en = ask(client, "A04[0,3]", "a1*c1 +", "en")
    assert fr["status"] == en["status"] == "invalid"
    assert fr["verdict"] is None and fr["echo"]["mathml"] is None
    assert fr["hint"] == en["hint"] == "error.missing_operand"
    assert fr["hints"][0]["text"].startswith("Il manque un terme après « + » (colonne 7")
    assert en["hints"][0]["text"].startswith("A term is missing after “+” (column 7")
    assert "<code>+</code>" not in en["hints"][0]["text"]  # the text version has no markup
    assert en["error"]["kind"] == "missing_operand"
    assert en["error"]["message"].startswith("A term is missing")
    # The reason in the asked language, as plain text (JSON, not a page: no HTML escapes).
    assert fr["error"]["message"].startswith("Il manque un terme après « + » (colonne 7")
    quoted = ask(client, "A04[0,3]", "a1*c1 + 'x'", "en")
    assert quoted["status"] == "invalid"
    assert "&#" not in quoted["error"]["message"] and "&amp;" not in quoted["error"]["message"]
    assert "'" in quoted["error"]["message"]
    unknown = ask(client, "A04[0,3]", "a1*x", "en")
    assert unknown["hint"] == "error.unknown_name"
    assert "“x” (column 4)" in unknown["hints"][0]["text"]
    assert "<code>x</code>" in unknown["hints"][0]["html"]
    glued = ask(client, "A04[0,3]", "a1c1 + a2c12", "fr")
    assert glued["hint"] == "error.glued_names"
    assert "écrivez a1*c1" in glued["hints"][0]["text"]


# ---------------------------------------------------------------------------------------------
# The quantities and the request's validation


def test_quantities(client: TestClient) -> None:
    r = client.get("/api/check/quantities", params={"lang": "en"})
    assert r.status_code == 200
    body = r.json()
    ids = [q["id"] for q in body["questions"]]
    assert ids == ["1a", "1b", "2a", "2b", "2c", "3a", "3b", "3c"]
    by_q = {q["id"]: [x["id"] for x in q["quantities"]] for q in body["questions"]}
    assert "A04[0,3]" in by_q["1b"] and "det_J_R2" in by_q["2c"]
    assert {"2T1", "2T2", "2T3", "2T4", "2T", "H[0,1]"} <= set(by_q["3a"])
    assert {"G[2]", "V"} <= set(by_q["3b"])
    assert {"B[0,1]", "C[0,0]", "tau1", "tau4"} <= set(by_q["3c"])
    assert by_q["1a"] == ["dh_table"]
    first = next(x for x in body["questions"][1]["quantities"] if x["id"] == "A04[0,3]")
    assert first["label"]["text"] == "⁰A₄ (1, 4)" and first["label"]["mathml"].startswith("<math")
    assert body["limits"] == {"max_length": 2000, "timeout_s": 1.0, "per_client": 2}
    assert "notation" in body["notation"] and "**" in body["notation"]
    rules = " ".join(body["notation_rules"])
    for decided in ("0,5", "s2(…)", "cos²(θ1)", "θ1'", "\\frac", "C112", "1/2m1"):
        assert decided in rules, decided
    assert client.get("/api/check/quantities").json()["lang"] == "fr"
    assert client.get("/api/check/quantities", params={"lang": "de"}).status_code == 422


@pytest.mark.parametrize(
    "body",
    [
        {"question": "1b", "quantity": "nope", "answer": "1"},
        {"question": "2c", "quantity": "A04[0,3]", "answer": "1"},  # not its question
        {"question": "9z", "quantity": "A04[0,3]", "answer": "1"},
        {"question": "1b", "quantity": "A04[0,3]", "answer": "1", "lang": "de"},
        {"question": "1b", "quantity": "A04[0,3]", "answer": "1", "extra": 1},
        {"question": "1b", "quantity": "A04[0,3]", "answer": 1},
        {"question": "1b", "quantity": "A04[0,3]", "answer": None},
        {"question": "1b", "quantity": "A04[0,3]", "answer": ["a1"]},
        {"question": "1b", "quantity": "A04[0,3]"},
        {"question": "1b", "quantity": "x" * 1000, "answer": "1"},
    ],
)
def test_bad_requests_are_422(client: TestClient, body: dict[str, Any]) -> None:
    r = client.post("/api/check", json=body)
    assert r.status_code == 422, r.text
    assert r.json()["detail"]


def test_answer_too_long_is_a_clear_422(client: TestClient) -> None:
    r = client.post(
        "/api/check", json={"question": "1b", "quantity": "A04[0,3]", "answer": "a" * 2001}
    )
    assert r.status_code == 422
    detail = r.json()["detail"][0]
    assert detail["loc"][-1] == "answer"
    assert detail["msg"].startswith("answer: too long (2001 characters); at most 2000 are read.")
    r = client.post(
        "/api/check", json={"question": "1b", "quantity": "A04[0,3]", "answer": "a" * 2000}
    )
    assert r.status_code == 200 and r.json()["status"] == "invalid"


def test_one_megabyte_body(client: TestClient) -> None:
    started = time.perf_counter()
    big = "a1+" * ((1 << 20) // 3)
    r = client.post("/api/check", json={"question": "1b", "quantity": "A04[0,3]", "answer": big})
    assert r.status_code == 422
    assert "2000" in r.json()["detail"][0]["msg"]
    assert big[:100] not in r.text  # not echoed
    r = client.post(
        "/api/check",
        content=b'{"question": "1b", "quantity": "A04[0,3]", "answer": "' + b"(" * 2**20 + b'"}',
        headers={"content-type": "application/json"},
    )
    assert r.status_code == 422
    assert time.perf_counter() - started < 2 * BOUND_S
    assert client.get("/api/health").status_code == 200


def test_check_answer_function_bounds_length() -> None:
    body = check.check_answer("1b", "A04[0,3]", "a" * 10**6, "en")
    assert body["status"] == "invalid" and body["hint"] == "error.too_long"
    assert body["hints"][0]["text"].startswith("The formula has 1000000 characters; I read at")
    assert len(body["echo"]["text"]) < 2100
    with pytest.raises(ValueError, match="lang"):
        check.check_answer("1b", "A04[0,3]", "1", "de")
    with pytest.raises(ValueError, match="quantity"):
        check.check_answer("1b", "A05", "1", "fr")


# ---------------------------------------------------------------------------------------------
# Hostile inputs

SENTINEL_NAME = "scara_check_sentinel"


def hostile_inputs(sentinel: Path) -> list[str]:
    p = str(sentinel)
    return [
        # code injection
        f"__import__('os').system('touch {p}')",
        f'__import__("os").system("touch {p}")',
        f"eval(\"__import__('os').system('touch {p}')\")",
        f"exec(\"open('{p}', 'w')\")",
        f"open('{p}', 'w').write('x')",
        "compile('1', 'x', 'eval')",
        "globals()",
        "locals()['__builtins__']",
        "breakpoint()",
        "getattr(a1, '__class__')",
        "import os",
        f"a1; __import__('os').system('touch {p}')",
        f"a1\n__import__('os').system('touch {p}')",
        # dunders and attributes
        "().__class__.__bases__[0].__subclasses__()",
        "a1.__class__.__mro__",
        "__builtins__",
        "__class__",
        "c1.func",
        "a1.evalf()",
        "sin.__globals__",
        "(a1).__dict__",
        # lambdas, comprehensions, other Python
        "lambda: 0",
        "(lambda x: x)(a1)",
        "[x for x in range(10**9)]",
        "{a1: a2}",
        "(x := 1)",
        "a1 if a2 else a1",
        "a1 and a2",
        "a1 < a2",
        "not a1",
        "a1 @ a2",
        "a1 // a2",
        "a1 % a2",
        "~a1",
        "a1[0]",
        "f'{a1}'",
        "'text'",
        "b'bytes'",
        "None",
        "True",
        "...",
        "1j",
        "*a1",
        "yield a1",
        # big numbers and powers
        "9**9**9",
        "2**10**10",
        "(9**9)**9",
        "((10**10)**10)**10",
        "((((c1**10)**10)**10)**10)",
        "10**1000",
        "1e309",
        "1e308*1e308",
        "99999999999999999999999999",
        "a1**(10**10)",
        "a1**1.5",
        "0**-1",
        "1/0",
        "a1/(a2 - a2)",
        "sqrt(-1)",
        # size and depth
        "(" * 1000 + "a1" + ")" * 1000,
        "(" * 39 + "a1" + ")" * 39,
        "sin(" * 39 + "a1" + ")" * 39,
        "tan(" * 20 + "th1" + ")" * 20,
        "-" * 499 + "1",
        "a1+" * 166 + "a1",
        "a" * 500,
        "(a1+a2+d4+m1+m2+m3+lG1+lG2+I4+g)**10*(c1+s1+c2+s2+c4+s4+c12+s12+c124+s124)**10",
        "(c1+s1+c2+s2+c4+s4)**10 - (s1+c1+s2+c2+s4+c4)**10",
        "sin(a1)" * 50,
        # unicode look-alikes and control characters
        "а1*с1 + а2*с12",  # Cyrillic a and c
        "ａ1*ｃ1",  # fullwidth
        "a1\u200b*c1",  # zero-width space
        "a1*c1\u202e + a2",  # right-to-left override
        "a1\x00",
        "a1*c1 + a2*c12 \U0001f600",
        "θ1̸",
        "ⅽ1",  # roman numeral one hundred
        "a1 ⁄ a2",
        # HTML, templates, and other injections
        "<script>alert(1)</script>",
        "<img src=x onerror=alert(1)>",
        "a1*c1 </math><script>alert(1)</script>",
        '"><svg onload=alert(1)>',
        "&lt;script&gt;",
        "{{7*7}}",
        "${7*7}",
        "%s%s%s%n",
        "'; DROP TABLE answers; --",
        "\\x00\\u0000",
        "a1 # comment <b>",
        "",
        "   ",
        # the new forms: brackets, implicit products, decimal comma, primes, LaTeX
        "[" * 41 + "a1" + "]" * 41,
        "{" * 500 + "a1" + "}" * 500,
        "[(" * 300 + "a1" + ")]" * 300,
        r"\frac{" * 150 + "1" + "}{2}" * 150,
        r"\frac{" * 1000 + "1" + "}{2}" * 1000,
        r"\sqrt{" * 200 + "a_1" + "}" * 200,
        r"\left(" * 200 + "a_1" + r"\right)" * 200,
        r"a_1^{1000}",
        r"a_1^{10^{10}}",
        r"{{{a_1^{10}}^{10}}^{10}}",
        "cos^9(cos^9(cos^9(th1)))",
        "a1 " * 666,
        "(a1+a2)" * 285,
        "(c1+s1+c2+s2+c4+s4+c12+s12)" * 10,
        "(c1 + s1 + c2 + s2 + c4 + s4)^10 (a1 + a2 + d4 + m1 + m2 + m3)^10",
        "0,5" * 600,
        "9" * 1999,
        "θ1" + "'" * 1000,
        r"\dot{" * 300 + r"\theta" + "}" * 300,
        "a1c1" * 500,
        "<script>alert(1)</script>" * 40,
        r"\text{<script>alert(1)</script>}",
        r"\frac{<img src=x onerror=alert(1)>}{2}",
        "l_{<svg onload=alert(1)>}",
        "a1\u00a0c1 - a2\u202fc12",  # no-break spaces (read as spaces)
        " + ".join(["m1*lG1^2*th1d^2"] * 133),
    ]


def test_hostile_inputs(client: TestClient, tmp_path: Path) -> None:
    sentinel = tmp_path / SENTINEL_NAME
    inputs = hostile_inputs(sentinel)
    assert len(inputs) >= 100
    timings = []
    for text in inputs:
        started = time.perf_counter()
        r = client.post(
            "/api/check",
            json={"question": "1b", "quantity": "A04[0,3]", "answer": text, "lang": "en"},
        )
        elapsed = time.perf_counter() - started
        timings.append(elapsed)
        TIMINGS.append(elapsed)
        assert elapsed < BOUND_S, (text[:80], elapsed)
        if len(text) > check.MAX_LENGTH:
            assert r.status_code == 422
            continue
        assert r.status_code == 200, (text[:80], r.text[:300])
        body = r.json()
        assert body["status"] in ("checked", "invalid", "timeout"), (text[:80], body)
        if body["status"] != "checked":
            assert body["message"] and body["verdict"] is None
            assert body["hints"] or body["status"] == "timeout"
        else:
            assert body["verdict"] == "wrong"
        # Nothing the student typed comes back unescaped.
        assert "<script" not in r.text and "<img" not in r.text and "<svg" not in r.text
        assert body["echo"]["text"] == html.escape(text, quote=True)
        assert not sentinel.exists(), text
    assert not sentinel.exists()
    assert not any(Path(".").glob(SENTINEL_NAME))
    assert client.get("/api/health").json()["status"] == "ok"
    ok = ask(client, "A04[0,3]", "a1*c1 + a2*c12")
    assert ok["verdict"] == "right"
    print(
        f"\nhostile inputs: {len(inputs)}, median {statistics.median(timings) * 1000:.0f} ms, "
        f"max {max(timings) * 1000:.0f} ms"
    )


# ---------------------------------------------------------------------------------------------
# The time limit itself


def test_timeout_is_enforced(client: TestClient, monkeypatch: pytest.MonkeyPatch) -> None:
    """A comparison that never ends (and ignores SIGTERM) is killed at the limit."""
    assert check.pool().wait_ready()
    before = set(check.pool().pids())
    restarts = check.pool().restarts
    monkeypatch.setattr(check_answer_module, "CHECK_JOB", "spin")
    for lang, words in (("en", "1 s limit"), ("fr", "limite de 1 s")):
        started = time.perf_counter()
        code, body, _ = post(client, question="1b", quantity="A04[0,3]", answer="a1", lang=lang)
        elapsed = time.perf_counter() - started
        assert code == 200
        assert body["status"] == "timeout" and body["verdict"] is None
        assert words in body["message"]
        assert check.TIMEOUT_S <= elapsed < BOUND_S
    monkeypatch.setattr(check_answer_module, "CHECK_JOB", "check")
    assert check.pool().restarts == restarts + 2
    # The killed workers are gone, new ones answer.
    assert check.pool().wait_ready()
    for pid in before - set(check.pool().pids()):
        assert not _alive(pid)
    assert ask(client, "A04[0,3]", "a1*c1 + a2*c12")["verdict"] == "right"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split()[2] != "Z"
    except OSError:
        return False


def test_pool_call_timeout_directly() -> None:
    started = time.perf_counter()
    assert check.pool().call("spin", (), timeout=0.3) == ("timeout", None)
    assert time.perf_counter() - started < BOUND_S
    status, result = check.pool().call("ping", ())
    assert status == "ok" and result["status"] == "pong"


def test_many_concurrent_requests_with_timeouts(client: TestClient) -> None:
    """Checks keep working while other requests time out, from many threads at once."""
    assert check.pool().wait_ready()

    def normal(k: int) -> tuple[str, Any]:
        # Many students (a client each: one client has at most check.CLIENT_LIMIT at once).
        answer = "a1*c1 + a2*c12" if k % 2 else "a1*c1 - a2*c12"
        body = check.check_answer("1b", "A04[0,3]", answer, "fr", client=f"student-{k}")
        return ("right" if k % 2 else "wrong"), body

    def spinning(_k: int) -> tuple[str, Any]:
        return "timeout", check.pool().call("spin", (), timeout=0.5)

    jobs = [normal if k % 5 else spinning for k in range(30)]
    with ThreadPoolExecutor(max_workers=8) as ex:
        results = list(ex.map(lambda kj: kj[1](kj[0]), enumerate(jobs)))
    for expected, got in results:
        if expected == "timeout":
            assert got == ("timeout", None)
        else:
            assert got["status"] == "checked", got
            assert got["verdict"] == expected
    assert check.pool().wait_ready()
    assert client.get("/api/health").status_code == 200


def test_a_real_slow_comparison_is_stopped(client: TestClient) -> None:
    """An answer whose check is genuinely long is stopped at the limit and says so. It
    equals the right ⁰A₄[0,3] (the added term is ((s²+c²)(s²+c²))¹⁰ − 1 = 0), so no numeric
    probe can reject it: only the exact proof can decide, and it must expand a trigonometric
    polynomial of degree 60 in six sines and cosines, far beyond a second on any machine."""
    text = "a1*c1 + a2*c12 + ((s124^2 + c124^2)*(s12^2 + c12^2))^10 - 1"
    body = ask(client, "A04[0,3]", text, "en")
    assert body["status"] == "timeout"
    assert body["verdict"] is None
    assert "1 s limit" in body["message"]


def test_report_timings(client: TestClient) -> None:
    """Median and max time of a fixed set of checks through the API (printed with -s),
    each answered with its verdict."""
    answers = [
        ("A04[0,3]", "a1*c1 + a2*c12", "right"),
        ("A04[0,3]", "a1*c1 + a2*c2", "wrong"),
        ("tau1", "H11*th1dd", "wrong"),
        ("det_J_R2", "a1*a2*s2", "right"),
    ]
    timings = []
    for quantity, text, verdict in answers * 3:
        started = time.perf_counter()
        body = ask(client, quantity, text, "en")
        timings.append(time.perf_counter() - started)
        assert (body["status"], body["verdict"]) == ("checked", verdict), (quantity, text)
    median, worst = statistics.median(timings), max(timings)
    print(f"\nchecks: {len(timings)}, median {median * 1000:.0f} ms, max {worst * 1000:.0f} ms")


def test_json_roundtrip_of_response(client: TestClient) -> None:
    body = ask(client, "tau1", "H11*th1dd", "en")
    assert json.loads(json.dumps(body)) == body
    assert body["label"]["text"] == "τ₁"
    # τ's echo keeps the course's names as written (H₁₁), not their long values.
    assert body["echo"]["latex"] == r"H_{11} \ddot{\theta}_{1}"
    body = ask(client, "tau3", r"H_{33} \ddot{d}_3 + G_3", "en")
    assert body["echo"]["latex"] == r"G_{3} + H_{33} \ddot{d}_{3}"
    # B and C are what 3(c) asks to compute: refused in τ, with the quantity to check.
    body = ask(client, "tau1", r"B_{12} \dot{\theta}_2^2 + C_{1,12} θ1' θ2'", "en")
    assert body["status"] == "invalid" and body["hint"] == "error.course_term_to_compute"
    assert "check <code>B[0,1]</code>" not in body["hints"][0]["html"]
    assert "or check B[0,1] on its own" in body["hints"][0]["text"]


def test_texts_complete() -> None:
    """Every hint code, status and kind of unreadable formula has its text in both languages,
    and every kind the reader raises has a sentence."""
    import re

    from models.answers.answer_check import HINT_CODES
    from models.answers.notation_errors import error_kinds

    texts = check.hint_texts()
    variants = ("wrong_variable_term", "factor_double", "factor_half")
    for code in (*HINT_CODES, *variants, "factor_terms_double", "factor_terms_half"):
        assert set(texts["hint"][code]) == {"fr", "en"}, code
    for status in ("right", "wrong", "invalid", "timeout", "busy", "busy_client", "error"):
        assert set(texts["status"][status]) == {"fr", "en"}, status
    raised: set[str] = set()
    for path in Path("models").glob("notation*.py"):
        raised |= set(re.findall(r'NotationError\(\s*"([a-z_]+)"', path.read_text("utf-8")))
    raised |= {"too_long", "too_complex", "vector"}
    assert raised <= set(error_kinds()), raised - set(error_kinds())
    from models.answers.notation_errors import texts as notation_texts

    for kind, table in notation_texts()["error"].items():
        assert {"fr", "en"} <= set(table), kind
        fields = [set(re.findall(r"{(\w+)}", table[lang])) for lang in ("fr", "en")]
        assert fields[0] == fields[1], kind  # the same placeholders in both languages
    for lang in ("fr", "en"):
        assert check.quantities(lang)["notation_rules"]
