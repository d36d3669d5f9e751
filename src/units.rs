//! Deck unit systems and their conversion to SI.
//!
//! Every value inside the library is SI (m, kg, s, N, Pa, rad). A deck declares its
//! unit system (`--units`, default `m-kg-s`); values are converted when read and
//! converted back when written, nowhere else.
//!
//! Nastran's `PARAM,WTMASS` multiplies every mass input (densities, CONM2 masses and
//! inertias, non-structural mass) before use. It is applied on top of the unit system:
//! a deck in inches with masses in lbf·s²/in has `WTMASS = 1`, one with masses entered in
//! lbm has `WTMASS = 1/386.09`.

use std::fmt;
use std::str::FromStr;

/// A consistent unit system of a deck: the SI value of one deck unit of length, mass and time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitSystem {
    /// Name as given on the command line, e.g. `mm-t-s`.
    pub name: &'static str,
    /// Metres per deck length unit.
    pub length_m: f64,
    /// Kilograms per deck mass unit.
    pub mass_kg: f64,
    /// Seconds per deck time unit.
    pub time_s: f64,
}

/// Inch in metres (exact).
const INCH_M: f64 = 0.0254;
/// One knot in m/s (the international nautical mile, 1852 m, per hour; exact).
pub const KNOT_M_S: f64 = 1852.0 / 3600.0;
/// Pound-force in newtons (exact by definition of the pound and standard gravity).
const LBF_N: f64 = 4.448_221_615_260_5;

impl UnitSystem {
    /// SI: metre, kilogram, second (newton, pascal).
    pub const M_KG_S: UnitSystem = UnitSystem {
        name: "m-kg-s",
        length_m: 1.0,
        mass_kg: 1.0,
        time_s: 1.0,
    };
    /// Millimetre, tonne, second (newton, megapascal): the usual structural system.
    pub const MM_T_S: UnitSystem = UnitSystem {
        name: "mm-t-s",
        length_m: 1e-3,
        mass_kg: 1e3,
        time_s: 1.0,
    };
    /// Millimetre, kilogram, second (millinewton).
    pub const MM_KG_S: UnitSystem = UnitSystem {
        name: "mm-kg-s",
        length_m: 1e-3,
        mass_kg: 1.0,
        time_s: 1.0,
    };
    /// Metre, tonne, second (kilonewton).
    pub const M_T_S: UnitSystem = UnitSystem {
        name: "m-t-s",
        length_m: 1.0,
        mass_kg: 1e3,
        time_s: 1.0,
    };
    /// Inch, pound-force, second: the mass unit is lbf·s²/in (a "slinch"); decks that enter
    /// masses in lbm use `PARAM,WTMASS,0.00259`.
    pub const IN_LBF_S: UnitSystem = UnitSystem {
        name: "in-lbf-s",
        length_m: INCH_M,
        mass_kg: LBF_N / INCH_M,
        time_s: 1.0,
    };

    /// All named systems, for help texts and parsing.
    pub const ALL: [UnitSystem; 5] = [
        Self::M_KG_S,
        Self::MM_T_S,
        Self::MM_KG_S,
        Self::M_T_S,
        Self::IN_LBF_S,
    ];

    /// SI value of one deck unit of force (N).
    pub fn force_n(&self) -> f64 {
        self.mass_kg * self.length_m / (self.time_s * self.time_s)
    }

    /// SI value of one deck unit of mass density (kg/m³).
    pub fn density_kg_m3(&self) -> f64 {
        self.mass_kg / self.length_m.powi(3)
    }

    /// SI value of one deck unit of mass moment of inertia (kg·m²).
    pub fn inertia_kg_m2(&self) -> f64 {
        self.mass_kg * self.length_m * self.length_m
    }

    /// SI value of one deck unit of acceleration (m/s²).
    pub fn acceleration_m_s2(&self) -> f64 {
        self.length_m / (self.time_s * self.time_s)
    }
}

impl fmt::Display for UnitSystem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name)
    }
}

/// The SI value of one deck unit of each kind of quantity, with `PARAM,WTMASS` folded
/// into the mass units: what a reader multiplies by and a writer divides by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SiFactors {
    /// Length (m).
    pub length: f64,
    /// Mass input (kg), WTMASS included.
    pub mass: f64,
    /// Mass moment of inertia input (kg·m²), WTMASS included.
    pub inertia: f64,
    /// Mass density input (kg/m³), WTMASS included.
    pub density: f64,
    /// Force (N).
    pub force: f64,
    /// Acceleration (m/s²).
    pub acceleration: f64,
}

impl SiFactors {
    /// The factors of `units` with mass inputs scaled by `wtmass`.
    pub fn new(units: UnitSystem, wtmass: f64) -> SiFactors {
        SiFactors {
            length: units.length_m,
            mass: units.mass_kg * wtmass,
            inertia: units.inertia_kg_m2() * wtmass,
            density: units.density_kg_m3() * wtmass,
            force: units.force_n(),
            acceleration: units.acceleration_m_s2(),
        }
    }

    /// True when every factor is 1 (an SI deck without WTMASS).
    pub fn is_identity(&self) -> bool {
        [
            self.length,
            self.mass,
            self.inertia,
            self.density,
            self.force,
            self.acceleration,
        ]
        .iter()
        .all(|&f| f == 1.0)
    }

    /// Area (m²).
    pub fn area(&self) -> f64 {
        self.length * self.length
    }

    /// Mass per area (kg/m²).
    pub fn area_mass(&self) -> f64 {
        self.mass / self.area()
    }

    /// Mass per length (kg/m).
    pub fn line_mass(&self) -> f64 {
        self.mass / self.length
    }

    /// Moment (N·m).
    pub fn moment(&self) -> f64 {
        self.force * self.length
    }

    /// Stress or modulus (Pa).
    pub fn stress(&self) -> f64 {
        self.force / self.area()
    }

    /// Entry (r, c) of a 6×6 mass matrix, translations 0–2 then rotations 3–5: kg, kg·m
    /// or kg·m².
    pub fn mass_matrix(&self, r: usize, c: usize) -> f64 {
        match (r < 3, c < 3) {
            (true, true) => self.mass,
            (false, false) => self.inertia,
            _ => self.mass * self.length,
        }
    }
}

/// A unit-system name that is not one of [`UnitSystem::ALL`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown unit system {name:?}: expected one of m-kg-s, mm-t-s, mm-kg-s, m-t-s, in-lbf-s")]
pub struct UnknownUnits {
    /// What was given.
    pub name: String,
}

impl FromStr for UnitSystem {
    type Err = UnknownUnits;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let key = s.trim().to_ascii_lowercase();
        UnitSystem::ALL
            .into_iter()
            .find(|u| u.name == key)
            .ok_or(UnknownUnits {
                name: s.to_string(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_and_derived_units() {
        let u: UnitSystem = "MM-T-S".parse().unwrap();
        assert_eq!(u, UnitSystem::MM_T_S);
        // 1 t·mm/s² = 1 N, 1 t/mm³ = 1e12 kg/m³
        assert!((u.force_n() - 1.0).abs() < 1e-12);
        assert!((u.density_kg_m3() - 1e12).abs() < 1.0);
        let i: UnitSystem = "in-lbf-s".parse().unwrap();
        assert!((i.force_n() - LBF_N).abs() < 1e-12);
        assert!("furlong".parse::<UnitSystem>().is_err());
    }
}
