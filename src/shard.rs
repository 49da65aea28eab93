//! Which shard of an experiment this process runs: from `--shard K/N`, `--shards N`,
//! or a batch scheduler's array-job environment, so that a cluster job needs no glue
//! script to turn its task index into a shard.
//!
//! - **Slurm** job arrays (`sbatch --array=…`): `SLURM_ARRAY_TASK_ID` with
//!   `SLURM_ARRAY_TASK_MIN`, `SLURM_ARRAY_TASK_MAX`, `SLURM_ARRAY_TASK_STEP` and
//!   `SLURM_ARRAY_TASK_COUNT`, whatever the array's base (`0-7`, `1-8`, `0-14:2`):
//!   the shard is the task's position in the array, the count the array's size.
//! - **Kubernetes** indexed jobs (`completionMode: Indexed`): `JOB_COMPLETION_INDEX`
//!   (0-based). Kubernetes does not tell the pod the job's `completions`, so the
//!   count comes from `--shards N`.
//!
//! An explicit `--shard K/N` always wins; without any of these, the whole experiment
//! runs as shard 1/1.

use std::fmt;

/// The shard (1-based) of `count` that runs trial `index`: trials are dealt out in
/// turn, trial i to shard i mod count + 1, so every shard gets every count-th trial.
pub fn shard_of(index: usize, count: usize) -> usize {
    index % count + 1
}

/// A shard: `index` of `count`, 1-based, with where it came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard number, 1 ≤ index ≤ count.
    pub index: usize,
    /// Number of shards, ≥ 1.
    pub count: usize,
    /// Where the shard came from ("--shard", "SLURM_ARRAY_TASK_ID=3", …), for the
    /// run's log.
    pub source: String,
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "shard {}/{} ({})", self.index, self.count, self.source)
    }
}

