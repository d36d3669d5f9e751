//! `seaload mesh MODEL -o FILE`: float the ship, cut its outer shell into transverse
//! sections and write the hydrodynamic panel mesh (GDF, Nemoh, STL or VTU by extension).
//! `seaload mesh MODEL --check FILE`: float the ship and check a mesh made elsewhere
//! against its outer shell, as `run --hydro-mesh` does before using it.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::hull::{parse_selection, warning_line};
use super::{
    Cli, CliError, DeckArgs, Exit, FileWriter, MassArgs, WaterArgs, side_path,
    write_all_atomically, write_json,
};
use seaload::hull::HullOptions;
use seaload::hydromesh::{
    MeshFormat, MeshOptions, MeshQuality, PanelSize, Symmetry, UserMeshOptions, build_mesh,
    check_user_mesh, read_mesh, write_mesh,
};
use seaload::hydrostatics::FloatingPosition;

/// Arguments of `mesh`.
#[derive(Debug, clap::Args)]
pub struct MeshArgs {
    #[command(flatten)]
    deck: DeckArgs,
    /// The mesh file: .gdf (WAMIT low order), .dat (Nemoh), .stl (ASCII) or .vtu
    /// (ParaView). Written in the earth frame of the balanced position (z = 0 on the
    /// calm water).
    #[arg(
        short,
        long,
        value_name = "FILE",
        required_unless_present = "check",
        conflicts_with = "check"
    )]
    output: Option<PathBuf>,
    /// Instead of meshing: check the mesh FILE (.gdf, .dat, .stl; earth frame of the
    /// balanced position) against the outer shell as `run --hydro-mesh` does (panels on
    /// the hull and below the water, normals out, volume and waterplane within
    /// --max-volume-error) and print its figures; exit 2 naming the panels that fail.
    #[arg(long, value_name = "FILE")]
    check: Option<PathBuf>,
    /// About this many panels on the whole wetted surface (a half mesh holds half of
    /// them). Default 2000.
    #[arg(long, value_name = "N", conflicts_with = "omega_max")]
    panels: Option<usize>,
    /// Size the panels for waves up to this frequency (rad/s): panel size λ_min/8,
    /// λ = 2πg/ω² (deep water).
    #[arg(long, value_name = "W")]
    omega_max: Option<f64>,
    /// Number of transverse sections (default: from the panel size).
    #[arg(long, value_name = "N")]
    sections: Option<usize>,
    /// Also mesh a lid on the waterplane, slightly below z = 0, for irregular-frequency
    /// removal (GDF and Nemoh: in FILE_lid.gdf / FILE_lid.dat; STL: a solid "lid"; VTU:
    /// cells with lid = 1).
    #[arg(long)]
    lid: bool,
    /// Also mesh the hull above the waterline, up to the deck edge (not the deck), for
    /// later nonlinear use; the wetted panels stay the same (GDF and Nemoh: in
    /// FILE_dry.gdf / FILE_dry.dat; STL: a solid "dry"; VTU: cells with dry = 1).
    #[arg(long)]
    above_waterline: bool,
    /// Resample the sections along a smooth curve (centripetal Catmull–Rom) through the
    /// FEM cut points between knuckles, instead of along the cut itself.
    #[arg(long)]
    smooth: bool,
    /// Depth of the lid below the calm water (m; default 2 % of the panel size).
    #[arg(long, value_name = "M", requires = "lid")]
    lid_depth: Option<f64>,
    /// Knuckle threshold (degrees): a section vertex turning at least this much, and
    /// twice as much as a neighbour, is kept as a knuckle.
    #[arg(long, value_name = "DEG", default_value_t = 5.0)]
    knuckle_angle: f64,
    /// `auto`: a half mesh (GDF ISY = 1) when the hull is symmetric and floats upright;
    /// `none`: always the whole body.
    #[arg(long, value_name = "MODE", default_value = "auto")]
    symmetry: String,
    /// The outer shell: `auto`, `pid:1,2,5-9` or `set:NAME`, as for `seaload hull`.
    #[arg(long, value_name = "SEL", default_value = "auto")]
    select: String,
    /// Largest relative difference of the mesh's volume from the FEM hull's that is
    /// accepted (a mesh further off is refused; `inf` accepts any, with a warning).
    #[arg(long, value_name = "REL", default_value_t = 0.01)]
    max_volume_error: f64,
    #[command(flatten)]
    water: WaterArgs,
    #[command(flatten)]
    mass: MassArgs,
    /// Print the figures as JSON (SI units) on stdout.
    #[arg(long)]
    json: bool,
}

