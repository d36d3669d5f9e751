//! Pressure transfer to the FEM mesh (issue 8): the pressure from the source strengths
//! against Capytaine 3.0.0's at the same points around the hemisphere; nodal forces that
//! sum to the FEM-integrated rigid-body coefficients; FEM-integrated ("struct") against
//! hydro-mesh ("hydro") coefficients on the barge, Wigley and frigate fixtures; Gauss-order
//! convergence; the projection out of the hydro mesh; the binary file read back.
//!
//! The Capytaine values are in `tests/reference/hemisphere_pressure_capytaine.json`, made
//! by `tests/reference/make_hemisphere_pressure.py` (the test never runs Python).

#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;

use nalgebra::{Matrix3, Point3};
use seaload::bem::kernel::C64;
use seaload::bem::mesh::BemMesh;
use seaload::bem::panel::Panel;
use seaload::bem::solve::{Solution, SolveOptions, solve};
use seaload::fixture::{self, BargeParams, Fixture, FrigateParams, WigleyParams};
use seaload::hull::{Hull, HullOptions, Selection, extract_hull};
use seaload::hydromesh::{MeshOptions, PanelSize, build_mesh};
use seaload::hydrostatics::{BalanceOptions, FloatingPosition, Surface, TriSurface, balance};
use seaload::model::mass::mass_model;
use seaload::transfer::points::nearest;
use seaload::transfer::storage::{self, Precision, StorageError};
use seaload::transfer::{ComparisonRow, Transfer, TransferOptions, transfer};
use serde_json::Value;

// ---------------------------------------------------------------------------------------
// set-up: fixture → hull → balance → hydro mesh → solve → transfer

struct Case {
    hull: Hull,
    position: FloatingPosition,
    mesh: BemMesh,
    solution: Solution,
}

fn setup(fx: &Fixture, quad_order: usize, panels: usize, omegas: &[f64], headings: &[f64]) -> Case {
    setup_at_speed(fx, quad_order, panels, omegas, headings, 0.0)
}

/// [`setup`] with the BEM solved at forward speed `speed_m_s` (m/s).
fn setup_at_speed(
    fx: &Fixture,
    quad_order: usize,
    panels: usize,
    omegas: &[f64],
    headings: &[f64],
    speed_m_s: f64,
) -> Case {
    let hull = extract_hull(
        &fx.model,
        &HullOptions {
            selection: Selection::Pids(fx.design.outer_shell_pids.clone()),
            quad_order,
            ..HullOptions::default()
        },
    )
    .unwrap();
    let mass = mass_model(&fx.model).unwrap().properties();
    let tri = TriSurface::new(&Surface::from_hull(&hull).unwrap()).unwrap();
    let bal = balance(&tri, &mass, &BalanceOptions::default()).unwrap();
    let position = bal.position;
    let built = build_mesh(
        &tri,
        &position,
        &MeshOptions {
            size: PanelSize::Panels(panels),
            // the convergence study measures its own error
            max_volume_error_rel: f64::INFINITY,
            ..MeshOptions::default()
        },
    )
    .unwrap();
    let mesh = BemMesh::from_hydro_mesh(
        &built.mesh,
        false,
        built.mesh.symmetric_y,
        &Point3::origin(),
    )
    .unwrap();
    let mut cg = position.to_earth(&mass.cg_model);
    if built.mesh.symmetric_y {
        cg.y = 0.0;
    }
    let solution = solve(
        &mesh,
        &SolveOptions {
            rotation_center: cg,
            omegas: omegas.to_vec(),
            headings_deg: headings.to_vec(),
            threads: 2,
            speed_m_s,
            ..SolveOptions::default()
        },
        None,
        &|_, _| {},
    )
    .unwrap();
    Case {
        hull,
        position,
        mesh,
        solution,
    }
}

fn run_transfer(c: &Case) -> Transfer {
    transfer(
        &c.hull,
        &c.position,
        &c.mesh,
        &c.solution,
        &TransferOptions {
            threads: 2,
            ..TransferOptions::default()
        },
        &|_, _| {},
    )
    .unwrap()
}

fn barge() -> Fixture {
    fixture::barge(&BargeParams {
        element_size_m: 1.5,
        ..BargeParams::default()
    })
    .unwrap()
}

fn wigley() -> Fixture {
    fixture::wigley(&WigleyParams {
        element_size_m: 1.0,
        ..WigleyParams::default()
    })
    .unwrap()
}

fn frigate() -> Fixture {
    fixture::frigate(&FrigateParams::default()).unwrap()
}

fn print_rows(name: &str, rows: &[ComparisonRow]) {
    eprintln!("{name}: struct vs hydro");
    for r in rows {
        eprintln!(
            "  {:8} scale {:11.4e}  max diff {:10.3e}  rel {:9.2e}{}",
            r.name,
            r.scale,
            r.max_diff,
            r.rel,
            if r.significant { "" } else { "  (negligible)" }
        );
    }
}

