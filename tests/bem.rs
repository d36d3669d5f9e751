//! Validation of the BEM solver (issue 7): floating hemisphere against Hulme (1982) and
//! against Capytaine 3.0.0 on the same meshes, Haskind, symmetry of A and B, A(∞),
//! symmetric against full solves, and the lid on a box barge.
//!
//! The reference figures are copied into `tests/reference/` (their source is noted in the
//! files).

#![allow(clippy::needless_range_loop)]

use nalgebra::Point3;
use nalgebra::Vector3;
use seaload::bem::kernel::C64;
use seaload::bem::mesh::{BemMesh, Symmetry};
use seaload::bem::panel::Panel;
use seaload::bem::solve::{LinearSolver, RankineStorage, Solution, SolveOptions, solve};
use serde_json::Value;
use std::f64::consts::PI;

/// Hemisphere of radius `r` centred at the origin, by the recipe of
/// `tests/reference/hemisphere_capytaine.json` (`mesh_recipe`).
fn hemisphere(r: f64, n_theta: usize, n_phi: usize) -> Vec<Panel> {
    let v = |i: usize, j: usize| {
        let th = 0.5 * PI * i as f64 / n_theta as f64;
        let ph = 2.0 * PI * (j % n_phi) as f64 / n_phi as f64;
        Point3::new(
            r * th.sin() * ph.cos(),
            r * th.sin() * ph.sin(),
            -r * th.cos(),
        )
    };
    let mut panels = Vec::new();
    for i in 0..n_theta {
        for j in 0..n_phi {
            let p = if i == 0 {
                Panel::triangle(Point3::new(0.0, 0.0, -r), v(1, j + 1), v(1, j))
            } else {
                Panel::quad(v(i, j), v(i, j + 1), v(i + 1, j + 1), v(i + 1, j))
            };
            panels.push(p.unwrap());
        }
    }
    panels
}

/// A quad with its normal turned to `outward` (vertices reversed if needed).
fn oriented(v: [Point3<f64>; 4], outward: Vector3<f64>) -> Panel {
    let p = Panel::quad(v[0], v[1], v[2], v[3]).unwrap();
    if p.normal.dot(&outward) > 0.0 {
        p
    } else {
        Panel::quad(v[3], v[2], v[1], v[0]).unwrap()
    }
}

/// Box barge `l × b × t` (x, y, z extents) centred on x = y = 0 below z = 0, with
/// `nx × ny × nz` panels on bottom and sides; and its lid at `z = −lid_depth`, `nx × ny`
/// panels, normals up.
fn barge(
    (l, b, t): (f64, f64, f64),
    (nx, ny, nz): (usize, usize, usize),
    lid_depth: f64,
) -> (Vec<Panel>, Vec<Panel>) {
    let xs = |i: usize| -0.5 * l + l * i as f64 / nx as f64;
    let ys = |j: usize| -0.5 * b + b * j as f64 / ny as f64;
    let zs = |k: usize| -t + t * k as f64 / nz as f64;
    let p = Point3::new;
    let mut hull = Vec::new();
    let mut lid = Vec::new();
    for i in 0..nx {
        for j in 0..ny {
            let (x0, x1, y0, y1) = (xs(i), xs(i + 1), ys(j), ys(j + 1));
            hull.push(oriented(
                [p(x0, y0, -t), p(x1, y0, -t), p(x1, y1, -t), p(x0, y1, -t)],
                -Vector3::z(),
            ));
            lid.push(oriented(
                [
                    p(x0, y0, -lid_depth),
                    p(x1, y0, -lid_depth),
                    p(x1, y1, -lid_depth),
                    p(x0, y1, -lid_depth),
                ],
                Vector3::z(),
            ));
        }
    }
    for k in 0..nz {
        let (z0, z1) = (zs(k), zs(k + 1));
        for j in 0..ny {
            let (y0, y1) = (ys(j), ys(j + 1));
            for (x, s) in [(0.5 * l, 1.0), (-0.5 * l, -1.0)] {
                hull.push(oriented(
                    [p(x, y0, z0), p(x, y1, z0), p(x, y1, z1), p(x, y0, z1)],
                    s * Vector3::x(),
                ));
            }
        }
        for i in 0..nx {
            let (x0, x1) = (xs(i), xs(i + 1));
            for (y, s) in [(0.5 * b, 1.0), (-0.5 * b, -1.0)] {
                hull.push(oriented(
                    [p(x0, y, z0), p(x1, y, z0), p(x1, y, z1), p(x0, y, z1)],
                    s * Vector3::y(),
                ));
            }
        }
    }
    (hull, lid)
}

