"""`solve_wake`: the free wake of a trim, with the circulation loop (Theodore 2000, Fig. 3.4).

Loop (Theodore 2000, Fig. 3.4, the wake part):

1. From the trim: controls and blade motion at the wake azimuths, the air and the
   body rates at the hub (`helidyn.wake.circulation.blade_kinematics`).
2. Bound circulation Γ(r, ψ) = ½ U c C_L with the trim's own (Pitt–Peters) inflow;
   roll-up (`helidyn.wake.lifting_line`): tip vortex of the peak circulation Γ_p,
   root vortex −Γ_p, released at the impulse-preserving radii.
3. Relax the free vortices (`helidyn.wake.relaxation`), starting from a rigid helix
   convected with the free stream and the trim's λ0.
4. Induced inflow at the blade elements (free vortices, with the vortex–blade
   interaction core `element_core_radius` where given, bound lattice and near-wake
   sheet, `WakeSystem.induced(..., for_elements=True)`), filtered to the trim's
   azimuthal harmonics (`inflow_harmonics`); blade loads with that inflow (controls
   and blade motion held at the trim); new Γ.
5. Repeat 2–4 (warm-started, Γ under-relaxed) until the RMS change of Γ over its
   peak falls below `circulation_tolerance`.

Forward flight (UH-60A, μ = 0.1 and 0.2, 15° grid). At low advance ratio the tip
vortices stay close to the disc: the blades cut through them (advancing-side parallel
and front perpendicular blade–vortex passages) and the retreating-side edge of the
wake rolls up. With the measured-size core (0.1 c) the relaxation does not settle
even with the circulation held. With the circulation loop and the plain arg-max
roll-up, the peak element alternates between mid-span and the tip element (whose
circulation the previous blade's vortex drives up), the tip vortex strength and
release radius jump with it, and the relaxation stalls at RMS 1e-3 to 1e-2 (or the
loop settles into a two-pass cycle). What converges (`tests/wake/test_solve.py`):
the peak elements held at the trim's (`peak_hysteresis=1`), a 0.4 c numerical wake
core, a 1 c vortex–blade interaction core at the blade elements, the inflow filter,
and relaxation factors 0.25 (wake) and 0.5 (circulation). The hover defaults are
unchanged (a 1 c interaction core in hover moves the tip vortex 0.2 R off
Landgrebe's descent; held peaks make the hover loop diverge).

On the 10° grid with 4 turns the same settings converge (μ = 0.1, 0.2, 0.3) with a
0.6 c wake core and one free turn (`far_turns=3`). With two free turns (the default
`far_turns=2`) the relaxation stalls at RMS 1e-2 to 2e-2 even with the circulation
held: the residual grows along the wake age and peaks at the end of the second free
turn on the lateral edges of the wake (the edge roll-up), and the far wake, convected
with the mean velocity of that last free node, carries it; the blade inflow then
still changes by 10–20 % (RMS over the elements) every 10 iterations. With 0.4 c and
one free turn the 10° relaxation stalls at 7e-3 (circulation held, μ = 0.1) or in a
later circulation pass at 9e-4 (blade inflow still changing 0.5 % RMS per 10
iterations).

Not modelled: shed vorticity (from the azimuthal change of Γ), a free inboard sheet
(the root vortex stands for it), the blades' chordwise extent (lifting line), and
and the feedback of the wake inflow on the trim, which is the outer loop of
`helidyn.wake.coupling.trim_with_wake`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np

from .._deprecation import renamed_keywords
from ..physics.inflow import momentum_inflow
from .circulation import blade_kinematics, bound_circulation, element_loads
from .continuation import continue_in_core
from .geometry import KINEMATIC_VISCOSITY, core_radius, make_grid
from .marching import SETTLED_PERIODICITY, march_wake
from .periodic import PeriodicWake, WakeNewtonError
from .problem import WakeProblem
from .relaxation import WakeConvergenceError, check_far_wake_velocity, relax_wake, rigid_helix
from .sequencing import interpolate_wake
from .solution import WakeSolution, fit_linear_inflow

__all__ = ["continue_wake", "solve_wake"]


def _check_model_and_trims(model, **trims) -> None:
    """`model` a Model and each of `trims` (by argument name) a TrimResult."""
    from ..model import Model
    from ..trim import TrimResult

    if not isinstance(model, Model):
        raise TypeError(f"model must be a helidyn.Model; got {type(model).__name__}")
    for name, value in trims.items():
        if not isinstance(value, TrimResult):
            raise TypeError(f"{name} must be a helidyn.TrimResult (helidyn.trim); got {type(value).__name__}")


def _check_arguments(model, trim_result, *, dpsi, turns, wake_tolerance, far_turns, extension_turns, relaxation,
                     max_iterations, circulation_tolerance, circulation_relaxation, max_circulation_iterations,
                     cores=()):
    """Types and ranges of `solve_wake`'s main arguments, each error naming its argument."""
    from .._checks import count, positive

    _check_model_and_trims(model, trim_result=trim_result)
    positive("dpsi", dpsi, unit=" [rad]")
    count("turns", turns, 1)
    count("far_turns", far_turns, 0)
    count("extension_turns", extension_turns, 0)
    count("max_iterations", max_iterations, 1)
    count("max_circulation_iterations", max_circulation_iterations, 1)
    for name, value in (("wake_tolerance", wake_tolerance), ("circulation_tolerance", circulation_tolerance),
                        ("relaxation", relaxation), ("circulation_relaxation", circulation_relaxation)):
        positive(name, value)
    for name, value in cores:
        if value is not None:
            positive(name, value, unit=" [m]")


