//! Sectional loads along the hull: the resultant of every load of a [`LoadCase`] forward
//! of a transverse cut, the loads a structural engineer reads first.
//!
//! At a station `x_s` (m, model frame), with the cut's reference point
//! `c = (x_s, y_ref, z_ref)`, the loads forward of the cut are the nodal forces and
//! moments on grids with `x > x_s` and gravity `m_k g` on every mass of the
//! [`MassModel`] whose centre of gravity has `x > x_s` (the case's GRAV, which the FE
//! package applies to its own mass). Their resultant, model axes:
//!
//! - `axial_n = F_x`, `shear_y_n = F_y`, `shear_z_n = F_z` (N);
//! - `torsion_nm = M_x`, `vertical_bending_nm = M_y`, `horizontal_bending_nm = M_z` (N·m),
//!   `M = Σ (x_i − c) × F_i + Σ M_i`.
//!
//! Signs: these are the loads acting on the part forward of the cut; the aft part holds
//! it with the opposite. For a ship with x forward and z up a positive vertical bending
//! moment is hogging (the ends heavier than their buoyancy), a negative one sagging. A
//! balanced case has zero sectional loads aft of the whole ship and, trivially, forward
//! of it.

use std::io::{self, Write};

use nalgebra::{Point3, Vector3};

use super::{LoadCase, LoadsError};
use crate::hull::Hull;
use crate::model::Model;
use crate::model::mass::MassModel;

/// The sectional loads at one station (module docs for the components and signs).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SectionLoads {
    /// Station (m, model x).
    pub x_m: f64,
    /// Axial force F_x (N).
    pub axial_n: f64,
    /// Horizontal shear force F_y (N).
    pub shear_y_n: f64,
    /// Vertical shear force F_z (N).
    pub shear_z_n: f64,
    /// Torsional moment M_x (N·m).
    pub torsion_nm: f64,
    /// Vertical bending moment M_y (N·m), positive hogging.
    pub vertical_bending_nm: f64,
    /// Horizontal bending moment M_z (N·m).
    pub horizontal_bending_nm: f64,
}

/// The x of the stations at `fractions` of the hull's length (0 = its aft end, 1 = its
/// forward end; the x extent of the hull's nodes, m, model frame).
pub fn stations_at(hull: &Hull, fractions: &[f64]) -> Result<Vec<f64>, LoadsError> {
    let (lo, hi) = hull
        .faces
        .iter()
        .flat_map(|f| f.points_model.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.x), b.max(p.x))
        });
    if !(lo.is_finite() && hi > lo) {
        return Err(LoadsError::Event("the hull has no length".into()));
    }
    fractions
        .iter()
        .map(|&f| {
            if f.is_finite() {
                Ok(lo + f * (hi - lo))
            } else {
                Err(LoadsError::Event(format!(
                    "station fraction {f} is not finite"
                )))
            }
        })
        .collect()
}

