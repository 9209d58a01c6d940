"""UH-60A: the thesis's linear model with the free wake (Theodore 2000, Sec. 4.2) against
dynamic inflow, at 0, 40, 80 and 120 kt.

For each speed: the Pitt–Peters trim and its linear model; the trim with the free wake
(`helidyn.trim_with_wake`, the loop of Theodore 2000, Fig. 3.4); and three linear
models of that trim:

* "hybrid": Pitt–Peters states with the wake's inflow frozen at the trim and its rate
  distortion (`linearize(wake_trim.model, wake_trim.trim)`);
* "free wake": no inflow states, the wake re-converged through its tangent at every
  perturbation (`linearize(..., inflow="free_wake")`, the thesis's model);
* "frozen geometry": the same with the free-vortex nodes held, only the circulation
  responding (``wake_geometry="frozen"``);

and two finite-state models beside them: "dynamic + K_R", Pitt–Peters with Keller's
wake curvature K_R = 1.5 (GenHel's low-speed value), and "wake-identified", Pitt–Peters
with L and K_R fitted to the re-relaxed wake's quasi-steady response
(`helidyn.identify_inflow`, from the free-wake model's own sensitivities), trimmed and
linearized on its own.

Printed and drawn: the identified L and K_R with the fit's error, the named eigenvalues
below 10 rad/s, the off-axis ratios (q/p after lateral cyclic, p/q after longitudinal
cyclic) at 1 s with their sign, and the time each model took; then the report's page of
the six models (`helidyn.report.inflow_models`: eigenvalue map, on- and off-axis rate
responses overlaid, off-axis bars).

Wakes: `helidyn.wake.trim_wake_options`, as the report's: hover on the 15° grid with 3
turns and the physical core (0.1 chord); at 80 and 120 kt the physical core on 15° with
two free and two far-wake turns (`helidyn.wake.physical_core_wake_options`); at 40 kt a
numerical wake core of two chords on 15° with 3 turns, where the loop does not settle
with less or with the physical core. ``--core numerical``: a one-chord numerical core
at 80 and 120 kt instead (the settings before the physical core). Smoke mode: hover
only, on the 30° grid with 2 turns.

    python studies/free_wake_linear_uh60a.py [--smoke] [--core physical|numerical] [--speeds-kt 0,40,80,120]
        [--out DIR]
"""

from __future__ import annotations

import argparse
import math
import sys
import textwrap
import time
from pathlib import Path

import numpy as np

from helidyn import FlightCondition, Model, linearize, load_aircraft, trim, trim_with_wake
from helidyn.report.inflow_models import LABELS, inflow_models, inflow_models_page
from helidyn.report.pdf import text_page, write_pdf
from helidyn.units import KNOT
from helidyn.wake import trim_wake_options

#: Keller's wake-curvature coefficient of the "dynamic + K_R" model (GenHel: 1.5 up to 20 kt).
K_R = 1.5


def wake_options(model, speed_kt: float, smoke: bool, core: str = "physical") -> dict:
    """Free-wake settings of one speed (module notes)."""
    if smoke:
        return dict(dpsi=math.radians(30.0), turns=2, far_turns=1, tolerance=math.radians(0.05))
    return trim_wake_options(model, speed_kt * KNOT, core=core)


