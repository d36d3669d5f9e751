//! The hull girder's neutral axis at a transverse cut, from the FE model's own sections
//! (`formats/loads.md`, "Neutral axis"): the centroid of the longitudinally effective
//! material the plane `x = x_s` cuts, weighted by Young's modulus.
//!
//! - A **shell** (PSHELL, PCOMP layers; not CSHEAR, whose plate carries shear only) that
//!   the plane cuts contributes the segment of its cut: length `L`, midpoint `c`, weight
//!   `E t L |d_x|` with `d = n × s` the in-plane direction across the segment (n the
//!   shell's normal, s the segment's direction): a longitudinal plate (`d` along x)
//!   counts whole, a plate oblique to x by its share along x, a transverse plate not at
//!   all. The thickness is the layers' (PSHELL corner thicknesses are not used).
//! - A **beam or rod** (CBAR, CBEAM, CBEND, CROD, CONROD) that crosses the plane
//!   contributes its section area (interpolated along it) at the crossing, weight
//!   `E A |e_x|`, e its unit direction. Offsets are not applied.
//! - Solids are left out (`SectionProperties::solids_cut` counts those the plane cuts).
//!
//! A node exactly on the plane counts on its forward side, so a plate that ends on the
//! plane is cut once, by the element forward of it. Without a Young's modulus (MAT8,
//! MAT2, a material seaload does not read) a layer or beam weighs by area alone, and
//! `SectionProperties::without_modulus` says how many.

use nalgebra::{Point3, Vector3};

use super::LoadsError;
use crate::model::{ElementKind, Model, PropertyMass};

/// The cut of the model at one station.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SectionProperties {
    /// Station (m, model x).
    pub x_m: f64,
    /// Neutral axis: the weighted centroid's y (m, model frame).
    pub y_m: f64,
    /// Its z (m, model frame).
    pub z_m: f64,
    /// Effective area `Σ t L |d_x| + Σ A |e_x|` (m²).
    pub area_m2: f64,
    /// Members cut whose material has no Young's modulus (weighted by area alone).
    pub without_modulus: usize,
    /// Solid elements the plane cuts (not in the centroid).
    pub solids_cut: usize,
}

/// The section properties at each of `stations_x_m` (m, model x), in their order. A
/// station that cuts no shell or beam is an error naming it.
pub fn section_properties(
    model: &Model,
    stations_x_m: &[f64],
) -> Result<Vec<SectionProperties>, LoadsError> {
    let modulus = |mid: crate::model::Id| model.material(mid).and_then(|m| m.e);
    // accumulators per station: Σw, Σw y, Σw z, area, counts
    let mut acc = vec![(0.0f64, 0.0f64, 0.0f64, 0.0f64, 0usize, 0usize); stations_x_m.len()];
    if let Some(x) = stations_x_m.iter().find(|x| !x.is_finite()) {
        return Err(LoadsError::Event(format!("station x {x} is not finite")));
    }
    let mut positions: Vec<Point3<f64>> = Vec::with_capacity(8);
    for e in &model.elements {
        positions.clear();
        let n = e.kind.corners();
        for &id in e.nodes.iter().take(n) {
            match model.position(id) {
                Some(p) => positions.push(p),
                None => break,
            }
        }
        if positions.len() != n {
            continue;
        }
        let (lo, hi) = positions
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.x), b.max(p.x))
            });
        for (k, &xs) in stations_x_m.iter().enumerate() {
            // a node on the plane counts forward of it: only elements with a corner aft
            if !(lo < xs && hi >= xs) {
                continue;
            }
            let a = &mut acc[k];
            if e.kind.is_solid() {
                a.5 += 1;
                continue;
            }
            let Some(prop) = model.property(e.pid) else {
                if let crate::model::ElementData::Conrod(c) = &e.data
                    && let Some((w, area, point, modulus)) =
                        line_cut(&positions, xs, c.area, modulus(c.mid))
                {
                    add(a, w, area, point, modulus.is_none());
                }
                continue;
            };
            if e.kind.is_shell() {
                if e.kind == ElementKind::Shear {
                    continue;
                }
                let PropertyMass::Area { layers, .. } = &prop.mass else {
                    continue;
                };
                let Some((length, mid_point, effective)) = shell_cut(&positions, xs) else {
                    continue;
                };
                for &(mid, t) in layers {
                    let area = t * length * effective;
                    let (w, missing) = match modulus(mid) {
                        Some(ev) => (ev * area, false),
                        None => (area, true),
                    };
                    add(a, w, area, mid_point, missing);
                }
            } else if e.kind.is_line() {
                let PropertyMass::Line { mid, stations } = &prop.mass else {
                    continue;
                };
                let (xa, xb) = (positions[0].x, positions[1].x);
                if xb == xa {
                    continue;
                }
                let f = ((xs - xa) / (xb - xa)).clamp(0.0, 1.0);
                let area = interpolate_area(stations, f);
                if let Some((w, area, point, missing)) =
                    line_cut(&positions, xs, area, modulus(*mid))
                {
                    add(a, w, area, point, missing.is_none());
                }
            }
        }
    }
    stations_x_m
        .iter()
        .zip(acc)
        .map(|(&x, (w, wy, wz, area, without_modulus, solids_cut))| {
            if w.is_nan() || w <= 0.0 {
                return Err(LoadsError::Event(format!(
                    "the station at x = {x} m cuts no shell or beam of the model: it has no \
                     neutral axis"
                )));
            }
            Ok(SectionProperties {
                x_m: x,
                y_m: wy / w,
                z_m: wz / w,
                area_m2: area,
                without_modulus,
                solids_cut,
            })
        })
        .collect()
}

