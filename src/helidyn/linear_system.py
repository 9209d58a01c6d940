"""The base of every linear model: matrices, names, provenance, and file input/output.

`LinearSystem` holds what a linearization (`helidyn.LinearModel`) and a reduction of
one (`helidyn.ReducedModel`) share: the state and input matrices with their names,
the trim they came from, and the record of the aircraft, flight condition and inflow.
`save` writes any subclass to .npz or .mat with its kind (``"kind"``, the name under
which the class registered with `register`); `load` reads the kind back and builds
that class, so the base knows no subclass's fields.

Each stored field names its decoder (`stored`, ``metadata["stored"]``, `_DECODERS`);
fields without one (the trim) are not written. Files written before the kind was
stored (helidyn 0.1.0) load too: a reduced model was recognised by its ``C`` entry.

Inflow record
-------------
``inflow`` is the model's inflow, one of `INFLOW_MODELS`: "dynamic" (Pitt–Peters),
"uniform", "wake_identified" (Pitt–Peters with L and K_R identified from the free wake,
`helidyn.wake.identification`), "free_wake" / "free_wake_frozen" (the thesis's model
without inflow states), or "unspecified" (built by hand); ``free_wake`` is True when the model
carried the free wake's element inflow on top of it (`helidyn.trim_with_wake`).
Earlier files wrote both as one string ("dynamic+free wake"); they are split on load.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, Any

import numpy as np

from ._model_file import SUFFIXES, read_model_file
from .errors import ModelFileError

if TYPE_CHECKING:
    from .trim import TrimResult

__all__ = ["INFLOW_MODELS", "SUFFIXES", "LinearSystem", "register"]



#: Values of `LinearSystem.inflow`.
INFLOW_MODELS = ("dynamic", "uniform", "unspecified", "free_wake", "free_wake_frozen", "wake_identified")

_LEGACY_FREE_WAKE = "+free wake"
_REGISTRY: dict[str, type] = {}


def register(kind: str):
    """Class decorator: record a `LinearSystem` subclass under `kind` for `load`.

    Parameters
    ----------
    kind : str
        Stored in every file the class saves (``"kind"``).
    """

    def decorate(cls):
        if kind in _REGISTRY and _REGISTRY[kind] is not cls:
            raise ValueError(f"linear-system kind {kind!r} is already registered to {_REGISTRY[kind].__name__}")
        cls.kind = kind
        _REGISTRY[kind] = cls
        return cls

    return decorate


def stored(kind: str, **kwargs) -> Any:
    """A dataclass field that `LinearSystem.save` writes and `load` reads back.

    Parameters
    ----------
    kind : str
        Its decoder, a key of `_DECODERS` ("matrix", "names", "float", ...).
    **kwargs
        Passed to `dataclasses.field` (default, default_factory, repr, kw_only).

    Returns
    -------
    dataclasses.Field
    """
    return field(metadata={"stored": kind}, **kwargs)


def split_inflow(inflow: str) -> tuple[str, bool]:
    """Inflow model and free-wake flag from the one-string form of earlier versions.

    Parameters
    ----------
    inflow : str
        E.g. "dynamic", "dynamic+free wake".

    Returns
    -------
    inflow : str
    free_wake : bool
    """
    if inflow.endswith(_LEGACY_FREE_WAKE):
        return inflow[: -len(_LEGACY_FREE_WAKE)], True
    return inflow, False


def _names(raw, ctx) -> tuple[str, ...]:
    return tuple(str(s).strip() for s in np.ravel(raw))


def _scalar(raw):
    return np.asarray(raw).ravel()[0]


_DECODERS = {
    "matrix": lambda raw, ctx: np.atleast_2d(np.asarray(raw, dtype=float)),
    "rows_n": lambda raw, ctx: np.reshape(raw, (-1, ctx["n"])),  # (k, n_states)
    "rows_m": lambda raw, ctx: np.reshape(raw, (-1, ctx["m"])),  # (k, n_inputs)
    "stack_nn": lambda raw, ctx: np.reshape(raw, (-1, ctx["n"], ctx["n"])),
    "stack_nm": lambda raw, ctx: np.reshape(raw, (-1, ctx["n"], ctx["m"])),
    "vector": lambda raw, ctx: np.ravel(raw).astype(float),
    "floats": lambda raw, ctx: tuple(np.ravel(raw).astype(float)),
    "names": _names,
    "str": lambda raw, ctx: str(_scalar(raw)).strip() if np.size(raw) else "",  # MATLAB stores "" as 0 x 0
    "float": lambda raw, ctx: float(_scalar(raw)),
    "int": lambda raw, ctx: int(_scalar(raw)),
    "bool": lambda raw, ctx: bool(_scalar(raw)),
}


def _encode(value):
    if isinstance(value, tuple) and all(isinstance(v, str) for v in value):
        return np.array(value, dtype=str)
    return np.asarray(value)


@dataclass(frozen=True)
class LinearSystem:
    """A linear model ẋ = A x + B u of a trimmed aircraft, with its provenance.

    Attributes
    ----------
    A, B : ndarray, shape (n, n), (n, m)
    states, inputs : tuple of str
        State and input (control) names.
    trim : TrimResult or None
        The trim linearized about (not stored in files).
    method : str
        Differentiation of the linearization: "central" or "complex".
    method_difference : float
        Largest relative difference between central differences and complex step, or
        NaN if not computed.
    periodicity : float
        How much the fixed-frame matrices of the linearization vary with azimuth.
    aircraft : str
        Name of the aircraft.
    speed : float
        Trim airspeed [m/s].
    omega : float
        Main-rotor speed Ω [rad/s].
    rotor_modes : tuple of str
        Names of the blade modes behind q1, q2, ... (e.g. "lag1", "flap1").
    rotor_per_rev : ndarray, shape (n_modes,)
        Rotating natural frequencies of those modes [/rev].
    cg_shift : ndarray, shape (3,)
        Whole-aircraft c.g. (airframe and blades) minus the airframe c.g. to which the
        body velocities refer, body axes [m].
    inflow : str
        The inflow model, one of `INFLOW_MODELS` ("dynamic", "uniform",
        "wake_identified", "free_wake", "free_wake_frozen", "unspecified"). The one-string form of earlier versions ("dynamic+free wake")
        is accepted with a DeprecationWarning and split into `inflow` and `free_wake`.
    free_wake : bool
        The model carried the free wake's element inflow (`helidyn.trim_with_wake`).

    Notes
    -----
    Of these fields only A, B, states and inputs may be given by position (a
    subclass's own fields follow them); the rest are keywords.
    """

    A: np.ndarray = stored("matrix")
    B: np.ndarray = stored("matrix")
    states: tuple[str, ...] = stored("names")
    inputs: tuple[str, ...] = stored("names")
    trim: TrimResult | None = field(default=None, repr=False, kw_only=True)
    method: str = stored("str", default="central", kw_only=True)
    method_difference: float = stored("float", default=float("nan"), kw_only=True)
    periodicity: float = stored("float", default=float("nan"), kw_only=True)
    aircraft: str = stored("str", default="", kw_only=True)
    speed: float = stored("float", default=float("nan"), kw_only=True)
    omega: float = stored("float", default=float("nan"), kw_only=True)
    rotor_modes: tuple[str, ...] = stored("names", default=(), kw_only=True)
    rotor_per_rev: np.ndarray = stored("vector", default_factory=lambda: np.zeros(0), repr=False, kw_only=True)
    cg_shift: np.ndarray = stored("vector", default_factory=lambda: np.zeros(3), repr=False, kw_only=True)
    inflow: str = stored("str", default="unspecified", kw_only=True)
    free_wake: bool = stored("bool", default=False, kw_only=True)

    kind = "system"

    def __post_init__(self):
        inflow, free_wake = split_inflow(self.inflow)
        if free_wake:
            warnings.warn(f"inflow={self.inflow!r} is deprecated; use inflow={inflow!r}, free_wake=True",
                          DeprecationWarning, stacklevel=3)
            object.__setattr__(self, "inflow", inflow)
            object.__setattr__(self, "free_wake", True)
        if self.inflow not in INFLOW_MODELS:
            raise ValueError(f"inflow must be one of {', '.join(INFLOW_MODELS)}; got {self.inflow!r}")
        A, B = np.shape(self.A), np.shape(self.B)
        if len(A) != 2 or A[0] != A[1]:
            raise ValueError(f"A must be a square matrix (n, n); got shape {A}")
        if len(B) != 2 or B[0] != A[0]:
            raise ValueError(f"B must have shape ({A[0]}, m), as many rows as A; got {B}")
        if len(self.states) != A[0] or len(self.inputs) != B[1]:
            raise ValueError(f"states and inputs must name the {A[0]} rows of A and the {B[1]} columns of B; got "
                             f"{len(self.states)} and {len(self.inputs)} names")

    @property
    def inflow_description(self) -> str:
        """The inflow in words, e.g. "dynamic inflow with free wake"."""
        if self.inflow == "free_wake":
            return "free-wake inflow (no inflow states, wake re-relaxed)"
        if self.inflow == "free_wake_frozen":
            return "free-wake inflow (no inflow states, wake geometry frozen)"
        if self.inflow == "wake_identified":
            return "finite-state inflow identified from the free wake (Pitt-Peters form)"
        return f"{self.inflow} inflow" + (" with free wake" if self.free_wake else "")

    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of A [1/s], by magnitude (flight-mechanics modes first), then
        imaginary part."""
        lam = np.linalg.eigvals(self.A)
        return lam[np.lexsort((lam.imag, np.round(np.abs(lam), 9)))]

    def to_statespace(self):
        """A python-control StateSpace with named states, inputs and outputs (all states)."""
        import control

        n = self.A.shape[0]
        return control.ss(self.A, self.B, np.eye(n), np.zeros((n, self.B.shape[1])),
                          states=list(self.states), inputs=list(self.inputs), outputs=list(self.states))

    def save(self, path) -> None:
        """Write to .npz (numpy) or .mat (MATLAB), atomically, with the class's kind.

        Parameters
        ----------
        path : str or path-like
            Its suffix picks the format: ``.npz`` or ``.mat`` (either case).

        Raises
        ------
        OutputPathError
            If the suffix is another, `path` is a folder, or its folder does not exist
            or is not writable (checked before anything is written; a `ValueError`).
        """
        from .files import atomic_path, check_output_path

        path = check_output_path(path, suffixes=SUFFIXES, name="path")
        data = {f.name: _encode(getattr(self, f.name)) for f in fields(self) if "stored" in f.metadata}
        data["kind"] = np.array(self.kind)
        with atomic_path(path) as tmp, open(tmp, "wb") as f:  # a file object: no suffix added to the name
            if path.lower().endswith(".mat"):
                import scipy.io

                scipy.io.savemat(f, data)
            else:
                np.savez(f, **data)

    @classmethod
    def load(cls, path) -> "LinearSystem":
        """Read a model written by `save` (.npz or .mat), as the class that wrote it.

        The file is read as data only (never unpickled); array headers are checked
        against the file's size before any data are read.

        Parameters
        ----------
        path : str or path-like

        Returns
        -------
        LinearSystem
            Of the registered class named in the file (a reduced model comes back as a
            `helidyn.ReducedModel`, whichever class `load` is called on); the trim is
            not stored.

        Raises
        ------
        ModelFileError
            If the file is missing, a folder, empty, truncated or corrupt, not a
            helidyn linear model, or has entries of the wrong shape or a non-finite
            A or B (a `ValueError`), naming the file and what is wrong.
        """
        path, d = read_model_file(path)
        try:
            target = _REGISTRY[_file_kind(d)]
            kwargs = target._decode(d)
            return target(**kwargs)
        except (KeyError, ValueError, TypeError, IndexError) as exc:
            raise ModelFileError(path, _one_line(exc)) from None

    @classmethod
    def _decode(cls, d: dict) -> dict:
        """Keyword arguments of `cls` from the entries of a file (absent ones: defaults)."""
        n, m = np.shape(np.atleast_2d(d["B"]))
        ctx = {"n": n, "m": m}
        kwargs = {}
        for f in fields(cls):
            if "stored" not in f.metadata or f.name not in d:
                continue
            try:
                kwargs[f.name] = _DECODERS[f.metadata["stored"]](d[f.name], ctx)
            except (ValueError, TypeError, IndexError) as exc:
                raise ValueError(f"entry {f.name!r} ({np.shape(d[f.name])}) cannot be read as "
                                 f"{f.metadata['stored']}: {_one_line(exc)}") from None
        if "inflow" in kwargs and "free_wake" not in kwargs:  # files of 0.1.0
            kwargs["inflow"], kwargs["free_wake"] = split_inflow(kwargs["inflow"])
        return kwargs


def _one_line(exc: BaseException) -> str:
    """An exception's message on one line."""
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text.strip("'\"") if isinstance(exc, KeyError) else text


def _file_kind(d: dict) -> str:
    """The kind of a stored linear system; files of 0.1.0 store none."""
    if "kind" in d:
        kind = str(_scalar(d["kind"])).strip()
        if kind not in _REGISTRY:
            raise ValueError(f"unknown linear-system kind {kind!r} in entry 'kind' (known: "
                             f"{', '.join(sorted(_REGISTRY))})")
        return kind
    return "reduced" if "C" in d else "linear"


register("system")(LinearSystem)
