"""Vortex merging (`helidyn.wake.merging`): its constants against the Lamb–Oseen vortex,
the pair cores of the wake nodes, and the forward-flight wake with the physical core
that converges with it and stalls without it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from helidyn.trim import state_at
from helidyn.wake import physical_core_wake_options, solve_wake
from helidyn.wake.circulation import blade_kinematics, bound_circulation, element_loads
from helidyn.wake.geometry import core_radius
from helidyn.wake.merging import (CRITICAL_CORE_RATIO, LAMB_OSEEN_PEAK_RADIUS, LINE_KEY, MERGING_FACTOR,
                                  node_pair_cores)
from helidyn.wake.problem import WakeProblem
from helidyn.wake.relaxation import WakeConvergenceError

CHORD = 0.527304  # UH-60A blade chord [m] (1.73 ft)


def test_lamb_oseen_peak_radius():
    """The Lamb–Oseen swirl v ∝ (1 − exp(−r²/a²))/r peaks at r = 1.1209 a (to 1e-4):
    the factor between the Vatistas core radius and the dispersion radius a of the
    merging criterion."""
    res = minimize_scalar(lambda r: -(1.0 - math.exp(-r * r)) / r, bounds=(0.5, 2.0), method="bounded",
                          options={"xatol": 1e-10})
    assert res.x == pytest.approx(LAMB_OSEEN_PEAK_RADIUS, abs=1e-4)


def test_merging_distance_of_two_equal_cores():
    """Two vortices of core r_c merge closer than b_m = κ √2 r_c: there a/b is the critical
    0.22 with a = r_c / 1.1209."""
    rc = 0.07
    b_m = MERGING_FACTOR * math.sqrt(2.0) * rc
    assert (rc / LAMB_OSEEN_PEAK_RADIUS) / b_m == pytest.approx(CRITICAL_CORE_RATIO, rel=1e-12)
    assert MERGING_FACTOR == pytest.approx(2.867, abs=1e-3)


@pytest.fixture(scope="module")
def system_80kt(uh60a_model, uh60a_trims):
    """The UH-60A's 80 kt wake system (15°, 3 turns, physical core, merging on)."""
    model, tr = uh60a_model, uh60a_trims[80]
    problem = WakeProblem.build(model, blade_kinematics(model, tr, np.radians(np.arange(0, 360, 15))),
                                dpsi=math.radians(15.0), turns=3, far_turns=2, extension_turns=2,
                                initial_core_radius=None, element_core_radius=None, bound_core_radius=None,
                                near_wake=math.radians(30.0), inflow_harmonics=None, vortex_merging=True)
    kin = problem.kinematics
    gamma = bound_circulation(model, element_loads(model, kin.y, kin.u, kin.psi))[:, 0, :]
    return problem.system(gamma, 0.01)[0]


def test_node_pair_cores(system_80kt):
    """The nodes' cores follow the core law at their age and strength; the segments of
    every free vortex merge, the blade segments do not; a node's own line within ±30° of
    age (±2 segments on the 15° grid) keeps its own core, its other parts and the other
    lines do not."""
    s = system_80kt
    g = s.grid
    n_psi, ntr, nf = g.n_psi, s.n_trailers, g.n_free
    per_line = s.extended(np.zeros((n_psi, ntr, g.n_zeta, 3))).shape[2] - 1
    n_wake = g.n_blades * ntr * per_line
    n_seg = n_wake + 7
    pair = node_pair_cores(s, per_line, n_seg)
    assert pair.point_core.shape == (n_psi * ntr * nf,)
    assert pair.segment_factor.shape == (n_psi * n_seg,)
    assert pair.window == 2.0
    j, t, k = 5, 1, 9  # azimuth, trailer (root vortex), age index
    i = (j * ntr + t) * nf + k
    want = core_radius(k * g.dpsi, s.gamma[(j - k) % n_psi, t], s.omega, s.core_initial, viscosity=s.viscosity)
    assert pair.point_core[i] == pytest.approx(float(want), rel=1e-12)
    seg = slice(j * n_seg, (j + 1) * n_seg)
    factor, key = pair.segment_factor[seg], pair.segment_key[seg]
    assert np.all(factor[:n_wake] == MERGING_FACTOR**2) and np.all(factor[n_wake:] == 0.0)
    local = np.flatnonzero(np.abs(pair.point_key[i] - key) <= pair.window)
    own = t * per_line  # line t of blade 0 (the reference blade)
    np.testing.assert_array_equal(local, own + np.arange(k - 2, k + 2))
    assert pair.point_key[i] == t * LINE_KEY + k


