//! Nodal moments as the FE model can carry them: on the grid's rotational degrees of
//! freedom where its elements are stiff in rotation, spread as forces over the grid's
//! element neighbourhood where they are not (`formats/loads.md`, "Nodal moments").
//!
//! A moment written on a rotation the structure has no stiffness for is lost: MYSTRAN
//! removes the drilling rotation of flat shells by AUTOSPC (the moment goes into the
//! AUTOSPC force), solids have no rotations at all. The rule, grid by grid:
//!
//! - **beams** (CBAR, CBEAM, CBEND) or a **rigid element** (RBE2, RBE3) at the grid: the
//!   whole moment stays a MOMENT (INP: `*CLOAD` on dofs 4–6);
//! - **shells** only (stiff in bending: not CSHEAR, not a membrane PSHELL): the moment components about axes in the shells' plane
//!   stay; the component about the shells' normal (the drilling moment) is spread, unless
//!   the shells at the grid meet at a real angle (a junction: the normals' scatter matrix
//!   has its second eigenvalue above `tan²(15°)` of the first, plates more than 30° apart),
//!   where one plate's drilling is another's bending and the whole moment stays;
//! - **nothing stiff in rotation** (solids, rods, shear panels, membranes): the whole moment
//!   is spread.
//!
//! The spread is RBE3-like with unit weights over the grid and every node of the elements
//! that contain it: forces `f_i = b × ρ_i`, `ρ_i` the node's position from the set's
//! centroid and `b = J⁻¹ M` with `J = Σ (|ρ_i|² I − ρ_i ρ_iᵀ)`. They sum to zero and their
//! moment is `M`; of all such forces on that set they have the least Euclidean norm. The
//! resultant force and moment about any point are unchanged (to round-off).

use std::collections::HashMap;

use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

use super::{LoadCase, LoadsError, NodalLoad, merge};
use crate::model::{ElementKind, Id, Model, Section};

/// The largest ratio of the second to the first eigenvalue of the shells' normal scatter
/// matrix at which the shells count as one plane (`tan²(15°)`: plates less than 30°
/// apart).
const COPLANAR: f64 = 0.071_796_769_724_490_8;

/// What [`carried_moments`] did with a case's nodal moments.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct MomentCarry {
    /// Grids whose whole moment stays on their rotations.
    pub kept: usize,
    /// Grids whose drilling moment (about the shells' normal) was spread, the rest kept.
    pub drilling_spread: usize,
    /// Grids whose whole moment was spread (no element stiff in rotation).
    pub spread: usize,
    /// Grids whose moment could not be spread (no two non-collinear neighbours) and is
    /// kept on a rotation the model may not carry.
    pub unsupported: usize,
    /// The largest force added by a spread (N).
    pub largest_spread_force_n: f64,
}

impl MomentCarry {
    /// The counts of both summed, the largest force of both.
    pub fn add(&mut self, other: &MomentCarry) {
        self.kept += other.kept;
        self.drilling_spread += other.drilling_spread;
        self.spread += other.spread;
        self.unsupported += other.unsupported;
        self.largest_spread_force_n = self
            .largest_spread_force_n
            .max(other.largest_spread_force_n);
    }
}

/// How a grid's elements resist rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Rotation {
    /// In every direction.
    Full,
    /// About the axes in the plane of the shells whose normal (unit) this is.
    InPlane(Vector3<f64>),
    /// Not at all.
    None,
}

