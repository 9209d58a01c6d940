"""The `helidyn` command line.

    helidyn aircraft list
    helidyn aircraft show NAME|PATH [--modes N]
    helidyn trim --aircraft NAME|PATH --speed-kt V [--climb-fpm F] [--bank-deg B |
                 --turn-rate-dps R] [--altitude-ft H] [--inflow dynamic|uniform]
                 [--json FILE]
    helidyn linearize --aircraft NAME|PATH --speed-kt V [trim options]
                 [--azimuths N] [--free-wake [--coarse-wake] [--wake-model hybrid|relaxed|frozen]]
                 [--out model.npz|model.mat]
    helidyn modes model.npz|model.mat [--max-frequency W]
    helidyn design lqr|lqr-rsf|hinf --aircraft NAME|PATH --speed-kt V [--full] [--out design.npz]
    helidyn report [--aircraft uh60a] [--speeds-kt 0,40,80,120] [--wake-speeds-kt 0,80] [--out reports/uh60a.pdf]
                 [--quiet]
    helidyn sweep --aircraft NAME|PATH --speeds-kt 0:160:10 [--altitudes-ft 0,5000]
                 [--climb-fpm -500,0,500] [--turn-rates-dps 0] [--steps trim,linearize]
                 --out DIR [--workers N | --scheduler tcp://HOST:PORT] [--retry-failed]

Add --debug before the command to see a traceback instead of the one-line error.

SI units inside; the printed summary gives angles in degrees. Every failure the user
can cause ends with a one-line message on stderr and exit status 2, never a traceback;
files to be written (--out, --json) are checked before the work starts. An interrupt
(Ctrl-C) ends with one line and status 130, SIGTERM with one line and status 143, and
neither leaves a partly written file behind.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import signal
import sys
import warnings
from collections.abc import Sequence

from .aircraft import Aircraft, load_aircraft, shipped_aircraft
from .errors import HelidynError
from .files import atomic_path, check_output_path
from .physics.blade_modes import blade_modes
from .units import FOOT, FPM, HORSEPOWER, INCH, KNOT, POUND, RPM, STANDARD_GRAVITY

__all__ = ["main", "aircraft_summary"]


def _rows(title: str, rows: Sequence[tuple[str, str]]) -> list[str]:
    width = max(len(k) for k, _ in rows)
    return [title] + [f"  {k:<{width}}  {v}" for k, v in rows] + [""]


def aircraft_summary(aircraft: Aircraft, *, n_modes: int = 8) -> str:
    """A readable summary of an aircraft: geometry, derived quantities and modes.

    Parameters
    ----------
    aircraft : Aircraft
    n_modes : int
        Number of blade modes to list (0 for none), at 100% rotor speed.

    Returns
    -------
    str
        Several lines of text.
    """
    m = aircraft.mass
    mr = aircraft.main_rotor
    b = mr.blade
    tr = aircraft.tail_rotor
    out = [f"{aircraft.name}: {aircraft.description}", ""]
    out += _rows(
        "Mass",
        [
            ("mass", f"{m.mass:.1f} kg (weight {m.weight:.0f} N)"),
            ("Ixx Iyy Izz Ixz", f"{m.ixx:.0f} {m.iyy:.0f} {m.izz:.0f} {m.ixz:.0f} kg m^2"),
            ("cg (x y z)", "{:.3f} {:.3f} {:.3f} m".format(*m.cg)),
        ],
    )
    arm = [h - c for h, c in zip(mr.hub, m.cg)]
    out += _rows(
        "Main rotor",
        [
            ("blades, direction", f"{mr.n_blades}, {mr.direction} seen from above"),
            ("radius, omega", f"{mr.radius:.3f} m, {mr.omega:.2f} rad/s ({mr.omega / RPM:.1f} rpm)"),
            ("tip speed", f"{mr.tip_speed:.1f} m/s"),
            ("solidity", f"{mr.solidity:.4f}"),
            ("disk loading", f"{aircraft.disk_loading:.1f} N/m^2"),
            ("Lock number (ISA SL)", f"{aircraft.lock_number():.2f}"),
            ("root", f"{b.root.kind} at {b.root.radius:.3f} m (e/R = {b.root.radius / b.radius:.4f})"),
            ("flap spring", f"{b.root.flap_spring:.4g} N m/rad"),
            ("blade mass, I_beta", f"{b.mass:.1f} kg, {b.flap_inertia:.1f} kg m^2 about the root"),
            ("structure", f"{b.structure.kind}: {b.structure.source}"),
            ("shaft tilt", f"{math.degrees(mr.shaft_tilt):.2f} deg forward"),
            ("hub from cg (x y z)", "{:.3f} {:.3f} {:.3f} m".format(*arm)),
            ("airfoils", ", ".join(f"{s.airfoil} {s.r_start:.2f}-{s.r_end:.2f} m" for s in b.sections)),
        ],
    )
    out += _rows(
        "Tail rotor",
        [
            ("blades, radius", f"{tr.n_blades}, {tr.radius:.3f} m"),
            ("omega, tip speed", f"{tr.omega:.2f} rad/s, {tr.tip_speed:.1f} m/s"),
            ("solidity", f"{tr.solidity:.4f}"),
            ("cant, delta3", f"{math.degrees(tr.cant):.1f} deg, {math.degrees(tr.delta3):.1f} deg"),
            ("hub from cg (x y z)", "{:.3f} {:.3f} {:.3f} m".format(*(h - c for h, c in zip(tr.hub, m.cg)))),
        ],
    )
    surfaces = [
        (s.name, f"{s.area:.3f} m^2 at x = {s.position[0] - m.cg[0]:.3f} m from cg"
         + (", scheduled incidence" if s.schedule is not None else ""))
        for s in aircraft.empennage
    ]
    if surfaces:
        out += _rows("Empennage", surfaces)
    fus = aircraft.fuselage
    out += _rows("Fuselage", [("model", "GenHel tables" if fus.tables is not None else "Padfield polynomials")])
    if n_modes > 0:
        modes = blade_modes(b, mr.omega, n_modes=n_modes)
        out += _rows(
            f"Blade modes at 100% rotor speed ({mr.omega:.2f} rad/s)",
            [(name, f"{f:7.3f} /rev  {f * mr.omega:8.2f} rad/s") for name, f in zip(modes.names, modes.per_rev)],
        )
    return "\n".join(out).rstrip() + "\n"


def _loading_options(parser) -> None:
    parser.add_argument("--weight-lb", type=float, help="gross weight [lb] (default: the aircraft file's)")
    parser.add_argument("--cg-fs-in", type=float,
                        help="c.g. fuselage station [in] (files in FS/BL/WL axes, e.g. the UH-60A)")
    parser.add_argument("--cg-wl-in", type=float, help="c.g. water line [in] (files in FS/BL/WL axes)")


def _loaded_aircraft(args) -> Aircraft:
    """The aircraft of --aircraft at the loading of --weight-lb, --cg-fs-in, --cg-wl-in."""
    ac = load_aircraft(args.aircraft)
    for option, value in (("--weight-lb", args.weight_lb), ("--cg-fs-in", args.cg_fs_in),
                          ("--cg-wl-in", args.cg_wl_in)):
        if value is not None and not math.isfinite(value):
            raise HelidynError(f"{option} must be a finite number; got {value}")
    if args.weight_lb is not None and args.weight_lb <= 0.0:
        raise HelidynError(f"--weight-lb must be positive; got {args.weight_lb:g}")
    loading = _loading(args)
    if not loading:
        return ac
    try:
        return ac.with_loading(**loading)
    except HelidynError as exc:
        names = {"mass": "--weight-lb", "cg_station_in": "--cg-fs-in", "cg_waterline_in": "--cg-wl-in",
                          "cg must": "--cg-fs-in/--cg-wl-in: the c.g. must"}
        text = str(exc)
        for key, option in names.items():
            if text.startswith(key):
                text = option + text[len(key):]
                break
        raise HelidynError(text) from None


def _loading(args) -> dict:
    loading = {}
    if args.weight_lb is not None:
        loading["mass"] = args.weight_lb * POUND
    if args.cg_fs_in is not None:
        loading["cg_station_in"] = args.cg_fs_in
    if args.cg_wl_in is not None:
        loading["cg_waterline_in"] = args.cg_wl_in
    return loading


def _altitude(args) -> float:
    """The model's altitude [m] from --altitude-ft or --density-altitude-ft."""
    density_ft = getattr(args, "density_altitude_ft", None)
    feet = density_ft if density_ft is not None else args.altitude_ft
    option = "--density-altitude-ft" if density_ft is not None else "--altitude-ft"
    if not math.isfinite(feet) or not -500.0 <= feet * FOOT <= 20000.0:
        raise HelidynError(f"{option} must be within -1640 and 65616 ft (ISA -500 to 20000 m); got {feet:g}")
    return feet * FOOT


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="helidyn", description="Helicopter flight dynamics and control workbench.",
        epilog="example: helidyn report --aircraft uh60a --speeds-kt 0,40,80,120 --out reports/uh60a.pdf")
    parser.add_argument("--debug", action="store_true", help="show tracebacks instead of one-line errors")
    sub = parser.add_subparsers(dest="command", required=True)
    ac = sub.add_parser("aircraft", help="inspect aircraft files")
    acsub = ac.add_subparsers(dest="action", required=True)
    acsub.add_parser("list", help="list the shipped aircraft")
    show = acsub.add_parser("show", help="summarise an aircraft: geometry, derived quantities, blade modes")
    show.add_argument("aircraft", help="a shipped name (" + ", ".join(shipped_aircraft()) + ") or a TOML file path")
    show.add_argument("--modes", type=int, default=8, metavar="N", help="number of blade modes to list (default 8)")
    tr = sub.add_parser("trim", help="trim the aircraft by harmonic balance and print controls, attitudes, power")
    tr.add_argument("--aircraft", required=True, help="a shipped name or a TOML file path")
    tr.add_argument("--speed-kt", type=float, required=True, help="true airspeed [kt]")
    tr.add_argument("--climb-fpm", type=float, default=0.0, help="rate of climb [ft/min]")
    turn = tr.add_mutually_exclusive_group()
    turn.add_argument("--bank-deg", type=float, help="bank angle of a coordinated level turn [deg]")
    turn.add_argument("--turn-rate-dps", type=float, help="turn rate [deg/s], right positive")
    air = tr.add_mutually_exclusive_group()
    air.add_argument("--altitude-ft", type=float, default=0.0, help="ISA altitude [ft]")
    air.add_argument("--density-altitude-ft", type=float,
                     help="density altitude [ft] (a standard day at that altitude)")
    tr.add_argument("--inflow", choices=("dynamic", "uniform"), default="dynamic")
    _loading_options(tr)
    tr.add_argument("--zero-bank", action="store_true",
                    help="hold the roll attitude at zero and trim the sideslip (the ball centred in straight "
                         "flight) instead of holding zero sideslip")
    tr.add_argument("--json", metavar="FILE", help="also write the trim to FILE (JSON)")
    lin = sub.add_parser("linearize", help="trim, then linearize: averaged multiblade-coordinate model and eigenvalues")
    for action in tr._actions:
        if action.dest not in ("help", "json"):
            lin._add_action(action)
    lin.add_argument("--azimuths", type=int, default=4, help="azimuths over one blade passage (default 4)")
    lin.add_argument("--out", metavar="FILE", help="write the linear model to FILE (.npz or .mat)")
    lin.add_argument("--free-wake", action="store_true",
                     help="trim with the free-vortex wake first (helidyn.trim_with_wake): hover on the 10 deg, "
                          "4-turn grid, forward flight on the 15 deg grid: from mu = 0.18 with the physical core "
                          "(2 free + 2 far turns), below with a numerical wake core of one chord (two below "
                          "mu = 0.12) on 3 turns (helidyn.wake.trim_wake_options)")
    lin.add_argument("--coarse-wake", action="store_true", help="with --free-wake in hover: 15 deg, 3 turns")
    lin.add_argument("--wake-model", choices=("hybrid", "relaxed", "frozen"), default="hybrid",
                     help="with --free-wake: 'hybrid' (default; Pitt-Peters states with the wake's frozen inflow and "
                          "rate distortion), or the thesis's model without inflow states, the wake 'relaxed' at every "
                          "perturbation or with its geometry 'frozen' (linearize(..., inflow='free_wake'))")
    md = sub.add_parser("modes", help="named modal table of a saved linear model",
                        epilog="example: helidyn modes uh60a_80kt.npz --max-frequency 20")
    md.add_argument("model", help="a linear model written by `helidyn linearize --out` (.npz or .mat)")
    md.add_argument("--max-frequency", type=float, default=60.0, help="list modes up to this |λ| [rad/s]")
    ds = sub.add_parser("design", help="trim, linearize, reduce and design an LQR, an LQR with rotor-state feedback "
                                       "or an H-infinity controller",
                        epilog="example: helidyn design lqr --aircraft uh60a --speed-kt 80 --out lqr80.npz")
    ds.add_argument("kind", choices=("lqr", "lqr-rsf", "hinf"),
                    help="lqr: on the rigid-body model with the heading; lqr-rsf: also measuring the first flap "
                         "mode's coning and tilt (helidyn.analysis.rotor_state_feedback); hinf: mixed sensitivity")
    for action in tr._actions:
        if action.dest not in ("help", "json"):
            ds._add_action(action)
    ds.add_argument("--full", action="store_true", help="design on the full model instead of the reduced "
                    "rigid-body model (LQR only)")
    ds.add_argument("--method", choices=("slycot", "lmi"), default="slycot",
                    help="H-infinity solver: slycot (output feedback, default) or lmi (state feedback, cvxpy)")
    ds.add_argument("--out", metavar="FILE", help="write the gains and closed-loop eigenvalues to FILE (.npz)")
    rp = sub.add_parser("report", help="run the pipeline over a speed sweep and write a PDF report",
                        epilog="example: helidyn report --aircraft uh60a --speeds-kt 0,40,80,120 "
                               "--out reports/uh60a.pdf")
    rp.add_argument("--aircraft", default="uh60a", help="a shipped name or a TOML file path (default uh60a)")
    rp.add_argument("--speeds-kt", default="0,40,80,120", help="comma-separated airspeeds [kt]")
    rp.add_argument("--inflow", choices=("dynamic", "uniform"), default="dynamic")
    rp.add_argument("--density-altitude-ft", type=float, default=0.0,
                    help="density altitude [ft] (a standard day at that altitude; default sea level)")
    _loading_options(rp)
    rp.add_argument("--wake-speeds-kt", default=None,
                    help="comma-separated speeds, among --speeds-kt, of the free-wake pages (default hover and the "
                         "speed nearest 80 kt; each adds about 5 minutes)")
    rp.add_argument("--out", default="reports/uh60a.pdf", help="PDF to write (default reports/uh60a.pdf)")
    rp.add_argument("--quiet", action="store_true", help="no progress bar")
    sw = sub.add_parser("sweep", help="trim and linearize over a grid of conditions in parallel, kept in a store",
                        epilog="example: helidyn sweep --aircraft uh60a --speeds-kt 0:160:10 --altitudes-ft 0,5000 "
                               "--climb-fpm -500,0,500 --out runs/uh60a --workers 2. Values: comma-separated numbers "
                               "or ranges START:STOP:STEP (STOP included). Writes DIR/store (rerun to compute only "
                               "what is missing), DIR/points.csv and DIR/linear.npz, DIR/linear.mat.")
    # values such as -500,0,500 or -10:10:5 are values, not options (argparse's own test
    # accepts only plain negative numbers)
    sw._negative_number_matcher = re.compile(r"^-\d[\d.,:eE+-]*$")
    sw.add_argument("--aircraft", required=True, help="a shipped name or a TOML file path")
    sw.add_argument("--speeds-kt", required=True, help="true airspeeds [kt], e.g. 0:160:10")
    sw.add_argument("--altitudes-ft", default="0", help="ISA altitudes [ft] (default 0)")
    sw.add_argument("--climb-fpm", default="0", help="rates of climb [ft/min] (default 0)")
    sw.add_argument("--turn-rates-dps", default="0", help="turn rates [deg/s], right positive (default 0)")
    sw.add_argument("--inflow", choices=("dynamic", "uniform"), default="dynamic")
    sw.add_argument("--steps", default="trim,linearize", help="trim or trim,linearize (default)")
    sw.add_argument("--out", required=True, metavar="DIR", help="directory for the store, the table and the models")
    where = sw.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, help="local worker processes (default: the machine's cores)")
    where.add_argument("--scheduler", metavar="ADDRESS", help="a dask scheduler, e.g. tcp://10.0.0.5:8786 "
                       "(needs the dask extra)")
    sw.add_argument("--retry-failed", action="store_true", help="compute again the points recorded as failed")
    sw.add_argument("--quiet", action="store_true", help="no progress bar")
    return parser


