//! The configuration of a run (`seaload run CONFIG.toml`, formats/run.md): what the user
//! wrote ([`RunConfig`], every key optional, the defaults give the built-in case) and
//! the validated [`Job`] the [`super::Pipeline`] runs.
//!
//! Two steps, as in ruff's raw-options → settings split:
//!
//! 1. [`RunConfig::parse`] reads the TOML text into typed keys: every closed choice is an
//!    enum (the same enums the command-line flags use), the expressions (`model.hull`,
//!    `events.select`, `model.units`) are parsed as they are read. An unknown key, a
//!    value of the wrong type or an unknown choice is an error at its `FILE:LINE:COLUMN`
//!    with the dotted key.
//! 2. [`Job::new`] checks every value and every combination (positive periods, a time
//!    step below the duration, a sea state the spectrum accepts, a frequency range, …)
//!    by building each stage's own options and calling their `validate()`, and reports
//!    **every** problem at once, each at the position of its key in the file (or of its
//!    section, for a key the file does not set). Nothing falls back silently: a value the
//!    pipeline cannot honour is refused here, before any work.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use serde::de::{self, Deserializer};
use serde::{Deserialize, Serialize, Serializer};

use crate::fixture::FixtureName;
use crate::hull::{HullOptions, Selection};
use crate::loads::events::EventSpec;
use crate::timedomain::FroudeKrylov;
use crate::units::UnitSystem;
use crate::waves::{Spectrum, WaveError};

// ---------------------------------------------------------------------------------------
// The closed choices

/// Ship axes of a deck (`model.axes`, `--axes`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Axes {
    /// x forward, y to port, z up (the only one so far).
    #[default]
    #[serde(rename = "x-forward,z-up")]
    #[cfg_attr(feature = "cli", value(name = "x-forward,z-up"))]
    XForwardZUp,
}

/// Water depth (`environment.depth`): the word `"infinite"` or metres.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Depth {
    /// Deep water.
    #[default]
    Infinite,
    /// A finite depth (m).
    Metres(f64),
}

impl Depth {
    /// The depth in metres, `None` for deep water.
    pub fn metres(self) -> Option<f64> {
        match self {
            Depth::Infinite => None,
            Depth::Metres(h) => Some(h),
        }
    }
}

impl Serialize for Depth {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Depth::Infinite => s.serialize_str("infinite"),
            Depth::Metres(h) => s.serialize_f64(*h),
        }
    }
}

impl<'de> Deserialize<'de> for Depth {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl de::Visitor<'_> for V {
            type Value = Depth;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("\"infinite\" or a depth in metres")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Depth, E> {
                if v.eq_ignore_ascii_case("infinite") {
                    Ok(Depth::Infinite)
                } else {
                    Err(E::custom(format!(
                        "\"{v}\": use \"infinite\" or a depth in metres"
                    )))
                }
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Depth, E> {
                Ok(Depth::Metres(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Depth, E> {
                Ok(Depth::Metres(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Depth, E> {
                Ok(Depth::Metres(v as f64))
            }
        }
        d.deserialize_any(V)
    }
}

/// The sea (`sea.kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum SeaKind {
    /// A regular wave of height `hs` and period `tp`.
    Regular,
    /// JONSWAP in Hs, Tp and γ.
    #[default]
    Jonswap,
    /// Pierson–Moskowitz in Hs and Tp.
    PiersonMoskowitz,
    /// ITTC two-parameter in Hs and Tz.
    Ittc,
}

/// How the radiation memory is computed (`simulation.radiation`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum RadiationChoice {
    /// Convolution of the retardation functions.
    #[default]
    Convolution,
    /// State-space models identified from the database (Perez and Fossen).
    StateSpace,
}

/// Where the Froude–Krylov and hydrostatic pressures are integrated
/// (`simulation.surface`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum SurfaceChoice {
    /// The FEM outer shell's Gauss points.
    #[default]
    Struct,
    /// The hydro mesh extended above the waterline.
    Hydro,
}

impl SurfaceChoice {
    /// `struct` or `hydro`.
    pub fn name(self) -> &'static str {
        match self {
            SurfaceChoice::Struct => "struct",
            SurfaceChoice::Hydro => "hydro",
        }
    }

    /// The other surface.
    pub fn other(self) -> SurfaceChoice {
        match self {
            SurfaceChoice::Struct => SurfaceChoice::Hydro,
            SurfaceChoice::Hydro => SurfaceChoice::Struct,
        }
    }
}

/// Surge, sway and yaw in the time domain (`simulation.horizontal`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Horizontal {
    /// Imposed as their frequency-domain responses (the method's choice).
    #[default]
    Prescribed,
    /// Free.
    Free,
}

/// A load deck format (`output.decks`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum DeckKind {
    /// Nastran bulk data (`loads.bdf`, SOL 101).
    Bdf,
    /// Abaqus / CalculiX input (`loads.inp`).
    Inp,
}

impl DeckKind {
    /// The file name in the output folder.
    pub fn file_name(self) -> &'static str {
        match self {
            DeckKind::Bdf => "loads.bdf",
            DeckKind::Inp => "loads.inp",
        }
    }
}

/// Gravity in the load decks (`output.gravity`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum GravityOutput {
    /// GRAV / `*DLOAD GRAV`: the solver applies it to its own mass.
    #[default]
    Grav,
    /// seaload's nodal masses × g as FORCE / `*CLOAD`.
    Nodal,
}

/// How the load decks get the model (`output.model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum ModelOutput {
    /// `include` where the deck is in the model's format and the model is one file of
    /// bulk data only (a Nastran file without executive or case control, an Abaqus
    /// file without `*STEP`), else `inline`: so that every deck runs as written in
    /// MYSTRAN (which reads one INCLUDE level) and CalculiX.
    #[default]
    Auto,
    /// `INCLUDE` / `*INCLUDE` of the user's main file by its absolute path; the model is
    /// not copied. Refused for a file with control sections or steps.
    Include,
    /// The model written into the deck by seaload's own writer (cards seaload does not
    /// read are left out, with a warning naming them).
    Inline,
}

/// Serde for types that are written as their `Display` and read with `FromStr`.
mod as_text {
    use super::*;
    pub fn serialize<T: fmt::Display, S: Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(v)
    }
    pub fn deserialize<'de, T, D>(d: D) -> Result<T, D::Error>
    where
        T: std::str::FromStr,
        T::Err: fmt::Display,
        D: Deserializer<'de>,
    {
        let s = String::deserialize(d)?;
        s.parse().map_err(de::Error::custom)
    }
}

