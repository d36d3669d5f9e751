//! The whole job as a library: read → hull → balance → hydro mesh → BEM database →
//! transfer → time domain → events → load decks → check → plots (DESIGN.md §4), each
//! stage a typed value that the next one takes.
//!
//! ```no_run
//! use seaload::pipeline::{Job, MemorySink, Pipeline, RunContext, Silent, Stage};
//!
//! let job = Job::builtin(RunContext::default());
//! let mut pipeline = Pipeline::new(MemorySink::default());
//! let outcome = pipeline.run(&job, Stage::Check, &mut Silent)?;
//! let check = outcome.check.as_ref().expect("the check ran");
//! assert!(check.pass);
//! println!("{} files", pipeline.sink().files.len());
//! # Ok::<(), seaload::pipeline::PipelineError>(())
//! ```
//!
//! A [`Job`] is a configuration checked in full ([`Job::new`] reports every problem with
//! its file, line and column). [`Pipeline::run`] runs the stages up to `until`; the
//! files of a run (formats/run.md) go to an [`OutputSink`], the BEM database and the
//! transfer are looked up in a [`Cache`] by content hash, and a [`Reporter`] hears of the
//! stages, their progress and their warnings. The outcome holds every stage's typed
//! output and the [`RunSummary`] (`summary.json`), which the sink receives after every
//! stage, so that a run that stops leaves a valid summary naming the failing stage.

pub mod cache;
pub mod config;
pub mod error;
pub mod reporter;
pub mod sink;
pub mod summary;

mod frequency;
mod loadcases;
#[cfg(feature = "plots")]
mod plots;
mod seakeeping;
mod ship;

use std::sync::Mutex;
use std::time::Instant;

pub use cache::{Cache, DirCache, Lookup, NoCache};
pub use config::{ConfigError, ConfigSource, Job, RunConfig, RunContext};
pub use error::{ErrorClass, ErrorKind, PipelineError};
pub use frequency::{HydroOutput, MeshOutput};
pub use loadcases::{CaseLine, CheckOutput, DeckFile, DecksOutput, EventCase, EventsOutput};
pub use reporter::{Progress, Reporter, Silent, Warning};
pub use seakeeping::{TdRun, TimeDomainOutput};
pub use ship::ShipModel;
pub use sink::{DirSink, MemorySink, NullSink, OutputDirError, OutputSink, WriteError};
pub use summary::{RunSummary, Status};

use crate::hydrostatics::BalanceResult;
use crate::transfer::NodalCoefficients;

/// The stages of a run, in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Stage {
    /// Read the deck, select the outer shell, the mass model.
    Model,
    /// Float the ship in still water.
    Balance,
    /// The hydro mesh from transverse sections.
    Mesh,
    /// Radiation and diffraction (BEM), or the cache.
    Hydro,
    /// Pressures at the FEM Gauss points, nodal force coefficients.
    Transfer,
    /// Seakeeping in the extreme sea.
    #[cfg_attr(feature = "cli", value(name = "timedomain"))]
    TimeDomain,
    /// Extreme instants and their balanced load cases.
    Events,
    /// Load decks with a 3-2-1 support (`loads` in the summary).
    #[cfg_attr(feature = "cli", value(name = "loads"))]
    Decks,
    /// Equilibrium of the written load cases, read back from the decks.
    Check,
    /// Figures (PNG).
    Plots,
}

impl Stage {
    /// Every stage, in order.
    pub const ALL: [Stage; 10] = [
        Stage::Model,
        Stage::Balance,
        Stage::Mesh,
        Stage::Hydro,
        Stage::Transfer,
        Stage::TimeDomain,
        Stage::Events,
        Stage::Decks,
        Stage::Check,
        Stage::Plots,
    ];

