//! Convolution of the retardation functions with the velocity history:
//! `μ_i(t) = Σ_j ∫_{max(0, t−T_K)}^t K_ij(t − τ) ẋ_j(τ) dτ`.
//!
//! ## Steps and RK4 stages
//!
//! The history holds the velocities at the accepted steps `t_m = m Δt`. A fixed-step RK4
//! step from `t_n` evaluates the right-hand side at `t_n` ([`Stage::Start`]), twice at
//! `t_n + Δt/2` ([`Stage::Half`]) and at `t_n + Δt` ([`Stage::End`]), each with its own
//! stage velocity. At the evaluation time `t_e = t_n + cΔt` the integral is the trapezoid
//! rule on the nodes `t_e` (the stage velocity, weight on `K(0)`), `t_n, t_{n−1}, …` (the
//! stored velocities), so the stage velocity enters exactly as the state the integrator
//! is trying, and no velocity is extrapolated. For c = ½ the kernel is needed at
//! `(m + ½)Δt`: K is therefore tabulated at every half step `qΔt/2`. The rule is second
//! order in Δt (relative error ≈ (ωΔt)²/12 for a harmonic motion of frequency ω).
//!
//! ## Memory length
//!
//! Only the last `T_K` seconds of history are kept (`⌈T_K/Δt⌉` steps): the error of the
//! cut is at most `∫_{T_K}^∞ |K| dt · max |ẋ|`, so T_K should be where K(t) has decayed
//! (typically 20–60 s for a ship). The cost per evaluation is `n_dof² · T_K/Δt`
//! multiply-adds.

use std::collections::VecDeque;

use super::RadiationError;

/// Where in the RK4 step a memory force is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// At `t_n` (the stage velocity equals the stored `ẋ(t_n)`).
    Start,
    /// At `t_n + Δt/2`.
    Half,
    /// At `t_n + Δt`.
    End,
}

/// The radiation-memory convolution of `n_dof` coupled modes with a fixed step.
#[derive(Debug, Clone)]
pub struct RadiationConvolution {
    n: usize,
    dt: f64,
    steps_kept: usize,
    /// K at q Δt/2, q = 0 ..= 2 steps_kept + 2: [q * n * n + i * n + j]
    kernel: Vec<f64>,
    /// velocities at t_n (front), t_{n−1}, …
    history: VecDeque<Vec<f64>>,
}

/// Largest T_K/Δt a convolution keeps (its kernel holds about twice as many n×n blocks).
const MAX_STEPS_KEPT: f64 = 1e7;

