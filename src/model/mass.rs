//! Mass of the model: the nodal-mass model and its rigid-body properties.
//!
//! Distributed mass (shells, bars, beams, rods, solids, non-structural mass) is lumped to
//! the element's nodes by the row sum of the consistent mass matrix,
//! `m_i = ∫ μ N_i dΩ` (μ the mass per area, length or volume). Because the shape
//! functions interpolate the geometry (`x = Σ N_i x_i`), the lumped masses keep the total
//! mass and the first moment of every element exactly, so the centre of gravity of the
//! nodal masses is the exact one.
//!
//! Where the row sum would give a negative nodal mass (8-node quadrilaterals and 10-node
//! tetrahedra give negative corner masses), the element is lumped instead by the diagonal
//! scaling of Hinton, Rock and Zienkiewicz (positive, total exact) followed by the
//! smallest correction that restores the exact first moment while keeping every mass
//! non-negative.
//!
//! Concentrated masses (CONM2 with its offset and inertia, CONM1) and the ends of offset
//! bars are kept as *attached* masses: a mass at a point with an inertia about that point,
//! carried rigidly by a node.
//!
//! The inertia reported is that of this nodal-mass model (point masses at the nodes plus
//! the attached masses with their own inertia), which is the inertia that the rigid-body
//! equations of the simulation use; it is not the continuum inertia of the shells (their
//! thickness and in-element distribution are not represented).

use std::collections::{BTreeMap, HashMap};

use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Point3, Vector3};

use super::shape::Geometry;
use super::{
    Element, ElementData, ElementKind, Id, IdRange, Model, Orientation, PointMassKind, PropertyMass,
};

/// A mass carried by a node.
#[derive(Debug, Clone, PartialEq)]
pub struct MassItem {
    /// The node that carries it.
    pub node: Id,
    /// Mass (kg).
    pub mass: f64,
    /// Where its centre of gravity is (m, basic frame). Equal to the node's position for
    /// lumped structural mass.
    pub position_model: Point3<f64>,
    /// Inertia about its own centre of gravity (kg·m², basic frame); zero for lumped mass.
    pub inertia_model: Matrix3<f64>,
}

/// Rigid-body mass properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Total mass (kg).
    pub total: f64,
    /// Centre of gravity (m, basic frame).
    pub cg_model: Point3<f64>,
    /// Inertia tensor about the centre of gravity (kg·m², basic frame), positive
    /// diagonal, products of inertia with the minus sign (`I_xy = −Σ m x y`).
    pub inertia_cg_model: Matrix3<f64>,
}

/// The nodal-mass model.
#[derive(Debug, Clone, Default)]
pub struct MassModel {
    /// Lumped structural mass per node (at the node, no own inertia), sorted by node id.
    pub nodal: Vec<MassItem>,
    /// Concentrated masses and offset beam ends, with their own inertia.
    pub attached: Vec<MassItem>,
    /// Mass per card type (`CQUAD4`, `CBAR`, `CONM2`, ...) in kg, non-structural mass
    /// included in the element it is on.
    pub breakdown: BTreeMap<&'static str, f64>,
    /// Remarks: masses approximated or ignored, with the cards that caused them.
    pub warnings: Vec<String>,
}

/// A reference the mass computation needs and that the model lacks.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MassError {
    /// An element names a node that does not exist.
    #[error("element {element} names grid {node}, which does not exist")]
    MissingNode {
        /// Element id.
        element: Id,
        /// Node id.
        node: Id,
    },
    /// An element names a property that does not exist.
    #[error("element {element} names property {property}, which does not exist")]
    MissingProperty {
        /// Element id.
        element: Id,
        /// Property id.
        property: Id,
    },
    /// Cards that carry mass were not read, so the mass would be short of them
    /// ([`unread_mass`]); the caller was not told to go on without it.
    #[error("{}", unread_message(.0))]
    Unread(Vec<UnreadMass>),
}

fn unread_message(cards: &[UnreadMass]) -> String {
    // the first kind's place starts the message; the others' follow their names
    let list: Vec<String> = cards
        .iter()
        .enumerate()
        .map(|(i, u)| match &u.at {
            Some(at) if i > 0 => {
                format!("{} × {} ({}; the first at {at})", u.count, u.card, u.why)
            }
            _ => format!("{} × {} ({})", u.count, u.card, u.why),
        })
        .collect();
    let text = format!(
        "cards that carry mass are not read, so the mass would be short of theirs: {}",
        list.join("; ")
    );
    match cards.first().and_then(|u| u.at.as_ref()) {
        Some(at) => format!("{at}: {text}"),
        None => text,
    }
}

/// [`unread_mass`] as an error unless `allow` (the user said to go on without it). Its
/// message starts with the file, line and column of the first such card when the reader
/// kept them ([`MassError::located`]).
pub fn check_unread_mass(model: &Model, allow: bool) -> Result<(), MassError> {
    let unread = unread_mass(model);
    if allow || unread.is_empty() {
        Ok(())
    } else {
        Err(MassError::Unread(unread))
    }
}

impl MassError {
    /// True when the message itself starts with the file, line and column it is about
    /// (unread mass cards whose place the reader kept), so that a caller need not name
    /// the deck before it.
    pub fn located(&self) -> bool {
        matches!(self, MassError::Unread(u) if u.first().is_some_and(|u| u.at.is_some()))
    }
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

impl MassModel {
    /// Every item, nodal then attached.
    pub fn items(&self) -> impl Iterator<Item = &MassItem> {
        self.nodal.iter().chain(self.attached.iter())
    }

