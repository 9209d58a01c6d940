"""PDF assembly: pages written atomically, empty figures refused; the contents list every page; the
free-wake and loop-shaping pages drawn inside an A4 page in type of 7 pt or more (made-up inputs, seconds)."""

import functools

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from helidyn.report.pdf import text_page, write_pdf  # noqa: E402


def test_write_pdf_pages_and_empty_figure(tmp_path):
    fig, ax = plt.subplots()
    ax.plot([0, 1], [1, 0])
    path = tmp_path / "sub" / "r.pdf"
    assert write_pdf(path, [fig, text_page("t", ["a line"])]) == 2
    assert path.read_bytes().startswith(b"%PDF")
    empty, _ = plt.subplots()
    with pytest.raises(ValueError, match=r"pages \[2\]"):
        write_pdf(tmp_path / "bad.pdf", [text_page("t", ["x"]), empty])
    assert not (tmp_path / "bad.pdf").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sub"]  # no temporary left behind


def test_contents_lists_every_page():
    """One line per page, the title page's own included; a section of several pages
    has a line for each, so the list ends at the report's last page."""
    from helidyn.report.pdf import contents

    lines = contents([("trim", ["a"]), ("modal tables", ["b", "c"]), ("last", ["d"])])
    assert lines == ["  1 this page", "  2 trim", "  3 modal tables (1 of 2)", "  4 modal tables (2 of 2)",
                     "  5 last"]


def test_outside_page_finds_a_clipped_title_and_passes_a_wrapped_one():
    from helidyn.report.pdf import _page, _suptitle, outside_page, small_type

    long = "a page title far too long for the width of an A4 page at this size of type, " * 3
    fig, ax = _page()
    ax.plot([0, 1], [1, 0])
    fig.suptitle(long, fontsize=11)
    assert outside_page(fig) == [long]
    fig2, ax2 = _page()
    ax2.plot([0, 1], [1, 0])
    _suptitle(fig2, long)
    ax2.legend(["x"], fontsize=6)
    assert outside_page(fig2) == [] and small_type(fig2) == ["x"]
    plt.close("all")


def _fake_lin(shift=0.0):
    from types import SimpleNamespace

    import numpy as np

    A = np.array([[-1.0 - shift, 0.3], [-0.2, -1.5]])
    return SimpleNamespace(A=A, B=np.eye(2), states=("p", "q"), inputs=("theta_1c", "theta_1s"))


def _check_page(fig):
    from helidyn.report.pdf import _has_content, outside_page, small_type

    assert tuple(round(x, 2) for x in fig.get_size_inches()) == (8.27, 11.69)
    assert _has_content(fig)
    assert outside_page(fig) == []
    assert small_type(fig) == []


@pytest.mark.slow
def test_wake_linear_page_is_drawn_within_the_page():
    """Opt-in (3 s on 2 cores; the report command draws this page). The free-wake page
    as pictures (eigenvalue map, Bode plots, off-axis bars), on
    made-up two-state models: nothing outside the page, no type below 7 pt."""
    from types import SimpleNamespace

    import numpy as np

    from helidyn.analysis.compare import LinearComparison
    from helidyn.report.pdf import _wake_linear_page

    comparison = LinearComparison(labels=("dynamic inflow", "free wake"), names=("phugoid", "Dutch roll"),
                                  eigenvalues=np.array([[0.1 + 0.4j, 0.12 + 0.41j], [-0.3 + 1.5j, -0.35 + 1.45j]]),
                                  off_axis={"q/p, lateral cyclic": (0.13, 0.15), "p/q, longitudinal cyclic": (0.8, -0.2)},
                                  time=1.0)
    wt = SimpleNamespace(controls=np.radians([[16.4, 0.5, -1.4, 24.1], [16.8, 0.47, -1.42, 24.2]]), iterations=6)
    r = SimpleNamespace(ac=SimpleNamespace(name="test"), speeds_kt=(0.0, 80.0), lins=[_fake_lin(), _fake_lin()],
                        wake_linear=[(0.0, wt, (comparison, None, _fake_lin(0.1))),
                                     (80.0, wt, (comparison, np.array([-0.01, -2.0]), _fake_lin(0.2)))])
    fig = _wake_linear_page(r, r.wake_linear)
    _check_page(fig)
    assert len(fig.axes) == 10
    plt.close("all")


