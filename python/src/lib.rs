//! `seaload._seaload`: the Python face of the seaload library, kept thin. Every call goes
//! to the library (`seaload::pipeline`, `seaload::deck`, `seaload::loads`); this crate only
//! turns its values into Python ones (numpy arrays, dicts) and its errors into the
//! exceptions of `seaload.errors`. The Python package `seaload` (python/seaload/) wraps
//! it: progress bars, pandas frames, the documented signatures.
//!
//! Conventions are the library's (SI units, model frame, `exp(−iωt)`, β the direction of
//! propagation, added mass `[w][i][j]` the force on dof `i` due to the motion of dof `j`,
//! WAMIT's order: `"force,motion"`).

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use numpy::ndarray::{Array2, Array3};
use numpy::{Complex64, IntoPyArray};
use pyo3::BoundObject;
use pyo3::exceptions::{PyKeyboardInterrupt, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use seaload::bem::results::{ComplexArray, HydroResults};
use seaload::cancel::CancelFlag;
use seaload::loads::{CheckFilesError, CheckFilesOptions};
use seaload::model::Model;
use seaload::pipeline::{
    ConfigError, ConfigSource, DirSink, ErrorKind, Job, MemorySink, OutputDirError, OutputSink,
    Pipeline, PipelineError, Progress, Reporter, RunConfig, RunContext, RunOutcome, Stage, Warning,
};
use seaload::source::ReadError;
use seaload::units::UnitSystem;

// ---------------------------------------------------------------------------------------
// Errors: the library's, as the exceptions of seaload.errors (defined in Python so that
// they carry their fields as attributes and can be caught by their base classes)

/// An exception of `seaload.errors` named `name`, made with `message` and the keyword
/// arguments `fields`.
fn raise(py: Python<'_>, name: &str, message: String, fields: Vec<(&str, Py<PyAny>)>) -> PyErr {
    let made = (|| -> PyResult<PyErr> {
        let class = py.import("seaload.errors")?.getattr(name)?;
        let kwargs = PyDict::new(py);
        for (k, v) in fields {
            kwargs.set_item(k, v)?;
        }
        let value = class.call((message.clone(),), Some(&kwargs))?;
        Ok(PyErr::from_value(value))
    })();
    // the module is part of the package: failing to import it is itself the error
    made.unwrap_or_else(|e| e)
}

fn obj<'py, T: IntoPyObject<'py>>(py: Python<'py>, v: T) -> Py<PyAny> {
    match v.into_pyobject(py) {
        Ok(b) => b.into_any().unbind(),
        Err(_) => py.None(),
    }
}

/// A configuration's problems as `seaload.errors.ConfigError` (file, line, column and key
/// of the first problem; every problem in `problems`). `with_positions` is false for a
/// configuration built from keyword arguments, whose positions would point into a text
/// the user never saw.
fn config_error(py: Python<'_>, e: &ConfigError, with_positions: bool) -> PyErr {
    let problems = PyList::empty(py);
    let mut first: Option<(String, Option<(usize, usize)>)> = None;
    let mut message = String::new();
    for (i, p) in e.problems.iter().enumerate() {
        let position = if with_positions { p.position } else { None };
        let d = PyDict::new(py);
        let _ = d.set_item("key", &p.key);
        let _ = d.set_item("line", position.map(|(l, _)| l));
        let _ = d.set_item("column", position.map(|(_, c)| c));
        let _ = d.set_item("message", &p.message);
        let _ = problems.append(d);
        if first.is_none() {
            first = Some((p.key.clone(), position));
        }
        if i > 0 {
            message.push('\n');
        }
        message.push_str(&e.file);
        if let Some((l, c)) = position {
            message.push_str(&format!(":{l}:{c}"));
        }
        message.push_str(&format!(": {}: {}", p.key, p.message));
    }
    let (key, position) = first.unwrap_or_else(|| ("configuration".into(), None));
    raise(
        py,
        "ConfigError",
        message,
        vec![
            ("file", obj(py, e.file.clone())),
            ("line", obj(py, position.map(|(l, _)| l))),
            ("column", obj(py, position.map(|(_, c)| c))),
            ("key", obj(py, key)),
            ("problems", problems.into_any().unbind()),
        ],
    )
}

/// A deck that could not be read as `seaload.errors.DeckError`: the rendered diagnostics
/// as the message, the first one's file, line, column, card and field as attributes.
fn deck_error(py: Python<'_>, e: &ReadError) -> PyErr {
    let first = e.diagnostics.first();
    let (file, line, column) = match first {
        Some(d) => match (d.span, &d.path) {
            (Some(span), _) => {
                let at = e.sources.location(span);
                (
                    Some(at.path.display().to_string()),
                    Some(at.line),
                    Some(at.column),
                )
            }
            (None, Some(p)) => (Some(p.display().to_string()), None, None),
            (None, None) => (None, None, None),
        },
        None => (None, None, None),
    };
    let card = first.and_then(|d| d.card.clone());
    let field = first.and_then(|d| d.field.as_ref().map(|(_, name)| name.clone()));
    raise(
        py,
        "DeckError",
        e.to_string(),
        vec![
            ("file", obj(py, file)),
            ("line", obj(py, line)),
            ("column", obj(py, column)),
            ("card", obj(py, card)),
            ("field", obj(py, field)),
        ],
    )
}

/// A run that stopped, as the most specific exception: a deck or configuration error,
/// a `KeyboardInterrupt` when cancelled, else `seaload.errors.RunError` naming the stage.
fn pipeline_error(py: Python<'_>, e: &PipelineError, config_positions: bool) -> PyErr {
    match &e.kind {
        ErrorKind::Read(r) => deck_error(py, r),
        ErrorKind::Config(c) => config_error(py, c, config_positions),
        ErrorKind::Cancelled => PyKeyboardInterrupt::new_err(format!(
            "seaload run cancelled at stage {} (the files written so far are complete; \
             summary.json names the stage)",
            e.stage.name()
        )),
        _ => raise(
            py,
            "RunError",
            e.to_string(),
            vec![
                ("stage", obj(py, e.stage.name())),
                (
                    "check_failed",
                    obj(py, e.class() != seaload::pipeline::ErrorClass::BadInput),
                ),
            ],
        ),
    }
}

// ---------------------------------------------------------------------------------------
// Values: JSON through Python's json module, arrays through numpy

/// A serialisable value as the Python object `json.loads` makes of its JSON.
fn to_python<T: serde::Serialize>(py: Python<'_>, value: &T) -> PyResult<Py<PyAny>> {
    let text = serde_json::to_string(value)
        .map_err(|e| PyValueError::new_err(format!("cannot convert a result: {e}")))?;
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

fn vec1(py: Python<'_>, v: Vec<f64>) -> Py<PyAny> {
    v.into_pyarray(py).into_any().unbind()
}

fn ids1(py: Python<'_>, v: Vec<i64>) -> Py<PyAny> {
    v.into_pyarray(py).into_any().unbind()
}

/// `rows × cols` values, row by row, as a 2-D array.
fn arr2(py: Python<'_>, rows: usize, cols: usize, data: Vec<f64>) -> PyResult<Py<PyAny>> {
    let a = Array2::from_shape_vec((rows, cols), data)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any().unbind())
}

fn mat6_stack(py: Python<'_>, m: &[[[f64; 6]; 6]]) -> PyResult<Py<PyAny>> {
    let data: Vec<f64> = m.iter().flatten().flatten().copied().collect();
    let a = Array3::from_shape_vec((m.len(), 6, 6), data)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any().unbind())
}

