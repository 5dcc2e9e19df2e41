//! Fallback real Schur decomposition: Francis double-shift QR with exceptional shifts.
//!
//! nalgebra's Schur decomposition (used first, see [`crate::linalg::real_schur`]) has no
//! exceptional shifts and stalls on matrices with many equal eigenvalues (c·I plus a
//! nilpotent part, as random sparse test systems and integrator chains produce). This is the
//! small-matrix QR algorithm of LAPACK's DLAHQR (K. Braman, R. Byers, R. Mathias, and the
//! deflation criterion of M. Ahues, F. Tisseur), applied to nalgebra's Hessenberg form, with
//! 2×2 blocks standardised as in DLANV2 (real eigenvalue pairs split, complex pairs with
//! equal diagonal). It returns A = U·T·Uᵀ with T upper quasi-triangular.

use nalgebra::{DMatrix, Hessenberg};

/// Householder reflector (DLARFG): for (alpha, x), returns (beta, tau, v) with
/// (I − tau·[1; v]·[1; v]ᵀ)·[alpha; x] = [beta; 0].
fn householder(alpha: f64, x: &[f64]) -> (f64, f64, [f64; 2]) {
    let xnorm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut v = [0.0; 2];
    if xnorm == 0.0 {
        return (alpha, 0.0, v);
    }
    let beta = -alpha.signum() * alpha.hypot(xnorm);
    let beta = if beta == 0.0 { -xnorm } else { beta };
    let tau = (beta - alpha) / beta;
    let scale = 1.0 / (alpha - beta);
    for (vi, xi) in v.iter_mut().zip(x) {
        *vi = xi * scale;
    }
    (beta, tau, v)
}

/// Standardises the 2×2 block [[a, b], [c, d]] (DLANV2): returns the rotation (cs, sn)
/// and the new entries.
fn standardise_2x2(mut a: f64, mut b: f64, mut c: f64, mut d: f64) -> (f64, f64, [f64; 4]) {
    let eps = f64::EPSILON;
    let (mut cs, mut sn);
    if c == 0.0 {
        cs = 1.0;
        sn = 0.0;
    } else if b == 0.0 {
        cs = 0.0;
        sn = 1.0;
        std::mem::swap(&mut a, &mut d);
        b = -c;
        c = 0.0;
    } else if a - d == 0.0 && b.signum() != c.signum() {
        cs = 1.0;
        sn = 0.0;
    } else {
        let temp = a - d;
        let mut p = 0.5 * temp;
        let bcmax = b.abs().max(c.abs());
        let bcmis = b.abs().min(c.abs()) * b.signum() * c.signum();
        let scale = p.abs().max(bcmax);
        let mut z = p / scale * p + bcmax / scale * bcmis;
        if z >= 4.0 * eps {
            // Real eigenvalues: make the block upper triangular.
            z = p + p.signum() * scale.sqrt() * z.sqrt();
            a = d + z;
            d -= bcmax / z * bcmis;
            let tau = c.hypot(z);
            cs = z / tau;
            sn = c / tau;
            b -= c;
            c = 0.0;
        } else {
            // Complex or nearly equal real eigenvalues: equalise the diagonal.
            let sigma = b + c;
            let tau = sigma.hypot(temp);
            cs = (0.5 * (1.0 + sigma.abs() / tau)).sqrt();
            sn = -(p / (tau * cs)) * sigma.signum();
            let aa = a * cs + b * sn;
            let bb = -a * sn + b * cs;
            let cc = c * cs + d * sn;
            let dd = -c * sn + d * cs;
            a = aa * cs + cc * sn;
            b = bb * cs + dd * sn;
            c = -aa * sn + cc * cs;
            d = -bb * sn + dd * cs;
            let temp = 0.5 * (a + d);
            a = temp;
            d = temp;
            if c != 0.0 {
                if b != 0.0 {
                    if b.signum() == c.signum() {
                        // Real eigenvalues after all.
                        let sab = b.abs().sqrt();
                        let sac = c.abs().sqrt();
                        p = (sab * sac).copysign(c);
                        let tau = 1.0 / (b + c).abs().sqrt();
                        a = temp + p;
                        d = temp - p;
                        b -= c;
                        c = 0.0;
                        let cs1 = sab * tau;
                        let sn1 = sac * tau;
                        let t = cs * cs1 - sn * sn1;
                        sn = cs * sn1 + sn * cs1;
                        cs = t;
                    }
                } else {
                    b = -c;
                    c = 0.0;
                    let t = cs;
                    cs = -sn;
                    sn = t;
                }
            }
        }
    }
    (cs, sn, [a, b, c, d])
}

