"""The coupled rotor–fuselage right-hand side ẏ = f(y, u, ψ) as one compiled kernel.

State and controls as in `helidyn.model` (Theodore 2000, eqs. 3.53–3.61 and 3.67).
The airframe (mass less the blades) obeys Newton–Euler with gravity, the main-rotor hub
loads, tail rotor, fuselage and empennage, with the main rotor's interference on them:
helidyn's wake-cylinder downwash on the empennage (`empennage.rotor_downwash_kernel`),
or, piece by piece, GenHel's wash on the fuselage, stabilator, fin and tail rotor
(`interference.genhel_interference_kernel`, the flags of the model's interference
data). The blade inertial
loads depend linearly on the unknown accelerations (a_cg, ω̇, q̈), so each evaluation
solves

    [[m I, −[S]×, Pᵀ], [[S]×, I_af + J, Hᵀ], [P, H, I]] [a; ω̇; q̈] = [F; M − ω × I_af ω; Q]

with m = m_af + N_b m_b and S, J, P, H, Q from `rotor.rotor_kernel` (the blades' first
mass moment, inertia, mass couplings and modal forcing at zero acceleration); the
q̈ block is the identity (mass-normalised modes), so the 6 × 6 Schur complement
(M₆ − C Cᵀ) x₆ = b₆ − C Q, q̈ = Q − Cᵀ x₆ with C = [Pᵀ; Hᵀ] is solved instead of the
full system. Then V̇ = a − ω × V and the Euler-angle rates. Isolated rotor: the hub is
held at a fixed velocity (no body states, no airframe), q̈ = Q − ω² q.

`rhs_batch` evaluates a batch on threads (the kernel releases the GIL); with a diagnostics buffer the same kernel
also writes what it computed on the way (`diagnostic_layout`): the loads by component,
the rotor's coefficients and the blade-element angles, Mach numbers and coefficients.
"""

from __future__ import annotations

import concurrent.futures
import math
import os

import numpy as np

from .empennage import rotor_downwash_kernel, surface_kernel
from .fuselage import fuselage_kernel
from .interference import genhel_interference_kernel
from .inflow import curvature_kernel, pitt_peters_rate_kernel, uniform_inflow_rate_kernel, wake_curvature_L_kernel
from .jit import kernel
from .rigid_body import euler_rates_kernel, gravity_kernel
from .rotor import rotor_kernel, tip_path_plane_rates
from .tail_rotor import tail_rotor_kernel

__all__ = ["BODY_STATES", "diagnostic_layout", "rhs_state", "rhs_batch"]

#: Number of body states (u, v, w, p, q, r, φ, θ, ψ, λ_t).
BODY_STATES = 10

# diagnostics fields, in buffer order (offsets from `diagnostic_layout`)
D_ACC, D_RF, D_RM, D_MODAL, D_P, D_H, D_S, D_J, D_COEF, D_FLOW, D_ELEM, D_AERO, D_TORQUE, D_TAIL, D_FORCES, \
    D_MOMENTS = range(16)


