"""Gain scheduling over airspeed (UH-60A): interpolation, frozen-parameter stability,
and the scheduled controller around the nonlinear model."""

import numpy as np
import pytest

from helidyn import FlightCondition, design_lqr, linearize, reduce, state_at, trim
from helidyn.analysis.design import evaluate
from helidyn.analysis.scheduling import (SPEED_BANDWIDTH, ScheduledDesign, SpeedProfile, frozen_check,
                                         schedule_designs, simulate_schedule)
from helidyn.errors import AnalysisError, AnalysisTypeError
from helidyn.units import KNOT


@pytest.fixture(scope="module")
def schedule(uh60a_model):
    """LQR attitude hold (default rule) at 0, 20 and 40 kt."""
    return schedule_designs(uh60a_model, np.array([0.0, 20.0, 40.0]) * KNOT)


def test_gains_and_trim_are_the_designs_at_the_design_speeds_and_linear_between(schedule):
    for i, V in enumerate(schedule.speeds):
        assert np.array_equal(schedule.gain(V), schedule.designs[i].K)
        y, u = state_at(schedule.trims[i], 0.0)
        x, c = schedule.trim_point(V)
        L = schedule.model.layout
        assert np.array_equal(x, y[[L.index(s) for s in schedule.feedback_states]])
        assert np.array_equal(c, u[[list(L.inputs).index(s) for s in schedule.inputs]])
    mid = 0.5 * (schedule.speeds[0] + schedule.speeds[1])
    assert np.allclose(schedule.gain(mid), 0.5 * (schedule.designs[0].K + schedule.designs[1].K), rtol=1e-12)
    assert np.array_equal(schedule.gain(50.0), schedule.designs[-1].K)  # held beyond the last speed


def test_a_design_speed_checked_frozen_is_that_design_on_the_full_model(schedule, uh60a_model):
    """frozen_check at a design speed closes exactly that design around the full model."""
    V = schedule.speeds[1]
    full = linearize(uh60a_model, trim(uh60a_model, FlightCondition(speed=float(V))), compare=False)
    direct = np.max(np.asarray(evaluate(schedule.designs[1], full).poles()).real)
    assert frozen_check(schedule, [V]).max_real[0] == pytest.approx(direct, abs=1e-10)


def test_interpolated_gains_stabilise_the_full_model_between_the_design_speeds(schedule):
    """Frozen-parameter stability at 10 and 30 kt of the 0/20/40 kt schedule on the full
    61-state model with the manoeuvre's speed loop (ω_V = 0.2 rad/s): measured largest
    real parts −0.0217 and −0.0211 1/s; the open loop is unstable there (+0.23 and
    +0.41 1/s). The attitude-hold loops alone leave the speed mode nearly neutral
    (−0.009 to −0.02 1/s at the design speeds), and interpolation tips it at 10 kt
    (+0.040 1/s), so the check asks for the loop as it is flown."""
    check = frozen_check(schedule, np.array([10.0, 30.0]) * KNOT, speed_bandwidth=SPEED_BANDWIDTH)
    assert check.stable, check.max_real
    assert np.all(check.open_loop_max_real > 0.1)


def test_scheduled_controller_holds_the_nonlinear_trim_at_a_design_speed(schedule):
    """Started in the 20 kt trim with V_ref = 20 kt, the nonlinear closed loop stays
    there for 3 s: airspeed within 0.05 m/s, attitudes within 0.1 deg (measured
    1.2e-5 m/s and 5e-4 deg: the trim is a periodic equilibrium, the controller
    regulates about it)."""
    V = float(schedule.speeds[1])
    res = simulate_schedule(schedule, SpeedProfile(start=V, target=V, acceleration=1.0, hold=1.0))
    assert res.peak_speed_error < 0.05
    for name in ("phi", "theta", "psi"):
        assert np.degrees(res.peak_error(name)) < 0.1, name


