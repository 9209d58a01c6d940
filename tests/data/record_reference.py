"""Record the frozen reference outputs of the model's right-hand side.

Run once, from the repository root, to (re)write ``tests/data/rhs_reference.npz``:

    python tests/data/record_reference.py

or, to rewrite only some cases' outputs at their recorded inputs (with their blade
modes recorded beside them):

    python tests/data/record_reference.py --outputs-of uh60a,uh60a_kr

or to add the blade modes of cases whose outputs the model reproduces as it stands:

    python tests/data/record_reference.py --modes-of bo105,lynx

The file was recorded from the model as it stood before its physics moved into one
compiled kernel (the plain-numpy `Model.evaluate` of commit b99f6a4), so that the
kernel can be held to it (`tests/model/test_reference.py`). It holds, for a spread
of aircraft and options, states y, controls u and azimuths ψ, and what the model
returned there: ẏ, a complex-step directional derivative of ẏ, and diagnostics
(loads by component, main-rotor coefficients, blade-element angles).
Re-recording it from a newer model defeats its purpose; do it only for a deliberate
change of the physics, and say so in the commit.

Deliberate changes since: the nine UH-60A cases were re-recorded from the kernel when
the control-rate inputs entered the blade pitch rate and the stabilator schedule's
breakpoints were rounded to C¹ (the states carry control rates of about 0.01 rad/s,
and state 2, at 41.19 m/s, lies 0.03 m/s from the 80 kt breakpoint). Before that,
with the control rates zeroed, the kernel reproduced every old case to 1e-15 except
that state (1e-5 of scale); the rates moved ẏ by at most 1e-3 of scale. The Bo105,
Lynx and Puma cases (rigid blades: the pitch rate has no degree of freedom to act
on) were unchanged and are still the plain-numpy model's.

Every case now also carries the blade modes its outputs were computed with
(``<case>/modes.*``), and the test builds its models with them (`modes_held`): the
kernel is checked apart from the modal solution. The nine UH-60A cases' outputs were
re-recorded once more, at their recorded inputs and with no change of the physics,
because a fresh environment's LAPACK gave the UH-60A's ill-conditioned eigenproblem
modes 5e-4 away from the recording's (the landed code reproduced the new outputs
exactly given the new modes); the other cases' modes were added as the model computed
them, reproducing their outputs to 1e-15.
"""

from __future__ import annotations

import contextlib
import pathlib
import sys
from unittest import mock

import numpy as np

from helidyn import Model, load_aircraft
from helidyn.physics.blade_modes import Modes
from helidyn.physics.inflow import ElementInflow

OUT = pathlib.Path(__file__).with_name("rhs_reference.npz")

#: (case name, aircraft, Model options). Covers articulated (UH-60A, Puma) and
#: hingeless (Bo105, Lynx) rotors, tabulated and linear airfoils, GenHel tables and
#: Padfield's polynomials, a clockwise rotor, both inflow models, the isolated rotor,
#: wake curvature, dissimilar blades and a prescribed element inflow.
CASES = [
    ("uh60a", "uh60a", {}),
    ("uh60a_modes2", "uh60a", {"n_modes": 2}),
    ("bo105", "bo105", {}),
    ("lynx", "lynx", {}),
    ("puma", "puma", {}),
    ("uh60a_uniform", "uh60a", {"inflow": "uniform"}),
    ("uh60a_isolated", "uh60a", {"inflow": "uniform", "isolated_rotor": True, "hub_velocity": (20.0, 1.0, 2.0)}),
    ("bo105_isolated", "bo105", {"isolated_rotor": True, "hub_velocity": (30.0, 0.0, -1.0)}),
    ("uh60a_kr", "uh60a", {"wake_curvature": 1.5}),
    ("uh60a_dissimilar", "uh60a", {"blade_pitch_offsets": [0.01, 0.0, -0.005, 0.0]}),
    ("uh60a_element_inflow", "uh60a", {"element_inflow": "random"}),
    ("uh60a_altitude", "uh60a", {"altitude": 1600.0}),
    ("uh60a_table_damper", "uh60a_table_damper", {}),
]

N_STATES = 6


def element_inflow(model, rng):
    ra = model.rotor.ra
    nc = 5
    coef = rng.normal(scale=0.01, size=(nc, ra.size))
    rate = rng.normal(scale=0.05, size=(2, nc, ra.size))
    return ElementInflow(radii=ra, coefficients=coef, rate_coefficients=rate, reference_rates=np.array([0.001, -0.002]))


def table_damper_uh60a():
    """The UH-60A with a tabulated (nonlinear, saturating) lag damper."""
    import dataclasses

    from helidyn.aircraft.schema import LagDamper

    ac = load_aircraft("uh60a")
    rate = np.array([0.0, 0.1, 0.3, 1.0])
    damper = LagDamper(kind="table", rate=rate, moment=np.array([0.0, 1500.0, 3000.0, 4000.0]))
    blade = ac.main_rotor.blade
    blade = dataclasses.replace(blade, root=dataclasses.replace(blade.root, lag_damper=damper))
    return dataclasses.replace(ac, main_rotor=dataclasses.replace(ac.main_rotor, blade=blade))