def diagnostic_layout(n_blades: int, n_modes: int, n_aero: int, n_surfaces: int) -> tuple[dict, np.ndarray]:
    """Fields of the diagnostics buffer of one state: ({name: (offset, shape)}, offsets).

    Names: ``accelerations`` (6), ``rotor.force``/``rotor.moment`` (3, body, zero
    unknown acceleration), ``rotor.modal`` (Nb, n_m), ``rotor.P``/``rotor.H``
    (Nb, n_m, 3, body), ``rotor.S`` (3), ``rotor.J`` (3, 3), ``rotor.thrust_coefficients``
    (C_T, C_L, C_M), ``rotor.flow`` (μ, λ_f, μ_c, μ_s), ``rotor.elements`` (α, M, C_l,
    C_d of each blade element: 4, Nb, n_a), ``rotor.aero`` (force and moment about the
    hub, shaft axes: 6), ``rotor.torque`` (1), ``tail_rotor`` (force 3, moment 3,
    thrust, C_T, torque, dλ_t/dt), ``forces``/``moments`` (main rotor, gravity, tail
    rotor, fuselage, each surface: (4 + n_s, 3)).
    """
    fields = [("accelerations", (6,)), ("rotor.force", (3,)), ("rotor.moment", (3,)),
              ("rotor.modal", (n_blades, n_modes)), ("rotor.P", (n_blades, n_modes, 3)),
              ("rotor.H", (n_blades, n_modes, 3)), ("rotor.S", (3,)), ("rotor.J", (3, 3)),
              ("rotor.thrust_coefficients", (3,)), ("rotor.flow", (4,)), ("rotor.elements", (4, n_blades, n_aero)),
              ("rotor.aero", (6,)), ("rotor.torque", (1,)), ("tail_rotor", (10,)), ("forces", (4 + n_surfaces, 3)),
              ("moments", (4 + n_surfaces, 3))]
    assert len(fields) == D_MOMENTS + 1  # one field per D_* index
    layout, offsets, at = {}, [], 0
    for name, shape in fields:
        layout[name] = (at, shape)
        offsets.append(at)
        at += int(np.prod(shape))
    offsets.append(at)
    return layout, np.array(offsets, dtype=np.int64)


@kernel
def _mv(T, x0, x1, x2):
    """T x for a 3 × 3 T."""
    return (T[0, 0] * x0 + T[0, 1] * x1 + T[0, 2] * x2, T[1, 0] * x0 + T[1, 1] * x1 + T[1, 2] * x2,
            T[2, 0] * x0 + T[2, 1] * x1 + T[2, 2] * x2)


@kernel
def _mtv(T, x0, x1, x2):
    """Tᵀ x for a 3 × 3 T."""
    return (T[0, 0] * x0 + T[1, 0] * x1 + T[2, 0] * x2, T[0, 1] * x0 + T[1, 1] * x1 + T[2, 1] * x2,
            T[0, 2] * x0 + T[1, 2] * x1 + T[2, 2] * x2)


