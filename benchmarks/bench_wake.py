"""Free-wake speed: Biot–Savart throughput and the time to a converged UH-60A hover wake
(prints its figures).

- Biot–Savart segment–point interactions per second (float64) of the compiled
  kernels (``fast``: fastmath, ``exact``: strict IEEE) and of the numpy twin, on a
  four-bladed helical wake;
- the bound set by the square-root and divide units alone: a vectorised numba loop
  doing only the roots and divisions of one interaction, for the issue's count
  (3 roots, 2 divides) and for this kernel's (2 roots, 1 divide);
- the UH-60A hover wake, Δψ = 10°, 4 turns, with the circulation loop (after a
  first call that compiles the kernels);
- the UH-60A wake at μ = 0.3 with the physical core (`physical_core_wake_options`,
  10° grid, 2 free + 2 far turns), started from the wake marched in time until it
  settles (the default) and from the helix, and the march alone per revolution.

    python benchmarks/bench_wake.py [--quick]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from numba import njit, prange

from helidyn import FlightCondition, Model, load_aircraft, trim
from helidyn.wake import (PeriodicWake, biot_savart, biot_savart_numpy, march_wake, physical_core_wake_options,
                          solve_wake)
from helidyn.wake.circulation import blade_kinematics
from timing import best_of


@njit(parallel=True, fastmath=True, cache=True)
def _roots_divides_3_2(px, sx, out, block):
    """Only the 3 roots and 2 divides of an interaction, in the kernel's loop nest
    (points of a block in L1, segments streamed): the arithmetic-unit bound."""
    nblk = px.size // block
    for b in prange(nblk):
        acc = np.zeros(block)
        for s in range(sx.size):
            a = sx[s]
            for i in range(block):
                x = px[b * block + i] + a
                acc[i] += math.sqrt(x) + math.sqrt(x + 1.0) + math.sqrt(x + 2.0) + 1.0 / x + 1.0 / (x + 3.0)
        for i in range(block):
            out[b * block + i] = acc[i]


@njit(parallel=True, fastmath=True, cache=True)
def _roots_divides_2_1(px, sx, out, block):
    """The same with this kernel's count, 2 roots and 1 divide."""
    nblk = px.size // block
    for b in prange(nblk):
        acc = np.zeros(block)
        for s in range(sx.size):
            a = sx[s]
            for i in range(block):
                x = px[b * block + i] + a
                acc[i] += math.sqrt(x) + math.sqrt((x + 1.0) / (x + 2.0))
        for i in range(block):
            out[b * block + i] = acc[i]


def _wake(n_points, n_segments, rng):
    t = np.linspace(0.0, 8 * np.pi, n_segments + 1)
    r = 8.0 * (0.78 + 0.22 * np.exp(-0.3 * t))
    p = np.stack([r * np.cos(-t), r * np.sin(-t), -0.25 * t], axis=-1)
    pts = rng.normal(scale=6.0, size=(n_points, 3))
    return pts, p[:-1], p[1:], 20.0 + rng.random(n_segments), 0.03 + 0.02 * rng.random(n_segments)


def kernel_throughput(repeat: int = 5) -> dict:
    rng = np.random.default_rng(0)
    pts, a, b, g, rc = _wake(20_000, 2_000, rng)
    n = pts.shape[0] * a.shape[0]
    out = {}
    for kernel in ("fast", "exact"):
        biot_savart(pts[:10], a, b, g, rc, kernel=kernel)
        out[kernel] = n / best_of(lambda: biot_savart(pts, a, b, g, rc, kernel=kernel), repeat)[0]
    m = 1_000
    out["numpy"] = m * a.shape[0] / best_of(lambda: biot_savart_numpy(pts[:m], a, b, g, rc), 2)[0]
    x = rng.random(pts.shape[0]) + 1.0
    y = rng.random(a.shape[0]) + 1.0
    z = np.empty_like(x)
    for name, f in (("bound_3_roots_2_divides", _roots_divides_3_2), ("bound_2_roots_1_divide", _roots_divides_2_1)):
        f(x[:128], y[:10], z[:128], 128)
        out[name] = x.size * y.size / best_of(lambda: f(x, y, z, 128), repeat)[0]
    return out


def hover_wake(dpsi_deg: float = 10.0, turns: int = 4):
    model = Model(load_aircraft("uh60a"))
    tr = trim(model, FlightCondition(speed=0.0))
    t0 = time.perf_counter()
    sol = solve_wake(model, tr, dpsi=math.radians(dpsi_deg), turns=turns, progress=False)
    return sol, time.perf_counter() - t0


def forward_wake(dpsi_deg: float, mu: float = 0.3):
    """Seconds of the physical-core wake at `mu` marched first and from the helix, and
    of one revolution of the march on the converged wake's system."""
    model = Model(load_aircraft("uh60a"))
    tr = trim(model, FlightCondition(speed=mu * model.omega * model.rotor.radius))
    times = {}
    for march in (30, 0):
        options = physical_core_wake_options(model, dpsi_deg=dpsi_deg, march_revolutions=march)
        t0 = time.perf_counter()
        sol = solve_wake(model, tr, progress=False, **options)
        times[march] = time.perf_counter() - t0
    wake = PeriodicWake.of_solution(model, sol, blade_kinematics(model, tr, sol.psi))
    system, _ = wake.problem.system(wake.circulation, wake.near_wake_inflow, previous_peak=wake.peak)
    per_revolution = best_of(lambda: march_wake(system, wake.geometry, revolutions=2), 2)[0] / 2.0
    return times, per_revolution


def main(argv=None) -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true", help="kernel throughput and a 15°, 3-turn wake only")
    args = parser.parse_args(argv)
    tp = kernel_throughput()
    bound = tp["bound_3_roots_2_divides"]
    print("Biot-Savart, float64, segment-point interactions per second:")
    own = tp["bound_2_roots_1_divide"]
    for k in ("fast", "exact", "numpy"):
        print(f"  {k:6s} {tp[k] / 1e6:8.1f} M/s   ({tp[k] / own:6.1%} of the 2-root/1-divide bound, "
              f"{tp[k] / bound:6.1%} of the 3-root/2-divide one)")
    print(f"  bound, 3 roots + 2 divides per interaction: {bound / 1e6:8.1f} M/s")
    print(f"  bound, 2 roots + 1 divide (this kernel):    {tp['bound_2_roots_1_divide'] / 1e6:8.1f} M/s")
    dpsi, turns = (15.0, 3) if args.quick else (10.0, 4)
    hover_wake(15.0, 3)  # compile and warm the caches
    sol, dt = hover_wake(dpsi, turns)
    print(f"UH-60A hover wake, {dpsi:g} deg, {turns} turns: {dt:.1f} s "
          f"({sol.wake_iterations} wake iterations, {sol.circulation_history.size} circulation passes, "
          f"C_T {sol.thrust_coefficient:.5f}, kappa {sol.induced_power_factor:.3f})")
    dpsi = 15.0 if args.quick else 10.0
    times, per_revolution = forward_wake(dpsi)
    print(f"UH-60A wake at mu 0.3, physical core, {dpsi:g} deg, 2+2 turns: {times[30]:.1f} s from the marched wake, "
          f"{times[0]:.1f} s from the helix; the march {per_revolution:.2f} s per revolution")


if __name__ == "__main__":
    main()
