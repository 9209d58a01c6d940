"""The model kernel against the frozen reference outputs (`tests/data/rhs_reference.npz`).

The reference was recorded from the model before its physics became one compiled
kernel (the plain-numpy evaluation; `tests/data/record_reference.py` says how), for
13 cases: articulated and hingeless rotors, tabulated and linear airfoils, GenHel
tables and Padfield's polynomials, a clockwise rotor, both inflow models, the
isolated rotor, wake curvature, dissimilar blades, a prescribed element inflow, a
tabulated lag damper (the UH-60A cases re-recorded from the kernel for two deliberate
changes of the physics and once for a new LAPACK's blade modes;
`tests/data/record_reference.py` says which). Each case's model is built with the blade
modes recorded with it, so the kernel is checked apart from the modal solution (whose
own checks are in tests/physics). Each output must agree to 1e-12 of its own scale: the largest
magnitude of that output over the case's states (a floor of 1e-300 keeps exact zeros
exact). Summation order differs between the two implementations, so exact equality
is not expected; 1e-12 is a thousand times the round-off of these sums.
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np
import pytest

from helidyn import Model

DATA = pathlib.Path(__file__).resolve().parent.parent / "data"
sys.path.insert(0, str(DATA))
import record_reference as rec  # noqa: E402

REF = np.load(DATA / "rhs_reference.npz")
TOL = 1e-12


def _model(case, aircraft, options):
    """The case's model, with the blade modes it was recorded with where the file has
    them (`record_reference.modes_held`: the UH-60A's modes differ between LAPACK
    builds by far more than the 1e-12 asked of the kernel)."""
    with rec.modes_held(rec.recorded_modes(REF, case)):
        return Model(rec.aircraft_data(aircraft), **rec.recorded_options(REF, case, aircraft, options))


def _close(name, got, want):
    got, want = np.asarray(got), np.asarray(want)
    assert got.shape == want.shape, f"{name}: shape {got.shape}, reference {want.shape}"
    scale = max(float(np.max(np.abs(want))) if want.size else 0.0, 1e-300)
    err = float(np.max(np.abs(got - want))) / scale if want.size else 0.0
    assert err <= TOL, f"{name}: differs from the reference by {err:.2e} of its scale {scale:.3g}"


@pytest.mark.parametrize("case, aircraft, options", rec.CASES, ids=[c[0] for c in rec.CASES])
def test_kernel_reproduces_the_frozen_reference(case, aircraft, options):
    model = _model(case, aircraft, options)
    y, u, psi = REF[f"{case}/y"], REF[f"{case}/u"], REF[f"{case}/psi"]
    _close("rhs", model.rhs(y, u, psi), REF[f"{case}/ydot"])
    single = model.rhs(y[0], u[0], psi[0])
    _close("rhs of one state", single, REF[f"{case}/ydot"][0])
    got = rec.diagnostics(model.evaluate(y, u, psi))
    keys = [k.split("/", 1)[1] for k in REF.files if k.startswith(case + "/")]
    expected = {k for k in keys if k not in ("y", "u", "psi", "dy", "du", "ydot_directional")
                and not k.startswith(("ei_", "modes."))}
    assert expected == set(got), f"diagnostics fields differ: {sorted(expected ^ set(got))}"
    for key in sorted(expected):
        _close(key, got[key], REF[f"{case}/{key}"])
    h = 1e-30
    dy, du = REF[f"{case}/dy"], REF[f"{case}/du"]
    directional = model.rhs(y + 1j * h * dy, u + 1j * h * du, psi).imag / h
    _close("complex-step directional derivative", directional, REF[f"{case}/ydot_directional"])
