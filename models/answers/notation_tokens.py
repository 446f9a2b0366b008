"""The tokens of a formula as students type it: plain text, Unicode, and a LaTeX subset.

One pass, left to right, over text of bounded length (see
:data:`models.answers.notation.MAX_LENGTH`); no regular expression that can backtrack over the
whole text, no recursion. Every token keeps its position, so a refusal can say where it sits.

What is read (each decision is written in ``content/notation.toml``, ``[help]``):

* numbers ``2``, ``0.5``, ``0,5`` (a comma between two digits is a decimal comma: no
  function of the notation takes two arguments, so a comma never separates arguments),
  ``1e-3``;
* names: ASCII letters and digits (``th1d``, ``lG2``), with subscripts ``_1``, ``_{G_2}``,
  ``₁``, the letters θ, ϑ, π, the dots of ``θ̇1``, ``ḋ3``, ``θ̈1`` and primes ``'``, ``′``,
  ``″``; the name itself is read by :mod:`models.answers.notation_names`;
* the operators ``+ - * / ^ **`` and their Unicode forms ``− · × ⋅ ÷``, superscripts ``²``,
  ``³``, ``⁻¹``;
* brackets ``( ) [ ] { }``;
* LaTeX: ``\\cos \\sin \\tan \\sqrt \\frac \\dfrac \\tfrac \\theta \\vartheta \\pi \\ell
  \\dot \\ddot \\cdot \\times \\left \\right`` and spacing commands.
"""

from __future__ import annotations

import unicodedata
from dataclasses import dataclass, field

from models.answers.notation_errors import NotationError
from models.answers.notation_names import NUMBER_WORDS, computed_term

#: Functions of the notation (each takes one argument).
FUNCTION_NAMES: tuple[str, ...] = ("cos", "sin", "tan", "sqrt")
#: Longest number, in characters.
MAX_NUMBER_LENGTH = 30

_SUPERSCRIPTS = {
    "⁰": "0",
    "¹": "1",
    "²": "2",
    "³": "3",
    "⁴": "4",
    "⁵": "5",
    "⁶": "6",
    "⁷": "7",
    "⁸": "8",
    "⁹": "9",
    "⁻": "-",
    "⁺": "+",
}
_SUBSCRIPTS = {chr(0x2080 + k): str(k) for k in range(10)}
_OPERATORS = {
    "+": "+",
    "-": "-",
    "−": "-",  # minus sign
    "–": "-",  # en dash, as word processors turn a minus
    "*": "*",
    "·": "*",
    "⋅": "*",
    "∙": "*",
    "×": "*",
    "/": "/",
    "÷": "/",
    "∕": "/",
    "⁄": "/",
    "^": "^",
}
_OPEN = {"(": "(", "[": "[", "{": "{"}
_CLOSE = {")": "(", "]": "[", "}": "{"}
_SPACES = " \t\n\r\u00a0\u2009\u202f\u2002\u2003"
_INVISIBLE = {"\u200b", "\u200c", "\u200d", "\u2060", "\ufeff", "\u00ad"}
_PRIMES = {"'": 1, "′": 1, "″": 2, "‴": 3}
_DOT_ABOVE, _DIAERESIS = "\u0307", "\u0308"
_VECTOR_ARROW = "\u20d7"  # combining right arrow above
_GREEK_NAMES = {"θ": "theta", "ϑ": "theta"}
#: Letters NFC composes with a dot: read as the letter and its dot.
_DOTTED_LETTERS = {"ḋ": "d"}
_LATEX_NAMES = {"theta": "theta", "vartheta": "theta", "ell": "l"}
_LATEX_FUNCTIONS = {"cos": "cos", "sin": "sin", "tan": "tan", "sqrt": "sqrt"}
_LATEX_FRACTIONS = ("frac", "dfrac", "tfrac")
_LATEX_OPERATORS = {"cdot": "*", "times": "*", "div": "/"}
_LATEX_IGNORED = ("left", "right", "big", "Big", "bigl", "bigr", "Bigl", "Bigr")
_LATEX_SPACES = ("quad", "qquad")
_LATEX_SPACE_SYMBOLS = ",;:! "
_DERIVATIVE_WORDS = ("ddot", "dot", "dd", "d")


