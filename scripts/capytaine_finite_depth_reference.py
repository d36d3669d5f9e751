"""Reference values for the finite-depth test of tests/bem.rs: a truncated vertical
cylinder in water of finite depth, by Capytaine 3.0.0 on the mesh the test builds (recipe
in the JSON, `mesh_recipe`). Writes tests/reference/finite_depth_capytaine.json; the test
reads it and never runs Python.

    /tmp/capy-venv/bin/python scripts/capytaine_finite_depth_reference.py
"""

import json
import sys

import numpy as np
import capytaine as cpt
from capytaine.bem.airy_waves import froude_krylov_force

RHO, G = 1000.0, 9.81
RADIUS, DRAFT, DEPTH = 1.0, 0.5, 1.5
N_THETA, N_Z, N_R = 32, 3, 4
KH = [0.1, 0.3, 1.0, 3.0]


def cylinder():
    th = lambda j: 2 * np.pi * j / N_THETA
    zs = lambda k: -DRAFT + DRAFT * k / N_Z
    rs = lambda i: RADIUS * i / N_R
    faces = []
    for j in range(N_THETA):
        for k in range(N_Z):
            # outward (radial) normal: counter-clockwise seen from outside
            faces.append([(RADIUS * np.cos(th(a)), RADIUS * np.sin(th(a)), zs(c))
                          for a, c in [(j, k), (j + 1, k), (j + 1, k + 1), (j, k + 1)]])
        for i in range(N_R):
            # bottom, normal -z
            q = [(rs(r) * np.cos(th(a)), rs(r) * np.sin(th(a)), -DRAFT)
                 for r, a in [(i, j), (i, j + 1), (i + 1, j + 1), (i + 1, j)]]
            if i == 0:
                q = [q[0], q[2], q[3], q[3]]
            faces.append(q)
    vertices, idx = [], []
    for f in faces:
        n = len(vertices)
        vertices.extend(f)
        idx.append([n, n + 1, n + 2, n + 3])
    return cpt.Mesh(vertices=np.array(vertices, float), faces=np.array(idx))


def main():
    mesh = cylinder()
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)))
    solvers = {"Delhommeau": cpt.BEMSolver(), "FinGreen3D": cpt.BEMSolver(green_function=cpt.FinGreen3D())}
    rows = []
    for kh in KH:
        k = kh / DEPTH
        omega = float(np.sqrt(G * k * np.tanh(kh)))
        row = {"kh": kh, "omega": omega}
        # Delhommeau's finite-depth method stops at kh = 0.1 (its Prony fit); FinGreen3D
        # (Liu et al.) there, and at kh = 0.3 both, to show how far the two agree
        name = "FinGreen3D" if kh <= 0.1 else "Delhommeau"
        row["green_function"] = name
        solver = solvers[name]
        for dof in ["Heave", "Surge"]:
            r = solver.solve(cpt.RadiationProblem(body=body, radiating_dof=dof, omega=omega,
                                                  water_depth=DEPTH, rho=RHO, g=G))
            row[dof] = {"added_mass": float(r.added_mass[dof]),
                        "damping": float(r.radiation_damping[dof])}
        d = solver.solve(cpt.DiffractionProblem(body=body, wave_direction=0.0, omega=omega,
                                                water_depth=DEPTH, rho=RHO, g=G))
        fk = froude_krylov_force(d)
        for dof in ["Heave", "Surge"]:
            x = d.forces[dof] + fk[dof]
            row[dof]["excitation_abs"] = float(abs(x))
        if kh == 0.3:
            other = solvers["FinGreen3D"]
            r = other.solve(cpt.RadiationProblem(body=body, radiating_dof="Heave", omega=omega,
                                                 water_depth=DEPTH, rho=RHO, g=G))
            row["Heave_FinGreen3D"] = {"added_mass": float(r.added_mass["Heave"]),
                                       "damping": float(r.radiation_damping["Heave"])}
        rows.append(row)
    data = {
        "source": f"Capytaine {cpt.__version__}, BEMSolver() defaults, scripts/capytaine_finite_depth_reference.py",
        "rho": RHO, "g": G, "depth": DEPTH, "rotation_center": [0.0, 0.0, 0.0], "heading_deg": 0.0,
        "mesh_recipe": "truncated vertical cylinder radius r, draft t: side n_theta x n_z quads "
                       "(theta_j = 2 pi j/n_theta, z_k = -t + t k/n_z), bottom n_theta x n_r "
                       "(rings r i/n_r, triangles at the centre), whole body",
        "params": {"radius": RADIUS, "draft": DRAFT, "n_theta": N_THETA, "n_z": N_Z, "n_r": N_R},
        "units": "added mass kg, damping kg/s, |excitation| N per m of wave amplitude",
        "results": rows,
    }
    path = sys.argv[1] if len(sys.argv) > 1 else "tests/reference/finite_depth_capytaine.json"
    with open(path, "w") as f:
        json.dump(data, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
