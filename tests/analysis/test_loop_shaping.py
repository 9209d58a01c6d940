"""Loop shaping and the ν-gap: analytic cases first, then the UH-60A design."""

from __future__ import annotations

import math

import numpy as np
import pytest

from helidyn.analysis.loop_shaping import align, ncf_controller, ncf_margin, observer_form
from helidyn.analysis.robustness import leak_integrators, nu_gap, stability_margin
from helidyn.errors import AnalysisError


def first_order(k: float, a: float):
    """k/(s − a) as (A, B, C, D)."""
    return np.array([[a]]), np.array([[1.0]]), np.array([[k]]), np.array([[0.0]])


# ---------------------------------------------------------------- ν-gap, analytic
@pytest.mark.parametrize("k1, k2", [(1.0, 2.0), (3.0, 0.5), (0.5, 0.25), (0.2, 0.1)])
def test_nu_gap_of_two_gains_on_one_lag_is_the_closed_form(k1, k2):
    # κ(ω) = |k1 − k2| √x / √((x + k1²)(x + k2²)), x = 1 + ω² ≥ 1, peaks at x = k1 k2
    # (|k1 − k2|/(k1 + k2)) if k1 k2 ≥ 1, else at ω = 0; det(1 + p2* p1) > 0: no winding.
    x = max(k1 * k2, 1.0)
    exact = abs(k1 - k2) * math.sqrt(x / ((x + k1**2) * (x + k2**2)))
    got = nu_gap(first_order(k1, -1.0), first_order(k2, -1.0))
    assert got.condition
    assert got.gap == pytest.approx(exact, rel=1e-7)


def test_nu_gap_stable_against_unstable_lag():
    # 1/(s+1) against 1/(s−1): κ = 2/(2 + ω²) reaches 1 at ω = 0, where
    # 1 + p2* p1 vanishes: δ_ν = 1.
    assert nu_gap(first_order(1.0, -1.0), first_order(1.0, 1.0)).gap == 1.0
    # k = 0.5: max κ = 2k/(1 + k²) = 0.8 but the winding condition fails (δ_ν = 1);
    # k = 2: the same max κ, and the condition holds (δ_ν = 0.8).
    low = nu_gap(first_order(0.5, -1.0), first_order(0.5, 1.0))
    high = nu_gap(first_order(2.0, -1.0), first_order(2.0, 1.0))
    assert low.chordal == pytest.approx(0.8) and not low.condition and low.gap == 1.0
    assert high.condition and high.gap == pytest.approx(0.8)


def test_nu_gap_is_continuous_as_a_pole_crosses_the_axis_and_symmetric():
    # 2/(s + 1) against 2/(s − a): det(1 + p2* p1) never vanishes on jω for a < 4, so
    # the gap is continuous through a = 0 (where η(P2) changes by one).
    left = nu_gap(first_order(2.0, -1.0), first_order(2.0, -1e-3)).gap
    right = nu_gap(first_order(2.0, -1.0), first_order(2.0, 1e-3)).gap
    assert abs(left - right) < 2e-3
    P, Q = first_order(2.0, -1.0), first_order(1.5, 0.7)
    assert nu_gap(P, Q).gap == pytest.approx(nu_gap(Q, P).gap, rel=1e-8)
    assert nu_gap(P, P).gap == pytest.approx(0.0, abs=1e-12)


def test_nu_gap_refuses_poles_on_the_axis_and_leak_moves_them():
    integrator = first_order(1.0, 0.0)
    with pytest.raises(AnalysisError, match="P1"):
        nu_gap(integrator, first_order(1.0, -1.0))
    A = leak_integrators(np.array([[0.0, 1.0], [0.0, -2.0]]), leak=1e-3)
    assert np.sort(np.linalg.eigvals(A).real) == pytest.approx([-2.0, -1e-3])


def test_stability_margin_of_unity_feedback_around_a_lag():
    # P = 1/(s+1), K = −1: the peak of ‖[1; −1](1 + P)⁻¹[1, P]‖ is √2 at ω → ∞.
    K = (np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.array([[-1.0]]))
    assert stability_margin(first_order(1.0, -1.0), K) == pytest.approx(1 / math.sqrt(2), rel=1e-6)
    # K = +2 (positive feedback) destabilises it: b = 0.
    K2 = (np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.array([[2.0]]))
    assert stability_margin(first_order(1.0, -1.0), K2) == 0.0