fn mat6(py: Python<'_>, m: &[[f64; 6]; 6]) -> PyResult<Py<PyAny>> {
    arr2(py, 6, 6, m.iter().flatten().copied().collect())
}

/// `[w][b]` 6×6 matrices as an array `[nw, nb, 6, 6]`.
fn mat6_table(py: Python<'_>, m: &[Vec<[[f64; 6]; 6]>]) -> PyResult<Py<PyAny>> {
    let nb = m.first().map_or(0, |r| r.len());
    if m.iter().any(|r| r.len() != nb) {
        return Err(PyValueError::new_err("ragged matrix table"));
    }
    let data: Vec<f64> = m.iter().flatten().flatten().flatten().copied().collect();
    let a = numpy::ndarray::Array4::from_shape_vec((m.len(), nb, 6, 6), data)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any().unbind())
}

/// `[w][b][6]` complex amplitudes as a complex array of that shape.
fn complex3(py: Python<'_>, c: &ComplexArray) -> PyResult<Py<PyAny>> {
    let nw = c.re.len();
    let nb = c.re.first().map_or(0, |r| r.len());
    let mut data = Vec::with_capacity(nw * nb * 6);
    for (re_w, im_w) in c.re.iter().zip(&c.im) {
        if re_w.len() != nb || im_w.len() != nb {
            return Err(PyValueError::new_err("ragged complex array"));
        }
        for (re, im) in re_w.iter().zip(im_w) {
            for j in 0..6 {
                data.push(Complex64::new(re[j], im[j]));
            }
        }
    }
    let a = Array3::from_shape_vec((nw, nb, 6), data)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any().unbind())
}

// ---------------------------------------------------------------------------------------
// The model

/// A deck as read (SI units, the model frame): nodes, elements and the mass summary.
///
/// Made by `seaload.read_model`.
#[pyclass(module = "seaload", name = "Model", frozen)]
struct PyModel {
    model: Model,
    path: String,
    allow_unread_mass: bool,
}

#[pymethods]
impl PyModel {
    /// The deck's path as given.
    #[getter]
    fn path(&self) -> &str {
        &self.path
    }

    /// `"bdf"` or `"inp"`.
    #[getter]
    fn format(&self) -> &'static str {
        match self.model.format {
            seaload::model::DeckFormat::Bdf => "bdf",
            seaload::model::DeckFormat::Inp => "inp",
        }
    }

    /// The unit system the deck was read in (values here are SI).
    #[getter]
    fn units(&self) -> String {
        self.model.units.to_string()
    }

    /// Node ids, in deck order (int64 array `[n]`).
    #[getter]
    fn node_ids(&self, py: Python<'_>) -> Py<PyAny> {
        ids1(py, self.model.nodes.iter().map(|n| n.id as i64).collect())
    }

    /// Node positions in the model's basic frame (m, float64 array `[n, 3]`), in the order
    /// of `node_ids`.
    #[getter]
    fn coords(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let data = self
            .model
            .nodes
            .iter()
            .flat_map(|n| n.position_model.coords.iter().copied().collect::<Vec<_>>())
            .collect();
        arr2(py, self.model.nodes.len(), 3, data)
    }

    /// Elements by card (`CQUAD4`, `S4`, `CBAR`, ...): a dict of card name to `(ids,
    /// nodes)`, `ids` an int64 array `[m]` and `nodes` an int64 array `[m, k]` of node ids
    /// (k the card's node count; cards whose elements have different counts, such as a
    /// CPENTA with or without midside nodes, are padded with 0).
    #[getter]
    fn elements<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let mut by_card: BTreeMap<&str, (Vec<i64>, Vec<Vec<i64>>)> = BTreeMap::new();
        for e in &self.model.elements {
            let entry = by_card.entry(e.card.name()).or_default();
            entry.0.push(e.id as i64);
            entry.1.push(e.nodes.iter().map(|&n| n as i64).collect());
        }
        let out = PyDict::new(py);
        for (card, (ids, nodes)) in by_card {
            let k = nodes.iter().map(|n| n.len()).max().unwrap_or(0);
            let m = nodes.len();
            let mut flat = Vec::with_capacity(m * k);
            for n in &nodes {
                flat.extend(n.iter().copied());
                flat.extend(std::iter::repeat_n(0, k - n.len()));
            }
            let conn = Array2::from_shape_vec((m, k), flat)
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
            let pair = PyTuple::new(
                py,
                [
                    ids.into_pyarray(py).into_any(),
                    conn.into_pyarray(py).into_any(),
                ],
            )?;
            out.set_item(card, pair)?;
        }
        Ok(out)
    }

    /// How many elements of each kind (`shell`, `beam`, ... as `seaload info` counts them).
    #[getter]
    fn element_counts(&self) -> BTreeMap<String, usize> {
        self.model.element_counts()
    }

    /// Cards the reader does not support, by name, with their count.
    #[getter]
    fn unsupported(&self) -> BTreeMap<String, usize> {
        self.model.unsupported.clone()
    }

    /// The reader's warnings.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.model.warnings.clone()
    }

    /// The rigid-body mass of the model: a dict with `total_kg` (float), `cg_m` (array
    /// `[3]`, model frame) and `inertia_cg_kgm2` (array `[3, 3]` about the CG, products
    /// with the minus sign). Raises `MassError` when cards that carry mass were not read
    /// (unless `read_model(..., allow_unread_mass=True)`) or a reference is missing.
    #[getter]
    fn mass<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let at = |e: &seaload::model::mass::MassError| {
            if e.located() {
                String::new()
            } else {
                format!("{}: ", self.path)
            }
        };
        seaload::model::mass::check_unread_mass(&self.model, self.allow_unread_mass).map_err(
            |e| {
                raise(
                    py,
                    "MassError",
                    format!(
                        "{}{e}; read_model(..., allow_unread_mass=True) goes on without it",
                        at(&e)
                    ),
                    vec![("file", obj(py, self.path.clone()))],
                )
            },
        )?;
        let masses = seaload::model::mass::mass_model(&self.model).map_err(|e| {
            raise(
                py,
                "MassError",
                format!("{}{e}", at(&e)),
                vec![("file", obj(py, self.path.clone()))],
            )
        })?;
        let p = masses.properties();
        let out = PyDict::new(py);
        out.set_item("total_kg", p.total)?;
        out.set_item(
            "cg_m",
            vec1(py, p.cg_model.coords.iter().copied().collect()),
        )?;
        let inertia: Vec<f64> = (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .map(|(i, j)| p.inertia_cg_model[(i, j)])
            .collect();
        out.set_item("inertia_cg_kgm2", arr2(py, 3, 3, inertia)?)?;
        Ok(out)
    }

    fn __len__(&self) -> usize {
        self.model.nodes.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<seaload.Model {}: {} nodes, {} elements, {}>",
            self.path,
            self.model.nodes.len(),
            self.model.elements.len(),
            self.model.units
        )
    }
}

