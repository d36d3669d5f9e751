//! The equilibrium check: load cases read back from any deck (Nastran case control and
//! FORCE/MOMENT/GRAV/LOAD cards; INP `*STEP` with `*CLOAD` and `*DLOAD ... GRAV`), their
//! resultants and the reactions of a determinate support.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use nalgebra::{Point3, Vector3};

use super::{LoadCase, LoadsError, NodalLoad, Support, merge, node_axes};
use crate::bdf::ReadOptions;
use crate::model::mass::MassModel;
use crate::model::{DeckFormat, Id, LoadCard, Model};
use crate::source::{FileId, SourceFile};

/// The resultant of a load case on the nodal-mass model (definitions in the module docs
/// of [`crate::loads`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Totals {
    /// Applied force, nodal forces plus gravity on every mass (N, model frame).
    pub force_model_n: Vector3<f64>,
    /// Applied moment about the centre of gravity (N·m, model frame).
    pub moment_cg_model_nm: Vector3<f64>,
    /// Σ|F_i| + Σ m_k |g| (N).
    pub load_magnitude_n: f64,
    /// The centre of gravity the moment is taken about (m, model frame).
    pub cg_model: Point3<f64>,
}

/// The resultant of `case` with gravity acting on `mass`.
pub fn totals(model: &Model, mass: &MassModel, case: &LoadCase) -> Result<Totals, LoadsError> {
    let cg = mass.properties().cg_model;
    let g = case.gravity_model_m_s2;
    let mut force = Vector3::zeros();
    let mut moment = Vector3::zeros();
    let mut magnitude = 0.0;
    for it in mass.items() {
        let w = it.mass * g;
        force += w;
        moment += (it.position_model - cg).cross(&w);
        magnitude += w.norm();
    }
    for l in &case.nodal {
        let p = model.position(l.node).ok_or(LoadsError::MissingNode {
            case: case.id,
            node: l.node,
        })?;
        force += l.force_model_n;
        moment += (p - cg).cross(&l.force_model_n) + l.moment_model_nm;
        magnitude += l.force_model_n.norm();
    }
    Ok(Totals {
        force_model_n: force,
        moment_cg_model_nm: moment,
        load_magnitude_n: magnitude,
        cg_model: cg,
    })
}

/// The largest side of the bounding box of the model's nodes (m), the length that makes
/// moment imbalances dimensionless.
pub fn model_length_m(model: &Model) -> f64 {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for n in &model.nodes {
        lo = lo.inf(&n.position_model.coords);
        hi = hi.sup(&n.position_model.coords);
    }
    let d = hi - lo;
    if model.nodes.is_empty() {
        1.0
    } else {
        d.max().max(f64::MIN_POSITIVE)
    }
}

/// One support reaction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reaction {
    /// Grid.
    pub node: Id,
    /// Component 1–3 of the grid's displacement frame.
    pub dof: u8,
    /// Force (N) the support applies to the structure along that component.
    pub value_n: f64,
}

/// The check of one case.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedCase {
    /// Case id.
    pub id: Id,
    /// Its label.
    pub name: String,
    /// Resultant.
    pub totals: Totals,
    /// |F| / S.
    pub force_imbalance_ratio: f64,
    /// |M_G| / (S L).
    pub moment_imbalance_ratio: f64,
    /// The larger of the two.
    pub imbalance_ratio: f64,
    /// The six reactions.
    pub reactions: Vec<Reaction>,
    /// max |R_k| / S.
    pub max_reaction_ratio: f64,
}

/// Checks one case: resultant with gravity on `mass`, imbalance ratios with the length
/// `length_m` (usually [`model_length_m`]), reactions of `support`.
pub fn check_case(
    model: &Model,
    mass: &MassModel,
    case: &LoadCase,
    support: &Support,
    length_m: f64,
) -> Result<CheckedCase, LoadsError> {
    let t = totals(model, mass, case)?;
    let s = t.load_magnitude_n.max(f64::MIN_POSITIVE);
    let fr = t.force_model_n.norm() / s;
    let mr = t.moment_cg_model_nm.norm() / (s * length_m);
    let r = support.reactions(t.force_model_n, t.moment_cg_model_nm, t.cg_model);
    let reactions: Vec<Reaction> = support
        .constraints
        .iter()
        .zip(r)
        .map(|(c, v)| Reaction {
            node: c.node,
            dof: c.dof,
            value_n: v,
        })
        .collect();
    let max = reactions.iter().fold(0.0f64, |a, r| a.max(r.value_n.abs()));
    Ok(CheckedCase {
        id: case.id,
        name: case.name.clone(),
        totals: t,
        force_imbalance_ratio: fr,
        moment_imbalance_ratio: mr,
        imbalance_ratio: fr.max(mr),
        reactions,
        max_reaction_ratio: max / s,
    })
}

