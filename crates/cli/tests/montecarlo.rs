//! `hexadob montecarlo`: the files of a campaign, shards that rebuild the
//! unsharded rows, and clean refusal of bad settings.

use std::path::Path;

mod common;

use common::{assert_ok, folder_with, hexadob, hexadob_env, montecarlo, stderr, stdout};

/// The dispersed case-3 preset shortened to 1 s, failing on an ultimate bound
/// above 0.003 deg so that some runs fail and some do not.
fn write_scenario(dir: &Path) {
    let out = hexadob(dir, &["presets", "show", "paper-case3-hover-dispersed"]);
    assert_ok(&out);
    let mut text = String::new();
    let mut section = String::new();
    for line in stdout(&out).lines() {
        if line.starts_with('[') {
            section = line.split(']').next().unwrap_or("").to_owned();
        }
        let key = line.split('=').next().unwrap_or("").trim();
        text += &match (section.as_str(), key) {
            ("[simulation", "duration_s") => "duration_s = 1.0\n".to_owned(),
            ("[failure", "max_ultimate_bound_deg") => "max_ultimate_bound_deg = 0.003\n".into(),
            _ => format!("{line}\n"),
        };
    }
    assert!(text.contains("duration_s = 1.0\n") && text.contains("= 0.003\n"));
    std::fs::write(dir.join("s.toml"), text).unwrap();
}

const DISPERSED: [&str; 9] = [
    "uncertainty.vehicle.inertia[0]",
    "uncertainty.vehicle.inertia[1]",
    "uncertainty.vehicle.inertia[2]",
    "uncertainty.input_gain_scale[0]",
    "uncertainty.input_gain_scale[1]",
    "uncertainty.input_gain_scale[2]",
    "disturbance.sine[0].phase_rad[0]",
    "disturbance.sine[0].phase_rad[1]",
    "disturbance.sine[0].phase_rad[2]",
];

const RESULTS: [&str; 13] = [
    "ultimate_bound_phi_deg",
    "ultimate_bound_theta_deg",
    "ultimate_bound_psi_deg",
    "rms_err_phi_deg",
    "rms_err_theta_deg",
    "rms_err_psi_deg",
    "max_abs_err_phi_deg",
    "max_abs_err_theta_deg",
    "max_abs_err_psi_deg",
    "saturation_fraction",
    "failed",
    "diverged",
    "diverged_at_s",
];

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// The data lines of runs.csv (after the header).
fn rows(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    text.lines().skip(1).map(str::to_owned).collect()
}

