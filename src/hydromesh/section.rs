//! Transverse sections of the hull surface: the cut of the triangulated surface by a plane
//! `x_model = c`, chained into polylines, the wetted arc of a section, its knuckles, and
//! its resampling by arc length.
//!
//! Points of a section are `[y, z]` in the model frame (m), in the plane `x_model = c`.

use std::collections::HashMap;

use nalgebra::{Point3, Vector3};

use crate::hydrostatics::{FloatingPosition, TriSurface};

/// A point of a section: `[y, z]` (m, model frame) in the plane `x_model = c`.
pub(crate) type P2 = [f64; 2];

fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}
pub(crate) fn dist(a: P2, b: P2) -> f64 {
    let d = sub(a, b);
    (d[0] * d[0] + d[1] * d[1]).sqrt()
}
pub(crate) fn lerp(a: P2, b: P2, t: f64) -> P2 {
    [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
}

/// The earth depth of section points: `d(y, z) = z_earth` of the model point `(c, y, z)`
/// at a floating position (linear in y and z for a fixed c).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Depth {
    pub c0: f64,
    pub cy: f64,
    pub cz: f64,
}

impl Depth {
    pub fn new(pose: &FloatingPosition, x: f64) -> Depth {
        let r = pose.rotation();
        let m = r.matrix();
        Depth {
            c0: m[(2, 0)] * x - pose.sinkage_m,
            cy: m[(2, 1)],
            cz: m[(2, 2)],
        }
    }
    pub fn at(&self, p: P2) -> f64 {
        self.c0 + self.cy * p[0] + self.cz * p[1]
    }
    /// The z on the line y = `y` where the depth is `d` (the vertical of the section
    /// plane; `cz` is the cosine of the tilt, never near zero for a floating ship).
    pub fn z_at(&self, y: f64, d: f64) -> f64 {
        (d - self.c0 - self.cy * y) / self.cz
    }
}

/// A polyline of a cut.
#[derive(Debug, Clone)]
pub(crate) struct Chain {
    pub pts: Vec<P2>,
    /// Per point: true when it lies on an edge to a quadrilateral's centre (a "spoke"
    /// of the split, not an edge of the FEM mesh).
    pub spoke: Vec<bool>,
    pub closed: bool,
}

impl Chain {
    fn extent(&self) -> f64 {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in &self.pts {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if self.pts.is_empty() {
            0.0
        } else {
            dist(lo, hi)
        }
    }
}

/// Cuts the triangles of a hull surface by transverse planes.
pub(crate) struct Slicer {
    pts: Vec<Point3<f64>>,
    tris: Vec<[u32; 3]>,
    /// Points from this index on are quadrilateral centres (see [`TriSurface`]).
    corner_points: u32,
    bins: Vec<Vec<u32>>,
    x0: f64,
    dx: f64,
    /// Model x range of the surface (m).
    pub x_range: (f64, f64),
    /// A length scale of the surface (m): its bounding-box diagonal.
    pub scale: f64,
}

impl Slicer {
    pub fn new(tri: &TriSurface) -> Slicer {
        let pts = tri.points_model.clone();
        let tris = tri.triangles.clone();
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for p in &pts {
            lo = lo.inf(&p.coords);
            hi = hi.sup(&p.coords);
        }
        let nbins = (tris.len() / 8).clamp(1, 4096);
        let (x0, x1) = (lo.x, hi.x);
        let dx = ((x1 - x0) / nbins as f64).max(f64::MIN_POSITIVE);
        let mut bins = vec![Vec::new(); nbins];
        for (i, t) in tris.iter().enumerate() {
            let [a, b, c] = t.map(|k| pts[k as usize]);
            let (xa, xb) = (a.x.min(b.x).min(c.x), a.x.max(b.x).max(c.x));
            let ka = (((xa - x0) / dx) as usize).min(nbins - 1);
            let kb = (((xb - x0) / dx) as usize).min(nbins - 1);
            for bin in &mut bins[ka..=kb] {
                bin.push(i as u32);
            }
        }
        Slicer {
            pts,
            tris,
            corner_points: tri.corner_points as u32,
            bins,
            x0,
            dx,
            x_range: (x0, x1),
            scale: (hi - lo).norm().max(f64::MIN_POSITIVE),
        }
    }

