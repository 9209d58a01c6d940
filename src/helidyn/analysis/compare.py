"""Dynamic inflow against the free-vortex wake, on the same trimmed rotor.

`compare_inflow` solves the free-vortex wake of a Pitt–Peters trim (`helidyn.solve_wake`)
and sets the two inflows side by side: the linear-inflow fit (λ0, λs, λc) of the wake
(area-weighted, `helidyn.wake.fit_linear_inflow`) against the Pitt–Peters states of the
trim, the longitudinal gradient k_x = λc/λ0 of each and of Drees (1949), and the thrust
coefficient each inflow gives on the trim's blade motion and controls.

`compare_linear` sets linear models of the same aircraft and flight condition side by
side — typically the Pitt–Peters one and the ones with the free wake (the hybrid of
`helidyn.trim_with_wake`, the thesis's `linearize(..., inflow="free_wake")`, the
wake-identified inflow): the named rigid-body and rotor eigenvalues, matched
by name and distance, and the off-axis rate response to a cyclic step
(`off_axis_ratio`), the quantity whose sign the free wake corrects in Theodore (2000):
with dynamic inflow alone the pitch-rate response to lateral cyclic, and the roll-rate
response to longitudinal cyclic, have the wrong sign against UH-60 flight test.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import AnalysisError
from .._deprecation import module_getattr, renamed_keywords
from ..wake import options as _wake_options

__all__ = ["InflowComparison", "LinearComparison", "compare_inflow", "compare_linear", "drees_kx",
           "off_axis_ratio", "plot_inflow_comparison", "step_response"]

#: Moved to `helidyn.wake.options`; the old import path warns.
__getattr__ = module_getattr(__name__, {
    "forward_flight_wake_options": ("helidyn.wake.forward_flight_wake_options",
                                    _wake_options.forward_flight_wake_options)})


def drees_kx(mu: float, lam: float) -> float:
    """Drees (1949) longitudinal inflow gradient, λ = λ0 (1 + k_x r̄ cos ψ) with ψ = 0
    over the tail: k_x = (4/3)(1 − cos χ − 1.8μ²)/sin χ, χ = atan(μ/λ) [-]."""
    chi = math.atan2(mu, lam)
    if chi <= 0.0:
        return 0.0
    return 4.0 / 3.0 * (1.0 - math.cos(chi) - 1.8 * mu**2) / math.sin(chi)


@dataclass(frozen=True)
class InflowComparison:
    """Pitt–Peters and free-wake inflow of one trim.

    Attributes
    ----------
    label : str
    advance_ratio : float
    pitt_peters : ndarray, shape (3,)
        (λ0, λs, λc) of the trim (positive down, over ΩR).
    wake : ndarray, shape (3,)
        Linear fit (λ0, λs, λc) of the wake's inflow at the blade elements.
    drees_kx : float
        Drees's k_x at the wake's advance ratio and total inflow.
    thrust_trim, thrust_wake : float
        C_T of the trim (blade-passage mean, Pitt–Peters inflow) and with the wake's
        inflow on the same blade motion.
    solution : WakeSolution
    """

    label: str
    advance_ratio: float
    pitt_peters: np.ndarray
    wake: np.ndarray
    drees_kx: float
    thrust_trim: float
    thrust_wake: float
    solution: object = field(repr=False)

    @property
    def kx_wake(self) -> float:
        return float(self.wake[2] / self.wake[0])

    @property
    def kx_pitt_peters(self) -> float:
        return float(self.pitt_peters[2] / self.pitt_peters[0])


@renamed_keywords(trim="trim_result")
def compare_inflow(model, trim_result, *, label: str | None = None, **wake_options) -> InflowComparison:
    """Solve the free wake of a trim and compare its inflow with the trim's Pitt–Peters
    inflow.

    Parameters
    ----------
    model : Model
    trim_result : TrimResult
        The trim (keyword ``trim=`` is deprecated).
    label : str, optional
    **wake_options
        Passed to `helidyn.solve_wake` (progress off by default); above μ = 0.05 they
        start from `helidyn.wake.forward_flight_wake_options`.

    Returns
    -------
    InflowComparison
    """
    from ..trim import state_at
    from ..wake import solve_wake

    mu_trim = trim_result.condition.speed / (model.omega * model.rotor.radius)
    options = _wake_options.forward_flight_wake_options(model) if mu_trim > 0.05 else {}
    options.update(progress=False)
    options.update(wake_options)
    sol = solve_wake(model, trim_result, **options)
    psi = np.linspace(0.0, 2 * math.pi / model.layout.n_blades, 8, endpoint=False)
    ys, us = zip(*(state_at(trim_result, p) for p in psi))
    pp = np.asarray(ys[0][model.layout.inflow_slice], dtype=float)
    if pp.size == 1:
        pp = np.array([pp[0], 0.0, 0.0])
    ct = float(np.mean(model.evaluate(np.array(ys), np.array(us), psi).rotor.thrust_coefficients[..., 0]))
    lam0 = float(sol.inflow_harmonics[0])
    lam_free = -sol.free_stream[2] / (model.omega * model.rotor.radius)
    mu = float(sol.advance_ratio)
    name = label or (f"μ = {mu:.2f}" if mu > 1e-3 else "hover")
    return InflowComparison(label=name, advance_ratio=mu, pitt_peters=pp, wake=np.asarray(sol.inflow_harmonics),
                            drees_kx=drees_kx(mu, lam_free + lam0), thrust_trim=ct,
                            thrust_wake=float(sol.thrust_coefficient), solution=sol)


def plot_inflow_comparison(comparisons, radius: float):
    """One panel per comparison: the radial inflow in hover, the inflow along the
    ψ = 180°–0° diameter in forward flight, wake against Pitt–Peters and Drees.
    Returns the matplotlib figure."""
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(len(comparisons), 1, figsize=(8.27, 11.69), squeeze=False)
    for ax, c in zip(axs[:, 0], comparisons):
        sol = c.solution
        rbar = sol.radii / radius
        if c.advance_ratio < 1e-3:
            ax.plot(rbar, sol.inflow.mean(axis=0), "k-", label="free wake, azimuth mean")
            ax.axhline(c.pitt_peters[0], color="r", ls="--", label=f"Pitt–Peters λ0 = {c.pitt_peters[0]:.4f}")
            ax.set_xlabel("r/R")
            ax.set_title(f"{c.label}: radial inflow", fontsize=10)
        else:
            j0 = int(np.argmin(np.abs(sol.psi - 0.0)))
            j180 = int(np.argmin(np.abs(sol.psi - math.pi)))
            x = np.concatenate([-rbar[::-1], rbar])  # −: front (ψ = 180°), +: rear (ψ = 0)
            lam0, _, lamc = c.wake
            ax.plot(x, np.concatenate([sol.inflow[j180][::-1], sol.inflow[j0]]), "k-", lw=1,
                    label="free wake (blade elements)")
            ax.plot(x, lam0 + lamc * x, "k:", label=f"free-wake linear fit, k_x = {c.kx_wake:.2f}")
            ax.plot(x, c.pitt_peters[0] + c.pitt_peters[2] * x, "r--",
                    label=f"Pitt–Peters, λc/λ0 = {c.kx_pitt_peters:.2f}")
            ax.plot(x, lam0 * (1 + c.drees_kx * x), "b-.", lw=0.8, label=f"Drees, k_x = {c.drees_kx:.2f}")
            ax.set_xlabel("x/R along the ψ = 180° (front, −) to 0° (rear, +) diameter")
            ax.set_title(f"{c.label}: longitudinal inflow", fontsize=10)
        ax.set_ylabel("λ (positive down)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    return fig


def step_response(lin, input: str, outputs, t) -> np.ndarray:
    """Exact response of the linear model's states `outputs` to a unit step of `input`
    from trim: x(t) = ∫₀ᵗ e^{Aτ} dτ B u (matrix exponential of the augmented system).

    Parameters
    ----------
    lin : LinearModel
    input : str
        A control of `lin` (e.g. ``theta_1c``).
    outputs : sequence of str
        States of `lin`.
    t : array_like, shape (n_t,)
        Times [s].

    Returns
    -------
    ndarray, shape (n_t, n_out)
        Per unit of the input (state units per rad).
    """
    import scipy.linalg

    A = np.asarray(lin.A)
    b = np.asarray(lin.B)[:, list(lin.inputs).index(input)]
    idx = [list(lin.states).index(o) for o in outputs]
    n = A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n] = A
    M[:n, n] = b
    out = []
    for tk in np.atleast_1d(np.asarray(t, dtype=float)):
        out.append(scipy.linalg.expm(M * tk)[:n, n][idx])
    return np.array(out)


def off_axis_ratio(lin, *, axis: str = "roll", time: float = 1.0) -> float:
    """Off-axis over on-axis body rate a time after a cyclic step: q/p for a lateral
    cyclic (θ1c) step (``axis="roll"``), p/q for a longitudinal cyclic (θ1s) step
    (``axis="pitch"``) [-]. The ratio does not depend on the sign of the input; its
    sign says whether the aircraft pitches up (rolls right) as it rolls right (pitches
    up) in the body axes of `lin`."""
    if axis == "roll":
        x = step_response(lin, "theta_1c", ("p", "q"), [time])[0]
        return float(x[1] / x[0])
    if axis == "pitch":
        x = step_response(lin, "theta_1s", ("q", "p"), [time])[0]
        return float(x[1] / x[0])
    raise AnalysisError(f"axis must be 'roll' or 'pitch'; got {axis!r}")


@dataclass(frozen=True)
class LinearComparison:
    """Linear models of one condition side by side.

    Attributes
    ----------
    labels : tuple of str, shape (n_models,)
    names : tuple of str
        Mode names of the matched rows (the first model's).
    eigenvalues : ndarray of complex, shape (n_rows, n_models)
        Matched eigenvalues (upper half-plane of each pair) [1/s]; NaN where a model
        has none left to match.
    off_axis : dict of str to tuple of float
        ``"q/p, lateral cyclic"`` and ``"p/q, longitudinal cyclic"``: `off_axis_ratio` of
        each model at `time`, in the order of `labels`.
    time : float
        [s].
    """

    labels: tuple[str, ...]
    names: tuple[str, ...]
    eigenvalues: np.ndarray
    off_axis: dict
    time: float

    def table(self) -> str:
        """The comparison as text, a column per model."""
        width = max(18, *(len(label) + 2 for label in self.labels))
        lines = [f"{'mode':<22}" + "".join(f"{label:>{width}}" for label in self.labels)]
        for name, row in zip(self.names, self.eigenvalues):
            lines.append(f"{name:<22.22}" + "".join(f"{e.real:>{width - 8}.3f}{e.imag:>+7.3f}j" for e in row))
        lines.append("")
        for key, ratios in self.off_axis.items():
            lines.append(f"{key + f' at {self.time:g} s':<40}" + "".join(f"{r:>12.3f}" for r in ratios))
        return "\n".join(lines)


def compare_linear(lin_a, lin_b, *others, labels=None, max_frequency: float = 10.0, search_ratio: float = 2.5,
                   time: float = 1.0) -> LinearComparison:
    """Match the named modes of linear models of one condition and compare their
    off-axis responses.

    Parameters
    ----------
    lin_a, lin_b, *others : LinearSystem
        The models; the first one's modes are the rows.
    labels : sequence of str, optional
        One per model; default ("dynamic inflow", "free wake") for two models.
    max_frequency : float
        The rows: the first model's modes with 1e-6 < |λ| ≤ this [rad/s], one per
        complex pair (the heading's zero root left out).
    search_ratio : float
        The other models' eigenvalues are searched up to `search_ratio` · `max_frequency`
        (the free wake moves the UH-60A's regressing flap from 5.4 to 14.7 rad/s in hover).
    time : float
        Of the off-axis ratios [s].

    Returns
    -------
    LinearComparison

    Notes
    -----
    For each row, in order of |λ|, each other model gives its unused eigenvalue of the
    same name (`helidyn.modes`) nearest to the row's, or the nearest of any name if no
    such one is left; NaN when none is left.
    """
    from .modes import modes

    lins = (lin_a, lin_b, *others)
    if labels is None:
        if len(lins) != 2:
            raise AnalysisError(f"labels are needed for {len(lins)} models (one each)")
        labels = ("dynamic inflow", "free wake")
    labels = tuple(str(x) for x in labels)
    if len(labels) != len(lins):
        raise AnalysisError(f"labels must name each of the {len(lins)} models; got {len(labels)}: {labels}")
    if not (max_frequency > 0 and search_ratio >= 1):
        raise AnalysisError(f"max_frequency must be positive and search_ratio at least 1; got {max_frequency!r}, "
                            f"{search_ratio!r}")

    def pick(lin, limit):
        t = modes(lin)
        return [(n, e) for n, e in zip(t.names, t.eigenvalues) if 1e-6 < abs(e) <= limit and e.imag >= 0.0]

    rows = sorted(pick(lin_a, max_frequency), key=lambda ne: abs(ne[1]))
    table = np.full((len(rows), len(lins)), complex("nan"))
    table[:, 0] = [e for _, e in rows]
    for j, lin in enumerate(lins[1:], start=1):
        pool, used = pick(lin, search_ratio * max_frequency), set()
        for k, (name, e) in enumerate(rows):
            free = [(i, n, ev) for i, (n, ev) in enumerate(pool) if i not in used]
            same = [f for f in free if f[1] == name] or free
            if same:
                i, _, ev = min(same, key=lambda f: abs(f[2] - e))
                used.add(i)
                table[k, j] = ev
    off = {"q/p, lateral cyclic": tuple(off_axis_ratio(lin, axis="roll", time=time) for lin in lins),
           "p/q, longitudinal cyclic": tuple(off_axis_ratio(lin, axis="pitch", time=time) for lin in lins)}
    return LinearComparison(labels=labels, names=tuple(n for n, _ in rows), eigenvalues=table, off_axis=off,
                            time=float(time))
