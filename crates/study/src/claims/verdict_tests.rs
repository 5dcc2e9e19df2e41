//! Every claim driven both ways: one set of synthetic runs on which every
//! claim of a design holds, one on which none does, and the edges of the
//! payoff criterion, so that a verdict stuck on one answer fails.

use super::*;
use crate::campaign::{preset_name, TORQUE_RUN};
use hexadob_sim::disturbance::DisturbanceSettings;
use hexadob_sim::Entry;

/// One run's facts with the same numbers on every axis, except `bound`.
struct Spec {
    bound: [f64; 3],
    rms: f64,
    /// rms(Δ̂ − Δ) / rms(Δ).
    estimate: f64,
    /// rms(Δ̂ − w) / rms(w), raw and averaged alike.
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
            rms_smoothed_diff: [100.0 * s.vs_w; 3],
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

/// The paper's Case 1 and Case 2 runs of `mission` with the given rms errors (bounds tiny).
fn case1_case2(mission: Mission, rms1: [f64; 3], rms2: [f64; 3]) -> Vec<RunFacts> {
    vec![
        super::tests::facts(&preset_name(Half::Paper, 1, mission), [1e-6; 3], rms1),
        super::tests::facts(&preset_name(Half::Paper, 2, mission), [1e-6; 3], rms2),
    ]
}

fn find(claims: Vec<Claim>, id: &str) -> Claim {
    claims.into_iter().find(|c| c.id == id).unwrap()
}

#[test]
fn errors_increased_must_hold_on_every_axis() {
    // Yaw up 1000-fold, roll and pitch down to a fifth: the paper's claim
    // ("the attitude tracking errors are increased") does not hold.
    let runs = case1_case2(Mission::Hover, [1.0, 1.0, 1e-4], [0.2, 0.2, 0.1]);
    let c = find(evaluate(Half::Paper, &runs), "paper.case2.hover.increased");
    assert_eq!(c.verdict, Verdict::DoesNotHold);
    assert_eq!(
        c.axes,
        Some([Verdict::DoesNotHold, Verdict::DoesNotHold, Verdict::Holds])
    );
    assert_eq!(
        c.reason,
        "Case 2's rms error is below 1.100× Case 1's on roll 0.2000×, pitch 0.2000×"
    );
    // Every axis at exactly the factor: holds, on every axis.
    let runs = case1_case2(
        Mission::Hover,
        [1.0; 3],
        [INCREASE_FACTOR, INCREASE_FACTOR, 2.0],
    );
    let c = find(evaluate(Half::Paper, &runs), "paper.case2.hover.increased");
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.measured);
    assert_eq!(c.axes, Some([Verdict::Holds; 3]));
    assert!(c.reason.is_empty());
}

#[test]
fn unable_to_track_needs_one_failing_axis_and_shows_each() {
    // Case 2 hover: roll's bound 0.5° fails the 0.1° criterion, the others track.
    let mut runs = case1_case2(Mission::Hover, [1.0; 3], [1.0; 3]);
    runs[1] = super::tests::facts("paper-case2-hover", [0.5, 0.01, 0.01], [0.1; 3]);
    let c = find(
        evaluate(Half::Paper, &runs),
        "paper.case2.hover.insufficient",
    );
    assert_eq!(c.verdict, Verdict::Holds);
    assert_eq!(
        c.axes,
        Some([Verdict::Holds, Verdict::DoesNotHold, Verdict::DoesNotHold])
    );
    runs[1] = super::tests::facts("paper-case2-hover", [0.01; 3], [0.1; 3]);
    let c = find(
        evaluate(Half::Paper, &runs),
        "paper.case2.hover.insufficient",
    );
    assert_eq!(c.verdict, Verdict::DoesNotHold);
    assert_eq!(c.axes, Some([Verdict::DoesNotHold; 3]));
}

