//! The collective direction after a failure (`reallocation::collective_direction`)
//! on a case worked by hand where the least squares leaves two working rotors
//! with no share, so the floor of `MIN_COLLECTIVE_SHARE` of the largest binds.

use hexadob_control::mixer::{effectiveness, RotorGeometry, MIN_COLLECTIVE_SHARE};
use hexadob_control::reallocation::{collective_direction, reduced_allocation, ReachableAxes};

/// PX4's hexa-X: 90° CW, −90° CCW, −30° CW, 150° CCW, 30° CCW, −150° CW.
fn hexa_x() -> RotorGeometry<f64, 6> {
    RotorGeometry {
        angle_rad: [90f64, -90.0, -30.0, 150.0, 30.0, -150.0].map(f64::to_radians),
        arm_ratio: [1.0; 6],
        spin: [-1.0, 1.0, -1.0, 1.0, 1.0, -1.0],
    }
}

/// Rotors 1 and 4 (90° and 150°) out. By hand, on rotors 2 (−90°), 3 (−30°),
/// 5 (30°), 6 (−150°) with roll sin θ and pitch cos θ: pitch zero gives
/// x₆ = x₃ + x₅, roll zero then x₂ = −x₃, thrust one x₃ + 2x₅ = 1. With x₃ = s
/// the squared norm is 2.5s² + 0.5, least at s = 0: n = (0, 0, 0, 0, ½, ½),
/// the collective carried by the opposite pair 5, 6 alone (M_r keeps rank 4,
/// and its yaw row, x₂ − x₃ + x₅ − x₆ = −3s, gives the same s = 0). The floor lifts
/// rotors 2 and 3 to MIN_COLLECTIVE_SHARE·½; the failed ones stay 0.
#[test]
fn the_floor_lifts_the_rotors_the_least_squares_leaves_without_a_share() {
    let failed = 0b1001;
    let r = reduced_allocation(&effectiveness(&hexa_x()), failed);
    assert_eq!(r.axes, ReachableAxes::All);
    let n = collective_direction(&r.effectiveness, failed, MIN_COLLECTIVE_SHARE);
    let floor = MIN_COLLECTIVE_SHARE * 0.5;
    let want = [0.0, floor, floor, 0.0, 0.5, 0.5];
    for (got, want) in n.iter().zip(want) {
        assert!((got - want).abs() < 1e-15, "{n:?}");
    }
    // Another floor fraction scales the lifted shares alike.
    let n = collective_direction(&r.effectiveness, failed, 0.25);
    let want = [0.0, 0.125, 0.125, 0.0, 0.5, 0.5];
    for (got, want) in n.iter().zip(want) {
        assert!((got - want).abs() < 1e-15, "{n:?}");
    }
}
