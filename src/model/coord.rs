//! Coordinate systems: rectangular, cylindrical and spherical, defined by three points
//! (CORD2R/C/S) or by three grids (CORD1R/C/S), resolved into the basic (model) frame.

use nalgebra::{Matrix3, Point3, Vector3};

use super::Id;
use crate::source::Span;

/// The kind of a coordinate system.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordKind {
    /// x, y, z.
    Rectangular,
    /// R, θ (degrees, from x towards y), z.
    Cylindrical,
    /// R, θ (degrees, from z), φ (degrees, from x towards y in the xy plane).
    Spherical,
}

impl CoordKind {
    /// The factor of coordinate `i` of a point in a system of this kind when lengths
    /// scale by `length`: lengths scale, angles (degrees) do not.
    pub fn coordinate_factor(self, i: usize, length: f64) -> f64 {
        let angle = match self {
            CoordKind::Rectangular => false,
            CoordKind::Cylindrical => i == 1,
            CoordKind::Spherical => i > 0,
        };
        if angle { 1.0 } else { length }
    }

    /// The letter of the Nastran card (`R`, `C`, `S`).
    pub fn letter(self) -> char {
        match self {
            CoordKind::Rectangular => 'R',
            CoordKind::Cylindrical => 'C',
            CoordKind::Spherical => 'S',
        }
    }
}

/// A rigid frame: origin and axes (columns of `axes`) in the basic frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Origin in the basic frame (m).
    pub origin_model: Point3<f64>,
    /// Unit axes e1, e2, e3 as columns, components in the basic frame.
    pub axes_model: Matrix3<f64>,
}

impl Frame {
    /// The basic frame itself.
    pub fn identity() -> Frame {
        Frame {
            origin_model: Point3::origin(),
            axes_model: Matrix3::identity(),
        }
    }

    /// Builds a frame from origin `a`, a point `b` on the local z axis and a point `c` in
    /// the local xz plane (all in the basic frame). `None` if the points are collinear.
    pub fn from_points(a: Point3<f64>, b: Point3<f64>, c: Point3<f64>) -> Option<Frame> {
        let ez = b - a;
        let nz = ez.norm();
        if nz == 0.0 || !nz.is_finite() {
            return None;
        }
        let ez = ez / nz;
        let ey = ez.cross(&(c - a));
        let ny = ey.norm();
        if ny <= 1e-12 * nz * (c - a).norm().max(f64::MIN_POSITIVE) || ny == 0.0 {
            return None;
        }
        let ey = ey / ny;
        let ex = ey.cross(&ez);
        Some(Frame {
            origin_model: a,
            axes_model: Matrix3::from_columns(&[ex, ey, ez]),
        })
    }

    /// A point given by local Cartesian coordinates, in the basic frame.
    pub fn to_model(&self, local: Vector3<f64>) -> Point3<f64> {
        self.origin_model + self.axes_model * local
    }

    /// Local Cartesian coordinates of a basic-frame point.
    pub fn to_local(&self, p_model: Point3<f64>) -> Vector3<f64> {
        self.axes_model.transpose() * (p_model - self.origin_model)
    }
}

/// How a coordinate system is defined on its card.
#[derive(Debug, Clone, PartialEq)]
pub enum CoordDef {
    /// CORD2x: reference system `rid` and three points A (origin), B (on z), C (in xz),
    /// each given in the coordinates of `rid` (deck lengths, degrees).
    Points {
        /// Reference system (0 = basic).
        rid: Id,
        /// Origin.
        a: [f64; 3],
        /// A point on the local z axis.
        b: [f64; 3],
        /// A point in the local xz plane.
        c: [f64; 3],
    },
    /// CORD1x: three grid points (origin, on z, in xz).
    Grids {
        /// Grid ids G1, G2, G3.
        g: [Id; 3],
    },
}

/// One coordinate system of the deck.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordSystem {
    /// CID.
    pub id: Id,
    /// Rectangular, cylindrical or spherical.
    pub kind: CoordKind,
    /// The definition as on the card.
    pub def: CoordDef,
    /// The resolved frame in the basic system (valid after the model is resolved).
    pub frame: Frame,
    /// Where the card is.
    pub span: Span,
}

impl CoordSystem {
    /// Local Cartesian coordinates of a point given in this system's own coordinates
    /// (R, θ, z for cylindrical; R, θ, φ for spherical; angles in degrees).
    pub fn cartesian_local(kind: CoordKind, x: [f64; 3]) -> Vector3<f64> {
        match kind {
            CoordKind::Rectangular => Vector3::new(x[0], x[1], x[2]),
            CoordKind::Cylindrical => {
                let t = x[1].to_radians();
                Vector3::new(x[0] * t.cos(), x[0] * t.sin(), x[2])
            }
            CoordKind::Spherical => {
                let t = x[1].to_radians();
                let p = x[2].to_radians();
                Vector3::new(
                    x[0] * t.sin() * p.cos(),
                    x[0] * t.sin() * p.sin(),
                    x[0] * t.cos(),
                )
            }
        }
    }

