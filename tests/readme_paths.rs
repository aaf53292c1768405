//! The README names no path that does not exist: every backticked word or link target that
//! is a repository path (a file or folder under one of the checkout's top-level entries) must
//! be there. Templates (`verdicts/<profile>.ron`, `figures/<stage>.svg`), globs and generated
//! folders (`results/`, `slurm/`, `target/`) are not paths of the checkout.

use std::path::Path;

/// Top-level entries whose paths the README may name.
const ROOTS: [&str; 16] = [
    "src/",
    "tests/",
    "docs/",
    "assets/",
    "profiles/",
    "expected/",
    "verdicts/",
    "reports/",
    "benches/",
    "figures/",
    ".ci/",
    ".cargo/",
    "Makefile",
    "Cargo.lock",
    "Cargo.toml",
    "build.rs",
];

/// Files the README names as what a command writes, not as part of the checkout.
const WRITTEN: [&str; 2] = ["verdicts/fast.ron", "verdicts/paper.ron"];

/// Words between backticks and targets of markdown links `](...)`.
fn candidates(text: &str) -> Vec<String> {
    let mut out: Vec<String> = text
        .split('`')
        .skip(1)
        .step_by(2)
        .flat_map(|code| {
            code.split_whitespace()
                .map(str::to_string)
                .collect::<Vec<_>>()
        })
        .collect();
    for part in text.split("](").skip(1) {
        if let Some(end) = part.find(')') {
            out.push(part[..end].split('#').next().unwrap_or("").to_string());
        }
    }
    out
}

/// A candidate as a checkout path, or `None` when it is no path (or a template).
fn as_path(word: &str) -> Option<&str> {
    let w = word
        .trim_end_matches([',', ';', ':', ')'])
        .trim_start_matches('(');
    let templated = w.contains(['<', '>', '*', '$', '{', '=']);
    let named = ROOTS
        .iter()
        .any(|r| w == r.trim_end_matches('/') || w.starts_with(r))
        || (w.ends_with(".md") && !w.starts_with('/') && !w.starts_with("http"));
    (named && !templated && !WRITTEN.contains(&w)).then_some(w)
}

#[test]
fn every_path_the_readme_names_exists() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let words = candidates(&readme);
    let paths: Vec<&str> = words.iter().filter_map(|w| as_path(w)).collect();
    assert!(
        paths.len() >= 20 && paths.contains(&"src/thesis/ch2/fig2_07.rs"),
        "the README's paths were not found: {paths:?}"
    );
    let missing: Vec<&&str> = paths.iter().filter(|p| !root.join(p).exists()).collect();
    assert!(
        missing.is_empty(),
        "README.md names missing paths: {missing:?}"
    );
}

/// The check can fail: a path that is not there is reported, a template is not a path.
#[test]
fn a_missing_path_is_seen_and_a_template_is_not_a_path() {
    let words = candidates("see `src/stages/` and [x](docs/NOPE.md#a), not `verdicts/<p>.ron`");
    let paths: Vec<&str> = words.iter().filter_map(|w| as_path(w)).collect();
    assert_eq!(paths, vec!["src/stages/", "docs/NOPE.md"]);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    assert!(!root.join(paths[0]).exists());
}
