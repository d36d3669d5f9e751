#!/usr/bin/env python3
"""Capytaine reference for seaload's forward-speed BEM (the encounter-frequency approach)
on the same panels: tests/oracle/forward_speed/capytaine.json.

Input: the meshes committed in tests/oracle/forward_speed/, written by
    cargo test --release --test forward_speed -- --ignored export_forward_speed_meshes
as WAMIT GDF half meshes (ISY = 1), every panel planar (seaload's flattened panels):

- wigley.gdf  the Wigley fixture (L 100 m, B 10 m, T 6.25 m), level at its draft
- barge.gdf   the box barge fixture (60 x 12 m, draft 3 m), level at its draft

Each is read by Capytaine's own GDF reader and solved with BEMSolver() defaults
(Delhommeau Green function, deep water, the indirect method that forward speed needs),
with `forward_speed` set on every RadiationProblem and DiffractionProblem (Capytaine
>= 2.1: the Green function and the body condition at the encounter frequency
omega_e = omega - k U cos(beta), the m-terms -U (d dof/dx).n of pitch and yaw, and the
pressure rho (i omega_e phi + U dphi/dx)).

Conventions of the file: seaload's. Time dependence e^{-i omega_e t} (Capytaine's), the
heading beta the direction of propagation in degrees (Capytaine's wave_direction in
radians, the same angle), matrices [force][motion] (Capytaine's added_mass[radiating]
[influenced] transposed), excitation per metre of amplitude as (re, im).

Pairs with omega_e < 0 (the ship overtakes the waves): Capytaine solves them at
|omega_e| with the wave direction turned by pi, i.e. the complex conjugate of the physical
problem, and reports its results in that conjugate representation. The radiation
coefficients are the same either way (they are real coefficients of a real motion). The
Froude-Krylov and diffraction forces are conjugated here to give the physical amplitude
at e^{-i omega_e t}. Capytaine 3.0.0's diffraction condition for these pairs, however,
takes the horizontal velocity of the incident wave with the original direction and the
vertical one of the turned wave (airy_waves_velocity: `cos(wave_direction)` with the phase
of `encounter_wave_direction`), which is neither the wave nor its conjugate. The script
therefore sets the condition of the conjugate problem itself,
    bc = conj(-grad(phi_0) . n),  phi_0 = -(i g / omega) e^{kz} e^{ik(x cos b + y sin b)},
solves it with Capytaine's solver, and records Capytaine's own value as well
("diffraction_capytaine_bc") so the difference can be seen.

Usage (Capytaine is not needed in CI):
    python3 -m venv /tmp/capy && /tmp/capy/bin/pip install capytaine==3.0.0
    /tmp/capy/bin/python tests/oracle/make_forward_speed_oracle.py
"""

import json
import os
import sys

import numpy as np
import capytaine as cpt
from capytaine.bem.airy_waves import froude_krylov_force

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "forward_speed")
RHO, G = 1025.0, 9.81
DOFS = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
ALL = [180.0, 135.0, 90.0, 45.0, 0.0]
MESHES = {
    # file: (length for the Froude number (m), rotation centre, cases)
    # a case: (Froude number, frequencies rad/s, headings deg); |omega_e| stays below the
    # hull's first irregular frequency (about 1.8 rad/s for both) and below the frequency
    # whose waves the panels resolve; the last two cases have pairs with omega_e < 0
    "wigley.gdf": (100.0, (50.0, 0.0, -1.0), [
        (0.2, [0.4, 0.7, 1.0], ALL),
        (0.3, [0.4, 0.7, 0.85], ALL),
        (0.3, [1.25, 1.65], [45.0, 0.0]),
        (0.2, [1.9], [45.0, 0.0]),
    ]),
    "barge.gdf": (60.0, (30.0, 0.0, -0.5), [
        (0.2, [0.5, 0.8, 1.1], ALL),
        (0.3, [0.5, 0.8, 0.95], ALL),
        (0.3, [1.6, 2.1], [45.0, 0.0]),
        (0.2, [2.3], [45.0, 0.0]),
    ]),
}


