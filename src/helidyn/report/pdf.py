"""The helidyn report: trim, linear models, modes, responses, reduction, control, HQ.

`build_report` runs the pipeline for one aircraft over a list of airspeeds and writes a
multi-page PDF (matplotlib `PdfPages`, written atomically), every page A4 portrait. One
function computes each analysis (`_analyse` calls them in turn) and one draws each page
(`_figures` puts them in order). Pages:

1. title: aircraft, conditions, options, versions, date, contents (every page);
2. trim against speed: controls, attitudes, main-rotor power;
3. eigenvalues against speed, modes tracked and coloured by name;
4. modal tables (modes below 20 rad/s) at each speed (more than one page for long
   tables; the later pages move on);
5. Bode plots of the on-axis (p/θ1c, q/θ1s) and off-axis (q/θ1c, p/θ1s) responses;
6. nonlinear and linear responses to a lateral-cyclic doublet;
7. reduced models: frequency-response error of each method at each speed;
8. LQR attitude command: closed-loop response, nonlinear and linear;
9. H∞ mixed-sensitivity attitude design (SLICOT and LMI γ), on the full model;
10. H∞ loop shaping (Glover–McFarlane) at each speed: singular values of the plant G,
    the shaped plant Gs = W2 G W1 and the loop Gs K∞, ε, the steps on the full model;
11. the attitude designs compared at each speed (loop shaping with one and with two
    degrees of freedom, model following, H∞ mixed sensitivity, LQR): margins table,
    b_{P,K} against the ν-gap to the model with Keller's wake curvature
    (`WAKE_CURVATURE`, one more trim and linearization per speed), slowest roots, steps
    at the design speed;
12. the same designs on every inflow model (dynamic inflow, wake curvature, the free
    wake of page 17) where there is a free-wake model: off-axis ratios, slowest roots,
    b_{P,K} against the ν-gap to each;
13. the model-following loop-shaping design scheduled over airspeed
    (`helidyn.report.schedule`): frozen-parameter check, hover → 100 kt → hover on
    the nonlinear model (airspeed, attitude errors, controls);
14. ADS-33E-PRF bandwidth and phase delay of the bare airframe;
15. validation, in the Bo105's report only: its rigid-body eigenvalues against
    Padfield's Helisim (hover, 80 kt); in the UH-60A's only: trims against Sikorsky's
    GenHel and Xu, Zw, Mq against Hilbert;
16. inflow: Pitt–Peters against the free-vortex wake on the same trims (hover and the
    speed nearest μ = 0.2, Δψ = 15°, 3 turns, circulation loop on);
17. linear models with the free wake (at the free-wake speeds, two a page) against the
    dynamic-inflow ones: eigenvalue map, on-axis Bode plots overlaid, off-axis ratios,
    and the LQR design closed around the free-wake model;
18–19. the six inflow models side by side, a page each free-wake speed
    (`helidyn.report.inflow_models`: dynamic inflow, K_R, the hybrid of page 17, the
    thesis's free-wake model re-relaxed and with its geometry frozen, the
    wake-identified finite-state model): eigenvalue map, on- and off-axis rate
    responses overlaid, signed off-axis ratios at 1 s.

The free-wake speeds (`wake_speeds_kt`) are hover and the speed nearest 80 kt by
default (`default_wake_speeds`); ``wake_speeds_kt=(0, 40, 80, 120)`` (``helidyn report
--wake-speeds-kt 0,40,80,120``) gives the whole comparison of the thesis's inflow
models, pages 12, 17 and 18 on with those speeds, at about 5 minutes more a speed on two
cores (the UH-60A: 23 pages in 18 minutes, against 6.6 minutes for the default 19).

`outside_page` and `small_type` check a page: what reaches outside it, what is set in
type below `MIN_FONTSIZE`.
"""
from __future__ import annotations

import dataclasses
import datetime
import math
import os
import warnings
from dataclasses import dataclass

import numpy as np

from ..errors import ReportError, ScheduleBreakpointWarning
from ..units import INCH, KNOT, POUND
from .figures import bode as _bode, plot_off_axis_bars
from .inflow_models import inflow_models, inflow_models_page
from .layout import A4, MIN_FONTSIZE, _frequency_axis, _page, _suptitle, _wrap, text_page
from .schedule import schedule_analysis, schedule_page

__all__ = ["ReportResult", "build_report", "default_wake_speeds", "write_pdf", "text_page", "contents", "outside_page",
           "small_type"]

DEG = 180.0 / math.pi


@dataclass(frozen=True)
class ReportResult:
    """What a report contains.

    Attributes
    ----------
    path : str
        The PDF written.
    pages : int
    aircraft : str
    speeds_kt : tuple of float
    linear_models : tuple of LinearModel
        One per speed.
    """

    path: str
    pages: int
    aircraft: str
    speeds_kt: tuple[float, ...]
    linear_models: tuple


def _versions() -> str:
    from importlib.metadata import PackageNotFoundError, version

    out = []
    for pkg in ("helidyn", "numpy", "scipy", "control", "slycot", "cvxpy", "matplotlib", "numba"):
        try:
            out.append(f"{pkg} {version(pkg)}")
        except PackageNotFoundError:
            out.append(f"{pkg} (not installed)")
    return ", ".join(out)


def outside_page(fig, *, tolerance: float = 1.0) -> list:
    """What of a figure reaches outside the page by more than `tolerance` points, laid
    out as in the PDF: its texts (page title included), its legends and each axes with
    its title, labels and tick labels.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    tolerance : float
        [pt].

    Returns
    -------
    list of str
        What does not fit, by its text or its axes' title (empty: nothing clipped).
    """
    fig.canvas.draw()  # lays the figure out as savefig does
    renderer = fig.canvas.get_renderer()
    box = fig.bbox
    tol = tolerance * fig.dpi / 72.0

    def out(extent) -> bool:
        return (extent.x0 < box.x0 - tol or extent.x1 > box.x1 + tol or extent.y0 < box.y0 - tol
                or extent.y1 > box.y1 + tol)

    found = []
    texts = list(fig.texts)
    title = getattr(fig, "_suptitle", None)
    if title is not None and all(t is not title for t in texts):
        texts.append(title)
    for t in texts:
        if t.get_visible() and t.get_text().strip() and out(t.get_window_extent(renderer)):
            found.append(t.get_text())
    for leg in fig.legends:
        if out(leg.get_window_extent(renderer)):
            found.append("figure legend")
    for ax in fig.axes:
        if ax.get_visible() and out(ax.get_tightbbox(renderer)):
            found.append(f"axes {ax.get_title() or ax.get_ylabel() or ax.get_xlabel() or '(untitled)'!r}")
    return found


def small_type(fig, *, smallest: float = MIN_FONTSIZE) -> list:
    """The texts of a figure set in type smaller than `smallest` [pt] (at the figure's
    size, A4 for a report page)."""
    from matplotlib.text import Text

    return [t.get_text() for t in fig.findobj(Text)
            if t.get_visible() and t.get_text().strip() and t.get_fontsize() < smallest - 1e-9]


def _has_content(fig) -> bool:
    """A figure shows something: a text, or an axes with data (lines, patches,
    collections, images or texts)."""
    if fig.texts:
        return True
    for ax in fig.axes:
        if ax.lines or ax.patches or ax.collections or ax.images or ax.texts or ax.tables:
            return True
    return False


def write_pdf(path, figures) -> int:
    """Write matplotlib figures as the pages of one PDF, atomically, and close them.

    Parameters
    ----------
    path : str or path-like
        The PDF (its folder is created).
    figures : sequence of matplotlib.figure.Figure

    Returns
    -------
    int
        Pages written.

    Raises
    ------
    ReportError
        If a figure is empty (nothing drawn): the PDF is not written (a `ValueError`).
    """
    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_pdf import PdfPages

    from ..files import atomic_path

    figures = list(figures)
    empty = [i + 1 for i, f in enumerate(figures) if not _has_content(f)]
    if empty:
        for f in figures:
            plt.close(f)
        raise ReportError(f"pages {empty} of {os.fspath(path)} would be empty; nothing written")
    path = os.fspath(path)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with atomic_path(path) as tmp:
        with PdfPages(tmp) as pdf:
            for f in figures:
                pdf.savefig(f)
    for f in figures:
        plt.close(f)
    return len(figures)


def build_report(aircraft: str = "uh60a", *, speeds_kt=(0.0, 40.0, 80.0, 120.0), out: str = "reports/uh60a.pdf",
                 inflow: str = "dynamic", altitude: float = 0.0, loading: dict | None = None,
                 wake_speeds_kt=None, progress: bool = True) -> ReportResult:
    """Run trim, linearization and analysis at each speed and write the PDF report.

    Parameters
    ----------
    aircraft : str
        A shipped aircraft name or a TOML path. The validation page (rigid-body
        eigenvalues against Padfield's Helisim) is in the report of the Bo105 only.
    speeds_kt : sequence of float
        Airspeeds [kt], level flight.
    out : str
        PDF path (its folder is created).
    inflow : {"dynamic", "uniform"}
    altitude : float
        ISA altitude [m] (on a standard day, the density altitude).
    loading : dict, optional
        Keywords of `Aircraft.with_loading` (``mass``/``weight``, ``cg``,
        ``cg_station_in``, ``cg_waterline_in``, …); the title page shows the loading
        used.
    wake_speeds_kt : sequence of float, optional
        The speeds, among `speeds_kt`, of the free-wake pages (the trim with the wake,
        the six inflow models side by side, the designs on every inflow model); default
        `default_wake_speeds` (hover and the speed nearest 80 kt): each speed adds a
        trim with the wake, the six inflow models and the inflow-set designs, about 5
        minutes on two cores. Dynamic inflow only.
    progress : bool
        Show a progress bar (tqdm).

    Returns
    -------
    ReportResult

    Raises
    ------
    ReportError
        If `speeds_kt` is empty or has a negative speed, or `wake_speeds_kt` has a speed
        not in `speeds_kt` (a `ValueError`).
    OutputPathError
        If `out` does not end in .pdf, is a folder, or cannot be written (a
        `ValueError`), checked before the work.
    """
    import matplotlib

    matplotlib.use("Agg")
    from tqdm import tqdm

    from .. import Model, load_aircraft

    speeds_kt = tuple(float(s) for s in speeds_kt)
    if not speeds_kt or any(not 0 <= s < math.inf for s in speeds_kt):
        raise ReportError(f"speeds must be a non-empty list of airspeeds >= 0 kt; got {speeds_kt}")
    wake_speeds_kt = default_wake_speeds(speeds_kt) if wake_speeds_kt is None else tuple(map(float, wake_speeds_kt))
    if any(s not in speeds_kt for s in wake_speeds_kt):
        raise ReportError(f"wake_speeds_kt must be among the report's speeds {speeds_kt}; got {wake_speeds_kt}")
    from ..files import check_output_path

    check_output_path(out, suffixes=(".pdf",), name="out", create_folder=True)  # before minutes of work
    steps = (["model"] + [f"trim and linearize {s:g} kt" for s in speeds_kt]
             + ["responses", "control", "schedule", "pages"])
    bar = tqdm(total=len(steps), desc=f"report {aircraft}", disable=not progress)

    def step(label):
        bar.set_postfix_str(label)
        bar.update(1)

    ac = load_aircraft(aircraft)
    if loading:
        ac = ac.with_loading(**loading)
    model = Model(ac, inflow=inflow, altitude=altitude)
    step("model")
    with warnings.catch_warnings():  # the title page gives them (`_breakpoints`)
        warnings.simplefilter("ignore", ScheduleBreakpointWarning)
        results = _analyse(ac, model, speeds_kt, inflow, altitude, step, wake_speeds_kt)
    out = os.fspath(out)
    with matplotlib.rc_context({"figure.max_open_warning": 0}):  # every page is open until the PDF is written
        pages = write_pdf(out, _figures(results))
    step("pages")
    bar.close()
    return ReportResult(path=out, pages=pages, aircraft=ac.name, speeds_kt=speeds_kt, linear_models=tuple(results.lins))


