//! Properties: shells (PSHELL, PCOMP, PCOMPG, PSHEAR), lines (PBAR, PBARL, PBEAM,
//! PBEAML, PROD) and solids (PSOLID). Only what mass needs is interpreted; every field
//! is kept for writing back.

use crate::bdf::card::{Card, FieldResult};
use crate::model::section::section_area;
use crate::model::{BeamStation, Id, Model, Property, PropertyMass, Section, SectionPly, Station};
use crate::source::Span;

#[allow(clippy::too_many_arguments)]
fn push(
    m: &mut Model,
    c: &Card,
    card: &'static str,
    mass: PropertyMass,
    materials: Vec<Id>,
    section: Section,
    span: Span,
) -> FieldResult<()> {
    let id = c.id(1, "PID")?;
    let materials = materials.into_iter().filter(|&x| x != 0).collect();
    m.properties.push(Property {
        id,
        card,
        mass,
        materials,
        section,
        name: None,
        raw: c.raw_fields(),
        span,
    });
    Ok(())
}

/// `PSHELL PID MID1 T MID2 12I/T**3 MID3 TS/T NSM / Z1 Z2 MID4` (fields 1–11).
/// Mass per area: ρ(MID1)·T + NSM (MID2's density when MID1 is blank).
pub fn pshell(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let mid1 = c.id_or(2, "MID1", 0)?;
    let t = c.real_or(3, "T", 0.0)?;
    // MID2 = -1 asks for plane strain: no bending material
    let mid2 = if c.integer_or(4, "MID2", 0)? == -1 {
        0
    } else {
        c.id_or(4, "MID2", 0)?
    };
    let bend_ratio = c.real_opt(5, "12I/T**3")?;
    let mid3 = c.id_or(6, "MID3", 0)?;
    c.real_opt(7, "TS/T")?;
    let nsm = c.real_or(8, "NSM", 0.0)?;
    c.real_opt(9, "Z1")?;
    c.real_opt(10, "Z2")?;
    let mid4 = c.id_or(11, "MID4", 0)?;
    let mass_mid = if mid1 != 0 { mid1 } else { mid2 };
    let layers = if mass_mid != 0 {
        vec![(mass_mid, t)]
    } else {
        Vec::new()
    };
    // one isotropic material for membrane and bending (the usual plate) or a membrane:
    // anything else is kept only as its fields
    let plain_bending =
        mid2 == mid1 && (mid3 == 0 || mid3 == mid1) && bend_ratio.is_none_or(|r| r == 1.0);
    let section = if mid1 != 0 && mid4 == 0 && (plain_bending || (mid2 == 0 && mid3 == 0)) {
        Section::Shell {
            mid: mid1,
            t,
            nsm,
            membrane: mid2 == 0,
        }
    } else {
        Section::Other
    };
    push(
        m,
        c,
        "PSHELL",
        PropertyMass::Area {
            layers,
            nsm,
            element_thickness: true,
        },
        vec![mid1, mid2, mid3, mid4],
        section,
        span,
    )
}

fn lam(c: &Card) -> FieldResult<Option<String>> {
    let lam = c.string_opt(8, "LAM")?;
    if let Some(l) = &lam
        && !matches!(l.as_str(), "SYM" | "MEM" | "BEND" | "SMEAR" | "SMCORE")
    {
        return Err(c.error(
            8,
            "LAM",
            format!("expected SYM, MEM, BEND, SMEAR or SMCORE, found {l:?}"),
        ));
    }
    Ok(lam)
}

/// `PCOMP PID Z0 NSM SB FT TREF GE LAM / MID1 T1 THETA1 SOUT1 MID2 T2 THETA2 SOUT2 …`
/// (fields 1–8, then 4 per ply). A blank MID or T repeats the ply before; `LAM = SYM`
/// lists the plies once for both halves. Mass per area: Σ ρ(MIDi)·Ti + NSM.
pub fn pcomp(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    laminate(c, span, m, "PCOMP", 4, 0)
}

/// `PCOMPG PID Z0 NSM SB FT TREF GE LAM / GPLYID1 MID1 T1 THETA1 SOUT1 _ _ _ / …`
/// (fields 1–8, then 8 per ply, the ply id first).
pub fn pcompg(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    laminate(c, span, m, "PCOMPG", 8, 1)
}

