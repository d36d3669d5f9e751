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

/// The default stations of the sectional loads (a run's `events.sections`, `seaload
/// check --sections`): every 5 % of the hull's length from 5 % to 95 %.
pub const STATION_FRACTIONS: [f64; 19] = [
    0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85,
    0.9, 0.95,
];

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
    /// The moment reference's y (m, model frame): the moments are about
    /// `(x_m, y_ref_m, z_ref_m)`.
    pub y_ref_m: f64,
    /// The moment reference's z (m, model frame).
    pub z_ref_m: f64,
}

impl SectionLoads {
    /// The six components with their names, in CSV order.
    pub fn components(&self) -> [(&'static str, f64); 6] {
        [
            ("axial_n", self.axial_n),
            ("shear_y_n", self.shear_y_n),
            ("shear_z_n", self.shear_z_n),
            ("torsion_nm", self.torsion_nm),
            ("vertical_bending_nm", self.vertical_bending_nm),
            ("horizontal_bending_nm", self.horizontal_bending_nm),
        ]
    }
}

/// Where two sets of sectional loads at the same stations differ most.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SectionsDifference {
    /// The largest difference over its scale: forces over the largest force component
    /// of `expected` at any station, moments over the largest moment component (each
    /// scale at least 1 N or 1 N·m).
    pub ratio: f64,
    /// Station of the largest one (m).
    pub x_m: f64,
    /// Its component (`shear_z_n`, `vertical_bending_nm`, ...).
    pub component: &'static str,
    /// The difference there, `actual − expected` (N or N·m).
    pub difference: f64,
}

/// How far `actual` is from `expected`, station by station (the same stations in the
/// same order; [`SectionsDifference`]). Stations present in only one are an error.
pub fn compare_sections(
    expected: &[SectionLoads],
    actual: &[SectionLoads],
) -> Result<SectionsDifference, LoadsError> {
    if expected.len() != actual.len()
        || expected
            .iter()
            .zip(actual)
            .any(|(a, b)| (a.x_m - b.x_m).abs() > 1e-9 * a.x_m.abs().max(1.0))
    {
        return Err(LoadsError::Event(format!(
            "the sections compared are not at the same stations ({} and {})",
            expected.len(),
            actual.len()
        )));
    }
    let scale = |moments: bool| {
        expected
            .iter()
            .flat_map(|s| s.components()[if moments { 3..6 } else { 0..3 }].to_vec())
            .fold(1.0f64, |m, (_, v)| m.max(v.abs()))
    };
    let (fs, ms) = (scale(false), scale(true));
    let mut worst = SectionsDifference {
        ratio: 0.0,
        x_m: expected.first().map_or(0.0, |s| s.x_m),
        component: "shear_z_n",
        difference: 0.0,
    };
    for (a, b) in expected.iter().zip(actual) {
        for (k, ((name, va), (_, vb))) in a.components().into_iter().zip(b.components()).enumerate()
        {
            let d = vb - va;
            let r = d.abs() / if k < 3 { fs } else { ms };
            if r.is_nan() || r > worst.ratio {
                worst = SectionsDifference {
                    ratio: r,
                    x_m: a.x_m,
                    component: name,
                    difference: d,
                };
            }
        }
    }
    Ok(worst)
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
    sectional_loads_about(model, mass, case, stations_x_m, &[axis_yz_m])
}

