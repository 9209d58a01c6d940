"""GenHel's forms of the UH-60A's pieces (`helidyn.analysis.genhel`): the stabilator
schedule against Howlett's formula and Ballin's Fig. B1, GenHel's dynamic twist, and the
aircraft variants. No trims here (see studies/uh60a_validation.py)."""

import math

import numpy as np
import pytest

from helidyn import load_aircraft
from helidyn.analysis.genhel import (PBA_THETA1S_PER_Q, dynamic_twist, genhel_collective_deg, stabilator_schedule_deg,
                                     with_genhel_root_cutout, with_genhel_tip_loss, with_genhel_twist_lookup,
                                     with_r0_airfoil)
from helidyn.physics.empennage import stabilator_incidence
from helidyn.units import FOOT, KNOT
from helidyn.validation import uh60a_genhel


def test_file_schedule_is_howletts_formula():
    """The shipped table (bilinear in EAS and θ0) is GenHel's formula exactly, inputs
    in GenHel's units: EAS [kt], collective stick [%] through GenHel's mixer, q [deg/s]
    — to 1e-6 deg away from the table's corners. At a corner (the 80 kt EAS knee, the
    lowest-collective edge at 0 % stick) the model rounds the table over ±1 % of the
    neighbouring interval so that its derivatives are defined (`scalar.interp_c1`):
    measured 0.07–0.12 deg at 80 kt, up to 0.02 deg at 0 % stick."""
    stab = load_aircraft("uh60a").empennage[0]
    rho = 1.225 * 0.86
    ran = 0
    for veq in (0.0, 20.0, 35.0, 62.0, 80.0, 93.0, 120.0, 160.0):
        for stick in (0.0, 25.0, 48.0, 55.0, 69.0, 85.0, 100.0):
            for q in (0.0, 4.0):
                theta0 = math.radians(float(genhel_collective_deg(stick)))
                ours = stabilator_incidence(stab, veq * KNOT / math.sqrt(rho / 1.225), theta0, math.radians(q), rho)
                corner = veq == 80.0 or stick == 0.0
                assert math.degrees(float(ours)) == pytest.approx(float(stabilator_schedule_deg(veq, stick, q)),
                                                                  abs=0.13 if corner else 1e-6)
                ran += 1
    assert ran == 112


def test_schedule_on_genhels_collective_reproduces_fig_b1():
    """Ballin's GenHel stabilator (Fig. B1 h) from the schedule on GenHel's own trimmed
    collective stick (panel c), EAS at density altitude 5250 ft: within 0.4 deg where
    the schedule is smooth (95-130 kt; the readings are good to about 0.1 deg and 0.5 %
    stick), within 1.6 deg where it is steep (0.7 deg/kt, 40-80 kt EAS) or turns (the
    80 kt knee: Fig. B1's curves round it); with the true airspeed instead of the EAS it
    is 0.6-1.0 deg low at 95-130 kt."""
    ref = uh60a_genhel().ballin
    sig = math.sqrt((1.0 - 6.8756e-6 * 5250.0) ** 4.2559)
    vs, stick = ref["collective_stick"]
    vi, inc = ref["stabilator_incidence"]
    checked = 0
    for kt in range(40, 151, 5):
        c = float(np.interp(kt, vs, stick))
        ours = float(stabilator_schedule_deg(kt * sig, c))
        theirs = float(np.interp(kt, vi, inc))
        assert ours == pytest.approx(theirs, abs=0.4 if 95 <= kt <= 130 else 1.6), kt
        if 95 <= kt <= 130:
            assert float(stabilator_schedule_deg(kt, c)) < theirs - 0.6
        checked += 1
    assert checked == 23


def test_dynamic_twist_shape_and_gain():
    blade = load_aircraft("uh60a").main_rotor.blade
    dt = dynamic_twist(blade, 100.0, 4000.0)
    e, radius = blade.root.radius, blade.radius
    tip = -0.0003 * 4000.0 * (0.28 + 0.72 * math.sin(0.5 * math.pi * (radius - e) / radius))
    assert math.degrees(dt[-1]) == pytest.approx(tip)
    assert math.degrees(dynamic_twist(blade, 140.0, 4000.0)[-1]) == pytest.approx(tip / 0.0003 * 4.76e-4)
    assert np.all(np.diff(dt) < 0.0)  # more nose-down twist outboard


def test_genhel_variants_of_the_blade():
    ac = load_aircraft("uh60a")
    r0 = with_r0_airfoil(ac).main_rotor.blade
    assert [s.airfoil for s in r0.sections] == ["sc1095"] and r0.sections[0].r_end == r0.radius
    assert with_genhel_tip_loss(ac).main_rotor.blade.tip_loss == 0.97
    lo = with_genhel_tip_loss(ac, lift_only=True)
    tip = lo.main_rotor.blade.sections[-1]
    assert lo.main_rotor.blade.tip_loss == 1.0 and tip.r_start == pytest.approx(0.97 * lo.main_rotor.blade.radius)
    foil = lo.airfoils[tip.airfoil]
    assert not foil.lift.any() and not foil.full_range.lift.any()
    np.testing.assert_array_equal(foil.drag, ac.airfoils["sc1095"].drag)
    cut = with_genhel_root_cutout(ac).main_rotor.blade
    assert cut.aero_root == pytest.approx(5.08 * FOOT) and cut.sections[0].r_start == cut.aero_root
    assert PBA_THETA1S_PER_Q == pytest.approx(-0.0371438, rel=1e-5)  # nose-down cyclic for a nose-up rate