/// The symbols of INCLUDE paths: the process's environment, then the caller's.
fn symbols(extra: Option<HashMap<String, String>>) -> HashMap<String, String> {
    let mut s: HashMap<String, String> = std::env::vars().collect();
    s.extend(extra.unwrap_or_default());
    s
}

fn units_of(units: &str) -> PyResult<UnitSystem> {
    units
        .parse()
        .map_err(|e| PyValueError::new_err(format!("units: {e}")))
}

/// Reads a Nastran (.bdf, .dat, .nas, .bulk) or Abaqus (.inp) deck.
#[pyfunction]
#[pyo3(signature = (path, units = "m-kg-s", partial = false, allow_unread_mass = false, symbols = None))]
fn read_model(
    py: Python<'_>,
    path: PathBuf,
    units: &str,
    partial: bool,
    allow_unread_mass: bool,
    symbols: Option<HashMap<String, String>>,
) -> PyResult<PyModel> {
    let opts = seaload::bdf::ReadOptions {
        units: units_of(units)?,
        symbols: self::symbols(symbols),
        partial,
        ..Default::default()
    };
    let read = py.detach(|| seaload::deck::read_deck(&path, &opts));
    let model = read.map_err(|e| deck_error(py, &e))?;
    Ok(PyModel {
        model,
        path: path.display().to_string(),
        allow_unread_mass,
    })
}

// ---------------------------------------------------------------------------------------
// The configuration

/// A run's configuration, checked in full when it is made (the keys, values and
/// combinations of formats/run.md).
///
/// `Config.from_toml(path)` reads a file; `Config(model={...}, sea={...}, ...)` takes the
/// same sections as keyword arguments, each a dict of the file's keys; `Config()` is the
/// built-in case.
#[pyclass(module = "seaload", name = "Config", frozen)]
#[derive(Clone)]
struct PyConfig {
    config: RunConfig,
    source: ConfigSource,
    /// Whether the source's positions are the user's (a file or a text) or ours.
    positions: bool,
}

impl PyConfig {
    fn checked(
        py: Python<'_>,
        config: RunConfig,
        source: ConfigSource,
        positions: bool,
    ) -> PyResult<PyConfig> {
        Job::new(config.clone(), &source, RunContext::default())
            .map_err(|e| config_error(py, &e, positions))?;
        Ok(PyConfig {
            config,
            source,
            positions,
        })
    }

    fn job(&self, py: Python<'_>, context: RunContext) -> PyResult<Job> {
        Job::new(self.config.clone(), &self.source, context)
            .map_err(|e| config_error(py, &e, self.positions))
    }
}

/// A Python value as a TOML value (dicts, lists, str, bool, int, float, paths).
fn toml_value(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            let k: String = k
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("{key}: keys must be strings")))?;
            let sub = format!("{key}.{k}");
            t.insert(k, toml_value(&sub, &x)?);
        }
        return Ok(toml::Value::Table(t));
    }
    if let Ok(l) = v.cast::<PyList>() {
        return l
            .iter()
            .map(|x| toml_value(key, &x))
            .collect::<PyResult<Vec<_>>>()
            .map(toml::Value::Array);
    }
    if let Ok(l) = v.cast::<PyTuple>() {
        return l
            .iter()
            .map(|x| toml_value(key, &x))
            .collect::<PyResult<Vec<_>>>()
            .map(toml::Value::Array);
    }
    // os.PathLike
    if let Ok(p) = v.extract::<PathBuf>() {
        return Ok(toml::Value::String(p.display().to_string()));
    }
    Err(PyTypeError::new_err(format!(
        "{key}: a {} cannot be a configuration value (str, int, float, bool, list, dict, path)",
        v.get_type().name()?
    )))
}

#[pymethods]
impl PyConfig {
    /// `Config(model={"fixture": "barge"}, sea={"hs": 6.0}, ...)`: the sections of the
    /// TOML file as dicts; unknown keys and bad values raise `ConfigError` naming the
    /// dotted key. Relative paths are relative to the current folder.
    #[new]
    #[pyo3(signature = (**sections))]
    fn new(py: Python<'_>, sections: Option<&Bound<'_, PyDict>>) -> PyResult<PyConfig> {
        let mut table = toml::Table::new();
        if let Some(s) = sections {
            for (k, v) in s.iter() {
                let k: String = k.extract()?;
                let value = toml_value(&k, &v)?;
                table.insert(k, value);
            }
        }
        let text = toml::to_string(&table)
            .map_err(|e| PyValueError::new_err(format!("configuration: {e}")))?;
        let name = "Config(...)";
        let config = RunConfig::parse(&text, name).map_err(|e| config_error(py, &e, false))?;
        let source = ConfigSource {
            name: name.into(),
            text,
            base: PathBuf::from("."),
        };
        PyConfig::checked(py, config, source, false)
    }

    /// Reads and checks a TOML configuration file (formats/run.md); relative paths in it
    /// are relative to its folder. Problems raise `ConfigError` with the file, line and
    /// column.
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: PathBuf) -> PyResult<PyConfig> {
        let (config, source) = RunConfig::read(&path).map_err(|e| config_error(py, &e, true))?;
        PyConfig::checked(py, config, source, true)
    }

    /// A configuration from TOML text; `name` is the file name its errors show, `base`
    /// the folder its relative paths are relative to.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>", base = None))]
    fn from_str(
        py: Python<'_>,
        text: &str,
        name: &str,
        base: Option<PathBuf>,
    ) -> PyResult<PyConfig> {
        let mut config = RunConfig::parse(text, name).map_err(|e| config_error(py, &e, true))?;
        let base = base.unwrap_or_else(|| PathBuf::from("."));
        config.resolve_paths(&base);
        let source = ConfigSource {
            name: name.into(),
            text: text.into(),
            base,
        };
        PyConfig::checked(py, config, source, true)
    }

    /// The configuration with every default filled in, as nested dicts (the summary's
    /// `config`).
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_python(py, &self.config)
    }

    /// The configuration with every default filled in, as TOML text.
    fn to_toml(&self) -> PyResult<String> {
        toml::to_string(&self.config).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    fn __repr__(&self) -> String {
        if self.source.name.is_empty() {
            "<seaload.Config: built-in case>".into()
        } else {
            format!("<seaload.Config {}>", self.source.name)
        }
    }
}

