//! What `hexadob airframe` prints of a PX4 geometry ([`Px4Geometry`]): its
//! effectiveness matrix in PX4's units and the `[airframe]` section to paste
//! into a scenario (SI with a thrust coefficient), as text or JSON.

use hexadob_sim::px4_params::{airframe_toml, Px4Format, Px4Geometry};

/// Why the summary cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum AirframeSummaryError {
    /// The `[airframe]` section cannot be encoded.
    #[error("writing [airframe]")]
    Toml(#[source] toml::ser::Error),
    /// The JSON cannot be encoded.
    #[error("writing JSON")]
    Json(#[source] serde_json::Error),
}

/// Names of the rows of the effectiveness matrix.
const ROWS: [&str; 6] = [
    "roll_moment",
    "pitch_moment",
    "yaw_moment",
    "thrust_x",
    "thrust_y",
    "thrust_z",
];

/// The `[airframe]` TOML, or why it is not given.
fn section(
    g: &Px4Geometry,
    si: Option<f64>,
) -> Result<Result<String, String>, AirframeSummaryError> {
    if si.is_none() && !g.equal_thrust_coefficients() {
        return Ok(Err(
            "the rotors' CT differ: pass --thrust-coeff-n-s2 to write each rotor's SI \
             coefficient"
                .to_owned(),
        ));
    }
    let toml = airframe_toml(&g.airframe_settings(si)).map_err(AirframeSummaryError::Toml)?;
    let mut header = match si {
        Some(b) => {
            format!("# From PX4 CA_ROTOR* parameters; thrust coefficients in SI (rotor 0: {b:e} N s^2).\n")
        }
        None => "# From PX4 CA_ROTOR* parameters; the rotors take [vehicle] thrust_coeff_n_s2\n\
                 # (pass --thrust-coeff-n-s2 to write it here).\n"
            .to_owned(),
    };
    if g.rotors.len() == 6 {
        header.push_str(&format!(
            "# The six-rotor flight mixer needs [vehicle] thrust_coeff_n_s2 = {} and\n\
             # torque_coeff_nm_s2 = that times |KM| = {} (0.1 % tolerance).\n",
            si.map_or("the rotors' b".to_owned(), |b| format!("{b:e}")),
            g.rotors[0].km.abs()
        ));
    } else {
        header.push_str(&format!(
            "# Not flyable yet: the flight controller's mixer supports 6 rotors; {}-rotor allocation is not built yet.\n",
            g.rotors.len()
        ));
    }
    Ok(Ok(format!("{header}{toml}")))
}

fn format_name(f: Px4Format) -> &'static str {
    match f {
        Px4Format::AirframeScript => "PX4 airframe script",
        Px4Format::QgcParams => "QGroundControl parameter export",
    }
}

/// What `hexadob airframe` prints: the rotor count and file kind, the
/// effectiveness matrix in PX4's units, and the `[airframe]` section (or
/// why there is none). `si`: rotor 0's SI thrust coefficient, N s².
pub fn text(g: &Px4Geometry, si: Option<f64>) -> Result<String, AirframeSummaryError> {
    let e = g.effectiveness();
    let mut s = format!(
        "{} rotors ({}); PX4 defaults used for {} parameter(s)\n\n\
         Effectiveness matrix (PX4 units: the file's CT and KM; columns rotor 0..{}):\n",
        g.rotors.len(),
        format_name(g.format),
        g.defaults_used.len(),
        g.rotors.len() - 1
    );
    for (i, name) in ROWS.iter().enumerate() {
        s.push_str(&format!("  {name:<13}"));
        for j in 0..e.ncols() {
            s.push_str(&format!(" {:>10.4}", e[(i, j)] + 0.0));
        }
        s.push('\n');
    }
    s.push('\n');
    match section(g, si)? {
        Ok(toml) => s.push_str(&toml),
        Err(why) => s.push_str(&format!("# No [airframe] section: {why}.\n")),
    }
    Ok(s)
}

/// What `hexadob airframe --json` prints (`effectiveness`: 6 rows × N
/// columns), with a final newline.
pub fn json(g: &Px4Geometry, si: Option<f64>) -> Result<String, AirframeSummaryError> {
    let e = g.effectiveness();
    let rows: Vec<Vec<f64>> = (0..6)
        .map(|i| (0..e.ncols()).map(|j| e[(i, j)] + 0.0).collect())
        .collect();
    let (toml, note) = match section(g, si)? {
        Ok(t) => (Some(t), None),
        Err(why) => (None, Some(why)),
    };
    let doc = serde_json::json!({
        "format": g.format,
        "rotor_count": g.rotors.len(),
        "rows": ROWS,
        "units": "PX4: moments and thrust per unit of the normalised command squared, from the file's CT and KM",
        "effectiveness": rows,
        "rotors": g.rotors,
        "defaults_used": g.defaults_used,
        "airframe_toml": toml,
        "airframe_toml_note": note,
    });
    Ok(serde_json::to_string_pretty(&doc).map_err(AirframeSummaryError::Json)? + "\n")
}
