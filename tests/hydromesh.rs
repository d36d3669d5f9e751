//! The hydro mesh: volumes against the analytic box and the FEM hull, knuckles kept,
//! the waterline on z = 0 under heel and trim, the symmetry decision, no self-crossing,
//! outward normals, file round trips, and Capytaine's volumes of committed meshes.

mod support;

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use nalgebra::{Point3, Vector3};
use seaload::fixture::{
    BargeParams, ContainershipParams, Fixture, FrigateParams, WigleyParams, barge, containership,
    frigate, wigley,
};
use seaload::hydromesh::{
    HydroMesh, MeshFormat, MeshOptions, PanelSize, Symmetry, build_mesh, read_mesh, write_mesh,
};
use seaload::hydrostatics::{FloatingPosition, Surface, TriSurface, submerged_mesh_earth};

fn pids(f: &Fixture) -> Vec<u32> {
    f.design
        .outer_shell_pids
        .iter()
        .chain(&f.design.weather_deck_pids)
        .copied()
        .collect()
}

fn surface(f: &Fixture) -> TriSurface {
    support::mesh::fixture_surface(f)
}

/// About `n` panels, whatever the volume error (the convergence studies here measure it).
fn panels(n: usize) -> MeshOptions {
    MeshOptions {
        size: PanelSize::Panels(n),
        max_volume_error_rel: f64::INFINITY,
        ..MeshOptions::default()
    }
}

fn level(f: &Fixture) -> FloatingPosition {
    FloatingPosition::level(f.design.draft_m)
}

fn coarse_frigate() -> Fixture {
    frigate(&FrigateParams {
        element_size_m: 2.4,
        ..FrigateParams::default()
    })
    .unwrap()
}

