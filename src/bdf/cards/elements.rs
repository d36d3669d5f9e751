//! Elements: shells, shear panels, bars, beams, rods and solids.

use crate::bdf::card::{Card, FieldResult};
use crate::bdf::number::Number;
use crate::model::{
    ConrodData, Element, ElementCard, ElementData, ElementKind, Id, LineData, Model, NodeIds,
    Orientation, ShellData, ThetaOrMcid,
};
use crate::source::Span;

fn card_of(name: &str) -> ElementCard {
    match name {
        "CQUAD4" => ElementCard::CQUAD4,
        "CQUADR" => ElementCard::CQUADR,
        "CTRIA3" => ElementCard::CTRIA3,
        "CTRIAR" => ElementCard::CTRIAR,
        "CQUAD8" => ElementCard::CQUAD8,
        "CTRIA6" => ElementCard::CTRIA6,
        "CSHEAR" => ElementCard::CSHEAR,
        "CBAR" => ElementCard::CBAR,
        "CBEAM" => ElementCard::CBEAM,
        "CBEND" => ElementCard::CBEND,
        "CROD" => ElementCard::CROD,
        "CONROD" => ElementCard::CONROD,
        "CHEXA" => ElementCard::CHEXA,
        "CPENTA" => ElementCard::CPENTA,
        "CTETRA" => ElementCard::CTETRA,
        _ => ElementCard::CPYRAM,
    }
}

const G_NAMES: [&str; 20] = [
    "G1", "G2", "G3", "G4", "G5", "G6", "G7", "G8", "G9", "G10", "G11", "G12", "G13", "G14", "G15",
    "G16", "G17", "G18", "G19", "G20",
];

/// Grids from `first`, `count` of them (at most 20); the first `required` must be given.
fn grids(c: &Card, first: usize, count: usize, required: usize) -> FieldResult<NodeIds> {
    let mut ids = [0; 20];
    for k in 0..count {
        ids[k] = if k < required {
            c.id(first + k, G_NAMES[k])?
        } else {
            c.id_or(first + k, G_NAMES[k], 0)?
        };
    }
    Ok(NodeIds::from_slice(&ids[..count]))
}

fn theta_mcid(c: &Card, i: usize) -> FieldResult<ThetaOrMcid> {
    Ok(match c.number(i, "THETA/MCID")? {
        None => ThetaOrMcid::Theta(0.0),
        Some(Number::Real(v)) => ThetaOrMcid::Theta(v),
        Some(Number::Int(v)) if v >= 0 && v <= i32::MAX as i64 => ThetaOrMcid::Mcid(v as Id),
        Some(Number::Int(v)) => {
            return Err(c.error(
                i,
                "MCID",
                format!("expected a non-negative coordinate system id, found {v}"),
            ));
        }
    })
}

fn thicknesses(c: &Card, first: usize, n: usize) -> FieldResult<Option<Box<[Option<f64>; 4]>>> {
    const NAMES: [&str; 4] = ["T1", "T2", "T3", "T4"];
    let mut t = [None; 4];
    for k in 0..n {
        t[k] = c.real_opt(first + k, NAMES[k])?;
    }
    Ok(if t.iter().any(Option::is_some) {
        Some(Box::new(t))
    } else {
        None
    })
}

fn tflag(c: &Card, i: usize) -> FieldResult<u8> {
    match c.integer_or(i, "TFLAG", 0)? {
        v @ (0 | 1) => Ok(v as u8),
        v => Err(c.error(i, "TFLAG", format!("expected 0 or 1, found {v}"))),
    }
}

fn push(
    m: &mut Model,
    c: &Card,
    (id, pid): (Id, Id),
    kind: ElementKind,
    nodes: NodeIds,
    data: ElementData,
    span: Span,
) -> FieldResult<()> {
    m.elements.push(Element {
        id,
        kind,
        card: card_of(c.name()),
        pid,
        nodes,
        data,
        span,
    });
    Ok(())
}

/// Where a shell card keeps its data (field indices).
struct ShellLayout {
    kind: ElementKind,
    /// Grids: how many, how many of them required.
    grids: (usize, usize),
    theta: usize,
    zoffs: usize,
    tflag: usize,
    /// First corner thickness, and how many.
    t: (usize, usize),
}

fn shell(c: &Card, span: Span, m: &mut Model, l: ShellLayout) -> FieldResult<()> {
    let eid = c.id(1, "EID")?;
    let pid = c.id_or(2, "PID", eid)?;
    let nodes = grids(c, 3, l.grids.0, l.grids.1)?;
    let data = ShellData {
        theta_mcid: theta_mcid(c, l.theta)?,
        zoffs: c.real_opt(l.zoffs, "ZOFFS")?,
        tflag: tflag(c, l.tflag)?,
        thickness: thicknesses(c, l.t.0, l.t.1)?,
    };
    push(
        m,
        c,
        (eid, pid),
        l.kind,
        nodes,
        ElementData::Shell(data),
        span,
    )
}

