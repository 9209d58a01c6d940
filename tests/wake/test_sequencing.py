"""Grid sequencing: the interpolation of a wake to another grid, and the sequenced solve."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from helidyn.wake import physical_core_wake_options, solve_wake
from helidyn.wake.geometry import make_grid
from helidyn.wake.sequencing import interpolate_wake

R = 8.18


def _analytic(psi, zeta):
    """A smooth skewed, contracting helix with a 4/rev ripple, (…, 3) [m]: a node field
    periodic in ψ and smooth in ζ whose interpolation error is the spline's alone."""
    az = psi - zeta
    r = R * (1.0 - 0.1 * (1.0 - np.exp(-zeta / 3.0)) + 0.01 * np.cos(4.0 * psi))
    return np.stack([r * np.cos(az) + 2.0 * zeta, r * np.sin(az), -0.3 * zeta + 0.05 * np.sin(psi)], axis=-1)


def _solution(dpsi_deg, turns=2, n_a=5):
    g = make_grid(4, math.radians(dpsi_deg), turns, far_turns=1)
    P, Z = np.meshgrid(g.psi, g.zeta, indexing="ij")
    nodes = np.stack([_analytic(P, Z), 0.3 * _analytic(P, Z)], axis=1)  # (n_ψ, 2, n_ζ, 3)
    gamma = 10.0 + np.cos(g.psi)[:, None] * np.linspace(1.0, 2.0, n_a)
    return g, SimpleNamespace(n_blades=4, turns=turns, psi=g.psi, wake_age=g.zeta, bound_circulation=gamma,
                              root_vortex=nodes[None, :, 1], reference_trailers=lambda: nodes.copy())


def test_interpolation_of_a_smooth_wake():
    """A smooth analytic wake on the 15° grid interpolated to 10°: the nodes within
    2e-4 R of the field (cubic splines, error O(Δ⁴), set by the 4/rev ripple at six
    points a period: measured 1.2e-4 R), the bound circulation's cos ψ within 1e-4 m²/s
    (measured 2e-5 of 2 m²/s); onto its own grid it returns the nodes."""
    _, coarse = _solution(15.0)
    fine, _ = _solution(10.0)
    geometry, gamma = interpolate_wake(coarse, fine, 5, root_vortex=True)
    P, Z = np.meshgrid(fine.psi, fine.zeta, indexing="ij")
    exact = np.stack([_analytic(P, Z), 0.3 * _analytic(P, Z)], axis=1)
    assert geometry.shape == exact.shape
    assert np.max(np.abs(geometry - exact)) < 2e-4 * R
    exact_gamma = 10.0 + np.cos(fine.psi)[:, None] * np.linspace(1.0, 2.0, 5)
    assert np.max(np.abs(gamma - exact_gamma)) < 1e-4
    same, _ = interpolate_wake(coarse, make_grid(4, math.radians(15.0), 2, far_turns=1), 5, root_vortex=True)
    np.testing.assert_allclose(same, coarse.reference_trailers(), atol=1e-12 * R)


def test_interpolation_needs_the_same_turns_elements_and_vortices():
    _, coarse = _solution(15.0)
    with pytest.raises(ValueError, match="same blades, turns, blade elements and vortices"):
        interpolate_wake(coarse, make_grid(4, math.radians(10.0), 3, far_turns=1), 5, root_vortex=True)
    with pytest.raises(ValueError, match="same blades, turns, blade elements and vortices"):
        interpolate_wake(coarse, make_grid(4, math.radians(10.0), 2, far_turns=1), 6, root_vortex=True)
    with pytest.raises(ValueError, match="same blades, turns, blade elements and vortices"):
        interpolate_wake(coarse, make_grid(4, math.radians(10.0), 2, far_turns=1), 5, root_vortex=False)


def test_coarse_dpsi_is_checked(uh60a_model, uh60a_trims):
    """A coarse grid finer than the target, without the periodic solve or with a core
    continuation is named before any work; the options sequence a grid only from a
    coarser one and not with a core continuation."""
    options = physical_core_wake_options(uh60a_model, dpsi_deg=15.0)
    with pytest.raises(ValueError, match="coarse_dpsi must be coarser"):
        solve_wake(uh60a_model, uh60a_trims[80], progress=False, **(options | {"coarse_dpsi": math.radians(10.0)}))
    with pytest.raises(ValueError, match="coarse_dpsi needs newton=True"):
        solve_wake(uh60a_model, uh60a_trims[80], progress=False,
                   **(options | {"coarse_dpsi": math.radians(30.0), "newton": False}))
    with pytest.raises(ValueError, match="coarse_dpsi"):
        solve_wake(uh60a_model, uh60a_trims[80], progress=False, **(options | {"coarse_dpsi": -1.0}))
    with pytest.raises(ValueError, match="coarse_dpsi and core_continuation exclude each other"):
        solve_wake(uh60a_model, uh60a_trims[80], progress=False,
                   **(options | {"coarse_dpsi": math.radians(30.0), "core_continuation": 0.2}))
    sequenced = physical_core_wake_options(uh60a_model, dpsi_deg=10.0, coarse_dpsi_deg=15.0)
    assert sequenced["coarse_dpsi"] == pytest.approx(math.radians(15.0))
    assert physical_core_wake_options(uh60a_model, dpsi_deg=15.0, coarse_dpsi_deg=15.0)["coarse_dpsi"] is None
    assert physical_core_wake_options(uh60a_model, dpsi_deg=10.0, coarse_dpsi_deg=15.0,
                                      continuation_core=0.3)["coarse_dpsi"] is None
    with pytest.raises(ValueError, match="coarse_dpsi_deg"):
        physical_core_wake_options(uh60a_model, coarse_dpsi_deg=0.0)


@pytest.mark.slow
def test_sequenced_wake_converges_on_the_10_degree_grid(uh60a_model):
    """Opt-in (about 4 minutes). The UH-60A at μ = 0.15, `physical_core_wake_options` on
    the 10° grid (2 free + 2 far turns, the far wake on the tip vortex's end velocity,
    the root vortex on the tip's 0.1-chord core) started from the wake solved on the
    15° grid: it converges (|F|∞ < 1e-9; from the helix the continuation stalls at
    |F|∞ 0.08), and its inflow is the 15° wake's within the grids' difference (λ0
    within 5 %, measured 0.0175 against 0.0180, and within 15 % of Pitt–Peters').
    With the root vortex's own half-chord core (the options' default) the sequenced
    solve stalls at |F|∞ 0.17."""
    from helidyn import FlightCondition, trim
    from helidyn.trim import state_at

    model = uh60a_model
    tr = trim(model, FlightCondition(speed=0.15 * model.omega * model.rotor.radius))
    options = dict(far_wake_velocity="tip", coarse_dpsi_deg=15.0, root_core=None)
    fine = solve_wake(model, tr, progress=False, **physical_core_wake_options(model, dpsi_deg=10.0, **options))
    coarse = solve_wake(model, tr, progress=False, **physical_core_wake_options(model, dpsi_deg=15.0, **options))
    assert fine.circulation_history[-1] == 0.0  # finished by the periodic solve
    assert fine.options["coarse_dpsi"] == pytest.approx(math.radians(15.0))
    assert fine.inflow_harmonics[0] == pytest.approx(coarse.inflow_harmonics[0], rel=0.05)
    lam_pp = float(state_at(tr, 0.0)[0][model.layout.inflow_slice][0])
    assert abs(fine.inflow_harmonics[0] / lam_pp - 1.0) < 0.15
