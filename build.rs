//! Build script: embeds `GRAINFLOW_SOURCE_HASH`, the hash of the sources that decide a run's
//! result (see `src/pipeline/source_hash.rs`, shared with the library), part of every cache
//! key.

#[path = "src/pipeline/source_hash.rs"]
mod source_hash;

use std::env;
use std::error::Error;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn Error>> {
    let root = PathBuf::from(env::var("CARGO_MANIFEST_DIR")?);
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=src/pipeline/source_hash.rs");
    for rel in source_hash::HASHED_PATHS {
        if !root.join(rel).exists() {
            return Err(format!("{rel} is listed in HASHED_PATHS but does not exist").into());
        }
        println!("cargo:rerun-if-changed={rel}");
    }
    let hash = source_hash::source_hash(&root)?;
    println!("cargo:rustc-env=GRAINFLOW_SOURCE_HASH={hash}");
    Ok(())
}
