//! BEM solve time per frequency on the benchmark hemispheres (1000 and 3000 panels), with
//! and without symmetry, and agreement with Capytaine's results of the same run.
//!
//! ```sh
//! bash benches/run_bem_benchmark.sh          # Capytaine then seaload, same meshes
//! cargo bench --bench bem                     # seaload only (compares if the JSON exists)
//! ```
//!
//! Per frequency = assembly + LU + 6 radiation + 1 diffraction right-hand sides. Measured
//! as the marginal cost of a frequency: `(T(1 + m frequencies) − T(1 frequency)) / m`, so
//! that the once-per-mesh work (Rankine cache, A(∞)) is left out; "recompute" is the same
//! with the Rankine parts assembled again at every frequency (what Capytaine does). Each
//! time is the best of `RUNS` (default 3) solves; the machine is shared and noisy.

use nalgebra::Point3;
use seaload::bem::mesh::BemMesh;
use seaload::bem::panel::Panel;
use seaload::bem::solve::{RankineStorage, Solution, SolveOptions, solve};
use std::f64::consts::PI;
use std::time::Instant;

fn hemisphere(n_theta: usize, n_phi: usize) -> Vec<Panel> {
    let v = |i: usize, j: usize| {
        let th = 0.5 * PI * i as f64 / n_theta as f64;
        let ph = 2.0 * PI * (j % n_phi) as f64 / n_phi as f64;
        Point3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), -th.cos())
    };
    let mut panels = Vec::new();
    for i in 0..n_theta {
        for j in 0..n_phi {
            let p = if i == 0 {
                Panel::triangle(Point3::new(0.0, 0.0, -1.0), v(1, j + 1), v(1, j))
            } else {
                Panel::quad(v(i, j), v(i, j + 1), v(i + 1, j + 1), v(i + 1, j))
            };
            panels.push(p.unwrap());
        }
    }
    panels
}

