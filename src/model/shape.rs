//! Shape functions and integration rules of the isoparametric elements, in natural
//! coordinates. Used for areas, volumes, mass lumping and (later) Gauss points on the hull.

use super::ElementKind;

/// One integration point: natural coordinates and weight (the weights of a rule sum to
/// the measure of the reference element: 4 for the quad, ½ for the triangle, 8 for the
/// hexahedron, ⅙ for the tetrahedron, 1 for the wedge).
#[derive(Debug, Clone, Copy)]
pub struct QuadPoint {
    /// Natural coordinates (unused ones are 0).
    pub xi: [f64; 3],
    /// Weight.
    pub w: f64,
}

const G2: [f64; 2] = [-0.577_350_269_189_625_8, 0.577_350_269_189_625_8];
const G3: [f64; 3] = [-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4];
const W3: [f64; 3] = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];

fn tensor2d(n: usize) -> Vec<QuadPoint> {
    let (p, w): (&[f64], &[f64]) = if n == 2 {
        (&G2, &[1.0, 1.0])
    } else {
        (&G3, &W3)
    };
    let mut v = Vec::new();
    for (i, a) in p.iter().enumerate() {
        for (j, b) in p.iter().enumerate() {
            v.push(QuadPoint {
                xi: [*a, *b, 0.0],
                w: w[i] * w[j],
            });
        }
    }
    v
}

fn tensor3d(n: usize) -> Vec<QuadPoint> {
    let (p, w): (&[f64], &[f64]) = if n == 2 {
        (&G2, &[1.0, 1.0])
    } else {
        (&G3, &W3)
    };
    let mut v = Vec::new();
    for (i, a) in p.iter().enumerate() {
        for (j, b) in p.iter().enumerate() {
            for (k, c) in p.iter().enumerate() {
                v.push(QuadPoint {
                    xi: [*a, *b, *c],
                    w: w[i] * w[j] * w[k],
                });
            }
        }
    }
    v
}

/// Triangle rules in area coordinates (L2, L3), weights summing to ½.
fn triangle(degree: usize) -> Vec<QuadPoint> {
    if degree <= 2 {
        let a = 1.0 / 6.0;
        let b = 2.0 / 3.0;
        [(a, a), (b, a), (a, b)]
            .iter()
            .map(|&(x, y)| QuadPoint {
                xi: [x, y, 0.0],
                w: 1.0 / 6.0,
            })
            .collect()
    } else {
        // 7-point rule of degree 5 (Radon).
        let s15 = 15f64.sqrt();
        let a1 = (6.0 - s15) / 21.0;
        let b1 = (9.0 + 2.0 * s15) / 21.0;
        let a2 = (6.0 + s15) / 21.0;
        let b2 = (9.0 - 2.0 * s15) / 21.0;
        let w1 = (155.0 - s15) / 2400.0;
        let w2 = (155.0 + s15) / 2400.0;
        let mut v = vec![QuadPoint {
            xi: [1.0 / 3.0, 1.0 / 3.0, 0.0],
            w: 9.0 / 80.0,
        }];
        for (x, y) in [(a1, a1), (b1, a1), (a1, b1)] {
            v.push(QuadPoint {
                xi: [x, y, 0.0],
                w: w1,
            });
        }
        for (x, y) in [(a2, a2), (b2, a2), (a2, b2)] {
            v.push(QuadPoint {
                xi: [x, y, 0.0],
                w: w2,
            });
        }
        v
    }
}

/// Tetrahedron rule of degree 2 (4 points), weights summing to ⅙.
fn tetra() -> Vec<QuadPoint> {
    let a = 0.585_410_196_624_968_5;
    let b = 0.138_196_601_125_010_5;
    [[b, b, b], [a, b, b], [b, a, b], [b, b, a]]
        .iter()
        .map(|&xi| QuadPoint { xi, w: 1.0 / 24.0 })
        .collect()
}