/// Serde for a list of event specifications written as text.
mod event_list {
    use super::*;
    pub fn serialize<S: Serializer>(v: &[EventSpec], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.iter().map(|e| e.to_string()))
    }
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<EventSpec>, D::Error> {
        let texts = Vec::<String>::deserialize(d)?;
        texts
            .iter()
            .map(|t| EventSpec::parse(t).map_err(de::Error::custom))
            .collect()
    }
}

// ---------------------------------------------------------------------------------------
// The configuration as written

/// The whole configuration (formats/run.md).
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunConfig {
    /// The ship.
    pub model: ModelConfig,
    /// Water.
    pub environment: EnvironmentConfig,
    /// Frequency-domain database.
    pub hydro: HydroConfig,
    /// Sea state.
    pub sea: SeaConfig,
    /// Time-domain run.
    pub simulation: SimulationConfig,
    /// Which instants become load cases.
    pub events: EventsConfig,
    /// Where results go.
    pub output: OutputConfig,
}

/// `[model]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelConfig {
    /// The deck (BDF or INP), relative to the configuration file. None: the built-in
    /// `fixture`.
    pub path: Option<PathBuf>,
    /// Built-in ship when no path is given.
    pub fixture: FixtureName,
    /// The deck's unit system.
    #[serde(with = "as_text")]
    pub units: UnitSystem,
    /// Outer shell selection: `auto`, `pid:1,2` or `set:NAME`.
    #[serde(with = "as_text")]
    pub hull: Selection,
    /// Ship axes of the deck.
    pub axes: Axes,
    /// Gauss points per direction on the hull's quadrilaterals (1 to 5); triangles get
    /// 1, 3, 6, 7, 7 points ([`HullOptions::with_gauss_order`]).
    pub gauss_order: usize,
    /// Go on when cards that carry mass were not read (unsupported elements with a
    /// density or non-structural mass, CMASS1, ...): the run then uses a mass short of
    /// theirs. False: stage `model` stops and names them.
    pub allow_unread_mass: bool,
}

impl Default for ModelConfig {
    fn default() -> Self {
        ModelConfig {
            path: None,
            fixture: FixtureName::Frigate,
            units: UnitSystem::M_KG_S,
            hull: Selection::Auto,
            axes: Axes::XForwardZUp,
            gauss_order: 2,
            allow_unread_mass: false,
        }
    }
}

/// `[environment]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvironmentConfig {
    /// Water density (kg/m³).
    pub rho: f64,
    /// Gravity (m/s²).
    pub g: f64,
    /// `"infinite"` or a depth in metres.
    pub depth: Depth,
}

impl Default for EnvironmentConfig {
    fn default() -> Self {
        EnvironmentConfig {
            rho: 1025.0,
            g: 9.81,
            depth: Depth::Infinite,
        }
    }
}

/// `[hydro]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct HydroConfig {
    /// Frequencies.
    pub omega: OmegaRange,
    /// Wave headings of the database (deg).
    pub headings_deg: Vec<f64>,
    /// About this many hull panels (both sides).
    pub panels: usize,
    /// Lid on the waterplane against irregular frequencies.
    pub lid: bool,
    /// Cache folder of solved databases (default: the caller's, see
    /// [`RunContext::default_cache_dir`]); `""` turns caching off.
    pub cache: Option<PathBuf>,
    /// Largest relative difference of the hydro mesh's volume from the FEM hull's that
    /// is accepted; a mesh further off stops the run at the mesh stage.
    pub max_volume_error: f64,
    /// A hydro mesh made elsewhere (GDF, Nemoh `.dat`, ASCII STL; relative to the
    /// configuration file), in the earth frame of the balanced position, used instead of
    /// the section mesher's once checked against the FEM hull
    /// ([`crate::hydromesh::check_user_mesh`]); `panels` is then not used.
    pub mesh: Option<PathBuf>,
    /// Forward speeds (kn) the database is solved for, each its own solve and cache
    /// entry (`hydro.json` at `simulation.speed_kn`, `hydro-<speed>kn.json` for the
    /// others); empty (the default): `simulation.speed_kn` only. It must hold
    /// `simulation.speed_kn`.
    pub speeds_kn: Vec<f64>,
}

impl Default for HydroConfig {
    fn default() -> Self {
        HydroConfig {
            omega: OmegaRange::default(),
            headings_deg: vec![180.0],
            panels: 2000,
            lid: true,
            cache: None,
            max_volume_error: 0.01,
            mesh: None,
            speeds_kn: Vec::new(),
        }
    }
}

/// `omega = { min, max, count }` (rad/s).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct OmegaRange {
    /// Lowest frequency (rad/s).
    pub min: f64,
    /// Highest frequency (rad/s).
    pub max: f64,
    /// Number of frequencies, equally spaced.
    pub count: usize,
}

impl Default for OmegaRange {
    fn default() -> Self {
        OmegaRange {
            min: 0.2,
            max: 2.0,
            count: 40,
        }
    }
}

impl OmegaRange {
    /// The frequencies (rad/s).
    pub fn values(&self) -> Vec<f64> {
        if self.count <= 1 {
            return vec![self.min];
        }
        (0..self.count)
            .map(|i| self.min + (self.max - self.min) * i as f64 / (self.count - 1) as f64)
            .collect()
    }
}

/// `[sea]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct SeaConfig {
    /// The kind of sea.
    pub kind: SeaKind,
    /// Significant wave height (m); wave height for `regular`.
    pub hs: f64,
    /// Peak period (s); wave period for `regular`.
    pub tp: f64,
    /// JONSWAP peak enhancement.
    pub gamma: f64,
    /// Direction of propagation (deg, 180 = head seas).
    pub heading_deg: f64,
    /// Seed of the random phases and frequencies.
    pub seed: u64,
    /// Number of wave components of an irregular sea.
    pub components: usize,
    /// Ramp-up (s) at the start of the run.
    pub ramp: f64,
    /// Zero-crossing period (s) of an `ittc` sea; default `tp / 1.408` (the
    /// Pierson–Moskowitz ratio).
    pub tz: Option<f64>,
}

impl Default for SeaConfig {
    fn default() -> Self {
        SeaConfig {
            kind: SeaKind::Jonswap,
            hs: 10.0,
            tp: 12.0,
            gamma: 3.3,
            heading_deg: 180.0,
            seed: 1,
            components: 200,
            ramp: 20.0,
            tz: None,
        }
    }
}

