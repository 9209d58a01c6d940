"""H∞ loop shaping (Glover–McFarlane) for attitude command / attitude hold.

Normalized-coprime-factor robust stabilisation (McFarlane & Glover, *Robust Controller
Design Using Normalized Coprime Factor Plant Descriptions*, LNCIS 138, 1990; Glover &
McFarlane, IEEE TAC 34(8), 1989; Skogestad & Postlethwaite, *Multivariable Feedback
Control*, 2nd ed., 2005, §9.4), the method flown on helicopters in the attitude-command
designs of Walker & Postlethwaite (NRC Bell 205; JGCD 19(6), 1996).

The shaped plant Gs = W2 G W1 = (A, B, C, 0) has the normalized coprime factors
Gs = M⁻¹N; the largest robust stability margin ε against stable perturbations of them is

    ε_max = 1/γ_min = √(1 − ‖[N M]‖_H²),   γ_min = √(1 + λ_max(X Z)),           (S&P 9.66)

with X ≥ 0 and Z ≥ 0 the stabilising solutions of

    Aᵀ X + X A − X B Bᵀ X + Cᵀ C = 0,   A Z + Z Aᵀ − Z Cᵀ C Z + B Bᵀ = 0.        (S&P 9.67–9.68)

For γ > γ_min the controller (positive feedback, u_s = K∞ y_s; S&P 9.69–9.70 with D = 0)

    K∞ = [A − B Bᵀ X + γ² L⁻ᵀ Z Cᵀ C | γ² L⁻ᵀ Z Cᵀ; Bᵀ X | 0],   L = (1 − γ²) I + X Z,

achieves ‖[I; K∞](I − Gs K∞)⁻¹[I, Gs]‖∞ ≤ γ, i.e. the margin b_{Gs,K∞} = 1/γ = ε. Its
observer form (S&P 9.80–9.81; Sefton & Glover 1990): x̂' = A x̂ + H (C x̂ − y_s) + B u_s,
u_s = F x̂, H = −Z Cᵀ, F = −Bᵀ [(1 − γ⁻²) I − γ⁻² X Z]⁻¹ X.

The design (`design_loop_shaping`) is an attitude command / attitude hold in pitch and
roll through the cyclic, with the other axes augmented by static feedback (a yaw-rate
damper on the pedal, heave damping and speed feedback on the collective):

1. *Inner loops.* θt = −k_r r with k_r = (ω_r + N_r)/N_θt (yaw-rate root at −ω_r),
   θ0 = −k_w w − k_u u with k_w = (ω_w + Z_w)/Z_θ0 (heave root at −ω_w), and k_u the
   smallest speed gain in [0, 0.05] rad/(m/s) that puts every transmission zero of the
   augmented cyclic-to-attitude plant G_a at or left of `speed_zero` (holding the
   attitude, the aircraft's speed is the zero dynamics; near the minimum-power speed it
   diverges slowly without the collective). None exists in hover (the translational
   drift at constant attitude, a zero pair within 0.01 1/s of the origin): k_u = 0 there.
2. *Shaping, per speed by one rule.* W2 = I (both outputs in rad). W1 = W_a diag(w_φ, w_θ),
   W_a the real approximation of G_a(jω₀)⁻¹ at ω₀ = √(ω_cφ ω_cθ) (the align algorithm,
   Kouvaritakis 1974; S&P §10.6.3), which decouples near crossover, and
   w_i = k_i (s + ω_ci/ρ_I)/s · ρ_R ω_ci/(s + ρ_R ω_ci): integral action below
   ω_ci/ρ_I, roll-off above ρ_R ω_ci, k_i such that |[G_a W_a]_ii w_i|(jω_ci) = 1. The
   desired crossovers are fixed per axis (`CROSSOVER`: 2.5 rad/s in roll, 2.0 rad/s in
   pitch) at every speed: the ADS-33E-PRF Level-1 attitude bandwidth for ACAH response
   types is about 2 rad/s (pitch) to 2.5 rad/s (roll), and a crossover below a quarter of
   the regressing-flap and lag frequencies (10–15 rad/s on the UH-60A) keeps the loop
   gain low where the 8-state design model has no rotor. What changes with speed is the
   plant (W_a and k_i), not the desired loop.
3. *Robust stabilisation.* γ = `gamma_factor` γ_min, K∞ as above (optionally reduced by
   balanced truncation, python-control `balred` with the DC gain matched).
4. *Controller with the weights absorbed and the reference.* u_cyc = W1 v,
   v = K∞ W2 y − K∞(0) W2 r (S&P §9.4.3, Fig. 9.21): the command does not pass through
   K∞'s dynamics, and since W1 integrates every channel, v = 0 in steady state, so
   K∞(0) W2 (y − r) = 0: the DC gain from command to attitude is exactly I on any plant
   the loop keeps stable.
5. *Two degrees of freedom* (``degrees_of_freedom=2``; Hoyle, Hyde & Limebeer, Proc.
   30th IEEE CDC, 1991; S&P §9.4.4, eq. 9.88). With one degree of freedom the command
   response is the feedback loop's own, and near crossover the axes stay coupled through
   whatever W_a leaves. The 2-DOF controller u_s = K₁ β + K₂ y_s, β = ρ r, is synthesised
   (SLICOT: the optimal γ by SB10AD, the controller at `gamma_factor` times it by SB10FD,
   its γ checked on the closed loop; at the optimum the controller degenerates, with
   poles near 1e8 rad/s) on the generalized plant that asks, with
   weight ρ (`RHO`), for y_s to follow a decoupled reference model T_ref (`reference_model`:
   per axis ω_n²/(s² + 2ζω_n s + ω_n²), ω_n the axis's crossover, ζ = `REFERENCE_DAMPING`)
   while keeping robust stabilisation against the coprime-factor perturbation of step 3
   (H_s = −Z Cᵀ). A constant prefilter W_i = [−ρ K₂(0)⁻¹ K₁(0)]⁻¹ on the command makes
   the DC gain from command to attitude exactly I (W1 integrates, so u_s = 0 in steady
   state). ε is then b_{Gs,K₂}, the margin of the feedback part alone.
6. *Explicit model following* (``model_following=True``, with one degree of freedom;
   the architecture of the model-following helicopter control laws, e.g. Tischler et al.,
   *Practical Methods for Aircraft and Rotorcraft Flight Control Design*, AIAA 2017).
   The command drives the decoupled reference model T_ref of step 5
   (ẋ_r = A_r x_r + B_r r; per axis the attitude and its rate); the feedback K∞ of step 3
   acts on the error, v = K∞ W2 (y − y_ref), and a feedforward through the design
   model's inverse puts the cyclic where the reference asks it. The design model with
   its inner loops closed, (A_a, B_c), from the cyclic to y = (φ, θ), has relative
   degree 2 in each output, so (`feedforward`) along the reference its state is
   x = O⁺ (y_r, ẏ_r) + N η, O = [C; C A_a], N a basis of ker O, and

       u_ff = (C A_a B_c)⁻¹ (ÿ_r − C A_a² x),   η̇ = Nᵀ (A_a x + B_c u_ff),

   with ẏ_r and ÿ_r from the reference's states. This is the exact inverse of the
   design model; η's dynamics are its zero dynamics, the transmission zeros of the
   cyclic-to-attitude plant. In hover two of them are the translational drift at
   constant attitude, within 0.001 1/s of the origin and on its right: there the
   inverse is taken of the design model with the yaw rate held at zero (r left to the
   yaw damper and the feedback), whose zero dynamics are at −0.0045 1/s and slower.
   The rule: the first set of `FEEDFORWARD_STATES` (the states kept besides p, q, φ, θ;
   the others held at zero) whose zero dynamics lie left of
   `ZERO_DYNAMICS_LIMIT`. A controller scheduled on airspeed keeps u out
   (`SCHEDULED_FEEDFORWARD_STATES`): there the trim schedule x*(V) takes the speed
   change. The feedforward's states are the kept states themselves along the reference
   (the states not kept are carried as held ones), and K∞ is taken in observer form, so
   that every state of the controller means the same at every speed. W1 integrates the
   error, so y = y_ref = r in steady state: the DC gain is exactly I with no prefilter,
   and ε is that of the feedback, as with one degree of freedom.
7. *A design model with the flap* (``reduce(lin, keep="rigid_body_with_flap")``, 12
   states). The 8-state model's quasi-steady rotor bounds the crossover to about a
   quarter of the rotor's frequencies (step 2); with the first flap mode's cyclic
   coordinates kept, K∞ sees the rotor's lag between cyclic and hub moment and the
   crossovers can be raised (`crossover=`). The cyclic then reaches the attitudes with
   relative degree above 2 and a nearly singular C A B, so the feedforward inverts the
   design model residualised to the rigid-body states (the 8-state model, exactly:
   residualisation is a Schur complement, and residualising twice is residualising
   once), and K∞ acts on the error from that reference. The static inner loops of
   step 1 are set on the same rigid-body derivatives, so only the shaping and K∞
   differ from the 8-state design at the same crossovers. Measured on the UH-60A
   (dynamic inflow, K_R = 1.5 and the thesis's free wake, full models, hover and
   40 kt): raising the crossovers to 1.5–2.5 times `CROSSOVER` keeps every loop stable
   but does not lower the peak off-axis response over the first second on the other
   inflow models (hover free wake 0.31–0.37, 40 kt 0.29–0.63), so the default stays
   the 8-state model at `CROSSOVER`.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import AnalysisError, SynthesisError
from ..linearize import LinearModel
from .design import Design, close_loop, frequency_response, loop_margins, plant_matrices
from .reduction import PILOT_INPUTS, RIGID_BODY

__all__ = ["CROSSOVER", "RHO", "REFERENCE_DAMPING", "FEEDFORWARD_STATES", "SCHEDULED_FEEDFORWARD_STATES",
           "ZERO_DYNAMICS_LIMIT",
           "design_loop_shaping", "feedforward", "reference_model", "two_dof_plant",
           "ncf_controller", "ncf_margin", "observer_form", "align"]

#: Desired crossover per attitude axis [rad/s] (see the module docstring for the reason).
CROSSOVER = {"phi": 2.5, "theta": 2.0}

#: The 2-DOF design's model-following weight ρ (Skogestad & Postlethwaite §9.4.4 suggest
#: 1 to 3).
RHO = 2.0

#: Design-model states the model-following feedforward may carry as its own (module
#: notes, step 6), in the order tried: the first set whose zero dynamics are all left of
#: `ZERO_DYNAMICS_LIMIT` is used.
FEEDFORWARD_STATES = (("u", "w", "v", "r"), ("u", "w", "v"), ("w", "v"))

#: The same for a controller scheduled on airspeed (`helidyn.analysis.scheduling`): the
#: speed change an attitude command brings is the trim schedule's x*(V) there, so u is
#: not carried (carried, it would integrate the whole manoeuvre's speed change as a
#: perturbation of one linear model).
SCHEDULED_FEEDFORWARD_STATES = (("w", "v", "r"), ("w", "v"))

#: Slowest zero dynamics the feedforward accepts [1/s] (a time to halve of about 12 min).
ZERO_DYNAMICS_LIMIT = -1e-3

#: Decay rate [1/s] of a feedforward state held at zero (one of `FEEDFORWARD_STATES[0]`
#: not kept): it has no input and no output; it is there so that the controllers at
#: every speed have the same states (`helidyn.analysis.scheduling`).
HELD_STATE_DECAY = 1.0

#: Damping ratio of the 2-DOF reference model (second order per axis, ω_n at the axis's
#: crossover: about 0.68 of a step reached at 1 s in pitch, 0.80 in roll).
REFERENCE_DAMPING = 0.8


def _riccati(A, B, C):
    """X, Z of the generalized control and filter Riccati equations (S&P 9.67–9.68)."""
    import scipy.linalg

    n = A.shape[0]
    X = scipy.linalg.solve_continuous_are(A, B, C.T @ C, np.eye(B.shape[1]))
    Z = scipy.linalg.solve_continuous_are(A.T, C.T, B @ B.T, np.eye(C.shape[0]))
    if not (np.all(np.isfinite(X)) and np.all(np.isfinite(Z))) or X.shape != (n, n):
        raise SynthesisError("the loop-shaping Riccati equations have no stabilising solution")
    return 0.5 * (X + X.T), 0.5 * (Z + Z.T)


def ncf_margin(A, B, C) -> tuple[float, np.ndarray, np.ndarray]:
    """γ_min = √(1 + λ_max(XZ)) of a strictly proper shaped plant (A, B, C).

    Parameters
    ----------
    A, B, C : ndarray, shapes (n, n), (n, m), (p, n)
        (A, B) stabilisable, (C, A) detectable.

    Returns
    -------
    gamma_min : float
        1/ε_max.
    X, Z : ndarray, shape (n, n)
        Stabilising solutions of S&P 9.67–9.68.

    Raises
    ------
    SynthesisError
        If a Riccati equation has no stabilising solution.
    """
    A, B, C = (np.atleast_2d(np.asarray(x, float)) for x in (A, B, C))
    try:
        X, Z = _riccati(A, B, C)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise SynthesisError(f"the loop-shaping Riccati equations failed: {exc}") from None
    lam = np.linalg.eigvals(X @ Z)
    return float(math.sqrt(1.0 + max(float(np.max(lam.real)), 0.0))), X, Z


def ncf_controller(A, B, C, gamma: float, X=None, Z=None):
    """The Glover–McFarlane controller K∞ for positive feedback (S&P 9.69–9.70, D = 0).

    Parameters
    ----------
    A, B, C : ndarray, shapes (n, n), (n, m), (p, n)
        Shaped plant.
    gamma : float
        γ > γ_min (`ncf_margin`).
    X, Z : ndarray, optional
        The Riccati solutions, if already at hand.

    Returns
    -------
    (AK, BK, CK, DK) : tuple of ndarray
        Shapes (n, n), (n, p), (m, n), (m, p); u_s = K∞ y_s.

    Raises
    ------
    AnalysisError
        If `gamma` is not above γ_min.
    """
    A, B, C = (np.atleast_2d(np.asarray(x, float)) for x in (A, B, C))
    gmin, X0, Z0 = ncf_margin(A, B, C) if X is None or Z is None else (None, X, Z)
    X, Z = X0, Z0
    if gmin is None:
        gmin = math.sqrt(1.0 + max(float(np.max(np.linalg.eigvals(X @ Z).real)), 0.0))
    if not gamma > gmin * (1.0 + 1e-9):
        raise AnalysisError(f"gamma must exceed gamma_min = {gmin:.6g}; got {gamma!r}")
    n = A.shape[0]
    L = (1.0 - gamma**2) * np.eye(n) + X @ Z
    LiT = np.linalg.inv(L.T)
    AK = A - B @ B.T @ X + gamma**2 * LiT @ Z @ C.T @ C
    BK = gamma**2 * LiT @ Z @ C.T
    CK = B.T @ X
    DK = np.zeros((B.shape[1], C.shape[0]))
    return AK, BK, CK, DK


def observer_form(A, B, C, gamma: float, X, Z) -> tuple[np.ndarray, np.ndarray]:
    """Observer-form gains of the loop-shaping controller (S&P 9.80–9.81).

    x̂' = A x̂ + H (C x̂ − y_s) + B u_s, u_s = F x̂: the controller
    (A + H C + B F, −H, F, 0), the same transfer function as `ncf_controller`.

    Parameters
    ----------
    A, B, C : ndarray, shapes (n, n), (n, m), (p, n)
    gamma : float
    X, Z : ndarray, shape (n, n)

    Returns
    -------
    H : ndarray, shape (n, p)
        −Z Cᵀ (the normalized-coprime-factor filter gain).
    F : ndarray, shape (m, n)
        −Bᵀ [(1 − γ⁻²) I − γ⁻² X Z]⁻¹ X.
    """
    n = A.shape[0]
    H = -Z @ C.T
    F = -B.T @ np.linalg.inv((1.0 - gamma**-2) * np.eye(n) - gamma**-2 * X @ Z) @ X
    return H, F


def align(G0: np.ndarray) -> np.ndarray:
    """Real K with G0 K ≈ I in least squares (the align algorithm): G0 complex (p, m),
    K real (m, p) = argmin ‖[Re G0; Im G0] K − [I; 0]‖_F."""
    G0 = np.asarray(G0, complex)
    p = G0.shape[0]
    M = np.vstack([G0.real, G0.imag])
    return np.linalg.lstsq(M, np.vstack([np.eye(p), np.zeros((p, p))]), rcond=None)[0]


def _gain(Cm, A, B, w):
    """Frequency response Cm (jωI − A)⁻¹ B at one ω [rad/s]."""
    return Cm @ np.linalg.solve(1j * w * np.eye(A.shape[0]) - A, B)


def _inner_gains(states, A, B, ii, yaw_bandwidth, heave_bandwidth, speed_zero):
    """Static inner loops: (K_in, shape (m, n)) from the states (names `states`) of the
    model (A, B) to its inputs (pedal: r; collective: w, u), and the speed gain chosen."""
    S = list(states)
    for s in ("r", "w", "u", "phi", "theta"):
        if s not in S:
            raise AnalysisError(f"the design model lacks the state {s!r} (reduce to the rigid-body states)")
    i = S.index
    m = B.shape[1]
    K = np.zeros((m, len(S)))
    ped, col = ii.get("theta_t"), ii.get("theta_0")
    if ped is not None:
        K[ped, i("r")] = (yaw_bandwidth + A[i("r"), i("r")]) / B[i("r"), ped]
    if col is not None:
        K[col, i("w")] = (heave_bandwidth + A[i("w"), i("w")]) / B[i("w"), col]
    cyc = [ii["theta_1c"], ii["theta_1s"]]
    Cy = np.eye(len(S))[[i("phi"), i("theta")]]

    def slowest_zero(ku):
        Kt = K.copy()
        if col is not None:
            Kt[col, i("u")] = ku
        import control

        z = control.ss(A - B @ Kt, B[:, cyc], Cy, 0).zeros()
        return float(np.max(z.real)) if np.size(z) else -math.inf

    ku = 0.0
    if col is not None and slowest_zero(0.0) > speed_zero:
        grid = np.linspace(0.0, 0.05, 51)[1:]
        ok = [k for k in grid if slowest_zero(k) <= speed_zero]
        if ok:
            ku = float(ok[0])
        if col is not None:
            K[col, i("u")] = ku
    return K, ku


def _weights(crossover, integral_ratio, rolloff_ratio):
    """diag(w_i) without the gains k_i: (A1, B1, C1) with 2 states per channel
    (integrator, roll-off), and the per-channel transfer function ω ↦ w_i(jω)/k_i."""
    m = len(crossover)
    A1 = np.zeros((2 * m, 2 * m))
    B1 = np.zeros((2 * m, m))
    C1 = np.zeros((m, 2 * m))
    for k, wc in enumerate(crossover):
        wi, wr = wc / integral_ratio, rolloff_ratio * wc
        # w = (s + wi)/s · wr/(s + wr): x1' = v (integrator), x2' = −wr x2 + wr (v + wi x1), out x2
        A1[2 * k, 2 * k] = 0.0
        B1[2 * k, k] = 1.0
        A1[2 * k + 1, 2 * k] = wr * wi
        A1[2 * k + 1, 2 * k + 1] = -wr
        B1[2 * k + 1, k] = wr
        C1[k, 2 * k + 1] = 1.0

    def shape(k, w):
        wc = crossover[k]
        s = 1j * w
        return (s + wc / integral_ratio) / s * (rolloff_ratio * wc) / (s + rolloff_ratio * wc)

    return A1, B1, C1, shape


def design_loop_shaping(lin: LinearModel, *, tracked=("phi", "theta"), inputs=PILOT_INPUTS, crossover=None,
                        integral_ratio: float = 5.0, rolloff_ratio: float = 4.0, gamma_factor: float = 1.1,
                        order: int | None = None, yaw_bandwidth: float = 2.0, heave_bandwidth: float = 1.0,
                        speed_zero: float = -0.03, degrees_of_freedom: int = 1, rho: float = RHO,
                        reference_damping: float = REFERENCE_DAMPING, model_following: bool = False,
                        feedforward_states=FEEDFORWARD_STATES) -> Design:
    """Glover–McFarlane H∞ loop-shaping attitude command / attitude hold.

    Parameters
    ----------
    lin : LinearModel or ReducedModel
        Design model: the 8-state rigid-body model (`helidyn.reduce(lin)`), or one
        that also keeps rotor states (``reduce(lin, keep="rigid_body_with_flap")``:
        the regressing flap, which lets the crossover rise; module notes, step 7).
        The model-following feedforward inverts its residualisation to the rigid-body
        states.
    tracked : (str, str)
        The attitudes commanded (roll, pitch), through θ1c and θ1s.
    inputs : sequence of str
        Controls: θ1c and θ1s, and optionally θ0 (heave and speed loop) and θt (yaw
        damper).
    crossover : dict of str to float, optional
        Desired crossover of each tracked axis [rad/s]; default `CROSSOVER`.
    integral_ratio, rolloff_ratio : float
        W1's integral corner at ω_c/ρ_I and roll-off at ρ_R ω_c.
    gamma_factor : float
        γ = gamma_factor γ_min (> 1; S&P suggest about 1.1); with two degrees of freedom,
        `gamma_factor` times the optimal γ of the 2-DOF problem.
    order : int, optional
        States of K∞ after balanced truncation (`control.balred`, DC gain matched);
        default: the full order (that of the shaped plant).
    yaw_bandwidth, heave_bandwidth : float
        Roots of the pedal and collective inner loops, ω_r and ω_w [1/s].
    speed_zero : float
        Where the slowest transmission zero of the attitude plant is pushed by the
        collective's speed feedback [1/s] (negative).
    degrees_of_freedom : {1, 2}
        1: the command enters as K∞(0) r (one degree of freedom, step 4 of the module
        notes). 2: the two-degree-of-freedom design of Hoyle, Hyde & Limebeer (1991),
        the command through its own part of the controller, which makes the loop follow
        a decoupled reference model (module notes).
    rho : float
        The 2-DOF design's weight on model following against robust stabilisation (S&P
        §9.4.4: 1 to 3).
    reference_damping : float
        Damping ratio ζ of the reference model (2-DOF and model following),
        ω_n²/(s² + 2ζω_n s + ω_n²) per axis with ω_n the axis's crossover.
    model_following : bool
        With one degree of freedom: the command through the reference model and the
        design model's inverse (`feedforward`), the feedback on the error from the
        reference (module notes, step 6).
    feedforward_states : sequence of tuple of str
        The sets of states the model-following feedforward may keep besides p, q, φ,
        θ, in the order tried (default `FEEDFORWARD_STATES`); each a subset of
        (u, w, v, r). `SCHEDULED_FEEDFORWARD_STATES` for a controller scheduled on
        airspeed.

    Returns
    -------
    Design
        ``kind="loop-shaping"``, ``gamma`` the achieved 1/b_{Gs,K} (equal to γ before
        reduction), ``feedback_states`` the states measured (φ, θ, r, w, u);
        ``weights`` holds "epsilon" (1/gamma), "epsilon_max", "gamma_min",
        "crossover", "W1" (system data), "W_align", "W2", "K_inf" (system data of the
        controller K∞ used), "K_inf_full_order", "inner_gains", "speed_gain", "shaped";
        with model following "feedforward" (system data of `feedforward`),
        "feedforward_states" (x_f) and "feedforward_zero_dynamics" (the eigenvalues of
        its x_f block [1/s]).

    Raises
    ------
    AnalysisError
        If an argument is out of range or the model lacks a state.
    SynthesisError
        If the Riccati equations fail, or the closed loop on `lin` is unstable.
    """
    import control

    tracked = tuple(tracked)
    if len(tracked) != 2:
        raise AnalysisError(f"tracked must name the roll and pitch attitudes; got {tracked!r}")
    for s in ("theta_1c", "theta_1s"):
        if s not in inputs:
            raise AnalysisError(f"inputs must include {s!r}; got {tuple(inputs)!r}")
    if not gamma_factor > 1.0:
        raise AnalysisError(f"gamma_factor must exceed 1; got {gamma_factor!r}")
    if degrees_of_freedom not in (1, 2) or isinstance(degrees_of_freedom, bool):
        raise AnalysisError(f"degrees_of_freedom must be 1 or 2; got {degrees_of_freedom!r}")
    if model_following not in (True, False):
        raise AnalysisError(f"model_following must be True or False; got {model_following!r}")
    candidates = tuple(tuple(c) for c in feedforward_states) if not isinstance(feedforward_states, str) else ()
    if not candidates or not all(c and set(c) <= set(FEEDFORWARD_STATES[0]) and len(set(c)) == len(c)
                                 for c in candidates):
        raise AnalysisError(f"feedforward_states must be a sequence of sets of states from {FEEDFORWARD_STATES[0]}; "
                            f"got {feedforward_states!r}")
    if model_following and degrees_of_freedom != 1:
        raise AnalysisError("model_following needs degrees_of_freedom=1 (it is itself the command's degree of "
                            "freedom)")
    if not (rho > 0 and reference_damping > 0):
        raise AnalysisError(f"rho and reference_damping must be positive; got {rho!r}, {reference_damping!r}")
    if not (integral_ratio > 0 and rolloff_ratio > 0):
        raise AnalysisError(f"integral_ratio and rolloff_ratio must be positive; got {integral_ratio!r}, "
                            f"{rolloff_ratio!r}")
    crossover = dict(CROSSOVER if crossover is None else crossover)
    if set(crossover) != set(tracked) or not all(v > 0 for v in crossover.values()):
        raise AnalysisError(f"crossover must give a positive frequency for each of {tracked}; got {crossover!r}")
    inputs = tuple(inputs)
    A, B = plant_matrices(lin, inputs)
    S = list(lin.states)
    n, m = B.shape
    ii = {s: k for k, s in enumerate(inputs)}
    # the static inner loops on the rigid-body derivatives (rotor quasi-steady, module notes step 7)
    A_rb, B_rb, S_rb = _rigid_body_part(A, B, S)
    K_rb, ku = _inner_gains(S_rb, A_rb, B_rb, ii, yaw_bandwidth, heave_bandwidth, speed_zero)
    K_in = np.zeros((m, n))
    K_in[:, [S.index(s) for s in S_rb]] = K_rb
    loops = {"r": "theta_t", "w": "theta_0", "u": "theta_0"}  # state fed back: through which control
    meas = [s for s in ("phi", "theta", "r", "w", "u") if s in tracked or loops.get(s) in ii]
    cyc = [ii["theta_1c"], ii["theta_1s"]]
    Cy = np.eye(n)[[S.index(s) for s in tracked]]
    Aa, Ba = A - B @ K_in, B[:, cyc]
    # --- shaping: align at ω0, gains k_i at the crossovers
    wcs = [crossover[s] for s in tracked]
    w0 = math.sqrt(wcs[0] * wcs[1])
    Wa = align(_gain(Cy, Aa, Ba, w0))
    A1, B1, C1, shape = _weights(wcs, integral_ratio, rolloff_ratio)
    k = np.array([1.0 / abs((_gain(Cy, Aa, Ba @ Wa, wc))[j, j] * shape(j, wc)) for j, wc in enumerate(wcs)])
    W1out = Wa @ np.diag(k)  # u_cyc = Wa diag(k) C1 x1
    n1 = A1.shape[0]
    As = np.block([[Aa, Ba @ W1out @ C1], [np.zeros((n1, n)), A1]])
    Bs = np.vstack([np.zeros((n, 2)), B1])
    Cs = np.hstack([Cy, np.zeros((2, n1))])
    gmin, X, Z = ncf_margin(As, Bs, Cs)
    if degrees_of_freedom == 1:
        if model_following and order is None:
            # observer form: its states estimate the shaped plant's, so a schedule can interpolate them
            H, F = observer_form(As, Bs, Cs, gamma_factor * gmin, X, Z)
            AK, BK, CK, DK = As + H @ Cs + Bs @ F, -H, F, np.zeros((Bs.shape[1], Cs.shape[0]))
        else:
            AK, BK, CK, DK = ncf_controller(As, Bs, Cs, gamma_factor * gmin, X, Z)
        full_order = AK.shape[0]
        AK, BK, CK, DK = _reduced((AK, BK, CK, DK), order)
        extra = {"gamma_factor": gamma_factor}
        if model_following:
            ff, carried, zeros = _feedforward_by_rule(*_rigid_body_part(Aa, Ba, S),
                                                      reference_model(wcs, reference_damping), candidates)
            command = (np.zeros((AK.shape[0], len(tracked))), np.zeros((2, len(tracked))), ff)
            extra |= {"model_following": True, "reference_damping": reference_damping,
                      "feedforward": dict(zip("ABCD", ff)), "feedforward_states": carried,
                      "feedforward_zero_dynamics": zeros,
                      "rule": "fixed desired crossover per axis; W1 aligned and scaled on each speed's plant; "
                              "reference model at the crossovers, followed through the design model's inverse"}
        else:  # v = K∞ y_att − K∞(0) r: the command enters after K∞'s dynamics (module notes, step 4)
            K0 = DK - CK @ np.linalg.solve(AK, BK)
            command = (np.zeros((AK.shape[0], len(tracked))), -K0)
    else:
        (AK, BK, CK, DK), command, full_order, extra = _two_dof_controller(As, Bs, Cs, Z, wcs, rho, reference_damping,
                                                                           gamma_factor, order)
    from .robustness import stability_margin

    b = stability_margin((As, Bs, Cs, np.zeros((2, 2))), (AK, BK, CK, DK))
    if b <= 0:
        raise SynthesisError(f"the loop-shaping controller (order {AK.shape[0]}) does not stabilise the shaped plant "
                             f"of {lin.aircraft or 'the model'}; raise order or gamma_factor"
                             + (" or lower rho" if degrees_of_freedom == 2 else ""))
    controller = _controller(AK, command[0], BK, CK, command[1], DK, A1, B1, C1, W1out, K_in, S, meas, tracked, inputs,
                             cyc, *command[2:])
    cl = close_loop(lin, controller, inputs)
    poles = np.asarray(cl.poles())
    if not np.all(poles.real < 0):
        raise SynthesisError(f"loop-shaping design of {lin.aircraft or 'the model'} gives an unstable closed loop "
                             f"(largest real part {poles.real.max():.3g} 1/s); change the crossovers"
                             + (" or rho" if degrees_of_freedom == 2 else ""))
    Kfb = _feedback_part(controller, len(tracked))
    G = control.ss(A, B, np.eye(n)[[S.index(s) for s in meas]], 0)

    def loop(w):  # u = K y (positive): L = −K G at the plant input
        return -frequency_response(Kfb, w) @ frequency_response(G, w)

    weights = {"epsilon": b, "epsilon_max": 1.0 / gmin, "gamma_min": gmin, "degrees_of_freedom": degrees_of_freedom,
               "crossover": dict(crossover), "integral_ratio": integral_ratio, "rolloff_ratio": rolloff_ratio,
               "W1": {"A": A1, "B": B1, "C": W1out @ C1, "D": np.zeros((2, 2))}, "W_align": Wa, "W1_gains": k,
               "W2": np.eye(2), "K_inf": {"A": AK, "B": BK, "C": CK, "D": DK}, "K_inf_full_order": full_order,
               "inner_gains": K_in, "speed_gain": ku, "shaped": {"A": As, "B": Bs, "C": Cs, "D": np.zeros((2, 2))},
               "cyclic_plant": {"A": Aa, "B": Ba, "C": Cy, "D": np.zeros((2, 2))},
               "rule": "fixed desired crossover per axis; W1 aligned and scaled on each speed's plant"} | extra
    return Design(kind="loop-shaping", controller=controller, closed_loop=cl, closed_loop_eigenvalues=poles,
                  margins=loop_margins(loop, inputs), gamma=extra.get("gamma_two_dof", 1.0 / b),
                  gamma_output_feedback=math.nan, K=np.zeros((m, 0)), feedback_states=tuple(meas), tracked=tracked,
                  inputs=inputs, weights=weights, plant=lin)


def _reduced(K, order):
    """The controller (A, B, C, D) reduced to `order` states by balanced truncation with
    its DC gain matched (python-control `balred`), or as it is for None."""
    import control

    AK, BK, CK, DK = K
    if order is None:
        return K
    if not 1 <= order < AK.shape[0]:
        raise AnalysisError(f"order must be between 1 and {AK.shape[0] - 1}; got {order!r}")
    Kr = control.balred(control.ss(AK, BK, CK, DK), order, method="matchdc")
    return tuple(np.asarray(x, float) for x in (Kr.A, Kr.B, Kr.C, Kr.D))


def reference_model(crossovers, damping: float = REFERENCE_DAMPING):
    """The decoupled attitude reference of the 2-DOF design, (A, B, C, D): per axis
    ω_n²/(s² + 2ζω_n s + ω_n²), ω_n the axis's crossover [rad/s], ζ = `damping`."""
    blocks = [(np.array([[0.0, 1.0], [-w * w, -2.0 * damping * w]]), np.array([[0.0], [w * w]])) for w in crossovers]
    n = 2 * len(blocks)
    A, B, C = np.zeros((n, n)), np.zeros((n, len(blocks))), np.zeros((len(blocks), n))
    for i, (a, b) in enumerate(blocks):
        A[2 * i: 2 * i + 2, 2 * i: 2 * i + 2] = a
        B[2 * i: 2 * i + 2, i] = b[:, 0]
        C[i, 2 * i] = 1.0
    return A, B, C, np.zeros((len(blocks), len(blocks)))


