"""Linear-quadratic regulator with integral action (python-control `lqr`).

The design model's states are fed back (a full or reduced model), with optional
integral action on chosen states (attitude command: φ, θ; rate command: p, q, r): the
augmented state ż = r − C_i x, u = −K [x; z] = −K_x x − K_z z. The command r enters
either through the integrators alone (``command="integral"``: the response is as slow
as the integral loop) or also as the set-point of the tracked states
(``command="error"``, the servo form: u = −K_x (x − C_iᵀ r) − K_z z; Franklin, Powell &
Emami-Naeini, *Feedback Control of Dynamic Systems*, §7.9). Both have the integrators'
exact DC gain on any plant the loop keeps stable; the servo form adds a feedthrough
from the command that makes the response as fast as the state-feedback loop.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import names as _names, positive as _positive
from ..errors import AnalysisError, AnalysisTypeError
from ..linear_system import LinearSystem
from ..linearize import LinearModel
from .design import Design, frequency_response, loop_margins, plant_matrices
from .reduction import PILOT_INPUTS

__all__ = ["design_lqr", "BRYSON", "LQR_CONTROL_SCALE"]

#: Bryson's-rule scales for the default LQR weights: velocities [m/s], rates [rad/s],
#: attitudes [rad], integrals of attitude [rad s], controls [rad].
BRYSON = {"u": 1.0, "v": 1.0, "w": 1.0, "p": 0.1, "q": 0.1, "r": 0.1, "phi": 0.05, "theta": 0.05, "psi": 0.1}
#: Control scale of the default LQR weight R = I/s² [rad]: 0.01 rad keeps the loop gain
#: low at the rotor frequencies the reduced model does not have (on the UH-60A, 0.05 rad
#: destabilises the regressing lag mode of the full model in hover, 4.8 ± 37.6j 1/s).
LQR_CONTROL_SCALE = 0.01


def design_lqr(lin: LinearModel, *, Q=None, R=None, integral=("phi", "theta"), feedback=None,
               inputs=PILOT_INPUTS, integral_scale: float = 0.05, command: str = "integral") -> Design:
    """Linear-quadratic regulator with integral action.

    Parameters
    ----------
    lin : LinearModel or ReducedModel
        Design model (its states are the feedback, unless `feedback` is given).
    Q, R : ndarray, optional
        Weights on [x_feedback; z], shape (n + n_i, n + n_i), and on the controls,
        shape (m, m). Default Bryson's rule: Q = diag(1/x_max²) with `BRYSON` scales
        (integrals 1/`integral_scale`² [rad s]), R = I/`LQR_CONTROL_SCALE`².
    integral : sequence of str or None
        States whose commands are tracked with integral action (attitude command:
        ("phi", "theta"); rate command: ("p", "q", "r")).
    feedback : sequence of str, optional
        States fed back (default: all states of `lin`; must be all of them for a
        reduced model, which is how LQR is posed).
    inputs : sequence of str
        Controls used.
    integral_scale : float
        Bryson scale of the integrals [rad s].
    command : {"integral", "error"}
        How the command enters (module notes): through the integrators only, or also
        as the tracked states' set-point (the servo form).

    Returns
    -------
    Design
        ``kind="lqr"``; ``K`` shape (m, n + n_i), u = −K [x; z].

    Raises
    ------
    AnalysisError
        If `feedback` is not every state of `lin`, a name in `integral`, `feedback`
        or `inputs` is not the model's, `integral_scale` is not a positive number, or
        `Q` or `R` has the wrong shape or non-finite entries, or `command` is not one
        of its choices (a `ValueError`).
    AnalysisTypeError
        If `lin` is not a linear model (a `TypeError`).
    """
    import control

    if not isinstance(lin, LinearSystem):
        raise AnalysisTypeError(f"lin must be a helidyn linear model (LinearModel, ReducedModel); got "
                                f"{type(lin).__name__}")
    inputs = _names("inputs", inputs, lin.inputs, "input", error=AnalysisError, allow_empty=False)
    integral = _names("integral", integral, lin.states, "state", error=AnalysisError)
    if feedback is not None:
        feedback = _names("feedback", feedback, lin.states, "state", error=AnalysisError)
    integral_scale = _positive("integral_scale", integral_scale, unit=" [rad s]", error=AnalysisError)
    if command not in ("integral", "error"):
        raise AnalysisError(f"command must be 'integral' or 'error'; got {command!r}")
    A, B = plant_matrices(lin, inputs)
    n, m = B.shape
    fb = list(lin.states) if feedback is None else list(feedback)
    if len(fb) != n:
        raise AnalysisError("LQR feeds back every state of the design model; reduce the model first "
                                  f"(helidyn.reduce) to feed back only {fb}")
    Ci = np.eye(n)[[lin.states.index(s) for s in integral]]
    Aa, Ba = _augment(A, B, Ci)
    Q, R = _default_weights(lin.states, integral, m, Q, R, integral_scale)
    K, _, _ = control.lqr(Aa, Ba, Q, R)
    K = np.asarray(K)
    Acl = Aa - Ba @ K
    margins = loop_margins(lambda w: _state_feedback_loop(Aa, Ba, K, w), inputs)
    servo = command == "error"
    return Design(kind="lqr", controller=_controller(lin.states, integral, inputs, Ci, K, servo),
                  closed_loop=_closed_loop(lin.states, integral, inputs, Acl, Ba, K, Ci, servo),
                  closed_loop_eigenvalues=np.linalg.eigvals(Acl),
                  margins=margins, gamma=math.nan, gamma_output_feedback=math.nan, K=K,
                  feedback_states=tuple(lin.states), tracked=integral, inputs=tuple(inputs),
                  weights={"Q": Q, "R": R, "command": command}, plant=lin)


def _augment(A: np.ndarray, B: np.ndarray, Ci: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The plant with the integrals ż = r − C_i x appended: Aa (n + n_i, n + n_i),
    Ba (n + n_i, m)."""
    n, m = B.shape
    ni = Ci.shape[0]
    Aa = np.block([[A, np.zeros((n, ni))], [-Ci, np.zeros((ni, ni))]])
    Ba = np.vstack([B, np.zeros((ni, m))])
    return Aa, Ba


