"""One loop-shaping design for a set of plant models: the crossover chosen for all of them.

The inflow model changes the aircraft the controller sees (Theodore 2000, Ch. 5): a
design made on one model (dynamic inflow) is flown on an aircraft that may be closer to
another (the free wake, Keller's wake curvature). Where the ν-gap between the models
exceeds the design's b_{P,K} (`helidyn.analysis.design_metrics`), stability on each is
not guaranteed by the loop-shaping margin and has to be measured. `design_for_models`
measures it and chooses by one stated rule:

    the model-following loop-shaping design (`design_loop_shaping`, ``model_following=True``)
    at crossovers s · `CROSSOVER`, s in `CROSSOVER_SCALES`, that is stable with exact
    tracking (steady-state error below `TRACKING_TOLERANCE`) on every model of the set,
    and among those has the smallest largest peak off-axis ratio over the first second
    (`DesignMetrics.peak_off_axis_1s`) over the set; the smaller s on a tie. The peak,
    not the value at 1 s: an off-axis response that crosses zero near 1 s would
    otherwise pick a crossover by chance.

The crossover the rule may reach depends on the design model: with the 8-state model the
rotor is quasi-steady and a crossover much above a quarter of the rotor's frequencies
is not credible (`helidyn.analysis.loop_shaping`, step 2); with the regressing flap kept
(``reduce(lin, keep="rigid_body_with_flap")``, step 7) it is.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from ..errors import AnalysisError, SynthesisError
from ..linear_system import LinearSystem
from .design import Design
from .design_metrics import DesignMetrics, design_metrics
from .loop_shaping import CROSSOVER, design_loop_shaping

__all__ = ["CROSSOVER_SCALES", "TRACKING_TOLERANCE", "ModelSetDesign", "crossover_scale", "design_for_models"]

#: Multiples of `CROSSOVER` tried by `design_for_models`.
CROSSOVER_SCALES = (1.0, 1.25, 1.5, 1.75, 2.0, 2.5)

#: Largest steady-state attitude error (fraction of the command) counted as exact tracking.
TRACKING_TOLERANCE = 1e-6


@dataclass(frozen=True)
class ModelSetDesign:
    """The design `design_for_models` chose and what it measured.

    Attributes
    ----------
    design : Design
        The chosen design (made on the design model).
    scale : float
        Its crossover multiple s (crossovers s · `CROSSOVER` [rad/s]).
    metrics : dict of str to DesignMetrics
        The chosen design closed around each model of the set.
    trials : tuple of (float, dict of str to DesignMetrics or str)
        Every scale tried: the metrics per model, or the reason the synthesis failed.
    """

    design: Design
    scale: float
    metrics: dict
    trials: tuple

    @property
    def worst_off_axis(self) -> float:
        """Largest off-axis ratio at 1 s over the set."""
        return max(m.off_axis_1s for m in self.metrics.values())

    @property
    def worst_peak_off_axis(self) -> float:
        """Largest peak off-axis ratio over the first second over the set (the rule's
        measure)."""
        return max(m.peak_off_axis_1s for m in self.metrics.values())


def crossover_scale(design: Design) -> float:
    """The crossover multiple s of a loop-shaping design (its roll crossover over
    `CROSSOVER`'s); NaN for a design without a crossover (LQR, mixed sensitivity)."""
    crossover = design.weights.get("crossover") if isinstance(design.weights, dict) else None
    return crossover["phi"] / CROSSOVER["phi"] if crossover else math.nan


def _acceptable(metrics: Mapping[str, DesignMetrics]) -> bool:
    return all(m.slowest_root < 0.0 and m.steady_state_error < TRACKING_TOLERANCE for m in metrics.values())


def design_for_models(design_model: LinearSystem, models: Mapping[str, LinearSystem], *,
                      scales=CROSSOVER_SCALES, **options) -> ModelSetDesign:
    """The model-following loop-shaping design for every model of a set (module notes).

    Parameters
    ----------
    design_model : LinearSystem
        The model designed on (a reduced model: the 8-state rigid body, or with the flap).
    models : mapping of str to LinearSystem
        The models it must fly (e.g. the full dynamic-inflow, K_R and free-wake models of
        one speed), by name; each with the states the design feeds back.
    scales : sequence of float
        Crossover multiples tried (positive).
    **options
        Passed to `design_loop_shaping` (not ``crossover`` or ``model_following``).

    Returns
    -------
    ModelSetDesign

    Raises
    ------
    AnalysisError
        If an argument is out of range.
    SynthesisError
        If no scale gives a design stable with exact tracking on every model; the
        message gives each scale's slowest root per model.
    """
    if not isinstance(models, Mapping) or not models:
        raise AnalysisError(f"models must map names to linear models, at least one; got {models!r}")
    for name, lin in models.items():
        if not isinstance(lin, LinearSystem):
            raise AnalysisError(f"models[{name!r}] must be a helidyn linear model; got {type(lin).__name__}")
    try:
        scales = tuple(float(s) for s in scales)
    except (TypeError, ValueError):
        raise AnalysisError(f"scales must be positive numbers; got {scales!r}") from None
    if not scales or not all(s > 0 and math.isfinite(s) for s in scales):
        raise AnalysisError(f"scales must be positive numbers, at least one; got {scales!r}")
    for key in ("crossover", "model_following"):
        if key in options:
            raise AnalysisError(f"design_for_models chooses {key} itself; do not pass it")
    trials, best = [], None
    for s in scales:
        try:
            d = design_loop_shaping(design_model, model_following=True,
                                    crossover={k: s * v for k, v in CROSSOVER.items()}, **options)
        except SynthesisError as exc:
            trials.append((s, str(exc)))
            continue
        metrics = {name: design_metrics(d, lin) for name, lin in models.items()}
        trials.append((s, metrics))
        if _acceptable(metrics):
            worst = max(m.peak_off_axis_1s for m in metrics.values())
            if best is None or worst < best[0]:
                best = (worst, s, d, metrics)
    if best is None:
        lines = [f"×{s:g}: " + (m if isinstance(m, str) else
                                ", ".join(f"{k} {v.slowest_root:+.4f} 1/s" for k, v in m.items()))
                 for s, m in trials]
        raise SynthesisError("no crossover scale gives a design stable with exact tracking on every model "
                             f"({'; '.join(lines)})")
    _, s, d, metrics = best
    return ModelSetDesign(design=d, scale=s, metrics=metrics, trials=tuple(trials))
