//! The TOML configuration of `seaload run` (DESIGN.md §4, formats/run.md): every key
//! optional, the defaults give the built-in case (the frigate fixture in Hs = 10 m head
//! seas); an unknown key or a wrong type is an error naming the key, line and column.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::CliError;

/// The whole configuration.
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
    /// Built-in ship when no path is given: `frigate`, `wigley` or `barge`.
    pub fixture: String,
    /// The deck's unit system.
    pub units: String,
    /// Outer shell selection: `auto`, `pid:1,2` or `set:NAME`.
    pub hull: String,
    /// Ship axes of the deck; only `x-forward,z-up` (y to port) is supported.
    pub axes: String,
    /// Gauss points per direction on the hull's quadrilaterals (1 to 5).
    pub gauss_order: usize,
}

impl Default for ModelConfig {
    fn default() -> Self {
        ModelConfig {
            path: None,
            fixture: "frigate".into(),
            units: "m-kg-s".into(),
            hull: "auto".into(),
            axes: "x-forward,z-up".into(),
            gauss_order: 2,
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
            depth: Depth::Word("infinite".into()),
        }
    }
}

/// A water depth: the word `infinite` or metres.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum Depth {
    /// Metres.
    Metres(f64),
    /// `"infinite"`.
    Word(String),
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
    /// Cache folder of solved databases (default: the user's cache folder, see
    /// formats/run.md); `""` turns caching off.
    pub cache: Option<PathBuf>,
}

impl Default for HydroConfig {
    fn default() -> Self {
        HydroConfig {
            omega: OmegaRange::default(),
            headings_deg: vec![180.0],
            panels: 2000,
            lid: true,
            cache: None,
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
    /// `regular`, `jonswap`, `pierson-moskowitz` or `ittc`.
    pub kind: String,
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
            kind: "jonswap".into(),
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
    /// `convolution` or `state-space`.
    pub radiation: String,
    /// Memory length of the convolution (s).
    pub memory: f64,
    /// `nonlinear` or `linear`.
    pub froude_krylov: String,
    /// Integrate the pressures on `struct` (the FEM outer shell) or `hydro` (the panel mesh).
    pub surface: String,
    /// Also run the other Froude–Krylov mode, for the linear vs nonlinear comparison.
    pub compare_linear: bool,
    /// Also run on the other integration surface (FEM shell against hydro mesh).
    pub compare_surfaces: bool,
    /// Linear roll damping (N·m·s/rad).
    pub roll_damping_linear: f64,
    /// Quadratic roll damping (N·m·s²/rad²).
    pub roll_damping_quadratic: f64,
    /// Surge, sway and yaw: `prescribed` (their frequency-domain responses, so that the
    /// ship does not drift, as the method does) or `free`.
    pub horizontal: String,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        SimulationConfig {
            duration: 200.0,
            dt: 0.05,
            radiation: "convolution".into(),
            memory: 40.0,
            froude_krylov: "nonlinear".into(),
            surface: "struct".into(),
            compare_linear: true,
            compare_surfaces: true,
            roll_damping_linear: 0.0,
            roll_damping_quadratic: 0.0,
            horizontal: "prescribed".into(),
        }
    }
}

/// `[events]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct EventsConfig {
    /// `max:QUANTITY` / `min:QUANTITY`, e.g. `max:vbm@0.5` (formats/run.md).
    pub select: Vec<String>,
    /// Explicit instants (s).
    pub times: Vec<f64>,
    /// Minimum spacing between two events (s).
    pub min_spacing: f64,
}

impl Default for EventsConfig {
    fn default() -> Self {
        EventsConfig {
            select: vec!["max:vbm@0.5".into(), "min:vbm@0.5".into()],
            times: Vec::new(),
            min_spacing: 5.0,
        }
    }
}

