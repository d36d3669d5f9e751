//! The hull: the shell elements of the outer envelope, oriented out of the ship, with the
//! Gauss points every later pressure integration uses.
//!
//! [`extract_hull`] selects shell elements of a [`Model`] (CQUAD4, CTRIA3, CQUAD8, CTRIA6,
//! CSHEAR) either automatically ([`Selection::Auto`]: the outer envelope) or by property
//! ids or a named set, orients every selected element with its normal out of the ship,
//! checks the surface (holes, open edges, non-manifold edges, inconsistent orientation,
//! plates exposed on both sides) and puts Gauss points on every selected element.
//!
//! ## Conventions
//!
//! - **Normals point out of the ship, into the water** (the convention of the whole crate).
//!   An element's own normal (right-hand rule on its node order) may point either way:
//!   [`HullFace::flipped`] is true when the outward normal is the opposite of the
//!   element's own one. The element's connectivity is never changed, so loads computed
//!   on a [`HullFace`] are written back on the element's own nodes ([`HullFace::nodes`],
//!   [`GaussPoint::shape`] in the element's node order).
//! - Positions are in the model (basic) frame, m; areas m². The model is SI after reading.
//! - Gauss weights are `|x_ξ × x_η| w_q` (m²), so their sum is the area of the curved
//!   (warped bilinear or quadratic) element; the normal at a Gauss point is the unit
//!   `±x_ξ × x_η` there, not the element's average normal.
//!
//! ## The automatic selection (`auto`)
//!
//! The outer envelope is found as the boundary of the region of space outside the ship,
//! walked on element *sides*: an oriented face (element, side) says "this side of the
//! element faces the outside". The walk
//!
//! 1. builds the edge → elements adjacency on the corner nodes of every shell element
//!    (so inner plates that share nodes with the shell meet it at non-manifold edges);
//! 2. starts from the element hit first by a vertical ray from below the model (through
//!    the centroid of the lowest element that is not vertical), with its downward-facing
//!    side: that side certainly faces the outside;
//! 3. crosses every edge of the current side to the next side of the same outside region:
//!    the elements around the edge are sorted by the angle through which the current
//!    element must turn about the edge, starting into its outward side, to reach them; the
//!    first one bounds the outside wedge, and its side facing back into that wedge is the
//!    next outward side. Where an inner deck, bulkhead or girder meets the shell, the
//!    neighbouring shell plate comes before the inner plate, so the walk never enters the
//!    ship. At a free edge (one element only) the walk stops: it does not wrap round to
//!    the other side, so an envelope that is open at the top (no deck) stays the outside.
//!
//! Elements reached on exactly one side form the envelope, oriented by that side.
//! Elements reached on both sides are thin plates standing in the outside (an open
//! hangar's walls and roof, a bulwark, a bilge keel): they are left out and reported as
//! [`WarningKind::TwoSided`]; a plate wet on both sides carries no net pressure load.
//! Elements never reached (inner structure) are not selected.
//!
//! The selection is then checked: edges with one selected element (a hole or the open
//! top of the envelope: [`WarningKind::Open`], one warning per boundary loop, with the
//! height of its lowest point so that the user can compare it with the waterlines of
//! interest), edges with more than two ([`WarningKind::NonManifold`]), neighbours whose
//! orientations disagree ([`WarningKind::InconsistentOrientation`]). A closed envelope
//! must enclose a positive volume by the divergence theorem; a negative one (which the
//! walk cannot produce on a sane deck) flips every element and is reported.
//!
//! Limits: the mesh must be conforming where plates meet (shared nodes): elements that
//! are not connected to the envelope by shared edges are never reached (a superstructure
//! merely sitting on the deck with its own nodes, a second hull of a catamaran); they are
//! reported as [`WarningKind::Unreached`] when they lie outside the closed envelope (ray
//! parity), so that they can be selected explicitly. A hole in the shell next to an
//! inner plate lets the walk into the ship (the inner plate then looks like the outer
//! surface): such elements show up as two-sided or as unexpected members of the
//! selection.
//!
//! ## Explicit selections (`pid:`, `set:`)
//!
//! The user's elements are taken as they are. Each is oriented by the outside walk on the
//! whole model where that walk reached it on one side; the others (inner plates the user
//! wants, plates exposed on both sides) get their orientation by the same walk restricted
//! to the selection, from the oriented ones; a piece of the selection that has no
//! oriented element at all is seeded with the element farthest from the model's centroid,
//! its normal pointing away from that centroid. A closed piece with a negative enclosed
//! volume is flipped as a whole.

