"""The free wake of UH-60A trims: hover against Landgrebe and momentum theory, forward
flight against Pitt–Peters and Drees, steady pitch and roll rates against the sign and
order of the wake-distortion models, and the WakeSolution contract.

Coarse wakes keep the suite fast (Δψ = 15°, 3 turns); the benchmark runs 10°, 4 turns.
"""

from __future__ import annotations

import dataclasses
import math
import pickle

import numpy as np
import pytest

from helidyn import FlightCondition, Model, trim
from helidyn.physics.inflow import momentum_inflow
from helidyn.wake import PeriodicWake, WakeSolution, hover_wake_options, landgrebe_tip_vortex, solve_wake
from helidyn.wake.circulation import blade_kinematics

D15 = math.radians(15.0)
#: Numerical core for forward flight on a 15° grid (0.4 c): with the measured-size core
#: (0.1 c) the forward-flight relaxation does not converge at this resolution.
FF_CORE = 0.4 * 0.527


@pytest.fixture(scope="module")
def model(uh60a_model):
    """`Model(load_aircraft("uh60a"))`, shared with the other test files."""
    return uh60a_model


@pytest.fixture(scope="module")
def hover_trim(uh60a_trims):
    """`trim(model, FlightCondition(speed=0.0))`, shared with the other test files."""
    return uh60a_trims[0]


@pytest.fixture(scope="module")
def ff_model(uh60a_aircraft):
    """The UH-60A without GenHel's main-rotor profile-drag increment (DCDMR = 0.002),
    for the forward-flight wake tests. With it, the trims need a little more collective
    and the relaxation with the 0.4 c numerical core stalls at RMS(Δr)/R 4–6e-4 (μ = 0.2
    on the 15° grid, μ = 0.1 on the 10° grid; tolerance 1e-4): a limit of the
    relaxation scheme, not of the trim (Newton–Krylov finishes it:
    `test_newton_krylov_finishes_the_wake_where_the_relaxation_stalls`). The
    measurements in this module were taken without the increment."""
    rotor = dataclasses.replace(uh60a_aircraft.main_rotor, profile_drag_increment=0.0)
    return Model(dataclasses.replace(uh60a_aircraft, main_rotor=rotor))


@pytest.fixture(scope="module")
def ff_trim(ff_model):
    """`trim(ff_model, FlightCondition(speed=mu * Ω R))`, computed once per advance ratio
    for the tests of this module (the trim is not changed by the wake solutions)."""
    model = ff_model
    trims = {}

    def get(mu):
        if mu not in trims:
            trims[mu] = trim(model, FlightCondition(speed=mu * model.omega * model.rotor.radius))
        return trims[mu]

    return get


@pytest.fixture(scope="module")
def hover(model, hover_trim):
    """Hover wake with the circulation loop, two free turns and one far-wake turn."""
    return solve_wake(model, hover_trim, dpsi=D15, turns=3, far_turns=1, progress=False)


def _linear_twist_deg(model) -> float:
    rm = model.rotor
    return math.degrees(np.polyfit(rm.ra / rm.radius, rm.twist, 1)[0])


def test_hover_landgrebe_geometry(model, hover):
    """Landgrebe's generalized wake (J. AHS 17(4), 1972) at the wake's own C_T, the
    UH-60A solidity and its least-squares linear twist (about −16°): radial contraction
    and axial descent of the tip vortex within 0.1 R over the first two turns (the
    issue's criterion). Measured at 15°, 3 turns: first turn |Δr| ≤ 0.033 R,
    |Δz| ≤ 0.067 R; second turn |Δr| ≤ 0.054 R, |Δz| ≤ 0.083 R (the free wake
    contracts less and descends more slowly than Landgrebe's fit)."""
    r, z, _ = hover.tip_vortex_cylindrical(0, 0)
    z = z - z[0]
    two = hover.wake_age <= 4 * math.pi + 1e-9
    rl, zl = landgrebe_tip_vortex(hover.wake_age, thrust_coefficient=hover.thrust_coefficient,
                                  solidity=model.aircraft.main_rotor.solidity, twist_deg=_linear_twist_deg(model),
                                  n_blades=4)
    dr = np.abs(r - rl)[two]
    dz = np.abs(z - zl)[two]
    assert dr.size == 2 * 24 + 1
    assert dr.max() < 0.1 and dz.max() < 0.1
    # contraction and descent happen: below 0.9 R and 0.2 R down after one turn
    assert r[24] < 0.9 and z[24] < -0.2