/// `[output]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputConfig {
    /// Output folder, relative to the working directory.
    pub dir: PathBuf,
    /// Load decks to write: `bdf`, `inp`.
    pub decks: Vec<String>,
    /// Draw the PNG plots.
    pub plots: bool,
    /// Gravity in the decks: `grav` (GRAV / *DLOAD GRAV: the solver applies it to its own
    /// mass) or `nodal` (seaload's nodal masses times g as FORCE / *CLOAD, so that the
    /// case balances on seaload's mass exactly, whatever the solver's mass).
    pub gravity: String,
}

impl Default for OutputConfig {
    fn default() -> Self {
        OutputConfig {
            dir: PathBuf::from("seaload-out"),
            decks: vec!["bdf".into(), "inp".into()],
            plots: true,
            gravity: "grav".into(),
        }
    }
}

/// 1-based line and column of byte `offset` in `text`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

impl RunConfig {
    /// Parses the TOML `text` of file `name`, then checks the values; paths stay as
    /// written (see [`RunConfig::resolve_paths`]).
    pub fn parse(text: &str, name: &str) -> Result<RunConfig, CliError> {
        let config: RunConfig = toml::from_str(text).map_err(|e| {
            let (at, line) = e
                .span()
                .map(|s| {
                    let (l, c) = line_col(text, s.start);
                    let line = text.lines().nth(l - 1).unwrap_or("").trim().to_string();
                    (format!(":{l}:{c}"), line)
                })
                .unwrap_or_default();
            let message = e.message().trim().to_string();
            let shown = if line.is_empty() {
                String::new()
            } else {
                format!(" (in `{line}`)")
            };
            CliError::input(format!("error: {name}{at}: {message}{shown}"))
        })?;
        config
            .check()
            .map_err(|m| CliError::input(format!("error: {name}: {m}")))?;
        Ok(config)
    }