/// [`sectional_loads`] with a moment reference per station: `axes_yz_m[k] = [y, z]` of
/// station k (m), or one `[y, z]` for all (e.g. each cut's neutral axis,
/// [`super::neutral_axis::section_properties`]).
pub fn sectional_loads_about(
    model: &Model,
    mass: &MassModel,
    case: &LoadCase,
    stations_x_m: &[f64],
    axes_yz_m: &[[f64; 2]],
) -> Result<Vec<SectionLoads>, LoadsError> {
    if !(axes_yz_m.len() == 1 || axes_yz_m.len() == stations_x_m.len()) {
        return Err(LoadsError::Event(format!(
            "{} moment references for {} stations",
            axes_yz_m.len(),
            stations_x_m.len()
        )));
    }
    if let Some(a) = axes_yz_m
        .iter()
        .find(|a| !(a[0].is_finite() && a[1].is_finite()))
    {
        return Err(LoadsError::Event(format!(
            "moment reference {a:?} is not finite"
        )));
    }
    let axis = |k: usize| axes_yz_m[if axes_yz_m.len() == 1 { 0 } else { k }];
    let axis_yz_m = axes_yz_m[0];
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
            y_ref_m: axis_yz_m[0],
            z_ref_m: axis_yz_m[1],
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
        let [y_ref, z_ref] = axis(s);
        let c = Vector3::new(x, y_ref - axis_yz_m[0], z_ref - axis_yz_m[1]);
        let m = m0 - c.cross(&f);
        out[s] = SectionLoads {
            x_m: x,
            axial_n: f.x,
            shear_y_n: f.y,
            shear_z_n: f.z,
            torsion_nm: m.x,
            vertical_bending_nm: m.y,
            horizontal_bending_nm: m.z,
            y_ref_m: y_ref,
            z_ref_m: z_ref,
        };
    }
    Ok(out)
}

/// The sectional loads of several cases as CSV: a header row, then one row per case and
/// station: `case, name, time_s, x_m, axial_n, shear_y_n, shear_z_n, torsion_nm,
/// vertical_bending_nm, horizontal_bending_nm, y_ref_m, z_ref_m` (SI). Names are quoted.
pub fn write_sections_csv(
    rows: &[(&LoadCase, &[SectionLoads])],
    out: &mut impl Write,
) -> io::Result<()> {
    writeln!(
        out,
        "case,name,time_s,x_m,axial_n,shear_y_n,shear_z_n,torsion_nm,vertical_bending_nm,horizontal_bending_nm,y_ref_m,z_ref_m"
    )?;
    for (case, sections) in rows {
        let name = case.name.replace('"', "\"\"").replace('\n', " ");
        let t = case.time_s.map_or(String::new(), |t| format!("{t}"));
        for s in *sections {
            writeln!(
                out,
                "{},\"{name}\",{t},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{},{}",
                case.id,
                s.x_m,
                s.axial_n,
                s.shear_y_n,
                s.shear_z_n,
                s.torsion_nm,
                s.vertical_bending_nm,
                s.horizontal_bending_nm,
                s.y_ref_m,
                s.z_ref_m
            )?;
        }
    }
    Ok(())
}

/// One case of a sections file read back by [`read_sections_csv`].
#[derive(Debug, Clone, PartialEq)]
pub struct SectionsOfCase {
    /// Load case id.
    pub case: crate::model::Id,
    /// Its name.
    pub name: String,
    /// Its sectional loads, in the file's order.
    pub sections: Vec<SectionLoads>,
}

/// Splits one CSV line into fields: commas separate, a field in double quotes may hold
/// commas and doubled quotes. Returns (field, its 1-based column) pairs.
fn csv_fields(line: &str) -> Result<Vec<(String, usize)>, usize> {
    let mut out = Vec::new();
    let mut chars = line.char_indices().peekable();
    loop {
        let start = chars.peek().map_or(line.len(), |&(i, _)| i);
        let mut field = String::new();
        if chars.peek().map(|&(_, c)| c) == Some('"') {
            chars.next();
            loop {
                match chars.next() {
                    Some((_, '"')) if chars.peek().map(|&(_, c)| c) == Some('"') => {
                        chars.next();
                        field.push('"');
                    }
                    Some((_, '"')) => break,
                    Some((_, c)) => field.push(c),
                    None => return Err(start + 1),
                }
            }
            match chars.next() {
                None => {
                    out.push((field, start + 1));
                    return Ok(out);
                }
                Some((_, ',')) => out.push((field, start + 1)),
                Some((i, _)) => return Err(i + 1),
            }
        } else {
            loop {
                match chars.next() {
                    None => {
                        out.push((field, start + 1));
                        return Ok(out);
                    }
                    Some((_, ',')) => break,
                    Some((_, c)) => field.push(c),
                }
            }
            out.push((field, start + 1));
        }
    }
}