def test_wake_linear_pages_two_speeds_a_page_and_the_default_speeds(monkeypatch):
    """Four free-wake speeds make two pages of two columns; the default free-wake speeds
    are hover and the speed nearest 80 kt when it is 60 kt or more."""
    from types import SimpleNamespace

    from helidyn.report import pdf

    drawn = []
    monkeypatch.setattr(pdf, "_wake_linear_page", lambda r, rows: drawn.append(len(rows)) or len(drawn))
    r = SimpleNamespace(ac=SimpleNamespace(name="test"), wake_linear=[(0.0, None, "made up")] * 4)
    assert pdf._wake_linear_pages(r) == [1, 2] and drawn == [2, 2]
    assert pdf.default_wake_speeds((0, 40, 80, 120)) == (0.0, 80.0)
    assert pdf.default_wake_speeds((0, 40)) == (0.0,)
    assert pdf.default_wake_speeds((20, 60, 160)) == (60.0,)
    assert pdf.default_wake_speeds((0.0,)) == (0.0,)


def test_build_report_checks_its_wake_speeds_first(tmp_path):
    """A free-wake speed outside the sweep is a one-line ReportError before any work, and
    nothing is written."""
    from helidyn.errors import ReportError
    from helidyn.report import build_report

    out = tmp_path / "r.pdf"
    with pytest.raises(ReportError, match=r"wake_speeds_kt must be among the report's speeds"):
        build_report("uh60a", speeds_kt=(0.0, 80.0), wake_speeds_kt=(40.0,), out=str(out), progress=False)
    assert not out.exists()



def test_inflow_models_page_is_drawn_within_the_page():
    """The six-inflow-model page on made-up models: eigenvalue map, four rate responses,
    the off-axis bars with signs; nothing outside the page, no small type; and a page
    that says why when fewer than two models were built."""
    from types import SimpleNamespace

    import numpy as np

    from helidyn.analysis.compare import LinearComparison
    from helidyn.report.inflow_models import LABELS, InflowModels, inflow_models_page

    models = {label: _fake_lin(0.1 * k) for k, label in enumerate(LABELS)}
    comparison = LinearComparison(labels=LABELS, names=("roll subsidence",),
                                  eigenvalues=np.array([[-1.0 - 0.1 * k for k in range(6)]], dtype=complex),
                                  off_axis={"q/p, lateral cyclic": tuple(0.1 * k - 0.2 for k in range(6)),
                                            "p/q, longitudinal cyclic": tuple(0.5 - 0.1 * k for k in range(6))},
                                  time=1.0)
    im = InflowModels(speed_kt=80.0, models=models, seconds={"free wake": 51.0, "frozen geometry": 14.0},
                      comparison=comparison, identified=SimpleNamespace(fit_error=[0.05], pitt_peters_error=[0.23]))
    fig = inflow_models_page("test", im)
    _check_page(fig)
    assert len(fig.axes) == 6
    lonely = InflowModels(speed_kt=0.0, models={"dynamic inflow": models["dynamic inflow"]},
                          failed={"free wake": "the wake did not converge"})
    fig = inflow_models_page("test", lonely)
    _check_page(fig)
    assert "the wake did not converge" in fig.axes[0].texts[0].get_text()
    plt.close("all")

