//! Fuzz target `lqr`: the `hexadob lqr` problem file (JSON, [`CareProblem`]) and the CARE
//! solver (eqs. 21, 23, 24) on whatever it reads.
//!
//! Input: UTF-8 text, a problem file. Asserted: no panic and no hang; bad input is an
//! error with a message; a solution is finite (S, K, the poles, the residual), its
//! closed-loop poles lie in the open left half-plane (A − BK is stable), and K = R⁻¹BᵀS
//! has the shape m×n.

#![no_main]

use hexadob_design::care_file::CareProblem;
use hexadob_design::riccati::{solve_care, CareSettings};
use libfuzzer_sys::fuzz_target;

/// Most states (and inputs) solved per input: the solve is O(n³) per iteration, and a
/// fuzz input should take milliseconds (the solver's own cap is checked by its tests).
const MAX_STATES: usize = 12;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let p = match CareProblem::from_json_str(text) {
        Ok(p) => p,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            return;
        }
    };
    let settings = CareSettings {
        max_states: MAX_STATES,
        ..CareSettings::default()
    };
    match solve_care(&p.a, &p.b, &p.q, &p.r, &settings) {
        Ok(sol) => {
            let (n, m) = (p.a.nrows(), p.b.ncols());
            assert_eq!(sol.s.shape(), (n, n));
            assert_eq!(sol.k.shape(), (m, n));
            assert!(sol.s.iter().all(|x| x.is_finite()), "S not finite: {sol:?}");
            assert!(sol.k.iter().all(|x| x.is_finite()), "K not finite: {sol:?}");
            assert_eq!(sol.closed_loop_poles.len(), n);
            for pole in &sol.closed_loop_poles {
                assert!(pole.re.is_finite() && pole.im.is_finite(), "{sol:?}");
                assert!(pole.re < 0.0, "closed-loop pole {pole} not stable: {sol:?}");
            }
            assert!(sol.diagnostics.relative_residual.is_finite(), "{sol:?}");
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
});