impl RadiationConvolution {
    /// A convolution with step `dt_s` (s) and memory `memory_s` = T_K (s) for `n_dof`
    /// modes, with the kernel `k(i, j, t)` = K_ij(t) (t in s), starting at rest at t = 0
    /// with velocity `v0` (m/s or rad/s per mode).
    pub fn new(
        n_dof: usize,
        dt_s: f64,
        memory_s: f64,
        v0: &[f64],
        k: impl Fn(usize, usize, f64) -> f64,
    ) -> Result<Self, RadiationError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(RadiationError::BadParameter {
                what: "time step (s)",
                value: dt_s,
            });
        }
        if !(memory_s.is_finite() && memory_s >= dt_s) {
            return Err(RadiationError::BadParameter {
                what: "memory length T_K (s, ≥ Δt)",
                value: memory_s,
            });
        }
        if v0.len() != n_dof {
            return Err(RadiationError::BadData {
                what: "initial velocity length (one per mode)",
                index: v0.len(),
            });
        }
        // the kernel holds (2 T_K/Δt + 3) n² values: a Δt of 1e-300 would wrap the count
        if memory_s / dt_s > MAX_STEPS_KEPT {
            return Err(RadiationError::BadParameter {
                what: "memory length over time step (at most 1e7 steps of history)",
                value: memory_s / dt_s,
            });
        }
        let steps_kept = (memory_s / dt_s).ceil() as usize;
        let nq = 2 * steps_kept + 3;
        let mut kernel = vec![0.0; nq * n_dof * n_dof];
        for q in 0..nq {
            let t = q as f64 * 0.5 * dt_s;
            for i in 0..n_dof {
                for j in 0..n_dof {
                    kernel[(q * n_dof + i) * n_dof + j] = k(i, j, t);
                }
            }
        }
        let mut history = VecDeque::with_capacity(steps_kept + 2);
        history.push_front(v0.to_vec());
        Ok(Self {
            n: n_dof,
            dt: dt_s,
            steps_kept,
            kernel,
            history,
        })
    }

    /// Number of history steps kept, ⌈T_K/Δt⌉.
    pub fn steps_kept(&self) -> usize {
        self.steps_kept
    }

    /// Adds `w · K(q Δt/2) · v` to `out`.
    #[inline]
    fn add(&self, q: usize, w: f64, v: &[f64], out: &mut [f64]) {
        let n = self.n;
        let kq = &self.kernel[q * n * n..(q + 1) * n * n];
        for i in 0..n {
            let row = &kq[i * n..(i + 1) * n];
            let mut s = 0.0;
            for j in 0..n {
                s += row[j] * v[j];
            }
            out[i] += w * s;
        }
    }

    /// The memory force μ (units of K × velocity × s, e.g. N) at `stage` of the current
    /// step, with the stage velocity `v_stage`, into `out` (one per mode).
    pub fn force(&self, stage: Stage, v_stage: &[f64], out: &mut [f64]) {
        assert_eq!(v_stage.len(), self.n, "one stage velocity per mode");
        assert_eq!(out.len(), self.n, "one output per mode");
        out.iter_mut().for_each(|o| *o = 0.0);
        // q offset of the evaluation time from t_n, in half steps
        let c2 = match stage {
            Stage::Start => 0,
            Stage::Half => 1,
            Stage::End => 2,
        };
        let h = self.dt;
        if c2 > 0 {
            let w = 0.25 * c2 as f64 * h; // (cΔt)/2
            self.add(0, w, v_stage, out);
            self.add(c2, w, &self.history[0], out);
        }
        let segs = (self.history.len() - 1).min(self.steps_kept);
        for m in 0..segs {
            self.add(c2 + 2 * m, 0.5 * h, &self.history[m], out);
            self.add(c2 + 2 * (m + 1), 0.5 * h, &self.history[m + 1], out);
        }
    }

    /// Accepts the step: `v_new` is the velocity at `t_{n+1}`.
    pub fn push(&mut self, v_new: &[f64]) {
        assert_eq!(v_new.len(), self.n, "one velocity per mode");
        let buf = if self.history.len() > self.steps_kept + 1 {
            let mut b = self.history.pop_back().unwrap();
            b.copy_from_slice(v_new);
            b
        } else {
            v_new.to_vec()
        };
        self.history.push_front(buf);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::radiation::retardation::tests::Modes;

    #[test]
    fn harmonic_velocity_reaches_the_frequency_domain_force() {
        // one mode, K(s) = r s/(s² + 2ζωn s + ωn²); ẋ = cos ωt;
        // steady state μ = B ẋ + (A − A∞) ẍ with B + jω(A − A∞) = K(jω).
        let m = Modes(vec![(2.0, 1.1, 0.25)]);
        let dt = 0.05;
        for &w in &[0.5, 1.1, 2.0] {
            let kf = m.freq(w);
            let (b, da) = (kf.re, kf.im / w);
            let mut c =
                RadiationConvolution::new(1, dt, 40.0, &[1.0], |_, _, t| m.impulse(t)).unwrap();
            let mut out = [0.0];
            let mut worst = 0.0f64;
            for n in 0..1600 {
                let tn = n as f64 * dt;
                for (stage, cfrac) in [(Stage::Start, 0.0), (Stage::Half, 0.5), (Stage::End, 1.0)] {
                    let t = tn + cfrac * dt;
                    c.force(stage, &[(w * t).cos()], &mut out);
                    if t > 60.0 {
                        let exact = b * (w * t).cos() - da * w * (w * t).sin();
                        worst = worst.max((out[0] - exact).abs());
                    }
                }
                c.push(&[(w * (tn + dt)).cos()]);
            }
            assert!(
                worst < 0.01 * kf.norm(),
                "ω {w}: error {worst} vs |K| {}",
                kf.norm()
            );
        }
    }

    #[test]
    fn coupled_modes_use_the_right_kernel_entries() {
        // K = [[k, 2k], [0, 0]] with a decaying k: constant velocity v = (1, 0) gives
        // μ0 = ∫₀ᵗ k, μ1 = 0; v = (0, 1) gives μ0 = 2∫₀ᵗ k. k = e^{−t}: ∫₀ᵗ = 1 − e^{−t}.
        let k = |i: usize, j: usize, t: f64| {
            let base = (-t).exp();
            match (i, j) {
                (0, 0) => base,
                (0, 1) => 2.0 * base,
                _ => 0.0,
            }
        };
        let dt = 0.01;
        for (v, f) in [([1.0, 0.0], 1.0), ([0.0, 1.0], 2.0)] {
            let mut c = RadiationConvolution::new(2, dt, 30.0, &v, k).unwrap();
            let mut out = [0.0; 2];
            for _ in 0..300 {
                c.push(&v);
            }
            c.force(Stage::Half, &v, &mut out);
            let t = 300.5 * dt;
            assert!((out[0] - f * (1.0 - (-t).exp())).abs() < 1e-4);
            assert_eq!(out[1], 0.0);
        }
    }

    #[test]
    fn bad_parameters_are_refused() {
        assert!(RadiationConvolution::new(1, 0.0, 1.0, &[0.0], |_, _, _| 0.0).is_err());
        assert!(RadiationConvolution::new(1, 0.1, 0.01, &[0.0], |_, _, _| 0.0).is_err());
        assert!(RadiationConvolution::new(2, 0.1, 1.0, &[0.0], |_, _, _| 0.0).is_err());
    }
}