    /// Reads and parses a configuration file.
    pub fn read(path: &Path) -> Result<RunConfig, CliError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::input(format!("error: {}: {e}", path.display())))?;
        let mut c = Self::parse(&text, &path.display().to_string())?;
        c.resolve_paths(path.parent().unwrap_or(Path::new(".")));
        Ok(c)
    }

    /// Makes a relative model path relative to `base` (the configuration's folder).
    pub fn resolve_paths(&mut self, base: &Path) {
        if let Some(p) = &self.model.path
            && p.is_relative()
        {
            self.model.path = Some(base.join(p));
        }
    }

    /// The depth in metres, None for infinite.
    pub fn depth_m(&self) -> Option<f64> {
        match &self.environment.depth {
            Depth::Metres(h) => Some(*h),
            Depth::Word(_) => None,
        }
    }

    /// Value checks; the message names the key.
    fn check(&self) -> Result<(), String> {
        let positive = |key: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{key} = {v}: must be a positive number"))
            }
        };
        let non_negative = |key: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(format!("{key} = {v}: must be zero or positive"))
            }
        };
        let one_of = |key: &str, v: &str, allowed: &[&str]| {
            if allowed.contains(&v) {
                Ok(())
            } else {
                Err(format!(
                    "{key} = \"{v}\": use one of {}",
                    allowed
                        .iter()
                        .map(|a| format!("\"{a}\""))
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            }
        };
        let m = &self.model;
        if m.path.is_none() {
            one_of("model.fixture", &m.fixture, &["frigate", "wigley", "barge"])?;
        }
        one_of("model.axes", &m.axes, &["x-forward,z-up"])?;
        if !(1..=5).contains(&m.gauss_order) {
            return Err(format!(
                "model.gauss_order = {}: use 1 to 5 points per direction",
                m.gauss_order
            ));
        }
        let e = &self.environment;
        positive("environment.rho", e.rho)?;
        positive("environment.g", e.g)?;
        match &e.depth {
            Depth::Metres(h) => positive("environment.depth", *h)?,
            Depth::Word(w) if w == "infinite" => {}
            Depth::Word(w) => {
                return Err(format!(
                    "environment.depth = \"{w}\": use \"infinite\" or a depth in metres"
                ));
            }
        }
        let h = &self.hydro;
        positive("hydro.omega.min", h.omega.min)?;
        positive("hydro.omega.max", h.omega.max)?;
        if h.omega.max <= h.omega.min || h.omega.count < 2 {
            return Err(format!(
                "hydro.omega = {{ min = {}, max = {}, count = {} }}: need max > min and count ≥ 2",
                h.omega.min, h.omega.max, h.omega.count
            ));
        }
        if h.headings_deg.is_empty() || h.headings_deg.iter().any(|b| !b.is_finite()) {
            return Err("hydro.headings_deg: give at least one finite heading".into());
        }
        if h.panels < 50 {
            return Err(format!(
                "hydro.panels = {}: use at least 50 panels",
                h.panels
            ));
        }
        let s = &self.sea;
        one_of(
            "sea.kind",
            &s.kind,
            &["regular", "jonswap", "pierson-moskowitz", "ittc"],
        )?;
        non_negative("sea.hs", s.hs)?;
        positive("sea.tp", s.tp)?;
        positive("sea.gamma", s.gamma)?;
        if !s.heading_deg.is_finite() {
            return Err("sea.heading_deg: must be finite".into());
        }
        if s.components == 0 {
            return Err("sea.components = 0: need at least one component".into());
        }
        non_negative("sea.ramp", s.ramp)?;
        let t = &self.simulation;
        positive("simulation.duration", t.duration)?;
        positive("simulation.dt", t.dt)?;
        if t.dt > t.duration {
            return Err(format!(
                "simulation.dt = {}: longer than the duration {}",
                t.dt, t.duration
            ));
        }
        positive("simulation.memory", t.memory)?;
        one_of(
            "simulation.radiation",
            &t.radiation,
            &["convolution", "state-space"],
        )?;
        one_of(
            "simulation.froude_krylov",
            &t.froude_krylov,
            &["nonlinear", "linear"],
        )?;
        one_of("simulation.surface", &t.surface, &["struct", "hydro"])?;
        one_of(
            "simulation.horizontal",
            &t.horizontal,
            &["prescribed", "free"],
        )?;
        if let Some(tz) = s.tz {
            positive("sea.tz", tz)?;
        }
        non_negative("simulation.roll_damping_linear", t.roll_damping_linear)?;
        non_negative(
            "simulation.roll_damping_quadratic",
            t.roll_damping_quadratic,
        )?;
        let ev = &self.events;
        non_negative("events.min_spacing", ev.min_spacing)?;
        if let Some(x) = ev.times.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
            return Err(format!("events.times: {x} is not a time ≥ 0 (s)"));
        }
        one_of("output.gravity", &self.output.gravity, &["grav", "nodal"])?;
        for d in &self.output.decks {
            one_of("output.decks", d, &["bdf", "inp"])?;
        }
        if self.output.dir.as_os_str().is_empty() {
            return Err("output.dir: empty".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_file_is_the_default_case() {
        let c = RunConfig::parse("", "x.toml").unwrap();
        assert_eq!(c, RunConfig::default());
        assert_eq!(c.hydro.omega.values().len(), 40);
        assert_eq!(c.depth_m(), None);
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
        let d = RunConfig::parse("[environment]\ndepth = 50.0\n", "x").unwrap();
        assert_eq!(d.depth_m(), Some(50.0));
    }

    #[test]
    fn unknown_key_names_key_line_and_column() {
        let e = RunConfig::parse("[sea]\nhs = 4.0\nheigth = 3\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("c.toml:3:1"), "{e}");
        assert!(e.contains("heigth"), "{e}");
        let e = RunConfig::parse("[sea]\nhs = \"big\"\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("c.toml:2:"), "{e}");
        let e = RunConfig::parse("[simulation]\nradiation = \"fft\"\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("simulation.radiation"), "{e}");
        let e = RunConfig::parse("[wind]\nspeed = 3\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("wind") && e.contains(":1:"), "{e}");
    }
}
