//! A hydro mesh made elsewhere (GDF, Nemoh, STL: [`super::read_mesh`]), in the earth
//! frame of the balanced position, checked against the FEM hull before it is used in
//! place of the section mesher's ([`check_user_mesh`]): a mesh that does not describe the
//! wetted FEM hull would give loads that are not the model's, with nothing to show it.
//!
//! The checks, each failure naming the panels (1-based, in file order) and their centres:
//!
//! - the panels are below the calm water (z ≤ 0 to 1e-6 of the hull's size) and not
//!   degenerate (area above 1e-12 of the largest panel's);
//! - every panel's centre lies on the FEM hull: its distance to the hull's surface is at
//!   most [`UserMeshOptions::max_offset_fraction`] of the panel's longest edge (a panel
//!   that bridges water, across a propeller aperture or above a bulb, is far from it);
//! - the normals point out of the ship: each panel's normal agrees (positive dot product)
//!   with that of the hull's triangle nearest to its centre, and the enclosed volume is
//!   positive;
//! - the volume and the waterplane area the panels close with the calm water are within
//!   [`UserMeshOptions::max_volume_error_rel`] of the FEM hull's at the same position.

use nalgebra::{Point3, Vector3};

use super::{HydroMesh, MeshError, MeshQuality, MeshResult};
use crate::hydrostatics::{FloatingPosition, Hydrostatics, TriSurface, hydrostatics_at};

/// The tolerances of [`check_user_mesh`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UserMeshOptions {
    /// Largest relative difference of the volume and of the waterplane area from the FEM
    /// hull's (default 0.01).
    pub max_volume_error_rel: f64,
    /// Largest distance of a panel's centre from the FEM hull, as a fraction of the
    /// panel's longest edge (default 0.25).
    pub max_offset_fraction: f64,
}

impl Default for UserMeshOptions {
    fn default() -> Self {
        UserMeshOptions {
            max_volume_error_rel: 0.01,
            max_offset_fraction: 0.25,
        }
    }
}

/// At most this many panels are named in a message.
const NAMED: usize = 8;

/// Checks `mesh` (earth frame of `position`) against the FEM hull `tri` (model frame) and
/// returns it with its figures, or says which panels fail which check.
pub fn check_user_mesh(
    tri: &TriSurface,
    position: &FloatingPosition,
    mesh: HydroMesh,
    options: &UserMeshOptions,
) -> Result<MeshResult, MeshError> {
    let bad = |reason: String| MeshError::UserMesh { reason };
    if !(options.max_volume_error_rel >= 0.0 && options.max_offset_fraction > 0.0) {
        return Err(MeshError::BadOption {
            what: "user mesh tolerances",
            reason: format!("{options:?}: must be positive"),
        });
    }
    if mesh.panels.is_empty() {
        return Err(bad("the mesh has no hull panels".into()));
    }
    if mesh
        .panels
        .iter()
        .chain(&mesh.lid_panels)
        .flatten()
        .any(|&i| i as usize >= mesh.vertices_earth.len())
    {
        return Err(bad("a panel names a vertex the mesh does not have".into()));
    }
    let mut pose = *position;
    if mesh.symmetric_y {
        if position.heel_rad.abs() > 1e-6 {
            return Err(bad(format!(
                "the mesh is a half (y ≥ 0, mirrored) but the ship floats with {:.3}° of heel: \
                 give the whole body",
                position.heel_rad.to_degrees()
            )));
        }
        pose.heel_rad = 0.0;
    }
    let hs = hydrostatics_at(tri, &pose, &Point3::origin());
    if hs.volume_m3 <= 0.0 {
        return Err(MeshError::NotFloating);
    }
    check_panels(tri, &pose, &mesh, &hs, options)?;
    let quality = MeshQuality::measure(&mesh, hs.volume_m3, hs.waterplane_area_m2);
    Ok(MeshResult {
        mesh,
        quality,
        position: pose,
    })
}

