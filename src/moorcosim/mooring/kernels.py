"""Numba kernels of the lumped-mass line dynamics (thesis 3.2.3-3.2.5, 3.4, 4.3.6-4.3.8).

One internal time step h, nodes i = 0 (anchor) .. n-1 (fairlead), elements e = 0 .. n-2
(element e joins nodes e and e+1, tension T_e, unit vector t_e from node e to e+1).

Equation of motion of a free node (eq. 3.14-3.16, 4.49), in vector form:

    M_i a_i = T_i t_i - T_{i-1} t_{i-1} + f_i,
    M_i = (m + A_iso) I + A_n (I - tau tau^T) + A_t tau tau^T,

with tau the node tangent (mean of the adjacent element directions; the thesis averages the
direction angles, eq. 3.16-3.17), f_i the drag (eq. 3.9-3.12), weight in water, seabed friction
(eq. 3.13) and, at a dragging anchor, its resistance (eq. 3.48). The inverse B_i = M_i^-1 is
closed-form (eq. 3.19-3.21 written without angles):

    B = (I - tau tau^T)/(m + A_iso + A_n) + tau tau^T/(m + A_iso + A_t).

Houbolt's backward difference (eq. 3.36) a^{n+1} = (2 r^{n+1} - 5 r^n + 4 r^{n-1} - r^{n-2})/h^2
turns the equation into eq. 3.38, linear in the tensions:

    r_i^{n+1} = g_i + a_i T_i - b_i T_{i-1},
    g_i = 5/2 r^n - 2 r^{n-1} + 1/2 r^{n-2} + (h^2/2) B_i f_i,
    a_i = (h^2/2) B_i t_i,   b_i = (h^2/2) B_i t_{i-1}     (the thesis's R,O,S and P,H,Q).

The elastic length constraints (eq. 3.39) Psi_e = |r_{e+1} - r_e|^2 - l0_e^2 (1 + T_e/EA_e)^2 = 0
are solved for T by Newton's method; the Jacobian is tridiagonal (eq. 3.40-3.41):

    dPsi_e/dT_{e-1} = 2 d_e . b_e,
    dPsi_e/dT_e     = -2 d_e . (b_{e+1} + a_e) - 2 l0_e^2 (1 + T_e/EA_e)/EA_e,
    dPsi_e/dT_{e+1} = 2 d_e . a_{e+1},        d_e = r_{e+1} - r_e.

The coefficients a, b, g depend on the new positions (directions, velocities for drag); as in
the thesis they are evaluated at the current estimate ("tilde" values) and the pair (Newton on
T, re-evaluation of the coefficients) is repeated until the positions change by less than the
position tolerance. The first estimate is the quadratic extrapolation 3 r^n - 3 r^{n-1} + r^{n-2}.

Unilateral conditions are handled by active sets, decided after each converged solve:
 * seabed contact: a node below the seabed is put in contact and the step solved again; a node
   in contact moves only horizontally (its inverse mass is that of the horizontal 2x2 block,
   so the reaction is whatever keeps it on the seabed); it lifts off at the next step when that
   reaction turns negative;
 * slack elements (unless compression is allowed): an element whose tension comes out negative
   gets T = 0 and no length constraint; it is taut again once it is longer than l0;
 * dragging anchor: held while the horizontal pull is below the holding force of eq. 3.49; then
   a free node on the seabed with the anchor's mass and added mass, resisted by the anchor term
   of eq. 3.49 against its direction of motion and by D_A v (eq. 3.48); it stops when its
   velocity reverses.
"""

from __future__ import annotations

import math

from numba import njit

from ..environment.current import power_law_speed
from ..environment.ramp import ramp_factor
from .mesh import (
    EP_EA,
    EP_L0,
    EP_W,
    NP_AISO,
    NP_AN,
    NP_AT,
    NP_CDISO,
    NP_CDN,
    NP_CDT,
    NP_INV_MN,
    NP_INV_MT,
    NP_MASS,
    NP_WEIGHT,
)

# ---- params: float64 vector of settings (indices) ------------------------------------------
PA_DEPTH = 0
PA_CURRENT_SPEED = 1  # surface speed, m/s
PA_CURRENT_COS = 2  # cos/sin of the direction the current comes from
PA_CURRENT_SIN = 3
PA_RAMP_TIME = 4
PA_TOL = 5  # relative length residual of the constraints
PA_POS_TOL = 6  # m, fixed-point tolerance of the coefficient re-evaluation
PA_MAX_ITER = 7
PA_FRICTION_VELOCITY = 8
PA_PLANAR = 9  # 1.0: 2-D mode, motion only in the vertical plane with horizontal unit (ex, ey)
PA_PLANE_EX = 10
PA_PLANE_EY = 11
PA_ANCHOR_FIXED = 12
PA_ANCHOR_MASS = 13  # anchor mass + added mass, kg
PA_ANCHOR_DAMPING = 14  # D_A, N s/m
PA_ANCHOR_GRIP = 15  # W_A * lambda_a (weight in water times grip factor), N
PA_LAMBDA_C = 16
PA_ALLOW_COMPRESSION = 17
PA_MAX_REDO = 18  # re-solves of one step after active-set changes
PA_MAX_REACH = 19  # m: a fairlead farther than this from the anchor is an absurd input
N_PARAMS = 20