# ---------------------------------------------------------------- NCF, analytic
def test_ncf_margin_of_an_integrator_and_of_an_unstable_lag():
    # 1/s: X = Z = 1, γ_min = √2. 1/(s − 1): X = Z = 1 + √2, γ_min = √(1 + (1 + √2)²).
    assert ncf_margin(*first_order(1.0, 0.0)[:3])[0] == pytest.approx(math.sqrt(2.0))
    assert ncf_margin(*first_order(1.0, 1.0)[:3])[0] == pytest.approx(math.sqrt(1 + (1 + math.sqrt(2)) ** 2))


def test_ncf_margin_against_the_hankel_norm_of_the_coprime_factors():
    # ε_max = √(1 − ‖[N M]‖_H²), with [N M] = [C; 0] + ... the normalized left factors
    # (A + H C, [B, H], R^(-1/2) C, R^(-1/2)[0, I]), H = −Z Cᵀ (two routes to γ_min).
    import control

    rng = np.random.default_rng(3)
    A = rng.normal(size=(4, 4))
    B, C = rng.normal(size=(4, 2)), rng.normal(size=(2, 4))
    gmin, X, Z = ncf_margin(A, B, C)
    H = -Z @ C.T
    NM = control.ss(A + H @ C, np.hstack([B, H]), C, np.hstack([np.zeros((2, 2)), np.eye(2)]))
    hankel = float(np.max(control.hankel_singular_values(NM)))
    assert 1.0 / gmin == pytest.approx(math.sqrt(1.0 - hankel**2), rel=1e-6)


def test_ncf_controller_achieves_gamma_and_matches_its_observer_form():
    rng = np.random.default_rng(7)
    A = rng.normal(size=(4, 4))
    B, C = rng.normal(size=(4, 2)), rng.normal(size=(2, 4))
    gmin, X, Z = ncf_margin(A, B, C)
    gamma = 1.1 * gmin
    K = ncf_controller(A, B, C, gamma, X, Z)
    P = (A, B, C, np.zeros((2, 2)))
    achieved = 1.0 / stability_margin(P, K)  # the central controller: γ_min ≤ achieved ≤ γ
    assert gmin * (1 - 1e-6) <= achieved <= gamma * (1 + 1e-6)
    H, F = observer_form(A, B, C, gamma, X, Z)
    Ko = (A + H @ C + B @ F, -H, F, np.zeros((2, 2)))
    for w in (0.01, 0.7, 3.0, 40.0):
        g1 = K[2] @ np.linalg.solve(1j * w * np.eye(4) - K[0], K[1])
        g2 = Ko[2] @ np.linalg.solve(1j * w * np.eye(4) - Ko[0], Ko[1])
        assert np.allclose(g1, g2, rtol=1e-8, atol=1e-10)
    with pytest.raises(AnalysisError, match="gamma"):
        ncf_controller(A, B, C, 0.99 * gmin, X, Z)


def test_align_inverts_a_real_matrix():
    G = np.array([[2.0, 1.0], [0.5, 3.0]])
    assert np.allclose(G @ align(G), np.eye(2))


# ---------------------------------------------------------------- the UH-60A design
@pytest.fixture(scope="module")
def design_80(uh60a_lin):
    from helidyn import reduce
    from helidyn.analysis.loop_shaping import design_loop_shaping

    return design_loop_shaping(reduce(uh60a_lin[80]))


def test_loop_shaping_at_80_kt_tracks_attitude_exactly_on_the_full_model(design_80, uh60a_lin):
    import control

    from helidyn.analysis.design import evaluate

    d = design_80
    assert 0.25 < d.weights["epsilon"] <= d.weights["epsilon_max"]
    assert d.weights["epsilon"] >= 1.0 / (1.1 * d.weights["gamma_min"]) * (1 - 1e-6)
    cl = evaluate(d, uh60a_lin[80])
    poles = np.asarray(cl.poles())
    poles = poles[np.abs(poles) > 1e-8]  # the heading, neither fed back nor driven
    assert poles.real.max() < -0.01
    labels = list(cl.output_labels)
    dc = np.real(np.asarray(cl(1e-7j)))[[labels.index("phi"), labels.index("theta")]]
    assert np.allclose(dc, np.eye(2), atol=1e-6)
    t = np.linspace(0.0, 1.0, 201)
    for j, (on, off) in enumerate((("phi", "theta"), ("theta", "phi"))):
        U = np.zeros((2, t.size))
        U[j] = 0.02
        y = control.forced_response(cl, T=t, U=U).outputs
        assert abs(y[labels.index(off), -1]) < 0.2 * abs(y[labels.index(on), -1])
    assert np.all(d.margins.phase_margin[1:3] > 35.0)


