"""The free-wake problem of one rotor: grid, settings and blade kinematics, and the
three maps that `solve_wake`'s loop (Theodore 2000, Fig. 3.4) and the wake's periodic
equations (`helidyn.wake.periodic`) are made of.

For a bound circulation Γ(ψ, r) of the reference blade and a near-wake convection
inflow λ_nw:

* `WakeProblem.system`: the roll-up (tip vortex of the peak circulation Γ_p, root
  vortex −Γ_p, at the impulse-preserving radii, `helidyn.wake.lifting_line.rollup`),
  the rolled bound vortices the wake nodes see, and the bound lattice and near-wake
  sheet the blade elements see — a `WakeSystem`;
* `WakeProblem.element_inflow`: the inflow that system and a free-vortex geometry
  induce at the blade elements, λ_w = −v_z/(ΩR) (positive down);
* `WakeProblem.circulation`: the blade loads with that inflow (filtered to
  `inflow_harmonics` azimuthal harmonics; controls and blade motion those of the
  kinematics) and their bound circulation Γ = ½ U c C_L.

Frames and units as in `helidyn.wake.geometry` (hub axes, m, rad, m²/s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .circulation import BladeKinematics, bound_circulation, element_loads
from .geometry import KINEMATIC_VISCOSITY, WakeGrid, make_grid
from .lifting_line import bound_lattice, concat, element_edges, near_wake_sheet, positions, rolled_bound, rollup
from .relaxation import WakeSystem

__all__ = ["WakeProblem", "azimuth_filter"]


def azimuth_filter(x: np.ndarray, harmonics: int | None) -> np.ndarray:
    """x (axis 0 uniform over one revolution) with its harmonics above `harmonics` removed."""
    if harmonics is None:
        return x
    f = np.fft.rfft(x, axis=0)
    f[int(harmonics) + 1 :] = 0.0
    return np.fft.irfft(f, n=x.shape[0], axis=0)


@dataclass(frozen=True)
class WakeProblem:
    """Everything about the wake of one rotor except its unknowns (geometry, Γ, λ_nw).

    Attributes
    ----------
    model : Model
    kinematics : BladeKinematics
        States, controls and blade geometry at the wake azimuths `grid.psi`.
    grid : WakeGrid
    initial_core_radius, element_core_radius, bound_core_radius : float or None
        r_c0 of the free vortices, of the free vortices as the blade elements see them
        (None: r_c0), and of the bound vortices [m].
    near_ages : int
        Steps of wake age of the near-wake sheet (0: none).
    inflow_harmonics : int or None
        Azimuthal harmonics of the wake inflow kept in the blade loads.
    peak_hysteresis, rollup_station, root_vortex, bound_vortex, viscosity, kernel, vortex_merging,
    far_wake_velocity
        As for `helidyn.solve_wake`.
    near_wake_core_radius : float or None
        Core radius of the near-wake sheet's trailers [m]; None: `initial_core_radius`.
    root_core_radius : float or None
        r_c0 of the root vortex [m]; None: `initial_core_radius`.
    """

    model: object
    kinematics: BladeKinematics
    grid: WakeGrid
    initial_core_radius: float
    element_core_radius: float | None
    bound_core_radius: float
    near_ages: int
    inflow_harmonics: int | None
    peak_hysteresis: float = 0.0
    rollup_station: float | None = None
    root_vortex: bool = True
    bound_vortex: bool = True
    viscosity: float = KINEMATIC_VISCOSITY
    kernel: str = "fast"
    vortex_merging: bool = False
    near_wake_core_radius: float | None = None
    far_wake_velocity: str = "trailer"
    root_core_radius: float | None = None

    @classmethod
    def build(cls, model, kinematics: BladeKinematics, *, dpsi: float, turns: int, far_turns: int,
              extension_turns: int, initial_core_radius: float | None, element_core_radius: float | None,
              bound_core_radius: float | None, near_wake: float, inflow_harmonics: int | None,
              **settings) -> "WakeProblem":
        """The problem with `solve_wake`'s defaults resolved (cores from the chord at
        0.75R: r_c0 = 0.1 c, bound core ½ c; near-wake ages from `near_wake` [rad])."""
        rm = model.rotor
        grid = make_grid(rm.n_blades, dpsi, turns, far_turns, extension_turns)
        chord75 = float(np.interp(0.75 * rm.radius, rm.ra, rm.chord))
        rc0 = 0.1 * chord75 if initial_core_radius is None else float(initial_core_radius)
        rce = None if element_core_radius is None else float(element_core_radius)
        rcb = 0.5 * chord75 if bound_core_radius is None else float(bound_core_radius)
        n_near = int(round(near_wake / grid.dpsi)) if near_wake > 0.0 else 0
        return cls(model=model, kinematics=kinematics, grid=grid, initial_core_radius=rc0, element_core_radius=rce,
                   bound_core_radius=rcb, near_ages=n_near, inflow_harmonics=inflow_harmonics, **settings)

    @classmethod
    def from_options(cls, model, kinematics: BladeKinematics, options: dict) -> "WakeProblem":
        """The problem of a `WakeSolution`'s `options` (its cores already resolved)."""
        keys = ("dpsi", "turns", "far_turns", "extension_turns", "initial_core_radius", "element_core_radius",
                "bound_core_radius", "near_wake", "inflow_harmonics", "peak_hysteresis", "rollup_station",
                "root_vortex", "bound_vortex", "viscosity", "kernel")
        return cls.build(model, kinematics, **{k: options[k] for k in keys},
                         vortex_merging=bool(options.get("vortex_merging", False)),
                         near_wake_core_radius=options.get("near_wake_core_radius"),
                         far_wake_velocity=options.get("far_wake_velocity", "trailer"),
                         root_core_radius=options.get("root_core_radius"))

    def with_kinematics(self, kinematics: BladeKinematics) -> "WakeProblem":
        """The same problem for other blade kinematics (a perturbed trim)."""
        return replace(self, kinematics=kinematics)

    @property
    def blade_index(self) -> np.ndarray:
        """(n_ψ, Nb): blade b at ψ_j is blade 1 at this azimuth index."""
        g = self.grid
        return (np.arange(g.n_psi)[:, None] + g.shift * np.arange(g.n_blades)) % g.n_psi

    @property
    def edges(self) -> np.ndarray:
        """Blade-element edges, shape (n_a + 1,) [m]."""
        return element_edges(self.model.aircraft.main_rotor.blade.aero_root, self.model.rotor.wa)

    def system(self, gamma_el: np.ndarray, lam_nw: float, previous_peak=None):
        """The `WakeSystem` of a bound circulation, and the peak elements it rolled up at.

        Parameters
        ----------
        gamma_el : ndarray, shape (n_ψ, n_a)
            Bound circulation of the reference blade [m²/s].
        lam_nw : float
            Uniform inflow over ΩR that convects the near-wake sheet.
        previous_peak : ndarray of int, shape (n_ψ,), optional
            Peak elements of a previous iterate (`peak_hysteresis`).

        Returns
        -------
        system : WakeSystem
        peak : ndarray of int, shape (n_ψ,)
        """
        model, kin, grid = self.model, self.kinematics, self.grid
        R, Om = model.rotor.radius, model.rotor.omega
        n_psi = grid.n_psi
        edges = self.edges
        edge_pos = positions(model, kin.y, kin.psi, edges)  # (n_ψ, n_a + 1, 3)
        peak, gp, rt, rr = rollup(gamma_el, edges, previous=previous_peak, hysteresis=self.peak_hysteresis)
        # one release radius per vortex (the azimuth mean of the impulse radius): a
        # radius that jumps with ψ would kink the filaments at the blade
        rt = np.full(n_psi, math.sqrt(np.mean(rt**2)))
        rr = np.full(n_psi, math.sqrt(np.mean(rr**2)))
        if self.rollup_station is not None:
            rt = np.full(n_psi, min(float(self.rollup_station) * R, edges[-1]))
        rcb = self.bound_core_radius
        if self.root_vortex:
            release = positions(model, kin.y, kin.psi, np.stack([rt, rr], axis=-1))
            gam = np.stack([gp, -gp], axis=-1)
            node_set = rolled_bound(grid, release[:, 1], release[:, 0], gp, rcb) if self.bound_vortex else None
        else:
            release = positions(model, kin.y, kin.psi, rt[:, None])
            gam = gp[:, None]
            i = np.arange(gamma_el.shape[1])
            rolled = np.where(i[None, :] >= peak[:, None], gp[:, None], gamma_el)
            node_set = bound_lattice(grid, edge_pos, rolled, rcb) if self.bound_vortex else None
        elem_set = None
        rc0 = self.initial_core_radius
        if self.near_ages:
            sheet = near_wake_sheet(grid, edge_pos, gamma_el, near_ages=self.near_ages,
                                    convection=kin.free_stream - np.array([0.0, 0.0, lam_nw * Om * R]),
                                    rates=kin.rates, omega=Om,
                                    core=rc0 if self.near_wake_core_radius is None else self.near_wake_core_radius)
            elem_set = concat(bound_lattice(grid, edge_pos, gamma_el, rcb), sheet)
        system = WakeSystem(grid=grid, omega=Om, radius=R, release=release, gamma=gam, core_initial=rc0,
                            free_stream=kin.free_stream, rates=kin.rates, blade_segments=node_set,
                            element_segments=elem_set, near_ages=self.near_ages, viscosity=self.viscosity,
                            kernel=self.kernel, element_core=self.element_core_radius, merging=self.vortex_merging,
                            far_wake_velocity=self.far_wake_velocity, root_core_initial=self.root_core_radius)
        return system, peak

    def element_inflow(self, system: WakeSystem, geometry: np.ndarray):
        """Induced inflow at the reference blade's elements.

        Returns
        -------
        lam_w : ndarray, shape (n_ψ, n_a)
            −v_z/(ΩR), positive down (unfiltered).
        v_el : ndarray, shape (n_ψ, n_a, 3)
            Induced velocity, hub axes [m/s].
        """
        rm = self.model.rotor
        v_el = system.induced(geometry, self.kinematics.elements, for_elements=True)
        return -v_el[..., 2] / (rm.omega * rm.radius), v_el

    def blade_inflow(self, lam_w: np.ndarray):
        """The filtered wake inflow of every blade, (n_ψ, Nb, n_a), and its mean."""
        return azimuth_filter(lam_w, self.inflow_harmonics)[self.blade_index], float(lam_w.mean())

    def loads(self, lam_w: np.ndarray, blade_inflow=None):
        """Main-rotor loads (`RotorLoads`, (n_ψ, …)) with the wake inflow `lam_w` (n_ψ, n_a);
        `blade_inflow` its `blade_inflow(lam_w)` if already computed."""
        kin = self.kinematics
        lam_all, lam_mean = self.blade_inflow(lam_w) if blade_inflow is None else blade_inflow
        inflow3 = np.zeros((self.grid.n_psi, 3))
        inflow3[:, 0] = lam_mean
        return element_loads(self.model, kin.y, kin.u, kin.psi, element_inflow=lam_all - lam_mean, inflow=inflow3)

    def circulation(self, lam_w: np.ndarray) -> np.ndarray:
        """Bound circulation of the reference blade with the wake inflow, (n_ψ, n_a) [m²/s]."""
        return bound_circulation(self.model, self.loads(lam_w))[:, 0, :]
