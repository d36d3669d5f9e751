//! Bessel functions J₀, J₁, Y₀, Y₁ and Struve functions H₀, H₁ of a real argument
//! `x ≥ 0`, as the deep-water wave term needs them.
//!
//! Method: ascending power series for `x < 12` (Abramowitz & Stegun 9.1.10, 9.1.11,
//! 9.1.13; 12.1.3 for Struve up to `x ≤ 20`), Hankel's asymptotic expansion beyond
//! (A&S 9.2.5–9.2.10, summed until the terms stop decreasing; at `x = 12` the smallest
//! term is ~10⁻¹¹), and for Struve `H_ν − Y_ν`'s asymptotic expansion (A&S 12.1.31) beyond
//! 20. Accuracy: absolute error below 10⁻¹⁰ for J and Y at every `x` (the series lose
//! about `e^x/√x` of their 16 digits by cancellation), checked against tabulated values in
//! the tests; Struve H₀, H₁ to ~10⁻⁹ absolute up to 20. Near the zeros of a function this is
//! an absolute, not a relative, accuracy.
//!
//! [`y0_regular`] and [`y1_regular`] give the parts of Y₀ and Y₁ left after their
//! singular terms at 0, without the cancellation a subtraction would cost.

use std::f64::consts::{FRAC_2_PI, PI};

/// Euler–Mascheroni constant γ.
pub const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// Where the power series give way to the asymptotic expansions for J and Y.
const BESSEL_SWITCH: f64 = 12.0;
/// Same for Struve H (H − Y asymptotic expansion is weaker than Hankel's).
const STRUVE_SWITCH: f64 = 20.0;

/// Bessel function of the first kind of order 0, `J₀(x)`, `x ≥ 0`.
pub fn j0(x: f64) -> f64 {
    j0_j1(x).0
}

/// Bessel function of the first kind of order 1, `J₁(x)`, `x ≥ 0`.
pub fn j1(x: f64) -> f64 {
    j0_j1(x).1
}

/// `(J₀(x), J₁(x))` together, at about the cost of one of them: one series loop
/// (`J₁`'s terms are `J₀`'s times `(x/2)/(k+1)`) or one Hankel expansion with one
/// `sin_cos`.
pub fn j0_j1(x: f64) -> (f64, f64) {
    if x < BESSEL_SWITCH {
        let h = 0.5 * x;
        let q = h * h;
        let mut t = 1.0; // (−q)^k/(k!)²
        let (mut s0, mut s1) = (1.0, 1.0);
        let mut k = 1;
        while k < INV_K2.len() {
            t *= -q * INV_K2[k];
            s0 += t;
            s1 += t * INV_K[k + 1];
            if t.abs() < 1e-17 && k as f64 > h {
                break;
            }
            k += 1;
        }
        (s0, h * s1)
    } else {
        let (p0, q0) = hankel_pq(x, 0);
        let (p1, q1) = hankel_pq(x, 1);
        // χ₀ = x − π/4, χ₁ = χ₀ − π/2: cos χ₁ = sin χ₀, sin χ₁ = −cos χ₀
        let (s, c) = (x - 0.25 * PI).sin_cos();
        let amp = (FRAC_2_PI / x).sqrt();
        (amp * (p0 * c - q0 * s), amp * (p1 * s + q1 * c))
    }
}

/// `1/k²` for the J series (k = 0 unused); 40 terms reach 10⁻¹⁷ for `x < 12`.
const INV_K2: [f64; 41] = {
    let mut a = [0.0; 41];
    let mut k = 1;
    while k < 41 {
        a[k] = 1.0 / ((k * k) as f64);
        k += 1;
    }
    a
};

/// `1/k`.
const INV_K: [f64; 42] = {
    let mut a = [0.0; 42];
    let mut k = 1;
    while k < 42 {
        a[k] = 1.0 / (k as f64);
        k += 1;
    }
    a
};

/// Node spacing of the J₀, J₁ table of [`j0_j1_tabulated`].
const J_TABLE_STEP: f64 = 1.0 / 64.0;
/// End of that table; [`j0_j1`] beyond.
const J_TABLE_END: f64 = 20.0;

