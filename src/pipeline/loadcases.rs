//! Stages `events`, `loads` and `check`: the extreme instants as balanced load cases,
//! the decks with their support, and the decks read back and checked.

use std::collections::HashMap;
use std::path::PathBuf;

use serde::Serialize;

use super::config::{DeckKind, GravityOutput, ModelOutput, MomentReference};
use super::summary::{
    AgreementFigure, CheckFigures, ComponentFigure, DecksFigures, EventFigure, EventsFigures,
};
use super::{ErrorKind, PipelineError, Run, ShipModel, Stage, TimeDomainOutput};
use crate::hydrostatics::BalanceResult;
use crate::loads::events::{Event, EventOptions, EventSpec, select_events_with_progress};
use crate::loads::hydro_case::{EventContext, EventDiagnostics, event_load_case};
use crate::loads::neutral_axis::section_properties;
use crate::loads::sections::{
    SectionLoads, compare_sections, sectional_loads, sectional_loads_about, sections_json,
    stations_at, write_sections_csv,
};
use crate::loads::{
    BdfDeckOptions, BulkData, CheckReport, InpDeckOptions, InpModelData, LoadCase, MomentCarry,
    Support, carried_moments, choose_support, write_bdf_deck, write_inp_deck,
};
use crate::model::{DeckFormat, Id};
use crate::transfer::NodalCoefficients;

/// True when an Abaqus file has a `*STEP` keyword line (blanks and case ignored, as
/// Abaqus reads keywords).
fn inp_has_step(bytes: &[u8]) -> bool {
    String::from_utf8_lossy(bytes).lines().any(|l| {
        let key: String = l
            .trim_start()
            .chars()
            .take_while(|&c| c != ',')
            .filter(|c| !c.is_whitespace())
            .collect::<String>()
            .to_ascii_uppercase();
        key == "*STEP"
    })
}

/// The warning that a deck with the model written by seaload leaves out the cards the
/// reader skipped (they are in the user's deck, not in seaload's model).
fn warn_unread_cards(run: &mut Run<'_>, model: &crate::model::Model, deck: &str) {
    if model.unsupported.is_empty() {
        return;
    }
    let cards: Vec<String> = model
        .unsupported
        .iter()
        .map(|(name, n)| format!("{name} ×{n}"))
        .collect();
    run.warn(super::Warning::new(
        Stage::Decks,
        "deck_leaves_out_cards",
        format!(
            "{deck} has the model as seaload read it, without the cards it does not read ({}): \
             set output.model = \"include\" to keep the deck's own",
            cards.join(", ")
        ),
    ));
}

/// The tolerance of the check: largest imbalance and reaction ratio that pass.
pub const CHECK_TOLERANCE: f64 = 1e-6;

/// A load case at an event, with its sectional loads and how it compares with the
/// simulation.
#[derive(Debug, Clone)]
pub struct EventCase {
    /// The instant.
    pub event: Event,
    /// Its balanced load case (model frame) as the decks write it: gravity as GRAV or as
    /// nodal forces (`output.gravity`), each nodal moment as the model carries it
    /// ([`crate::loads::carried_moments`]). The sections are cut from exactly these loads.
    pub case: LoadCase,
    /// What was done with its nodal moments.
    pub moments: MomentCarry,
    /// Its nodal loads against the simulation's forces.
    pub diagnostics: EventDiagnostics,
    /// Sectional loads at the stations of `events.sections` and `events.sections_x_m`
    /// (default every 5 % of the hull's length, 19 stations).
    pub sections: Vec<SectionLoads>,
    /// The vertical bending moment at half the hull's length (N·m, about the sections'
    /// moment height), for the summary.
    pub midship_vbm_nm: f64,
}

/// Stage `events`' output.
#[derive(Debug, Clone)]
pub struct EventsOutput {
    /// The run the events were taken from.
    pub run: String,
    /// The load cases, in event order.
    pub cases: Vec<EventCase>,
    /// (t (s), hydrodynamic wrench summed over the nodes, N and N·m, body axes about the
    /// CG) at about 100 instants of the run.
    pub fem: Vec<(f64, [f64; 6])>,
}

