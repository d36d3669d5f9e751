//! The Abaqus/CalculiX load deck: the model included or written whole, the supports on
//! massless ground nodes tied by SPRING2 springs, one `*STEP, *STATIC` per load case with
//! `*CLOAD`, `*DLOAD ... GRAV` and `*NODE PRINT` of RF on the ground nodes
//! (`formats/loads.md`).

use std::collections::BTreeMap;
use std::io::Write;

use super::{
    DeckWriteError, LoadCase, LoadsError, Support, in_node_frame, real_inp, validate_case,
};
use crate::inp::InpOptions;
use crate::model::{CoordKind, Id, Model};

/// Where the deck gets the model data.
#[derive(Debug, Clone, Copy)]
pub enum InpModelData<'a> {
    /// `*INCLUDE, INPUT=path`: the path as it is to be written.
    Include(&'a str),
    /// The model written whole by [`crate::inp::write_inp_with`] with these options
    /// (`calculix: true` for CalculiX).
    Whole(InpOptions),
}

/// How to write the INP deck.
#[derive(Debug, Clone, Copy)]
pub struct InpDeckOptions<'a> {
    /// The model data.
    pub model: InpModelData<'a>,
    /// Write each nodal moment as the model carries it ([`super::carried_moments`]): on
    /// the node's rotations (`*CLOAD` dofs 4–6) where its elements are stiff in rotation,
    /// spread as forces over its elements' nodes where not (CalculiX's expanded shells
    /// have no drilling rotation, its solids no rotation at all). Off: every moment on
    /// dofs 4–6.
    pub carry_moments: bool,
}

/// Name of the node set of the ground nodes.
pub const GROUND_SET: &str = "SEALOAD_GROUND";
/// Name of the element set gravity acts on (every element and point mass of the model).
pub const GRAVITY_SET: &str = "SEALOAD_ALL";

/// The ground nodes written: (ground node id, supported grid, component).
pub type GroundNodes = Vec<(Id, Id, u8)>;

