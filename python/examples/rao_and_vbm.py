"""A notebook-style tour of seaload from Python: the built-in barge from its configuration
to checked load decks, then its heave and pitch RAOs and the vertical bending moment
along the hull at the hogging and sagging events, plotted with matplotlib when it is
installed (printed otherwise).

    python python/examples/rao_and_vbm.py [OUT_DIR]

Runs in half a minute on 2 cores; with OUT_DIR the run's files are written there and the
figure goes to OUT_DIR/rao-and-vbm.png.
"""

import sys

import numpy as np

import seaload

# %% The configuration: the keys of a seaload TOML file, as dicts
config = seaload.Config(
    model={"fixture": "barge"},
    hydro={"omega": {"min": 0.2, "max": 1.8, "count": 12}, "panels": 300},
    sea={"hs": 6.0, "tp": 10.0, "components": 40},
    simulation={"duration": 40.0, "dt": 0.1},
)
out_dir = sys.argv[1] if len(sys.argv) > 1 else None

# %% Run it to the checked load decks (the files stay in memory without out_dir)
run = seaload.run(config, until="check", output_dir=out_dir, overwrite=True)
print(run, "stage timings (s):", run.summary["timings_s"]["stages"])

# %% The frequency-domain database: numpy arrays, index order "force,motion"
hydro = run.hydro
omega = hydro.omega
heave = np.abs(hydro.rao[:, 0, 2])  # m/m, first heading
pitch = np.degrees(np.abs(hydro.rao[:, 0, 4]))  # deg/m
print("heading", hydro.heading_deg[0], "deg; heave RAO", np.round(heave, 3))

# %% The events: balanced nodal loads and sectional loads along the hull
for event in run.events:
    resultant = event.forces[:, :3].sum(axis=0)
    print(
        f"{event.label} at t = {event.time_s:.1f} s: {len(event.node_ids)} loaded grids, "
        f"midship VBM {event.midship_vbm_nm / 1e6:.1f} MN·m, nodal resultant {resultant} N"
    )
print("decks:", run.decks, "balanced:", run.check["pass"])

# %% Plot, when matplotlib is there
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None

if plt is not None:
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    ax1.plot(omega, heave, "o-", label="heave (m/m)")
    ax1.plot(omega, pitch, "s-", label="pitch (deg/m)")
    ax1.set_xlabel("ω (rad/s)")
    ax1.set_title(f"RAOs, heading {hydro.heading_deg[0]:.0f}°")
    ax1.legend()
    for event, sections in zip(run.events, run.sections):
        ax2.plot(sections["x_m"], sections["vertical_bending_nm"] / 1e6, label=event.label)
    ax2.set_xlabel("x (m)")
    ax2.set_ylabel("vertical bending moment (MN·m)")
    ax2.set_title("VBM along the hull at the events")
    ax2.legend()
    fig.tight_layout()
    target = f"{out_dir}/rao-and-vbm.png" if out_dir else "rao-and-vbm.png"
    fig.savefig(target, dpi=110)
    print("figure:", target)
