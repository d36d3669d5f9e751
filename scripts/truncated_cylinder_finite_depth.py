"""Heave added mass and damping of a truncated vertical cylinder in water of finite depth
by the matched eigenfunction expansion (Yeung 1981, "Added mass and damping of a vertical
cylinder in finite-depth waters", Appl. Ocean Res. 3), an independent reference for the
finite-depth BEM (tests/bem.rs). exp(-iwt), unit heave velocity, z up, bed at z = -h.

Inner region r < a, -h < z < -T (gap d = h - T):
    phi = ((z+h)^2 - r^2/2)/(2d) + sum_n alpha_n I0(l_n r)/I0(l_n a) cos(l_n (z+h)),  l_n = n pi/d
Outer region r > a:
    phi = beta_0 H0(k0 r)/H0(k0 a) Z_0(z) + sum_m beta_m K0(k_m r)/K0(k_m a) Z_m(z)
with Z_m orthonormal on [-h, 0]. Continuity of phi on r = a, -h < z < -T (projected on the
cosines) and of d phi/dr on r = a, -h < z < 0 (zero on the wall; projected on Z_m).
Force F3 = i w rho int_bottom phi dS = (i w A33 - B33) for unit velocity:
A33 = rho Re int phi dS, B33 = w rho Im int phi dS.

    /tmp/capy-venv/bin/python scripts/truncated_cylinder_finite_depth.py   (numpy, scipy)
"""

import json
import sys

import numpy as np
from scipy.optimize import brentq
from scipy.special import hankel1, i0e, i1e, k0e, k1e

RHO, G = 1000.0, 9.81


def roots(nu, h, m_count):
    k0 = brentq(lambda k: k * np.tanh(k * h) - nu, 1e-12, nu + 10.0 / h + 10.0)
    km = []
    for m in range(1, m_count):
        lo, hi = (m - 0.5) * np.pi / h + 1e-12, m * np.pi / h - 1e-12
        km.append(brentq(lambda k: nu + k * np.tan(k * h), lo, hi))
    return k0, np.array(km)


def heave(a, t, h, omega, n_inner=120, m_outer=240):
    nu = omega**2 / G
    d = h - t
    k0, km = roots(nu, h, m_outer)
    n = np.arange(n_inner)
    lam = n * np.pi / d
    # outer normalisation and radial derivative ratios at r = a
    n0 = np.sqrt(0.5 * (h + np.sinh(2 * k0 * h) / (2 * k0)))
    nm = np.sqrt(0.5 * (h + np.sin(2 * km * h) / (2 * km)))
    d0 = -k0 * hankel1(1, k0 * a) / hankel1(0, k0 * a)
    dm = -km * k1e(km * a) / k0e(km * a)
    D = np.concatenate([[d0], dm])
    # L[n, m] = int_0^d cos(l_n u) Z_m du
    sgn = (-1.0) ** n
    L = np.zeros((n_inner, m_outer), complex)
    L[:, 0] = sgn * k0 * np.sinh(k0 * d) / (k0**2 + lam**2) / n0
    for j, k in enumerate(km, start=1):
        L[:, j] = sgn * k * np.sin(k * d) / (k**2 - lam**2) / nm[j - 1]
    P = np.where(n == 0, d**2 / 6 - a**2 / 4, sgn / np.where(n == 0, 1.0, lam) ** 2)
    eps = np.where(n == 0, 1.0, 0.5)
    q = np.zeros(n_inner)
    q[1:] = lam[1:] * i1e(lam[1:] * a) / i0e(lam[1:] * a)
    size = n_inner + m_outer
    M = np.zeros((size, size), complex)
    rhs = np.zeros(size, complex)
    # continuity of phi, projected on cos(l_n u): alpha_n d eps_n - sum_m beta_m L_nm = -P_n
    M[:n_inner, :n_inner] = np.diag(d * eps)
    M[:n_inner, n_inner:] = -L
    rhs[:n_inner] = -P
    # continuity of d phi/dr, projected on Z_m: beta_m D_m - sum_n alpha_n q_n L_nm = -(a/2d) L_0m
    M[n_inner:, n_inner:] = np.diag(D)
    M[n_inner:, :n_inner] = -(q[:, None] * L).T
    rhs[n_inner:] = -(a / (2 * d)) * L[0, :]
    x = np.linalg.solve(M, rhs)
    alpha = x[:n_inner]
    # int_0^a phi(r, -T) 2 pi r dr
    integral = (d**2 * a**2 / 2 - a**4 / 8) / (2 * d) + alpha[0] * a**2 / 2
    integral += np.sum(alpha[1:] * sgn[1:] * a * i1e(lam[1:] * a) / (lam[1:] * i0e(lam[1:] * a)))
    integral *= 2 * np.pi
    return k0, RHO * integral.real, omega * RHO * integral.imag


def main():
    a, t, h = 1.0, 0.5, 1.5
    rows = []
    for kh in [0.1, 0.3, 1.0, 3.0]:
        k = kh / h
        omega = float(np.sqrt(G * k * np.tanh(kh)))
        res = {}
        for nm in [(60, 120), (120, 240), (240, 480)]:
            k0, A, B = heave(a, t, h, omega, *nm)
            res[nm] = (A, B)
        A, B = res[(240, 480)]
        spread = max(abs(res[(120, 240)][0] - A) / A, abs(res[(120, 240)][1] - B) / B)
        rows.append({"kh": kh, "omega": omega, "added_mass": A, "damping": B,
                     "truncation_change": spread})
        print(kh, omega, k0 * h, res)
    data = {"source": "scripts/truncated_cylinder_finite_depth.py (Yeung 1981 matched eigenfunctions)",
            "rho": RHO, "g": G, "radius": a, "draft": t, "depth": h,
            "truncation": "240 inner, 480 outer modes; truncation_change = relative change from 120/240",
            "units": "A33 kg, B33 kg/s, unit heave velocity", "results": rows}
    path = sys.argv[1] if len(sys.argv) > 1 else "tests/reference/truncated_cylinder_finite_depth.json"
    with open(path, "w") as f:
        json.dump(data, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