fn reference(name: &str) -> Value {
    let path = format!("{}/tests/reference/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn options(omegas: Vec<f64>) -> SolveOptions {
    SolveOptions {
        rho: 1000.0,
        g: 9.81,
        omegas,
        headings_deg: vec![0.0],
        threads: 2,
        ..SolveOptions::default()
    }
}

fn run(mesh: &BemMesh, o: &SolveOptions) -> Solution {
    solve(mesh, o, None, &|_, _| {}).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Compare with Capytaine's same-mesh results: worst relative errors of A_ii, B_ii, |X_i|
/// over the significant diagonal terms.
fn capytaine_errors(n_theta: usize, n_phi: usize, surface_log: bool) -> (f64, f64, f64) {
    let refs = reference("hemisphere_capytaine.json");
    let case = refs["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["n_theta"] == n_theta && c["n_phi"] == n_phi)
        .unwrap();
    let results = case["results"].as_array().unwrap();
    let omegas: Vec<f64> = results
        .iter()
        .map(|r| r["omega"].as_f64().unwrap())
        .collect();
    let mesh = BemMesh::new(hemisphere(1.0, n_theta, n_phi)).detect_symmetry(1e-9);
    let o = SolveOptions {
        surface_log,
        ..options(omegas)
    };
    let sol = run(&mesh, &o);
    let (mut ea, mut eb, mut ex) = (0.0f64, 0.0f64, 0.0f64);
    let dofs = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"];
    for (w, r) in results.iter().enumerate() {
        for i in [0usize, 1, 2] {
            let a_ref = r["added_mass"][i][i].as_f64().unwrap();
            let b_ref = r["radiation_damping"][i][i].as_f64().unwrap();
            let a = sol.results.added_mass[w][i][i];
            let b = sol.results.damping[w][i][i];
            ea = ea.max(rel(a, a_ref));
            if b_ref.abs() > 1.0 {
                eb = eb.max(rel(b, b_ref));
            }
            let x = &r["excitation_force"][dofs[i]];
            let x_ref = x[0].as_f64().unwrap().hypot(x[1].as_f64().unwrap());
            if x_ref > 10.0 {
                let xs = sol.results.excitation.get(w, 0, i).norm();
                ex = ex.max(rel(xs, x_ref));
            }
        }
    }
    (ea, eb, ex)
}

/// Same-mesh agreement with Capytaine to 0.2 % (A, B, |X| of surge, sway, heave at the
/// four frequencies of the reference), with the plain one-point wave rule (Capytaine's)
/// and with the free-surface logarithm integrated (seaload's default).
#[test]
fn hemisphere_300_matches_capytaine_same_mesh() {
    let (ea, eb, ex) = capytaine_errors(10, 30, false);
    eprintln!("one-point: A {ea:.2e} B {eb:.2e} |X| {ex:.2e}");
    assert!(ea < 2e-3 && eb < 2e-3 && ex < 2e-3);
    let (ea, eb, ex) = capytaine_errors(10, 30, true);
    eprintln!("with log: A {ea:.2e} B {eb:.2e} |X| {ex:.2e}");
    assert!(ea < 2e-3 && eb < 2e-3 && ex < 2e-3);
}

/// The 1000- and 3000-panel meshes (heavier: `cargo test --release --test bem -- --ignored`).
#[test]
#[ignore]
fn hemisphere_1000_and_3000_match_capytaine_same_mesh() {
    for (nt, np) in [(20, 50), (30, 100)] {
        let (ea, eb, ex) = capytaine_errors(nt, np, true);
        eprintln!("{} panels: A {ea:.2e} B {eb:.2e} |X| {ex:.2e}", nt * np);
        assert!(ea < 2e-3 && eb < 2e-3 && ex < 2e-3);
    }
}

/// Worst difference between two solutions' A, B and excitation, relative to the largest
/// magnitude of each.
fn max_difference(a: &Solution, b: &Solution) -> f64 {
    let (ra, rb) = (&a.results, &b.results);
    let mut worst = 0.0f64;
    for w in 0..ra.omega.len() {
        let scale_a = ra.added_mass[w]
            .iter()
            .flatten()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let scale_b = ra.damping[w]
            .iter()
            .flatten()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        for i in 0..6 {
            for j in 0..6 {
                worst =
                    worst.max((ra.added_mass[w][i][j] - rb.added_mass[w][i][j]).abs() / scale_a);
                worst = worst.max((ra.damping[w][i][j] - rb.damping[w][i][j]).abs() / scale_b);
            }
        }
        for h in 0..ra.heading_deg.len() {
            let scale = (0..6)
                .map(|j| ra.excitation.get(w, h, j).norm())
                .fold(0.0, f64::max);
            for j in 0..6 {
                worst = worst
                    .max((ra.excitation.get(w, h, j) - rb.excitation.get(w, h, j)).norm() / scale);
            }
        }
    }
    let scale = ra
        .added_mass_inf
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    for i in 0..6 {
        for j in 0..6 {
            worst = worst.max((ra.added_mass_inf[i][j] - rb.added_mass_inf[i][j]).abs() / scale);
        }
    }
    worst
}

#[test]
fn symmetric_and_full_solves_agree() {
    let half = BemMesh::new(hemisphere(1.0, 6, 16)).detect_symmetry(1e-9);
    assert_eq!(half.symmetry, Symmetry::PortStarboard);
    let full = half.to_full();
    let mut o = options(vec![0.0, 1.2, 2.5]);
    o.headings_deg = vec![0.0, 30.0, 135.0];
    let a = run(&half, &o);
    let b = run(&full, &o);
    assert!(a.results.symmetry && !b.results.symmetry);
    let d = max_difference(&a, &b);
    eprintln!("hemisphere symmetric vs full: {d:.2e}");
    assert!(d < 1e-10, "{d}");
    // a barge with a lid
    let (hull, lid) = barge((2.0, 1.0, 0.5), (8, 4, 2), 0.005);
    let mut m = BemMesh::new(hull);
    m.lid = lid;
    let half = m.detect_symmetry(1e-9);
    assert_eq!(half.symmetry, Symmetry::PortStarboard);
    let full = half.to_full();
    let a = run(&half, &o);
    let b = run(&full, &o);
    let d = max_difference(&a, &b);
    eprintln!("barge with lid symmetric vs full: {d:.2e}");
    assert!(d < 1e-10, "{d}");
}

/// The GMRES path of `LinearSolver::Auto` (systems of 1000 unknowns or more) gives the
/// LU's results: both stop at a residual of 1e-10 of the right-hand side.
#[test]
fn gmres_and_lu_solves_agree() {
    let mesh = BemMesh::new(hemisphere(1.0, 20, 60)); // 1200 panels, no symmetry
    let mut o = options(vec![0.8, 1.6, 3.0]);
    o.headings_deg = vec![0.0, 60.0];
    o.linear_solver = LinearSolver::Auto;
    let a = run(&mesh, &o);
    o.linear_solver = LinearSolver::Lu;
    let b = run(&mesh, &o);
    let s = a.linear_solves;
    eprintln!("GMRES {s:?}");
    assert!(s.gmres >= 3, "GMRES took {} of the systems", s.gmres);
    assert_eq!(b.linear_solves.gmres, 0);
    let d = max_difference(&a, &b);
    eprintln!("hemisphere GMRES vs LU: {d:.2e}");
    assert!(d < 1e-8, "{d}");
    // the source strengths too (the field pressure is made of them)
    let (sa, sb) = (&a.sources.radiation[1][2], &b.sources.radiation[1][2]);
    let scale = sb.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let worst = sa
        .iter()
        .zip(sb)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max);
    assert!(worst < 1e-8 * scale, "{worst:e} of {scale:e}");
}

#[test]
fn cached_and_recomputed_rankine_agree() {
    let mesh = BemMesh::new(hemisphere(1.0, 6, 16));
    let mut o = options(vec![1.5]);
    o.rankine_storage = RankineStorage::Cache;
    let a = run(&mesh, &o);
    o.rankine_storage = RankineStorage::Recompute;
    let b = run(&mesh, &o);
    assert!(max_difference(&a, &b) < 1e-12);
}

/// Haskind: `X_j = −iωρ ∫ (φ₀ n_j − φ_j ∂φ₀/∂n) dS` from the radiation potentials on the
/// hull, against the direct Froude–Krylov + diffraction force.
#[test]
fn haskind_relation() {
    let (hull, _) = barge((2.0, 1.0, 0.5), (16, 8, 4), 0.005);
    let mesh = BemMesh::new(hull.clone());
    let mut o = options(vec![1.5, 3.0]);
    o.headings_deg = vec![0.0, 60.0];
    o.rotation_center = Point3::new(0.1, 0.05, -0.1);
    let sol = run(&mesh, &o);
    let centroids: Vec<Point3<f64>> = hull.iter().map(|p| p.centroid).collect();
    let c = o.rotation_center;
    let mut worst = 0.0f64;
    for (iw, &omega) in o.omegas.iter().enumerate() {
        let k = omega * omega / o.g;
        let phi = sol.sources.field_potentials(iw, &centroids);
        for (ib, &beta) in o.headings_deg.iter().enumerate() {
            let (cb, sb) = (beta.to_radians().cos(), beta.to_radians().sin());
            let mut x = [C64::new(0.0, 0.0); 6];
            for (a, p) in hull.iter().enumerate() {
                let q = p.centroid;
                let phi0 = C64::new(0.0, -o.g / omega)
                    * C64::from_polar((k * q.z).exp(), k * (q.x * cb + q.y * sb));
                let dn = phi0
                    * (C64::new(0.0, k * (cb * p.normal.x + sb * p.normal.y)) + k * p.normal.z);
                let r = (q - c).cross(&p.normal);
                let nj = [p.normal.x, p.normal.y, p.normal.z, r.x, r.y, r.z];
                for j in 0..6 {
                    x[j] += (phi0 * nj[j] - phi.radiation[j][a] * dn) * p.area;
                }
            }
            // relative to the largest force (dofs 0-2) or moment (3-5) of this case
            let scale = |r: std::ops::Range<usize>| {
                r.map(|j| sol.results.excitation.get(iw, ib, j).norm())
                    .fold(0.0, f64::max)
            };
            let (sf, sm) = (scale(0..3), scale(3..6));
            for j in 0..6 {
                let h = C64::new(0.0, -omega * o.rho) * x[j];
                let e = sol.results.excitation.get(iw, ib, j);
                let d = (h - e).norm() / if j < 3 { sf } else { sm };
                eprintln!("w {omega} b {beta} dof {j}: haskind {h:.1} direct {e:.1}");
                worst = worst.max(d);
            }
        }
    }
    eprintln!("Haskind worst relative difference {worst:.2e}");
    assert!(worst < 0.01, "{worst}");
}

/// A and B symmetric, B positive semidefinite, on a body without symmetry planes through
/// the rotation centre.
#[test]
fn coefficient_matrices_symmetric_and_damping_semidefinite() {
    let (hull, _) = barge((2.0, 1.0, 0.5), (8, 4, 2), 0.005);
    let mesh = BemMesh::new(hull);
    let mut o = options(vec![1.0, 2.0, 3.5]);
    o.rotation_center = Point3::new(0.3, 0.2, -0.15);
    let sol = run(&mesh, &o);
    let mut worst = 0.0f64;
    for w in 0..o.omegas.len() {
        for m in [&sol.results.added_mass[w], &sol.results.damping[w]] {
            let mat = nalgebra::Matrix6::from_fn(|i, j| m[i][j]);
            let scale = mat.abs().max();
            let asym = (mat - mat.transpose()).abs().max() / scale;
            worst = worst.max(asym);
        }
        let b = nalgebra::Matrix6::from_fn(|i, j| sol.results.damping[w][i][j]);
        let sym = 0.5 * (b + b.transpose());
        let ev = sym.symmetric_eigenvalues();
        let scale = ev.abs().max();
        assert!(
            ev.min() > -1e-3 * scale,
            "B not semidefinite at w {}: {ev}",
            o.omegas[w]
        );
    }
    eprintln!("worst asymmetry of A, B: {worst:.2e}");
    assert!(worst < 0.02, "{worst}");
    let a = nalgebra::Matrix6::from_fn(|i, j| sol.results.added_mass_inf[i][j]);
    assert!((a - a.transpose()).abs().max() < 0.02 * a.abs().max());
}

/// A(ω) approaches the directly solved A(∞) as ω grows (Hulme's heave μ: 0.4771 at ka =
/// 10 against 0.5 at ka = ∞), and A(∞) of heave matches Hulme's limit.
#[test]
fn added_mass_tends_to_infinite_frequency_value() {
    let mesh = BemMesh::new(hemisphere(1.0, 10, 30)).detect_symmetry(1e-9);
    let g: f64 = 9.81;
    let kas = [2.0, 5.0, 10.0];
    let o = options(kas.iter().map(|ka| (ka * g).sqrt()).collect());
    let sol = run(&mesh, &o);
    let norm = o.rho * 2.0 / 3.0 * PI;
    let inf = sol.results.added_mass_inf[2][2] / norm;
    let gaps: Vec<f64> = (0..3)
        .map(|w| (sol.results.added_mass[w][2][2] / norm - inf).abs())
        .collect();
    eprintln!("mu_inf {inf:.4}, gaps {gaps:?}");
    assert!(gaps[0] > gaps[1] && gaps[1] > gaps[2]);
    assert!(gaps[2] < 0.035);
    // constant panels converge at first order: 300 panels are about 3 % high
    assert!(rel(inf, 0.5) < 0.04, "{inf}");
    let surge_inf = sol.results.added_mass_inf[0][0] / norm;
    eprintln!("surge mu_inf {surge_inf:.4}");
    // surge converges more slowly (5 % high at ka = 2 on this mesh too)
    assert!(rel(surge_inf, 0.2732) < 0.08, "{surge_inf}");
}

/// Hulme's values at `ka` for heave (dof 2) or surge (dof 0): (μ, λ if tabulated).
fn hulme(dof: usize, ka: f64) -> (f64, Option<f64>) {
    let h = reference("hulme_hemisphere.json");
    let find = |keys: &str, vals: &str| -> Option<f64> {
        let k = h[if dof == 2 { "heave" } else { "surge" }][keys]
            .as_array()
            .unwrap();
        let v = h[if dof == 2 { "heave" } else { "surge" }][vals]
            .as_array()
            .unwrap();
        k.iter()
            .position(|x| (x.as_f64().unwrap() - ka).abs() < 1e-9)
            .map(|i| v[i].as_f64().unwrap())
    };
    if dof == 2 {
        (find("ka", "mu").unwrap(), find("ka", "lambda"))
    } else {
        (find("ka_mu", "mu").unwrap(), find("ka_lambda", "lambda"))
    }
}

/// μ and λ of heave and surge at the given ka on a hemisphere mesh (radius 1).
fn hemisphere_mu_lambda(n_theta: usize, n_phi: usize, kas: &[f64]) -> Vec<[f64; 4]> {
    let g: f64 = 9.81;
    let mesh = BemMesh::new(hemisphere(1.0, n_theta, n_phi)).detect_symmetry(1e-9);
    let o = options(kas.iter().map(|ka| (ka * g).sqrt()).collect());
    let sol = run(&mesh, &o);
    let norm = o.rho * 2.0 / 3.0 * PI;
    (0..kas.len())
        .map(|w| {
            let om = o.omegas[w];
            let r = &sol.results;
            [
                r.added_mass[w][2][2] / norm,
                r.damping[w][2][2] / (norm * om),
                r.added_mass[w][0][0] / norm,
                r.damping[w][0][0] / (norm * om),
            ]
        })
        .collect()
}

/// Hulme (1982) from two meshes with first-order Richardson extrapolation in the panel
/// size, `f* = 2 f(h/2) − f(h)` (1,024 and 4,096 panels), to 0.5 %: μ relative to Hulme's
/// value, λ relative to the peak of its curve (0.341 heave, 0.406 surge), since λ
/// itself becomes small away from the peak.
#[test]
fn hemisphere_matches_hulme_with_extrapolation() {
    let kas = [0.5, 1.0, 2.0];
    let coarse = hemisphere_mu_lambda(16, 64, &kas);
    let fine = hemisphere_mu_lambda(32, 128, &kas);
    let mut worst = 0.0f64;
    for (w, &ka) in kas.iter().enumerate() {
        for (q, dof) in [(0, 2), (1, 2), (2, 0), (3, 0)] {
            let (mu, lambda) = hulme(dof, ka);
            let exact = if q % 2 == 0 { Some(mu) } else { lambda };
            let Some(exact) = exact else { continue };
            let x = 2.0 * fine[w][q] - coarse[w][q];
            let scale = match q {
                1 => 0.341,
                3 => 0.406,
                _ => exact,
            };
            let e = (x - exact).abs() / scale;
            eprintln!(
                "ka {ka} {}: coarse {:.4} fine {:.4} extrapolated {x:.4} Hulme {exact:.4} ({e:.1e})",
                ["mu33", "lambda33", "mu11", "lambda11"][q],
                coarse[w][q],
                fine[w][q]
            );
            worst = worst.max(e);
        }
    }
    eprintln!("worst against Hulme: {worst:.2e}");
    assert!(worst < 5e-3, "{worst}");
}

/// The first irregular frequency of a box `l × b × t` for the source formulation: the
/// interior Dirichlet eigenmode `φ = cos(πx/l) cos(πy/b) sinh(κ(z + t))`, `κ = π√(1/l² + 1/b²)`,
/// meets the free-surface condition `ω² φ = g ∂φ/∂z` at z = 0 when `ω² = g κ coth(κ t)`.
fn first_irregular_omega(l: f64, b: f64, t: f64, g: f64) -> f64 {
    let kappa = PI * (1.0 / (l * l) + 1.0 / (b * b)).sqrt();
    (g * kappa / (kappa * t).tanh()).sqrt()
}

/// The lid (on z = 0) removes the irregular frequency of a box barge and changes little
/// elsewhere.
#[test]
fn lid_removes_irregular_frequency_of_a_box_barge() {
    let dims = (2.0, 1.0, 0.5);
    let (hull, lid) = barge(dims, (16, 8, 4), 0.0);
    let w_irr = first_irregular_omega(dims.0, dims.1, dims.2, 9.81);
    assert!((w_irr - 6.048).abs() < 1e-3, "{w_irr}");
    let away = [2.0];
    let near: Vec<f64> = (0..13).map(|i| w_irr - 0.24 + 0.04 * i as f64).collect();
    let mut omegas = away.to_vec();
    omegas.extend(&near);
    let o = options(omegas);
    let without = run(&BemMesh::new(hull.clone()).detect_symmetry(1e-9), &o);
    let mut m = BemMesh::new(hull);
    m.lid = lid;
    let with = run(&m.detect_symmetry(1e-9), &o);
    let (a, b) = (&without.results, &with.results);
    let quantities = |r: &seaload::bem::results::HydroResults, w: usize| {
        [
            r.added_mass[w][2][2],
            r.damping[w][2][2],
            r.excitation.get(w, 0, 2).norm(),
            r.added_mass[w][0][0],
            r.damping[w][0][0],
            r.excitation.get(w, 0, 0).norm(),
        ]
    };
    let mut worst_away = 0.0f64;
    for w in 0..away.len() {
        let (qa, qb) = (quantities(a, w), quantities(b, w));
        for q in 0..6 {
            worst_away = worst_away.max(rel(qa[q], qb[q]));
        }
    }
    // near the irregular frequency: the heave quantities without lid jump away from the
    // lid's, and the lid's curve stays smooth (second differences)
    let mut spike = 0.0f64;
    let mut roughness = 0.0f64;
    let off = away.len();
    for i in 0..near.len() {
        let (qa, qb) = (quantities(a, off + i), quantities(b, off + i));
        spike = spike.max(rel(qa[2], qb[2])).max(rel(qa[0], qb[0]));
        if i > 0 && i + 1 < near.len() {
            for q in [0usize, 2] {
                let (l, c, r) = (
                    quantities(b, off + i - 1)[q],
                    qb[q],
                    quantities(b, off + i + 1)[q],
                );
                roughness = roughness.max((c - 0.5 * (l + r)).abs() / c.abs());
            }
        }
    }
    eprintln!(
        "irregular omega {w_irr:.3}: lid on/off away {worst_away:.2e}, spike without lid {spike:.2e}, roughness with lid {roughness:.2e}"
    );
    // the discretisation gap of the two formulations on this mesh (B11 1.1 % at ω = 2,
    // as much as Capytaine's: see `lid_on_off_agree_to_half_percent`)
    assert!(worst_away < 0.015, "{worst_away}");
    assert!(spike > 0.1, "{spike}");
    assert!(roughness < 0.01, "{roughness}");
}

/// A panel from up to four corners, consecutive repeated corners dropped (a quad whose
/// side has shrunk to a point becomes a triangle).
fn panel_of(corners: &[Point3<f64>]) -> Panel {
    let mut v: Vec<Point3<f64>> = Vec::new();
    for &c in corners {
        if v.last()
            .is_none_or(|l: &Point3<f64>| (l - c).norm() > 1e-12)
        {
            v.push(c);
        }
    }
    if v.len() > 3 && (v[0] - v[v.len() - 1]).norm() <= 1e-12 {
        v.pop();
    }
    Panel::new(&v).unwrap()
}

/// `panel_of` with the normal turned to `outward`.
fn oriented_of(mut corners: Vec<Point3<f64>>, outward: Vector3<f64>) -> Panel {
    let p = panel_of(&corners);
    if p.normal.dot(&outward) > 0.0 {
        p
    } else {
        corners.reverse();
        panel_of(&corners)
    }
}

/// Wigley hull `y = ±(b/2)(1 − (2x/l)²)(1 − (z/t)²)`, the port half `y ≥ 0` (with
/// [`Symmetry::PortStarboard`]): `nx × nz` quads on the nodes `x_i = −l/2 + l i/nx`,
/// `z_k = −t + t k/nz`, and a lid on z = 0 of `nx × ny_lid` quads between y = 0 and the
/// waterline chords (triangles at the ends). The recipe of
/// `scripts/capytaine_lid_reference.py`.
fn wigley((l, b, t): (f64, f64, f64), (nx, nz, ny_lid): (usize, usize, usize)) -> BemMesh {
    let half_breadth =
        |x: f64, z: f64| 0.5 * b * (1.0 - (2.0 * x / l).powi(2)) * (1.0 - (z / t).powi(2));
    let xs = |i: usize| -0.5 * l + l * i as f64 / nx as f64;
    let zs = |k: usize| -t + t * k as f64 / nz as f64;
    let mut hull = Vec::new();
    let mut lid = Vec::new();
    for i in 0..nx {
        for k in 0..nz {
            let q = [(i, k), (i + 1, k), (i + 1, k + 1), (i, k + 1)]
                .map(|(a, c)| Point3::new(xs(a), half_breadth(xs(a), zs(c)), zs(c)));
            hull.push(oriented_of(q.to_vec(), Vector3::y()));
        }
        for j in 0..ny_lid {
            let q = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)].map(|(a, c)| {
                Point3::new(
                    xs(a),
                    half_breadth(xs(a), 0.0) * c as f64 / ny_lid as f64,
                    0.0,
                )
            });
            lid.push(oriented_of(q.to_vec(), Vector3::z()));
        }
    }
    BemMesh {
        hull,
        lid,
        symmetry: Symmetry::PortStarboard,
    }
}