    /// Total mass, centre of gravity and inertia about it.
    pub fn properties(&self) -> MassProperties {
        let mut total = 0.0;
        let mut first = Vector3::zeros();
        for it in self.items() {
            total += it.mass;
            first += it.mass * it.position_model.coords;
        }
        let cg = if total != 0.0 {
            Point3::from(first / total)
        } else {
            Point3::origin()
        };
        let mut inertia = Matrix3::zeros();
        for it in self.items() {
            let r = it.position_model - cg;
            inertia += it.mass * (r.norm_squared() * Matrix3::identity() - r * r.transpose())
                + it.inertia_model;
        }
        MassProperties {
            total,
            cg_model: cg,
            inertia_cg_model: inertia,
        }
    }

    /// The 6×6 rigid-body mass matrix about `about` (m, basic frame), for motions
    /// (surge, sway, heave, roll, pitch, yaw) of a frame at `about`, in kg, kg·m, kg·m².
    pub fn rigid_body_matrix(&self, about: Point3<f64>) -> Matrix6<f64> {
        let mut m6 = Matrix6::zeros();
        for it in self.items() {
            let r = it.position_model - about;
            let s = skew(&r);
            let m = it.mass;
            let mut tt = m6.fixed_view_mut::<3, 3>(0, 0);
            tt += m * Matrix3::identity();
            let mut tr = m6.fixed_view_mut::<3, 3>(0, 3);
            tr -= m * s;
            let mut rt = m6.fixed_view_mut::<3, 3>(3, 0);
            rt += m * s;
            let mut rr = m6.fixed_view_mut::<3, 3>(3, 3);
            rr += it.inertia_model - m * s * s;
        }
        m6
    }
}

/// What an element's mass is made of, per unit of its measure (area, length or volume).
struct ElementMass {
    /// Node positions (virtual mid-side nodes filled in).
    corners: Vec<Point3<f64>>,
    /// Node ids (0 for virtual mid-side nodes).
    ids: Vec<Id>,
}

/// Lumps an element's mass to its nodes: row sum where it is non-negative, otherwise
/// HRZ scaling with a first-moment correction. `samples` holds (weight × μ × |J|, N).
/// The flag is false when no non-negative lumping keeping the first moment was found and
/// the row sum (with its negative masses) is returned.
fn lump(positions: &[Point3<f64>], samples: &[(f64, Vec<f64>)]) -> (Vec<f64>, bool) {
    let n = positions.len();
    let mut row = vec![0.0; n];
    for (w, sh) in samples {
        for i in 0..n {
            row[i] += w * sh[i];
        }
    }
    let total: f64 = row.iter().sum();
    let scale = row.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if row.iter().all(|&v| v >= -1e-14 * scale) {
        return (row, true);
    }
    // Target first moment (exact) relative to the nodes' centroid.
    let c = positions.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / n as f64;
    let target: Vector3<f64> = positions
        .iter()
        .zip(&row)
        .fold(Vector3::zeros(), |a, (p, m)| a + *m * (p.coords - c));
    let mut diag = vec![0.0; n];
    for (w, sh) in samples {
        for i in 0..n {
            diag[i] += w * sh[i] * sh[i];
        }
    }
    let dsum: f64 = diag.iter().sum();
    let mut m: Vec<f64> = diag.iter().map(|d| total * d / dsum).collect();
    // Active set: nodes held at zero.
    let mut fixed = vec![false; n];
    for _ in 0..n {
        let free: Vec<usize> = (0..n).filter(|&i| !fixed[i]).collect();
        // constraints: Σ Δ = total − Σ m, Σ Δ (x − c) = target − Σ m (x − c)
        let mut a = DMatrix::zeros(4, free.len());
        for (k, &i) in free.iter().enumerate() {
            let r = positions[i].coords - c;
            a[(0, k)] = 1.0;
            a[(1, k)] = r.x;
            a[(2, k)] = r.y;
            a[(3, k)] = r.z;
        }
        let sum: f64 = m.iter().sum();
        let moment = positions
            .iter()
            .zip(&m)
            .fold(Vector3::zeros(), |acc, (p, mi)| acc + *mi * (p.coords - c));
        let b = DVector::from_vec(vec![
            total - sum,
            target.x - moment.x,
            target.y - moment.y,
            target.z - moment.z,
        ]);
        let aat = &a * a.transpose();
        let eps = 1e-12 * aat.norm().max(f64::MIN_POSITIVE);
        let Ok(pinv) = aat.pseudo_inverse(eps) else {
            return (row, false);
        };
        let delta = a.transpose() * (pinv * b);
        let mut trial = m.clone();
        for (k, &i) in free.iter().enumerate() {
            trial[i] += delta[k];
        }
        if trial.iter().all(|&v| v >= -1e-14 * scale) {
            return (trial.into_iter().map(|v| v.max(0.0)).collect(), true);
        }
        // hold the most negative node at zero and retry from there
        let (worst, _) = trial.iter().enumerate().filter(|(i, _)| !fixed[*i]).fold(
            (0, f64::INFINITY),
            |acc, (i, &v)| if v < acc.1 { (i, v) } else { acc },
        );
        fixed[worst] = true;
        m[worst] = 0.0;
        let rest: f64 = m.iter().sum();
        if rest > 0.0 {
            let f = total / rest;
            m.iter_mut().for_each(|v| *v *= f);
        }
    }
    (row, false)
}

/// Non-structural mass per element from the selected NSM set: (per measure kg/m² or kg/m).
pub fn nsm_per_element(
    model: &Model,
    measure: &HashMap<Id, f64>,
    warnings: &mut Vec<String>,
) -> HashMap<Id, f64> {
    let mut extra: HashMap<Id, f64> = HashMap::new();
    let Some(sid) = model.nsm_set else {
        let sets: std::collections::BTreeSet<Id> = model.nsm.iter().map(|n| n.sid).collect();
        if !sets.is_empty() {
            warnings.push(format!(
                "non-structural mass sets {:?} are not selected by case control (NSM = n) and are ignored, as Nastran does",
                sets
            ));
        }
        return extra;
    };
    for card in model.nsm.iter().filter(|n| n.sid == sid) {
        let target = &*card.target;
        // the elements one (id or ALL) names
        let select = |ids: Option<IdRange>| -> Vec<Id> {
            model
                .elements
                .iter()
                .filter(|e| {
                    let by_element = target == "ELEMENT" || target == e.card.name();
                    if by_element {
                        ids.is_none_or(|r| r.contains(e.id))
                    } else {
                        model.property(e.pid).is_some_and(|p| {
                            p.card == target && ids.is_none_or(|r| r.contains(p.id))
                        })
                    }
                })
                .map(|e| e.id)
                .collect()
        };
        let mut spread = |total: f64, ids: Vec<Id>| {
            let sum: f64 = ids.iter().filter_map(|i| measure.get(i)).sum();
            if sum > 0.0 {
                for i in ids {
                    *extra.entry(i).or_insert(0.0) += total / sum;
                }
            }
        };
        if card.card == "NSML1" {
            // one total over the union of all ids
            let total: f64 = card.entries.first().map_or(0.0, |e| e.1);
            spread(
                total,
                card.entries
                    .iter()
                    .flat_map(|(id, _)| select(*id))
                    .collect(),
            );
        } else if card.card == "NSML" {
            for (id, total) in &card.entries {
                spread(*total, select(*id));
            }
        } else {
            // an ELEMENT value was scaled as a mass per area; on line elements it is a mass
            // per length, one deck length more
            let line_factor = if target == "ELEMENT" {
                model.si_factors().length
            } else {
                1.0
            };
            for (id, value) in &card.entries {
                for i in select(*id) {
                    let is_line = model.element(i).is_some_and(|e| e.kind.is_line());
                    let v = if is_line { value * line_factor } else { *value };
                    *extra.entry(i).or_insert(0.0) += v;
                }
            }
        }
    }
    extra
}

/// The corner pairs whose edges the mid-side nodes of a quadratic element sit on, in
/// Nastran's order.
fn midside_edges(kind: ElementKind) -> &'static [(usize, usize)] {
    match kind {
        ElementKind::Tria6 => &[(0, 1), (1, 2), (2, 0)],
        ElementKind::Quad8 => &[(0, 1), (1, 2), (2, 3), (3, 0)],
        ElementKind::Tetra10 => &[(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3)],
        _ => &[],
    }
}

