//! A command's scenario with its files: the scenario TOML and its
//! `[[disturbance.series]]` CSV files read (with the caps of [`super::input`]),
//! and the copies a run folder keeps of them.
//!
//! A series file named by several entries is read and parsed once (the same
//! file under two spellings, `w.csv` and `./w.csv`, is one file).
//! [`ScenarioFiles::for_run_folder`] gives the scenario as a run folder
//! stores it: the series files are copied into the folder's `series/` and the
//! scenario names the copies, so the folder's `scenario.toml` reruns as it is
//! from any working directory; [`write_copies`] writes them.

use super::input::{
    read_capped, read_text_capped, size_text, ReadError, SCENARIO_TOML_MAX_BYTES,
    SERIES_CSV_MAX_BYTES, SERIES_CSV_TOTAL_MAX_BYTES,
};
use hexadob_sim::{Scenario, SimError, Simulation, TimeSeries};
use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};

/// Why a scenario's files cannot be read: every case is bad input and names
/// the file and, for a series, the scenario's entry (`field`). The message
/// ends with its source's, which is also kept as the source.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioFileError {
    /// The scenario file cannot be read.
    #[error("cannot read scenario file {}: {source}", path.display())]
    ReadScenario {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: ReadError,
    },
    /// The scenario file is not a valid scenario.
    #[error("{}: {source}", path.display())]
    Scenario {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: Box<SimError>,
    },
    /// A series file cannot be read.
    #[error("{field}: cannot read {}: {source}", path.display())]
    ReadSeries {
        /// `ORIGIN: disturbance.series[i].file`.
        field: String,
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: ReadError,
    },
    /// A series file is not UTF-8 text.
    #[error("{field}: {}: not UTF-8 text", path.display())]
    SeriesText {
        /// `ORIGIN: disturbance.series[i].file`.
        field: String,
        /// The file.
        path: PathBuf,
    },
    /// A series file is not a valid series.
    #[error("{field}: {}: {source}", path.display())]
    Series {
        /// `ORIGIN: disturbance.series[i].file`.
        field: String,
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: Box<SimError>,
    },
    /// The series files of the entries so far exceed their total cap.
    #[error(
        "{field}: the series files of entries 0 to {entry} add up to {}, more than the {} \
         limit for all series of a scenario (a file named by several entries counts \
         once per entry: the simulation keeps one table per entry)",
        size_text(*total_bytes),
        size_text(SERIES_CSV_TOTAL_MAX_BYTES)
    )]
    SeriesTotal {
        /// `ORIGIN: disturbance.series[i].file`.
        field: String,
        /// i.
        entry: usize,
        /// The bytes of entries 0 to i.
        total_bytes: u64,
    },
    /// The series' and gusts' tables exceed the simulator's budget.
    #[error("{origin}: with disturbance.series[{entry}] ({}): {source}", path.display())]
    TableBudget {
        /// The scenario.
        origin: String,
        /// i.
        entry: usize,
        /// Its file.
        path: PathBuf,
        /// The budget passed.
        #[source]
        source: Box<SimError>,
    },
}

/// A parsed, validated scenario with its disturbance series files loaded.
#[derive(Debug, Clone)]
pub struct ScenarioFiles {
    /// The scenario.
    pub scenario: Scenario,
    /// The distinct series files as read (each once), and for each
    /// `[[disturbance.series]]` entry the index of its file here.
    series_files: Vec<SeriesFile>,
    series_file_of_entry: Vec<usize>,
    /// Where it came from, for messages: `preset NAME` or the file path.
    pub origin: String,
    /// A short name for titles and reports: the scenario's `name`, else the
    /// preset name or file stem.
    pub display_name: String,
}

/// One distinct series file: where it was read, its bytes and its data.
#[derive(Debug, Clone)]
struct SeriesFile {
    path: PathBuf,
    bytes: Vec<u8>,
    series: TimeSeries,
}

impl ScenarioFiles {
    /// The scenario file at `path`, its series files resolved relative to its
    /// directory.
    pub fn from_file(path: &Path) -> Result<Self, ScenarioFileError> {
        let (scenario, _) = read_scenario_file(path)?;
        let base = path.parent().unwrap_or(Path::new(""));
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Self::new(scenario, base, path.display().to_string(), stem)
    }

    /// `scenario` (from `origin`, for messages) with its series files read
    /// relative to `base` (empty: the current directory); its display name is
    /// its `name`, else `fallback_name`.
    pub fn new(
        scenario: Scenario,
        base: &Path,
        origin: String,
        fallback_name: String,
    ) -> Result<Self, ScenarioFileError> {
        let (series_files, series_file_of_entry) = load_series(&scenario, base, &origin)?;
        let display_name = if scenario.name.trim().is_empty() {
            fallback_name
        } else {
            scenario.name.clone()
        };
        Ok(ScenarioFiles {
            scenario,
            series_files,
            series_file_of_entry,
            origin,
            display_name,
        })
    }

