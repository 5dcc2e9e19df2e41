//! Which shard of a campaign `hexadob montecarlo` runs (issue 13): `--shard
//! I/N` if given; else, inside a Slurm job array, the array task's
//! (`SLURM_ARRAY_TASK_ID`, `SLURM_ARRAY_TASK_MIN`, `SLURM_ARRAY_TASK_COUNT`);
//! else, in a Kubernetes Indexed Job, `JOB_COMPLETION_INDEX` (0-based) of
//! `--shards N`; else the whole campaign.
//!
//! A Slurm array `--array=A-B` is shard ID − A + 1 of B − A + 1: the array
//! must be a contiguous range (step 1, `SLURM_ARRAY_TASK_STEP`, and
//! max − min + 1 = count when Slurm gives `SLURM_ARRAY_TASK_MAX`), since a shard index
//! is its position in the range. `--shards N` inside a Slurm array must equal
//! its task count. Every refusal names the variable or flag and its value.
//!
//! The environment is whatever the caller hands in (`env(NAME)`): reading
//! the process's own is the command's job.

use crate::montecarlo::{CampaignError, Shard};

/// Why the environment and flags give no shard.
#[derive(Debug, thiserror::Error)]
pub enum ShardEnvError {
    /// A variable or flag is malformed or disagrees with another (the
    /// message names it and its value).
    #[error("{0}")]
    Setting(String),
    /// The shard they give is out of range.
    #[error(transparent)]
    Shard(#[from] CampaignError),
}

impl From<String> for ShardEnvError {
    fn from(why: String) -> Self {
        ShardEnvError::Setting(why)
    }
}

/// Where the shard came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardSource {
    /// `--shard I/N`.
    Flag,
    /// The Slurm array task.
    Slurm,
    /// The Kubernetes completion index with `--shards N`.
    Kubernetes,
    /// No shard: the whole campaign.
    Whole,
}

impl ShardSource {
    /// How the summary line says it (empty for the flag and the whole run).
    pub fn note(&self, shard: &Shard) -> String {
        let (i, n) = (shard.index, shard.count);
        match self {
            ShardSource::Slurm => format!(" (shard {i}/{n} from SLURM_ARRAY_TASK_ID)"),
            ShardSource::Kubernetes => format!(" (shard {i}/{n} from JOB_COMPLETION_INDEX)"),
            ShardSource::Flag | ShardSource::Whole => String::new(),
        }
    }
}

/// Parses an environment variable as a whole number.
fn number(env: &dyn Fn(&str) -> Option<String>, name: &str) -> Result<Option<u64>, ShardEnvError> {
    match env(name) {
        None => Ok(None),
        Some(text) => text
            .trim()
            .parse::<u64>()
            .map(Some)
            .map_err(|_| format!("{name}={text:?} is not a whole number").into()),
    }
}

