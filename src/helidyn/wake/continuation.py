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

**Pseudo-arclength continuation in the kinematics** (`follow_kinematics`,
`helidyn.continue_wake`) follows the periodic wake from one trim's kinematics to
another's (e.g. from one advance ratio to the next) along the blend κ(s) of the two,
through folds where s turns back. It maps why the physical-core wake of
`physical_core_wake_options` fails at isolated advance ratios (UH-60A, 15° grid,
2 + 2 turns, the root vortex on the tip vortex's 0.1-chord core): from μ = 0.2
towards 80 kt (μ = 0.186, where the solve from the helix stalls) with each trailer's
far wake, the branch runs with ds/dh 0.9 to s = 0.41, then at 0.2–0.8 in shorter
steps to s = 0.71 (μ = 0.190), then turns back and forth
seven times (ds/dh changing sign) between s = 0.711 and 0.7408, the largest s reached
in three runs (forward and central ∂F/∂s, 121 and 123 accepted steps, 8 and 15
minutes, and `studies/wake_branch.py --root-core 0.1`, 130 steps) to five digits: a
fold at μ = 0.1896 that the branch from μ = 0.2 does not pass. Along the snake the root vortex's second free turn changes shape by up to
0.24 R (its far wake with it) while the tip vortex moves 0.04 R and Γ by 0.2 %: a
nearly neutral mode of the root vortices. With the far wake on the tip vortex's end
velocity, from μ = 0.175 towards 0.18 the branch slows to ds/dh 0.09 at s = 0.5 in
the same mode (the root vortex's second turn, 0.16 R); from 0.15 towards 0.125 it
folds back at s = 0.323 (μ = 0.142). So the holes are advance ratios that the
branches from both sides do not reach. The root vortex's own core
(`solve_wake`'s `root_core_radius`) is the cure `physical_core_wake_options`
measures.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, fields, replace

import numpy as np
from scipy.sparse.linalg import LinearOperator

from .._checks import count
from .periodic import PeriodicWake, WakeNewtonError, counted_gmres

__all__ = ["ArclengthStep", "ContinuationStep", "blend_kinematics", "continue_in_core", "follow_kinematics"]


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


# ---------------------------------------------------------------------------------------
# Pseudo-arclength continuation in the blade kinematics
# ---------------------------------------------------------------------------------------

@dataclass(frozen=True)
class ArclengthStep:
    """One accepted step of `follow_kinematics`.

    Attributes
    ----------
    s : float
        Homotopy parameter reached (0: the start's kinematics, 1: the target's).
    direction : float
        ds/dh, the s-part of the unit secant in the weighted unknowns
        (`follow_kinematics`): 1/√2 at the start, towards 1 where the wake moves less
        with s than there, 0 at a fold, negative past one.
    newton_steps : int
        Corrector steps taken from the predictor.
    residual : float
        ‖F‖∞ of the accepted point.
    near_wake_inflow : float
        λ_nw of the accepted point (the mean wake inflow at the blade elements).
    step : float
        Arclength of the step in the weighted unknowns.
    elapsed : float
        Wall time of the step, refused tries included [s].
    """

    s: float
    direction: float
    newton_steps: int
    residual: float
    near_wake_inflow: float
    step: float
    elapsed: float


def blend_kinematics(start, end, s: float):
    """κ(s) = (1 − s) κ_0 + s κ_1, field by field.

    `BladeKinematics` is linear in the rotating-frame states and controls (the
    element, tip and root positions in the modal coordinates, the hub's air
    velocity and rates in the body states), so this is the kinematics of the
    blended states (1 − s) y_0 + s y_1, (1 − s) u_0 + s u_1 at the same azimuths."""
    return type(start)(**{f.name: (1.0 - s) * getattr(start, f.name) + s * getattr(end, f.name)
                          if f.name != "psi" else start.psi for f in fields(start)})


class _Homotopy:
    """F(z, s) of the periodic wake equations for the kinematics κ(s), with the
    bordered operator of the arclength corrector."""

    def __init__(self, periodic: PeriodicWake, kinematics, ds: float = 1e-4):
        self.periodic, self.start, self.end, self.ds = periodic, periodic.problem.kinematics, kinematics, ds
        self._problems = {}

    def problem(self, s: float):
        key = float(s)
        if key not in self._problems:
            if len(self._problems) > 6:
                self._problems.clear()
            self._problems[key] = self.periodic.problem.with_kinematics(blend_kinematics(self.start, self.end, key))
        return self._problems[key]

    def residual(self, z, s: float) -> np.ndarray:
        return self.periodic.residual(z, self.problem(s))

    def d_ds(self, z, s: float) -> np.ndarray:
        """∂F/∂s by central differences."""
        return (self.residual(z, s + self.ds) - self.residual(z, s - self.ds)) / (2.0 * self.ds)

    def jacobian(self, z, s: float, f) -> LinearOperator:
        """∂F/∂z at (z, s), f = F(z, s), as forward-difference products (as `PeriodicWake.solve`)."""
        return self.periodic._operator(z, f, problem=self.problem(s))


def _corrector(hom: _Homotopy, z_p, s_p, t_z, t_s, weight: float, tolerance: float, newton_steps: int,
               gmres_tolerance: float, max_products: int):
    """Newton on F(z, s) = 0 with t·(x − x_p) = 0 (Keller's pseudo-arclength
    condition in the weighted unknowns x = (z, W s)) from the predictor x_p: the
    bordered system [J, F_s; t_zᵀ, W² t_s] by GMRES. Returns (z, s, ‖F‖∞ history) or
    None with the history when it does not reach `tolerance`."""
    z, s = z_p.copy(), float(s_p)
    history = []
    for _ in range(newton_steps + 1):
        f = hom.residual(z, s)
        history.append(float(np.max(np.abs(f))))
        if not np.all(np.isfinite(f)):
            break
        if history[-1] < tolerance:
            return z, s, history
        if len(history) > 3 and history[-1] > 0.5 * min(history[:-1]):
            break  # not contracting: the step is too long for Newton
        jac, f_s = hom.jacobian(z, s, f), hom.d_ds(z, s)
        g = float(t_z @ (z - z_p) + weight**2 * t_s * (s - s_p))

        def matvec(v, jac=jac, f_s=f_s):
            v = np.ravel(v)
            return np.concatenate([jac.matvec(v[:-1]) + f_s * v[-1], [t_z @ v[:-1] + weight**2 * t_s * v[-1]]])

        op = LinearOperator((z.size + 1, z.size + 1), matvec=matvec, dtype=float)
        d, _ = counted_gmres(op, -np.concatenate([f, [g]]), gmres_tolerance, max_products)
        z, s = z + d[:-1], s + float(d[-1])
    return None, None, history


def follow_kinematics(periodic: PeriodicWake, kinematics, *, tolerance: float = 1e-9, step_tolerance: float = 1e-6,
                      first_step: float = 0.1, newton_steps: int = 10, smallest_step: float = 1e-4,
                      max_steps: int = 300, gmres_tolerance: float = 1e-3, max_products: int = 400,
                      progress=None):
    """Follow the periodic wake from its problem's kinematics to `kinematics` by
    pseudo-arclength continuation (Keller 1977; Allgower & Georg 2003, ch. 2 and 10).

    The homotopy κ(s) = (1 − s) κ_0 + s κ_1 (`blend_kinematics`) joins the solved
    wake's kinematics (s = 0) to the target (s = 1), e.g. the trims at two advance
    ratios. The branch of solutions (z(h), s(h)) is followed in its arclength h in
    the weighted unknowns x = (z, W s), W = ‖dz/ds‖ at the start (so that z and s
    weigh alike): each step predicts along the secant of the last two points (the
    tangent J dz/ds = −∂F/∂s, by GMRES, for the first), corrects by Newton on F = 0
    in the plane normal to it (`_corrector`), so it passes folds where s turns
    back, where natural continuation in s stops. A step whose corrector converges
    in three Newton steps or fewer lets the next grow by 1.5; one that does not is
    retried with half the length. When s passes 1, the point at s = 1 interpolated
    on the last secant is finished by `PeriodicWake.solve` (Newton) to `tolerance`.

    Parameters
    ----------
    periodic : PeriodicWake
        Solved (‖F‖∞ below `step_tolerance`) for its problem's kinematics.
    kinematics : BladeKinematics
        The target, at the same azimuths.
    tolerance, step_tolerance : float
        ‖F‖∞ of the end and of the points of the branch.
    first_step : float
        Arclength of the first step over W (about the change of s).
    newton_steps : int
        Corrector steps allowed per try.
    smallest_step : float
        A step shorter than this (over W) that does not converge ends the
        continuation.
    max_steps : int
        Accepted steps allowed.
    gmres_tolerance, max_products : float, int
        Each linear solve's relative residual and its Jacobian–vector products.
    progress : callable, optional
        Called with each accepted `ArclengthStep`.

    Returns
    -------
    periodic : PeriodicWake
        The wake solved for `kinematics` (a new object; the argument is left as it is).
    steps : list of ArclengthStep

    Raises
    ------
    ValueError
        If the target's azimuths differ from the start's, or an argument is out of range.
    WakeNewtonError
        If the start is not solved, a step shorter than `smallest_step` does not
        converge, the branch turns back below s = −0.5, or `max_steps` steps do not
        reach s = 1 (the message gives s reached and where the branch turned back).
    """
    start = periodic.problem.kinematics
    if np.shape(kinematics.psi) != np.shape(start.psi) or not np.allclose(kinematics.psi, start.psi):
        raise ValueError("kinematics must be given at the start's azimuths (the wake grid's psi)")
    for name, value in (("first_step", first_step), ("smallest_step", smallest_step)):
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name} must be positive; got {value!r}")
    count("newton_steps", newton_steps, 1, type_error=ValueError)
    count("max_steps", max_steps, 1, type_error=ValueError)
    hom = _Homotopy(periodic, kinematics)
    z, s = periodic.pack(), 0.0
    f = hom.residual(z, s)
    if not float(np.max(np.abs(f))) < step_tolerance:
        raise WakeNewtonError(f"follow_kinematics: the start is not solved (|F| {np.max(np.abs(f)):.1e})")
    dz, _ = counted_gmres(hom.jacobian(z, s, f), -hom.d_ds(z, s), gmres_tolerance, max_products)
    weight = max(float(np.linalg.norm(dz)), 1e-12)
    norm = math.hypot(float(np.linalg.norm(dz)), weight)
    t_z, t_s = dz / norm, 1.0 / norm
    h, steps, t0 = float(first_step) * weight, [], time.perf_counter()
    while len(steps) < max_steps:
        z_new, s_new, history = _corrector(hom, z + h * t_z, s + h * t_s, t_z, t_s, weight, step_tolerance,
                                           newton_steps, gmres_tolerance, max_products)
        if z_new is not None and s_new >= 1.0:
            end = _land(hom, z, s, z_new, s_new, tolerance)
            if end is not None:
                return end, steps
            z_new = None  # landing at s = 1 failed: a shorter step lands closer
        if z_new is None:
            h *= 0.5
            if h < smallest_step * weight:
                tries = ", ".join(f"{x:.1e}" for x in history)
                raise WakeNewtonError(f"follow_kinematics stopped at s = {s:.5f} after {len(steps)} steps: a step "
                                      f"of {h / weight:.1e} did not converge (|F| {tries}){_folds(steps)}")
            continue
        secant_z, secant_s = z_new - z, s_new - s
        norm = math.hypot(float(np.linalg.norm(secant_z)), weight * secant_s)
        t_z, t_s = secant_z / norm, secant_s / norm
        steps.append(ArclengthStep(s=s_new, direction=weight * t_s, newton_steps=len(history) - 1,
                                   residual=history[-1], near_wake_inflow=float(z_new[-1]), step=norm / weight,
                                   elapsed=time.perf_counter() - t0))
        if progress is not None:
            progress(steps[-1])
        z, s, t0 = z_new, s_new, time.perf_counter()
        if s < -0.5:
            raise WakeNewtonError(f"follow_kinematics: the branch turned back past the start (s = {s:.3f}) after "
                                  f"{len(steps)} steps{_folds(steps)}")
        if len(history) - 1 <= 3:
            h *= 1.5
    raise WakeNewtonError(f"follow_kinematics: {max_steps} steps reached s = {s:.5f}, not 1{_folds(steps)}")


def _folds(steps) -> str:
    """Where the branch turned back (ds/dh from positive to negative), for a failure message."""
    turns = [b.s for a, b in zip(steps, steps[1:]) if a.direction > 0.0 >= b.direction]
    if not turns:
        return ""
    return (f"; the branch turned back {len(turns)} times, the furthest at s = {max(turns):.5f}, "
            f"largest s reached {max(st.s for st in steps):.5f}")


def _land(hom: _Homotopy, z0, s0, z1, s1, tolerance: float):
    """The wake at s = 1 from the secant between (z0, s0) and (z1, s1 ≥ 1), finished
    by Newton to `tolerance`; None if Newton does not converge."""
    t = (1.0 - s0) / (s1 - s0)
    guess = hom.periodic.with_problem(hom.problem(1.0), *hom.periodic.unpack(z0 + t * (z1 - z0)))
    try:
        guess.solve(tolerance=tolerance, max_steps=15)
    except WakeNewtonError:
        return None
    return guess