/// Wedge rule: triangle (degree 2) × 2-point Gauss, weights summing to 1.
fn wedge() -> Vec<QuadPoint> {
    let mut v = Vec::new();
    for t in triangle(2) {
        for z in G2 {
            v.push(QuadPoint {
                xi: [t.xi[0], t.xi[1], z],
                w: t.w,
            });
        }
    }
    v
}

/// The geometry used to integrate an element: the shape-function family and its rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Geometry {
    /// Linear triangle.
    Tri3,
    /// Quadratic triangle.
    Tri6,
    /// Bilinear quadrilateral.
    Quad4,
    /// Serendipity quadrilateral.
    Quad8,
    /// Linear tetrahedron.
    Tet4,
    /// Quadratic tetrahedron.
    Tet10,
    /// Linear wedge.
    Wedge6,
    /// Trilinear hexahedron (also the pyramid, as a hexahedron with a collapsed top).
    Hex8,
}

impl Geometry {
    /// The geometry seaload integrates an element kind with. Quadratic wedges, pyramids
    /// and hexahedra are integrated through their corner nodes (straight edges): see
    /// `formats/bdf.md`.
    pub fn of(kind: ElementKind) -> Option<Geometry> {
        use ElementKind::*;
        Some(match kind {
            Tria3 => Geometry::Tri3,
            Tria6 => Geometry::Tri6,
            Quad4 | Shear => Geometry::Quad4,
            Quad8 => Geometry::Quad8,
            Tetra4 => Geometry::Tet4,
            Tetra10 => Geometry::Tet10,
            Penta6 | Penta15 => Geometry::Wedge6,
            Hexa8 | Hexa20 | Pyram5 | Pyram13 => Geometry::Hex8,
            Bar | Beam | Rod | Conrod => return None,
        })
    }

    /// Number of nodes of the shape functions.
    pub fn nodes(self) -> usize {
        match self {
            Geometry::Tri3 => 3,
            Geometry::Tri6 => 6,
            Geometry::Quad4 | Geometry::Tet4 => 4,
            Geometry::Quad8 | Geometry::Hex8 => 8,
            Geometry::Tet10 => 10,
            Geometry::Wedge6 => 6,
        }
    }

    /// True for 2-D (surface) geometries.
    pub fn is_surface(self) -> bool {
        matches!(
            self,
            Geometry::Tri3 | Geometry::Tri6 | Geometry::Quad4 | Geometry::Quad8
        )
    }

    /// The integration rule used for mass: exact for straight-edged elements with
    /// thickness linear over the element.
    pub fn rule(self) -> Vec<QuadPoint> {
        match self {
            Geometry::Tri3 => triangle(2),
            Geometry::Tri6 => triangle(5),
            Geometry::Quad4 => tensor2d(2),
            Geometry::Quad8 => tensor2d(3),
            Geometry::Tet4 | Geometry::Tet10 => tetra(),
            Geometry::Wedge6 => wedge(),
            Geometry::Hex8 => tensor3d(2),
        }
    }

