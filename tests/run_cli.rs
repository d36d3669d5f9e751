//! `seaload run`: the output folder of DESIGN.md §4 from a small configuration, the BEM
//! cache (a changed sea state does not solve again), determinism (same inputs, same
//! files apart from timings), an existing folder kept without `--force`, configuration
//! errors with file, line and column (exit 2); the event cases' summed nodal
//! hydrodynamic loads against the simulation's forces (1 %); `simulate` and `loads`,
//! which stop at their stages.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("seaload-run-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_seaload"))
        .args(args)
        .current_dir(dir)
        .env("SEALOAD_CACHE", dir.join("cache"))
        .output()
        .unwrap()
}

/// A quick case: the barge, few panels and frequencies, 20 s of simulation.
fn small_config(dir: &Path, hs: f64) -> PathBuf {
    let p = dir.join(format!("small-{hs}.toml"));
    std::fs::write(
        &p,
        format!(
            r#"[model]
fixture = "barge"

[hydro]
omega = {{ min = 0.2, max = 1.8, count = 8 }}
panels = 300

[sea]
hs = {hs}
tp = 10.0
components = 40

[simulation]
duration = 20.0
dt = 0.1
"#
        ),
    )
    .unwrap();
    p
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn small_run_writes_the_output_folder_and_reuses_the_bem_cache() {
    let dir = temp_dir("small");
    let cfg = small_config(&dir, 6.0);
    let out = run(&dir, &["run", cfg.to_str().unwrap(), "-o", "a"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let a = dir.join("a");
    for f in [
        "summary.json",
        "hull.vtu",
        "hydro-mesh.gdf",
        "hydro.json",
        "hydro.1",
        "hydro.3",
        "hydro.4",
        "hydro.hst",
        "hull-earth.vtu",
        "timeseries.csv",
        "plots/heave-force-components.png",
        "plots/rao-heading-180.png",
    ] {
        assert!(a.join(f).is_file(), "{f} missing");
    }
    // the hull in the earth frame beside the mesh, and the WAMIT hydrostatics: hydro.hst
    // reads back to the database's stiffness about the CG (C33 = ρ g A_wp)
    let lowest_z = |file: &str| -> f64 {
        let text = std::fs::read_to_string(a.join(file)).unwrap();
        let points = text.split("<Points>").nth(1).unwrap();
        let values = points.split('>').nth(1).unwrap().split('<').next().unwrap();
        let xyz: Vec<f64> = values
            .split_whitespace()
            .map(|v| v.parse().unwrap())
            .collect();
        xyz.chunks(3).map(|p| p[2]).fold(f64::INFINITY, f64::min)
    };
    // the barge's keel: model z = 0, earth z = −draft (3 m, level)
    assert!(lowest_z("hull.vtu").abs() < 1e-9);
    assert!((lowest_z("hull-earth.vtu") + 3.0).abs() < 0.05);
    let db = seaload::bem::database::read(&a.join("hydro.json")).unwrap();
    let h = db.hydrostatics.as_ref().unwrap();
    let c = seaload::bem::wamit::read_hst(
        &a.join("hydro.hst"),
        &seaload::bem::wamit::WamitScale {
            rho: db.rho,
            g: db.g,
            ulen: 1.0,
        },
    )
    .unwrap();
    for (i, (row, want)) in c.iter().zip(&h.stiffness).enumerate() {
        for (j, (x, y)) in row.iter().zip(want).enumerate() {
            let scale = h.stiffness[i][i].abs().max(h.stiffness[j][j].abs());
            assert!((x - y).abs() <= 1e-6 * scale, "C[{i}][{j}]");
        }
    }
    let c33 = db.rho * db.g * h.waterplane_area;
    assert!((c[2][2] - c33).abs() <= 1e-6 * c33);
    let s = summary(&a);
    assert_eq!(s["status"], "complete");
    assert_eq!(s["hydro"]["cache"]["hit"], false);
    assert!(s["balance"]["converged"].as_bool().unwrap());
    let csv = std::fs::read_to_string(a.join("timeseries.csv")).unwrap();
    assert!(csv.starts_with("t,surge,sway,heave"), "{}", &csv[..60]);
    assert_eq!(csv.lines().count(), 1 + 201);
    // the main run (FEM shell) takes the FEM-integrated coefficients, so the summed
    // nodal hydrodynamic loads of every event reproduce its forces (issue 10: 1 %)
    assert_eq!(
        s["timedomain"]["struct nonlinear"]["linear_coefficients"],
        "FEM mesh (transfer)"
    );
    let events = s["events"]["events"].as_array().unwrap();
    assert!(!events.is_empty());
    for e in events {
        let h = &e["hydrodynamic_agreement"];
        let f = h["force_rel"].as_f64().unwrap();
        let m = h["moment_rel_to_components"].as_f64().unwrap();
        eprintln!(
            "event {}: hydrodynamic force {f:.2e}, moment {m:.2e}",
            e["label"]
        );
        assert!(f < 0.01, "{}: force {f}", e["label"]);
        // the moments differ at second order: the simulation turns the earth-frame
        // linear wrench into body axes, the nodal forces keep their earth directions
        // at the displaced nodes (a pitch θ moves the arm of a vertical force F by
        // θ·z); formats/run.md
        assert!(m < 0.03, "{}: moment {m}", e["label"]);
    }
    // the sections are cut from exactly the loads the decks hold: the run's check stage
    // re-cuts the decks as read back, and so does `seaload check --compare-sections`
    let ratio = s["check"]["sections_ratio"].as_f64().unwrap();
    assert!(ratio <= 1e-6, "decks against sections.csv: {ratio}");
    let fixture = run(&dir, &["fixture", "barge", "-o", "barge.bdf"]);
    assert!(fixture.status.success());
    for deck in ["a/loads.bdf", "a/loads.inp"] {
        let out = run(
            &dir,
            &[
                "check",
                "barge.bdf",
                deck,
                "--compare-sections",
                "a/sections.csv",
                "--sections-csv",
                "recut.csv",
            ],
        );
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{deck}: {text}");
        assert!(text.contains("against a/sections.csv"), "{text}");
        let recut = std::fs::read_to_string(dir.join("recut.csv")).unwrap();
        let original = std::fs::read_to_string(a.join("sections.csv")).unwrap();
        assert_eq!(recut.lines().count(), original.lines().count());
    }
    // a sections file that does not match the deck (one shear force 1 % of the largest
    // off) fails the check, naming the station
    let original = std::fs::read_to_string(a.join("sections.csv")).unwrap();
    let mut lines: Vec<String> = original.lines().map(str::to_string).collect();
    let (k, _) = lines
        .iter()
        .enumerate()
        .skip(1)
        .max_by(|x, y| {
            let shear = |l: &String| l.split(',').nth(6).unwrap().parse::<f64>().unwrap().abs();
            shear(x.1).total_cmp(&shear(y.1))
        })
        .unwrap();
    let mut fields: Vec<String> = lines[k].split(',').map(str::to_string).collect();
    let v: f64 = fields[6].parse().unwrap();
    fields[6] = format!("{:.9e}", v * 1.01);
    lines[k] = fields.join(",");
    std::fs::write(dir.join("off.csv"), lines.join("\n") + "\n").unwrap();
    let out = run(
        &dir,
        &[
            "check",
            "barge.bdf",
            "a/loads.inp",
            "--compare-sections",
            "off.csv",
        ],
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert!(
        text.contains("FAIL") && text.contains("shear_z_n at x ="),
        "{text}"
    );
    // no temporary files left behind
    for e in std::fs::read_dir(&a).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!n.ends_with(".tmp"), "{n}");
    }

    // same hydro inputs, another sea state: the database comes from the cache
    let cfg2 = small_config(&dir, 8.0);
    let out = run(&dir, &["run", cfg2.to_str().unwrap(), "-o", "b"]);
    assert!(out.status.success());
    let s2 = summary(&dir.join("b"));
    assert_eq!(s2["hydro"]["cache"]["hit"], true);
    assert_eq!(s2["hydro"]["cache"]["key"], s["hydro"]["cache"]["key"]);
    let same = std::fs::read(a.join("hydro.json")).unwrap()
        == std::fs::read(dir.join("b/hydro.json")).unwrap();
    assert!(same, "the cached database differs from the solved one");

    // the same inputs again (cache hit or not): identical files, timings aside
    let out = run(&dir, &["run", cfg.to_str().unwrap(), "-o", "c"]);
    assert!(out.status.success());
    let c = dir.join("c");
    for f in ["timeseries.csv", "hydro.json", "hydro-mesh.gdf", "hull.vtu"] {
        let same = std::fs::read(a.join(f)).unwrap() == std::fs::read(c.join(f)).unwrap();
        assert!(same, "{f} differs between two runs of the same inputs");
    }
    let strip = |mut v: Value| {
        let o = v.as_object_mut().unwrap();
        o.remove("timings_s");
        o["hydro"].as_object_mut().unwrap().remove("cache");
        o["transfer"].as_object_mut().unwrap().remove("cache");
        v
    };
    assert_eq!(strip(summary(&a)), strip(summary(&c)));

    // an existing folder is not written into without --force
    let out = run(&dir, &["run", cfg.to_str().unwrap(), "-o", "a"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--force"));
    let out = run(&dir, &["run", cfg.to_str().unwrap(), "-o", "a", "--force"]);
    assert!(out.status.success());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn simulate_and_loads_stop_at_their_stages() {
    let dir = temp_dir("stages");
    let cfg = small_config(&dir, 6.0);
    let out = run(
        &dir,
        &["simulate", cfg.to_str().unwrap(), "-o", "s", "--json"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let js: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(js["command"], "simulate");
    assert_eq!(js["status"], "complete");
    assert!(
        js["timedomain"]["struct nonlinear"]["steps"]
            .as_u64()
            .unwrap()
            > 0
    );
    assert!(js.get("events").is_none());
    let strip = |mut v: Value| {
        v.as_object_mut().unwrap().remove("timings_s");
        v
    };
    assert_eq!(strip(js.clone()), strip(summary(&dir.join("s"))));
    let s = dir.join("s");
    assert!(s.join("timeseries.csv").is_file());
    assert!(!s.join("loads.bdf").exists() && !s.join("plots").exists());

    let out = run(&dir, &["loads", cfg.to_str().unwrap(), "-o", "l", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let js: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(js["pass"], true);
    let cases = js["load_cases"].as_array().unwrap();
    // two events (max and min midship VBM), in both decks
    assert_eq!(cases.len(), 4, "{js}");
    for c in cases {
        let t = c["time"].as_f64().unwrap();
        assert!((0.0..=20.0).contains(&t), "{c}");
        assert!(c["imbalance"].as_f64().unwrap() < 1e-9, "{c}");
    }
    let l = dir.join("l");
    assert!(l.join("loads.bdf").is_file() && l.join("loads.inp").is_file());
    assert!(l.join("check.json").is_file() && !l.join("plots").exists());
    assert_eq!(summary(&l)["status"], "complete");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn configuration_errors_name_file_line_and_key() {
    let dir = temp_dir("bad");
    let cases = [
        ("[sea]\nhs = 4.0\nheigth = 3.0\n", "3:1", "heigth"),
        ("[simulation]\ndt = \"fast\"\n", "2:", "dt"),
        ("[sea]\nkind = \"tsunami\"\n", "", "sea.kind"),
        ("[simulation]\nduration = -5\n", "", "simulation.duration"),
        ("[events]\ntimes = [1.0, -2.0]\n", "", "events.times"),
        // a deck that is not there: refused before anything runs, at its value
        (
            "[model]\npath = \"no-such-ship.bdf\"\n",
            "2:8",
            "model.path",
        ),
    ];
    for (k, (text, at, key)) in cases.iter().enumerate() {
        let p = dir.join(format!("bad{k}.toml"));
        std::fs::write(&p, text).unwrap();
        let out = run(&dir, &["run", p.to_str().unwrap(), "-o", "never"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{text}: {err}");
        assert!(err.contains(&format!("bad{k}.toml:{at}")), "{text}: {err}");
        assert!(err.contains(key), "{text}: {err}");
        assert!(!dir.join("never").exists(), "{text}: output folder made");
    }
    let out = run(&dir, &["run", "missing.toml"]);
    assert_eq!(out.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A run at forward speed (issue 19): `simulation.speed_kn = 8` with `hydro.speeds_kn =
/// [0, 8]`. The database is solved at 8 kn (`hydro.json`, no WAMIT files) and at 0 kn
/// (`hydro-0kn.json`, a zero-speed database); the summary, the time series and the decks
/// say the speed; the cases balance and sum to the simulation's hydrodynamic force as at
/// zero speed (measured 1.2e-3 and 5e-4 of it; 2.9e-4 and 2.0e-4 at 0 kn: the difference
/// is the prescribed surge's constraint, which the loads leave out by design, formats/
/// loads.md: at speed it holds more, the case's free surge acceleration is 0.29 m/s²
/// from the simulation's and A∞₁₁ = 87 t turns that into the 25 kN seen); a second run
/// takes the database and the transfer at speed from the cache and writes the same. With
/// its one heading the radiation is solved at the grid waves' encounter frequencies (the
/// summary's `hydro.radiation_omega_rad_s`); with two, on the grid itself, and the head
/// sea's encounter frequencies beyond it are warned about.
#[test]
fn small_run_at_speed_says_the_speed_and_reuses_the_cache() {
    let dir = temp_dir("speed");
    let cfg = dir.join("speed.toml");
    std::fs::write(
        &cfg,
        r#"[model]
fixture = "barge"

[hydro]
omega = { min = 0.2, max = 2.4, count = 12 }
panels = 300
speeds_kn = [0, 8]

[sea]
hs = 6.0
tp = 10.0
components = 40

[simulation]
duration = 40.0
dt = 0.1
speed_kn = 8
compare_linear = false
compare_surfaces = false
"#,
    )
    .unwrap();
    let out = run(&dir, &["--quiet", "run", cfg.to_str().unwrap(), "-o", "a"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let a = dir.join("a");
    let s = summary(&a);
    let u = 8.0 * 1852.0 / 3600.0;
    assert_eq!(s["hydro"]["speed_kn"], 8.0);
    assert!((s["hydro"]["speed_m_s"].as_f64().unwrap() - u).abs() < 1e-12);
    assert_eq!(s["timedomain"]["speed_kn"], 8.0);
    assert_eq!(s["hydro"]["other_speeds"][0]["file"], "hydro-0kn.json");
    let db = seaload::bem::database::read(&a.join("hydro.json")).unwrap();
    assert!((db.speed_m_s - u).abs() < 1e-12);
    assert!(db.speed_terms.is_some());
    let zero = seaload::bem::database::read(&a.join("hydro-0kn.json")).unwrap();
    assert_eq!(zero.speed_m_s, 0.0);
    assert!(!a.join("hydro.1").exists(), "no WAMIT files at speed");
    // one heading: the radiation solved at the grid waves' encounter frequencies,
    // ω + ω²U/g = 0.2168 … 4.817 rad/s, which the sea's (up to 4.2 rad/s) stay within
    let enc = |w: f64| w + w * w / 9.81 * u;
    assert_eq!(db.radiation_omega.len(), 12);
    let range = &s["hydro"]["radiation_omega_rad_s"];
    assert!(
        (range[0].as_f64().unwrap() - enc(0.2)).abs() < 1e-9,
        "{range}"
    );
    assert!(
        (range[1].as_f64().unwrap() - enc(2.4)).abs() < 1e-9,
        "{range}"
    );
    let beyond = |s: &serde_json::Value| {
        s["timedomain"]["warnings"]
            .as_array()
            .is_some_and(|w| w.iter().any(|w| w["kind"] == "encounter_beyond_grid"))
    };
    assert!(!beyond(&s), "{}", s["timedomain"]);
    // the time series' last column is the frame's speed
    let ts = std::fs::read_to_string(a.join("timeseries.csv")).unwrap();
    let mut lines = ts.lines();
    assert!(lines.next().unwrap().ends_with(",speed_m_s"));
    let last: f64 = lines
        .next()
        .unwrap()
        .rsplit(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((last - u).abs() < 1e-12, "{last}");
    // the decks name the speed; the check passes
    let bdf = std::fs::read_to_string(a.join("loads.bdf")).unwrap();
    assert!(bdf.contains("TITLE = seaload event load cases at 8 kn"));
    assert!(bdf.contains(", 8 kn\n"));
    let inp = std::fs::read_to_string(a.join("loads.inp")).unwrap();
    assert!(inp.contains(", 8 kn"));
    assert_eq!(s["check"]["pass"], true, "{}", s["check"]);
    for e in s["events"]["events"].as_array().unwrap() {
        let h = &e["hydrodynamic_agreement"];
        let f = h["force_rel"].as_f64().unwrap();
        eprintln!("{}: hydrodynamic {f:.2e}", e["label"]);
        assert!(f < 5e-3, "{e}");
    }
    // again: from the cache, the same time series
    let out = run(&dir, &["--quiet", "run", cfg.to_str().unwrap(), "-o", "b"]);
    assert!(out.status.success());
    let s2 = summary(&dir.join("b"));
    assert_eq!(s2["hydro"]["cache"]["hit"], true);
    assert_eq!(s2["hydro"]["cache"]["key"], s["hydro"]["cache"]["key"]);
    assert_eq!(s2["transfer"]["cache"]["hit"], true);
    assert_eq!(s2["hydro"]["other_speeds"][0]["cache"]["hit"], true);
    let ts2 = std::fs::read_to_string(dir.join("b/timeseries.csv")).unwrap();
    assert!(ts == ts2, "the cached run's time series differs");
    // the same configuration with one line replaced, run into `out`: its summary
    let variant = |from: &str, to: &str, out: &str| {
        let path = dir.join(format!("{out}.toml"));
        let text = std::fs::read_to_string(&cfg).unwrap();
        assert!(text.contains(from));
        std::fs::write(&path, text.replace(from, to)).unwrap();
        let o = run(&dir, &["--quiet", "run", path.to_str().unwrap(), "-o", out]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        summary(&dir.join(out))
    };
    // free surge at speed: said (nothing holds the ship at its speed)
    let sf = variant(
        "speed_kn = 8\n",
        "speed_kn = 8\nhorizontal = \"free\"\n",
        "f",
    );
    assert!(
        sf["timedomain"]["warnings"]
            .as_array()
            .is_some_and(|w| w.iter().any(|w| w["kind"] == "free_surge_at_speed")),
        "{}",
        sf["timedomain"]
    );
    // two headings: the radiation on the grid itself, up to 2.4 rad/s, which the head
    // sea's encounter frequencies pass: said
    let s2h = variant(
        "panels = 300\n",
        "panels = 300\nheadings_deg = [180, 150]\n",
        "h",
    );
    assert!(s2h["hydro"].get("radiation_omega_rad_s").is_none());
    assert!(beyond(&s2h), "{}", s2h["timedomain"]);
    // the zero-speed run of the same ship has another database
    let s0 = variant("speed_kn = 8\n", "speed_kn = 0\n", "z");
    assert_ne!(s0["hydro"]["cache"]["key"], s["hydro"]["cache"]["key"]);
    assert_eq!(s0["hydro"]["speed_kn"], 0.0);
    assert!(dir.join("z/hydro.1").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A regression guard, not a validation: the outputs of the small barge run committed
/// in tests/reference/run-barge, the text files whole, the larger ones as fingerprints
/// (fingerprint.py there). The hydro files (mesh, database, WAMIT) are as the command
/// line wrote them before the run became `seaload::pipeline` (commit c65332a); the
/// time-domain outputs (time series, sections, check, summary, decks) as written since
/// the excitation is interpolated about the CG between the frequencies (issue 24 item
/// 17: on this 8-frequency grid the largest VBM moved −2.8 %; that fix is validated
/// against BEM solves at the wave's frequency in tests/timedomain_bem.rs), and the
/// sections since a mass or load exactly at a cut counts half on each side (item 18:
/// the element masses at the barge's odd stations; tested in src/loads/sections.rs), and
/// the decks, sections, check and summary since the nodal moments are written as MOMENT
/// cards where the grid carries them (item 2: the barge's point masses hang on beam
/// grids, so its decks hold 12 MOMENT cards instead of force couples; sections.csv gained
/// its moment reference columns, check.json and the summary the sections' comparison,
/// the sections' values are unchanged; tested in tests/loads.rs against MYSTRAN and
/// CalculiX), and since the radiation matrices are in WAMIT's order, force on i due to the
/// motion of j (issue 19): hydro.json is version 2 (its matrices transposed, the
/// encounter arrays added; its values, and hydro.1/.3/.4, unchanged), and the time
/// domain on the FEM outer shell now takes the shell's own coefficients in that order;
/// before, it used their transpose, and there their heave–pitch couplings are not
/// symmetric (they integrate the hydro mesh's potentials over the FEM faces): the heave
/// moved 0.15 % and the pitch 0.53 % of their largest values, the sections and check
/// with them; and since every coupling's retardation function takes the damping tail of
/// its motion mode, anchored on its last value whatever its sign (the rule the load
/// cases' nodal memory can follow: before, a coupling kept a tail only when its own last
/// three values were positive, and the nodal memory of the barge's heave was 37 % off
/// the simulation's, tests/events.rs): the pitch moved 0.23 % and the heave 0.009 % of
/// their largest values, and the time series gained its `speed_m_s` column and the
/// summary its speed keys (issue 19). The fingerprint of loads.bdf cuts its bulk data at
/// the field columns since (two full large fields abut, `3.37E-16-9.99E-1`, and were one
/// word, whose round-off digits changed the hash between builds): its entry was remade
/// with that cut from the reference run's own deck, not from a new run's. The run
/// must write the same: every word the same, every number within 1e-6 of its value or
/// 1e-9 of the file's largest (the last digits of a solve may differ between CPUs);
/// `timings_s`, the version and the cache key (a hash of the bits of the inputs) are
/// left out of the summary.
#[test]
fn run_writes_the_outputs_of_the_reference_run() {
    let dir = temp_dir("reference");
    let cfg = small_config(&dir, 6.0);
    let out = run(&dir, &["--quiet", "run", cfg.to_str().unwrap(), "-o", "r"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let new = dir.join("r");
    let reference = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference/run-barge");
    let reference_config: Value = serde_json::from_str::<Value>(
        &std::fs::read_to_string(reference.join("summary.json")).unwrap(),
    )
    .unwrap()["config"]
        .clone();
    for name in [
        "check.json",
        "hydro-mesh.gdf",
        "hydro.1",
        "hydro.3",
        "hydro.4",
        "hydro.json",
        "sections.csv",
        "sections.json",
        "summary.json",
        "timeseries.csv",
    ] {
        let read = |d: &Path| {
            let text = std::fs::read_to_string(d.join(name)).unwrap();
            if name == "summary.json" {
                let mut v: Value = serde_json::from_str(&text).unwrap();
                let o = v.as_object_mut().unwrap();
                o.remove("timings_s");
                o.remove("seaload_version");
                v["hydro"]["cache"]["key"] = Value::Null;
                // the RAO plot is named by its heading in degrees since (it was
                // rao-heading-0.png, the index of the heading)
                if let Some(files) = v["plots"]["files"].as_array_mut() {
                    for f in files.iter_mut() {
                        if f == "plots/rao-heading-0.png" {
                            *f = Value::from("plots/rao-heading-180.png");
                        }
                    }
                }
                // configuration keys added since (formats/run.md: keys are added, never
                // renamed) are left out; every key the reference has must keep its value
                if d == new.as_path() {
                    for (section, keys) in reference_config.as_object().unwrap() {
                        if let Some(m) = v["config"][section].as_object_mut() {
                            m.retain(|k, _| keys.get(k).is_some());
                        }
                    }
                }
                serde_json::to_string_pretty(&v).unwrap()
            } else if name == "hydro.json" && d == new.as_path() {
                // A(0) (for hydro.1's PER = −1 block) was added since: left out
                let mut v: Value = serde_json::from_str(&text).unwrap();
                let o = v.as_object_mut().unwrap();
                assert!(o.remove("added_mass_zero").is_some(), "hydro.json: A(0)");
                serde_json::to_string_pretty(&v).unwrap()
            } else if name == "hydro.json" {
                let v: Value = serde_json::from_str(&text).unwrap();
                serde_json::to_string_pretty(&v).unwrap()
            } else if name == "hydro.1" && d == new.as_path() {
                // the PER = −1 block (36 lines, first) was added since: left out
                let lines: Vec<&str> = text.lines().collect();
                assert!(
                    lines[..36]
                        .iter()
                        .all(|l| l.trim_start().starts_with("-1.0"))
                );
                lines[36..].iter().map(|l| format!("{l}\n")).collect()
            } else {
                text
            }
        };
        same_text(name, &read(&reference), &read(&new));
    }
    let prints: Value = serde_json::from_str(
        &std::fs::read_to_string(reference.join("fingerprints.json")).unwrap(),
    )
    .unwrap();
    for (name, want) in prints.as_object().unwrap() {
        let text = std::fs::read_to_string(new.join(name)).unwrap();
        let got = fingerprint(&if name.ends_with(".bdf") {
            bdf_fields(&text)
        } else {
            text
        });
        for key in ["lines", "numbers", "text_fnv1a"] {
            assert_eq!(got[key], want[key], "{name}: {key}");
        }
        let (a, b) = (
            got["abs_sum"].as_f64().unwrap(),
            want["abs_sum"].as_f64().unwrap(),
        );
        assert!(
            (a - b).abs() <= 1e-7 * b.abs(),
            "{name}: sum {a} against {b}"
        );
    }
    // the plots are there (their pixels are not compared)
    for p in ["heave-force-components", "rao-heading-180", "sections-vbm"] {
        assert!(new.join(format!("plots/{p}.png")).is_file(), "{p}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

const SEPARATORS: &[char] = &[
    ' ', '\t', '\r', '\n', ',', '"', '<', '>', '=', '(', ')', '[', ']', '{', '}', ':', ';',
];

/// A number as fingerprint.py reads it: decimal, with an E exponent or Nastran's bare
/// signed one (`1.25-3`).
fn number(t: &str) -> Option<f64> {
    let b = t.as_bytes();
    let mut i = usize::from(matches!(b.first(), Some(b'+' | b'-')));
    let digits = |i: &mut usize| {
        let s = *i;
        while *i < b.len() && b[*i].is_ascii_digit() {
            *i += 1;
        }
        *i - s
    };
    let int = digits(&mut i);
    let mut frac = 0;
    if i < b.len() && b[i] == b'.' {
        i += 1;
        frac = digits(&mut i);
    }
    if int == 0 && frac == 0 {
        return None;
    }
    let mantissa: f64 = t[..i].parse().ok()?;
    if i == b.len() {
        return Some(mantissa);
    }
    let e_start = if matches!(b[i], b'e' | b'E') {
        i + 1
    } else {
        i
    };
    let mut j = e_start + usize::from(matches!(b.get(e_start), Some(b'+' | b'-')));
    if e_start == i && j == e_start {
        return None; // Nastran's form needs its sign
    }
    if digits(&mut j) == 0 || j != b.len() {
        return None;
    }
    let e: i32 = t[e_start..].parse().ok()?;
    Some(mantissa * 10f64.powi(e))
}

/// A Nastran deck with its bulk data's fields separated by a space, as fingerprint.py
/// cuts them: 8 columns, 16 in large-field cards (a `*` in the first field), so that two
/// numbers that fill their fields and abut are two numbers.
fn bdf_fields(text: &str) -> String {
    let mut out = Vec::new();
    let mut bulk = false;
    for line in text.split('\n') {
        if !bulk || line.starts_with('$') {
            bulk = bulk || line.trim().eq_ignore_ascii_case("BEGIN BULK");
            out.push(line.to_string());
            continue;
        }
        let chars: Vec<char> = line.chars().collect();
        let width = if chars.iter().take(8).any(|&c| c == '*') {
            16
        } else {
            8
        };
        let mut fields = vec![chars.iter().take(8).collect::<String>()];
        let mut i = 8;
        while i < chars.len() {
            fields.push(chars[i..(i + width).min(chars.len())].iter().collect());
            i += width;
        }
        out.push(fields.join(" "));
    }
    out.join("\n")
}

fn fingerprint(text: &str) -> Value {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let (mut count, mut sum) = (0u64, 0.0f64);
    for t in text.split(SEPARATORS).filter(|t| !t.is_empty()) {
        match number(t) {
            Some(x) => {
                count += 1;
                sum += x.abs();
            }
            None => {
                for &c in t.as_bytes().iter().chain(b"\n") {
                    h ^= c as u64;
                    h = h.wrapping_mul(0x0100_0000_01b3);
                }
            }
        }
    }
    serde_json::json!({
        "lines": text.matches('\n').count(),
        "text_fnv1a": format!("{h:016x}"),
        "numbers": count,
        "abs_sum": sum,
    })
}

/// The same words in the same order and the same numbers to 1e-6 (or 1e-9 of the
/// file's largest).
fn same_text(name: &str, want: &str, got: &str) {
    let split = |s: &str| -> Vec<String> {
        s.split(SEPARATORS)
            .filter(|t| !t.is_empty())
            .map(String::from)
            .collect()
    };
    let (a, b) = (split(want), split(got));
    assert_eq!(
        a.len(),
        b.len(),
        "{name}: {} tokens against {}",
        b.len(),
        a.len()
    );
    let largest = a
        .iter()
        .filter_map(|t| number(t))
        .fold(0.0f64, |m, x| m.max(x.abs()));
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        match (number(x), number(y)) {
            (Some(p), Some(q)) => assert!(
                (p - q).abs() <= 1e-6 * p.abs().max(q.abs()) + 1e-9 * largest,
                "{name}: token {k}: {y} against {x}"
            ),
            _ => assert_eq!(x, y, "{name}: token {k}"),
        }
    }
}

/// A deck whose INCLUDE lies in the output folder, under the name of an output
/// (`loads.bdf`): with `--force` the run used to overwrite it. It is refused before
/// anything is written, and the input stays as it was.
#[test]
fn an_include_in_the_output_folder_is_never_overwritten() {
    let dir = temp_dir("include-out");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let fixture =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/barge.bdf"))
            .unwrap();
    // the bulk data in out/loads.bdf, the main deck beside the folder includes it
    let bulk: String = fixture
        .lines()
        .filter(|l| !l.starts_with("ENDDATA"))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(out.join("loads.bdf"), &bulk).unwrap();
    std::fs::write(dir.join("ship.bdf"), "INCLUDE 'out/loads.bdf'\nENDDATA\n").unwrap();
    let cfg = dir.join("ship.toml");
    std::fs::write(&cfg, "[model]\npath = \"ship.bdf\"\n").unwrap();
    let res = run(
        &dir,
        &["run", cfg.to_str().unwrap(), "-o", "out", "--force"],
    );
    let err = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(2), "{err}");
    assert!(err.contains("lies in the output folder"), "{err}");
    assert!(err.contains("loads.bdf"), "{err}");
    assert_eq!(
        std::fs::read_to_string(out.join("loads.bdf")).unwrap(),
        bulk
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn hydro_mesh_on_the_command_line_replaces_the_mesher_and_bad_ones_stop_the_run() {
    let dir = temp_dir("hydro-mesh");
    let config = small_config(&dir, 6.0);
    // the mesher's own mesh of a first run, given back
    let first = run(
        &dir,
        &[
            "run",
            config.to_str().unwrap(),
            "-o",
            "a",
            "--until",
            "mesh",
        ],
    );
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    std::fs::copy(dir.join("a/hydro-mesh.gdf"), dir.join("mine.gdf")).unwrap();
    let second = run(
        &dir,
        &[
            "run",
            config.to_str().unwrap(),
            "-o",
            "b",
            "--until",
            "mesh",
            "--hydro-mesh",
            "mine.gdf",
        ],
    );
    let err = String::from_utf8_lossy(&second.stderr);
    assert!(second.status.success(), "{err}");
    assert!(err.contains("from mine.gdf, on the FEM hull"), "{err}");
    assert_eq!(
        summary(&dir.join("a"))["mesh"]["volume_m3"],
        summary(&dir.join("b"))["mesh"]["volume_m3"]
    );
    // a file that is not there, and one that is not a mesh: exit 2, named
    let missing = run(
        &dir,
        &[
            "run",
            config.to_str().unwrap(),
            "-o",
            "c",
            "--hydro-mesh",
            "none.gdf",
        ],
    );
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("none.gdf"));
    std::fs::write(dir.join("bad.gdf"), "title\n1.0 9.81\n0 0\n1\n0 0 x\n").unwrap();
    let bad = run(
        &dir,
        &[
            "run",
            config.to_str().unwrap(),
            "-o",
            "d",
            "--hydro-mesh",
            "bad.gdf",
        ],
    );
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("bad.gdf:5:"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The containership fixture (bulbous bow, propeller aperture, immersed transom) runs
/// through `seaload run` as it is: its mesh uses the FEM shell at the bulb and the
/// aperture (`shell_patch`), holds the FEM hull's volume to 1 %, and the event load cases
/// reproduce the simulated hydrodynamic forces as on the barge.
#[test]
fn containership_runs_through_without_edits() {
    let dir = temp_dir("containership");
    let cfg = dir.join("containership.toml");
    std::fs::write(
        &cfg,
        r#"[model]
fixture = "containership"

[hydro]
omega = { min = 0.3, max = 1.2, count = 6 }
panels = 500

[sea]
hs = 8.0
tp = 11.0
components = 40

[simulation]
duration = 20.0
dt = 0.1
"#,
    )
    .unwrap();
    let out = run(&dir, &["run", cfg.to_str().unwrap(), "-o", "a"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let s = summary(&dir.join("a"));
    assert_eq!(s["status"], "complete");
    let mesh = &s["mesh"];
    let kinds: Vec<&str> = mesh["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["kind"].as_str().unwrap())
        .collect();
    assert!(kinds.contains(&"shell_patch"), "{kinds:?}");
    let v = mesh["volume_error_rel"].as_f64().unwrap();
    let a = mesh["waterplane_area_error_rel"].as_f64().unwrap();
    assert!(
        v.abs() < 0.01 && a.abs() < 0.01,
        "volume {v}, waterplane {a}"
    );
    let events = s["events"]["events"].as_array().unwrap();
    assert!(!events.is_empty());
    for e in events {
        let f = e["hydrodynamic_agreement"]["force_rel"].as_f64().unwrap();
        assert!(f < 0.01, "{}: force {f}", e["label"]);
    }
    let ratio = s["check"]["sections_ratio"].as_f64().unwrap();
    assert!(ratio <= 1e-6, "decks against sections.csv: {ratio}");
    let _ = std::fs::remove_dir_all(&dir);
}