# ---------------------------------------------------------------------------- analyses
@dataclass(frozen=True)
class _Results:
    """Everything the pages show.

    Attributes
    ----------
    ac : Aircraft
    model : Model
    inflow : str
    altitude : float
        [m].
    speeds_kt : tuple of float
    trims, lins, tables : list
        TrimResult, LinearModel and ModalTable at each speed.
    tracks : ModeTracks or None
        None for a single speed.
    k_mid : int
        The speed nearest 80 kt, of the time responses and the designs.
    doublet : _Doublet
    reductions : dict of float to dict of str to float
        Frequency-response error of each reduction method at each speed (NaN: failed).
    lqr : _Lqr
    hinf : _Hinf or str
        The H∞ design, or why it failed.
    inflow_cases : list
        InflowComparison, or a str saying why the wake did not converge.
    wake_linear : list of (float, WakeTrimResult or None, tuple or str)
        Speed [kt], the trim with the wake, and (LinearComparison, LQR poles or None,
        the free-wake LinearModel) or why the trim failed.
    bo105 : dict of float to ndarray or None
        Rigid-body eigenvalues [1/s] at Padfield's speeds [kt]; None but for the Bo105.
    genhel : (SweepResult, dict, dict) or None
        The UH-60A's trims at Ballin's loading and its Xu, Zw, Mq at Hilbert's speeds
        (`helidyn.analysis.genhel`); None but for the UH-60A.
    hq : list of (float, str, HQResult or Exception)
    loop_shaping : _LoopShaping or None
        The attitude designs at each speed (loop shaping with one and two degrees of
        freedom, H∞ mixed sensitivity, LQR).
    schedule : ScheduleResults or None
        The model-following loop-shaping design scheduled over airspeed
        (`helidyn.report.schedule`).
    breakpoints : dict of float to tuple of str
        The speeds whose trim sits on a breakpoint of a scheduled surface, each with what
        it means for the linear model (`_breakpoints`).
    """

    ac: object
    model: object
    inflow: str
    altitude: float
    speeds_kt: tuple
    trims: list
    lins: list
    tables: list
    tracks: object
    k_mid: int
    doublet: object
    reductions: dict
    lqr: object
    hinf: object
    inflow_cases: list
    wake_linear: list
    bo105: object
    hq: list
    genhel: object = None
    loop_shaping: object = None
    schedule: object = None
    breakpoints: dict = dataclasses.field(default_factory=dict)


@dataclass(frozen=True)
class _Doublet:
    """A lateral-cyclic doublet, nonlinear (`sim`, a SimulationResult) and linear (`xs`,
    shape (n_t, n_states), perturbations at `t`, [s]); `y0` the trim state."""

    amplitude: float
    width: float
    t: np.ndarray
    sim: object
    xs: np.ndarray
    y0: np.ndarray


@dataclass(frozen=True)
class _Lqr:
    """The LQR attitude design, its closed loop on the full model and its nonlinear
    response to a roll-attitude step of `cmd` [rad]."""

    design: object
    cl_full: object
    resp: object
    cmd: float


@dataclass(frozen=True)
class _Hinf:
    """The H∞ design, its LMI γ, its closed loop on the full model and the step
    responses of its first two tracked outputs (`steps`, at times `t` [s])."""

    design: object
    gamma_lmi: float
    cl_full: object
    t: np.ndarray
    steps: dict


def default_wake_speeds(speeds_kt) -> tuple:
    """The report's default free-wake speeds among `speeds_kt` [kt]: hover (if there) and
    the speed nearest 80 kt (if 60 kt or more)."""
    speeds_kt = tuple(float(s) for s in speeds_kt)
    near_80 = min(speeds_kt, key=lambda s: abs(s - 80.0))
    return tuple(dict.fromkeys((0.0,) * (0.0 in speeds_kt) + (near_80,) * (near_80 >= 60.0)))


def _analyse(ac, model, speeds_kt, inflow: str, altitude: float, step, wake_speeds_kt=None) -> _Results:
    """Run every analysis of the report; `step(label)` advances the progress bar; the
    free-wake pages at `wake_speeds_kt`."""
    from ..analysis.modes import modes, track_modes

    trims, lins = _trim_and_linearize(model, speeds_kt, altitude, step)
    tables = [modes(lin) for lin in lins]
    tracks = track_modes(lins) if len(lins) > 1 else None
    k_mid = int(np.argmin(np.abs(np.array(speeds_kt) - 80.0)))  # a mid-envelope case
    doublet = _doublet(model, trims[k_mid], lins[k_mid])
    step("responses")
    reductions = _reductions(speeds_kt, lins)
    lqr = _lqr(trims[k_mid], lins[k_mid])
    hinf = _hinf(lins[k_mid], lqr.cmd)
    dynamic = inflow == "dynamic"
    inflow_cases = _inflow_cases(model, speeds_kt, trims) if dynamic else []
    kr_models = _kr_models(ac, speeds_kt, trims, altitude) if dynamic else ({}, [])
    wake_linear = (_wake_linear(model, speeds_kt, trims, lins, lqr.design, k_mid, kr_models[0], wake_speeds_kt)
                   if dynamic else [])
    bo105 = _bo105_eigenvalues(ac) if _is_bo105(ac) else None
    genhel = _genhel(ac, inflow) if ac.name.lower() == "uh60a" else None
    hq = _handling(speeds_kt, lins)
    free_wake = {s: {label: lin for label, lin in ((HYBRID_LABEL, what[2]), (FREE_WAKE_LABEL,
                                                                             what[3].models.get("free wake")))
                     if lin is not None} for s, wt, what in wake_linear if wt is not None}
    loop_shaping = _loop_shaping(ac, speeds_kt, trims, lins, k_mid, lqr, hinf, inflow, free_wake, kr_models)
    step("control")
    schedule = schedule_analysis(model)
    step("schedule")
    return _Results(ac=ac, model=model, inflow=inflow, altitude=altitude, speeds_kt=speeds_kt, trims=trims,
                    lins=lins, tables=tables, tracks=tracks, k_mid=k_mid, doublet=doublet, reductions=reductions,
                    lqr=lqr, hinf=hinf, inflow_cases=inflow_cases, wake_linear=wake_linear, bo105=bo105, hq=hq,
                    genhel=genhel, loop_shaping=loop_shaping, schedule=schedule,
                    breakpoints=_breakpoints(model, speeds_kt, trims))


def _breakpoints(model, speeds_kt, trims) -> dict:
    """{kt: sentences} for each speed whose trim sits on a breakpoint of a scheduled
    surface (`helidyn.schedules`): there the linear model holds only within the
    breakpoint's rounding."""
    from ..schedules import describe, schedule_breakpoints

    out = {}
    for s, tr in zip(speeds_kt, trims):
        lines = tuple(describe(b) for b in schedule_breakpoints(model, tr) if b.on_breakpoint)
        if lines:
            out[s] = lines
    return out


def _genhel(ac, inflow: str):
    """The UH-60A at Ballin's loading, 0-150 kt, with helidyn's and with GenHel's
    interference model, and Xu, Zw, Mq at 1, 20, 40 kt at Hilbert's loading
    (`helidyn.analysis.genhel`), from the shipped file (the report's own loading aside):
    the arguments of `genhel_page`."""
    from ..analysis.genhel import ballin_model, hilbert_derivatives, hilbert_model, trim_sweep

    speeds = np.arange(0.0, 151.0, 10.0)
    sweep = trim_sweep(ballin_model(inflow=inflow), speeds)
    gi = trim_sweep(ballin_model(inflow=inflow, interference="genhel"), speeds)
    note = ("Quasi-static derivatives [1/s], residualised, Hilbert's loading (16,400 lb, FS 360.4 / WL 247.2), "
            "sea level")
    return (sweep, hilbert_derivatives(hilbert_model(inflow=inflow)),
            {"others": {"helidyn, GenHel's interference": gi}, "derivative_note": note})


def _trim_and_linearize(model, speeds_kt, altitude: float, step):
    """Level-flight trims and their averaged linear models at each speed [kt]."""
    from .. import FlightCondition, linearize, trim

    trims, lins = [], []
    for s in speeds_kt:
        tr = trim(model, FlightCondition(speed=s * KNOT, altitude=altitude))
        trims.append(tr)
        lins.append(linearize(model, tr, compare=False))
        step(f"{s:g} kt")
    return trims, lins


def _doublet(model, tr, lin) -> _Doublet:
    """1 deg lateral-cyclic doublet (0.5 s + 0.5 s from 0.2 s) over 3 s: the nonlinear
    model (RK4, 72 steps/rev) and the linear one (zero-order hold at the mid-step)."""
    import scipy.linalg

    from .. import state_at
    from ..simulate import Doublet, simulate

    y0, u0 = state_at(tr, 0.0)
    amp, width, t_end = math.radians(1.0), 0.5, 3.0
    t_eval = np.linspace(0.0, t_end, 301)
    shape = Doublet(amp, 0.2, width)
    sim = simulate(model, y0, u0, t_end, inputs={"theta_1c": shape}, method="rk4", steps_per_rev=72,
                   t_eval=t_eval)
    n = lin.A.shape[0]
    dt = t_eval[1] - t_eval[0]
    M = scipy.linalg.expm(np.block([[lin.A, lin.B[:, [1]]], [np.zeros((1, n + 1))]]) * dt)
    x = np.zeros(n)
    xs = [x]
    for t in t_eval[:-1]:
        x = M[:n, :n] @ x + M[:n, n] * shape(t + 0.5 * dt)
        xs.append(x)
    return _Doublet(amplitude=amp, width=width, t=t_eval, sim=sim, xs=np.array(xs), y0=y0)


def _reductions(speeds_kt, lins) -> dict:
    """Frequency-response error of each reduction method at each speed (NaN where the
    reduction fails)."""
    from ..analysis.reduction import reduce

    reductions = {}
    for s, lin in zip(speeds_kt, lins):
        row = {}
        for method, kw in (("residualize", {}), ("truncate", {}), ("modal", {}), ("balanced", {"order": 24})):
            try:
                row[method] = reduce(lin, method=method, **kw).error
            except Exception:  # noqa: BLE001 - a failed reduction is shown as missing
                row[method] = math.nan
        reductions[s] = row
    return reductions


def _lqr(tr, lin) -> _Lqr:
    """LQR attitude command on the 9-state rigid-body model, closed around the full
    model and around the nonlinear model (0.02 rad roll step, 4 s)."""
    from ..analysis.reduction import reduce
    from ..analysis.synthesis import design_lqr, evaluate, simulate_closed_loop

    design = design_lqr(reduce(lin, keep="rigid_body_with_heading"))
    cmd = 0.02
    resp = simulate_closed_loop(design, tr, lin, {"phi": cmd}, t_end=4.0)
    return _Lqr(design=design, cl_full=evaluate(design, lin), resp=resp, cmd=cmd)


def _hinf(lin, cmd: float):
    """H∞ mixed sensitivity (SLICOT, with the LMI check) on the 8-state model, closed
    around the full model: steps of `cmd` [rad] in its first two tracked outputs over
    6 s. A str saying why, if the synthesis fails."""
    import control

    from ..analysis.reduction import reduce
    from ..analysis.synthesis import design_hinf, evaluate

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            hinf = design_hinf(reduce(lin), method="slycot", lmi_check=True)
            cl = evaluate(hinf, lin)
            t = np.linspace(0.0, 6.0, 601)
            steps = {}
            for k, name in enumerate(hinf.tracked[:2]):
                u = np.zeros((len(hinf.tracked), t.size))
                u[k] = cmd
                r = control.forced_response(cl, T=t, U=u)
                steps[name] = r.outputs[list(cl.output_labels).index(name)]
        except RuntimeError as exc:  # reported on the page
            return str(exc)
    return _Hinf(design=hinf, gamma_lmi=hinf.gamma_output_feedback, cl_full=cl, t=t, steps=steps)


def _inflow_cases(model, speeds_kt, trims) -> list:
    """Pitt–Peters against the free-vortex wake on the same trims: hover (if in the
    sweep) and the speed nearest μ = 0.2 (if μ > 0.05); Δψ = 15°, 3 turns."""
    from ..analysis.compare import compare_inflow
    from ..wake import WakeConvergenceError

    mus = np.array(speeds_kt) * KNOT / (model.omega * model.rotor.radius)
    k_fwd = int(np.argmin(np.abs(mus - 0.2)))
    picks = [(0, {"far_turns": 1})] if speeds_kt[0] == 0.0 else []
    if mus[k_fwd] > 0.05:
        picks.append((k_fwd, {}))
    cases = []
    for k, extra in picks:
        try:
            cases.append(compare_inflow(model, trims[k], dpsi=math.radians(15.0), turns=3, **extra))
        except WakeConvergenceError as exc:
            rms = exc.rms_history[-1] if len(getattr(exc, "rms_history", [])) else float("nan")
            cases.append(f"{speeds_kt[k]:g} kt: the free wake did not converge (RMS {rms:.1e})")
    return cases


def _wake_linear(model, speeds_kt, trims, lins, design, k_mid: int, kr: dict | None = None,
                 wake_speeds_kt=None) -> list:
    """Linear models with the free wake (`trim_with_wake`, `trim_wake_options`) at
    `wake_speeds_kt` (default `default_wake_speeds`), against the dynamic-inflow ones;
    the LQR design closed around the free-wake model at the design speed; and the six
    inflow models of the condition (`helidyn.report.inflow_models`, with the K_R models
    `kr` {kt: LinearModel})."""
    from .. import linearize
    from ..analysis.compare import compare_linear
    from ..analysis.synthesis import evaluate
    from ..trim import TrimError
    from ..wake import WakeConvergenceError, trim_wake_options
    from ..wake.coupling import trim_with_wake

    wake_speeds_kt = default_wake_speeds(speeds_kt) if wake_speeds_kt is None else wake_speeds_kt
    rows = []
    for k in sorted({speeds_kt.index(s) for s in wake_speeds_kt}):  # each speed once, in sweep order
        options = trim_wake_options(model, speeds_kt[k] * KNOT)
        try:
            wt = trim_with_wake(model, trims[k].condition, initial=trims[k], progress=False, **options)
        except (WakeConvergenceError, TrimError) as exc:
            rows.append((speeds_kt[k], None, str(exc)[:300]))
            continue
        lin_w = linearize(wt.model, wt.trim, compare=False)  # as every linearization of the report
        poles = np.asarray(evaluate(design, lin_w).poles()) if k == k_mid else None
        six = inflow_models(speeds_kt[k], wt, lins[k], (kr or {}).get(speeds_kt[k]), lin_w)
        rows.append((speeds_kt[k], wt, (compare_linear(lins[k], lin_w, labels=("dynamic inflow", HYBRID_LABEL)), poles,
                                        lin_w, six)))
    return rows


