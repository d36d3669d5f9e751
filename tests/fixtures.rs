//! The parametric fixtures: they read back, their mass and centre of gravity from
//! `mass_model` equal the generator's own design values, the outer shell with the weather
//! deck is closed and outward, its volume is the design hull's, the committed decks under
//! `fixtures/` are current, and the CLI writes them.
//!
//! Tolerances: mass and CG agree to 1e-7 relative (CG: 1e-7 of the length). The deck is
//! written in large field (about 15 significant digits), so the written values cost
//! ~1e-14; the loss is the quadrature of warped quads: the generator integrates each
//! bilinear quad with a 3×3 Gauss rule and `mass_model` with its own (2×2) rule, which
//! differ by up to 1.5e-4 of the area of the most warped quads (the skeg's wedge-shaped
//! bands), about 1e-8 of the frigate's mass. Planar quads (the barge) agree to round-off. The enclosed volume of the mesh differs from the exact hull by
//! the chordal error of its straight edges, O(h²): bounds per fixture below.

use std::collections::HashMap;
use std::path::PathBuf;
use std::process::Command;

use nalgebra::{Point3, Vector3};
use seaload::bdf::{ReadOptions, read_bdf, read_bdf_bytes};
use seaload::fixture::{
    BargeParams, ContainershipParams, Fixture, FrigateParams, WigleyParams, barge, containership,
    frigate, wigley, write_fixture_bdf, write_fixture_bdf_as,
};
use seaload::model::Model;
use seaload::model::mass::mass_model;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Writes and reads back.
fn round_trip(fx: &Fixture) -> Model {
    let mut bytes = Vec::new();
    write_fixture_bdf(fx, &mut bytes).unwrap();
    read_bdf_bytes("fixture.bdf", &bytes, &ReadOptions::default())
        .unwrap_or_else(|e| panic!("{} does not read back: {:?}", fx.name, e.diagnostics))
}

/// Outer-shell-plus-deck faces (node positions, in node order).
fn surface(fx: &Fixture, model: &Model) -> Vec<(Vec<u32>, Vec<Point3<f64>>)> {
    let d = &fx.design;
    model
        .elements
        .iter()
        .filter(|e| d.outer_shell_pids.contains(&e.pid) || d.weather_deck_pids.contains(&e.pid))
        .map(|e| {
            let ids: Vec<u32> = e.nodes.to_vec();
            let pts = ids.iter().map(|&n| model.position(n).unwrap()).collect();
            (ids, pts)
        })
        .collect()
}

/// Every edge shared by exactly two faces that traverse it in opposite directions.
/// Returns (edges, problems).
fn closure(faces: &[(Vec<u32>, Vec<Point3<f64>>)]) -> (usize, Vec<String>) {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for (ids, _) in faces {
        for k in 0..ids.len() {
            let e = (ids[k], ids[(k + 1) % ids.len()]);
            *directed.entry(e).or_insert(0) += 1;
        }
    }
    let mut problems = Vec::new();
    let mut edges = 0;
    for (&(a, b), &n) in &directed {
        if a < b {
            edges += 1;
        }
        let back = directed.get(&(b, a)).copied().unwrap_or(0);
        if n != 1 || back != 1 {
            problems.push(format!("edge {a}-{b}: {n} forward, {back} back"));
        }
    }
    problems.sort();
    (edges, problems)
}

/// Triangles of a face (a quad split on its first diagonal, the same for every use).
fn triangles(p: &[Point3<f64>]) -> Vec<[Point3<f64>; 3]> {
    if p.len() == 3 {
        vec![[p[0], p[1], p[2]]]
    } else {
        vec![[p[0], p[1], p[2]], [p[0], p[2], p[3]]]
    }
}

/// Enclosed volume by the divergence theorem, Σ (centroid · n) A / 3.
fn enclosed_volume(faces: &[(Vec<u32>, Vec<Point3<f64>>)]) -> f64 {
    let mut v = 0.0;
    for (_, p) in faces {
        for t in triangles(p) {
            let n2 = (t[1] - t[0]).cross(&(t[2] - t[0]));
            let c = (t[0].coords + t[1].coords + t[2].coords) / 3.0;
            v += c.dot(&n2) / 6.0;
        }
    }
    v
}

