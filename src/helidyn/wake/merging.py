"""Vortex merging: the core through which two free vortices see each other.

Two co-rotating viscous vortices merge into one when the ratio of their core size to
their separation exceeds a critical value: a/b ≈ 0.22 for Lamb–Oseen vortices of
dispersion radius a (vorticity ∝ exp(−r²/a²)) a distance b apart (Le Dizès & Verga,
J. Fluid Mech. 467, 2002; Meunier, Ehrenstein, Leweke & Rossi, Phys. Fluids 14(8),
2002, state the criterion through the pair's global quantities). The Lamb–Oseen
swirl peaks at
r_c = 1.1209 a, the core radius of the Vatistas n = 2 model
(`helidyn.wake.biot_savart`). For cores r_i, r_j the rms dispersion radius is
sqrt((r_i² + r_j²)/2)/1.1209, so the pair merges closer than

    b_m = κ sqrt(r_i² + r_j²),     κ = 1 / (√2 · 1.1209 · 0.22) = 2.87.

A filament model cannot merge two vortex lines. With the physical core (0.1 chord,
Ramasamy–Leishman growth) the tip vortices of successive blades come within
1.3–1.5 r_c of each other in forward flight at μ = 0.15 (10° grid, the lateral edges
of the wake), where they would have merged; their mutual rotation Γ/(π d²) there is
about 1000 rad/s, six radians per 10° step, far beyond what the wake grid resolves,
and the periodic wake does not converge (the relaxation stalls at RMS(Δr)/R of
5e-3 to 2e-2, measured on the UH-60A). The merging model lets two distinct free
vortices see each other through the core b_m: beyond it the Vatistas velocity is the
potential one, so the pair interacts as two vortices; within it the pair turns at
most like a vortex of core b_m, the merged vortex's. A vortex line keeps its own
physical core for its local self-induction: the segments of the same line within
`LOCAL_AGE` of wake age of a node are seen through their own core (after the
analytical/numerical matching of Bliss & Miller, JAHS 38(2), 1993, which computes
the interactions with a large core and keeps the physical core's self-induction).
The blade elements and the bound vortices are unchanged.

Measured on the UH-60A at μ = 0.15, 15° grid, one free turn, tip vortex only, the
circulation held: the relaxation stalls at RMS 8e-3 with the physical core; with the
other vortex lines seen through a 0.4-chord core and the node's own line (all its
turns) through the physical one it converges to 1e-5 in 105 iterations, and with its
own line thick and the others physical it still stalls (6e-3): the mutual induction of
distinct vortices stalls it, not the self-induction. With κ = 1 (the cores of two
Gaussian vortices combined, no merging) it stalls at 2e-3; with κ = 2.87 it converges
in about 120 iterations.

What it is and is not. Two young vortices of the physical core (0.1 chord) see each
other through 0.41 chord, the size of the numerical cores of
`helidyn.wake.forward_flight_wake_options` (0.4 and 0.6 chord). The differences: the
number comes from the merging criterion, not from what converges; it grows with the
vortices' own cores (Ramasamy–Leishman); each vortex line's self-induction, the
blade elements and the bound vortices keep their own cores. The criterion is that of
co-rotating pairs; the counter-rotating tip and root vortices get the same core
where they pass each other (they would reconnect rather than merge), which was not
measured separately.
"""

from __future__ import annotations

import math

import numpy as np

from .biot_savart import PairCores
from .geometry import core_radius

__all__ = ["CRITICAL_CORE_RATIO", "LAMB_OSEEN_PEAK_RADIUS", "MERGING_FACTOR", "LOCAL_AGE", "LINE_KEY",
           "node_pair_cores", "blade_pair_cores"]

