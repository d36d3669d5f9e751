//! State-space models of the radiation memory, identified per coupling.
//!
//! ## Frequency-domain identification (Perez and Fossen 2008, 2009)
//!
//! For one coupling the data are `K(jω_i) = B(ω_i) − B(∞) + jω_i (A(ω_i) − A(∞))`. The model is
//! the rational function of order n, relative degree 1 and a zero at s = 0,
//!
//! ```text
//! K̂(s) = P(s)/Q(s),  P(s) = p₁ s + … + p_{n−1} s^{n−1},  Q(s) = sⁿ + q_{n−1} s^{n−1} + … + q₀,
//! ```
//!
//! (n ≥ 2). It is fitted in the scaled variable `s/ω_max` (ω_max the highest data
//! frequency) to data scaled by `max|K|`, which keeps the least-squares matrices well
//! conditioned up to order ~12:
//!
//! 1. Levy's linearised problem `min Σ |P(jω_i) − K_i Q(jω_i)|²`, then Sanathanan–Koerner
//!    iterations that divide each row by `|Q_prev(jω_i)|` so that the linearised residual
//!    tends to the true one `|P/Q − K|` (at most `sk_iterations`, stopped when the
//!    coefficients change by less than 10⁻¹⁰);
//! 2. the poles (roots of Q) in the right half-plane are reflected, `λ → −λ̄`, and listed
//!    in [`FitReport::reflected`]; the numerator is refitted by linear least squares with
//!    the stable denominator;
//! 3. optionally (`refine`) Levenberg–Marquardt on all coefficients for the true complex
//!    residual `Σ |P/Q − K|²`, kept only if it lowers the residual and stays stable.
//!
//! The order is raised from `min_order` until the R² of A and of B over the data and the
//! R² of the impulse response against Ogilvie's K(t) of the same data all reach their
//! targets (R² = 1 − Σ(x − x̂)²/Σ(x − x̄)²).
//!
//! ## Hankel-SVD realisation (Kung 1978)
//!
//! From samples `K(mΔt)` the Hankel matrix `H_{ij} = K((i+j)Δt)` is factored by SVD; the
//! order is the number of singular values above `sv_tol · σ₁`; the shifted Hankel matrix
//! gives the discrete state matrix `A_d = Σ^{−½} Uᵀ H↑ V Σ^{−½}`, whose eigenvalues μ give the
//! continuous poles `λ = ln μ / Δt`; the residues are then fitted to the samples by linear
//! least squares. This realisation does not force the zero at s = 0.
//!
//! ## The realisation used for simulation
//!
//! [`StateSpace`] is in real modal form: with poles λ_k and residues r_k,
//! `K̂(s) = Σ r_k/(s − λ_k)`; a real pole gives the 1×1 block `ż = λz + u`, `y = r z`, a
//! complex pair `σ ± iω` with residue `a ± ib` the block `[[σ, −ω], [ω, σ]]`, input
//! `[1, 0]ᵀ`, output `[2a, −2b]`. The radiation force of the coupling is
//! `μ = C z` with `ż = A z + B ẋ`, and `K(t) = C e^{At} B`.

use nalgebra::{Complex, DMatrix, DVector};

use super::RadiationError;
use super::retardation::{Retardation, Tail};

type C64 = Complex<f64>;

/// A stable single-input single-output state-space model in real modal form.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// State matrix A (1/s), block diagonal.
    pub a: DMatrix<f64>,
    /// Input vector B.
    pub b: DVector<f64>,
    /// Output vector C (units of K, e.g. N/m).
    pub c: DVector<f64>,
    /// Poles λ_k (rad/s), conjugate pairs both listed.
    pub poles: Vec<C64>,
    /// Residues r_k matching `poles`.
    pub residues: Vec<C64>,
}

impl StateSpace {
    fn from_poles_residues(poles: &[C64], residues: &[C64]) -> Self {
        let mut blocks: Vec<(C64, C64, bool)> = Vec::new(); // (pole, residue, is_pair)
        let mut all_p = Vec::new();
        let mut all_r = Vec::new();
        for (&p, &r) in poles.iter().zip(residues) {
            if p.im.abs() <= 1e-12 * p.norm().max(1e-300) {
                blocks.push((C64::new(p.re, 0.0), C64::new(r.re, 0.0), false));
                all_p.push(C64::new(p.re, 0.0));
                all_r.push(C64::new(r.re, 0.0));
            } else if p.im > 0.0 {
                blocks.push((p, r, true));
                all_p.extend([p, p.conj()]);
                all_r.extend([r, r.conj()]);
            }
        }
        let n: usize = blocks.iter().map(|b| if b.2 { 2 } else { 1 }).sum();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DVector::zeros(n);
        let mut c = DVector::zeros(n);
        let mut k = 0;
        for (p, r, pair) in blocks {
            if pair {
                a[(k, k)] = p.re;
                a[(k, k + 1)] = -p.im;
                a[(k + 1, k)] = p.im;
                a[(k + 1, k + 1)] = p.re;
                b[k] = 1.0;
                c[k] = 2.0 * r.re;
                c[k + 1] = -2.0 * r.im;
                k += 2;
            } else {
                a[(k, k)] = p.re;
                b[k] = 1.0;
                c[k] = r.re;
                k += 1;
            }
        }
        Self {
            a,
            b,
            c,
            poles: all_p,
            residues: all_r,
        }
    }

    /// Number of states.
    pub fn order(&self) -> usize {
        self.b.len()
    }

