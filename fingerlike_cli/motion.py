"""Which inputs make the mechanism follow a motion (Corollary 1, section 4.4, figures 7–9).

Along a trajectory θ(t): the joint torques from inverse dynamics,
τ = M(θ)θ̈ + C(θ, θ̇)θ̇ + N(θ) (:mod:`mechanics`), then at each sample the inputs
that produce them through τ = G(θ)u + S(θ) (:mod:`analysis`): the minimum-norm
u⁺ = G⁺(τ − S) (equation 8) and the smallest u keeping every cable taut.

Sensitivity (the memo, near full flexion: a 5% change in joint angles asking for
a twenty-fold force increase): the same motion with every angle scaled by
1 ± δ (velocities and accelerations with it) is solved again, and the ratio of
the taut-cable force norms, perturbed over nominal, says where along the motion
the forces depend most on the configuration.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class MotionForces:
    """Torques and inputs at every sample of a trajectory; arrays have one row per sample."""

    trajectory: object  # trajectory.Trajectory
    inputs: tuple  # input names
    cables: tuple  # cable branch names
    torque: object  # (N, n_θ), in the order of `configuration`
    min_norm: object  # (N, n_u): u⁺ = G⁺(τ − S)
    nonnegative: object  # (N, n_u): smallest u with taut cables; NaN rows where infeasible
    min_norm_tensions: object  # (N, n_c): cable tensions P_c + Q_c u⁺ (negative: pushing)
    tensions: object  # (N, n_c): cable tensions at `nonnegative`
    perturbation: float  # δ of the sensitivity
    sensitivity: object  # (N,): max over ±δ of ‖u(θ(1 ± δ))‖/‖u(θ)‖ (inf: infeasible there)

    @property
    def feasible(self):
        import numpy

        return ~numpy.isnan(self.nonnegative).any(axis=1)


NEARLY_FULL = 0.9  # "nearly fully flexed" (figure 7): this fraction of the way to the range's end


def default_amplitudes(network) -> list:
    """Per configuration variable, the flex-then-extend amplitude when none is given.

    From rest at 0 to NEARLY_FULL of the way to the end of its link's `range`
    farther from 0 (full flexion for the memo's φ, whose flexion is negative);
    None for a variable with no range.
    """
    ranges = {}
    if network.mechanism is not None:
        ranges = {link.joint: link.range for link in network.mechanism.links if link.range}
    amplitudes = []
    for name in network.configuration:
        if name not in ranges:
            amplitudes.append(None)
            continue
        low, high = (float(b) for b in ranges[name])
        amplitudes.append(NEARLY_FULL * (low if abs(low) >= abs(high) else high))
    return amplitudes


def mechanism_values(network, values: dict | None = None) -> dict:
    """Parameter name -> number for the mechanism: the file's values, then ``values``."""
    found = {p.name: p.value for p in network.parameters if p.value is not None}
    found.update(values or {})
    return found


def require_mechanism(network):
    """The network's mechanism; an error located at the file when it has none."""
    from .errors import Diagnostic, EvaluationError, SourceLocation

    if network.mechanism is None:
        raise EvaluationError(Diagnostic(
            SourceLocation(network.path, 1, 1), f"`{network.name}` has no `mechanism:` section: "
            "inverse dynamics needs the links' lengths, masses and inertias", code="no-mechanism"))
    return network.mechanism


def inverse_dynamics_torques(network, trajectory, values: dict | None = None):
    """τ(t) = M θ̈ + C θ̇ + N along ``trajectory``, columns in the order of `configuration`."""
    import numpy

    from .errors import Diagnostic, EvaluationError
    from .mechanics import derive_dynamics, inverse_dynamics

    mechanism = require_mechanism(network)
    order = [network.configuration.index(link.joint) for link in mechanism.links]
    dynamics = derive_dynamics(mechanism, network.symbols)
    try:
        torque_of = inverse_dynamics(dynamics, mechanism_values(network, values))
    except ValueError as exc:
        raise EvaluationError(Diagnostic(mechanism.loc, f"the mechanism cannot be evaluated: "
                                         f"{exc}", code="no-value")) from None
    links = [trajectory.names.index(network.configuration[k]) for k in order]
    chain_torque = torque_of(trajectory.angles[:, links], trajectory.velocities[:, links],
                             trajectory.accelerations[:, links])
    torque = numpy.empty_like(chain_torque)
    torque[:, order] = chain_torque
    return torque


def chain_points(network, trajectory, values: dict | None = None):
    """The joints' and the tip's positions (N, n+1, 2) along ``trajectory`` (for figure 7)."""
    from .mechanics import joint_positions

    mechanism = require_mechanism(network)
    links = [trajectory.names.index(link.joint) for link in mechanism.links]
    return joint_positions(mechanism, mechanism_values(network, values))(
        trajectory.angles[:, links])


def scaled(trajectory, factor: float):
    """The same motion with every angle, velocity and acceleration times ``factor``."""
    from dataclasses import replace

    return replace(trajectory, angles=trajectory.angles * factor,
                   velocities=trajectory.velocities * factor,
                   accelerations=trajectory.accelerations * factor,
                   source=f"{trajectory.source}, angles x{factor:g}")


def _forces(torques, trajectory, values, bounds, step):
    """(min_norm, nonnegative, min-norm tensions, tensions) along ``trajectory``."""
    import numpy

    from .analysis import compiled_network, force_distribution

    network = torques.network
    torque = inverse_dynamics_torques(network, trajectory, values)
    columns = [trajectory.names.index(name) for name in network.configuration]
    networks = compiled_network(torques, values)(trajectory.angles[:, columns])
    rows = []
    for numeric, wanted in zip(networks, torque):
        result = force_distribution(numeric, wanted, bounds, controllability_too=False)
        nonnegative = numpy.full(len(result.min_norm), numpy.nan) \
            if result.nonnegative is None else numpy.array(result.nonnegative)
        pushing = numeric.P_c + numeric.Q_c @ numpy.array(result.min_norm)
        taut = numeric.P_c + numeric.Q_c @ nonnegative
        rows.append((result.min_norm, nonnegative, pushing, taut))
        if step:
            step()
    return torque, *(numpy.array([row[k] for row in rows]) for k in range(4))


def follow(torques, trajectory, values: dict | None = None, bounds=None,
           perturbation: float = 0.05, step=None) -> MotionForces:
    """Torques and inputs along ``trajectory``, and how sensitive the inputs are to θ.

    ``step`` is called once per solve (3 per sample: nominal, +δ and −δ).
    """
    import numpy

    torque, min_norm, nonnegative, pushing, taut = _forces(torques, trajectory, values,
                                                           bounds, step)
    nominal = numpy.linalg.norm(nonnegative, axis=1)
    ratios = []
    for sign in (1, -1):
        perturbed = _forces(torques, scaled(trajectory, 1 + sign * perturbation), values,
                            bounds, step)[2]
        size = numpy.linalg.norm(perturbed, axis=1)
        with numpy.errstate(invalid="ignore", divide="ignore"):
            ratio = size / nominal  # NaN where the nominal motion is infeasible
        ratios.append(numpy.where(numpy.isnan(size) & ~numpy.isnan(nominal), numpy.inf, ratio))
    network = torques.network
    return MotionForces(
        trajectory=trajectory, inputs=network.inputs,
        cables=tuple(b.name for b in network.branches if b.cable), torque=torque,
        min_norm=min_norm, nonnegative=nonnegative, min_norm_tensions=pushing, tensions=taut,
        perturbation=perturbation, sensitivity=numpy.fmax(*ratios))
