//! Build script of `upright`: the build fingerprint.
//!
//! Exports `UPRIGHT_SOURCE_HASH`, 16 hex digits of FNV-1a (64 bit, `src/fnv.rs`) over every file that
//! determines the `upright` binary's results: everything under `core/src`,
//! `plugins/src`, `robots/src`, `robots/data` and `src`, `Cargo.lock` and the four
//! `Cargo.toml`s, in sorted order of their `/`-separated paths, each file's path and
//! content. Trial journals record it so that a journal written by another build is not
//! silently resumed. If any of them cannot be read, the fingerprint is `unknown` and
//! Cargo prints a warning.

use std::path::Path;

#[path = "src/fnv.rs"]
mod fnv;

/// Directories hashed with everything in them.
const DIRS: [&str; 5] = [
    "core/src",
    "plugins/src",
    "robots/src",
    "robots/data",
    "src",
];

/// Single files hashed.
const FILES: [&str; 5] = [
    "Cargo.lock",
    "Cargo.toml",
    "core/Cargo.toml",
    "plugins/Cargo.toml",
    "robots/Cargo.toml",
];

fn main() {
    for p in DIRS.iter().chain(&FILES) {
        println!("cargo:rerun-if-changed={p}");
    }
    let root = std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default();
    let hash = fingerprint(Path::new(&root)).unwrap_or_else(|e| {
        println!("cargo:warning=build fingerprint UPRIGHT_SOURCE_HASH is \"unknown\": {e}");
        "unknown".to_string()
    });
    println!("cargo:rustc-env=UPRIGHT_SOURCE_HASH={hash}");
}

/// The fingerprint of the files under `root`, or what could not be read.
fn fingerprint(root: &Path) -> Result<String, String> {
    let mut files: Vec<String> = FILES.iter().map(|f| (*f).to_string()).collect();
    for d in DIRS {
        walk(root, d, &mut files)?;
    }
    files.sort();
    let mut parts = Vec::with_capacity(2 * files.len());
    for f in &files {
        let content = std::fs::read(root.join(f)).map_err(|e| format!("{f}: {e}"))?;
        parts.push(f.as_bytes().to_vec());
        parts.push(content);
    }
    let parts: Vec<&[u8]> = parts.iter().map(Vec::as_slice).collect();
    Ok(fnv::fnv1a(&parts))
}

/// Adds the files under `root/rel` (recursively) to `out` as `/`-separated paths
/// relative to `root`.
fn walk(root: &Path, rel: &str, out: &mut Vec<String>) -> Result<(), String> {
    let entries = std::fs::read_dir(root.join(rel)).map_err(|e| format!("{rel}: {e}"))?;
    for entry in entries {
        let entry = entry.map_err(|e| format!("{rel}: {e}"))?;
        let name = entry.file_name();
        let path = format!("{rel}/{}", name.to_string_lossy());
        if root.join(&path).is_dir() {
            walk(root, &path, out)?;
        } else {
            out.push(path);
        }
    }
    Ok(())
}