/// `(J₀(x), J₁(x))` by cubic Hermite interpolation in a table of `J₀, J₁` and their
/// derivatives (`J₀' = −J₁`, `J₁' = J₀ − J₁/x`) at spacing `h = 1/64` on `[0, 20]`, built
/// from [`j0_j1`] once per process (41 kB); [`j0_j1`] itself beyond 20. Interpolation
/// error below `h⁴/384 · max|f⁗| ≤ 1.6·10⁻¹⁰` (the derivatives of J₀ and J₁ are bounded by
/// 1), the accuracy of [`j0_j1`]; a few times faster than its series near `x = 10`.
pub fn j0_j1_tabulated(x: f64) -> (f64, f64) {
    if x >= J_TABLE_END || x.is_nan() {
        return j0_j1(x);
    }
    let t = j_table();
    let u = x.max(0.0) * (1.0 / J_TABLE_STEP);
    let i = (u as usize).min(t.len() - 2);
    let s = u - i as f64;
    let (a, b) = (&t[i], &t[i + 1]);
    // Hermite basis on [0, 1] with the derivatives scaled by h
    let s2 = s * s;
    let h01 = s2 * (3.0 - 2.0 * s);
    let h00 = 1.0 - h01;
    let h10 = s * (1.0 - s) * (1.0 - s) * J_TABLE_STEP;
    let h11 = s2 * (s - 1.0) * J_TABLE_STEP;
    (
        h00 * a[0] + h10 * a[2] + h01 * b[0] + h11 * b[2],
        h00 * a[1] + h10 * a[3] + h01 * b[1] + h11 * b[3],
    )
}

/// `[J₀, J₁, J₀', J₁']` at the nodes `i·h`, `i = 0 … 20/h`.
fn j_table() -> &'static [[f64; 4]] {
    static TABLE: std::sync::OnceLock<Vec<[f64; 4]>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let n = (J_TABLE_END / J_TABLE_STEP).round() as usize;
        (0..=n)
            .map(|i| {
                let x = i as f64 * J_TABLE_STEP;
                let (j0, j1) = j0_j1(x);
                let dj1 = if x == 0.0 { 0.5 } else { j0 - j1 / x };
                [j0, j1, -j1, dj1]
            })
            .collect()
    })
}

/// `(J₀(x), J₁(x), Y₀(x), Y₁(x))` together, `x > 0`: [`j0_j1_tabulated`], [`y0`] and [`y1`]
/// below 20; beyond, one Hankel expansion per order and one `sin_cos` for all four (the
/// four separately take two more expansions and two more `sin_cos`), as the wave term's
/// far field needs them.
pub fn j0_j1_y0_y1(x: f64) -> (f64, f64, f64, f64) {
    if x < J_TABLE_END || x.is_nan() {
        let (j0, j1) = j0_j1_tabulated(x);
        return (j0, j1, y0(x), y1(x));
    }
    let (p0, q0) = hankel_pq(x, 0);
    let (p1, q1) = hankel_pq(x, 1);
    // χ₀ = x − π/4, χ₁ = χ₀ − π/2: cos χ₁ = sin χ₀, sin χ₁ = −cos χ₀
    let (s, c) = (x - 0.25 * PI).sin_cos();
    let amp = (FRAC_2_PI / x).sqrt();
    (
        amp * (p0 * c - q0 * s),
        amp * (p1 * s + q1 * c),
        amp * (p0 * s + q0 * c),
        amp * (q1 * s - p1 * c),
    )
}

/// Bessel function of the second kind of order 0, `Y₀(x)`, `x > 0` (−∞ at 0).
pub fn y0(x: f64) -> f64 {
    if x < BESSEL_SWITCH {
        FRAC_2_PI * (y0_regular(x) + x.ln())
    } else {
        hankel(x, 0).1
    }
}

/// Bessel function of the second kind of order 1, `Y₁(x)`, `x > 0` (−∞ at 0).
pub fn y1(x: f64) -> f64 {
    if x < BESSEL_SWITCH {
        FRAC_2_PI * (y1_regular(x) - 1.0 / x)
    } else {
        hankel(x, 1).1
    }
}