@renamed_keywords(trim="trim_result", tol="wake_tolerance", circulation_tol="circulation_tolerance")
def solve_wake(
    model,
    trim_result,
    *,
    dpsi: float = math.radians(10.0),
    turns: int = 4,
    wake_tolerance: float = 1e-4,
    far_turns: int = 2,
    extension_turns: int = 2,
    relaxation: float = 0.5,
    max_iterations: int = 300,
    initial_core_radius: float | None = None,
    viscosity: float = KINEMATIC_VISCOSITY,
    bound_vortex: bool = True,
    bound_core_radius: float | None = None,
    near_wake: float = math.radians(30.0),
    near_wake_core_radius: float | None = None,
    rollup_station: float | None = None,
    root_vortex: bool = True,
    root_core_radius: float | None = None,
    circulation_loop: bool = True,
    circulation_tolerance: float = 1e-3,
    circulation_relaxation: float = 0.3,
    max_circulation_iterations: int = 80,
    element_core_radius: float | None = None,
    inflow_harmonics: int | str | None = "trim",
    peak_hysteresis: float = 0.0,
    rates=None,
    warm_start: WakeSolution | None = None,
    kernel: str = "fast",
    vortex_merging: bool = False,
    far_wake_velocity: str = "trailer",
    newton: bool = False,
    newton_start: float = 0.05,
    newton_tolerance: float = 1e-9,
    newton_method: str = "newton",
    newton_steps: int | None = None,
    core_continuation: float | None = None,
    coarse_dpsi: float | None = None,
    march_revolutions: int = 0,
    march_tolerance: float = 1e-4,
    march_settle_revolutions: int | None = None,
    march_retry_every: int | None = None,
    progress: bool = True,
) -> WakeSolution:
    """Free-vortex wake of a trimmed rotor and the inflow it induces.

    Parameters
    ----------
    model : Model
    trim_result : TrimResult
        Gives the controls and the blade motion (held fixed here); keyword ``trim=``
        is deprecated.
    dpsi : float
        Δψ = Δζ [rad] (default 10°; 2π/Δψ must be a multiple of Nb). The hover wake
        is not grid-converged at 10°: the Bo105's hover C_T (these defaults, 4 turns of
        which 2 far) is 0.00409, 0.00443, 0.00463 and 0.00478 on 15°, 10°, 7.5° and 5°
        (λ0 0.0576 to 0.0510), the differences shrinking about as Δψ^1.8, and
        Richardson's extrapolation from 7.5° and 5° (p = 2) gives 0.00490 against the
        Pitt–Peters trim's 0.00494 at the same controls: on 10° the grid alone takes
        about 10 % off the thrust. On the UH-60A's 5° grid the hover relaxation alone
        stalls (RMS(Δr)/R 0.1 after 300 iterations); `hover_wake_options` converges
        it (C_T 0.00559 against 0.00539 on 10°).
    turns : int
        Wake turns carried as nodes (free plus far wake).
    wake_tolerance : float
        Wake convergence: RMS(Δr)/R below this (keyword ``tol=`` is deprecated).
    far_turns, extension_turns : int
        Far-wake turns convected rigidly with the azimuth-mean velocity of the last
        free node, and turns appended for the induced velocity only
        (`helidyn.wake.geometry`).
    relaxation : float
        Relaxation factor ω_r of the predictor–corrector.
    max_iterations : int
        Wake iterations allowed per circulation pass.
    initial_core_radius : float, optional
        r_c0 [m]; default 0.1 × the chord at 0.75R (measured young-vortex cores are
        0.05–0.1 c), the setting for hover. Forward flight on a 15° grid needs a
        numerical core for the wake's self-induction, 0.4 c (with the circulation loop
        together with `element_core_radius` ≈ 1 c and `peak_hysteresis` = 1; see
        the module notes).
    viscosity : float
        Kinematic viscosity for the core growth [m²/s].
    bound_vortex : bool
        Include the blades' rolled-up bound vortices in the velocity at the wake nodes
        (the blade elements always see the bound lattice when there is a near wake).
    bound_core_radius : float, optional
        Core radius of the bound vortices [m]; default half the chord at 0.75R (the
        bound vorticity is spread over the chord).
    near_wake : float
        Wake age of the near-wake sheet of trailers at every element edge [rad]
        (`helidyn.wake.lifting_line`), seen by the blade elements; 0 for none.
    near_wake_core_radius : float, optional
        Core radius of the near-wake sheet's trailers [m]; default the free vortices'
        `initial_core_radius`. The sheet is trailed vorticity spread between the element
        edges, not a rolled-up vortex: with the physical core the trailers pass half an
        element from the tip elements' control points and the circulation loop in
        forward flight does not settle (UH-60A at μ = 0.2: pseudo-transient
        continuation stalls at |F| 0.2 with the 0.1-chord core, converges with the bound
        vortices' half chord).
    rollup_station : float, optional
        r_v/R where the tip vortex leaves the blade; default the impulse-preserving
        radius of the outboard trailed vorticity (`helidyn.wake.lifting_line.rollup`),
        r.m.s. over the azimuths (one radius; the root vortex likewise).
    root_vortex : bool
        Roll the inboard trailed vorticity up into a free root vortex (−Γ_p); without
        it the inboard sheet ends with the near wake.
    root_core_radius : float, optional
        r_c0 of the root vortex [m] (grown by the same law); default
        `initial_core_radius`. The root vortex stands for the inboard trailed
        vorticity rolled up from half the span, a diffuse vortex rather than the tip's
        concentrated one (see `helidyn.wake.physical_core_wake_options` for what it
        changes).
    circulation_loop : bool
        Iterate the bound circulation with the wake's inflow (Theodore 2000, Fig. 3.4); False:
        one wake of the circulation with the trim's own inflow (`bound_circulation`
        is then that circulation, the loads and C_T those with the wake's inflow).
    circulation_tolerance : float
        The circulation loop ends when the RMS change of the bound circulation over
        blade 1's elements and azimuths, over its peak, falls below this (keyword
        ``circulation_tol=`` is deprecated).
    circulation_relaxation : float
        Under-relaxation of the bound circulation between passes.
    max_circulation_iterations : int
    element_core_radius : float, optional
        Initial core radius [m] of the free vortices as the blade elements see them
        (the vortex–blade interaction core of comprehensive codes), grown with the same
        diffusion law; None: the wake's own core. Close blade–vortex passages give the
        lifting line unphysical spikes of inflow and circulation with a small core; in
        forward flight about one chord is needed (see `initial_core_radius`).
    inflow_harmonics : int, "trim" or None
        Keep only the first N azimuthal harmonics of the wake inflow at each element
        before it enters the blade loads (the circulation loop and the returned loads,
        C_T); "trim" (default): the trim's harmonic count (the trim only sees those);
        None: unfiltered. `WakeSolution.inflow` is always the unfiltered inflow.
    peak_hysteresis : float
        Between circulation passes the element of peak circulation (which fixes Γ_p
        and the split between tip and root vortex) stays where it was unless another
        element exceeds it by more than this fraction
        (`helidyn.wake.lifting_line.rollup`); 0 (default): plain arg-max each pass;
        1: the peak elements of the first pass (the trim's circulation) held, Γ_p their
        circulation. Forward flight needs 1: where mid-span and tip elements carry
        nearly the same peak, the arg-max alternates between them from pass to pass,
        and the tip vortex with it (a two-pass cycle of the loop, or a tip vortex fed
        by the tip element's BVI-driven circulation). Hover needs 0 (its loop moves the
        peak away from the trim's).
    rates : array_like, shape (3,), optional
        Body rates (p, q, r) [rad/s] imposed on the wake (maneuver term −ω × r),
        instead of the trim's; the blade aerodynamics keep the trim's state.
    warm_start : WakeSolution, optional
        The wake of a nearby trim on the same grid (blades, Δψ, turns, root vortex),
        or on another Δψ with the same blades, turns and vortices (interpolated,
        `helidyn.wake.sequencing`): its vortex geometry starts the relaxation instead
        of the rigid helix and, with the circulation loop on, its bound circulation
        starts the loop instead of this trim's (`trim_with_wake` in hover). In forward
        flight it can keep the trim loop from settling: the previous wake's
        blade–vortex-driven circulation peaks feed the next wake's roll-up (UH-60A at
        80 kt: the loop's control changes stay at 0.14–0.40° over 8 wake solutions).
    kernel : {"fast", "exact"}
        Biot–Savart kernel variant.
    vortex_merging : bool
        The wake nodes see the other free vortices through the core at which a pair of
        co-rotating vortices merges (`helidyn.wake.merging`: κ sqrt(r_i² + r_j²),
        κ = 2.87, from the merging criterion a/b = 0.22), each vortex line its own
        nearby segments through its own core; the blade elements see the wake as
        without. It lets the periodic wake with the physical core converge in forward
        flight where tip vortices of successive blades pass closer than they could
        without merging (see the module notes of `helidyn.wake.merging`).
    far_wake_velocity : {"trailer", "tip"}
        The far wake of each trailer convects with the azimuth-mean fluid velocity at
        its own last free node ("trailer"), or every trailer's with the tip vortex's
        ("tip": the far wake moves as one body; `helidyn.wake.WakeSystem`). Same
        without a root vortex.
    newton : bool
        Finish with Newton–Krylov on both loops at once (`helidyn.wake.periodic`): once
        a circulation pass's geometry is relaxed and its bound-circulation change is
        below `newton_start`, the periodic equations (geometry, circulation and
        near-wake inflow together, the roll-up's peak elements held) are solved to
        |F|∞ < `newton_tolerance`. It converges where the circulation loop alone
        cycles (the peak element alternating between passes) and it gives the
        tight solution the wake's sensitivities need. It also finishes a geometry
        the relaxation cannot: with a loose `wake_tolerance` (2e-3) the UH-60A at
        80 kt on a 15° grid with a 0.4-chord core, where the relaxation alone stalls
        at RMS(Δr)/R 5.8e-4, converges in about 6 s. With the physical core (0.1
        chord) the relaxation stalls at 5e-3 to 1e-2 and the circulation loop
        alternates (changes of 0.7 between passes), and Newton from the first pass
        diverges: use ``newton_method="continuation"``.
    newton_start, newton_tolerance : float
    newton_method : {"newton", "continuation"}
        How the periodic equations are solved (`PeriodicWake.solve`). "continuation"
        (pseudo-transient continuation) converges from far away: with it a pass whose
        relaxation stalls hands its last geometry on instead of failing, and with
        ``newton_start=1.0`` it starts after the first pass. That converges the
        physical core (0.1 chord, Vatistas n = 2, Ramasamy–Leishman growth) on the
        UH-60A at μ = 0.05, 0.1, 0.3 and 0.35 on the 15° grid with one free turn,
        where the relaxation alone stalls at RMS 5e-3 to 1e-2; without merging not at
        μ = 0.15 and 0.2, on the 10° grid at μ = 0.1, or with two free turns below
        μ = 0.3 (`PeriodicWake._continuation` has the measurements). With
        `vortex_merging` and the near-wake sheet on the bound core
        (`helidyn.wake.physical_core_wake_options`) it converges on the UH-60A at
        μ = 0.05–0.35 on the 15° grid with two free turns, and on the 10° grid with two
        free turns at 0.05, 0.15, 0.2, 0.3 and 0.35 (0.05 from the march's 30th
        revolution with two BLAS threads, from its 45th with one), not yet at 0.1,
        which on the 5° grid converges from the march's 45th revolution
        (`studies/wake_convergence.py`).
    newton_steps : int, optional
        Steps allowed to the periodic solve (default: 10 for "newton", 80 for
        "continuation"; two free turns at μ = 0.3 need about 250).
    core_continuation : float, optional
        Solve the wake first with this r_c0 [m] (larger than `initial_core_radius`),
        then follow the periodic solution down to `initial_core_radius` by
        natural-parameter continuation (`helidyn.wake.continuation`; needs
        `newton`). It converges the physical core where the periodic equations'
        pseudo-time dynamics does not settle (the 10° grid at the advance ratios of the
        blade–vortex passages).
    coarse_dpsi : float, optional
        Grid sequencing (`helidyn.wake.sequencing`): solve the wake first on the
        coarser grid Δψ = `coarse_dpsi` [rad] with the same settings, interpolate it to
        this grid, relax it once and finish with the periodic solve (needs `newton`,
        not with `core_continuation`; not used with a `warm_start`). It converges some
        10° wakes where the continuation from the helix wanders (UH-60A, μ = 0.15, from
        15°: 155 s in all) and loses others; at the Bo105's μ = 0.05 it reaches another
        periodic wake than the core continuation's (the module notes).
    march_revolutions : int
        Start the first circulation pass from the wake marched in time
        (`helidyn.wake.marching`) from the rigid helix (or the warm start), at most this
        many rotor revolutions, the bound circulation renewed after each with that
        revolution's inflow (under-relaxed by `circulation_relaxation`; held without
        the circulation loop); 0 (default): from the helix. Where the marched wake
        settles it is the periodic wake the flow reaches; the relaxation and the
        periodic solve start from it, Newton's method first (measurements in the
        module notes of `helidyn.wake.marching`).
    march_tolerance : float
        The march stops once a revolution changes the wake by less than this, RMS over
        the free nodes, over R.
    march_settle_revolutions : int, optional
        March on past `march_revolutions`, up to this many revolutions in all, while
        the wake has not settled: a wake that settles within them starts the solve,
        one that does not leaves the start at revolution `march_revolutions` (so
        waiting longer changes nothing where the wake never settles). A marched wake
        can wander aperiodically for tens of revolutions and then settle within ten
        (UH-60A, 10° grid, μ = 0.15: 0.03–0.04 R a revolution up to the 35th, 1e-4 at
        the 60th; `helidyn.wake.marching`). None (default): `march_revolutions`.
    march_retry_every : int, optional
        Where the march does not settle and the solve from its revolution
        `march_revolutions` fails, start it again from the revolutions every this many
        after it, up to `march_settle_revolutions` (kept while marching), until one
        converges. An aperiodic march's state is that of a chaotic flow, and the
        periodic solve converges from some of its revolutions and not from others
        (UH-60A, 10° grid, μ = 0.05, one BLAS thread: not from the 30th, from the
        45th in 51 s). None (default): one start.
    progress : bool
        Show progress bars (tqdm).

    Returns
    -------
    WakeSolution

    Raises
    ------
    WakeConvergenceError
        If the wake relaxation or the circulation loop does not converge (with the
        RMS history).
    ValueError, TypeError
        If `model` or `trim_result` is of the wrong type, or a count or tolerance is
        out of its range (the message names it).
    """
    settings = {k: v for k, v in locals().items() if k not in ("model", "trim_result")}  # for a coarse-grid solve
    _check_arguments(model, trim_result, dpsi=dpsi, turns=turns, wake_tolerance=wake_tolerance, far_turns=far_turns,
                     extension_turns=extension_turns, relaxation=relaxation, max_iterations=max_iterations,
                     circulation_tolerance=circulation_tolerance, circulation_relaxation=circulation_relaxation,
                     max_circulation_iterations=max_circulation_iterations,
                     cores=(("initial_core_radius", initial_core_radius), ("bound_core_radius", bound_core_radius),
                            ("element_core_radius", element_core_radius),
                            ("near_wake_core_radius", near_wake_core_radius),
                            ("root_core_radius", root_core_radius),
                            ("core_continuation", core_continuation)))
    if core_continuation is not None and not newton:
        raise ValueError("core_continuation needs newton=True (each step is a Newton–Krylov solve)")
    if coarse_dpsi is not None:
        _check_coarse_grid(coarse_dpsi, dpsi, newton, core_continuation)
    check_far_wake_velocity(far_wake_velocity)
    if newton_method not in ("newton", "continuation"):
        raise ValueError(f"newton_method must be 'newton' or 'continuation'; got {newton_method!r}")
    from .._checks import count, positive

    if newton_steps is not None:
        count("newton_steps", newton_steps, 1)
    count("march_revolutions", march_revolutions, 0)
    positive("march_tolerance", march_tolerance)
    if march_settle_revolutions is None:
        march_settle_revolutions = march_revolutions
    count("march_settle_revolutions", march_settle_revolutions, march_revolutions)
    if march_retry_every is not None:
        count("march_retry_every", march_retry_every, 1)
    t0 = time.perf_counter()
    sequenced = coarse_dpsi is not None and warm_start is None
    if sequenced:
        warm_start, max_iterations = _coarse_wake(model, trim_result, settings), 1
    rm = model.rotor
    R, Om, nb = rm.radius, rm.omega, rm.n_blades
    if isinstance(inflow_harmonics, str):
        if inflow_harmonics != "trim":
            raise ValueError(f"inflow_harmonics must be an int, 'trim' or None; got {inflow_harmonics!r}")
        inflow_harmonics = int(trim_result.harmonics)
    grid = make_grid(nb, dpsi, turns, far_turns, extension_turns)
    kin = blade_kinematics(model, trim_result, grid.psi, rates=rates)
    problem = WakeProblem.build(model, kin, dpsi=dpsi, turns=turns, far_turns=far_turns,
                                extension_turns=extension_turns, initial_core_radius=initial_core_radius,
                                element_core_radius=element_core_radius, bound_core_radius=bound_core_radius,
                                near_wake=near_wake, inflow_harmonics=inflow_harmonics,
                                peak_hysteresis=peak_hysteresis, rollup_station=rollup_station,
                                root_vortex=root_vortex, bound_vortex=bound_vortex, viscosity=viscosity,
                                kernel=kernel, vortex_merging=bool(vortex_merging),
                                far_wake_velocity=far_wake_velocity,
                                root_core_radius=None if root_core_radius is None else float(root_core_radius),
                                near_wake_core_radius=None if near_wake_core_radius is None else float(near_wake_core_radius))
    n_psi = grid.n_psi
    blade_idx = problem.blade_index
    rc0, rce, rcb = problem.initial_core_radius, problem.element_core_radius, problem.bound_core_radius
    if core_continuation is not None:
        if not core_continuation > rc0:
            raise ValueError(f"core_continuation must exceed initial_core_radius ({rc0:g} m); got {core_continuation!r}")
        problem = replace(problem, initial_core_radius=float(core_continuation))

    loads = element_loads(model, kin.y, kin.u, kin.psi)
    gamma_el = bound_circulation(model, loads)[:, 0, :]  # blade 1, (n_ψ, n_a)
    lam0 = float(np.mean(kin.y[:, model.layout.inflow_slice][:, 0]))
    if not np.isfinite(lam0) or lam0 <= 0.0:
        ct = max(float(np.mean(loads.thrust_coefficients[:, 0])), 1e-6)
        lam0 = float(momentum_inflow(ct))

    last_peak = [None]

    def build(gamma_el, lam_nw):
        system, last_peak[0] = problem.system(gamma_el, lam_nw, previous_peak=last_peak[0])
        return system

    if warm_start is not None:
        geometry0, warm_gamma = _warm_start(warm_start, grid, root_vortex, gamma_el.shape)
        if circulation_loop:  # without the loop the wake is that of this trim's own circulation
            gamma_el = warm_gamma
    system = build(gamma_el, lam0)
    geometry = rigid_helix(system, lam0 * Om * R) if warm_start is None else geometry0
    march_periodicity, starts = None, [_Start(geometry, system, gamma_el, last_peak[0])]
    if march_revolutions:
        march_periodicity, starts = _marched(
            problem, build, last_peak, starts[0], (march_revolutions, march_settle_revolutions, march_retry_every),
            march_tolerance, circulation_relaxation if circulation_loop else 0.0, progress)
    options = dict(dpsi=dpsi, turns=turns, wake_tolerance=wake_tolerance, far_turns=far_turns,
                   extension_turns=extension_turns,
                   relaxation=relaxation, initial_core_radius=rc0, viscosity=viscosity, bound_vortex=bound_vortex,
                   bound_core_radius=rcb, near_wake=near_wake, rollup_station=rollup_station, root_vortex=root_vortex,
                   circulation_loop=circulation_loop, circulation_tolerance=circulation_tolerance,
                   circulation_relaxation=circulation_relaxation, kernel=kernel, vortex_merging=bool(vortex_merging),
                   far_wake_velocity=far_wake_velocity, near_wake_core_radius=problem.near_wake_core_radius,
                   root_core_radius=problem.root_core_radius,
                   element_core_radius=rce, inflow_harmonics=inflow_harmonics, peak_hysteresis=peak_hysteresis,
                   newton=newton, newton_start=newton_start, newton_tolerance=newton_tolerance,
                   newton_method=newton_method, newton_steps=newton_steps,
                   core_continuation=None if core_continuation is None else float(core_continuation),
                   coarse_dpsi=float(coarse_dpsi) if sequenced else None, march_revolutions=int(march_revolutions),
                   march_tolerance=float(march_tolerance), march_settle_revolutions=int(march_settle_revolutions),
                   march_retry_every=None if march_retry_every is None else int(march_retry_every),
                   rates=None if rates is None else tuple(float(r) for r in rates))
    passes = _PassSettings(relaxation=relaxation, wake_tolerance=wake_tolerance, max_iterations=max_iterations,
                           circulation_loop=circulation_loop, circulation_tolerance=circulation_tolerance,
                           circulation_relaxation=circulation_relaxation,
                           max_circulation_iterations=max_circulation_iterations, newton=newton,
                           newton_start=newton_start, newton_tolerance=newton_tolerance, newton_method=newton_method,
                           newton_steps=newton_steps, core_continuation=core_continuation, final_core_radius=rc0,
                           progress=progress)
    for attempt, begin in enumerate(starts):
        last_peak[0] = begin.peak
        try:
            out = _circulation_passes(model, problem, last_peak, begin, passes)
            break
        except WakeConvergenceError as err:
            if attempt + 1 < len(starts):
                continue
            tried = "" if len(starts) == 1 else (
                f" (from each of the march's revolutions {', '.join(str(b.revolution) for b in starts)})")
            raise WakeConvergenceError(f"{err}{tried}", err.rms_history,
                                       () if march_periodicity is None else march_periodicity) from None
    problem, system, geometry, gamma_el, loads, lam_mean, history, changes, iterations = out
    return _solution(model, trim_result, problem, system, geometry, gamma_el, loads, options=options,
                     history=history, changes=changes, iterations=iterations, elapsed=time.perf_counter() - t0,
                     peak=last_peak[0], near_wake_inflow=lam_mean, march_periodicity=march_periodicity,
                     march_start=begin.revolution)


