"""Wind forces by Fujiwara et al. (1998), thesis 2.5.2, eq. 2.117-2.124.

Coefficients: Fujiwara, Ueno and Nimura (1998), as the thesis's Table 2.3 gives them where our
copy of it is legible (its OCR duplicates columns 4 and 5 of several rows); the rest
cross-checked against an independent public implementation of the paper (docs/vessel.md,
3.2); regressors in the order of eq. 2.122-2.124.

Apparent wind (eq. 2.117-2.118, re-derived in the project frame): the wind comes FROM the
earth direction nu, so the air moves with -V_W (cos nu, sin nu). The "coming-from" vector of
the apparent wind in the body frame is c = (u + V_W cos(nu - psi), v + V_W sin(nu - psi)),
V = |c| and the relative wind angle gamma = atan2(c_y, c_x): 0 = from the bow, +90 deg = from
port. (The seed's eq. 2.118 prints sqrt(V_x^2 - V_y^2): a typo for the sum.)

Sign mapping: a side wind pushes the hull to leeward, and Fujiwara's C_Y(90 deg) > 0, so
Fujiwara's angle and lateral axis point to opposite sides; for a right-handed frame this fixes

    X_W = q A_T C_X(gamma),  Y_W = -q A_L C_Y(gamma),  N_WM = -q A_L L_oa C_N(gamma),

with q = rho_a V^2 / 2, N_WM about midship, and N_W = N_WM - Y_W x_G (eq. 2.120; x_G = MG is
the distance of G forward of midship).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

FUJIWARA_1998 = {
    "x0": (-0.330, 0.293, 0.0193, 0.682),
    "x1": (-1.353, 1.700, 2.870, -0.463, -0.570, -6.640, -0.0123, 0.0202),
    "x3": (0.830, -0.413, -0.0827, -0.563, 0.804, -5.670, 0.0401, -0.132),
    "x5": (0.0372, -0.0075, -0.103, 0.0921),
    "y1": (0.684, 0.717, -3.220, 0.0281, 0.0661, 0.298),
    "y3": (-0.400, 0.282, 0.307, 0.0519, 0.0526, -0.0814, 0.0582),
    "y5": (0.122, -0.166, -0.0054, -0.0481, -0.0136, 0.0864, -0.0297),
    "n1": (0.299, 1.710, 0.183, -1.090, -0.0442, -0.289, 4.240, -0.0646, 0.0306),
    "n2": (0.117, 0.123, -0.323, 0.0041, -0.166, -0.0109, 0.174, 0.214, -1.060),
    "n3": (0.0230, 0.0385, -0.0339, 0.0023),
}
"""Fujiwara et al. (1998) regression coefficients (thesis Table 2.3; see the module docstring).

n3[1] = +0.0385 follows the independent implementation the coefficients were checked against;
our copy of the thesis prints -0.0385 (unresolved; the term is about 1 % of N3 for ESSO OSAKA).
"""

COEFFICIENT_NAMES = ("X0", "X1", "X3", "X5", "Y1", "Y3", "Y5", "N1", "N2", "N3")


def fujiwara_regressors(L_oa: float, B: float, A_T: float, A_L: float, A_OD: float,
                        C: float, C_BR: float, H_BR: float, H_C: float) -> dict[str, list[float]]:
    """The regressor vectors of eq. 2.122-2.124 (first entry 1, the constant term)."""
    L = L_oa
    return {
        "x0": [1.0, B * H_BR / A_T, C / H_C, A_OD / L**2],
        "x1": [1.0, A_L / (L * B), L * H_C / A_L, L * H_BR / A_L, A_OD / A_L, A_T / (L * B),
               L**2 / A_T, L / H_C],
        "x3": [1.0, A_L / (L * H_BR), A_L / A_T, L * H_C / A_L, A_OD / A_L, A_OD / L**2,
               C / H_C, C_BR / L],
        "x5": [1.0, A_L / A_OD, C_BR / L, A_L / (L * B)],
        "y1": [1.0, C_BR / L, C / L, A_L / A_OD, C / H_C, A_T / (B * H_BR)],
        "y3": [1.0, A_L / (L * B), L * H_C / A_L, C_BR / L, B / H_BR, A_OD / A_L,
               A_T / (B * H_BR)],
        "y5": [1.0, A_L / (L * B), L / H_BR, C_BR / L, B**2 / A_T, C / L, L * H_C / A_L],
        "n1": [1.0, C / L, L * H_C / A_L, A_T / A_L, C / H_C, A_L / (L * B), A_T / L**2,
               B**2 / A_T, C_BR / L],
        "n2": [1.0, C_BR / L, C / L, A_L / A_OD, A_T / B**2, L / H_BR, A_T / (B * H_BR),
               A_L / (L * B), A_L / L**2],
        "n3": [1.0, C_BR / L, A_T / (B * H_BR), A_L / A_T],
    }


def fujiwara_coefficients(L_oa: float, B: float, A_T: float, A_L: float, A_OD: float,
                          C: float, C_BR: float, H_BR: float, H_C: float,
                          table: dict | None = None) -> np.ndarray:
    """X0, X1, X3, X5, Y1, Y3, Y5, N1, N2, N3 (eq. 2.122-2.124) for one ship."""
    coef = FUJIWARA_1998 if table is None else table
    reg = fujiwara_regressors(L_oa, B, A_T, A_L, A_OD, C, C_BR, H_BR, H_C)
    out = []
    for key in ("x0", "x1", "x3", "x5", "y1", "y3", "y5", "n1", "n2", "n3"):
        c, r = coef[key], reg[key]
        if len(c) != len(r):
            raise ValueError(f"Fujiwara row {key}: {len(c)} coefficients for {len(r)} regressors")
        out.append(float(np.dot(c, r)))
    return np.array(out)


@njit(cache=True)
def wind_coefficients(gamma: float, k: np.ndarray) -> tuple[float, float, float]:
    """C_X, C_Y, C_N of eq. 2.121 at relative wind angle gamma (rad, 0 = from the bow)."""
    cx = k[0] + k[1] * math.cos(gamma) + k[2] * math.cos(3 * gamma) + k[3] * math.cos(5 * gamma)
    cy = k[4] * math.sin(gamma) + k[5] * math.sin(3 * gamma) + k[6] * math.sin(5 * gamma)
    cn = k[7] * math.sin(gamma) + k[8] * math.sin(2 * gamma) + k[9] * math.sin(3 * gamma)
    return cx, cy, cn


@njit(cache=True)
def wind_force(u: float, v: float, psi: float, speed: float, dir_from: float, k: np.ndarray,
               q_AT: float, q_AL: float, L_oa: float, x_G: float) -> tuple[float, float, float]:
    """X_W, Y_W, N_W about G (N, N m), eq. 2.117-2.120 in the project frame.

    ``q_AT`` = rho_a A_T / 2 and ``q_AL`` = rho_a A_L / 2; ``speed``, ``dir_from``: true wind
    speed (m/s) and the earth direction it comes from (rad).
    """
    cx_ = u + speed * math.cos(dir_from - psi)
    cy_ = v + speed * math.sin(dir_from - psi)
    V2 = cx_ * cx_ + cy_ * cy_
    if V2 == 0.0:
        return 0.0, 0.0, 0.0
    gamma = math.atan2(cy_, cx_)
    CX, CY, CN = wind_coefficients(gamma, k)
    X = q_AT * V2 * CX
    Y = -q_AL * V2 * CY
    N = -q_AL * L_oa * V2 * CN - Y * x_G
    return X, Y, N
