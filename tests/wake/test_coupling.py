"""The free wake inside trim and linearization (`helidyn.wake.coupling`): the prescribed
element inflow against its numpy twin and complex step, the UH-60A hover trim with the
wake against momentum theory and Keller's wake-curvature sign, and the linear model.

Coarse wakes keep the suite fast (Δψ = 15°, 3 turns).
"""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from helidyn import FlightCondition, design_lqr, linearize, modes, reduce
from helidyn.analysis.compare import compare_linear, step_response
from helidyn.analysis.synthesis import evaluate
from helidyn.physics.inflow import ElementInflow
from helidyn.units import KNOT, STANDARD_GRAVITY
from helidyn.wake.coupling import (WakeTrimError, pitt_peters_coefficients, trim_with_wake,
                                   wake_inflow_coefficients, wake_rate_coefficients)

COARSE = dict(dpsi=math.radians(15.0), turns=3)


@pytest.fixture(scope="module")
def model(uh60a_model):
    """`Model(load_aircraft("uh60a"))`, shared with the other test files."""
    return uh60a_model


@pytest.fixture(scope="module")
def hover(model, uh60a_trims):
    base = uh60a_trims[0]  # trim(model, FlightCondition(speed=0.0))
    return base, trim_with_wake(model, base.condition, initial=base, progress=False, **COARSE)


def _inflow_mismatch(model, wt) -> float:
    """RMS of (Pitt–Peters states + element inflow − the wake's inflow) at the trim, over
    the wake's mean inflow, on the trim's harmonics."""
    nh = wt.trim.harmonics
    nu = [wt.trim[n] for n in model.layout.inflow_names]
    total = pitt_peters_coefficients(model, nu, nh) + wt.element_inflow.coefficients
    wake = wake_inflow_coefficients(wt.wake, nh)
    return float(np.sqrt(np.mean((total - wake) ** 2)) / np.mean(wake[0]))


def _random_inflow(model, seed=0):
    rng = np.random.default_rng(seed)
    na = model.rotor.ra.size
    return ElementInflow(radii=model.rotor.ra, coefficients=0.01 * rng.standard_normal((9, na)),
                         rate_coefficients=0.01 * rng.standard_normal((2, 9, na)),
                         reference_rates=np.array([0.001, -0.002]))


def _state(model, seed=1):
    rng = np.random.default_rng(seed)
    y = model.zero_state()
    y[0], y[2] = 40.0, 2.0
    y[3:6] = [0.1, -0.05, 0.02]
    y[model.layout.inflow_slice] = [0.05, 0.01, -0.01]
    r = model.layout.rotor
    y[r] = 0.01 * rng.standard_normal(r.stop - r.start)
    return y


def test_compiled_matches_numpy_twin(model):
    """The compiled kernel's element inflow against the numpy path, to 1e-12 relative."""
    mw = model.with_element_inflow(_random_inflow(model))
    y = _state(model)
    Y = np.stack([y, 1.01 * y])
    u = np.array([0.2, 0.01, -0.02, 0.1, 0.0, 0.0, 0.0])
    psi = np.array([0.3, 1.1])
    fast = mw.rhs(Y, u, psi)
    slow = mw.evaluate(Y, u, psi).ydot
    assert np.max(np.abs(fast - slow)) <= 1e-12 * np.max(np.abs(slow))
    assert np.max(np.abs(fast - model.rhs(Y, u, psi))) > 1e-3 * np.max(np.abs(slow))  # it does something


def test_zero_element_inflow_is_the_plain_model(model):
    zero = ElementInflow(radii=model.rotor.ra, coefficients=np.zeros((3, model.rotor.ra.size)))
    y = _state(model)
    u = np.array([0.2, 0.01, -0.02, 0.1, 0.0, 0.0, 0.0])
    assert np.array_equal(model.with_element_inflow(zero).rhs(y, u, 0.4), model.rhs(y, u, 0.4))
    assert model.with_element_inflow(None).element_inflow is None