/// Panel edges as vertex pairs (smaller first) with their use count.
fn edges(list: &[[u32; 4]]) -> HashMap<(u32, u32), usize> {
    let mut e = HashMap::new();
    for p in list {
        let k = if HydroMesh::is_triangle(p) { 3 } else { 4 };
        for i in 0..k {
            let (a, b) = (p[i], p[(i + 1) % k]);
            *e.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    e
}

#[test]
fn barge_volume_is_exact_and_its_edges_are_mesh_lines() {
    let p = BargeParams::default();
    let f = barge(&p).unwrap();
    let r = build_mesh(&surface(&f), &level(&f), &MeshOptions::default()).unwrap();
    assert!(r.quality.symmetric);
    let exact = p.length_m * p.beam_m * p.draft_m;
    let v = r.mesh.volume_m3();
    assert!((v - exact).abs() <= 1e-10 * exact, "{v} vs {exact}");
    assert!((r.mesh.waterplane_area_m2() - p.length_m * p.beam_m).abs() < 1e-9);
    // the whole immersed box: every corner is a vertex, every panel lies in one face, and
    // the mesh edges on each of the 12 box edges cover it
    let m = r.mesh.full();
    let (l, hb, t) = (p.length_m, p.beam_m / 2.0, p.draft_m);
    let tol = 1e-9;
    for x in [0.0, l] {
        for y in [-hb, hb] {
            for z in [-t, 0.0] {
                let c = Point3::new(x, y, z);
                assert!(
                    m.vertices_earth.iter().any(|v| (v - c).norm() < tol),
                    "corner {c:?} is not a vertex"
                );
            }
        }
    }
    let faces: [(usize, f64); 5] = [(0, 0.0), (0, l), (1, -hb), (1, hb), (2, -t)];
    for pnl in &m.panels {
        let c = m.corners(pnl);
        assert!(
            faces
                .iter()
                .any(|&(k, val)| c.iter().all(|q| (q[k] - val).abs() < tol)),
            "panel {c:?} is not in one face of the box"
        );
    }
    let e = edges(&m.panels);
    let box_edges: Vec<(Point3<f64>, Point3<f64>)> = {
        let mut v = Vec::new();
        for y in [-hb, hb] {
            for z in [-t, 0.0] {
                v.push((Point3::new(0.0, y, z), Point3::new(l, y, z)));
            }
        }
        for x in [0.0, l] {
            for z in [-t, 0.0] {
                v.push((Point3::new(x, -hb, z), Point3::new(x, hb, z)));
            }
            for y in [-hb, hb] {
                v.push((Point3::new(x, y, -t), Point3::new(x, y, 0.0)));
            }
        }
        v
    };
    assert_eq!(box_edges.len(), 12);
    for (a, b) in box_edges {
        let dir = (b - a).normalize();
        let on = |q: &Point3<f64>| {
            let s = (q - a).dot(&dir);
            (q - a - s * dir).norm() < tol && s > -tol && s < (b - a).norm() + tol
        };
        let covered: f64 = e
            .keys()
            .filter(|(i, j)| {
                on(&m.vertices_earth[*i as usize]) && on(&m.vertices_earth[*j as usize])
            })
            .map(|(i, j)| (m.vertices_earth[*i as usize] - m.vertices_earth[*j as usize]).norm())
            .sum();
        assert!(
            (covered - (b - a).norm()).abs() < 1e-9,
            "edge {a:?}-{b:?}: mesh lines cover {covered} of {}",
            (b - a).norm()
        );
    }
}

/// Checks that the open boundary of the hull panels (edges used once) lies on z = 0, or
/// on y = 0 for a half mesh.
fn boundary_on_waterline(m: &HydroMesh) {
    let scale = 100.0;
    for ((a, b), n) in edges(&m.panels) {
        if n != 1 {
            continue;
        }
        let (pa, pb) = (m.vertices_earth[a as usize], m.vertices_earth[b as usize]);
        let on_wl = pa.z.abs() <= 1e-12 * scale && pb.z.abs() <= 1e-12 * scale;
        let on_sym = m.symmetric_y && pa.y == 0.0 && pb.y == 0.0;
        assert!(on_wl || on_sym, "open edge {pa:?}-{pb:?} off the waterline");
    }
}

#[test]
fn heeled_and_trimmed_waterline_is_on_z0_and_the_mesh_whole() {
    let p = BargeParams::default();
    let f = barge(&p).unwrap();
    let pose = FloatingPosition {
        sinkage_m: 3.0,
        heel_rad: 4f64.to_radians(),
        trim_rad: 1f64.to_radians(),
    };
    let tri = surface(&f);
    let r = build_mesh(&tri, &pose, &panels(1500)).unwrap();
    assert!(!r.quality.symmetric);
    assert!(!r.mesh.symmetric_y);
    boundary_on_waterline(&r.mesh);
    // both sides are there
    assert!(r.mesh.vertices_earth.iter().any(|v| v.y < -5.0));
    assert!(r.mesh.vertices_earth.iter().any(|v| v.y > 5.0));
    // a box cut by a plane is still meshed exactly
    assert!(r.quality.volume_error_rel.abs() < 1e-10, "{:?}", r.quality);
    assert!(r.quality.waterplane_area_error_rel.abs() < 1e-10);

    let f = coarse_frigate();
    let pose = FloatingPosition {
        sinkage_m: f.design.draft_m,
        heel_rad: 5f64.to_radians(),
        trim_rad: 0.5f64.to_radians(),
    };
    let r = build_mesh(&surface(&f), &pose, &panels(1200)).unwrap();
    assert!(!r.mesh.symmetric_y);
    boundary_on_waterline(&r.mesh);
    assert!(r.quality.volume_error_rel.abs() < 5e-3, "{:?}", r.quality);
    // level: a half mesh whose open edges are the waterline and the centreline
    let r = build_mesh(&surface(&f), &level(&f), &panels(1200)).unwrap();
    assert!(r.mesh.symmetric_y);
    boundary_on_waterline(&r.mesh);
}

#[test]
fn symmetry_is_decided_from_the_surface_and_the_heel() {
    let f = barge(&BargeParams::default()).unwrap();
    let mut s = Surface::from_shell_pids(&f.model, &pids(&f)).unwrap();
    let tri = TriSurface::new(&s).unwrap();
    assert!(
        build_mesh(&tri, &level(&f), &panels(400))
            .unwrap()
            .mesh
            .symmetric_y
    );
    let none = MeshOptions {
        symmetry: Symmetry::None,
        ..panels(400)
    };
    let whole = build_mesh(&tri, &level(&f), &none).unwrap();
    assert!(!whole.mesh.symmetric_y);
    assert!((whole.quality.volume - 2160.0).abs() < 1e-9);
    // port side 10 % wider: not its own mirror image, a whole mesh even upright
    for p in &mut s.points_model {
        if p.y > 0.0 {
            p.y *= 1.1;
        }
    }
    let tri = TriSurface::new(&s).unwrap();
    let r = build_mesh(&tri, &level(&f), &panels(400)).unwrap();
    assert!(!r.mesh.symmetric_y);
    assert!(
        (r.quality.volume - 60.0 * 12.6 * 3.0).abs() < 1e-8,
        "{}",
        r.quality.volume
    );
}

fn check_convergence(name: &str, f: &Fixture) -> Vec<(usize, f64, f64)> {
    let mut out = Vec::new();
    let tri = surface(f);
    let r = build_mesh(&tri, &level(f), &MeshOptions::default()).unwrap();
    println!(
        "{name}: {} knuckle points in {} sections",
        r.quality.knuckles, r.quality.sections
    );
    for n in [600, 2000, 6000] {
        let r = build_mesh(&tri, &level(f), &panels(n)).unwrap();
        out.push((
            r.quality.panels,
            r.quality.volume_error_rel,
            r.quality.waterplane_area_error_rel,
        ));
        println!(
            "{name} --panels {n}: {} panels, volume error {:+.3e}, waterplane area error {:+.3e}",
            r.quality.panels, r.quality.volume_error_rel, r.quality.waterplane_area_error_rel
        );
    }
    let default = out[1];
    assert!(default.1.abs() < 5e-3, "{name}: {out:?}");
    assert!(default.2.abs() < 5e-3, "{name}: {out:?}");
    assert!(
        out[0].1.abs() > out[1].1.abs() && out[1].1.abs() > out[2].1.abs(),
        "{name}: {out:?}"
    );
    assert!(out[0].2.abs() > out[2].2.abs(), "{name}: {out:?}");
    out
}

/// The table of formats/mesh.md: volume and waterplane-area errors with and without
/// smoothing. `cargo test --release --test hydromesh -- --ignored smoothing_table --nocapture`
#[test]
#[ignore = "prints the smoothing table of formats/mesh.md: run by hand in release"]
fn smoothing_table() {
    for (name, f) in [
        ("wigley", wigley(&WigleyParams::default()).unwrap()),
        ("frigate", frigate(&FrigateParams::default()).unwrap()),
    ] {
        let tri = surface(&f);
        for n in [600, 2000, 6000] {
            let mut row = format!("| {name} | {n} |");
            for smooth in [false, true] {
                let r = build_mesh(
                    &tri,
                    &level(&f),
                    &MeshOptions {
                        smooth,
                        ..panels(n)
                    },
                )
                .unwrap();
                let q = &r.quality;
                let analytic =
                    (q.volume - f.design.displacement_volume_m3) / f.design.displacement_volume_m3;
                let w = r.mesh.warps();
                let long =
                    r.mesh.panel_sizes_m().into_iter().fold(0.0, f64::max) / q.target_panel_size;
                eprintln!(
                    "{name} {n} smooth {smooth}: warp max {:.3e} mean {:.3e}, longest edge {long:.3} h",
                    q.warp_max,
                    w.iter().sum::<f64>() / w.len() as f64
                );
                row += &format!(
                    " {} | {:+.2e} | {:+.2e} | {:+.2e} | {:.2} / {:.3} |",
                    q.panels,
                    q.volume_error_rel,
                    analytic,
                    q.waterplane_area_error_rel,
                    q.aspect_ratio_max,
                    q.aspect_ratio_mean
                );
            }
            println!("{row}");
        }
    }
}

#[test]
fn smoothing_keeps_flat_faces_and_brings_the_wigley_closer_to_its_formula() {
    // the barge: flat faces and knuckles only, smoothing changes nothing
    let f = barge(&BargeParams::default()).unwrap();
    let opts = |smooth| MeshOptions {
        smooth,
        ..MeshOptions::default()
    };
    let r = build_mesh(&surface(&f), &level(&f), &opts(true)).unwrap();
    assert!(r.quality.volume_error_rel.abs() < 1e-10, "{:?}", r.quality);
    // the Wigley at its design draft: the curve through the FEM nodes is nearer the
    // analytic hull (4/9 L B T) than the FEM facets are
    let f = wigley(&WigleyParams {
        element_size_m: 2.0,
        ..WigleyParams::default()
    })
    .unwrap();
    let tri = surface(&f);
    let exact = f.design.displacement_volume_m3;
    let err = |smooth| {
        let r = build_mesh(&tri, &level(&f), &opts(smooth)).unwrap();
        ((r.quality.volume - exact) / exact).abs()
    };
    let (plain, smooth) = (err(false), err(true));
    assert!(
        smooth < 0.7 * plain,
        "smoothed {smooth:.3e}, plain {plain:.3e}"
    );
}

#[test]
fn wigley_and_frigate_volumes_converge() {
    check_convergence("wigley", &wigley(&WigleyParams::default()).unwrap());
    check_convergence("frigate", &frigate(&FrigateParams::default()).unwrap());
}

#[test]
fn frigate_skeg_and_transom_knuckles_are_kept() {
    let p = FrigateParams::default();
    let f = frigate(&p).unwrap();
    let tri = surface(&f);
    let r = build_mesh(&tri, &level(&f), &MeshOptions::default()).unwrap();
    let m = &r.mesh;
    // the skeg's knuckle: the flat-keel edge / skeg top Q at y = 0.035 B/2, at the height
    // of the bottom's rise, 0.62 T ((0.45 − ξ)/0.45)² (src/fixture/frigate.rs), which
    // stands above the skeg bottom for 0.05 < ξ < 0.12 (its y is exact, its z the
    // parabola to within the FEM stations' chord)
    let q = |x: f64| {
        let xi = x / p.length_m;
        let s = (0.45 - xi) / 0.45;
        [0.035 * p.beam_m / 2.0, 0.62 * p.draft_m * s * s - p.draft_m]
    };
    let mut on_skeg: Vec<(f64, u32)> = Vec::new();
    let mut stations: Vec<f64> = m
        .vertices_earth
        .iter()
        .map(|v| v.x)
        .filter(|x| *x > 0.06 * p.length_m && *x < 0.115 * p.length_m)
        .collect();
    stations.sort_by(f64::total_cmp);
    stations.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    assert!(stations.len() >= 4, "{stations:?}");
    for &x in &stations {
        let [y, z] = q(x);
        let hit = m.vertices_earth.iter().position(|v| {
            (v.x - x).abs() < 1e-9 && (v.y - y).abs() < 1e-9 && (v.z - z).abs() < 2e-3
        });
        let Some(i) = hit else {
            panic!("no mesh vertex on the skeg knuckle at x = {x}: want y {y}, z {z}");
        };
        on_skeg.push((x, i as u32));
    }
    // consecutive skeg knuckle vertices are joined by a panel edge
    let e = edges(&m.panels);
    for w in on_skeg.windows(2) {
        let (a, b) = (w[0].1, w[1].1);
        assert!(
            e.contains_key(&(a.min(b), a.max(b))),
            "skeg knuckle line broken at x = {}",
            w[0].0
        );
    }
    // the transom: panels facing aft lie in its plane and cover exactly the FEM
    // transom's wetted area (its edge K-Q-R is straight between knuckles)
    let aft = -Vector3::x();
    let mut cap_area = 0.0;
    for pnl in &m.panels {
        let a = m.area_vector(pnl);
        if a.norm() > 0.0 && a.normalize().dot(&aft) > 0.999 {
            assert!(m.corners(pnl).iter().all(|c| c.x.abs() < 1e-9));
            cap_area += a.norm();
        }
    }
    let transom = TriSurface::new(&Surface::from_shell_pids(&f.model, &[6]).unwrap()).unwrap();
    let (v, t) = submerged_mesh_earth(&transom, &level(&f));
    let fem: f64 = t
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|k| v[k as usize]);
            0.5 * (b - a).cross(&(c - a)).norm()
        })
        .sum::<f64>()
        / 2.0; // both halves of the FEM transom, the mesh holds the port half
    assert!(fem > 1.0);
    assert!(
        (cap_area - fem).abs() < 1e-9 * fem,
        "cap {cap_area} vs FEM transom {fem}"
    );
    assert!(m.vertices_earth.iter().all(|v| v.x > -1e-9));
}

// --- no crossing, outward normals ---

fn triangles_of(p: &[Point3<f64>]) -> Vec<[Point3<f64>; 3]> {
    if p.len() == 3 {
        vec![[p[0], p[1], p[2]]]
    } else {
        vec![[p[0], p[1], p[2]], [p[0], p[2], p[3]]]
    }
}

