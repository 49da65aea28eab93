//! The trial journal: one JSON line per finished trial, appended and flushed as each
//! trial finishes, so a killed sweep loses no finished work and resumes where it
//! stopped. The first line is a header identifying the experiment; a journal of
//! another experiment (another parsed scenario, `--quick`, shard or version) is refused.
//! The header also records the build that wrote it ([`BUILD`]): a journal of another
//! build is refused while trials are left to run (resuming would mix trials of two
//! builds), and read back with a warning once complete.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::trial::TrialResult;
use crate::error::AppError;

/// File name of the journal in an experiment's output directory.
pub const JOURNAL: &str = "trials.jsonl";

/// The fingerprint of this build of upright: 16 hex digits hashing the sources, robot
/// data and manifests it was built from (`build.rs`), or `unknown` if the build could
/// not read them.
pub const BUILD: &str = env!("UPRIGHT_SOURCE_HASH");

/// Identifies the experiment a journal belongs to, and the build that wrote it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct JournalHeader {
    /// Format tag.
    pub format: String,
    /// Hash of the parsed scenario (its file path left out), the experiment as run
    /// (`--quick` applied) and the upright version: comments and formatting of the
    /// scenario file do not change it.
    pub experiment: String,
    /// Scenario name.
    pub scenario: String,
    /// `--quick` or not.
    pub quick: bool,
    /// Shard `k` of `n` (1-based), `[1, 1]` for a whole run.
    pub shard: [usize; 2],
    /// Trials in the whole experiment.
    pub trials_total: usize,
    /// The [`BUILD`] that wrote the journal; `None` in journals of upright before it
    /// recorded one. Not part of the experiment's identity
    /// ([`same_experiment`](Self::same_experiment)): a change of code (a default
    /// parameter of the gait engine, say) changes the results without changing the
    /// experiment's hash, so a journal of another build is refused while trials are left
    /// to run, and read back with a warning once every trial is in it.
    #[serde(default)]
    pub build: Option<String>,
}

impl JournalHeader {
    /// Whether `self` and `other` identify the same experiment: every field equal except
    /// [`build`](Self::build).
    pub fn same_experiment(&self, other: &Self) -> bool {
        let Self {
            format,
            experiment,
            scenario,
            quick,
            shard,
            trials_total,
            build: _,
        } = self;
        *format == other.format
            && *experiment == other.experiment
            && *scenario == other.scenario
            && *quick == other.quick
            && *shard == other.shard
            && *trials_total == other.trials_total
    }

    /// The build that wrote the journal, for messages: `build <fingerprint>`, or
    /// `an older upright` if it recorded none.
    pub fn build_name(&self) -> String {
        self.build
            .as_ref()
            .map_or_else(|| "an older upright".into(), |b| format!("build {b}"))
    }
}

pub use crate::fnv::fnv1a;

/// An open journal.
pub struct Journal {
    path: PathBuf,
    file: File,
}

impl Journal {
    /// Opens (creating or resuming) the journal in `dir`. Returns the journal and the
    /// trials already finished, keyed by trial index. A last line cut short by a
    /// kill is dropped (and its trial run again).
    ///
    /// # Errors
    /// I/O errors, a journal whose header belongs to another experiment, or one of
    /// another build with trials of the shard left to run (see [`finished_trials`]).
    pub fn open(
        dir: &Path,
        header: &JournalHeader,
    ) -> Result<(Self, BTreeMap<usize, TrialResult>), AppError> {
        std::fs::create_dir_all(dir).map_err(|e| AppError::Io {
            path: dir.to_path_buf(),
            source: e,
        })?;
        let path = dir.join(JOURNAL);
        let io = |e: std::io::Error| AppError::Io {
            path: path.clone(),
            source: e,
        };
        let mut done = BTreeMap::new();
        let mut valid_len: u64 = 0;
        let exists = path.exists();
        if exists {
            let (h, results, len) = read_journal(&path)?;
            if let Some(h) = h {
                if !h.same_experiment(header) {
                    return Err(mismatch(&path, &h, header));
                }
                check_build(&path, &h, header, &results)?;
                done = results;
                valid_len = len;
            }
        }
        let file = OpenOptions::new()
            .create(true)
            .read(true)
            .write(true)
            .truncate(false)
            .open(&path)
            .map_err(io)?;
        // Drop a torn last line (or a torn header) by truncating to the last full line.
        file.set_len(valid_len).map_err(io)?;
        let mut j = Self {
            path: path.clone(),
            file,
        };
        use std::io::Seek;
        j.file.seek(std::io::SeekFrom::End(0)).map_err(io)?;
        if valid_len == 0 {
            let line =
                serde_json::to_string(header).map_err(|e| AppError::Message(e.to_string()))?;
            writeln!(j.file, "{line}").map_err(io)?;
            j.file.flush().map_err(io)?;
        }
        Ok((j, done))
    }

    /// Appends one finished trial and flushes it to the OS.
    ///
    /// # Errors
    /// I/O errors.
    pub fn append(&mut self, r: &TrialResult) -> Result<(), AppError> {
        let line = serde_json::to_string(r).map_err(|e| AppError::Message(e.to_string()))?;
        let io = |e: std::io::Error| AppError::Io {
            path: self.path.clone(),
            source: e,
        };
        self.file.write_all(line.as_bytes()).map_err(io)?;
        self.file.write_all(b"\n").map_err(io)?;
        self.file.flush().map_err(io)
    }
}

