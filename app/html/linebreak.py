"""Line breaking of long display formulas, by terms, as a teacher writes them.

A pure LaTeX transform (the formulas are trusted: sympy's printer or content/): a sum wider
than the panel becomes an ``aligned`` block, one line per group of terms, each new line
starting with its sign; a bracket too wide for a line is opened over several
(``\\left( … \\right.`` then ``\\left. … \\right)``); a matrix too wide has each long
entry stacked over several lines in its cell.
"""

from __future__ import annotations

import itertools
import math
import re

#: Visible characters of a line of the exercise panel (640 px at the panel's font size).
LINE_WIDTH = 62

_OPEN = re.compile(r"\\left\s*(\\\{|\\langle|[(\[|.])")
_CLOSE = re.compile(r"\\right\s*(\\\}|\\rangle|[)\]|.])")


def width(tex: str) -> float:
    """Estimate how many characters wide ``tex`` is once typeset."""
    t = re.sub(r"\\(begin|end)\{\w+\}", "", tex)
    t = re.sub(r"\\(left|right|dot|ddot|vec|mathcal|mathrm|text|quad|underbrace)\b", "", t)
    t = re.sub(r"\\[,;!]", "", t)
    t = re.sub(r"[_^]\{([^{}]*)\}", lambda m: "y" * math.ceil(0.6 * len(m.group(1))), t)
    t = re.sub(r"[_^](\\[a-zA-Z]+|.)", "y", t)
    t = re.sub(r"\\[a-zA-Z]+", "x", t)
    ops = len(re.findall(r"[+=\-]", t))
    return len(re.sub(r"[{}\s&]", "", t)) + 1.5 * ops


def _scan(tex: str) -> list[tuple[int, int]]:
    """(index, depth before it) of each character, depth counting {}, \\left…\\right and
    \\begin…\\end."""
    out = []
    depth = 0
    i = 0
    while i < len(tex):
        if tex.startswith("\\{", i) or tex.startswith("\\}", i):
            out += [(i, depth), (i + 1, depth)]
            i += 2
            continue
        m = _OPEN.match(tex, i) or re.compile(r"\\begin\{\w+\}").match(tex, i)
        if m:
            out += [(k, depth) for k in range(i, m.end())]
            depth += 1
            i = m.end()
            continue
        m = _CLOSE.match(tex, i) or re.compile(r"\\end\{\w+\}").match(tex, i)
        if m:
            depth -= 1
            out += [(k, depth) for k in range(i, m.end())]
            i = m.end()
            continue
        c = tex[i]
        if c in "})]":  # a plain bracket groups its terms as \left…\right does
            depth -= 1
        out.append((i, depth))
        if c in "{([":
            depth += 1
        i += 1
    return out


def split_terms(tex: str) -> list[str]:
    """Split a sum into its top-level terms.

    Parameters
    ----------
    tex : str
        LaTeX of a sum.

    Returns
    -------
    list of str
        The terms, each but the first starting with its sign.
    """
    cuts = [0]
    previous = ""
    for i, depth in _scan(tex):
        c = tex[i]
        if (
            depth == 0
            and c in "+-"
            and previous not in ("", "=", "(", "+", "-", "&", "{", "^", "_")
        ):
            cuts.append(i)
        if not c.isspace():
            previous = c if depth == 0 else "x"
    cuts.append(len(tex))
    return [tex[a:b].strip() for a, b in itertools.pairwise(cuts) if tex[a:b].strip()]


def _split_top(tex: str, sep: str) -> list[str]:
    """``tex`` cut at its top-level ``sep`` (``&`` or ``\\\\``)."""
    parts, start = [], 0
    scan = dict(_scan(tex))
    i = 0
    while i < len(tex):
        if (
            tex.startswith(sep, i)
            and scan.get(i, 1) == 0
            and not (sep == "&" and tex[i - 1 : i] == "\\")
        ):
            parts.append(tex[start:i])
            start = i + len(sep)
            i = start
            continue
        i += 1
    parts.append(tex[start:])
    return parts