#: The UH-60A at 80 kt (μ = 0.186), 15° grid, 3 turns of which one free, the tip vortex
#: alone with the trim's circulation held, the physical core (0.1 chord, Ramasamy–
#: Leishman growth): the wake-geometry part of the solver on its own.
PRESCRIBED = dict(dpsi=math.radians(15.0), turns=3, far_turns=2, root_vortex=False, circulation_loop=False,
                  relaxation=0.25, max_iterations=150, progress=False)


def test_physical_core_wake_stalls_without_merging(uh60a_model, uh60a_trims):
    """Without merging the relaxation stalls (measured: RMS(Δr)/R 5e-3 to 8e-3 over its
    last iterations of 150, about 1 s): the tip vortices of successive blades pass
    closer than they could without merging (`helidyn.wake.merging`)."""
    with pytest.raises(WakeConvergenceError, match="did not converge") as err:
        solve_wake(uh60a_model, uh60a_trims[80], **PRESCRIBED)
    assert np.min(err.value.rms_history[-20:]) > 1e-3


def test_physical_core_wake_converges_with_merging(uh60a_model, uh60a_trims):
    """With merging the same wake converges to RMS(Δr)/R < 1e-4 (measured about 100
    iterations, 2 s; the 0.4-chord numerical core stalls here at 2.2e-4), and the inflow
    it induces has the forward-flight shape: more inflow over the rear (k_x > 0.5) and a
    mean above the trim's Pitt–Peters λ0 but below 1.6 times it (measured 1.36): the tip
    vortex alone carries the peak bound circulation, with no inboard vorticity of the
    other sign (the root vortex is off)."""
    tr = uh60a_trims[80]
    sol = solve_wake(uh60a_model, tr, vortex_merging=True, **PRESCRIBED | dict(max_iterations=300))
    assert sol.rms_history[-1] < 1e-4
    lam0, _, lamc = sol.inflow_harmonics
    assert lamc / lam0 > 0.5
    lam_pp = float(state_at(tr, 0.0)[0][uh60a_model.layout.inflow_slice][0])
    assert 1.0 < lam0 / lam_pp < 1.6


@pytest.mark.slow
def test_physical_core_wake_with_the_circulation_loop(uh60a_model, uh60a_trims):
    """Opt-in (about 15 s). The whole wake at 80 kt with the physical core: root vortex,
    circulation loop, merging, the near-wake sheet with the bound vortices' half-chord
    core, pseudo-transient continuation after the first pass. It converges (|F|∞ < 1e-9)
    and its inflow and thrust pass the checks of the numerical-core wakes
    (`tests/wake/test_solve.py`): λ0 within 15 % of Pitt–Peters', C_T within 10 % of the
    trim's, k_x > 0."""
    tr = uh60a_trims[80]
    chord = float(np.mean(uh60a_model.rotor.chord))
    sol = solve_wake(uh60a_model, tr, dpsi=math.radians(15.0), turns=3, far_turns=2, relaxation=0.25,
                     circulation_relaxation=0.5, element_core_radius=chord, peak_hysteresis=1.0, max_iterations=300,
                     vortex_merging=True, near_wake_core_radius=0.5 * chord, newton=True,
                     newton_method="continuation", newton_start=1.0, progress=False)
    assert sol.circulation_history[-1] == 0.0  # finished by the continuation
    lam0, _, lamc = sol.inflow_harmonics
    lam_pp = float(state_at(tr, 0.0)[0][uh60a_model.layout.inflow_slice][0])
    kin = blade_kinematics(uh60a_model, tr, sol.psi)
    ct = float(element_loads(uh60a_model, kin.y, kin.u, kin.psi).thrust_coefficients[:, 0].mean())
    assert lamc / lam0 > 0.0
    assert abs(lam0 / lam_pp - 1.0) < 0.15
    assert abs(sol.thrust_coefficient / ct - 1.0) < 0.1


