//! The hull on the parametric fixtures: `auto` selects the outer envelope (outer shell,
//! weather deck and the outside of the frigate's superstructure) and nothing of the inner
//! structure, closed, with the design volume; orientation does not depend on the
//! elements' own node order; explicit selections; open, holed, non-manifold, two-sided
//! and non-orientable cases give their warnings with the right element ids.
//!
//! Tolerances: planar quads (the barge) agree to round-off; the design volumes of the
//! Wigley hull and the frigate are those of the exact hull, which the mesh's straight
//! edges miss by O(h²) (5e-3, as in tests/fixtures.rs); element areas are checked against
//! an independent 3×3 Gauss sum of the bilinear quads, which differs from the default 2×2
//! rule by the quadrature error on the warped quads (1e-6 relative in total).

use std::collections::{BTreeSet, HashMap};

use nalgebra::{Point3, Vector3};
use seaload::fixture::{
    BargeParams, ContainershipParams, Fixture, FrigateParams, WigleyParams, barge, containership,
    frigate, wigley,
};
use seaload::hull::{Hull, HullError, HullOptions, Selection, WarningKind, extract_hull};
use seaload::model::{
    Element, ElementCard, ElementData, ElementKind, Id, Model, NamedSet, Node, NodeIds,
};

fn auto(model: &Model) -> Hull {
    extract_hull(model, &HullOptions::default()).unwrap()
}

fn with(selection: Selection) -> HullOptions {
    HullOptions {
        selection,
        ..HullOptions::default()
    }
}

fn ids(h: &Hull) -> BTreeSet<Id> {
    h.faces.iter().map(|f| f.element).collect()
}

/// Shell elements whose property is in `pids`.
fn shells_with(model: &Model, pids: &[Id]) -> BTreeSet<Id> {
    model
        .elements
        .iter()
        .filter(|e| e.kind.is_shell() && pids.contains(&e.pid))
        .map(|e| e.id)
        .collect()
}

fn truth_pids(fx: &Fixture) -> Vec<Id> {
    let d = &fx.design;
    d.outer_shell_pids
        .iter()
        .chain(&d.weather_deck_pids)
        .copied()
        .collect()
}

fn corners(model: &Model, e: &Element) -> Vec<Point3<f64>> {
    e.nodes[..e.kind.corners()]
        .iter()
        .map(|&n| model.position(n).unwrap())
        .collect()
}

fn centroid(model: &Model, e: &Element) -> Point3<f64> {
    let c = corners(model, e);
    Point3::from(c.iter().map(|p| p.coords).sum::<Vector3<f64>>() / c.len() as f64)
}

/// Area of a corner-node element, independently of the hull module: exact for
/// triangles, 3×3 Gauss on the bilinear quad.
fn element_area(model: &Model, e: &Element) -> f64 {
    let p = corners(model, e);
    if p.len() == 3 {
        return 0.5 * (p[1] - p[0]).cross(&(p[2] - p[0])).norm();
    }
    let g = [
        (0.112_701_665_379_258_3, 5.0 / 18.0),
        (0.5, 8.0 / 18.0),
        (0.887_298_334_620_741_7, 5.0 / 18.0),
    ];
    let mut a = 0.0;
    for (u, wu) in g {
        for (v, wv) in g {
            let du = (1.0 - v) * (p[1] - p[0]) + v * (p[2] - p[3]);
            let dv = (1.0 - u) * (p[3] - p[0]) + u * (p[2] - p[1]);
            a += du.cross(&dv).norm() * wu * wv;
        }
    }
    a
}

