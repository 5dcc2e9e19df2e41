//! Which single rotor failures an airframe survives: the available control
//! authority index ρ ([`hexadob_design::acai`], Du, Quan and Cai 2015) of the
//! hover point, intact and with each rotor stopped, with all four of thrust,
//! roll, pitch and yaw and with yaw dropped.
//!
//! B is built from the airframe's effectiveness E ([`crate::airframe::effectiveness`]):
//! rows thrust up (−E's thrust z), roll, pitch and yaw moment, N and N·m per
//! rad²/s²; each rotor's ω² within [ω_min², ω_max²] of `[actuators]`, a
//! stopped rotor at 0; the hover point G = (m·g, 0, 0, 0) of the nominal
//! `[vehicle]`. ρ > 0: hover is held with authority ρ (N or N·m, mixed as in
//! the paper) in every direction; ρ ≤ 0: the hover point is on or beyond the
//! boundary of what the rotors produce, so some direction of the controlled
//! quantities cannot be commanded at hover. For the hexarotors with
//! alternating spins (PNPNPN: hexa-x, hexa-plus, the paper's) every single
//! failure gives ρ < 0 with yaw, as the paper found with ω_min = 0 (ρ = 0;
//! a positive ω_min moves the hover point out of the set); with yaw dropped
//! hover is kept.

use crate::airframe::{effectiveness, layout_rotors, Layout, Rotor};
use crate::vehicle::VehicleParams;
use hexadob_design::acai::{acai, AcaiError};
use nalgebra::DMatrix;
use serde::Serialize;

/// ρ of one case, with all four axes and with yaw dropped.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Authority {
    /// The rotor stopped (1-based), `None` intact.
    pub failed_rotor: Option<usize>,
    /// ρ with thrust, roll, pitch and yaw.
    pub acai_with_yaw: f64,
    /// ρ with thrust, roll and pitch only.
    pub acai_without_yaw: f64,
}

impl Authority {
    /// Hover with full attitude control (ρ > 0 with yaw).
    pub fn survivable_with_yaw(&self) -> bool {
        self.acai_with_yaw > 0.0
    }

    /// Hover with roll and pitch control, yaw left to drift (ρ > 0 without yaw).
    pub fn survivable_without_yaw(&self) -> bool {
        self.acai_without_yaw > 0.0
    }
}

/// The survivability of one airframe: intact, then each rotor stopped in turn.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Survivability {
    /// The layout's name (or `"rotors"` for an explicit list).
    pub airframe: String,
    /// Intact.
    pub intact: Authority,
    /// Rotor i stopped, i = 1..N.
    pub single_failures: Vec<Authority>,
}

/// ρ of `rotors` with rotor `stopped` (0-based) at 0.
fn authority(
    rotors: &[Rotor],
    vehicle: &VehicleParams,
    speed_min_rad_s: f64,
    speed_max_rad_s: f64,
    stopped: Option<usize>,
) -> Result<Authority, AcaiError> {
    let e = effectiveness(rotors);
    let n = rotors.len();
    let b4 = DMatrix::from_fn(4, n, |r, c| match r {
        0 => -e[(5, c)],
        _ => e[(r - 1, c)],
    });
    let b3 = b4.rows(0, 3).into_owned();
    let mut lo = vec![speed_min_rad_s * speed_min_rad_s; n];
    let mut hi = vec![speed_max_rad_s * speed_max_rad_s; n];
    if let Some(i) = stopped {
        lo[i] = 0.0;
        hi[i] = 0.0;
    }
    let weight = vehicle.mass_kg * vehicle.gravity_m_s2;
    Ok(Authority {
        failed_rotor: stopped.map(|i| i + 1),
        acai_with_yaw: acai(&b4, &lo, &hi, &[weight, 0.0, 0.0, 0.0])?,
        acai_without_yaw: acai(&b3, &lo, &hi, &[weight, 0.0, 0.0])?,
    })
}

/// The survivability of `rotors` (see the module documentation).
pub fn survivability(
    name: &str,
    rotors: &[Rotor],
    vehicle: &VehicleParams,
    speed_min_rad_s: f64,
    speed_max_rad_s: f64,
) -> Result<Survivability, AcaiError> {
    let intact = authority(rotors, vehicle, speed_min_rad_s, speed_max_rad_s, None)?;
    let single_failures = (0..rotors.len())
        .map(|i| authority(rotors, vehicle, speed_min_rad_s, speed_max_rad_s, Some(i)))
        .collect::<Result<_, _>>()?;
    Ok(Survivability {
        airframe: name.to_owned(),
        intact,
        single_failures,
    })
}

/// The survivability of every named layout ([`Layout::ALL`]) with the arm,
/// coefficients and mass of `vehicle`.
pub fn layout_table(
    vehicle: &VehicleParams,
    speed_min_rad_s: f64,
    speed_max_rad_s: f64,
) -> Result<Vec<Survivability>, AcaiError> {
    Layout::ALL
        .iter()
        .map(|&layout| {
            let rotors = layout_rotors(
                layout,
                vehicle.arm_m,
                vehicle.thrust_coeff_n_s2,
                vehicle.torque_coeff_nm_s2 / vehicle.thrust_coeff_n_s2,
            );
            survivability(
                layout.name(),
                &rotors,
                vehicle,
                speed_min_rad_s,
                speed_max_rad_s,
            )
        })
        .collect()
}
