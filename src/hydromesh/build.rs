//! From sections to panels: stations, strips between neighbouring sections, end caps and
//! the lid.

use nalgebra::{Point3, Vector3};

use super::section::{
    P2, Resampled, Slicer, WetSection, arc_length, dist, dry_arc, lerp, resample, wet_cut,
};
use super::user::{Fit, TriangleGrid, panel_fit};
use super::{HydroMesh, MeshError, MeshOptions};
use crate::hydrostatics::FloatingPosition;

/// How far inside the hull the lid's side ends are kept, as a fraction of the panel
/// size.
pub(crate) const LID_INSET: f64 = 0.05;

/// What the builder found besides the mesh.
pub(crate) struct Built {
    pub mesh: HydroMesh,
    pub sections: usize,
    pub knuckles: usize,
    pub warnings: Vec<super::MeshWarning>,
    /// Panels (in `mesh.panels`, this half for a half mesh) and their area (m²) taken
    /// from the FEM shell where the sections' pieces could not be joined.
    pub patch_panels: usize,
    pub patch_area_m2: f64,
}

/// One station ready for meshing.
#[derive(Clone)]
struct Station {
    sec: WetSection,
    res: Resampled,
    /// Vertex ids of `res.pts`.
    ids: Vec<u32>,
    /// The cut's vertices on the plane count as forward of it (the forward end).
    tie: bool,
}

struct Builder<'a> {
    pose: &'a FloatingPosition,
    mesh: HydroMesh,
    snap: f64,
}

impl Builder<'_> {
    fn vertex(&mut self, x: f64, p: P2) -> u32 {
        let mut e = self.pose.to_earth(&Point3::new(x, p[0], p[1]));
        if e.z.abs() <= self.snap {
            e.z = 0.0;
        }
        self.mesh.vertices_earth.push(e);
        (self.mesh.vertices_earth.len() - 1) as u32
    }
}

/// The model x range of the wetted surface and the extreme points (model frame).
fn wetted_extent(
    slicer_tri: &crate::hydrostatics::TriSurface,
    pose: &FloatingPosition,
) -> Option<(Point3<f64>, Point3<f64>)> {
    let pts = &slicer_tri.points_model;
    let d: Vec<f64> = pts.iter().map(|p| pose.to_earth(p).z).collect();
    let mut lo: Option<Point3<f64>> = None;
    let mut hi: Option<Point3<f64>> = None;
    let mut take = |p: Point3<f64>| {
        if lo.is_none_or(|q| p.x < q.x) {
            lo = Some(p);
        }
        if hi.is_none_or(|q| p.x > q.x) {
            hi = Some(p);
        }
    };
    for t in &slicer_tri.triangles {
        for k in 0..3 {
            let (a, b) = (t[k] as usize, t[(k + 1) % 3] as usize);
            if d[a] < 0.0 {
                take(pts[a]);
            }
            if (d[a] < 0.0) != (d[b] < 0.0) {
                let s = d[a] / (d[a] - d[b]);
                take(pts[a] + s * (pts[b] - pts[a]));
            }
        }
    }
    Some((lo?, hi?))
}

