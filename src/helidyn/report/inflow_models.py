"""The report's pages of the inflow models side by side, one page a flight condition.

Six linear models of one trim condition (the comparison of `studies/free_wake_linear_uh60a.py`,
where 40 and 120 kt are added):

* "dynamic inflow": Pitt–Peters (the report's model);
* "dynamic + K_R": Pitt–Peters with Keller's wake curvature (`WAKE_CURVATURE`);
* "hybrid": Pitt–Peters states with the free wake's inflow frozen at the trim and its
  rate distortion (`linearize(wake_trim.model, wake_trim.trim)`);
* "free wake": the thesis's model (Theodore 2000, Sec. 4.2): no inflow states, the wake
  re-converged through its tangent at every perturbation
  (`linearize(..., inflow="free_wake")`);
* "frozen geometry": the same with the free-vortex nodes held (``wake_geometry="frozen"``);
* "wake-identified": Pitt–Peters with L and K_R fitted to the free wake's quasi-steady
  response (`identify_inflow`, from the free-wake model's own sensitivities), trimmed and
  linearized on its own.

Drawn: the eigenvalues below 12 rad/s, the on- and off-axis rate responses to cyclic
overlaid, and the off-axis ratios at 1 s with their sign (`compare_linear`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .figures import bode, plot_off_axis_bars
from .layout import A4, MIN_FONTSIZE, _frequency_axis, _suptitle, _wrap

__all__ = ["LABELS", "InflowModels", "inflow_models", "inflow_models_page"]

LABELS = ("dynamic inflow", "dynamic + K_R", "hybrid", "free wake", "frozen geometry", "wake-identified")
_STYLES = ("-", (0, (1, 1)), ":", "--", "-.", (0, (5, 1, 1, 1, 1, 1)))
_MARKERS = ("o", "D", "s", "^", "v", "x")


@dataclass(frozen=True)
class InflowModels:
    """The linear models of one condition.

    Attributes
    ----------
    speed_kt : float
    models : dict of str to LinearModel
        Those built, by `LABELS` label, in that order.
    failed : dict of str to str
        Those not built, with why.
    seconds : dict of str to float
        Wall time of each model built here [s].
    comparison : LinearComparison or None
        `compare_linear` of `models` (None if fewer than two).
    identified : InflowIdentification or None
        The wake-identified inflow's fit.
    """

    speed_kt: float
    models: dict
    failed: dict = field(default_factory=dict)
    seconds: dict = field(default_factory=dict)
    comparison: object = None
    identified: object = None


def inflow_models(speed_kt: float, wake_trim, dynamic, with_curvature, hybrid) -> InflowModels:
    """Build the free-wake, frozen-geometry and wake-identified models of `wake_trim` and
    compare them with the three given (any may be None: left out).

    Parameters
    ----------
    speed_kt : float
    wake_trim : WakeTrimResult
        `trim_with_wake` at the condition.
    dynamic, with_curvature, hybrid : LinearModel or None
        The dynamic-inflow, K_R and hybrid linear models of the condition.

    Returns
    -------
    InflowModels
    """
    from .. import identify_inflow, linearize, trim
    from ..analysis.compare import compare_linear
    from ..errors import HelidynError

    models, failed, seconds = {}, {}, {}
    for label, lin in (("dynamic inflow", dynamic), ("dynamic + K_R", with_curvature), ("hybrid", hybrid)):
        if lin is not None:
            models[label] = lin
    ident = None
    for label, geometry in (("free wake", "relaxed"), ("frozen geometry", "frozen")):
        t0 = time.perf_counter()
        try:
            models[label] = linearize(wake_trim.model, wake_trim, inflow="free_wake", wake_geometry=geometry,
                                      compare=False, progress=False)
        except HelidynError as exc:
            failed[label] = str(exc)[:200]
        seconds[label] = time.perf_counter() - t0
    if "free wake" in models:
        t0 = time.perf_counter()
        try:
            ident = identify_inflow(wake_trim, sensitivity=models["free wake"].wake_sensitivity)
            models["wake-identified"] = linearize(ident.model, trim(ident.model, wake_trim.trim.condition),
                                                  compare=False)
        except HelidynError as exc:
            failed["wake-identified"] = str(exc)[:200]
        seconds["wake-identified"] = time.perf_counter() - t0
    models = {k: models[k] for k in LABELS if k in models}
    comparison = compare_linear(*models.values(), labels=tuple(models)) if len(models) > 1 else None
    return InflowModels(speed_kt=speed_kt, models=models, failed=failed, seconds=seconds, comparison=comparison,
                        identified=ident)


def _style(label: str):
    k = LABELS.index(label)
    return _STYLES[k], _MARKERS[k], f"C{k}"


def _eigenvalue_map(ax, im: InflowModels) -> None:
    from matplotlib.lines import Line2D

    handles = []
    for label, lin in im.models.items():
        style, marker, colour = _style(label)
        ev = np.linalg.eigvals(lin.A)
        ev = ev[(np.abs(ev) > 1e-6) & (np.abs(ev) < 12.0) & (ev.imag >= 0.0)]
        ax.plot(ev.real, ev.imag, marker, mfc="none", color=colour, ms=6)
        # one legend for the page: each model's marker here and its line in the responses
        handles.append(Line2D([], [], color=colour, marker=marker, mfc="none", linestyle=style, lw=1.2, label=label))
    ax.axvline(0.0, color="k", lw=0.8)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("real [1/s]", fontsize=8)
    ax.set_ylabel("imaginary [rad/s]", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(True, alpha=0.3)
    ax.legend(handles=handles, fontsize=7, ncol=3, loc="upper left", handlelength=3.5)


def _rate_responses(axes, im: InflowModels) -> None:
    w = np.logspace(-1, 1.3, 250)
    pairs = (("p", "theta_1c", "on-axis: roll rate / lateral cyclic"),
             ("q", "theta_1s", "on-axis: pitch rate / longitudinal cyclic"),
             ("q", "theta_1c", "off-axis: pitch rate / lateral cyclic"),
             ("p", "theta_1s", "off-axis: roll rate / longitudinal cyclic"))
    for ax, (out, inp, title) in zip(axes, pairs):
        for label, lin in im.models.items():
            style, _, colour = _style(label)
            mag, _ = bode(lin, out, inp, w)
            ax.semilogx(w, mag, linestyle=style, color=colour, lw=1.2, label=label)
        ax.set_title(title, fontsize=8)
        ax.set_ylabel("gain [dB, (rad/s)/rad]", fontsize=8)
        ax.set_xlabel("frequency [rad/s]", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, which="both", alpha=0.3)
        _frequency_axis(ax)


def _off_axis_bars(ax, im: InflowModels) -> None:
    cmp = im.comparison
    plot_off_axis_bars(ax, cmp, [_style(label)[2] for label in cmp.labels], label_size=MIN_FONTSIZE,
                       title="off-axis rate over on-axis rate 1 s after a cyclic step, with its sign")
    ax.grid(True, axis="y", alpha=0.3)


def inflow_models_page(aircraft_name: str, im: InflowModels, note: str = ""):
    """One A4 page of the six inflow models of one condition (module notes), `note`
    added to its title (e.g. what the K_R model is at this speed)."""
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=A4)
    gs = fig.add_gridspec(4, 2, height_ratios=(1.35, 1.0, 1.0, 0.95), hspace=0.55, wspace=0.28,
                          left=0.09, right=0.97, top=0.86, bottom=0.05)
    where = "hover" if im.speed_kt == 0.0 else f"{im.speed_kt:g} kt"
    if im.comparison is None:
        ax = fig.add_subplot(gs[:, :])
        ax.axis("off")
        ax.text(0.0, 1.0, _wrap(f"{where}: fewer than two inflow models could be built: "
                                + "; ".join(f"{k}: {v}" for k, v in im.failed.items()), 9),
                va="top", fontsize=9, transform=ax.transAxes)
        return fig
    _eigenvalue_map(fig.add_subplot(gs[0, :]), im)
    _rate_responses([fig.add_subplot(gs[1 + k // 2, k % 2]) for k in range(4)], im)
    _off_axis_bars(fig.add_subplot(gs[3, :]), im)
    notes = [note] if note else []
    if im.identified is not None:
        notes.append(f"wake-identified: load-response error median {np.median(im.identified.fit_error):.1%} "
                     f"(Pitt–Peters {np.median(im.identified.pitt_peters_error):.1%})")
    if im.seconds:
        notes.append("built in " + ", ".join(f"{k} {v:.0f} s" for k, v in im.seconds.items()))
    notes += [f"not built: {k}: {v}" for k, v in im.failed.items()]
    _suptitle(fig, f"{aircraft_name} {where}: six inflow models, eigenvalues below 12 rad/s, rate responses to "
              "cyclic, off-axis ratios\nfree wake: Theodore (2000) Sec. 4.2, no inflow states, the wake re-relaxed "
              "through its tangent; frozen geometry: only the circulation responds; hybrid: Pitt–Peters with the "
              "wake's trim inflow and rate distortion. " + "; ".join(notes) + ".", fontsize=8.5)
    return fig

