"""Grid sequencing: a wake solved on a coarse grid, interpolated to start a finer one.

On the 10° grid with the physical core the periodic wake equations often do not
converge from the rigid helix and 300 relaxation iterations: the pseudo-transient
continuation (`helidyn.wake.periodic`) wanders at |F|∞ 0.04–0.5 (in a hole of the
15° grid all its steps are accepted with Δτ at 0.1–1: the pseudo-time dynamics of the
wake does not settle, so the steps never become Newton's), and natural continuation
in μ fails even for Δμ = 0.001 because the far wake moves by several core radii
(where the branch of wakes folds, `helidyn.wake.continuation`). Started instead from
the wake of a coarser grid, interpolated (nested iteration, the first half of full
multigrid; Briggs, Henson & McCormick, *A Multigrid Tutorial*, 2nd ed., SIAM 2000,
Ch. 3), the continuation starts near a solution.

Measured (`physical_core_wake_options`, 2 free + 2 far turns, the far wake on the tip
vortex's end velocity, the root vortex on the tip's 0.1-chord core, from the 15°
wake, 2 cores):

* UH-60A: converges at μ = 0.15 (104 s after the 15° wake's 51 s; from the helix it
  stalls at |F|∞ 0.08, the core continuation from 0.3 chord took 51 minutes), 0.2,
  0.3 and 0.35 (15–128 s); not at 0.05, 0.1 and 0.186 (0.05 converges from the helix).
* Bo105: converges at 0.2 and 0.35 and at 0.05; not at 0.1, 0.15 and 0.3 (0.1 and 0.15
  converge from the helix with each trailer's own far-wake velocity). At μ = 0.05 it
  lands on another periodic wake than the core continuation's: λ0 0.0336, k_x 0.21,
  C_T 0.00550 against 0.0419, 0.68, 0.00463 (the 15° wake: 0.0423, 0.68, 0.00458).
  The periodic wake equations have more than one solution there; which one a start
  reaches is not controlled.

So it is a start to try where the helix fails, not a better default. The nodes
r(ψ_j, ζ_k) of each trailer are interpolated by tensor-product cubic splines:
periodic in the azimuth ψ of the blade, not-a-knot along the wake age ζ (the same
turns on both grids), each Cartesian component in the hub axes separately; the bound
circulation Γ(ψ, r) by a periodic cubic spline in ψ at each element.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import CubicSpline

__all__ = ["interpolate_wake"]


def _periodic_spline(x: np.ndarray, values: np.ndarray, axis: int) -> CubicSpline:
    """Periodic cubic spline through values at x = j 2π/n (axis `axis`), closed at 2π."""
    closed = np.concatenate([values, np.take(values, [0], axis=axis)], axis=axis)
    return CubicSpline(np.append(x, 2.0 * math.pi), closed, axis=axis, bc_type="periodic")


def interpolate_wake(solution, grid, n_elements: int, root_vortex: bool) -> tuple[np.ndarray, np.ndarray]:
    """The reference blade's free-vortex nodes and bound circulation of a solved wake
    on another grid of the same turns (`helidyn.wake.sequencing`).

    Parameters
    ----------
    solution : WakeSolution
        The wake solved on its own grid (Δψ₀, N_t turns, Nb blades).
    grid : WakeGrid
        The grid to interpolate to: same blades and turns, any Δψ.
    n_elements : int
        Blade elements of the bound circulation n_a (must match the solution's).
    root_vortex : bool
        Whether the target carries a root vortex (must match the solution's).

    Returns
    -------
    geometry : ndarray, shape (n_ψ, n_tr, n_ζ, 3)
        Nodes [m], hub axes, on `grid`.
    circulation : ndarray, shape (n_ψ, n_a)
        Bound circulation [m²/s] at `grid.psi`.

    Raises
    ------
    ValueError
        If blades, turns, elements or trailers differ (the message names them).
    """
    nodes = solution.reference_trailers()  # (n0, n_tr, n_ζ0, 3)
    gamma = np.asarray(solution.bound_circulation, dtype=float)
    fits = (solution.n_blades == grid.n_blades and solution.turns == grid.turns
            and gamma.shape[1] == int(n_elements) and (solution.root_vortex is not None) == bool(root_vortex))
    if not fits:
        raise ValueError("warm_start from another grid must have the same blades, turns, blade elements and vortices: "
                         f"got {solution.n_blades} blades, {solution.turns} turns, {gamma.shape[1]} elements, "
                         f"root vortex {solution.root_vortex is not None}; expected {grid.n_blades}, {grid.turns}, "
                         f"{int(n_elements)}, {bool(root_vortex)}")
    psi0, zeta0 = np.asarray(solution.psi, dtype=float), np.asarray(solution.wake_age, dtype=float)
    along_psi = _periodic_spline(psi0, nodes, axis=0)(grid.psi)  # (n_ψ, n_tr, n_ζ0, 3)
    geometry = CubicSpline(zeta0, along_psi, axis=2)(grid.zeta)
    circulation = _periodic_spline(psi0, gamma, axis=0)(grid.psi)
    return np.ascontiguousarray(geometry), np.ascontiguousarray(circulation)