/// `[simulation]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationConfig {
    /// Simulated time (s).
    pub duration: f64,
    /// Time step (s).
    pub dt: f64,
    /// How the radiation memory is computed.
    pub radiation: RadiationChoice,
    /// Memory length of the convolution (s).
    pub memory: f64,
    /// Froude–Krylov and hydrostatics of the main run.
    pub froude_krylov: FroudeKrylov,
    /// Where the pressures are integrated in the main run.
    pub surface: SurfaceChoice,
    /// Also run the other Froude–Krylov mode, for the linear vs nonlinear comparison.
    pub compare_linear: bool,
    /// Also run on the other integration surface (FEM shell against hydro mesh).
    pub compare_surfaces: bool,
    /// Linear roll damping (N·m·s/rad).
    pub roll_damping_linear: f64,
    /// Quadratic roll damping (N·m·s²/rad²).
    pub roll_damping_quadratic: f64,
    /// Surge, sway and yaw.
    pub horizontal: Horizontal,
    /// Forward speed (kn, ≥ 0; 1 kn = 1852/3600 m/s): the BEM at that speed (the
    /// encounter-frequency approach, formats/hydro.md §1.1), the waves seen from the
    /// ship's mean position moving at it, the load cases at it.
    pub speed_kn: f64,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        SimulationConfig {
            duration: 200.0,
            dt: 0.05,
            radiation: RadiationChoice::Convolution,
            memory: 40.0,
            froude_krylov: FroudeKrylov::Nonlinear,
            surface: SurfaceChoice::Struct,
            compare_linear: true,
            compare_surfaces: true,
            roll_damping_linear: 0.0,
            roll_damping_quadratic: 0.0,
            horizontal: Horizontal::Prescribed,
            speed_kn: 0.0,
        }
    }
}

/// `[events]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct EventsConfig {
    /// `max:QUANTITY` / `min:QUANTITY`, e.g. `max:vbm@0.5` (formats/run.md).
    #[serde(with = "event_list")]
    pub select: Vec<EventSpec>,
    /// Explicit instants (s).
    pub times: Vec<f64>,
    /// Minimum spacing between two extremes (s).
    pub min_spacing: f64,
    /// Stations of the sectional loads as fractions of the hull's length (0 its aft end,
    /// 1 its forward end).
    pub sections: Vec<f64>,
    /// More stations at these x (m, model frame).
    pub sections_x_m: Vec<f64>,
    /// Height (m, model z) of the point the sectional moments are taken about; absent:
    /// the CG's height, or the neutral axis with `moment_reference = "neutral-axis"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub moment_z_m: Option<f64>,
    /// The point of each cut the sectional moments are taken about.
    pub moment_reference: MomentReference,
}

/// The point of a cut the sectional moments are taken about (`events.moment_reference`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MomentReference {
    /// `(x, y_G, z_G)`: the centre line of gravity (or `events.moment_z_m`).
    #[default]
    Cg,
    /// `(x, y_NA, z_NA)`: each cut's neutral axis, from the model's own shells and beams
    /// ([`crate::loads::neutral_axis::section_properties`]).
    NeutralAxis,
}

impl Default for EventsConfig {
    fn default() -> Self {
        EventsConfig {
            select: vec![
                EventSpec::parse("max:vbm@0.5").expect("a valid specification"),
                EventSpec::parse("min:vbm@0.5").expect("a valid specification"),
            ],
            times: Vec::new(),
            min_spacing: 5.0,
            sections: crate::loads::sections::STATION_FRACTIONS.to_vec(),
            sections_x_m: Vec::new(),
            moment_z_m: None,
            moment_reference: MomentReference::Cg,
        }
    }
}

/// `[output]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputConfig {
    /// Output folder, relative to the working directory.
    pub dir: PathBuf,
    /// Load decks to write.
    pub decks: Vec<DeckKind>,
    /// Draw the PNG plots.
    pub plots: bool,
    /// Gravity in the decks.
    pub gravity: GravityOutput,
    /// How the decks get the model.
    pub model: ModelOutput,
}

impl Default for OutputConfig {
    fn default() -> Self {
        OutputConfig {
            dir: PathBuf::from("seaload-out"),
            decks: vec![DeckKind::Bdf, DeckKind::Inp],
            plots: true,
            gravity: GravityOutput::Grav,
            model: ModelOutput::Auto,
        }
    }
}

// ---------------------------------------------------------------------------------------
// Errors with positions

/// One problem of a configuration, at its position in the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConfigProblem {
    /// The dotted key (`sea.hs`), or the section for an unknown section.
    pub key: String,
    /// 1-based line and column in the file; `None` when there is no file or no position.
    pub position: Option<(usize, usize)>,
    /// What is wrong.
    pub message: String,
    /// The line of the file the position is on (trimmed), for the message.
    pub line_text: Option<String>,
}

/// A configuration that cannot be run: every problem found, with the file's name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct ConfigError {
    /// The file's name as shown (`ship.toml`), or `configuration` when there is none.
    pub file: String,
    /// The problems, in file order.
    pub problems: Vec<ConfigProblem>,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
                f.write_str("error: ")?;
            }
            write!(f, "{}", self.file)?;
            if let Some((l, c)) = p.position {
                write!(f, ":{l}:{c}")?;
            }
            write!(f, ": {}: {}", p.key, p.message)?;
            if let Some(t) = &p.line_text
                && !t.is_empty()
            {
                write!(f, " (in `{t}`)")?;
            }
        }
        Ok(())
    }
}

/// Where each key and section of a TOML text is: the byte range of every key (its name)
/// and of every value, by dotted path.
#[derive(Debug, Default)]
struct KeySpans {
    /// Dotted path → byte range of the key's name.
    keys: BTreeMap<String, std::ops::Range<usize>>,
    /// Dotted path → byte range of the value.
    values: BTreeMap<String, std::ops::Range<usize>>,
}

impl KeySpans {
    fn of(text: &str) -> KeySpans {
        let mut out = KeySpans::default();
        if let Ok(table) = toml::de::DeTable::parse(text) {
            Self::walk(table.get_ref(), "", &mut out);
        }
        out
    }

    fn walk(table: &toml::de::DeTable<'_>, prefix: &str, out: &mut KeySpans) {
        for (k, v) in table.iter() {
            let path = if prefix.is_empty() {
                k.get_ref().to_string()
            } else {
                format!("{prefix}.{}", k.get_ref())
            };
            out.keys.insert(path.clone(), k.span());
            out.values.insert(path.clone(), v.span());
            if let toml::de::DeValue::Table(t) = v.get_ref() {
                Self::walk(t, &path, out);
            }
        }
    }