# ---- istate: int64 vector ------------------------------------------------------------------
# [0:nn] contact flags, [nn:nn+ne] slack flags, then IS_* at offset nn+ne
IS_ANCHOR_MOVING = 0
IS_LAST_ITER = 1
IS_STATUS = 2
IS_FAIL_ELEMENT = 3
N_ISTATE_EXTRA = 4

# ---- fstate: float64 vector ----------------------------------------------------------------
FS_TIME = 0
FS_RESIDUAL = 1
N_FSTATE = 2

# ---- out: float64 vector of outputs ---------------------------------------------------------
OUT_FX = 0  # force on the vessel at the fairlead, N
OUT_FY = 1
OUT_FZ = 2
OUT_T_FAIRLEAD = 3  # magnitude of that force, N
OUT_T_ANCHOR = 4  # tension of the element at the anchor, N
OUT_ANCHOR_X = 5
OUT_ANCHOR_Y = 6
OUT_LAID_LENGTH = 7  # unstretched length of elements with both nodes on the seabed, m
OUT_TOUCHDOWN_X = 8
OUT_TOUCHDOWN_Y = 9
OUT_ITERATIONS = 10  # Newton iterations of the hardest internal step of the last call
OUT_RESIDUAL = 11  # final relative constraint residual
OUT_HOLDING = 12  # anchor holding force P_A (eq. 3.49), N
OUT_ANCHOR_PULL = 13  # horizontal pull of the line on the anchor, N
N_OUT = 14

STATUS_OK = 0
STATUS_NO_CONVERGENCE = 1
STATUS_NOT_FINITE = 2
STATUS_BAD_INPUT = 3  # non-finite fairlead input, below the seabed, or out of reach

# ---- work arrays ---------------------------------------------------------------------------
# vec work (W3, shape (N_W3, nn, 3)) and scalar work (W1, shape (N_W1, nn))
W3_HIST = 0
W3_A = 1
W3_B = 2
W3_G = 3
W3_P = 4
W3_TE = 5  # element unit vectors (first ne rows)
W3_RN = 6  # current estimate of the new positions
W3_F = 7  # external force per node (drag, weight, friction)
W3_D = 8  # element vectors r_{e+1} - r_e of the last Newton pass
N_W3 = 9
W1_RHS = 0
W1_CP = 1
W1_DP = 2
W1_T = 3  # tension iterate
W1_CUR = 4  # current speed at each node
N_W1 = 5

# numpy error model: no zero-division checks in the hot loops; fastmath without the
# no-NaN/no-Inf assumptions, so that the NaN checks below still work.
JIT = {"cache": True, "error_model": "numpy",
       "fastmath": {"nsz", "arcp", "contract", "afn", "reassoc"}}

CONTACT_EPS = 1e-6  # m: a node counts as below the seabed when deeper than this
ANCHOR_SLIP_VELOCITY = 0.01  # m/s: the anchor's sliding resistance is full above this speed


@njit(**JIT, inline="always")
def _inv_mass(mn, mt, tx, ty, tz, mode, ex, ey, k, B):
    """Inverse of M = mn I + (mt - mn) tau tau^T (+ k I in the horizontal plane on the seabed,
    the implicit friction term) restricted to the allowed directions.

    mode 0: free in 3-D; 1: on the seabed (horizontal only); 2: planar (ex, ey, 0) and z;
    3: planar and on the seabed ((ex, ey, 0) only).
    """
    if mode == 0:
        c1 = 1.0 / mn
        c2 = 1.0 / mt - c1
        B[0, 0] = c1 + c2 * tx * tx
        B[0, 1] = c2 * tx * ty
        B[0, 2] = c2 * tx * tz
        B[1, 0] = B[0, 1]
        B[1, 1] = c1 + c2 * ty * ty
        B[1, 2] = c2 * ty * tz
        B[2, 0] = B[0, 2]
        B[2, 1] = B[1, 2]
        B[2, 2] = c1 + c2 * tz * tz
        return
    dm = mt - mn
    if mode == 1:
        # 2x2 block in x, y
        s00 = mn + k + dm * tx * tx
        s01 = dm * tx * ty
        s11 = mn + k + dm * ty * ty
        det = s00 * s11 - s01 * s01
        B[0, 0] = s11 / det
        B[0, 1] = -s01 / det
        B[1, 0] = -s01 / det
        B[1, 1] = s00 / det
        B[0, 2] = B[1, 2] = B[2, 0] = B[2, 1] = B[2, 2] = 0.0
        return
    th = tx * ex + ty * ey  # tau . q1 with q1 = (ex, ey, 0)
    if mode == 2:
        # q1 = (ex, ey, 0), q2 = (0, 0, 1)
        s00 = mn + dm * th * th
        s01 = dm * th * tz
        s11 = mn + dm * tz * tz
        det = s00 * s11 - s01 * s01
        i00 = s11 / det
        i01 = -s01 / det
        i11 = s00 / det
        B[0, 0] = i00 * ex * ex
        B[0, 1] = i00 * ex * ey
        B[1, 0] = B[0, 1]
        B[1, 1] = i00 * ey * ey
        B[0, 2] = i01 * ex
        B[1, 2] = i01 * ey
        B[2, 0] = B[0, 2]
        B[2, 1] = B[1, 2]
        B[2, 2] = i11
        return
    inv = 1.0 / (mn + k + dm * th * th)
    B[0, 0] = inv * ex * ex
    B[0, 1] = inv * ex * ey
    B[1, 0] = B[0, 1]
    B[1, 1] = inv * ey * ey
    B[0, 2] = B[1, 2] = B[2, 0] = B[2, 1] = B[2, 2] = 0.0