    /// A fresh simulation of the scenario (designs the controller).
    pub fn simulation(&self) -> Result<Simulation, SimError> {
        // The copies live only until it has built its disturbance.
        Simulation::new(&self.scenario, &self.series())
    }

    /// One table per `[[disturbance.series]]` entry, in order, as a
    /// simulation takes them.
    pub fn series(&self) -> Vec<TimeSeries> {
        self.series_file_of_entry
            .iter()
            .map(|&k| self.series_files[k].series.clone())
            .collect()
    }

    /// The scenario as a run folder stores it, and the files to store beside
    /// it: every distinct series file is copied to `series/<name>` (paths
    /// relative to the folder) and the scenario's `file` entries name the
    /// copies, so `scenario.toml` in the folder reruns as it is, from any
    /// working directory, and the folder is self-contained.
    pub fn for_run_folder(&self) -> (Scenario, Vec<(String, &[u8])>) {
        let mut taken = BTreeSet::new();
        let copies: Vec<(String, &[u8])> = self
            .series_files
            .iter()
            .map(|f| {
                let name = copy_name(&f.path, &taken);
                taken.insert(name.clone());
                (format!("series/{name}"), f.bytes.as_slice())
            })
            .collect();
        let mut scenario = self.scenario.clone();
        for (spec, &k) in scenario
            .disturbance
            .series
            .iter_mut()
            .zip(&self.series_file_of_entry)
        {
            spec.file.clone_from(&copies[k].0);
        }
        (scenario, copies)
    }
}

/// The scenario file at `path`, parsed and validated, and its text.
pub fn read_scenario_file(path: &Path) -> Result<(Scenario, String), ScenarioFileError> {
    let text = read_text_capped(path, SCENARIO_TOML_MAX_BYTES).map_err(|source| {
        ScenarioFileError::ReadScenario {
            path: path.to_owned(),
            source,
        }
    })?;
    let scenario =
        Scenario::from_toml_str(&text).map_err(|source| ScenarioFileError::Scenario {
            path: path.to_owned(),
            source: Box::new(source),
        })?;
    Ok((scenario, text))
}

/// Reads and parses every `[[disturbance.series]]` file, relative to `base`
/// (empty: the current directory; absolute paths stay as they are), each
/// distinct file once. Returns the distinct files and, per entry, the index
/// of its file. Errors name the scenario (`origin`), the entry, the file,
/// the limit passed and, for bad data, the line.
/// The series' tables and the gusts' together must fit the budget of
/// [`hexadob_sim::disturbance::MAX_TABLE_BYTES`]: checked after each entry, so
/// that loading stops at the first one beyond it.
fn load_series(
    scenario: &Scenario,
    base: &Path,
    origin: &str,
) -> Result<(Vec<SeriesFile>, Vec<usize>), ScenarioFileError> {
    let mut files: Vec<SeriesFile> = Vec::new();
    let mut index_of: HashMap<PathBuf, usize> = HashMap::new();
    let mut of_entry = Vec::new();
    let mut total_bytes: u64 = 0;
    let mut table_bytes: u64 = 0;
    for (i, spec) in scenario.disturbance.series.iter().enumerate() {
        let path = base.join(&spec.file);
        let field = format!("{origin}: disturbance.series[{i}].file");
        // The same file under two spellings (`w.csv`, `./w.csv`) is one file.
        let key = std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone());
        let k = match index_of.get(&key) {
            Some(&k) => k,
            None => {
                let bytes = read_capped(&path, SERIES_CSV_MAX_BYTES).map_err(|source| {
                    ScenarioFileError::ReadSeries {
                        field: field.clone(),
                        path: path.clone(),
                        source,
                    }
                })?;
                let Ok(text) = std::str::from_utf8(&bytes) else {
                    return Err(ScenarioFileError::SeriesText { field, path });
                };
                let series =
                    TimeSeries::from_csv_str(text).map_err(|source| ScenarioFileError::Series {
                        field: field.clone(),
                        path: path.clone(),
                        source: Box::new(source),
                    })?;
                files.push(SeriesFile {
                    path: path.clone(),
                    bytes,
                    series,
                });
                index_of.insert(key, files.len() - 1);
                files.len() - 1
            }
        };
        total_bytes += files[k].bytes.len() as u64;
        if total_bytes > SERIES_CSV_TOTAL_MAX_BYTES {
            return Err(ScenarioFileError::SeriesTotal {
                field,
                entry: i,
                total_bytes,
            });
        }
        table_bytes += files[k].series.table_bytes();
        scenario
            .disturbance
            .check_table_budget(scenario.horizon_s(), table_bytes)
            .map_err(|source| ScenarioFileError::TableBudget {
                origin: origin.to_owned(),
                entry: i,
                path: files[k].path.clone(),
                source: Box::new(source),
            })?;
        of_entry.push(k);
    }
    Ok((files, of_entry))
}

