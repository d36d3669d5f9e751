//! The hydrodynamic panel mesh: built from transverse sections of the hull at its floating
//! position, written to and read from the files of the BEM codes (WAMIT GDF, Nemoh, STL).
//!
//! [`build_mesh`] takes the triangulated hull surface ([`TriSurface`], model frame) and a
//! [`FloatingPosition`] and returns a [`HydroMesh`] **in the earth frame of that
//! position**: z = 0 on the calm water, x and y those of the model frame turned with the
//! ship (a level ship keeps its x and y). Units m.
//!
//! ## Method
//!
//! 1. **Extent.** The wetted surface is the hull clipped at earth z = 0; its model x range
//!    `[x_a, x_f]` bounds the stations.
//! 2. **Stations.** Transverse planes `x_model = c` (perpendicular to the ship's own axis,
//!    so an end wall or transom is one station even under trim). Trial sections at about
//!    `h / 4` spacing give the local rate of change D of the section shape (RMS distance
//!    between 13 corresponding points of neighbouring sections); the stations are placed
//!    at equal steps of `√(Δx² + D²)`: dense where the hull changes fast (bow, stern),
//!    `h` apart where it does not. Their number is `--sections` or
//!    `⌈total / h⌉ + 1`.
//! 3. **Sections.** Each plane cuts the surface's triangles (a vertex on the plane counts
//!    as aft of it, except at the forward end: so an end wall in the plane is cut along its
//!    boundary); the segments are chained through the triangle edges they cross, into
//!    polylines running counter-clockwise seen from +x. The wetted arc is the part below
//!    the calm water (and, for a half mesh, on the port side y ≥ 0): from the keel on the
//!    centreline (half) or the starboard waterline (full) to the port waterline. Its
//!    waterline end is interpolated on the cut where the earth depth is linear, so it lies
//!    on z = 0 under heel and trim too (snapped to 0 within 1e-10 of the hull's size).
//! 4. **Knuckles.** A vertex of the arc whose turning angle is at least the threshold
//!    (`knuckle_angle_deg`, default 5°) and at least twice that of one of its neighbours,
//!    or at least 4 × the threshold, is a knuckle (chine, skeg, bilge or flare knuckle,
//!    transom edge). Only the cut's crossings of FEM element edges count (not those of the
//!    diagonals a quadrilateral is split along): a smooth hull turns by about as much at
//!    each of them, a knuckle much more than its neighbours. A knuckle within h/5 along the
//!    arc of an end or of a stronger knuckle is dropped (a narrow flat keel closing towards
//!    the stem would otherwise leave a row of slivers). Knuckles and the arc's ends are
//!    kept exactly.
//! 5. **Resampling.** Each stretch between two kept points is divided into
//!    `max(1, ⌈length / h⌉)` equal arc-length steps along the cut polyline, so every
//!    mesh vertex lies on the FEM surface: the mesh is inscribed in the FEM hull, and on
//!    a convex hull its volume approaches the FEM hull's from below as h falls. With
//!    [`MeshOptions::smooth`] the steps are taken instead along a centripetal
//!    Catmull–Rom curve through the stretch's FEM-edge cut points (knuckles and ends
//!    kept exactly, a straight stretch stays straight). Off by default: the curve through
//!    the FEM nodes bulges outside the FEM facets, so the volume no longer converges to
//!    the FEM hull's (Wigley +3.4e-3 at 6000 panels, against −8.4e-4 without), though it
//!    comes nearer the smooth hull the FEM approximates (Wigley −1.9e-3 from 4/9 L B T,
//!    against −6.0e-3); the FEM hull is what seaload's hydrostatics and loads use. The
//!    figures are in `formats/mesh.md`.
//! 6. **Panels.** Neighbouring sections are joined strip by strip: their knuckles are
//!    paired (same turning sense, nearest in arc-length fraction within 0.2) and each
//!    pair is joined by a mesh line, so knuckle lines and the waterline are mesh lines.
//!    Between pairs the two polylines are zipped with quadrilaterals where both advance
//!    together and triangles where one has more points (where rows close at the bow and
//!    keel). A triangle is stored as a quadrilateral with its last corner repeated.
//! 7. **Ends.** An end section that encloses an area with the waterline (a transom, an end
//!    wall) is closed with a flat face: layers between the arc and its closing path
//!    (centreline and waterline for a half mesh, the waterline chord for a full one).
//! 8. **Lid** (option): panels on the waterplane at earth z = −`lid_depth` (default
//!    [`DEFAULT_LID_DEPTH_FRACTION`] × the panel size), between the chords of the
//!    sections at that depth (the chords end on the mesh's own section polylines, 5 % of
//!    the panel size inside the hull, so that the lid stays inside warped hull panels),
//!    normals down (−z, Capytaine's convention for lids), kept in
//!    [`HydroMesh::lid_panels`], apart from the hull panels.
//! 9. **Above the waterline** (option [`MeshOptions::above_waterline`]): after the
//!    wetted mesh is complete (so its panels and vertex ids do not change), each station's
//!    cut is followed from the wetted arc's waterline end up to the deck edge: the first
//!    cut vertex after which the section goes down or turns inboard at less than 45° to
//!    the horizontal (side meets weather deck), or the end of the cut when the shell has
//!    no deck; for a half mesh also the centreline. The dry arc is resampled like the
//!    wetted one (knuckles kept, steps of at most h) and neighbouring dry arcs are joined
//!    as in step 6, sharing the waterline vertices with the wetted panels; so the
//!    waterline stays a mesh line. The panels go to [`HydroMesh::dry_panels`], normals
//!    out. The deck itself is not meshed, nor the transom or end walls above the water,
//!    nor the hull forward or aft of the wetted extent (a bow or stern overhang).
//!
//! **Symmetry.** With [`Symmetry::Auto`] a hull whose cuts are their own mirror images
//! about y = 0 within 1e-6 of its size (every point's mirror image on the cut, on its own
//! piece or another: twin skegs) and whose heel is below 1e-6 rad is meshed on its port
//! half (y ≥ 0) at zero heel, [`HydroMesh::symmetric_y`] set; any other is meshed whole.
//!
//! **Panel size.** `h` from [`PanelSize`]: a number of panels N on the whole wetted
//! surface (`h = √(S / N)`, S the FEM hull's wetted area, then scaled once by
//! `√(made / N)` when the first mesh is more than 10 % off; a half mesh holds about N / 2),
//! a highest wave frequency ω (`h = λ / 8`, `λ = 2πg / ω²` in deep water; when an edge
//! across a strip or a transom comes out longer, a pass with h scaled down so that every panel
//! edge is at most λ / 8, up to four such passes), or a length.
//!
//! **Normals** point out of the body into the water: a panel's corners are ordered so
//! that its right-hand normal is outward (counter-clockwise seen from the fluid, WAMIT's
//! rule).
//!
//! **Sections in several pieces.** A cut may have other wetted pieces besides the main
//! arc (the deepest piece reaching the water): a bulb's loop ahead of the stem, the sole
//! piece under a propeller aperture, a skeg or a second hull. Each is resampled like the
//! main arc (a loop under water starts at its lowest point and closes on itself). Two
//! neighbouring stations are joined piece by piece when their pieces pair one to one
//! (each overlaps exactly one of the other station's, within 0.1 h, of the same kind) and
//! every panel of the strip lies on the FEM hull as the mesh check wants it (centre
//! within 0.25 of its size, normal out). Where they do not (a piece appears, vanishes,
//! splits or joins: the bulb's root, the aperture's ends), the strip is **the FEM shell
//! itself**: the hull's triangles clipped to the slab between the two stations, to the
//! calm water and (half mesh) to the port side, each one panel (a fan of quadrilaterals
//! where the clip leaves more corners; pieces under 1e-4 h² left out), with a
//! `shell_patch` warning naming the x ranges. An end station with other pieces (a bulb's
//! flat nose) is closed by the FEM faces in its plane. The lid and the panels above the
//! waterline follow the main arcs only.