mod gauss;
mod walk;

use nalgebra::{Point3, Unit, Vector3};

use crate::model::{ElementKind, Id, Model};

pub use gauss::{quad_rule, triangle_rule};

/// One integration point on a hull element.
#[derive(Debug, Clone, PartialEq)]
pub struct GaussPoint {
    /// Position (m, model frame).
    pub position_model: Point3<f64>,
    /// Unit normal out of the ship at this point (model frame).
    pub normal_model: Unit<Vector3<f64>>,
    /// Weight `|x_ξ × x_η| w_q` (m²): the weights of an element sum to its area.
    pub weight_m2: f64,
    /// Shape-function values `N_i` in the order of [`HullFace::nodes`]; they sum to 1.
    pub shape: Vec<f64>,
}

/// One selected shell element, oriented out of the ship.
#[derive(Debug, Clone, PartialEq)]
pub struct HullFace {
    /// Element id.
    pub element: Id,
    /// Property id.
    pub pid: Id,
    /// The element's kind.
    pub kind: ElementKind,
    /// Node ids, corners then mid-side nodes, in the element's own order (an omitted
    /// mid-side node of a CQUAD8/CTRIA6 is left out: its edge is straight and its shape
    /// function is shared by the edge's two corners).
    pub nodes: Vec<Id>,
    /// Node positions (m, model frame), in the order of `nodes`.
    pub points_model: Vec<Point3<f64>>,
    /// True when the outward normal is opposite to the element's own normal (right-hand
    /// rule on its node order).
    pub flipped: bool,
    /// Integration points.
    pub gauss: Vec<GaussPoint>,
}

impl HullFace {
    /// Number of corner nodes (3 or 4).
    pub fn corners(&self) -> usize {
        self.kind.corners()
    }

    /// Area (m²): the sum of the Gauss weights.
    pub fn area_m2(&self) -> f64 {
        self.gauss.iter().map(|g| g.weight_m2).sum()
    }

    /// Area-weighted mean outward normal (unit; zero-length elements give +z).
    pub fn mean_normal_model(&self) -> Unit<Vector3<f64>> {
        let s: Vector3<f64> = self
            .gauss
            .iter()
            .map(|g| g.normal_model.into_inner() * g.weight_m2)
            .sum();
        Unit::try_new(s, 0.0).unwrap_or(Vector3::z_axis())
    }
}

/// How elements are selected.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Selection {
    /// The outer envelope, found by the outside walk (module docs).
    Auto,
    /// Shell elements with these property ids.
    Pids(Vec<Id>),
    /// Shell elements of a named set: an element set (INP `*ELSET`), a node set (the
    /// elements whose nodes are all in it) or, failing those, the properties with that
    /// name (INP sections, fixture regions). Names compare case-insensitively.
    Set(String),
}

impl std::str::FromStr for Selection {
    type Err = SelectionError;

    /// Parses `auto`, `pid:LIST` (ids and ranges `a-b`, comma separated) or `set:NAME`.
    fn from_str(s: &str) -> Result<Selection, SelectionError> {
        let err = |why: String| SelectionError {
            text: s.to_string(),
            why,
        };
        if s.trim().eq_ignore_ascii_case("auto") {
            return Ok(Selection::Auto);
        }
        if let Some(list) = s.strip_prefix("pid:") {
            let mut pids = Vec::new();
            for part in list.split(',').map(str::trim) {
                let bad = || err(format!("{part:?} is not a property id or a range a-b"));
                if let Some((a, b)) = part.split_once('-') {
                    let (a, b): (Id, Id) = (
                        a.trim().parse().map_err(|_| bad())?,
                        b.trim().parse().map_err(|_| bad())?,
                    );
                    if a > b || b - a > 1_000_000 {
                        return Err(bad());
                    }
                    pids.extend(a..=b);
                } else {
                    pids.push(part.parse().map_err(|_| bad())?);
                }
            }
            pids.sort_unstable();
            pids.dedup();
            return Ok(Selection::Pids(pids));
        }
        if let Some(name) = s.strip_prefix("set:")
            && !name.is_empty()
        {
            return Ok(Selection::Set(name.to_string()));
        }
        Err(err("use auto, pid:1,2,5-9 or set:NAME".into()))
    }
}

