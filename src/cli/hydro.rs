//! `seaload hydro MODEL` / `seaload hydro --mesh FILE`: the frequency-domain radiation and
//! diffraction database (DESIGN.md §4), written as a versioned JSON file (`-o`,
//! formats/hydro.md) and optionally exported in WAMIT's `.1`/`.3`/`.4` formats.
//!
//! Two stages: the clap struct holds what was typed; [`resolve`] checks every flag and
//! builds the [`Job`]; [`run`] reads, floats, meshes, solves and writes.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Matrix6, Point3};

use super::hull::{parse_selection, warning_line};
use super::{Cli, CliError, DeckArgs, Exit, write_atomically, write_json};
use seaload::bem::mesh::{BemMesh, Symmetry as BemSymmetry};
use seaload::bem::panel::Panel;
use seaload::bem::results::{HydroResults, Hydrostatics as BemHydrostatics};
use seaload::bem::solve::{BodyDynamics, LinearSolver, SolveOptions, solve};
use seaload::bem::{database, wamit};
use seaload::hull::{Hull, HullOptions, Selection, extract_hull};
use seaload::hydromesh::{
    HydroMesh, MeshOptions, PanelSize, Symmetry as MeshSymmetry, build_mesh, read_mesh,
};
use seaload::hydrostatics::{
    BalanceError, BalanceOptions, FloatingPosition, Surface, TriSurface, balance,
};
use seaload::model::mass::mass_model;
use seaload::transfer::{Transfer, TransferOptions, storage, transfer, write_projection_vtu};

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
    /// Water density (kg/m³).
    #[arg(long, value_name = "KG_M3", default_value_t = 1025.0)]
    rho: f64,
    /// Acceleration of gravity (m/s²).
    #[arg(long, value_name = "M_S2", default_value_t = 9.81)]
    g: f64,
    /// Water depth (m) or `infinite` (the default). The body must lie above the sea bed;
    /// with a depth, --omega 0 is not available.
    #[arg(long, value_name = "M")]
    depth: Option<String>,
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
    json: bool,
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
}

/// `--solver`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum SolverArg {
    /// GMRES on large systems, LU as fallback and below.
    Auto,
    /// Always the dense LU.
    Lu,
}

/// What to solve, every flag checked.
struct Job {
    source: Source,
    omegas: Vec<f64>,
    headings_deg: Vec<f64>,
    rho: f64,
    g: f64,
    rotation_center: Option<Point3<f64>>,
    /// Water depth (m), `None` for deep water.
    depth: Option<f64>,
    lid: bool,
    symmetry: bool,
    linear_solver: LinearSolver,
    output: Option<PathBuf>,
    wamit: Option<(PathBuf, f64)>,
    transfer: Option<TransferJob>,
    gauss: usize,
}

/// What to do with the transfer.
struct TransferJob {
    output: Option<PathBuf>,
    precision: storage::Precision,
    vtu: Option<PathBuf>,
}

enum Source {
    Model {
        deck: DeckArgs,
        selection: Selection,
        size: PanelSize,
    },
    Mesh(PathBuf),
}

fn bad(flag: &str, value: &str, why: &str) -> CliError {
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

fn resolve(args: &HydroArgs) -> Result<Job, CliError> {
    for (flag, value) in [("--rho", args.rho), ("--g", args.g)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(bad(flag, &value.to_string(), "must be a positive number"));
        }
    }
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
            let w_max = omegas.iter().copied().fold(0.0, f64::max);
            let size = match (args.panels, args.omega_max) {
                (Some(0), _) => return Err(bad("--panels", "0", "must be at least 1")),
                (Some(n), _) => PanelSize::Panels(n),
                (None, Some(w)) if w.is_finite() && w > 0.0 => PanelSize::OmegaMax {
                    omega_rad_s: w,
                    g_m_s2: args.g,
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
                    g_m_s2: args.g,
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
        rho: args.rho,
        g: args.g,
        rotation_center,
        depth,
        lid,
        symmetry,
        linear_solver,
        output: args.output.clone(),
        wamit,
        transfer,
        gauss: args.gauss,
    })
}

