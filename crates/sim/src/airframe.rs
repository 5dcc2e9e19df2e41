//! The airframe: where the rotors sit, which way they push and spin, and the
//! effectiveness matrix that follows from it.
//!
//! Symbols (body frame FRD: x forward, y right, z down): rotor i sits at
//! r_i (m) and pushes along the unit axis a_i (up is (0, 0, −1)); its thrust
//! coefficient c_T,i is the b of eq. 5 (N per (rad/s)²) and its moment ratio
//! k_M,i the k/b of eqs. 5–6 (m: reaction torque over thrust), positive for
//! a rotor turning counter-clockwise seen from above, as PX4's
//! `CA_ROTORn_KM`. With ω_i² the rotor speed squared:
//!
//! | quantity | equation |
//! |---|---|
//! | thrust | F_i = c_T,i·ω_i²·a_i |
//! | moment | M_i = c_T,i·ω_i²·(r_i × a_i) − c_T,i·k_M,i·ω_i²·a_i |
//! | effectiveness | [τ; F] = E·ω², E (6×N), column i = [c_T,i·(r_i × a_i) − c_T,i·k_M,i·a_i; c_T,i·a_i] |
//!
//! Rows of E: roll, pitch, yaw moment (N·m per rad²/s²), thrust x, y, z (N per
//! rad²/s²) — PX4's control_allocator convention (`ActuatorEffectivenessRotors`:
//! the axis is normalised first, the moment is c_T·(r × a) − c_T·k_M·a).
//! [`effectiveness`] is a pure function of the geometry.
//!
//! ## `[airframe]` in a scenario
//! Either a named layout:
//! ```toml
//! [airframe]
//! layout = "hexa-x"           # see Layout
//! arm_m = 0.275               # rotor centre to centre of mass
//! thrust_coeff_n_s2 = 2.8625e-7   # optional, default [vehicle].thrust_coeff_n_s2
//! moment_ratio_m = 1.5445e-3      # optional, > 0, default k/b of [vehicle]; the layout sets the sign
//! ```
//! or an explicit list (at most [`MAX_ROTORS`]):
//! ```toml
//! [[airframe.rotor]]
//! position_m = [0.238, 0.1375, 0.0]
//! axis = [0.0, 0.0, -1.0]         # optional, default up; normalised
//! thrust_coeff_n_s2 = 2.8625e-7   # optional, default [vehicle].thrust_coeff_n_s2
//! moment_ratio_m = 1.5445e-3      # sign = spin (+ counter-clockwise seen from above)
//! ```
//! Without `[airframe]` the vehicle is the paper's hexarotor of eq. 9, and the
//! plant keeps eq. 9's own arithmetic, so that every paper scenario keeps its
//! numbers bit for bit; `layout = "paper-hexa"` is the same geometry through
//! the matrix (equal to eq. 9 to the last bit or two, see the tests).
//!
//! ## Layouts
//! Arm angles are measured from the x-axis towards the y-axis (clockwise seen
//! from above); `+` is counter-clockwise spin (k_M > 0), `−` clockwise. The
//! rotor numbering of the PX4 frames is PX4's (its airframe files and mixer
//! geometries), so that a layout and PX4's parameters of the same frame give
//! the same matrix.
//!
//! | layout | rotors 1…N: arm angle (deg) and spin |
//! |---|---|
//! | `paper-hexa` | 30+, 90−, 150+, −150−, −90+, −30− (eq. 9: rotor 1 at x = d·√3/2, y = d/2) |
//! | `hexa-x` | 90−, −90+, −30−, 150+, 30+, −150− |
//! | `hexa-plus` | 0−, 180+, −120−, 60+, −60+, 120− |
//! | `quad-x` | 45+, −135+, −45−, 135− |
//! | `quad-plus` | 90+, −90+, 0−, 180− |
//! | `octa-x` | 22.5−, −157.5−, 67.5+, 157.5+, −22.5+, −112.5+, −67.5−, 112.5− |
//! | `octa-plus` | 0−, 180−, 45+, 135+, −45+, −135+, −90−, 90− |
//! | `coax-hexa` | three coaxial pairs on arms at 0, 120, −120: odd rotors the upper (−), even the lower (+) |
//! | `y6` | three coaxial pairs on arms at 60, 180, −60: odd rotors the upper (−), even the lower (+) |
//!
//! The two rotors of a coaxial pair share one position: with vertical thrust
//! the hub height does not enter E (r × a has no term in r_z when a ∥ z), and
//! the loss of the lower rotor in the upper one's wake is not modelled.