/// PCOMP and PCOMPG: plies of `stride` fields from field 9, MID at `shift` into a ply
/// (after PCOMPG's global ply id), then T and THETA.
fn laminate(
    c: &Card,
    span: Span,
    m: &mut Model,
    card: &'static str,
    stride: usize,
    shift: usize,
) -> FieldResult<()> {
    c.real_opt(2, "Z0")?;
    let nsm = c.real_or(3, "NSM", 0.0)?;
    let lam = lam(c)?;
    let mut layers: Vec<(Id, f64)> = Vec::new();
    let mut angles: Vec<f64> = Vec::new();
    let mut i = 9;
    while i < c.len() {
        if (0..4 + shift).all(|k| c.is_blank(i + k)) {
            i += stride;
            continue;
        }
        if shift == 1 {
            c.id(i, "GPLYIDi")?;
        }
        let f = i + shift;
        let prev = layers.last().copied();
        let mid = if c.is_blank(f) {
            prev.map(|p| p.0)
        } else {
            Some(c.id(f, "MIDi")?)
        };
        let t = if c.is_blank(f + 1) {
            prev.map(|p| p.1)
        } else {
            Some(c.real(f + 1, "Ti")?)
        };
        let (Some(mid), Some(t)) = (mid, t) else {
            return Err(c.error(
                f,
                "MIDi",
                "the first ply needs a material and a thickness".into(),
            ));
        };
        angles.push(c.real_or(f + 2, "THETAi", 0.0)?);
        layers.push((mid, t));
        i += stride;
    }
    if layers.is_empty() {
        return Err(c.error(9, "MID1", format!("{card} has no plies")));
    }
    if lam.as_deref() == Some("SYM") {
        let mirror: Vec<_> = layers.iter().rev().copied().collect();
        layers.extend(mirror);
        let mirror: Vec<_> = angles.iter().rev().copied().collect();
        angles.extend(mirror);
    }
    let mids = layers.iter().map(|l| l.0).collect();
    // MEM, BEND, SMEAR and SMCORE change what the plies mean: not convertible
    let section = if lam.is_none() || lam.as_deref() == Some("SYM") {
        Section::Composite {
            plies: layers
                .iter()
                .zip(&angles)
                .map(|(&(mid, t), &theta_deg)| SectionPly { mid, t, theta_deg })
                .collect(),
            nsm,
        }
    } else {
        Section::Other
    };
    push(
        m,
        c,
        card,
        PropertyMass::Area {
            layers,
            nsm,
            element_thickness: false,
        },
        mids,
        section,
        span,
    )
}

/// `PSHEAR PID MID T NSM F1 F2` (fields 1–6).
pub fn pshear(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let mid = c.id(2, "MID")?;
    let t = c.real(3, "T")?;
    let nsm = c.real_or(4, "NSM", 0.0)?;
    push(
        m,
        c,
        "PSHEAR",
        PropertyMass::Area {
            layers: vec![(mid, t)],
            nsm,
            element_thickness: false,
        },
        vec![mid],
        Section::Shear { mid, t, nsm },
        span,
    )
}

fn uniform(mid: Id, area: f64, nsm: f64) -> PropertyMass {
    PropertyMass::Line {
        mid,
        stations: vec![Station {
            x_rel: 0.0,
            area,
            nsm,
        }],
    }
}

/// `PBAR PID MID A I1 I2 J NSM` (fields 1–7, then stress points and K1, K2, I12).
pub fn pbar(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let mid = c.id(2, "MID")?;
    let area = c.real_or(3, "A", 0.0)?;
    let i1 = c.real_or(4, "I1", 0.0)?;
    let i2 = c.real_or(5, "I2", 0.0)?;
    let j = c.real_or(6, "J", 0.0)?;
    let nsm = c.real_or(7, "NSM", 0.0)?;
    let i12 = c.real_or(19, "I12", 0.0)?;
    let section = Section::BeamGeneral {
        mid,
        area,
        i1,
        i2,
        i12,
        j,
        nsm,
    };
    push(
        m,
        c,
        "PBAR",
        uniform(mid, area, nsm),
        vec![mid],
        section,
        span,
    )
}

