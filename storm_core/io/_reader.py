"""Reading XML robot files safely: the file (a regular file, at most :data:`MAX_FILE_BYTES`), the parse
(no network, no entities, no ``<!DOCTYPE>``, trailing NUL bytes ignored) and the ``file:line: <element>``
labels of the one-line messages every reader (mechanism XML, URDF, SDF, MJCF) gives."""

from __future__ import annotations

import importlib
import math
import os
import stat
from pathlib import Path
from typing import Any

from storm_core._validate import shown

PathLike = str | os.PathLike[str]
Element = Any  # an lxml element (lxml ships no type stubs)


#: XML namespace of the storm extension elements in URDF and SDF files (``xmlns:storm="..."``).
STORM_NS = "urn:storm-sim:1"


def finite_number(text: str, what: str, at: str) -> float:
    """``text`` as a finite float, else a one-line ``ValueError`` ``"{at}: {what}: ..."`` (the text echoed
    cut short by :func:`~storm_core._validate.shown`)."""
    try:
        x = float(text)
    except ValueError:
        raise ValueError(f"{at}: {what}: expected a number, got {shown(text)}") from None
    if not math.isfinite(x):
        raise ValueError(f"{at}: {what}: expected a finite number, got {shown(text)}")
    return x


def tag_name(tag: object) -> str:
    """An element tag for messages: ``{urn:storm-sim:1}platform`` -> ``storm:platform``."""
    t = str(tag)
    if t.startswith("{"):
        ns, _, local = t[1:].partition("}")
        return f"storm:{local}" if ns == STORM_NS else local
    return t


class Where:
    """Names an element for messages: ``file:line: <joint> #3 'leg2.P2'``."""

    def __init__(self, filename: str) -> None:
        self.filename = filename
        self.counts: dict[str, int] = {}

    def number(self, el: Element) -> int:
        tag = str(el.tag)
        self.counts[tag] = self.counts.get(tag, 0) + 1
        return self.counts[tag]

    def later(self, el: Element, n: int | None = None) -> Label:
        """:meth:`at`, made when a message shows it (``str``, an f-string): most elements have no error."""
        return Label(self, el, n)

    def at(self, el: Element, n: int | None = None) -> str:
        line = getattr(el, "sourceline", None)
        loc = f"{self.filename}:{line}" if line else self.filename
        label = f"<{tag_name(el.tag)}>" + (f" #{n}" if n is not None else "")
        name = el.get("name") if el.tag != "item" else el.get("joint")
        if name:
            label += f" {shown(name)}"
        return f"{loc}: {label}"


class Label:
    """:meth:`Where.at` of an element, made on first ``str`` (what a message shows)."""

    __slots__ = ("_el", "_n", "_text", "_where")

    def __init__(self, where: Where, el: Element, n: int | None) -> None:
        self._where, self._el, self._n, self._text = where, el, n, ""

    def __str__(self) -> str:
        if not self._text:
            self._text = self._where.at(self._el, self._n)
        return self._text

    __format__ = object.__format__  # format(label, "") is str(label)


#: Largest model file read, in bytes (64 MiB); a bigger file is refused with one line (the models of
#: the field are well below a megabyte; a mesh is read by trimesh or MuJoCo, not through this cap).
MAX_FILE_BYTES = 64 * 2**20


def xml_payload(data: bytes) -> bytes:
    """The bytes of an XML document as parsed here: trailing NUL bytes dropped (C writers leave one; MuJoCo
    and yourdfpy read such files), unless the document holds NULs elsewhere (UTF-16 text ends in one)."""
    body = data.rstrip(b"\0\r\n\t ")
    if b"\0" in data[len(body):] and b"\0" not in body:
        return body
    return data


def _line_of(data: bytes, needle: bytes) -> int | None:
    i = data.find(needle)
    return data.count(b"\n", 0, i) + 1 if i >= 0 else None