def aircraft_data(name):
    """The case's aircraft as the reference was recorded: the UH-60A's profile-drag
    increment (GenHel's DCDMR = 0.002, added to its file after the recording) is held
    at zero, so the cases stay those of the recording; the increment is data added to
    the airfoil tables before the kernel sees them (`helidyn.model._rotor_airfoils`),
    checked by tests/model/test_model.py."""
    import dataclasses

    ac = table_damper_uh60a() if name == "uh60a_table_damper" else load_aircraft(name)
    if ac.main_rotor.profile_drag_increment:
        ac = dataclasses.replace(ac, main_rotor=dataclasses.replace(ac.main_rotor, profile_drag_increment=0.0))
    return ac


#: The fields of a case's blade modes as recorded (``<case>/modes.<field>``).
MODE_FIELDS = ("omega", "frequencies", "names", "r", "shapes", "energy_fractions", "kind")


def mode_record(modes: Modes) -> dict:
    """`modes` as arrays for the reference file."""
    return {f"modes.{f}": np.asarray(getattr(modes, f)) for f in MODE_FIELDS}


def recorded_modes(ref, case: str) -> Modes | None:
    """The blade modes recorded with `case`, or None where none were (the cases still
    the plain-numpy model's)."""
    if f"{case}/modes.shapes" not in ref:
        return None
    v = {f: ref[f"{case}/modes.{f}"] for f in MODE_FIELDS}
    return Modes(omega=float(v["omega"]), frequencies=v["frequencies"], names=tuple(str(n) for n in v["names"]),
                 r=v["r"], shapes=v["shapes"], energy_fractions=v["energy_fractions"], kind=str(v["kind"]))


@contextlib.contextmanager
def modes_held(modes: Modes | None):
    """Models built inside take `modes` as their blade modes instead of solving the
    blade's finite-element eigenproblem (nothing changes for None).

    The UH-60A's eigenproblem is ill-conditioned enough (ε·λ_max/λ_1 ≈ 7e-3,
    `helidyn.physics.blade_modes.MAX_CONDITION`) that LAPACK builds differ in its
    modes by up to 5e-4 (flap1's frequency: SciPy's "gv" against "gvd" drivers), far
    above the 1e-12 to which the kernel is held; the reference therefore carries the
    modes it was recorded with."""
    if modes is None:
        yield
        return
    with mock.patch("helidyn.physics.rotor.blade_modes", lambda *args, **kwargs: modes):
        yield


def build(aircraft, options, rng):
    options = dict(options)
    if options.get("element_inflow") == "random":
        base = Model(aircraft_data(aircraft))
        options["element_inflow"] = element_inflow(base, rng)
    return Model(aircraft_data(aircraft), **options)


def states(model, rng):
    """A spread: hover, 40, 80 and 140 kt-like speeds, sideslip, rates, rotor motion."""
    L = model.layout
    speeds = [(0.5, 0.0, 0.2), (20.0, 2.0, 1.0), (41.0, -3.0, 2.5), (72.0, 1.0, 4.0), (10.0, 8.0, -2.0), (55.0, 0.0, 0.0)]
    ys, us, psis = [], [], []
    for i in range(N_STATES):
        y = model.zero_state()
        if not L.isolated_rotor:
            y[0:3] = speeds[i]
            y[3:6] = rng.normal(scale=0.05, size=3)
            y[6:9] = [rng.normal(scale=0.05), rng.normal(scale=0.05), rng.uniform(-1, 1)]
            y[9] = 0.05 + rng.normal(scale=0.01)
        nu = np.array([0.05, 0.004, 0.01]) + rng.normal(scale=0.005, size=3)
        y[L.inflow_slice] = nu[: len(L.inflow_names)]
        y[L.rotor] = rng.normal(scale=0.02, size=L.rotor.stop - L.rotor.start)
        u = np.radians([15.0, 1.0, -2.0, 10.0, 0.0, 0.0, 0.0]) + rng.normal(scale=0.01, size=7)
        ys.append(y)
        us.append(u)
        psis.append(rng.uniform(0.0, 2 * np.pi))
    return np.array(ys), np.array(us), np.array(psis)


def diagnostics(d):
    out = {"ydot": d.ydot, "accelerations": d.accelerations, "qdd": d.qdd}
    r = d.rotor
    for key in ("force", "moment", "thrust_coefficients", "mu", "lambda_free", "mu_c", "mu_s", "alpha", "mach", "cl",
                "cd", "aero_force_shaft", "aero_moment_shaft", "torque", "modal"):
        out[f"rotor.{key}"] = getattr(r, key)
    if d.tail_rotor is not None:
        for key in ("force", "moment", "thrust", "thrust_coefficient", "torque", "inflow_rate"):
            out[f"tail_rotor.{key}"] = getattr(d.tail_rotor, key)
    for name, f in d.forces.items():
        out[f"forces.{name}"] = f
    for name, m in d.moments.items():
        out[f"moments.{name}"] = m
    return out