/// Checks `auto` against the ground truth; returns (selected, volume).
fn check_auto(fx: &Fixture, volume_tol: f64) -> (usize, f64) {
    let model = &fx.model;
    let h = auto(model);
    let truth = shells_with(model, &truth_pids(fx));
    assert_eq!(ids(&h), truth, "{}: auto selection", fx.name);
    assert!(h.closed, "{}: {:?}", fx.name, h.warnings);
    assert!(h.warnings.is_empty(), "{}: {:?}", fx.name, h.warnings);
    // the fixtures' envelope normals point out by construction
    assert_eq!(h.flipped_count(), 0, "{}", fx.name);
    let area: f64 = model
        .elements
        .iter()
        .filter(|e| truth.contains(&e.id))
        .map(|e| element_area(model, e))
        .sum();
    assert!(
        (h.area_m2() - area).abs() < 1e-6 * area,
        "{}: area {} vs {area}",
        fx.name,
        h.area_m2()
    );
    let v = h.volume_m3();
    let rel = (v - fx.design.enclosed_volume_m3) / fx.design.enclosed_volume_m3;
    assert!(
        rel.abs() < volume_tol,
        "{}: volume {v} vs design {} ({rel:.2e})",
        fx.name,
        fx.design.enclosed_volume_m3
    );
    (h.faces.len(), v)
}

#[test]
fn auto_selects_the_barge_and_wigley_envelopes() {
    for (fx, tol) in [
        (barge(&BargeParams::default()).unwrap(), 1e-12),
        (
            barge(&BargeParams {
                element_size_m: 2.5,
                ..BargeParams::default()
            })
            .unwrap(),
            1e-12,
        ),
        (wigley(&WigleyParams::default()).unwrap(), 5e-3),
        (
            wigley(&WigleyParams {
                element_size_m: 2.0,
                ..WigleyParams::default()
            })
            .unwrap(),
            2e-2,
        ),
    ] {
        let (n, v) = check_auto(&fx, tol);
        println!(
            "{} (h = {} m): {n} elements selected, volume {v:.3} m³ vs design {:.3} m³",
            fx.name, fx.design.parameters[0].1, fx.design.enclosed_volume_m3
        );
    }
}

/// The containership's envelope is its outer shell and weather deck: the walk goes
/// through the propeller aperture (the tunnel's walls are outer shell, the skeg's inside
/// is not) and round the bulb; bulkheads and the second deck stay inside.
#[test]
fn auto_selects_the_containership_envelope_through_its_aperture() {
    for h in [2.5, 4.0] {
        let fx = containership(&ContainershipParams {
            element_size_m: h,
            ..ContainershipParams::default()
        })
        .unwrap();
        let (n, v) = check_auto(&fx, 5e-3);
        println!(
            "containership (h = {h} m): {n} elements selected, volume {v:.3} m³ vs design {:.3} m³",
            fx.design.enclosed_volume_m3
        );
    }
}