    /// `K̂(jω)` at `omega` (rad/s).
    pub fn frequency_response(&self, omega: f64) -> C64 {
        let s = C64::new(0.0, omega);
        self.poles
            .iter()
            .zip(&self.residues)
            .map(|(&p, &r)| r / (s - p))
            .sum()
    }

    /// Impulse response `K̂(t) = C e^{At} B` at `t_s` (s).
    pub fn impulse(&self, t_s: f64) -> f64 {
        self.poles
            .iter()
            .zip(&self.residues)
            .map(|(&p, &r)| (r * (p * t_s).exp()).re)
            .sum()
    }

    /// Whether every pole has a negative real part.
    pub fn is_stable(&self) -> bool {
        self.poles.iter().all(|p| p.re < 0.0)
    }
}

/// Frequency-domain data of one coupling.
#[derive(Debug, Clone, Copy)]
pub struct CouplingData<'a> {
    /// Frequencies (rad/s), increasing, > 0.
    pub omega: &'a [f64],
    /// Added mass A(ω) (e.g. kg).
    pub added_mass: &'a [f64],
    /// Damping B(ω) (e.g. kg/s).
    pub damping: &'a [f64],
    /// A(∞).
    pub added_mass_inf: f64,
    /// B(∞) (usually 0).
    pub damping_inf: f64,
}

/// Parameters of [`identify`].
#[derive(Debug, Clone, PartialEq)]
pub struct FitParams {
    /// First order tried (≥ 2). Default 2.
    pub min_order: usize,
    /// Last order tried. Default 12.
    pub max_order: usize,
    /// R² target of A and of B over the data. Default 0.99.
    pub r2_frequency: f64,
    /// R² target of the impulse response against Ogilvie's K(t). Default 0.99.
    pub r2_impulse: f64,
    /// Times (s) of the impulse-response check: 0 to this, step `impulse_step_s`. Default 40.
    pub impulse_horizon_s: f64,
    /// Step of the impulse-response check (s). Default 0.1.
    pub impulse_step_s: f64,
    /// Maximum Sanathanan–Koerner iterations. Default 30.
    pub sk_iterations: usize,
    /// Levenberg–Marquardt refinement. Default true.
    pub refine: bool,
}

impl Default for FitParams {
    fn default() -> Self {
        Self {
            min_order: 2,
            max_order: 12,
            r2_frequency: 0.99,
            r2_impulse: 0.99,
            impulse_horizon_s: 40.0,
            impulse_step_s: 0.1,
            sk_iterations: 30,
            refine: true,
        }
    }
}

/// Quality of one fitted order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrderQuality {
    /// Model order n.
    pub order: usize,
    /// R² of A(ω).
    pub r2_a: f64,
    /// R² of B(ω).
    pub r2_b: f64,
    /// R² of K(t) against Ogilvie's, `NaN` when not checked.
    pub r2_k: f64,
}

/// How a frequency-domain fit went.
#[derive(Debug, Clone, PartialEq)]
pub struct FitReport {
    /// The accepted order and its quality.
    pub quality: OrderQuality,
    /// Every order tried, in order.
    pub tried: Vec<OrderQuality>,
    /// Unstable poles found by the linear fit of the accepted order (rad/s), before their
    /// reflection into the left half-plane.
    pub reflected: Vec<C64>,
    /// Sanathanan–Koerner iterations used for the accepted order.
    pub sk_iterations: usize,
    /// Whether the nonlinear refinement was kept.
    pub refined: bool,
}

/// A fitted model with its rational coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct RationalFit {
    /// The realisation.
    pub model: StateSpace,
    /// Zeros of P(s)/s (rad/s): the finite zeros other than s = 0.
    pub zeros: Vec<C64>,
    /// The report.
    pub report: FitReport,
}

fn horner(c: &[f64], x: C64) -> C64 {
    c.iter()
        .rev()
        .fold(C64::new(0.0, 0.0), |acc, &a| acc * x + a)
}

/// Roots of `c[0] + c[1] x + … + c[m] x^m` (c[m] ≠ 0) by the companion matrix.
fn roots(c: &[f64]) -> Vec<C64> {
    let m = c.len() - 1;
    if m == 0 {
        return Vec::new();
    }
    let lead = c[m];
    let mut comp = DMatrix::zeros(m, m);
    for i in 1..m {
        comp[(i, i - 1)] = 1.0;
    }
    for i in 0..m {
        comp[(i, m - 1)] = -c[i] / lead;
    }
    comp.complex_eigenvalues().iter().copied().collect()
}

/// Monic real polynomial (ascending coefficients) with the given roots (closed under
/// conjugation).
fn poly_from_roots(r: &[C64]) -> Vec<f64> {
    let mut c = vec![C64::new(1.0, 0.0)];
    for &z in r {
        let mut next = vec![C64::new(0.0, 0.0); c.len() + 1];
        for (k, &a) in c.iter().enumerate() {
            next[k + 1] += a;
            next[k] -= a * z;
        }
        c = next;
    }
    c.iter().map(|z| z.re).collect()
}

fn lstsq(m: DMatrix<f64>, rhs: DVector<f64>) -> DVector<f64> {
    // column equilibration, then SVD
    let ncol = m.ncols();
    let mut m = m;
    let mut scale = vec![1.0; ncol];
    for j in 0..ncol {
        let n = m.column(j).norm();
        if n > 0.0 {
            scale[j] = 1.0 / n;
            m.column_mut(j).scale_mut(1.0 / n);
        }
    }
    let svd = m.svd(true, true);
    let smax = svd.singular_values.max();
    let mut x = svd
        .solve(&rhs, 1e-14 * smax)
        .expect("SVD with U and V computed");
    for j in 0..ncol {
        x[j] *= scale[j];
    }
    x
}

