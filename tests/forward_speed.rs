//! Forward speed, the encounter-frequency approach (issue 19): seaload's BEM at speed
//! against Capytaine 3.0's forward-speed problems on the same panels
//! (tests/oracle/forward_speed/, made by tests/oracle/make_forward_speed_oracle.py), the
//! zero-speed solve unchanged at U = 0, and the encounter frequency's bookkeeping.

mod support;

use std::path::PathBuf;

use nalgebra::Point3;
use seaload::bem::mesh::BemMesh;
use seaload::bem::results::HydroResults;
use seaload::bem::solve::{SolveOptions, solve};
use seaload::fixture::{BargeParams, Fixture, WigleyParams, barge, wigley};
use seaload::hydromesh::{MeshFormat, MeshOptions, PanelSize, build_mesh, read_mesh, write_mesh};
use seaload::hydrostatics::FloatingPosition;

fn oracle_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/oracle/forward_speed")
}

/// The committed meshes: (file, fixture, about this many panels on the whole body).
fn mesh_cases() -> Vec<(&'static str, Fixture, usize)> {
    vec![
        ("wigley.gdf", wigley(&WigleyParams::default()).unwrap(), 600),
        ("barge.gdf", barge(&BargeParams::default()).unwrap(), 600),
    ]
}

/// Writes the committed meshes (run by hand, then the oracle script with Capytaine).
#[test]
#[ignore = "writes the committed forward-speed meshes: run by hand, then the oracle script"]
fn export_forward_speed_meshes() {
    std::fs::create_dir_all(oracle_dir()).unwrap();
    for (file, f, n) in mesh_cases() {
        let opts = MeshOptions {
            size: PanelSize::Panels(n),
            max_volume_error_rel: f64::INFINITY,
            ..MeshOptions::default()
        };
        let r = build_mesh(
            &support::mesh::fixture_surface(&f),
            &FloatingPosition::level(f.design.draft_m),
            &opts,
        )
        .unwrap();
        let m = support::mesh::flat_hull(&r.mesh);
        let mut buf = Vec::new();
        write_mesh(
            &m,
            MeshFormat::Gdf,
            "seaload forward-speed oracle mesh",
            9.81,
            &mut buf,
        )
        .unwrap();
        std::fs::write(oracle_dir().join(file), buf).unwrap();
        println!("{file}: {} half panels", m.panels.len());
    }
}

/// seaload's solve of a committed mesh at speed `u` (m/s) about `centre`.
fn solve_committed(
    file: &str,
    centre: [f64; 3],
    u: f64,
    omegas: &[f64],
    headings: &[f64],
    surface_log: bool,
) -> HydroResults {
    let m = read_mesh(&oracle_dir().join(file)).unwrap();
    let c = Point3::new(centre[0], centre[1], centre[2]);
    let mesh = BemMesh::from_hydro_mesh(&m, false, true, &c).unwrap();
    let options = SolveOptions {
        rotation_center: c,
        omegas: omegas.to_vec(),
        headings_deg: headings.to_vec(),
        speed_m_s: u,
        surface_log,
        ..SolveOptions::default()
    };
    solve(&mesh, &options, None, &|_, _| {}).unwrap().results
}

fn matrix(v: &serde_json::Value) -> [[f64; 6]; 6] {
    std::array::from_fn(|i| std::array::from_fn(|j| v[i][j].as_f64().unwrap()))
}

fn complex6(v: &serde_json::Value) -> [(f64, f64); 6] {
    std::array::from_fn(|j| (v[j][0].as_f64().unwrap(), v[j][1].as_f64().unwrap()))
}

/// The power of the length in dof `i`'s unit: 0 for translations, 1 for rotations.
fn length_power(i: usize) -> i32 {
    i32::from(i >= 3)
}

/// The committed Capytaine 3.0 results (tests/oracle/forward_speed/capytaine.json).
fn capytaine_oracle() -> serde_json::Value {
    let text = std::fs::read_to_string(oracle_dir().join("capytaine.json")).unwrap();
    let oracle: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(oracle["index_order"], "force,motion");
    oracle
}