def _fragments(term: str, limit: float) -> list[tuple[str, bool]]:
    """A term as pieces a line may end between; True: a break before this piece falls
    inside a bracket the term opens (the line then closes it with ``\\right.``)."""
    if width(term) <= limit:
        return [(term, False)]
    for i, depth in _scan(term):
        m = _OPEN.match(term, i)
        if depth == 0 and m:
            inner_start = m.end()
            level = 1
            j = inner_start
            while j < len(term):
                opening = _OPEN.match(term, j)
                if opening:
                    level += 1
                    j = opening.end()
                    continue
                close = _CLOSE.match(term, j)
                if close:
                    level -= 1
                    if level == 0:
                        break
                    j = close.end()
                    continue
                j += 1
            else:
                return [(term, False)]
            inner = split_terms(term[inner_start:j])
            if len(inner) < 2:
                return [(term, False)]
            pieces = [(term[:inner_start] + " " + inner[0], False)]
            pieces += [(t, True) for t in inner[1:]]
            last, inside = pieces[-1]
            pieces[-1] = (last + " " + term[j:], inside)  # the bracket's close, then the rest
            return pieces
    return [(term, False)]


def lines(tex: str, limit: float = LINE_WIDTH) -> list[str]:
    """Cut a sum into lines.

    Parameters
    ----------
    tex : str
        LaTeX of a sum.
    limit : float
        The widest line, in characters (see :func:`width`).

    Returns
    -------
    list of str
        The lines; a term wider than ``limit`` that opens no bracket is a line of its own.
    """
    pieces = [p for t in split_terms(tex) for p in _fragments(t, limit)]
    out: list[str] = []
    current = ""
    for text, inside in pieces:
        if current and width(current + text) > limit:
            out.append(current + (r" \right." if inside else ""))
            current = (r"\left. " if inside else "") + text
        else:
            current = f"{current} {text}".strip()
    if current:
        out.append(current)
    return out


def _break_matrix(tex: str, limit: float) -> str:
    """A matrix too wide: each entry wider than its share stacked over several lines."""
    m = re.match(r"(\\begin\{(\w*matrix)\})(.*)(\\end\{\2\})$", tex.strip(), re.S)
    if not m:
        return tex
    rows = [_split_top(r, "&") for r in _split_top(m.group(3), "\\\\")]
    columns = max(len(r) for r in rows)
    widths = [max(width(r[k]) if k < len(r) else 0.0 for r in rows) for k in range(columns)]
    narrow = [w for w in widths if w <= 10]
    wide = columns - len(narrow)
    share = max((limit - sum(narrow) - 2 * columns) / max(wide, 1), 16.0)
    out_rows = []
    for row in rows:
        cells = []
        for cell in row:
            parts = lines(cell.strip(), share) if width(cell) > share else [cell.strip()]
            if len(parts) > 1:
                body = r" \\ ".join(parts)
                cell = rf"\begin{{array}}{{l}} {body} \end{{array}}"
            cells.append(cell)
        out_rows.append(" & ".join(cells))
    return m.group(1) + r" \\ ".join(out_rows) + m.group(4)


def break_lines(tex: str, limit: float = LINE_WIDTH) -> str:
    """Return ``tex`` as it is if it fits in ``limit`` characters, else broken over lines."""
    if width(tex) <= limit or r"\begin{aligned}" in tex or r"\begin{array}" in tex:
        return tex
    sides = _split_top(tex, "=")
    lhs, rhs = (sides[0], "=".join(sides[1:])) if len(sides) > 1 else ("", tex)
    if re.match(r"\s*\\begin\{\w*matrix\}.*\\end\{\w*matrix\}\s*$", rhs, re.S):
        return (
            f"{lhs}= {_break_matrix(rhs, limit - width(lhs))}" if lhs else _break_matrix(rhs, limit)
        )
    parts = lines(rhs.strip(), limit - width(lhs) - 2)
    if len(parts) < 2:
        return tex
    first = rf"{lhs} &= {parts[0]}" if lhs else f"& {parts[0]}"
    rest = "".join(rf" \\ &\quad {p}" for p in parts[1:])
    return rf"\begin{{aligned}} {first}{rest} \end{{aligned}}"
