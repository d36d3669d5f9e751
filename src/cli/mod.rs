//! Command-line interface: clap definitions (one file per subcommand) and the mapping of
//! outcomes to exit codes (0 success, 1 a check did not pass, 2 bad input or usage).

mod balance;
mod check;
mod convert;
mod fixture;
mod hull;
mod hydro;
mod info;
mod mesh;
mod run;

use std::fmt;
use std::io::Write;
use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// Exit status of a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// Success.
    Ok = 0,
    /// A check did not pass.
    CheckFailed = 1,
    /// Bad input or usage.
    BadInput = 2,
}

impl From<Exit> for std::process::ExitCode {
    fn from(e: Exit) -> Self {
        std::process::ExitCode::from(e as u8)
    }
}

/// A failure of a command, with the exit code it maps to.
#[derive(Debug)]
pub struct CliError {
    message: String,
    exit: Exit,
    broken_pipe: bool,
}

impl CliError {
    /// A failure with its own exit code.
    pub fn new(message: impl Into<String>, exit: Exit) -> CliError {
        CliError {
            message: message.into(),
            exit,
            broken_pipe: false,
        }
    }
    /// Bad input (exit 2).
    pub fn input(message: impl Into<String>) -> CliError {
        CliError {
            message: message.into(),
            exit: Exit::BadInput,
            broken_pipe: false,
        }
    }
    /// The exit code.
    pub fn exit(&self) -> Exit {
        self.exit
    }
    /// True when stdout was closed by the reader (not an error).
    pub fn is_broken_pipe(&self) -> bool {
        self.broken_pipe
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError {
            broken_pipe: e.kind() == std::io::ErrorKind::BrokenPipe,
            message: format!("error: {e}"),
            exit: Exit::BadInput,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// Writes `value` as pretty JSON and a newline to `out`. A closed stdout (`| head`) stays a
/// broken pipe, which `main` does not report as an error.
pub(crate) fn write_json(
    out: &mut impl Write,
    value: &impl serde::Serialize,
) -> Result<(), CliError> {
    serde_json::to_writer_pretty(&mut *out, value).map_err(|e| {
        CliError::from(match e.io_error_kind() {
            Some(kind) => std::io::Error::from(kind),
            None => std::io::Error::other(e),
        })
    })?;
    writeln!(out)?;
    Ok(())
}

/// seaload: seakeeping load cases for a ship's own structural FE model.
#[derive(Debug, Parser)]
#[command(name = "seaload", version, about, long_about = None)]
pub struct Cli {
    /// Print nothing but errors.
    #[arg(long, global = true)]
    pub quiet: bool,
    /// Do not show progress bars.
    #[arg(long, global = true)]
    pub no_progress: bool,
    /// Worker threads (default: all cores; more than the cores are not started).
    #[arg(long, global = true, value_name = "N")]
    pub threads: Option<usize>,
    /// More detail (repeat for more).
    #[arg(short, long, global = true, action = clap::ArgAction::Count)]
    pub verbose: u8,
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Read a deck and summarise it: counts, unsupported cards, mass properties.
    Info(info::InfoArgs),
    /// Convert a deck between Nastran BDF and Abaqus INP (by the output's extension).
    Convert(convert::ConvertArgs),
    /// Write a parametric ship deck (frigate, wigley, barge, containership), ballasted to
    /// float level at its design draft.
    Fixture(fixture::FixtureArgs),
    /// Select the outer shell (auto, by property ids or by set), orient it out of the
    /// ship, check it and put Gauss points on it; optionally write it as .vtu.
    Hull(hull::HullArgs),
    /// Float the ship in still water with its own masses: draft, heel and trim where
    /// buoyancy equals weight and the centre of buoyancy is under the CG; hydrostatics.
    Balance(balance::BalanceArgs),
    /// Build the hydrodynamic panel mesh from transverse sections of the outer shell at the balanced position; write it as .gdf, .dat (Nemoh), .stl or .vtu.
    Mesh(mesh::MeshArgs),
    /// Frequency-domain radiation and diffraction (BEM) of a model floated at its balanced
    /// position, or of a panel mesh: added mass, damping, excitation, RAOs; writes the
    /// database (-o) and a WAMIT export (--wamit).
    Hydro(hydro::HydroArgs),
    /// Equilibrium of every load case of a deck: applied totals, imbalance, and the
    /// reactions of a statically determinate 3-2-1 support.
    Check(check::CheckArgs),
    /// The whole job: deck → hull → balance → hydro mesh → BEM database → time domain →
    /// plots, into an output folder, from a TOML configuration (none: the built-in
    /// frigate in Hs = 10 m head seas).
    Run(run::RunArgs),
    /// The pipeline of `run` up to the time-domain simulation (its time series in the
    /// output folder; no events, decks or plots); `--json` prints the summary.
    Simulate(run::RunArgs),
    /// The pipeline of `run` up to the checked load decks (no plots); `--json` prints
    /// per load case its event time and imbalance.
    Loads(run::RunArgs),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell) on stdout,
    /// e.g. `seaload completions bash > ~/.local/share/bash-completion/completions/seaload`.
    Completions {
        /// The shell.
        #[arg(value_name = "SHELL")]
        shell: clap_complete::Shell,
    },
    /// Write the man pages (seaload.1 and one per subcommand) into a directory.
    #[command(hide = true)]
    Man {
        /// Output directory.
        #[arg(value_name = "DIR")]
        dir: PathBuf,
    },
}

/// The clap command, for man pages and completions.
pub fn command() -> clap::Command {
    <Cli as clap::CommandFactory>::command()
}

/// Parses the arguments and runs the command.
pub fn run() -> Result<Exit, CliError> {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() {
                Exit::BadInput
            } else {
                Exit::Ok
            };
            let _ = e.print();
            return Ok(code);
        }
    };
    if let Some(n) = cli.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(seaload::bem::cpu::worker_threads(n))
            .build_global()
            .map_err(|e| CliError::input(format!("error: --threads: {e}")))?;
    }
    match &cli.command {
        Command::Info(args) => info::run(args, &cli),
        Command::Convert(args) => convert::run(args, &cli),
        Command::Fixture(args) => fixture::run(args, &cli),
        Command::Hull(args) => hull::run(args, &cli),
        Command::Balance(args) => balance::run(args, &cli),
        Command::Mesh(args) => mesh::run(args, &cli),
        Command::Hydro(args) => hydro::run(args, &cli),
        Command::Check(args) => check::run(args, &cli),
        Command::Run(args) => run::execute(args, &cli, seaload::pipeline::Stage::Plots),
        Command::Simulate(args) => run::execute(args, &cli, seaload::pipeline::Stage::TimeDomain),
        Command::Loads(args) => run::execute(args, &cli, seaload::pipeline::Stage::Check),
        Command::Completions { shell } => {
            let mut cmd = command();
            clap_complete::generate(*shell, &mut cmd, "seaload", &mut std::io::stdout());
            Ok(Exit::Ok)
        }
        Command::Man { dir } => man(dir),
    }
}