#: Critical a/b of two co-rotating Lamb–Oseen vortices for merging (Le Dizès & Verga 2002).
CRITICAL_CORE_RATIO = 0.22
#: Radius of peak swirl of the Lamb–Oseen vortex over its dispersion radius a.
LAMB_OSEEN_PEAK_RADIUS = 1.1209
#: κ of the module notes: the merging distance over sqrt(r_i² + r_j²).
MERGING_FACTOR = 1.0 / (math.sqrt(2.0) * LAMB_OSEEN_PEAK_RADIUS * CRITICAL_CORE_RATIO)
#: Wake age either side of a node within which its own vortex line keeps its own core
#: [rad]: 30° is 3–4 m of tip vortex on a UH-60A-sized rotor, ten merging distances,
#: and far short of the line's next turn.
LOCAL_AGE = math.radians(30.0)
#: Spacing of the vortex lines' keys (larger than any wake-age index).
LINE_KEY = 1.0e6


def node_pair_cores(system, n_segments_per_line: int, n_segments: int) -> PairCores:
    """The `PairCores` with which the free-vortex nodes of the reference blade see the
    segments of `WakeSystem.segments` (free vortices first, then the blade segments).

    Parameters
    ----------
    system : WakeSystem
        Its grid, strengths and core law give the nodes' cores.
    n_segments_per_line : int
        Segments of each vortex line, extension turns included.
    n_segments : int
        All segments seen at each azimuth (the free vortices' Nb n_tr
        `n_segments_per_line`, then the blade segments, which do not merge).

    Returns
    -------
    PairCores
        For the points ``geometry[:, :, :n_free]`` flattened azimuth by azimuth and the
        segments of each azimuth, flattened the same way (shape (n_ψ n_tr n_free,) and
        (n_ψ n_segments,)).
    """
    azimuths = np.arange(system.grid.n_psi)[:, None]
    return blade_pair_cores(system, azimuths, np.zeros(1, dtype=int), n_segments_per_line, n_segments)


def blade_pair_cores(system, azimuths: np.ndarray, blades: np.ndarray, n_segments_per_line: int,
                     n_segments: int) -> PairCores:
    """The `PairCores` of the free nodes of some blades, in m configurations, seeing
    the segments of `WakeSystem.blade_segment_set`.

    Parameters
    ----------
    system : WakeSystem
    azimuths : ndarray of int, shape (m, n_b)
        Azimuth index of each point blade in each configuration (it fixes the
        strength, and so the core, each node was trailed with).
    blades : ndarray of int, shape (n_b,)
        Which blades the points belong to (their vortex lines' keys).
    n_segments_per_line, n_segments : int
        As for `node_pair_cores`.

    Returns
    -------
    PairCores
        For the points (m, n_b, n_tr, n_free) and the segments (m, n_segments), each
        flattened in that order.
    """
    g = system.grid
    m, ntr, nf = azimuths.shape[0], system.n_trailers, g.n_free
    k = np.arange(nf)
    released = (azimuths[:, :, None] - k) % g.n_psi  # (m, n_b, n_free)
    strength = np.moveaxis(system.gamma[released], -1, 2)  # (m, n_b, n_tr, n_free)
    point_core = core_radius(k * g.dpsi, strength, system.omega, system.initial_cores(), viscosity=system.viscosity)
    line = np.asarray(blades)[:, None] * ntr + np.arange(ntr)[None, :]  # (n_b, n_tr)
    point_key = line[:, :, None] * LINE_KEY + k  # (n_b, n_tr, n_free)
    n_lines = g.n_blades * ntr
    ks = np.arange(n_segments_per_line) + 0.5
    segment_key = (np.arange(n_lines)[:, None] * LINE_KEY + ks[None, :]).ravel()
    factor = np.zeros(n_segments)
    factor[: segment_key.size] = MERGING_FACTOR**2
    key = np.full(n_segments, -1e300)
    key[: segment_key.size] = segment_key
    return PairCores(point_core=point_core.ravel(), point_key=np.broadcast_to(point_key, point_core.shape).ravel(),
                     segment_factor=np.tile(factor, m), segment_key=np.tile(key, m),
                     window=max(1.0, round(LOCAL_AGE / g.dpsi)))
