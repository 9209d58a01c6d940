"""What every controller design is: the `Design` record, loop margins, and closing a
design around a linear model.

The synthesis methods (`helidyn.analysis.lqr`, `helidyn.analysis.hinf`) build a
`Design`; `evaluate` closes it around another linear model (e.g. the full high-order
one); `helidyn.analysis.closed_loop.simulate_closed_loop` around the nonlinear model.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import AnalysisError
from ..linearize import LinearModel

__all__ = ["Design", "LoopMargins", "evaluate", "loop_margins"]


@dataclass(frozen=True)
class LoopMargins:
    """Classical margins of each control loop broken at the plant input, the other loops
    closed.

    Attributes
    ----------
    inputs : tuple of str
    gain_margin : ndarray, shape (m,)
        [dB] (inf if the phase never crosses −180°).
    phase_margin : ndarray, shape (m,)
        [deg] (inf if the gain never crosses 1).
    crossover : ndarray, shape (m,)
        Gain-crossover frequency [rad/s].
    """

    inputs: tuple[str, ...]
    gain_margin: np.ndarray
    phase_margin: np.ndarray
    crossover: np.ndarray


@dataclass(frozen=True)
class Design:
    """A controller and what it does on the model it was designed for.

    Attributes
    ----------
    kind : str
        "lqr", "hinf-slycot" or "hinf-lmi".
    controller : control.StateSpace
        Inputs: the commands (``<output>_cmd``) then the measured signals (the design
        model's states for state feedback, the tracked outputs for output feedback);
        outputs: the pilot controls.
    closed_loop : control.StateSpace
        From the commands to the design model's states (and the controls).
    closed_loop_eigenvalues : ndarray of complex
    margins : LoopMargins
    gamma : float
        Achieved H∞ norm (NaN for LQR).
    gamma_output_feedback : float
        Optimal output-feedback γ from the LMIs (NaN if not computed).
    K : ndarray, shape (m, n_feedback)
        State-feedback gain (LQR and LMI designs; empty for slycot).
    feedback_states : tuple of str
        Physical states the controller measures (state feedback) or tracks.
    tracked : tuple of str
        Commanded outputs.
    inputs : tuple of str
        Controls driven.
    weights : dict
        The weights used (Q, R or W1, W2 parameters).
    plant : LinearModel
        The model designed on.
    """

    kind: str
    controller: object = field(repr=False)
    closed_loop: object = field(repr=False)
    closed_loop_eigenvalues: np.ndarray = field(repr=False)
    margins: LoopMargins
    gamma: float
    gamma_output_feedback: float
    K: np.ndarray = field(repr=False)
    feedback_states: tuple[str, ...]
    tracked: tuple[str, ...]
    inputs: tuple[str, ...]
    weights: dict = field(repr=False)
    plant: LinearModel = field(repr=False)

    @property
    def stable(self) -> bool:
        """Every closed-loop eigenvalue on the design model has a negative real part."""
        return bool(np.all(self.closed_loop_eigenvalues.real < 0))

    def __reduce__(self):
        """Pickle the controller and closed loop as matrices and signal names
        (python-control's StateSpace objects carry unpicklable callables)."""
        fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        fields["controller"] = _ss_data(self.controller)
        fields["closed_loop"] = _ss_data(self.closed_loop)
        return (_design_from_data, (fields,))


def _ss_data(sys) -> dict:
    """A python-control state-space system as plain arrays and names."""
    return {"A": np.asarray(sys.A), "B": np.asarray(sys.B), "C": np.asarray(sys.C), "D": np.asarray(sys.D),
            "inputs": list(sys.input_labels), "outputs": list(sys.output_labels), "states": list(sys.state_labels)}


def _ss_from_data(d: dict):
    """The python-control system that `_ss_data` wrote."""
    import control

    return control.ss(d["A"], d["B"], d["C"], d["D"], inputs=d["inputs"], outputs=d["outputs"],
                      states=d["states"] or None)


def _design_from_data(fields: dict) -> Design:
    """Unpickle a `Design` (see `Design.__reduce__`)."""
    fields = dict(fields)
    fields["controller"] = _ss_from_data(fields["controller"])
    fields["closed_loop"] = _ss_from_data(fields["closed_loop"])
    return Design(**fields)


# ---------------------------------------------------------------------------- plant
def plant_matrices(lin: LinearModel, inputs) -> tuple[np.ndarray, np.ndarray]:
    """A, shape (n, n), and the columns of B for `inputs`, shape (n, m), of a model."""
    ii = [lin.inputs.index(s) for s in inputs]
    return np.asarray(lin.A), np.asarray(lin.B)[:, ii]


def _plant_ss(lin: LinearModel, inputs):
    """The model as a python-control system from `inputs` to all its states, by name."""
    import control

    A, B = plant_matrices(lin, inputs)
    n = A.shape[0]
    return control.ss(A, B, np.eye(n), np.zeros((n, B.shape[1])), inputs=list(inputs), outputs=list(lin.states),
                      states=list(lin.states))


def close_loop(lin: LinearModel, controller, inputs):
    """Closed loop of a model and a controller, connected by signal name.

    Parameters
    ----------
    lin : LinearModel or ReducedModel
    controller : control.StateSpace
        Inputs ``<output>_cmd`` and signals named as `lin`'s states; outputs `inputs`.
    inputs : sequence of str
        The controls the controller drives.

    Returns
    -------
    control.StateSpace
        From the commands to `lin`'s states and the controls.
    """
    import control

    G = _plant_ss(lin, inputs)
    cmd = [s for s in controller.input_labels if s.endswith("_cmd")]
    out = list(lin.states) + list(inputs)
    return control.interconnect([G, controller], inplist=cmd, outlist=out, inputs=cmd, outputs=out,
                                check_unused=False)


def frequency_response(sys, w) -> np.ndarray:
    """G(jω) of a python-control system.

    Parameters
    ----------
    sys : control.StateSpace or other python-control LTI system
    w : float or ndarray, shape (n_w,)
        [rad/s].

    Returns
    -------
    ndarray, shape (n_outputs, n_inputs), or (n_w, n_outputs, n_inputs) for an array
        A state-space system by stacked dense solves, C (jωI − A)⁻¹ B + D.
    """
    import control

    w = np.asarray(w, dtype=float)
    if isinstance(sys, control.StateSpace):
        A, B, C, D = (np.asarray(x, float) for x in (sys.A, sys.B, sys.C, sys.D))
        if not A.size:
            return np.broadcast_to(D.astype(complex), w.shape + D.shape).copy()
        M = 1j * w[..., None, None] * np.eye(A.shape[0]) - A
        return C @ np.linalg.solve(M, np.broadcast_to(B, M.shape[:-1] + B.shape[1:])) + D
    if w.ndim:
        return np.stack([frequency_response(sys, wk) for wk in w])
    return np.asarray(sys(1j * float(w))).reshape(sys.noutputs, sys.ninputs)


def evaluate(design: Design, lin: LinearModel):
    """Close a design around another linear model (e.g. the full high-order one).

    The controller measures the states (or outputs) it was designed with, taken from
    `lin`'s states of the same names, and drives the same controls.

    Returns
    -------
    control.StateSpace
        Closed loop from the commands to `lin`'s states and the controls; its
        ``poles()`` say whether the design is stable on `lin`.

    Raises
    ------
    AnalysisError
        If `lin` lacks a state the controller measures.
    """
    missing = [s for s in design.feedback_states if s not in lin.states]
    if missing:
        raise AnalysisError(f"the model lacks the measured states {missing}")
    return close_loop(lin, design.controller, design.inputs)


# ---------------------------------------------------------------------------- margins
def loop_margins(loop, inputs, *, band=(1e-2, 1e3), points: int = 3000) -> LoopMargins:
    """Gain and phase margins of each input loop, the others closed.

    Parameters
    ----------
    loop : callable
        ω ↦ L(jω), the loop transfer broken at the plant input (negative feedback:
        u = −L u), called once with the array of ω [rad/s], shape (n_w,), and
        returning shape (n_w, m, m).
    inputs : sequence of str
        The m inputs, in the order of L's rows.
    band : (float, float)
        Frequency range searched [rad/s].
    points : int
        Log-spaced frequencies in `band`.

    Notes
    -----
    For channel i with the other loops closed, l_i = L_ii − L_i,o (I + L_oo)⁻¹ L_o,i;
    the margins are read off l_i(jω) on a log grid (crossings interpolated in log ω).
    """
    w = np.logspace(math.log10(band[0]), math.log10(band[1]), points)
    Ls = np.asarray(loop(w))
    if Ls.shape[:1] != w.shape or Ls.ndim != 3:
        raise ValueError(f"loop must return shape (n_w, m, m) for the {w.size} frequencies; got {Ls.shape}")
    m = Ls.shape[1]
    gm, pm, wc = np.full(m, np.inf), np.full(m, np.inf), np.full(m, np.nan)
    for i in range(m):
        li = _channel_loop(Ls, i)
        mag = np.abs(li)
        ph = np.degrees(np.unwrap(np.angle(li)))
        pm[i], wc[i] = _phase_margin(w, mag, ph)
        gm[i] = _gain_margin(mag, ph)
    return LoopMargins(inputs=tuple(inputs), gain_margin=gm, phase_margin=pm, crossover=wc)


def _channel_loop(Ls: np.ndarray, i: int) -> np.ndarray:
    """l_i(jω), shape (n_w,), of channel i with the others closed; Ls shape (n_w, m, m)."""
    m = Ls.shape[1]
    o = [j for j in range(m) if j != i]
    if not o:
        return Ls[:, i, i]
    return Ls[:, i, i] - np.einsum("kj,kj->k", Ls[:, i][:, o], _solve_cols(Ls, i, o))


def _solve_cols(Ls, i, o):
    """(I + L_oo)⁻¹ L_o,i for each frequency, shape (n_w, m − 1)."""
    m1 = len(o)
    M = np.eye(m1) + Ls[:, o][:, :, o]
    return np.linalg.solve(M, Ls[:, o, i][..., None])[..., 0]


def _phase_margin(w: np.ndarray, mag: np.ndarray, ph: np.ndarray) -> tuple[float, float]:
    """The smallest phase margin [deg] over the gain crossovers |l| = 1, and its
    frequency [rad/s]; (inf, NaN) if the gain never crosses 1. `ph` unwrapped [deg]."""
    pm, wc = math.inf, math.nan
    for k in np.flatnonzero(np.diff(np.sign(mag - 1.0)) != 0):
        f = (0.0 - math.log(mag[k])) / (math.log(mag[k + 1]) - math.log(mag[k]))
        p = ph[k] + f * (ph[k + 1] - ph[k])
        margin = (p + 180.0) % 360.0
        margin = margin - 360.0 if margin > 180.0 else margin
        if abs(margin) < abs(pm):
            pm, wc = margin, float(np.exp(math.log(w[k]) + f * (math.log(w[k + 1]) - math.log(w[k]))))
    return pm, wc


def _gain_margin(mag: np.ndarray, ph: np.ndarray) -> float:
    """The smallest gain margin [dB] over the phase crossovers −180° (mod 360°); inf if
    the phase never crosses. `ph` unwrapped [deg]."""
    gm = math.inf
    s = (ph + 180.0) / 360.0
    for k in np.flatnonzero(np.floor(s[1:]) != np.floor(s[:-1])):
        target = np.floor(max(s[k], s[k + 1]))
        f = (target - s[k]) / (s[k + 1] - s[k])
        f = min(max(f, 0.0), 1.0)
        g = -20.0 * math.log10(max(mag[k] * (mag[k + 1] / mag[k]) ** f, 1e-300))
        if abs(g) < abs(gm):
            gm = g
    return gm