/// The frigate's envelope: the outer shell and the weather deck, plus the outside of the
/// superstructure. The superstructure is a deckhouse (walls PID 12, roof PID 13, front
/// wall PID 12) whose aft part is a hangar open aft, closed forward by the hangar
/// bulkhead (PID 14). So the outside is: the hull, the weather deck outside the closed
/// deckhouse (the hangar floor included), the deckhouse walls, roof and front forward of
/// the hangar bulkhead, and the hangar bulkhead's aft face. The hangar's walls and roof
/// face the outside on both sides and are left out with a warning; the weather deck
/// under the closed deckhouse is inside. The fixture's ground-truth lists name the
/// watertight hull only (outer shell + weather deck), which an explicit pid selection
/// reproduces with the design volume.
fn check_frigate(fx: &Fixture) {
    let model = &fx.model;
    let truth = shells_with(model, &truth_pids(fx));
    let by_pid = |pid: Id| model.elements.iter().filter(move |e| e.pid == pid);
    let x_hangar = by_pid(14)
        .map(|e| centroid(model, e).x)
        .fold(f64::NAN, f64::max);
    let fwd = |e: &&Element| centroid(model, e).x > x_hangar;
    let roof_fwd: Vec<&Element> = by_pid(13).filter(fwd).collect();
    let under_roof = |e: &Element| {
        let c = centroid(model, e);
        roof_fwd.iter().any(|r| {
            let rc = centroid(model, r);
            (rc.x - c.x).abs() < 1e-9 && (rc.y - c.y).abs() < 1e-9
        })
    };
    let mut expected: BTreeSet<Id> = truth
        .iter()
        .copied()
        .filter(|&id| {
            let e = model.element(id).unwrap();
            !(e.pid == 7 && under_roof(e))
        })
        .collect();
    expected.extend(by_pid(12).chain(by_pid(13)).filter(fwd).map(|e| e.id));
    expected.extend(by_pid(14).map(|e| e.id));
    let two_sided: Vec<Id> = by_pid(12)
        .chain(by_pid(13))
        .filter(|e| !fwd(e))
        .map(|e| e.id)
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    let h = auto(model);
    assert_eq!(ids(&h), expected);
    assert!(h.closed);
    assert_eq!(h.warnings.len(), 1, "{:?}", h.warnings);
    assert_eq!(h.warnings[0].kind, WarningKind::TwoSided);
    assert_eq!(h.warnings[0].element_ids, two_sided);
    for f in &h.faces {
        // hull, deck and deckhouse are built outward; the hangar bulkhead faces forward
        assert_eq!(f.flipped, f.pid == 14, "element {}", f.element);
    }
    // no inner structure: decks 8, 9, bulkheads 10, girder 11
    assert!(h.faces.iter().all(|f| !(8..=11).contains(&f.pid)));
    // the watertight hull by its pids has the design volume
    let w = extract_hull(model, &with(Selection::Pids(truth_pids(fx)))).unwrap();
    assert_eq!(ids(&w), truth);
    assert!(w.closed && w.warnings.is_empty(), "{:?}", w.warnings);
    assert_eq!(w.flipped_count(), 0);
    let rel = (w.volume_m3() - fx.design.enclosed_volume_m3) / fx.design.enclosed_volume_m3;
    assert!(rel.abs() < 5e-3, "{rel:.2e}");
    // and auto adds the closed deckhouse: roof area × height above the (flat) deck
    let z = |pid: Id| {
        by_pid(pid)
            .filter(fwd)
            .map(|e| centroid(model, e).z)
            .next()
            .unwrap()
    };
    let deck_z = model
        .elements
        .iter()
        .filter(|e| e.pid == 7 && under_roof(e))
        .map(|e| centroid(model, e).z)
        .fold(f64::NAN, f64::max);
    let house: f64 =
        roof_fwd.iter().map(|e| element_area(model, e)).sum::<f64>() * (z(13) - deck_z);
    let extra = h.volume_m3() - w.volume_m3();
    assert!((extra - house).abs() < 1e-9 * house, "{extra} vs {house}");
    println!(
        "frigate (h = {} m): auto {} elements ({} two-sided left out), volume {:.3} m³ = watertight hull {:.3} m³ (design {:.3} m³, {rel:.2e}) + deckhouse {house:.3} m³",
        fx.design.parameters[0].1,
        h.faces.len(),
        two_sided.len(),
        h.volume_m3(),
        w.volume_m3(),
        fx.design.enclosed_volume_m3
    );
}

#[test]
fn auto_selects_the_frigate_envelope_with_its_superstructure() {
    check_frigate(&frigate(&FrigateParams::default()).unwrap());
    check_frigate(
        &frigate(&FrigateParams {
            element_size_m: 3.2,
            ..FrigateParams::default()
        })
        .unwrap(),
    );
}

/// xorshift64: deterministic pseudo-random bits for the tests.
struct Rng(u64);
impl Rng {
    fn bit(&mut self) -> bool {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0 >> 63 == 1
    }
}

/// Reverses the node order of about half of the shell elements; returns their ids.
fn flip_half(model: &mut Model, seed: u64) -> BTreeSet<Id> {
    let mut rng = Rng(seed);
    let mut flipped = BTreeSet::new();
    for e in model.elements.iter_mut().filter(|e| e.kind.is_shell()) {
        if rng.bit() {
            let n: Vec<Id> = e.nodes.to_vec();
            let k = e.kind.corners();
            let mut r: Vec<Id> = std::iter::once(n[0])
                .chain(n[1..k].iter().rev().copied())
                .collect();
            if n.len() == 2 * k {
                r.extend((0..k).rev().map(|i| n[k + i]));
            }
            e.nodes = NodeIds::from_slice(&r);
            flipped.insert(e.id);
        }
    }
    flipped
}