def _grid_values(option: str, text: str) -> list[float]:
    """Numbers and inclusive ranges START:STOP:STEP, comma-separated (user units)."""
    values = []
    for item in (t.strip() for t in text.split(",")):
        if not item:
            continue
        try:
            parts = [float(p) for p in item.split(":")]
        except ValueError:
            raise HelidynError(f"{option} takes numbers or ranges START:STOP:STEP; got {item!r}") from None
        if len(parts) == 1:
            values.append(parts[0])
        elif len(parts) == 3:
            start, stop, step = parts
            n = (stop - start) / step if step != 0 else -1.0
            if not step > 0 or n < 0 or abs(n - round(n)) > 1e-9 * max(1.0, abs(n)):
                raise HelidynError(f"{option}: range {item!r} needs a positive STEP that reaches STOP from START")
            values += [start + i * step for i in range(int(round(n)) + 1)]
        else:
            raise HelidynError(f"{option} takes numbers or ranges START:STOP:STEP; got {item!r}")
    if not values:
        raise HelidynError(f"{option} is empty")
    if len(set(values)) != len(values):
        raise HelidynError(f"{option} holds a value twice: {text!r}")
    return values


def _writable_directory(option: str, path: str) -> str:
    """Create `path` if needed and check that files can be written there, before any work."""
    import os
    import tempfile

    if os.path.exists(path) and not os.path.isdir(path):
        raise HelidynError(f"{option} {path} is a file; expected a directory")
    try:
        os.makedirs(path, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as exc:
        raise HelidynError(f"{option} {path} cannot be created or written: {exc.strerror or exc}") from None
    return path


def _sweep_command(args) -> str:
    import os

    from .store import ResultStore
    from .sweep import Grid, _resolve_steps, sweep

    speeds = _grid_values("--speeds-kt", args.speeds_kt)
    if min(speeds) < 0:
        raise HelidynError(f"--speeds-kt must be >= 0; got {min(speeds):g}")
    grid = Grid(speeds=[v * KNOT for v in speeds],
                altitudes=[h * FOOT for h in _grid_values("--altitudes-ft", args.altitudes_ft)],
                climb_rates=[c * FPM for c in _grid_values("--climb-fpm", args.climb_fpm)],
                turn_rates=[math.radians(r) for r in _grid_values("--turn-rates-dps", args.turn_rates_dps)])
    steps = _resolve_steps(tuple(s.strip() for s in args.steps.split(",") if s.strip()))
    if args.workers is not None and args.workers < 1:
        raise HelidynError(f"--workers must be at least 1; got {args.workers}")
    out = _writable_directory("--out", args.out)
    aircraft = load_aircraft(args.aircraft)
    store = ResultStore(os.path.join(out, "store"))
    client = None
    if args.scheduler:
        try:
            from dask.distributed import Client
        except ImportError:
            raise HelidynError("--scheduler needs dask.distributed: pip install 'helidyn[dask]'") from None
        try:
            client = Client(args.scheduler, timeout=30)
        except (OSError, TimeoutError, ValueError) as exc:
            raise HelidynError(f"--scheduler {args.scheduler}: cannot connect: {exc}") from None
    try:
        result = sweep(aircraft, grid, steps=steps, store=store, model_options={"inflow": args.inflow},
                       **({"executor": client} if client is not None else {"workers": args.workers}),
                       retry_failed=args.retry_failed, progress=not args.quiet)
    finally:
        if client is not None:
            client.close()
    written = [os.path.join(out, "points.csv")]
    result.write_csv(written[0])
    if any(p.linear is not None for p in result):
        for name in ("linear.npz", "linear.mat"):
            written.append(os.path.join(out, name))
            result.save_linear(written[-1])
    return result.summary() + "\n" + f"wrote {', '.join(written)} (store: {store.root})\n"


def _modes_command(args) -> str:
    import os

    from .analysis.modes import modes
    from .linearize import LinearModel

    if not os.path.exists(args.model):
        raise HelidynError(f"no such linear model file: {args.model} (write one with `helidyn linearize --out`)")
    _check_finite("--max-frequency", args.max_frequency, positive=True)
    lin = LinearModel.load(args.model)  # a ModelFileError names the file and what is wrong with it
    head = f"Modes of {lin.aircraft or args.model} at {lin.speed / KNOT:.4g} kt ({len(lin.states)} states)"
    return head + "\n" + modes(lin).table(max_frequency=args.max_frequency) + "\n"


def _design_command(args) -> str:
    import numpy as np

    from .analysis.reduction import reduce
    from .analysis.rotor_state_feedback import design_rotor_state_feedback
    from .analysis.synthesis import design_hinf, design_lqr, evaluate
    from .linearize import linearize

    args.json = None
    if args.kind != "lqr" and args.full:
        raise HelidynError("--full is for LQR only; H-infinity designs use the 8-state model, rotor-state feedback "
                           "the 14-state one")
    if args.out:
        check_output_path(args.out, suffixes=(".npz",), name="--out")
    model, result, _ = _trim(args)
    full = linearize(model, result, compare=False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            if args.kind == "lqr":
                plant = full if args.full else reduce(full, keep="rigid_body_with_heading")
                design = design_lqr(plant)
            elif args.kind == "lqr-rsf":
                design = design_rotor_state_feedback(full)
            else:
                design = design_hinf(reduce(full), method=args.method)
        except RuntimeError as exc:
            raise HelidynError(str(exc)) from None
        poles = np.asarray(evaluate(design, full).poles())
    rows = [("controller", f"{design.kind}, {design.controller.nstates} states, measures "
                           f"{', '.join(design.feedback_states)}"),
            ("tracked", ", ".join(design.tracked))]
    if np.isfinite(design.gamma):
        rows.append(("gamma", f"{design.gamma:.4g}"))
    for name, gm, pm in zip(design.inputs, design.margins.gain_margin, design.margins.phase_margin):
        rows.append((f"margins {name}", f"gain {gm:6.1f} dB  phase {pm:6.1f} deg"))
    rows.append(("design model", f"{len(design.plant.states)} states, slowest closed-loop root "
                                 f"{design.closed_loop_eigenvalues.real.max():.4f} 1/s"))
    heading = np.abs(poles) < 1e-9  # the ψ integrator, when the design model leaves it out
    unstable = poles[(poles.real > 0) & ~heading]
    state = ("stable" + (" (the heading integrator neutral)" if heading.any() else "") if unstable.size == 0
             else f"UNSTABLE: {', '.join(f'{p:.3g}' for p in unstable[:4])}")
    rows.append(("full model", f"{len(full.states)} states, {state}"))
    if args.out:
        with atomic_path(args.out) as tmp, open(tmp, "wb") as f:  # a file object: savez adds no suffix
            np.savez(f, K=design.K, closed_loop_eigenvalues=design.closed_loop_eigenvalues, full_model_poles=poles,
                     feedback_states=np.array(design.feedback_states), inputs=np.array(design.inputs),
                     gamma=design.gamma)
    title = (f"{'LQR with rotor-state feedback' if args.kind == 'lqr-rsf' else args.kind.upper()} design for "
             f"{model.aircraft.name} at {args.speed_kt:g} kt")
    return "\n".join(_rows(title, rows)).rstrip() + "\n"


def _report_command(args) -> str:
    from .report import build_report

    try:
        speeds = [float(s) for s in args.speeds_kt.split(",") if s.strip()]
    except ValueError:
        raise HelidynError(f"--speeds-kt must be comma-separated numbers; got {args.speeds_kt!r}") from None
    if not all(math.isfinite(s) for s in speeds):
        raise HelidynError(f"--speeds-kt must be finite airspeeds [kt]; got {args.speeds_kt!r}")
    wake_speeds = None
    if args.wake_speeds_kt is not None:
        try:
            wake_speeds = [float(s) for s in args.wake_speeds_kt.split(",") if s.strip()]
        except ValueError:
            raise HelidynError(f"--wake-speeds-kt must be comma-separated numbers; got "
                               f"{args.wake_speeds_kt!r}") from None
        if any(s not in speeds for s in wake_speeds):
            raise HelidynError(f"--wake-speeds-kt must be among --speeds-kt ({args.speeds_kt}); got "
                               f"{args.wake_speeds_kt!r}")
    if not args.out.endswith(".pdf"):
        raise HelidynError(f"--out must end in .pdf; got {args.out}")
    altitude = _altitude(args)
    _loaded_aircraft(args)  # the loading checked before the long run
    check_output_path(args.out, suffixes=(".pdf",), name="--out", create_folder=True)
    try:
        res = build_report(args.aircraft, speeds_kt=speeds, out=args.out, inflow=args.inflow, altitude=altitude,
                           loading=_loading(args) or None, wake_speeds_kt=wake_speeds, progress=not args.quiet)
    except ValueError as exc:
        raise HelidynError(str(exc)) from None
    return f"wrote {res.path}: {res.pages} pages, {res.aircraft} at {', '.join(f'{s:g}' for s in res.speeds_kt)} kt\n"


def _linearize_command(args) -> str:
    from .linearize import linearize

    args.json = None
    if args.azimuths < 1:
        raise HelidynError(f"--azimuths must be at least 1; got {args.azimuths}")
    if args.coarse_wake and not args.free_wake:
        raise HelidynError("--coarse-wake needs --free-wake")
    if args.wake_model != "hybrid" and not args.free_wake:
        raise HelidynError("--wake-model needs --free-wake")
    if args.out:
        check_output_path(args.out, suffixes=(".npz", ".mat"), name="--out")
    model, result, _ = _trim(args)
    wake_line = ""
    if args.free_wake:
        from .wake import trim_wake_options
        from .wake.coupling import trim_with_wake
        from .wake.options import HOVER_ADVANCE_RATIO

        mu = result.condition.speed / (model.omega * model.rotor.radius)
        if mu > HOVER_ADVANCE_RATIO:
            options = trim_wake_options(model, result.condition.speed)
        else:
            options = {"dpsi": math.radians(15.0 if args.coarse_wake else 10.0), "turns": 3 if args.coarse_wake else 4}
        wt = trim_with_wake(model, result.condition, initial=result, progress=False,
                            rate_distortion=args.wake_model == "hybrid", **options)
        model, result = wt.model, (wt.trim if args.wake_model == "hybrid" else wt)
        wake_line = wt.summary() + "\n"
    if args.free_wake and args.wake_model != "hybrid":
        lin = linearize(model, result, azimuths=args.azimuths, inflow="free_wake", wake_geometry=args.wake_model)
    else:
        lin = linearize(model, result, azimuths=args.azimuths)
    if args.out:
        lin.save(args.out)
    lam = lin.eigenvalues()
    rows = []
    for ev in lam:
        wn = abs(ev)
        zeta = -ev.real / wn if wn > 0 else float("nan")
        rows.append((f"{ev.real:10.4f} {ev.imag:+10.4f}j", f"|λ| {wn:9.4f} rad/s  ζ {zeta:7.3f}"))
    head = (f"{wake_line}Linear model of {model.aircraft.name} at {args.speed_kt:g} kt ({lin.inflow_description}): "
            f"{len(lin.states)} states, "
            f"{args.azimuths} azimuths; central vs complex step {lin.method_difference:.1e}, periodicity "
            f"{lin.periodicity:.3f}")
    return "\n".join(_rows(head, rows)).rstrip() + "\n"


def _check_finite(option: str, value: float, *, positive: bool = False) -> None:
    if not math.isfinite(value) or (positive and value <= 0):
        raise HelidynError(f"{option} must be a finite number{' > 0' if positive else ''}; got {value}")


def _trim(args):
    from .model import Model
    from .trim import FlightCondition, trim

    for option in ("speed_kt", "climb_fpm", "bank_deg", "turn_rate_dps", "altitude_ft"):
        value = getattr(args, option, None)
        if value is not None:
            _check_finite("--" + option.replace("_", "-"), value)
    if args.bank_deg is not None and not abs(args.bank_deg) < 90.0:
        raise HelidynError(f"--bank-deg must be within ±90 deg; got {args.bank_deg}")
    speed = args.speed_kt * KNOT
    if speed < 0:
        raise HelidynError(f"--speed-kt must be >= 0; got {args.speed_kt}")
    climb_rate = args.climb_fpm * FPM
    if speed <= 0 and climb_rate != 0:
        raise HelidynError("a climb needs a forward speed in this model (--speed-kt > 0)")
    gamma = math.asin(max(-1.0, min(1.0, climb_rate / speed))) if speed > 0 else 0.0
    altitude = _altitude(args)
    turn_rate = math.radians(args.turn_rate_dps) if args.turn_rate_dps is not None else 0.0
    if args.bank_deg is not None:
        if speed <= 0:
            raise HelidynError("a coordinated turn needs --speed-kt > 0")
        turn_rate = STANDARD_GRAVITY * math.tan(math.radians(args.bank_deg)) / speed
    if args.zero_bank and (speed <= 0 or turn_rate != 0.0):
        raise HelidynError("--zero-bank is for straight flight with --speed-kt > 0 (no --bank-deg or --turn-rate-dps)")
    aircraft = _loaded_aircraft(args)
    try:
        cond = FlightCondition(speed=speed, climb_angle=gamma, turn_rate=turn_rate, altitude=altitude,
                               bank=0.0 if args.zero_bank else None)
        model = Model(aircraft, inflow=args.inflow, altitude=altitude)
    except ValueError as exc:
        raise HelidynError(str(exc)) from None
    return model, trim(model, cond), turn_rate


def _trim_command(args) -> str:
    if args.json:
        check_output_path(args.json, name="--json")
    model, result, turn_rate = _trim(args)
    cond = result.condition
    deg = math.degrees
    rows = [(k, f"{deg(v):8.3f} deg") for k, v in result.controls.items()]
    rows += [(k, f"{deg(v):8.3f} deg") for k, v in result.attitudes.items()]
    rows += [(k, f"{v:8.5f}") for k, v in result.inflow.items()]

    def kw_hp(watts):
        return f"{watts / 1e3:8.1f} kW ({watts / HORSEPOWER:.0f} hp)"

    rows += [("main-rotor power", kw_hp(result.power)), ("tail-rotor power", kw_hp(result.tail_rotor_power)),
             ("total shaft power", kw_hp(result.total_power))]
    if result.power_available is not None:
        used = result.total_power / result.power_available
        rows.append(("power available", kw_hp(result.power_available)
                     + ("  EXCEEDED" if result.over_power else f"  ({used:.0%} used)")))
    rows.append(("residual (scaled)", f"{result.residual_norm:.2e} after {result.iterations} evaluations"))
    m = model.aircraft.mass
    air = (f"density altitude {args.density_altitude_ft:g} ft" if args.density_altitude_ft is not None
           else f"{args.altitude_ft:g} ft")
    title = (f"Trim of {model.aircraft.name}: {args.speed_kt:g} kt, climb {args.climb_fpm:g} ft/min, "
             f"turn {deg(turn_rate):.2f} deg/s, {air}, {args.inflow} inflow, "
             f"{'zero bank' if cond.bank is not None else 'zero sideslip'}\n"
             f"  loading {m.mass / POUND:.0f} lb, c.g. FS {-m.cg[0] / INCH:.1f} BL {m.cg[1] / INCH:.1f} "
             f"WL {-m.cg[2] / INCH:.1f} in (x y z {m.cg[0]:.3f} {m.cg[1]:.3f} {m.cg[2]:.3f} m)")
    if args.json:
        condition = {k: getattr(cond, k) for k in ("speed", "climb_angle", "turn_rate", "altitude", "sideslip", "bank")}
        payload = {"aircraft": model.aircraft.name, "condition_si": condition, "inflow": args.inflow,
                   "mass_kg": m.mass, "cg_m": list(m.cg),
                   "harmonics": result.harmonics, "names": list(result.names), "x": result.x.tolist(),
                   "power_w": result.power, "tail_rotor_power_w": result.tail_rotor_power,
                   "total_power_w": result.total_power, "power_available_w": result.power_available,
                   "over_power": result.over_power, "residual_norm": result.residual_norm}
        with atomic_path(args.json) as tmp, open(tmp, "w") as f:
            f.write(json.dumps(payload, indent=2))
    return "\n".join(_rows(title, rows)).rstrip() + "\n"


class Terminated(BaseException):
    """Raised by the SIGTERM handler of `main`, so that files being written are
    removed on the way out (`helidyn.files.atomic_path`) as on any error."""


def _raise_terminated(signum, frame):
    raise Terminated()


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning as one line on stderr, without the source line Python would print."""
    print(f"helidyn: warning: {_one_line(message)}", file=sys.stderr if file is None else file)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (0, 2 for an error the user can
    fix, 1 for an unexpected one, 130 after Ctrl-C, 143 after SIGTERM). A warning is
    printed as one line (with ``--debug``, as Python prints it)."""
    args = _parser().parse_args(argv)
    try:
        previous = signal.signal(signal.SIGTERM, _raise_terminated)
    except ValueError:  # not the main thread: leave signals alone
        previous = None
    try:
        with warnings.catch_warnings():
            if not args.debug:
                warnings.showwarning = _show_warning
            return _run(args)
    except KeyboardInterrupt:
        if args.debug:
            raise
        print("helidyn: interrupted", file=sys.stderr)
        return 130
    except Terminated:
        if args.debug:
            raise
        print("helidyn: terminated (SIGTERM)", file=sys.stderr)
        return 143
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _run(args) -> int:
    try:
        if args.command == "aircraft" and args.action == "list":
            print("\n".join(shipped_aircraft()))
        elif args.command == "aircraft" and args.action == "show":
            if args.modes < 0:
                raise HelidynError(f"--modes must be 0 or more; got {args.modes}")
            print(aircraft_summary(load_aircraft(args.aircraft), n_modes=args.modes), end="")
        elif args.command == "trim":
            print(_trim_command(args), end="")
        elif args.command == "linearize":
            print(_linearize_command(args), end="")
        elif args.command == "modes":
            print(_modes_command(args), end="")
        elif args.command == "design":
            print(_design_command(args), end="")
        elif args.command == "report":
            print(_report_command(args), end="")
        elif args.command == "sweep":
            print(_sweep_command(args), end="")
    except (HelidynError, OSError) as exc:
        if args.debug:
            raise
        print(f"helidyn: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except Exception as exc:  # a failure helidyn did not foresee: one line, the traceback with --debug
        if args.debug:
            raise
        print(f"helidyn: unexpected error: {type(exc).__name__}: {_one_line(exc)} (`helidyn --debug ...` shows the "
              "traceback)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