/// The checks of the module docs on `mesh` (earth frame of `pose`) against the FEM hull
/// `tri` (model frame) and its hydrostatics `hs` at `pose`: the ones every hydro mesh
/// passes before a solve, the section mesher's too ([`super::build_mesh`]). The volume
/// and waterplane are not compared when the hull is open below the water (its volume is
/// then not a body's).
pub(crate) fn check_panels(
    tri: &TriSurface,
    pose: &FloatingPosition,
    mesh: &HydroMesh,
    hs: &Hydrostatics,
    options: &UserMeshOptions,
) -> Result<(), MeshError> {
    let bad = |reason: String| MeshError::UserMesh { reason };
    let (zmin, zmax) = tri.z_range_model_m();
    let scale = tri.length_x_m().max(zmax - zmin).max(f64::MIN_POSITIVE);
    let sizes = mesh.panel_sizes_m();
    let largest_area = mesh
        .panels
        .iter()
        .map(|p| mesh.area_vector(p).norm())
        .fold(0.0, f64::max);
    let centre = |p: &[u32; 4]| {
        let c = mesh.corners(p);
        let sum = c.iter().fold(Vector3::zeros(), |a, q| a + q.coords);
        Point3::from(sum / c.len() as f64)
    };
    let name = |list: &[(usize, String)]| {
        let shown: Vec<String> = list
            .iter()
            .take(NAMED)
            .map(|(k, what)| format!("panel {} {what}", k + 1))
            .collect();
        format!(
            "{}{}",
            shown.join("; "),
            if list.len() > NAMED {
                format!("; and {} more", list.len() - NAMED)
            } else {
                String::new()
            }
        )
    };
    // earth frame; the station is the model x
    let at = |c: &Point3<f64>| format!("at ({:.3}, {:.3}, {:.3}) m", c.x, c.y, c.z);

    // above the water, degenerate
    let mut above = Vec::new();
    let mut degenerate = Vec::new();
    for (k, p) in mesh.panels.iter().enumerate() {
        let c = centre(p);
        let top = mesh.corners(p).iter().map(|q| q.z).fold(f64::MIN, f64::max);
        if !top.is_finite() || top > 1e-6 * scale {
            above.push((k, format!("{} reaches z = {top:.4} m", at(&c))));
        }
        let area = mesh.area_vector(p).norm();
        if area.is_nan() || area <= 1e-12 * largest_area {
            degenerate.push((k, at(&c)));
        }
    }
    if !above.is_empty() {
        return Err(bad(format!(
            "{} panels are above the calm water (the mesh must be the wetted hull, earth frame \
             of the balanced position): {}",
            above.len(),
            name(&above)
        )));
    }
    if !degenerate.is_empty() {
        return Err(bad(format!(
            "{} panels have no area: {}",
            degenerate.len(),
            name(&degenerate)
        )));
    }

    // on the hull, normals out
    let grid = TriangleGrid::new(tri, pose, sizes.iter().copied().fold(0.0, f64::max));
    let mut off = Vec::new();
    let mut inward = Vec::new();
    for (k, p) in mesh.panels.iter().enumerate() {
        let c = centre(p);
        let fit = panel_fit(
            &grid,
            &mesh.corners(p),
            &mesh.area_vector(p),
            options.max_offset_fraction,
        );
        match fit {
            Fit::On => {}
            Fit::Inward => inward.push((k, at(&c))),
            Fit::Off => {
                let d = grid.nearest_anywhere(&c);
                off.push((
                    k,
                    format!(
                        "{} (station x = {:.3} m) is {d:.3} m from the FEM hull ({:.3} of \
                         its size {:.3} m)",
                        at(&c),
                        pose.to_model(&c).x,
                        d / sizes[k],
                        sizes[k]
                    ),
                ));
            }
        }
    }
    if !off.is_empty() {
        return Err(bad(format!(
            "{} panels are off the FEM hull (more than {} of their size: across water, or not \
             this ship at this position): {}",
            off.len(),
            options.max_offset_fraction,
            name(&off)
        )));
    }
    if !inward.is_empty() {
        return Err(bad(format!(
            "{} panels have their normal into the ship (normals must point into the water): {}",
            inward.len(),
            name(&inward)
        )));
    }

    // volume and waterplane
    if hs.leak.is_some() {
        return Ok(());
    }
    let volume = mesh.volume_m3();
    let wpa = mesh.waterplane_area_m2();
    let volume_error = (volume - hs.volume_m3) / hs.volume_m3;
    let wpa_error = if hs.waterplane_area_m2 > 0.0 {
        (wpa - hs.waterplane_area_m2) / hs.waterplane_area_m2
    } else {
        0.0
    };
    let limit = options.max_volume_error_rel;
    if volume_error.is_nan() || volume_error.abs() > limit {
        return Err(bad(format!(
            "its volume, {volume:.4} m³, is {:+.2} % off the FEM hull's ({:.4} m³), more than \
             the {:.2} % accepted (hydro.max_volume_error)",
            100.0 * volume_error,
            hs.volume_m3,
            100.0 * limit
        )));
    }
    if wpa_error.is_nan() || wpa_error.abs() > limit {
        return Err(bad(format!(
            "its waterplane area, {wpa:.4} m², is {:+.2} % off the FEM hull's ({:.4} m²), more \
             than the {:.2} % accepted (hydro.max_volume_error)",
            100.0 * wpa_error,
            hs.waterplane_area_m2,
            100.0 * limit
        )));
    }
    Ok(())
}