fn assert_same_orientation(a: &Hull, b: &Hull, reversed: &BTreeSet<Id>) {
    assert_eq!(ids(a), ids(b));
    let by: HashMap<Id, _> = b.faces.iter().map(|f| (f.element, f)).collect();
    for f in &a.faces {
        let g = by[&f.element];
        let (na, nb) = (f.mean_normal_model(), g.mean_normal_model());
        assert!(
            (na.into_inner() - nb.into_inner()).norm() < 1e-9,
            "element {}",
            f.element
        );
        assert_eq!(
            g.flipped,
            f.flipped != reversed.contains(&f.element),
            "element {}",
            f.element
        );
    }
}

#[test]
fn orientation_does_not_depend_on_the_node_order() {
    for (fx, seed) in [
        (barge(&BargeParams::default()).unwrap(), 1),
        (wigley(&WigleyParams::default()).unwrap(), 2),
        (frigate(&FrigateParams::default()).unwrap(), 3),
        (containership(&ContainershipParams::default()).unwrap(), 4),
    ] {
        let h = auto(&fx.model);
        let mut model = fx.model.clone();
        let reversed = flip_half(&mut model, 0x9e37_79b9_7f4a_7c15 ^ seed);
        assert!(reversed.len() > model.elements.len() / 5);
        let g = auto(&model);
        assert_same_orientation(&h, &g, &reversed);
        assert_eq!(g.warnings, h.warnings);
        assert!((g.volume_m3() - h.volume_m3()).abs() < 1e-9 * h.volume_m3());
        // an explicit selection too
        let sel = with(Selection::Pids(truth_pids(&fx)));
        assert_same_orientation(
            &extract_hull(&fx.model, &sel).unwrap(),
            &extract_hull(&model, &sel).unwrap(),
            &reversed,
        );
    }
}

/// The barge without its weather deck (and everything reversed at random).
#[test]
fn an_open_hull_is_reported_open_and_oriented_outward() {
    let fx = barge(&BargeParams::default()).unwrap();
    let closed = auto(&fx.model);
    let mut model = fx.model.clone();
    model
        .elements
        .retain(|e| !fx.design.weather_deck_pids.contains(&e.pid));
    model.build_indices();
    let reversed = flip_half(&mut model, 7);
    let h = auto(&model);
    assert!(!h.closed);
    assert_eq!(ids(&h), shells_with(&model, &fx.design.outer_shell_pids));
    let by: HashMap<Id, _> = closed.faces.iter().map(|f| (f.element, f)).collect();
    for f in &h.faces {
        let c = by[&f.element];
        assert!(
            (f.mean_normal_model().into_inner() - c.mean_normal_model().into_inner()).norm()
                < 1e-12
        );
        assert_eq!(f.flipped, reversed.contains(&f.element));
    }
    // one open loop along the deck edge at z = D
    assert_eq!(h.warnings.len(), 1, "{:?}", h.warnings);
    let w = &h.warnings[0];
    assert_eq!(w.kind, WarningKind::Open);
    let depth = BargeParams::default().depth_m;
    for [a, b] in &w.edges {
        assert!((model.position(*a).unwrap().z - depth).abs() < 1e-9);
        assert!((model.position(*b).unwrap().z - depth).abs() < 1e-9);
    }
    let top: BTreeSet<Id> = h
        .faces
        .iter()
        .filter(|f| {
            f.points_model
                .iter()
                .filter(|p| (p.z - depth).abs() < 1e-9)
                .count()
                == 2
        })
        .map(|f| f.element)
        .collect();
    assert_eq!(w.element_ids.iter().copied().collect::<BTreeSet<_>>(), top);
    assert!(
        w.message.contains(&format!("z = {depth:.3} m")),
        "{}",
        w.message
    );
}