/// Worst relative difference of the diagonal added mass and damping of `dofs` between a
/// solution and a case of `tests/reference/lid_capytaine.json` (`with_lid` or
/// `without_lid`), over the case's frequencies (the solve's frequencies in that order).
fn lid_capytaine_error(sol: &Solution, case: &Value, dofs: &[(&str, usize)]) -> f64 {
    let mut worst = 0.0f64;
    for (w, row) in case.as_array().unwrap().iter().enumerate() {
        assert_eq!(row["omega"].as_f64().unwrap(), sol.results.omega[w]);
        for &(name, i) in dofs {
            let a = row[name]["added_mass"].as_f64().unwrap();
            let b = row[name]["damping"].as_f64().unwrap();
            worst = worst
                .max(rel(sol.results.added_mass[w][i][i], a))
                .max(rel(sol.results.damping[w][i][i], b));
        }
    }
    worst
}

/// The lid rows against Capytaine 3.0.0 with the same lid (and without) on the
/// 16 × 8 × 4 box barge at ω = 2 and 3.5 rad/s, heave and surge A and B. Before the lid
/// rows were fixed (jump term ½ with the lid normal up instead of 1 with it down),
/// seaload's B11 at 3.5 rad/s was 16 % off Capytaine's with the same lid.
#[test]
fn lid_matches_capytaine_on_a_box_barge() {
    let refs = reference("lid_capytaine.json");
    let (hull, lid) = barge((2.0, 1.0, 0.5), (16, 8, 4), 0.0);
    let o = options(vec![2.0, 3.5]);
    let dofs = [("Heave", 2), ("Surge", 0)];
    let without = run(&BemMesh::new(hull.clone()).detect_symmetry(1e-9), &o);
    let mut m = BemMesh::new(hull);
    m.lid = lid;
    let with = run(&m.detect_symmetry(1e-9), &o);
    let e_without = lid_capytaine_error(&without, &refs["barge"]["without_lid"], &dofs);
    let e_with = lid_capytaine_error(&with, &refs["barge"]["with_lid"], &dofs);
    eprintln!("barge against Capytaine: without lid {e_without:.2e}, with lid {e_with:.2e}");
    assert!(e_without < 2e-3, "{e_without}");
    assert!(e_with < 2e-3, "{e_with}");
}