/// The load cases of a deck and the support it declares.
#[derive(Debug, Clone, Default)]
pub struct DeckCases {
    /// Cases in deck order.
    pub cases: Vec<LoadCase>,
    /// The deck's own support constraints (grid, component), if it declares a set of six
    /// translations on grids of the model: the SPC set of the first case (Nastran), the
    /// `** seaload support:` line or the `*BOUNDARY` on the model's grids (INP).
    pub support: Option<Vec<(Id, u8)>>,
    /// What was read and how (sets taken, things ignored).
    pub notes: Vec<String>,
}

/// Reads the load cases of `path` (Nastran by default, INP for `.inp`) against `model`
/// (positions, frames, units: the deck must use the model's unit system).
pub fn read_load_cases(
    path: &Path,
    model: &Model,
    opts: &ReadOptions,
) -> Result<DeckCases, LoadsError> {
    match crate::deck::format_of(path) {
        Some(DeckFormat::Inp) => read_inp_cases(path, model),
        _ => read_bdf_cases(path, model, opts),
    }
}

// ---------------------------------------------------------------------------------------
// Nastran

#[derive(Debug, Default, Clone)]
struct CaseControl {
    load: Option<(Id, String)>,
    spc: Option<Id>,
    label: Option<String>,
}

/// Case control of the main file: (global, subcases), or `None` when the file has no
/// `CEND` (bare bulk data).
#[allow(clippy::type_complexity)]
fn case_control(
    path: &Path,
    bytes: &[u8],
) -> Result<Option<(CaseControl, Vec<(Id, CaseControl)>)>, LoadsError> {
    let text = String::from_utf8_lossy(bytes);
    let mut in_case = false;
    let mut seen_cend = false;
    let mut global = CaseControl::default();
    let mut subs: Vec<(Id, CaseControl)> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('$').next().unwrap_or("");
        let upper = line.trim().to_ascii_uppercase();
        if upper.starts_with("BEGIN") && upper.contains("BULK") {
            break;
        }
        if !in_case {
            if upper.starts_with("CEND") {
                in_case = true;
                seen_cend = true;
            }
            continue;
        }
        let lead = line.len() - line.trim_start().len();
        let at = |col: usize| format!("{}:{}:{}", path.display(), i + 1, col + 1);
        let id_of = |value: &str, value_col: usize, what: &str| -> Result<Id, LoadsError> {
            value.trim().parse::<Id>().map_err(|_| {
                LoadsError::Deck(format!(
                    "{}: case control {what}: expected a set id, found {:?}",
                    at(value_col),
                    value.trim()
                ))
            })
        };
        if let Some(rest) = upper.strip_prefix("SUBCASE") {
            let id = id_of(rest, lead + 7, "SUBCASE")?;
            subs.push((id, CaseControl::default()));
            continue;
        }
        let Some(eq) = line.find('=') else { continue };
        let key: String = line[..eq]
            .trim()
            .to_ascii_uppercase()
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric())
            .collect();
        let value = &line[eq + 1..];
        let value_col = eq + 1 + (value.len() - value.trim_start().len());
        let target = match subs.last_mut() {
            Some((_, s)) => s,
            None => &mut global,
        };
        match key.as_str() {
            "LOAD" => target.load = Some((id_of(value, value_col, "LOAD")?, at(lead))),
            "SPC" => target.spc = Some(id_of(value, value_col, "SPC")?),
            "LABEL" => target.label = Some(value.trim().to_string()),
            "SUBTITLE" if target.label.is_none() => target.label = Some(value.trim().to_string()),
            _ => {}
        }
    }
    Ok(seen_cend.then_some((global, subs)))
}

