//! Interpolation of excitation tables (forces per unit wave amplitude, tabulated over
//! frequency and heading) at a wave between the table's frequencies and headings.
//!
//! A table's phase is referred to the origin of the earth frame (DESIGN §3), so an
//! entry carries the factor `e^{i k (x_r cos β + y_r sin β)}` of the incident wave at
//! the body, `(x_r, y_r)` the body's position: for a ship whose CG is 50 m from the
//! origin the phase turns by about `2ωx_r/g Δω` ≈ 1 rad between two frequencies 0.1 rad/s
//! apart at 1 rad/s, and interpolating the real and imaginary parts of such a rotating
//! phasor loses amplitude (cos 0.5 ≈ 0.88 halfway). So every entry is first referred to
//! the reference point, `X̃ = X e^{−i k_w (x_r cos β_b + y_r sin β_b)}` with the table's
//! own wavenumber `k_w` and heading `β_b`, the slowly varying `X̃` is interpolated
//! (cubic in ω through the four nearest frequencies, linear in β), and the result is
//! referred back to the origin with the wave's own `k` and `β`. The weights are linear in the table, so the interpolated nodal forces
//! of a FEM mesh still sum to the interpolated rigid-body force when both use the same
//! reference point (`crate::transfer::reconstruct`).

use nalgebra::Complex;

use super::heading::wrap_heading;

/// The grid of an excitation table.
#[derive(Debug, Clone, Copy)]
pub struct ExcitationGrid<'a> {
    /// Frequencies ω (rad/s), increasing.
    pub omega_rad_s: &'a [f64],
    /// The table's wavenumber k (rad/m) at each frequency, the one its phases were made
    /// with. Empty: the entries are interpolated as they are (no phase reference).
    pub wavenumber_rad_m: &'a [f64],
    /// Headings β (rad), increasing.
    pub heading_rad: &'a [f64],
    /// The point (m, earth frame, horizontal) the phases are referred to while
    /// interpolating: the body's centre (its CG).
    pub reference_earth_m: [f64; 2],
}

/// One table entry and its complex weight: `(frequency index, heading index in the
/// grid's increasing order, weight)`.
pub type Corner = (usize, usize, Complex<f64>);

impl ExcitationGrid<'_> {
    /// The table entries around the wave `(omega, wavenumber, heading)` (rad/s, rad/m,
    /// rad) and their weights: the interpolated entry is `Σ weight · table[w][b]`.
    /// In ω, the cubic through the four frequencies around `omega` (fewer on a grid of
    /// fewer points; the window shifted inwards at the ends), in β linear between the two
    /// headings around it. Clamped at the ends of the frequencies (the edge entry, phase
    /// referred as above); the heading is taken modulo 360° into the headings' range
    /// ([`wrap_heading`]), outside which the nearer end is used: callers refuse a wave
    /// outside the headings first ([`super::heading::heading_covered`]). Entries of
    /// weight zero may be skipped.
    pub fn corners(&self, omega: f64, wavenumber: f64, heading: f64) -> [Corner; 8] {
        let nb = self.heading_rad.len();
        let (ib, fb) = bracket(self.heading_rad, wrap_heading(heading, self.heading_rad));
        let b1 = (ib + 1).min(nb.saturating_sub(1));
        let [xr, yr] = self.reference_earth_m;
        let referred = !self.wavenumber_rad_m.is_empty();
        // e^{i k (x_r cos β + y_r sin β)} of the wave itself
        let back = if referred {
            wavenumber * (xr * heading.cos() + yr * heading.sin())
        } else {
            0.0
        };
        let weight = |w: usize, b: usize, linear: f64| -> Complex<f64> {
            if linear == 0.0 {
                return Complex::new(0.0, 0.0);
            }
            let phase = if referred {
                let beta = self.heading_rad[b];
                back - self.wavenumber_rad_m[w] * (xr * beta.cos() + yr * beta.sin())
            } else {
                0.0
            };
            Complex::from_polar(linear, phase)
        };
        let (first, lagrange) = cubic_weights(self.omega_rad_s, omega);
        let mut out = [(0, 0, Complex::new(0.0, 0.0)); 8];
        let last = self.omega_rad_s.len().saturating_sub(1);
        for (k, &lw) in lagrange.iter().enumerate() {
            // an unused weight (zero) keeps an index inside the table
            let w = (first + k).min(last);
            out[2 * k] = (w, ib, weight(w, ib, lw * (1.0 - fb)));
            out[2 * k + 1] = (w, b1, weight(w, b1, lw * fb));
        }
        out
    }
}

