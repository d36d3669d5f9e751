//! `seaload run [CONFIG.toml] [-o DIR]`: the whole pipeline (DESIGN.md §4, formats/run.md).
//!
//! read → hull → balance → hydro mesh → BEM database (cached by content hash) → time
//! domain → plots, each stage a call into the library. After every stage its figures
//! go into `summary.json` (rewritten atomically), so a run that stops at a stage leaves a
//! valid summary of the stages before it and names the failing stage.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use nalgebra::{Matrix6, Point3};
use serde_json::{Value, json};

use super::config::RunConfig;
use super::hull::parse_selection;
use super::hydro::{bem_mesh, rotate6, to_array};
use super::{Cli, CliError, DeckArgs, Exit, write_atomically};
use seaload::bem::database;
use seaload::bem::results::{HydroResults, Hydrostatics as BemHydrostatics};
use seaload::bem::solve::{BodyDynamics, SolveOptions, solve};
use seaload::bem::wamit;
use seaload::hull::{Hull, HullOptions, extract_hull};
use seaload::hydromesh::{MeshFormat, MeshOptions, PanelSize, Symmetry, build_mesh, write_mesh};
use seaload::hydrostatics::{BalanceOptions, BalanceResult, Surface, TriSurface, balance};
use seaload::model::Model;
use seaload::model::mass::{MassModel, MassProperties, mass_model};
use seaload::report::plot::{LinePlot, Series};
use seaload::timedomain::{
    Constraint, FroudeKrylov, IntegrationSurface, LinearHydro, RadiationMethod, Ship,
    SimulationParams, TimeSeries, simulate,
};
use seaload::waves::{DiscretisationParams, Ramp, Spectrum, Water, WaveField, irregular, regular};

/// Arguments of `run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The configuration (TOML, formats/run.md). Without it: the built-in frigate in
    /// Hs = 10 m head seas.
    #[arg(value_name = "CONFIG")]
    config: Option<PathBuf>,
    /// Output folder (default: the configuration's `output.dir`, `seaload-out`).
    #[arg(short, long, value_name = "DIR")]
    output: Option<PathBuf>,
    /// Write into an output folder that already has files in it.
    #[arg(long)]
    force: bool,
    /// Print JSON on stdout: the summary (`run`, `simulate`) or, for `loads`, per load
    /// case its event time and imbalance.
    #[arg(long)]
    json: bool,
}

/// Which stages a command runs: `run` all of them, `simulate` up to the time domain,
/// `loads` up to the checked load decks (no plots).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scope {
    /// `seaload run`.
    Run,
    /// `seaload simulate`.
    Simulate,
    /// `seaload loads`.
    Loads,
}

impl Scope {
    fn stages(self, plots: bool) -> usize {
        match self {
            Scope::Run => 9 + usize::from(plots),
            Scope::Simulate => 6,
            Scope::Loads => 9,
        }
    }
}

/// Stage bookkeeping: progress lines, timings and the summary file.
struct Stages {
    dir: PathBuf,
    quiet: bool,
    bars: bool,
    total: usize,
    done: usize,
    summary: serde_json::Map<String, Value>,
    timings: serde_json::Map<String, Value>,
    started: Instant,
    current: Option<(String, Instant)>,
}

impl Stages {
    fn begin(&mut self, name: &str, what: &str) -> Result<(), CliError> {
        self.current = Some((name.to_string(), Instant::now()));
        if !self.quiet {
            let mut e = std::io::stderr().lock();
            writeln!(e, "[{}/{}] {name}: {what}", self.done + 1, self.total)?;
        }
        Ok(())
    }

    /// Records the finished stage's figures and rewrites summary.json.
    fn end(&mut self, figures: Value, line: &str) -> Result<(), CliError> {
        let (name, t0) = self
            .current
            .take()
            .unwrap_or_else(|| ("?".into(), Instant::now()));
        let s = t0.elapsed().as_secs_f64();
        self.summary.insert(name.clone(), figures);
        self.timings.insert(name.clone(), json!(round3(s)));
        self.done += 1;
        self.write_summary(None)?;
        if !self.quiet {
            let mut e = std::io::stderr().lock();
            writeln!(e, "      {line} ({s:.1} s)")?;
        }
        Ok(())
    }

    fn write_summary(&self, failed: Option<(&str, &str)>) -> Result<(), CliError> {
        let value = self.summary_value(failed);
        let path = self.dir.join("summary.json");
        write_atomically(&path, |w| {
            serde_json::to_writer_pretty(&mut *w, &value)?;
            writeln!(w)
        })
    }

    /// The summary as it stands: the stages' figures, timings and status.
    fn summary_value(&self, failed: Option<(&str, &str)>) -> Value {
        let mut s = self.summary.clone();
        s.insert(
            "timings_s".into(),
            json!({
                "stages": Value::Object(self.timings.clone()),
                "total": round3(self.started.elapsed().as_secs_f64()),
            }),
        );
        s.insert(
            "status".into(),
            match failed {
                None if self.done == self.total => json!("complete"),
                None => json!("running"),
                Some((stage, message)) => json!({"failed_stage": stage, "message": message}),
            },
        );
        Value::Object(s)
    }

    /// Wraps a stage's error: the message names the stage and the summary says so.
    fn fail(&mut self, e: CliError) -> CliError {
        let stage = self
            .current
            .as_ref()
            .map(|c| c.0.clone())
            .unwrap_or_default();
        let message = e.to_string();
        let _ = self.write_summary(Some((&stage, &message)));
        let text = message.strip_prefix("error: ").unwrap_or(&message);
        CliError::new(format!("error: stage {stage}: {text}"), e.exit())
    }
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// FNV-1a, 64 bit: the content hash of the BEM cache (not a security hash).
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= x as u64;
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn f64(&mut self, x: f64) {
        self.bytes(&x.to_bits().to_le_bytes());
    }
}

/// The folder of cached BEM databases: `hydro.cache` of the configuration (empty: no
/// cache), else `$SEALOAD_CACHE`, `$XDG_CACHE_HOME/seaload`, `~/.cache/seaload`.
fn cache_dir(config: &RunConfig) -> Option<PathBuf> {
    if let Some(p) = &config.hydro.cache {
        return (!p.as_os_str().is_empty()).then(|| p.clone());
    }
    let var = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty());
    if let Some(p) = var("SEALOAD_CACHE") {
        return Some(PathBuf::from(p));
    }
    if let Some(p) = var("XDG_CACHE_HOME") {
        return Some(PathBuf::from(p).join("seaload"));
    }
    var("HOME").map(|h| PathBuf::from(h).join(".cache").join("seaload"))
}

fn check_output_dir(dir: &Path, force: bool, plots: bool) -> Result<(), CliError> {
    if dir.exists() {
        if !dir.is_dir() {
            return Err(CliError::input(format!(
                "error: {}: exists and is not a folder",
                dir.display()
            )));
        }
        let has_files = std::fs::read_dir(dir)
            .map_err(|e| CliError::input(format!("error: {}: {e}", dir.display())))?
            .next()
            .is_some();
        if has_files && !force {
            return Err(CliError::input(format!(
                "error: {}: the output folder has files in it; give --force to write into it, \
                 or -o another folder",
                dir.display()
            )));
        }
    }
    std::fs::create_dir_all(if plots {
        dir.join("plots")
    } else {
        dir.to_path_buf()
    })
    .map_err(|e| CliError::input(format!("error: {}: {e}", dir.display())))?;
    Ok(())
}

