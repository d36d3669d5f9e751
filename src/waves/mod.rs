//! Incident waves: spectra, wave trains, elevation, pressure and Airy kinematics.
//!
//! - [`spectrum`]: JONSWAP, Pierson–Moskowitz and ITTC spectra, moments and periods
//!   (DNV-RP-C205 §3.5.5);
//! - [`train`]: regular waves and irregular seas discretised from a spectrum with seeded
//!   phases ([`rng::SplitMix64`]), and the start-up [`Ramp`];
//! - [`excitation`]: excitation tables interpolated between their frequencies and
//!   headings with the phase referred to the body;
//! - [`field`]: direct evaluation ([`WaveField`]) and the phase-recurrence evaluator at
//!   fixed points ([`WaveStepper`]).
//!
//! Conventions (crate docs): earth frame z up, z = 0 calm water, heading β = direction of
//! propagation from +x towards +y, `η = Re(a e^{i(k(x cos β + y sin β) − ωt)})`, deep water
//! `k = ω²/g`, SI units.

pub mod excitation;
pub mod field;
pub mod heading;
pub mod rng;
pub mod spectrum;
pub mod train;

pub use field::{Kinematics, StepperParams, Water, WaveField, WaveStepper, wavelength_m};
pub use spectrum::{Spectrum, SpectrumKind};
pub use train::{
    DiscretisationParams, Ramp, Spacing, WaveComponent, WaveTrain, irregular, regular,
};

/// Errors of the wave module, with the offending value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WaveError {
    /// A parameter is out of its range.
    #[error("{what} out of range: {value}")]
    BadParameter {
        /// Which parameter (with its unit).
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The frequency band is empty or invalid.
    #[error("empty frequency band {omega_min} … {omega_max} rad/s")]
    EmptyBand {
        /// Lower limit (rad/s).
        omega_min: f64,
        /// Upper limit (rad/s).
        omega_max: f64,
    },
}
