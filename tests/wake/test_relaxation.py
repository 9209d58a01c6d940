"""Relaxation: limits with no vorticity (free stream, body rates), a single vortex
ring's self-induced descent, and the convergence error."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from helidyn.errors import HelidynError
from helidyn.wake.geometry import make_grid
from helidyn.wake.relaxation import WakeConvergenceError, WakeSystem, relax_wake, rigid_helix

R, OM = 8.0, 27.0


def _system(gamma=0.0, free=(0.0, 0.0, 0.0), rates=(0.0, 0.0, 0.0), dpsi=15.0, turns=2, nb=4):
    g = make_grid(nb, math.radians(dpsi), turns, far_turns=1, extension_turns=1)
    psi = g.psi
    rel = np.stack([R * np.cos(psi), R * np.sin(psi), 0.0 * psi], axis=-1)[:, None, :]
    return WakeSystem(grid=g, omega=OM, radius=R, release=rel, gamma=np.full((g.n_psi, 1), gamma), core_initial=0.05,
                      free_stream=np.array(free, dtype=float), rates=np.array(rates, dtype=float))


def test_no_vorticity_free_stream_is_exact():
    """Γ = 0 in a uniform stream: every node is its release point plus V ζ/Ω (to round-off)."""
    s = _system(free=(20.0, 3.0, -5.0))
    res = relax_wake(s, np.zeros((s.grid.n_psi, 1, s.grid.n_zeta, 3)), relaxation=1.0, tolerance=1e-12, max_iterations=5)
    exact = rigid_helix(s, 0.0)
    assert np.max(np.abs(res.geometry - exact)) < 1e-9 * R


def _rotation_error(q, dpsi):
    s = _system(rates=(0.0, q, 0.0), dpsi=dpsi)
    res = relax_wake(s, rigid_helix(s, 0.0), tolerance=1e-13, max_iterations=60)
    g = s.grid
    t = g.zeta / OM
    src = (np.arange(g.n_psi)[:, None] - np.arange(g.n_zeta)) % g.n_psi
    r0 = s.release[src][:, :, 0]  # (n_ψ, n_ζ, 3)
    c, sn = np.cos(q * t), np.sin(q * t)
    exact = np.stack([r0[..., 0] * c - r0[..., 2] * sn, r0[..., 1], r0[..., 0] * sn + r0[..., 2] * c], axis=-1)
    return float(np.max(np.abs(res.geometry[:, 0] - exact))), res


def test_body_rate_term_rotates_the_wake():
    """Γ = 0, steady pitch rate q: in the hub axes a fluid particle moves as
    dr/dt = −ω × r = (−q z, 0, q x), a rotation by q t about −y (Bagai, Leishman &
    Park 1999). The five-point scheme is second order: halving Δψ cuts the error by
    about 4 (at least 3 asked); at Δψ = 15°, q = 0.3 rad/s the error over the free turn
    is below 3e-3 R over the two turns, far wake included (2.4e-3 R measured)."""
    q = 0.3
    e15, res = _rotation_error(q, 15.0)
    e75, _ = _rotation_error(q, 7.5)
    assert e15 < 3e-3 * R
    assert e75 < e15 / 3.0
    # the sign: nose-up pitch rate lifts the wake behind the hub (x > 0) in the hub axes
    assert res.geometry[10, 0, 10, 2] > 0.0  # node (j = 10, k = 10) left the blade at ψ = 0, x = R


def test_hover_wake_descends_and_contracts():
    """A hovering single-tip-vortex wake of constant strength contracts and descends
    (helical vortex below a thrusting rotor); converges to the RMS tolerance."""
    gamma = 16.0
    s = _system(gamma=gamma)
    res = relax_wake(s, rigid_helix(s, 10.0), tolerance=1e-4, max_iterations=100)
    assert res.rms_history[-1] < 1e-4
    tip = res.geometry[0, 0]
    r = np.hypot(tip[:, 0], tip[:, 1]) / R
    assert r[s.grid.n_psi] < 0.95 and tip[s.grid.n_psi, 2] < 0.0


def test_convergence_error_carries_history():
    s = _system(gamma=16.0)
    with pytest.raises(WakeConvergenceError) as info:
        relax_wake(s, rigid_helix(s, 10.0), tolerance=1e-12, max_iterations=3)
    err = info.value
    assert isinstance(err, HelidynError) and isinstance(err, RuntimeError)
    assert err.rms_history.shape == (3,) and np.all(np.isfinite(err.rms_history))
    again = pickle.loads(pickle.dumps(err))
    np.testing.assert_array_equal(again.rms_history, err.rms_history)


def test_divergence_raises_not_nan():
    """A non-finite geometry raises WakeConvergenceError instead of returning NaN."""
    s = _system(gamma=16.0)
    bad = rigid_helix(s, 10.0)
    bad[3, 0, 5] = np.nan
    with pytest.raises(WakeConvergenceError, match="non-finite"):
        relax_wake(s, bad, max_iterations=3)


def test_far_wake_velocity_per_trailer_or_the_tips():
    """Tip (16 m²/s at R) and root (−16 m²/s at 0.3 R) vortices in hover: the far wake
    convects with the azimuth mean of the fluid velocity at the last free node, each
    trailer's with its own ("trailer") or both with the tip vortex's ("tip"); the free
    nodes are the same either way. The root's own end velocity differs from the tip's
    (the closures are not the same field)."""
    from dataclasses import replace

    s = _system(gamma=16.0)
    psi = s.grid.psi
    root = np.stack([0.3 * R * np.cos(psi), 0.3 * R * np.sin(psi), 0.0 * psi], axis=-1)[:, None, :]
    s = replace(s, release=np.concatenate([s.release, root], axis=1),
                gamma=np.concatenate([s.gamma, -s.gamma], axis=1))
    geometry = rigid_helix(s, 10.0)
    nf = s.grid.n_free
    own = s.node_velocity(geometry)
    tip = replace(s, far_wake_velocity="tip").node_velocity(geometry)
    np.testing.assert_array_equal(own[:, :, :nf], tip[:, :, :nf])
    for t in range(2):
        own_end, tip_end = own[:, t, nf - 1].mean(axis=0), own[:, 0, nf - 1].mean(axis=0)
        np.testing.assert_allclose(own[:, t, nf:], np.broadcast_to(own_end, own[:, t, nf:].shape))
        np.testing.assert_allclose(tip[:, t, nf:], np.broadcast_to(tip_end, tip[:, t, nf:].shape))
    assert np.max(np.abs(own[:, 1, nf - 1].mean(axis=0) - own[:, 0, nf - 1].mean(axis=0))) > 0.1  # [m/s]


def test_root_vortex_core_of_its_own():
    """With `root_core_initial` the root vortex's segments grow from their own r_c0 by
    the same Ramasamy–Leishman law (r_c² = r_c0² + 4αδνζ/Ω) and the tip vortex's keep
    theirs; the blade elements see both through at least the interaction core. Without
    it both start from `core_initial`."""
    from dataclasses import replace

    from helidyn.wake.geometry import core_radius

    s = _system(gamma=16.0)
    psi = s.grid.psi
    root = np.stack([0.3 * R * np.cos(psi), 0.3 * R * np.sin(psi), 0.0 * psi], axis=-1)[:, None, :]
    s = replace(s, release=np.concatenate([s.release, root], axis=1), gamma=np.concatenate([s.gamma, -s.gamma], axis=1))
    geometry = rigid_helix(s, 10.0)
    n_seg = s.extended(geometry).shape[2] - 1
    age = (np.arange(n_seg) + 0.5) * s.grid.dpsi
    for root_core, element_core in ((None, None), (0.25, None), (0.25, 0.4), (0.25, 0.1)):
        t = replace(s, root_core_initial=root_core, element_core=element_core)
        for for_elements in (False, True):
            core = t.segments(geometry, for_elements=for_elements)[3].reshape(s.grid.n_psi, 4, 2, n_seg)
            starts = [0.05, 0.05 if root_core is None else root_core]
            if for_elements and element_core is not None:
                starts = [max(c, element_core) for c in starts]
            for trailer, rc0 in enumerate(starts):
                np.testing.assert_allclose(core[:, :, trailer], np.broadcast_to(core_radius(age, 16.0, OM, rc0),
                                                                                core[:, :, trailer].shape), rtol=1e-12)