/// Writes seaload.1 and seaload-SUB.1 for every visible subcommand.
fn man(dir: &std::path::Path) -> Result<Exit, CliError> {
    std::fs::create_dir_all(dir)?;
    let cmd = command();
    let mut pages = vec![("seaload".to_string(), cmd.clone())];
    for sub in cmd.get_subcommands().filter(|s| !s.is_hide_set()) {
        let name = format!("seaload-{}", sub.get_name());
        let leaked: &'static str = Box::leak(name.clone().into_boxed_str());
        pages.push((name, sub.clone().name(leaked)));
    }
    for (name, page) in pages {
        let mut buf = Vec::new();
        clap_mangen::Man::new(page).render(&mut buf)?;
        std::fs::write(dir.join(format!("{name}.1")), buf)?;
    }
    Ok(Exit::Ok)
}

/// [`seaload::pipeline::sink::write_atomically`], its error as the command line shows it.
pub fn write_atomically(
    path: &std::path::Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), CliError> {
    seaload::pipeline::sink::write_atomically(path, write)
        .map_err(|e| CliError::input(format!("error: {e}")))
}

pub use seaload::pipeline::sink::FileWriter;

/// [`seaload::pipeline::sink::write_all_atomically`], its error as the command line shows
/// it.
pub fn write_all_atomically(
    files: Vec<(&std::path::Path, FileWriter<'_>)>,
) -> Result<(), CliError> {
    seaload::pipeline::sink::write_all_atomically(files)
        .map_err(|e| CliError::input(format!("error: {e}")))
}

#[derive(Debug, Clone, clap::Args)]
pub struct DeckArgs {
    /// The deck: Nastran (.bdf, .dat, .nas, .bulk, .blk) or Abaqus (.inp).
    #[arg(value_name = "MODEL")]
    pub model: PathBuf,
    /// The deck's unit system: m-kg-s, mm-t-s, mm-kg-s, m-t-s, in-lbf-s.
    #[arg(long, value_name = "U", default_value = "m-kg-s")]
    pub units: String,
    /// The deck is a fragment (an include file on its own): references to cards that
    /// are not in it are warnings, and no mass is computed.
    #[arg(long)]
    pub partial: bool,
}

impl DeckArgs {
    /// Reads the deck (INCLUDE symbols from the environment).
    pub fn read(&self) -> Result<seaload::model::Model, CliError> {
        let units: seaload::units::UnitSystem = self
            .units
            .parse()
            .map_err(|e| CliError::input(format!("error: --units: {e}")))?;
        let opts = seaload::bdf::ReadOptions {
            units,
            symbols: std::env::vars().collect(),
            partial: self.partial,
            ..Default::default()
        };
        seaload::deck::read_deck(&self.model, &opts)
            .map_err(|e| CliError::input(render_read_error(&e)))
    }
}

/// `--allow-unread-mass`: of a command that reports or uses the model's mass.
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct MassArgs {
    /// Go on when cards that carry mass are not read (unsupported elements whose
    /// property has a density or non-structural mass, CMASS1, ...): the mass is then
    /// short of theirs. Without it the command stops and names them (exit 2).
    #[arg(long)]
    pub allow_unread_mass: bool,
}

impl MassArgs {
    /// The error of [`seaload::model::mass::check_unread_mass`] for deck `file`.
    pub fn check(
        &self,
        model: &seaload::model::Model,
        file: &std::path::Path,
    ) -> Result<(), CliError> {
        seaload::model::mass::check_unread_mass(model, self.allow_unread_mass).map_err(|e| {
            // the message names the first card's file and line when the reader kept it
            let at = if e.located() {
                String::new()
            } else {
                format!("{}: ", file.display())
            };
            CliError::input(format!(
                "error: {at}{e}; --allow-unread-mass goes on without it"
            ))
        })
    }
}

/// `--rho` and `--g`: the water and gravity of a command that floats the ship.
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct WaterArgs {
    /// Water density (kg/m³).
    #[arg(long, value_name = "KG_M3", default_value_t = 1025.0)]
    pub rho: f64,
    /// Acceleration of gravity (m/s²).
    #[arg(long, value_name = "M_S2", default_value_t = 9.81)]
    pub g: f64,
}

impl WaterArgs {
    /// Both positive and finite.
    pub fn check(&self) -> Result<(), CliError> {
        for (flag, value) in [("--rho", self.rho), ("--g", self.g)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(CliError::input(format!(
                    "error: {flag} {value}: must be a positive number"
                )));
            }
        }
        Ok(())
    }
}

