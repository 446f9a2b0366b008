"""No English in the French interface, and no French in the English one.

A tab (in-process server, a raw websocket client as a browser connects) opens every part
of the exercise in French, then in English. Every string it was sent and shows (labels,
dropdown choices, buttons, hints, the text of every HTML panel) is checked against the
other language's interface strings (``content/ui.toml``, the "check my answer" panel of
``content/check_hints.toml``) and against the English strings a proof-reader found in the
French page.
"""

from __future__ import annotations

import asyncio
import html.parser
import re
import tomllib
from importlib import resources
from typing import Any

from app.i18n import strings
from app.values.address import TABS
from tests.support.classroom_client import GuiClient, in_process_server, open_tab, run_in_thread

#: Found in the French page by a proof-reader: each must never come back.
FOUND_IN_FRENCH = (
    "θ2 = 0 (singular)",
    "pick",
    "right",
    "left",
    "computed_torque",
    "pulse",
    "wrong key",
    "Stretched arm",
)
#: Shorter strings than this are compared with whole labels and choices, not inside text.
MIN_FRAGMENT = 12


class _Text(html.parser.HTMLParser):
    """The text of an HTML panel, as a person reads it (MathML included)."""

    def __init__(self) -> None:
        super().__init__()
        self.parts: list[str] = []

    def handle_data(self, data: str) -> None:
        self.parts.append(data)


def visible(tab: GuiClient) -> tuple[set[str], str]:
    """(whole labels, choices and buttons; the text of every panel) of ``tab``, hidden
    ones included (a scenario's inputs show when it is chosen)."""
    whole: set[str] = set()
    text: list[str] = []
    for element in tab.gui.values():
        for key in ("label", "hint", "placeholder"):
            value = element.get(key)
            if isinstance(value, str) and value and not value.startswith("scara-lab-"):
                whole.add(value.strip())
        for option in element.get("options") or ():
            if isinstance(option, str):
                whole.add(option.strip())
        content = element.get("content")
        if isinstance(content, str) and 'data-testid="check-notation"' not in content:
            # (the notation's help shows the LaTeX a student may type, as code: not read)
            parser = _Text()
            parser.feed(content)
            text.append("".join(parser.parts))  # MathML's tokens side by side, as shown
    joined = re.sub(r"\s+", " ", " ".join([*text, *whole]))
    return whole, joined


def table(lang: str) -> set[str]:
    """Every interface string of ``lang`` whose other language says it differently, cut at
    its ``{placeholders}`` into the fragments that are shown as they are."""
    hints = tomllib.loads(resources.files("content").joinpath("check_hints.toml").read_text())
    entries = [*strings().values(), *hints["panel"].values()]
    other = "en" if lang == "fr" else "fr"
    own = {str(e[other]) for e in entries}
    out: set[str] = set()
    for e in entries:
        if e[lang] == e[other]:
            continue
        for fragment in re.split(r"\{[^}]*\}", str(e[lang])):
            fragment = fragment.strip(" :;,.()—-")
            if (
                fragment
                and not any(fragment in s for s in own)
                and re.search(r"[a-z]{3}", fragment)
            ):
                out.add(fragment)
    return out


def leaks(shown: tuple[set[str], str], foreign: set[str]) -> list[str]:
    whole, text = shown
    found = []
    for s in sorted(foreign):
        if s in whole or (len(s) >= MIN_FRAGMENT and s in text):
            found.append(s)
    return found


async def open_every_part(tab: GuiClient, lang: str) -> tuple[set[str], str]:
    """Open each part with its button; everything the tab was sent meanwhile."""
    labels = {part: strings()[f"part_{part}"][lang] for part in TABS}
    first = labels["1"]

    def group_uuid() -> str | None:
        for uuid, e in tab.gui.items():
            if first in (e.get("options") or ()) and e["type"] == "GuiButtonGroupMessage":
                return uuid
        return None

    assert await tab.wait_until(lambda: group_uuid() is not None, 30)
    group = group_uuid()
    assert group is not None
    for part, label in labels.items():
        await tab.set_value(group, label)
        marker = {"1": "question-1a", "2": "question-2a", "3": "question-3a"}.get(part)
        # The buttons' label says which part is open.
        opened = strings()["parts_open"][lang].format(part=label)
        assert await tab.wait_until(lambda o=opened: tab.gui[group]["label"] == o, 30)
        if marker:
            assert await tab.wait_until(lambda m=marker: tab.html(m) is not None, 30)
        else:
            await asyncio.sleep(1.5)  # the Cycle's plots, the Simulation's inputs
    # Each part's panel is built once and kept: what was sent is what the tab can show.
    return visible(tab)


def test_no_english_in_the_french_interface_and_no_french_in_the_english_one() -> None:
    with in_process_server("visible-words-key-0123456789") as (url, _room, _viser):
        shown: dict[str, Any] = {}

        async def scenario() -> None:
            tab = await open_tab(url, "proof-reader")
            try:
                shown["fr"] = await open_every_part(tab, "fr")
                await tab.set_value(tab.find("Langue / Language"), "English")
                assert await tab.wait_until(
                    lambda: any(e.get("label") == "Reset" for e in tab.gui.values()), 30
                )
                shown["en"] = await open_every_part(tab, "en")
            finally:
                await tab.close()

        run_in_thread(scenario, 240.0, name="visible-words")
    assert "Réinitialiser" in shown["fr"][0] and "Reset" in shown["en"][0]
    assert len(shown["fr"][1]) > 10_000  # every part's text was read
    english = table("en") | set(FOUND_IN_FRENCH)
    assert leaks(shown["fr"], english) == []
    assert leaks(shown["en"], table("fr")) == []
    assert "la matrice jacobienne vectorielle" not in shown["en"][1]
    for lang in ("fr", "en"):  # every formula typeset: no LaTeX shows through
        text = shown[lang][1]
        where = [
            text[max(0, i - 60) : i + 20] for i in range(len(text)) if text.startswith("&=", i)
        ]
        assert where == [], (lang, where)
        assert "\\" not in text, (lang, text[text.index("\\") - 60 : text.index("\\") + 20])