fn node_positions(model: &Model, e: &Element, count: usize) -> Result<ElementMass, MassError> {
    let mut corners = Vec::with_capacity(count);
    let mut ids = Vec::with_capacity(count);
    for &nid in e.nodes.iter().take(count) {
        if nid == 0 {
            corners.push(Point3::origin());
            ids.push(0);
            continue;
        }
        let p = model.position(nid).ok_or(MassError::MissingNode {
            element: e.id,
            node: nid,
        })?;
        corners.push(p);
        ids.push(nid);
    }
    while corners.len() < count {
        corners.push(Point3::origin());
        ids.push(0);
    }
    // virtual mid-side nodes at edge midpoints
    let edges = midside_edges(e.kind);
    let first_mid = e.kind.corners();
    for (k, &(a, b)) in edges.iter().enumerate() {
        if ids[first_mid + k] == 0 {
            corners[first_mid + k] = Point3::from((corners[a].coords + corners[b].coords) * 0.5);
        }
    }
    Ok(ElementMass { corners, ids })
}

/// Builds the nodal-mass model of `model` (resolved, SI).
pub fn mass_model(model: &Model) -> Result<MassModel, MassError> {
    let mut out = MassModel::default();
    let mut lumped: HashMap<Id, f64> = HashMap::new();
    let mut warnings = Vec::new();

    // First pass: the measure of every element (area or length) for NSML.
    let mut measure: HashMap<Id, f64> = HashMap::new();
    if model.nsm_set.is_some() {
        for e in &model.elements {
            if let Some(m) = element_measure(model, e)? {
                measure.insert(e.id, m);
            }
        }
    }
    let nsm_extra = nsm_per_element(model, &measure, &mut warnings);

    let rho = |mid: Id| model.material(mid).map_or(0.0, |m| m.rho);
    let mut n = [0.0; 10];
    let mut d = [[0.0; 10]; 3];
    for e in &model.elements {
        let extra = nsm_extra.get(&e.id).copied().unwrap_or(0.0);
        if e.kind.is_line() {
            line_mass(model, e, extra, &mut lumped, &mut out, &mut warnings)?;
            continue;
        }
        let Some(geom) = Geometry::of(e.kind) else {
            continue;
        };
        let nn = geom.nodes();
        let em = node_positions(
            model,
            e,
            if e.kind == ElementKind::Pyram5 || e.kind == ElementKind::Pyram13 {
                5
            } else {
                nn
            },
        )?;
        let (mut pos, mut ids) = (em.corners, em.ids);
        if matches!(e.kind, ElementKind::Pyram5 | ElementKind::Pyram13) {
            // a hexahedron whose top face collapses to the apex
            let apex = pos[4];
            pos.truncate(4);
            ids.truncate(4);
            for _ in 0..4 {
                pos.push(apex);
                ids.push(u32::MAX);
            }
        }
        if model.property(e.pid).is_none() && model.foreign.contains_key(&e.pid) {
            continue;
        }
        let prop = model.property(e.pid).ok_or(MassError::MissingProperty {
            element: e.id,
            property: e.pid,
        })?;
        // mass per unit measure at a point: shells need the thickness field
        let (layers, nsm, elem_t) = match &prop.mass {
            PropertyMass::Area {
                layers,
                nsm,
                element_thickness,
            } => (layers.clone(), *nsm, *element_thickness),
            PropertyMass::Solid { mid } => (vec![(*mid, 1.0)], 0.0, false),
            _ => continue,
        };
        let corner_t: Option<[f64; 4]> = match (&e.data, elem_t) {
            (ElementData::Shell(s), true) => s.thickness.as_ref().map(|t| {
                let base = layers.first().map_or(0.0, |l| l.1);
                let mut out = [base; 4];
                for (k, v) in t.iter().enumerate() {
                    if let Some(v) = v {
                        out[k] = if s.tflag == 1 { v * base } else { *v };
                    }
                }
                out
            }),
            _ => None,
        };
        let mut samples = Vec::new();
        for q in geom.rule() {
            geom.eval(q.xi, &mut n, &mut d);
            let jac = if geom.is_surface() {
                let mut a = Vector3::zeros();
                let mut b = Vector3::zeros();
                for i in 0..nn {
                    a += d[0][i] * pos[i].coords;
                    b += d[1][i] * pos[i].coords;
                }
                a.cross(&b).norm()
            } else {
                let mut j = Matrix3::zeros();
                for i in 0..nn {
                    for k in 0..3 {
                        j.set_column(k, &(j.column(k) + d[k][i] * pos[i].coords));
                    }
                }
                j.determinant().abs()
            };
            let mu = if geom.is_surface() {
                let t_here = corner_t.map(|ct| {
                    // linear (triangle) or bilinear (quad) interpolation of corner thicknesses
                    let mut nl = [0.0; 10];
                    let mut dl = [[0.0; 10]; 3];
                    if matches!(geom, Geometry::Tri3 | Geometry::Tri6) {
                        Geometry::Tri3.eval(q.xi, &mut nl, &mut dl);
                        (0..3).map(|i| nl[i] * ct[i]).sum::<f64>()
                    } else {
                        Geometry::Quad4.eval(q.xi, &mut nl, &mut dl);
                        (0..4).map(|i| nl[i] * ct[i]).sum::<f64>()
                    }
                });
                let structural: f64 = layers
                    .iter()
                    .enumerate()
                    .map(|(k, &(mid, t))| rho(mid) * if k == 0 { t_here.unwrap_or(t) } else { t })
                    .sum();
                structural + nsm + extra
            } else {
                layers.iter().map(|&(mid, _)| rho(mid)).sum::<f64>()
            };
            samples.push((q.w * jac * mu, n[..nn].to_vec()));
        }
        let (masses, positive) = lump(&pos, &samples);
        if !positive {
            warnings.push(format!(
                "{} {}: no non-negative lumping keeps its first moment; the row sum, with negative nodal masses, is used",
                e.card.name(),
                e.id
            ));
        }
        let total: f64 = masses.iter().sum();
        *out.breakdown.entry(e.card.name()).or_insert(0.0) += total;
        // virtual nodes: split to the edge ends; collapsed apex: to the apex
        let edges = midside_edges(e.kind);
        let first_mid = e.kind.corners();
        for (i, m) in masses.iter().enumerate() {
            let id = ids[i];
            if id == u32::MAX {
                *lumped.entry(e.nodes[4]).or_insert(0.0) += m;
            } else if id == 0 {
                let (a, b) = edges[i - first_mid];
                *lumped.entry(ids[a]).or_insert(0.0) += 0.5 * m;
                *lumped.entry(ids[b]).or_insert(0.0) += 0.5 * m;
            } else {
                *lumped.entry(id).or_insert(0.0) += m;
            }
        }
    }

    point_masses(model, &mut out, &mut warnings);

    let mut nodal: Vec<MassItem> = lumped
        .into_iter()
        .filter_map(|(node, mass)| {
            model.position(node).map(|p| MassItem {
                node,
                mass,
                position_model: p,
                inertia_model: Matrix3::zeros(),
            })
        })
        .collect();
    nodal.sort_by_key(|m| m.node);
    out.nodal = nodal;
    out.warnings = warnings;
    Ok(out)
}

