//! The shards of one Monte Carlo campaign (`--shard I/N`, I = 1 … N) put
//! back together (issue 13): what each shard's `summary.json` says of its
//! campaign, the checks that the shards are one campaign's, each of
//! 1/N … N/N exactly once, and their rows in run-index order.
//!
//! The shards must be of one campaign: the same scenario (its SHA-256), seed,
//! run count, shard count, dispersed columns and hexadob version (this
//! one's). Run k is the next row of shard k mod N + 1, whose run index and
//! seed (s_k of [`run_seed`]) are checked, so a missing, duplicated or
//! foreign row is refused naming the table and the row. Every refusal names
//! the folder (or table) and the field.
//!
//! The caller reads the files: this module parses the summary text it is
//! given and reads rows from the tables the caller opened.

use crate::campaign_table::{ParquetRunsReader, TableError, TableRow};
use crate::montecarlo::{CampaignError, Shard};
use hexadob_sim::monte_carlo::run_seed;
use parquet::file::reader::ChunkReader;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The most shard folders one merge reads.
pub const MAX_SHARDS: usize = 1000;

/// Why shards cannot be merged (all of them bad input).
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// `summary.json` is not JSON.
    #[error("{}: summary.json is not JSON", dir.display())]
    NotJson {
        /// The shard folder.
        dir: PathBuf,
        /// The parser's error.
        #[source]
        source: serde_json::Error,
    },
    /// A field of `summary.json` is missing or of the wrong type.
    #[error("{}: summary.json: {key} is missing or wrong", dir.display())]
    Field {
        /// The shard folder.
        dir: PathBuf,
        /// The field.
        key: &'static str,
    },
    /// The shard of `summary.json` is not a shard.
    #[error("{}: summary.json", dir.display())]
    Shard {
        /// The shard folder.
        dir: PathBuf,
        /// Why.
        #[source]
        source: CampaignError,
    },
    /// The first shard was written by another hexadob.
    #[error("{}: written by hexadob {found}, not this hexadob {this}: rerun it with this version", dir.display())]
    Version {
        /// The shard folder.
        dir: PathBuf,
        /// Its version.
        found: String,
        /// This one.
        this: &'static str,
    },
    /// A shard's campaign field differs from the first shard's.
    #[error("{}: {what} {found} differs from {first} in {}: the shards are not of one campaign", dir.display(), first_dir.display())]
    Differs {
        /// The shard folder.
        dir: PathBuf,
        /// The field.
        what: &'static str,
        /// Its value there.
        found: String,
        /// Its value in the first shard.
        first: String,
        /// The first shard's folder.
        first_dir: PathBuf,
    },
    /// Two folders hold the same shard.
    #[error("{} and {} are both shard {index}/{count}", a.display(), b.display())]
    Twice {
        /// One folder.
        a: PathBuf,
        /// The other.
        b: PathBuf,
        /// I.
        index: u64,
        /// N.
        count: u64,
    },
    /// A shard is missing.
    #[error("shard {index}/{count} is missing: give all {count} shard folders ({given} given)")]
    Missing {
        /// I of the first one missing.
        index: u64,
        /// N.
        count: u64,
        /// Folders given.
        given: usize,
    },
    /// `summary.json`'s run count is not its shard's.
    #[error("{}: summary.json says {says} runs, shard {index}/{count} of {campaign_runs} runs has {expected}", dir.display())]
    RunCount {
        /// The shard folder.
        dir: PathBuf,
        /// What it says.
        says: u64,
        /// I.
        index: u64,
        /// N.
        count: u64,
        /// The campaign's runs.
        campaign_runs: u64,
        /// The shard's runs.
        expected: u64,
    },
    /// A table cannot be read.
    #[error("{}", path.display())]
    Table {
        /// The table.
        path: PathBuf,
        /// Why.
        #[source]
        source: TableError,
    },
    /// A table's row count is not its summary's.
    #[error("{}: {rows} rows, summary.json says {runs} runs", path.display())]
    RowCount {
        /// The table.
        path: PathBuf,
        /// Its rows.
        rows: u64,
        /// The summary's runs.
        runs: u64,
    },
    /// A table ends before run `run`.
    #[error("{}: run {run} is missing", path.display())]
    RunMissing {
        /// The table.
        path: PathBuf,
        /// k.
        run: u64,
    },
    /// A row is not the run its place needs.
    #[error(
        "{}: found run {found} (seed {found_seed}) where run {run} (seed {seed}) of seed {campaign_seed} belongs: \
         a run is missing, duplicated or from another campaign",
        path.display()
    )]
    Misplaced {
        /// The table.
        path: PathBuf,
        /// The row's run index.
        found: u64,
        /// The row's seed.
        found_seed: u64,
        /// k.
        run: u64,
        /// s_k.
        seed: u64,
        /// S.
        campaign_seed: u64,
    },
}