use hexadob_control::mixer::ROTORS;
use hexadob_control::mixer::{rank_test, MAX_CONDITION_NUMBER, RANK_TOLERANCE};
use hexadob_control::RotorGeometry;
use hexadob_design::error::Num;
use nalgebra::{Matrix4xX, Matrix6xX, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{require_positive, SimError};
use crate::vehicle::VehicleParams;

/// Most rotors an airframe may have (PX4 allows 12 too).
pub const MAX_ROTORS: usize = 12;

/// Most distance of a rotor from the centre of mass, m (PX4's parameter range is ±100 m).
pub const MAX_POSITION_M: f64 = 100.0;

/// √3/2 (the x of a rotor at ±30° per unit arm).
const SQRT3_2: f64 = 0.866_025_403_784_438_6;

/// A named rotor layout of `[airframe]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    /// The paper's hexarotor of eq. 9 (rotor 1 at x = d·√3/2, y = d/2).
    PaperHexa,
    /// Hexarotor X (PX4 numbering).
    HexaX,
    /// Hexarotor + (PX4 numbering).
    HexaPlus,
    /// Quadrotor X (PX4 numbering).
    QuadX,
    /// Quadrotor + (PX4 numbering).
    QuadPlus,
    /// Octorotor X (PX4 numbering).
    OctaX,
    /// Octorotor + (PX4 numbering).
    OctaPlus,
    /// Coaxial hexarotor: three coaxial pairs, one arm forward.
    CoaxHexa,
    /// Y6: three coaxial pairs, two arms forward and one aft.
    Y6,
}

impl Layout {
    /// Every layout.
    pub const ALL: [Layout; 9] = [
        Layout::PaperHexa,
        Layout::HexaX,
        Layout::HexaPlus,
        Layout::QuadX,
        Layout::QuadPlus,
        Layout::OctaX,
        Layout::OctaPlus,
        Layout::CoaxHexa,
        Layout::Y6,
    ];

    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            Layout::PaperHexa => "paper-hexa",
            Layout::HexaX => "hexa-x",
            Layout::HexaPlus => "hexa-plus",
            Layout::QuadX => "quad-x",
            Layout::QuadPlus => "quad-plus",
            Layout::OctaX => "octa-x",
            Layout::OctaPlus => "octa-plus",
            Layout::CoaxHexa => "coax-hexa",
            Layout::Y6 => "y6",
        }
    }

    /// Rotor positions per unit arm, (x, y), and spins (+1 counter-clockwise), rotor 1 first.
    pub fn unit_rotors(self) -> Vec<([f64; 2], f64)> {
        // Arm angle in degrees → unit position, exact at multiples of 30° and 45°.
        fn at(deg: f64) -> [f64; 2] {
            // (cos, sin) of the first-quadrant angles whose values are exact
            // or correctly rounded constants.
            let exact = |d: f64| -> Option<(f64, f64)> {
                let r = std::f64::consts::FRAC_1_SQRT_2;
                [
                    (0.0, (1.0, 0.0)),
                    (30.0, (SQRT3_2, 0.5)),
                    (45.0, (r, r)),
                    (60.0, (0.5, SQRT3_2)),
                    (90.0, (0.0, 1.0)),
                ]
                .iter()
                .find(|(a, _)| *a == d)
                .map(|(_, cs)| *cs)
            };
            // Reduce to the first quadrant by symmetry, without comparisons:
            // a = 90 − |90 − |deg|| is |deg| up to 90° and 180 − |deg| beyond
            // (exact for these angles); x changes sign beyond 90° (at exactly
            // 90° x is 0 either way), y takes the sign of the angle.
            let sx = (90.0 - deg.abs()).signum();
            let a = 90.0 - (90.0 - deg.abs()).abs();
            let sy = deg.signum();
            let (c, s) = exact(a).unwrap_or_else(|| {
                let (s, c) = a.to_radians().sin_cos();
                (c, s)
            });
            [sx * c, sy * s]
        }
        let spun = |pairs: &[(f64, f64)]| -> Vec<([f64; 2], f64)> {
            pairs.iter().map(|&(deg, spin)| (at(deg), spin)).collect()
        };
        const P: f64 = 1.0;
        const N: f64 = -1.0;
        match self {
            Layout::PaperHexa => spun(&[
                (30.0, P),
                (90.0, N),
                (150.0, P),
                (-150.0, N),
                (-90.0, P),
                (-30.0, N),
            ]),
            Layout::HexaX => spun(&[
                (90.0, N),
                (-90.0, P),
                (-30.0, N),
                (150.0, P),
                (30.0, P),
                (-150.0, N),
            ]),
            Layout::HexaPlus => spun(&[
                (0.0, N),
                (180.0, P),
                (-120.0, N),
                (60.0, P),
                (-60.0, P),
                (120.0, N),
            ]),
            Layout::QuadX => spun(&[(45.0, P), (-135.0, P), (-45.0, N), (135.0, N)]),
            Layout::QuadPlus => spun(&[(90.0, P), (-90.0, P), (0.0, N), (180.0, N)]),
            Layout::OctaX => spun(&[
                (22.5, N),
                (-157.5, N),
                (67.5, P),
                (157.5, P),
                (-22.5, P),
                (-112.5, P),
                (-67.5, N),
                (112.5, N),
            ]),
            Layout::OctaPlus => spun(&[
                (0.0, N),
                (180.0, N),
                (45.0, P),
                (135.0, P),
                (-45.0, P),
                (-135.0, P),
                (-90.0, N),
                (90.0, N),
            ]),
            Layout::CoaxHexa => spun(&[
                (0.0, N),
                (0.0, P),
                (120.0, N),
                (120.0, P),
                (-120.0, N),
                (-120.0, P),
            ]),
            Layout::Y6 => spun(&[
                (60.0, N),
                (60.0, P),
                (180.0, N),
                (180.0, P),
                (-60.0, N),
                (-60.0, P),
            ]),
        }
    }
}