/// The sectional loads of `case` at the stations `stations_x_m` (m, model x, any
/// order; the result is in the same order), about the points `(x_s, y_ref, z_ref)` with
/// `axis_yz_m = [y_ref, z_ref]` (m): module docs.
pub fn sectional_loads(
    model: &Model,
    mass: &MassModel,
    case: &LoadCase,
    stations_x_m: &[f64],
    axis_yz_m: [f64; 2],
) -> Result<Vec<SectionLoads>, LoadsError> {
    // every applied force as (point, force, moment)
    let mut items: Vec<(Point3<f64>, Vector3<f64>, Vector3<f64>)> =
        Vec::with_capacity(case.nodal.len() + mass.nodal.len() + mass.attached.len());
    for l in &case.nodal {
        let p = model.position(l.node).ok_or(LoadsError::MissingNode {
            case: case.id,
            node: l.node,
        })?;
        items.push((p, l.force_model_n, l.moment_model_nm));
    }
    let g = case.gravity_model_m_s2;
    if g != Vector3::zeros() {
        for m in mass.nodal.iter().chain(&mass.attached) {
            items.push((m.position_model, m.mass * g, Vector3::zeros()));
        }
    }
    // sort by x, then sweep the stations from forward to aft accumulating force and the
    // moment about the origin of the cut plane's axis: M_c = M_0 − c × F
    items.sort_by(|a, b| b.0.x.total_cmp(&a.0.x));
    let mut order: Vec<usize> = (0..stations_x_m.len()).collect();
    order.sort_by(|&a, &b| stations_x_m[b].total_cmp(&stations_x_m[a]));
    let mut out = vec![
        SectionLoads {
            x_m: 0.0,
            axial_n: 0.0,
            shear_y_n: 0.0,
            shear_z_n: 0.0,
            torsion_nm: 0.0,
            vertical_bending_nm: 0.0,
            horizontal_bending_nm: 0.0,
        };
        stations_x_m.len()
    ];
    // accumulate relative to a fixed origin near the loads to limit cancellation
    let origin = Point3::new(0.0, axis_yz_m[0], axis_yz_m[1]);
    let mut f = Vector3::zeros();
    let mut m0 = Vector3::zeros();
    let mut k = 0;
    for &s in &order {
        let x = stations_x_m[s];
        if !x.is_finite() {
            return Err(LoadsError::Event(format!("station x {x} is not finite")));
        }
        // a load within round-off of the cut (a node on a frame at the station) is shared
        // half and half by the two sides, so that a symmetric ship's midship section
        // carries no still-water shear
        let tol = 1e-9 * x.abs().max(1.0);
        while k < items.len() && items[k].0.x > x + tol {
            let (p, fi, mi) = &items[k];
            f += fi;
            m0 += (p - origin).cross(fi) + mi;
            k += 1;
        }
        let (mut f_here, mut m_here) = (f, m0);
        for (p, fi, mi) in items[k..].iter().take_while(|it| it.0.x >= x - tol) {
            f_here += fi * 0.5;
            m_here += ((p - origin).cross(fi) + mi) * 0.5;
        }
        let (f, m0) = (f_here, m_here);
        let c = Vector3::new(x, 0.0, 0.0);
        let m = m0 - c.cross(&f);
        out[s] = SectionLoads {
            x_m: x,
            axial_n: f.x,
            shear_y_n: f.y,
            shear_z_n: f.z,
            torsion_nm: m.x,
            vertical_bending_nm: m.y,
            horizontal_bending_nm: m.z,
        };
    }
    Ok(out)
}

/// The sectional loads of several cases as CSV: a header row, then one row per case and
/// station: `case, name, time_s, x_m, axial_n, shear_y_n, shear_z_n, torsion_nm,
/// vertical_bending_nm, horizontal_bending_nm` (SI). Names are quoted.
pub fn write_sections_csv(
    rows: &[(&LoadCase, &[SectionLoads])],
    out: &mut impl Write,
) -> io::Result<()> {
    writeln!(
        out,
        "case,name,time_s,x_m,axial_n,shear_y_n,shear_z_n,torsion_nm,vertical_bending_nm,horizontal_bending_nm"
    )?;
    for (case, sections) in rows {
        let name = case.name.replace('"', "\"\"").replace('\n', " ");
        let t = case.time_s.map_or(String::new(), |t| format!("{t}"));
        for s in *sections {
            writeln!(
                out,
                "{},\"{name}\",{t},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
                case.id,
                s.x_m,
                s.axial_n,
                s.shear_y_n,
                s.shear_z_n,
                s.torsion_nm,
                s.vertical_bending_nm,
                s.horizontal_bending_nm
            )?;
        }
    }
    Ok(())
}

