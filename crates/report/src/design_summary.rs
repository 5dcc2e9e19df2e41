//! What `hexadob design` prints: a scenario's LQR design (eqs. 20–24) and δ_G of
//! Theorem 9, as a table for the terminal or as one JSON object.

use hexadob_design::robustness::DeltaG;
use hexadob_sim::{ControllerDesign, Scenario};
use nalgebra::SMatrix;
use serde_json::json;
use std::fmt::Write as _;

/// An LQR design with its CARE solution, as `hexadob design` reports it.
#[derive(Debug, Clone, Copy)]
pub struct LqrReport<'a> {
    /// The scenario designed.
    pub scenario: &'a Scenario,
    /// Where it came from, for the table's title (`preset NAME` or the file).
    pub origin: &'a str,
    /// The design: K, poles, V^N.
    pub design: &'a ControllerDesign,
    /// The CARE solution S (eq. 21).
    pub s: &'a SMatrix<f64, 9, 9>,
    /// Its relative residual.
    pub residual: f64,
    /// The solver's iterations.
    pub iterations: usize,
    /// δ_G for the scenario's observer bandwidths.
    pub delta_g: &'a DeltaG,
}

fn rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    (0..R)
        .map(|i| (0..C).map(|j| m[(i, j)]).collect())
        .collect()
}

impl LqrReport<'_> {
    fn poles(&self) -> Vec<[f64; 2]> {
        self.design
            .closed_loop_poles
            .iter()
            .map(|p| [p.re, p.im])
            .collect()
    }

    /// The design as one JSON object: `scenario`, `v_nominal`, `k`, `s`,
    /// `closed_loop_poles` ([re, im] pairs), `care_relative_residual`,
    /// `care_iterations`, `observer_bandwidth_rad_s`, `delta_g` with its
    /// `delta_g_error_estimate`, `delta_g_row_norms`, `delta_g_converged`.
    pub fn json(&self) -> serde_json::Value {
        let v = self.design.v_nominal;
        let dg = self.delta_g;
        json!({
            "scenario": self.scenario.name,
            "v_nominal": [v[0], v[1], v[2]],
            "k": rows(&self.design.k),
            "s": rows(self.s),
            "closed_loop_poles": self.poles(),
            "care_relative_residual": self.residual,
            "care_iterations": self.iterations,
            "observer_bandwidth_rad_s": self.scenario.controller.observer_bandwidth_rad_s,
            "delta_g": dg.value,
            "delta_g_error_estimate": dg.error_estimate,
            "delta_g_row_norms": dg.row_norms,
            "delta_g_converged": dg.converged,
        })
    }

    /// The design as a table for the terminal.
    pub fn text(&self) -> String {
        let v = self.design.v_nominal;
        let dg = self.delta_g;
        let mut t = String::new();
        let _ = writeln!(t, "LQR design of {} (eqs. 20-24)", self.origin);
        let _ = writeln!(
            t,
            "V^N (eq. 11)        = {:.6e}, {:.6e}, {:.6e}",
            v[0], v[1], v[2]
        );
        let _ = writeln!(t, "K (eq. 23), u = -K x, columns x1(3) x2(3) x3(3):");
        for i in 0..3 {
            let row: Vec<String> = (0..9)
                .map(|j| format!("{:11.4e}", self.design.k[(i, j)]))
                .collect();
            let _ = writeln!(t, "  {}", row.join(" "));
        }
        let _ = writeln!(t, "closed-loop poles of A - BK (eq. 24):");
        for p in self.poles() {
            let _ = writeln!(t, "  {:12.5e} {:+12.5e}i rad/s", p[0], p[1]);
        }
        let _ = writeln!(
            t,
            "CARE relative residual {:.3e} ({} iterations)",
            self.residual, self.iterations
        );
        let _ = writeln!(
            t,
            "observer bandwidths g = {:?} rad/s; delta_G (Theorem 9) = {:.6e} (+/- {:.1e}){}",
            self.scenario.controller.observer_bandwidth_rad_s,
            dg.value,
            dg.error_estimate,
            if dg.converged {
                ""
            } else {
                " (not converged to the requested accuracy)"
            }
        );
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexadob_design::robustness::L1Settings;

    #[test]
    fn the_table_and_the_json_carry_the_same_design() {
        let scenario = hexadob_study::presets::find("paper-case3-hover")
            .unwrap()
            .scenario()
            .unwrap();
        let design = ControllerDesign::for_scenario(&scenario).unwrap();
        let dg = design.delta_g(&L1Settings::default()).unwrap();
        let s = design.s.unwrap();
        let report = LqrReport {
            scenario: &scenario,
            origin: "preset paper-case3-hover",
            design: &design,
            s: &s,
            residual: 1.5e-16,
            iterations: 7,
            delta_g: &dg,
        };
        let j = report.json();
        assert_eq!(j["scenario"], "paper-case3-hover");
        assert_eq!(j["k"][2][5].as_f64(), Some(design.k[(2, 5)]));
        assert_eq!(j["s"][8][8].as_f64(), Some(s[(8, 8)]));
        assert_eq!(j["closed_loop_poles"].as_array().unwrap().len(), 9);
        assert_eq!(j["care_iterations"], 7);
        assert_eq!(j["delta_g"].as_f64(), Some(dg.value));
        let text = report.text();
        assert!(
            text.starts_with("LQR design of preset paper-case3-hover"),
            "{text}"
        );
        assert!(
            text.contains(&format!("{:11.4e}", design.k[(0, 3)])),
            "{text}"
        );
        assert!(
            text.contains("CARE relative residual 1.500e-16 (7 iterations)"),
            "{text}"
        );
        assert!(text.contains("g = [1.0, 2.0, 5.0] rad/s"), "{text}");
        assert_eq!(text.lines().filter(|l| l.ends_with("i rad/s")).count(), 9);
    }
}