// ---------------------------------------------------------------------------------------
// Running

/// What the pipeline's thread tells the caller's thread.
enum Message {
    Started(Stage, usize, usize, String),
    Progress(Stage, Progress),
    Finished(Stage, String, f64),
    Warning(Warning),
}

/// The pipeline's reporter: sends everything to the caller's thread, which calls the
/// Python callback (so that callbacks, tqdm bars and notebooks run where Python expects
/// them), and stops the run (within a stage: the BEM between frequencies, the transfer
/// between batches of faces, the time domain between steps) when the caller's thread
/// saw a `KeyboardInterrupt` or a failing callback.
struct ChannelReporter {
    tx: mpsc::Sender<Message>,
    cancel: CancelFlag,
}

impl Reporter for ChannelReporter {
    fn stage_started(&mut self, stage: Stage, index: usize, total: usize, what: &str) {
        let _ = self
            .tx
            .send(Message::Started(stage, index, total, what.to_string()));
    }
    fn progress(&mut self, stage: Stage, progress: &Progress) {
        let _ = self.tx.send(Message::Progress(stage, progress.clone()));
    }
    fn stage_finished(&mut self, stage: Stage, line: &str, seconds: f64) {
        let _ = self
            .tx
            .send(Message::Finished(stage, line.to_string(), seconds));
    }
    fn warning(&mut self, warning: &Warning) {
        let _ = self.tx.send(Message::Warning(warning.clone()));
    }
    fn cancelled(&mut self) -> bool {
        self.cancel.is_cancelled()
    }
    fn cancel_flag(&self) -> CancelFlag {
        self.cancel.clone()
    }
}

/// A message as the dict the callback receives.
fn message_dict<'py>(py: Python<'py>, m: &Message) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    match m {
        Message::Started(stage, index, total, what) => {
            d.set_item("event", "stage_started")?;
            d.set_item("stage", stage.name())?;
            d.set_item("index", index)?;
            d.set_item("total", total)?;
            d.set_item("message", what)?;
        }
        Message::Progress(stage, p) => {
            d.set_item("event", "progress")?;
            d.set_item("stage", stage.name())?;
            d.set_item("done", p.done)?;
            d.set_item("total", p.total)?;
            d.set_item("unit", p.unit)?;
            d.set_item("message", &p.message)?;
        }
        Message::Finished(stage, line, seconds) => {
            d.set_item("event", "stage_finished")?;
            d.set_item("stage", stage.name())?;
            d.set_item("message", line)?;
            d.set_item("seconds", seconds)?;
        }
        Message::Warning(w) => {
            d.set_item("event", "warning")?;
            d.set_item("stage", w.stage.name())?;
            d.set_item("kind", &w.kind)?;
            d.set_item("message", w.line())?;
        }
    }
    Ok(d)
}

fn stage_of(name: &str) -> PyResult<Stage> {
    Stage::ALL
        .into_iter()
        .find(|s| s.name() == name)
        .ok_or_else(|| {
            let names: Vec<&str> = Stage::ALL.iter().map(|s| s.name()).collect();
            PyValueError::new_err(format!(
                "until: unknown stage \"{name}\" (one of {})",
                names.join(", ")
            ))
        })
}

/// Where a run's files went.
enum Files {
    /// Kept in memory (`output_dir=None`).
    Memory(BTreeMap<String, Vec<u8>>),
    /// In a folder.
    Dir(PathBuf),
}

