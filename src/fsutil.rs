//! File helpers: atomic writes (temporary file in the same folder, then rename) and an early
//! writability check so nothing is computed when the output cannot be stored.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Result;

use crate::pipeline::UserError;

/// Temporary sibling of `path` that keeps its extension (the PNG encoder picks the format from
/// it) and is unique to this process and call.
pub fn temp_sibling(path: &Path) -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".tmp-{}-{n}-{name}", std::process::id()))
}

/// Write `bytes` to `path` atomically: readers see the old file or the whole new one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temp_sibling(path);
    let write = || -> std::io::Result<()> {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        fs::rename(&tmp, path)
    };
    write().map_err(|e| {
        let _ = fs::remove_file(&tmp);
        anyhow::Error::new(e).context(format!("writing {}", path.display()))
    })
}

/// Create each folder (and parents) and prove it writable with a probe file. On failure,
/// folders this call created are removed again, so a rejected invocation leaves no trace; the
/// error is a user error naming the option that chose the folder.
pub fn ensure_writable_dirs(dirs: &[(&Path, &str)]) -> Result<()> {
    let mut created: Vec<PathBuf> = Vec::new();
    for (dir, option) in dirs {
        let mut missing: Vec<PathBuf> = dir
            .ancestors()
            .take_while(|a| !a.as_os_str().is_empty() && !a.exists())
            .map(Path::to_path_buf)
            .collect();
        let probe = || -> std::io::Result<()> {
            fs::create_dir_all(dir)?;
            let p = temp_sibling(&dir.join("probe"));
            fs::File::create(&p)?;
            fs::remove_file(&p)
        };
        let outcome = probe();
        missing.retain(|m| m.exists());
        created.extend(missing);
        if let Err(e) = outcome {
            for d in &created {
                let _ = fs::remove_dir(d);
            }
            return Err(UserError::new(format!(
                "{option} {}: folder is not writable ({e}); allowed: a writable folder",
                dir.display()
            ))
            .into());
        }
    }
    Ok(())
}