def two_dof_plant(As, Bs, Cs, Z, rho: float, reference):
    """The generalized plant of the two-degree-of-freedom H∞ loop-shaping problem
    (Hoyle, Hyde & Limebeer, Proc. 30th IEEE CDC, 1991; Skogestad & Postlethwaite,
    eq. 9.88 with D_s = 0, R_s = I): inputs [r, φ, u_s], outputs [u_s, y_s, e; β, y_s],
    with y_s = G_s u_s + M_s⁻¹ φ (the coprime-factor perturbation, H_s = −Z C_sᵀ),
    e = ρ (y_s − ρ T_ref r) and β = ρ r; the controller is u_s = K [β; y_s].

    Returns
    -------
    A, B, C, D : ndarray
        The plant; its last n_y + n_r outputs are measured, its last n_u inputs are
        controls.
    """
    Ar, Br, Cr, Dr = reference
    ns, nr = As.shape[0], Ar.shape[0]
    ny, nu, nref = Cs.shape[0], Bs.shape[1], Br.shape[1]
    Hs = -Z @ Cs.T
    A = np.block([[As, np.zeros((ns, nr))], [np.zeros((nr, ns)), Ar]])
    Bw = np.block([[np.zeros((ns, nref)), -Hs], [Br, np.zeros((nr, ny))]])
    Bu = np.vstack([Bs, np.zeros((nr, nu))])
    Cz = np.block([[np.zeros((nu, ns + nr))], [Cs, np.zeros((ny, nr))], [rho * Cs, -rho**2 * Cr]])
    Dzw = np.block([[np.zeros((nu, nref + ny))], [np.zeros((ny, nref)), np.eye(ny)],
                    [-rho**2 * Dr, rho * np.eye(ny)]])
    Dzu = np.vstack([np.eye(nu), np.zeros((2 * ny, nu))])
    Cy = np.block([[np.zeros((nref, ns + nr))], [Cs, np.zeros((ny, nr))]])
    Dyw = np.block([[rho * np.eye(nref), np.zeros((nref, ny))], [np.zeros((ny, nref)), np.eye(ny)]])
    Dyu = np.zeros((nref + ny, nu))
    B = np.hstack([Bw, Bu])
    C = np.vstack([Cz, Cy])
    D = np.block([[Dzw, Dzu], [Dyw, Dyu]])
    return A, B, C, D