/// Volume below z = `zc`: each triangle clipped at the plane, the cut closed by the
/// plane itself, whose contribution is zero when the origin's z is moved to `zc`
/// (c·n = 0 there for the lid, whose normal is +z and centroid is at z = zc: c·n = zc·A;
/// shifting the frame to z' = z − zc makes it vanish).
fn volume_below(faces: &[(Vec<u32>, Vec<Point3<f64>>)], zc: f64) -> f64 {
    let shift = Vector3::new(0.0, 0.0, zc);
    let mut v = 0.0;
    for (_, p) in faces {
        for t in triangles(p) {
            let q: Vec<Point3<f64>> = t.iter().map(|x| x - shift).collect();
            for tri in clip_triangle(&q) {
                let n2 = (tri[1] - tri[0]).cross(&(tri[2] - tri[0]));
                let c = (tri[0].coords + tri[1].coords + tri[2].coords) / 3.0;
                v += c.dot(&n2) / 6.0;
            }
        }
    }
    v
}

/// The part z ≤ 0 of a triangle, as triangles (a fan of the clipped polygon).
fn clip_triangle(t: &[Point3<f64>]) -> Vec<[Point3<f64>; 3]> {
    let mut poly = Vec::new();
    for i in 0..3 {
        let (a, b) = (t[i], t[(i + 1) % 3]);
        if a.z <= 0.0 {
            poly.push(a);
        }
        if (a.z <= 0.0) != (b.z <= 0.0) {
            let s = a.z / (a.z - b.z);
            poly.push(a + s * (b - a));
        }
    }
    (1..poly.len().saturating_sub(1))
        .map(|k| [poly[0], poly[k], poly[k + 1]])
        .collect()
}

struct Figures {
    shells: usize,
    nodes: usize,
    mass_rel: f64,
    cg_err: f64,
    volume_rel: f64,
}

/// The checks every fixture passes; returns its figures.
fn check(fx: &Fixture, volume_tol_rel: f64) -> Figures {
    let model = round_trip(fx);
    let d = &fx.design;
    let mm = mass_model(&model).unwrap();
    let props = mm.properties();
    let mass_rel = (props.total - d.mass_kg).abs() / d.mass_kg;
    assert!(
        mass_rel < 1e-7,
        "{}: mass {} vs design {}",
        fx.name,
        props.total,
        d.mass_kg
    );
    let cg = props.cg_model;
    let cg_err = (0..3)
        .map(|i| (cg[i] - d.cg_model[i]).abs())
        .fold(0.0, f64::max);
    assert!(
        cg_err < 1e-7 * fx.design.parameters[1].1,
        "{}: CG {cg:?} vs design {:?}",
        fx.name,
        d.cg_model
    );
    // floats level at the draft: the design is consistent with the hull
    assert!((d.cg_model[0] - d.cb_model[0]).abs() < 1e-6);
    assert!(d.cg_model[1].abs() < 1e-6);
    let rho_v = d.rho_water_kg_m3 * d.displacement_volume_m3;
    assert!(
        (d.mass_kg - rho_v).abs() < 1e-12 * rho_v,
        "{}: design mass {} is not ρ∇ = {rho_v}",
        fx.name,
        d.mass_kg
    );

    let faces = surface(fx, &model);
    let (edges, problems) = closure(&faces);
    assert!(
        problems.is_empty(),
        "{}: outer shell not closed or not consistently oriented ({} of {edges} edges), first: {:?}",
        fx.name,
        problems.len(),
        &problems[..problems.len().min(5)]
    );
    let v = enclosed_volume(&faces);
    assert!(v > 0.0, "{}: normals point inwards (volume {v})", fx.name);
    let volume_rel = (v - d.enclosed_volume_m3).abs() / d.enclosed_volume_m3;
    assert!(
        volume_rel < volume_tol_rel,
        "{}: enclosed volume {v} vs design hull {} ({volume_rel:.2e})",
        fx.name,
        d.enclosed_volume_m3
    );
    Figures {
        shells: model.elements.iter().filter(|e| e.kind.is_shell()).count(),
        nodes: model.nodes.len(),
        mass_rel,
        cg_err,
        volume_rel,
    }
}