def test_genhel_twist_lookup_reads_the_table_from_the_hinge():
    """GenHel reads its twist table T (against r/R) at (r − e)/R: at the stations
    e + x_i R the shifted blade carries T's own values, between them T interpolated at
    (r − e)/R, and at the tip T(1 − e/R) (−13.1° at 0.95 R to −10.9° at the tip)."""
    ac = load_aircraft("uh60a")
    b, g = ac.main_rotor.blade, with_genhel_twist_lookup(ac).main_rotor.blade
    e, radius = b.root.radius, b.radius
    table_r, table = np.asarray(b.twist.r), np.asarray(b.twist.value)
    r = np.linspace(e, radius, 57)
    np.testing.assert_allclose(g.twist(r), np.interp(r - e, table_r, table), atol=1e-12)
    assert math.degrees(g.twist(np.array([radius]))[0]) == pytest.approx(
        math.degrees(np.interp(radius - e, table_r, table)))
    outboard = (r > 0.4 * radius) & (r < 0.9 * radius)
    shift = np.degrees(g.twist(r[outboard]) - b.twist(r[outboard]))
    # GenHel's blade is the more nose-up everywhere there, by the table's local slope × e/R
    assert np.all(shift > 0.3) and 0.6 < shift.mean() < 1.0


@pytest.mark.slow
def test_genhel_interference_retrim_at_100kt():
    """Regression (two blade modes; the full model's values are in the study): GenHel's
    interference pitches the trim nose down by about 0.5-0.7 deg at 100 kt at Ballin's
    loading, mostly through the rotor wash on the fuselage, and leaves the sideslip and
    the power within 0.2 deg and 3 %."""
    from helidyn.analysis.genhel import genhel_terms

    t = genhel_terms(100.0, ("fuselage rotor wash", "all four interference pieces"), n_modes=2)
    d, f = t["all four interference pieces"], t["fuselage rotor wash"]
    assert -0.9 < d["pitch"] < -0.4 and -0.7 < f["pitch"] < -0.3
    assert abs(d["sideslip"]) < 0.2 and abs(d["power"]) < 0.03 * t["_base"]["power"]


@pytest.mark.slow
def test_with_jgenhels_forms_the_trim_closes_on_jgenhels_own():
    """With J-GenHel's forms of the pieces helidyn does differently (GenHel's
    interference, R0 map, twist read from the hinge, dynamic twist, two blade modes,
    tail rotor on the left), helidyn's 80 kt trim lands on J-GenHel's own
    (resp_GenHel.jld): measured pitch +0.20°, sideslip +0.58°, coning −0.05°,
    β1c −0.46°, β1s −0.15°, λ0 −0.2 %, from +1.03°, +1.08°, −0.42°, +0.45°, −0.50°,
    −3 % with helidyn's own forms. What is left is in what the switches do not cover
    (among them J-GenHel's ten equal-area blade segments against the Gauss elements,
    and its lag spring's 7° preload). Asked: pitch and coning within
    0.3°, sideslip and β1c within 0.8°, β1s within 0.3°, λ0 within 2 %."""
    from helidyn.analysis.genhel import jgenhel_comparison

    c = jgenhel_comparison(jgenhel_forms=True)
    d = {k: a - b for k, (a, b) in c.items()}
    assert abs(d["pitch_attitude_deg"]) < 0.3 and abs(d["coning_deg"]) < 0.3
    assert abs(d["sideslip_deg"]) < 0.8 and abs(d["beta_1c_deg"]) < 0.8 and abs(d["beta_1s_deg"]) < 0.3
    assert c["lambda_0"][0] == pytest.approx(c["lambda_0"][1], rel=0.02)


@pytest.mark.slow
def test_xu_at_20_kt_is_set_by_the_rotor_wash_on_the_airframe():
    """Which physics sets Xu at 20 kt (Hilbert, NASA TM-85890: −0.0104 1/s): switching
    the interference model (helidyn's wake cylinder → GenHel's empirical rotor wash on
    fuselage, stabilator, fin and tail rotor) moves it several times more than switching
    the inflow (Pitt–Peters → uniform), and the two interference models bracket
    Hilbert's value (measured −0.0065 and −0.0164 1/s, uniform inflow −0.0061: the
    low-speed Xu is the wake sweeping off the airframe, not the rotor's inflow)."""
    from helidyn.analysis.genhel import hilbert_derivatives, hilbert_model

    hilbert = uh60a_genhel().hilbert_derivatives
    ref = hilbert["Xu"][list(hilbert["equivalent_airspeed_kt"]).index(20.0)]
    own, genhel, uniform = (float(hilbert_derivatives(hilbert_model(**kw), (20.0,))["Xu"][0])
                            for kw in ({}, {"interference": "genhel"}, {"inflow": "uniform"}))
    assert abs(genhel - own) > 3.0 * abs(uniform - own)
    assert min(own, genhel) < ref < max(own, genhel)