/// Hull panels (normals out of the body) and lid panels (put on z = 0, where the solver's
/// lid rows are exact, see `bem::assembly`; their normals stay down, the solver's
/// orientation).
fn bem_panels(mesh: &HydroMesh, name: &str) -> Result<(Vec<Panel>, Vec<Panel>), CliError> {
    let panel = |corners: Vec<Point3<f64>>, k: usize, what: &str| {
        Panel::new(&corners)
            .map_err(|e| CliError::input(format!("error: {name}: {what} panel {}: {e}", k + 1)))
    };
    let hull = mesh
        .panels
        .iter()
        .enumerate()
        .map(|(k, p)| panel(mesh.corners(p), k, "hull"))
        .collect::<Result<Vec<_>, _>>()?;
    let lid = mesh
        .lid_panels
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let mut c = mesh.corners(p);
            c.iter_mut().for_each(|p| p.z = 0.0);
            panel(c, k, "lid")
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((hull, lid))
}

/// The solver's mesh: a stored half stays a half only with symmetry wanted and the
/// rotation centre on y = 0; a whole mesh is searched for symmetry under the same
/// conditions.
pub(super) fn bem_mesh(
    mesh: &HydroMesh,
    name: &str,
    symmetry: bool,
    center: &Point3<f64>,
) -> Result<BemMesh, CliError> {
    let (hull, lid) = bem_panels(mesh, name)?;
    let use_symmetry = symmetry && center.y == 0.0;
    let m = BemMesh {
        hull,
        lid,
        symmetry: if mesh.symmetric_y {
            BemSymmetry::PortStarboard
        } else {
            BemSymmetry::None
        },
    };
    Ok(match (mesh.symmetric_y, use_symmetry) {
        (true, true) => m,
        (true, false) => m.to_full(),
        (false, true) => {
            let scale = mesh
                .vertices_earth
                .iter()
                .map(|p| p.coords.norm())
                .fold(1.0, f64::max);
            m.detect_symmetry(1e-9 * scale)
        }
        (false, false) => m,
    })
}

/// `diag(R, R) · M · diag(R, R)ᵀ`: a 6×6 matrix in model axes turned into earth axes.
pub(super) fn rotate6(m: &Matrix6<f64>, r: &Matrix3<f64>) -> Matrix6<f64> {
    let mut t = Matrix6::zeros();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
    t.fixed_view_mut::<3, 3>(3, 3).copy_from(r);
    t * m * t.transpose()
}

pub(super) fn to_array(m: &Matrix6<f64>) -> [[f64; 6]; 6] {
    let mut a = [[0.0; 6]; 6];
    for (i, row) in a.iter_mut().enumerate() {
        for (j, c) in row.iter_mut().enumerate() {
            *c = m[(i, j)];
        }
    }
    a
}

struct Prepared {
    mesh: BemMesh,
    /// A model's hull and balanced position (for the transfer).
    fem: Option<(Hull, FloatingPosition)>,
    center: Point3<f64>,
    dynamics: Option<BodyDynamics>,
    name: String,
    notes: Vec<String>,
}