    /// The polylines of the cut at `x_model = c`. A vertex exactly on the plane counts as
    /// aft of it (`ties_forward = false`) or forward of it: at the aft end of the surface
    /// the first choice, at the forward end the second one gives the boundary of an end
    /// wall lying in the plane. Chains run counter-clockwise seen from +x (keel → port →
    /// deck → starboard): the outward normal is on the right of the direction of travel.
    pub fn cut(&self, c: f64, ties_forward: bool) -> Vec<Chain> {
        let nb = self.bins.len();
        let k = (((c - self.x0) / self.dx).max(0.0) as usize).min(nb - 1);
        let fwd = |x: f64| if ties_forward { x >= c } else { x > c };
        // segment: start edge, end edge, start point, end point
        let mut segs: Vec<([u32; 2], [u32; 2], P2, P2)> = Vec::new();
        let spoke = |k: [u32; 2]| k[1] >= self.corner_points;
        let point = |a: u32, b: u32| -> P2 {
            let (a, b) = (a.min(b), a.max(b));
            let (pa, pb) = (self.pts[a as usize], self.pts[b as usize]);
            let t = (c - pa.x) / (pb.x - pa.x);
            [pa.y + t * (pb.y - pa.y), pa.z + t * (pb.z - pa.z)]
        };
        let key = |a: u32, b: u32| [a.min(b), a.max(b)];
        for &ti in &self.bins[k] {
            let t = self.tris[ti as usize];
            let s = t.map(|v| fwd(self.pts[v as usize].x));
            if s[0] == s[1] && s[1] == s[2] {
                continue;
            }
            let lone = if s[0] != s[1] && s[0] != s[2] {
                0
            } else if s[1] != s[0] && s[1] != s[2] {
                1
            } else {
                2
            };
            let (v, v1, v2) = (t[lone], t[(lone + 1) % 3], t[(lone + 2) % 3]);
            let (kp, kq) = (key(v, v1), key(v, v2));
            let (p, q) = (point(v, v1), point(v, v2));
            if s[lone] {
                segs.push((kp, kq, p, q));
            } else {
                segs.push((kq, kp, q, p));
            }
        }
        let mut by_start: HashMap<[u32; 2], usize> = HashMap::with_capacity(segs.len());
        for (i, s) in segs.iter().enumerate() {
            by_start.entry(s.0).or_insert(i);
        }
        let next: Vec<Option<usize>> = segs.iter().map(|s| by_start.get(&s.1).copied()).collect();
        let mut has_pred = vec![false; segs.len()];
        for n in next.iter().flatten() {
            has_pred[*n] = true;
        }
        let mut used = vec![false; segs.len()];
        let mut chains = Vec::new();
        let order: Vec<usize> = (0..segs.len())
            .filter(|&i| !has_pred[i])
            .chain((0..segs.len()).filter(|&i| has_pred[i]))
            .collect();
        let tol = 1e-9 * self.scale;
        for start in order {
            if used[start] {
                continue;
            }
            let mut pts = vec![segs[start].2];
            let mut sp = vec![spoke(segs[start].0)];
            let mut i = start;
            let mut closed = false;
            loop {
                used[i] = true;
                let e = segs[i].3;
                let es = spoke(segs[i].1);
                match next[i] {
                    Some(n) if n == start => {
                        closed = true;
                        break;
                    }
                    Some(n) if !used[n] => {
                        push_distinct(&mut pts, &mut sp, e, es, tol);
                        i = n;
                    }
                    _ => {
                        push_distinct(&mut pts, &mut sp, e, es, tol);
                        break;
                    }
                }
            }
            if closed && pts.len() > 1 && dist(pts[0], *pts.last().unwrap_or(&pts[0])) <= tol {
                pts.pop();
                let last = sp.pop().unwrap_or(false);
                sp[0] &= last;
            }
            chains.push(Chain {
                pts,
                spoke: sp,
                closed,
            });
        }
        chains
    }