def _kr_note(speed_kt: float) -> str:
    """What the report's wake-curvature model is at `speed_kt`."""
    note = f"dynamic + K_R: Keller's wake curvature, K_R = {WAKE_CURVATURE:g}"
    if speed_kt > GENHEL_WAKE_CURVATURE_LIMIT_KT:
        note += (f" (GenHel's UH-60A holds it only to {GENHEL_WAKE_CURVATURE_LIMIT_KT:g} kt: here a sensitivity "
                 "case)")
    return note


def _is_bo105(ac) -> bool:
    """The report's aircraft is the Bo105 (the one with Padfield's Helisim derivatives)."""
    return ac.name.lower() == "bo105"


def _bo105_eigenvalues(ac) -> dict:
    """Rigid-body eigenvalues [1/s] of the Bo105 (rotor and inflow residualised,
    velocities at the aircraft c.g.) at the speeds of `PADFIELD_BO105_HELISIM` [kt]."""
    from .. import FlightCondition, Model, linearize, trim
    from ..analysis.reduction import reduce
    from ..validation import PADFIELD_BO105_HELISIM

    bo_model = Model(ac)
    eigenvalues = {}
    for kt in PADFIELD_BO105_HELISIM:
        lin = linearize(bo_model, trim(bo_model, FlightCondition(speed=kt * KNOT)), compare=False)
        eigenvalues[kt] = np.linalg.eigvals(reduce(lin, reference="aircraft_cg").A)
    return eigenvalues


def _handling(speeds_kt, lins) -> list:
    """ADS-33E-PRF pitch and roll bandwidth and phase delay at each speed (the
    exception, where it fails)."""
    from ..analysis.handling import handling_qualities

    hq = []
    for s, lin in zip(speeds_kt, lins):
        for axis in ("pitch", "roll"):
            try:
                hq.append((s, axis, handling_qualities(lin, axis=axis)))
            except Exception as exc:  # noqa: BLE001 - reported on the page
                hq.append((s, axis, exc))
    return hq


#: Keller's wake-curvature factor K_R of the model the loop-shaping page measures the
#: designs' robustness against (GenHel's low-speed value; studies/loop_shaping_uh60a.py).
WAKE_CURVATURE = 1.5

#: Airspeed [kt] up to which GenHel's UH-60A schedule holds K_R = 1.5 (then linear to 0
#: at 40 kt and 0 beyond; J-GenHel H60_constants.jl @46deb43, KRsched/KRVsched): above
#: it the report's wake-curvature model is a sensitivity case, not GenHel's aircraft.
GENHEL_WAKE_CURVATURE_LIMIT_KT = 20.0

#: The attitude designs of the loop-shaping page, in the order shown.
_DESIGN_NAMES = ("loop shaping", "loop shaping 2-DOF", "loop shaping MF", "H∞ mixed sensitivity", "LQR",
                 "LQR rotor-state")
#: The LQR with rotor-state feedback (`helidyn.analysis.rotor_state_feedback`), also flown
#: on the nonlinear model at the design speed (page 11).
_ROTOR_STATE = _DESIGN_NAMES[-1]

#: The loop-shaping form whose steps the loop-shaping page draws: explicit model
#: following, the same feedback as the 1-DOF design (whose loops the page draws).
_KEPT_LOOP_SHAPING = "loop shaping MF"


#: Labels of the inflow models each design is closed around beside dynamic inflow: Keller's
#: wake curvature (`WAKE_CURVATURE`) and the free wake (`trim_with_wake`, hover and the
#: speed nearest 80 kt).
KR_LABEL, HYBRID_LABEL, FREE_WAKE_LABEL = "K_R", "hybrid", "free wake"

#: The model-following design whose crossover `design_for_models` chooses for every
#: inflow model of the speed (page 12 only, at the speeds with free-wake models).
_INFLOW_SET = "loop shaping MF, inflow set"


@dataclass(frozen=True)
class _AttitudeDesign:
    """One attitude design at one speed.

    Attributes
    ----------
    design : Design or str
        The design, or why the synthesis failed.
    metrics : DesignMetrics or None
        On the full dynamic-inflow model.
    b : float
        b_{P,K} on the design model.
    others : dict of str to DesignMetrics
        On the full model of each other inflow model there is at this speed
        (`KR_LABEL`, `HYBRID_LABEL`, `FREE_WAKE_LABEL`).
    gaps : dict of str to float
        δ_ν between the design model and each other inflow model, reduced, as the
        design's feedback sees them.
    blends : dict of str to BlendInterval
        At the speeds with free-wake models: the interval of α on which the design is
        stable on the full models' blend (1 − α) dynamic inflow + α (each other inflow
        model) (`blend_stability_interval`).
    """

    design: object
    metrics: object = None
    b: float = math.nan
    others: dict = dataclasses.field(default_factory=dict)
    gaps: dict = dataclasses.field(default_factory=dict)
    blends: dict = dataclasses.field(default_factory=dict)

    @property
    def slowest_kr(self) -> float:
        """Slowest closed-loop root on the full wake-curvature model [1/s] (NaN without it)."""
        m = self.others.get(KR_LABEL)
        return m.slowest_root if m is not None else math.nan

    @property
    def gap(self) -> float:
        """δ_ν to the reduced wake-curvature model (NaN without it)."""
        return self.gaps.get(KR_LABEL, math.nan)


@dataclass(frozen=True)
class _LoopShaping:
    """The loop-shaping page: the three attitude designs at each speed and the loop
    shaping's loops and steps.

    Attributes
    ----------
    designs : dict of (float, str) to _AttitudeDesign
        By speed [kt] and name (`_DESIGN_NAMES`, and `_INFLOW_SET` at the speeds with
        free-wake models); H∞ mixed sensitivity at the design speed only.
    sigma : dict of float to tuple
        Loop shaping at each speed: ω [rad/s] and the singular values of G (the cyclic
        to attitude plant with the inner loops), Gs = W2 G W1 and Gs K∞, each shape
        (n_ω, 2).
    t : ndarray
        Times of `steps` [s].
    steps : dict of (float, str) to dict
        On the full model, loop shaping (1-DOF and model following) at each speed and
        the other designs at the design speed: per command ("phi", "theta"), the
        attitudes (φ, θ) per unit command, shape (n_t, 2).
    nonlinear_steps : dict of str to tuple
        The model-following design around the nonlinear model at the design speed, per
        command: (t [s], attitudes (φ, θ) per unit command, shape (n_t, 2)); a str where
        the simulation failed.
    nonlinear_rotor_state : dict of str to tuple
        The same for the LQR with rotor-state feedback (`_ROTOR_STATE`).
    k_mid : int
        The design speed's index.
    kr_speeds : tuple of float
        Speeds with a wake-curvature model [kt].
    kr_open_loop : dict of float to float
        Largest real part of the full wake-curvature model's eigenvalues at each of
        `kr_speeds` [1/s] (the model itself may be unstable).
    note : str
        Which models the page uses, and what failed.
    elapsed : float
        Time the page's analysis took [s].
    """

    designs: dict
    sigma: dict
    t: np.ndarray
    steps: dict
    nonlinear_steps: dict
    k_mid: int
    kr_speeds: tuple
    note: str
    elapsed: float
    kr_open_loop: dict = dataclasses.field(default_factory=dict)
    nonlinear_rotor_state: dict = dataclasses.field(default_factory=dict)


def _singular_values(abcd, w: np.ndarray) -> np.ndarray:
    """Singular values of C (jωI − A)⁻¹ B + D at each ω, shape (n_ω, min(p, m))."""
    A, B, C, D = (np.asarray(x, float) for x in abcd)
    eye = np.eye(A.shape[0])
    G = np.array([C @ np.linalg.solve(1j * wk * eye - A, B) + D for wk in w])
    return np.linalg.svd(G, compute_uv=False)


def _attitude_steps(design, lin, t: np.ndarray) -> dict:
    """φ and θ per unit step of each attitude command of `design` closed around `lin`:
    {"phi": array, "theta": array}, each shape (n_t, 2) (columns φ, θ)."""
    import control

    from ..analysis.synthesis import evaluate

    cl = evaluate(design, lin)
    cmds, outs = list(cl.input_labels), list(cl.output_labels)
    per = {}
    for a in ("phi", "theta"):
        U = np.zeros((cl.ninputs, t.size))
        U[cmds.index(f"{a}_cmd")] = 1.0
        y = control.forced_response(cl, T=t, U=U).outputs
        per[a] = np.stack([y[outs.index("phi")], y[outs.index("theta")]], axis=1)
    return per


#: Step of the nonlinear checks on the loop-shaping page [rad] (small: the linear model's
#: range) and their length [s].
_NONLINEAR_STEP, _NONLINEAR_T_END = 0.02, 6.0


def _nonlinear_steps(design, trim_result, lin) -> dict:
    """`design` around the nonlinear model, a `_NONLINEAR_STEP` step of each attitude
    command: per command (t, attitudes (φ, θ) per unit command), or the reason it
    failed (a str)."""
    from ..analysis.closed_loop import simulate_closed_loop

    if isinstance(design, str):
        return {a: design for a in ("phi", "theta")}
    out = {}
    for a in ("phi", "theta"):
        try:
            r = simulate_closed_loop(design, trim_result, lin, {a: _NONLINEAR_STEP}, t_end=_NONLINEAR_T_END)
        except RuntimeError as exc:  # a diverged simulation is shown as such
            out[a] = str(exc)[:120]
            continue
        cols = [r.outputs.index("phi"), r.outputs.index("theta")]
        out[a] = (r.t, r.nonlinear[:, cols] / _NONLINEAR_STEP)
    return out


def _kr_models(ac, speeds_kt, trims, altitude: float) -> tuple[dict, list]:
    """{kt: LinearModel} with wake curvature `WAKE_CURVATURE`, trimmed from the
    dynamic-inflow trims; the speeds that failed, with why."""
    from .. import Model, linearize, trim
    from ..errors import HelidynError

    model = Model(ac, inflow="dynamic", altitude=altitude, wake_curvature=WAKE_CURVATURE)
    out, failed = {}, []
    for s, tr in zip(speeds_kt, trims):
        try:
            tr_kr = trim(model, tr.condition, initial=tr)
            out[s] = linearize(model, tr_kr, compare=False)
        except HelidynError as exc:
            failed.append(f"{s:g} kt: {exc}"[:120])
    return out, failed


