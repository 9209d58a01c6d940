"""The report's gain-schedule page: the model-following H∞ loop-shaping design scheduled
over airspeed and flown on the nonlinear model.

`schedule_analysis` designs `design_loop_shaping(..., model_following=True)` on the
8-state model every 20 kt from hover to 120 kt (its feedforward without the speed state,
`SCHEDULED_FEEDFORWARD_STATES`), checks the interpolated controller for frozen-parameter
stability every 10 kt on the full linear model with the pilot's speed loop closed, and
flies the nonlinear model from hover to 100 kt and back (`helidyn.analysis.scheduling`);
`schedule_page` draws it. The LQR schedule beside it, and the grid to 160 kt, are in
``studies/gain_schedule_uh60a.py``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..units import KNOT
from .layout import A4, _suptitle, _wrap

__all__ = ["ScheduleResults", "schedule_analysis", "schedule_page", "DESIGN_KT", "CHECK_KT"]

#: Design airspeeds of the report's schedule [kt]: every 20 kt, hover to the first above
#: the flight's top speed.
DESIGN_KT = (0.0, 20.0, 40.0, 60.0, 80.0, 100.0, 120.0)

#: Frozen-parameter check airspeeds [kt]: the design speeds and the midpoints.
CHECK_KT = tuple(np.arange(0.0, 121.0, 10.0))

#: The flight: hover to `FLIGHT_TARGET_KT` and back at `FLIGHT_ACCELERATION` [m/s²],
#: `FLIGHT_HOLD` [s] holds.
FLIGHT_TARGET_KT, FLIGHT_ACCELERATION, FLIGHT_HOLD = 100.0, 1.0, 10.0

DEG = 180.0 / math.pi


@dataclass(frozen=True)
class ScheduleResults:
    """What the schedule page shows.

    Attributes
    ----------
    design_kt : tuple of float
        Design airspeeds [kt].
    frozen : FrozenCheck or str
        With the speed loop (`SPEED_BANDWIDTH`), at `CHECK_KT`; or why it failed.
    flight : ScheduledResponse or str
        Hover → `FLIGHT_TARGET_KT` → hover on the nonlinear model, or why it failed.
    profile : SpeedProfile
    elapsed : float
        Time the analysis took [s].
    """

    design_kt: tuple
    frozen: object
    flight: object
    profile: object
    elapsed: float


def schedule_analysis(model) -> ScheduleResults:
    """Schedule the model-following loop-shaping design over `DESIGN_KT`, check it
    frozen at `CHECK_KT` and fly the hover → 100 kt → hover profile.

    Parameters
    ----------
    model : Model

    Returns
    -------
    ScheduleResults
        A failed synthesis, trim or a diverged flight is kept as its message.
    """
    from ..analysis.loop_shaping import SCHEDULED_FEEDFORWARD_STATES, design_loop_shaping
    from ..analysis.scheduling import SPEED_BANDWIDTH, SpeedProfile, frozen_check, schedule_designs, simulate_schedule
    from ..errors import HelidynError

    start = time.perf_counter()
    profile = SpeedProfile(start=0.0, target=FLIGHT_TARGET_KT * KNOT, acceleration=FLIGHT_ACCELERATION,
                           hold=FLIGHT_HOLD)

    def design(reduced):
        return design_loop_shaping(reduced, model_following=True, feedforward_states=SCHEDULED_FEEDFORWARD_STATES)

    try:
        sched = schedule_designs(model, np.array(DESIGN_KT) * KNOT, keep="rigid_body", design=design)
    except (HelidynError, RuntimeError, ValueError) as exc:
        why = f"the schedule failed: {exc}"[:300]
        return ScheduleResults(DESIGN_KT, why, why, profile, time.perf_counter() - start)
    try:
        frozen = frozen_check(sched, np.array(CHECK_KT) * KNOT, speed_bandwidth=SPEED_BANDWIDTH)
    except (HelidynError, RuntimeError, ValueError) as exc:
        frozen = f"the frozen check failed: {exc}"[:300]
    try:
        flight = simulate_schedule(sched, profile)
    except (HelidynError, RuntimeError, ValueError) as exc:
        flight = f"the flight failed: {exc}"[:300]
    return ScheduleResults(DESIGN_KT, frozen, flight, profile, time.perf_counter() - start)


def schedule_page(aircraft_name: str, res: ScheduleResults):
    """The frozen check against speed; the flight's airspeed, attitude errors from the
    scheduled trim and controls against time.

    Parameters
    ----------
    aircraft_name : str
    res : ScheduleResults

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(4, 1, figsize=A4, layout="constrained", height_ratios=(0.8, 0.8, 1.0, 1.0))
    _frozen_panel(axs[0], res.frozen)
    flight = res.flight
    if isinstance(flight, str):
        for a in axs[1:]:
            a.axis("off")
        axs[1].text(0.0, 1.0, _wrap(flight, 9), va="top", fontsize=9, transform=axs[1].transAxes)
    else:
        _flight_panels(axs[1:], flight)
    p = res.profile
    _suptitle(fig, f"{aircraft_name}: the loop-shaping design (model following) scheduled over airspeed\n"
              f"designed every 20 kt from {res.design_kt[0]:g} to {res.design_kt[-1]:g} kt, the controller's "
              f"matrices and the trim interpolated on the measured airspeed; the nonlinear model flown from hover "
              f"to {p.target / KNOT:g} kt and back at {p.acceleration:g} m/s² with attitude hold and the pilot's "
              f"speed loop through the pitch command (analysis {res.elapsed:.0f} s; the LQR schedule beside it and "
              "the grid to 160 kt: studies/gain_schedule_uh60a.py)", fontsize=9)
    return fig