    /// The surface's facets (its FEM triangles, and its quadrilaterals rebuilt from their
    /// four triangles about the corner mean) that reach into the slab
    /// `xa ≤ x_model ≤ xb`, corners in the model frame (m), outward.
    pub fn facets_between(&self, xa: f64, xb: f64) -> Vec<Vec<Point3<f64>>> {
        let nb = self.bins.len();
        let bin = |x: f64| (((x - self.x0) / self.dx).max(0.0) as usize).min(nb - 1);
        let centre = |i: usize| self.tris[i][2];
        // each triangle by the first triangle of its facet
        let first = |i: usize| {
            let mut i = i;
            if centre(i) >= self.corner_points {
                while i > 0 && centre(i - 1) == centre(i) {
                    i -= 1;
                }
            }
            i
        };
        let mut ids: Vec<usize> = (bin(xa)..=bin(xb))
            .flat_map(|k| self.bins[k].iter().map(|&i| first(i as usize)))
            .collect();
        ids.sort_unstable();
        ids.dedup();
        ids.into_iter()
            .map(|i| {
                if centre(i) >= self.corner_points {
                    (i..self.tris.len())
                        .take_while(|&j| centre(j) == centre(i))
                        .map(|j| self.pts[self.tris[j][0] as usize])
                        .collect()
                } else {
                    self.tris[i].iter().map(|&v| self.pts[v as usize]).collect()
                }
            })
            .filter(|f: &Vec<Point3<f64>>| {
                let lo = f.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
                let hi = f.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
                hi >= xa && lo <= xb
            })
            .collect()
    }