/// Corner-node edges (sorted id pairs) of an element.
fn edges(e: &Element) -> Vec<[Id; 2]> {
    let k = e.kind.corners();
    (0..k)
        .map(|i| {
            let (a, b) = (e.nodes[i], e.nodes[(i + 1) % k]);
            [a.min(b), a.max(b)]
        })
        .collect()
}

#[test]
fn a_hole_is_reported_with_its_edges_and_neighbours() {
    let fx = barge(&BargeParams::default()).unwrap();
    let mut model = fx.model.clone();
    // a bottom plate that no inner plate touches
    let inner: BTreeSet<Id> = model
        .elements
        .iter()
        .filter(|e| e.kind.is_shell() && (e.pid == 5 || e.pid == 6))
        .flat_map(|e| e.nodes.to_vec())
        .collect();
    let gone = model
        .elements
        .iter()
        .find(|e| e.pid == 1 && e.nodes.iter().all(|n| !inner.contains(n)))
        .unwrap()
        .clone();
    model.elements.retain(|e| e.id != gone.id);
    model.build_indices();
    let h = auto(&model);
    assert!(!h.closed);
    let mut expected_ids = ids(&auto(&fx.model));
    expected_ids.remove(&gone.id);
    assert_eq!(ids(&h), expected_ids);
    assert_eq!(h.warnings.len(), 1, "{:?}", h.warnings);
    let w = &h.warnings[0];
    assert_eq!(w.kind, WarningKind::Open);
    let mut hole = edges(&gone);
    hole.sort_unstable();
    assert_eq!(w.edges, hole);
    let neighbours: Vec<Id> = model
        .elements
        .iter()
        .filter(|e| e.kind.is_shell() && edges(e).iter().any(|x| hole.contains(x)))
        .map(|e| e.id)
        .collect();
    assert_eq!(neighbours.len(), 4);
    assert_eq!(w.element_ids, neighbours);
}

#[test]
fn an_inner_deck_selected_with_the_shell_gives_non_manifold_edges() {
    let fx = barge(&BargeParams::default()).unwrap();
    let model = &fx.model;
    let mut pids = truth_pids(&fx);
    pids.push(5); // the inner deck
    let h = extract_hull(model, &with(Selection::Pids(pids.clone()))).unwrap();
    assert!(!h.closed);
    // expected: edges used by three or more of the selected elements
    let mut count: HashMap<[Id; 2], Vec<Id>> = HashMap::new();
    for e in model
        .elements
        .iter()
        .filter(|e| e.kind.is_shell() && pids.contains(&e.pid))
    {
        for x in edges(e) {
            count.entry(x).or_default().push(e.id);
        }
    }
    let mut nm: Vec<[Id; 2]> = count
        .iter()
        .filter(|(_, v)| v.len() > 2)
        .map(|(k, _)| *k)
        .collect();
    nm.sort_unstable();
    let mut elems: Vec<Id> = nm.iter().flat_map(|k| count[k].clone()).collect();
    elems.sort_unstable();
    elems.dedup();
    assert!(!nm.is_empty());
    let w: Vec<_> = h
        .warnings
        .iter()
        .filter(|w| w.kind == WarningKind::NonManifold)
        .collect();
    assert_eq!(w.len(), 1, "{:?}", h.warnings);
    assert_eq!(w[0].edges, nm);
    assert_eq!(w[0].element_ids, elems);
    // the envelope elements keep their outward orientation
    assert!(h.faces.iter().filter(|f| f.pid != 5).all(|f| !f.flipped));
    assert!(
        !h.warnings
            .iter()
            .any(|w| w.kind == WarningKind::InconsistentOrientation)
    );
}

fn add_node(model: &mut Model, id: Id, p: [f64; 3]) {
    model.nodes.push(Node {
        id,
        cp: 0,
        x_input: p,
        cd: 0,
        position_model: Point3::from(p),
        span: Default::default(),
    });
}