/// The shard to run from the command line's `--shard K/N` and `--shards N` and the
/// environment (`env(name)` reads a variable; [`std::env::var`] in the program,
/// a map in tests).
///
/// # Errors
/// A message naming the option or variable and its value: an unparsable number, an
/// index outside the array, a Kubernetes index without `--shards`, a Slurm array
/// whose task ids are not evenly spaced, or `--shards` disagreeing with the Slurm
/// array's size.
pub fn resolve(
    shard: Option<(usize, usize)>,
    shards: Option<usize>,
    env: impl Fn(&str) -> Option<String>,
) -> Result<Shard, String> {
    if let Some((index, count)) = shard {
        if shards.is_some_and(|n| n != count) {
            return Err(format!(
                "--shard {index}/{count} and --shards {} disagree: give one of them",
                shards.unwrap_or_default()
            ));
        }
        return checked(index, count, "--shard".into());
    }
    if shards == Some(0) {
        return Err("--shards 0: need at least one shard".into());
    }
    let num = |name: &str| -> Result<Option<i64>, String> {
        match env(name) {
            None => Ok(None),
            Some(v) if v.trim().is_empty() => Ok(None),
            Some(v) => v
                .trim()
                .parse::<i64>()
                .map(Some)
                .map_err(|_| format!("{name}={v:?} is not an integer")),
        }
    };
    if let Some(id) = num("SLURM_ARRAY_TASK_ID")? {
        let min = num("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let max = num("SLURM_ARRAY_TASK_MAX")?;
        let step = num("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
        let count = num("SLURM_ARRAY_TASK_COUNT")?;
        let span = max.map(|m| (m - min) / step + 1);
        let count = match (count, span) {
            (Some(c), Some(s)) if c != s => {
                return Err(format!(
                    "SLURM_ARRAY_TASK_COUNT={c} but the ids run {min}..={} in steps of {step} \
                     ({s} tasks): the array's ids are not evenly spaced; use --array=0-{} or --shard K/N",
                    max.unwrap_or_default(),
                    c - 1
                ));
            }
            (Some(c), _) => c,
            (None, Some(s)) => s,
            (None, None) => match shards {
                Some(n) => n as i64,
                None => {
                    return Err(format!(
                        "SLURM_ARRAY_TASK_ID={id} is set but neither SLURM_ARRAY_TASK_COUNT nor \
                         SLURM_ARRAY_TASK_MAX: pass --shards N"
                    ));
                }
            },
        };
        if (id - min) % step != 0 {
            return Err(format!(
                "SLURM_ARRAY_TASK_ID={id} is not on the array's grid (min {min}, step {step})"
            ));
        }
        let index = (id - min) / step + 1;
        if let Some(n) = shards
            && n as i64 != count
        {
            return Err(format!(
                "--shards {n} but the Slurm array has {count} tasks: drop --shards or resize the array"
            ));
        }
        return checked_i64(index, count, format!("SLURM_ARRAY_TASK_ID={id}"));
    }
    if let Some(i) = num("JOB_COMPLETION_INDEX")? {
        let Some(n) = shards else {
            return Err(format!(
                "JOB_COMPLETION_INDEX={i} is set (a Kubernetes indexed job) but the number of \
                 shards is not: pass --shards N with N the job's completions"
            ));
        };
        return checked_i64(i + 1, n as i64, format!("JOB_COMPLETION_INDEX={i}"));
    }
    match shards {
        Some(n) => Err(format!(
            "--shards {n} needs a scheduler's task index (SLURM_ARRAY_TASK_ID or \
             JOB_COMPLETION_INDEX) in the environment; to run one shard by hand use --shard K/{n}"
        )),
        None => Ok(Shard {
            index: 1,
            count: 1,
            source: "whole experiment".into(),
        }),
    }
}

fn checked_i64(index: i64, count: i64, source: String) -> Result<Shard, String> {
    if index < 1 || count < 1 || index > count {
        return Err(format!(
            "{source}: shard {index} of {count} is outside 1..={count}"
        ));
    }
    Ok(Shard {
        index: index as usize,
        count: count as usize,
        source,
    })
}

fn checked(index: usize, count: usize, source: String) -> Result<Shard, String> {
    checked_i64(index as i64, count as i64, source)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        let m: HashMap<&str, &str> = vars.iter().copied().collect();
        move |k| m.get(k).map(|v| v.to_string())
    }

    fn pair(s: Result<Shard, String>) -> (usize, usize) {
        let s = s.unwrap_or_else(|e| panic!("{e}"));
        (s.index, s.count)
    }

    #[test]
    fn nothing_given_is_the_whole_experiment() {
        assert_eq!(pair(resolve(None, None, env(&[]))), (1, 1));
    }

    #[test]
    fn an_explicit_shard_wins_over_the_environment() {
        let e = env(&[
            ("SLURM_ARRAY_TASK_ID", "5"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
        ]);
        assert_eq!(pair(resolve(Some((2, 4)), None, e)), (2, 4));
    }

    #[test]
    fn slurm_arrays_of_any_base_and_step() {
        // --array=0-7
        let e = env(&[
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_MAX", "7"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
        ]);
        assert_eq!(pair(resolve(None, None, e)), (1, 8));
        // --array=1-8
        let e = env(&[
            ("SLURM_ARRAY_TASK_ID", "8"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "8"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
        ]);
        assert_eq!(pair(resolve(None, None, e)), (8, 8));
        // --array=10-24:2 (8 tasks)
        let e = env(&[
            ("SLURM_ARRAY_TASK_ID", "14"),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_MAX", "24"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
        ]);
        assert_eq!(pair(resolve(None, None, e)), (3, 8));
        // Only the count known.
        let e = env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert_eq!(pair(resolve(None, None, e)), (4, 4));
    }

    #[test]
    fn slurm_lists_that_are_not_a_grid_are_an_error() {
        // --array=1,3,7
        let e = env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "7"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ]);
        let m = resolve(None, None, e).expect_err("an error");
        assert!(m.contains("not evenly spaced"), "{m}");
    }

    #[test]
    fn kubernetes_needs_the_count() {
        let e = env(&[("JOB_COMPLETION_INDEX", "0")]);
        assert_eq!(pair(resolve(None, Some(6), e)), (1, 6));
        let e = env(&[("JOB_COMPLETION_INDEX", "5")]);
        assert_eq!(pair(resolve(None, Some(6), e)), (6, 6));
        let e = env(&[("JOB_COMPLETION_INDEX", "6")]);
        assert!(
            resolve(None, Some(6), e)
                .expect_err("an error")
                .contains("outside")
        );
        let e = env(&[("JOB_COMPLETION_INDEX", "2")]);
        assert!(
            resolve(None, None, e)
                .expect_err("an error")
                .contains("--shards")
        );
    }

    #[test]
    fn bad_values_name_the_variable() {
        let e = env(&[("SLURM_ARRAY_TASK_ID", "x")]);
        assert!(
            resolve(None, None, e)
                .expect_err("an error")
                .contains("SLURM_ARRAY_TASK_ID=\"x\"")
        );
        let e = env(&[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert!(
            resolve(None, Some(3), e)
                .expect_err("an error")
                .contains("--shards 3")
        );
        assert!(
            resolve(None, Some(3), env(&[]))
                .expect_err("an error")
                .contains("--shard K/3")
        );
        assert!(
            resolve(Some((1, 2)), Some(3), env(&[]))
                .expect_err("an error")
                .contains("disagree")
        );
    }
}