fn up() -> [f64; 3] {
    [0.0, 0.0, -1.0]
}

/// One `[[airframe.rotor]]` entry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorSpec {
    /// r_i, body frame (x forward, y right, z down), m.
    #[serde(deserialize_with = "crate::toml_input::airframe_rotor_position_m")]
    pub position_m: [f64; 3],
    /// a_i, the thrust direction (normalised before use; default up, (0, 0, −1)).
    #[serde(
        default = "up",
        deserialize_with = "crate::toml_input::airframe_rotor_axis"
    )]
    pub axis: [f64; 3],
    /// c_T,i, N per (rad/s)² (default: `[vehicle].thrust_coeff_n_s2`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thrust_coeff_n_s2: Option<f64>,
    /// k_M,i = reaction torque / thrust, m; its sign is the spin (+ counter-clockwise seen from above).
    pub moment_ratio_m: f64,
}

/// `[airframe]`: a named layout or an explicit rotor list. See the module documentation.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AirframeSettings {
    /// A named layout (excludes `rotor`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layout: Option<Layout>,
    /// Arm length of the layout, m (required with `layout`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm_m: Option<f64>,
    /// c_T of every rotor of the layout, N per (rad/s)² (default `[vehicle].thrust_coeff_n_s2`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thrust_coeff_n_s2: Option<f64>,
    /// |k_M| of every rotor of the layout, m (default `[vehicle]` k/b); the layout gives the signs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moment_ratio_m: Option<f64>,
    /// An explicit rotor list (excludes `layout`), rotor 1 first.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rotor: Vec<RotorSpec>,
}

/// One rotor, resolved: the geometry [`effectiveness`] reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotor {
    /// r_i, body frame, m.
    pub position_m: Vector3<f64>,
    /// a_i, unit length.
    pub axis: Vector3<f64>,
    /// c_T,i, N per (rad/s)².
    pub thrust_coeff_n_s2: f64,
    /// k_M,i, m (sign = spin).
    pub moment_ratio_m: f64,
}

