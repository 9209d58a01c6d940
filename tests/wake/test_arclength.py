"""Pseudo-arclength continuation of the periodic wake in the blade kinematics
(`helidyn.wake.continuation.follow_kinematics`, `helidyn.continue_wake`): the blend of
two kinematics is that of the blended states, the continued wake is the wake solved
directly for the target, and bad arguments are named."""

from __future__ import annotations

import math
from dataclasses import fields, replace

import numpy as np
import pytest

from helidyn import FlightCondition, trim
from helidyn.trim import state_at
from helidyn.wake import PeriodicWake, WakeNewtonError, continue_wake, forward_flight_wake_options, solve_wake
from helidyn.wake.circulation import blade_kinematics, kinematics_of_states
from helidyn.wake.continuation import blend_kinematics, follow_kinematics

#: Advance ratios of the start and the target of the continuation (UH-60A).
START_MU, TARGET_MU = 0.25, 0.27


def _trim(model, mu):
    return trim(model, FlightCondition(speed=mu * model.omega * model.rotor.radius))


@pytest.fixture(scope="module")
def trims(uh60a_model):
    return _trim(uh60a_model, START_MU), _trim(uh60a_model, TARGET_MU)


@pytest.fixture(scope="module")
def coarse_options(uh60a_model):
    """A 30° grid, 2 free + 1 far turns, the one-chord numerical core, both loops solved
    to |F|∞ < 1e-9 (seconds a wake)."""
    return forward_flight_wake_options(uh60a_model, core=1.0) | {
        "dpsi": math.radians(30.0), "turns": 3, "far_turns": 1, "newton": True, "newton_start": 1.0}


@pytest.fixture(scope="module")
def wakes(uh60a_model, trims, coarse_options):
    """The start's wake, the target's solved directly, the target's continued from the
    start's, and the continuation's accepted steps."""
    start = solve_wake(uh60a_model, trims[0], progress=False, **coarse_options)
    direct = solve_wake(uh60a_model, trims[1], progress=False, **coarse_options)
    steps = []
    continued = continue_wake(uh60a_model, start, trims[0], trims[1], progress=False, on_step=steps.append)
    return start, direct, continued, steps


def test_blended_kinematics_are_those_of_the_blended_states(uh60a_model, trims):
    """`BladeKinematics` is linear in the states and controls: the field-by-field blend at
    s = 0.3 equals the kinematics of (0.7 y_0 + 0.3 y_1, 0.7 u_0 + 0.3 u_1) to round-off
    (1e-12 of each field's size), and s = 0 and 1 give the ends."""
    model = uh60a_model
    psi = np.radians(np.arange(0.0, 360.0, 30.0))
    states = [np.array([np.concatenate(state_at(t, float(p))) for p in psi]) for t in trims]
    n = states[0].shape[1] - 7
    ends = [kinematics_of_states(model, x[:, :n], x[:, n:], psi) for x in states]
    mixed = 0.7 * states[0] + 0.3 * states[1]
    expected = kinematics_of_states(model, mixed[:, :n], mixed[:, n:], psi)
    for s, want in ((0.3, expected), (0.0, ends[0]), (1.0, ends[1])):
        got = blend_kinematics(ends[0], ends[1], s)
        for f in fields(want):
            a, b = np.asarray(getattr(got, f.name)), np.asarray(getattr(want, f.name))
            assert np.allclose(a, b, rtol=0.0, atol=1e-12 * max(float(np.max(np.abs(b))), 1.0)), (s, f.name)


