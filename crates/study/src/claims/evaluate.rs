//! The claims of section 5 evaluated on a campaign's runs, in the order of
//! the section.

use super::*;

/// Evaluates every claim of `half` on `runs` (looked up by name), in the
/// order of section 5.
pub fn evaluate(half: Half, runs: &[RunFacts]) -> Vec<Claim> {
    let find = |name: &str| runs.iter().find(|r| r.name == name);
    let h = half.id();
    let mut claims = Vec::new();

    // Case 1: excellent tracking (paper only: the tuned design has no Case 1).
    if half == Half::Paper {
        for mission in Mission::BOTH {
            let name = preset_name(half, 1, mission);
            let id = format!("{h}.case1.{}.tracking", mission.id());
            let statement = format!(
                "5.1, Figs. {}: the optimal LQR achieves excellent attitude tracking ({} mission, nominal vehicle, no w)",
                if mission == Mission::Hover { "5, 6" } else { "7, 8" },
                mission.words()
            );
            claims.push(tracking_claim(find(&name), &name, id, statement, mission));
        }
    }

    // Case 2: unable to sufficiently track; errors increased (vs Case 1).
    for mission in Mission::BOTH {
        let name = preset_name(half, 2, mission);
        let id = format!("{h}.case2.{}.insufficient", mission.id());
        let statement = format!(
            "5.2, Fig. {}: under the total disturbance the optimal LQR is unable to sufficiently track the reference ({} mission)",
            if mission == Mission::Hover { "9" } else { "11" },
            mission.words()
        );
        let criterion = format!(
            "the tracking criterion fails on some axis ({})",
            tracking_criterion(mission)
        );
        claims.push(match find(&name) {
            None => not_evaluated(id, statement, criterion, &name),
            Some(run) => match (tracking_failures(run), run.metrics()) {
                (Ok(fails), Ok((m, _))) => Claim {
                    id,
                    statement,
                    criterion,
                    measured: bounds_and_rms(m),
                    verdict: verdict(!fails.is_empty()),
                    reason: if fails.is_empty() {
                        "the LQR tracks within the criterion on every axis".into()
                    } else {
                        String::new()
                    },
                },
                (Err(why), _) | (_, Err(why)) => Claim {
                    // A diverged Case 2 certainly does not track.
                    id,
                    statement,
                    criterion,
                    measured: why,
                    verdict: Verdict::Holds,
                    reason: String::new(),
                },
            },
        });
    }
    if half == Half::Paper {
        for mission in Mission::BOTH {
            let (n1, n2) = (preset_name(half, 1, mission), preset_name(half, 2, mission));
            let id = format!("{h}.case2.{}.increased", mission.id());
            let statement = format!(
                "5.2: \"the attitude tracking errors are increased\" compared with Case 1 ({} mission)",
                mission.words()
            );
            let criterion = format!(
                "on some axis, rms error of Case 2 ≥ {} × that of Case 1",
                num(INCREASE_FACTOR)
            );
            claims.push(match (find(&n1), find(&n2)) {
                (None, _) => not_evaluated(id, statement, criterion, &n1),
                (_, None) => not_evaluated(id, statement, criterion, &n2),
                (Some(r1), Some(r2)) => match (r1.metrics(), r2.metrics()) {
                    (Ok((m1, _)), Ok((m2, _))) => {
                        let ratios: [f64; 3] = std::array::from_fn(|i| {
                            m2.axes.as_array()[i].rms_err_deg / m1.axes.as_array()[i].rms_err_deg
                        });
                        let ok = (0..3).any(|i| {
                            m2.axes.as_array()[i].rms_err_deg
                                >= INCREASE_FACTOR * m1.axes.as_array()[i].rms_err_deg
                        });
                        Claim {
                            id,
                            statement,
                            criterion,
                            measured: format!(
                                "rms Case 2 / Case 1: {}",
                                per_axis(ratios, "")
                            ),
                            verdict: verdict(ok),
                            reason: if ok {
                                String::new()
                            } else {
                                "Case 2's errors are about Case 1's: the literal design barely reacts within 30 s, with or without the disturbance".into()
                            },
                        }
                    }
                    (Err(why), _) | (_, Err(why)) => diverged(id, statement, criterion, why),
                },
            });
        }
    }

    // Case 3: tracking, bounds, estimate.
    for mission in Mission::BOTH {
        let name = preset_name(half, 3, mission);
        let run = find(&name);
        let (fig_track, fig_dist) = match mission {
            Mission::Hover => ("13, 14", "15"),
            Mission::Aggressive => ("16, 17", "18"),
        };
        let id = format!("{h}.case3.{}.tracking", mission.id());
        let statement = match mission {
            Mission::Hover => format!(
                "5.3, Figs. {fig_track}: LQR + DOB achieves good steady-state tracking under the total disturbance (hovering mission)"
            ),
            Mission::Aggressive => format!(
                "5.3, Figs. {fig_track}: LQR + DOB achieves excellent dynamical tracking under the total disturbance (aggressive mission)"
            ),
        };
        claims.push(tracking_claim(run, &name, id, statement, mission));

        for i in 0..3 {
            let id = format!("{h}.case3.{}.bound.{}", mission.id(), AXIS_IDS[i]);
            let statement = format!(
                "5.3: the {} tracking error is ultimately bounded in {}° ({} mission)",
                AXIS_WORDS[i],
                num(PAPER_BOUNDS_DEG[i]),
                mission.words()
            );
            let criterion = format!(
                "ultimate bound (max abs error, t ≥ settle time) ≤ {}°",
                num(PAPER_BOUNDS_DEG[i])
            );
            claims.push(match run {
                None => not_evaluated(id, statement, criterion, &name),
                Some(r) => match r.metrics() {
                    Err(why) => diverged(id, statement, criterion, why),
                    Ok((m, _)) => {
                        let b = m.axes.as_array()[i].ultimate_bound_deg;
                        let ok = b <= PAPER_BOUNDS_DEG[i];
                        Claim {
                            id,
                            statement,
                            criterion,
                            measured: format!("{}°", num(b)),
                            verdict: verdict(ok),
                            reason: if ok {
                                String::new()
                            } else {
                                format!("{} × the paper's bound", num(b / PAPER_BOUNDS_DEG[i]))
                            },
                        }
                    }
                },
            });
        }

        // Δ̂ against w (the paper's comparison).
        let id = format!("{h}.case3.{}.dhat-w", mission.id());
        let statement = format!(
            "5.3, Fig. {fig_dist}: the estimated total disturbance Δ̂ is almost similar to the external disturbance w ({} mission)",
            mission.words()
        );
        let criterion = format!(
            "every axis: rms(Δ̂ − w·scale) ≤ {} % of rms(w·scale), scale 1 for w at the input (from timeseries.csv)",
            num(100.0 * ESTIMATE_TOLERANCE)
        );
        claims.push(match run {
            None => not_evaluated(id, statement, criterion, &name),
            Some(r) => match r.metrics() {
                Err(why) => diverged(id, statement, criterion, why),
                Ok((_, None)) => Claim {
                    id,
                    statement,
                    criterion,
                    measured: "—".into(),
                    verdict: Verdict::NotEvaluated,
                    reason: "nothing was recorded".into(),
                },
                Ok((_, Some(v))) => {
                    let rel: [f64; 3] = std::array::from_fn(|i| v.rms_dhat_minus_w[i] / v.rms_w[i]);
                    let ok =
                        (0..3).all(|i| v.rms_dhat_minus_w[i] <= ESTIMATE_TOLERANCE * v.rms_w[i]);
                    Claim {
                        id,
                        statement,
                        criterion,
                        measured: format!(
                            "rms(Δ̂ − w)/rms(w): {}; low-frequency part ({} s moving average of both, informative): {}",
                            per_axis(rel.map(|x| 100.0 * x), " %"),
                            num(SMOOTHING_S),
                            per_axis(
                                std::array::from_fn(|i| 100.0 * v.rms_smoothed_diff[i] / v.rms_w[i]),
                                " %"
                            )
                        ),
                        verdict: verdict(ok),
                        reason: if ok {
                            String::new()
                        } else {
                            format!(
                                "{}{}",
                                worst_axis_reason(rel, "w"),
                                estimate_note(&r.scenario, mission)
                            )
                        },
                    }
                }
            },
        });

        // Δ̂ against the true Δ (the project's yardstick, PAPER-NOTES).
        let id = format!("{h}.case3.{}.dhat-delta", mission.id());
        let statement = format!(
            "5.3: the total disturbance is successfully estimated by the observer; yardstick: the true Δ of eq. 26 ({} mission)",
            mission.words()
        );
        let criterion = format!(
            "every axis: rms(Δ̂ − Δ) ≤ {} % of rms(Δ) (dob_estimate_rms, delta_rms)",
            num(100.0 * ESTIMATE_TOLERANCE)
        );
        claims.push(match run {
            None => not_evaluated(id, statement, criterion, &name),
            Some(r) => match r.metrics() {
                Err(why) => diverged(id, statement, criterion, why),
                Ok((m, _)) => {
                    let a = m.axes.as_array();
                    let rel: [f64; 3] =
                        std::array::from_fn(|i| a[i].dob_estimate_rms / a[i].delta_rms);
                    let ok = a
                        .iter()
                        .all(|x| x.dob_estimate_rms <= ESTIMATE_TOLERANCE * x.delta_rms);
                    Claim {
                        id,
                        statement,
                        criterion,
                        measured: format!(
                            "rms(Δ̂ − Δ)/rms(Δ): {}",
                            per_axis(rel.map(|x| 100.0 * x), " %")
                        ),
                        verdict: verdict(ok),
                        reason: if ok {
                            String::new()
                        } else {
                            format!(
                                "{}{}",
                                worst_axis_reason(rel, "Δ"),
                                estimate_note(&r.scenario, mission)
                            )
                        },
                    }
                }
            },
        });
    }

    // Case 3 against Case 2.
    for mission in Mission::BOTH {
        let (n2, n3) = (preset_name(half, 2, mission), preset_name(half, 3, mission));
        let id = format!("{h}.case3-vs-case2.{}", mission.id());
        let statement = format!(
            "5.3: the observer improves the steady-state and dynamic tracking over the LQR of Case 2 ({} mission)",
            mission.words()
        );
        let criterion = format!(
            "every axis: Case 2's ultimate bound ≥ {f} × Case 3's and Case 2's rms error ≥ {f} × Case 3's",
            f = num(IMPROVEMENT_FACTOR)
        );
        claims.push(match (find(&n2), find(&n3)) {
            (None, _) => not_evaluated(id, statement, criterion, &n2),
            (_, None) => not_evaluated(id, statement, criterion, &n3),
            (Some(r2), Some(r3)) => match (r2.metrics(), r3.metrics()) {
                (Ok((m2, _)), Ok((m3, _))) => {
                    let (a2, a3) = (m2.axes.as_array(), m3.axes.as_array());
                    let bound_ratio: [f64; 3] = std::array::from_fn(|i| {
                        a2[i].ultimate_bound_deg / a3[i].ultimate_bound_deg
                    });
                    let rms_ratio: [f64; 3] =
                        std::array::from_fn(|i| a2[i].rms_err_deg / a3[i].rms_err_deg);
                    let mut fails = Vec::new();
                    for i in 0..3 {
                        let bound_ok = a2[i].ultimate_bound_deg
                            >= IMPROVEMENT_FACTOR * a3[i].ultimate_bound_deg;
                        let rms_ok = a2[i].rms_err_deg >= IMPROVEMENT_FACTOR * a3[i].rms_err_deg;
                        if !bound_ok {
                            fails.push(format!(
                                "{} bound ratio {}",
                                AXIS_WORDS[i],
                                num(bound_ratio[i])
                            ));
                        }
                        if !rms_ok {
                            fails.push(format!(
                                "{} rms ratio {}",
                                AXIS_WORDS[i],
                                num(rms_ratio[i])
                            ));
                        }
                    }
                    Claim {
                        id,
                        statement,
                        criterion,
                        measured: format!(
                            "Case 2 / Case 3 bound: {}; rms: {}",
                            per_axis(bound_ratio, ""),
                            per_axis(rms_ratio, "")
                        ),
                        verdict: verdict(fails.is_empty()),
                        reason: if fails.is_empty() {
                            String::new()
                        } else {
                            format!(
                                "improvement below {}×: {}",
                                num(IMPROVEMENT_FACTOR),
                                fails.join(", ")
                            )
                        },
                    }
                }
                (Err(why), _) => diverged(id, statement, criterion, why),
                (_, Err(why)) => diverged(id, statement, criterion, why),
            },
        });
    }

    // Tuned design: the observer pays off for real.
    if half == Half::Tuned {
        for mission in Mission::BOTH {
            let (n2, n3) = (preset_name(half, 2, mission), preset_name(half, 3, mission));
            let id = format!("{h}.case3-pays-off.{}", mission.id());
            let statement = format!(
                "tuned design (the project's bar for a design that would fly): the observer pays off for real ({} mission)",
                mission.words()
            );
            let criterion = format!(
                "every axis: Case 2's ultimate bound ≥ {} × Case 3's, with Case 3's rotors inside their limits ≥ {} % of the steps",
                num(PAYOFF_FACTOR),
                num(100.0 * ROTORS_INSIDE_MIN)
            );
            claims.push(match (find(&n2), find(&n3)) {
                (None, _) => not_evaluated(id, statement, criterion, &n2),
                (_, None) => not_evaluated(id, statement, criterion, &n3),
                (Some(r2), Some(r3)) => match (r2.metrics(), r3.metrics()) {
                    (Ok((m2, _)), Ok((m3, _))) => {
                        let (a2, a3) = (m2.axes.as_array(), m3.axes.as_array());
                        let ratio: [f64; 3] = std::array::from_fn(|i| {
                            a2[i].ultimate_bound_deg / a3[i].ultimate_bound_deg
                        });
                        let inside = 1.0 - m3.rotor_limit_fraction;
                        let short: Vec<usize> =
                            (0..3).filter(|&i| ratio[i] < PAYOFF_FACTOR || ratio[i].is_nan()).collect();
                        let ok = short.is_empty() && inside >= ROTORS_INSIDE_MIN;
                        let reason = if ok {
                            String::new()
                        } else {
                            // Why, from the scenario: eq. 33 passes the attitude
                            // noise σ to the input with gain g²/V^N, and the
                            // residual of a disturbance at ω is |1 − G(jω)|.
                            let s = &r3.scenario;
                            let v = s.vehicle.v_diag();
                            let g = s.controller.observer_bandwidth_rad_s;
                            let sigma = s.sensors.attitude_noise_std_rad;
                            let parts: Vec<String> = short
                                .iter()
                                .map(|&i| {
                                    format!(
                                        "{} {}× (g = {} rad/s: attitude noise {} rad reaches u as g²σ/V^N = {} rad²/s² rms)",
                                        AXIS_WORDS[i],
                                        num(ratio[i]),
                                        num(g[i]),
                                        num(sigma[i]),
                                        num(g[i] * g[i] * sigma[i] / v[i])
                                    )
                                })
                                .collect();
                            let mut why = format!(
                                "below {}× on {}; the Remark 10 sweep stopped raising g where sensor noise or rotor saturation took over (crates/sim/src/tuning.rs)",
                                num(PAYOFF_FACTOR),
                                parts.join("; ")
                            );
                            if inside < ROTORS_INSIDE_MIN {
                                why.push_str(&format!(
                                    "; rotors inside their limits only {} % of the steps",
                                    num(100.0 * inside)
                                ));
                            }
                            why
                        };
                        Claim {
                            id,
                            statement,
                            criterion,
                            measured: format!(
                                "Case 2 / Case 3 bound: {}; Case 3 rotors inside {} % of the steps",
                                per_axis(ratio, ""),
                                num(100.0 * inside)
                            ),
                            verdict: verdict(ok),
                            reason,
                        }
                    }
                    (Err(why), _) => diverged(id, statement, criterion, why),
                    (_, Err(why)) => diverged(id, statement, criterion, why),
                },
            });
        }
    }

    // Tuned design: rotors inside their limits.
    if half == Half::Tuned {
        for case in [2, 3] {
            for mission in Mission::BOTH {
                let name = preset_name(half, case, mission);
                let id = format!("{h}.rotors.case{case}.{}", mission.id());
                let statement = format!(
                    "tuned design (not in the paper): the commanded rotor speeds stay inside their limits, Case {case} {} mission",
                    mission.words()
                );
                let criterion = format!(
                    "1 − rotor_limit_fraction ≥ {} % of the controller steps",
                    num(100.0 * ROTORS_INSIDE_MIN)
                );
                claims.push(match find(&name) {
                    None => not_evaluated(id, statement, criterion, &name),
                    Some(r) => match r.metrics() {
                        Err(why) => diverged(id, statement, criterion, why),
                        Ok((m, _)) => {
                            let inside = 1.0 - m.rotor_limit_fraction;
                            let ok = inside >= ROTORS_INSIDE_MIN;
                            Claim {
                                id,
                                statement,
                                criterion,
                                measured: format!("inside {} % of the steps", num(100.0 * inside)),
                                verdict: verdict(ok),
                                reason: if ok {
                                    String::new()
                                } else {
                                    format!(
                                        "rotors at their limits in {} % of the steps",
                                        num(100.0 * m.rotor_limit_fraction)
                                    )
                                },
                            }
                        }
                    },
                });
            }
        }
    }

    // Eq. 13 read literally.
    if half == Half::Paper {
        let id = format!("{h}.torque-entry.case3.hover");
        let statement = "eq. 13 read literally (J⁻¹w, w of eq. 48 a torque in N·m): Case 3 hover keeps the bounds of 5.3".to_owned();
        let criterion = format!(
            "the run completes and its ultimate bounds are ≤ {}°, {}°, {}°",
            num(PAPER_BOUNDS_DEG[0]),
            num(PAPER_BOUNDS_DEG[1]),
            num(PAPER_BOUNDS_DEG[2])
        );
        claims.push(match find(TORQUE_RUN) {
            None => not_evaluated(id, statement, criterion, TORQUE_RUN),
            Some(r) => match r.metrics() {
                Err(why) => diverged(id, statement, criterion, why),
                Ok((m, _)) => {
                    let b = m.axes.as_array().map(|a| a.ultimate_bound_deg);
                    let ok = (0..3).all(|i| b[i] <= PAPER_BOUNDS_DEG[i]);
                    Claim {
                        id,
                        statement,
                        criterion,
                        measured: format!("bound {}", per_axis(b, "°")),
                        verdict: verdict(ok),
                        reason: if ok {
                            String::new()
                        } else {
                            "bounds above the paper's with w as a torque".into()
                        },
                    }
                }
            },
        });
    }
    claims
}
