//! `seaload hydro`: JSON keys of DESIGN.md §4, the database file read back equal to the
//! JSON, the WAMIT export read back, exit 2 on bad flags, inputs never overwritten. Small
//! meshes and one or two frequencies so that a debug build stays quick.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use seaload::bem::{database, wamit};

fn seaload() -> Command {
    Command::new(env!("CARGO_BIN_EXE_seaload"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("seaload-hydro-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A hemisphere of radius 1 m below z = 0 as a whole-body GDF: `n_t` rings from the
/// bottom pole (its panels are triangles, the pole repeated) and `n_p` sectors; corners
/// ordered for outward normals.
fn hemisphere_gdf(path: &Path, n_t: usize, n_p: usize) {
    let point = |i: usize, j: usize| -> String {
        if i == 0 {
            return "0.0 0.0 -1.0".into();
        }
        let t = std::f64::consts::FRAC_PI_2 * i as f64 / n_t as f64;
        let p = 2.0 * std::f64::consts::PI * (j % n_p) as f64 / n_p as f64;
        format!(
            "{:.15} {:.15} {:.15}",
            t.sin() * p.cos(),
            t.sin() * p.sin(),
            -t.cos()
        )
    };
    let mut s = format!("hemisphere r = 1 m\n1.0 9.81\n0 0\n{}\n", n_t * n_p);
    for i in 0..n_t {
        for j in 0..n_p {
            for (a, b) in [(i, j), (i, j + 1), (i + 1, j + 1), (i + 1, j)] {
                s.push_str(&point(a, b));
                s.push('\n');
            }
        }
    }
    std::fs::write(path, s).unwrap();
}

fn run(args: &[&str]) -> Output {
    seaload().current_dir(root()).args(args).output().unwrap()
}

fn ok_json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

const KEYS: [&str; 14] = [
    "rho",
    "g",
    "depth",
    "rotation_center",
    "panels",
    "omega",
    "heading_deg",
    "added_mass",
    "damping",
    "added_mass_inf",
    "excitation",
    "froude_krylov",
    "diffraction",
    "hydrostatics",
];

#[test]
fn mesh_json_database_and_wamit_agree() {
    let dir = temp_dir("mesh");
    let gdf = dir.join("hemi.gdf");
    hemisphere_gdf(&gdf, 4, 8);
    let before = std::fs::read(&gdf).unwrap();
    let db = dir.join("hemi.hydro.json");
    let prefix = dir.join("out").join("hemi");
    std::fs::create_dir_all(prefix.parent().unwrap()).unwrap();
    let out = run(&[
        "--no-progress",
        "hydro",
        "--mesh",
        gdf.to_str().unwrap(),
        "--omega",
        "0.8,1.5",
        "--heading",
        "180,90",
        "--rho",
        "1000",
        "-o",
        db.to_str().unwrap(),
        "--wamit",
        prefix.to_str().unwrap(),
        "--wamit-ulen",
        "2",
        "--json",
    ]);
    let v = ok_json(&out);
    for key in KEYS {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert_eq!(v["rho"], 1000.0);
    assert_eq!(v["depth"], serde_json::Value::Null);
    assert_eq!(v["panels"], 32);
    assert_eq!(v["symmetry"], true);
    assert_eq!(v["omega"].as_array().unwrap().len(), 2);
    assert_eq!(v["excitation"]["re"][1][1].as_array().unwrap().len(), 6);
    assert_eq!(v["added_mass"][0].as_array().unwrap().len(), 6);
    // a mesh has no mass: no RAOs
    assert_eq!(v["rao"], serde_json::Value::Null);
    // heave added mass of a hemisphere is of the order of its displaced mass, 2094 kg
    let a33 = v["added_mass"][0][2][2].as_f64().unwrap();
    assert!(a33 > 500.0 && a33 < 3000.0, "{a33}");

    // the database file is what --json printed: the results with their header
    let text = std::fs::read_to_string(&db).unwrap();
    let file: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(file, v);
    assert_eq!(file["format"], "seaload-hydro");
    assert_eq!(file["version"], 2);
    assert_eq!(file["index_order"], "force,motion");
    assert!(
        file["conventions"]["time_dependence"]
            .as_str()
            .unwrap()
            .contains("exp(-i omega t)")
    );
    let mut stripped = file.as_object().unwrap().clone();
    for k in ["format", "version", "index_order", "conventions", "units"] {
        stripped.remove(k);
    }
    let results = database::read(&db).unwrap();
    assert_eq!(
        serde_json::to_value(&results).unwrap(),
        serde_json::Value::Object(stripped)
    );

    // the WAMIT export reads back to the same numbers (7 significant digits)
    let w = wamit::read(
        &prefix,
        &wamit::WamitScale {
            rho: 1000.0,
            g: 9.81,
            ulen: 2.0,
        },
    )
    .unwrap();
    assert!(!wamit::paths(&prefix)[2].exists(), "no .4 without RAOs");
    let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-6 * scale;
    // the zero-frequency limit comes first (PER = −1), then the database's frequencies
    assert_eq!(w.omega[0], 0.0);
    assert_eq!(w.omega.len(), results.omega.len() + 1);
    let a0 = results.added_mass_zero.expect("A(0) with --wamit");
    // A(0) of a floating hemisphere is above A(∞) in heave (Hulme: 0.831 against 0.5)
    assert!(a0[2][2] > results.added_mass_inf[2][2]);
    for i in 0..6 {
        for j in 0..6 {
            assert!(close(w.added_mass[0][i][j], a0[i][j], a0[2][2]));
        }
    }
    let w_added_mass = &w.added_mass[1..];
    let w_damping = &w.damping[1..];
    for (wi, _) in results.omega.iter().enumerate() {
        let scale_a = results.added_mass[wi]
            .iter()
            .flatten()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let scale_b = results.damping[wi]
            .iter()
            .flatten()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        for i in 0..6 {
            for j in 0..6 {
                assert!(close(
                    w_added_mass[wi][i][j],
                    results.added_mass[wi][i][j],
                    scale_a
                ));
                assert!(close(
                    w_damping[wi][i][j],
                    results.damping[wi][i][j],
                    scale_b
                ));
            }
        }
        let x = w.excitation.as_ref().unwrap();
        for b in 0..2 {
            let scale = (0..6)
                .map(|j| results.excitation.get(wi, b, j).norm())
                .fold(0.0, f64::max);
            for j in 0..6 {
                let (e, f) = (x.get(wi, b, j), results.excitation.get(wi, b, j));
                assert!(
                    close(e.re, f.re, scale) && close(e.im, f.im, scale),
                    "{e} {f}"
                );
            }
        }
    }
    assert_eq!(w.heading_deg, vec![180.0, 90.0]);

    // the input is never overwritten
    let out = run(&[
        "hydro",
        "--mesh",
        gdf.to_str().unwrap(),
        "--omega",
        "1",
        "-o",
        gdf.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("refusing to overwrite the input"));
    assert_eq!(std::fs::read(&gdf).unwrap(), before);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn model_gets_mass_matrix_and_raos_about_its_cg() {
    let v = ok_json(&run(&[
        "--quiet",
        "hydro",
        "fixtures/barge.bdf",
        "--omega",
        "0.6",
        "--panels",
        "100",
        "--json",
    ]));
    for key in KEYS.iter().chain(&["mass_matrix", "rao"]) {
        assert!(
            v.get(*key).is_some_and(|x| !x.is_null() || *key == "depth"),
            "missing key {key}"
        );
    }
    let m = &v["mass_matrix"];
    let mass = m[0][0].as_f64().unwrap();
    let volume = v["hydrostatics"]["volume"].as_f64().unwrap();
    // floating: mass = rho V (balance tolerance)
    assert!(
        (mass - 1025.0 * volume).abs() < 1e-6 * mass,
        "{mass} {volume}"
    );
    // about the CG the mass matrix has no translation-rotation coupling
    for i in 0..3 {
        for j in 3..6 {
            assert!(m[i][j].as_f64().unwrap().abs() < 1e-6 * mass, "M[{i}][{j}]");
        }
    }
    assert!(v["hydrostatics"]["stiffness"][2][2].as_f64().unwrap() > 0.0);
    // head seas: heave RAO finite and non-zero, sway RAO zero by symmetry
    let heave = v["rao"]["re"][0][0][2]
        .as_f64()
        .unwrap()
        .hypot(v["rao"]["im"][0][0][2].as_f64().unwrap());
    assert!(heave > 0.05 && heave < 5.0, "{heave}");
    let sway = v["rao"]["re"][0][0][1].as_f64().unwrap().abs();
    assert!(sway < 1e-6, "{sway}");
}

/// `--depth H`: the database says the depth, the wavenumber is `k₀` of
/// `ω² = g k₀ tanh k₀h`, and a body through the sea bed exits 2.
#[test]
fn finite_depth_goes_into_the_results() {
    let dir = temp_dir("depth");
    let gdf = dir.join("h.gdf");
    hemisphere_gdf(&gdf, 3, 8);
    let g = gdf.to_str().unwrap();
    let v = ok_json(&run(&[
        "--no-progress",
        "hydro",
        "--mesh",
        g,
        "--omega",
        "1",
        "--depth",
        "3",
        "--json",
    ]));
    assert_eq!(v["depth"], 3.0);
    let k = v["wavenumber"][0].as_f64().unwrap();
    assert!((k * (k * 3.0).tanh() - 1.0 / 9.81).abs() < 1e-12, "{k}");
    assert!(k > 1.0 / 9.81 * 1.001, "{k}");
    let out = run(&["hydro", "--mesh", g, "--omega", "1", "--depth", "0.5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("sea bed"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A mesh file with a panel above the water is refused before the solve (exit 2, bad
/// input), naming the panel and where its corner is, not as a singular system (issue 24
/// item 15); the fixtures' own meshes, written and read back, pass.
#[test]
fn a_mesh_file_with_a_panel_above_water_is_refused_by_name() {
    let dir = temp_dir("above");
    let gdf = dir.join("h.gdf");
    hemisphere_gdf(&gdf, 3, 8);
    // the last panel is in the top ring: its two corners on z = 0 go up to z = 0.25
    let text = std::fs::read_to_string(&gdf).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let n = lines.len();
    for line in &mut lines[n - 4..] {
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        if v[2].abs() < 1e-12 {
            *line = format!("{} {} 0.25", v[0], v[1]);
        }
    }
    let lifted = dir.join("lifted.gdf");
    std::fs::write(&lifted, lines.join("\n") + "\n").unwrap();
    let l = lifted.to_str().unwrap();
    let out = run(&["hydro", "--mesh", l, "--omega", "1"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains(&format!(
            "error: {l}: hull panel 24 (1-based): its corner at ("
        )) && err.contains("2.500e-1 m above the calm water z = 0")
            && !err.contains("singular"),
        "{err}"
    );
    // seaload's own meshes: coarse, trimmed, through a file
    for name in ["wigley", "frigate"] {
        let own = dir.join(format!("{name}.gdf"));
        let o = own.to_str().unwrap();
        let out = run(&[
            "--quiet",
            "mesh",
            &format!("fixtures/{name}.bdf"),
            "-o",
            o,
            "--panels",
            "150",
            "--max-volume-error",
            "inf",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        ok_json(&run(&[
            "--quiet", "hydro", "--mesh", o, "--omega", "1", "--json",
        ]));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_flags_exit_2_naming_flag_and_value() {
    let dir = temp_dir("flags");
    let gdf = dir.join("h.gdf");
    hemisphere_gdf(&gdf, 2, 4);
    let g = gdf.to_str().unwrap();
    let cases: [(&[&str], &str); 10] = [
        (&["--omega", "fast"], "--omega fast"),
        (&["--omega", "-1"], "--omega -1"),
        (&["--omega", "1:0:0.1"], "--omega 1:0:0.1"),
        (&["--omega", "1", "--heading", "x"], "--heading x"),
        (&["--omega", "1", "--rho=-3"], "--rho -3"),
        (&["--omega", "0,1", "--depth", "50"], "--depth 50"),
        (&["--omega", "1", "--depth", "deep"], "--depth deep"),
        (
            &["--omega", "1", "--rotation-center", "1,2"],
            "--rotation-center 1,2",
        ),
        (&["--omega", "1", "--symmetry", "maybe"], "--symmetry maybe"),
        (&["--omega", "1", "--lid", "yes"], "--lid yes"),
    ];
    for (extra, expect) in cases {
        let mut args = vec!["hydro", "--mesh", g];
        args.extend_from_slice(extra);
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(expect), "{extra:?}: {err}");
    }
    // missing --omega, missing input, and a missing mesh file
    assert_eq!(run(&["hydro", "--mesh", g]).status.code(), Some(2));
    assert_eq!(run(&["hydro", "--omega", "1"]).status.code(), Some(2));
    let out = run(&["hydro", "--mesh", "no/such.gdf", "--omega", "1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such.gdf"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--threads 2000` starts no more threads than the machine has cores: the solve
/// finishes and gives the database of the default (it ran for ever before).
#[test]
fn many_more_threads_than_cores_are_not_started() {
    let dir = temp_dir("threads");
    let gdf = dir.join("hemi.gdf");
    hemisphere_gdf(&gdf, 4, 8);
    let solve = |threads: Option<&str>| {
        let mut args = vec!["--no-progress", "--quiet"];
        if let Some(t) = threads {
            args.extend(["--threads", t]);
        }
        args.extend([
            "hydro",
            "--mesh",
            gdf.to_str().unwrap(),
            "--omega",
            "0.8",
            "--json",
        ]);
        let out = run(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v["added_mass"].clone()
    };
    fn numbers(v: &serde_json::Value, out: &mut Vec<f64>) {
        match v {
            serde_json::Value::Number(n) => out.push(n.as_f64().unwrap()),
            serde_json::Value::Array(a) => a.iter().for_each(|x| numbers(x, out)),
            _ => {}
        }
    }
    let (mut many, mut default) = (Vec::new(), Vec::new());
    numbers(&solve(Some("2000")), &mut many);
    numbers(&solve(None), &mut default);
    assert!(!many.is_empty() && many.len() == default.len());
    let scale = default.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (a, b) in many.iter().zip(&default) {
        assert!((a - b).abs() <= 1e-12 * scale, "{a} against {b}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
