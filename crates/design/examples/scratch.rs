use hexadob_design::riccati::{solve_care, CareSettings};
use nalgebra::DMatrix;
fn main() {
    let n = 30;
    let a = DMatrix::from_fn(n, n, |i, j| if j == i + 1 { 1.0 } else { 0.0 });
    let mut b = DMatrix::zeros(n, 1);
    b[(n - 1, 0)] = 1.0;
    let mut q = DMatrix::zeros(n, n);
    q[(0, 0)] = 1.0;
    let r = DMatrix::from_element(1, 1, 1.0);
    for checks in [true, false] {
        let t = std::time::Instant::now();
        let s = CareSettings {
            structural_checks: checks,
            ..Default::default()
        };
        let sol = solve_care(&a, &b, &q, &r, &s).unwrap();
        println!(
            "checks={checks} {:?} iters {}",
            t.elapsed(),
            sol.diagnostics.iterations
        );
    }
    // random dense
    let mut seed = 1u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let a = DMatrix::from_fn(n, n, |_, _| rnd());
    let b = DMatrix::from_fn(n, 3, |_, _| rnd());
    let c = DMatrix::from_fn(3, n, |_, _| rnd());
    let q = c.transpose() * c;
    let r = DMatrix::identity(3, 3);
    for checks in [true, false] {
        let t = std::time::Instant::now();
        let s = CareSettings {
            structural_checks: checks,
            ..Default::default()
        };
        let sol = solve_care(&a, &b, &q, &r, &s).unwrap();
        println!(
            "random checks={checks} {:?} {:?}",
            t.elapsed(),
            sol.diagnostics
        );
    }
}