/// The ship of the run: read from the deck, or the built-in fixture.
fn read_model(config: &RunConfig) -> Result<(Model, String), CliError> {
    match &config.model.path {
        Some(p) => {
            let deck = DeckArgs {
                model: p.clone(),
                units: config.model.units.clone(),
                partial: false,
            };
            Ok((deck.read()?, p.display().to_string()))
        }
        None => {
            let f = match config.model.fixture.as_str() {
                "wigley" => seaload::fixture::wigley(&Default::default()),
                "barge" => seaload::fixture::barge(&Default::default()),
                _ => seaload::fixture::frigate(&Default::default()),
            }
            .map_err(|e| CliError::input(format!("error: built-in fixture: {e}")))?;
            Ok((f.model, format!("built-in {}", f.name)))
        }
    }
}

/// Everything the later stages need from the ones before.
struct Floated {
    model: Model,
    name: String,
    hull: Hull,
    masses: MassModel,
    mass: MassProperties,
    tri: TriSurface,
    balanced: BalanceResult,
}

fn mat6(a: &[[f64; 6]; 6]) -> Matrix6<f64> {
    Matrix6::from_fn(|i, j| a[i][j])
}

/// Runs `run`.
pub fn run(args: &RunArgs, cli: &Cli) -> Result<Exit, CliError> {
    execute(args, cli, Scope::Run)
}

/// Runs the stages of `scope`.
pub fn execute(args: &RunArgs, cli: &Cli, scope: Scope) -> Result<Exit, CliError> {
    let config = match &args.config {
        Some(p) => RunConfig::read(p)?,
        None => RunConfig::default(),
    };
    let dir = args
        .output
        .clone()
        .unwrap_or_else(|| config.output.dir.clone());
    if let Some(p) = &config.model.path
        && (p.starts_with(&dir) || same_dir(p, &dir))
    {
        return Err(CliError::input(format!(
            "error: the model {} lies in the output folder {}; choose another folder",
            p.display(),
            dir.display()
        )));
    }
    let plots = scope == Scope::Run && config.output.plots;
    check_output_dir(&dir, args.force, plots)?;
    let interactive = std::io::stderr().is_terminal();
    let mut st = Stages {
        dir: dir.clone(),
        quiet: cli.quiet,
        bars: !cli.quiet && !cli.no_progress && interactive,
        total: scope.stages(config.output.plots),
        done: 0,
        summary: serde_json::Map::new(),
        timings: serde_json::Map::new(),
        started: Instant::now(),
        current: None,
    };
    st.summary
        .insert("seaload_version".into(), json!(env!("CARGO_PKG_VERSION")));
    st.summary.insert(
        "config".into(),
        serde_json::to_value(&config).unwrap_or(Value::Null),
    );
    st.summary.insert(
        "command".into(),
        json!(match scope {
            Scope::Run => "run",
            Scope::Simulate => "simulate",
            Scope::Loads => "loads",
        }),
    );
    match pipeline(&config, &dir, &mut st, cli, scope) {
        Ok(check) => {
            if args.json {
                let value = match (&check, scope) {
                    (Some(c), Scope::Loads) => c.cases.clone(),
                    _ => st.summary_value(None),
                };
                let mut out = std::io::stdout().lock();
                serde_json::to_writer_pretty(&mut out, &value)
                    .map_err(|e| CliError::new(format!("error: stdout: {e}"), Exit::BadInput))?;
                writeln!(out)?;
            }
            if !cli.quiet {
                let mut e = std::io::stderr().lock();
                writeln!(
                    e,
                    "done in {:.1} s: {}",
                    st.started.elapsed().as_secs_f64(),
                    dir.join("summary.json").display()
                )?;
            }
            match check {
                Some(c) if !c.pass => {
                    let message = "a load case does not balance to 1e-6 (check.json)";
                    st.write_summary(Some(("check", message)))?;
                    Err(CliError::new(
                        format!("error: stage check: {message}"),
                        Exit::CheckFailed,
                    ))
                }
                _ => Ok(Exit::Ok),
            }
        }
        Err(e) => Err(st.fail(e)),
    }
}

fn same_dir(file: &Path, dir: &Path) -> bool {
    match (
        file.parent().and_then(|p| std::fs::canonicalize(p).ok()),
        std::fs::canonicalize(dir),
    ) {
        (Some(a), Ok(b)) => a.starts_with(b),
        _ => false,
    }
}

/// What the check stage found: per load case its time and imbalance, and whether all
/// passed.
struct CheckOutcome {
    cases: Value,
    pass: bool,
}

fn pipeline(
    config: &RunConfig,
    dir: &Path,
    st: &mut Stages,
    cli: &Cli,
    scope: Scope,
) -> Result<Option<CheckOutcome>, CliError> {
    let floated = stage_model(config, dir, st)?;
    let mesh = stage_mesh(config, &floated, dir, st)?;
    let hydro = stage_hydro(config, &floated, &mesh, dir, st, cli)?;
    let results = hydro.results.clone();
    let nodal = stage_transfer(config, &floated, hydro, dir, st, cli)?;
    let td = stage_time_domain(config, &floated, &mesh, &results, &nodal, dir, st)?;
    if scope == Scope::Simulate {
        return Ok(None);
    }
    let events = stage_events(config, &floated, &td, Some(&nodal), dir, st)?;
    let decks = stage_decks(config, &floated, &events.cases, dir, st)?;
    if scope == Scope::Run && config.output.plots {
        stage_plots(&results, &td.runs, &events, dir, st)?;
    }
    let times: std::collections::HashMap<seaload::model::Id, f64> = events
        .cases
        .iter()
        .map(|c| (c.case.id, c.event.time_s))
        .collect();
    stage_check(&floated, &decks, &times, dir, st).map(Some)
}

/// A load case at an event, with its sectional loads and how it compares with the
/// simulation.
struct EventCase {
    event: seaload::loads::events::Event,
    case: seaload::loads::LoadCase,
    diagnostics: seaload::loads::hydro_case::EventDiagnostics,
    sections: Vec<seaload::loads::sections::SectionLoads>,
}

/// Stations of the sectional loads: every 5 % of the hull's length.
const STATION_FRACTIONS: [f64; 19] = [
    0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85,
    0.9, 0.95,
];

