"""Writing many ``mjvGeom`` shapes into an ``mjvScene`` at once (the overlays' hot path).

The per-geom route, ``mujoco.mjv_initGeom`` plus a handful of attribute writes through the Python
bindings, costs a few microseconds per geom: a third of a millisecond per frame for 60 shapes.
Here the scene's ``geoms`` buffer (a C array of ``mjvGeom``) is viewed as one ``(maxgeom, stride)``
byte array and the shapes are written with a few NumPy assignments: a template (a geom as
``mjv_initGeom`` leaves it, with the overlays' fixed settings) copied onto the bytes that
``mjv_initGeom`` and those settings write, then the per-shape fields.

Nothing about the struct layout is assumed: the stride, the offsets of ``size``/``pos``/``mat``/
``rgba`` (from the addresses of their NumPy views), the offsets of the scalar fields (by writing
values through the bindings and finding the bytes that changed) and which bytes
``mjv_initGeom`` writes are all measured once, on a small probe scene of this MuJoCo build. If any
check fails (geoms not contiguous, fields overlapping, an unexpected dtype), :func:`geom_writer`
returns ``None`` and the caller keeps the per-geom route. tests/test_render.py checks that both
routes leave identical bytes.
"""

from __future__ import annotations

from storm_sim.render._gl import select_backend

select_backend()  # MUJOCO_GL must be set before the first `import mujoco`.

import ctypes  # noqa: E402
import functools  # noqa: E402
import weakref  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from typing import Any  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import numpy.typing as npt  # noqa: E402

_ARRAYS = {"size": 3, "pos": 3, "mat": 9, "rgba": 4}
# Scalar fields the writer sets per shape or from the style, with the byte width the bindings use.
_INT_FIELDS = ("type", "segid", "category")
_BYTE_FIELDS = ("castshadow", "transparent")
_FLOAT_FIELDS = ("emission", "specular")
_STRUCT_FIELDS = ("type", "dataid", "objtype", "objid", "category", "matid", "texcoord", "segid",
                  "emission", "specular", "shininess", "reflectance", "transparent", "castshadow")


def _address(arr: npt.NDArray[Any]) -> int:
    return int(arr.__array_interface__["data"][0])


def _bytes_at(address: int, count: int) -> npt.NDArray[np.uint8]:
    """A writable uint8 view of ``count`` bytes of C memory at ``address`` (no copy)."""
    memory = memoryview((ctypes.c_ubyte * count).from_address(address)).cast("B")
    return np.frombuffer(memory, dtype=np.uint8)


@dataclass(frozen=True)
class GeomLayout:
    """Where the fields of one ``mjvGeom`` are, in bytes from its start (``stride`` bytes apart).

    ``head``: offset of ``size`` from the struct start; ``offsets``: field name -> byte offset;
    ``init_mask (stride,)``: the bytes ``mjv_initGeom`` (and the writer's own fields) write.
    """

    stride: int
    head: int
    offsets: dict[str, int]
    init_mask: npt.NDArray[np.bool_]


