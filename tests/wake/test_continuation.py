"""Core continuation of the periodic wake (`helidyn.wake.continuation`): it ends on the
wake solved directly at the target core, on the target's own equations, and bad
arguments are named."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from helidyn import FlightCondition, trim
from helidyn.wake import PeriodicWake, physical_core_wake_options, solve_wake
from helidyn.wake.circulation import blade_kinematics
from helidyn.wake.continuation import continue_in_core
from helidyn.wake.periodic import stalled

CHORD = 0.527
MU = 0.3


@pytest.fixture(scope="module")
def fast_trim(uh60a_model):
    """The UH-60A at μ = 0.3 (129 kt), where the physical-core wake converges directly."""
    model = uh60a_model
    return trim(model, FlightCondition(speed=MU * model.omega * model.rotor.radius))


@pytest.fixture(scope="module")
def wakes(uh60a_model, fast_trim):
    """The wake at μ = 0.3 (15° grid, 2 free turns and 1 far, `physical_core_wake_options`)
    solved directly and solved with 0.2 chord first, then continued down to 0.1 chord."""
    options = physical_core_wake_options(uh60a_model, dpsi_deg=15.0, free_turns=2, far_turns=1)
    direct = solve_wake(uh60a_model, fast_trim, progress=False, **options)
    continued = solve_wake(uh60a_model, fast_trim, progress=False, **(options | {"core_continuation": 0.2 * CHORD}))
    return direct, continued


@pytest.mark.slow
def test_continuation_ends_on_the_direct_solution(wakes):
    """Opt-in (2 minutes on 2 cores, both solves). Where the wake converges directly, the
    continuation from 0.2 chord ends on the same solution: node by node to 1e-6 R (both
    are solved to |F|∞ < 1e-9; the bound is the solves' tolerance carried through the
    Jacobian, not the path), λ0 and C_T to 1e-6 of their size. Its options name the
    target core and the start."""
    direct, continued = wakes
    assert np.max(np.abs(direct.tip_vortex - continued.tip_vortex)) / direct.radius < 1e-6
    assert continued.inflow_harmonics[0] == pytest.approx(direct.inflow_harmonics[0], rel=1e-6)
    assert continued.thrust_coefficient == pytest.approx(direct.thrust_coefficient, rel=1e-6)
    assert continued.options["initial_core_radius"] == pytest.approx(direct.options["initial_core_radius"])
    assert continued.options["core_continuation"] == pytest.approx(0.2 * CHORD)


@pytest.mark.slow
def test_continued_solution_satisfies_the_target_equations(uh60a_model, fast_trim, wakes):
    """Opt-in, with the test above. The continued wake, evaluated afresh with the
    equations its options rebuild (`PeriodicWake.of_solution`, the 0.1-chord core), has
    |F|∞ below 1e-8: the last step solved the target's equations, not an intermediate
    core's."""
    sol = wakes[1]
    periodic = PeriodicWake.of_solution(uh60a_model, sol, blade_kinematics(uh60a_model, fast_trim, sol.psi))
    assert np.max(np.abs(periodic.residual(periodic.pack()))) < 1e-8


def test_continuation_arguments_are_named():
    """A target not below the start's core and a ratio outside (0, 1) are refused by
    name, before any solve."""
    periodic = SimpleNamespace(problem=SimpleNamespace(initial_core_radius=0.1))
    for target in (0.1, 0.2, 0.0, float("nan")):
        with pytest.raises(ValueError, match="target"):
            continue_in_core(periodic, target)
    with pytest.raises(ValueError, match="first_ratio"):
        continue_in_core(periodic, 0.05, first_ratio=1.2)
    with pytest.raises(ValueError, match="smallest_ratio"):
        continue_in_core(periodic, 0.05, smallest_ratio=0.0)
    for steps in (0, 2.5):
        with pytest.raises(ValueError, match="stall_steps"):
            continue_in_core(periodic, 0.05, stall_steps=steps)


def test_a_stalled_newton_history_is_recognised():
    """A Newton history is stalled when its last n residuals stay above half of the best
    one before them: the Bo105's at μ = 0.05 (0.28 chord, its first eleven residuals) is
    stalled over 10; a history that halves in 9.5 steps, one with fewer than n + 1 entries,
    or the test switched off (None) are not."""
    bo105 = [2.5e-4, 2.7e-4, 2.2e-4, 2.2e-4, 3.5e-4, 2.2e-4, 2.1e-4, 2.3e-4, 2.2e-4, 2.1e-4, 2.1e-4]
    assert stalled(bo105, 10)
    assert not stalled(bo105, None)
    assert not stalled(bo105[:10], 10)
    slow = list(0.1 * 0.5 ** (np.arange(30) / 9.5))
    assert not any(stalled(slow[: n + 1], 10) for n in range(30))
    assert stalled([1.0] + [0.6] * 10, 10) and not stalled([1.0] + [0.6] * 9 + [0.49], 10)


def test_solve_wake_checks_the_continuation_core(uh60a_model, uh60a_trims):
    """`solve_wake` refuses a start core at or below the target core, a negative one and
    a continuation without Newton, by name, before the relaxation."""
    model, tr = uh60a_model, uh60a_trims[0]
    with pytest.raises(ValueError, match="core_continuation must exceed"):
        solve_wake(model, tr, newton=True, core_continuation=0.05 * CHORD, progress=False)
    with pytest.raises(ValueError, match="core_continuation"):
        solve_wake(model, tr, newton=True, core_continuation=-1.0, progress=False)
    with pytest.raises(ValueError, match="core_continuation needs newton"):
        solve_wake(model, tr, core_continuation=0.2 * CHORD, progress=False)
    with pytest.raises(ValueError, match="continuation_core"):
        physical_core_wake_options(model, continuation_core=-0.3)