/// Area (m²) of a shell element or length (m) of a line element; `None` for solids.
pub fn element_measure(model: &Model, e: &Element) -> Result<Option<f64>, MassError> {
    if e.kind.is_line() {
        let (a, b) = line_ends(model, e)?;
        return Ok(Some(
            line_arc(model, e, a, b).map_or((b - a).norm(), |arc| arc.0),
        ));
    }
    if !e.kind.is_shell() {
        return Ok(None);
    }
    let Some(geom) = Geometry::of(e.kind) else {
        return Ok(None);
    };
    let nn = geom.nodes();
    let em = node_positions(model, e, nn)?;
    let mut n = [0.0; 10];
    let mut d = [[0.0; 10]; 3];
    let mut area = 0.0;
    for q in geom.rule() {
        geom.eval(q.xi, &mut n, &mut d);
        let mut a = Vector3::zeros();
        let mut b = Vector3::zeros();
        for i in 0..nn {
            a += d[0][i] * em.corners[i].coords;
            b += d[1][i] * em.corners[i].coords;
        }
        area += q.w * a.cross(&b).norm();
    }
    Ok(Some(area))
}

/// Orientation vector of a bar/beam in the basic frame (for element-frame offsets).
fn orientation_model(
    model: &Model,
    e: &Element,
    a: Point3<f64>,
    v: &Orientation,
) -> Option<Vector3<f64>> {
    match v {
        Orientation::Vector(x) => {
            let cd = model.node(e.nodes[0]).map_or(0, |n| n.cd);
            let axes = model
                .coord(cd)
                .map_or(Matrix3::identity(), |c| c.axes_at(a));
            Some(axes * Vector3::new(x[0], x[1], x[2]))
        }
        Orientation::Grid(g) => model.position(*g).map(|p| p - a),
        Orientation::None => None,
    }
}

