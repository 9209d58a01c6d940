"""The branch of periodic free wakes between two advance ratios: where it folds.

Trims the aircraft in level flight at two advance ratios (Pitt–Peters), solves the
free wake with the physical core at the first (`helidyn.wake.physical_core_wake_options`)
and follows it towards the second by pseudo-arclength continuation
(`helidyn.wake.continue_wake`): the blade kinematics are the blend (1 − s) κ_A + s κ_B
of the two trims' (s = 0 and 1 are trims; between them the states are blended, not
re-trimmed). Prints each accepted step and draws the branch: s and the mean wake
inflow λ_nw along its arclength, and λ_nw against s, where a fold is a turning point
(s turning back). A continuation that stops draws what it reached.

    python studies/wake_branch.py [--aircraft uh60a] [--mu-from 0.2] [--mu-to 0.186]
        [--grid 15:2:2] [--root-core CHORDS] [--far-wake trailer|tip]
        [--max-steps N] [--smoke] [--out DIR]

``--root-core 0.1`` puts the root vortex on the tip vortex's core, where the branch
from μ = 0.2 towards 80 kt folds at μ = 0.1896 (`helidyn.wake.continuation`).
``--smoke``: the UH-60A from μ = 0.25 to 0.27 on a 30° grid with a one-chord core.
Writes wake_branch.pdf (one page) to DIR.
"""

from __future__ import annotations

import argparse
import math
import sys
import textwrap
from pathlib import Path

from helidyn import FlightCondition, Model, load_aircraft, trim
from helidyn.report.layout import A4
from helidyn.report.pdf import write_pdf
from helidyn.wake import (WakeConvergenceError, continue_wake, forward_flight_wake_options,
                          physical_core_wake_options, solve_wake)


def wake_options(model, args) -> dict:
    """`solve_wake`'s settings: the physical core's, or the smoke run's coarse ones."""
    if args.smoke:
        return forward_flight_wake_options(model, core=1.0) | {
            "dpsi": math.radians(30.0), "turns": 3, "far_turns": 1, "newton": True, "newton_start": 1.0}
    dpsi, free, far = args.grid
    return physical_core_wake_options(model, dpsi_deg=dpsi, free_turns=free, far_turns=far,
                                      far_wake_velocity=args.far_wake, root_core=args.root_core)


def follow(model, args):
    """(start wake, accepted steps, end wake or None, failure text)."""
    speed = model.omega * model.rotor.radius
    trims = [trim(model, FlightCondition(speed=mu * speed)) for mu in (args.mu_from, args.mu_to)]
    start = solve_wake(model, trims[0], progress=False, **wake_options(model, args))
    print(f"start: mu {args.mu_from:g} solved in {start.elapsed:.0f} s, lambda_nw {start.near_wake_inflow:.5f}")
    steps = []

    def record(step):
        steps.append(step)
        print(f"  s {step.s:.5f}  ds/dh {step.direction:+.3f}  Newton {step.newton_steps}  |F| {step.residual:.1e}  "
              f"lambda_nw {step.near_wake_inflow:.5f}  {step.elapsed:.0f} s", flush=True)

    try:
        end = continue_wake(model, start, trims[0], trims[1], max_steps=args.max_steps, progress=False,
                            on_step=record)
    except WakeConvergenceError as err:
        return start, steps, None, str(err)
    return start, steps, end, ""


def figure(args, start, steps, end, failure: str):
    """The branch: s and λ_nw along the arclength, and λ_nw against s."""
    import matplotlib.pyplot as plt
    import numpy as np

    h = np.concatenate([[0.0], np.cumsum([st.step for st in steps])])
    s = np.array([0.0] + [st.s for st in steps])
    lam = np.array([start.near_wake_inflow] + [st.near_wake_inflow for st in steps])
    fig, axes = plt.subplots(3, 1, figsize=A4, layout="constrained")
    outcome = (f"reached mu {args.mu_to:g}: lambda0 {end.inflow_harmonics[0]:.4f}, C_T {end.thrust_coefficient:.5f}"
               if end is not None else "stopped: " + failure[-240:])
    summary = textwrap.fill(f"{len(steps)} steps, largest s {max(s):.5f}; {outcome}", 110)
    fig.suptitle(f"{start.aircraft}: the periodic wake from mu {args.mu_from:g} (s = 0) towards {args.mu_to:g} "
                 f"(s = 1)\n{summary}", fontsize=10)
    axes[0].plot(h, s, ".-")
    axes[0].set(xlabel="arclength h / W (weighted unknowns)", ylabel="s")
    axes[1].plot(h, lam, ".-")
    axes[1].set(xlabel="arclength h / W", ylabel="lambda_nw")
    axes[2].plot(s, lam, ".-", label="branch")
    turns = [b for a, b in zip(steps, steps[1:]) if a.direction > 0.0 >= b.direction]
    if turns:
        axes[2].plot([t.s for t in turns], [t.near_wake_inflow for t in turns], "rv", label="turned back (fold)")
    if end is not None:
        axes[2].plot([1.0], [end.near_wake_inflow], "k*", markersize=10, label=f"end: mu {args.mu_to:g}")
    axes[2].set(xlabel="s (kinematics blended between the two trims)", ylabel="lambda_nw")
    axes[2].legend(loc="best")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    return fig


def _grid(text: str):
    try:
        dpsi, free, far = text.split(":")
        return float(dpsi), int(free), int(far)
    except ValueError:
        raise ValueError(f"--grid must be dpsi:free:far, e.g. 15:2:2; got {text!r}") from None


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--aircraft", default="uh60a", help="built-in aircraft (default uh60a)")
    parser.add_argument("--mu-from", type=float, default=0.2, help="advance ratio of the start (default 0.2)")
    parser.add_argument("--mu-to", type=float, default=0.186, help="advance ratio of the target (default 0.186)")
    parser.add_argument("--grid", default="15:2:2", help="dpsi:free:far (default 15:2:2)")
    parser.add_argument("--root-core", type=float, default=0.5, metavar="CHORDS",
                        help="initial core of the root vortex [chords] (default 0.5)")
    parser.add_argument("--far-wake", choices=("trailer", "tip"), default="trailer")
    parser.add_argument("--max-steps", type=int, default=300, help="arclength steps allowed (default 300)")
    parser.add_argument("--smoke", action="store_true", help="UH-60A, mu 0.25 to 0.27, 30 deg grid, one-chord core")
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "reports")
    args = parser.parse_args(argv)
    if args.smoke:
        args.aircraft, args.mu_from, args.mu_to = "uh60a", 0.25, 0.27
    try:
        args.grid = _grid(args.grid)
        for name in ("mu_from", "mu_to", "root_core"):
            if not getattr(args, name) > 0.0:
                raise ValueError(f"--{name.replace('_', '-')} must be positive; got {getattr(args, name):g}")
        if args.mu_from == args.mu_to:
            raise ValueError("--mu-from and --mu-to must differ")
        if args.max_steps < 1:
            raise ValueError(f"--max-steps must be at least 1; got {args.max_steps}")
        model = Model(load_aircraft(args.aircraft))
    except (ValueError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    if not args.out.is_dir():
        print(f"error: --out {args.out} is not a directory", file=sys.stderr)
        return 2
    try:
        start, steps, end, failure = follow(model, args)
    except WakeConvergenceError as err:
        print(f"error: the start's wake did not converge: {err}", file=sys.stderr)
        return 1
    print(f"reached mu {args.mu_to:g}" if end is not None else f"stopped: {failure}")
    path = args.out / "wake_branch.pdf"
    write_pdf(path, [figure(args, start, steps, end, failure)])
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