/// Real Schur form by Hessenberg reduction and Francis double-shift QR. None if the
/// iteration limit (30·max(10, n) sweeps per eigenvalue block, as DLAHQR) is exceeded.
pub(crate) fn francis_schur(a: &DMatrix<f64>) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
    let n = a.nrows();
    if n == 0 {
        return Some((DMatrix::zeros(0, 0), DMatrix::zeros(0, 0)));
    }
    let (mut z, mut h) = Hessenberg::new(a.clone()).unpack();
    for j in 0..n {
        for i in (j + 2)..n {
            h[(i, j)] = 0.0;
        }
    }
    if n == 1 {
        return Some((z, h));
    }
    let ulp = f64::EPSILON;
    let smlnum = f64::MIN_POSITIVE * (n as f64 / ulp);
    let itmax = 30 * n.max(10);
    let kexsh = 10;
    let mut kdefl = 0usize;
    let mut i = n - 1; // active block is rows/cols l..=i
    loop {
        let mut l = 0usize;
        let mut converged = false;
        for _its in 0..=itmax {
            // Look for a single small subdiagonal element.
            let mut k = i;
            while k > l {
                let hk = h[(k, k - 1)].abs();
                if hk <= smlnum {
                    break;
                }
                let mut tst = h[(k - 1, k - 1)].abs() + h[(k, k)].abs();
                if tst == 0.0 {
                    if k >= l + 2 {
                        tst += h[(k - 1, k - 2)].abs();
                    }
                    if k < n - 1 {
                        tst += h[(k + 1, k)].abs();
                    }
                }
                if hk <= ulp * tst {
                    let ab = hk.max(h[(k - 1, k)].abs());
                    let ba = hk.min(h[(k - 1, k)].abs());
                    let aa = h[(k, k)].abs().max((h[(k - 1, k - 1)] - h[(k, k)]).abs());
                    let bb = h[(k, k)].abs().min((h[(k - 1, k - 1)] - h[(k, k)]).abs());
                    let s = aa + ab;
                    if ba * (ab / s) <= smlnum.max(ulp * (bb * (aa / s))) {
                        break;
                    }
                }
                k -= 1;
            }
            l = k;
            if l > 0 {
                h[(l, l - 1)] = 0.0;
            }
            if l + 1 >= i {
                converged = true;
                break;
            }
            kdefl += 1;
            // Shifts.
            let (h11, h12, h21, h22);
            if kdefl % (2 * kexsh) == 0 {
                let s = h[(i, i - 1)].abs() + h[(i - 1, i - 2)].abs();
                h11 = 0.75 * s + h[(i, i)];
                h12 = -0.4375 * s;
                h21 = s;
                h22 = h11;
            } else if kdefl % kexsh == 0 {
                let s = h[(l + 1, l)].abs() + h[(l + 2, l + 1)].abs();
                h11 = 0.75 * s + h[(l, l)];
                h12 = -0.4375 * s;
                h21 = s;
                h22 = h11;
            } else {
                h11 = h[(i - 1, i - 1)];
                h21 = h[(i, i - 1)];
                h12 = h[(i - 1, i)];
                h22 = h[(i, i)];
            }
            let s = h11.abs() + h12.abs() + h21.abs() + h22.abs();
            let (rt1r, rt1i, rt2r, rt2i);
            if s == 0.0 {
                rt1r = 0.0;
                rt1i = 0.0;
                rt2r = 0.0;
                rt2i = 0.0;
            } else {
                let (h11, h12, h21, h22) = (h11 / s, h12 / s, h21 / s, h22 / s);
                let tr = (h11 + h22) / 2.0;
                let det = (h11 - tr) * (h22 - tr) - h12 * h21;
                let rtdisc = det.abs().sqrt();
                if det >= 0.0 {
                    rt1r = tr * s;
                    rt2r = rt1r;
                    rt1i = rtdisc * s;
                    rt2i = -rt1i;
                } else {
                    let r1 = tr + rtdisc;
                    let r2 = tr - rtdisc;
                    let r = if (r1 - h22).abs() <= (r2 - h22).abs() {
                        r1 * s
                    } else {
                        r2 * s
                    };
                    rt1r = r;
                    rt2r = r;
                    rt1i = 0.0;
                    rt2i = 0.0;
                }
            }
            // Look for two consecutive small subdiagonal elements.
            let mut m = i - 2;
            let mut v = [0.0f64; 3];
            loop {
                let h21s = h[(m + 1, m)];
                let s = (h[(m, m)] - rt2r).abs() + rt2i.abs() + h21s.abs();
                let h21s = h21s / s;
                v[0] = h21s * h[(m, m + 1)] + (h[(m, m)] - rt1r) * ((h[(m, m)] - rt2r) / s)
                    - rt1i * (rt2i / s);
                v[1] = h21s * (h[(m, m)] + h[(m + 1, m + 1)] - rt1r - rt2r);
                v[2] = h21s * h[(m + 2, m + 1)];
                let s = v[0].abs() + v[1].abs() + v[2].abs();
                if s > 0.0 {
                    v[0] /= s;
                    v[1] /= s;
                    v[2] /= s;
                }
                if m == l {
                    break;
                }
                let h00 = h[(m, m - 1)].abs() * (v[1].abs() + v[2].abs());
                let h11 = v[0].abs()
                    * (h[(m - 1, m - 1)].abs() + h[(m, m)].abs() + h[(m + 1, m + 1)].abs());
                if h00 <= ulp * h11 {
                    break;
                }
                m -= 1;
            }
            // Double-shift QR step on rows/columns m..=i.
            for k in m..i {
                let nr = 3.min(i - k + 1);
                if k > m {
                    for (j, vj) in v.iter_mut().enumerate().take(nr) {
                        *vj = h[(k + j, k - 1)];
                    }
                }
                let (beta, t1, vv) = householder(v[0], &v[1..nr]);
                if k > m {
                    h[(k, k - 1)] = beta;
                    h[(k + 1, k - 1)] = 0.0;
                    if k + 2 <= i {
                        h[(k + 2, k - 1)] = 0.0;
                    }
                } else if m > l {
                    h[(k, k - 1)] *= 1.0 - t1;
                }
                let v2 = vv[0];
                let t2 = t1 * v2;
                if nr == 3 {
                    let v3 = vv[1];
                    let t3 = t1 * v3;
                    for j in k..n {
                        let sum = h[(k, j)] + v2 * h[(k + 1, j)] + v3 * h[(k + 2, j)];
                        h[(k, j)] -= sum * t1;
                        h[(k + 1, j)] -= sum * t2;
                        h[(k + 2, j)] -= sum * t3;
                    }
                    for j in 0..=(k + 3).min(i) {
                        let sum = h[(j, k)] + v2 * h[(j, k + 1)] + v3 * h[(j, k + 2)];
                        h[(j, k)] -= sum * t1;
                        h[(j, k + 1)] -= sum * t2;
                        h[(j, k + 2)] -= sum * t3;
                    }
                    for j in 0..n {
                        let sum = z[(j, k)] + v2 * z[(j, k + 1)] + v3 * z[(j, k + 2)];
                        z[(j, k)] -= sum * t1;
                        z[(j, k + 1)] -= sum * t2;
                        z[(j, k + 2)] -= sum * t3;
                    }
                } else if nr == 2 {
                    for j in k..n {
                        let sum = h[(k, j)] + v2 * h[(k + 1, j)];
                        h[(k, j)] -= sum * t1;
                        h[(k + 1, j)] -= sum * t2;
                    }
                    for j in 0..=i {
                        let sum = h[(j, k)] + v2 * h[(j, k + 1)];
                        h[(j, k)] -= sum * t1;
                        h[(j, k + 1)] -= sum * t2;
                    }
                    for j in 0..n {
                        let sum = z[(j, k)] + v2 * z[(j, k + 1)];
                        z[(j, k)] -= sum * t1;
                        z[(j, k + 1)] -= sum * t2;
                    }
                }
            }
        }
        if !converged {
            return None;
        }
        if l + 1 == i {
            // 2×2 block at (i−1, i): standardise and apply the rotation.
            let (cs, sn, [a11, a12, a21, a22]) =
                standardise_2x2(h[(i - 1, i - 1)], h[(i - 1, i)], h[(i, i - 1)], h[(i, i)]);
            h[(i - 1, i - 1)] = a11;
            h[(i - 1, i)] = a12;
            h[(i, i - 1)] = a21;
            h[(i, i)] = a22;
            for j in (i + 1)..n {
                let (x, y) = (h[(i - 1, j)], h[(i, j)]);
                h[(i - 1, j)] = cs * x + sn * y;
                h[(i, j)] = cs * y - sn * x;
            }
            for j in 0..(i - 1) {
                let (x, y) = (h[(j, i - 1)], h[(j, i)]);
                h[(j, i - 1)] = cs * x + sn * y;
                h[(j, i)] = cs * y - sn * x;
            }
            for j in 0..n {
                let (x, y) = (z[(j, i - 1)], z[(j, i)]);
                z[(j, i - 1)] = cs * x + sn * y;
                z[(j, i)] = cs * y - sn * x;
            }
        }
        kdefl = 0;
        if l == 0 {
            break;
        }
        i = l - 1;
        if i == 0 {
            break;
        }
    }
    Some((z, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(a: &DMatrix<f64>) {
        let n = a.nrows();
        let (u, t) = francis_schur(a).expect("converges");
        let back = (&u * &t * u.transpose() - a).norm() / a.norm().max(1.0);
        let orth = (u.transpose() * &u - DMatrix::<f64>::identity(n, n)).norm();
        assert!(back < 1e-13, "backward error {back:e}");
        assert!(orth < 1e-13, "orthogonality {orth:e}");
        for j in 0..n {
            for i in (j + 2)..n {
                assert_eq!(t[(i, j)], 0.0);
            }
        }
        for i in 0..n.saturating_sub(2) {
            assert!(
                t[(i + 1, i)] == 0.0 || t[(i + 2, i + 1)] == 0.0,
                "adjacent 2×2 blocks overlap"
            );
        }
        // 2×2 blocks hold complex pairs only, with equal diagonal.
        for i in 0..n.saturating_sub(1) {
            if t[(i + 1, i)] != 0.0 {
                assert!(t[(i, i + 1)] * t[(i + 1, i)] < 0.0);
                assert!((t[(i, i)] - t[(i + 1, i + 1)]).abs() <= 1e-14 * t[(i, i)].abs().max(1.0));
            }
        }
    }

    #[test]
    fn random_dense_matrices() {
        let mut seed = 5u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for n in [2, 3, 7, 20, 31] {
            let a = DMatrix::from_fn(n, n, |_, _| rnd());
            check(&a);
        }
    }

    #[test]
    fn equal_eigenvalues_with_a_nilpotent_part() {
        // c·I plus a sparse strictly lower part and one dense row: nalgebra stalls here.
        let n = 19;
        let mut a = DMatrix::from_diagonal_element(n, n, -0.7549834435270749);
        a[(14, 0)] = -0.43735958776123995;
        a[(14, 1)] = 0.5437723755894285;
        a[(14, 12)] = -0.6596362803931551;
        for j in 0..n {
            a[(17, j)] = ((j * 7 % 11) as f64 - 5.0) / 5.0;
        }
        a[(17, 17)] = -161.96492658350624;
        a[(17, 18)] = 0.9048192256477333;
        check(&a);
        let chain = DMatrix::from_fn(12, 12, |i, j| if j == i + 1 { 1.0 } else { 0.0 });
        check(&chain);
        check(&(DMatrix::<f64>::identity(6, 6) * 3.0));
    }

    #[test]
    fn cyclic_permutation() {
        let n = 6;
        let p = DMatrix::from_fn(n, n, |i, j| if (j + 1) % n == i { 1.0 } else { 0.0 });
        check(&p);
    }
}