/// Lid on/off on a box barge away from irregular frequencies: their difference is the
/// discretisation error of two different integral equations, first order in the panel
/// size (Capytaine's lid on/off differ as much: `lid_capytaine.json`, B11 4.2 % at
/// 3.5 rad/s on 16 × 8 × 4). Halving the panels must halve it, and on the 32 × 16 × 8
/// mesh heave must agree to 0.5 %.
#[test]
fn lid_on_off_agree_to_half_percent() {
    let o = options(vec![2.0, 3.5]);
    let gaps = |n: (usize, usize, usize)| {
        let (hull, lid) = barge((2.0, 1.0, 0.5), n, 0.0);
        let a = run(&BemMesh::new(hull.clone()).detect_symmetry(1e-9), &o);
        let mut m = BemMesh::new(hull);
        m.lid = lid;
        let b = run(&m.detect_symmetry(1e-9), &o);
        let mut g = Vec::new();
        for w in 0..2 {
            for i in [2, 0] {
                g.push(rel(
                    b.results.added_mass[w][i][i],
                    a.results.added_mass[w][i][i],
                ));
                g.push(rel(b.results.damping[w][i][i], a.results.damping[w][i][i]));
            }
        }
        g
    };
    let coarse = gaps((16, 8, 4));
    let fine = gaps((32, 16, 8));
    eprintln!("lid on/off [w][A33 B33 A11 B11]: 16x8x4 {coarse:.4?}; 32x16x8 {fine:.4?}");
    for (c, f) in coarse.iter().zip(&fine) {
        if *c > 2e-3 {
            assert!(*f < 0.7 * c, "{f} vs {c}");
        }
    }
    for w in 0..2 {
        assert!(fine[4 * w] < 5e-3 && fine[4 * w + 1] < 5e-3, "{fine:?}");
    }
}