@pytest.mark.slow
def test_bo105_low_speed_wake_converges_with_two_far_turns(bo105_model):
    """Opt-in (about a minute). The Bo105 at μ = 0.05, `physical_core_wake_options` on the
    15° grid with two free and two far turns: the wake converges directly (measured in
    32 s), where with one far turn the branch from a thick core folds at 0.2775 chord
    (`helidyn.wake.continuation`). Its inflow passes the checks of the test above:
    λ0 within 15 % of Pitt–Peters' (measured +8 %), C_T within 10 % of the trim's."""
    from helidyn import FlightCondition, trim

    model = bo105_model
    tr = trim(model, FlightCondition(speed=0.05 * model.omega * model.rotor.radius))
    options = physical_core_wake_options(model, dpsi_deg=15.0, free_turns=2, far_turns=2)
    sol = solve_wake(model, tr, progress=False, **options)
    assert sol.circulation_history[-1] == 0.0  # finished by the continuation
    lam_pp = float(state_at(tr, 0.0)[0][model.layout.inflow_slice][0])
    kin = blade_kinematics(model, tr, sol.psi)
    ct = float(element_loads(model, kin.y, kin.u, kin.psi).thrust_coefficients[:, 0].mean())
    assert abs(sol.inflow_harmonics[0] / lam_pp - 1.0) < 0.15
    assert abs(sol.thrust_coefficient / ct - 1.0) < 0.1


@pytest.mark.slow
@pytest.mark.parametrize("far_wake", ["trailer", "tip"])
def test_uh60a_80_kt_wake_with_two_free_turns_converges(uh60a_model, uh60a_trims, far_wake):
    """Opt-in (about a minute each). The UH-60A at 80 kt (μ = 0.186),
    `physical_core_wake_options` on the 15° grid with two free and two far turns, the
    root vortex on its own half-chord core: it converges (|F|∞ < 1e-9) with either
    far-wake closure (measured: each trailer's own end velocity 37 s, the tip vortex's
    26 s), where with the root vortex on the tip's 0.1-chord core and each trailer's
    far wake the continuation stalls at |F|∞ 0.09 (the branch from μ = 0.2 folds at
    μ = 0.1896, `helidyn.wake.continuation`). Its inflow passes the checks above: λ0
    within 15 % of Pitt–Peters' (measured 0 %), C_T within 10 % of the trim's."""
    tr = uh60a_trims[80]
    options = physical_core_wake_options(uh60a_model, dpsi_deg=15.0, free_turns=2, far_turns=2,
                                         far_wake_velocity=far_wake)
    sol = solve_wake(uh60a_model, tr, progress=False, **options)
    assert sol.circulation_history[-1] == 0.0  # finished by the continuation
    assert sol.options["far_wake_velocity"] == far_wake
    assert sol.options["root_core_radius"] == pytest.approx(0.5 * CHORD)
    lam_pp = float(state_at(tr, 0.0)[0][uh60a_model.layout.inflow_slice][0])
    kin = blade_kinematics(uh60a_model, tr, sol.psi)
    ct = float(element_loads(uh60a_model, kin.y, kin.u, kin.psi).thrust_coefficients[:, 0].mean())
    assert sol.inflow_harmonics[2] / sol.inflow_harmonics[0] > 0.0
    assert abs(sol.inflow_harmonics[0] / lam_pp - 1.0) < 0.15
    assert abs(sol.thrust_coefficient / ct - 1.0) < 0.1