/// The same as JSON: `{"cases": [{"id", "name", "time_s", "stations": [SectionLoads…]}]}`.
pub fn sections_json(rows: &[(&LoadCase, &[SectionLoads])]) -> serde_json::Value {
    serde_json::json!({
        "cases": rows
            .iter()
            .map(|(c, s)| serde_json::json!({
                "id": c.id,
                "name": c.name,
                "time_s": c.time_s,
                "stations": s,
            }))
            .collect::<Vec<_>>(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::loads::NodalLoad;
    use crate::model::mass::MassItem;
    use crate::model::{DeckFormat, Model, Node};
    use crate::units::UnitSystem;

    fn line_model() -> Model {
        let mut m = Model::new(DeckFormat::Bdf, UnitSystem::M_KG_S);
        for i in 0..5u32 {
            m.nodes.push(Node {
                id: i + 1,
                cp: 0,
                x_input: [f64::from(i), 0.0, 0.0],
                cd: 0,
                position_model: Point3::new(f64::from(i), 0.0, 0.0),
                span: Default::default(),
            });
        }
        m.build_indices();
        m
    }

    /// A load on a grid at the cut counts half on each side: at midspan of the beam
    /// below, the shear is the mean of +500 N and −500 N, and the moment is continuous.
    #[test]
    fn a_load_at_the_cut_counts_half_on_each_side() {
        let model = line_model();
        let load = |node: u32, fz: f64| NodalLoad {
            node,
            force_model_n: Vector3::new(0.0, 0.0, fz),
            moment_model_nm: Vector3::zeros(),
        };
        let case = LoadCase {
            id: 1,
            name: "beam".into(),
            time_s: None,
            gravity_model_m_s2: Vector3::zeros(),
            nodal: vec![load(1, 500.0), load(3, -1000.0), load(5, 500.0)],
        };
        let s = sectional_loads(
            &model,
            &MassModel::default(),
            &case,
            &[2.0, 2.0 + 1e-6, 2.0 - 1e-6],
            [0.0, 0.0],
        )
        .unwrap();
        assert!(s[0].shear_z_n.abs() < 1e-9, "{}", s[0].shear_z_n);
        assert!((s[1].shear_z_n - 500.0).abs() < 1e-9);
        assert!((s[2].shear_z_n + 500.0).abs() < 1e-9);
        for k in 0..3 {
            assert!(
                (s[k].vertical_bending_nm + 1000.0).abs() < 1e-2,
                "{:?}",
                s[k]
            );
        }
    }

    #[test]
    fn beam_on_two_supports_has_the_textbook_moment() {
        // 4 m beam on end supports (500 N up at x = 0 and x = 4), 1 kN down at x = 2:
        // the bending moment is −500 min(x, 4 − x) N·m (sagging)
        let model = line_model();
        let case = LoadCase {
            id: 1,
            name: "beam".into(),
            time_s: None,
            gravity_model_m_s2: Vector3::zeros(),
            nodal: vec![
                NodalLoad {
                    node: 1,
                    force_model_n: Vector3::new(0.0, 0.0, 500.0),
                    moment_model_nm: Vector3::zeros(),
                },
                NodalLoad {
                    node: 3,
                    force_model_n: Vector3::new(0.0, 0.0, -1000.0),
                    moment_model_nm: Vector3::zeros(),
                },
                NodalLoad {
                    node: 5,
                    force_model_n: Vector3::new(0.0, 0.0, 500.0),
                    moment_model_nm: Vector3::zeros(),
                },
            ],
        };
        let mass = MassModel::default();
        let s = sectional_loads(
            &model,
            &mass,
            &case,
            &[1.0, 3.0, -1.0, 0.5, 4.5],
            [0.0, 0.0],
        )
        .unwrap();
        // forward of x = 1: −1000 at 2, +500 at 4: F = −500, M_y = −(1)(−1000) − 3 (500)
        assert!((s[0].shear_z_n + 500.0).abs() < 1e-9);
        assert!((s[0].vertical_bending_nm - (1000.0 - 1500.0)).abs() < 1e-9);
        // forward of 3: +500 at 4: M_y = −1 × 500
        assert!((s[1].vertical_bending_nm + 500.0).abs() < 1e-9);
        // aft of everything and forward of everything: zero
        for k in [2, 4] {
            assert!(s[k].shear_z_n.abs() < 1e-9 && s[k].vertical_bending_nm.abs() < 1e-9);
        }
        // 0.5: forward part −1000 at 2 and +500 at 4: M = −(1.5)(−1000) − 3.5·500 = −250
        assert!((s[3].vertical_bending_nm + 250.0).abs() < 1e-9);
        assert_eq!(s[3].x_m, 0.5);
    }

    #[test]
    fn gravity_acts_on_the_masses_forward_of_the_cut() {
        let model = line_model();
        let mut mass = MassModel::default();
        mass.attached.push(MassItem {
            node: 5,
            mass: 10.0,
            position_model: Point3::new(4.0, 0.0, 1.0),
            inertia_model: nalgebra::Matrix3::zeros(),
        });
        let case = LoadCase {
            id: 1,
            name: "g".into(),
            time_s: Some(1.0),
            gravity_model_m_s2: Vector3::new(0.0, 0.0, -10.0),
            nodal: vec![],
        };
        let s = sectional_loads(&model, &mass, &case, &[2.0], [0.0, 0.0]).unwrap();
        assert!((s[0].shear_z_n + 100.0).abs() < 1e-12);
        // hogging: weight forward, 2 m from the cut
        assert!((s[0].vertical_bending_nm - 200.0).abs() < 1e-12);
        let mut csv = Vec::new();
        write_sections_csv(&[(&case, &s)], &mut csv).unwrap();
        let text = String::from_utf8(csv).unwrap();
        assert_eq!(text.lines().count(), 2);
        assert!(text.lines().nth(1).unwrap().starts_with("1,\"g\",1,2,"));
        let j = sections_json(&[(&case, &s)]);
        assert_eq!(j["cases"][0]["stations"][0]["x_m"], 2.0);
    }
}