@kernel
def _cross(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@kernel
def _shaft_frame(rot, vel, rates, g):
    """Shaft-axes (mirrored) body rate, hub velocity, hub acceleration ω×(ω×r_H),
    gravity and hub position, from body-axes 3-tuples (`rotor` module docstring)."""
    mp, ma, T, hub = rot[4], rot[5], rot[6], rot[7]
    vs = _mv(T, vel[0] * mp[0], vel[1] * mp[1], vel[2] * mp[2])
    ws = _mv(T, rates[0] * ma[0], rates[1] * ma[1], rates[2] * ma[2])
    gs = _mv(T, g[0] * mp[0], g[1] * mp[1], g[2] * mp[2])
    hs = _mv(T, hub[0], hub[1], hub[2])
    wxh = _cross(ws[0], ws[1], ws[2], hs[0], hs[1], hs[2])
    vh = (vs[0] + wxh[0], vs[1] + wxh[1], vs[2] + wxh[2])
    ah = _cross(ws[0], ws[1], ws[2], wxh[0], wxh[1], wxh[2])
    return ws, vh, ah, gs, (hs[0] + 0.0 * vh[0], hs[1] + 0.0 * vh[0], hs[2] + 0.0 * vh[0])


@kernel
def _to_body(T, m, v0, v1, v2):
    """Shaft-axes 3-vector to true body axes, T the body-to-shaft rows, m the polar or
    axial mirror (`rotor.Mirror`)."""
    x = _mtv(T, v0, v1, v2)
    return x[0] * m[0], x[1] * m[1], x[2] * m[2]


@kernel
def _inflow_rates(body, rot, nu, coef, mu_c, mu_s, lam_free, tpp, ydot, at):
    """dν/dt of Pitt–Peters (with the wake curvature K_R and the constant correction
    ΔL of an inflow identified from the free wake, body[9], added to L) or of uniform
    inflow into ydot[at:]."""
    Om = rot[2]
    if body[1] == 1:
        kc = ks = 0.0 * nu[0]
        if body[8] != 0.0:
            kc, ks = curvature_kernel(tpp[0], tpp[1], lam_free + nu[0])
        dL = wake_curvature_L_kernel(body[8], kc, ks) + body[9]  # zero for Pitt–Peters' own L
        d0, d1, d2 = pitt_peters_rate_kernel(nu[0], nu[1], nu[2], coef[0], coef[1], coef[2], mu_c, mu_s, lam_free,
                                             Om, dL)
        ydot[at], ydot[at + 1], ydot[at + 2] = d0, d1, d2
    else:
        ydot[at] = uniform_inflow_rate_kernel(nu[0], coef[0], np.sqrt(mu_c * mu_c + mu_s * mu_s), lam_free, Om)


@kernel
def _airframe_loads(data, y, u, vel, rates, nu, lam, mu_c, mu_s, q, psi, F, M, ydot, diag, off):
    """Add the tail rotor, fuselage and empennage loads (body axes, about the airframe
    c.g.) to F, M (3,); write dλ_t/dt and, where wanted, the diagnostics.

    The interference: flags (fuselage, stabilator, fin, tail rotor) of data[6]; a set
    flag gives that component GenHel's wash (`interference` module), a horizontal
    surface (|n_z| > cos 45°) the stabilator's and a vertical one the fin's, in place
    of the wake-cylinder downwash; q (N_b, n_m) and ψ give GenHel's β1c."""
    body, rot, tail, fus, surf, intf = data[0], data[1], data[3], data[4], data[5], data[6]
    rho = body[6]
    write = diag.size > 0
    flags = intf[0]
    z = 0.0 * vel[0]
    gw = (z, z, z, z, z, z, z, z, z, z, z, z)
    if flags[0] + flags[1] + flags[2] + flags[3] > 0:
        gw = genhel_interference_kernel(intf, vel[0], vel[1], vel[2], nu[0], rot[2] * rot[3], q, psi)
    zero = 0.0 * vel[0]
    tw = (gw[9], gw[10], gw[11]) if flags[3] == 1 else (zero, zero, zero)
    thrust, ct_t, torque_t, lam_t_dot = tail_rotor_kernel(tail, vel[0], vel[1], vel[2], rates[0], rates[1], rates[2],
                                                          tw[0], tw[1], tw[2], u[3], y[9], rho)
    ydot[9] = lam_t_dot
    axis, arm = tail[0], tail[1]
    ft = (thrust * axis[0], thrust * axis[1], thrust * axis[2])
    mt = _cross(arm[0], arm[1], arm[2], ft[0], ft[1], ft[2])
    fw = (gw[0], gw[1], gw[2]) if flags[0] == 1 else (zero, zero, zero)
    ff = fuselage_kernel(fus, vel[0], vel[1], vel[2], rates[0], rates[1], rates[2], fw[0], fw[1], fw[2], rho)
    for i in range(3):
        F[i] += ft[i] + ff[i]
        M[i] += mt[i] + ff[3 + i]
    if write:
        t = off[D_TAIL]
        for i in range(3):
            diag[t + i], diag[t + 3 + i] = ft[i], mt[i]
            diag[off[D_FORCES] + 6 + i], diag[off[D_MOMENTS] + 6 + i] = ft[i], mt[i]
            diag[off[D_FORCES] + 9 + i], diag[off[D_MOMENTS] + 9 + i] = ff[i], ff[3 + i]
        diag[t + 6], diag[t + 7], diag[t + 8], diag[t + 9] = thrust, ct_t, torque_t, lam_t_dot
    for k in range(surf[0]):
        horizontal = abs(surf[2][k][2]) > 0.7071067811865476
        if horizontal and flags[1] == 1:
            dw = (gw[3], gw[4], gw[5])
        elif not horizontal and flags[2] == 1:
            dw = (gw[6], gw[7], gw[8])
        else:
            dw = rotor_downwash_kernel(surf, k, rot[6], rot[7], rot[4], mu_c, mu_s, lam, nu[0], rot[2] * rot[3], rot[3])
        fs = surface_kernel(surf, k, vel[0], vel[1], vel[2], rates[0], rates[1], rates[2], dw[0], dw[1], dw[2], u[0],
                            rho)
        for i in range(3):
            F[i] += fs[i]
            M[i] += fs[3 + i]
            if write:
                diag[off[D_FORCES] + 12 + 3 * k + i] = fs[i]
                diag[off[D_MOMENTS] + 12 + 3 * k + i] = fs[3 + i]


@kernel
def _solve_spd(A, b):
    """x of A x = b for a small symmetric positive-definite A (Gaussian elimination
    without pivoting; A and b are overwritten)."""
    n = b.size
    for k in range(n):
        for i in range(k + 1, n):
            f = A[i, k] / A[k, k]
            for j in range(k, n):
                A[i, j] -= f * A[k, j]
            b[i] -= f * b[k]
    for i in range(n - 1, -1, -1):
        acc = b[i]
        for j in range(i + 1, n):
            acc -= A[i, j] * b[j]
        b[i] = acc / A[i, i]
    return b


@kernel
def _accelerations(body, rot, S, J, P, H, Q, F, M, rates):
    """(a_cg, ω̇) (6,) and q̈ (Nb, n_m) of the coupled system (module docstring);
    S (3,), J (3, 3), P, H (Nb, n_m, 3) in body axes, Q (Nb, n_m), F, M (3,)."""
    nb, nm, m_blade = rot[0], rot[1], rot[35]
    m_af, inertia = body[2], body[3]
    A = np.zeros((6, 6), Q.dtype)
    x = np.zeros(6, Q.dtype)
    for i in range(3):
        A[i, i] = m_af + nb * m_blade
        for j in range(3):
            A[3 + i, 3 + j] = inertia[i, j] + J[i, j]
    A[0, 4], A[0, 5], A[1, 3], A[1, 5], A[2, 3], A[2, 4] = S[2], -S[1], -S[2], S[0], S[1], -S[0]  # −[S]×
    for i in range(3):
        for j in range(3):
            A[3 + i, j] = A[j, 3 + i]  # [S]× = (−[S]×)ᵀ
    hw = (inertia[0, 0] * rates[0] + inertia[0, 1] * rates[1] + inertia[0, 2] * rates[2],
          inertia[1, 0] * rates[0] + inertia[1, 1] * rates[1] + inertia[1, 2] * rates[2],
          inertia[2, 0] * rates[0] + inertia[2, 1] * rates[1] + inertia[2, 2] * rates[2])
    gyro = _cross(rates[0], rates[1], rates[2], hw[0], hw[1], hw[2])
    for i in range(3):
        x[i] = F[i]
        x[3 + i] = M[i] - gyro[i]
    # Schur complement of the identity q̈ block: C = [P; H] column per (blade, mode)
    for b in range(nb):
        for k in range(nm):
            for i in range(3):
                x[i] -= P[b, k, i] * Q[b, k]
                x[3 + i] -= H[b, k, i] * Q[b, k]
                for j in range(3):
                    A[i, j] -= P[b, k, i] * P[b, k, j]
                    A[i, 3 + j] -= P[b, k, i] * H[b, k, j]
                    A[3 + i, j] -= H[b, k, i] * P[b, k, j]
                    A[3 + i, 3 + j] -= H[b, k, i] * H[b, k, j]
    x = _solve_spd(A, x)
    qdd = Q.copy()
    for b in range(nb):
        for k in range(nm):
            for i in range(3):
                qdd[b, k] -= P[b, k, i] * x[i] + H[b, k, i] * x[3 + i]
    return x, qdd


@kernel
def _rotor_rates(y, base, nb, nm, qdd, ydot):
    """(q̇, q̈) into ydot in the layout's per-mode order."""
    for k in range(nm):
        for b in range(nb):
            ydot[base + 2 * nb * k + b] = y[base + 2 * nb * k + nb + b]
            ydot[base + 2 * nb * k + nb + b] = qdd[b, k]


@kernel
def _write_rotor_diagnostics(diag, off, rot, Fr, Mr, modal, P, H, S, J, coef, flow, tot):
    """The main rotor's part of the diagnostics (body axes, zero unknown acceleration)."""
    nb, nm = rot[0], rot[1]
    for i in range(3):
        diag[off[D_RF] + i], diag[off[D_RM] + i], diag[off[D_S] + i] = Fr[i], Mr[i], S[i]
        diag[off[D_COEF] + i] = coef[i]
        diag[off[D_AERO] + i], diag[off[D_AERO] + 3 + i] = tot[6 + i], tot[9 + i]
        for j in range(3):
            diag[off[D_J] + 3 * i + j] = J[i, j]
    for i in range(4):
        diag[off[D_FLOW] + i] = flow[i]
    diag[off[D_TORQUE]] = -tot[11]
    for b in range(nb):
        for k in range(nm):
            diag[off[D_MODAL] + b * nm + k] = modal[b, k]
            for i in range(3):
                diag[off[D_P] + 3 * (b * nm + k) + i] = P[b, k, i]
                diag[off[D_H] + 3 * (b * nm + k) + i] = H[b, k, i]


@kernel
def _rotor_in_body_axes(rot, P_s, H_s, J_s, tot):
    """Body-axes P, H (Nb, n_m, 3), S (3,), J (3, 3), force and moment (3,) of the rotor."""
    nb, nm, mp, ma, T = rot[0], rot[1], rot[4], rot[5], rot[6]
    P = np.empty_like(P_s)
    H = np.empty_like(H_s)
    for b in range(nb):
        for k in range(nm):
            P[b, k, 0], P[b, k, 1], P[b, k, 2] = _to_body(T, mp, P_s[b, k, 0], P_s[b, k, 1], P_s[b, k, 2])
            H[b, k, 0], H[b, k, 1], H[b, k, 2] = _to_body(T, ma, H_s[b, k, 0], H_s[b, k, 1], H_s[b, k, 2])
    S = np.empty(3, P_s.dtype)
    S[0], S[1], S[2] = _to_body(T, mp, tot[12], tot[13], tot[14])
    J = np.empty((3, 3), P_s.dtype)
    for i in range(3):
        for j in range(3):
            acc = 0.0 * J_s[0, 0]
            for a in range(3):
                for c in range(3):
                    acc += T[a, i] * J_s[a, c] * T[c, j]
            J[i, j] = acc * mp[i] * mp[j]
    Fr = _to_body(T, mp, tot[0], tot[1], tot[2])
    Mr = _to_body(T, ma, tot[3], tot[4], tot[5])
    return P, H, S, J, Fr, Mr


@kernel
def rhs_state(y, u, psi, data, nu_in, ei_extra, ydot, diag, off):
    """ẏ of one state into `ydot` (and the diagnostics into `diag` when it is not empty).

    Parameters
    ----------
    y : ndarray, shape (n_states,)
    u : ndarray, shape (7,)
    psi : scalar
        Azimuth of blade 1 [rad].
    data : tuple
        (body, rotor, airfoils, tail rotor, fuselage, surfaces, interference) of
        `helidyn.model.Model`.
    nu_in : ndarray, shape (3,) or (0,)
        Inflow (λ0, λs, λc) to use instead of the inflow states (and of the rotor's
        prescribed element inflow), or empty.
    ei_extra : ndarray, shape (Nb, n_a) or (0, 0)
        Element inflow added to the rotor's own, or empty.
    ydot : ndarray, shape (n_states,)
    diag : ndarray, shape (n_diag,) or (0,)
    off : ndarray of int64
        Offsets of the diagnostics fields (`diagnostic_layout`).
    """
    body, rot, af, tail, fus, surf = data[0], data[1], data[2], data[3], data[4], data[5]
    isolated, dynamic, grav = body[0], body[1], body[4]
    nb, nm, Om, R = rot[0], rot[1], rot[2], rot[3]
    nbody = 0 if isolated == 1 else BODY_STATES
    n_inflow = 3 if dynamic == 1 else 1
    base = nbody + n_inflow
    zero = 0.0 * y[0]
    write = diag.size > 0
    if isolated == 1:
        hv = body[5]
        vel, rates, phi, theta = (hv[0] + zero, hv[1] + zero, hv[2] + zero), (zero, zero, zero), zero, zero
    else:
        vel, rates, phi, theta = (y[0], y[1], y[2]), (y[3], y[4], y[5]), y[6], y[7]
    g = gravity_kernel(phi, theta, grav)
    nu = np.zeros(3, y.dtype)
    override = nu_in.size == 3
    for i in range(3 if override else n_inflow):
        nu[i] = nu_in[i] if override else y[nbody + i]
    q = np.empty((nb, nm), y.dtype)
    qd = np.empty((nb, nm), y.dtype)
    for k in range(nm):
        for b in range(nb):
            q[b, k] = y[base + 2 * nb * k + b]
            qd[b, k] = y[base + 2 * nb * k + nb + b]
    frame = _shaft_frame(rot, vel, rates, g)
    w_s, v_hub_s = frame[0], frame[1]
    mu_c, mu_s, lam_free = -v_hub_s[0] / (Om * R), -v_hub_s[1] / (Om * R), v_hub_s[2] / (Om * R)
    tpp = (zero, zero)
    if (rot[38] == 1 and not override) or body[8] != 0.0:
        tpp = tip_path_plane_rates(rot, q, qd, psi, w_s[0], w_s[1])
    modal = np.zeros((nb, nm), y.dtype)
    P_s = np.zeros((nb, nm, 3), y.dtype)
    H_s = np.zeros((nb, nm, 3), y.dtype)
    elements = diag[off[D_ELEM]: off[D_ELEM + 1]].reshape((4, nb, -1)) if write else np.zeros((4, 1, 0), y.dtype)
    # an inflow given replaces the rotor's own prescribed element inflow too
    controls = (u[0], u[1], u[2], u[4], u[5], u[6])  # θ0, θ1c, θ1s and their rates
    tot, J_s = rotor_kernel(rot, af, q, qd, psi, frame, nu, controls, tpp, not override, ei_extra, body[6], body[7],
                            modal, P_s, H_s, elements)
    norm = body[6] * math.pi * R**2 * (Om * R) ** 2
    norm = norm if norm > 0.0 else 1.0  # in vacuum the aerodynamic loads are zero
    coef = (tot[8] / norm, -tot[9] / (norm * R), tot[10] / (norm * R))
    if not override:
        _inflow_rates(body, rot, nu, coef, mu_c, mu_s, lam_free, tpp, ydot, nbody)
    P, H, S, J, Fr, Mr = _rotor_in_body_axes(rot, P_s, H_s, J_s, tot)
    if write:
        flow = (np.sqrt(mu_c * mu_c + mu_s * mu_s), lam_free, mu_c, mu_s)
        _write_rotor_diagnostics(diag, off, rot, Fr, Mr, modal, P, H, S, J, coef, flow, tot)
    for k in range(nm):
        for b in range(nb):
            modal[b, k] -= rot[8][k] * q[b, k]  # Q = forcing − ω² q
    if isolated == 1:
        _rotor_rates(y, base, nb, nm, modal, ydot)
        if write:
            for i in range(3):
                diag[off[D_FORCES] + i], diag[off[D_MOMENTS] + i] = Fr[i], Mr[i]
        return
    _airframe(y, u, psi, q, data, vel, rates, g, nu, lam_free, mu_c, mu_s, P, H, S, J, Fr, Mr, modal, ydot, diag, off)


@kernel
def _airframe(y, u, psi, qb, data, vel, rates, g, nu, lam_free, mu_c, mu_s, P, H, S, J, Fr, Mr, Q, ydot, diag, off):
    """Airframe loads, the coupled accelerations and the body states' derivatives."""
    body, rot = data[0], data[1]
    nb, nm = rot[0], rot[1]
    write = diag.size > 0
    m_af = body[2]
    F = np.empty(3, y.dtype)
    M = np.empty(3, y.dtype)
    for i in range(3):
        F[i] = Fr[i] + m_af * g[i]
        M[i] = Mr[i]
    _airframe_loads(data, y, u, vel, rates, nu, lam_free + nu[0], mu_c, mu_s, qb, psi, F, M, ydot, diag, off)
    x, qdd = _accelerations(body, rot, S, J, P, H, Q, F, M, rates)
    cv = _cross(rates[0], rates[1], rates[2], vel[0], vel[1], vel[2])
    for i in range(3):
        ydot[i] = x[i] - cv[i]
        ydot[3 + i] = x[3 + i]
    ydot[6], ydot[7], ydot[8] = euler_rates_kernel(y[6], y[7], rates[0], rates[1], rates[2])
    base = BODY_STATES + (3 if body[1] == 1 else 1)
    _rotor_rates(y, base, nb, nm, qdd, ydot)
    if write:
        _write_airframe_diagnostics(diag, off, rot, x, qdd, P, H, S, J, Fr, Mr, m_af * g[0], m_af * g[1],
                                    m_af * g[2])


@kernel
def _write_airframe_diagnostics(diag, off, rot, x, qdd, P, H, S, J, Fr, Mr, g0, g1, g2):
    """Accelerations, gravity, and the rotor's actual load on the airframe: the blades'
    inertia under the solved accelerations taken off, F0 − (N_b m_b a − [S]× ω̇ + Σ P q̈)
    and M0 − ([S]× a + J ω̇ + Σ H q̈)."""
    nb, nm, m_blade = rot[0], rot[1], rot[35]
    for i in range(6):
        diag[off[D_ACC] + i] = x[i]
    gr = (g0, g1, g2)
    wxs = _cross(x[3], x[4], x[5], S[0], S[1], S[2])
    sxa = _cross(S[0], S[1], S[2], x[0], x[1], x[2])
    for i in range(3):
        f = Fr[i] - nb * m_blade * x[i] - wxs[i]
        m = Mr[i] - sxa[i] - (J[i, 0] * x[3] + J[i, 1] * x[4] + J[i, 2] * x[5])
        for b in range(nb):
            for k in range(nm):
                f -= P[b, k, i] * qdd[b, k]
                m -= H[b, k, i] * qdd[b, k]
        diag[off[D_FORCES] + i], diag[off[D_MOMENTS] + i] = f, m
        diag[off[D_FORCES] + 3 + i], diag[off[D_MOMENTS] + 3 + i] = gr[i], 0.0


@kernel
def rhs_rows(Y, U, PSI, data, NU, EI, DIAG, off, out, start, stop):
    """`rhs_state` over rows start..stop−1 of a batch into `out` (N, n): Y (N, n),
    U (N, 7), PSI (N,), NU (N, 3) or (N, 0), EI (N, Nb, n_a) or (N, 0, 0), DIAG
    (N, n_diag) or (N, 0). Releases the GIL: `rhs_batch` runs slices on threads."""
    for i in range(start, stop):
        rhs_state(Y[i], U[i], PSI[i], data, NU[i], EI[i], out[i], DIAG[i], off)


#: Rows a thread gets at the least: a state costs ~140 µs, handing work to a waiting
#: thread ~20 µs, so even two states run on two threads.
_ROWS_PER_THREAD = 1
_CORES = max(1, os.cpu_count() or 1)
_POOL = None


def _pool():
    global _POOL
    if _POOL is None:
        _POOL = concurrent.futures.ThreadPoolExecutor(max_workers=_CORES, thread_name_prefix="helidyn-rhs")
    return _POOL


def rhs_batch(Y, U, PSI, data, NU, EI, DIAG, off) -> np.ndarray:
    """`rhs_state` over a batch (arguments as `rhs_rows`), split over the machine's
    cores by threads (the kernel runs without the GIL). Returns ẏ (N, n)."""
    out = np.zeros_like(Y)
    n = Y.shape[0]
    workers = min(_CORES, n // _ROWS_PER_THREAD)
    if workers <= 1:
        rhs_rows(Y, U, PSI, data, NU, EI, DIAG, off, out, 0, n)
        return out
    edges = np.linspace(0, n, workers + 1).astype(int)
    jobs = [_pool().submit(rhs_rows, Y, U, PSI, data, NU, EI, DIAG, off, out, int(a), int(b))
            for a, b in zip(edges[:-1], edges[1:])]
    for job in jobs:
        job.result()
    return out