impl Rotor {
    /// This rotor of the "true" vehicle: position × `arm`, c_T × `thrust_coeff`,
    /// k_M × `torque_coeff`/`thrust_coeff` (so that c_T·k_M, the k of eq. 6, scales by `torque_coeff`).
    pub fn scaled(&self, arm: f64, thrust_coeff: f64, torque_coeff: f64) -> Rotor {
        Rotor {
            position_m: self.position_m * arm,
            axis: self.axis,
            thrust_coeff_n_s2: self.thrust_coeff_n_s2 * thrust_coeff,
            moment_ratio_m: self.moment_ratio_m * (torque_coeff / thrust_coeff),
        }
    }
}

/// The effectiveness matrix E (6×N) of the rotors: column i =
/// [c_T,i·(r_i × a_i) − c_T,i·k_M,i·a_i; c_T,i·a_i] (PX4's convention), rows
/// roll, pitch, yaw moment (N·m per rad²/s²) and thrust x, y, z (N per rad²/s²).
///
/// The axes are used as given: [`AirframeSettings::rotors`] normalises them.
pub fn effectiveness(rotors: &[Rotor]) -> Matrix6xX<f64> {
    let mut e = Matrix6xX::zeros(rotors.len());
    for (i, r) in rotors.iter().enumerate() {
        let ct = r.thrust_coeff_n_s2;
        let moment = r.position_m.cross(&r.axis) * ct - r.axis * (ct * r.moment_ratio_m);
        let thrust = r.axis * ct;
        for j in 0..3 {
            e[(j, i)] = moment[j];
            e[(j + 3, i)] = thrust[j];
        }
    }
    e
}

fn require_finite_at(field: &str, v: &[f64; 3]) -> Result<(), SimError> {
    for (j, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(SimError::invalid(
                format!("{field}[{j}]"),
                format!("must be finite, got {}", Num(*x)),
            ));
        }
    }
    Ok(())
}

impl AirframeSettings {
    /// Number of rotors (0 if neither a layout nor a list is given).
    pub fn rotor_count(&self) -> usize {
        match self.layout {
            Some(layout) => layout.unit_rotors().len(),
            None => self.rotor.len(),
        }
    }