@pytest.mark.slow
def test_loop_shaping_pages_are_drawn_within_the_page():
    """Opt-in (13 s on 2 cores; the report command draws these pages). The loop-shaping
    pages on made-up designs: singular values and steps, the
    margins table, b_PK against the ν-gap; nothing outside the page, no small type."""
    from types import SimpleNamespace

    import numpy as np

    from helidyn.analysis.design import LoopMargins
    from helidyn.analysis.design_metrics import BlendInterval, DesignMetrics
    import dataclasses

    from helidyn.report.pdf import _DESIGN_NAMES, _INFLOW_SET, _AttitudeDesign, _LoopShaping, _loop_shaping_pages

    speeds = (0.0, 40.0, 80.0, 120.0)
    inputs = ("theta_0", "theta_1c", "theta_1s", "theta_t")
    margins = LoopMargins(inputs=inputs, gain_margin=np.array([12.0, 8.5, np.inf, 20.0]),
                          phase_margin=np.array([60.0, 55.0, 48.0, np.inf]), crossover=np.ones(4))
    w = np.logspace(-2, 2, 50)
    t = np.linspace(0.0, 6.0, 61)
    step = np.stack([1.0 - np.exp(-t), 0.05 * t * np.exp(-t)], axis=1)
    designs, steps = {}, {}
    for s in speeds:
        for name in _DESIGN_NAMES:
            weights = ({"epsilon": 0.41, "epsilon_max": 0.45, "gamma_factor": 1.1,
                        "crossover": {"phi": 2.5, "theta": 2.0}}
                       if name == "loop shaping" else {})
            d = SimpleNamespace(weights=weights, margins=margins, inputs=inputs)
            others = {"K_R": DesignMetrics(-0.04 if s < 80 else 10.7, 1e-9, 0.8, 0.3 if s < 80 else np.nan)}
            gaps = {"K_R": 0.2} if s else {}
            if s in (0.0, 80.0):  # the free-wake speeds
                others["free wake"] = DesignMetrics(-0.002 if name != "LQR" else 0.01, 1e-9, 0.8, 0.09, 0.2)
                others["hybrid"] = DesignMetrics(-0.003, 1e-9, 0.8, 0.06, 0.11)
                gaps["free wake"], gaps["hybrid"] = 0.07, 0.04
                blends = {"K_R": BlendInterval(-1.0, 3.0, False, False, (-1.0, 3.0), np.zeros(1), np.zeros(1)),
                          "hybrid": BlendInterval(-0.3, 1.62, True, True, (-1.0, 3.0), np.zeros(1), np.zeros(1)),
                          "free wake": BlendInterval(-0.02, 0.8 if name == "LQR" else 1.23, True, True, (-1.0, 3.0),
                                                     np.zeros(1), np.zeros(1))}
            else:
                blends = {}
            designs[s, name] = _AttitudeDesign(design=d, metrics=DesignMetrics(-0.05, 1e-9, 0.8, 0.12), b=0.35,
                                               others=others, gaps=gaps, blends=blends)
            steps[s, name] = {"phi": step, "theta": step[:, ::-1]}
        if s in (0.0, 80.0):
            chosen = SimpleNamespace(weights={"crossover": {"phi": 3.75, "theta": 3.0}}, margins=margins, inputs=inputs)
            designs[s, _INFLOW_SET] = dataclasses.replace(designs[s, "loop shaping MF"], design=chosen, b=0.01)
    designs[120.0, "LQR"] = _AttitudeDesign(design="the Riccati equation has no solution")
    sigma = {s: (w, np.stack([1 / w, 0.1 / w], 1), np.stack([3 / w, 0.3 / w], 1), np.stack([2 / w, 1 / w], 1))
             for s in speeds}
    nonlinear = {"phi": (t[:31], step[:31]), "theta": "the nonlinear closed loop diverged at t = 0.4 s"}
    ls = _LoopShaping(designs=designs, sigma=sigma, t=t, steps=steps, nonlinear_steps=nonlinear, k_mid=2,
                      nonlinear_rotor_state={"phi": "the nonlinear closed loop diverged at t = 1.2 s",
                                             "theta": (t[:31], step[:31, ::-1])},
                      kr_speeds=speeds[1:],
                      note="wake-curvature models (K_R = 1.5) at 40, 80, 120 kt", elapsed=3.0,
                      kr_open_loop={40.0: 0.1, 80.0: 10.7, 120.0: 4.9})
    r = SimpleNamespace(ac=SimpleNamespace(name="test"), speeds_kt=speeds, lins=[SimpleNamespace(A=np.eye(61))],
                        loop_shaping=ls, breakpoints={80.0: ("on a breakpoint",)})
    pages = _loop_shaping_pages(r)
    assert len(pages) == 3  # loops and steps; the designs compared; the designs on every inflow model
    for fig in pages:
        _check_page(fig)
    texts = " ".join(t.get_text() for t in pages[2].findobj(matplotlib.text.Text))
    assert "free wake" in texts and "set ×1.5" in texts
    assert "80 kt the trim sits on a breakpoint" in " ".join(t.get_text() for t in pages[0].findobj(matplotlib.text.Text))
    plt.close("all")