/// How a panel stands against the FEM hull.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Fit {
    /// Its centre within the fraction of its longest edge of the hull, its normal on
    /// the side of the nearest hull triangle's.
    On,
    /// On the hull, its normal into the ship.
    Inward,
    /// Farther from the hull than that (across water, or not this hull).
    Off,
}

/// The check every hydro-mesh panel passes, for a panel of `corners` (earth frame, m)
/// with area vector `area`: the user's mesh and each strip of the section mesher's
/// ([`super::build_mesh`]) are held to the same rule.
pub(crate) fn panel_fit(
    grid: &TriangleGrid,
    corners: &[Point3<f64>],
    area: &Vector3<f64>,
    fraction: f64,
) -> Fit {
    let k = corners.len();
    let centre =
        Point3::from(corners.iter().fold(Vector3::zeros(), |s, q| s + q.coords) / k as f64);
    let size = (0..k)
        .map(|j| (corners[(j + 1) % k] - corners[j]).norm())
        .fold(0.0, f64::max);
    let limit = fraction * size;
    match grid.nearest(&centre, limit) {
        (d, Some(n)) if d <= limit => {
            if area.dot(&n) > 0.0 {
                Fit::On
            } else {
                Fit::Inward
            }
        }
        _ => Fit::Off,
    }
}

/// The FEM hull's triangles in the earth frame, binned in a uniform grid of cubes so that
/// the triangles near a point are found without looking at all of them.
pub(crate) struct TriangleGrid {
    triangles: Vec<[Point3<f64>; 3]>,
    origin: Point3<f64>,
    cell: f64,
    dims: [usize; 3],
    /// Triangle indices per cell, cells in x-major order.
    cells: Vec<Vec<u32>>,
}

impl TriangleGrid {
    /// Bins the triangles of `tri` at `pose` in cubes of side about `cell` (m).
    pub(crate) fn new(tri: &TriSurface, pose: &FloatingPosition, cell: f64) -> TriangleGrid {
        let triangles: Vec<[Point3<f64>; 3]> = tri
            .triangles
            .iter()
            .map(|t| t.map(|i| pose.to_earth(&tri.points_model[i as usize])))
            .collect();
        let mut lo = Point3::from(Vector3::repeat(f64::INFINITY));
        let mut hi = Point3::from(Vector3::repeat(f64::NEG_INFINITY));
        for t in &triangles {
            for p in t {
                lo = lo.inf(p);
                hi = hi.sup(p);
            }
        }
        let extent = (hi - lo).max().max(f64::MIN_POSITIVE);
        // no more than about 64 cells along the longest side, and none smaller than the
        // panels' size
        let cell = cell.max(extent / 64.0).max(f64::MIN_POSITIVE);
        let dims = [0, 1, 2].map(|a| (((hi[a] - lo[a]) / cell).floor() as usize + 1).max(1));
        let mut cells = vec![Vec::new(); dims[0] * dims[1] * dims[2]];
        let index =
            |v: f64, a: usize| (((v - lo[a]) / cell).floor().max(0.0) as usize).min(dims[a] - 1);
        for (k, t) in triangles.iter().enumerate() {
            let tlo = t[0].inf(&t[1]).inf(&t[2]);
            let thi = t[0].sup(&t[1]).sup(&t[2]);
            for i in index(tlo.x, 0)..=index(thi.x, 0) {
                for j in index(tlo.y, 1)..=index(thi.y, 1) {
                    for l in index(tlo.z, 2)..=index(thi.z, 2) {
                        cells[(i * dims[1] + j) * dims[2] + l].push(k as u32);
                    }
                }
            }
        }
        TriangleGrid {
            triangles,
            origin: lo,
            cell,
            dims,
            cells,
        }
    }