def test_hover_momentum_theory(hover):
    """Momentum theory: mean inflow λ̄ = κ √(C_T/2) with κ ≈ 1.1–1.2 for real rotors
    (Leishman, Principles, Ch. 2). Asked: λ̄ within 15% above √(C_T/2) and the
    induced-power factor (linear-fit inflow × element lift over C_T^{3/2}/√2) in
    [1.0, 1.25]. Measured at 15°, 3 turns: λ̄/√(C_T/2) = 1.07, κ = 1.08 (0.97 from the
    element-by-element sum, see `WakeSolution.induced_power_coefficient`)."""
    ct = hover.thrust_coefficient
    lam_m = math.sqrt(ct / 2)
    assert 1.0 <= hover.mean_inflow / lam_m <= 1.15
    assert 1.0 <= hover.induced_power_factor <= 1.25
    # the loop converged and the wake inflow is axisymmetric to the fit's resolution
    assert hover.circulation_history[-1] < 1e-3
    assert abs(hover.inflow_harmonics[1]) < 0.05 * hover.inflow_harmonics[0]
    assert abs(hover.inflow_harmonics[2]) < 0.05 * hover.inflow_harmonics[0]


def test_hover_wake_options_solve_the_relaxed_wake_tightly(model, hover_trim, hover):
    """`hover_wake_options` (pseudo-transient continuation after the first pass) on the
    fixture's grid ends on the relaxation's wake, to within the relaxation's own
    tolerance (RMS(Δr)/R 1e-4), and its periodic equations' residual,
    evaluated afresh, is below 1e-8; bad grid arguments are named."""
    opts = hover_wake_options(dpsi_deg=15.0, free_turns=2, far_turns=1)
    assert (opts["turns"], opts["far_turns"], opts["newton_method"]) == (3, 1, "continuation")
    tight = solve_wake(model, hover_trim, progress=False, **opts)
    periodic = PeriodicWake.of_solution(model, tight, blade_kinematics(model, hover_trim, tight.psi))
    assert np.max(np.abs(periodic.residual(periodic.pack()))) < 1e-8  # evaluated afresh
    # measured: 2.8e-5 R and 5.8e-5 of C_T
    assert np.max(np.abs(tight.tip_vortex - hover.tip_vortex)) / model.rotor.radius < 3e-4
    assert tight.thrust_coefficient == pytest.approx(hover.thrust_coefficient, rel=3e-4)
    with pytest.raises(ValueError, match="dpsi_deg"):
        hover_wake_options(dpsi_deg=0.0)
    with pytest.raises(ValueError, match="free_turns"):
        hover_wake_options(free_turns=0)


def test_solution_contract(hover):
    """Shapes, frames and picklability of WakeSolution."""
    nb, n_psi, n_zeta = 4, 24, 3 * 24 + 1
    assert isinstance(hover, WakeSolution)
    assert hover.tip_vortex.shape == (nb, n_psi, n_zeta, 3)
    assert hover.wake_age.shape == (n_zeta,) and hover.wake_age[1] == pytest.approx(D15)
    assert hover.inflow.shape == (n_psi, hover.radii.size)
    assert hover.rms_history[-1] < 1e-4
    # blade 2's tip vortex at ψ_j is blade 1's at ψ_j + 90°
    np.testing.assert_array_equal(hover.tip_vortex[1, 0], hover.tip_vortex[0, 6])
    again = pickle.loads(pickle.dumps(hover))
    np.testing.assert_array_equal(again.tip_vortex, hover.tip_vortex)


def _drees_kx(mu: float, lam: float) -> float:
    """Drees (1949): λ = λ0 (1 + k_x r̄ cos ψ), k_x = (4/3)(1 − cos χ − 1.8 μ²)/sin χ,
    χ = atan(μ/λ) (ψ = 0 over the tail: more inflow at the rear)."""
    chi = math.atan2(mu, lam)
    return 4.0 / 3.0 * (1.0 - math.cos(chi) - 1.8 * mu**2) / math.sin(chi)


