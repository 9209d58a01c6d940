"""A finite-state inflow identified from the free wake: Pitt–Peters with its L matrix
and wake curvature fitted to the wake's quasi-steady response.

The thesis's free-wake linear model (`helidyn.wake.linearization`) has no inflow
states: the wake answers every perturbation at once. This module keeps the three
Pitt–Peters states and their apparent mass M, and identifies what the wake says about
their static gains, in the form the model's kernel already solves
(`helidyn.physics.inflow`):

    M dν/dψ + V (L_PP(χ) + ΔL_R(K_R) + D)⁻¹ ν = F,     ν = (λ0, λs, λc),

with D a constant 3 × 3 correction of Peters & HaQuang's L and K_R the wake-curvature
coefficient of Keller / Zhao, Prasad & Peters (ΔL_R from the tip-path-plane rates).
The fit (after the perturbation identification of L matrices from free-wake and
vortex-particle analyses, e.g. Rand, Khromov, Hersey, Celi et al., "Linear inflow and
interference models from high fidelity free wake analysis", AHS Forum 71, 2015):

* the wake's inflow at the trim and its quasi-steady response δλ_c(r, ψ) to each
  fixed-frame state and control c (`wake_inflow_sensitivity`) are reduced to
  Pitt–Peters coordinates by the area-weighted linear fit of the solver
  (`fit_linear_inflow`): ν_w and δν_c;
* the model is evaluated with its inflow states at ν_w + h δν_c and the element
  inflow made up so that the blades see exactly the wake's inflow, with the state and
  control perturbed along c; the blade loads F are then the free-wake model's, and
  the inflow equation's residual ν̇ (mean over the revolution, complex-step
  derivative in h) says how far Pitt–Peters with (D, K_R) is from holding the wake's
  inflow in equilibrium with those loads;
* the residual is expressed as an inflow error, e_c = −J⁻¹ ∂ν̇/∂h with J the
  quasi-steady Jacobian ∂ν̇/∂ν of the model (loads fed back), i.e. the difference of
  the model's quasi-steady inflow response from the wake's, and (D, K_R) minimise
  Σ_c |e_c|²/|δν_c|² + |e_trim|²/|ν_w|² by Gauss–Newton.

`IdentifiedInflow.fit_error` is the relative error |e_c|/|δν_c| per column after the
fit, `pitt_peters_error` the same for Pitt–Peters' own L (D = 0, K_R = 0), so the fit
says what it bought. Columns on which the wake does not answer (attitudes, the
differential coordinates, the tail rotor: `wake_inflow_sensitivity`) do not enter.
The identified model is linear in its gains about the trim it came from: use it near
that flight condition (an identification per speed).
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np

from .. import mbc
from ..physics.inflow import fourier_basis, pitt_peters_L
from ..trim import state_at
from .coupling import pitt_peters_coefficients
from .linearization import model_without_rate_distortion, wake_inflow_sensitivity
from .solution import fit_linear_inflow

__all__ = ["IdentifiedInflow", "identify_inflow", "fit_inflow"]

#: Complex step of the column derivatives (per unit column).
_COMPLEX_STEP = 1e-30

#: Step of the Gauss–Newton Jacobian in the parameters (D entries, K_R).
_PARAMETER_STEP = 1e-4

#: Weight of the regularisation that keeps parameters the data do not see at
#: Pitt–Peters' values (D = 0, K_R = 0), relative to one column's relative error.
_REGULARISATION = 1e-3

#: Columns whose wake response is below this fraction of the largest (per physical
#: scale of the column) are not fitted: the wake barely answers them.
_RESPONSE_FLOOR = 1e-3


@dataclass(frozen=True)
class IdentifiedInflow:
    """Pitt–Peters with L and K_R identified from a free-wake trim (module notes).

    Attributes
    ----------
    correction : ndarray, shape (3, 3)
        D, added to Pitt–Peters' L (shaft axes, order (λ0, λs, λc)).
    wake_curvature : float
        K_R of the wake-curvature terms.
    gain : ndarray, shape (3, 3)
        L_PP(χ*) + D at the trim: the identified L.
    pitt_peters : ndarray, shape (3, 3)
        Peters & HaQuang's L_PP(χ*) at the trim.
    inflow_wake, inflow_pitt_peters : ndarray, shape (3,)
        (λ0, λs, λc) of the wake's inflow at the trim (area-weighted linear fit) and the
        trim's Pitt–Peters states.
    columns : tuple of str
        The fixed-frame states and controls fitted.
    response_wake, response_identified, response_pitt_peters : ndarray, shape (n_c, 3)
        Quasi-steady δν per unit column: the wake's, the identified model's and
        Pitt–Peters' own (with the wake's loads of each column).
    fit_error, pitt_peters_error : ndarray, shape (n_c,)
        |δν_model − δν_wake| / |δν_wake| per column, identified and Pitt–Peters.
    trim_error, trim_error_pitt_peters : float
        |ν_model − ν_w| / |ν_w| at the trim (the inflow the model would settle to with
        the wake trim's loads), identified and Pitt–Peters.
    iterations : int
        Gauss–Newton iterations.
    elapsed : float
        Wall time [s], the wake sensitivities included.
    model : Model
        The finite-state model: the wake trim's aircraft with D and K_R and no element
        inflow; trim and linearize it as any other (linear models record
        ``inflow="wake_identified"``).
    """

    correction: np.ndarray
    wake_curvature: float
    gain: np.ndarray
    pitt_peters: np.ndarray
    inflow_wake: np.ndarray
    inflow_pitt_peters: np.ndarray
    columns: tuple
    response_wake: np.ndarray = field(repr=False)
    response_identified: np.ndarray = field(repr=False)
    response_pitt_peters: np.ndarray = field(repr=False)
    fit_error: np.ndarray = field(repr=False)
    pitt_peters_error: np.ndarray = field(repr=False)
    trim_error: float = math.nan
    trim_error_pitt_peters: float = math.nan
    iterations: int = 0
    elapsed: float = 0.0
    model: object = field(default=None, repr=False)

    def table(self) -> str:
        """The identified L against Pitt–Peters', K_R, and the fit's error by column."""
        rows = ["identified L (Pitt-Peters L in brackets), order (lambda_0, lambda_s, lambda_c):"]
        for i in range(3):
            rows.append("  " + "  ".join(f"{self.gain[i, j]:+8.4f} [{self.pitt_peters[i, j]:+8.4f}]"
                                         for j in range(3)))
        rows.append(f"K_R = {self.wake_curvature:.3f}")
        rows.append(f"trim inflow error: identified {self.trim_error:.1%}, Pitt-Peters {self.trim_error_pitt_peters:.1%}")
        rows.append(f"{'column':>12} {'identified':>11} {'Pitt-Peters':>12}")
        for name, e, e0 in zip(self.columns, self.fit_error, self.pitt_peters_error):
            rows.append(f"{name:>12} {e:11.1%} {e0:12.1%}")
        return "\n".join(rows)


def identify_inflow(wake_trim, *, sensitivity=None, geometry: str = "relaxed", azimuths: int = 24,
                    iterations: int = 20, progress: bool = False) -> IdentifiedInflow:
    """Identify Pitt–Peters' L correction and K_R from the free wake of a trim.

    Parameters
    ----------
    wake_trim : WakeTrimResult
        A trim with the wake (`helidyn.trim_with_wake`), identical blades.
    sensitivity : ndarray, shape (n_states + 7, 1 + 2 Nh, n_a), optional
        The wake's inflow sensitivities (`wake_inflow_sensitivity` with
        `helidyn.linearize`'s scales); computed when not given (the cost of the
        identification: one tangent solve per column).
    geometry : {"relaxed", "frozen"}
        The wake's response when `sensitivity` is computed here.
    azimuths : int
        Azimuths over the revolution at which the inflow equation is averaged (≥ 4 Nb
        is ample).
    iterations : int
        Largest number of Gauss–Newton iterations.
    progress : bool

    Returns
    -------
    IdentifiedInflow

    Raises
    ------
    TypeError
        If `wake_trim` is not a `WakeTrimResult`.
    ValueError
        If the model has dissimilar blades, no dynamic inflow, or `sensitivity` has
        the wrong shape.
    """
    from ..linearize import _scales
    from .coupling import WakeTrimResult

    t0 = time.perf_counter()
    if not isinstance(wake_trim, WakeTrimResult):
        raise TypeError(f"wake_trim must be a helidyn.WakeTrimResult (helidyn.trim_with_wake); got "
                        f"{type(wake_trim).__name__}")
    base = model_without_rate_distortion(wake_trim.model)
    if sensitivity is None:
        _check_model(base)
        scales = np.concatenate([_scales(base), np.full(7, 0.1)])
        sensitivity, _ = wake_inflow_sensitivity(wake_trim.model, wake_trim, scales=scales, geometry=geometry,
                                                 progress=progress)
    found = fit_inflow(base, wake_trim.trim, sensitivity, azimuths=azimuths, iterations=iterations)
    return dataclasses.replace(found, elapsed=time.perf_counter() - t0)


def fit_inflow(model, trim_result, sensitivity, *, azimuths: int = 24, iterations: int = 20) -> IdentifiedInflow:
    """Fit Pitt–Peters' L correction and K_R to a given quasi-steady inflow response.

    The core of `identify_inflow`, for any source of the response (module notes).

    Parameters
    ----------
    model : Model
        Pitt–Peters inflow, identical blades; its element inflow (if any) is the
        source's inflow at the trim less the trim's Pitt–Peters inflow
        (`helidyn.trim_with_wake`), without rate distortion.
    trim_result : TrimResult
        The trim of `model`.
    sensitivity : ndarray, shape (n_states + 7, 1 + 2 Nh, n_a)
        The source's quasi-steady inflow response per unit fixed-frame state and control,
        Fourier coefficients over the blade azimuth at each element
        (`wake_inflow_sensitivity`); zero rows: columns the source does not answer.
    azimuths, iterations : int
        As for `identify_inflow`.

    Returns
    -------
    IdentifiedInflow
    """
    t0 = time.perf_counter()
    _check_model(model)
    L = model.layout
    n, m = L.n_states, 7
    if isinstance(azimuths, bool) or not isinstance(azimuths, (int, np.integer)) or azimuths < 4:
        raise ValueError(f"azimuths must be an integer >= 4; got {azimuths!r}")
    if isinstance(iterations, bool) or not isinstance(iterations, (int, np.integer)) or iterations < 1:
        raise ValueError(f"iterations must be a positive integer; got {iterations!r}")
    sensitivity = np.asarray(sensitivity, dtype=float)
    nh = (sensitivity.shape[1] - 1) // 2 if sensitivity.ndim == 3 else -1
    if sensitivity.shape != (n + m, 1 + 2 * nh, model.rotor.ra.size) or nh < 1:
        raise ValueError(f"sensitivity must have shape ({n + m}, 1 + 2 Nh, {model.rotor.ra.size}) with Nh >= 1 "
                         f"(wake_inflow_sensitivity); got {sensitivity.shape}")
    if not np.all(np.isfinite(sensitivity)) or not np.any(sensitivity):
        raise ValueError("sensitivity must be finite and not all zero")
    problem = _Problem(model, trim_result, sensitivity, int(azimuths))
    p, count = problem.fit(int(iterations))
    e, e_trim = problem.errors(p)
    e0, e0_trim = problem.errors(np.zeros(10))
    D, K_R = p[:9].reshape(3, 3), float(p[9])
    L_pp = problem.pitt_peters_L()
    dnu = problem.dnu
    size = np.linalg.norm(dnu, axis=1)
    return IdentifiedInflow(
        correction=D, wake_curvature=K_R, gain=L_pp + D, pitt_peters=L_pp, inflow_wake=problem.nu_w,
        inflow_pitt_peters=problem.nu_pp, columns=tuple(problem.names), response_wake=dnu,
        response_identified=dnu + e, response_pitt_peters=dnu + e0,
        fit_error=np.linalg.norm(e, axis=1) / size, pitt_peters_error=np.linalg.norm(e0, axis=1) / size,
        trim_error=float(np.linalg.norm(e_trim) / np.linalg.norm(problem.nu_w)),
        trim_error_pitt_peters=float(np.linalg.norm(e0_trim) / np.linalg.norm(problem.nu_w)),
        iterations=count, elapsed=time.perf_counter() - t0,
        model=model.with_element_inflow(None).with_inflow_correction(D, K_R))


def _check_model(model) -> None:
    if model.inflow != "dynamic" or model.dissimilar:
        raise ValueError("the inflow identification needs a model with Pitt-Peters inflow (inflow='dynamic') and "
                         "identical blades")


class _Problem:
    """The model evaluations of the fit: the trim and the fitted columns, batched."""

    def __init__(self, base, trim_result, sensitivity, azimuths: int):
        from ..linearize import _fixed_names, _scales
        from ..model import CONTROL_NAMES

        self.base = base
        L = base.layout
        n, nb = L.n_states, L.n_blades
        self.inflow = L.inflow_slice
        rm = base.rotor
        nh = (sensitivity.shape[1] - 1) // 2
        psi = np.linspace(0.0, 2.0 * math.pi, azimuths, endpoint=False)
        self.psi = psi
        ys, us = zip(*(state_at(trim_result, float(p)) for p in psi))
        self.y0, self.u0 = np.array(ys), np.array(us)
        blades = psi[:, None] + 2.0 * math.pi * np.arange(nb)[None, :] / nb
        self.phi = fourier_basis(blades, nh)  # (n_ψ, Nb, 1 + 2Nh)

        def fit(coef):  # Pitt–Peters coordinates of a field given by its coefficients
            return fit_linear_inflow(fourier_basis(psi, nh) @ coef, rm.ra, psi, rm.wa, rm.radius)

        self.nu_pp = np.mean(self.y0[:, self.inflow], axis=0)
        own = base.element_inflow.coefficients if base.element_inflow is not None else np.zeros((1, rm.ra.size))
        own = np.pad(own, ((0, max(0, 1 + 2 * nh - own.shape[0])), (0, 0)))[: 1 + 2 * nh]
        self.nu_w = self.nu_pp + fit(own)
        # the element inflow at ν_w that leaves the blades the trim's inflow
        self.extra0 = self.phi @ (pitt_peters_coefficients(base, self.nu_pp, nh)
                                  - pitt_peters_coefficients(base, self.nu_w, nh))
        scales = np.concatenate([_scales(base), np.full(7, 0.1)])
        active = np.flatnonzero(np.any(sensitivity != 0.0, axis=(1, 2)))
        dnu = np.array([fit(sensitivity[c]) for c in active])
        size = np.linalg.norm(dnu, axis=1) * scales[active]
        keep = size > _RESPONSE_FLOOR * size.max()
        self.cols, self.dnu = active[keep], dnu[keep]
        names = _fixed_names(base) + tuple(CONTROL_NAMES)
        self.names = [names[c] for c in self.cols]
        # perturbation directions of each column at each azimuth
        T = np.stack([mbc.state_transform(n, L.displacements, L.velocities, float(p), base.omega)[0] for p in psi])
        nc = self.cols.size
        self.dy = np.zeros((nc, azimuths, n))
        self.du = np.zeros((nc, azimuths, 7))
        for i, c in enumerate(self.cols):
            if c < n:
                self.dy[i] = T[:, :, c]
            else:
                self.du[i, :, c - n] = 1.0
            self.dy[i][:, self.inflow] = self.dnu[i]
        # the column's element inflow: the wake's change less its linear part
        lin = np.array([pitt_peters_coefficients(base, d, nh) for d in self.dnu])
        self.dextra = np.einsum("pbn,cna->cpba", self.phi, sensitivity[self.cols] - lin)

    def pitt_peters_L(self) -> np.ndarray:
        """L_PP at the trim, from the flow of the model's diagnostics (mean over ψ)."""
        d = self.base.evaluate(self._states(self.nu_w), self.u0, self.psi, element_inflow=self.extra0).rotor
        lam = float(np.mean(d.lambda_free)) + self.nu_w[0]
        return pitt_peters_L(float(np.mean(d.mu_c)), lam, float(np.mean(d.mu_s)))

    def _states(self, nu):
        y = self.y0.copy()
        y[:, self.inflow] = nu
        return y

    def _rates(self, model):
        """Mean ν̇ at the trim (3,) and ∂ν̇/∂h of every column (n_c, 3) of `model`."""
        h = _COMPLEX_STEP
        nc, na = self.cols.size, self.psi.size
        Y = self._states(self.nu_w)[None] + 1j * h * self.dy  # (n_c, n_ψ, n)
        U = self.u0[None] + 1j * h * self.du
        E = self.extra0[None] + 1j * h * self.dextra
        Y = np.concatenate([self._states(self.nu_w)[None].astype(complex), Y])
        U = np.concatenate([self.u0[None].astype(complex), U])
        E = np.concatenate([self.extra0[None].astype(complex), E])
        P = np.broadcast_to(self.psi, (nc + 1, na))
        out = model._run(Y, U, P, diagnostics=False, element_inflow=E)[0][..., self.inflow]  # (n_c + 1, n_ψ, 3)
        mean = out.mean(axis=1)
        return mean[0].real, mean[1:].imag / h

    def jacobian(self, model) -> np.ndarray:
        """J = ∂ν̇/∂ν (3, 3) of `model` at the trim, quasi-steady (loads fed back)."""
        h = _COMPLEX_STEP
        Y = np.repeat(self._states(self.nu_w)[None].astype(complex), 3, axis=0)
        for k in range(3):
            Y[k][:, self.inflow.start + k] += 1j * h
        E = np.broadcast_to(self.extra0, (3,) + self.extra0.shape) + 0j
        P = np.broadcast_to(self.psi, (3, self.psi.size))
        out = model._run(Y, self.u0[None], P, diagnostics=False, element_inflow=E)[0]
        return (out[..., self.inflow].mean(axis=1).imag / h).T

    def errors(self, p):
        """Inflow errors e_c (n_c, 3) and e_trim (3,) of parameters p (module notes): the
        model's quasi-steady inflow response less the wake's, and the step that takes the
        model's inflow from ν_w to its own equilibrium with the trim's loads."""
        model = self.base.with_inflow_correction(p[:9].reshape(3, 3), float(p[9]))
        r_trim, r_cols = self._rates(model)
        Jinv = np.linalg.inv(self.jacobian(model))
        return -(r_cols @ Jinv.T), -(Jinv @ r_trim)

    def residual(self, p) -> np.ndarray:
        e, e_trim = self.errors(p)
        scale = np.linalg.norm(self.dnu, axis=1)[:, None]
        return np.concatenate([(e / scale).ravel(), e_trim / np.linalg.norm(self.nu_w), _REGULARISATION * p])

    def fit(self, iterations: int):
        """Gauss–Newton on (D, K_R) from Pitt–Peters' values, the Jacobian (central
        differences in the parameters) kept while the steps reduce the residual (a
        chord method: the residual is close to linear in the parameters);
        (p, iterations)."""
        p = np.zeros(10)
        r = self.residual(p)
        G = self._jacobian_in_parameters(p)
        fresh = True
        for it in range(1, iterations + 1):
            step = np.linalg.lstsq(G, -r, rcond=None)[0]
            r_new = self.residual(p + step)
            if r_new @ r_new >= r @ r:
                if fresh:  # no descent from a fresh Jacobian: stop where it was
                    return p, it
                G, fresh = self._jacobian_in_parameters(p), True
                continue
            p, r, fresh = p + step, r_new, False
            if np.linalg.norm(step) < 1e-7 * (1.0 + np.linalg.norm(p)):
                return p, it
        return p, iterations

    def _jacobian_in_parameters(self, p) -> np.ndarray:
        columns = []
        for k in range(p.size):
            dp = np.zeros(p.size)
            dp[k] = _PARAMETER_STEP
            columns.append((self.residual(p + dp) - self.residual(p - dp)) / (2.0 * _PARAMETER_STEP))
        return np.stack(columns, axis=1)
