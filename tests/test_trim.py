"""Trim by harmonic balance: convergence, consistency with simulation, conditions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from helidyn import FlightCondition, Model, TrimError, simulate, state_at, trim
from helidyn.units import FPM, KNOT


@pytest.fixture(scope="module")
def uh60(uh60a_model):
    """`Model(load_aircraft("uh60a"))`, shared with the other test files."""
    return uh60a_model


@pytest.fixture(scope="module")
def cruise(uh60a_trims):
    """`trim(uh60, FlightCondition(speed=80 * KNOT))`, shared with the other test files."""
    return uh60a_trims[80]


def test_converges_with_named_results(cruise):
    assert cruise.residual_norm < 1e-8
    assert set(cruise.controls) == {"theta_0", "theta_1c", "theta_1s", "theta_t"}
    assert set(cruise.attitudes) == {"alpha_f", "beta_f", "phi_f", "theta_f"}
    assert cruise.power > 0 and cruise.residual_groups["blade_modes"] < 1e-8
    assert cruise.names[:9] == ("theta_0", "theta_1c", "theta_1s", "theta_t", "alpha_f", "beta_f", "phi_f", "theta_f", "lambda_t")


def test_state_is_periodic_in_reference_azimuth(cruise):
    y0, u0 = state_at(cruise, 0.3)
    y1, u1 = state_at(cruise, 0.3 + 2 * math.pi)
    np.testing.assert_allclose(y1, y0, atol=1e-12)
    np.testing.assert_array_equal(u1, u0)
    assert u0[4:].tolist() == [0.0, 0.0, 0.0]  # control rates zero (3.67)


def test_simulation_from_trim_stays_in_trim(uh60, cruise):
    """5 revolutions from state_at(trim, 0): within 0.1 kt, 0.1 deg and 0.1 deg/s.
    Fixed-step RK4 at 144 steps a revolution: its largest excursions agree with an
    adaptive run at rtol 1e-9 to 5e-4 deg/s (of 0.05 deg/s, the largest), in a
    thirtieth of the time."""
    y0, u0 = state_at(cruise, 0.0)
    res = simulate(uh60, y0, u0, 5 * 2 * math.pi / uh60.omega, method="rk4", steps_per_rev=144)
    L = uh60.layout
    speed = np.linalg.norm(res.y[:, 0:3], axis=1)
    assert np.max(np.abs(speed - np.linalg.norm(y0[0:3]))) < 0.1 * KNOT
    for name in ("phi", "theta"):
        assert np.max(np.abs(res.state(name) - y0[L.index(name)])) < math.radians(0.1)
    for name in ("p", "q", "r"):
        assert np.max(np.abs(res.state(name) - y0[L.index(name)])) < math.radians(0.1)


def test_uh60a_trends_hover_to_cruise(uh60, uh60a_trims):
    """Power bucket, collective minimum at mid speed and nose-down attitude with speed
    (the trends of UH-60A flight test and GenHel): power at 80 kt below hover and below
    140 kt; collective lowest between 40 and 120 kt; pitch attitude at 140 kt below that
    at 80 kt, below hover. (The attitude is not monotonic: it rises again near 80 kt,
    where the stabilator schedule has run down from its 42 deg hover incidence.)"""
    results = {0: uh60a_trims[0]}  # trim(uh60, FlightCondition(speed=0.0)), no initial guess
    prev = results[0]
    for kt in (40, 80, 120, 140):
        prev = trim(uh60, FlightCondition(speed=kt * KNOT), initial=prev)
        results[kt] = prev
    power = {kt: r.power for kt, r in results.items()}
    assert power[80] < power[0] and power[80] < power[140]
    pitch = {kt: r.attitudes["theta_f"] for kt, r in results.items()}
    assert pitch[140] < pitch[80] < pitch[0]
    collective = {kt: r.controls["theta_0"] for kt, r in results.items()}
    assert min(collective, key=collective.get) in (40, 80, 120)
    assert 14 < math.degrees(results[0].controls["theta_0"]) < 19


def test_turn_and_climb(uh60, cruise):
    turn = trim(uh60, FlightCondition.coordinated_turn(speed=80 * KNOT, bank=math.radians(30)), initial=cruise)
    assert math.degrees(turn.attitudes["phi_f"]) == pytest.approx(30, abs=3)
    y, _ = state_at(turn, 0.0)
    assert y[uh60.layout.index("r")] > 0  # right turn
    climb = trim(uh60, FlightCondition(speed=60 * KNOT, climb_angle=math.asin(1000 * FPM / (60 * KNOT))), initial=cruise)
    level = trim(uh60, FlightCondition(speed=60 * KNOT), initial=cruise)
    assert climb.power > level.power  # climbing costs power
    # the climb power increment is near W·V_climb (momentum theory: a bit less)
    dp = climb.power - level.power
    wv = uh60.aircraft.mass.weight * 1000 * FPM
    assert 0.5 * wv < dp < 1.2 * wv


def test_bad_requests(uh60):
    with pytest.raises(ValueError, match="altitude"):
        trim(uh60, FlightCondition(speed=10.0, altitude=1000.0))
    with pytest.raises(ValueError, match="speed"):
        FlightCondition(speed=-1.0)
    with pytest.raises(TrimError):
        trim(uh60, FlightCondition(speed=120 * KNOT, climb_angle=math.radians(60)))


# Padfield, Helicopter Flight Dynamics (1996), Fig. 4.10(c) and 4.6(a): Bo105 flight
# test, collective θ0 and pitch attitude Θ [deg] against airspeed [kt], as digitised
# in Musero45/TFG (heroesData/validationData/Bo105/theta0Bo105FlightTest.m,
# ThetaBo105FlightTest.m), read here at the nearest digitised speeds.
BO105_FLIGHT_TEST = {  # kt: (theta_0, pitch attitude)
    0: (14.26, 2.71),
    20: (13.06, 2.58),
    50: (12.09, 0.12),
    81: (13.06, -2.27),
}


def test_bo105_against_padfield_flight_test(bo105_model):
    """Collective within 1 deg and pitch attitude within 2.5 deg of the flight test from
    hover to 81 kt (the Helisim-level data of the file: rigid centre-spring blades,
    no tip loss, Padfield's fuselage and tail polynomials)."""
    model = bo105_model
    prev = None
    for kt, (theta0, pitch) in BO105_FLIGHT_TEST.items():
        prev = trim(model, FlightCondition(speed=kt * KNOT), initial=prev)
        assert math.degrees(prev.controls["theta_0"]) == pytest.approx(theta0, abs=1.0), kt
        assert math.degrees(prev.attitudes["theta_f"]) == pytest.approx(pitch, abs=2.5), kt


def test_dissimilar_blade_trim(uh60a_aircraft, uh60a_trims):
    """Per-blade pitch-link offsets (UH-60A, hover):

    - the per-blade harmonic balance with blades that differ by 1e-12 rad reproduces
      the symmetric (blade-1) solution to 1e-9 of the largest coefficient;
    - the same offset on every blade is a collective change: θ0 falls by exactly the
      offset (1e-12 deg) and nothing else moves;
    - blade 1 alone 0.5 deg up: it cones more than the other three by 0.61 deg
      (measured), against the rigid-blade estimate (γ/8)Δθ/ν² = 0.51 deg (Lock
      number 8.72, ν = 1.036/rev) — within 30%: the estimate ignores the blade's
      elasticity and its own share of the inflow change."""
    ac = uh60a_aircraft
    cond = FlightCondition(speed=0.0)
    base = uh60a_trims[0]  # trim(Model(ac), cond)
    nm, nc = base.model.layout.n_modes, 1 + 2 * base.harmonics
    nfix = base.x.size - nm * nc
    near = trim(Model(ac, blade_pitch_offsets=[1e-12, 0, 0, 0]), cond)
    assert near.model.dissimilar and near.x.size == nfix + 4 * nm * nc
    per_blade = near.x[nfix:].reshape(4, nm, nc)
    assert np.max(np.abs(per_blade - base.x[nfix:].reshape(1, nm, nc))) < 1e-9 * np.max(np.abs(base.x[nfix:]))
    d = math.radians(0.5)
    same = trim(Model(ac, blade_pitch_offsets=[d] * 4), cond)
    assert not same.model.dissimilar
    assert math.degrees(same["theta_0"] - base["theta_0"]) == pytest.approx(-0.5, abs=1e-12)
    one = trim(Model(ac, blade_pitch_offsets=[d, 0, 0, 0]), cond)
    x = one.x[nfix:].reshape(4, nm, nc)
    cone = x[:, :, 0] @ one.model.rotor.tip_flap  # tip flap / R of each blade
    excess = cone[0] - cone[1:].mean()
    gamma, nu = ac.lock_number(one.model.density), one.model.rotor.modes.per_rev[1]
    assert excess == pytest.approx(gamma / 8 / nu**2 * d, rel=0.3)
    # the three others cone alike (measured within 1.2%: the rotation breaks the 2/4 symmetry)
    assert one["q2_b2_0"] == pytest.approx(one["q2_b4_0"], rel=0.03)


def test_dissimilar_blade_offsets_are_checked(uh60a_aircraft):
    with pytest.raises(ValueError, match="blade_pitch_offsets"):
        Model(uh60a_aircraft, blade_pitch_offsets=[0.1, 0.0])


def test_zero_bank_trims_the_sideslip(uh60a_model):
    """`FlightCondition(bank=0)`: φ held at zero, β found; the rest of the balance holds."""
    from helidyn import FlightCondition, trim
    from helidyn.units import KNOT

    res = trim(uh60a_model, FlightCondition(speed=100 * KNOT, bank=0.0))
    assert abs(res["phi_f"]) < 1e-12 and abs(res["beta_f"]) > 1e-3 and res.residual_norm < 1e-8


def test_bank_and_sideslip_are_exclusive():
    from helidyn import FlightCondition

    with pytest.raises(ValueError, match="not both"):
        FlightCondition(speed=50.0, sideslip=0.1, bank=0.0)
    with pytest.raises(ValueError, match="forward speed"):
        FlightCondition(speed=0.0, bank=0.0)


def test_power_as_booked(uh60a_trims):
    """Main-rotor, tail-rotor and total shaft power; the UH-60A books GenHel's (no)
    losses, so the total is the sum, against two T700-GE-700s."""
    for res in uh60a_trims.values() if isinstance(uh60a_trims, dict) else uh60a_trims:
        assert res.main_rotor_power == res.power > 0.0 and res.tail_rotor_power > 0.0
        assert res.total_power == pytest.approx(res.power + res.tail_rotor_power, rel=1e-12)
        assert res.power_available == pytest.approx(2 * 1560 * 745.69987, rel=1e-6) and not res.over_power


def test_power_beyond_available_is_flagged(uh60a_aircraft):
    import dataclasses
    import warnings

    from helidyn import FlightCondition, Model, PowerWarning, trim

    plant = dataclasses.replace(uh60a_aircraft.powerplant, max_power=3.0e5, transmission_efficiency=0.9,
                                accessory_power=1.0e4)
    model = Model(dataclasses.replace(uh60a_aircraft, powerplant=plant), n_modes=2)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = trim(model, FlightCondition(speed=40.0), harmonics=2)
    assert res.over_power and any(issubclass(w.category, PowerWarning) for w in caught)
    assert res.total_power == pytest.approx((res.power + res.tail_rotor_power) / 0.9 + 1.0e4, rel=1e-12)


def test_trim_beyond_a_control_range(uh60a_aircraft, uh60a_trims):
    """A collective range that ends 1 deg below the 80 kt trim's θ0: an error naming
    the control, its value and the range by default, a ControlLimitWarning with
    check_limits="warn", nothing with "ignore"."""
    import dataclasses

    from helidyn.aircraft.schema import ControlRange
    from helidyn.errors import ControlLimitWarning

    c = uh60a_aircraft.controls
    start = uh60a_trims[80]
    top = start.controls["theta_0"] - math.radians(1.0)
    narrow = dataclasses.replace(uh60a_aircraft, controls=dataclasses.replace(
        c, collective=ControlRange(min=c.collective.min, max=top)))
    model = Model(narrow)
    cond = FlightCondition(speed=80 * KNOT)
    want = f"theta_0 = {math.degrees(start.controls['theta_0']):.2f} deg is outside its range"
    with pytest.raises(TrimError, match=want):
        trim(model, cond, initial=start)
    with pytest.warns(ControlLimitWarning, match="theta_0"):
        tr = trim(model, cond, initial=start, check_limits="warn")
    assert tr.controls["theta_0"] == pytest.approx(start.controls["theta_0"], abs=1e-8)
    trim(model, cond, initial=start, check_limits="ignore")
    with pytest.raises(ValueError, match="check_limits"):
        trim(model, cond, initial=start, check_limits="no")