mod build;
pub mod files;
mod section;
pub mod user;

use nalgebra::{Point3, Vector3};
use serde::Serialize;

use crate::hydrostatics::{FloatingPosition, TriSurface, hydrostatics_at};

pub use files::{MeshFileError, MeshFormat, read_mesh, write_mesh};
pub use user::{UserMeshOptions, check_user_mesh};

/// The lid's default depth below the calm water, as a fraction of the panel size.
pub const DEFAULT_LID_DEPTH_FRACTION: f64 = 0.02;

/// A hydrodynamic panel mesh in the earth frame of a floating position (m; z = 0 the calm
/// water).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HydroMesh {
    /// Vertex positions (m, earth frame).
    pub vertices_earth: Vec<Point3<f64>>,
    /// Hull panels below the waterline: four vertex indices, right-hand normal out of the
    /// body; a triangle repeats its third vertex as the fourth.
    pub panels: Vec<[u32; 4]>,
    /// Lid panels on the interior waterplane (irregular-frequency removal), normals down
    /// (−z); not part of the hull.
    pub lid_panels: Vec<[u32; 4]>,
    /// Hull panels above the waterline, from it up to the deck edge
    /// ([`MeshOptions::above_waterline`]), normals out; not part of the wetted hull (the
    /// volume, waterplane area and the files' main panels use [`HydroMesh::panels`] only).
    /// They share the waterline vertices with `panels`.
    pub dry_panels: Vec<[u32; 4]>,
    /// True when only the half y ≥ 0 is stored and the body is its mirror image about the
    /// plane y = 0 (GDF `ISY = 1`).
    pub symmetric_y: bool,
}