fn read_bdf_cases(path: &Path, model: &Model, opts: &ReadOptions) -> Result<DeckCases, LoadsError> {
    let bytes = std::fs::read(path)
        .map_err(|e| LoadsError::Deck(format!("{}: cannot read: {e}", path.display())))?;
    let control = case_control(path, &bytes)?;
    let deck = crate::bdf::read_bdf(
        path,
        &ReadOptions {
            partial: true,
            ..opts.clone()
        },
    )
    .map_err(|e| LoadsError::Deck(format!("{e}")))?;
    let mut out = DeckCases::default();

    let mut direct: BTreeMap<Id, Vec<&LoadCard>> = BTreeMap::new();
    let mut combos: BTreeMap<Id, &LoadCard> = BTreeMap::new();
    for c in &deck.loads {
        match c {
            LoadCard::Force { sid, .. } | LoadCard::Grav { sid, .. } => {
                direct.entry(*sid).or_default().push(c)
            }
            LoadCard::Load { sid, .. } => {
                combos.insert(*sid, c);
            }
            _ => {}
        }
    }
    let coord = |cid: Id| model.coord(cid).or_else(|| deck.coord(cid));
    // one set's loads, scaled
    let add_set = |sid: Id,
                   scale: f64,
                   nodal: &mut HashMap<Id, NodalLoad>,
                   g: &mut Vector3<f64>|
     -> Result<bool, LoadsError> {
        let Some(cards) = direct.get(&sid) else {
            return Ok(false);
        };
        for c in cards {
            match c {
                LoadCard::Force {
                    moment,
                    g: grid,
                    cid,
                    f,
                    n,
                    span,
                    ..
                } => {
                    let p = model.position(*grid).ok_or_else(|| {
                        LoadsError::Deck(format!(
                            "{}: {} set {sid} field 2 (G): grid {grid} is not in the model",
                            deck.sources.location(*span),
                            if *moment { "MOMENT" } else { "FORCE" }
                        ))
                    })?;
                    let mut v = Vector3::from(*n) * (*f * scale);
                    if *cid != 0 {
                        let cs = coord(*cid).ok_or_else(|| {
                            LoadsError::Deck(format!(
                                "{}: load set {sid} uses coordinate system {cid}, which is not defined",
                                path.display()
                            ))
                        })?;
                        v = cs.axes_at(p) * v;
                    }
                    let e = nodal.entry(*grid).or_insert(NodalLoad {
                        node: *grid,
                        force_model_n: Vector3::zeros(),
                        moment_model_nm: Vector3::zeros(),
                    });
                    if *moment {
                        e.moment_model_nm += v;
                    } else {
                        e.force_model_n += v;
                    }
                }
                LoadCard::Grav { cid, a, n, .. } => {
                    let mut v = Vector3::from(*n) * (*a * scale);
                    if *cid != 0 {
                        let cs = coord(*cid).ok_or_else(|| {
                            LoadsError::Deck(format!(
                                "{}: GRAV set {sid} uses coordinate system {cid}, which is not defined",
                                path.display()
                            ))
                        })?;
                        v = cs.frame.axes_model * v;
                    }
                    *g += v;
                }
                _ => {}
            }
        }
        Ok(true)
    };
    let build = |id: Id, name: String, sid: Id, at: &str| -> Result<LoadCase, LoadsError> {
        let mut nodal = HashMap::new();
        let mut g = Vector3::zeros();
        if let Some(LoadCard::Load { s, terms, .. }) = combos.get(&sid) {
            for (si, li) in terms {
                if !add_set(*li, s * si, &mut nodal, &mut g)? {
                    return Err(LoadsError::Deck(format!(
                        "{at}: LOAD {sid} names load set {li}, which has no FORCE, MOMENT or GRAV card"
                    )));
                }
            }
        } else if !add_set(sid, 1.0, &mut nodal, &mut g)? {
            return Err(LoadsError::Deck(format!(
                "{at}: LOAD = {sid} names no LOAD, FORCE, MOMENT or GRAV set"
            )));
        }
        Ok(LoadCase {
            id,
            name,
            time_s: None,
            gravity_model_m_s2: g,
            nodal: merge(nodal.into_values().collect()),
        })
    };
    let mut spc_set = None;
    match control {
        Some((global, subs)) if !subs.is_empty() => {
            for (id, s) in subs {
                let Some((sid, at)) = s.load.clone().or(global.load.clone()) else {
                    out.notes.push(format!("SUBCASE {id} has no LOAD: skipped"));
                    continue;
                };
                if spc_set.is_none() {
                    spc_set = s.spc.or(global.spc);
                }
                let name = s.label.clone().unwrap_or_else(|| format!("subcase {id}"));
                out.cases.push(build(id, name, sid, &at)?);
            }
        }
        Some((global, _)) if global.load.is_some() => {
            let (sid, at) = global.load.clone().expect("checked");
            spc_set = global.spc;
            let name = global
                .label
                .clone()
                .unwrap_or_else(|| format!("LOAD = {sid}"));
            out.cases.push(build(1, name, sid, &at)?);
        }
        _ => {
            // no case control: every set that no LOAD card names
            let named: std::collections::BTreeSet<Id> = combos
                .values()
                .flat_map(|c| match c {
                    LoadCard::Load { terms, .. } => terms.iter().map(|t| t.1).collect(),
                    _ => Vec::new(),
                })
                .collect();
            let mut sids: Vec<Id> = combos.keys().copied().collect();
            sids.extend(
                direct
                    .keys()
                    .filter(|s| !named.contains(s) && !combos.contains_key(s)),
            );
            sids.sort_unstable();
            out.notes
                .push("no case control: one case per load set that no LOAD card names".to_string());
            let at = path.display().to_string();
            for sid in sids {
                out.cases
                    .push(build(sid, format!("load set {sid}"), sid, &at)?);
            }
        }
    }
    if let Some(sid) = spc_set {
        let mut list = Vec::new();
        let mut rotations = 0usize;
        for c in &deck.loads {
            let (grids, comps): (Vec<Id>, &str) = match c {
                LoadCard::Spc1 {
                    sid: s,
                    components,
                    grids,
                } if *s == sid => {
                    let mut ids = Vec::new();
                    for r in grids {
                        if r.is_single() {
                            ids.push(r.first);
                        } else {
                            ids.extend(
                                model
                                    .nodes
                                    .iter()
                                    .map(|n| n.id)
                                    .filter(|&id| r.contains(id)),
                            );
                        }
                    }
                    (ids, components)
                }
                LoadCard::Spc { sid: s, entries } if *s == sid => {
                    for (g, comp, _) in entries {
                        for d in comp.bytes().map(|b| b - b'0') {
                            if (1..=3).contains(&d) {
                                list.push((*g, d));
                            } else {
                                rotations += 1;
                            }
                        }
                    }
                    continue;
                }
                _ => continue,
            };
            for g in grids {
                for d in comps.bytes().map(|b| b - b'0') {
                    if (1..=3).contains(&d) {
                        list.push((g, d));
                    } else {
                        rotations += 1;
                    }
                }
            }
        }
        list.sort_unstable();
        list.dedup();
        if list.len() == 6 && rotations == 0 {
            out.notes.push(format!("support: the deck's SPC set {sid}"));
            out.support = Some(list);
        } else {
            out.notes.push(format!(
                "the deck's SPC set {sid} has {} translational and {rotations} rotational constraints: not a 3-2-1 set",
                list.len()
            ));
        }
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// INP

fn read_inp_cases(path: &Path, model: &Model) -> Result<DeckCases, LoadsError> {
    use crate::inp::lexer::{Line, lines};
    let bytes = std::fs::read(path)
        .map_err(|e| LoadsError::Deck(format!("{}: cannot read: {e}", path.display())))?;
    let file = SourceFile::new(path.to_path_buf(), bytes.clone());
    let at = |span: crate::source::Span| {
        let (l, c) = file.line_col(span.start);
        format!("{}:{l}:{c}", path.display())
    };
    let f = model.si_factors();
    let mut out = DeckCases::default();

    // comments seaload writes: case names and the support
    let text = String::from_utf8_lossy(&bytes);
    let mut names: Vec<String> = Vec::new();
    for (i, l) in text.lines().enumerate() {
        let t = l.trim();
        if let Some(rest) = t.strip_prefix("** seaload case ") {
            names.push(rest.split_once(": ").map_or(rest, |x| x.1).to_string());
        } else if let Some(rest) = t.strip_prefix("** seaload support:") {
            let mut list = Vec::new();
            for tok in rest.split_whitespace() {
                let bad = || {
                    LoadsError::Deck(format!(
                        "{}:{}: seaload support comment: expected node:components, found {tok:?}",
                        path.display(),
                        i + 1
                    ))
                };
                let (n, d) = tok.split_once(':').ok_or_else(bad)?;
                let n: Id = n.parse().map_err(|_| bad())?;
                for b in d.bytes() {
                    list.push((n, b.wrapping_sub(b'0')));
                }
            }
            out.support = Some(list);
        }
    }
    if out.support.is_some() {
        out.notes
            .push("support: the deck's `** seaload support:` line".into());
    }

    let mut sets: HashMap<String, Vec<Id>> = model
        .sets
        .iter()
        .filter(|s| s.nodes)
        .map(|s| (s.name.to_ascii_uppercase(), s.ids.clone()))
        .collect();
    let all = lines(&bytes, FileId(0));
    let mut i = 0;
    let mut step = 0u32;
    let mut boundary: Vec<(Id, u8)> = Vec::new();
    let mut in_step = false;
    let mut loads: BTreeMap<(Id, u8), f64> = BTreeMap::new();
    let mut grav: HashMap<String, Vector3<f64>> = HashMap::new();
    let mut gravity_sets: Vec<String> = Vec::new();
    let field_int = |fl: &crate::inp::lexer::Field, what: &str| -> Result<i64, LoadsError> {
        fl.text.trim().parse::<i64>().map_err(|_| {
            LoadsError::Deck(format!(
                "{}: {what}: expected an integer, found {:?}",
                at(fl.span),
                fl.text
            ))
        })
    };
    let field_real = |fl: &crate::inp::lexer::Field, what: &str| -> Result<f64, LoadsError> {
        fl.text
            .trim()
            .replace(['d', 'D'], "e")
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                LoadsError::Deck(format!(
                    "{}: {what}: expected a real, found {:?}",
                    at(fl.span),
                    fl.text
                ))
            })
    };
    while i < all.len() {
        let Line::Keyword(kw) = &all[i] else {
            i += 1;
            continue;
        };
        i += 1;
        let mut data = Vec::new();
        while i < all.len() {
            match &all[i] {
                Line::Data(d) => data.push(d.clone()),
                Line::Keyword(_) => break,
            }
            i += 1;
        }
        let nodes_of = |sets: &HashMap<String, Vec<Id>>,
                        fl: &crate::inp::lexer::Field|
         -> Result<Vec<Id>, LoadsError> {
            if let Ok(n) = fl.text.trim().parse::<Id>() {
                return Ok(vec![n]);
            }
            sets.get(&fl.text.trim().to_ascii_uppercase())
                .cloned()
                .ok_or_else(|| {
                    LoadsError::Deck(format!(
                        "{}: node set {:?} is not defined",
                        at(fl.span),
                        fl.text
                    ))
                })
        };
        match kw.name.as_str() {
            "NSET" => {
                let Some(name) = kw.value("NSET") else {
                    continue;
                };
                let generate = kw.has("GENERATE");
                let mut ids = Vec::new();
                for d in &data {
                    let fs: Vec<&crate::inp::lexer::Field> =
                        d.fields.iter().filter(|x| !x.text.is_empty()).collect();
                    if generate {
                        if fs.len() < 2 {
                            continue;
                        }
                        let a = field_int(fs[0], "*NSET GENERATE first")?;
                        let b = field_int(fs[1], "*NSET GENERATE last")?;
                        let s = fs.get(2).map(|x| field_int(x, "increment")).transpose()?;
                        let s = s.unwrap_or(1).max(1);
                        let mut k = a;
                        while k <= b {
                            ids.push(k as Id);
                            k += s;
                        }
                    } else {
                        for x in fs {
                            ids.extend(nodes_of(&sets, x)?);
                        }
                    }
                }
                sets.entry(name.text.to_ascii_uppercase())
                    .or_default()
                    .extend(ids);
            }
            // nodes the deck itself defines into a set (seaload's ground nodes)
            "NODE" => {
                if let Some(name) = kw.value("NSET") {
                    let mut ids = Vec::new();
                    for d in &data {
                        if let Some(x) = d.fields.iter().find(|x| !x.text.trim().is_empty()) {
                            ids.push(field_int(x, "*NODE field 1 (node id)")? as Id);
                        }
                    }
                    sets.entry(name.text.to_ascii_uppercase())
                        .or_default()
                        .extend(ids);
                }
            }
            "STEP" => {
                in_step = true;
                step += 1;
            }
            "CLOAD" if in_step => {
                let new = kw
                    .value("OP")
                    .is_some_and(|v| v.text.eq_ignore_ascii_case("NEW"));
                if new {
                    loads.clear();
                }
                // a first *CLOAD of a step (OP=MOD) replaces the values at the dofs it names
                let mut this: BTreeMap<(Id, u8), f64> = BTreeMap::new();
                for d in &data {
                    if d.fields.len() < 3 {
                        return Err(LoadsError::Deck(format!(
                            "{}: *CLOAD: expected node, dof, magnitude",
                            at(d.span)
                        )));
                    }
                    let nodes = nodes_of(&sets, &d.fields[0])?;
                    let dof = field_int(&d.fields[1], "*CLOAD field 2 (dof)")?;
                    if !(1..=6).contains(&dof) {
                        return Err(LoadsError::Deck(format!(
                            "{}: *CLOAD field 2 (dof): expected 1 to 6, found {dof}",
                            at(d.fields[1].span)
                        )));
                    }
                    let v = field_real(&d.fields[2], "*CLOAD field 3 (magnitude)")?;
                    if let Some(n) = nodes.iter().find(|&&n| model.node(n).is_none()) {
                        return Err(LoadsError::Deck(format!(
                            "{}: step {step}: *CLOAD field 1 (node): node {n} is not in the model",
                            at(d.fields[0].span)
                        )));
                    }
                    for n in nodes {
                        *this.entry((n, dof as u8)).or_insert(0.0) += v;
                    }
                }
                for (k, v) in this {
                    loads.insert(k, v);
                }
            }
            "DLOAD" if in_step => {
                if kw
                    .value("OP")
                    .is_some_and(|v| v.text.eq_ignore_ascii_case("NEW"))
                {
                    grav.clear();
                }
                for d in &data {
                    let ty = d
                        .fields
                        .get(1)
                        .map(|x| x.text.trim().to_ascii_uppercase())
                        .unwrap_or_default();
                    if ty != "GRAV" {
                        return Err(LoadsError::Deck(format!(
                            "{}: *DLOAD field 2: the check reads GRAV only, found {ty:?}",
                            at(d.span)
                        )));
                    }
                    if d.fields.len() < 6 {
                        return Err(LoadsError::Deck(format!(
                            "{}: *DLOAD GRAV: expected set, GRAV, magnitude, n1, n2, n3",
                            at(d.span)
                        )));
                    }
                    let a = field_real(&d.fields[2], "*DLOAD field 3 (magnitude)")?;
                    let n = Vector3::new(
                        field_real(&d.fields[3], "*DLOAD field 4 (n1)")?,
                        field_real(&d.fields[4], "*DLOAD field 5 (n2)")?,
                        field_real(&d.fields[5], "*DLOAD field 6 (n3)")?,
                    );
                    let set = d.fields[0].text.trim().to_ascii_uppercase();
                    if !gravity_sets.contains(&set) {
                        gravity_sets.push(set.clone());
                    }
                    grav.insert(set, n * a * f.acceleration);
                }
            }
            "BOUNDARY" => {
                for d in &data {
                    if d.fields.len() < 2 {
                        continue;
                    }
                    let nodes = nodes_of(&sets, &d.fields[0])?;
                    let first = field_int(&d.fields[1], "*BOUNDARY field 2 (first dof)")?;
                    let last = match d.fields.get(2).filter(|x| !x.text.trim().is_empty()) {
                        Some(x) => field_int(x, "*BOUNDARY field 3 (last dof)")?,
                        None => first,
                    };
                    for n in nodes.into_iter().filter(|&n| model.node(n).is_some()) {
                        for dof in first..=last {
                            boundary.push((n, dof as u8));
                        }
                    }
                }
            }
            "END STEP" if in_step => {
                in_step = false;
                let mut nodal: HashMap<Id, NodalLoad> = HashMap::new();
                for (&(n, dof), &v) in &loads {
                    if model.node(n).is_none() {
                        return Err(LoadsError::Deck(format!(
                            "{}: step {step}: *CLOAD on node {n}, which is not in the model",
                            at(kw.span)
                        )));
                    }
                    let e = nodal.entry(n).or_insert(NodalLoad {
                        node: n,
                        force_model_n: Vector3::zeros(),
                        moment_model_nm: Vector3::zeros(),
                    });
                    if dof <= 3 {
                        e.force_model_n[dof as usize - 1] += v * f.force;
                    } else {
                        e.moment_model_nm[dof as usize - 4] += v * f.moment();
                    }
                }
                let mut list: Vec<NodalLoad> = nodal.into_values().collect();
                for l in &mut list {
                    let axes = node_axes(model, l.node)?;
                    l.force_model_n = axes * l.force_model_n;
                    l.moment_model_nm = axes * l.moment_model_nm;
                }
                let name = names
                    .get(step as usize - 1)
                    .cloned()
                    .unwrap_or_else(|| format!("step {step}"));
                out.cases.push(LoadCase {
                    id: step,
                    name,
                    time_s: None,
                    gravity_model_m_s2: grav.values().sum(),
                    nodal: merge(list),
                });
            }
            _ => {}
        }
    }
    if in_step {
        return Err(LoadsError::Deck(format!(
            "{}: *STEP {step} has no *END STEP",
            path.display()
        )));
    }
    if !gravity_sets.is_empty() {
        out.notes.push(format!(
            "GRAV on element set(s) {} taken as acting on the whole mass model",
            gravity_sets.join(", ")
        ));
    }
    if out.support.is_none() {
        boundary.sort_unstable();
        boundary.dedup();
        if boundary.len() == 6 && boundary.iter().all(|b| (1..=3).contains(&b.1)) {
            out.notes.push("support: the deck's *BOUNDARY".into());
            out.support = Some(boundary);
        } else if !boundary.is_empty() {
            out.notes.push(format!(
                "the deck's *BOUNDARY on model nodes ({} constraints) is not a 3-2-1 set",
                boundary.len()
            ));
        }
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// The report of `seaload check`

/// A support reaction of a checked case.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ReactionReport {
    /// The grid.
    pub node: Id,
    /// Its component (1–3, basic frame).
    pub dof: u8,
    /// The reaction (N).
    pub value: f64,
}

/// One checked load case.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CaseReport {
    /// Load case id.
    pub id: Id,
    /// Its name.
    pub name: String,
    /// Resultant of the applied loads and gravity (N, model frame).
    pub applied_force: [f64; 3],
    /// Their moment about the CG (N·m, model frame).
    pub applied_moment: [f64; 3],
    /// The scale the ratios are relative to (N).
    pub load_magnitude: f64,
    /// |resultant force| / magnitude.
    pub force_imbalance_ratio: f64,
    /// |resultant moment| / (magnitude × length).
    pub moment_imbalance_ratio: f64,
    /// The larger of the two.
    pub imbalance_ratio: f64,
    /// The reactions of the support.
    pub reactions: Vec<ReactionReport>,
    /// Largest |reaction| / magnitude.
    pub max_reaction_ratio: f64,
    /// Both ratios within the tolerance.
    pub pass: bool,
}

