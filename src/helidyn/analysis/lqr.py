"""Linear-quadratic regulator with integral action (python-control `lqr`).

The design model's states are fed back (a full or reduced model), with optional
integral action on chosen states (attitude command: φ, θ; rate command: p, q, r): the
augmented state ż = r − C_i x, u = −K [x; z] = −K_x x − K_z z.

The command r enters through the integrators alone (``command="integral"``: the
response is as slow as the integral loop), or (``command="reference"``) it drives a
decoupled second-order reference model per tracked state,
ω_n²/(s² + 2ζω_n s + ω_n²) (`helidyn.analysis.loop_shaping.reference_model`), whose
output y_r and rate ẏ_r are the set-points of the tracked state and of its rate (p for
φ, q for θ, r for ψ, where the model has them), and whose output the integrators
follow:

    ẋ_r = A_r x_r + B_r r,   ż = C_r x_r − C_i x,   u = −K_x (x − S x_r) − K_z z,

S placing (y_r, ẏ_r) in the states' slots: the command-generator tracking of model-
following flight controls (Tischler et al., *Practical Methods for Aircraft and
Rotorcraft Flight Control Design*, AIAA 2017, Ch. 3). The feedback, K and the margins
are the same in both forms; both have the integrators' exact DC gain on any plant the
loop keeps stable.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import names as _names, positive as _positive
from ..errors import AnalysisError, AnalysisTypeError
from ..linear_system import LinearSystem
from ..linearize import LinearModel
from .design import Design, close_loop, frequency_response, loop_margins, plant_matrices
from .loop_shaping import CROSSOVER, REFERENCE_DAMPING, reference_model
from .reduction import PILOT_INPUTS

__all__ = ["design_lqr", "BRYSON", "LQR_CONTROL_SCALE"]

#: Bryson's-rule scales for the default LQR weights: velocities [m/s], rates [rad/s],
#: attitudes [rad], integrals of attitude [rad s], controls [rad].
BRYSON = {"u": 1.0, "v": 1.0, "w": 1.0, "p": 0.1, "q": 0.1, "r": 0.1, "phi": 0.05, "theta": 0.05, "psi": 0.1}
#: Control scale of the default LQR weight R = I/s² [rad]: 0.01 rad keeps the loop gain
#: low at the rotor frequencies the reduced model does not have (on the UH-60A, 0.05 rad
#: destabilises the regressing lag mode of the full model in hover, 4.8 ± 37.6j 1/s).
LQR_CONTROL_SCALE = 0.01
#: The rate state of each attitude (``command="reference"``: the reference model's ẏ_r
#: is its set-point).
RATE_OF = {"phi": "p", "theta": "q", "psi": "r"}


def design_lqr(lin: LinearModel, *, Q=None, R=None, integral=("phi", "theta"), feedback=None,
               inputs=PILOT_INPUTS, integral_scale: float = 0.05, command: str = "integral",
               reference_crossover=None, reference_damping: float = REFERENCE_DAMPING) -> Design:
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
    command : {"integral", "reference"}
        How the command enters (module notes): through the integrators only, or
        through a reference model whose response the states follow.
    reference_crossover : dict of str to float, optional
        ``command="reference"``: the reference model's ω_n per tracked state [rad/s]
        (default: `helidyn.analysis.loop_shaping.CROSSOVER` for φ and θ).
    reference_damping : float
        ``command="reference"``: its damping ratio ζ.

    Returns
    -------
    Design
        ``kind="lqr"``; ``K`` shape (m, n + n_i), u = −K [x; z].

    Raises
    ------
    AnalysisError
        If `feedback` is not every state of `lin`, a name in `integral`, `feedback`
        or `inputs` is not the model's, `integral_scale` is not a positive number, or
        `Q` or `R` has the wrong shape or non-finite entries, or `command` or the
        reference model's parameters are not valid (a `ValueError`).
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
    if command not in ("integral", "reference"):
        raise AnalysisError(f"command must be 'integral' or 'reference'; got {command!r}")
    reference = _reference(integral, reference_crossover, reference_damping) if command == "reference" else None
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
    weights = {"Q": Q, "R": R, "command": command}
    if reference is None:
        controller = _controller(lin.states, integral, inputs, Ci, K)
        closed_loop = _closed_loop(lin.states, integral, inputs, Acl, K)
    else:
        controller = _reference_controller(lin.states, integral, inputs, Ci, K, reference)
        closed_loop = close_loop(lin, controller, inputs)
        weights |= {"reference_crossover": reference[0], "reference_damping": reference[1]}
    return Design(kind="lqr", controller=controller, closed_loop=closed_loop,
                  closed_loop_eigenvalues=np.linalg.eigvals(Acl),
                  margins=margins, gamma=math.nan, gamma_output_feedback=math.nan, K=K,
                  feedback_states=tuple(lin.states), tracked=integral, inputs=tuple(inputs),
                  weights=weights, plant=lin)


def _reference(integral, crossover, damping) -> tuple[dict, float]:
    """The reference model's ω_n per tracked state [rad/s] and ζ, checked."""
    if not integral:
        raise AnalysisError("command='reference' needs tracked states (integral)")
    crossover = dict(CROSSOVER if crossover is None else crossover)
    bad = [s for s in integral if isinstance(crossover.get(s), bool)
           or not (isinstance(crossover.get(s), (int, float)) and 0 < crossover[s] < math.inf)]
    if bad:
        raise AnalysisError(f"reference_crossover must give a positive frequency [rad/s] for each of {integral}; "
                            f"missing or invalid for {bad}")
    damping = _positive("reference_damping", damping, error=AnalysisError)
    return {s: float(crossover[s]) for s in integral}, damping