fn r2(data: &[f64], model: &[f64]) -> f64 {
    let mean = data.iter().sum::<f64>() / data.len() as f64;
    let ss_tot: f64 = data.iter().map(|d| (d - mean).powi(2)).sum();
    let ss_res: f64 = data.iter().zip(model).map(|(d, m)| (d - m).powi(2)).sum();
    if ss_tot == 0.0 {
        if ss_res == 0.0 {
            1.0
        } else {
            f64::NEG_INFINITY
        }
    } else {
        1.0 - ss_res / ss_tot
    }
}

/// The fit of one fixed order in the scaled variables: (p[0..n], q[0..n]) with p[0] = 0.
struct Scaled {
    p: Vec<f64>,
    q: Vec<f64>, // ascending, monic term not stored: q.len() == n
}

impl Scaled {
    fn eval(&self, x: C64) -> C64 {
        horner(&self.p, x) / horner(&self.q_full(), x)
    }
    fn q_full(&self) -> Vec<f64> {
        let mut qq = self.q.clone();
        qq.push(1.0);
        qq
    }
}

/// Numerator p (p[0] = 0, degree n−1) for a fixed denominator, linear least squares on the
/// true residual `P/Q − K`.
fn fit_numerator(x: &[C64], k: &[C64], q_full: &[f64]) -> Vec<f64> {
    let n = q_full.len() - 1;
    let nd = x.len();
    let mut m = DMatrix::zeros(2 * nd, n - 1);
    let mut rhs = DVector::zeros(2 * nd);
    for i in 0..nd {
        let qv = horner(q_full, x[i]);
        for kk in 1..n {
            let v = x[i].powu(kk as u32) / qv;
            m[(2 * i, kk - 1)] = v.re;
            m[(2 * i + 1, kk - 1)] = v.im;
        }
        rhs[2 * i] = k[i].re;
        rhs[2 * i + 1] = k[i].im;
    }
    let sol = lstsq(m, rhs);
    let mut p = vec![0.0; n];
    for kk in 1..n {
        p[kk] = sol[kk - 1];
    }
    p
}

fn residual_norm2(s: &Scaled, x: &[C64], k: &[C64]) -> f64 {
    x.iter()
        .zip(k)
        .map(|(&xi, &ki)| (s.eval(xi) - ki).norm_sqr())
        .sum()
}

/// Levenberg–Marquardt on (p₁…p_{n−1}, q₀…q_{n−1}).
fn refine(s: &Scaled, x: &[C64], k: &[C64], iterations: usize) -> Scaled {
    let n = s.q.len();
    let np = 2 * n - 1;
    let nd = x.len();
    let mut cur = Scaled {
        p: s.p.clone(),
        q: s.q.clone(),
    };
    let mut cost = residual_norm2(&cur, x, k);
    let mut mu = 1e-3;
    for _ in 0..iterations {
        let mut jac = DMatrix::zeros(2 * nd, np);
        let mut r = DVector::zeros(2 * nd);
        let qf = cur.q_full();
        for i in 0..nd {
            let pv = horner(&cur.p, x[i]);
            let qv = horner(&qf, x[i]);
            let e = pv / qv - k[i];
            r[2 * i] = e.re;
            r[2 * i + 1] = e.im;
            for kk in 1..n {
                let d = x[i].powu(kk as u32) / qv;
                jac[(2 * i, kk - 1)] = d.re;
                jac[(2 * i + 1, kk - 1)] = d.im;
            }
            for kk in 0..n {
                let d = -pv * x[i].powu(kk as u32) / (qv * qv);
                jac[(2 * i, n - 1 + kk)] = d.re;
                jac[(2 * i + 1, n - 1 + kk)] = d.im;
            }
        }
        let jtj = jac.transpose() * &jac;
        let jtr = jac.transpose() * &r;
        let mut improved = false;
        for _ in 0..8 {
            let mut lhs = jtj.clone();
            for d in 0..np {
                lhs[(d, d)] += mu * jtj[(d, d)].max(1e-30);
            }
            let Some(delta) = lhs.lu().solve(&(-&jtr)) else {
                mu *= 10.0;
                continue;
            };
            let mut trial = Scaled {
                p: cur.p.clone(),
                q: cur.q.clone(),
            };
            for kk in 1..n {
                trial.p[kk] += delta[kk - 1];
            }
            for kk in 0..n {
                trial.q[kk] += delta[n - 1 + kk];
            }
            let c = residual_norm2(&trial, x, k);
            if c < cost {
                let rel = (cost - c) / cost.max(1e-300);
                cur = trial;
                cost = c;
                mu = (mu / 3.0).max(1e-12);
                improved = rel > 1e-12;
                break;
            }
            mu *= 10.0;
        }
        if !improved {
            break;
        }
    }
    cur
}