def _frozen_panel(a, frozen) -> None:
    """Largest closed-loop real part against speed, the open loop's beside it."""
    if isinstance(frozen, str):
        a.axis("off")
        a.text(0.0, 1.0, _wrap(frozen, 9), va="top", fontsize=9, transform=a.transAxes)
        return
    kt = frozen.speeds / KNOT
    a.plot(kt, frozen.max_real, "-o", color="C0", ms=4, label="scheduled controller, speed loop closed")
    a.plot(kt, frozen.open_loop_max_real, "--s", color="0.5", ms=3.5, label="open loop (bare airframe)")
    a.axhline(0.0, color="k", lw=0.8)
    a.set_yscale("symlog", linthresh=0.01)
    a.set_xlabel("airspeed [kt]", fontsize=8)
    a.set_ylabel("largest real part [1/s]", fontsize=8)
    worst = int(np.argmax(frozen.max_real))
    a.set_title(f"frozen-parameter check on the full linear model every 10 kt: "
                f"{'stable at every speed' if frozen.stable else 'UNSTABLE at some speed'},\nslowest root "
                f"{frozen.max_real[worst]:+.4f} 1/s at {kt[worst]:g} kt (scale linear within ±0.01)", fontsize=8)
    a.tick_params(labelsize=7)
    a.grid(True, alpha=0.3)
    a.legend(fontsize=7, loc="upper right")


def _flight_panels(axs, flight) -> None:
    """Airspeed with its reference, θ − θ*(V) and φ − φ*(V), and the controls."""
    a_v, a_e, a_u = axs
    t = flight.t
    a_v.plot(t, flight.reference / KNOT, "k:", lw=1.2, label="reference V_ref")
    a_v.plot(t, flight.airspeed / KNOT, "-", color="C0", lw=1.2, label="airspeed")
    a_v.set_ylabel("airspeed [kt]", fontsize=8)
    a_v.set_title(f"airspeed: peak |V − V_ref| {flight.peak_speed_error / KNOT:.1f} kt, "
                  f"{flight.final_speed_error / KNOT:.2f} kt at the end", fontsize=8)
    for name, symbol, colour in (("theta", "θ", "C1"), ("phi", "φ", "C2")):
        j = flight.names.index(name)
        a_e.plot(t, (flight.states[:, j] - flight.scheduled_states[:, j]) * DEG, "-", color=colour, lw=1.1,
                 label=f"{symbol} − {symbol}*(V), peak {flight.peak_error(name) * DEG:.2f} deg")
    a_e.axhline(0.0, color="k", lw=0.6)
    a_e.set_ylabel("attitude error [deg]", fontsize=8)
    a_e.set_title("attitude from the scheduled trim (θ's includes the speed loop's pitch command)", fontsize=8)
    labels = {"theta_0": "θ0", "theta_1c": "θ1c", "theta_1s": "θ1s", "theta_t": "θt (pedal)"}
    for i, u in enumerate(flight.inputs):
        a_u.plot(t, flight.controls[:, i] * DEG, "-", color=f"C{i}", lw=1.1, label=labels.get(u, u))
    a_u.set_ylabel("control [deg]", fontsize=8)
    a_u.set_xlabel("time [s]", fontsize=8)
    a_u.set_title("control activity (blade pitch, averaged over one blade passage)", fontsize=8)
    lo, hi = a_e.get_ylim()
    a_e.set_ylim(lo * 1.15, hi * 1.15)
    for a, where in zip(axs, ("upper right", "lower left", "center right")):  # where the curves leave room
        a.tick_params(labelsize=7)
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7, loc=where, ncol=2)
