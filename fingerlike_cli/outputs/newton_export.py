"""C and Python functions that solve a nonlinear network at a point (Newton, capped).

Owns the export of a network with nonlinear laws (:mod:`nonlinear`).  The affine part
is solved symbolically once, here: each nonlinear law r_b = L_b + N_b (L_b its
linearization, affine) is written L_b(x, f) = w_b with a source w_b = −N_b of its own,
so the linearized network with the extra inputs w gives, exactly (Lemma 1, Theorem 2),

    X = X₀(θ) + X_u(θ) u + X_w(θ) w   (the branch variables the N_b use)
    τ = G_u(θ) u + G_w(θ) w + S₀(θ).

What is left for the exported code is Newton's method on the k = len(w) equations
w + N(X(w)) = 0 (Jacobian I + N_X X_w, a k×k Gaussian elimination with partial
pivoting), from w = 0 (the linearized network), at most ``max_iter`` steps; then the
local G = G_u + G_w ∂w/∂u with ∂w/∂u = −(I + N_X X_w)⁻¹ N_X X_u, and S = τ − G u.
The functions return a convergence flag: 1 converged, 0 not within ``max_iter``, −1 a
singular or non-finite Jacobian (the solution cannot be trusted; the outputs then
hold the last iterate).  The reduction is exact, so the functions agree with
:class:`nonlinear.NewtonSystem` to rounding.

The files are C99 (``NAME_newton.h``, ``NAME_newton.c``) and NumPy (``NAME_newton.py``);
arguments are θ in the file's `configuration` order, u in `inputs` order and p, every
parameter of the file in file order (the Python function defaults p to the file's
values).  Code is printed by SymPy from expressions our parser built.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from ..errors import Diagnostic, NetworkError, SourceLocation
from ..solver.torques import actuator_torques, network_tableau, nonlinear_branches
from .c_powers import power_printer_class

TOLERANCE = 1e-13  # a step at most this times (|w| + 1) ends the iteration


@dataclass(frozen=True)
class Reduced:
    """The nonlinear network reduced to its k nonlinear sources (see the module's text)."""

    network: object
    w: tuple  # names of the sources, one per nonlinear branch
    variables: tuple  # the branch symbols x(b)/f(b) the remainders use: X
    N: tuple  # remainders, in the variables X and the parameters
    X0: object  # SymPy Matrix (len X × 1), of θ and p
    Xu: object  # (len X × m)
    Xw: object  # (len X × k)
    Gu: object  # (n × m)
    Gw: object  # (n × k)
    S0: object  # (n × 1)


def reduce_network(network) -> Reduced:
    """Solve the linearized network with a source per nonlinear law, symbolically."""
    import sympy

    from ..core.expr import symbol
    from ..solver.nonlinear import affine_residual

    tableau = network_tableau(network)
    names = nonlinear_branches(tableau)
    if not names:
        raise NetworkError(Diagnostic(SourceLocation(network.path, 1, 1),
                                      "the network's laws are all affine: export it with "
                                      "the symbolic exports (G and S)", code="affine"))
    taken = set(network.symbols) | set(tableau.layout.branches)
    w_names = []
    for b in names:
        name = f"w_{b}"
        while name in taken:
            name += "_"
        w_names.append(name)
    w_symbols = [symbol(n) for n in w_names]
    laws, remainders = dict(tableau.laws), []
    for b, w in zip(names, w_names):
        law = tableau.laws[b]
        remainders.append(law.residual - affine_residual(law.linear, network.symbols))
        laws[b] = dataclasses.replace(law.linear, phi={**law.linear.phi, w: sympy.S.One})
    scaled = [b for b in tableau.scales if any(
        v.name[2:-1] == b for r in remainders for v in r.free_symbols)]
    if scaled:
        raise NetworkError(Diagnostic(SourceLocation(network.path, 1, 1),
                                      f"branch `{scaled[0]}` is on a hook loop cut open "
                                      "(appendix A): its nonlinear law is not exported",
                                      code="not-exported"))
    star = tableau.network
    extended = dataclasses.replace(
        star, inputs=tuple(star.inputs) + tuple(w_names),
        symbols={**star.symbols, **dict(zip(w_names, w_symbols))})
    layout = dataclasses.replace(tableau.layout, inputs=tuple(extended.inputs))
    reduced_tableau = dataclasses.replace(tableau, network=extended, layout=layout, laws=laws)
    torques = actuator_torques(extended, reduced_tableau)
    m = len(network.inputs)
    variables = sorted({v for r in remainders for v in r.free_symbols
                        if v.name[:2] in ("x(", "f(") and v.name[2:-1] in layout.branches},
                       key=str)
    u = sympy.Matrix(extended.input_symbols[:m])
    w = sympy.Matrix(w_symbols)
    rows = []
    for v in variables:
        kind, branch = v.name[0], v.name[2:-1]
        rows.append(sympy.expand((torques.solution.x if kind == "x" else torques.solution.f)[branch]))
    X = sympy.Matrix(rows)
    zero = {s: 0 for s in (*u, *w)}
    X0 = X.xreplace(zero)
    Xu = X.jacobian(u) if m else sympy.zeros(len(rows), 0)
    Xw = X.jacobian(w)
    G = torques.G
    return Reduced(network, tuple(w_names), tuple(variables), tuple(remainders), X0, Xu, Xw,
                   G[:, :m], G[:, m:], torques.S)


# -- code ---------------------------------------------------------------------------------

def _arrays(network, reduced):
    """Symbol -> array element, for θ, u, p and X."""
    import sympy

    table = {}  # symbols named as the array elements print: `p[3]` (not a user's name)
    for base, names in (("theta", network.configuration), ("u", network.inputs),
                        ("p", [p.name for p in network.parameters])):
        for i, n in enumerate(names):
            table[network.symbols[n]] = sympy.Symbol(f"{base}[{i}]", real=True)
    for i, v in enumerate(reduced.variables):
        table[v] = sympy.Symbol(f"X[{i}]", real=True)
    return table


def _block(exprs, table, printer, assign, temporaries):
    """Lines computing ``exprs`` (with common subexpressions) into ``assign(i)``."""
    import sympy

    exprs = [sympy.sympify(e).xreplace(table) for e in exprs]
    names = (sympy.Symbol(f"{temporaries}{i}") for i in range(10**6))
    common, reduced = sympy.cse(exprs, symbols=names, optimizations="basic")
    lines = [printer.temporary(s, printer.code(v)) for s, v in common]
    lines += [f"{assign(i)} = {printer.code(e)}{printer.end}" for i, e in enumerate(reduced)
              if not (e == 0 and printer.skip_zeros)]
    return lines


class _C:
    end, skip_zeros = ";", True

    @staticmethod
    def code(e):
        return power_printer_class()().doprint(e)  # sympy.ccode's C99, sqrt for roots

    @staticmethod
    def temporary(s, text):
        return f"const double {s} = {text};"


class _Py:
    end, skip_zeros = "", True

    @staticmethod
    def code(e):
        from sympy.printing.numpy import NumPyPrinter

        return NumPyPrinter({"fully_qualified_modules": True}).doprint(e)

    @staticmethod
    def temporary(s, text):
        return f"{s} = {text}"


def _parts(network, reduced, printer):
    from ..solver.solve import derivative

    table = _arrays(network, reduced)
    n, m, k, nx = (len(network.configuration), len(network.inputs), len(reduced.w),
                   len(reduced.variables))
    setup = []
    setup += _block(list(reduced.X0), table, printer, lambda i: f"X0[{i}]", "a")
    setup += _block(list(reduced.Xu), table, printer, lambda i: f"Xu[{i}]", "b")
    setup += _block(list(reduced.Xw), table, printer, lambda i: f"Xw[{i}]", "c")
    setup += _block(list(reduced.Gu), table, printer, lambda i: f"Gu[{i}]", "d")
    setup += _block(list(reduced.Gw), table, printer, lambda i: f"Gw[{i}]", "e")
    setup += _block(list(reduced.S0), table, printer, lambda i: f"S0[{i}]", "g")
    NX = [derivative(N, v) for N in reduced.N for v in reduced.variables]  # sign: 0, no delta
    laws = _block(list(reduced.N), table, printer, lambda i: f"N[{i}]", "h")
    laws += _block(NX, table, printer, lambda i: f"dN[{i}]", "q")
    return dict(n=n, m=m, k=k, nx=nx, setup=setup, laws=laws)


C_HEADER = """\
/* {name}_newton.h: the nonlinear network `{name}` solved at a point by Newton's method.
 * Generated by fingerlike (nonlinear export); regenerate, do not edit. */
#ifndef {guard}
#define {guard}

#define {name}_NEWTON_N {n}  /* configuration variables: {configuration} */
#define {name}_NEWTON_M {m}  /* inputs: {inputs} */
#define {name}_NEWTON_P {np}  /* parameters, in file order: {parameters} */

/* tau[N], G[N*M] (row-major), S[N]: τ(θ, u), the local ∂τ/∂u and τ − G u.
 * Returns 1 converged, 0 not within max_iter, -1 a singular or non-finite Jacobian
 * (the outputs then hold the last iterate and cannot be trusted). */
int {name}_newton(const double theta[], const double u[], const double p[], int max_iter,
                  double tau[], double G[], double S[], int *iterations);

#endif /* {guard} */
"""

C_SOURCE = """\
/* {name}_newton.c: see {name}_newton.h.  Generated by fingerlike; do not edit. */
#include <math.h>
#include "{name}_newton.h"

#define K {k}
#define NX {nx}

/* solve A x = b in place (K×K, row-major) by Gaussian elimination with partial pivoting */
static int solve_small(double A[], double b[], int columns)
{{
    for (int c = 0; c < K; ++c) {{
        int best = c;
        for (int r = c + 1; r < K; ++r)
            if (fabs(A[r * K + c]) > fabs(A[best * K + c])) best = r;
        if (!(fabs(A[best * K + c]) > 0.0) || !isfinite(A[best * K + c])) return -1;
        if (best != c) {{
            for (int j = 0; j < K; ++j) {{
                double t = A[c * K + j]; A[c * K + j] = A[best * K + j]; A[best * K + j] = t;
            }}
            for (int j = 0; j < columns; ++j) {{
                double t = b[c * columns + j];
                b[c * columns + j] = b[best * columns + j]; b[best * columns + j] = t;
            }}
        }}
        for (int r = c + 1; r < K; ++r) {{
            double factor = A[r * K + c] / A[c * K + c];
            for (int j = c; j < K; ++j) A[r * K + j] -= factor * A[c * K + j];
            for (int j = 0; j < columns; ++j) b[r * columns + j] -= factor * b[c * columns + j];
        }}
    }}
    for (int c = K - 1; c >= 0; --c)
        for (int j = 0; j < columns; ++j) {{
            double s = b[c * columns + j];
            for (int i = c + 1; i < K; ++i) s -= A[c * K + i] * b[i * columns + j];
            b[c * columns + j] = s / A[c * K + c];
        }}
    return 0;
}}

static void laws(const double X[], const double p[], double N[], double dN[])
{{
    (void)X; (void)p;
    for (int i = 0; i < K; ++i) N[i] = 0.0;
    for (int i = 0; i < K * NX; ++i) dN[i] = 0.0;
{laws}
}}

/* X = X0 + Xu u + Xw w, the remainders N(X), dN/dX and the Jacobian J = I + dN/dX Xw */
static void evaluate(const double X0[], const double Xu[], const double Xw[], const double u[],
                     const double w[], const double p[], double X[], double N[], double dN[],
                     double J[])
{{
    (void)Xu; (void)u;
    for (int i = 0; i < NX; ++i) {{
        double v = X0[i];
        for (int j = 0; j < {m}; ++j) v += Xu[i * {mm} + j] * u[j];
        for (int j = 0; j < K; ++j) v += Xw[i * K + j] * w[j];
        X[i] = v;
    }}
    laws(X, p, N, dN);
    for (int i = 0; i < K; ++i)
        for (int j = 0; j < K; ++j) {{
            double s = (i == j) ? 1.0 : 0.0;
            for (int l = 0; l < NX; ++l) s += dN[i * NX + l] * Xw[l * K + j];
            J[i * K + j] = s;
        }}
}}

int {name}_newton(const double theta[], const double u[], const double p[], int max_iter,
                  double tau[], double G[], double S[], int *iterations)
{{
    double X0[NX > 0 ? NX : 1] = {{0}}, Xu[NX * {mm} > 0 ? NX * {mm} : 1] = {{0}};
    double Xw[NX * K] = {{0}}, Gu[{n} * {mm} > 0 ? {n} * {mm} : 1] = {{0}}, Gw[{n} * K] = {{0}};
    double S0[{n}] = {{0}};
    double w[K] = {{0}}, X[NX > 0 ? NX : 1], N[K], NX_[K * NX] = {{0}}, J[K * K], step[K];
    int flag = 0, it = 0;
    (void)theta; (void)u;
{setup}
    for (it = 0; it < max_iter; ++it) {{
        evaluate(X0, Xu, Xw, u, w, p, X, N, NX_, J);
        double big = 1.0;
        for (int i = 0; i < K; ++i) {{
            step[i] = -(w[i] + N[i]);
            if (fabs(w[i]) + 1.0 > big) big = fabs(w[i]) + 1.0;
        }}
        if (solve_small(J, step, 1) != 0) {{ flag = -1; break; }}
        double largest = 0.0;
        for (int i = 0; i < K; ++i) {{
            w[i] += step[i];
            if (fabs(step[i]) > largest) largest = fabs(step[i]);
        }}
        if (!isfinite(largest)) {{ flag = -1; break; }}
        if (largest <= {tolerance} * big) {{ flag = 1; ++it; break; }}
    }}
    *iterations = it;
    /* the local G: dw/du = -(I + N_X X_w)^-1 N_X X_u, at the final w */
    evaluate(X0, Xu, Xw, u, w, p, X, N, NX_, J);
    double dw[K * ({mm})];
    for (int i = 0; i < K; ++i) {{
        for (int j = 0; j < {m}; ++j) {{
            double s = 0.0;
            for (int l = 0; l < NX; ++l) s += NX_[i * NX + l] * Xu[l * {mm} + j];
            dw[i * ({mm}) + j] = -s;
        }}
    }}
    if (solve_small(J, dw, {m}) != 0 && flag == 1) flag = -1;
    for (int r = 0; r < {n}; ++r) {{
        double t = S0[r];
        for (int j = 0; j < {m}; ++j) t += Gu[r * {mm} + j] * u[j];
        for (int j = 0; j < K; ++j) t += Gw[r * K + j] * w[j];
        tau[r] = t;
        double s = t;
        for (int j = 0; j < {m}; ++j) {{
            double g = Gu[r * {mm} + j];
            for (int l = 0; l < K; ++l) g += Gw[r * K + l] * dw[l * ({mm}) + j];
            G[r * {mm} + j] = g;
            s -= g * u[j];
        }}
        S[r] = s;
    }}
    return flag;
}}
"""

PY_SOURCE = '''\
"""{name}_newton.py: the nonlinear network `{name}` solved at a point by Newton's method.

Generated by fingerlike (nonlinear export); regenerate, do not edit.
solve(theta, u, p=None, max_iter=50) -> (tau, G, S, flag, iterations): flag 1
converged, 0 not within max_iter, -1 a singular or non-finite Jacobian.
theta: {configuration}; u: {inputs}; p (file order): {parameters}.
p=None takes the file's values (P_DEFAULT), an error if one has none.
"""

import numpy

PARAMETERS = {names}
PARAMETER_VALUES = {{{values}}}  # the file's values (None: none given)
P_DEFAULT = (None if None in PARAMETER_VALUES.values() else
             numpy.array([PARAMETER_VALUES[name] for name in PARAMETERS], dtype=float))
K, NX, N_, M = {k}, {nx}, {n}, {m}


def _setup(theta, p):
    X0 = numpy.zeros(max(NX, 1)); Xu = numpy.zeros(NX * M); Xw = numpy.zeros(NX * K)
    Gu = numpy.zeros(N_ * M); Gw = numpy.zeros(N_ * K); S0 = numpy.zeros(N_)
{setup}
    return (X0[:NX], Xu.reshape(NX, M), Xw.reshape(NX, K), Gu.reshape(N_, M),
            Gw.reshape(N_, K), S0)


def _laws(X, p):
    N = numpy.zeros(K); dN = numpy.zeros(K * NX)
{laws}
    return N, dN.reshape(K, NX)


def solve(theta, u, p=None, max_iter=50):
    if p is None:
        missing = [name for name, value in PARAMETER_VALUES.items() if value is None]
        if missing:
            raise ValueError("the network file gives no value for " + ", ".join(missing)
                             + ": pass p, in the order of PARAMETERS")
        p = P_DEFAULT
    theta, u, p = (numpy.asarray(a, dtype=float) for a in (theta, u, p))
    X0, Xu, Xw, Gu, Gw, S0 = _setup(theta, p)
    w, flag, it = numpy.zeros(K), 0, 0
    with numpy.errstate(all="ignore"):
        while it < max_iter:
            N, NX_ = _laws(X0 + Xu @ u + Xw @ w, p)
            J = numpy.eye(K) + NX_ @ Xw
            try:
                step = numpy.linalg.solve(J, -(w + N))
            except numpy.linalg.LinAlgError:
                flag = -1
                break
            w = w + step
            it += 1
            if not numpy.all(numpy.isfinite(step)):
                flag = -1
                break
            if numpy.max(numpy.abs(step)) <= {tolerance} * (numpy.max(numpy.abs(w - step)) + 1):
                flag = 1
                break
        N, NX_ = _laws(X0 + Xu @ u + Xw @ w, p)
        J = numpy.eye(K) + NX_ @ Xw
        try:
            dw = numpy.linalg.solve(J, -(NX_ @ Xu))
        except numpy.linalg.LinAlgError:
            dw, flag = numpy.full((K, M), numpy.nan), -1
    tau = Gu @ u + Gw @ w + S0
    G = Gu + Gw @ dw
    return tau, G, tau - G @ u, flag, it
'''


def newton_files(network) -> dict:
    """{file name: bytes} of the C and Python Newton functions of ``network``."""
    reduced = reduce_network(network)
    return {**newton_c(network, reduced), **newton_python(network, reduced)}


def _indent(lines, spaces=4):
    return "\n".join(" " * spaces + line for line in lines)


def _common(network, reduced, parts):
    return dict(name=network.name,
                configuration=", ".join(network.configuration) or "(none)",
                inputs=", ".join(network.inputs) or "(none)",
                parameters=", ".join(p.name for p in network.parameters) or "(none)",
                np=len(network.parameters), tolerance=repr(TOLERANCE), mm=max(parts["m"], 1),
                **{k: parts[k] for k in ("n", "m", "k", "nx")})


def newton_c(network, reduced) -> dict:
    parts = _parts(network, reduced, _C)
    values = _common(network, reduced, parts)
    # names keep their case, as the affine export's: `hand` and `HAND` share a program
    header = C_HEADER.format(guard=f"FINGERLIKE_{network.name}_NEWTON_H", **values)
    source = C_SOURCE.format(setup=_indent(parts["setup"]), laws=_indent(parts["laws"]), **values)
    return {f"{network.name}_newton.h": header.encode(), f"{network.name}_newton.c": source.encode()}


def newton_python(network, reduced) -> dict:
    parts = _parts(network, reduced, _Py)
    # a parameter without a value is None, refused when p is not given (as the affine
    # export's PARAMETER_VALUES): a NaN printed `nan`, a NameError on import
    from .export import _double_text  # the nearest double, or a too-large ExportError

    names = tuple(p.name for p in network.parameters)
    given = ", ".join(f"{p.name!r}: {_double_text(p.value) or 'None'}"
                      for p in network.parameters)
    values = _common(network, reduced, parts)
    text = PY_SOURCE.format(setup=_indent(parts["setup"]), laws=_indent(parts["laws"]),
                            names=repr(names), values=given, **values)
    return {f"{network.name}_newton.py": text.encode()}
