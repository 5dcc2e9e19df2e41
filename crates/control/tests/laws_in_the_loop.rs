//! The trajectory reference mode and the PID law in the closed loop, against
//! the linear stand-in plant η̈ = V·(u + w), with known answers:
//!
//! - a ramp r = ṙ₀·t followed from its start gives zero error and zero input
//!   (the law acts on x2 = W·Ω − ṙ, so ṙ must reach it);
//! - a sine trajectory on the nominal plant has the total disturbance
//!   Δ = −(V^N)⁻¹·r̈ exactly (eq. 26: trajectory mode feeds no r̈ forward),
//!   which the observer estimates with the error |1 − G(jω)|·|Δ| of eq. 29;
//! - the PID law with pole placement gives each nominal axis the triple pole
//!   of its design: from x1(0) = e₀ the error is e₀·(1 + ω_c·t − ω_c²·t²)·e^(−ω_c·t),
//!   and it commands exactly what u = −K·x does with its equivalent gain;
//! - `ObserverStart::Zero` from x1(0) = e₀, x2(0) = 0 under a constant
//!   disturbance w: whatever the law does, the observer's error obeys
//!   ż = y − g·z, ẏ = V^N·w − g·y (z = x1 − q2, y = x2 − g·x1 − q1), so
//!   Δ̂ = (g²/V^N)·z = (g²/V^N)·e₀·(1 − g·t)·e^(−g·t) + w·(1 − (1 + g·t)·e^(−g·t)):
//!   the kick g²·e₀/V^N, then convergence to w at the double pole −g; the
//!   bumpless start (z = y = 0) leaves only the second term.

mod common;

use common::{settings, v_nominal, LinearPlant};
use hexadob_control::{
    AttitudeController, ControllerSettings, FeedbackLaw, ObserverStart, PidGains, Reference,
};
use nalgebra::Vector3;

const H_S: f64 = 1e-3;

#[test]
fn a_ramp_trajectory_followed_from_its_start_needs_no_input() {
    let r_dot = Vector3::new(0.1, -0.05, 0.2);
    let mut c = AttitudeController::new(settings(true)).unwrap();
    let mut plant = LinearPlant::new(v_nominal());
    plant.eta_dot_rad_s = r_dot;
    for k in 0..5000 {
        let reference = Reference::Trajectory {
            r_rad: r_dot * (k as f64 * H_S),
            r_dot_rad_s: r_dot,
            u_t: 5.2e7,
        };
        let cmd = *c.step(&plant.measure(), &reference, H_S);
        assert_eq!(cmd.reference.r_ddot_rad_s2, Vector3::zeros());
        assert!(
            cmd.state.x1.amax() < 1e-12,
            "step {k}: x1 = {}",
            cmd.state.x1
        );
        assert!(
            cmd.state.x2.amax() < 1e-12,
            "step {k}: x2 = {}",
            cmd.state.x2
        );
        plant.step(&cmd.u_applied, &Vector3::zeros(), H_S);
    }
    assert!((plant.eta_rad - r_dot * 5.0).amax() < 1e-9);
}

#[test]
fn the_observer_estimates_the_trajectorys_acceleration() {
    let amplitude = Vector3::new(0.2, -0.15, 0.3);
    let omega: f64 = 2.0;
    let g = 40.0;
    // |1 − G(jω)| = ω·√(ω² + 4g²)/(ω² + g²) (eq. 29): 0.0998 here.
    let residual = omega * (omega * omega + 4.0 * g * g).sqrt() / (omega * omega + g * g);
    let mut c = AttitudeController::new(settings(true)).unwrap();
    let mut plant = LinearPlant::new(v_nominal());
    plant.eta_dot_rad_s = amplitude * omega;
    let (mut worst, mut size) = (Vector3::<f64>::zeros(), Vector3::<f64>::zeros());
    for k in 0..8000 {
        let t = k as f64 * H_S;
        let reference = Reference::Trajectory {
            r_rad: amplitude * (omega * t).sin(),
            r_dot_rad_s: amplitude * (omega * t).cos() * omega,
            u_t: 5.2e7,
        };
        let cmd = *c.step(&plant.measure(), &reference, H_S);
        // Eq. 26 with V = V^N: Δ = (V^N)⁻¹·(η̈ − r̈) − u = −(V^N)⁻¹·r̈.
        let r_ddot = -amplitude * (omega * omega * (omega * t).sin());
        let delta = -r_ddot.component_div(&v_nominal());
        if t >= 3.0 {
            for i in 0..3 {
                worst[i] = worst[i].max((cmd.delta_hat[i] - delta[i]).abs());
                size[i] = size[i].max(delta[i].abs());
            }
        }
        plant.step(&cmd.u_applied, &Vector3::zeros(), H_S);
    }
    println!(
        "|Δ̂ − Δ|/|Δ| = {:.4?}, |1 − G(jω)| = {residual:.4}",
        worst.component_div(&size)
    );
    for i in 0..3 {
        // The steady error of G(s) at ω, plus 10 % for the sampling of x1
        // and u (measured: 1.006, 1.006 and 0.906 times |1 − G(jω)|).
        assert!(
            worst[i] <= 1.1 * residual * size[i],
            "axis {i}: |Δ̂ − Δ| up to {} of |Δ| = {}, G(s) predicts {residual}",
            worst[i] / size[i],
            size[i]
        );
    }
}

