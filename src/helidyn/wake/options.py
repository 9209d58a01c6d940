"""Settings of `solve_wake` for hover, forward flight, and the trims with the wake.

`forward_flight_wake_options` gives the free-wake settings with which the circulation
loop converges in forward flight with a numerical core, `physical_core_wake_options`
those with the physical core, `hover_wake_options` the hover wake's on any grid; pass
them on as ``**options`` to
`helidyn.solve_wake`, `helidyn.trim_with_wake` or `helidyn.analysis.compare.compare_inflow`.
`trim_wake_options` chooses, by advance ratio, the settings of a trim with the wake
(`helidyn.trim_with_wake`) and of the linear models built on it: those of the report,
the free-wake studies and ``helidyn linearize --free-wake``.
"""

from __future__ import annotations

import math

import numpy as np

from .relaxation import check_far_wake_velocity

__all__ = ["HOVER_ADVANCE_RATIO", "PHYSICAL_CORE_ADVANCE_RATIO", "THICK_CORE_ADVANCE_RATIO",
           "forward_flight_wake_options", "hover_wake_options", "physical_core_wake_options", "trim_wake_options"]

#: Advance ratio up to which `trim_wake_options` gives the hover settings.
HOVER_ADVANCE_RATIO = 0.05

#: Advance ratio below which `trim_wake_options`' forward-flight wake has a two-chord
#: numerical core (one chord from there on); about 50 kt on the UH-60A, between the
#: 40 kt (μ = 0.09) that needs two chords and the 60 kt (μ = 0.14) that settles with one.
THICK_CORE_ADVANCE_RATIO = 0.12

#: Advance ratio from which `trim_wake_options`' forward-flight wake has the physical
#: core (``core="physical"``); about 77 kt on the UH-60A, between the 70 kt (μ = 0.16)
#: where the trim loop with it does not settle and the 80 kt (μ = 0.19) where it does.
PHYSICAL_CORE_ADVANCE_RATIO = 0.18


def forward_flight_wake_options(model, *, fine: bool = False, core: float | None = None) -> dict:
    """Free-wake settings with which the circulation loop converges in forward flight.

    UH-60A at μ = 0.05–0.3 (`tests/wake/test_solve.py`): the trim's peak elements held
    for the tip-vortex strength (`peak_hysteresis=1`), a numerical wake core, a
    one-chord vortex–blade interaction core, wake and circulation relaxation 0.25 and
    0.5. With the default 0.4- and 0.6-chord cores the relaxation is taken to
    RMS(Δr)/R 2e-3 and the wake finished by Newton–Krylov on the periodic equations
    (``newton=True``): on the UH-60A with GenHel's profile-drag increment at μ = 0.19
    the relaxation alone stalls at 5.8e-4 against its 1e-4 tolerance. The cores of one
    chord and more (`core`) converge by relaxation alone and keep it.

    Parameters
    ----------
    model : Model
        Gives the blade chord.
    fine : bool
        False (default): Δψ = 15°, 3 turns, 0.4-chord core. True: Δψ = 10°, 4 turns of
        which one free (`far_turns=3`), 0.6-chord core; with two free turns the
        residual grows with wake age at the rolled-up edges and the relaxation stalls.
    core : float, optional
        The numerical wake core in chords instead (the trim loop with the wake,
        `helidyn.trim_with_wake`, needs 1: with 0.4 or 0.6 the wake of the re-trimmed
        aircraft stalls, and already the Pitt–Peters trim at μ = 0.19 does).

    Returns
    -------
    dict
        Keyword arguments of `helidyn.solve_wake`.
    """
    chord = float(np.mean(model.rotor.chord))
    options = {"relaxation": 0.25, "circulation_relaxation": 0.5, "element_core_radius": chord,
               "peak_hysteresis": 1.0, "max_iterations": 500}
    if fine:
        options.update(dpsi=math.radians(10.0), turns=4, far_turns=3, initial_core_radius=0.6 * chord)
    else:
        options.update(dpsi=math.radians(15.0), turns=3, initial_core_radius=0.4 * chord)
    if core is not None:
        options["initial_core_radius"] = float(core) * chord
    else:
        options.update(wake_tolerance=2e-3, newton=True)
    return options


