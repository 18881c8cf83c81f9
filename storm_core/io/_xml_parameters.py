"""Design parameters in mechanism XML files (``docs/mechanism-xml.md``, "Design parameters").

A file declares its parameters as children of ``<mechanism>``::

    <parameter name="height" default="0.4" min="0.2" max="0.8" unit="m"/>

and any attribute of any element may use them in braces, ``point="{base_radius} 0 {height}"`` or
``axis="{platform_radius - base_radius} 0 {height}"``: an arithmetic expression of the parameters,
numbers, ``+ - * / **``, parentheses, ``pi`` and the functions ``sin cos tan asin acos atan atan2 sqrt
hypot abs min max``. The file is parsed once (:func:`storm_core.io.read_parametric`);
:meth:`ParametricDocument.build_design` fills the expressions for new values and reads the mechanism from
the parsed tree, without parsing the text again. Reading a file the usual way (``storm_core.load``) uses
the defaults. A bad declaration, an unknown name in an expression, or a value outside its range is one
``ValueError`` line naming the file, line and element.
"""

from __future__ import annotations

import ast
import copy
import importlib
import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from storm_core._validate import shown
from storm_core.io._reader import Where, finite_number
from storm_core.library._parameters import DesignParameter
from storm_core.mechanism._mechanism import Mechanism

Element = Any  # an lxml element (lxml ships no type stubs)

_BRACES = re.compile(r"\{([^{}]*)\}")
_FUNCTIONS: dict[str, Callable[..., float]] = {
    "sin": math.sin, "cos": math.cos, "tan": math.tan, "asin": math.asin, "acos": math.acos,
    "atan": math.atan, "atan2": math.atan2, "sqrt": math.sqrt, "hypot": math.hypot, "abs": abs,
    "min": min, "max": max,
}
_CONSTANTS = {"pi": math.pi}
_OPERATORS = (ast.Expression, ast.BinOp, ast.UnaryOp, ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow,
              ast.USub, ast.UAdd, ast.Constant, ast.Name, ast.Load, ast.Call)
_PARAMETER_ATTRS = {"name", "default", "min", "max", "unit", "description"}


def _label(el: Element, where: Where) -> str:
    """``file:line: <tag> #k 'name'``, ``k`` counting the elements of that tag in document order."""
    root = el.getroottree().getroot()
    n = next(i for i, e in enumerate(root.iter(el.tag), 1) if e is el)
    return where.at(el, n)


def _compile(expr: str, names: frozenset[str], what: str) -> Any:
    """The code of one ``{expr}``; a syntax error, a disallowed construct or an unknown name: ValueError."""
    try:
        tree = ast.parse(expr.strip(), mode="eval")
    except SyntaxError:
        raise ValueError(f"{what}: cannot read {shown('{' + expr + '}')} as an expression") from None
    for node in ast.walk(tree):
        if not isinstance(node, _OPERATORS):
            raise ValueError(f"{what}: {shown('{' + expr + '}')}: only numbers, parameters, + - * / **, "
                             "parentheses and math functions are allowed")
        if isinstance(node, ast.Constant) and (isinstance(node.value, bool)
                                               or not isinstance(node.value, (int, float))):
            raise ValueError(f"{what}: {shown('{' + expr + '}')}: {shown(node.value)} is not a number")
        if isinstance(node, ast.Call) and (not isinstance(node.func, ast.Name) or node.keywords
                                           or node.func.id not in _FUNCTIONS):
            raise ValueError(f"{what}: {shown('{' + expr + '}')}: unknown function (known: "
                             f"{', '.join(_FUNCTIONS)})")
        if isinstance(node, ast.Name) and node.id not in names | set(_FUNCTIONS) | set(_CONSTANTS):
            known = ", ".join(sorted(names - set(_CONSTANTS))) or "none declared"
            raise ValueError(f"{what}: unknown parameter {shown(node.id)} in {shown('{' + expr + '}')} "
                             f"(parameters: {known})")
    return compile(tree, "<parameter expression>", "eval")


@dataclass(frozen=True)
class _Template:
    """One attribute written with expressions: its element, name, text pieces and compiled expressions."""

    element: Element
    attr: str
    original: str
    pieces: tuple[str, ...]  # len(codes) + 1 literal pieces around the expressions
    codes: tuple[Any, ...]
    where: str

    def fill(self, values: dict[str, float]) -> str:
        out = [self.pieces[0]]
        scope: dict[str, Any] = {"__builtins__": {}, **_FUNCTIONS, **_CONSTANTS, **values}
        for code, piece in zip(self.codes, self.pieces[1:], strict=True):
            try:
                x = float(eval(code, scope))  # noqa: S307  (compiled from the checked node types above)
            except (ArithmeticError, ValueError, TypeError) as exc:
                raise ValueError(f"{self.where}: {self.attr}: cannot evaluate with "
                                 f"{_shown_values(values)}: {exc}") from None
            out.append(repr(x))
            out.append(piece)
        return "".join(out)


def _shown_values(values: dict[str, float]) -> str:
    return ", ".join(f"{k}={v:g}" for k, v in values.items())


def _number_attr(el: Element, attr: str, at: str, default: float | None = None) -> float:
    text = el.get(attr)
    if text is None:
        if default is not None:
            return default
        raise ValueError(f"{at}: missing attribute {attr!r}")
    return finite_number(text, attr, at)