/// The first index and the weights of the (up to) four grid values whose Lagrange
/// polynomial interpolates at `x`: the cubic through the two points on each side of
/// `x`, the window shifted inwards at the ends of the grid (a quadratic or a line on a
/// grid of three or two points); outside the grid the end value (weight 1 on it).
/// Unused weights are zero (their indices may lie past the grid's end).
pub fn cubic_weights(grid: &[f64], x: f64) -> (usize, [f64; 4]) {
    let n = grid.len();
    let mut weights = [0.0; 4];
    if n <= 1 || x <= grid[0] {
        weights[0] = 1.0;
        return (0, weights);
    }
    if x >= grid[n - 1] {
        weights[0] = 1.0;
        return (n - 1, weights);
    }
    let i = grid.partition_point(|&g| g <= x) - 1;
    let m = n.min(4);
    let first = i.saturating_sub(1).min(n - m);
    let nodes = &grid[first..first + m];
    for (k, weight) in weights.iter_mut().enumerate().take(m) {
        let mut l = 1.0;
        for (j, &xj) in nodes.iter().enumerate() {
            if j != k {
                l *= (x - xj) / (nodes[k] - xj);
            }
        }
        *weight = l;
    }
    (first, weights)
}

/// Index and fraction of `x` in the increasing `grid`, clamped at both ends (index 0,
/// fraction 0 for an empty or one-point grid).
pub fn bracket(grid: &[f64], x: f64) -> (usize, f64) {
    let n = grid.len();
    if n <= 1 || x <= grid[0] {
        return (0, 0.0);
    }
    if x >= grid[n - 1] {
        return (n - 1, 0.0);
    }
    let i = grid.partition_point(|&g| g <= x) - 1;
    (i, (x - grid[i]) / (grid[i + 1] - grid[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plane-wave phase factor at a point 50 m from the origin: with the phase
    /// reference there, interpolation between two frequencies is exact; without it,
    /// the amplitude halfway drops as cos(Δφ/2).
    #[test]
    fn phase_reference_makes_a_translated_phasor_exact() {
        let g = 9.81;
        let omega = [0.9, 1.0];
        let k: Vec<f64> = omega.iter().map(|w| w * w / g).collect();
        let heading = [std::f64::consts::PI];
        let x = 50.0;
        let table: Vec<Complex<f64>> = k
            .iter()
            .map(|k| Complex::from_polar(2.0, k * x * heading[0].cos()))
            .collect();
        let wm = 0.95;
        let km = wm * wm / g;
        let exact = Complex::from_polar(2.0, km * x * heading[0].cos());
        let at = |grid: &ExcitationGrid| -> Complex<f64> {
            grid.corners(wm, km, heading[0])
                .iter()
                .map(|&(w, _, c)| c * table[w])
                .sum()
        };
        let referred = ExcitationGrid {
            omega_rad_s: &omega,
            wavenumber_rad_m: &k,
            heading_rad: &heading,
            reference_earth_m: [x, 0.0],
        };
        assert!((at(&referred) - exact).norm() < 1e-12);
        let plain = ExcitationGrid {
            wavenumber_rad_m: &[],
            ..referred
        };
        let dphi = (k[1] - k[0]) * x;
        let got = at(&plain).norm();
        assert!((got - 2.0 * (dphi / 2.0).cos()).abs() < 1e-12, "{got}");
    }

    /// The cubic weights reproduce cubics exactly on an uneven grid, inside and next
    /// to the ends, and sum to one.
    #[test]
    fn cubic_weights_are_exact_for_cubics() {
        let grid = [0.2, 0.35, 0.4, 0.7, 0.75, 1.1];
        let f = |x: f64| 2.0 - x + 3.0 * x * x - 0.7 * x * x * x;
        for x in [0.21, 0.3, 0.38, 0.5, 0.74, 0.9, 1.09] {
            let (first, w) = cubic_weights(&grid, x);
            let got: f64 = (0..4)
                .filter(|k| first + k < grid.len())
                .map(|k| w[k] * f(grid[first + k]))
                .sum();
            assert!((got - f(x)).abs() < 1e-12, "x {x}: {got} against {}", f(x));
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
        // two and three points: the line and the parabola
        let (first, w) = cubic_weights(&[1.0, 2.0], 1.25);
        assert_eq!((first, w), (0, [0.75, 0.25, 0.0, 0.0]));
        let (_, w) = cubic_weights(&[0.0, 1.0, 3.0], 2.0);
        let got = w[0] * 1.0 + w[1] * 2.0 + w[2] * 10.0; // 1 + x²
        assert!((got - 5.0).abs() < 1e-12);
        assert_eq!(cubic_weights(&grid, 5.0), (5, [1.0, 0.0, 0.0, 0.0]));
    }

    #[test]
    fn weights_at_a_grid_point_are_the_entry() {
        let omega = [0.5, 1.0, 1.5];
        let k = [0.1, 0.2, 0.3];
        let heading = [0.0, 1.0];
        let grid = ExcitationGrid {
            omega_rad_s: &omega,
            wavenumber_rad_m: &k,
            heading_rad: &heading,
            reference_earth_m: [30.0, -4.0],
        };
        let c = grid.corners(1.0, 0.2, 1.0);
        let total: f64 = c.iter().map(|x| x.2.norm()).sum();
        assert!((total - 1.0).abs() < 1e-14, "{total}");
        let one = c.iter().find(|x| x.2.norm() > 0.5).unwrap();
        assert_eq!((one.0, one.1), (1, 1));
        assert!((one.2 - Complex::new(1.0, 0.0)).norm() < 1e-14);
    }
}
