"""Natural-parameter continuation of the periodic wake in the free vortices' core.

With the physical core (Vatistas n = 2, r_c0 = 0.1 chord, Ramasamy–Leishman growth)
the pseudo-time dynamics of the periodic wake equations (`helidyn.wake.periodic`) does
not settle on the 10° grid at the advance ratios of the blade–vortex passages: on the
UH-60A at μ = 0.15 with two free turns and the circulation held, pseudo-transient
continuation of the geometry alone wanders at |F|∞ 0.13–0.39 for 110 steps, as the
relaxation does at RMS(Δr)/R 2e-2. The solution exists: it is the end of a branch of
periodic wakes that starts where the wake converges easily, with a thick core.

Natural-parameter continuation (Allgower & Georg, *Introduction to Numerical
Continuation Methods*, SIAM 2003, ch. 1 and 10) follows that branch: the periodic
wake is solved with r_c0 = `start`, then r_c0 is lowered step by step to the target,
each step started from the secant predictor through the last two solutions and
finished by Newton–Krylov (`PeriodicWake.solve`). A step whose Newton does not
converge is retried with the square root of its core ratio, a step that needed few
Newton steps lets the next one grow. The intermediate wakes are solved to
`step_tolerance`, the last to `tolerance`.

Measured on the UH-60A at μ = 0.15 (10° grid, 2 free + 2 far turns, merging, the
near-wake sheet on half a chord, `helidyn.wake.physical_core_wake_options`), where
the direct solve fails: from r_c0 = 0.3 chord (relaxation and pseudo-transient
continuation, 65 s) through 0.25, 0.2, 0.18, 0.17, 0.16, 0.15, 0.14, 0.13, 0.12, 0.11
to 0.1 chord, with 11, 8, 15, 18, 9, 12, 14, 36, 13, 10 and 28 Newton steps (at most
60) and 20 GMRES products per Newton step at 0.25 chord rising to 50–85 at
0.13–0.1 chord: 51 minutes on 2 cores shared with another run. The end point,
evaluated afresh, has |F|∞ 4e-10; λ0 0.0185 (Pitt–Peters 0.0180) and
k_x = λ1c/λ0 1.53 (Drees 1.12), against 0.0184 and 1.54 at 0.3 chord: the blade
elements see the free vortices through their own one-chord core, so the free
vortices' core moves the inflow by under 1 %. With at most 20 Newton steps the step
from 0.17 to 0.15 chord did not converge (|F|∞ 0.25 → 0.044); through 0.16 it did:
the branch has no fold there, the step was too long for Newton.

Where the branch folds, no step is short enough. A try whose ‖F‖∞ has not halved in
`stall_steps` Newton steps is given up (`helidyn.wake.periodic.stalled`), and each
step records the secant slope ‖Δz‖/|Δr_c0|, which grows without bound towards a
fold. Measured on the Bo105 at μ = 0.05 (15° grid, 2 free + 1 far turns): from 0.3
chord the continuation stops at r_c0 = 0.0754 m (0.279 chord), its Newton stalling at
|F|∞ 2e-4 with the residual at the end of the far wake. There ‖dz/dr_c0‖ (the tangent,
J dz = −∂F/∂r_c0 by GMRES) is 187, 256 and 495 /m at r_c0 = 0.07544, 0.0752 and
0.0750 m: 1/‖dz/dr_c0‖² falls linearly in r_c0 (slope 0.0556 m on both intervals),
the signature of a fold (saddle-node) at r_c0 = 0.07493 m, 0.2775 chord, and
Newton fails at 0.0749 m. Pseudo-arclength continuation (Keller 1977; scratch,
steps of 0.05–0.6 in the scaled unknowns) turns there and follows the branch back up
to 0.330 chord, down to 0.326 and up past 0.36 chord: the periodic wakes of that
branch do not reach the physical core. The fold belongs to the wake with one far
turn: with two far turns (2 + 2 on the same grid) the same case converges directly,
in 32 s (λ0 0.0423 against Pitt–Peters' 0.0390).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np

from .._checks import count
from .periodic import PeriodicWake, WakeNewtonError

__all__ = ["ContinuationStep", "continue_in_core"]


@dataclass(frozen=True)
class ContinuationStep:
    """One accepted step of `continue_in_core`.

    Attributes
    ----------
    core_radius : float
        r_c0 of the free vortices [m].
    newton_steps : int
        Newton–Krylov steps taken from the predictor.
    start_residual, residual : float
        ‖F‖∞ of the predictor and of the solution.
    elapsed : float
        Wall time of the step, failed tries included [s].
    slope : float
        ‖Δz‖₂/|Δr_c0| of the secant from the step before, z the scaled unknowns
        (`PeriodicWake.pack`) [1/m]: it grows without bound towards a fold of the
        branch (as 1/sqrt(r_c0 − r_fold)).
    """

    core_radius: float
    newton_steps: int
    start_residual: float
    residual: float
    elapsed: float
    slope: float


def _predictor(states, cores, core: float):
    """(r, Γ, λ_nw) extrapolated to `core` along the secant through the last two
    solutions (the last solution alone after the first step)."""
    if len(states) < 2:
        return states[-1]
    (g1, c1, l1), (g2, c2, l2) = states[-2], states[-1]
    t = (core - cores[-1]) / (cores[-1] - cores[-2])
    return g2 + t * (g2 - g1), c2 + t * (c2 - c1), l2 + t * (l2 - l1)


def _slopes(steps) -> str:
    """The last secant slopes for a failure message (a fold shows as their growth)."""
    if len(steps) < 2:
        return ""
    last = ", ".join(f"{s.slope:.3g}" for s in steps[-4:])
    return f" (secant slopes |dz|/dr_c0 of the last steps {last} /m)"


def continue_in_core(periodic: PeriodicWake, target: float, *, first_ratio: float = 0.85,
                     tolerance: float = 1e-9, step_tolerance: float = 1e-6, newton_steps: int = 40,
                     smallest_ratio: float = 0.99, stall_steps: int | None = 10, progress=None):
    """Follow the periodic wake from its problem's r_c0 down to `target`.

    Parameters
    ----------
    periodic : PeriodicWake
        Solved (‖F‖∞ below `step_tolerance`) with r_c0 = its problem's
        ``initial_core_radius`` [m], larger than `target`.
    target : float
        r_c0 to end at [m].
    first_ratio : float
        Ratio of the first step's core to the start's (0 < ratio < 1); later steps
        grow it to its square (Newton in 6 steps or fewer) or shrink it to its square
        root (Newton did not converge).
    tolerance, step_tolerance : float
        ‖F‖∞ of the last solution and of the intermediate ones.
    newton_steps : int
        Newton–Krylov steps allowed per try.
    smallest_ratio : float
        A step needing a core ratio closer to 1 than this fails the continuation.
    stall_steps : int, optional
        A try whose ‖F‖∞ has not halved in this many Newton steps is given up
        (`helidyn.wake.periodic.stalled`) and retried with a shorter step; None: the
        try runs its `newton_steps`.
    progress : callable, optional
        Called with each accepted `ContinuationStep`.

    Returns
    -------
    periodic : PeriodicWake
        The wake solved with r_c0 = `target` (a new object; the argument is left at
        its start).
    steps : list of ContinuationStep

    Raises
    ------
    ValueError
        If `target` is not positive and below the start's core, or a ratio is out of
        range.
    WakeNewtonError
        If a step shorter than `smallest_ratio` does not converge (the message gives
        the core reached: the branch may fold there).
    """
    start = float(periodic.problem.initial_core_radius)
    if not (math.isfinite(target) and 0.0 < target < start):
        raise ValueError(f"target must be a core radius in (0, {start:g}) m, below the start's; got {target!r}")
    for name, value in (("first_ratio", first_ratio), ("smallest_ratio", smallest_ratio)):
        if not 0.0 < value < 1.0:
            raise ValueError(f"{name} must be in (0, 1); got {value!r}")
    if stall_steps is not None:
        count("stall_steps", stall_steps, 1, type_error=ValueError)
    cores = [start]
    states = [(periodic.geometry, periodic.circulation, periodic.near_wake_inflow)]
    ratio, steps, current = float(first_ratio), [], periodic
    t0 = time.perf_counter()
    while cores[-1] > target:
        core = max(target, cores[-1] * ratio)
        last = core == target
        trial = current.with_problem(replace(current.problem, initial_core_radius=core),
                                     *_predictor(states, cores, core))
        try:
            history = trial.solve(tolerance=tolerance if last else step_tolerance, max_steps=newton_steps,
                                  stall_steps=stall_steps)
        except WakeNewtonError as err:
            ratio = math.sqrt(core / cores[-1])
            if ratio > smallest_ratio:
                raise WakeNewtonError(f"core continuation stopped at r_c0 = {cores[-1]:.4g} m (target {target:.4g} m): "
                                      f"a step to {core:.4g} m did not converge{_slopes(steps)}; {err}") from None
            continue
        slope = float(np.linalg.norm(current.pack(trial.geometry, trial.circulation, trial.near_wake_inflow)
                                    - current.pack()) / (cores[-1] - core))
        current = trial
        cores.append(core)
        states.append((trial.geometry, trial.circulation, trial.near_wake_inflow))
        step = ContinuationStep(core_radius=core, newton_steps=len(history) - 1, start_residual=history[0],
                                residual=history[-1], elapsed=time.perf_counter() - t0, slope=slope)
        steps.append(step)
        if progress is not None:
            progress(step)
        t0 = time.perf_counter()
        if step.newton_steps <= 6:
            ratio = ratio**2
    return current, steps
