//! `grainflow diff <ref>`: the claims whose verdict flipped, or whose deciding number moved by
//! more than k combined standard errors (Holm-corrected), between the verdict file committed
//! at a git ref and the one in the working tree. Exit 1 when a verdict flipped, 2 when either
//! file cannot be had.

use std::path::Path;
use std::process::Command;

use anyhow::Result;
use clap::Args;

use crate::pipeline::UserError;
use crate::report::diff::compare;
use crate::report::verdicts::{relative_path, VerdictFile};

/// Default k: moves beyond 3 combined standard errors (family-wise level 0.0027).
pub const DEFAULT_K: f64 = 3.0;

/// Arguments of `grainflow diff`.
#[derive(Debug, Args)]
pub struct DiffArgs {
    /// Git ref (commit, branch, tag, HEAD~1) whose committed verdict file to compare with.
    #[arg(value_name = "REF")]
    git_ref: String,
    /// Profile whose verdict file (verdicts/<profile>.ron) to compare.
    #[arg(long, short, default_value = "ci")]
    profile: String,
    /// List numbers moved by more than K combined standard errors (as a two-sided
    /// family-wise level, Holm-corrected over the claims compared).
    #[arg(long, default_value_t = DEFAULT_K, value_parser = parse_k)]
    k: f64,
}

/// Parse `--k`: a positive finite number.
pub fn parse_k(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(k) if k.is_finite() && k > 0.0 => Ok(k),
        _ => Err(format!(
            "`{text}`: allowed: a positive number of standard errors"
        )),
    }
}

/// The verdict file of `profile` as committed at `git_ref` (read from the current folder's
/// repository with `git show`), and a label naming it; a user error (exit 2) when git cannot
/// show it.
pub fn committed(git_ref: &str, profile: &str) -> Result<(String, VerdictFile)> {
    let rel = relative_path(profile);
    let spec = format!("{git_ref}:./{}", rel.display());
    let out = Command::new("git")
        .args(["show", &spec])
        .output()
        .map_err(|e| UserError::new(format!("{spec}: cannot run git ({e})")))?;
    if !out.status.success() {
        let why = String::from_utf8_lossy(&out.stderr);
        return Err(UserError::new(format!(
            "{} at `{git_ref}`: not found (git show {spec}: {}); commit it with `make bless-verdicts`",
            rel.display(),
            why.trim()
        ))
        .into());
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let file = VerdictFile::parse(&text)
        .map_err(|e| UserError::new(format!("{} at `{git_ref}`: {e:#}", rel.display())))?;
    Ok((git_ref.to_string(), file))
}

/// The working tree's verdict file of `profile`; a user error (exit 2) when missing.
fn working(profile: &str) -> Result<VerdictFile> {
    let rel = relative_path(profile);
    let text = std::fs::read_to_string(Path::new(&rel)).map_err(|e| {
        UserError::new(format!(
            "{}: cannot read ({e}); write it with `grainflow report --profile {profile}`",
            rel.display()
        ))
    })?;
    VerdictFile::parse(&text)
        .map_err(|e| UserError::new(format!("{}: {e:#}", rel.display())).into())
}

/// Print the changes; fail (exit 1) when a verdict flipped.
pub fn main(args: DiffArgs) -> Result<()> {
    let (label, base) = committed(&args.git_ref, &args.profile)?;
    let now = working(&args.profile)?;
    let c = compare(&base, &now, &label, args.k);
    print!("{}", c.markdown());
    anyhow::ensure!(
        c.flipped() == 0,
        "{} verdicts flipped against `{}`",
        c.flipped(),
        args.git_ref
    );
    Ok(())
}
