"""Free-wake relaxation: the pseudo-implicit predictor–corrector of Bagai & Leishman.

The tip-vortex nodes r(ψ, ζ) obey (Bagai & Leishman, JAHS 40(3), 1995; J. Aircraft
32(6), 1995)

    ∂r/∂ψ + ∂r/∂ζ = V(r)/Ω,

V the velocity of the fluid at the node relative to the hub axes: the free stream
(the air relative to the hub, −v_hub), the induced velocity of all vortices
(`helidyn.wake.biot_savart`), and for a maneuver the velocity −ω × r of the body
axes rotating at the body rates ω = (p, q, r) (Bagai, Leishman & Park, JAHS 44(2),
1999). Five-point central differences about (ψ_{j−½}, ζ_{k−½}) give

    r_{j,k} = r_{j−1,k−1} + [(Δψ−Δζ)/(Δψ+Δζ)](r_{j,k−1} − r_{j−1,k}) + [2ΔψΔζ/((Δψ+Δζ)Ω)] V̄_{j,k},

V̄ the mean of V at the four corners (j, k), (j−1, k), (j, k−1), (j−1, k−1). With
Δψ = Δζ = Δ the middle term vanishes and the scheme marches along the
characteristics from the blade (r_{j,0} the tip of the blade at ψ_j):
r_{j,k} = r_{j−1,k−1} + (Δ/Ω) V̄_{j,k}.

Iteration n (pseudo-implicit predictor–corrector):

    predictor  r̃ⁿ:  marched with V̄(rⁿ⁻¹)
    corrector  r̂ⁿ:  marched with ½ [V̄(r̃ⁿ) + V̄(rⁿ⁻¹)]
    relaxation rⁿ = rⁿ⁻¹ + ω_r (r̂ⁿ − rⁿ⁻¹)

converged when RMS(rⁿ − rⁿ⁻¹)/R < tolerance (1e-4), the RMS over all nodes of the
reference blade. Periodicity in ψ closes the grid (index j − 1 of j = 0 is n_ψ − 1).
The far wake (`WakeGrid.far_turns`) convects with the azimuth-mean fluid velocity of
the last free node, plus the body-rate term −ω × r at its own nodes: each trailer's
with its own (`far_wake_velocity="trailer"`), or all of them with the tip vortex's
(`"tip"`, the far wake convected as one body; see `WakeSystem`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._deprecation import renamed_keywords
from ..errors import HelidynError
from .biot_savart import grouped_velocity
from .geometry import KINEMATIC_VISCOSITY, WakeGrid, core_radius
from .merging import node_pair_cores

__all__ = ["WakeConvergenceError", "WakeSystem", "RelaxationResult", "relax_wake", "rigid_helix", "sweep",
           "FAR_WAKE_VELOCITIES", "check_far_wake_velocity"]

#: The far-wake closures of `WakeSystem.far_wake_velocity`.
FAR_WAKE_VELOCITIES = ("trailer", "tip")


def check_far_wake_velocity(value) -> str:
    """`value` if it names a far-wake closure (`FAR_WAKE_VELOCITIES`), else ValueError
    naming the argument."""
    if value not in FAR_WAKE_VELOCITIES:
        raise ValueError(f"far_wake_velocity must be 'trailer' or 'tip'; got {value!r}")
    return value


class WakeConvergenceError(HelidynError, RuntimeError):
    """The free-wake relaxation (or its circulation loop) did not converge.

    Attributes
    ----------
    rms_history : ndarray
        RMS(Δr)/R of every iteration done.
    march_periodicity : ndarray
        The change over each revolution of a wake marched in time before the solve
        (`helidyn.wake.marching.MarchResult.periodicity`); empty without one.
    """

    def __init__(self, message: str, rms_history=(), march_periodicity=()):
        self.rms_history = np.asarray(rms_history, dtype=float)
        self.march_periodicity = np.asarray(march_periodicity, dtype=float)
        super().__init__(message)

    def __reduce__(self):
        return (type(self), (self.args[0], self.rms_history, self.march_periodicity))


@dataclass(frozen=True)
class WakeSystem:
    """Everything that fixes the wake's velocity field except its geometry.

    Each blade trails n_tr free vortices (the tip vortex, and optionally a root
    vortex that carries the inboard trailed vorticity); the reference blade's are
    the unknowns.

    Attributes
    ----------
    grid : WakeGrid
    omega, radius : float
        Ω [rad/s], R [m].
    release : ndarray, shape (n_ψ, n_tr, 3)
        Release points of the free vortices of the reference blade at ψ_j (hub axes)
        [m]; trailer 0 is the tip vortex (at the roll-up station).
    gamma : ndarray, shape (n_ψ, n_tr)
        Strength trailed at ψ_j [m²/s] (tip: the peak bound circulation).
    core_initial : float
        r_c0 [m].
    root_core_initial : float or None
        r_c0 of the root vortex (trailer 1) [m]; None: `core_initial`.
    free_stream : ndarray, shape (3,)
        Air velocity relative to the hub, hub axes [m/s].
    rates : ndarray, shape (3,)
        Angular velocity of the hub axes (body rates), hub axes [rad/s].
    blade_segments : tuple of ndarray or None
        (starts (n_ψ, n_x, 3), ends, gamma (n_ψ, n_x), core) of the segments fixed
        to the blades that the wake nodes see (the rolled-up bound vortices of all
        blades, `helidyn.wake.lifting_line`); None for none.
    element_segments : tuple of ndarray or None
        The same for the blade elements (the bound lattice and the near-wake sheet);
        None: the elements see `blade_segments`.
    near_ages : int
        Young free-vortex segments that the elements do not see when
        `element_segments` carries the near wake instead.
    viscosity : float
        Kinematic viscosity [m²/s].
    kernel : {"fast", "exact"}
    element_core : float or None
        Initial core radius [m] of the free vortices as the blade elements see them
        (the vortex–blade interaction core, grown with the same diffusion law), when
        larger than `core_initial`; None: the wake's own core.
    merging : bool
        The free-vortex nodes see the other free vortices through the merging core
        of the pair (`helidyn.wake.merging`); False: through each segment's own core.
    far_wake_velocity : {"trailer", "tip"}
        The velocity the far wake convects with: the azimuth mean of the fluid
        velocity at the last free node of its own trailer ("trailer"), or of the tip
        vortex's for every trailer ("tip": the far wake convects as one body and the
        root vortex's far wake keeps its place inside the tip vortices'). The two
        are the same without a root vortex. Measured on the UH-60A (15° grid, 2 free +
        2 far turns, `physical_core_wake_options` with the root vortex on the tip's
        0.1-chord core, 17 advance ratios from 0.05 to 0.35): each fails at four,
        "trailer" at μ = 0.12, 0.125, 0.186 and 0.28, "tip" at 0.12, 0.125, 0.18 and
        0.28, converging at 0.175, 0.186 and 0.279: the holes are points, and a
        closure moves them rather than closing them. At 80 kt
        (μ = 0.186) with "trailer" the residual sits in the root vortex's far wake
        (its z at the far end, |F|∞ 0.09). Where both converge the mean inflow agrees
        to 1 % from μ = 0.075 up (λ0 5.5 % apart at 0.05). With the root vortex's own
        half-chord core (`root_core_initial`) "trailer" fails only at 0.125.
    """

    grid: WakeGrid
    omega: float
    radius: float
    release: np.ndarray
    gamma: np.ndarray
    core_initial: float
    free_stream: np.ndarray
    rates: np.ndarray
    blade_segments: tuple | None = None
    element_segments: tuple | None = None
    near_ages: int = 0
    viscosity: float = KINEMATIC_VISCOSITY
    kernel: str = "fast"
    element_core: float | None = None
    merging: bool = False
    far_wake_velocity: str = "trailer"
    root_core_initial: float | None = None

    @property
    def n_trailers(self) -> int:
        return self.gamma.shape[1]

    def initial_cores(self, for_elements: bool = False) -> np.ndarray:
        """r_c0 of each trailer, shape (n_tr, 1) [m]: `core_initial`, the root vortex's
        `root_core_initial` where given; as the blade elements see them, at least
        `element_core`."""
        cores = np.full((self.n_trailers, 1), float(self.core_initial))
        if self.root_core_initial is not None and self.n_trailers > 1:
            cores[1] = float(self.root_core_initial)
        if for_elements and self.element_core is not None:
            cores = np.maximum(cores, float(self.element_core))
        return cores

    # ------------------------------------------------------------------ geometry
    def extended(self, geometry: np.ndarray) -> np.ndarray:
        """Nodes with the extension turns appended, shape (m, n_tr, n_ζ + n_ext n_ψ, 3),
        of nodes (m, n_tr, n_ζ, 3): the reference blade's at each azimuth, or each blade's
        at one instant."""
        g = self.grid
        n, K = g.n_psi, g.n_zeta - 1
        if g.extension_turns == 0:
            return geometry
        last = geometry[:, :, K - n + 1 : K + 1]
        step = geometry[:, :, K] - geometry[:, :, K - n]
        ext = [last + t * step[:, :, None, :] for t in range(1, g.extension_turns + 1)]
        return np.concatenate([geometry] + ext, axis=2)

    def _blade_index(self) -> np.ndarray:
        g = self.grid
        return (np.arange(g.n_psi)[:, None] + g.shift * np.arange(g.n_blades)) % g.n_psi  # (n_ψ, Nb)

    def segments(self, geometry: np.ndarray, *, for_elements: bool = False):
        """Vortex segments seen at each azimuth: all blades' free vortices (with the
        extension) and the blade segments.

        Parameters
        ----------
        geometry : ndarray, shape (n_ψ, n_tr, n_ζ, 3)
        for_elements : bool
            The set the blade elements see (`element_segments`, young segments off).

        Returns
        -------
        starts, ends : ndarray, shape (n_ψ, n_s, 3)
        gamma, core : ndarray, shape (n_ψ, n_s)
        """
        idx = self._blade_index()
        return self.blade_segment_set(self.extended(geometry)[idx], idx, for_elements=for_elements)

    def blade_segment_set(self, nodes: np.ndarray, azimuths: np.ndarray, *, for_elements: bool = False):
        """The segments of given vortex lines of every blade, and the blade segments.

        Parameters
        ----------
        nodes : ndarray, shape (m, Nb, n_tr, n_tot, 3)
            Free-vortex nodes of each blade with the extension turns, in m
            configurations [m] (`segments`: the periodic wake at each azimuth; a
            time-marched wake, `helidyn.wake.marching`: one instant).
        azimuths : ndarray of int, shape (m, Nb)
            Azimuth index of each blade in each configuration: it fixes the strength
            trailed at each segment's release, and blade 1's (column 0) the blade
            segments, which are those of all blades with blade 1 at that azimuth.
        for_elements : bool
            The set the blade elements see (`element_segments`, young segments off).

        Returns
        -------
        starts, ends : ndarray, shape (m, n_s, 3)
        gamma, core : ndarray, shape (m, n_s)
        """
        g = self.grid
        m = nodes.shape[0]
        nseg = nodes.shape[3] - 1
        k = np.arange(nseg)
        src = (azimuths[:, :, None] - k) % g.n_psi  # release time of segment k, (m, Nb, nseg)
        gam = np.moveaxis(self.gamma[src], -1, 2)  # (m, Nb, n_tr, nseg)
        extra = self.blade_segments
        if for_elements and self.element_segments is not None:
            gam = np.where(k < self.near_ages, 0.0, gam)
            extra = self.element_segments
        core = core_radius((k + 0.5) * g.dpsi, gam, self.omega, self.initial_cores(for_elements),
                           viscosity=self.viscosity)  # trailer axis −2 of gam
        starts = nodes[..., :-1, :].reshape(m, -1, 3)
        ends = nodes[..., 1:, :].reshape(m, -1, 3)
        gam = gam.reshape(m, -1)
        core = core.reshape(m, -1)
        if extra is not None:
            rows = azimuths[:, 0]
            bs, be, bg, bc = (part[rows] for part in extra)
            starts = np.concatenate([starts, bs], axis=1)
            ends = np.concatenate([ends, be], axis=1)
            gam = np.concatenate([gam, bg], axis=1)
            core = np.concatenate([core, bc], axis=1)
        return starts, ends, gam, core

    def induced(self, geometry: np.ndarray, points: np.ndarray, *, for_elements: bool = False,
                nodes: bool = False) -> np.ndarray:
        """Induced velocity at points, each azimuth's points by that azimuth's wake.

        Parameters
        ----------
        geometry : ndarray, shape (n_ψ, n_tr, n_ζ, 3)
        points : ndarray, shape (n_ψ, n_p, 3)
        for_elements : bool
            Use the blade elements' segment set (see `segments`).
        nodes : bool
            The points are the free nodes ``geometry[:, :, :n_free]`` (flattened per
            azimuth): with `merging` they see the free vortices through the pair's
            merging core.

        Returns
        -------
        ndarray, shape (n_ψ, n_p, 3) [m/s]
        """
        starts, ends, gam, core = self.segments(geometry, for_elements=for_elements)
        n_psi, n_p = points.shape[:2]
        n_s = starts.shape[1]
        pair = None
        if nodes and self.merging:
            per_line = self.extended(geometry).shape[2] - 1
            pair = node_pair_cores(self, per_line, n_s)
        v = grouped_velocity(points.reshape(-1, 3), np.arange(n_psi + 1) * n_p, starts.reshape(-1, 3),
                             ends.reshape(-1, 3), gam.ravel(), core.ravel(), np.arange(n_psi + 1) * n_s,
                             kernel=self.kernel, pair_cores=pair)
        return v.reshape(n_psi, n_p, 3)

    def node_velocity(self, geometry: np.ndarray) -> np.ndarray:
        """V at every node, shape (n_ψ, n_tr, n_ζ, 3): free stream − ω × r + induced;
        the far wake convects with the fluid velocity of the last free node averaged
        over the azimuths (per trailer, or the tip vortex's for all: see
        `far_wake_velocity`), plus the body-rate term at its own nodes."""
        nf = self.grid.n_free
        n_psi, ntr = geometry.shape[:2]
        free = geometry[:, :, :nf].reshape(n_psi, -1, 3)
        v = (self.induced(geometry, free, nodes=True) + self.free_stream).reshape(n_psi, ntr, nf, 3)
        out = np.empty_like(geometry)
        out[:, :, :nf] = v
        end = v[:, :, nf - 1 : nf] if self.far_wake_velocity == "trailer" else v[:, :1, nf - 1 : nf]
        out[:, :, nf:] = end.mean(axis=0)  # far wake: the mean end velocity of the fluid
        return out - np.cross(self.rates, geometry)  # and the rotating axes everywhere

    def march(self, vbar: np.ndarray) -> np.ndarray:
        """r_{j,k} = r_{j−1,k−1} + (Δ/Ω) V̄_{j,k} from r_{j,0} = release, shape (n_ψ, n_tr, n_ζ, 3).

        Each vortex filament (release azimuth s = j − k) is one running sum along its
        diagonal: the increments are gathered into filament order, summed in sequence
        (the same additions as the recursion) and scattered back."""
        h = self.grid.dpsi / self.omega
        n, n_zeta = vbar.shape[0], vbar.shape[2]
        k = np.arange(n_zeta)[None, :]
        along = (np.arange(n)[:, None] + k) % n  # azimuth of node k of the filament released at s
        steps = h * vbar[along, :, k]  # (s, k, n_tr, 3)
        steps[:, 0] = self.release
        filaments = np.cumsum(steps, axis=1)
        released = (np.arange(n)[:, None] - k) % n
        return np.ascontiguousarray(np.moveaxis(filaments[released, k], 1, 2))


def corner_mean(v: np.ndarray) -> np.ndarray:
    """V̄_{j,k} = ¼ (V_{j,k} + V_{j−1,k} + V_{j,k−1} + V_{j−1,k−1}), ψ on axis 0 and
    ζ on axis −2 (k ≥ 1; k = 0 unused)."""
    vm = np.roll(v, 1, axis=0)
    out = np.zeros_like(v)
    out[..., 1:, :] = 0.25 * (v[..., 1:, :] + vm[..., 1:, :] + v[..., :-1, :] + vm[..., :-1, :])
    return out


def sweep(system: WakeSystem, geometry: np.ndarray, velocity: np.ndarray | None = None) -> np.ndarray:
    """One predictor–corrector pass Φ(r) of the module notes, without relaxation: the
    marched corrector r̂ of a geometry r, shape (n_ψ, n_tr, n_ζ, 3) [m]. The periodic
    wake is the fixed point r = Φ(r) (`helidyn.wake.periodic`).

    Parameters
    ----------
    system : WakeSystem
    geometry : ndarray, shape (n_ψ, n_tr, n_ζ, 3)
    velocity : ndarray, optional
        `system.node_velocity(geometry)` if already computed.
    """
    v_old = system.node_velocity(geometry) if velocity is None else velocity
    vb_old = corner_mean(v_old)
    pred = system.march(vb_old)
    return system.march(0.5 * (corner_mean(system.node_velocity(pred)) + vb_old))


def rigid_helix(system: WakeSystem, inflow_velocity: float) -> np.ndarray:
    """Initial geometry: each node convected from its release point with the free
    stream, the body-rate term at the release point and a uniform downwash
    `inflow_velocity` [m/s] (e.g. momentum theory), shape (n_ψ, n_tr, n_ζ, 3)."""
    g = system.grid
    j = np.arange(g.n_psi)[:, None]
    k = np.arange(g.n_zeta)[None, :]
    src = (j - k) % g.n_psi
    rel = np.moveaxis(system.release[src], 2, 1)  # (n_ψ, n_tr, n_ζ, 3)
    t = (k[0] * g.dpsi / system.omega)[:, None]
    v = system.free_stream + np.array([0.0, 0.0, -inflow_velocity]) - np.cross(system.rates, rel)
    return rel + t * v


@dataclass(frozen=True)
class RelaxationResult:
    """Converged tip-vortex geometry.

    Attributes
    ----------
    geometry : ndarray, shape (n_ψ, n_tr, n_ζ, 3)
        Reference-blade free-vortex nodes, hub axes [m].
    rms_history : ndarray, shape (n_it,)
        RMS(Δr)/R of each iteration.
    iterations : int
    converged : bool
        False only for ``relax_wake(..., on_stall="return")`` when `max_iterations` ran
        out first (the geometry is then the last iterate).
    """

    geometry: np.ndarray
    rms_history: np.ndarray
    iterations: int
    converged: bool = True


@renamed_keywords(tol="tolerance")
def relax_wake(system: WakeSystem, initial: np.ndarray, *, relaxation: float = 0.5, tolerance: float = 1e-4,
               max_iterations: int = 200, progress: bool = False, label: str = "wake",
               on_stall: str = "raise") -> RelaxationResult:
    """Relax the tip-vortex geometry to the periodic solution (module notes).

    Parameters
    ----------
    system : WakeSystem
    initial : ndarray, shape (n_ψ, n_tr, n_ζ, 3)
        Starting geometry [m] (e.g. `rigid_helix` or a previous solution).
    relaxation : float
        ω_r in (0, 1].
    tolerance : float
        Convergence threshold on RMS(Δr)/R (keyword ``tol=`` is deprecated).
    max_iterations : int
    progress : bool
        Show a tqdm bar over the iterations.
    on_stall : {"raise", "return"}
        When `max_iterations` run out above `tolerance`: raise, or return the last
        iterate with ``converged=False`` (for a Newton–Krylov solve that follows).

    Raises
    ------
    WakeConvergenceError
        If the RMS change does not fall below `tolerance` in `max_iterations` (with
        ``on_stall="raise"``), or the geometry stops being finite; the error carries
        the RMS history.
    """
    if not 0.0 < relaxation <= 1.0:
        raise ValueError(f"relaxation must lie in (0, 1]; got {relaxation}")
    if on_stall not in ("raise", "return"):
        raise ValueError(f"on_stall must be 'raise' or 'return'; got {on_stall!r}")
    R = system.radius
    geom = np.array(initial, dtype=float)
    geom[:, :, 0] = system.release
    v_old = system.node_velocity(geom)
    history = []
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=max_iterations, desc=label, leave=False)
    try:
        for it in range(1, max_iterations + 1):
            corr = sweep(system, geom, v_old)
            new = geom + relaxation * (corr - geom)
            rms = float(np.sqrt(np.mean(np.sum((new - geom) ** 2, axis=-1)))) / R
            history.append(rms)
            if bar is not None:
                bar.update(1)
                bar.set_postfix(rms=f"{rms:.2e}")
            if not math.isfinite(rms) or not np.all(np.isfinite(new)):
                raise WakeConvergenceError(f"free-wake relaxation diverged at iteration {it} (non-finite geometry)", history)
            geom = new
            if rms < tolerance:
                return RelaxationResult(geometry=geom, rms_history=np.array(history), iterations=it)
            v_old = system.node_velocity(geom)
    finally:
        if bar is not None:
            bar.close()
    if on_stall == "return":
        return RelaxationResult(geometry=geom, rms_history=np.array(history), iterations=max_iterations,
                                converged=False)
    raise WakeConvergenceError(
        f"free-wake relaxation did not converge in {max_iterations} iterations: RMS(dr)/R = {history[-1]:.3e} "
        f"(tolerance {tolerance:.1e}); last five: {', '.join(f'{h:.2e}' for h in history[-5:])}",
        history,
    )
