"""The linear model with the free wake (Theodore 2000, Sec. 4.2): no inflow states; at
every perturbation the main-rotor inflow comes from the wake.

The state vector is y = [y_B, y_R] (Theodore 2000, eq. 3.66, without the inflow
states): the Pitt–Peters states are held at the trim's, and the inflow at the blade
elements is the wake's own at the trim (`helidyn.trim_with_wake`) plus its response
to the perturbation.

The wake's response is quasi-steady: a perturbation δx of a fixed-frame coordinate
(body velocity or rate, a multiblade coordinate of a blade mode or its rate, a
control) held over the revolution changes the blade kinematics at every wake azimuth
to y*(ψ_j) + 𝒯(ψ_j) δx (`helidyn.mbc.state_transform`), and the periodic wake
re-converges to it: its geometry, its circulation and the inflow δλ_c(ψ, r) they induce
at the blade elements, computed by the tangent of the wake's equations
(`helidyn.wake.periodic.PeriodicWake.tangent`; one linear solve per column) and kept
to the trim's azimuthal harmonics. Options:

* ``geometry="relaxed"`` (the "re-relaxed" wake): geometry and circulation respond;
* ``geometry="frozen"``: the free-vortex nodes held at the trim's, only the
  circulation responds, through the influence of the fixed vortex lines (the blades'
  bound and near-wake vortices move with the blades).

At each azimuth ψ_k of the linearization (Theodore 2000, Sec. 4.1, steps 2–7) a
perturbation h of rotating-frame state j is the fixed-frame perturbation 𝒯⁻¹(ψ_k) e_j h,
so its inflow at blade b's elements is

    δλ_b(r) = h Σ_c [𝒯⁻¹(ψ_k)]_cj δλ_c(r, ψ_k + 2π(b − 1)/Nb),

and the rotating-frame Jacobian with the wake is A_R + (∂f/∂λ) δλ, by central
differences or complex step through the same kernel as every other column; MBC and
averaging as for every model (`helidyn.linearize`).

Not carried by the wake's response: the differential (reactionless) coordinates of a
four-bladed rotor (a wake solved for one blade and repeated cannot hold a perturbation
that differs from blade to blade; their loads trail alternating vortices whose
inflow largely cancels at the disc), attitudes and heading (they do not change the
wake in hub axes), and the tail rotor. Where the wake's loop is slower than the
aircraft (its convection time, about a revolution for the near wake), a quasi-steady
wake overstates the inflow's response at high frequency; the thesis's model makes the
same assumption.
"""

from __future__ import annotations

import math
import time

import numpy as np

from .. import mbc
from ..physics.inflow import ElementInflow, fourier_basis
from ..trim import state_at
from .circulation import blade_kinematics, kinematics_of_states
from .periodic import PeriodicWake

__all__ = ["WAKE_GEOMETRIES", "wake_inflow_sensitivity", "wake_jacobian_increments", "model_without_rate_distortion",
           "states_kept"]

#: The `geometry` options of the free-wake linear model and the `inflow` they record.
WAKE_GEOMETRIES = {"relaxed": "free_wake", "frozen": "free_wake_frozen"}

#: Size of the state and control steps of the tangent, per unit of the physical scale
#: of each (`helidyn.linearize`'s steps are 1e-6 of them): the wake's equations are
#: solved to |F| < 1e-9, so the central difference of the residual stays well above it.
_TANGENT_STEP = 1e-5


def _wake_columns(model) -> list[int]:
    """Fixed-frame state indices whose held perturbation changes the wake: the body
    velocities and rates and the non-differential multiblade coordinates."""
    L = model.layout
    labels = mbc.harmonic_labels(L.n_blades)
    cols = [L.index(n) for n in ("u", "v", "w", "p", "q", "r") if n in L.names]
    for k in range(L.n_modes):
        for j, lab in enumerate(labels):
            if lab != "d":
                cols += [int(L.displacements[k, j]), int(L.velocities[k, j])]
    return cols