def _probe_layout() -> GeomLayout | None:
    model = mujoco.MjModel.from_xml_string("<mujoco/>")
    scene = mujoco.MjvScene(model, maxgeom=4)
    g = scene.geoms
    stride = _address(g[1].size) - _address(g[0].size)
    if stride <= 0 or _address(g[3].size) - _address(g[0].size) != 3 * stride:
        return None
    for name, width in _ARRAYS.items():
        arr = getattr(g[1], name)
        if arr.dtype != np.float32 or arr.size != width or not arr.flags.c_contiguous:
            return None
    # A window from the start of geom 0's `size` to the end of geom 2's: all of geom 1 is inside.
    base = _address(g[0].size)
    window = _bytes_at(base, 3 * stride)
    here = _address(g[1].size) - base  # geom 1's `size`, in the window

    def changed(name: str, a: object, b: object) -> npt.NDArray[np.intp]:
        setattr(g[1], name, a)
        before = window.copy()
        setattr(g[1], name, b)
        return np.flatnonzero(before != window)

    offsets: dict[str, int] = {}
    for name in _STRUCT_FIELDS:
        if name in _FLOAT_FIELDS or name in ("shininess", "reflectance"):
            where, width = changed(name, 1.5, -2.75), 4  # differ in the sign and exponent bytes
            start = int(where.min()) if where.size else -1
            start -= start % 4 if start >= 0 else 0
        elif name in _BYTE_FIELDS:
            where, width = changed(name, 0x55, 0xAA), 1
            start = int(where.min()) if where.size else -1
        else:
            where, width = changed(name, 0x11223344, -0x11223345), 4
            start = int(where.min()) if where.size else -1
        if where.size == 0 or int(where.max()) - start >= width:
            return None
        offsets[name] = start - here
    for name in _ARRAYS:
        offsets[name] = _address(getattr(g[1], name)) - base - here
    # The struct starts at its first member; `type` must be it (C: no padding before the first).
    head = -offsets["type"]
    if head < 0 or min(offsets.values()) != -head:
        return None
    offsets = {k: v + head for k, v in offsets.items()}  # from the struct start
    spans = sorted((v, v + 4 * _ARRAYS.get(k, 1) if k not in _BYTE_FIELDS else v + 1)
                   for k, v in offsets.items())
    if spans[-1][1] > stride or any(a[1] > b[0] for a, b in zip(spans, spans[1:], strict=False)):
        return None
    if any(offsets[k] % 4 for k in (*_ARRAYS, *_INT_FIELDS, *_FLOAT_FIELDS)):
        return None
    # Which bytes mjv_initGeom writes: fill geom 1 with two patterns, init, compare.
    start1 = here - head
    masks = []
    for fill in (0x5A, 0xA5):
        window[start1:start1 + stride] = fill
        mujoco.mjv_initGeom(g[1], int(mujoco.mjtGeom.mjGEOM_LINE), np.ones(3), np.ones(3), np.eye(3).ravel(),
                            np.ones(4, np.float32))
        masks.append(window[start1:start1 + stride] != fill)
    mask = masks[0] | masks[1]
    for name in (*_INT_FIELDS, *_FLOAT_FIELDS):
        mask[offsets[name]:offsets[name] + 4] = True
    for name in _BYTE_FIELDS:
        mask[offsets[name]] = True
    return GeomLayout(stride, head, offsets, mask)


@functools.cache
def geom_layout() -> GeomLayout | None:
    """The measured ``mjvGeom`` layout of this MuJoCo build, or ``None`` if it cannot be trusted."""
    try:
        return _probe_layout()
    except (AttributeError, TypeError, ValueError):
        return None