fn pid_settings(bandwidth_rad_s: Vector3<f64>) -> ControllerSettings<f64> {
    let mut s = settings(false);
    s.law = FeedbackLaw::Pid(PidGains::pole_placement(&v_nominal(), &bandwidth_rad_s).unwrap());
    s.prefilter_time_constant_s = None;
    s
}

#[test]
fn pid_law_gives_the_triple_pole_of_its_design() {
    let bandwidth = Vector3::new(4.0, 5.0, 2.0);
    let e0 = Vector3::new(0.05, -0.03, 0.08);
    let pid = pid_settings(bandwidth);
    let mut lqr = pid;
    if let FeedbackLaw::Pid(g) = pid.law {
        lqr.law = FeedbackLaw::Lqr(g.to_gain_matrix());
    }
    let mut a = AttitudeController::new(pid).unwrap();
    let mut b = AttitudeController::new(lqr).unwrap();
    let mut plant = LinearPlant::new(v_nominal());
    plant.eta_rad = e0;
    let mut worst: f64 = 0.0;
    for k in 0..5000 {
        let t = k as f64 * H_S;
        let m = plant.measure();
        let reference = Reference::hold(Vector3::zeros(), 5.2e7);
        let cmd = *a.step(&m, &reference, H_S);
        assert_eq!(cmd.u, b.step(&m, &reference, H_S).u, "step {k}: PID ≠ −K·x");
        for i in 0..3 {
            let w = bandwidth[i];
            let exact = e0[i] * (1.0 + w * t - w * w * t * t) * (-w * t).exp();
            worst = worst.max((cmd.state.x1[i] - exact).abs() / e0[i].abs());
        }
        plant.step(&cmd.u_applied, &Vector3::zeros(), H_S);
    }
    println!("largest deviation from the continuous response: {worst:e} of e0");
    // Sampling at h delays the loop by about h (held input h/2, rectangle-rule
    // integral h/2): the response deviates from the continuous one by O(ω_c·h)
    // of e₀ (measured: 1.8·10⁻³, against ω_c·h = 5·10⁻³ on the fastest axis).
    let bound = bandwidth.max() * H_S;
    assert!(
        worst < bound,
        "largest deviation {worst:e} of e0, above ω_c·h = {bound:e}"
    );
}

/// Δ̂(t) of the observer started from (z, y) = (e₀, −g·e₀) (the zero start)
/// or (0, 0) (bumpless) under a constant w, for V = V^N (module doc).
fn estimate_from_start(zero_start: bool, e0: f64, w: f64, g: f64, v: f64, t: f64) -> f64 {
    let decay = (-g * t).exp();
    let kick = if zero_start {
        g * g / v * e0 * (1.0 - g * t) * decay
    } else {
        0.0
    };
    kick + w * (1.0 - (1.0 + g * t) * decay)
}

#[test]
fn zero_observer_start_kicks_then_converges_to_the_disturbance_at_its_bandwidth() {
    let g = Vector3::new(10.0, 20.0, 40.0);
    let e0 = Vector3::new(0.02, -0.01, 0.03);
    // A constant input disturbance of a tenth of the hover collective's order.
    let w = Vector3::new(3.0e5, -2.0e5, 4.0e6);
    for zero_start in [true, false] {
        let mut s = settings(true);
        s.observer.g_obs_rad_s = g;
        s.prefilter_time_constant_s = None;
        s.observer_start = if zero_start {
            ObserverStart::Zero
        } else {
            ObserverStart::Bumpless
        };
        let mut c = AttitudeController::new(s).unwrap();
        let mut plant = LinearPlant::new(v_nominal());
        plant.eta_rad = e0;
        let reference = Reference::hold(Vector3::zeros(), 5.2e7);
        let mut worst = Vector3::<f64>::zeros();
        for k in 0..1000 {
            let t = k as f64 * H_S;
            let cmd = *c.step(&plant.measure(), &reference, H_S);
            for i in 0..3 {
                let want = estimate_from_start(zero_start, e0[i], w[i], g[i], v_nominal()[i], t);
                // Relative to the largest term: the kick or w.
                let scale = (g[i] * g[i] / v_nominal()[i] * e0[i]).abs().max(w[i].abs());
                worst[i] = worst[i].max((cmd.delta_hat[i] - want).abs() / scale);
            }
            if k == 0 {
                for i in 0..3 {
                    let kick = if zero_start {
                        g[i] * g[i] * e0[i] / v_nominal()[i]
                    } else {
                        0.0
                    };
                    assert!(
                        (cmd.delta_hat[i] - kick).abs() <= 1e-9 * kick.abs(),
                        "zero start {zero_start}, axis {i}: Δ̂(0) = {} vs {kick}",
                        cmd.delta_hat[i]
                    );
                }
            }
            plant.step(&cmd.u_applied, &w, H_S);
        }
        println!(
            "zero start {zero_start}: largest |Δ̂ − Δ̂(t)| = {:.3e} of the scale",
            worst.max()
        );
        for i in 0..3 {
            // The observer holds x1 over each step while the plant moves it:
            // a lag of about h/2, an error of O(g·h/2) of the scale (measured:
            // 0.14 to 0.18 of g·h with the zero start, 0.02 to 0.15 bumpless).
            let bound = 0.5 * g[i] * H_S;
            assert!(
                worst[i] < bound,
                "zero start {zero_start}, axis {i}: {:e} of the scale, above g·h/2 = {bound:e}",
                worst[i]
            );
        }
    }
}
