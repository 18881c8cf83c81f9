"""A legend strip drawn onto a rendered still: what each colour and glyph means (STORM Table I).

The strip is drawn with matplotlib (Agg backend, imported when the first legend is drawn, so that
``import storm_sim`` stays light) along the bottom of the image, over the white backdrop: small icons of
the Table I primitives (a line with a curved arrow for zero pitch, with a pyramid arrowhead for infinite
pitch, with a translucent helix for finite pitch; red constraints, black freedoms) and of whatever else
the scene draws (joint planes, the ground link, cables coloured by tension, the instantaneous-axis trail).
:func:`legend_fraction` is the share of the image height it takes, which the camera keeps free.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

#: Kinds of legend entries, in the order they are drawn.
KINDS: tuple[str, ...] = ("wrench", "twist", "zero", "infinite", "finite", "plane", "ground", "cable",
                          "trail")
TABLE_I: tuple[str, ...] = ("wrench", "twist", "zero", "infinite", "finite")

_TEXT = {
    "wrench": "constraint (wrench)",
    "twist": "freedom (twist)",
    "zero": "zero pitch",
    "infinite": "infinite pitch",
    "finite": "finite pitch (translucent)",
    "plane": "plane of joints",
    "ground": "ground link",
    "cable": "cable: slack to taut",
    "trail": "instantaneous axis path (fixed centrode)",
}


@dataclass(frozen=True)
class LegendEntry:
    kind: str
    text: str


def legend_entries(kinds: Sequence[str] = TABLE_I, labels: dict[str, str] | None = None) -> list[LegendEntry]:
    """The entries for ``kinds`` (each one of :data:`KINDS`), with the default texts or ``labels``."""
    out = []
    for k in kinds:
        if k not in KINDS:
            raise ValueError(f"kinds: unknown legend entry {k!r} (known: {', '.join(KINDS)})")
        out.append(LegendEntry(k, (labels or {}).get(k, _TEXT[k])))
    return out


def legend_fraction(height: int, entries: Sequence[LegendEntry], width: int | None = None) -> float:
    """The share of an image ``height`` pixels high (``width`` wide) that the legend strip of ``entries``
    takes (:func:`legend_strip`)."""
    if not entries:
        return 0.0
    w = width if width is not None else int(round(height * 4 / 3))
    return _strip_height(entries, w, height) / height


def _row_height(height: int) -> float:
    return max(14.0, 0.036 * height)


def _per_row(entries: Sequence[LegendEntry], width: int, height: int) -> int:
    """Entries per row: cells as wide as the longest text (DejaVu Sans: ~0.6 em a character) and its icon."""
    row_h = _row_height(height)
    longest = max(len(e.text) for e in entries)
    return max(1, int(width // ((3.0 + 0.3 * longest) * row_h)))


def _strip_height(entries: Sequence[LegendEntry], width: int, height: int) -> int:
    rows = -(-len(entries) // _per_row(entries, width, height))
    return int(min(height, round(rows * _row_height(height) + 0.012 * height)))


def draw_legend(image: npt.NDArray[np.uint8], entries: Sequence[LegendEntry], panel: float = 0.0
                ) -> npt.NDArray[np.uint8]:
    """A copy of ``image (H, W, 3)`` with the legend of ``entries`` drawn along its bottom, on a white
    panel of opacity ``panel`` (0: the icons and text only, over the white backdrop of a scene)."""
    height, width = np.asarray(image).shape[:2]
    return composite(image, legend_strip(width, height, entries, panel))


def composite(image: npt.NDArray[np.uint8], strip: npt.NDArray[np.float64]) -> npt.NDArray[np.uint8]:
    """A copy of ``image (H, W, 3)`` with the RGBA ``strip (h, W, 4)`` (floats in [0, 1]) blended onto its
    bottom rows (each video frame reuses one strip)."""
    img = np.array(image, dtype=np.uint8)
    h = strip.shape[0]
    if h == 0:
        return img
    alpha = strip[:, :, 3:4]
    region = img[img.shape[0] - h:].astype(float)
    blended = alpha * 255.0 * strip[:, :, :3] + (1.0 - alpha) * region
    img[img.shape[0] - h:] = np.round(blended).astype(np.uint8)
    return img


def legend_strip(width: int, height: int, entries: Sequence[LegendEntry], panel: float = 0.0
                 ) -> npt.NDArray[np.float64]:
    """The legend of ``entries`` for an image ``width`` x ``height`` as RGBA ``(h, width, 4)`` in [0, 1], on
    a white panel of opacity ``panel``."""
    if not entries:
        return np.zeros((0, width, 4))
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # the Agg canvas: no GUI backend chosen
    from matplotlib.figure import Figure

    row_h = _row_height(height)
    per = _per_row(entries, width, height)
    strip = _strip_height(entries, width, height)
    dpi = 100.0
    fig = Figure(figsize=(width / dpi, strip / dpi), dpi=dpi)
    canvas = FigureCanvasAgg(fig)
    fig.patch.set_facecolor((1.0, 1.0, 1.0, float(panel)))
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.set_xlim(0, width)
    ax.set_ylim(0, strip)
    ax.axis("off")
    font = 0.5 * row_h * 72.0 / dpi  # points
    cell = width / per
    for i, entry in enumerate(entries):
        r, c = divmod(i, per)
        x0 = c * cell + 0.4 * row_h
        yc = strip - (r + 0.5) * row_h - 0.005 * height
        _icon(ax, entry.kind, x0, yc, row_h)
        ax.text(x0 + 2.3 * row_h, yc, entry.text, fontsize=font, va="center", ha="left", color="#222222")
    canvas.draw()  # type: ignore[no-untyped-call]
    rgba = np.asarray(canvas.buffer_rgba())  # type: ignore[no-untyped-call]
    out: npt.NDArray[np.float64] = rgba[-strip:, :width].astype(float) / 255.0
    if out.shape[:2] != (strip, width):  # rounding of the figure size: pad to the exact strip
        full = np.zeros((strip, width, 4))
        full[:out.shape[0], :out.shape[1]] = out
        out = full
    return out


_RED, _DARK, _GREY = "#db0f0f", "#1a1a1a", "#8c8c9e"


def _icon(ax: object, kind: str, x0: float, yc: float, h: float) -> None:
    """Draw the icon of ``kind`` in the box ``x0 .. x0 + 2 h`` around the height ``yc``."""
    from matplotlib.patches import Polygon, Rectangle

    plot = ax.plot  # type: ignore[attr-defined]
    add = ax.add_patch  # type: ignore[attr-defined]
    x1, w = x0 + 2.0 * h, 0.09 * h
    if kind in ("wrench", "twist"):
        plot([x0, x1], [yc, yc], color=_RED if kind == "wrench" else _DARK, lw=w * 1.2, solid_capstyle="butt")
    elif kind == "zero":
        plot([x0, x1], [yc, yc], color=_DARK, lw=w)
        t = np.linspace(0.15 * np.pi, 1.75 * np.pi, 30)
        xs, ys = x0 + 1.2 * h + 0.12 * h * np.sin(t), yc + 0.32 * h * np.cos(t)
        plot(xs, ys, color=_DARK, lw=0.8 * w)
        add(Polygon([[xs[-1] - 0.12 * h, ys[-1] + 0.12 * h], [xs[-1] + 0.12 * h, ys[-1] + 0.12 * h],
                     [xs[-1] + 0.02 * h, ys[-1] - 0.12 * h]], closed=True, color=_DARK))
    elif kind == "infinite":
        plot([x0, x1 - 0.45 * h], [yc, yc], color=_DARK, lw=w)
        add(Polygon([[x1 - 0.5 * h, yc - 0.22 * h], [x1 - 0.5 * h, yc + 0.22 * h], [x1, yc]], closed=True,
                    color=_DARK))
    elif kind == "finite":
        plot([x0, x1], [yc, yc], color=_DARK, lw=w, alpha=0.45)
        t = np.linspace(0.0, 5.0 * np.pi, 80)
        plot(x0 + 0.45 * h + 0.09 * h * t / np.pi + 0.05 * h * np.sin(t), yc + 0.3 * h * np.cos(t),
             color=_DARK, lw=0.8 * w, alpha=0.45)
    elif kind == "plane":
        add(Rectangle((x0 + 0.3 * h, yc - 0.35 * h), 1.4 * h, 0.7 * h, color=_GREY, alpha=0.35))
    elif kind == "ground":
        plot([x0, x1], [yc, yc], color="#555555", lw=2.2 * w, solid_capstyle="round")
    elif kind == "cable":
        for k in range(8):
            a = k / 7.0
            plot([x0 + k * h / 4, x0 + (k + 1) * h / 4], [yc, yc], lw=w * 1.2,
                 color=(0.10 + 0.85 * a, 0.30 - 0.2 * a, 0.95 - 0.9 * a))
    elif kind == "trail":
        t = np.linspace(0.0, 1.0, 20)
        plot(x0 + 2.0 * h * t, yc + 0.25 * h * np.sin(3.0 * t), color="#404040", lw=0.7 * w, alpha=0.8)


__all__ = ["KINDS", "LegendEntry", "TABLE_I", "composite", "draw_legend", "legend_entries", "legend_fraction",
           "legend_strip"]