fn timed(
    mesh: &BemMesh,
    omegas: Vec<f64>,
    storage: RankineStorage,
    surface_log: bool,
) -> (f64, Solution) {
    let o = SolveOptions {
        rho: 1000.0,
        g: 9.81,
        omegas,
        headings_deg: vec![0.0],
        threads: 2,
        rankine_storage: storage,
        surface_log,
        ..SolveOptions::default()
    };
    let t = Instant::now();
    let s = solve(mesh, &o, None, &|_, _| {}).unwrap();
    (t.elapsed().as_secs_f64(), s)
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    if std::env::args().any(|a| a == "--breakdown") {
        breakdown();
        return;
    }
    let extra: usize = std::env::var("EXTRA")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    let repeats: usize = std::env::var("RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    let capy_path = std::env::var("CAPYTAINE_JSON")
        .unwrap_or_else(|_| "target/bench-results/bem_capytaine.json".to_string());
    let capy: Option<serde_json::Value> = std::fs::read_to_string(&capy_path)
        .ok()
        .and_then(|s| serde_json::from_str(&s).ok());
    println!(
        "| panels | symmetry | seaload s/freq (cached Rankine) | seaload s/freq (recompute) | first solve s (1 freq + A∞ + cache) | Capytaine s/freq | speed-up (cached / recompute) | max rel. diff A, B, abs X vs Capytaine |"
    );
    println!("|---:|---|---:|---:|---:|---:|---:|---:|");
    for (nt, np) in [(20usize, 50usize), (30, 100)] {
        for sym in [false, true] {
            let mut mesh = BemMesh::new(hemisphere(nt, np));
            if sym {
                mesh = mesh.detect_symmetry(1e-9);
            }
            let more: Vec<f64> = (0..=extra).map(|i| 1.0 + 0.01 * i as f64).collect();
            let best = |om: &Vec<f64>, st: RankineStorage| {
                let mut b = f64::INFINITY;
                let mut sol = None;
                for _ in 0..repeats {
                    let (t, s) = timed(&mesh, om.clone(), st, false);
                    b = b.min(t);
                    sol = Some(s);
                }
                (b, sol.unwrap())
            };
            let (t1, sol) = best(&vec![1.0], RankineStorage::Cache);
            let (tm, _) = best(&more, RankineStorage::Cache);
            let per = (tm - t1) / extra as f64;
            let (r1, _) = best(&vec![1.0], RankineStorage::Recompute);
            let (rm, _) = best(&more, RankineStorage::Recompute);
            let per_r = (rm - r1) / extra as f64;
            let case = capy.as_ref().and_then(|c| {
                c["cases"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .find(|x| x["panels"] == nt * np && x["symmetric"] == sym)
                    .cloned()
            });
            let (ct, diff) = match &case {
                Some(c) => {
                    let r = &sol.results;
                    let mut worst = 0.0f64;
                    for i in [0usize, 1, 2] {
                        let a = c["added_mass"][i][i].as_f64().unwrap();
                        let b = c["damping"][i][i].as_f64().unwrap();
                        worst = worst.max((r.added_mass[0][i][i] - a).abs() / a.abs());
                        if b.abs() > 1.0 {
                            worst = worst.max((r.damping[0][i][i] - b).abs() / b.abs());
                        }
                        let x = c["excitation_re"][i]
                            .as_f64()
                            .unwrap()
                            .hypot(c["excitation_im"][i].as_f64().unwrap());
                        if x > 10.0 {
                            worst = worst.max((r.excitation.get(0, 0, i).norm() - x).abs() / x);
                        }
                    }
                    (c["best"].as_f64().unwrap(), Some(worst))
                }
                None => (f64::NAN, None),
            };
            println!(
                "| {} | {} | {per:.3} | {per_r:.3} | {t1:.3} | {ct:.3} | {:.1}× / {:.1}× | {} |",
                nt * np,
                if sym { "port/starboard" } else { "none" },
                ct / per,
                ct / per_r,
                diff.map(|d| format!("{d:.1e}"))
                    .unwrap_or_else(|| "—".into())
            );
        }
    }
}

/// Time the parts of one frequency (assembly, f64 LU, mixed LU) on 3000 panels.
fn breakdown() {
    let mesh = BemMesh::new(hemisphere(30, 100)).detect_symmetry(1e-9);
    for om in [vec![1.0], vec![1.0, 1.01], vec![1.0, 1.01, 1.02, 1.03]] {
        let m = om.len();
        let (t, _) = timed(&mesh, om, RankineStorage::Cache, false);
        println!("sym solve with {m} frequencies: {t:.3} s");
    }
    use seaload::bem::assembly::{Geometry, Surface, assemble, assemble_into, rankine_cache};
    use seaload::bem::kernel::{C64, DeepWater};
    use seaload::bem::solve::{lu_solve, lu_solve_mixed};
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    pool.install(|| {
        let mut products = Vec::new();
        for sym in [false, true] {
            let mut mesh = BemMesh::new(hemisphere(30, 100));
            if sym {
                mesh = mesh.detect_symmetry(1e-9);
            }
            let geo = Geometry::new(&mesh, Point3::origin(), Default::default());
            {
                use seaload::bem::kernel::WaveGreen;
                let green = DeepWater { k: 1.0 / 9.81, surface_log: false };
                let t = Instant::now();
                let mut acc = C64::new(0.0, 0.0);
                let n = geo.len();
                for a in 0..n {
                    for b in a..n {
                        let (x, xi) = (geo.panels[a].centroid, geo.panels[b].centroid);
                        let rh = (x.x - xi.x).hypot(x.y - xi.y);
                        let (g, dr, dz, _) = green.eval_radial(rh, x.z, xi.z);
                        acc += g + dr + dz;
                    }
                }
                let te = t.elapsed().as_secs_f64();
                println!("{} wave evaluations in {te:.3} s on one thread ({acc})", n * (n + 1) / 2);
            }
            let t = Instant::now();
            let cache = rankine_cache(&geo);
            let tc = t.elapsed().as_secs_f64();
            let green = DeepWater { k: 1.0 / 9.81, surface_log: false };
            // the assembly as the solve does it: into matrices allocated once
            let n = geo.len();
            let mut mats: Vec<faer::Mat<C64>> =
                geo.signs().iter().map(|_| faer::Mat::zeros(n, n)).collect();
            drop(assemble_into(&geo, Surface::Wave(&green), Some(&cache), &mut mats));
            let t = Instant::now();
            drop(assemble_into(&geo, Surface::Wave(&green), Some(&cache), &mut mats));
            let ta = t.elapsed().as_secs_f64();
            let systems = assemble(&geo, Surface::Wave(&green), Some(&cache));
            let par = faer::Par::rayon(2);
            let mut tl = 0.0;
            let mut tm = 0.0;
            for s in systems {
                let rhs = faer::Mat::<C64>::from_fn(n, 4, |i, j| C64::new((i + j) as f64, 1.0));
                let mut r1 = rhs.clone();
                let t = Instant::now();
                let steps = lu_solve_mixed(&s.k, &mut r1, par);
                tm += t.elapsed().as_secs_f64();
                println!("refinement steps {steps:?}");
                let mut k = s.k;
                let mut r2 = rhs.clone();
                let t = Instant::now();
                lu_solve(&mut k, &mut r2, par).unwrap();
                tl += t.elapsed().as_secs_f64();
            }
            let systems = assemble(&geo, Surface::Wave(&green), Some(&cache));
            let mut tg = 0.0;
            for s in systems {
                let mut r = faer::Mat::<C64>::from_fn(n, 4, |i, j| C64::new((i + j) as f64, 1.0));
                // K held row by row, as the solve holds it (bem::solve, Storage::Transposed)
                let kt = s.k.transpose().to_owned();
                let t = Instant::now();
                let it = seaload::bem::gmres::gmres(kt.transpose(), &mut r, 1e-11, 100, par);
                tg += t.elapsed().as_secs_f64();
                println!("GMRES: {it:?}");
                products.push((n, s.k, kt));
            }
            // the same assembly again after the LUs: equal to the first one when the vector
            // state faer's kernels leave is cleared (bem::solve::ClearVectorState)
            let t = Instant::now();
            drop(assemble_into(&geo, Surface::Wave(&green), Some(&cache), &mut mats));
            let ta2 = t.elapsed().as_secs_f64();
            println!("sym {sym}: n {n}: rankine cache {tc:.3} s, assembly {ta:.3} s, LU f64 {tl:.3} s, LU mixed {tm:.3} s, GMRES {tg:.3} s, assembly after the LUs {ta2:.3} s");
        }
        // last (faer's product leaves the vector state dirty, and this bench does not
        // clear it): one product with 7 columns, K column-major against K held row by
        // row, the cost of a GMRES iteration; best of 10 each
        for (n, k, kt) in &products {
            let n = *n;
            let v = faer::Mat::<C64>::from_fn(n, 7, |i, j| C64::new(i as f64, j as f64));
            let mut w = faer::Mat::<C64>::zeros(n, 7);
            let mut best = [f64::INFINITY; 2];
            for _ in 0..10 {
                for (b, m) in best.iter_mut().zip([k.as_ref(), kt.transpose()]) {
                    let t = Instant::now();
                    faer::linalg::matmul::matmul(
                        w.as_mut(),
                        faer::Accum::Replace,
                        m,
                        v.as_ref(),
                        C64::new(1.0, 0.0),
                        faer::Par::rayon(2),
                    );
                    *b = b.min(t.elapsed().as_secs_f64());
                }
            }
            println!(
                "K times 7 columns: column-major {:.1} ms, row by row {:.1} ms",
                best[0] * 1e3,
                best[1] * 1e3
            );
        }
    });
}