def physical_core_wake_options(model, *, dpsi_deg: float = 10.0, free_turns: int = 2, far_turns: int = 2,
                               continuation_core: float | None = None, far_wake_velocity: str = "trailer",
                               coarse_dpsi_deg: float | None = None, root_core: float | None = 0.5,
                               march_revolutions: int = 30, march_settle_revolutions: int = 90,
                               march_retry_every: int | None = 15) -> dict:
    """Forward-flight free-wake settings with the physical core and vortex merging.

    The free vortices keep `solve_wake`'s physical core (Vatistas n = 2, 0.1 chord,
    Ramasamy–Leishman growth) and see each other through the merging core
    (`helidyn.wake.merging`); the near-wake sheet has the bound vortices' half-chord
    core, the root vortex a half-chord initial core of its own (`root_core`), and the
    blade elements see the free vortices through a one-chord
    vortex–blade interaction core; the roll-up's peak elements are held at the trim's
    (`peak_hysteresis=1`); the wake is marched in time from the helix, the
    circulation renewed each revolution (`helidyn.wake.marching`), until it settles
    (1e-4 R a revolution) or for 90 revolutions, and started from where it settled or,
    if it did not, from its 30th revolution (and, where the solve from that fails,
    from its 45th, 60th, 75th and 90th in turn); then relaxed (at most
    300 iterations) and the periodic wake equations solved to |F|∞ < 1e-9: by
    Newton's method where the march settled, else (or where Newton fails) by
    pseudo-transient continuation (`newton_method="continuation"`, at most 200 steps).

    The root vortex stands for the inboard trailed vorticity, rolled up from half the
    span (a diffuse vortex, like the near-wake sheet it continues), not for a
    concentrated tip vortex. On the tip vortex's 0.1-chord core it carries a nearly
    neutral mode of the periodic wake: following the branch of wakes in μ
    (`helidyn.wake.continuation.follow_kinematics`) from μ = 0.2 towards 80 kt, the
    branch folds back at μ = 0.1896 and snakes there while the root vortex's second
    free turn changes shape by up to 0.24 R and the tip vortex by 0.04 R
    (`helidyn.wake.continuation`); those folds are the holes below.

    `studies/wake_convergence.py` measures where it converges (2 cores):

    * With the march (the default), two free and two far-wake turns, μ = 0.05, 0.1,
      0.15, 0.2, 0.3 and 0.35: on the 15° grid both aircraft at all six (UH-60A 1–34 s,
      Bo105 2–24 s); on the 10° grid (one core) the Bo105 at all six (3–76 s) and the
      UH-60A at 0.15 (31 s), 0.2, 0.3 and 0.35 (4–13 s), failing at 0.1, where the
      march never settles (0.05–0.07 R a revolution for 200 revolutions; the solve
      from each of its 30th, 45th, 60th, 75th and 90th revolutions stalls at |F|∞
      0.09–0.14, 425 s in all with one BLAS thread and 375 s with two, and from every
      10th from the 30th to the 180th at 0.09–0.10, 1098 s; three free turns, grid
      sequencing from the 15° wake through 12.86° and the converged 5° wake (below)
      interpolated to the 10° or the 7.5° grid fail too, |F|∞ 0.13–0.46). The UH-60A
      at 0.05 converges from the 30th revolution with two BLAS threads (97 s, λ0
      0.0436, C_T 0.00568) and not with one (|F|∞ stalls at 9e-3; numba's thread
      count changes nothing):
      where the march stays aperiodic its state after 30 revolutions, and with it
      whether the continuation converges, hangs on the rounding of numpy's linear
      algebra (``OMP_NUM_THREADS``). With one BLAS thread the retry
      (``march_retry_every``) converges it from the 45th revolution (51 s from
      there) onto the same wake (λ0 0.0436, C_T 0.00568). At 0.15 the march
      wanders at 0.03–0.04 R a revolution for 35 revolutions and then settles within
      25 (1e-4 at the 60th): the wait to 90
      (``march_settle_revolutions``) gains it; started from the 60th revolution's wake
      instead (``march_revolutions=60``) both aircraft's 0.05 fail, where the march
      stays aperiodic (0.2 R a revolution for 150 revolutions) and the continuation
      converges from some of its states and not from others, hence the start at the
      30th where it does not settle. From the helix (``march_revolutions=0``,
      below) the 10° grid loses the UH-60A's 0.05 and the Bo105's 0.05 and 0.2. Where
      both starts converge λ0 agrees to the four digits printed, but for the UH-60A at
      0.1 on the 15° grid (0.0243 against 0.0242). On the 5° grid
      (one core) the Bo105 at 0.1, 0.15, 0.2, 0.3 and 0.35 (75–794 s) and, with the
      retries, at 0.05 from the march's 90th revolution (2706 s with the other core
      busy; λ0 0.0417, C_T 0.00465 against λ0 0.0425 on 10°; from the 30th it does not
      converge in 600 continuation steps either, |F|∞ 0.06 and falling slowly), the
      UH-60A at 0.05 (235–375 s; λ0 0.0440, C_T 0.00563 against 0.0448 and 0.00553
      on the 15° grid), 0.1 (from the march's 45th revolution, 935 s with the other
      core busy; λ0 0.0252, C_T 0.00568 against 0.0243 on 15°; without the wait and
      the retries it had failed from the 30th), 0.2, 0.3 and 0.35 (26–178 s), not at
      0.15 (from none of the five starts, 3397 s with the other core busy, |F|∞
      0.15–0.25).

    From the helix (``march_revolutions=0``):

    * With the root vortex's half-chord core (the default), 15° grid, two free and two
      far-wake turns: the UH-60A at 16 of the 17 advance ratios from 0.05 to 0.35
      (6–98 s), failing only at 0.125 (|F|∞ 0.016); it converges at 0.12, 80 kt
      (37 s, λ0 0.0145 against Pitt–Peters' 0.0145, k_x 1.58) and 0.28, holes of the
      0.1-chord root vortex. The Bo105 at all nine tried (0.05, 0.1, 0.12, 0.15, 0.186,
      0.2, 0.25, 0.3, 0.35; 6–43 s). Against the 0.1-chord root vortex (tip closure,
      where both converge) λ0 moves by 0.4–2.5 % at μ ≥ 0.1 (the blade elements see
      the wake through their one-chord core), by 8 % at 0.05 (0.0448 against 0.0415;
      the two closures differ by 5.5 % there too). The 0.125 hole is a gap between
      folds: the branch followed up from μ = 0.12 turns back at 0.1203, the one
      followed down from 0.15 at 0.1475 (`helidyn.wake.continue_wake`).
    * With the half-chord root core, 10° grid, 2 + 2 turns: the UH-60A at μ = 0.186
      (51 s, λ0 0.0144), 0.2, 0.3 and 0.35 (13–54 s), failing at 0.05, 0.1 and 0.15
      (|F|∞ 0.07–0.23); the Bo105 at 0.1, 0.15, 0.3 and 0.35 (5–61 s), failing at 0.05
      and 0.2 from the helix; sequenced from the 15° wake (`coarse_dpsi_deg=15`) 0.2
      converges (128 s in all, λ0 0.0131) and 0.05 does not. Against the 0.1-chord
      root core it gains the UH-60A's 80 kt and the Bo105's 0.3 and loses the
      UH-60A's 0.05, and the sequenced UH-60A at 0.15 (below) stalls at |F|∞ 0.17.
      On this grid the branches fold right beside the wakes that converge: followed
      from the UH-60A's μ = 0.186 towards 0.15 the branch turns back at μ = 0.185
      (s = 0.028) and snakes there; from the Bo105's 0.15 towards 0.2 it slows to
      ds/dh 0.045 by μ = 0.151.
    * With the root vortex on the tip's 0.1-chord core (``root_core=None``), 15° grid,
      two free and two far-wake turns: both aircraft at μ = 0.05, 0.1, 0.15,
      0.2, 0.3 and 0.35, the UH-60A in 25–116 s, the Bo105 in 21–417 s. Between them
      the UH-60A has point holes: of 17 advance ratios from 0.05 to 0.35 it fails at
      0.12, 0.125, 0.186 (80 kt: the continuation stalls at |F|∞ 0.09) and 0.28 and
      converges at 0.18 and 0.279. With the far wake on the tip vortex's end velocity
      (`far_wake_velocity="tip"`) it converges at 80 kt (72 s) but fails at 0.18
      instead (`helidyn.wake.WakeSystem`); the Bo105 converges with it at all of
      μ = 0.05–0.35 tried (nine, 3–64 s). In a hole (UH-60A, μ = 0.125, tip) every
      step of the continuation is accepted with Δτ at 0.1–1 and |F|∞ wanders at
      0.03–0.2: the pseudo-time dynamics does not settle and the steps never become
      Newton's; growing Δτ by at least 1.5 a step reaches |F|∞ 2e-3, then the long
      steps overshoot, and Newton–Krylov with an Armijo line search from that best
      iterate takes steps of 2.5e-4 with ‖F‖ falling 0.03 % a step: a local minimum
      of ‖F‖ rather than a nearby root. The core continuation from 0.3 chord stalls
      there too (7 minutes, either closure; its Newton at |F|∞ 2e-3–5e-3; with each
      trailer's far wake the last secant slopes ‖dz/dr_c0‖ 256 and 347 /m, growing).
      The converged wakes are stable fixed points of the pseudo-time dynamics
      dz/dτ = F: the rightmost eigenvalue of the Jacobian (ARPACK) is −0.25 and −0.22
      (real) beside the 80 kt hole (μ = 0.175 and 0.2), −0.06 ± 0.30i at 0.15, and
      −0.09 ± 0.52i at 80 kt with the tip closure. That did not foretell the fold the
      branch from μ = 0.2 meets at 0.1896, found only by following it (above).
    * With the 0.1-chord root core and one far turn instead, the Bo105 fails at
      μ = 0.05 and 0.1: at 0.05 the branch of wakes followed down from a 0.3-chord
      core folds at 0.2775 chord (`helidyn.wake.continuation`). The short far wake,
      not the core, is at fault.
    * With the 0.1-chord root core, 10° grid, 2 + 2 turns: the UH-60A at μ = 0.05,
      0.2, 0.3 and 0.35 (20–160 s),
      the Bo105 at 0.1, 0.15 and 0.35; the others do not settle (the pseudo-time
      dynamics of the geometry wanders, with three far turns too).
    * Grid sequencing from the 15° wake (`coarse_dpsi_deg=15`, with the tip closure
      and the 0.1-chord root core) converges the UH-60A at μ = 0.15 on the 10° grid
      (155 s in all) and the Bo105 at 0.2, but loses the UH-60A at 0.05 and the Bo105
      at 0.1 and 0.15, and at the Bo105's 0.05 it reaches another periodic wake than
      the core continuation's (`helidyn.wake.sequencing`).

    Solving the wake with a thicker core first and following it down to the physical
    one (`continuation_core`, `helidyn.wake.continuation`; measured with the root
    vortex on the tip's core, both thick at the start) converges the UH-60A at
    μ = 0.15 on the 10° grid (from 0.3 chord, 51 minutes), the Bo105 at μ = 0.05 on
    the 10° grid (from 0.3 chord, 307 s) and the UH-60A at 80 kt on the 15° grid with
    one far turn (from 0.2 chord, 26 minutes); with the tip closure the Bo105 at
    μ = 0.05 on the 10° grid in 159 s (λ0 0.0419, the 15° wake's 0.0423). It is slow
    where each step's Newton takes 8–36 steps.

    Parameters
    ----------
    model : Model
        Gives the blade chord.
    dpsi_deg : float
        Δψ = Δζ [deg].
    free_turns, far_turns : int
        Free turns and far-wake turns.
    continuation_core : float, optional
        Solve first with this r_c0 [chords] (above 0.1) and continue down to the
        physical core (`solve_wake`'s `core_continuation`).
    far_wake_velocity : {"trailer", "tip"}
        The far wake of each trailer convected with its own end velocity (default),
        or every trailer's with the tip vortex's (`solve_wake`).
    coarse_dpsi_deg : float, optional
        On a grid finer than this Δψ [deg], solve the wake on it first and start from
        that wake interpolated (`solve_wake`'s `coarse_dpsi`, grid sequencing); None
        (default): from the helix. Not with `continuation_core`.
    root_core : float or None
        r_c0 of the root vortex [chords] (`solve_wake`'s `root_core_radius`), default
        0.5; None: the tip vortex's physical core.
    march_revolutions : int
        Start from the wake marched in time from the helix, the circulation renewed
        each revolution, until a revolution changes it by less than 1e-4 R or for at
        most this many revolutions (`solve_wake`'s `march_revolutions`,
        `helidyn.wake.marching`), default 30; 0: the relaxation from the helix.
    march_settle_revolutions : int
        March on, up to this many revolutions in all, while the wake has not settled
        (`solve_wake`'s `march_settle_revolutions`), default 90; where it does not
        settle the start stays at revolution `march_revolutions`.
    march_retry_every : int or None
        Where the march does not settle and the solve from revolution
        `march_revolutions` fails, start again from every this many revolutions after
        it, up to `march_settle_revolutions` (`solve_wake`'s `march_retry_every`),
        default 15 (the 30th, 45th, 60th, 75th and 90th); None: one start.

    Returns
    -------
    dict
        Keyword arguments of `helidyn.solve_wake`.
    """
    from .._checks import count, positive

    positive("dpsi_deg", dpsi_deg, unit=" [deg]")
    count("free_turns", free_turns, 1)
    count("far_turns", far_turns, 0)
    if continuation_core is not None:
        positive("continuation_core", continuation_core, unit=" [chords]")
    check_far_wake_velocity(far_wake_velocity)
    if root_core is not None:
        positive("root_core", root_core, unit=" [chords]")
    if coarse_dpsi_deg is not None:
        positive("coarse_dpsi_deg", coarse_dpsi_deg, unit=" [deg]")
    count("march_revolutions", march_revolutions, 0)
    count("march_settle_revolutions", march_settle_revolutions, march_revolutions)
    if march_retry_every is not None:
        count("march_retry_every", march_retry_every, 1)
    sequenced = coarse_dpsi_deg is not None and float(coarse_dpsi_deg) > float(dpsi_deg) and continuation_core is None
    chord = float(np.mean(model.rotor.chord))
    return {"dpsi": math.radians(float(dpsi_deg)), "turns": int(free_turns) + int(far_turns),
            "far_turns": int(far_turns), "far_wake_velocity": far_wake_velocity,
            "vortex_merging": True, "near_wake_core_radius": 0.5 * chord,
            "element_core_radius": chord, "peak_hysteresis": 1.0, "relaxation": 0.25, "circulation_relaxation": 0.5,
            "max_iterations": 300, "newton": True, "newton_method": "continuation", "newton_start": 1.0,
            "newton_steps": 200, "coarse_dpsi": math.radians(float(coarse_dpsi_deg)) if sequenced else None,
            "core_continuation": None if continuation_core is None else float(continuation_core) * chord,
            "root_core_radius": None if root_core is None else float(root_core) * chord,
            "march_revolutions": int(march_revolutions), "march_settle_revolutions": int(march_settle_revolutions),
            "march_retry_every": None if march_retry_every is None else int(march_retry_every)}