fn stage_events(
    config: &RunConfig,
    f: &Floated,
    td: &TimeDomain,
    nodal: Option<&seaload::transfer::NodalCoefficients>,
    dir: &Path,
    st: &mut Stages,
) -> Result<Events, CliError> {
    use seaload::loads::events::{EventOptions, EventSpec, select_events};
    use seaload::loads::hydro_case::{EventContext, event_load_case};
    use seaload::loads::sections::{
        sectional_loads, sections_json, stations_at, write_sections_csv,
    };
    st.begin("events", "extreme instants and their balanced load cases")?;
    let bad = |e: seaload::loads::LoadsError| CliError::input(format!("error: events: {e}"));
    // the events are taken from the main run on the FEM shell (its Gauss points are the
    // ones the nodal loads are integrated on)
    let run = td
        .runs
        .iter()
        .find(|r| {
            r.label.starts_with("struct") && r.label.ends_with(&config.simulation.froude_krylov)
        })
        .or_else(|| td.runs.iter().find(|r| r.label.starts_with("struct")))
        .ok_or_else(|| {
            CliError::input("error: events: no run on the FEM shell (simulation.surface)")
        })?;
    let mut specs = Vec::new();
    for text in &config.events.select {
        specs.push(
            EventSpec::parse(text)
                .map_err(|e| CliError::input(format!("error: events.select: {e}")))?,
        );
    }
    specs.extend(config.events.times.iter().map(|t| EventSpec::Time(*t)));
    let duration = config.simulation.duration;
    // the memory of the simulation's convolution, so that the nodal radiation memory is its own
    let window = config.simulation.memory.min(duration);
    let ctx = EventContext {
        model: &f.model,
        mass: &f.masses,
        hull: &f.hull,
        pose: &f.balanced.position,
        field: &td.field,
        nodal,
        radiation_window_s: window,
    };
    let options = EventOptions {
        min_spacing_s: config.events.min_spacing,
        // past the ramp and a little more, unless the run is too short for that
        after_s: (config.sea.ramp + 10.0).min(0.5 * duration),
        stride: 4,
    };
    let events = select_events(&run.series, &specs, &options, Some(&ctx)).map_err(bad)?;
    if events.is_empty() {
        return Err(CliError::input(
            "error: events: no instant selected (events.select and events.times are empty, or \
             nothing lies after the ramp)",
        ));
    }
    let stations = stations_at(&f.hull, &STATION_FRACTIONS).map_err(bad)?;
    let cg = f.mass.cg_model;
    let mut out = Vec::new();
    for (k, e) in events.into_iter().enumerate() {
        let name = format!("{} at t = {:.2} s", e.label, e.time_s);
        let (case, diagnostics) =
            event_load_case(&ctx, &run.series, e.index, k as u32 + 1, &name).map_err(bad)?;
        let sections =
            sectional_loads(&f.model, &f.masses, &case, &stations, [cg.y, cg.z]).map_err(bad)?;
        out.push(EventCase {
            event: e,
            case,
            diagnostics,
            sections,
        });
    }
    // the summed nodal loads ("struct FEM") at about 100 instants of the run, for the
    // plots against the simulations' own forces
    let n = run.series.samples.len();
    let step = (n / 100).max(1);
    let mut fem = Vec::new();
    for i in (0..n).step_by(step) {
        let (_, d) = event_load_case(&ctx, &run.series, i, 1, "fem").map_err(bad)?;
        if let Some(c) = d.components.iter().find(|c| c.name == "hydrodynamic") {
            fem.push((d.time_s, c.nodal));
        }
    }
    let rows: Vec<(
        &seaload::loads::LoadCase,
        &[seaload::loads::sections::SectionLoads],
    )> = out
        .iter()
        .map(|e| (&e.case, e.sections.as_slice()))
        .collect();
    write_atomically(&dir.join("sections.csv"), |w| write_sections_csv(&rows, w))?;
    let sj = sections_json(&rows);
    write_atomically(&dir.join("sections.json"), |w| {
        serde_json::to_writer_pretty(&mut *w, &sj)?;
        writeln!(w)
    })?;
    let figures: Vec<Value> = out
        .iter()
        .map(|e| {
            let d = &e.diagnostics;
            json!({
                "case": e.case.id,
                "label": e.event.label,
                "time_s": e.event.time_s,
                "value": e.event.value,
                "wetted_points": d.wetted_points,
                "nodal_against_simulation": d.components.iter().map(|c| {
                    let (rf, rm) = c.relative();
                    json!({"component": c.name, "force_rel": rf, "moment_rel": rm,
                           "nodal": c.nodal, "simulation": c.simulation})
                }).collect::<Vec<_>>(),
                "hydrodynamic_agreement": d.hydrodynamic_agreement().map(|(f, m)| {
                    json!({"force_rel": f, "moment_rel_to_components": m})
                }),
                "acceleration": d.acceleration,
                "simulation_acceleration": d.simulation_acceleration,
                "midship_vbm_nm": e.sections[9].vertical_bending_nm,
            })
        })
        .collect();
    let line = format!(
        "{} events from the {} run ({}) -> sections.csv, sections.json",
        out.len(),
        run.label,
        out.iter()
            .map(|e| format!("{} t = {:.1} s", e.event.label, e.event.time_s))
            .collect::<Vec<_>>()
            .join(", ")
    );
    st.end(
        json!({"run": run.label, "with_nodal_coefficients": nodal.is_some(), "events": figures}),
        &line,
    )?;
    Ok(Events { cases: out, fem })
}

/// The events stage's results.
struct Events {
    cases: Vec<EventCase>,
    /// (t, hydrodynamic wrench summed over the nodes, body axes about the CG).
    fem: Vec<(f64, [f64; 6])>,
}

/// The load decks written.
struct Decks {
    support: seaload::loads::Support,
    files: Vec<PathBuf>,
}

fn stage_decks(
    config: &RunConfig,
    f: &Floated,
    events: &[EventCase],
    dir: &Path,
    st: &mut Stages,
) -> Result<Decks, CliError> {
    use seaload::loads::{
        BdfDeckOptions, BulkData, InpDeckOptions, InpModelData, choose_support, write_bdf_deck,
        write_inp_deck,
    };
    st.begin("loads", "load decks with a 3-2-1 support")?;
    let support =
        choose_support(&f.model).map_err(|e| CliError::input(format!("error: support: {e}")))?;
    let cases: Vec<seaload::loads::LoadCase> = if config.output.gravity == "nodal" {
        events
            .iter()
            .map(|e| seaload::loads::gravity_as_nodal_forces(&f.model, &f.masses, &e.case))
            .collect::<Result<_, _>>()
            .map_err(|e| CliError::input(format!("error: gravity as nodal forces: {e}")))?
    } else {
        events.iter().map(|e| e.case.clone()).collect()
    };
    let model_path = config
        .model
        .path
        .as_ref()
        .map(|p| std::fs::canonicalize(p).unwrap_or_else(|_| p.clone()));
    let format = model_path.as_deref().and_then(seaload::deck::format_of);
    let mut files = Vec::new();
    let io = |e: std::io::Error| CliError::input(format!("error: load deck: {e}"));
    for kind in &config.output.decks {
        if kind == "bdf" {
            let include = match (&model_path, format) {
                (Some(p), Some(seaload::model::DeckFormat::Bdf)) => Some(p.display().to_string()),
                _ => None,
            };
            let opts = BdfDeckOptions {
                bulk: match &include {
                    Some(p) => BulkData::Include(p),
                    None => BulkData::Copy,
                },
                inertia_relief: false,
                title: "seaload event load cases",
                moments_as_forces: true,
            };
            let path = dir.join("loads.bdf");
            let mut err = None;
            write_atomically(&path, |w| {
                write_bdf_deck(&f.model, &cases, Some(&support), &opts, w)
                    .map(|_| ())
                    .inspect_err(|e| err = Some(e.to_string()))
            })
            .map_err(|e| match err.take() {
                Some(m) => CliError::input(format!("error: loads.bdf: {m}")),
                None => e,
            })?;
            files.push(path);
        } else {
            let include = match (&model_path, format) {
                (Some(p), Some(seaload::model::DeckFormat::Inp)) => Some(p.display().to_string()),
                _ => None,
            };
            let opts = InpDeckOptions {
                model: match &include {
                    Some(p) => InpModelData::Include(p),
                    None => InpModelData::Whole(seaload::inp::InpOptions {
                        nsm_as_density: true,
                        calculix: true,
                    }),
                },
                moments_as_forces: true,
            };
            let path = dir.join("loads.inp");
            write_atomically(&path, |w| {
                write_inp_deck(&f.model, &cases, &support, &opts, w).map(|_| ())
            })
            .map_err(|e| CliError::input(format!("error: loads.inp: {e}")))?;
            files.push(path);
        }
    }
    let _ = io;
    let line = format!(
        "{} load cases, support {} -> {}",
        cases.len(),
        support.describe(),
        files
            .iter()
            .map(|p| p
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let fig = json!({
        "cases": cases.len(),
        "support": support.constraints.iter().map(|c| (c.node, c.dof)).collect::<Vec<_>>(),
        "support_condition_number": support.condition_number,
        "files": files.iter().map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned())).collect::<Vec<_>>(),
    });
    st.end(fig, &line)?;
    Ok(Decks { support, files })
}

