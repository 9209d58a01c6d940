"""`LinearSystem`: the base of linear and reduced models, its file format and registry;
files written by helidyn 0.1.0 (`tests/data/legacy_linear`) still load."""

from __future__ import annotations

import dataclasses
import math
import pathlib

import numpy as np
import pytest

from helidyn import LinearModel, LinearSystem, ReducedModel, reduce
from helidyn.linear_system import register, split_inflow

LEGACY = pathlib.Path(__file__).parent / "data" / "legacy_linear"


def toy() -> LinearModel:
    """The model of `tests/data/record_legacy_linear.py`, spelled the current way."""
    A = np.array([[-0.5, 0.1, 0.0], [0.2, -1.0, 0.3], [0.0, 0.4, -20.0]])
    B = np.array([[1.0, 0.0], [0.0, 2.0], [0.5, 0.5]])
    A_R = np.stack([A, A + 0.01])
    B_R = np.stack([B, B - 0.01])
    return LinearModel(A=A, B=B, states=("u", "w", "q1_0"), inputs=("theta_0", "theta_1s"),
                       psi=np.array([0.0, np.pi / 4]), A_rotating=A_R, B_rotating=B_R, A_fixed=A_R + 0.1,
                       B_fixed=B_R + 0.1, rotating_states=("u", "w", "q1"), method="central",
                       method_difference=1e-7, periodicity=0.02, aircraft="toy", speed=41.0, omega=27.0,
                       rotor_modes=("flap1",), rotor_per_rev=np.array([1.04]), cg_shift=np.array([0.0, 0.0, 0.1]),
                       inflow="dynamic", free_wake=True)


def assert_same(a: LinearSystem, b: LinearSystem) -> None:
    """Same class and same stored fields (the trim is not stored); floating-point
    values to 1e-12 relative, since a model recomputed here (`reduce`'s error measure,
    from SVDs) carries the round-off of this machine's LAPACK, not the recording's."""
    assert type(a) is type(b)
    for f in dataclasses.fields(a):
        if "stored" in f.metadata:
            x, y = getattr(a, f.name), getattr(b, f.name)
            if isinstance(x, np.ndarray) and np.issubdtype(x.dtype, np.inexact):
                np.testing.assert_allclose(x, y, rtol=1e-12, atol=0.0, err_msg=f.name)
            elif isinstance(x, np.ndarray):
                np.testing.assert_array_equal(x, y, err_msg=f.name)
            elif isinstance(x, float):
                assert (x != x and y != y) or math.isclose(x, y, rel_tol=1e-12), f.name
            else:
                assert x == y or (x != x and y != y), f.name


@pytest.mark.parametrize("suffix", [".npz", ".mat"])
def test_legacy_linear_model_loads(suffix):
    """A LinearModel file of 0.1.0 loads as a LinearModel; its one-string inflow
    ("dynamic+free wake") comes back split into inflow and free_wake."""
    back = LinearModel.load(LEGACY / f"linear{suffix}")
    assert_same(back, toy())
    assert (back.inflow, back.free_wake) == ("dynamic", True)


@pytest.mark.parametrize("suffix", [".npz", ".mat"])
def test_legacy_reduced_model_loads(suffix):
    """A reduced-model file of 0.1.0 (recognised by its C, with empty per-azimuth
    arrays) loads as a ReducedModel equal to today's reduction of the same model."""
    back = LinearModel.load(LEGACY / f"reduced{suffix}")
    assert_same(back, reduce(toy(), keep=["u", "w"]))
    assert not hasattr(back, "psi") and not hasattr(back, "A_rotating")


@pytest.mark.parametrize("suffix", [".npz", ".mat"])
def test_save_and_load_round_trip(tmp_path, suffix):
    """Both classes come back as themselves, whichever class `load` is called on."""
    lin = toy()
    red = reduce(lin, keep=["u", "w"], method="truncate")
    for model in (lin, red):
        path = tmp_path / f"{model.kind}{suffix}"
        model.save(path)
        for cls in (LinearSystem, LinearModel, ReducedModel):
            assert_same(cls.load(path), model)


def test_files_record_their_kind(tmp_path):
    toy().save(tmp_path / "lin.npz")
    reduce(toy(), keep=["u", "w"]).save(tmp_path / "red.npz")
    assert str(np.load(tmp_path / "lin.npz")["kind"]) == "linear"
    data = np.load(tmp_path / "red.npz")
    assert str(data["kind"]) == "reduced" and "psi" not in data


def test_unknown_kind_is_refused(tmp_path):
    path = tmp_path / "odd.npz"
    toy().save(path)
    data = dict(np.load(path))
    data["kind"] = np.array("mystery")
    np.savez(path, **data)
    with pytest.raises(ValueError, match="unknown linear-system kind 'mystery'"):
        LinearSystem.load(path)


def test_registry_refuses_a_second_class_for_a_kind():
    @dataclasses.dataclass(frozen=True)
    class Other(LinearSystem):
        pass

    with pytest.raises(ValueError, match="already registered"):
        register("linear")(Other)


def test_a_new_kind_saves_and_loads_without_touching_the_base(tmp_path):
    """A subclass registered under a new kind stores and reads its own fields."""
    from helidyn.linear_system import stored

    @register("test-gain")
    @dataclasses.dataclass(frozen=True)
    class Gain(LinearSystem):
        gain: float = stored("float", default=1.0)

    g = Gain(A=-np.eye(1), B=np.ones((1, 1)), states=("x",), inputs=("u",), gain=3.5)
    g.save(tmp_path / "g.npz")
    back = LinearSystem.load(tmp_path / "g.npz")
    assert type(back) is Gain and back.gain == 3.5


def test_reduced_model_is_a_linear_system_without_azimuths():
    red = reduce(toy(), keep=["u", "w"])
    assert isinstance(red, LinearSystem) and not isinstance(red, LinearModel)
    names = {f.name for f in dataclasses.fields(red)}
    assert not names & {"psi", "A_rotating", "B_rotating", "A_fixed", "B_fixed", "rotating_states"}
    assert (red.inflow, red.free_wake, red.aircraft) == ("dynamic", True, "toy")


def test_one_string_inflow_is_deprecated():
    """inflow="dynamic+free wake" (the 0.1.0 spelling) warns and is split."""
    with pytest.warns(DeprecationWarning, match="free_wake=True"):
        lin = dataclasses.replace(toy(), inflow="dynamic+free wake", free_wake=False)
    assert (lin.inflow, lin.free_wake) == ("dynamic", True)
    assert lin.inflow_description == "dynamic inflow with free wake"
    assert split_inflow("uniform") == ("uniform", False)


def test_inflow_is_one_of_the_documented_models():
    with pytest.raises(ValueError, match="inflow must be one of dynamic, uniform, unspecified"):
        dataclasses.replace(toy(), inflow="free wake")
