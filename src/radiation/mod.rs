//! Radiation memory of Cummins' equation: retardation functions, their convolution with
//! the velocity history, and state-space models identified from frequency-domain data.
//!
//! - [`retardation`]: K(t) from B(ω) by Ogilvie's relation, with the high-frequency tail;
//!   A(ω) and B(ω) rebuilt from K(t) (Ogilvie 1964);
//! - [`convolution`]: `μ(t) = ∫₀ᵗ K(t − τ) ẋ(τ) dτ` on a fixed-step history, consistent at
//!   the RK4 stages;
//! - [`statespace`]: rational fits of `K(jω) = B(ω) − B(∞) + jω (A(ω) − A(∞))` by iterated
//!   weighted least squares with a nonlinear refinement (Perez and Fossen 2008, 2009), and
//!   Hankel-SVD realisation of sampled K(t) (Kung 1978).
//!
//! Units: for a coupling (i, j) K has the units of B_ij divided by seconds (N/m for
//! translation–translation); times in s, frequencies in rad/s.

pub mod convolution;
pub mod retardation;
pub mod statespace;

pub use convolution::{RadiationConvolution, Stage};
pub use retardation::{
    Retardation, Tail, added_mass_from_retardation, damping_from_retardation, matched_tail_exponent,
};

/// Errors of the radiation module, with the facts.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RadiationError {
    /// Input data are inconsistent.
    #[error("bad data: {what} (at index {index})")]
    BadData {
        /// What is wrong.
        what: &'static str,
        /// Where.
        index: usize,
    },
    /// A parameter is out of range.
    #[error("{what} out of range: {value}")]
    BadParameter {
        /// Which parameter (with its unit).
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// No model of order ≤ the maximum passed the fit criteria.
    #[error(
        "no model up to order {max_order} passed: best R² A {r2_a:.4}, B {r2_b:.4}, K(t) {r2_k:.4}"
    )]
    NoFit {
        /// Highest order tried.
        max_order: usize,
        /// R² of A of the best order.
        r2_a: f64,
        /// R² of B of the best order.
        r2_b: f64,
        /// R² of K(t) of the best order.
        r2_k: f64,
    },
}
