"""What ``storm sweep`` writes besides the table: matplotlib plots over the first two swept variables (the
DOF / motion-type map with the singularity loci, the transmission-index map, the margin histograms) and
an HTML page in the demo's style."""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

import numpy as np

from storm_core.sweep import SweepResult

#: Figure size (inches) and resolution of the plots: 7.6 x 4.8 in at 100 dpi, 760 x 480 pixels (the
#: legend beside the axes).
FIG_SIZE, FIG_DPI = (7.6, 4.8), 100


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _axes_values(result: SweepResult) -> tuple[str, np.ndarray, str, np.ndarray]:
    """The plotted x and y: the first two swept variables (one variable: y is the local index)."""
    names = [v.name for v in result.variables]
    x = result[names[0]]
    if len(names) > 1:
        return names[0], x, names[1], result[names[1]]
    return names[0], x, "local transmission index", result["local_index"]


def _marker_size(x: np.ndarray, y: np.ndarray) -> float:
    """Marker area (points²) so that a grid's squares about fill the axes (400 x 330 points)."""
    nx, ny = max(len(np.unique(x)), 1), max(len(np.unique(y[np.isfinite(y)])), 1)
    if nx * ny > 4 * len(x):  # random samples: no grid to fill
        return float(np.clip(20000.0 / max(len(x), 1), 2.0, 60.0))
    return float(np.clip(min(400.0 / nx, 330.0 / ny) ** 2 * 0.8, 2.0, 900.0))


def _on_grid(x: np.ndarray, y: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """``(xs, ys, V (len(ys), len(xs)))`` when the samples are a full grid over x and y (one sample per
    cell), else None (random samples, or more swept variables than the two plotted)."""
    xs, ix = np.unique(x, return_inverse=True)
    ys, iy = np.unique(y, return_inverse=True)
    if xs.size * ys.size != x.size or xs.size < 2 or ys.size < 2 or not np.isfinite(y).all():
        return None
    out = np.full((ys.size, xs.size), np.nan)
    out[iy.reshape(-1), ix.reshape(-1)] = v
    return xs, ys, out


def _motion_map(result: SweepResult, path: Path) -> None:
    plt = _pyplot()
    xn, x, yn, y = _axes_values(result)
    ok = result["assembled"]
    fig, ax = plt.subplots(figsize=FIG_SIZE)
    motions = sorted({str(m) for m in result["motion_type"][ok]})
    colours = plt.get_cmap("tab10")
    size = _marker_size(x, y)
    code = np.full(len(result), -1.0)
    for k, m in enumerate(motions):
        code[ok & (result["motion_type"] == m)] = k
    grid = _on_grid(x, y, code)
    if grid is not None:  # cells: one colour per motion type, light grey where it does not assemble
        from matplotlib.colors import ListedColormap

        cmap = ListedColormap(["0.85"] + [colours(k % 10) for k in range(len(motions))])
        ax.pcolormesh(grid[0], grid[1], grid[2], shading="nearest", cmap=cmap, vmin=-1.5,
                      vmax=len(motions) - 0.5)
        size = min(size, 40.0)
    for k, m in enumerate(motions):
        sel = ok & (result["motion_type"] == m)
        dof = int(result["dof"][sel][0])
        ax.scatter(x[sel], y[sel], s=0 if grid is not None else size, color=colours(k % 10), marker="s",
                   label=f"{m} (DOF {dof})")
    if (~ok).any():
        ax.scatter(x[~ok], y[~ok], s=0 if grid is not None else size, color="0.6", marker="x",
                   label="does not assemble")
    for flag, colour, label in (("constraint_singular", "red", "constraint singular"),
                                ("actuation_singular", "blue", "actuation singular")):
        sel = result[flag]
        if sel.any():
            ax.scatter(x[sel], y[sel], s=size * 0.15, color=colour, marker="o", label=label)
    ax.set_xlabel(xn)
    ax.set_ylabel(yn)
    ax.set_title(f"{result.model}: motion type and singularity loci")
    legend = ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    for handle in legend.legend_handles:
        handle.set_sizes([40.0])
    fig.tight_layout()
    fig.savefig(path, dpi=FIG_DPI)
    plt.close(fig)


def _index_map(result: SweepResult, path: Path) -> bool:
    lti = result["local_index"]
    if not np.isfinite(lti).any():
        return False
    plt = _pyplot()
    xn, x, yn, y = _axes_values(result)
    fig, ax = plt.subplots(figsize=FIG_SIZE)
    sel = np.isfinite(lti)
    grid = _on_grid(x, y, lti)
    if grid is not None:
        pts = ax.pcolormesh(grid[0], grid[1], grid[2], shading="nearest", cmap="viridis", vmin=0.0, vmax=1.0)
    else:
        pts = ax.scatter(x[sel], y[sel], c=lti[sel], s=_marker_size(x, y), marker="s", cmap="viridis",
                         vmin=0.0, vmax=1.0)
    fig.colorbar(pts, ax=ax, label="local transmission index (Wang, Liu et al. 2010)")
    ax.set_xlabel(xn)
    ax.set_ylabel(yn)
    ax.set_title(f"{result.model}: local transmission index")
    fig.tight_layout()
    fig.savefig(path, dpi=FIG_DPI)
    plt.close(fig)
    return True


def _margins(result: SweepResult, path: Path) -> None:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=FIG_SIZE)
    for name, colour in (("smallest_kept", "tab:green"), ("largest_dropped", "tab:red")):
        v = result[name][result["assembled"]]
        v = v[np.isfinite(v) & (v > 0)]
        if v.size:
            ax.hist(np.log10(v), bins=50, color=colour, alpha=0.6, label=name.replace("_", " "))
    ax.set_xlabel("log10 of the singular value (relative)")
    ax.set_ylabel("samples")
    ax.set_title(f"{result.model}: margins of the platform constraint order")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=FIG_DPI)
    plt.close(fig)