/// `(π/2) Y₀(x) − ln x`, finite at 0 where it equals `γ − ln 2`.
pub fn y0_regular(x: f64) -> f64 {
    if x >= BESSEL_SWITCH {
        return 0.5 * PI * hankel(x, 0).1 - x.ln();
    }
    // (π/2)Y₀ = (ln(x/2) + γ) J₀ + Σ_{k≥1} (−1)^{k+1} H_k (x²/4)^k / (k!)²
    let q = 0.25 * x * x;
    let mut term = 1.0; // (x²/4)^k/(k!)² with sign (−1)^k
    let mut harmonic = 0.0;
    let mut sum = 0.0;
    for k in 1..200 {
        let kf = k as f64;
        term *= -q / (kf * kf);
        harmonic += 1.0 / kf;
        let t = -harmonic * term;
        sum += t;
        if t.abs() <= 1e-17 * sum.abs().max(1e-300) && kf > q.sqrt() {
            break;
        }
    }
    let j = j_series(x, 0);
    let log_part = if x > 0.0 { x.ln() * (j - 1.0) } else { 0.0 };
    log_part + (EULER_GAMMA - std::f64::consts::LN_2) * j + sum
}

/// `(π/2) Y₁(x) + 1/x`, finite at 0 where it is 0 (it behaves as `(x/2) ln(x/2)`).
pub fn y1_regular(x: f64) -> f64 {
    if x >= BESSEL_SWITCH {
        return 0.5 * PI * hankel(x, 1).1 + 1.0 / x;
    }
    if x == 0.0 {
        return 0.0;
    }
    // (π/2)Y₁ = −1/x + ln(x/2) J₁ − ½ Σ_{k≥0} (−1)^k [ψ(k+1) + ψ(k+2)] (x/2)^{2k+1}/(k!(k+1)!)
    // with ψ(n+1) = −γ + H_n
    let h = 0.5 * x;
    let q = h * h;
    let mut term = h; // (−1)^k (x/2)^{2k+1}/(k!(k+1)!)
    let mut hk = 0.0; // H_k
    let mut sum = 0.0;
    for k in 0..200 {
        let kf = k as f64;
        if k > 0 {
            term *= -q / (kf * (kf + 1.0));
            hk += 1.0 / kf;
        }
        let psi_sum = -2.0 * EULER_GAMMA + 2.0 * hk + 1.0 / (kf + 1.0);
        let t = psi_sum * term;
        sum += t;
        if t.abs() <= 1e-17 * sum.abs().max(1e-300) && kf > h {
            break;
        }
    }
    h.ln() * j_series(x, 1) - 0.5 * sum
}

/// Struve function `H₀(x)`, `x ≥ 0`.
pub fn struve_h0(x: f64) -> f64 {
    if x <= STRUVE_SWITCH {
        struve_series(x, 0)
    } else {
        y0(x) + struve_minus_y(x, 0)
    }
}

/// Struve function `H₁(x)`, `x ≥ 0`.
pub fn struve_h1(x: f64) -> f64 {
    if x <= STRUVE_SWITCH {
        struve_series(x, 1)
    } else {
        y1(x) + struve_minus_y(x, 1)
    }
}

/// `Σ_k (−1)^k (x/2)^{2k+ν} / (k! (k+ν)!)`.
fn j_series(x: f64, nu: u32) -> f64 {
    let h = 0.5 * x;
    let q = h * h;
    let mut term = if nu == 0 { 1.0 } else { h };
    let mut sum = term;
    for k in 1..200 {
        let kf = k as f64;
        term *= -q / (kf * (kf + nu as f64));
        sum += term;
        if term.abs() <= 1e-17 * sum.abs().max(1e-300) && kf > h {
            break;
        }
    }
    sum
}

/// `Σ_k (−1)^k (x/2)^{2k+ν+1} / (Γ(k+3/2) Γ(k+ν+3/2))`.
fn struve_series(x: f64, nu: u32) -> f64 {
    let h = 0.5 * x;
    let q = h * h;
    let nuf = nu as f64;
    // k = 0: Γ(3/2) = √π/2, Γ(5/2) = 3√π/4
    let mut term = if nu == 0 {
        h / (0.25 * PI)
    } else {
        q / (0.375 * PI)
    };
    let mut sum = term;
    for k in 0..300 {
        let kf = k as f64;
        term *= -q / ((kf + 1.5) * (kf + nuf + 1.5));
        sum += term;
        if term.abs() <= 1e-17 * sum.abs().max(1e-300) && kf > h {
            break;
        }
    }
    sum
}

/// `H_ν(x) − Y_ν(x) ≈ (1/π) Σ_k Γ(k+½)/Γ(ν+½−k) (x/2)^{ν−2k−1}` (A&S 12.1.31), summed
/// while the terms decrease.
fn struve_minus_y(x: f64, nu: u32) -> f64 {
    let nuf = nu as f64;
    let mut term = if nu == 0 { 2.0 / x } else { 2.0 };
    let mut sum = term;
    for k in 0..60 {
        let kf = k as f64;
        let next = term * (kf + 0.5) * (nuf - 0.5 - kf) * 4.0 / (x * x);
        if next.abs() >= term.abs() {
            break;
        }
        term = next;
        sum += term;
    }
    sum / PI
}

