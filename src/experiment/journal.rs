//! The trial journal: one JSON line per finished trial, appended and flushed as each
//! trial finishes, so a killed sweep loses no finished work and resumes where it
//! stopped. The first line is a header identifying the experiment; a journal of
//! another experiment (another parsed scenario, `--quick`, shard or version) is refused.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::trial::TrialResult;
use crate::error::AppError;

/// File name of the journal in an experiment's output directory.
pub const JOURNAL: &str = "trials.jsonl";

/// Identifies the experiment a journal belongs to.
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
}

/// FNV-1a, 64 bit: a stable hash of the experiment's definition.
pub fn fnv1a(parts: &[&[u8]]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for &b in *p {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        h ^= 0xff;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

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
    /// I/O errors, or a journal whose header belongs to another experiment.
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
                if &h != header {
                    return Err(mismatch(&path, &h, header));
                }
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
/// anything; empty if there is no journal.
///
/// # Errors
/// A journal of another experiment, or a malformed one.
pub fn finished_trials(
    dir: &Path,
    header: &JournalHeader,
) -> Result<BTreeMap<usize, TrialResult>, AppError> {
    let path = dir.join(JOURNAL);
    if !path.exists() {
        return Ok(BTreeMap::new());
    }
    let (h, results, _) = read_journal(&path)?;
    match h {
        Some(h) if &h != header => Err(mismatch(&path, &h, header)),
        Some(_) => Ok(results),
        None => Ok(BTreeMap::new()),
    }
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
