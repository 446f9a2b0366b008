"""``GET /key``: the corrected key, a printable page for people (see
:mod:`app.instructor.key_page`)."""

from __future__ import annotations

from fastapi import APIRouter
from fastapi.responses import HTMLResponse

from app.instructor.key_page import key_html
from content import Lang

router = APIRouter(tags=["key"])


@router.get("/key", response_class=HTMLResponse)
def key(lang: Lang = "fr") -> HTMLResponse:
    """The corrected key of the exercise in French or English: one self-contained HTML page
    (styles and maths font included) with a print stylesheet for A4."""
    return HTMLResponse(key_html(lang))