def _solution(model, trim_result, problem: WakeProblem, system, geometry, gamma_el, loads, *, options: dict,
              history, changes, iterations: int, elapsed: float, peak, near_wake_inflow: float,
              march_periodicity=None, march_start: int | None = None) -> WakeSolution:
    """The `WakeSolution` of a converged wake: nodes `geometry` (n_ψ, n_tr, n_ζ, 3) [m]
    of the reference blade, its bound circulation `gamma_el` (n_ψ, n_a) [m²/s], the
    `WakeSystem` built from it and the blade `loads` with the wake's inflow (None:
    computed here); the periodicity of a march at the start, if any, and the
    revolution of the march the solve started from."""
    rm, grid, kin = model.rotor, problem.grid, problem.kinematics
    R, Om, nb, n_psi = rm.radius, rm.omega, rm.n_blades, problem.grid.n_psi
    blade_idx = problem.blade_index
    lam_w, v_el = problem.element_inflow(system, geometry)
    blade_inflow = problem.blade_inflow(lam_w)
    lam_all = blade_inflow[0]
    if loads is None:
        loads = problem.loads(lam_w, blade_inflow)
    rc0, viscosity = problem.initial_core_radius, problem.viscosity
    tip_vortex = geometry[:, 0][blade_idx.T]  # (Nb, n_ψ, n_ζ, 3)
    root = geometry[:, 1][blade_idx.T] if problem.root_vortex else None
    k = np.arange(grid.n_zeta - 1)
    strength = system.gamma[(np.arange(n_psi)[:, None] - k) % n_psi, 0]
    cores = core_radius((k + 0.5) * grid.dpsi, strength, Om, rc0, viscosity=viscosity)
    rho = model.density
    gamma_all = bound_circulation(model, loads)  # (n_ψ, Nb, n_a)
    U = loads.mach * model.speed_of_sound
    dL = rho * U * gamma_all * rm.wa  # element lift [N]
    norm_p = rho * math.pi * R**2 * (Om * R) ** 3
    cpi = float(np.mean(np.sum(dL * lam_all, axis=(-1, -2))) * Om * R / norm_p)
    harmonics = fit_linear_inflow(lam_w, rm.ra, grid.psi, rm.wa, R)
    psib = grid.psi[:, None] + 2.0 * math.pi * np.arange(nb) / nb
    rb = rm.ra / R
    lam_lin = harmonics[0] + rb * (harmonics[1] * np.sin(psib)[..., None] + harmonics[2] * np.cos(psib)[..., None])
    cpi_lin = float(np.mean(np.sum(dL * lam_lin, axis=(-1, -2))) * Om * R / norm_p)
    ctc = loads.thrust_coefficients.mean(axis=0)
    return WakeSolution(
        aircraft=model.aircraft.name,
        condition=trim_result.condition,
        n_blades=nb,
        radius=R,
        omega=Om,
        dpsi=grid.dpsi,
        turns=int(options["turns"]),
        psi=grid.psi,
        wake_age=grid.zeta,
        tip_vortex=tip_vortex,
        tip_circulation=system.gamma[:, 0].copy(),
        root_vortex=root,
        release_radii=np.hypot(system.release[..., 0], system.release[..., 1]),
        strength=strength,
        core_radius=cores,
        radii=np.array(rm.ra),
        weights=np.array(rm.wa),
        bound_circulation=gamma_el,
        inflow=lam_w,
        induced_velocity=v_el,
        inflow_harmonics=harmonics,
        thrust_coefficient=float(ctc[0]),
        moment_coefficients=np.array(ctc[1:]),
        induced_power_coefficient=cpi,
        linear_induced_power_coefficient=cpi_lin,
        element_lift=dL[:, 0, :],
        free_stream=kin.free_stream,
        rates=kin.rates,
        rms_history=np.array(history),
        circulation_history=np.array(changes),
        wake_iterations=iterations,
        elapsed=elapsed,
        options=options,
        peak_elements=np.asarray(peak),
        near_wake_inflow=near_wake_inflow,
        march_periodicity=None if march_periodicity is None else np.asarray(march_periodicity),
        march_start=march_start,
    )