fn add(
    a: &mut (f64, f64, f64, f64, usize, usize),
    w: f64,
    area: f64,
    p: Point3<f64>,
    missing_modulus: bool,
) {
    a.0 += w;
    a.1 += w * p.y;
    a.2 += w * p.z;
    a.3 += area;
    if missing_modulus {
        a.4 += 1;
    }
}

/// A line's area at fraction `f` of its length, linear between its stations.
fn interpolate_area(stations: &[crate::model::Station], f: f64) -> f64 {
    match stations {
        [] => 0.0,
        [only] => only.area,
        _ => {
            let k = stations
                .windows(2)
                .position(|w| f <= w[1].x_rel)
                .unwrap_or(stations.len() - 2);
            let (a, b) = (&stations[k], &stations[k + 1]);
            let span = b.x_rel - a.x_rel;
            if span > 0.0 {
                a.area + (b.area - a.area) * ((f - a.x_rel) / span).clamp(0.0, 1.0)
            } else {
                a.area
            }
        }
    }
}

/// A two-node line crossing `x = xs`: (weight, effective area, crossing point, modulus or
/// `None` when it had none).
fn line_cut(
    ends: &[Point3<f64>],
    xs: f64,
    area: f64,
    modulus: Option<f64>,
) -> Option<(f64, f64, Point3<f64>, Option<f64>)> {
    let (a, b) = (ends[0], ends[1]);
    let d = b - a;
    let len = d.norm();
    if len.is_nan() || len <= 0.0 || d.x == 0.0 {
        return None;
    }
    let f = (xs - a.x) / d.x;
    let point = a + d * f;
    let effective = area * (d.x / len).abs();
    Some((
        effective * modulus.unwrap_or(1.0),
        effective,
        point,
        modulus,
    ))
}

