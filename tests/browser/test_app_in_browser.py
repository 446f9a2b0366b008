"""SCARA Lab in a real browser: the app started with ``scara-lab --port N``, driven by Chromium.

Every test checks what a student sees (the pose readout, the typeset panels, the verdicts),
mostly against what the app's JSON API returns for the same state. The tests share one tab
(``lab``, in file order; each sets the controls it relies on) and the two-tab test opens a
second one: a page load costs ~10 s of software WebGL here. The language switch comes last.
"""

from __future__ import annotations

import json
import math
import re
import struct
import urllib.request
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from tests.browser.conftest import Lab

JOINT_LABELS = ("θ1 (°)", "θ2 (°)", "d3 (mm)", "θ4 (°)")
TABS_FR = ("1 · MGD", "2 · MCD", "3 · Dynamique")
ERRATA = {"3a.2T3", "3c.tau1", "3c.tau3", "3c.B12", "3c.C1_12"}
Pose = tuple[float, float, float, float]  # θ1 (°), θ2 (°), d3 (mm), θ4 (°)


def expect(locator: Any) -> Any:
    from playwright.sync_api import expect as playwright_expect

    return playwright_expect(locator)


def api_post(base_url: str, path: str, body: Any) -> Any:
    request = urllib.request.Request(
        base_url.rstrip("/") + path,
        data=json.dumps(body).encode(),
        headers={"Content-Type": "application/json"},
        method="POST",
    )
    with urllib.request.urlopen(request, timeout=30) as response:
        return json.load(response)


def api_get(base_url: str, path: str) -> Any:
    with urllib.request.urlopen(base_url.rstrip("/") + path, timeout=30) as response:
        return json.load(response)


def fmt4(x: float) -> str:
    """A number as the panels print it: 4 decimals, no ``-0.0000``."""
    return f"{0.0 if abs(x) < 0.5e-4 else x:.4f}"


def si(pose: Pose) -> list[float]:
    """(°, °, mm, °) to the API's SI (rad, rad, m, rad)."""
    t1, t2, d3, t4 = pose
    return [math.radians(t1), math.radians(t2), d3 / 1000, math.radians(t4)]


def readout_parts(pose: Pose) -> list[str]:
    t1, t2, d3, t4 = pose
    return [f"θ1 = {t1:.1f}°", f"θ2 = {t2:.1f}°", f"d3 = {d3:.1f} mm", f"θ4 = {t4:.1f}°"]


def set_pose(lab: Lab, pose: Pose) -> str:
    """Type the four joint values in the sliders' number boxes; the readout once it shows them."""
    for label, value in zip(JOINT_LABELS, pose, strict=True):
        lab.set(label, value)
    return lab.wait_readout(*readout_parts(pose))


def flat4(matrix: list[list[float]]) -> list[str]:
    return [fmt4(x) for row in matrix for x in row]


def scalar(lab: Lab, testid: str) -> str:
    """The number after '=' in a typeset scalar such as det(²J) = 0.00000 m²."""
    # As a person reads (and copies) it: an invisible minus keeping a sign's place is not text.
    text = lab.page.get_by_test_id(testid).inner_text() or ""
    match = re.search(r"=\s*([-−]?\d+\.\d+)", text)
    assert match, f"no number in {testid}: {text!r}"
    return match.group(1).replace("−", "-")


def assert_panels_show(lab: Lab, base_url: str, pose: Pose) -> dict[str, Any]:
    """⁰A₄ and the four elementary matrices show what POST /api/panels returns for ``pose``."""
    api = api_post(base_url, "/api/panels", {"q": si(pose)})
    expected = flat4(api["A04"])
    assert lab.wait_numbers("live-A04", expected) == expected
    for i, matrix in enumerate(api["A"], start=1):
        assert lab.numbers(f"live-A{i}") == flat4(matrix), f"live-A{i}"
    return api


def thumbs(lab: Lab) -> list[str]:
    return [str(lab.thumb(label).get_attribute("aria-valuenow")) for label in JOINT_LABELS]


def boxes(lab: Lab) -> list[str]:
    return [str(lab.box(label).input_value()) for label in JOINT_LABELS]


