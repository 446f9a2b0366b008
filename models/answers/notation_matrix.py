"""Cut the text of a whole matrix or vector into the texts of its entries, safely.

A matrix is typed as students write it:

* rows separated by ``;``, a new line or ``\\\\``, entries by ``&`` or by a comma followed
  by a space (``0,5`` with no space is still the decimal comma): ``c1, -s1, 0; s1, c1, 0``;
* rows in brackets, as sympy and numpy print them: ``[[c1, -s1], [s1, c1]]``;
* LaTeX ``\\begin{bmatrix} … \\end{bmatrix}`` (or ``pmatrix``, ``matrix``, ``vmatrix``
  is refused: a determinant is not a matrix), as copied from notes.

Each entry's text is then read by :func:`models.answers.notation.read` (never ``eval``).
One pass over text of bounded length (:data:`models.answers.notation.MAX_LENGTH`), no
backtracking regular expression, no recursion.
"""

from __future__ import annotations

from models.answers.notation_errors import NotationError

#: Most rows and columns of a matrix read (⁰J is 6×4).
MAX_ROWS = 8
MAX_COLUMNS = 8

_OPEN = "([{"
_CLOSE = ")]}"
_ENVIRONMENTS = ("bmatrix", "pmatrix", "Bmatrix", "matrix", "smallmatrix")


def _strip_environment(text: str) -> tuple[str, bool]:
    """The body of ``\\begin{bmatrix} … \\end{bmatrix}`` (and ``\\left[ … \\right]``
    around it), and whether there was one."""
    body = text.strip()
    for left, right in (("\\left[", "\\right]"), ("\\left(", "\\right)")):
        if body.startswith(left) and body.endswith(right):
            body = body[len(left) : -len(right)].strip()
    if not body.startswith("\\begin{"):
        return text, False
    close = body.find("}")
    name = body[len("\\begin{") : close]
    end = f"\\end{{{name}}}"
    if name not in _ENVIRONMENTS or not body.endswith(end):
        raise NotationError("matrix_environment", environment=name[:20])
    return body[close + 1 : -len(end)], True


def _split(text: str, separators: tuple[str, ...], comma_space: bool) -> list[str]:
    """``text`` cut at the separators that stand outside brackets."""
    parts: list[str] = []
    depth = 0
    start = 0
    i = 0
    n = len(text)
    while i < n:
        ch = text[i]
        if ch in _OPEN:
            depth += 1
        elif ch in _CLOSE:
            depth -= 1
        elif depth == 0:
            hit = next((sep for sep in separators if text.startswith(sep, i)), None)
            if hit is None and comma_space and ch == "," and i + 1 < n and text[i + 1] in " \t":
                hit = ","
            if hit is not None:
                parts.append(text[start:i])
                i += len(hit)
                start = i
                continue
        i += 1
    parts.append(text[start:])
    return parts


def _bracketed(part: str) -> str | None:
    """The inside of ``[ … ]`` or ``( … )`` if the brackets enclose the whole of ``part``."""
    p = part.strip()
    if len(p) < 2 or p[0] not in "[(" or p[-1] != {"[": "]", "(": ")"}[p[0]]:
        return None
    depth = 0
    for k, ch in enumerate(p):
        depth += 1 if ch in _OPEN else -1 if ch in _CLOSE else 0
        if depth == 0 and k < len(p) - 1:
            return None
    return p[1:-1]


def split_matrix(text: str) -> list[list[str]]:
    """The entries' texts, row by row (rows may differ in length: the caller says so).

    >>> split_matrix("c1, -s1; s1, c1")
    [['c1', '-s1'], ['s1', 'c1']]
    >>> split_matrix("[[0,5, a1], [0, 1]]")
    [['0,5', 'a1'], ['0', '1']]
    >>> split_matrix(r"\\begin{bmatrix} c1 & 0 \\\\ 0 & 1 \\end{bmatrix}")
    [['c1', '0'], ['0', '1']]
    """
    if not isinstance(text, str):
        raise NotationError("not_text")
    body, latex = _strip_environment(text)
    if latex:
        rows = _split(body, ("\\\\",), comma_space=False)
        grid = [_split(r, ("&",), comma_space=False) for r in rows]
    else:
        inner = _bracketed(body)
        outer = _split(inner, (";", "\n"), comma_space=True) if inner is not None else None
        if outer is not None and len(outer) > 1 and all(_bracketed(r) is not None for r in outer):
            # [[a, b], [c, d]]: rows in brackets.
            rows = [_bracketed(r) or "" for r in outer]
        else:
            if inner is not None and outer is not None and len(outer) > 1:
                body = inner  # [a, b; c, d], (a, b, c): brackets around the whole
            rows = _split(body, (";", "\n", "\\\\"), comma_space=False)
        grid = [_split(r, ("&",), comma_space=True) for r in rows]
    grid = [[e.strip() for e in row] for row in grid if any(e.strip() for e in row)]
    if not grid:
        raise NotationError("empty")
    if len(grid) > MAX_ROWS or max(len(r) for r in grid) > MAX_COLUMNS:
        raise NotationError("matrix_too_large", limit=MAX_ROWS)
    for i, row in enumerate(grid):
        for j, e in enumerate(row):
            if not e:
                raise NotationError("matrix_empty_entry", row=i + 1, column=j + 1)
    return grid


def is_grid(text: str) -> bool:
    """Whether ``text`` has separators of entries or rows outside brackets (else it is one
    formula: a vector written with unit vectors, ``(th1d + th2d) z0``)."""
    try:
        grid = split_matrix(text)
    except NotationError:
        return True  # let the grid reader say what is wrong
    return len(grid) > 1 or len(grid[0]) > 1
