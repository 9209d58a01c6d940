"""Property-based checks: any mutation of a valid file is accepted and physical, or
rejected with AircraftFileError — never another exception."""

from __future__ import annotations

import copy
import dataclasses
import math
import tomllib

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from helidyn import AircraftFileError, BladeModesError, aircraft_from_dict, blade_modes, load_aircraft
from helidyn.aircraft import DATA_DIR

SETTINGS = settings(max_examples=int(__import__("os").environ.get("HELIDYN_MUTATIONS", "60")), deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _document(name: str) -> dict:
    with open(DATA_DIR / f"{name}.toml", "rb") as f:
        return tomllib.load(f)


DOCS = {name: _document(name) for name in ("bo105", "uh60a")}


def _paths(node, prefix=()):
    """Every key path and list index of a parsed TOML document."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield prefix + (k,)
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node[:6]):
            yield prefix + (i,)
            yield from _paths(v, prefix + (i,))


PATHS = {name: list(_paths(doc)) for name, doc in DOCS.items()}

values = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-10, 10**6),
    st.text(max_size=5),
    st.booleans(),
    st.lists(st.floats(-1e3, 1e3), max_size=4),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
)


@st.composite
def mutated(draw, name):
    doc = copy.deepcopy(DOCS[name])
    path = draw(st.sampled_from(PATHS[name]))
    parent = doc
    for p in path[:-1]:
        parent = parent[p]
    key = path[-1]
    action = draw(st.sampled_from(["replace", "delete", "scale", "unknown", "truncate"]))
    if action == "replace":
        parent[key] = draw(values)
    elif action == "delete":
        del parent[key]
    elif action == "scale":
        old = parent[key]
        factor = draw(st.sampled_from([-1.0, 0.0, 1e-6, 0.5, 2.0, 1e6]))
        if isinstance(old, (int, float)) and not isinstance(old, bool):
            parent[key] = type(old)(old * factor) if isinstance(old, float) else int(old * factor)
        elif isinstance(old, list) and old and all(isinstance(x, (int, float)) for x in old):
            parent[key] = [x * factor for x in old]
    elif action == "unknown":
        target = parent[key] if isinstance(parent[key], dict) else parent
        if isinstance(target, dict):
            target["not_a_key"] = 1.0
    elif action == "truncate":
        if isinstance(parent[key], list):
            parent[key] = parent[key][: draw(st.integers(0, max(len(parent[key]) - 1, 0)))]
    return doc


def _all_finite(obj, where="aircraft"):
    if dataclasses.is_dataclass(obj):
        for f in dataclasses.fields(obj):
            _all_finite(getattr(obj, f.name), f"{where}.{f.name}")
    elif isinstance(obj, dict):
        for k, v in obj.items():
            _all_finite(v, f"{where}.{k}")
    elif isinstance(obj, tuple):
        for i, v in enumerate(obj):
            _all_finite(v, f"{where}[{i}]")
    elif isinstance(obj, (float, np.ndarray)):
        assert np.all(np.isfinite(obj)), where


def _assert_physical(aircraft):
    _all_finite(aircraft)
    mr = aircraft.main_rotor
    assert aircraft.mass.mass > 0 and mr.radius > 0 and mr.omega > 0
    assert 0 < mr.solidity < 1 and aircraft.disk_loading > 0
    assert mr.blade.flap_inertia > 0
    gamma = aircraft.lock_number()
    assert math.isfinite(gamma) and gamma > 0
    try:
        modes = blade_modes(mr.blade, mr.omega, n_modes=4, n_elements=12)
    except BladeModesError:
        return
    assert np.all(np.isfinite(modes.frequencies)) and np.all(modes.frequencies >= 0)


def _check(doc):
    try:
        aircraft = aircraft_from_dict(doc, source="mutant.toml", base_dir=DATA_DIR)
    except AircraftFileError as exc:
        assert str(exc).startswith("mutant.toml") or ".toml" in exc.source
        return
    _assert_physical(aircraft)


@SETTINGS
@given(mutated("bo105"))
def test_mutated_bo105(doc):
    _check(doc)


@pytest.mark.slow  # opt-in (8 s on 2 cores): test_mutated_bo105 runs the same checks by default
@SETTINGS
@given(mutated("uh60a"))
def test_mutated_uh60a(doc):
    _check(doc)


@SETTINGS
@given(st.data())
def test_mutated_text(tmp_path_factory, data):
    """Edits of the file's text: invalid TOML is an AircraftFileError too."""
    text = (DATA_DIR / "bo105.toml").read_text()
    lines = text.splitlines()
    i = data.draw(st.integers(0, len(lines) - 1))
    edit = data.draw(st.sampled_from(["drop", "dup", "garble"]))
    if edit == "drop":
        del lines[i]
    elif edit == "dup":
        lines.insert(i, lines[i])
    else:
        j = data.draw(st.integers(0, max(len(lines[i]) - 1, 0)))
        lines[i] = lines[i][:j] + data.draw(st.sampled_from(["=", "[", '"', "-", "x", "]]"])) + lines[i][j + 1 :]
    path = tmp_path_factory.mktemp("mut") / "bo105_mutant.toml"
    path.write_text("\n".join(lines))
    try:
        aircraft = load_aircraft(path)
    except AircraftFileError:
        return
    _assert_physical(aircraft)
