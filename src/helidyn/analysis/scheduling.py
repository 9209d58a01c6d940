"""Gain scheduling over airspeed: state-feedback designs at a grid of speeds, the gains
and the trim interpolated on speed, checked frozen and on the nonlinear model.

A scheduled design (`schedule_designs`) holds, at each design speed V_i, the trim
(states x*_i, pilot controls u*_i) and an LQR state-feedback design with integral action
(`helidyn.analysis.lqr.design_lqr`; by default attitude command / attitude hold on
the reduced rigid-body model of the linearization there). Between the speeds
everything is interpolated linearly in V, as python-control's scheduled state
feedback does (``create_statefbk_iosystem`` with ``gainsched_indices``) and as flight
controls usually are ("linearization scheduling" of a family of designs at
equilibria: Rugh & Shamma, "Research on gain scheduling", Automatica 36, 2000):

    u = u*(V) − K_x(V) (x − x*(V)) − K_z(V) z,    ż = r − C_i (x − x*(V)),

with V the measured airspeed (the scheduling variable), x the fed-back rigid-body
states, z the integrals of the tracked errors and r the commanded change of the
tracked states (φ, θ) from the scheduled trim.

An attitude-hold design does not hold speed: speed is flown through the pitch
attitude. The manoeuvre of `simulate_schedule` closes that outer loop as a pilot
would, θ_cmd = k_V (u − u*(V_ref(t))) on the forward speed u, with k_V = ω_V / g
(ω_V = 0.2 rad/s by default, a quarter or less of the attitude loops' closed-loop
frequencies, 0.6–0.9 rad/s for the UH-60A's default designs; with du/dt ≈ −g θ it is
a first-order speed loop of bandwidth ω_V), so that an acceleration is flown nose down
and the deceleration nose up while the inner loops hold the commanded attitude. The
attitude-hold designs alone leave the speed mode nearly neutral (−0.009 to −0.02 1/s
on the UH-60A), so that `frozen_check` takes the same speed loop when asked.

The designs may also be dynamic controllers whose states mean the same at every speed:
the model-following H∞ loop-shaping design (`design_loop_shaping(reduced,
model_following=True, feedforward_states=SCHEDULED_FEEDFORWARD_STATES)`, on the 8-state
model, ``keep="rigid_body"``), whose states are the reference model's, the design
model's w, v, r along the reference (u held: the trim schedule takes the speed change),
the observer of the shaped plant and the weight W1's (`helidyn.analysis.loop_shaping`,
module notes step 6). Every design's controller (A_c, B_c, C_c, D_c), inputs [r; x − x*], outputs
u − u*, is then interpolated entry by entry:

    ẋ_c = A_c(V) x_c + B_c(V) [r; x − x*(V)],   u = u*(V) + C_c(V) x_c + D_c(V) [r; x − x*(V)],

which for the LQR (x_c = z, A_c = 0, B_c = [I, −C_i], C_c = −K_z, D_c = [0, −K_x]) is
the law above.

Two checks, beyond each design's own margins:

- `frozen_check`: the interpolated gains at speeds between the design speeds, closed
  around the full linear model linearized there (frozen-parameter stability, the
  necessary condition of linearization scheduling);
- `simulate_schedule`: the scheduled controller around the nonlinear model in a speed
  manoeuvre (an acceleration from hover and a deceleration back), against the same
  manoeuvre with one design's gains held at every speed.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .._checks import count as _count, positive as _positive, real as _real
from ..errors import AnalysisError, AnalysisTypeError, SynthesisError
from ..units import STANDARD_GRAVITY as _G
from .design import Design, close_loop
from .design_metrics import slowest_root

__all__ = ["ScheduledDesign", "schedule_designs", "FrozenCheck", "frozen_check", "SpeedProfile",
           "ScheduledResponse", "simulate_schedule", "SPEED_BANDWIDTH"]

#: Default bandwidth of the speed loop flown through pitch attitude [rad/s].
SPEED_BANDWIDTH = 0.2


@dataclass(frozen=True)
class ScheduledDesign:
    """Designs at a grid of airspeeds, interpolated linearly on speed.

    Attributes
    ----------
    speeds : ndarray, shape (n_s,)
        Design airspeeds, increasing [m/s].
    designs : tuple of Design
        One per speed, all with the same fed-back states, tracked states and inputs.
    trims : tuple of TrimResult
        The trim at each speed (same model).
    gains : ndarray, shape (n_s, m, n + n_i)
        LQR: u = −K [x − x*; z] at each speed ([rad] per state unit and per rad s);
        shape (n_s, m, 0) for dynamic controllers.
    controllers : tuple of ndarray
        (A_c, B_c, C_c, D_c) of each design's controller, stacked over the speeds, shapes
        (n_s, n_c, n_c), (n_s, n_c, n_r + n), (n_s, m, n_c), (n_s, m, n_r + n).
    trim_states : ndarray, shape (n_s, n)
        x* of the fed-back states at each speed (ψ = 0).
    trim_controls : ndarray, shape (n_s, m)
        u* of the driven controls at each speed [rad].
    trim_series : ndarray, shape (n_s, n_k, n_states)
        With rotor-state feedback: each trim's rotating-frame state as a Fourier series
        in ψ (`helidyn.analysis.rotor_measurement.trim_series`), from which the
        measured rotor coordinates' trim x*(V, ψ) is taken; shape (0,) without.
    """

    speeds: np.ndarray
    designs: tuple
    trims: tuple
    gains: np.ndarray
    trim_states: np.ndarray
    trim_controls: np.ndarray
    controllers: tuple = ()
    trim_series: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(0), repr=False)

    @property
    def feedback_states(self) -> tuple[str, ...]:
        return self.designs[0].feedback_states

    @property
    def tracked(self) -> tuple[str, ...]:
        return self.designs[0].tracked

    @property
    def inputs(self) -> tuple[str, ...]:
        return self.designs[0].inputs

    @property
    def model(self):
        return self.trims[0].model

    @property
    def rotor_states(self) -> tuple[str, ...]:
        """The fed-back states that are rotor multiblade coordinates (rotor-state
        feedback), not states of the nonlinear model."""
        names = self.model.layout.names
        return tuple(s for s in self.feedback_states if s not in names)

    def gain(self, speed: float) -> np.ndarray:
        """K(V), shape (m, n + n_i), linear in V between the design speeds and held
        beyond them."""
        return _interpolate(self.speeds, self.gains, speed)

    def trim_point(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """(x*(V) (n,), u*(V) (m,)), linear in V between the design speeds, held beyond."""
        return _interpolate(self.speeds, self.trim_states, speed), _interpolate(self.speeds, self.trim_controls, speed)

    def controller_matrices(self, speed: float) -> tuple[np.ndarray, ...]:
        """(A_c, B_c, C_c, D_c)(V), linear in V between the design speeds, held beyond."""
        return tuple(_interpolate(self.speeds, m, speed) for m in self.controllers)

    def design_at(self, speed: float, plant) -> Design:
        """A `Design` whose controller is the one interpolated at V (its matrices entry by
        entry; for an LQR in its integral form that is the law of the module notes with
        K(V)), and K = K(V) for an LQR, on `plant` (the linear model it is evaluated
        with; only its state names are used here)."""
        import control

        template = self.designs[0]
        c = template.controller
        controller = control.ss(*self.controller_matrices(speed), inputs=c.input_labels, outputs=c.output_labels,
                                states=c.state_labels)
        K = self.gain(speed) if template.K.size else template.K
        return dataclasses.replace(template, controller=controller, K=K, plant=plant)


def _interpolate(x: np.ndarray, values: np.ndarray, at: float) -> np.ndarray:
    """Linear interpolation of values (n_s, ...) on the increasing x (n_s ≥ 2,) at
    `at`, held constant outside [x_0, x_last]."""
    lo, hi = float(x[0]), float(x[-1])
    at = min(max(float(at), lo), hi)
    # scalar index arithmetic: called several times per RK4 stage of `simulate_schedule`
    i = min(max(int(x.searchsorted(at, side="right")) - 1, 0), x.size - 2)
    t = (at - float(x[i])) / (float(x[i + 1]) - float(x[i]))
    return (1.0 - t) * values[i] + t * values[i + 1]


def schedule_designs(model, speeds, *, design=None, keep: str = "rigid_body_with_heading", azimuths: int = 4,
                     progress: bool = False) -> ScheduledDesign:
    """Trim, linearize, reduce and design at each airspeed.

    Parameters
    ----------
    model : Model
    speeds : sequence of float
        Design airspeeds [m/s], at least two, increasing, level flight.
    design : callable, optional
        ReducedModel ↦ Design whose states, tracked outputs, inputs and controller
        states are the same at every speed: an LQR design (`design_lqr`, any weights or
        integrals) or the model-following loop-shaping design (`design_loop_shaping`
        with ``model_following=True`` and the controller at full order; with
        ``keep="rigid_body"``). Default:
        ``design_lqr(reduced, integral=("phi", "theta"))`` (Bryson's rule at every
        speed, the same rule, not the same numbers).
    keep : str
        States of the reduced design model (`helidyn.reduce`).
    azimuths : int
        Azimuths of each linearization.
    progress : bool
        A progress bar (tqdm) over the speeds.

    Returns
    -------
    ScheduledDesign

    Raises
    ------
    AnalysisError
        If `speeds` is not an increasing sequence of at least two finite speeds ≥ 0, or
        a design is of neither kind or differs in states, tracked outputs, inputs or
        controller states from the first.
    AnalysisTypeError
        If `model` is not a helidyn Model.
    TrimError
        If a speed does not trim.
    """
    from ..linearize import linearize
    from ..model import Model
    from ..trim import FlightCondition, state_at, trim
    from .lqr import design_lqr
    from .reduction import reduce
    from .rotor_measurement import trim_series

    if not isinstance(model, Model):
        raise AnalysisTypeError(f"model must be a helidyn Model; got {type(model).__name__}")
    speeds = _check_speeds(speeds, schedule=True)
    azimuths = _count("azimuths", azimuths, 1, value_error=AnalysisError, type_error=AnalysisError)
    if design is None:
        def design(reduced):
            return design_lqr(reduced, integral=("phi", "theta"))
    elif not callable(design):
        raise AnalysisTypeError(f"design must be a callable ReducedModel -> Design; got {type(design).__name__}")
    L = model.layout
    designs, trims, x_trim, u_trim = [], [], [], []
    iterator = speeds
    if progress:
        from tqdm.auto import tqdm

        iterator = tqdm(speeds, desc="gain schedule", unit="speed")
    for V in iterator:
        tr = trim(model, FlightCondition(speed=float(V)))
        d = design(reduce(linearize(model, tr, azimuths=azimuths, compare=False), keep=keep))
        _check_design(d, designs[0] if designs else None, float(V))
        y, u = state_at(tr, 0.0)
        designs.append(d)
        trims.append(tr)
        x_trim.append(_trim_states(model, d.feedback_states, y))
        u_trim.append(u[[list(L.inputs).index(s) for s in d.inputs]])
    controllers = tuple(np.array([np.asarray(getattr(d.controller, x), float) for d in designs]) for x in "ABCD")
    rotor = any(s not in L.names for s in designs[0].feedback_states)
    series = np.array([trim_series(tr) for tr in trims]) if rotor else np.zeros(0)
    return ScheduledDesign(speeds=speeds, designs=tuple(designs), trims=tuple(trims),
                           gains=np.array([d.K for d in designs]), trim_states=np.array(x_trim),
                           trim_controls=np.array(u_trim), controllers=controllers, trim_series=series)


def _trim_states(model, names, y: np.ndarray) -> np.ndarray:
    """The trim's value of each fed-back state at ψ = 0: a state of the model, or a
    rotor multiblade coordinate (rotor-state feedback)."""
    from .rotor_measurement import MeasuredSignals

    return MeasuredSignals(model, names).values(y, 0.0)


def _check_speeds(speeds, *, schedule: bool) -> np.ndarray:
    """`speeds` as a float array: finite airspeeds ≥ 0 [m/s]; for a schedule at least two,
    increasing."""
    try:
        v = np.atleast_1d(np.asarray(speeds, dtype=float))
    except (TypeError, ValueError):
        raise AnalysisError(f"speeds must be a sequence of airspeeds [m/s]; got {speeds!r}") from None
    ok = v.ndim == 1 and v.size >= 1 and bool(np.all(np.isfinite(v))) and not np.any(v < 0.0)
    if schedule and not (ok and v.size >= 2 and not np.any(np.diff(v) <= 0.0)):
        raise AnalysisError(f"speeds must be at least two finite, increasing airspeeds >= 0 [m/s]; got {speeds!r}")
    if not ok:
        raise AnalysisError(f"speeds must be finite airspeeds >= 0 [m/s]; got {speeds!r}")
    return v


def _check_fixed_speed(fixed_speed) -> None:
    if fixed_speed is not None and (not _real(fixed_speed) or fixed_speed < 0.0):
        raise AnalysisError(f"fixed_speed must be a finite airspeed >= 0 [m/s]; got {fixed_speed!r}")


def _check_design(d, first, speed: float) -> None:
    schedulable = isinstance(d, Design) and (d.kind == "lqr" or (
        d.kind == "loop-shaping" and d.weights.get("model_following")
        and d.weights["K_inf"]["A"].shape[0] == d.weights["K_inf_full_order"]))
    if not schedulable:
        raise AnalysisError(f"the design at {speed:.4g} m/s is neither an LQR Design (design_lqr) nor a full-order "
                            "model-following loop-shaping design (design_loop_shaping(..., model_following=True)): "
                            "the schedule interpolates controllers whose states mean the same at every speed")

    def structure(x):
        c = x.controller
        return (x.kind, x.feedback_states, x.tracked, x.inputs, x.K.shape, tuple(c.state_labels),
                tuple(c.input_labels))

    if first is not None and structure(d) != structure(first):
        raise AnalysisError(f"the design at {speed:.4g} m/s has other states, tracked outputs, inputs or controller "
                            "states than the first; a schedule interpolates controllers of one structure")


# ---------------------------------------------------------------------------- frozen check
@dataclass(frozen=True)
class FrozenCheck:
    """The interpolated gains closed around full linear models between the design speeds.

    Attributes
    ----------
    speeds : ndarray, shape (n_c,)
        [m/s].
    max_real : ndarray, shape (n_c,)
        Largest real part of the closed-loop eigenvalues on the full linear model at
        each speed [1/s] (< 0: stable), the heading's zero left out where the design
        does not feed it back (`design_metrics.slowest_root`).
    open_loop_max_real : ndarray, shape (n_c,)
        The same of the full model without the controller [1/s].
    """

    speeds: np.ndarray
    max_real: np.ndarray
    open_loop_max_real: np.ndarray

    @property
    def stable(self) -> bool:
        return bool(np.all(self.max_real < 0.0))


def frozen_check(scheduled: ScheduledDesign, speeds, *, fixed_speed: float | None = None,
                 speed_bandwidth: float | None = None, azimuths: int = 4) -> FrozenCheck:
    """Close K(V) around the full linear model at each of `speeds` (trimmed and
    linearized there): frozen-parameter stability of the schedule.

    Parameters
    ----------
    scheduled : ScheduledDesign
    speeds : sequence of float
        Check airspeeds [m/s], typically the midpoints of the design speeds.
    fixed_speed : float, optional
        Use K(`fixed_speed`) at every speed instead (the unscheduled comparison).
    speed_bandwidth : float, optional
        Close the speed loop θ_cmd = (ω_V / g) δu of `simulate_schedule` too, with
        this ω_V [rad/s]; default: the attitude-hold loops alone.
    azimuths : int

    Returns
    -------
    FrozenCheck
    """
    from ..linearize import linearize
    from ..trim import FlightCondition, trim

    if not isinstance(scheduled, ScheduledDesign):
        raise AnalysisTypeError(f"scheduled must be a ScheduledDesign; got {type(scheduled).__name__}")
    speeds = _check_speeds(speeds, schedule=False)
    _check_fixed_speed(fixed_speed)
    azimuths = _count("azimuths", azimuths, 1, value_error=AnalysisError, type_error=AnalysisError)
    k_v = 0.0 if speed_bandwidth is None else _positive("speed_bandwidth", speed_bandwidth, unit=" [rad/s]",
                                                        error=AnalysisError) / _G
    model = scheduled.model
    closed, open_ = [], []
    for V in speeds:
        full = linearize(model, trim(model, FlightCondition(speed=float(V))), azimuths=azimuths, compare=False)
        d = scheduled.design_at(V if fixed_speed is None else fixed_speed, full)
        controller = _with_speed_loop(d.controller, k_v) if k_v else d.controller
        closed.append(slowest_root(close_loop(full, controller, d.inputs).poles()))
        open_.append(float(np.max(np.linalg.eigvals(full.A).real)))
    return FrozenCheck(speeds=speeds, max_real=np.array(closed), open_loop_max_real=np.array(open_))


def _with_speed_loop(controller, k_v: float):
    """The attitude-hold controller with θ_cmd = k_V u added to its pitch command (for the
    LQR: ż_θ = θ_cmd + k_V u − θ), the commands kept as inputs."""
    import control

    B, D = np.array(controller.B, dtype=float), np.array(controller.D, dtype=float)
    ju, jc = controller.input_labels.index("u"), controller.input_labels.index("theta_cmd")
    B[:, ju] += k_v * B[:, jc]
    D[:, ju] += k_v * D[:, jc]
    return control.ss(controller.A, B, controller.C, D, inputs=controller.input_labels,
                      outputs=controller.output_labels, states=controller.state_labels)


# ---------------------------------------------------------------------------- the manoeuvre
@dataclass(frozen=True)
class SpeedProfile:
    """A reference airspeed history: held at `start`, ramped at `acceleration` to
    `target`, held, ramped back, held.

    Attributes
    ----------
    start, target : float
        [m/s].
    acceleration : float
        Magnitude of dV/dt on the ramps [m/s²].
    hold : float
        Duration of each hold [s] (before, between and after the ramps).
    return_leg : bool
        Whether the profile decelerates back to `start`.
    """

    start: float
    target: float
    acceleration: float
    hold: float = 10.0
    return_leg: bool = True

    def __post_init__(self):
        for name in ("start", "target"):
            v = getattr(self, name)
            if not _real(v) or v < 0.0:
                raise AnalysisError(f"{name} must be a finite airspeed >= 0 [m/s]; got {v!r}")
        _positive("acceleration", self.acceleration, unit=" [m/s^2]", error=AnalysisError)
        if not _real(self.hold) or self.hold < 0.0:
            raise AnalysisError(f"hold must be a finite duration >= 0 [s]; got {self.hold!r}")

    @property
    def ramp(self) -> float:
        """Duration of one ramp [s]."""
        return abs(self.target - self.start) / self.acceleration

    @property
    def duration(self) -> float:
        """[s]."""
        return (3.0 if self.return_leg else 2.0) * self.hold + (2.0 if self.return_leg else 1.0) * self.ramp

    def __call__(self, t: float) -> float:
        """V_ref(t) [m/s]."""
        h, T, a, b = self.hold, self.ramp, self.start, self.target
        if t < h:
            return a
        if t < h + T:
            return a + (b - a) * (t - h) / T
        if not self.return_leg or t < 2.0 * h + T:
            return b
        if t < 2.0 * h + 2.0 * T:
            return b + (a - b) * (t - 2.0 * h - T) / T
        return a


@dataclass(frozen=True)
class ScheduledResponse:
    """The nonlinear model flown through a speed profile by a (scheduled) controller.

    Attributes
    ----------
    t : ndarray, shape (n_t,)
        [s].
    reference : ndarray, shape (n_t,)
        V_ref(t) [m/s].
    airspeed : ndarray, shape (n_t,)
        |V| of the airframe [m/s].
    states : ndarray, shape (n_t, n)
        The fed-back states of the nonlinear model (`names`; rotor coordinates of a
        rotor-state feedback left out), averaged over one blade passage.
    scheduled_states : ndarray, shape (n_t, n)
        x*(V) of the same states at the measured airspeed V (the trim the controller
        regulates about; the pitch command of the speed loop comes on top).
    controls : ndarray, shape (n_t, m)
        The driven controls [rad], averaged over one blade passage.
    names, inputs : tuple of str
    """

    t: np.ndarray
    reference: np.ndarray
    airspeed: np.ndarray
    states: np.ndarray
    scheduled_states: np.ndarray
    controls: np.ndarray
    names: tuple
    inputs: tuple

    def peak_error(self, name: str) -> float:
        """max |x − x*(V)| of one fed-back state over the manoeuvre (its units)."""
        j = self.names.index(name)
        return float(np.max(np.abs(self.states[:, j] - self.scheduled_states[:, j])))

    @property
    def peak_speed_error(self) -> float:
        """max |airspeed − V_ref| [m/s]."""
        return float(np.max(np.abs(self.airspeed - self.reference)))

    @property
    def final_speed_error(self) -> float:
        """|airspeed − V_ref| at the end [m/s]."""
        return float(abs(self.airspeed[-1] - self.reference[-1]))


def simulate_schedule(scheduled: ScheduledDesign, profile: SpeedProfile, *, fixed_speed: float | None = None,
                      speed_bandwidth: float = SPEED_BANDWIDTH, steps_per_rev: int = 36) -> ScheduledResponse:
    """The nonlinear model flown through `profile` by the scheduled controller.

    Parameters
    ----------
    scheduled : ScheduledDesign
    profile : SpeedProfile
        The reference airspeed; it must start at a design speed, from whose trim the
        simulation starts (ψ = 0).
    fixed_speed : float, optional
        Hold the gains at K(`fixed_speed`) throughout instead of scheduling them on the
        measured airspeed (the trim x*(V), u*(V) is still scheduled): the unscheduled
        comparison.
    speed_bandwidth : float
        ω_V of the outer speed loop θ_cmd = (ω_V / g)(u − u*(V_ref)) [rad/s] (module
        docstring).
    steps_per_rev : int
        Fixed RK4 steps per rotor revolution.

    Returns
    -------
    ScheduledResponse
        At every RK4 step.

    Raises
    ------
    SynthesisError
        If the closed loop diverges.

    Notes
    -----
    The airspeed V = |(u, v, w)| is taken from the states as they are, with their
    N/rev content; the control rates (θ̇0, θ̇1c, θ̇1s) are held at zero, as in
    `simulate_closed_loop`.
    """
    from ..simulate import _rk4
    from ..trim import state_at
    from .closed_loop import _moving_average
    from .rotor_measurement import MeasuredSignals, trim_at

    if not isinstance(scheduled, ScheduledDesign):
        raise AnalysisTypeError(f"scheduled must be a ScheduledDesign; got {type(scheduled).__name__}")
    if not isinstance(profile, SpeedProfile):
        raise AnalysisTypeError(f"profile must be a SpeedProfile; got {type(profile).__name__}")
    _check_fixed_speed(fixed_speed)
    k_v = _positive("speed_bandwidth", speed_bandwidth, unit=" [rad/s]", error=AnalysisError) / _G
    steps_per_rev = _count("steps_per_rev", steps_per_rev, 4, value_error=AnalysisError, type_error=AnalysisError)
    start = int(np.argmin(np.abs(scheduled.speeds - profile.start)))
    if abs(scheduled.speeds[start] - profile.start) > 1e-9 * max(1.0, profile.start):
        raise AnalysisError(f"profile.start ({profile.start:.4g} m/s) must be one of the design speeds "
                            f"{np.round(scheduled.speeds, 4).tolist()} (the simulation starts from its trim)")
    if "theta" not in scheduled.tracked or "u" not in scheduled.feedback_states:
        raise AnalysisError("the speed manoeuvre commands pitch attitude from the forward speed u; the designs "
                            f"track {scheduled.tracked} and feed back {scheduled.feedback_states}")
    model = scheduled.model
    L = model.layout
    signals = MeasuredSignals(model, scheduled.feedback_states)
    im, jb = signals.body_index, signals.body_slots
    ic = [list(L.inputs).index(s) for s in scheduled.inputs]
    iv = [L.index("u"), L.index("v"), L.index("w")]
    iu, ju = L.index("u"), scheduled.feedback_states.index("u")
    pitch = scheduled.tracked.index("theta")
    ns = L.n_states
    y0, u_base = state_at(scheduled.trims[start], 0.0)
    u_base[4:] = 0.0  # control rates held at zero
    n_c = scheduled.controllers[0].shape[1]
    speeds, u_star = scheduled.speeds, scheduled.trim_states[:, ju]
    held = scheduled.controller_matrices(fixed_speed) if fixed_speed is not None else None

    n_r = len(scheduled.tracked)

    def law(t, y, z):
        V = float(np.linalg.norm(y[iv]))
        Ac, Bc, Cc, Dc = held or scheduled.controller_matrices(V)
        xs, us = scheduled.trim_point(V)
        r = np.zeros(n_r)
        r[pitch] = k_v * (y[iu] - float(_interpolate(speeds, u_star, profile(t))))
        psi = model.omega * t
        # the rotor coordinates are measured about the trim at V and at this azimuth
        y_star = trim_at(_interpolate(speeds, scheduled.trim_series, V), psi) if signals.rotor_names else None
        w = np.concatenate([r, signals.perturbation(y, psi, xs[jb], y_star)])
        u = u_base.copy()
        u[ic] = us + Cc @ z + Dc @ w
        return u, Ac @ z + Bc @ w, xs

    def f(t, x):
        y, z = x[:ns], x[ns:]
        u, zdot, _ = law(t, y, z)
        try:
            ydot = model._rhs(y, u, model.omega * t)
        except (np.linalg.LinAlgError, SystemError, ZeroDivisionError):
            ydot = np.full(ns, np.nan)
        return np.concatenate([ydot, zdot])

    h = 2 * math.pi / model.omega / steps_per_rev
    steps = max(1, int(math.ceil(profile.duration / h - 1e-9)))
    t = np.linspace(0.0, profile.duration, steps + 1)
    sol = _rk4(f, float(profile.duration), np.concatenate([y0, np.zeros(n_c)]), h, t)
    if not sol.success:
        raise SynthesisError(f"the scheduled closed loop diverged at t = {sol.t[-1]:.3g} s "
                             f"(reference {profile(sol.t[-1]):.3g} m/s)")
    Y, Z = sol.y[:ns].T, sol.y[ns:].T
    laws = [law(tk, yk, zk) for tk, yk, zk in zip(t, Y, Z)]
    window = max(1, int(round(steps_per_rev / L.n_blades)))
    return ScheduledResponse(t=t, reference=np.array([profile(tk) for tk in t]),
                             airspeed=_moving_average(np.linalg.norm(Y[:, iv], axis=1)[:, None], window)[:, 0],
                             states=_moving_average(Y[:, im], window),
                             scheduled_states=np.array([w[2][jb] for w in laws]),
                             controls=_moving_average(np.array([w[0][ic] for w in laws]), window),
                             names=signals.body_names, inputs=scheduled.inputs)