fn prepare_model(
    deck: &DeckArgs,
    selection: Selection,
    size: PanelSize,
    job: &Job,
    quiet: bool,
) -> Result<Prepared, CliError> {
    let model = deck.read()?;
    let file = deck.model.display().to_string();
    let hull = extract_hull(
        &model,
        &HullOptions {
            selection,
            quad_order: job.gauss,
            tri_points: [1, 3, 6, 7, 7][job.gauss.clamp(1, 5) - 1],
        },
    )
    .map_err(|e| CliError::input(format!("error: {file}: {e}")))?;
    let mass_model =
        mass_model(&model).map_err(|e| CliError::input(format!("error: {file}: {e}")))?;
    let mass = mass_model.properties();
    let surface = Surface::from_hull(&hull)
        .and_then(|s| TriSurface::new(&s))
        .map_err(|e| CliError::input(format!("error: {file}: outer shell: {e}")))?;
    let mut notes = Vec::new();
    if !quiet {
        for w in &hull.warnings {
            notes.push(format!(
                "outer shell: {}",
                warning_line(w.kind.name(), &w.message, &w.element_ids)
            ));
        }
    }
    let balanced = balance(
        &surface,
        &mass,
        &BalanceOptions {
            rho_water_kg_m3: job.rho,
            g_m_s2: job.g,
            ..BalanceOptions::default()
        },
    )
    .map_err(|e| {
        let exit = match e {
            BalanceError::BadInput { .. } => Exit::BadInput,
            _ => Exit::CheckFailed,
        };
        CliError::new(format!("error: {file}: balance: {e}"), exit)
    })?;
    let built = build_mesh(
        &surface,
        &balanced.position,
        &MeshOptions {
            size,
            sections: None,
            lid: job.lid,
            lid_depth_m: None,
            knuckle_angle_deg: 5.0,
            symmetry: if job.symmetry {
                MeshSymmetry::Auto
            } else {
                MeshSymmetry::None
            },
            ..MeshOptions::default()
        },
    )
    .map_err(|e| CliError::input(format!("error: {file}: mesh: {e}")))?;
    for w in &built.quality.warnings {
        notes.push(format!("mesh: {w}"));
    }
    let position = balanced.position;
    let mut cg_earth = position.to_earth(&mass.cg_model);
    // a half mesh is only built for an upright, symmetric ship: its CG is on y = 0 up to
    // round-off, which the symmetric solve needs exactly
    if built.mesh.symmetric_y && cg_earth.y.abs() <= 1e-9 * cg_earth.coords.norm().max(1.0) {
        cg_earth.y = 0.0;
    }
    let center = job.rotation_center.unwrap_or(cg_earth);
    if center != cg_earth {
        // the stiffness from the balance is about the CG: RAOs about another point would
        // need it moved, which is not done here
        return Err(bad(
            "--rotation-center",
            &format!("{},{},{}", center.x, center.y, center.z),
            "for a model the rotation centre is its CG (moving the hydrostatic stiffness \
             is not implemented); leave the flag out",
        ));
    }
    let rotation = position.rotation();
    let mass_earth = rotate6(
        &mass_model.rigid_body_matrix(mass.cg_model),
        rotation.matrix(),
    );
    let h = &balanced.hydrostatics;
    let hydrostatics = BemHydrostatics {
        volume: h.volume_m3,
        cob: h.cob_earth.coords.into(),
        waterplane_area: h.waterplane_area_m2,
        stiffness: balanced.hydrostatic_stiffness,
    };
    let mesh = bem_mesh(&built.mesh, &file, job.symmetry, &center)?;
    Ok(Prepared {
        mesh,
        fem: Some((hull, position)),
        center,
        dynamics: Some(BodyDynamics {
            mass_matrix: to_array(&mass_earth),
            stiffness: balanced.hydrostatic_stiffness,
            external_damping: [[0.0; 6]; 6],
            hydrostatics: Some(hydrostatics),
        }),
        name: file,
        notes,
    })
}

fn lid_sibling(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path
        .extension()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!("{stem}_lid.{ext}"))
}

fn prepare_mesh(path: &Path, job: &Job) -> Result<Prepared, CliError> {
    let name = path.display().to_string();
    let mut mesh = read_mesh(path).map_err(|e| CliError::input(format!("error: {e}")))?;
    let mut notes = Vec::new();
    if !job.lid {
        mesh.lid_panels.clear();
    } else {
        let sibling = lid_sibling(path);
        if mesh.lid_panels.is_empty() && sibling.is_file() {
            let lid = read_mesh(&sibling).map_err(|e| CliError::input(format!("error: {e}")))?;
            if lid.symmetric_y != mesh.symmetric_y {
                return Err(CliError::input(format!(
                    "error: {}: the lid's symmetry (ISY) differs from {name}'s",
                    sibling.display()
                )));
            }
            let offset = mesh.vertices_earth.len() as u32;
            mesh.vertices_earth.extend(lid.vertices_earth);
            mesh.lid_panels
                .extend(lid.panels.iter().map(|p| p.map(|i| i + offset)));
            notes.push(format!(
                "lid: {} panels from {}",
                lid.panels.len(),
                sibling.display()
            ));
        }
    }
    let center = job.rotation_center.unwrap_or_else(Point3::origin);
    let bem = bem_mesh(&mesh, &name, job.symmetry, &center)?;
    Ok(Prepared {
        mesh: bem,
        fem: None,
        center,
        dynamics: None,
        name,
        notes,
    })
}