fn worst(rows: &[ComparisonRow], prefix: &str) -> f64 {
    assert!(
        rows.iter()
            .all(|r| r.rel.is_finite() && r.scale.is_finite()),
        "non-finite coefficients"
    );
    rows.iter()
        .filter(|r| r.significant && r.name.starts_with(prefix))
        .map(|r| r.rel)
        .fold(0.0, f64::max)
}

// ---------------------------------------------------------------------------------------
// pressure against Capytaine

/// Hemisphere of radius 1 by the recipe of tests/reference/hemisphere_capytaine.json.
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

fn reference(name: &str) -> Value {
    let path = format!("{}/tests/reference/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn complex(v: &Value) -> C64 {
    C64::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

/// Worst error over the problems and frequencies of the reference, each problem's error
/// being `max_points |p − p_ref| / max_points |p_ref|`. Yaw of a body of revolution
/// radiates nothing (Capytaine's pressures are 1e-14 Pa, round-off): a problem whose
/// pressures are below 1e-9 of the heave problem's is skipped.
fn capytaine_pressure_error(surface_log: bool) -> f64 {
    let refs = reference("hemisphere_pressure_capytaine.json");
    let (nt, np) = (
        refs["n_theta"].as_u64().unwrap() as usize,
        refs["n_phi"].as_u64().unwrap() as usize,
    );
    let points: Vec<Point3<f64>> = refs["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            Point3::new(
                p[0].as_f64().unwrap(),
                p[1].as_f64().unwrap(),
                p[2].as_f64().unwrap(),
            )
        })
        .collect();
    let cases = refs["cases"].as_array().unwrap();
    let omegas: Vec<f64> = cases.iter().map(|c| c["omega"].as_f64().unwrap()).collect();
    let rho = refs["rho"].as_f64().unwrap();
    let mesh = BemMesh::new(hemisphere(nt, np)).detect_symmetry(1e-9);
    let sol = solve(
        &mesh,
        &SolveOptions {
            rho,
            g: refs["g"].as_f64().unwrap(),
            omegas: omegas.clone(),
            headings_deg: vec![0.0],
            threads: 2,
            surface_log,
            ..SolveOptions::default()
        },
        None,
        &|_, _| {},
    )
    .unwrap();
    let pots: Vec<_> = points
        .iter()
        .map(|&x| sol.sources.point_potentials(x))
        .collect();
    // the all-frequency routine (Rankine parts and the logarithm's bracket once per
    // point) gives the per-frequency routine's values (influence rows) to round-off
    for iw in 0..omegas.len() {
        let f = sol.sources.field_potentials(iw, &points);
        for (k, p) in pots.iter().enumerate() {
            for m in 0..6 {
                let (a, b) = (p.radiation[iw][m], f.radiation[m][k]);
                assert!((a - b).norm() <= 1e-11 * b.norm().max(1e-3), "{a} {b}");
            }
            let (a, b) = (p.diffraction[iw][0], f.diffraction[0][k]);
            assert!((a - b).norm() <= 1e-11 * b.norm(), "{a} {b}");
        }
    }
    let dofs = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"];
    let mut worst = 0.0f64;
    for (iw, case) in cases.iter().enumerate() {
        let omega = omegas[iw];
        let iwr = C64::new(0.0, omega * rho);
        let heave_scale = case["radiation_per_unit_displacement"]["Heave"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| complex(v).norm() / omega)
            .fold(0.0, f64::max);
        let mut check = |name: &str, ours: Vec<C64>, theirs: Vec<C64>| {
            let scale = theirs.iter().map(|z| z.norm()).fold(0.0, f64::max);
            if scale < 1e-9 * heave_scale {
                eprintln!(
                    "  omega {omega}: {name:12} scale {scale:10.3e} Pa  (no pressure: skipped)"
                );
                return;
            }
            let err = ours
                .iter()
                .zip(&theirs)
                .map(|(a, b)| (a - b).norm())
                .fold(0.0, f64::max)
                / scale;
            eprintln!("  omega {omega}: {name:12} scale {scale:10.3e} Pa  error {err:.2e}");
            worst = worst.max(err);
        };
        for (m, d) in dofs.iter().enumerate() {
            // Capytaine: per unit displacement; seaload: per unit velocity (−iω X)
            let theirs: Vec<C64> = case["radiation_per_unit_displacement"][d]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| complex(v) / C64::new(0.0, -omega))
                .collect();
            let ours = pots.iter().map(|p| iwr * p.radiation[iw][m]).collect();
            check(d, ours, theirs);
        }
        let theirs = case["diffraction"]
            .as_array()
            .unwrap()
            .iter()
            .map(complex)
            .collect();
        let ours = pots.iter().map(|p| iwr * p.diffraction[iw][0]).collect();
        check("diffraction", ours, theirs);
    }
    worst
}

