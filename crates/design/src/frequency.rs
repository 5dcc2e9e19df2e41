//! Frequency responses for section 4: the observer filter G(jω) of eq. 29 and the
//! disturbance-to-attitude-error map Δ → x₁ of eqs. 25 and 30,
//!
//! - with the observer: x₁ = C₁·(jωI − A_H)⁻¹·B·(I − G(jω))·Δ,
//! - without it:        x₁ = C₁·(jωI − A_H)⁻¹·B·Δ,
//!
//! C₁ = [I 0 0] (the attitude error block of x, section 3). Evaluated on the
//! Parlett–Reinsch balanced realisation by complex LU; magnitudes are plain (|H|) or in dB,
//! phases in degrees, unwrapped along the frequency grid.

use nalgebra::{Complex, DMatrix, Matrix3, SMatrix, Vector3};

use crate::balance;
use crate::error::DesignError;
use crate::system::{self, StateSpace};

/// `n` frequencies spaced logarithmically from `lo_rad_s` to `hi_rad_s` (rad/s).
pub fn log_grid(lo_rad_s: f64, hi_rad_s: f64, n: usize) -> Result<Vec<f64>, DesignError> {
    if !(lo_rad_s.is_finite() && lo_rad_s > 0.0 && hi_rad_s.is_finite() && hi_rad_s > lo_rad_s) {
        return Err(DesignError::InvalidParameter {
            name: "frequency range".into(),
            value: format!("[{lo_rad_s}, {hi_rad_s}]"),
            reason: "needs 0 < lo < hi, both finite",
        });
    }
    if n < 2 {
        return Err(DesignError::InvalidParameter {
            name: "n".into(),
            value: n.to_string(),
            reason: "a grid needs at least two points",
        });
    }
    let (a, b) = (lo_rad_s.ln(), hi_rad_s.ln());
    Ok((0..n)
        .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
        .collect())
}

/// Eq. 29 per axis: G(jω) = g²/(jω + g)².
pub fn observer_filter_response(g_rad_s: f64, omega_rad_s: f64) -> Complex<f64> {
    let d = Complex::new(g_rad_s, omega_rad_s);
    Complex::new(g_rad_s * g_rad_s, 0.0) / (d * d)
}

/// Magnitude and phase of one transfer value: (|H|, arg H in degrees).
pub fn magnitude_phase_deg(h: Complex<f64>) -> (f64, f64) {
    (h.norm(), h.arg().to_degrees())
}

/// A frequency response: one complex matrix (outputs × inputs) per frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyResponse {
    /// Frequencies, rad/s.
    pub omega: Vec<f64>,
    /// H(jω) at each frequency.
    pub values: Vec<DMatrix<Complex<f64>>>,
}

impl FrequencyResponse {
    fn entry(&self, output: usize, input: usize) -> impl Iterator<Item = Complex<f64>> + '_ {
        self.values.iter().map(move |h| {
            if output < h.nrows() && input < h.ncols() {
                h[(output, input)]
            } else {
                Complex::new(f64::NAN, f64::NAN)
            }
        })
    }

    /// |H_oi(jω)| over the grid (NaN for an out-of-range index).
    pub fn magnitude(&self, output: usize, input: usize) -> Vec<f64> {
        self.entry(output, input).map(|h| h.norm()).collect()
    }

    /// 20·log₁₀|H_oi(jω)| over the grid.
    pub fn magnitude_db(&self, output: usize, input: usize) -> Vec<f64> {
        self.entry(output, input)
            .map(|h| 20.0 * h.norm().log10())
            .collect()
    }

    /// arg H_oi(jω) in degrees, unwrapped along the grid (continuous, starting in
    /// (−180°, 180°]).
    pub fn phase_deg(&self, output: usize, input: usize) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::with_capacity(self.omega.len());
        for h in self.entry(output, input) {
            let mut p = h.arg().to_degrees();
            if let Some(&prev) = out.last() {
                // The whole turns between p and the previous value, removed at once (a loop
                // subtracting 360° would run for ever from an infinite `prev`).
                let turns = ((p - prev) / 360.0).round();
                if turns.is_finite() && turns != 0.0 {
                    p -= 360.0 * turns;
                }
            }
            out.push(p);
        }
        out
    }
}

fn check_grid(omega: &[f64]) -> Result<(), DesignError> {
    for (i, &w) in omega.iter().enumerate() {
        if !(w.is_finite() && w >= 0.0) {
            return Err(DesignError::InvalidParameter {
                name: format!("omega[{i}]"),
                value: crate::error::fmt_num(w),
                reason: "frequencies must be finite and non-negative (rad/s)",
            });
        }
    }
    Ok(())
}