/// The JSON of `mesh --check FILE`.
#[derive(Serialize)]
struct CheckJson<'a> {
    #[serde(flatten)]
    quality: &'a MeshQuality,
    position: FloatingPosition,
    checked: String,
}

/// The JSON of `mesh -o FILE`.
#[derive(Serialize)]
struct MeshJson<'a> {
    #[serde(flatten)]
    quality: &'a MeshQuality,
    position: FloatingPosition,
    output: String,
    lid_output: Option<String>,
    dry_output: Option<String>,
}

/// How the file is written.
#[derive(Clone, Copy)]
enum Out {
    File(MeshFormat),
    Vtu,
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// The deck's ship (outer shell of `selection`) and its still-water balance, the hull's
/// warnings on stderr.
fn floated(
    args: &MeshArgs,
    cli: &Cli,
    selection: seaload::hull::Selection,
) -> Result<
    (
        seaload::pipeline::ShipModel,
        seaload::hydrostatics::BalanceResult,
    ),
    CliError,
> {
    let file = args.deck.model.display();
    let ship = args.deck.ship(&HullOptions {
        selection,
        ..HullOptions::default()
    })?;
    // the ship floats on its mass: a mass short of unread cards would float it wrong
    args.mass.check(&ship.model, &args.deck.model)?;
    let mut err = std::io::stderr().lock();
    if !cli.quiet {
        for w in &ship.hull.warnings {
            let line = warning_line(w.kind.name(), &w.message, &w.element_ids);
            writeln!(err, "warning: outer shell: {line}")?;
        }
    }
    let balanced = ship
        .balance(args.water.rho, args.water.g)
        .map_err(|e| super::balance_failure(&file, &e))?;
    Ok((ship, balanced))
}

/// `mesh --check FILE`: the user's mesh against the deck's outer shell at its balance.
fn check(args: &MeshArgs, cli: &Cli) -> Result<Exit, CliError> {
    let Some(path) = &args.check else {
        return Err(CliError::input("error: give -o FILE or --check FILE"));
    };
    let selection =
        parse_selection(&args.select).map_err(|e| CliError::input(format!("error: {e}")))?;
    args.water.check()?;
    // the file first: a mesh that cannot be read needs no balance
    let mesh = read_mesh(path).map_err(|e| CliError::input(format!("error: {e}")))?;
    let (ship, balanced) = floated(args, cli, selection)?;
    let result = check_user_mesh(
        &ship.surface,
        &balanced.position,
        mesh,
        &UserMeshOptions {
            max_volume_error_rel: args.max_volume_error,
            ..UserMeshOptions::default()
        },
    )
    .map_err(|e| CliError::input(format!("error: {}: {e}", path.display())))?;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        write_json(
            &mut out,
            &CheckJson {
                quality: &result.quality,
                position: result.position,
                checked: path.display().to_string(),
            },
        )?;
    } else if !cli.quiet {
        writeln!(
            out,
            "{}: fits the outer shell of {} at the balanced position (draft at CG {:.4} m, heel {:.4} deg, trim {:.4} deg)",
            path.display(),
            args.deck.model.display(),
            balanced.z_waterline_at_cg,
            balanced.heel_deg,
            balanced.trim_deg
        )?;
        out.write_all(result.quality.table().as_bytes())?;
    }
    Ok(Exit::Ok)
}

