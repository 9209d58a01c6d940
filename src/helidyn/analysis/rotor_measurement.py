"""Rotor states measured on the nonlinear model: the blades' multiblade coordinates.

A design with rotor-state feedback (`helidyn.analysis.rotor_state_feedback`) measures
fixed-frame rotor coordinates ("q2_1c", "qd2_0", ...), the states of the linear model.
The nonlinear model carries each blade's modal displacement and velocity in the rotating
frame; at azimuth ψ (of blade 1) the fixed-frame coordinates are (`helidyn.mbc`)

    q_NR = T(ψ)⁻¹ q_R,   q̇_NR = T(ψ)⁻¹ (q̇_R − Ω T′(ψ) q_NR),

and the linear model's rotor states are those of the perturbation y − y*(ψ) from the
periodic trim y*(ψ). The trim is a Fourier series of its harmonics, so y*(ψ) is taken
exactly from its values at 4H + 8 azimuths (H the trim's harmonics) by the discrete
Fourier transform (`trim_series`, `trim_at`). `MeasuredSignals` gives a controller's
measured signals in its order, states of the model and rotor coordinates alike: the one
measurement of `simulate_closed_loop` and of the gain schedule's `simulate_schedule`.
"""

from __future__ import annotations

import numpy as np

from ..errors import AnalysisError

__all__ = ["MeasuredSignals", "RotorMeasurement", "is_rotor_coordinate", "trim_series", "trim_at"]


def is_rotor_coordinate(model, name: str) -> bool:
    """Whether `name` is a multiblade coordinate of one of `model`'s blade modes
    ("q<k>_<harmonic>" or "qd<k>_<harmonic>", harmonic from `helidyn.mbc.harmonic_labels`)."""
    return _parse(model, name) is not None


def _parse(model, name: str):
    """(mode index from 0, harmonic index, velocity?) of a multiblade coordinate, or None."""
    from .. import mbc

    L = model.layout
    head, _, harmonic = str(name).partition("_")
    velocity = head.startswith("qd")
    digits = head[2:] if velocity else head[1:]
    labels = mbc.harmonic_labels(L.n_blades)
    if not (head[:1] == "q" and digits.isdigit() and 1 <= int(digits) <= L.n_modes and harmonic in labels):
        return None
    return int(digits) - 1, labels.index(harmonic), velocity


class RotorMeasurement:
    """The multiblade coordinates `names` of a rotating-frame state.

    Parameters
    ----------
    model : Model
    names : sequence of str
        Multiblade coordinates of the model's blade modes, e.g. ("q2_1c", "qd2_0").

    Raises
    ------
    AnalysisError
        If a name is not such a coordinate.
    """

    def __init__(self, model, names):
        from .. import mbc

        picks = []
        for name in names:
            pick = _parse(model, name)
            if pick is None:
                raise AnalysisError(f"the design measures {name!r}, which is neither a state of the nonlinear model "
                                    f"nor a multiblade coordinate of its {model.layout.n_modes} blade modes")
            picks.append(pick)
        L = model.layout
        self.names = tuple(names)
        self._picks = picks
        self._modes = sorted({mode for mode, _, _ in picks})
        self._blocks = {mode: (L.displacements[mode], L.velocities[mode]) for mode in self._modes}
        self._omega = model.omega
        # T(ψ) column by column (`helidyn.mbc.mbc_matrix`): harmonic n, cos, sin or constant
        labels = mbc.harmonic_labels(L.n_blades)
        self._n = np.array([0.0 if lab in ("0", "d") else float(lab[:-1]) for lab in labels])
        self._cos = np.array([lab.endswith("c") for lab in labels])
        self._sin = np.array([lab.endswith("s") for lab in labels])
        self._constant = np.array([np.ones(L.n_blades) if lab == "0" else (-1.0) ** np.arange(1, L.n_blades + 1)
                                   if lab == "d" else np.zeros(L.n_blades) for lab in labels]).T
        self._offsets = 2 * np.pi * np.arange(L.n_blades) / L.n_blades
        # T(ψ)ᵀ T(ψ) = diag(Nb, Nb/2, ..., Nb): T⁻¹ = diag(1/Nb, 2/Nb, ..., 1/Nb) Tᵀ
        self._inverse_scale = np.where(self._cos | self._sin, 2.0, 1.0) / L.n_blades

    def _transform(self, psi: float) -> tuple[np.ndarray, np.ndarray]:
        """T(ψ) and T′(ψ), shape (Nb, Nb), as `helidyn.mbc.mbc_matrix`."""
        angles = np.outer(psi + self._offsets, self._n)
        c, s = np.cos(angles), np.sin(angles)
        T0 = np.where(self._cos, c, np.where(self._sin, s, self._constant))
        T1 = np.where(self._cos, -self._n * s, np.where(self._sin, self._n * c, 0.0))
        return T0, T1

    def coordinates(self, y: np.ndarray, psi: float) -> np.ndarray:
        """The coordinates of the rotating-frame state `y` (shape (n_states,)) at azimuth
        `psi` [rad], shape (len(names),)."""
        T0, T1 = self._transform(psi)
        inverse = self._inverse_scale[:, None] * T0.T
        q_nr, qd_nr = {}, {}
        for mode, (displacements, velocities) in self._blocks.items():
            q_nr[mode] = inverse @ y[displacements]
            qd_nr[mode] = inverse @ (y[velocities] - self._omega * T1 @ q_nr[mode])
        return np.array([(qd_nr if velocity else q_nr)[mode][h] for mode, h, velocity in self._picks])