def _loop_shaping(ac, speeds_kt, trims, lins, k_mid: int, lqr, hinf, inflow: str, free_wake: dict | None = None,
                  kr_models: tuple = ({}, [])) -> _LoopShaping:
    """Loop shaping (`design_loop_shaping`) and LQR at each speed and the H∞ mixed
    sensitivity at the design speed, on the reduced models, closed around the full ones
    and around the other inflow models: wake curvature (dynamic inflow only) at each
    speed and the free-wake models where `free_wake` ({kt: {label: LinearModel}}, the
    hybrid and the thesis's model) has them; the ν-gap
    to each beside b_{P,K}. The report's own LQR and H∞ designs are reused at the design
    speed (an H∞ synthesis at each speed would add several seconds a speed).
    `kr_models` is `_kr_models`' ({kt: LinearModel}, failures), built once for the
    report."""
    import time

    from ..analysis.design_metrics import blend_stability_interval, design_metrics, design_nu_gap, generalized_margin
    from ..analysis.loop_shaping import design_loop_shaping
    from ..analysis.model_set import design_for_models
    from ..analysis.reduction import reduce
    from ..analysis.rotor_state_feedback import design_rotor_state_feedback
    from ..analysis.synthesis import design_hinf, design_lqr

    start = time.perf_counter()
    kr, failed = kr_models
    w = np.logspace(-2, 2, 300)
    t = np.linspace(0.0, 6.0, 301)
    designs, sigma, steps = {}, {}, {}
    for k, (s, lin) in enumerate(zip(speeds_kt, lins)):
        red, red9 = reduce(lin), reduce(lin, keep="rigid_body_with_heading")
        mine = {"H∞ mixed sensitivity": None if isinstance(hinf, str) else hinf.design, "LQR": lqr.design}
        builds = {"loop shaping": lambda: design_loop_shaping(red),
                  "loop shaping 2-DOF": lambda: design_loop_shaping(red, degrees_of_freedom=2),
                  "loop shaping MF": lambda: design_loop_shaping(red, model_following=True),
                  "H∞ mixed sensitivity": lambda: design_hinf(red, method="slycot"),
                  "LQR": lambda: design_lqr(red9),
                  _ROTOR_STATE: lambda: design_rotor_state_feedback(lin)}
        wakes = tuple((free_wake or {}).get(s, {}).items())
        others = {label: full for label, full in ((KR_LABEL, kr.get(s)),) + wakes if full is not None}
        if wakes:  # every inflow model of the speed, K_R where GenHel has it
            model_set = {"dynamic inflow": lin} | {label: full for label, full in others.items()
                                                  if label != KR_LABEL or s <= GENHEL_WAKE_CURVATURE_LIMIT_KT}
            builds[_INFLOW_SET] = lambda: design_for_models(red, model_set).design
        reductions = {}

        def reduced(label, states):  # one reduction per model and design-model state set
            if (label, states) not in reductions:
                reductions[label, states] = reduce(others[label], keep=list(states))
            return reductions[label, states]

        for name in _DESIGN_NAMES + ((_INFLOW_SET,) if _INFLOW_SET in builds else ()):
            if name == "H∞ mixed sensitivity" and k != k_mid:
                continue  # SLICOT's synthesis takes seconds a speed: the report's own design only
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                try:
                    d = mine.get(name) if k == k_mid and mine.get(name) is not None else builds[name]()
                    m = design_metrics(d, lin)
                    b = generalized_margin(d)
                    on = {label: design_metrics(d, full) for label, full in others.items()}
                    # each other model reduced to the design model's states, as the feedback sees it
                    gaps = {label: design_nu_gap(d, d.plant, reduced(label, tuple(d.plant.states)))
                            for label in others}
                    # page 12's speeds only: about 0.4 s a design and model
                    blends = {label: blend_stability_interval(d, lin, full, points=_BLEND_POINTS)
                              for label, full in others.items()} if wakes else {}
                except (RuntimeError, ValueError) as exc:  # a failed synthesis or measure is shown as such
                    designs[s, name] = _AttitudeDesign(design=str(exc)[:120])
                    continue
            designs[s, name] = _AttitudeDesign(design=d, metrics=m, b=b, others=on, gaps=gaps, blends=blends)
        d = designs[s, "loop shaping"].design
        if isinstance(d, str):
            continue
        wt = d.weights
        kinf = tuple(wt["K_inf"][x] for x in "ABCD")
        shaped = tuple(wt["shaped"][x] for x in "ABCD")
        # the loop Gs K∞ (positive feedback; the sign does not change its singular values)
        As, Bs, Cs, _ = shaped
        Ak, Bk, Ck, Dk = kinf
        nk = Ak.shape[0]
        loop = (np.block([[As, Bs @ Ck], [np.zeros((nk, As.shape[0])), Ak]]), np.vstack([Bs @ Dk, Bk]),
                np.hstack([Cs, np.zeros((Cs.shape[0], nk))]), np.zeros((Cs.shape[0], Bk.shape[1])))
        sigma[s] = (w, _singular_values(tuple(wt["cyclic_plant"][x] for x in "ABCD"), w),
                    _singular_values(shaped, w), _singular_values(loop, w))
        steps[s, "loop shaping"] = _attitude_steps(d, lin, t)
        if not isinstance(designs[s, _KEPT_LOOP_SHAPING].design, str):
            steps[s, _KEPT_LOOP_SHAPING] = _attitude_steps(designs[s, _KEPT_LOOP_SHAPING].design, lin, t)
    for name in _DESIGN_NAMES[1:]:  # the other designs' steps at the design speed
        d = designs[speeds_kt[k_mid], name].design
        if not isinstance(d, str):
            steps[speeds_kt[k_mid], name] = _attitude_steps(d, lin=lins[k_mid], t=t)
    nonlinear = _nonlinear_steps(designs[speeds_kt[k_mid], _KEPT_LOOP_SHAPING].design, trims[k_mid], lins[k_mid])
    nonlinear_rsf = _nonlinear_steps(designs[speeds_kt[k_mid], _ROTOR_STATE].design, trims[k_mid], lins[k_mid])
    if inflow != "dynamic":
        note = f"no wake-curvature models: the report was run with {inflow} inflow"
    else:
        beyond = [s for s in kr if s > GENHEL_WAKE_CURVATURE_LIMIT_KT]
        note = (f"wake-curvature models (K_R = {WAKE_CURVATURE:g}) at {', '.join(f'{s:g}' for s in kr) or 'no'} kt"
                + (f" (above {GENHEL_WAKE_CURVATURE_LIMIT_KT:g} kt, at {', '.join(f'{s:g}' for s in beyond)} kt, a "
                   "sensitivity case: GenHel's UH-60A schedule lowers K_R to 0 at 40 kt)" if beyond else "")
                + (f"; failed: {'; '.join(failed)}" if failed else ""))
    kr_open_loop = {s: float(np.linalg.eigvals(lin.A).real.max()) for s, lin in kr.items()}
    return _LoopShaping(designs=designs, sigma=sigma, t=t, steps=steps, nonlinear_steps=nonlinear,
                        nonlinear_rotor_state=nonlinear_rsf, k_mid=k_mid,
                        kr_speeds=tuple(kr), note=note,
                        elapsed=time.perf_counter() - start, kr_open_loop=kr_open_loop)


# ---------------------------------------------------------------------------- pages
def _figures(r: _Results) -> list:
    """The report's pages in order: the title page with its contents, then one group
    of pages per section (the modal tables may take several pages)."""
    sections = [("trim against speed", [_trim_page(r)]),
                ("eigenvalues against speed", [_eigenvalue_page(r)]),
                ("modal tables", _modal_table_pages(r)),
                ("frequency responses", [_bode_page(r)]),
                ("doublet: nonlinear and linear", [_doublet_page(r)]),
                ("reduced models", [_reduction_page(r)]),
                ("LQR attitude command", [_lqr_page(r)]),
                ("H-infinity attitude design", [_hinf_page(r)]),
                ("H-infinity loop shaping; the attitude designs compared, on every inflow model",
                 _loop_shaping_pages(r)),
                ("the loop-shaping design scheduled over speed", [_schedule_page(r)]),
                ("handling qualities (ADS-33E-PRF)", [_handling_page(r)])]
    if r.bo105 is not None:
        sections.append(("validation: Bo105 against Padfield's Helisim", [_validation_page(r)]))
    if r.genhel is not None:
        sections.append(("validation: UH-60A against Sikorsky's GenHel", [genhel_page(*r.genhel[:2], **r.genhel[2])]))
    sections += [("inflow: Pitt-Peters against the free-vortex wake", [_inflow_page(r)]),
                 ("linear models with the free wake", _wake_linear_pages(r))]
    six = [what[3] for _, wt, what in r.wake_linear if wt is not None]
    if six:
        sections.append(("six inflow models side by side", [inflow_models_page(r.ac.name, im, _kr_note(im.speed_kt))
                                                             for im in six]))
    return [_title_page(r, contents(sections))] + [f for _, figs in sections for f in figs]


def _free_wake_field(r: _Results) -> str:
    """The title page's line on the free-wake pages: the speeds with a trim with the
    wake, those whose trim failed, or why there are none."""
    if not r.wake_linear:
        return "none (uniform inflow, or no free-wake speed)"
    done = [s for s, wt, _ in r.wake_linear if wt is not None]
    failed = [s for s, wt, _ in r.wake_linear if wt is None]
    text = (f"trims with the wake and the six inflow models at {', '.join(f'{s:g}' for s in done)} kt"
            if done else "no trim with the wake converged")
    return text + (f" (failed at {', '.join(f'{s:g}' for s in failed)} kt)" if failed else "")


def _fields(label: str, value: str, *, label_width: int = 19, width: int = 92) -> list:
    """`label` and `value` as lines of the title page: the value wrapped after the label
    column (at spaces; a no-break space keeps a name with its version)."""
    import textwrap

    lines = textwrap.wrap(value, width - label_width, break_on_hyphens=False) or [""]
    return [f"{label:<{label_width}}{lines[0]}"] + [" " * label_width + line for line in lines[1:]]


def contents(sections) -> list:
    """The contents of the title page: one line for every page of the report, page 1
    included, a section's pages numbered within it.

    Parameters
    ----------
    sections : sequence of (str, sequence)
        Title and pages of each section after the title page.

    Returns
    -------
    list of str
    """
    lines, page = ["  1 this page"], 2
    for title, figs in sections:
        for k in range(len(figs)):
            lines.append(f"{page:>3} {title}" + (f" ({k + 1} of {len(figs)})" if len(figs) > 1 else ""))
            page += 1
    return lines


def _title_page(r: _Results, toc):
    """Page 1: aircraft, conditions, options, versions, date and the contents `toc`
    (lines)."""
    ac, model = r.ac, r.model
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    m = ac.mass
    description = getattr(ac, "description", "")
    lines = [*_fields("aircraft", f"{ac.name}: {description}".rstrip(": ")),
             *_fields("loading", f"{m.mass:.0f} kg ({m.mass / POUND:.0f} lb), c.g. x y z = {m.cg[0]:.3f} "
                      f"{m.cg[1]:.3f} {m.cg[2]:.3f} m in the file's axes (FS {-m.cg[0] / INCH:.1f}, BL "
                      f"{m.cg[1] / INCH:.1f}, WL {-m.cg[2] / INCH:.1f} in where they are FS/BL/WL)"),
             *_fields("", f"Ixx Iyy Izz Ixz {m.ixx:.0f} {m.iyy:.0f} {m.izz:.0f} {m.ixz:.0f} kg m^2"),
             *_fields("flight conditions", f"level flight at {', '.join(f'{s:g}' for s in r.speeds_kt)} kt, "
                      f"ISA {r.altitude:.0f} m"),
             *_fields("model", f"{r.inflow} inflow, {model.layout.n_modes} blade modes "
                      f"({', '.join(model.rotor.modes.names)}), {model.layout.n_states} states"),
             *_fields("trim", f"harmonic balance, {r.trims[0].harmonics} harmonics"),
             *_fields("linearization", "central differences at 4 azimuths per blade passage, multiblade "
                      "coordinates, averaged (Aavg, Bavg)"),
             *_fields("time responses", f"at {r.speeds_kt[r.k_mid]:g} kt"),
             *_fields("free wake", _free_wake_field(r)),
             *[line for s, texts in r.breakpoints.items() for text in texts
               for line in _fields("breakpoint", f"{s:g} kt: {text}")],
             "", *_fields("date", now),
             *_fields("versions", _versions().replace(" ", "\u00a0").replace(",\u00a0", ", "))]
    lines += ["", "Contents", *toc]
    fontsize = 9.0 if len(lines) <= 70 else max(MIN_FONTSIZE, 9.0 * 70 / len(lines))
    return text_page(f"helidyn report: {ac.name}", lines, fontsize=fontsize)


def _trim_page(r: _Results):
    """Trim controls, attitudes and main-rotor power against speed."""
    fig, axs = _page(3, 1, sharex=True)
    v = np.array(r.speeds_kt)
    for name in ("theta_0", "theta_1c", "theta_1s", "theta_t"):
        axs[0].plot(v, [tr[name] * DEG for tr in r.trims], "o-", label=name.replace("theta", "θ"))
    axs[0].set_ylabel("control [deg]")
    for name in ("theta_f", "phi_f"):
        axs[1].plot(v, [tr[name] * DEG for tr in r.trims], "o-",
                    label={"theta_f": "pitch θ", "phi_f": "roll φ"}[name])
    axs[1].set_ylabel("attitude [deg]")
    axs[2].plot(v, [tr.power / 1e3 for tr in r.trims], "o-", color="k", label="main rotor")
    axs[2].plot(v, [tr.tail_rotor_power / 1e3 for tr in r.trims], "s-", color="C3", label="tail rotor")
    axs[2].plot(v, [tr.total_power / 1e3 for tr in r.trims], "^--", color="C0", label="total shaft power")
    available = r.trims[0].power_available
    if available is not None:
        axs[2].axhline(available / 1e3, color="C2", lw=1, ls=":", label="power available")
    axs[2].set_ylabel("power [kW]")
    axs[2].set_xlabel("airspeed [kt]")
    for a in axs:
        a.grid(True, alpha=0.3)
        a.legend(loc="best", fontsize=8)
    _suptitle(fig, f"{r.ac.name}: trim against speed (level flight)")
    return fig


#: The panels of the eigenvalue page: real and imaginary limits [1/s, rad/s], the |λ|
#: range of the modes drawn [1/s], title.
_EIGENVALUE_PANELS = (((-1.5, 0.6), (-2.5, 2.5), 0.0, 2.0, "slow modes (|λ| < 2 1/s)"),
                      ((-9.0, 1.0), (-7.0, 7.0), 1.0, 9.0, "pitch, roll and regressing-flap modes"),
                      ((-50.0, 2.0), (-60.0, 60.0), 6.0, 60.0, "rotor and inflow modes"))