@njit(**JIT)
def _laid(istate, elem):
    """Laid part, contiguous from the anchor: (unstretched length, weight in water, last node)."""
    ne = elem.shape[0]
    length = 0.0
    weight = 0.0
    td = 0
    for e in range(ne):
        if (e == 0 or istate[e] == 1) and istate[e + 1] == 1:
            length += elem[e, EP_L0]
            weight += elem[e, EP_W] * elem[e, EP_L0]
            td = e + 1
        else:
            break
    return length, weight, td


@njit(**JIT)
def _coefficients(h, t_new, pf, R0, R1, R2, RN, Tt, CUR, node, elem, params, istate, fstate,
                  A, Bc, G, HIST, TE, F, Bm):
    """Evaluate a_i, b_i, g_i (see the module docstring) at the estimate RN.

    CUR holds the current speed at each node (eq. 3.7), evaluated once per step at r^n.
    """
    nn = RN.shape[0]
    ne = nn - 1
    c = 0.5 * h * h
    c11 = 11.0 * h / 12.0
    depth = params[PA_DEPTH]
    zbed = -depth
    ramp = ramp_factor(t_new, params[PA_RAMP_TIME])
    vsurf = params[PA_CURRENT_SPEED] * ramp
    ccos = params[PA_CURRENT_COS]
    csin = params[PA_CURRENT_SIN]
    vfric = params[PA_FRICTION_VELOCITY]
    lam_c = params[PA_LAMBDA_C]
    planar = params[PA_PLANAR] > 0.5
    ex = params[PA_PLANE_EX]
    ey = params[PA_PLANE_EY]
    anchor_free = params[PA_ANCHOR_FIXED] < 0.5 and istate[nn + ne + IS_ANCHOR_MOVING] == 1
    inv6h = 1.0 / (6.0 * h)

    for e in range(ne):
        dx = RN[e + 1, 0] - RN[e, 0]
        dy = RN[e + 1, 1] - RN[e, 1]
        dz = RN[e + 1, 2] - RN[e, 2]
        inv = 1.0 / math.sqrt(dx * dx + dy * dy + dz * dz)
        TE[e, 0] = dx * inv
        TE[e, 1] = dy * inv
        TE[e, 2] = dz * inv

    for i in range(nn):
        prescribed = (i == nn - 1) or (i == 0 and not anchor_free)
        if prescribed:
            for k in range(3):
                A[i, k] = 0.0
                Bc[i, k] = 0.0
            if i == nn - 1:
                for k in range(3):
                    G[i, k] = pf[k]
            else:
                for k in range(3):
                    G[i, k] = R0[i, k]
            continue
        # node tangent
        if i == 0:
            tx, ty, tz = TE[0, 0], TE[0, 1], TE[0, 2]
        else:
            tx = TE[i - 1, 0] + TE[i, 0]
            ty = TE[i - 1, 1] + TE[i, 1]
            tz = TE[i - 1, 2] + TE[i, 2]
            nrm = math.sqrt(tx * tx + ty * ty + tz * tz)
            if nrm > 1e-12:
                tx /= nrm
                ty /= nrm
                tz /= nrm
            else:
                tx, ty, tz = TE[i, 0], TE[i, 1], TE[i, 2]
        # Houbolt velocity (eq. 3.36) at the estimate
        vx = (11.0 * RN[i, 0] - 18.0 * R0[i, 0] + 9.0 * R1[i, 0] - 2.0 * R2[i, 0]) * inv6h
        vy = (11.0 * RN[i, 1] - 18.0 * R0[i, 1] + 9.0 * R1[i, 1] - 2.0 * R2[i, 1]) * inv6h
        vz = (11.0 * RN[i, 2] - 18.0 * R0[i, 2] + 9.0 * R1[i, 2] - 2.0 * R2[i, 2]) * inv6h
        contact = istate[i] == 1 or i == 0
        if contact:
            vz = 0.0  # on the seabed (eq. 3.13: z-velocity treated as zero)
        # relative velocity to the current (eq. 3.7-3.8, 3.12)
        ux, uy, uz = vx, vy, vz
        if vsurf != 0.0:
            sp = CUR[i]
            ux += sp * ccos
            uy += sp * csin
        ut = ux * tx + uy * ty + uz * tz
        unx = ux - ut * tx
        uny = uy - ut * ty
        unz = uz - ut * tz
        un = math.sqrt(unx * unx + uny * uny + unz * unz)
        cdn = node[i, NP_CDN] * un
        cdt = node[i, NP_CDT] * abs(ut)
        fx = -cdn * unx - cdt * ut * tx
        fy = -cdn * uny - cdt * ut * ty
        fz = -cdn * unz - cdt * ut * tz - node[i, NP_WEIGHT]
        ciso = node[i, NP_CDISO]
        if ciso != 0.0:
            um = math.sqrt(ux * ux + uy * uy + uz * uz)
            fx -= ciso * um * ux
            fy -= ciso * um * uy
            fz -= ciso * um * uz
        mass = node[i, NP_MASS] + node[i, NP_AISO]
        kf = 0.0
        if contact:
            # seabed friction (eq. 3.13) as Coulomb friction: lambda_c times the seabed reaction
            # (the node's weight where the line lies flat, fading to zero at lift-off),
            # regularised below vfric, f = -c v_h with c = lambda_c R / max(|v_h|, vfric).
            # Implicit: with Houbolt's v = 11/(6h) (r^{n+1} - Q), the term moves into the
            # horizontal mass as k = 11 h c / 12 (docs/mooring.md).
            fzt = fz
            if i < nn - 1:
                fzt += Tt[i] * TE[i, 2]
            if i > 0:
                fzt -= Tt[i - 1] * TE[i - 1, 2]
            vh = math.sqrt(vx * vx + vy * vy)
            kf = c11 * lam_c * max(-fzt, 0.0) / max(vh, vfric)
        if i == 0:
            # dragging anchor (eq. 3.48): the holding force P_A of eq. 3.49 resists its motion
            # as Coulomb friction regularised below ANCHOR_SLIP_VELOCITY, and D_A as damping;
            # both implicit like the line's friction (no stored direction: it follows v)
            mass += params[PA_ANCHOR_MASS]
            kappa = math.degrees(math.asin(min(max(TE[0, 2], 0.0), 1.0)))
            _, laid_w, _ = _laid(istate, elem)
            pa = (params[PA_ANCHOR_GRIP] * math.exp(-0.05 * kappa)
                  + params[PA_LAMBDA_C] * laid_w)
            vh = math.sqrt(vx * vx + vy * vy)
            kf += c11 * (pa / max(vh, ANCHOR_SLIP_VELOCITY) + params[PA_ANCHOR_DAMPING])
        F[i, 0] = fx
        F[i, 1] = fy
        F[i, 2] = fz
        mn = mass + node[i, NP_AN]
        mt = mass + node[i, NP_AT]
        last = i == nn - 1
        if not contact and not planar:
            # closed form B v = v/mn + (1/mt - 1/mn) tau (tau . v); the inverse masses of a
            # free line node are constants of the mesh (the anchor node is always in contact)
            c1 = c * node[i, NP_INV_MN]
            c2 = c * node[i, NP_INV_MT] - c1
            s = c2 * (tx * fx + ty * fy + tz * fz)
            G[i, 0] = HIST[i, 0] + c1 * fx + s * tx
            G[i, 1] = HIST[i, 1] + c1 * fy + s * ty
            G[i, 2] = HIST[i, 2] + c1 * fz + s * tz
            if last:
                A[i, 0] = A[i, 1] = A[i, 2] = 0.0
            else:
                s = c2 * (tx * TE[i, 0] + ty * TE[i, 1] + tz * TE[i, 2])
                A[i, 0] = c1 * TE[i, 0] + s * tx
                A[i, 1] = c1 * TE[i, 1] + s * ty
                A[i, 2] = c1 * TE[i, 2] + s * tz
            if i == 0:
                Bc[i, 0] = Bc[i, 1] = Bc[i, 2] = 0.0
            else:
                s = c2 * (tx * TE[i - 1, 0] + ty * TE[i - 1, 1] + tz * TE[i - 1, 2])
                Bc[i, 0] = c1 * TE[i - 1, 0] + s * tx
                Bc[i, 1] = c1 * TE[i - 1, 1] + s * ty
                Bc[i, 2] = c1 * TE[i - 1, 2] + s * tz
            continue
        if contact and not planar:
            # horizontal block S = (mn + k) I + (mt - mn) tau_h tau_h^T, by Sherman-Morrison:
            # S^-1 v = v/m1 - d tau_h (tau_h . v), m1 = mn + k,
            # d = (mt - mn) / (m1 (m1 + (mt - mn) |tau_h|^2))
            m1 = mn + kf
            dmn = mt - mn
            dd = dmn / (m1 * (m1 + dmn * (tx * tx + ty * ty)))
            ic = 1.0 / m1
            qx = qy = 0.0
            if kf != 0.0:
                qx = kf * ((18.0 * R0[i, 0] - 9.0 * R1[i, 0] + 2.0 * R2[i, 0]) / 11.0
                           - HIST[i, 0])
                qy = kf * ((18.0 * R0[i, 1] - 9.0 * R1[i, 1] + 2.0 * R2[i, 1]) / 11.0
                           - HIST[i, 1])
            vx_ = c * fx + qx
            vy_ = c * fy + qy
            s = dd * (tx * vx_ + ty * vy_)
            G[i, 0] = HIST[i, 0] + ic * vx_ - s * tx
            G[i, 1] = HIST[i, 1] + ic * vy_ - s * ty
            G[i, 2] = zbed
            if last:
                A[i, 0] = A[i, 1] = A[i, 2] = 0.0
            else:
                s = dd * (tx * TE[i, 0] + ty * TE[i, 1])
                A[i, 0] = c * (ic * TE[i, 0] - s * tx)
                A[i, 1] = c * (ic * TE[i, 1] - s * ty)
                A[i, 2] = 0.0
            if i == 0:
                Bc[i, 0] = Bc[i, 1] = Bc[i, 2] = 0.0
            else:
                s = dd * (tx * TE[i - 1, 0] + ty * TE[i - 1, 1])
                Bc[i, 0] = c * (ic * TE[i - 1, 0] - s * tx)
                Bc[i, 1] = c * (ic * TE[i - 1, 1] - s * ty)
                Bc[i, 2] = 0.0
            continue
        mode = (1 if contact else 0) + (2 if planar else 0)
        _inv_mass(mn, mt, tx, ty, tz, mode, ex, ey, kf, Bm)
        # implicit friction: g = hist + k B (Q - hist) + (h^2/2) B f, Q = (18 r^n - 9 r^{n-1}
        # + 2 r^{n-2}) / 11 (zero when not on the seabed)
        qx = qy = 0.0
        if kf != 0.0:
            qx = kf * ((18.0 * R0[i, 0] - 9.0 * R1[i, 0] + 2.0 * R2[i, 0]) / 11.0 - HIST[i, 0])
            qy = kf * ((18.0 * R0[i, 1] - 9.0 * R1[i, 1] + 2.0 * R2[i, 1]) / 11.0 - HIST[i, 1])
        for k in range(3):
            bf = Bm[k, 0] * (c * fx + qx) + Bm[k, 1] * (c * fy + qy) + Bm[k, 2] * c * fz
            G[i, k] = HIST[i, k] + bf
            if not last:
                A[i, k] = c * (Bm[k, 0] * TE[i, 0] + Bm[k, 1] * TE[i, 1] + Bm[k, 2] * TE[i, 2])
            else:
                A[i, k] = 0.0
            if i > 0:
                Bc[i, k] = c * (Bm[k, 0] * TE[i - 1, 0] + Bm[k, 1] * TE[i - 1, 1]
                                + Bm[k, 2] * TE[i - 1, 2])
            else:
                Bc[i, k] = 0.0
        if contact:
            G[i, 2] = zbed


