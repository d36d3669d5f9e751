"""Capytaine 3.0.0 pressures at points in the fluid around the floating hemisphere, for
tests/transfer.rs (pressure from seaload's source strengths against Capytaine's).

    /tmp/capy-venv/bin/python tests/reference/make_hemisphere_pressure.py \
        tests/reference/hemisphere_pressure_capytaine.json

Mesh: the recipe of tests/reference/hemisphere_capytaine.json, radius 1, n_theta = 10,
n_phi = 30 (300 panels, whole body, no symmetry, no lid). rho = 1000, g = 9.81, rotation
centre (0, 0, 0), deep water, BEMSolver() defaults. Problems: the six rigid-body radiation
problems and diffraction for wave_direction 0, at three frequencies.

Points: on spheres of radius 1.02, 1.1, 1.5 and 3 about the origin (outside the body) at a
few polar angles and azimuths, all below z = 0, plus the same near-surface points.
Pressures are Capytaine's solver.compute_pressure = i omega rho phi. Capytaine's radiation
problem is per unit *displacement* (boundary condition -i omega n_j); seaload's per unit
*velocity*: the file stores Capytaine's value and the test divides by -i omega.
"""

import json
import sys

import numpy as np
import capytaine as cpt

DOFS = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
OMEGAS = [0.5, 1.0, 2.0]


def hemisphere(n_theta, n_phi):
    verts = [[0.0, 0.0, -1.0]]
    index = {}
    for i in range(1, n_theta + 1):
        th = 0.5 * np.pi * i / n_theta
        for j in range(n_phi):
            ph = 2.0 * np.pi * j / n_phi
            index[(i, j)] = len(verts)
            verts.append([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), -np.cos(th)])
    faces = []
    for i in range(n_theta):
        for j in range(n_phi):
            j1 = (j + 1) % n_phi
            if i == 0:
                faces.append([0, index[(1, j1)], index[(1, j)], 0])
            else:
                faces.append([index[(i, j)], index[(i, j1)], index[(i + 1, j1)], index[(i + 1, j)]])
    return np.array(verts), np.array(faces)


def points():
    pts = []
    for r in [1.02, 1.1, 1.5, 3.0]:
        for th_deg in [0.0, 30.0, 60.0, 80.0]:  # polar angle from the bottom pole
            for ph_deg in ([0.0] if th_deg == 0.0 else [0.0, 50.0, 135.0, 200.0]):
                th, ph = np.radians(th_deg), np.radians(ph_deg)
                pts.append([r * np.sin(th) * np.cos(ph), r * np.sin(th) * np.sin(ph), -r * np.cos(th)])
    return np.array(pts)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "hemisphere_pressure_capytaine.json"
    cpt.set_logging("WARNING")
    v, f = hemisphere(10, 30)
    body = cpt.FloatingBody(mesh=cpt.Mesh(vertices=v, faces=f),
                            dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)))
    solver = cpt.BEMSolver()
    pts = points()
    cases = []
    for omega in OMEGAS:
        problems = [cpt.RadiationProblem(body=body, radiating_dof=d, omega=omega, rho=1000.0, g=9.81)
                    for d in DOFS]
        problems.append(cpt.DiffractionProblem(body=body, wave_direction=0.0, omega=omega, rho=1000.0, g=9.81))
        results = solver.solve_all(problems, keep_details=True, progress_bar=False)
        case = {"omega": omega, "radiation_per_unit_displacement": {}, "diffraction": None}
        for res in results[:6]:
            p = solver.compute_pressure(pts, res)
            case["radiation_per_unit_displacement"][res.radiating_dof] = [[float(z.real), float(z.imag)] for z in p]
        p = solver.compute_pressure(pts, results[6])
        case["diffraction"] = [[float(z.real), float(z.imag)] for z in p]
        cases.append(case)
    report = {
        "generator": f"capytaine {cpt.__version__}, BEMSolver() defaults, solver.compute_pressure; "
                     "script tests/reference/make_hemisphere_pressure.py",
        "rho": 1000.0, "g": 9.81, "radius": 1.0, "n_theta": 10, "n_phi": 30,
        "rotation_center": [0.0, 0.0, 0.0], "wave_direction_rad": 0.0,
        "conventions": "exp(-i omega t); pressure = i omega rho phi (Pa), complex as [re, im]; radiation "
                       "per unit displacement amplitude of the dof (Capytaine's boundary condition "
                       "-i omega n_j); diffraction per unit incident wave amplitude (no incident part)",
        "dofs": DOFS,
        "points": pts.tolist(),
        "cases": cases,
    }
    with open(out, "w") as fh:
        json.dump(report, fh, indent=1)


if __name__ == "__main__":
    main()
