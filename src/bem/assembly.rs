//! Influence matrices of the source formulation (DESIGN.md §5).
//!
//! Collocation at the panel centroids `x_a`, constant source strength `σ_b` on panel `b`:
//!
//! ```text
//! φ(x_a)     = Σ_b S_ab σ_b,   S_ab = ∫_b G(x_a, ξ) dS,
//! ∂φ/∂n(x_a) = Σ_b K_ab σ_b,   K_ab = ½ δ_ab + n_a · ∇ₓ ∫_b G(x_a, ξ) dS,
//! G = −(1/4π) [ 1/r + s_i/r₁ + G_w ],
//! ```
//!
//! the `½` being the jump of the normal derivative of a source sheet seen from the side the
//! normal points to (the fluid): the Rankine routine returns the principal value 0 on the
//! panel itself and `n·∇∫1/r → −2π` from the fluid side, `−(1/4π)(−2π) = ½`. The image
//! sign `s_i` is +1 with a free surface at finite frequency and at ω → 0, −1 at ω = ∞.
//!
//! **Lid rows** (irregular frequencies; Kleinman's extended boundary condition in the
//! form Capytaine uses): lid panels on the interior waterplane z = 0 carry sources like
//! the hull, and their rows impose `∂φ/∂n = 0` on the lid, seen from the only side there
//! is, the interior fluid below it. [`Geometry::new`] turns lid normals down (−z), so that
//! the limit is again taken on the side the normal points to. A source panel on z = 0
//! coincides with its own `1/r₁` image: the image doubles the jump, and the diagonal term
//! is `1` instead of `½` ([`jump_term`]; the principal values of both Rankine parts vanish
//! on the flat panel, and the wave part's vertical gradient `≈ 2k/r` is integrable, no
//! jump). With `1/r` and `1/r₁` summed, `∂φ/∂z(0⁻) = −σ + kφ` on the lid, so these rows
//! make the interior problem the mixed Dirichlet–Neumann one, which has no eigenvalues:
//! the irregular frequencies are gone. (The earlier `½` with the lid normal up imposed
//! `∂φ/∂z = 3kφ` instead, an interior free surface with `3k`: it moved the irregular
//! frequencies down by √3 rather than removing them: the frigate's B33 at 1 rad/s was 30 %
//! off.) At ω = ∞ (`s_i = −1`) a source on z = 0 induces nothing; the diagonal `1` keeps
//! those rows regular and the lid sources do not enter the hull's potential.
//!
//! - **Rankine parts** (`1/r`, `1/r₁`): exact over near panels, multipole far away
//!   ([`crate::bem::green::rankine`]). They do not depend on ω: [`RankineCache`] holds
//!   `n_a·∇∫(1/r + 1/r₁)` for every pair in f64 (8·N² bytes, and as much again for the
//!   mirrored sources with symmetry, which has N/2 unknowns per system: 4·N² in all) and
//!   the projections of `∫(1/r + 1/r₁)` on the force weights; `S` itself is never stored.
//! - **Wave part**: one-point rule at the source centroid, one evaluation per unordered
//!   pair (`G_w` is symmetric in its two points, the horizontal part of its gradient
//!   changes sign), and per mirrored pair with symmetry. Near the free surface the
//!   logarithm of `G_w` is integrated over the panel ([`crate::bem::kernel`]).
//! - **Symmetry** about y = 0: for sources on the half `y ≥ 0` and their mirror images
//!   `b'`, the symmetric (`s = +1`) and antisymmetric (`s = −1`) systems are
//!   `K^s_ab = K_ab + s K_ab'`, `S^s_ab = S_ab + s S_ab'` for `a, b` in the half.
//! - **Forces without S**: the radiation and diffraction forces need only
//!   `∫ φ n_m dS = Σ_a W_am φ_a = Σ_b Y_bm σ_b` with the weights `W_am = A_a n_m(a)` (hull
//!   panels; 0 on the lid) and `Y = Sᵀ W`, accumulated during the assembly (N × 6 numbers).
//!
//! Memory, N unknowns (hull + lid) of the whole body: the complex f64 system matrix,
//! 16·N² bytes (two systems of (N/2)² with symmetry: 8·N²), factorised in place; the
//! mixed-precision solve adds one complex f32 copy (8·N², 2·N² with symmetry: the two
//! systems take it in turn); the Rankine cache is 8·N² (4·N²). In all at most 32·N² bytes
//! without symmetry, 14·N² with; the matrices are allocated once per solve and the matrix
//! `S` is never formed.