/// What a shard folder's `summary.json` says of its campaign.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardInfo {
    /// The folder (for messages).
    pub dir: PathBuf,
    /// The scenario's display name.
    pub scenario: String,
    /// Its SHA-256.
    pub scenario_sha256: String,
    /// The hexadob that wrote it.
    pub version: String,
    /// S, the campaign seed.
    pub seed: u64,
    /// The campaign's runs (all shards).
    pub campaign_runs: u64,
    /// I/N.
    pub shard: Shard,
    /// The dispersed columns.
    pub dispersed: Vec<String>,
    /// The shard's runs.
    pub runs: u64,
    /// Its wall time, s.
    pub wall_time_s: f64,
}

impl ShardInfo {
    /// Parses and checks the `summary.json` text of the shard folder `dir`.
    pub fn from_summary(dir: &Path, text: &str) -> Result<Self, MergeError> {
        let v: Value = serde_json::from_str(text).map_err(|source| MergeError::NotJson {
            dir: dir.to_owned(),
            source,
        })?;
        let field = |key| MergeError::Field {
            dir: dir.to_owned(),
            key,
        };
        let text_of = |key| v[key].as_str().map(str::to_owned).ok_or_else(|| field(key));
        let u64_of = |value: &Value, key| value.as_u64().ok_or_else(|| field(key));
        let dispersed = v["dispersed"]
            .as_array()
            .ok_or_else(|| field("dispersed"))?
            .iter()
            .map(|c| {
                c.as_str()
                    .map(str::to_owned)
                    .ok_or_else(|| field("dispersed"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let shard = Shard {
            index: u64_of(&v["shard"]["index"], "shard.index")?,
            count: u64_of(&v["shard"]["count"], "shard.count")?,
        };
        shard.validate().map_err(|source| MergeError::Shard {
            dir: dir.to_owned(),
            source,
        })?;
        Ok(ShardInfo {
            dir: dir.to_owned(),
            scenario: text_of("scenario")?,
            scenario_sha256: text_of("scenario_sha256")?,
            version: text_of("hexadob_version")?,
            seed: u64_of(&v["seed"], "seed")?,
            campaign_runs: u64_of(&v["campaign_runs"], "campaign_runs")?,
            shard,
            dispersed,
            runs: u64_of(&v["runs"], "runs")?,
            wall_time_s: v["wall_time_s"]
                .as_f64()
                .ok_or_else(|| field("wall_time_s"))?,
        })
    }
}

/// Checks that the shards are one campaign's, written by this hexadob, each
/// of 1/N … N/N once, and returns them in shard order.
pub fn check_shards(mut infos: Vec<ShardInfo>) -> Result<Vec<ShardInfo>, MergeError> {
    let first = infos[0].clone();
    let version = env!("CARGO_PKG_VERSION");
    if first.version != version {
        return Err(MergeError::Version {
            dir: first.dir,
            found: first.version,
            this: version,
        });
    }
    for s in &infos[1..] {
        let differs = |what, in_first: &dyn std::fmt::Display, found: &dyn std::fmt::Display| {
            Err(MergeError::Differs {
                dir: s.dir.clone(),
                what,
                found: found.to_string(),
                first: in_first.to_string(),
                first_dir: first.dir.clone(),
            })
        };
        if s.scenario_sha256 != first.scenario_sha256 {
            return differs(
                "scenario_sha256",
                &first.scenario_sha256,
                &s.scenario_sha256,
            );
        }
        if s.version != first.version {
            return differs("hexadob_version", &first.version, &s.version);
        }
        if s.seed != first.seed {
            return differs("seed", &first.seed, &s.seed);
        }
        if s.campaign_runs != first.campaign_runs {
            return differs("campaign_runs", &first.campaign_runs, &s.campaign_runs);
        }
        if s.shard.count != first.shard.count {
            return differs("shard count", &first.shard.count, &s.shard.count);
        }
        if s.dispersed != first.dispersed {
            return differs(
                "dispersed columns",
                &format!("{:?}", first.dispersed),
                &format!("{:?}", s.dispersed),
            );
        }
    }
    let count = first.shard.count;
    infos.sort_by_key(|s| s.shard.index);
    for pair in infos.windows(2) {
        if pair[0].shard.index == pair[1].shard.index {
            return Err(MergeError::Twice {
                a: pair[0].dir.clone(),
                b: pair[1].dir.clone(),
                index: pair[0].shard.index,
                count,
            });
        }
    }
    if let Some(missing) = (1..=count).find(|&i| infos.iter().all(|s| s.shard.index != i)) {
        return Err(MergeError::Missing {
            index: missing,
            count,
            given: infos.len(),
        });
    }
    for s in &infos {
        let expected = s.shard.run_indices(s.campaign_runs).count() as u64;
        if s.runs != expected {
            return Err(MergeError::RunCount {
                dir: s.dir.clone(),
                says: s.runs,
                index: s.shard.index,
                count,
                campaign_runs: s.campaign_runs,
                expected,
            });
        }
    }
    Ok(infos)
}

/// A shard's table, opened by the caller.
pub struct ShardTable<R: ChunkReader + 'static> {
    /// Where it is (for messages).
    pub path: PathBuf,
    /// Its rows.
    pub reader: ParquetRunsReader<R>,
}

/// The rows of checked shards ([`check_shards`]) in run-index order, each
/// checked to be the run its place needs.
pub struct MergedRows<R: ChunkReader + 'static> {
    tables: Vec<ShardTable<R>>,
    count: u64,
    campaign_runs: u64,
    campaign_seed: u64,
    next: u64,
}

impl<R: ChunkReader + 'static> MergedRows<R> {
    /// The rows of `tables`, the tables of `infos` in the same (shard)
    /// order; each must hold the runs its summary says.
    pub fn new(infos: &[ShardInfo], tables: Vec<ShardTable<R>>) -> Result<Self, MergeError> {
        for (s, t) in infos.iter().zip(&tables) {
            if t.reader.num_rows() != s.runs {
                return Err(MergeError::RowCount {
                    path: t.path.clone(),
                    rows: t.reader.num_rows(),
                    runs: s.runs,
                });
            }
        }
        Ok(Self {
            tables,
            count: infos[0].shard.count,
            campaign_runs: infos[0].campaign_runs,
            campaign_seed: infos[0].seed,
            next: 0,
        })
    }

    /// Run k's row.
    fn row(&mut self, k: u64) -> Result<TableRow, MergeError> {
        let table = &mut self.tables[(k % self.count) as usize];
        let path = || table.path.clone();
        let row = table
            .reader
            .next_row()
            .map_err(|source| MergeError::Table {
                path: path(),
                source,
            })?
            .ok_or_else(|| MergeError::RunMissing {
                path: path(),
                run: k,
            })?;
        let seed = run_seed(self.campaign_seed, k);
        if row.run_index != k || row.seed != seed {
            return Err(MergeError::Misplaced {
                path: table.path.clone(),
                found: row.run_index,
                found_seed: row.seed,
                run: k,
                seed,
                campaign_seed: self.campaign_seed,
            });
        }
        Ok(row)
    }
}

impl<R: ChunkReader + 'static> Iterator for MergedRows<R> {
    type Item = Result<TableRow, MergeError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.next == self.campaign_runs {
            return None;
        }
        let k = self.next;
        self.next += 1;
        Some(self.row(k))
    }
}
