//! The arguments of `seaload hydro`: what was typed ([`HydroArgs`]) and the job it
//! makes once every flag is checked ([`resolve`]).

use std::path::{Path, PathBuf};

use nalgebra::Point3;

use super::super::hull::parse_selection;
use super::super::{CliError, DeckArgs, MassArgs, WaterArgs};
use seaload::bem::solve::LinearSolver;
use seaload::bem::wamit;
use seaload::hull::Selection;
use seaload::hydromesh::PanelSize;
use seaload::transfer::storage;

/// Arguments of `hydro`.
#[derive(Debug, clap::Args)]
pub struct HydroArgs {
    /// The deck (Nastran or Abaqus): floated with its own masses, meshed at the balanced
    /// position and solved about its CG, with RAOs. Or give `--mesh`.
    #[arg(
        value_name = "MODEL",
        required_unless_present = "mesh",
        conflicts_with = "mesh"
    )]
    model: Option<PathBuf>,
    /// A panel mesh instead of a model: .gdf (WAMIT low order), .dat (Nemoh) or .stl,
    /// in the earth frame (z = 0 the calm water). No RAOs (no mass).
    #[arg(long, value_name = "FILE")]
    mesh: Option<PathBuf>,
    /// Angular frequencies (rad/s): a list `0.2,0.5,1.0`, a range with a step
    /// `0.2:2.0:0.1`, or a range with a count `0.2:2.0:40` (an integer third field). 0 is
    /// the ω → 0 limit.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    omega: String,
    /// Wave headings (degrees, direction of propagation from +x towards +y; 180 = head
    /// seas): a list or a range as for --omega.
    #[arg(
        long,
        value_name = "LIST",
        default_value = "180",
        allow_hyphen_values = true
    )]
    heading: String,
    #[command(flatten)]
    water: WaterArgs,
    #[command(flatten)]
    mass: MassArgs,
    /// Water depth (m) or `infinite` (the default). The body must lie above the sea bed;
    /// with a depth, --omega 0 is not available.
    #[arg(long, value_name = "M")]
    depth: Option<String>,
    /// Forward speed (m/s) along +x, the encounter-frequency approach: coefficients at
    /// each (omega, heading) pair's encounter frequency omega - k U cos(beta). Default 0.
    #[arg(
        long,
        value_name = "M/S",
        conflicts_with = "speed_kn",
        allow_hyphen_values = true
    )]
    speed: Option<f64>,
    /// Forward speed in knots (1 kn = 1852/3600 m/s), instead of --speed.
    #[arg(long, value_name = "KN", allow_hyphen_values = true)]
    speed_kn: Option<f64>,
    /// At speed with one heading: solve the radiation at each frequency's encounter
    /// frequency, one solve per frequency instead of two (the database's
    /// `radiation_omega`, version 3; as `seaload run` solves). Ignored where the
    /// encounter frequencies do not increase along --omega (following seas past
    /// omega = g/(2U cos beta)) or with several headings.
    #[arg(long)]
    encounter_grid: bool,
    /// Rotation centre `x,y,z` (m, earth frame) of the modes, moments and RAOs. Default:
    /// the CG for a model, the origin for a mesh.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    rotation_center: Option<String>,
    /// Lid on the interior waterplane against irregular frequencies: `auto` (a model's
    /// mesh gets one; a mesh file uses FILE_lid.EXT next to it, or its STL solid "lid",
    /// when present) or `none`.
    #[arg(long, value_name = "MODE", default_value = "auto")]
    lid: String,
    /// Port/starboard symmetry: `auto` (used when the mesh is symmetric and the
    /// rotation centre lies on y = 0) or `none` (also `off`).
    #[arg(long, value_name = "MODE", default_value = "auto")]
    symmetry: String,
    /// Linear solver of the BEM systems: `auto` (GMRES on systems of 1000 unknowns or
    /// more without lid, to the same 1e-10 residual, with the LU as fallback; the LU
    /// otherwise) or `lu` (always the dense LU).
    #[arg(long, value_name = "SOLVER", value_enum, default_value_t = SolverArg::Auto)]
    solver: SolverArg,
    /// Model only: about this many hull panels (default: sized for the highest --omega,
    /// λ/8, or 2000 when that is 0).
    #[arg(long, value_name = "N", conflicts_with = "omega_max")]
    panels: Option<usize>,
    /// Model only: size the panels for waves up to this frequency (rad/s; default the
    /// highest --omega).
    #[arg(long, value_name = "W")]
    omega_max: Option<f64>,
    /// Model only: the outer shell, `auto`, `pid:1,2,5-9` or `set:NAME`.
    #[arg(long, value_name = "SEL", default_value = "auto")]
    select: String,
    /// Model only: the deck's unit system (m-kg-s, mm-t-s, mm-kg-s, m-t-s, in-lbf-s).
    #[arg(long, value_name = "U", default_value = "m-kg-s")]
    units: String,
    /// The database file (JSON, e.g. ship.hydro.json; formats/hydro.md).
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Also export WAMIT's PREFIX.1, PREFIX.3 and PREFIX.4 (.4 for a model only).
    #[arg(long, value_name = "PREFIX")]
    wamit: Option<PathBuf>,
    /// WAMIT's length scale ULEN (m) for the non-dimensional export.
    #[arg(long, value_name = "M", default_value_t = 1.0, requires = "wamit")]
    wamit_ulen: f64,
    /// Print the whole database as JSON (SI units) on stdout.
    #[arg(long)]
    pub(super) json: bool,
    /// Model only: also transfer the pressures to the FEM mesh (issue 8): nodal force
    /// coefficients at the wetted nodes and the rigid-body coefficients integrated over
    /// the FEM mesh, compared with the hydro mesh's in the summary.
    #[arg(long, conflicts_with = "mesh")]
    transfer: bool,
    /// The nodal coefficients file (binary, formats/transfer.md). Default with --output
    /// OUT: OUT with the extension `.transfer.bin`.
    #[arg(long, value_name = "FILE", requires = "transfer")]
    transfer_output: Option<PathBuf>,
    /// Store the nodal coefficients in f64 (bit-exact) instead of f32 (half the size).
    #[arg(long, requires = "transfer")]
    transfer_f64: bool,
    /// Write the wetted Gauss points and their projection out of the hydro mesh (`moved`
    /// vectors) as a ParaView file.
    #[arg(long, value_name = "FILE.vtu", requires = "transfer")]
    transfer_vtu: Option<PathBuf>,
    /// Model only: Gauss points per direction on quadrilaterals (1 to 5; triangles get
    /// 1, 3, 6, 7, 7 points) for the transfer.
    #[arg(long, value_name = "N", default_value_t = 2)]
    gauss: usize,
    /// Model only: largest relative difference of the mesh's volume from the FEM hull's
    /// that is accepted (a mesh further off is refused; `inf` accepts any).
    #[arg(long, value_name = "REL", default_value_t = 0.01)]
    max_volume_error: f64,
}