    /// The distance from `p` to the nearest triangle within `radius` (which must not
    /// exceed the cell size for the search to be complete) and that triangle's normal;
    /// `(∞, None)` when none is that near.
    pub(crate) fn nearest(&self, p: &Point3<f64>, radius: f64) -> (f64, Option<Vector3<f64>>) {
        let reach = (radius / self.cell).ceil().max(1.0) as isize;
        let at = |v: f64, a: usize| ((v - self.origin[a]) / self.cell).floor() as isize;
        let (ci, cj, cl) = (at(p.x, 0), at(p.y, 1), at(p.z, 2));
        let mut best = (f64::INFINITY, None);
        for i in ci - reach..=ci + reach {
            for j in cj - reach..=cj + reach {
                for l in cl - reach..=cl + reach {
                    if i < 0 || j < 0 || l < 0 {
                        continue;
                    }
                    let (i, j, l) = (i as usize, j as usize, l as usize);
                    if i >= self.dims[0] || j >= self.dims[1] || l >= self.dims[2] {
                        continue;
                    }
                    for &k in &self.cells[(i * self.dims[1] + j) * self.dims[2] + l] {
                        let t = &self.triangles[k as usize];
                        let d = (closest_on_triangle(p, t) - p).norm();
                        if d < best.0 {
                            best = (d, Some((t[1] - t[0]).cross(&(t[2] - t[0]))));
                        }
                    }
                }
            }
        }
        best
    }

    /// The distance from `p` to the nearest triangle, looking at all of them (for the
    /// messages of the few panels that fail).
    fn nearest_anywhere(&self, p: &Point3<f64>) -> f64 {
        self.triangles
            .iter()
            .map(|t| (closest_on_triangle(p, t) - p).norm())
            .fold(f64::INFINITY, f64::min)
    }
}