fn add_quad(model: &mut Model, id: Id, pid: Id, nodes: [Id; 4]) {
    let mut e = model
        .elements
        .iter()
        .find(|e| e.kind == ElementKind::Quad4)
        .unwrap()
        .clone();
    e.id = id;
    e.pid = pid;
    e.card = ElementCard::CQUAD4;
    e.nodes = NodeIds::from_slice(&nodes);
    e.data = ElementData::None;
    model.elements.push(e);
}

/// A bilge-keel-like fin on the barge's side: both its sides face the water.
#[test]
fn a_fin_standing_out_is_two_sided_and_left_out() {
    let fx = barge(&BargeParams::default()).unwrap();
    let mut model = fx.model.clone();
    let before = auto(&model);
    // an edge of two side plates (PID 2) on the port side, away from the ends
    let side: Vec<&Element> = model.elements.iter().filter(|e| e.pid == 2).collect();
    let mut count: HashMap<[Id; 2], usize> = HashMap::new();
    for e in &side {
        for x in edges(e) {
            *count.entry(x).or_default() += 1;
        }
    }
    let half_beam = BargeParams::default().beam_m / 2.0;
    let [a, b] = *count
        .iter()
        .filter(|(k, n)| {
            let (pa, pb) = (model.position(k[0]).unwrap(), model.position(k[1]).unwrap());
            **n == 2
                && (pa.y - half_beam).abs() < 1e-9
                && (pa.z - pb.z).abs() < 1e-9
                && pa.z > 0.5
                && pa.x > 2.0
        })
        .map(|(k, _)| k)
        .min()
        .unwrap();
    let (pa, pb) = (model.position(a).unwrap(), model.position(b).unwrap());
    let nid = model.nodes.iter().map(|n| n.id).max().unwrap();
    add_node(&mut model, nid + 1, [pb.x, pb.y + 0.5, pb.z]);
    add_node(&mut model, nid + 2, [pa.x, pa.y + 0.5, pa.z]);
    let fin = model.elements.iter().map(|e| e.id).max().unwrap() + 1;
    add_quad(&mut model, fin, 2, [a, b, nid + 1, nid + 2]);
    model.build_indices();
    let h = auto(&model);
    assert_eq!(ids(&h), ids(&before));
    assert!(h.closed);
    assert_eq!(h.warnings.len(), 1, "{:?}", h.warnings);
    assert_eq!(h.warnings[0].kind, WarningKind::TwoSided);
    assert_eq!(h.warnings[0].element_ids, vec![fin]);
    // selected by its pid, the fin makes the edge non-manifold and gets oriented anyway
    let p = extract_hull(&model, &with(Selection::Pids(vec![2]))).unwrap();
    assert!(p.faces.iter().any(|f| f.element == fin));
    let nm: Vec<_> = p
        .warnings
        .iter()
        .filter(|w| w.kind == WarningKind::NonManifold)
        .collect();
    assert_eq!(nm.len(), 1);
    assert_eq!(nm[0].edges, vec![[a.min(b), a.max(b)]]);
}