/// Reads the written decks back and checks every case (as `seaload check`).
fn stage_check(
    f: &Floated,
    decks: &Decks,
    times: &std::collections::HashMap<seaload::model::Id, f64>,
    dir: &Path,
    st: &mut Stages,
) -> Result<CheckOutcome, CliError> {
    st.begin("check", "equilibrium of the written load cases")?;
    let tolerance = 1e-6;
    let mut reports = Vec::new();
    let mut lines = Vec::new();
    let mut pass = true;
    let mut per_case = Vec::new();
    for path in &decks.files {
        let opts = seaload::bdf::ReadOptions {
            units: f.model.units,
            symbols: std::env::vars().collect(),
            ..Default::default()
        };
        let read = seaload::loads::read_load_cases(path, &f.model, &opts)
            .map_err(|e| CliError::input(format!("error: {}: {e}", path.display())))?;
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let report = super::check::check_report(
            &f.model,
            &f.masses,
            &read.cases,
            (&decks.support, "automatic".into()),
            tolerance,
            (&f.name, &name),
            read.notes.clone(),
        )?;
        let worst = report
            .load_cases
            .iter()
            .map(|c| c.imbalance_ratio.max(c.max_reaction_ratio))
            .fold(0.0f64, f64::max);
        lines.push(format!(
            "{name}: {} cases, worst ratio {worst:.2e} ({})",
            report.load_cases.len(),
            if report.pass { "pass" } else { "FAIL" }
        ));
        pass &= report.pass;
        for c in &report.load_cases {
            per_case.push(json!({
                "deck": name,
                "id": c.id,
                "name": c.name,
                "time": times.get(&c.id),
                "imbalance": c.imbalance_ratio,
                "max_reaction_ratio": c.max_reaction_ratio,
            }));
        }
        reports.push(report);
    }
    let value = json!({"tolerance": tolerance, "decks": reports, "pass": pass});
    write_atomically(&dir.join("check.json"), |w| {
        serde_json::to_writer_pretty(&mut *w, &value)?;
        writeln!(w)
    })?;
    st.end(
        json!({"pass": pass, "file": "check.json"}),
        &lines.join("; "),
    )?;
    Ok(CheckOutcome {
        cases: json!({"load_cases": per_case, "pass": pass}),
        pass,
    })
}

fn stage_model(config: &RunConfig, dir: &Path, st: &mut Stages) -> Result<Floated, CliError> {
    st.begin("model", "read the deck, select the outer shell")?;
    let (model, name) = read_model(config)?;
    let selection = parse_selection(&config.model.hull)
        .map_err(|e| CliError::input(format!("error: model.hull: {e}")))?;
    let hull = extract_hull(
        &model,
        &HullOptions {
            selection,
            quad_order: config.model.gauss_order,
            ..HullOptions::default()
        },
    )
    .map_err(|e| CliError::input(format!("error: {name}: outer shell: {e}")))?;
    let masses = mass_model(&model).map_err(|e| CliError::input(format!("error: {name}: {e}")))?;
    let mass = masses.properties();
    let tri = Surface::from_hull(&hull)
        .and_then(|s| TriSurface::new(&s))
        .map_err(|e| CliError::input(format!("error: {name}: outer shell: {e}")))?;
    write_atomically(&dir.join("hull.vtu"), |w| {
        seaload::report::vtu::write_hull_vtu(&hull, w)
    })?;
    let area: f64 = hull.faces.iter().map(|f| f.area_m2()).sum();
    let gauss: usize = hull.faces.iter().map(|f| f.gauss.len()).sum();
    let fig = json!({
        "source": name,
        "nodes": model.nodes.len(),
        "elements": model.elements.len(),
        "mass_kg": mass.total,
        "cg_model_m": [mass.cg_model.x, mass.cg_model.y, mass.cg_model.z],
        "hull": {
            "elements": hull.faces.len(),
            "area_m2": area,
            "gauss_points": gauss,
            "closed": hull.closed,
            "warnings": hull.warnings.iter().map(|w| json!({"kind": w.kind.name(), "message": w.message})).collect::<Vec<_>>(),
        },
    });
    let line = format!(
        "{name}: {} nodes, {} elements, {:.1} t; outer shell {} elements, {:.0} m², {gauss} Gauss points -> hull.vtu",
        model.nodes.len(),
        model.elements.len(),
        mass.total / 1000.0,
        hull.faces.len(),
        area
    );
    st.end(fig, &line)?;
    st.begin("balance", "float the ship in still water")?;
    let balanced = balance(
        &tri,
        &mass,
        &BalanceOptions {
            rho_water_kg_m3: config.environment.rho,
            g_m_s2: config.environment.g,
            ..BalanceOptions::default()
        },
    )
    .map_err(|e| CliError::new(format!("error: {name}: {e}"), Exit::CheckFailed))?;
    let line = format!(
        "waterline at the CG {:.3} m, heel {:.3}°, trim {:.3}°, GM_T {:.2} m, GM_L {:.1} m, {} iterations",
        balanced.z_waterline_at_cg,
        balanced.heel_deg,
        balanced.trim_deg,
        balanced.gm_t,
        balanced.gm_l,
        balanced.iterations
    );
    let fig = serde_json::to_value(&balanced).unwrap_or(Value::Null);
    st.end(fig, &line)?;
    Ok(Floated {
        model,
        name,
        hull,
        masses,
        mass,
        tri,
        balanced,
    })
}

