//! The report's parameter section: Table 1 and Table 2 as each run used them,
//! the scenario of every run in words, K, the closed-loop poles (eq. 24) and
//! δ_G (Theorem 9). Every number comes from a run's scenario or design.

use super::content::{axes3, complex, half_title, runs_of, s, ReportInput, RunRecord};
use crate::Document;
use hexadob_sim::scenario::{discretization_key, ActuatorModel, ControllerKind, ReferenceKind};
use hexadob_sim::{Entry, Scenario};
use hexadob_study::campaign::{Half, TORQUE_RUN};
use hexadob_study::claims::num;

pub(super) fn parameters(doc: &mut Document, input: &ReportInput<'_>, half: Half) {
    let runs = runs_of(input, half);
    let Some(first) = runs.first() else {
        return;
    };
    doc.heading(
        2,
        format!("{}: vehicle and controller parameters", half_title(half)),
        &format!("{}-parameters", half.id()),
    );
    if half == Half::Tuned {
        doc.para("The tuned design keeps the paper's structure (LQR of eqs. 20–23 on the same error model, observer of eqs. 31–34) and changes its numbers: LQR weights by Bryson's rule from acceptable errors and the rotors' authority around hover, observer bandwidths by the Remark 10 procedure, and a plant with rotor speed limits and motor lag (`crates/study/src/tuning.rs`). The scenarios' own descriptions:");
        doc.list(
            runs.iter()
                .map(|r| format!("`{}`: {}", r.facts.name, r.facts.scenario.description))
                .collect(),
        );
    }
    let v = &first.facts.scenario.vehicle;
    doc.heading(
        3,
        "Table 1: nominal vehicle",
        &format!("{}-table1", half.id()),
    );
    doc.table(
        vec![s("parameter"), s("value"), s("unit")],
        vec![
            vec![s("m^N"), num(v.mass_kg), s("kg")],
            vec![s("g^N"), num(v.gravity_m_s2), s("m/s²")],
            vec![s("d^N"), num(v.arm_m), s("m")],
            vec![s("b^N"), num(v.thrust_coeff_n_s2), s("N·s²")],
            vec![s("k^N"), num(v.torque_coeff_nm_s2), s("N·m·s²")],
            vec![s("J_xx^N"), num(v.inertia_kg_m2[0]), s("kg·m²")],
            vec![s("J_yy^N"), num(v.inertia_kg_m2[1]), s("kg·m²")],
            vec![s("J_zz^N"), num(v.inertia_kg_m2[2]), s("kg·m²")],
            vec![
                s("V^N = diag(d b/J_xx, d b/J_yy, k/J_zz) (eq. 11)"),
                axes3(first.design.v_nominal.into(), ""),
                s("rad/s² per rad²/s²"),
            ],
            vec![
                s("hover rotor speed √(m g / 6 b)"),
                num(v.hover_rotor_speed_rad_s()),
                s("rad/s"),
            ],
        ],
    );

    doc.heading(3, "Runs", &format!("{}-runs", half.id()));
    let rows = runs
        .iter()
        .map(|r| {
            let sc = &r.facts.scenario;
            vec![
                format!("`{}`", r.facts.name),
                controller_word(sc),
                reference_word(sc),
                axes3(sc.uncertainty.input_gain_scale, ""),
                disturbance_word(sc),
                actuators_word(sc),
                format!("{}°", axes3(sc.simulation.initial_attitude_deg, "")),
                format!(
                    "{} s (bound from {} s)",
                    num(sc.simulation.duration_s),
                    num(sc.simulation.settle_time_s())
                ),
            ]
        })
        .collect();
    doc.table(
        vec![
            s("run"),
            s("controller"),
            s("reference"),
            s("V/V^N (input_gain_scale)"),
            s("disturbance w"),
            s("actuators"),
            s("initial attitude"),
            s("duration"),
        ],
        rows,
    );

    // One block per distinct LQR weighting (same Q, r give the same K).
    let mut groups: Vec<Vec<&RunRecord>> = Vec::new();
    for r in runs.iter().filter(|r| r.facts.name != TORQUE_RUN) {
        let c = &r.facts.scenario.controller;
        match groups.iter_mut().find(|g| {
            let c0 = &g[0].facts.scenario.controller;
            c0.q_diag == c.q_diag && c0.r_diag == c.r_diag && g[0].design.k == r.design.k
        }) {
            Some(g) => g.push(r),
            None => groups.push(vec![r]),
        }
    }
    for (gi, group) in groups.iter().enumerate() {
        let r = group[0];
        let c = &r.facts.scenario.controller;
        let names: Vec<String> = group
            .iter()
            .map(|r| format!("`{}`", r.facts.name))
            .collect();
        doc.heading(
            3,
            if half == Half::Paper {
                s("Table 2: controller, K and closed-loop poles")
            } else if groups.len() == 1 {
                s("Controller, K and closed-loop poles")
            } else {
                format!("Controller {}: K and closed-loop poles", gi + 1)
            },
            &format!("{}-controller-{}", half.id(), gi + 1),
        );
        doc.para(format!("Flown by {}.", names.join(", ")));
        let observer: Vec<String> = group
            .iter()
            .filter(|r| r.facts.scenario.controller.kind == ControllerKind::LqrDob)
            .map(|r| {
                format!(
                    "{}: g = ({}) rad/s, {} discretisation",
                    r.facts.name,
                    axes3(r.facts.scenario.controller.observer_bandwidth_rad_s, ""),
                    capitalised(discretization_key(
                        r.facts.scenario.controller.discretization
                    ))
                )
            })
            .collect();
        doc.table(
            vec![s("parameter"), s("value")],
            vec![
                vec![
                    s("Q (eq. 20), diagonal on (x1, x2, x3)"),
                    c.q_diag
                        .iter()
                        .map(|x| num(*x))
                        .collect::<Vec<_>>()
                        .join(", "),
                ],
                vec![
                    s("r (eq. 20), diagonal"),
                    c.r_diag
                        .iter()
                        .map(|x| num(*x))
                        .collect::<Vec<_>>()
                        .join(", "),
                ],
                vec![
                    s("observer bandwidths g (eq. 29), Case 3"),
                    if observer.is_empty() {
                        s("— (no observer)")
                    } else {
                        observer.join("; ")
                    },
                ],
                vec![s("controller rate"), format!("{} Hz", num(c.rate_hz))],
                vec![
                    s("relative CARE residual (eq. 21)"),
                    r.design.care_relative_residual.map_or_else(|| s("—"), num),
                ],
                vec![
                    s("δ_G of Theorem 9 (eq. 35): L1 norm of (sI − A_H)⁻¹·B·(I − G(s)), max over the nine states of x, Δ in rad²/s²"),
                    delta_g_cell(group),
                ],
            ],
        );
        doc.para("K of eq. 23 (u = −K·x, u in rad²/s², x1 in rad, x2 in rad/s, x3 in rad·s):");
        let k = &r.design.k;
        let mut header = vec![s("")];
        for part in ["x1", "x2", "x3"] {
            for (sym, _) in [("φ", 0), ("θ", 1), ("ψ", 2)] {
                header.push(format!("{part} {sym}"));
            }
        }
        let rows = (0..3)
            .map(|i| {
                let mut row = vec![format!("u_{}", ["φ", "θ", "ψ"][i])];
                row.extend((0..9).map(|j| num(k[(i, j)])));
                row
            })
            .collect();
        doc.table(header, rows);
        let poles = &r.design.closed_loop_poles;
        let slow = poles.iter().map(|p| p.norm()).fold(f64::INFINITY, f64::min);
        let slowest_re = poles.iter().map(|p| -p.re).fold(f64::INFINITY, f64::min);
        doc.para(format!(
            "Closed-loop poles of A − B·K (eq. 24), rad/s: {}. Smallest magnitude {} rad/s; slowest time constant 1/min(−Re p) = {} s{}.",
            poles.iter().map(complex).collect::<Vec<_>>().join(", "),
            num(slow),
            num(1.0 / slowest_re),
            if poles.iter().all(|p| p.re < 0.0) {
                "; all in the open left half-plane (asymptotically stable, as 5.1 states)"
            } else {
                "; NOT all in the open left half-plane"
            }
        ));
    }
}