/// Separating-axis test for two triangles: true when they share a point beyond `tol`
/// (touching within `tol` counts as apart). Axes: the two normals, the nine edge cross
/// products and the six in-plane edge normals (for coplanar triangles).
fn triangles_intersect(a: &[Point3<f64>; 3], b: &[Point3<f64>; 3], tol: f64) -> bool {
    let ea = [a[1] - a[0], a[2] - a[1], a[0] - a[2]];
    let eb = [b[1] - b[0], b[2] - b[1], b[0] - b[2]];
    let na = ea[0].cross(&ea[1]);
    let nb = eb[0].cross(&eb[1]);
    // coplanar triangles are separated, if at all, by an in-plane edge normal
    let coplanar = na.cross(&nb).norm() <= 1e-12 * na.norm() * nb.norm()
        && b.iter()
            .all(|p| ((p - a[0]).dot(&na) / na.norm()).abs() <= tol);
    let mut axes = if coplanar { vec![] } else { vec![na, nb] };
    for x in &ea {
        if !coplanar {
            for y in &eb {
                axes.push(x.cross(y));
            }
        }
        axes.push(na.cross(x));
    }
    for y in &eb {
        axes.push(nb.cross(y));
    }
    for ax in axes {
        let l = ax.norm();
        if l < 1e-12 {
            continue;
        }
        let ax = ax / l;
        let pa = a.iter().map(|p| p.coords.dot(&ax));
        let pb = b.iter().map(|p| p.coords.dot(&ax));
        let (amin, amax) = pa.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
        let (bmin, bmax) = pb.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
        if amax < bmin + tol || bmax < amin + tol {
            return false;
        }
    }
    true
}

#[test]
fn separating_axis_test_sees_crossings() {
    let t =
        |a: [f64; 3], b: [f64; 3], c: [f64; 3]| [Point3::from(a), Point3::from(b), Point3::from(c)];
    let a = t([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
    assert!(triangles_intersect(
        &a,
        &t([0.2, 0.2, -1.0], [0.2, 0.2, 1.0], [0.3, 0.3, 1.0]),
        1e-9
    ));
    assert!(!triangles_intersect(
        &a,
        &t([0.2, 0.2, 0.1], [0.2, 0.2, 1.0], [0.3, 0.3, 1.0]),
        1e-9
    ));
    assert!(triangles_intersect(
        &a,
        &t([0.2, 0.2, 0.0], [2.0, 0.2, 0.0], [0.2, 2.0, 0.0]),
        1e-9
    ));
    assert!(!triangles_intersect(
        &a,
        &t([1.0, 1.0, 0.0], [2.0, 1.0, 0.0], [1.0, 2.0, 0.0]),
        1e-9
    ));
}

/// No two panels that share no vertex intersect (sweep on x, separating axes).
fn no_crossing(m: &HydroMesh, name: &str) {
    let all: Vec<[u32; 4]> = m
        .panels
        .iter()
        .chain(&m.lid_panels)
        .chain(&m.dry_panels)
        .copied()
        .collect();
    let boxes: Vec<(f64, f64, usize)> = all
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let c = m.corners(p);
            let lo = c.iter().map(|q| q.x).fold(f64::INFINITY, f64::min);
            let hi = c.iter().map(|q| q.x).fold(f64::NEG_INFINITY, f64::max);
            (lo, hi, i)
        })
        .collect();
    let mut order = boxes.clone();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    // overlaps below a micrometre are touching (the lid's edge lies on the hull; a
    // section cut within 1e-4 of the panel size of an FEM node merges two cut points)
    let tol = 1e-6;
    for (k, &(_, hi, i)) in order.iter().enumerate() {
        let ci = m.corners(&all[i]);
        let ti = triangles_of(&ci);
        let vi: HashSet<u32> = all[i].iter().copied().collect();
        for &(lo_j, _, j) in &order[k + 1..] {
            if lo_j > hi + tol {
                break;
            }
            if all[j].iter().any(|v| vi.contains(v)) {
                continue;
            }
            let cj = m.corners(&all[j]);
            let apart = (1..3).any(|k| {
                let (ilo, ihi) = ci
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), q| {
                        (l.min(q[k]), h.max(q[k]))
                    });
                let (jlo, jhi) = cj
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), q| {
                        (l.min(q[k]), h.max(q[k]))
                    });
                ihi < jlo + tol || jhi < ilo + tol
            });
            if apart {
                continue;
            }
            for a in &ti {
                for b in &triangles_of(&cj) {
                    assert!(
                        !triangles_intersect(a, b, tol),
                        "{name}: panels {ci:?} and {cj:?} intersect"
                    );
                }
            }
        }
    }
}

fn closest_on_triangle(p: &Point3<f64>, t: &[Point3<f64>; 3]) -> Point3<f64> {
    // plain arrays: nalgebra's generic arithmetic is slow in debug builds
    type V = [f64; 3];
    let sub = |a: V, b: V| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: V, b: V| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let cross = |a: V, b: V| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let (pp, a, b, c) = (
        [p.x, p.y, p.z],
        [t[0].x, t[0].y, t[0].z],
        [t[1].x, t[1].y, t[1].z],
        [t[2].x, t[2].y, t[2].z],
    );
    let n = cross(sub(b, a), sub(c, a));
    let nn = dot(n, n);
    if nn == 0.0 {
        return t[0];
    }
    let s = dot(sub(pp, a), n) / nn;
    let q = [pp[0] - s * n[0], pp[1] - s * n[1], pp[2] - s * n[2]];
    let edges = [(a, b), (b, c), (c, a)];
    if edges
        .iter()
        .all(|&(u, v)| dot(cross(sub(v, u), sub(q, u)), n) >= 0.0)
    {
        return Point3::from(q);
    }
    let mut best = (f64::INFINITY, a);
    for (u, v) in edges {
        let d = sub(v, u);
        let s = (dot(sub(pp, u), d) / dot(d, d)).clamp(0.0, 1.0);
        let r = [u[0] + s * d[0], u[1] + s * d[1], u[2] + s * d[2]];
        let e = sub(r, pp);
        if dot(e, e) < best.0 {
            best = (dot(e, e), r);
        }
    }
    Point3::from(best.1)
}