def continue_wake(model, wake: WakeSolution, wake_trim, trim_result, *, max_steps: int = 300,
                  progress: bool = True, on_step=None) -> WakeSolution:
    """The wake of `trim_result` followed from `wake`, the wake of another trim, by
    pseudo-arclength continuation (`helidyn.wake.continuation.follow_kinematics`).

    The settings are the wake's own (its ``options``: grid, cores, closure); the
    blade kinematics go from `wake_trim`'s to `trim_result`'s along the blend of
    their states and controls, and the branch of periodic wakes is followed through
    the folds where a solve from the helix or a warm start stalls. The roll-up's
    peak elements are those `solve_wake` holds for the target (of its trim's own
    circulation): they are taken at the start and the start solved again with them
    (Newton, then pseudo-transient continuation), or where that fails the branch is
    followed with the start's and they are taken at the end. A start not solved to
    the periodic equations' tolerance (relaxed only) is solved the same way first.

    Where both converge it ends on `solve_wake`'s wake (UH-60A, μ = 0.25 to 0.27, 30°
    grid, one-chord core: to 1e-6 R, `tests/wake/test_arclength.py`). Where the
    branch from the start folds before the target, it stops after `max_steps` (or
    when the branch turns back past the start) and says where it turned back: UH-60A, 15° grid, 2 + 2 turns, the root vortex on the tip's 0.1-chord core, from
    μ = 0.2 towards 80 kt the branch folds back at μ = 0.1896; with the half-chord
    root core (`physical_core_wake_options`) from μ = 0.12 towards 0.125 at 0.1203
    (`helidyn.wake.continuation`).

    Parameters
    ----------
    model : Model
    wake : WakeSolution
        Solved by `solve_wake` (or this function) for `wake_trim`.
    wake_trim, trim_result : TrimResult
        The trims of the start and of the target (same model).
    max_steps : int
        Arclength steps allowed.
    progress : bool
        Show the homotopy parameter reached (tqdm).
    on_step : callable, optional
        Called with each accepted `helidyn.wake.continuation.ArclengthStep` (the
        branch's s, ds/dh and λ_nw: `studies/wake_branch.py` draws them).

    Returns
    -------
    WakeSolution
        Its ``options`` are the wake's; ``elapsed`` the continuation's wall time [s];
        no relaxation history (``rms_history`` empty).

    Raises
    ------
    TypeError, ValueError
        If an argument is of the wrong type or `wake` is not of `model`'s aircraft.
    WakeConvergenceError
        If the continuation stops (the message gives the homotopy parameter reached).
    """
    from .._checks import count

    _check_model_and_trims(model, wake_trim=wake_trim, trim_result=trim_result)
    count("max_steps", max_steps, 1)
    if not isinstance(wake, WakeSolution):
        raise TypeError(f"wake must be a WakeSolution; got {type(wake).__name__}")
    if wake.aircraft != model.aircraft.name:
        raise ValueError(f"wake is of the {wake.aircraft}, model of the {model.aircraft.name}")
    t0 = time.perf_counter()
    rates = wake.options.get("rates")
    start = PeriodicWake.of_solution(model, wake, blade_kinematics(model, wake_trim, wake.psi, rates=rates))
    target = blade_kinematics(model, trim_result, wake.psi, rates=rates)
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=1.0, desc="wake continuation", leave=False, bar_format="{l_bar}{bar}| s = {n:.4f}")
    try:
        tolerance = float(wake.options.get("newton_tolerance", 1e-9))
        peak = _trim_peaks(model, start.problem.with_kinematics(target))

        def show(step):
            if bar is not None:
                bar.n = min(max(step.s, 0.0), 1.0)
                bar.refresh()
            if on_step is not None:
                on_step(step)

        end = _follow_to_peaks(start, target, peak, tolerance, max_steps=max_steps, progress=show)
    except WakeNewtonError as err:
        raise WakeConvergenceError(f"wake continuation: {err}", []) from None
    finally:
        if bar is not None:
            bar.close()
    problem = end.problem
    system, _ = problem.system(end.circulation, end.near_wake_inflow, previous_peak=end.peak)
    return _solution(model, trim_result, problem, system, end.geometry, end.circulation, None,
                     options=dict(wake.options), history=[], changes=[0.0], iterations=0,
                     elapsed=time.perf_counter() - t0, peak=end.peak, near_wake_inflow=end.near_wake_inflow)