    /// The innermost key whose value contains `offset`, else the key at `offset`.
    fn key_at(&self, offset: usize) -> Option<&str> {
        fn inner(m: &BTreeMap<String, std::ops::Range<usize>>, offset: usize) -> Option<&str> {
            m.iter()
                .filter(|(_, r)| r.start <= offset && offset < r.end.max(r.start + 1))
                .min_by_key(|(_, r)| r.end - r.start)
                .map(|(k, _)| k.as_str())
        }
        inner(&self.keys, offset).or_else(|| inner(&self.values, offset))
    }

    /// The position to report for `key`: its value, else its key, else its section's
    /// (the nearest ancestor in the file).
    fn position_of(&self, key: &str) -> Option<usize> {
        let mut k = key;
        loop {
            if let Some(r) = self.values.get(k).or_else(|| self.keys.get(k)) {
                return Some(r.start);
            }
            k = &k[..k.rfind('.')?];
        }
    }
}

/// 1-based line and column of byte `offset` in `text`, and the (trimmed) line.
fn line_col(text: &str, offset: usize) -> (usize, usize, String) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    let line_text = text.lines().nth(line - 1).unwrap_or("").trim();
    // a configuration is text: never echo more than a line's worth
    let shown: String = line_text.chars().take(120).collect();
    (line, col, shown)
}

/// The source of a configuration: its text and name, for positions in messages.
#[derive(Debug, Clone, Default)]
pub struct ConfigSource {
    /// The file's name as shown in messages.
    pub name: String,
    /// Its text (empty for the built-in configuration).
    pub text: String,
    /// The folder relative paths in it are relative to.
    pub base: PathBuf,
}

impl RunConfig {
    /// Parses the TOML `text` of file `name`; paths stay as written (see
    /// [`RunConfig::resolve_paths`]). Only the form is checked here; the values are
    /// checked by [`Job::new`].
    pub fn parse(text: &str, name: &str) -> Result<RunConfig, ConfigError> {
        toml::from_str(text).map_err(|e| {
            let spans = KeySpans::of(text);
            let (key, position, line_text) = match e.span() {
                Some(s) => {
                    let (l, c, t) = line_col(text, s.start);
                    let key = spans.key_at(s.start).unwrap_or("configuration").to_string();
                    (key, Some((l, c)), Some(t))
                }
                None => ("configuration".to_string(), None, None),
            };
            ConfigError {
                file: name.to_string(),
                problems: vec![ConfigProblem {
                    key,
                    position,
                    message: e.message().trim().to_string(),
                    line_text,
                }],
            }
        })
    }