/// Reads a sections file as [`write_sections_csv`] writes it (`sections.csv` of a run).
/// Also returns whether the file has the `y_ref_m, z_ref_m` columns: files written
/// before they were added read with NaN references, and the caller must say where the
/// moments are taken. Errors name the file, line, column and field.
pub fn read_sections_csv(
    path: &std::path::Path,
) -> Result<(Vec<SectionsOfCase>, bool), LoadsError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| LoadsError::Deck(format!("{}: {e}", path.display())))?;
    let at = |line: usize, col: usize, what: &str| {
        LoadsError::Deck(format!("{}:{line}:{col}: {what}", path.display()))
    };
    let mut lines = text.lines().enumerate();
    let Some((_, header)) = lines.next() else {
        return Err(at(
            1,
            1,
            "empty file: expected the header of a sections file",
        ));
    };
    let names: Vec<String> = csv_fields(header)
        .map_err(|c| at(1, c, "unterminated quote"))?
        .into_iter()
        .map(|(f, _)| f.trim().to_string())
        .collect();
    const NEEDED: [&str; 10] = [
        "case",
        "name",
        "time_s",
        "x_m",
        "axial_n",
        "shear_y_n",
        "shear_z_n",
        "torsion_nm",
        "vertical_bending_nm",
        "horizontal_bending_nm",
    ];
    let mut index = [0usize; 12];
    for (k, want) in NEEDED.iter().chain(&["y_ref_m", "z_ref_m"]).enumerate() {
        match names.iter().position(|n| n == want) {
            Some(i) => index[k] = i,
            None if k >= 10 => index[k] = usize::MAX,
            None => {
                return Err(at(
                    1,
                    1,
                    &format!(
                        "the header has no column {want:?} (a sections file starts with \"case,name,time_s,x_m,...\")"
                    ),
                ));
            }
        }
    }
    let with_reference = index[10] != usize::MAX && index[11] != usize::MAX;
    let mut out: Vec<SectionsOfCase> = Vec::new();
    for (i, line) in lines {
        let n = i + 1;
        if line.trim().is_empty() {
            continue;
        }
        let fields = csv_fields(line).map_err(|c| at(n, c, "unterminated quote"))?;
        let get = |k: usize| -> Result<&(String, usize), LoadsError> {
            fields.get(index[k]).ok_or_else(|| {
                at(
                    n,
                    line.len() + 1,
                    &format!(
                        "the row has no field {:?} ({} fields)",
                        NEEDED.get(k).unwrap_or(&"y_ref_m/z_ref_m"),
                        fields.len()
                    ),
                )
            })
        };
        let number = |k: usize, name: &str| -> Result<f64, LoadsError> {
            let (f, col) = get(k)?;
            f.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    at(
                        n,
                        *col,
                        &format!(
                            "{name}: expected a finite number, found {}",
                            crate::source::quoted(f.as_bytes())
                        ),
                    )
                })
        };
        let (case_text, col) = get(0)?;
        let case: crate::model::Id = case_text.trim().parse().map_err(|_| {
            at(
                n,
                *col,
                &format!(
                    "case: expected a load case id, found {}",
                    crate::source::quoted(case_text.as_bytes())
                ),
            )
        })?;
        let name = get(1)?.0.clone();
        let v: Vec<f64> = (3..10)
            .map(|k| number(k, NEEDED[k]))
            .collect::<Result<_, _>>()?;
        let (y_ref_m, z_ref_m) = if with_reference {
            (number(10, "y_ref_m")?, number(11, "z_ref_m")?)
        } else {
            (f64::NAN, f64::NAN)
        };
        let loads = SectionLoads {
            x_m: v[0],
            axial_n: v[1],
            shear_y_n: v[2],
            shear_z_n: v[3],
            torsion_nm: v[4],
            vertical_bending_nm: v[5],
            horizontal_bending_nm: v[6],
            y_ref_m,
            z_ref_m,
        };
        match out.iter_mut().find(|c| c.case == case) {
            Some(c) => c.sections.push(loads),
            None => out.push(SectionsOfCase {
                case,
                name,
                sections: vec![loads],
            }),
        }
    }
    Ok((out, with_reference))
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

    #[test]
    fn a_sections_file_reads_back_and_names_its_bad_field() {
        let model = line_model();
        let case = LoadCase {
            id: 7,
            name: "a \"quoted\", name".into(),
            time_s: Some(2.5),
            gravity_model_m_s2: Vector3::zeros(),
            nodal: vec![NodalLoad {
                node: 5,
                force_model_n: Vector3::new(0.0, 0.0, 10.0),
                moment_model_nm: Vector3::new(0.0, 1.0, 0.0),
            }],
        };
        let s = sectional_loads(
            &model,
            &MassModel::default(),
            &case,
            &[1.0, 3.0],
            [0.0, 0.5],
        )
        .unwrap();
        let dir = std::env::temp_dir().join(format!("seaload-sections-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("s.csv");
        let mut csv = Vec::new();
        write_sections_csv(&[(&case, &s)], &mut csv).unwrap();
        std::fs::write(&path, &csv).unwrap();
        let (back, with_reference) = read_sections_csv(&path).unwrap();
        assert!(with_reference);
        assert_eq!(back.len(), 1);
        assert_eq!(back[0].case, 7);
        assert_eq!(back[0].name, case.name);
        assert_eq!(back[0].sections, s);
        let d = compare_sections(&s, &back[0].sections).unwrap();
        assert_eq!(d.ratio, 0.0);
        // a moment 1 % of the largest off: found, with its station and component
        let mut off = s.clone();
        off[1].vertical_bending_nm += 0.01 * s[0].vertical_bending_nm.abs();
        let d = compare_sections(&s, &off).unwrap();
        assert!((d.ratio - 0.01).abs() < 1e-12, "{d:?}");
        assert_eq!((d.x_m, d.component), (3.0, "vertical_bending_nm"));
        // a bad number names line and column
        let text = String::from_utf8(csv)
            .unwrap()
            .replacen("1.000000000e1", "ten", 1);
        std::fs::write(&path, text).unwrap();
        let e = read_sections_csv(&path).unwrap_err().to_string();
        assert!(
            e.contains("s.csv:2:") && e.contains("shear_z_n") && e.contains("\"ten\""),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_moment_reference_per_station_moves_the_moment_by_the_axial_force() {
        let model = line_model();
        let case = LoadCase {
            id: 1,
            name: "axial".into(),
            time_s: None,
            gravity_model_m_s2: Vector3::zeros(),
            nodal: vec![NodalLoad {
                node: 5,
                force_model_n: Vector3::new(100.0, 20.0, -30.0),
                moment_model_nm: Vector3::zeros(),
            }],
        };
        let mass = MassModel::default();
        let stations = [1.0, 2.5];
        let base = sectional_loads(&model, &mass, &case, &stations, [0.0, 0.0]).unwrap();
        let axes = [[0.0, 0.7], [-0.2, 1.5]];
        let about = sectional_loads_about(&model, &mass, &case, &stations, &axes).unwrap();
        for k in 0..2 {
            let (b, a) = (&base[k], &about[k]);
            let [y, z] = axes[k];
            // M(c') = M(c) − (c' − c) × F with c' − c = (0, y, z)
            let f = Vector3::new(b.axial_n, b.shear_y_n, b.shear_z_n);
            let m = Vector3::new(b.torsion_nm, b.vertical_bending_nm, b.horizontal_bending_nm)
                - Vector3::new(0.0, y, z).cross(&f);
            assert!((a.torsion_nm - m.x).abs() < 1e-9);
            assert!((a.vertical_bending_nm - m.y).abs() < 1e-9);
            assert!((a.horizontal_bending_nm - m.z).abs() < 1e-9);
            assert_eq!((a.y_ref_m, a.z_ref_m), (y, z));
        }
        assert!(sectional_loads_about(&model, &mass, &case, &stations, &axes[..0]).is_err());
    }
}
