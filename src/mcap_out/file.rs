//! Writing an MCAP file atomically and deterministically: into a temporary file
//! in the target's directory, renamed into place once complete (as every result
//! file, [`crate::output_files`]); zstd chunks compressed on the calling thread, a
//! fixed library string and no wall-clock time anywhere, so that the same run gives
//! the same bytes.

use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

use crate::error::AppError;
use crate::output_files::temp_file_builder;

/// The MCAP header's library string.
pub fn library() -> String {
    format!("upright {}", env!("CARGO_PKG_VERSION"))
}

/// A writer into `w` with upright's options.
///
/// # Errors
/// The MCAP writer's, when writing the header fails.
pub fn writer<W: Write + Seek>(w: W) -> mcap::McapResult<mcap::Writer<W>> {
    mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        // One thread: deterministic chunks, and no threads of its own beside the
        // experiment's workers.
        .compression_threads(0)
        .library(library())
        .create(w)
}

/// Writes `path` atomically with what `fill` writes into a seekable stream.
///
/// # Errors
/// [`AppError::Io`] naming the path: the directory or temporary file cannot be
/// made, `fill` fails (an MCAP error is given as the I/O error's cause), or the file
/// cannot be flushed or renamed.
pub fn write_atomic_seekable<F>(path: &Path, fill: F) -> Result<(), AppError>
where
    F: FnOnce(&mut BufWriter<&mut std::fs::File>) -> std::io::Result<()>,
{
    let io = |e: std::io::Error| AppError::Io {
        path: path.to_path_buf(),
        source: e,
    };
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(io)?;
    let mut tmp = temp_file_builder().tempfile_in(&dir).map_err(io)?;
    {
        let mut buf = BufWriter::new(tmp.as_file_mut());
        fill(&mut buf).map_err(io)?;
        buf.flush().map_err(io)?;
    }
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}