    /// The stage's name in the summary and in messages.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Model => "model",
            Stage::Balance => "balance",
            Stage::Mesh => "mesh",
            Stage::Hydro => "hydro",
            Stage::Transfer => "transfer",
            Stage::TimeDomain => "timedomain",
            Stage::Events => "events",
            Stage::Decks => "loads",
            Stage::Check => "check",
            Stage::Plots => "plots",
        }
    }

    /// The command whose stages end at `self` (`run`, `loads`, `simulate`), else
    /// `until:STAGE`: the summary's `command`.
    pub fn command(self) -> String {
        match self {
            Stage::Plots => "run".into(),
            Stage::Check => "loads".into(),
            Stage::TimeDomain => "simulate".into(),
            s => format!("until:{}", s.name()),
        }
    }
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl serde::Serialize for Stage {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// What a run produced: each stage's typed output (`None` for a stage not reached or
/// not asked for), the summary and the warnings.
#[derive(Debug)]
pub struct RunOutcome {
    /// `summary.json`.
    pub summary: RunSummary,
    /// Every warning of every stage.
    pub warnings: Vec<Warning>,
    /// Stage `model`.
    pub ship: Option<ShipModel>,
    /// Stage `balance`.
    pub balance: Option<BalanceResult>,
    /// Stage `mesh`.
    pub mesh: Option<MeshOutput>,
    /// Stage `hydro`.
    pub hydro: Option<HydroOutput>,
    /// Stage `transfer`: the nodal force coefficients.
    pub transfer: Option<NodalCoefficients>,
    /// Stage `timedomain`.
    pub timedomain: Option<TimeDomainOutput>,
    /// Stage `events`.
    pub events: Option<EventsOutput>,
    /// Stage `loads`.
    pub decks: Option<DecksOutput>,
    /// Stage `check`.
    pub check: Option<CheckOutput>,
    /// Stage `plots`: the files written (`plots/NAME.png`).
    pub plots: Option<Vec<String>>,
}

impl RunOutcome {
    /// False when the check ran and a load case does not balance.
    pub fn passed(&self) -> bool {
        self.check.as_ref().is_none_or(|c| c.pass)
    }
}

/// Runs jobs, writing their files into a sink.
pub struct Pipeline<S: OutputSink> {
    sink: S,
    cache: Option<Box<dyn Cache>>,
}

impl<S: OutputSink> Pipeline<S> {
    /// A pipeline writing into `sink`, with the job's cache ([`Job::cache_dir`]).
    pub fn new(sink: S) -> Pipeline<S> {
        Pipeline { sink, cache: None }
    }

    /// The same pipeline with its own cache instead of the job's.
    pub fn with_cache(mut self, cache: impl Cache + 'static) -> Pipeline<S> {
        self.cache = Some(Box::new(cache));
        self
    }

    /// The sink (a [`MemorySink`]'s files, say).
    pub fn sink(&self) -> &S {
        &self.sink
    }

    /// The sink, the pipeline done with.
    pub fn into_sink(self) -> S {
        self.sink
    }

    /// Runs the stages of `job` up to `until` (every stage before it too; `Plots` is
    /// left out when the job's `output.plots` is false). A load case that does not
    /// balance is not an error: the outcome says so ([`RunOutcome::passed`]) and its
    /// summary's status names the check.
    pub fn run(
        &mut self,
        job: &Job,
        until: Stage,
        reporter: &mut dyn Reporter,
    ) -> Result<RunOutcome, PipelineError> {
        let job_cache;
        let cache: &dyn Cache = match &self.cache {
            Some(c) => c.as_ref(),
            None => {
                job_cache = job.cache_dir().map(DirCache::new);
                match &job_cache {
                    Some(c) => c,
                    None => &NoCache,
                }
            }
        };
        let plots = until == Stage::Plots && job.config().output.plots;
        let last = if until == Stage::Plots && !plots {
            Stage::Check
        } else {
            until
        };
        let total = Stage::ALL.iter().filter(|s| **s <= last).count();
        let cancel = reporter.cancel_flag();
        let mut run = Run {
            job,
            cancel,
            sink: &mut self.sink,
            cache,
            reporter,
            summary: RunSummary::new(job.config().clone(), until.command()),
            started: Instant::now(),
            total,
            done: 0,
            current: None,
            warnings: Vec::new(),
        };
        let mut out = RunOutcome {
            summary: run.summary.clone(),
            warnings: Vec::new(),
            ship: None,
            balance: None,
            mesh: None,
            hydro: None,
            transfer: None,
            timedomain: None,
            events: None,
            decks: None,
            check: None,
            plots: None,
        };
        let result = run.stages(last, &mut out);
        match result {
            Ok(()) => {
                run.summary.status = if out.passed() {
                    Status::Complete
                } else {
                    Status::Failed {
                        stage: Stage::Check.name().into(),
                        message: "a load case does not balance to 1e-6 (check.json)".into(),
                    }
                };
                run.summary.timings_s.total = round3(run.started.elapsed().as_secs_f64());
                run.write_summary()
                    .map_err(|e| PipelineError::new(last, "", e))?;
                out.summary = run.summary;
                out.warnings = run.warnings;
                Ok(out)
            }
            Err(e) => {
                run.summary.status = Status::Failed {
                    stage: e.stage.name().into(),
                    message: e.message(),
                };
                run.summary.timings_s.total = round3(run.started.elapsed().as_secs_f64());
                let _ = run.write_summary();
                Err(e)
            }
        }
    }
}

/// A run in progress: the stage bookkeeping.
struct Run<'a> {
    job: &'a Job,
    /// The reporter's stop flag, for the long kernels.
    cancel: crate::cancel::CancelFlag,
    sink: &'a mut dyn OutputSink,
    cache: &'a dyn Cache,
    reporter: &'a mut dyn Reporter,
    summary: RunSummary,
    started: Instant,
    total: usize,
    done: usize,
    current: Option<(Stage, Instant)>,
    warnings: Vec<Warning>,
}