    /// Reads and parses a configuration file; relative paths in it become relative to its
    /// folder. Returns the source too, for [`Job::new`]'s positions.
    pub fn read(path: &Path) -> Result<(RunConfig, ConfigSource), ConfigError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ConfigError {
            file: name.clone(),
            problems: vec![ConfigProblem {
                key: "configuration".into(),
                position: None,
                message: format!("cannot read: {e}"),
                line_text: None,
            }],
        })?;
        let mut c = Self::parse(&text, &name)?;
        let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        c.resolve_paths(&base);
        Ok((c, ConfigSource { name, text, base }))
    }

    /// Makes the relative paths (the model, the hydro mesh) relative to `base` (the
    /// configuration's folder).
    pub fn resolve_paths(&mut self, base: &Path) {
        for p in [&mut self.model.path, &mut self.hydro.mesh]
            .into_iter()
            .flatten()
        {
            if p.is_relative() {
                *p = base.join(&*p);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// The validated job

/// What the caller supplies that is not in the configuration: the environment of the
/// process. The library reads no global state; [`RunContext::from_process`] is the one
/// place that looks at the process's environment, for callers that want it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunContext {
    /// Logical symbols and `$VAR`s for INCLUDE paths in decks.
    pub symbols: BTreeMap<String, String>,
    /// The cache folder when the configuration does not name one (`None`: no cache).
    pub default_cache_dir: Option<PathBuf>,
    /// Worker threads (0: rayon's default).
    pub threads: usize,
}

impl RunContext {
    /// The symbols are the process's environment variables; the cache folder is
    /// `$SEALOAD_CACHE`, else `$XDG_CACHE_HOME/seaload`, else `~/.cache/seaload`.
    pub fn from_process() -> RunContext {
        let var = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty());
        let default_cache_dir = var("SEALOAD_CACHE")
            .map(PathBuf::from)
            .or_else(|| var("XDG_CACHE_HOME").map(|p| PathBuf::from(p).join("seaload")))
            .or_else(|| var("HOME").map(|h| PathBuf::from(h).join(".cache").join("seaload")));
        RunContext {
            symbols: std::env::vars().collect(),
            default_cache_dir,
            threads: 0,
        }
    }
}

/// The problems `(key, message)` at their positions in `text` (file `name`), in file
/// order.
fn located(
    name: &str,
    text: &str,
    spans: &KeySpans,
    problems: Vec<(String, String)>,
) -> ConfigError {
    let mut located: Vec<(usize, ConfigProblem)> = problems
        .into_iter()
        .map(|(key, message)| {
            let at = spans.position_of(&key);
            let (position, line_text) = match at {
                Some(o) => {
                    let (l, c, t) = line_col(text, o);
                    (Some((l, c)), Some(t))
                }
                None => (None, None),
            };
            (
                at.unwrap_or(usize::MAX),
                ConfigProblem {
                    key,
                    position,
                    message,
                    line_text,
                },
            )
        })
        .collect();
    located.sort_by_key(|(o, _)| *o);
    ConfigError {
        file: if name.is_empty() {
            "configuration".into()
        } else {
            name.to_string()
        },
        problems: located.into_iter().map(|(_, p)| p).collect(),
    }
}

/// A configuration checked in full, ready for [`super::Pipeline::run`]: build it with
/// [`Job::new`].
#[derive(Debug, Clone)]
pub struct Job {
    config: RunConfig,
    source_name: String,
    /// The configuration's text, for the positions of problems found later
    /// ([`Job::problem`]).
    source_text: String,
    context: RunContext,
    hull: HullOptions,
    output_dir: PathBuf,
}

impl Job {
    /// Checks `config` (read from `source`, for the positions of its keys) and makes the
    /// job; every problem is reported at once.
    pub fn new(
        config: RunConfig,
        source: &ConfigSource,
        context: RunContext,
    ) -> Result<Job, ConfigError> {
        let spans = KeySpans::of(&source.text);
        let problems = validate(&config, &|k: &str| spans.values.contains_key(k));
        if !problems.is_empty() {
            return Err(located(&source.name, &source.text, &spans, problems));
        }
        let hull =
            HullOptions::with_gauss_order(config.model.hull.clone(), config.model.gauss_order);
        let output_dir = config.output.dir.clone();
        Ok(Job {
            source_name: source.name.clone(),
            source_text: source.text.clone(),
            config,
            context,
            hull,
            output_dir,
        })
    }

    /// The built-in case (no configuration file).
    pub fn builtin(context: RunContext) -> Job {
        Job::new(RunConfig::default(), &ConfigSource::default(), context)
            .expect("the default configuration is valid")
    }

    /// The configuration as used (every default filled in).
    pub fn config(&self) -> &RunConfig {
        &self.config
    }

    /// The configuration file's name (empty for the built-in case).
    pub fn source_name(&self) -> &str {
        &self.source_name
    }

    /// A problem of the configuration found after [`Job::new`] (when the model or the
    /// sea is known), at the first of `keys` that the file sets (else the first), with
    /// its file, line and column.
    pub fn problem(&self, keys: &[&str], message: String) -> ConfigError {
        let spans = KeySpans::of(&self.source_text);
        let key = keys
            .iter()
            .find(|k| spans.values.contains_key(**k))
            .or(keys.first())
            .map_or("configuration", |k| *k);
        located(
            &self.source_name,
            &self.source_text,
            &spans,
            vec![(key.to_string(), message)],
        )
    }

    /// The caller's context.
    pub fn context(&self) -> &RunContext {
        &self.context
    }

    /// The outer shell's options (selection and Gauss rules).
    pub fn hull_options(&self) -> &HullOptions {
        &self.hull
    }

    /// The output folder: `output.dir`, unless [`Job::with_output_dir`] set another.
    pub fn output_dir(&self) -> &Path {
        &self.output_dir
    }

    /// The same job writing into `dir` (the command line's `-o`); the configuration's
    /// `output.dir` stays as written.
    pub fn with_output_dir(mut self, dir: PathBuf) -> Job {
        self.output_dir = dir;
        self
    }

    /// The cache folder: `hydro.cache` (`""`: none), else the context's default.
    pub fn cache_dir(&self) -> Option<PathBuf> {
        match &self.config.hydro.cache {
            Some(p) if p.as_os_str().is_empty() => None,
            Some(p) => Some(p.clone()),
            None => self.context.default_cache_dir.clone(),
        }
    }

    /// The sea's spectrum (`None` for a regular wave). [`Job::new`] has checked that it
    /// can be built; the error is kept rather than taken for a regular sea.
    pub fn spectrum(&self) -> Result<Option<Spectrum>, WaveError> {
        sea_spectrum(&self.config.sea)
    }
}

/// The spectrum of an irregular sea, `None` for a regular one.
fn sea_spectrum(s: &SeaConfig) -> Result<Option<Spectrum>, WaveError> {
    Ok(Some(match s.kind {
        SeaKind::Regular => return Ok(None),
        SeaKind::Jonswap => Spectrum::jonswap(s.hs, s.tp, s.gamma)?,
        SeaKind::PiersonMoskowitz => Spectrum::pierson_moskowitz(s.hs, s.tp)?,
        SeaKind::Ittc => Spectrum::ittc_tz(s.hs, s.tz.unwrap_or(s.tp / 1.408))?,
    }))
}

/// Largest sizes a configuration may ask for: beyond them the run could not hold its
/// data in memory (or would run for ever), so they are refused with the key named.
pub mod limits {
    /// Frequencies of the database.
    pub const MAX_FREQUENCIES: usize = 10_000;
    /// Headings of the database.
    pub const MAX_HEADINGS: usize = 360;
    /// Forward speed (kn): above it the encounter frequencies of the sea leave any grid.
    pub const MAX_SPEED_KN: f64 = 60.0;
    /// Speeds of `hydro.speeds_kn`.
    pub const MAX_SPEEDS: usize = 50;
    /// Hull panels asked for.
    pub const MAX_PANELS: usize = 30_000;
    /// Wave components of an irregular sea.
    pub const MAX_COMPONENTS: usize = 100_000;
    /// Time steps of a run.
    pub const MAX_STEPS: f64 = 1e7;
    /// Wave-component terms the time-domain runs may evaluate together
    /// ([`crate::timedomain::RunEstimate::component_terms`]): about three weeks at the
    /// default run's pace (its three runs, 1.5e10 terms, took 26 s on this project's
    /// 2-core machine).
    pub const MAX_TD_TERMS: f64 = 1e15;
}

/// `message` with every number written in more than 20 characters (an f64 such as 1e300
/// prints all its 301 digits) in scientific notation instead.
fn short_numbers(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut token = String::new();
    let flush = |token: &mut String, out: &mut String| {
        match token.parse::<f64>() {
            Ok(x) if token.len() > 20 => out.push_str(&format!("{x:e}")),
            _ => out.push_str(token),
        }
        token.clear();
    };
    for c in message.chars() {
        if c.is_ascii_digit() || c == '.' || (c == '-' && token.is_empty()) {
            token.push(c);
        } else {
            flush(&mut token, &mut out);
            out.push(c);
        }
    }
    flush(&mut token, &mut out);
    out
}

/// Every problem of `c` as (dotted key, message); `set(key)` tells whether the file sets
/// a key, so that a problem of two keys is reported at the one the user wrote.
fn validate(c: &RunConfig, set: &dyn Fn(&str) -> bool) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    let mut bad = |key: &str, message: String| out.push((key.to_string(), short_numbers(&message)));
    let pick = |keys: &[&'static str]| -> &'static str {
        keys.iter().copied().find(|k| set(k)).unwrap_or(keys[0])
    };
    let positive = |v: f64| v.is_finite() && v > 0.0;
    let non_negative = |v: f64| v.is_finite() && v >= 0.0;

    let m = &c.model;
    if !(1..=5).contains(&m.gauss_order) {
        bad(
            "model.gauss_order",
            format!("{}: use 1 to 5 points per direction", m.gauss_order),
        );
    }
    if let Some(p) = &m.path
        && p.as_os_str().is_empty()
    {
        bad(
            "model.path",
            "empty: give the deck's path, or leave the key out for the built-in ship".into(),
        );
    } else if let Some(p) = &m.path
        && !p.is_file()
    {
        bad(
            "model.path",
            format!(
                "{}: {}",
                p.display(),
                if p.exists() {
                    "not a file"
                } else {
                    "no such file"
                }
            ),
        );
    }

    let e = &c.environment;
    for (key, v) in [("environment.rho", e.rho), ("environment.g", e.g)] {
        if !positive(v) {
            bad(key, format!("{v}: must be a positive number"));
        }
    }
    match e.depth {
        Depth::Infinite => {}
        Depth::Metres(h) if !positive(h) => bad(
            "environment.depth",
            format!("{h}: use \"infinite\" or a positive depth in metres"),
        ),
        Depth::Metres(_) => bad(
            "environment.depth",
            "finite depth is not available in `run` yet (the time domain and the transfer \
             have deep-water kernels only); use \"infinite\" (`seaload hydro --depth` solves \
             the frequency-domain problem in finite depth)"
                .into(),
        ),
    }

    let h = &c.hydro;
    let w = &h.omega;
    for (key, v) in [("hydro.omega.min", w.min), ("hydro.omega.max", w.max)] {
        if !positive(v) {
            bad(key, format!("{v}: must be a positive frequency (rad/s)"));
        }
    }
    if positive(w.min) && positive(w.max) && w.max <= w.min {
        bad(
            "hydro.omega.max",
            format!("{} is not above hydro.omega.min = {}", w.max, w.min),
        );
    }
    if w.count < 2 {
        bad(
            "hydro.omega.count",
            format!("{}: need at least 2 frequencies", w.count),
        );
    } else if w.count > limits::MAX_FREQUENCIES {
        bad(
            "hydro.omega.count",
            format!(
                "{}: at most {} frequencies",
                w.count,
                limits::MAX_FREQUENCIES
            ),
        );
    }
    if h.headings_deg.is_empty() {
        bad(
            "hydro.headings_deg",
            "give at least one heading (deg)".into(),
        );
    } else if h.headings_deg.len() > limits::MAX_HEADINGS {
        bad(
            "hydro.headings_deg",
            format!(
                "{} headings: at most {}",
                h.headings_deg.len(),
                limits::MAX_HEADINGS
            ),
        );
    }
    if let Some(b) = h
        .headings_deg
        .iter()
        .find(|b| !(b.is_finite() && b.abs() <= 720.0))
    {
        bad(
            "hydro.headings_deg",
            format!("{b}: headings are degrees between -720 and 720"),
        );
    }
    if h.max_volume_error.is_nan() || h.max_volume_error < 0.0 {
        bad(
            "hydro.max_volume_error",
            format!(
                "{}: must be zero or positive (relative; a large value accepts any mesh)",
                h.max_volume_error
            ),
        );
    }
    if let Some(p) = &h.mesh
        && crate::hydromesh::MeshFormat::from_path(p).is_none()
    {
        bad(
            "hydro.mesh",
            format!(
                "{}: unknown mesh extension (use .gdf, .dat for Nemoh, or .stl)",
                p.display()
            ),
        );
    }
    if h.panels < 50 {
        bad(
            "hydro.panels",
            format!("{}: use at least 50 panels", h.panels),
        );
    } else if h.panels > limits::MAX_PANELS {
        bad(
            "hydro.panels",
            format!(
                "{}: at most {} panels (the dense BEM systems of more would not fit in memory)",
                h.panels,
                limits::MAX_PANELS
            ),
        );
    }

    let s = &c.sea;
    if !(s.heading_deg.is_finite() && s.heading_deg.abs() <= 720.0) {
        bad(
            "sea.heading_deg",
            format!(
                "{}: a heading in degrees between -720 and 720",
                s.heading_deg
            ),
        );
    } else if !h.headings_deg.is_empty()
        && h.headings_deg
            .iter()
            .all(|b| b.is_finite() && b.abs() <= 720.0)
    {
        // the database is interpolated between its headings, never extrapolated
        let mut grid: Vec<f64> = h.headings_deg.iter().map(|b| b.to_radians()).collect();
        grid.sort_by(f64::total_cmp);
        if !crate::waves::heading::heading_covered(s.heading_deg.to_radians(), &grid) {
            bad(
                pick(&["sea.heading_deg", "hydro.headings_deg"]),
                format!(
                    "the sea's heading {}° lies outside the database's headings {:?} (deg, \
                     hydro.headings_deg), which are interpolated, not extrapolated: add it to \
                     hydro.headings_deg",
                    s.heading_deg, h.headings_deg
                ),
            );
        }
    }
    if !non_negative(s.ramp) {
        bad(
            "sea.ramp",
            format!("{}: must be zero or positive (s)", s.ramp),
        );
    }
    if let Some(tz) = s.tz
        && !positive(tz)
    {
        bad("sea.tz", format!("{tz}: must be a positive period (s)"));
    }
    match s.kind {
        SeaKind::Regular => {
            if !non_negative(s.hs) {
                bad(
                    "sea.hs",
                    format!("{}: the wave height must be zero or positive (m)", s.hs),
                );
            }
            if !positive(s.tp) {
                bad(
                    "sea.tp",
                    format!("{}: the wave period must be positive (s)", s.tp),
                );
            }
        }
        _ => {
            if s.components == 0 {
                bad("sea.components", "0: need at least one component".into());
            } else if s.components > limits::MAX_COMPONENTS {
                bad(
                    "sea.components",
                    format!("{}: at most {}", s.components, limits::MAX_COMPONENTS),
                );
            }
            if let Err(WaveError::BadParameter { what, value }) = sea_spectrum(s) {
                let key = if what.starts_with("Hs") {
                    "sea.hs"
                } else if what.starts_with("Tp") {
                    "sea.tp"
                } else if what.starts_with("Tz") {
                    "sea.tz"
                } else if what.contains("gamma") {
                    "sea.gamma"
                } else {
                    "sea"
                };
                bad(key, format!("{value}: {what} out of range"));
            } else if let Err(e) = sea_spectrum(s) {
                bad("sea", e.to_string());
            }
        }
    }

    let t = &c.simulation;
    let duration_ok = positive(t.duration);
    if !duration_ok {
        bad(
            "simulation.duration",
            format!("{}: must be a positive time (s)", t.duration),
        );
    }
    if !positive(t.dt) {
        bad(
            "simulation.dt",
            format!("{}: must be a positive time step (s)", t.dt),
        );
    } else if duration_ok && t.dt > t.duration {
        bad(
            pick(&["simulation.dt", "simulation.duration"]),
            format!("{}: longer than the duration {} s", t.dt, t.duration),
        );
    } else if duration_ok && t.duration / t.dt > limits::MAX_STEPS {
        bad(
            pick(&["simulation.dt", "simulation.duration"]),
            format!(
                "{} s over {} s is {:.3e} steps: at most {:.0e}",
                t.dt,
                t.duration,
                t.duration / t.dt,
                limits::MAX_STEPS
            ),
        );
    }
    if !positive(t.memory) {
        bad(
            "simulation.memory",
            format!("{}: must be a positive time (s)", t.memory),
        );
    } else if positive(t.dt) && t.memory < t.dt {
        bad(
            "simulation.memory",
            format!("{} s: shorter than the time step {} s", t.memory, t.dt),
        );
    }
    if !(non_negative(t.speed_kn) && t.speed_kn <= limits::MAX_SPEED_KN) {
        bad(
            "simulation.speed_kn",
            format!(
                "{}: a forward speed from 0 to {} kn",
                t.speed_kn,
                limits::MAX_SPEED_KN
            ),
        );
    } else if t.speed_kn > 0.0 && t.radiation == RadiationChoice::StateSpace {
        bad(
            pick(&["simulation.radiation", "simulation.speed_kn"]),
            format!(
                "the state-space radiation models are zero-speed only; at {} kn use                  radiation = \"convolution\"",
                t.speed_kn
            ),
        );
    }
    if let Some(v) = h
        .speeds_kn
        .iter()
        .find(|v| !(non_negative(**v) && **v <= limits::MAX_SPEED_KN))
    {
        bad(
            "hydro.speeds_kn",
            format!("{v}: forward speeds from 0 to {} kn", limits::MAX_SPEED_KN),
        );
    } else if h.speeds_kn.len() > limits::MAX_SPEEDS {
        bad(
            "hydro.speeds_kn",
            format!(
                "{} speeds: at most {}",
                h.speeds_kn.len(),
                limits::MAX_SPEEDS
            ),
        );
    } else if let Some(v) = h
        .speeds_kn
        .iter()
        .enumerate()
        .find(|(k, v)| h.speeds_kn[..*k].contains(v))
        .map(|(_, v)| v)
    {
        bad("hydro.speeds_kn", format!("{v} kn is listed twice"));
    } else if !h.speeds_kn.is_empty() && !h.speeds_kn.contains(&t.speed_kn) {
        bad(
            pick(&["hydro.speeds_kn", "simulation.speed_kn"]),
            format!(
                "{:?} kn does not hold the simulation's speed {} kn (simulation.speed_kn)",
                h.speeds_kn, t.speed_kn
            ),
        );
    }
    for (key, v) in [
        ("simulation.roll_damping_linear", t.roll_damping_linear),
        (
            "simulation.roll_damping_quadratic",
            t.roll_damping_quadratic,
        ),
    ] {
        if !non_negative(v) {
            bad(key, format!("{v}: must be zero or positive"));
        }
    }

    let ev = &c.events;
    if !non_negative(ev.min_spacing) {
        bad(
            "events.min_spacing",
            format!("{}: must be zero or positive (s)", ev.min_spacing),
        );
    }
    if let Some(x) = ev.times.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
        bad("events.times", format!("{x} is not a time ≥ 0 (s)"));
    }
    if let Some(x) = ev
        .sections
        .iter()
        .find(|x| !(x.is_finite() && (0.0..=1.0).contains(*x)))
    {
        bad(
            "events.sections",
            format!("{x} is not a fraction of the length from 0 to 1"),
        );
    }
    if let Some(x) = ev.sections_x_m.iter().find(|x| !x.is_finite()) {
        bad("events.sections_x_m", format!("{x} is not a position (m)"));
    }
    if ev.sections.len() + ev.sections_x_m.len() > 10_000 {
        bad(
            "events.sections",
            format!(
                "{} stations: at most 10000",
                ev.sections.len() + ev.sections_x_m.len()
            ),
        );
    }
    if let Some(z) = ev.moment_z_m.filter(|z| !z.is_finite()) {
        bad("events.moment_z_m", format!("{z} is not a height (m)"));
    }
    if ev.moment_z_m.is_some() && ev.moment_reference == MomentReference::NeutralAxis {
        bad(
            "events.moment_z_m",
            "a height cannot be given with moment_reference = \"neutral-axis\" (each \
             cut's own)"
                .into(),
        );
    }

    let o = &c.output;
    if o.dir.as_os_str().is_empty() {
        bad("output.dir", "empty".into());
    }
    if o.plots && !cfg!(feature = "plots") {
        bad(
            "output.plots",
            "this build of seaload has no plots (cargo feature `plots`): set it to false".into(),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn job(text: &str) -> Result<Job, ConfigError> {
        let c = RunConfig::parse(text, "c.toml")?;
        Job::new(
            c,
            &ConfigSource {
                name: "c.toml".into(),
                text: text.into(),
                base: PathBuf::from("."),
            },
            RunContext::default(),
        )
    }

    #[test]
    fn empty_file_is_the_default_case() {
        let c = RunConfig::parse("", "x.toml").unwrap();
        assert_eq!(c, RunConfig::default());
        assert_eq!(c.hydro.omega.values().len(), 40);
        assert_eq!(c.environment.depth.metres(), None);
        assert!(job("").is_ok());
    }

    #[test]
    fn design_example_parses() {
        let text = r#"
[model]
path = "ship.bdf"
units = "m-kg-s"
hull = "auto"
axes = "x-forward,z-up"

[environment]
rho = 1025.0
g = 9.81
depth = "infinite"

[hydro]
omega = { min = 0.2, max = 2.0, count = 40 }
headings_deg = [180.0]
panels = 2000

[sea]
kind = "jonswap"
hs = 10.0
tp = 12.0
gamma = 3.3
heading_deg = 180.0
seed = 1

[simulation]
duration = 200.0
dt = 0.05
radiation = "convolution"
froude_krylov = "nonlinear"

[events]
select = ["max:vbm@0.5", "min:vbm@0.5"]

[output]
dir = "seaload-out"
decks = ["bdf", "inp"]
"#;
        let mut c = RunConfig::parse(text, "x.toml").unwrap();
        c.resolve_paths(Path::new("/data"));
        assert_eq!(c.model.path.as_deref(), Some(Path::new("/data/ship.bdf")));
        let d = RunConfig::parse("[environment]\ndepth = 50\n", "x").unwrap();
        assert_eq!(d.environment.depth.metres(), Some(50.0));
    }

    #[test]
    fn huge_values_are_shown_in_scientific_notation() {
        assert_eq!(
            short_numbers(&format!("{}: degrees between -720 and 720", 1e300)),
            "1e300: degrees between -720 and 720"
        );
        assert_eq!(short_numbers("-2.5: at most 1-5"), "-2.5: at most 1-5");
        let e = job("[hydro]\nheadings_deg = [1e300]\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("1e300: headings") && e.len() < 300, "{e}");
    }

    #[test]
    fn the_default_echo_is_the_documented_one() {
        // summary.json's `config`: the same keys and words as the TOML
        let v = serde_json::to_value(RunConfig::default()).unwrap();
        assert_eq!(v["model"]["fixture"], "frigate");
        assert_eq!(v["model"]["units"], "m-kg-s");
        assert_eq!(v["model"]["hull"], "auto");
        assert_eq!(v["model"]["axes"], "x-forward,z-up");
        assert_eq!(v["environment"]["depth"], "infinite");
        assert_eq!(v["sea"]["kind"], "jonswap");
        assert_eq!(v["simulation"]["radiation"], "convolution");
        assert_eq!(v["simulation"]["froude_krylov"], "nonlinear");
        assert_eq!(v["simulation"]["surface"], "struct");
        assert_eq!(v["simulation"]["horizontal"], "prescribed");
        assert_eq!(v["events"]["select"][0], "max:vbm@0.5");
        assert_eq!(v["output"]["decks"][1], "inp");
        assert_eq!(v["output"]["gravity"], "grav");
        assert_eq!(v["output"]["model"], "auto");
        // and it reads back
        let text = toml::to_string(&RunConfig::default()).unwrap();
        assert_eq!(RunConfig::parse(&text, "x").unwrap(), RunConfig::default());
    }

    #[test]
    fn form_errors_name_key_line_and_column() {
        let e = RunConfig::parse("[sea]\nhs = 4.0\nheigth = 3\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("c.toml:3:1: sea.heigth: unknown field"),
            "{e}"
        );
        let e = RunConfig::parse("[sea]\nhs = \"big\"\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("c.toml:2:6: sea.hs: "), "{e}");
        let e = RunConfig::parse("[simulation]\nradiation = \"fft\"\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("c.toml:2:13: simulation.radiation: unknown variant"),
            "{e}"
        );
        let e = RunConfig::parse("[wind]\nspeed = 3\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("wind") && e.contains(":1:"), "{e}");
        let e = RunConfig::parse("[model]\nunits = \"furlong\"\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("c.toml:2:9: model.units: unknown unit system"),
            "{e}"
        );
        let e = RunConfig::parse(
            "[events]\nselect = [\"max:vbm@0.5\", \"max:wind\"]\n",
            "c.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("c.toml:2:10: events.select: "), "{e}");
        assert!(e.contains("wind"), "{e}");
        let e = RunConfig::parse("[model]\nhull = \"pid:x\"\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("c.toml:2:8: model.hull: "), "{e}");
    }

    #[test]
    fn forward_speeds_are_checked_at_their_keys() {
        assert!(job("[simulation]\nspeed_kn = 12\n").is_ok());
        assert!(job("[simulation]\nspeed_kn = 12\n[hydro]\nspeeds_kn = [0, 12]\n").is_ok());
        for (text, key, words) in [
            (
                "[simulation]\nspeed_kn = -1\n",
                "simulation.speed_kn",
                "from 0 to",
            ),
            (
                "[simulation]\nspeed_kn = 100\n",
                "simulation.speed_kn",
                "from 0 to",
            ),
            (
                "[hydro]\nspeeds_kn = [0, 10]\n[simulation]\nspeed_kn = 8\n",
                "hydro.speeds_kn",
                "does not hold the simulation's speed 8",
            ),
            (
                "[hydro]\nspeeds_kn = [0, 5, 5]\n",
                "hydro.speeds_kn",
                "listed twice",
            ),
            (
                "[hydro]\nspeeds_kn = [0, -3]\n",
                "hydro.speeds_kn",
                "from 0 to",
            ),
            (
                "[simulation]\nspeed_kn = 6\nradiation = \"state-space\"\n",
                "simulation.radiation",
                "zero-speed only",
            ),
        ] {
            let e = job(text).err().unwrap_or_else(|| panic!("{text} accepted"));
            let p = e
                .problems
                .iter()
                .find(|p| p.key == key)
                .unwrap_or_else(|| panic!("{text}: {e}"));
            assert!(p.message.contains(words), "{text}: {}", p.message);
            assert!(p.position.is_some(), "{text}: no line and column");
        }
    }

    #[test]
    fn value_errors_are_all_reported_at_their_keys() {
        let text = "[sea]\nhs = 0.0\ngamma = 40\n\n[simulation]\nduration = 10.0\ndt = 20.0\n";
        let e = job(text).unwrap_err();
        let keys: Vec<&str> = e.problems.iter().map(|p| p.key.as_str()).collect();
        assert_eq!(keys, ["sea.hs", "simulation.dt"], "{e}");
        assert_eq!(e.problems[0].position, Some((2, 6)));
        assert_eq!(e.problems[1].position, Some((7, 6)));
        // gamma is checked once Hs passes
        let e = job("[sea]\ngamma = 40\n").unwrap_err().to_string();
        assert!(e.starts_with("c.toml:2:9: sea.gamma: 40"), "{e}");
        // a problem of two keys is reported at the one the file sets
        let e = job("[simulation]\nduration = 0.01\n").unwrap_err();
        assert_eq!(e.problems[0].key, "simulation.duration");
        assert_eq!(e.problems[0].position, Some((2, 12)));
        let e = job("[environment]\ndepth = 50\n").unwrap_err().to_string();
        assert!(
            e.contains("c.toml:2:9: environment.depth: finite depth"),
            "{e}"
        );
        for (text, key) in [
            ("[hydro]\nheadings_deg = [1e300]\n", "hydro.headings_deg"),
            ("[sea]\nheading_deg = 1e20\n", "sea.heading_deg"),
            ("[hydro]\npanels = 100000\n", "hydro.panels"),
            ("[sea]\ncomponents = 100000000\n", "sea.components"),
            ("[simulation]\nduration = 1e9\n", "simulation.duration"),
            ("[simulation]\ndt = 1e-300\n", "simulation.dt"),
            ("[simulation]\nmemory = 0.01\n", "simulation.memory"),
        ] {
            let e = job(text).unwrap_err();
            assert_eq!(e.problems[0].key, key, "{text}: {e}");
            assert_eq!(e.problems[0].position.map(|p| p.0), Some(2), "{text}: {e}");
        }
    }
}
