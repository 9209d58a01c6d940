"""Wake grid, vortex core growth and Landgrebe's generalized hover wake.

Grid (Bagai & Leishman, JAHS 40(3), 1995). The wake of each blade is a tip vortex
trailed from the blade tip; its nodes lie on a (ψ, ζ) grid: ψ_j = j Δψ the azimuth of
the blade that trailed it (time, ψ = Ωt), ζ_k = k Δζ the wake age, k = 0 at the
blade. Here Δψ = Δζ (then the five-point scheme marches along the characteristics
ψ − ζ = const, see `helidyn.wake.relaxation`). Of the N_t turns, the last `far_turns`
are the far wake: they convect with the fluid velocity of the last free node,
averaged over the azimuths (no self-induction of their own; each trailer's own, or
the tip vortex's for all, `WakeSystem.far_wake_velocity`), and for the induced
velocities the wake is continued by `extension_turns` more turns, each a copy of the
last turn shifted by that turn's displacement, so that the end of the free wake sees
the wake below it and no truncation ("start vortex") error.

Blades are equivalent in steady flight (also in a steady maneuver): the wake of blade
b at time ψ_j is the wake of the reference blade at time ψ_j + 2πb/Nb, so only the
reference blade's nodes are unknowns and n_ψ = 2π/Δψ must be a multiple of Nb.

Frames: hub axes, i.e. the shaft frame S of `helidyn.physics.rotor` at the hub
(x aft over the tail at ψ = 0, y to the advancing side, z up the shaft; mirrored
for a clockwise rotor). Lengths in metres, angles in radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "WakeGrid",
    "make_grid",
    "core_radius",
    "landgrebe_tip_vortex",
    "KINEMATIC_VISCOSITY",
    "VATISTAS_ALPHA",
    "SQUIRE_A1",
]

#: Kinematic viscosity of air at ISA sea level [m²/s].
KINEMATIC_VISCOSITY = 1.4607e-5
#: Oseen constant α of the core-growth law (Lamb–Oseen: 1.25643).
VATISTAS_ALPHA = 1.25643
#: Squire's eddy-viscosity coefficient a′ (Ramasamy & Leishman, JAHS 52(3), 2007).
SQUIRE_A1 = 6.5e-5


@dataclass(frozen=True)
class WakeGrid:
    """The (ψ, ζ) discretisation of the tip vortices.

    Attributes
    ----------
    n_blades : int
    dpsi : float
        Δψ = Δζ [rad].
    turns : int
        Wake turns N_t carried as nodes (free plus far wake).
    far_turns : int
        Last turns that convect with the azimuth-mean fluid velocity of the last free node.
    extension_turns : int
        Turns added beyond the last node for the induced velocity only.
    """

    n_blades: int
    dpsi: float
    turns: int
    far_turns: int
    extension_turns: int

    @property
    def n_psi(self) -> int:
        """Azimuth steps per revolution, 2π/Δψ."""
        return int(round(2.0 * math.pi / self.dpsi))

    @property
    def n_zeta(self) -> int:
        """Nodes per tip vortex, N_t n_ψ + 1 (ζ = 0 … 2πN_t)."""
        return self.turns * self.n_psi + 1

    @property
    def n_free(self) -> int:
        """Nodes whose velocity is computed (ζ up to 2π(N_t − far_turns))."""
        return (self.turns - self.far_turns) * self.n_psi + 1

    @property
    def shift(self) -> int:
        """Azimuth steps between blades, n_ψ/Nb."""
        return self.n_psi // self.n_blades

    @property
    def psi(self) -> np.ndarray:
        """ψ_j, shape (n_ψ,) [rad]."""
        return self.dpsi * np.arange(self.n_psi)

    @property
    def zeta(self) -> np.ndarray:
        """ζ_k, shape (n_ζ,) [rad]."""
        return self.dpsi * np.arange(self.n_zeta)


def make_grid(n_blades: int, dpsi: float, turns: int, far_turns: int = 1, extension_turns: int = 2) -> WakeGrid:
    """Validated `WakeGrid`.

    Raises
    ------
    ValueError
        If Δψ does not divide 2π into a multiple of Nb steps, or the turn counts do
        not leave at least one free turn.
    """
    n = 2.0 * math.pi / dpsi
    if dpsi <= 0.0 or abs(n - round(n)) > 1e-9 * n:
        raise ValueError(f"dpsi must divide 2π into whole steps; got {math.degrees(dpsi):g} deg")
    n = int(round(n))
    if n % n_blades:
        raise ValueError(
            f"2π/dpsi = {n} steps is not a multiple of the {n_blades} blades; choose e.g. "
            f"{360.0 / (n_blades * max(1, round(n / n_blades))):g} deg"
        )
    if turns < 1 or far_turns < 0 or turns - far_turns < 1 or extension_turns < 0:
        raise ValueError(f"need turns >= far_turns + 1 >= 1 and extension_turns >= 0; got {turns}, {far_turns}, {extension_turns}")
    return WakeGrid(n_blades=int(n_blades), dpsi=float(dpsi), turns=int(turns), far_turns=int(far_turns),
                    extension_turns=int(extension_turns))


def core_radius(zeta, gamma, omega: float, initial: float, *, viscosity: float = KINEMATIC_VISCOSITY,
                a1: float = SQUIRE_A1, alpha: float = VATISTAS_ALPHA):
    """Viscous core radius of a tip vortex at wake age ζ (Squire's law with the
    Ramasamy–Leishman eddy viscosity).

        r_c = sqrt(r_c0² + 4 α δ ν ζ/Ω),   δ = 1 + a′ |Γ|/ν

    Parameters
    ----------
    zeta : array_like
        Wake age [rad].
    gamma : array_like
        Vortex circulation [m²/s] (broadcast with `zeta`).
    omega : float
        Rotor speed [rad/s].
    initial : float
        r_c0 [m].

    Returns
    -------
    ndarray
        r_c [m].
    """
    delta = 1.0 + a1 * np.abs(np.asarray(gamma, dtype=float)) / viscosity
    return np.sqrt(initial**2 + 4.0 * alpha * delta * viscosity * np.asarray(zeta, dtype=float) / omega)


def landgrebe_tip_vortex(wake_age, *, thrust_coefficient: float, solidity: float, twist_deg: float, n_blades: int):
    """Landgrebe's generalized hover tip-vortex geometry (J. AHS 17(4), 1972).

        r/R = A + (1 − A) e^{−Λ ψ_w},  A = 0.78,  Λ = 0.145 + 27 C_T
        z/R = k1 ψ_w                                  (ψ_w ≤ 2π/Nb)
            = k1 2π/Nb + k2 (ψ_w − 2π/Nb)             (ψ_w > 2π/Nb)
        k1 = −0.25 (C_T/σ + 0.001 θ_tw),  k2 = −(1.41 + 0.0141 θ_tw) √(C_T/2)

    Parameters
    ----------
    wake_age : array_like
        ψ_w [rad].
    thrust_coefficient, solidity : float
        C_T, σ.
    twist_deg : float
        Linear blade twist θ_tw [deg] (negative for wash-out).
    n_blades : int

    Returns
    -------
    r, z : ndarray
        Radial and axial position over R (z negative below the rotor).
    """
    w = np.asarray(wake_age, dtype=float)
    A = 0.78
    lam = 0.145 + 27.0 * thrust_coefficient
    r = A + (1.0 - A) * np.exp(-lam * w)
    k1 = -0.25 * (thrust_coefficient / solidity + 0.001 * twist_deg)
    k2 = -(1.41 + 0.0141 * twist_deg) * math.sqrt(thrust_coefficient / 2.0)
    wb = 2.0 * math.pi / n_blades
    z = np.where(w <= wb, k1 * w, k1 * wb + k2 * (w - wb))
    return r, z
