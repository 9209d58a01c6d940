"""helidyn: helicopter flight dynamics and flight-control design workbench.

The public API, re-exported names only. See README.md for the pipeline.
"""

from .aircraft import Aircraft, aircraft_from_dict, load_aircraft, shipped_aircraft
from .errors import (AircraftFileError, AnalysisError, AnalysisTypeError, BladeModesError, HelidynError, LoadingError,
                     ModelFileError, OutputPathError, ReportError, SynthesisError)
from .model import Diagnostics, Model, StateLayout
from .physics.blade_modes import FanPlot, blade_modes, fan_plot
from .physics.blade_modes import Modes as BladeModes
from . import mbc, units
from .linear_system import LinearSystem
from .linearize import FloquetCheck, LinearModel, floquet_check, linearize
from .trim import FlightCondition, PowerWarning, TrimError, TrimResult, state_at, trim
from .simulate import Doublet, Multistep, Pulse, SimulationError, SimulationResult, Step, Sweep, simulate
from .analysis.modes import ModalTable, ModeTracks, modes, track_modes
from .analysis.reduction import ReducedModel, reduce
from .analysis.synthesis import Design, design_hinf, design_lqr, simulate_closed_loop
from .analysis.handling import HQResult, handling_qualities, plot_hq_chart
from . import wake
from .wake import WakeConvergenceError, WakeSolution, solve_wake
from .wake.coupling import WakeTrimError, WakeTrimResult, trim_with_wake
from .wake.identification import IdentifiedInflow, identify_inflow
from .physics.inflow import ElementInflow
from .store import ResultStore, StoreError
from .sweep import Grid, PointResult, SweepCondition, SweepError, SweepResult, sweep
from ._deprecation import module_getattr

__version__ = "0.1.0"

#: Old spellings, served with a DeprecationWarning.
__getattr__ = module_getattr(__name__, {"Modes": ("helidyn.BladeModes", BladeModes)})

__all__ = [
    "Aircraft",
    "BladeModes",
    "Design",
    "HQResult",
    "ModalTable",
    "ModeTracks",
    "ReducedModel",
    "design_hinf",
    "design_lqr",
    "handling_qualities",
    "modes",
    "plot_hq_chart",
    "reduce",
    "simulate_closed_loop",
    "track_modes",
    "WakeConvergenceError",
    "WakeSolution",
    "solve_wake",
    "trim_with_wake",
    "WakeTrimError",
    "WakeTrimResult",
    "IdentifiedInflow",
    "identify_inflow",
    "ElementInflow",
    "wake",
    "AircraftFileError",
    "LoadingError",
    "BladeModesError",
    "Diagnostics",
    "Doublet",
    "FanPlot",
    "FlightCondition",
    "FloquetCheck",
    "LinearModel",
    "LinearSystem",
    "HelidynError",
    "SynthesisError",
    "AnalysisError",
    "AnalysisTypeError",
    "ReportError",
    "ModelFileError",
    "OutputPathError",
    "Model",
    "Multistep",
    "Pulse",
    "SimulationError",
    "SimulationResult",
    "StateLayout",
    "Step",
    "Sweep",
    "TrimError",
    "PowerWarning",
    "TrimResult",
    "aircraft_from_dict",
    "blade_modes",
    "fan_plot",
    "floquet_check",
    "linearize",
    "load_aircraft",
    "mbc",
    "shipped_aircraft",
    "simulate",
    "state_at",
    "trim",
    "units",
    "Grid",
    "PointResult",
    "ResultStore",
    "StoreError",
    "SweepCondition",
    "SweepError",
    "SweepResult",
    "sweep",
]
