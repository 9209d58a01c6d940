"""Attitude command / attitude hold by LQR with rotor-state feedback.

The controller measures, besides the rigid-body states, the rotor's first flap mode in
multiblade coordinates, coning and the tip-path plane's tilt, with their rates
(`helidyn.analysis.reduction.rotor_states`; on a rotor, blade-root flap sensors and the
multiblade transform). Rotor-state feedback for helicopter flight control: Hall &
Bryson, *Inclusion of rotor dynamics in controller design for helicopters*, J. Aircraft
10(4), 1973; Takahashi, *H∞ helicopter flight control law design with and without rotor
state feedback*, JGCD 17(6), 1994.

Why it is here (the thesis's point, Theodore 2000, Ch. 5): the inflow model changes the
aircraft a controller sees, and it does so through the rotor, whose flap response to the
body's motion is what the inflow models disagree on. A controller that sees only the
body (`helidyn.analysis.loop_shaping`) must reject that disagreement at the attitude
loops' bandwidth; one that sees the flap acts on it where it arises. Measured on the
UH-60A (full 61-state models with dynamic inflow, with K_R = 1.5 and the thesis's free
wake, at 0, 40, 80 and 120 kt; `studies/loop_shaping_uh60a.py`): the model-following
loop-shaping design at the crossover chosen for the inflow models ("MF inflow set") has
an off-axis response at 1 s of 0.10–0.25 of the on-axis one on the free-wake models
(0.25 in hover); this design's stays within 0.048, and its peak over the first second within
0.066, on all three inflow models at all four speeds, with 0.58–0.73 of the command
reached at 1 s, an overshoot of at most 8 %, the error at 10 s within 0.007 and the
steady-state error zero.

The design (`design_rotor_state_feedback`), one rule at every speed:

1. *Design model*: the full model residualised to the rigid-body states and
   `rotor_states` (``reduce(lin, keep="rigid_body_with_rotor")``, 14 states on the
   UH-60A): the inflow, the lag and the higher blade modes quasi-steady.
2. *Weights*, Bryson's rule (`ROTOR_STATE_BRYSON`): φ and θ 0.015 rad (about 0.9°, the
   size of the attitude commands the off-axis goal is asked for), their integrals 0.003
   rad s, p and q 0.05 rad/s, r 0.1 rad/s, u, v, w 1 m/s, each rotor coordinate and rate
   `ROTOR_SCALE` modal units, the controls `LQR_CONTROL_SCALE` = 0.01 rad.
3. *Command through a reference model* (`design_lqr` with ``command="reference"``): the
   loop-shaping designs' decoupled reference, second order per axis at ω_n 2.5 rad/s in
   roll and 2.0 rad/s in pitch with ζ = 0.8 (`helidyn.analysis.loop_shaping.CROSSOVER`,
   `REFERENCE_DAMPING`), gives the attitude and rate set-points, and the integrators
   follow its output, so that the DC gain is exactly I. With the command on the
   integrators alone, or as a step set-point, the tight integrals that hold the attitude
   against the speed change overshoot (25–34 % with integrals of 0.02 rad s and a step
   set-point); with light ones the attitude sags while the speed changes (0.2–0.6 of the
   command lost at 10 s with 0.1 rad s).

How much the rule matters (measured on the models above): with the rotor scale ×0.3 to
×3 and the control scale ×1 to ×2, the dynamic-inflow and free-wake models stay stable
at all four speeds, and so do the K_R models but one (80 kt with the rotor scale ×3,
+0.36 1/s; that K_R model is itself unstable, +10.7 1/s); the peak off-axis response
stays within 0.081, the overshoot within 15 % and the error at 10 s within 0.013. The
rotor coordinates must be weighted: with no weight on them every hover model and the
K_R models at 40, 80 and 120 kt are unstable. With the default LQR scales of
`design_lqr` (φ, θ 0.05 rad, p, q 0.1 rad/s, integrals 0.05 rad s) the response at 1 s
is 0.25–0.46 of the command and the off-axis ratio 0.25–0.62.
"""

