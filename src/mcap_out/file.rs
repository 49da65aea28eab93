//! Writing an MCAP file deterministically: zstd chunks compressed on the calling
//! thread, a fixed library string and no wall-clock time anywhere, so that the same
//! run gives the same bytes (written atomically as every result file,
//! [`crate::output_files::write_atomic_seekable`]).

use std::io::{Seek, Write};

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