/// `--solver`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(super) enum SolverArg {
    /// GMRES on large systems, LU as fallback and below.
    Auto,
    /// Always the dense LU.
    Lu,
}

/// What to solve, every flag checked.
pub(super) struct Job {
    pub(super) source: Source,
    pub(super) omegas: Vec<f64>,
    pub(super) headings_deg: Vec<f64>,
    pub(super) rho: f64,
    pub(super) g: f64,
    pub(super) rotation_center: Option<Point3<f64>>,
    /// Water depth (m), `None` for deep water.
    pub(super) depth: Option<f64>,
    /// Forward speed (m/s), 0 by default.
    pub(super) speed_m_s: f64,
    /// Radiation at the pairs' encounter frequencies where possible (`--encounter-grid`).
    pub(super) encounter_grid: bool,
    pub(super) lid: bool,
    pub(super) symmetry: bool,
    pub(super) linear_solver: LinearSolver,
    pub(super) output: Option<PathBuf>,
    pub(super) wamit: Option<(PathBuf, f64)>,
    pub(super) transfer: Option<TransferJob>,
    pub(super) gauss: usize,
    pub(super) max_volume_error: f64,
}

/// What to do with the transfer.
pub(super) struct TransferJob {
    pub(super) output: Option<PathBuf>,
    pub(super) precision: storage::Precision,
    pub(super) vtu: Option<PathBuf>,
}

pub(super) enum Source {
    Model {
        deck: DeckArgs,
        selection: Selection,
        size: PanelSize,
        /// `--allow-unread-mass`.
        mass: MassArgs,
    },
    Mesh(PathBuf),
}

pub(super) fn bad(flag: &str, value: &str, why: &str) -> CliError {
    CliError::input(format!("error: {flag} {value}: {why}"))
}