/// A ship-like hull: a Wigley hull (l = 100 m, 144 half-hull and 72 half-lid panels,
/// symmetry) at ω = 0.6 rad/s, below its first irregular frequency. Heave with and
/// without lid agree to 0.5 %, and the lid changes every diagonal A and B of heave, sway
/// and surge by the same factor as in Capytaine 3.0.0 on the same meshes, to 2e-3 (the
/// ratio cancels what the two codes do differently on warped quads, up to 0.8 % in sway
/// without lid). At 1.0 rad/s (printed, not asserted) the factors differ by up to 0.8 %
/// (A33): the two codes integrate the wave term between neighbouring lid panels
/// differently (seaload its free-surface logarithm, Capytaine one point), and the
/// difference falls to 0.27 % on the 48 × 12 × 6 mesh. Before the lid rows were fixed
/// the lid moved the irregular frequency down by √3.
#[test]
fn lid_on_a_wigley_hull_agrees_with_no_lid_and_capytaine() {
    let refs = reference("lid_capytaine.json");
    let m = wigley((100.0, 10.0, 6.25), (24, 6, 3));
    let o = options(vec![0.6, 1.0]);
    let without = run(
        &BemMesh {
            lid: Vec::new(),
            ..m.clone()
        },
        &o,
    );
    let with = run(&m, &o);
    let (a, b) = (&without.results, &with.results);
    let heave = [
        rel(b.added_mass[0][2][2], a.added_mass[0][2][2]),
        rel(b.damping[0][2][2], a.damping[0][2][2]),
    ];
    let (c_without, c_with) = (
        refs["wigley"]["without_lid"].as_array().unwrap(),
        refs["wigley"]["with_lid"].as_array().unwrap(),
    );
    let mut worst_ratio = 0.0f64;
    for w in 0..2 {
        assert_eq!(c_with[w]["omega"].as_f64().unwrap(), o.omegas[w]);
        for (name, i) in [("Heave", 2), ("Sway", 1), ("Surge", 0)] {
            let c = |case: &Value, q: &str| case[name][q].as_f64().unwrap();
            let ours = [
                b.added_mass[w][i][i] / a.added_mass[w][i][i],
                b.damping[w][i][i] / a.damping[w][i][i],
            ];
            let theirs = [
                c(&c_with[w], "added_mass") / c(&c_without[w], "added_mass"),
                c(&c_with[w], "damping") / c(&c_without[w], "damping"),
            ];
            for q in 0..2 {
                eprintln!(
                    "wigley w {} {name} {}: lid factor {:.5}, Capytaine's {:.5}",
                    o.omegas[w],
                    ["A", "B"][q],
                    ours[q],
                    theirs[q]
                );
                if w == 0 {
                    worst_ratio = worst_ratio.max((ours[q] - theirs[q]).abs());
                }
            }
        }
    }
    let e_without = lid_capytaine_error(
        &without,
        &refs["wigley"]["without_lid"],
        &[("Heave", 2), ("Sway", 1), ("Surge", 0)],
    );
    eprintln!(
        "wigley: heave lid on/off at 0.6 rad/s A {:.2e} B {:.2e}; lid factor against Capytaine's {worst_ratio:.2e}; without lid against Capytaine {e_without:.2e}",
        heave[0], heave[1]
    );
    assert!(heave[0] < 5e-3 && heave[1] < 5e-3, "{heave:?}");
    assert!(worst_ratio < 2e-3, "{worst_ratio}");
    assert!(e_without < 1e-2, "{e_without}");
}