use faer::Mat;
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;
use std::f64::consts::PI;

use crate::bem::green::rankine::{RankineOptions, rankine_panel_image_with, rankine_panel_with};
use crate::bem::kernel::{C64, WaveGreen, surface_log_at, surface_log_integral};
use crate::bem::mesh::{BemMesh, Symmetry, mirrored_y};
use crate::bem::panel::Panel;

/// Panels of one solve: the (half) mesh, hull first then lid, their mirror images with
/// symmetry, and the force weights.
#[derive(Debug, Clone)]
pub struct Geometry {
    /// Hull then lid panels (the half `y ≥ 0` with symmetry).
    pub panels: Vec<Panel>,
    /// Mirror images about y = 0 of `panels` (empty without symmetry).
    pub mirrors: Vec<Panel>,
    /// Number of hull panels at the start of `panels`.
    pub n_hull: usize,
    /// Generalised normals `[n, (x − c) × n]` of the six rigid-body modes at each centroid
    /// (zero on the lid), about the rotation centre `c` (m for the rotations).
    pub modes: Vec<[f64; 6]>,
    /// `W_am = A_a n_m(a)` (m², m³ for rotations).
    pub weights: Vec<[f64; 6]>,
    /// Options of the Rankine integrals.
    pub rankine: RankineOptions,
}

impl Geometry {
    /// Geometry of a mesh with the modes about `rotation_center` (earth frame, m).
    pub fn new(mesh: &BemMesh, rotation_center: Point3<f64>, rankine: RankineOptions) -> Self {
        let mut panels = mesh.hull.clone();
        // lid normals down, into the interior fluid below the lid, whichever way the
        // mesh gives them (see the module docs: the lid rows are limits from below)
        panels.extend(mesh.lid.iter().map(|p| {
            if p.normal.z > 0.0 {
                reversed(p)
            } else {
                p.clone()
            }
        }));
        let mirrors = if mesh.symmetry == Symmetry::PortStarboard {
            panels.iter().map(mirrored_y).collect()
        } else {
            Vec::new()
        };
        let n_hull = mesh.hull.len();
        let modes: Vec<[f64; 6]> = panels
            .iter()
            .enumerate()
            .map(|(i, p)| {
                if i < n_hull {
                    mode_normals(p.centroid, p.normal, rotation_center)
                } else {
                    [0.0; 6]
                }
            })
            .collect();
        let weights = panels
            .iter()
            .zip(&modes)
            .map(|(p, m)| m.map(|v| v * p.area))
            .collect();
        Geometry {
            panels,
            mirrors,
            n_hull,
            modes,
            weights,
            rankine,
        }
    }

    /// Number of unknowns per system.
    pub fn len(&self) -> usize {
        self.panels.len()
    }

    /// True without panels.
    pub fn is_empty(&self) -> bool {
        self.panels.is_empty()
    }

    /// With port/starboard symmetry.
    pub fn symmetric(&self) -> bool {
        !self.mirrors.is_empty()
    }

    /// The signs of the systems: `[+1]`, or `[+1, −1]` with symmetry.
    pub fn signs(&self) -> Vec<f64> {
        if self.symmetric() {
            vec![1.0, -1.0]
        } else {
            vec![1.0]
        }
    }
}

/// The same panel with its vertices in reverse order (normal turned over).
fn reversed(panel: &Panel) -> Panel {
    let v: Vec<Point3<f64>> = panel.vertices().iter().rev().copied().collect();
    Panel::new(&v).expect("a valid panel reversed is valid")
}

/// The jump term on the diagonal of `K` for collocation on panel `p`: `½` for a panel
/// below the free surface (the limit from the side its normal points to), `1` for a
/// panel lying on z = 0, whose `1/r₁` image coincides with it and doubles the jump
/// (normal pointing down into the fluid; see the module docs).
pub fn jump_term(p: &Panel) -> f64 {
    if on_free_surface(p) { 1.0 } else { 0.5 }
}