impl std::fmt::Display for Selection {
    /// `auto`, `pid:1,2,5-9` (consecutive ids as ranges) or `set:NAME`: text that
    /// [`std::str::FromStr`] reads back to the same selection.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Selection::Auto => f.write_str("auto"),
            Selection::Set(name) => write!(f, "set:{name}"),
            Selection::Pids(pids) => {
                f.write_str("pid:")?;
                let mut i = 0;
                let mut first = true;
                while i < pids.len() {
                    let mut j = i;
                    while j + 1 < pids.len() && pids[j + 1] == pids[j] + 1 {
                        j += 1;
                    }
                    if !first {
                        f.write_str(",")?;
                    }
                    first = false;
                    if j > i {
                        write!(f, "{}-{}", pids[i], pids[j])?;
                    } else {
                        write!(f, "{}", pids[i])?;
                    }
                    i = j + 1;
                }
                Ok(())
            }
        }
    }
}

/// A selection that does not parse.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("selection {text:?}: {why}")]
pub struct SelectionError {
    /// What was given.
    pub text: String,
    /// Why it does not parse.
    pub why: String,
}

/// Options of [`extract_hull`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HullOptions {
    /// Which elements.
    pub selection: Selection,
    /// Gauss points per direction on quadrilaterals (1 to 5; default 2, i.e. 2×2).
    pub quad_order: usize,
    /// Gauss points on triangles (1, 3, 6 or 7; default 3).
    pub tri_points: usize,
}

impl HullOptions {
    /// `selection` with `order` Gauss points per direction on quadrilaterals (1 to 5,
    /// exact to polynomial degree 2·order − 1) and on triangles 1, 3, 6, 7, 7 points
    /// (exact to degree 1, 2, 4, 5, 5): the one rule every command (`hydro --gauss`,
    /// `run`'s `model.gauss_order`) turns a Gauss order into.
    pub fn with_gauss_order(selection: Selection, order: usize) -> HullOptions {
        HullOptions {
            selection,
            quad_order: order,
            tri_points: [1, 3, 6, 7, 7][order.clamp(1, 5) - 1],
        }
    }
}

impl Default for HullOptions {
    fn default() -> Self {
        HullOptions {
            selection: Selection::Auto,
            quad_order: 2,
            tri_points: 3,
        }
    }
}

/// What kind of surface problem a [`HullWarning`] reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum WarningKind {
    /// A loop of edges with one selected element: a hole, or the open top of an envelope
    /// without a deck (allowed above the highest waterline of interest).
    Open,
    /// Edges shared by more than two selected elements.
    NonManifold,
    /// Neighbouring selected elements whose outward normals disagree across their edge.
    InconsistentOrientation,
    /// Elements whose both sides face the outside (left out by `auto`).
    TwoSided,
    /// Shell elements outside the closed envelope but not connected to it.
    Unreached,
    /// Elements with no area (left out).
    Degenerate,
    /// The enclosed volume came out negative and every element was flipped.
    NegativeVolume,
}

impl WarningKind {
    /// The name used in JSON output (`open`, `non_manifold`, ...).
    pub fn name(self) -> &'static str {
        match self {
            WarningKind::Open => "open",
            WarningKind::NonManifold => "non_manifold",
            WarningKind::InconsistentOrientation => "inconsistent_orientation",
            WarningKind::TwoSided => "two_sided",
            WarningKind::Unreached => "unreached",
            WarningKind::Degenerate => "degenerate",
            WarningKind::NegativeVolume => "negative_volume",
        }
    }
}

/// A fact about the selected surface worth the user's attention.
#[derive(Debug, Clone, PartialEq)]
pub struct HullWarning {
    /// What it is.
    pub kind: WarningKind,
    /// The elements concerned, sorted.
    pub element_ids: Vec<Id>,
    /// The edges concerned as node-id pairs (smaller id first), sorted; empty when the
    /// warning is about elements.
    pub edges: Vec<[Id; 2]>,
    /// A sentence for the user.
    pub message: String,
}

/// The selected, oriented outer shell.
#[derive(Debug, Clone, PartialEq)]
pub struct Hull {
    /// Selected elements, in model order.
    pub faces: Vec<HullFace>,
    /// Surface problems found.
    pub warnings: Vec<HullWarning>,
    /// True when every edge of the selection has exactly two selected elements.
    pub closed: bool,
}