@njit(**JIT)
def _positions(A, Bc, G, T, P):
    """r_i = g_i + a_i T_i - b_i T_{i-1} (eq. 3.38)."""
    nn = P.shape[0]
    for i in range(nn):
        ti = T[i] if i < nn - 1 else 0.0
        tm = T[i - 1] if i > 0 else 0.0
        for k in range(3):
            P[i, k] = G[i, k] + A[i, k] * ti - Bc[i, k] * tm


@njit(**JIT)
def _newton(A, Bc, G, T, P, elem, slack, tol, max_iter, W1, D):
    """Newton iteration on the tensions with frozen coefficients (eq. 3.39-3.41).

    Each pass computes the positions and the constraint residuals; only when another iteration
    is needed are the tridiagonal Jacobian rows formed, fused with the forward sweep of the
    Thomas algorithm. Returns (iterations, final relative residual, worst element).
    """
    ne = elem.shape[0]
    rhs = W1[W1_RHS]
    cp = W1[W1_CP]
    dp = W1[W1_DP]
    it = 0
    while True:
        _positions(A, Bc, G, T, P)
        res = 0.0
        worst = 0
        for e in range(ne):
            if slack[e] == 1:
                rhs[e] = -T[e]
                r = abs(T[e]) / elem[e, EP_EA]
            else:
                dx = P[e + 1, 0] - P[e, 0]
                dy = P[e + 1, 1] - P[e, 1]
                dz = P[e + 1, 2] - P[e, 2]
                D[e, 0] = dx
                D[e, 1] = dy
                D[e, 2] = dz
                l0 = elem[e, EP_L0]
                stretch = 1.0 + T[e] / elem[e, EP_EA]
                psi = dx * dx + dy * dy + dz * dz - l0 * l0 * stretch * stretch
                rhs[e] = -psi
                r = abs(psi) / (2.0 * l0 * l0)
            if r > res or r != r:
                res = r
                worst = e
        if res < tol or it >= max_iter or res != res:
            return it, res, worst
        # Jacobian rows (eq. 3.40) and the forward sweep of the Thomas algorithm together
        cprev = 0.0
        dprev = 0.0
        for e in range(ne):
            if slack[e] == 1:
                lo = 0.0
                di = 1.0
                up = 0.0
            else:
                dx = D[e, 0]
                dy = D[e, 1]
                dz = D[e, 2]
                l0 = elem[e, EP_L0]
                ea = elem[e, EP_EA]
                lo = 2.0 * (dx * Bc[e, 0] + dy * Bc[e, 1] + dz * Bc[e, 2]) if e > 0 else 0.0
                di = (-2.0 * (dx * (Bc[e + 1, 0] + A[e, 0]) + dy * (Bc[e + 1, 1] + A[e, 1])
                              + dz * (Bc[e + 1, 2] + A[e, 2]))
                      - 2.0 * l0 * l0 * (1.0 + T[e] / ea) / ea)
                up = (2.0 * (dx * A[e + 1, 0] + dy * A[e + 1, 1] + dz * A[e + 1, 2])
                      if e < ne - 1 else 0.0)
            m = di - lo * cprev
            cprev = up / m
            dprev = (rhs[e] - lo * dprev) / m
            cp[e] = cprev
            dp[e] = dprev
        dT = dp[ne - 1]
        T[ne - 1] += dT
        for e in range(ne - 2, -1, -1):
            dT = dp[e] - cp[e] * dT
            T[e] += dT
        it += 1


