//! `seaload::pipeline` as a library: the barge through every stage to the checked decks
//! in memory, a stop after a given stage, the cache (a hit reproduces the solve's
//! outputs, a corrupt entry is a warning and a new solve), cancellation, the
//! configuration's errors with their positions, and the M + A∞ check of the time domain.

use seaload::pipeline::{
    Cache, ConfigSource, DirCache, ErrorKind, Job, MemorySink, NoCache, NullSink, Pipeline,
    Reporter, RunConfig, RunContext, Silent, Stage, Status, Warning,
};

/// The barge with few panels and frequencies and 20 s of simulation (as tests/run_cli.rs).
const SMALL: &str = r#"[model]
fixture = "barge"

[hydro]
omega = { min = 0.2, max = 1.8, count = 8 }
panels = 300

[sea]
hs = 6.0
tp = 10.0
components = 40

[simulation]
duration = 20.0
dt = 0.1
"#;

/// The job of the configuration `text` of file `name`, or its problems.
fn try_job(text: &str, name: &str) -> Result<Job, seaload::pipeline::ConfigError> {
    let source = ConfigSource {
        name: name.into(),
        text: text.into(),
        base: ".".into(),
    };
    let config = RunConfig::parse(text, name)?;
    Job::new(config, &source, RunContext::default())
}