def _two_dof_controller(As, Bs, Cs, Z, wcs, rho, damping, gamma_factor, order):
    """The 2-DOF controller of `design_loop_shaping(..., degrees_of_freedom=2)`: the
    optimal γ of the problem by SLICOT SB10AD, the controller at `gamma_factor` times it
    by SB10FD (its γ checked on the closed loop; `helidyn.analysis.hinf`), optionally
    reduced, and the prefilter W_i that makes the DC gain from command to attitude I.

    Returns
    -------
    feedback : tuple of ndarray
        (A_K, B_K2, C_K, D_K2): the part on the shaped plant's outputs.
    command : tuple of ndarray
        (B_K1 ρ W_i, D_K1 ρ W_i): the part on the command.
    full_order : int
    weights : dict
        The 2-DOF entries of `Design.weights`.
    """
    import control

    from .hinf import _sb10ad_verified, _sb10fd_suboptimal

    reference = reference_model(wcs, damping)
    A, B, C, D = two_dof_plant(As, Bs, Cs, Z, rho, reference)
    ny = nref = Cs.shape[0]
    nu = Bs.shape[1]
    P = control.ss(A, B, C, D)
    _, gamma_opt, _ = _sb10ad_verified(P, nref + ny, nu)  # the optimum, as its closed loop achieves it
    asked = gamma_factor * gamma_opt
    gamma, *K = _sb10fd_suboptimal(P, nref + ny, nu, asked)
    full_order = K[0].shape[0]
    AK, BK, CK, DK = _reduced(tuple(K), order)
    K0 = DK - CK @ np.linalg.solve(AK, BK)  # DC gains [K1(0), K2(0)]
    # W1 integrates: in steady state u_s = 0, so y = −K2(0)⁻¹ K1(0) ρ W_i r; W_i makes it r
    Wi = np.linalg.inv(-np.linalg.solve(K0[:, nref:], K0[:, :nref]) * rho)
    weights = {"gamma_two_dof": gamma, "gamma_claimed": asked, "gamma_two_dof_optimal": gamma_opt,
               "gamma_factor": gamma_factor, "rho": rho, "reference_damping": damping,
               "reference": dict(zip("ABCD", reference)), "prefilter": Wi,
               "K_command": {"B": BK[:, :nref] @ (rho * Wi), "D": DK[:, :nref] @ (rho * Wi)},
               "rule": "fixed desired crossover per axis; W1 aligned and scaled on each speed's plant; "
                       "reference model at the crossovers"}
    feedback = (AK, BK[:, nref:], CK, DK[:, nref:])
    return feedback, (weights["K_command"]["B"], weights["K_command"]["D"]), full_order, weights