class GeomWriter:
    """Bulk writes into the geoms of scenes with a given :class:`GeomLayout`.

    :meth:`write` leaves each written geom exactly as ``mjv_initGeom(g, type, size, pos, mat, rgba)``
    followed by ``category``, ``castshadow``, ``emission``, ``specular``, ``transparent`` and
    ``segid`` writes would.
    """

    def __init__(self, layout: GeomLayout) -> None:
        self.layout = layout
        self._views: dict[tuple[int, int], npt.NDArray[np.uint8]] = {}
        self._templates: dict[tuple[int, int, float, float], npt.NDArray[np.uint8]] = {}
        # Per template: the bytes to keep and the template's bytes, as 64-bit words (see write).
        self._words: dict[tuple[int, int, float, float],
                          tuple[npt.NDArray[np.uint64], npt.NDArray[np.uint64]]] = {}
        # The last scene written to (a weak reference: its geom buffer is fixed for its lifetime).
        self._last: tuple[weakref.ref[Any], npt.NDArray[np.uint8] | None] | None = None

    def _view(self, scene: Any) -> npt.NDArray[np.uint8] | None:
        last = self._last
        if last is not None and last[0]() is scene:
            return last[1]
        view = self._measure_view(scene)
        try:
            self._last = (weakref.ref(scene), view)
        except TypeError:  # not weakly referenceable: measure every time
            self._last = None
        return view

    def _measure_view(self, scene: Any) -> npt.NDArray[np.uint8] | None:
        lay = self.layout
        geoms = scene.geoms
        count = len(geoms)
        if count == 0:
            return None
        first = _address(geoms[0].size)
        key = (first, count)
        view = self._views.get(key)
        if view is None:
            if _address(geoms[count - 1].size) - first != (count - 1) * lay.stride:
                return None
            view = _bytes_at(first - lay.head, count * lay.stride).reshape(count, lay.stride)
            if len(self._views) > 16:
                self._views.clear()
            self._views[key] = view
        return view

    def _template(self, category: int, castshadow: int, emission: float, specular: float
                  ) -> npt.NDArray[np.uint8]:
        key = (category, castshadow, emission, specular)
        out = self._templates.get(key)
        if out is None:
            lay = self.layout
            model = mujoco.MjModel.from_xml_string("<mujoco/>")
            scene = mujoco.MjvScene(model, maxgeom=1)
            g = scene.geoms[0]
            mujoco.mjv_initGeom(g, int(mujoco.mjtGeom.mjGEOM_LINE), np.ones(3), np.zeros(3),
                                np.eye(3).ravel(), np.ones(4, np.float32))
            g.category, g.castshadow, g.emission, g.specular = category, castshadow, emission, specular
            out = _bytes_at(_address(g.size) - lay.head, lay.stride).copy()
            out.setflags(write=False)
            self._templates[key] = out
        return out

    def write(
        self, scene: Any, start: int, types: npt.NDArray[np.int32], sizes: npt.NDArray[np.float64],
        positions: npt.NDArray[np.float64], mats: npt.NDArray[np.float64], rgba: npt.NDArray[np.float32],
        transparent: npt.NDArray[np.bool_], *, category: int, castshadow: int, emission: float,
        specular: float,
    ) -> bool:
        """Write ``n = len(types)`` geoms at ``scene.geoms[start:start + n]`` (``segid`` = index);
        ``False`` (nothing written) if the scene's buffer is not laid out as expected."""
        view = self._view(scene)
        n = int(types.shape[0])
        if view is None or start < 0 or start + n > view.shape[0]:
            return False
        if n == 0:
            return True
        off = self.layout.offsets
        rows = view[start:start + n]
        key = (category, castshadow, emission, specular)
        words = self._words.get(key)
        if words is None:
            template = self._template(category, castshadow, emission, specular)
            if self.layout.stride % 8 == 0:  # the masked copy as two passes over 64-bit words
                mask = self.layout.init_mask.view(np.uint8) * np.uint8(0xFF)
                words = ((~mask).view(np.uint64).copy(), (template & mask).view(np.uint64).copy())
            else:
                words = (np.zeros(0, np.uint64), np.zeros(0, np.uint64))
            self._words[key] = words
        rows64 = rows.view(np.uint64) if words[0].size else None
        if rows64 is not None and rows64.flags.aligned:
            np.bitwise_and(rows64, words[0], out=rows64)
            np.bitwise_or(rows64, words[1], out=rows64)
        else:
            np.copyto(rows, self._template(category, castshadow, emission, specular),
                      where=self.layout.init_mask)
        f32, i32 = rows.view(np.float32), rows.view(np.int32)
        i32[:, off["type"] // 4] = types
        for name, value in (("size", sizes), ("pos", positions), ("mat", mats), ("rgba", rgba)):
            o = off[name] // 4
            f32[:, o:o + _ARRAYS[name]] = value
        rows[:, off["transparent"]] = transparent
        i32[:, off["segid"] // 4] = np.arange(start, start + n, dtype=np.int32)
        return True


@functools.cache
def geom_writer() -> GeomWriter | None:
    """The bulk writer for this MuJoCo build, or ``None`` (use ``mjv_initGeom`` per geom)."""
    layout = geom_layout()
    return None if layout is None else GeomWriter(layout)
