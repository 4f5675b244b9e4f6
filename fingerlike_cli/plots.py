"""Matplotlib figures: workspace heatmaps (`design`) and the trajectory figures (`trajectory`).

Every figure is built in memory first and written atomically, as PNG and SVG,
with fixed metadata so that the same data give the same files.  Matplotlib is
imported lazily, with the non-interactive Agg back end (no screen needed).
"""

from __future__ import annotations

from pathlib import Path

from .printing import unicode_name

FORMATS = ("png", "svg")

# metric -> (title, how the other axes are folded into a 2-D panel, colour map)
WORKSPACE_PANELS = {
    "S_norm": ("‖S(θ)‖₂: torque with every input at zero (N·m)", "max", "viridis"),
    "G_norm": ("‖G(θ)‖₂: largest torque per unit input (m)", "max", "viridis"),
    "condition": ("condition number σmax/σmin of G(θ)", "max", "magma_r"),
    "margin": ("tendon controllability margin (grey: not tendon controllable)", "min",
               "cividis"),
}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams["svg.hashsalt"] = "fingerlike"  # stable ids in the SVG
    import matplotlib.pyplot as pyplot

    return pyplot


def save_figure(figure, stem: Path, formats=FORMATS) -> list[Path]:
    """Write ``figure`` as ``stem.png`` and ``stem.svg`` (atomically); the paths written."""
    from .files import write_atomic

    written = []
    for kind in formats:
        path = stem.with_suffix("." + kind)
        metadata = {"Date": None} if kind == "svg" else {"Software": None}
        write_atomic(path, lambda tmp, kind=kind: figure.savefig(
            tmp, format=kind, metadata=metadata, dpi=120))
        written.append(path)
    return written


def _folded(values, keep: tuple, how: str):
    """The worst case over every axis not in ``keep`` (max, or min for margins)."""
    import numpy

    others = tuple(k for k in range(values.ndim) if k not in keep)
    if not others:
        return values
    fold = numpy.nanmax if how == "max" else numpy.nanmin
    return fold(values, axis=others)


def workspace_figure(metrics, metric: str):
    """One metric over the workspace: a heatmap per pair of configuration variables.

    With more than two variables each panel shows the worst case over the others
    (largest norm or condition number, smallest margin), so a good-looking panel
    is good for every value of the hidden variables.
    """
    import itertools

    import numpy

    pyplot = _pyplot()
    title, how, colours = WORKSPACE_PANELS[metric]
    values = numpy.asarray(getattr(metrics, metric), dtype=float)
    names = [unicode_name(n) for n in metrics.configuration]
    if len(names) == 1:
        figure, axis = pyplot.subplots(figsize=(5.5, 3.6), layout="constrained")
        axis.plot(metrics.axes[0], values, marker=".")
        axis.set_xlabel(names[0])
        axis.set_ylabel(metric)
        axis.set_title(title, fontsize=10)
        return figure
    pairs = list(itertools.combinations(range(len(names)), 2))
    columns = min(3, len(pairs))
    rows = -(-len(pairs) // columns)
    figure, axes = pyplot.subplots(rows, columns, figsize=(4.2 * columns, 3.6 * rows),
                                   layout="constrained", squeeze=False)
    finite = values[numpy.isfinite(values)]
    limits = (finite.min(), finite.max()) if finite.size else (0, 1)
    colour_map = pyplot.get_cmap(colours).with_extremes(bad="lightgrey")
    for axis, (i, j) in zip(axes.flat, pairs):
        panel = _folded(values, (i, j), how)  # axes (i, j) in that order
        if metric == "margin":  # where controllability is lost the cell is grey
            panel = numpy.ma.masked_where(~(panel > 0), panel)
        image = axis.pcolormesh(metrics.axes[j], metrics.axes[i], panel, shading="nearest",
                                cmap=colour_map, vmin=limits[0], vmax=limits[1])
        axis.set_xlabel(names[j])
        axis.set_ylabel(names[i])
        hidden = [names[k] for k in range(len(names)) if k not in (i, j)]
        if hidden:
            axis.set_title(f"{how} over {', '.join(hidden)}", fontsize=9)
    for axis in list(axes.flat)[len(pairs):]:
        axis.set_visible(False)
    figure.colorbar(image, ax=axes, shrink=0.9)
    figure.suptitle(title, fontsize=11)
    return figure


def workspace_figures(metrics, directory: Path) -> list[Path]:
    """Every workspace metric as ``workspace_<metric>.png`` and ``.svg`` in ``directory``."""
    written = []
    for metric in WORKSPACE_PANELS:
        figure = workspace_figure(metrics, metric)
        written += save_figure(figure, Path(directory) / f"workspace_{metric}")
        _pyplot().close(figure)
    return written