def _eigenvalue_page(r: _Results):
    """Eigenvalues against speed, the modes tracked and coloured by name, in three
    zooms."""
    fig, axs = _page(3, 1)
    for a, (xlim, ylim, lo, hi, title) in zip(axs, _EIGENVALUE_PANELS):
        shown = _plot_tracks(a, r.tracks, lo, hi) if r.tracks is not None else set()
        if r.tracks is None:
            lam = r.tables[0].eigenvalues
            a.plot(lam.real, lam.imag, "x")
        a.axvline(0, color="k", lw=0.8)
        a.set_xlim(*xlim)
        a.set_ylim(*ylim)
        a.set_xlabel("real [1/s]")
        a.set_ylabel("imaginary [rad/s]")
        a.set_title(title, fontsize=10)
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7, ncol=2 if len(shown) > 6 else 1, loc="upper left")
    _suptitle(fig, f"{r.ac.name}: eigenvalues from {r.speeds_kt[0]:g} kt (□) to {r.speeds_kt[-1]:g} kt (●)")
    return fig


def _plot_tracks(a, tracks, lo: float, hi: float) -> set:
    """The tracked modes whose |λ| reaches into [lo, hi] [1/s] (not the heading): the
    path, □ at the first speed, ● at the last; returns the names drawn."""
    shown = set()
    for i, name in enumerate(tracks.names):
        lam = tracks.eigenvalues[:, i]
        if not (np.max(np.abs(lam)) >= lo and np.min(np.abs(lam)) <= hi) or name == "heading":
            continue
        c = tracks.colors[name]
        a.plot(lam.real, lam.imag, "-", color=c, lw=1.2)
        a.plot(lam.real[-1], lam.imag[-1], "o", color=c, ms=4)
        a.plot(lam.real[0], lam.imag[0], "s", color=c, ms=5, mfc="none")
        if name not in shown:
            shown.add(name)
            a.plot([], [], "-", color=c, label=name)
    return shown


def _modal_table_pages(r: _Results, per_page: int = 84) -> list:
    """Named modes below 20 rad/s at each speed, `per_page` lines a page."""
    lines = []
    for s, t in zip(r.speeds_kt, r.tables):
        lines += [f"{s:g} kt", *t.table(max_frequency=20.0).splitlines(), ""]
    return [text_page(f"{r.ac.name}: modes below 20 rad/s", lines[start:start + per_page], fontsize=MIN_FONTSIZE)
            for start in range(0, len(lines), per_page)]