fn stage_mesh(
    config: &RunConfig,
    f: &Floated,
    dir: &Path,
    st: &mut Stages,
) -> Result<seaload::hydromesh::HydroMesh, CliError> {
    st.begin("mesh", "hydro mesh from transverse sections")?;
    let built = build_mesh(
        &f.tri,
        &f.balanced.position,
        &MeshOptions {
            size: PanelSize::Panels(config.hydro.panels),
            lid: config.hydro.lid,
            knuckle_angle_deg: 5.0,
            symmetry: Symmetry::Auto,
            above_waterline: config.simulation.surface == "hydro"
                || config.simulation.compare_surfaces,
            ..MeshOptions::default()
        },
    )
    .map_err(|e| CliError::input(format!("error: {}: {e}", f.name)))?;
    let q = &built.quality;
    write_atomically(&dir.join("hydro-mesh.gdf"), |w| {
        write_mesh(
            &built.mesh,
            MeshFormat::Gdf,
            &format!("seaload hydro mesh of {}", f.name),
            config.environment.g,
            w,
        )
    })?;
    let fig = json!({
        "panels": q.panels,
        "lid_panels": q.lid_panels,
        "dry_panels": q.dry_panels,
        "symmetric": built.mesh.symmetric_y,
        "volume_m3": q.volume,
        "volume_error_rel": q.volume_error_rel,
        "waterplane_area_error_rel": q.waterplane_area_error_rel,
        "max_panel_size_m": q.max_panel_size,
        "warnings": q.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
    });
    let line = format!(
        "{} panels{}{}, volume {:.1} m³ ({:+.2e} against the FEM hull) -> hydro-mesh.gdf",
        q.panels,
        if built.mesh.symmetric_y {
            " (half, symmetric)"
        } else {
            ""
        },
        if q.lid_panels > 0 {
            format!(", {} lid", q.lid_panels)
        } else {
            String::new()
        },
        q.volume,
        q.volume_error_rel
    );
    st.end(fig, &line)?;
    Ok(built.mesh)
}

/// The CG in the earth frame of the balanced position, on y = 0 exactly when the mesh is
/// a symmetric half and the CG is there to round-off.
fn cg_earth(f: &Floated, mesh: &seaload::hydromesh::HydroMesh) -> Point3<f64> {
    let mut c = f.balanced.position.to_earth(&f.mass.cg_model);
    if mesh.symmetric_y && c.y.abs() <= 1e-9 * c.coords.norm().max(1.0) {
        c.y = 0.0;
    }
    c
}

fn stage_hydro(
    config: &RunConfig,
    f: &Floated,
    mesh: &seaload::hydromesh::HydroMesh,
    dir: &Path,
    st: &mut Stages,
    cli: &Cli,
) -> Result<Hydro, CliError> {
    st.begin("hydro", "radiation and diffraction (BEM)")?;
    if config.depth_m().is_some() {
        return Err(CliError::input(
            "error: environment.depth: finite depth is not available in the solver yet; \
             use \"infinite\"",
        ));
    }
    let center = cg_earth(f, mesh);
    let bem = bem_mesh(mesh, &f.name, true, &center)?;
    let rotation = f.balanced.position.rotation();
    let mass_earth = rotate6(
        &f.masses.rigid_body_matrix(f.mass.cg_model),
        rotation.matrix(),
    );
    let h = &f.balanced.hydrostatics;
    let dynamics = BodyDynamics {
        mass_matrix: to_array(&mass_earth),
        stiffness: f.balanced.hydrostatic_stiffness,
        external_damping: [[0.0; 6]; 6],
        hydrostatics: Some(BemHydrostatics {
            volume: h.volume_m3,
            cob: h.cob_earth.coords.into(),
            waterplane_area: h.waterplane_area_m2,
            stiffness: f.balanced.hydrostatic_stiffness,
        }),
    };
    let options = SolveOptions {
        rho: config.environment.rho,
        g: config.environment.g,
        rotation_center: center,
        omegas: config.hydro.omega.values(),
        headings_deg: config.hydro.headings_deg.clone(),
        threads: cli.threads.unwrap_or(0),
        ..SolveOptions::default()
    };
    // the content hash: every input of the solve
    let mut hash = Fnv::new();
    hash.bytes(env!("CARGO_PKG_VERSION").as_bytes());
    for p in bem.hull.iter().chain(&bem.lid) {
        for v in p.vertices() {
            hash.f64(v.x);
            hash.f64(v.y);
            hash.f64(v.z);
        }
    }
    for n in [
        bem.hull.len(),
        bem.lid.len(),
        usize::from(matches!(
            bem.symmetry,
            seaload::bem::mesh::Symmetry::PortStarboard
        )),
    ] {
        hash.bytes(&(n as u64).to_le_bytes());
    }
    for x in [options.rho, options.g, center.x, center.y, center.z]
        .into_iter()
        .chain(options.omegas.iter().copied())
        .chain(options.headings_deg.iter().copied())
        .chain(dynamics.mass_matrix.iter().flatten().copied())
        .chain(dynamics.stiffness.iter().flatten().copied())
    {
        hash.f64(x);
    }
    let key = format!("hydro-{:016x}.json", hash.0);
    // the transfer's key: the solve's inputs and the hull's Gauss points
    for face in &f.hull.faces {
        hash.bytes(&face.element.to_le_bytes());
        for g in &face.gauss {
            hash.f64(g.position_model.x);
            hash.f64(g.position_model.y);
            hash.f64(g.position_model.z);
            hash.f64(g.weight_m2);
        }
    }
    let transfer_key = format!("transfer-{:016x}.bin", hash.0);
    let cache = cache_dir(config);
    let hydro_path = cache.as_ref().map(|d| d.join(&key));
    let transfer_path = cache.as_ref().map(|d| d.join(&transfer_key));
    let cached = hydro_path
        .as_ref()
        .filter(|p| p.is_file())
        .and_then(|p| database::read(p).ok());
    // the source strengths are not cached: a cached database without its transfer is
    // solved again
    let nodal_cached = transfer_path
        .as_ref()
        .filter(|p| p.is_file())
        .and_then(|p| std::fs::File::open(p).ok())
        .and_then(|file| seaload::transfer::storage::read(&mut std::io::BufReader::new(file)).ok());
    let (results, solution, warnings) = match (cached, nodal_cached) {
        (Some(r), Some(n)) => (r, Err(n), Vec::new()),
        _ => {
            let bar = if st.bars {
                super::hydro::progress_reporter(true)
            } else {
                None
            };
            let report = |done: usize, total: usize| {
                if let Some(b) = &bar {
                    b.set_length(total as u64);
                    b.set_position(done as u64);
                }
            };
            let sol = solve(&bem, &options, Some(&dynamics), &report)
                .map_err(|e| CliError::input(format!("error: {}: solve: {e}", f.name)))?;
            if let Some(b) = &bar {
                b.finish_and_clear();
            }
            if let Some(p) = &hydro_path {
                // a cache that cannot be written is not an error of the run
                if std::fs::create_dir_all(p.parent().unwrap_or(Path::new("."))).is_ok() {
                    let _ = write_atomically(p, |w| database::write(&sol.results, w));
                }
            }
            let w: Vec<String> = sol.warnings.iter().map(|w| w.to_string()).collect();
            (sol.results.clone(), Ok(sol), w)
        }
    };
    let from_cache = solution.is_err();
    write_atomically(&dir.join("hydro.json"), |w| database::write(&results, w))?;
    let prefix = dir.join("hydro");
    let [p1, p3, p4] = wamit::paths(&prefix);
    write_atomically(&p1, |w| wamit::write_1(&results, 1.0, w))?;
    write_atomically(&p3, |w| wamit::write_3(&results, 1.0, w))?;
    if results.rao.is_some() {
        write_atomically(&p4, |w| wamit::write_4(&results, 1.0, w))?;
    }
    let fig = json!({
        "panels": results.panels,
        "lid_panels": results.lid_panels,
        "symmetry": results.symmetry,
        "frequencies": results.omega.len(),
        "headings_deg": results.heading_deg,
        "rotation_center_earth_m": results.rotation_center,
        "cache": {"key": key, "hit": from_cache},
        "warnings": warnings,
    });
    let line = format!(
        "{} panels, {} frequencies × {} headings{} -> hydro.json, hydro.1/.3/.4",
        results.panels,
        results.omega.len(),
        results.heading_deg.len(),
        if from_cache { " (from the cache)" } else { "" }
    );
    st.end(fig, &line)?;
    Ok(Hydro {
        results,
        solution,
        bem,
        transfer_cache: transfer_path,
    })
}