def test_loop_shaping_rejects_bad_arguments(uh60a_lin):
    from helidyn import reduce
    from helidyn.analysis.loop_shaping import design_loop_shaping

    red = reduce(uh60a_lin[80])
    with pytest.raises(AnalysisError, match="gamma_factor"):
        design_loop_shaping(red, gamma_factor=0.9)
    with pytest.raises(AnalysisError, match="crossover"):
        design_loop_shaping(red, crossover={"phi": 2.0})
    with pytest.raises(AnalysisError, match="order"):
        design_loop_shaping(red, order=100)


def test_reduced_loop_shaping_controller_keeps_the_loop_stable(uh60a_lin):
    from helidyn import reduce
    from helidyn.analysis.design import evaluate
    from helidyn.analysis.loop_shaping import design_loop_shaping

    d = design_loop_shaping(reduce(uh60a_lin[80]), order=8)
    assert d.weights["K_inf"]["A"].shape == (8, 8) and d.weights["K_inf_full_order"] > 8
    assert d.weights["epsilon"] > 0.2
    poles = np.asarray(evaluate(d, uh60a_lin[80]).poles())
    assert poles[np.abs(poles) > 1e-8].real.max() < 0


def test_design_metrics_and_margins_of_the_loop_shaping_design(design_80, uh60a_lin):
    from helidyn.analysis.design_metrics import design_metrics, design_nu_gap, generalized_margin

    m = design_metrics(design_80, uh60a_lin[80])
    assert m.slowest_root < -0.01 and m.steady_state_error < 1e-6 and m.off_axis_1s < 0.2
    b = generalized_margin(design_80)
    assert 0.0 < b < 1.0
    assert design_nu_gap(design_80, design_80.plant, design_80.plant) == pytest.approx(0.0, abs=1e-9)


# ---------------------------------------------------------------- two degrees of freedom
def test_reference_model_is_a_unit_dc_second_order_per_axis():
    import control

    from helidyn.analysis.loop_shaping import reference_model

    A, B, C, D = reference_model((2.5, 2.0), damping=0.8)
    T = control.ss(A, B, C, D)
    assert np.allclose(np.real(np.asarray(T(0.0))), np.eye(2), atol=1e-12)
    poles = np.sort_complex(np.asarray(T.poles()))
    # ω_n²/(s² + 2ζω_n s + ω_n²): |p| = ω_n, −Re p / |p| = ζ
    assert np.allclose(np.sort(np.abs(poles)), [2.0, 2.0, 2.5, 2.5])
    assert np.allclose(-poles.real / np.abs(poles), 0.8)


@pytest.fixture(scope="module")
def design_80_two_dof(uh60a_lin):
    from helidyn import reduce
    from helidyn.analysis.loop_shaping import design_loop_shaping

    return design_loop_shaping(reduce(uh60a_lin[80]), degrees_of_freedom=2)


def test_two_dof_loop_shaping_at_80_kt_is_decoupled_and_exact_on_the_full_model(design_80_two_dof, uh60a_lin):
    """The 2-DOF design's goal (issue: off-axis below 10 % of on-axis at 1 s) on the full
    61-state model it was not designed on, zero steady-state error, and the γ the
    controller achieves on the generalized plant between the optimum and the γ asked."""
    from helidyn.analysis.design_metrics import design_metrics

    d = design_80_two_dof
    w = d.weights
    assert w["degrees_of_freedom"] == 2
    # SB10FD at 1.1 × the optimum: the closed loop achieves at most that, at least the optimum
    assert w["gamma_two_dof_optimal"] * (1 - 1e-3) <= w["gamma_two_dof"] <= w["gamma_claimed"] * (1 + 1e-3)
    assert 0.2 < w["epsilon"] <= w["epsilon_max"]
    m = design_metrics(d, uh60a_lin[80])
    assert m.slowest_root < -0.01
    assert m.steady_state_error < 1e-4
    assert m.off_axis_1s < 0.10
    # the controller is well conditioned (at SB10AD's optimum it has poles near 1e8 rad/s)
    assert np.abs(np.linalg.eigvals(d.controller.A)).max() < 100.0


def test_two_dof_loop_shaping_on_the_nonlinear_model_at_80_kt(design_80_two_dof, uh60a_lin, uh60a_trims):
    """A 0.02 rad step in each axis around the nonlinear model (1 s): off-axis below 10 %
    of on-axis, as on the full linear model, and the two within 2 % of the on-axis peak."""
    assert_decoupled_on_the_nonlinear_model(design_80_two_dof, uh60a_trims[80], uh60a_lin[80], least_on_axis=0.4)