/// The point of triangle `t` nearest to `p` (by the Voronoi regions of its vertices,
/// edges and face).
fn closest_on_triangle(p: &Point3<f64>, t: &[Point3<f64>; 3]) -> Point3<f64> {
    let [a, b, c] = *t;
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = va + vb + vc;
    if denom == 0.0 {
        // a degenerate triangle: its nearest vertex
        return *[a, b, c]
            .iter()
            .min_by(|x, y| (*x - p).norm().total_cmp(&(*y - p).norm()))
            .unwrap_or(&a);
    }
    a + ab * (vb / denom) + ac * (vc / denom)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydromesh::{MeshOptions, PanelSize, build_mesh};

    fn barge() -> (TriSurface, FloatingPosition) {
        let model = crate::fixture::barge(&crate::fixture::BargeParams::default())
            .expect("barge")
            .model;
        let hull =
            crate::hull::extract_hull(&model, &crate::hull::HullOptions::default()).expect("hull");
        let surface = crate::hydrostatics::Surface::from_hull(&hull).expect("surface");
        let tri = TriSurface::new(&surface).expect("tri");
        (tri, FloatingPosition::level(3.0))
    }

    fn own_mesh(tri: &TriSurface, pos: &FloatingPosition) -> HydroMesh {
        build_mesh(
            tri,
            pos,
            &MeshOptions {
                size: PanelSize::Panels(400),
                lid: false,
                ..MeshOptions::default()
            },
        )
        .expect("mesh")
        .mesh
    }

    #[test]
    fn the_mesher_s_own_mesh_passes() {
        let (tri, pos) = barge();
        let mesh = own_mesh(&tri, &pos);
        let r = check_user_mesh(&tri, &pos, mesh.clone(), &UserMeshOptions::default())
            .expect("the mesher's mesh is on the hull");
        assert!(r.quality.volume_error_rel.abs() < 1e-9, "{:?}", r.quality);
        assert_eq!(r.mesh, mesh);
    }

    #[test]
    fn a_panel_bridging_water_is_named() {
        let (tri, pos) = barge();
        let mut mesh = own_mesh(&tri, &pos);
        // pull the vertices of one bottom panel 1.5 m below the keel: the panel now
        // hangs in the water
        let k = mesh
            .panels
            .iter()
            .position(|p| mesh.corners(p).iter().all(|q| q.z < -2.99))
            .expect("a bottom panel");
        let p = mesh.panels[k];
        let mut moved = mesh.clone();
        for &i in &p {
            let v = mesh.vertices_earth[i as usize];
            moved.vertices_earth.push(Point3::new(v.x, v.y, v.z - 1.5));
        }
        let n = mesh.vertices_earth.len() as u32;
        moved.panels[k] = [n, n + 1, n + 2, n + 3];
        mesh = moved;
        let e = check_user_mesh(&tri, &pos, mesh, &UserMeshOptions::default()).unwrap_err();
        let text = e.to_string();
        assert!(text.contains(&format!("panel {} at", k + 1)), "{text}");
        assert!(text.contains("off the FEM hull"), "{text}");
    }

    #[test]
    fn inward_normals_and_a_sunk_mesh_are_refused() {
        let (tri, pos) = barge();
        let mesh = own_mesh(&tri, &pos);
        let mut flipped = mesh.clone();
        for p in &mut flipped.panels {
            if HydroMesh::is_triangle(p) {
                p.swap(0, 1);
                p[3] = p[2];
            } else {
                p.reverse();
            }
        }
        let e = check_user_mesh(&tri, &pos, flipped, &UserMeshOptions::default()).unwrap_err();
        assert!(e.to_string().contains("normal into the ship"), "{e}");
        // the whole mesh 0.5 m lower: above the water nothing, but off the hull
        let mut sunk = mesh.clone();
        for v in &mut sunk.vertices_earth {
            v.z -= 0.5;
        }
        let e = check_user_mesh(&tri, &pos, sunk, &UserMeshOptions::default()).unwrap_err();
        assert!(e.to_string().contains("off the FEM hull"), "{e}");
        // the mesh of a lighter draft (2.7 m): below the water and within a quarter of a
        // panel of the hull, but 10 % of the volume short
        let light = own_mesh(&tri, &FloatingPosition::level(2.7));
        let e = check_user_mesh(&tri, &pos, light, &UserMeshOptions::default()).unwrap_err();
        assert!(e.to_string().contains("its volume"), "{e}");
        let mut above = mesh;
        let top = above.panels[0][0] as usize;
        above.vertices_earth[top].z = 0.4;
        let e = check_user_mesh(&tri, &pos, above, &UserMeshOptions::default()).unwrap_err();
        assert!(e.to_string().contains("above the calm water"), "{e}");
    }

    #[test]
    fn closest_points_on_a_triangle() {
        let t = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ];
        let near = |p: [f64; 3], expected: [f64; 3]| {
            let got = closest_on_triangle(&Point3::new(p[0], p[1], p[2]), &t);
            assert!(
                (got - Point3::from(expected)).norm() < 1e-15,
                "{p:?}: {got}"
            );
        };
        near([0.2, 0.2, 1.0], [0.2, 0.2, 0.0]); // the face
        near([-1.0, -1.0, 0.0], [0.0, 0.0, 0.0]); // a vertex
        near([2.0, -0.5, 0.0], [1.0, 0.0, 0.0]);
        near([0.5, -1.0, 3.0], [0.5, 0.0, 0.0]); // an edge
        near([1.0, 1.0, 0.0], [0.5, 0.5, 0.0]); // the hypotenuse
        near([-2.0, 0.5, -1.0], [0.0, 0.5, 0.0]);
    }
}