/// Each hull panel's normal agrees with the nearest wetted hull face's outward normal;
/// the lid's normals point down; the volume is positive.
/// Asserts that every hull and dry panel faces out of the body (its normal on the side of
/// the nearest hull face's) and every lid panel down; returns the largest distance of a
/// hull panel's centre from the hull, over that panel's size.
fn normals_out(m: &HydroMesh, tri: &TriSurface, pose: &FloatingPosition, name: &str) -> f64 {
    assert!(m.volume_m3() > 0.0);
    // the whole hull in the earth frame of `pose`: submerged 1 km deeper (a pure shift
    // of earth z), then lifted back, so that panels above the waterline have their faces
    let deep = 1000.0;
    let (v, faces) = submerged_mesh_earth(
        tri,
        &FloatingPosition {
            sinkage_m: pose.sinkage_m + deep,
            ..*pose
        },
    );
    let faces: Vec<([Point3<f64>; 3], Vector3<f64>)> = faces
        .iter()
        .map(|f| {
            let t = f.map(|k| v[k as usize] + Vector3::new(0.0, 0.0, deep));
            (t, (t[1] - t[0]).cross(&(t[2] - t[0])))
        })
        .filter(|(_, n)| n.norm() > 1e-12)
        .collect();
    // bins along x as wide as the largest panel: a panel's centre is much closer than
    // that to the hull, so its nearest face is in its bin or a neighbouring one
    let w = m.panel_sizes_m().into_iter().fold(0.0, f64::max);
    let x0 = faces
        .iter()
        .map(|(t, _)| t[0].x)
        .fold(f64::INFINITY, f64::min)
        - w;
    let mut bins: HashMap<i64, Vec<usize>> = HashMap::new();
    for (i, (t, _)) in faces.iter().enumerate() {
        let lo = t.iter().map(|q| q.x).fold(f64::INFINITY, f64::min);
        let hi = t.iter().map(|q| q.x).fold(f64::NEG_INFINITY, f64::max);
        for k in ((lo - x0) / w) as i64..=((hi - x0) / w) as i64 {
            bins.entry(k).or_default().push(i);
        }
    }
    let sizes = m.panel_sizes_m();
    let mut worst: f64 = 0.0;
    for (i, p) in m.panels.iter().chain(&m.dry_panels).enumerate() {
        let c = m.corners(p);
        let centre =
            Point3::from(c.iter().map(|q| q.coords).sum::<Vector3<f64>>() / c.len() as f64);
        let k = ((centre.x - x0) / w) as i64;
        let (d, n) = (k - 1..=k + 1)
            .flat_map(|b| bins.get(&b).into_iter().flatten())
            .map(|&i| {
                let (t, n) = &faces[i];
                ((closest_on_triangle(&centre, t) - centre).norm(), n)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap();
        assert!(
            m.area_vector(p).dot(n) > 0.0,
            "{name}: panel {c:?} faces into the body"
        );
        if i < sizes.len() {
            worst = worst.max(d / sizes[i]);
        }
    }
    for p in &m.lid_panels {
        assert!(
            m.area_vector(p).z < 0.0,
            "{name}: lid panel normal not down"
        );
        assert!(m.corners(p).iter().all(|q| q.z < 0.0));
    }
    worst
}

#[test]
fn meshes_never_cross_themselves_and_face_out() {
    let cases: Vec<(&str, Fixture, Option<FloatingPosition>)> = vec![
        (
            "barge",
            barge(&BargeParams {
                element_size_m: 2.0,
                ..BargeParams::default()
            })
            .unwrap(),
            None,
        ),
        (
            "barge heeled",
            barge(&BargeParams {
                element_size_m: 2.0,
                ..BargeParams::default()
            })
            .unwrap(),
            Some(FloatingPosition {
                sinkage_m: 3.0,
                heel_rad: 0.1,
                trim_rad: 0.02,
            }),
        ),
        (
            "wigley",
            wigley(&WigleyParams {
                element_size_m: 2.0,
                ..WigleyParams::default()
            })
            .unwrap(),
            None,
        ),
        ("frigate", coarse_frigate(), None),
        (
            "frigate heeled",
            coarse_frigate(),
            Some(FloatingPosition {
                sinkage_m: 4.5,
                heel_rad: 0.08,
                trim_rad: 0.01,
            }),
        ),
    ];
    for (name, f, pose) in cases {
        let pose = pose.unwrap_or_else(|| level(&f));
        let tri = surface(&f);
        let opts = MeshOptions {
            lid: true,
            above_waterline: true,
            ..panels(500)
        };
        let r = build_mesh(&tri, &pose, &opts).unwrap();
        assert!(!r.mesh.lid_panels.is_empty(), "{name}");
        assert!(!r.mesh.dry_panels.is_empty(), "{name}");
        let full = r.mesh.full();
        no_crossing(&full, name);
        let offset = normals_out(&full, &tri, &r.position, name);
        assert!(
            offset <= 0.25,
            "{name}: a panel centre {offset} of its size off the hull"
        );
    }
}

// --- above the waterline ---

/// Area (m², whole body) of the polygons of `poly` clipped to the half-spaces
/// `keep(p) ≥ 0` (Sutherland–Hodgman, each `keep` linear).
/// A linear function of a point, ≥ 0 on the side kept.
type HalfSpace<'a> = &'a dyn Fn(&Point3<f64>) -> f64;

fn clipped_area(polys: &[Vec<Point3<f64>>], keep: &[HalfSpace]) -> f64 {
    let mut total = 0.0;
    for poly in polys {
        let mut p = poly.clone();
        for g in keep {
            let n = p.len();
            let mut q = Vec::with_capacity(n + 2);
            for i in 0..n {
                let (a, b) = (p[i], p[(i + 1) % n]);
                let (ga, gb) = (g(&a), g(&b));
                if ga >= 0.0 {
                    q.push(a);
                }
                if (ga >= 0.0) != (gb >= 0.0) {
                    q.push(a + (b - a) * (ga / (ga - gb)));
                }
            }
            p = q;
            if p.len() < 3 {
                break;
            }
        }
        if p.len() >= 3 {
            let mut a = Vector3::zeros();
            for i in 1..p.len() - 1 {
                a += (p[i] - p[0]).cross(&(p[i + 1] - p[0]));
            }
            total += 0.5 * a.norm();
        }
    }
    total
}

#[test]
fn panels_above_the_waterline_reach_the_deck_edge_and_cover_the_side_shell() {
    let cases = [
        (
            "wigley",
            wigley(&WigleyParams {
                element_size_m: 2.0,
                ..WigleyParams::default()
            })
            .unwrap(),
        ),
        ("frigate", coarse_frigate()),
        (
            "barge",
            barge(&BargeParams {
                element_size_m: 2.0,
                ..BargeParams::default()
            })
            .unwrap(),
        ),
    ];
    for (name, f) in cases {
        let tri = surface(&f);
        let pose = level(&f);
        let wet = build_mesh(&tri, &pose, &panels(600)).unwrap();
        let both = build_mesh(
            &tri,
            &pose,
            &MeshOptions {
                above_waterline: true,
                ..panels(600)
            },
        )
        .unwrap();
        // the wetted part is the same, bit for bit, vertex ids included
        assert!(wet.mesh.dry_panels.is_empty());
        assert_eq!(wet.mesh.panels, both.mesh.panels, "{name}");
        let nv = wet.mesh.vertices_earth.len();
        assert_eq!(wet.mesh.vertices_earth[..], both.mesh.vertices_earth[..nv]);
        assert_eq!(wet.quality.volume, both.quality.volume);
        let m = &both.mesh;
        assert!(m.dry_panels.len() > 50, "{name}: {}", m.dry_panels.len());
        // every dry panel is at or above the calm water
        for p in &m.dry_panels {
            assert!(m.corners(p).iter().all(|q| q.z >= 0.0), "{name}: {p:?}");
        }
        // the deck edge of each interior station: the top of the FEM outer shell's cut
        // (shell elements only, the deck left out), computed here from the element edges
        let shell = Surface::from_shell_pids(&f.model, &f.design.outer_shell_pids).unwrap();
        let deck_edge_z = |x: f64| -> f64 {
            let mut top = f64::NEG_INFINITY;
            for fa in &shell.facets {
                let c = fa.used();
                for k in 0..c.len() {
                    let a = shell.points_model[c[k] as usize];
                    let b = shell.points_model[c[(k + 1) % c.len()] as usize];
                    if (a.x - x) * (b.x - x) < 0.0 {
                        let t = (x - a.x) / (b.x - a.x);
                        top = top.max(a.z + t * (b.z - a.z));
                    }
                }
            }
            top - f.design.draft_m
        };
        let mut by_x: HashMap<u64, f64> = HashMap::new();
        for p in &m.dry_panels {
            for q in m.corners(p) {
                let e = by_x.entry(q.x.to_bits()).or_insert(f64::NEG_INFINITY);
                *e = e.max(q.z);
            }
        }
        let xs: Vec<f64> = by_x.keys().map(|&b| f64::from_bits(b)).collect();
        let (x_lo, x_hi) = xs
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                (l.min(x), h.max(x))
            });
        let mut checked = 0;
        for (&bits, &z_top) in &by_x {
            let x = f64::from_bits(bits);
            if x - x_lo < 1e-6 || x_hi - x < 1e-6 {
                continue;
            }
            let want = deck_edge_z(x);
            assert!(
                (z_top - want).abs() < 1e-9 * (1.0 + want.abs()),
                "{name}: x = {x}: dry panels reach z = {z_top}, the deck edge is at {want}"
            );
            checked += 1;
        }
        assert!(checked > 10, "{name}: {checked} stations");
        // areas against the FEM side shell between the end stations (faces across the
        // ship, transom and end walls, left out on both sides), whole body
        let full = m.full();
        let side = |n: Vector3<f64>| n.x.abs() < 0.9 * n.norm();
        let polys = |list: &[[u32; 4]]| -> Vec<Vec<Point3<f64>>> {
            list.iter()
                .filter(|p| side(full.area_vector(p)))
                .map(|p| full.corners(p))
                .collect()
        };
        let fem: Vec<Vec<Point3<f64>>> = shell
            .facets
            .iter()
            .map(|fa| {
                fa.used()
                    .iter()
                    .map(|&i| {
                        let p = shell.points_model[i as usize];
                        Point3::new(p.x, p.y, p.z - f.design.draft_m)
                    })
                    .collect::<Vec<_>>()
            })
            .filter(|c| side((c[2] - c[0]).cross(&(c[c.len() - 1] - c[1]))))
            .collect();
        let in_x: [HalfSpace; 2] = [&|p| p.x - x_lo, &|p| x_hi - p.x];
        let above: [HalfSpace; 3] = [&|p| p.x - x_lo, &|p| x_hi - p.x, &|p| p.z];
        let fem_dry = clipped_area(&fem, &above);
        let fem_all = clipped_area(&fem, &in_x);
        let mesh_dry = clipped_area(&polys(&full.dry_panels), &in_x);
        let mesh_all = mesh_dry + clipped_area(&polys(&full.panels), &in_x);
        let (e_dry, e_all) = (
            (mesh_dry - fem_dry) / fem_dry,
            (mesh_all - fem_all) / fem_all,
        );
        eprintln!(
            "{name}: dry area {mesh_dry:.2} vs FEM {fem_dry:.2} ({e_dry:+.2e}); wet + dry {mesh_all:.2} vs {fem_all:.2} ({e_all:+.2e})"
        );
        assert!(
            e_dry.abs() < 0.01,
            "{name}: dry area {mesh_dry} vs FEM {fem_dry}"
        );
        assert!(
            e_all.abs() < 0.01,
            "{name}: area {mesh_all} vs FEM {fem_all}"
        );
    }
}

