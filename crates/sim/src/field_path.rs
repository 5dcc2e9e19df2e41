//! Paths to the fields of a scenario, as `[[dispersion]]` names them:
//! `uncertainty.vehicle.inertia`, `disturbance.sine[0].phase_rad`,
//! `controller.q_diag[8]`.
//!
//! A path is a key followed by `.key` and `[index]` steps (keys of letters,
//! digits, `_` and `-`; indices 0-based). It is resolved on the scenario's
//! serde value (the [`toml::Value`] the scenario serialises to, every key
//! written out), so every field of every section is reachable without a list
//! of names kept by hand, and a new field is reachable the day it is added.
//! Resolution errors say which step failed and what is there instead (the
//! keys of the table, the length of the array, the type of the value).

use toml::Value;

/// Longest path accepted, bytes.
pub const MAX_PATH_BYTES: usize = 256;

/// One step of a [`FieldPath`].
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Segment {
    /// `.key` (or the leading key).
    Key(String),
    /// `[index]`, 0-based.
    Index(usize),
}

/// A parsed field path.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FieldPath {
    segments: Vec<Segment>,
}

impl FieldPath {
    /// Parses `text`; the error says what is wrong and where.
    pub fn parse(text: &str) -> Result<Self, String> {
        if text.is_empty() {
            return Err("is empty: name a field such as \"uncertainty.input_gain_scale\"".into());
        }
        if text.len() > MAX_PATH_BYTES {
            return Err(format!(
                "is {} bytes long, more than the {MAX_PATH_BYTES} allowed",
                text.len()
            ));
        }
        let bytes = text.as_bytes();
        let mut segments = Vec::new();
        let mut i = 0;
        let key_char = |b: u8| b.is_ascii_alphanumeric() || b == b'_' || b == b'-';
        while i < bytes.len() {
            let starts_key = i == 0 || bytes[i] == b'.';
            if starts_key {
                let from = if i == 0 { 0 } else { i + 1 };
                let mut to = from;
                while to < bytes.len() && key_char(bytes[to]) {
                    to += 1;
                }
                if to == from {
                    return Err(format!("\"{text}\": expected a key at byte {from}"));
                }
                segments.push(Segment::Key(text[from..to].to_owned()));
                i = to;
            } else if bytes[i] == b'[' {
                let from = i + 1;
                let mut to = from;
                while to < bytes.len() && bytes[to].is_ascii_digit() {
                    to += 1;
                }
                if to == from || to >= bytes.len() || bytes[to] != b']' {
                    return Err(format!(
                        "\"{text}\": expected an index such as [0] at byte {i}"
                    ));
                }
                let index = text[from..to]
                    .parse::<usize>()
                    .map_err(|_| format!("\"{text}\": index {} is too large", &text[from..to]))?;
                segments.push(Segment::Index(index));
                i = to + 1;
            } else {
                return Err(format!(
                    "\"{text}\": unexpected character {:?} at byte {i} (a path is key.key[index])",
                    char::from(bytes[i])
                ));
            }
        }
        Ok(Self { segments })
    }

    /// The steps.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The first key.
    pub fn root_key(&self) -> &str {
        match self.segments.first() {
            Some(Segment::Key(k)) => k,
            _ => "",
        }
    }

    /// The last key of the path (`phase_rad` of `disturbance.sine[0].phase_rad[1]`).
    pub fn last_key(&self) -> &str {
        self.segments
            .iter()
            .rev()
            .find_map(|s| match s {
                Segment::Key(k) => Some(k.as_str()),
                Segment::Index(_) => None,
            })
            .unwrap_or("")
    }

    /// The last step and the path before it (`None` for the empty path).
    pub fn split_last(&self) -> Option<(&Segment, FieldPath)> {
        let (last, parent) = self.segments.split_last()?;
        Some((
            last,
            Self {
                segments: parent.to_vec(),
            },
        ))
    }

    /// This path followed by `[index]`.
    pub fn with_index(&self, index: usize) -> Self {
        let mut segments = self.segments.clone();
        segments.push(Segment::Index(index));
        Self { segments }
    }

    /// Whether `self` equals `other` or one lies inside the other.
    pub fn overlaps(&self, other: &Self) -> bool {
        let n = self.segments.len().min(other.segments.len());
        self.segments[..n] == other.segments[..n]
    }