/// The hydro stage's results: the database, and either the solution (with its source
/// strengths, for the transfer) or the cached nodal coefficients.
struct Hydro {
    results: HydroResults,
    solution: Result<seaload::bem::solve::Solution, seaload::transfer::NodalCoefficients>,
    bem: seaload::bem::mesh::BemMesh,
    transfer_cache: Option<PathBuf>,
}

fn stage_transfer(
    config: &RunConfig,
    f: &Floated,
    hydro: Hydro,
    dir: &Path,
    st: &mut Stages,
    cli: &Cli,
) -> Result<seaload::transfer::NodalCoefficients, CliError> {
    use seaload::transfer::storage::{self, Precision};
    use seaload::transfer::{TransferOptions, transfer};
    st.begin(
        "transfer",
        "pressures at the FEM Gauss points, nodal force coefficients",
    )?;
    let _ = config;
    // the figures of a transfer are cached beside its coefficients, so that a run from
    // the cache writes the same summary
    let figures_path = hydro
        .transfer_cache
        .as_ref()
        .map(|p| p.with_extension("json"));
    let cached_figures = figures_path
        .as_ref()
        .and_then(|p| std::fs::read_to_string(p).ok())
        .and_then(|t| serde_json::from_str::<Value>(&t).ok());
    let (nodal, fig, line, hit) = match (hydro.solution, cached_figures) {
        (Err(nodal), Some(fig)) => {
            let line = format!(
                "{} wetted nodes (from the cache) -> transfer.bin",
                nodal.nodes.len()
            );
            (nodal, fig, line, true)
        }
        (Err(nodal), None) => {
            let line = format!(
                "{} wetted nodes (from the cache) -> transfer.bin",
                nodal.nodes.len()
            );
            (nodal, json!({}), line, true)
        }
        (Ok(solution), _) => {
            let bar = st.bars.then(|| {
                let b = indicatif::ProgressBar::new(0);
                b.set_style(
                    indicatif::ProgressStyle::with_template(
                        "{msg} [{bar:30}] {pos}/{len} faces, {elapsed} (eta {eta})",
                    )
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                    .progress_chars("=> "),
                );
                b.set_message("transfer");
                b
            });
            let report = |done: usize, total: usize| {
                if let Some(b) = &bar {
                    b.set_length(total as u64);
                    b.set_position(done as u64);
                }
            };
            let t = transfer(
                &f.hull,
                &f.balanced.position,
                &hydro.bem,
                &solution,
                &TransferOptions {
                    threads: cli.threads.unwrap_or(0),
                    ..TransferOptions::default()
                },
                &report,
            )
            .map_err(|e| CliError::input(format!("error: {}: {e}", f.name)))?;
            if let Some(b) = &bar {
                b.finish_and_clear();
            }
            if let Some(p) = &hydro.transfer_cache
                && std::fs::create_dir_all(p.parent().unwrap_or(Path::new("."))).is_ok()
            {
                let _ = write_atomically(p, |w| {
                    storage::write(&t.nodal, Precision::F64, w).map_err(std::io::Error::other)
                });
            }
            write_atomically(&dir.join("transfer-projection.vtu"), |w| {
                seaload::transfer::write_projection_vtu(&t.points, w)
            })?;
            let rows: Vec<Value> = t
                .comparison()
                .iter()
                .map(|r| {
                    json!({"coefficient": r.name, "scale": r.scale, "max_diff": r.max_diff,
                           "rel": r.rel, "significant": r.significant})
                })
                .collect();
            let worst = t
                .comparison()
                .iter()
                .filter(|r| r.significant)
                .map(|r| r.rel)
                .fold(0.0f64, f64::max);
            let p = &t.projection;
            let fig = json!({
                "wetted_points": p.wetted,
                "gauss_points": p.gauss_points,
                "wetted_faces": t.wetted_faces,
                "projection": {"moved": p.moved, "max_m": p.max_m, "mean_moved_m": p.mean_moved_m},
                "struct_vs_hydro": rows,
                "worst_significant_rel": worst,
            });
            let line = format!(
                "{} wetted points on {} elements ({} moved out of the hydro mesh, at most {:.1} mm), {} nodes; struct vs hydro coefficients within {:.2} % -> transfer.bin, transfer-projection.vtu",
                p.wetted,
                t.wetted_faces,
                p.moved,
                1e3 * p.max_m,
                t.nodal.nodes.len(),
                100.0 * worst
            );
            if let Some(p) = &figures_path {
                let _ = write_atomically(p, |w| {
                    serde_json::to_writer(&mut *w, &fig)?;
                    writeln!(w)
                });
            }
            (t.nodal, fig, line, false)
        }
    };
    write_atomically(&dir.join("transfer.bin"), |w| {
        storage::write(&nodal, Precision::F32, w).map_err(std::io::Error::other)
    })?;
    let mut fig = fig;
    if let Value::Object(m) = &mut fig {
        m.insert("nodes".into(), json!(nodal.nodes.len()));
        m.insert("memory_bytes".into(), json!(nodal.memory_bytes()));
        m.insert(
            "file_bytes".into(),
            json!(storage::file_size(&nodal, Precision::F32)),
        );
        m.insert("cache".into(), json!({"hit": hit}));
    }
    st.end(fig, &line)?;
    Ok(nodal)
}

/// One time-domain run and what it was.
struct TdRun {
    /// `struct nonlinear`, `struct linear`, `hydro nonlinear`, ...
    label: String,
    /// The CSV it went to.
    file: String,
    series: TimeSeries,
}

/// The time-domain stage's results: the runs (the main one first) and the sea.
struct TimeDomain {
    runs: Vec<TdRun>,
    field: WaveField,
}