def run_case(model, speed_kt: float, smoke: bool, core: str = "physical"):
    """Linear models of one speed (`helidyn.report.inflow_models`), the seconds each
    took, and the wake-identified fit."""
    seconds = {}
    t0 = time.perf_counter()
    base = trim(model, FlightCondition(speed=speed_kt * KNOT))
    dynamic = linearize(model, base)
    seconds["dynamic inflow"] = time.perf_counter() - t0
    options = wake_options(model, speed_kt, smoke, core)
    tolerance = options.pop("tolerance", math.radians(0.01))
    t0 = time.perf_counter()
    wt = trim_with_wake(model, base.condition, initial=base, progress=False, tolerance=tolerance, **options)
    seconds["trim with wake"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    hybrid = linearize(wt.model, wt.trim)
    seconds["hybrid"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    kr = Model(model.aircraft, wake_curvature=K_R)
    with_curvature = linearize(kr, trim(kr, base.condition))
    seconds["dynamic + K_R"] = time.perf_counter() - t0
    im = inflow_models(speed_kt, wt, dynamic, with_curvature, hybrid)
    if im.failed:
        raise RuntimeError("; ".join(f"{k}: {v}" for k, v in im.failed.items()))
    return wt, im, seconds | im.seconds


def summary_lines(speed_kt, wt, im, seconds):
    lin, ident = im.models, im.identified
    where = "hover" if speed_kt == 0.0 else f"{speed_kt:g} kt"
    lines = [f"--- UH-60A {where} ---", wt.summary(), "", "wake-identified inflow (helidyn.identify_inflow):", *ident.table().splitlines(), "",
             f"{'mode':<16}" + "".join(f"{label:>16}" for label in LABELS)]
    # the dynamic-inflow model's named modes, each model's of the same name beside them
    cmp = im.comparison
    for name, row in zip(cmp.names, cmp.eigenvalues):
        lines.append(f"{name:<16.16}" + "".join(f"{e.real:>8.3f}{e.imag:>+7.3f}j" if np.isfinite(e) else f"{'-':>16}"
                                                for e in row))
    for label in ("hybrid", "free wake", "frozen geometry", "wake-identified"):
        ev = np.linalg.eigvals(lin[label].A)
        ev = np.sort_complex(ev[(np.abs(ev) > 1e-6) & (np.abs(ev) < 15.0) & (ev.imag >= 0.0)])
        lines.append(f"{label}, all below 15 rad/s: " + ", ".join(f"{e.real:.3f}{e.imag:+.3f}j" for e in ev))
    lines += ["", f"{'off-axis at 1 s':<16}" + "".join(f"{label:>16}" for label in LABELS)]
    for key, short in (("q/p, lateral cyclic", "q/p, lat. cyclic"), ("p/q, longitudinal cyclic", "p/q, long. cyc.")):
        lines.append(f"{short:<16}" + "".join(f"{r:>16.3f}" for r in cmp.off_axis[key]))
    info = lin["free wake"].wake_info
    lines += ["", "seconds: " + ", ".join(f"{k} {v:.1f}" for k, v in seconds.items()),
              f"free-wake sensitivities: {len(info['products'])} columns, "
              f"{sum(info['products'].values())} Jacobian-vector products, Newton |F| "
              + " -> ".join(f"{h:.0e}" for h in info["newton"])]
    return lines


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="hover on a 30 deg, 2-turn wake, for CI")
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "reports")
    parser.add_argument("--speeds-kt", type=str, default="0,40,80,120")
    parser.add_argument("--core", choices=("physical", "numerical"), default="physical",
                        help="the forward-flight wake's core from mu = 0.18 (77 kt) on (helidyn.wake.trim_wake_options)")
    args = parser.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    model = Model(load_aircraft("uh60a"))
    speeds = [0.0] if args.smoke else [float(s) for s in args.speeds_kt.split(",")]
    pages = []
    for speed_kt in speeds:
        wt, im, seconds = run_case(model, speed_kt, args.smoke, args.core)
        lines = summary_lines(speed_kt, wt, im, seconds)
        print("\n".join(lines), flush=True)
        where = "hover" if speed_kt == 0.0 else f"{speed_kt:g} kt"
        wrapped = [part for block in lines for line in block.splitlines() or [""]
                   for part in (textwrap.wrap(line, 112, subsequent_indent="    ") or [""])]
        pages += [text_page(f"UH-60A {where}: the linear model with the free wake", wrapped),
                  inflow_models_page("UH-60A", im)]
    path = args.out / "free_wake_linear_uh60a.pdf"
    write_pdf(path, pages)
    print(f"report: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
