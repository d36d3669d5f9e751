//! Reading and writing a deck in either format, chosen by the file's extension.

use std::io::{self, Write};
use std::path::Path;

use crate::bdf::{FieldWidth, ReadOptions};
use crate::model::{DeckFormat, Model};
use crate::source::ReadError;

/// The format a path's extension names: `.bdf`, `.dat`, `.nas`, `.bulk`, `.blk` are
/// Nastran, `.inp` Abaqus (case-insensitive); `None` for anything else.
pub fn format_of(path: &Path) -> Option<DeckFormat> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    match ext.as_str() {
        "bdf" | "dat" | "nas" | "bulk" | "blk" => Some(DeckFormat::Bdf),
        "inp" => Some(DeckFormat::Inp),
        _ => None,
    }
}

/// Reads a deck in the format its extension names (Nastran when it names none).
pub fn read_deck(path: &Path, opts: &ReadOptions) -> Result<Model, ReadError> {
    match format_of(path) {
        Some(DeckFormat::Inp) => crate::inp::read_inp(path, opts),
        _ => crate::bdf::read_bdf(path, opts),
    }
}

/// Writes `model` in `format` (Nastran in large field, for full precision).
pub fn write_deck(model: &Model, format: DeckFormat, out: &mut impl Write) -> io::Result<()> {
    match format {
        DeckFormat::Bdf => crate::bdf::write_bdf(model, out, FieldWidth::Large),
        DeckFormat::Inp => crate::inp::write_inp(model, out).map(|_| ()),
    }
}

/// Relative tolerance of [`read_back_differences`] on mass and CG.
pub const READ_BACK_TOLERANCE: f64 = 1e-9;

/// The same for a BDF written in small field: an 8-column real keeps about six
/// significant digits, so the masses and positions read back differ by up to a few
/// 1e-6 (1.6e-6 of the mass of pyNastran's iSat deck).
pub const READ_BACK_TOLERANCE_SMALL_FIELD: f64 = 1e-5;

/// What [`read_back_differences`] allows for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReadBackCheck {
    /// Relative tolerance on the total mass and on the CG (relative to the model's
    /// size).
    pub tolerance: f64,
    /// The deck is a fragment read with `partial`: its masses are compared only when
    /// both the input and the deck read back can be weighed (references outside a
    /// fragment may leave either without a mass).
    pub partial: bool,
    /// Nodes the writer added, which the deck read back has beyond the input's (an INP
    /// writer's chain of beams along a CBEND arc: [`crate::inp::InpReport`]).
    pub added_nodes: usize,
    /// Elements the writer added, likewise.
    pub added_elements: usize,
}

impl ReadBackCheck {
    /// A whole deck, nothing added, to `tolerance`.
    pub fn new(tolerance: f64) -> ReadBackCheck {
        ReadBackCheck {
            tolerance,
            partial: false,
            added_nodes: 0,
            added_elements: 0,
        }
    }
}

/// How `output` (a converted deck, read back) differs from `input` (the model that was
/// converted): node, element and point-mass counts (the output's less what the writer
/// added), total mass (relative to the input's) and centre of gravity (relative to the
/// model's size, the diagonal of its nodes' bounding box), each beyond the tolerance.
/// One line per difference; empty when the conversion kept the model. `Err` holds why
/// the input could not be weighed (then masses are not compared; for a fragment, see
/// [`ReadBackCheck::partial`], that is not an error and `Ok` is returned).
pub fn read_back_differences(
    input: &Model,
    output: &Model,
    check: &ReadBackCheck,
) -> (Vec<String>, Result<(), crate::model::mass::MassError>) {
    use crate::model::mass::mass_model;
    let rel_tol = check.tolerance;
    let mut out = Vec::new();
    let count = |what: &str, a: usize, added: usize, b: usize, out: &mut Vec<String>| {
        if a + added != b {
            let also = if added > 0 {
                format!(" (and {added} the writer added)")
            } else {
                String::new()
            };
            out.push(format!("{what}: {a} in the input{also}, {b} read back"));
        }
    };
    count(
        "nodes",
        input.nodes.len(),
        check.added_nodes,
        output.nodes.len(),
        &mut out,
    );
    count(
        "elements",
        input.elements.len(),
        check.added_elements,
        output.elements.len(),
        &mut out,
    );
    count(
        "point masses",
        input.point_masses.len(),
        0,
        output.point_masses.len(),
        &mut out,
    );
    let a = match mass_model(input) {
        Ok(m) => m.properties(),
        Err(_) if check.partial => return (out, Ok(())),
        Err(e) => return (out, Err(e)),
    };
    let b = match mass_model(output) {
        Ok(m) => m.properties(),
        Err(_) if check.partial => return (out, Ok(())),
        Err(e) => {
            out.push(format!("mass: the deck read back cannot be weighed: {e}"));
            return (out, Ok(()));
        }
    };
    let rel = (a.total - b.total).abs() / a.total.abs().max(f64::MIN_POSITIVE);
    if !(rel <= rel_tol || a.total == b.total) {
        out.push(format!(
            "total mass: {:.12e} kg in the input, {:.12e} kg read back (relative difference {rel:.1e})",
            a.total, b.total
        ));
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for n in &input.nodes {
        for k in 0..3 {
            lo[k] = lo[k].min(n.position_model[k]);
            hi[k] = hi[k].max(n.position_model[k]);
        }
    }
    let size_m = (0..3)
        .map(|k| (hi[k] - lo[k]).powi(2))
        .sum::<f64>()
        .sqrt()
        .max(a.cg_model.coords.norm());
    let d_m = (a.cg_model - b.cg_model).norm();
    if a.total > 0.0 && (d_m.is_nan() || d_m > rel_tol * size_m) {
        out.push(format!(
            "centre of gravity: ({:.9e}, {:.9e}, {:.9e}) m in the input, ({:.9e}, {:.9e}, {:.9e}) m read back ({:.1e} of the model's size)",
            a.cg_model.x,
            a.cg_model.y,
            a.cg_model.z,
            b.cg_model.x,
            b.cg_model.y,
            b.cg_model.z,
            d_m / size_m.max(f64::MIN_POSITIVE)
        ));
    }
    (out, Ok(()))
}
