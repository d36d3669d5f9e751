//! `seaload run [CONFIG.toml] [-o DIR]`, `simulate` and `loads`: the pipeline of
//! [`seaload::pipeline`] into an output folder, with progress on stderr (DESIGN.md §4,
//! formats/run.md).

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::time::Instant;

use super::{Cli, CliError, Exit, render_read_error};
use seaload::pipeline::{
    ConfigSource, DirSink, ErrorClass, ErrorKind, Job, OutputDirError, Pipeline, PipelineError,
    Progress, Reporter, RunConfig, RunContext, Stage, Status, Warning,
};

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
    /// Stop after this stage (the summary's `command` is then `until:STAGE`).
    #[arg(long, value_name = "STAGE")]
    until: Option<Stage>,
    /// A hydro mesh made elsewhere (GDF, Nemoh .dat, ASCII STL) in the earth frame of the
    /// balanced position, used instead of the section mesher's once checked against the
    /// FEM hull (the configuration's `hydro.mesh`).
    #[arg(long, value_name = "FILE")]
    hydro_mesh: Option<PathBuf>,
}

/// Runs `run`, `simulate` (`last` the time domain) or `loads` (`last` the check).
pub fn execute(args: &RunArgs, cli: &Cli, last: Stage) -> Result<Exit, CliError> {
    let until = args.until.unwrap_or(last);
    let (mut config, source) = match &args.config {
        Some(p) => RunConfig::read(p).map_err(|e| CliError::input(format!("error: {e}")))?,
        None => (RunConfig::default(), ConfigSource::default()),
    };
    if let Some(m) = &args.hydro_mesh {
        // relative to where the command runs, as every path on the command line
        config.hydro.mesh = Some(m.clone());
    }
    let context = RunContext {
        threads: cli.threads.unwrap_or(0),
        ..RunContext::from_process()
    };
    let mut job =
        Job::new(config, &source, context).map_err(|e| CliError::input(format!("error: {e}")))?;
    if let Some(dir) = &args.output {
        job = job.with_output_dir(dir.clone());
    }
    let dir = job.output_dir().to_path_buf();
    let sink = DirSink::prepare(&job, args.force).map_err(|e| {
        CliError::input(match e {
            OutputDirError::NotEmpty(_) => {
                format!("error: {e}; give --force to write into it, or -o another folder")
            }
            e => format!("error: {e}"),
        })
    })?;
    let interactive = std::io::stderr().is_terminal();
    let mut reporter = CliReporter {
        quiet: cli.quiet,
        bars: !cli.quiet && !cli.no_progress && interactive,
        bar: None,
    };
    let started = Instant::now();
    let mut pipeline = Pipeline::new(sink);
    let outcome = pipeline
        .run(&job, until, &mut reporter)
        .map_err(cli_error)?;
    if args.json {
        let value = match (&outcome.check, last) {
            (Some(c), Stage::Check) => c.cases_json(),
            _ => outcome.summary.to_value(),
        };
        super::write_json(&mut std::io::stdout().lock(), &value)?;
    }
    if !cli.quiet {
        writeln!(
            std::io::stderr().lock(),
            "done in {:.1} s: {}",
            started.elapsed().as_secs_f64(),
            dir.join("summary.json").display()
        )?;
    }
    // the summary's status says why a run that ended did not pass
    match &outcome.summary.status {
        Status::Failed { stage, message } => Err(CliError::new(
            format!("error: stage {stage}: {message}"),
            Exit::CheckFailed,
        )),
        _ => Ok(Exit::Ok),
    }
}

/// A pipeline error as the command line shows it, with its exit code.
fn cli_error(e: PipelineError) -> CliError {
    let exit = match e.class() {
        ErrorClass::BadInput => Exit::BadInput,
        ErrorClass::CheckFailed => Exit::CheckFailed,
    };
    let text = match &e.kind {
        ErrorKind::Read(r) => {
            let rendered = render_read_error(r);
            format!(
                "error: stage {}: {}",
                e.stage,
                rendered.strip_prefix("error: ").unwrap_or(&rendered)
            )
        }
        _ => format!("error: {e}"),
    };
    CliError::new(text, exit)
}

/// Stage lines and progress bars on stderr.
struct CliReporter {
    quiet: bool,
    bars: bool,
    bar: Option<indicatif::ProgressBar>,
}

impl CliReporter {
    fn line(&self, text: &str) {
        if !self.quiet {
            let _ = writeln!(std::io::stderr().lock(), "{text}");
        }
    }
}

impl Reporter for CliReporter {
    fn stage_started(&mut self, stage: Stage, index: usize, total: usize, what: &str) {
        self.line(&format!("[{index}/{total}] {stage}: {what}"));
    }

    fn progress(&mut self, stage: Stage, p: &Progress) {
        if !self.bars {
            return;
        }
        let bar = self.bar.get_or_insert_with(|| {
            // the time domain says its own time and speed in the message
            let template = if stage == Stage::TimeDomain {
                "{msg} [{bar:30}] {elapsed} (eta {eta})".to_string()
            } else {
                format!(
                    "{{msg}} [{{bar:30}}] {{pos}}/{{len}} {}, {{elapsed}} (eta {{eta}})",
                    p.unit
                )
            };
            let b = indicatif::ProgressBar::new(p.total);
            b.set_style(
                indicatif::ProgressStyle::with_template(&template)
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                    .progress_chars("=> "),
            );
            b
        });
        bar.set_length(p.total);
        bar.set_position(p.done);
        bar.set_message(p.message.clone());
    }

    fn stage_finished(&mut self, _stage: Stage, line: &str, seconds: f64) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
        self.line(&format!("      {line} ({seconds:.1} s)"));
    }

    fn warning(&mut self, w: &Warning) {
        let text = format!("      warning: {}", w.line());
        // a bar on the terminal is lifted while the line is printed
        match &self.bar {
            Some(b) => b.suspend(|| self.line(&text)),
            None => self.line(&text),
        }
    }
}