def _controller(AK, BKr, BKy, CK, DKr, DKy, A1, B1, C1, W1out, K_in, states, meas, tracked, inputs, cyc,
                feedforward=None):
    """The whole controller from its command part (BKr, DKr) and its feedback part on the
    attitudes (BKy, DKy): inputs [<tracked>_cmd; measured states], outputs `inputs`,
    states [F; K; W1]: ẋk = AK xk + BKr r + BKy e, v = CK xk + DKr r + DKy e,
    u_cyc = W1 v + u_ff, u += −K_in y (inner loops), with e = y_att − y_ref and
    (u_ff, y_ref) the outputs of `feedforward` (A_F, B_F, C_F, D_F) driven by r. One
    degree of freedom: BKr = 0, DKr = −K∞(0), no feedforward (e = y_att); model
    following: BKr = DKr = 0."""
    import control

    nk, n1, m, nr = AK.shape[0], A1.shape[0], len(inputs), len(tracked)
    AF, BF, CF, DF = feedforward if feedforward is not None else (np.zeros((0, 0)), np.zeros((0, nr)),
                                                                  np.zeros((2 * nr, 0)), np.zeros((2 * nr, nr)))
    nf = AF.shape[0]
    CuF, DuF, CyF = CF[:nr], DF[:nr], CF[nr:]  # u_ff = CuF xF + DuF r, y_ref = CyF xF
    Sel = np.eye(len(meas))[[meas.index(s) for s in tracked]]  # y_att = Sel y
    A = np.block([[AF, np.zeros((nf, nk + n1))], [-BKy @ CyF, AK, np.zeros((nk, n1))],
                  [-B1 @ DKy @ CyF, B1 @ CK, A1]])
    Bm = np.vstack([np.zeros((nf, len(meas))), BKy @ Sel, B1 @ DKy @ Sel])
    Br = np.vstack([BF, BKr, B1 @ DKr])
    C = np.zeros((m, nf + nk + n1))
    C[cyc] = np.hstack([CuF, np.zeros((2, nk)), W1out @ C1])
    Dr = np.zeros((m, nr))
    Dr[cyc] = DuF
    Dm = -K_in[:, [states.index(s) for s in meas]]
    return control.ss(A, np.hstack([Br, Bm]), C, np.hstack([Dr, Dm]),
                      inputs=[f"{s}_cmd" for s in tracked] + meas, outputs=list(inputs),
                      states=[f"ff{i}" for i in range(nf)] + [f"kinf{i}" for i in range(nk)]
                      + [f"w1_{i}" for i in range(n1)])