    /// Shape functions `n` and their derivatives `d[k][i] = ∂N_i/∂ξ_k` at `xi`.
    pub fn eval(self, xi: [f64; 3], n: &mut [f64], d: &mut [[f64; 10]; 3]) {
        let [r, s, t] = xi;
        match self {
            Geometry::Tri3 => {
                n[..3].copy_from_slice(&[1.0 - r - s, r, s]);
                d[0][..3].copy_from_slice(&[-1.0, 1.0, 0.0]);
                d[1][..3].copy_from_slice(&[-1.0, 0.0, 1.0]);
            }
            Geometry::Tri6 => {
                let l1 = 1.0 - r - s;
                let (l2, l3) = (r, s);
                n[..6].copy_from_slice(&[
                    l1 * (2.0 * l1 - 1.0),
                    l2 * (2.0 * l2 - 1.0),
                    l3 * (2.0 * l3 - 1.0),
                    4.0 * l1 * l2,
                    4.0 * l2 * l3,
                    4.0 * l3 * l1,
                ]);
                // dL1 = -1 in both directions
                d[0][..6].copy_from_slice(&[
                    -(4.0 * l1 - 1.0),
                    4.0 * l2 - 1.0,
                    0.0,
                    4.0 * (l1 - l2),
                    4.0 * l3,
                    -4.0 * l3,
                ]);
                d[1][..6].copy_from_slice(&[
                    -(4.0 * l1 - 1.0),
                    0.0,
                    4.0 * l3 - 1.0,
                    -4.0 * l2,
                    4.0 * l2,
                    4.0 * (l1 - l3),
                ]);
            }
            Geometry::Quad4 => {
                const C: [(f64, f64); 4] = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
                for (i, (a, b)) in C.iter().enumerate() {
                    n[i] = 0.25 * (1.0 + a * r) * (1.0 + b * s);
                    d[0][i] = 0.25 * a * (1.0 + b * s);
                    d[1][i] = 0.25 * b * (1.0 + a * r);
                }
            }
            Geometry::Quad8 => {
                const C: [(f64, f64); 8] = [
                    (-1.0, -1.0),
                    (1.0, -1.0),
                    (1.0, 1.0),
                    (-1.0, 1.0),
                    (0.0, -1.0),
                    (1.0, 0.0),
                    (0.0, 1.0),
                    (-1.0, 0.0),
                ];
                for (i, &(a, b)) in C.iter().enumerate() {
                    if i < 4 {
                        n[i] = 0.25 * (1.0 + a * r) * (1.0 + b * s) * (a * r + b * s - 1.0);
                        d[0][i] = 0.25 * a * (1.0 + b * s) * (2.0 * a * r + b * s);
                        d[1][i] = 0.25 * b * (1.0 + a * r) * (a * r + 2.0 * b * s);
                    } else if a == 0.0 {
                        n[i] = 0.5 * (1.0 - r * r) * (1.0 + b * s);
                        d[0][i] = -r * (1.0 + b * s);
                        d[1][i] = 0.5 * b * (1.0 - r * r);
                    } else {
                        n[i] = 0.5 * (1.0 + a * r) * (1.0 - s * s);
                        d[0][i] = 0.5 * a * (1.0 - s * s);
                        d[1][i] = -s * (1.0 + a * r);
                    }
                }
            }
            Geometry::Tet4 => {
                n[..4].copy_from_slice(&[1.0 - r - s - t, r, s, t]);
                d[0][..4].copy_from_slice(&[-1.0, 1.0, 0.0, 0.0]);
                d[1][..4].copy_from_slice(&[-1.0, 0.0, 1.0, 0.0]);
                d[2][..4].copy_from_slice(&[-1.0, 0.0, 0.0, 1.0]);
            }
            Geometry::Tet10 => {
                let l = [1.0 - r - s - t, r, s, t];
                // dl[k][a] = ∂L_a/∂ξ_k
                let dl = [
                    [-1.0, 1.0, 0.0, 0.0],
                    [-1.0, 0.0, 1.0, 0.0],
                    [-1.0, 0.0, 0.0, 1.0],
                ];
                for a in 0..4 {
                    n[a] = l[a] * (2.0 * l[a] - 1.0);
                    for k in 0..3 {
                        d[k][a] = (4.0 * l[a] - 1.0) * dl[k][a];
                    }
                }
                // Nastran CTETRA mid-side order: 1-2, 2-3, 3-1, 1-4, 2-4, 3-4
                const E: [(usize, usize); 6] = [(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3)];
                for (m, &(a, b)) in E.iter().enumerate() {
                    n[4 + m] = 4.0 * l[a] * l[b];
                    for k in 0..3 {
                        d[k][4 + m] = 4.0 * (dl[k][a] * l[b] + l[a] * dl[k][b]);
                    }
                }
            }
            Geometry::Wedge6 => {
                let tri = [1.0 - r - s, r, s];
                let dtri = [[-1.0, 1.0, 0.0], [-1.0, 0.0, 1.0]];
                for (h, zeta) in [(0usize, -1.0f64), (3, 1.0)] {
                    let f = 0.5 * (1.0 + zeta * t);
                    for a in 0..3 {
                        n[h + a] = tri[a] * f;
                        d[0][h + a] = dtri[0][a] * f;
                        d[1][h + a] = dtri[1][a] * f;
                        d[2][h + a] = tri[a] * 0.5 * zeta;
                    }
                }
            }
            Geometry::Hex8 => {
                const C: [(f64, f64, f64); 8] = [
                    (-1.0, -1.0, -1.0),
                    (1.0, -1.0, -1.0),
                    (1.0, 1.0, -1.0),
                    (-1.0, 1.0, -1.0),
                    (-1.0, -1.0, 1.0),
                    (1.0, -1.0, 1.0),
                    (1.0, 1.0, 1.0),
                    (-1.0, 1.0, 1.0),
                ];
                for (i, &(a, b, c)) in C.iter().enumerate() {
                    n[i] = 0.125 * (1.0 + a * r) * (1.0 + b * s) * (1.0 + c * t);
                    d[0][i] = 0.125 * a * (1.0 + b * s) * (1.0 + c * t);
                    d[1][i] = 0.125 * b * (1.0 + a * r) * (1.0 + c * t);
                    d[2][i] = 0.125 * c * (1.0 + a * r) * (1.0 + b * s);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: [Geometry; 8] = [
        Geometry::Tri3,
        Geometry::Tri6,
        Geometry::Quad4,
        Geometry::Quad8,
        Geometry::Tet4,
        Geometry::Tet10,
        Geometry::Wedge6,
        Geometry::Hex8,
    ];

    #[test]
    fn partition_of_unity_and_derivatives() {
        for g in ALL {
            for q in g.rule() {
                let mut n = [0.0; 10];
                let mut d = [[0.0; 10]; 3];
                g.eval(q.xi, &mut n, &mut d);
                let k = g.nodes();
                assert!((n[..k].iter().sum::<f64>() - 1.0).abs() < 1e-13, "{g:?}");
                for row in d.iter() {
                    assert!(row[..k].iter().sum::<f64>().abs() < 1e-13, "{g:?}");
                }
                // derivatives against central differences
                let h = 1e-6;
                for dir in 0..if g.is_surface() { 2 } else { 3 } {
                    let mut xp = q.xi;
                    let mut xm = q.xi;
                    xp[dir] += h;
                    xm[dir] -= h;
                    let (mut np, mut nm) = ([0.0; 10], [0.0; 10]);
                    let mut scratch = [[0.0; 10]; 3];
                    g.eval(xp, &mut np, &mut scratch);
                    g.eval(xm, &mut nm, &mut scratch);
                    for i in 0..k {
                        let fd = (np[i] - nm[i]) / (2.0 * h);
                        assert!(
                            (fd - d[dir][i]).abs() < 1e-7,
                            "{g:?} node {i} dir {dir}: {fd} vs {}",
                            d[dir][i]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn rule_weights_sum_to_reference_measure() {
        let measure = |g: Geometry| match g {
            Geometry::Tri3 | Geometry::Tri6 => 0.5,
            Geometry::Quad4 | Geometry::Quad8 => 4.0,
            Geometry::Tet4 | Geometry::Tet10 => 1.0 / 6.0,
            Geometry::Wedge6 => 1.0,
            Geometry::Hex8 => 8.0,
        };
        for g in ALL {
            let s: f64 = g.rule().iter().map(|q| q.w).sum();
            assert!((s - measure(g)).abs() < 1e-14, "{g:?}");
        }
    }
}