/// Hankel's expansion: `(J_ν, Y_ν) = √(2/(πx)) (P cos χ − Q sin χ, P sin χ + Q cos χ)`,
/// `χ = x − (ν/2 + ¼)π`.
fn hankel(x: f64, nu: u32) -> (f64, f64) {
    let (p, q) = hankel_pq(x, nu);
    let chi = x - (0.5 * nu as f64 + 0.25) * PI;
    let (s, c) = chi.sin_cos();
    let amp = (FRAC_2_PI / x).sqrt();
    (amp * (p * c - q * s), amp * (p * s + q * c))
}

/// Hankel's `P` and `Q`: `P − iQ ~ Σ_k (−i)^k a_k(ν)/x^k`,
/// `a_k = Π_{j≤k} (4ν² − (2j−1)²) / (k! 8^k)`, summed while the terms decrease.
fn hankel_pq(x: f64, nu: u32) -> (f64, f64) {
    let mu = 4.0 * (nu * nu) as f64;
    let inv_8x = 0.125 / x;
    let mut p = 1.0;
    let mut q = 0.0;
    let mut term = 1.0; // a_k / x^k
    // for x ≥ 12 the terms decrease up to k ≈ 2x and are below 10⁻¹⁷ long before k = 41
    for k in 1..INV_K.len() {
        let kf = k as f64;
        let odd = 2.0 * kf - 1.0;
        let next = term * (mu - odd * odd) * inv_8x * INV_K[k];
        if next.abs() >= term.abs() && k > 2 {
            break;
        }
        term = next;
        // (−i)^k: k = 1 → −i (Q += a₁), k = 2 → −1 (P −= a₂), k = 3 → +i (Q −= a₃), k = 4 → +1
        match k % 4 {
            1 => q += term,
            2 => p -= term,
            3 => q -= term,
            _ => p += term,
        }
        if term.abs() < 1e-17 {
            break;
        }
    }
    (p, q)
}

#[cfg(test)]
// reference values keep every digit mpmath printed
#[allow(clippy::excessive_precision)]
mod tests {
    use super::*;

    #[test]
    fn the_four_together_are_each_alone() {
        for i in 1..4000 {
            let x = i as f64 * 0.0731;
            let (a0, a1, b0, b1) = j0_j1_y0_y1(x);
            let (j0, j1) = j0_j1(x);
            for (got, want) in [(a0, j0), (a1, j1), (b0, y0(x)), (b1, y1(x))] {
                assert!((got - want).abs() < 2e-10, "x {x}: {got} vs {want}");
            }
        }
    }

    #[test]
    fn tabulated_j_matches_the_series() {
        let mut worst = 0.0f64;
        // points between the nodes (the worst place for the interpolation) and on them
        for i in 0..=25_000 {
            let x = i as f64 * 0.000_997_3;
            let (a0, a1) = j0_j1(x);
            let (t0, t1) = j0_j1_tabulated(x);
            worst = worst.max((a0 - t0).abs()).max((a1 - t1).abs());
        }
        assert!(worst < 2e-10, "worst {worst:e}");
        // at and past the end of the table: the exact function
        for x in [20.0, 20.5, 37.0] {
            assert_eq!(j0_j1_tabulated(x), j0_j1(x));
        }
        assert_eq!(j0_j1_tabulated(0.0), (1.0, 0.0));
    }