// --- files ---

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("seaload-hydromesh-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn write_to(m: &HydroMesh, path: &Path) {
    let format = MeshFormat::from_path(path).unwrap();
    let mut buf = Vec::new();
    write_mesh(m, format, "test mesh", 9.81, &mut buf).unwrap();
    std::fs::write(path, buf).unwrap();
}

/// The panels as corner coordinate lists (for comparing meshes whatever their vertex
/// numbering).
fn panel_coords(m: &HydroMesh) -> Vec<Vec<[u64; 3]>> {
    m.panels
        .iter()
        .map(|p| {
            m.corners(p)
                .iter()
                .map(|q| [q.x, q.y, q.z].map(|v| (v + 0.0).to_bits()))
                .collect()
        })
        .collect()
}

#[test]
fn files_round_trip() {
    let f = coarse_frigate();
    let opts = MeshOptions {
        lid: true,
        ..panels(400)
    };
    let r = build_mesh(&surface(&f), &level(&f), &opts).unwrap();
    let m = &r.mesh;
    for ext in ["gdf", "dat"] {
        let path = tmp(&format!("m.{ext}"));
        write_to(m, &path);
        let back = read_mesh(&path).unwrap();
        assert!(back.symmetric_y, "{ext}");
        assert_eq!(panel_coords(&back), panel_coords(m), "{ext}");
        assert_eq!(back.volume_m3(), m.volume_m3());
        // read → write → read
        write_to(&back, &path);
        assert_eq!(read_mesh(&path).unwrap(), back, "{ext}");
    }
    let path = tmp("m.stl");
    write_to(m, &path);
    let back = read_mesh(&path).unwrap();
    assert!(!back.symmetric_y);
    let full = m.full();
    let ntri = |l: &[[u32; 4]]| {
        l.iter()
            .map(|p| if HydroMesh::is_triangle(p) { 1 } else { 2 })
            .sum::<usize>()
    };
    assert_eq!(back.panels.len(), ntri(&full.panels));
    assert_eq!(back.lid_panels.len(), ntri(&full.lid_panels));
    // STL splits a (slightly warped) quadrilateral along one diagonal
    // STL splits each quadrilateral along its diagonal 0-2: the same triangles here
    let split: f64 = full
        .panels
        .iter()
        .flat_map(|p| triangles_of(&full.corners(p)))
        .map(|[a, b, c]| 0.5 * (b - a).cross(&(c - a)).z * (a.z + b.z + c.z) / 3.0)
        .sum();
    let rel = (back.volume_m3() - split).abs() / split;
    assert!(rel < 1e-12, "{rel:e}");
    write_to(&back, &path);
    assert_eq!(read_mesh(&path).unwrap(), back);
}

#[test]
fn file_errors_name_line_and_column() {
    let cases = [
        (
            "bad.gdf",
            "title\n1.0 9.81\n0 1\n1\n0 0 0\n1 0 0\n1 x 0\n0 1 0\n",
            ":7:3:",
        ),
        (
            "short.gdf",
            "title\n1.0 9.81\n0 1\n2\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n",
            "ends where",
        ),
        ("isx.gdf", "title\n1.0 9.81\n2 1\n0\n", ":3:1:"),
        (
            "bad.dat",
            "2 0\n1 0 0 0\n2 1 0 0\n3 1 1 0\n0 0 0 0\n1 2 3 9\n0 0 0 0\n",
            ":6:7:",
        ),
        (
            "bad.stl",
            "solid hull\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0\n",
            "expected",
        ),
        ("bad.obj", "", "unknown mesh extension"),
        // a panel given twice counted twice in every integral (3x the added mass with
        // exit 0 for a file of triplicated panels): refused at the second one's line
        (
            "dup.gdf",
            "title\n1.0 9.81\n0 0\n2\n0 0 -1\n1 0 -1\n1 1 -1\n0 1 -1\n\
             0 0 -1 1 0 -1 1 1 -1 0 1 -1\n",
            ":9:1: panel 2 has the corners of panel 1 (line 5)",
        ),
        (
            "flat.gdf",
            "title\n1.0 9.81\n0 0\n1\n0 0 -1\n1 0 -1\n2 0 -1\n3 0 -1\n",
            ":5:1: panel 1 has zero area",
        ),
        (
            "two.gdf",
            "title\n1.0 9.81\n0 0\n1\n0 0 -1\n0 0 -1\n1 0 -1\n1 0 -1\n",
            "panel 1 has fewer than three distinct corners",
        ),
        // a 0 among a panel's nodes had silently ended the panel list
        (
            "zero.dat",
            "2 0\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n0 0 0 0\n1 2 3 4\n1 2 0 4\n0 0 0 0\n",
            ":8:5: node 0 in a panel",
        ),
        (
            "dup.stl",
            "solid hull\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n \
             vertex 0 1 0\n endloop\n endfacet\n facet normal 0 0 1\n outer loop\n \
             vertex 1 0 0\n vertex 0 1 0\n vertex 0 0 0\n endloop\n endfacet\nendsolid\n",
            "panel 2 has the corners of panel 1",
        ),
    ];
    for (name, text, want) in cases {
        let p = tmp(name);
        std::fs::write(&p, text).unwrap();
        let e = read_mesh(&p).unwrap_err().to_string();
        assert!(e.contains(want), "{name}: {e}");
        assert!(e.starts_with(&p.display().to_string()), "{e}");
    }
}

// --- Capytaine's volumes of committed meshes (tests/oracle/hydromesh/) ---

fn oracle_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/oracle/hydromesh")
}

/// The committed cases: (file, fixture, position, options).
fn oracle_cases() -> Vec<(&'static str, Fixture, FloatingPosition, MeshOptions)> {
    let b = barge(&BargeParams {
        element_size_m: 2.0,
        ..BargeParams::default()
    })
    .unwrap();
    let w = wigley(&WigleyParams {
        element_size_m: 2.0,
        ..WigleyParams::default()
    })
    .unwrap();
    let heeled = FloatingPosition {
        sinkage_m: 3.0,
        heel_rad: 0.1,
        trim_rad: 0.02,
    };
    vec![
        (
            "frigate.gdf",
            coarse_frigate(),
            FloatingPosition::level(4.5),
            panels(300),
        ),
        ("wigley.dat", w, FloatingPosition::level(6.25), panels(300)),
        ("barge_heeled.stl", b, heeled, panels(200)),
    ]
}

/// Writes the committed meshes (run by hand, then `tests/oracle/make_hydromesh_oracle.py`).
#[test]
#[ignore = "writes the committed oracle meshes: run by hand, then the oracle script"]
fn export_oracle_meshes() {
    std::fs::create_dir_all(oracle_dir()).unwrap();
    for (file, f, pose, opts) in oracle_cases() {
        let r = build_mesh(&surface(&f), &pose, &opts).unwrap();
        write_to(&r.mesh, &oracle_dir().join(file));
    }
}

