"""A gain-scheduled attitude-hold controller for the UH-60A, hover to 160 kt.

LQR attitude command / attitude hold (`design_lqr`, Bryson's rule at every speed, on
the 9-state residualised model with the heading) every 20 kt from hover to 160 kt,
gains and trim interpolated on airspeed (`helidyn.analysis.scheduling`), and beside it
the model-following H∞ loop-shaping design (`design_loop_shaping(...,
model_following=True)` on the 8-state model, its feedforward without the speed state,
`SCHEDULED_FEEDFORWARD_STATES`) scheduled on the same grid, its controller's matrices
interpolated, and the LQR with rotor-state feedback (`design_rotor_state_feedback`: the
first flap mode's coning and tilt measured, on the 14-state model) scheduled the same
way, its rotor coordinates measured about the trim at each azimuth. Two checks:

- frozen-parameter stability every 10 kt on the full 61-state linear model, with the
  speed loop the manoeuvre flies (θ_cmd = (0.2 rad/s / g) δu): the scheduled gains,
  the hover and the 80 kt gains held at every speed; and the scheduled gains with the
  attitude-hold loops alone;
- the nonlinear model flown from hover to 100 kt and back (±1 m/s²), scheduled against
  the hover gains held.

Writes `reports/gain_schedule_uh60a.pdf` and prints the tables.

    python studies/gain_schedule_uh60a.py [--smoke] [--out DIR]

``--smoke``: designs at 0, 20, 40 kt, checks at 10 and 30 kt, a manoeuvre to 40 kt.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np

from helidyn import Model, load_aircraft
from helidyn.analysis.loop_shaping import SCHEDULED_FEEDFORWARD_STATES, design_loop_shaping
from helidyn.analysis.rotor_state_feedback import design_rotor_state_feedback
from helidyn.analysis.scheduling import (SPEED_BANDWIDTH, SpeedProfile, frozen_check, schedule_designs,
                                         simulate_schedule)
from helidyn.report.pdf import A4, text_page, write_pdf
from helidyn.units import KNOT

#: Gains shown against speed: (control, fed-back state or integral).
GAIN_ENTRIES = (("theta_1s", "u"), ("theta_1s", "q"), ("theta_1s", "theta"), ("theta_1s", "int_theta"),
                ("theta_1c", "p"), ("theta_1c", "phi"), ("theta_1c", "int_phi"), ("theta_0", "w"),
                ("theta_t", "r"), ("theta_t", "psi"))


def run(smoke: bool) -> dict:
    """Schedules, frozen checks and manoeuvres (dict of results)."""
    model = Model(load_aircraft("uh60a"))
    design_kt = [0, 20, 40] if smoke else list(range(0, 161, 20))
    check_kt = np.array([10.0, 30.0]) if smoke else np.arange(0.0, 161.0, 10.0)
    held_kt = design_kt[-1] if smoke else 80
    sched = schedule_designs(model, np.array(design_kt, float) * KNOT, progress=True)
    sched_mf = schedule_designs(model, np.array(design_kt, float) * KNOT, keep="rigid_body", progress=True,
                                design=lambda red: design_loop_shaping(
                                    red, model_following=True, feedforward_states=SCHEDULED_FEEDFORWARD_STATES))
    sched_rsf = schedule_designs(model, np.array(design_kt, float) * KNOT, keep="rigid_body_with_rotor",
                                 progress=True, design=design_rotor_state_feedback)
    w = SPEED_BANDWIDTH
    checks = {f"scheduled ({_grid_label(design_kt)}), with the speed loop": frozen_check(
                  sched, check_kt * KNOT, speed_bandwidth=w),
              "scheduled, attitude hold alone": frozen_check(sched, check_kt * KNOT),
              "hover gains held, with the speed loop": frozen_check(sched, check_kt * KNOT, fixed_speed=0.0,
                                                                     speed_bandwidth=w),
              f"{held_kt} kt gains held, with the speed loop": frozen_check(
                  sched, check_kt * KNOT, fixed_speed=held_kt * KNOT, speed_bandwidth=w),
              "loop shaping MF scheduled, with the speed loop": frozen_check(sched_mf, check_kt * KNOT,
                                                                              speed_bandwidth=w),
              "LQR rotor-state scheduled, with the speed loop": frozen_check(sched_rsf, check_kt * KNOT,
                                                                              speed_bandwidth=w)}
    target = (40.0 if smoke else 100.0) * KNOT
    profile = SpeedProfile(start=0.0, target=target, acceleration=2.0 if smoke else 1.0, hold=2.0 if smoke else 10.0)
    flights = {"scheduled": simulate_schedule(sched, profile),
               "hover gains held": simulate_schedule(sched, profile, fixed_speed=0.0),
               "loop shaping MF": simulate_schedule(sched_mf, profile),
               "LQR rotor-state": simulate_schedule(sched_rsf, profile)}
    return {"schedule": sched, "check_kt": check_kt, "checks": checks, "profile": profile, "flights": flights}


def _grid_label(kts) -> str:
    """'0, 10, 20, 40 … 160 kt' for a design grid."""
    shown = [f"{k:g}" for k in kts]
    return (", ".join(shown) if len(shown) <= 5 else ", ".join(shown[:4]) + " … " + shown[-1]) + " kt"


def tables(res: dict) -> list[str]:
    lines = ["Frozen-parameter check on the full 61-state model: largest real part of the closed-loop",
             "eigenvalues [1/s] (negative: stable), gains K(V) interpolated linearly in V", ""]
    names = list(res["checks"])
    lines += [f"  ({chr(65 + i)}) {n}" for i, n in enumerate(names)] + [""]
    lines.append("  kt  " + "".join(f"{'(' + chr(65 + i) + ')':>10}" for i in range(len(names))) + f"{'open loop':>11}")
    first = res["checks"][names[0]]
    for i, kt in enumerate(res["check_kt"]):
        cells = "".join(f"{res['checks'][n].max_real[i]:+10.4f}" for n in names)
        lines.append(f"{kt:4.0f}  {cells}{first.open_loop_max_real[i]:+11.3f}")
    lines += ["", "Unstable at:"]
    for i, (n, c) in enumerate(res["checks"].items()):
        bad = [f"{kt:g}" for kt, m in zip(res["check_kt"], c.max_real) if m >= 0]
        lines.append(f"  ({chr(65 + i)}) " + (", ".join(bad) + " kt" if bad else "no speed checked"))
    lines.append("")
    p = res["profile"]
    lines += [f"Nonlinear model, hover to {p.target / KNOT:.0f} kt and back at {p.acceleration:g} m/s^2, "
              f"{p.hold:g} s holds ({p.duration:.0f} s):", "",
              f"{'controller':<20}{'peak |V-Vref|':>15}{'final |V-Vref|':>16}{'peak theta-theta*':>19}"
              f"{'peak |phi-phi*|':>17}{'peak |psi|':>12}",
              f"{'':<20}{'[kt]':>15}{'[kt]':>16}{'[deg]':>19}{'[deg]':>17}{'[deg]':>12}"]
    for name, r in res["flights"].items():
        psi = f"{np.degrees(r.peak_error('psi')):12.2f}" if "psi" in r.names else f"{'-':>12}"
        lines.append(f"{name:<20}{r.peak_speed_error / KNOT:15.2f}{r.final_speed_error / KNOT:16.2f}"
                     f"{np.degrees(r.peak_error('theta')):19.2f}{np.degrees(r.peak_error('phi')):17.2f}{psi}")
    lines += ["", "theta - theta* includes the speed loop's pitch command (0.2 rad/s / g per m/s of speed error).",
              "The loop-shaping schedule (model following, 8-state design model) and the rotor-state one (14 states)",
              "hold no heading: psi is not fed back (a yaw-rate damper only)."]
    return lines


def _stability_page(res: dict):
    import matplotlib.pyplot as plt

    fig, (ax, ax2) = plt.subplots(2, 1, figsize=A4, layout="constrained", height_ratios=(2, 1))
    for (name, c), style in zip(res["checks"].items(), ("-o", "--s", ":^", "-.v", "-D", "-x")):
        ax.plot(res["check_kt"], c.max_real, style, label=name, ms=4)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set(xlabel="airspeed [kt]", ylabel="largest closed-loop real part [1/s]",
           title="Frozen-parameter stability on the full 61-state model")
    ax.grid(True, alpha=0.4)
    ax.legend(fontsize=8)
    first = next(iter(res["checks"].values()))
    ax2.plot(res["check_kt"], first.open_loop_max_real, "k-o", ms=3)
    ax2.set(xlabel="airspeed [kt]", ylabel="[1/s]", title="Open loop: largest real part (bare airframe)")
    ax2.grid(True, alpha=0.4)
    return fig


def _gain_page(res: dict):
    import matplotlib.pyplot as plt

    S = res["schedule"]
    cols = list(S.feedback_states) + [f"int_{s}" for s in S.tracked]
    fig, axes = plt.subplots(5, 2, figsize=A4, layout="constrained", sharex=True)
    for ax, (u, x) in zip(axes.ravel(), GAIN_ENTRIES):
        k = S.gains[:, S.inputs.index(u), cols.index(x)]
        ax.plot(S.speeds / KNOT, k, "-o", ms=3)
        ax.set_title(f"{u} from {x}", fontsize=9)
        ax.grid(True, alpha=0.4)
        ax.tick_params(labelsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("airspeed [kt]")
    fig.suptitle("Scheduled LQR gains K(V) (u = -K [x - x*; z]; rad per state unit)", fontsize=11)
    return fig


def _flight_page(res: dict):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(4, 1, figsize=A4, layout="constrained", sharex=True)
    styles = {"scheduled": "-", "hover gains held": "--", "loop shaping MF": "-.", "LQR rotor-state": ":"}
    first = next(iter(res["flights"].values()))
    axes[0].plot(first.t, first.reference / KNOT, "k:", label="V_ref")
    for name, r in res["flights"].items():
        ls = styles.get(name, "-")
        axes[0].plot(r.t, r.airspeed / KNOT, ls, label=name)
        j = r.names.index("theta")
        axes[1].plot(r.t, np.degrees(r.states[:, j]), ls, label=f"θ, {name}")
        axes[2].plot(r.t, np.degrees(r.states[:, r.names.index("phi")]), ls, label=f"φ, {name}")
        if "psi" in r.names:
            axes[2].plot(r.t, np.degrees(r.states[:, r.names.index("psi")]), ls, lw=0.8, label=f"ψ, {name}")
        for i, u in enumerate(r.inputs):
            axes[3].plot(r.t, np.degrees(r.controls[:, i]), ls, lw=1.0, color=f"C{i}",
                         label=f"{u}" if name == "scheduled" else None)
    axes[1].plot(first.t, np.degrees(first.scheduled_states[:, first.names.index("theta")]), "k:", lw=0.8,
                 label="θ*(V), scheduled trim")
    labels = ("airspeed [kt]", "pitch attitude [deg]", "roll attitude, heading [deg]", "controls [deg]")
    for ax, lab in zip(axes, labels):
        ax.set_ylabel(lab)
        ax.grid(True, alpha=0.4)
        ax.legend(fontsize=7, ncol=2)
    axes[-1].set_xlabel("time [s]")
    p = res["profile"]
    fig.suptitle(f"Nonlinear UH-60A, hover to {p.target / KNOT:.0f} kt and back ({p.acceleration:g} m/s²)\n"
                 "scheduled LQR (solid), the hover LQR gains held (dashed),\nscheduled loop shaping with model "
                 "following (dash-dot), scheduled LQR with rotor-state feedback (dotted)", fontsize=11)
    return fig


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--smoke", action="store_true", help="0-40 kt only")
    p.add_argument("--out", default="reports")
    a = p.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    res = run(a.smoke)
    lines = tables(res)
    print("\n".join(lines))
    write_pdf(os.fspath(out / "gain_schedule_uh60a.pdf"),
              [_stability_page(res), _gain_page(res), _flight_page(res),
               text_page("UH-60A gain schedule: frozen checks, nonlinear manoeuvre", lines, fontsize=8)])
    return 0


if __name__ == "__main__":
    sys.exit(main())