/// The stations: `n` positions from `xa` to `xf`, denser where the sections change fast
/// (equal steps of `√(Δx² + D²)`, D the RMS distance between corresponding points of
/// neighbouring trial sections).
fn stations(
    slicer: &Slicer,
    pose: &FloatingPosition,
    half: bool,
    xa: f64,
    xf: f64,
    h: f64,
    count: Option<usize>,
) -> Vec<f64> {
    let length = xf - xa;
    let trials = ((4.0 * length / h).ceil() as usize).clamp(40, 4000);
    let descr = |x: f64, tie: bool| -> Option<(usize, Vec<P2>)> {
        // the main arc, or where there is none (ahead of a bulb's root) the first other
        // piece, so that the stations follow a bulb's shape too; with the count of pieces
        let cut = wet_cut(slicer, pose, x, tie, half);
        let pieces = usize::from(cut.main.is_some()) + cut.others.len();
        let arc = match cut.main {
            Some(s) => s.arc,
            None => cut.others.into_iter().next()?.pts,
        };
        let total = arc_length(&arc);
        let q = 12;
        let mut out = Vec::with_capacity(q + 1);
        let mut acc = 0.0;
        let mut seg = 0;
        for k in 0..=q {
            let target = total * k as f64 / q as f64;
            while seg + 2 < arc.len() && acc + dist(arc[seg], arc[seg + 1]) < target {
                acc += dist(arc[seg], arc[seg + 1]);
                seg += 1;
            }
            if arc.len() < 2 {
                out.push(arc[0]);
                continue;
            }
            let l = dist(arc[seg], arc[seg + 1]);
            let t = if l > 0.0 {
                ((target - acc) / l).clamp(0.0, 1.0)
            } else {
                0.0
            };
            out.push(lerp(arc[seg], arc[seg + 1], t));
        }
        Some((pieces, out))
    };
    let xs: Vec<f64> = (0..=trials)
        .map(|k| xa + length * k as f64 / trials as f64)
        .collect();
    let ds: Vec<Option<(usize, Vec<P2>)>> = xs
        .iter()
        .enumerate()
        .map(|(k, &x)| descr(x, k == trials))
        .collect();
    let mut s = vec![0.0; xs.len()];
    for k in 1..xs.len() {
        let dx = xs[k] - xs[k - 1];
        let d = match (&ds[k - 1], &ds[k]) {
            // where the count of pieces changes the strip is the FEM shell: stations
            // crowded at the jump would only make slivers
            (Some((na, a)), Some((nb, b))) if na == nb => {
                let sum: f64 = a.iter().zip(b).map(|(p, q)| dist(*p, *q).powi(2)).sum();
                (sum / a.len() as f64).sqrt()
            }
            _ => 0.0,
        };
        s[k] = s[k - 1] + (dx * dx + d * d).sqrt();
    }
    let total = s[xs.len() - 1];
    let n = count
        .unwrap_or_else(|| (total / h).ceil() as usize + 1)
        .max(2);
    let mut out = Vec::with_capacity(n);
    let mut k = 0;
    for i in 0..n {
        let target = total * i as f64 / (n - 1) as f64;
        while k + 2 < xs.len() && s[k + 1] < target {
            k += 1;
        }
        let span = s[k + 1] - s[k];
        let t = if span > 0.0 {
            ((target - s[k]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push(xs[k] + t * (xs[k + 1] - xs[k]));
    }
    out[0] = xa;
    out[n - 1] = xf;
    out
}

/// Joins two polylines (vertex id, parameter in [0, 1]) running the same way, `a` aft of
/// `b`, with quadrilaterals where both advance together and triangles where one of them
/// has more points. Panels are `[a_i, a_i+1, b_j+1, b_j]`: outward when the polylines
/// run counter-clockwise seen from +x.
fn zipper(a: &[(u32, f64)], b: &[(u32, f64)], out: &mut Vec<[u32; 4]>) {
    let (mut i, mut j) = (0, 0);
    while i + 1 < a.len() || j + 1 < b.len() {
        let (ca, cb) = (i + 1 < a.len(), j + 1 < b.len());
        let step = if ca && cb {
            let cq = (a[i + 1].1 - b[j + 1].1).abs();
            let c_a = (a[i + 1].1 - b[j].1).abs();
            let c_b = (a[i].1 - b[j + 1].1).abs();
            if cq <= c_a.min(c_b) {
                0
            } else if c_a <= c_b {
                1
            } else {
                2
            }
        } else if ca {
            1
        } else {
            2
        };
        match step {
            0 => {
                out.push([a[i].0, a[i + 1].0, b[j + 1].0, b[j].0]);
                i += 1;
                j += 1;
            }
            1 => {
                out.push([a[i].0, a[i + 1].0, b[j].0, b[j].0]);
                i += 1;
            }
            _ => {
                out.push([a[i].0, b[j + 1].0, b[j].0, b[j].0]);
                j += 1;
            }
        }
    }
}

/// Pairs the knuckles of two neighbouring sections: mutual nearest in arc-length
/// fraction (within 0.2), turning the same way, in order.
fn match_knuckles(a: &Resampled, b: &Resampled) -> Vec<(usize, usize)> {
    let near = |u: f64, list: &[(usize, f64)], us: &[f64], sign: f64| -> Option<usize> {
        list.iter()
            .enumerate()
            .filter(|(_, k)| k.1.signum() == sign)
            .map(|(n, k)| (n, (us[k.0] - u).abs()))
            .filter(|(_, d)| *d < 0.2)
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .map(|(n, _)| n)
    };
    let (ka, kb) = (&a.knuckles, &b.knuckles);
    let mut pairs = Vec::new();
    let mut last_b: Option<usize> = None;
    for (na, &(ia, ta)) in ka.iter().enumerate() {
        let Some(nb) = near(a.u[ia], kb, &b.u, ta.signum()) else {
            continue;
        };
        let (ib, tb) = kb[nb];
        if near(b.u[ib], ka, &a.u, tb.signum()) != Some(na) {
            continue;
        }
        if last_b.is_some_and(|l| nb <= l) {
            continue;
        }
        last_b = Some(nb);
        pairs.push((ia, ib));
    }
    pairs
}

/// The panels between two neighbouring sections (each resampled, with its vertex ids),
/// knuckle pairs joined by mesh lines.
fn strip(a: &Resampled, a_ids: &[u32], b: &Resampled, b_ids: &[u32], out: &mut Vec<[u32; 4]>) {
    let mut cuts = vec![(0usize, 0usize)];
    cuts.extend(match_knuckles(a, b));
    cuts.push((a_ids.len() - 1, b_ids.len() - 1));
    for w in cuts.windows(2) {
        let piece = |s: &Resampled, ids: &[u32], from: usize, to: usize| -> Vec<(u32, f64)> {
            let (u0, u1) = (s.u[from], s.u[to]);
            let span = u1 - u0;
            (from..=to)
                .map(|k| {
                    let t = if span > 0.0 {
                        (s.u[k] - u0) / span
                    } else {
                        k as f64 / (to - from).max(1) as f64
                    };
                    (ids[k], t)
                })
                .collect()
        };
        zipper(
            &piece(a, a_ids, w[0].0, w[1].0),
            &piece(b, b_ids, w[0].1, w[1].1),
            out,
        );
    }
}

/// A meshed wetted piece of one station: the main arc or another piece of the cut.
struct Line {
    res: Resampled,
    /// Vertex ids of `res.pts` (a loop's last is its first).
    ids: Vec<u32>,
    /// The station's main arc (see [`super::section::WetCut`]).
    main: bool,
    /// A loop wholly under water.
    closed: bool,
    /// An end on the calm water.
    waterline: bool,
    /// Bounding box of the points, model `[y, z]` (m).
    lo: P2,
    hi: P2,
}

impl Line {
    fn new(
        b: &mut Builder,
        x: f64,
        res: Resampled,
        main: bool,
        closed: bool,
        waterline: bool,
    ) -> Line {
        let n = res.pts.len();
        let mut ids = Vec::with_capacity(n);
        for (k, &p) in res.pts.iter().enumerate() {
            if closed && k + 1 == n && n > 1 {
                ids.push(ids[0]);
            } else {
                ids.push(b.vertex(x, p));
            }
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in &res.pts {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        Line {
            res,
            ids,
            main,
            closed,
            waterline,
            lo,
            hi,
        }
    }
}

/// Every meshed piece of one station, the main arc (if any) first.
struct Slice {
    x: f64,
    lines: Vec<Line>,
}

/// The pieces of two neighbouring stations paired one to one: each overlaps (bounding
/// boxes `margin` apart at most) exactly one piece of the other station, of the same
/// kind (main arc, loop, reaching the water). `None` when the topology changes between
/// them (a piece appears, vanishes, splits or joins).
fn pair_lines(a: &Slice, b: &Slice, margin: f64) -> Option<Vec<(usize, usize)>> {
    if a.lines.len() != b.lines.len() {
        return None;
    }
    let overlap = |p: &Line, q: &Line| {
        (0..2).all(|k| p.lo[k] - margin <= q.hi[k] && q.lo[k] - margin <= p.hi[k])
    };
    let mut taken = vec![false; b.lines.len()];
    let mut pairs = Vec::with_capacity(a.lines.len());
    for (i, p) in a.lines.iter().enumerate() {
        let mut found = b
            .lines
            .iter()
            .enumerate()
            .filter(|(_, q)| overlap(p, q))
            .map(|(j, _)| j);
        let (Some(j), None) = (found.next(), found.next()) else {
            return None;
        };
        let q = &b.lines[j];
        let same =
            p.main == q.main && p.closed == q.closed && (p.main || p.waterline == q.waterline);
        if taken[j] || !same || p.ids.len() < 2 && q.ids.len() < 2 {
            return None;
        }
        taken[j] = true;
        pairs.push((i, j));
    }
    Some(pairs)
}

/// True when every panel of `panels` (those with area) passes the mesh check
/// ([`super::user::panel_fit`]): on the FEM hull, normal out.
fn on_hull(
    grid: &TriangleGrid,
    v: &[Point3<f64>],
    panels: &[[u32; 4]],
    fraction: f64,
    tiny: f64,
) -> bool {
    panels.iter().filter_map(|&p| normalise(p)).all(|p| {
        let area = area_vector(v, &p);
        let k = if HydroMesh::is_triangle(&p) { 3 } else { 4 };
        let c: Vec<Point3<f64>> = p[..k].iter().map(|&i| v[i as usize]).collect();
        area.norm() <= tiny || panel_fit(grid, &c, &area, fraction) == Fit::On
    })
}

/// Sutherland–Hodgman: the part of a convex polygon where the linear function `g ≤ 0`.
fn clip_polygon(poly: &[Point3<f64>], g: impl Fn(&Point3<f64>) -> f64) -> Vec<Point3<f64>> {
    let n = poly.len();
    let mut out = Vec::with_capacity(n + 1);
    for i in 0..n {
        let (p, q) = (poly[i], poly[(i + 1) % n]);
        let (gp, gq) = (g(&p), g(&q));
        if gp <= 0.0 {
            out.push(p);
        }
        if (gp <= 0.0) != (gq <= 0.0) {
            out.push(p + (q - p) * (gp / (gp - gq)));
        }
    }
    out
}

/// A flat quadrilateral or triangle (model frame) as panels of `out`: itself, or where
/// its longest edge is above `h` (m) divided into n × n (bilinear for a quadrilateral,
/// barycentric rows for a triangle), n = ⌈longest / h⌉.
fn subdivide(b: &mut Builder, c: &[Point3<f64>], h: f64, out: &mut Vec<[u32; 4]>) {
    let k = c.len();
    let longest = (0..k)
        .map(|j| (c[(j + 1) % k] - c[j]).norm())
        .fold(0.0, f64::max);
    let n = ((longest / h - 1e-9).ceil() as usize).max(1);
    let mut vertex = |p: Point3<f64>| b.vertex(p.x, [p.y, p.z]);
    if k == 4 {
        let at = |u: f64, v: f64| {
            Point3::from(
                c[0].coords * ((1.0 - u) * (1.0 - v))
                    + c[1].coords * (u * (1.0 - v))
                    + c[2].coords * (u * v)
                    + c[3].coords * ((1.0 - u) * v),
            )
        };
        let mut grid = Vec::with_capacity((n + 1) * (n + 1));
        for j in 0..=n {
            for i in 0..=n {
                grid.push(vertex(at(i as f64 / n as f64, j as f64 / n as f64)));
            }
        }
        let id = |i: usize, j: usize| grid[j * (n + 1) + i];
        for j in 0..n {
            for i in 0..n {
                out.push([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
    } else {
        // rows j = 0..=n from the edge c0–c1 to the corner c2, row j with n − j + 1 points
        let at = |i: usize, j: usize| {
            let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
            Point3::from(c[0].coords * (1.0 - u - v) + c[1].coords * u + c[2].coords * v)
        };
        let rows: Vec<Vec<u32>> = (0..=n)
            .map(|j| (0..=n - j).map(|i| vertex(at(i, j))).collect())
            .collect();
        for j in 0..n {
            for i in 0..n - j {
                let (a, bb, d) = (rows[j][i], rows[j][i + 1], rows[j + 1][i]);
                out.push([a, bb, d, d]);
                if i + 1 < n - j {
                    let e = rows[j + 1][i + 1];
                    out.push([bb, e, d, d]);
                }
            }
        }
    }
}

/// The FEM shell itself as panels where the sections cannot be joined: each hull facet
/// (FEM triangle or quadrilateral) reaching into `xa ≤ x_model ≤ xb`, clipped to that
/// slab, to the calm water and (half mesh) to the port side, as one panel (a fan of
/// quadrilaterals where the clipped polygon has more corners). Facets lying in a plane
/// x = c count where `in_plane(c)`.
/// Pieces under 1e-4 h², and slivers the waterline leaves (within h / 20 of the water,
/// narrower than h / 20 and than a tenth of their facet), are left out; panels longer than the panel size `h` (m) are
/// divided.
#[allow(clippy::too_many_arguments)]
fn shell_patch(
    b: &mut Builder,
    slicer: &Slicer,
    half: bool,
    xa: f64,
    xb: f64,
    in_plane: impl Fn(f64) -> bool,
    h: f64,
    out: &mut Vec<[u32; 4]>,
) {
    let tol = 1e-9 * slicer.scale;
    let min_area = 1e-4 * h * h;
    let pose = *b.pose;
    // area (m²) and width (area over the longest edge, m) of a polygon
    let measure = |poly: &[Point3<f64>]| {
        let n = poly.len();
        let mut area = Vector3::zeros();
        for i in 1..n.saturating_sub(1) {
            area += (poly[i] - poly[0]).cross(&(poly[i + 1] - poly[0]));
        }
        let area = 0.5 * area.norm();
        let longest = (0..n)
            .map(|j| (poly[(j + 1) % n] - poly[j]).norm())
            .fold(0.0, f64::max);
        (area, if longest > 0.0 { area / longest } else { 0.0 })
    };
    for mut poly in slicer.facets_between(xa - tol, xb + tol) {
        let (_, facet_width) = measure(&poly);
        let lo = poly.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
        let hi = poly.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
        if hi - lo <= tol {
            if !in_plane(0.5 * (lo + hi)) {
                continue;
            }
        } else {
            poly = clip_polygon(&poly, |p| xa - p.x);
            poly = clip_polygon(&poly, |p| p.x - xb);
        }
        poly = clip_polygon(&poly, |p| pose.to_earth(p).z);
        if half {
            poly = clip_polygon(&poly, |p| -p.y);
            // a facet in the symmetry plane (where the hull's two sides meet in one
            // sheet) would be its own mirror image: two coincident panels
            if poly.iter().all(|p| p.y.abs() <= 1e-6 * h) {
                continue;
            }
        }
        // corners closer than h / 100 merged (a clip next to an FEM node leaves a short
        // edge), the one kept on every plane the other is on (the water, the centreline,
        // a station plane)
        let planes = |p: &Point3<f64>| {
            u8::from(pose.to_earth(p).z.abs() <= tol)
                | u8::from(half && p.y.abs() <= tol) << 1
                | u8::from((p.x - xa).abs() <= tol) << 2
                | u8::from((p.x - xb).abs() <= tol) << 3
        };
        let mut k = 0;
        while poly.len() > 2 && k < poly.len() {
            let j = (k + 1) % poly.len();
            let d = (poly[k] - poly[j]).norm();
            let (pk, pj) = (planes(&poly[k]), planes(&poly[j]));
            let drop = if pk & pj == pk {
                Some(k)
            } else if pk & pj == pj {
                Some(j)
            } else {
                None
            };
            match drop {
                Some(i) if d <= 0.01 * h => {
                    poly.remove(i);
                    k = k.saturating_sub(1);
                }
                _ if d <= tol => {
                    poly.remove(j);
                }
                _ => k += 1,
            }
        }
        let n = poly.len();
        if n < 3 {
            continue;
        }
        // a sliver the waterline cut off a facet (a row of FEM nodes just below the
        // water) is left out: a gap narrower than h / 20 at the water, where it weighs
        // nothing in the volume (z n_z ≈ 0) and a panel that thin would be a poor
        // collocation panel. Slivers a station plane cuts off stay: left out on the
        // bottom they would cost volume (z n_z is largest there)
        let (area, width) = measure(&poly);
        let at_water = poly.iter().all(|p| pose.to_earth(p).z >= -0.05 * h);
        if area < min_area || (at_water && width < 0.05 * h && width < 0.1 * facet_width) {
            continue;
        }
        // a fan of quadrilaterals (a triangle last when the count is odd), each divided
        // into n × n where its longest edge is above the panel size (FEM elements coarser
        // than the hydro mesh)
        let mut k = 1;
        while k + 1 < n {
            let piece: Vec<Point3<f64>> = if k + 2 < n {
                vec![poly[0], poly[k], poly[k + 1], poly[k + 2]]
            } else {
                vec![poly[0], poly[k], poly[k + 1]]
            };
            subdivide(b, &piece, h, out);
            k += 2;
        }
    }
}

/// The closing path of an end section in its plane: for a half mesh from the keel up the
/// centreline to the waterline and out along it to the port waterline point; for a full
/// mesh the waterline chord. It starts and ends where the arc does.
fn closing_path(sec: &WetSection, half: bool) -> Vec<P2> {
    let a0 = sec.arc[0];
    let an = sec.arc[sec.arc.len() - 1];
    if half {
        vec![a0, [0.0, sec.depth.z_at(0.0, 0.0)], an]
    } else {
        vec![a0, an]
    }
}

/// The point at arc-length fraction `u` of a polyline.
fn at_fraction(p: &[P2], u: f64) -> P2 {
    let total = arc_length(p);
    let target = u * total;
    let mut acc = 0.0;
    for w in p.windows(2) {
        let l = dist(w[0], w[1]);
        if acc + l >= target && l > 0.0 {
            return lerp(w[0], w[1], ((target - acc) / l).clamp(0.0, 1.0));
        }
        acc += l;
    }
    p[p.len() - 1]
}

/// Shoelace area (m²) of a closed polygon.
fn polygon_area(p: &[P2]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a[0] * b[1] - a[1] * b[0]
        })
        .sum::<f64>()
        / 2.0
}

/// A flat face closing an end section (a transom or an end wall): layers between the
/// arc and its closing path, `t = k / K`, the arc's own vertices on layer 0.
fn cap(b: &mut Builder, st: &Station, half: bool, h: f64, aft: bool, out: &mut Vec<[u32; 4]>) {
    let c = closing_path(&st.sec, half);
    let mut poly: Vec<P2> = st.res.pts.clone();
    poly.extend(c.iter().rev().skip(1).take(c.len().saturating_sub(2)));
    if st.res.pts.len() < 2 || polygon_area(&poly).abs() <= 1e-6 * h * h {
        return;
    }
    let n = st.res.pts.len();
    // the arc's points mapped onto the closing path; for a half mesh one of them onto
    // its corner (centreline at the waterline), so that the corner is a vertex
    let far: Vec<P2> = if c.len() == 3 {
        let (l0, l1) = (dist(c[0], c[1]), dist(c[1], c[2]));
        // the point that goes to the corner: the legs' steps as even as the count allows
        let Some(js) = (1..n - 1).min_by(|&i, &k| {
            let step = |j: usize| (l0 / j as f64).max(l1 / (n - 1 - j) as f64);
            step(i).total_cmp(&step(k))
        }) else {
            // a two-point arc: the face is the triangle arc + corner
            let corner = b.vertex(st.sec.x, c[1]);
            let first = out.len();
            out.push([st.ids[0], st.ids[1], corner, corner]);
            orient(b, out, first, aft);
            return;
        };
        (0..n)
            .map(|j| {
                if j <= js {
                    lerp(c[0], c[1], j as f64 / js as f64)
                } else {
                    lerp(c[1], c[2], (j - js) as f64 / (n - 1 - js) as f64)
                }
            })
            .collect()
    } else {
        st.res.u.iter().map(|&u| at_fraction(&c, u)).collect()
    };
    let gap = (0..n)
        .map(|j| dist(st.res.pts[j], far[j]))
        .fold(0.0, f64::max);
    let layers = ((gap / h).ceil() as usize).max(1);
    let x = st.sec.x;
    let mut rows: Vec<Vec<u32>> = vec![st.ids.clone()];
    for k in 1..=layers {
        let t = k as f64 / layers as f64;
        let mut row = Vec::with_capacity(n);
        for j in 0..n {
            if j == 0 || j == n - 1 {
                row.push(st.ids[j]);
            } else {
                row.push(b.vertex(x, lerp(st.res.pts[j], far[j], t)));
            }
        }
        rows.push(row);
    }
    let first = out.len();
    for k in 0..layers {
        for j in 0..n - 1 {
            out.push([
                rows[k][j],
                rows[k][j + 1],
                rows[k + 1][j + 1],
                rows[k + 1][j],
            ]);
        }
    }
    orient(b, out, first, aft);
}

/// Turns the panels `out[first..]` of a cap to face aft (−x of the ship) or forward.
fn orient(b: &Builder, out: &mut [[u32; 4]], first: usize, aft: bool) {
    let v = &b.mesh.vertices_earth;
    let mut ax = Vector3::zeros();
    for p in &out[first..] {
        ax += area_vector(v, p);
    }
    let axis = b.pose.rotation() * Vector3::x();
    if (ax.dot(&axis) > 0.0) == aft {
        for p in &mut out[first..] {
            p.reverse();
        }
    }
}

/// Area vector (m², right-hand normal) of a panel (a quadrilateral by its diagonals).
pub(crate) fn area_vector(v: &[Point3<f64>], p: &[u32; 4]) -> Vector3<f64> {
    let [a, b, c, d] = p.map(|i| v[i as usize]);
    0.5 * (c - a).cross(&(d - b))
}

/// A quadrilateral that is not convex in its mean plane (a twisted FEM facet, a fold at a
/// raked edge) as two triangles, split along the diagonal whose triangles both face the
/// quadrilateral's way; anything else as it is.
fn convex_pieces(v: &[Point3<f64>], p: [u32; 4]) -> Vec<[u32; 4]> {
    if HydroMesh::is_triangle(&p) {
        return vec![p];
    }
    let n = area_vector(v, &p);
    let c = p.map(|i| v[i as usize]);
    let turn = |k: usize| {
        let (a, b, d) = (c[k], c[(k + 1) % 4], c[(k + 2) % 4]);
        (b - a).cross(&(d - b)).dot(&n)
    };
    if (0..4).all(|k| turn(k) > 0.0) {
        return vec![p];
    }
    let faces = |t: [usize; 3]| (c[t[1]] - c[t[0]]).cross(&(c[t[2]] - c[t[0]])).dot(&n) > 0.0;
    let tri = |t: [usize; 3]| [p[t[0]], p[t[1]], p[t[2]], p[t[2]]];
    if faces([0, 1, 2]) && faces([0, 2, 3]) {
        vec![tri([0, 1, 2]), tri([0, 2, 3])]
    } else {
        vec![tri([1, 2, 3]), tri([1, 3, 0])]
    }
}

/// Removes repeated corners: a quadrilateral with two equal corners becomes a triangle
/// (its last corner repeated), one with fewer than three distinct corners is dropped.
fn normalise(p: [u32; 4]) -> Option<[u32; 4]> {
    let mut c: Vec<u32> = Vec::with_capacity(4);
    for k in 0..4 {
        if p[k] != p[(k + 1) % 4] {
            c.push(p[k]);
        }
    }
    match c.len() {
        4 => Some([c[0], c[1], c[2], c[3]]),
        3 => Some([c[0], c[1], c[2], c[2]]),
        _ => None,
    }
}

/// The lid chord of a section at depth `eps` below the calm water (model `[y, z]`).
fn lid_chord(sec: &WetSection, arc: &[P2], half: bool, eps: f64) -> Vec<P2> {
    let d = |p: P2| sec.depth.at(p);
    // the point of the arc at depth eps walking in from the end `rev`
    let find = |rev: bool| -> Option<P2> {
        let n = arc.len();
        for k in 0..n.saturating_sub(1) {
            let (i, j) = if rev {
                (n - 1 - k, n - 2 - k)
            } else {
                (k, k + 1)
            };
            let (a, b) = (arc[i], arc[j]);
            let (da, db) = (d(a) + eps, d(b) + eps);
            if da >= 0.0 && db < 0.0 {
                return Some(lerp(a, b, da / (da - db)));
            }
        }
        None
    };
    let end = find(true);
    let start = if half {
        end.map(|_| [0.0, sec.depth.z_at(0.0, -eps)])
    } else {
        find(false)
    };
    match (start, end) {
        (Some(s), Some(e)) => vec![s, e],
        _ => Vec::new(),
    }
}

/// Builds the hydro mesh (see the module docs).
pub(crate) fn build(
    tri: &crate::hydrostatics::TriSurface,
    pose: &FloatingPosition,
    half: bool,
    h: f64,
    options: &MeshOptions,
    lid_depth: f64,
) -> Result<Built, MeshError> {
    let slicer = Slicer::new(tri);
    let (lo, hi) = wetted_extent(tri, pose).ok_or(MeshError::NotFloating)?;
    let (xa, xf) = (lo.x, hi.x);
    if xf - xa <= 1e-9 * slicer.scale {
        return Err(MeshError::NotFloating);
    }
    let xs = stations(&slicer, pose, half, xa, xf, h, options.sections);
    let angle = options.knuckle_angle_deg.to_radians();
    let mut warnings = Vec::new();
    let mut b = Builder {
        pose,
        mesh: HydroMesh {
            vertices_earth: Vec::new(),
            panels: Vec::new(),
            lid_panels: Vec::new(),
            dry_panels: Vec::new(),
            symmetric_y: half,
        },
        snap: 1e-10 * slicer.scale,
    };
    let mut st: Vec<Station> = Vec::with_capacity(xs.len());
    let mut slices: Vec<Slice> = Vec::with_capacity(xs.len());
    for (k, &x) in xs.iter().enumerate() {
        let tie = k + 1 == xs.len();
        let cut = wet_cut(&slicer, pose, x, tie, half);
        let main = match cut.main {
            Some(s) => Some(s),
            None if cut.others.is_empty() && (k == 0 || k + 1 == xs.len()) => {
                // the end of the wetted surface is a point (a stem at the waterline)
                let p = if k == 0 { lo } else { hi };
                Some(WetSection {
                    x,
                    arc: vec![[if half { p.y.max(0.0) } else { p.y }, p.z]],
                    spoke: vec![false],
                    depth: super::section::Depth::new(pose, x),
                })
            }
            None if cut.others.is_empty() => {
                warnings.push(super::MeshWarning::new(
                    super::MeshWarningKind::MissingSection,
                    format!("no wetted section at x = {x:.3} m (model): skipped"),
                ));
                continue;
            }
            None => None,
        };
        let mut lines = Vec::with_capacity(1 + cut.others.len());
        if let Some(sec) = main {
            let res = resample(&sec.arc, &sec.spoke, h, angle, options.smooth);
            let line = Line::new(&mut b, x, res.clone(), true, false, true);
            st.push(Station {
                sec,
                res,
                ids: line.ids.clone(),
                tie,
            });
            lines.push(line);
        }
        for piece in cut.others {
            // at least four steps on a small piece (a sole piece, a thin skeg's loop), so
            // that its knuckles are kept and it does not fold onto its chord
            let hp = h.min(arc_length(&piece.pts) / 4.0);
            let res = resample(&piece.pts, &piece.spoke, hp, angle, options.smooth);
            lines.push(Line::new(
                &mut b,
                x,
                res,
                false,
                piece.closed,
                piece.waterline,
            ));
        }
        slices.push(Slice { x, lines });
    }
    if slices.len() < 2 || st.is_empty() {
        return Err(MeshError::NotFloating);
    }
    // strips between neighbouring stations: their pieces joined one to one where they
    // match and the panels lie on the hull; elsewhere the FEM shell itself
    let tiny = 1e-12 * slicer.scale * slicer.scale;
    let grid = TriangleGrid::new(tri, pose, h);
    let fraction = super::user::UserMeshOptions::default().max_offset_fraction;
    let tol = 1e-9 * slicer.scale;
    let mut panels = Vec::new();
    let mut patches: Vec<(f64, f64)> = Vec::new();
    // indices in `panels` of those from the FEM shell
    let mut patched: Vec<usize> = Vec::new();
    for w in slices.windows(2) {
        let (a, c) = (&w[0], &w[1]);
        let mut joined = Vec::new();
        let fits = pair_lines(a, c, 0.1 * h).is_some_and(|pairs| {
            for (i, j) in pairs {
                let (p, q) = (&a.lines[i], &c.lines[j]);
                strip(&p.res, &p.ids, &q.res, &q.ids, &mut joined);
            }
            on_hull(&grid, &b.mesh.vertices_earth, &joined, fraction, tiny)
        });
        if fits {
            panels.extend(joined);
        } else {
            let (xa, xb) = (a.x, c.x);
            let first = panels.len();
            shell_patch(
                &mut b,
                &slicer,
                half,
                xa,
                xb,
                |x| x > xa + tol && x < xb - tol,
                h,
                &mut panels,
            );
            patched.extend(first..panels.len());
            patches.push((xa, xb));
        }
    }
    // the ends: a transom or an end wall closed flat on the main arc; where the end
    // station has other pieces (a bulb's flat nose), its face of the FEM shell
    let ns = slices.len();
    for (slice, aft) in [(&slices[0], true), (&slices[ns - 1], false)] {
        let only_main = slice.lines.len() == 1 && slice.lines[0].main;
        if only_main {
            let s = if aft { &st[0] } else { &st[st.len() - 1] };
            cap(&mut b, s, half, h, aft, &mut panels);
        } else {
            let x = slice.x;
            let first = panels.len();
            shell_patch(
                &mut b,
                &slicer,
                half,
                x,
                x,
                |c| (c - x).abs() <= 1e3 * tol,
                h,
                &mut panels,
            );
            patched.extend(first..panels.len());
            if panels.len() > first {
                patches.push((x, x));
            }
        }
    }
    if !patches.is_empty() {
        let list: Vec<String> = patches
            .iter()
            .map(|&(xa, xb)| {
                if xa == xb {
                    format!("{xa:.2}")
                } else {
                    format!("{xa:.2}–{xb:.2}")
                }
            })
            .collect();
        warnings.push(super::MeshWarning::new(
            super::MeshWarningKind::ShellPatch,
            format!(
                "the sections' pieces change between stations (a bulb, an aperture, an \
                 appendage): the FEM shell itself is used as panels at x = {} m (model)",
                list.join(", ")
            ),
        ));
    }
    let v = &b.mesh.vertices_earth;
    let patch_area_m2: f64 = patched
        .iter()
        .map(|&k| area_vector(v, &panels[k]).norm())
        .sum();
    let patch_panels = patched.len();
    b.mesh.panels = panels
        .into_iter()
        .filter_map(normalise)
        .flat_map(|p| convex_pieces(v, p))
        .filter(|p| area_vector(v, p).norm() > tiny)
        // a panel in the symmetry plane of a half mesh would be its own mirror image
        .filter(|p| !half || p.iter().any(|&i| v[i as usize].y.abs() > 1e-6 * h))
        .collect();
    if options.lid {
        let mut lid = Vec::new();
        let mut prev: Option<Vec<(u32, f64)>> = None;
        for s in &st {
            // on the mesh's own section polyline, so that the lid's edge lies on the hull
            // panels' edges
            let chord = lid_chord(&s.sec, &s.res.pts, half, lid_depth);
            if chord.len() < 2 {
                continue;
            }
            // kept 5 % of a panel inside the hull at its side ends, so that the lid's
            // straight edges between stations stay inside warped hull panels
            let full_len = dist(chord[0], chord[1]);
            let inset = (LID_INSET * h).min(0.25 * full_len);
            let chord = if full_len > 0.0 {
                let t = inset / full_len;
                let end = lerp(chord[0], chord[1], 1.0 - t);
                let start = if half {
                    chord[0]
                } else {
                    lerp(chord[0], chord[1], t)
                };
                vec![start, end]
            } else {
                chord
            };
            let len = dist(chord[0], chord[1]);
            let m = if len <= 1e-9 * slicer.scale {
                0
            } else {
                ((len / h - 1e-9).ceil() as usize).max(1)
            };
            let mut row = Vec::with_capacity(m + 1);
            for k in 0..=m {
                let t = if m == 0 { 0.0 } else { k as f64 / m as f64 };
                let id = b.vertex(s.sec.x, lerp(chord[0], chord[1], t));
                b.mesh.vertices_earth[id as usize].z = -lid_depth;
                row.push((id, t));
            }
            if let Some(p) = &prev {
                zipper(p, &row, &mut lid);
            }
            prev = Some(row);
        }
        let v = &b.mesh.vertices_earth;
        b.mesh.lid_panels = lid
            .into_iter()
            .filter_map(normalise)
            .filter(|p| area_vector(v, p).norm() > tiny)
            .collect();
    }
    if options.above_waterline {
        // built after everything else, so that the wetted panels and their vertex ids are
        // the same with and without the dry panels
        let mut sides: Vec<Vec<Station>> = vec![Vec::new(); if half { 1 } else { 2 }];
        // not from a point section under water (a bulb's nose)
        let at_water = |s: &&Station| {
            let end = s.sec.arc[s.sec.arc.len() - 1];
            s.sec.depth.at(end) >= -0.05 * h
        };
        for s in st.iter().filter(at_water) {
            let last = s.ids.len() - 1;
            let ends = [
                (true, s.sec.arc[s.sec.arc.len() - 1], s.ids[last]),
                (false, s.sec.arc[0], s.ids[0]),
            ];
            for (side, &(port, w, wid)) in sides.iter_mut().zip(&ends) {
                let (arc, spoke) = dry_arc(&slicer, s.sec.x, s.tie, half, w, port);
                let res = resample(&arc, &spoke, h, angle, options.smooth);
                let n = res.pts.len();
                let ids: Vec<u32> = (0..n)
                    .map(|k| {
                        let shared = if port { k == 0 } else { k + 1 == n };
                        if shared {
                            wid
                        } else {
                            b.vertex(s.sec.x, res.pts[k])
                        }
                    })
                    .collect();
                let sec = WetSection {
                    arc,
                    spoke,
                    ..s.sec.clone()
                };
                side.push(Station {
                    sec,
                    res,
                    ids,
                    tie: s.tie,
                });
            }
        }
        let mut dry = Vec::new();
        for side in &sides {
            for w in side.windows(2) {
                strip(&w[0].res, &w[0].ids, &w[1].res, &w[1].ids, &mut dry);
            }
        }
        let v = &b.mesh.vertices_earth;
        b.mesh.dry_panels = dry
            .into_iter()
            .filter_map(normalise)
            .filter(|p| area_vector(v, p).norm() > tiny)
            .collect();
    }
    let knuckles = slices
        .iter()
        .flat_map(|s| &s.lines)
        .map(|l| l.res.knuckles.len())
        .sum();
    Ok(Built {
        mesh: b.mesh,
        sections: slices.len(),
        knuckles,
        warnings,
        patch_panels,
        patch_area_m2,
    })
}