/// H(jω) = C·(jωI − A)⁻¹·B + D over the grid, on the balanced realisation.
pub fn frequency_response(
    sys: &StateSpace,
    omega: &[f64],
) -> Result<FrequencyResponse, DesignError> {
    check_grid(omega)?;
    let d = balance::parlett_reinsch(&sys.a, 100);
    let dinv = d.map(|x| 1.0 / x);
    let ones_m = nalgebra::DVector::from_element(sys.inputs(), 1.0);
    let ones_p = nalgebra::DVector::from_element(sys.outputs(), 1.0);
    let balanced = StateSpace {
        a: balance::similarity(&sys.a, &d),
        b: balance::scale_rows_cols(&sys.b, &dinv, &ones_m),
        c: balance::scale_rows_cols(&sys.c, &ones_p, &d),
        d: sys.d.clone(),
    };
    let values = omega
        .iter()
        .map(|&w| balanced.transfer_at(Complex::new(0.0, w)))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(FrequencyResponse {
        omega: omega.to_vec(),
        values,
    })
}

/// G(jω) of eq. 29 over the grid, as 3×3 diagonal matrices.
pub fn observer_filter_frequency_response(
    g: &Vector3<f64>,
    omega: &[f64],
) -> Result<FrequencyResponse, DesignError> {
    system::check_bandwidths(g.as_slice())?;
    check_grid(omega)?;
    let values = omega
        .iter()
        .map(|&w| {
            DMatrix::from_fn(3, 3, |i, j| {
                if i == j {
                    observer_filter_response(g[i], w)
                } else {
                    Complex::new(0.0, 0.0)
                }
            })
        })
        .collect();
    Ok(FrequencyResponse {
        omega: omega.to_vec(),
        values,
    })
}

fn to_dynamic(a_h: &SMatrix<f64, 9, 9>, b: &SMatrix<f64, 9, 3>) -> (DMatrix<f64>, DMatrix<f64>) {
    (
        DMatrix::from_column_slice(9, 9, a_h.as_slice()),
        DMatrix::from_column_slice(9, 3, b.as_slice()),
    )
}

/// The map Δ → x₁ (3×3) over the grid, with the observer (`g = Some`) or without (`None`).
pub fn disturbance_to_error_response(
    a_h: &SMatrix<f64, 9, 9>,
    b: &SMatrix<f64, 9, 3>,
    g: Option<&Vector3<f64>>,
    omega: &[f64],
) -> Result<FrequencyResponse, DesignError> {
    let (a, bd) = to_dynamic(a_h, b);
    let full = system::disturbance_loop(&a, &bd, g.map(|v| v.as_slice()))?;
    // Keep the outputs x₁ only.
    let sys = StateSpace {
        c: full.c.rows(0, 3).into_owned(),
        d: full.d.rows(0, 3).into_owned(),
        ..full
    };
    frequency_response(&sys, omega)
}

/// The map Δ → x₁ at one frequency (3×3): C₁·(jωI − A_H)⁻¹·B·(I − G(jω)) with the observer,
/// C₁·(jωI − A_H)⁻¹·B without (`g = None`).
pub fn disturbance_to_error(
    a_h: &SMatrix<f64, 9, 9>,
    b: &SMatrix<f64, 9, 3>,
    g: Option<&Vector3<f64>>,
    omega_rad_s: f64,
) -> Result<Matrix3<Complex<f64>>, DesignError> {
    let r = disturbance_to_error_response(a_h, b, g, &[omega_rad_s])?;
    let h = &r.values[0];
    Ok(Matrix3::from_fn(|i, j| h[(i, j)]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filter_matches_eq29() {
        for (g, w) in [(1.0, 1.2), (5.0, 0.5), (2.0, 10.0)] {
            let (mag, ph) = magnitude_phase_deg(observer_filter_response(g, w));
            assert!((mag - g * g / (w * w + g * g)).abs() < 1e-14);
            assert!((ph + 2.0 * (w / g).atan().to_degrees()).abs() < 1e-10);
        }
    }

    #[test]
    fn log_grid_spans_and_rejects() {
        let grid = log_grid(0.01, 100.0, 5).expect("grid");
        assert!((grid[0] - 0.01).abs() < 1e-15 && (grid[4] - 100.0).abs() < 1e-10);
        assert!((grid[2] - 1.0).abs() < 1e-12);
        assert!(log_grid(1.0, 0.5, 4).is_err());
        assert!(log_grid(1.0, 2.0, 1).is_err());
    }

    #[test]
    fn phase_is_unwrapped_through_minus_180() {
        // g²/(jω + g)² goes from 0° to −180°; far past g it approaches −180° from above, and
        // a third-order lag passes −180° and is continued below it.
        let omega = log_grid(0.01, 1000.0, 200).expect("grid");
        let sys = StateSpace::new(
            DMatrix::from_row_slice(3, 3, &[-1.0, 0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 1.0, -1.0]),
            DMatrix::from_row_slice(3, 1, &[1.0, 0.0, 0.0]),
            DMatrix::from_row_slice(1, 3, &[0.0, 0.0, 1.0]),
            DMatrix::zeros(1, 1),
        )
        .expect("system");
        let r = frequency_response(&sys, &omega).expect("response");
        let ph = r.phase_deg(0, 0);
        assert!(ph.windows(2).all(|w| w[1] <= w[0] + 1e-9));
        assert!((ph[199] + 270.0).abs() < 1.0, "{}", ph[199]);
    }
}