def test_rate_distortion_against_complex_step(model):
    """∂ẏ/∂q by central differences (step 1e-6 rad/s) against complex step: the rate
    term is linear in the tip-path-plane rate, so the two agree to round-off (1e-6 of
    the column)."""
    mw = model.with_element_inflow(_random_inflow(model))
    y = _state(model)
    u = np.array([0.2, 0.01, -0.02, 0.1, 0.0, 0.0, 0.0])
    i = model.layout.index("q")
    h = 1e-20
    yc = y.astype(complex)
    yc[i] += 1j * h
    cs = mw.evaluate(yc, u, 0.4).ydot.imag / h
    step = 1e-6
    yp, ym = y.copy(), y.copy()
    yp[i] += step
    ym[i] -= step
    cd = (mw.rhs(yp, u, 0.4) - mw.rhs(ym, u, 0.4)) / (2 * step)
    assert np.max(np.abs(cd - cs)) <= 1e-6 * np.max(np.abs(cs))


def test_fourier_coefficients_reproduce_the_linear_inflow(model):
    """`pitt_peters_coefficients` is λ0 + r̄(λs sin ψ + λc cos ψ) exactly, through
    `ElementInflow`; uniform inflow keeps λ0 only; `wake_inflow_coefficients` recovers a
    synthetic series on the wake's azimuths to round-off."""
    from types import SimpleNamespace

    from helidyn.physics.inflow import fourier_basis

    rm = model.rotor
    nu = np.array([0.05, 0.01, -0.02])
    ei = ElementInflow(radii=rm.ra, coefficients=pitt_peters_coefficients(model, nu, 4))
    psi = np.array([[0.3, 1.2, 2.9, 4.4]])
    rb = rm.ra / rm.radius
    expected = nu[0] + rb * (nu[1] * np.sin(psi)[..., None] + nu[2] * np.cos(psi)[..., None])
    assert np.allclose(ei(psi), expected, rtol=0.0, atol=1e-15)
    uniform = pitt_peters_coefficients(model, nu[:1], 4)
    assert np.all(uniform[0] == nu[0]) and not np.any(uniform[1:])
    grid = np.linspace(0.0, 2 * np.pi, 24, endpoint=False)
    coef = np.random.default_rng(3).standard_normal((9, rm.ra.size))
    fake = SimpleNamespace(psi=grid, inflow=fourier_basis(grid, 4) @ coef)
    assert np.allclose(wake_inflow_coefficients(fake, 4), coef, rtol=0.0, atol=1e-12)
    with pytest.raises(ValueError, match="harmonics need at least"):
        wake_inflow_coefficients(SimpleNamespace(psi=grid[:6], inflow=fake.inflow[:6]), 4)


def test_element_inflow_rejects_bad_input(model):
    na = model.rotor.ra.size
    with pytest.raises(ValueError, match="coefficients must have shape"):
        ElementInflow(radii=model.rotor.ra, coefficients=np.zeros((2, na)))
    with pytest.raises(ValueError, match="rate_coefficients must have shape"):
        ElementInflow(radii=model.rotor.ra, coefficients=np.zeros((3, na)), rate_coefficients=np.zeros((2, 5, na)))
    with pytest.raises(ValueError, match="non-finite"):
        ElementInflow(radii=model.rotor.ra, coefficients=np.full((3, na), np.nan))
    other = ElementInflow(radii=np.linspace(1.0, 8.0, na + 1), coefficients=np.zeros((3, na + 1)))
    with pytest.raises(ValueError, match="element_inflow.radii"):
        model.with_element_inflow(other)


def test_hover_trim_with_wake_converges_to_the_wake_inflow(model, hover):
    """At the converged trim the model's total inflow (Pitt–Peters states plus the
    element inflow) is the wake's own, filtered to the trim's harmonics: RMS difference
    below 3 % of the mean inflow (the last wake iteration moves the controls by less
    than 0.01°)."""
    base, wt = hover
    assert wt.control_change[-1] < math.radians(0.01)
    assert _inflow_mismatch(model, wt) < 0.03