def wake_inflow_sensitivity(model, wake_trim, *, scales, geometry: str = "relaxed", tolerance: float = 1e-4,
                            progress: bool = True):
    """Quasi-steady response of the wake's inflow to every fixed-frame state and control.

    Parameters
    ----------
    model : Model
        The model the wake trim was computed with (its element inflow is ignored here).
    wake_trim : WakeTrimResult
    scales : ndarray, shape (n_states + 7,)
        Physical scale of each state and control (`helidyn.linearize`'s); the
        tangent's steps are 1e-5 of them.
    geometry : {"relaxed", "frozen"}
    tolerance : float
        Relative residual of each column's linear solve (1e-4: the linear model's
        eigenvalues to about 4e-4, measured between two solvers that both reach it; a
        column's inflow to 2e-2 at worst, 3e-4 in the median). The columns share one
        Jacobian and a recycled Krylov space (`helidyn.wake.periodic`): UH-60A hover,
        15°, 3 turns, 25 products on the first column and 0–7 from the twentieth on,
        311 in all (1119 without recycling).
    progress : bool

    Returns
    -------
    sensitivity : ndarray, shape (n_states + 7, 1 + 2 Nh, n_a)
        ∂c_n(r)/∂x for the fixed-frame states x (`helidyn.linearize` order, multiblade
        coordinates) and the controls: the change of the Fourier coefficients over the
        blade azimuth of the inflow at each element (`ElementInflow` order), positive
        down, over ΩR, per unit state or control; zero where the wake does not respond
        (module notes).
    info : dict
        ``newton`` (|F| history), ``products`` (GMRES iterations per column),
        ``residuals``, ``elapsed`` [s].
    """
    if geometry not in WAKE_GEOMETRIES:
        raise ValueError(f"geometry must be one of {', '.join(map(repr, WAKE_GEOMETRIES))}; got {geometry!r}")
    t0 = time.perf_counter()
    tr, ws = wake_trim.trim, wake_trim.wake
    base = model.with_element_inflow(None)
    L = base.layout
    n, m = L.n_states, 7
    kin = blade_kinematics(base, tr, ws.psi)
    # frozen: the circulation solved on the wake's own (relaxed) geometry, the small
    # system of (Γ, λ_nw) alone; relaxed: both loops polished by Newton–Krylov
    wake = PeriodicWake.of_solution(base, ws, kin, frozen_geometry=geometry == "frozen")
    newton = wake.solve()
    psi = np.asarray(ws.psi)
    T = np.stack([mbc.state_transform(n, L.displacements, L.velocities, float(p), base.omega)[0] for p in psi])
    nh = int(tr.harmonics)
    basis = fourier_basis(psi, nh)
    columns = _wake_columns(base) + list(range(n, n + m))  # and every control
    sens = np.zeros((n + m, 1 + 2 * nh, base.rotor.ra.size))
    products, residuals = {}, {}
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(columns), desc=f"wake sensitivities ({geometry})", leave=False)
    try:
        for c in columns:
            eps = _TANGENT_STEP * scales[c]
            dy = T[:, :, c] * eps if c < n else 0.0
            du = np.zeros(m)
            if c >= n:
                du[c - n] = eps
            tangent = wake.tangent(kinematics_of_states(base, kin.y + dy, kin.u + du, psi), step=eps,
                                   opposite=kinematics_of_states(base, kin.y - dy, kin.u - du, psi),
                                   tolerance=tolerance)
            coef, *_ = np.linalg.lstsq(basis, tangent.inflow, rcond=None)
            sens[c] = coef
            products[c], residuals[c] = tangent.iterations, tangent.residual
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    return sens, dict(newton=newton, products=products, residuals=residuals, elapsed=time.perf_counter() - t0)