pub(super) fn progress_reporter(show: bool) -> Option<indicatif::ProgressBar> {
    if !show || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg} [{bar:30}] {pos}/{len} problems, {elapsed} (eta {eta})",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar.set_message("hydro: solving");
    Some(bar)
}

/// Runs `hydro`.
pub fn run(args: &HydroArgs, cli: &Cli) -> Result<Exit, CliError> {
    let job = resolve(args)?;
    let prepared = match &job.source {
        Source::Model {
            deck,
            selection,
            size,
        } => prepare_model(deck, selection.clone(), *size, &job, cli.quiet)?,
        Source::Mesh(path) => prepare_mesh(path, &job)?,
    };
    let mut err = std::io::stderr().lock();
    if !cli.quiet {
        for n in &prepared.notes {
            writeln!(err, "warning: {n}")?;
        }
    }
    drop(err);
    let options = SolveOptions {
        rho: job.rho,
        g: job.g,
        rotation_center: prepared.center,
        omegas: job.omegas.clone(),
        headings_deg: job.headings_deg.clone(),
        threads: cli.threads.unwrap_or(0),
        depth: job.depth,
        linear_solver: job.linear_solver,
        ..SolveOptions::default()
    };
    let bar = progress_reporter(!cli.quiet && !cli.no_progress);
    let report = |done: usize, total: usize| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    };
    let started = std::time::Instant::now();
    let solution = solve(
        &prepared.mesh,
        &options,
        prepared.dynamics.as_ref(),
        &report,
    )
    .map_err(|e| CliError::input(format!("error: {}: solve: {e}", prepared.name)))?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let elapsed = started.elapsed().as_secs_f64();
    let mut err = std::io::stderr().lock();
    if !cli.quiet {
        for w in &solution.warnings {
            writeln!(err, "warning: hydro: {w}")?;
        }
    }
    if cli.verbose > 0 && !cli.quiet {
        let s = &solution.linear_solves;
        writeln!(
            err,
            "hydro: linear solves: {} by GMRES ({}–{} iterations), {} by LU ({} after GMRES gave up)",
            s.gmres, s.gmres_iterations.0, s.gmres_iterations.1, s.lu, s.gmres_fallbacks
        )?;
    }
    drop(err);
    let transferred = match (&job.transfer, &prepared.fem) {
        (Some(tj), Some((hull, position))) => {
            let bar = progress_reporter(!cli.quiet && !cli.no_progress);
            if let Some(b) = &bar {
                b.set_message("transfer: faces");
            }
            let report = |done: usize, total: usize| {
                if let Some(b) = &bar {
                    b.set_length(total as u64);
                    b.set_position(done as u64);
                }
            };
            let started = std::time::Instant::now();
            let t = transfer(
                hull,
                position,
                &prepared.mesh,
                &solution,
                &TransferOptions {
                    threads: cli.threads.unwrap_or(0),
                    ..TransferOptions::default()
                },
                &report,
            )
            .map_err(|e| CliError::input(format!("error: {}: transfer: {e}", prepared.name)))?;
            if let Some(b) = &bar {
                b.finish_and_clear();
            }
            let seconds = started.elapsed().as_secs_f64();
            if let Some(path) = &tj.output {
                write_atomically(path, |w| {
                    storage::write(&t.nodal, tj.precision, w).map_err(std::io::Error::other)
                })?;
            }
            if let Some(path) = &tj.vtu {
                write_atomically(path, |w| write_projection_vtu(&t.points, w))?;
            }
            Some((t, seconds))
        }
        _ => None,
    };
    let results = &solution.results;
    if let Some(path) = &job.output {
        write_atomically(path, |w| database::write(results, w))?;
    }
    if let Some((prefix, ulen)) = &job.wamit {
        let [p1, p3, p4] = wamit::paths(prefix);
        write_atomically(&p1, |w| wamit::write_1(results, *ulen, w))?;
        write_atomically(&p3, |w| wamit::write_3(results, *ulen, w))?;
        if results.rao.is_some() {
            write_atomically(&p4, |w| wamit::write_4(results, *ulen, w))?;
        }
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        write_json(&mut out, results)?;
    } else if !cli.quiet {
        summary(&mut out, &prepared.name, results, &job, elapsed)?;
        if let (Some((t, seconds)), Some(tj)) = (&transferred, &job.transfer) {
            transfer_summary(&mut out, t, tj, *seconds)?;
        }
    }
    Ok(Exit::Ok)
}