def hover_wake_options(*, dpsi_deg: float = 10.0, free_turns: int = 2, far_turns: int = 2) -> dict:
    """Hover free-wake settings that converge on the fine grids too.

    `solve_wake`'s hover physics (the physical core, 0.1 chord, Vatistas n = 2 with
    Ramasamy–Leishman growth; the circulation loop; the peak elements free), with the
    periodic wake equations solved by pseudo-transient continuation from the end of
    the first circulation pass on (``newton=True, newton_method="continuation",
    newton_start=1.0``) instead of by the relaxation alone. No march in time: the
    hover wake marched never settles (`helidyn.wake.marching`).

    Measured (2 free + 2 far turns, one core): the UH-60A's 5° hover wake, where the
    relaxation alone stalls at RMS(Δr)/R 0.1 after 300 iterations, converges in
    55 s (C_T 0.00559, λ0 0.0520); everywhere else the relaxation alone converges
    too, and these settings end on the same wake: C_T equal to the five digits
    printed (UH-60A 0.00514 and 0.00539 on the 15° and 10° grids, Bo105 0.00409,
    0.00443 and 0.00478 on 15°, 10° and 5°; 2.8e-5 R between the tip vortices on the
    UH-60A's 15° grid with one far turn, `tests/wake/test_solve.py`), in 3–15 s on
    15° and 10° and 130 s on the Bo105's 5°. They cost more than the relaxation
    alone where it converges (UH-60A 15°, one far turn: 11 s against 3 s), because
    the continuation takes the wake from RMS 1e-4 to |F|∞ 1e-9.

    Parameters
    ----------
    dpsi_deg : float
        Δψ = Δζ [deg] (default 10).
    free_turns, far_turns : int
        Turns of free wake (at least 1) and of far wake (default 2 and 2).

    Returns
    -------
    dict
        Keyword arguments of `helidyn.solve_wake`.

    Raises
    ------
    ValueError, TypeError
        If a grid argument is not a positive number or a count.
    """
    from .._checks import count, positive

    positive("dpsi_deg", dpsi_deg, unit=" [deg]")
    count("free_turns", free_turns, 1)
    count("far_turns", far_turns, 0)
    return {"dpsi": math.radians(float(dpsi_deg)), "turns": int(free_turns) + int(far_turns),
            "far_turns": int(far_turns), "newton": True, "newton_method": "continuation", "newton_start": 1.0}


