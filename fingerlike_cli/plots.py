"""Matplotlib figures: workspace heatmaps (`design`) and the trajectory figures (`trajectory`).

Every figure is drawn in memory, as PNG and SVG bytes with fixed metadata (the
same data give the same files); the commands write them all at once with
:func:`files.write_all`, so a failure leaves no mix of new and old files.  Matplotlib is
imported lazily, with the non-interactive Agg back end (no screen needed).
"""

from __future__ import annotations

import warnings
from pathlib import Path

from .printing import subscript, unicode_name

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


def rendered(figure, stem: Path, formats=FORMATS) -> dict:
    """``{stem.png: bytes, stem.svg: bytes}``: the figure drawn, nothing written yet."""
    import io

    files = {}
    for kind in formats:
        metadata = {"Date": None} if kind == "svg" else {"Software": None}
        buffer = io.BytesIO()
        figure.savefig(buffer, format=kind, metadata=metadata, dpi=120)
        files[Path(stem).with_suffix("." + kind)] = buffer.getvalue()
    _pyplot().close(figure)
    return files


def _folded(values, keep: tuple, how: str):
    """The worst case over every axis not in ``keep`` (max, or min for margins)."""
    import numpy

    others = tuple(k for k in range(values.ndim) if k not in keep)
    if not others:
        return values
    fold = numpy.nanmax if how == "max" else numpy.nanmin
    with warnings.catch_warnings():  # a cell all NaN (no cables: no margin) stays NaN
        warnings.simplefilter("ignore", RuntimeWarning)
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


def workspace_figures(metrics, directory: Path) -> dict:
    """Every workspace metric as ``workspace_<metric>.png`` and ``.svg``: {path: bytes}."""
    files = {}
    for metric in WORKSPACE_PANELS:
        files.update(rendered(workspace_figure(metrics, metric),
                              Path(directory) / f"workspace_{metric}"))
    return files


# -- the trajectory figures (the memo's figures 7-9) ---------------------------------

def configurations_figure(points, time, angles=None, every: float = 0.1):
    """Figure 7: the chain drawn every ``every`` seconds, flexing then extending.

    ``points`` (N, n+1, 2) are the joint positions in metres (:func:`mechanics.joint_positions`).
    The left panel runs up to the sample farthest from the start (by ``angles``, (N, n);
    the middle of the time when not given), the right one from there; a motion longer
    than 1.5 s is drawn at ten even steps instead, so the panels stay readable.
    """
    import numpy

    pyplot = _pyplot()
    duration = time[-1] - time[0]
    if duration > 1.5:
        every = duration / 10
    turn = int(numpy.argmax(numpy.linalg.norm(angles - angles[0], axis=1))) \
        if angles is not None else int(numpy.argmin(numpy.abs(time - time[0] - duration / 2)))
    half = time[turn]
    shown = sorted({int(numpy.argmin(numpy.abs(time - t)))
                    for t in numpy.arange(time[0], time[-1] + every / 2, every)} | {turn})
    figure, axes = pyplot.subplots(1, 2, figsize=(9, 4.2), layout="constrained",
                                   sharex=True, sharey=True)
    colours = pyplot.get_cmap("viridis")
    for axis, (label, keep) in zip(axes, (("flexing", lambda t: t <= half + 1e-9),
                                          ("extending", lambda t: t >= half - 1e-9))):
        for k in shown:
            if not keep(time[k]):
                continue
            xy = points[k] * 1000
            shade = colours((time[k] - time[0]) / max(time[-1] - time[0], 1e-12))
            axis.plot(xy[:, 0], xy[:, 1], "-o", color=shade, markersize=3, linewidth=1.6,
                      label=f"{time[k]:.2f} s")
        axis.set_title(f"{label}: every {every:.3g} s", fontsize=10)
        axis.set_xlabel("x (mm)")
        axis.set_aspect("equal")
        axis.grid(alpha=0.3)
        axis.legend(fontsize=7, loc="lower left")
    axes[0].set_ylabel("y (mm)")
    figure.suptitle("configurations along the trajectory (the memo's figure 7)", fontsize=11)
    return figure


