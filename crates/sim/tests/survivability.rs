//! Single-failure survivability by the available control authority index:
//! a quad-X against its closed form, the alternating hexarotor (PNPNPN)
//! losing full control after any single failure, PPNNPN keeping it for some.

use hexadob_sim::airframe::{layout_rotors, Layout, Rotor};
use hexadob_sim::survivability::{layout_table, survivability};
use hexadob_sim::vehicle::VehicleParams;
use nalgebra::Vector3;

const W_MAX: f64 = 4170.0;

#[test]
fn an_intact_quad_x_has_the_hand_computed_index() {
    // Quad-X, arm d, rotors at ±45°, ±135° (a = d/√2 in x and y), ω² ∈ [0,
    // ω_max²]: B's rows (thrust, −c_T·y, c_T·x, c_T·k_M·s) are orthogonal and
    // B is square, so Ω is a parallelepiped whose facets hold one rotor at a
    // limit; the hover point (all rotors at mg/4) is at mg/‖row j of B⁻¹‖
    // from the lower facets, and ‖row j of B⁻¹‖ = √(1 + 2/a² + 1/k_M²) /
    // (4·c_T·ω_max²) for every j. So ρ = min(mg, 4·c_T·ω_max² − mg) /
    // √(1 + 4/d² + 1/k_M²).
    let v = VehicleParams::table1();
    let k_m = v.torque_coeff_nm_s2 / v.thrust_coeff_n_s2;
    let rotors = layout_rotors(Layout::QuadX, v.arm_m, v.thrust_coeff_n_s2, k_m);
    let s = survivability("quad-x", &rotors, &v, 0.0, W_MAX).unwrap();
    let mg = v.mass_kg * v.gravity_m_s2;
    let top = 4.0 * v.thrust_coeff_n_s2 * W_MAX * W_MAX;
    let want = mg.min(top - mg) / (1.0 + 4.0 / v.arm_m.powi(2) + 1.0 / k_m.powi(2)).sqrt();
    assert!(want > 0.0);
    assert!(
        (s.intact.acai_with_yaw - want).abs() < 1e-12 * want,
        "{} vs {want}",
        s.intact.acai_with_yaw
    );
    // A quad loses full control with any rotor (three inputs, four axes).
    assert!(s.single_failures.iter().all(|a| a.acai_with_yaw <= 0.0));
}

/// A hexarotor with arms at 0°, 60°, …, 300° (around the circle) and spins `spins`.
fn hexa(spins: [f64; 6], v: &VehicleParams) -> Vec<Rotor> {
    let k_m = v.torque_coeff_nm_s2 / v.thrust_coeff_n_s2;
    (0..6)
        .map(|i| {
            let a = (60.0 * i as f64).to_radians();
            Rotor {
                position_m: Vector3::new(a.cos(), a.sin(), 0.0) * v.arm_m,
                axis: Vector3::new(0.0, 0.0, -1.0),
                thrust_coeff_n_s2: v.thrust_coeff_n_s2,
                moment_ratio_m: spins[i] * k_m,
            }
        })
        .collect()
}

#[test]
fn pnpnpn_loses_full_control_after_any_single_failure_and_ppnnpn_keeps_it_for_some() {
    let v = VehicleParams::table1();
    for w_min in [0.0, 1000.0] {
        let alternating = survivability(
            "pnpnpn",
            &hexa([1.0, -1.0, 1.0, -1.0, 1.0, -1.0], &v),
            &v,
            w_min,
            W_MAX,
        )
        .unwrap();
        assert!(alternating.intact.acai_with_yaw > 0.0);
        for a in &alternating.single_failures {
            assert!(a.acai_with_yaw <= 0.0, "{a:?}");
            assert!(a.acai_without_yaw > 0.0, "{a:?}");
        }
        let ppnnpn = survivability(
            "ppnnpn",
            &hexa([1.0, 1.0, -1.0, -1.0, 1.0, -1.0], &v),
            &v,
            w_min,
            W_MAX,
        )
        .unwrap();
        assert!(ppnnpn.intact.acai_with_yaw > 0.0);
        let kept = ppnnpn
            .single_failures
            .iter()
            .filter(|a| a.acai_with_yaw > 0.0)
            .count();
        assert!(kept > 0 && kept < 6, "{:?}", ppnnpn.single_failures);
    }
    // The named alternating layouts agree (with ω_min = 0 the literature's
    // ρ = 0 exactly: the hover point on the boundary).
    let table = layout_table(&v, 0.0, W_MAX).unwrap();
    for s in &table {
        if ["hexa-x", "hexa-plus", "paper-hexa"].contains(&s.airframe.as_str()) {
            assert!(
                s.single_failures.iter().all(|a| a.acai_with_yaw == 0.0),
                "{s:?}"
            );
        }
    }
}