def _rigid_body_part(Aa, Bc, states):
    """(A, B, states) of the design model residualised to the rigid-body states
    `RIGID_BODY` (the rotor quasi-steady: the Schur complement, as `helidyn.reduce`),
    or as given if it has no others; B may hold any inputs. States nothing depends on
    (the heading) drop out exactly."""
    S = list(states)
    if all(s in RIGID_BODY for s in S):
        return Aa, Bc, tuple(S)
    missing = [s for s in RIGID_BODY if s not in S]
    if missing:
        raise AnalysisError(f"a design model with rotor states needs every rigid-body state; it lacks {missing}")
    k1 = [S.index(s) for s in RIGID_BODY]
    k2 = [i for i in range(len(S)) if i not in k1 and np.any(Aa[:, i] != 0.0)]
    A, B = Aa[np.ix_(k1, k1)], Bc[k1]
    if k2:
        X = np.linalg.solve(Aa[np.ix_(k2, k2)], np.hstack([Aa[np.ix_(k2, k1)], Bc[k2]]))
        A = A - Aa[np.ix_(k1, k2)] @ X[:, : len(k1)]
        B = B - Aa[np.ix_(k1, k2)] @ X[:, len(k1):]
    return A, B, RIGID_BODY


def _feedforward_by_rule(Aa, Bc, states, reference, candidates=FEEDFORWARD_STATES):
    """`feedforward` with the first of the `candidates` (sets of carried states) whose
    zero dynamics lie left of `ZERO_DYNAMICS_LIMIT`: (system, carried, zero dynamics)."""
    tried = []
    for carried in candidates:
        ff = feedforward(Aa, Bc, states, reference, carried)
        zeros = np.linalg.eigvals(ff[0][4:, 4:])
        if zeros.real.max() <= ZERO_DYNAMICS_LIMIT:
            return _held_states_added(ff, carried), carried, zeros
        tried.append(f"{carried}: {zeros.real.max():.3g}")
    raise SynthesisError("no model-following feedforward with stable zero dynamics (slowest real part per carried "
                         f"set, 1/s: {'; '.join(tried)})")