/// `CQUAD4 EID PID G1 G2 G3 G4 THETA/MCID ZOFFS / _ TFLAG T1 T2 T3 T4` (fields 1–8, 10–14);
/// also CQUADR. PID defaults to EID.
pub fn cquad4(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let kind = ElementKind::Quad4;
    shell(
        c,
        span,
        m,
        ShellLayout {
            kind,
            grids: (4, 4),
            theta: 7,
            zoffs: 8,
            tflag: 10,
            t: (11, 4),
        },
    )
}

/// `CTRIA3 EID PID G1 G2 G3 THETA/MCID ZOFFS / _ TFLAG T1 T2 T3` (fields 1–7, 10–13);
/// also CTRIAR.
pub fn ctria3(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let kind = ElementKind::Tria3;
    shell(
        c,
        span,
        m,
        ShellLayout {
            kind,
            grids: (3, 3),
            theta: 6,
            zoffs: 7,
            tflag: 10,
            t: (11, 3),
        },
    )
}

/// `CQUAD8 EID PID G1 G2 G3 G4 G5 G6 / G7 G8 T1 T2 T3 T4 THETA/MCID ZOFFS / TFLAG`
/// (fields 1–17). Mid-side grids G5–G8 may be blank.
pub fn cquad8(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let kind = ElementKind::Quad8;
    shell(
        c,
        span,
        m,
        ShellLayout {
            kind,
            grids: (8, 4),
            theta: 15,
            zoffs: 16,
            tflag: 17,
            t: (11, 4),
        },
    )
}

/// `CTRIA6 EID PID G1 G2 G3 G4 G5 G6 / THETA/MCID ZOFFS T1 T2 T3 TFLAG` (fields 1–14).
pub fn ctria6(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let kind = ElementKind::Tria6;
    shell(
        c,
        span,
        m,
        ShellLayout {
            kind,
            grids: (6, 3),
            theta: 9,
            zoffs: 10,
            tflag: 14,
            t: (11, 3),
        },
    )
}

/// `CSHEAR EID PID G1 G2 G3 G4` (fields 1–6).
pub fn cshear(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let eid = c.id(1, "EID")?;
    let pid = c.id_or(2, "PID", eid)?;
    let nodes = grids(c, 3, 4, 4)?;
    push(
        m,
        c,
        (eid, pid),
        ElementKind::Shear,
        nodes,
        ElementData::None,
        span,
    )
}

/// The orientation of a line element in fields 5–7 (`X1 X2 X3` a vector, or `G0` a grid),
/// `None` when field 5 is blank (CBAR, CBEAM, CBEND).
fn line_orientation(c: &Card) -> FieldResult<Option<Orientation>> {
    Ok(match c.number(5, "X1/G0")? {
        None => None,
        Some(Number::Int(g)) if g > 0 && g <= i32::MAX as i64 => Some(Orientation::Grid(g as Id)),
        Some(Number::Int(g)) => {
            return Err(c.error(5, "G0", format!("expected a positive grid id, found {g}")));
        }
        Some(Number::Real(x1)) => Some(Orientation::Vector([
            x1,
            c.real_or(6, "X2", 0.0)?,
            c.real_or(7, "X3", 0.0)?,
        ])),
    })
}

/// `CBAR EID PID GA GB X1/G0 X2 X3 OFFT / PA PB W1A W2A W3A W1B W2B W3B` (fields 1–16);
/// `CBEAM` the same with BIT (a real) in place of OFFT, and `/ SA SB` (fields 17–18).
pub fn cbar(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let eid = c.id(1, "EID")?;
    let pid = c.id_or(2, "PID", eid)?;
    let ga = c.id(3, "GA")?;
    let gb = c.id(4, "GB")?;
    let orientation = line_orientation(c)?.unwrap_or(Orientation::None);
    let is_beam = c.name() == "CBEAM";
    let offt = match c.number(8, "OFFT") {
        Ok(Some(Number::Real(_))) if is_beam => None, // BIT
        // the old FLAG field: 1 = X1–X3 is a vector, 2 = X1 is G0 (both follow from the fields)
        Ok(Some(Number::Int(1 | 2))) => None,
        _ => {
            let s = c.string_opt(8, "OFFT")?;
            if let Some(s) = &s {
                let ok = s.len() == 3
                    && s.bytes()
                        .all(|b| b == b'G' || b == b'B' || b == b'O' || b == b'E');
                if !ok {
                    return Err(c.error(
                        8,
                        "OFFT",
                        format!("expected an offset code such as GGG or BGG, found {s:?}"),
                    ));
                }
            }
            s.map(String::into_boxed_str)
        }
    };
    let pa = c.integer_or(9, "PA", 0)?.max(0) as u32;
    let pb = c.integer_or(10, "PB", 0)?.max(0) as u32;
    let wa = [
        c.real_or(11, "W1A", 0.0)?,
        c.real_or(12, "W2A", 0.0)?,
        c.real_or(13, "W3A", 0.0)?,
    ];
    let wb = [
        c.real_or(14, "W1B", 0.0)?,
        c.real_or(15, "W2B", 0.0)?,
        c.real_or(16, "W3B", 0.0)?,
    ];
    let sp = if is_beam {
        [c.id_or(17, "SA", 0)?, c.id_or(18, "SB", 0)?]
    } else {
        [0, 0]
    };
    let data = LineData {
        orientation,
        offt,
        pins: [pa, pb],
        offsets: [wa, wb],
        scalar_points: sp,
        bend_geom: None,
    };
    let kind = if is_beam {
        ElementKind::Beam
    } else {
        ElementKind::Bar
    };
    push(
        m,
        c,
        (eid, pid),
        kind,
        NodeIds::from_slice(&[ga, gb]),
        ElementData::Line(Box::new(data)),
        span,
    )
}