@njit(**JIT)
def _solve_step(h, t_new, pf, X, T, node, elem, params, istate, fstate, W3, W1, Bm):
    """Solve one internal step; on success the new positions are in W3[W3_P], tensions in T.

    Returns (status, Newton iterations, residual, worst element).
    """
    R0 = X[0]
    R1 = X[1]
    R2 = X[2]
    nn = R0.shape[0]
    ne = nn - 1
    HIST = W3[W3_HIST]
    A = W3[W3_A]
    Bc = W3[W3_B]
    G = W3[W3_G]
    P = W3[W3_P]
    TE = W3[W3_TE]
    RN = W3[W3_RN]
    F = W3[W3_F]
    Tt = W1[W1_T]
    CUR = W1[W1_CUR]
    slack = istate[nn:nn + ne]
    zbed = -params[PA_DEPTH]
    tol = params[PA_TOL]
    pos_tol = params[PA_POS_TOL]
    max_iter = int(params[PA_MAX_ITER])
    allow_comp = params[PA_ALLOW_COMPRESSION] > 0.5
    total_it = 0
    res = 0.0
    worst = 0
    # first estimate: quadratic extrapolation of the positions, the last step's tensions
    for i in range(nn):
        for k in range(3):
            HIST[i, k] = 2.5 * R0[i, k] - 2.0 * R1[i, k] + 0.5 * R2[i, k]
            RN[i, k] = 3.0 * R0[i, k] - 3.0 * R1[i, k] + R2[i, k]
        if istate[i] == 1:
            RN[i, 2] = zbed
    for k in range(3):
        RN[nn - 1, k] = pf[k]
    for e in range(ne):
        Tt[e] = T[e]
    vsurf = params[PA_CURRENT_SPEED] * ramp_factor(t_new, params[PA_RAMP_TIME])
    if vsurf != 0.0:
        for i in range(nn):
            CUR[i] = power_law_speed(R0[i, 2], params[PA_DEPTH], vsurf)
    for _redo in range(int(params[PA_MAX_REDO]) + 1):
        # a re-solve after an active-set change starts from the last iterate (RN = P, the
        # tensions of the last pass, slack ones zero): it is close, Newton needs few passes
        n_eval = 0
        while True:
            _coefficients(h, t_new, pf, R0, R1, R2, RN, Tt, CUR, node, elem, params, istate,
                          fstate,
                          A, Bc, G, HIST, TE, F, Bm)
            n_eval += 1
            it, res, worst = _newton(A, Bc, G, Tt, P, elem, slack, tol, max_iter - total_it,
                                     W1, W3[W3_D])
            total_it += it
            if res != res:
                return STATUS_NOT_FINITE, total_it, res, worst
            if res >= tol:
                return STATUS_NO_CONVERGENCE, total_it, res, worst
            dmax = 0.0
            for i in range(nn):
                for k in range(3):
                    d = abs(P[i, k] - RN[i, k])
                    if d > dmax:
                        dmax = d
                    RN[i, k] = P[i, k]
            if dmax < pos_tol:
                break
            if n_eval >= max_iter:
                return STATUS_NO_CONVERGENCE, total_it, dmax, worst
        # active-set changes that require solving this step again
        changed = False
        for i in range(1, nn - 1):
            if istate[i] == 0 and P[i, 2] < zbed - CONTACT_EPS:
                # lands: from now on only its horizontal motion is free; its history is left
                # as it is (snapping it to the seabed would jolt the stiff elements)
                istate[i] = 1
                RN[i, 2] = zbed
                changed = True
        if not allow_comp:
            for e in range(ne):
                if slack[e] == 0 and Tt[e] < 0.0:
                    slack[e] = 1
                    laid = (e == 0 or istate[e] == 1) and istate[e + 1] == 1
                    if not laid:
                        Tt[e] = 0.0
                        changed = True
                    # an element lying on the seabed goes slack from the next step, without a
                    # re-solve: its one-step compression is held by the seabed friction, and
                    # laid chain pushed along the seabed would otherwise flip slack/taut and
                    # re-solve at most steps (docs/mooring.md, "Slack elements")
        if not changed:
            for e in range(ne):
                T[e] = max(Tt[e], 0.0) if slack[e] == 1 else Tt[e]
            return STATUS_OK, total_it, res, worst
    return STATUS_NO_CONVERGENCE, total_it, res, worst