impl Hull {
    /// Total area (m²): the sum of every Gauss weight.
    pub fn area_m2(&self) -> f64 {
        self.faces.iter().map(HullFace::area_m2).sum()
    }

    /// Volume (m³) enclosed by the faces by the divergence theorem, `⅓ ∫ x·n dS`, with the
    /// faces' Gauss points (exact for flat and bilinear elements with the default rules).
    /// Meaningful when [`Hull::closed`].
    pub fn volume_m3(&self) -> f64 {
        self.faces
            .iter()
            .flat_map(|f| &f.gauss)
            .map(|g| g.position_model.coords.dot(&g.normal_model) * g.weight_m2)
            .sum::<f64>()
            / 3.0
    }

    /// Number of flipped faces.
    pub fn flipped_count(&self) -> usize {
        self.faces.iter().filter(|f| f.flipped).count()
    }

    /// The corner points of `face` ordered so that the right-hand normal points out of
    /// the ship (the element's order, reversed when flipped, first corner kept).
    pub fn outward_corners(&self, face: &HullFace) -> Vec<Point3<f64>> {
        let k = face.corners();
        let c = &face.points_model[..k];
        if face.flipped {
            std::iter::once(c[0])
                .chain(c[1..].iter().rev().copied())
                .collect()
        } else {
            c.to_vec()
        }
    }

    /// The node ids of `face` (corners and mid-side nodes) ordered so that the right-hand
    /// normal points out of the ship: corners as [`Hull::outward_corners`], then the
    /// mid-side nodes of the edges in that order (VTK's order for quadratic cells).
    pub fn outward_node_order(face: &HullFace) -> Vec<usize> {
        let k = face.corners();
        let n = face.nodes.len();
        if !face.flipped {
            return (0..n).collect();
        }
        let mut order: Vec<usize> = std::iter::once(0).chain((1..k).rev()).collect();
        if n == 2 * k {
            // mid-side m_i sits on edge (i, i+1); the reversed polygon's edges are
            // (0, k-1), (k-1, k-2), ..., (1, 0): mid-sides k-1, k-2, ..., 0
            order.extend((0..k).rev().map(|i| k + i));
        }
        order
    }
}

/// Why no hull could be extracted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HullError {
    /// The model has no shell elements.
    #[error("the model has no shell elements (CQUAD4, CTRIA3, CQUAD8, CTRIA6, CSHEAR)")]
    NoShellElements,
    /// Property ids that no property of the model has.
    #[error("no property with id {}", list(pids))]
    UnknownPids {
        /// The ids.
        pids: Vec<Id>,
    },
    /// Properties that exist but that no shell element uses.
    #[error("no shell element uses property {}", list(pids))]
    PidsWithoutShells {
        /// The ids.
        pids: Vec<Id>,
    },
    /// No set and no property of that name.
    #[error("no set or property named {name:?}{}", if available.is_empty() { String::from(" (the model has no named sets)") } else { format!(" (sets: {})", available.join(", ")) })]
    UnknownSet {
        /// The name asked for.
        name: String,
        /// Names of the model's sets.
        available: Vec<String>,
    },
    /// The selection holds no shell element with an area.
    #[error("the selection ({what}) holds no shell element with an area")]
    EmptySelection {
        /// The selection, as the user gave it.
        what: String,
    },
    /// A quadrilateral rule that is not provided.
    #[error("quadrilateral Gauss order {order}: use 1 to 5 points per direction")]
    QuadOrder {
        /// The order asked for.
        order: usize,
    },
    /// A triangle rule that is not provided.
    #[error("triangle rule with {points} points: use 1, 3, 6 or 7")]
    TriPoints {
        /// The number asked for.
        points: usize,
    },
    /// An element names a node the model does not have.
    #[error("element {element} names grid {node}, which does not exist")]
    MissingNode {
        /// Element id.
        element: Id,
        /// Node id.
        node: Id,
    },
}

