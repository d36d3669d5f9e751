//! The run summary (`summary.json`, formats/run.md): one typed member per completed
//! stage, with frame- and unit-named fields, serialised with the documented keys.
//!
//! The file is written with its keys in alphabetical order at every level (it goes
//! through [`serde_json::Value`], whose maps are sorted), so that it is the same bytes
//! for the same inputs whatever the order of the fields here.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::config::RunConfig;
use crate::hydrostatics::BalanceResult;
use crate::model::Id;

/// A warning as the summary shows it: its kind and message (the ids it is about are in
/// [`super::Warning`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WarningFigure {
    /// Machine-readable kind.
    pub kind: String,
    /// The message.
    pub message: String,
}

impl From<&super::Warning> for WarningFigure {
    fn from(w: &super::Warning) -> Self {
        WarningFigure {
            kind: w.kind.clone(),
            message: w.message.clone(),
        }
    }
}

/// Where the run stands.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// Stages remain.
    Running,
    /// Every stage asked for is done and the check (if run) passed.
    Complete,
    /// A stage failed, or the check did not pass.
    Failed {
        /// The stage's name.
        stage: String,
        /// Why.
        message: String,
    },
}

impl Serialize for Status {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        match self {
            Status::Running => s.serialize_str("running"),
            Status::Complete => s.serialize_str("complete"),
            Status::Failed { stage, message } => {
                let mut m = s.serialize_map(Some(2))?;
                m.serialize_entry("failed_stage", stage)?;
                m.serialize_entry("message", message)?;
                m.end()
            }
        }
    }
}

/// Wall-clock times (s).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Timings {
    /// Per stage, and the simulation speeds (`timedomain LABEL (x real time)`).
    pub stages: BTreeMap<String, f64>,
    /// The whole run so far.
    pub total: f64,
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RunSummary {
    /// The version that wrote it.
    pub seaload_version: String,
    /// The configuration as used, every default filled in.
    pub config: RunConfig,
    /// `run`, `simulate` or `loads`: which stages were asked for (`until:STAGE` for
    /// another last stage).
    pub command: String,
    /// Where the run stands.
    pub status: Status,
    /// Wall-clock times.
    pub timings_s: Timings,
    /// Stage `model`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<ModelFigures>,
    /// Stage `balance`: the JSON of `seaload balance`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub balance: Option<BalanceResult>,
    /// Stage `mesh`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh: Option<MeshFigures>,
    /// Stage `hydro`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hydro: Option<HydroFigures>,
    /// Stage `transfer`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transfer: Option<TransferFigures>,
    /// Stage `timedomain`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timedomain: Option<TimeDomainFigures>,
    /// Stage `events`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub events: Option<EventsFigures>,
    /// Stage `loads` (the decks).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub loads: Option<DecksFigures>,
    /// Stage `check`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub check: Option<CheckFigures>,
    /// Stage `plots`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plots: Option<PlotsFigures>,
}

impl RunSummary {
    /// The summary of a run of `config` that has not done a stage yet.
    pub fn new(config: RunConfig, command: String) -> RunSummary {
        RunSummary {
            seaload_version: env!("CARGO_PKG_VERSION").into(),
            config,
            command,
            status: Status::Running,
            timings_s: Timings::default(),
            model: None,
            balance: None,
            mesh: None,
            hydro: None,
            transfer: None,
            timedomain: None,
            events: None,
            loads: None,
            check: None,
            plots: None,
        }
    }

    /// The summary as a JSON value with sorted keys (what `summary.json` holds).
    pub fn to_value(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }

    /// The bytes of `summary.json`: pretty JSON and a final newline.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = serde_json::to_vec_pretty(&self.to_value()).unwrap_or_default();
        out.push(b'\n');
        out
    }
}

/// Stage `model`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelFigures {
    /// `built-in frigate`, or the deck's path as given.
    pub source: String,
    /// Grids.
    pub nodes: usize,
    /// Elements.
    pub elements: usize,
    /// Total mass of the nodal-mass model (kg).
    pub mass_kg: f64,
    /// Its centre of gravity (m, model frame).
    pub cg_model_m: [f64; 3],
    /// The outer shell.
    pub hull: HullFigures,
}

/// The outer shell of stage `model`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HullFigures {
    /// Selected elements.
    pub elements: usize,
    /// Their area (m²).
    pub area_m2: f64,
    /// Their Gauss points.
    pub gauss_points: usize,
    /// Whether the selection is a closed surface.
    pub closed: bool,
    /// Surface problems found.
    pub warnings: Vec<WarningFigure>,
}

