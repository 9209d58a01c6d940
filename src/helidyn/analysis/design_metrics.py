"""What a flight-control engineer compares between designs: the slowest closed-loop root,
the steady-state attitude error, the off-axis response at 1 s, the generalized stability
margin b_{P,K} and the ν-gap to another model of the same aircraft.

Every design (`Design`: LQR, H∞ mixed sensitivity, loop shaping) is measured the same
way, on the plant it measures: P from its controls to its measured signals, scaled as
the H∞ problems are (`hinf.OUTPUT_SCALE` per output, `hinf.CONTROL_SCALE` per control;
Skogestad & Postlethwaite §1.4), K its feedback part in the same scaling, so that
b_{P,K} and δ_ν mean the same for every design (`helidyn.analysis.robustness`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import AnalysisError
from .design import Design, evaluate, plant_matrices
from .hinf import CONTROL_SCALE, OUTPUT_SCALE
from .robustness import leak_integrators, nu_gap, stability_margin

__all__ = ["DesignMetrics", "design_metrics", "generalized_margin", "design_nu_gap", "slowest_root"]


@dataclass(frozen=True)
class DesignMetrics:
    """A design closed around one linear model.

    Attributes
    ----------
    slowest_root : float
        Largest real part of the closed-loop poles [1/s], the heading's exact zero aside.
    steady_state_error : float
        max_i |1 − T_ii(0)| of the attitude commands (NaN if unstable).
    on_axis_1s : float
        Smallest on-axis attitude response at 1 s as a fraction of the step.
    off_axis_1s : float
        Largest |off-axis attitude| / |on-axis attitude| at 1 s.
    peak_off_axis_1s : float
        Largest |off-axis attitude| over the first second / |on-axis attitude| at 1 s:
        not smaller than `off_axis_1s`, and not fooled by an off-axis response that
        happens to cross zero near 1 s.
    """

    slowest_root: float
    steady_state_error: float
    on_axis_1s: float
    off_axis_1s: float
    peak_off_axis_1s: float = math.nan


def slowest_root(poles) -> float:
    """Largest real part [1/s] of `poles`, those within 1e-8 of 0 (the heading, neither
    fed back nor driven) left out."""
    p = np.asarray(poles)
    p = p[np.abs(p) > 1e-8]
    return float(p.real.max()) if p.size else -math.inf


def design_metrics(design: Design, lin, *, attitudes=("phi", "theta"), command: float = 0.02) -> DesignMetrics:
    """Slowest root, steady-state error and off-axis ratio of `design` closed around `lin`.

    Parameters
    ----------
    design : Design
    lin : LinearModel or ReducedModel
    attitudes : (str, str)
        The commanded attitudes (the design's ``<name>_cmd`` inputs).
    command : float
        Step size [rad] (the ratios do not depend on it).

    Returns
    -------
    DesignMetrics

    Raises
    ------
    AnalysisError
        If the design has no command for one of `attitudes`.
    """
    import control

    cl = evaluate(design, lin)
    cmds = list(cl.input_labels)
    outs = list(cl.output_labels)
    for a in attitudes:
        if f"{a}_cmd" not in cmds:
            raise AnalysisError(f"attitudes: the design has no command {a}_cmd (its commands: {cmds})")
    root = slowest_root(cl.poles())
    jc = [cmds.index(f"{a}_cmd") for a in attitudes]
    jo = [outs.index(a) for a in attitudes]
    if root >= 0:
        return DesignMetrics(slowest_root=root, steady_state_error=math.nan, on_axis_1s=math.nan,
                             off_axis_1s=math.nan)
    dc = np.real(np.asarray(cl(1e-7j)).reshape(cl.noutputs, cl.ninputs))[np.ix_(jo, jc)]
    t = np.linspace(0.0, 1.0, 201)
    on, off, peak = [], [], []
    for k, j in enumerate(jc):
        U = np.zeros((cl.ninputs, t.size))
        U[j] = command
        y = control.forced_response(cl, T=t, U=U).outputs
        a_on, a_off = y[jo[k], -1], y[jo[1 - k], -1]
        on.append(a_on / command)
        off.append(abs(a_off) / max(abs(a_on), 1e-300))
        peak.append(float(np.max(np.abs(y[jo[1 - k]]))) / max(abs(a_on), 1e-300))
    return DesignMetrics(slowest_root=root, steady_state_error=float(np.max(np.abs(1.0 - np.diag(dc)))),
                         on_axis_1s=float(min(on)), off_axis_1s=float(max(off)), peak_off_axis_1s=float(max(peak)))


def _fed_back(design: Design) -> list[int]:
    """Indices of the controller's measurement inputs it uses (a nonzero column of B_k
    or D_k): a signal it takes in with zero gain (e.g. the speed where the collective's
    speed gain is 0) is not part of the loop."""
    Kc = design.controller
    B, D = np.asarray(Kc.B, float), np.asarray(Kc.D, float)
    return [j for j, s in enumerate(Kc.input_labels) if not s.endswith("_cmd")
            and (np.any(B[:, j]) or np.any(D[:, j]))]


def _scaled_plant(design: Design, lin, *, leak: bool):
    """P = D_o⁻¹ G D_i of `lin` from the design's controls to the measured signals its
    feedback uses."""
    A, B = plant_matrices(lin, design.inputs)
    meas = [design.controller.input_labels[j] for j in _fed_back(design)]
    missing = [s for s in meas if s not in lin.states]
    if missing:
        raise AnalysisError(f"lin lacks the measured states {missing}")
    C = np.eye(A.shape[0])[[list(lin.states).index(s) for s in meas]]
    Di = np.eye(B.shape[1]) * CONTROL_SCALE
    Doi = np.diag([1.0 / OUTPUT_SCALE.get(s, 1.0) for s in meas])
    A = leak_integrators(A) if leak else A
    return (A, B @ Di, Doi @ C, np.zeros((len(meas), B.shape[1]))), Di, Doi


def generalized_margin(design: Design, lin=None) -> float:
    """b_{P,K} of the design's feedback on `lin` (default: its design model), scaled as
    in the module docstring; 0 if the loop is unstable."""
    lin = design.plant if lin is None else lin
    P, Di, Doi = _scaled_plant(design, lin, leak=False)
    Kc = design.controller
    used = _fed_back(design)
    Ak, Bk, Ck, Dk = (np.asarray(x, float) for x in (Kc.A, Kc.B, Kc.C, Kc.D))
    Do = np.linalg.inv(Doi)
    Dii = np.linalg.inv(Di)
    K = (Ak.reshape(Ak.shape[0], Ak.shape[0]), Bk[:, used] @ Do, Dii @ Ck, Dii @ Dk[:, used] @ Do)
    return stability_margin(P, K)


def design_nu_gap(design: Design, lin_a, lin_b) -> float:
    """δ_ν between two models as the design's feedback sees them (its measured signals,
    scaled; a heading integrator given a common leak of 1e-4 1/s)."""
    Pa = _scaled_plant(design, lin_a, leak=True)[0]
    Pb = _scaled_plant(design, lin_b, leak=True)[0]
    return nu_gap(Pa, Pb).gap