from __future__ import annotations

import numpy as np

from ..errors import AnalysisError, AnalysisTypeError
from ..linear_system import LinearSystem
from .design import Design
from .lqr import BRYSON, LQR_CONTROL_SCALE, design_lqr
from .reduction import PILOT_INPUTS, RIGID_BODY, reduce, rotor_states

__all__ = ["ROTOR_SCALE", "ROTOR_STATE_BRYSON", "design_rotor_state_feedback"]

#: Bryson scale of each rotor modal coordinate [modal units] and rate [modal units/s]
#: (module notes, step 2). On the UH-60A a unit of the first flap mode is 0.022 rad of
#: tip flap, so 3.2 units are 0.07 rad (4°) of flap, and 0.07 rad/s of flap rate.
ROTOR_SCALE = 3.2

#: Bryson scales of the rigid-body states and the attitude integrals (module notes,
#: step 2): [m/s], [rad/s], [rad], and "integral" [rad s].
ROTOR_STATE_BRYSON = BRYSON | {"p": 0.05, "q": 0.05, "phi": 0.015, "theta": 0.015, "integral": 0.003}


def design_rotor_state_feedback(lin: LinearSystem, *, inputs=PILOT_INPUTS, tracked=("phi", "theta"),
                                rotor_scale: float = ROTOR_SCALE) -> Design:
    """LQR attitude command / attitude hold with the rotor's flap and lag fed back.

    Parameters
    ----------
    lin : LinearModel or ReducedModel
        A model with the rotor states: the full model (residualised here to the
        rigid-body and `rotor_states`, module notes step 1), or a model that has just
        those states.
    inputs : sequence of str
        Controls (default θ0, θ1c, θ1s, θt).
    tracked : (str, str)
        The attitudes commanded, with integral action.
    rotor_scale : float
        Bryson scale of each rotor coordinate and rate [modal units] (`ROTOR_SCALE`).

    Returns
    -------
    Design
        ``kind="lqr"``, the controller's measured signals the design model's states
        (the rotor ones in multiblade coordinates); ``weights`` holds "Q", "R",
        "command" ("reference"), "reference_crossover", "reference_damping", "rule"
        and "rotor_scale".

    Raises
    ------
    AnalysisError
        If the model lacks a rigid-body or rotor state, or `rotor_scale` is not a
        positive number.
    AnalysisTypeError
        If `lin` is not a linear model.
    """
    if not isinstance(lin, LinearSystem):
        raise AnalysisTypeError(f"lin must be a helidyn linear model (LinearModel, ReducedModel); got "
                                f"{type(lin).__name__}")
    if isinstance(rotor_scale, bool) or not isinstance(rotor_scale, (int, float)) or not 0 < rotor_scale < np.inf:
        raise AnalysisError(f"rotor_scale must be a positive number [modal units]; got {rotor_scale!r}")
    tracked = tuple(tracked)
    keep = RIGID_BODY + rotor_states(lin)
    if tuple(lin.states) != keep:
        missing = [s for s in RIGID_BODY if s not in lin.states]
        if missing:
            raise AnalysisError(f"lin lacks the rigid-body states {missing}")
        lin = reduce(lin, keep=list(keep))
    scales = [ROTOR_STATE_BRYSON.get(s, rotor_scale) for s in keep]
    Q = np.diag([1.0 / x**2 for x in scales] + [1.0 / ROTOR_STATE_BRYSON["integral"] ** 2] * len(tracked))
    R = np.eye(len(tuple(inputs))) / LQR_CONTROL_SCALE**2
    design = design_lqr(lin, Q=Q, R=R, integral=tracked, inputs=inputs, command="reference")
    design.weights.update(rule="Bryson's rule, rotor-state feedback (helidyn.analysis.rotor_state_feedback)",
                          rotor_scale=float(rotor_scale))
    return design