def _follow_to_peaks(start: PeriodicWake, target, peak, tolerance: float, **settings) -> PeriodicWake:
    """`follow_kinematics` from `start` to the kinematics `target`, ending with the
    roll-up's peak elements `peak`: taken at the start, where the wake is solved, or
    where that fails, at the end."""
    from .continuation import follow_kinematics

    try:
        swapped = _with_peaks_of(start, peak, tolerance)
    except WakeNewtonError:
        end, _ = follow_kinematics(start, target, tolerance=tolerance, **settings)
        return _with_peaks_of(end, peak, tolerance)
    return follow_kinematics(swapped, target, tolerance=tolerance, **settings)[0]


def _trim_peaks(model, problem: WakeProblem) -> np.ndarray:
    """The peak elements `solve_wake` rolls up at for `problem`'s kinematics: those of
    the trim's own bound circulation (held from there on with `peak_hysteresis`)."""
    kin = problem.kinematics
    gamma = bound_circulation(model, element_loads(model, kin.y, kin.u, kin.psi))[:, 0, :]
    return problem.system(gamma, 0.0)[1]


def _with_peaks_of(periodic: PeriodicWake, peak, tolerance: float) -> PeriodicWake:
    """`periodic` solved to `tolerance` with the roll-up's peak elements `peak` (Newton,
    then pseudo-transient continuation, from its present unknowns)."""
    peak = np.asarray(peak, dtype=int)
    if not np.array_equal(peak, periodic.peak):
        periodic = PeriodicWake(periodic.problem, periodic.geometry, periodic.circulation,
                                periodic.near_wake_inflow, peak)
    if not float(np.max(np.abs(periodic.residual(periodic.pack())))) < tolerance:
        try:
            periodic.solve(tolerance=tolerance, max_steps=15)
        except WakeNewtonError:
            periodic.solve(tolerance=tolerance, method="continuation", max_steps=200)
    return periodic