def parse_xml(data: bytes, filename: str) -> Element:
    """Parse XML bytes safely; a syntax error is one ``ValueError`` line naming the file and line.

    No network, no entity is expanded, and a document type declaration (``<!DOCTYPE``, which can declare
    entities that the loaders would otherwise drop or expand differently) is refused. Trailing NUL bytes
    are ignored (:func:`xml_payload`)."""
    etree = importlib.import_module("lxml.etree")  # lazy; lxml ships no type stubs
    parser = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=False, load_dtd=False)
    data = xml_payload(data)
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as exc:
        msg = str(exc.msg if getattr(exc, "msg", None) else exc).splitlines()[0]
        line = exc.lineno if getattr(exc, "lineno", None) else None
        loc = f"{filename}:{line}" if line else filename
        raise ValueError(f"{loc}: malformed XML: {msg[:200]}") from None
    info = root.getroottree().docinfo
    if info.doctype or info.internalDTD is not None or info.system_url or info.public_id:
        line = _line_of(data, b"<!DOCTYPE")
        loc = f"{filename}:{line}" if line else filename
        raise ValueError(f"{loc}: a <!DOCTYPE> declaration (DTD, entities) is not supported; remove it "
                         "and write the values out")
    return root


def _kind_checked(p: Path, mode: int, size: int, what: str) -> None:
    """A regular file of at most :data:`MAX_FILE_BYTES`, else a one-line ``ValueError`` saying what it is."""
    if stat.S_ISDIR(mode):
        raise ValueError(f"{p}: is a folder, expected a {what} file")
    if not stat.S_ISREG(mode):
        raise ValueError(f"{p}: is not a regular file (a device, FIFO or socket), expected a {what} file")
    if size > MAX_FILE_BYTES:
        raise ValueError(f"{p}: larger than {MAX_FILE_BYTES // 2**20} MiB, the most a {what} file may have")


def _refused(p: Path, what: str, opening: OSError) -> ValueError:
    """Why ``p`` could not be opened: what it is (:func:`_kind_checked`), else the error of the opening."""
    try:
        st = p.stat()
    except OSError as exc:
        return ValueError(f"{p}: cannot read the {what} file ({exc.strerror or exc})")
    try:
        _kind_checked(p, st.st_mode, st.st_size, what)
    except ValueError as exc:
        return exc
    return ValueError(f"{p}: cannot read the {what} file ({opening.strerror or opening})")


def read_bytes(path: PathLike, what: str) -> tuple[bytes, str]:
    """The file's bytes and its name for messages; ``FileNotFoundError`` names the missing path.

    Only a regular file is read (a folder, device, FIFO or socket is a ``ValueError``; ``/dev/zero`` and a
    FIFO would read for ever or block), and at most :data:`MAX_FILE_BYTES` of it. Opened first (without
    blocking) and asked what it is: one stat and one read for a model file, the folder or device refused
    before anything is read."""
    p = Path(path)
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise FileNotFoundError(f"{p}: no such {what} file") from None
    except OSError as exc:
        raise _refused(p, what, exc) from None
    try:
        st = os.fstat(fd)
        _kind_checked(p, st.st_mode, st.st_size, what)
        # its size and one byte more (a buffer of the cap would cost more than the read), then the rest up
        # to the cap if it grew meanwhile
        parts: list[bytes] = []
        total = 0
        while total <= MAX_FILE_BYTES:
            want = (st.st_size + 1 if total <= st.st_size else MAX_FILE_BYTES + 1) - total
            chunk = os.read(fd, min(want, MAX_FILE_BYTES + 1 - total))
            if not chunk:
                break
            parts.append(chunk)
            total += len(chunk)
    except OSError as exc:
        raise ValueError(f"{p}: cannot read the {what} file ({exc.strerror or exc})") from None
    finally:
        os.close(fd)
    if total > MAX_FILE_BYTES:
        raise ValueError(f"{p}: larger than {MAX_FILE_BYTES // 2**20} MiB, the most a {what} file may have")
    return parts[0] if len(parts) == 1 else b"".join(parts), str(p)


__all__ = ["MAX_FILE_BYTES", "STORM_NS", "Where", "parse_xml", "read_bytes", "shown", "tag_name",
           "xml_payload"]
