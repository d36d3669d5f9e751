//! The mesh a BEM solve works on: hull panels, optional lid panels, and the
//! port/starboard symmetry.
//!
//! All coordinates are in the earth frame (m): z = 0 the calm water, z up, hull panels
//! at or below z = 0 with normals out of the body into the water (lib.rs conventions).
//! Lid panels lie on the interior waterplane, **on z = 0**, inside the waterline; either
//! orientation is accepted (the solver turns their normals down, into the interior fluid,
//! see [`crate::bem::assembly`]). A lid below z = 0 gets the jump term `½` and its
//! image close by; it is not validated: keep lids on z = 0.
//!
//! With [`Symmetry::PortStarboard`] the panels given are one half of the body, `y ≥ 0`;
//! the other half is their mirror image about the plane y = 0 ([`mirrored_y`]).

use nalgebra::Point3;

use crate::bem::panel::{Keep, Panel, PanelError};
use crate::hydromesh::HydroMesh;

/// A panel of a mesh that the solver cannot take.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{} panel {} (1-based): {fault}", if *lid { "lid" } else { "hull" }, index + 1)]
pub struct MeshPanelError {
    /// Index of the panel among the hull (or lid) panels, from 0.
    pub index: usize,
    /// Whether it is a lid panel.
    pub lid: bool,
    /// Why.
    #[source]
    pub fault: PanelFault,
}

/// What is wrong with a panel ([`MeshPanelError`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PanelFault {
    /// Not a triangle or a quadrilateral, or without area.
    #[error(transparent)]
    Shape(#[from] PanelError),
    /// A corner above the calm water z = 0 by more than [`ABOVE_WATER_TOLERANCE`] of the
    /// panel's radius beyond what flattening a warped quadrilateral moves it
    /// ([`Panel::warp`]): the body's wetted surface must lie at or below z = 0 (the free
    /// surface Green function sees a panel above the water as one crossing its own image,
    /// and the system turns singular).
    #[error(
        "its corner at ({:.4}, {:.4}, {:.4}) m is {:.3e} m above the calm water z = 0 (the wetted hull must lie at or below it){}",
        corner[0], corner[1], corner[2], corner[2],
        if *others == 0 { String::new() } else { format!("; {others} more panels reach above it") }
    )]
    AboveWater {
        /// The highest corner (m, earth frame).
        corner: [f64; 3],
        /// How many other panels reach above the water.
        others: usize,
    },
    /// The same panel as another one (the same corners, in either order): two equal rows
    /// make the system singular.
    #[error("it has the corners of {} panel {} (1-based), centroid ({:.4}, {:.4}, {:.4}) m: a panel is repeated", if *lid { "lid" } else { "hull" }, first + 1, centroid[0], centroid[1], centroid[2])]
    Duplicate {
        /// Index of the first panel with these corners, from 0.
        first: usize,
        /// Whether that one is a lid panel.
        lid: bool,
        /// Their centroid (m).
        centroid: [f64; 3],
    },
}

/// How far (as a fraction of its radius, centroid to farthest corner) a hull panel may
/// reach above z = 0 beyond its flattening ([`Panel::warp`]) before a solve refuses it.
pub const ABOVE_WATER_TOLERANCE: f64 = 1e-4;

/// A corner is on the waterline when its |z| is at most this fraction of its panel's
/// size: a warped quadrilateral with an edge or a corner on the waterline is then
/// flattened about it ([`Panel::new_keeping`]), so that it stays on z = 0.
pub const WATERLINE_TOLERANCE: f64 = 1e-6;

/// What of a quadrilateral lies on the waterline z = 0 ([`WATERLINE_TOLERANCE`] of its
/// size): an edge (two neighbouring corners) or a corner (one, or two opposite ones),
/// if any. Three or four corners on z = 0 make a panel lying in the waterplane, with
/// nothing to keep.
pub fn waterline_keep(corners: &[Point3<f64>]) -> Option<Keep> {
    if corners.len() != 4 {
        return None;
    }
    let mean = corners
        .iter()
        .map(|p| p.coords)
        .sum::<nalgebra::Vector3<f64>>()
        / 4.0;
    let size = corners
        .iter()
        .map(|p| (p.coords - mean).norm())
        .fold(0.0, f64::max);
    let on: Vec<bool> = corners
        .iter()
        .map(|p| p.z.abs() <= WATERLINE_TOLERANCE * size)
        .collect();
    let first = on.iter().position(|&b| b)?;
    match on.iter().filter(|&&b| b).count() {
        1 => Some(Keep::Corner(first)),
        // neighbours: their edge; opposite: one of them (the other stays with it)
        2 => Some(
            (0..4)
                .find(|&k| on[k] && on[(k + 1) % 4])
                .map_or(Keep::Corner(first), Keep::Edge),
        ),
        _ => None,
    }
}