/// The support a check used.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SupportReport {
    /// `deck`, `automatic` or `--support`.
    pub source: String,
    /// (grid, component 1–3).
    pub constraints: Vec<(Id, u8)>,
    /// Condition number of the reaction system.
    pub condition_number: f64,
}

/// The check of every load case of a deck: the JSON of `seaload check` (DESIGN.md §4).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CheckReport {
    /// The model as named.
    pub model: String,
    /// The load deck as named.
    pub loads: String,
    /// Largest ratio that passes.
    pub tolerance: f64,
    /// About what the moments are taken.
    pub moment_reference: &'static str,
    /// The model's length (m), the lever of the moment ratio.
    pub length: f64,
    /// The support.
    pub support: SupportReport,
    /// Per case.
    pub load_cases: Vec<CaseReport>,
    /// What was read and how.
    pub notes: Vec<String>,
    /// Every case passes.
    pub pass: bool,
}

impl CheckReport {
    /// Checks `cases` on `model` with `support` (from `source`), each ratio against
    /// `tolerance`; `names` are (model, loads) as shown.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: &Model,
        mass: &MassModel,
        cases: &[LoadCase],
        support: &Support,
        source: &str,
        tolerance: f64,
        names: (&str, &str),
        notes: Vec<String>,
    ) -> Result<CheckReport, LoadsError> {
        let length = model_length_m(model);
        let mut out = Vec::new();
        for case in cases {
            let c = check_case(model, mass, case, support, length)?;
            let pass = c.imbalance_ratio <= tolerance && c.max_reaction_ratio <= tolerance;
            out.push(CaseReport {
                id: c.id,
                name: c.name.clone(),
                applied_force: c.totals.force_model_n.into(),
                applied_moment: c.totals.moment_cg_model_nm.into(),
                load_magnitude: c.totals.load_magnitude_n,
                force_imbalance_ratio: c.force_imbalance_ratio,
                moment_imbalance_ratio: c.moment_imbalance_ratio,
                imbalance_ratio: c.imbalance_ratio,
                reactions: c
                    .reactions
                    .iter()
                    .map(|r| ReactionReport {
                        node: r.node,
                        dof: r.dof,
                        value: r.value_n,
                    })
                    .collect(),
                max_reaction_ratio: c.max_reaction_ratio,
                pass,
            });
        }
        let pass = out.iter().all(|c| c.pass);
        Ok(CheckReport {
            model: names.0.to_string(),
            loads: names.1.to_string(),
            tolerance,
            moment_reference: "centre of gravity of the mass model",
            length,
            support: SupportReport {
                source: source.to_string(),
                constraints: support
                    .constraints
                    .iter()
                    .map(|c| (c.node, c.dof))
                    .collect(),
                condition_number: support.condition_number,
            },
            load_cases: out,
            notes,
            pass,
        })
    }

    /// The worst ratio of any case (imbalance or reaction).
    pub fn worst_ratio(&self) -> f64 {
        self.load_cases
            .iter()
            .map(|c| c.imbalance_ratio.max(c.max_reaction_ratio))
            .fold(0.0f64, f64::max)
    }
}