@njit(**JIT)
def _update_active_sets(P, T, node, elem, params, istate, fstate, W3):
    """After an accepted step: lift-off, slack -> taut, anchor break-out.

    Returns (holding force P_A of eq. 3.49, horizontal pull on the anchor).
    """
    nn = P.shape[0]
    ne = nn - 1
    F = W3[W3_F]
    TE = W3[W3_TE]
    # lift-off when the net vertical force on a contact node points up (the seabed would pull)
    for i in range(1, nn - 1):
        if istate[i] == 1:
            fz = T[i] * TE[i, 2] - T[i - 1] * TE[i - 1, 2] + F[i, 2]
            if fz > 0.0:
                istate[i] = 0
    for e in range(ne):
        if istate[nn + e] == 1:
            dx = P[e + 1, 0] - P[e, 0]
            dy = P[e + 1, 1] - P[e, 1]
            dz = P[e + 1, 2] - P[e, 2]
            if dx * dx + dy * dy + dz * dz > elem[e, EP_L0] ** 2:
                istate[nn + e] = 0
    dx = P[1, 0] - P[0, 0]
    dy = P[1, 1] - P[0, 1]
    dz = P[1, 2] - P[0, 2]
    length = math.sqrt(dx * dx + dy * dy + dz * dz)
    px = T[0] * dx / length
    py = T[0] * dy / length
    pull = math.sqrt(px * px + py * py)
    kappa = math.degrees(math.asin(min(max(dz / length, 0.0), 1.0)))
    _, laid_w, _ = _laid(istate, elem)
    holding = (params[PA_ANCHOR_GRIP] * math.exp(-0.05 * kappa)
               + params[PA_LAMBDA_C] * laid_w)
    if (params[PA_ANCHOR_FIXED] < 0.5 and istate[nn + ne + IS_ANCHOR_MOVING] == 0
            and pull > holding):
        istate[nn + ne + IS_ANCHOR_MOVING] = 1
    return holding, pull