@pytest.mark.parametrize("mu, measured", [(0.1, 1.74), (0.2, 1.83)])
def test_forward_flight_longitudinal_gradient(ff_model, ff_trim, mu, measured):
    """μ = 0.1 and 0.2, the wake of the trim's circulation held (the circulation loop is
    `test_forward_flight_circulation_loop`), numerical core 0.4 c.

    - λ0 of the wake within 10% of Glauert's momentum value for its C_T (measured
      within 2%; Pitt–Peters trim λ0 likewise).
    - Longitudinal gradient k_x = λc/λ0 > 0 (more inflow over the rear). The free wake
      gives k_x ≈ 1.74 (μ = 0.1) and 1.83 (μ = 0.2); Drees 1.00 and 1.17, the trimmed
      Pitt–Peters λc/λ0 1.16 and 1.47: the wake's gradient is 50–75% above Drees's.
      Asked: between Drees's value and twice it (the order, not agreement). With the
      circulation loop the gradient is 1.50 (μ = 0.1) and 1.63 (μ = 0.2)."""
    R, Om = ff_model.rotor.radius, ff_model.omega
    tr = ff_trim(mu)
    sol = solve_wake(ff_model, tr, dpsi=D15, turns=3, initial_core_radius=FF_CORE, circulation_loop=False,
                     max_iterations=1000, progress=False)
    assert sol.advance_ratio == pytest.approx(mu, rel=0.01)
    lam0, lams, lamc = sol.inflow_harmonics
    lam_free = -sol.free_stream[2] / (Om * R)
    glauert = float(momentum_inflow(sol.thrust_coefficient, sol.advance_ratio, lam_free))
    assert abs(lam0 / glauert - 1.0) < 0.1
    kx = lamc / lam0
    drees = _drees_kx(sol.advance_ratio, lam_free + lam0)
    assert kx > 0.0
    assert drees <= kx <= 2.0 * drees
    assert kx == pytest.approx(measured, abs=0.15)  # regression of the value quoted above


def test_pitch_and_roll_rate_wake_distortion(model, hover_trim):
    """Steady pitch rate q and roll rate p in hover (maneuver term −ω × r; Bagai,
    Leishman & Park 1999), the circulation of the trim held (the wake-distortion
    models give the inflow change from the wake geometry alone).

    Keller (1996) and Zhao, Prasad & Peters (2004), as `helidyn.physics.inflow` writes
    them for steady hover: Δλc = K_R q̄, Δλs = K_R p̄ (q̄ = q/Ω nose up, p̄ advancing
    side down, ψ = 0 over the tail), K_R ≈ 1.5 (GenHel's hover value). Sign: the free
    wake agrees (K_R > 0: the wake bends aft below the disc and its vortices bunch over
    the rear). Order: the free wake gives K_R ≈ 0.5, a third of 1.5 (measured 0.51 for
    pitch and 0.51 for roll at 15°, 3 turns). Asked: K_R in [0.2, 2] for both axes,
    equal within 10% (hover is axisymmetric)."""
    kw = dict(dpsi=D15, turns=3, far_turns=1, circulation_loop=False, progress=False)
    base = solve_wake(model, hover_trim, **kw).inflow_harmonics
    rate = 0.1
    qbar = rate / model.omega
    pitch = solve_wake(model, hover_trim, rates=(0.0, rate, 0.0), **kw).inflow_harmonics
    roll = solve_wake(model, hover_trim, rates=(rate, 0.0, 0.0), **kw).inflow_harmonics
    kr_pitch = (pitch[2] - base[2]) / qbar
    kr_roll = (roll[1] - base[1]) / qbar
    assert 0.2 < kr_pitch < 2.0 and 0.2 < kr_roll < 2.0
    assert kr_roll == pytest.approx(kr_pitch, rel=0.1)
    # the cross-coupled harmonic changes much less
    assert abs(pitch[1] - base[1]) < 0.5 * abs(pitch[2] - base[2])