#[test]
fn volumes_agree_with_capytaine() {
    let text = std::fs::read_to_string(oracle_dir().join("capytaine.json")).unwrap();
    let oracle: serde_json::Value = serde_json::from_str(&text).unwrap();
    for (file, f, pose, opts) in oracle_cases() {
        let r = build_mesh(&surface(&f), &pose, &opts).unwrap();
        let cap = oracle["meshes"][file]["volume"].as_f64().unwrap();
        let ours = r.mesh.volume_m3();
        assert!(cap > 0.0);
        // Capytaine takes one point per face at its centre with the face's mean normal:
        // exact on flat panels (the barge), off by the panels' warp elsewhere
        println!(
            "{file}: seaload {ours:.6} m3, Capytaine {cap:.6} m3, relative {:+.2e}",
            (ours - cap) / cap
        );
        let tol = if file.starts_with("barge") {
            1e-10
        } else {
            1e-3
        };
        assert!(
            (ours - cap).abs() < tol * cap,
            "{file}: seaload {ours} vs Capytaine {cap}"
        );
        let faces = oracle["meshes"][file]["faces"].as_u64().unwrap() as usize;
        let stored = if file.ends_with(".stl") {
            r.mesh
                .full()
                .panels
                .iter()
                .map(|p| if HydroMesh::is_triangle(p) { 1 } else { 2 })
                .sum()
        } else {
            // Capytaine counts the faces of both halves of a reflection-symmetric mesh
            r.mesh.panels.len() * if r.mesh.symmetric_y { 2 } else { 1 }
        };
        assert_eq!(faces, stored, "{file}");
        assert_eq!(
            oracle["meshes"][file]["symmetric"].as_bool(),
            Some(r.mesh.symmetric_y)
        );
        // the committed file is still what the builder makes
        let committed = read_mesh(&oracle_dir().join(file)).unwrap();
        assert!(
            (committed.volume_m3() - ours).abs() < 1e-9 * ours,
            "{file}: stale, regenerate"
        );
    }
}

/// The FEM hull's wetted area (m²) at the level position of `f`.
fn tri_wetted_area(f: &Fixture) -> f64 {
    let tri = surface(f);
    seaload::hydrostatics::hydrostatics_at(&tri, &level(f), &nalgebra::Point3::origin())
        .wetted_area_m2
}

