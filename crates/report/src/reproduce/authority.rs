//! What six real rotors could give: the paper runs fly ideal actuators
//! (J⁻¹τ = V·u, any u), and the literal design commands inputs no rotor set
//! can produce. This section puts the largest |u_ψ| of each paper run beside
//! the yaw authority of six rotors with the speed limits of the tuned
//! presets' `[actuators]`.
//!
//! Yaw (eq. 9): τ_ψ = k·Σ ±ω_i² with three rotors spinning each way, and
//! V_ψ = k/J_zz (eq. 11), so u_ψ = τ_ψ/(J_zz·V_ψ) = Σ ±ω_i². Carrying the
//! hover thrust fixes Σ ω_i² = m·g/b; with ω_i² in [ω_min², ω_max²] the
//! largest |u_ψ| puts three rotors at a = min(ω_max², m·g/(3b) − ω_min²) and
//! three at m·g/(3b) − a: |u_ψ| ≤ 6a − m·g/b.

use super::content::{s, ReportInput};
use crate::Document;
use hexadob_sim::scenario::ActuatorModel;
use hexadob_sim::Scenario;
use hexadob_study::campaign::Half;
use hexadob_study::claims::{num, Outcome};

/// The largest |u_ψ| (rad²/s²) six rotors with speeds in
/// `[w_min, w_max]` rad/s give while their thrusts sum to m·g (`total_sq` =
/// m·g/b, the sum of the ω_i²); None if they cannot carry m·g at all.
pub fn yaw_authority_rad2_s2(total_sq: f64, w_min: f64, w_max: f64) -> Option<f64> {
    let (lo, hi) = (w_min * w_min, w_max * w_max);
    if !(6.0 * lo <= total_sq && total_sq <= 6.0 * hi) {
        return None;
    }
    let a = hi.min(total_sq / 3.0 - lo);
    Some(6.0 * a - total_sq)
}

/// The section, for the paper half, when the tuned presets give rotor limits.
pub(super) fn authority_section(doc: &mut Document, input: &ReportInput<'_>) {
    let Ok(tuned) = hexadob_study::presets::find("tuned-case3-hover").and_then(|p| p.scenario())
    else {
        return;
    };
    let a = &tuned.actuators;
    if a.model != ActuatorModel::Rotors {
        return;
    }
    let rows: Vec<Vec<String>> = input
        .runs
        .iter()
        .filter(|r| r.half == Half::Paper)
        .filter(|r| r.facts.scenario.actuators.model == ActuatorModel::Ideal)
        .filter_map(|r| {
            let Outcome::Completed { metrics, .. } = &r.facts.outcome else {
                return None;
            };
            let limit = yaw_limit(&r.facts.scenario, a.speed_min_rad_s, a.speed_max_rad_s)?;
            let u = metrics.axes.as_array()[2].max_abs_u;
            Some(vec![
                format!("`{}`", r.facts.name),
                num(u),
                num(limit),
                num(u / limit),
                s(if u > limit {
                    "beyond what six rotors can give"
                } else {
                    "within reach"
                }),
            ])
        })
        .collect();
    if rows.is_empty() {
        return;
    }
    doc.heading(
        2,
        "Paper design: inputs beyond what six real rotors give",
        "paper-rotor-authority",
    );
    doc.para(format!(
        "The paper runs use ideal actuators (J⁻¹τ = V·u for any u). Six rotors with the speed range of the tuned presets, {}–{} rad/s, carrying the hover thrust m·g give at most |u_ψ| = 6a − m·g/b with a = min(ω_max², m·g/(3b) − ω_min²) (eq. 9: u_ψ = Σ ±ω_i², three rotors spinning each way). Runs whose largest |u_ψ| exceeds that ask for something no real hexarotor of this size delivers.",
        num(a.speed_min_rad_s),
        num(a.speed_max_rad_s)
    ));
    doc.table(
        vec![
            s("run"),
            s("max |u_ψ| [rad²/s²]"),
            s("six rotors give at most [rad²/s²]"),
            s("ratio"),
            s("physically"),
        ],
        rows,
    );
}

/// The yaw authority for the vehicle of `sc` (its m, g and b: Table 1 for
/// the paper runs) with rotor limits `w_min`, `w_max`.
fn yaw_limit(sc: &Scenario, w_min: f64, w_max: f64) -> Option<f64> {
    let v = &sc.vehicle;
    let total_sq = v.mass_kg * v.gravity_m_s2 / v.thrust_coeff_n_s2;
    yaw_authority_rad2_s2(total_sq, w_min, w_max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yaw_authority_of_six_rotors() {
        // Table 1: m·g/b = 1.52·9.81/2.8625e-7 = 5.2092e7 (ω_h ≈ 2946 rad/s).
        let total = 1.52 * 9.81 / 2.8625e-7;
        // ω in [1000, 4170]: a = min(4170², total/3 − 1000²) = total/3 − 1e6,
        // so |u_ψ| ≤ total − 6e6.
        let u = yaw_authority_rad2_s2(total, 1000.0, 4170.0).unwrap();
        assert!((u - (total - 6.0e6)).abs() < 1e-6 * total, "{u}");
        assert!((u - 4.609e7).abs() < 0.001e7, "{u}");
        // Without a lower limit the upper one binds: 6·ω_max² − total.
        let u = yaw_authority_rad2_s2(total, 0.0, 3000.0).unwrap();
        assert!((u - (6.0 * 9.0e6 - total)).abs() < 1e-6 * total, "{u}");
        // Rotors that cannot carry m·g.
        assert_eq!(yaw_authority_rad2_s2(total, 0.0, 2000.0), None);
        assert_eq!(yaw_authority_rad2_s2(total, 3500.0, 4000.0), None);
    }
}