@dataclass
class Token:
    """One token. ``kind``: ``num``, ``name``, ``func``, ``op``, ``open``, ``close``,
    ``sup`` (a superscript exponent), ``frac``, ``end``.

    ``value``: the number's text (a point for the decimal mark), the name flattened
    (``l_{G_2}`` → ``lG2``), the function, the operator, the bracket (for ``close``, the
    opening bracket it matches), the superscript's integer. ``dots``: the derivatives
    marked outside the name's letters (dots, primes, ``\\dot``). ``start``/``end``: the
    token's span in the text; ``space_before``: whitespace precedes it.
    """

    kind: str
    value: str
    start: int
    end: int
    text: str
    dots: int = 0
    space_before: bool = False
    subscripted: bool = field(default=False)


def _fragment(text: str, start: int, end: int | None = None) -> str:
    end = start + 1 if end is None else end
    return text[start : max(end, start + 1)][:40]


def _word_at(text: str, i: int) -> tuple[int, str] | None:
    """The run of letters around ``text[i]`` (a letter), if it is a word of two letters or
    more: ``(start, word)``."""
    start, end = i, i + 1
    while start > 0 and text[start - 1].isalpha():
        start -= 1
    while end < len(text) and text[end].isalpha():
        end += 1
    word = text[start:end]
    return (start, word) if len(word) >= 2 else None


def _character_error(text: str, i: int) -> NotationError:
    ch = text[i]
    if unicodedata.category(ch) == "No" and "FRACTION" in unicodedata.name(ch, ""):
        # ½, ¾: a fraction as one character (NFKC writes it 1⁄2).
        parts = unicodedata.normalize("NFKC", ch).replace("\u2044", "/")
        return NotationError("fraction_character", column=i + 1, character=ch, suggestion=parts)
    if ch.isalpha() and unicodedata.name(ch, "").startswith("LATIN"):
        # é, ç: on a French keyboard, but no name of the notation has one.
        found = _word_at(text, i)
        if found is not None:
            start, word = found
            return NotationError(
                "word",
                column=start + 1,
                word=word,
                suggestion=NUMBER_WORDS.get(word.lower(), ""),
            )
        return NotationError("accented_letter", column=i + 1, character=ch)
    name = unicodedata.name(ch, "?")
    kind = (
        "invisible_character"
        if ch in _INVISIBLE
        or unicodedata.category(ch)
        in (
            "Cf",
            "Cc",
        )
        else "bad_character"
    )
    return NotationError(
        kind,
        column=i + 1,
        character=ch if kind == "bad_character" else "",
        code=f"U+{ord(ch):04X}",
        unicode_name=name,
    )


