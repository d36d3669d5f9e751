//! The Nastran load deck: SOL 101, one SUBCASE per load case, the model included or
//! copied, FORCE*/MOMENT* in large field, GRAV*, LOAD* and SPC1 (`formats/loads.md`).

use std::io::Write;

use super::{DeckWriteError, LoadCase, LoadsError, Support, in_node_frame, real16, validate_case};
use crate::model::{Id, LoadCard, Model};

/// Where the deck gets the model's bulk data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BulkData<'a> {
    /// `INCLUDE 'path'` in the bulk data section: the path as it is to be written
    /// (relative to where the solver runs). The included file must be bulk data only.
    Include(&'a str),
    /// The model written into the deck by seaload's own writer, large field (cards
    /// seaload does not read are not carried over, nor the model's own load and
    /// constraint cards).
    Copy,
}

/// How to write the Nastran deck.
#[derive(Debug, Clone, Copy)]
pub struct BdfDeckOptions<'a> {
    /// The model's bulk data.
    pub bulk: BulkData<'a>,
    /// `PARAM,INREL,-2` (inertia relief) instead of the SPC1 supports.
    pub inertia_relief: bool,
    /// `TITLE =` of the case control (one line).
    pub title: &'a str,
    /// Write each nodal moment as the model carries it ([`super::carried_moments`]): on
    /// the grid's rotations where its elements are stiff in rotation, spread as forces
    /// over its elements' nodes where not (MYSTRAN loses a moment about a flat shell's
    /// normal to AUTOSPC). Off: every moment as a MOMENT card.
    pub carry_moments: bool,
}

/// Set ids used by a written deck.
#[derive(Debug, Clone, PartialEq)]
pub struct BdfDeckSets {
    /// SPC set of the supports (0 with inertia relief).
    pub spc: Id,
    /// Per case: (SUBCASE id, LOAD set, FORCE/MOMENT set, GRAV set).
    pub cases: Vec<(Id, Id, Id, Id)>,
}

fn card_head(out: &mut String, name: &str, fields: &[&str]) {
    out.push_str(name);
    for _ in name.len()..8 {
        out.push(' ');
    }
    for f in fields {
        for _ in f.len()..16 {
            out.push(' ');
        }
        out.push_str(f);
    }
}