/// The panels the solver cannot take ([`PanelFault::AboveWater`],
/// [`PanelFault::Duplicate`]): the first one found, hull panels first. Degenerate
/// panels cannot be built at all ([`PanelFault::Shape`]).
pub fn mesh_defects(mesh: &BemMesh) -> Result<(), MeshPanelError> {
    let above: Vec<(usize, Point3<f64>)> = mesh
        .hull
        .iter()
        .enumerate()
        .filter_map(|(i, p)| {
            let top = p
                .vertices()
                .iter()
                .copied()
                .max_by(|a, b| a.z.total_cmp(&b.z))?;
            (top.z > p.warp + ABOVE_WATER_TOLERANCE * p.radius).then_some((i, top))
        })
        .collect();
    if let Some(&(index, corner)) = above.first() {
        return Err(MeshPanelError {
            index,
            lid: false,
            fault: PanelFault::AboveWater {
                corner: corner.coords.into(),
                others: above.len() - 1,
            },
        });
    }
    duplicates(mesh)
}

fn duplicates(mesh: &BemMesh) -> Result<(), MeshPanelError> {
    let all: Vec<(usize, bool, &Panel)> = mesh
        .hull
        .iter()
        .enumerate()
        .map(|(i, p)| (i, false, p))
        .chain(mesh.lid.iter().enumerate().map(|(i, p)| (i, true, p)))
        .collect();
    let tol = 1e-9 * all.iter().map(|(_, _, p)| p.radius).fold(0.0, f64::max);
    if tol <= 0.0 {
        return Ok(());
    }
    let key = |p: &Point3<f64>| {
        (
            (p.x / tol).round() as i64,
            (p.y / tol).round() as i64,
            (p.z / tol).round() as i64,
        )
    };
    let mut seen: std::collections::HashMap<_, usize> = std::collections::HashMap::new();
    for (k, &(index, lid, p)) in all.iter().enumerate() {
        if let Some(&j) = seen.get(&key(&p.centroid)) {
            let (first, first_lid, q) = all[j];
            let same = q.vertex_count() == p.vertex_count()
                && p.vertices()
                    .iter()
                    .all(|v| q.vertices().iter().any(|w| (v - w).norm() <= 10.0 * tol));
            if same {
                return Err(MeshPanelError {
                    index,
                    lid,
                    fault: PanelFault::Duplicate {
                        first,
                        lid: first_lid,
                        centroid: p.centroid.coords.into(),
                    },
                });
            }
        } else {
            seen.insert(key(&p.centroid), k);
        }
    }
    Ok(())
}

/// Symmetry of the mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Symmetry {
    /// The panels are the whole body.
    None,
    /// The panels are the half `y ≥ 0`; the body is symmetric about y = 0.
    PortStarboard,
}

/// Hull and lid panels, with the symmetry that relates them to the whole body.
#[derive(Debug, Clone)]
pub struct BemMesh {
    /// Wetted hull panels (earth frame, m), normals into the water.
    pub hull: Vec<Panel>,
    /// Lid panels on the interior waterplane (z = 0, either orientation) for the removal
    /// of irregular frequencies; empty for none.
    pub lid: Vec<Panel>,
    /// Whether `hull` and `lid` are one half of a port/starboard symmetric body.
    pub symmetry: Symmetry,
}

impl BemMesh {
    /// The solver's mesh of a hydro mesh (earth frame): its wetted hull panels and, with
    /// `lid`, its lid panels put on z = 0 (where the solver's lid rows are exact, see
    /// [`crate::bem::assembly`]; their normals stay down). With `symmetry` and the rotation
    /// centre `center` on y = 0, a stored half stays a half and a whole mesh that is its
    /// own mirror image becomes one; otherwise the whole body. A warped hull
    /// quadrilateral with an edge or a corner on the waterline is flattened about it
    /// ([`waterline_keep`], [`Panel::new_keeping`]), so that the waterline stays on
    /// z = 0. Fails on a degenerate panel, a panel above the water or a repeated one
    /// ([`mesh_defects`]), naming it by its place in `mesh`.
    pub fn from_hydro_mesh(
        mesh: &HydroMesh,
        lid: bool,
        symmetry: bool,
        center: &Point3<f64>,
    ) -> Result<BemMesh, MeshPanelError> {
        let panels = |list: &[[u32; 4]], is_lid: bool| {
            list.iter()
                .enumerate()
                .map(|(index, p)| {
                    let mut c = mesh.corners(p);
                    if is_lid {
                        c.iter_mut().for_each(|x| x.z = 0.0);
                    }
                    let built = match waterline_keep(&c).filter(|_| !is_lid) {
                        Some(keep) => Panel::new_keeping(&c, keep),
                        None => Panel::new(&c),
                    };
                    built.map_err(|e| MeshPanelError {
                        index,
                        lid: is_lid,
                        fault: e.into(),
                    })
                })
                .collect::<Result<Vec<_>, _>>()
        };
        let m = BemMesh {
            hull: panels(&mesh.panels, false)?,
            lid: if lid {
                panels(&mesh.lid_panels, true)?
            } else {
                Vec::new()
            },
            symmetry: if mesh.symmetric_y {
                Symmetry::PortStarboard
            } else {
                Symmetry::None
            },
        };
        // named by their place in the file, before any change of symmetry
        mesh_defects(&m)?;
        let use_symmetry = symmetry && center.y == 0.0;
        Ok(match (mesh.symmetric_y, use_symmetry) {
            (true, true) | (false, false) => m,
            (true, false) => m.to_full(),
            (false, true) => {
                let scale = mesh
                    .vertices_earth
                    .iter()
                    .map(|p| p.coords.norm())
                    .fold(1.0, f64::max);
                m.detect_symmetry(1e-9 * scale)
            }
        })
    }

