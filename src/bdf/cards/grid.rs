//! GRID, coordinate systems and PARAM.

use crate::bdf::card::{Card, FieldResult};
use crate::model::{CoordDef, CoordKind, CoordSystem, Frame, Model, Node};
use crate::source::Span;
use nalgebra::Point3;

/// `GRID ID CP X1 X2 X3 CD PS SEID` (fields 1–8).
pub fn grid(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let id = c.id(1, "ID")?;
    let cp = c.id_or(2, "CP", 0)?;
    let x = [
        c.real_or(3, "X1", 0.0)?,
        c.real_or(4, "X2", 0.0)?,
        c.real_or(5, "X3", 0.0)?,
    ];
    let cd = c.id_or(6, "CD", 0)?;
    if !c.is_blank(7) {
        c.components_opt(7, "PS")?;
    }
    m.nodes.push(Node {
        id,
        cp,
        x_input: x,
        cd,
        position_model: Point3::origin(),
        span,
    });
    Ok(())
}

fn kind_of(name: &str) -> CoordKind {
    match name.as_bytes()[5] {
        b'C' => CoordKind::Cylindrical,
        b'S' => CoordKind::Spherical,
        _ => CoordKind::Rectangular,
    }
}

/// `CORD2R CID RID A1 A2 A3 B1 B2 B3 / C1 C2 C3` (fields 1–11); also CORD2C, CORD2S.
pub fn cord2(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let id = c.id(1, "CID")?;
    let rid = c.id_or(2, "RID", 0)?;
    let a = [
        c.real_or(3, "A1", 0.0)?,
        c.real_or(4, "A2", 0.0)?,
        c.real_or(5, "A3", 0.0)?,
    ];
    let b = [
        c.real_or(6, "B1", 0.0)?,
        c.real_or(7, "B2", 0.0)?,
        c.real_or(8, "B3", 0.0)?,
    ];
    let cc = [
        c.real_or(9, "C1", 0.0)?,
        c.real_or(10, "C2", 0.0)?,
        c.real_or(11, "C3", 0.0)?,
    ];
    m.coords.push(CoordSystem {
        id,
        kind: kind_of(c.name()),
        def: CoordDef::Points { rid, a, b, c: cc },
        frame: Frame::identity(),
        span,
    });
    Ok(())
}

/// `CORD1R CIDA G1A G2A G3A CIDB G1B G2B G3B` (fields 1–8): one or two systems.
pub fn cord1(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    for first in [1usize, 5] {
        if first == 5 && c.is_blank(5) {
            break;
        }
        let id = c.id(first, if first == 1 { "CIDA" } else { "CIDB" })?;
        let g = [
            c.id(first + 1, "G1")?,
            c.id(first + 2, "G2")?,
            c.id(first + 3, "G3")?,
        ];
        m.coords.push(CoordSystem {
            id,
            kind: kind_of(c.name()),
            def: CoordDef::Grids { g },
            frame: Frame::identity(),
            span,
        });
    }
    Ok(())
}

/// `PARAM N V1 V2` (fields 1–3). WTMASS and GRDPNT are used; every PARAM is kept.
pub fn param(c: &Card, m: &mut Model) -> FieldResult<()> {
    let name = c.string_opt(1, "N")?.ok_or_else(|| {
        c.error(
            1,
            "N",
            "expected a parameter name, found a blank field".into(),
        )
    })?;
    match name.as_str() {
        "WTMASS" => {
            let v = c.real(2, "V1")?;
            if v <= 0.0 {
                return Err(c.error(2, "V1", format!("WTMASS must be positive, found {v}")));
            }
            m.params.wtmass = v;
        }
        "GRDPNT" => m.params.grdpnt = Some(c.integer(2, "V1")?),
        _ => {}
    }
    m.params
        .raw
        .insert(name, c.raw_fields().into_iter().skip(1).collect());
    Ok(())
}