def _parameter_el(el: Element, where: Where) -> DesignParameter:
    at = _label(el, where)
    unknown = sorted(set(el.keys()) - _PARAMETER_ATTRS)
    if unknown:
        raise ValueError(f"{at}: unknown attribute {shown(unknown[0])}")
    if el.get("name") is None:
        raise ValueError(f"{at}: missing attribute 'name'")
    default = _number_attr(el, "default", at)
    low = _number_attr(el, "min", at, -math.inf)
    high = _number_attr(el, "max", at, math.inf)
    if not (math.isfinite(low) and math.isfinite(high)):
        raise ValueError(f"{at}: a parameter needs its range, 'min' and 'max'")
    try:
        return DesignParameter(el.get("name"), default, low, high, el.get("unit", "m"),
                               el.get("description", ""))
    except ValueError as exc:
        raise ValueError(f"{at}: {str(exc).partition(': ')[2] or exc}") from None


@dataclass(frozen=True)
class ParametricDocument:
    """A mechanism XML file parsed once, with its declared :class:`DesignParameter` values
    (``design_parameters``, in file order); :meth:`build_design` reads the mechanism for new values."""

    filename: str
    name: str
    design_parameters: tuple[DesignParameter, ...]
    _root: Element = field(repr=False)
    _templates: tuple[_Template, ...] = field(repr=False)
    _where: dict[str, str] = field(repr=False)  # parameter name -> its element's label
    _read: Callable[[Element, str], Any] | None = field(default=None, repr=False)  # filled root -> document

    def values(self, **values: Any) -> dict[str, float]:
        """Every parameter's value: ``values`` over the defaults, checked (one-line ``ValueError``)."""
        known = {p.name: p for p in self.design_parameters}
        unknown = sorted(set(values) - set(known))
        if unknown:
            raise ValueError(f"{self.filename}: unknown design parameter(s) {', '.join(unknown)} "
                             f"(parameters: {', '.join(known) or 'none declared'})")
        out = {p.name: p.default for p in self.design_parameters}
        for name, value in values.items():
            try:
                out[name] = known[name].check(value)
            except ValueError as exc:
                raise ValueError(f"{self._where[name]}: {str(exc).partition(': ')[2]}") from None
        return out

    def filled(self, **values: Any) -> Element:
        """A copy of the parsed tree with every expression replaced by its value."""
        full = self.values(**values)
        texts = [(t, t.fill(full)) for t in self._templates]
        for t, text in texts:  # set on the shared tree, copied, and the templates put back
            t.element.set(t.attr, text)
        try:
            return copy.deepcopy(self._root)
        finally:
            for t, _ in texts:
                t.element.set(t.attr, t.original)

    def document(self, **values: Any) -> Any:
        """The :class:`~storm_core.io.MechanismDocument` for ``values`` (over the defaults)."""
        if self._read is None:
            raise ValueError(f"{self.filename}: this parametric document has no reader")
        return self._read(self.filled(**values), self.filename)

    def build_design(self, **values: Any) -> Mechanism:
        """The mechanism for design-parameter ``values`` (over the defaults), without parsing the file
        again."""
        mech: Mechanism = self.document(**values).mechanism
        return mech


def parametric_root(root: Element, filename: str,
                    read: Callable[[Element, str], Any] | None = None) -> ParametricDocument:
    """The :class:`ParametricDocument` of a parsed ``<mechanism>`` root (declarations and expressions
    checked); ``read`` turns a filled root into a document (:mod:`storm_core.io._xml`)."""
    where = Where(filename)
    params: list[DesignParameter] = []
    labels: dict[str, str] = {}
    for el in root:
        if isinstance(el.tag, str) and el.tag == "parameter":
            if root.get("version") == "1":
                raise ValueError(f"{_label(el, where)}: design parameters need format version 2 "
                                 '(<mechanism version="2">)')
            p = _parameter_el(el, where)
            if p.name in labels:
                raise ValueError(f"{_label(el, where)}: a parameter {p.name!r} is already declared "
                                 f"({labels[p.name]})")
            params.append(p)
            labels[p.name] = _label(el, where)
    names = frozenset(labels)
    templates = []
    for el in root.iter():
        if not isinstance(el.tag, str) or el.tag == "parameter":
            continue
        for attr, text in el.items():
            if "{" not in text and "}" not in text:
                continue
            what = f"{_label(el, where)}: {attr}"
            if root.get("version") == "1":
                raise ValueError(f"{what}: {shown(text)}: parameter expressions need format version 2 "
                                 '(<mechanism version="2">)')
            parts = _BRACES.split(text)  # literal, expr, literal, expr, ..., literal
            pieces, exprs = parts[0::2], parts[1::2]
            if any("{" in p or "}" in p for p in pieces):
                raise ValueError(f"{what}: unbalanced braces in {shown(text)}")
            codes = tuple(_compile(e, names, what) for e in exprs)
            templates.append(_Template(el, attr, text, tuple(pieces), codes, _label(el, where)))
    return ParametricDocument(filename, root.get("name", ""), tuple(params), root, tuple(templates), labels,
                              read)


def _braced(root: Element) -> bool:
    """Whether an attribute of the document holds a brace (an expression): one XPath (compiled once), in
    lxml's C, not a Python loop over every attribute."""
    global _BRACED_XPATH
    if _BRACED_XPATH is None:
        etree = importlib.import_module("lxml.etree")  # lazy, as the parser (lxml ships no type stubs)
        _BRACED_XPATH = etree.XPath('boolean(//@*[contains(., "{") or contains(., "}")])')
    return bool(_BRACED_XPATH(root))


_BRACED_XPATH: Any = None


def with_defaults(root: Element, filename: str) -> Element:
    """``root`` with its expressions filled with the defaults (``root`` itself when it has none)."""
    if not _braced(root) and root.find("parameter") is None:
        return root
    return parametric_root(root, filename).filled()


__all__ = ["ParametricDocument", "parametric_root", "with_defaults"]