def test_hover_wake_trim_against_momentum_theory(model, hover):
    """Momentum theory with a nonideal factor: the wake's induced power at the trim is
    C_Pi = κ C_T^{3/2}/√2 with κ within 0.9–1.2 (measured 0.98 from the lift-weighted
    element inflow, 1.10 from its linear fit), so the trimmed power moves little against
    the Pitt–Peters trim (measured +0.7 %; asked: within 3 %). The wake puts more inflow
    outboard, where the lift is, so the collective rises (measured +0.42°, 16.44° to
    16.86°; asked: above +0.2°)."""
    base, wt = hover
    ct = wt.wake.thrust_coefficient
    kappa = wt.wake.induced_power_coefficient / (ct**1.5 / math.sqrt(2.0))
    assert 0.9 < kappa < 1.2
    assert abs(wt.trim.power / base.power - 1.0) < 0.03
    assert wt.trim["theta_0"] > base["theta_0"] + math.radians(0.2)


def test_hover_rate_distortion_has_kellers_sign_inboard(model, hover):
    """The wake's distortion under a tip-path-plane pitch (roll) rate, fitted to Keller's
    linear shape Δλc = K r̄ q̄ (Δλs = K r̄ p̄) with the area weights over the span inboard
    of the contracted tip vortex (r̄ < 0.82): K > 0 as Keller's K_R and below GenHel's
    1.5. Measured: 1.00 in both axes on this grid, 0.87 on the 10°, 4-turn grid (local
    K = Δλc/(r̄ q̄) from 0.4 at 0.4 R to 1.25 at 0.81 R). Outboard of the vortex the sign
    reverses (−0.5 to −1.2 per unit rate), and over the whole disc the fit is near zero:
    −0.004 on this grid, +0.13 on the 10°, 4-turn grid."""
    _, wt = hover
    rm = model.rotor
    rb = rm.ra / rm.radius
    inboard = rb < 0.82
    w = (rm.wa * rb)[inboard]
    d = wt.element_inflow.rate_coefficients[..., inboard]
    r = rb[inboard]
    k_pitch = np.sum(w * r * d[0, 1]) / np.sum(w * r**2)
    k_roll = np.sum(w * r * d[1, 2]) / np.sum(w * r**2)
    assert 0.2 < k_pitch < 1.5
    assert 0.2 < k_roll < 1.5


@pytest.fixture(scope="module")
def linear_pair(model, hover):
    base, wt = hover
    return linearize(model, base), linearize(wt.model, wt.trim)


def test_linear_model_with_wake(linear_pair):
    """The wake trim linearizes like any other: the same states, every mode named, the
    rigid-body roots of the expected kinds."""
    lin_d, lin_w = linear_pair
    assert lin_w.states == lin_d.states and lin_w.A.shape == lin_d.A.shape
    assert (lin_d.inflow, lin_d.free_wake, lin_w.inflow, lin_w.free_wake) == ("dynamic", False, "dynamic", True)
    table = modes(lin_w)
    assert all(table.names)
    for name in ("heave subsidence", "phugoid", "pitch subsidence"):
        assert name in table.names


def test_linear_model_says_its_inflow(linear_pair, tmp_path):
    """The free-wake linear model names its inflow, and keeps the name through .npz and
    .mat files and through reduction."""
    from helidyn import LinearModel

    _, lin_w = linear_pair
    for suffix in ("npz", "mat"):
        path = tmp_path / f"w.{suffix}"
        lin_w.save(path)
        back = LinearModel.load(path)
        assert (back.inflow, back.free_wake) == ("dynamic", True)
    red = reduce(lin_w)
    assert (red.inflow, red.free_wake) == ("dynamic", True)