def angles_torques_figure(motion, configuration):
    """Figure 8: joint angles (degrees) and the torques inverse dynamics asks for (N·mm)."""
    import numpy

    pyplot = _pyplot()
    trajectory = motion.trajectory
    figure, (top, bottom) = pyplot.subplots(2, 1, figsize=(7, 6), layout="constrained",
                                            sharex=True)
    for k, name in enumerate(configuration):
        column = trajectory.names.index(name)
        top.plot(trajectory.time, numpy.degrees(trajectory.angles[:, column]),
                 label=unicode_name(name))
        bottom.plot(trajectory.time, 1000 * motion.torque[:, k], label=f"τ{subscript(k + 1)}")
    top.set_ylabel("joint angle (degrees)")
    bottom.set_ylabel("joint torque (N·mm)")
    bottom.set_xlabel("time (s)")
    for axis in (top, bottom):
        axis.grid(alpha=0.3)
        axis.legend(fontsize=8)
    figure.suptitle("angles and inverse-dynamics torques (the memo's figure 8)", fontsize=11)
    return figure


def forces_figure(motion):
    """Figure 9: the minimum-norm inputs (some push) and the smallest taut-cable inputs."""
    pyplot = _pyplot()
    time = motion.trajectory.time
    figure, (top, bottom) = pyplot.subplots(2, 1, figsize=(7, 6), layout="constrained",
                                            sharex=True)
    for j, name in enumerate(motion.inputs):
        top.plot(time, motion.min_norm[:, j], label=unicode_name(name))
        bottom.plot(time, motion.nonnegative[:, j], label=unicode_name(name))
    top.axhline(0, color="black", linewidth=0.6)
    top.set_title("minimum norm u⁺ = G⁺(τ − S) (equation 8)", fontsize=10)
    bottom.set_title("smallest inputs with every cable taut", fontsize=10)
    for axis in (top, bottom):
        axis.set_ylabel("input (N)")
        axis.grid(alpha=0.3)
        if motion.inputs:
            axis.legend(fontsize=8, ncol=min(5, len(motion.inputs)))
        else:
            axis.text(0.5, 0.5, "the network has no inputs", transform=axis.transAxes,
                      ha="center", va="center")
    bottom.set_xlabel("time (s)")
    figure.suptitle("input forces along the trajectory (the memo's figure 9)", fontsize=11)
    return figure


def sensitivity_figure(motion):
    """How much the taut-cable forces grow when every angle is off by ±δ."""
    import numpy

    pyplot = _pyplot()
    figure, axis = pyplot.subplots(figsize=(7, 3.4), layout="constrained")
    ratio = numpy.where(numpy.isfinite(motion.sensitivity), motion.sensitivity, numpy.nan)
    axis.semilogy(motion.trajectory.time, ratio)
    axis.axhline(1, color="black", linewidth=0.6)
    axis.set_xlabel("time (s)")
    axis.set_ylabel("force ratio")
    axis.set_title(f"‖u(θ·(1 ± {motion.perturbation:g}))‖ / ‖u(θ)‖, the larger of the two",
                   fontsize=10)
    axis.grid(alpha=0.3, which="both")
    return figure


def trajectory_figures(motion, configuration, points, directory: Path) -> dict:
    """Figures 7, 8 and 9 and the sensitivity, as PNG and SVG: {path: bytes}."""
    makers = {
        "figure7_configurations": lambda: configurations_figure(
            points, motion.trajectory.time, motion.trajectory.angles),
        "figure8_angles_torques": lambda: angles_torques_figure(motion, configuration),
        "figure9_forces": lambda: forces_figure(motion),
        "sensitivity": lambda: sensitivity_figure(motion),
    }
    files = {}
    for stem, make in makers.items():
        files.update(rendered(make(), Path(directory) / stem))
    return files