/// Runs the pipeline on its own thread while this one, attached to Python, hands the
/// reporter's messages to `callback` and watches for Ctrl-C.
fn run_pipeline<S: OutputSink + Send + 'static>(
    py: Python<'_>,
    job: Job,
    sink: S,
    until: Stage,
    callback: Option<Py<PyAny>>,
) -> PyResult<(Result<RunOutcome, PipelineError>, S)> {
    let (tx, rx) = mpsc::channel::<Message>();
    let cancel = CancelFlag::new();
    let mut reporter = ChannelReporter {
        tx,
        cancel: cancel.clone(),
    };
    let worker = std::thread::Builder::new()
        .name("seaload-run".into())
        .spawn(move || {
            let mut pipeline = Pipeline::new(sink);
            let result = pipeline.run(&job, until, &mut reporter);
            (result, pipeline.into_sink())
        })
        .map_err(|e| PyValueError::new_err(format!("cannot start the run: {e}")))?;
    let mut interrupt: Option<PyErr> = None;
    let mut callback_error: Option<PyErr> = None;
    let mut rx = rx;
    loop {
        // the receiver goes with the detached wait and comes back (it is Send, not Sync)
        let (got, back) = py.detach(move || (rx.recv_timeout(Duration::from_millis(100)), rx));
        rx = back;
        match got {
            Ok(m) => {
                if let (Some(cb), None) = (&callback, &callback_error) {
                    let r = message_dict(py, &m).and_then(|d| cb.call1(py, (d,)).map(|_| ()));
                    if let Err(e) = r {
                        // a callback that fails stops the run, and its error is raised
                        if e.is_instance_of::<PyKeyboardInterrupt>(py) {
                            interrupt.get_or_insert(e);
                        } else {
                            callback_error = Some(e);
                        }
                        cancel.cancel();
                    }
                }
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        }
        if let Err(e) = py.check_signals() {
            interrupt.get_or_insert(e);
            cancel.cancel();
        }
    }
    let (result, sink) = py.detach(|| worker.join()).map_err(|_| {
        PyValueError::new_err("seaload: the run stopped unexpectedly (a bug: please report it)")
    })?;
    if let Some(e) = callback_error {
        return Err(e);
    }
    if let Some(e) = interrupt {
        // Ctrl-C: the pipeline's own word for where it stopped, else (the run ended
        // before it saw the request) Python's
        return Err(match &result {
            Err(pe) if matches!(pe.kind, ErrorKind::Cancelled) => pipeline_error(py, pe, false),
            _ => e,
        });
    }
    Ok((result, sink))
}

/// Runs the stages of `config` up to `until`; the files go to `output_dir`, or stay in
/// memory when it is `None` (only the cache is written). `callback` receives a dict per
/// stage start, progress step, stage end and warning.
#[pyfunction]
#[pyo3(signature = (config = None, until = "check", output_dir = None, overwrite = false, callback = None, cache = true, cache_dir = None, threads = 0))]
#[allow(clippy::too_many_arguments)] // Python's keyword arguments
fn _run(
    py: Python<'_>,
    config: Option<&Bound<'_, PyConfig>>,
    until: &str,
    output_dir: Option<PathBuf>,
    overwrite: bool,
    callback: Option<Py<PyAny>>,
    cache: bool,
    cache_dir: Option<PathBuf>,
    threads: usize,
) -> PyResult<PyRun> {
    let until = stage_of(until)?;
    let config = match config {
        Some(c) => c.get().clone(),
        None => PyConfig {
            config: RunConfig::default(),
            source: ConfigSource::default(),
            positions: false,
        },
    };
    let mut context = RunContext::from_process();
    context.threads = threads;
    if let Some(d) = cache_dir {
        context.default_cache_dir = Some(d);
    }
    if !cache {
        context.default_cache_dir = None;
    }
    let mut job = config.job(py, context)?;
    if !cache && job.cache_dir().is_some() {
        // `hydro.cache` in the configuration names a folder: `cache=False` still wins
        let mut c = job.config().clone();
        c.hydro.cache = Some(PathBuf::new());
        job = Job::new(c, &config.source, job.context().clone())
            .map_err(|e| config_error(py, &e, config.positions))?;
    }
    let (result, files) = match output_dir {
        Some(dir) => {
            let job = job.with_output_dir(dir.clone());
            let sink = DirSink::prepare(&job, overwrite).map_err(|e| match e {
                OutputDirError::NotEmpty(_) => PyValueError::new_err(format!(
                    "{e}; give overwrite=True to write into it, or another output_dir"
                )),
                e => PyValueError::new_err(e.to_string()),
            })?;
            let (r, _) = run_pipeline(py, job, sink, until, callback)?;
            (r, Files::Dir(dir))
        }
        None => {
            let (r, sink) = run_pipeline(py, job, MemorySink::default(), until, callback)?;
            (r, Files::Memory(sink.files))
        }
    };
    let outcome = result.map_err(|e| pipeline_error(py, &e, config.positions))?;
    Ok(PyRun {
        outcome,
        files,
        until,
    })
}

// ---------------------------------------------------------------------------------------
// A run's results

/// What `seaload.run` produced: the summary, each stage's results as numpy arrays and
/// dicts, and the files.
#[pyclass(module = "seaload", name = "Run", frozen)]
struct PyRun {
    outcome: RunOutcome,
    files: Files,
    until: Stage,
}

impl PyRun {
    fn needs<'a, T>(&self, v: &'a Option<T>, stage: Stage) -> PyResult<&'a T> {
        v.as_ref().ok_or_else(|| {
            PyValueError::new_err(format!(
                "the run stopped after stage {} (until=\"{}\"): run until \"{}\" or later for this",
                self.until.name(),
                self.until.name(),
                stage.name()
            ))
        })
    }
}

#[pymethods]
impl PyRun {
    /// `summary.json` as a dict (formats/run.md).
    #[getter]
    fn summary(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_python(py, &self.outcome.summary)
    }

    /// False when a written load case does not balance (the check ran and failed).
    #[getter]
    fn passed(&self) -> bool {
        self.outcome.passed()
    }

    /// Every warning of every stage: dicts with `stage`, `kind`, `message`,
    /// `element_ids`, `node_ids`.
    #[getter]
    fn warnings(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_python(py, &self.outcome.warnings)
    }

    /// The folder the files went to, or `None` when they were kept in memory.
    #[getter]
    fn output_dir(&self) -> Option<PathBuf> {
        match &self.files {
            Files::Dir(d) => Some(d.clone()),
            Files::Memory(_) => None,
        }
    }

    /// The names of the run's files (`summary.json`, `loads.bdf`, `plots/rao.png`, ...).
    #[getter]
    fn files(&self) -> PyResult<Vec<String>> {
        match &self.files {
            Files::Memory(m) => Ok(m.keys().cloned().collect()),
            Files::Dir(d) => {
                let mut out = Vec::new();
                list_files(d, Path::new(""), &mut out)
                    .map_err(|e| PyValueError::new_err(format!("{}: {e}", d.display())))?;
                out.sort();
                Ok(out)
            }
        }
    }

    /// The bytes of the run's file `name` (from memory or from the output folder).
    fn file<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, pyo3::types::PyBytes>> {
        let bytes = match &self.files {
            Files::Memory(m) => m
                .get(name)
                .cloned()
                .ok_or_else(|| PyValueError::new_err(format!("no file {name} in this run")))?,
            Files::Dir(d) => std::fs::read(d.join(name))
                .map_err(|e| PyValueError::new_err(format!("{}: {e}", d.join(name).display())))?,
        };
        Ok(pyo3::types::PyBytes::new(py, &bytes))
    }