def _made_up_schedule(failed: bool):
    """A ScheduleResults of made-up numbers (or of failure messages)."""
    import numpy as np

    from helidyn.analysis.scheduling import FrozenCheck, ScheduledResponse, SpeedProfile
    from helidyn.report.schedule import CHECK_KT, DESIGN_KT, ScheduleResults

    profile = SpeedProfile(start=0.0, target=51.4, acceleration=1.0, hold=10.0)
    if failed:
        return ScheduleResults(DESIGN_KT, "the frozen check failed: no trim at 110 kt",
                               "the flight failed: the scheduled closed loop diverged at t = 50 s", profile, 1.0)
    kt = np.array(CHECK_KT)
    frozen = FrozenCheck(speeds=kt * 0.5144, max_real=-0.001 - 0.0004 * kt, open_loop_max_real=0.2 - 0.001 * kt)
    t = np.linspace(0.0, profile.duration, 400)
    V = np.array([profile(tk) for tk in t])
    states = np.stack([V, 0.05 * np.sin(t / 9.0), 0.01 * np.cos(t / 5.0)], axis=1)
    flight = ScheduledResponse(t=t, reference=V, airspeed=V + 0.5 * np.sin(t / 20.0), states=states,
                               scheduled_states=states * [1.0, 0.5, 0.2], controls=np.outer(1 + t / 500, [0.28, 0.01,
                                                                                                        -0.03, 0.4]),
                               names=("u", "theta", "phi"), inputs=("theta_0", "theta_1c", "theta_1s", "theta_t"))
    return ScheduleResults(DESIGN_KT, frozen, flight, profile, 40.0)


@pytest.mark.parametrize("failed", [False, True])
def test_schedule_page_is_drawn_within_the_page(failed):
    """The gain-schedule page on made-up results, and with the check and the flight
    failed (their messages shown): within the page, no small type."""
    from helidyn.report.schedule import schedule_page

    fig = schedule_page("test", _made_up_schedule(failed))
    _check_page(fig)
    text = " ".join(t.get_text() for t in fig.findobj(matplotlib.text.Text))
    assert ("diverged at t = 50 s" in text) == failed and ("peak |V − V_ref|" in text) != failed
    plt.close("all")


@pytest.mark.slow
def test_loop_shaping_analysis_at_80_kt(uh60a_aircraft, uh60a_trims, uh60a_lin, monkeypatch):
    """Opt-in (about 20 s: the report's whole 80 kt design analysis, end to end).
    The loop-shaping page's analysis on the UH-60A at 80 kt (seconds: one more trim
    and linearization, with wake curvature): the loop shaping and the LQR closed around
    the full model, b_PK and the ν-gap to the K_R model in [0, 1], the singular values
    and the steps; an H∞ synthesis that fails is recorded as such, not raised."""
    from types import SimpleNamespace

    import numpy as np

    import helidyn.analysis.synthesis as synthesis
    from helidyn import reduce
    from helidyn.errors import SynthesisError
    from helidyn.report.pdf import _kr_models, _loop_shaping

    def no_hinf(*args, **kwargs):
        raise SynthesisError("not computed in this test")

    monkeypatch.setattr(synthesis, "design_hinf", no_hinf)
    from helidyn.analysis import model_set

    # one crossover scale for the inflow-set design (its rule is tested in tests/analysis/test_model_set.py)
    monkeypatch.setattr(model_set, "design_for_models", functools.partial(model_set.design_for_models, scales=(1.0,)))
    lin = uh60a_lin[80]
    lqr = SimpleNamespace(design=synthesis.design_lqr(reduce(lin, keep="rigid_body_with_heading")))
    # the dynamic-inflow model itself stands in for the free-wake one: its ν-gap must be 0
    # and every design's measures on it those on dynamic inflow
    ls = _loop_shaping(uh60a_aircraft, (80.0,), [uh60a_trims[80]], [lin], 0, lqr, "no H-infinity design",
                       "dynamic", free_wake={80.0: {"free wake": lin}},
                       kr_models=_kr_models(uh60a_aircraft, (80.0,), [uh60a_trims[80]], 0.0))
    assert ls.designs[80.0, "H∞ mixed sensitivity"].design == "not computed in this test"
    assert ls.kr_speeds == (80.0,) and np.isfinite(ls.kr_open_loop[80.0])
    for name in ("loop shaping", "LQR", "LQR rotor-state"):
        row = ls.designs[80.0, name]
        assert 0.0 < row.b < 1.0 and 0.0 <= row.gap <= 1.0 and np.isfinite(row.slowest_kr)
        assert row.metrics.slowest_root < 0.0
        assert row.gaps["free wake"] < 1e-6 and row.others["free wake"] == row.metrics
        # every blend of a model with itself is that model: stable over the whole span
        same = row.blends["free wake"]
        assert (same.lower, same.upper) == same.span and not (same.lower_crossed or same.upper_crossed)
        assert set(row.blends) == {"free wake", "K_R"}
    inflow_set = ls.designs[80.0, "loop shaping MF, inflow set"]  # on {dynamic inflow, free wake}
    assert inflow_set.others["free wake"] == inflow_set.metrics and inflow_set.metrics.steady_state_error < 1e-6
    eps = ls.designs[80.0, "loop shaping"].design.weights["epsilon"]
    assert 0.25 < eps < 0.5
    w, sg, sgs, sl = ls.sigma[80.0]
    assert sg.shape == sgs.shape == sl.shape == (w.size, 2)
    phi = ls.steps[80.0, "loop shaping"]["phi"]
    assert phi.shape == (ls.t.size, 2) and 0.9 < phi[-1, 0] < 1.1 and abs(phi[-1, 1]) < 0.1
    assert (80.0, "LQR") in ls.steps
    # the model-following form: decoupled on the full model and on the nonlinear one
    phi_mf = ls.steps[80.0, "loop shaping MF"]["phi"]
    assert 0.9 < phi_mf[-1, 0] < 1.1 and np.max(np.abs(phi_mf[:, 1])) < 0.1
    for cmd, (on, off) in (("phi", (0, 1)), ("theta", (1, 0))):
        tn, yn = ls.nonlinear_steps[cmd]
        k = np.searchsorted(tn, 1.0)
        assert tn[-1] == pytest.approx(6.0) and abs(yn[k, off]) < 0.1 * abs(yn[k, on])
        # the rotor-state LQR on the nonlinear model: decoupled, and it holds the command at
        # 80 kt, where the stabilator schedule's breakpoint makes the loop shaping sag
        tn, yn = ls.nonlinear_rotor_state[cmd]
        k = np.searchsorted(tn, 1.0)
        assert abs(yn[k, off]) < 0.1 * abs(yn[k, on]) and abs(yn[-1, on] - 1.0) < 0.05