def _trim_inflow_and_thrust(model, tr, psi):
    """Pitt–Peters λ0 of the trim and its C_T (the trim's blade loads, azimuth mean)."""
    from helidyn.trim import state_at
    from helidyn.wake.circulation import blade_kinematics, element_loads

    lam0 = float(state_at(tr, 0.0)[0][model.layout.inflow_slice][0])
    kin = blade_kinematics(model, tr, psi)
    ct = float(element_loads(model, kin.y, kin.u, kin.psi).thrust_coefficients[:, 0].mean())
    return lam0, ct


#: Forward-flight settings with the circulation loop on a 15° grid: the peak elements of
#: the roll-up held at the trim's (with the plain arg-max the peak alternates between
#: mid-span and the tip element and the loop does not converge), the numerical wake core
#: 0.4 c for the self-induction (0.1 c does not converge even with the circulation
#: held), one chord as the blade elements see the free vortices (vortex–blade
#: interaction core), the wake inflow at the elements filtered to the trim's harmonics
#: (the default), relaxation factors 0.25 (wake) and 0.5 (circulation).
CHORD = 0.527
FF_LOOP = dict(dpsi=D15, turns=3, relaxation=0.25, circulation_relaxation=0.5, initial_core_radius=FF_CORE,
               element_core_radius=CHORD, peak_hysteresis=1.0, max_iterations=500, progress=False)


#: Opt-in (7 s at μ = 0.1, 14 s at 0.2 on 2 cores):
#: `test_newton_krylov_finishes_the_wake_where_the_relaxation_stalls` covers the
#: circulation loop at μ = 0.19 in the default suite.
@pytest.mark.slow
@pytest.mark.parametrize("mu", [0.1, 0.2])
def test_forward_flight_circulation_loop(ff_model, ff_trim, mu):
    """μ = 0.1 and 0.2 (41 and 82 kt) with the circulation loop on (settings `FF_LOOP`).

    Measured at 15°, 3 turns, 2 cores (time on an unloaded machine):

    ====  ======  =====  =====  ===============  =================  ===============
    μ     passes  iter.  time   λ0 (PP)          k_x (PP, Drees)    C_T (trim)
    ====  ======  =====  =====  ===============  =================  ===============
    0.1   8       397    3 s    0.0264 (0.0264)  1.50 (1.16, 1.00)  0.00559 (0.00553)
    0.2   9       906    8 s    0.0129 (0.0134)  1.63 (1.47, 1.17)  0.00547 (0.00561)
    ====  ======  =====  =====  ===============  =================  ===============

    final RMS(Δr)/R < 1e-4 and bound-circulation change < 1e-3. Asked: k_x > 0 (more
    inflow over the rear), λ0 within 15% of the trim's Pitt–Peters λ0, C_T within 10%
    of the trim's."""
    tr = ff_trim(mu)
    sol = solve_wake(ff_model, tr, **FF_LOOP)
    assert sol.advance_ratio == pytest.approx(mu, rel=0.01)
    lam_pp, ct_trim = _trim_inflow_and_thrust(ff_model, tr, sol.psi)
    assert sol.circulation_history[-1] < 1e-3 and sol.rms_history[-1] < 1e-4
    assert len(sol.circulation_history) > 1  # the circulation was iterated
    lam0, _, lamc = sol.inflow_harmonics
    assert lamc / lam0 > 0.0
    assert abs(lam0 / lam_pp - 1.0) < 0.15
    assert abs(sol.thrust_coefficient / ct_trim - 1.0) < 0.1


#: Forward flight on the default 10° grid with 4 turns and the circulation loop: the
#: `FF_LOOP` settings with a 0.6 c numerical wake core (0.4 c stalls at RMS 7e-3 with the
#: circulation held) and one free turn (`far_turns=3`). With two free turns (the default
#: `far_turns=2`) the relaxation stalls at RMS 1e-2 to 2e-2 even with the circulation
#: held, 0.6 c and relaxation 0.1: the residual grows along the wake age and peaks at
#: the end of the second free turn on the lateral edges of the wake (the edge roll-up,
#: about 1 R aft of the hub at mu = 0.1), and the far wake, convected with the mean
#: velocity of that last free node, carries it.
FF_LOOP_10 = dict(FF_LOOP, dpsi=math.radians(10.0), turns=4, far_turns=3, initial_core_radius=0.6 * CHORD)