/// δ_G of each run of the group that has an observer.
fn delta_g_cell(group: &[&RunRecord]) -> String {
    let parts: Vec<String> = group
        .iter()
        .filter_map(|r| {
            r.delta_g.as_ref().map(|d| match d {
                Ok(d) => format!(
                    "{}: {} (error estimate {}{}); rows of the attitude error x1 (φ, θ, ψ): {}",
                    r.facts.name,
                    num(d.value),
                    num(d.error_estimate),
                    if d.converged { "" } else { ", not converged" },
                    axes3(
                        [d.row_norms[0], d.row_norms[1], d.row_norms[2]],
                        " rad per rad²/s²"
                    )
                ),
                Err(e) => format!("{}: not computed: {e}", r.facts.name),
            })
        })
        .collect();
    if parts.is_empty() {
        s("— (no observer)")
    } else {
        parts.join("; ")
    }
}

fn controller_word(sc: &Scenario) -> String {
    let c = &sc.controller;
    match c.kind {
        ControllerKind::Lqr => s("LQR (eq. 22)"),
        ControllerKind::LqrDob => format!(
            "LQR + DOB (eq. 18), g = ({}) rad/s",
            axes3(c.observer_bandwidth_rad_s, "")
        ),
        ControllerKind::Pid => s("PID baseline"),
    }
}