/// Runs `mesh`.
pub fn run(args: &MeshArgs, cli: &Cli) -> Result<Exit, CliError> {
    let Some(output) = &args.output else {
        return check(args, cli);
    };
    let out_kind = match output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("vtu") => Out::Vtu,
        _ => Out::File(MeshFormat::from_path(output).ok_or_else(|| {
            CliError::input(format!(
                "error: {}: unknown mesh extension: use .gdf (WAMIT), .dat (Nemoh), .stl or .vtu",
                output.display()
            ))
        })?),
    };
    let lid_file = match out_kind {
        Out::File(MeshFormat::Gdf | MeshFormat::Nemoh) if args.lid => {
            Some(side_path(output, "lid"))
        }
        _ => None,
    };
    let dry_file = match out_kind {
        Out::File(MeshFormat::Gdf | MeshFormat::Nemoh) if args.above_waterline => {
            Some(side_path(output, "dry"))
        }
        _ => None,
    };
    for p in std::iter::once(output)
        .chain(lid_file.as_ref())
        .chain(dry_file.as_ref())
    {
        if same_file(p, &args.deck.model) {
            return Err(CliError::input(format!(
                "error: {}: refusing to overwrite the input deck",
                p.display()
            )));
        }
    }
    let selection =
        parse_selection(&args.select).map_err(|e| CliError::input(format!("error: {e}")))?;
    args.water.check()?;
    let size = match (args.panels, args.omega_max) {
        (Some(0), _) => return Err(CliError::input("error: --panels must be at least 1")),
        (Some(n), _) => PanelSize::Panels(n),
        (None, Some(w)) if w.is_finite() && w > 0.0 => PanelSize::OmegaMax {
            omega_rad_s: w,
            g_m_s2: args.water.g,
        },
        (None, Some(w)) => {
            return Err(CliError::input(format!(
                "error: --omega-max {w}: must be a positive number (rad/s)"
            )));
        }
        (None, None) => PanelSize::Panels(2000),
    };
    let symmetry = match args.symmetry.as_str() {
        "auto" => Symmetry::Auto,
        "none" => Symmetry::None,
        other => {
            return Err(CliError::input(format!(
                "error: --symmetry {other}: use auto or none"
            )));
        }
    };
    if args.sections.is_some_and(|n| n < 2) {
        return Err(CliError::input("error: --sections must be at least 2"));
    }
    if let Some(d) = args.lid_depth
        && !(d.is_finite() && d > 0.0)
    {
        return Err(CliError::input(format!(
            "error: --lid-depth {d}: must be a positive number (m)"
        )));
    }
    if !(args.knuckle_angle > 0.0 && args.knuckle_angle < 90.0) {
        return Err(CliError::input(format!(
            "error: --knuckle-angle {}: must be above 0 and below 90 degrees",
            args.knuckle_angle
        )));
    }

    let file = args.deck.model.display();
    let (ship, balanced) = floated(args, cli, selection)?;
    let surface = &ship.surface;
    let mut err = std::io::stderr().lock();
    let options = MeshOptions {
        size,
        sections: args.sections,
        lid: args.lid,
        lid_depth_m: args.lid_depth,
        knuckle_angle_deg: args.knuckle_angle,
        symmetry,
        above_waterline: args.above_waterline,
        smooth: args.smooth,
        max_volume_error_rel: args.max_volume_error,
    };
    let result = build_mesh(surface, &balanced.position, &options)
        .map_err(|e| CliError::input(format!("error: {file}: mesh: {e}")))?;
    let title = format!(
        "seaload mesh of {}: earth frame, z = 0 calm water",
        args.deck
            .model
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    );
    // all files to temporaries first, renamed only when every one is complete
    let mut files: Vec<(&Path, FileWriter)> = Vec::new();
    match out_kind {
        Out::Vtu => files.push((
            output,
            Box::new(|mut w| seaload::report::vtu::write_mesh_vtu(&result.mesh, &mut w)),
        )),
        Out::File(format) => {
            let (title, mesh) = (&title, &result.mesh);
            files.push((
                output,
                Box::new(move |mut w| write_mesh(mesh, format, title, args.water.g, &mut w)),
            ));
            if let Some(lp) = &lid_file {
                let lid = result.mesh.lid_only();
                files.push((
                    lp,
                    Box::new(move |mut w| {
                        write_mesh(
                            &lid,
                            format,
                            &format!("{title} (lid)"),
                            args.water.g,
                            &mut w,
                        )
                    }),
                ));
            }
            if let Some(dp) = &dry_file {
                let dry = result.mesh.dry_only();
                files.push((
                    dp,
                    Box::new(move |mut w| {
                        write_mesh(
                            &dry,
                            format,
                            &format!("{title} (above the waterline)"),
                            args.water.g,
                            &mut w,
                        )
                    }),
                ));
            }
        }
    }
    write_all_atomically(files)?;
    let q = &result.quality;
    if !cli.quiet {
        for w in &q.warnings {
            writeln!(err, "warning: mesh: {w}")?;
        }
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        write_json(
            &mut out,
            &MeshJson {
                quality: q,
                position: result.position,
                output: output.display().to_string(),
                lid_output: lid_file.as_ref().map(|p| p.display().to_string()),
                dry_output: dry_file.as_ref().map(|p| p.display().to_string()),
            },
        )?;
    } else if !cli.quiet {
        writeln!(
            out,
            "{file}: hydro mesh at the balanced position (draft at CG {:.4} m, heel {:.4} deg, \
             trim {:.4} deg) -> {}{}",
            balanced.z_waterline_at_cg,
            balanced.heel_deg,
            balanced.trim_deg,
            output.display(),
            lid_file
                .as_ref()
                .map(|p| format!(", lid -> {}", p.display()))
                .unwrap_or_default()
                + &dry_file
                    .as_ref()
                    .map(|p| format!(", above the waterline -> {}", p.display()))
                    .unwrap_or_default()
        )?;
        out.write_all(q.table().as_bytes())?;
    }
    Ok(Exit::Ok)
}