    /// True when the surface is its own mirror image about y = 0 at the sampled
    /// stations: every point of every cut lies within `1e-6 ×` the surface's size of the
    /// mirrored cut.
    pub fn mirror_symmetric(&self, stations: &[f64]) -> bool {
        let tol = 1e-6 * self.scale;
        for &c in stations {
            // against every chain of the cut: the mirror image of a piece off the
            // centreline (a skeg, a second hull) is another piece
            let chains = self.cut(c, false);
            let distance = |p: P2, chain: &Chain| {
                let n = chain.pts.len();
                let segs = if chain.closed { n } else { n.saturating_sub(1) };
                (0..segs.max(1))
                    .map(|s| point_segment(p, chain.pts[s], chain.pts[(s + 1) % n]))
                    .fold(f64::INFINITY, f64::min)
            };
            for chain in &chains {
                for p in &chain.pts {
                    let m = [-p[0], p[1]];
                    // its own chain first: the other chains only for a piece off the
                    // centreline
                    if distance(m, chain) > tol && chains.iter().all(|o| distance(m, o) > tol) {
                        return false;
                    }
                }
            }
        }
        true
    }
}

fn push_distinct(pts: &mut Vec<P2>, sp: &mut Vec<bool>, p: P2, spoke: bool, tol: f64) {
    if pts.last().is_none_or(|&q| dist(p, q) > tol) {
        pts.push(p);
        sp.push(spoke);
    } else if let Some(last) = sp.last_mut() {
        *last &= spoke;
    }
}

fn point_segment(p: P2, a: P2, b: P2) -> f64 {
    let ab = sub(b, a);
    let l2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    dist(p, lerp(a, b, t))
}

/// A polyline with a flag per point (see [`Chain::spoke`]).
pub(crate) type Flagged = (Vec<P2>, Vec<bool>);

/// The maximal pieces of a polyline where `g ≤ 0`, with the points where g changes sign
/// interpolated on the segments. A closed polyline with g ≤ 0 everywhere comes back
/// whole, as one piece whose first point is repeated at its end.
fn pieces_where(pts: &[P2], sp: &[bool], closed: bool, g: impl Fn(P2) -> f64) -> Vec<Flagged> {
    let n = pts.len();
    if n == 0 {
        return Vec::new();
    }
    let gv: Vec<f64> = pts.iter().map(|&p| g(p)).collect();
    let cut = |a: usize, b: usize| {
        let t = gv[a] / (gv[a] - gv[b]);
        lerp(pts[a], pts[b], t.clamp(0.0, 1.0))
    };
    let (start, count) = if closed {
        match gv.iter().position(|&v| v > 0.0) {
            Some(s) => (s, n + 1),
            None => {
                let mut whole = pts.to_vec();
                whole.push(pts[0]);
                let mut f = sp.to_vec();
                f.push(sp[0]);
                return vec![(whole, f)];
            }
        }
    } else {
        (0, n)
    };
    let mut out = Vec::new();
    let mut cur: Option<Flagged> = None;
    for k in 0..count {
        let i = (start + k) % n;
        let inside = gv[i] <= 0.0;
        if k > 0 {
            let prev = (start + k - 1) % n;
            let was = gv[prev] <= 0.0;
            if was && !inside {
                if let Some(mut c) = cur.take() {
                    c.0.push(cut(prev, i));
                    c.1.push(false);
                    out.push(c);
                }
            } else if !was && inside {
                cur = Some((vec![cut(i, prev)], vec![false]));
            }
        } else if inside {
            cur = Some((Vec::new(), Vec::new()));
        }
        if inside && let Some(c) = cur.as_mut() {
            c.0.push(pts[i]);
            c.1.push(sp[i]);
        }
    }
    if let Some(c) = cur {
        out.push(c);
    }
    out
}

/// The wetted part of one transverse section: its main arc, the one the lid, the end caps
/// and the panels above the waterline are built on.
#[derive(Debug, Clone)]
pub(crate) struct WetSection {
    /// Station (m, model x).
    pub x: f64,
    /// The wetted arc, `[y, z]` model (m): for a half mesh from the keel on the
    /// centreline to the port waterline; for a full mesh from the starboard waterline
    /// round the keel to the port waterline. One point when the section is a point.
    pub arc: Vec<P2>,
    /// Per point of `arc`: a spoke point (see [`Chain::spoke`]), not used for knuckles.
    pub spoke: Vec<bool>,
    /// Depth function of the section plane.
    pub depth: Depth,
}

/// A wetted piece of a cut besides the main arc: a bulb's loop, a sole piece under a
/// propeller aperture, a second hull, an appendage.
#[derive(Debug, Clone)]
pub(crate) struct Piece {
    /// `[y, z]` model (m), counter-clockwise seen from +x as the cut runs. A loop
    /// (`closed`) starts at its lowest point and repeats it at its end.
    pub pts: Vec<P2>,
    /// Per point: a spoke point (see [`Chain::spoke`]).
    pub spoke: Vec<bool>,
    /// A closed loop wholly under water (full mesh), its first point repeated last.
    pub closed: bool,
    /// An end of the piece is on the calm water.
    pub waterline: bool,
}

/// Every wetted piece of a cut: the main arc (the deepest piece reaching the calm
/// water) and the others.
#[derive(Debug, Clone)]
pub(crate) struct WetCut {
    /// The main arc; `None` when no piece reaches the water (only a bulb's loop, say).
    pub main: Option<WetSection>,
    /// The other pieces, longer than 1e-6 of the hull's size.
    pub others: Vec<Piece>,
}

/// Every wetted piece of the cut at `x` (see [`WetCut`]).
pub(crate) fn wet_cut(
    slicer: &Slicer,
    pose: &FloatingPosition,
    x: f64,
    ties_forward: bool,
    half: bool,
) -> WetCut {
    let depth = Depth::new(pose, x);
    let tol = 1e-9 * slicer.scale;
    let chains = slicer.cut(x, ties_forward);
    let mut found: Vec<Flagged> = Vec::new();
    for chain in &chains {
        if chain.pts.iter().all(|&p| depth.at(p) > 0.0) {
            continue;
        }
        let (lo, hi) = chain
            .pts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                (l.min(p[0]), h.max(p[0]))
            });
        let reaches_water = chain.pts.iter().any(|&p| depth.at(p) >= 0.0);
        if hi - lo <= tol.max(1e-9 * chain.extent()) {
            if !reaches_water {
                // a point or line under water (a bulb's tip): nothing to mesh here
                continue;
            }
            // a section of no breadth (a stem or sternpost on the centreline): the
            // straight line from its lowest point to the waterline
            let y = chain.pts[0][0];
            let low = chain
                .pts
                .iter()
                .copied()
                .fold([y, f64::INFINITY], |a, p| if p[1] < a[1] { p } else { a });
            let wl = [y, depth.z_at(y, 0.0)];
            if depth.at(low) < 0.0 && wl[1] > low[1] {
                found.push(if half {
                    (vec![low, wl], vec![false; 2])
                } else {
                    (vec![wl, low, wl], vec![false; 3])
                });
            }
            continue;
        }
        let sides: Vec<Flagged> = if half {
            pieces_where(&chain.pts, &chain.spoke, chain.closed, |p| -p[0])
        } else {
            vec![(chain.pts.clone(), chain.spoke.clone())]
        };
        for (pts, sp) in sides {
            let closed = !half && chain.closed;
            for (mut w, mut f) in pieces_where(&pts, &sp, closed, |p| depth.at(p)) {
                // drop repeated points
                let mut k = 1;
                while k < w.len() {
                    if dist(w[k - 1], w[k]) <= tol {
                        f[k - 1] &= f[k];
                        w.remove(k);
                        f.remove(k);
                    } else {
                        k += 1;
                    }
                }
                if !w.is_empty() {
                    found.push((w, f));
                }
            }
        }
    }
    // an end on the calm water (the ends of pieces cut there are interpolated onto it)
    let on_water = |p: P2| depth.at(p).abs() <= 1e-7 * slicer.scale;
    let reaches = |w: &Flagged| {
        w.0.first().is_some_and(|&p| on_water(p)) || w.0.last().is_some_and(|&p| on_water(p))
    };
    // the main wetted piece: the deepest of those reaching the water
    let deepest = |w: &Flagged| {
        w.0.iter()
            .map(|&p| depth.at(p))
            .fold(f64::INFINITY, f64::min)
    };
    let best = (0..found.len())
        .filter(|&i| reaches(&found[i]))
        .min_by(|&a, &b| deepest(&found[a]).total_cmp(&deepest(&found[b])));
    let main = best.map(|best| {
        let (mut arc, mut spoke) = found[best].clone();
        if !half && arc.len() > 1 && arc[0][0] > arc[arc.len() - 1][0] + tol {
            arc.reverse();
            spoke.reverse();
        }
        if arc_length(&arc) <= tol {
            arc.truncate(1);
            spoke.truncate(1);
        }
        WetSection {
            x,
            arc,
            spoke,
            depth,
        }
    });
    let others = found
        .into_iter()
        .enumerate()
        .filter(|(i, w)| Some(*i) != best && arc_length(&w.0) > 1e-6 * slicer.scale)
        .map(|(_, (mut pts, mut spoke))| {
            let waterline = on_water(pts[0]) || on_water(pts[pts.len() - 1]);
            let closed = !waterline && pts.len() > 2 && dist(pts[0], pts[pts.len() - 1]) <= tol;
            if closed {
                // start at the lowest point (then the leftmost), so that the loops of
                // neighbouring stations start at corresponding points
                pts.pop();
                spoke.pop();
                let start = (0..pts.len())
                    .min_by(|&a, &b| {
                        pts[a][1]
                            .total_cmp(&pts[b][1])
                            .then(pts[a][0].total_cmp(&pts[b][0]))
                    })
                    .unwrap_or(0);
                pts.rotate_left(start);
                spoke.rotate_left(start);
                pts.push(pts[0]);
                spoke.push(spoke[0]);
            }
            Piece {
                pts,
                spoke,
                closed,
                waterline,
            }
        })
        .collect();
    WetCut { main, others }
}

