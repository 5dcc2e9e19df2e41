//! Reading scenario files: arrays of exact length, and error messages of bounded size.
//!
//! - A fixed-size array in the scenario format (`q_diag` has 9 entries, most have 3) must be
//!   given with exactly that many entries: serde's own arrays read the first N and ignore the
//!   rest, which would silently drop a user's extra weights. The fields use
//!   `#[serde(deserialize_with = "...")]` with a function per field path made by
//!   [`exact_arrays!`], whose error names the path, the expected and the given length.
//! - A parse error quotes at most [`MAX_QUOTE_BYTES`] of the offending line and of the
//!   parser's message (which can echo a value), with "… (N bytes omitted)" where it cuts: a
//!   20 MB line gives a short message, not 40 MB of stderr.

use serde::de::{Deserializer, Error as _, SeqAccess, Visitor};
use std::fmt;

/// Most bytes of input quoted in an error message (each of the line and the message).
pub const MAX_QUOTE_BYTES: usize = 160;

/// `text` cut to about `max` bytes (at character boundaries), keeping its start and end
/// with "… (N bytes omitted) …" between them.
pub fn shorten(text: &str, max: usize) -> String {
    if text.len() <= max {
        return text.to_owned();
    }
    let half = max / 2;
    let mut head = half;
    while !text.is_char_boundary(head) {
        head -= 1;
    }
    let mut tail = text.len() - half;
    while !text.is_char_boundary(tail) {
        tail += 1;
    }
    format!(
        "{}… ({} bytes omitted) …{}",
        &text[..head],
        tail - head,
        &text[tail..]
    )
}

/// The message of a TOML parse error of `text`: line and column, the line (shortened around
/// the column), a caret, and the parser's message (shortened).
pub fn toml_error_message(text: &str, e: &toml::de::Error) -> String {
    let message = shorten(e.message().trim_end(), MAX_QUOTE_BYTES);
    let Some(span) = e.span() else {
        return message;
    };
    let start = span.start.min(text.len());
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line_no = text[..line_start].matches('\n').count() + 1;
    let line = text[line_start..line_end].trim_end_matches('\r');
    let column = text[line_start..start].chars().count() + 1;
    // The line around the column: at most MAX_QUOTE_BYTES/2 before and after it.
    let at = (start - line_start).min(line.len());
    let mut from = at.saturating_sub(MAX_QUOTE_BYTES / 2);
    while !line.is_char_boundary(from) {
        from -= 1;
    }
    let mut to = (at + MAX_QUOTE_BYTES / 2).min(line.len());
    while !line.is_char_boundary(to) {
        to += 1;
    }
    let before = if from > 0 {
        format!("… ({from} bytes omitted) ")
    } else {
        String::new()
    };
    let after = if to < line.len() {
        format!(" … ({} bytes omitted)", line.len() - to)
    } else {
        String::new()
    };
    let caret_at = before.chars().count() + line[from..at].chars().count();
    format!(
        "TOML parse error at line {line_no}, column {column}\n  | {before}{}{after}\n  | {}^\n{message}",
        &line[from..to],
        " ".repeat(caret_at)
    )
}

/// Reads an array of exactly `N` numbers; the error names `path`.
pub(crate) fn exact<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
    path: &'static str,
) -> Result<[f64; N], D::Error> {
    struct Exact<const N: usize>(&'static str);
    impl<'de, const N: usize> Visitor<'de> for Exact<N> {
        type Value = [f64; N];
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "an array of exactly {N} numbers for {}", self.0)
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[f64; N], A::Error> {
            let mut out = [0.0; N];
            let mut len = 0usize;
            while let Some(x) = seq.next_element::<f64>()? {
                if len < N {
                    out[len] = x;
                }
                len += 1;
            }
            if len != N {
                return Err(A::Error::custom(format!(
                    "{}: expected exactly {N} entries, got {len}",
                    self.0
                )));
            }
            Ok(out)
        }
    }
    d.deserialize_seq(Exact::<N>(path))
}

/// Defines, for each `function => "field.path"`, a serde `deserialize_with` function that
/// reads an array of exactly the field's length and names the path in its error.
macro_rules! exact_arrays {
    ($($name:ident => $path:literal,)*) => {
        $(
            #[doc = concat!("`", $path, "`: an array of exactly its length.")]
            pub(crate) fn $name<'de, D: serde::Deserializer<'de>, const N: usize>(
                d: D,
            ) -> Result<[f64; N], D::Error> {
                $crate::toml_input::exact(d, $path)
            }
        )*
    };
}

exact_arrays! {
    vehicle_inertia_kg_m2 => "vehicle.inertia_kg_m2",
    uncertainty_vehicle_inertia => "uncertainty.vehicle.inertia",
    sensors_gyro_noise_std_rad_s => "sensors.gyro_noise_std_rad_s",
    sensors_gyro_bias_rad_s => "sensors.gyro_bias_rad_s",
    sensors_attitude_noise_std_rad => "sensors.attitude_noise_std_rad",
    sine_amplitude => "disturbance.sine[].amplitude",
    sine_frequency_rad_s => "disturbance.sine[].frequency_rad_s",
    sine_phase_rad => "disturbance.sine[].phase_rad",
    constant_value => "disturbance.constant[].value",
    step_value => "disturbance.step[].value",
    gust_std_dev => "disturbance.gust[].std_dev",
    gust_correlation_time_s => "disturbance.gust[].correlation_time_s",
    uncertainty_input_gain_scale => "uncertainty.input_gain_scale",
    reference_attitude_deg => "reference.attitude_deg",
    reference_amplitude_deg => "reference.amplitude_deg",
    reference_period_s => "reference.period_s",
    reference_phase_s => "reference.phase_s",
    reference_prefilter_time_constant_s => "reference.prefilter_time_constant_s",
    controller_q_diag => "controller.q_diag",
    controller_r_diag => "controller.r_diag",
    controller_observer_bandwidth_rad_s => "controller.observer_bandwidth_rad_s",
    controller_pid_bandwidth_rad_s => "controller.pid_bandwidth_rad_s",
    simulation_initial_attitude_deg => "simulation.initial_attitude_deg",
    simulation_initial_rate_deg_s => "simulation.initial_rate_deg_s",
    airframe_rotor_position_m => "airframe.rotor[].position_m",
    airframe_rotor_axis => "airframe.rotor[].axis",
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shorten_keeps_both_ends_and_counts_what_it_cuts() {
        assert_eq!(shorten("abc", 10), "abc");
        let long = "x".repeat(1000);
        let s = shorten(&long, 100);
        assert!(
            s.starts_with(&"x".repeat(50)) && s.ends_with(&"x".repeat(50)),
            "{s}"
        );
        assert!(s.contains("(900 bytes omitted)"), "{s}");
        // Never inside a character.
        let wide = "é".repeat(100);
        let s = shorten(&wide, 51);
        assert!(s.contains("bytes omitted"));
    }

    #[test]
    fn a_parse_error_on_a_huge_line_quotes_a_little_of_it() {
        let text = format!("name = \"x\"\nbad = [{}", "1, ".repeat(1_000_000));
        let e = toml::from_str::<toml::Table>(&text).expect_err("unterminated");
        let m = toml_error_message(&text, &e);
        assert!(m.len() < 1000, "{} bytes", m.len());
        assert!(m.contains("line 2"), "{m}");
        assert!(m.contains("bytes omitted"), "{m}");
    }
}
