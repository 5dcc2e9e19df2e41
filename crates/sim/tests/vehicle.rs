//! Vehicle parameters (Table 1) and the rotor-to-torque map (eqs. 5–11).

use approx::assert_relative_eq;
use hexadob_control::mixer::effectiveness;
use hexadob_control::RotorGeometry;
use hexadob_sim::vehicle::{attitude_input_rad2_s2, VehicleParams, VehicleScales};
use hexadob_sim::SimError;
use nalgebra::Vector3;
use proptest::prelude::*;

/// Eq. 10 independently of this crate: rows 2–4 of the flight code's
/// effectiveness matrix, which it derives from the rotor angles of eq. 9
/// (its own tests hold it to eq. 10 written out).
fn eq10(w: &[f64; 6]) -> Vector3<f64> {
    let m = effectiveness(&RotorGeometry::<f64>::hexarotor_eq9());
    let v = m * nalgebra::SVector::<f64, 6>::from_column_slice(w);
    Vector3::new(v[1], v[2], v[3])
}

proptest! {
    #[test]
    fn eq9_torques_are_j_times_v_times_eq10_input(
        w in proptest::array::uniform6(0.0_f64..2.0e7),
        mass in 0.5_f64..2.0, arm in 0.5_f64..2.0, b in 0.5_f64..2.0, k in 0.5_f64..2.0,
        jx in 0.5_f64..2.0, jy in 0.5_f64..2.0, jz in 0.5_f64..2.0,
    ) {
        let v = VehicleParams::table1().scaled(&VehicleScales {
            mass, arm, thrust_coeff: b, torque_coeff: k, inertia: [jx, jy, jz],
        });
        let tau = v.rotor_torques_b_nm(&w);
        let j_inv = v.inertia().try_inverse();
        prop_assert!(j_inv.is_some());
        let lhs = j_inv.unwrap_or_default() * tau;
        let u = eq10(&w);
        let rhs = v.v_diag().component_mul(&u);
        // Relative to the size of the individual terms (cancellation in the sums).
        let scale = w.iter().sum::<f64>() * v.v_diag().max();
        prop_assert!((lhs - rhs).amax() <= 1e-13 * scale, "J⁻¹τ = {}, V u = {}", lhs, rhs);
        prop_assert!((attitude_input_rad2_s2(&w) - u).amax() <= 1e-13 * w.iter().sum::<f64>());
    }
}

#[test]
fn single_rotor_torques_follow_the_layout() {
    let v = VehicleParams::table1();
    let (d, b, k) = (v.arm_m, v.thrust_coeff_n_s2, v.torque_coeff_nm_s2);
    let s3 = 3.0_f64.sqrt();
    // Rotor i alone at ω² = 1: (roll lever, pitch lever, yaw sign) from eq. 9.
    let expected = [
        (-d / 2.0, d * s3 / 2.0, 1.0),
        (-d, 0.0, -1.0),
        (-d / 2.0, -d * s3 / 2.0, 1.0),
        (d / 2.0, -d * s3 / 2.0, -1.0),
        (d, 0.0, 1.0),
        (d / 2.0, d * s3 / 2.0, -1.0),
    ];
    for (i, &(roll, pitch, yaw)) in expected.iter().enumerate() {
        let mut w = [0.0; 6];
        w[i] = 1.0;
        let tau = v.rotor_torques_b_nm(&w);
        assert_relative_eq!(
            tau,
            Vector3::new(roll * b, pitch * b, yaw * k),
            epsilon = 1e-24
        );
    }
}

#[test]
fn table1_values_and_v_of_eq11() {
    let v = VehicleParams::default();
    assert_eq!(v, VehicleParams::table1());
    assert_eq!(v.mass_kg, 1.52);
    assert_eq!(v.inertia_kg_m2, [0.0358, 0.0357, 0.0728]);
    let vd = v.v_diag();
    assert_relative_eq!(vd.x, 0.275 * 2.8625e-7 / 0.0358, max_relative = 1e-15);
    assert_relative_eq!(vd.y, 0.275 * 2.8625e-7 / 0.0357, max_relative = 1e-15);
    assert_relative_eq!(vd.z, 4.4212e-10 / 0.0728, max_relative = 1e-15);
    // V^N ≈ diag(2.1989e-6, 2.2050e-6, 6.0731e-9).
    assert!((vd.x - 2.1989e-6).abs() < 1e-10);
    assert!((vd.y - 2.2050e-6).abs() < 1e-10);
    assert!((vd.z - 6.0731e-9).abs() < 1e-13);
}

