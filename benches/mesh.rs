//! Hydro-mesh benchmark: sections and panels of the frigate fixture.
//!
//! ```text
//! cargo bench --bench mesh                       # element size 1.6 m, 2000 panels, best of 5
//! cargo bench --bench mesh -- --element-size 0.37 --panels 8000 --runs 3
//! ```
//!
//! Timed, on one thread, best of the runs after a warm-up: `build_mesh` (symmetry check,
//! hydrostatics of the hull for the panel size and the quality figures, trial sections,
//! stations, sections, knuckles, resampling, strips, transom cap, lid) at the design
//! position. The fixture and its triangulated surface are built once, untimed.

use std::time::Instant;

use seaload::fixture::{FrigateParams, frigate};
use seaload::hydromesh::{MeshOptions, PanelSize, build_mesh};
use seaload::hydrostatics::{FloatingPosition, Surface, TriSurface};

fn main() {
    let (mut h, mut n, mut runs) = (1.6, 2000, 5);
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--element-size" => {
                h = args[i + 1].parse().expect("--element-size METRES");
                i += 1;
            }
            "--panels" => {
                n = args[i + 1].parse().expect("--panels N");
                i += 1;
            }
            "--runs" => {
                runs = args[i + 1].parse().expect("--runs N");
                i += 1;
            }
            _ => {} // cargo bench passes --bench
        }
        i += 1;
    }
    let f = frigate(&FrigateParams {
        element_size_m: h,
        ..FrigateParams::default()
    })
    .expect("frigate fixture");
    let pids: Vec<u32> = f
        .design
        .outer_shell_pids
        .iter()
        .chain(&f.design.weather_deck_pids)
        .copied()
        .collect();
    let s = Surface::from_shell_pids(&f.model, &pids).expect("surface");
    let tri = TriSurface::new(&s).expect("triangulation");
    let pose = FloatingPosition::level(f.design.draft_m);
    for lid in [false, true] {
        let opts = MeshOptions {
            size: PanelSize::Panels(n),
            lid,
            // timed at every size, coarse ones too
            max_volume_error_rel: f64::INFINITY,
            ..MeshOptions::default()
        };
        let mut best = f64::INFINITY;
        let mut r = build_mesh(&tri, &pose, &opts).expect("mesh");
        for _ in 0..runs {
            let t = Instant::now();
            r = build_mesh(&tri, &pose, &opts).expect("mesh");
            best = best.min(t.elapsed().as_secs_f64());
        }
        let q = &r.quality;
        println!(
            "frigate element size {h} m ({} shell facets, {} triangles), --panels {n}{}: \
             {:.4} s; {} sections, {} panels ({} lid), volume error {:+.2e}",
            s.facets.len(),
            tri.triangle_count(),
            if lid { " --lid" } else { "" },
            best,
            q.sections,
            q.panels,
            q.lid_panels,
            q.volume_error_rel
        );
    }
    println!("best of {runs} runs after a warm-up, one thread");
}