/// Case 3 hover of `half` whose Δ̂ misses w by `raw` on the raw samples and
/// by `smoothed` after the moving average (shares of rms(w), per axis).
fn dhat_w(half: Half, raw: [f64; 3], smoothed: [f64; 3]) -> Claim {
    let name = preset_name(half, 3, Mission::Hover);
    let mut run = super::tests::facts(&name, [1e-6; 3], [1e-6; 3]);
    if let Outcome::Completed { vs_w, .. } = &mut run.outcome {
        *vs_w = Some(VsW {
            scale: [1.0; 3],
            rms_dhat_minus_w: raw.map(|x| 8.0 * x),
            rms_w: [8.0; 3],
            rms_smoothed_diff: smoothed.map(|x| 8.0 * x),
        });
    }
    run.scenario.disturbance = DisturbanceSettings::eq48();
    if half == Half::Tuned {
        run.scenario.disturbance.entry = Entry::Torque;
    }
    find(
        evaluate(half, &[run]),
        &format!("{}.case3.hover.dhat-w", half.id()),
    )
}

#[test]
fn dhat_w_is_judged_on_the_averaged_signals_per_axis() {
    // Noise makes the raw ratio 275 %; averaged, 7.9 %: the claim holds.
    let c = dhat_w(Half::Tuned, [2.75, 1.5, 0.5], [0.079, 0.043, 0.1]);
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.measured);
    assert_eq!(c.axes, Some([Verdict::Holds; 3]));
    assert!(
        c.measured.starts_with(
            "0.2000 s averages, rms(⟨Δ̂⟩ − ⟨w_u⟩)/rms(w_u): roll 7.900 %, pitch 4.300 %, yaw 10.00 %; raw samples"
        ),
        "{}",
        c.measured
    );
    // At the tolerance: holds; just above it on yaw: does not, on yaw only,
    // however good the raw samples look.
    let c = dhat_w(Half::Paper, [0.0; 3], [0.1, ESTIMATE_TOLERANCE, 0.1]);
    assert_eq!(c.verdict, Verdict::Holds);
    let c = dhat_w(
        Half::Paper,
        [0.0; 3],
        [0.1, 0.1, ESTIMATE_TOLERANCE * (1.0 + 1e-9)],
    );
    assert_eq!(c.verdict, Verdict::DoesNotHold);
    assert_eq!(
        c.axes,
        Some([Verdict::Holds, Verdict::Holds, Verdict::DoesNotHold])
    );
    assert!(
        c.reason
            .starts_with("worst axis yaw: averaged estimation error 20.00 % of rms(w_u)"),
        "{}",
        c.reason
    );
    // NaN fails.
    let c = dhat_w(Half::Paper, [0.0; 3], [0.1, f64::NAN, 0.1]);
    assert_eq!(c.verdict, Verdict::DoesNotHold);
}

#[test]
fn the_dhat_w_criterion_names_the_entry_of_its_run() {
    let input = dhat_w(Half::Paper, [0.0; 3], [0.0; 3]).criterion;
    assert!(
        input.contains("w enters at the input (`entry = \"input\"`), so w_u = w"),
        "{input}"
    );
    assert!(!input.contains("torque"), "{input}");
    let torque = dhat_w(Half::Tuned, [0.0; 3], [0.0; 3]).criterion;
    assert!(
        torque.contains("w is a torque in N·m (`entry = \"torque\"`), so w_u = w/(J·V)"),
        "{torque}"
    );
    assert!(!torque.contains("at the input"), "{torque}");
    // w is eq. 48 (sines up to 1.2 rad/s): the average's gain there is
    // sin(ωT/2)/(ωT/2), ωT/2 = 0.12.
    assert!(
        torque.contains(&format!(
            "up to 1.200 rad/s, with gain ≥ {}",
            num(0.12f64.sin() / 0.12)
        )),
        "{torque}"
    );
    // Not run: the text covers both entries.
    let c = find(evaluate(Half::Tuned, &[]), "tuned.case3.hover.dhat-w");
    assert!(c.criterion.contains("for w at the input") && c.criterion.contains("a torque"));
}

#[test]
fn moving_average_gain_is_the_sinc() {
    assert_eq!(moving_average_gain(0.0, 0.2), 1.0);
    // First zero at ωT/2 = π.
    assert!(moving_average_gain(std::f64::consts::TAU / 0.2, 0.2) < 1e-15);
    let g = moving_average_gain(1.2, 0.2);
    assert!((g - 0.12f64.sin() / 0.12).abs() < 1e-15);
}