    /// The value at this path in `root`.
    pub fn resolve<'a>(&self, root: &'a Value) -> Result<&'a Value, ResolveError> {
        let mut here = root;
        for (depth, segment) in self.segments.iter().enumerate() {
            here = step(here, segment).map_err(|kind| ResolveError {
                at: self.prefix(depth),
                kind,
            })?;
        }
        Ok(here)
    }

    /// The value at this path in `root`, mutably.
    pub fn resolve_mut<'a>(&self, root: &'a mut Value) -> Result<&'a mut Value, ResolveError> {
        let mut here = root;
        for (depth, segment) in self.segments.iter().enumerate() {
            let prefix = self.prefix(depth);
            // Checked on the shared reference first, so the error can describe the value.
            if let Err(kind) = step(here, segment) {
                return Err(ResolveError { at: prefix, kind });
            }
            here = match (here, segment) {
                (Value::Table(t), Segment::Key(k)) => t.get_mut(k),
                (Value::Array(a), Segment::Index(i)) => a.get_mut(*i),
                _ => None,
            }
            .ok_or(ResolveError {
                at: prefix,
                kind: ResolveErrorKind::Missing,
            })?;
        }
        Ok(here)
    }

    /// The text of the first `depth` steps ("" for none).
    fn prefix(&self, depth: usize) -> String {
        Self {
            segments: self.segments[..depth].to_vec(),
        }
        .to_string()
    }
}

impl std::fmt::Display for FieldPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (i, s) in self.segments.iter().enumerate() {
            match s {
                Segment::Key(k) if i == 0 => f.write_str(k)?,
                Segment::Key(k) => write!(f, ".{k}")?,
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// Why a path does not resolve: the step at `at` (the path before it) failed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ResolveError {
    /// The resolved part of the path before the failing step ("" at the root).
    pub at: String,
    /// What failed.
    pub kind: ResolveErrorKind,
}

/// What failed in a [`ResolveError`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ResolveErrorKind {
    /// The table has no such key; its keys, sorted.
    UnknownKey {
        /// The key asked for.
        key: String,
        /// The keys the table has.
        known: Vec<String>,
    },
    /// The index is past the end of the array.
    OutOfRange {
        /// The index asked for.
        index: usize,
        /// The array's length.
        len: usize,
    },
    /// A key was asked of a value that is not a table, or an index of one that is
    /// not an array.
    WrongKind {
        /// The step asked for (`.key` or `[i]`).
        step: String,
        /// What the value is (`an array of 3`, `a number`...).
        found: String,
    },
    /// The value vanished between the check and the step (cannot happen).
    Missing,
}

impl std::fmt::Display for ResolveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let at = if self.at.is_empty() {
            "the scenario".to_owned()
        } else {
            format!("`{}`", self.at)
        };
        match &self.kind {
            ResolveErrorKind::UnknownKey { key, known } => write!(
                f,
                "{at} has no field `{key}` (its fields: {})",
                known.join(", ")
            ),
            ResolveErrorKind::OutOfRange { index, len: 0 } => {
                write!(f, "{at} has no entries, so no [{index}]")
            }
            ResolveErrorKind::OutOfRange { index, len } => write!(
                f,
                "{at} has {len} entries (indices 0 to {}), so no [{index}]",
                len - 1
            ),
            ResolveErrorKind::WrongKind { step, found } => {
                write!(f, "{at} is {found}, so it has no {step}")
            }
            ResolveErrorKind::Missing => write!(f, "{at} cannot be reached"),
        }
    }
}

/// What `value` is, in words, for error messages.
pub fn describe(value: &Value) -> String {
    match value {
        Value::String(_) => "a string".into(),
        Value::Integer(_) => "an integer".into(),
        Value::Float(_) => "a number".into(),
        Value::Boolean(_) => "a boolean".into(),
        Value::Datetime(_) => "a date".into(),
        Value::Array(a) => format!("an array of {} entries", a.len()),
        Value::Table(_) => "a table".into(),
    }
}