fn list(ids: &[Id]) -> String {
    ids.iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Selects, orients and integrates the hull of `model` (module docs).
pub fn extract_hull(model: &Model, options: &HullOptions) -> Result<Hull, HullError> {
    let quad = gauss::quad_rule(options.quad_order).ok_or(HullError::QuadOrder {
        order: options.quad_order,
    })?;
    let tri = gauss::triangle_rule(options.tri_points).ok_or(HullError::TriPoints {
        points: options.tri_points,
    })?;
    let mesh = walk::Mesh::new(model)?;
    if mesh.faces.is_empty() {
        return Err(HullError::NoShellElements);
    }
    let (what, chosen) = match &options.selection {
        Selection::Auto => ("auto".to_string(), None),
        Selection::Pids(pids) => (
            format!("pid:{}", list(pids)),
            Some(select_pids(model, &mesh, pids)?),
        ),
        Selection::Set(name) => (format!("set:{name}"), Some(select_set(model, &mesh, name)?)),
    };
    let oriented = walk::orient(&mesh, chosen.as_deref());
    if oriented.sides.iter().all(Option::is_none) {
        return Err(HullError::EmptySelection { what });
    }
    let mut warnings = oriented.warnings;
    let mut faces = Vec::new();
    for (fi, side) in oriented.sides.iter().enumerate() {
        let Some(flipped) = side else { continue };
        let f = &mesh.faces[fi];
        let e = &model.elements[f.element];
        faces.push(gauss::face(model, e, *flipped, &quad, &tri)?);
    }
    let mut hull = Hull {
        faces,
        warnings: Vec::new(),
        closed: oriented.closed,
    };
    if hull.closed && hull.volume_m3() < 0.0 {
        for f in &mut hull.faces {
            f.flipped = !f.flipped;
            for g in &mut f.gauss {
                g.normal_model = -g.normal_model;
            }
        }
        warnings.push(HullWarning {
            kind: WarningKind::NegativeVolume,
            element_ids: Vec::new(),
            edges: Vec::new(),
            message: "the closed selection enclosed a negative volume: every element was flipped"
                .into(),
        });
    }
    warnings.sort_by(|a, b| a.kind.cmp(&b.kind).then(a.element_ids.cmp(&b.element_ids)));
    hull.warnings = warnings;
    Ok(hull)
}

/// Mesh faces (indices into `mesh.faces`) with the given property ids.
fn select_pids(model: &Model, mesh: &walk::Mesh, pids: &[Id]) -> Result<Vec<usize>, HullError> {
    let unknown: Vec<Id> = pids
        .iter()
        .copied()
        .filter(|&p| model.property(p).is_none())
        .collect();
    if !unknown.is_empty() {
        return Err(HullError::UnknownPids { pids: unknown });
    }
    let chosen: Vec<usize> = (0..mesh.faces.len())
        .filter(|&fi| pids.contains(&model.elements[mesh.faces[fi].element].pid))
        .collect();
    let unused: Vec<Id> = pids
        .iter()
        .copied()
        .filter(|&p| {
            !chosen
                .iter()
                .any(|&fi| model.elements[mesh.faces[fi].element].pid == p)
        })
        .collect();
    if !unused.is_empty() {
        return Err(HullError::PidsWithoutShells { pids: unused });
    }
    Ok(chosen)
}

/// Mesh faces in the set (or property) named `name`.
fn select_set(model: &Model, mesh: &walk::Mesh, name: &str) -> Result<Vec<usize>, HullError> {
    let upper = name.to_uppercase();
    let sets: Vec<_> = model
        .sets
        .iter()
        .filter(|s| s.name.to_uppercase() == upper)
        .collect();
    let in_set = |fi: usize| -> bool {
        let e = &model.elements[mesh.faces[fi].element];
        sets.iter().any(|s| {
            if s.nodes {
                e.nodes
                    .iter()
                    .filter(|&&n| n != 0)
                    .all(|n| s.ids.binary_search(n).is_ok())
            } else {
                s.ids.binary_search(&e.id).is_ok()
            }
        })
    };
    if !sets.is_empty() {
        return Ok((0..mesh.faces.len()).filter(|&fi| in_set(fi)).collect());
    }
    let pids: Vec<Id> = model
        .properties
        .iter()
        .filter(|p| p.name.as_deref().is_some_and(|n| n.to_uppercase() == upper))
        .map(|p| p.id)
        .collect();
    if pids.is_empty() {
        return Err(HullError::UnknownSet {
            name: name.to_string(),
            available: model.sets.iter().map(|s| s.name.to_string()).collect(),
        });
    }
    Ok((0..mesh.faces.len())
        .filter(|&fi| pids.contains(&model.elements[mesh.faces[fi].element].pid))
        .collect())
}

#[cfg(test)]
mod tests;