def _default_weights(states, integral, m: int, Q, R, integral_scale: float) -> tuple[np.ndarray, np.ndarray]:
    """Q and R as float arrays, Bryson's rule where not given."""
    if Q is None:
        qs = [1.0 / BRYSON.get(s, 1.0) ** 2 for s in states] + [1.0 / integral_scale**2] * len(integral)
        Q = np.diag(qs)
    if R is None:
        R = np.eye(m) / LQR_CONTROL_SCALE**2
    nq = len(states) + len(integral)
    out = []
    for name, W, k in (("Q", Q, nq), ("R", R, m)):
        try:
            W = np.asarray(W, float)
        except (TypeError, ValueError):
            raise AnalysisError(f"{name} must be a ({k}, {k}) matrix of numbers; got {type(W).__name__}") from None
        if W.shape != (k, k) or not np.all(np.isfinite(W)):
            raise AnalysisError(f"{name} must be a finite ({k}, {k}) matrix; got shape {W.shape}"
                                + ("" if W.shape != (k, k) else " with NaN or inf entries"))
        out.append(W)
    return out[0], out[1]


def _command_gain(K: np.ndarray, Ci: np.ndarray, servo: bool) -> np.ndarray:
    """The feedthrough from the commands to the controls, shape (m, n_i): K_x C_iᵀ in
    the servo form, zero otherwise."""
    n = Ci.shape[1]
    return K[:, :n] @ Ci.T if servo else np.zeros((K.shape[0], Ci.shape[0]))


def _controller(states, integral, inputs, Ci: np.ndarray, K: np.ndarray, servo: bool = False):
    """The controller: inputs [r (n_i); x (n)], state z, ż = r − C_i x,
    u = −K_x x − K_z z (+ K_x C_iᵀ r in the servo form)."""
    import control

    n, ni = len(states), len(integral)
    Kx, Kz = K[:, :n], K[:, n:]
    if not ni:
        return control.ss([], [], [], -Kx, inputs=list(states), outputs=list(inputs))
    cmd = [f"{s}_cmd" for s in integral]
    return control.ss(np.zeros((ni, ni)), np.hstack([np.eye(ni), -Ci]), -Kz,
                      np.hstack([_command_gain(K, Ci, servo), -Kx]),
                      inputs=cmd + list(states), outputs=list(inputs), states=[f"int_{s}" for s in integral])


def _closed_loop(states, integral, inputs, Acl: np.ndarray, Ba: np.ndarray, K: np.ndarray, Ci: np.ndarray,
                 servo: bool = False):
    """The closed loop on the design model (augmented input matrix `Ba`, shape
    (n + n_i, m)), from the commands to its states and the controls."""
    import control

    n, ni = len(states), len(integral)
    Kr = _command_gain(K, Ci, servo)
    Bcl = np.vstack([np.zeros((n, ni)), np.eye(ni)]) + Ba @ Kr
    Ccl = np.vstack([np.hstack([np.eye(n), np.zeros((n, ni))]), -K])
    Dcl = np.vstack([np.zeros((n, ni)), Kr])
    return control.ss(Acl, Bcl, Ccl, Dcl, inputs=[f"{s}_cmd" for s in integral],
                      outputs=list(states) + list(inputs), states=list(states) + [f"int_{s}" for s in integral])


def _state_feedback_loop(A, B, K, w):
    """L(jω) = K (jωI − A)⁻¹ B, loop broken at the plant input; ω [rad/s], shape (n_w,)
    (or a float); L shape (n_w, m, m) (or (m, m))."""
    import control

    return frequency_response(control.ss(A, B, K, 0), w)