/// Same mesh, same one-point wave term as Capytaine: 0.5 % at every point, problem and
/// frequency. With seaload's default free-surface logarithm the figure is printed.
#[test]
fn hemisphere_pressure_matches_capytaine() {
    eprintln!("one-point wave term (Capytaine's):");
    let e = capytaine_pressure_error(false);
    eprintln!("worst {e:.2e}");
    assert!(e < 5e-3, "{e}");
    eprintln!("free-surface logarithm integrated (seaload's default):");
    let e = capytaine_pressure_error(true);
    eprintln!("worst {e:.2e}");
    assert!(e < 5e-3, "{e}");
}

// ---------------------------------------------------------------------------------------
// nodal sums

/// `diag(R, R) v`: a force and moment in model axes turned into earth axes.
fn to_earth6<T: Copy + Default + std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T>>(
    r: &Matrix3<f64>,
    v: [T; 6],
) -> [T; 6] {
    let mut out = [T::default(); 6];
    for blk in [0, 3] {
        for i in 0..3 {
            for j in 0..3 {
                out[blk + i] = out[blk + i] + v[blk + j] * r[(i, j)];
            }
        }
    }
    out
}

/// Largest `|v[i][j]|` over all `i` and the forces (`j < 3`) or the moments (`j ≥ 3`).
fn group_scales(v: impl Fn(usize, usize) -> f64) -> [f64; 2] {
    let mut s = [0.0f64; 2];
    for i in 0..6 {
        for j in 0..6 {
            s[j / 3] = s[j / 3].max(v(i, j));
        }
    }
    s
}

/// Sum of the nodal forces and their moments about the CG = the FEM-integrated rigid-body
/// coefficient, for every frequency, mode, heading and A(∞), to 1e-10 of the largest
/// force (or moment) term of the same matrix.
fn assert_nodal_sums(c: &Case, t: &Transfer) {
    let n = &t.nodal;
    // the coefficients are [force][motion]: the resultant of mode i is column i
    let s = &t.struct_coefficients;
    let r = c.position.rotation();
    let r = r.matrix();
    let mut worst = 0.0f64;
    let sc = group_scales(|i, j| s.added_mass_inf[j][i].abs());
    for i in 0..6 {
        let sum = to_earth6(r, n.resultant_model(|a| n.added_mass_inf[a][i]));
        for j in 0..6 {
            worst = worst.max((sum[j] - s.added_mass_inf[j][i]).abs() / sc[j / 3]);
        }
    }
    for iw in 0..n.omega_rad_s.len() {
        let sa = group_scales(|i, j| s.added_mass[iw][j][i].abs());
        let sb = group_scales(|i, j| s.damping[iw][j][i].abs());
        for i in 0..6 {
            let a = to_earth6(r, n.resultant_model(|k| n.added_mass[iw][k][i]));
            let b = to_earth6(r, n.resultant_model(|k| n.damping[iw][k][i]));
            for j in 0..6 {
                worst = worst.max((a[j] - s.added_mass[iw][j][i]).abs() / sa[j / 3]);
                worst = worst.max((b[j] - s.damping[iw][j][i]).abs() / sb[j / 3]);
            }
        }
        for ib in 0..n.heading_deg.len() {
            let d = to_earth6(r, n.resultant_model(|k| n.diffraction[iw][ib][k]));
            let h = to_earth6(r, n.resultant_model(|k| n.froude_krylov[iw][ib][k]));
            let sd = group_scales(|_, j| s.diffraction.get(iw, ib, j).norm());
            let sh = group_scales(|_, j| s.froude_krylov.get(iw, ib, j).norm());
            for j in 0..6 {
                worst = worst.max((d[j] - s.diffraction.get(iw, ib, j)).norm() / sd[j / 3]);
                worst = worst.max((h[j] - s.froude_krylov.get(iw, ib, j)).norm() / sh[j / 3]);
            }
        }
    }
    eprintln!("nodal sums vs FEM-integrated coefficients: worst {worst:.2e}");
    assert!(worst < 1e-10, "{worst}");
    // the library's own sums (what `seaload run` gives the simulation on the FEM shell)
    let g = n.integrated(&c.position);
    let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-10 * scale;
    let sc = group_scales(|i, j| s.added_mass_inf[j][i].abs());
    for i in 0..6 {
        for j in 0..6 {
            assert!(close(
                g.added_mass_inf[i][j],
                s.added_mass_inf[i][j],
                sc[i / 3]
            ));
        }
    }
    for iw in 0..n.omega_rad_s.len() {
        let sb = group_scales(|i, j| s.damping[iw][j][i].abs());
        let sd = group_scales(|_, j| s.diffraction.get(iw, 0, j).norm());
        for i in 0..6 {
            for j in 0..6 {
                assert!(close(g.damping[iw][i][j], s.damping[iw][i][j], sb[i / 3]));
            }
            let e = (g.diffraction.get(iw, 0, i) - s.diffraction.get(iw, 0, i)).norm();
            assert!(e <= 1e-10 * sd[i / 3]);
        }
    }
    for k in 0..3 {
        assert!((g.rotation_center[k] - s.rotation_center[k]).abs() < 1e-9);
    }
}

