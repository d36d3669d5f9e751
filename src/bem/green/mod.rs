//! Green-function pieces for the source formulation: the Rankine integrals over flat
//! panels ([`rankine`]) and the deep-water wave term ([`wave_deep`]), with the special
//! functions they need ([`special`]).
//!
//! The deep-water Green function of seaload, for the time dependence `exp(−iωt)`:
//!
//! ```text
//! G(x, ξ) = −(1/4π) [ 1/r + 1/r₁ + G_w(R, Z) ],   r = |x − ξ|,  r₁ = |x − ξ'|,
//! ```
//!
//! `ξ'` the image of `ξ` about z = 0, `R = k·(horizontal distance)`, `Z = k(z + ζ) ≤ 0`,
//! `k = ω²/g`; `G_w` is documented in [`wave_deep`].

pub mod finite_depth;
pub mod finite_depth_limit;
pub mod rankine;
pub mod special;
pub mod wave_deep;