/// The dry part of a section on one side: from the wetted arc's waterline end `w` up the
/// cut to the deck edge, `[y, z]` model with spoke flags, starting at `w`.
///
/// The cut polyline through `w` is followed upward (forward along the chain on the port
/// side, `port = true`; backward on the starboard side) and stops at the deck edge: the
/// first vertex after which the cut goes down (model z falling) or turns inboard at less
/// than 45° to the horizontal (a deck, not a tumblehome side), or where the chain ends
/// (a shell without a deck). For a half mesh it also stops on the centreline. When no
/// cut passes through `w` (within 1e-6 of the hull's size) the dry part is `w` alone.
pub(crate) fn dry_arc(
    slicer: &Slicer,
    x: f64,
    ties_forward: bool,
    half: bool,
    w: P2,
    port: bool,
) -> Flagged {
    let tol = 1e-9 * slicer.scale;
    let mut out: Flagged = (vec![w], vec![false]);
    let chains = slicer.cut(x, ties_forward);
    // the chain segment nearest to w
    let mut best: Option<(usize, usize, f64)> = None;
    for (ci, c) in chains.iter().enumerate() {
        let n = c.pts.len();
        let segs = if c.closed { n } else { n.saturating_sub(1) };
        for s in 0..segs {
            let d = point_segment(w, c.pts[s], c.pts[(s + 1) % n]);
            if best.is_none_or(|b| d < b.2) {
                best = Some((ci, s, d));
            }
        }
    }
    let Some((ci, s, d)) = best else {
        return out;
    };
    if d > 1e-6 * slicer.scale {
        return out;
    }
    let c = &chains[ci];
    let n = c.pts.len();
    // outboard: +y walking forward on the port side, −y walking backward on starboard
    let side = if port { 1.0 } else { -1.0 };
    let mut k = if port { (s + 1) % n } else { s };
    let mut cur = w;
    for step in 0..n {
        let nx = c.pts[k];
        let d = sub(nx, cur);
        let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
        if len > tol {
            let inboard = -side * d[0];
            if d[1] <= 0.0 || (inboard > 0.0 && d[1] < inboard) {
                break;
            }
            if half && nx[0] < 0.0 {
                if cur[0] > tol {
                    let t = cur[0] / (cur[0] - nx[0]);
                    out.0.push(lerp(cur, nx, t));
                    out.1.push(false);
                }
                break;
            }
            out.0.push(nx);
            out.1.push(c.spoke[k]);
            cur = nx;
        }
        // the next vertex along the walk
        let last = if port { k + 1 == n } else { k == 0 };
        if last && !c.closed || step + 1 == n {
            break;
        }
        k = if port { (k + 1) % n } else { (k + n - 1) % n };
    }
    if !port {
        out.0.reverse();
        out.1.reverse();
    }
    out
}