// ---------------------------------------------------------------------------------------
// the fixtures

/// Barge: the FEM plates and the hydro panels are the same planes, so what differs is
/// only how the potential is integrated: the hydro coefficients take it at the panel
/// centroids (one point per panel), the struct ones at the FEM Gauss points, where the
/// potential of constant-strength panels differs from the centroid value (the self-panel
/// integral of 1/r is largest at the centroid). The difference is the hydro mesh's
/// discretisation error: it falls with the hydro panel size (asserted: at least 2.5× from
/// 600 to 2400 panels), and on 2400 panels every significant coefficient agrees to 2 %,
/// except A(∞) (3 %: sway and yaw, 2.1 % measured) and the roll moments (6 %: the roll
/// moment about a CG above the waterline is a difference of large side and bottom
/// contributions; 5.6 % measured for the roll diffraction moment in 135° seas). Nodal
/// sums to 1e-10.
/// Forward speed (issue 19): the nodal coefficients keep the pressure's `U ∂φ/∂x` (the
/// x-derivative of the potentials at the Gauss points moved into the fluid), with every
/// pair's diffraction at its own encounter frequency. Their sums are the FEM-integrated
/// coefficients to 1e-10, and those equal the hydro mesh's at speed (A, B at the grid's
/// encounter frequencies, excitation at 180° and 135°) as closely as at zero speed on the
/// same 2400 panels.
#[test]
fn barge_struct_matches_hydro_at_speed() {
    let families = ["A", "B", "Ainf", "Fdiff", "Ffk", "Fexc"];
    let fine = setup_at_speed(&barge(), 2, 2400, &[0.5, 0.9], &[180.0, 135.0], 4.85);
    assert!(fine.solution.results.speed_m_s > 0.0);
    let t = run_transfer(&fine);
    assert_nodal_sums(&fine, &t);
    let rows = t.comparison();
    print_rows("barge at 4.85 m/s, 2400 panels", &rows);
    for family in families {
        for roll in [false, true] {
            let keep: Vec<ComparisonRow> = rows
                .iter()
                .filter(|r| r.name.starts_with(family) && (r.name.contains('4') == roll))
                .filter(|r| r.name[family.len()..].starts_with(|c: char| c.is_ascii_digit()))
                .cloned()
                .collect();
            let w = worst(&keep, family);
            eprintln!("{family:5} (roll {roll}): worst {w:.2e} at speed");
            let tolerance = match (family, roll) {
                (_, true) => 0.06,
                ("Ainf", _) => 0.03,
                _ => 0.02,
            };
            assert!(w < tolerance, "{family} (roll {roll}) at speed: {w}");
        }
    }
    // the heave–pitch couplings, where the speed terms are (A35 ≠ A53 at speed)
    let (st, hy) = (&t.struct_coefficients, &t.hydro_coefficients);
    for w in 0..hy.omega.len() {
        for (name, s_m, h_m) in [
            ("A", &st.added_mass[w], &hy.added_mass[w]),
            ("B", &st.damping[w], &hy.damping[w]),
        ] {
            let scale = (h_m[2][2] * h_m[4][4]).abs().sqrt();
            let asym = (h_m[2][4] - h_m[4][2]).abs() / scale;
            for (i, j) in [(2, 4), (4, 2)] {
                // of the coupling itself, or of the diagonal terms' scale where it is smaller
                let e = (s_m[i][j] - h_m[i][j]).abs() / h_m[i][j].abs().max(scale);
                eprintln!(
                    "ω {}: {name}{}{} struct {:.4e} hydro {:.4e}: {e:.2e}; hydro's asymmetry {asym:.2e} of √({name}33 {name}55)",
                    hy.omega[w],
                    i + 1,
                    j + 1,
                    s_m[i][j],
                    h_m[i][j]
                );
                assert!(e < 0.02, "{name}{}{} at speed: {e}", i + 1, j + 1);
            }
            assert!(
                asym > 0.05,
                "{name}35 and {name}53 should differ at speed: {asym}"
            );
        }
    }
}

