//! The thesis's own captions, keyed by stage id (`assets/captions.ron`, embedded in the
//! binary), so that REPORT.md says under each figure what the thesis's figure shows. Stages
//! that check this project rather than replicate a figure (`box_eos`, `stiff`, `conv`) have
//! none.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use serde::Deserialize;

/// One thesis caption.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
pub struct Caption {
    /// The thesis's figure or table, e.g. `Fig. 2.7` or `Table 2.1`.
    pub source: String,
    /// The caption as printed in the thesis (Markdown, with `$...$` mathematics).
    pub text: String,
}

const CAPTIONS: &str = include_str!("../../assets/captions.ron");

fn all() -> &'static BTreeMap<String, Caption> {
    static MAP: OnceLock<BTreeMap<String, Caption>> = OnceLock::new();
    MAP.get_or_init(|| ron::from_str(CAPTIONS).expect("assets/captions.ron parses"))
}

/// The thesis's caption of the figure or table that stage `id` replicates.
pub fn caption(id: &str) -> Option<&'static Caption> {
    all().get(id)
}

/// Whether a line starting with `word` would start a Markdown block (a list item, heading,
/// quote or table row) instead of continuing the paragraph.
fn starts_block(word: &str) -> bool {
    let numbered = word
        .strip_suffix(['.', ')'])
        .is_some_and(|n| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()));
    matches!(word, "-" | "+" | "*") || numbered || word.starts_with(['#', '>', '|', '='])
}

/// `text` as lines of at most `width` characters, broken at spaces (a longer word stands on
/// its own line), never before a word that would turn the line into a Markdown block (that
/// word stays on the line before, past `width`); whitespace runs collapse to one space.
pub fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let long = line.chars().count() + 1 + word.chars().count() > width;
        if !line.is_empty() && long && !starts_block(word) {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every chapter-2 stage replicates a thesis figure or table, so REPORT.md must be able
    /// to say what that figure shows; the project's own checks have no thesis caption.
    #[test]
    fn every_chapter_2_stage_has_a_caption() {
        let mut ids = vec!["tab2_1".to_string()];
        ids.extend((4..=20).map(|i| format!("fig2_{i:02}")));
        for id in &ids {
            let c = caption(id).unwrap_or_else(|| panic!("no caption for {id}"));
            assert!(c.text.len() > 30, "{id}: {c:?}");
        }
        assert_eq!(caption("fig2_07").unwrap().source, "Fig. 2.7");
        assert_eq!(caption("tab2_1").unwrap().source, "Table 2.1");
        for id in ["box_eos", "stiff", "conv"] {
            assert!(caption(id).is_none(), "{id} is not a thesis figure");
        }
        for s in crate::registry::REGISTRY.iter() {
            let thesis = s.id().starts_with("fig") || s.id().starts_with("tab");
            assert_eq!(caption(s.id()).is_some(), thesis, "{}", s.id());
        }
    }

    /// The stages still to come (chapters 3 to 5 of STAGES.md) have their captions ready,
    /// and each names its own figure: `figC_NN` is `Fig. C.N`, `tabC_N` is `Table C.N`.
    #[test]
    fn later_chapters_are_covered_and_keys_match_sources() {
        for id in [
            "fig3_06", "fig3_14", "tab3_1", "fig4_01", "fig4_30", "tab4_3", "fig5_02",
        ] {
            assert!(caption(id).is_some(), "{id}");
        }
        assert!(caption("fig5_26").is_some() && caption("fig5_03").is_none());
        for (id, c) in all() {
            let (kind, num) = id.split_at(3);
            let (chapter, n) = num.split_once('_').unwrap();
            let n: u32 = n.parse().unwrap();
            let want = match kind {
                "fig" => format!("Fig. {chapter}.{n}"),
                _ => format!("Table {chapter}.{n}"),
            };
            assert_eq!(c.source, want, "{id}");
        }
        assert_eq!(all().len(), 83);
    }

    /// Wrapping keeps every word and the width, so no REPORT.md line outgrows its limit, and
    /// never starts a line with a Markdown block marker, which would break the paragraph.
    #[test]
    fn wrap_respects_width() {
        let text = caption("fig2_07").unwrap().text.as_str();
        let lines = wrap(text, 100);
        assert!(lines.len() > 5 && lines.iter().all(|l| l.chars().count() <= 100));
        assert_eq!(
            lines.join(" "),
            text.split_whitespace().collect::<Vec<_>>().join(" ")
        );
        assert_eq!(wrap("a  b", 1), vec!["a", "b"]);
        // "cluster - *stretching*" must not put "- *stretching*" at a line start (a list).
        assert_eq!(wrap("cluster - x", 7), vec!["cluster -", "x"]);
        assert_eq!(
            wrap("see 2. and # and > q", 3),
            vec!["see 2.", "and #", "and >", "q"]
        );
        assert!(wrap("", 10).is_empty());
    }
}
