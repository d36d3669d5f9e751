//! `seaload fixture NAME -o FILE`: write a parametric ship deck.

use std::path::{Path, PathBuf};

use super::{Cli, CliError, Exit, write_atomically};
use seaload::fixture::{
    BargeParams, ContainershipParams, Fixture, FrigateParams, WigleyParams, barge, containership,
    frigate, wigley, write_fixture_bdf_as,
};

/// The fixtures.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum FixtureName {
    /// A frigate-like naval hull (about 120 m, 3500 t) with decks, bulkheads,
    /// superstructure and hangar.
    Frigate,
    /// The Wigley hull with a deck, bulkheads and point masses.
    Wigley,
    /// A box barge with decks and bulkheads.
    Barge,
    /// A containership (about 140 m, 18,800 t) with a bulbous bow, a propeller aperture
    /// in its skeg and an immersed transom, decks, bulkheads and container stacks.
    Containership,
}

/// Arguments of `fixture`.
#[derive(Debug, clap::Args)]
pub struct FixtureArgs {
    /// Which ship.
    #[arg(value_enum, value_name = "NAME")]
    name: FixtureName,
    /// The deck to write; the format follows the extension (.bdf, .dat, .nas).
    #[arg(short, long, value_name = "FILE")]
    output: PathBuf,
    /// Target element size (m).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    element_size: Option<f64>,
    /// Length (m).
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    length: Option<f64>,
    /// Beam at the waterline (m).
    #[arg(long, value_name = "B", allow_negative_numbers = true)]
    beam: Option<f64>,
    /// Design draft (m): the deck is ballasted to float level at it.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    draft: Option<f64>,
    /// Depth to the weather deck (m).
    #[arg(long, value_name = "D", allow_negative_numbers = true)]
    depth: Option<f64>,
    /// Frigate only: the height of the centre of gravity above the keel (m) that the
    /// ballast is placed for.
    #[arg(long, value_name = "KG", allow_negative_numbers = true)]
    kg: Option<f64>,
    /// INP output for CalculiX (NSM as density, beam shapes it lacks as squares of the
    /// same area: see formats/inp.md).
    #[arg(long)]
    calculix: bool,
}

fn set(target: &mut f64, v: Option<f64>) {
    if let Some(v) = v {
        *target = v;
    }
}

impl FixtureArgs {
    /// The fixture the arguments ask for.
    fn generate(&self) -> Result<Fixture, CliError> {
        let bad = |e: seaload::fixture::FixtureError| CliError::input(format!("error: {e}"));
        if self.kg.is_some() && !matches!(self.name, FixtureName::Frigate) {
            return Err(CliError::input("error: --kg applies to the frigate only"));
        }
        match self.name {
            FixtureName::Frigate => {
                let mut p = FrigateParams::default();
                set(&mut p.element_size_m, self.element_size);
                set(&mut p.length_m, self.length);
                set(&mut p.beam_m, self.beam);
                set(&mut p.draft_m, self.draft);
                set(&mut p.depth_m, self.depth);
                set(&mut p.kg_m, self.kg);
                frigate(&p).map_err(bad)
            }
            FixtureName::Wigley => {
                let mut p = WigleyParams::default();
                set(&mut p.element_size_m, self.element_size);
                set(&mut p.length_m, self.length);
                set(&mut p.beam_m, self.beam);
                set(&mut p.draft_m, self.draft);
                set(&mut p.depth_m, self.depth);
                wigley(&p).map_err(bad)
            }
            FixtureName::Barge => {
                let mut p = BargeParams::default();
                set(&mut p.element_size_m, self.element_size);
                set(&mut p.length_m, self.length);
                set(&mut p.beam_m, self.beam);
                set(&mut p.draft_m, self.draft);
                set(&mut p.depth_m, self.depth);
                barge(&p).map_err(bad)
            }
            FixtureName::Containership => {
                let mut p = ContainershipParams::default();
                set(&mut p.element_size_m, self.element_size);
                set(&mut p.length_m, self.length);
                set(&mut p.beam_m, self.beam);
                set(&mut p.draft_m, self.draft);
                set(&mut p.depth_m, self.depth);
                containership(&p).map_err(bad)
            }
        }
    }
}

/// The deck's bytes in the format of `path`'s extension, and what it could not carry (INP only).
fn encode(
    fixture: &Fixture,
    path: &Path,
    calculix: bool,
) -> Result<(Vec<u8>, Vec<String>), CliError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let mut bytes = Vec::new();
    let mut lost = Vec::new();
    match ext.as_str() {
        "bdf" | "dat" | "nas" => {
            write_fixture_bdf_as(fixture, &path.display().to_string(), &mut bytes)?;
        }
        "inp" => {
            lost = seaload::fixture::write_fixture_inp_as(
                fixture,
                &path.display().to_string(),
                calculix,
                &mut bytes,
            )?
            .lost;
        }
        _ => {
            return Err(CliError::input(format!(
                "error: {}: unknown output format (use .bdf, .dat, .nas or .inp)",
                path.display()
            )));
        }
    }
    Ok((bytes, lost))
}

/// Runs `fixture`.
pub fn run(args: &FixtureArgs, cli: &Cli) -> Result<Exit, CliError> {
    // the format first, so that a bad extension fails before any work
    let probe = args
        .output
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("");
    if !matches!(
        probe.to_ascii_lowercase().as_str(),
        "bdf" | "dat" | "nas" | "inp"
    ) {
        return Err(CliError::input(format!(
            "error: {}: unknown output format (use .bdf, .dat, .nas or .inp)",
            args.output.display()
        )));
    }
    let fixture = args.generate()?;
    let (bytes, lost) = encode(&fixture, &args.output, args.calculix)?;
    write_atomically(&args.output, |w| w.write_all(&bytes))?;
    if !cli.quiet {
        let d = &fixture.design;
        let shells = fixture
            .model
            .elements
            .iter()
            .filter(|e| e.kind.is_shell())
            .count();
        eprintln!(
            "{}: {} {} grids, {} shells, {} elements, {} point masses; mass {:.1} t, CG ({:.3}, {:.3}, {:.3}) m, draft {} m",
            args.output.display(),
            fixture.name,
            fixture.model.nodes.len(),
            shells,
            fixture.model.elements.len(),
            fixture.model.point_masses.len(),
            d.mass_kg / 1000.0,
            d.cg_model[0],
            d.cg_model[1],
            d.cg_model[2],
            d.draft_m
        );
        if !lost.is_empty() {
            eprintln!("not carried over:");
            for l in &lost {
                eprintln!("  {l}");
            }
        }
    }
    Ok(Exit::Ok)
}