#[test]
fn barge_struct_matches_hydro_and_nodal_sums() {
    let families = ["A", "B", "Ainf", "Fdiff", "Ffk", "Fexc"];
    let worst_by = |rows: &[ComparisonRow], roll: bool| -> Vec<f64> {
        families
            .iter()
            .map(|f| {
                let keep: Vec<ComparisonRow> = rows
                    .iter()
                    .filter(|r| r.name.starts_with(f) && (r.name.contains('4') == roll))
                    .filter(|r| r.name[f.len()..].starts_with(|c: char| c.is_ascii_digit()))
                    .cloned()
                    .collect();
                worst(&keep, f)
            })
            .collect()
    };
    let coarse = setup(&barge(), 2, 600, &[0.5, 0.9], &[180.0, 135.0]);
    let t = run_transfer(&coarse);
    assert_nodal_sums(&coarse, &t);
    let rows_coarse = t.comparison();
    print_rows("barge, 600 panels", &rows_coarse);

    let fine = setup(&barge(), 2, 2400, &[0.5, 0.9], &[180.0, 135.0]);
    let t = run_transfer(&fine);
    let rows = t.comparison();
    print_rows("barge, 2400 panels", &rows);
    eprintln!("projection: {:?}", t.projection);
    assert_nodal_sums(&fine, &t);
    let (other, roll) = (worst_by(&rows, false), worst_by(&rows, true));
    let (other_c, roll_c) = (worst_by(&rows_coarse, false), worst_by(&rows_coarse, true));
    for (k, family) in families.iter().enumerate() {
        eprintln!(
            "{family:5}: worst {:.2e} (roll {:.2e}) on 2400 panels, {:.2e} ({:.2e}) on 600",
            other[k], roll[k], other_c[k], roll_c[k]
        );
        let tolerance = if *family == "Ainf" { 0.03 } else { 0.02 };
        assert!(other[k] < tolerance, "{family}: {}", other[k]);
        assert!(roll[k] < 0.06, "{family} roll: {}", roll[k]);
        if *family != "Ffk" {
            // Froude–Krylov: the incident pressure is exact on both surfaces
            assert!(
                other_c[k] > 2.5 * other[k],
                "{family}: {} -> {}",
                other_c[k],
                other[k]
            );
        }
    }
    // a box's FEM points lie on the hydro panels: they move by the offset only
    assert!(t.projection.max_m < 1e-5, "{:?}", t.projection);
}

/// Wigley hull (curved: many Gauss points inside the hydro mesh): every moved point ends
/// outside its nearest panel, no further from it than the panels' sagitta allows; struct
/// = hydro to 2 %; nodal sums.
#[test]
fn wigley_projection_and_struct_matches_hydro() {
    let c = setup(&wigley(), 2, 2400, &[0.5, 0.8], &[180.0]);
    let t = run_transfer(&c);
    let p = &t.projection;
    eprintln!("projection: {p:?}");
    assert!(p.moved > p.wetted / 10, "{p:?}");
    let panels = c.mesh.full_hull();
    let size = panels.iter().map(|q| q.radius).fold(0.0, f64::max);
    for w in &t.points {
        let (q, panel) = nearest(&panels, w.evaluation_earth).unwrap();
        let side = (w.evaluation_earth - q).dot(&panel.normal);
        assert!(side >= 0.0, "a point stays inside: {side}");
    }
    // the FEM and hydro surfaces differ by the sagitta of facets of size ≤ 2·radius on a
    // hull of beam 10 m: (2·radius)²/(8·R) with R the smallest waterline radius of
    // curvature of the Wigley section, L²/(8·B/2)... bounded here by 0.1 · panel size
    assert!(p.max_m < 0.1 * size, "{} vs panel radius {size}", p.max_m);
    let rows = t.comparison();
    print_rows("wigley", &rows);
    assert_nodal_sums(&c, &t);
    for family in ["A", "B", "Ainf", "Fdiff", "Ffk", "Fexc"] {
        let w = worst(&rows, family);
        assert!(w < 0.02, "{family}: {w}");
    }
}

/// Frigate: struct = hydro to 2 % (the sum over the heaviest coefficients).
#[test]
fn frigate_struct_matches_hydro() {
    let c = setup(&frigate(), 2, 2400, &[0.6], &[180.0]);
    let t = run_transfer(&c);
    eprintln!("projection: {:?}", t.projection);
    let rows = t.comparison();
    print_rows("frigate", &rows);
    assert_nodal_sums(&c, &t);
    for family in ["A", "B", "Ainf", "Fdiff", "Ffk", "Fexc"] {
        let w = worst(&rows, family);
        assert!(w < 0.02, "{family}: {w}");
    }
}