/// Whether a panel lies in the plane z = 0 (within 10⁻⁹ of its radius).
pub fn on_free_surface(p: &Panel) -> bool {
    let tol = 1e-9 * p.radius;
    p.centroid.z.abs() <= tol && p.normal.z.abs() >= 1.0 - 1e-9
}

/// `[n, (x − c) × n]`: the normal velocity on a point `x` with normal `n` of a unit motion
/// in surge, sway, heave, roll, pitch, yaw about `c`.
pub fn mode_normals(x: Point3<f64>, n: Vector3<f64>, c: Point3<f64>) -> [f64; 6] {
    let r = (x - c).cross(&n);
    [n.x, n.y, n.z, r.x, r.y, r.z]
}

/// The ω-independent Rankine data of one geometry (free-surface image sign +1).
#[derive(Debug, Clone)]
pub struct RankineCache {
    /// `n_a·∇∫_b(1/r + 1/r₁)`, column-major N × N.
    direct: Vec<f64>,
    /// The same for the mirrored sources `b'` (empty without symmetry).
    mirror: Vec<f64>,
    /// `Σ_a W_am ∫_b(1/r + 1/r₁)(x_a)` per source `b`.
    y_direct: Vec<[f64; 6]>,
    /// The same for the mirrored sources.
    y_mirror: Vec<[f64; 6]>,
    /// `Σ_a W_am ∂/∂x_a ∫_b(1/r + 1/r₁)` per source `b`: the Rankine part of the forces of
    /// `∂φ/∂x` (the forward-speed pressure term).
    yx_direct: Vec<[f64; 6]>,
    /// The same for the mirrored sources.
    yx_mirror: Vec<[f64; 6]>,
}

impl RankineCache {
    /// Bytes this cache holds.
    pub fn bytes(&self) -> usize {
        8 * (self.direct.len() + self.mirror.len())
            + 48 * (self.y_direct.len() + self.y_mirror.len())
            + 48 * (self.yx_direct.len() + self.yx_mirror.len())
    }
}

/// Rankine integrals `(∫_b(1/r + s_i/r₁), n_a·∇∫_b(1/r + s_i/r₁), ∂/∂x ∫_b(1/r + s_i/r₁))`
/// at `x` with normal `n`.
fn rankine_pair(
    panel: &Panel,
    x: Point3<f64>,
    n: &Vector3<f64>,
    image_sign: f64,
    opt: &RankineOptions,
) -> (f64, f64, f64) {
    let d = rankine_panel_with(panel, x, opt);
    let i = rankine_panel_image_with(panel, x, opt);
    let grad = d.gradient + image_sign * i.gradient;
    (d.potential + image_sign * i.potential, n.dot(&grad), grad.x)
}

/// Compute the Rankine cache (in parallel over the source panels, in the current rayon
/// pool).
pub fn rankine_cache(geo: &Geometry) -> RankineCache {
    let n = geo.len();
    let column = |sources: &[Panel], b: usize, col: &mut [f64]| -> ([f64; 6], [f64; 6]) {
        let mut y = [0.0; 6];
        let mut yx = [0.0; 6];
        for a in 0..n {
            let pa = &geo.panels[a];
            let (s, k, gx) = rankine_pair(&sources[b], pa.centroid, &pa.normal, 1.0, &geo.rankine);
            col[a] = k;
            for m in 0..6 {
                y[m] += geo.weights[a][m] * s;
                yx[m] += geo.weights[a][m] * gx;
            }
        }
        (y, yx)
    };
    let build = |sources: &[Panel]| {
        let mut k = vec![0.0; n * n];
        let (y, yx): (Vec<[f64; 6]>, Vec<[f64; 6]>) = k
            .par_chunks_mut(n.max(1))
            .enumerate()
            .map(|(b, col)| column(sources, b, col))
            .unzip();
        (k, y, yx)
    };
    let (direct, y_direct, yx_direct) = build(&geo.panels);
    let (mirror, y_mirror, yx_mirror) = if geo.symmetric() {
        build(&geo.mirrors)
    } else {
        (Vec::new(), Vec::new(), Vec::new())
    };
    RankineCache {
        direct,
        mirror,
        y_direct,
        y_mirror,
        yx_direct,
        yx_mirror,
    }
}

