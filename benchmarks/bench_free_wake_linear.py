"""The thesis's linear model with the free wake: what it costs (prints its figures).

UH-60A hover (Δψ = 15°, 3 turns, the physical 0.1-chord core; ``--quick``: 30°, 2 turns)
and, without ``--quick``, 80 kt (`trim_wake_options`: the physical core on the 15° grid, two free and
two far-wake turns):

- the trim with the wake (`trim_with_wake`, without the rate distortion the thesis's
  model does not use), and the hover trim on the 10° grid with 4 turns;
- the Newton–Krylov polish of its wake (|F| per step);
- the wake's sensitivities (one tangent solve per fixed-frame column: products,
  seconds) and the whole `linearize(..., inflow="free_wake")`, re-relaxed and with the
  geometry frozen, with the complex-step check;
- the finite-state inflow identified from the re-relaxed sensitivities
  (`identify_inflow`).

    python benchmarks/bench_free_wake_linear.py [--quick]
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np

from helidyn import FlightCondition, Model, identify_inflow, linearize, load_aircraft, trim, trim_with_wake
from helidyn.units import KNOT
from helidyn.wake import trim_wake_options


def _linear_models(wt, label: str) -> None:
    for geometry in ("relaxed", "frozen"):
        t0 = time.perf_counter()
        lin = linearize(wt.model, wt, inflow="free_wake", wake_geometry=geometry)
        total = time.perf_counter() - t0
        info = lin.wake_info
        products = sum(info["products"].values())
        print(f"free-wake linear model, {label}, {geometry} geometry: {total:.1f} s "
              f"(sensitivities {info['elapsed']:.1f} s, {len(info['products'])} columns, {products} products, "
              f"{products / max(1, len(info['products'])):.0f} per column); method difference "
              f"{lin.method_difference:.1e}", flush=True)
        if geometry == "relaxed":
            ident = identify_inflow(wt, sensitivity=lin.wake_sensitivity)
            print(f"wake-identified inflow, {label}, from those sensitivities: {ident.elapsed:.1f} s "
                  f"({ident.iterations} residual evaluations); load-response error median "
                  f"{np.median(ident.fit_error):.1%} (Pitt-Peters {np.median(ident.pitt_peters_error):.1%})",
                  flush=True)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="hover only, 30 deg, 2 turns")
    args = parser.parse_args(argv)
    print(f"load average {os.getloadavg()[0]:.1f}")
    model = Model(load_aircraft("uh60a"))
    hover = trim(model, FlightCondition(speed=0.0))
    grid = (dict(dpsi=math.radians(30.0), turns=2, far_turns=1, tolerance=math.radians(0.05)) if args.quick
            else dict(dpsi=math.radians(15.0), turns=3))
    cases = [("hover", hover, grid)]
    if not args.quick:
        t0 = time.perf_counter()
        fine = trim_with_wake(model, hover.condition, initial=hover, progress=False, rate_distortion=False,
                              dpsi=math.radians(10.0), turns=4)
        print(f"trim with wake, UH-60A hover, 10 deg, 4 turns: {time.perf_counter() - t0:.1f} s "
              f"({fine.iterations} wake solutions)", flush=True)
        cruise = trim(model, FlightCondition(speed=80.0 * KNOT))
        cases.append(("80 kt", cruise, trim_wake_options(model, cruise.condition.speed)))
    for label, base, options in cases:
        t0 = time.perf_counter()
        wt = trim_with_wake(model, base.condition, initial=base, progress=False, rate_distortion=False, **options)
        print(f"trim with wake, UH-60A {label}: {time.perf_counter() - t0:.1f} s ({wt.iterations} wake solutions)",
              flush=True)
        _linear_models(wt, f"UH-60A {label}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
