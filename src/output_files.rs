//! Writing result files so that nothing is ever left half-written: every file is
//! written to a temporary file in its directory, flushed, and renamed into place.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::AppError;

/// Writes `path` atomically with the bytes produced by `fill`.
///
/// # Errors
/// [`AppError::Io`] naming the path.
pub fn write_atomic<F>(path: &Path, fill: F) -> Result<(), AppError>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    write_atomic_seekable(path, |w| fill(w))
}

/// [`write_atomic`] for writers that need to seek back in the file (an MCAP
/// file's summary offsets): `fill` gets the buffered temporary file itself.
///
/// # Errors
/// [`AppError::Io`] naming the path: the directory or temporary file cannot be
/// made, `fill` fails, or the file cannot be flushed or renamed.
pub fn write_atomic_seekable<F>(path: &Path, fill: F) -> Result<(), AppError>
where
    F: FnOnce(&mut BufWriter<&mut File>) -> std::io::Result<()>,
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

/// A temporary-file builder whose files get the mode an ordinary `File::create`
/// would give (0666 less the umask), not tempfile's private 0600: results are meant
/// to be read by others.
pub fn temp_file_builder() -> tempfile::Builder<'static, 'static> {
    let mut b = tempfile::Builder::new();
    b.prefix(".upright-").suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        b.permissions(std::fs::Permissions::from_mode(0o666));
    }
    b
}

/// Writes a value as pretty JSON, atomically.
///
/// # Errors
/// [`AppError::Io`] naming the path.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<(), AppError> {
    write_atomic(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value).map_err(std::io::Error::other)?;
        writeln!(w)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_leaves_no_partial_file_on_error() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("x.txt");
        let r = write_atomic(&path, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("interrupted"))
        });
        assert!(r.is_err());
        assert!(!path.exists());
        let leftovers = std::fs::read_dir(dir.path()).expect("dir").count();
        assert_eq!(leftovers, 0, "temporary file removed");
        write_atomic(&path, |w| w.write_all(b"whole")).expect("write");
        assert_eq!(std::fs::read_to_string(&path).expect("read"), "whole");
    }
}

#[cfg(all(test, unix))]
mod mode_tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt;

    /// Result files get the same mode as a file made by `File::create`.
    #[test]
    fn atomic_files_get_an_ordinary_mode() {
        let dir = tempfile::tempdir().expect("tempdir");
        let atomic = dir.path().join("a.txt");
        write_atomic(&atomic, |w| w.write_all(b"x")).expect("write");
        let plain = dir.path().join("b.txt");
        std::fs::File::create(&plain).expect("create");
        let mode = |p: &Path| std::fs::metadata(p).expect("meta").permissions().mode() & 0o777;
        assert_eq!(mode(&atomic), mode(&plain));
        assert_eq!(std::fs::read(&atomic).expect("read"), b"x");
    }
}