#[test]
fn barge_is_consistent_and_its_hydrostatics_analytic() {
    let p = BargeParams::default();
    let fx = barge(&p).unwrap();
    let f = check(&fx, 1e-12);
    // a box is exact: the volume below the waterline is L·B·T to round-off
    let model = round_trip(&fx);
    let below = volume_below(&surface(&fx, &model), p.draft_m);
    let exact = p.length_m * p.beam_m * p.draft_m;
    assert!((below - exact).abs() < 1e-9 * exact, "{below} vs {exact}");
    assert!((500..20_000).contains(&f.shells), "{} shells", f.shells);
    println!(
        "barge: {} nodes, {} shells, mass rel {:.1e}, cg {:.1e} m, volume rel {:.1e}",
        f.nodes, f.shells, f.mass_rel, f.cg_err, f.volume_rel
    );
}

#[test]
fn wigley_volume_matches_four_ninths_lbt() {
    let p = WigleyParams::default();
    let fx = wigley(&p).unwrap();
    // chordal error of straight edges on the parabolic sections and waterlines
    let f = check(&fx, 5e-3);
    let model = round_trip(&fx);
    let below = volume_below(&surface(&fx, &model), p.draft_m);
    let exact = 4.0 / 9.0 * p.length_m * p.beam_m * p.draft_m;
    let rel = (below - exact) / exact;
    // inscribed polylines: the mesh is slightly smaller than the hull
    assert!(rel < 0.0 && rel > -1e-2, "{below} vs {exact} ({rel:.2e})");
    // and the error falls as h² when the mesh is refined
    let fine = wigley(&WigleyParams {
        element_size_m: p.element_size_m / 2.0,
        ..p
    })
    .unwrap();
    let fm = round_trip(&fine);
    let rel_fine = (volume_below(&surface(&fine, &fm), p.draft_m) - exact) / exact;
    let order = (rel / rel_fine).log2();
    assert!(
        (1.7..2.3).contains(&order),
        "order {order} ({rel:.2e} → {rel_fine:.2e})"
    );
    println!(
        "wigley: {} nodes, {} shells, mass rel {:.1e}, cg {:.1e} m, enclosed rel {:.1e}, below-WL rel {rel:.2e} (h/2: {rel_fine:.2e})",
        f.nodes, f.shells, f.mass_rel, f.cg_err, f.volume_rel
    );
}

#[test]
fn frigate_is_consistent_and_typical() {
    let p = FrigateParams::default();
    let fx = frigate(&p).unwrap();
    let f = check(&fx, 5e-3);
    assert!(
        (5_000..=10_000).contains(&f.shells),
        "{} shell elements at the default size",
        f.shells
    );
    let model = round_trip(&fx);
    let counts = model.element_counts();
    assert!(counts["CTRIA3"] > 0 && counts["CQUAD4"] > counts["CTRIA3"]);
    assert!(counts["CBAR"] > 0 && counts["CONM2"] > 10);
    let props = mass_model(&model).unwrap().properties();
    let (m, cg, i) = (props.total, props.cg_model, props.inertia_cg_model);
    let kg = cg.z;
    let k_roll = (i[(0, 0)] / m).sqrt();
    let k_pitch = (i[(1, 1)] / m).sqrt();
    println!(
        "frigate: {} nodes, {} shells ({counts:?}), mass {:.1} t, KG {kg:.3} m, k_roll {:.3} B, k_pitch {:.3} L, mass rel {:.1e}, cg {:.1e} m, enclosed rel {:.2e}",
        f.nodes,
        f.shells,
        m / 1000.0,
        k_roll / p.beam_m,
        k_pitch / p.length_m,
        f.mass_rel,
        f.cg_err,
        f.volume_rel
    );
    assert!((3_000e3..4_000e3).contains(&m), "mass {m} kg");
    assert!((5.5..6.5).contains(&kg), "KG {kg} m");
    assert!(
        (0.35..=0.40).contains(&(k_roll / p.beam_m)),
        "roll radius {k_roll} m"
    );
    assert!(
        (0.23..=0.27).contains(&(k_pitch / p.length_m)),
        "pitch radius {k_pitch} m"
    );
    // the displaced volume of the mesh below the waterline is the design's
    let below = volume_below(&surface(&fx, &model), p.draft_m);
    let rel = (below - fx.design.displacement_volume_m3) / fx.design.displacement_volume_m3;
    assert!(rel.abs() < 5e-3, "below-WL volume {below} ({rel:.2e})");
}

