//! PX4 multicopter geometry read from its parameters: an airframe script
//! (`param set NAME VALUE` / `param set-default NAME VALUE`, as in PX4's
//! `ROMFS/px4fmu_common/init.d/airframes/*`) or a QGroundControl `.params`
//! export (tab-separated: vehicle id, component id, name, value, type).
//!
//! The parameters read are PX4's control-allocation geometry: `CA_ROTOR_COUNT`
//! and, per rotor n = 0 … count − 1, `CA_ROTORn_PX/PY/PZ` (position, m, FRD
//! body frame), `CA_ROTORn_AX/AY/AZ` (thrust axis, normalised before use),
//! `CA_ROTORn_CT` (thrust coefficient, thrust = CT·u² for the normalised motor
//! command u) and `CA_ROTORn_KM` (moment ratio, m; positive for a
//! counter-clockwise rotor). A parameter the file does not set takes PX4's
//! default from its parameter definitions (`src/modules/control_allocator/
//! module.yaml`): position 0, axis (0, 0, −1), CT 6.5, KM 0.05. As in PX4, a
//! `param set` outranks a `param set-default` of the same parameter wherever
//! it stands, and of two of the same kind the later one counts. Every other
//! line and parameter is ignored.
//!
//! The matrix in PX4's units, [`Px4Geometry::effectiveness`], is
//! [`crate::airframe::effectiveness`] of the file's own CT and KM.

use std::collections::BTreeMap;

use hexadob_design::error::Num;
use nalgebra::{Matrix6xX, Vector3};
use serde::Serialize;
use thiserror::Error;

use crate::airframe::{effectiveness, AirframeSettings, Rotor, RotorSpec};
use crate::toml_input::{shorten, MAX_QUOTE_BYTES};

/// Largest parameter file read: 1 MiB (PX4's full parameter set exported by
/// QGroundControl is about 40 kB).
pub const MAX_PX4_PARAMS_BYTES: usize = 1 << 20;

/// Most rotors PX4's control allocation has (`CA_ROTOR0` … `CA_ROTOR11`).
pub const PX4_MAX_ROTORS: usize = 12;

/// PX4's defaults (module.yaml of control_allocator), in the order PX, PY, PZ, AX, AY, AZ, CT, KM.
pub const PX4_DEFAULTS: [(&str, f64); 8] = [
    ("PX", 0.0),
    ("PY", 0.0),
    ("PZ", 0.0),
    ("AX", 0.0),
    ("AY", 0.0),
    ("AZ", -1.0),
    ("CT", 6.5),
    ("KM", 0.05),
];

/// PX4's ranges of the same parameters (module.yaml's `min`/`max`).
const PX4_RANGES: [(f64, f64); 8] = [
    (-100.0, 100.0),
    (-100.0, 100.0),
    (-100.0, 100.0),
    (-100.0, 100.0),
    (-100.0, 100.0),
    (-100.0, 100.0),
    (0.0, 100.0),
    (-1.0, 1.0),
];

/// Which kind of file was read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Px4Format {
    /// A PX4 airframe script (`param set` / `param set-default` lines).
    AirframeScript,
    /// A QGroundControl parameter export (tab-separated).
    QgcParams,
}

/// Why a parameter file cannot be used. Lines are 1-based.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Px4ParamsError {
    /// The file is larger than [`MAX_PX4_PARAMS_BYTES`].
    #[error("the parameter file has {bytes} bytes, more than the {limit} bytes read")]
    TooLarge {
        /// Its size.
        bytes: usize,
        /// The limit.
        limit: usize,
    },
    /// A line that cannot be read.
    #[error("line {line}: {reason}")]
    Line {
        /// The line.
        line: usize,
        /// Why.
        reason: String,
    },
    /// A parameter whose value cannot be used.
    #[error("line {line}: {parameter}: {reason}")]
    Parameter {
        /// The line that sets it.
        line: usize,
        /// Its name.
        parameter: String,
        /// Why.
        reason: String,
    },
    /// A required parameter is missing, or parameters that are fine alone do not fit together.
    #[error("{parameter}: {reason}")]
    Geometry {
        /// The parameter(s).
        parameter: String,
        /// Why.
        reason: String,
    },
}

/// One rotor as PX4 describes it (defaults filled in).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Px4Rotor {
    /// `CA_ROTORn_PX/PY/PZ`, m.
    pub position_m: [f64; 3],
    /// `CA_ROTORn_AX/AY/AZ` as given (not normalised).
    pub axis: [f64; 3],
    /// `CA_ROTORn_CT`, PX4's normalised thrust coefficient.
    pub ct: f64,
    /// `CA_ROTORn_KM`, m.
    pub km: f64,
}

/// The geometry read from a file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Px4Geometry {
    /// The kind of file.
    pub format: Px4Format,
    /// Rotors 0 … count − 1.
    pub rotors: Vec<Px4Rotor>,
    /// The geometry parameters the file left at PX4's default, e.g. `CA_ROTOR0_AZ`.
    pub defaults_used: Vec<String>,
}

