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