#[test]
fn omega_rule_bounds_every_panel_and_coarse_meshes_are_refused() {
    use seaload::hydromesh::{MIN_PANELS_FOR_OMEGA, MeshError, MeshWarningKind};
    let f = coarse_frigate();
    let tri = surface(&f);
    let g = 9.81;
    let with = |size: PanelSize, limit: f64| {
        build_mesh(
            &tri,
            &level(&f),
            &MeshOptions {
                size,
                max_volume_error_rel: limit,
                ..MeshOptions::default()
            },
        )
    };
    let omega = |w: f64| PanelSize::OmegaMax {
        omega_rad_s: w,
        g_m_s2: g,
    };
    // the size of the default resolution (the coarsest a frequency may ask for): what a
    // frequency so low that λ/8 is a kilometre gets
    let floor = with(omega(0.1), 0.01).unwrap().quality.target_panel_size;
    let area = tri_wetted_area(&f);
    assert!(
        (floor - (area / MIN_PANELS_FOR_OMEGA as f64).sqrt()).abs() < 1e-9 * floor,
        "{floor} against the wetted area {area} m²"
    );
    // 2.5 rad/s: λ/8 = 1.23 m, or the floor if finer: every panel within it
    let eighth = 2.0 * std::f64::consts::PI * g / (2.5 * 2.5) / 8.0;
    let r = with(omega(2.5), 0.01).unwrap();
    let want = eighth.min(floor);
    assert!(
        (r.quality.target_panel_size - want).abs() < 1e-12,
        "{:?}",
        r.quality
    );
    assert!(r.quality.max_panel_size <= want, "{:?}", r.quality);
    assert!(r.quality.warnings.is_empty(), "{:?}", r.quality.warnings);
    // 0.8 rad/s: λ/8 = 12 m would mesh the frigate in a few panels (volume 50 % off);
    // the hull's resolution sets the size instead
    let r = with(omega(0.8), 0.01).unwrap();
    assert!(
        (r.quality.target_panel_size - floor).abs() < 1e-12,
        "{:?}",
        r.quality
    );
    assert!(r.quality.volume_error_rel.abs() <= 0.01, "{:?}", r.quality);
    assert!(
        !r.quality
            .warnings
            .iter()
            .any(|w| w.kind == MeshWarningKind::FewPanels),
        "{:?}",
        r.quality.warnings
    );
    // a mesh too coarse for the hull is refused, unless accepted (then it warns)
    match with(PanelSize::Panels(40), 0.01) {
        Err(MeshError::VolumeOff {
            error_rel, limit, ..
        }) => {
            assert!(error_rel.abs() > 0.01 && limit == 0.01, "{error_rel}");
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
    let r = with(PanelSize::Panels(40), f64::INFINITY).unwrap();
    assert!(
        r.quality
            .warnings
            .iter()
            .any(|w| w.kind == MeshWarningKind::VolumeError),
        "{:?}",
        r.quality.warnings
    );
    assert!(matches!(
        with(PanelSize::Panels(2000), -1.0),
        Err(MeshError::BadOption { .. })
    ));
}

/// More sections than the mesh's floor allows are refused by name before anything is
/// allocated (issue 24 item 13: `mesh --sections 1e8` aborted in a 19 GB allocation);
/// the limit itself builds.
#[test]
fn too_many_sections_are_refused_before_allocating() {
    let f = barge(&BargeParams::default()).unwrap();
    let tri = surface(&f);
    let with = |n: usize| MeshOptions {
        sections: Some(n),
        ..panels(300)
    };
    let e = build_mesh(&tri, &level(&f), &with(100_000_000)).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("sections") && text.contains("at most 10000"),
        "{text}"
    );
    // the limit itself is taken (no refusal of the option, no abort); at 10,000 sections
    // for 300 panels the strips are 6 mm wide and the mesh that comes out has chords
    // through the hull's interior, which the mesh check (hydromesh::user) refuses
    match build_mesh(&tri, &level(&f), &with(seaload::hydromesh::MAX_SECTIONS)) {
        Ok(_) | Err(seaload::hydromesh::MeshError::UserMesh { .. }) => {}
        Err(e) => panic!("{e}"),
    }
}

/// The mesher's own panels lie at or below the calm water within round-off as the solver
/// takes them (issue 24 item 15), for the fixtures at their balanced (trimmed) position,
/// coarse and at the default 2000 panels. The mesh's vertices were always on or below
/// z = 0; what rose above it was the flattening of warped waterline quadrilaterals onto
/// their mean plane (the frigate's coarse stern up to 3.4 cm), which now keeps their
/// waterline edge.
#[test]
fn own_meshes_stay_below_the_water_as_solved() {
    use seaload::bem::mesh::{BemMesh, mesh_defects};
    use seaload::bem::panel::Panel;
    use seaload::hull::HullOptions;
    use seaload::pipeline::ShipModel;
    use seaload::units::UnitSystem;
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut mean_plane_lift: f64 = 0.0;
    for name in ["barge", "wigley", "frigate"] {
        let path = root.join(format!("fixtures/{name}.bdf"));
        let ship = ShipModel::read(
            &path,
            UnitSystem::M_KG_S,
            &Default::default(),
            &HullOptions::default(),
        )
        .unwrap();
        let bal = ship.balance(1025.0, 9.81).unwrap();
        for n in [100, 300, 2000] {
            let built = build_mesh(&ship.surface, &bal.position, &panels(n)).unwrap();
            let m = &built.mesh;
            let top = m
                .vertices_earth
                .iter()
                .map(|v| v.z)
                .fold(f64::MIN, f64::max);
            assert!(top <= 0.0, "{name} {n}: a vertex at z = {top}");
            let cg = ship.cg_earth(&bal, m.symmetric_y);
            let bem = BemMesh::from_hydro_mesh(m, true, true, &cg).unwrap();
            mesh_defects(&bem).unwrap();
            for (i, p) in bem.hull.iter().enumerate() {
                let z = p.vertices().iter().map(|v| v.z).fold(f64::MIN, f64::max);
                assert!(
                    z <= 1e-12 * p.radius,
                    "{name} {n} panels: panel {} reaches z = {z:e} m (radius {})",
                    i + 1,
                    p.radius
                );
            }
            for q in &m.panels {
                let p = Panel::new(&m.corners(q)).unwrap();
                let z = p.vertices().iter().map(|v| v.z).fold(f64::MIN, f64::max);
                mean_plane_lift = mean_plane_lift.max(z);
            }
        }
    }
    // what the mean plane made of them
    assert!(mean_plane_lift > 0.03, "{mean_plane_lift}");
}

/// A hull made of unit cells (`cell` m): the boundary faces of the occupied cells, outward,
/// corners shared.
fn voxel_hull(
    cell: f64,
    dims: [usize; 3],
    origin: [f64; 3],
    full: impl Fn(f64, f64, f64) -> bool,
) -> TriSurface {
    use seaload::hydrostatics::Facet;
    let at = |i: i64, a: usize| origin[a] + cell * i as f64;
    let occupied = |i: i64, j: i64, k: i64| {
        i >= 0
            && j >= 0
            && k >= 0
            && (i as usize) < dims[0]
            && (j as usize) < dims[1]
            && (k as usize) < dims[2]
            && full(
                at(i, 0) + cell / 2.0,
                at(j, 1) + cell / 2.0,
                at(k, 2) + cell / 2.0,
            )
    };
    let mut points: Vec<Point3<f64>> = Vec::new();
    let mut index: HashMap<[i64; 3], u32> = HashMap::new();
    let mut facets = Vec::new();
    let mut id = 0u32;
    for i in 0..dims[0] as i64 {
        for j in 0..dims[1] as i64 {
            for k in 0..dims[2] as i64 {
                if !occupied(i, j, k) {
                    continue;
                }
                // each empty neighbour: the face between, corners counter-clockwise seen
                // from outside
                let faces: [([i64; 3], [[i64; 3]; 4]); 6] = [
                    ([1, 0, 0], [[1, 0, 0], [1, 1, 0], [1, 1, 1], [1, 0, 1]]),
                    ([-1, 0, 0], [[0, 0, 0], [0, 0, 1], [0, 1, 1], [0, 1, 0]]),
                    ([0, 1, 0], [[0, 1, 0], [0, 1, 1], [1, 1, 1], [1, 1, 0]]),
                    ([0, -1, 0], [[0, 0, 0], [1, 0, 0], [1, 0, 1], [0, 0, 1]]),
                    ([0, 0, 1], [[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]),
                    ([0, 0, -1], [[0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0]]),
                ];
                for (d, corners) in faces {
                    if occupied(i + d[0], j + d[1], k + d[2]) {
                        continue;
                    }
                    let c = corners.map(|o| {
                        let key = [i + o[0], j + o[1], k + o[2]];
                        *index.entry(key).or_insert_with(|| {
                            points.push(Point3::new(at(key[0], 0), at(key[1], 1), at(key[2], 2)));
                            (points.len() - 1) as u32
                        })
                    });
                    id += 1;
                    facets.push(Facet {
                        corners: c,
                        n: 4,
                        element: id,
                    });
                }
            }
        }
    }
    TriSurface::new(&Surface {
        points_model: points,
        facets,
    })
    .unwrap()
}

/// A box barge 60 × 12 m (draft 3 m) with a bulb ahead of its bow wall (a box 4 m long,
/// 3 m wide, from 0.5 to 2 m above the keel: the cuts there are loops under water) and a
/// tunnel through it near the stern (x 5–9 m, z 0.5–2 m: the cuts there are the hull above
/// and a closed loop below, as through a propeller aperture with its sole piece).
fn bulb_and_tunnel_box() -> TriSurface {
    voxel_hull(0.5, [128, 24, 12], [0.0, -6.0, 0.0], |x, y, z| {
        let main = x < 60.0;
        let tunnel = (5.0..9.0).contains(&x) && (0.5..2.0).contains(&z);
        let bulb = (60.0..64.0).contains(&x) && y.abs() < 1.5 && (0.5..2.0).contains(&z);
        main && !tunnel || bulb
    })
}

/// A box barge 60 × 12 m (draft 3 m) on twin skegs: aft of x = 15 m its bottom is raised
/// to 1.5 m above the keel but for two skegs 2 m wide (2 ≤ |y| ≤ 4 m) that run down to the
/// keel and on 3 m aft of the transom (the cuts there are two loops, one a side, apart
/// from the centreline).
fn twin_skeg_box() -> TriSurface {
    voxel_hull(0.5, [126, 24, 12], [-3.0, -6.0, 0.0], |x, y, z| {
        let skeg = (2.0..4.0).contains(&y.abs()) && z < 1.5;
        let hull = (0.0..60.0).contains(&x) && (x >= 15.0 || z >= 1.5);
        hull || skeg && x < 15.0
    })
}

/// Twin skegs standing out aft of the transom: pieces apart from the centreline (a loop
/// each side in the half mesh) joined station to station and closed by their FEM end
/// faces; the exact volume and waterplane to 1 %, every panel on the hull.
#[test]
fn twin_skegs_aft_of_the_transom_are_meshed_on_the_hull() {
    let tri = twin_skeg_box();
    let volume = 60.0 * 12.0 * 3.0 - 15.0 * 8.0 * 1.5 + 3.0 * 2.0 * 2.0 * 1.5;
    let waterplane = 60.0 * 12.0;
    for (name, symmetry) in [("half", Symmetry::Auto), ("whole", Symmetry::None)] {
        let r = build_mesh(
            &tri,
            &FloatingPosition::level(3.0),
            &MeshOptions {
                symmetry,
                above_waterline: true,
                ..panels(1500)
            },
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(r.mesh.symmetric_y, name == "half", "{name}");
        let (v, a) = (r.mesh.volume_m3(), r.mesh.waterplane_area_m2());
        eprintln!(
            "twin skegs {name}: {} panels (half {}), volume {v:.3} ({volume}), waterplane {a:.3}, {:?}",
            r.mesh.panels.len(),
            r.mesh.symmetric_y,
            r.quality.warnings
        );
        assert!((v - volume).abs() < 0.01 * volume, "{name}: volume {v}");
        assert!(
            (a - waterplane).abs() < 0.01 * waterplane,
            "{name}: waterplane {a}"
        );
        let full = r.mesh.full();
        no_crossing(&full, name);
        let offset = normals_out(&full, &tri, &r.position, name);
        assert!(
            offset < 0.25,
            "{name}: a panel centre {offset} of its size off the hull"
        );
        // the skegs' aft ends (x = −3 m, 0 ≤ z ≤ 1.5 m model) are closed
        let closed = full.panels.iter().any(|p| {
            let c = full.corners(p);
            c.iter().all(|q| (q.x + 3.0).abs() < 1e-6) && full.area_vector(p).x < 0.0
        });
        assert!(closed, "{name}: the skegs' aft faces");
    }
}

/// Sections in several pieces: a bulb whose cuts are loops under water, a tunnel whose
/// cuts are two pieces. The mesh holds the box's exact volume and waterplane to 1 %,
/// every panel on the hull (none across the water above the bulb or through the tunnel),
/// normals out, half and whole, level and heeled.
#[test]
fn sections_in_several_pieces_are_meshed_on_the_hull() {
    let tri = bulb_and_tunnel_box();
    // the analytic volume below z = 3: the box less the tunnel, plus the bulb
    let volume = 60.0 * 12.0 * 3.0 - 4.0 * 12.0 * 1.5 + 4.0 * 3.0 * 1.5;
    let waterplane = 60.0 * 12.0;
    let cases = [
        (
            "level, half",
            FloatingPosition::level(3.0),
            Symmetry::Auto,
            true,
        ),
        (
            "level, whole",
            FloatingPosition::level(3.0),
            Symmetry::None,
            false,
        ),
        (
            "heeled",
            FloatingPosition {
                sinkage_m: 3.0,
                heel_rad: 0.05,
                trim_rad: 0.01,
            },
            Symmetry::Auto,
            false,
        ),
    ];
    for (name, pose, symmetry, half) in cases {
        let r = build_mesh(
            &tri,
            &pose,
            &MeshOptions {
                symmetry,
                lid: true,
                above_waterline: true,
                ..panels(1500)
            },
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(r.mesh.symmetric_y, half, "{name}");
        assert!(
            r.quality
                .warnings
                .iter()
                .any(|w| w.kind.name() == "shell_patch"),
            "{name}: {:?}",
            r.quality.warnings
        );
        if name != "heeled" {
            let v = r.mesh.volume_m3();
            let a = r.mesh.waterplane_area_m2();
            assert!(
                (v - volume).abs() < 0.01 * volume,
                "{name}: volume {v} against {volume}"
            );
            assert!(
                (a - waterplane).abs() < 0.01 * waterplane,
                "{name}: waterplane {a} against {waterplane}"
            );
        }
        let full = r.mesh.full();
        no_crossing(&full, name);
        let offset = normals_out(&full, &tri, &r.position, name);
        eprintln!(
            "bulb box {name}: {} panels, volume {:.4} m3 ({:+.2e}), waterplane {:.4} m2, \
             largest centre offset {offset:.3}, {:?}",
            r.mesh.panels.len(),
            r.mesh.volume_m3(),
            r.mesh.volume_m3() / volume - 1.0,
            r.mesh.waterplane_area_m2(),
            r.quality.warnings
        );
        assert!(
            offset < 0.05,
            "{name}: a panel centre {offset} of its size off the hull"
        );
        // panels on the bulb's top and in the tunnel (model frame): the cuts' other pieces
        // are meshed
        let inside = |lo: [f64; 3], hi: [f64; 3]| {
            full.panels.iter().any(|p| {
                let c = full.corners(p);
                let m = c.iter().fold(Vector3::zeros(), |s, q| s + q.coords) / c.len() as f64;
                let m = r.position.to_model(&Point3::from(m));
                (0..3).all(|k| m[k] > lo[k] && m[k] < hi[k])
            })
        };
        assert!(
            inside([60.5, -1.5, 1.8], [63.5, 1.5, 2.2]),
            "{name}: bulb top"
        );
        assert!(
            inside([5.5, -6.0, 1.8], [8.5, 6.0, 2.2]),
            "{name}: tunnel roof"
        );
        assert!(
            inside([5.5, -6.0, 0.3], [8.5, 6.0, 0.7]),
            "{name}: tunnel floor"
        );
    }
}

/// The committed meshes of hulls whose sections come in several pieces: (file, hull,
/// position, options).
fn several_piece_cases() -> Vec<(&'static str, TriSurface, FloatingPosition, MeshOptions)> {
    let ship = containership(&ContainershipParams::default()).unwrap();
    vec![
        (
            "bulb_box.gdf",
            bulb_and_tunnel_box(),
            FloatingPosition::level(3.0),
            panels(600),
        ),
        (
            "containership.gdf",
            surface(&ship),
            level(&ship),
            panels(1000),
        ),
    ]
}

/// Writes the committed meshes of [`several_piece_cases`] (run by hand, then
/// `tests/oracle/make_several_pieces_oracle.py` with Capytaine).
#[test]
#[ignore = "writes the committed several-piece meshes: run by hand, then the oracle script"]
fn export_several_piece_meshes() {
    for (file, tri, pose, opts) in several_piece_cases() {
        let r = build_mesh(&tri, &pose, &opts).unwrap();
        write_to(&support::mesh::flat_hull(&r.mesh), &oracle_dir().join(file));
    }
}

/// seaload's BEM on the committed several-piece meshes (FEM-shell strips at the bulb's
/// root and nose, at the aperture's and the tunnel's ends: triangles, fans, slivers
/// against quadrilaterals) against Capytaine 3.0.0 on the same panels
/// (`tests/oracle/hydromesh/several_pieces_capytaine.json`, made by
/// `tests/oracle/make_several_pieces_oracle.py`): diagonal added mass and damping of every
/// degree of freedom (against the largest of translations or rotations where a term is
/// small), and |X| of surge, heave and pitch in head seas, within 0.5 % (1.6e-3 measured
/// on the bulb box, 2.2e-3 on the containership); and the committed file is still what
/// the mesher makes. The files hold the panels flattened as seaload solves them ([`flat`]):
/// given the warped quadrilaterals themselves, Capytaine (which takes a warped panel's
/// corners as they are) differs from seaload by up to 2 % in A and B and 3 % in a small
/// |X| on the containership, and by as much on the frigate's committed mesh, whatever
/// the pieces.
#[test]
fn several_piece_meshes_solve_as_capytaine() {
    use seaload::bem::mesh::BemMesh;
    use seaload::bem::solve::{SolveOptions, solve};
    let text = std::fs::read_to_string(oracle_dir().join("several_pieces_capytaine.json")).unwrap();
    let oracle: serde_json::Value = serde_json::from_str(&text).unwrap();
    for (file, tri, pose, opts) in several_piece_cases() {
        let built = build_mesh(&tri, &pose, &opts).unwrap();
        let committed = read_mesh(&oracle_dir().join(file)).unwrap();
        assert_eq!(
            panel_coords(&support::mesh::flat_hull(&built.mesh)),
            panel_coords(&committed),
            "{file}: not what the mesher makes"
        );
        let case = &oracle["meshes"][file];
        let c = case["rotation_center"].as_array().unwrap();
        let center = Point3::new(
            c[0].as_f64().unwrap(),
            c[1].as_f64().unwrap(),
            c[2].as_f64().unwrap(),
        );
        let bem = BemMesh::from_hydro_mesh(&committed, false, true, &center).unwrap();
        let rows = case["results"].as_array().unwrap();
        let omegas: Vec<f64> = rows.iter().map(|r| r["omega"].as_f64().unwrap()).collect();
        let sol = solve(
            &bem,
            &SolveOptions {
                rho: oracle["rho"].as_f64().unwrap(),
                g: oracle["g"].as_f64().unwrap(),
                rotation_center: center,
                omegas,
                headings_deg: vec![180.0],
                threads: 2,
                // Capytaine's one-point rule for the wave term: the same method on the same
                // panels (seaload's default integrates the free-surface logarithm, which
                // moves sway A by 1 % at 1.4 rad/s here)
                surface_log: false,
                ..SolveOptions::default()
            },
            None,
            &|_, _| {},
        )
        .unwrap();
        let res = &sol.results;
        let mut worst = (0.0f64, String::new());
        let mut note = |e: f64, what: String| {
            if e > worst.0 {
                worst = (e, what);
            }
        };
        for (w, row) in rows.iter().enumerate() {
            for i in 0..6 {
                for (m, ours) in [
                    ("added_mass", res.added_mass[w][i][i]),
                    ("damping", res.damping[w][i][i]),
                ] {
                    let theirs = row[m][i][i].as_f64().unwrap();
                    // translations and rotations apart: their units differ
                    let peers = if i < 3 { 0..3 } else { 3..6 };
                    let big = peers
                        .map(|k| row[m][k][k].as_f64().unwrap().abs())
                        .fold(0.0, f64::max);
                    let e = (ours - theirs).abs() / theirs.abs().max(0.05 * big);
                    note(
                        e,
                        format!(
                            "{file} ω {} {m}[{i}][{i}]: {ours:.6e} against {theirs:.6e}",
                            row["omega"]
                        ),
                    );
                }
            }
            for i in [0usize, 2, 4] {
                let x = &row["excitation"][i];
                let theirs = x[0].as_f64().unwrap().hypot(x[1].as_f64().unwrap());
                let ours = res.excitation.get(w, 0, i).norm();
                let e = (ours - theirs).abs() / theirs;
                note(
                    e,
                    format!(
                        "{file} ω {} |X{i}|: {ours:.6e} against {theirs:.6e}",
                        row["omega"]
                    ),
                );
            }
        }
        eprintln!(
            "{file}: worst difference from Capytaine {:.3e} ({})",
            worst.0, worst.1
        );
        assert!(worst.0 < 5e-3, "{file}: {}", worst.1);
    }
}

/// The containership (bulbous bow, propeller aperture, immersed transom) meshes without
/// edits: level (half mesh) and heeled (whole), volume and waterplane area within 1 % of
/// the FEM hull's at the same position, the FEM shell used at the bulb and the aperture,
/// and every hull panel's centre near the FEM surface (measured here on the hull's own
/// faces, independently of the mesher's check): none bridges the water above the bulb or
/// through the aperture; normals out, no panel crossing another.
#[test]
fn containership_meshes_to_one_percent_with_every_panel_on_the_hull() {
    let ship = containership(&ContainershipParams::default()).unwrap();
    let tri = surface(&ship);
    let draft = ship.design.draft_m;
    for (name, pose) in [
        ("level", FloatingPosition::level(draft)),
        (
            "heeled",
            FloatingPosition {
                sinkage_m: draft,
                heel_rad: 0.05,
                trim_rad: 0.003,
            },
        ),
    ] {
        let r = build_mesh(
            &tri,
            &pose,
            &MeshOptions {
                // heeled, the lid's straight edges at the depth below the water cross the
                // shallow stern's warped panels (the BEM puts the lid on z = 0, where they
                // do not): left out there
                lid: name == "level",
                above_waterline: true,
                ..panels(2000)
            },
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        let q = &r.quality;
        eprintln!(
            "containership {name}: {} panels, volume {:+.2e}, waterplane {:+.2e}, warnings {:?}",
            q.panels, q.volume_error_rel, q.waterplane_area_error_rel, q.warnings
        );
        assert!(q.volume_error_rel.abs() < 1e-2, "{name}");
        assert!(q.waterplane_area_error_rel.abs() < 1e-2, "{name}");
        assert!(
            q.warnings.iter().any(|w| w.kind.name() == "shell_patch"),
            "{name}"
        );
        let full = r.mesh.full();
        no_crossing(&full, name);
        let offset = normals_out(&full, &tri, &r.position, name);
        eprintln!("containership {name}: largest centre offset {offset:.3} of the panel size");
        assert!(offset < 0.25, "{name}: {offset}");
    }
}