/// Geometry of the mesh: panel corners, area vectors, the volume and waterplane area of the
/// body the hull panels close with the calm water, and the mirrored whole body.
impl HydroMesh {
    /// True when the panel is a triangle (its third corner repeated as the fourth).
    pub fn is_triangle(p: &[u32; 4]) -> bool {
        p[2] == p[3]
    }

    /// Area vector of a panel (m², right-hand normal; a quadrilateral by its diagonals).
    pub fn area_vector(&self, p: &[u32; 4]) -> Vector3<f64> {
        build::area_vector(&self.vertices_earth, p)
    }

    /// The corners of a panel (3 or 4, m, earth frame).
    pub fn corners(&self, p: &[u32; 4]) -> Vec<Point3<f64>> {
        let k = if Self::is_triangle(p) { 3 } else { 4 };
        p[..k]
            .iter()
            .map(|&i| self.vertices_earth[i as usize])
            .collect()
    }

    /// The hull panels' triangles (a quadrilateral split in four about its corner mean),
    /// as corner triples (m, earth frame), outward.
    fn hull_triangles(&self) -> Vec<[Point3<f64>; 3]> {
        let mut t = Vec::with_capacity(self.panels.len() * 4);
        for p in &self.panels {
            let c = self.corners(p);
            if c.len() == 3 {
                t.push([c[0], c[1], c[2]]);
            } else {
                let m = Point3::from((c[0].coords + c[1].coords + c[2].coords + c[3].coords) / 4.0);
                for k in 0..4 {
                    t.push([c[k], c[(k + 1) % 4], m]);
                }
            }
        }
        t
    }

    /// Displaced volume (m³) of the whole body, `∫ z n_z dS` over the hull panels (the
    /// waterplane z = 0 and the symmetry plane add nothing); doubled for a half mesh.
    pub fn volume_m3(&self) -> f64 {
        let v: f64 = self
            .hull_triangles()
            .iter()
            .map(|[a, b, c]| {
                let n = 0.5 * (b - a).cross(&(c - a));
                n.z * (a.z + b.z + c.z) / 3.0
            })
            .sum();
        if self.symmetric_y { 2.0 * v } else { v }
    }

    /// Waterplane area (m²) of the whole body, `−∫ n_z dS` over the hull panels; doubled
    /// for a half mesh.
    pub fn waterplane_area_m2(&self) -> f64 {
        let a: f64 = self
            .hull_triangles()
            .iter()
            .map(|[a, b, c]| -0.5 * (b - a).cross(&(c - a)).z)
            .sum();
        if self.symmetric_y { 2.0 * a } else { a }
    }

    /// The whole body: a half mesh with its mirror image added (mirrored panels in reverse
    /// corner order, so their normals stay outward; vertices on y = 0 shared), otherwise
    /// a copy.
    pub fn full(&self) -> HydroMesh {
        if !self.symmetric_y {
            return self.clone();
        }
        let mut m = self.clone();
        m.symmetric_y = false;
        let scale = self
            .vertices_earth
            .iter()
            .map(|p| p.coords.norm())
            .fold(0.0, f64::max);
        let tol = 1e-12 * scale.max(1.0);
        let mirror: Vec<u32> = self
            .vertices_earth
            .iter()
            .enumerate()
            .map(|(i, p)| {
                if p.y.abs() <= tol {
                    i as u32
                } else {
                    m.vertices_earth.push(Point3::new(p.x, -p.y, p.z));
                    (m.vertices_earth.len() - 1) as u32
                }
            })
            .collect();
        let flip = |p: &[u32; 4]| -> [u32; 4] {
            let q = p.map(|i| mirror[i as usize]);
            if Self::is_triangle(p) {
                [q[0], q[2], q[1], q[1]]
            } else {
                [q[0], q[3], q[2], q[1]]
            }
        };
        let hull: Vec<[u32; 4]> = self.panels.iter().map(flip).collect();
        let lid: Vec<[u32; 4]> = self.lid_panels.iter().map(flip).collect();
        let dry: Vec<[u32; 4]> = self.dry_panels.iter().map(flip).collect();
        m.panels.extend(hull);
        m.lid_panels.extend(lid);
        m.dry_panels.extend(dry);
        m
    }