def _held_states_added(ff, carried):
    """The feedforward (states [x_r; carried]) with the states of `FEEDFORWARD_STATES[0]`
    it does not carry added as held ones (`HELD_STATE_DECAY`), in that order."""
    A, B, C, D = ff
    every = FEEDFORWARD_STATES[0]
    order = [every.index(s) for s in carried]  # carried states in the order of `every`
    perm = np.argsort(order)
    A, B, C = A[np.ix_(np.r_[0:4, 4 + perm], np.r_[0:4, 4 + perm])], B[np.r_[0:4, 4 + perm]], C[:, np.r_[0:4, 4 + perm]]
    rows = list(range(4)) + [4 + k for k in sorted(order)]
    n = 4 + len(every)
    A2 = -HELD_STATE_DECAY * np.eye(n)
    A2[np.ix_(rows, rows)] = A
    B2 = np.zeros((n, B.shape[1]))
    B2[rows] = B
    C2 = np.zeros((C.shape[0], n))
    C2[:, rows] = C
    return A2, B2, C2, D


def feedforward(Aa, Bc, states, reference, carried=FEEDFORWARD_STATES[0]):
    """The model-following feedforward of `design_loop_shaping(..., model_following=True)`
    (module notes, step 6): the reference model and the cyclic that makes the design
    model follow it.

    Parameters
    ----------
    Aa : ndarray, shape (n, n)
        Design model with its inner loops closed [SI, rad].
    Bc : ndarray, shape (n, 2)
        Its cyclic columns (θ1c, θ1s) [per rad].
    states : sequence of str
        The design model's state names (p, q, φ, θ and `carried` among them).
    reference : tuple of ndarray
        `reference_model` (A_r, B_r, C_r, D_r): states (φ_r, φ̇_r, θ_r, θ̇_r).
    carried : tuple of str
        Design-model states kept besides p, q, φ, θ; the others are held at zero.

    Returns
    -------
    (A_F, B_F, C_F, D_F) : tuple of ndarray
        Input r (2, [rad]), outputs [u_ff (θ1c, θ1s) [rad]; y_ref (φ_r, θ_r) [rad]],
        states [x_r; x_f] (4 + len(carried)), x_f the `carried` states of the design
        model along the reference [SI].

    Raises
    ------
    AnalysisError
        If a state is missing.
    SynthesisError
        If the cyclic does not reach the roll and pitch accelerations independently, or
        reaches the attitudes directly (relative degree below 2).

    Notes
    -----
    Exact inversion of the kept model (A_s, B_s, C_s), y = C_s x = (φ, θ), relative
    degree 2 in each output: x = O⁺ z + N η with O = [C_s; C_s A_s], z = (y_r, ẏ_r),
    N an orthonormal basis of ker O; u_ff = (C_s A_s B_s)⁻¹ (ÿ_r − C_s A_s² x),
    η̇ = Nᵀ (A_s x + B_s u_ff). The eigenvalues of A_F's η block are the zero dynamics
    of the kept model; the caller checks them (`design_loop_shaping` by the rule of
    `FEEDFORWARD_STATES`).
    """
    import scipy.linalg

    S = list(states)
    for s in ("p", "q", "phi", "theta") + tuple(carried):
        if s not in S:
            raise AnalysisError(f"the design model lacks the state {s!r} the feedforward needs")
    Ar, Br, Cr, _ = reference
    keep = [S.index(s) for s in S if s in ("p", "q", "phi", "theta") or s in carried]
    As, Bs = Aa[np.ix_(keep, keep)], Bc[keep]
    Cs = np.eye(len(keep))[[keep.index(S.index("phi")), keep.index(S.index("theta"))]]
    CAB = Cs @ As @ Bs
    if np.abs(Cs @ Bs).max() > 1e-9 * np.abs(CAB).max():
        raise SynthesisError("the cyclic moves the attitudes directly: the feedforward needs relative degree 2")
    if np.linalg.cond(CAB) > 1e8:
        raise SynthesisError("the cyclic does not command the roll and pitch accelerations independently")
    O = np.vstack([Cs, Cs @ As])
    N = scipy.linalg.null_space(O)
    P = np.eye(4)[[0, 2, 1, 3]]  # (φ_r, φ̇_r, θ_r, θ̇_r) -> z = (φ_r, θ_r, φ̇_r, θ̇_r)
    X = np.linalg.pinv(O) @ P  # x = X x_r + N η
    M = np.linalg.inv(CAB)
    CA2 = Cs @ As @ As
    Fx, Fe, Fr = M @ (Ar[[1, 3]] - CA2 @ X), -M @ CA2 @ N, M @ Br[[1, 3]]
    ne = N.shape[1]
    A = np.block([[Ar, np.zeros((4, ne))], [N.T @ (As @ X + Bs @ Fx), N.T @ (As @ N + Bs @ Fe)]])
    B = np.vstack([Br, N.T @ Bs @ Fr])
    C = np.block([[Fx, Fe], [Cr, np.zeros((2, ne))]])
    D = np.vstack([Fr, np.zeros((2, 2))])
    # to the physical coordinates x_f = E_fᵀ x = E_fᵀ X x_r + E_fᵀ N η
    Ef = np.eye(len(keep))[[keep.index(S.index(s)) for s in carried]]
    T = np.block([[np.eye(4), np.zeros((4, ne))], [Ef @ X, Ef @ N]])
    if np.linalg.cond(T) > 1e10:
        raise SynthesisError(f"the states {tuple(carried)} do not parametrise the design model along the reference")
    Ti = np.linalg.inv(T)
    return T @ A @ Ti, T @ B, C @ Ti, D


def _feedback_part(controller, n_cmd: int):
    """The controller from the measurements alone (commands dropped), positive
    feedback u = K y."""
    import control

    return control.ss(controller.A, np.asarray(controller.B)[:, n_cmd:], controller.C,
                      np.asarray(controller.D)[:, n_cmd:])