/// `raw` as a plain file name: anything but ASCII letters, digits, `-`, `_` and `.` replaced
/// by `_`, leading dots removed (never hidden, never `..`), at most 100 characters, and
/// `fallback` if nothing is left.
pub fn plain_file_name(raw: &str, fallback: &str) -> String {
    let clean: String = raw
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    // Never hidden, never empty, short enough for any file system.
    let clean: String = clean.trim_start_matches('.').chars().take(100).collect();
    if clean.is_empty() {
        fallback.to_owned()
    } else {
        clean
    }
}

/// The name of the copy of `source` in a run folder's `series/`: its
/// [`plain_file_name`], made unique among `taken` by a `-2`, `-3`… before the extension.
fn copy_name(source: &Path, taken: &BTreeSet<String>) -> String {
    let raw = source
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let clean = plain_file_name(&raw, "series.csv");
    let (stem, ext) = match clean.rfind('.') {
        Some(dot) if dot > 0 => (clean[..dot].to_owned(), clean[dot..].to_owned()),
        _ => (clean.clone(), String::new()),
    };
    let mut name = clean;
    let mut n = 2;
    while taken.contains(&name) {
        name = format!("{stem}-{n}{ext}");
        n += 1;
    }
    name
}

/// A file of [`write_copies`] that cannot be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot {action} {}", path.display())]
pub struct CopyError {
    /// `create` (a folder) or `write` (a file).
    pub action: &'static str,
    /// The path.
    pub path: PathBuf,
    /// Why.
    #[source]
    pub source: std::io::Error,
}

/// Writes the series copies of [`ScenarioFiles::for_run_folder`] (or of a
/// folder being merged) into `dir`, creating `series/` as needed.
pub fn write_copies<B: AsRef<[u8]>>(dir: &Path, copies: &[(String, B)]) -> Result<(), CopyError> {
    for (rel, bytes) in copies {
        let path = dir.join(rel);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|source| CopyError {
                action: "create",
                path: parent.to_owned(),
                source,
            })?;
        }
        std::fs::write(&path, bytes.as_ref()).map_err(|source| CopyError {
            action: "write",
            path,
            source,
        })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_named_by_several_entries_is_read_once_and_copied_once() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        std::fs::write(
            dir.path().join("w.csv"),
            "t_s,w_phi,w_theta,w_psi\n0,1,2,3\n",
        )
        .unwrap();
        std::fs::write(
            dir.path().join("sub/w.csv"),
            "t_s,w_phi,w_theta,w_psi\n0,4,5,6\n",
        )
        .unwrap();
        let mut toml = String::new();
        for file in ["w.csv", "./w.csv", "sub/../w.csv", "sub/w.csv"] {
            toml.push_str(&format!("[[disturbance.series]]\nfile = \"{file}\"\n"));
        }
        let path = dir.path().join("s.toml");
        std::fs::write(&path, toml).unwrap();
        let loaded = ScenarioFiles::from_file(&path).unwrap();
        assert_eq!(loaded.series_files.len(), 2);
        assert_eq!(loaded.series_file_of_entry, [0, 0, 0, 1]);
        let (scenario, copies) = loaded.for_run_folder();
        let names: Vec<&str> = copies.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["series/w.csv", "series/w-2.csv"]);
        let files: Vec<&str> = scenario
            .disturbance
            .series
            .iter()
            .map(|s| s.file.as_str())
            .collect();
        assert_eq!(
            files,
            [
                "series/w.csv",
                "series/w.csv",
                "series/w.csv",
                "series/w-2.csv"
            ]
        );
        assert_eq!(copies[1].1, b"t_s,w_phi,w_theta,w_psi\n0,4,5,6\n");
        let out = dir.path().join("out");
        write_copies(&out, &copies).unwrap();
        assert_eq!(
            std::fs::read(out.join("series/w-2.csv")).unwrap(),
            copies[1].1
        );
    }

    #[test]
    fn plain_file_names_stay_in_their_folder() {
        assert_eq!(
            plain_file_name("paper-case3-hover", "x"),
            "paper-case3-hover"
        );
        assert_eq!(plain_file_name("../../etc/passwd", "x"), "_.._etc_passwd");
        assert_eq!(plain_file_name("my run: 2°", "x"), "my_run__2_");
        assert_eq!(plain_file_name("..", "scenario"), "scenario");
        assert_eq!(plain_file_name("", "scenario"), "scenario");
    }

    #[test]
    fn copy_names_are_plain_and_unique() {
        let taken: BTreeSet<String> = ["a.csv".to_owned(), "a-2.csv".to_owned()].into();
        assert_eq!(copy_name(Path::new("x/a.csv"), &taken), "a-3.csv");
        assert_eq!(
            copy_name(Path::new("..hidden wind.csv"), &taken),
            "hidden_wind.csv"
        );
        assert_eq!(copy_name(Path::new("..."), &taken), "series.csv");
        assert_eq!(copy_name(Path::new("data"), &BTreeSet::new()), "data");
        assert_eq!(
            copy_name(&PathBuf::from("a".repeat(300)), &BTreeSet::new()).len(),
            100
        );
    }
}