    /// Panel size (m): the longest edge of each hull panel.
    pub fn panel_sizes_m(&self) -> Vec<f64> {
        self.panels
            .iter()
            .map(|p| {
                let c = self.corners(p);
                (0..c.len())
                    .map(|k| (c[(k + 1) % c.len()] - c[k]).norm())
                    .fold(0.0, f64::max)
            })
            .collect()
    }

    /// Warp of each hull panel: the distance of a quadrilateral's corners from their mean
    /// plane (the plane through the corner mean, normal to the diagonals' cross product:
    /// all four are `|(p0 − p1 + p2 − p3)·n| / 4` from it) over its longest edge; 0 for a
    /// flat panel and a triangle.
    pub fn warps(&self) -> Vec<f64> {
        self.panels
            .iter()
            .map(|p| {
                if Self::is_triangle(p) {
                    return 0.0;
                }
                let c = self.corners(p);
                let a = self.area_vector(p);
                let longest = (0..4)
                    .map(|k| (c[(k + 1) % 4] - c[k]).norm())
                    .fold(0.0, f64::max);
                if a.norm() == 0.0 || longest == 0.0 {
                    return 0.0;
                }
                let d = (c[0] - c[1] + (c[2] - c[3])).dot(&a.normalize()).abs() / 4.0;
                d / longest
            })
            .collect()
    }

    /// Aspect ratio of each hull panel: longest edge over shortest edge.
    pub fn aspect_ratios(&self) -> Vec<f64> {
        self.panels
            .iter()
            .map(|p| {
                let c = self.corners(p);
                let e: Vec<f64> = (0..c.len())
                    .map(|k| (c[(k + 1) % c.len()] - c[k]).norm())
                    .collect();
                let lo = e.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = e.iter().copied().fold(0.0, f64::max);
                if lo > 0.0 { hi / lo } else { f64::INFINITY }
            })
            .collect()
    }
}

/// How the panel size is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PanelSize {
    /// About this many panels on the whole wetted surface (both sides).
    Panels(usize),
    /// The panel size that resolves waves up to this frequency (rad/s): λ_min / 8 with
    /// the deep-water wavelength `λ = 2πg/ω²`, g (m/s²).
    OmegaMax {
        /// Highest wave frequency (rad/s).
        omega_rad_s: f64,
        /// Acceleration of gravity (m/s²).
        g_m_s2: f64,
    },
    /// This panel size (m).
    Size(f64),
}

/// Whether a half mesh may be built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Symmetry {
    /// Half mesh when the hull is symmetric about y = 0 and the heel is zero.
    Auto,
    /// Always the whole body.
    None,
}

/// The most transverse sections a mesh may have ([`MeshOptions::sections`]): one every
/// 1e-4 of the hull's length, the floor the panel size has too (more had aborted in
/// an allocation of 19 GB at 1e8 sections).
pub const MAX_SECTIONS: usize = 10_000;

/// Options of [`build_mesh`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshOptions {
    /// Panel size rule (default 2000 panels).
    pub size: PanelSize,
    /// Number of stations (transverse sections), 2 … [`MAX_SECTIONS`]; `None`: from the
    /// panel size.
    pub sections: Option<usize>,
    /// Build the lid.
    pub lid: bool,
    /// Depth of the lid below the calm water (m); `None`: [`DEFAULT_LID_DEPTH_FRACTION`]
    /// × the panel size.
    pub lid_depth_m: Option<f64>,
    /// Knuckle threshold (degrees, > 0): see the module docs.
    pub knuckle_angle_deg: f64,
    /// Half mesh allowed?
    pub symmetry: Symmetry,
    /// Also mesh the hull above the waterline up to the deck edge, into
    /// [`HydroMesh::dry_panels`] (for later nonlinear use); the wetted panels are the
    /// same with or without it. Default off.
    pub above_waterline: bool,
    /// Resample each stretch between knuckles along a smooth curve through the cut's
    /// FEM-edge points instead of along the cut polyline (see the module docs). Default
    /// off.
    pub smooth: bool,
    /// Largest relative difference between the mesh's displaced volume and the FEM
    /// hull's at the same position that is accepted: a mesh further off is refused
    /// ([`MeshError::VolumeOff`]), since its forces would be off as much. Default 0.01;
    /// `f64::INFINITY` accepts any mesh (with a warning above 1 %). Not applied when the
    /// FEM hull is open below the water (its own volume is then not that of a body).
    pub max_volume_error_rel: f64,
}