@pytest.mark.slow
def test_acceleration_lags_the_reference_as_a_first_order_speed_loop(schedule):
    """Hover to 40 kt at 1 m/s², nonlinear model (31 s simulated, about 10 s here: an
    end-to-end run, opt-in), schedule at 0, 20, 40 kt. With
    du/dt ≈ −g θ the speed loop θ_cmd = (ω_V/g)(u − u*) is first order, so after a
    ramp of T seconds the speed lags by (a/ω_V)(1 − e^(−ω_V T)) = 4.92 m/s (T = 20.6 s;
    measured 4.88); 5 s into the hold a first-order lag would be down to e^(−1) of it,
    1.8 m/s (measured 0.95: the pitch integrator adds to the loop); the roll attitude
    stays within 2 deg of its trim schedule (measured 0.40)."""
    profile = SpeedProfile(start=0.0, target=40.0 * KNOT, acceleration=1.0, hold=5.0, return_leg=False)
    res = simulate_schedule(schedule, profile)
    w = SPEED_BANDWIDTH
    predicted = profile.acceleration / w * (1.0 - np.exp(-w * profile.ramp))
    at_ramp_end = np.interp(profile.hold + profile.ramp, res.t, res.reference - res.airspeed)
    assert at_ramp_end == pytest.approx(predicted, rel=0.15)
    assert res.final_speed_error < 0.5 * predicted
    assert np.degrees(res.peak_error("phi")) < 2.0


def test_bad_arguments(uh60a_model, schedule):
    with pytest.raises(AnalysisError, match="speeds must be at least two"):
        schedule_designs(uh60a_model, [10.0, 5.0])
    with pytest.raises(AnalysisError, match="speeds must be at least two"):
        schedule_designs(uh60a_model, [10.0])
    with pytest.raises(AnalysisTypeError, match="model must be a helidyn Model"):
        schedule_designs("uh60a", [0.0, 10.0])
    with pytest.raises(AnalysisTypeError, match="design must be a callable"):
        schedule_designs(uh60a_model, [0.0, 10.0], design=3)
    with pytest.raises(AnalysisError, match="neither an LQR Design"):
        schedule_designs(uh60a_model, [0.0, 10.0], design=lambda red: None)
    integrals = iter([("phi", "theta"), ("phi",)])  # the second speed's design tracks less
    with pytest.raises(AnalysisError, match="other states"):
        schedule_designs(uh60a_model, [0.0, 10.0], design=lambda red: design_lqr(red, integral=next(integrals)))
    with pytest.raises(AnalysisError, match="acceleration"):
        SpeedProfile(start=0.0, target=10.0, acceleration=0.0)
    with pytest.raises(AnalysisError, match="target"):
        SpeedProfile(start=0.0, target=float("nan"), acceleration=1.0)
    with pytest.raises(AnalysisError, match="must be one of the design speeds"):
        simulate_schedule(schedule, SpeedProfile(start=3.0, target=5.0, acceleration=1.0))
    with pytest.raises(AnalysisError, match="speed_bandwidth"):
        simulate_schedule(schedule, SpeedProfile(start=0.0, target=5.0, acceleration=1.0), speed_bandwidth=-1.0)
    with pytest.raises(AnalysisTypeError, match="scheduled must be a ScheduledDesign"):
        frozen_check(reduce, [5.0])
    with pytest.raises(AnalysisError, match="fixed_speed"):
        frozen_check(schedule, [5.0], fixed_speed=-2.0)
    assert isinstance(schedule, ScheduledDesign)


@pytest.fixture(scope="module")
def loop_shaping_schedule(uh60a_model):
    """The model-following loop-shaping design at 0, 20 and 40 kt, its feedforward
    without the speed state (the trim schedule takes the speed change)."""
    from helidyn.analysis.loop_shaping import SCHEDULED_FEEDFORWARD_STATES, design_loop_shaping

    return schedule_designs(uh60a_model, np.array([0.0, 20.0, 40.0]) * KNOT, keep="rigid_body",
                            design=lambda red: design_loop_shaping(red, model_following=True,
                                                                   feedforward_states=SCHEDULED_FEEDFORWARD_STATES))


def test_scheduled_loop_shaping_controller_is_each_design_at_its_speed_and_linear_between(loop_shaping_schedule):
    """The controllers' matrices interpolate entry by entry; at a design speed the
    interpolated controller is that design's, state for state."""
    sched = loop_shaping_schedule
    for i, V in enumerate(sched.speeds):
        c = sched.design_at(V, sched.designs[i].plant).controller
        for x in "ABCD":
            assert np.array_equal(np.asarray(getattr(c, x)), np.asarray(getattr(sched.designs[i].controller, x)))
    mid = 0.5 * (sched.speeds[1] + sched.speeds[2])
    A = sched.controller_matrices(mid)[0]
    assert np.allclose(A, 0.5 * (np.asarray(sched.designs[1].controller.A) + np.asarray(sched.designs[2].controller.A)))