#[test]
fn a_campaign_writes_one_row_per_run_and_a_summary_that_agrees() {
    let tmp = folder_with(write_scenario);
    let dir = tmp.path();
    let out = montecarlo(dir, "30", &["--seed", "7"], "mc");
    assert_ok(&out);
    // Not a terminal: no progress bar, nothing on stderr; one summary line.
    assert_eq!(stderr(&out), "");
    assert_eq!(stdout(&out).lines().count(), 1, "{}", stdout(&out));
    let mc = dir.join("mc");
    for f in [
        "runs.parquet",
        "runs.csv",
        "summary.json",
        "report.html",
        "scenario.toml",
    ] {
        assert!(mc.join(f).is_file(), "{f}");
    }

    let mut reader = csv::Reader::from_path(mc.join("runs.csv")).unwrap();
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    let mut expected = vec!["run_index", "seed"];
    expected.extend(DISPERSED);
    expected.extend(RESULTS);
    assert_eq!(header, expected);
    let records: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(records.len(), 30);
    let failed_col = header.iter().position(|h| h == "failed").unwrap();
    let mut failed = 0;
    for (k, r) in records.iter().enumerate() {
        assert_eq!(r[0].parse::<u64>().unwrap(), k as u64);
        let inertia: f64 = r[2].parse().unwrap();
        assert!((0.85..=1.15).contains(&inertia), "{inertia}");
        // A run fails when the ultimate bound of any axis exceeds the limit.
        let ub = (11..14)
            .map(|c| r[c].parse::<f64>().unwrap())
            .fold(f64::NEG_INFINITY, f64::max);
        let f = &r[failed_col];
        assert_eq!(f, if ub > 0.003 { "true" } else { "false" }, "run {k}");
        failed += u64::from(f == "true");
    }
    assert!(
        failed > 0 && failed < 30,
        "{failed} failed: the test needs both"
    );

    let s = summary(&mc);
    assert_eq!(s["runs"], 30);
    assert_eq!(s["failures"], failed);
    assert_eq!(s["diverged"], 0);
    assert_eq!(s["seed"], 7);
    assert_eq!(s["failure_probability"], failed as f64 / 30.0);
    let w = &s["failure_probability_wilson_95"];
    assert!(w["low"].as_f64().unwrap() < w["high"].as_f64().unwrap());
    assert_eq!(s["scenario_sha256"].as_str().unwrap().len(), 64);
    assert_eq!(s["hexadob_version"], env!("CARGO_PKG_VERSION"));
    let max_ub = records
        .iter()
        .map(|r| r[11].parse::<f64>().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(s["metrics"]["ultimate_bound_phi_deg"]["max"], max_ub);
    assert_eq!(s["metrics"]["ultimate_bound_phi_deg"]["count"], 30);
    assert!(s["vehicle_steps_per_s"].as_f64().unwrap() > 0.0);
    assert_eq!(s["vehicle_steps"], 30 * 1000);
}

/// Every cell of runs.parquet against the same cell of runs.csv: the same
/// column names in the same order, integers and booleans equal, doubles equal
/// bit for bit (CSV's shortest round-trip decimal parsed back), nulls where the
/// CSV field is empty.
fn assert_parquet_equals_csv(dir: &Path) {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let mut csv = csv::Reader::from_path(dir.join("runs.csv")).unwrap();
    let header: Vec<String> = csv.headers().unwrap().iter().map(str::to_owned).collect();
    let records: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    let file = std::fs::File::open(dir.join("runs.parquet")).unwrap();
    let reader = SerializedFileReader::new(file).unwrap();
    let names: Vec<String> = reader
        .metadata()
        .file_metadata()
        .schema()
        .get_fields()
        .iter()
        .map(|f| f.name().to_owned())
        .collect();
    assert_eq!(names, header);
    let rows: Vec<parquet::record::Row> = reader
        .get_row_iter(None)
        .unwrap()
        .map(Result::unwrap)
        .collect();
    assert_eq!(rows.len(), records.len());
    for (k, (row, record)) in rows.iter().zip(&records).enumerate() {
        let cells: Vec<&Field> = row.get_column_iter().map(|(_, f)| f).collect();
        assert_eq!(cells.len(), record.len(), "row {k}");
        for (j, (cell, text)) in cells.iter().zip(record.iter()).enumerate() {
            let same = match cell {
                Field::ULong(v) => j < 2 && text.parse::<u64>() == Ok(*v),
                Field::Double(v) => text.parse::<f64>().map(f64::to_bits) == Ok(v.to_bits()),
                Field::Bool(b) => text == b.to_string(),
                Field::Null => text.is_empty(),
                _ => false,
            };
            assert!(
                same,
                "row {k}, {}: parquet {cell:?}, csv {text:?}",
                header[j]
            );
        }
    }
}

#[test]
fn runs_parquet_holds_the_csv_rows_bit_for_bit() {
    let tmp = folder_with(write_scenario);
    let dir = tmp.path();
    assert_ok(&montecarlo(dir, "9", &["--seed", "3"], "mc"));
    assert_parquet_equals_csv(&dir.join("mc"));
}

/// `montecarlo s.toml --runs 11 --seed 5 [extra…] --out OUT`, which must succeed.
fn eleven_runs(dir: &Path, out: &str, extra: &[&str]) {
    assert_ok(&montecarlo(
        dir,
        "11",
        &[&["--seed", "5"], extra].concat(),
        out,
    ));
}

#[test]
fn shards_together_write_the_unsharded_rows() {
    let tmp = folder_with(write_scenario);
    let dir = tmp.path();
    let run = |out: &str, extra: &[&str]| eleven_runs(dir, out, extra);
    run("all", &[]);
    run("a", &["--shard", "1/2"]);
    run("b", &["--shard", "2/2"]);
    let (a, b) = (rows(&dir.join("a")), rows(&dir.join("b")));
    assert_eq!((a.len(), b.len()), (6, 5));
    let mut merged: Vec<String> = a.into_iter().chain(b).collect();
    merged.sort_by_key(|l| l.split(',').next().unwrap().parse::<u64>().unwrap());
    assert_eq!(merged, rows(&dir.join("all")));
    let (sa, sb, s) = (
        summary(&dir.join("a")),
        summary(&dir.join("b")),
        summary(&dir.join("all")),
    );
    assert_eq!(sa["shard"]["index"], 1);
    assert_eq!(sb["shard"]["count"], 2);
    assert_eq!(sa["scenario_sha256"], s["scenario_sha256"]);
    assert_eq!(
        sa["failures"].as_u64().unwrap() + sb["failures"].as_u64().unwrap(),
        s["failures"].as_u64().unwrap()
    );
}

#[test]
fn bad_settings_exit_2_naming_the_flag_and_write_nothing() {
    let tmp = folder_with(write_scenario);
    let dir = tmp.path();
    for (extra, needles) in [
        (&["--runs", "0"][..], &["--runs", "1000000"][..]),
        (&["--runs", "1000001"], &["--runs", "1000001", "limit"]),
        (
            &["--runs", "4", "--shard", "3/2"],
            &["--shard", "index must be 1 to 2"],
        ),
        (&["--runs", "4", "--shard", "1/0"], &["--shard", "count"]),
        (&["--runs", "4", "--shard", "x"], &["--shard", "I/N"]),
    ] {
        let mut args = vec!["montecarlo", "s.toml"];
        args.extend(extra);
        args.extend(["--out", "mc"]);
        let out = hexadob(dir, &args);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {}", stderr(&out));
        for n in needles {
            assert!(stderr(&out).contains(n), "{extra:?}: {}", stderr(&out));
        }
        assert!(!dir.join("mc").exists());
    }
    let entries: Vec<_> = std::fs::read_dir(dir).unwrap().collect();
    assert_eq!(entries.len(), 1, "only s.toml is left");
}

/// summary.json without the wall time and the steps per second from it.
fn summary_without_wall_time(dir: &Path) -> serde_json::Value {
    let mut s = summary(dir);
    let map = s.as_object_mut().unwrap();
    assert!(map.remove("wall_time_s").is_some());
    assert!(map.remove("vehicle_steps_per_s").is_some());
    s
}

/// The files of `a` and `b` are the same bytes (summary.json: but for wall time).
fn assert_same_campaign_files(a: &Path, b: &Path) {
    let replays = |d: &Path| -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(d.join("replay"))
            .unwrap()
            .map(|e| format!("replay/{}", e.unwrap().file_name().to_string_lossy()))
            .collect();
        names.sort();
        names
    };
    let (ra, rb) = (replays(a), replays(b));
    assert_eq!(ra, rb);
    assert!(!ra.is_empty());
    let mut files = vec![
        "runs.parquet",
        "runs.csv",
        "scenario.toml",
        "report.html",
        "cdf.svg",
        "cdf.png",
    ];
    files.extend(ra.iter().map(String::as_str));
    for f in files {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(
            x == y,
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
    assert_eq!(summary_without_wall_time(a), summary_without_wall_time(b));
}

#[test]
fn merged_shards_are_the_unsharded_campaign_byte_for_byte() {
    let tmp = folder_with(write_scenario);
    let dir = tmp.path();
    let run = |out: &str, extra: &[&str]| eleven_runs(dir, out, extra);
    run("all", &[]);
    for i in 1..=3 {
        run(&format!("s{i}"), &["--shard", &format!("{i}/3")]);
    }
    // Any order of the folders.
    let out = hexadob(dir, &["merge", "s3", "s1", "s2", "--out", "merged"]);
    assert_ok(&out);
    assert!(
        stdout(&out).contains("merged 3 shards, 11 runs"),
        "{}",
        stdout(&out)
    );
    assert_same_campaign_files(&dir.join("all"), &dir.join("merged"));
    assert_parquet_equals_csv(&dir.join("merged"));
    // The wall time is the shards' sum.
    let wall: f64 = (1..=3)
        .map(|i| {
            summary(&dir.join(format!("s{i}")))["wall_time_s"]
                .as_f64()
                .unwrap()
        })
        .sum();
    assert_eq!(
        summary(&dir.join("merged"))["wall_time_s"]
            .as_f64()
            .unwrap(),
        wall
    );
}

#[test]
fn merge_refuses_shards_of_other_campaigns_missing_or_twice_naming_the_folder() {
    let tmp = folder_with(write_scenario);
    let dir = tmp.path();
    let run = |out: &str, seed: &str, shard: &str| {
        assert_ok(&montecarlo(
            dir,
            "5",
            &["--seed", seed, "--shard", shard],
            out,
        ));
    };
    run("a1", "1", "1/2");
    run("a2", "1", "2/2");
    run("b2", "2", "2/2");
    run("c2", "1", "2/3");
    // Another scenario: the same campaign of a 2 s run.
    let text = std::fs::read_to_string(dir.join("s.toml")).unwrap();
    std::fs::write(
        dir.join("t.toml"),
        text.replace("duration_s = 1.0", "duration_s = 2.0"),
    )
    .unwrap();
    let args = [
        "montecarlo",
        "t.toml",
        "--runs",
        "5",
        "--seed",
        "1",
        "--shard",
        "2/2",
        "--out",
        "d2",
    ];
    assert_ok(&hexadob(dir, &args));
    std::fs::create_dir(dir.join("empty")).unwrap();
    for (folders, needles) in [
        (
            &["a1", "b2"][..],
            &["b2", "seed 2 differs from 1", "a1"][..],
        ),
        (&["a1", "d2"], &["d2", "scenario_sha256"]),
        (&["a1", "c2"], &["c2", "shard count 3 differs from 2"]),
        (&["a1"], &["shard 2/2 is missing"]),
        (&["a1", "a2", "a2"], &["both shard 2/2"]),
        (&["a1", "empty"], &["empty", "not a Monte Carlo folder"]),
    ] {
        let mut args = vec!["merge"];
        args.extend(folders);
        args.extend(["--out", "m"]);
        let out = hexadob(dir, &args);
        assert_eq!(out.status.code(), Some(2), "{folders:?}: {}", stderr(&out));
        for n in needles {
            assert!(stderr(&out).contains(n), "{folders:?}: {}", stderr(&out));
        }
        assert!(!dir.join("m").exists(), "{folders:?}");
    }
    // Edited summaries: another version, a run count that is not the shard's.
    let edit = |folder: &str, from: &str, to: &str| {
        let path = dir.join(folder).join("summary.json");
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains(from), "{text}");
        std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    };
    let version = format!("\"hexadob_version\": \"{}\"", env!("CARGO_PKG_VERSION"));
    for (folder, from, to, needles) in [
        (
            "a2",
            version.as_str(),
            "\"hexadob_version\": \"0.0.1\"",
            &["a2", "hexadob_version 0.0.1 differs"][..],
        ),
        (
            "a1",
            version.as_str(),
            "\"hexadob_version\": \"0.0.1\"",
            &["a1", "written by hexadob 0.0.1"],
        ),
        (
            "a2",
            "\"runs\": 2,",
            "\"runs\": 3,",
            &["a2", "says 3 runs", "has 2"],
        ),
    ] {
        edit(folder, from, to);
        let out = hexadob(dir, &["merge", "a1", "a2", "--out", "m"]);
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        for n in needles {
            assert!(stderr(&out).contains(n), "{}", stderr(&out));
        }
        edit(folder, to, from);
    }
    assert_ok(&hexadob(dir, &["merge", "a1", "a2", "--out", "m"]));
    // Into one of its own shard folders, or from too many folders: refused.
    let out = hexadob(dir, &["merge", "a1", "a2", "--out", "a2"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("--out a2 is one of the shard folders"),
        "{}",
        stderr(&out)
    );
    let many: Vec<String> = (0..1001).map(|i| format!("x{i}")).collect();
    let mut args = vec!["merge"];
    args.extend(many.iter().map(String::as_str));
    args.extend(["--out", "m2"]);
    let out = hexadob(dir, &args);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("1001 shard folders given, more than the 1000"),
        "{}",
        stderr(&out)
    );
    std::fs::remove_dir_all(dir.join("m")).unwrap();
    // A row that is not the one its place needs: shard 2's rows in shard 1's folder.
    std::fs::copy(dir.join("a2/runs.parquet"), dir.join("a1/runs.parquet")).unwrap();
    let out = hexadob(dir, &["merge", "a1", "a2", "--out", "m"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("a1"), "{}", stderr(&out));
    assert!(!dir.join("m").exists());
}

#[test]
fn the_shard_comes_from_a_slurm_array_task_or_a_kubernetes_completion_index() {
    let tmp = folder_with(write_scenario);
    let dir = tmp.path();
    let args = |out: &'static str| {
        [
            "montecarlo",
            "s.toml",
            "--runs",
            "7",
            "--seed",
            "4",
            "--out",
            out,
        ]
    };
    assert_ok(&hexadob(
        dir,
        &[&args("flag")[..], &["--shard", "2/3"]].concat(),
    ));
    // --array=5-7: task 6 is shard 2/3.
    let slurm = [
        ("SLURM_ARRAY_TASK_ID", "6"),
        ("SLURM_ARRAY_TASK_MIN", "5"),
        ("SLURM_ARRAY_TASK_MAX", "7"),
        ("SLURM_ARRAY_TASK_COUNT", "3"),
    ];
    let out = hexadob_env(dir, &args("slurm"), &slurm);
    assert_ok(&out);
    assert!(
        stdout(&out).contains("(shard 2/3 from SLURM_ARRAY_TASK_ID): 2 runs"),
        "{}",
        stdout(&out)
    );
    let out = hexadob_env(
        dir,
        &[&args("k8s")[..], &["--shards", "3"]].concat(),
        &[("JOB_COMPLETION_INDEX", "1")],
    );
    assert_ok(&out);
    assert!(
        stdout(&out).contains("(shard 2/3 from JOB_COMPLETION_INDEX)"),
        "{}",
        stdout(&out)
    );
    for other in ["slurm", "k8s"] {
        assert_same_campaign_files(&dir.join("flag"), &dir.join(other));
    }
    // --shard wins over the environment.
    let out = hexadob_env(
        dir,
        &[&args("flag2")[..], &["--shard", "1/1"]].concat(),
        &slurm,
    );
    assert_ok(&out);
    assert_eq!(summary(&dir.join("flag2"))["runs"], 7);
    // Refusals: exit 2, the variable named, nothing written.
    for (env, extra, needle) in [
        (
            &[("JOB_COMPLETION_INDEX", "1")][..],
            &[][..],
            "JOB_COMPLETION_INDEX=1 is set: give --shards N",
        ),
        (&slurm[..1], &[], "SLURM_ARRAY_TASK_MIN is not"),
        (
            &[],
            &["--shards", "2"],
            "--shards 2 needs JOB_COMPLETION_INDEX",
        ),
    ] {
        let out = hexadob_env(dir, &[&args("bad")[..], extra].concat(), env);
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        assert!(stderr(&out).contains(needle), "{}", stderr(&out));
        assert!(!dir.join("bad").exists());
    }
}

#[test]
fn the_report_lists_the_worst_runs_and_each_replays_as_one_simulate_bit_for_bit() {
    let tmp = folder_with(write_scenario);
    let dir = tmp.path();
    assert_ok(&montecarlo(dir, "12", &["--seed", "2"], "mc"));
    let mc = dir.join("mc");
    let html = std::fs::read_to_string(mc.join("report.html")).unwrap();
    for needle in ["Wilson", "Empirical CDFs", "<svg", "Worst runs", "p99"] {
        assert!(html.contains(needle), "{needle}");
    }
    // The worst 5 by their largest ultimate bound over the axes (none diverged).
    let mut reader = csv::Reader::from_path(mc.join("runs.csv")).unwrap();
    let mut runs: Vec<(f64, u64, csv::StringRecord)> = reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            let ub = (11..14)
                .map(|c| r[c].parse::<f64>().unwrap())
                .fold(f64::MIN, f64::max);
            (ub, r[0].parse().unwrap(), r)
        })
        .collect();
    runs.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    let mut replays: Vec<String> = std::fs::read_dir(mc.join("replay"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    replays.sort();
    let mut expected: Vec<String> = runs[..5]
        .iter()
        .map(|r| format!("run-{}.toml", r.1))
        .collect();
    expected.sort();
    assert_eq!(replays, expected);
    // In the report, worst first, each with its command.
    let positions: Vec<usize> = runs[..5]
        .iter()
        .map(|r| {
            html.find(&format!(
                "hexadob simulate replay/run-{}.toml --out run-{}",
                r.1, r.1
            ))
            .unwrap()
        })
        .collect();
    assert!(positions.windows(2).all(|w| w[0] < w[1]), "{positions:?}");
    // The worst run, replayed from the campaign folder: its row's figures, bit for bit.
    let (_, k, row) = &runs[0];
    let replay = format!("replay/run-{k}.toml");
    let out = hexadob(&mc, &["simulate", &replay, "--out", "../replayed"]);
    assert_ok(&out);
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("replayed/metrics.json")).unwrap())
            .unwrap();
    for (i, axis) in ["phi", "theta", "psi"].iter().enumerate() {
        let a = &m["axes"][axis];
        assert_eq!(
            a["ultimate_bound_deg"].as_f64(),
            Some(row[11 + i].parse().unwrap()),
            "{axis}"
        );
        assert_eq!(
            a["rms_err_deg"].as_f64(),
            Some(row[14 + i].parse().unwrap()),
            "{axis}"
        );
        assert_eq!(
            a["max_abs_err_deg"].as_f64(),
            Some(row[17 + i].parse().unwrap()),
            "{axis}"
        );
    }
    // Its scenario holds the row's drawn values and no dispersions.
    let text = std::fs::read_to_string(mc.join(&replay)).unwrap();
    assert!(!text.contains("[[dispersion]]"), "{text}");
}