/// 1, 2 and 3 Gauss points per direction give the same coefficients (Wigley).
#[test]
fn gauss_order_convergence() {
    let fx = wigley();
    let mut results = Vec::new();
    for order in [1, 2, 3] {
        let c = setup(&fx, order, 600, &[0.6], &[180.0]);
        results.push(run_transfer(&c).struct_coefficients);
    }
    let diag = |k: usize| {
        let r = &results[k];
        [
            r.added_mass[0][2][2],
            r.damping[0][2][2],
            r.added_mass[0][4][4],
            r.damping[0][4][4],
            r.added_mass_inf[2][2],
            r.diffraction.get(0, 0, 2).norm(),
            r.froude_krylov.get(0, 0, 2).norm(),
            r.diffraction.get(0, 0, 4).norm(),
        ]
    };
    let (d1, d2, d3) = (diag(0), diag(1), diag(2));
    let mut e12 = 0.0f64;
    let mut e23 = 0.0f64;
    for k in 0..d1.len() {
        e12 = e12.max((d1[k] - d3[k]).abs() / d3[k].abs());
        e23 = e23.max((d2[k] - d3[k]).abs() / d3[k].abs());
    }
    eprintln!("order 1 vs 3: {e12:.2e}; order 2 vs 3: {e23:.2e}");
    assert!(e23 < 2e-3, "{e23}");
    assert!(e12 < 1e-2, "{e12}");
}

// ---------------------------------------------------------------------------------------
// the file

#[test]
fn coefficients_file_round_trip() {
    let c = setup(&barge(), 1, 300, &[0.7], &[180.0, 90.0]);
    let t = run_transfer(&c);
    let n = &t.nodal;
    let mut buf = Vec::new();
    storage::write(n, Precision::F64, &mut buf).unwrap();
    assert_eq!(buf.len() as u64, storage::file_size(n, Precision::F64));
    let back = storage::read(&mut buf.as_slice()).unwrap();
    assert_eq!(&back, n);
    assert_eq!(n.wavenumber_rad_m, c.solution.results.wavenumber);

    // a version-1 file (no wavenumbers, no phase reference in its header) still reads
    let len = u64::from_le_bytes(buf[16..24].try_into().unwrap()) as usize;
    let mut header: serde_json::Value = serde_json::from_slice(&buf[24..24 + len]).unwrap();
    let keys = header.as_object_mut().unwrap();
    assert!(keys.remove("wavenumber_rad_m").is_some());
    assert!(keys.remove("phase_reference_earth_m").is_some());
    let header = serde_json::to_vec(&header).unwrap();
    let mut v1 = buf[..8].to_vec();
    v1.extend_from_slice(&1u32.to_le_bytes());
    v1.extend_from_slice(&buf[12..16]);
    v1.extend_from_slice(&(header.len() as u64).to_le_bytes());
    v1.extend_from_slice(&header);
    v1.extend_from_slice(&buf[24 + len..]);
    let old = storage::read(&mut v1.as_slice()).unwrap();
    assert!(old.wavenumber_rad_m.is_empty());
    assert_eq!(old.phase_reference_earth_m, [0.0, 0.0]);
    assert_eq!(old.damping, n.damping);

    let mut buf32 = Vec::new();
    storage::write(n, Precision::F32, &mut buf32).unwrap();
    assert_eq!(buf32.len() as u64, storage::file_size(n, Precision::F32));
    let back = storage::read(&mut buf32.as_slice()).unwrap();
    assert_eq!(back.nodes, n.nodes);
    let big = n
        .added_mass
        .iter()
        .flatten()
        .flatten()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    for (a, b) in back
        .added_mass
        .iter()
        .flatten()
        .flatten()
        .flatten()
        .zip(n.added_mass.iter().flatten().flatten().flatten())
    {
        assert!((a - b).abs() <= 1e-7 * big.max(b.abs() * 10.0));
    }
    for (a, b) in back
        .diffraction
        .iter()
        .flatten()
        .flatten()
        .flatten()
        .zip(n.diffraction.iter().flatten().flatten().flatten())
    {
        assert!((a - b).norm() <= 1e-6 * b.norm() + 1e-30);
    }

    // damaged files are errors, not panics
    let short = &buf[..buf.len() - 5];
    assert!(matches!(
        storage::read(&mut &short[..]),
        Err(StorageError::Truncated { .. })
    ));
    let mut bad = buf.clone();
    bad[0] = b'X';
    assert!(matches!(
        storage::read(&mut bad.as_slice()),
        Err(StorageError::BadMagic)
    ));
    let mut bad = buf.clone();
    bad[8] = 9;
    assert!(matches!(
        storage::read(&mut bad.as_slice()),
        Err(StorageError::Version { found: 9 })
    ));
    assert!(storage::read(&mut &buf[..30]).is_err());
}

