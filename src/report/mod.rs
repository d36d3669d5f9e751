//! Files for people and other programs: VTK files for ParaView ([`vtu`]) and PNG line
//! plots ([`plot`]). Writers take a `Write` or return bytes, and never print.

#[cfg(feature = "plots")]
pub mod plot;
pub mod vtu;