def trim_wake_options(model, speed: float, *, core: str = "physical") -> dict:
    """Free-wake settings of a trim with the wake (`helidyn.trim_with_wake`) at `speed`.

    Up to `HOVER_ADVANCE_RATIO`: the 15° grid with 3 turns (one free, two far-wake) and
    `solve_wake`'s physical core (0.1 chord), the hover trim with the wake converging in
    under a minute (`benchmarks/bench_wake_trim.py`). Two free turns change the UH-60A's
    hover free-wake linear model less than the grid does: the thesis's model's
    unstable lateral-phugoid root is 0.472 ± 0.715i with one free turn on 15°, 0.556 ±
    0.737i with two and 0.461 ± 0.663i with two on 10°, its heave subsidence −0.887,
    −0.875 and −0.919, its regressing flap −13.0, −15.2 and −11.2 (trims 7, 10 and
    24 s; `studies/free_wake_linear_uh60a.py`). From `PHYSICAL_CORE_ADVANCE_RATIO` on, with
    ``core="physical"`` (the default): `physical_core_wake_options` on the 15° grid
    with two free and two far-wake turns (the physical core, vortex merging, the march
    in time). On the UH-60A its trim loop settles at 80 and 120 kt in 6 and 5 wake
    solutions (60 and 16 s, one core) and the thesis's linear model follows in 31
    and 28 s (8 s with the geometry frozen); the Bo105's at 80 and 120 kt in 3 each
    (102 and 9 s with the rate distortion), its linear model in 12 and 10 s (6 s
    frozen). Below it, and everywhere above hover with
    ``core="numerical"``: `forward_flight_wake_options` with a numerical core of two
    chords below `THICK_CORE_ADVANCE_RATIO` and of one chord above. With the physical
    core the loop does not settle in 8 wake solutions at 60 and 70 kt (μ = 0.14 and
    0.16: every wake converges, but the controls keep changing by 0.055° and 0.018° an
    iteration against the 0.01° tolerance; allowed 16, 70 kt settles in 10, 132 s, the
    loop's C_T alternating between about 0.00552 and 0.00559 and the alternation
    dying out slowly, while at 60 kt the change is still 0.02° after 14 and the 15th
    wake fails to converge), and at 40 kt (μ = 0.09) the first wake converges but that of
    the re-trimmed aircraft (the controls 0.71° away) does not, from any of the
    march's five starts (|F|∞ 0.06–0.09) nor warm-started from the first; there the
    circulation loop of the re-trimmed aircraft does not settle with a one-chord core
    either (`studies/free_wake_linear_uh60a.py`), and with the 0.4- and 0.6-chord cores
    its wake stalls (`forward_flight_wake_options`).

    Parameters
    ----------
    model : Model
        Gives the rotor's tip speed and chord.
    speed : float
        True airspeed [m/s], not negative.
    core : {"physical", "numerical"}
        The forward-flight wake's core from `PHYSICAL_CORE_ADVANCE_RATIO` on (above).

    Returns
    -------
    dict
        Keyword arguments of `helidyn.trim_with_wake` (and `helidyn.solve_wake`).

    Raises
    ------
    ValueError
        If `speed` is negative or not finite, or `core` is neither name.
    """
    speed = float(speed)
    if not 0.0 <= speed < math.inf:
        raise ValueError(f"speed must be a finite airspeed >= 0 m/s; got {speed}")
    if core not in ("physical", "numerical"):
        raise ValueError(f"core must be 'physical' or 'numerical'; got {core!r}")
    mu = speed / (model.omega * model.rotor.radius)
    if mu <= HOVER_ADVANCE_RATIO:
        return {"dpsi": math.radians(15.0), "turns": 3}
    if core == "physical" and mu >= PHYSICAL_CORE_ADVANCE_RATIO:
        return physical_core_wake_options(model, dpsi_deg=15.0, free_turns=2, far_turns=2)
    return forward_flight_wake_options(model, core=2.0 if mu < THICK_CORE_ADVANCE_RATIO else 1.0)