/// Where a cut's point lies: on a mesh edge (its two node ids, sorted), or where a cut
/// segment leaves z ≤ the clip height (the segment's index).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum CutPoint {
    Edge(u32, u32),
    Clipped(usize),
}

/// A connected piece of a cut.
#[derive(Debug)]
struct Piece {
    /// Every point has two segments (a closed loop); open pieces end where they were
    /// clipped.
    closed: bool,
    segments: usize,
    z_min: f64,
    z_max: f64,
}

/// The cut of the faces (as triangles, quads split on their first diagonal, as
/// [`triangles`]) by the plane x = `xc`, clipped to z ≤ `z_clip`, in connected pieces
/// (points on the same mesh edge are one point), lowest first.
fn cut_pieces(faces: &[(Vec<u32>, Vec<Point3<f64>>)], xc: f64, z_clip: f64) -> Vec<Piece> {
    let mut segments: Vec<[(CutPoint, Point3<f64>); 2]> = Vec::new();
    for (ids, pts) in faces {
        let tris: Vec<[usize; 3]> = if ids.len() == 3 {
            vec![[0, 1, 2]]
        } else {
            vec![[0, 1, 2], [0, 2, 3]]
        };
        for t in tris {
            let mut ends = Vec::new();
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let (pa, pb) = (pts[a], pts[b]);
                assert!(
                    (pa.x - xc).abs() > 1e-6,
                    "node {} lies on the cut x = {xc}",
                    ids[a]
                );
                if (pa.x < xc) != (pb.x < xc) {
                    let s = (xc - pa.x) / (pb.x - pa.x);
                    let key = CutPoint::Edge(ids[a].min(ids[b]), ids[a].max(ids[b]));
                    ends.push((key, pa + s * (pb - pa)));
                }
            }
            if ends.len() == 2 {
                segments.push([ends[0], ends[1]]);
            }
        }
    }
    // clip to z ≤ z_clip
    let mut kept: Vec<[(CutPoint, Point3<f64>); 2]> = Vec::new();
    for (n, [a, b]) in segments.into_iter().enumerate() {
        match (a.1.z <= z_clip, b.1.z <= z_clip) {
            (true, true) => kept.push([a, b]),
            (false, false) => {}
            (ina, _) => {
                let (lo, hi) = if ina { (a, b) } else { (b, a) };
                let s = (z_clip - lo.1.z) / (hi.1.z - lo.1.z);
                kept.push([lo, (CutPoint::Clipped(n), lo.1 + s * (hi.1 - lo.1))]);
            }
        }
    }
    // connected pieces by union-find on the points
    let mut index: HashMap<CutPoint, usize> = HashMap::new();
    let mut parent: Vec<usize> = Vec::new();
    let mut degree: Vec<usize> = Vec::new();
    let mut z: Vec<f64> = Vec::new();
    fn find(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for seg in &kept {
        let mut ends = [0; 2];
        for (e, (key, p)) in seg.iter().enumerate() {
            let i = *index.entry(*key).or_insert_with(|| {
                parent.push(parent.len());
                degree.push(0);
                z.push(p.z);
                parent.len() - 1
            });
            degree[i] += 1;
            ends[e] = i;
        }
        let (ra, rb) = (find(&mut parent, ends[0]), find(&mut parent, ends[1]));
        parent[ra] = rb;
    }
    let mut pieces: HashMap<usize, Piece> = HashMap::new();
    for i in 0..parent.len() {
        let r = find(&mut parent, i);
        let piece = pieces.entry(r).or_insert(Piece {
            closed: true,
            segments: 0,
            z_min: f64::INFINITY,
            z_max: f64::NEG_INFINITY,
        });
        piece.closed &= degree[i] == 2;
        piece.segments += degree[i];
        piece.z_min = piece.z_min.min(z[i]);
        piece.z_max = piece.z_max.max(z[i]);
    }
    let mut out: Vec<Piece> = pieces
        .into_values()
        .map(|p| Piece {
            segments: p.segments / 2,
            ..p
        })
        .collect();
    out.sort_by(|a, b| a.z_min.total_cmp(&b.z_min));
    out
}

