"""Rotor-state-feedback LQR (`helidyn.analysis.rotor_state_feedback`) and the LQR's
reference-model command form."""

import math

import numpy as np
import pytest

from helidyn import design_lqr, reduce
from helidyn.analysis.closed_loop import simulate_closed_loop
from helidyn.analysis.design import evaluate
from helidyn.analysis.design_metrics import design_metrics
from helidyn.analysis.reduction import RIGID_BODY, rotor_states
from helidyn.analysis.rotor_measurement import MeasuredSignals, trim_at, trim_series
from helidyn.analysis.rotor_state_feedback import design_rotor_state_feedback
from helidyn.errors import AnalysisError, AnalysisTypeError
from tests.conftest import toy_linear_model


@pytest.fixture(scope="module")
def rsf_designs(uh60a_lin):
    return {kt: design_rotor_state_feedback(lin) for kt, lin in uh60a_lin.items()}


def test_rotor_states_are_the_first_flap_modes_coning_and_tilt(uh60a_lin):
    # the UH-60A's first blade mode is the lag mode, its second the first flap mode
    lin = uh60a_lin[0]
    assert lin.rotor_modes[:2] == ("lag1", "flap1")
    assert rotor_states(lin) == ("q2_0", "q2_1c", "q2_1s", "qd2_0", "qd2_1c", "qd2_1s")
    assert reduce(lin, keep="rigid_body_with_rotor").states == RIGID_BODY + rotor_states(lin)


@pytest.mark.parametrize("kt", [0, 80])
def test_rotor_state_feedback_tracks_and_decouples_on_the_full_model(uh60a_lin, rsf_designs, kt):
    """The issue's goal on the full 61-state model: stable, zero steady-state error,
    off-axis below 10 % of on-axis at 1 s (and over the whole first second)."""
    d = rsf_designs[kt]
    assert d.stable and len(d.plant.states) == 14
    m = design_metrics(d, uh60a_lin[kt])
    assert m.slowest_root < 0
    assert m.steady_state_error < 1e-8
    assert m.peak_off_axis_1s < 0.10
    assert 0.5 < m.on_axis_1s < 1.1


def test_reference_form_has_the_same_feedback_and_follows_the_reference_model(uh60a_lin):
    """``command="reference"``: the same K and margins as the integral form; the
    controller's own states are the reference model (its poles those of
    ω_n²/(s² + 2ζω_n s + ω_n²) per axis) and the integrators; its closed loop is the
    controller closed around the design model; the DC gain is exactly I."""
    import control

    from helidyn.analysis.loop_shaping import CROSSOVER, REFERENCE_DAMPING

    red = reduce(uh60a_lin[80])
    plain, ref = design_lqr(red), design_lqr(red, command="reference")
    np.testing.assert_array_equal(plain.K, ref.K)
    np.testing.assert_array_equal(plain.margins.phase_margin, ref.margins.phase_margin)
    Ac = np.asarray(ref.controller.A)
    expected = [w * (-REFERENCE_DAMPING + s * 1j * math.sqrt(1 - REFERENCE_DAMPING**2))
                for w in CROSSOVER.values() for s in (1, -1)] + [0.0, 0.0]
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(Ac)), np.sort_complex(np.array(expected)),
                               atol=1e-12)
    assert ref.weights["reference_crossover"] == CROSSOVER
    t = np.linspace(0, 2, 101)
    own, closed = ref.closed_loop, evaluate(ref, red)
    for a in ("phi", "theta"):
        responses = []
        for sys in (own, closed):
            U = np.zeros((sys.ninputs, t.size))
            U[list(sys.input_labels).index(f"{a}_cmd")] = 1.0
            responses.append(control.forced_response(sys, T=t, U=U).outputs[list(sys.output_labels).index(a)])
        np.testing.assert_allclose(*responses, atol=1e-9)
        assert abs(responses[0][0]) < 1e-12  # the command passes through the reference: no jump
    assert design_metrics(ref, red).steady_state_error < 1e-9