/// The shard to run, from `--shard` (`flag`), `--shards` (`shards`) and the
/// environment (`env(NAME)`, `None` when unset).
pub fn resolve(
    flag: Option<Shard>,
    shards: Option<u64>,
    env: &dyn Fn(&str) -> Option<String>,
) -> Result<(Shard, ShardSource), ShardEnvError> {
    if let Some(shard) = flag {
        if shards.is_some() {
            return Err(ShardEnvError::Setting(
                "--shards N goes with JOB_COMPLETION_INDEX; with --shard I/N give no --shards"
                    .into(),
            ));
        }
        return Ok((shard, ShardSource::Flag));
    }
    let checked = |shard: Shard, source| {
        shard
            .validate()
            .map(|()| (shard, source))
            .map_err(ShardEnvError::from)
    };
    if let Some(id) = number(env, "SLURM_ARRAY_TASK_ID")? {
        let need = |name: &str| -> Result<u64, ShardEnvError> {
            number(env, name)?.ok_or_else(|| {
                format!("SLURM_ARRAY_TASK_ID={id} is set but {name} is not: not a Slurm job array?")
                    .into()
            })
        };
        let min = need("SLURM_ARRAY_TASK_MIN")?;
        let count = need("SLURM_ARRAY_TASK_COUNT")?;
        if let Some(step) = number(env, "SLURM_ARRAY_TASK_STEP")? {
            if step != 1 {
                return Err(format!(
                    "SLURM_ARRAY_TASK_STEP={step}: shard an array of consecutive task ids (--array=1-N)"
                ).into());
            }
        }
        if let Some(max) = number(env, "SLURM_ARRAY_TASK_MAX")? {
            if max < min || max - min + 1 != count {
                return Err(format!(
                    "SLURM_ARRAY_TASK_MIN={min}, SLURM_ARRAY_TASK_MAX={max} and SLURM_ARRAY_TASK_COUNT={count}: \
                     shard an array of consecutive task ids (--array=1-N)"
                ).into());
            }
        }
        if id < min || id - min >= count {
            return Err(format!(
                "SLURM_ARRAY_TASK_ID={id} is outside the array's {count} tasks from SLURM_ARRAY_TASK_MIN={min}"
            ).into());
        }
        if let Some(n) = shards {
            if n != count {
                return Err(
                    format!("--shards {n} disagrees with SLURM_ARRAY_TASK_COUNT={count}").into(),
                );
            }
        }
        let shard = Shard {
            index: id - min + 1,
            count,
        };
        return checked(shard, ShardSource::Slurm);
    }
    match (number(env, "JOB_COMPLETION_INDEX")?, shards) {
        (Some(index), Some(count)) => {
            if index >= count {
                return Err(format!(
                    "JOB_COMPLETION_INDEX={index} is not below --shards {count} (it counts from 0)"
                ).into());
            }
            checked(
                Shard {
                    index: index + 1,
                    count,
                },
                ShardSource::Kubernetes,
            )
        }
        (Some(index), None) => Err(format!(
            "JOB_COMPLETION_INDEX={index} is set: give --shards N (the Job's completions) or --shard I/N"
        )
        .into()),
        (None, Some(n)) => Err(format!(
            "--shards {n} needs JOB_COMPLETION_INDEX (a Kubernetes Indexed Job); elsewhere give --shard I/N"
        )
        .into()),
        (None, None) => Ok((Shard::WHOLE, ShardSource::Whole)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn with(
        vars: &[(&str, &str)],
        flag: Option<Shard>,
        shards: Option<u64>,
    ) -> Result<(Shard, ShardSource), String> {
        let map: HashMap<String, String> = vars
            .iter()
            .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
            .collect();
        resolve(flag, shards, &|name: &str| map.get(name).cloned()).map_err(|e| e.to_string())
    }

    fn shard(index: u64, count: u64) -> Shard {
        Shard { index, count }
    }

    const SLURM: [(&str, &str); 4] = [
        ("SLURM_ARRAY_TASK_ID", "7"),
        ("SLURM_ARRAY_TASK_MIN", "5"),
        ("SLURM_ARRAY_TASK_MAX", "8"),
        ("SLURM_ARRAY_TASK_COUNT", "4"),
    ];

    #[test]
    fn the_flag_wins_then_slurm_then_kubernetes_then_the_whole_campaign() {
        let k8s = [("JOB_COMPLETION_INDEX", "2")];
        let mut both: Vec<(&str, &str)> = SLURM.to_vec();
        both.extend(k8s);
        assert_eq!(
            with(&both, Some(shard(1, 2)), None),
            Ok((shard(1, 2), ShardSource::Flag))
        );
        assert_eq!(
            with(&both, None, Some(4)),
            Ok((shard(3, 4), ShardSource::Slurm))
        );
        assert_eq!(
            with(&SLURM, None, None),
            Ok((shard(3, 4), ShardSource::Slurm))
        );
        assert_eq!(
            with(&k8s, None, Some(3)),
            Ok((shard(3, 3), ShardSource::Kubernetes))
        );
        assert_eq!(
            with(&[("JOB_COMPLETION_INDEX", "0")], None, Some(1)),
            Ok((shard(1, 1), ShardSource::Kubernetes))
        );
        assert_eq!(
            with(&[], None, None),
            Ok((Shard::WHOLE, ShardSource::Whole))
        );
        // The first and last tasks of an array from 1.
        let array = |id: &'static str| {
            [
                ("SLURM_ARRAY_TASK_ID", id),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ]
        };
        assert_eq!(with(&array("1"), None, None).unwrap().0, shard(1, 4));
        assert_eq!(with(&array("4"), None, None).unwrap().0, shard(4, 4));
        assert_eq!(
            with(
                &[
                    ("SLURM_ARRAY_TASK_ID", "1"),
                    ("SLURM_ARRAY_TASK_MIN", "1"),
                    ("SLURM_ARRAY_TASK_COUNT", "4"),
                    ("SLURM_ARRAY_TASK_STEP", "1")
                ],
                None,
                None
            )
            .unwrap()
            .0,
            shard(1, 4)
        );
    }

    #[test]
    fn refusals_name_the_variable_and_its_value() {
        let slurm_with = |key: &str, value: &'static str| -> Vec<(String, &'static str)> {
            let mut v: Vec<(String, &str)> =
                SLURM.iter().map(|(k, v)| ((*k).to_owned(), *v)).collect();
            match v.iter_mut().find(|(k, _)| k == key) {
                Some(kv) => kv.1 = value,
                None => v.push((key.to_owned(), value)),
            }
            v
        };
        let run = |vars: Vec<(String, &str)>, shards| {
            let refs: Vec<(&str, &str)> = vars.iter().map(|(k, v)| (k.as_str(), *v)).collect();
            with(&refs, None, shards).unwrap_err()
        };
        for (key, value, needle) in [
            (
                "SLURM_ARRAY_TASK_ID",
                "x",
                "SLURM_ARRAY_TASK_ID=\"x\" is not a whole number",
            ),
            (
                "SLURM_ARRAY_TASK_ID",
                "4",
                "SLURM_ARRAY_TASK_ID=4 is outside the array's 4 tasks",
            ),
            (
                "SLURM_ARRAY_TASK_ID",
                "9",
                "SLURM_ARRAY_TASK_ID=9 is outside",
            ),
            ("SLURM_ARRAY_TASK_STEP", "2", "SLURM_ARRAY_TASK_STEP=2"),
            ("SLURM_ARRAY_TASK_MAX", "9", "SLURM_ARRAY_TASK_MAX=9"),
            ("SLURM_ARRAY_TASK_MAX", "4", "SLURM_ARRAY_TASK_MAX=4"),
            ("SLURM_ARRAY_TASK_COUNT", "0", "SLURM_ARRAY_TASK_COUNT=0"),
        ] {
            let e = run(slurm_with(key, value), None);
            assert!(e.contains(needle), "{key}={value}: {e}");
        }
        let e = run(
            SLURM.iter().map(|(k, v)| ((*k).to_owned(), *v)).collect(),
            Some(5),
        );
        assert!(
            e.contains("--shards 5 disagrees with SLURM_ARRAY_TASK_COUNT=4"),
            "{e}"
        );
        let e = with(
            &[
                ("SLURM_ARRAY_TASK_ID", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "2"),
            ],
            None,
            None,
        )
        .unwrap_err();
        assert!(e.contains("SLURM_ARRAY_TASK_MIN is not"), "{e}");
        let e = with(
            &[("SLURM_ARRAY_TASK_ID", "1"), ("SLURM_ARRAY_TASK_MIN", "1")],
            None,
            None,
        )
        .unwrap_err();
        assert!(e.contains("SLURM_ARRAY_TASK_COUNT is not"), "{e}");
        let e = with(&[("JOB_COMPLETION_INDEX", "3")], None, Some(3)).unwrap_err();
        assert!(
            e.contains("JOB_COMPLETION_INDEX=3 is not below --shards 3"),
            "{e}"
        );
        let e = with(&[("JOB_COMPLETION_INDEX", "0")], None, None).unwrap_err();
        assert!(e.contains("give --shards N"), "{e}");
        let e = with(&[("JOB_COMPLETION_INDEX", "-1")], None, Some(2)).unwrap_err();
        assert!(e.contains("JOB_COMPLETION_INDEX=\"-1\""), "{e}");
        let e = with(&[], None, Some(2)).unwrap_err();
        assert!(e.contains("--shards 2 needs JOB_COMPLETION_INDEX"), "{e}");
        let e = with(&[], Some(shard(1, 2)), Some(2)).unwrap_err();
        assert!(e.contains("with --shard I/N give no --shards"), "{e}");
        let e = with(&[("JOB_COMPLETION_INDEX", "0")], None, Some(0)).unwrap_err();
        assert!(
            e.contains("JOB_COMPLETION_INDEX=0 is not below --shards 0"),
            "{e}"
        );
        let e = with(&[("JOB_COMPLETION_INDEX", "0")], None, Some(2_000_000)).unwrap_err();
        assert!(e.contains("shard count must be 1 to 1000000"), "{e}");
    }

    #[test]
    fn the_summary_note_says_where_the_shard_came_from() {
        assert_eq!(
            ShardSource::Slurm.note(&shard(2, 4)),
            " (shard 2/4 from SLURM_ARRAY_TASK_ID)"
        );
        assert_eq!(
            ShardSource::Kubernetes.note(&shard(1, 3)),
            " (shard 1/3 from JOB_COMPLETION_INDEX)"
        );
        assert_eq!(ShardSource::Flag.note(&shard(1, 3)), "");
        assert_eq!(ShardSource::Whole.note(&Shard::WHOLE), "");
    }
}
