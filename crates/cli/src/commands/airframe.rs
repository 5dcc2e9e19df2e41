//! `hexadob airframe --px4-params FILE [--json] [--thrust-coeff-n-s2 X]`:
//! PX4 geometry (an airframe script or a QGroundControl `.params` export) →
//! its effectiveness matrix in PX4's units and the `[airframe]` section to
//! paste into a scenario (SI with `--thrust-coeff-n-s2`).

use std::io::Write as _;
use std::path::PathBuf;

use anyhow::Context as _;
use clap::Args;
use hexadob_sim::px4_params::{
    airframe_toml, read_px4_params, Px4Format, Px4Geometry, MAX_PX4_PARAMS_BYTES,
};

use crate::exit::{bad_input, bad_input_error};
use hexadob_report::folder::input::read_text_capped;

/// Arguments of `hexadob airframe`.
#[derive(Debug, Args)]
pub struct AirframeArgs {
    /// A PX4 airframe script (`param set[-default] CA_ROTOR...`) or a QGroundControl `.params` export.
    #[arg(long, value_name = "FILE")]
    pub px4_params: PathBuf,
    /// Print JSON (`effectiveness`: 6 rows x N columns) instead of text.
    #[arg(long)]
    pub json: bool,
    /// SI thrust coefficient of rotor 0, N per (rad/s)^2: writes the `[airframe]` section in SI
    /// (each rotor's coefficient scaled by its CT over rotor 0's).
    #[arg(long, value_name = "X")]
    pub thrust_coeff_n_s2: Option<f64>,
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

/// Runs `hexadob airframe`.
pub fn run(args: &AirframeArgs) -> anyhow::Result<()> {
    if let Some(x) = args.thrust_coeff_n_s2 {
        if !(x.is_finite() && x > 0.0) {
            return Err(bad_input(format!(
                "--thrust-coeff-n-s2 must be positive and finite, got {x}"
            )));
        }
    }
    let path = &args.px4_params;
    let text = read_text_capped(path, MAX_PX4_PARAMS_BYTES as u64)
        .map_err(bad_input_error)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let geometry = read_px4_params(&text)
        .map_err(bad_input_error)
        .with_context(|| format!("{}", path.display()))?;
    let out = if args.json {
        json(&geometry, args.thrust_coeff_n_s2)?
    } else {
        human(&geometry, args.thrust_coeff_n_s2)?
    };
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(out.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(e).context("cannot write to stdout")
        }
        _ => Ok(()),
    }
}

/// The `[airframe]` TOML, or why it is not given.
fn section(g: &Px4Geometry, si: Option<f64>) -> anyhow::Result<Result<String, String>> {
    if si.is_none() && !g.equal_thrust_coefficients() {
        return Ok(Err(
            "the rotors' CT differ: pass --thrust-coeff-n-s2 to write each rotor's SI \
             coefficient"
                .to_owned(),
        ));
    }
    let toml = airframe_toml(&g.airframe_settings(si)).context("writing [airframe]")?;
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

fn human(g: &Px4Geometry, si: Option<f64>) -> anyhow::Result<String> {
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

fn json(g: &Px4Geometry, si: Option<f64>) -> anyhow::Result<String> {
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
    Ok(serde_json::to_string_pretty(&doc).context("writing JSON")? + "\n")
}