/// A Möbius strip cannot be oriented: the selection says where.
#[test]
fn a_moebius_strip_is_reported_inconsistent() {
    let mut model = barge(&BargeParams::default()).unwrap().model;
    let shell = model.elements.iter().find(|e| e.pid == 1).unwrap().clone();
    model.elements.clear();
    model.nodes.clear();
    let n = 24;
    for i in 0..n {
        let phi = std::f64::consts::TAU * i as f64 / n as f64;
        let (r, half) = (10.0, 1.0);
        let radial = Vector3::new(phi.cos(), phi.sin(), 0.0);
        let across = (phi / 2.0).cos() * radial + (phi / 2.0).sin() * Vector3::z();
        let c = Point3::new(r * phi.cos(), r * phi.sin(), 5.0);
        add_node(&mut model, 2 * i as Id + 1, (c + half * across).into());
        add_node(&mut model, 2 * i as Id + 2, (c - half * across).into());
    }
    for i in 0..n as Id {
        let (a, b) = (2 * i + 1, 2 * i + 2);
        let (c, d) = if i + 1 == n as Id {
            (2, 1)
        } else {
            (2 * i + 3, 2 * i + 4)
        };
        let mut e = shell.clone();
        e.id = i + 1;
        e.nodes = NodeIds::from_slice(&[a, c, d, b]);
        model.elements.push(e);
    }
    model.build_indices();
    // auto: every strip element faces the outside on both sides: nothing is left
    assert!(matches!(
        extract_hull(&model, &HullOptions::default()),
        Err(HullError::EmptySelection { .. })
    ));
    let h = extract_hull(&model, &with(Selection::Pids(vec![1]))).unwrap();
    assert_eq!(h.faces.len(), n);
    let w: Vec<_> = h
        .warnings
        .iter()
        .filter(|w| w.kind == WarningKind::InconsistentOrientation)
        .collect();
    assert_eq!(w.len(), 1, "{:?}", h.warnings);
    assert_eq!(w[0].edges.len(), 1);
    assert_eq!(w[0].element_ids.len(), 2);
}

#[test]
fn sets_and_property_names_select_like_pids() {
    let fx = barge(&BargeParams::default()).unwrap();
    let mut model = fx.model.clone();
    let by_pid = extract_hull(&model, &with(Selection::Pids(truth_pids(&fx)))).unwrap();
    model.sets.push(NamedSet {
        name: "Hull".into(),
        nodes: false,
        ids: ids(&by_pid).into_iter().collect(),
    });
    let by_set = extract_hull(&model, &with(Selection::Set("HULL".into()))).unwrap();
    assert_eq!(by_set, by_pid);
    assert_eq!(ids(&by_pid), ids(&auto(&model)));
    // a property name (the fixture's region): the weather deck alone, open, normals up
    let deck = extract_hull(&model, &with(Selection::Set("weather deck".into()))).unwrap();
    assert_eq!(
        ids(&deck),
        shells_with(&model, &fx.design.weather_deck_pids)
    );
    assert!(!deck.closed);
    assert!(
        deck.faces
            .iter()
            .all(|f| f.gauss.iter().all(|g| g.normal_model.z > 0.999))
    );
    // an inner bulkhead on its own: consistently oriented, open
    let bh = extract_hull(&model, &with(Selection::Pids(vec![6]))).unwrap();
    assert!(!bh.closed);
    assert!(
        !bh.warnings
            .iter()
            .any(|w| w.kind == WarningKind::InconsistentOrientation)
    );
}

#[test]
fn bad_selections_are_errors_with_the_facts() {
    let fx = barge(&BargeParams::default()).unwrap();
    let m = &fx.model;
    assert_eq!(
        extract_hull(m, &with(Selection::Pids(vec![1, 99]))),
        Err(HullError::UnknownPids { pids: vec![99] })
    );
    // PID 21 is a bar property
    assert_eq!(
        extract_hull(m, &with(Selection::Pids(vec![21]))),
        Err(HullError::PidsWithoutShells { pids: vec![21] })
    );
    assert!(matches!(
        extract_hull(m, &with(Selection::Set("nothing".into()))),
        Err(HullError::UnknownSet { .. })
    ));
    let bad = HullOptions {
        quad_order: 9,
        ..HullOptions::default()
    };
    assert_eq!(
        extract_hull(m, &bad),
        Err(HullError::QuadOrder { order: 9 })
    );
    let bad = HullOptions {
        tri_points: 4,
        ..HullOptions::default()
    };
    assert_eq!(
        extract_hull(m, &bad),
        Err(HullError::TriPoints { points: 4 })
    );
    let mut bars = m.clone();
    bars.elements.retain(|e| !e.kind.is_shell());
    bars.build_indices();
    assert_eq!(
        extract_hull(&bars, &HullOptions::default()),
        Err(HullError::NoShellElements)
    );
}