def write_plots(result: SweepResult, folder: Path) -> list[tuple[str, str]]:
    """Write the plots into ``folder``; ``[(file name, caption)]``."""
    out = [("motion-map.png", "DOF / motion type over the first two swept variables, with the constraint "
                              "singular (red) and actuation singular (blue) samples")]
    _motion_map(result, folder / out[0][0])
    if _index_map(result, folder / "transmission-map.png"):
        out.append(("transmission-map.png", "local transmission index: min over the legs of the input and "
                                            "output indices (1 best, 0 singular)"))
    _margins(result, folder / "margins.png")
    out.append(("margins.png", "histograms of the smallest kept and largest dropped singular values of the "
                               "platform constraint decision"))
    return out


def write_page(result: SweepResult, folder: Path, plots: list[tuple[str, str]], files: list[str],
               validation: list[tuple[int, str, str]], seconds: float) -> Path:
    """``folder/index.html``: the summary, the plots, the files and the validated samples."""
    from storm_sim.app._demo_page import _CSS

    e = html.escape
    rows = "".join(f"<tr><td>{i}</td><td>{e(why)}</td><td>{e(verdict)}</td></tr>"
                   for i, why, verdict in validation)
    figures = "".join(f'<figure class="plot"><img src="{e(f)}" alt="{e(f)}"><figcaption>{e(c)}</figcaption>'
                      f"</figure>" for f, c in plots)
    links = " ".join(f'<a href="{e(f)}">{e(f)}</a>' for f in files)
    page = (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>sweep of {e(result.model)}</title>"
            f"<style>{_CSS}</style></head><body><h1>Sweep of {e(result.model)}</h1>"
            f"<pre>{e(result.summary())}</pre><p>{len(result)} samples in {seconds:.1f} s. Files: {links}</p>"
            f"{figures}")
    if validation:
        page += ("<h2>Samples checked by simulation</h2><table><tr><th>sample</th><th>why</th>"
                 f"<th>verdict</th></tr>{rows}</table>")
    page += "</body></html>\n"
    p = folder / "index.html"
    p.write_text(page, encoding="utf-8")
    return p


__all__ = ["FIG_DPI", "FIG_SIZE", "write_page", "write_plots"]