/// Fit of one fixed order `n` (≥ 2) to the coupling data: the realisation, the finite
/// zeros and (report.quality without K(t), `r2_k` NaN) the fit figures.
pub fn fit_order(
    data: &CouplingData<'_>,
    n: usize,
    params: &FitParams,
) -> Result<RationalFit, RadiationError> {
    let nd = data.omega.len();
    if n < 2 {
        return Err(RadiationError::BadParameter {
            what: "model order (≥ 2)",
            value: n as f64,
        });
    }
    if data.added_mass.len() != nd || data.damping.len() != nd || nd < n {
        return Err(RadiationError::BadData {
            what: "A and B one per frequency, at least as many frequencies as the order",
            index: nd,
        });
    }
    let w_s = *data.omega.last().unwrap();
    let kdat: Vec<C64> = (0..nd)
        .map(|i| {
            C64::new(
                data.damping[i] - data.damping_inf,
                data.omega[i] * (data.added_mass[i] - data.added_mass_inf),
            )
        })
        .collect();
    let kappa = kdat.iter().map(|z| z.norm()).fold(0.0, f64::max);
    if kappa == 0.0 {
        return Err(RadiationError::BadData {
            what: "coupling data all zero",
            index: 0,
        });
    }
    let k: Vec<C64> = kdat.iter().map(|z| z / kappa).collect();
    let x: Vec<C64> = data.omega.iter().map(|&w| C64::new(0.0, w / w_s)).collect();

    // 1. Levy + Sanathanan–Koerner
    let mut weight = vec![1.0; nd];
    let mut sol: Option<DVector<f64>> = None;
    let mut iters = 0;
    for it in 0..params.sk_iterations.max(1) {
        iters = it + 1;
        let mut m = DMatrix::zeros(2 * nd, 2 * n - 1);
        let mut rhs = DVector::zeros(2 * nd);
        for i in 0..nd {
            let w = weight[i];
            for kk in 1..n {
                let v = x[i].powu(kk as u32) * w;
                m[(2 * i, kk - 1)] = v.re;
                m[(2 * i + 1, kk - 1)] = v.im;
            }
            for kk in 0..n {
                let v = -k[i] * x[i].powu(kk as u32) * w;
                m[(2 * i, n - 1 + kk)] = v.re;
                m[(2 * i + 1, n - 1 + kk)] = v.im;
            }
            let r = k[i] * x[i].powu(n as u32) * w;
            rhs[2 * i] = r.re;
            rhs[2 * i + 1] = r.im;
        }
        let new = lstsq(m, rhs);
        let mut qf: Vec<f64> = (0..n).map(|kk| new[n - 1 + kk]).collect();
        qf.push(1.0);
        for i in 0..nd {
            weight[i] = 1.0 / horner(&qf, x[i]).norm().max(1e-300);
        }
        let change = sol
            .as_ref()
            .map(|old| (&new - old).norm() / new.norm().max(1e-300))
            .unwrap_or(f64::INFINITY);
        sol = Some(new);
        if change < 1e-10 {
            break;
        }
    }
    let sol = sol.unwrap();
    let mut q_full: Vec<f64> = (0..n).map(|kk| sol[n - 1 + kk]).collect();
    q_full.push(1.0);

    // 2. stable poles
    let raw_poles = roots(&q_full);
    let reflected: Vec<C64> = raw_poles
        .iter()
        .filter(|p| p.re >= 0.0)
        .map(|p| p * w_s)
        .collect();
    let stable: Vec<C64> = raw_poles
        .iter()
        .map(|&p| {
            if p.re > 0.0 {
                C64::new(-p.re, p.im)
            } else if p.re == 0.0 {
                C64::new(-1e-9, p.im)
            } else {
                p
            }
        })
        .collect();
    let q_full = poly_from_roots(&stable);
    let p = fit_numerator(&x, &k, &q_full);
    let mut scaled = Scaled {
        p,
        q: q_full[..n].to_vec(),
    };

    // 3. nonlinear refinement, kept if better and stable
    let mut refined = false;
    if params.refine {
        let before = residual_norm2(&scaled, &x, &k);
        let cand = refine(&scaled, &x, &k, 50);
        let after = residual_norm2(&cand, &x, &k);
        if after < before && roots(&cand.q_full()).iter().all(|p| p.re < 0.0) {
            scaled = cand;
            refined = true;
        }
    }

    // realisation: poles, residues r = P(x_k)/Q'(x_k), unscaled
    let qf = scaled.q_full();
    let dq: Vec<f64> = (1..qf.len()).map(|i| i as f64 * qf[i]).collect();
    let poles_s = roots(&qf);
    let poles: Vec<C64> = poles_s.iter().map(|p| p * w_s).collect();
    let residues: Vec<C64> = poles_s
        .iter()
        .map(|&ps| horner(&scaled.p, ps) / horner(&dq, ps) * w_s * kappa)
        .collect();
    let model = StateSpace::from_poles_residues(&poles, &residues);
    let zeros: Vec<C64> = if n > 2 {
        roots(&scaled.p[1..]).iter().map(|z| z * w_s).collect()
    } else {
        Vec::new()
    };
    let a_model: Vec<f64> = data
        .omega
        .iter()
        .map(|&w| data.added_mass_inf + model.frequency_response(w).im / w)
        .collect();
    let b_model: Vec<f64> = data
        .omega
        .iter()
        .map(|&w| data.damping_inf + model.frequency_response(w).re)
        .collect();
    let quality = OrderQuality {
        order: n,
        r2_a: r2(data.added_mass, &a_model),
        r2_b: r2(data.damping, &b_model),
        r2_k: f64::NAN,
    };
    Ok(RationalFit {
        model,
        zeros,
        report: FitReport {
            quality,
            tried: vec![quality],
            reflected,
            sk_iterations: iters,
            refined,
        },
    })
}

