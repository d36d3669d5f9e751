//! GMRES for the dense BEM systems, all right-hand sides at once.
//!
//! The source formulation gives a second-kind integral equation, `K = ½I + (compact)`
//! (DESIGN.md §5): the eigenvalues of `K` cluster around ½ (1 on lid rows), and Krylov
//! methods converge in a few tens of iterations away from the irregular frequencies. One
//! iteration costs one product of the N × N matrix with the block of the current Krylov
//! vectors (one per right-hand side, a single matrix–matrix product), `8·N²·p` flops for
//! `p` right-hand sides, against `(8/3)·N³` for the LU: at N = 3000 and 7 right-hand sides
//! the LU costs about 60 iterations.
//!
//! Method: unrestarted GMRES from `x₀ = 0` for every column of the right-hand side, each
//! with its own Krylov basis (Arnoldi with classical Gram–Schmidt applied twice, complex
//! Givens rotations on the Hessenberg matrix), the columns advancing together and
//! dropping out of the product once converged. A column has converged when the Arnoldi
//! estimate of its residual is below `tol·‖b‖`; the solution is accepted when the true
//! residual `‖b − Kx‖`, computed once at the end, is below `10·tol·‖b‖`. Otherwise, or when
//! the convergence rate so far cannot reach `tol` within `max_iter` iterations (near an
//! irregular frequency, say), it gives up early and the caller factorises instead.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};

use crate::bem::cpu::ClearVectorState;
use crate::bem::kernel::C64;

/// GMRES did not reach its tolerance (or was predicted not to) within its iterations.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("GMRES stopped after {iterations} iterations at relative residual {residual:e}")]
pub struct NotConverged {
    /// Iterations done.
    pub iterations: usize,
    /// Worst relative residual reached (Arnoldi estimate, or the true one at the end).
    pub residual: f64,
}

/// One right-hand side's Arnoldi process.
struct Column {
    /// Orthonormal Krylov basis `v₀ … v_j` (N each).
    basis: Vec<Vec<C64>>,
    /// Columns of the Hessenberg matrix after the Givens rotations (upper triangle `R`).
    r: Vec<Vec<C64>>,
    /// Rotations `(c, s)`, `G = [[c, s], [−s̄, c]]`.
    rotations: Vec<(f64, C64)>,
    /// Rotated `‖b‖ e₁`.
    g: Vec<C64>,
    /// `‖b‖`.
    bnorm: f64,
    /// Converged (or `b = 0`).
    done: bool,
}

/// Solve `k x = b` for every column `b` of `rhs`, overwriting it with `x`. Returns the
/// number of iterations of the slowest column; on `Err`, `rhs` is unchanged.
pub fn gmres(
    k: MatRef<'_, C64>,
    rhs: &mut Mat<C64>,
    tol: f64,
    max_iter: usize,
    par: Par,
) -> Result<usize, NotConverged> {
    let _clear = ClearVectorState(par);
    let n = k.nrows();
    assert!(
        k.ncols() == n && rhs.nrows() == n,
        "gmres: square system and matching rhs"
    );
    let p = rhs.ncols();
    let mut cols: Vec<Column> = (0..p)
        .map(|c| {
            let b: Vec<C64> = rhs.col(c).iter().copied().collect();
            let bnorm = norm(&b);
            let v0 = if bnorm > 0.0 {
                b.iter().map(|v| v / bnorm).collect()
            } else {
                vec![C64::new(0.0, 0.0); n]
            };
            Column {
                basis: vec![v0],
                r: Vec::new(),
                rotations: Vec::new(),
                g: vec![C64::new(bnorm, 0.0)],
                bnorm,
                done: bnorm == 0.0,
            }
        })
        .collect();
    let mut iterations = 0;
    let mut worst = 0.0f64;
    while cols.iter().any(|c| !c.done) {
        if iterations >= max_iter {
            return Err(NotConverged {
                iterations,
                residual: worst,
            });
        }
        let active: Vec<usize> = (0..p).filter(|&c| !cols[c].done).collect();
        // the product K [v_j of every active column]
        let v = Mat::<C64>::from_fn(n, active.len(), |i, a| {
            cols[active[a]]
                .basis
                .last()
                .expect("every column has a basis vector")[i]
        });
        let mut w = Mat::<C64>::zeros(n, active.len());
        matmul(
            w.as_mut(),
            Accum::Replace,
            k,
            v.as_ref(),
            C64::new(1.0, 0.0),
            par,
        );
        iterations += 1;
        worst = 0.0;
        for (a, &c) in active.iter().enumerate() {
            let col = &mut cols[c];
            let mut wv: Vec<C64> = w.col(a).iter().copied().collect();
            let j = col.basis.len() - 1;
            // classical Gram–Schmidt, twice
            let mut h = vec![C64::new(0.0, 0.0); j + 2];
            for _ in 0..2 {
                for (i, q) in col.basis.iter().enumerate() {
                    let d = dot(q, &wv);
                    h[i] += d;
                    for (x, y) in wv.iter_mut().zip(q) {
                        *x -= d * y;
                    }
                }
            }
            let hn = norm(&wv);
            h[j + 1] = C64::new(hn, 0.0);
            // earlier rotations, then a new one that zeroes h[j + 1]
            for (i, &(cr, s)) in col.rotations.iter().enumerate() {
                let (x, y) = (h[i], h[i + 1]);
                h[i] = x * cr + s * y;
                h[i + 1] = -s.conj() * x + y * cr;
            }
            let (cr, s) = rotation(h[j], h[j + 1]);
            let x = h[j];
            h[j] = x * cr + s * h[j + 1];
            h[j + 1] = C64::new(0.0, 0.0);
            col.rotations.push((cr, s));
            let gj = col.g[j];
            col.g[j] = gj * cr;
            col.g.push(-s.conj() * gj);
            h.truncate(j + 1);
            col.r.push(h);
            let res = col.g[j + 1].norm() / col.bnorm;
            if res <= tol || hn == 0.0 {
                col.done = true;
            } else {
                worst = worst.max(res);
                // the rate so far, extrapolated: give up if it cannot reach tol in time
                let it = (j + 1) as f64;
                if j + 1 >= 10 && res.ln() / it * max_iter as f64 > tol.ln() {
                    return Err(NotConverged {
                        iterations,
                        residual: res,
                    });
                }
                col.basis.push(wv.iter().map(|v| v / hn).collect());
            }
        }
    }
    // x = V y, R y = g
    let mut x = Mat::<C64>::zeros(n, p);
    for (c, col) in cols.iter().enumerate() {
        let m = col.r.len();
        let mut y = vec![C64::new(0.0, 0.0); m];
        for i in (0..m).rev() {
            let mut acc = col.g[i];
            for (l, yl) in y.iter().enumerate().take(m).skip(i + 1) {
                acc -= col.r[l][i] * yl;
            }
            y[i] = acc / col.r[i][i];
        }
        for (q, yi) in col.basis.iter().zip(&y) {
            for (xv, qv) in x.col_mut(c).iter_mut().zip(q) {
                *xv += qv * yi;
            }
        }
    }
    // the true residual
    let mut r = rhs.clone();
    matmul(
        r.as_mut(),
        Accum::Add,
        k,
        x.as_ref(),
        C64::new(-1.0, 0.0),
        par,
    );
    let mut true_worst = 0.0f64;
    for (c, col) in cols.iter().enumerate() {
        if col.bnorm > 0.0 {
            let rn = r.col(c).iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
            true_worst = true_worst.max(rn / col.bnorm);
        }
    }
    if true_worst.is_nan() || true_worst > 10.0 * tol {
        return Err(NotConverged {
            iterations,
            residual: true_worst,
        });
    }
    rhs.copy_from(&x);
    Ok(iterations)
}