def test_step_response_limits(linear_pair):
    """x(t) = ∫e^{Aτ}dτ B → B t + A B t²/2 + A² B t³/6 for small t, to 1e-4 at t = 10 μs
    (|λ| t ≤ 0.01 for the fastest rotor modes, so the next term is below 0.3 % of the
    last one kept). The body rates' own B is small beside the rotor's: the A B t²/2
    term, through the rotor states, is 2 % of B t in q at this t, so B t alone is not
    the limit to test against."""
    lin, _ = linear_pair
    t = 1e-5
    A, B = np.asarray(lin.A), np.asarray(lin.B)[:, lin.inputs.index("theta_1c")]
    assert np.max(np.abs(np.linalg.eigvals(A))) * t < 0.01
    x = step_response(lin, "theta_1c", ("p", "q", "w"), [t])[0]
    series = B * t + A @ B * t**2 / 2 + A @ (A @ B) * t**3 / 6
    idx = [lin.states.index(s) for s in ("p", "q", "w")]
    assert np.allclose(x, series[idx], rtol=1e-4, atol=0.0)


def test_compare_linear_matches_modes(linear_pair):
    """A model against itself pairs every mode with itself; against the wake model the
    rigid-body modes keep their names, and move by less than 0.3 1/s in hover (measured
    on this grid: pitch subsidence −1.42 → −1.49, roll/flap −3.60 ± 4.00j →
    −3.66 ± 3.78j, the rest below 0.02)."""
    lin_d, lin_w = linear_pair
    same = compare_linear(lin_d, lin_d)
    assert np.allclose(same.eigenvalues[:, 0], same.eigenvalues[:, 1])
    a, b = same.off_axis["q/p, lateral cyclic"]
    assert a == b
    cmp = compare_linear(lin_d, lin_w)
    for name in ("heave subsidence", "phugoid", "pitch subsidence", "roll subsidence", "lateral phugoid"):
        i = cmp.names.index(name)
        assert abs(cmp.eigenvalues[i, 0] - cmp.eigenvalues[i, 1]) < 0.3, name
    assert "free wake" in cmp.table()


def test_dynamic_inflow_design_on_the_free_wake_model(linear_pair):
    """The LQR attitude-command design on the 9-state dynamic-inflow model stays stable
    closed around the full free-wake model (slowest root −0.0088 1/s on both)."""
    lin_d, lin_w = linear_pair
    design = design_lqr(reduce(lin_d, keep="rigid_body_with_heading"), integral=("phi", "theta"))
    for lin in (lin_d, lin_w):
        assert np.max(np.asarray(evaluate(design, lin).poles()).real) < 0.0


def test_result_pickles_and_reports(hover):
    _, wt = hover
    again = pickle.loads(pickle.dumps(wt))
    assert np.array_equal(again.element_inflow.coefficients, wt.element_inflow.coefficients)
    assert "theta_0" in wt.summary()
    # the wake it was trimmed with: COARSE's grid, solve_wake's 0.1-chord physical core
    assert "wake: 15 deg grid, 1 free + 2 far-wake turns, initial core 0.1 chord" in wt.summary()


def test_loop_that_does_not_settle_raises(model, hover):
    """The contract (an error naming the control change), not the wake, is under test:
    the coarsest grid the solver takes (30°, two turns, one of them far wake) will do."""
    base, _ = hover
    with pytest.raises(WakeTrimError, match="did not settle"):
        trim_with_wake(model, base.condition, initial=base, tolerance=1e-9, max_wake_solutions=1,
                       rate_distortion=False, progress=False, dpsi=math.radians(30.0), turns=2, far_turns=1)