def png_size(path: Path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    width, height = struct.unpack(">II", head[16:24])
    return int(width), int(height)


# ---- one shared tab, in file order (see the ``lab`` fixture) ------------------------------------
def test_page_loads_without_console_errors(lab: Lab) -> None:
    """Loading, moving a slider and opening every tab raise no console error and no page
    error, and the page asks nothing of any other server than the app's one address."""
    # ``lab`` has recorded console messages, page errors and requests since before its load.
    lab.set("θ1 (°)", 10)
    lab.wait_readout("θ1 = 10.0°")
    for name in TABS_FR:
        lab.tab(name)
    lab.page.get_by_test_id("tau-bars-4").wait_for()
    lab.page.get_by_test_id("verdict-3c.C1_12").wait_for()
    lab.page.wait_for_timeout(1000)  # late errors (a render, a reconnection) arrive too
    lab.tab("1 · MGD")
    # Nothing is ignored. What viser logs here (WebGL in software, THREE.Clock deprecated,
    # "GPU stall due to ReadPixels", "Tried to send ViewerCameraMessage but websocket is not
    # connected!") has type "log" or "warning", not "error".
    assert lab.errors == []
    assert lab.elsewhere == []


def test_theta2_zero_is_singular_and_back(lab: Lab, lab_url: str) -> None:
    """θ2 = 0: det ²J = 0, the singularity marker and a message; θ2 = 40°: all cleared."""
    lab.tab("2 · MCD")
    singularity = lab.page.get_by_test_id("singularity")
    messages = lab.page.get_by_test_id("status-message")

    lab.set("θ2 (°)", 40)
    lab.wait_readout("θ2 = 40.0°")
    lab.set("θ2 (°)", 0)
    lab.wait_readout("θ2 = 0.0°")
    expect(singularity).to_have_attribute("data-level", "singular")
    expect(messages).to_have_count(1)
    expect(messages).to_contain_text("det J = 0")
    assert scalar(lab, "live-det_J_R2") == "0.00000"
    assert scalar(lab, "live-det_J_R0") == "0.00000"

    lab.set("θ2 (°)", 40)
    lab.wait_readout("θ2 = 40.0°")
    expect(singularity).to_have_attribute("data-level", "ok")
    expect(messages).to_have_count(0)
    api = api_post(lab_url, "/api/panels", {"q": si((0, 40, 0, 0))})
    assert scalar(lab, "live-det_J_R2") == f"{api['det_J_R2']:.5f}" != "0.00000"
    lab.tab("1 · MGD")


def test_pose_from_sliders_matches_the_api(lab: Lab, lab_url: str) -> None:
    """A pose typed in the four sliders: ⁰A₄ (and ⁱ⁻¹Aᵢ) show the API's numbers, 4 decimals."""
    pose = (30.0, 45.0, 100.0, -60.0)
    set_pose(lab, pose)
    api = assert_panels_show(lab, lab_url, pose)
    a04 = api["A04"]
    expect(lab.page.get_by_test_id("readout-E")).to_contain_text(
        f"x = {a04[0][3] * 1000:.1f} mm, y = {a04[1][3] * 1000:.1f} mm, "
        f"z = {a04[2][3] * 1000:.1f} mm"
    )
    assert thumbs(lab) == ["30", "45", "100", "-60"]


def test_d3_at_both_ends_of_its_stroke(lab: Lab) -> None:
    """End and Home on d3's thumb: 210 mm and 0 mm, and ⁰A₄[2][3] = d4 − d3."""
    thumb = lab.thumb("d3 (mm)")
    assert (thumb.get_attribute("aria-valuemin"), thumb.get_attribute("aria-valuemax")) == (
        "0",
        "210",
    )
    for key, d3, z in (("End", 210, "-0.2300"), ("Home", 0, "-0.0200")):
        thumb.focus()
        thumb.press(key)
        lab.wait_readout(f"d3 = {d3:.1f} mm")
        expect(thumb).to_have_attribute("aria-valuenow", str(d3))
        expect(lab.box("d3 (mm)")).to_have_value(str(d3))
        numbers = lab.numbers("live-A04")
        assert len(numbers) == 16
        assert numbers[11] == z


def test_preset_buttons_move_sliders_and_panels(lab: Lab, lab_url: str) -> None:
    """The presets "q = 0", "θ2 = 0 (singulier)" and "prise" (the French page) set the four
    sliders, the readout and ⁰A₄."""
    singularity = lab.page.get_by_test_id("singularity")
    presets: list[tuple[str, Pose, str]] = [
        ("q = 0", (0, 0, 0, 0), "singular"),
        ("θ2 = 0 (singulier)", (30, 0, 100, 0), "singular"),
        ("prise", (-35, 80, 150, 40), "ok"),
    ]
    for name, pose, level in presets:
        lab.page.get_by_role("button", name=name, exact=True).click()
        lab.wait_readout(*readout_parts(pose))
        for label, value in zip(JOINT_LABELS, pose, strict=True):
            expect(lab.thumb(label)).to_have_attribute("aria-valuenow", f"{value:g}")
        assert boxes(lab) == [f"{v:g}" for v in pose]
        expect(singularity).to_have_attribute("data-level", level)
        assert_panels_show(lab, lab_url, pose)


def test_errata_verdicts(lab: Lab, lab_url: str) -> None:
    """Across the three parts: one verdict per printed answer; exactly the 5 errata are red.
    Only the open part is in the page (a light tab), so each part is read in turn."""
    verdicts: dict[str, str] = {}
    last = {
        "1 · MGD": "verdict-1b.A04_q0",
        "2 · MCD": "verdict-2c.singular",
        "3 · Dynamique": "verdict-3c.B21",
    }
    for name in TABS_FR:
        lab.tab(name)
        lab.page.get_by_test_id(last[name]).wait_for()
        shown: dict[str, str] = lab.page.evaluate(
            """() => Object.fromEntries([...document.querySelectorAll('[data-verdict]')]
                     .map(e => [e.dataset.testid.replace(/^verdict-/, ''), e.dataset.verdict]))"""
        )
        assert lab.page.locator("[data-verdict]").count() == len(shown)  # no id twice
        assert not set(shown) & set(verdicts), "a part shows another part's verdicts"
        verdicts.update(shown)
    exercise = api_get(lab_url, "/api/exercise")
    answers = {a["id"]: a["matches"] for q in exercise["questions"] for a in q["answers"]}
    assert set(verdicts) == set(answers)
    assert {a for a, v in verdicts.items() if v == "erratum"} == ERRATA == set(exercise["errata"])
    assert {a for a, v in verdicts.items() if v == "match"} == set(answers) - ERRATA
    lab.tab("1 · MGD")


def test_two_tabs_have_independent_state(lab: Lab, fresh_lab: Any) -> None:
    """Each browser tab is its own viser client, with its own state."""
    set_pose(lab, (25, 60, 50, 0))
    b = fresh_lab()
    b.wait_readout(*readout_parts((0, 0, 0, 0)))  # a new tab starts at q = 0
    b.set("θ1 (°)", -40)
    b.wait_readout("θ1 = -40.0°", "θ2 = 0.0°")
    lab.set("θ2 (°)", -20)
    lab.wait_readout("θ1 = 25.0°", "θ2 = -20.0°")
    b.page.wait_for_timeout(500)  # time for a wrongly shared update to arrive
    assert "θ1 = 25.0°" in lab.readout() and "θ2 = -20.0°" in lab.readout()
    assert "θ1 = -40.0°" in b.readout() and "θ2 = 0.0°" in b.readout()
    assert thumbs(lab)[:2] == ["25", "-20"]
    assert thumbs(b) == ["-40", "0", "0", "0"]
    expect(lab.page.get_by_test_id("singularity")).to_have_attribute("data-level", "ok")
    expect(b.page.get_by_test_id("singularity")).to_have_attribute("data-level", "singular")
    assert b.errors == []


def test_screenshots(lab: Lab, artefacts: Path) -> None:
    """The whole page at the "prise" (pick) pose, and the "3 · Dynamique" tab (tests/artefacts/)."""
    viewport = lab.page.viewport_size
    lab.close_notification(timeout_ms=500)
    expect(lab.page.get_by_text("Software WebGL rendering detected")).to_have_count(0)
    lab.page.get_by_role("button", name="prise", exact=True).click()
    lab.wait_readout(*readout_parts((-35, 80, 150, 40)))
    shots = {"scara-lab-page.png": "1 · MGD", "scara-lab-dynamique.png": "3 · Dynamique"}
    for filename, tab in shots.items():
        lab.tab(tab)
        lab.page.get_by_test_id("live-B" if tab.startswith("3") else "live-A04").wait_for()
        lab.page.wait_for_timeout(300)  # the scene's next frames
        path = artefacts / filename
        lab.page.screenshot(path=str(path), full_page=True)
        width, height = png_size(path)
        assert width >= viewport["width"] and height >= viewport["height"]
        assert path.stat().st_size > 50_000  # a rendered page, not a blank one
    lab.tab("1 · MGD")


def test_language_switch_to_english(lab: Lab) -> None:
    """Switching "Langue / Language" to English changes the tabs, the statements and the
    verdicts. Last: the switch rebuilds the tab's whole GUI."""
    from app.html.exercise_text import load_exercise
    from app.i18n import t

    fr, en = (load_exercise(lang).question("1a").statement_paragraphs[0] for lang in ("fr", "en"))
    assert "$" not in fr + en  # plain text, so inner_text is the paragraph as written
    statement = lab.page.get_by_test_id("question-1a").locator("xpath=..")
    expect(statement).to_contain_text(fr)
    expect(lab.page.get_by_test_id("verdict-1b.A1")).to_have_text(t("match", "fr"))
    lab.set("θ2 (°)", 0)
    lab.wait_readout("θ2 = 0.0°")

    lab.page.locator(f"[id='{lab.slider_id('Langue / Language')}']").click()
    lab.page.get_by_role("option", name="English", exact=True).click()

    lab.page.get_by_role("button", name="1 · Geometry", exact=True).wait_for()
    statement = lab.page.get_by_test_id("question-1a").locator("xpath=..")
    expect(lab.page.get_by_test_id("question-1a")).to_contain_text("Question 1(a)")
    expect(statement).to_contain_text(en)
    expect(statement).not_to_contain_text(fr)
    expect(lab.page.get_by_test_id("verdict-1b.A1")).to_have_text(t("match", "en"))
    expect(lab.page.get_by_test_id("status-message")).to_have_text(t("singular", "en"))
    expect(lab.page.get_by_role("button", name="Reset", exact=True)).to_be_visible()
    lab.tab("3 · Dynamics")
    for answer in sorted(ERRATA):
        expect(lab.page.get_by_test_id(f"verdict-{answer}")).to_have_text(t("erratum", "en"))
    expect(lab.page.get_by_test_id("verdict-3a.2T1")).to_have_text(t("match", "en"))
    # The whole session of the shared tab: still no console error.
    assert lab.errors == []
