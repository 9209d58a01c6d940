"""Dynamic inflow against the free wake on the same trim (UH-60A hover)."""

import math

import pytest

from helidyn.analysis.compare import compare_inflow, drees_kx


def test_drees_limits_and_value():
    """Drees: k_x = 0 in hover; at μ = 0.2, λ = 0.02 it is (4/3)(1 − cos χ − 1.8μ²)/sin χ
    with χ = atan(10): 1.110, written out here independently."""
    assert drees_kx(0.0, 0.05) == 0.0
    chi = math.atan(0.2 / 0.02)
    assert drees_kx(0.2, 0.02) == pytest.approx(4 / 3 * (1 - math.cos(chi) - 0.072) / math.sin(chi), rel=1e-14)
    assert drees_kx(0.2, 0.02) == pytest.approx(1.110, abs=1e-3)


def test_hover_free_wake_against_pitt_peters(uh60a_model, uh60a_trims):
    """Hover, circulation loop on (15°, 3 turns): the wake's mean inflow is within 10%
    of the Pitt–Peters (momentum) λ0 of the trim (measured +3%), its thrust within 10%
    of the trim's (measured −4%: the wake's tip upwash unloads the tip), and the cyclic
    inflow of both is small (|λc|, |λs| below 10% of λ0)."""
    c = compare_inflow(uh60a_model, uh60a_trims[0], dpsi=math.radians(15.0), turns=3, far_turns=1)
    assert c.label == "hover" and c.advance_ratio < 1e-3
    assert c.wake[0] == pytest.approx(c.pitt_peters[0], rel=0.10)
    assert c.thrust_wake == pytest.approx(c.thrust_trim, rel=0.10)
    assert abs(c.wake[1]) < 0.1 * c.wake[0] and abs(c.wake[2]) < 0.1 * c.wake[0]


def test_compare_linear_of_three_models_matches_by_name_and_checks_labels(uh60a_lin):
    """Three models (hover, hover, 80 kt): the two hover columns identical, every row
    named by the first model, the 80 kt column its own eigenvalues of those names
    where it has them; the off-axis ratios a tuple per model; labels checked."""
    import numpy as np

    from helidyn import modes
    from helidyn.analysis.compare import compare_linear
    from helidyn.errors import AnalysisError

    h, f = uh60a_lin[0], uh60a_lin[80]
    cmp = compare_linear(h, h, f, labels=("hover", "hover again", "80 kt"))
    assert cmp.eigenvalues.shape == (len(cmp.names), 3) and len(cmp.names) >= 6
    np.testing.assert_array_equal(cmp.eigenvalues[:, 0], cmp.eigenvalues[:, 1])
    assert all(0.0 < abs(e) <= 10.0 for e in cmp.eigenvalues[:, 0])  # no heading root, none above the limit
    fast = modes(f)
    for name, e in zip(cmp.names, cmp.eigenvalues[:, 2]):
        if name in fast.names and np.isfinite(e):
            assert e in set(fast.eigenvalues) or np.conj(e) in set(fast.eigenvalues)
    assert all(len(v) == 3 for v in cmp.off_axis.values())
    assert "80 kt" in cmp.table().splitlines()[0]
    with pytest.raises(AnalysisError, match="labels are needed"):
        compare_linear(h, h, f)
    with pytest.raises(AnalysisError, match="labels must name each"):
        compare_linear(h, f, labels=("one",))