/// At speed the file is version 3 and carries the speed and the nodal split by powers of
/// U (bit for bit in f64); the FEM mesh's coefficients rebuilt from a read file keep
/// their speed terms; a version-2 header that claims a speed is refused.
#[test]
fn coefficients_file_round_trip_at_speed() {
    let c = setup_at_speed(&barge(), 1, 300, &[0.7, 0.9], &[180.0], 4.85);
    let t = run_transfer(&c);
    let n = &t.nodal;
    assert!(n.speed.is_some());
    assert_eq!(storage::version_of(n), 3);
    let mut buf = Vec::new();
    storage::write(n, Precision::F64, &mut buf).unwrap();
    assert_eq!(u32::from_le_bytes(buf[8..12].try_into().unwrap()), 3);
    assert_eq!(buf.len() as u64, storage::file_size(n, Precision::F64));
    let back = storage::read(&mut buf.as_slice()).unwrap();
    assert_eq!(&back, n);
    let rigid = back.integrated(&c.position);
    assert_eq!(rigid.speed_m_s, 4.85);
    assert_eq!(rigid.speed_terms, t.struct_coefficients.speed_terms);
    assert!(rigid.speed_terms.is_some());
    // the same file marked version 2 claims a speed version 2 cannot have
    let mut v2 = buf.clone();
    v2[8..12].copy_from_slice(&2u32.to_le_bytes());
    assert!(matches!(
        storage::read(&mut v2.as_slice()),
        Err(StorageError::Header(_))
    ));
    // cut inside the speed arrays
    let short = &buf[..buf.len() - 8];
    assert!(matches!(
        storage::read(&mut &short[..]),
        Err(StorageError::Truncated { .. })
    ));
    // at zero speed the file stays version 2
    let zero = setup(&barge(), 1, 300, &[0.7], &[180.0]);
    let t0 = run_transfer(&zero);
    let mut buf0 = Vec::new();
    storage::write(&t0.nodal, Precision::F32, &mut buf0).unwrap();
    assert_eq!(u32::from_le_bytes(buf0[8..12].try_into().unwrap()), 2);
}

// ---------------------------------------------------------------------------------------
// the command line

