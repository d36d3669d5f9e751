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

/// The reader of a card, and the name of its field 1 when the reader does not read that
/// field first itself (so that the dispatcher checks it first: a shifted card is then
/// reported where it starts to be wrong): the one list of the cards seaload reads.
fn reader_of(name: &str) -> Option<(Reader, Option<&'static str>)> {
    let r: (Reader, Option<&'static str>) = match name {
        "GRID" => (grid::grid, None),
        "CQUAD4" | "CQUADR" => (elements::cquad4, None),
        "CTRIA3" | "CTRIAR" => (elements::ctria3, None),
        "CORD2R" | "CORD2C" | "CORD2S" => (grid::cord2, None),
        "CORD1R" | "CORD1C" | "CORD1S" => (grid::cord1, None),
        "CQUAD8" => (elements::cquad8, None),
        "CTRIA6" => (elements::ctria6, None),
        "CSHEAR" => (elements::cshear, None),
        "CBAR" | "CBEAM" => (elements::cbar, None),
        "CBEND" => (elements::cbend, None),
        "CROD" => (elements::crod, None),
        "CONROD" => (elements::conrod, None),
        "CHEXA" | "CPENTA" | "CTETRA" | "CPYRAM" => (elements::solid, None),
        "PSHELL" => (properties::pshell, Some("PID")),
        "PCOMP" => (properties::pcomp, Some("PID")),
        "PCOMPG" => (properties::pcompg, Some("PID")),
        "PSHEAR" => (properties::pshear, Some("PID")),
        "PBAR" => (properties::pbar, Some("PID")),
        "PBARL" => (properties::pbarl, Some("PID")),
        "PBEAM" => (properties::pbeam, Some("PID")),
        "PBEAML" => (properties::pbeaml, Some("PID")),
        "PBEND" => (properties::pbend, Some("PID")),
        "PROD" => (properties::prod, Some("PID")),
        "PSOLID" => (properties::psolid, Some("PID")),
        "MAT1" | "MAT2" | "MAT8" => (materials::material, None),
        "CONM2" => (masses::conm2, None),
        "CONM1" => (masses::conm1, None),
        "CMASS2" => (masses::cmass2, None),
        "NSM" | "NSM1" | "NSML" | "NSML1" => (masses::nsm, None),
        "PARAM" => (|c, _, m| grid::param(c, m), None),
        "SPC" => (|c, _, m| loads::spc(c, m), None),
        "SPC1" => (|c, _, m| loads::spc1(c, m), None),
        "FORCE" | "MOMENT" => (loads::force, None),
        "GRAV" => (|c, _, m| loads::grav(c, m), None),
        "LOAD" => (|c, _, m| loads::load(c, m), None),
        "RBE2" | "RBE3" => (loads::rigid, None),
        "SPOINT" => (
            |c, _, m| {
                let ids = c.id_list(1, "ID")?;
                m.scalar_points.extend(ids);
                Ok(())
            },
            None,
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

/// For an element card seaload does not read but whose mass comes from what it names:
/// the field holding that reference and whether it is a material (true) or a property.
/// Springs, dampers, bushings, gaps and plot elements carry no mass and are not listed.
pub fn unread_mass_reference(name: &str) -> Option<(usize, bool)> {
    Some(match name {
        "CTRIAX6" => (2, true),
        "CTUBE" | "CBEAM3" | "CQUAD" | "CQUADX" | "CQUADX4" | "CQUADX8" | "CTRIAX" | "CTRAX3"
        | "CTRAX6" | "CPLSTN3" | "CPLSTN4" | "CPLSTN6" | "CPLSTN8" | "CPLSTS3" | "CPLSTS4"
        | "CPLSTS6" | "CPLSTS8" | "CTRIA" | "CRAC2D" | "CRAC3D" | "CHEXCZ" | "CPENTCZ"
        | "CTRIAX3" | "CQUADX9" => (2, false),
        _ => return None,
    })
}