/// The error of a failed still-water balance of `file`: exit 2 where the input cannot
/// float (bad options, no volume), 1 where the balance itself did not converge.
pub(crate) fn balance_failure(
    file: &dyn fmt::Display,
    e: &seaload::pipeline::PipelineError,
) -> CliError {
    use seaload::hydrostatics::BalanceError;
    let exit = match e.kind {
        seaload::pipeline::ErrorKind::Balance(
            BalanceError::BadInput { .. } | BalanceError::NoVolume { .. },
        ) => Exit::BadInput,
        _ => Exit::CheckFailed,
    };
    CliError::new(format!("error: {file}: balance: {}", e.kind), exit)
}

/// `FILE_<what>.EXT` next to `path` (a mesh's lid, its dry part).
pub fn side_path(path: &std::path::Path, what: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path
        .extension()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!("{stem}_{what}.{ext}"))
}

impl DeckArgs {
    /// Reads the deck and makes the ship of its outer shell (`hull_options`) and masses.
    pub fn ship(
        &self,
        hull_options: &seaload::hull::HullOptions,
    ) -> Result<seaload::pipeline::ShipModel, CliError> {
        let model = self.read()?;
        seaload::pipeline::ShipModel::new(model, self.model.display().to_string(), hull_options)
            .map_err(|e| CliError::input(format!("error: {}", e.message())))
    }
}

/// A read error with the offending source line under the first message.
pub fn render_read_error(e: &seaload::source::ReadError) -> String {
    let mut s = String::new();
    for (i, d) in e.diagnostics.iter().enumerate() {
        if i > 0 {
            s.push('\n');
        }
        s.push_str("error: ");
        s.push_str(&d.render(&e.sources));
        if let (0, Some(span)) = (i, d.span) {
            let f = e.sources.file(span.file);
            let (line, col) = f.echo(span.start);
            s.push_str(&format!(
                "\n  | {line}\n  | {}^",
                " ".repeat(col.saturating_sub(1))
            ));
        }
    }
    if e.more > 0 {
        s.push_str(&format!("\n... and {} more errors", e.more));
    }
    s
}