/// Writes the deck for `cases` on `model` into `out`; returns the ground nodes. New node
/// and element ids start above every id the model (and the mass nodes of its offset
/// point masses) can use.
pub fn write_inp_deck(
    model: &Model,
    cases: &[LoadCase],
    support: &Support,
    opts: &InpDeckOptions,
    out: &mut impl Write,
) -> Result<GroundNodes, DeckWriteError> {
    let invalid = DeckWriteError::Invalid;
    for c in cases {
        validate_case(model, c).map_err(invalid)?;
    }
    let converted: Vec<LoadCase>;
    let cases = if opts.carry_moments {
        converted = cases
            .iter()
            .map(|c| super::carried_moments(model, c).map(|(c, _)| c))
            .collect::<Result<_, _>>()
            .map_err(invalid)?;
        &converted[..]
    } else {
        cases
    };
    let f = model.si_factors();
    let l = f.length;
    let extra = (model.point_masses.len() + 2 * model.rigid.len() + 1) as Id;
    let max_node = model.nodes.iter().map(|n| n.id).max().unwrap_or(0);
    let max_element = model
        .elements
        .iter()
        .map(|e| e.id)
        .chain(model.point_masses.iter().map(|p| p.id))
        .chain(model.rigid.iter().map(|r| r.id))
        .max()
        .unwrap_or(0);
    let first_node = round_up(max_node.saturating_add(extra));
    let first_element = round_up(max_element.saturating_add(2 * extra));

    writeln!(
        out,
        "** seaload {}: {} load case(s), one *STEP each; see formats/loads.md",
        env!("CARGO_PKG_VERSION"),
        cases.len()
    )?;
    match opts.model {
        InpModelData::Include(path) => writeln!(out, "*INCLUDE, INPUT={path}")?,
        InpModelData::Whole(o) => {
            crate::inp::write_inp_with(model, out, o)?;
        }
    }
    writeln!(
        out,
        "** ---- seaload: supports on ground nodes, gravity set"
    )?;
    writeln!(out, "** seaload support: {}", support.describe())?;
    writeln!(out, "*NODE, NSET={GROUND_SET}")?;
    let mut ground: GroundNodes = Vec::new();
    let mut s = String::new();
    for (k, c) in support.constraints.iter().enumerate() {
        let id = first_node + k as Id;
        let p = c.position_model / l;
        s.clear();
        s.push_str(&format!("{id}, "));
        real_inp(p.x, &mut s);
        s.push_str(", ");
        real_inp(p.y, &mut s);
        s.push_str(", ");
        real_inp(p.z, &mut s);
        writeln!(out, "{s}")?;
        ground.push((id, c.node, c.dof));
    }
    // ground nodes of grids with a displacement frame get the same *TRANSFORM
    let mut by_cd: BTreeMap<Id, Vec<Id>> = BTreeMap::new();
    for &(g, n, _) in &ground {
        let cd = model.node(n).map_or(0, |x| x.cd);
        if cd != 0 {
            by_cd.entry(cd).or_default().push(g);
        }
    }
    for (cd, ids) in by_cd {
        let Some(c) = model.coord(cd) else {
            return Err(invalid(LoadsError::MissingFrame { node: ids[0], cd }));
        };
        let fr = &c.frame;
        let o = fr.origin_model;
        let (ty, a, b) = match c.kind {
            CoordKind::Rectangular => (
                "R",
                fr.axes_model.column(0).into_owned(),
                fr.axes_model.column(1).into_owned(),
            ),
            CoordKind::Cylindrical => ("C", o.coords / l, (o.coords + fr.axes_model.column(2)) / l),
            CoordKind::Spherical => ("S", o.coords / l, (o.coords + fr.axes_model.column(2)) / l),
        };
        writeln!(out, "*NSET, NSET={GROUND_SET}-T{cd}")?;
        for g in &ids {
            writeln!(out, "{g}")?;
        }
        writeln!(out, "*TRANSFORM, NSET={GROUND_SET}-T{cd}, TYPE={ty}")?;
        let v: Vec<String> = [a.x, a.y, a.z, b.x, b.y, b.z]
            .iter()
            .map(|x| {
                let mut t = String::new();
                real_inp(*x, &mut t);
                t
            })
            .collect();
        writeln!(out, "{}", v.join(", "))?;
    }
    // spring stiffness: largest Young's modulus × model size (deck units); a determinate
    // support's reactions do not depend on it
    let e_max = model
        .materials
        .iter()
        .filter_map(|m| m.e)
        .fold(0.0f64, f64::max);
    let size = super::model_length_m(model);
    let k_si = if e_max > 0.0 { e_max * size } else { 1e12 };
    let k = k_si / (f.force / l);
    for dof in 1..=3u8 {
        let springs: Vec<(usize, &(Id, Id, u8))> = ground
            .iter()
            .enumerate()
            .filter(|(_, g)| g.2 == dof)
            .collect();
        if springs.is_empty() {
            continue;
        }
        writeln!(out, "*ELEMENT, TYPE=SPRING2, ELSET=SEALOAD_SPRING{dof}")?;
        for (k_, (g, n, _)) in springs {
            writeln!(out, "{}, {n}, {g}", first_element + k_ as Id)?;
        }
        s.clear();
        real_inp(k, &mut s);
        writeln!(out, "*SPRING, ELSET=SEALOAD_SPRING{dof}\n{dof}, {dof}\n{s}")?;
    }
    writeln!(out, "*BOUNDARY\n{GROUND_SET}, 1, 3")?;
    writeln!(out, "*ELSET, ELSET={GRAVITY_SET}")?;
    let mut ids: Vec<Id> = model.elements.iter().map(|e| e.id).collect();
    ids.extend(model.point_masses.iter().map(|p| p.id));
    for chunk in ids.chunks(16) {
        let t: Vec<String> = chunk.iter().map(Id::to_string).collect();
        writeln!(out, "{}", t.join(", "))?;
    }

    let mut s = String::with_capacity(1 << 20);
    for c in cases {
        s.push_str(&format!(
            "** seaload case {}: {}\n",
            c.id,
            c.name.replace('\n', " ")
        ));
        if let Some(t) = c.time_s {
            s.push_str(&format!("** time {t} s\n"));
        }
        s.push_str("*STEP\n*STATIC\n*CLOAD, OP=NEW\n");
        for nl in &c.nodal {
            let (_, force, moment) = in_node_frame(model, nl).map_err(invalid)?;
            let force = force / f.force;
            let moment = moment / f.moment();
            for (d, v) in force.iter().chain(moment.iter()).enumerate() {
                if *v == 0.0 {
                    continue;
                }
                s.push_str(&format!("{}, {}, ", nl.node, d + 1));
                real_inp(*v, &mut s);
                s.push('\n');
            }
            if s.len() > 1 << 20 {
                out.write_all(s.as_bytes())?;
                s.clear();
            }
        }
        let g = c.gravity_model_m_s2 / f.acceleration;
        s.push_str("*DLOAD, OP=NEW\n");
        // always one line, so that OP=NEW replaces an earlier step's gravity
        let n = if g.norm() > 0.0 {
            g / g.norm()
        } else {
            nalgebra::Vector3::new(0.0, 0.0, -1.0)
        };
        s.push_str(&format!("{GRAVITY_SET}, GRAV, "));
        for (i, v) in [g.norm(), n.x, n.y, n.z].iter().enumerate() {
            if i > 0 {
                s.push_str(", ");
            }
            real_inp(*v, &mut s);
        }
        s.push('\n');
        s.push_str(&format!(
            "*NODE PRINT, NSET={GROUND_SET}, TOTALS=YES\nRF\n*END STEP\n"
        ));
    }
    out.write_all(s.as_bytes())?;
    Ok(ground)
}

/// The next multiple of 1000 above `n` (new ids that stand out).
fn round_up(n: Id) -> Id {
    (n / 1000 + 1).saturating_mul(1000)
}