/// The case with its nodal moments as the model carries them (module docs), and what
/// was done.
pub fn carried_moments(
    model: &Model,
    case: &LoadCase,
) -> Result<(LoadCase, MomentCarry), LoadsError> {
    let mut carry = MomentCarry::default();
    let loaded: Vec<Id> = case
        .nodal
        .iter()
        .filter(|l| l.moment_model_nm != Vector3::zeros())
        .map(|l| l.node)
        .collect();
    if loaded.is_empty() {
        return Ok((case.clone(), carry));
    }
    #[derive(Default)]
    struct At {
        beam: bool,
        normals: Matrix3<f64>,
        shells: usize,
        neighbours: Vec<Id>,
    }
    let mut at: HashMap<Id, At> = loaded.iter().map(|&n| (n, At::default())).collect();
    for e in &model.elements {
        let touches = e.nodes.iter().any(|n| at.contains_key(n));
        if !touches {
            continue;
        }
        // a shell stiff in bending: not a shear panel, not a membrane
        let membrane = matches!(
            model.property(e.pid).map(|p| &p.section),
            Some(Section::Shell { membrane: true, .. })
        );
        let normal = if e.kind.is_shell() && e.kind != ElementKind::Shear && !membrane {
            shell_normal(model, e.kind, &e.nodes)
        } else {
            None
        };
        for &n in e.nodes.iter() {
            let Some(a) = at.get_mut(&n) else { continue };
            a.neighbours
                .extend(e.nodes.iter().copied().filter(|&m| m != 0 && m != n));
            if matches!(e.kind, ElementKind::Bar | ElementKind::Beam) {
                a.beam = true;
            }
            if let Some(u) = normal {
                a.normals += u * u.transpose();
                a.shells += 1;
            }
        }
    }
    for r in &model.rigid {
        for n in &r.nodes {
            if let Some(a) = at.get_mut(n) {
                a.beam = true;
            }
        }
    }
    let mut out: Vec<NodalLoad> = Vec::with_capacity(case.nodal.len() + 8 * loaded.len());
    for l in &case.nodal {
        let Some(a) = at.get(&l.node) else {
            out.push(*l);
            continue;
        };
        let rotation = if a.beam {
            Rotation::Full
        } else if a.shells > 0 {
            let eig = SymmetricEigen::new(a.normals);
            let mut order = [0usize, 1, 2];
            order.sort_by(|&i, &j| eig.eigenvalues[j].total_cmp(&eig.eigenvalues[i]));
            let (l1, l2) = (eig.eigenvalues[order[0]], eig.eigenvalues[order[1]]);
            if l2 > COPLANAR * l1 {
                Rotation::Full
            } else {
                Rotation::InPlane(eig.eigenvectors.column(order[0]).into_owned())
            }
        } else {
            Rotation::None
        };
        let m = l.moment_model_nm;
        let (kept, spread) = match rotation {
            Rotation::Full => (m, Vector3::zeros()),
            Rotation::InPlane(n) => {
                let drill = n * n.dot(&m);
                (m - drill, drill)
            }
            Rotation::None => (Vector3::zeros(), m),
        };
        if spread == Vector3::zeros() {
            carry.kept += 1;
            out.push(NodalLoad {
                moment_model_nm: kept,
                ..*l
            });
            continue;
        }
        let g = model.position(l.node).ok_or(LoadsError::MissingNode {
            case: case.id,
            node: l.node,
        })?;
        let mut ids = a.neighbours.clone();
        ids.push(l.node);
        ids.sort_unstable();
        ids.dedup();
        let points: Vec<(Id, Point3<f64>)> = ids
            .iter()
            .filter_map(|&i| model.position(i).map(|p| (i, p)))
            .collect();
        match spread_forces(g, &points, spread) {
            Some(forces) => {
                if matches!(rotation, Rotation::None) {
                    carry.spread += 1;
                } else {
                    carry.drilling_spread += 1;
                }
                out.push(NodalLoad {
                    moment_model_nm: kept,
                    ..*l
                });
                for (id, f) in forces {
                    carry.largest_spread_force_n = carry.largest_spread_force_n.max(f.norm());
                    out.push(NodalLoad {
                        node: id,
                        force_model_n: f,
                        moment_model_nm: Vector3::zeros(),
                    });
                }
            }
            None => {
                carry.unsupported += 1;
                out.push(*l);
            }
        }
    }
    Ok((
        LoadCase {
            nodal: merge(out),
            ..case.clone()
        },
        carry,
    ))
}

/// The unit normal of a shell from its corners (the diagonals' cross product for a quad).
fn shell_normal(model: &Model, kind: ElementKind, nodes: &[Id]) -> Option<Vector3<f64>> {
    let corners: Vec<Point3<f64>> = nodes
        .iter()
        .take(kind.corners())
        .map(|&n| model.position(n))
        .collect::<Option<_>>()?;
    corner_normal(&corners)
}

/// The unit normal of a flat or nearly flat shell with these 3 or 4 corners (the
/// diagonals' cross product for a quad); `None` when degenerate.
pub(crate) fn corner_normal(corners: &[Point3<f64>]) -> Option<Vector3<f64>> {
    let v = match corners {
        [a, b, c, d] => (c - a).cross(&(d - b)),
        [a, b, c] => (b - a).cross(&(c - a)),
        _ => return None,
    };
    let len = v.norm();
    (len > 0.0 && len.is_finite()).then(|| v / len)
}