def assert_decoupled_on_the_nonlinear_model(design, trim_result, lin, *, least_on_axis: float):
    """0.02 rad steps of φ_cmd and θ_cmd around the nonlinear model, 1 s: the on-axis
    attitude at 1 s between `least_on_axis` and 1 of the command, the off-axis below
    10 % of it, and the nonlinear response within 2 % (of its peak) of the linear."""
    from helidyn import simulate_closed_loop

    for on, off in (("phi", "theta"), ("theta", "phi")):
        r = simulate_closed_loop(design, trim_result, lin, {on: 0.02}, t_end=1.0)
        j, k = r.outputs.index(on), r.outputs.index(off)
        assert least_on_axis < r.nonlinear[-1, j] / 0.02 < 1.0
        assert abs(r.nonlinear[-1, k]) < 0.10 * abs(r.nonlinear[-1, j])
        assert r.difference(on) < 0.02


def test_two_dof_loop_shaping_rejects_bad_arguments(uh60a_lin):
    from helidyn import reduce
    from helidyn.analysis.loop_shaping import design_loop_shaping

    red = reduce(uh60a_lin[80])
    with pytest.raises(AnalysisError, match="degrees_of_freedom"):
        design_loop_shaping(red, degrees_of_freedom=3)
    with pytest.raises(AnalysisError, match="rho"):
        design_loop_shaping(red, degrees_of_freedom=2, rho=0.0)


@pytest.fixture(scope="module")
def designs_model_following(uh60a_lin):
    from helidyn import reduce
    from helidyn.analysis.loop_shaping import design_loop_shaping

    return {kt: design_loop_shaping(reduce(lin), model_following=True) for kt, lin in uh60a_lin.items()}


def test_feedforward_with_every_state_carried_is_the_exact_inverse_of_the_design_model(designs_model_following):
    """Module notes step 6: with u, w, v and r carried the feedforward inverts the design
    model (inner loops closed) exactly, so on its own, open loop, it must put φ and θ on
    the reference model's response to round-off, and its own states are the plant's u,
    w, v, r; with fewer carried it does not."""
    import control

    from helidyn.analysis.loop_shaping import CROSSOVER, feedforward, reference_model

    d = designs_model_following[80]
    assert d.weights["feedforward_states"] == ("u", "w", "v", "r")
    plant = d.weights["cyclic_plant"]
    A, B = plant["A"], plant["B"]
    S = list(d.plant.states)
    ref = reference_model([CROSSOVER["phi"], CROSSOVER["theta"]])
    t = np.linspace(0.0, 8.0, 801)
    for carried, worst in ((("u", "w", "v", "r"), 1e-11), (("w", "v"), None)):
        AF, BF, CF, DF = feedforward(A, B, S, ref, carried)
        n, nf = len(S), AF.shape[0]
        Cx = np.eye(len(S))[[S.index(s) for s in ("phi", "theta") + carried]]
        Cf = np.vstack([-CF[2:], -np.eye(nf)[4:]])
        # feedforward into the plant, open loop: outputs [φ − φ_r, θ − θ_r, x_f − x[carried], φ_r, θ_r]
        series = control.ss(np.block([[AF, np.zeros((nf, n))], [B @ CF[:2], A]]), np.vstack([BF, B @ DF[:2]]),
                            np.block([[Cf, Cx], [CF[2:], np.zeros((2, n))]]), 0)
        for k in range(2):
            y = control.forced_response(series, T=t, U=np.outer(np.eye(2)[k], np.full(t.size, 0.02))).outputs
            assert y[-2 + k, -1] / 0.02 == pytest.approx(1.0, abs=1e-3)  # the reference itself settled
            error = np.max(np.abs(y[:-2]), axis=1) / 0.02
            if worst is not None:
                assert np.all(error < worst), (carried, k, error)
            else:
                assert error[:2].max() > 1e-3, (carried, k)  # u and r left out: not an inverse


