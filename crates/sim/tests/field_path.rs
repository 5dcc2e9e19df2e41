//! Field paths on the scenario's serde value: every number of the scenario is
//! reachable by its path and dispersible, paths print back as parsed, and a path
//! that does not resolve says where it stops (property tests).

use hexadob_sim::dispersion::{DispersionSpec, Dispersions, DistributionName};
use hexadob_sim::field_path::FieldPath;
use hexadob_sim::Scenario;
use proptest::prelude::*;
use toml::Value;

/// A scenario with every kind of section filled, including arrays of tables.
fn scenario() -> Scenario {
    Scenario::from_toml_str(
        r#"
        [actuators]
        model = "rotors"
        motor_time_constant_s = 0.02
        [[disturbance.sine]]
        amplitude = [70.0, 60.0, 5000.0]
        frequency_rad_s = [1.2, 1.2, 0.5]
        [[disturbance.constant]]
        value = [1.0, 2.0, 3.0]
        [[disturbance.step]]
        time_s = 1.0
        value = [1.0, 2.0, 3.0]
        [[disturbance.gust]]
        std_dev = [1.0, 1.0, 1.0]
        correlation_time_s = [0.5, 0.5, 0.5]
        [reference]
        kind = "square"
        [simulation]
        duration_s = 1.0
        settle_time_s = 0.5
        "#,
    )
    .expect("scenario")
}

/// Every numeric leaf (scalar or array entry) of `value`, with its path text.
fn leaves(value: &Value, prefix: &str, out: &mut Vec<(String, Value)>) {
    match value {
        Value::Table(t) => {
            for (k, v) in t {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaves(v, &p, out);
            }
        }
        Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                leaves(v, &format!("{prefix}[{i}]"), out);
            }
        }
        Value::Float(_) | Value::Integer(_) => out.push((prefix.to_owned(), value.clone())),
        _ => {}
    }
}

fn all_leaves() -> (Value, Vec<(String, Value)>) {
    let value = Value::try_from(scenario()).expect("serialises");
    let mut out = Vec::new();
    leaves(&value, "", &mut out);
    (value, out)
}

/// Every number of the scenario can be dispersed by its path (here with the one
/// choice of its own value, which leaves the scenario as it is), with no list of
/// fields kept anywhere: only the seeds and the `[failure]` limits are refused.
#[test]
fn every_number_of_the_scenario_is_dispersible_by_its_path() {
    let base = scenario();
    let (_, leaves) = all_leaves();
    assert!(leaves.len() > 80, "{} numbers", leaves.len());
    for (path, value) in &leaves {
        let v = match value {
            Value::Float(x) => *x,
            Value::Integer(i) => *i as f64,
            _ => unreachable!(),
        };
        let mut s = base.clone();
        s.dispersion.push(DispersionSpec {
            field: path.clone(),
            distribution: DistributionName::Choice,
            per_axis: None,
            low: None,
            high: None,
            mean: None,
            std_dev: None,
            values: Some(vec![v]),
            weights: None,
        });
        let result = Dispersions::new(&s);
        if path.ends_with(".seed") {
            let e = result.expect_err(path).to_string();
            assert!(e.contains("is a seed"), "{path}: {e}");
            continue;
        }
        if path.starts_with("failure.") {
            let e = result.expect_err(path).to_string();
            assert!(e.contains("[failure] cannot be dispersed"), "{path}: {e}");
            continue;
        }
        let d = result.unwrap_or_else(|e| panic!("{path}: {e}"));
        assert_eq!(d.columns(), std::slice::from_ref(path));
        assert_eq!(d.apply(&[v]).expect(path), base, "{path}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// A leaf's path parses, prints back, resolves to the leaf, and writes it.
    #[test]
    fn leaf_paths_resolve_to_their_leaf(pick in any::<prop::sample::Index>(), x in -1e6f64..1e6) {
        let (mut value, leaves) = all_leaves();
        let (text, leaf) = &leaves[pick.index(leaves.len())];
        let path = FieldPath::parse(text).unwrap();
        prop_assert_eq!(&path.to_string(), text);
        prop_assert_eq!(path.resolve(&value).unwrap(), leaf);
        *path.resolve_mut(&mut value).unwrap() = Value::Float(x);
        prop_assert_eq!(path.resolve(&value).unwrap(), &Value::Float(x));
        // One step further fails at the leaf itself.
        let deeper = FieldPath::parse(&format!("{text}.x")).unwrap();
        let e = deeper.resolve(&value).unwrap_err();
        prop_assert_eq!(&e.at, text);
        prop_assert!(e.to_string().contains("is a number, so it has no field `x`"), "{}", e);
    }

    /// A path with a wrong key stops at the step before it, and says so.
    #[test]
    fn a_wrong_key_stops_where_it_goes_wrong(pick in any::<prop::sample::Index>(), cut in any::<prop::sample::Index>()) {
        let (value, leaves) = all_leaves();
        let (text, _) = &leaves[pick.index(leaves.len())];
        let path = FieldPath::parse(text).unwrap();
        let keys: Vec<usize> = path.segments().iter().enumerate()
            .filter(|(_, s)| matches!(s, hexadob_sim::field_path::Segment::Key(_)))
            .map(|(i, _)| i).collect();
        let at = keys[cut.index(keys.len())];
        let mut segments = path.segments().to_vec();
        segments[at] = hexadob_sim::field_path::Segment::Key("no_such_key".into());
        let text2: String = FieldPath::parse(&segments.iter().enumerate().map(|(i, s)| match s {
            hexadob_sim::field_path::Segment::Key(k) if i == 0 => k.clone(),
            hexadob_sim::field_path::Segment::Key(k) => format!(".{k}"),
            hexadob_sim::field_path::Segment::Index(n) => format!("[{n}]"),
        }).collect::<String>()).unwrap().to_string();
        let wrong = FieldPath::parse(&text2).unwrap();
        let e = wrong.resolve(&value).unwrap_err();
        prop_assert!(text.starts_with(&e.at), "{} vs {}", text, e.at);
        prop_assert!(e.to_string().contains("has no field `no_such_key`"), "{}", e);
    }

    /// Any text either parses to a path that prints back and parses the same, or is
    /// refused with a reason; it never panics.
    #[test]
    fn any_text_parses_or_is_refused(text in "[a-z_.\\[\\]0-9 -]{0,40}") {
        match FieldPath::parse(&text) {
            Ok(p) => {
                let printed = p.to_string();
                prop_assert_eq!(FieldPath::parse(&printed).unwrap(), p);
            }
            Err(reason) => prop_assert!(!reason.is_empty()),
        }
    }
}