/// The cut of a flat (or nearly flat) shell by `x = xs`: (segment length, its midpoint,
/// the share `|d_x|` of the plate across the segment along x). Nodes on the plane count
/// forward of it.
fn shell_cut(corners: &[Point3<f64>], xs: f64) -> Option<(f64, Point3<f64>, f64)> {
    let n = corners.len();
    let mut hits: Vec<Point3<f64>> = Vec::with_capacity(2);
    for i in 0..n {
        let (p, q) = (corners[i], corners[(i + 1) % n]);
        let (sp, sq) = (p.x >= xs, q.x >= xs);
        if sp != sq {
            let f = (xs - p.x) / (q.x - p.x);
            hits.push(p + (q - p) * f);
        }
    }
    if hits.len() != 2 {
        return None;
    }
    let s = hits[1] - hits[0];
    let length = s.norm();
    if length.is_nan() || length <= 0.0 {
        return None;
    }
    let normal = super::moments::corner_normal(corners)?;
    let across: Vector3<f64> = normal.cross(&(s / length));
    Some((
        length,
        Point3::from((hits[0].coords + hits[1].coords) * 0.5),
        across.x.abs(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{
        DeckFormat, Element, ElementCard, ElementData, Material, Node, NodeIds, Property, Section,
    };
    use crate::units::UnitSystem;

    /// A box girder 10 m long (x from 0 to 10), 4 m wide, 2 m high: bottom 20 mm, deck
    /// 10 mm, sides 12 mm, one 4-node shell per face, steel; plus a longitudinal bar of
    /// 0.01 m² at (y, z) = (0, 2) under the deck and a transverse plate at x = 5.
    fn box_girder() -> Model {
        let mut m = Model::new(DeckFormat::Bdf, UnitSystem::M_KG_S);
        let corners = [(-2.0, 0.0), (2.0, 0.0), (2.0, 2.0), (-2.0, 2.0)];
        let mut id = 1;
        for x in [0.0, 10.0] {
            for (y, z) in corners {
                m.nodes.push(Node {
                    id,
                    cp: 0,
                    x_input: [x, y, z],
                    cd: 0,
                    position_model: Point3::new(x, y, z),
                    span: Default::default(),
                });
                id += 1;
            }
        }
        // the transverse plate's corners at x = 5
        for (y, z) in corners {
            m.nodes.push(Node {
                id,
                cp: 0,
                x_input: [5.0, y, z],
                cd: 0,
                position_model: Point3::new(5.0, y, z),
                span: Default::default(),
            });
            id += 1;
        }
        m.materials.push(Material {
            id: 1,
            card: "MAT1",
            rho: 7850.0,
            e: Some(2.1e11),
            g: None,
            nu: Some(0.3),
            name: None,
            raw: Vec::new(),
            span: Default::default(),
        });
        let shell = |pid, t| {
            Property::from_section(
                pid,
                "PSHELL",
                Section::Shell {
                    mid: 1,
                    t,
                    nsm: 0.0,
                    membrane: false,
                },
                None,
                Default::default(),
            )
            .unwrap()
        };
        m.properties.push(shell(1, 0.020));
        m.properties.push(shell(2, 0.010));
        m.properties.push(shell(3, 0.012));
        m.properties.push(
            Property::from_section(
                4,
                "PBAR",
                Section::BeamGeneral {
                    mid: 1,
                    area: 0.01,
                    i1: 1e-5,
                    i2: 1e-5,
                    i12: 0.0,
                    j: 1e-5,
                    nsm: 0.0,
                },
                None,
                Default::default(),
            )
            .unwrap(),
        );
        let el = |id, kind, card, pid, nodes: &[u32]| Element {
            id,
            kind,
            card,
            pid,
            nodes: NodeIds::from_slice(nodes),
            data: ElementData::None,
            span: Default::default(),
        };
        let q =
            |id, pid, nodes: &[u32]| el(id, ElementKind::Quad4, ElementCard::CQUAD4, pid, nodes);
        m.elements.push(q(1, 1, &[1, 2, 6, 5])); // bottom
        m.elements.push(q(2, 2, &[4, 3, 7, 8])); // deck
        m.elements.push(q(3, 3, &[2, 3, 7, 6])); // starboard side
        m.elements.push(q(4, 3, &[1, 4, 8, 5])); // port side
        m.elements.push(q(5, 3, &[9, 10, 11, 12])); // transverse bulkhead at x = 5
        m.nodes.push(Node {
            id: 20,
            cp: 0,
            x_input: [0.0, 0.0, 2.0],
            cd: 0,
            position_model: Point3::new(0.0, 0.0, 2.0),
            span: Default::default(),
        });
        m.nodes.push(Node {
            id: 21,
            cp: 0,
            x_input: [10.0, 0.0, 2.0],
            cd: 0,
            position_model: Point3::new(10.0, 0.0, 2.0),
            span: Default::default(),
        });
        m.elements
            .push(el(6, ElementKind::Bar, ElementCard::CBAR, 4, &[20, 21]));
        m.build_indices();
        m
    }

    #[test]
    fn a_box_girder_has_the_textbook_neutral_axis() {
        let model = box_girder();
        let p = section_properties(&model, &[2.5, 5.0]).unwrap();
        // areas: bottom 4 × 0.020, deck 4 × 0.010, sides 2 × 2 × 0.012, bar 0.01
        let area = 0.08 + 0.04 + 0.048 + 0.01;
        let first_moment = 0.08 * 0.0 + 0.04 * 2.0 + 0.048 * 1.0 + 0.01 * 2.0;
        for s in &p {
            assert!((s.area_m2 - area).abs() < 1e-12, "{s:?}");
            assert!((s.z_m - first_moment / area).abs() < 1e-12, "{s:?}");
            assert!(s.y_m.abs() < 1e-12);
            assert_eq!((s.without_modulus, s.solids_cut), (0, 0));
        }
        // the transverse bulkhead in the plane at x = 5 is not longitudinal material
        assert_eq!(SectionProperties { x_m: 5.0, ..p[0] }, p[1]);
        // beyond the girder there is nothing to cut
        let e = section_properties(&model, &[12.0]).unwrap_err().to_string();
        assert!(e.contains("x = 12 m"), "{e}");
    }
}