def test_model_following_loop_shaping_is_decoupled_in_hover_and_at_80_kt(designs_model_following, uh60a_lin):
    """The issue's decoupling goal (off-axis below 10 % of on-axis at 1 s) on the full
    61-state model, in hover (where the DC-prefiltered 2-DOF design reaches 1.1) and at
    80 kt; exact tracking; the feedback the same as the 1-DOF design's (same ε)."""
    from helidyn import reduce
    from helidyn.analysis.design_metrics import design_metrics
    from helidyn.analysis.loop_shaping import design_loop_shaping

    for kt, d in designs_model_following.items():
        m = design_metrics(d, uh60a_lin[kt])
        assert m.off_axis_1s < 0.10, kt
        assert m.on_axis_1s > 0.6, kt
        assert m.steady_state_error < 1e-6, kt
        assert m.slowest_root < 0.0, kt
        assert np.all(d.weights["feedforward_zero_dynamics"].real < 0.0)
        # hover: the drift zeros are right of the origin with r carried, so r is left out
        assert d.weights["feedforward_states"] == (("u", "w", "v") if kt == 0 else ("u", "w", "v", "r"))
        one_dof = design_loop_shaping(reduce(uh60a_lin[kt]))
        assert d.weights["epsilon"] == pytest.approx(one_dof.weights["epsilon"], rel=1e-9)


def test_model_following_loop_shaping_on_the_nonlinear_model_in_hover(designs_model_following, uh60a_lin,
                                                                       uh60a_trims):
    """0.02 rad steps around the nonlinear model in hover (1 s): off-axis below 10 % of
    on-axis (measured 0.4 % after φ_cmd, 8.5 % after θ_cmd), and nonlinear within 2 % of
    linear."""
    assert_decoupled_on_the_nonlinear_model(designs_model_following[0], uh60a_trims[0], uh60a_lin[0],
                                            least_on_axis=0.5)


def test_model_following_rejects_bad_arguments(uh60a_lin):
    from helidyn import reduce
    from helidyn.analysis.loop_shaping import design_loop_shaping

    red = reduce(uh60a_lin[80])
    with pytest.raises(AnalysisError, match="model_following needs degrees_of_freedom=1"):
        design_loop_shaping(red, degrees_of_freedom=2, model_following=True)
    with pytest.raises(AnalysisError, match="model_following must be"):
        design_loop_shaping(red, model_following="yes")
    for bad in ("uwvr", [("u", "x")], [()], [("w", "w")]):
        with pytest.raises(AnalysisError, match="feedforward_states"):
            design_loop_shaping(red, model_following=True, feedforward_states=bad)


def test_flap_design_model_keeps_the_rigid_body_feedforward_and_decouples(uh60a_lin):
    """Module notes step 7, UH-60A, the full dynamic-inflow model in hover and at 80 kt.
    With the first flap mode's cyclic coordinates kept (12 states), the feedforward is
    that of the 8-state design at the same crossovers to round-off (residualising the
    12-state model to the rigid body is residualising the full one), and the loop at
    twice the crossovers in hover (5 and 4 rad/s; 1× at 80 kt) meets the issue's goals
    on the full model: off-axis below 10 % of on-axis at 1 s (measured 0.097 and 0.037 on
    the study's models), exact tracking, stable."""
    from helidyn import reduce
    from helidyn.analysis.design_metrics import design_metrics
    from helidyn.analysis.loop_shaping import CROSSOVER, design_loop_shaping
    from helidyn.analysis.reduction import RIGID_BODY, flap_states

    assert flap_states(uh60a_lin[0]) == ("q2_1c", "q2_1s", "qd2_1c", "qd2_1s")  # q1 is the lag mode
    for kt, scale in ((0, 2.0), (80, 1.0)):
        crossover = {k: scale * v for k, v in CROSSOVER.items()}
        flap = reduce(uh60a_lin[kt], keep="rigid_body_with_flap")
        assert flap.states == RIGID_BODY + flap_states(uh60a_lin[kt])
        d = design_loop_shaping(flap, model_following=True, crossover=crossover)
        rigid = design_loop_shaping(reduce(uh60a_lin[kt]), model_following=True, crossover=crossover)
        for key in "ABCD":
            a, b = d.weights["feedforward"][key], rigid.weights["feedforward"][key]
            assert np.allclose(a, b, rtol=1e-8, atol=1e-10 * max(1.0, np.abs(b).max())), (kt, key)
        m = design_metrics(d, uh60a_lin[kt])
        assert m.off_axis_1s < 0.10, kt
        assert m.steady_state_error < 1e-6, kt
        assert m.slowest_root < 0.0, kt


def test_flap_states_need_a_named_flap_mode(uh60a_lin):
    import dataclasses

    from helidyn import reduce
    from helidyn.analysis.reduction import flap_states

    bare = dataclasses.replace(uh60a_lin[80], rotor_modes=())
    with pytest.raises(AnalysisError, match="no first flap mode"):
        flap_states(bare)
    with pytest.raises(AnalysisError, match="rigid_body_with_flap"):
        reduce(uh60a_lin[80], keep="rigid_body_flap")