impl Run<'_> {
    /// The stages up to `last`, their outputs into `out`.
    fn stages(&mut self, last: Stage, out: &mut RunOutcome) -> Result<(), PipelineError> {
        let ship = ship::model(self)?;
        let ship = out.ship.insert(ship);
        if last == Stage::Model {
            return Ok(());
        }
        let balance = out.balance.insert(ship::balance_stage(self, ship)?);
        if last == Stage::Balance {
            return Ok(());
        }
        if last >= Stage::TimeDomain {
            // before the BEM: a time domain that cannot be run is refused now
            seakeeping::preflight(self, ship, balance)?;
        }
        let mesh = out.mesh.insert(frequency::mesh(self, ship, balance)?);
        if last == Stage::Mesh {
            return Ok(());
        }
        let (hydro, solution) = frequency::hydro(self, ship, balance, mesh)?;
        let hydro = out.hydro.insert(hydro);
        if last == Stage::Hydro {
            return Ok(());
        }
        let nodal = out.transfer.insert(frequency::transfer_stage(
            self, ship, balance, hydro, solution,
        )?);
        if last == Stage::Transfer {
            return Ok(());
        }
        let td = out.timedomain.insert(seakeeping::time_domain(
            self,
            ship,
            balance,
            mesh,
            &hydro.results,
            nodal,
        )?);
        if last == Stage::TimeDomain {
            return Ok(());
        }
        let events = out
            .events
            .insert(loadcases::events(self, ship, balance, td, nodal)?);
        if last == Stage::Events {
            return Ok(());
        }
        let decks = out.decks.insert(loadcases::decks(self, ship, events)?);
        if last == Stage::Decks {
            return Ok(());
        }
        out.check = Some(loadcases::check(self, ship, decks, events)?);
        if last == Stage::Check {
            return Ok(());
        }
        #[cfg(feature = "plots")]
        {
            out.plots = Some(plots::plots(self, &hydro.results, td, events)?);
        }
        Ok(())
    }

    /// Stage `stage` starts (the caller may cancel here).
    fn begin(&mut self, stage: Stage, what: &str) -> Result<(), PipelineError> {
        if self.cancel.is_cancelled() || self.reporter.cancelled() {
            return Err(PipelineError::new(stage, "", ErrorKind::Cancelled));
        }
        let index = self.done + 1;
        self.current = Some((stage, Instant::now()));
        self.reporter.stage_started(stage, index, self.total, what);
        Ok(())
    }

    /// The current stage ended (its figures are in the summary): timings, summary.json.
    fn end(&mut self, line: &str) -> Result<(), PipelineError> {
        let (stage, t0) = self
            .current
            .take()
            .unwrap_or((Stage::Model, Instant::now()));
        let s = t0.elapsed().as_secs_f64();
        self.done += 1;
        self.summary
            .timings_s
            .stages
            .insert(stage.name().into(), round3(s));
        self.summary.timings_s.total = round3(self.started.elapsed().as_secs_f64());
        self.write_summary()
            .map_err(|e| PipelineError::new(stage, "", e))?;
        self.reporter.stage_finished(stage, line, s);
        Ok(())
    }

    fn write_summary(&mut self) -> Result<(), WriteError> {
        let bytes = self.summary.to_bytes();
        self.sink.write_bytes("summary.json", &bytes)
    }

    /// A warning: to the reporter and the outcome.
    fn warn(&mut self, w: Warning) {
        self.reporter.warning(&w);
        self.warnings.push(w);
    }

    /// Writes the file `name` of stage `stage`.
    fn write(
        &mut self,
        stage: Stage,
        name: &str,
        writer: sink::FileWriter<'_>,
    ) -> Result<(), PipelineError> {
        self.sink
            .write(name, writer)
            .map_err(|e| PipelineError::new(stage, "", e))
    }
}

/// Progress of `stage` as a `Fn(done, total)` for the solvers' worker threads.
fn progress_fn<'r, 'm: 'r>(
    reporter: &'r Mutex<&'m mut (dyn Reporter + 'm)>,
    stage: Stage,
    unit: &'static str,
    message: &'r str,
) -> impl Fn(usize, usize) + Sync + 'r {
    move |done, total| {
        if let Ok(mut r) = reporter.lock() {
            r.progress(
                stage,
                &Progress {
                    done: done as u64,
                    total: total as u64,
                    unit,
                    message: message.into(),
                },
            );
        }
    }
}

/// Seconds to the millisecond, as the summary shows them.
fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}