/// Where the one-point wave term of source panel `src` is evaluated for the field point
/// `x`: its centroid, except when both lie on z = 0 at the same place (a lid panel on the
/// free surface with itself), where `G_w` is infinite; then a point 10⁻⁶ radius aside
/// (only the bounded remainder `G_w − G_s` is used there, see [`crate::bem::kernel`]).
pub fn wave_point(x: Point3<f64>, src: &Panel) -> Point3<f64> {
    let c = src.centroid;
    let tiny = 1e-6 * src.radius;
    let d2 = (x.x - c.x).powi(2) + (x.y - c.y).powi(2) + (x.z + c.z).powi(2);
    if d2 < tiny * tiny {
        Point3::new(c.x + tiny, c.y, c.z)
    } else {
        c
    }
}

/// What lies at z = 0.
#[derive(Clone, Copy)]
pub enum Surface<'a> {
    /// A wave term and the image sign it goes with ([`WaveGreen::image_sign`]: +1 at
    /// finite frequency, −1 for the infinite-frequency sea-bed images).
    Wave(&'a dyn WaveGreen),
    /// A limit without wave term: image sign +1 for ω → 0, −1 for ω = ∞.
    Limit {
        /// +1 or −1.
        image_sign: f64,
    },
}

/// One assembled system: the matrix `K^s` (N × N complex, column-major) and `Y^s = (S^s)ᵀW`.
pub struct System {
    /// `K^s`.
    pub k: Mat<C64>,
    /// `Y^s_bm`.
    pub y: Vec<[C64; 6]>,
}

#[derive(Clone, Copy)]
struct SendPtr(*mut C64);
unsafe impl Send for SendPtr {}
unsafe impl Sync for SendPtr {}

const TILE: usize = 32;

/// How many accumulators of `bytes` each the assembly's `tasks` tiles are split into: 64
/// (enough to keep every core busy on any machine), fewer when they would take more
/// than 512 MB together; a function of the mesh alone, so that the sums are the same
/// whatever the thread count.
fn deterministic_chunks(tasks: usize, bytes: usize) -> usize {
    let by_memory = (512usize << 20) / bytes.max(1);
    64.min(by_memory).clamp(1, tasks.max(1))
}

/// Assemble the systems (one, or the symmetric and antisymmetric ones) in the current
/// rayon pool. `cache` is used when given and the surface has image sign +1; otherwise
/// the Rankine integrals are computed here.
pub fn assemble(geo: &Geometry, surface: Surface<'_>, cache: Option<&RankineCache>) -> Vec<System> {
    let n = geo.len();
    let mut mats: Vec<Mat<C64>> = geo.signs().iter().map(|_| Mat::zeros(n, n)).collect();
    let ys = assemble_into(geo, surface, cache, &mut mats);
    mats.into_iter()
        .zip(ys)
        .map(|(kt, y)| System {
            k: kt.transpose().to_owned(),
            y,
        })
        .collect()
}

/// [`assemble`] into matrices the caller owns (one per system, N × N, any content: every
/// entry is written), so that a solve over many frequencies allocates them once (fresh
/// pages of a 100 MB matrix cost a page fault each, several per cent of a frequency).
/// Each receives the **transpose** `(K^s)ᵀ` (K row by row: the layout in which the
/// products of the iterative solve and of the refinement stream it;
/// [`crate::bem::solve`]). Returns `Y^s` per system.
///
/// # Panics
/// If `mats` does not hold one N × N matrix per system.
pub fn assemble_into(
    geo: &Geometry,
    surface: Surface<'_>,
    cache: Option<&RankineCache>,
    mats: &mut [Mat<C64>],
) -> Vec<Vec<[C64; 6]>> {
    assemble_into_with(geo, surface, cache, mats, false).y
}

/// One projection `N × 6` (or `ns·N × 6` for all systems) of the assembly.
type Projection = Vec<[C64; 6]>;