fn step<'a>(here: &'a Value, segment: &Segment) -> Result<&'a Value, ResolveErrorKind> {
    match (here, segment) {
        (Value::Table(t), Segment::Key(k)) => t.get(k).ok_or_else(|| {
            let mut known: Vec<String> = t.keys().cloned().collect();
            known.sort();
            ResolveErrorKind::UnknownKey {
                key: k.clone(),
                known,
            }
        }),
        (Value::Array(a), Segment::Index(i)) => a.get(*i).ok_or(ResolveErrorKind::OutOfRange {
            index: *i,
            len: a.len(),
        }),
        (other, Segment::Key(k)) => Err(ResolveErrorKind::WrongKind {
            step: format!("field `{k}`"),
            found: describe(other),
        }),
        (other, Segment::Index(i)) => Err(ResolveErrorKind::WrongKind {
            step: format!("index [{i}]"),
            found: describe(other),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value() -> Value {
        toml::from_str(
            r#"
            a = 1.5
            [u]
            v = [1.0, 2.0, 3.0]
            [[d.sine]]
            phase = [0.0, 0.1, 0.2]
            "#,
        )
        .unwrap()
    }

    #[test]
    fn paths_parse_and_print_back() {
        for text in ["a", "u.v", "u.v[2]", "d.sine[0].phase", "x-y_z.k[10][3]"] {
            assert_eq!(FieldPath::parse(text).unwrap().to_string(), text);
        }
        let p = FieldPath::parse("d.sine[0].phase[1]").unwrap();
        assert_eq!(
            p.segments(),
            &[
                Segment::Key("d".into()),
                Segment::Key("sine".into()),
                Segment::Index(0),
                Segment::Key("phase".into()),
                Segment::Index(1)
            ]
        );
        assert_eq!(p.root_key(), "d");
        assert_eq!(p.last_key(), "phase");
    }

    #[test]
    fn malformed_paths_are_refused_with_the_place() {
        for (text, says) in [
            ("", "is empty"),
            ("a.", "expected a key at byte 2"),
            (".a", "expected a key at byte 0"),
            ("a[", "expected an index"),
            ("a[x]", "expected an index"),
            ("a[1", "expected an index"),
            ("a b", "unexpected character ' ' at byte 1"),
            ("a[99999999999999999999999]", "too large"),
        ] {
            let e = FieldPath::parse(text).unwrap_err();
            assert!(e.contains(says), "{text:?}: {e}");
        }
        let long = "a".repeat(MAX_PATH_BYTES + 1);
        assert!(FieldPath::parse(&long).unwrap_err().contains("257 bytes"));
        assert!(FieldPath::parse(&"a".repeat(MAX_PATH_BYTES)).is_ok());
    }

    #[test]
    fn paths_resolve_and_failures_say_what_is_there() {
        let mut v = value();
        let get = |t: &str| FieldPath::parse(t).unwrap().resolve(&v).cloned();
        assert_eq!(get("a"), Ok(Value::Float(1.5)));
        assert_eq!(get("u.v[1]"), Ok(Value::Float(2.0)));
        assert_eq!(get("d.sine[0].phase[2]"), Ok(Value::Float(0.2)));
        let msg = |t: &str| {
            FieldPath::parse(t)
                .unwrap()
                .resolve(&value())
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            msg("b"),
            "the scenario has no field `b` (its fields: a, d, u)"
        );
        assert_eq!(msg("u.w"), "`u` has no field `w` (its fields: v)");
        assert_eq!(
            msg("u.v[3]"),
            "`u.v` has 3 entries (indices 0 to 2), so no [3]"
        );
        assert_eq!(
            msg("d.sine[0].phase[1].x"),
            "`d.sine[0].phase[1]` is a number, so it has no field `x`"
        );
        assert_eq!(msg("u[0]"), "`u` is a table, so it has no index [0]");
        assert_eq!(
            msg("u.v.x"),
            "`u.v` is an array of 3 entries, so it has no field `x`"
        );

        let p = FieldPath::parse("d.sine[0].phase[1]").unwrap();
        *p.resolve_mut(&mut v).unwrap() = Value::Float(9.0);
        assert_eq!(p.resolve(&v), Ok(&Value::Float(9.0)));
        let bad = FieldPath::parse("d.sine[1]").unwrap();
        assert_eq!(
            bad.resolve_mut(&mut v).unwrap_err(),
            bad.resolve(&v).unwrap_err()
        );
        let empty: Value = toml::from_str("e = []").unwrap();
        assert_eq!(
            FieldPath::parse("e[0]")
                .unwrap()
                .resolve(&empty)
                .unwrap_err()
                .to_string(),
            "`e` has no entries, so no [0]"
        );
    }

    #[test]
    fn overlap_is_prefix_or_equal() {
        let p = |t| FieldPath::parse(t).unwrap();
        assert!(p("u.v").overlaps(&p("u.v[1]")));
        assert!(p("u.v[1]").overlaps(&p("u.v")));
        assert!(p("u.v").overlaps(&p("u.v")));
        assert!(!p("u.v[0]").overlaps(&p("u.v[1]")));
        assert!(!p("u.v").overlaps(&p("u.w")));
        assert_eq!(p("u.v").with_index(2), p("u.v[2]"));
    }
}