/// Panels of a mesh at the least when its size comes from a frequency
/// ([`PanelSize::OmegaMax`]): the default resolution of `seaload run`, so that the hull's
/// shape is resolved whatever the frequency (λ/8 at 0.8 rad/s is 12 m: a frigate in 8
/// panels).
pub const MIN_PANELS_FOR_OMEGA: usize = 2000;

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            size: PanelSize::Panels(2000),
            sections: None,
            lid: false,
            lid_depth_m: None,
            knuckle_angle_deg: 5.0,
            symmetry: Symmetry::Auto,
            above_waterline: false,
            smooth: false,
            max_volume_error_rel: 0.01,
        }
    }
}

/// Why no mesh was built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// Nothing of the hull is below the calm water at this position.
    #[error("no part of the hull is below the calm water at this position")]
    NotFloating,
    /// The mesh's displaced volume is further from the FEM hull's than
    /// [`MeshOptions::max_volume_error_rel`].
    #[error(
        "the mesh's volume is {:+.2} % off the FEM hull's ({panels} panels), more than the {:.2} % accepted: \
         ask for more panels, or accept it (--max-volume-error, hydro.max_volume_error)",
        100.0 * error_rel,
        100.0 * limit
    )]
    VolumeOff {
        /// (mesh − hull) / hull volume.
        error_rel: f64,
        /// The limit.
        limit: f64,
        /// Hull panels of the mesh (whole body).
        panels: usize,
    },
    /// A mesh (made elsewhere, [`check_user_mesh`], or by the section mesher) fails a
    /// check against the FEM hull.
    #[error("the hydro mesh does not fit the FEM hull: {reason}")]
    UserMesh {
        /// Which check, which panels, where.
        reason: String,
    },
    /// An option out of range.
    #[error("{what}: {reason}")]
    BadOption {
        /// The option.
        what: &'static str,
        /// What is wrong.
        reason: String,
    },
}

/// The figures of a mesh against the FEM hull at the same waterline (SI units; whole
/// body figures also for a half mesh).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshQuality {
    /// Hull panels in the mesh (the stored half for a half mesh).
    pub panels: usize,
    /// Of which triangles.
    pub triangles: usize,
    /// Lid panels.
    pub lid_panels: usize,
    /// Panels above the waterline (0 unless [`MeshOptions::above_waterline`]).
    pub dry_panels: usize,
    /// Displaced volume of the mesh (m³).
    pub volume: f64,
    /// Displaced volume of the FEM hull at the same position (m³).
    pub hull_volume: f64,
    /// `(volume − hull_volume) / hull_volume`.
    pub volume_error_rel: f64,
    /// Waterplane area of the mesh (m²).
    pub waterplane_area: f64,
    /// Waterplane area of the FEM hull (m²).
    pub hull_waterplane_area: f64,
    /// `(waterplane_area − hull_waterplane_area) / hull_waterplane_area`.
    pub waterplane_area_error_rel: f64,
    /// The panel size aimed at (m).
    pub target_panel_size: f64,
    /// Longest panel edge (m).
    pub max_panel_size: f64,
    /// Largest aspect ratio (longest over shortest edge of a panel).
    pub aspect_ratio_max: f64,
    /// Mean aspect ratio.
    pub aspect_ratio_mean: f64,
    /// Largest warp of a hull panel (corner offset from its mean plane over its longest
    /// edge, see [`HydroMesh::warps`]).
    pub warp_max: f64,
    /// Transverse sections used.
    pub sections: usize,
    /// Knuckle points kept (summed over the sections).
    pub knuckles: usize,
    /// True for a half mesh (symmetric about y = 0).
    pub symmetric: bool,
    /// Depth of the lid below the calm water (m), when there is one.
    pub lid_depth: Option<f64>,
    /// Things worth the user's attention.
    pub warnings: Vec<MeshWarning>,
}