def _reference_controller(states, integral, inputs, Ci: np.ndarray, K: np.ndarray, reference):
    """The controller of the reference form (module notes): inputs [r (n_i); x (n)],
    states [x_r (2 n_i); z (n_i)], outputs u."""
    import control

    n, ni, m = len(states), len(integral), K.shape[0]
    Kx, Kz = K[:, :n], K[:, n:]
    crossover, damping = reference
    Ar, Br, Cr, _ = reference_model([crossover[s] for s in integral], damping)
    S = np.zeros((n, 2 * ni))
    for i, s in enumerate(integral):
        S[states.index(s), 2 * i] = 1.0
        if RATE_OF.get(s) in states:
            S[states.index(RATE_OF[s]), 2 * i + 1] = 1.0
    Ac = np.block([[Ar, np.zeros((2 * ni, ni))], [Cr, np.zeros((ni, ni))]])
    Bc = np.block([[Br, np.zeros((2 * ni, n))], [np.zeros((ni, ni)), -Ci]])
    Cc = np.hstack([Kx @ S, -Kz])
    Dc = np.hstack([np.zeros((m, ni)), -Kx])
    labels = [f"ref_{s}{d}" for s in integral for d in ("", "_rate")] + [f"int_{s}" for s in integral]
    return control.ss(Ac, Bc, Cc, Dc, inputs=[f"{s}_cmd" for s in integral] + list(states), outputs=list(inputs),
                      states=labels)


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


def _controller(states, integral, inputs, Ci: np.ndarray, K: np.ndarray):
    """The controller: inputs [r (n_i); x (n)], state z, ż = r − C_i x,
    u = −K_x x − K_z z."""
    import control

    n, ni, m = len(states), len(integral), K.shape[0]
    Kx, Kz = K[:, :n], K[:, n:]
    if not ni:
        return control.ss([], [], [], -Kx, inputs=list(states), outputs=list(inputs))
    cmd = [f"{s}_cmd" for s in integral]
    return control.ss(np.zeros((ni, ni)), np.hstack([np.eye(ni), -Ci]), -Kz, np.hstack([np.zeros((m, ni)), -Kx]),
                      inputs=cmd + list(states), outputs=list(inputs), states=[f"int_{s}" for s in integral])


def _closed_loop(states, integral, inputs, Acl: np.ndarray, K: np.ndarray):
    """The closed loop on the design model, from the commands to its states and the
    controls."""
    import control

    n, ni = len(states), len(integral)
    Bcl = np.vstack([np.zeros((n, ni)), np.eye(ni)])
    Ccl = np.vstack([np.hstack([np.eye(n), np.zeros((n, ni))]), -K])
    return control.ss(Acl, Bcl, Ccl, 0, inputs=[f"{s}_cmd" for s in integral], outputs=list(states) + list(inputs),
                      states=list(states) + [f"int_{s}" for s in integral])


def _state_feedback_loop(A, B, K, w):
    """L(jω) = K (jωI − A)⁻¹ B, loop broken at the plant input; ω [rad/s], shape (n_w,)
    (or a float); L shape (n_w, m, m) (or (m, m))."""
    import control

    return frequency_response(control.ss(A, B, K, 0), w)
