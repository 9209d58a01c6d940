"""The command line: summaries and one-line errors."""

from __future__ import annotations

import re

import pytest

from helidyn.cli import main


def test_aircraft_show(capsys):
    assert main(["aircraft", "show", "uh60a", "--modes", "4"]) == 0
    out = capsys.readouterr().out
    for text in ("Lock number", "solidity", "lag1", "flap1", "/rev"):
        assert text in out


def test_aircraft_list(capsys):
    assert main(["aircraft", "list"]) == 0
    assert capsys.readouterr().out.split() == ["bo105", "lynx", "puma", "uh60a"]


def test_bad_file_is_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 3\n")
    assert main(["aircraft", "show", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("helidyn: error: ") and "bad.toml: name" in err


def test_trim_command(tmp_path, capsys):
    import json

    out = tmp_path / "trim.json"
    assert main(["trim", "--aircraft", "bo105", "--speed-kt", "60", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "theta_0" in text and "main-rotor power" in text
    data = json.loads(out.read_text())
    assert data["aircraft"] == "bo105" and data["residual_norm"] < 1e-8
    assert len(data["x"]) == len(data["names"])


def test_trim_command_errors_are_one_line(capsys):
    assert main(["trim", "--aircraft", "bo105", "--speed-kt", "-5"]) == 2
    assert capsys.readouterr().err.startswith("helidyn: error: ")


def test_linearize_command(tmp_path, capsys):
    out = tmp_path / "lin.npz"
    assert main(["linearize", "--aircraft", "bo105", "--speed-kt", "40", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "Linear model of bo105" in text and out.stat().st_size > 1000
    assert main(["linearize", "--aircraft", "bo105", "--speed-kt", "40", "--out", str(tmp_path / "x.txt")]) == 2


@pytest.mark.slow
def test_linearize_with_the_free_wake(tmp_path, capsys):
    """Opt-in (the hover trim with the coarse free wake and its linearization, over a
    minute): `--free-wake`, the trim with the wake, then the linear model, which says
    so. The same trim and linear model in the default suite: tests/wake/test_coupling.py
    (`hover`, `test_linear_model_says_its_inflow`)."""
    from helidyn import LinearModel

    out = tmp_path / "wake.mat"
    assert main(["linearize", "--aircraft", "uh60a", "--speed-kt", "0", "--free-wake", "--coarse-wake",
                 "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "trim with free wake" in text and "dynamic inflow with free wake" in text
    back = LinearModel.load(out)
    assert (back.inflow, back.free_wake) == ("dynamic", True)
    assert main(["linearize", "--aircraft", "uh60a", "--speed-kt", "0", "--coarse-wake"]) == 2
    assert "--coarse-wake needs --free-wake" in capsys.readouterr().err


def test_coarse_wake_needs_free_wake(capsys):
    assert main(["linearize", "--aircraft", "uh60a", "--speed-kt", "0", "--coarse-wake"]) == 2
    assert "--coarse-wake needs --free-wake" in capsys.readouterr().err


@pytest.mark.filterwarnings("default::helidyn.errors.ScheduleBreakpointWarning")
def test_modes_and_design_commands(tmp_path, capsys):
    """The control-design commands end to end on the UH-60A: a saved linear model's
    named modal table and an LQR design that is stable on the full model."""
    lin = tmp_path / "l80.npz"
    assert main(["linearize", "--aircraft", "uh60a", "--speed-kt", "80", "--out", str(lin)]) == 0
    # 80 kt is a breakpoint of the stabilator schedule: said in one line, no source line
    err = capsys.readouterr().err.splitlines()
    assert err and err[0].startswith("helidyn: warning: linearize: uh60a at 80 kt: the trim sits on a breakpoint")
    assert not any("cli.py" in line for line in err)
    assert main(["modes", str(lin), "--max-frequency", "10"]) == 0
    out = capsys.readouterr().out
    assert "Dutch roll" in out and "phugoid" in out
    assert main(["design", "lqr", "--aircraft", "uh60a", "--speed-kt", "80", "--out", str(tmp_path / "d.npz")]) == 0
    out = capsys.readouterr().out
    assert "61 states, stable" in out and "UNSTABLE" not in out
    assert main(["design", "lqr-rsf", "--aircraft", "uh60a", "--speed-kt", "40"]) == 0
    out = capsys.readouterr().out
    assert "rotor-state feedback" in out and "qd2_1s" in out and "14 states" in out
    assert "61 states, stable" in out and "UNSTABLE" not in out
    assert main(["design", "lqr-rsf", "--aircraft", "uh60a", "--speed-kt", "40", "--full"]) == 2
    assert "--full is for LQR only" in capsys.readouterr().err
    assert main(["modes", str(tmp_path / "missing.npz")]) == 2
    assert "no such linear model" in capsys.readouterr().err


@pytest.mark.slow
def test_report_command(tmp_path, capsys):
    """Opt-in (the whole report: trims, linear models, free wake, designs and responses
    at two speeds, minutes): the PDF report, every page a figure with content. Its
    parts are checked in the default suite by tests/analysis, tests/wake and
    tests/report/test_pdf.py."""
    pdf = tmp_path / "r.pdf"
    assert main(["report", "--aircraft", "uh60a", "--speeds-kt", "0,80", "--out", str(pdf), "--quiet"]) == 0
    assert "19 pages" in capsys.readouterr().out
    data = pdf.read_bytes()
    assert data.startswith(b"%PDF") and len(re.findall(rb"/Type\s*/Page\b(?!s)", data)) == 19


@pytest.mark.parametrize("args, option", [
    (["--weight-lb", "-3"], "--weight-lb"), (["--weight-lb", "nan"], "--weight-lb"),
    (["--weight-lb", "500"], "--weight-lb"), (["--cg-fs-in", "900"], "--cg-fs-in"),
    (["--density-altitude-ft", "1e9"], "--density-altitude-ft"), (["--zero-bank", "--bank-deg", "20"], "--zero-bank"),
])
def test_loading_errors_are_one_line(capsys, args, option):
    assert main(["trim", "--aircraft", "uh60a", "--speed-kt", "100", *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("helidyn: error: ") and option in err


def test_trim_at_ballins_loading(capsys):
    """The command of NASA TM-88360's loading: 16,000 lb, FS 351.0 / WL 231.5 in, 5250 ft."""
    assert main(["trim", "--aircraft", "uh60a", "--speed-kt", "100", "--weight-lb", "16000", "--cg-fs-in", "351",
                 "--cg-wl-in", "231.5", "--density-altitude-ft", "5250", "--zero-bank"]) == 0
    out = capsys.readouterr().out
    assert "FS 351.0" in out and "WL 231.5" in out and "density altitude 5250 ft" in out and "zero bank" in out
    phi = float(re.search(r"phi_f\s+(-?[\d.]+) deg", out).group(1))
    assert abs(phi) < 1e-6
