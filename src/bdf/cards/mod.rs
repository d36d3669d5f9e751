//! Bulk-data cards, one module per family. Each reader documents its card's fields
//! with pyNastran's numbering (0 = the name).

mod elements;
mod grid;
mod loads;
mod masses;
mod materials;
mod properties;

use super::card::{Card, FieldResult};
use crate::model::Model;
use crate::source::Span;

/// A card reader.
type Reader = fn(&Card, Span, &mut Model) -> FieldResult<()>;

/// The reader of a card and the name of its field 1 (`None` for PARAM, whose field 1
/// is a word): the one list of the cards seaload reads.
fn reader_of(name: &str) -> Option<(Reader, Option<&'static str>)> {
    let r: (Reader, Option<&'static str>) = match name {
        "GRID" => (grid::grid, Some("ID")),
        "CQUAD4" | "CQUADR" => (elements::cquad4, Some("EID")),
        "CTRIA3" | "CTRIAR" => (elements::ctria3, Some("EID")),
        "CORD2R" | "CORD2C" | "CORD2S" => (grid::cord2, Some("CID")),
        "CORD1R" | "CORD1C" | "CORD1S" => (grid::cord1, Some("CIDA")),
        "CQUAD8" => (elements::cquad8, Some("EID")),
        "CTRIA6" => (elements::ctria6, Some("EID")),
        "CSHEAR" => (elements::cshear, Some("EID")),
        "CBAR" | "CBEAM" => (elements::cbar, Some("EID")),
        "CROD" => (elements::crod, Some("EID")),
        "CONROD" => (elements::conrod, Some("EID")),
        "CHEXA" | "CPENTA" | "CTETRA" | "CPYRAM" => (elements::solid, Some("EID")),
        "PSHELL" => (properties::pshell, Some("PID")),
        "PCOMP" => (properties::pcomp, Some("PID")),
        "PCOMPG" => (properties::pcompg, Some("PID")),
        "PSHEAR" => (properties::pshear, Some("PID")),
        "PBAR" => (properties::pbar, Some("PID")),
        "PBARL" => (properties::pbarl, Some("PID")),
        "PBEAM" => (properties::pbeam, Some("PID")),
        "PBEAML" => (properties::pbeaml, Some("PID")),
        "PROD" => (properties::prod, Some("PID")),
        "PSOLID" => (properties::psolid, Some("PID")),
        "MAT1" | "MAT2" | "MAT8" => (materials::material, Some("MID")),
        "CONM2" => (masses::conm2, Some("EID")),
        "CONM1" => (masses::conm1, Some("EID")),
        "CMASS2" => (masses::cmass2, Some("EID")),
        "NSM" | "NSM1" | "NSML" | "NSML1" => (masses::nsm, Some("SID")),
        "PARAM" => (|c, _, m| grid::param(c, m), None),
        "SPC" => (|c, _, m| loads::spc(c, m), Some("SID")),
        "SPC1" => (|c, _, m| loads::spc1(c, m), Some("SID")),
        "FORCE" | "MOMENT" => (|c, _, m| loads::force(c, m), Some("SID")),
        "GRAV" => (|c, _, m| loads::grav(c, m), Some("SID")),
        "LOAD" => (|c, _, m| loads::load(c, m), Some("SID")),
        "RBE2" | "RBE3" => (loads::rigid, Some("EID")),
        "SPOINT" => (
            |c, _, m| {
                let ids = c.id_list(1, "ID")?;
                m.scalar_points.extend(ids);
                Ok(())
            },
            Some("ID"),
        ),
        _ => return None,
    };
    Some(r)
}

/// Reads one card into the model. `Ok(false)` for a card seaload does not support
/// (the caller counts it).
pub fn read_card(c: &Card, span: Span, m: &mut Model) -> FieldResult<bool> {
    let Some((read, first)) = reader_of(c.name()) else {
        return Ok(false);
    };
    // field 1 first, so that a shifted card is reported where it starts to be wrong
    if let Some(name) = first {
        c.id(1, name)?;
    }
    read(c, span, m)?;
    Ok(true)
}

/// True for the cards [`read_card`] reads.
pub fn is_supported(name: &str) -> bool {
    reader_of(name).is_some()
}
