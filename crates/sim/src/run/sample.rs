//! One recorded sample of a closed-loop run (a row of `timeseries.csv`) and
//! the names of its columns: the 22 leading values, then one speed per
//! modelled rotor (N of them, up to the flight code's
//! [`hexadob_control::mixer::MAX_ROTORS`]).

use hexadob_control::mixer::MAX_ROTORS;

/// One recorded controller sample (one row of `timeseries.csv`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t_s: f64,
    /// True attitude η (eq. 1), deg.
    pub eta_deg: [f64; 3],
    /// Reference r, deg.
    pub ref_deg: [f64; 3],
    /// True tracking error η − r, deg.
    pub err_deg: [f64; 3],
    /// u = u_LQR + u_dist (eq. 18), rad²/s².
    pub u: [f64; 3],
    /// Δ̂ = −u_dist (eq. 30), rad²/s².
    pub delta_hat: [f64; 3],
    /// True total disturbance Δ (eq. 26), rad²/s².
    pub delta: [f64; 3],
    /// External disturbance w(t) (rad²/s² for `input`, N·m for `torque`).
    pub w: [f64; 3],
    /// Rotor speeds, rad/s: one per modelled rotor (none with ideal actuation).
    pub rotor_speed_rad_s: RotorSpeeds,
}

/// Names of the leading columns of `timeseries.csv`, in order.
pub const TIMESERIES_COLUMNS: [&str; 22] = [
    "t_s",
    "phi_deg",
    "theta_deg",
    "psi_deg",
    "ref_phi_deg",
    "ref_theta_deg",
    "ref_psi_deg",
    "err_phi_deg",
    "err_theta_deg",
    "err_psi_deg",
    "u_phi",
    "u_theta",
    "u_psi",
    "dhat_phi",
    "dhat_theta",
    "dhat_psi",
    "delta_phi",
    "delta_theta",
    "delta_psi",
    "w_phi",
    "w_theta",
    "w_psi",
];

/// Names of the rotor-speed columns: the first N follow when N rotors are
/// modelled.
pub const ROTOR_COLUMNS: [&str; MAX_ROTORS] = [
    "omega1_rad_s",
    "omega2_rad_s",
    "omega3_rad_s",
    "omega4_rad_s",
    "omega5_rad_s",
    "omega6_rad_s",
    "omega7_rad_s",
    "omega8_rad_s",
    "omega9_rad_s",
    "omega10_rad_s",
    "omega11_rad_s",
    "omega12_rad_s",
];

impl Sample {
    /// The 22 leading values, in the order of [`TIMESERIES_COLUMNS`].
    pub fn leading_values(&self) -> [f64; 22] {
        let mut v = [0.0; 22];
        v[0] = self.t_s;
        let groups = [
            &self.eta_deg,
            &self.ref_deg,
            &self.err_deg,
            &self.u,
            &self.delta_hat,
            &self.delta,
            &self.w,
        ];
        for (g, values) in groups.iter().enumerate() {
            v[1 + 3 * g..4 + 3 * g].copy_from_slice(&values[..]);
        }
        v
    }
}

/// The speeds of the N modelled rotors of one sample, rad/s (N = 0 with ideal
/// actuation): a fixed array, so that a [`Sample`] stays `Copy`; it reads as
/// the slice of its N speeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorSpeeds {
    speeds: [f64; MAX_ROTORS],
    count: usize,
}

impl RotorSpeeds {
    /// No rotor modelled.
    pub const NONE: Self = Self {
        speeds: [0.0; MAX_ROTORS],
        count: 0,
    };

    /// The speeds of `speeds` (at most [`MAX_ROTORS`] are kept).
    pub fn from_slice(speeds: &[f64]) -> Self {
        let count = speeds.len().min(MAX_ROTORS);
        let mut out = Self::NONE;
        out.speeds[..count].copy_from_slice(&speeds[..count]);
        out.count = count;
        out
    }

    /// The N speeds, rad/s.
    pub fn as_slice(&self) -> &[f64] {
        &self.speeds[..self.count]
    }
}

impl Default for RotorSpeeds {
    fn default() -> Self {
        Self::NONE
    }
}

impl std::ops::Deref for RotorSpeeds {
    type Target = [f64];

    fn deref(&self) -> &[f64] {
        self.as_slice()
    }
}

impl<const N: usize> From<[f64; N]> for RotorSpeeds {
    fn from(speeds: [f64; N]) -> Self {
        Self::from_slice(&speeds)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotor_speeds_read_as_their_n_values() {
        assert!(RotorSpeeds::NONE.is_empty());
        let s = RotorSpeeds::from([1.0, 2.0, 3.0, 4.0]);
        assert_eq!(&s[..], &[1.0, 2.0, 3.0, 4.0]);
        let eight: Vec<f64> = (1..=8).map(f64::from).collect();
        assert_eq!(RotorSpeeds::from_slice(&eight).as_slice(), &eight[..]);
        let many = [7.0; 20];
        assert_eq!(RotorSpeeds::from_slice(&many).len(), MAX_ROTORS);
    }
}