/// Stage `mesh`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshFigures {
    /// Wetted hull panels (of the half with symmetry).
    pub panels: usize,
    /// Lid panels.
    pub lid_panels: usize,
    /// Panels above the waterline.
    pub dry_panels: usize,
    /// Whether a half is stored.
    pub symmetric: bool,
    /// Volume the panels enclose with the calm water (m³, whole body).
    pub volume_m3: f64,
    /// Its relative difference from the FEM hull's at the same waterline.
    pub volume_error_rel: f64,
    /// The same for the waterplane area.
    pub waterplane_area_error_rel: f64,
    /// Longest panel edge (m).
    pub max_panel_size_m: f64,
    /// What the mesher warns of.
    pub warnings: Vec<WarningFigure>,
}

/// The cache of stage `hydro`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HydroCacheFigure {
    /// The database's name in the cache.
    pub key: String,
    /// Whether it came from the cache.
    pub hit: bool,
}

/// Stage `hydro`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HydroFigures {
    /// Hull panels of the whole body.
    pub panels: usize,
    /// Lid panels of the whole body.
    pub lid_panels: usize,
    /// Whether port/starboard symmetry was used.
    pub symmetry: bool,
    /// Number of frequencies.
    pub frequencies: usize,
    /// Headings (deg).
    pub headings_deg: Vec<f64>,
    /// Rotation centre (m, earth frame of the balanced position): the CG.
    pub rotation_center_earth_m: [f64; 3],
    /// The cache.
    pub cache: HydroCacheFigure,
    /// The solver's checks.
    pub warnings: Vec<WarningFigure>,
    /// The forward speed of `hydro.json` (kn): `simulation.speed_kn`.
    pub speed_kn: f64,
    /// The same in m/s.
    pub speed_m_s: f64,
    /// The databases of the other speeds of `hydro.speeds_kn`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub other_speeds: Vec<SpeedDatabaseFigure>,
    /// At speed with one heading: the lowest and highest encounter frequency (rad/s) of
    /// the radiation coefficients, which were solved at the waves' own encounter
    /// frequencies (one solve per frequency; the database's `radiation_omega`). Absent
    /// when the radiation is on `hydro.omega` itself.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radiation_omega_rad_s: Option<[f64; 2]>,
}

/// A database of `hydro.speeds_kn` other than the simulation's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedDatabaseFigure {
    /// Its speed (kn).
    pub speed_kn: f64,
    /// Its file, `hydro-<speed>kn.json`.
    pub file: String,
    /// The cache.
    pub cache: HydroCacheFigure,
}

/// Where the Gauss points were moved out of the hydro mesh.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProjectionFigure {
    /// Points moved.
    pub moved: usize,
    /// Longest move (m).
    pub max_m: f64,
    /// Mean move of the moved points (m).
    pub mean_moved_m: f64,
}

/// A row of the struct vs hydro comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComparisonFigure {
    /// `A33`, `Fexc5`, …
    pub coefficient: String,
    /// Largest |hydro|.
    pub scale: f64,
    /// Largest |struct − hydro|.
    pub max_diff: f64,
    /// `max_diff / scale`.
    pub rel: f64,
    /// Whether the term is significant.
    pub significant: bool,
}

/// What a transfer found, kept in the cache beside its coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransferCoreFigures {
    /// Wetted Gauss points.
    pub wetted_points: usize,
    /// Gauss points of the hull.
    pub gauss_points: usize,
    /// Wetted elements.
    pub wetted_faces: usize,
    /// The projection out of the hydro mesh.
    pub projection: ProjectionFigure,
    /// Rigid-body coefficients integrated over the FEM mesh against the hydro mesh's.
    pub struct_vs_hydro: Vec<ComparisonFigure>,
    /// The largest `rel` of the significant rows.
    pub worst_significant_rel: f64,
}

/// The cache of stage `transfer`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransferCacheFigure {
    /// Whether the coefficients came from the cache.
    pub hit: bool,
}

/// Stage `transfer`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransferFigures {
    /// What the transfer found.
    #[serde(flatten)]
    pub core: TransferCoreFigures,
    /// Wetted nodes carrying coefficients.
    pub nodes: usize,
    /// Bytes of the coefficients in memory.
    pub memory_bytes: u64,
    /// Bytes of `transfer.bin` (f32).
    pub file_bytes: u64,
    /// The cache.
    pub cache: TransferCacheFigure,
}

/// A range of values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MinMax {
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
}

