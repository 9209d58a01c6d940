"""`design_for_models`: one model-following loop-shaping design for a set of models, by
its stated rule (stable with exact tracking on each, the smallest largest peak off-axis
response over the first second)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from helidyn.errors import AnalysisError, SynthesisError


@pytest.fixture(scope="module")
def set_80(uh60a_lin):
    """UH-60A at 80 kt: the 8-state design model and the set it must fly, the full
    61-state model and the 8-state model itself (the residualisation as a second plant)."""
    from helidyn import reduce

    red = reduce(uh60a_lin[80])
    return red, {"full": uh60a_lin[80], "8-state": red}


def test_design_for_models_follows_its_rule(set_80):
    from helidyn.analysis.design_metrics import design_metrics
    from helidyn.analysis.loop_shaping import CROSSOVER
    from helidyn.analysis.model_set import TRACKING_TOLERANCE, crossover_scale, design_for_models

    red, models = set_80
    r = design_for_models(red, models, scales=(1.0, 1.5, 2.0))
    assert [s for s, _ in r.trials] == [1.0, 1.5, 2.0]
    assert r.design.weights["crossover"] == {k: r.scale * v for k, v in CROSSOVER.items()}
    assert crossover_scale(r.design) == pytest.approx(r.scale, rel=1e-12)
    # the chosen design, re-measured, is what the result says, and meets the rule's conditions
    for name, lin in models.items():
        m = design_metrics(r.design, lin)
        assert m == r.metrics[name]
        assert m.slowest_root < 0.0 and m.steady_state_error < TRACKING_TOLERANCE
        assert m.peak_off_axis_1s >= m.off_axis_1s
    # and no other acceptable scale has a smaller worst peak off-axis ratio
    for s, ms in r.trials:
        if isinstance(ms, dict) and all(v.slowest_root < 0 and v.steady_state_error < TRACKING_TOLERANCE
                                        for v in ms.values()):
            assert max(v.peak_off_axis_1s for v in ms.values()) >= r.worst_peak_off_axis
    assert r.worst_peak_off_axis == max(m.peak_off_axis_1s for m in r.metrics.values())


def test_design_for_models_says_when_no_scale_flies_every_model(set_80):
    """A plant no attitude loop of these crossovers can hold (every root of the full
    model moved 30 1/s into the right half-plane) makes every scale fail; the message
    gives each scale's slowest root per model."""
    from helidyn.analysis.model_set import design_for_models

    red, models = set_80
    lin = models["full"]
    runaway = dataclasses.replace(lin, A=np.asarray(lin.A) + 30.0 * np.eye(len(lin.states)))
    with pytest.raises(SynthesisError, match=r"no crossover scale .*×1: full -[0-9.]+ 1/s, runaway \+[0-9.]+ 1/s"):
        design_for_models(red, {"full": lin, "runaway": runaway}, scales=(1.0,))


def test_design_for_models_rejects_bad_arguments(set_80):
    from helidyn.analysis.model_set import design_for_models

    red, models = set_80
    for bad in ({}, [models["full"]], None):
        with pytest.raises(AnalysisError, match="models must map names"):
            design_for_models(red, bad)
    with pytest.raises(AnalysisError, match=r"models\['x'\] must be a helidyn linear model"):
        design_for_models(red, {"x": np.eye(3)})
    for bad in ((), (1.0, -1.0), ("fast",), (float("nan"),)):
        with pytest.raises(AnalysisError, match="scales must be positive"):
            design_for_models(red, models, scales=bad)
    with pytest.raises(AnalysisError, match="chooses crossover itself"):
        design_for_models(red, models, crossover={"phi": 1.0, "theta": 1.0})