fn reference_word(sc: &Scenario) -> String {
    let r = &sc.reference;
    match r.kind {
        ReferenceKind::Hover => format!("hover at ({})°", axes3(r.attitude_deg, "")),
        ReferenceKind::Square => format!(
            "eq. 47: ±({})° square waves, periods ({}) s",
            axes3(r.amplitude_deg, ""),
            axes3(r.period_s, "")
        ),
    }
}

fn disturbance_word(sc: &Scenario) -> String {
    let d = &sc.disturbance;
    let unit = match d.entry {
        Entry::Input => "rad²/s², at the input",
        Entry::Torque => "N·m, as a torque",
    };
    let mut parts = Vec::new();
    for sine in &d.sine {
        parts.push(format!(
            "({}) sin(({}) t) {unit}",
            axes3(sine.amplitude, ""),
            axes3(sine.frequency_rad_s, "")
        ));
    }
    for c in &d.constant {
        parts.push(format!("constant ({}) {unit}", axes3(c.value, "")));
    }
    for st in &d.step {
        parts.push(format!(
            "step ({}) at {} s {unit}",
            axes3(st.value, ""),
            num(st.time_s)
        ));
    }
    for g in &d.gust {
        parts.push(format!(
            "gust σ = ({}) {unit}, correlation time τ = ({}) s",
            axes3(g.std_dev, ""),
            axes3(g.correlation_time_s, "")
        ));
    }
    for series in &d.series {
        parts.push(format!("series {} {unit}", series.file));
    }
    if parts.is_empty() {
        s("none")
    } else {
        parts.join("; ")
    }
}

fn actuators_word(sc: &Scenario) -> String {
    let a = &sc.actuators;
    match a.model {
        ActuatorModel::Ideal => s("ideal (J⁻¹τ = V·u)"),
        ActuatorModel::Rotors => format!(
            "rotors, {}–{} rad/s, lag {} s",
            num(a.speed_min_rad_s),
            num(a.speed_max_rad_s),
            num(a.motor_time_constant_s)
        ),
    }
}

/// `word` with its first letter upper case (`rk4` → `Rk4`).
fn capitalised(word: &str) -> String {
    let mut chars = word.chars();
    chars.next().map_or_else(String::new, |first| {
        first.to_uppercase().chain(chars).collect()
    })
}