/// Truncated vertical cylinder (radius `r`, draft `t`), whole body: `n_theta × n_z` side
/// quads and `n_theta × n_r` bottom panels (triangles at the centre), the recipe of
/// `scripts/capytaine_finite_depth_reference.py`.
fn truncated_cylinder(
    (r, t): (f64, f64),
    (n_theta, n_z, n_r): (usize, usize, usize),
) -> Vec<Panel> {
    let th = |j: usize| 2.0 * PI * j as f64 / n_theta as f64;
    let zs = |k: usize| -t + t * k as f64 / n_z as f64;
    let rs = |i: usize| r * i as f64 / n_r as f64;
    let mut panels = Vec::new();
    for j in 0..n_theta {
        let mid = 0.5 * (th(j) + th(j + 1));
        for k in 0..n_z {
            let q = [(j, k), (j + 1, k), (j + 1, k + 1), (j, k + 1)]
                .map(|(a, c)| Point3::new(r * th(a).cos(), r * th(a).sin(), zs(c)));
            panels.push(oriented_of(
                q.to_vec(),
                Vector3::new(mid.cos(), mid.sin(), 0.0),
            ));
        }
        for i in 0..n_r {
            let q = [(i, j), (i, j + 1), (i + 1, j + 1), (i + 1, j)]
                .map(|(a, b)| Point3::new(rs(a) * th(b).cos(), rs(a) * th(b).sin(), -t));
            let q = if i == 0 {
                vec![q[0], q[2], q[3]]
            } else {
                q.to_vec()
            };
            panels.push(oriented_of(q, -Vector3::z()));
        }
    }
    panels
}

/// Finite depth (issue: heave of a truncated cylinder against Capytaine's finite-depth
/// result, down to kh = 0.1): radius 1 m, draft 0.5 m, depth 1.5 m, same mesh (192
/// panels, symmetry), kh = 0.1 (Capytaine's FinGreen3D: its Delhommeau function stops at
/// kh = 0.1), 0.3 and 1 (Delhommeau): heave A33, B33 and |X3| to 2.5 % (measured: 2.0 %,
/// B33 at kh = 0.1; 1.45 %, A33 at kh = 0.3; the rest ≤ 1.2e-3). That is the reference's
/// own uncertainty: Capytaine's two finite-depth functions differ by 1.2 % (A33) and
/// 3.4 % (B33) at kh = 0.3 (`Heave_FinGreen3D`). At kh = 3 (printed, not asserted)
/// seaload's B33 and |X3| are 4 % above Delhommeau's; there Capytaine's two functions
/// differ by 5 % in A33, and seaload keeps the deep-water ratio of B33 to its
/// far-field value from |X3| (1.064 at h = 1.5 and 3 m, 1.067 in deep water) where
/// Capytaine's moves (1.018 and 0.924 at h = 1.5 m). The analytic solution decides
/// (`finite_depth_cylinder_converges_to_the_analytic_solution`): seaload converges to
/// it; Capytaine's same-mesh A33 at kh = 0.3 equals it although this mesh's
/// discretisation error is 1.4 %.
#[test]
fn finite_depth_cylinder_matches_capytaine() {
    let refs = reference("finite_depth_capytaine.json");
    let rows = refs["results"].as_array().unwrap();
    let depth = refs["depth"].as_f64().unwrap();
    let omegas: Vec<f64> = rows.iter().map(|r| r["omega"].as_f64().unwrap()).collect();
    let mesh = BemMesh::new(truncated_cylinder((1.0, 0.5), (32, 3, 4))).detect_symmetry(1e-9);
    assert_eq!(mesh.symmetry, Symmetry::PortStarboard);
    let o = SolveOptions {
        depth: Some(depth),
        ..options(omegas)
    };
    let sol = run(&mesh, &o);
    let r = &sol.results;
    assert_eq!(r.depth, Some(depth));
    let mut worst = [0.0f64; 3];
    for (w, row) in rows.iter().enumerate() {
        let kh = row["kh"].as_f64().unwrap();
        assert!(
            (r.wavenumber[w] * depth - kh).abs() < 1e-9 * kh,
            "{}",
            r.wavenumber[w]
        );
        for (name, i) in [("Heave", 2usize), ("Surge", 0)] {
            let c = &row[name];
            let e = [
                rel(r.added_mass[w][i][i], c["added_mass"].as_f64().unwrap()),
                rel(r.damping[w][i][i], c["damping"].as_f64().unwrap()),
                rel(
                    r.excitation.get(w, 0, i).norm(),
                    c["excitation_abs"].as_f64().unwrap(),
                ),
            ];
            eprintln!(
                "kh {kh} {name}: A {:.4e} ({:.2e}) B {:.4e} ({:.2e}) |X| {:.4e} ({:.2e})",
                r.added_mass[w][i][i],
                e[0],
                r.damping[w][i][i],
                e[1],
                r.excitation.get(w, 0, i).norm(),
                e[2]
            );
            if name == "Heave" && kh < 2.0 {
                for q in 0..3 {
                    worst[q] = worst[q].max(e[q]);
                }
            }
        }
    }
    eprintln!(
        "finite depth heave against Capytaine, kh <= 1: A {:.2e} B {:.2e} |X| {:.2e}",
        worst[0], worst[1], worst[2]
    );
    assert!(worst.iter().all(|&e| e < 0.025), "{worst:?}");
}

