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

/// Reads one card into the model. `Ok(false)` for a card seaload does not support
/// (the caller counts it).
pub fn read_card(c: &Card, span: Span, m: &mut Model) -> FieldResult<bool> {
    // every supported card but PARAM has an id in field 1: check it first, so that a
    // shifted card is reported where it starts to be wrong
    let first = match c.name() {
        "GRID" => Some("ID"),
        n if n.starts_with("CORD") => Some("CID"),
        "CONM1" | "CONM2" | "CMASS2" | "RBE2" | "RBE3" => Some("EID"),
        n if n.starts_with('C') => Some("EID"),
        n if n.starts_with('P') && n != "PARAM" => Some("PID"),
        n if n.starts_with("MAT") => Some("MID"),
        "NSM" | "NSM1" | "NSML" | "NSML1" | "SPC" | "SPC1" | "FORCE" | "MOMENT" | "GRAV"
        | "LOAD" => Some("SID"),
        _ => None,
    };
    if let Some(name) = first
        && is_supported(c.name())
    {
        c.id(1, name)?;
    }
    match c.name() {
        "GRID" => grid::grid(c, span, m)?,
        "CORD2R" | "CORD2C" | "CORD2S" => grid::cord2(c, span, m)?,
        "CORD1R" | "CORD1C" | "CORD1S" => grid::cord1(c, span, m)?,
        "CQUAD4" | "CQUADR" => elements::cquad4(c, span, m)?,
        "CTRIA3" | "CTRIAR" => elements::ctria3(c, span, m)?,
        "CQUAD8" => elements::cquad8(c, span, m)?,
        "CTRIA6" => elements::ctria6(c, span, m)?,
        "CSHEAR" => elements::cshear(c, span, m)?,
        "CBAR" | "CBEAM" => elements::cbar(c, span, m)?,
        "CROD" => elements::crod(c, span, m)?,
        "CONROD" => elements::conrod(c, span, m)?,
        "CHEXA" | "CPENTA" | "CTETRA" | "CPYRAM" => elements::solid(c, span, m)?,
        "PSHELL" => properties::pshell(c, span, m)?,
        "PCOMP" => properties::pcomp(c, span, m)?,
        "PCOMPG" => properties::pcompg(c, span, m)?,
        "PSHEAR" => properties::pshear(c, span, m)?,
        "PBAR" => properties::pbar(c, span, m)?,
        "PBARL" => properties::pbarl(c, span, m)?,
        "PBEAM" => properties::pbeam(c, span, m)?,
        "PBEAML" => properties::pbeaml(c, span, m)?,
        "PROD" => properties::prod(c, span, m)?,
        "PSOLID" => properties::psolid(c, span, m)?,
        "MAT1" | "MAT2" | "MAT8" => materials::material(c, span, m)?,
        "CONM2" => masses::conm2(c, span, m)?,
        "CONM1" => masses::conm1(c, span, m)?,
        "CMASS2" => masses::cmass2(c, span, m)?,
        "NSM" | "NSM1" | "NSML" | "NSML1" => masses::nsm(c, span, m)?,
        "PARAM" => grid::param(c, m)?,
        "SPC" => loads::spc(c, m)?,
        "SPC1" => loads::spc1(c, m)?,
        "FORCE" | "MOMENT" => loads::force(c, m)?,
        "GRAV" => loads::grav(c, m)?,
        "LOAD" => loads::load(c, m)?,
        "RBE2" | "RBE3" => loads::rigid(c, span, m)?,
        "SPOINT" => {
            let ids = c.id_list(1, "ID")?;
            m.scalar_points.extend(ids);
        }
        _ => return Ok(false),
    }
    Ok(true)
}

/// True for the cards [`read_card`] reads.
pub fn is_supported(name: &str) -> bool {
    matches!(
        name,
        "GRID"
            | "CORD2R"
            | "CORD2C"
            | "CORD2S"
            | "CORD1R"
            | "CORD1C"
            | "CORD1S"
            | "CQUAD4"
            | "CQUADR"
            | "CTRIA3"
            | "CTRIAR"
            | "CQUAD8"
            | "CTRIA6"
            | "CSHEAR"
            | "CBAR"
            | "CBEAM"
            | "CROD"
            | "CONROD"
            | "CHEXA"
            | "CPENTA"
            | "CTETRA"
            | "CPYRAM"
            | "PSHELL"
            | "PCOMP"
            | "PCOMPG"
            | "PSHEAR"
            | "PBAR"
            | "PBARL"
            | "PBEAM"
            | "PBEAML"
            | "PROD"
            | "PSOLID"
            | "MAT1"
            | "MAT2"
            | "MAT8"
            | "CONM2"
            | "CONM1"
            | "CMASS2"
            | "NSM"
            | "NSM1"
            | "NSML"
            | "NSML1"
            | "PARAM"
            | "SPOINT"
            | "SPC"
            | "SPC1"
            | "FORCE"
            | "MOMENT"
            | "GRAV"
            | "LOAD"
            | "RBE2"
            | "RBE3"
    )
}