/// Parses `a,b,c`, `min:max:step` or `min:max:count` (an integer count ≥ 2).
fn parse_list(flag: &str, s: &str) -> Result<Vec<f64>, CliError> {
    let number = |t: &str| -> Result<f64, CliError> {
        let x: f64 = t
            .trim()
            .parse()
            .map_err(|_| bad(flag, s, &format!("\"{}\" is not a number", t.trim())))?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(bad(flag, s, "values must be finite"))
        }
    };
    if s.contains(':') {
        let parts: Vec<&str> = s.split(':').collect();
        if parts.len() != 3 {
            return Err(bad(flag, s, "a range is MIN:MAX:STEP or MIN:MAX:COUNT"));
        }
        let (lo, hi) = (number(parts[0])?, number(parts[1])?);
        if hi < lo {
            return Err(bad(flag, s, "the range's MAX is below its MIN"));
        }
        let third = parts[2].trim();
        let is_count = !third.is_empty() && third.bytes().all(|b| b.is_ascii_digit());
        if is_count {
            let n: usize = third
                .parse()
                .map_err(|_| bad(flag, s, "COUNT is too large"))?;
            if !(2..=100_000).contains(&n) {
                return Err(bad(
                    flag,
                    s,
                    "COUNT must be 2 to 100000 (for a step write it with a decimal point, e.g. 1.0)",
                ));
            }
            return Ok((0..n)
                .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
                .collect());
        }
        let step = number(third)?;
        if step <= 0.0 {
            return Err(bad(flag, s, "STEP must be positive"));
        }
        let count = ((hi - lo) / step + 1e-9).floor();
        if count > 100_000.0 {
            return Err(bad(flag, s, "more than 100000 values"));
        }
        return Ok((0..=count as usize).map(|i| lo + step * i as f64).collect());
    }
    let v: Vec<f64> = s.split(',').map(number).collect::<Result<_, _>>()?;
    Ok(v)
}

fn parse_point(flag: &str, s: &str) -> Result<Point3<f64>, CliError> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad(flag, s, "expected three numbers x,y,z (m)"))?;
    if v.len() != 3 || v.iter().any(|x| !x.is_finite()) {
        return Err(bad(flag, s, "expected three finite numbers x,y,z (m)"));
    }
    Ok(Point3::new(v[0], v[1], v[2]))
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