/// End points of a line element with its offsets (m, basic).
fn line_ends(model: &Model, e: &Element) -> Result<(Point3<f64>, Point3<f64>), MassError> {
    let pa = model.position(e.nodes[0]).ok_or(MassError::MissingNode {
        element: e.id,
        node: e.nodes[0],
    })?;
    let pb = model.position(e.nodes[1]).ok_or(MassError::MissingNode {
        element: e.id,
        node: e.nodes[1],
    })?;
    let ElementData::Line(d) = &e.data else {
        return Ok((pa, pb));
    };
    if d.offsets == [[0.0; 3]; 2] {
        return Ok((pa, pb));
    }
    let offt = d.offt.as_deref().unwrap_or("GGG").to_ascii_uppercase();
    let offt = if offt.len() == 3 {
        offt
    } else {
        "GGG".to_string()
    };
    let mut ends = [pa, pb];
    for (k, end) in ends.iter_mut().enumerate() {
        let w = Vector3::new(d.offsets[k][0], d.offsets[k][1], d.offsets[k][2]);
        let code = offt.as_bytes()[k + 1];
        let wv = if code == b'E' {
            let x = (pb - pa).normalize();
            match orientation_model(model, e, pa, &d.orientation) {
                Some(v) if x.cross(&v).norm() > 0.0 => {
                    let z = x.cross(&v).normalize();
                    let y = z.cross(&x);
                    Matrix3::from_columns(&[x, y, z]) * w
                }
                _ => w,
            }
        } else {
            let node = model.node(e.nodes[k]);
            let cd = node.map_or(0, |n| n.cd);
            model
                .coord(cd)
                .map_or(Matrix3::identity(), |c| c.axes_at(*end))
                * w
        };
        *end += wv;
    }
    Ok((ends[0], ends[1]))
}

/// The circular arc of a CBEND between its ends, in the basic frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BendArcGeometry {
    /// Centre of curvature (m).
    pub centre: Point3<f64>,
    /// Radius (m).
    pub radius: f64,
    /// Half the angle the arc subtends (rad), in (0, π).
    pub half_angle: f64,
    /// Unit vector along the chord, from end A to end B.
    pub along: Vector3<f64>,
    /// Unit vector from the centre to the arc's midpoint (perpendicular to the chord,
    /// in the arc's plane).
    pub bulge: Vector3<f64>,
}

impl BendArcGeometry {
    /// The point of the arc at angle `theta` (rad) from its midpoint, positive towards
    /// end B; `scale` times the radius from the centre (1 on the arc).
    pub fn point(&self, theta: f64, scale: f64) -> Point3<f64> {
        self.centre + self.radius * scale * (theta.cos() * self.bulge + theta.sin() * self.along)
    }

    /// Length of the arc (m): 2·r·α.
    pub fn length(&self) -> f64 {
        2.0 * self.radius * self.half_angle
    }

    /// Centroid of the arc's line (m): r·sin α/α from the centre, on the bisector.
    pub fn centroid(&self) -> Point3<f64> {
        let a = self.half_angle;
        self.centre + self.bulge * (self.radius * a.sin() / a)
    }

    /// Unit normal of the arc's plane, `along × bulge`.
    pub fn normal(&self) -> Vector3<f64> {
        self.along.cross(&self.bulge)
    }
}

/// The arc of a CBEND between its ends `a` and `b` (m, basic), as its GEOM option defines
/// it (MSC/NX QRG): 1, the centre of curvature on the line from A along v; 2, the tangent
/// at A parallel to v, the arc on v's side of the chord; 3, the radius RB of the PBEND;
/// 4, the angle THETAB of the PBEND (3 and 4: the centre on the side of the chord away
/// from v). v is X1–X3 (basic) or the vector GA → G0. `Ok(None)` for a straight element
/// (not a CBEND, or an arc too flat to tell from its chord); `Err` says why the geometry
/// defines no arc.
pub fn bend_arc(
    model: &Model,
    e: &Element,
    a: Point3<f64>,
    b: Point3<f64>,
) -> Result<Option<BendArcGeometry>, String> {
    let d = b - a;
    let chord = d.norm();
    let ElementData::Line(ld) = &e.data else {
        return Ok(None);
    };
    let Some(geom) = ld.bend_geom else {
        return Ok(None);
    };
    if chord == 0.0 {
        return Err("GA and GB are at the same place".into());
    }
    let u = d / chord;
    let v = match ld.orientation {
        Orientation::Vector(x) => Vector3::new(x[0], x[1], x[2]),
        Orientation::Grid(g) => match model.position(g) {
            Some(p) => p - a,
            None => return Err(format!("G0 {g} does not exist")),
        },
        Orientation::None => return Err("no vector v".into()),
    };
    let v_perp = v - u * v.dot(&u);
    if v_perp.norm().is_nan() || v_perp.norm() <= 1e-12 * v.norm() {
        return Err("v is parallel to GA–GB, so it defines no plane for the arc".into());
    }
    // in the arc's plane, perpendicular to the chord, towards v's side
    let w = v_perp.normalize();
    let arc = model.bend_arcs.get(&e.pid).copied();
    // half the arc's angle, and the side of the chord the arc bulges to (+1: v's side)
    let (half, side) = match geom {
        1 => {
            // centre c = a + s v with |c − a| = |c − b|: s = |d|² / (2 v·d)
            let vd = v.dot(&d);
            if vd == 0.0 {
                return Err(
                    "GEOM 1: the line from GA along v is parallel to the chord's bisector, so it has no centre of curvature"
                        .into(),
                );
            }
            let centre = a + v * (chord * chord / (2.0 * vd));
            let radius = (centre - a).norm();
            let mid = a + d * 0.5;
            let side = if (mid - centre).dot(&w) >= 0.0 {
                1.0
            } else {
                -1.0
            };
            ((0.5 * chord / radius).min(1.0).asin(), side)
        }
        2 => (v.normalize().dot(&u).clamp(-1.0, 1.0).acos(), 1.0),
        3 => {
            let Some(r) = arc.and_then(|x| x.radius) else {
                return Err(format!(
                    "GEOM 3 needs the bend radius RB on PBEND {}",
                    e.pid
                ));
            };
            if r < 0.5 * chord {
                return Err(format!(
                    "GEOM 3: RB = {r} m is less than half the chord ({} m)",
                    0.5 * chord
                ));
            }
            ((0.5 * chord / r).min(1.0).asin(), 1.0)
        }
        _ => {
            let Some(t) = arc.and_then(|x| x.angle_deg) else {
                return Err(format!(
                    "GEOM 4 needs the arc angle THETAB on PBEND {}",
                    e.pid
                ));
            };
            (0.5 * t.to_radians(), 1.0)
        }
    };
    if half <= 1e-12 {
        return Ok(None);
    }
    if half.sin() < 1e-9 {
        return Err("the arc closes on itself (360 degrees)".into());
    }
    let radius = 0.5 * chord / half.sin();
    let bulge = w * side;
    Ok(Some(BendArcGeometry {
        centre: a + d * 0.5 - bulge * (radius * half.cos()),
        radius,
        half_angle: half,
        along: u,
        bulge,
    }))
}