@pytest.mark.slow
def test_the_relaxation_alone_stalls_at_80_kt(uh60a_model, uh60a_trims):
    """The UH-60A with GenHel's profile-drag increment at 80 kt (μ = 0.186), `FF_LOOP`:
    the relaxation alone stalls in its first circulation pass (RMS(Δr)/R 4.8e-4 rising
    to 5.8e-4 over its last five of 500 iterations), which is why the other
    forward-flight tests use `ff_model` and why
    `test_newton_krylov_finishes_the_wake_where_the_relaxation_stalls` finishes it by
    Newton–Krylov. Opt-in: the 500 iterations take 10–12 s on 2 cores."""
    from helidyn.wake.relaxation import WakeConvergenceError

    with pytest.raises(WakeConvergenceError, match="did not converge"):
        solve_wake(uh60a_model, uh60a_trims[80], **FF_LOOP)


def test_newton_krylov_finishes_the_wake_where_the_relaxation_stalls(uh60a_model, uh60a_trims):
    """The UH-60A with GenHel's profile-drag increment at 80 kt (μ = 0.186), `FF_LOOP`,
    where the relaxation alone stalls (`test_the_relaxation_alone_stalls_at_80_kt`).
    Relaxed only to 2e-3 and finished by Newton–Krylov on the periodic wake equations
    (``newton=True``, `helidyn.wake.periodic`: geometry, circulation and near-wake
    inflow together to |F|∞ < 1e-9), the same wake converges (measured 5.9 s, 155
    relaxation iterations, λ0 0.0146, C_T 0.00546). Asked: the same physical checks as
    `test_forward_flight_circulation_loop`."""
    tr = uh60a_trims[80]
    sol = solve_wake(uh60a_model, tr, **FF_LOOP | dict(wake_tolerance=2e-3, newton=True))
    assert sol.circulation_history[-1] == 0.0  # the Newton finish
    lam_pp, ct_trim = _trim_inflow_and_thrust(uh60a_model, tr, sol.psi)
    lam0, _, lamc = sol.inflow_harmonics
    assert lamc / lam0 > 0.0
    assert abs(lam0 / lam_pp - 1.0) < 0.15
    assert abs(sol.thrust_coefficient / ct_trim - 1.0) < 0.1


#: The physical core: Vatistas n = 2 at 0.1 chord with Ramasamy–Leishman growth (the
#: solver's default viscosity), one chord where the blade elements see the free
#: vortices; the rest as `FF_LOOP`. Pseudo-transient continuation from the first pass.
PHYSICAL_CORE = dict(FF_LOOP, initial_core_radius=0.1 * CHORD, max_iterations=300, newton=True,
                     newton_method="continuation", newton_start=1.0)


@pytest.mark.slow
def test_physical_core_wake_converges_by_pseudo_transient_continuation(ff_model, ff_trim):
    """Opt-in (25–30 s on 2 cores, most of it the continuation's Biot–Savart products).
    μ = 0.1 (41 kt), 15°, 3 turns, `PHYSICAL_CORE`. The relaxation alone does not
    converge (RMS 8e-3 to 1.4e-2 over the last five of 500 iterations of its first
    pass); pseudo-transient continuation on the periodic wake equations after 300
    relaxation iterations reaches |F|∞ < 1e-9 (12 s measured: λ0 0.0270, k_x 1.49,
    C_T 0.00549; with the 0.4-chord core of `FF_LOOP`, λ0 0.0264, k_x 1.50). Asked: the same
    physical checks as `test_forward_flight_circulation_loop` (λ0 within 15 % of
    Pitt–Peters', C_T within 10 % of the trim's, more inflow over the rear), and k_x
    within 0.2 of the numerical-core wake's measured 1.50."""
    tr = ff_trim(0.1)
    sol = solve_wake(ff_model, tr, **PHYSICAL_CORE)
    assert sol.circulation_history[-1] == 0.0  # finished by the continuation
    lam_pp, ct_trim = _trim_inflow_and_thrust(ff_model, tr, sol.psi)
    lam0, _, lamc = sol.inflow_harmonics
    assert abs(lam0 / lam_pp - 1.0) < 0.15
    assert abs(sol.thrust_coefficient / ct_trim - 1.0) < 0.1
    assert abs(lamc / lam0 - 1.50) < 0.2