/// Identifies the coupling: orders `min_order ..= max_order` until the frequency and
/// impulse-response R² targets pass (module docs). Err([`RadiationError::NoFit`]) with the
/// best figures when none passes.
pub fn identify(
    data: &CouplingData<'_>,
    params: &FitParams,
) -> Result<RationalFit, RadiationError> {
    if params.min_order < 2 || params.max_order < params.min_order {
        return Err(RadiationError::BadParameter {
            what: "order range (2 ≤ min ≤ max)",
            value: params.min_order as f64,
        });
    }
    // the impulse response is checked against Ogilvie's K(t) with the damping tail the
    // added mass asks for (as the convolution builds it), not a fixed ω⁻² tail that
    // the data do not follow
    let damping: Vec<f64> = data.damping.iter().map(|b| b - data.damping_inf).collect();
    let tail = Tail::fixed(super::matched_tail_exponent(
        data.omega,
        &damping,
        data.added_mass,
        data.added_mass_inf,
    ));
    let ogilvie = Retardation::from_damping(data.omega, data.damping, data.damping_inf, tail)?;
    let nt = (params.impulse_horizon_s / params.impulse_step_s).round() as usize + 1;
    let times: Vec<f64> = (0..nt).map(|i| i as f64 * params.impulse_step_s).collect();
    let k_ref = ogilvie.sample(&times);
    let mut tried = Vec::new();
    let mut best: Option<RationalFit> = None;
    let score = |q: &OrderQuality| q.r2_a.min(q.r2_b).min(q.r2_k);
    for n in params.min_order..=params.max_order.min(data.omega.len()) {
        let mut fit = fit_order(data, n, params)?;
        let k_model: Vec<f64> = times.iter().map(|&t| fit.model.impulse(t)).collect();
        fit.report.quality.r2_k = r2(&k_ref, &k_model);
        let q = fit.report.quality;
        tried.push(q);
        let pass = q.r2_a >= params.r2_frequency
            && q.r2_b >= params.r2_frequency
            && q.r2_k >= params.r2_impulse;
        if pass {
            fit.report.tried = tried;
            return Ok(fit);
        }
        if best
            .as_ref()
            .is_none_or(|b| score(&q) > score(&b.report.quality))
        {
            best = Some(fit);
        }
    }
    let b = best.map(|b| b.report.quality).unwrap_or(OrderQuality {
        order: 0,
        r2_a: f64::NAN,
        r2_b: f64::NAN,
        r2_k: f64::NAN,
    });
    Err(RadiationError::NoFit {
        max_order: params.max_order,
        r2_a: b.r2_a,
        r2_b: b.r2_b,
        r2_k: b.r2_k,
    })
}

/// Parameters of [`identify_hankel`].
#[derive(Debug, Clone, PartialEq)]
pub struct HankelParams {
    /// Rows (= columns) L of the Hankel matrix; needs `2L` samples. Default 60.
    pub rows: usize,
    /// Relative singular-value threshold for the order. Default 1e-4.
    pub sv_tol: f64,
    /// Maximum order. Default 20.
    pub max_order: usize,
}

impl Default for HankelParams {
    fn default() -> Self {
        Self {
            rows: 60,
            sv_tol: 1e-4,
            max_order: 20,
        }
    }
}

/// Result of [`identify_hankel`].
#[derive(Debug, Clone, PartialEq)]
pub struct HankelFit {
    /// The realisation (stable).
    pub model: StateSpace,
    /// Singular values of the Hankel matrix, descending (units of K).
    pub singular_values: Vec<f64>,
    /// Order chosen.
    pub order: usize,
    /// Poles reflected into the left half-plane (rad/s, before reflection).
    pub reflected: Vec<C64>,
    /// R² of the model's impulse response against the samples.
    pub r2_k: f64,
}

/// Kung's Hankel-SVD realisation of `k[m] = K(m dt_s)` (module docs).
pub fn identify_hankel(
    dt_s: f64,
    k: &[f64],
    params: &HankelParams,
) -> Result<HankelFit, RadiationError> {
    let l = params.rows;
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(RadiationError::BadParameter {
            what: "sample step (s)",
            value: dt_s,
        });
    }
    if l < 2 || k.len() < 2 * l {
        return Err(RadiationError::BadData {
            what: "samples: at least 2 × Hankel rows",
            index: k.len(),
        });
    }
    let h0 = DMatrix::from_fn(l, l, |i, j| k[i + j]);
    let h1 = DMatrix::from_fn(l, l, |i, j| k[i + j + 1]);
    let svd = h0.svd(true, true);
    // nalgebra's SVD is not sorted: sort indices by singular value
    let mut idx: Vec<usize> = (0..l).collect();
    idx.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
    let sv: Vec<f64> = idx.iter().map(|&i| svd.singular_values[i]).collect();
    let r = sv
        .iter()
        .take_while(|&&s| s > params.sv_tol * sv[0])
        .count()
        .clamp(1, params.max_order.min(l - 1));
    let u = svd.u.as_ref().expect("U computed");
    let vt = svd.v_t.as_ref().expect("V computed");
    let ur = DMatrix::from_fn(l, r, |i, j| u[(i, idx[j])]);
    let vr = DMatrix::from_fn(l, r, |i, j| vt[(idx[j], i)]);
    let sinv = DMatrix::from_fn(r, r, |i, j| if i == j { 1.0 / sv[i].sqrt() } else { 0.0 });
    let ad = &sinv * ur.transpose() * &h1 * &vr * &sinv;
    let mu = ad.complex_eigenvalues();
    // continuous poles; a real negative μ has no continuous real counterpart: its modulus
    // is used (documented aliasing limit: choose dt small against the fastest dynamics)
    let mut reflected = Vec::new();
    let mut poles: Vec<C64> = Vec::new();
    for &m in mu.iter() {
        let lam = if m.im.abs() <= 1e-12 * m.norm() {
            C64::new(m.re.abs().ln() / dt_s, 0.0)
        } else {
            m.ln() / dt_s
        };
        let lam = if lam.re >= 0.0 {
            reflected.push(lam);
            C64::new(-lam.re.max(1e-9), lam.im)
        } else {
            lam
        };
        poles.push(lam);
    }
    // residues by real least squares over all samples: real pole → 1 coefficient,
    // pair → 2 (a, b) with contribution 2 Re((a + ib) e^{λt})
    let mut cols: Vec<(C64, bool)> = Vec::new();
    for &p in &poles {
        if p.im.abs() <= 1e-12 * p.norm() {
            cols.push((C64::new(p.re, 0.0), false));
        } else if p.im > 0.0 {
            cols.push((p, true));
        }
    }
    let nc: usize = cols.iter().map(|c| if c.1 { 2 } else { 1 }).sum();
    let mut m = DMatrix::zeros(k.len(), nc);
    for (row, _) in k.iter().enumerate() {
        let t = row as f64 * dt_s;
        let mut c = 0;
        for &(p, pair) in &cols {
            let e = (p * t).exp();
            if pair {
                m[(row, c)] = 2.0 * e.re;
                m[(row, c + 1)] = -2.0 * e.im;
                c += 2;
            } else {
                m[(row, c)] = e.re;
                c += 1;
            }
        }
    }
    let coef = lstsq(m, DVector::from_column_slice(k));
    let mut ps = Vec::new();
    let mut rs = Vec::new();
    let mut c = 0;
    for &(p, pair) in &cols {
        if pair {
            ps.push(p);
            rs.push(C64::new(coef[c], coef[c + 1]));
            c += 2;
        } else {
            ps.push(p);
            rs.push(C64::new(coef[c], 0.0));
            c += 1;
        }
    }
    let model = StateSpace::from_poles_residues(&ps, &rs);
    let k_model: Vec<f64> = (0..k.len())
        .map(|i| model.impulse(i as f64 * dt_s))
        .collect();
    Ok(HankelFit {
        order: model.order(),
        r2_k: r2(k, &k_model),
        model,
        singular_values: sv,
        reflected,
    })
}

