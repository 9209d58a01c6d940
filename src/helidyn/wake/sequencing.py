"""Grid sequencing: a wake solved on a coarse grid, interpolated to start a finer one.

On the 10° grid with the physical core the periodic wake equations do not converge
from the rigid helix and 300 relaxation iterations in most of forward flight: the
pseudo-transient continuation (`helidyn.wake.periodic`) wanders at |F|∞ 0.04–0.3,
and natural continuation in μ fails even for Δμ = 0.001 because the far wake moves by
several core radii (Newton's basin). On the 15° grid the same wakes converge. The
15° wake interpolated to the 10° grid is within the finer grid's discretization
error of its solution, close enough for the continuation to converge from it: the
UH-60A at μ = 0.15, 10° grid, 2 free + 2 far turns, converges in 104 s from the
interpolated 15° wake (51 s), where from the helix it stalls at |F|∞ 0.08 after 189 s
and the core continuation from 0.3 chord took 51 minutes. (Nested iteration, the
first half of full multigrid; Briggs, Henson & McCormick, *A Multigrid Tutorial*,
2nd ed., SIAM 2000, Ch. 3.)

The nodes r(ψ_j, ζ_k) of each trailer are interpolated by tensor-product cubic
splines: periodic in the azimuth ψ of the blade, not-a-knot along the wake age ζ (the
same turns on both grids), each Cartesian component in the hub axes separately; the
bound circulation Γ(ψ, r) by a periodic cubic spline in ψ at each element.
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
