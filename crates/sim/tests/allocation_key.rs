//! `controller.allocation`: "pseudo-inverse" by default (and then absent
//! from the written scenario), the other two accepted and passed to the
//! flight code, any other value refused with the field in the message.

use hexadob_control::AllocationMethod;
use hexadob_sim::allocation::AllocationName;
use hexadob_sim::Scenario;

#[test]
fn allocation_defaults_to_the_pseudo_inverse_and_refuses_unknown_values() {
    let s = Scenario::from_toml_str("").unwrap();
    assert_eq!(s.controller.allocation, AllocationName::PseudoInverse);
    assert_eq!(
        s.controller.allocation.method::<f64>(),
        AllocationMethod::PseudoInverse
    );
    for (text, name) in [
        (
            "sequential-desaturation",
            AllocationName::SequentialDesaturation,
        ),
        (
            "weighted-least-squares",
            AllocationName::WeightedLeastSquares,
        ),
        ("pseudo-inverse", AllocationName::PseudoInverse),
    ] {
        let s =
            Scenario::from_toml_str(&format!("[controller]\nallocation = \"{text}\"\n")).unwrap();
        assert_eq!(s.controller.allocation, name);
    }
    assert!(matches!(
        AllocationName::WeightedLeastSquares.method::<f32>(),
        AllocationMethod::WeightedLeastSquares(_)
    ));
    let e = Scenario::from_toml_str("[controller]\nallocation = \"wls\"\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("allocation"), "{e}");
    assert!(
        e.contains(
            "unknown variant `wls`, expected one of `pseudo-inverse`, \
             `sequential-desaturation`, `weighted-least-squares`"
        ),
        "{e}"
    );
}

#[test]
fn the_default_is_not_written_and_the_others_round_trip() {
    let s = Scenario::from_toml_str("").unwrap();
    assert!(!s.to_toml_string().unwrap().contains("allocation"));
    let s =
        Scenario::from_toml_str("[controller]\nallocation = \"weighted-least-squares\"\n").unwrap();
    let text = s.to_toml_string().unwrap();
    assert!(
        text.contains("allocation = \"weighted-least-squares\""),
        "{text}"
    );
    assert_eq!(Scenario::from_toml_str(&text).unwrap(), s);
}