/// Length (m) of a line element between its ends `a` and `b` (m, basic), and where the
/// centroid of its line lies relative to the chord's midpoint (m, basic): the chord and
/// no shift for straight elements; for a CBEND its arc ([`bend_arc`]). A circular arc
/// of radius r and half-angle α has length 2rα and its centroid r·sin α/α from the
/// centre, on the bisector. `Err` says why the geometry defines no arc.
pub fn line_arc(
    model: &Model,
    e: &Element,
    a: Point3<f64>,
    b: Point3<f64>,
) -> Result<(f64, Vector3<f64>), String> {
    Ok(match bend_arc(model, e, a, b)? {
        None => ((b - a).norm(), Vector3::zeros()),
        Some(arc) => (arc.length(), arc.centroid() - (a + (b - a) * 0.5)),
    })
}

fn line_mass(
    model: &Model,
    e: &Element,
    extra_nsm: f64,
    lumped: &mut HashMap<Id, f64>,
    out: &mut MassModel,
    warnings: &mut Vec<String>,
) -> Result<(), MassError> {
    let (a, b) = line_ends(model, e)?;
    // a CBEND's mass lies along its arc: the arc's length, and its centroid off the chord
    let (length, shift) = match line_arc(model, e, a, b) {
        Ok(arc) => arc,
        Err(why) => {
            warnings.push(format!(
                "{} {}: {why}; its mass is taken along the straight line GA–GB",
                e.card.name(),
                e.id
            ));
            ((b - a).norm(), Vector3::zeros())
        }
    };
    // mass per length μ(s), s ∈ [0, 1], linear between stations
    let stations: Vec<(f64, f64)> = match &e.data {
        ElementData::Conrod(c) => {
            let rho = model.material(c.mid).map_or(0.0, |m| m.rho);
            vec![(0.0, rho * c.area + c.nsm), (1.0, rho * c.area + c.nsm)]
        }
        _ if model.property(e.pid).is_none() && model.foreign.contains_key(&e.pid) => return Ok(()),
        _ => {
            let prop = model.property(e.pid).ok_or(MassError::MissingProperty {
                element: e.id,
                property: e.pid,
            })?;
            match &prop.mass {
                PropertyMass::Line { mid, stations } => {
                    let rho = model.material(*mid).map_or(0.0, |m| m.rho);
                    let mut st: Vec<(f64, f64)> = stations
                        .iter()
                        .map(|s| (s.x_rel, rho * s.area + s.nsm))
                        .collect();
                    if st.len() == 1 {
                        st.push((1.0, st[0].1));
                    }
                    st
                }
                _ => {
                    warnings.push(format!(
                        "{} {}: property {} ({}) holds no line mass; element ignored",
                        e.card.name(),
                        e.id,
                        prop.id,
                        prop.card
                    ));
                    return Ok(());
                }
            }
        }
    };
    // ∫ μ ds and ∫ s μ ds by the trapezoid of each linear piece (exact)
    let (mut m0, mut m1) = (0.0, 0.0);
    let (Some(&(_, first)), Some(&(x_last, last))) = (stations.first(), stations.last()) else {
        return Ok(());
    };
    // constant beyond the first and last stations
    let ends = [(0.0, first), (1.0, last)];
    let pts = std::iter::once(ends[0])
        .chain(stations.iter().copied())
        .chain((x_last < 1.0).then_some(ends[1]));
    let mut prev = ends[0];
    for (s, mu) in pts {
        let (s0, mu0) = prev;
        let h = s - s0;
        if h > 0.0 {
            m0 += 0.5 * h * (mu0 + mu);
            // ∫ s μ over the piece, μ linear: h/6 (s0 (2 mu0 + mu) + s (mu0 + 2 mu))
            m1 += h / 6.0 * (s0 * (2.0 * mu0 + mu) + s * (mu0 + 2.0 * mu));
        }
        prev = (s, mu);
    }
    m0 += extra_nsm;
    m1 += 0.5 * extra_nsm;
    let mass_b = m1 * length;
    let mass_a = (m0 - m1) * length;
    *out.breakdown.entry(e.card.name()).or_insert(0.0) += mass_a + mass_b;
    for (k, (m, end)) in [(mass_a, a), (mass_b, b)].into_iter().enumerate() {
        let node = e.nodes[k];
        let p = model.position(node).ok_or(MassError::MissingNode {
            element: e.id,
            node,
        })?;
        // a bend's end masses move with the arc's centroid, so that their first moment
        // is the arc's (m × centroid); straight elements have no shift
        let end = end + shift;
        if (end - p).norm() == 0.0 {
            *lumped.entry(node).or_insert(0.0) += m;
        } else {
            out.attached.push(MassItem {
                node,
                mass: m,
                position_model: end,
                inertia_model: Matrix3::zeros(),
            });
        }
    }
    Ok(())
}