def test_scheduled_loop_shaping_is_stable_frozen_between_the_design_speeds(loop_shaping_schedule):
    """Frozen-parameter stability at 10 and 30 kt on the full 61-state model with the
    manoeuvre's speed loop (measured −0.0133 and −0.0211 1/s). With u carried in the
    feedforward (the fixed-speed rule, `FEEDFORWARD_STATES`) the hover and 20 kt
    designs carry different states and the interpolated feedforward has a root at
    +0.0009 1/s at 10 kt."""
    assert all(d.weights["feedforward_states"] == ("w", "v", "r") for d in loop_shaping_schedule.designs)
    check = frozen_check(loop_shaping_schedule, np.array([10.0, 30.0]) * KNOT, speed_bandwidth=SPEED_BANDWIDTH)
    assert check.stable, check.max_real


def test_scheduled_loop_shaping_holds_the_nonlinear_trim_at_a_design_speed(loop_shaping_schedule):
    """As the LQR schedule: 3 s at 20 kt on the nonlinear model, airspeed within
    0.05 m/s and attitudes within 0.1 deg of the trim."""
    V = float(loop_shaping_schedule.speeds[1])
    res = simulate_schedule(loop_shaping_schedule, SpeedProfile(start=V, target=V, acceleration=1.0, hold=1.0))
    assert res.peak_speed_error < 0.05
    for name in ("phi", "theta"):
        assert np.degrees(res.peak_error(name)) < 0.1, name


@pytest.fixture(scope="module")
def rotor_state_schedule(uh60a_model):
    """The rotor-state-feedback LQR (`design_rotor_state_feedback`) at 0, 20 and 40 kt."""
    from helidyn.analysis.rotor_state_feedback import design_rotor_state_feedback

    return schedule_designs(uh60a_model, np.array([0.0, 20.0, 40.0]) * KNOT, keep="rigid_body_with_rotor",
                            design=design_rotor_state_feedback)


def test_scheduled_rotor_state_feedback_interpolates_its_controllers_and_the_periodic_trim(rotor_state_schedule):
    """The reference-form LQR is scheduled by its controller's matrices (the reference
    model's states mean the same at every speed); the rotor coordinates' trim is each
    trim's periodic state, exact at ψ = 0 against the multiblade transform."""
    from helidyn.analysis.rotor_measurement import RotorMeasurement, trim_at

    sched = rotor_state_schedule
    assert sched.rotor_states == ("q2_0", "q2_1c", "q2_1s", "qd2_0", "qd2_1c", "qd2_1s")
    assert sched.trim_series.shape[:1] == (3,)
    measurement = RotorMeasurement(sched.model, sched.rotor_states)
    for i, V in enumerate(sched.speeds):
        c = sched.design_at(V, sched.designs[i].plant).controller
        assert np.array_equal(np.asarray(c.D), np.asarray(sched.designs[i].controller.D))
        y0 = state_at(sched.trims[i], 0.0)[0]
        np.testing.assert_allclose(trim_at(sched.trim_series[i], 0.0), y0, atol=1e-12 * np.abs(y0).max())
        j = [sched.feedback_states.index(s) for s in sched.rotor_states]
        np.testing.assert_allclose(sched.trim_states[i, j], measurement.coordinates(y0, 0.0), rtol=1e-12)


def test_scheduled_rotor_state_feedback_is_stable_frozen_and_holds_the_nonlinear_trim(rotor_state_schedule):
    """Frozen-parameter stability at 10 and 30 kt with the speed loop; 1 s at 20 kt on
    the nonlinear model, the blades' coordinates fed back about the periodic trim:
    airspeed within 0.05 m/s, attitudes within 0.1 deg (measured 1.5e-5 m/s and 3e-4
    deg; a trim taken at one azimuth only would feed its N/rev flapping back as an
    error)."""
    sched = rotor_state_schedule
    check = frozen_check(sched, np.array([10.0, 30.0]) * KNOT, speed_bandwidth=SPEED_BANDWIDTH)
    assert check.stable, check.max_real
    V = float(sched.speeds[1])
    res = simulate_schedule(sched, SpeedProfile(start=V, target=V, acceleration=1.0, hold=1.0))
    assert res.names == ("u", "w", "q", "theta", "v", "p", "phi", "r")
    assert res.peak_speed_error < 0.05
    for name in ("phi", "theta"):
        assert np.degrees(res.peak_error(name)) < 0.1, name