@njit(**JIT)
def advance(nsub, h, pos, vel, X, T, node, elem, params, istate, fstate, W3, W1, Bm, pf, out):
    """Advance the line by ``nsub`` internal steps of length h.

    The fairlead follows pos + vel * (tau - t) (first-order hold, DESIGN.md). State X has
    shape (3, n, 3): positions at the last three time levels (newest first). Returns a status
    code; on failure the state is that of the last accepted internal step.
    """
    nn = X.shape[1]
    ne = nn - 1
    P = W3[W3_P]
    max_it = 0
    t0 = fstate[FS_TIME]
    zbed = -params[PA_DEPTH]
    for k in range(3):
        if not (math.isfinite(pos[k]) and math.isfinite(vel[k])):
            istate[nn + ne + IS_STATUS] = STATUS_BAD_INPUT
            return STATUS_BAD_INPUT
    reach = params[PA_MAX_REACH]
    for tau in (0.0, nsub * h):
        dx = pos[0] + vel[0] * tau - X[0, 0, 0]
        dy = pos[1] + vel[1] * tau - X[0, 0, 1]
        z = pos[2] + vel[2] * tau
        if z <= zbed or dx * dx + dy * dy + (z - zbed) ** 2 > reach * reach:
            istate[nn + ne + IS_STATUS] = STATUS_BAD_INPUT
            return STATUS_BAD_INPUT
    holding = 0.0
    pull = 0.0
    for s in range(nsub):
        tau = (s + 1) * h
        for k in range(3):
            pf[k] = pos[k] + vel[k] * tau
        status, it, res, worst = _solve_step(h, t0 + tau, pf, X, T, node, elem, params,
                                             istate, fstate, W3, W1, Bm)
        if it > max_it:
            max_it = it
        fstate[FS_RESIDUAL] = res
        if status != STATUS_OK:
            istate[nn + ne + IS_STATUS] = status
            istate[nn + ne + IS_FAIL_ELEMENT] = worst
            istate[nn + ne + IS_LAST_ITER] = it
            out[OUT_RESIDUAL] = res
            fstate[FS_TIME] = t0 + s * h
            return status
        holding, pull = _update_active_sets(P, T, node, elem, params, istate, fstate, W3)
        for i in range(nn):
            for k in range(3):
                X[2, i, k] = X[1, i, k]
                X[1, i, k] = X[0, i, k]
                X[0, i, k] = P[i, k]
        if istate[nn + ne + IS_ANCHOR_MOVING] == 1 and pull <= holding:
            # second-order backward difference of the three stored levels
            vx = (3.0 * X[0, 0, 0] - 4.0 * X[1, 0, 0] + X[2, 0, 0]) / (2.0 * h)
            vy = (3.0 * X[0, 0, 1] - 4.0 * X[1, 0, 1] + X[2, 0, 1]) / (2.0 * h)
            if vx * vx + vy * vy < ANCHOR_SLIP_VELOCITY ** 2:
                # slow, and the pull no longer breaks it out: it holds again (at rest)
                istate[nn + ne + IS_ANCHOR_MOVING] = 0
                for k in range(3):
                    X[1, 0, k] = X[0, 0, k]
                    X[2, 0, k] = X[0, 0, k]
    fstate[FS_TIME] = t0 + nsub * h
    istate[nn + ne + IS_STATUS] = STATUS_OK
    istate[nn + ne + IS_LAST_ITER] = max_it
    outputs(vel, X, T, node, elem, params, istate, fstate, out)
    out[OUT_ITERATIONS] = max_it
    out[OUT_RESIDUAL] = fstate[FS_RESIDUAL]
    out[OUT_HOLDING] = holding
    out[OUT_ANCHOR_PULL] = pull
    return STATUS_OK