#[test]
fn containership_is_consistent_and_has_a_bulb_and_an_aperture() {
    let p = ContainershipParams::default();
    let fx = containership(&p).unwrap();
    let f = check(&fx, 5e-3);
    let model = round_trip(&fx);
    let (l, t, d) = (p.length_m, p.draft_m, p.depth_m);
    assert!(
        (5_000..=8_000).contains(&model.elements.len()),
        "{} elements at the default size",
        model.elements.len()
    );
    let counts = model.element_counts();
    assert!(counts["CTRIA3"] > 0 && counts["CQUAD4"] > counts["CTRIA3"]);
    assert!(counts["CBAR"] > 0 && counts["CONM2"] > 10);
    let props = mass_model(&model).unwrap().properties();
    let (m, kg) = (props.total, props.cg_model.z);
    println!(
        "containership: {} nodes, {} shells ({counts:?}), mass {:.1} t, KG {kg:.3} m, ∇ {:.1} m³, LCB {:.3} m, VCB {:.3} m, enclosed {:.1} m³, mass rel {:.1e}, cg {:.1e} m, enclosed rel {:.2e}",
        f.nodes,
        f.shells,
        m / 1000.0,
        fx.design.displacement_volume_m3,
        fx.design.cb_model[0],
        fx.design.cb_model[2],
        fx.design.enclosed_volume_m3,
        f.mass_rel,
        f.cg_err,
        f.volume_rel
    );
    assert!((kg - 0.6 * d).abs() < 1e-6 * d, "KG {kg} m");
    // a merchant hull: block coefficient 0.6 to 0.8, LCB near midships
    let cb = fx.design.displacement_volume_m3 / (l * p.beam_m * t);
    assert!((0.6..0.8).contains(&cb), "block coefficient {cb}");
    assert!((0.45..0.52).contains(&(fx.design.cb_model[0] / l)));
    // the displaced volume of the mesh below the waterline is the design's
    let faces = surface(&fx, &model);
    let below = volume_below(&faces, t);
    let rel = (below - fx.design.displacement_volume_m3) / fx.design.displacement_volume_m3;
    assert!(rel.abs() < 5e-3, "below-WL volume {below} ({rel:.2e})");

    // the bulb: between the stem at the waterline (0.98 L) and the bulb's tip (1.01 L)
    // the wetted section is one closed loop under water
    let x_bulb = 0.9963 * l;
    let bulb = cut_pieces(&faces, x_bulb, t);
    assert_eq!(bulb.len(), 1, "x = {x_bulb}: {bulb:?}");
    assert!(bulb[0].closed && bulb[0].segments >= 6, "{bulb:?}");
    assert!(
        bulb[0].z_max < 0.8 * t && bulb[0].z_min > 0.1 * t,
        "the bulb at x = {x_bulb} is not under water off the keel: {bulb:?}"
    );
    // and the dry stem above the waterline is there too, separately
    let whole = cut_pieces(&faces, x_bulb, f64::INFINITY);
    assert_eq!(whole.len(), 2, "{whole:?}");
    assert!(whole[1].closed && whole[1].z_min > t, "{whole:?}");
    // the notch: just aft of the waterline stem, the bulb and the stem above it
    let x_notch = 0.9771 * l;
    let notch = cut_pieces(&faces, x_notch, t);
    assert_eq!(notch.len(), 2, "x = {x_notch}: {notch:?}");
    assert!(notch[0].closed && notch[0].z_max < 0.8 * t, "{notch:?}");
    assert!(!notch[1].closed && notch[1].z_max == t, "{notch:?}");

    // the aperture (0.03–0.06 L, 0.15–0.7 T): the hull above the hole, open at the
    // waterline on both sides, and the sole piece below it, a closed loop under water
    let x_aperture = 0.0401 * l;
    let cut = cut_pieces(&faces, x_aperture, t);
    assert_eq!(cut.len(), 2, "x = {x_aperture}: {cut:?}");
    let (sole, hull) = (&cut[0], &cut[1]);
    assert!(sole.closed, "{sole:?}");
    assert!(
        sole.z_min.abs() < 1e-9 && (sole.z_max - 0.15 * t).abs() < 1e-9,
        "{sole:?}"
    );
    assert!(!hull.closed && hull.z_max == t, "{hull:?}");
    assert!(
        (hull.z_min - 0.7 * t).abs() < 1e-9,
        "aperture top: {hull:?}"
    );
    // aft of the aperture (the stern post) and forward of it the skeg is whole
    for x in [0.0251 * l, 0.0701 * l] {
        let cut = cut_pieces(&faces, x, t);
        assert!(
            cut.len() == 1 && cut[0].z_min.abs() < 1e-9,
            "x = {x}: {cut:?}"
        );
    }
    // aft of the skeg the transom's lower edge is 0.85 T above the keel
    let cut = cut_pieces(&faces, 0.0051 * l, t);
    assert!(
        cut.len() == 1 && (cut[0].z_min - 0.85 * t).abs() < 1e-9,
        "{cut:?}"
    );
}