fn transfer_summary(
    out: &mut impl Write,
    t: &Transfer,
    tj: &TransferJob,
    seconds: f64,
) -> Result<(), CliError> {
    let p = &t.projection;
    writeln!(
        out,
        "transfer: {} wetted of {} Gauss points on {} elements, {} nodes, {seconds:.1} s",
        p.wetted,
        p.gauss_points,
        t.wetted_faces,
        t.nodal.nodes.len()
    )?;
    writeln!(
        out,
        "projection out of the hydro mesh: {} points moved, max {:.3e} m, mean {:.3e} m (over moved), {:.3e} m (over wetted)",
        p.moved, p.max_m, p.mean_moved_m, p.mean_wetted_m
    )?;
    writeln!(
        out,
        "nodal coefficients: {:.1} MB in memory, {:.1} MB on file ({:?})",
        t.nodal.memory_bytes() as f64 / 1e6,
        storage::file_size(&t.nodal, tj.precision) as f64 / 1e6,
        tj.precision
    )?;
    writeln!(
        out,
        "{:>8} {:>12} {:>12} {:>10}   struct (FEM mesh) vs hydro (panel mesh), over all ω and headings",
        "coef", "|hydro| max", "|diff| max", "rel"
    )?;
    for r in t.comparison() {
        writeln!(
            out,
            "{:>8} {:>12.4e} {:>12.4e} {:>10.2e}{}",
            r.name,
            r.scale,
            r.max_diff,
            r.rel,
            if r.significant {
                ""
            } else {
                "   (negligible term)"
            }
        )?;
    }
    if let Some(path) = &tj.output {
        writeln!(out, "nodal coefficients -> {}", path.display())?;
    }
    if let Some(path) = &tj.vtu {
        writeln!(out, "projection -> {}", path.display())?;
    }
    Ok(())
}

fn summary(
    out: &mut impl Write,
    name: &str,
    r: &HydroResults,
    job: &Job,
    seconds: f64,
) -> Result<(), CliError> {
    writeln!(
        out,
        "{name}: {} hull panels{}{}, {} frequencies × {} headings, rotation centre ({:.4}, {:.4}, {:.4}) m, {seconds:.1} s",
        r.panels,
        if r.lid_panels > 0 {
            format!(" + {} lid", r.lid_panels)
        } else {
            String::new()
        },
        if r.symmetry { ", symmetric" } else { "" },
        r.omega.len(),
        r.heading_deg.len(),
        r.rotation_center[0],
        r.rotation_center[1],
        r.rotation_center[2],
    )?;
    writeln!(
        out,
        "{:>10} {:>12} {:>12} {:>12} {:>12}",
        "omega", "A33", "B33", "A55", "B55"
    )?;
    for (w, omega) in r.omega.iter().enumerate() {
        writeln!(
            out,
            "{omega:>10.4} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}",
            r.added_mass[w][2][2], r.damping[w][2][2], r.added_mass[w][4][4], r.damping[w][4][4]
        )?;
    }
    if let Some(p) = &job.output {
        writeln!(out, "database -> {}", p.display())?;
    }
    if let Some((prefix, ulen)) = &job.wamit {
        writeln!(
            out,
            "WAMIT (ULEN {ulen} m) -> {}.1, .3{}",
            prefix.display(),
            if r.rao.is_some() { ", .4" } else { "" }
        )?;
    }
    Ok(())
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