#: The forward-flight trims with the wake (this and the banked turn) are opt-in: 20–30 s
#: each; the forward-flight wake itself stays in the default suite (tests/wake/test_solve.py).
@pytest.mark.slow
def test_forward_flight_trim_with_wake(model, uh60a_trims):
    """80 kt (μ = 0.19) with `forward_flight_wake_options(model, core=1.0)`: the loop
    settles in five wake solutions (measured control changes 0.57°, 0.10°, 0.04°,
    0.016°, 0.006°), the total inflow at the trim is the wake's (RMS
    difference below 3 % of the mean inflow), and the linear model keeps the named
    forward-flight modes within 0.3 1/s of the Pitt–Peters ones (measured at 80 kt:
    short period −3.07 ± 1.76j → −2.90 ± 1.92j, the rest within 0.03). The wake moves
    the lateral cyclic by about +0.57° (−0.35° to +0.22° at 80 kt), the longitudinal
    and collective by less than 0.05°."""
    from helidyn.wake import forward_flight_wake_options

    base = uh60a_trims[80]  # trim(model, FlightCondition(speed=80.0 * KNOT))
    cond = base.condition
    wt = trim_with_wake(model, cond, initial=base, progress=False, **forward_flight_wake_options(model, core=1.0))
    assert wt.control_change[-1] < math.radians(0.01)
    assert _inflow_mismatch(model, wt) < 0.03
    assert wt.trim["theta_1c"] - base["theta_1c"] > math.radians(0.3)
    cmp = compare_linear(linearize(model, base), linearize(wt.model, wt.trim))
    for name in ("spiral", "heave subsidence", "phugoid", "Dutch roll", "short period"):
        i = cmp.names.index(name)
        assert abs(cmp.eigenvalues[i, 0] - cmp.eigenvalues[i, 1]) < 0.3, name


def _disc_k(model, d):
    """Keller's K of a rate derivative over the disc (pitch, roll), area weights."""
    rm = model.rotor
    rb = rm.ra / rm.radius
    w = rm.wa * rb
    return (float(np.sum(w * rb * d[0, 1]) / np.sum(w * rb**2)), float(np.sum(w * rb * d[1, 2]) / np.sum(w * rb**2)))


def test_rate_derivative_form_is_checked(model, hover):
    _, wt = hover
    with pytest.raises(ValueError, match="circulation must be"):
        wake_rate_coefficients(wt.model, wt.trim, circulation="free")


@pytest.mark.slow
def test_rate_derivative_with_the_circulation_loop(model, uh60a_trims):
    """Opt-in (about 2.5 min): hover on the 10° grid, 4 turns. The derivative of the
    wake's correction with the circulation loop on (less the steady Pitt–Peters inflow
    of the same loads) against the geometry-only one: disc K 0.33 against 0.13
    (measured), both of Keller's sign; asked: 0 < held < loop < 1.5. On the 15° grid
    the hover circulation loop with the one-chord interaction core does not converge."""
    base = uh60a_trims[0]  # trim(model, FlightCondition(speed=0.0))
    wt = trim_with_wake(model, base.condition, initial=base, progress=False)
    held = _disc_k(model, wt.element_inflow.rate_coefficients)
    loop = _disc_k(model, wake_rate_coefficients(wt.model, wt.trim, circulation="loop"))
    for h, lo in zip(held, loop):
        assert 0.0 < h < lo < 1.5


@pytest.mark.slow
def test_banked_turn_trim_with_wake(model):
    """A coordinated 30° banked turn at 80 kt: the wake is solved with the turn's body
    rates (maneuver term), the element inflow refers its rate distortion to the turn's
    tip-path-plane rates, and the loop settles (measured: six wake solutions, lateral
    cyclic +0.47°, longitudinal −0.11°); the total inflow at the trim is the wake's."""
    from helidyn.wake import forward_flight_wake_options

    V = 80.0 * KNOT
    cond = FlightCondition(speed=V, turn_rate=STANDARD_GRAVITY * math.tan(math.radians(30.0)) / V)
    wt = trim_with_wake(model, cond, progress=False, **forward_flight_wake_options(model, core=1.0))
    assert wt.control_change[-1] < math.radians(0.01)
    assert _inflow_mismatch(model, wt) < 0.03
    # the turn's pitch rate q = Ω_turn sin φ cos θ, over Ω, is the reference
    from helidyn import state_at

    y, _ = state_at(wt.trim, 0.0)
    assert wt.element_inflow.reference_rates[0] == pytest.approx(y[4] / model.omega, rel=0.05)
    assert abs(wt.element_inflow.reference_rates[0]) > 1e-3