#: A grid-convergence study of the 15° tests above (same assertions, 10° grid): opt-in.
@pytest.mark.slow
@pytest.mark.parametrize("mu", [0.1, 0.2])
def test_forward_flight_circulation_loop_10deg(ff_model, ff_trim, mu):
    """μ = 0.1 and 0.2 on the 10°, 4-turn grid (one free and three far-wake turns, two
    extension turns) with the circulation loop on (settings `FF_LOOP_10`).

    Measured (2 cores; μ = 0.3 also converges, 7 passes, 162 iterations):

    ====  ======  =====  =====  ===============  ==================
    μ     passes  iter.  time   λ0 (PP)          k_x (15° FF_LOOP)
    ====  ======  =====  =====  ===============  ==================
    0.1   8       397    14 s   0.0262 (0.0264)  1.52 (1.50)
    0.2   9       280    10 s   0.0129 (0.0134)  1.66 (1.63)
    ====  ======  =====  =====  ===============  ==================

    final RMS(Δr)/R < 1e-4 and bound-circulation change < 1e-3. Asked as for the 15°
    grid: k_x > 0, λ0 within 15% of the trim's Pitt–Peters λ0, C_T within 10% of the
    trim's, and k_x within 0.15 of the 15° grid's value (grid independence of the
    gradient)."""
    tr = ff_trim(mu)
    sol = solve_wake(ff_model, tr, **FF_LOOP_10)
    assert sol.wake_age.size == 4 * 36 + 1
    lam_pp, ct_trim = _trim_inflow_and_thrust(ff_model, tr, sol.psi)
    assert sol.circulation_history[-1] < 1e-3 and sol.rms_history[-1] < 1e-4
    assert len(sol.circulation_history) > 1
    lam0, _, lamc = sol.inflow_harmonics
    assert lamc / lam0 > 0.0
    assert abs(lam0 / lam_pp - 1.0) < 0.15
    assert abs(sol.thrust_coefficient / ct_trim - 1.0) < 0.1
    assert lamc / lam0 == pytest.approx({0.1: 1.50, 0.2: 1.63}[mu], abs=0.15)


def test_trim_wake_options_by_advance_ratio(model):
    """`trim_wake_options`: hover settings (15°, 3 turns, the physical core) to μ = 0.05,
    a two-chord numerical core below μ = 0.12 (40 kt on the UH-60A), one chord to
    μ = 0.18 (60 and 70 kt), from there the physical core on the 15° grid with two free
    and two far turns (80 and 120 kt), or with ``core="numerical"`` the one-chord
    numerical core; a negative or NaN speed is a ValueError naming `speed`, an unknown
    core one naming `core`."""
    from helidyn.units import KNOT
    from helidyn.wake import physical_core_wake_options, trim_wake_options

    chord = float(np.mean(model.rotor.chord))
    assert trim_wake_options(model, 0.0) == {"dpsi": math.radians(15.0), "turns": 3}
    assert trim_wake_options(model, 20 * KNOT)["turns"] == 3 and "initial_core_radius" not in trim_wake_options(
        model, 20 * KNOT)
    for core in ("physical", "numerical"):
        assert trim_wake_options(model, 40 * KNOT, core=core)["initial_core_radius"] == pytest.approx(2.0 * chord)
    for kt in (60.0, 70.0):
        assert trim_wake_options(model, kt * KNOT)["initial_core_radius"] == pytest.approx(chord)
    physical = physical_core_wake_options(model, dpsi_deg=15.0, free_turns=2, far_turns=2)
    for kt in (80.0, 120.0):
        options = trim_wake_options(model, kt * KNOT)
        assert options == physical and "initial_core_radius" not in options  # solve_wake's physical 0.1 chord
        assert options["dpsi"] == pytest.approx(math.radians(15.0)) and options["turns"] == 4
        assert trim_wake_options(model, kt * KNOT, core="numerical")["initial_core_radius"] == pytest.approx(chord)
    for bad in (-1.0, math.nan):
        with pytest.raises(ValueError, match="speed must be a finite airspeed"):
            trim_wake_options(model, bad)
    with pytest.raises(ValueError, match="core must be"):
        trim_wake_options(model, 80 * KNOT, core="thick")
