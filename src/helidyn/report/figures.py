"""Figure pieces shared by the report and the design studies."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["bode", "plot_closed_loop_response", "plot_eigenvalue_comparison", "plot_off_axis_bars"]

DEG = 180.0 / math.pi


def bode(lin, out: str, inp: str, w: np.ndarray):
    """Gain [dB] and phase [deg] of state `out` after input `inp` of a linear model at
    the frequencies `w` [rad/s], shape (len(w),) each; the low-frequency phase in
    [−180°, 180°]."""
    A, B = lin.A, lin.B
    i, j = lin.states.index(out), lin.inputs.index(inp)
    eye = np.eye(A.shape[0])
    g = np.array([np.linalg.solve(1j * wk * eye - A, B[:, j])[i] for wk in w])
    ph = np.degrees(np.unwrap(np.angle(g)))
    ph -= 360.0 * np.round(ph[0] / 360.0)
    return 20 * np.log10(np.maximum(np.abs(g), 1e-300)), ph


def plot_closed_loop_response(ax, response, name: str, *, fontsize: float = 8.0):
    """One output of a `ClosedLoopResponse`, nonlinear against the full linear model,
    in degrees (attitudes) or degrees per second (rates)."""
    j = response.outputs.index(name)
    ax.plot(response.t, response.nonlinear[:, j] * DEG, "k-", lw=1, label="nonlinear")
    ax.plot(response.t, response.linear[:, j] * DEG, "r--", lw=1.2, label="linear, full model")
    ax.set_ylabel(f"Δ{name} [{'deg' if name in ('phi', 'theta', 'psi') else 'deg/s'}]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=fontsize)
    return ax


def plot_eigenvalue_comparison(ax, ours, theirs, *, ours_label: str, theirs_label: str, title: str):
    """Two eigenvalue sets in the complex plane (○-squares: the reference, ×: helidyn)."""
    ours, theirs = np.asarray(ours), np.asarray(theirs)
    ax.plot(theirs.real, theirs.imag, "s", mfc="none", ms=9, color="tab:blue", label=theirs_label)
    ax.plot(ours.real, ours.imag, "x", ms=9, color="tab:red", label=ours_label)
    ax.axvline(0, color="k", lw=0.8)
    ax.set_xlabel("real [1/s]")
    ax.set_ylabel("imaginary [rad/s]")
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return ax


def plot_off_axis_bars(ax, comparison, colours, *, title: str, fmt: str = "%+.2f", headroom=(1.25, 1.25),
                       label_size: float = 7.0):
    """The off-axis ratios of a `LinearComparison` as grouped bars (one group per
    ratio, one bar per model in `colours`' colour), each labelled with its value."""
    keys = list(comparison.off_axis)
    width = 0.8 / len(comparison.labels)
    x = np.arange(len(keys))
    for j, label in enumerate(comparison.labels):
        vals = [comparison.off_axis[key][j] for key in keys]
        bars = ax.bar(x - 0.4 + (j + 0.5) * width, vals, width, color=colours[j], label=label)
        ax.bar_label(bars, fmt=fmt, fontsize=label_size, padding=1)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xticks(x, keys, fontsize=7.5)
    ax.tick_params(axis="y", labelsize=7)
    lo, hi = ax.get_ylim()
    ax.set_ylim(min(lo, 0.0) * headroom[0], max(hi, 0.0) * headroom[1])
    ax.set_ylabel(f"off-axis ratio at {comparison.time:g} s", fontsize=8)
    ax.set_title(title, fontsize=8)
    return ax