    /// Checks the section; errors name `airframe.<field>` and the reason.
    pub fn validate(&self) -> Result<(), SimError> {
        let positive_opt = |field: &str, v: Option<f64>| match v {
            Some(x) => require_positive(field, x),
            None => Ok(()),
        };
        match self.layout {
            Some(_) => {
                if !self.rotor.is_empty() {
                    return Err(SimError::invalid(
                        "airframe.rotor",
                        "cannot be given with airframe.layout: use a layout or a rotor list",
                    ));
                }
                let Some(arm) = self.arm_m else {
                    return Err(SimError::invalid(
                        "airframe.arm_m",
                        "is required with airframe.layout (rotor centre to centre of mass, m)",
                    ));
                };
                require_positive("airframe.arm_m", arm)?;
                if arm > MAX_POSITION_M {
                    return Err(SimError::invalid(
                        "airframe.arm_m",
                        format!("must be at most {MAX_POSITION_M} m, got {}", Num(arm)),
                    ));
                }
                positive_opt("airframe.thrust_coeff_n_s2", self.thrust_coeff_n_s2)?;
                positive_opt("airframe.moment_ratio_m", self.moment_ratio_m)?;
            }
            None => {
                for (field, given) in [
                    ("airframe.arm_m", self.arm_m.is_some()),
                    (
                        "airframe.thrust_coeff_n_s2",
                        self.thrust_coeff_n_s2.is_some(),
                    ),
                    ("airframe.moment_ratio_m", self.moment_ratio_m.is_some()),
                ] {
                    if given {
                        return Err(SimError::invalid(
                            field,
                            "belongs to a layout: without airframe.layout each \
                             [[airframe.rotor]] gives its own",
                        ));
                    }
                }
                if self.rotor.is_empty() {
                    return Err(SimError::invalid(
                        "airframe",
                        "needs a layout (airframe.layout) or a rotor list ([[airframe.rotor]])",
                    ));
                }
                if self.rotor.len() > MAX_ROTORS {
                    return Err(SimError::invalid(
                        "airframe.rotor",
                        format!(
                            "lists {} rotors, more than the {MAX_ROTORS} an airframe may have",
                            self.rotor.len()
                        ),
                    ));
                }
                for (i, r) in self.rotor.iter().enumerate() {
                    let at = |f: &str| format!("airframe.rotor[{i}].{f}");
                    require_finite_at(&at("position_m"), &r.position_m)?;
                    let norm = Vector3::from(r.position_m).norm();
                    if norm > MAX_POSITION_M {
                        return Err(SimError::invalid(
                            at("position_m"),
                            format!(
                                "is {} m from the centre of mass, more than {MAX_POSITION_M} m",
                                Num(norm)
                            ),
                        ));
                    }
                    require_finite_at(&at("axis"), &r.axis)?;
                    let len = Vector3::from(r.axis).norm();
                    if len <= 1e-6 {
                        return Err(SimError::invalid(
                            at("axis"),
                            format!(
                                "must be a direction (length > 1e-6), got length {}",
                                Num(len)
                            ),
                        ));
                    }
                    positive_opt(&at("thrust_coeff_n_s2"), r.thrust_coeff_n_s2)?;
                    if !r.moment_ratio_m.is_finite() || r.moment_ratio_m.abs() > 1.0 {
                        return Err(SimError::invalid(
                            at("moment_ratio_m"),
                            format!(
                                "must be finite with |k_M| <= 1 m (PX4's range), got {}",
                                Num(r.moment_ratio_m)
                            ),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// The rotors, rotor 1 first, with the `[vehicle]`'s b and k/b where the
    /// section gives none; axes normalised. Call after [`AirframeSettings::validate`].
    pub fn rotors(&self, vehicle: &VehicleParams) -> Vec<Rotor> {
        let b = vehicle.thrust_coeff_n_s2;
        let k_m = vehicle.torque_coeff_nm_s2 / vehicle.thrust_coeff_n_s2;
        match self.layout {
            Some(layout) => {
                let arm = self.arm_m.unwrap_or(vehicle.arm_m);
                let ct = self.thrust_coeff_n_s2.unwrap_or(b);
                let km = self.moment_ratio_m.unwrap_or(k_m);
                layout_rotors(layout, arm, ct, km)
            }
            None => self
                .rotor
                .iter()
                .map(|r| {
                    let a = Vector3::from(r.axis);
                    let len = a.norm();
                    Rotor {
                        position_m: Vector3::from(r.position_m),
                        axis: if len == 1.0 { a } else { a / len },
                        thrust_coeff_n_s2: r.thrust_coeff_n_s2.unwrap_or(b),
                        moment_ratio_m: r.moment_ratio_m,
                    }
                })
                .collect(),
        }
    }
}

/// The rotors of `layout` with arm `arm_m`, every c_T = `thrust_coeff_n_s2`
/// and |k_M| = `moment_ratio_m` (the layout's spins give the signs), thrust up.
pub fn layout_rotors(
    layout: Layout,
    arm_m: f64,
    thrust_coeff_n_s2: f64,
    moment_ratio_m: f64,
) -> Vec<Rotor> {
    layout
        .unit_rotors()
        .into_iter()
        .map(|([x, y], spin)| Rotor {
            position_m: Vector3::new(arm_m * x, arm_m * y, 0.0),
            axis: Vector3::new(0.0, 0.0, -1.0),
            thrust_coeff_n_s2,
            moment_ratio_m: spin * moment_ratio_m,
        })
        .collect()
}

/// The paper's hexarotor of eq. 9 for `vehicle` (its d, b and k/b) as rotors.
pub fn paper_hexa(vehicle: &VehicleParams) -> Vec<Rotor> {
    layout_rotors(
        Layout::PaperHexa,
        vehicle.arm_m,
        vehicle.thrust_coeff_n_s2,
        vehicle.torque_coeff_nm_s2 / vehicle.thrust_coeff_n_s2,
    )
}

/// Body moments (roll, pitch, yaw), N·m, of rotor speeds squared `omega_sq_rad2_s2`
/// (rad²/s², rotor 1 first) through E's moment rows: τ = Σ_i E[0..3, i]·ω_i².
pub fn rotor_moments_b_nm(e: &Matrix6xX<f64>, omega_sq_rad2_s2: &[f64]) -> Vector3<f64> {
    let mut tau = Vector3::zeros();
    for (i, &w2) in omega_sq_rad2_s2.iter().enumerate().take(e.ncols()) {
        tau[0] += e[(0, i)] * w2;
        tau[1] += e[(1, i)] * w2;
        tau[2] += e[(2, i)] * w2;
    }
    tau
}

/// The rotor counts the simulator flies (the flight code's mixer takes any
/// 4 to 12; each count the simulator runs is one more build of its loop).
pub const FLOWN_ROTOR_COUNTS: [usize; 3] = [4, 6, 8];

/// The flight controller's mixer matrix M (4×N, eqs. 8 and 10) of an
/// airframe: its effectiveness E ([`effectiveness`]) normalised by the nominal
/// `vehicle` so that J⁻¹·τ = V·u with V of eq. 11 from the vehicle's d, b, k:
///
/// ```text
/// M_0i = −E[5, i]/b    (u_T = Σ ω² for rotors pushing up with the nominal b)
/// M_1i =  E[0, i]/(d·b),  M_2i = E[1, i]/(d·b),  M_3i = E[2, i]/k
/// ```
///
/// For the paper's hexarotor this is eq. 10 (to rounding). Refuses an airframe
/// whose rotor count the simulator does not fly ([`FLOWN_ROTOR_COUNTS`]) and
/// one whose M is not of full rank in thrust, roll, pitch and yaw, with the
/// rank and the condition number in the message (the test of
/// `hexadob_control::mixer::rank_test`: singular values of M with unit rows,
/// rank below [`RANK_TOLERANCE`]·σ₁, condition number at most
/// [`MAX_CONDITION_NUMBER`]).
pub fn flight_mixer_effectiveness(
    settings: &AirframeSettings,
    vehicle: &VehicleParams,
) -> Result<Matrix4xX<f64>, SimError> {
    let rotors = settings.rotors(vehicle);
    let n = rotors.len();
    if !FLOWN_ROTOR_COUNTS.contains(&n) {
        return Err(SimError::invalid(
            "airframe",
            format!(
                "has {n} rotors: the simulator flies airframes of 4, 6 or 8 rotors (the flight                  code's mixer takes 4 to 12)"
            ),
        ));
    }
    let e = effectiveness(&rotors);
    let b = vehicle.thrust_coeff_n_s2;
    let db = vehicle.arm_m * b;
    let k = vehicle.torque_coeff_nm_s2;
    let mut m = Matrix4xX::zeros(n);
    for i in 0..n {
        m[(0, i)] = -e[(5, i)] / b;
        m[(1, i)] = e[(0, i)] / db;
        m[(2, i)] = e[(1, i)] / db;
        m[(3, i)] = e[(2, i)] / k;
    }
    let test = match n {
        4 => rank_test(&nalgebra::SMatrix::<f64, 4, 4>::from_column_slice(
            m.as_slice(),
        )),
        6 => rank_test(&nalgebra::SMatrix::<f64, 4, 6>::from_column_slice(
            m.as_slice(),
        )),
        _ => rank_test(&nalgebra::SMatrix::<f64, 4, 8>::from_column_slice(
            m.as_slice(),
        )),
    };
    if !test.is_full() {
        return Err(SimError::invalid(
            "airframe",
            format!(
                "cannot produce thrust, roll, pitch and yaw independently: its mixer matrix has                  rank {} of 4 and condition number {} (rows scaled to unit norm; the flight                  controller needs rank 4, singular values above {} of the largest, and a                  condition number of at most {})",
                test.rank,
                Num(test.condition_number),
                Num(RANK_TOLERANCE),
                Num(MAX_CONDITION_NUMBER)
            ),
        ));
    }
    Ok(m)
}

/// Relative tolerance of the checks of [`flight_mixer_geometry`]: 0.1 %, so
/// that coefficients written to four significant digits (as data sheets and
/// the paper's Table 1 give them) match the `[vehicle]`'s; the mixer then
/// uses the nominal ±1 spins and unit collective row, and the plant the
/// airframe's own numbers — a model error of at most that size.
pub const MIXER_MATCH_TOLERANCE: f64 = 1e-3;

/// The flight controller's mixer geometry (eq. 10's M as a [`RotorGeometry`])
/// of six rotors — the six-rotor parametrisation of slice 1, kept for
/// comparison; the simulator flies [`flight_mixer_effectiveness`] — normalised by the nominal `vehicle` so that V·M·ω² = J⁻¹·τ:
/// rotor i's roll and pitch levers are E[0, i]/(d·b) = ρ_i·sin α_i and
/// E[1, i]/(d·b) = ρ_i·cos α_i, its spin s_i = E[2, i]/k, with V of eq. 11
/// from the vehicle's d, b, k.
///
/// The mixer of `hexadob-control` has six rotors, a collective row of ones
/// (eq. 8: u_T = Σ ω², so every rotor pushes straight up with the vehicle's
/// b) and spins of ±1 (every reaction torque is ±k): an airframe that differs
/// from that beyond [`MIXER_MATCH_TOLERANCE`] is refused, naming the rotor and
/// the field.
pub fn flight_mixer_geometry(
    settings: &AirframeSettings,
    vehicle: &VehicleParams,
) -> Result<RotorGeometry<f64>, SimError> {
    let rotors = settings.rotors(vehicle);
    let field = |i: usize, name: &str| match settings.layout {
        Some(_) => format!("airframe.{name}"),
        None => format!("airframe.rotor[{i}].{name}"),
    };
    if rotors.len() != ROTORS {
        return Err(SimError::invalid(
            "airframe",
            format!(
                "has {} rotors: the flight controller's mixer supports {ROTORS} rotors; \
                 N-rotor allocation is not built yet",
                rotors.len()
            ),
        ));
    }
    let b = vehicle.thrust_coeff_n_s2;
    let k = vehicle.torque_coeff_nm_s2;
    let db = vehicle.arm_m * b;
    let e = effectiveness(&rotors);
    let close = |x: f64, target: f64| (x - target).abs() <= MIXER_MATCH_TOLERANCE * target.abs();
    let mut g = RotorGeometry {
        angle_rad: [0.0; ROTORS],
        arm_ratio: [0.0; ROTORS],
        spin: [0.0; ROTORS],
    };
    for (i, r) in rotors.iter().enumerate() {
        if !(r.axis[0].abs() <= MIXER_MATCH_TOLERANCE
            && r.axis[1].abs() <= MIXER_MATCH_TOLERANCE
            && close(r.axis[2], -1.0))
        {
            return Err(SimError::invalid(
                field(i, "axis"),
                format!(
                    "of rotor {} is ({}, {}, {}): the flight controller's mixer (eq. 10) needs \
                     every rotor to push straight up, (0, 0, -1)",
                    i + 1,
                    Num(r.axis[0]),
                    Num(r.axis[1]),
                    Num(r.axis[2])
                ),
            ));
        }
        if !close(r.thrust_coeff_n_s2, b) {
            return Err(SimError::invalid(
                field(i, "thrust_coeff_n_s2"),
                format!(
                    "of rotor {} is {} N s^2: the flight controller's mixer (eq. 8, u_T = sum of \
                     omega^2) needs every rotor's thrust coefficient to equal \
                     vehicle.thrust_coeff_n_s2 = {}",
                    i + 1,
                    Num(r.thrust_coeff_n_s2),
                    Num(b)
                ),
            ));
        }
        let spin = e[(2, i)] / k;
        if !(close(spin, 1.0) || close(spin, -1.0)) {
            return Err(SimError::invalid(
                field(i, "moment_ratio_m"),
                format!(
                    "of rotor {} gives a reaction torque c_T*k_M = {} N m s^2: the flight \
                     controller's mixer (eq. 9's yaw row) needs +-vehicle.torque_coeff_nm_s2 = \
                     +-{}, i.e. |moment_ratio_m| = k/b = {} m",
                    i + 1,
                    Num(e[(2, i)]),
                    Num(k),
                    Num(k / b)
                ),
            ));
        }
        let (roll, pitch) = (e[(0, i)] / db, e[(1, i)] / db);
        let arm_ratio = roll.hypot(pitch);
        if arm_ratio <= MIXER_MATCH_TOLERANCE {
            return Err(SimError::invalid(
                field(i, "position_m"),
                format!(
                    "puts rotor {} on the vertical through the centre of mass: it has no roll \
                     or pitch lever, which the flight controller's mixer (eq. 10) needs",
                    i + 1
                ),
            ));
        }
        g.angle_rad[i] = roll.atan2(pitch);
        g.arm_ratio[i] = arm_ratio;
        g.spin[i] = spin.signum();
    }
    Ok(g)
}