/// Writes the deck for `cases` on `model` into `out`. Set ids start above the largest
/// one the model uses. With supports, `support` is required; every case's grids must be
/// in the model. Values are written in the model's deck units.
pub fn write_bdf_deck(
    model: &Model,
    cases: &[LoadCase],
    support: Option<&Support>,
    opts: &BdfDeckOptions,
    out: &mut impl Write,
) -> Result<BdfDeckSets, DeckWriteError> {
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
    if !opts.inertia_relief && support.is_none() {
        return Err(invalid(LoadsError::Support(
            "a deck with supports needs a support (or inertia relief)".into(),
        )));
    }
    let f = model.si_factors();
    let max_sid = model
        .loads
        .iter()
        .map(|l| match l {
            LoadCard::Spc { sid, .. }
            | LoadCard::Spc1 { sid, .. }
            | LoadCard::Force { sid, .. }
            | LoadCard::Grav { sid, .. }
            | LoadCard::Load { sid, .. } => *sid,
        })
        .chain(model.nsm_set)
        .max()
        .unwrap_or(0);
    let base = (max_sid / 1000 + 1) * 1000;
    let spc = if opts.inertia_relief { 0 } else { base };
    let sets = BdfDeckSets {
        spc,
        cases: cases
            .iter()
            .enumerate()
            .map(|(j, c)| {
                let l = base + 1 + 3 * j as Id;
                (c.id, l, l + 1, l + 2)
            })
            .collect(),
    };

    let mut s = String::with_capacity(1 << 16);
    s.push_str(&format!(
        "$ seaload {}: {} load case(s), SOL 101; see formats/loads.md\n",
        env!("CARGO_PKG_VERSION"),
        cases.len()
    ));
    s.push_str(&format!("$ units: {}\n", model.units));
    if let Some(sup) = support.filter(|_| !opts.inertia_relief) {
        s.push_str(&format!(
            "$ support (grid:components): {}  condition number {:.3e}\n",
            sup.describe(),
            sup.condition_number
        ));
    }
    s.push_str("SOL 101\nCEND\n");
    let title: String = opts
        .title
        .chars()
        .filter(|c| !c.is_control())
        .take(64)
        .collect();
    s.push_str(&format!("TITLE = {title}\nECHO = NONE\n"));
    if let Some(n) = model.nsm_set {
        s.push_str(&format!("NSM = {n}\n"));
    }
    if !opts.inertia_relief {
        s.push_str(&format!("SPC = {spc}\n"));
    }
    s.push_str("DISPLACEMENT = NONE\nSPCFORCES = ALL\n");
    for (c, &(id, l, _, _)) in cases.iter().zip(&sets.cases) {
        let label: String = c
            .name
            .chars()
            .filter(|c| !c.is_control())
            .take(64)
            .collect();
        s.push_str(&format!("SUBCASE {id}\n  LABEL = {label}\n  LOAD = {l}\n"));
    }
    s.push_str("BEGIN BULK\n");
    if opts.inertia_relief {
        s.push_str("PARAM   INREL   -2\n");
    }
    out.write_all(s.as_bytes())?;
    s.clear();
    if let Some(sup) = support.filter(|_| !opts.inertia_relief) {
        for n in sup.nodes() {
            let dofs: String = sup
                .constraints
                .iter()
                .filter(|c| c.node == n)
                .map(|c| char::from(b'0' + c.dof))
                .collect();
            writeln!(out, "SPC1    {spc:<8}{dofs:<8}{n:<8}")?;
        }
    }
    let mut a = String::new();
    let mut b = String::new();
    let mut cc = String::new();
    for (c, &(id, l, fs, gs)) in cases.iter().zip(&sets.cases) {
        s.push_str(&format!("$ case {id}: {}\n", c.name.replace('\n', " ")));
        if let Some(t) = c.time_s {
            s.push_str(&format!("$ time {t} s\n"));
        }
        let g = c.gravity_model_m_s2 / f.acceleration;
        let has_grav = g.norm() > 0.0;
        let has_nodal = c.nodal.iter().any(|n| {
            n.force_model_n != nalgebra::Vector3::zeros()
                || n.moment_model_nm != nalgebra::Vector3::zeros()
        });
        // LOAD* L 1.0 1.0 F / * 1.0 G
        let (ls, fss, gss) = (l.to_string(), fs.to_string(), gs.to_string());
        match (has_nodal, has_grav) {
            (true, true) => {
                card_head(&mut s, "LOAD*", &[&ls, "1.0", "1.0", &fss]);
                s.push('\n');
                card_head(&mut s, "*", &["1.0", &gss]);
            }
            (true, false) => card_head(&mut s, "LOAD*", &[&ls, "1.0", "1.0", &fss]),
            (false, _) => card_head(&mut s, "LOAD*", &[&ls, "1.0", "1.0", &gss]),
        }
        s.push('\n');
        if has_grav || !has_nodal {
            let mag = g.norm();
            let n = if mag > 0.0 {
                g / mag
            } else {
                nalgebra::Vector3::new(0.0, 0.0, -1.0)
            };
            a.clear();
            real16(mag, &mut a);
            b.clear();
            real16(n.x, &mut b);
            card_head(&mut s, "GRAV*", &[&gss, "0", &a, &b]);
            s.push('\n');
            a.clear();
            real16(n.y, &mut a);
            b.clear();
            real16(n.z, &mut b);
            card_head(&mut s, "*", &[&a, &b]);
            s.push('\n');
        }
        for nl in &c.nodal {
            let (cid, force, moment) = in_node_frame(model, nl).map_err(invalid)?;
            let node = nl.node.to_string();
            let cid = cid.to_string();
            for (name, v, unit) in [("FORCE*", force, f.force), ("MOMENT*", moment, f.moment())] {
                if v == nalgebra::Vector3::zeros() {
                    continue;
                }
                let v = v / unit;
                card_head(&mut s, name, &[&fss, &node, &cid, "1.0"]);
                s.push('\n');
                a.clear();
                real16(v.x, &mut a);
                b.clear();
                real16(v.y, &mut b);
                cc.clear();
                real16(v.z, &mut cc);
                card_head(&mut s, "*", &[&a, &b, &cc]);
                s.push('\n');
            }
            if s.len() > 1 << 20 {
                out.write_all(s.as_bytes())?;
                s.clear();
            }
        }
    }
    out.write_all(s.as_bytes())?;
    // the model last: an included file that ends in ENDDATA ends the deck where it
    // would end anyway
    match opts.bulk {
        BulkData::Include(path) => {
            writeln!(out, "INCLUDE '{path}'")?;
        }
        BulkData::Copy => {
            let mut m = model.clone();
            m.loads.clear();
            m.nsm_set = None;
            let mut buf = Vec::new();
            crate::bdf::write_bdf(&m, &mut buf, crate::bdf::FieldWidth::Large)?;
            let text = String::from_utf8_lossy(&buf);
            for line in text.lines() {
                if line.trim_end().eq_ignore_ascii_case("ENDDATA") {
                    continue;
                }
                out.write_all(line.as_bytes())?;
                out.write_all(b"\n")?;
            }
        }
    }
    writeln!(out, "ENDDATA")?;
    Ok(sets)
}

/// True when the file at `path` has executive or case control (`CEND` or `BEGIN BULK`
/// before any bulk card), so that it cannot be included in the bulk data section.
pub fn has_control_section(bytes: &[u8]) -> bool {
    String::from_utf8_lossy(bytes).lines().any(|l| {
        let u = l
            .split('$')
            .next()
            .unwrap_or("")
            .trim()
            .to_ascii_uppercase();
        u.starts_with("CEND") || (u.starts_with("BEGIN") && u.contains("BULK"))
    })
}
