//! Pressure-transfer benchmark (issue 8): the frigate fixture's wetted Gauss points, a
//! 2,000-panel hydro mesh, 40 frequencies × 7 problems (6 radiation modes + 1 heading),
//! on the rayon pool (`RAYON_NUM_THREADS`, default all cores).
//!
//! ```text
//! cargo bench --bench transfer                                   # about 40,000 points
//! cargo bench --bench transfer -- --element 1.6 --gauss 2 --panels 2000 --omegas 40 --headings 1
//! ```
//!
//! Prints the counts (Gauss points, wetted points, elements, nodes, panels), the time of
//! the BEM solve and of the transfer (Gauss points × frequencies × panels evaluations of
//! the wave term, the Rankine parts once per point), the rate per point and frequency,
//! the projection figures, the worst struct-vs-hydro differences, and the memory and
//! file size of the nodal coefficients.

use std::time::Instant;

use seaload::bem::mesh::{BemMesh, Symmetry};
use seaload::bem::panel::Panel;
use seaload::bem::solve::{SolveOptions, solve};
use seaload::fixture::{FrigateParams, frigate};
use seaload::hull::{HullOptions, Selection, extract_hull};
use seaload::hydromesh::{MeshOptions, PanelSize, build_mesh};
use seaload::hydrostatics::{BalanceOptions, Surface, TriSurface, balance};
use seaload::model::mass::mass_model;
use seaload::transfer::{TransferOptions, storage, transfer};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut element = 1.05;
    let mut gauss = 3;
    let mut panels = 2000;
    let mut omegas = 40;
    let mut headings = 1;
    let mut i = 0;
    while i + 1 < args.len() {
        let v = &args[i + 1];
        match args[i].as_str() {
            "--element" => element = v.parse().expect("--element M"),
            "--gauss" => gauss = v.parse().expect("--gauss N"),
            "--panels" => panels = v.parse().expect("--panels N"),
            "--omegas" => omegas = v.parse().expect("--omegas N"),
            "--headings" => headings = v.parse().expect("--headings N"),
            _ => {
                i += 1;
                continue;
            }
        }
        i += 2;
    }
    let t0 = Instant::now();
    let fx = frigate(&FrigateParams {
        element_size_m: element,
        ..FrigateParams::default()
    })
    .expect("frigate");
    let hull = extract_hull(
        &fx.model,
        &HullOptions {
            selection: Selection::Pids(fx.design.outer_shell_pids.clone()),
            quad_order: gauss,
            tri_points: [1, 3, 6, 7, 7][gauss.clamp(1, 5) - 1],
        },
    )
    .expect("hull");
    let mass = mass_model(&fx.model).expect("mass").properties();
    let tri = TriSurface::new(&Surface::from_hull(&hull).expect("surface")).expect("tri");
    let bal = balance(&tri, &mass, &BalanceOptions::default()).expect("balance");
    let built = build_mesh(
        &tri,
        &bal.position,
        &MeshOptions {
            size: PanelSize::Panels(panels),
            ..MeshOptions::default()
        },
    )
    .expect("mesh");
    let m = &built.mesh;
    let mesh = BemMesh {
        hull: m
            .panels
            .iter()
            .map(|p| Panel::new(&m.corners(p)).expect("panel"))
            .collect(),
        lid: Vec::new(),
        symmetry: if m.symmetric_y {
            Symmetry::PortStarboard
        } else {
            Symmetry::None
        },
    };
    let mut cg = bal.position.to_earth(&mass.cg_model);
    if m.symmetric_y {
        cg.y = 0.0;
    }
    let setup_s = t0.elapsed().as_secs_f64();
    let omega_list: Vec<f64> = (0..omegas)
        .map(|k| 0.2 + 1.6 * k as f64 / (omegas.max(2) - 1) as f64)
        .collect();
    let heading_list: Vec<f64> = (0..headings)
        .map(|k| 180.0 - 180.0 * k as f64 / headings as f64)
        .collect();
    let t1 = Instant::now();
    let solution = solve(
        &mesh,
        &SolveOptions {
            rotation_center: cg,
            omegas: omega_list,
            headings_deg: heading_list,
            ..SolveOptions::default()
        },
        None,
        &|_, _| {},
    )
    .expect("solve");
    let solve_s = t1.elapsed().as_secs_f64();
    let t2 = Instant::now();
    let t = transfer(
        &hull,
        &bal.position,
        &mesh,
        &solution,
        &TransferOptions::default(),
        &|_, _| {},
    )
    .expect("transfer");
    let transfer_s = t2.elapsed().as_secs_f64();
    let p = &t.projection;
    let sources = solution.sources.panels.len();
    println!(
        "frigate element {element} m, gauss {gauss}: {} Gauss points, {} wetted on {} elements, {} nodes; {} hull panels ({} source panels), {omegas} frequencies x {} problems ({headings} headings), {} threads",
        p.gauss_points,
        p.wetted,
        t.wetted_faces,
        t.nodal.nodes.len(),
        mesh.hull_panel_count(),
        sources,
        6 + headings,
        rayon::current_num_threads()
    );
    println!(
        "setup {setup_s:.1} s, BEM solve {solve_s:.1} s, transfer {transfer_s:.1} s ({:.1} us per point and frequency, {:.1} ns per point x frequency x panel)",
        1e6 * transfer_s / (p.wetted * omegas) as f64,
        1e9 * transfer_s / (p.wetted * omegas * sources) as f64
    );
    println!(
        "projection: {} moved, max {:.3e} m, mean {:.3e} m over moved",
        p.moved, p.max_m, p.mean_moved_m
    );
    let rows = t.comparison();
    let worst = |prefix: &str| {
        rows.iter()
            .filter(|r| r.significant && r.name.starts_with(prefix))
            .map(|r| (r.rel, r.name.clone()))
            .fold((0.0, String::new()), |a, b| if b.0 > a.0 { b } else { a })
    };
    for f in ["A", "B", "Ainf", "Fdiff", "Ffk", "Fexc"] {
        let (r, n) = worst(f);
        println!("struct vs hydro worst {f:5}: {r:.2e} ({n})");
    }
    println!(
        "nodal coefficients: {:.1} MB in memory, file {:.1} MB (f32) / {:.1} MB (f64)",
        t.nodal.memory_bytes() as f64 / 1e6,
        storage::file_size(&t.nodal, storage::Precision::F32) as f64 / 1e6,
        storage::file_size(&t.nodal, storage::Precision::F64) as f64 / 1e6
    );
}