/// A parameter's value and the line that set it.
#[derive(Debug, Clone)]
struct Assigned {
    value_text: String,
    line: usize,
}

/// What a file assigns: `param set` (and QGC values) and `param set-default`,
/// by name (every parameter: the file is at most [`MAX_PX4_PARAMS_BYTES`]).
#[derive(Debug, Default)]
struct Assignments {
    set: BTreeMap<String, Assigned>,
    set_default: BTreeMap<String, Assigned>,
}

impl Assignments {
    fn get(&self, name: &str) -> Option<&Assigned> {
        self.set.get(name).or_else(|| self.set_default.get(name))
    }
}

fn quote(text: &str) -> String {
    shorten(text, MAX_QUOTE_BYTES)
}

/// A QGroundControl export: some line that is not a comment has a tab
/// (its fields are tab-separated; a script's are not).
fn looks_like_qgc(text: &str) -> bool {
    text.lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .any(|l| l.contains('\t'))
}

fn read_script(text: &str) -> Result<Assignments, Px4ParamsError> {
    let mut a = Assignments::default();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let tokens: Vec<&str> = raw.split_whitespace().collect();
        if tokens.len() < 2 || tokens[0] != "param" {
            continue;
        }
        let default = match tokens[1] {
            "set" => false,
            "set-default" => true,
            _ => continue,
        };
        let (Some(name), Some(value)) = (tokens.get(2), tokens.get(3)) else {
            return Err(Px4ParamsError::Line {
                line,
                reason: format!("`param {}` needs a name and a value", tokens[1]),
            });
        };
        if let Some(extra) = tokens.get(4) {
            if !extra.starts_with('#') {
                return Err(Px4ParamsError::Parameter {
                    line,
                    parameter: quote(name),
                    reason: format!(
                        "unexpected text after the value: \"{}\"",
                        quote(&tokens[4..].join(" "))
                    ),
                });
            }
        }
        let map = if default {
            &mut a.set_default
        } else {
            &mut a.set
        };
        map.insert(
            (*name).to_owned(),
            Assigned {
                value_text: (*value).to_owned(),
                line,
            },
        );
    }
    Ok(a)
}

fn read_qgc(text: &str) -> Result<Assignments, Px4ParamsError> {
    let mut a = Assignments::default();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let l = raw.trim_end_matches('\r');
        if l.trim().is_empty() || l.trim_start().starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = l.split('\t').collect();
        if fields.len() != 5 {
            return Err(Px4ParamsError::Line {
                line,
                reason: format!(
                    "expected 5 tab-separated fields (vehicle id, component id, name, value, \
                     type), got {}",
                    fields.len()
                ),
            });
        }
        a.set.insert(
            fields[2].trim().to_owned(),
            Assigned {
                value_text: fields[3].trim().to_owned(),
                line,
            },
        );
    }
    Ok(a)
}

/// Splits `CA_ROTORn_S` into (n, S); `None` for other names (e.g. `CA_ROTOR_COUNT`).
fn rotor_field(name: &str) -> Option<(&str, &str)> {
    let rest = name.strip_prefix("CA_ROTOR")?;
    let (index, suffix) = rest.split_once('_')?;
    if index.is_empty() || !index.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some((index, suffix))
}