    /// The still-water balance: a dict of `mass_kg`, `volume_m3`, `z_waterline_at_cg_m`,
    /// `heel_deg`, `trim_deg`, `gm_t_m`, `gm_l_m`, `waterplane_area_m2`, `converged`, and
    /// the arrays `cg_m`, `cob_m` (`[3]`, model frame) and `hydrostatic_stiffness`
    /// (`[6, 6]`, about the CG).
    #[getter]
    fn balance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let b = self.needs(&self.outcome.balance, Stage::Balance)?;
        let d = PyDict::new(py);
        d.set_item("mass_kg", b.mass)?;
        d.set_item("volume_m3", b.volume)?;
        d.set_item("z_waterline_at_cg_m", b.z_waterline_at_cg)?;
        d.set_item("heel_deg", b.heel_deg)?;
        d.set_item("trim_deg", b.trim_deg)?;
        d.set_item("gm_t_m", b.gm_t)?;
        d.set_item("gm_l_m", b.gm_l)?;
        d.set_item("waterplane_area_m2", b.waterplane_area)?;
        d.set_item("converged", b.converged)?;
        d.set_item("cg_m", vec1(py, b.cg.to_vec()))?;
        d.set_item("cob_m", vec1(py, b.cob.to_vec()))?;
        d.set_item("hydrostatic_stiffness", mat6(py, &b.hydrostatic_stiffness)?)?;
        Ok(d)
    }

    /// The frequency-domain database (hydro.json) as a `HydroDatabase`.
    #[getter]
    fn hydro(&self) -> PyResult<PyHydro> {
        let h = self.needs(&self.outcome.hydro, Stage::Hydro)?;
        Ok(PyHydro {
            results: h.results.clone(),
        })
    }

    /// The labels of the time-domain runs, the main one first (`struct nonlinear`, ...).
    #[getter]
    fn timeseries_runs(&self) -> PyResult<Vec<String>> {
        let td = self.needs(&self.outcome.timedomain, Stage::TimeDomain)?;
        Ok(td.runs.iter().map(|r| r.label.clone()).collect())
    }

    /// The time series of run `label` (default the main run): float64 columns named as
    /// those of timeseries.csv (`t`, `surge` … `yaw`, `v_*`, `a_*`, `f_<component>_<dof>`,
    /// `w_*_body`, `dw_*_body`, `wetted_points`, `eta_cg`, `speed_m_s`; SI, body axes about
    /// the CG; at forward speed the motions are those of the frame moving with the ship).
    /// A pandas DataFrame when pandas is installed (`as_frame=None`) or asked for
    /// (`as_frame=True`), else a dict of numpy arrays.
    #[pyo3(signature = (label = None, as_frame = None))]
    fn timeseries<'py>(
        &self,
        py: Python<'py>,
        label: Option<&str>,
        as_frame: Option<bool>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let td = self.needs(&self.outcome.timedomain, Stage::TimeDomain)?;
        let run = match label {
            None => td.runs.first(),
            Some(l) => td.runs.iter().find(|r| r.label == l),
        }
        .ok_or_else(|| {
            let labels: Vec<&str> = td.runs.iter().map(|r| r.label.as_str()).collect();
            PyValueError::new_err(format!(
                "no time-domain run {:?} (runs: {})",
                label.unwrap_or(""),
                labels.join(", ")
            ))
        })?;
        // the CSV's own columns, in its order, parsed from what the library writes: one
        // definition of the names
        let mut csv = Vec::new();
        run.series
            .write_csv(&mut csv)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let text = String::from_utf8_lossy(&csv);
        let mut lines = text.lines();
        let head: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
        let mut columns: Vec<Vec<f64>> =
            vec![Vec::with_capacity(run.series.samples.len()); head.len()];
        for line in lines {
            for (c, v) in columns.iter_mut().zip(line.split(',')) {
                c.push(v.trim().parse::<f64>().unwrap_or(f64::NAN));
            }
        }
        let d = PyDict::new(py);
        for (name, col) in head.into_iter().zip(columns) {
            d.set_item(name, vec1(py, col))?;
        }
        let pandas = match as_frame {
            Some(false) => None,
            Some(true) => Some(py.import("pandas")?),
            None => py.import("pandas").ok(),
        };
        match pandas {
            Some(pd) => pd.getattr("DataFrame")?.call1((d,)),
            None => Ok(d.into_any()),
        }
    }

    /// The load cases of the events, in event order, as `Event`s.
    #[getter]
    fn events(&self) -> PyResult<Vec<PyEvent>> {
        let ev = self.needs(&self.outcome.events, Stage::Events)?;
        Ok(ev
            .cases
            .iter()
            .map(|c| PyEvent {
                case: c.case.clone(),
                label: c.event.label.clone(),
                time_s: c.event.time_s,
                value: c.event.value,
                sections: c.sections.clone(),
                midship_vbm_nm: c.midship_vbm_nm,
            })
            .collect())
    }

    /// The sectional loads of every event: a list (in event order) of dicts of arrays
    /// `x_m`, `axial_n`, `shear_y_n`, `shear_z_n`, `torsion_nm`, `vertical_bending_nm`,
    /// `horizontal_bending_nm`, `y_ref_m`, `z_ref_m` (sections.csv).
    #[getter]
    fn sections(&self, py: Python<'_>) -> PyResult<Vec<Py<PyAny>>> {
        let ev = self.needs(&self.outcome.events, Stage::Events)?;
        ev.cases
            .iter()
            .map(|c| sections_dict(py, &c.sections).map(|d| d.into_any().unbind()))
            .collect()
    }

    /// The load decks: their paths in the output folder, or their names when the files
    /// are in memory (`run.file(name)` gives the bytes).
    #[getter]
    fn decks(&self) -> PyResult<Vec<String>> {
        let d = self.needs(&self.outcome.decks, Stage::Decks)?;
        Ok(d.files
            .iter()
            .map(|f| match &self.files {
                Files::Dir(dir) => dir.join(&f.name).display().to_string(),
                Files::Memory(_) => f.name.clone(),
            })
            .collect())
    }

    /// The check of the written decks: check.json as a dict (formats/run.md): per deck
    /// (`decks`) the report of `seaload check --json`, the sections re-cut from each
    /// deck against sections.csv (`sections`), the tolerance and `pass`.
    #[getter]
    fn check(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.needs(&self.outcome.check, Stage::Check)?;
        let bytes = self.file(py, "check.json")?;
        py.import("json")?
            .call_method1("loads", (bytes,))
            .map(|v| v.unbind())
    }

    fn __repr__(&self) -> String {
        format!(
            "<seaload.Run until {}: {}>",
            self.until.name(),
            if self.outcome.passed() {
                "complete"
            } else {
                "a load case does not balance"
            }
        )
    }
}

fn list_files(root: &Path, rel: &Path, out: &mut Vec<String>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(root.join(rel))? {
        let entry = entry?;
        let name = rel.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            list_files(root, &name, out)?;
        } else {
            out.push(name.display().to_string());
        }
    }
    Ok(())
}

fn sections_dict<'py>(
    py: Python<'py>,
    s: &[seaload::loads::sections::SectionLoads],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let col = |f: fn(&seaload::loads::sections::SectionLoads) -> f64| -> Vec<f64> {
        s.iter().map(f).collect()
    };
    d.set_item("x_m", vec1(py, col(|s| s.x_m)))?;
    d.set_item("axial_n", vec1(py, col(|s| s.axial_n)))?;
    d.set_item("shear_y_n", vec1(py, col(|s| s.shear_y_n)))?;
    d.set_item("shear_z_n", vec1(py, col(|s| s.shear_z_n)))?;
    d.set_item("torsion_nm", vec1(py, col(|s| s.torsion_nm)))?;
    d.set_item(
        "vertical_bending_nm",
        vec1(py, col(|s| s.vertical_bending_nm)),
    )?;
    d.set_item(
        "horizontal_bending_nm",
        vec1(py, col(|s| s.horizontal_bending_nm)),
    )?;
    d.set_item("y_ref_m", vec1(py, col(|s| s.y_ref_m)))?;
    d.set_item("z_ref_m", vec1(py, col(|s| s.z_ref_m)))?;
    Ok(d)
}