/// What the mesher warns of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MeshWarningKind {
    /// A station has no wetted section: skipped.
    MissingSection,
    /// Where the pieces of neighbouring sections could not be joined one to one (a bulb,
    /// an aperture), the FEM shell itself was used as panels.
    ShellPatch,
    /// The largest panel is above λ_min/8.
    PanelSize,
    /// The mesh's volume is more than 1 % off the FEM hull's.
    VolumeError,
    /// Too few panels for a hydrodynamic solution.
    FewPanels,
    /// The FEM hull is open below the water.
    OpenBelowWater,
}

impl MeshWarningKind {
    /// The name used in JSON output (`volume_error`, ...).
    pub fn name(self) -> &'static str {
        match self {
            MeshWarningKind::MissingSection => "missing_section",
            MeshWarningKind::ShellPatch => "shell_patch",
            MeshWarningKind::PanelSize => "panel_size",
            MeshWarningKind::VolumeError => "volume_error",
            MeshWarningKind::FewPanels => "few_panels",
            MeshWarningKind::OpenBelowWater => "open_below_water",
        }
    }
}

/// A warning of the mesher: its kind, the FEM elements it is about, a sentence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshWarning {
    /// What it is.
    pub kind: MeshWarningKind,
    /// FEM elements concerned (may be empty).
    pub element_ids: Vec<crate::model::Id>,
    /// A sentence for the user.
    pub message: String,
}

impl MeshWarning {
    /// A warning without elements.
    pub fn new(kind: MeshWarningKind, message: String) -> MeshWarning {
        MeshWarning {
            kind,
            element_ids: Vec::new(),
            message,
        }
    }
}

impl std::fmt::Display for MeshWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// A mesh and its figures.
#[derive(Debug, Clone)]
pub struct MeshResult {
    /// The mesh (earth frame of `position`).
    pub mesh: HydroMesh,
    /// Its figures.
    pub quality: MeshQuality,
    /// The position the mesh was built at (the given one, with the heel set to zero for
    /// a half mesh).
    pub position: FloatingPosition,
}