    /// This system's own coordinates of a local Cartesian point (inverse of
    /// [`CoordSystem::cartesian_local`]; angles in degrees).
    pub fn from_cartesian_local(kind: CoordKind, v: Vector3<f64>) -> [f64; 3] {
        match kind {
            CoordKind::Rectangular => [v.x, v.y, v.z],
            CoordKind::Cylindrical => [v.x.hypot(v.y), v.y.atan2(v.x).to_degrees(), v.z],
            CoordKind::Spherical => {
                let r = v.norm();
                let t = if r == 0.0 {
                    0.0
                } else {
                    (v.z / r).clamp(-1.0, 1.0).acos().to_degrees()
                };
                [r, t, v.y.atan2(v.x).to_degrees()]
            }
        }
    }

    /// A point given in this system's coordinates, in the basic frame.
    pub fn point_to_model(&self, x: [f64; 3]) -> Point3<f64> {
        self.frame.to_model(Self::cartesian_local(self.kind, x))
    }

    /// This system's coordinates of a basic-frame point.
    pub fn point_from_model(&self, p_model: Point3<f64>) -> [f64; 3] {
        Self::from_cartesian_local(self.kind, self.frame.to_local(p_model))
    }

    /// The local axes at a basic-frame point (columns: e_r, e_θ, e_z for cylindrical;
    /// e_r, e_θ, e_φ for spherical), components in the basic frame. Vectors given in this
    /// system at that point (displacements, forces, offsets) are `axes * v`.
    pub fn axes_at(&self, p_model: Point3<f64>) -> Matrix3<f64> {
        let local = match self.kind {
            CoordKind::Rectangular => Matrix3::identity(),
            CoordKind::Cylindrical => {
                let v = self.frame.to_local(p_model);
                let t = v.y.atan2(v.x);
                let (s, c) = t.sin_cos();
                Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
            }
            CoordKind::Spherical => {
                let v = self.frame.to_local(p_model);
                let r = v.norm();
                let t = if r == 0.0 {
                    0.0
                } else {
                    (v.z / r).clamp(-1.0, 1.0).acos()
                };
                let p = v.y.atan2(v.x);
                let (st, ct) = t.sin_cos();
                let (sp, cp) = p.sin_cos();
                let er = Vector3::new(st * cp, st * sp, ct);
                let et = Vector3::new(ct * cp, ct * sp, -st);
                let ep = Vector3::new(-sp, cp, 0.0);
                Matrix3::from_columns(&[er, et, ep])
            }
        };
        self.frame.axes_model * local
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn system(kind: CoordKind) -> CoordSystem {
        let frame = Frame::from_points(
            Point3::new(1.0, 2.0, 3.0),
            Point3::new(1.5, 2.5, 4.0),
            Point3::new(3.0, 1.0, 3.0),
        )
        .unwrap();
        CoordSystem {
            id: 5,
            kind,
            def: CoordDef::Grids { g: [1, 2, 3] },
            frame,
            span: Span::default(),
        }
    }

    #[test]
    fn collinear_points_are_rejected() {
        let p = Point3::new(0.0, 0.0, 0.0);
        assert!(
            Frame::from_points(p, Point3::new(0.0, 0.0, 1.0), Point3::new(0.0, 0.0, 2.0)).is_none()
        );
    }

    #[test]
    fn cylindrical_axes_are_orthonormal_and_radial() {
        let s = system(CoordKind::Cylindrical);
        let p = s.point_to_model([2.0, 30.0, 1.0]);
        let ax = s.axes_at(p);
        assert!((ax.transpose() * ax - Matrix3::identity()).norm() < 1e-12);
        // e_r points from the axis to the point
        let radial = s.frame.axes_model
            * Vector3::new(30f64.to_radians().cos(), 30f64.to_radians().sin(), 0.0);
        assert!((ax.column(0) - radial).norm() < 1e-12);
    }

    proptest! {
        #[test]
        fn coordinates_invert(r in 0.1f64..100.0, a in -179.0f64..179.0, b in 1.0f64..179.0, z in -50.0f64..50.0) {
            let rect = system(CoordKind::Rectangular);
            let x = [r, a, z];
            let back = rect.point_from_model(rect.point_to_model(x));
            for i in 0..3 { prop_assert!((back[i] - x[i]).abs() < 1e-9); }

            let cyl = system(CoordKind::Cylindrical);
            let back = cyl.point_from_model(cyl.point_to_model(x));
            for i in 0..3 { prop_assert!((back[i] - x[i]).abs() < 1e-9, "{:?} {:?}", back, x); }

            let sph = system(CoordKind::Spherical);
            let x = [r, b, a];
            let back = sph.point_from_model(sph.point_to_model(x));
            for i in 0..3 { prop_assert!((back[i] - x[i]).abs() < 1e-8, "{:?} {:?}", back, x); }
        }
    }
}