#[test]
fn hover_speed_carries_the_weight_with_zero_torque() {
    let v = VehicleParams::table1();
    let w2 = v.hover_rotor_speed_sq_rad2_s2();
    assert_relative_eq!(w2, 1.52 * 9.81 / (6.0 * 2.8625e-7), max_relative = 1e-15);
    assert_relative_eq!(v.hover_rotor_speed_rad_s(), 2946.5, epsilon = 0.1);
    let all = [w2; 6];
    assert_relative_eq!(
        v.total_thrust_n(&all),
        v.mass_kg * v.gravity_m_s2,
        max_relative = 1e-14
    );
    assert!(v.rotor_torques_b_nm(&all).amax() < 1e-15);
}

#[test]
fn scaled_multiplies_each_parameter_but_not_gravity() {
    let n = VehicleParams::table1();
    let s = VehicleScales {
        mass: 1.1,
        arm: 0.9,
        thrust_coeff: 1.9,
        torque_coeff: 1.9,
        inertia: [1.2, 0.8, 1.5],
    };
    let t = n.scaled(&s);
    assert_eq!(t.gravity_m_s2, n.gravity_m_s2);
    assert_relative_eq!(t.mass_kg, 1.52 * 1.1);
    assert_relative_eq!(t.arm_m, 0.275 * 0.9);
    assert_relative_eq!(t.inertia_kg_m2[2], 0.0728 * 1.5);
    // V^Δ = 90 % of V^N ⇔ V = 1.9 V^N (PAPER-NOTES) when only b and k are scaled.
    let only_bk = VehicleScales {
        thrust_coeff: 1.9,
        torque_coeff: 1.9,
        ..VehicleScales::default()
    };
    assert_relative_eq!(
        n.scaled(&only_bk).v_diag(),
        n.v_diag() * 1.9,
        max_relative = 1e-15
    );
    assert_eq!(n.scaled(&VehicleScales::default()), n);
}

fn message(r: Result<(), SimError>) -> String {
    match r {
        Ok(()) => "ok".to_owned(),
        Err(e) => e.to_string(),
    }
}

#[test]
fn validation_errors_name_the_field_and_the_reason() {
    let mut v = VehicleParams::table1();
    assert_eq!(v.validate(), Ok(()));
    v.inertia_kg_m2[1] = -0.1;
    assert_eq!(
        message(v.validate()),
        "vehicle.inertia_kg_m2[1] must be positive and finite, got -0.1"
    );
    let mut v = VehicleParams::table1();
    v.mass_kg = f64::NAN;
    assert_eq!(
        v.validate(),
        Err(SimError::InvalidParameter {
            field: "vehicle.mass_kg".into(),
            reason: "must be positive and finite, got NaN".into()
        })
    );
    let mut v = VehicleParams::table1();
    v.torque_coeff_nm_s2 = 0.0;
    assert!(message(v.validate_at("nominal")).starts_with("nominal.torque_coeff_nm_s2 "));
    let mut v = VehicleParams::table1();
    v.arm_m = f64::INFINITY;
    assert!(message(v.validate()).starts_with("vehicle.arm_m "));
    let mut v = VehicleParams::table1();
    v.gravity_m_s2 = -9.81;
    assert!(message(v.validate()).starts_with("vehicle.gravity_m_s2 "));
    let mut v = VehicleParams::table1();
    v.thrust_coeff_n_s2 = 0.0;
    assert!(message(v.validate()).starts_with("vehicle.thrust_coeff_n_s2 "));

    assert_eq!(VehicleScales::default().validate(), Ok(()));
    let s = VehicleScales {
        inertia: [1.0, 1.0, 0.0],
        ..VehicleScales::default()
    };
    assert_eq!(
        message(s.validate()),
        "vehicle_scales.inertia[2] must be positive and finite, got 0"
    );
    let s = VehicleScales {
        mass: -1.0,
        ..VehicleScales::default()
    };
    assert!(message(s.validate()).starts_with("vehicle_scales.mass "));
}
