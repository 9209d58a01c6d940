"""Every study script runs (smoke mode) and its published comparison holds."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

STUDIES = Path(__file__).resolve().parents[2] / "studies"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, STUDIES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _pages(path: Path) -> int:
    """Pages of a PDF written by matplotlib (its page objects)."""
    return len(re.findall(rb"/Type\s*/Page\b(?!s)", path.read_bytes()))


SMOKE = {  # study -> (PDF, pages in smoke mode, text it prints)
    "speed_sweep_modes": ("speed_sweep_modes.pdf", 4, "named tracks"),
    "bo105_validation": ("bo105_validation.pdf", 3, "Bo105 80 kt eigenvalues"),
    "lqr_attitude_hold": ("lqr_attitude_hold.pdf", 2, "nonlinear vs linear"),
    "hinf_attitude": ("hinf_attitude.pdf", 2, "gamma SLICOT"),
    "inflow_vs_wake_uh60a": ("inflow_vs_wake_uh60a.pdf", 2, "free wake λ0"),
    "wake_linear_uh60a": ("wake_linear_uh60a.pdf", 2, "on free wake"),
    "uh60a_validation": ("uh60a_validation.pdf", 2, "Term by term at 100 kt"),
    "loop_shaping_uh60a": ("loop_shaping_uh60a.pdf", 2, "Robustness to the inflow model"),
    "free_wake_linear_uh60a": ("free_wake_linear_uh60a.pdf", 2, "off-axis at 1 s"),
    "gain_schedule_uh60a": ("gain_schedule_uh60a.pdf", 4, "Frozen-parameter check"),
    "wake_convergence": ("wake_convergence.pdf", 2, "RMS"),
    "wake_branch": ("wake_branch.pdf", 1, "reached mu 0.27"),
}


def test_every_study_has_a_smoke_test():
    scripts = {p.stem for p in STUDIES.glob("*.py")}
    # wake_hover_uh60a's smoke test is tests/wake/test_study.py
    tested = {"uh60a_blade_modes", "trim_sweeps", "wake_hover_uh60a", *SMOKE}
    assert scripts <= tested, f"add a smoke test for {scripts - tested}"


#: The studies' smoke runs are end-to-end runs (5 s to a minute or more each): opt-in
#: (-m slow). Their steps are checked in the default suite where they are built: the
#: modes, reductions and designs in tests/analysis, the trims in tests/test_trim.py,
#: the wake in tests/wake (the hover and forward-flight trims with the wake, their
#: linear models, the LQR design closed around them, the wake against Pitt–Peters).


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(SMOKE))
def test_control_studies_smoke(name, tmp_path, capsys):
    """Each study runs in smoke mode and writes its PDF with the expected pages; an
    empty figure would have stopped `write_pdf`."""
    pdf, pages, text = SMOKE[name]
    study = _load(name)
    assert study.main(["--smoke", "--out", str(tmp_path)]) == 0
    assert _pages(tmp_path / pdf) == pages
    assert text in capsys.readouterr().out


@pytest.mark.slow
def test_uh60a_blade_modes_study_smoke(tmp_path, capsys):
    study = _load("uh60a_blade_modes")
    assert study.main(["--smoke", "--out", str(tmp_path)]) == 0
    assert _pages(tmp_path / "uh60a_blade_fan_plot.pdf") == 1
    assert "flap1" in capsys.readouterr().out


def test_uh60a_modes_against_bowen_davies_2015():
    """Published UH-60A fan plot at 100% speed (Bowen-Davies 2015): every one of the
    seven lowest modes within 5%. The known differences: lag1 +3.7% (GenHel's lag
    spring KLAG = 15060 ft lb/rad is stiffer than the published model's, whose
    non-rotating lag frequency is 0.28 Hz against our 0.49 Hz), and the close
    flap3/torsion1 pair near 5/rev (+4.3% on the torsion-dominated one)."""
    study = _load("uh60a_blade_modes")
    rows = study.comparison()
    assert len(rows) == len(study.BY_NAME) + len(study.PUBLISHED_LABELS)
    for name, label, ours, theirs in rows:
        assert ours == pytest.approx(theirs, rel=0.05), (name, label)


@pytest.mark.slow
def test_trim_sweeps_study_smoke(tmp_path, capsys):
    study = _load("trim_sweeps")
    assert study.main(["--smoke", "--out", str(tmp_path)]) == 0
    assert _pages(tmp_path / "trim_sweeps.pdf") == 2
    assert "UH-60A trim" in capsys.readouterr().out


def test_uh60a_validation_account_names_the_pieces_towards_genhel():
    """`account_table` lists exactly the differences over its thresholds (0.5 deg, 3 %
    of power, 3 % of stick), each with the two pieces that move it most towards GenHel
    and the difference left with all of GenHel's forms. Made-up retrims around
    GenHel's own curves at 96 kt, so every expected number is known by construction."""
    study = _load("uh60a_validation")
    kt = 96.0
    genhel = {"pitch": study._genhel_at("pitch_attitude", kt), "sideslip": study._genhel_at("sideslip", kt),
              "stabilator": study._genhel_at("stabilator_incidence", kt),
              "stick": study._genhel_collective_at(kt), "power": study._genhel_at("main_rotor_power", kt)}
    offset = {"pitch": 1.2, "sideslip": 0.3, "stabilator": -0.4, "stick": -10.0, "power": -0.05 * genhel["power"]}
    zero = dict.fromkeys(genhel, 0.0)
    terms = {"_base": {k: genhel[k] + offset[k] for k in genhel},
             "a": zero | {"pitch": -0.5, "stick": 2.0, "power": 10.0},
             "b": zero | {"pitch": -0.9, "stick": 6.0},
             "c": zero | {"pitch": +0.3, "stick": 1.0, "power": 20.0},
             "all four interference pieces": zero | {"pitch": -5.0},
             "all of GenHel's forms": zero | {"pitch": -1.0, "stick": 8.0, "power": 25.0}}
    rows = [line for line in study.account_table({kt: terms}) if line.startswith("  96")]
    assert [row.split()[1] for row in rows] == ["pitch", "collective", "MR"]  # sideslip, stabilator under 0.5 deg
    pitch, stick, power = rows
    assert "b -0.90; a -0.50" in pitch and pitch.split()[-1] == "0.20"
    assert "b +6.00; a +2.00" in stick and stick.split()[-1] == "-2.00"
    assert "c +20.00; a +10.00" in power
    assert float(power.split()[-1]) == pytest.approx(offset["power"] + 25.0, abs=0.5)