fn point_masses(model: &Model, out: &mut MassModel, warnings: &mut Vec<String>) {
    let mut cmass_isotropic = 0usize;
    let mut cmass_ignored = 0usize;
    for pm in &model.point_masses {
        let Some(node) = model.node(pm.node) else {
            cmass_ignored += usize::from(matches!(pm.kind, PointMassKind::Cmass2 { .. }));
            continue;
        };
        let p = node.position_model;
        match &pm.kind {
            PointMassKind::Conm2 {
                cid,
                mass,
                offset,
                inertia,
            } => {
                let (pos, inertia_model) = conm2_in_model(model, p, *cid, offset, inertia);
                *out.breakdown.entry("CONM2").or_insert(0.0) += mass;
                out.attached.push(MassItem {
                    node: pm.node,
                    mass: *mass,
                    position_model: pos,
                    inertia_model,
                });
            }
            PointMassKind::Conm1 { cid, m } => {
                let mut full = Matrix6::zeros();
                let mut k = 0;
                for r in 0..6 {
                    for c in 0..=r {
                        full[(r, c)] = m[k];
                        full[(c, r)] = m[k];
                        k += 1;
                    }
                }
                let axes = model
                    .coord(*cid)
                    .map_or(Matrix3::identity(), |s| s.axes_at(p));
                let mut t6 = Matrix6::zeros();
                t6.fixed_view_mut::<3, 3>(0, 0).copy_from(&axes);
                t6.fixed_view_mut::<3, 3>(3, 3).copy_from(&axes);
                let mb = t6 * full * t6.transpose();
                let mtt = mb.fixed_view::<3, 3>(0, 0).into_owned();
                let mass = mtt.trace() / 3.0;
                if (mtt - mass * Matrix3::identity()).norm()
                    > 1e-9 * mass.abs().max(f64::MIN_POSITIVE)
                {
                    warnings.push(format!("CONM1 {}: translational mass is not isotropic; its mean {mass:.6e} kg is used", pm.id));
                }
                if mass <= 0.0 {
                    continue;
                }
                let mrt = mb.fixed_view::<3, 3>(3, 0).into_owned();
                let c = Vector3::new(mrt[(2, 1)], mrt[(0, 2)], mrt[(1, 0)]) / mass;
                let s = skew(&c);
                let j_own = mb.fixed_view::<3, 3>(3, 3).into_owned() + mass * s * s;
                *out.breakdown.entry("CONM1").or_insert(0.0) += mass;
                out.attached.push(MassItem {
                    node: pm.node,
                    mass,
                    position_model: p + c,
                    inertia_model: j_own,
                });
            }
            PointMassKind::Cmass2 { mass, c1, g2, .. } => {
                if *g2 == 0 && (1..=3).contains(c1) {
                    cmass_isotropic += 1;
                    *out.breakdown.entry("CMASS2").or_insert(0.0) += mass;
                    out.attached.push(MassItem {
                        node: pm.node,
                        mass: *mass,
                        position_model: p,
                        inertia_model: Matrix3::zeros(),
                    });
                } else {
                    cmass_ignored += 1;
                }
            }
        }
    }
    if cmass_isotropic > 0 {
        warnings.push(format!(
            "{cmass_isotropic} grounded translational CMASS2 scalar masses are counted as isotropic point masses at their grid"
        ));
    }
    if cmass_ignored > 0 {
        warnings.push(format!(
            "{cmass_ignored} CMASS2 scalar masses couple two points, act on rotations or sit on scalar points: they add no rigid-body mass and are left out"
        ));
    }
}

/// Where a CONM2 on a grid at `grid_model` puts its mass, and its inertia tensor about its
/// own centre in the basic frame (positive diagonal, products with the minus sign).
pub fn conm2_in_model(
    model: &Model,
    grid_model: Point3<f64>,
    cid: i64,
    offset: &[f64; 3],
    inertia: &[f64; 6],
) -> (Point3<f64>, Matrix3<f64>) {
    let off = Vector3::new(offset[0], offset[1], offset[2]);
    let (pos, axes) = match cid {
        -1 => (Point3::from(off), Matrix3::identity()),
        0 => (grid_model + off, Matrix3::identity()),
        c => {
            let axes = model
                .coord(c as Id)
                .map_or(Matrix3::identity(), |s| s.axes_at(grid_model));
            (grid_model + axes * off, axes)
        }
    };
    let [i11, i21, i22, i31, i32, i33] = *inertia;
    let local = Matrix3::new(i11, -i21, -i31, -i21, i22, -i32, -i31, -i32, i33);
    (pos, axes * local * axes.transpose())
}

