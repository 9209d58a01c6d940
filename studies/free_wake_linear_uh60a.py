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

Printed and drawn: the identified L and K_R with the fit's error, the named eigenvalues below 10 rad/s, the off-axis ratios (q/p after
lateral cyclic, p/q after longitudinal cyclic) at 1 s with their sign, an eigenvalue map
and the on- and off-axis frequency responses overlaid, and the time each model took.

Wakes: hover on the 15° grid with 3 turns and the physical core (0.1 chord); forward
flight with `forward_flight_wake_options(model, core=...)` (15°, 3 turns, a numerical
wake core of one chord at 80 and 120 kt and two chords at 40 kt, where the loop does not
settle with less). Smoke mode: hover only, on the 30° grid with 2 turns.

    python studies/free_wake_linear_uh60a.py [--smoke] [--out DIR]
"""

from __future__ import annotations

import argparse
import math
import sys
import textwrap
import time
from pathlib import Path

import numpy as np

from helidyn import FlightCondition, Model, identify_inflow, linearize, load_aircraft, trim, trim_with_wake
from helidyn.analysis.compare import compare_linear
from helidyn.report.pdf import text_page, write_pdf
from helidyn.units import KNOT
from helidyn.wake import forward_flight_wake_options

LABELS = ("dynamic inflow", "dynamic + K_R", "hybrid", "free wake", "frozen geometry", "wake-identified")
STYLES = ("-", (0, (1, 1)), ":", "--", "-.", (0, (5, 1, 1, 1, 1, 1)))
MARKERS = ("o", "D", "s", "^", "v", "x")
#: Keller's wake-curvature coefficient of the "dynamic + K_R" model (GenHel: 1.5 up to 20 kt).
K_R = 1.5


def wake_options(model, speed_kt: float, smoke: bool) -> dict:
    """Free-wake settings of one speed (module notes)."""
    if smoke:
        return dict(dpsi=math.radians(30.0), turns=2, far_turns=1, tolerance=math.radians(0.05))
    if speed_kt == 0.0:
        return dict(dpsi=math.radians(15.0), turns=3)
    return forward_flight_wake_options(model, core=2.0 if speed_kt < 60.0 else 1.0)


def run_case(model, speed_kt: float, smoke: bool):
    """Linear models of one speed and the seconds each took."""
    seconds = {}
    t0 = time.perf_counter()
    base = trim(model, FlightCondition(speed=speed_kt * KNOT))
    lin = {"dynamic inflow": linearize(model, base)}
    seconds["dynamic inflow"] = time.perf_counter() - t0
    options = wake_options(model, speed_kt, smoke)
    tolerance = options.pop("tolerance", math.radians(0.01))
    t0 = time.perf_counter()
    wt = trim_with_wake(model, base.condition, initial=base, progress=False, tolerance=tolerance, **options)
    seconds["trim with wake"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    lin["hybrid"] = linearize(wt.model, wt.trim)
    seconds["hybrid"] = time.perf_counter() - t0
    for label, geometry in (("free wake", "relaxed"), ("frozen geometry", "frozen")):
        t0 = time.perf_counter()
        lin[label] = linearize(wt.model, wt, inflow="free_wake", wake_geometry=geometry, progress=not smoke)
        seconds[label] = time.perf_counter() - t0
    t0 = time.perf_counter()
    kr = Model(model.aircraft, wake_curvature=K_R)
    lin["dynamic + K_R"] = linearize(kr, trim(kr, base.condition))
    seconds["dynamic + K_R"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    ident = identify_inflow(wt, sensitivity=lin["free wake"].wake_sensitivity)
    lin["wake-identified"] = linearize(ident.model, trim(ident.model, base.condition))
    seconds["wake-identified"] = time.perf_counter() - t0
    return wt, lin, seconds, ident


def summary_lines(speed_kt, wt, lin, seconds, ident):
    where = "hover" if speed_kt == 0.0 else f"{speed_kt:g} kt"
    lines = [f"--- UH-60A {where} ---", wt.summary(), "", "wake-identified inflow (helidyn.identify_inflow):", *ident.table().splitlines(), "",
             f"{'mode':<16}" + "".join(f"{label:>16}" for label in LABELS)]
    # the dynamic-inflow model's named modes, each model's of the same name beside them
    cmp = compare_linear(*(lin[k] for k in LABELS), labels=LABELS)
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


def eigenvalue_figure(speed_kt, lin):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8.27, 6.0))
    for label, marker in zip(LABELS, MARKERS):
        ev = np.linalg.eigvals(lin[label].A)
        ev = ev[(np.abs(ev) < 12.0) & (ev.imag >= 0.0)]
        ax.plot(ev.real, ev.imag, marker, mfc="none", label=label)
    ax.axvline(0.0, color="k", lw=0.5)
    ax.set_xlabel("real [1/s]")
    ax.set_ylabel("imaginary [rad/s]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    where = "hover" if speed_kt == 0.0 else f"{speed_kt:g} kt"
    ax.set_title(f"UH-60A {where}: eigenvalues below 12 rad/s")
    fig.tight_layout()
    return fig


def bode_figure(speed_kt, lin):
    import matplotlib.pyplot as plt

    w = np.logspace(-1, 1.3, 200)
    pairs = (("theta_1c", "p", "p / lateral cyclic"), ("theta_1s", "q", "q / longitudinal cyclic"),
             ("theta_1c", "q", "q / lateral cyclic (off-axis)"), ("theta_1s", "p", "p / longitudinal cyclic (off-axis)"))
    fig, axes = plt.subplots(2, 2, figsize=(8.27, 7.5), sharex=True)
    for ax, (inp, out, title) in zip(axes.ravel(), pairs):
        for label, style in zip(LABELS, STYLES):
            L = lin[label]
            i, j = L.states.index(out), L.inputs.index(inp)
            H = np.array([np.linalg.solve(1j * wk * np.eye(L.A.shape[0]) - L.A, L.B[:, j])[i] for wk in w])
            ax.semilogx(w, 20 * np.log10(np.abs(H) + 1e-300), linestyle=style, label=label)
        ax.set_title(title, fontsize=9)
        ax.set_ylabel("[dB, (rad/s)/rad]")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("frequency [rad/s]")
    axes[0, 0].legend(fontsize=7)
    where = "hover" if speed_kt == 0.0 else f"{speed_kt:g} kt"
    fig.suptitle(f"UH-60A {where}: rate responses to cyclic, six inflow models")
    fig.tight_layout()
    return fig


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="hover on a 30 deg, 2-turn wake, for CI")
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "reports")
    parser.add_argument("--speeds-kt", type=str, default="0,40,80,120")
    args = parser.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    model = Model(load_aircraft("uh60a"))
    speeds = [0.0] if args.smoke else [float(s) for s in args.speeds_kt.split(",")]
    pages = []
    for speed_kt in speeds:
        wt, lin, seconds, ident = run_case(model, speed_kt, args.smoke)
        lines = summary_lines(speed_kt, wt, lin, seconds, ident)
        print("\n".join(lines), flush=True)
        where = "hover" if speed_kt == 0.0 else f"{speed_kt:g} kt"
        wrapped = [part for block in lines for line in block.splitlines() or [""]
                   for part in (textwrap.wrap(line, 112, subsequent_indent="    ") or [""])]
        pages += [text_page(f"UH-60A {where}: the linear model with the free wake", wrapped),
                  eigenvalue_figure(speed_kt, lin), bode_figure(speed_kt, lin)]
    path = args.out / "free_wake_linear_uh60a.pdf"
    write_pdf(path, pages)
    print(f"report: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
