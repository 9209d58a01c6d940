"""The coupled rotor–fuselage model: state layout and the right-hand side rhs(y, u, ψ).

State (rotating frame, Theodore 2000, eqs. 3.53–3.61):

    y = [yB, yI, yR]
    yB = u v w p q r phi theta psi lambda_t           body velocities, rates, Euler
                                                      angles, tail-rotor inflow
    yI = lambda_0 lambda_s lambda_c (Pitt–Peters) or lambda_0 (uniform inflow)
    yR = for each mode k: q{k}_b1..q{k}_bNb, qd{k}_b1..qd{k}_bNb
         (modal coordinates of `blade_modes`, signed so that the dominant motion is
         positive at the tip: flap up, lag towards the leading edge, twist nose up)

Controls (eq. 3.67): u = theta_0 theta_1c theta_1s theta_t theta_0_dot theta_1c_dot
theta_1s_dot [rad, rad/s]. The azimuth ψ of blade 1 is an argument of rhs (blade i at
ψ + 2π(i−1)/Nb); with the rotor at constant speed ψ = Ωt.

The physics is one compiled kernel, `helidyn.physics.coupled.rhs_state`, built from
the component kernels of `helidyn.physics` (equations and sources there), evaluated
for float64 and complex128 (complex step) alike: `Model.rhs` calls it over a batch in
parallel, `Model.evaluate` calls the same kernel with a diagnostics buffer. A `Model`
packs its aircraft's data for the kernel once, at construction.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass, field
from typing import Literal

import cmath
import copy
import math
import os
import warnings

import numpy as np

from ._checks import count as _count, real as _real
from .aircraft.schema import Aircraft, LinearAirfoil
from .errors import HelidynError
from .physics import coupled
from .physics.atmosphere import GAMMA, LAPSE, R_AIR, RHO_SL, T0, G0, isa
from .physics.inflow import ElementInflow
from .physics.jit import first_use_notice, kernel_data
from .physics.empennage import pack_surfaces
from .physics.fuselage import pack_fuselage
from .physics.interference import PARTS as INTERFERENCE_PARTS, pack_interference
from .physics.rigid_body import inertia_matrix
from .physics.rotor import RotorLoads, RotorModel, build_rotor, pack_rotor
from .physics.tail_rotor import TailRotorLoads, pack_tail_rotor, thrust_axis
from .units import STANDARD_GRAVITY

__all__ = ["StateLayout", "Model", "Diagnostics", "CONTROL_NAMES"]

BODY_NAMES = ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "lambda_t")
CONTROL_NAMES = ("theta_0", "theta_1c", "theta_1s", "theta_t", "theta_0_dot", "theta_1c_dot", "theta_1s_dot")


@dataclass(frozen=True)
class StateLayout:
    """Names and positions of the states (Theodore 2000, eqs. 3.53–3.61) and controls (3.67).

    Attributes
    ----------
    n_blades, n_modes : int
    inflow : {"dynamic", "uniform"}
    isolated_rotor : bool
        Without body states (hub held fixed).
    mode_names : tuple of str
        Physical names of the modes (``flap1``, ``lag1``, …), for k = 1..n_modes.
    """

    n_blades: int
    n_modes: int
    inflow: str
    isolated_rotor: bool
    mode_names: tuple[str, ...]

    @functools.cached_property
    def body_names(self) -> tuple[str, ...]:
        return () if self.isolated_rotor else BODY_NAMES

    @functools.cached_property
    def inflow_names(self) -> tuple[str, ...]:
        return ("lambda_0", "lambda_s", "lambda_c") if self.inflow == "dynamic" else ("lambda_0",)

    @functools.cached_property
    def rotor_names(self) -> tuple[str, ...]:
        out = []
        for k in range(1, self.n_modes + 1):
            out += [f"q{k}_b{i}" for i in range(1, self.n_blades + 1)]
            out += [f"qd{k}_b{i}" for i in range(1, self.n_blades + 1)]
        return tuple(out)

    @functools.cached_property
    def names(self) -> tuple[str, ...]:
        """All state names, in order."""
        return self.body_names + self.inflow_names + self.rotor_names

    @property
    def inputs(self) -> tuple[str, ...]:
        """Control names, in order."""
        return CONTROL_NAMES

    @functools.cached_property
    def n_states(self) -> int:
        return len(self.names)

    @functools.cached_property
    def body(self) -> slice:
        return slice(0, len(self.body_names))

    @functools.cached_property
    def inflow_slice(self) -> slice:
        start = len(self.body_names)
        return slice(start, start + len(self.inflow_names))

    @functools.cached_property
    def rotor(self) -> slice:
        start = len(self.body_names) + len(self.inflow_names)
        return slice(start, self.n_states)

    def index(self, name: str) -> int:
        """Position of state `name`."""
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"no state {name!r} in this model") from None

    @functools.cached_property
    def displacements(self) -> np.ndarray:
        """Indices of the blade modal displacements, shape (n_modes, n_blades)."""
        base = self.rotor.start
        k = np.arange(self.n_modes)[:, None] * 2 * self.n_blades
        out = base + k + np.arange(self.n_blades)[None, :]
        out.setflags(write=False)
        return out

    @functools.cached_property
    def velocities(self) -> np.ndarray:
        """Indices of the blade modal velocities, shape (n_modes, n_blades)."""
        out = self.displacements + self.n_blades
        out.setflags(write=False)
        return out

    def split_rotor(self, y):
        """(q, qd) of shape (..., n_blades, n_modes) from states (..., n_states)."""
        y = np.asarray(y)
        return np.swapaxes(y[..., self.displacements], -1, -2), np.swapaxes(y[..., self.velocities], -1, -2)


@dataclass(frozen=True)
class Diagnostics:
    """What one evaluation of the model computed (leading batch shape (...)).

    Attributes
    ----------
    ydot : ndarray, shape (..., n_states)
    rotor : RotorLoads
        Main-rotor loads, blade angles of attack, Mach numbers, coefficients.
    tail_rotor : TailRotorLoads or None
    forces, moments : dict of str to ndarray (..., 3)
        By component (``main_rotor``, ``tail_rotor``, ``fuselage``, each surface,
        ``gravity``), body axes, about the airframe c.g.
    accelerations : ndarray, shape (..., 6)
        c.g. acceleration (absolute, body axes) and angular acceleration.
    qdd : ndarray, shape (..., n_blades, n_modes)
        Blade modal accelerations.
    """

    ydot: np.ndarray
    rotor: RotorLoads
    tail_rotor: TailRotorLoads | None
    forces: dict = field(repr=False)
    moments: dict = field(repr=False)
    accelerations: np.ndarray = field(repr=False)
    qdd: np.ndarray = field(repr=False)


def _rotor_airfoils(aircraft: Aircraft) -> Aircraft:
    """The aircraft with the main rotor's `profile_drag_increment` added to the drag of
    its airfoils (tables, full range, or a linear airfoil's δ0); unchanged without one."""
    inc = aircraft.main_rotor.profile_drag_increment
    if inc == 0.0:
        return aircraft

    def shifted(table):
        out = np.asarray(table, dtype=float) + inc
        out.setflags(write=False)
        return out

    foils = {}
    for name, foil in aircraft.airfoils.items():
        if isinstance(foil, LinearAirfoil):
            foils[name] = dataclasses.replace(foil, drag0=foil.drag0 + inc)
        else:
            full = foil.full_range
            if full is not None:
                full = dataclasses.replace(full, drag=shifted(full.drag))
            foils[name] = dataclasses.replace(foil, drag=shifted(foil.drag), full_range=full)
    return dataclasses.replace(aircraft, airfoils=foils)


class Model:
    """Nonlinear coupled rotor–fuselage model of one aircraft.

    Parameters
    ----------
    aircraft : Aircraft, str or path-like
        The aircraft, or a shipped name (``"uh60a"``) or TOML file to load with
        `helidyn.load_aircraft`.
    inflow : {"dynamic", "uniform"}
        Pitt–Peters three-state dynamic inflow, or uniform dynamic (momentum) inflow.
    n_modes : int, optional
        Blade modes per blade (at least 1); default all modes below 6/rev.
    isolated_rotor : bool
        Hold the hub fixed (no body states, no tail rotor or airframe).
    altitude : float
        Pressure altitude [m] (ISA pressure; the ISA altitude on a standard day).
    temperature_offset : float
        ISA deviation ΔT [K]: the air is at the ISA pressure of `altitude` and the
        temperature T_ISA + ΔT, so ρ = p_ISA/(R T) and a = √(γ R T). A standard day at
        density altitude h_ρ is ``altitude=h_ρ`` with no offset (`density_altitude`
        gives h_ρ of any model).
    air_density : float, optional
        Override the density [kg/m³], finite and >= 0 (0 for a rotor in vacuum).
    hub_velocity : (float, float, float)
        Isolated rotor only: airframe velocity relative to the air, body axes [m/s].
    n_aero : int
        Blade-element stations (at least 2).
    compiled : bool, optional
        Deprecated and ignored: there is one compiled kernel for every input.
    wake_curvature : float
        K_R of the wake-curvature terms added to Pitt–Peters (Keller 1996; the hover
        terms of Zhao, Prasad & Peters 2004, `helidyn.physics.inflow`); 0 for none.
        GenHel's UH-60A schedule is 1.5 up to 20 kt and 0 above 40 kt.
    inflow_correction : array_like, shape (3, 3), optional
        A constant ΔL added to Pitt–Peters' L (shaft axes, the order of
        (λ0, λs, λc)), with `wake_curvature`: the finite-state inflow identified from
        the free wake at a trim (`helidyn.wake.identification.identify_inflow`, whose
        `IdentifiedInflow.model` passes both). Needs ``inflow="dynamic"``; linear
        models of it record ``inflow="wake_identified"``.
    blade_pitch_offsets : sequence of float, shape (Nb,), optional
        Pitch added to each blade (a pitch-link length offset) [rad], making the blades
        dissimilar: trim then solves every blade's motion and `linearize` averages over
        a whole revolution.
    element_inflow : ElementInflow, optional
        A prescribed inflow at the blade elements added to the inflow model's own
        (`helidyn.physics.inflow.ElementInflow`): the free wake's correction to
        Pitt–Peters at a trim, with its distortion under tip-path-plane rates
        (`helidyn.wake.coupling.trim_with_wake`). Its stations must be the model's.
    interference : {"wake_cylinder", "genhel"} or collection of str
        The main rotor's interference on the airframe. ``"wake_cylinder"`` (default):
        helidyn's own model, the fully developed downwash 2 λ0 ΩR inside the skewed wake
        cylinder on the empennage and none on the fuselage and tail rotor
        (`helidyn.physics.empennage`). ``"genhel"``: GenHel's empirical model (Howlett,
        NASA CR-166309; J-GenHel GenHel.jl) on all four of ``"fuselage"`` (rotor wash
        K_xf, K_zf), ``"stabilator"`` (wash K_xt, K_zt, dynamic-pressure ratio q_h and
        downwash ε), ``"fin"`` (K_xt, K_zt, q_v, sidewash σ) and ``"tail_rotor"``
        (K_xf, K_zf, q_v, σ, ε), with GenHel's UH-60A tables
        (`helidyn.physics.interference`); a collection of those names switches only
        those pieces to GenHel's form (the others keep helidyn's).

    Raises
    ------
    TypeError
        If `aircraft` is neither an `Aircraft` nor a name or path, or a count is not
        an integer.
    ValueError
        If an option is out of its range or not finite (the message names it).
    AircraftFileError
        If `aircraft` names no shipped vehicle and no valid file.

    Notes
    -----
    The model is immutable after construction and picklable; `rhs` and `evaluate`
    are pure functions of (y, u, ψ).
    """

    def __init__(
        self,
        aircraft: Aircraft,
        *,
        inflow: Literal["dynamic", "uniform"] = "dynamic",
        n_modes: int | None = None,
        isolated_rotor: bool = False,
        altitude: float = 0.0,
        temperature_offset: float = 0.0,
        air_density: float | None = None,
        hub_velocity: tuple[float, float, float] = (0.0, 0.0, 0.0),
        n_aero: int = 18,
        compiled: bool | None = None,
        wake_curvature: float = 0.0,
        blade_pitch_offsets=None,
        element_inflow: ElementInflow | None = None,
        interference="wake_cylinder",
        inflow_correction=None,
    ):
        if isinstance(aircraft, (str, os.PathLike)):
            from .aircraft.load import load_aircraft

            aircraft = load_aircraft(aircraft)
        elif not isinstance(aircraft, Aircraft):
            raise TypeError(f"aircraft must be an Aircraft (helidyn.load_aircraft), a shipped name or a file path; "
                            f"got {type(aircraft).__name__}")
        if not isinstance(inflow, str) or inflow not in ("dynamic", "uniform"):
            raise ValueError(f"inflow must be 'dynamic' or 'uniform'; got {inflow!r}")
        n_modes = None if n_modes is None else _count("n_modes", n_modes, 1)
        n_aero = _count("n_aero", n_aero, 2)
        if air_density is not None and not (_real(air_density) and 0.0 <= air_density < math.inf):
            raise ValueError(f"air_density must be a finite density >= 0 kg/m^3 (None: ISA); got {air_density!r}")
        if not _real(altitude):
            raise ValueError(f"altitude must be a finite number [m]; got {altitude!r}")
        if not _real(wake_curvature):
            raise ValueError(f"wake_curvature must be a finite number; got {wake_curvature!r}")
        try:
            hub = np.asarray(hub_velocity, dtype=float)
        except (TypeError, ValueError):
            hub = None
        if hub is None or hub.shape != (3,) or not np.all(np.isfinite(hub)):
            raise ValueError(f"hub_velocity must be 3 finite numbers (u, v, w) [m/s]; got {hub_velocity!r}")
        self.aircraft = aircraft
        self.inflow = inflow
        if not np.isfinite(wake_curvature) or (wake_curvature != 0.0 and inflow != "dynamic"):
            raise ValueError(f"wake_curvature must be finite and needs inflow='dynamic'; got {wake_curvature!r} "
                             f"with inflow={inflow!r}")
        self.wake_curvature = float(wake_curvature)
        self.inflow_correction = self._check_inflow_correction(inflow_correction, inflow)
        self.isolated_rotor = bool(isolated_rotor)
        atm = isa(altitude)
        self.altitude = float(altitude)
        if isinstance(temperature_offset, bool) or not isinstance(temperature_offset, (int, float)) \
                or not math.isfinite(temperature_offset) or atm.temperature + temperature_offset < 150.0:
            raise ValueError(f"temperature_offset must be a finite ISA deviation [K] leaving the air above 150 K; "
                             f"got {temperature_offset!r}")
        self.temperature_offset = float(temperature_offset)
        temperature = atm.temperature + self.temperature_offset
        density = atm.pressure / (R_AIR * temperature)
        self.density = float(density if air_density is None else air_density)
        self.speed_of_sound = float(math.sqrt(GAMMA * R_AIR * temperature))
        self.hub_velocity = hub
        nb = aircraft.main_rotor.n_blades
        try:
            offsets = np.zeros(nb) if blade_pitch_offsets is None else np.asarray(blade_pitch_offsets, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"blade_pitch_offsets must be {nb} numbers [rad]; got {blade_pitch_offsets!r}") from None
        if offsets.shape != (nb,) or not np.all(np.isfinite(offsets)) or np.any(np.abs(offsets) > 0.2):
            raise ValueError(f"blade_pitch_offsets must be {nb} finite pitch offsets below 0.2 rad; got {offsets!r}")
        self.rotor: RotorModel = build_rotor(_rotor_airfoils(aircraft), n_modes=n_modes, n_aero=n_aero,
                                             pitch_offsets=offsets)
        rm = self.rotor
        self.element_inflow = self._check_element_inflow(element_inflow)
        self.layout = StateLayout(
            n_blades=rm.n_blades,
            n_modes=rm.n_modes,
            inflow=inflow,
            isolated_rotor=self.isolated_rotor,
            mode_names=rm.modes.names,
        )
        m = aircraft.mass
        nb_mb = rm.n_blades * rm.blade_mass
        self.airframe_mass = m.mass - nb_mb
        cg_ref = np.asarray(m.cg)
        self.cg = (m.mass * cg_ref - nb_mb * np.asarray(aircraft.main_rotor.hub)) / self.airframe_mass
        self.inertia = inertia_matrix(m.ixx, m.iyy, m.izz, m.ixz)
        sign = aircraft.main_rotor.rotation_sign
        self.tail_axis = thrust_axis(aircraft.tail_rotor, sign)
        self.tail_arm = np.asarray(aircraft.tail_rotor.hub) - self.cg
        self.fuselage_arm = np.asarray(aircraft.fuselage.reference) - self.cg
        self.surface_arms = tuple(np.asarray(s.position) - self.cg for s in aircraft.empennage)
        self.gravity = STANDARD_GRAVITY
        self.interference = self._check_interference(interference)
        if compiled is not None:
            warnings.warn("Model(compiled=...) is deprecated and ignored: the model has one compiled kernel for "
                          "real and complex inputs", DeprecationWarning, stacklevel=2)
        self._pack()

    def _pack(self) -> None:
        """The model's data for the kernel (`helidyn.physics.coupled.rhs_state`)."""
        ac = self.aircraft
        body = kernel_data((1 if self.isolated_rotor else 0, 1 if self.inflow == "dynamic" else 0,
                            float(self.airframe_mass), self.inertia, float(self.gravity), self.hub_velocity,
                            float(self.density), float(self.speed_of_sound), float(self.wake_curvature),
                            np.zeros((3, 3)) if self.inflow_correction is None else self.inflow_correction))
        self._data = (body, *pack_rotor(self.rotor, self.element_inflow),
                      pack_tail_rotor(ac.tail_rotor, self.tail_axis, self.tail_arm),
                      pack_fuselage(ac.fuselage, self.fuselage_arm), pack_surfaces(ac.empennage, self.surface_arms),
                      self._pack_interference())
        rm = self.rotor
        self._empty = {}  # per dtype: the empty inflow, element-inflow and diagnostics inputs of one state
        self._diag_fields, self._diag_offsets = coupled.diagnostic_layout(rm.n_blades, rm.n_modes, rm.ra.size,
                                                                          len(ac.empennage))

    @staticmethod
    def _check_inflow_correction(correction, inflow: str):
        """`inflow_correction` as a float (3, 3) array, or None."""
        if correction is None:
            return None
        try:
            D = np.array(correction, dtype=float)
        except (TypeError, ValueError):
            D = None
        if D is None or D.shape != (3, 3) or not np.all(np.isfinite(D)):
            found = f"shape {D.shape}" if D is not None and D.shape != (3, 3) else (
                "non-finite entries" if D is not None else type(correction).__name__)
            raise ValueError(f"inflow_correction must be a finite 3 x 3 matrix (a correction of Pitt-Peters' L); "
                             f"got {found}")
        if inflow != "dynamic":
            raise ValueError(f"inflow_correction needs inflow='dynamic' (it corrects Pitt-Peters' L); got "
                             f"inflow={inflow!r}")
        D.setflags(write=False)
        return D

    def with_inflow_correction(self, correction, wake_curvature: float | None = None) -> "Model":
        """The same model with another correction of Pitt–Peters' L (None: without) and,
        if given, another wake curvature K_R (`inflow_correction`, `wake_curvature`)."""
        new = copy.copy(self)
        new.inflow_correction = self._check_inflow_correction(correction, self.inflow)
        if wake_curvature is not None:
            if not _real(wake_curvature) or self.inflow != "dynamic":
                raise ValueError(f"wake_curvature must be a finite number and needs inflow='dynamic'; got "
                                 f"{wake_curvature!r} with inflow={self.inflow!r}")
            new.wake_curvature = float(wake_curvature)
        new._pack()
        return new

    @property
    def inflow_model(self) -> str:
        """The inflow as linear models record it: ``"wake_identified"`` with an
        `inflow_correction`, else `inflow` ("dynamic" or "uniform")."""
        return "wake_identified" if self.inflow_correction is not None else self.inflow

    @staticmethod
    def _check_interference(interference) -> frozenset:
        """The GenHel pieces of `interference` (empty for helidyn's own model)."""
        if isinstance(interference, str):
            if interference == "wake_cylinder":
                return frozenset()
            if interference == "genhel":
                return frozenset(INTERFERENCE_PARTS)
            parts = None
        else:
            try:
                parts = frozenset(interference)
            except TypeError:
                parts = None
        if parts is None or not parts <= set(INTERFERENCE_PARTS):
            raise HelidynError(f"interference must be 'wake_cylinder', 'genhel' or a collection of "
                               f"{', '.join(INTERFERENCE_PARTS)}; got {interference!r}")
        return parts

    def _pack_interference(self) -> tuple:
        """GenHel's interference data for the kernel (`physics.interference.pack_interference`):
        the flags of the pieces used and the blades' tip flap per modal coordinate."""
        rm = self.rotor
        e = self.aircraft.main_rotor.blade.root.radius
        flap_tip = np.asarray(rm.Wa)[:, -1] / (rm.ra[-1] - e)
        return pack_interference(self.interference, flap_tip, self.aircraft.main_rotor.shaft_tilt, rm.n_blades)

    def _check_element_inflow(self, ei):
        if ei is None:
            return None
        if not isinstance(ei, ElementInflow):
            raise TypeError(f"element_inflow must be an ElementInflow; got {type(ei).__name__}")
        ra = self.rotor.ra
        if ei.radii.shape != ra.shape or not np.allclose(ei.radii, ra, rtol=0.0, atol=1e-9 * self.rotor.radius):
            raise ValueError(f"element_inflow.radii must be this model's {ra.size} blade-element stations "
                             f"(Model(n_aero=...)); got {ei.radii.size} stations")
        return ei

    def with_element_inflow(self, element_inflow: ElementInflow | None) -> "Model":
        """The same model with another prescribed element inflow (None: without)."""
        new = copy.copy(self)
        new.element_inflow = self._check_element_inflow(element_inflow)
        new._pack()
        return new

    # ------------------------------------------------------------------ helpers
    @property
    def dissimilar(self) -> bool:
        """Whether the blades differ (per-blade pitch offsets that are not all equal)."""
        off = self.rotor.pitch_offsets
        return bool(np.ptp(off) > 0.0)

    @property
    def omega(self) -> float:
        """Main-rotor speed [rad/s]."""
        return self.rotor.omega

    @property
    def density_altitude(self) -> float:
        """The ISA altitude of the model's air density [m] (troposphere):
        h_ρ = (T0/L)(1 − (ρ/ρ0)^(1/(g/(R L) − 1))) (ICAO Doc 7488)."""
        n = G0 / (R_AIR * LAPSE) - 1.0
        return float(T0 / LAPSE * (1.0 - (self.density / RHO_SL) ** (1.0 / n)))

    def __repr__(self) -> str:
        return (
            f"Model({self.aircraft.name!r}, inflow={self.inflow!r}, n_modes={self.layout.n_modes}, "
            f"isolated_rotor={self.isolated_rotor}, states={self.layout.n_states}"
            + (f", interference={self._interference_name()!r}" if self.interference else "") + ")"
        )

    def _interference_name(self):
        if self.interference == frozenset(INTERFERENCE_PARTS):
            return "genhel"
        return tuple(p for p in INTERFERENCE_PARTS if p in self.interference) or "wake_cylinder"

    def zero_state(self) -> np.ndarray:
        """A state vector of zeros, shape (n_states,)."""
        return np.zeros(self.layout.n_states)

    # ------------------------------------------------------------------ physics
    def rhs(self, y, u, psi) -> np.ndarray:
        """Time derivative of the state, ẏ = f(y, u, ψ).

        Parameters
        ----------
        y : array_like, shape (..., n_states)
        u : array_like, shape (..., 7)
            Controls (`CONTROL_NAMES`).
        psi : array_like, shape (...)
            Azimuth of blade 1 [rad].

        Returns
        -------
        ndarray, shape (..., n_states)
            Real or complex as the inputs (complex-step differentiation).

        Raises
        ------
        ValueError
            If `y`, `u` or `psi` has a non-finite entry (NaN or inf) or the wrong
            number of states or controls.
        TypeError
            If an input is not numeric.
        """
        y, u, psi = np.asarray(y), np.asarray(u), np.asarray(psi)
        self._check_finite(y, u, psi)
        return self._run(y, u, psi, diagnostics=False)[0]

    def _rhs(self, y, u, psi) -> np.ndarray:
        """`rhs` without the check of finite inputs: for the solvers inside helidyn
        (trim, linearize, simulate), whose states are finite by construction or
        checked there."""
        return self._run(y, u, psi, diagnostics=False)[0]

    def _check_finite(self, y, u, psi) -> None:
        """Raise a ValueError naming the first non-finite input; the search for it
        only on the way out. A single real state is tested by one dot product per
        input (NaN and inf propagate into it; a sum of squares that only overflows is
        looked at entry by entry); a batch by `numpy.isfinite`, not by a BLAS product:
        BLAS threads left spinning after a large product take the cores from the
        kernel's threads that follow (measured: 416 states 38 µs → 60 µs per state)."""
        if y.ndim == 1 and u.ndim == 1 and psi.ndim == 0 and y.dtype.kind == u.dtype.kind == psi.dtype.kind == "f":
            if math.isfinite(y.dot(y)) and math.isfinite(u.dot(u)) and math.isfinite(psi):  # one real state
                return
            ok = False
        else:
            ok = True
        for a in (y, u, psi) if ok else ():
            kind = a.dtype.kind
            if kind in "fc":
                ok = ok and (cmath.isfinite(a.item()) if a.ndim == 0 else bool(np.isfinite(a).all()))
            elif kind not in "iub":
                kinds = ", ".join(f"{n} {b.dtype}" for n, b in (("y", y), ("u", u), ("psi", psi)))
                raise TypeError(f"y, u and psi must be numeric arrays; got {kinds}")
        if ok:
            return
        for name, a, labels in (("y", y, self.layout.names), ("u", u, CONTROL_NAMES), ("psi", psi, None)):
            bad = ~np.isfinite(a)
            if bad.any():
                where = np.argwhere(bad)[0]
                label = f" ({labels[where[-1]]})" if labels is not None and a.ndim and a.shape[-1] == len(labels) else ""
                raise ValueError(f"{name} must be finite; found {a[tuple(where)]} at index {tuple(int(i) for i in where)}"
                                 f"{label}")

    def _check_shapes(self, y, u):
        L = self.layout
        if y.ndim == 0 or y.shape[-1] != L.n_states:
            raise ValueError(f"y has {y.shape[-1] if y.ndim else 0} states; this model has {L.n_states}")
        if u.ndim == 0 or u.shape[-1] != len(CONTROL_NAMES):
            raise ValueError(f"u has {u.shape[-1] if u.ndim else 0} controls; expected {len(CONTROL_NAMES)} "
                             f"({', '.join(CONTROL_NAMES)})")

    def _run(self, y, u, psi, *, diagnostics: bool, inflow=None, element_inflow=None):
        """The kernel over the broadcast batch: (ẏ, diagnostics buffer or None, batch shape)."""
        y, u, psi = np.asarray(y), np.asarray(u), np.asarray(psi)
        self._check_shapes(y, u)
        extra = [np.asarray(a) for a in (inflow, element_inflow) if a is not None]
        dtype = np.result_type(y, u, psi, *extra, float)
        if not (extra or diagnostics) and y.ndim == 1 and u.ndim == 1 and psi.ndim == 0:  # one state: no broadcasting
            return self._run_one(y, u, psi, dtype), None, ()
        batch = np.broadcast_shapes(y.shape[:-1], u.shape[:-1], psi.shape)
        rm = self.rotor
        if inflow is not None:
            batch = np.broadcast_shapes(batch, np.shape(inflow)[:-1])
        if element_inflow is not None:
            batch = np.broadcast_shapes(batch, np.shape(element_inflow)[:-2])

        def flat(a, tail):  # a writable C-contiguous copy: the kernel's one signature per dtype
            return np.array(np.broadcast_to(a, batch + tail).reshape((-1,) + tail), dtype=dtype, order="C")

        Y, U, PSI = flat(y, y.shape[-1:]), flat(u, u.shape[-1:]), flat(psi, ())
        n = Y.shape[0]
        NU = flat(inflow, (3,)) if inflow is not None else np.zeros((n, 0), dtype)
        EI = flat(element_inflow, (rm.n_blades, rm.ra.size)) if element_inflow is not None else np.zeros((n, 0, 0), dtype)
        DIAG = np.zeros((n, int(self._diag_offsets[-1]) if diagnostics else 0), dtype)
        with first_use_notice(("rhs", dtype), "model kernel"):
            out = coupled.rhs_batch(Y, U, PSI, self._data, NU, EI, DIAG, self._diag_offsets)
        return out.reshape(batch + y.shape[-1:]), DIAG if diagnostics else None, batch

    def _run_one(self, y, u, psi, dtype):
        Y = np.array(y, dtype=dtype, ndmin=2)
        U = np.array(u, dtype=dtype, ndmin=2)
        PSI = np.array(psi, dtype=dtype, ndmin=1)
        empty = self._empty.get(dtype)
        if empty is None:
            empty = self._empty.setdefault(dtype, (np.zeros((1, 0), dtype), np.zeros((1, 0, 0), dtype),
                                                   np.zeros((1, 0), dtype)))
        with first_use_notice(("rhs", dtype), "model kernel"):
            out = coupled.rhs_batch(Y, U, PSI, self._data, *empty, self._diag_offsets)
        return out[0]

    def evaluate(self, y, u, psi, *, inflow=None, element_inflow=None) -> Diagnostics:
        """`rhs` with everything it computed on the way (loads by component, angles):
        the same kernel, writing a diagnostics buffer.

        Parameters
        ----------
        y, u, psi
            As for `rhs`.
        inflow : array_like, shape (..., 3), optional
            (λ0, λs, λc) to use in the blade elements instead of the inflow states and
            the prescribed `element_inflow` of the model (the inflow states' rates are
            then not computed: ẏ there is zero).
        element_inflow : array_like, shape (..., Nb, n_a), optional
            Induced inflow at each blade element over ΩR (positive down), added.

        Raises
        ------
        ValueError, TypeError
            As `rhs`, for non-finite or non-numeric inputs.
        """
        y, u, psi = np.asarray(y), np.asarray(u), np.asarray(psi)
        self._check_finite(y, u, psi)
        for name, a in (("inflow", inflow), ("element_inflow", element_inflow)):
            if a is not None and not np.all(np.isfinite(a)):
                raise ValueError(f"{name} must be finite; it has NaN or inf entries")
        ydot, D, batch = self._run(y, u, psi, diagnostics=True, inflow=inflow, element_inflow=element_inflow)
        return self._diagnostics(ydot, D, batch)

    def _field(self, D, batch, name):
        at, shape = self._diag_fields[name]
        size = int(np.prod(shape))
        return D[:, at: at + size].reshape(batch + shape)

    def _diagnostics(self, ydot, D, batch) -> Diagnostics:
        L = self.layout
        f = lambda name: self._field(D, batch, name)  # noqa: E731
        elements = np.moveaxis(f("rotor.elements"), len(batch), 0)
        flow, aero = f("rotor.flow"), f("rotor.aero")
        rotor = RotorLoads(force=f("rotor.force"), moment=f("rotor.moment"), modal=f("rotor.modal"), P=f("rotor.P"),
                           H=f("rotor.H"), S=f("rotor.S"), J=f("rotor.J"),
                           thrust_coefficients=f("rotor.thrust_coefficients"), mu=flow[..., 0],
                           lambda_free=flow[..., 1], mu_c=flow[..., 2], mu_s=flow[..., 3], alpha=elements[0],
                           mach=elements[1], cl=elements[2], cd=elements[3], aero_force_shaft=aero[..., 0:3],
                           aero_moment_shaft=aero[..., 3:6], torque=f("rotor.torque")[..., 0])
        q_dd = np.swapaxes(ydot[..., L.velocities], -1, -2)
        forces, moments = f("forces"), f("moments")
        if L.isolated_rotor:
            return Diagnostics(ydot=ydot, rotor=rotor, tail_rotor=None, forces={"main_rotor": forces[..., 0, :]},
                               moments={"main_rotor": moments[..., 0, :]}, accelerations=np.zeros(batch + (6,)),
                               qdd=q_dd)
        t = f("tail_rotor")
        tail = TailRotorLoads(force=t[..., 0:3], moment=t[..., 3:6], thrust=t[..., 6], thrust_coefficient=t[..., 7],
                              torque=t[..., 8], inflow_rate=t[..., 9])
        names = ["main_rotor", "gravity", "tail_rotor", "fuselage"] + [srf.name for srf in self.aircraft.empennage]
        return Diagnostics(ydot=ydot, rotor=rotor, tail_rotor=tail,
                           forces={n: forces[..., i, :] for i, n in enumerate(names)},
                           moments={n: moments[..., i, :] for i, n in enumerate(names)},
                           accelerations=f("accelerations"), qdd=q_dd)