@dataclass(frozen=True)
class _Start:
    """A start of the circulation passes: the reference blade's nodes (n_ψ, n_tr, n_ζ, 3)
    [m], the `WakeSystem` of its bound circulation Γ (n_ψ, n_a) [m²/s], the roll-up's
    peak elements it was built with, the march revolution it is the end of (None: not
    marched) and whether the march had settled there."""

    geometry: np.ndarray
    system: object
    gamma: np.ndarray
    peak: object
    revolution: int | None = None
    settled: bool = False


@dataclass(frozen=True)
class _PassSettings:
    """`solve_wake`'s settings of the circulation passes and the periodic solve."""

    relaxation: float
    wake_tolerance: float
    max_iterations: int
    circulation_loop: bool
    circulation_tolerance: float
    circulation_relaxation: float
    max_circulation_iterations: int
    newton: bool
    newton_start: float
    newton_tolerance: float
    newton_method: str
    newton_steps: int | None
    core_continuation: float | None
    final_core_radius: float
    progress: bool


def _circulation_passes(model, problem: WakeProblem, last_peak: list, start: _Start, s: _PassSettings):
    """The circulation loop of `solve_wake` from `start` (Theodore 2000, Fig. 3.4, the
    wake part): relax the wake, renew the bound circulation with its inflow, under-
    relaxed, until it settles, or hand the periodic wake equations to
    `PeriodicWake.solve` once the change is below `newton_start`.

    Returns (problem, system, geometry, Γ, loads, the near-wake inflow, the relaxation's
    RMS history, the circulation changes, the relaxation iterations); `problem` is
    the core continuation's where there is one. `last_peak[0]` holds the roll-up's
    peak elements of the last system built.

    Raises
    ------
    WakeConvergenceError
        If the relaxation, the periodic solve or the loop does not converge.
    """
    continuation = bool(s.newton) and s.newton_method == "continuation"
    system, geometry, gamma_el = start.system, start.geometry, start.gamma

    def build(gamma, lam_nw):  # on the present problem (the core continuation replaces it)
        built, last_peak[0] = problem.system(gamma, lam_nw, previous_peak=last_peak[0])
        return built

    history: list[float] = []
    changes: list[float] = []
    iterations = 0
    bar = None
    if s.progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=s.max_circulation_iterations, desc="circulation loop", leave=False)
    try:
        for npass in range(1, s.max_circulation_iterations + 1):
            try:
                res = relax_wake(system, geometry, relaxation=s.relaxation, tolerance=s.wake_tolerance,
                                 max_iterations=s.max_iterations, progress=s.progress, label=f"wake pass {npass}",
                                 on_stall="return" if continuation else "raise")
            except WakeConvergenceError as err:
                raise WakeConvergenceError(f"circulation pass {npass}: {err}", history + list(err.rms_history)) from None
            history += list(res.rms_history)
            iterations += res.iterations
            geometry = res.geometry
            lam_w, _ = problem.element_inflow(system, geometry)  # (n_ψ, n_a)
            lam_all, lam_mean = problem.blade_inflow(lam_w)  # (n_ψ, Nb, n_a)
            loads = problem.loads(lam_w, (lam_all, lam_mean))
            new_el = bound_circulation(model, loads)[:, 0, :]
            change = float(np.sqrt(np.mean((new_el - gamma_el) ** 2)) / max(np.max(np.abs(gamma_el)), 1e-12))
            changes.append(change)
            if bar is not None:
                bar.update(1)
                bar.set_postfix(dgamma=f"{change:.2e}")
            if not np.all(np.isfinite(new_el)):
                raise WakeConvergenceError(f"circulation pass {npass}: non-finite bound circulation", history)
            if not s.circulation_loop:  # the wake of the trim's circulation; Γ not updated
                return problem, system, geometry, gamma_el, loads, lam_mean, history, changes, iterations
            if change < s.circulation_tolerance and not s.newton:
                return problem, system, geometry, new_el, loads, lam_mean, history, changes, iterations
            if s.newton and change < s.newton_start:
                periodic = PeriodicWake(problem, geometry, gamma_el, lam_mean, last_peak[0])
                try:
                    _periodic_solve(periodic, s.newton_tolerance, s.newton_method, s.newton_steps, start.settled)
                    if s.core_continuation is not None:
                        periodic, _ = continue_in_core(periodic, s.final_core_radius, progress=None if bar is None else (
                            lambda step: bar.set_postfix(core=f"{step.core_radius:.3g} m", newton=step.newton_steps)))
                        problem = periodic.problem
                except WakeNewtonError as err:
                    raise WakeConvergenceError(f"circulation pass {npass}: {err}", history) from None
                geometry, gamma_el = periodic.geometry, periodic.circulation
                system = build(gamma_el, periodic.near_wake_inflow)
                lam_w, _ = problem.element_inflow(system, geometry)
                lam_all, lam_mean = problem.blade_inflow(lam_w)
                loads = problem.loads(lam_w, (lam_all, lam_mean))
                changes.append(0.0)
                return problem, system, geometry, gamma_el, loads, lam_mean, history, changes, iterations
            gamma_el = gamma_el + s.circulation_relaxation * (new_el - gamma_el)
            system = build(gamma_el, lam_mean)
    finally:
        if bar is not None:
            bar.close()
    raise WakeConvergenceError(
        f"circulation loop did not converge in {s.max_circulation_iterations} passes: bound-circulation change "
        f"{changes[-1]:.2e} (tolerance {s.circulation_tolerance:.1e}); changes: "
        f"{', '.join(f'{c:.1e}' for c in changes[-5:])}", history)


