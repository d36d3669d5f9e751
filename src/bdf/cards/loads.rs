//! Constraints, loads and rigid elements kept for writing back: SPC, SPC1, FORCE,
//! MOMENT, GRAV, LOAD, RBE2, RBE3.

use crate::bdf::card::{Card, FieldResult};
use crate::model::{Id, LoadCard, Model, RigidElement};
use crate::source::Span;

/// `SPC SID G1 C1 D1 G2 C2 D2` (fields 1–7).
pub fn spc(c: &Card, m: &mut Model) -> FieldResult<()> {
    let sid = c.id(1, "SID")?;
    let mut entries = Vec::new();
    for first in [2usize, 5] {
        if c.is_blank(first) {
            continue;
        }
        let g = c.id(first, "G")?;
        let comp = c.components_opt(first + 1, "C")?.unwrap_or_default();
        let d = c.real_or(first + 2, "D", 0.0)?;
        entries.push((g, comp.into_boxed_str(), d));
    }
    m.loads.push(LoadCard::Spc { sid, entries });
    Ok(())
}

/// `SPC1 SID C G1 G2 … ` (fields 1–…; `THRU` ranges).
pub fn spc1(c: &Card, m: &mut Model) -> FieldResult<()> {
    let sid = c.id(1, "SID")?;
    let components = c.components_opt(2, "C")?.ok_or_else(|| {
        c.error(
            2,
            "C",
            "expected component digits, found a blank field".into(),
        )
    })?;
    let grids = c.id_list(3, "G")?;
    m.loads.push(LoadCard::Spc1 {
        sid,
        components: components.into_boxed_str(),
        grids,
    });
    Ok(())
}

/// `FORCE SID G CID F N1 N2 N3` and `MOMENT SID G CID M N1 N2 N3` (fields 1–7).
pub fn force(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let sid = c.id(1, "SID")?;
    let g = c.id(2, "G")?;
    let cid = c.id_or(3, "CID", 0)?;
    let f = c.real_or(4, "F", 0.0)?;
    let n = [
        c.real_or(5, "N1", 0.0)?,
        c.real_or(6, "N2", 0.0)?,
        c.real_or(7, "N3", 0.0)?,
    ];
    m.loads.push(LoadCard::Force {
        moment: c.name() == "MOMENT",
        sid,
        g,
        cid,
        f,
        n,
        span,
    });
    Ok(())
}

/// `GRAV SID CID A N1 N2 N3 MB` (fields 1–7).
pub fn grav(c: &Card, m: &mut Model) -> FieldResult<()> {
    let sid = c.id(1, "SID")?;
    let cid = c.id_or(2, "CID", 0)?;
    let a = c.real(3, "A")?;
    let n = [
        c.real_or(4, "N1", 0.0)?,
        c.real_or(5, "N2", 0.0)?,
        c.real_or(6, "N3", 0.0)?,
    ];
    let mb = c.integer_or(7, "MB", 0)?;
    m.loads.push(LoadCard::Grav { sid, cid, a, n, mb });
    Ok(())
}

/// `LOAD SID S S1 L1 S2 L2 …` (fields 1–…).
pub fn load(c: &Card, m: &mut Model) -> FieldResult<()> {
    let sid = c.id(1, "SID")?;
    let s = c.real(2, "S")?;
    let mut terms = Vec::new();
    let mut i = 3;
    while i < c.len() {
        if !c.is_blank(i) {
            terms.push((c.real(i, "Si")?, c.id(i + 1, "Li")?));
        }
        i += 2;
    }
    m.loads.push(LoadCard::Load { sid, s, terms });
    Ok(())
}

/// `RBE2 EID GN CM GM1 GM2 …` and `RBE3 EID _ REFGRID REFC WT1 C1 G1,1 …`: kept whole;
/// the grids they name are checked.
pub fn rigid(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let id = c.id(1, "EID")?;
    let mut nodes: Vec<Id> = Vec::new();
    let mut components = None;
    if c.name() == "RBE2" {
        nodes.push(c.id(2, "GN")?);
        components = c.components_opt(3, "CM")?.map(Into::into);
        for i in 4..c.len() {
            // a trailing real is ALPHA (thermal expansion)
            match c.number(i, "GMi")? {
                Some(crate::bdf::number::Number::Int(_)) => nodes.push(c.id(i, "GMi")?),
                Some(crate::bdf::number::Number::Real(_)) | None => {}
            }
        }
    } else {
        nodes.push(c.id(3, "REFGRID")?);
    }
    let card = if c.name() == "RBE2" { "RBE2" } else { "RBE3" };
    m.rigid.push(RigidElement {
        id,
        card,
        raw: c.raw_fields(),
        nodes,
        components,
        span,
    });
    Ok(())
}
