//! `controller.fault_handling`: "none" by default, "known" and "observer"
//! accepted, any other value refused with the field in the message.

use hexadob_sim::faults::FaultHandling;
use hexadob_sim::Scenario;

#[test]
fn fault_handling_defaults_to_none_and_refuses_unknown_values() {
    let s = Scenario::from_toml_str("").unwrap();
    assert_eq!(s.controller.fault_handling, FaultHandling::None);
    let s = Scenario::from_toml_str("[controller]\nfault_handling = \"known\"\n").unwrap();
    assert_eq!(s.controller.fault_handling, FaultHandling::Known);
    let s = Scenario::from_toml_str("[controller]\nfault_handling = \"observer\"\n").unwrap();
    assert_eq!(s.controller.fault_handling, FaultHandling::Observer);
    let e = Scenario::from_toml_str("[controller]\nfault_handling = \"observe\"\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("fault_handling"), "{e}");
    assert!(
        e.contains("unknown variant `observe`, expected one of `none`, `known`, `observer`"),
        "{e}"
    );
}