def conjugate_bc(body, omega, beta):
    """conj(-grad(phi_0).n) on the hull faces, deep water, unit amplitude."""
    k = omega * omega / G
    c = body.mesh.faces_centers
    n = body.mesh.faces_normals
    phase = np.exp(1j * k * (c[:, 0] * np.cos(beta) + c[:, 1] * np.sin(beta)))
    ekz = np.exp(k * c[:, 2])
    phi0 = -1j * G / omega * ekz * phase
    dn = 1j * k * (np.cos(beta) * n[:, 0] + np.sin(beta) * n[:, 1]) * phi0 + k * phi0 * n[:, 2]
    return np.conj(-dn)


def cplx(v):
    return [float(np.real(v)), float(np.imag(v))]


def main():
    out = {
        "generator": {
            "capytaine_version": cpt.__version__,
            "python": sys.version.split()[0],
            "numpy": np.__version__,
            "script": "tests/oracle/make_forward_speed_oracle.py",
            "solver": "BEMSolver() defaults: Delhommeau Green function, deep water, indirect method",
        },
        "rho": RHO,
        "g": G,
        "units": "speed m/s; added mass kg (kg m, kg m^2), damping kg/s (...), forces N (N m) per m of amplitude",
        "index_order": "force,motion",
        "dofs": DOFS,
        "meshes": {},
    }
    solver = cpt.BEMSolver()
    for name, (length, centre, cases) in MESHES.items():
        mesh = cpt.load_mesh(os.path.join(HERE, name), file_format="gdf")
        body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=centre))
        entry = {"length_m": length, "rotation_center": list(centre), "cases": []}
        for fn, omegas, headings in cases:
            u = fn * np.sqrt(G * length)
            pairs = []
            for omega in omegas:
                for beta_deg in headings:
                    beta = np.radians(beta_deg)
                    a = np.zeros((6, 6))
                    b = np.zeros((6, 6))
                    omega_e = None
                    for j, dof in enumerate(DOFS):
                        pb = cpt.RadiationProblem(body=body, radiating_dof=dof, omega=omega,
                                                  wave_direction=beta, forward_speed=u,
                                                  rho=RHO, g=G)
                        r = solver.solve(pb, _check_wavelength=False)
                        omega_e = float(omega - omega * omega / G * u * np.cos(beta))
                        assert abs(abs(omega_e) - float(pb.encounter_omega)) < 1e-12
                        for i, infl in enumerate(DOFS):
                            a[i, j] = r.added_mass[infl]
                            b[i, j] = r.radiation_damping[infl]
                    pd = cpt.DiffractionProblem(body=body, omega=omega, wave_direction=beta,
                                                forward_speed=u, rho=RHO, g=G)
                    raw = solver.solve(pd, _check_wavelength=False)
                    fk = froude_krylov_force(pd)
                    if omega_e < 0.0:
                        pd.boundary_condition[pd.body.hull_mask] = conjugate_bc(body, omega, beta)
                        fixed = solver.solve(pd, _check_wavelength=False)
                        diff = [np.conj(fixed.forces[d]) for d in DOFS]
                        fkv = [np.conj(fk[d]) for d in DOFS]
                        diff_raw = [np.conj(raw.forces[d]) for d in DOFS]
                    else:
                        diff = [raw.forces[d] for d in DOFS]
                        fkv = [fk[d] for d in DOFS]
                        diff_raw = diff
                    pairs.append({
                        "omega": omega,
                        "heading_deg": beta_deg,
                        "encounter_omega": omega_e,
                        "added_mass": a.tolist(),
                        "damping": b.tolist(),
                        "froude_krylov": [cplx(v) for v in fkv],
                        "diffraction": [cplx(v) for v in diff],
                        "diffraction_capytaine_bc": [cplx(v) for v in diff_raw],
                    })
                    print(f"{name} Fn {fn} omega {omega} beta {beta_deg}: omega_e {omega_e:.4f}",
                          file=sys.stderr)
            entry["cases"].append({"froude": fn, "speed_m_s": u, "omegas": omegas,
                                   "headings_deg": headings, "pairs": pairs})
        out["meshes"][name] = entry
    path = os.path.join(HERE, "capytaine.json")
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print(f"wrote {path}", file=sys.stderr)


if __name__ == "__main__":
    main()