def _periodic_solve(periodic: PeriodicWake, tolerance: float, method: str, steps, settled: bool) -> None:
    """`PeriodicWake.solve` by `method`; from a march that `settled` Newton's method
    first (the marched wake is then near the periodic wake, and the pseudo-time
    dynamics of the continuation need not have that wake as an attractor:
    `helidyn.wake.marching`), `method` if Newton fails."""
    if settled and method != "newton":
        try:
            periodic.solve(tolerance=tolerance, method="newton")
            return
        except WakeNewtonError:
            pass
    periodic.solve(tolerance=tolerance, method=method, max_steps=steps)


def _marched(problem: WakeProblem, build, peak_memory: list, start: _Start, revolutions: tuple,
             tolerance: float, circulation_relaxation: float, progress: bool):
    """The wake marched in time from `start` (`march_wake`) until a revolution
    changes it by less than `tolerance`, for at most ``revolutions[1]``
    revolutions, the bound circulation renewed after each revolution with that
    revolution's inflow (under-relaxed by `circulation_relaxation`; 0: held) by
    `build`, whose roll-up peaks `peak_memory[0]` holds.

    Returns (the march's periodicity over every revolution marched, the starts of the
    circulation passes): where the last change is below `SETTLED_PERIODICITY`, the
    last revolution's alone (settled); else those of revolutions ``revolutions[0]``
    and, every ``revolutions[2]`` (None: none) after it, the later ones marched, in
    that order.
    """
    first, settle, every = revolutions
    wanted = {first} | (set(range(first + every, settle + 1, every)) if every else set())
    state = {"gamma": start.gamma, "system": start.system, "done": 0, "kept": []}

    def update(revolution):
        state["done"] += 1
        if state["done"] in wanted:
            state["kept"].append(_Start(revolution, state["system"], state["gamma"], peak_memory[0], state["done"]))
        if circulation_relaxation > 0.0:
            lam_w, _ = problem.element_inflow(state["system"], revolution)
            state["gamma"] = state["gamma"] + circulation_relaxation * (problem.circulation(lam_w) - state["gamma"])
            state["system"] = build(state["gamma"], float(lam_w.mean()))
        return state["system"]

    marched = march_wake(start.system, start.geometry, revolutions=settle, settle_tolerance=tolerance,
                         progress=progress, update=update)
    done = marched.periodicity.size  # `update` sees every revolution's end but the last's
    last = _Start(marched.geometry, marched.system, state["gamma"], peak_memory[0], done,
                  bool(marched.periodicity[-1] < SETTLED_PERIODICITY))
    if last.settled or not state["kept"]:
        return marched.periodicity, [last]
    return marched.periodicity, state["kept"] + ([last] if done in wanted else [])