@pytest.mark.slow
def test_merging_leaves_the_hover_wake_alone(uh60a_model, uh60a_trims):
    """Opt-in (about 30 s). In hover, 15° grid, the physical core, no two free vortices
    pass within their merging distance, and merging changes the wake's mean inflow and
    thrust by less than 1 % (measured 0.2 % and 0.4 %)."""
    options = dict(dpsi=math.radians(15.0), turns=3, far_turns=1, progress=False)
    plain = solve_wake(uh60a_model, uh60a_trims[0], **options)
    merged = solve_wake(uh60a_model, uh60a_trims[0], vortex_merging=True, **options)
    assert merged.inflow_harmonics[0] == pytest.approx(plain.inflow_harmonics[0], rel=0.01)
    assert merged.thrust_coefficient == pytest.approx(plain.thrust_coefficient, rel=0.01)


def test_physical_core_wake_options(uh60a_model):
    """The settings: merging on, the solver's physical core left in place, the turns
    counted as free plus far, each trailer's far wake on its own end velocity, no grid
    sequencing, the start marched for 30 revolutions or until it settles within 90,
    and again from every 15th after the 30th where the solve fails; bad grids and an
    unknown far-wake closure named."""
    opts = physical_core_wake_options(uh60a_model, dpsi_deg=15.0, free_turns=2, far_turns=1)
    assert opts["vortex_merging"] and "initial_core_radius" not in opts
    assert opts["march_revolutions"] == 30 and opts["march_settle_revolutions"] == 90
    assert opts["march_retry_every"] == 15
    assert physical_core_wake_options(uh60a_model, march_retry_every=None)["march_retry_every"] is None
    with pytest.raises(ValueError, match="march_settle_revolutions"):
        physical_core_wake_options(uh60a_model, march_revolutions=30, march_settle_revolutions=20)
    assert physical_core_wake_options(uh60a_model, march_revolutions=0)["march_revolutions"] == 0
    assert opts["root_core_radius"] == pytest.approx(0.5 * CHORD)
    assert physical_core_wake_options(uh60a_model, root_core=None)["root_core_radius"] is None
    with pytest.raises(ValueError, match="root_core"):
        physical_core_wake_options(uh60a_model, root_core=-0.5)
    assert opts["far_wake_velocity"] == "trailer" and opts["coarse_dpsi"] is None
    assert (opts["turns"], opts["far_turns"]) == (3, 1)
    assert opts["dpsi"] == pytest.approx(math.radians(15.0))
    with pytest.raises(ValueError, match="dpsi_deg"):
        physical_core_wake_options(uh60a_model, dpsi_deg=-10.0)
    with pytest.raises(ValueError, match="free_turns"):
        physical_core_wake_options(uh60a_model, free_turns=0)
    with pytest.raises(ValueError, match="far_wake_velocity"):
        physical_core_wake_options(uh60a_model, far_wake_velocity="mean")


def test_core_radii_are_checked(uh60a_model, uh60a_trims):
    """`solve_wake` names a core radius that is not positive, or an unknown far-wake
    closure, before any work."""
    with pytest.raises(ValueError, match="near_wake_core_radius"):
        solve_wake(uh60a_model, uh60a_trims[80], near_wake_core_radius=-0.1, progress=False)
    with pytest.raises(ValueError, match="initial_core_radius"):
        solve_wake(uh60a_model, uh60a_trims[80], initial_core_radius=0.0, progress=False)
    with pytest.raises(ValueError, match="root_core_radius"):
        solve_wake(uh60a_model, uh60a_trims[80], root_core_radius=-0.2, progress=False)
    with pytest.raises(ValueError, match="far_wake_velocity must be 'trailer' or 'tip'"):
        solve_wake(uh60a_model, uh60a_trims[80], far_wake_velocity="root", progress=False)