@njit(**JIT)
def outputs(vf, X, T, node, elem, params, istate, fstate, out):
    """Force on the vessel, tensions, anchor, laid length (from the newest positions).

    The force on the vessel is the top element's tension toward the line plus the weight and
    drag of the half element lumped at the fairlead node (its inertia is left out: a few
    tonnes against a vessel of 10^8 kg; docs/mooring.md).
    """
    R = X[0]
    nn = R.shape[0]
    ne = nn - 1
    dx = R[nn - 2, 0] - R[nn - 1, 0]
    dy = R[nn - 2, 1] - R[nn - 1, 1]
    dz = R[nn - 2, 2] - R[nn - 1, 2]
    inv = 1.0 / math.sqrt(dx * dx + dy * dy + dz * dz)
    tx, ty, tz = dx * inv, dy * inv, dz * inv
    Tn = T[ne - 1]
    fx = Tn * tx
    fy = Tn * ty
    fz = Tn * tz - node[nn - 1, NP_WEIGHT]
    sp = power_law_speed(R[nn - 1, 2], params[PA_DEPTH], params[PA_CURRENT_SPEED]
                         * ramp_factor(fstate[FS_TIME], params[PA_RAMP_TIME]))
    ux = vf[0] + sp * params[PA_CURRENT_COS]
    uy = vf[1] + sp * params[PA_CURRENT_SIN]
    uz = vf[2]
    ut = ux * tx + uy * ty + uz * tz
    unx = ux - ut * tx
    uny = uy - ut * ty
    unz = uz - ut * tz
    un = math.sqrt(unx * unx + uny * uny + unz * unz)
    cdn = node[nn - 1, NP_CDN] * un
    cdt = node[nn - 1, NP_CDT] * abs(ut)
    fx -= cdn * unx + cdt * ut * tx
    fy -= cdn * uny + cdt * ut * ty
    fz -= cdn * unz + cdt * ut * tz
    if params[PA_PLANAR] > 0.5:
        fh = fx * params[PA_PLANE_EX] + fy * params[PA_PLANE_EY]
        fx = fh * params[PA_PLANE_EX]
        fy = fh * params[PA_PLANE_EY]
    out[OUT_FX] = fx
    out[OUT_FY] = fy
    out[OUT_FZ] = fz
    out[OUT_T_FAIRLEAD] = math.sqrt(fx * fx + fy * fy + fz * fz)
    out[OUT_T_ANCHOR] = T[0]
    out[OUT_ANCHOR_X] = R[0, 0]
    out[OUT_ANCHOR_Y] = R[0, 1]
    laid, _, td = _laid(istate, elem)
    out[OUT_LAID_LENGTH] = laid
    out[OUT_TOUCHDOWN_X] = R[td, 0]
    out[OUT_TOUCHDOWN_Y] = R[td, 1]