/// The complex Givens rotation `(c, s)` with `−s̄ a + c b = 0`, `c` real.
fn rotation(a: C64, b: C64) -> (f64, C64) {
    let (na, nb) = (a.norm(), b.norm());
    if na == 0.0 {
        return (0.0, C64::new(1.0, 0.0));
    }
    let t = na.hypot(nb);
    (na / t, a / na * b.conj() / t)
}

/// `Σ conj(q_i) w_i`.
fn dot(q: &[C64], w: &[C64]) -> C64 {
    q.iter()
        .zip(w)
        .fold(C64::new(0.0, 0.0), |acc, (a, b)| acc + a.conj() * b)
}

fn norm(v: &[C64]) -> f64 {
    v.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `½I + small random-ish` complex matrix, the shape of a BEM system.
    fn second_kind(n: usize, scale: f64) -> Mat<C64> {
        Mat::from_fn(n, n, |i, j| {
            let t = ((i * 7 + j * 13) % 17) as f64 / 17.0 - 0.5;
            let u = ((i * 5 + j * 3) % 11) as f64 / 11.0 - 0.5;
            let d = if i == j { 0.5 } else { 0.0 };
            C64::new(d + scale * t / n as f64, scale * u / n as f64)
        })
    }

    #[test]
    fn solves_against_the_lu() {
        let n = 300;
        let k = second_kind(n, 4.0);
        let b = Mat::<C64>::from_fn(n, 3, |i, j| {
            C64::new(((i + j) % 5) as f64 - 2.0, (i % 3) as f64)
        });
        let mut x = b.clone();
        let it = gmres(k.as_ref(), &mut x, 1e-12, 200, Par::Seq).unwrap();
        assert!(it < 60, "{it} iterations");
        // against faer's dense LU
        use faer::linalg::solvers::Solve;
        let xref = k.partial_piv_lu().solve(&b);
        let mut worst = 0.0f64;
        for j in 0..3 {
            for i in 0..n {
                worst = worst.max((x[(i, j)] - xref[(i, j)]).norm());
            }
        }
        assert!(worst < 1e-9, "worst {worst:e}");
    }

    #[test]
    fn zero_rhs_and_give_up() {
        let n = 50;
        let k = second_kind(n, 2.0);
        let mut z = Mat::<C64>::zeros(n, 2);
        assert_eq!(gmres(k.as_ref(), &mut z, 1e-10, 10, Par::Seq), Ok(0));
        assert!(z.col(0).iter().all(|v| v.norm() == 0.0));
        // a matrix GMRES cannot handle within 3 iterations: reported, rhs unchanged
        let b = Mat::<C64>::from_fn(n, 1, |i, _| C64::new(1.0 + i as f64, 0.0));
        let mut x = b.clone();
        let e = gmres(k.as_ref(), &mut x, 1e-14, 3, Par::Seq).unwrap_err();
        assert_eq!(e.iterations, 3);
        assert_eq!(x, b);
    }
}