/// The rotation centre (m) of an oracle mesh entry.
fn oracle_centre(entry: &serde_json::Value) -> Point3<f64> {
    let c: Vec<f64> = entry["rotation_center"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    Point3::new(c[0], c[1], c[2])
}

/// The excitation vector's error against an oracle pair `p` (Froude–Krylov +
/// diffraction), `ours(j)` seaload's component j: the largest component error against the
/// vector's size (moments over L), and the largest relative error of a component above a
/// tenth of that size.
fn excitation_error(
    ours: impl Fn(usize) -> nalgebra::Complex<f64>,
    p: &serde_json::Value,
    length: f64,
) -> (f64, f64) {
    let f = complex6(&p["froude_krylov"]);
    let d = complex6(&p["diffraction"]);
    let reference: Vec<_> = (0..6)
        .map(|j| nalgebra::Complex::new(f[j].0 + d[j].0, f[j].1 + d[j].1))
        .collect();
    let scale = |j: usize| length.powi(length_power(j));
    let size = (0..6)
        .map(|j| reference[j].norm() / scale(j))
        .fold(0.0, f64::max);
    let (mut ex, mut rx) = (0.0f64, 0.0f64);
    for (j, reference) in reference.iter().enumerate() {
        let e = (ours(j) - reference).norm() / scale(j);
        ex = ex.max(e / size);
        if reference.norm() / scale(j) > 0.1 * size {
            rx = rx.max(e * scale(j) / reference.norm());
        }
    }
    (ex, rx)
}

/// The error of a 6×6 coefficient matrix as a fraction of its size: the largest
/// `|ours_ij − reference_ij|` against the largest `|reference_ij|`, every entry over
/// `L^(p_i + p_j)` (`L` the hull length) so that translations and rotations compare in one
/// unit. At speed the diagonal terms at a low encounter frequency are small differences
/// of large speed terms, and the coupling terms dominate: a norm, not entry by entry.
/// Returns the error and its entry.
fn matrix_error(
    ours: &[[f64; 6]; 6],
    reference: &[[f64; 6]; 6],
    length: f64,
) -> (f64, usize, usize) {
    let scaled = |m: &[[f64; 6]; 6], i: usize, j: usize| {
        m[i][j] / length.powi(length_power(i) + length_power(j))
    };
    let mut size = 0.0f64;
    for i in 0..6 {
        for j in 0..6 {
            size = size.max(scaled(reference, i, j).abs());
        }
    }
    let mut worst = (0.0, 0, 0);
    for i in 0..6 {
        for j in 0..6 {
            let e = (scaled(ours, i, j) - scaled(reference, i, j)).abs() / size;
            if e > worst.0 {
                worst = (e, i, j);
            }
        }
    }
    worst
}

/// The largest errors (A, B, excitation) of seaload against Capytaine 3.0 over every pair
/// of the committed cases (the Wigley hull and the box barge, Fn 0.2 and 0.3, headings
/// 180°, 135°, 90°, 45°, 0°, pairs with ω_e < 0), each printed.
fn worst_against_capytaine(surface_log: bool) -> (f64, f64, f64) {
    let oracle = capytaine_oracle();
    let mut negative = 0;
    let mut checked = 0;
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for (file, entry) in oracle["meshes"].as_object().unwrap() {
        let centre = oracle_centre(entry);
        for case in entry["cases"].as_array().unwrap() {
            let u = case["speed_m_s"].as_f64().unwrap();
            let length = entry["length_m"].as_f64().unwrap();
            let omegas: Vec<f64> = case["omegas"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            let headings: Vec<f64> = case["headings_deg"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            let r = solve_committed(
                file,
                [centre.x, centre.y, centre.z],
                u,
                &omegas,
                &headings,
                surface_log,
            );
            assert_eq!(r.speed_m_s, u);
            let pairs = case["pairs"].as_array().unwrap();
            for p in pairs {
                let omega = p["omega"].as_f64().unwrap();
                let beta = p["heading_deg"].as_f64().unwrap();
                let w = omegas.iter().position(|&x| x == omega).unwrap();
                let b = headings.iter().position(|&x| x == beta).unwrap();
                let we = p["encounter_omega"].as_f64().unwrap();
                assert!(
                    (r.encounter_omega[w][b] - we).abs() < 1e-12 * omega,
                    "{file}: omega_e {} vs {we}",
                    r.encounter_omega[w][b]
                );
                negative += usize::from(we < 0.0);
                let (ea, ia, ja) = matrix_error(
                    &r.added_mass_encounter[w][b],
                    &matrix(&p["added_mass"]),
                    length,
                );
                let (eb, ib, jb) =
                    matrix_error(&r.damping_encounter[w][b], &matrix(&p["damping"]), length);
                let (ex, rx) = excitation_error(|j| r.excitation.get(w, b, j), p, length);
                println!(
                    "{file} U {u:.3} omega {omega} beta {beta} omega_e {we:+.4}: A {ea:.2e} ({ia},{ja}), B {eb:.2e} ({ib},{jb}), excitation {ex:.2e} (largest components {rx:.1e})"
                );
                worst = (worst.0.max(ea), worst.1.max(eb), worst.2.max(ex));
                checked += 1;
            }
        }
    }
    assert!(negative >= 6, "pairs with omega_e < 0: {negative}");
    assert!(checked >= 70, "pairs checked: {checked}");
    println!(
        "surface_log {surface_log}: worst A {:.2e}, B {:.2e}, excitation {:.2e} over {checked} pairs ({negative} with omega_e < 0)",
        worst.0, worst.1, worst.2
    );
    worst
}

/// With the one-point wave term everywhere (`surface_log` off: the quadrature Capytaine's
/// default Delhommeau function uses), seaload at speed is Capytaine at speed: A and B at
/// each pair's encounter frequency within 1 % of the matrix's size, the excitation within
/// 2 % of the vector's (measured 2026-12-25: 0.21 %, 0.21 %, 0.41 %), for every pair,
/// those with ω_e < 0 included.
#[test]
fn forward_speed_matches_capytaine_on_its_quadrature() {
    let (a, b, x) = worst_against_capytaine(false);
    assert!(a < 0.01, "added mass off by {a:.3e} of its size");
    assert!(b < 0.01, "damping off by {b:.3e} of its size");
    assert!(x < 0.02, "excitation off by {x:.3e} of its size");
}

/// With seaload's defaults (the free-surface logarithm integrated over near panels): A
/// and B within 1 % (measured 0.51 %, 0.83 %); the excitation within 3 % (measured
/// 2.6 %): the Wigley's sway diffraction at 135° differs from Capytaine's by 2.3–2.4 %
/// already at zero speed on these panels (ω 1.0 and 1.45 rad/s), the effect of that
/// integration on its flared sides near the waterline, and 0.3–0.8 % without it.
#[test]
fn forward_speed_matches_capytaine_with_the_defaults() {
    let (a, b, x) = worst_against_capytaine(true);
    assert!(a < 0.01, "added mass off by {a:.3e} of its size");
    assert!(b < 0.01, "damping off by {b:.3e} of its size");
    assert!(x < 0.03, "excitation off by {x:.3e} of its size");
}

/// U = 0 is the zero-speed solve, bit for bit: `tests/reference/zero_speed_barge_v1.json`
/// was written by seaload before forward speed existed (commit b6f106b, database version
/// 1, Capytaine's index order) with the command below; today's solve of the same job reads
/// back equal in every field once the version-1 file is transposed on reading.
#[test]
fn zero_speed_reproduces_the_database_written_before_forward_speed() {
    let dir = std::env::temp_dir().join(format!("seaload-fs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("zero_speed.json");
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_seaload"))
        .args(["hydro", "fixtures/barge.bdf", "--omega", "0.3:1.5:5"])
        .args([
            "--heading",
            "180,135,90",
            "--panels",
            "300",
            "--speed",
            "0",
            "-o",
        ])
        .arg(&out)
        .current_dir(&root)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let today = seaload::bem::database::read(&out).unwrap();
    let before =
        seaload::bem::database::read(&root.join("tests/reference/zero_speed_barge_v1.json"))
            .unwrap();
    assert_eq!(today.speed_m_s, 0.0);
    assert_eq!(today, before);
    // and the file itself says the new order
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("\"version\": 2") && text.contains("\"index_order\": \"force,motion\""));
    std::fs::remove_dir_all(&dir).ok();
}

fn seaload_cli(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_seaload"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

/// `seaload hydro --speed-kn`: the JSON says the speed, every pair's encounter frequency
/// and its coefficients; the summary says the speed; what cannot be done at speed is
/// refused with exit code 2, naming the flag.
#[test]
fn hydro_at_speed_from_the_command_line() {
    let out = seaload_cli(&[
        "hydro",
        "fixtures/barge.bdf",
        "--omega",
        "0.5,2.1",
        "--heading",
        "180,0",
        "--panels",
        "300",
        "--speed-kn",
        "10",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let u = v["speed_m_s"].as_f64().unwrap();
    assert!((u - 10.0 * 1852.0 / 3600.0).abs() < 1e-12, "{u}");
    assert_eq!(v["index_order"], "force,motion");
    // ω_e = ω − (ω²/g) U cos β: head seas faster, following slower (2.1 rad/s > g/U:
    // the ship overtakes the waves)
    for (w, omega) in [0.5f64, 2.1].into_iter().enumerate() {
        for (b, beta) in [180.0f64, 0.0].into_iter().enumerate() {
            let expected = omega - omega * omega / 9.81 * u * beta.to_radians().cos();
            let got = v["encounter_omega"][w][b].as_f64().unwrap();
            assert!((got - expected).abs() < 1e-12, "{got} vs {expected}");
        }
    }
    assert!(v["encounter_omega"][1][1].as_f64().unwrap() < 0.0);
    assert_eq!(v["added_mass_encounter"][1][0].as_array().unwrap().len(), 6);
    // head and following seas meet the hull at different frequencies: different A
    assert_ne!(
        v["added_mass_encounter"][0][0],
        v["added_mass_encounter"][0][1]
    );
    // at speed the matrices are not symmetric: heave force due to pitch ≠ pitch due to heave
    let a = &v["added_mass"][0];
    let (a24, a42) = (a[2][4].as_f64().unwrap(), a[4][2].as_f64().unwrap());
    assert!(
        (a24 - a42).abs() > 0.05 * a24.abs().max(a42.abs()),
        "{a24} {a42}"
    );
    let b_inf = &v["damping_inf"];
    assert!(b_inf[2][4].as_f64().unwrap().abs() > 0.0);

    let summary = seaload_cli(&[
        "hydro",
        "fixtures/barge.bdf",
        "--omega",
        "0.5",
        "--panels",
        "300",
        "--speed",
        "3",
    ]);
    assert!(summary.status.success());
    let text = String::from_utf8_lossy(&summary.stdout);
    assert!(text.contains("forward speed 3.000 m/s"), "{text}");

    // --encounter-grid: the radiation at each frequency's encounter frequency (one
    // heading), said in the JSON (version 3) and in the summary's first column
    let barge_at_3 = |extra: &[&str]| {
        let mut args = vec![
            "hydro",
            "fixtures/barge.bdf",
            "--panels",
            "300",
            "--speed",
            "3",
            "--encounter-grid",
        ];
        args.extend_from_slice(extra);
        let out = seaload_cli(&args);
        assert!(out.status.success(), "{args:?}");
        out
    };
    let shared = barge_at_3(&["--omega", "0.5,0.9", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&shared.stdout).unwrap();
    assert_eq!(v["version"], 3);
    for w in 0..2 {
        assert_eq!(v["radiation_omega"][w], v["encounter_omega"][w][0]);
        assert_eq!(v["added_mass"][w], v["added_mass_encounter"][w][0]);
    }
    let shared_text = barge_at_3(&["--omega", "0.5"]);
    let text = String::from_utf8_lossy(&shared_text.stdout);
    assert!(
        text.contains("radiation_omega") && text.contains("0.5765"),
        "{text}"
    );
    // with two headings it cannot be taken: said, and the radiation on the grid
    let two = barge_at_3(&["--omega", "0.5", "--heading", "180,135", "--json"]);
    let err = String::from_utf8_lossy(&two.stderr);
    assert!(err.contains("--encounter-grid not taken"), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&two.stdout).unwrap();
    assert_eq!(v["version"], 2);

    for (args, what) in [
        (vec!["--speed", "-1"], "--speed"),
        (vec!["--speed", "2", "--omega", "0"], "zero-speed only"),
        (vec!["--speed-kn", "5", "--wamit", "/tmp/x"], "WAMIT"),
    ] {
        let mut all = vec!["hydro", "fixtures/barge.bdf", "--panels", "300"];
        if !args.contains(&"--omega") {
            all.extend(["--omega", "0.5"]);
        }
        all.extend(args.iter().copied());
        let out = seaload_cli(&all);
        assert_eq!(out.status.code(), Some(2), "{all:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(what), "{all:?}: {err}");
    }
    // a pair the ship rides on (ω_e = 0) is refused by name
    let riding = 9.81 / 5.0; // ω = g/U: following seas at U = 5 m/s
    let out = seaload_cli(&[
        "hydro",
        "fixtures/barge.bdf",
        "--panels",
        "300",
        "--speed",
        "5",
        "--heading",
        "0",
        "--omega",
        &riding.to_string(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("rides with the wave") && err.contains("heading 0"),
        "{err}"
    );
}

/// `seaload hydro --speed --transfer`: the coefficients file is version 3 with the speed
/// and the nodal split by powers of U, whose nodal sums are the database's speed terms
/// (the FEM mesh's integration of the hydro mesh's potentials; 300 panels).
#[test]
fn hydro_transfer_at_speed_writes_the_speed_terms() {
    let dir = std::env::temp_dir().join(format!("seaload-speed-transfer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let db = dir.join("barge.json");
    let out = seaload_cli(&[
        "--no-progress",
        "hydro",
        "fixtures/barge.bdf",
        "--omega",
        "0.5,0.8",
        "--panels",
        "300",
        "--speed",
        "3",
        "--transfer",
        "-o",
        db.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let results = seaload::bem::database::read(&db).unwrap();
    let bytes = std::fs::read(dir.join("barge.transfer.bin")).unwrap();
    assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()), 3);
    let nodal = seaload::transfer::storage::read(&mut bytes.as_slice()).unwrap();
    let st = nodal.speed.as_ref().expect("speed terms in the file");
    assert_eq!(st.speed_m_s, 3.0);
    let db_terms = results.speed_terms.as_ref().unwrap();
    // measured within 0.5 %. The level barge: model axes are earth axes; the heave force of pitch's U¹ added
    // mass and of heave's U⁰ damping, summed over the nodes
    for w in 0..2 {
        let a1: f64 = (0..nodal.len()).map(|k| st.added_mass_u1[w][k][4][2]).sum();
        let b0: f64 = (0..nodal.len()).map(|k| st.damping_u0[w][k][2][2]).sum();
        let (h_a1, h_b0) = (
            db_terms.added_mass_u1[w][2][4],
            db_terms.damping_u0[w][2][2],
        );
        eprintln!(
            "ω {}: A1 35 {a1:.4e} vs {h_a1:.4e}, B0 33 {b0:.4e} vs {h_b0:.4e}",
            results.omega[w]
        );
        assert!((a1 - h_a1).abs() < 0.02 * h_a1.abs(), "{a1} vs {h_a1}");
        assert!((b0 - h_b0).abs() < 0.02 * h_b0.abs(), "{b0} vs {h_b0}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The database's U⁰, U¹, U² parts serve any speed without a new solve: recombined at
/// another speed they give that speed's solve, and the U⁰ part is the zero-speed solve.
#[test]
fn speed_parts_serve_other_speeds() {
    let omegas = [0.5, 0.9, 1.3];
    let centre = [30.0, 0.0, -0.5];
    let at = |u: f64| solve_committed("barge.gdf", centre, u, &omegas, &[90.0], true);
    let (r4, r7, r0) = (at(4.0), at(7.0), at(0.0));
    let st = r4.speed_terms.as_ref().unwrap();
    assert!(r0.speed_terms.is_none());
    let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-9 * scale;
    for w in 0..omegas.len() {
        let scale_a = r7.added_mass[w]
            .iter()
            .flatten()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let scale_b = r7.damping[w]
            .iter()
            .flatten()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        for i in 0..6 {
            for j in 0..6 {
                let a7 = st.added_mass_u0[w][i][j]
                    + 7.0 * st.added_mass_u1[w][i][j]
                    + 49.0 * st.added_mass_u2[w][i][j];
                let b7 = st.damping_u0[w][i][j]
                    + 7.0 * st.damping_u1[w][i][j]
                    + 49.0 * st.damping_u2[w][i][j];
                assert!(close(a7, r7.added_mass[w][i][j], scale_a), "A{i}{j}");
                assert!(close(b7, r7.damping[w][i][j], scale_b), "B{i}{j}");
                assert!(close(
                    st.added_mass_u0[w][i][j],
                    r0.added_mass[w][i][j],
                    scale_a
                ));
                assert!(close(st.damping_u0[w][i][j], r0.damping[w][i][j], scale_b));
            }
        }
    }
    let b_inf = &r7.damping_inf;
    let scale = b_inf.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(scale > 0.0);
    for (row_u1, row) in st.damping_inf_u1.iter().zip(b_inf) {
        for (b1, b) in row_u1.iter().zip(row) {
            assert!(close(7.0 * b1, *b, scale));
        }
    }
}

/// A database at speed whose speed terms do not match its frequencies is refused by name
/// when read, never a panic later.
#[test]
fn a_database_with_ragged_speed_terms_is_refused() {
    let r = solve_committed(
        "barge.gdf",
        [30.0, 0.0, -0.5],
        3.0,
        &[0.5, 0.9],
        &[180.0],
        true,
    );
    let mut v = serde_json::to_value(&r).unwrap();
    v["speed_terms"]["damping_u1"].as_array_mut().unwrap().pop();
    let map = v.as_object_mut().unwrap();
    map.insert("format".into(), "seaload-hydro".into());
    map.insert("version".into(), 2.into());
    map.insert("index_order".into(), "force,motion".into());
    let e = seaload::bem::database::from_str(&v.to_string(), "ragged.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("ragged.json") && e.contains("speed_terms.damping_u1"),
        "{e}"
    );
    let mut bad = serde_json::to_value(&r).unwrap();
    bad["speed_m_s"] = serde_json::json!(-1.0);
    let map = bad.as_object_mut().unwrap();
    map.insert("format".into(), "seaload-hydro".into());
    map.insert("version".into(), 2.into());
    map.insert("index_order".into(), "force,motion".into());
    let e = seaload::bem::database::from_str(&bad.to_string(), "neg.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("speed_m_s"), "{e}");
}

/// Following seas at ω = g/(2U), where `τ = U ω_e / g` is 1/4, are warned about by name
/// (`near_quarter_tau`), and not a head-sea pair at the same frequency.
#[test]
fn a_pair_near_a_quarter_tau_is_warned_about() {
    let m = read_mesh(&oracle_dir().join("barge.gdf")).unwrap();
    let c = Point3::new(30.0, 0.0, -0.5);
    let mesh = BemMesh::from_hydro_mesh(&m, false, true, &c).unwrap();
    let u = 5.0;
    let options = |headings: Vec<f64>| SolveOptions {
        rotation_center: c,
        omegas: vec![9.81 / (2.0 * u), 0.5],
        headings_deg: headings,
        speed_m_s: u,
        ..SolveOptions::default()
    };
    let warned = seaload::bem::checks::check(&mesh, &options(vec![0.0, 180.0]), 0);
    let w = warned
        .iter()
        .find(|w| w.kind() == "near_quarter_tau")
        .expect("the following-sea pair at tau = 1/4");
    let text = w.to_string();
    assert!(
        text.contains("1 wave pairs") && text.contains("heading 0 deg"),
        "{text}"
    );
    let head = seaload::bem::checks::check(&mesh, &options(vec![180.0]), 0);
    assert!(head.iter().all(|w| w.kind() != "near_quarter_tau"));
}

/// The radiation solved at the waves' encounter frequencies
/// (`SolveOptions::encounter_radiation_grid`, one solve per frequency, as `seaload run`
/// solves at speed with one heading) against Capytaine 3.0 on the committed meshes: for
/// every head-sea (180°) and bow-sea (135°) pair of the oracle, solved one heading at a
/// time, the database's radiation grid is the pairs' ω_e and its `added_mass[w]`,
/// `damping[w]` are Capytaine's A and B at that pair within 1 % of the matrix's size, the
/// excitation within 2 %, as the two-solve layout is.
#[test]
fn the_encounter_radiation_grid_is_capytaine_at_each_pair() {
    let oracle = capytaine_oracle();
    let mut checked = 0;
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for (file, entry) in oracle["meshes"].as_object().unwrap() {
        let centre = oracle_centre(entry);
        let length = entry["length_m"].as_f64().unwrap();
        let m = read_mesh(&oracle_dir().join(file)).unwrap();
        let mesh = BemMesh::from_hydro_mesh(&m, false, true, &centre).unwrap();
        for case in entry["cases"].as_array().unwrap() {
            let u = case["speed_m_s"].as_f64().unwrap();
            for beta in [180.0, 135.0] {
                let pairs: Vec<&serde_json::Value> = case["pairs"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter(|p| p["heading_deg"].as_f64() == Some(beta))
                    .collect();
                let omegas: Vec<f64> = pairs.iter().map(|p| p["omega"].as_f64().unwrap()).collect();
                let options = SolveOptions {
                    rotation_center: centre,
                    omegas: omegas.clone(),
                    headings_deg: vec![beta],
                    speed_m_s: u,
                    surface_log: false,
                    encounter_radiation_grid: true,
                    ..SolveOptions::default()
                };
                let sol = solve(&mesh, &options, None, &|_, _| {}).unwrap();
                let r = &sol.results;
                // one system per frequency (and symmetry class), and A(∞)'s
                let systems = sol.linear_solves.gmres + sol.linear_solves.lu;
                assert_eq!(systems, 2 * (omegas.len() + 1), "{file} U {u} beta {beta}");
                assert_eq!(r.radiation_omega.len(), omegas.len());
                for (w, p) in pairs.iter().enumerate() {
                    let we = p["encounter_omega"].as_f64().unwrap();
                    assert!((r.radiation_omega[w] - we).abs() < 1e-12 * we, "{we}");
                    let (ea, ..) =
                        matrix_error(&r.added_mass[w], &matrix(&p["added_mass"]), length);
                    let (eb, ..) = matrix_error(&r.damping[w], &matrix(&p["damping"]), length);
                    let (ex, _) = excitation_error(|j| r.excitation.get(w, 0, j), p, length);
                    println!(
                        "{file} U {u:.3} beta {beta} omega {} omega_e {we:.4}: A {ea:.2e}, B {eb:.2e}, excitation {ex:.2e}",
                        omegas[w]
                    );
                    worst = (worst.0.max(ea), worst.1.max(eb), worst.2.max(ex));
                    checked += 1;
                }
            }
        }
    }
    println!(
        "encounter grid against Capytaine: worst A {:.2e}, B {:.2e}, excitation {:.2e} over {checked} pairs",
        worst.0, worst.1, worst.2
    );
    assert!(checked >= 20, "pairs checked: {checked}");
    assert!(
        worst.0 < 0.01 && worst.1 < 0.01 && worst.2 < 0.02,
        "{worst:?}"
    );
}

/// The encounter radiation grid changes where the radiation is solved, nothing else: on
/// the barge at 5 m/s in bow seas every pair's excitation and encounter coefficients are
/// those of the two-solve layout (to round-off: the same systems), the radiation grid's
/// matrices are the pairs' and its speed parts recombine to them; the database is
/// written as version 3 and read back equal, and a version-2 file that claims a
/// radiation grid of its own is refused by name. Where the encounter frequencies do not
/// increase along the grid (following seas beyond ω = g/(2U)) or there are two headings,
/// the option falls back to the two-solve layout.
#[test]
fn the_encounter_radiation_grid_changes_only_where_the_radiation_is() {
    let m = read_mesh(&oracle_dir().join("barge.gdf")).unwrap();
    let c = Point3::new(30.0, 0.0, -0.5);
    let mesh = BemMesh::from_hydro_mesh(&m, false, true, &c).unwrap();
    let u = 5.0;
    let options = |headings: Vec<f64>, omegas: Vec<f64>, shared: bool| SolveOptions {
        rotation_center: c,
        omegas,
        headings_deg: headings,
        speed_m_s: u,
        encounter_radiation_grid: shared,
        ..SolveOptions::default()
    };
    let omegas = vec![0.4, 0.7, 1.0, 1.3];
    let run = |o: &SolveOptions| solve(&mesh, o, None, &|_, _| {}).unwrap();
    let two = run(&options(vec![135.0], omegas.clone(), false));
    let one = run(&options(vec![135.0], omegas.clone(), true));
    let systems = |s: &seaload::bem::solve::Solution| s.linear_solves.gmres + s.linear_solves.lu;
    assert_eq!(systems(&two), 2 * (2 * omegas.len() + 1));
    assert_eq!(systems(&one), 2 * (omegas.len() + 1));
    let (a, b) = (&two.results, &one.results);
    assert!(a.radiation_omega.is_empty());
    assert_eq!(b.radiation_grid().len(), omegas.len());
    let max = |m: &[[f64; 6]; 6]| m.iter().flatten().fold(0.0f64, |x, v| x.max(v.abs()));
    for w in 0..omegas.len() {
        assert_eq!(b.radiation_omega[w], b.encounter_omega[w][0]);
        assert_eq!(a.encounter_omega[w][0], b.encounter_omega[w][0]);
        for j in 0..6 {
            let (x, y) = (a.excitation.get(w, 0, j), b.excitation.get(w, 0, j));
            assert!(
                (x - y).norm() <= 1e-9 * x.norm().max(1.0),
                "F{j} at {w}: {x} vs {y}"
            );
        }
        let st = b.speed_terms.as_ref().unwrap();
        for (name, enc_a, enc_b, grid_b, parts) in [
            (
                "A",
                &a.added_mass_encounter[w][0],
                &b.added_mass_encounter[w][0],
                &b.added_mass[w],
                [
                    &st.added_mass_u0[w],
                    &st.added_mass_u1[w],
                    &st.added_mass_u2[w],
                ],
            ),
            (
                "B",
                &a.damping_encounter[w][0],
                &b.damping_encounter[w][0],
                &b.damping[w],
                [&st.damping_u0[w], &st.damping_u1[w], &st.damping_u2[w]],
            ),
        ] {
            let scale = max(enc_a);
            for i in 0..6 {
                for j in 0..6 {
                    let sum = parts[0][i][j] + u * parts[1][i][j] + u * u * parts[2][i][j];
                    assert!(
                        (enc_a[i][j] - enc_b[i][j]).abs() <= 1e-9 * scale,
                        "{name}{i}{j}"
                    );
                    assert!(
                        (grid_b[i][j] - enc_b[i][j]).abs() <= 1e-12 * scale,
                        "{name}{i}{j}"
                    );
                    assert!(
                        (sum - grid_b[i][j]).abs() <= 1e-9 * scale,
                        "{name}{i}{j} parts"
                    );
                }
            }
        }
    }
    // version 3 on disk, read back the same; a version 2 claiming the grid is refused
    let mut bytes = Vec::new();
    seaload::bem::database::write(b, &mut bytes).unwrap();
    let text = String::from_utf8(bytes).unwrap();
    assert!(text.contains("\"version\": 3"));
    let back = seaload::bem::database::from_str(&text, "shared.json").unwrap();
    assert_eq!(&back, b);
    let e = seaload::bem::database::from_str(
        &text.replace("\"version\": 3", "\"version\": 2"),
        "old.json",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("old.json") && e.contains("radiation_omega"),
        "{e}"
    );
    // the fall-backs: two headings; following seas past the turning point ω = g/(2U)
    let both = run(&options(vec![135.0, 180.0], omegas.clone(), true));
    assert!(both.results.radiation_omega.is_empty());
    assert_eq!(systems(&both), 2 * (3 * omegas.len() + 1));
    let turning = 9.81 / (2.0 * u);
    let following = vec![0.5 * turning, 1.5 * turning];
    let f = run(&options(vec![0.0], following.clone(), true));
    assert!(f.results.radiation_omega.is_empty());
    let slow = run(&options(
        vec![0.0],
        vec![0.3 * turning, 0.6 * turning],
        true,
    ));
    assert_eq!(slow.results.radiation_omega.len(), 2);
    assert!(slow.results.radiation_omega[0] < 0.3 * turning);
}