#[test]
fn containership_design_is_the_exact_hull_at_any_element_size() {
    // the design values come from the analytic surface, not from the mesh: they agree
    // between element sizes to the extrapolated quadrature's residual (measured 2e-9)
    let a = containership(&ContainershipParams::default())
        .unwrap()
        .design;
    let b = containership(&ContainershipParams {
        element_size_m: 4.0,
        ..Default::default()
    })
    .unwrap()
    .design;
    for (x, y, what) in [
        (a.displacement_volume_m3, b.displacement_volume_m3, "∇"),
        (
            a.enclosed_volume_m3,
            b.enclosed_volume_m3,
            "enclosed volume",
        ),
        (a.cb_model[0], b.cb_model[0], "LCB"),
        (a.cb_model[2], b.cb_model[2], "VCB"),
    ] {
        assert!((x - y).abs() < 1e-7 * x.abs(), "{what}: {x} vs {y}");
    }
}

#[test]
fn generation_is_deterministic() {
    let p = FrigateParams {
        element_size_m: 3.0,
        ..Default::default()
    };
    let bytes = |fx: Fixture| {
        let mut b = Vec::new();
        write_fixture_bdf(&fx, &mut b).unwrap();
        b
    };
    assert!(bytes(frigate(&p).unwrap()) == bytes(frigate(&p).unwrap()));
    assert!(
        bytes(wigley(&WigleyParams::default()).unwrap())
            == bytes(wigley(&WigleyParams::default()).unwrap())
    );
    let c = ContainershipParams::default();
    assert!(bytes(containership(&c).unwrap()) == bytes(containership(&c).unwrap()));
}

/// The committed fixtures and the parameters they were made with.
fn committed() -> Vec<(&'static str, Fixture)> {
    vec![
        (
            "fixtures/frigate.bdf",
            frigate(&FrigateParams {
                element_size_m: 4.0,
                ..Default::default()
            })
            .unwrap(),
        ),
        (
            "fixtures/wigley.bdf",
            wigley(&WigleyParams {
                element_size_m: 2.5,
                ..Default::default()
            })
            .unwrap(),
        ),
        (
            "fixtures/barge.bdf",
            barge(&BargeParams {
                element_size_m: 2.0,
                ..Default::default()
            })
            .unwrap(),
        ),
        (
            "fixtures/containership.bdf",
            containership(&ContainershipParams {
                element_size_m: 5.0,
                ..Default::default()
            })
            .unwrap(),
        ),
    ]
}