def _bode_page(r: _Results):
    """Bode plots of the on-axis p/θ1c, q/θ1s and the off-axis q/θ1c, p/θ1s at each
    speed, 0.1–30 rad/s."""
    w = np.logspace(-1, 1.5, 400)
    fig, axs = _page(4, 2, sharex=True)
    pairs = (("p", "theta_1c", "on-axis roll rate p/θ1c"), ("q", "theta_1s", "on-axis pitch rate q/θ1s"),
             ("q", "theta_1c", "off-axis q/θ1c"), ("p", "theta_1s", "off-axis p/θ1s"))
    for col, (o, i, title) in enumerate(pairs):
        a_mag, a_ph = axs[2 * (col // 2), col % 2], axs[2 * (col // 2) + 1, col % 2]
        for s, lin in zip(r.speeds_kt, r.lins):
            mag, ph = _bode(lin, o, i, w)
            a_mag.semilogx(w, mag, label=f"{s:g} kt")
            a_ph.semilogx(w, ph)
        a_mag.set_title(title, fontsize=9)
        a_mag.set_ylabel("gain [dB, (rad/s)/rad]", fontsize=8)
        a_ph.set_ylabel("phase [deg]", fontsize=8)
        for a in (a_mag, a_ph):
            a.grid(True, which="both", alpha=0.3)
            _frequency_axis(a)
        a_mag.legend(fontsize=7)
    for a in axs[-1]:
        a.set_xlabel("frequency [rad/s]")
    _suptitle(fig, f"{r.ac.name}: frequency responses of the averaged linear models")
    return fig


def _doublet_page(r: _Results):
    """Nonlinear against linear response to the lateral-cyclic doublet."""
    d, lin = r.doublet, r.lins[r.k_mid]
    fig, axs = _page(4, 1, sharex=True)
    for a, (name, scale, unit) in zip(axs, (("p", DEG, "deg/s"), ("phi", DEG, "deg"), ("q", DEG, "deg/s"),
                                            ("r", DEG, "deg/s"))):
        j = lin.states.index(name)
        a.plot(d.sim.t, (d.sim.state(name) - d.y0[r.model.layout.index(name)]) * scale, "k-", lw=1,
               label="nonlinear")
        a.plot(d.t, d.xs[:, j] * scale, "r--", lw=1.2, label="linear (Aavg, Bavg)")
        a.set_ylabel(f"Δ{name} [{unit}]")
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    axs[-1].set_xlabel("time [s]")
    _suptitle(fig, f"{r.ac.name} at {r.speeds_kt[r.k_mid]:g} kt: 1 deg lateral-cyclic doublet (0.5 s + 0.5 s)")
    return fig


def _reduction_page(r: _Results):
    """Frequency-response error of each reduction method at each speed, each bar
    labelled with its value."""
    fig, a = _page()
    methods = ("residualize", "modal", "balanced", "truncate")
    labels = {"residualize": "residualised, 8 states", "modal": "modal, |λ| ≤ 10 1/s",
              "balanced": "balanced, 24 states", "truncate": "truncated, 8 states"}
    width_b = 0.8 / len(methods)
    for k, meth in enumerate(methods):
        x = np.arange(len(r.speeds_kt)) + k * width_b
        y = np.array([100 * r.reductions[s][meth] for s in r.speeds_kt])
        a.bar(x, np.where(np.isfinite(y), y, np.nan), width_b, label=labels[meth])
        for xk, yk in zip(x, y):
            a.annotate((f"{yk:.0f}" if yk >= 100 else f"{yk:.2g}") if np.isfinite(yk) else "failed", (xk, yk if np.isfinite(yk) else 1e-4),
                       textcoords="offset points", xytext=(0, 3), ha="center", va="bottom", fontsize=7,
                       rotation=90)
    a.set_xticks(np.arange(len(r.speeds_kt)) + 0.4 - width_b / 2, [f"{s:g} kt" for s in r.speeds_kt])
    a.set_yscale("log")
    top = np.nanmax([100 * v for row in r.reductions.values() for v in row.values()] + [1.0])
    a.set_ylim(top=top * 8)  # room for the labels
    a.set_ylabel("frequency-response error [%]")
    a.set_title("max σ̄(G − G_r) / max σ̄(G) over 0.1–20 rad/s, from the pilot controls to the rigid-body "
                "states", fontsize=9)
    a.grid(True, axis="y", which="both", alpha=0.3)
    a.legend(fontsize=8, loc="upper left", ncol=2)
    _suptitle(fig, f"{r.ac.name}: reduced models against the full {r.lins[0].A.shape[0]}-state model")
    return fig


def _lqr_page(r: _Results):
    """The LQR attitude-command response, nonlinear and linear, and its margins."""
    from .figures import plot_closed_loop_response

    q = r.lqr
    fig, axs = _page(3, 1, sharex=True)
    for a, name in zip(axs, ("phi", "p", "r")):
        plot_closed_loop_response(a, q.resp, name)
    axs[0].axhline(q.cmd * DEG, color="b", lw=0.8, ls=":", label="command")
    axs[0].set_ylim(top=1.15 * max(q.cmd * DEG, axs[0].get_ylim()[1]))
    axs[0].legend(fontsize=8)
    axs[-1].set_xlabel("time [s]")
    poles = np.asarray(q.cl_full.poles())
    worst = np.max(poles.real[np.abs(poles.real) > 1e-2]) if np.any(np.abs(poles.real) > 1e-2) else math.nan
    pm = ", ".join(f"{x:.0f}" for x in q.design.margins.phase_margin)
    _suptitle(fig, f"{r.ac.name} at {r.speeds_kt[r.k_mid]:g} kt: LQR attitude command, {q.cmd * DEG:.2f} deg roll "
              f"step\nDesigned on the 9-state rigid-body model; on the full model the slowest damped root is "
              f"{worst:.3f} 1/s. Phase margins ({', '.join(q.design.inputs)}): {pm} deg.", fontsize=10)
    return fig


def _hinf_page(r: _Results):
    """The H∞ design's steps on the full model, γ by SLICOT and by LMIs (or why the
    synthesis failed)."""
    h = r.hinf
    if isinstance(h, str):
        return text_page(f"{r.ac.name}: H∞ attitude design", [h])
    fig, axs = _page(2, 1, sharex=True)
    for a, (name, y) in zip(axs, h.steps.items()):
        a.plot(h.t, y * DEG, "k-", lw=1, label="full linear model, closed loop")
        a.axhline(r.lqr.cmd * DEG, color="b", ls=":", lw=0.8, label="command")
        a.set_ylabel(f"Δ{name} [deg]")
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    axs[-1].set_xlabel("time [s]")
    p_h = np.asarray(h.cl_full.poles())
    damped = p_h[np.abs(p_h.real) > 1e-2]
    _suptitle(fig, f"{r.ac.name} at {r.speeds_kt[r.k_mid]:g} kt: H∞ mixed sensitivity (tracked "
              f"{', '.join(h.design.tracked)}), {h.design.controller.nstates}-state controller\n"
              f"γ: SLICOT {h.design.gamma:.4f}, LMI (cvxpy) {h.gamma_lmi:.4f}; on the full model the slowest "
              f"damped root is {damped.real.max():.3f} 1/s", fontsize=10)
    return fig


def _handling_page(r: _Results):
    """ADS-33E-PRF bandwidth and phase delay of the bare airframe, pitch and roll."""
    fig, axs = _page(2, 1)
    for a, axis in zip(axs, ("pitch", "roll")):
        rows = [(s, res) for s, ax_, res in r.hq if ax_ == axis]
        for s, res in rows:
            if not isinstance(res, Exception) and np.isfinite(res.bandwidth) and np.isfinite(res.phase_delay):
                a.plot(res.bandwidth, res.phase_delay, "o", ms=7, label=f"{s:g} kt")
                a.annotate(f"{s:g} kt", (res.bandwidth, res.phase_delay), textcoords="offset points",
                           xytext=(5, 5), fontsize=8)
        a.set_xlim(0, 6)
        a.set_ylim(0, 0.3)
        a.set_xlabel("bandwidth ω_BW [rad/s]")
        a.set_ylabel("phase delay τ_p [s]")
        a.set_title(f"{axis} attitude, bare airframe", fontsize=10)
        a.grid(True, alpha=0.3)
        table = "\n".join(f"{s:>4g} kt  ω_BW {res.bandwidth:5.2f}  τp {res.phase_delay:5.3f}"
                          if not isinstance(res, Exception) else f"{s:>4g} kt  {type(res).__name__}"
                          for s, res in rows)
        a.text(0.98, 0.98, table, transform=a.transAxes, ha="right", va="top", fontsize=8, family="monospace")
    _suptitle(fig, f"{r.ac.name}: ADS-33E-PRF small-amplitude attitude bandwidth and phase delay\n"
              "(Level boundaries are not drawn: no sourced boundary data in this version)", fontsize=11)
    return fig


def genhel_page(sweep, derivatives=None, *, others=None, derivative_note=None):
    """The UH-60A against Sikorsky's GenHel and the flight test: pitch attitude,
    collective stick, roll attitude, sideslip, stabilator incidence and main-rotor power
    against speed at Ballin's loading (`helidyn.analysis.genhel.trim_sweep`), with
    Ballin (1987) Fig. B1's GenHel curves and USAAEFA flight-test points; and, if given,
    Xu, Zw, Mq (`hilbert_derivatives` at 1, 20, 40 kt) against Hilbert (1984).

    Parameters
    ----------
    sweep : SweepResult
        helidyn's own model.
    derivatives : dict, optional
        ``Xu``, ``Zw``, ``Mq`` [1/s] over Hilbert's speeds, and optionally ``Mq_pba``
        (Mq with the pitch bias actuator's rate path added).
    others : dict of str to SweepResult, optional
        Further sweeps (e.g. with GenHel's interference model), drawn dashed.
    derivative_note : str, optional
        The loading and method of `derivatives`, one line.
    """
    import matplotlib.pyplot as plt

    from ..validation import uh60a_genhel

    ref = uh60a_genhel()
    others = others or {}
    fig = plt.figure(figsize=(8.27, 11.69))
    grid = fig.add_gridspec(4, 2, height_ratios=(1, 1, 1, 0.75), hspace=0.45, wspace=0.28)
    v = sweep.speeds_kt

    def field(sw, name):
        return {"pitch_attitude": sw.pitch, "roll_attitude": sw.roll, "sideslip": sw.sideslip,
                "stabilator_incidence": sw.stabilator, "main_rotor_power": sw.main_rotor_power,
                "collective_stick": sw.collective_stick}[name]

    panels = [("pitch_attitude", "pitch attitude [deg]", lambda x: x >= 0.0),
              ("collective_stick", "collective stick [%, GenHel's mixer]", lambda x: x >= 0.0),
              ("roll_attitude", "roll attitude [deg]", lambda x: x < 50.0),
              ("sideslip", "sideslip [deg]", lambda x: x >= 50.0),
              ("stabilator_incidence", "stabilator [deg, TE down]", lambda x: x >= 0.0),
              ("main_rotor_power", "main-rotor power [hp]", lambda x: x >= 0.0)]
    for k, (name, label, mask) in enumerate(panels):
        a = fig.add_subplot(grid[k // 2, k % 2])
        sel = mask(v)
        if field(sweep, name) is not None:
            a.plot(v[sel], field(sweep, name)[sel], "o-", ms=3, color="C0", label="helidyn")
        for j, (lab, sw) in enumerate(others.items()):
            so = mask(sw.speeds_kt)
            if field(sw, name) is not None:
                a.plot(sw.speeds_kt[so], field(sw, name)[so], "s--", ms=2.5, lw=1, color=f"C{j + 1}", label=lab)
        gv, gy = ref.ballin[name]
        a.plot(gv, gy, "-", color="k", lw=1.2, label="Sikorsky GenHel (Ballin 1987)")
        tv, ty = ref.ballin_flight_test[name]
        shown = (tv >= 45.0) & (mask(tv) if name == "roll_attitude" else True)
        a.plot(tv[shown], ty[shown], "o", ms=4.5, mfc="none", mec="k", mew=0.9,
               label="flight test (USAAEFA, Ballin 1987)")
        if name == "main_rotor_power":
            a.plot(v, sweep.total_power, ":", color="C0", lw=1, label="helidyn total shaft power")
        a.set_ylabel(label, fontsize=8)
        a.set_xlabel("true airspeed [kt]", fontsize=8)
        a.tick_params(labelsize=7)
        a.grid(True, alpha=0.3)
        a.legend(fontsize=5.5, loc="best")
    t = fig.add_subplot(grid[3, :])
    t.axis("off")
    if derivatives is None:
        text = "Xu, Zw, Mq against Hilbert (NASA TM-85890): not computed for this page."
    else:
        h = ref.hilbert_derivatives
        pba = "Mq_pba" in derivatives
        rows = [derivative_note or "Quasi-static derivatives [1/s], rotor and inflow residualised, sea level",
                f"{'EAS kt':>7s} {'Xu helidyn':>11s} {'TM-85890':>9s} {'Zw helidyn':>11s} {'TM-85890':>9s} "
                f"{'Mq helidyn':>11s}" + (f" {'+PBA':>8s}" if pba else "") + f" {'TM-85890':>9s}"]
        for i, kt in enumerate(h["equivalent_airspeed_kt"]):
            rows.append(f"{kt:7.0f} {derivatives['Xu'][i]:11.4f} {h['Xu'][i]:9.4f} {derivatives['Zw'][i]:11.4f} "
                        f"{h['Zw'][i]:9.4f} {derivatives['Mq'][i]:11.4f}"
                        + (f" {derivatives['Mq_pba'][i]:8.4f}" if pba else "") + f" {h['Mq'][i]:9.4f}")
        if pba:
            rows.append("+PBA: the pitch bias actuator's pitch-rate path (Howlett CR-166309 Fig. 5.1.4, "
                        "-0.13125 %/(deg/s)) added;")
            rows.append("TM-85890's Mq is nearer helidyn's without it: read as the airframe's, PBA-on trim")
        text = "\n".join(rows)
    t.text(0.0, 1.0, text, va="top", fontsize=7.5, family="monospace", transform=t.transAxes)
    t.text(0.0, 0.08, "16,000 lb, c.g. FS 351.0 / WL 231.5 in, density altitude 5250 ft; zero sideslip below 50 kt, "
           "wings level from 50 kt (as GenHel's trims):\nroll is drawn where the trims hold the sideslip, sideslip "
           "where they hold the roll. The flight test (from 45 kt) was flown neither way exactly.\nhelidyn: its own "
           "rotor-wake interference (wake-cylinder downwash on the tail). GenHel's interference: Model(..., "
           "interference=\"genhel\").\nCollective stick: helidyn's θ0 through GenHel's mixer, "
           "θ0 = 10.1111° + 0.15636° per % (J-GenHel).", va="top", fontsize=6.5, transform=t.transAxes)
    fig.suptitle("UH-60A against Sikorsky's GenHel and the flight test: level-flight trim (Ballin, NASA TM-88360,\n"
                 "Fig. B1) and derivatives (Hilbert, NASA TM-85890)", fontsize=10)
    return fig


def _validation_page(r: _Results):
    """Bo105 rigid-body eigenvalues against Padfield's Helisim (App. 4B)."""
    from ..validation import PADFIELD_BO105_HELISIM
    from .figures import plot_eigenvalue_comparison

    fig, axs = _page(len(r.bo105), 1, squeeze=False)
    for a, (kt, ours) in zip(axs[:, 0], r.bo105.items()):
        plot_eigenvalue_comparison(a, ours, np.linalg.eigvals(PADFIELD_BO105_HELISIM[kt][0]),
                                   ours_label="helidyn, rotor and inflow residualised",
                                   theirs_label="Helisim (Padfield 2007)", title=f"Bo105, {kt} kt")
    _suptitle(fig, "Validation: Bo105 8-state rigid-body eigenvalues against Padfield's Helisim (App. 4B)\n"
              "(velocities at the whole-aircraft c.g.; Helisim is a quasi-static disc model)", fontsize=11)
    return fig


def _inflow_page(r: _Results):
    """Pitt–Peters against the free-vortex wake on the same trims (or why not)."""
    from ..analysis.compare import plot_inflow_comparison

    good = [c for c in r.inflow_cases if not isinstance(c, str)]
    if not good:
        return text_page(f"{r.ac.name}: inflow models", ["No free-wake comparison: "
                                                         + ("; ".join(r.inflow_cases) or
                                                            "the report was run with uniform inflow")])
    fig = plot_inflow_comparison(good, r.model.rotor.radius)
    fig.set_layout_engine("constrained")
    lines = "; ".join(f"{c.label}: λ0 wake {c.wake[0]:.4f} / Pitt–Peters {c.pitt_peters[0]:.4f}, C_T "
                      f"{c.thrust_wake:.5f} / {c.thrust_trim:.5f}" for c in good)
    failed = "; ".join(c for c in r.inflow_cases if isinstance(c, str))
    _suptitle(fig, f"{r.ac.name}: free-vortex wake against Pitt–Peters inflow on the same trims\n{lines}\n"
              "(circulation loop on; forward flight: 0.4-chord wake core, 1-chord vortex-blade core, "
              "Newton–Krylov finish)"
              + (f"\n{failed}" if failed else ""), fontsize=9)
    return fig


#: Speeds (columns) on one page of the linear models with the free wake.
_WAKE_COLUMNS = 2


def _wake_linear_pages(r: _Results) -> list:
    """`_wake_linear_page` for the report's free-wake speeds, `_WAKE_COLUMNS` a page."""
    if not r.wake_linear:
        return [text_page(f"{r.ac.name}: linear models with the free wake against dynamic inflow",
                          ["No free-wake linear model: the report was run with uniform inflow, or with no free-wake "
                           "speed (wake_speeds_kt; by default hover and the speed nearest 80 kt if 60 kt or more)."])]
    return [_wake_linear_page(r, r.wake_linear[i:i + _WAKE_COLUMNS])
            for i in range(0, len(r.wake_linear), _WAKE_COLUMNS)]


def _wake_linear_page(r: _Results, rows):
    """The linear models with the free wake against the dynamic-inflow ones, one column
    per speed of `rows` (entries of `r.wake_linear`): the matched eigenvalues in the
    complex plane, the on-axis Bode plots overlaid, the off-axis ratios at 1 s as bars;
    the trim's controls and this report's LQR design closed around the free-wake model
    in the titles."""
    cols = len(rows)
    fig, axs = _page(5, cols, squeeze=False, height_ratios=(1.25, 0.85, 0.85, 0.7, 0.75))
    w = np.logspace(-1, 1.5, 300)
    controls = ("θ0", "θ1c", "θ1s", "θt")
    lqr_note = ""
    for c, (s_kt, wt, what) in enumerate(rows):
        where = "hover" if s_kt == 0.0 else f"{s_kt:g} kt"
        col = axs[:, c]
        if wt is None:
            for a in col:
                a.axis("off")
            col[0].text(0.0, 1.0, _wrap(f"{where}: the trim with the free wake failed.\n{what}", 8, width_in=3.5),
                        va="top", fontsize=8, transform=col[0].transAxes)
            continue
        comparison, poles, lin_w = (what + (None,))[:3]
        # eigenvalue map: ○ dynamic inflow, × free wake, a line from one to the other
        a = col[0]
        # the upper half-plane above, the legend below it; the slow modes in the next panel
        zoom = col[1]
        colours = {}
        for name, (ea, eb) in zip(comparison.names, comparison.eigenvalues):
            colour = colours.setdefault(name, f"C{len(colours) % 10}")
            for ax_, ms in ((a, 7), (zoom, 6)):
                ax_.plot([ea.real, eb.real], [ea.imag, eb.imag], "-", color=colour, lw=0.8)
                ax_.plot(ea.real, ea.imag, "o", mfc="none", color=colour, ms=ms, label=name)
                ax_.plot(eb.real, eb.imag, "x", color=colour, ms=ms)
        a.plot([], [], "ko", mfc="none", label=comparison.labels[0])
        a.plot([], [], "kx", label=comparison.labels[1])
        lam = comparison.eigenvalues
        top = max(1.0, float(np.max(lam.imag))) * 1.1
        a.set_ylim(-0.9 * top, top)
        a.set_xlim(min(-1.0, float(np.min(lam.real))) * 1.08, max(0.5, float(np.max(lam.real)) * 1.3))
        slow = lam[np.abs(lam[:, 0]) < 2.0]
        if slow.size:
            zoom.set_xlim(min(-0.3, float(np.min(slow.real))) * 1.15 - 0.05, max(0.1, float(np.max(slow.real))) * 1.3)
            zoom.set_ylim(-0.1, max(0.3, float(np.max(slow.imag))) * 1.2)
        zoom.set_title(f"{where}: the modes with |λ| < 2 1/s", fontsize=8)
        zoom.set_xlabel("real [1/s]", fontsize=8)
        zoom.set_ylabel("imaginary [rad/s]", fontsize=8)
        for ax_ in (a, zoom):
            ax_.axvline(0, color="k", lw=0.8)
            ax_.axhline(0, color="k", lw=0.5)
            ax_.tick_params(labelsize=7)
            ax_.grid(True, alpha=0.3)
        a.set_xlabel("real [1/s]", fontsize=8)
        a.set_ylabel("imaginary [rad/s]", fontsize=8)
        a.legend(fontsize=7, ncol=2, loc="lower left")
        change = ", ".join(f"{n} {math.degrees(x0):.2f}→{math.degrees(x1):.2f}"
                           for n, x0, x1 in zip(controls, wt.controls[0], wt.controls[-1]))
        a.set_title(_wrap(f"{where}: modes below 10 rad/s (○ {comparison.labels[0]}, × {comparison.labels[1]})\n"
                          f"trim [deg]: {change} ({wt.iterations} wake iterations)", 8, width_in=7.4 / cols),
                    fontsize=8)
        # on-axis Bode plots overlaid
        a_mag, a_ph = col[2], col[3]
        for k, (o, i, label) in enumerate((("p", "theta_1c", "p/θ1c"), ("q", "theta_1s", "q/θ1s"))):
            for lin, style, src in ((r.lins[r.speeds_kt.index(s_kt)], "-", comparison.labels[0]),
                                    (lin_w, "--", comparison.labels[1])):
                if lin is None:
                    continue
                mag, ph = _bode(lin, o, i, w)
                a_mag.semilogx(w, mag, style, color=f"C{k}", lw=1.2, label=f"{label}, {src}")
                a_ph.semilogx(w, ph, style, color=f"C{k}", lw=1.2)
        a_mag.set_title(f"{where}: on-axis responses", fontsize=8)
        a_mag.set_ylabel("gain [dB, (rad/s)/rad]", fontsize=8)
        a_ph.set_ylabel("phase [deg]", fontsize=8)
        a_ph.set_xlabel("frequency [rad/s]", fontsize=8)
        for a in (a_mag, a_ph):
            a.tick_params(labelsize=7)
            a.grid(True, which="both", alpha=0.3)
            _frequency_axis(a)
        a_mag.legend(fontsize=7, loc="lower left")
        # off-axis ratios at 1 s
        a = col[4]
        plot_off_axis_bars(a, comparison, ("0.55", "C3"), fmt="%.3f", headroom=(1.3, 1.6),
                           title=f"{where}: off-axis rate over on-axis rate after a cyclic step")
        a.legend(fontsize=7, loc="upper center", ncol=2)
        if poles is not None:
            lqr_note = (f" This report's LQR attitude design closed around the hybrid model at {where}: slowest "
                        f"root {np.max(poles.real):.4f} 1/s.")
    _suptitle(fig, f"{r.ac.name}: linear models with the free wake against dynamic inflow\n"
              "hybrid (trim_with_wake's model): the free wake's inflow at the trim (circulation loop) on top of "
              "Pitt–Peters, and the "
              "wake's distortion under tip-path-plane rates; 15 deg (hover: 3 turns; from μ = 0.18 the physical core, "
              "2 free + 2 far turns; between, 3 turns with a numerical core of one chord, two below μ = 0.12: "
              "trim_wake_options)."
              + lqr_note, fontsize=9)
    return fig


def _loop_shaping_pages(r: _Results) -> list:
    """The loop-shaping design's loops and steps, the attitude designs side by side,
    the designs on every inflow model (or why there are none)."""
    ls = r.loop_shaping
    if ls is None:
        return [text_page(f"{r.ac.name}: H∞ loop shaping", ["The attitude designs were not computed."])]
    return [_loop_shaping_page(r, ls), _designs_page(r, ls)] + _inflow_models_pages(r, ls)


def _loop_shaping_page(r: _Results, ls: _LoopShaping):
    """Singular values of G, Gs = W2 G W1 and Gs K∞ at each speed with ε; the steps of
    the loop-shaping design closed around the full model at each speed."""
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullLocator

    speeds = [s for s in r.speeds_kt if s in ls.sigma][:6]
    n_sv = max(1, math.ceil(len(speeds) / 2))
    fig = plt.figure(figsize=A4, layout="constrained")
    grid = fig.add_gridspec(n_sv + 1, 2, height_ratios=(1,) * n_sv + (1.1,))
    for k, s in enumerate(speeds):
        a = fig.add_subplot(grid[k // 2, k % 2])
        w, sg, sgs, sl = ls.sigma[s]
        d = ls.designs[s, "loop shaping"].design
        for j in range(sg.shape[1]):
            kw = {"label": ("σ(G), plant with inner loops", "σ(Gs) = σ(W2 G W1), shaped", "σ(Gs K∞), loop")}
            a.loglog(w, sg[:, j], "-", color="0.6", lw=1.2, label=kw["label"][0] if j == 0 else None)
            a.loglog(w, sgs[:, j], "--", color="C0", lw=1.2, label=kw["label"][1] if j == 0 else None)
            a.loglog(w, sl[:, j], "-", color="C3", lw=1.2, label=kw["label"][2] if j == 0 else None)
        a.axhline(1.0, color="k", lw=0.6)
        for axis, wc in d.weights["crossover"].items():
            a.axvline(wc, color="k", lw=0.6, ls=":")
        a.set_ylim(1e-3, 1e3)
        a.xaxis.set_minor_locator(NullLocator())  # decades only: fewer ticks to lay out
        a.yaxis.set_minor_locator(NullLocator())
        a.set_title(f"{s:g} kt: ε = {d.weights['epsilon']:.3f} (ε_max {d.weights['epsilon_max']:.3f})", fontsize=9)
        a.set_xlabel("frequency [rad/s]", fontsize=8)
        a.set_ylabel("singular value [rad/rad]", fontsize=8)
        a.tick_params(labelsize=7)
        a.grid(True, which="major", alpha=0.3)
        if k == 0:
            a.legend(fontsize=7, loc="lower left")
    commands = (("phi", "roll-attitude command φ_cmd"), ("theta", "pitch-attitude command θ_cmd"))
    for k, (cmd, label) in enumerate(commands):
        a = fig.add_subplot(grid[n_sv, k])
        on, off = (0, 1) if cmd == "phi" else (1, 0)
        for j, s in enumerate(speeds):
            y = ls.steps.get((s, _KEPT_LOOP_SHAPING), ls.steps[s, "loop shaping"])[cmd]
            a.plot(ls.t, y[:, on], "-", color=f"C{j}", lw=1.2, label=f"{s:g} kt")
            a.plot(ls.t, y[:, off], "--", color=f"C{j}", lw=0.9)
        s_mid = r.speeds_kt[ls.k_mid]
        nl = ls.nonlinear_steps.get(cmd)
        if isinstance(nl, tuple) and s_mid in speeds:
            tn, yn = nl
            every = max(1, len(tn) // 25)
            c = f"C{speeds.index(s_mid)}"
            a.plot(tn[::every], yn[::every, on], "o", color=c, ms=3.5, mfc="none", label=f"{s_mid:g} kt nonlinear")
            a.plot(tn[::every], yn[::every, off], "s", color=c, ms=3, mfc="none")
        a.axhline(1.0, color="k", lw=0.6, ls=":")
        a.axvline(1.0, color="0.5", lw=0.6, ls=":")
        a.set_title(f"unit step of the {label}\nsolid: {cmd} on-axis; dashed: {'theta' if cmd == 'phi' else 'phi'} "
                    f"off-axis;\nmarkers: nonlinear model ({_NONLINEAR_STEP:g} rad step)"
                    + ("\n" + _wrap(f"nonlinear failed: {nl}", 8, width_in=A4[0] / 2 - 0.6) if isinstance(nl, str)
                       else ""), fontsize=8)
        a.set_xlabel("time [s]", fontsize=8)
        a.set_ylabel("attitude per unit command", fontsize=8)
        a.tick_params(labelsize=7)
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7, loc="center right")
    first = ls.designs[speeds[0], "loop shaping"].design if speeds else None
    crossing = ", ".join(f"{k} {v:g} rad/s" for k, v in first.weights["crossover"].items()) if first else "-"
    factor = f"{first.weights.get('gamma_factor', math.nan):g}" if first else "-"
    _suptitle(fig, f"{r.ac.name}: H∞ loop shaping (Glover–McFarlane), attitude command / attitude hold\n"
              f"Designed on the 8-state model at each speed, one rule: desired crossover {crossing} (dotted), W1 "
              f"aligned at crossover with integral action and roll-off, W2 = I, γ = {factor} γ_min; steps of its "
              "model-following form (the same feedback on the error from a decoupled reference model, feedforward "
              f"through the design model's inverse) on the full {r.lins[0].A.shape[0]}-state model"
              + (f" (the first {len(speeds)} speeds of {len(ls.sigma)})." if len(ls.sigma) > len(speeds) else ".")
              + (f" At {s_mid:g} kt the trim sits on a breakpoint of the stabilator schedule (title page): the "
                 "nonlinear response leaves the linear one as the airspeed leaves the breakpoint."
                 if s_mid in r.breakpoints else ""),
              fontsize=9)
    return fig


def _designs_page(r: _Results, ls: _LoopShaping):
    """Loop shaping, H∞ mixed sensitivity and LQR at each speed: the margins table;
    b_{P,K} against the ν-gap to the wake-curvature model; the slowest closed-loop
    root; the steps of the designs at the design speed."""
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=A4, layout="constrained")
    n_rows = sum(name in _DESIGN_NAMES for _, name in ls.designs)
    grid = fig.add_gridspec(3, 2, height_ratios=(0.15 + 0.055 * (n_rows + 2), 0.95, 0.85))
    # --- the table
    t = fig.add_subplot(grid[0, :])
    t.axis("off")

    def fmt(values, digits):
        return " ".join("∞" if not np.isfinite(v) else f"{v:.{digits}f}" for v in values)

    header = ["kt", "design", "ε", "PM [deg]", "GM [dB]", "slowest root\nfull / K_R [1/s]", "SS\nerror",
              "off-axis\nat 1 s", "b_P,K", "δν to\nK_R"]
    cells, colours, failures = [], [], []
    for s in r.speeds_kt:
        for name in _DESIGN_NAMES:
            row = ls.designs.get((s, name))
            if row is None:
                continue
            if isinstance(row.design, str):
                cells.append([f"{s:g}", name, "-", "synthesis failed", "", "", "", "", "", ""])
                colours.append(["w"] * len(header))
                failures.append(f"{s:g} kt, {name}: {row.design}")
                continue
            d, m = row.design, row.metrics
            eps = d.weights.get("epsilon", math.nan)
            kr = f"{row.slowest_kr:.3f}" if np.isfinite(row.slowest_kr) else "-"
            gap = f"{row.gap:.3f}" if np.isfinite(row.gap) else "-"
            cells.append([f"{s:g}", name, f"{eps:.3f}" if np.isfinite(eps) else "-", fmt(d.margins.phase_margin, 0),
                          fmt(d.margins.gain_margin, 1), f"{m.slowest_root:.3f} / {kr}",
                          f"{m.steady_state_error:.1e}", f"{m.off_axis_1s:.2f}", f"{row.b:.3f}", gap])
            ok = np.isfinite(row.gap) and row.gap < row.b
            colours.append(["w"] * 9 + [("#d9f0d3" if ok else "#fde0c5") if np.isfinite(row.gap) else "w"])
    table = t.table(cellText=cells, colLabels=header, cellColours=colours, loc="upper center", cellLoc="center",
                    colWidths=(0.05, 0.19, 0.06, 0.13, 0.17, 0.14, 0.07, 0.07, 0.06, 0.06))
    table.auto_set_font_size(False)
    table.set_fontsize(7.5)
    table.scale(1.0, 1.25)
    for (i, _), cell in table.get_celld().items():
        if i == 0:
            cell.set_height(cell.get_height() * 1.8)
            cell.set_text_props(weight="bold")
    inputs = next((row.design.inputs for row in ls.designs.values() if not isinstance(row.design, str)), ())
    t.set_title(_wrap(f"Margins per loop, broken at each control with the others closed, in the order "
                      f"{', '.join(inputs)}. Slowest root: on the full model with dynamic inflow and with wake "
                      f"curvature K_R = {WAKE_CURVATURE:g}. SS error: max |1 − T_ii(0)| of the φ, θ commands; "
                      "off-axis: largest |off-axis| / |on-axis| attitude at 1 s. δν: ν-gap between the design "
                      "model and the reduced K_R model as the design's feedback sees them; green where δν < b_P,K "
                      "(then the design is stable on the K_R model, a sufficient condition)."
                      + "".join(f"\nFailed: {f}" for f in failures), 8), fontsize=8, loc="left")
    # --- b_PK against the ν-gap, and the slowest roots
    x = np.arange(len(r.speeds_kt))
    width = 0.8 / len(_DESIGN_NAMES)
    a_b, a_r = fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1])
    for j, name in enumerate(_DESIGN_NAMES):
        rows = [ls.designs.get((s, name)) for s in r.speeds_kt]
        good = [row is not None and not isinstance(row.design, str) for row in rows]
        xj = x + (j - (len(_DESIGN_NAMES) - 1) / 2) * width
        b = [row.b if g else np.nan for row, g in zip(rows, good)]
        gap = [row.gap if g else np.nan for row, g in zip(rows, good)]
        a_b.bar(xj, b, width, color=f"C{j}", label=f"b_P,K {name}")
        a_b.plot(xj, gap, "v", color="k", ms=5, label="δν to K_R" if j == 0 else None)
        slow = [row.metrics.slowest_root if g else np.nan for row, g in zip(rows, good)]
        slow_kr = [row.slowest_kr if g else np.nan for row, g in zip(rows, good)]
        a_r.bar(xj, slow, width, color=f"C{j}", label=name)
        a_r.plot(xj, slow_kr, "v", color="k", ms=5, label=f"closed, K_R = {WAKE_CURVATURE:g}" if j == 0 else None)
    open_kr = [ls.kr_open_loop.get(s, np.nan) for s in r.speeds_kt]
    a_r.plot(x, open_kr, "_", color="C7", ms=28, mew=2, label=f"open loop, K_R = {WAKE_CURVATURE:g}")
    for a in (a_b, a_r):
        a.set_xticks(x, [f"{s:g} kt" for s in r.speeds_kt], fontsize=8)
        a.tick_params(axis="y", labelsize=7)
        a.grid(True, axis="y", alpha=0.3)
    a_b.set_ylim(0, max(0.5, a_b.get_ylim()[1] * 1.25))
    a_b.set_ylabel("b_P,K and δν [-]", fontsize=8)
    a_b.set_title("generalized stability margin b_P,K (bars)\nand ν-gap to the K_R model (▼)", fontsize=8)
    a_b.legend(fontsize=7, loc="upper left", ncol=2)
    a_r.set_yscale("symlog", linthresh=0.01)
    a_r.axhline(0, color="k", lw=0.8)
    lo, hi = a_r.get_ylim()
    a_r.set_ylim(lo * 3, max(hi, 0.01) * 1e4)  # four decades above the highest root for the legend
    a_r.set_ylabel("slowest closed-loop root [1/s]", fontsize=8)
    a_r.set_title("slowest root on the full model (bars), with wake curvature (▼);\nthe K_R model's own, open "
                  "loop (–); scale linear within ±0.01", fontsize=8)
    a_r.legend(fontsize=7, loc="upper left", ncol=2)
    # --- the designs' steps at the design speed
    s_mid = r.speeds_kt[ls.k_mid]
    for k, cmd in enumerate(("phi", "theta")):
        a = fig.add_subplot(grid[2, k])
        on, off = (0, 1) if cmd == "phi" else (1, 0)
        for j, name in enumerate(_DESIGN_NAMES):
            y = ls.steps.get((s_mid, name))
            if y is None:
                continue
            a.plot(ls.t, y[cmd][:, on], "-", color=f"C{j}", lw=1.2, label=name)
            a.plot(ls.t, y[cmd][:, off], "--", color=f"C{j}", lw=0.9)
        nl = ls.nonlinear_rotor_state.get(cmd)
        if isinstance(nl, tuple):
            tn, yn = nl
            every = max(1, len(tn) // 25)
            c = f"C{_DESIGN_NAMES.index(_ROTOR_STATE)}"
            a.plot(tn[::every], yn[::every, on], "o", color=c, ms=3.5, mfc="none", label=f"{_ROTOR_STATE}, nonlinear")
            a.plot(tn[::every], yn[::every, off], "s", color=c, ms=3, mfc="none")
        a.axhline(1.0, color="k", lw=0.6, ls=":")
        a.set_title(f"{s_mid:g} kt, unit {cmd}_cmd step on the full model\n(solid: on-axis; dashed: off-axis)\n"
                    f"markers: {_ROTOR_STATE} on the nonlinear model ({_NONLINEAR_STEP:g} rad)"
                    + ("\n" + _wrap(f"nonlinear failed: {nl}", 8, width_in=A4[0] / 2 - 0.6) if isinstance(nl, str)
                       else ""), fontsize=8)
        a.set_xlabel("time [s]", fontsize=8)
        a.set_ylabel("attitude per unit command", fontsize=8)
        a.tick_params(labelsize=7)
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7, loc="center right")
    _suptitle(fig, f"{r.ac.name}: attitude designs per speed, loop shaping (1-DOF, 2-DOF, model following MF) "
              "beside H∞ mixed sensitivity, LQR and LQR with rotor-state feedback (flap measured)\n"
              f"Loop shaping and the LQRs at every speed, H∞ mixed sensitivity at {r.speeds_kt[ls.k_mid]:g} kt (the "
              f"report's design); {ls.note}; the designs and models of this page, the page before and the page "
              f"after took {ls.elapsed:.0f} s.",
              fontsize=9)
    return fig


#: The inflow models of the inflow-model page, in the order of their bars: label, colour.
_INFLOW_MODELS = (("dynamic inflow", "0.55"), (KR_LABEL, "C0"), (HYBRID_LABEL, "C2"), (FREE_WAKE_LABEL, "C3"))

#: Off-axis ratios drawn up to this height; a taller bar is cut and its value written.
_OFF_AXIS_CAP = 0.6

#: Grid points of the blend factor α over `BLEND_SPAN` for page 12's stability intervals
#: (a step of 0.033; each crossing refined by bisection).
_BLEND_POINTS = 121


def _inflow_models_pages(r: _Results, ls: _LoopShaping) -> list:
    """`_inflow_models_page` at the speeds with a free-wake model, `_WAKE_COLUMNS` a
    page (or why there are none)."""
    speeds = [s for s in r.speeds_kt if any(FREE_WAKE_LABEL in row.others or HYBRID_LABEL in row.others
                                            for (s_, _), row in ls.designs.items()
                                            if s_ == s and not isinstance(row.design, str))]
    if not speeds:
        return [text_page(f"{r.ac.name}: the attitude designs on every inflow model",
                          ["No free-wake linear model: the report was run with uniform inflow, or with no free-wake "
                           "speed (wake_speeds_kt), or the trim with the free wake failed (see the free-wake page)."])]
    return [_inflow_models_page(r, ls, speeds[i:i + _WAKE_COLUMNS]) for i in range(0, len(speeds), _WAKE_COLUMNS)]


def _inflow_models_page(r: _Results, ls: _LoopShaping, speeds):
    """Each attitude design closed around every inflow model at `speeds` (each with a
    free-wake model): off-axis ratio at 1 s and slowest root per model, and b_{P,K}
    against the ν-gap to each model."""
    from matplotlib.patches import Patch

    fig, axs = _page(4, len(speeds), squeeze=False, height_ratios=(1.0, 1.0, 0.9, 0.9))
    for c, s in enumerate(speeds):
        names = [n for n in _DESIGN_NAMES + (_INFLOW_SET,)
                 if (s, n) in ls.designs and not isinstance(ls.designs[s, n].design, str)]
        rows = [ls.designs[s, n] for n in names]
        where = "hover" if s == 0.0 else f"{s:g} kt"
        _inflow_bars(axs[0, c], rows, "off_axis_1s")
        axs[0, c].axhline(0.1, color="k", lw=0.8, ls=":")
        axs[0, c].set_ylim(0.0, _OFF_AXIS_CAP * 1.6)  # room for the legend above the labels
        axs[0, c].set_ylabel("off-axis ratio at 1 s", fontsize=8)
        axs[0, c].set_title(f"{where}: off-axis / on-axis attitude at 1 s on each model\n(dotted: the 10 % goal; "
                            "hatched: unstable on that model;\ntick: the peak over the first second)", fontsize=8)
        _inflow_bars(axs[1, c], rows, "slowest_root")
        axs[1, c].set_yscale("symlog", linthresh=0.01)
        axs[1, c].axhline(0.0, color="k", lw=0.8)
        lo, hi = axs[1, c].get_ylim()
        axs[1, c].set_ylim(lo * 1.5, max(hi, 0.01) * 30.0)
        axs[1, c].set_ylabel("slowest closed-loop root [1/s]", fontsize=8)
        kr_open = ls.kr_open_loop.get(s, math.nan)
        diverges = f"\nthe K_R model itself diverges: {kr_open:+.1f} 1/s open loop" if kr_open > 1.0 else ""
        axs[1, c].set_title(f"{where}: slowest root on each full model\n(above 0: unstable; scale linear within "
                            f"±0.01){diverges}", fontsize=8)
        _gap_bars(axs[2, c], rows, where)
        _blend_bars(axs[3, c], rows, where)
        ticks = [_short_design_name(n, ls.designs[s, n].design) for n in names]
        for a in axs[:, c]:
            a.set_xticks(np.arange(len(names)), ticks, fontsize=7)
            a.tick_params(axis="y", labelsize=7)
            a.grid(True, axis="y", alpha=0.3)
        axs[0, c].legend(handles=[Patch(color=colour, label=label) for label, colour in _INFLOW_MODELS], fontsize=7,
                         loc="upper left", ncol=4, columnspacing=0.8, handlelength=1.2)
    _suptitle(fig, f"{r.ac.name}: the attitude designs on every inflow model\n"
              "Each design, made on a model reduced from the dynamic-inflow one (8 states; LQR 9, LQR RSF 14: "
              "rotor-state feedback), closed around the full model with dynamic "
              f"inflow, with Keller's wake curvature (K_R = {WAKE_CURVATURE:g}), the hybrid (the free wake's inflow "
              "at the trim on top of Pitt–Peters and its rate distortion) and the thesis's free-wake model (no "
              "inflow states, the wake re-relaxed at every perturbation; the six-model pages). LS: loop shaping; MS: mixed "
              "sensitivity (at the design speed only); LS MF set: the model-following design at the crossover "
              "design_for_models chooses for every inflow model of the speed (K_R to "
              f"{GENHEL_WAKE_CURVATURE_LIMIT_KT:g} kt): stable with exact tracking on each, the smallest largest "
              "peak off-axis response over the first second. Bottom row: the interval of the blend factor α on which "
              "each design is stable on (1 − α) dynamic inflow + α model, full models (blend_stability_interval); it "
              "answers where the ν-gap exceeds b_P,K and the guarantee says nothing.", fontsize=9)
    return fig


def _short_design_name(name: str, design) -> str:
    """A design's name on page 12's axes (LS: loop shaping, MS: mixed sensitivity, RSF:
    rotor-state feedback, on two lines); the inflow-set design with the crossover
    multiple it chose."""
    short = name.replace("loop shaping", "LS").replace(" mixed sensitivity", " MS").replace(" rotor-state", "\nRSF")
    if name == _INFLOW_SET:
        from ..analysis.model_set import crossover_scale

        short = short.replace(", inflow set", f"\nset ×{crossover_scale(design):g}")
    return short


def _inflow_bars(a, rows, field: str) -> None:
    """One group of bars per design, one bar per inflow model: `field` of each model's
    DesignMetrics; a bar hatched where the design is unstable on that model."""
    width = 0.8 / len(_INFLOW_MODELS)
    for j, (label, colour) in enumerate(_INFLOW_MODELS):
        metrics = [row.metrics if j == 0 else row.others.get(label) for row in rows]
        x = np.arange(len(rows)) + (j - (len(_INFLOW_MODELS) - 1) / 2) * width
        for xk, m in zip(x, metrics):
            if m is None:
                continue
            value = getattr(m, field)
            unstable = m.slowest_root >= 0.0
            if field == "off_axis_1s":  # an unstable loop's ratio means nothing: drawn to the cap
                shown = _OFF_AXIS_CAP if unstable or not np.isfinite(value) else min(value, _OFF_AXIS_CAP)
            else:
                shown = value
            a.bar(xk, shown, width, color=colour, hatch="///" if unstable else None, edgecolor="k" if unstable else
                  colour, lw=0.5)
            if field == "off_axis_1s":
                text = "unst." if unstable else f"{value:.2f}"
                peak = getattr(m, "peak_off_axis_1s", math.nan)
                if not unstable and np.isfinite(peak) and peak > value:
                    a.plot([xk - 0.45 * width, xk + 0.45 * width], [min(peak, _OFF_AXIS_CAP)] * 2, "k-", lw=1.2)
                    shown = max(shown, min(peak, _OFF_AXIS_CAP))
                a.text(xk, shown + 0.01, text, rotation=90, ha="center", va="bottom", fontsize=7)
    a.set_xlim(-0.6, len(rows) - 0.4)


def _gap_bars(a, rows, where: str) -> None:
    """b_{P,K} of each design (bars) against its ν-gap to each other inflow model
    (markers): below the bar, stability on that model is guaranteed."""
    x = np.arange(len(rows))
    a.bar(x, [row.b for row in rows], 0.5, color="0.8", edgecolor="0.4", label="b_P,K")
    for (label, colour), marker in zip(_INFLOW_MODELS[1:], ("v", "s", "D")):
        gaps = [row.gaps.get(label, np.nan) for row in rows]
        a.plot(x, gaps, marker, color=colour, ms=6, ls="none", label=f"δν to {label}")
    a.set_ylim(0.0, a.get_ylim()[1] * 1.5)  # room for the legend
    a.set_ylabel("b_P,K and δν [-]", fontsize=8)
    a.set_title(f"{where}: b_P,K (bars) against the ν-gap\nfrom the design model (markers;\nbelow its bar: "
                "stable, guaranteed)", fontsize=8)
    a.legend(fontsize=7, loc="upper left", ncol=3)


def _blend_bars(a, rows, where: str) -> None:
    """Each design's interval of stability along the blend from dynamic inflow (α = 0)
    to each other inflow model (α = 1), one bar per model from `BlendInterval.lower` to
    `upper`; an arrow where the interval reaches the end of the span searched."""
    from ..analysis.design_metrics import BLEND_SPAN

    lo, hi = BLEND_SPAN
    a.axhspan(0.0, 1.0, color="0.92", zorder=0)
    width = 0.8 / len(_INFLOW_MODELS)
    for j, (label, colour) in enumerate(_INFLOW_MODELS[1:], start=1):
        x = np.arange(len(rows)) + (j - (len(_INFLOW_MODELS) - 1) / 2) * width
        for xk, row in zip(x, rows):
            bi = row.blends.get(label)
            if bi is None or not np.isfinite(bi.lower):
                continue
            a.plot([xk, xk], [bi.lower, bi.upper], color=colour, lw=3.5, solid_capstyle="butt")
            for end, crossed, sign in ((bi.lower, bi.lower_crossed, -1), (bi.upper, bi.upper_crossed, 1)):
                a.plot(xk, end, marker="_" if crossed else ("^" if sign > 0 else "v"), color=colour, ms=7 if crossed
                       else 5, mew=1.5)
            a.text(xk, min(bi.upper, hi) + (0.08 if bi.upper_crossed else 0.3), f"{bi.upper:.2f}" if bi.upper_crossed else f">{hi:g}", rotation=90,
                   ha="center", va="bottom", fontsize=7)
    a.axhline(0.0, color="k", lw=0.6)
    a.axhline(1.0, color="k", lw=0.6, ls="--")
    a.set_ylim(lo - 0.1, hi + 0.9)
    a.set_ylabel("blend factor α [-]", fontsize=8)
    a.set_title(f"{where}: stable on (1 − α) dynamic inflow + α model for α\non the bar (grey: the models "
                "between; arrow: to the\nend of the span searched; number: the upper end)", fontsize=8)


def _schedule_page(r: _Results):
    """The loop-shaping design scheduled over speed (`helidyn.report.schedule`)."""
    if r.schedule is None:
        return text_page(f"{r.ac.name}: the loop-shaping design scheduled over speed", ["Not computed."])
    return schedule_page(r.ac.name, r.schedule)