/// A load deck as written.
#[derive(Debug, Clone)]
pub struct DeckFile {
    /// `loads.bdf` or `loads.inp`.
    pub name: String,
    /// Its bytes.
    pub bytes: Vec<u8>,
}

/// Stage `loads`' output.
#[derive(Debug, Clone)]
pub struct DecksOutput {
    /// The 3-2-1 support.
    pub support: Support,
    /// The cases as written (the events' cases).
    pub cases: Vec<LoadCase>,
    /// The decks.
    pub files: Vec<DeckFile>,
}

/// One load case of one deck as `seaload loads --json` prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseLine {
    /// The deck.
    pub deck: String,
    /// Load case id.
    pub id: Id,
    /// Its name.
    pub name: String,
    /// Its event's time (s).
    pub time: Option<f64>,
    /// Imbalance ratio.
    pub imbalance: f64,
    /// Largest reaction ratio.
    pub max_reaction_ratio: f64,
}

/// Stage `check`'s output.
#[derive(Debug, Clone)]
pub struct CheckOutput {
    /// Per deck its report (`check.json` holds them).
    pub reports: Vec<CheckReport>,
    /// Per case of every deck.
    pub cases: Vec<CaseLine>,
    /// Every case of every deck balances.
    pub pass: bool,
}

impl CheckOutput {
    /// What `seaload loads --json` prints: `{"load_cases": [...], "pass": ...}`.
    pub fn cases_json(&self) -> serde_json::Value {
        serde_json::json!({"load_cases": self.cases, "pass": self.pass})
    }
}