def record():
    rng = np.random.default_rng(20261216)
    data = {}
    for case, aircraft, options in CASES:
        model = build(aircraft, options, rng)
        y, u, psi = states(model, rng)
        data[f"{case}/y"], data[f"{case}/u"], data[f"{case}/psi"] = y, u, psi
        if model.element_inflow is not None:
            ei = model.element_inflow
            data[f"{case}/ei_coefficients"] = ei.coefficients
            data[f"{case}/ei_rate_coefficients"] = ei.rate_coefficients
            data[f"{case}/ei_reference_rates"] = ei.reference_rates
        d = model.evaluate(y, u, psi)
        for key, value in diagnostics(d).items():
            data[f"{case}/{key}"] = np.asarray(value)
        # complex-step directional derivative along a fixed random direction (y and u)
        dy = rng.normal(size=y.shape)
        du = rng.normal(scale=0.01, size=u.shape)
        h = 1e-30
        data[f"{case}/dy"], data[f"{case}/du"] = dy, du
        data[f"{case}/ydot_directional"] = model.evaluate(y + 1j * h * dy, u + 1j * h * du, psi).ydot.imag / h
        print(f"{case}: {model.layout.n_states} states", file=sys.stderr)
    np.savez_compressed(OUT, **data)
    print(f"wrote {OUT} ({OUT.stat().st_size / 1024:.0f} KiB)", file=sys.stderr)


def recorded_options(ref, case: str, aircraft: str, options: dict) -> dict:
    """The case's Model options, its prescribed element inflow rebuilt from the record."""
    options = dict(options)
    if options.get("element_inflow") == "random":
        options["element_inflow"] = ElementInflow(
            radii=Model(aircraft_data(aircraft)).rotor.ra, coefficients=ref[f"{case}/ei_coefficients"],
            rate_coefficients=ref[f"{case}/ei_rate_coefficients"], reference_rates=ref[f"{case}/ei_reference_rates"])
    return options


def rerecord_outputs(cases):
    """Rewrite the outputs of `cases` (names of `CASES`) from the model as it stands, at
    their recorded states, controls and directions, with their blade modes recorded
    beside them; every other case is left as it is."""
    ref = dict(np.load(OUT))
    for case, aircraft, options in CASES:
        if case not in cases:
            continue
        options = recorded_options(ref, case, aircraft, options)
        modes = Model(aircraft_data(aircraft), **options).rotor.modes
        with modes_held(modes):
            model = Model(aircraft_data(aircraft), **options)
        for key, value in mode_record(modes).items():
            ref[f"{case}/{key}"] = value
        y, u, psi = ref[f"{case}/y"], ref[f"{case}/u"], ref[f"{case}/psi"]
        for key, value in diagnostics(model.evaluate(y, u, psi)).items():
            ref[f"{case}/{key}"] = np.asarray(value)
        dy, du, h = ref[f"{case}/dy"], ref[f"{case}/du"], 1e-30
        ref[f"{case}/ydot_directional"] = model.evaluate(y + 1j * h * dy, u + 1j * h * du, psi).ydot.imag / h
        print(f"{case}: outputs re-recorded", file=sys.stderr)
    np.savez_compressed(OUT, **ref)
    print(f"wrote {OUT} ({OUT.stat().st_size / 1024:.0f} KiB)", file=sys.stderr)


def record_modes(cases):
    """Add to `cases` the blade modes the model computes now, leaving their outputs
    as they are: for cases whose outputs these modes reproduce (checked here to 1e-12),
    so that a later change of the modal solution leaves the kernel's check intact."""
    ref = dict(np.load(OUT))
    for case, aircraft, options in CASES:
        if case not in cases:
            continue
        options = recorded_options(ref, case, aircraft, options)
        model = Model(aircraft_data(aircraft), **options)
        want = ref[f"{case}/ydot"]
        got = model.rhs(ref[f"{case}/y"], ref[f"{case}/u"], ref[f"{case}/psi"])
        err = np.abs(got - want).max() / np.abs(want).max()
        if err > 1e-12:
            raise SystemExit(f"{case}: the model's outputs differ from the record by {err:.2e}; not adding its modes")
        for key, value in mode_record(model.rotor.modes).items():
            ref[f"{case}/{key}"] = value
        print(f"{case}: modes recorded (outputs reproduced to {err:.1e})", file=sys.stderr)
    np.savez_compressed(OUT, **ref)
    print(f"wrote {OUT} ({OUT.stat().st_size / 1024:.0f} KiB)", file=sys.stderr)


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--outputs-of":
        rerecord_outputs(sys.argv[2].split(","))
    elif len(sys.argv) > 2 and sys.argv[1] == "--modes-of":
        record_modes(sys.argv[2].split(","))
    else:
        record()
