//! Fuzz target `series`: the CSV reader of disturbance series
//! ([`TimeSeries::from_csv_str`]) and its linear interpolation.
//!
//! Input: UTF-8 text, a CSV file. Asserted for every series read: it equals the one
//! [`TimeSeries::new`] builds from its times and values; its value is the sample's value
//! at each sample time, the first before the first time (and for NaN), the last after the
//! last; between two samples it is finite and lies between their values, at fractions of
//! the interval from tiny to nearly one, whatever the magnitudes (values near ±1e308,
//! times near ±`f64::MAX`).

#![no_main]

use hexadob_sim::TimeSeries;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let s = match TimeSeries::from_csv_str(text) {
        Ok(s) => s,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            return;
        }
    };
    let (t, v) = (s.t_s(), s.values());
    assert!(!t.is_empty() && t.len() == v.len());
    let rebuilt = TimeSeries::new(t.to_vec(), v.to_vec()).expect("a read series is valid");
    assert_eq!(rebuilt, s);
    let at = |x: f64| -> [f64; 3] { s.value(x).into() };
    let (first, last) = (v[0], v[v.len() - 1]);
    assert_eq!(at(f64::NAN), first);
    assert_eq!(at(f64::NEG_INFINITY), first);
    assert_eq!(at(f64::INFINITY), last);
    assert_eq!(at(-f64::MAX), if t[0] == -f64::MAX { v[0] } else { first });
    for (k, (&tk, vk)) in t.iter().zip(v).enumerate() {
        assert_eq!(at(tk), *vk, "at sample {k}, t = {tk}");
        if k == 0 {
            continue;
        }
        let (t0, v0) = (t[k - 1], v[k - 1]);
        // Points inside (t0, tk): just after t0, a quarter, the middle (at half scale, so
        // that it exists for times near ±MAX), three quarters, just before tk.
        let mid = 0.5 * t0 + 0.5 * tk;
        let inner = [
            t0.next_up(),
            0.75 * t0 + 0.25 * tk,
            mid,
            0.25 * t0 + 0.75 * tk,
            tk.next_down(),
        ];
        for x in inner.into_iter().filter(|&x| x > t0 && x < tk) {
            let w = at(x);
            for axis in 0..3 {
                let (lo, hi) = (v0[axis].min(vk[axis]), v0[axis].max(vk[axis]));
                assert!(
                    w[axis].is_finite() && w[axis] >= lo && w[axis] <= hi,
                    "t = {x} between samples {} and {k} ({t0}, {tk}): value {:?} outside [{lo}, {hi}]",
                    k - 1,
                    w
                );
            }
        }
    }
});