/// Deep limit of the finite-depth solve: the cylinder in 20 m of water (kh = 40 at
/// ω = 4.42 rad/s) gives the deep-water A33, B33, |X3|, |X1| and A(∞) to 1e-3, and in 3 m
/// its A(∞) (sea-bed images) lies above the deep one and below the one in 1.5 m.
#[test]
fn finite_depth_tends_to_deep_water() {
    let mesh = BemMesh::new(truncated_cylinder((1.0, 0.5), (32, 3, 4))).detect_symmetry(1e-9);
    let o = options(vec![4.418]);
    let deep = run(&mesh, &o).results;
    let at = |h: f64| {
        run(
            &mesh,
            &SolveOptions {
                depth: Some(h),
                ..o.clone()
            },
        )
        .results
    };
    let far = at(20.0);
    let q = |r: &seaload::bem::results::HydroResults| {
        [
            r.added_mass[0][2][2],
            r.damping[0][2][2],
            r.excitation.get(0, 0, 2).norm(),
            r.excitation.get(0, 0, 0).norm(),
            r.added_mass_inf[2][2],
            r.added_mass_inf[0][0],
        ]
    };
    let (a, b) = (q(&deep), q(&far));
    let worst = (0..6).map(|i| rel(b[i], a[i])).fold(0.0, f64::max);
    let shallow = [at(3.0).added_mass_inf[2][2], at(1.5).added_mass_inf[2][2]];
    eprintln!(
        "depth 20 m against deep: {worst:.2e}; A33(inf) deep {:.4e}, 3 m {:.4e}, 1.5 m {:.4e}",
        a[4], shallow[0], shallow[1]
    );
    assert!(worst < 1e-3, "{worst}");
    assert!(a[4] < shallow[0] && shallow[0] < shallow[1]);
}

/// A depth that is not positive, a body through the sea bed and ω = 0 in finite depth are
/// errors, not panics.
#[test]
fn finite_depth_input_errors() {
    use seaload::bem::solve::SolveError;
    let mesh = BemMesh::new(truncated_cylinder((1.0, 0.5), (8, 1, 1)));
    let with = |depth: f64, omegas: Vec<f64>| {
        solve(
            &mesh,
            &SolveOptions {
                depth: Some(depth),
                ..options(omegas)
            },
            None,
            &|_, _| {},
        )
        .map(|_| ())
    };
    assert!(matches!(
        with(-1.0, vec![1.0]),
        Err(SolveError::InvalidDepth { .. })
    ));
    assert!(matches!(
        with(f64::NAN, vec![1.0]),
        Err(SolveError::InvalidDepth { .. })
    ));
    assert!(matches!(
        with(0.4, vec![1.0]),
        Err(SolveError::BelowSeaBed { .. })
    ));
    assert!(matches!(
        with(2.0, vec![0.0, 1.0]),
        Err(SolveError::FiniteDepth { .. })
    ));
    // k0 h below the finite-depth function's range
    assert!(matches!(
        with(2.0, vec![0.01]),
        Err(SolveError::FiniteDepth { .. })
    ));
}

/// Finite depth against the analytic heave coefficients of the same cylinder (radius 1 m,
/// draft 0.5 m, depth 1.5 m; Yeung's matched eigenfunctions,
/// `scripts/truncated_cylinder_finite_depth.py`, converged to 1e-4) at kh = 0.1, 0.3, 1,
/// 3. Constant panels converge to first order in the panel size: from the 192- and
/// 768-panel meshes, the extrapolation `2·fine − coarse` must lie within 1 % of the
/// analytic A33 and B33 for kh ≤ 1 (measured ≤ 0.7 %) and 2.5 % at kh = 3 (2.1 %, B33),
/// and the finer mesh must be the closer one where the coarse one is off by more than
/// 0.5 % (A33 at kh = 1 crosses the exact value: 1e-4 on the coarse mesh).
#[test]
fn finite_depth_cylinder_converges_to_the_analytic_solution() {
    let refs = reference("truncated_cylinder_finite_depth.json");
    let rows = refs["results"].as_array().unwrap();
    let depth = refs["depth"].as_f64().unwrap();
    let omegas: Vec<f64> = rows.iter().map(|r| r["omega"].as_f64().unwrap()).collect();
    let solve_on = |n: (usize, usize, usize)| {
        let mesh = BemMesh::new(truncated_cylinder((1.0, 0.5), n)).detect_symmetry(1e-9);
        let o = SolveOptions {
            depth: Some(depth),
            ..options(omegas.clone())
        };
        run(&mesh, &o).results
    };
    let coarse = solve_on((32, 3, 4));
    let fine = solve_on((64, 6, 8));
    for (w, row) in rows.iter().enumerate() {
        let kh = row["kh"].as_f64().unwrap();
        let exact = [
            row["added_mass"].as_f64().unwrap(),
            row["damping"].as_f64().unwrap(),
        ];
        let c = [coarse.added_mass[w][2][2], coarse.damping[w][2][2]];
        let f = [fine.added_mass[w][2][2], fine.damping[w][2][2]];
        for q in 0..2 {
            let extrapolated = 2.0 * f[q] - c[q];
            let e = rel(extrapolated, exact[q]);
            eprintln!(
                "kh {kh} {}: exact {:.5e}, 192 panels {:.2e}, 768 {:.2e}, extrapolated {e:.2e}",
                ["A33", "B33"][q],
                exact[q],
                rel(c[q], exact[q]),
                rel(f[q], exact[q])
            );
            assert!(e < if kh < 2.0 { 0.01 } else { 0.025 }, "kh {kh} {q}: {e}");
            if rel(c[q], exact[q]) > 5e-3 {
                assert!(rel(f[q], exact[q]) < rel(c[q], exact[q]), "kh {kh} {q}");
            }
        }
    }
}

/// The λ/8 panel check uses the finite-depth wavenumber: the same panels pass in deep
/// water and fail in shallow water, where the waves are shorter.
#[test]
fn panel_size_check_uses_the_finite_depth_wavelength() {
    use seaload::bem::checks::{Warning, check};
    let mesh = BemMesh::new(truncated_cylinder((1.0, 0.5), (16, 2, 2)));
    let max_radius = mesh.hull.iter().map(|p| p.radius).fold(0.0, f64::max);
    // deep water λ/8 = 1.05 max_radius: no warning
    let omega = (PI * 9.81 / (4.0 * 1.05 * max_radius)).sqrt();
    let deep = options(vec![omega]);
    let too_large = |w: &[Warning]| {
        w.iter()
            .any(|w| matches!(w, Warning::PanelsTooLarge { .. }))
    };
    assert!(!too_large(&check(&mesh, &deep, 0)));
    // in 0.55 m of water k₀ > 1.05 ν at this frequency: the check fires
    let shallow = SolveOptions {
        depth: Some(0.55),
        ..deep.clone()
    };
    let nu = omega * omega / 9.81;
    assert!(seaload::bem::green::finite_depth::wavenumber(nu, 0.55) > 1.05 * nu);
    assert!(too_large(&check(&mesh, &shallow, 0)));
}