/// One event's balanced load case, as the decks write it (model frame, SI).
#[pyclass(module = "seaload", name = "Event", frozen)]
struct PyEvent {
    case: seaload::loads::LoadCase,
    label: String,
    time_s: f64,
    value: Option<f64>,
    sections: Vec<seaload::loads::sections::SectionLoads>,
    midship_vbm_nm: f64,
}

#[pymethods]
impl PyEvent {
    /// The load case id in the decks (SUBCASE, *STEP).
    #[getter]
    fn case_id(&self) -> i64 {
        self.case.id as i64
    }

    /// The load case's name in the decks.
    #[getter]
    fn name(&self) -> &str {
        &self.case.name
    }

    /// The selection that chose it (`max:vbm@0.5`, `t:12.0`, ...).
    #[getter]
    fn label(&self) -> &str {
        &self.label
    }

    /// The instant (s).
    #[getter]
    fn time_s(&self) -> f64 {
        self.time_s
    }

    /// The value of the selected quantity at the instant (SI), when it has one.
    #[getter]
    fn value(&self) -> Option<f64> {
        self.value
    }

    /// The vertical bending moment at half the hull's length (N·m).
    #[getter]
    fn midship_vbm_nm(&self) -> f64 {
        self.midship_vbm_nm
    }

    /// The grids with a load (int64 array `[n]`, sorted).
    #[getter]
    fn node_ids(&self, py: Python<'_>) -> Py<PyAny> {
        ids1(py, self.case.nodal.iter().map(|l| l.node as i64).collect())
    }

    /// Their forces and moments `[Fx, Fy, Fz, Mx, My, Mz]` (N, N·m, model frame; float64
    /// array `[n, 6]`), in the order of `node_ids`.
    #[getter]
    fn forces(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let data = self
            .case
            .nodal
            .iter()
            .flat_map(|l| {
                let f = l.force_model_n;
                let m = l.moment_model_nm;
                [f.x, f.y, f.z, m.x, m.y, m.z]
            })
            .collect();
        arr2(py, self.case.nodal.len(), 6, data)
    }

    /// The gravity the case applies to the model's masses as GRAV (m/s², model frame;
    /// zero when `output.gravity` writes it as nodal forces).
    #[getter]
    fn gravity_m_s2(&self, py: Python<'_>) -> Py<PyAny> {
        vec1(py, self.case.gravity_model_m_s2.iter().copied().collect())
    }

    /// The event's sectional loads: a dict of arrays as `Run.sections`.
    #[getter]
    fn sections<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        sections_dict(py, &self.sections)
    }

    fn __repr__(&self) -> String {
        format!(
            "<seaload.Event {} ({}) at t = {:.2} s: {} loaded grids>",
            self.case.id,
            self.label,
            self.time_s,
            self.case.nodal.len()
        )
    }
}

// ---------------------------------------------------------------------------------------
// The frequency-domain database

/// A frequency-domain database (hydro.json, formats/hydro.md): deep or finite water,
/// rotations and moments about `rotation_center`.
///
/// Index order: `added_mass[w, i, j]` and `damping[w, i, j]` are the force on dof `i`
/// due to the motion of dof `j` (WAMIT's and the textbooks' order, the database file's
/// `"index_order": "force,motion"`; Capytaine's `(radiating_dof, influenced_dof)` is the
/// transpose); at zero speed the matrices are symmetric up to the solver's
/// discretisation, at forward speed they are not. `excitation[w, b, j]` is per unit wave
/// amplitude, with
/// `exp(-i omega t)` time dependence.
#[pyclass(module = "seaload", name = "HydroDatabase", frozen)]
struct PyHydro {
    results: HydroResults,
}