def _element_inflow_fields(sensitivity, psi_k: float, n_blades: int) -> np.ndarray:
    """δλ at every blade's elements per unit fixed-frame column at ψ_k, (n_x, Nb, n_a)."""
    nh = (sensitivity.shape[1] - 1) // 2
    psib = psi_k + 2.0 * math.pi * np.arange(n_blades) / n_blades
    phi = fourier_basis(psib, nh)  # (Nb, 1 + 2Nh)
    return np.einsum("bn,xna->xba", phi, sensitivity)


def wake_jacobian_increments(model, trim_result, psi, sensitivity, method: str):
    """The wake's part of the rotating-frame Jacobians: ΔA_R (N, n, n), ΔB_R (N, n, m).

    At ψ_k the fixed-frame column c's inflow field δλ_c (`_element_inflow_fields`)
    enters the kernel as an element inflow, ∂f/∂x_c = (∂f/∂λ) δλ_c by central
    differences or complex step, and the rotating-frame columns are those of
    𝒯⁻¹(ψ_k) (module notes). Add them to the Jacobians of the same model.

    Parameters
    ----------
    model : Model
        The wake trim's model without its rate distortion
        (`model_without_rate_distortion`).
    trim_result : TrimResult
    psi : ndarray, shape (N,)
    sensitivity : ndarray, shape (n + m, 1 + 2 Nh, n_a)
        `wake_inflow_sensitivity`.
    method : {"central", "complex"}

    Returns
    -------
    dA, dB : ndarray
        Full state order (the inflow states' rows and columns still in: drop them
        with `states_kept`).
    """
    L = model.layout
    n, m = L.n_states, sensitivity.shape[0] - L.n_states
    dA = np.zeros((len(psi), n, n))
    dB = np.zeros((len(psi), n, m))
    active = np.flatnonzero(np.any(sensitivity != 0.0, axis=(1, 2)))
    for k, p in enumerate(psi):
        if active.size == 0:
            break
        y0, u0 = state_at(trim_result, float(p))
        fields = _element_inflow_fields(sensitivity[active], float(p), L.n_blades)  # (n_active, Nb, n_a)
        if method == "complex":
            h = 1e-30
            D = model._run(y0, u0, p, diagnostics=False, element_inflow=1j * h * fields)[0].imag / h
        else:  # steps of 1e-7 in the largest element inflow of each column (λ ≈ 0.05)
            h = 1e-7 / np.maximum(np.abs(fields).max(axis=(1, 2)), 1e-300)[:, None, None]
            Fp = model._run(y0, u0, p, diagnostics=False, element_inflow=h * fields)[0]
            Fm = model._run(y0, u0, p, diagnostics=False, element_inflow=-h * fields)[0]
            D = (Fp - Fm) / (2.0 * h[:, :, 0])
        wake = np.zeros((n, n + m))
        wake[:, active] = D.T  # ∂f/∂x_c through the wake, fixed-frame columns
        T, _ = mbc.state_transform(n, L.displacements, L.velocities, float(p), model.omega)
        dA[k] = wake[:, :n] @ np.linalg.inv(T)
        dB[k] = wake[:, n:]
    return dA, dB


def states_kept(model) -> np.ndarray:
    """Indices of the states of the free-wake linear model: all but the inflow states."""
    L = model.layout
    return np.setdiff1d(np.arange(L.n_states), np.arange(L.n_states)[L.inflow_slice])


def model_without_rate_distortion(model):
    """The model with its element inflow's rate distortion removed (the wake's response
    replaces it in the free-wake linear model)."""
    ei = model.element_inflow
    if ei is None:
        raise ValueError("the model carries no element inflow: pass the model of a trim with the wake "
                         "(helidyn.trim_with_wake(...).model)")
    return model.with_element_inflow(ElementInflow(radii=ei.radii, coefficients=ei.coefficients,
                                                   reference_rates=ei.reference_rates, source=ei.source))
