"""A controller design closed around the nonlinear model, against the linear closed loop."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._deprecation import renamed_keywords
from .._checks import count as _count, names as _names, positive as _positive, real as _real
from ..errors import AnalysisError, AnalysisTypeError, SynthesisError
from ..linear_system import LinearSystem
from ..linearize import LinearModel
from .design import Design, evaluate

__all__ = ["ClosedLoopResponse", "simulate_closed_loop"]


@dataclass(frozen=True)
class ClosedLoopResponse:
    """Nonlinear and linear closed-loop responses to a command.

    Attributes
    ----------
    t : ndarray, shape (n_t,)
        [s].
    nonlinear, linear : ndarray, shape (n_t, n_out)
        Perturbations of the `outputs` from trim (nonlinear model, averaged over one
        blade passage; linear closed loop of the full model).
    outputs : tuple of str
    command : dict of str to float
    """

    t: np.ndarray
    nonlinear: np.ndarray
    linear: np.ndarray
    outputs: tuple[str, ...]
    command: dict

    def difference(self, name: str) -> float:
        """max |nonlinear − linear| / max |nonlinear| for one output."""
        j = self.outputs.index(name)
        peak = np.max(np.abs(self.nonlinear[:, j]))
        return float(np.max(np.abs(self.nonlinear[:, j] - self.linear[:, j])) / max(peak, 1e-300))


@renamed_keywords(trim="trim_result")
def simulate_closed_loop(design: Design, trim_result, full: LinearModel, command: dict, *, t_end: float = 3.0,
                         steps_per_rev: int = 72, outputs=("p", "q", "r", "phi", "theta")) -> ClosedLoopResponse:
    """Step command from trim: the controller around the nonlinear model and around the
    full linear model.

    Parameters
    ----------
    design : Design
        State-feedback designs (LQR, H∞ LMI) measure the rigid-body states (and, with
        rotor-state feedback, the blade modes' multiblade coordinates, taken from the
        blades' states at each instant); output feedback (H∞ slycot) the tracked
        outputs.
    trim_result : TrimResult
        The trim (keyword ``trim=`` is deprecated).
    full : LinearModel
        Linearization of the same trim (for the linear prediction).
    command : dict of str to float
        Step commands, e.g. {"phi": 0.02} [rad].
    t_end : float
        [s].
    steps_per_rev : int
        RK4 steps per rotor revolution (at most; the step divides `t_end` evenly).
    outputs : sequence of str
        States compared.

    Returns
    -------
    ClosedLoopResponse
        At the RK4 steps: n_t = n + 1 times from 0 to `t_end` [s], n = ⌈t_end / h⌉,
        h = 2π/(Ω `steps_per_rev`).

    Raises
    ------
    SynthesisError
        If the nonlinear closed loop diverges (a `RuntimeError`).
    AnalysisError, AnalysisTypeError
        If an argument is of the wrong type or out of its range: a command for an
        output the design does not track, a non-finite command, `t_end` <= 0, ...

    Notes
    -----
    Fixed-step RK4 (`helidyn.simulate`) on the model and controller states together.
    The nonlinear outputs are averaged over one blade passage before comparison (the
    averaged linear model has no Nb/rev content).
    """
    from ..simulate import _rk4
    from ..trim import TrimResult

    for name, value, cls in (("design", design, Design), ("trim_result", trim_result, TrimResult),
                             ("full", full, LinearSystem)):
        if not isinstance(value, cls):
            raise AnalysisTypeError(f"{name} must be a helidyn {cls.__name__}; got {type(value).__name__}")
    tracked = [s[:-4] for s in _commands(design.controller)]
    if not isinstance(command, dict):
        raise AnalysisTypeError(f"command must be a dict of tracked output to step [rad], e.g. {{'phi': 0.02}}; "
                                f"got {type(command).__name__}")
    _names("command", tuple(command), tracked, "tracked output", error=AnalysisError)
    bad = {k: v for k, v in command.items() if not _real(v)}
    if bad:
        raise AnalysisError(f"command steps must be finite numbers [rad]; got {bad}")
    t_end = _positive("t_end", t_end, unit=" [s]", error=AnalysisError)
    steps_per_rev = _count("steps_per_rev", steps_per_rev, 1, value_error=AnalysisError, type_error=AnalysisError)
    model = trim_result.model
    L = model.layout
    outputs = _names("outputs", outputs, L.names, "state", error=AnalysisError, allow_empty=False)
    r = np.array([command.get(s[:-4], 0.0) for s in _commands(design.controller)])
    f, x0, y_trim = _closed_loop_rhs(design, trim_result, r)
    h_max = 2 * math.pi / model.omega / steps_per_rev
    n = max(1, int(math.ceil(t_end / h_max - 1e-9)))
    t = np.linspace(0.0, t_end, n + 1)  # the steps of `_rk4`
    sol = _rk4(f, float(t_end), x0, h_max, t)
    if not sol.success:
        raise SynthesisError(f"closed-loop simulation diverged at t = {sol.t[-1]:.3g} s")
    io = [L.index(s) for s in outputs]
    nonlinear = sol.y[io].T - y_trim[io]
    window = max(1, int(round(steps_per_rev / L.n_blades)))
    return ClosedLoopResponse(t=t, nonlinear=_moving_average(nonlinear, window),
                              linear=_linear_response(design, full, r, t, outputs), outputs=tuple(outputs),
                              command=dict(command))


def _commands(controller) -> list:
    """The controller's command inputs (``<output>_cmd``), in order."""
    return [s for s in controller.input_labels if s.endswith("_cmd")]


def _closed_loop_rhs(design: Design, trim_result, r: np.ndarray):
    """ẋ = f(t, x) of the nonlinear model and the controller, x = [y; x_K].

    Returns
    -------
    f : callable
        (t [s], x shape (n_states + n_K,)) ↦ ẋ, same shape.
    x0 : ndarray, shape (n_states + n_K,)
        The trim, controller states zero.
    y_trim : ndarray, shape (n_states,)
    """
    from ..trim import state_at
    from .rotor_measurement import MeasuredSignals, trim_at, trim_series

    model = trim_result.model
    L = model.layout
    Kc = design.controller
    meas = [s for s in Kc.input_labels if not s.endswith("_cmd")]
    y_trim, u_trim = state_at(trim_result, 0.0)
    signals = MeasuredSignals(model, meas)
    body_trim = y_trim[signals.body_index]
    coefficients = trim_series(trim_result) if signals.rotor_names else None  # the periodic trim, for the rotor
    ic = [list(L.inputs).index(s) for s in design.inputs]
    Ak, Bk, Ck, Dk = (np.asarray(x, float) for x in (Kc.A, Kc.B, Kc.C, Kc.D))
    omega = model.omega
    ns = L.n_states

    def f(ti, x):
        y, xk = x[:ns], x[ns:]
        psi = omega * ti
        trim_state = trim_at(coefficients, psi) if coefficients is not None else None
        e_in = np.concatenate([r, signals.perturbation(y, psi, body_trim, trim_state)])
        u = u_trim.copy()
        u[ic] += Ck @ xk + Dk @ e_in
        try:
            ydot = model._rhs(y, u, omega * ti)  # a runaway state: non-finite, and the integrator stops
        except (np.linalg.LinAlgError, SystemError, ZeroDivisionError):
            ydot = np.full(ns, np.nan)
        return np.concatenate([ydot, Ak @ xk + Bk @ e_in])

    return f, np.concatenate([y_trim, np.zeros(Ak.shape[0])]), y_trim


def _moving_average(x: np.ndarray, window: int) -> np.ndarray:
    """Centred moving average of each column of x, shape (n_t, k), over `window`
    samples, the ends padded with the end values."""
    kernel = np.ones(window) / window
    pad = (window // 2, window - 1 - window // 2)
    return np.array([np.convolve(np.pad(c, pad, mode="edge"), kernel, mode="valid") for c in x.T]).T


def _linear_response(design: Design, full: LinearModel, r: np.ndarray, t: np.ndarray, outputs) -> np.ndarray:
    """The design closed around `full`, step commands r from t = 0: `outputs` at t,
    shape (n_t, n_out)."""
    import control

    cl = evaluate(design, full)
    resp = control.forced_response(cl, T=t, U=np.outer(r, np.ones_like(t)))
    names = list(cl.output_labels)
    return np.array([resp.outputs[names.index(s)] for s in outputs]).T
