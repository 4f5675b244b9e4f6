"""The `fingerlike` command line: parse arguments, call the library, print, exit.

Exit codes: 0 success; 1 the network is invalid, ill-posed or fails a check;
2 the command line is wrong; 3 an internal error (a bug).  Errors go to stderr
as ``path:line:col: error: message``.  Nothing here imports SymPy at start-up,
so ``fingerlike --help`` is quick.
"""

from __future__ import annotations

import functools
import json
import sys
from pathlib import Path

import click

from . import __version__
from .trajectory import DEFAULT_DURATION, DEFAULT_SAMPLES


def _report_errors(command):
    """Turn the library's errors into exit codes and located messages, never tracebacks."""

    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        from .errors import FingerlikeError

        try:
            return command(*args, **kwargs)
        except FingerlikeError as exc:
            for diagnostic in exc.diagnostics:
                click.echo(diagnostic.format(), err=True)
                if diagnostic.code == "no-value":  # the library's "when calling" is --at here
                    click.echo("    note: on the command line, values are given with "
                               "--at NAME=VALUE,...", err=True)
            sys.exit(1)
        except (click.exceptions.ClickException, click.exceptions.Exit, click.exceptions.Abort):
            raise
        except KeyboardInterrupt:
            click.echo("interrupted", err=True)
            sys.exit(130)
        except Exception as exc:  # a bug: say so, with what a report needs
            import traceback

            click.echo(f"internal error (a bug in fingerlike {__version__}, please report it): "
                       f"{type(exc).__name__}: {exc}", err=True)
            click.echo("".join(traceback.format_exception(exc)[-3:]), err=True)
            sys.exit(3)

    return wrapper


def _resolve(argument: str) -> str:
    from .resources import find_network

    path, bundled = find_network(argument)
    if bundled:
        click.echo(f"fingerlike: using the bundled network {path}", err=True)
    return path


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="fingerlike")
def main():
    """Joint torques τ = G(θ)u + S(θ) of tendon- and cable-driven mechanisms.

    NETWORK is a network file (YAML, see the README) or the name of a bundled
    network (`fingerlike examples` lists them).
    """


@main.command()
@click.argument("network")
@click.option("--format", "output_format", type=click.Choice(["text", "latex", "json"]),
              default="text", show_default=True, help="How to print G and S.")
@click.option("--at", "at", metavar="NAME=VALUE,...",
              help="Evaluate numerically; values missing here come from the file's parameters.")
@_report_errors
def solve(network, output_format, at):
    """Solve the tableau of NETWORK and print G(θ) and S(θ)."""
    from .errors import IllPosedError
    from .expectations import compare_expectation
    from .model import load_network
    from .numeric import AssignmentError, evaluate, parse_assignments
    from .render import solve_json, solve_latex, solve_text
    from .torques import actuator_torques

    if at is not None and output_format == "latex":
        raise click.BadParameter("--at is not available with --format latex", param_hint="--at")
    model = load_network(_resolve(network))
    try:
        assignments = parse_assignments(at, model)
    except AssignmentError as exc:
        raise click.BadParameter(str(exc), param_hint="--at") from None
    try:
        torques = actuator_torques(model)
    except IllPosedError as exc:
        if output_format == "json":
            click.echo(json.dumps(solve_json(model, None, exc.diagnostics), indent=2))
        raise
    numeric = None
    if at is not None:
        numeric = {"G": evaluate(torques.G, model, assignments),
                   "S": evaluate(torques.S, model, assignments, "S"),
                   "at": {k: float(v) for k, v in assignments.items()}}
    if output_format == "json":
        click.echo(json.dumps(solve_json(model, torques, numeric=numeric), indent=2))
    elif output_format == "latex":
        click.echo(solve_latex(model, torques), nl=False)
    else:
        click.echo(solve_text(model, torques, compare_expectation(model, torques), numeric), nl=False)


@main.command()
@_report_errors
def examples():
    """List the bundled networks (usable by name from any folder)."""
    from .loader import load_file
    from .resources import bundled_directory, bundled_networks

    root = bundled_directory("networks")
    for path in bundled_networks():
        relative = path.relative_to(root).with_suffix("")
        try:
            title = load_file(str(path)).get("title")
            text = title.text if title is not None else ""
        except Exception:  # a broken bundled file must not hide the others
            text = "(unreadable)"
        click.echo(f"{str(relative):<22} {text}")


@main.command()
@click.argument("network")
@click.option("--stage", type=click.Choice(["original", "directed", "augmented"]),
              default="augmented", show_default=True,
              help="G° as written, G after direction assignment, or G* with the augmenting "
                   "branches.")
@click.option("-o", "--output", metavar="FILE",
              help="Write FILE.dot, FILE.svg or FILE.png (SVG and PNG need Graphviz `dot`); "
                   "without it, print the DOT text.")