/// The result for one coupling (i, j) of [`identify_matrix`].
#[derive(Debug, Clone, PartialEq)]
pub struct CouplingFit {
    /// Row (force mode).
    pub i: usize,
    /// Column (motion mode).
    pub j: usize,
    /// The fit, `None` when the coupling's data are zero or negligible (no memory).
    pub fit: Option<Result<RationalFit, RadiationError>>,
}

/// Below this fraction of the geometric mean of the two diagonal couplings' largest
/// values (of `A(ω) − A(∞)` and of B) a coupling is taken as zero by
/// [`identify_matrix`]: couplings that vanish by symmetry come out of a BEM solve as
/// round-off (1e-12 of the diagonal on a symmetric Wigley), and a fit of round-off fails.
pub const NEGLIGIBLE_COUPLING: f64 = 1e-8;

/// Identifies every coupling of `n × n` matrices given per frequency (`added_mass[w]`,
/// `damping[w]`, each n × n) with A(∞) `added_mass_inf` and B(∞) = 0. A coupling whose
/// data are zero, or negligible against the diagonal ([`NEGLIGIBLE_COUPLING`]), gets no
/// model (`fit: None`).
pub fn identify_matrix(
    omega: &[f64],
    added_mass: &[DMatrix<f64>],
    damping: &[DMatrix<f64>],
    added_mass_inf: &DMatrix<f64>,
    params: &FitParams,
) -> Vec<CouplingFit> {
    let n = added_mass_inf.nrows();
    let mut out = Vec::new();
    let peak_a = |i: usize, j: usize| {
        added_mass
            .iter()
            .map(|m| (m[(i, j)] - added_mass_inf[(i, j)]).abs())
            .fold(0.0, f64::max)
    };
    let peak_b = |i: usize, j: usize| damping.iter().map(|m| m[(i, j)].abs()).fold(0.0, f64::max);
    for i in 0..n {
        for j in 0..n {
            let a: Vec<f64> = added_mass.iter().map(|m| m[(i, j)]).collect();
            let b: Vec<f64> = damping.iter().map(|m| m[(i, j)]).collect();
            let ainf = added_mass_inf[(i, j)];
            let exactly_zero = a.iter().all(|&x| x == ainf) && b.iter().all(|&x| x == 0.0);
            let negligible = i != j
                && peak_a(i, j) <= NEGLIGIBLE_COUPLING * (peak_a(i, i) * peak_a(j, j)).sqrt()
                && peak_b(i, j) <= NEGLIGIBLE_COUPLING * (peak_b(i, i) * peak_b(j, j)).sqrt();
            let zero = exactly_zero || negligible;
            let fit = (!zero).then(|| {
                identify(
                    &CouplingData {
                        omega,
                        added_mass: &a,
                        damping: &b,
                        added_mass_inf: ainf,
                        damping_inf: 0.0,
                    },
                    params,
                )
            });
            out.push(CouplingFit { i, j, fit });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::radiation::retardation::tests::{Modes, two_modes};
    use crate::waves::rng::SplitMix64;

    fn data_of(m: &Modes, omega: &[f64], a_inf: f64) -> (Vec<f64>, Vec<f64>) {
        let a = omega.iter().map(|&w| a_inf + m.freq(w).im / w).collect();
        let b = omega.iter().map(|&w| m.freq(w).re).collect();
        (a, b)
    }

    fn grid() -> Vec<f64> {
        (1..=100).map(|i| i as f64 * 0.05).collect()
    }

    /// Poles of the modes, upper half-plane, sorted by imaginary part.
    fn mode_poles(m: &Modes) -> Vec<C64> {
        let mut p: Vec<C64> =
            m.0.iter()
                .map(|&(_, wn, z)| C64::new(-z * wn, wn * (1.0 - z * z).sqrt()))
                .collect();
        p.sort_by(|a, b| a.im.total_cmp(&b.im));
        p
    }

    fn upper(poles: &[C64]) -> Vec<C64> {
        let mut p: Vec<C64> = poles.iter().copied().filter(|p| p.im > 0.0).collect();
        p.sort_by(|a, b| a.im.total_cmp(&b.im));
        p
    }

    #[test]
    fn recovers_a_second_order_system_exactly() {
        let m = Modes(vec![(3.0, 0.9, 0.35)]);
        let omega = grid();
        let (a, b) = data_of(&m, &omega, 5.0);
        let d = CouplingData {
            omega: &omega,
            added_mass: &a,
            damping: &b,
            added_mass_inf: 5.0,
            damping_inf: 0.0,
        };
        let fit = fit_order(&d, 2, &FitParams::default()).unwrap();
        let got = upper(&fit.model.poles);
        let want = mode_poles(&m);
        assert_eq!(got.len(), 1);
        assert!((got[0] - want[0]).norm() < 1e-6, "{got:?} vs {want:?}");
        // residue of r s/((s−λ)(s−λ̄)) at λ: r λ/(λ − λ̄)
        let l = want[0];
        let res = 3.0 * l / (l - l.conj());
        let got_r = fit.model.residues[fit.model.poles.iter().position(|p| p.im > 0.0).unwrap()];
        assert!((got_r - res).norm() < 1e-6);
        assert!(fit.report.reflected.is_empty());
    }

    #[test]
    fn recovers_a_fourth_order_system_poles_and_zeros() {
        let m = two_modes();
        let omega = grid();
        let (a, b) = data_of(&m, &omega, 2.0);
        let d = CouplingData {
            omega: &omega,
            added_mass: &a,
            damping: &b,
            added_mass_inf: 2.0,
            damping_inf: 0.0,
        };
        let fit = fit_order(&d, 4, &FitParams::default()).unwrap();
        let got = upper(&fit.model.poles);
        let want = mode_poles(&m);
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).norm() < 1e-6, "{g} vs {w}");
        }
        // zeros other than 0: roots of (r1 + r2) s² + 2(r1ζ2ω2 + r2ζ1ω1) s + r1ω2² + r2ω1²
        let (r1, w1, z1) = m.0[0];
        let (r2_, w2, z2) = m.0[1];
        let (qa, qb, qc) = (
            r1 + r2_,
            2.0 * (r1 * z2 * w2 + r2_ * z1 * w1),
            r1 * w2 * w2 + r2_ * w1 * w1,
        );
        let disc = C64::new(qb * qb - 4.0 * qa * qc, 0.0).sqrt();
        let mut want_z = [(-qb + disc) / (2.0 * qa), (-qb - disc) / (2.0 * qa)];
        let mut got_z = fit.zeros.clone();
        assert_eq!(got_z.len(), 2);
        want_z.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
        got_z.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
        for (g, w) in got_z.iter().zip(&want_z) {
            assert!((g - w).norm() < 1e-6, "zero {g} vs {w}");
        }
    }

    #[test]
    fn modal_matrices_realise_the_poles_and_residues() {
        // C (jωI − A)⁻¹ B from the matrices equals the pole–residue sum and the data
        let m = two_modes();
        let omega = grid();
        let (a, b) = data_of(&m, &omega, 2.0);
        let d = CouplingData {
            omega: &omega,
            added_mass: &a,
            damping: &b,
            added_mass_inf: 2.0,
            damping_inf: 0.0,
        };
        let ss = fit_order(&d, 4, &FitParams::default()).unwrap().model;
        for &w in &[0.3, 0.8, 2.5] {
            let n = ss.order();
            let ac = ss.a.map(|x| C64::new(x, 0.0));
            let lhs = DMatrix::from_fn(n, n, |i, j| {
                if i == j {
                    C64::new(0.0, w) - ac[(i, j)]
                } else {
                    -ac[(i, j)]
                }
            });
            let bc = ss.b.map(|x| C64::new(x, 0.0));
            let xs = lhs.lu().solve(&bc).unwrap();
            let h: C64 = (0..n).map(|i| xs[i] * ss.c[i]).sum();
            assert!((h - m.freq(w)).norm() < 1e-8 * m.freq(w).norm());
        }
        assert!(ss.is_stable());
    }

    #[test]
    fn noisy_data_reach_the_r2_targets_and_the_impulse_response() {
        let m = two_modes();
        let omega = grid();
        let (mut a, mut b) = data_of(&m, &omega, 2.0);
        let mut rng = SplitMix64::new(7);
        let bmax = b.iter().cloned().fold(0.0, f64::max);
        for i in 0..omega.len() {
            // 1 % relative noise on A − A∞, 1 % of the peak on B
            a[i] = 2.0 + (a[i] - 2.0) * (1.0 + 0.02 * (rng.next_f64() - 0.5));
            b[i] += 0.02 * bmax * (rng.next_f64() - 0.5);
        }
        let d = CouplingData {
            omega: &omega,
            added_mass: &a,
            damping: &b,
            added_mass_inf: 2.0,
            damping_inf: 0.0,
        };
        let fit = identify(&d, &FitParams::default()).unwrap();
        let q = fit.report.quality;
        assert!(q.r2_a >= 0.99 && q.r2_b >= 0.99 && q.r2_k >= 0.99, "{q:?}");
        assert!(fit.model.is_stable());
        // against the exact (noise-free) impulse response: R² ≥ 0.99 as well
        let ts: Vec<f64> = (0..300).map(|i| i as f64 * 0.1).collect();
        let exact: Vec<f64> = ts.iter().map(|&t| m.impulse(t)).collect();
        let model: Vec<f64> = ts.iter().map(|&t| fit.model.impulse(t)).collect();
        assert!(r2(&exact, &model) >= 0.99, "{}", r2(&exact, &model));
        assert!(fit.report.tried.first().unwrap().order == 2);
    }

    #[test]
    fn unstable_linear_fits_are_reflected_and_reported() {
        // data of an unstable-looking resonance: K(s) = r s/(s² − 2σ s + ω²), σ > 0
        let (r, wn, sg) = (1.0, 1.0, 0.2);
        let omega = grid();
        let kf = |w: f64| {
            let s = C64::new(0.0, w);
            s * r / (s * s - s * (2.0 * sg) + wn * wn)
        };
        let a: Vec<f64> = omega.iter().map(|&w| kf(w).im / w).collect();
        let b: Vec<f64> = omega.iter().map(|&w| kf(w).re).collect();
        let d = CouplingData {
            omega: &omega,
            added_mass: &a,
            damping: &b,
            added_mass_inf: 0.0,
            damping_inf: 0.0,
        };
        let fit = fit_order(
            &d,
            2,
            &FitParams {
                refine: false,
                ..FitParams::default()
            },
        )
        .unwrap();
        assert_eq!(fit.report.reflected.len(), 2);
        for p in &fit.report.reflected {
            assert!((p.re - sg).abs() < 1e-6);
        }
        assert!(fit.model.is_stable());
        for p in &fit.model.poles {
            assert!((p.re + sg).abs() < 1e-6);
        }
    }

    #[test]
    fn hankel_realisation_matches_the_impulse_response() {
        let m = two_modes();
        let dt = 0.2;
        let k: Vec<f64> = (0..200).map(|i| m.impulse(i as f64 * dt)).collect();
        let fit = identify_hankel(dt, &k, &HankelParams::default()).unwrap();
        assert_eq!(
            fit.order,
            4,
            "singular values {:?}",
            &fit.singular_values[..6]
        );
        let got = upper(&fit.model.poles);
        for (g, w) in got.iter().zip(&mode_poles(&m)) {
            assert!((g - w).norm() < 1e-6, "{g} vs {w}");
        }
        for i in 0..400 {
            let t = i as f64 * 0.05;
            assert!((fit.model.impulse(t) - m.impulse(t)).abs() < 1e-8);
        }
        assert!(fit.model.is_stable());
    }

    #[test]
    fn both_methods_agree_with_the_exact_impulse_response() {
        // frequency data → Ogilvie K(t) → Hankel; and frequency data → rational fit; both
        // against the analytic K(t)
        let m = two_modes();
        let omega = grid();
        let (a, b) = data_of(&m, &omega, 2.0);
        let d = CouplingData {
            omega: &omega,
            added_mass: &a,
            damping: &b,
            added_mass_inf: 2.0,
            damping_inf: 0.0,
        };
        let ogilvie = Retardation::from_damping(&omega, &b, 0.0, Tail::default()).unwrap();
        let dt = 0.2;
        let k: Vec<f64> = (0..200).map(|i| ogilvie.eval(i as f64 * dt)).collect();
        let hk = identify_hankel(
            dt,
            &k,
            &HankelParams {
                sv_tol: 1e-3,
                ..Default::default()
            },
        )
        .unwrap();
        // tighter targets than the default 0.99, which an order-3 model already meets
        let tight = FitParams {
            r2_frequency: 0.9999,
            r2_impulse: 0.9999,
            ..FitParams::default()
        };
        let rf = identify(&d, &tight).unwrap();
        let k0 = m.impulse(0.0);
        for i in 0..300 {
            let t = i as f64 * 0.1;
            let exact = m.impulse(t);
            assert!(
                (hk.model.impulse(t) - exact).abs() < 0.01 * k0,
                "Hankel at {t}: {} vs {exact}, ogilvie {}, order {} sv {:?}",
                hk.model.impulse(t),
                ogilvie.eval(t),
                hk.order,
                &hk.singular_values[..8]
            );
            assert!(
                (rf.model.impulse(t) - exact).abs() < 0.01 * k0,
                "rational at {t}: {} vs {exact} {:?}",
                rf.model.impulse(t),
                rf.report
            );
        }
        assert!(hk.r2_k > 0.999);
    }

    #[test]
    fn matrix_identification_skips_zero_couplings() {
        let m = Modes(vec![(3.0, 0.9, 0.35)]);
        let omega = grid();
        let (a, b) = data_of(&m, &omega, 5.0);
        let am: Vec<DMatrix<f64>> = a
            .iter()
            .map(|&x| DMatrix::from_row_slice(2, 2, &[x, 0.0, 0.0, 1.0]))
            .collect();
        let bm: Vec<DMatrix<f64>> = b
            .iter()
            .map(|&x| DMatrix::from_row_slice(2, 2, &[x, 0.0, 0.0, 0.0]))
            .collect();
        let ainf = DMatrix::from_row_slice(2, 2, &[5.0, 0.0, 0.0, 1.0]);
        let fits = identify_matrix(&omega, &am, &bm, &ainf, &FitParams::default());
        assert_eq!(fits.len(), 4);
        let f00 = fits[0].fit.as_ref().unwrap().as_ref().unwrap();
        assert_eq!(f00.report.quality.order, 2);
        assert!(fits[1..].iter().all(|f| f.fit.is_none()));
    }
}