/// Builds the hydro mesh of `tri` (the hull surface, model frame) at `position` (see the
/// module docs).
pub fn build_mesh(
    tri: &TriSurface,
    position: &FloatingPosition,
    options: &MeshOptions,
) -> Result<MeshResult, MeshError> {
    if options.max_volume_error_rel.is_nan() || options.max_volume_error_rel < 0.0 {
        return Err(MeshError::BadOption {
            what: "largest volume error",
            reason: format!(
                "{}: must be zero or positive (relative)",
                options.max_volume_error_rel
            ),
        });
    }
    if !(options.knuckle_angle_deg > 0.0 && options.knuckle_angle_deg < 90.0) {
        return Err(MeshError::BadOption {
            what: "knuckle angle",
            reason: format!(
                "{} degrees: must be above 0 and below 90",
                options.knuckle_angle_deg
            ),
        });
    }
    if options.sections.is_some_and(|n| n < 2) {
        return Err(MeshError::BadOption {
            what: "sections",
            reason: "at least 2".into(),
        });
    }
    if let Some(n) = options.sections.filter(|&n| n > MAX_SECTIONS) {
        // a section every 1e-4 of the length at most, as the panel size's floor
        return Err(MeshError::BadOption {
            what: "sections",
            reason: format!("{n}: at most {MAX_SECTIONS}"),
        });
    }
    let slicer = section::Slicer::new(tri);
    let (x0, x1) = slicer.x_range;
    let probe: Vec<f64> = (1..24).map(|k| x0 + (x1 - x0) * k as f64 / 24.0).collect();
    let half = options.symmetry == Symmetry::Auto
        && position.heel_rad.abs() < 1e-6
        && slicer.mirror_symmetric(&probe);
    let mut pose = *position;
    if half {
        pose.heel_rad = 0.0;
    }
    let hs = hydrostatics_at(tri, &pose, &Point3::origin());
    if hs.volume_m3 <= 0.0 {
        return Err(MeshError::NotFloating);
    }
    let h = match options.size {
        PanelSize::Panels(n) if n > 0 => (hs.wetted_area_m2 / n as f64).sqrt(),
        PanelSize::OmegaMax {
            omega_rad_s,
            g_m_s2,
        } if omega_rad_s > 0.0 && g_m_s2 > 0.0 => {
            // λ/8, and no coarser than MIN_PANELS_FOR_OMEGA panels
            let eighth = 2.0 * std::f64::consts::PI * g_m_s2 / (omega_rad_s * omega_rad_s) / 8.0;
            eighth.min((hs.wetted_area_m2 / MIN_PANELS_FOR_OMEGA as f64).sqrt())
        }
        PanelSize::Size(h) if h > 0.0 && h.is_finite() => h,
        other => {
            return Err(MeshError::BadOption {
                what: "panel size",
                reason: format!("{other:?}: must be positive"),
            });
        }
    };
    if h < 1e-4 * slicer.scale {
        return Err(MeshError::BadOption {
            what: "panel size",
            reason: format!(
                "{h:.3e} m is below 1e-4 of the hull's size ({:.3} m): too many panels",
                slicer.scale
            ),
        });
    }
    let lid_depth = options
        .lid_depth_m
        .unwrap_or(DEFAULT_LID_DEPTH_FRACTION * h);
    if options.lid && !(lid_depth > 0.0 && lid_depth.is_finite()) {
        return Err(MeshError::BadOption {
            what: "lid depth",
            reason: format!("{lid_depth} m: must be positive"),
        });
    }
    let mut built = build::build(tri, &pose, half, h, options, lid_depth)?;
    let mut h = h;
    if let PanelSize::Panels(n) = options.size {
        // rows rounded up and rows closing make more panels than S / h²: one more pass
        // with the size scaled by the square root of the excess. Panels from the FEM
        // shell (FEM-sized, whatever h) are left out of the count, with their share of
        // the area: coarsening the rest for them would only make it less accurate
        let sym = if half { 2 } else { 1 };
        let made =
            (built.mesh.panels.len() - built.patch_panels.min(built.mesh.panels.len())) * sym;
        let share = 1.0 - (sym as f64 * built.patch_area_m2 / hs.wetted_area_m2).clamp(0.0, 1.0);
        let ratio = made as f64 / (n as f64 * share).max(1.0);
        if !(0.9..=1.1).contains(&ratio) {
            h *= ratio.sqrt();
            let lid_depth = options
                .lid_depth_m
                .unwrap_or(DEFAULT_LID_DEPTH_FRACTION * h);
            built = build::build(tri, &pose, half, h, options, lid_depth)?;
        }
    }
    let rule = h;
    if let PanelSize::OmegaMax { .. } = options.size {
        // the λ/8 rule holds for every panel: edges across a strip where rows move, or
        // along a transom's closing path, can be longer than h (by up to 40 %), so up to
        // four more passes with h scaled down by the excess
        for _ in 0..4 {
            let longest = built.mesh.panel_sizes_m().into_iter().fold(0.0, f64::max);
            if longest <= rule {
                break;
            }
            h *= 0.95 * rule / longest;
            let lid_depth = options
                .lid_depth_m
                .unwrap_or(DEFAULT_LID_DEPTH_FRACTION * h);
            built = build::build(tri, &pose, half, h, options, lid_depth)?;
        }
    }
    let lid_depth = options
        .lid_depth_m
        .unwrap_or(DEFAULT_LID_DEPTH_FRACTION * h);
    let mesh = built.mesh;
    let volume = mesh.volume_m3();
    let sizes = mesh.panel_sizes_m();
    let mut warnings = built.warnings;
    let max_size = sizes.iter().copied().fold(0.0, f64::max);
    if let PanelSize::OmegaMax { .. } = options.size
        && max_size > rule
    {
        warnings.push(MeshWarning::new(
            MeshWarningKind::PanelSize,
            format!("the largest panel ({max_size:.3} m) is above λ_min/8 = {rule:.3} m"),
        ));
    }
    let volume_error = (volume - hs.volume_m3) / hs.volume_m3;
    let limit = options.max_volume_error_rel;
    if hs.leak.is_none() && (volume_error.is_nan() || volume_error.abs() > limit) {
        return Err(MeshError::VolumeOff {
            error_rel: volume_error,
            limit,
            panels: mesh.panels.len() * if half { 2 } else { 1 },
        });
    }
    // the checks every hydro mesh passes (no panel off the hull or into it, waterplane):
    // a wrong mesh stops here rather than giving loads that are not the model's
    user::check_panels(
        tri,
        &pose,
        &mesh,
        &hs,
        &UserMeshOptions {
            max_volume_error_rel: limit,
            ..UserMeshOptions::default()
        },
    )?;
    if volume_error.abs() > 0.01 {
        warnings.push(MeshWarning::new(
            MeshWarningKind::VolumeError,
            format!(
                "the mesh's volume is {:+.2} % off the FEM hull's: the panels are too large for \
             this hull (ask for more panels)",
                100.0 * volume_error
            ),
        ));
    }
    if mesh.panels.len() * if half { 2 } else { 1 } < 100 {
        warnings.push(MeshWarning::new(
            MeshWarningKind::FewPanels,
            format!(
                "only {} panels: too few for a hydrodynamic solution",
                mesh.panels.len() * if half { 2 } else { 1 }
            ),
        ));
    }
    if let Some(leak) = hs.leak {
        warnings.push(MeshWarning {
            kind: MeshWarningKind::OpenBelowWater,
            element_ids: vec![leak.element],
            message: format!(
                "the FEM hull is open below the water ({} edges, down to {:.3} m, element {}): \
             its volume is not that of a closed body",
                leak.edges, leak.depth_m, leak.element
            ),
        });
    }
    let quality = MeshQuality {
        target_panel_size: if let PanelSize::OmegaMax { .. } = options.size {
            rule
        } else {
            h
        },
        sections: built.sections,
        knuckles: built.knuckles,
        symmetric: half,
        lid_depth: options.lid.then_some(lid_depth),
        warnings,
        ..MeshQuality::measure(&mesh, hs.volume_m3, hs.waterplane_area_m2)
    };
    Ok(MeshResult {
        mesh,
        quality,
        position: pose,
    })
}