@_report_errors
def draw(network, stage, output):
    """Draw the actuator graph of NETWORK (Graphviz): tree bold, links thin, augmenting dashed."""
    from .draw import DrawError, OutputPathError, network_dot, output_kind, render
    from .model import load_network

    if output is not None:
        try:
            output_kind(output)
        except OutputPathError as exc:
            raise click.BadParameter(str(exc), param_hint="-o/--output") from None
    text = network_dot(load_network(_resolve(network)), stage)
    if output is None:
        click.echo(text, nl=False)
        return
    try:
        written = render(text, output)
    except DrawError as exc:
        raise click.ClickException(str(exc)) from None
    click.echo(f"fingerlike: wrote {written}", err=True)


@main.command("export")
@click.argument("network")
@click.option("--c", "to_c", is_flag=True, help="NAME.h and NAME.c (C99).")
@click.option("--python", "to_python", is_flag=True, help="NAME.py (NumPy).")
@click.option("--latex", "to_latex", is_flag=True, help="NAME.tex (a document for pdflatex).")
@click.option("--json", "to_json", is_flag=True, help="NAME.json (as `solve --format json`).")
@click.option("-o", "--output", "directory", default=".", show_default=True, metavar="DIR",
              type=click.Path(exists=True, file_okay=False), help="The folder to write into.")
@click.option("--template-dir", metavar="DIR", type=click.Path(exists=True, file_okay=False),
              help="Templates here replace the bundled ones of the same name.")
@_report_errors
def export_command(network, to_c, to_python, to_latex, to_json, directory, template_dir):
    """Write G(θ) and S(θ) of NETWORK as code or a document, named after the network."""
    chosen = [fmt for fmt, flag in (("c", to_c), ("python", to_python), ("latex", to_latex),
                                    ("json", to_json)) if flag]
    if len(chosen) != 1:
        raise click.UsageError("give exactly one of --c, --python, --latex, --json")
    from .export import export
    from .model import load_network
    from .torques import actuator_torques

    torques = actuator_torques(load_network(_resolve(network)))
    written = export(torques, chosen[0], directory, template_dir)
    click.echo(f"fingerlike: wrote {', '.join(str(p) for p in written)}", err=True)


@main.command()
@click.argument("networks", nargs=-1, required=True)
@click.option("--format", "output_format", type=click.Choice(["text", "github", "json"]),
              default="text", show_default=True,
              help="Compiler-style lines, GitHub workflow annotations, or JSON.")
@click.option("--strict", is_flag=True, help="Fail on warnings too.")
@_report_errors
def check(networks, output_format, strict):
    """Check network files for CI: schema, names, expressions, graph, well-posedness
    (also at the file's parameter values), Tellegen, and the `expect:` block.

    Exit 0 when every file passes, 1 when any fails.
    """
    from .check import check_file, format_github, format_json, format_text

    reports = [check_file(_resolve(network)) for network in networks]
    if output_format == "json":
        click.echo(json.dumps(format_json(reports, strict), indent=2))
    else:
        formatter = format_github if output_format == "github" else format_text
        click.echo(formatter(reports, strict), nl=False)
    sys.exit(3 if any(r.internal_error for r in reports) else
             0 if all(report.passed(strict) for report in reports) else 1)


@main.command()
@click.argument("network")
@click.option("--at", "at", metavar="NAME=VALUE,...", required=True,
              help="The configuration (and any parameter values missing from the file).")
@click.option("--torque", "torque", metavar="T1,T2,...", required=True,
              help="The joint torques wanted, one per configuration variable.")
@click.option("--bounds", "bounds", metavar="INPUT=LOW:HIGH,...",
              help="Bounds on inputs for the nonnegative solution (either side may be empty).")
@click.option("--format", "output_format", type=click.Choice(["text", "json"]), default="text",
              show_default=True)
@_report_errors
def forces(network, at, torque, bounds, output_format):
    """Inputs that produce a torque: minimum-norm (equation 8) and with every cable taut."""
    from .analysis import force_distribution, numeric_network
    from .model import load_network
    from .numeric import AssignmentError, parse_assignments, parse_bounds, parse_vector
    from .render import forces_json, forces_text
    from .torques import actuator_torques

    model = load_network(_resolve(network))
    try:
        values = parse_assignments(at, model)
        wanted = parse_vector(torque, len(model.configuration), "--torque")
        box = parse_bounds(bounds, model.inputs)
    except AssignmentError as exc:
        raise click.BadParameter(str(exc)) from None
    result = force_distribution(numeric_network(actuator_torques(model), values), wanted, box)
    if output_format == "json":
        click.echo(json.dumps(forces_json(model, result), indent=2))
    else:
        click.echo(forces_text(model, result), nl=False)


def _parameters_option(command):
    return click.option("--at", "at", metavar="NAME=VALUE,...",
                        help="Values for parameters the file leaves without one.")(command)


def _folder_option(what: str):
    return click.option("-o", "--output", "directory", default=".", show_default=True,
                        metavar="DIR", type=click.Path(file_okay=False),
                        help=f"Folder for {what} (created if missing).")