def test_text_pages_break_at_a_blank_line_and_keep_every_line():
    """A long table set over pages: every line kept in order, no page over its limit,
    a page broken after a table (at a blank line) rather than inside the next."""
    from helidyn.report.layout import text_pages
    from helidyn.report.pdf import outside_page

    lines = [f"table A row {i}" for i in range(50)] + [""] + [f"table B row {i}" for i in range(40)]
    pages = text_pages("t", lines, per_page=60)
    assert len(pages) == 2
    bodies = [[t.get_text() for t in p.texts][1].split("\n") for p in pages]
    assert bodies[0] == lines[:51] and bodies[1] == lines[51:]
    assert [p.texts[0].get_text() for p in pages] == ["t (1 of 2)", "t (2 of 2)"]
    wide = text_pages("wide", ["x" * 170] * 5)  # set smaller than 7 pt, and within the page
    assert len(wide) == 1 and outside_page(wide[0]) == [] and outside_page(text_page("wide", ["x" * 170])) != []
    plt.close("all")


def test_title_page_names_the_free_wake_speeds():
    from types import SimpleNamespace

    from helidyn.report.pdf import _free_wake_field

    ok, failed = (0.0, object(), ()), (40.0, None, "did not converge")
    assert _free_wake_field(SimpleNamespace(wake_linear=[])).startswith("none")
    assert _free_wake_field(SimpleNamespace(wake_linear=[ok, (80.0, object(), ())])) == (
        "trims with the wake and the six inflow models at 0, 80 kt")
    assert _free_wake_field(SimpleNamespace(wake_linear=[ok, failed])).endswith("(failed at 40 kt)")
    assert _free_wake_field(SimpleNamespace(wake_linear=[failed])).startswith("no trim with the wake converged")


def test_designs_on_every_inflow_model_two_speeds_a_page(monkeypatch):
    """Page 12 takes every speed with a free-wake model, two a page (it had kept only the
    first two); without one it is a text page that says why."""
    from types import SimpleNamespace

    from helidyn.report import pdf

    drawn = []
    monkeypatch.setattr(pdf, "_inflow_models_page", lambda r, ls, speeds: drawn.append(tuple(speeds)) or speeds)
    row = SimpleNamespace(design=object(), others={pdf.FREE_WAKE_LABEL: None})
    speeds = (0.0, 40.0, 80.0, 120.0, 160.0)
    ls = SimpleNamespace(designs={(s, "loop shaping"): row for s in speeds[:4]})
    r = SimpleNamespace(ac=SimpleNamespace(name="test"), speeds_kt=speeds)
    assert len(pdf._inflow_models_pages(r, ls)) == 2
    assert drawn == [(0.0, 40.0), (80.0, 120.0)]
    empty = pdf._inflow_models_pages(r, SimpleNamespace(designs={}))
    assert len(empty) == 1 and drawn == [(0.0, 40.0), (80.0, 120.0)]
    plt.close("all")