impl MeshQuality {
    /// The figures of `mesh` against a hull of volume `hull_volume` (m³) and waterplane
    /// area `hull_waterplane_area` (m²) at the same position; the target panel size is
    /// the largest panel's, no sections, knuckles, lid depth or warnings.
    pub fn measure(mesh: &HydroMesh, hull_volume: f64, hull_waterplane_area: f64) -> MeshQuality {
        let volume = mesh.volume_m3();
        let wpa = mesh.waterplane_area_m2();
        let ar = mesh.aspect_ratios();
        let max_size = mesh.panel_sizes_m().into_iter().fold(0.0, f64::max);
        MeshQuality {
            panels: mesh.panels.len(),
            triangles: mesh
                .panels
                .iter()
                .filter(|p| HydroMesh::is_triangle(p))
                .count(),
            lid_panels: mesh.lid_panels.len(),
            dry_panels: mesh.dry_panels.len(),
            volume,
            hull_volume,
            volume_error_rel: (volume - hull_volume) / hull_volume,
            waterplane_area: wpa,
            hull_waterplane_area,
            waterplane_area_error_rel: if hull_waterplane_area > 0.0 {
                (wpa - hull_waterplane_area) / hull_waterplane_area
            } else {
                0.0
            },
            target_panel_size: max_size,
            max_panel_size: max_size,
            aspect_ratio_max: ar.iter().copied().fold(0.0, f64::max),
            aspect_ratio_mean: if ar.is_empty() {
                0.0
            } else {
                ar.iter().sum::<f64>() / ar.len() as f64
            },
            warp_max: mesh.warps().into_iter().fold(0.0, f64::max),
            sections: 0,
            knuckles: 0,
            symmetric: mesh.symmetric_y,
            lid_depth: None,
            warnings: Vec::new(),
        }
    }

    /// A readable table of the figures.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let mut row = |k: &str, v: String| s.push_str(&format!("  {k:<26} {v}\n"));
        row(
            "panels",
            format!("{} ({} triangles)", self.panels, self.triangles),
        );
        row("lid panels", self.lid_panels.to_string());
        if self.dry_panels > 0 {
            row("panels above waterline", self.dry_panels.to_string());
        }
        row(
            "volume",
            format!(
                "{:.4} m3 (FEM hull {:.4} m3, error {:+.3e})",
                self.volume, self.hull_volume, self.volume_error_rel
            ),
        );
        row(
            "waterplane area",
            format!(
                "{:.4} m2 (FEM hull {:.4} m2, error {:+.3e})",
                self.waterplane_area, self.hull_waterplane_area, self.waterplane_area_error_rel
            ),
        );
        row(
            "panel size",
            format!(
                "max {:.4} m (target {:.4} m)",
                self.max_panel_size, self.target_panel_size
            ),
        );
        row(
            "aspect ratio",
            format!(
                "max {:.2}, mean {:.2}",
                self.aspect_ratio_max, self.aspect_ratio_mean
            ),
        );
        row(
            "warp",
            format!("max {:.2e} of the longest edge", self.warp_max),
        );
        row("sections", self.sections.to_string());
        row("knuckle points", self.knuckles.to_string());
        row(
            "symmetry",
            if self.symmetric {
                "half mesh, mirror about y = 0".into()
            } else {
                "whole body".into()
            },
        );
        if let Some(d) = self.lid_depth {
            row("lid depth", format!("{d:.4} m below the calm water"));
        }
        s
    }
}