/// Reads the geometry of a PX4 airframe script or QGroundControl `.params` export.
pub fn read_px4_params(text: &str) -> Result<Px4Geometry, Px4ParamsError> {
    if text.len() > MAX_PX4_PARAMS_BYTES {
        return Err(Px4ParamsError::TooLarge {
            bytes: text.len(),
            limit: MAX_PX4_PARAMS_BYTES,
        });
    }
    let format = if looks_like_qgc(text) {
        Px4Format::QgcParams
    } else {
        Px4Format::AirframeScript
    };
    let assigned = match format {
        Px4Format::QgcParams => read_qgc(text)?,
        Px4Format::AirframeScript => read_script(text)?,
    };
    let number = |name: &str, a: &Assigned| -> Result<f64, Px4ParamsError> {
        match a.value_text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(Px4ParamsError::Parameter {
                line: a.line,
                parameter: name.to_owned(),
                reason: format!("\"{}\" is not a finite number", quote(&a.value_text)),
            }),
        }
    };
    // Every CA_ROTORn_* name must have a rotor index PX4 knows.
    for map in [&assigned.set, &assigned.set_default] {
        for (name, a) in map {
            if let Some((index, _)) = rotor_field(name) {
                if index.parse::<usize>().map_or(true, |n| n >= PX4_MAX_ROTORS) {
                    return Err(Px4ParamsError::Parameter {
                        line: a.line,
                        parameter: quote(name),
                        reason: format!(
                            "rotor index {} is beyond PX4's {PX4_MAX_ROTORS} rotors \
                             (CA_ROTOR0 … CA_ROTOR11)",
                            quote(index)
                        ),
                    });
                }
            }
        }
    }
    let Some(count_at) = assigned.get("CA_ROTOR_COUNT") else {
        return Err(Px4ParamsError::Geometry {
            parameter: "CA_ROTOR_COUNT".into(),
            reason: "is not set (PX4's default 0 means no rotors)".into(),
        });
    };
    let count_value = number("CA_ROTOR_COUNT", count_at)?;
    if !(count_value.fract() == 0.0 && (1.0..=PX4_MAX_ROTORS as f64).contains(&count_value)) {
        return Err(Px4ParamsError::Parameter {
            line: count_at.line,
            parameter: "CA_ROTOR_COUNT".into(),
            reason: format!(
                "must be a whole number from 1 to {PX4_MAX_ROTORS}, got {}",
                Num(count_value)
            ),
        });
    }
    let count = count_value as usize;
    let mut rotors = Vec::with_capacity(count);
    let mut defaults_used = Vec::new();
    for n in 0..count {
        let mut v = [0.0; 8];
        for (k, ((suffix, default), (lo, hi))) in PX4_DEFAULTS.iter().zip(PX4_RANGES).enumerate() {
            let name = format!("CA_ROTOR{n}_{suffix}");
            v[k] = match assigned.get(&name) {
                None => {
                    defaults_used.push(name);
                    *default
                }
                Some(a) => {
                    let x = number(&name, a)?;
                    if !(lo..=hi).contains(&x) {
                        return Err(Px4ParamsError::Parameter {
                            line: a.line,
                            parameter: name,
                            reason: format!(
                                "{} is outside PX4's range [{}, {}]",
                                Num(x),
                                Num(lo),
                                Num(hi)
                            ),
                        });
                    }
                    x
                }
            };
        }
        let rotor = Px4Rotor {
            position_m: [v[0], v[1], v[2]],
            axis: [v[3], v[4], v[5]],
            ct: v[6],
            km: v[7],
        };
        if Vector3::from(rotor.axis).norm() <= 1e-6 {
            return Err(Px4ParamsError::Geometry {
                parameter: format!("CA_ROTOR{n}_AX/AY/AZ"),
                reason: "give an axis of zero length: the rotor pushes nowhere (PX4 drops it)"
                    .into(),
            });
        }
        if rotor.ct <= 0.0 {
            let line = assigned
                .get(&format!("CA_ROTOR{n}_CT"))
                .map_or(0, |a| a.line);
            return Err(Px4ParamsError::Parameter {
                line,
                parameter: format!("CA_ROTOR{n}_CT"),
                reason: "is 0: the rotor gives no thrust (PX4 drops it); a rotor needs CT > 0"
                    .into(),
            });
        }
        rotors.push(rotor);
    }
    Ok(Px4Geometry {
        format,
        rotors,
        defaults_used,
    })
}

impl Px4Geometry {
    /// The rotors with PX4's CT as thrust coefficient and its KM, axes normalised.
    fn normalised_rotors(&self) -> Vec<Rotor> {
        self.rotors
            .iter()
            .map(|r| Rotor {
                position_m: Vector3::from(r.position_m),
                axis: Vector3::from(r.axis).normalize(),
                thrust_coeff_n_s2: r.ct,
                moment_ratio_m: r.km,
            })
            .collect()
    }

    /// The effectiveness matrix (6×N) in PX4's units: the file's CT and KM
    /// (rows roll, pitch, yaw moment and thrust x, y, z per unit u²).
    pub fn effectiveness(&self) -> Matrix6xX<f64> {
        effectiveness(&self.normalised_rotors())
    }

    /// True if every rotor has the same CT.
    pub fn equal_thrust_coefficients(&self) -> bool {
        self.rotors.iter().all(|r| r.ct == self.rotors[0].ct)
    }

    /// The `[airframe]` section of these rotors. With `thrust_coeff_n_s2` (the
    /// SI coefficient, N per (rad/s)², of rotor 0) each rotor's is that times
    /// its CT over rotor 0's; without it the rotors take `[vehicle]`'s (so their
    /// CT must be equal for the section to mean the file).
    pub fn airframe_settings(&self, thrust_coeff_n_s2: Option<f64>) -> AirframeSettings {
        let ct0 = self.rotors[0].ct;
        AirframeSettings {
            rotor: self
                .rotors
                .iter()
                .map(|r| RotorSpec {
                    position_m: r.position_m,
                    axis: r.axis,
                    thrust_coeff_n_s2: thrust_coeff_n_s2.map(|b| b * (r.ct / ct0)),
                    moment_ratio_m: r.km,
                })
                .collect(),
            ..AirframeSettings::default()
        }
    }
}

/// `[airframe]` as TOML to paste into a scenario.
pub fn airframe_toml(settings: &AirframeSettings) -> Result<String, toml::ser::Error> {
    #[derive(Serialize)]
    struct Doc<'a> {
        airframe: &'a AirframeSettings,
    }
    toml::to_string(&Doc { airframe: settings })
}