fn job(text: &str) -> Job {
    try_job(text, "small.toml").unwrap()
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("seaload-pipeline-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Counts the stages and keeps the warnings.
#[derive(Default)]
struct Recorder {
    started: Vec<(Stage, usize, usize)>,
    finished: Vec<Stage>,
    warnings: Vec<Warning>,
    progress_calls: usize,
    /// (stage, done, total) of every progress report.
    progress: Vec<(Stage, u64, u64)>,
    cancel_after: Option<Stage>,
}

impl Reporter for Recorder {
    fn stage_started(&mut self, stage: Stage, index: usize, total: usize, _what: &str) {
        self.started.push((stage, index, total));
    }
    fn progress(&mut self, stage: Stage, p: &seaload::pipeline::Progress) {
        self.progress_calls += 1;
        self.progress.push((stage, p.done, p.total));
    }
    fn stage_finished(&mut self, stage: Stage, _line: &str, _seconds: f64) {
        self.finished.push(stage);
    }
    fn warning(&mut self, w: &Warning) {
        self.warnings.push(w.clone());
    }
    fn cancelled(&mut self) -> bool {
        self.cancel_after
            .is_some_and(|s| self.finished.last() == Some(&s))
    }
}

#[test]
fn the_barge_runs_to_its_checked_decks_in_memory() {
    let job = job(SMALL);
    let mut pipeline = Pipeline::new(MemorySink::default()).with_cache(NoCache);
    let mut rec = Recorder::default();
    let out = pipeline.run(&job, Stage::Check, &mut rec).unwrap();
    // every stage up to the check, in order, numbered 1..=9 of 9
    let order: Vec<Stage> = rec.started.iter().map(|s| s.0).collect();
    assert_eq!(order, Stage::ALL[..9].to_vec());
    assert!(
        rec.started
            .iter()
            .enumerate()
            .all(|(i, s)| s.1 == i + 1 && s.2 == 9)
    );
    assert_eq!(rec.finished, order);
    assert!(rec.progress_calls > 0, "no progress reported");
    // the events stage (a whole case for every sample its search looks at, then the cases
    // and the plots' instants) says how far it is, and ends with both of its bars full
    let events_progress: Vec<(u64, u64)> = rec
        .progress
        .iter()
        .filter(|p| p.0 == Stage::Events)
        .map(|p| (p.1, p.2))
        .collect();
    assert!(
        events_progress.iter().all(|&(d, t)| d <= t && t > 0),
        "{events_progress:?}"
    );
    assert!(
        events_progress.iter().filter(|&&(d, t)| d == t).count() >= 2,
        "{events_progress:?}"
    );

    assert!(out.passed());
    let check = out.check.as_ref().unwrap();
    assert!(check.pass);
    let events = out.events.as_ref().unwrap();
    let decks = out.decks.as_ref().unwrap();
    assert!(!events.cases.is_empty());
    assert_eq!(decks.cases.len(), events.cases.len());
    // both decks (bdf and inp by default) read back hold the cases written, and every
    // case balances to 1e-6
    assert_eq!(decks.files.len(), 2);
    assert_eq!(check.cases.len(), 2 * events.cases.len());
    assert_eq!(check.reports.len(), 2);
    for c in &check.cases {
        assert!(c.imbalance <= 1e-6 && c.max_reaction_ratio <= 1e-6, "{c:?}");
        assert!(c.time.is_some());
    }
    // the summary is the typed one, complete
    let s = &out.summary;
    assert_eq!(s.status, Status::Complete);
    assert_eq!(s.command, "loads");
    assert!(s.plots.is_none() && out.plots.is_none());
    assert_eq!(
        s.hydro.as_ref().unwrap().frequencies,
        out.hydro.as_ref().unwrap().results.omega.len()
    );
    // the files went to the sink, the summary last as the outcome's
    let files = &pipeline.sink().files;
    for f in [
        "summary.json",
        "hull.vtu",
        "hydro-mesh.gdf",
        "hydro.json",
        "transfer.bin",
        "transfer-projection.vtu",
        "timeseries.csv",
        "sections.csv",
        "loads.bdf",
        "check.json",
    ] {
        assert!(files.contains_key(f), "{f} missing: {:?}", files.keys());
    }
    assert_eq!(files["summary.json"], s.to_bytes());
    assert_eq!(files["loads.bdf"], decks.files[0].bytes);
    // the barge floats level: its balance has no heel
    assert!(out.balance.as_ref().unwrap().heel_deg.abs() < 1e-6);
}

#[test]
fn a_run_stops_after_the_stage_asked_for() {
    let job = job(SMALL);
    let mut pipeline = Pipeline::new(NullSink).with_cache(NoCache);
    let out = pipeline.run(&job, Stage::Mesh, &mut Silent).unwrap();
    assert!(out.ship.is_some() && out.balance.is_some() && out.mesh.is_some());
    assert!(out.hydro.is_none() && out.timedomain.is_none() && out.check.is_none());
    assert_eq!(out.summary.command, "until:mesh");
    assert_eq!(out.summary.status, Status::Complete);
    assert!(out.summary.mesh.is_some() && out.summary.hydro.is_none());
}

#[test]
fn a_cancelled_run_names_its_stage_and_leaves_a_summary() {
    let job = job(SMALL);
    let mut pipeline = Pipeline::new(MemorySink::default()).with_cache(NoCache);
    let mut rec = Recorder {
        cancel_after: Some(Stage::Balance),
        ..Recorder::default()
    };
    let e = pipeline.run(&job, Stage::Check, &mut rec).unwrap_err();
    assert_eq!(e.stage, Stage::Mesh);
    assert!(matches!(e.kind, ErrorKind::Cancelled), "{e}");
    let summary: serde_json::Value =
        serde_json::from_slice(&pipeline.sink().files["summary.json"]).unwrap();
    assert_eq!(summary["status"]["failed_stage"], "mesh");
    assert!(summary["balance"].is_object() && summary.get("mesh").is_none());
}

/// Sets its stop flag at the first progress of one stage: the kernels see it from
/// within that stage.
struct StopWithin {
    stage: Stage,
    flag: seaload::cancel::CancelFlag,
    progress_after: usize,
    finished: Vec<Stage>,
}

impl Reporter for StopWithin {
    fn progress(&mut self, stage: Stage, _p: &seaload::pipeline::Progress) {
        if self.flag.is_cancelled() {
            self.progress_after += 1;
        }
        if stage == self.stage {
            self.flag.cancel();
        }
    }
    fn stage_finished(&mut self, stage: Stage, _line: &str, _seconds: f64) {
        self.finished.push(stage);
    }
    fn cancel_flag(&self) -> seaload::cancel::CancelFlag {
        self.flag.clone()
    }
}

#[test]
fn a_stop_flag_stops_the_bem_the_transfer_and_the_time_domain_within_their_stage() {
    let job = job(SMALL);
    for (stage, file) in [
        (Stage::Hydro, "hydro.json"),
        (Stage::Transfer, "transfer.bin"),
        (Stage::TimeDomain, "timeseries.csv"),
    ] {
        let mut pipeline = Pipeline::new(MemorySink::default()).with_cache(NoCache);
        let mut rec = StopWithin {
            stage,
            flag: seaload::cancel::CancelFlag::new(),
            progress_after: 0,
            finished: Vec::new(),
        };
        let e = pipeline.run(&job, Stage::Check, &mut rec).unwrap_err();
        assert_eq!(e.stage, stage, "{e}");
        assert!(matches!(e.kind, ErrorKind::Cancelled), "{stage}: {e}");
        // the stage stopped at its first look at the flag after its first progress: it
        // did not finish, wrote nothing, and reported at most one step more
        assert!(!rec.finished.contains(&stage), "{stage}");
        assert!(
            rec.progress_after <= 1,
            "{stage}: {} steps",
            rec.progress_after
        );
        let files = &pipeline.sink().files;
        assert!(!files.contains_key(file), "{stage}: {file} written");
        let summary: serde_json::Value = serde_json::from_slice(&files["summary.json"]).unwrap();
        assert_eq!(summary["status"]["failed_stage"], stage.name());
    }
}

#[test]
fn the_cache_reproduces_the_solve_and_a_corrupt_entry_is_solved_again() {
    let dir = temp_dir("cache");
    let cache_dir = dir.join("cache");
    let job = job(SMALL);
    let run = |cache: DirCache| {
        let mut p = Pipeline::new(MemorySink::default()).with_cache(cache);
        let mut rec = Recorder::default();
        let out = p.run(&job, Stage::Transfer, &mut rec).unwrap();
        (out, p.into_sink().files, rec.warnings)
    };
    let (first, files1, _) = run(DirCache::new(&cache_dir));
    assert!(!first.hydro.as_ref().unwrap().from_cache);
    let (second, files2, warnings2) = run(DirCache::new(&cache_dir));
    assert!(second.hydro.as_ref().unwrap().from_cache);
    assert!(warnings2.iter().all(|w| w.kind != "cache_corrupt"));
    // a hit writes the same files as the solve (the f32 transfer file from the f64
    // cache entry), apart from the summary (cache hit flags, timings)
    for (name, bytes) in &files1 {
        if name != "summary.json" {
            assert!(
                files2.get(name) == Some(bytes),
                "{name} differs on a cache hit"
            );
        }
    }
    let s1 = first.summary.transfer.as_ref().unwrap();
    let s2 = second.summary.transfer.as_ref().unwrap();
    assert_eq!(s1.core, s2.core);
    assert!(!s1.cache.hit && s2.cache.hit);

    // flip a byte of the database: the entry no longer matches its checksum
    let key = &first.hydro.as_ref().unwrap().cache_key;
    let path = cache_dir.join(key);
    let mut bytes = std::fs::read(&path).unwrap();
    let i = bytes.len() / 2;
    bytes[i] ^= 0x01;
    std::fs::write(&path, &bytes).unwrap();
    let cache = DirCache::new(&cache_dir);
    assert!(matches!(
        cache.load(key),
        seaload::pipeline::Lookup::Corrupt(_)
    ));
    let (third, files3, warnings3) = run(cache);
    assert!(!third.hydro.as_ref().unwrap().from_cache);
    assert!(
        warnings3
            .iter()
            .any(|w| w.kind == "cache_corrupt" && w.stage == Stage::Hydro),
        "{warnings3:?}"
    );
    // the same database again (to round-off: the threads' shares of a solve's sums vary)
    close_json(&files1["hydro.json"], &files3["hydro.json"], 1e-9);
    // and the new solve repaired the entry
    assert!(matches!(
        DirCache::new(&cache_dir).load(key),
        seaload::pipeline::Lookup::Hit(_)
    ));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn configuration_problems_are_all_reported_with_their_positions() {
    let text = "[sea]\nkind = \"jonswap\"\nhs = -1.0\n\n[hydro]\npanels = 0\n";
    let e = try_job(text, "bad.toml").unwrap_err();
    let keys: Vec<&str> = e.problems.iter().map(|p| p.key.as_str()).collect();
    assert_eq!(keys, ["sea.hs", "hydro.panels"], "{e}");
    assert_eq!(e.problems[0].position, Some((3, 6)));
    assert_eq!(e.problems[1].position, Some((6, 10)));
    // a closed choice is an enum: a wrong word is refused at parse time, at its value
    let e = RunConfig::parse("[sea]\nkind = \"jonswapp\"\n", "bad.toml").unwrap_err();
    assert_eq!(e.problems[0].key, "sea.kind");
    assert_eq!(e.problems[0].position, Some((2, 8)));
    // a sea heading the database does not hold is refused at the sea's key (it was
    // taken at the nearest database heading before)
    let text = "[sea]\nheading_deg = 0.0\n";
    let e = try_job(text, "bad.toml").unwrap_err();
    assert_eq!(e.problems[0].key, "sea.heading_deg", "{e}");
    assert_eq!(e.problems[0].position, Some((2, 15)));
    assert!(e.to_string().contains("[180.0]"), "{e}");
    // a deck that is not there is refused before anything runs, at model.path
    let text = "[model]\npath = \"/no/such/ship.bdf\"\n";
    let e = try_job(text, "bad.toml").unwrap_err();
    assert_eq!(e.problems[0].key, "model.path");
    assert_eq!(e.problems[0].position, Some((2, 8)));
    assert!(e.to_string().contains("no such file"), "{e}");
}

#[test]
fn a_singular_rigid_body_system_is_refused_naming_its_dofs() {
    use nalgebra::Matrix6;
    use seaload::timedomain::{TimeDomainError, check_mass_matrix};
    let mut m = Matrix6::from_diagonal(&nalgebra::Vector6::new(1e6, 1e6, 1e6, 1e8, 1e9, 1e9));
    assert!(check_mass_matrix(&m).is_ok());
    // no pitch inertia and no added inertia in pitch: singular along pitch
    m[(4, 4)] = 0.0;
    match check_mass_matrix(&m) {
        Err(TimeDomainError::MassMatrix { what, dofs, .. }) => {
            assert_eq!(what, "singular");
            assert_eq!(dofs, "pitch");
        }
        other => panic!("{other:?}"),
    }
    // a negative heave mass: indefinite along heave
    m[(4, 4)] = 1e9;
    m[(2, 2)] = -1e3;
    match check_mass_matrix(&m) {
        Err(TimeDomainError::MassMatrix { what, dofs, .. }) => {
            assert_eq!(what, "indefinite");
            assert_eq!(dofs, "heave");
        }
        other => panic!("{other:?}"),
    }
}

/// Two JSON files with the same structure and strings and numbers within `rel` of the
/// file's largest magnitude.
fn close_json(a: &[u8], b: &[u8], rel: f64) {
    use serde_json::Value;
    fn largest(v: &Value) -> f64 {
        match v {
            Value::Number(n) => n.as_f64().unwrap_or(0.0).abs(),
            Value::Array(a) => a.iter().map(largest).fold(0.0, f64::max),
            Value::Object(o) => o.values().map(largest).fold(0.0, f64::max),
            _ => 0.0,
        }
    }
    fn walk(x: &Value, y: &Value, tol: f64, path: &str) {
        match (x, y) {
            (Value::Number(p), Value::Number(q)) => {
                let (p, q) = (p.as_f64().unwrap(), q.as_f64().unwrap());
                assert!((p - q).abs() <= tol, "{path}: {p} against {q}");
            }
            (Value::Array(p), Value::Array(q)) => {
                assert_eq!(p.len(), q.len(), "{path}");
                for (i, (p, q)) in p.iter().zip(q).enumerate() {
                    walk(p, q, tol, &format!("{path}[{i}]"));
                }
            }
            (Value::Object(p), Value::Object(q)) => {
                assert_eq!(
                    p.keys().collect::<Vec<_>>(),
                    q.keys().collect::<Vec<_>>(),
                    "{path}"
                );
                for (k, v) in p {
                    walk(v, &q[k], tol, &format!("{path}.{k}"));
                }
            }
            _ => assert_eq!(x, y, "{path}"),
        }
    }
    let (x, y): (Value, Value) = (
        serde_json::from_slice(a).unwrap(),
        serde_json::from_slice(b).unwrap(),
    );
    walk(&x, &y, rel * largest(&x), "");
}

#[test]
fn a_hydro_mesh_too_far_off_the_hull_stops_the_run_unless_accepted() {
    // the Wigley hull in 300 panels: its volume is more than 1 % off the FEM hull's
    let coarse = "[model]\nfixture = \"wigley\"\n\n[hydro]\npanels = 300\nlid = false\n";
    let e = Pipeline::new(NullSink)
        .with_cache(NoCache)
        .run(&job(coarse), Stage::Mesh, &mut Silent)
        .unwrap_err();
    assert_eq!(e.stage, Stage::Mesh, "{e}");
    match &e.kind {
        ErrorKind::Mesh(seaload::hydromesh::MeshError::VolumeOff { error_rel, .. }) => {
            assert!(error_rel.abs() > 0.01, "{e}")
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("hydro.max_volume_error"), "{e}");
    // accepted: the run goes on and the warning says how far off
    let accepted = format!("{coarse}max_volume_error = 0.5\n");
    let out = Pipeline::new(NullSink)
        .with_cache(NoCache)
        .run(&job(&accepted), Stage::Mesh, &mut Silent)
        .unwrap();
    assert!(
        out.warnings
            .iter()
            .any(|w| w.stage == Stage::Mesh && w.kind == "volume_error"),
        "{:?}",
        out.warnings
    );
}

/// The stations and the moment height of the sectional loads are the user's
/// (`events.sections`, `events.sections_x_m`, `events.moment_z_m`; issue 24 item 18):
/// the stations come sorted, and the moments about z = 0 are those about the CG's height
/// moved by `M_y(z) = M_y(z_G) − (z − z_G) F_x` (checked against the cut about the CG).
#[test]
fn the_sections_are_at_the_users_stations_and_height() {
    let text = format!(
        "{SMALL}\n[events]\nsections = [0.5, 0.25]\nsections_x_m = [10.0]\nmoment_z_m = 0.0\n"
    );
    let job = job(&text);
    let mut pipeline = Pipeline::new(NullSink).with_cache(NoCache);
    let out = pipeline.run(&job, Stage::Events, &mut Silent).unwrap();
    let ship = out.ship.as_ref().unwrap();
    let cg = ship.mass.cg_model;
    let events = out.events.as_ref().unwrap();
    assert!(!events.cases.is_empty());
    for e in &events.cases {
        let x: Vec<f64> = e.sections.iter().map(|s| s.x_m).collect();
        // the barge's shell spans x = 0 … 60 m
        assert_eq!(x, vec![10.0, 15.0, 30.0], "{x:?}");
        let about_cg = seaload::loads::sections::sectional_loads(
            &ship.model,
            &ship.masses,
            &e.case,
            &x,
            [cg.y, cg.z],
        )
        .unwrap();
        for (s, c) in e.sections.iter().zip(&about_cg) {
            let moved = c.vertical_bending_nm - (0.0 - cg.z) * c.axial_n;
            let scale = c.vertical_bending_nm.abs().max(1.0);
            assert!(
                (s.vertical_bending_nm - moved).abs() <= 1e-9 * scale,
                "x {}: {} against {moved}",
                s.x_m,
                s.vertical_bending_nm
            );
            assert_eq!(s.shear_z_n, c.shear_z_n);
        }
    }
    // out of range: refused at the key
    let e = try_job(&format!("{SMALL}\n[events]\nsections = [1.5]\n"), "s.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("s.toml:") && e.contains("events.sections"),
        "{e}"
    );
}

/// `events.moment_reference = "neutral-axis"`: each cut's moments are about its own
/// neutral axis, the centroid of the plating and longitudinals the cut crosses
/// (`seaload::loads::neutral_axis`, validated on a box girder against the textbook
/// centroid), so that `M_y(z_NA) = M_y(z_G) − (z_NA − z_G) F_x`; a height given too is
/// refused at its key.
#[test]
fn the_sections_can_be_taken_about_the_neutral_axis() {
    let text =
        format!("{SMALL}\n[events]\nsections = [0.25, 0.5]\nmoment_reference = \"neutral-axis\"\n");
    let job = job(&text);
    let mut pipeline = Pipeline::new(NullSink).with_cache(NoCache);
    let out = pipeline.run(&job, Stage::Events, &mut Silent).unwrap();
    let ship = out.ship.as_ref().unwrap();
    let cg = ship.mass.cg_model;
    let events = out.events.as_ref().unwrap();
    let x = [15.0, 30.0];
    let props = seaload::loads::neutral_axis::section_properties(&ship.model, &x).unwrap();
    for p in &props {
        // the barge's deck and bottom plating and its sides: a neutral axis between
        // keel (z = 0) and deck (6 m), on the centre line
        eprintln!(
            "x = {} m: neutral axis z = {:.4} m, area {:.4} m²",
            p.x_m, p.z_m, p.area_m2
        );
        assert!(p.z_m > 0.5 && p.z_m < 5.5 && p.y_m.abs() < 1e-9, "{p:?}");
    }
    for e in &events.cases {
        let about_cg = seaload::loads::sections::sectional_loads(
            &ship.model,
            &ship.masses,
            &e.case,
            &x,
            [cg.y, cg.z],
        )
        .unwrap();
        for ((s, c), p) in e.sections.iter().zip(&about_cg).zip(&props) {
            assert_eq!((s.y_ref_m, s.z_ref_m), (p.y_m, p.z_m));
            let moved = c.vertical_bending_nm - (p.z_m - cg.z) * c.axial_n;
            let scale = c.vertical_bending_nm.abs().max(1.0);
            assert!((s.vertical_bending_nm - moved).abs() <= 1e-9 * scale);
        }
    }
    let e = try_job(
        &format!("{SMALL}\n[events]\nmoment_reference = \"neutral-axis\"\nmoment_z_m = 2.0\n"),
        "n.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("n.toml:") && e.contains("events.moment_z_m"),
        "{e}"
    );
}

/// The largest difference of two databases' added mass, damping and excitation, relative
/// to the largest value of each.
fn database_difference(
    a: &seaload::bem::results::HydroResults,
    b: &seaload::bem::results::HydroResults,
) -> f64 {
    let rel = |x: Vec<f64>, y: Vec<f64>| {
        assert_eq!(x.len(), y.len());
        let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
        x.iter()
            .zip(&y)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs() / scale))
    };
    let flat = |m: &[[[f64; 6]; 6]]| m.iter().flatten().flatten().copied().collect::<Vec<_>>();
    let cflat = |c: &seaload::bem::results::ComplexArray| {
        c.re.iter()
            .chain(&c.im)
            .flatten()
            .flatten()
            .copied()
            .collect::<Vec<_>>()
    };
    rel(flat(&a.added_mass), flat(&b.added_mass))
        .max(rel(flat(&a.damping), flat(&b.damping)))
        .max(rel(cflat(&a.excitation), cflat(&b.excitation)))
}

#[test]
fn a_users_mesh_is_checked_against_the_hull_and_used_in_place_of_the_mesher() {
    let dir = temp_dir("user-mesh");
    // the mesher's own mesh, as a user would bring it: GDF (no lid) and STL (with lid)
    let own = |lid: bool| {
        let text = format!("{SMALL}\n[output]\nplots = false\n")
            .replace("panels = 300", &format!("panels = 300\nlid = {lid}"));
        let mut p = Pipeline::new(MemorySink::default()).with_cache(NoCache);
        let out = p.run(&job(&text), Stage::Transfer, &mut Silent).unwrap();
        (text, out, p.into_sink())
    };
    let (plain_text, plain, plain_files) = own(false);
    let gdf = dir.join("mine.gdf");
    std::fs::write(&gdf, &plain_files.files["hydro-mesh.gdf"]).unwrap();
    let (lid_text, with_lid, _) = own(true);
    let stl = dir.join("mine.stl");
    let mut bytes = Vec::new();
    seaload::hydromesh::write_mesh(
        &with_lid.mesh.as_ref().unwrap().mesh,
        seaload::hydromesh::MeshFormat::Stl,
        "barge",
        9.81,
        &mut bytes,
    )
    .unwrap();
    std::fs::write(&stl, bytes).unwrap();

    for (text, file, reference, tolerance) in [
        // the same half mesh: the same solve
        (&plain_text, &gdf, &plain, 1e-12),
        // the whole body with its lid, each quadrilateral as the two triangles STL holds
        // and solved without the symmetry: the same surface on other panels (measured:
        // 6.8e-3 of the largest coefficient)
        (&lid_text, &stl, &with_lid, 1e-2),
    ] {
        let text = text.replace(
            "panels = 300",
            &format!("panels = 300\nmesh = {:?}", file.display().to_string()),
        );
        let mut p = Pipeline::new(MemorySink::default()).with_cache(NoCache);
        let out = p
            .run(&job(&text), Stage::Transfer, &mut Silent)
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let mesh = out.mesh.as_ref().unwrap();
        let reference_mesh = reference.mesh.as_ref().unwrap();
        assert_eq!(
            mesh.quality.lid_panels > 0,
            reference_mesh.quality.lid_panels > 0
        );
        assert!(
            (mesh.quality.volume - reference_mesh.quality.volume).abs()
                < 1e-9 * reference_mesh.quality.volume
        );
        let d = database_difference(
            &out.hydro.as_ref().unwrap().results,
            &reference.hydro.as_ref().unwrap().results,
        );
        assert!(
            d < tolerance,
            "{}: database differs by {d:.2e}",
            file.display()
        );
        // the transfer runs on it unchanged
        let t = out.transfer.as_ref().unwrap();
        let r = reference.transfer.as_ref().unwrap();
        assert_eq!(t.nodes.len(), r.nodes.len());
        let summary = out.summary.to_value();
        assert_eq!(
            summary["mesh"]["panels"].as_u64().unwrap() as usize,
            mesh.quality.panels
        );
    }

    // a mesh sunk 0.6 m (a draft that is not the ship's): refused at the mesh stage,
    // naming panels and where they are
    let text = std::fs::read_to_string(&gdf).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    for l in lines.iter_mut().skip(4) {
        let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
        *l = format!("{:e} {:e} {:e}", v[0], v[1], v[2] - 0.6);
    }
    let sunk = dir.join("sunk.gdf");
    std::fs::write(&sunk, lines.join("\n")).unwrap();
    let config = plain_text.replace(
        "panels = 300",
        &format!("panels = 300\nmesh = {:?}", sunk.display().to_string()),
    );
    let e = Pipeline::new(NullSink)
        .with_cache(NoCache)
        .run(&job(&config), Stage::Hydro, &mut Silent)
        .unwrap_err();
    assert_eq!(e.stage, Stage::Mesh, "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("off the FEM hull") && msg.contains("panel 1 at ("),
        "{msg}"
    );
    assert!(msg.contains("sunk.gdf"), "{msg}");
    // an unknown extension is a configuration problem at its key
    let bad = plain_text.replace("panels = 300", "panels = 300\nmesh = \"hull.obj\"");
    let e = try_job(&bad, "small.toml").unwrap_err();
    assert_eq!(e.problems[0].key, "hydro.mesh", "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