/// `PBEND PID MID A I1 I2 J RB THETAB / C1 … F2 / K1 K2 NSM RC ZC DELTAN` (fields 1–22;
/// A a real), or the pipe form `PBEND PID MID FSI RM T P RB THETAB / _ _ NSM RC ZC`
/// (FSI an integer 1–6, NSM field 11), whose area is that of the pipe wall,
/// 2π·RM·T (exact for an annulus of mean radius RM). Mass per length ρA + NSM along the
/// arc; RB and THETAB go to [`Model::bend_arcs`] for the arc of the CBENDs. Its
/// section, for writing in another format, is a general beam (A, I1, I2, J) or, for the
/// pipe form, a TUBE of the same wall.
pub fn pbend(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    use crate::bdf::number::Number;
    let pid = c.id(1, "PID")?;
    let mid = c.id(2, "MID")?;
    let (area, nsm, section) = match c.number(3, "A/FSI")? {
        Some(Number::Real(_)) => {
            let area = c.real(3, "A")?;
            let i1 = c.real_or(4, "I1", 0.0)?;
            let i2 = c.real_or(5, "I2", 0.0)?;
            let j = c.real_or(6, "J", 0.0)?;
            let nsm = c.real_or(19, "NSM", 0.0)?;
            let section = Section::BeamGeneral {
                mid,
                area,
                i1,
                i2,
                i12: 0.0,
                j,
                nsm,
            };
            (area, nsm, section)
        }
        Some(Number::Int(fsi)) => {
            if !(1..=6).contains(&fsi) {
                return Err(c.error(3, "FSI", format!("expected 1 to 6, found {fsi}")));
            }
            let rm = c.real(4, "RM")?;
            let t = c.real(5, "T")?;
            let nsm = c.real_or(11, "NSM", 0.0)?;
            // the wall as a TUBE of outer radius RM + T/2 and inner RM − T/2, whose area
            // π((RM + T/2)² − (RM − T/2)²) is the pipe's 2π·RM·T
            let section = Section::BeamShape {
                mid,
                shape: "TUBE".into(),
                dims: vec![rm + 0.5 * t, rm - 0.5 * t],
                nsm,
            };
            (2.0 * std::f64::consts::PI * rm * t, nsm, section)
        }
        None => {
            return Err(c.error(
                3,
                "A/FSI",
                "the area A (a real) or the pipe flag FSI (an integer) is required".into(),
            ));
        }
    };
    let radius = c.real_opt(7, "RB")?;
    let angle_deg = c.real_opt(8, "THETAB")?;
    if let Some(r) = radius.filter(|r| r.is_nan() || *r <= 0.0) {
        return Err(c.error(
            7,
            "RB",
            format!("the bend radius must be positive, found {r}"),
        ));
    }
    if let Some(a) = angle_deg.filter(|a| !(*a > 0.0 && *a < 360.0)) {
        return Err(c.error(
            8,
            "THETAB",
            format!("the arc angle must be between 0 and 360 degrees, found {a}"),
        ));
    }
    m.bend_arcs
        .insert(pid, crate::model::BendArc { radius, angle_deg });
    push(
        m,
        c,
        "PBEND",
        uniform(mid, area, nsm),
        vec![mid],
        section,
        span,
    )
}

/// `PROD PID MID A J C NSM` (fields 1–6).
pub fn prod(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let mid = c.id(2, "MID")?;
    let area = c.real(3, "A")?;
    let j = c.real_or(4, "J", 0.0)?;
    let nsm = c.real_or(6, "NSM", 0.0)?;
    let section = Section::Rod { mid, area, j, nsm };
    push(
        m,
        c,
        "PROD",
        uniform(mid, area, nsm),
        vec![mid],
        section,
        span,
    )
}

/// `PSOLID PID MID CORDM IN STRESS ISOP FCTN` (fields 1–7).
pub fn psolid(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let mid = c.id(2, "MID")?;
    let section = Section::Solid { mid };
    push(
        m,
        c,
        "PSOLID",
        PropertyMass::Solid { mid },
        vec![mid],
        section,
        span,
    )
}

