//! What `hexadob airframe` prints of a PX4 geometry ([`Px4Geometry`]): its
//! effectiveness matrix in PX4's units and the `[airframe]` section to paste
//! into a scenario (SI with a thrust coefficient), as text or JSON; and the
//! single-failure survivability table of the named layouts
//! ([`hexadob_sim::survivability`]).

use hexadob_sim::px4_params::{airframe_toml, Px4Format, Px4Geometry};
use hexadob_sim::survivability::{Authority, Survivability};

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

/// Where the vehicle of a survivability table comes from, for its header.
pub struct SurvivabilitySource<'a> {
    /// E.g. "preset hexa-x-550".
    pub origin: &'a str,
    /// m·g, N.
    pub weight_n: f64,
    /// ω_min, ω_max, rad/s.
    pub speed_range_rad_s: (f64, f64),
}

fn fmt_rho(x: f64) -> String {
    if x == 0.0 {
        "0".to_owned()
    } else {
        format!("{x:.4}")
    }
}

fn rotor_list(s: &Survivability, pick: impl Fn(&Authority) -> bool) -> String {
    let ids: Vec<String> = s
        .single_failures
        .iter()
        .filter(|a| pick(a))
        .filter_map(|a| a.failed_rotor.map(|r| r.to_string()))
        .collect();
    if ids.is_empty() {
        "none".to_owned()
    } else if ids.len() == s.single_failures.len() {
        "all".to_owned()
    } else {
        ids.join(", ")
    }
}

/// What `hexadob airframe --survivability` prints: per layout, ρ intact and
/// the single failures after which hover keeps full attitude control (ρ > 0
/// with yaw) and roll/pitch control (ρ > 0 without yaw), then ρ per failure.
pub fn survivability_text(src: &SurvivabilitySource, table: &[Survivability]) -> String {
    let mut s = format!(
        "Single rotor failures at hover: available control authority index ρ (Du, Quan, Cai 2015),\n\
         the distance from (m·g, 0, 0, 0) to the boundary of the attainable set (N and N·m; > 0: hover\n\
         with control of every axis). Vehicle of {}: m·g = {:.3} N, ω in [{}, {}] rad/s.\n\n",
        src.origin, src.weight_n, src.speed_range_rad_s.0, src.speed_range_rad_s.1
    );
    s.push_str("| layout | ρ intact (with yaw / without) | survivable with yaw | survivable without yaw |\n");
    s.push_str("|---|---|---|---|\n");
    for t in table {
        s.push_str(&format!(
            "| {} | {} / {} | {} | {} |\n",
            t.airframe,
            fmt_rho(t.intact.acai_with_yaw),
            fmt_rho(t.intact.acai_without_yaw),
            rotor_list(t, Authority::survivable_with_yaw),
            rotor_list(t, Authority::survivable_without_yaw),
        ));
    }
    s.push_str("\nρ with yaw after rotor i stops (i = 1..N):\n");
    for t in table {
        let values: Vec<String> = t
            .single_failures
            .iter()
            .map(|a| fmt_rho(a.acai_with_yaw))
            .collect();
        s.push_str(&format!("  {:<10} {}\n", t.airframe, values.join("  ")));
    }
    s
}

/// What `hexadob airframe --survivability --json` prints, with a final newline.
pub fn survivability_json(
    src: &SurvivabilitySource,
    table: &[Survivability],
) -> Result<String, AirframeSummaryError> {
    let doc = serde_json::json!({
        "index": "available control authority index (Du, Quan, Cai 2015) at hover, N and N·m",
        "origin": src.origin,
        "weight_n": src.weight_n,
        "speed_min_rad_s": src.speed_range_rad_s.0,
        "speed_max_rad_s": src.speed_range_rad_s.1,
        "layouts": table,
    });
    Ok(serde_json::to_string_pretty(&doc).map_err(AirframeSummaryError::Json)? + "\n")
}
