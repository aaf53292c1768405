//! The source hash: a digest of the files that decide a run's result ([`HASHED_PATHS`]).
//! `build.rs` includes this file (`#[path]`), hashes the package at build time and embeds the
//! digest as `GRAINFLOW_SOURCE_HASH`; the library exports the same code so tests hash
//! temporary trees exactly as the build does. Standard library only, as the build script has
//! no dependencies.
//!
//! Rust files are hashed in a normalised form ([`normalise_rust`]): comments outside string
//! and character literals are dropped and whitespace runs collapse to one space, so editing a
//! comment or re-indenting keeps the hash while any change to the code changes it. Other
//! files (`Cargo.lock`) are hashed byte for byte. The digest is 128-bit FNV-1a over each
//! file's path and normalised content: it detects edits, it is not meant to resist forgery.

use std::fs;
use std::io;
use std::path::Path;

/// Paths, relative to the package root, whose content decides a run's result. Directories
/// are walked recursively; hidden entries (names starting with `.`) are skipped.
pub const HASHED_PATHS: &[&str] = &["src/engine", "src/scenes", "src/observe", "Cargo.lock"];

/// Source hash of the package rooted at `root` (32 lowercase hex digits). Entries of
/// [`HASHED_PATHS`] missing under `root` contribute nothing.
pub fn source_hash(root: &Path) -> io::Result<String> {
    let mut files = Vec::new();
    for rel in HASHED_PATHS {
        collect(root, rel, &mut files)?;
    }
    files.sort();
    let mut hash = Fnv128::new();
    for rel in &files {
        let path = root.join(rel);
        let bytes = fs::read(&path).map_err(|e| annotate(e, &path))?;
        let content = if rel.ends_with(".rs") {
            let text = String::from_utf8(bytes)
                .map_err(|e| annotate(io::Error::new(io::ErrorKind::InvalidData, e), &path))?;
            normalise_rust(&text).into_bytes()
        } else {
            bytes
        };
        hash.field(rel.as_bytes());
        hash.field(&content);
    }
    Ok(hash.hex())
}

/// Rust source without comments and with every whitespace run (comments count as whitespace)
/// collapsed to one space, leading and trailing whitespace dropped. Line comments (`//`,
/// `///`, `//!`) and nested block comments are recognised only outside string, byte string,
/// raw string and character literals, which are copied verbatim.
pub fn normalise_rust(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut gap = false;
    let mut i = 0;
    while i < c.len() {
        let rest = &c[i..];
        if rest[0].is_whitespace() {
            gap = true;
            i += 1;
        } else if rest.starts_with(&['/', '/']) {
            i += rest.iter().position(|&ch| ch == '\n').unwrap_or(rest.len());
            gap = true;
        } else if rest.starts_with(&['/', '*']) {
            i += block_comment_len(rest);
            gap = true;
        } else {
            if gap && !out.is_empty() {
                out.push(' ');
            }
            gap = false;
            let len = token_len(rest);
            out.extend(&rest[..len]);
            i += len;
        }
    }
    out
}

/// Length of the (possibly nested) block comment at the start of `c`; the rest of the text
/// if it is unterminated.
fn block_comment_len(c: &[char]) -> usize {
    let mut depth = 0usize;
    let mut i = 0;
    while i < c.len() {
        if c[i..].starts_with(&['/', '*']) {
            depth += 1;
            i += 2;
        } else if c[i..].starts_with(&['*', '/']) {
            depth -= 1;
            i += 2;
            if depth == 0 {
                return i;
            }
        } else {
            i += 1;
        }
    }
    c.len()
}

/// Length of the token at the start of `c` as far as comments are concerned: a whole
/// literal, a whole identifier or number, or one other character.
fn token_len(c: &[char]) -> usize {
    let word = |ch: char| ch.is_alphanumeric() || ch == '_';
    match c[0] {
        '"' => quoted_len(c, '"'),
        '\'' => char_or_lifetime_len(c),
        ch if word(ch) => {
            let n = c.iter().position(|&ch| !word(ch)).unwrap_or(c.len());
            let prefix: String = c[..n].iter().collect();
            match (prefix.as_str(), c.get(n)) {
                ("r" | "br" | "cr", Some('"' | '#')) => n + raw_string_len(&c[n..]),
                ("b" | "c", Some('"')) => n + quoted_len(&c[n..], '"'),
                ("b", Some('\'')) => n + quoted_len(&c[n..], '\''),
                _ => n,
            }
        }
        _ => 1,
    }
}

