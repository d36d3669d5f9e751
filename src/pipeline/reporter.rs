//! What a run tells its caller while it goes: stage starts and ends, progress within a
//! long stage, warnings. The library never prints; the command line implements
//! [`Reporter`] with progress bars on stderr, a Python binding with a callback.

use serde::Serialize;

use super::Stage;
use crate::model::Id;

/// Progress within a stage.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    /// Work done, in `unit`s.
    pub done: u64,
    /// Work in all (0: unknown yet).
    pub total: u64,
    /// What is counted (`problems`, `faces`, `s simulated`).
    pub unit: &'static str,
    /// What is going on (`timedomain (struct nonlinear): t = 12.0 / 200 s, 24× real time`).
    pub message: String,
}

/// Receives a run's events. Every method has an empty default. Progress may come from
/// worker threads (one at a time: the pipeline serialises the calls).
pub trait Reporter: Send {
    /// Stage `stage` (the `index`-th of `total`, from 1) starts; `what` says what it does.
    fn stage_started(&mut self, _stage: Stage, _index: usize, _total: usize, _what: &str) {}

    /// Progress within the current stage.
    fn progress(&mut self, _stage: Stage, _progress: &Progress) {}

    /// The current stage ended after `seconds`; `line` is its one-line result.
    fn stage_finished(&mut self, _stage: Stage, _line: &str, _seconds: f64) {}

    /// A warning (also in the outcome and, for most stages, in the summary).
    fn warning(&mut self, _warning: &Warning) {}

    /// Asked between stages and between time-domain runs: `true` stops the run with
    /// [`super::PipelineError`] `Cancelled`.
    fn cancelled(&mut self) -> bool {
        false
    }

    /// A flag the caller sets (from any thread) to stop the run within a stage: the BEM
    /// between frequencies, the transfer between batches of faces, the time domain
    /// between steps, with [`super::PipelineError`] `Cancelled`. Asked once, when the
    /// run starts; the default is a flag nobody sets.
    fn cancel_flag(&self) -> crate::cancel::CancelFlag {
        crate::cancel::CancelFlag::default()
    }
}

/// A reporter that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Reporter for Silent {}

/// A warning of a stage: its kind, the elements or nodes it is about, and the message.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Warning {
    /// The stage that found it.
    pub stage: Stage,
    /// A short machine-readable kind (`open`, `volume_error`, `panel_size`, …).
    pub kind: String,
    /// The elements it is about (may be empty).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub element_ids: Vec<Id>,
    /// The nodes it is about (may be empty).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub node_ids: Vec<Id>,
    /// What it says.
    pub message: String,
}

impl Warning {
    /// A warning without ids.
    pub fn new(stage: Stage, kind: impl Into<String>, message: impl Into<String>) -> Warning {
        Warning {
            stage,
            kind: kind.into(),
            element_ids: Vec::new(),
            node_ids: Vec::new(),
            message: message.into(),
        }
    }

    /// `kind: message (elements 1 2 3 ...)`, at most ten ids shown.
    pub fn line(&self) -> String {
        let ids = |what: &str, v: &[Id]| {
            if v.is_empty() {
                return String::new();
            }
            let shown: Vec<String> = v.iter().take(10).map(|i| i.to_string()).collect();
            format!(
                " ({what} {}{})",
                shown.join(" "),
                if v.len() > 10 { " ..." } else { "" }
            )
        };
        format!(
            "{}: {}{}{}",
            self.kind,
            self.message,
            ids("elements", &self.element_ids),
            ids("nodes", &self.node_ids)
        )
    }
}