@pytest.mark.slow
def test_hover_warm_start_reaches_the_same_trim_in_fewer_iterations(model, uh60a_trims):
    """Opt-in (two trims with the wake, 20 s): `trim_with_wake` warm-starts its later
    wake solutions in hover (the default there; the default suite's hover trims use
    it). On a 30° grid with 2 turns: the same trim as without the warm start within the
    loop's 0.01° tolerance a few times over (measured 0.002°), the same C_T within
    0.1 % (measured 1e-4), and the last wake solution in under half the cold one's
    relaxation iterations (measured 19 against 176; on the 15° grid 17–62 against
    about 195 per later solution, 28.9 → 12.6 s in all)."""
    base = uh60a_trims[0]
    grid = dict(dpsi=math.radians(30.0), turns=2, far_turns=1, rate_distortion=False, progress=False,
                max_wake_solutions=12)
    warm, cold = (trim_with_wake(model, base.condition, initial=base, warm_start=w, **grid) for w in (True, False))
    assert np.max(np.abs(np.degrees(warm.controls[-1] - cold.controls[-1]))) < 0.03
    assert warm.thrust_coefficient[-1] == pytest.approx(cold.thrust_coefficient[-1], rel=1e-3)
    assert len(warm.wake.rms_history) < 0.5 * len(cold.wake.rms_history)


def test_warm_start_on_another_grid(model, hover):
    """A wake on another Δψ with the same turns is interpolated (`helidyn.wake.sequencing`):
    the 15° hover wake starts the 30° one, which ends on the wake solved from the helix
    (λ0 within 1e-3, both relaxed to RMS 1e-4; measured 9e-5 from `solve_wake`'s 15°
    wake, in 63 relaxation iterations against 198); other turns are refused, by name."""
    from helidyn.wake import solve_wake

    base, warm = hover
    grid = dict(dpsi=math.radians(30.0), turns=3, progress=False)
    started = solve_wake(model, base, warm_start=warm.wake, **grid)
    cold = solve_wake(model, base, **grid)
    assert started.inflow_harmonics[0] == pytest.approx(cold.inflow_harmonics[0], rel=1e-3)
    with pytest.raises(ValueError, match="same blades, turns, blade elements and vortices"):
        solve_wake(model, base, dpsi=math.radians(30.0), turns=4, progress=False, warm_start=warm.wake)
    with pytest.raises(ValueError, match="warm_start must be a wake on the same grid"):
        solve_wake(model, base, dpsi=math.radians(15.0), turns=4, progress=False, warm_start=warm.wake)
    with pytest.raises(TypeError, match="warm_start must be a WakeSolution"):
        solve_wake(model, base, progress=False, warm_start="wake")
    with pytest.raises(TypeError, match="warm_start must be True, False or None"):
        trim_with_wake(model, base.condition, initial=base, progress=False, warm_start="yes", **COARSE)


def test_warm_start_without_the_circulation_loop_keeps_the_trims_circulation(model, hover):
    """With ``circulation_loop=False`` the wake is that of the trim's own circulation,
    warm start or not: only the geometry is taken from the other wake (here the hover
    trim's looped one; the same bound circulation exactly, the geometry within a few
    relaxation tolerances)."""
    from helidyn.wake import solve_wake

    base, wt = hover
    looped = wt.wake
    cold = solve_wake(model, base, circulation_loop=False, progress=False, **COARSE)
    warm = solve_wake(model, base, circulation_loop=False, progress=False, warm_start=looped, **COARSE)
    assert np.array_equal(warm.bound_circulation, cold.bound_circulation)
    assert not np.allclose(looped.bound_circulation, cold.bound_circulation, rtol=1e-3)
    R = model.rotor.radius
    assert np.sqrt(np.mean((warm.tip_vortex - cold.tip_vortex) ** 2)) / R < 5e-3