def _check_coarse_grid(coarse_dpsi, dpsi: float, newton: bool, core_continuation) -> None:
    """`coarse_dpsi` a Δψ [rad] coarser than `dpsi`, the periodic solve on and no core
    continuation."""
    from .._checks import positive

    positive("coarse_dpsi", coarse_dpsi, unit=" [rad]")
    if not coarse_dpsi > dpsi:
        raise ValueError(f"coarse_dpsi must be coarser than dpsi ({dpsi:g} rad); got {coarse_dpsi!r}")
    if not newton:
        raise ValueError("coarse_dpsi needs newton=True (the interpolated wake is finished by the periodic solve)")
    if core_continuation is not None:
        raise ValueError("coarse_dpsi and core_continuation exclude each other (two ways to start the same solve)")


def _coarse_wake(model, trim_result, settings: dict) -> WakeSolution:
    """The wake of `solve_wake`'s `settings` solved on the grid Δψ = coarse_dpsi."""
    coarse = settings["coarse_dpsi"]
    try:
        return solve_wake(model, trim_result, **(settings | {"dpsi": coarse, "coarse_dpsi": None}))
    except WakeConvergenceError as err:
        raise WakeConvergenceError(f"coarse grid (dpsi {math.degrees(coarse):g} deg): {err}", err.rms_history) from None


def _warm_start(ws, grid, root_vortex: bool, circulation_shape) -> tuple[np.ndarray, np.ndarray]:
    """The reference blade's vortex nodes of the wake `ws`, shape (n_ψ, n_tr, n_ζ, 3),
    and its bound circulation, shape (n_ψ, n_a), checked to fit `grid`; a wake on
    another Δψ is interpolated (`helidyn.wake.sequencing.interpolate_wake`)."""
    if not isinstance(ws, WakeSolution):
        raise TypeError(f"warm_start must be a WakeSolution or None; got {type(ws).__name__}")
    if ws.tip_vortex.shape[1] != grid.n_psi:
        return interpolate_wake(ws, grid, circulation_shape[1], root_vortex)
    fits = (ws.n_blades == grid.n_blades and ws.tip_vortex.shape[1:3] == (grid.n_psi, grid.n_zeta)
            and (ws.root_vortex is not None) == bool(root_vortex)
            and np.shape(ws.bound_circulation) == tuple(circulation_shape))
    if not fits:
        raise ValueError("warm_start must be a wake on the same grid (blades, azimuths, wake nodes, elements) with "
                         f"the same vortices: got nodes {ws.tip_vortex.shape[:3]}, circulation "
                         f"{np.shape(ws.bound_circulation)}, root vortex {ws.root_vortex is not None}; expected "
                         f"({grid.n_blades}, {grid.n_psi}, {grid.n_zeta}), {tuple(circulation_shape)}, "
                         f"{bool(root_vortex)}")
    return ws.reference_trailers(), np.array(ws.bound_circulation, dtype=float)
