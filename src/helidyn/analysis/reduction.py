"""Model reduction of a linear model: residualisation, truncation, balanced and modal.

Residualisation (quasi-static elimination, Padfield, *Helicopter Flight Dynamics*,
2nd ed., §4.3 and App. 4B): with the states split into kept x₁ and fast x₂ and ẋ₂ = 0,

    A_r = A₁₁ − A₁₂ A₂₂⁻¹ A₂₁,   B_r = B₁ − A₁₂ A₂₂⁻¹ B₂.

Residualising rotor and inflow states gives the 8-state rigid-body model in Padfield's
order [u w q θ v p φ r] (9 states with ψ), the form of his Helisim derivatives; states
that no other state depends on (the heading ψ) are dropped exactly, not residualised.
Truncation drops the states (x₂ = 0). Balanced truncation is python-control's `balred`
(slycot AB09MD: the unstable part is kept whole, Hsu & Hou 1991); its states are
``x1, x2, ...``. Modal truncation keeps the modes below a frequency, in real modal
coordinates named by `modal_state_names`: ``mode{k}`` for a real mode k,
``mode{k}_re`` and ``mode{k}_im`` for an oscillatory one, modes numbered by
increasing |λ| with a complex pair counting once.

Every reduced model reports the error of its frequency response against the full model
over a band (default 0.1–20 rad/s): max_ω σ̄(G(jω) − G_r(jω)) / max_ω σ̄(G(jω)) from the
controls θ0, θ1c, θ1s, θt to the rigid-body outputs u v w p q r φ θ.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from .._checks import count as _count, positive as _positive
from ..errors import AnalysisError, AnalysisTypeError
from ..linear_system import LinearSystem, register, stored

__all__ = ["ReducedModel", "reduce", "refer_to_aircraft_cg", "frequency_response_error", "modal_state_names",
           "RIGID_BODY", "RIGID_BODY_WITH_HEADING", "PILOT_INPUTS", "flap_states", "rotor_states"]

#: Padfield's 8-state rigid-body order (App. 4B).
RIGID_BODY = ("u", "w", "q", "theta", "v", "p", "phi", "r")
RIGID_BODY_WITH_HEADING = RIGID_BODY + ("psi",)
#: The position controls (the rate inputs θ̇ are left out of error measures).
PILOT_INPUTS = ("theta_0", "theta_1c", "theta_1s", "theta_t")


@register("reduced")
@dataclass(frozen=True)
class ReducedModel(LinearSystem):
    """A reduced linear model with its output map and its error against the full model.

    Attributes (besides `helidyn.linear_system.LinearSystem`'s, copied from the full model)
    ----------
    C, D : ndarray, shape (n_out, n_r), (n_out, m)
        Outputs of the reduced model: the kept physical states for residualisation and
        truncation; the rigid-body states of the full model for balanced and modal.
    outputs : tuple of str
    reduction : str
        "residualize", "truncate", "balanced" or "modal".
    full_states : int
        Order of the model it was reduced from.
    band : (float, float)
        Frequency band of the error measure [rad/s].
    error : float
        max_ω σ̄(G − G_r) / max_ω σ̄(G) over the band, from the pilot controls to the
        rigid-body outputs (u v w p q r φ θ, those present).
    error_frequency : float
        Frequency of the largest error [rad/s].
    reference : str
        "airframe" (velocities at the airframe c.g., as the model's states) or
        "aircraft_cg" (at the whole-aircraft c.g., airframe plus blades).

    Notes
    -----
    State names: the kept states for residualisation and truncation; ``x1, x2, ...``
    for balanced truncation; for modal truncation see `modal_state_names`.
    """

    C: np.ndarray = stored("rows_n", default_factory=lambda: np.zeros((0, 0)), repr=False)
    D: np.ndarray = stored("rows_m", default_factory=lambda: np.zeros((0, 0)), repr=False)
    outputs: tuple[str, ...] = stored("names", default=())
    reduction: str = stored("str", default="")
    full_states: int = stored("int", default=0)
    band: tuple[float, float] = stored("floats", default=(0.1, 20.0))
    error: float = stored("float", default=float("nan"))
    error_frequency: float = stored("float", default=float("nan"))
    reference: str = stored("str", default="airframe")

    def to_statespace(self):
        """A python-control StateSpace with named states, inputs and outputs."""
        import control

        return control.ss(self.A, self.B, self.C, self.D, states=list(self.states), inputs=list(self.inputs),
                          outputs=list(self.outputs))


def refer_to_aircraft_cg(lin: LinearSystem) -> LinearSystem:
    """Refer the body velocities to the whole-aircraft c.g. (airframe plus blades).

    The model's u, v, w are those of the airframe c.g.; quasi-static disc models
    (Helisim) use the c.g. of the whole aircraft, offset by d = `lin.cg_shift`. The
    exact linear change of state v' = v + ω × d gives A' = T A T⁻¹, B' = T B.
    """
    d = np.asarray(lin.cg_shift, dtype=float)
    names = list(lin.states)
    if not all(s in names for s in ("u", "v", "w", "p", "q", "r")) or not np.any(d):
        return lin
    n = len(names)
    T = np.eye(n)
    u, v, w, p, q, r = (names.index(s) for s in ("u", "v", "w", "p", "q", "r"))
    # ω × d = (q dz − r dy, r dx − p dz, p dy − q dx)
    T[u, q], T[u, r] = d[2], -d[1]
    T[v, r], T[v, p] = d[0], -d[2]
    T[w, p], T[w, q] = d[1], -d[0]
    Ti = np.linalg.inv(T)
    import dataclasses

    return dataclasses.replace(lin, A=T @ lin.A @ Ti, B=T @ lin.B, cg_shift=np.zeros(3))


def _response(A, B, C, D, w):
    """G(jω) for each ω, shape (n_w, n_out, m)."""
    n = A.shape[0]
    eye = np.eye(n)
    return np.array([C @ np.linalg.solve(1j * wk * eye - A, B) + D for wk in w])


def frequency_response_error(full: LinearSystem, A, B, C, D, *, outputs, inputs=PILOT_INPUTS,
                             band=(0.1, 20.0), points: int = 200):
    """Relative frequency-response error of a reduced model against a full one.

    Parameters
    ----------
    full : LinearSystem
        The full model (outputs are its states named in `outputs`).
    A, B, C, D : ndarray
        The reduced model; C and D map to `outputs`.
    outputs, inputs : sequence of str
    band : (float, float)
        [rad/s].

    Returns
    -------
    error, frequency : float
        max_ω σ̄(G − G_r) / max_ω σ̄(G) and the frequency of the largest error [rad/s].
    """
    w = np.logspace(math.log10(band[0]), math.log10(band[1]), points)
    ii = [full.inputs.index(s) for s in inputs if s in full.inputs]
    oo = [full.states.index(s) for s in outputs]
    Cf = np.eye(full.A.shape[0])[oo]
    G = _response(full.A, full.B[:, ii], Cf, np.zeros((len(oo), len(ii))), w)
    Gr = _response(A, B[:, ii], C, D[:, ii], w)
    sig = np.linalg.norm(G, ord=2, axis=(1, 2))
    err = np.linalg.norm(G - Gr, ord=2, axis=(1, 2))
    k = int(np.argmax(err))
    return float(err[k] / sig.max()), float(w[k])


def flap_states(lin: LinearSystem) -> tuple[str, ...]:
    """The cyclic multiblade coordinates of the first flap mode and their rates (the
    regressing and advancing flap; e.g. ("q2_1c", "q2_1s", "qd2_1c", "qd2_1s") on the
    UH-60A, whose first mode is the lag mode), from the model's ``rotor_modes``.

    Raises
    ------
    AnalysisError
        If the model names no flap mode or lacks its cyclic coordinates.
    """
    return _first_flap_coordinates(lin, ("1c", "1s"), "flap coordinates")


def rotor_states(lin: LinearSystem) -> tuple[str, ...]:
    """The rotor states a rotor-state-feedback design measures: the first flap mode's
    collective and cyclic multiblade coordinates and their rates, i.e. coning and the
    tip-path plane's tilt (on the UH-60A, whose first mode is the lag mode: ("q2_0",
    "q2_1c", "q2_1s", "qd2_0", "qd2_1c", "qd2_1s")).

    Why coning besides the cyclic flap (`flap_states`), measured on the UH-60A with
    `helidyn.analysis.rotor_state_feedback`'s weights and their neighbours (rotor scale
    ×0.3 to ×3, control scale ×1 to ×2) at 0, 40, 80 and 120 kt on the full models with
    dynamic inflow, K_R = 1.5 and the free wake: with coning, every design keeps the
    dynamic-inflow and free-wake models stable and the peak off-axis response over the
    first second within 0.081; with the cyclic flap alone, one of them leaves the 80 kt
    free-wake model unstable (+0.24 ± 3.3j 1/s) and the peak reaches 0.11. With the
    first lag mode's cyclic coordinates in place of coning, a coning–lag mode near 30
    rad/s goes unstable on every model for some of those weights (at 80 kt with the
    control scale doubled, +5.9 1/s on dynamic inflow).

    Raises
    ------
    AnalysisError
        If the model names no first flap mode or lacks its coordinates.
    """
    return _first_flap_coordinates(lin, ("0", "1c", "1s"), "rotor coordinates")


def _first_flap_coordinates(lin: LinearSystem, harmonics, what: str) -> tuple[str, ...]:
    """The first flap mode's multiblade coordinates of `harmonics`, then their rates,
    from the model's ``rotor_modes``; an `AnalysisError` naming `what` if any is
    missing."""
    modes = tuple(getattr(lin, "rotor_modes", ()) or ())
    if "flap1" not in modes:
        raise AnalysisError(f"the model names no first flap mode (its rotor modes: {modes or 'none'})")
    k = modes.index("flap1") + 1
    names = tuple(f"{q}{k}_{h}" for q in ("q", "qd") for h in harmonics)
    missing = [s for s in names if s not in lin.states]
    if missing:
        raise AnalysisError(f"the model lacks the {what} {missing}")
    return names


_KEEP_CHOICES = ("'rigid_body', 'rigid_body_with_heading', 'rigid_body_with_flap', 'rigid_body_with_rotor' or a "
                 "list of state names")


def _keep_list(lin: LinearSystem, keep) -> list[str]:
    if isinstance(keep, str):
        table = {"rigid_body": RIGID_BODY, "rigid_body_with_heading": RIGID_BODY_WITH_HEADING}
        if keep == "rigid_body_with_flap":
            table[keep] = RIGID_BODY + flap_states(lin)
        elif keep == "rigid_body_with_rotor":
            table[keep] = RIGID_BODY + rotor_states(lin)
        if keep not in table:
            raise AnalysisError(f"keep must be {_KEEP_CHOICES}; got {keep!r}")
        keep = table[keep]
    try:
        keep = list(keep)
    except TypeError:
        raise AnalysisError(f"keep must be {_KEEP_CHOICES}; got {keep!r}") from None
    if not keep or len(set(keep)) != len(keep):
        raise AnalysisError(f"keep must name each kept state once, at least one; got {keep}")
    missing = [s for s in keep if s not in lin.states]
    if missing:
        raise AnalysisError(f"states {missing} are not in the model (its states: {', '.join(lin.states)})")
    return keep


def reduce(lin: LinearSystem, *, keep="rigid_body", method: str = "residualize", order: int | None = None,
           max_frequency: float | None = None, reference: str = "airframe", band=(0.1, 20.0)) -> ReducedModel:
    """Reduce a linear model.

    Parameters
    ----------
    lin : LinearSystem
    keep : "rigid_body", "rigid_body_with_heading", "rigid_body_with_flap", "rigid_body_with_rotor" or sequence of str
        States kept, in the order given ("rigid_body" is Padfield's
        [u w q θ v p φ r]; "rigid_body_with_flap" adds the first flap mode's cyclic
        coordinates and rates, `flap_states`; "rigid_body_with_rotor" the first flap
        mode's collective and cyclic coordinates and rates, `rotor_states`), for residualisation and truncation; for
        balanced and modal reduction they are the outputs.
    method : {"residualize", "truncate", "balanced", "modal"}
    order : int, optional
        "balanced": states of the balanced model (default: as many as `keep`);
        "modal": the number of slowest modes kept (a complex pair counts two). From 1
        to the model's order; not used by "residualize" and "truncate".
    max_frequency : float, optional
        "modal": keep the modes with |λ| ≤ this [rad/s] (default 10 rad/s if `order` is
        not given).
    reference : {"airframe", "aircraft_cg"}
        Point to which u, v, w refer (`refer_to_aircraft_cg`).
    band : (float, float)
        Band of the reported frequency-response error [rad/s].

    Returns
    -------
    ReducedModel

    Raises
    ------
    AnalysisError
        If an option is unknown or out of its range, or a state is not the model's
        (a `ValueError`).
    AnalysisTypeError
        If `lin` is not a linear model (a `TypeError`).
    """
    if not isinstance(lin, LinearSystem):
        raise AnalysisTypeError(f"lin must be a helidyn linear model (LinearModel, ReducedModel); got "
                                f"{type(lin).__name__}")
    if not isinstance(method, str) or method not in ("residualize", "truncate", "balanced", "modal"):
        raise AnalysisError(f"method must be 'residualize', 'truncate', 'balanced' or 'modal'; got {method!r}")
    if reference not in ("airframe", "aircraft_cg"):
        raise AnalysisError(f"reference must be 'airframe' or 'aircraft_cg'; got {reference!r}")
    if order is not None:
        if method in ("residualize", "truncate"):
            raise AnalysisError(f"order is for method='balanced' or 'modal'; method={method!r} keeps the states of "
                                "`keep`")
        order = _count("order", order, 1, len(lin.states), value_error=AnalysisError, type_error=AnalysisError)
    if max_frequency is not None:
        max_frequency = _positive("max_frequency", max_frequency, unit=" [rad/s]", error=AnalysisError)
    try:
        lo, hi = (float(b) for b in band)
    except (TypeError, ValueError):
        raise AnalysisError(f"band must be two frequencies (low, high) [rad/s]; got {band!r}") from None
    if not (0 < lo < hi < math.inf):
        raise AnalysisError(f"band must be two finite frequencies 0 < low < high [rad/s]; got {band!r}")
    full = refer_to_aircraft_cg(lin) if reference == "aircraft_cg" else lin
    keep = _keep_list(full, keep)
    A, B = np.asarray(full.A), np.asarray(full.B)
    n, m = B.shape
    k1 = [full.states.index(s) for s in keep]
    k2 = [i for i in range(n) if i not in k1]
    outputs = tuple(keep)
    if method in ("residualize", "truncate"):
        Ar = A[np.ix_(k1, k1)]
        Br = B[k1]
        # eliminated states nothing depends on (the heading ψ) drop out exactly
        k2 = [i for i in k2 if np.any(A[:, i] != 0.0)]
        if method == "residualize" and k2:
            A22 = A[np.ix_(k2, k2)]
            cond = np.linalg.cond(A22)
            if not np.isfinite(cond) or cond > 1e14:
                raise AnalysisError(f"cannot residualise: the eliminated block is singular (condition {cond:.3g}); "
                                    "keep its integrators (e.g. psi) among the kept states")
            X = np.linalg.solve(A22, np.concatenate([A[np.ix_(k2, k1)], B[k2]], axis=1))
            Ar = Ar - A[np.ix_(k1, k2)] @ X[:, : len(k1)]
            Br = Br - A[np.ix_(k1, k2)] @ X[:, len(k1):]
        C = np.eye(len(k1))
        D = np.zeros((len(k1), m))
        states = tuple(keep)
    elif method == "balanced":
        import control

        sys = control.ss(A, B, np.eye(n)[k1], np.zeros((len(k1), m)))
        r = control.balred(sys, order or len(k1), method="truncate", alpha=-1e-6)
        Ar, Br, C, D = (np.asarray(x) for x in (r.A, r.B, r.C, r.D))
        states = tuple(f"x{i + 1}" for i in range(Ar.shape[0]))
    else:
        Ar, Br, C, D, states = _modal(full, k1, order, max_frequency)
    if not np.all(np.isfinite(Ar)) or not np.all(np.isfinite(Br)):
        raise AnalysisError(f"reduction by {method!r} produced non-finite matrices")
    rigid = tuple(s for s in ("u", "v", "w", "p", "q", "r", "phi", "theta") if s in outputs)
    ro = [outputs.index(s) for s in rigid]
    err, w_err = frequency_response_error(full, Ar, Br, C[ro], D[ro], outputs=rigid, band=band)
    return ReducedModel(A=Ar, B=Br, states=states, inputs=tuple(full.inputs), **_shared(full), C=C, D=D,
                        outputs=outputs, reduction=method, full_states=n, band=tuple(band), error=err,
                        error_frequency=w_err, reference=reference)


def _shared(full: LinearSystem) -> dict:
    """The provenance fields of `LinearSystem` (all but the matrices and names) of `full`."""
    skip = {"A", "B", "states", "inputs"}
    return {f.name: getattr(full, f.name) for f in fields(LinearSystem) if f.name not in skip}


def modal_state_names(eigenvalues) -> tuple[str, ...]:
    """State names of a modal truncation, one mode number per mode.

    The kept modes are numbered 1, 2, ... in the order of the eigenvalues (increasing
    |λ|), a complex pair counting as one mode: a real mode k gives the state
    ``mode{k}``, an oscillatory mode k the two states ``mode{k}_re`` and
    ``mode{k}_im`` (the real and imaginary parts of its eigenvector as coordinates).

    Parameters
    ----------
    eigenvalues : sequence of complex
        The kept eigenvalues, each complex pair as two adjacent entries.

    Returns
    -------
    tuple of str
        One name per state.

    Examples
    --------
    >>> modal_state_names([-0.1, -0.5 + 1j, -0.5 - 1j, -2.0])
    ('mode1', 'mode2_re', 'mode2_im', 'mode3')
    """
    lam = np.asarray(eigenvalues, dtype=complex)
    names, i, k = [], 0, 1
    while i < lam.size:
        if abs(lam[i].imag) > 1e-12 * max(abs(lam[i]), 1.0):
            names += [f"mode{k}_re", f"mode{k}_im"]
            i += 2
        else:
            names.append(f"mode{k}")
            i += 1
        k += 1
    return tuple(names)


def _modal(full: LinearSystem, outputs_idx, order, max_frequency):
    """Real modal truncation: keep the slowest modes, in real modal coordinates."""
    lam, V = np.linalg.eig(full.A)
    idx = np.argsort(np.abs(lam), kind="stable")
    lam, V = lam[idx], V[:, idx]
    if order is None:
        wmax = 10.0 if max_frequency is None else float(max_frequency)
        nk = int(np.sum(np.abs(lam) <= wmax))
    else:
        nk = int(order)
    # do not split a complex pair
    if 0 < nk < lam.size and abs(lam[nk - 1].imag) > 0 and np.isclose(lam[nk], lam[nk - 1].conjugate()):
        nk += 1
    # real basis: for each pair (v, v̄) use Re v, Im v
    cols = []
    i = 0
    while i < nk:
        if abs(lam[i].imag) > 1e-12 * max(abs(lam[i]), 1.0):
            cols += [V[:, i].real, V[:, i].imag]
            i += 2
        else:
            cols.append(V[:, i].real)
            i += 1
    names = modal_state_names(lam[:nk])
    W = np.array(cols).T  # (n, nk): x ≈ W z
    # the oblique projection of the kept invariant subspace: z = (left eigenvectors) x
    Vi = np.linalg.inv(V)
    rows = []
    i = 0
    while i < nk:
        if abs(lam[i].imag) > 1e-12 * max(abs(lam[i]), 1.0):
            rows += [2 * Vi[i].real, -2 * Vi[i].imag]
            i += 2
        else:
            rows.append(Vi[i].real)
            i += 1
    Lp = np.array(rows)  # Lp W = I
    Ar = Lp @ full.A @ W
    Br = Lp @ full.B
    C = W[outputs_idx]
    D = np.zeros((len(outputs_idx), full.B.shape[1]))
    return Ar, Br, C, D, tuple(names)