pub(super) fn resolve(args: &HydroArgs) -> Result<Job, CliError> {
    args.water.check()?;
    let omegas = parse_list("--omega", &args.omega)?;
    if let Some(w) = omegas.iter().find(|w| **w < 0.0) {
        return Err(bad(
            "--omega",
            &args.omega,
            &format!("{w} is negative (rad/s, 0 for the ω → 0 limit)"),
        ));
    }
    let headings_deg = parse_list("--heading", &args.heading)?;
    let depth = match &args.depth {
        Some(d) if !d.eq_ignore_ascii_case("infinite") => {
            let h: f64 = d
                .parse()
                .map_err(|_| bad("--depth", d, "expected a depth in metres or `infinite`"))?;
            if !(h.is_finite() && h > 0.0) {
                return Err(bad("--depth", d, "must be a positive depth in metres"));
            }
            if omegas.contains(&0.0) {
                return Err(bad(
                    "--depth",
                    d,
                    "the ω → 0 limit (--omega 0) is not available in finite depth",
                ));
            }
            Some(h)
        }
        _ => None,
    };
    let speed_m_s = match (args.speed, args.speed_kn) {
        (Some(u), _) => (u, "--speed", u),
        (None, Some(kn)) => (kn * seaload::units::KNOT_M_S, "--speed-kn", kn),
        (None, None) => (0.0, "--speed", 0.0),
    };
    let (speed_m_s, speed_flag, speed_given) = speed_m_s;
    if !(speed_m_s.is_finite() && speed_m_s >= 0.0) {
        return Err(bad(
            speed_flag,
            &speed_given.to_string(),
            "must be a speed >= 0 (the ship moves along +x)",
        ));
    }
    if speed_m_s > 0.0 {
        let refuse = |why: &str| Err(bad(speed_flag, &speed_given.to_string(), why));
        if omegas.contains(&0.0) {
            return refuse("the ω → 0 limit (--omega 0) is zero-speed only");
        }
        if args.wamit.is_some() {
            return refuse(
                "WAMIT's .1 layout has one radiation matrix per period and no place for the coefficients at each heading's encounter frequency: leave out --wamit at speed",
            );
        }
    }
    let rotation_center = args
        .rotation_center
        .as_deref()
        .map(|s| parse_point("--rotation-center", s))
        .transpose()?;
    let lid = match args.lid.as_str() {
        "auto" => true,
        "none" | "off" => false,
        other => return Err(bad("--lid", other, "use auto or none")),
    };
    let symmetry = match args.symmetry.as_str() {
        "auto" => true,
        "none" | "off" => false,
        other => return Err(bad("--symmetry", other, "use auto or none")),
    };
    let linear_solver = match args.solver {
        SolverArg::Auto => LinearSolver::Auto,
        SolverArg::Lu => LinearSolver::Lu,
    };
    if !(args.wamit_ulen.is_finite() && args.wamit_ulen > 0.0) {
        return Err(bad(
            "--wamit-ulen",
            &args.wamit_ulen.to_string(),
            "must be a positive length (m)",
        ));
    }
    let source = match (&args.model, &args.mesh) {
        (Some(model), _) => {
            let selection = parse_selection(&args.select)
                .map_err(|e| CliError::input(format!("error: --select: {e}")))?;
            // the panels resolve the waves of the Green function: at speed those of the
            // highest encounter frequency (deep water)
            let w_max = omegas
                .iter()
                .flat_map(|&w| {
                    headings_deg.iter().map(move |&b| {
                        let k = w * w / args.water.g;
                        seaload::bem::solve::encounter_omega(w, k, speed_m_s, b.to_radians())
                            .abs()
                            .max(w)
                    })
                })
                .fold(0.0, f64::max);
            let size = match (args.panels, args.omega_max) {
                (Some(0), _) => return Err(bad("--panels", "0", "must be at least 1")),
                (Some(n), _) => PanelSize::Panels(n),
                (None, Some(w)) if w.is_finite() && w > 0.0 => PanelSize::OmegaMax {
                    omega_rad_s: w,
                    g_m_s2: args.water.g,
                },
                (None, Some(w)) => {
                    return Err(bad(
                        "--omega-max",
                        &w.to_string(),
                        "must be a positive number (rad/s)",
                    ));
                }
                (None, None) if w_max > 0.0 => PanelSize::OmegaMax {
                    omega_rad_s: w_max,
                    g_m_s2: args.water.g,
                },
                (None, None) => PanelSize::Panels(2000),
            };
            Source::Model {
                deck: DeckArgs {
                    model: model.clone(),
                    units: args.units.clone(),
                    partial: false,
                },
                selection,
                size,
                mass: args.mass,
            }
        }
        (None, Some(mesh)) => {
            if args.panels.is_some() || args.omega_max.is_some() {
                return Err(CliError::input(
                    "error: --panels and --omega-max size a model's mesh; a --mesh file is used as it is",
                ));
            }
            Source::Mesh(mesh.clone())
        }
        (None, None) => return Err(CliError::input("error: give a MODEL or --mesh FILE")),
    };
    let input = match &source {
        Source::Model { deck, .. } => deck.model.clone(),
        Source::Mesh(p) => p.clone(),
    };
    let wamit = args.wamit.clone().map(|p| (p, args.wamit_ulen));
    if !(1..=5).contains(&args.gauss) {
        return Err(bad("--gauss", &args.gauss.to_string(), "use 1 to 5"));
    }
    let transfer = args.transfer.then(|| TransferJob {
        output: args.transfer_output.clone().or_else(|| {
            args.output
                .as_ref()
                .map(|o| o.with_extension("transfer.bin"))
        }),
        precision: if args.transfer_f64 {
            storage::Precision::F64
        } else {
            storage::Precision::F32
        },
        vtu: args.transfer_vtu.clone(),
    });
    let mut outputs: Vec<PathBuf> = args.output.iter().cloned().collect();
    if let Some(t) = &transfer {
        outputs.extend(t.output.iter().cloned());
        outputs.extend(t.vtu.iter().cloned());
    }
    if let Some((prefix, _)) = &wamit {
        outputs.extend(wamit::paths(prefix));
    }
    for p in &outputs {
        if same_file(p, &input) {
            return Err(CliError::input(format!(
                "error: {}: refusing to overwrite the input",
                p.display()
            )));
        }
    }
    Ok(Job {
        source,
        omegas,
        headings_deg,
        rho: args.water.rho,
        g: args.water.g,
        rotation_center,
        depth,
        speed_m_s,
        encounter_grid: args.encounter_grid,
        lid,
        symmetry,
        linear_solver,
        output: args.output.clone(),
        wamit,
        transfer,
        gauss: args.gauss,
        max_volume_error: args.max_volume_error,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_and_ranges() {
        assert_eq!(parse_list("--omega", "0.5,1").unwrap(), vec![0.5, 1.0]);
        let v = parse_list("--omega", "0.2:2.0:0.2").unwrap();
        assert_eq!(v.len(), 10);
        assert!((v[9] - 2.0).abs() < 1e-12);
        let v = parse_list("--omega", "0.2:2.0:4").unwrap();
        assert_eq!(v.len(), 4);
        for (a, b) in v.iter().zip([0.2, 0.8, 1.4, 2.0]) {
            assert!((a - b).abs() < 1e-12, "{a} {b}");
        }
        for bad in ["", "a", "1:0:0.1", "0:1:1", "0:1:-0.1", "0:1", "inf"] {
            let e = parse_list("--omega", bad).unwrap_err().to_string();
            assert!(e.contains("--omega"), "{bad}: {e}");
        }
    }
}