// ---------------------------------------------------------------------------------------
// A model deck and a load deck, from their files

/// How [`check_deck_files`] reads the two decks and what passes.
#[derive(Debug, Clone)]
pub struct CheckFilesOptions {
    /// How the model deck is read (unit system, INCLUDE symbols); the load deck is read
    /// in the same units.
    pub read: ReadOptions,
    /// Largest imbalance ratio and largest reaction ratio that pass.
    pub tolerance: f64,
    /// Go on when cards that carry mass are not read (the mass is then short of theirs).
    pub allow_unread_mass: bool,
    /// The support's three grids A, B, C instead of the deck's own set or the automatic
    /// choice (formats/loads.md).
    pub support: Option<[Id; 3]>,
}

impl Default for CheckFilesOptions {
    fn default() -> Self {
        CheckFilesOptions {
            read: ReadOptions::default(),
            tolerance: 1e-6,
            allow_unread_mass: false,
            support: None,
        }
    }
}

/// What [`check_deck_files`] read and found.
#[derive(Debug, Clone)]
pub struct CheckedFiles {
    /// The model (SI).
    pub model: Model,
    /// Its nodal masses.
    pub mass: MassModel,
    /// The load cases of the load deck, in deck order.
    pub cases: Vec<LoadCase>,
    /// The support the reactions are taken on.
    pub support: Support,
    /// The check (`seaload check --json`).
    pub report: CheckReport,
}