/// Cards seaload did not read that carry mass, so the mass model misses it: by card.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnreadMass {
    /// Card name (`CMASS1`, `CTUBE`, `*NONSTRUCTURAL MASS, UNITS=MASS PER VOLUME`).
    pub card: String,
    /// How many such cards.
    pub count: usize,
    /// Why they count as mass.
    pub why: String,
    /// Where the first of them is (file, line, column), when the reader kept it.
    pub at: Option<crate::source::Location>,
}

/// Unsupported mass cards: their name, and why they carry rigid-body mass.
const UNREAD_MASS_CARDS: &[(&str, &str)] = &[
    ("CMASS1", "a scalar mass on grid components, with PMASS"),
    ("CONM", "a concentrated mass"),
    ("NSMADD", "a combination of non-structural-mass sets"),
    ("MASSSET", "a mass set"),
];

/// What the model read but could not weigh: unsupported mass cards (CMASS1, ...),
/// unsupported elements whose property (or material) has a density or a
/// non-structural mass, or whose property seaload does not read either (its mass is
/// unknown), and INP `*NONSTRUCTURAL MASS` it does not read. Empty when every mass
/// card was read. In the order of their first card (file, then place in it), with that
/// card's file, line and column where the reader kept it.
pub fn unread_mass(model: &Model) -> Vec<UnreadMass> {
    type Group = (usize, String, Option<crate::source::Span>);
    let mut out: BTreeMap<String, Group> = BTreeMap::new();
    let mut add = |card: &str, n: usize, why: String, at: Option<crate::source::Span>| {
        let e = out.entry(card.to_string()).or_insert((0, why, at));
        e.0 += n;
    };
    for (card, why) in UNREAD_MASS_CARDS {
        if let Some(&n) = model.unsupported.get(*card) {
            let at = model.unsupported_at.get(*card).copied();
            add(card, n, (*why).to_string(), at);
        }
    }
    for (card, &n) in &model.unsupported {
        if card.contains("NONSTRUCTURAL MASS") {
            let at = model.unsupported_at.get(card).copied();
            add(
                card,
                n,
                "non-structural mass seaload does not read".into(),
                at,
            );
        }
    }
    let rho = |mid: Id| model.material(mid).map_or(0.0, |m| m.rho);
    for u in &model.unread_elements {
        if u.by_material {
            if rho(u.reference) != 0.0 {
                add(
                    &u.card,
                    1,
                    format!("its material {} has a density", u.reference),
                    Some(u.span),
                );
            }
            continue;
        }
        match model.property(u.reference) {
            Some(p) => {
                let heavy = match &p.mass {
                    PropertyMass::Area { layers, nsm, .. } => {
                        *nsm != 0.0 || layers.iter().any(|&(m, _)| rho(m) != 0.0)
                    }
                    PropertyMass::Line { mid, stations } => {
                        rho(*mid) != 0.0 || stations.iter().any(|s| s.nsm != 0.0)
                    }
                    PropertyMass::Solid { mid } => rho(*mid) != 0.0,
                    PropertyMass::None => false,
                };
                if heavy {
                    add(
                        &u.card,
                        1,
                        format!(
                            "its property ({} {}) has a density or a non-structural mass",
                            p.card, p.id
                        ),
                        Some(u.span),
                    );
                }
            }
            None => {
                if let Some(card) = model.foreign.get(&u.reference) {
                    add(
                        &u.card,
                        1,
                        format!(
                            "its property ({card} {}) is not read either, so its mass is unknown",
                            u.reference
                        ),
                        Some(u.span),
                    );
                }
            }
        }
    }
    let mut groups: Vec<(String, Group)> = out.into_iter().collect();
    // in file order, those without a place last
    groups.sort_by_key(|(_, (_, _, at))| at.map_or((u32::MAX, u32::MAX), |s| (s.file.0, s.start)));
    groups
        .into_iter()
        .map(|(card, (count, why, at))| UnreadMass {
            card,
            count,
            why,
            at: at.map(|s| model.sources.location(s)),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hrz_lumping_keeps_mass_and_first_moment_and_stays_positive() {
        // a distorted 8-node quad: row sum gives negative corners
        let pos: Vec<Point3<f64>> = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.5, 1.5),
            (0.0, 1.0),
            (1.0, -0.1),
            (2.3, 0.7),
            (1.2, 1.3),
            (0.0, 0.5),
        ]
        .iter()
        .map(|&(x, y)| Point3::new(x, y, 0.0))
        .collect();
        let g = Geometry::Quad8;
        let mut n = [0.0; 10];
        let mut d = [[0.0; 10]; 3];
        let mut samples = Vec::new();
        let mut exact_first = Vector3::zeros();
        let mut exact_mass = 0.0;
        for q in g.rule() {
            g.eval(q.xi, &mut n, &mut d);
            let mut a = Vector3::zeros();
            let mut b = Vector3::zeros();
            let mut x = Vector3::zeros();
            for i in 0..8 {
                a += d[0][i] * pos[i].coords;
                b += d[1][i] * pos[i].coords;
                x += n[i] * pos[i].coords;
            }
            let w = q.w * a.cross(&b).norm() * 7.85;
            exact_mass += w;
            exact_first += w * x;
            samples.push((w, n[..8].to_vec()));
        }
        let (m, positive) = lump(&pos, &samples);
        assert!(positive && m.iter().all(|&v| v >= 0.0), "{m:?}");
        let total: f64 = m.iter().sum();
        let first = pos
            .iter()
            .zip(&m)
            .fold(Vector3::zeros(), |a, (p, mi)| a + *mi * p.coords);
        assert!((total - exact_mass).abs() < 1e-12 * exact_mass);
        assert!((first - exact_first).norm() < 1e-12 * exact_first.norm());
    }
}