def test_continued_wake_is_the_direct_wake(uh60a_model, trims, wakes):
    """The wake at μ = 0.27 followed from μ = 0.25 ends on the wake `solve_wake` finds
    there from the helix: nodes to 1e-6 R, bound circulation, λ0 and C_T to 1e-6 of
    their size (both solved to |F|∞ < 1e-9; two paths, one root). Its options are the
    start's, and the target's equations rebuilt from them have |F|∞ < 1e-8."""
    _, direct, continued, _ = wakes
    assert np.array_equal(continued.peak_elements, direct.peak_elements)
    assert np.max(np.abs(continued.tip_vortex - direct.tip_vortex)) / direct.radius < 1e-6
    assert np.max(np.abs(continued.root_vortex - direct.root_vortex)) / direct.radius < 1e-6
    scale = np.max(np.abs(direct.bound_circulation))
    assert np.max(np.abs(continued.bound_circulation - direct.bound_circulation)) < 1e-6 * scale
    assert continued.inflow_harmonics[0] == pytest.approx(direct.inflow_harmonics[0], rel=1e-6)
    assert continued.thrust_coefficient == pytest.approx(direct.thrust_coefficient, rel=1e-6)
    assert continued.options == direct.options
    periodic = PeriodicWake.of_solution(uh60a_model, continued, blade_kinematics(uh60a_model, trims[1], continued.psi))
    assert np.max(np.abs(periodic.residual(periodic.pack()))) < 1e-8


def test_the_continuation_records_its_branch(wakes):
    """Each accepted step carries s in (0, 1), its direction ds/dh in [−1, 1], a
    residual below the step tolerance and λ_nw between the start's and the end's
    (μ = 0.25 to 0.27: λ_nw falls monotonically, no fold); the step that lands at
    s = 1 is not among them."""
    start, _, continued, steps = wakes
    assert steps
    assert all(0.0 < st.s < 1.0 and -1.0 <= st.direction <= 1.0 and st.residual < 1e-6 and st.step > 0.0
               for st in steps)
    lam = [start.near_wake_inflow] + [st.near_wake_inflow for st in steps] + [continued.near_wake_inflow]
    assert all(a > b for a, b in zip(lam, lam[1:]))


def test_arguments_are_named(uh60a_model, bo105_model, trims, wakes):
    """Wrong types, a wake of another aircraft, a target on other azimuths, an unsolved
    start and out-of-range step settings are refused by name, before any step."""
    model, start = uh60a_model, wakes[0]
    with pytest.raises(TypeError, match="wake must be a WakeSolution"):
        continue_wake(model, "wake", trims[0], trims[1], progress=False)
    with pytest.raises(TypeError, match="wake_trim"):
        continue_wake(model, start, None, trims[1], progress=False)
    with pytest.raises(TypeError, match="trim_result"):
        continue_wake(model, start, trims[0], 0.27, progress=False)
    with pytest.raises(TypeError, match="model"):
        continue_wake(None, start, trims[0], trims[1], progress=False)
    with pytest.raises(ValueError, match="max_steps"):
        continue_wake(model, start, trims[0], trims[1], max_steps=0, progress=False)
    with pytest.raises(ValueError, match="wake is of the"):
        continue_wake(bo105_model, start, _trim(bo105_model, 0.1), _trim(bo105_model, 0.12), progress=False)
    periodic = PeriodicWake.of_solution(model, start, blade_kinematics(model, trims[0], start.psi))
    target = blade_kinematics(model, trims[1], start.psi)
    with pytest.raises(ValueError, match="azimuths"):
        follow_kinematics(periodic, replace(target, psi=target.psi + 0.1))
    for name in ("first_step", "smallest_step"):
        with pytest.raises(ValueError, match=name):
            follow_kinematics(periodic, target, **{name: 0.0})
    with pytest.raises(ValueError, match="newton_steps"):
        follow_kinematics(periodic, target, newton_steps=0)
    unsolved = periodic.with_problem(periodic.problem, geometry=periodic.geometry * 1.01)
    with pytest.raises(WakeNewtonError, match="not solved"):
        follow_kinematics(unsolved, target)


def test_a_failure_says_where_the_branch_turned():
    """The failure message of a stopped continuation names the folds passed: where
    ds/dh went from positive to negative, the furthest, and the largest s reached."""
    from helidyn.wake.continuation import ArclengthStep, _folds

    def step(s, direction):
        return ArclengthStep(s=s, direction=direction, newton_steps=3, residual=1e-8, near_wake_inflow=0.01,
                             step=0.01, elapsed=1.0)

    path = [step(0.1, 0.9), step(0.7, 0.2), step(0.74, -0.1), step(0.72, -0.3), step(0.73, 0.2), step(0.741, -0.05)]
    text = _folds(path)
    assert "turned back 2 times" in text and "s = 0.74100" in text and "largest s reached 0.74100" in text
    assert _folds(path[:2]) == ""