pub(crate) fn arc_length(p: &[P2]) -> f64 {
    p.windows(2).map(|w| dist(w[0], w[1])).sum()
}

/// A section resampled by arc length with its knuckles kept.
#[derive(Debug, Clone)]
pub(crate) struct Resampled {
    /// The points (m, model `[y, z]`).
    pub pts: Vec<P2>,
    /// Arc-length fraction of each point, 0 at the first, 1 at the last.
    pub u: Vec<f64>,
    /// The interior knuckles: index into `pts` and the signed turning angle (rad,
    /// positive counter-clockwise seen from +x).
    pub knuckles: Vec<(usize, f64)>,
}

/// Signed turning angles (rad) at the interior vertices of a polyline.
fn turning(p: &[P2]) -> Vec<f64> {
    let mut t = vec![0.0; p.len()];
    for i in 1..p.len().saturating_sub(1) {
        let a = sub(p[i], p[i - 1]);
        let b = sub(p[i + 1], p[i]);
        t[i] = (a[0] * b[1] - a[1] * b[0]).atan2(a[0] * b[0] + a[1] * b[1]);
    }
    t
}

/// Finds the knuckles of `arc` and resamples it: each stretch between two knuckles (or
/// an end) is divided into `max(1, ⌈length / h⌉)` equal arc-length steps, along the cut
/// polyline itself or, with `smooth`, along the centripetal Catmull–Rom curve through
/// the stretch's FEM-edge points (see [`catmull_rom_polyline`]). Knuckles and ends are
/// kept exactly either way.
///
/// A vertex is a knuckle when its turning angle is at least `angle_min` (rad) and at
/// least twice the smaller turning of its two neighbouring vertices (an end counts as
/// no neighbour), or at least `4 × angle_min`: a smooth curve turns by about as much at
/// every vertex, a knuckle turns much more than its neighbours. Only points on edges of
/// the FEM mesh count (not those on the spokes of a split quadrilateral). A knuckle
/// closer than `h / 5` along the arc to an end or to a stronger knuckle is not kept.
pub(crate) fn resample(
    arc: &[P2],
    spoke: &[bool],
    h: f64,
    angle_min: f64,
    smooth: bool,
) -> Resampled {
    if arc.len() < 2 {
        return Resampled {
            pts: arc.to_vec(),
            u: vec![0.0; arc.len()],
            knuckles: Vec::new(),
        };
    }
    // merge vertices closer than a small fraction of the panel size
    let mut p: Vec<P2> = vec![arc[0]];
    let mut sp: Vec<bool> = vec![false];
    for (k, &q) in arc.iter().enumerate().take(arc.len() - 1).skip(1) {
        let qs = spoke.get(k).copied().unwrap_or(false);
        let n = p.len();
        if dist(q, p[n - 1]) > 1e-4 * h {
            p.push(q);
            sp.push(qs);
        } else if n > 1 && sp[n - 1] && !qs {
            // of two points a cut puts next to an FEM node, keep the one on an FEM edge
            p[n - 1] = q;
            sp[n - 1] = false;
        }
    }
    let last = arc[arc.len() - 1];
    if p.len() > 1 && dist(last, p[p.len() - 1]) <= 1e-4 * h {
        p.pop();
        sp.pop();
    }
    p.push(last);
    sp.push(false);
    let n = p.len();
    // cumulative arc length
    let mut s = vec![0.0; n];
    for i in 1..n {
        s[i] = s[i - 1] + dist(p[i - 1], p[i]);
    }
    // turning on the FEM-edge points only (spoke points lie inside FEM elements)
    let fem: Vec<usize> = (0..n).filter(|&i| !sp[i]).collect();
    let fp: Vec<P2> = fem.iter().map(|&i| p[i]).collect();
    let fth = turning(&fp);
    let mut th = vec![0.0; n];
    for (k, &i) in fem.iter().enumerate() {
        th[i] = fth[k];
    }
    let m = fem.len();
    let mut cand: Vec<(usize, f64)> = Vec::new();
    for k in 1..m.saturating_sub(1) {
        let a = fth[k].abs();
        let left = if k > 1 { Some(fth[k - 1].abs()) } else { None };
        let right = if k + 2 < m {
            Some(fth[k + 1].abs())
        } else {
            None
        };
        let neighbour = match (left, right) {
            (Some(l), Some(r)) => l.min(r),
            (Some(v), None) | (None, Some(v)) => v,
            (None, None) => 0.0,
        };
        if a >= 4.0 * angle_min || (a >= angle_min && a >= 2.0 * neighbour) {
            cand.push((fem[k], a));
        }
    }
    // a knuckle closer than h/5 (along the arc) to an end or to a stronger knuckle is
    // not kept: it would leave a row of slivers (a narrow flat keel closing at the bow)
    cand.sort_by(|x, y| y.1.total_cmp(&x.1));
    let mut breaks = vec![0usize, n - 1];
    for (i, _) in cand {
        if breaks.iter().all(|&b| (s[b] - s[i]).abs() >= 0.2 * h) {
            breaks.push(i);
        }
    }
    breaks.sort_unstable();
    breaks.dedup();
    // each stretch between breaks as a polyline to resample: the cut itself, or a dense
    // sampling of the smooth curve through its FEM-edge points
    let stretches: Vec<Vec<P2>> = breaks
        .windows(2)
        .map(|w| {
            let raw = &p[w[0]..=w[1]];
            if smooth {
                let knots: Vec<P2> = (w[0]..=w[1])
                    .filter(|&i| i == w[0] || i == w[1] || !sp[i])
                    .map(|i| p[i])
                    .collect();
                catmull_rom_polyline(&knots, 8)
            } else {
                raw.to_vec()
            }
        })
        .collect();
    let lens: Vec<f64> = stretches.iter().map(|q| arc_length(q)).collect();
    let total = lens.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    let mut pts = vec![p[0]];
    let mut u = vec![0.0];
    let mut knuckles = Vec::new();
    let mut start = 0.0;
    for (k, (q, &len)) in stretches.iter().zip(&lens).enumerate() {
        let b = breaks[k + 1];
        let m = ((len / h - 1e-9).ceil() as usize).max(1);
        let mut acc = 0.0;
        let mut seg = 0;
        for j in 1..m {
            let target = len * j as f64 / m as f64;
            while seg + 2 < q.len() && acc + dist(q[seg], q[seg + 1]) < target {
                acc += dist(q[seg], q[seg + 1]);
                seg += 1;
            }
            let l = dist(q[seg], q[seg + 1]);
            let t = if l > 0.0 {
                ((target - acc) / l).clamp(0.0, 1.0)
            } else {
                0.0
            };
            pts.push(lerp(q[seg], q[seg + 1], t));
            u.push((start + target) / total);
        }
        start += len;
        pts.push(p[b]);
        u.push(start / total);
        if b != n - 1 {
            knuckles.push((pts.len() - 1, th[b]));
        }
    }
    Resampled { pts, u, knuckles }
}