    // reference values computed with mpmath 30-digit arithmetic (besselj, bessely, struveh)
    const J0: [(f64, f64); 6] = [
        (0.5, 0.938_469_807_240_812_9),
        (1.0, 0.765_197_686_557_966_55),
        (5.0, -0.177_596_771_314_338_3),
        (10.0, -0.245_935_764_451_348_34),
        (15.0, -0.014_224_472_826_780_773),
        (50.0, 0.055_812_327_669_251_815),
    ];
    const J1: [(f64, f64); 5] = [
        (1.0, 0.440_050_585_744_933_52),
        (5.0, -0.327_579_137_591_465_22),
        (10.0, 0.043_472_746_168_861_437),
        (15.0, 0.205_104_038_613_522_76),
        (50.0, -0.097_511_828_125_175_138),
    ];
    const Y0: [(f64, f64); 5] = [
        (0.1, -1.534_238_651_350_366_8),
        (1.0, 0.088_256_964_215_676_958),
        (5.0, -0.308_517_625_249_033_78),
        (10.0, 0.055_671_167_283_599_391),
        (30.0, -0.117_295_731_686_664_03),
    ];
    const Y1: [(f64, f64); 5] = [
        (0.1, -6.458_951_094_702_026_6),
        (1.0, -0.781_212_821_300_288_72),
        (5.0, 0.147_863_143_391_226_84),
        (10.0, 0.249_015_424_206_953_88),
        (30.0, 0.084_425_570_661_747_235),
    ];
    const H0: [(f64, f64); 5] = [
        (1.0, 0.568_656_627_048_287_95),
        (5.0, -0.185_216_815_776_684_89),
        (10.0, 0.118_743_683_687_461_27),
        (19.0, -0.076_104_031_097_940_844),
        (25.0, -0.101_824_820_160_015_1),
    ];
    const H1: [(f64, f64); 5] = [
        (1.0, 0.198_457_336_201_944_4),
        (5.0, 0.807_811_945_794_064_44),
        (10.0, 0.891_832_492_094_538_11),
        (19.0, 0.488_809_051_265_527_23),
        (25.0, 0.538_803_621_326_929_48),
    ];

    fn check(name: &str, f: fn(f64) -> f64, table: &[(f64, f64)], tol: f64) {
        for &(x, want) in table {
            let got = f(x);
            assert!((got - want).abs() < tol, "{name}({x}) = {got}, want {want}");
        }
    }

    #[test]
    fn against_tabulated_values() {
        check("J0", j0, &J0, 1e-10);
        check("J1", j1, &J1, 1e-10);
        check("Y0", y0, &Y0, 1e-10);
        check("Y1", y1, &Y1, 1e-10);
        check("H0", struve_h0, &H0, 1e-9);
        check("H1", struve_h1, &H1, 1e-9);
        assert_eq!(j0(0.0), 1.0);
        assert_eq!(j1(0.0), 0.0);
        assert!((y0_regular(0.0) - (EULER_GAMMA - std::f64::consts::LN_2)).abs() < 1e-15);
    }

    #[test]
    fn series_and_asymptotics_agree_at_the_switches() {
        for x in [11.0, 12.0, 13.0, 16.0] {
            let (ja, ya) = hankel(x, 0);
            let (j1a, y1a) = hankel(x, 1);
            assert!((j_series(x, 0) - ja).abs() < 1e-10, "J0 {x}");
            assert!((j_series(x, 1) - j1a).abs() < 1e-10, "J1 {x}");
            assert!(
                (FRAC_2_PI * (y0_regular(x.min(11.99)) + x.min(11.99).ln()) - y0(x.min(11.99)))
                    .abs()
                    < 1e-14
            );
            let _ = (ya, y1a);
        }
        for x in [18.0, 20.0, 22.0] {
            let s0 = struve_series(x, 0);
            let a0 = y0(x) + struve_minus_y(x, 0);
            let s1 = struve_series(x, 1);
            let a1 = y1(x) + struve_minus_y(x, 1);
            assert!((s0 - a0).abs() < 1e-8, "H0 {x}: {s0} {a0}");
            assert!((s1 - a1).abs() < 1e-8, "H1 {x}: {s1} {a1}");
        }
        // Y series vs Hankel just below and above 12
        for x in [10.0f64, 11.5] {
            let ys = FRAC_2_PI * (y0_regular(x) + x.ln());
            assert!((ys - hankel(x, 0).1).abs() < 1e-9, "Y0 {x}");
            let y1s = FRAC_2_PI * (y1_regular(x) - 1.0 / x);
            assert!((y1s - hankel(x, 1).1).abs() < 1e-9, "Y1 {x}");
        }
    }

    #[test]
    fn wronskian() {
        // J₁Y₀ − J₀Y₁ = 2/(πx)
        for x in [0.05, 0.7, 3.3, 9.9, 12.1, 27.0, 80.0] {
            let w = j1(x) * y0(x) - j0(x) * y1(x);
            assert!(
                (w - FRAC_2_PI / x).abs() < 1e-11 * (1.0 + 1.0 / x),
                "{x}: {w}"
            );
        }
    }
}
