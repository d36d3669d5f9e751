"""Reference values for the lid (irregular-frequency removal) tests of tests/bem.rs.

Runs Capytaine 3.0.0 on the two meshes the tests build (recipes in the JSON written,
`mesh_recipe`), with and without a lid on z = 0, and writes
tests/reference/lid_capytaine.json. The tests read the JSON; they never run Python.

    python3 -m venv /tmp/capy-venv && /tmp/capy-venv/bin/pip install capytaine==3.0.0
    /tmp/capy-venv/bin/python scripts/capytaine_lid_reference.py
"""

import json
import sys

import numpy as np
import capytaine as cpt

RHO, G = 1000.0, 9.81


def mesh_of(quads):
    vertices, faces = [], []
    for q in quads:
        k = len(vertices)
        vertices.extend(q)
        faces.append([k, k + 1, k + 2, k + 3])
    return cpt.Mesh(vertices=np.array(vertices, float), faces=np.array(faces))


def oriented(q, outward):
    q = np.array(q, float)
    n = np.cross(q[2] - q[0], q[3] - q[1])
    return q[::-1] if np.dot(n, outward) < 0 else q


def barge(l, b, t, nx, ny, nz):
    xs = lambda i: -0.5 * l + l * i / nx
    ys = lambda j: -0.5 * b + b * j / ny
    zs = lambda k: -t + t * k / nz
    hull, lid = [], []
    for i in range(nx):
        for j in range(ny):
            x0, x1, y0, y1 = xs(i), xs(i + 1), ys(j), ys(j + 1)
            hull.append(oriented([(x0, y0, -t), (x1, y0, -t), (x1, y1, -t), (x0, y1, -t)], (0, 0, -1)))
            lid.append(oriented([(x0, y0, 0), (x1, y0, 0), (x1, y1, 0), (x0, y1, 0)], (0, 0, 1)))
    for k in range(nz):
        z0, z1 = zs(k), zs(k + 1)
        for j in range(ny):
            for x, s in [(0.5 * l, 1), (-0.5 * l, -1)]:
                hull.append(oriented([(x, ys(j), z0), (x, ys(j + 1), z0), (x, ys(j + 1), z1), (x, ys(j), z1)], (s, 0, 0)))
        for i in range(nx):
            for y, s in [(0.5 * b, 1), (-0.5 * b, -1)]:
                hull.append(oriented([(xs(i), y, z0), (xs(i + 1), y, z0), (xs(i + 1), y, z1), (xs(i), y, z1)], (0, s, 0)))
    return hull, lid


def wigley(l, b, t, nx, nz, ny_lid):
    """Both halves; the port half y >= 0 as in tests/bem.rs, the starboard half its mirror."""
    half_breadth = lambda x, z: 0.5 * b * (1 - (2 * x / l) ** 2) * (1 - (z / t) ** 2)
    xs = lambda i: -0.5 * l + l * i / nx
    zs = lambda k: -t + t * k / nz
    hull, lid = [], []
    for i in range(nx):
        for k in range(nz):
            q = [(xs(a), half_breadth(xs(a), zs(c)), zs(c)) for a, c in [(i, k), (i + 1, k), (i + 1, k + 1), (i, k + 1)]]
            hull.append(oriented(q, (0, 1, 0)))
        for j in range(ny_lid):
            q = [(xs(a), half_breadth(xs(a), 0.0) * c / ny_lid, 0.0) for a, c in [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)]]
            lid.append(oriented(q, (0, 0, 1)))
    mirror = lambda qs: [np.array([(x, -y, z) for x, y, z in q])[::-1] for q in qs]
    return hull + mirror(hull), lid + mirror(lid)


def run(hull, lid, omegas, dofs):
    solver = cpt.BEMSolver()
    out = {}
    for name, lid_mesh in [("without_lid", None), ("with_lid", lid)]:
        body = cpt.FloatingBody(mesh=mesh_of(hull), lid_mesh=None if lid_mesh is None else mesh_of(lid_mesh),
                                dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)))
        rows = []
        for w in omegas:
            row = {"omega": w}
            for dof in dofs:
                r = solver.solve(cpt.RadiationProblem(body=body, radiating_dof=dof, omega=w, rho=RHO, g=G))
                row[dof] = {"added_mass": float(r.added_mass[dof]), "damping": float(r.radiation_damping[dof])}
            rows.append(row)
        out[name] = rows
    return out


def main():
    barge_case = dict(l=2.0, b=1.0, t=0.5, nx=16, ny=8, nz=4)
    wigley_case = dict(l=100.0, b=10.0, t=6.25, nx=24, nz=6, ny_lid=3)
    data = {
        "source": f"Capytaine {cpt.__version__}, BEMSolver() defaults, scripts/capytaine_lid_reference.py",
        "rho": RHO,
        "g": G,
        "rotation_center": [0.0, 0.0, 0.0],
        "units": "added mass kg (kg m for surge/heave diagonals), damping kg/s",
        "barge": {
            "mesh_recipe": "box l x b x t centred on x = y = 0 below z = 0; nx x ny bottom quads, nz x ny end quads, "
                           "nz x nx side quads; lid nx x ny quads on z = 0 (tests/bem.rs `barge`)",
            "params": barge_case,
            **run(*barge(**barge_case), [2.0, 3.5], ["Heave", "Surge"]),
        },
        "wigley": {
            "mesh_recipe": "y = b/2 (1 - (2x/l)^2)(1 - (z/t)^2); nodes x_i = -l/2 + l i/nx, z_k = -t + t k/nz; "
                           "quads (i,k)(i+1,k)(i+1,k+1)(i,k+1) of the half y >= 0 and its mirror; lid quads on z = 0 "
                           "between y = 0 and the waterline chord, ny_lid per station (tests/bem.rs `wigley`)",
            "params": wigley_case,
            **run(*wigley(**wigley_case), [0.6, 1.0], ["Heave", "Sway", "Surge"]),
        },
    }
    path = sys.argv[1] if len(sys.argv) > 1 else "tests/reference/lid_capytaine.json"
    with open(path, "w") as f:
        json.dump(data, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