fn stage_time_domain(
    config: &RunConfig,
    f: &Floated,
    mesh: &seaload::hydromesh::HydroMesh,
    results: &HydroResults,
    nodal: &seaload::transfer::NodalCoefficients,
    dir: &Path,
    st: &mut Stages,
) -> Result<TimeDomain, CliError> {
    st.begin("timedomain", "seakeeping in the extreme sea")?;
    let sim = &config.simulation;
    let sea = &config.sea;
    let stiffness = mat6(&f.balanced.hydrostatic_stiffness);
    let hydro = LinearHydro::from_results(results, &stiffness)
        .map_err(|e| CliError::input(format!("error: hydro database: {e}")))?;
    let pose = &f.balanced.position;
    // a run on the FEM shell takes the linear forces its nodal loads sum to: the
    // coefficients integrated over the FEM mesh (the transfer's), so that the event load
    // cases reproduce the simulation's forces; a run on the hydro mesh takes the BEM's
    let struct_hydro = LinearHydro::from_rigid(&nodal.integrated(pose), &stiffness)
        .map_err(|e| CliError::input(format!("error: transfer coefficients: {e}")))?;
    let ship = Ship::from_mass(&f.mass, pose);
    let heading = sea.heading_deg.to_radians();
    let bad_sea = |e: seaload::waves::WaveError| CliError::input(format!("error: sea: {e}"));
    let train = if sea.kind == "regular" {
        regular(sea.hs, sea.tp, heading, 0.0).map_err(bad_sea)?
    } else {
        let spectrum = match sea.kind.as_str() {
            "pierson-moskowitz" => Spectrum::pierson_moskowitz(sea.hs, sea.tp),
            "ittc" => Spectrum::ittc_tz(sea.hs, sea.tz.unwrap_or(sea.tp / 1.408)),
            _ => Spectrum::jonswap(sea.hs, sea.tp, sea.gamma),
        }
        .map_err(bad_sea)?;
        let w_max = results.omega.last().copied().unwrap_or(2.0);
        let wp = spectrum.omega_peak();
        irregular(
            &spectrum,
            heading,
            &DiscretisationParams {
                count: sea.components,
                omega_min: Some((0.5 * wp).max(results.omega[0])),
                omega_max: Some((3.5 * wp).min(w_max)),
                seed: sea.seed,
                ..DiscretisationParams::default()
            },
        )
        .map_err(bad_sea)?
    };
    let water = Water {
        rho_kg_m3: config.environment.rho,
        g_m_s2: config.environment.g,
    };
    let mut field = WaveField::new(train.components.clone(), water);
    if sea.ramp > 0.0 {
        field = field.with_ramp(Ramp {
            duration_s: sea.ramp,
        });
    }
    let on_struct = IntegrationSurface::from_hull(&f.hull, pose, &f.mass.cg_model);
    let on_hydro = (sim.surface == "hydro" || sim.compare_surfaces)
        .then(|| IntegrationSurface::from_hydro_mesh(mesh, &cg_earth(f, mesh), 2));
    let radiation = if sim.radiation == "state-space" {
        RadiationMethod::StateSpace(Default::default())
    } else {
        RadiationMethod::Convolution {
            memory_s: sim.memory,
        }
    };
    let fk_name = |fk: FroudeKrylov| match fk {
        FroudeKrylov::Linear => "linear",
        FroudeKrylov::Nonlinear => "nonlinear",
    };
    let main_fk = if sim.froude_krylov == "linear" {
        FroudeKrylov::Linear
    } else {
        FroudeKrylov::Nonlinear
    };
    let other_fk = match main_fk {
        FroudeKrylov::Linear => FroudeKrylov::Nonlinear,
        FroudeKrylov::Nonlinear => FroudeKrylov::Linear,
    };
    let main_surface: &'static str = if sim.surface == "hydro" {
        "hydro"
    } else {
        "struct"
    };
    let other_surface = if main_surface == "hydro" {
        "struct"
    } else {
        "hydro"
    };
    let mut plan = vec![(main_surface, main_fk)];
    if sim.compare_linear {
        plan.push((main_surface, other_fk));
    }
    if sim.compare_surfaces {
        plan.push((other_surface, main_fk));
    }
    let mut runs = Vec::new();
    let mut figures = serde_json::Map::new();
    for (k, (surface_name, fk)) in plan.into_iter().enumerate() {
        let label = format!("{surface_name} {}", fk_name(fk));
        let (surface, coefficients, coefficients_name) = match (surface_name, &on_hydro) {
            ("hydro", Some(h)) => (h, &hydro, "hydro mesh (BEM)"),
            _ => (&on_struct, &struct_hydro, "FEM mesh (transfer)"),
        };
        let params = SimulationParams {
            dt_s: sim.dt,
            duration_s: sim.duration,
            radiation: radiation.clone(),
            froude_krylov: fk,
            roll_damping_linear: sim.roll_damping_linear,
            roll_damping_quadratic: sim.roll_damping_quadratic,
            horizontal: if sim.horizontal == "free" {
                [Constraint::Free; 3]
            } else {
                [Constraint::Prescribed; 3]
            },
            ..SimulationParams::default()
        };
        let bar = st.bars.then(|| {
            let b = indicatif::ProgressBar::new((sim.duration * 10.0).round() as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {elapsed} (eta {eta})")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                    .progress_chars("=> "),
            );
            b
        });
        let mut progress = |p: &seaload::timedomain::Progress| {
            if let Some(b) = &bar {
                b.set_position((p.t_s * 10.0).round() as u64);
                let speed = if p.wall_s > 0.0 {
                    p.t_s / p.wall_s
                } else {
                    0.0
                };
                b.set_message(format!(
                    "timedomain ({label}): t = {:.1} / {:.0} s, {speed:.1}× real time",
                    p.t_s, p.duration_s
                ));
            }
        };
        let series = simulate(
            &ship,
            coefficients,
            &field,
            Some(surface),
            &params,
            &mut progress,
        )
        .map_err(|e| CliError::input(format!("error: {label} run: {e}")))?;
        if let Some(b) = &bar {
            b.finish_and_clear();
        }
        let stat = |dof: usize| {
            let v = series.column(|s| s.motion[dof]);
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(*x), b.max(*x))
                });
            json!({"min": lo, "max": hi})
        };
        let file = if k == 0 {
            "timeseries.csv".to_string()
        } else {
            format!("timeseries-{}.csv", label.replace(' ', "-"))
        };
        write_atomically(&dir.join(&file), |w| series.write_csv(w))?;
        figures.insert(
            label.clone(),
            json!({
                "file": file,
                "linear_coefficients": coefficients_name,
                "radiation_tail_exponents": series.stats.tail_exponents,
                "convolution_couplings": series.stats.convolution_couplings,
                "steps": series.stats.steps,
                "points": series.stats.points,
                "equilibrium_offset": series.stats.equilibrium_offset,
                "heave_m": stat(2),
                "roll_rad": stat(3),
                "pitch_rad": stat(4),
            }),
        );
        st.timings.insert(
            format!("timedomain {label} (x real time)"),
            json!(round3(series.stats.speed)),
        );
        runs.push(TdRun {
            label,
            file,
            series,
        });
    }
    figures.insert("main".into(), json!(runs[0].label));
    figures.insert("wave_components".into(), json!(train.components.len()));
    figures.insert(
        "nominal_repeat_period_s".into(),
        json!(if train.nominal_repeat_period_s.is_finite() {
            Some(train.nominal_repeat_period_s)
        } else {
            None
        }),
    );
    let main = &runs[0].series;
    let line = format!(
        "{} run(s) of {} s at dt {} s, {} wave components, {} Gauss points, main run {:.1}× real time -> {}",
        runs.len(),
        sim.duration,
        sim.dt,
        train.components.len(),
        on_struct.len(),
        main.stats.speed,
        runs.iter()
            .map(|r| r.file.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    st.end(Value::Object(figures), &line)?;
    Ok(TimeDomain { runs, field })
}

fn png(dir: &Path, name: &str, plot: &LinePlot) -> Result<String, CliError> {
    let bytes = plot
        .to_png()
        .map_err(|e| CliError::input(format!("error: {e}")))?;
    let path = dir.join("plots").join(name);
    write_atomically(&path, |w| w.write_all(&bytes))?;
    Ok(format!("plots/{name}"))
}

/// A quantity of a time-series sample (for the plots).
type SampleValue = dyn Fn(&seaload::timedomain::Sample) -> f64;

fn stage_plots(
    results: &HydroResults,
    runs: &[TdRun],
    ev: &Events,
    dir: &Path,
    st: &mut Stages,
) -> Result<(), CliError> {
    st.begin("plots", "figures")?;
    let mut written = Vec::new();
    let main = &runs[0];
    let t = main.series.column(|s| s.t_s);
    let curve = |name: &str, v: Vec<f64>| Series::new(name, t.iter().copied().zip(v).collect());
    let s = &main.series;
    let heave = LinePlot {
        title: "Heave force components (body frame)".into(),
        x_label: "t (s)".into(),
        y_label: "F_z (N)".into(),
        series: vec![
            curve("diffraction", s.column(|x| x.forces.diffraction[2])),
            curve("Froude–Krylov", s.column(|x| x.forces.froude_krylov[2])),
            curve(
                "hydrostatic + gravity",
                s.column(|x| x.forces.hydrostatic[2] + x.forces.gravity[2]),
            ),
            curve("radiation", s.column(|x| x.forces.radiation[2])),
        ],
    };
    written.push(png(dir, "heave-force-components.png", &heave)?);
    // one curve per run of a quantity of its samples
    let per_run =
        |title: &str, unit: &str, f: &dyn Fn(&seaload::timedomain::Sample) -> f64| LinePlot {
            title: title.into(),
            x_label: "t (s)".into(),
            y_label: unit.into(),
            series: runs
                .iter()
                .map(|r| {
                    let points = r.series.samples.iter().map(|x| (x.t_s, f(x))).collect();
                    Series::new(r.label.clone(), points)
                })
                .collect(),
        };
    let plots: [(&str, &str, &str, &SampleValue); 4] = [
        (
            "total-heave-force.png",
            "Total heave force",
            "F_z (N)",
            &|x| x.forces.total[2],
        ),
        (
            "total-pitch-moment.png",
            "Total pitch moment",
            "M_y (N·m)",
            &|x| x.forces.total[4],
        ),
        ("heave-motion.png", "Heave of the CG", "heave (m)", &|x| {
            x.motion[2]
        }),
        ("pitch-motion.png", "Pitch", "pitch (deg)", &|x| {
            x.motion[4].to_degrees()
        }),
    ];
    for (file, title, unit, f) in plots {
        written.push(png(dir, file, &per_run(title, unit, f))?);
    }
    if let Some(rao) = &results.rao {
        for (b, beta) in results.heading_deg.iter().enumerate() {
            let p = LinePlot {
                title: format!("RAOs, heading {beta}°"),
                x_label: "ω (rad/s)".into(),
                y_label: "|heave| (m/m), |pitch| (deg/m)".into(),
                series: vec![
                    Series::new(
                        "heave",
                        results
                            .omega
                            .iter()
                            .enumerate()
                            .map(|(w, om)| (*om, rao.get(w, b, 2).norm()))
                            .collect(),
                    ),
                    Series::new(
                        "pitch",
                        results
                            .omega
                            .iter()
                            .enumerate()
                            .map(|(w, om)| (*om, rao.get(w, b, 4).norm().to_degrees()))
                            .collect(),
                    ),
                ],
            };
            written.push(png(dir, &format!("rao-heading-{b}.png"), &p)?);
        }
    }
    let events = &ev.cases;
    // hydrodynamic heave force and pitch moment: hydro-mesh and FEM-shell seakeeping and
    // the summed nodal loads ("struct FEM"), as the method's own figures compare them
    let hydrodynamic = |x: &seaload::timedomain::Sample, d: usize| {
        let f = &x.forces;
        f.diffraction[d] + f.froude_krylov[d] + f.hydrostatic[d] + f.radiation[d]
    };
    for (file, title, unit, dof) in [
        (
            "compare-heave-force.png",
            "Hydrodynamic heave force (body axes)",
            "F_z (N)",
            2usize,
        ),
        (
            "compare-pitch-moment.png",
            "Hydrodynamic pitch moment about the CG (body axes)",
            "M_y (N·m)",
            4,
        ),
    ] {
        let mut series: Vec<Series> = runs
            .iter()
            .filter(|r| r.label.ends_with("nonlinear"))
            .map(|r| {
                let name = if r.label.starts_with("hydro") {
                    "hydro seakeeping"
                } else {
                    "struct seakeeping"
                };
                Series::new(
                    name,
                    r.series
                        .samples
                        .iter()
                        .map(|x| (x.t_s, hydrodynamic(x, dof)))
                        .collect(),
                )
            })
            .collect();
        let mut fem = Series::new(
            "struct FEM (summed nodal loads)",
            ev.fem.iter().map(|(t, w)| (*t, w[dof])).collect(),
        );
        fem.dashed = true;
        series.push(fem);
        let p = LinePlot {
            title: title.into(),
            x_label: "t (s)".into(),
            y_label: unit.into(),
            series,
        };
        written.push(png(dir, file, &p)?);
    }
    if !events.is_empty() {
        for (file, title, unit, pick) in [
            (
                "sections-vbm.png",
                "Vertical bending moment along the hull (positive hogging)",
                "VBM (N·m)",
                0usize,
            ),
            (
                "sections-shear.png",
                "Vertical shear force along the hull",
                "Q_z (N)",
                1,
            ),
        ] {
            let p = LinePlot {
                title: title.into(),
                x_label: "x (m, model frame)".into(),
                y_label: unit.into(),
                series: events
                    .iter()
                    .map(|e| {
                        Series::new(
                            format!("case {}: {}", e.case.id, e.case.name),
                            e.sections
                                .iter()
                                .map(|s| {
                                    (
                                        s.x_m,
                                        if pick == 0 {
                                            s.vertical_bending_nm
                                        } else {
                                            s.shear_z_n
                                        },
                                    )
                                })
                                .collect(),
                        )
                    })
                    .collect(),
            };
            written.push(png(dir, file, &p)?);
        }
    }
    let line = format!("{} PNG files in plots/", written.len());
    st.end(json!({"files": written}), &line)
}