def test_rotor_measurement_inverts_the_multiblade_transform(uh60a_model, uh60a_trims):
    """y = y*(ψ) + 𝒯(ψ) x_NR (`helidyn.mbc.state_transform`) measures x_NR's rotor
    coordinates at any azimuth; the trim itself measures zero."""
    from helidyn import mbc
    from helidyn.trim import state_at

    tr = uh60a_trims[80]
    L = uh60a_model.layout
    names = ["q2_0", "q2_1c", "q2_1s", "qd2_0", "qd2_1c", "qd2_1s", "q1_d", "qd3_1s"]
    signals, coefficients = MeasuredSignals(uh60a_model, names), trim_series(tr)

    def measure(y, psi):
        return signals.perturbation(y, psi, np.zeros(0), trim_at(coefficients, psi))

    rng = np.random.default_rng(3)
    for psi in (0.0, 0.3141, 2.0001, 5.9):
        y_trim = state_at(tr, psi)[0]
        np.testing.assert_allclose(measure(y_trim, psi), 0.0, atol=1e-12 * np.abs(y_trim).max())
        T, _ = mbc.state_transform(L.n_states, L.displacements, L.velocities, psi, uh60a_model.omega)
        x_nr = 1e-3 * rng.standard_normal(L.n_states)
        y = y_trim + T @ x_nr
        labels = mbc.harmonic_labels(L.n_blades)
        expected = [x_nr[(L.velocities if n.startswith("qd") else L.displacements)
                         [int(n.split("_")[0].lstrip("qd")) - 1, labels.index(n.split("_")[1])]] for n in names]
        # y − y_trim cancels to round-off of the trim's largest state (3.5e-14 seen on a 9e-6 signal)
        np.testing.assert_allclose(measure(y, psi), expected, rtol=1e-9, atol=1e-13 * np.abs(y_trim).max())
        # mixed with states of the model, each signal in its own slot
        mixed = MeasuredSignals(uh60a_model, ["theta", "q2_1c", "p"]).values(y, psi)
        np.testing.assert_array_equal(mixed[[0, 2]], y[[L.index("theta"), L.index("p")]])
        assert mixed[1] == pytest.approx(signals.values(y, psi)[1], rel=1e-12)


def test_rotor_state_feedback_on_the_nonlinear_model_follows_the_linear(uh60a_lin, uh60a_trims, rsf_designs):
    """Hover, 0.01 rad roll step, 1.5 s: the blades' multiblade coordinates fed back at
    each instant; nonlinear and linear within 5 % of the peak."""
    r = simulate_closed_loop(rsf_designs[0], uh60a_trims[0], uh60a_lin[0], {"phi": 0.01}, t_end=1.5)
    assert r.difference("phi") < 0.05
    assert abs(r.nonlinear[-1, r.outputs.index("phi")] / 0.01 - 1.0) < 0.3


def test_rotor_state_feedback_errors(uh60a_lin):
    with pytest.raises(AnalysisTypeError, match="lin must be"):
        design_rotor_state_feedback("model")
    for bad in (0.0, -1.0, math.nan, "3", True):
        with pytest.raises(AnalysisError, match="rotor_scale"):
            design_rotor_state_feedback(uh60a_lin[0], rotor_scale=bad)
    toy = toy_linear_model(-np.eye(8), np.ones((8, 4)), RIGID_BODY)
    with pytest.raises(AnalysisError, match="no first flap mode"):
        design_rotor_state_feedback(toy)
    red = reduce(uh60a_lin[0])
    with pytest.raises(AnalysisError, match="command must be"):
        design_lqr(red, command="servo")
    with pytest.raises(AnalysisError, match="reference_crossover"):
        design_lqr(red, command="reference", reference_crossover={"phi": 2.0})
    with pytest.raises(AnalysisError, match="reference_damping"):
        design_lqr(red, command="reference", reference_damping=0.0)
    with pytest.raises(AnalysisError, match="needs tracked states"):
        design_lqr(red, command="reference", integral=())


def test_rotor_measurement_names_a_bad_signal(uh60a_model):
    for bad in ("q9_1c", "qd2_2c", "beta_1c", "q2"):
        with pytest.raises(AnalysisError, match=repr(bad)):
            MeasuredSignals(uh60a_model, ["phi", bad])
