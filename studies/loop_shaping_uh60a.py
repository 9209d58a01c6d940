"""Which attitude design to keep: H∞ loop shaping against H∞ mixed sensitivity and LQR.

At each speed, on the UH-60A's 8-state residualised model (the LQR on the 9-state one
with the heading): the Glover–McFarlane loop-shaping design (`design_loop_shaping`, its
weights by one rule at every speed), its two-degree-of-freedom form
(``degrees_of_freedom=2``: a decoupled reference model followed), its explicit
model-following form ("loop shaping MF", ``model_following=True``: the same feedback on
the error from the reference model, a feedforward through the design model's inverse),
the mixed-sensitivity
design (`design_hinf`), the LQR (`design_lqr`) and the LQR with rotor-state feedback
("LQR rotor-state", `design_rotor_state_feedback`: the first flap mode's coning and
tip-path-plane tilt measured besides the rigid-body states, on a 14-state design model).
For each: ε (loop shaping), phase and
gain margins per loop, the slowest closed-loop root on the design model, on the full
model and on the full model with Keller's wake curvature (K_R = 1.5), the steady-state
attitude error and the off-axis ratio at 1 s on the full model; then the ν-gap between the dynamic-inflow and
the wake-curvature models as each design sees them, beside its b_{P,K}, and the interval
of the blend factor α on which the design is stable on (1 − α) dynamic inflow + α K_R
(`blend_stability_interval`: exact along the models' difference, where the ν-gap test
says nothing once the gap exceeds b_{P,K}). With
``--free-wake``, the same against the thesis's free-wake linear model (Theodore 2000,
Sec. 4.2; `linearize(..., inflow="free_wake")`, a few minutes per speed): the ν-gap, and
each design's slowest root, steady-state error and off-axis ratio on it, and its
stability interval along the blend from dynamic inflow to it. Each design stable on the
full model is also flown on the nonlinear model (`simulate_closed_loop`, 0.01 rad steps
of each attitude command over 10 s) beside the full linear model. Writes
`reports/loop_shaping_uh60a.pdf` (a page of bar charts, then the tables) and prints the
tables.

    python studies/loop_shaping_uh60a.py [--smoke] [--free-wake] [--out DIR] [--cache DIR]

With ``--free-wake`` also "MF central model": the model-following design on the
central model of the speed's inflow models (the mean of the reduced dynamic-inflow and
free-wake models, and the K_R model up to 20 kt, where GenHel uses it), a design for
every inflow model at once; and "MF inflow set": the model-following design on the
dynamic-inflow model at the crossover `design_for_models` chooses for those models
(stable with exact tracking on each, the smallest largest peak off-axis response over
the first second among the crossover scales tried).

``--cache DIR`` keeps the linear models in DIR (``dyn_<kt>.npz``, ``kr_<kt>.npz``,
``fw_<kt>.npz``).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import sys
import warnings
from pathlib import Path

import numpy as np

from helidyn import (FlightCondition, LinearModel, Model, design_hinf, design_lqr, linearize, load_aircraft, reduce,
                     trim, trim_with_wake)
from helidyn.analysis.closed_loop import simulate_closed_loop
from helidyn.analysis.design_metrics import (BLEND_SPAN, blend_stability_interval, design_metrics, design_nu_gap,
                                             generalized_margin)
from helidyn.analysis.loop_shaping import design_loop_shaping
from helidyn.analysis.model_set import crossover_scale, design_for_models
from helidyn.analysis.rotor_state_feedback import design_rotor_state_feedback
from helidyn.analysis.robustness import leak_integrators, nu_gap
from helidyn.report.layout import text_pages
from helidyn.report.pdf import GENHEL_WAKE_CURVATURE_LIMIT_KT, write_pdf
from helidyn.units import KNOT
from helidyn.wake import trim_wake_options

#: Keller's wake-curvature factor of the comparison model (GenHel's low-speed value).
K_R = 1.5


def wake_options(model, kt: float, smoke: bool) -> dict:
    """Free-wake settings per speed (`helidyn.wake.trim_wake_options`, as the report's):
    hover and from 80 kt on the physical core, 40 kt on a numerical one; coarser in smoke
    mode."""
    coarse = dict(dpsi=math.radians(30.0), turns=2, far_turns=1) if smoke else {}
    return trim_wake_options(model, kt * KNOT) | coarse


def _free_wake_model(model, kt: float, smoke: bool):
    """The thesis's free-wake linear model (no inflow states, the wake re-relaxed through
    its tangent) at `kt`, from the trim with the wake."""
    base = trim(model, FlightCondition(speed=kt * KNOT))
    wt = trim_with_wake(model, base.condition, initial=base, progress=False,
                        tolerance=math.radians(0.05 if smoke else 0.01), **wake_options(model, kt, smoke))
    return linearize(wt.model, wt, inflow="free_wake", compare=False)


def linear_models(speeds_kt, cache=None, *, free_wake=False, smoke=False):
    """{kt: {"dyn": full dynamic inflow, "kr": full with K_R[, "fw": free wake]}} linear
    models, from `cache` where there."""
    models = {}
    ac = load_aircraft("uh60a")
    built = {}
    kinds = (("dyn", {}), ("kr", {"wake_curvature": K_R})) + ((("fw", {}),) if free_wake else ())
    for kt in speeds_kt:
        models[kt] = {}
        for kind, opts in kinds:
            path = Path(cache) / f"{kind}_{kt:g}{'_smoke' if smoke and kind == 'fw' else ''}.npz" if cache else None
            if path is not None and path.exists():
                models[kt][kind] = LinearModel.load(os.fspath(path))
                continue
            model = built.setdefault(kind, Model(ac, **opts))
            if kind == "fw":
                lin = _free_wake_model(model, kt, smoke)
            else:
                lin = linearize(model, trim(model, FlightCondition(speed=kt * KNOT)), compare=False)
            if path is not None:
                path.parent.mkdir(parents=True, exist_ok=True)
                lin.save(os.fspath(path))
            models[kt][kind] = lin
    return models


def central_model(reduced):
    """The mean of reduced models with the same states and inputs (their A and B
    averaged entry by entry): a design model at the centre of a set of plants."""
    first = reduced[0]
    for r in reduced[1:]:
        if tuple(r.states) != tuple(first.states) or tuple(r.inputs) != tuple(first.inputs):
            raise ValueError("central_model: the models must have the same states and inputs")
    return dataclasses.replace(first, A=np.mean([np.asarray(r.A) for r in reduced], axis=0),
                               B=np.mean([np.asarray(r.B) for r in reduced], axis=0))


def designs(full, central=None, model_set=None):
    """The designs on the models reduced from `full` (and the model-following design on
    `central`, and the one `design_for_models` chooses for the models of `model_set`,
    where given); a str where one fails."""
    red, red9 = reduce(full), reduce(full, keep="rigid_body_with_heading")
    out = {}
    central_design = (("MF central model", lambda: design_loop_shaping(central, model_following=True)),) \
        if central is not None else ()
    if model_set is not None:
        central_design += (("MF inflow set", lambda: design_for_models(red, model_set).design),)
    for name, build in (("loop shaping", lambda: design_loop_shaping(red)),
                        ("loop shaping 2-DOF", lambda: design_loop_shaping(red, degrees_of_freedom=2)),
                        ("loop shaping MF", lambda: design_loop_shaping(red, model_following=True)),
                        ("H-inf mixed sens.", lambda: design_hinf(red, method="slycot")),
                        ("LQR", lambda: design_lqr(red9)),
                        ("LQR rotor-state", lambda: design_rotor_state_feedback(full))) + central_design:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                out[name] = build()
            except RuntimeError as exc:
                out[name] = str(exc)
    return out


def _shaped_gap(d, red_b):
    """δ_ν between the loop-shaping design's shaped plants on its model and on `red_b`
    (the same weights; W1's integrators given a common leak)."""
    w = d.weights
    s = w["shaped"]
    Ka = w["inner_gains"]
    from helidyn.analysis.design import plant_matrices

    A, B = plant_matrices(red_b, d.inputs)
    cyc = [d.inputs.index("theta_1c"), d.inputs.index("theta_1s")]
    n = A.shape[0]
    Aa = A - B @ Ka
    W1 = w["W1"]
    n1 = W1["A"].shape[0]
    Ab = np.block([[Aa, B[:, cyc] @ W1["C"]], [np.zeros((n1, n)), W1["A"]]])
    Pb = (leak_integrators(Ab), s["B"], s["C"], s["D"])
    Pa = (leak_integrators(s["A"]), s["B"], s["C"], s["D"])
    return nu_gap(Pa, Pb).gap


#: The nonlinear checks: attitude step [rad] (small: the linear models' range) and length [s].
NONLINEAR_STEP, NONLINEAR_T_END = 0.01, 10.0


def nonlinear_check(d, trim_result, full) -> dict:
    """The design around the nonlinear model (`simulate_closed_loop`, RK4 at 72 steps
    a revolution) and around the full linear model: a `NONLINEAR_STEP` step of each
    attitude command over `NONLINEAR_T_END`. Per model ("nl", "lin"): the smaller
    on-axis fraction at 1 s, the larger off-axis ratio at 1 s, and the larger tracking
    error |1 − attitude/command| at the end; or "failed" with the reason."""
    out = {"nl": {"on": math.inf, "off": 0.0, "end": 0.0}, "lin": {"on": math.inf, "off": 0.0, "end": 0.0}}
    for cmd, other in (("phi", "theta"), ("theta", "phi")):
        try:
            r = simulate_closed_loop(d, trim_result, full, {cmd: NONLINEAR_STEP}, t_end=NONLINEAR_T_END,
                                     outputs=(cmd, other))
        except RuntimeError as exc:  # a diverged loop is a result
            return {"failed": str(exc)[:80]}
        k = int(np.argmin(np.abs(r.t - 1.0)))
        for key, y in (("nl", r.nonlinear), ("lin", r.linear)):
            o = out[key]
            o["on"] = min(o["on"], y[k, 0] / NONLINEAR_STEP)
            o["off"] = max(o["off"], abs(y[k, 1]) / max(abs(y[k, 0]), 1e-300))
            o["end"] = max(o["end"], abs(1.0 - y[-1, 0] / NONLINEAR_STEP))
    return out


def run(speeds_kt, cache=None, *, free_wake=False, smoke=False):
    rows = []
    model = Model(load_aircraft("uh60a"))
    for kt, lins in linear_models(speeds_kt, cache, free_wake=free_wake, smoke=smoke).items():
        trim_result = trim(model, FlightCondition(speed=kt * KNOT))  # the dynamic-inflow models' trim
        full, full_kr = lins["dyn"], lins["kr"]
        central = model_set = None
        if "fw" in lins:  # every inflow model of this speed: dynamic inflow, the free wake, K_R where GenHel has it
            model_set = {"dynamic inflow": full, "free wake": lins["fw"]}
            if kt <= GENHEL_WAKE_CURVATURE_LIMIT_KT:
                model_set["K_R"] = full_kr
            central = central_model([reduce(m) for m in model_set.values()])
        for name, d in designs(full, central, model_set).items():
            if isinstance(d, str):
                rows.append((kt, name, d))
                continue
            m = design_metrics(d, full)
            m_kr = design_metrics(d, full_kr)
            other = reduce(full_kr, keep=list(d.plant.states))  # the K_R model as the design's feedback sees it
            b = generalized_margin(d)
            gap = design_nu_gap(d, d.plant, other)
            eps = d.weights.get("epsilon", math.nan)
            gap_s = _shaped_gap(d, other) if name.startswith("loop shaping") else math.nan
            slow_red_kr = design_metrics(d, other).slowest_root
            row = dict(eps=eps, gap_shaped=gap_s, pm=d.margins.phase_margin, gm=d.margins.gain_margin,
                       design=max(d.closed_loop_eigenvalues.real), full=m.slowest_root, full_kr=m_kr.slowest_root,
                       red_kr=slow_red_kr, sse=m.steady_state_error, on=m.on_axis_1s, off=m.off_axis_1s,
                       peak=m.peak_off_axis_1s, b=b, gap=gap, blend_kr=blend_stability_interval(d, full, full_kr),
                       scale=crossover_scale(d))
            if "fw" in lins:
                row["fw"] = _on_free_wake(d, full, lins["fw"])
            if m.slowest_root < 0.0:
                row["nonlinear"] = nonlinear_check(d, trim_result, full)
            rows.append((kt, name, row))
    return rows


def _on_free_wake(d, full, full_fw) -> dict:
    """A design on the free-wake model: the ν-gap from its design model to the reduced
    free-wake model as its feedback sees them, its metrics on the full free-wake model,
    and its stability interval along the blend from the full dynamic-inflow model
    `full` to it."""
    red_fw = reduce(full_fw, keep=list(d.plant.states))
    m = design_metrics(d, full_fw)
    return dict(gap=design_nu_gap(d, d.plant, red_fw), full=m.slowest_root, sse=m.steady_state_error, on=m.on_axis_1s,
                off=m.off_axis_1s, peak=m.peak_off_axis_1s, red=design_metrics(d, red_fw).slowest_root,
                blend=blend_stability_interval(d, full, full_fw))


def tables(rows):
    lines = ["Designs per speed (UH-60A, sea level). Margins per loop in the order theta_0, theta_1c, theta_1s,",
             "theta_t (loop broken at each control, the others closed). Slowest root [1/s]: design model, full",
             "61-state model, full model with wake curvature K_R = 1.5. SS err: max |1 - T_ii(0)| of the phi, theta",
             "commands on the full model; on/off @1s: on-axis fraction and off-axis ratio at 1 s; peak: the",
             "largest off-axis attitude over the first second over the on-axis one at 1 s.", ""]
    hdr = (f"{'kt':>4} {'design':<18} {'eps':>5} {'PM [deg]':>19} {'GM [dB]':>23} {'design':>8} {'full':>8} "
           f"{'full KR':>8} {'SS err':>7} {'on@1s':>6} {'off@1s':>6} {'peak':>5}")
    lines += [hdr, "-" * len(hdr)]
    fmt = lambda v: " ".join(f"{x:4.0f}" if np.isfinite(x) else " inf" for x in v)  # noqa: E731
    fmtg = lambda v: " ".join(f"{x:5.1f}" if np.isfinite(x) else "  inf" for x in v)  # noqa: E731
    for kt, name, r in rows:
        if isinstance(r, str):
            lines.append(f"{kt:4g} {name:<18} failed: {r[:90]}")
            continue
        lines.append(f"{kt:4g} {name:<18} {r['eps']:5.3f} {fmt(r['pm']):>19} {fmtg(r['gm']):>23} {r['design']:8.4f} "
                     f"{r['full']:8.4f} {r['full_kr']:8.4f} {r['sse']:7.1e} {r['on']:6.2f} {r['off']:6.2f} "
                     f"{r['peak']:5.2f}")
    lines += ["", "Robustness to the inflow model: nu-gap between the design models (8 states; LQR 9, LQR rotor-state",
              "14) with dynamic inflow and with wake curvature, as each design's feedback sees them (scaled), beside its b_P,K;",
              "loop shaping also on its shaped plant, beside eps. Stable on the K_R model if gap < b (sufficient).",
              "Slowest root on the reduced K_R model and on the full K_R model [1/s]. GenHel's UH-60A holds",
              "K_R = 1.5 only to 20 kt (0 from 40 kt, J-GenHel H60_constants.jl): above 20 kt the K_R model is a",
              "sensitivity case, and at 80 and 120 kt it is itself open-loop unstable. Blend: the interval of",
              "alpha on which the design is stable on (1 - alpha) dynamic inflow + alpha K_R, full models",
              f"(blend_stability_interval; '<' or '>': stable to the end of the span searched, {BLEND_SPAN}).", ""]
    hdr2 = (f"{'kt':>4} {'design':<18} {'gap':>6} {'b_PK':>6} {'gap<b':>6} {'gap Gs':>7} {'eps':>6} {'red KR':>8} "
            f"{'full KR':>8} {'blend KR':>14}")
    lines += [hdr2, "-" * len(hdr2)]
    for kt, name, r in rows:
        if isinstance(r, str):
            continue
        gs = f"{r['gap_shaped']:7.3f}" if np.isfinite(r["gap_shaped"]) else "      -"
        es = f"{r['eps']:6.3f}" if np.isfinite(r["eps"]) else "     -"
        lines.append(f"{kt:4g} {name:<18} {r['gap']:6.3f} {r['b']:6.3f} {str(r['gap'] < r['b']):>6} {gs} {es} "
                     f"{r['red_kr']:8.4f} {r['full_kr']:8.4f} {_interval(r['blend_kr']):>14}")
    return lines


def nonlinear_table(rows) -> list[str]:
    """The designs on the nonlinear model beside the full linear one (rows with a
    nonlinear check)."""
    rows = [(kt, name, r) for kt, name, r in rows if not isinstance(r, str) and "nonlinear" in r]
    if not rows:
        return []
    lines = ["", f"On the nonlinear model (RK4, 72 steps a revolution, outputs averaged over a blade passage),",
             f"{NONLINEAR_STEP:g} rad steps of each attitude command over {NONLINEAR_T_END:g} s, beside the full linear model",
             "(nl / lin): on-axis fraction and off-axis ratio at 1 s (worse of the two commands), and the",
             f"tracking error |1 - attitude/command| at {NONLINEAR_T_END:g} s. 80 kt is a breakpoint of the stabilator",
             "schedule (helidyn.schedules): there the linear model holds within +-0.5 kt of airspeed only.", ""]
    hdr = f"{'kt':>4} {'design':<18} {'on@1s nl/lin':>13} {'off@1s nl/lin':>14} {'err@end nl/lin':>15}"
    lines += [hdr, "-" * len(hdr)]
    for kt, name, r in rows:
        c = r["nonlinear"]
        if "failed" in c:
            lines.append(f"{kt:4g} {name:<18} nonlinear failed: {c['failed']}")
            continue
        nl, li = c["nl"], c["lin"]
        lines.append(f"{kt:4g} {name:<18} {nl['on']:6.2f}/{li['on']:<6.2f} {nl['off']:6.2f}/{li['off']:<7.2f} "
                     f"{nl['end']:7.3f}/{li['end']:<7.3f}")
    return lines


def _interval(bi) -> str:
    """A `BlendInterval` as 'lower..upper', '<' or '>' where it reaches the span's end."""
    if not np.isfinite(bi.lower):
        return "unstable at 0"
    lo = f"{bi.lower:+.2f}" if bi.lower_crossed else f"<{bi.lower:+.0f}"
    hi = f"{bi.upper:+.2f}" if bi.upper_crossed else f">{bi.upper:+.0f}"
    return f"{lo}..{hi}"


def free_wake_table(rows) -> list[str]:
    """The designs on the thesis's free-wake linear model (rows with a free-wake entry)."""
    rows = [(kt, name, r) for kt, name, r in rows if not isinstance(r, str) and "fw" in r]
    if not rows:
        return []
    lines = ["", "On the free-wake linear model (Theodore 2000 Sec. 4.2: no inflow states, the wake re-relaxed",
             "through its tangent): nu-gap from the design model to the reduced free-wake model as the feedback",
             "sees them, beside b_P,K (gap < b: stable on it, sufficient); slowest root on the reduced and on the",
             "full free-wake model [1/s]; SS err, on/off-axis at 1 s and the peak off-axis over the first second",
             "on the full free-wake model. 'MF inflow set': the model-following design at the crossover",
             "design_for_models chooses for the speed's inflow models (dynamic inflow, free wake, and K_R to",
             "20 kt): stable with exact tracking on each, the smallest largest peak off-axis over them;",
             "crossover scale (x CROSSOVER) per speed: "
             + ", ".join(f"{kt:g} kt x{r['scale']:g}" for kt, name, r in rows if name == "MF inflow set") + ".",
             "Blend FW: the interval of alpha on which the design is stable on (1 - alpha) dynamic inflow +",
             "alpha free wake, full models (the free-wake model lacks the inflow states; they keep their own",
             "dynamics, uncoupled, at alpha = 1).", ""]
    hdr = (f"{'kt':>4} {'design':<18} {'gap':>6} {'b_PK':>6} {'gap<b':>6} {'red FW':>8} {'full FW':>8} {'SS err':>7} "
           f"{'on@1s':>6} {'off@1s':>6} {'peak':>5} {'blend FW':>14}")
    lines += [hdr, "-" * len(hdr)]
    for kt, name, r in rows:
        f = r["fw"]
        lines.append(f"{kt:4g} {name:<18} {f['gap']:6.3f} {r['b']:6.3f} {str(f['gap'] < r['b']):>6} {f['red']:8.4f} "
                     f"{f['full']:8.4f} {f['sse']:7.1e} {f['on']:6.2f} {f['off']:6.2f} {f['peak']:5.2f} "
                     f"{_interval(f['blend']):>14}")
    return lines


#: The issue's decoupling goal: off-axis below this fraction of on-axis at 1 s.
OFF_AXIS_GOAL = 0.10


def figure(rows):
    """One page: per speed and design, the off-axis ratio at 1 s (with the goal), the
    on-axis fraction at 1 s, and the ν-gap to the wake-curvature model beside b_{P,K}."""
    import matplotlib.pyplot as plt

    from helidyn.report.pdf import A4

    ok = [(kt, name, r) for kt, name, r in rows if not isinstance(r, str)]
    speeds = sorted({kt for kt, _, _ in ok})
    names = list(dict.fromkeys(name for _, name, _ in ok))
    free_wake = any("fw" in r for _, _, r in ok)
    fig, axes = plt.subplots(4 if free_wake else 3, 1, figsize=A4)
    width = 0.8 / max(len(names), 1)
    x = np.arange(len(speeds))
    for i, name in enumerate(names):
        by_kt = {kt: r for kt, n, r in ok if n == name}
        pos = x - 0.4 + (i + 0.5) * width
        get = lambda key: [by_kt[kt][key] if kt in by_kt else np.nan for kt in speeds]  # noqa: E731
        axes[0].bar(pos, np.abs(get("off")), width, label=name)
        axes[1].bar(pos, get("on"), width, label=name)
        axes[2].bar(pos, get("gap"), width, label=f"{name}: ν-gap", alpha=0.45, color=f"C{i}")
        axes[2].plot(pos, get("b"), "o", color=f"C{i}", label=f"{name}: b_P,K")
        if free_wake:
            fw = [by_kt[kt]["fw"]["off"] if kt in by_kt and "fw" in by_kt[kt] else np.nan for kt in speeds]
            axes[3].bar(pos, np.abs(fw), width, label=name)
    axes[0].axhline(OFF_AXIS_GOAL, color="k", ls="--", lw=1, label="goal 0.10")
    axes[0].set_yscale("log")
    axes[0].set_ylim(0.005, 8.0)  # room for the legend above the bars
    axes[0].set_ylabel("|off-axis| / on-axis at 1 s")
    axes[0].set_title("Decoupling: off-axis attitude after a step in the other axis (full 61-state model; no bar: "
                      "unstable)",
                      fontsize=10)
    axes[1].set_ylabel("on-axis fraction at 1 s")
    axes[1].set_ylim(0.0, 1.0)
    axes[1].set_title("Speed of response: attitude reached at 1 s (fraction of the command)", fontsize=10)
    axes[2].set_ylabel("ν-gap (bars), b_P,K (dots)")
    axes[2].set_ylim(0.0, 1.05)
    axes[2].set_title("Robustness to wake curvature (K_R = 1.5): stable on it if ν-gap < b_P,K", fontsize=10)
    if free_wake:
        axes[3].axhline(OFF_AXIS_GOAL, color="k", ls="--", lw=1)
        axes[3].set_yscale("log")
        axes[3].set_ylim(0.005, 8.0)
        axes[3].set_ylabel("|off-axis| / on-axis at 1 s")
        axes[3].set_title("Decoupling on the free-wake linear model (no bar: unstable on it)", fontsize=10)
    for ax in axes:
        ax.set_xticks(x, [f"{kt:g} kt" for kt in speeds])
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].legend(fontsize=7, ncol=4, loc="upper center")
    axes[2].legend(fontsize=6, ncol=2, loc="upper left")
    fig.suptitle("UH-60A attitude designs per speed", fontsize=13, weight="bold")
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return fig


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--smoke", action="store_true", help="80 kt only")
    p.add_argument("--free-wake", action="store_true",
                   help="also the designs on the free-wake linear model (minutes per speed)")
    p.add_argument("--out", default="reports")
    p.add_argument("--cache", default=None)
    a = p.parse_args(argv)
    speeds = (80.0,) if a.smoke else (0.0, 40.0, 80.0, 120.0)
    rows = run(speeds, a.cache, free_wake=a.free_wake, smoke=a.smoke)
    lines = tables(rows) + free_wake_table(rows) + nonlinear_table(rows)
    print("\n".join(lines))
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    write_pdf(os.fspath(out / "loop_shaping_uh60a.pdf"),
              [figure(rows)] + text_pages("UH-60A attitude designs: loop shaping, mixed sensitivity, LQRs", lines,
                                          per_page=64, fontsize=7.5))
    return 0


if __name__ == "__main__":
    sys.exit(main())
