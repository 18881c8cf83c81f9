"""The mechanism XML format, version 1: load and save (STORM Sec. II: "the robot geometry and
configuration is defined using XML").

The format mirrors the data model field by field (see ``docs/mechanism-xml.md``)::

    <mechanism version="1" name="four-bar" topology="loop" loop_size="4">
      <leg name="leg1">
        <joint type="R" name="crank" point="0.0 0.0 0.0" axis="0.0 0.0 1.0" actuated="true"/>
        ...
      </leg>
      <leg name="leg2"> ... <subloop name="Pa"><branch> <joint .../> ... </branch> ... </subloop> </leg>
      <carried> <joint .../> ... </carried>
      <cable name="c1" link="1" anchor="x y z" attachment="x y z"/>   (anchor_link="k": anchored on link k)
      <joint_order> <item joint="crank"/> ... </joint_order>
    </mechanism>

Floats are written with ``repr`` (shortest string that reads back to the same double), so
``load(save(m))`` reproduces every array bit for bit. Bad input raises one ``ValueError`` line
naming the file, the line, the element and the problem; a missing file is a ``FileNotFoundError``.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from storm_core._validate import shown
from storm_core.io._reader import MAX_FILE_BYTES, Where, finite_number, parse_xml, read_bytes
from storm_core.io._visuals import LinkVisuals, MeshSearch, Visual, resolve_visuals
from storm_core.io._xml_joint import matrix, opt_vector, parse_joint, vector
from storm_core.io._xml_parameters import ParametricDocument, parametric_root, with_defaults
from storm_core.io._xml_write import FORMAT_VERSION, mechanism_to_xml, save_mechanism
from storm_core.mechanism._joint import Joint
from storm_core.mechanism._mechanism import TOPOLOGIES, Mechanism
from storm_core.mechanism._parts import Cable, Coupling, Leg, SubLoop

#: Versions this module reads.
READABLE_VERSIONS: tuple[str, ...] = ("1", "2")

PathLike = str | os.PathLike[str]
Element = Any  # an lxml element (lxml ships no type stubs)


# ---- reading ------------------------------------------------------------------------------

def _children(el: Element, where: Where, allowed: Sequence[str]) -> Iterator[Element]:
    for child in el:
        if not isinstance(child.tag, str):  # comments, processing instructions
            continue
        if child.tag not in allowed:
            n = where.number(child)
            raise ValueError(f"{where.at(child, n)}: unexpected element inside <{el.tag}> "
                             f"(expected {', '.join('<' + a + '>' for a in allowed)})")
        yield child


def _joint_el(el: Element, where: Where) -> Joint:
    n = where.number(el)
    return parse_joint(el, where.later(el, n))


def _leg_el(el: Element, where: Where) -> Leg:
    n = where.number(el)
    at = where.at(el, n)
    _no_unknown(el, {"name"}, at)
    elements: list[Joint | SubLoop] = []
    for child in _children(el, where, ("joint", "subloop")):
        if child.tag == "joint":
            elements.append(_joint_el(child, where))
        else:
            sn = where.number(child)
            sat = where.at(child, sn)
            _no_unknown(child, {"name"}, sat)
            branches: list[tuple[Joint, ...]] = []
            for br in _children(child, where, ("branch",)):
                bn = where.number(br)
                js = tuple(_joint_el(j, where) for j in _children(br, where, ("joint",)))
                if not js:
                    raise ValueError(f"{where.at(br, bn)}: a branch needs at least one <joint>")
                branches.append(js)
            try:
                elements.append(SubLoop(tuple(branches), child.get("name", "")))
            except ValueError as exc:
                raise ValueError(f"{sat}: {exc}") from None
    if not elements:
        raise ValueError(f"{at}: a leg needs at least one <joint> (it does not reach the platform)")
    return Leg(tuple(elements), el.get("name", ""))


def _no_unknown(el: Element, allowed: set[str], at: str) -> None:
    unknown = sorted(set(el.keys()) - allowed)
    if unknown:
        raise ValueError(f"{at}: unknown attribute {shown(unknown[0])}")


def _check_loop_size(loop_size: int, topology: str, legs: Sequence[Leg], at: str) -> None:
    """``loop_size``: the number of joints of a "loop" (J1..Jn over its two legs); absent otherwise."""
    n = sum(len(leg.joints) for leg in legs)
    if topology == "loop":
        if loop_size != n:
            counts = " + ".join(str(len(leg.joints)) for leg in legs)
            raise ValueError(f"{at}: loop_size: must be the loop's number of joints, {n} (legs: {counts}), "
                             f"got {loop_size}")
    elif loop_size != 0:
        raise ValueError(f"{at}: loop_size: only a topology=\"loop\" mechanism has one, got {loop_size} "
                         f"for topology {topology!r}")


@dataclass(frozen=True)
class MechanismDocument:
    """A mechanism file's content: the ``mechanism``, its ``description`` and ``source`` texts, and
    the ``visuals`` (mesh files per link; empty when the file has none)."""

    mechanism: Mechanism
    description: str = ""
    source: str = ""
    visuals: LinkVisuals = field(default_factory=dict)


def _coupling_el(el: Element, where: Where) -> Coupling:
    """``<coupling name value><term coordinate coefficient/>...</coupling>``."""
    at = where.at(el, where.number(el))
    _no_unknown(el, {"name", "value"}, at)
    terms = []
    for t in _children(el, where, ("term",)):
        tat = where.at(t, where.number(t))
        _no_unknown(t, {"coordinate", "coefficient"}, tat)
        name = t.get("coordinate")
        if name is None:
            raise ValueError(f"{tat}: missing attribute 'coordinate'")
        terms.append((name, finite_number(t.get("coefficient", ""), "coefficient", tat)))
    value = finite_number(el.get("value", "0"), "value", at)
    try:
        return Coupling(tuple(terms), value, el.get("name", ""), at)
    except ValueError as exc:
        raise ValueError(f"{at}: {exc}") from None


def _root_attributes(root: Element, where: Where) -> tuple[str, str, int]:
    """``(location, topology, loop_size)`` of the ``<mechanism>`` element, its version checked."""
    if root.tag != "mechanism":
        raise ValueError(f"{where.at(root)}: the root element must be <mechanism>, got <{root.tag}>")
    at = where.at(root)
    _no_unknown(root, {"version", "name", "topology", "loop_size", "precision"}, at)
    version = root.get("version")
    readable = ", ".join(READABLE_VERSIONS)
    if version is None:
        raise ValueError(f"{at}: missing attribute 'version' (this reader understands version {readable})")
    if version not in READABLE_VERSIONS:
        raise ValueError(f"{at}: unsupported format version {shown(version)} (this reader understands "
                         f"version {readable}; a newer storm-sim may read it)")
    topology = root.get("topology")
    if topology is None:
        raise ValueError(f"{at}: missing attribute 'topology' (one of {', '.join(TOPOLOGIES)})")
    if topology not in TOPOLOGIES:
        raise ValueError(f"{at}: topology: must be one of {', '.join(TOPOLOGIES)}, got {shown(topology)}")
    loop_text = root.get("loop_size", "0")
    try:
        loop_size = int(loop_text)
    except ValueError:
        raise ValueError(f"{at}: loop_size: expected an integer, got {shown(loop_text)}") from None
    return at, topology, loop_size


def _cable_el(el: Element, where: Where) -> Cable:
    """``<cable name link anchor attachment anchor_link/>`` (``anchor_link`` optional, default 0)."""
    cat = where.at(el, where.number(el))
    _no_unknown(el, {"name", "link", "anchor", "attachment", "anchor_link"}, cat)
    link_text = el.get("link")
    if link_text is None:
        raise ValueError(f"{cat}: missing attribute 'link'")
    links = []
    for what, text in (("link", link_text), ("anchor_link", el.get("anchor_link", "0"))):
        try:
            links.append(int(text))
        except ValueError:
            raise ValueError(f"{cat}: {what}: expected a link index, got {shown(text)}") from None
    try:
        return Cable(vector(el, "anchor", cat), vector(el, "attachment", cat), links[0], el.get("name", ""),
                     links[1])
    except ValueError as exc:
        raise ValueError(f"{cat}: {exc}") from None


def _visual_el(el: Element, where: Where) -> tuple[str, Visual]:
    """``(link, visual)`` of ``<visual link mesh scale pose source_link/>``."""
    vat = where.at(el, where.number(el))
    _no_unknown(el, {"link", "mesh", "scale", "pose", "source_link"}, vat)
    link_name, mesh = el.get("link"), el.get("mesh")
    if link_name is None or mesh is None:
        raise ValueError(f"{vat}: missing attribute {'link' if link_name is None else 'mesh'!r}")
    scale = opt_vector(el, "scale", vat)
    pose3 = matrix(el, "pose", vat, 4, 3)
    pose = np.eye(4)
    if pose3 is not None:
        pose[:3] = pose3
    try:
        vis = Visual(mesh, np.ones(3) if scale is None else scale, pose, el.get("source_link", ""))
    except ValueError as exc:
        raise ValueError(f"{vat}: {str(exc).partition(': ')[2]}") from None
    return link_name, vis


def _order_el(el: Element, where: Where) -> list[str]:
    """The joint names of ``<joint_order><item joint=.../>...</joint_order>``."""
    order = []
    for item in _children(el, where, ("item",)):
        n = where.number(item)
        name = item.get("joint")
        if name is None:
            raise ValueError(f"{where.at(item, n)}: missing attribute 'joint'")
        order.append(name)
    return order


@dataclass
class _Parts:
    """What the children of ``<mechanism>`` hold, collected in document order."""

    legs: list[Leg] = field(default_factory=list)
    carried: list[Joint] = field(default_factory=list)
    cables: list[Cable] = field(default_factory=list)
    order: list[str] = field(default_factory=list)
    couplings: list[Coupling] = field(default_factory=list)
    visuals: dict[str, list[Visual]] = field(default_factory=dict)
    description: str = ""
    source: str = ""

    def add(self, child: Element, where: Where) -> None:
        tag = child.tag
        if tag == "description":
            self.description = child.text or ""
        elif tag == "source":
            self.source = child.text or ""
        elif tag == "leg":
            self.legs.append(_leg_el(child, where))
        elif tag == "carried":
            self.carried.extend(_joint_el(j, where) for j in _children(child, where, ("joint",)))
        elif tag == "cable":
            self.cables.append(_cable_el(child, where))
        elif tag == "coupling":
            self.couplings.append(_coupling_el(child, where))
        elif tag == "joint_order":
            self.order.extend(_order_el(child, where))
        elif tag == "parameter":  # design parameters: read by _xml_parameters, their values filled in
            where.number(child)
        else:  # visual
            link, vis = _visual_el(child, where)
            self.visuals.setdefault(link, []).append(vis)


_ROOT_CHILDREN = ("description", "source", "parameter", "leg", "carried", "cable", "joint_order", "visual",
                  "coupling")


def _parse_root(root: Element, filename: str) -> MechanismDocument:
    """The document of a parsed root; design-parameter expressions filled with their defaults."""
    return parse_document_root(with_defaults(root, filename), filename)


def parse_document_root(root: Element, filename: str) -> MechanismDocument:
    """The document of a parsed root whose attributes hold plain values (no parameter expressions)."""
    where = Where(filename)
    at, topology, loop_size = _root_attributes(root, where)
    parts = _Parts()
    for child in _children(root, where, _ROOT_CHILDREN):
        parts.add(child, where)
    if not parts.legs:
        raise ValueError(f"{at}: a mechanism needs at least one <leg>")
    _check_loop_size(loop_size, topology, parts.legs, at)
    mech_name = root.get("name", "")
    try:
        mech = Mechanism(tuple(parts.legs), topology, tuple(parts.carried), tuple(parts.cables), mech_name,
                         tuple(parts.order), loop_size, tuple(parts.couplings),
                         finite_number(root.get("precision", "0"), "precision", at))
    except ValueError as exc:
        msg = str(exc)
        prefix = f"mechanism {mech_name!r}: " if mech_name else "mechanism: "
        raise ValueError(f"{at}: {msg[len(prefix):] if msg.startswith(prefix) else msg}") from None
    unknown_links = sorted(set(parts.visuals) - set(mech.link_names)) if parts.visuals else []
    if unknown_links:  # (the link names compile the mechanism: only with visuals)
        raise ValueError(f"{at}: <visual> link {shown(unknown_links[0])} is not a link of the mechanism "
                         f"(links: {', '.join(mech.link_names)})")
    return MechanismDocument(mech, parts.description, parts.source,
                             {k: tuple(v) for k, v in parts.visuals.items()})


def mechanism_from_xml(text: str | bytes, *, filename: str = "<string>") -> Mechanism:
    """The mechanism of a version-1 XML document given as text."""
    return _document_of(text.encode("utf-8") if isinstance(text, str) else text, filename).mechanism


#: Documents that :func:`_document_of` keeps, and the largest document it keeps (bytes).
MEMO_SIZE = 32
MEMO_BYTES = 2**20
_DOCUMENTS: dict[tuple[str, bytes], MechanismDocument] = {}


def _document_of(data: bytes, filename: str) -> MechanismDocument:
    """The document of the XML bytes ``data`` (its messages naming ``filename``), for the readers that return
    its mechanism (never handed out: its ``visuals`` dict is not frozen). A mechanism is a frozen value and
    the reading a function of the bytes and the name: the same document read again gives the same
    mechanism, read once (with the analysis plans it caches), as :func:`functools.lru_cache` would (the
    last :data:`MEMO_SIZE` documents of at most :data:`MEMO_BYTES`; a bad document raises every time)."""
    key = (filename, data)
    small = len(data) <= MEMO_BYTES
    hit = _DOCUMENTS.get(key) if small else None
    if hit is not None:
        return hit
    out = _parse_root(parse_xml(data, filename), filename)
    if small:
        if len(_DOCUMENTS) >= MEMO_SIZE:
            _DOCUMENTS.pop(next(iter(_DOCUMENTS)), None)  # the oldest
        _DOCUMENTS[key] = out
    return out


def document_from_xml(text: str | bytes, *, filename: str = "<string>") -> MechanismDocument:
    """Mechanism, description, source and visuals of a version-1 XML document given as text."""
    # as bytes: lxml refuses a str that starts with an encoding declaration
    data = text.encode("utf-8") if isinstance(text, str) else text
    return _parse_root(parse_xml(data, filename), filename)


def load_mechanism_xml(path: PathLike) -> Mechanism:
    """Read a mechanism XML file (version 1); the same content read again gives the same mechanism, read
    once (:func:`_document_of`). Its visuals' meshes are looked up as :func:`read_mechanism_document` does
    (the same warnings and errors), then dropped."""
    data, name = read_bytes(path, "mechanism XML")
    doc = _document_of(data, name)
    if doc.visuals:
        resolve_visuals(doc.visuals, MeshSearch.for_file(name, (), False), name)
    return doc.mechanism


def read_mechanism_document(path: PathLike, *, package_paths: Iterable[PathLike] = (),
                            allow_outside: bool = False) -> MechanismDocument:
    """Read a mechanism XML file with its description, source and visuals (their meshes resolved as
    :class:`~storm_core.io._visuals.MeshSearch` says; one that may not be read keeps a ``problem`` and is a
    :class:`~storm_core.io._visuals.MeshWarning`)."""
    data, name = read_bytes(path, "mechanism XML")
    doc = _parse_root(parse_xml(data, name), name)
    if not doc.visuals:
        return doc
    search = MeshSearch.for_file(name, package_paths, allow_outside)
    return replace(doc, visuals=resolve_visuals(doc.visuals, search, name))


def read_parametric(path: PathLike) -> ParametricDocument:
    """A mechanism XML file with its design parameters (``<parameter>``), parsed once:
    :meth:`~storm_core.io.ParametricDocument.build_design` reads the mechanism for new values."""
    data, name = read_bytes(path, "mechanism XML")
    return parametric_from_xml(data, filename=name)


def parametric_from_xml(text: str | bytes, *, filename: str = "<string>") -> ParametricDocument:
    """:func:`read_parametric` of a document given as text (a sweep's workers get the file's bytes)."""
    data = text.encode("utf-8") if isinstance(text, str) else text
    return parametric_root(parse_xml(data, filename), filename, parse_document_root)


# ---- the registered models as files -------------------------------------------------------

def write_library(folder: PathLike) -> list[Path]:
    """Write every registered model (:mod:`storm_core.library._library`) to ``folder/<name>.xml``;
    returns the paths."""
    from storm_core.library._library import LIBRARY

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    return [save_mechanism(entry.build(), out / f"{entry.name}.xml", description=entry.description,
                           source=entry.source) for entry in LIBRARY]


__all__ = ["FORMAT_VERSION", "MAX_FILE_BYTES", "MechanismDocument", "ParametricDocument", "document_from_xml",
           "parametric_from_xml", "read_parametric", "load_mechanism_xml",
           "mechanism_from_xml", "mechanism_to_xml", "parse_xml", "read_bytes", "read_mechanism_document",
           "save_mechanism", "write_library"]