/// A mesh whose dense systems the machine cannot hold is refused before anything is
/// allocated, with the estimate (issue 24 item 13: `hydro.panels = 100000` had aborted
/// in faer's allocation at 116 GB). 400,000 panels (not symmetric): 2.6 TB of matrices.
#[cfg(target_os = "linux")]
#[test]
fn a_solve_beyond_the_machines_memory_is_refused_with_the_estimate() {
    use seaload::bem::solve::{Precision, SolveError, memory_needed_bytes};
    let available = seaload::bem::cpu::available_memory_bytes().expect("/proc/meminfo");
    let side = 632;
    let h = 0.01;
    let mut hull = Vec::with_capacity(side * side);
    for i in 0..side {
        for j in 0..side {
            let (x, y) = (i as f64 * h, j as f64 * h);
            hull.push(oriented(
                [
                    Point3::new(x, y, -1.0),
                    Point3::new(x + h, y, -1.0),
                    Point3::new(x + h, y + h, -1.0),
                    Point3::new(x, y + h, -1.0),
                ],
                Vector3::new(0.0, 0.0, -1.0),
            ));
        }
    }
    let n = hull.len();
    let mesh = BemMesh {
        hull,
        lid: Vec::new(),
        symmetry: Symmetry::None,
    };
    let e = solve(&mesh, &options(vec![1.0]), None, &|_, _| {}).unwrap_err();
    let needed = memory_needed_bytes(n, 1, n, 1, 1, Precision::Mixed);
    // 16 bytes per entry of the f64 system and 8 of its f32 copy, at least
    assert!(needed >= 24 * (n as u64) * (n as u64));
    match &e {
        SolveError::NotEnoughMemory {
            unknowns,
            needed_bytes,
            available_bytes,
        } => {
            assert_eq!(*unknowns, n);
            assert!(*needed_bytes >= needed && *needed_bytes > *available_bytes);
            assert!(available_bytes.abs_diff(available) < available / 2 + (1 << 30));
        }
        other => panic!("{other:?}"),
    }
    let text = e.to_string();
    assert!(text.contains("GB for 399424 unknowns"), "{text}");
}

/// The zero-frequency limit (`zero_frequency_limit`, for the WAMIT `.1` file's `PER = −1`
/// block, issue 24 item 16) of the hemisphere against Hulme's (1982) ka = 0 limits
/// (μ33 = 0.831, μ11 = 0.5), extrapolated from 1,024 and 4,096 panels as above, to
/// 0.5 %; and the same numbers as a solve with ω = 0 among the frequencies.
#[test]
fn zero_frequency_limit_matches_hulme() {
    let limits = &reference("hulme_hemisphere.json")["limits"];
    let mu = |n_theta: usize, n_phi: usize| -> (f64, f64, [[f64; 6]; 6]) {
        let mesh = BemMesh::new(hemisphere(1.0, n_theta, n_phi)).detect_symmetry(1e-9);
        let o = SolveOptions {
            zero_frequency_limit: true,
            ..options(Vec::new())
        };
        let a0 = run(&mesh, &o).results.added_mass_zero.unwrap();
        let norm = o.rho * 2.0 / 3.0 * PI;
        (a0[2][2] / norm, a0[0][0] / norm, a0)
    };
    let (h_coarse, s_coarse, a_coarse) = mu(16, 64);
    let (h_fine, s_fine, _) = mu(32, 128);
    for (name, coarse, fine, key) in [
        ("mu33", h_coarse, h_fine, "heave_mu_ka_0"),
        ("mu11", s_coarse, s_fine, "surge_mu_ka_0"),
    ] {
        let exact = limits[key].as_f64().unwrap();
        let x = 2.0 * fine - coarse;
        let e = (x - exact).abs() / exact;
        eprintln!(
            "ka 0 {name}: coarse {coarse:.4} fine {fine:.4} extrapolated {x:.4} Hulme {exact} ({e:.1e})"
        );
        assert!(e < 5e-3, "{name}: {e}");
    }
    // the same problem as ω = 0 among the frequencies
    let mesh = BemMesh::new(hemisphere(1.0, 16, 64)).detect_symmetry(1e-9);
    let listed = run(&mesh, &options(vec![0.0])).results;
    assert_eq!(listed.added_mass_zero, Some(listed.added_mass[0]));
    let scale = a_coarse[2][2].abs();
    for i in 0..6 {
        for j in 0..6 {
            let d = (listed.added_mass[0][i][j] - a_coarse[i][j]).abs();
            assert!(d <= 1e-9 * scale, "[{i}][{j}]: {d:e}");
        }
    }
}

/// A mesh the solver cannot take is refused before the solve, naming the panel and where
/// it is (issue 24 item 15: a hemisphere lifted out of the water failed as a singular
/// system, "overlapping panels?"): panels above the water, and a repeated panel (two
/// equal rows). A hemisphere just touching the water passes.
#[test]
fn panels_above_water_and_repeated_panels_are_refused_by_name() {
    use seaload::bem::mesh::{MeshPanelError, PanelFault};
    use seaload::bem::solve::SolveError;
    let lift = |panels: &[Panel], dz: f64| -> Vec<Panel> {
        panels
            .iter()
            .map(|p| {
                let v: Vec<Point3<f64>> = p
                    .vertices()
                    .iter()
                    .map(|v| Point3::new(v.x, v.y, v.z + dz))
                    .collect();
                Panel::new(&v).unwrap()
            })
            .collect()
    };
    let o = SolveOptions {
        linear_solver: LinearSolver::Lu,
        ..options(vec![1.0])
    };
    let panels = hemisphere(1.0, 8, 16);
    let lifted = lift(&panels, 0.2);
    let top = |p: &Panel| p.vertices().iter().map(|v| v.z).fold(f64::MIN, f64::max);
    let first = lifted.iter().position(|p| top(p) > 0.0).unwrap();
    let count = lifted.iter().filter(|p| top(p) > 0.0).count();
    let e = solve(&BemMesh::new(lifted.clone()), &o, None, &|_, _| {}).unwrap_err();
    match &e {
        SolveError::Panel(MeshPanelError {
            index,
            lid: false,
            fault: PanelFault::AboveWater { corner, others },
        }) => {
            assert_eq!(*index, first);
            assert_eq!(corner[2], top(&lifted[first]));
            assert_eq!(*others, count - 1, "{e}");
        }
        _ => panic!("{e:?}"),
    }
    let msg = e.to_string();
    assert!(
        msg.starts_with("hull panel ") && msg.contains("m above the calm water z = 0"),
        "{msg}"
    );
    // a rise of 1e-5 of the panel size is round-off of a file, not a panel above water
    let r = panels.iter().map(|p| p.radius).fold(f64::MAX, f64::min);
    let ok = solve(&BemMesh::new(lift(&panels, 1e-5 * r)), &o, None, &|_, _| {});
    assert!(ok.is_ok(), "{:?}", ok.err());
    let mut twice = panels.clone();
    twice.push(panels[5].clone());
    let e = solve(&BemMesh::new(twice), &o, None, &|_, _| {}).unwrap_err();
    assert!(
        matches!(
            &e,
            SolveError::Panel(MeshPanelError {
                index: 128,
                fault: PanelFault::Duplicate { first: 5, .. },
                ..
            })
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("hull panel 6 (1-based)"), "{e}");
}
