"""The free wake inside trim and linearization (Theodore 2000, Fig. 3.4, the outer loop).

Trim with the wake (Theodore 2000, Fig. 3.4): trim the aircraft with the inflow it
has, solve the free wake of that trim with its circulation loop (`solve_wake`), give
the trim the wake's inflow at the blade elements, and trim again, until the trimmed
controls stop changing. The wake's inflow enters the model as a prescribed element
inflow on top of the Pitt–Peters states (`helidyn.physics.inflow.ElementInflow`):

    λ(r, ψ_b) = λ_PP(ν; r, ψ_b) + [λ_wake(r, ψ_b) − λ_PP(ν*; r, ψ_b)]
                + Σ_k (ω_k − ω_k*) ∂λ_wake/∂ω_k (r, ψ_b)

with ν* the trim's Pitt–Peters states, ω = (tip-path-plane pitch rate, roll rate)/Ω
and ω* the trim's. At the trim the bracket makes the total inflow the wake's own
(filtered to the trim's harmonics). Away from it, in linearization and simulation:

* the Pitt–Peters states carry the inflow's response to the rotor loads (thrust, roll
  and pitch moment) with their apparent-mass lag, as they do without the wake;
* the last term is the wake's distortion under a tip-path-plane rate, from wakes
  solved at the trim's body rates ± a step with the bound circulation held at the
  trim's (geometry alone: the load part is already in Pitt–Peters); quasi-steady, as
  Keller's K_R (Keller, JAHS 41(4), 1996) but distributed over the disc and computed
  rather than assumed;
* the nonuniform part of the trim's wake inflow stays frozen (a periodic function of
  the blade azimuth).

The linear model therefore keeps the three inflow states; its free-wake content is
the trim point (controls, blade motion and loads with the wake's inflow) and the
rate distortion. Not included: the change of the wake's nonuniform inflow with the
flight speed, climb rate or loading (the wake would have to be solved for every
perturbation), and the lag with which a real wake distorts (the convection time of
the near wake).

Where it converges (UH-60A, 16,000 lb, sea level). Hover: five or six wake
solutions with the inflow over-relaxed by 1.5 (eight without), 15 s on the 15° grid
with 3 turns, 57–80 s on the 10° grid with 4 turns. Forward flight, with
`helidyn.wake.forward_flight_wake_options(model, core=1.0)` (15°, 3 turns, a
one-chord numerical wake core): 80 kt and 120 kt in five wake solutions, 24 s each,
and μ = 0.2 in seven (the over-relaxed loop overshoots at the wake's noise of about
0.02° and falls back to plain substitution). With
the 0.4- or 0.6-chord core of those options the first wake converges but the wake of
the re-trimmed aircraft (lateral cyclic moved by 0.58°) stalls in its first relaxation
pass (RMS(Δr)/R 4e-3 to 9e-3 after 500 iterations), as the wake of the Pitt–Peters trim
at μ = 0.19 already does. At 40 kt (μ = 0.094), where the tip vortices stay close to
the disc, the first wake stalls at 7e-4 with the one-chord core and the third with 1.5
chords; with two chords (``core=2.0``) the loop settles in six solutions (14 s), a
heavy smoothing of the blade–vortex passages. With the physical 0.1-chord core
(`helidyn.wake.physical_core_wake_options`, 15°, two free and two far-wake turns; the
report's settings from μ = 0.18, `helidyn.wake.trim_wake_options`): 80 kt in six wake
solutions (60 s) and 120 kt in five (16 s); at 60 and 70 kt every wake converges but
the loop does not settle in eight, and at 40 kt the re-trimmed aircraft's wake does not
converge. Where a wake does not converge, `trim_with_wake` raises
`WakeConvergenceError` naming the wake solution.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..physics.inflow import ElementInflow, fourier_basis
from ..trim import FlightCondition, TrimError, TrimResult, state_at, trim
from .relaxation import WakeConvergenceError
from .solution import WakeSolution
from .solve import solve_wake

__all__ = ["WakeTrimError", "WakeTrimResult", "trim_with_wake", "wake_inflow_coefficients", "wake_rate_coefficients",
           "pitt_peters_coefficients"]

#: Below this advance ratio `trim_with_wake` warm-starts each later wake solution from the
#: previous one (hover, where the loop's wakes differ smoothly; see its docstring).
WARM_START_ADVANCE_RATIO = 0.01


def wake_inflow_coefficients(solution: WakeSolution, harmonics: int) -> np.ndarray:
    """Fourier coefficients over the blade azimuth of the wake's inflow at each element.

    Parameters
    ----------
    solution : WakeSolution
        Its `inflow` (n_ψ, n_a) on the reference blade over `psi` (uniform over one
        revolution).
    harmonics : int
        Nh, the highest harmonic kept (2 Nh + 1 ≤ n_ψ).

    Returns
    -------
    ndarray, shape (1 + 2 Nh, n_a)
        [c0, c1c, c1s, …] in `fourier_basis` order, positive down, over ΩR.
    """
    psi = np.asarray(solution.psi)
    if 2 * harmonics + 1 > psi.size:
        raise ValueError(f"{harmonics} harmonics need at least {2 * harmonics + 1} wake azimuths; the wake has {psi.size}")
    basis = fourier_basis(psi, harmonics)
    coef, *_ = np.linalg.lstsq(basis, np.asarray(solution.inflow), rcond=None)
    return coef


def pitt_peters_coefficients(model, nu, harmonics: int) -> np.ndarray:
    """The linear inflow λ0 + r̄(λs sin ψ + λc cos ψ) of states `nu` as Fourier
    coefficients over the blade azimuth, shape (1 + 2 Nh, n_a) (uniform inflow: λ0)."""
    rm = model.rotor
    nu = np.asarray(nu, dtype=float)
    coef = np.zeros((1 + 2 * harmonics, rm.ra.size))
    coef[0] = nu[0]
    if nu.size == 3 and harmonics >= 1:
        rbar = rm.ra / rm.radius
        coef[1] = rbar * nu[2]
        coef[2] = rbar * nu[1]
    return coef


def _tpp_per_body_rate(model) -> np.ndarray:
    """M (2, 2): tip-path-plane (pitch, roll) rate over Ω per unit body (p, q) [s],
    the shaft part of `helidyn.physics.rotor.tip_path_plane_rates` for a steady rate."""
    rm = model.rotor
    out = np.zeros((2, 2))
    for j in range(2):
        e = np.zeros(3)
        e[j] = 1.0
        w_s = rm.body_to_shaft @ (e * rm.mirror.axial)
        out[:, j] = [w_s[1] / rm.omega, -w_s[0] / rm.omega]
    return out


def _trim_rates(trim_result: TrimResult) -> np.ndarray:
    y, _ = state_at(trim_result, 0.0)
    return np.array(y[3:6], dtype=float)


def _steady_pitt_peters(model, trim_result: TrimResult, solution: WakeSolution) -> np.ndarray:
    """The Pitt–Peters (or uniform) inflow states in steady equilibrium with the loads of
    a wake solution, ν = L V⁻¹ (C_T, −C_L, −C_M), with L and V of the trim."""
    from ..physics.inflow import mass_flow, pitt_peters_L

    y, u = state_at(trim_result, 0.0)
    loads = model.evaluate(y, u, 0.0).rotor
    nu0 = np.array([trim_result[n] for n in model.layout.inflow_names])
    mu_c, mu_s = float(loads.mu_c), float(loads.mu_s)
    lam = float(loads.lambda_free) + nu0[0]
    vt, vm = mass_flow(math.hypot(mu_c, mu_s), lam, nu0[0])
    ct, cl, cm = solution.thrust_coefficient, *solution.moment_coefficients
    if nu0.size == 1:
        return np.array([ct / (2.0 * vt)])
    return pitt_peters_L(mu_c, lam, mu_s) @ (np.array([ct, -cl, -cm]) / np.array([vt, vm, vm]))


def wake_rate_coefficients(model, trim_result: TrimResult, *, step: float = 0.1, harmonics: int | None = None,
                           circulation: str = "held", progress: bool = False, **wake_options) -> np.ndarray:
    """Change of the wake's element inflow per unit tip-path-plane pitch and roll rate.

    Wakes are solved at the trim's body rates ± `step` in p and in q, and the central
    differences are mapped to tip-path-plane rates over Ω. Two forms:

    * ``circulation="held"`` (default): the bound circulation held at the trim's
      (``circulation_loop=False``; the blade loads keep the trim's state), so only the
      wake geometry responds, through the maneuver term −ω × r; the response of the
      inflow to the loads is left to the Pitt–Peters states.
    * ``circulation="loop"``: the circulation loop on (blade motion held), less the
      steady Pitt–Peters inflow of the same loads (`_steady_pitt_peters`): the
      derivative of the wake's correction to Pitt–Peters, geometry and load response
      together. UH-60A hover, 10° grid, fitted pitch K over the disc: 0.33 against 0.13
      held (the wake alone 0.21, its loads' Pitt–Peters part −0.12).

    Parameters
    ----------
    model : Model
        With the trim's element inflow, so that the held circulation is the wake's.
    trim_result : TrimResult
    step : float
        Body-rate step [rad/s]; large enough that the geometry change stands above the
        wake's convergence tolerance (an estimate for the UH-60A: at 0.1 rad/s the
        maneuver velocity q r at the tip is 0.8 m/s, which displaces a filament by
        about 2 % of R over its first turn, against the 1e-4 R tolerance).
    harmonics : int, optional
        Nh of the result; default the trim's.
    **wake_options
        Passed to `solve_wake`. Without an `element_core_radius` the blade elements see
        the free vortices with a one-chord vortex–blade interaction core: in hover the
        previous blade's tip vortex passes 0.02 R below the element at 0.915 R, and
        with the wake's own 0.1-chord core the derivative there is −17 per unit pitch
        rate (ten times the rest of the blade, of either sign along the span) and
        turns the disc's fitted pitch distortion to −1.7; with the one-chord core it is
        +0.13, of Keller's sign (UH-60A, 10° grid, 4 turns).

    Returns
    -------
    ndarray, shape (2, 1 + 2 Nh, n_a)
        ∂c_n(r)/∂ω_k for ω = (pitch, roll) rate over Ω, in `ElementInflow` order.
    """
    if circulation not in ("held", "loop"):
        raise ValueError(f"circulation must be 'held' or 'loop'; got {circulation!r}")
    nh = trim_result.harmonics if harmonics is None else int(harmonics)
    options = dict(wake_options)
    options["circulation_loop"] = circulation == "loop"
    # the loop starts from the Pitt–Peters inflow, as in `trim_with_wake`
    wake_model = model.with_element_inflow(None) if circulation == "loop" else model
    if options.get("element_core_radius") is None:
        options["element_core_radius"] = float(np.mean(model.rotor.chord))
    r0 = _trim_rates(trim_result)
    d_body = []
    for j in range(2):
        coefs = []
        for sign in (1.0, -1.0):
            rates = r0.copy()
            rates[j] += sign * step
            ws = solve_wake(wake_model, trim_result, rates=rates, progress=progress, **options)
            coef = wake_inflow_coefficients(ws, nh)
            if circulation == "loop":
                coef = coef - pitt_peters_coefficients(model, _steady_pitt_peters(model, trim_result, ws), nh)
            coefs.append(coef)
        d_body.append((coefs[0] - coefs[1]) / (2.0 * step))
    d_body = np.stack(d_body, axis=-1)  # (nc, n_a, 2): per body (p, q)
    d_tpp = d_body @ np.linalg.inv(_tpp_per_body_rate(model))  # per tip-path-plane (pitch, roll)
    return np.moveaxis(d_tpp, -1, 0)


@dataclass(frozen=True)
class WakeTrimResult:
    """A trim with the free wake's inflow (picklable).

    Attributes
    ----------
    trim : TrimResult
        The converged trim; ``trim.model`` carries the wake's `ElementInflow` and is
        the model to linearize or simulate.
    wake : WakeSolution
        The wake of that trim (circulation loop converged).
    element_inflow : ElementInflow
        The wake's correction to Pitt–Peters, with its rate distortion.
    controls : ndarray, shape (n_it + 1, 4)
        θ0, θ1c, θ1s, θt [rad] of the trim without the wake (row 0) and after each
        wake iteration.
    control_change : ndarray, shape (n_it,)
        Largest change of the four controls per iteration [rad].
    thrust_coefficient : ndarray, shape (n_it,)
        C_T of each iteration's wake.
    elapsed : float
        Wall time [s].
    options : dict
        Wake options used.
    """

    trim: TrimResult = field(repr=False)
    wake: WakeSolution = field(repr=False)
    element_inflow: ElementInflow = field(repr=False)
    controls: np.ndarray
    control_change: np.ndarray
    thrust_coefficient: np.ndarray
    elapsed: float
    options: dict = field(repr=False)

    @property
    def model(self):
        """The model with the wake's element inflow."""
        return self.trim.model

    @property
    def iterations(self) -> int:
        return int(self.control_change.size)

    def summary(self) -> str:
        """The wake's grid and core, and the controls without and with the wake, in degrees."""
        names = ("theta_0", "theta_1c", "theta_1s", "theta_t")
        d0, d1 = np.degrees(self.controls[0]), np.degrees(self.controls[-1])
        rows = [f"{n:9s} {a:8.3f} -> {b:8.3f} deg" for n, a, b in zip(names, d0, d1)]
        return (f"trim with free wake: {self.iterations} wake iterations, last control change "
                f"{math.degrees(self.control_change[-1]):.4f} deg, {self.elapsed:.1f} s\n{self._wake_line()}\n"
                + "\n".join(rows))

    def _wake_line(self) -> str:
        """The wake's grid, turns and initial core [chords] in words."""
        o = self.wake.options
        chord = float(np.mean(self.trim.model.rotor.chord))
        free = int(o["turns"]) - int(o["far_turns"])
        line = (f"wake: {math.degrees(o['dpsi']):g} deg grid, {free} free + {o['far_turns']} far-wake turns, "
                f"initial core {o['initial_core_radius'] / chord:.2g} chord")
        if o.get("vortex_merging"):
            line += ", vortex merging"
        if self.wake.march_start is not None:
            line += f", marched {self.wake.march_start} revolutions"
        return line


class WakeTrimError(TrimError):
    """The trim–wake loop did not settle; the message gives the control changes."""


def trim_with_wake(model, condition: FlightCondition, *, harmonics: int = 4, tolerance: float = math.radians(0.01),
                   max_wake_solutions: int = 8, inflow_relaxation: float = 1.5, rate_distortion: bool = True,
                   rate_step: float = 0.1, rate_circulation: str = "held", initial: TrimResult | None = None,
                   warm_start: bool | None = None, progress: bool = True,
                   **wake_options) -> WakeTrimResult:
    """Trim with the free wake's inflow (Theodore 2000, Fig. 3.4), and its rate distortion.

    Parameters
    ----------
    model : Model
        Pitt–Peters or uniform inflow, identical blades; an element inflow it already
        has is replaced.
    condition : FlightCondition
    harmonics : int
        Nh of the trim and of the wake inflow it is given.
    tolerance : float
        The loop ends when no control changes by more than this between iterations
        [rad]; default 0.01°.
    max_wake_solutions : int
        Wake solutions allowed in the loop.
    inflow_relaxation : float
        Relaxation ω of the element inflow between iterations, c ← c + ω (c_wake − c)
        (1: plain substitution; above 1 over-relaxes the slowly converging loop). When
        the control change grows from one iteration to the next, ω drops to 1, then by
        0.7 per growth down to 0.5.
    rate_distortion : bool
        Add the wake's distortion under tip-path-plane rates (`wake_rate_coefficients`),
        then trim once more.
    rate_step : float
        Body-rate step of that derivative [rad/s].
    rate_circulation : {"held", "loop"}
        The form of that derivative (`wake_rate_coefficients`).
    initial : TrimResult, optional
        The trim without the wake, if already computed.
    warm_start : bool, optional
        Start each wake solution after the first from the previous one's geometry and
        bound circulation (`solve_wake`'s ``warm_start``). Default: in hover (advance
        ratio below `WARM_START_ADVANCE_RATIO`), where it takes the loop's later wake
        solutions from about 195 to 17–62 relaxation iterations each (UH-60A, 15°,
        3 turns: 28.9 → 12.6 s, the same controls within the loop's tolerance), and
        not in forward flight, where it keeps the loop from settling.
    progress : bool
        Progress bars of the wake solutions.
    **wake_options
        Passed to `solve_wake` (forward flight needs
        `helidyn.wake.forward_flight_wake_options`).

    Raises
    ------
    WakeTrimError
        If the controls still change by more than `tolerance` after `max_wake_solutions`.
    TrimError, WakeConvergenceError
        From the trims and wakes inside the loop.
    ValueError, TypeError
        If an argument is of the wrong type or out of its range (the message names it).
    """
    from .._checks import count, positive
    from ..model import Model

    if not isinstance(model, Model):
        raise TypeError(f"model must be a helidyn.Model; got {type(model).__name__}")
    if not isinstance(condition, FlightCondition):
        raise TypeError(f"condition must be a helidyn.FlightCondition; got {type(condition).__name__}")
    if initial is not None and not isinstance(initial, TrimResult):
        raise TypeError(f"initial must be a helidyn.TrimResult or None; got {type(initial).__name__}")
    count("harmonics", harmonics, 1)
    count("max_wake_solutions", max_wake_solutions, 1)
    positive("tolerance", tolerance, unit=" [rad]")
    positive("rate_step", rate_step)
    if model.dissimilar:
        raise ValueError("trim_with_wake needs identical blades (the wake is solved for blade 1 and repeated)")
    if not (isinstance(inflow_relaxation, (int, float)) and 0.0 < inflow_relaxation < 2.0):
        raise ValueError(f"inflow_relaxation must be in (0, 2); got {inflow_relaxation!r}")
    if warm_start not in (None, True, False):
        raise TypeError(f"warm_start must be True, False or None; got {warm_start!r}")
    if warm_start is None:
        warm_start = condition.speed < WARM_START_ADVANCE_RATIO * model.omega * model.rotor.radius
    t0 = time.perf_counter()
    base = model.with_element_inflow(None) if model.element_inflow is not None else model
    rm = base.rotor
    tr = initial if initial is not None else trim(base, condition, harmonics=harmonics)
    if tr.model.element_inflow is not None:
        raise ValueError("initial must be a trim of the model without an element inflow")
    names = ("theta_0", "theta_1c", "theta_1s", "theta_t")
    controls = [np.array([tr[n] for n in names])]
    changes, cts = [], []
    coef = None
    current = base
    ref = _tpp_per_body_rate(base) @ _trim_rates(tr)[:2]
    source = f"free wake of {base.aircraft.name} at {condition.speed:.2f} m/s"
    ws = None
    relax = float(inflow_relaxation)
    for it in range(1, max_wake_solutions + 1):
        try:
            # in forward flight the circulation loop starts from the Pitt–Peters inflow of
            # this trim (the model without the element inflow): started from the wake's own
            # inflow, the tip elements carry the previous blade's vortex-driven peak of
            # circulation, the roll-up takes its tip vortex from them, and the relaxation
            # diverges (UH-60A at μ = 0.2, second wake solution); in hover the previous
            # wake is the better start (`warm_start`)
            ws = solve_wake(base, tr, progress=progress, warm_start=ws if warm_start else None, **wake_options)
        except WakeConvergenceError as err:
            raise WakeConvergenceError(f"trim with free wake, wake solution {it} (control changes so far "
                                       f"{', '.join(f'{math.degrees(c):.4f}' for c in changes) or 'none'} deg): {err}",
                                       err.rms_history) from None
        cts.append(ws.thrust_coefficient)
        nu = [tr[n] for n in base.layout.inflow_names]
        target = wake_inflow_coefficients(ws, harmonics) - pitt_peters_coefficients(base, nu, harmonics)
        coef = target if coef is None else coef + relax * (target - coef)
        current = base.with_element_inflow(ElementInflow(radii=rm.ra, coefficients=coef, reference_rates=ref,
                                                         source=source))
        tr = trim(current, condition, harmonics=harmonics, initial=tr)
        controls.append(np.array([tr[n] for n in names]))
        changes.append(float(np.max(np.abs(controls[-1] - controls[-2]))))
        if changes[-1] < tolerance:
            break
        if len(changes) > 1 and changes[-1] > changes[-2]:
            # the loop is at the wake's noise or overshoots: relax less from here on
            # (UH-60A at μ = 0.2: 1.5 grows from 0.014° to 0.05° per iteration, 1.0 settles)
            relax = max(0.5, min(relax, 1.0) * (0.7 if relax <= 1.0 else 1.0))
    else:
        raise WakeTrimError(
            f"{base.aircraft.name} trim with free wake at {condition.speed:.2f} m/s did not settle in "
            f"{max_wake_solutions} wake solutions: control changes "
            f"{', '.join(f'{math.degrees(c):.4f}' for c in changes)} deg (tolerance {math.degrees(tolerance):.4f} deg)")
    rate = None
    if rate_distortion:
        rate = wake_rate_coefficients(current, tr, step=rate_step, harmonics=harmonics, circulation=rate_circulation,
                                      progress=progress, **wake_options)
        current = base.with_element_inflow(ElementInflow(radii=rm.ra, coefficients=coef, rate_coefficients=rate,
                                                         reference_rates=ref, source=source))
        tr = trim(current, condition, harmonics=harmonics, initial=tr)
    options = dict(wake_options, rate_distortion=rate_distortion, rate_step=rate_step,
                   rate_circulation=rate_circulation, inflow_relaxation=inflow_relaxation)
    return WakeTrimResult(trim=tr, wake=ws, element_inflow=current.element_inflow, controls=np.array(controls),
                          control_change=np.array(changes), thrust_coefficient=np.array(cts),
                          elapsed=time.perf_counter() - t0, options=options)