/// One time-domain run of stage `timedomain`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunFigures {
    /// Its CSV file.
    pub file: String,
    /// Which linear coefficients it took: `FEM mesh (transfer)` or `hydro mesh (BEM)`.
    pub linear_coefficients: String,
    /// Per mode the exponent of the damping tail beyond the last frequency.
    pub radiation_tail_exponents: Option<[Option<f64>; 6]>,
    /// Couplings whose state-space fit missed its targets and kept the convolution.
    pub convolution_couplings: Vec<(usize, usize)>,
    /// Time steps.
    pub steps: usize,
    /// Integration points.
    pub points: usize,
    /// Heave (m), roll, pitch (rad) of the surface's own still-water rest.
    pub equilibrium_offset: [f64; 3],
    /// Heave of the CG (m).
    pub heave_m: MinMax,
    /// Roll (rad).
    pub roll_rad: MinMax,
    /// Pitch (rad).
    pub pitch_rad: MinMax,
}

/// Stage `timedomain`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeDomainFigures {
    /// Per run label (`struct nonlinear`, …).
    #[serde(flatten)]
    pub runs: BTreeMap<String, RunFigures>,
    /// The main run's label.
    pub main: String,
    /// Wave components of the sea.
    pub wave_components: usize,
    /// The sea's nominal repeat period (s), `None` for an aperiodic one.
    pub nominal_repeat_period_s: Option<f64>,
    /// Forward speed (kn): the motions are those of the frame moving with the ship's
    /// mean position at this speed.
    pub speed_kn: f64,
    /// The same in m/s.
    pub speed_m_s: f64,
    /// The highest encounter frequency of the sea's components (rad/s).
    pub max_encounter_omega_rad_s: f64,
    /// What the stage warned about (`encounter_beyond_grid`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<WarningFigure>,
}

/// A component of an event's nodal loads against the simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComponentFigure {
    /// `froude_krylov`, `hydrostatic`, …, `hydrodynamic`.
    pub component: String,
    /// Force difference relative to the simulation's force.
    pub force_rel: f64,
    /// Moment difference relative to the simulation's moment.
    pub moment_rel: f64,
    /// The nodal loads' resultant (N, N·m, body axes about the CG).
    pub nodal: [f64; 6],
    /// The simulation's (same).
    pub simulation: [f64; 6],
}

/// The summed nodal hydrodynamic load against the simulation's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AgreementFigure {
    /// Force difference relative to its magnitude.
    pub force_rel: f64,
    /// Moment difference relative to the largest component moment.
    pub moment_rel_to_components: f64,
}

/// One event of stage `events`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventFigure {
    /// Load case id.
    pub case: Id,
    /// `max:vbm@0.5`, …
    pub label: String,
    /// Its time (s).
    pub time_s: f64,
    /// The quantity's value (SI), `None` for an explicit time.
    pub value: Option<f64>,
    /// Wetted Gauss points.
    pub wetted_points: usize,
    /// Per component, nodal against simulation.
    pub nodal_against_simulation: Vec<ComponentFigure>,
    /// The hydrodynamic total's agreement.
    pub hydrodynamic_agreement: Option<AgreementFigure>,
    /// The solved rigid-body acceleration (m/s², earth axes; rad/s², body axes).
    pub acceleration: [f64; 6],
    /// The simulation's.
    pub simulation_acceleration: [f64; 6],
    /// Vertical bending moment at midship (N·m, positive hogging).
    pub midship_vbm_nm: f64,
}

/// Stage `events`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventsFigures {
    /// The run the events were taken from.
    pub run: String,
    /// Whether the nodal diffraction, radiation and A∞ loads were included.
    pub with_nodal_coefficients: bool,
    /// The events.
    pub events: Vec<EventFigure>,
}

/// Stage `loads`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DecksFigures {
    /// Load cases.
    pub cases: usize,
    /// The 3-2-1 support: (grid, component 1–3).
    pub support: Vec<(Id, u8)>,
    /// Condition number of the support's reaction system.
    pub support_condition_number: f64,
    /// The deck files.
    pub files: Vec<String>,
    /// What was done with the cases' nodal moments (summed over the cases): kept as
    /// MOMENT / `*CLOAD` 4–6, drilling part spread, wholly spread, kept on a grid that
    /// may not carry it (formats/loads.md, "Nodal moments").
    pub moments: crate::loads::MomentCarry,
}

/// Stage `check`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckFigures {
    /// Whether every case of every deck balances.
    pub pass: bool,
    /// The report's file.
    pub file: String,
    /// How far the sections cut from the decks as read back are from `sections.csv`:
    /// the largest difference over the largest value of its kind (forces, moments) at
    /// any station, over every case and deck (`check.json` has each).
    pub sections_ratio: f64,
}

/// Stage `plots`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlotsFigures {
    /// The PNG files (`plots/NAME.png`).
    pub files: Vec<String>,
}