#[pymethods]
impl PyHydro {
    /// `"force,motion"`: see the class documentation.
    #[classattr]
    fn index_order() -> &'static str {
        seaload::bem::database::INDEX_ORDER
    }

    /// The degrees of freedom, in order.
    #[classattr]
    fn dofs() -> Vec<&'static str> {
        vec!["surge", "sway", "heave", "roll", "pitch", "yaw"]
    }

    /// Angular frequencies (rad/s, array `[nw]`; 0 is the ω → 0 limit).
    #[getter]
    fn omega(&self, py: Python<'_>) -> Py<PyAny> {
        vec1(py, self.results.omega.clone())
    }

    /// Wavenumbers (1/m, array `[nw]`).
    #[getter]
    fn wavenumber(&self, py: Python<'_>) -> Py<PyAny> {
        vec1(py, self.results.wavenumber.clone())
    }

    /// Wave headings (degrees, array `[nb]`; 180 = head seas).
    #[getter]
    fn heading_deg(&self, py: Python<'_>) -> Py<PyAny> {
        vec1(py, self.results.heading_deg.clone())
    }

    /// The (encounter) frequencies of `added_mass`, `damping` and the speed terms (rad/s,
    /// array `[nw]`): `omega`, except for a solve at speed that took each frequency's
    /// wave encounter frequency as its radiation grid (one heading), where they are
    /// `encounter_omega[:, 0]`.
    #[getter]
    fn radiation_omega(&self, py: Python<'_>) -> Py<PyAny> {
        vec1(py, self.results.radiation_grid().to_vec())
    }

    /// Added mass (array `[nw, 6, 6]`; kg, kg·m, kg·m²) at the frequencies
    /// `radiation_omega`.
    #[getter]
    fn added_mass(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        mat6_stack(py, &self.results.added_mass)
    }

    /// Radiation damping (array `[nw, 6, 6]`; kg/s, kg·m/s, kg·m²/s).
    #[getter]
    fn damping(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        mat6_stack(py, &self.results.damping)
    }

    /// Infinite-frequency added mass (array `[6, 6]`).
    #[getter]
    fn added_mass_inf(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        mat6(py, &self.results.added_mass_inf)
    }

    /// Forward speed U (m/s) of the ship along +x (0 for a zero-speed database). At
    /// speed `added_mass` and `damping` are at the encounter frequencies
    /// `radiation_omega`.
    #[getter]
    fn speed_m_s(&self) -> f64 {
        self.results.speed_m_s
    }

    /// Encounter frequency of each pair, `omega - k U cos(beta)` (rad/s, signed; array
    /// `[nw, nb]`); `omega` repeated at zero speed.
    #[getter]
    fn encounter_omega(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let r = &self.results;
        let nb = r.heading_deg.len();
        let data: Vec<f64> = r.encounter_omega.iter().flatten().copied().collect();
        arr2(py, r.encounter_omega.len(), nb, data)
    }

    /// Added mass at each pair's encounter frequency (array `[nw, nb, 6, 6]`).
    #[getter]
    fn added_mass_encounter(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        mat6_table(py, &self.results.added_mass_encounter)
    }

    /// Damping at each pair's encounter frequency (array `[nw, nb, 6, 6]`).
    #[getter]
    fn damping_encounter(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        mat6_table(py, &self.results.damping_encounter)
    }

    /// The damping that stays at infinite frequency at speed, `B(inf)` (array `[6, 6]`;
    /// zeros at zero speed).
    #[getter]
    fn damping_inf(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        mat6(py, &self.results.damping_inf)
    }

    /// At speed, the parts of the radiation coefficients by powers of U on the radiation
    /// grid `radiation_omega` (formats/hydro.md §1.1), a dict of arrays: `added_mass_u0`, `damping_u0`,
    /// `added_mass_u1`, `damping_u1`, `added_mass_u2`, `damping_u2` (`[nw, 6, 6]`,
    /// `added_mass = u0 + U u1 + U² u2`, damping alike), `damping_inf_u1` and
    /// `force_inf_u2` (`[6, 6]`: `damping_inf = U damping_inf_u1`). They serve any other
    /// speed without a new solve. `None` at zero speed.
    #[getter]
    fn speed_terms(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        let Some(st) = &self.results.speed_terms else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        for (name, v) in [
            ("added_mass_u0", &st.added_mass_u0),
            ("damping_u0", &st.damping_u0),
            ("added_mass_u1", &st.added_mass_u1),
            ("damping_u1", &st.damping_u1),
            ("added_mass_u2", &st.added_mass_u2),
            ("damping_u2", &st.damping_u2),
        ] {
            d.set_item(name, mat6_stack(py, v)?)?;
        }
        d.set_item("damping_inf_u1", mat6(py, &st.damping_inf_u1)?)?;
        d.set_item("force_inf_u2", mat6(py, &st.force_inf_u2)?)?;
        Ok(Some(d.into_any().unbind()))
    }

    /// Total excitation, Froude–Krylov plus diffraction, per unit wave amplitude
    /// (complex array `[nw, nb, 6]`; N/m, N·m/m).
    #[getter]
    fn excitation(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        complex3(py, &self.results.excitation)
    }

    /// The Froude–Krylov part of the excitation (complex array `[nw, nb, 6]`).
    #[getter]
    fn froude_krylov(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        complex3(py, &self.results.froude_krylov)
    }

    /// The diffraction part of the excitation (complex array `[nw, nb, 6]`).
    #[getter]
    fn diffraction(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        complex3(py, &self.results.diffraction)
    }

    /// Response amplitude operators of the motion about the rotation centre (m/m,
    /// rad/m; complex array `[nw, nb, 6]`), or `None` when the database has no mass and
    /// stiffness.
    #[getter]
    fn rao(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        self.results
            .rao
            .as_ref()
            .map(|r| complex3(py, r))
            .transpose()
    }

    /// Water density (kg/m³).
    #[getter]
    fn rho(&self) -> f64 {
        self.results.rho
    }

    /// Gravity (m/s²).
    #[getter]
    fn g(&self) -> f64 {
        self.results.g
    }

    /// Water depth (m), `None` for deep water.
    #[getter]
    fn depth(&self) -> Option<f64> {
        self.results.depth
    }

    /// The point rotations and moments are about (m, earth frame; array `[3]`).
    #[getter]
    fn rotation_center(&self, py: Python<'_>) -> Py<PyAny> {
        vec1(py, self.results.rotation_center.to_vec())
    }

    /// Hull panels of the whole body.
    #[getter]
    fn panels(&self) -> usize {
        self.results.panels
    }

    fn __repr__(&self) -> String {
        format!(
            "<seaload.HydroDatabase: {} frequencies × {} headings, {} panels>",
            self.results.omega.len(),
            self.results.heading_deg.len(),
            self.results.panels
        )
    }
}

/// Reads a database file (hydro.json).
#[pyfunction]
fn read_hydro(py: Python<'_>, path: PathBuf) -> PyResult<PyHydro> {
    let read = py.detach(|| seaload::bem::database::read(&path));
    let results = read.map_err(|e| {
        raise(
            py,
            "SealoadError",
            e.to_string(),
            vec![("file", obj(py, path.display().to_string()))],
        )
    })?;
    Ok(PyHydro { results })
}

// ---------------------------------------------------------------------------------------
// The check of any deck

/// The equilibrium of every load case of `loads_path` on the model `model_path`: the
/// report of `seaload check --json` as a dict.
#[pyfunction]
#[allow(clippy::too_many_arguments)] // Python's keyword arguments
#[pyo3(signature = (model_path, loads_path, units = "m-kg-s", tolerance = 1e-6, support = None, allow_unread_mass = false, symbols = None))]
fn check(
    py: Python<'_>,
    model_path: PathBuf,
    loads_path: PathBuf,
    units: &str,
    tolerance: f64,
    support: Option<[u32; 3]>,
    allow_unread_mass: bool,
    symbols: Option<HashMap<String, String>>,
) -> PyResult<Py<PyAny>> {
    let options = CheckFilesOptions {
        read: seaload::bdf::ReadOptions {
            units: units_of(units)?,
            symbols: self::symbols(symbols),
            ..Default::default()
        },
        tolerance,
        allow_unread_mass,
        support,
    };
    let checked =
        py.detach(|| seaload::loads::check_deck_files(&model_path, &loads_path, &options));
    match checked {
        Ok(c) => to_python(py, &c.report),
        Err(CheckFilesError::Read(e)) => Err(deck_error(py, &e)),
        Err(CheckFilesError::Tolerance(t)) => Err(PyValueError::new_err(format!(
            "tolerance: expected a non-negative number, found {t}"
        ))),
        Err(e @ CheckFilesError::UnreadMass { .. }) => Err(raise(
            py,
            "MassError",
            format!("{e}; check(..., allow_unread_mass=True) goes on without it"),
            vec![("file", obj(py, model_path.display().to_string()))],
        )),
        Err(e @ CheckFilesError::Mass { .. }) => Err(raise(
            py,
            "MassError",
            e.to_string(),
            vec![("file", obj(py, model_path.display().to_string()))],
        )),
        Err(e) => Err(raise(
            py,
            "DeckError",
            e.to_string(),
            vec![("file", obj(py, loads_path.display().to_string()))],
        )),
    }
}

/// The extension module.
#[pymodule]
fn _seaload(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<PyModel>()?;
    m.add_class::<PyConfig>()?;
    m.add_class::<PyRun>()?;
    m.add_class::<PyEvent>()?;
    m.add_class::<PyHydro>()?;
    m.add_function(wrap_pyfunction!(read_model, m)?)?;
    m.add_function(wrap_pyfunction!(read_hydro, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(_run, m)?)?;
    Ok(())
}
