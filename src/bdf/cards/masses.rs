//! Concentrated and non-structural mass: CONM2, CONM1, CMASS2, NSM, NSM1, NSML, NSML1.

use crate::bdf::card::{Card, FieldResult};
use crate::model::{IdRange, Model, NsmCard, PointMass, PointMassKind};
use crate::source::Span;

/// `CONM2 EID G CID M X1 X2 X3 _ / I11 I21 I22 I31 I32 I33` (fields 1–7, 9–14).
pub fn conm2(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let id = c.id(1, "EID")?;
    let node = c.id(2, "G")?;
    let cid = c.integer_or(3, "CID", 0)?;
    if cid < -1 {
        return Err(c.error(
            3,
            "CID",
            format!("expected -1, 0 or a coordinate system id, found {cid}"),
        ));
    }
    let mass = c.real_or(4, "M", 0.0)?;
    let offset = [
        c.real_or(5, "X1", 0.0)?,
        c.real_or(6, "X2", 0.0)?,
        c.real_or(7, "X3", 0.0)?,
    ];
    let names = ["I11", "I21", "I22", "I31", "I32", "I33"];
    let mut inertia = [0.0; 6];
    for k in 0..6 {
        inertia[k] = c.real_or(9 + k, names[k], 0.0)?;
    }
    m.point_masses.push(PointMass {
        id,
        node,
        kind: PointMassKind::Conm2 {
            cid,
            mass,
            offset,
            inertia,
        },
        span,
    });
    Ok(())
}

/// `CONM1 EID G CID M11 M21 M22 M31 M32 / M33 M41 M42 M43 M44 M51 M52 M53 / M54 M55 M61
/// M62 M63 M64 M65 M66` (fields 1–3, then the 21 values of the lower triangle).
pub fn conm1(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let id = c.id(1, "EID")?;
    let node = c.id(2, "G")?;
    let cid = c.id_or(3, "CID", 0)?;
    let mut v = [0.0; 21];
    for (k, x) in v.iter_mut().enumerate() {
        *x = c.real_or(4 + k, "Mij", 0.0)?;
    }
    m.point_masses.push(PointMass {
        id,
        node,
        kind: PointMassKind::Conm1 {
            cid,
            m: Box::new(v),
        },
        span,
    });
    Ok(())
}

fn component(c: &Card, i: usize, name: &'static str) -> FieldResult<u8> {
    match c.integer_or(i, name, 0)? {
        v @ 0..=6 => Ok(v as u8),
        v => Err(c.error(i, name, format!("expected a component 0-6, found {v}"))),
    }
}

/// `CMASS2 EID M G1 C1 G2 C2` (fields 1–6).
pub fn cmass2(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let id = c.id(1, "EID")?;
    let mass = c.real_or(2, "M", 0.0)?;
    let node = c.id_or(3, "G1", 0)?;
    let c1 = component(c, 4, "C1")?;
    let g2 = c.id_or(5, "G2", 0)?;
    let c2 = component(c, 6, "C2")?;
    m.point_masses.push(PointMass {
        id,
        node,
        kind: PointMassKind::Cmass2 { mass, c1, g2, c2 },
        span,
    });
    Ok(())
}

const TARGETS: [&str; 17] = [
    "PSHELL", "PCOMP", "PCOMPG", "PSHEAR", "PBAR", "PBARL", "PBEAM", "PBEAML", "PROD", "CONROD",
    "ELEMENT", "CQUAD4", "CTRIA3", "CQUAD8", "CTRIA6", "CBAR", "CBEAM",
];

/// `NSM SID TYPE ID1 VALUE1 ID2 VALUE2 ID3 VALUE3` and `NSML` (the same, VALUE a total
/// mass); `NSM1 SID TYPE VALUE ID1 ID2 …` (or `ALL`, `THRU`) and `NSML1`.
pub fn nsm(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let sid = c.id(1, "SID")?;
    let target = c.string_opt(2, "TYPE")?.ok_or_else(|| {
        c.error(
            2,
            "TYPE",
            "expected an element or property type, found a blank field".into(),
        )
    })?;
    let Some(&target) = TARGETS.iter().find(|&&t| t == target) else {
        return Err(c.error(
            2,
            "TYPE",
            format!(
                "NSM type {target:?} is not supported ({})",
                TARGETS.join(", ")
            ),
        ));
    };
    let card: &'static str = match c.name() {
        "NSM" => "NSM",
        "NSM1" => "NSM1",
        "NSML" => "NSML",
        _ => "NSML1",
    };
    let mut entries: Vec<(Option<IdRange>, f64)> = Vec::new();
    if card == "NSM" || card == "NSML" {
        let mut i = 3;
        while i < c.len() {
            if !c.is_blank(i) {
                let id = c.id(i, "ID")?;
                entries.push((
                    Some(IdRange {
                        first: id,
                        last: id,
                    }),
                    c.real(i + 1, "VALUE")?,
                ));
            }
            i += 2;
        }
    } else {
        let value = c.real(3, "VALUE")?;
        if c.text(4).eq_ignore_ascii_case(b"ALL") {
            entries.push((None, value));
        } else {
            for ids in c.id_list(4, "ID")? {
                entries.push((Some(ids), value));
            }
        }
    }
    m.nsm.push(NsmCard {
        sid,
        card,
        target: target.into(),
        entries,
        span,
    });
    Ok(())
}