def _json_bytes(document) -> bytes:
    return (json.dumps(document, indent=1) + "\n").encode("utf-8")


def _write_then_report(files: dict, text: str) -> None:
    """Write every file (all or none, into folders made as needed), then print ``text``."""
    from .files import output_folder, write_all

    for folder in {path.parent for path in files}:
        output_folder(folder)
    written = write_all(files)
    click.echo(text, nl=False)
    for path in written:
        click.echo(f"wrote {path}", err=True)


def _parameters_only(at, model, setter: str) -> dict:
    """``--at`` values for a command whose ``setter`` sets the configuration itself."""
    from .numeric import AssignmentError, parse_assignments

    values = parse_assignments(at, model)
    if set(values) & set(model.configuration):
        raise AssignmentError(f"--at gives parameters only: {setter} sets the configuration")
    return values


@main.command()
@click.argument("network")
@click.option("--grid", "points", type=click.IntRange(2, 101), default=9, show_default=True,
              help="Grid values per configuration variable.")
@click.option("--range", "ranges", metavar="NAME=LOW:HIGH,...",
              help="The workspace (default: each link's `range` in `mechanism:`).")
@_parameters_option
@_folder_option("design.json and the figures")
@_report_errors
def design(network, points, ranges, at, directory):
    """Workspace metrics of G and S on a grid (section 4.4): JSON and heatmaps."""
    from .analysis import MAX_GRID_POINTS, workspace_metrics
    from .model import load_network
    from .numeric import AssignmentError, parse_ranges
    from .plots import workspace_figures
    from .render import design_json, design_text
    from .torques import actuator_torques

    model = load_network(_resolve(network))
    try:
        values = _parameters_only(at, model, "the grid")
        box = parse_ranges(ranges, model)
    except AssignmentError as exc:
        raise click.BadParameter(str(exc)) from None
    if points ** len(model.configuration) > MAX_GRID_POINTS:
        raise click.BadParameter(f"{points}^{len(model.configuration)} grid points is more "
                                 f"than {MAX_GRID_POINTS}", param_hint="--grid")
    torques = actuator_torques(model)
    with click.progressbar(length=points ** len(model.configuration), label="workspace",
                           file=sys.stderr) as bar:
        metrics = workspace_metrics(torques, box, points, values, step=lambda: bar.update(1))
    summary = design_json(model, metrics, points)
    folder = Path(directory)
    _write_then_report({folder / "design.json": _json_bytes(summary),
                        **workspace_figures(metrics, folder)}, design_text(summary))


@main.command()
@click.argument("network")
@click.option("--trajectory", "spec", metavar="SPEC|FILE", default="flex-extend",
              show_default=True, help="The memo's motion, flex-extend[:KEY=VALUE,...] with the "
              f"keys duration (s, default {DEFAULT_DURATION:g}), samples (default "
              f"{DEFAULT_SAMPLES}) and a joint's name (its amplitude, rad); or a CSV file of t "
              "and the joint angles (rad).")
@_parameters_option
@click.option("--bounds", "bounds", metavar="INPUT=LOW:HIGH,...",
              help="Bounds on inputs for the taut-cable solution.")
@_folder_option("the CSV, JSON and figures")
@_report_errors
def trajectory(network, spec, at, bounds, directory):
    """Inverse dynamics and input forces along a motion (figures 7-9 of the memo)."""
    from .model import load_network
    from .motion import chain_points, default_amplitudes, follow, require_mechanism
    from .numeric import AssignmentError, parse_bounds
    from .plots import trajectory_figures
    from .render import motion_csv, motion_json, motion_text
    from .torques import actuator_torques
    from .trajectory import TrajectoryError, load_trajectory

    model = load_network(_resolve(network))
    require_mechanism(model)
    try:
        values = _parameters_only(at, model, "the trajectory")
        box = parse_bounds(bounds, model.inputs)
        motion_path = load_trajectory(spec, model.configuration, default_amplitudes(model))
    except (AssignmentError, TrajectoryError) as exc:
        raise click.BadParameter(str(exc)) from None
    torques = actuator_torques(model)
    with click.progressbar(length=3 * len(motion_path.time), label="solving",
                           file=sys.stderr) as bar:
        motion = follow(torques, motion_path, values, box, step=lambda: bar.update(1))
    points = chain_points(model, motion_path, values)
    summary = motion_json(model, motion)
    folder = Path(directory)
    _write_then_report({folder / "trajectory.csv": motion_csv(model, motion).encode("utf-8"),
                        folder / "trajectory.json": _json_bytes(summary),
                        **trajectory_figures(motion, model.configuration, points, folder)},
                       motion_text(summary))


@main.command()
def schema():
    """Print the JSON Schema of the network file format (for editors)."""
    from .schema import network_schema

    click.echo(json.dumps(network_schema(), indent=2))


if __name__ == "__main__":  # pragma: no cover
    main()