#[test]
fn committed_fixtures_are_current() {
    let mut total = 0;
    for (path, fx) in committed() {
        let mut want = Vec::new();
        write_fixture_bdf_as(&fx, path, &mut want).unwrap();
        let have = std::fs::read(root().join(path)).unwrap_or_default();
        assert!(
            have == want,
            "{path} is stale or missing: regenerate with `cargo run --release -- {}`",
            fx.command(path).trim_start_matches("seaload ")
        );
        total += have.len();
        // and it is a valid fixture in its own right
        check(&fx, 2e-2);
    }
    assert!(total < 5 << 20, "fixtures total {total} bytes");
}

fn seaload() -> Command {
    Command::new(env!("CARGO_BIN_EXE_seaload"))
}

fn tmp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("seaload-fixture-{}-{name}", std::process::id()))
}

#[test]
fn cli_writes_a_barge_that_reads_back() {
    let out = tmp("barge.bdf");
    let r = seaload()
        .args(["fixture", "barge", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        r.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let model = read_bdf(&out, &ReadOptions::default()).unwrap();
    let fx = barge(&BargeParams::default()).unwrap();
    assert_eq!(model.nodes.len(), fx.model.nodes.len());
    assert_eq!(model.elements.len(), fx.model.elements.len());
    // no temporary file left beside it
    let dir = out.parent().unwrap();
    let stem = out.file_name().unwrap().to_string_lossy().to_string();
    let leftovers: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.starts_with(&format!(".{stem}")))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    std::fs::remove_file(&out).unwrap();
}

#[test]
fn cli_parameters_reach_the_model() {
    let out = tmp("wigley.bdf");
    let r = seaload()
        .args([
            "fixture",
            "wigley",
            "--length",
            "50",
            "--element-size",
            "2",
            "-o",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        r.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let model = read_bdf(&out, &ReadOptions::default()).unwrap();
    let xmax = model
        .nodes
        .iter()
        .map(|n| n.position_model.x)
        .fold(f64::MIN, f64::max);
    assert!((xmax - 50.0).abs() < 1e-9, "{xmax}");
    std::fs::remove_file(&out).unwrap();
}

#[test]
fn cli_rejects_bad_parameters_with_exit_2() {
    let out = tmp("bad.bdf");
    for (args, needle) in [
        (vec!["fixture", "barge", "--length", "-5"], "length"),
        (vec!["fixture", "tanker"], "tanker"),
        (vec!["fixture", "frigate", "--draft", "20"], "draft"),
        (
            vec!["fixture", "containership", "--depth", "9"],
            "depth_m = 9",
        ),
        (vec!["fixture", "containership", "--kg", "7"], "--kg"),
    ] {
        let r = seaload().args(&args).arg("-o").arg(&out).output().unwrap();
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!out.exists());
    }
    // INP output reads back with the same mass as the BDF
    let inp = tmp("x.inp");
    let r = seaload()
        .args(["fixture", "barge", "-o"])
        .arg(&inp)
        .output()
        .unwrap();
    assert_eq!(
        r.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let bdf = tmp("x.bdf");
    let r = seaload()
        .args(["fixture", "barge", "-o"])
        .arg(&bdf)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(0));
    let a = seaload::inp::read_inp(&inp, &Default::default()).unwrap();
    let b = seaload::bdf::read_bdf(&bdf, &Default::default()).unwrap();
    let (ma, mb) = (
        seaload::model::mass::mass_model(&a).unwrap().properties(),
        seaload::model::mass::mass_model(&b).unwrap().properties(),
    );
    assert!((ma.total - mb.total).abs() <= 1e-9 * mb.total);
    assert!((ma.cg_model - mb.cg_model).norm() <= 1e-9 * mb.cg_model.coords.norm());
    let r = seaload()
        .args(["fixture", "barge", "-o"])
        .arg(tmp("x.txt"))
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2));
}

#[test]
fn cli_refuses_a_directory_as_output_and_leaves_nothing_behind() {
    // the output is written beside the target and renamed: a directory as target fails
    // cleanly and leaves nothing behind
    let dir = tmp("dir.bdf");
    std::fs::create_dir_all(&dir).unwrap();
    let r = seaload()
        .args(["fixture", "barge", "-o"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(
        r.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    assert!(dir.is_dir());
    std::fs::remove_dir(&dir).unwrap();
}