/// Why [`check_deck_files`] could not check the decks.
#[derive(Debug, thiserror::Error)]
pub enum CheckFilesError {
    /// The tolerance is negative or not a number.
    #[error("tolerance: expected a non-negative number, found {0}")]
    Tolerance(f64),
    /// The model deck could not be read (file, line and column in the diagnostics).
    #[error(transparent)]
    Read(#[from] crate::source::ReadError),
    /// Cards that carry mass were not read, and `allow_unread_mass` is false.
    #[error("{}{source}", if source.located() { String::new() } else { format!("{file}: ") })]
    UnreadMass {
        /// The model deck as named.
        file: String,
        /// Which cards.
        source: crate::model::mass::MassError,
    },
    /// The mass model could not be built.
    #[error("{file}: {source}")]
    Mass {
        /// The model deck as named.
        file: String,
        /// Why.
        source: crate::model::mass::MassError,
    },
    /// The load deck could not be read as load cases (the message names its file, line
    /// and column).
    #[error(transparent)]
    LoadCases(LoadsError),
    /// A load case of the load deck could not be checked.
    #[error("{file}: {source}")]
    Loads {
        /// The load deck as named.
        file: String,
        /// Why.
        source: LoadsError,
    },
    /// The given support cannot be used.
    #[error("support: {0}")]
    Support(LoadsError),
    /// No determinate support could be chosen on the model.
    #[error("{0}")]
    NoSupport(LoadsError),
    /// The load deck has no load case.
    #[error("{0}: no load case found")]
    NoCases(String),
}

/// Reads the model deck `model_path` and the load deck `loads_path` (which may include
/// the model) and checks the equilibrium of every load case with gravity on the model's
/// mass, on the support given, else the deck's own determinate set, else one chosen on
/// the model: what `seaload check` does.
pub fn check_deck_files(
    model_path: &Path,
    loads_path: &Path,
    options: &CheckFilesOptions,
) -> Result<CheckedFiles, CheckFilesError> {
    if !(options.tolerance.is_finite() && options.tolerance >= 0.0) {
        return Err(CheckFilesError::Tolerance(options.tolerance));
    }
    let model_name = model_path.display().to_string();
    let loads_name = loads_path.display().to_string();
    let model = crate::deck::read_deck(model_path, &options.read)?;
    // gravity acts on the model's mass: mass the reader skipped would unbalance the cases
    crate::model::mass::check_unread_mass(&model, options.allow_unread_mass).map_err(|e| {
        CheckFilesError::UnreadMass {
            file: model_name.clone(),
            source: e,
        }
    })?;
    let mass = crate::model::mass::mass_model(&model).map_err(|e| CheckFilesError::Mass {
        file: model_name.clone(),
        source: e,
    })?;
    let read_options = ReadOptions {
        units: model.units,
        ..options.read.clone()
    };
    let read =
        read_load_cases(loads_path, &model, &read_options).map_err(CheckFilesError::LoadCases)?;
    let mut notes = read.notes.clone();
    let (support, source) = if let Some(nodes) = options.support {
        (
            super::support_on(&model, nodes).map_err(CheckFilesError::Support)?,
            "--support",
        )
    } else {
        let from_deck = match &read.support {
            Some(list) => match super::support_from_constraints(&model, list) {
                Ok(s) => Some(s),
                Err(e) => {
                    notes.push(format!("the deck's support is not used: {e}"));
                    None
                }
            },
            None => None,
        };
        match from_deck {
            Some(s) => (s, "deck"),
            None => (
                super::choose_support(&model).map_err(CheckFilesError::NoSupport)?,
                "automatic",
            ),
        }
    };
    if read.cases.is_empty() {
        return Err(CheckFilesError::NoCases(loads_name));
    }
    let report = CheckReport::new(
        &model,
        &mass,
        &read.cases,
        &support,
        source,
        options.tolerance,
        (&model_name, &loads_name),
        notes,
    )
    .map_err(|e| CheckFilesError::Loads {
        file: loads_name.clone(),
        source: e,
    })?;
    Ok(CheckedFiles {
        model,
        mass,
        cases: read.cases,
        support,
        report,
    })
}