/// A dense polyline (`per_segment` pieces per knot interval) along the centripetal
/// Catmull–Rom curve through `knots` (α = ½, Barry–Goldman form): C¹, through every knot,
/// no cusps or self-intersections within a segment. At the ends the missing neighbour is
/// the mirror image of the inner one (`2 p₀ − p₁`), so a straight stretch stays straight
/// and the end tangent is the chord's.
pub(crate) fn catmull_rom_polyline(knots: &[P2], per_segment: usize) -> Vec<P2> {
    let n = knots.len();
    if n < 3 {
        return knots.to_vec();
    }
    let get = |i: isize| -> P2 {
        if i < 0 {
            let (a, b) = (knots[0], knots[1]);
            [2.0 * a[0] - b[0], 2.0 * a[1] - b[1]]
        } else if i as usize >= n {
            let (a, b) = (knots[n - 1], knots[n - 2]);
            [2.0 * a[0] - b[0], 2.0 * a[1] - b[1]]
        } else {
            knots[i as usize]
        }
    };
    let mut out = Vec::with_capacity((n - 1) * per_segment + 1);
    out.push(knots[0]);
    for i in 0..n - 1 {
        let p = [
            get(i as isize - 1),
            get(i as isize),
            get(i as isize + 1),
            get(i as isize + 2),
        ];
        let mut t = [0.0; 4];
        for k in 1..4 {
            t[k] = t[k - 1] + dist(p[k - 1], p[k]).sqrt().max(1e-12);
        }
        let mix = |a: P2, b: P2, ta: f64, tb: f64, x: f64| lerp(a, b, (x - ta) / (tb - ta));
        for j in 1..per_segment {
            let x = t[1] + (t[2] - t[1]) * j as f64 / per_segment as f64;
            let a1 = mix(p[0], p[1], t[0], t[1], x);
            let a2 = mix(p[1], p[2], t[1], t[2], x);
            let a3 = mix(p[2], p[3], t[2], t[3], x);
            let b1 = mix(a1, a2, t[0], t[2], x);
            let b2 = mix(a2, a3, t[1], t[3], x);
            out.push(mix(b1, b2, t[1], t[2], x));
        }
        out.push(knots[i + 1]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pieces_of_a_closed_square() {
        // square (0,0)-(2,0)-(2,2)-(0,2), keep y ≤ 1
        let sq = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
        let p = pieces_where(&sq, &[false; 4], true, |q| q[0] - 1.0);
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].0, vec![[1.0, 2.0], [0.0, 2.0], [0.0, 0.0], [1.0, 0.0]]);
    }

    #[test]
    fn catmull_rom_follows_a_circle_and_keeps_lines_straight() {
        // knots every 15° on the unit circle: the chords sag by 1 − cos 7.5° = 8.6e-3
        let knots: Vec<P2> = (0..=6)
            .map(|k| {
                let a = (15.0 * k as f64).to_radians();
                [a.cos(), a.sin()]
            })
            .collect();
        let c = catmull_rom_polyline(&knots, 8);
        assert_eq!(c.len(), 6 * 8 + 1);
        for k in 0..=6 {
            assert_eq!(c[8 * k], knots[k]);
        }
        // away from the mirrored end neighbours the curve stays within 1e-3 of the circle
        for q in &c[8..c.len() - 8] {
            let r = (q[0] * q[0] + q[1] * q[1]).sqrt();
            assert!((r - 1.0).abs() < 1e-3, "{r}");
        }
        let line: Vec<P2> = [0.0, 0.3, 1.0, 1.2, 2.0]
            .iter()
            .map(|&t| [t, 2.0 * t])
            .collect();
        for q in catmull_rom_polyline(&line, 8) {
            assert!((q[1] - 2.0 * q[0]).abs() < 1e-12, "{q:?}");
        }
        // smoothing keeps the knuckle and the ends exactly
        let chine = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [2.0, 2.0]];
        let r = resample(&chine, &[false; 5], 0.5, 5f64.to_radians(), true);
        assert_eq!(r.knuckles.len(), 1);
        assert_eq!(r.pts[r.knuckles[0].0], [2.0, 0.0]);
        assert!(
            r.pts.iter().all(|p| p[0] == 2.0 || p[1] == 0.0),
            "{:?}",
            r.pts
        );
    }

    #[test]
    fn knuckles_of_a_chine_and_none_on_an_arc() {
        let chine = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [2.0, 2.0]];
        let r = resample(&chine, &[false; 5], 0.5, 5f64.to_radians(), false);
        assert_eq!(r.knuckles.len(), 1);
        assert_eq!(r.pts[r.knuckles[0].0], [2.0, 0.0]);
        assert_eq!(r.pts.len(), 9);
        let arc: Vec<P2> = (0..=20)
            .map(|k| {
                let a = std::f64::consts::FRAC_PI_2 * k as f64 / 20.0;
                [a.sin(), 1.0 - a.cos()]
            })
            .collect();
        let r = resample(&arc, &[false; 21], 0.2, 3f64.to_radians(), false);
        assert!(r.knuckles.is_empty(), "{:?}", r.knuckles);
    }
}