class _Lexer:
    def __init__(self, text: str) -> None:
        self.text = text
        self.i = 0
        self.tokens: list[Token] = []
        self.space = False

    # -- helpers ---------------------------------------------------------------------------

    def peek(self, k: int = 0) -> str:
        j = self.i + k
        return self.text[j] if j < len(self.text) else ""

    def add(self, kind: str, value: str, start: int, dots: int = 0, sub: bool = False) -> None:
        self.tokens.append(
            Token(kind, value, start, self.i, self.text[start : self.i], dots, self.space, sub)
        )
        self.space = False

    def latex_word(self) -> str:
        """The letters of a LaTeX command at ``self.i`` (just after the backslash)."""
        j = self.i
        while j < len(self.text) and self.text[j].isascii() and self.text[j].isalpha():
            j += 1
        word = self.text[self.i : j]
        self.i = j
        return word

    # -- the pass ----------------------------------------------------------------------------

    def run(self) -> list[Token]:
        text = self.text
        while self.i < len(text):
            ch = text[self.i]
            start = self.i
            if ch in _SPACES or ch == "~":
                self.i += 1
                self.space = True
            elif (ch.isascii() and ch.isdigit()) or (ch == "." and self.peek(1).isdigit()):
                self.number()
            elif (ch.isascii() and ch.isalpha()) or ch in _GREEK_NAMES or ch in _DOTTED_LETTERS:
                self.name()
            elif ch == "π":
                self.i += 1
                self.add("name", "pi", start)
            elif ch == "*" and self.peek(1) == "*":
                self.i += 2
                self.add("op", "^", start)
            elif ch in _OPERATORS:
                self.i += 1
                self.add("op", _OPERATORS[ch], start)
            elif ch in _OPEN:
                self.i += 1
                self.add("open", _OPEN[ch], start)
            elif ch in _CLOSE:
                self.i += 1
                self.add("close", _CLOSE[ch], start)
            elif ch in _SUPERSCRIPTS:
                self.superscript()
            elif ch == "\\":
                self.command()
            elif ch == ",":
                self.course_comma(start)
                raise NotationError(
                    "comma",
                    column=start + 1,
                    fragment=_fragment(text, max(0, start - 3), start + 4),
                )
            elif ch == "=":
                raise NotationError("equation", column=start + 1)
            elif ch in _PRIMES:
                raise NotationError(
                    "prime_position",
                    column=start + 1,
                    fragment=_fragment(text, max(0, start - 3), start + 1),
                )
            elif ch in '<>!&|%@$#?;:"`_.':
                raise NotationError("unexpected_symbol", column=start + 1, symbol=ch)
            elif ch in _SUBSCRIPTS:
                raise NotationError("unexpected_symbol", column=start + 1, symbol=ch)
            else:
                raise _character_error(text, self.i)
        self.tokens.append(Token("end", "", len(text), len(text), "", 0, self.space))
        return self.tokens

    def course_comma(self, start: int) -> None:
        """``C1,12`` (the course's label C₁,₁₂ typed as printed): say the name is ``C112``."""
        text = self.text
        previous = self.tokens[-1] if self.tokens else None
        pair = text[start + 1 : start + 3]
        if (
            previous is not None
            and previous.kind == "name"
            and previous.end == start
            and len(previous.value) == 2
            and previous.value[0] == "C"
            and previous.value[1] in "1234"
            and len(pair) == 2
            and all(c in "1234" for c in pair)
            and not (start + 3 < len(text) and text[start + 3].isalnum())
        ):
            error = computed_term(previous.value + pair, previous.start + 1)
            if error is not None:
                error.data["name"] = text[previous.start : start + 3]
                error.data.setdefault("suggestion", previous.value + pair)
                raise NotationError(error.kind, **error.data)

    def number(self) -> None:
        text, start = self.text, self.i
        j = start
        while j < len(text) and text[j].isascii() and text[j].isdigit():
            j += 1
        # A decimal mark (point, or comma between digits with no space).
        if (
            j + 1 < len(text)
            and text[j] in ".,"
            and text[j + 1].isascii()
            and text[j + 1].isdigit()
        ):
            j += 1
            while j < len(text) and text[j].isascii() and text[j].isdigit():
                j += 1
        # A scientific exponent: e, optional sign, digits.
        if j < len(text) and text[j] in "eE":
            k = j + 1
            if k < len(text) and text[k] in "+-":
                k += 1
            if k < len(text) and text[k].isascii() and text[k].isdigit():
                while k < len(text) and text[k].isascii() and text[k].isdigit():
                    k += 1
                j = k
        if j < len(text) and text[j] in ".," and j + 1 < len(text) and text[j + 1].isdigit():
            raise NotationError(
                "number_format", column=start + 1, fragment=_fragment(text, start, j + 2)
            )
        if j < len(text) and text[j] == ".":
            raise NotationError(
                "number_format", column=start + 1, fragment=_fragment(text, start, j + 1)
            )
        if j - start > MAX_NUMBER_LENGTH:
            raise NotationError("number_too_large", column=start + 1)
        self.i = j
        self.add("num", text[start:j].replace(",", "."), start)

    def superscript(self) -> None:
        start = self.i
        digits = []
        while self.peek() in _SUPERSCRIPTS:
            digits.append(_SUPERSCRIPTS[self.peek()])
            self.i += 1
        value = "".join(digits)
        body = value.lstrip("+-")
        if not body.isdigit() or len(body) > 3 or value.count("-") + value.count("+") > 1:
            raise NotationError("exponent", column=start + 1, fragment=self.text[start : self.i])
        self.add("sup", str(int(value)), start)

    # -- names -------------------------------------------------------------------------------

    def name(self, dots: int = 0, start: int | None = None) -> None:
        """A name from ``self.i``: letters, digits, subscripts, dots, primes (flattened)."""
        text = self.text
        start = self.i if start is None else start
        parts: list[str] = []
        ch = text[self.i]
        if ch in _GREEK_NAMES:
            parts.append(_GREEK_NAMES[ch])
            self.i += 1
        elif ch in _DOTTED_LETTERS:
            parts.append(_DOTTED_LETTERS[ch])
            dots += 1
            self.i += 1
        elif ch == "\\":
            self.i += 1
            word = self.latex_word()
            if word not in _LATEX_NAMES:
                raise NotationError(
                    "unknown_command", column=self.i - len(word), command="\\" + word
                )
            parts.append(_LATEX_NAMES[word])
        subscripted = False
        while self.i < len(text):
            ch = text[self.i]
            if ch.isascii() and (ch.isalnum()) and not subscripted:
                parts.append(ch)
                self.i += 1
            elif ch in _SUBSCRIPTS:
                parts.append(_SUBSCRIPTS[ch])
                self.i += 1
            elif ch == _DOT_ABOVE:
                dots += 1
                self.i += 1
            elif ch == _DIAERESIS:
                dots += 2
                self.i += 1
            elif ch == _VECTOR_ARROW:
                self.i += 1  # x⃗1: the arrow marks a vector
            elif ch == "_":
                self.i += 1
                parts.append(self.subscript(start))
                subscripted = True
                # "theta_1d", "d_3dot": a derivative word right after a subscript.
                for word in _DERIVATIVE_WORDS:
                    after = self.i + len(word)
                    if text.startswith(word, self.i) and not (
                        after < len(text) and (text[after].isalnum() or text[after] == "_")
                    ):
                        parts.append(word)
                        self.i = after
                        break
            elif ch in _PRIMES:
                dots += _PRIMES[ch]
                self.i += 1
            else:
                break
        self.add("name", "".join(parts), start, dots, subscripted)
        flat = self.tokens[-1].value
        if flat in FUNCTION_NAMES and not dots and not subscripted:
            self.tokens[-1].kind = "func"

    def subscript(self, start: int) -> str:
        """After ``_``: ``{…}`` (letters, digits, commas, nested ``_`` and braces, ``\\theta``)
        or a run of digits, or a run of letters and digits."""
        text = self.text
        if self.peek() == "{":
            depth = 0
            out: list[str] = []
            while self.i < len(text):
                ch = text[self.i]
                if ch == "{":
                    depth += 1
                elif ch == "}":
                    depth -= 1
                    if depth == 0:
                        self.i += 1
                        return "".join(out)
                elif ch.isascii() and ch.isalnum():
                    out.append(ch)
                elif ch in _SUBSCRIPTS:
                    out.append(_SUBSCRIPTS[ch])
                elif ch == "\\" and text.startswith("\\theta", self.i):
                    out.append("theta")
                    self.i += len("\\theta")
                    continue
                elif ch not in "_, ":
                    raise NotationError(
                        "subscript", column=self.i + 1, fragment=_fragment(text, start, self.i + 1)
                    )
                self.i += 1
            raise NotationError("unclosed", column=start + 1, bracket="{")
        ch = self.peek()
        if ch.isascii() and ch.isdigit():
            j = self.i
            while j < len(text) and text[j].isascii() and text[j].isdigit():
                j += 1
        elif ch.isascii() and ch.isalpha():
            j = self.i
            while j < len(text) and text[j].isascii() and text[j].isalnum():
                j += 1
        else:
            raise NotationError(
                "subscript", column=self.i + 1, fragment=_fragment(text, start, self.i + 1)
            )
        out_s = text[self.i : j]
        self.i = j
        return out_s

    # -- LaTeX -------------------------------------------------------------------------------

    def command(self) -> None:
        text, start = self.text, self.i
        self.i += 1
        if self.peek() and self.peek() in _LATEX_SPACE_SYMBOLS:
            self.i += 1
            self.space = True
            return
        if self.peek() in ("{", "}"):
            ch = self.peek()
            self.i += 1
            self.add("open" if ch == "{" else "close", "{", start)
            return
        word_start = self.i
        word = self.latex_word()
        if not word:
            raise NotationError(
                "unknown_command", column=start + 1, command=text[start : self.i + 1]
            )
        if word in _LATEX_NAMES:
            self.i = start
            self.name()
        elif word in _LATEX_FUNCTIONS:
            self.add("func", _LATEX_FUNCTIONS[word], start)
        elif word in _LATEX_FRACTIONS:
            self.add("frac", word, start)
        elif word in _LATEX_OPERATORS:
            self.add("op", _LATEX_OPERATORS[word], start)
        elif word == "pi":
            self.add("name", "pi", start)
        elif word in _LATEX_IGNORED:
            if word in ("left", "right") and self.peek() == ".":
                self.i += 1
            self.space = True
        elif word in _LATEX_SPACES:
            self.space = True
        elif word in ("dot", "ddot"):
            self.dotted(start, 1 if word == "dot" else 2)
        elif word in ("vec", "overrightarrow", "mathbf", "boldsymbol"):
            # \vec{x}_1: a unit vector's name (the arrow marks a vector, not a derivative).
            self.dotted(start, 0, "\\" + word)
        else:
            raise NotationError(
                "unknown_command", column=start + 1, command="\\" + text[word_start : self.i]
            )

    def dotted(self, start: int, order: int, command: str | None = None) -> None:
        """``\\dot{\\theta}_1``, ``\\dot{\\theta_1}``, ``\\dot\\theta_1``, ``\\ddot{d}_3``…
        (``order`` 0: ``\\vec{x}_1``, a name in a command that marks it as a vector)."""
        text = self.text
        while self.peek() and self.peek() in _SPACES:
            self.i += 1
        braced = self.peek() == "{"
        if braced:
            self.i += 1
            while self.peek() and self.peek() in _SPACES:
                self.i += 1
        command = command or ("\\dot" if order == 1 else "\\ddot")
        ch = self.peek()
        is_latex_name = ch == "\\" and any(text.startswith("\\" + w, self.i) for w in _LATEX_NAMES)
        if not ((ch.isascii() and ch.isalpha()) or ch in _GREEK_NAMES or is_latex_name):
            raise NotationError("latex_argument", column=start + 1, command=command)
        self.name(dots=order, start=start)
        if not braced:
            return
        token = self.tokens.pop()
        while self.peek() and self.peek() in _SPACES:
            self.i += 1
        if self.peek() != "}":
            raise NotationError("latex_argument", column=start + 1, command=command)
        self.i += 1
        # Subscripts and primes after the braces: \dot{\theta}_1, \dot{d}_3'.
        if self.peek() == "_" or self.peek() in _PRIMES or self.peek() in _SUBSCRIPTS:
            self.name(start=self.i)
            tail = self.tokens.pop()
            token.value += tail.value
            token.dots += tail.dots
            token.subscripted = token.subscripted or tail.subscripted
        token.kind = "name"
        token.end = self.i
        token.text = text[token.start : self.i]
        self.tokens.append(token)


def tokenize(text: str) -> list[Token]:
    """The tokens of ``text`` (NFC-normalised beforehand by the caller), ending with ``end``.

    Raises :class:`models.answers.notation_errors.NotationError` for a character or a LaTeX
    command outside the notation. An equation (``τ3 = m3 (d3dd + g)``) is refused as such
    before any character of its left-hand side is.
    """
    if "=" in text:
        raise NotationError("equation", column=text.index("=") + 1)
    return _Lexer(text).run()