    /// A whole-body mesh without lid.
    pub fn new(hull: Vec<Panel>) -> Self {
        BemMesh {
            hull,
            lid: Vec::new(),
            symmetry: Symmetry::None,
        }
    }

    /// Number of hull panels of the whole body (both halves with symmetry).
    pub fn hull_panel_count(&self) -> usize {
        self.factor() * self.hull.len()
    }

    /// Number of unknowns of the whole body (hull + lid, both halves).
    pub fn unknowns(&self) -> usize {
        self.factor() * (self.hull.len() + self.lid.len())
    }

    fn factor(&self) -> usize {
        match self.symmetry {
            Symmetry::None => 1,
            Symmetry::PortStarboard => 2,
        }
    }

    /// The whole body's hull panels: the given ones, then (with symmetry) their mirror
    /// images in the same order.
    pub fn full_hull(&self) -> Vec<Panel> {
        full(&self.hull, self.symmetry)
    }

    /// The whole body's lid panels, ordered like [`BemMesh::full_hull`].
    pub fn full_lid(&self) -> Vec<Panel> {
        full(&self.lid, self.symmetry)
    }

    /// The same body as a whole mesh without symmetry (both halves explicit).
    pub fn to_full(&self) -> BemMesh {
        BemMesh {
            hull: self.full_hull(),
            lid: self.full_lid(),
            symmetry: Symmetry::None,
        }
    }

    /// Detect port/starboard symmetry of a whole mesh: if every panel with its centroid at
    /// `y < 0` is the mirror image of one at `y > 0` (vertices within `tol` m) and none has
    /// its centroid on y = 0, the half `y > 0` with [`Symmetry::PortStarboard`]; else the
    /// mesh unchanged. A mesh that already has a symmetry is returned as is.
    pub fn detect_symmetry(self, tol: f64) -> BemMesh {
        if self.symmetry != Symmetry::None {
            return self;
        }
        match (half_of(&self.hull, tol), half_of(&self.lid, tol)) {
            (Some(hull), Some(lid)) => BemMesh {
                hull,
                lid,
                symmetry: Symmetry::PortStarboard,
            },
            _ => self,
        }
    }
}

fn full(panels: &[Panel], symmetry: Symmetry) -> Vec<Panel> {
    let mut out = panels.to_vec();
    if symmetry == Symmetry::PortStarboard {
        out.extend(panels.iter().map(mirrored_y));
    }
    out
}

/// The mirror image of a panel about the plane y = 0: vertices `(x, −y, z)` in reverse
/// order, so that the image's normal is `(n_x, −n_y, n_z)`.
pub fn mirrored_y(panel: &Panel) -> Panel {
    let v: Vec<Point3<f64>> = panel
        .vertices()
        .iter()
        .rev()
        .map(|p| Point3::new(p.x, -p.y, p.z))
        .collect();
    Panel::new(&v).expect("the mirror image of a valid panel is valid")
}

fn half_of(panels: &[Panel], tol: f64) -> Option<Vec<Panel>> {
    let key = |p: &Point3<f64>| {
        (
            (p.x / tol).round() as i64,
            (p.y / tol).round() as i64,
            (p.z / tol).round() as i64,
        )
    };
    let mut positive = std::collections::HashMap::new();
    let mut half = Vec::new();
    let mut negatives = Vec::new();
    for p in panels {
        let y = p.centroid.y;
        if y.abs() <= tol {
            return None;
        }
        if y > 0.0 {
            positive.insert(key(&p.centroid), p);
            half.push(p.clone());
        } else {
            negatives.push(p);
        }
    }
    if negatives.len() != half.len() {
        return None;
    }
    for p in negatives {
        let m = mirrored_y(p);
        let other = positive.get(&key(&m.centroid))?;
        let ok = other.vertex_count() == m.vertex_count()
            && m.vertices()
                .iter()
                .all(|v| other.vertices().iter().any(|w| (v - w).norm() <= 2.0 * tol));
        if !ok {
            return None;
        }
    }
    Some(half)
}