/// Stage `events`: the instants, their load cases and sectional loads, `sections.csv`,
/// `sections.json`.
pub(super) fn events(
    run: &mut Run<'_>,
    ship: &ShipModel,
    balance: &BalanceResult,
    td: &TimeDomainOutput,
    nodal: &NodalCoefficients,
) -> Result<EventsOutput, PipelineError> {
    run.begin(
        Stage::Events,
        "extreme instants and their balanced load cases",
    )?;
    let c = run.job.config();
    let bad = |e: crate::loads::LoadsError| PipelineError::new(Stage::Events, "", e);
    // the events are taken from the main run on the FEM shell (its Gauss points are the
    // ones the nodal loads are integrated on)
    let from = td.struct_run(c.simulation.froude_krylov).ok_or_else(|| {
        PipelineError::new(
            Stage::Events,
            "",
            ErrorKind::Input("no run on the FEM shell (simulation.surface)".into()),
        )
    })?;
    let mut specs: Vec<EventSpec> = c.events.select.clone();
    specs.extend(c.events.times.iter().map(|t| EventSpec::Time(*t)));
    let duration = c.simulation.duration;
    let ctx = EventContext {
        model: &ship.model,
        mass: &ship.masses,
        hull: &ship.hull,
        pose: &balance.position,
        field: &td.field,
        nodal: Some(nodal),
        // the memory of the simulation's convolution, so that the nodal radiation memory
        // is its own
        radiation_window_s: c.simulation.memory.min(duration),
        // the cases take the run's Froude–Krylov and hydrostatic model
        froude_krylov: c.simulation.froude_krylov,
    };
    let options = EventOptions {
        min_spacing_s: c.events.min_spacing,
        // past the ramp and a little more, unless the run is too short for that
        after_s: (c.sea.ramp + 10.0).min(0.5 * duration),
        stride: 4,
    };
    // the search builds a whole case per sample it looks at (sectional quantities)
    let picked = {
        let shared: std::sync::Mutex<&mut dyn super::Reporter> =
            std::sync::Mutex::new(&mut *run.reporter);
        let progress = super::progress_fn(
            &shared,
            Stage::Events,
            "instants",
            "events: searching the extremes",
        );
        select_events_with_progress(&from.series, &specs, &options, Some(&ctx), &progress)
            .map_err(bad)?
    };
    if picked.is_empty() {
        return Err(PipelineError::new(
            Stage::Events,
            "",
            ErrorKind::Input(
                "no instant selected (events.select and events.times are empty, or nothing \
                 lies after the ramp)"
                    .into(),
            ),
        ));
    }
    let ev = &run.job.config().events;
    let mut stations = stations_at(&ship.hull, &ev.sections).map_err(bad)?;
    stations.extend(&ev.sections_x_m);
    stations.sort_by(f64::total_cmp);
    stations.dedup();
    let cg = ship.mass.cg_model;
    let moment_z = ev.moment_z_m.unwrap_or(cg.z);
    // the summary's midship VBM, whatever the stations asked for
    let midship = stations_at(&ship.hull, &[0.5]).map_err(bad)?;
    // the moments' reference of each cut, and of the midship one
    let (axes, midship_axis): (Vec<[f64; 2]>, [f64; 2]) = match ev.moment_reference {
        MomentReference::Cg => (vec![[cg.y, moment_z]], [cg.y, moment_z]),
        MomentReference::NeutralAxis => {
            let all: Vec<f64> = stations.iter().chain(&midship).copied().collect();
            let props = section_properties(&ship.model, &all).map_err(bad)?;
            let solids: usize = props.iter().map(|p| p.solids_cut).sum();
            let no_modulus: usize = props.iter().map(|p| p.without_modulus).sum();
            if solids > 0 || no_modulus > 0 {
                run.warn(super::Warning::new(
                    Stage::Events,
                    "neutral_axis_approximate",
                    format!(
                        "the neutral axes leave out {solids} solid elements the cuts cross, \
                         and weigh {no_modulus} members without a Young's modulus by their \
                         area (formats/loads.md, \"Neutral axis\")"
                    ),
                ));
            }
            let mut axes: Vec<[f64; 2]> = props.iter().map(|p| [p.y_m, p.z_m]).collect();
            let mid = axes.pop().unwrap_or([cg.y, moment_z]);
            (axes, mid)
        }
    };
    // the summed nodal loads ("struct FEM") at about 100 instants of the run, for the
    // plots against the simulations' own forces
    let n = from.series.samples.len();
    let step = (n / 100).max(1);
    let instants: Vec<usize> = (0..n).step_by(step).collect();
    let shared: std::sync::Mutex<&mut dyn super::Reporter> =
        std::sync::Mutex::new(&mut *run.reporter);
    let progress = super::progress_fn(
        &shared,
        Stage::Events,
        "cases",
        "events: the load cases and the nodal sums of the plots",
    );
    let total = picked.len() + instants.len();
    let mut cases = Vec::new();
    for (k, e) in picked.into_iter().enumerate() {
        // at speed the case's name says it (both decks carry the names)
        let name = if c.simulation.speed_kn > 0.0 {
            format!(
                "{} at t = {:.2} s, {} kn",
                e.label, e.time_s, c.simulation.speed_kn
            )
        } else {
            format!("{} at t = {:.2} s", e.label, e.time_s)
        };
        let (balanced, diagnostics) =
            event_load_case(&ctx, &from.series, e.index, k as u32 + 1, &name).map_err(bad)?;
        // the loads as the decks write them, so that the sections are those of the decks
        let with_gravity = match c.output.gravity {
            GravityOutput::Nodal => {
                crate::loads::gravity_as_nodal_forces(&ship.model, &ship.masses, &balanced)
                    .map_err(bad)?
            }
            GravityOutput::Grav => balanced,
        };
        let (case, moments) = carried_moments(&ship.model, &with_gravity).map_err(bad)?;
        let sections = sectional_loads_about(&ship.model, &ship.masses, &case, &stations, &axes)
            .map_err(bad)?;
        let midship_vbm_nm =
            sectional_loads(&ship.model, &ship.masses, &case, &midship, midship_axis)
                .map_err(bad)?[0]
                .vertical_bending_nm;
        cases.push(EventCase {
            event: e,
            case,
            moments,
            diagnostics,
            sections,
            midship_vbm_nm,
        });
        progress(cases.len(), total);
    }
    // (each instant builds a whole case: side by side, in order)
    let fem: Vec<(f64, [f64; 6])> = {
        use rayon::prelude::*;
        let done = std::sync::atomic::AtomicUsize::new(cases.len());
        instants
            .par_iter()
            .map(|&i| {
                let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(d, total);
                event_load_case(&ctx, &from.series, i, 1, "fem").map(|(_, d)| {
                    d.components
                        .iter()
                        .find(|c| c.name == "hydrodynamic")
                        .map(|c| (d.time_s, c.nodal))
                })
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(bad)?
            .into_iter()
            .flatten()
            .collect()
    };
    drop(progress);
    let rows: Vec<(&LoadCase, &[SectionLoads])> = cases
        .iter()
        .map(|e| (&e.case, e.sections.as_slice()))
        .collect();
    run.write(
        Stage::Events,
        "sections.csv",
        Box::new(|mut w| write_sections_csv(&rows, &mut w)),
    )?;
    let sj = sections_json(&rows);
    run.write(Stage::Events, "sections.json", json_writer(&sj))?;
    let figures: Vec<EventFigure> = cases
        .iter()
        .map(|e| {
            let d = &e.diagnostics;
            EventFigure {
                case: e.case.id,
                label: e.event.label.clone(),
                time_s: e.event.time_s,
                value: e.event.value,
                wetted_points: d.wetted_points,
                nodal_against_simulation: d
                    .components
                    .iter()
                    .map(|c| {
                        let (force_rel, moment_rel) = c.relative();
                        ComponentFigure {
                            component: c.name.to_string(),
                            force_rel,
                            moment_rel,
                            nodal: c.nodal,
                            simulation: c.simulation,
                        }
                    })
                    .collect(),
                hydrodynamic_agreement: d.hydrodynamic_agreement().map(|(f, m)| AgreementFigure {
                    force_rel: f,
                    moment_rel_to_components: m,
                }),
                acceleration: d.acceleration,
                simulation_acceleration: d.simulation_acceleration,
                midship_vbm_nm: e.midship_vbm_nm,
            }
        })
        .collect();
    let line = format!(
        "{} events from the {} run ({}) -> sections.csv, sections.json",
        cases.len(),
        from.label,
        cases
            .iter()
            .map(|e| format!("{} t = {:.1} s", e.event.label, e.event.time_s))
            .collect::<Vec<_>>()
            .join(", ")
    );
    run.summary.events = Some(EventsFigures {
        run: from.label.clone(),
        with_nodal_coefficients: true,
        events: figures,
    });
    run.end(&line)?;
    Ok(EventsOutput {
        run: from.label.clone(),
        cases,
        fem,
    })
}

/// Pretty JSON with sorted keys and a final newline.
fn json_writer(value: &serde_json::Value) -> super::sink::FileWriter<'_> {
    Box::new(move |w| {
        serde_json::to_writer_pretty(&mut *w, value)?;
        writeln!(w)
    })
}

/// Stage `loads`: the load decks with a 3-2-1 support.
pub(super) fn decks(
    run: &mut Run<'_>,
    ship: &ShipModel,
    events: &EventsOutput,
) -> Result<DecksOutput, PipelineError> {
    run.begin(Stage::Decks, "load decks with a 3-2-1 support")?;
    let c = run.job.config();
    let support =
        choose_support(&ship.model).map_err(|e| PipelineError::new(Stage::Decks, "support", e))?;
    // the events' cases are already as written (gravity, moments)
    let cases: Vec<LoadCase> = events.cases.iter().map(|e| e.case.clone()).collect();
    let mut moments = MomentCarry::default();
    for e in &events.cases {
        moments.add(&e.moments);
    }
    if moments.unsupported > 0 {
        run.warn(super::Warning::new(
            Stage::Decks,
            "moment_not_carried",
            format!(
                "{} nodal moments sit on grids with no element stiff in rotation and no two \
                 non-collinear neighbours to spread them over: they are written as moments, \
                 which the FE solve may lose (formats/loads.md, \"Nodal moments\")",
                moments.unsupported
            ),
        ));
    }
    let model_path = c
        .model
        .path
        .as_ref()
        .map(|p| std::fs::canonicalize(p).unwrap_or_else(|_| p.clone()));
    let format = model_path.as_deref().and_then(crate::deck::format_of);
    let sources = ship.model.sources.files();
    // what keeps the user's main file from being included as it is
    let not_includable = |want: DeckFormat| -> Option<String> {
        let main = sources.first()?;
        let bytes = main.bytes();
        match want {
            DeckFormat::Bdf if crate::loads::has_control_section(bytes) => Some(format!(
                "{} has executive or case control, which cannot stand in a bulk data section",
                main.path.display()
            )),
            DeckFormat::Inp if inp_has_step(bytes) => Some(format!(
                "{} has a *STEP, which would run before the load cases",
                main.path.display()
            )),
            _ => None,
        }
    };
    let include = |want: DeckFormat| -> Result<Option<String>, PipelineError> {
        let (Some(p), Some(f)) = (&model_path, format) else {
            return Ok(None);
        };
        if f != want {
            return Ok(None);
        }
        match c.output.model {
            ModelOutput::Inline => Ok(None),
            // MYSTRAN reads one INCLUDE level: a model of several files is copied
            ModelOutput::Auto if sources.len() > 1 => Ok(None),
            ModelOutput::Auto => Ok(not_includable(want)
                .is_none()
                .then(|| p.display().to_string())),
            ModelOutput::Include => match not_includable(want) {
                Some(why) => Err(PipelineError::new(
                    Stage::Decks,
                    "output.model = \"include\"",
                    ErrorKind::Input(format!("{why}; use \"inline\" or \"auto\"")),
                )),
                None => Ok(Some(p.display().to_string())),
            },
        }
    };
    let title = if c.simulation.speed_kn > 0.0 {
        format!("seaload event load cases at {} kn", c.simulation.speed_kn)
    } else {
        "seaload event load cases".to_string()
    };
    let mut files = Vec::new();
    for kind in &c.output.decks {
        let name = kind.file_name();
        let mut bytes = Vec::new();
        let written = match kind {
            DeckKind::Bdf => {
                let include = include(DeckFormat::Bdf)?;
                if include.is_none() {
                    warn_unread_cards(run, &ship.model, name);
                }
                let opts = BdfDeckOptions {
                    bulk: match &include {
                        Some(p) => BulkData::Include(p),
                        None => BulkData::Copy,
                    },
                    inertia_relief: false,
                    title: &title,
                    carry_moments: false,
                };
                write_bdf_deck(&ship.model, &cases, Some(&support), &opts, &mut bytes).map(|_| ())
            }
            DeckKind::Inp => {
                let include = include(DeckFormat::Inp)?;
                if include.is_none() {
                    warn_unread_cards(run, &ship.model, name);
                }
                let opts = InpDeckOptions {
                    model: match &include {
                        Some(p) => InpModelData::Include(p),
                        None => InpModelData::Whole(crate::inp::InpOptions {
                            nsm_as_density: true,
                            calculix: true,
                        }),
                    },
                    carry_moments: false,
                };
                write_inp_deck(&ship.model, &cases, &support, &opts, &mut bytes).map(|_| ())
            }
        };
        written.map_err(|e| PipelineError::new(Stage::Decks, name, e))?;
        run.sink
            .write_bytes(name, &bytes)
            .map_err(|e| PipelineError::new(Stage::Decks, "", e))?;
        files.push(DeckFile {
            name: name.to_string(),
            bytes,
        });
    }
    let line = format!(
        "{} load cases, support {} -> {}",
        cases.len(),
        support.describe(),
        files
            .iter()
            .map(|f| f.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    run.summary.loads = Some(DecksFigures {
        cases: cases.len(),
        support: support
            .constraints
            .iter()
            .map(|c| (c.node, c.dof))
            .collect(),
        support_condition_number: support.condition_number,
        files: files.iter().map(|f| f.name.clone()).collect(),
        moments,
    });
    run.end(&line)?;
    Ok(DecksOutput {
        support,
        cases,
        files,
    })
}

/// A deck on disk for reading back: where the sink wrote it, or a temporary copy
/// (removed on drop) when the sink keeps no folder.
struct OnDisk {
    path: PathBuf,
    temporary: Option<PathBuf>,
}

impl Drop for OnDisk {
    fn drop(&mut self) {
        if let Some(dir) = &self.temporary {
            let _ = std::fs::remove_dir_all(dir);
        }
    }
}

fn on_disk(run: &Run<'_>, deck: &DeckFile, k: usize) -> std::io::Result<OnDisk> {
    if let Some(p) = run.sink.local_path(&deck.name).filter(|p| p.is_file()) {
        return Ok(OnDisk {
            path: p,
            temporary: None,
        });
    }
    let dir = std::env::temp_dir().join(format!(
        "seaload-check-{}-{}-{k}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos())
    ));
    std::fs::create_dir_all(&dir)?;
    let path = dir.join(&deck.name);
    std::fs::write(&path, &deck.bytes)?;
    Ok(OnDisk {
        path,
        temporary: Some(dir),
    })
}

/// Stage `check`: every deck read back as `seaload check` reads it, every case checked,
/// `check.json`.
pub(super) fn check(
    run: &mut Run<'_>,
    ship: &ShipModel,
    decks: &DecksOutput,
    events: &EventsOutput,
) -> Result<CheckOutput, PipelineError> {
    run.begin(Stage::Check, "equilibrium of the written load cases")?;
    let times: HashMap<Id, f64> = events
        .cases
        .iter()
        .map(|c| (c.case.id, c.event.time_s))
        .collect();
    let tolerance = CHECK_TOLERANCE;
    let mut reports = Vec::new();
    let mut lines = Vec::new();
    let mut pass = true;
    let mut cases = Vec::new();
    let mut sections = Vec::new();
    let mut worst_sections = 0.0f64;
    for (k, deck) in decks.files.iter().enumerate() {
        let file = on_disk(run, deck, k).map_err(|e| {
            PipelineError::new(
                Stage::Check,
                deck.name.clone(),
                ErrorKind::Input(e.to_string()),
            )
        })?;
        let opts = crate::bdf::ReadOptions {
            units: ship.model.units,
            symbols: run.job.context().symbols.clone().into_iter().collect(),
            ..Default::default()
        };
        let read = crate::loads::read_load_cases(&file.path, &ship.model, &opts)
            .map_err(|e| PipelineError::new(Stage::Check, file.path.display().to_string(), e))?;
        let report = CheckReport::new(
            &ship.model,
            &ship.masses,
            &read.cases,
            &decks.support,
            "automatic",
            tolerance,
            (&ship.name, &deck.name),
            read.notes.clone(),
        )
        .map_err(|e| PipelineError::new(Stage::Check, deck.name.clone(), e))?;
        // the deck's sections, cut from the loads as read back, against sections.csv
        let mut deck_sections = 0.0f64;
        for read_case in &read.cases {
            let Some(e) = events.cases.iter().find(|e| e.case.id == read_case.id) else {
                continue;
            };
            if e.sections.is_empty() {
                continue;
            }
            let stations: Vec<f64> = e.sections.iter().map(|s| s.x_m).collect();
            let axes: Vec<[f64; 2]> = e.sections.iter().map(|s| [s.y_ref_m, s.z_ref_m]).collect();
            let cut = sectional_loads_about(&ship.model, &ship.masses, read_case, &stations, &axes)
                .and_then(|cut| compare_sections(&e.sections, &cut))
                .map_err(|err| PipelineError::new(Stage::Check, deck.name.clone(), err))?;
            deck_sections = deck_sections.max(cut.ratio);
            sections.push(serde_json::json!({
                "deck": deck.name,
                "case": read_case.id,
                "ratio": cut.ratio,
                "x_m": cut.x_m,
                "component": cut.component,
                "difference": cut.difference,
            }));
        }
        let sections_pass = deck_sections <= tolerance;
        worst_sections = worst_sections.max(deck_sections);
        lines.push(format!(
            "{}: {} cases, worst ratio {:.2e}, sections against sections.csv {:.1e} ({})",
            deck.name,
            report.load_cases.len(),
            report.worst_ratio(),
            deck_sections,
            if report.pass && sections_pass {
                "pass"
            } else {
                "FAIL"
            }
        ));
        pass &= report.pass && sections_pass;
        for c in &report.load_cases {
            cases.push(CaseLine {
                deck: deck.name.clone(),
                id: c.id,
                name: c.name.clone(),
                time: times.get(&c.id).copied(),
                imbalance: c.imbalance_ratio,
                max_reaction_ratio: c.max_reaction_ratio,
            });
        }
        reports.push(report);
    }
    let value = serde_json::json!({
        "tolerance": tolerance,
        "decks": reports,
        "sections": sections,
        "pass": pass,
    });
    run.write(Stage::Check, "check.json", json_writer(&value))?;
    run.summary.check = Some(CheckFigures {
        pass,
        file: "check.json".into(),
        sections_ratio: worst_sections,
    });
    run.end(&lines.join("; "))?;
    Ok(CheckOutput {
        reports,
        cases,
        pass,
    })
}