/// The projections of one assembly: `Y^s` and, when asked for, `Y_x^s`.
pub struct Projections {
    /// `Y^s_bm = Σ_a W_am S^s_ab`, one `Vec` per system.
    pub y: Vec<Vec<[C64; 6]>>,
    /// `Y_x^s_bm = Σ_a W_am ∂S^s_ab/∂x_a`, the weights of the forces of `∂φ/∂x` on the
    /// hull (the forward-speed term of the pressure), with the jump `½ n_x` of a source
    /// sheet seen from the fluid on the diagonal; empty unless asked for.
    pub yx: Vec<Vec<[C64; 6]>>,
}

/// [`assemble_into`], and with `with_x` the projections `Y_x` of the x-derivative of the
/// potential on the collocation points (`∂φ/∂x(x_a) = Σ_b ∂S_ab/∂x_a σ_b`), computed in
/// the same pass from the same Green-function evaluations.
pub fn assemble_into_with(
    geo: &Geometry,
    surface: Surface<'_>,
    cache: Option<&RankineCache>,
    mats: &mut [Mat<C64>],
    with_x: bool,
) -> Projections {
    let n = geo.len();
    let signs = geo.signs();
    let ns = signs.len();
    assert!(
        mats.len() == ns && mats.iter().all(|m| m.nrows() == n && m.ncols() == n),
        "assemble_into: one {n} x {n} matrix per system"
    );
    let (image_sign, wave) = match surface {
        Surface::Wave(w) => (w.image_sign(), Some(w)),
        Surface::Limit { image_sign } => (image_sign, None),
    };
    let cache = if image_sign > 0.0 { cache } else { None };
    let log = wave.and_then(|w| w.surface_log());
    let ptrs: Vec<SendPtr> = mats.iter_mut().map(|m| SendPtr(m.as_ptr_mut())).collect();
    let col_stride: Vec<isize> = mats.iter().map(|m| m.col_stride()).collect();
    let nt = n.div_ceil(TILE);
    let tasks: Vec<(usize, usize)> = (0..nt)
        .flat_map(|ti| (ti..nt).map(move |tj| (ti, tj)))
        .collect();
    let inv4pi = 1.0 / (4.0 * PI);
    let zero = C64::new(0.0, 0.0);
    let jump: Vec<f64> = geo.panels.iter().map(jump_term).collect();

    // the contribution of one ordered pair (collocation a, source b) for the direct
    // (mirror = false) or the mirrored source: (S, n_a·∇S) before the factor −1/4π, the
    // wave part excepted (added by the caller)
    let rankine_of = |a: usize, b: usize, mirror: bool| -> (f64, f64, f64) {
        let pa = &geo.panels[a];
        if let Some(c) = cache {
            let k = if mirror {
                c.mirror[a + b * n]
            } else {
                c.direct[a + b * n]
            };
            (0.0, k, 0.0) // S and ∂S/∂x are accounted for through the cached Y, Y_x
        } else {
            let src = if mirror {
                &geo.mirrors[b]
            } else {
                &geo.panels[b]
            };
            rankine_pair(src, pa.centroid, &pa.normal, image_sign, &geo.rankine)
        }
    };
    // near-surface correction of the one-point wave rule: (ΔS, n_a·Δ∇S, Δ∂S/∂x)
    let log_correction = |a: usize, src: &Panel| -> (f64, f64, f64) {
        let Some((c, k)) = log else {
            return (0.0, 0.0, 0.0);
        };
        let pa = &geo.panels[a];
        let x = pa.centroid;
        let img = Point3::new(src.centroid.x, src.centroid.y, -src.centroid.z);
        let lim = geo.rankine.far_ratio * src.radius;
        if (x - img).norm_squared() >= lim * lim {
            return (0.0, 0.0, 0.0);
        }
        let (v, gh) = surface_log_integral(src, x, c, k);
        let inv_r1 = rankine_panel_image_with(src, x, &geo.rankine).potential;
        let grad = gh + Vector3::new(0.0, 0.0, -c * inv_r1);
        let (g1, grad1) = surface_log_at(x, wave_point(x, src), c, k);
        let d = grad - grad1 * src.area;
        (v - g1 * src.area, pa.normal.dot(&d), d.x)
    };

    // few, large chunks: every chunk owns an N × 6 accumulator of Y. The chunks are
    // fixed by the mesh alone (not by the threads or the work stealing) and summed in
    // their order, so that Y, and with it the whole solve, has the same bits whatever
    // the thread count and from run to run (a rayon `fold` groups the tasks as the
    // threads happen to take them: the last bits of the results moved)
    let nx = if with_x { ns * n } else { 0 };
    let chunks = deterministic_chunks(tasks.len(), (ns * n + nx) * std::mem::size_of::<[C64; 6]>());
    let chunk_len = tasks.len().div_ceil(chunks).max(1);
    let y_parts: Vec<(Projection, Projection)> = tasks
        .par_chunks(chunk_len)
        .map(|chunk| {
            chunk.iter().fold(
                (vec![[zero; 6]; ns * n], vec![[zero; 6]; nx]),
                |(mut yacc, mut yxacc), &(ti, tj)| {
                    let ia = ti * TILE..((ti + 1) * TILE).min(n);
                    for a in ia {
                        let jb0 = if ti == tj { a } else { tj * TILE };
                        for b in jb0..((tj + 1) * TILE).min(n) {
                            let pa = &geo.panels[a];
                            let pb = &geo.panels[b];
                            // ordered pairs (a, b) and (b, a); per system sign: (S, K) sums
                            let mut s_ab = [zero; 2];
                            let mut k_ab = [zero; 2];
                            let mut s_ba = [zero; 2];
                            let mut k_ba = [zero; 2];
                            let mut x_ab = [zero; 2];
                            let mut x_ba = [zero; 2];
                            for (mi, mirror) in [false, true].into_iter().enumerate() {
                                if mirror && !geo.symmetric() {
                                    continue;
                                }
                                let (mut sab, mut kab, mut xab) = rankine_of(a, b, mirror);
                                let (mut sba, mut kba, mut xba) = if a != b {
                                    rankine_of(b, a, mirror)
                                } else {
                                    (0.0, 0.0, 0.0)
                                };
                                let (mut wsab, mut wkab, mut wsba, mut wkba) =
                                    (zero, zero, zero, zero);
                                let (mut wxab, mut wxba) = (zero, zero);
                                if let Some(w) = wave {
                                    let (sa, sb) = if mirror {
                                        (&geo.mirrors[a], &geo.mirrors[b])
                                    } else {
                                        (pa, pb)
                                    };
                                    // source b (or b') seen from a; G symmetric: serves (b, a') too
                                    let cb = wave_point(pa.centroid, sb);
                                    let dx = pa.centroid.x - cb.x;
                                    let dy = pa.centroid.y - cb.y;
                                    let rh = (dx * dx + dy * dy).sqrt();
                                    let (g, dr, dz, dzeta) = w.eval_radial(rh, pa.centroid.z, cb.z);
                                    let inv_rh = 1.0 / rh;
                                    let (ex, ey) = if rh > 0.0 {
                                        (dx * inv_rh, dy * inv_rh)
                                    } else {
                                        (0.0, 0.0)
                                    };
                                    let na = pa.normal;
                                    wsab = g * pb.area;
                                    wkab = (dr * (na.x * ex + na.y * ey) + dz * na.z) * pb.area;
                                    wxab = dr * ex * pb.area;
                                    let (c1, c2, c3) = log_correction(a, sb);
                                    sab += c1;
                                    kab += c2;
                                    xab += c3;
                                    if a != b {
                                        // the field point b and the source a (or a'): for the
                                        // mirror, |x_b − c_a'| = |x_a − c_b'| and the direction
                                        // is that of x_b − c_a'
                                        let ca = sa.centroid;
                                        let dx2 = pb.centroid.x - ca.x;
                                        let dy2 = pb.centroid.y - ca.y;
                                        let (ex2, ey2) = if rh > 0.0 {
                                            (dx2 * inv_rh, dy2 * inv_rh)
                                        } else {
                                            (0.0, 0.0)
                                        };
                                        let nb = pb.normal;
                                        wsba = g * pa.area;
                                        wkba = (dr * (nb.x * ex2 + nb.y * ey2) + dzeta * nb.z)
                                            * pa.area;
                                        wxba = dr * ex2 * pa.area;
                                        let (c1, c2, c3) = log_correction(b, sa);
                                        sba += c1;
                                        kba += c2;
                                        xba += c3;
                                    }
                                }
                                for (si, &s) in signs.iter().enumerate() {
                                    let f = if mi == 1 { s } else { 1.0 };
                                    s_ab[si] += (wsab + sab) * f;
                                    k_ab[si] += (wkab + kab) * f;
                                    s_ba[si] += (wsba + sba) * f;
                                    k_ba[si] += (wkba + kba) * f;
                                    x_ab[si] += (wxab + xab) * f;
                                    x_ba[si] += (wxba + xba) * f;
                                }
                            }
                            for si in 0..ns {
                                let diag = if a == b { jump[a] } else { 0.0 };
                                let kab = C64::new(diag, 0.0) - k_ab[si] * inv4pi;
                                // SAFETY: every ordered pair (a, b) is written by exactly one
                                // task, inside the matrix bounds; K_ab goes to (b, a) of Kᵀ
                                unsafe {
                                    *ptrs[si].0.offset(b as isize + a as isize * col_stride[si]) =
                                        kab;
                                }
                                let sab = -s_ab[si] * inv4pi;
                                let y = &mut yacc[si * n + b];
                                for m in 0..6 {
                                    y[m] += sab * geo.weights[a][m];
                                }
                                if with_x {
                                    // the jump ½σn of the gradient on the panel itself
                                    let diag_x = if a == b { jump[a] * pa.normal.x } else { 0.0 };
                                    let xab = C64::new(diag_x, 0.0) - x_ab[si] * inv4pi;
                                    let yx = &mut yxacc[si * n + b];
                                    for m in 0..6 {
                                        yx[m] += xab * geo.weights[a][m];
                                    }
                                    if a != b {
                                        let xba = -x_ba[si] * inv4pi;
                                        let yx = &mut yxacc[si * n + a];
                                        for m in 0..6 {
                                            yx[m] += xba * geo.weights[b][m];
                                        }
                                    }
                                }
                                if a != b {
                                    let kba = -k_ba[si] * inv4pi;
                                    unsafe {
                                        *ptrs[si]
                                            .0
                                            .offset(a as isize + b as isize * col_stride[si]) = kba;
                                    }
                                    let sba = -s_ba[si] * inv4pi;
                                    let y = &mut yacc[si * n + a];
                                    for m in 0..6 {
                                        y[m] += sba * geo.weights[b][m];
                                    }
                                }
                            }
                        }
                    }
                    (yacc, yxacc)
                },
            )
        })
        .collect();
    let mut y = vec![[zero; 6]; ns * n];
    let mut yx = vec![[zero; 6]; nx];
    for (part, xpart) in y_parts {
        for (t, p) in y.iter_mut().zip(part) {
            for m in 0..6 {
                t[m] += p[m];
            }
        }
        for (t, p) in yx.iter_mut().zip(xpart) {
            for m in 0..6 {
                t[m] += p[m];
            }
        }
    }
    if let Some(c) = cache {
        for (si, &s) in signs.iter().enumerate() {
            for b in 0..n {
                for m in 0..6 {
                    let mut v = c.y_direct[b][m];
                    if geo.symmetric() {
                        v += s * c.y_mirror[b][m];
                    }
                    y[si * n + b][m] += C64::new(-v * inv4pi, 0.0);
                    if with_x {
                        let mut v = c.yx_direct[b][m];
                        if geo.symmetric() {
                            v += s * c.yx_mirror[b][m];
                        }
                        yx[si * n + b][m] += C64::new(-v * inv4pi, 0.0);
                    }
                }
            }
        }
    }
    Projections {
        y: (0..ns).map(|si| y[si * n..(si + 1) * n].to_vec()).collect(),
        yx: if with_x {
            (0..ns)
                .map(|si| yx[si * n..(si + 1) * n].to_vec())
                .collect()
        } else {
            Vec::new()
        },
    }
}