/// Number of dimensions of a PBARL/PBEAML section type, or `None` if unknown.
fn dim_count(section: &str) -> Option<usize> {
    Some(match section {
        "ROD" => 1,
        "TUBE" | "TUBE2" | "BAR" => 2,
        "HEXA" => 3,
        "BOX" | "I1" | "CHAN" | "CHAN1" | "CHAN2" | "T" | "T1" | "T2" | "L" | "H" | "CROSS"
        | "Z" => 4,
        "BOX1" | "I" => 6,
        _ => return None,
    })
}

fn section_type(c: &Card) -> FieldResult<(String, usize)> {
    let ty = c.string_opt(4, "TYPE")?.ok_or_else(|| {
        c.error(
            4,
            "TYPE",
            "expected a section type, found a blank field".into(),
        )
    })?;
    match dim_count(&ty) {
        Some(n) => Ok((ty, n)),
        None => Err(c.error(
            4,
            "TYPE",
            format!("section type {ty:?} is not supported (ROD, TUBE, TUBE2, BAR, BOX, BOX1, I, I1, CHAN, CHAN1, CHAN2, T, T1, T2, L, H, CROSS, Z, HEXA)"),
        )),
    }
}

fn dims(c: &Card, first: usize, n: usize) -> FieldResult<Vec<f64>> {
    const NAMES: [&str; 6] = ["DIM1", "DIM2", "DIM3", "DIM4", "DIM5", "DIM6"];
    (0..n).map(|k| c.real(first + k, NAMES[k])).collect()
}

fn area_checked(c: &Card, field: usize, ty: &str, d: &[f64]) -> FieldResult<f64> {
    let a = section_area(ty, d).unwrap_or(0.0);
    if a.is_nan() || a <= 0.0 {
        return Err(c.error(
            field,
            "DIM1",
            format!("the {ty} section's dimensions {d:?} give a non-positive area {a}"),
        ));
    }
    Ok(a)
}

/// `PBARL PID MID GROUP TYPE / DIM1 … DIMn NSM` (fields 1–4, dims from 9).
pub fn pbarl(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let mid = c.id(2, "MID")?;
    let (ty, n) = section_type(c)?;
    let d = dims(c, 9, n)?;
    let nsm = c.real_or(9 + n, "NSM", 0.0)?;
    let a = area_checked(c, 9, &ty, &d)?;
    let section = Section::BeamShape {
        mid,
        shape: ty.into(),
        dims: d,
        nsm,
    };
    push(
        m,
        c,
        "PBARL",
        uniform(mid, a, nsm),
        vec![mid],
        section,
        span,
    )
}

/// `PBEAML PID MID GROUP TYPE / DIM1(A) … DIMn(A) NSM(A) SO(1) X(1)/XB DIM1(1) … NSM(1) …`
/// (dims from 9; each further station: SO, X/XB, n dims, NSM). Mass per length is linear
/// between stations.
pub fn pbeaml(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let mid = c.id(2, "MID")?;
    let (ty, n) = section_type(c)?;
    let d = dims(c, 9, n)?;
    let nsm = c.real_or(9 + n, "NSM", 0.0)?;
    let mut stations = vec![Station {
        x_rel: 0.0,
        area: area_checked(c, 9, &ty, &d)?,
        nsm,
    }];
    let mut uniform_shape = true;
    let mut i = 10 + n;
    while i < c.len() && !(0..n + 3).all(|k| c.is_blank(i + k)) {
        c.string_opt(i, "SO")?;
        let x = c.real_or(i + 1, "X/XB", 1.0)?;
        // blank dimensions at a station repeat end A's
        let mut ds = Vec::with_capacity(n);
        for k in 0..n {
            ds.push(if c.is_blank(i + 2 + k) {
                d[k]
            } else {
                c.real(i + 2 + k, "DIMi")?
            });
        }
        let nsm_i = c.real_or(i + 2 + n, "NSM", nsm)?;
        uniform_shape &= ds == d && nsm_i == nsm;
        stations.push(Station {
            x_rel: x,
            area: area_checked(c, i + 2, &ty, &ds)?,
            nsm: nsm_i,
        });
        i += n + 3;
    }
    stations.sort_by(|a, b| a.x_rel.total_cmp(&b.x_rel));
    let section = if uniform_shape {
        Section::BeamShape {
            mid,
            shape: ty.into(),
            dims: d,
            nsm,
        }
    } else {
        Section::Other
    };
    push(
        m,
        c,
        "PBEAML",
        PropertyMass::Line { mid, stations },
        vec![mid],
        section,
        span,
    )
}

