#!/usr/bin/env python3
"""Capytaine reference for seaload's meshes of hulls whose sections come in several pieces
(tests/oracle/hydromesh/several_pieces_capytaine.json).

Input: the meshes committed in tests/oracle/hydromesh/, written by
    cargo test --release --test hydromesh -- --ignored export_several_piece_meshes
as WAMIT GDF half meshes (ISY = 1):

- bulb_box.gdf       a box barge 60 x 12 m at draft 3 m with a bulb box ahead of its bow
                     wall and a tunnel through its stern (tests/hydromesh.rs,
                     bulb_and_tunnel_box)
- containership.gdf  the containership fixture (defaults: bulbous bow, propeller aperture,
                     immersed transom) level at its design draft, about 1000 panels

Each is read by Capytaine's own GDF reader (`cpt.load_mesh`, a reflection-symmetric mesh)
and solved with BEMSolver() defaults (Delhommeau Green function, deep water) for the six
rigid-body radiation problems about the rotation centre below and the diffraction problem
in head seas (wave direction pi: propagating towards -x, seaload's heading 180 deg). The
excitation is the diffraction force plus the Froude-Krylov force, per metre of wave
amplitude, as (re, im); Capytaine's time convention is seaload's (e^{-i omega t}), and the
Rust test compares magnitudes only.

Capytaine's wavelength and irregular-frequency check is switched off
(`_check_wavelength=False`): on some symmetric meshes its connected-components step fails
with an IndexError (Capytaine 3.0.0); it only warns, and the frequencies here are below
the meshes' limits.

Usage (Capytaine is not needed in CI):
    python3 -m venv /tmp/capy && /tmp/capy/bin/pip install capytaine==3.0.0
    /tmp/capy/bin/python tests/oracle/make_several_pieces_oracle.py
"""

import json
import os
import sys

import numpy as np
import capytaine as cpt
from capytaine.bem.airy_waves import froude_krylov_force

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "hydromesh")
RHO, G = 1025.0, 9.81
DOFS = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
CASES = {
    # file: (rotation centre in the mesh's frame, frequencies rad/s)
    "bulb_box.gdf": ((32.0, 0.0, 0.0), [0.6, 1.0, 1.4]),
    "containership.gdf": ((70.0, 0.0, -0.8), [0.4, 0.7, 1.0]),
}


def main():
    out = {
        "generator": {
            "capytaine_version": cpt.__version__,
            "python": sys.version.split()[0],
            "numpy": np.__version__,
            "script": "tests/oracle/make_several_pieces_oracle.py",
            "solver": "BEMSolver() defaults: Delhommeau Green function, deep water",
        },
        "rho": RHO,
        "g": G,
        "heading_deg": 180.0,
        "units": "added mass kg (kg m, kg m^2), damping kg/s (...), excitation N (N m) per m of amplitude",
        "dofs": DOFS,
        "meshes": {},
    }
    solver = cpt.BEMSolver()
    for name, (centre, omegas) in CASES.items():
        path = os.path.join(HERE, name)
        if not os.path.exists(path):
            print(f"{name}: not there, skipped", file=sys.stderr)
            continue
        mesh = cpt.load_mesh(path, file_format="gdf")
        body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=centre))
        rows = []
        for omega in omegas:
            a = np.zeros((6, 6))
            b = np.zeros((6, 6))
            for j, dof in enumerate(DOFS):
                r = solver.solve(cpt.RadiationProblem(body=body, radiating_dof=dof, omega=omega,
                                                      rho=RHO, g=G), _check_wavelength=False)
                for i, other in enumerate(DOFS):
                    a[i, j] = r.added_mass[other]
                    b[i, j] = r.radiation_damping[other]
            d = solver.solve(cpt.DiffractionProblem(body=body, wave_direction=np.pi, omega=omega,
                                                    rho=RHO, g=G), _check_wavelength=False)
            fk = froude_krylov_force(d)
            x = [[float(np.real(d.forces[dof] + fk[dof])), float(np.imag(d.forces[dof] + fk[dof]))]
                 for dof in DOFS]
            rows.append({"omega": omega, "added_mass": a.tolist(), "damping": b.tolist(),
                         "excitation": x})
            print(f"{name} omega {omega}: done", file=sys.stderr)
        out["meshes"][name] = {
            "faces": int(mesh.nb_faces),
            "rotation_center": list(centre),
            "results": rows,
        }
    with open(os.path.join(HERE, "several_pieces_capytaine.json"), "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)
        f.write("\n")


if __name__ == "__main__":
    main()