/// `seaload hydro fixtures/barge.bdf --transfer`: the summary's comparison table (every
/// coefficient, with the struct-vs-hydro difference under 10 % on a 300-panel mesh for the
/// heave and pitch terms), the coefficients file read back with the nodal sums equal to
/// the database's heave added mass within the table's difference, the projection file;
/// `--transfer` with `--mesh` is a usage error.
#[test]
fn cli_hydro_transfer() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("seaload-transfer-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let db = dir.join("barge.hydro.json");
    let vtu = dir.join("proj.vtu");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_seaload"))
        .current_dir(&root)
        .args([
            "--no-progress",
            "hydro",
            "fixtures/barge.bdf",
            "--omega",
            "0.6",
        ])
        .args([
            "--heading",
            "180,135",
            "--panels",
            "300",
            "--transfer",
            "-o",
        ])
        .arg(&db)
        .arg("--transfer-vtu")
        .arg(&vtu)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("struct (FEM mesh) vs hydro"), "{text}");
    for name in ["A33", "B55", "Ainf33", "Fdiff3", "Ffk5", "Fexc1"] {
        let line = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("no row {name}: {text}"));
        if ["A33", "B55", "Ainf33", "Fdiff3", "Ffk5"].contains(&name) {
            let rel: f64 = line.split_whitespace().nth(3).unwrap().parse().unwrap();
            assert!(rel < 0.1, "{line}");
        }
    }
    let results = seaload::bem::database::read(&db).unwrap();
    let bin = dir.join("barge.hydro.transfer.bin");
    let nodal = storage::read(&mut std::io::BufReader::new(
        std::fs::File::open(&bin).unwrap(),
    ))
    .unwrap();
    assert_eq!(nodal.omega_rad_s, results.omega);
    assert_eq!(nodal.heading_deg, results.heading_deg);
    assert!(!nodal.nodes.is_empty());
    // heave added mass: nodal sum (level barge: model z = earth z) against the database
    let a33: f64 = (0..nodal.len()).map(|k| nodal.added_mass[0][k][2][2]).sum();
    let h33 = results.added_mass[0][2][2];
    assert!((a33 - h33).abs() < 0.1 * h33, "{a33} vs {h33}");
    let v = std::fs::read_to_string(&vtu).unwrap();
    assert!(v.contains(r#"Name="moved""#));

    let gdf = dir.join("none.gdf");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_seaload"))
        .args(["hydro", "--mesh"])
        .arg(&gdf)
        .args(["--omega", "1", "--transfer"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The nodal radiation at speed split by powers of U (what the load cases at speed will
/// give their memories): its parts recombine to the nodal totals, and summed over the
/// nodes (`(name, error)` for every part, as a matrix norm with rotations over L = 60 m)
/// they are the hydro mesh's split (the database's speed terms) to the discretisation.
fn speed_split_errors(case: &Case, t: &Transfer) -> Vec<(String, f64)> {
    let n = &t.nodal;
    let sp = n.speed.as_ref().expect("nodal speed terms at speed");
    let u = sp.speed_m_s;
    let hst = case.solution.results.speed_terms.as_ref().unwrap();
    let r = case.position.rotation();
    let r = r.matrix();
    let summed = |table: &[Vec<seaload::transfer::ModeForces>], iw: usize| -> [[f64; 6]; 6] {
        let cols: [[f64; 6]; 6] =
            std::array::from_fn(|j| to_earth6(r, n.resultant_model(|k| table[iw][k][j])));
        std::array::from_fn(|i| std::array::from_fn(|j| cols[j][i]))
    };
    let norm_error = |a: &[[f64; 6]; 6], b: &[[f64; 6]; 6]| -> f64 {
        let scaled = |m: &[[f64; 6]; 6], i: usize, j: usize| {
            m[i][j] / 60f64.powi(i32::from(i >= 3) + i32::from(j >= 3))
        };
        let size = (0..36)
            .map(|k| scaled(b, k / 6, k % 6).abs())
            .fold(0.0, f64::max);
        (0..36)
            .map(|k| (scaled(a, k / 6, k % 6) - scaled(b, k / 6, k % 6)).abs())
            .fold(0.0, f64::max)
            / size
    };
    let mut out = Vec::new();
    for iw in 0..n.omega_rad_s.len() {
        for k in 0..n.len() {
            for j in 0..6 {
                for c in 0..3 {
                    let total = sp.added_mass_u0[iw][k][j][c]
                        + u * sp.added_mass_u1[iw][k][j][c]
                        + u * u * sp.added_mass_u2[iw][k][j][c];
                    let got = n.added_mass[iw][k][j][c];
                    assert!((total - got).abs() <= 1e-9 * got.abs().max(1.0));
                    let total = sp.damping_u0[iw][k][j][c]
                        + u * sp.damping_u1[iw][k][j][c]
                        + u * u * sp.damping_u2[iw][k][j][c];
                    let got = n.damping[iw][k][j][c];
                    assert!((total - got).abs() <= 1e-9 * got.abs().max(1.0));
                }
            }
        }
        for (name, nodal_part, hydro_part) in [
            ("A0", &sp.added_mass_u0, &hst.added_mass_u0),
            ("B0", &sp.damping_u0, &hst.damping_u0),
            ("A1", &sp.added_mass_u1, &hst.added_mass_u1),
            ("B1", &sp.damping_u1, &hst.damping_u1),
            ("A2", &sp.added_mass_u2, &hst.added_mass_u2),
            ("B2", &sp.damping_u2, &hst.damping_u2),
        ] {
            let e = norm_error(&summed(nodal_part, iw), &hydro_part[iw]);
            out.push((format!("{name} at ω {}", n.omega_rad_s[iw]), e));
        }
    }
    let inf = |table: &[seaload::transfer::ModeForces]| summed(&[table.to_vec()], 0);
    out.push((
        "B1(∞)".into(),
        norm_error(&inf(&sp.damping_inf_u1), &hst.damping_inf_u1),
    ));
    out.push((
        "lim ω²A2".into(),
        norm_error(&inf(&sp.force_inf_u2), &hst.force_inf_u2),
    ));
    out
}

/// The nodal split by powers of U on the barge at 4.85 m/s: the zero-speed parts and the
/// U¹ added mass within 2 % of the hydro mesh's on 2400 panels. The parts made from the
/// x-derivative of the potentials (C·X: B₁, A₂, B₂ and the ∞ limits) differ more on 2400
/// panels (measured 1.5 %–33 %: the FEM takes ∂φ/∂x at its Gauss points moved into the
/// fluid, the hydro mesh on its panels with the jump) and converge: on 5000 panels each of
/// them at least 1.5× closer (measured 1.6×–2.5×) or within 2 %.
#[test]
fn nodal_speed_split_converges_to_the_hydro_meshs() {
    let omegas = [0.5, 0.9];
    let errors = |panels: usize| {
        let c = setup_at_speed(&barge(), 2, panels, &omegas, &[180.0], 4.85);
        let t = run_transfer(&c);
        speed_split_errors(&c, &t)
    };
    let (coarse, fine) = (errors(2400), errors(5000));
    for ((name, e1), (_, e2)) in coarse.iter().zip(&fine) {
        eprintln!("{name}: {e1:.2e} on 2400 panels, {e2:.2e} on 5000");
        if name.starts_with("A0") || name.starts_with("B0") || name.starts_with("A1") {
            assert!(*e1 < 0.02, "{name}: {e1}");
        } else {
            assert!(*e2 < 0.02 || *e2 < e1 / 1.5, "{name}: {e1} -> {e2}");
        }
    }
}
