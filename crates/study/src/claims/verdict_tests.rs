//! Every claim driven both ways: one set of synthetic runs on which every
//! claim of a design holds, one on which none does, and the edges of the
//! payoff criterion, so that a verdict stuck on one answer fails.

use super::*;
use crate::campaign::{preset_name, TORQUE_RUN};

/// One run's facts with the same numbers on every axis, except `bound`.
struct Spec {
    bound: [f64; 3],
    rms: f64,
    /// rms(Δ̂ − Δ) / rms(Δ).
    estimate: f64,
    /// rms(Δ̂ − w) / rms(w).
    vs_w: f64,
    rotor_limit_fraction: f64,
}

fn facts(name: &str, s: &Spec) -> RunFacts {
    let mut run = super::tests::facts(name, s.bound, [s.rms; 3]);
    if let Outcome::Completed { metrics, vs_w } = &mut run.outcome {
        for a in [
            &mut metrics.axes.phi,
            &mut metrics.axes.theta,
            &mut metrics.axes.psi,
        ] {
            a.dob_estimate_rms = a.delta_rms * s.estimate;
        }
        metrics.rotor_limit_fraction = s.rotor_limit_fraction;
        *vs_w = Some(VsW {
            scale: [1.0; 3],
            rms_dhat_minus_w: [100.0 * s.vs_w; 3],
            rms_w: [100.0; 3],
            rms_smoothed_diff: [0.0; 3],
        });
    }
    run
}

/// Tracks well: below the paper's bounds, rms 0.05° (< 1 % of 20°).
fn good() -> Spec {
    Spec {
        bound: [1e-4, 4e-5, 1e-6],
        rms: 0.05,
        estimate: 0.1,
        vs_w: 0.1,
        rotor_limit_fraction: 0.0,
    }
}

/// Tracks badly: bounds 0.5°, rms 1° (5 % of 20°).
fn bad() -> Spec {
    Spec {
        bound: [0.5; 3],
        rms: 1.0,
        estimate: 0.3,
        vs_w: 0.3,
        rotor_limit_fraction: 0.02,
    }
}

/// Case 1 and 3 runs with `case13`, Case 2 runs with `case2`, the torque
/// run with `case13`; every run with the rotor-limit share of `case13`.
fn world(half: Half, case13: fn() -> Spec, case2: fn() -> Spec) -> Vec<RunFacts> {
    let mut runs = Vec::new();
    let rotors = case13().rotor_limit_fraction;
    for mission in Mission::BOTH {
        for case in [1, 2, 3] {
            let mut spec = if case == 2 { case2() } else { case13() };
            spec.rotor_limit_fraction = rotors;
            runs.push(facts(&preset_name(half, case, mission), &spec));
        }
    }
    runs.push(facts(TORQUE_RUN, &case13()));
    runs
}

fn verdicts(half: Half, runs: &[RunFacts]) -> Vec<(String, Verdict)> {
    evaluate(half, runs)
        .into_iter()
        .map(|c| (c.id, c.verdict))
        .collect()
}

#[test]
fn every_claim_holds_on_runs_that_meet_every_criterion() {
    for (half, count) in [(Half::Paper, 21), (Half::Tuned, 22)] {
        let v = verdicts(half, &world(half, good, bad));
        assert_eq!(v.len(), count);
        for (id, verdict) in v {
            assert_eq!(verdict, Verdict::Holds, "{id}");
        }
    }
}

#[test]
fn no_claim_holds_on_runs_that_miss_every_criterion() {
    // Case 2 tracks better than Case 1 and 3, which track badly.
    for (half, count) in [(Half::Paper, 21), (Half::Tuned, 22)] {
        let claims = evaluate(half, &world(half, bad, good));
        assert_eq!(claims.len(), count);
        for c in claims {
            // Case 2 "increased": Case 2's rms (0.05°) is below Case 1's (1°).
            assert_eq!(c.verdict, Verdict::DoesNotHold, "{}", c.id);
            assert!(!c.reason.is_empty(), "{} has no reason", c.id);
        }
    }
}

/// The tuned payoff claim for a Case 2 / Case 3 bound ratio and Case 3's
/// share of steps with a rotor at its limit.
fn payoff(ratio: f64, rotor_limit_fraction: f64) -> Claim {
    // A power of two, so that the ratio of the bounds is `ratio` exactly.
    let b3 = 2f64.powi(-7);
    let case3 = Spec {
        bound: [b3; 3],
        rotor_limit_fraction,
        ..good()
    };
    let case2 = Spec {
        bound: [b3 * ratio; 3],
        ..bad()
    };
    let runs = vec![
        facts("tuned-case2-hover", &case2),
        facts("tuned-case3-hover", &case3),
    ];
    evaluate(Half::Tuned, &runs)
        .into_iter()
        .find(|c| c.id == "tuned.case3-pays-off.hover")
        .unwrap()
}

#[test]
fn payoff_holds_from_its_factor_with_the_rotors_inside() {
    let inside = 1.0 - ROTORS_INSIDE_MIN;
    let holds = payoff(PAYOFF_FACTOR, inside);
    assert_eq!(holds.verdict, Verdict::Holds, "{}", holds.measured);
    assert!(holds.reason.is_empty());
    assert!(holds.measured.contains("roll 10.00"), "{}", holds.measured);
    let short = payoff(PAYOFF_FACTOR * (1.0 - 1e-9), inside);
    assert_eq!(short.verdict, Verdict::DoesNotHold);
    assert!(
        short.reason.starts_with("below 10.00× on roll"),
        "{}",
        short.reason
    );
    let saturating = payoff(2.0 * PAYOFF_FACTOR, inside + 1e-6);
    assert_eq!(saturating.verdict, Verdict::DoesNotHold);
    assert!(
        saturating
            .reason
            .contains("rotors inside their limits only"),
        "{}",
        saturating.reason
    );
}