/// Forces on `points` that sum to zero and have the moment `moment` (N·m, about any
/// point), of least Euclidean norm (module docs); `None` when the points cannot carry it
/// (fewer than two distinct points, or all on a line along which the moment has a part).
fn spread_forces(
    grid: Point3<f64>,
    points: &[(Id, Point3<f64>)],
    moment: Vector3<f64>,
) -> Option<Vec<(Id, Vector3<f64>)>> {
    if points.len() < 2 {
        return None;
    }
    // positions from the grid first, to keep round-off small on a large model
    let rel: Vec<Vector3<f64>> = points.iter().map(|(_, p)| p - grid).collect();
    let centroid = rel.iter().sum::<Vector3<f64>>() / rel.len() as f64;
    let mut j = Matrix3::zeros();
    for r in &rel {
        let rho = r - centroid;
        j += Matrix3::identity() * rho.norm_squared() - rho * rho.transpose();
    }
    // least-squares solve through the eigen decomposition: a rank-deficient J (collinear
    // points) still carries the moment's part across the line
    let eig = SymmetricEigen::new(j);
    let top = eig.eigenvalues.iter().copied().fold(0.0, f64::max);
    if !(top > 0.0 && top.is_finite()) {
        return None;
    }
    let mut b = Vector3::zeros();
    for k in 0..3 {
        let lambda = eig.eigenvalues[k];
        if lambda > 1e-9 * top {
            let v = eig.eigenvectors.column(k);
            b += v * (v.dot(&moment) / lambda);
        }
    }
    let residual = j * b - moment;
    if residual.norm() > 1e-9 * moment.norm() {
        return None;
    }
    Some(
        points
            .iter()
            .zip(&rel)
            .map(|((id, _), r)| (*id, b.cross(&(r - centroid))))
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{DeckFormat, Element, ElementCard, ElementData, Node};
    use crate::units::UnitSystem;

    fn node(id: Id, x: f64, y: f64, z: f64) -> Node {
        Node {
            id,
            cp: 0,
            x_input: [x, y, z],
            cd: 0,
            position_model: Point3::new(x, y, z),
            span: Default::default(),
        }
    }

    fn element(id: Id, kind: ElementKind, card: ElementCard, nodes: &[Id]) -> Element {
        Element {
            id,
            kind,
            card,
            pid: 1,
            nodes: crate::model::NodeIds::from_slice(nodes),
            data: ElementData::None,
            span: Default::default(),
        }
    }

    /// A flat 3 × 3 grid of nodes (z = 0, 1 m apart) with four CQUAD4s around node 5 at
    /// the middle, and optionally a CBAR from node 5 up to node 10.
    fn plate(with_beam: bool) -> Model {
        let mut m = Model::new(DeckFormat::Bdf, UnitSystem::M_KG_S);
        for j in 0..3u32 {
            for i in 0..3u32 {
                m.nodes
                    .push(node(1 + i + 3 * j, f64::from(i), f64::from(j), 0.0));
            }
        }
        m.nodes.push(node(10, 1.0, 1.0, 1.0));
        let q = [[1, 2, 5, 4], [2, 3, 6, 5], [4, 5, 8, 7], [5, 6, 9, 8]];
        for (k, c) in q.iter().enumerate() {
            m.elements.push(element(
                k as Id + 1,
                ElementKind::Quad4,
                ElementCard::CQUAD4,
                c,
            ));
        }
        if with_beam {
            m.elements
                .push(element(9, ElementKind::Bar, ElementCard::CBAR, &[5, 10]));
        }
        m.build_indices();
        m
    }

    fn case_with(moment: Vector3<f64>) -> LoadCase {
        LoadCase {
            id: 1,
            name: "m".into(),
            time_s: None,
            gravity_model_m_s2: Vector3::zeros(),
            nodal: vec![NodalLoad {
                node: 5,
                force_model_n: Vector3::new(1.0, 2.0, 3.0),
                moment_model_nm: moment,
            }],
        }
    }

    fn resultant_about_origin(model: &Model, case: &LoadCase) -> (Vector3<f64>, Vector3<f64>) {
        let mut f = Vector3::zeros();
        let mut m = Vector3::zeros();
        for l in &case.nodal {
            let p = model.position(l.node).unwrap().coords;
            f += l.force_model_n;
            m += p.cross(&l.force_model_n) + l.moment_model_nm;
        }
        (f, m)
    }

    #[test]
    fn a_plate_keeps_its_bending_moment_and_spreads_its_drilling_moment() {
        let model = plate(false);
        let case = case_with(Vector3::new(100.0, -50.0, 400.0));
        let (out, carry) = carried_moments(&model, &case).unwrap();
        let at5 = out.nodal.iter().find(|l| l.node == 5).unwrap();
        // the in-plane components stay as a moment, the drilling one (about z) is gone
        assert_eq!(at5.moment_model_nm, Vector3::new(100.0, -50.0, 0.0));
        assert_eq!(carry.drilling_spread, 1);
        // spread over the 9 nodes of the four quads: f_i = b × ρ_i with b = J⁻¹ M;
        // about z, J_zz = Σ|ρ|² = 4·1 + 4·2 = 12, so |f| = 400/12 · |ρ|
        assert_eq!(out.nodal.len(), 9);
        let corner = out.nodal.iter().find(|l| l.node == 9).unwrap();
        assert!((corner.force_model_n.norm() - 400.0 / 12.0 * 2f64.sqrt()).abs() < 1e-9);
        assert!(corner.force_model_n.z.abs() < 1e-12);
        let (f0, m0) = resultant_about_origin(&model, &case);
        let (f1, m1) = resultant_about_origin(&model, &out);
        assert!(
            (f1 - f0).norm() < 1e-9 && (m1 - m0).norm() < 1e-9,
            "{m0} {m1}"
        );
    }

    #[test]
    fn a_beam_keeps_the_whole_moment() {
        let model = plate(true);
        let m = Vector3::new(100.0, -50.0, 400.0);
        let (out, carry) = carried_moments(&model, &case_with(m)).unwrap();
        assert_eq!(out.nodal.len(), 1);
        assert_eq!(out.nodal[0].moment_model_nm, m);
        assert_eq!(carry.kept, 1);
    }

    #[test]
    fn shells_meeting_at_a_right_angle_keep_the_whole_moment() {
        let mut model = plate(false);
        // a vertical plate along y = 1 standing on the middle row, through node 5
        model.nodes.push(node(11, 0.0, 1.0, 1.0));
        model.nodes.push(node(12, 1.0, 1.0, 1.0));
        model.elements.push(element(
            20,
            ElementKind::Quad4,
            ElementCard::CQUAD4,
            &[4, 5, 12, 11],
        ));
        model.build_indices();
        let m = Vector3::new(100.0, -50.0, 400.0);
        let (out, carry) = carried_moments(&model, &case_with(m)).unwrap();
        assert_eq!(carry.kept, 1, "{carry:?}");
        assert_eq!(out.nodal[0].moment_model_nm, m);
    }

    #[test]
    fn a_solid_grid_spreads_the_whole_moment() {
        let mut m = Model::new(DeckFormat::Bdf, UnitSystem::M_KG_S);
        let corners = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [1.0, 1.0, 1.0],
            [0.0, 1.0, 1.0],
        ];
        for (k, c) in corners.iter().enumerate() {
            m.nodes.push(node(k as Id + 1, c[0], c[1], c[2]));
        }
        m.elements.push(element(
            1,
            ElementKind::Hexa8,
            ElementCard::CHEXA,
            &[1, 2, 3, 4, 5, 6, 7, 8],
        ));
        m.build_indices();
        let moment = Vector3::new(3.0, -7.0, 11.0);
        let mut case = case_with(moment);
        case.nodal[0].node = 1;
        let (out, carry) = carried_moments(&m, &case).unwrap();
        assert_eq!(carry.spread, 1);
        assert!(
            out.nodal
                .iter()
                .all(|l| l.moment_model_nm == Vector3::zeros())
        );
        let (f0, m0) = resultant_about_origin(&m, &case);
        let (f1, m1) = resultant_about_origin(&m, &out);
        assert!((f1 - f0).norm() < 1e-12 && (m1 - m0).norm() < 1e-12);
        // a cube's 8 corners about their centre: J = 8 · (3/4 − 1/4) I = 4 I, so each
        // force is (M/4) × ρ with |ρ| = √3/2
        let expected = (moment / 4.0).cross(&Vector3::new(-0.5, -0.5, -0.5));
        let f1 = out
            .nodal
            .iter()
            .find(|l| l.node == 1)
            .unwrap()
            .force_model_n;
        assert!((f1 - (Vector3::new(1.0, 2.0, 3.0) + expected)).norm() < 1e-12);
    }

    #[test]
    fn a_lone_grid_keeps_its_moment_and_says_so() {
        let mut m = Model::new(DeckFormat::Bdf, UnitSystem::M_KG_S);
        m.nodes.push(node(5, 0.0, 0.0, 0.0));
        m.build_indices();
        let (out, carry) = carried_moments(&m, &case_with(Vector3::new(0.0, 0.0, 1.0))).unwrap();
        assert_eq!(carry.unsupported, 1);
        assert_eq!(out.nodal[0].moment_model_nm, Vector3::new(0.0, 0.0, 1.0));
    }
}