/// The trials already finished in `dir`'s journal, without creating or changing
/// anything; empty if there is no journal. With them, a warning to print if the journal
/// was written by another build than `header`'s and holds every trial of the shard:
/// nothing is left to run, so the outputs are rewritten from its trials.
///
/// # Errors
/// A journal of another experiment, a malformed one, or one written by another build
/// (or by an older upright that recorded none) with trials of the shard left to run:
/// resuming would mix the trials of two builds.
pub fn finished_trials(
    dir: &Path,
    header: &JournalHeader,
) -> Result<(BTreeMap<usize, TrialResult>, Option<String>), AppError> {
    let path = dir.join(JOURNAL);
    if !path.exists() {
        return Ok((BTreeMap::new(), None));
    }
    let (h, results, _) = read_journal(&path)?;
    match h {
        Some(h) if !h.same_experiment(header) => Err(mismatch(&path, &h, header)),
        Some(h) => {
            let warning = check_build(&path, &h, header, &results)?;
            Ok((results, warning))
        }
        None => Ok((BTreeMap::new(), None)),
    }
}

/// Checks the build of a journal `found` of the experiment of `header` holding the
/// trials `done`: `None` if the same build wrote it, the warning of
/// [`finished_trials`] if another did and no trial of the shard is left, else an error.
fn check_build(
    path: &Path,
    found: &JournalHeader,
    header: &JournalHeader,
    done: &BTreeMap<usize, TrialResult>,
) -> Result<Option<String>, AppError> {
    if found.build == header.build {
        return Ok(None);
    }
    // The shard's trials, as `run_experiment` picks them.
    let [k, n] = header.shard;
    let (finished, left): (Vec<usize>, Vec<usize>) = (0..header.trials_total)
        .filter(|&i| n > 0 && crate::shard::shard_of(i, n) == k)
        .partition(|i| done.contains_key(i));
    let (finished, left) = (finished.len(), left.len());
    if left == 0 {
        return Ok(Some(format!(
            "warning: {}: this journal was written by {}, not by this build ({}); it holds \
             every trial of this run, so the outputs are rewritten from its trials and \
             nothing was rerun. To rerun them with this build, use a fresh --out directory",
            path.display(),
            found.build_name(),
            header.build_name()
        )));
    }
    Err(AppError::Message(format!(
        "{}: this journal was written by {}, not by this build ({}): {finished} trials are \
         finished in it and {left} remain, and resuming would mix trials of two builds. Use \
         another --out directory or delete the journal",
        path.display(),
        found.build_name(),
        header.build_name()
    )))
}

fn mismatch(path: &Path, h: &JournalHeader, header: &JournalHeader) -> AppError {
    AppError::Message(format!(
        "{}: this journal belongs to another experiment (scenario {:?}, quick {}, shard {}/{}, \
         hash {}); this run is scenario {:?}, quick {}, shard {}/{}, hash {}. Use another --out \
         directory or delete the journal",
        path.display(),
        h.scenario,
        h.quick,
        h.shard[0],
        h.shard[1],
        h.experiment,
        header.scenario,
        header.quick,
        header.shard[0],
        header.shard[1],
        header.experiment
    ))
}

/// What [`read_journal`] finds: the header (if any), the complete trial lines by
/// trial index, and the byte length of the complete part.
pub type JournalContents = (Option<JournalHeader>, BTreeMap<usize, TrialResult>, u64);

/// Reads a journal: its header, its complete trial lines, and the byte length of
/// the complete part.
///
/// # Errors
/// I/O errors, or a malformed line that is not the last one.
pub fn read_journal(path: &Path) -> Result<JournalContents, AppError> {
    let f = File::open(path).map_err(|e| AppError::Io {
        path: path.to_path_buf(),
        source: e,
    })?;
    let mut reader = BufReader::new(f);
    let mut header = None;
    let mut results = BTreeMap::new();
    let mut len: u64 = 0;
    let mut line = String::new();
    let mut lineno = 0;
    loop {
        line.clear();
        let n = reader.read_line(&mut line).map_err(|e| AppError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        if n == 0 {
            break;
        }
        lineno += 1;
        if !line.ends_with('\n') {
            break; // torn last line
        }
        let text = line.trim_end();
        if lineno == 1 {
            match serde_json::from_str::<JournalHeader>(text) {
                Ok(h) => header = Some(h),
                Err(e) => {
                    return Err(AppError::BadData {
                        path: path.to_path_buf(),
                        message: format!("line 1: not a trial journal header: {e}"),
                    });
                }
            }
        } else {
            match serde_json::from_str::<TrialResult>(text) {
                Ok(r) => {
                    results.insert(r.trial, r);
                }
                Err(e) => {
                    return Err(AppError::BadData {
                        path: path.to_path_buf(),
                        message: format!("line {lineno}: malformed trial record: {e}"),
                    });
                }
            }
        }
        len += n as u64;
    }
    Ok((header, results, len))
}
