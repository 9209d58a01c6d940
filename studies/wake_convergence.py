"""Where the free wake with the physical core converges: the convergence table.

For each aircraft, advance ratio and wake grid, trims the aircraft in level flight
(Pitt–Peters) and solves its free wake with the physical core, the circulation loop
on and vortex merging (`helidyn.wake.physical_core_wake_options`): the wake marched
in time from the helix, the circulation renewed each revolution, until it settles or
for 90 revolutions and started from where it settled or else from its 30th
revolution, up to 300 relaxation iterations, then the periodic wake equations
solved (Newton where the march settled, else pseudo-transient continuation). In
hover (μ = 0) the hover wake's settings instead (`helidyn.wake.hover_wake_options`:
no merging or march, pseudo-transient continuation after the first circulation
pass; root vortex on the tip's core). Each row gives the relaxation's iterations
and its last RMS(Δr)/R, the residual of the converged wake checked afresh (RMS(Δr)/R
of one predictor–corrector pass and the largest relative change of the bound circulation,
`helidyn.wake.PeriodicWake`), the time, and the inflow (λ0 against the trim's
Pitt–Peters λ0, k_x = λ1c/λ0) and C_T. A wake that does not converge gets its
failure in the last column.

    python studies/wake_convergence.py [--aircraft uh60a,bo105] [--mu 0,0.05,0.1,...]
        [--grids 15:2:2,10:2:2] [--merging/--no-merging] [--continuation CHORDS]
        [--far-wake trailer|tip] [--coarse DEG] [--root-core CHORDS] [--march REVS]
        [--march-settle REVS] [--march-retry REVS] [--smoke] [--out DIR]

``--continuation 0.3``: solve each wake first with a 0.3-chord core and follow it down
to the physical core (`helidyn.wake.continuation`). ``--far-wake tip``: every
trailer's far wake convected with the tip vortex's end velocity instead of its own.
``--coarse 15``: grids finer than 15° start from the wake solved on the 15° grid
(`helidyn.wake.sequencing`). ``--root-core 0.1``: the root vortex on the tip
vortex's 0.1-chord core instead of its own half chord (the default). ``--march 0``:
start from the helix instead of the wake marched in time (30 revolutions, or up to
``--march-settle`` (default 90) where it settles, `helidyn.wake.marching`); the
march's change per revolution is drawn: where it falls the flow settles to a
periodic wake. ``--march-retry 15`` (the default): where the march does not settle
and the solve from its 30th revolution fails, start again from its 45th, 60th, ...
(0: one start).

A grid is Δψ[deg]:free turns:far turns. Writes wake_convergence.csv and
wake_convergence.pdf (the table; the relaxation's RMS histories; λ0 over Pitt–Peters'
and k_x against μ) to DIR. ``--smoke``: the UH-60A at μ = 0.2 on the 15° grid with one
free turn.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
import textwrap
import time
from pathlib import Path

import numpy as np

from helidyn import FlightCondition, Model, load_aircraft, trim
from helidyn.files import atomic_path
from helidyn.report.layout import A4, text_pages
from helidyn.report.pdf import write_pdf
from helidyn.trim import state_at
from helidyn.wake import (PeriodicWake, WakeConvergenceError, hover_wake_options, physical_core_wake_options,
                          solve_wake)
from helidyn.wake.circulation import blade_kinematics

COLUMNS = ("aircraft", "mu", "dpsi_deg", "free_turns", "far_turns", "merging", "far_wake", "coarse_dpsi_deg",
           "continuation_chords", "root_core_chords", "march_revolutions", "march_settle_revolutions", "march_retry_every",
           "march_done", "march_periodicity", "march_start",
           "relaxation_iterations",
           "relaxation_rms", "rms", "circulation_change", "time_s", "lambda0", "lambda0_pp",
           "kx", "kx_drees", "ct", "failure")


def _grids(text: str):
    out = []
    for item in text.split(","):
        parts = item.split(":")
        if len(parts) != 3:
            raise ValueError(f"--grids: each grid is dpsi:free:far, e.g. 10:2:2; got {item!r}")
        out.append((float(parts[0]), int(parts[1]), int(parts[2])))
    return out


def _floats(text: str, name: str):
    try:
        return [float(v) for v in text.split(",")]
    except ValueError:
        raise ValueError(f"{name}: a comma-separated list of numbers; got {text!r}") from None


def converged_residual(model, trim_result, solution):
    """RMS(Δr)/R of one predictor–corrector pass and the largest relative change of the
    bound circulation of a solved wake, evaluated afresh from its unknowns."""
    kin = blade_kinematics(model, trim_result, solution.psi)
    periodic = PeriodicWake.of_solution(model, solution, kin)
    f = periodic.residual(periodic.pack())
    n_r = periodic.geometry.size
    rms = math.sqrt(3.0 * float(np.mean(f[:n_r] ** 2)))
    return rms, float(np.max(np.abs(f[n_r:-1])))


def drees_kx(mu: float, lam: float) -> float:
    """Drees (1949): k_x = (4/3)(1 − cos χ − 1.8 μ²)/sin χ, χ = atan(μ/λ), λ the total
    inflow ratio through the disc."""
    chi = math.atan2(mu, lam)
    return 4.0 / 3.0 * (1.0 - math.cos(chi) - 1.8 * mu**2) / math.sin(chi)


def run_case(model, trim_result, mu, grid, merging: bool, continuation: float | None = None,
             far_wake: str = "trailer", coarse: float | None = None, root_core: float = 0.5,
             march: int = 30, march_settle: int = 90, march_retry: int | None = 15) -> dict:
    """One row of the table (see the module notes); `continuation` the start core
    [chords] of a core continuation, or None; `far_wake` the far-wake closure,
    `coarse` the Δψ [deg] of grid sequencing, `root_core` the root vortex's r_c0
    [chords], `march` the revolutions marched in time at the start and
    `march_settle` the most marched while it may settle, `march_retry` the revolutions
    between further starts where a solve fails (`physical_core_wake_options`'
    `far_wake_velocity`, `coarse_dpsi_deg`, `root_core`, `march_revolutions`,
    `march_settle_revolutions` and `march_retry_every`)."""
    dpsi, free, far = grid
    if mu == 0.0:
        return _hover_case(model, trim_result, grid)
    options = physical_core_wake_options(model, dpsi_deg=dpsi, free_turns=free, far_turns=far,
                                         continuation_core=continuation, far_wake_velocity=far_wake,
                                         coarse_dpsi_deg=coarse, root_core=root_core, march_revolutions=march,
                                         march_settle_revolutions=max(march_settle, march),
                                         march_retry_every=march_retry)
    options["vortex_merging"] = merging
    row = dict(aircraft=model.aircraft.name, mu=mu, dpsi_deg=dpsi, free_turns=free, far_turns=far, merging=merging,
               far_wake=far_wake, coarse_dpsi_deg="" if options["coarse_dpsi"] is None else coarse,
               continuation_chords="" if continuation is None else continuation, root_core_chords=root_core,
               march_revolutions=march, march_settle_revolutions=options["march_settle_revolutions"] if march else 0,
               march_retry_every=march_retry if march and march_retry else "",
               march_periodicity=math.nan, march=np.zeros(0), march_start="")
    return _solved_row(model, trim_result, options, row)


def _hover_case(model, trim_result, grid) -> dict:
    """A hover row: `helidyn.wake.hover_wake_options` (no merging, march or closure
    choices: the hover wake's own settings)."""
    dpsi, free, far = grid
    options = hover_wake_options(dpsi_deg=dpsi, free_turns=free, far_turns=far)
    row = dict(aircraft=model.aircraft.name, mu=0.0, dpsi_deg=dpsi, free_turns=free, far_turns=far, merging=False,
               far_wake="trailer", coarse_dpsi_deg="", continuation_chords="", root_core_chords=0.1,
               march_revolutions=0, march_settle_revolutions=0, march_periodicity=math.nan, march=np.zeros(0))
    return _solved_row(model, trim_result, options, row)


def _solved_row(model, trim_result, options: dict, row: dict) -> dict:
    """`row` completed by the wake solved with `options`: its histories, residuals,
    inflow and time, or the failure."""
    mu = row["mu"]
    t0 = time.perf_counter()
    try:
        sol = solve_wake(model, trim_result, progress=False, **options)
    except WakeConvergenceError as err:
        history = err.rms_history
        _march_record(row, err.march_periodicity)
        row.update(history=history, relaxation_iterations=history.size, relaxation_rms=float(history[-1]) if history.size else math.nan,
                   time_s=time.perf_counter() - t0, failure=str(err))
        return row
    elapsed = time.perf_counter() - t0
    _march_record(row, sol.march_periodicity)
    row["march_start"] = "" if sol.march_start is None else int(sol.march_start)
    rms, change = converged_residual(model, trim_result, sol)
    lam0, _, lamc = sol.inflow_harmonics
    lam_free = -sol.free_stream[2] / (model.omega * model.rotor.radius)
    kx_drees = drees_kx(sol.advance_ratio, lam_free + lam0) if mu > 0.0 else math.nan
    row.update(kx_drees=kx_drees, history=sol.rms_history, relaxation_iterations=sol.wake_iterations,
               relaxation_rms=float(sol.rms_history[-1]),
               rms=rms, circulation_change=change, time_s=elapsed, lambda0=float(lam0),
               lambda0_pp=float(state_at(trim_result, 0.0)[0][model.layout.inflow_slice][0]),
               kx=float(lamc / lam0) if mu > 0.0 else math.nan,
               ct=sol.thrust_coefficient, failure="")
    return row


def _march_record(row: dict, periodicity) -> None:
    """The march's change per revolution into the row (the revolutions marched and the
    last change in the CSV columns)."""
    record = np.zeros(0) if periodicity is None else np.asarray(periodicity, dtype=float)
    row["march"] = record
    row["march_done"] = int(record.size)
    row["march_periodicity"] = float(record[-1]) if record.size else math.nan


def _line(row: dict) -> str:
    def f(key, fmt):
        v = row.get(key, "")
        return format(v, fmt) if isinstance(v, float) and math.isfinite(v) else str(v)

    head = (f"{row['aircraft']:<8} mu {row['mu']:.2f}  {row['dpsi_deg']:g} deg {row['free_turns']}+{row['far_turns']} "
            f"turns  merging {'on ' if row['merging'] else 'off'}"
            f"{'  from ' + _start(row) if row.get('continuation_chords') else ''}  relax {row.get('relaxation_iterations', '')} it "
            f"({f('relaxation_rms', '.1e')})  {f('time_s', '.0f')} s")
    if row.get("failure"):
        return head + f"  NOT CONVERGED: {row['failure'][:240]}"
    return (head + f"  RMS {f('rms', '.1e')} dGamma {f('circulation_change', '.1e')}  lambda0 {f('lambda0', '.4f')} "
            f"(PP {f('lambda0_pp', '.4f')})  kx {f('kx', '.2f')}  CT {f('ct', '.5f')}")


def _far_wake_text(row: dict) -> str:
    """How the row's far wake convects, in words."""
    if row.get("far_wake") == "trailer":
        return "each trailer's own end velocity"
    return "the tip vortex's end velocity"


def _sequencing_text(row: dict) -> str:
    """How the row's wake started, in words."""
    if row["mu"] == 0.0:
        return ("hover (mu 0): start: rigid helix, up to 300 relaxation iterations, pseudo-transient continuation "
                "from the first circulation pass on.")
    if row.get("coarse_dpsi_deg"):
        start = f"start: the {row['coarse_dpsi_deg']:g} deg grid's wake interpolated (grid sequencing)"
    else:
        start = "start: rigid helix"
    if row.get("march_revolutions"):
        retry = (f"; where the solve fails, again from every {row['march_retry_every']} revolutions after"
                 if row.get("march_retry_every") else "")
        return start + (f", marched in time ({row['march_revolutions']} revolutions, or up to "
                        f"{row['march_settle_revolutions']} where it settles{retry}), then up to 300 relaxation "
                        "iterations.")
    return start + ", 300 relaxation iterations."


def _start(row: dict) -> str:
    """The start core of a core continuation, e.g. "0.3c", or "-"."""
    start = row.get("continuation_chords")
    return f"{start:g}c" if start else "-"


def table_lines(rows: list[dict]) -> list[str]:
    """The convergence table in fixed columns, a failure on the line below its row."""
    def f(row, key, fmt):
        v = row.get(key, "")
        if isinstance(v, float) and math.isfinite(v):
            return format(v, fmt)
        return "-".rjust(int(fmt.split(".")[0]))  # the column's width

    out = [f"{'aircraft':<8} {'mu':>4}  {'grid':<11} {'merge':<5} {'from':>5} {'relax':>5} {'its RMS':>8} {'RMS':>8} "
           f"{'dGamma':>8} {'march':>7} {'rev':>3} {'time':>6} {'lambda0':>7} {'PP':>7} {'kx':>5} {'Drees':>5} {'CT':>7}"]
    for row in rows:
        grid = f"{row['dpsi_deg']:g}deg {row['free_turns']}+{row['far_turns']}"
        out.append(f"{row['aircraft']:<8} {row['mu']:4.2f}  {grid:<11} {'on' if row['merging'] else 'off':<5} "
                   f"{_start(row):>5} {row.get('relaxation_iterations', '-'):>5} {f(row, 'relaxation_rms', '8.1e')} "
                   f"{f(row, 'rms', '8.1e')} {f(row, 'circulation_change', '8.1e')} "
                   f"{f(row, 'march_periodicity', '7.0e')} {str(row.get('march_start', '')) or '-':>3} "
                   f"{f(row, 'time_s', '5.0f')}s "
                   f"{f(row, 'lambda0', '7.4f')} {f(row, 'lambda0_pp', '7.4f')} {f(row, 'kx', '5.2f')} "
                   f"{f(row, 'kx_drees', '5.2f')} {f(row, 'ct', '7.5f')}")
        if row.get("failure"):
            reason = row["failure"].split("periodic wake: ")[-1].split(";")[0]
            out.append("    not converged: " + textwrap.shorten(reason, width=92, placeholder=" ..."))
    return out


def figures(rows: list[dict]) -> list:
    """The table, the relaxation's RMS histories, and the inflow of the converged wakes."""
    import matplotlib.pyplot as plt

    lines = table_lines(rows) + [
        "",
        "grid: dpsi, free + far-wake turns. from: the start core of a core continuation (chords), '-' for none.",
        "far wake: convected with " + ", ".join(sorted({_far_wake_text(r) for r in rows})) + ".",
        "root vortex core r_c0: " + ", ".join(sorted({f"{r['root_core_chords']:g}" for r in rows})) + " chord"
        " (tip vortex: 0.1 chord).",
        *[line for text in sorted({_sequencing_text(r) for r in rows}) for line in textwrap.wrap(text, 100)],
        "march: the change of the wake marched in time at the start over its last revolution, RMS/R",
        "(helidyn.wake.marching; '-' for none): small where the flow settles to a periodic wake.",
        "rev: the march's revolution the solve started from (a later one where the solve from an",
        "earlier one failed).",
        "relax, its RMS: relaxation iterations before the pseudo-transient continuation and their last",
        "RMS(dr)/R. RMS, dGamma: the converged wake's RMS(dr)/R of one predictor-corrector pass and",
        "largest relative change of the bound circulation, evaluated afresh.",
        "time: the wake solution. lambda0, PP: the wake's mean inflow and the trim's Pitt-Peters lambda0.",
        "kx: lambda1c / lambda0; Drees: Drees's k_x (1949) at the wake's total inflow ratio.",
        "CT: the rotor thrust coefficient with the wake's inflow.",
    ]
    pages = text_pages("Free wake with the physical core: convergence", lines)
    marched = [row for row in rows if row["march"].size]
    fig, axes = plt.subplots(4 if marched else 3, 1, figsize=A4, layout="constrained")
    for row in rows:
        label = f"{row['aircraft']} mu {row['mu']:.2f}, {row['dpsi_deg']:g} deg {row['free_turns']}+{row['far_turns']}"
        style = "-" if not row.get("failure") else ":"
        marker = "o" if row["history"].size < 5 else None  # a sequenced wake relaxes once: a point, not a line
        axes[0].semilogy(np.arange(1, row["history"].size + 1), row["history"], style, lw=0.8, marker=marker,
                         label=label)
    axes[0].axhline(1e-4, color="k", lw=0.6, ls="--")
    axes[0].set(xlabel="relaxation iteration (all circulation passes)", ylabel="RMS(dr)/R",
                title="Relaxation before the continuation (dotted: not converged)")
    axes[0].legend(fontsize=7, ncols=2)
    for (aircraft, dpsi, free, far), group in _by_aircraft_and_grid(rows).items():
        done = [r for r in group if not r.get("failure")]
        mu = [r["mu"] for r in done]
        label = f"{aircraft} {dpsi:g} deg, {free}+{far} turns"
        axes[1].plot(mu, [r["lambda0"] / r["lambda0_pp"] for r in done], "o-", label=label)
        forward = [r for r in done if r["mu"] > 0.0]
        axes[2].plot([r["mu"] for r in forward], [r["kx"] for r in forward], "o-", label=label)
    drees = {}
    for row in rows:
        if not row.get("failure") and row["mu"] > 0.0:
            drees.setdefault(row["aircraft"], {}).setdefault(row["mu"], row["kx_drees"])
    for (aircraft, by_mu), marker in zip(drees.items(), "+x*"):
        axes[2].plot(sorted(by_mu), [by_mu[m] for m in sorted(by_mu)], f"k{marker}:",
                     label=f"Drees (1949), {aircraft}" if len(drees) > 1 else "Drees (1949)")
    axes[1].axhline(1.0, color="k", lw=0.6)
    axes[1].set(xlabel="advance ratio mu", ylabel="lambda0 / Pitt-Peters lambda0",
                title="Mean inflow of the converged wakes")
    axes[2].set(xlabel="advance ratio mu", ylabel="k_x = lambda1c / lambda0", title="Longitudinal inflow gradient")
    for ax in axes[1:3]:
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    if marched:
        _draw_marches(axes[3], marched)
    return pages + [fig]


def _draw_marches(ax, rows: list[dict]) -> None:
    """The marched wakes' change per revolution (dotted: the solve failed)."""
    for row in rows:
        label = f"{row['aircraft']} mu {row['mu']:.2f}, {row['dpsi_deg']:g} deg"
        ax.semilogy(np.arange(1, row["march"].size + 1), row["march"], "-" if not row.get("failure") else ":",
                    lw=0.8, label=label)
    lowest = min(float(np.min(row["march"])) for row in rows)
    ax.set_ylim(bottom=min(1e-6, lowest / 100.0))  # room below the settled marches for the legend
    ax.set(xlabel="revolution marched in time", ylabel="change per revolution, RMS(dr)/R",
           title="Wake marched in time at the start (dotted: the solve did not converge)")
    ax.legend(fontsize=7, ncols=3, loc="lower right")
    ax.grid(alpha=0.3)


def _by_aircraft_and_grid(rows):
    out = {}
    for row in rows:
        out.setdefault((row["aircraft"], row["dpsi_deg"], row["free_turns"], row["far_turns"]), []).append(row)
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--aircraft", default="uh60a", help="comma-separated built-in aircraft (default uh60a)")
    parser.add_argument("--mu", default="0,0.05,0.1,0.15,0.2,0.3,0.35", help="advance ratios (0: hover)")
    parser.add_argument("--grids", default="15:2:2,10:2:2", help="dpsi:free:far, comma-separated")
    parser.add_argument("--merging", action=argparse.BooleanOptionalAction, default=True,
                        help="vortex merging (default on); --no-merging for the wake without it")
    parser.add_argument("--continuation", type=float, default=None, metavar="CHORDS",
                        help="start core of a core continuation [chords] (default none)")
    parser.add_argument("--far-wake", choices=("trailer", "tip"), default="trailer",
                        help="far wake convected with each trailer's own end velocity (default) or the tip vortex's")
    parser.add_argument("--coarse", type=float, default=None, metavar="DEG",
                        help="start finer grids from the wake solved on this grid [deg] (default: from the helix)")
    parser.add_argument("--root-core", type=float, default=0.5, metavar="CHORDS",
                        help="initial core of the root vortex [chords] (default 0.5)")
    parser.add_argument("--march", type=int, default=30, metavar="REVS",
                        help="start from the wake marched in time this many revolutions where it does not settle (default 30; "
                             "0: the helix)")
    parser.add_argument("--march-settle", type=int, default=90, metavar="REVS",
                        help="march on up to this many revolutions while the wake may settle (default 90)")
    parser.add_argument("--march-retry", type=int, default=15, metavar="REVS",
                        help="where a solve fails, start again from every this many revolutions later (default 15; "
                             "0: one start)")
    parser.add_argument("--smoke", action="store_true", help="one case (UH-60A, mu 0.2, 15 deg, 1 free turn)")
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "reports")
    args = parser.parse_args(argv)
    if args.smoke:
        args.aircraft, args.mu, args.grids = "uh60a", "0.2", "15:1:2"
    try:
        mus = _floats(args.mu, "--mu")
        if not all(0.0 <= mu < 1.0 for mu in mus):
            raise ValueError(f"--mu: advance ratios in [0, 1) (0: hover); got {args.mu!r}")
        grids = _grids(args.grids)
        models = [Model(load_aircraft(name)) for name in args.aircraft.split(",")]
        if args.continuation is not None and not args.continuation > 0.1:
            raise ValueError(f"--continuation must exceed the physical core's 0.1 chord; got {args.continuation:g}")
        if args.coarse is not None and not args.coarse > 0.0:
            raise ValueError(f"--coarse must be a positive grid step [deg]; got {args.coarse:g}")
        if not args.root_core > 0.0:
            raise ValueError(f"--root-core must be a positive core radius [chords]; got {args.root_core:g}")
        if args.march < 0:
            raise ValueError(f"--march must be a number of revolutions >= 0; got {args.march}")
        if args.march_settle < args.march:
            raise ValueError(f"--march-settle must be at least --march ({args.march}); got {args.march_settle}")
        if args.march_retry < 0:
            raise ValueError(f"--march-retry must be a number of revolutions >= 0; got {args.march_retry}")
    except ValueError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    if not args.out.is_dir():
        print(f"error: --out {args.out} is not a directory", file=sys.stderr)
        return 2
    rows = []
    for model in models:
        for mu in mus:
            tr = trim(model, FlightCondition(speed=mu * model.omega * model.rotor.radius))
            for grid in grids:
                row = run_case(model, tr, mu, grid, args.merging, args.continuation, args.far_wake, args.coarse,
                               args.root_core, args.march, args.march_settle, args.march_retry or None)
                print(_line(row), flush=True)
                rows.append(row)
    path = args.out / "wake_convergence.csv"
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=COLUMNS)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: row.get(k, "") for k in COLUMNS})
    pages = write_pdf(args.out / "wake_convergence.pdf", figures(rows))
    print(f"wrote {path} and wake_convergence.pdf ({pages} pages)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