/// Length of the literal at the start of `c` delimited by `quote`, backslash escapes
/// included; the rest of the text if it is unterminated.
fn quoted_len(c: &[char], quote: char) -> usize {
    let mut i = 1;
    while i < c.len() {
        match c[i] {
            '\\' => i += 2,
            ch if ch == quote => return i + 1,
            _ => i += 1,
        }
    }
    c.len()
}

/// A character literal (`'x'`, `'\n'`, `'\u{2f}'`) or just the tick of a lifetime or label
/// (`'a`), which is followed by an identifier rather than a closing quote.
fn char_or_lifetime_len(c: &[char]) -> usize {
    match (c.get(1), c.get(2)) {
        (Some('\\'), _) => quoted_len(c, '\''),
        (Some(_), Some('\'')) => 3,
        _ => 1,
    }
}

/// Length of the raw string body at the start of `c` (`#"..."#` with any number of hashes,
/// or `"..."`); zero when the hashes are not followed by a quote (a raw identifier `r#name`).
fn raw_string_len(c: &[char]) -> usize {
    let hashes = c.iter().take_while(|&&ch| ch == '#').count();
    if c.get(hashes) != Some(&'"') {
        return 0;
    }
    let close: Vec<char> = std::iter::once('"')
        .chain(std::iter::repeat_n('#', hashes))
        .collect();
    let body = hashes + 1;
    c[body..]
        .windows(close.len())
        .position(|w| w == close.as_slice())
        .map_or(c.len(), |p| body + p + close.len())
}

/// Files under `root/rel` (or `rel` itself if it is a file), as `/`-separated paths relative
/// to `root`, skipping hidden entries.
fn collect(root: &Path, rel: &str, out: &mut Vec<String>) -> io::Result<()> {
    let path = root.join(rel);
    let meta = match fs::metadata(&path) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(annotate(e, &path)),
    };
    if !meta.is_dir() {
        out.push(rel.to_string());
        return Ok(());
    }
    for entry in fs::read_dir(&path).map_err(|e| annotate(e, &path))? {
        let name = entry.map_err(|e| annotate(e, &path))?.file_name();
        let name = name.to_string_lossy();
        if !name.starts_with('.') {
            collect(root, &format!("{rel}/{name}"), out)?;
        }
    }
    Ok(())
}

/// An I/O error that names the path it concerns.
fn annotate(e: io::Error, path: &Path) -> io::Error {
    io::Error::new(e.kind(), format!("{}: {e}", path.display()))
}

/// 128-bit FNV-1a over length-prefixed fields, so no two different sequences of fields feed
/// it the same bytes.
struct Fnv128(u128);

