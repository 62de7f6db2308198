r"""Formulas on the page as MathML (no network, no script: browsers render it natively).

:func:`mathml` reads a small TeX subset: letters and numbers, ``_`` and ``^`` with a character or
a ``{group}``, ``\frac{a}{b}``, ``\sqrt{x}``, ``\text{words}``, ``\left( \right)`` (plain
brackets), Greek letters as Unicode or as ``\theta``-style names, and the operators
``+ - = < > ≤ ≥ × · ≈ , ( ) [ ] |`` (also ``\le \ge \times \cdot \approx \pi \Sigma \sum``).
Everything is escaped; anything else is an error (a formula that does not parse is a bug in the
report, not something to show half-typeset).

>>> mathml("F_K = k_3 y^3")
'<math><msub><mi>F</mi><mi>K</mi></msub><mo>=</mo><msub><mi>k</mi><mn>3</mn></msub><msup><mi>y</mi><mn>3</mn></msup></math>'
>>> "<mfrac>" in mathml(r"\frac{F + F_K}{P}", display=True)
True
"""

from __future__ import annotations

import html
import re

__all__ = ["mathml"]

_GREEK = {
    "alpha": "α",
    "beta": "β",
    "gamma": "γ",
    "delta": "δ",
    "epsilon": "ε",
    "theta": "θ",
    "lambda": "λ",
    "mu": "μ",
    "nu": "ν",
    "pi": "π",
    "rho": "ρ",
    "sigma": "σ",
    "tau": "τ",
    "phi": "φ",
    "psi": "ψ",
    "omega": "ω",
    "Delta": "Δ",
    "Sigma": "Σ",
    "Omega": "Ω",
}
_OPERATORS = {
    "le": "≤",
    "ge": "≥",
    "times": "×",
    "cdot": "·",
    "approx": "≈",
    "sum": "∑",
    "partial": "∂",
    "to": "→",
    "quad": "\u2003",
    "qquad": "\u2003\u2003",
    "infty": "∞",
    "pm": "±",
    "lt": "<",
    "gt": ">",
}
_OPS = set("+-=<>≤≥×·≈,()[]|/:;−∑→±*") | {"\u2003", "\u2003\u2003"}
_FUNCTIONS = {"sin", "cos", "tan", "max", "min", "arcsin", "sqrt", "ln", "exp", "d"}


class _Parser:
    def __init__(self, text: str):
        self.text = text
        self.i = 0

    def error(self, what: str) -> ValueError:
        return ValueError(f"formula {self.text!r} at {self.i}: {what}")

    def peek(self) -> str:
        return self.text[self.i] if self.i < len(self.text) else ""

    def group(self) -> str:
        """``{...}`` as a row, or one atom."""
        self.skip()
        if self.peek() == "{":
            self.i += 1
            inner = self.row(until="}")
            if self.peek() != "}":
                raise self.error("missing }")
            self.i += 1
            return f"<mrow>{inner}</mrow>"
        return self.atom()

    def raw_group(self) -> str:
        self.skip()
        if self.peek() != "{":
            raise self.error("expected {")
        depth, start = 0, self.i
        while self.i < len(self.text):
            c = self.text[self.i]
            depth += c == "{"
            depth -= c == "}"
            self.i += 1
            if depth == 0:
                return self.text[start + 1 : self.i - 1]
        raise self.error("missing }")

    def skip(self) -> None:
        while self.peek() == " ":
            self.i += 1

    def command(self) -> str:
        self.i += 1
        start = self.i
        while self.peek().isalpha():
            self.i += 1
        name = self.text[start : self.i]
        if not name:  # \, \; \! spacing
            self.i += 1
            return '<mspace width="0.2em"/>'
        if name == "frac":
            return f"<mfrac>{self.group()}{self.group()}</mfrac>"
        if name == "sqrt":
            return f"<msqrt>{self.group()}</msqrt>"
        if name in {"text", "mathrm"}:
            words = html.escape(self.raw_group())
            return f"<mtext>{words}</mtext>" if name == "text" else f'<mi mathvariant="normal">{words}</mi>'
        if name in {"left", "right"}:
            self.skip()
            c = self.text[self.i]
            self.i += 1
            return f'<mo stretchy="true">{html.escape(c)}</mo>'
        if name in _GREEK:
            return f"<mi>{_GREEK[name]}</mi>"
        if name in _OPERATORS:
            return f"<mo>{_OPERATORS[name]}</mo>"
        if name in _FUNCTIONS:
            return f'<mi mathvariant="normal">{name}</mi>'
        raise self.error(f"unknown command \\{name}")

    def atom(self) -> str:
        self.skip()
        c = self.peek()
        if not c:
            raise self.error("expected a symbol")
        if c == "\\":
            return self.command()
        if c.isdigit() or (c == "." and self.text[self.i + 1 : self.i + 2].isdigit()):
            start = self.i
            while self.peek().isdigit() or self.peek() == ".":
                self.i += 1
            return f"<mn>{self.text[start : self.i]}</mn>"
        if c.isalpha() or c in "°′":
            self.i += 1
            return f"<mi>{html.escape(c)}</mi>"
        if c in _OPS:
            self.i += 1
            return f"<mo>{'−' if c == '-' else html.escape(c)}</mo>"
        raise self.error(f"unexpected {c!r}")

    def row(self, until: str = "") -> str:
        out = []
        while True:
            self.skip()
            c = self.peek()
            if not c or c == until:
                return "".join(out)
            if c == "}":
                raise self.error("unbalanced }")
            base = self.group() if c == "{" else self.atom()
            sub = sup = None
            while True:
                self.skip()
                if self.peek() == "_" and sub is None:
                    self.i += 1
                    word = re.match(r"\{([A-Za-z]{2,})\}", self.text[self.i :])
                    if word:  # a word as an index (F_{cell}): upright, one identifier
                        self.i += word.end()
                        sub = f'<mi mathvariant="normal">{word.group(1)}</mi>'
                    else:
                        sub = self.group()
                elif self.peek() == "^" and sup is None:
                    self.i += 1
                    sup = self.group()
                else:
                    break
            if sub and sup:
                base = f"<msubsup>{base}{sub}{sup}</msubsup>"
            elif sub:
                base = f"<msub>{base}{sub}</msub>"
            elif sup:
                base = f"<msup>{base}{sup}</msup>"
            out.append(base)


def mathml(tex: str, *, display: bool = False) -> str:
    """The formula `tex` (a small TeX subset, see the module) as a MathML ``<math>`` element."""
    parser = _Parser(tex)
    body = parser.row()
    if parser.i != len(tex):
        raise parser.error("unbalanced }")
    attrs = ' display="block"' if display else ""
    return f"<math{attrs}>{body}</math>"