/// `CBEND EID PID GA GB X1/G0 X2 X3 GEOM` (fields 1–8): a curved beam or pipe. GEOM
/// (1–4) says how the arc follows from GA, GB, the vector v (X1–X3, or GA → G0) and the
/// PBEND's RB or THETAB (MSC/NX QRG); the mass is taken along that arc.
pub fn cbend(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let eid = c.id(1, "EID")?;
    let pid = c.id_or(2, "PID", eid)?;
    let ga = c.id(3, "GA")?;
    let gb = c.id(4, "GB")?;
    if ga == gb {
        return Err(c.error(4, "GB", format!("GB must differ from GA, both are {ga}")));
    }
    let orientation = match line_orientation(c)? {
        None => return Err(c.error(5, "X1/G0", "a vector v or a grid G0 is required".into())),
        Some(Orientation::Grid(g)) if g == ga || g == gb => {
            return Err(c.error(5, "G0", format!("G0 must differ from GA and GB, found {g}")));
        }
        Some(o) => o,
    };
    let geom = match c.integer(8, "GEOM")? {
        g @ 1..=4 => g as u8,
        g => return Err(c.error(8, "GEOM", format!("expected 1, 2, 3 or 4, found {g}"))),
    };
    let data = LineData {
        orientation,
        offt: None,
        pins: [0, 0],
        offsets: [[0.0; 3]; 2],
        scalar_points: [0, 0],
        bend_geom: Some(geom),
    };
    push(
        m,
        c,
        (eid, pid),
        ElementKind::Beam,
        NodeIds::from_slice(&[ga, gb]),
        ElementData::Line(Box::new(data)),
        span,
    )
}

/// `CROD EID PID G1 G2` (fields 1–4).
pub fn crod(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let eid = c.id(1, "EID")?;
    let pid = c.id_or(2, "PID", eid)?;
    let nodes = NodeIds::from_slice(&[c.id(3, "G1")?, c.id(4, "G2")?]);
    push(
        m,
        c,
        (eid, pid),
        ElementKind::Rod,
        nodes,
        ElementData::None,
        span,
    )
}

/// `CONROD EID G1 G2 MID A J C NSM` (fields 1–8).
pub fn conrod(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let eid = c.id(1, "EID")?;
    let nodes = NodeIds::from_slice(&[c.id(2, "G1")?, c.id(3, "G2")?]);
    let data = ConrodData {
        mid: c.id(4, "MID")?,
        area: c.real_or(5, "A", 0.0)?,
        j: c.real_or(6, "J", 0.0)?,
        c: c.real_or(7, "C", 0.0)?,
        nsm: c.real_or(8, "NSM", 0.0)?,
    };
    push(
        m,
        c,
        (eid, 0),
        ElementKind::Conrod,
        nodes,
        ElementData::Conrod(Box::new(data)),
        span,
    )
}

/// `CHEXA EID PID G1 … G20`, `CPENTA EID PID G1 … G15`, `CTETRA EID PID G1 … G10`,
/// `CPYRAM EID PID G1 … G13` (grids from field 3). The linear or quadratic kind follows
/// from the number of grids given.
pub fn solid(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let eid = c.id(1, "EID")?;
    let pid = c.id(2, "PID")?;
    let (corners, max, lin, quad) = match c.name() {
        "CHEXA" => (8, 20, ElementKind::Hexa8, ElementKind::Hexa20),
        "CPENTA" => (6, 15, ElementKind::Penta6, ElementKind::Penta15),
        "CTETRA" => (4, 10, ElementKind::Tetra4, ElementKind::Tetra10),
        _ => (5, 13, ElementKind::Pyram5, ElementKind::Pyram13),
    };
    let nodes = grids(c, 3, max, corners)?;
    let quadratic = nodes[corners..].iter().any(|&g| g != 0);
    let (kind, nodes) = if quadratic {
        (quad, nodes)
    } else {
        (lin, NodeIds::from_slice(&nodes[..corners]))
    };
    push(m, c, (eid, pid), kind, nodes, ElementData::None, span)
}