class MeasuredSignals:
    """The signals a controller measures, in its order, from the nonlinear model's
    rotating-frame state: a state of the model as it is, a rotor multiblade coordinate
    by `RotorMeasurement`.

    Parameters
    ----------
    model : Model
    names : sequence of str

    Attributes
    ----------
    names, body_names, rotor_names : tuple of str
        All the signals; those that are states of the model; the rotor coordinates.
    body_index : ndarray of int
        Positions of `body_names` in the model's state vector.
    body_slots : ndarray of int
        Positions of `body_names` among `names`.

    Raises
    ------
    AnalysisError
        If a name is neither a state of the model nor a rotor coordinate.
    """

    def __init__(self, model, names):
        L = model.layout
        self.names = tuple(names)
        self.body_names = tuple(s for s in self.names if s in L.names)
        self.rotor_names = tuple(s for s in self.names if s not in L.names)
        self.body_index = np.array([L.index(s) for s in self.body_names], dtype=int)
        self.body_slots = np.array([i for i, s in enumerate(self.names) if s in L.names], dtype=int)
        self._rotor_slots = np.array([i for i, s in enumerate(self.names) if s not in L.names], dtype=int)
        self._rotor = RotorMeasurement(model, self.rotor_names) if self.rotor_names else None

    def perturbation(self, y: np.ndarray, psi: float, body_trim: np.ndarray, trim_state=None) -> np.ndarray:
        """The signals of the state `y` (shape (n_states,)) at azimuth `psi` [rad] less the
        trim's, shape (len(names),): the body ones less `body_trim` (shape
        (len(body_names),)), the rotor ones those of y − `trim_state` (the trim's
        rotating-frame state at `psi`, needed only with rotor coordinates)."""
        out = np.empty(len(self.names))
        out[self.body_slots] = y[self.body_index] - body_trim
        if self._rotor is not None:
            out[self._rotor_slots] = self._rotor.coordinates(y - trim_state, psi)
        return out

    def values(self, y: np.ndarray, psi: float) -> np.ndarray:
        """The signals of the state `y` at azimuth `psi` [rad], shape (len(names),)."""
        return self.perturbation(y, psi, 0.0, np.zeros_like(y))


def trim_series(trim_result) -> np.ndarray:
    """The trim's rotating-frame state as a Fourier series in ψ: coefficients c_k,
    shape (n_k, n_states), complex, with y*(ψ) = Re Σ_k c_k e^{ikψ} (`trim_at`)."""
    from ..trim import _states

    n = 4 * trim_result.harmonics + 8
    samples = _states(trim_result.model, trim_result.condition, trim_result.x, trim_result.harmonics,
                      2 * np.pi * np.arange(n) / n)[0]
    coefficients = np.fft.rfft(samples, axis=0) / n
    k = np.arange(coefficients.shape[0])
    coefficients[(k > 0) & (2 * k != n)] *= 2.0  # the negative frequencies folded onto the positive
    return coefficients


def trim_at(coefficients: np.ndarray, psi: float) -> np.ndarray:
    """y*(ψ) from `trim_series`' coefficients (shape (n_k, n_states)) at `psi` [rad],
    shape (n_states,)."""
    return np.real(np.exp(1j * np.arange(coefficients.shape[0]) * psi) @ coefficients)