impl Fnv128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;

    fn new() -> Self {
        Fnv128(Self::OFFSET)
    }

    fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u128::from(b)).wrapping_mul(Self::PRIME);
        }
    }

    fn field(&mut self, bytes: &[u8]) {
        self.bytes(&(bytes.len() as u64).to_le_bytes());
        self.bytes(bytes);
    }

    fn hex(&self) -> String {
        format!("{:032x}", self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    /// A fresh package tree with an engine, a scene and a stage file and a lock file.
    fn tree(name: &str) -> PathBuf {
        let root = std::env::temp_dir().join(format!(
            "grainflow-source-hash-{}-{name}",
            std::process::id()
        ));
        let _ = fs::remove_dir_all(&root);
        for (rel, text) in [
            (
                "src/engine/x.rs",
                "/// Step.\nfn step(x: f64) -> f64 {\n    x * 0.5\n}\n",
            ),
            ("src/scenes/y.rs", "pub const N: usize = 4; // particles\n"),
            ("src/stages/z.rs", "fn verdict() -> bool {\n    true\n}\n"),
            ("Cargo.lock", "version = 4\n"),
        ] {
            write(&root, rel, text);
        }
        root
    }

    fn write(root: &Path, rel: &str, text: &str) {
        let path = root.join(rel);
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(path, text).unwrap();
    }

    fn edit(root: &Path, rel: &str, from: &str, to: &str) {
        let text = fs::read_to_string(root.join(rel)).unwrap();
        assert!(text.contains(from), "{rel} has no {from:?}");
        write(root, rel, &text.replacen(from, to, 1));
    }

    /// The cases the cache relies on: code that computes results re-keys runs, analysis code
    /// and comments do not.
    #[test]
    fn engine_edits_change_the_hash_and_stage_or_comment_edits_keep_it() {
        let root = tree("edits");
        let base = source_hash(&root).unwrap();
        assert_eq!(base.len(), 32);

        edit(&root, "src/stages/z.rs", "true", "false");
        assert_eq!(source_hash(&root).unwrap(), base, "stage edit");
        edit(
            &root,
            "src/engine/x.rs",
            "/// Step.",
            "/// Half a step.\n// (see notes)",
        );
        edit(
            &root,
            "src/scenes/y.rs",
            "// particles",
            "/* four */ // particles",
        );
        assert_eq!(source_hash(&root).unwrap(), base, "comment-only edits");
        edit(&root, "src/engine/x.rs", "    x * 0.5", "\tx  *  0.5");
        assert_eq!(source_hash(&root).unwrap(), base, "whitespace-only edit");
        write(&root, "src/engine/.x.rs.swp", "editor state");
        assert_eq!(source_hash(&root).unwrap(), base, "hidden file");

        edit(&root, "src/engine/x.rs", "0.5", "0.25");
        let engine = source_hash(&root).unwrap();
        assert_ne!(engine, base, "engine code edit");
        write(&root, "src/observe/w.rs", "");
        let added = source_hash(&root).unwrap();
        assert_ne!(added, engine, "a new (even empty) observable file");
        edit(&root, "Cargo.lock", "4", "3");
        assert_ne!(source_hash(&root).unwrap(), added, "lock file edit");
        fs::remove_dir_all(&root).unwrap();
    }

    /// Moving code between hashed files changes the hash: paths are part of it.
    #[test]
    fn the_hash_covers_file_names() {
        let root = tree("names");
        let base = source_hash(&root).unwrap();
        fs::rename(root.join("src/engine/x.rs"), root.join("src/engine/v.rs")).unwrap();
        assert_ne!(source_hash(&root).unwrap(), base);
        fs::remove_dir_all(&root).unwrap();
    }

    /// Comment markers inside literals are code: a string holding `//` or `/*`, raw and byte
    /// strings, a quote in a character literal and escaped quotes survive intact, while the
    /// comments after them go.
    #[test]
    fn literals_keep_comment_markers() {
        let cases = [
            (
                r#"let u = "http://x /* y */"; // c"#,
                r#"let u = "http://x /* y */";"#,
            ),
            (
                r###"r#"a "// b" c"# /* c */ x"###,
                r###"r#"a "// b" c"# x"###,
            ),
            (r#"b"//" br"/*" c"//" // c"#, r#"b"//" br"/*" c"//""#),
            (r#"let q = '"'; // "c"#, r#"let q = '"';"#),
            (r#"("\"//", '\'', '\\') // c"#, r#"("\"//", '\'', '\\')"#),
            ("b'/' / 2 // c", "b'/' / 2"),
            ("fn f<'a>(x: &'a str) // c\n{}", "fn f<'a>(x: &'a str) {}"),
            ("'outer: loop {} /* c */", "'outer: loop {}"),
            ("r#type /* c */ + 1", "r#type + 1"),
        ];
        for (code, want) in cases {
            assert_eq!(normalise_rust(code), want, "{code}");
        }
    }

    /// Block comments nest; comments and whitespace runs become one space between tokens,
    /// and nothing at either end.
    #[test]
    fn comments_and_whitespace_collapse() {
        assert_eq!(normalise_rust("/* a /* b */ c */x"), "x");
        assert_eq!(
            normalise_rust("//! Module.\n\n  a\n\t/// Doc.\n  b  \n"),
            "a b"
        );
        assert_eq!(normalise_rust("a/*x*/b"), "a b");
        assert_eq!(normalise_rust("x /* unterminated"), "x");
    }
}