/// `PBEAM PID MID A(A) I1(A) I2(A) I12(A) J(A) NSM(A) / C1(A) … F2(A) / SO X/XB A I1 I2
/// I12 J NSM / [C1 … F2 when SO = YES] … / K1 K2 S1 S2 NSI(A) NSI(B) CW(A) CW(B) / M1(A) …`
/// Stations are recognised by their SO word (YES, YESA, NO); a blank A or NSM at a
/// station repeats end A's.
pub fn pbeam(c: &Card, span: Span, m: &mut Model) -> FieldResult<()> {
    let mid = c.id(2, "MID")?;
    let a = c.real_or(3, "A(A)", 0.0)?;
    let i1 = c.real_or(4, "I1(A)", 0.0)?;
    let i2 = c.real_or(5, "I2(A)", 0.0)?;
    let i12 = c.real_or(6, "I12(A)", 0.0)?;
    let j = c.real_or(7, "J(A)", 0.0)?;
    let nsm = c.real_or(8, "NSM(A)", 0.0)?;
    let mut uniform_section = true;
    let end_a = BeamStation {
        x_rel: 0.0,
        area: a,
        i1,
        i2,
        i12,
        j,
        nsm,
    };
    let mut constants = vec![end_a];
    let is_so = |i: usize| {
        matches!(
            c.text(i).to_ascii_uppercase().as_slice(),
            b"YES" | b"YESA" | b"NO"
        )
    };
    let mut i = 9;
    // end A's stress-point line, when present
    if i < c.len() && !is_so(i) {
        i += 8;
    }
    while i < c.len() && is_so(i) {
        let so = c.text(i).to_ascii_uppercase();
        let x = c.real_or(i + 1, "X/XB", 1.0)?;
        let here = BeamStation {
            x_rel: x,
            area: c.real_or(i + 2, "A", a)?,
            i1: c.real_or(i + 3, "I1", i1)?,
            i2: c.real_or(i + 4, "I2", i2)?,
            i12: c.real_or(i + 5, "I12", i12)?,
            j: c.real_or(i + 6, "J", j)?,
            nsm: c.real_or(i + 7, "NSM", nsm)?,
        };
        uniform_section &= BeamStation { x_rel: 0.0, ..here } == end_a;
        constants.push(here);
        i += 8;
        if so == b"YES" {
            i += 8;
        }
    }
    constants.sort_by(|a, b| a.x_rel.total_cmp(&b.x_rel));
    let stations = constants
        .iter()
        .map(|s| Station {
            x_rel: s.x_rel,
            area: s.area,
            nsm: s.nsm,
        })
        .collect();
    let section = if uniform_section {
        Section::BeamGeneral {
            mid,
            area: a,
            i1,
            i2,
            i12,
            j,
            nsm,
        }
    } else {
        Section::TaperedBeam {
            mid,
            stations: constants,
        }
    };
    push(
        m,
        c,
        "PBEAM",
        PropertyMass::Line { mid, stations },
        vec![mid],
        section,
        span,
    )
}

#[cfg(test)]
mod tests {
    use super::section_area;

    #[test]
    fn section_areas_by_hand() {
        assert!((section_area("ROD", &[2.0]).unwrap() - 4.0 * std::f64::consts::PI).abs() < 1e-12);
        assert_eq!(section_area("BAR", &[2.0, 3.0]), Some(6.0));
        // BOX 10 wide, 20 high, walls 1 (top/bottom) and 2 (sides): 200 − 6·18
        assert_eq!(
            section_area("BOX", &[10.0, 20.0, 1.0, 2.0]),
            Some(200.0 - 6.0 * 18.0)
        );
        // I: height 10, flanges 6 and 4 wide, web 1, flange thicknesses 1 and 2
        assert_eq!(
            section_area("I", &[10.0, 6.0, 4.0, 1.0, 1.0, 2.0]),
            Some(6.0 + 8.0 + 7.0)
        );
        // L 5 × 8, legs 1 and 2: 5·1 + 7·2
        assert_eq!(section_area("L", &[5.0, 8.0, 1.0, 2.0]), Some(19.0));
        assert_eq!(section_area("NOPE", &[1.0]), None);
    }
}
