//! What changed between two verdict files: claims whose verdict flipped, and claims whose
//! deciding number moved by more than `k` combined standard errors. The move of claim i is
//! z_i = |a_i - b_i| / sqrt(se_a^2 + se_b^2), two-sided p_i = 2 (1 - Phi(z_i)); with many
//! claims some would pass k sigma by chance, so `k` is read as a family-wise level alpha =
//! 2 (1 - Phi(k)) and a move is listed when its Holm-adjusted p is below alpha.

use std::fmt::Write as _;

use statrs::distribution::{ContinuousCDF, Normal};

use super::verdicts::{ClaimRecord, VerdictFile};
use crate::analysis::{fmt_sig, Estimate};

/// How a claim changed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Its verdict differs.
    Flipped,
    /// Same verdict; its number moved beyond the Holm-corrected k sigma.
    Moved,
    /// Same verdict; its number became, or stopped being, a finite number.
    Undefined,
    /// Only in the newer file.
    Added,
    /// Only in the older file.
    Removed,
}

/// One listed change.
#[derive(Clone, Debug, PartialEq)]
pub struct Change {
    /// What changed.
    pub kind: Kind,
    /// The claim in the older file.
    pub before: Option<ClaimRecord>,
    /// The claim in the newer file.
    pub after: Option<ClaimRecord>,
    /// Combined-error shift z, where both numbers are finite.
    pub z: Option<f64>,
    /// Holm-adjusted p of the shift, where it was tested.
    pub p_holm: Option<f64>,
}

impl Change {
    fn record(&self) -> &ClaimRecord {
        self.after
            .as_ref()
            .or(self.before.as_ref())
            .expect("a change has a side")
    }
}

/// The comparison of two verdict files.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// What the older file is (e.g. the git ref it was read at).
    pub base: String,
    /// The older file's commit, shortened.
    pub base_commit: String,
    /// Profile of the newer file.
    pub profile: String,
    /// The k of "k combined standard errors".
    pub k: f64,
    /// Family-wise level 2 (1 - Phi(k)).
    pub alpha: f64,
    /// Claims in both files.
    pub common: usize,
    /// Claims whose shift was tested (finite numbers and errors on both sides).
    pub tested: usize,
    /// Every listed change, in the newer file's order (removed claims last).
    pub changes: Vec<Change>,
}

fn standard_normal() -> Normal {
    Normal::new(0.0, 1.0).expect("the standard normal exists")
}

/// Two-sided p of a standard-normal deviate; accurate far in the tail (no 1 - cdf).
fn two_sided_p(z: f64) -> f64 {
    (2.0 * standard_normal().cdf(-z.abs())).min(1.0)
}

/// The shift of one claim's number in combined standard errors: None unless both values and
/// errors are finite; zero errors give 0 for equal values and infinity otherwise.
pub fn shift(a: &ClaimRecord, b: &ClaimRecord) -> Option<f64> {
    let finite = [a.value, b.value, a.stderr, b.stderr]
        .iter()
        .all(|v| v.is_finite());
    if !finite {
        return None;
    }
    let d = (a.value - b.value).abs();
    let se = a.stderr.hypot(b.stderr);
    Some(if d == 0.0 {
        0.0
    } else if se == 0.0 {
        f64::INFINITY
    } else {
        d / se
    })
}

/// Holm step-down adjusted p-values, in the input order.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| p[i].total_cmp(&p[j]));
    let mut adjusted = vec![1.0; m];
    let mut running: f64 = 0.0;
    for (rank, &i) in order.iter().enumerate() {
        running = running.max(((m - rank) as f64 * p[i]).min(1.0));
        adjusted[i] = running;
    }
    adjusted
}

/// Compare `before` (read from `base`) with `after` at `k` combined standard errors.
pub fn compare(before: &VerdictFile, after: &VerdictFile, base: &str, k: f64) -> Comparison {
    let key = |c: &ClaimRecord| (c.stage.clone(), c.claim.clone());
    let find = |file: &VerdictFile, c: &ClaimRecord| {
        file.claims.iter().find(|o| key(o) == key(c)).cloned()
    };
    let pairs: Vec<(Option<ClaimRecord>, ClaimRecord)> = after
        .claims
        .iter()
        .map(|a| (find(before, a), a.clone()))
        .collect();
    let shifts: Vec<Option<f64>> = pairs
        .iter()
        .map(|(b, a)| b.as_ref().and_then(|b| shift(b, a)))
        .collect();
    let tested: Vec<usize> = (0..pairs.len()).filter(|&i| shifts[i].is_some()).collect();
    let p: Vec<f64> = tested
        .iter()
        .map(|&i| two_sided_p(shifts[i].unwrap_or(0.0)))
        .collect();
    let mut p_holm = vec![None; pairs.len()];
    for (&i, adj) in tested.iter().zip(holm(&p)) {
        p_holm[i] = Some(adj);
    }
    let alpha = two_sided_p(k);
    let mut changes = Vec::new();
    for (i, (b, a)) in pairs.iter().enumerate() {
        let kind = match b {
            None => Some(Kind::Added),
            Some(b) if b.verdict != a.verdict => Some(Kind::Flipped),
            Some(b) if b.value.is_finite() != a.value.is_finite() => Some(Kind::Undefined),
            Some(_) if p_holm[i].is_some_and(|p| p < alpha) => Some(Kind::Moved),
            Some(_) => None,
        };
        if let Some(kind) = kind {
            changes.push(Change {
                kind,
                before: b.clone(),
                after: Some(a.clone()),
                z: shifts[i],
                p_holm: p_holm[i],
            });
        }
    }
    for b in before.claims.iter().filter(|b| find(after, b).is_none()) {
        changes.push(Change {
            kind: Kind::Removed,
            before: Some(b.clone()),
            after: None,
            z: None,
            p_holm: None,
        });
    }
    Comparison {
        base: base.to_string(),
        base_commit: before.describe_commit(),
        profile: after.profile.clone(),
        k,
        alpha,
        common: pairs.iter().filter(|(b, _)| b.is_some()).count(),
        tested: tested.len(),
        changes,
    }
}

/// A claim's number for the table.
fn number(c: &Option<ClaimRecord>) -> String {
    match c {
        Some(c) if c.value.is_finite() => Estimate::new(c.value, c.stderr).to_string(),
        Some(c) => format!("{} ({})", c.value, c.verdict),
        None => String::new(),
    }
}

impl Comparison {
    /// Claims whose verdict flipped.
    pub fn flipped(&self) -> usize {
        self.count(Kind::Flipped)
    }

    fn count(&self, kind: Kind) -> usize {
        self.changes.iter().filter(|c| c.kind == kind).count()
    }

    /// The changes as a Markdown section headed `## Changes against <base>`.
    pub fn markdown(&self) -> String {
        let mut md = String::new();
        let _ = writeln!(md, "## Changes against `{}`\n", self.base);
        let _ = writeln!(
            md,
            "Verdicts of profile `{}` compared with `verdicts/` at `{}` (commit {}): {} claims in \
             both. A deciding number counts as moved when it shifts by more than k = {} combined \
             standard errors, |a - b| / sqrt(se_a^2 + se_b^2), Holm-corrected over the {} claims \
             with finite numbers (family-wise level {}).\n",
            self.profile,
            self.base,
            self.base_commit,
            self.common,
            self.k,
            self.tested,
            fmt_sig(self.alpha, 2)
        );
        let _ = writeln!(
            md,
            "**{} verdicts flipped, {} numbers moved, {} became or stopped being numbers, {} \
             claims added, {} removed.**\n",
            self.flipped(),
            self.count(Kind::Moved),
            self.count(Kind::Undefined),
            self.count(Kind::Added),
            self.count(Kind::Removed)
        );
        if self.changes.is_empty() {
            return md;
        }
        let _ = writeln!(md, "| claim | stage | change | before | after | shift |");
        let _ = writeln!(md, "|---|---|---|---|---|---|");
        for c in &self.changes {
            let r = c.record();
            let verdict = |x: &Option<ClaimRecord>| x.as_ref().map(|x| x.verdict.to_string());
            let what = match c.kind {
                Kind::Flipped => format!(
                    "verdict {} → {}",
                    verdict(&c.before).unwrap_or_default(),
                    verdict(&c.after).unwrap_or_default()
                ),
                Kind::Moved => "number moved".to_string(),
                Kind::Undefined => "number (un)defined".to_string(),
                Kind::Added => format!("added ({})", verdict(&c.after).unwrap_or_default()),
                Kind::Removed => format!("removed ({})", verdict(&c.before).unwrap_or_default()),
            };
            let shift = match (c.z, c.p_holm) {
                (Some(z), Some(p)) => format!("{} se (Holm p {})", fmt_sig(z, 2), fmt_sig(p, 2)),
                _ => String::new(),
            };
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} |",
                r.claim,
                r.stage,
                what,
                number(&c.before),
                number(&c.after),
                shift
            );
        }
        md.push('\n');
        md
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::verdicts::Judgement;

    fn claim(id: &str, verdict: Judgement, value: f64, stderr: f64) -> ClaimRecord {
        ClaimRecord {
            stage: "fig2_07".into(),
            claim: id.into(),
            verdict,
            quantity: "Q".into(),
            value,
            stderr,
            parts: Vec::new(),
        }
    }

    fn file(claims: Vec<ClaimRecord>) -> VerdictFile {
        VerdictFile {
            profile: "ci".into(),
            master_seed: 1,
            commit: "abc".into(),
            dirty: false,
            engine_version: "test".into(),
            claims,
        }
    }

    /// Holm: the smallest p is multiplied by m, the next by m - 1, and adjusted values never
    /// fall below an earlier one (step-down monotonicity); order of input is kept.
    #[test]
    fn holm_step_down() {
        let adj = holm(&[0.04, 0.01, 0.03]);
        assert_eq!(adj, vec![0.06, 0.03, 0.06]);
        assert_eq!(holm(&[0.9, 0.8]), vec![1.0, 1.0]);
        assert!(holm(&[]).is_empty());
    }

    /// Shifts: combined errors in quadrature; exact numbers (zero errors) moved at all are
    /// infinitely many sigma; non-finite numbers are not tested.
    #[test]
    fn shifts() {
        let a = claim("C", Judgement::Reproduced, 1.0, 0.3);
        let b = claim("C", Judgement::Reproduced, 1.5, 0.4);
        assert!((shift(&a, &b).unwrap() - 1.0).abs() < 1e-12);
        let exact = claim("C", Judgement::Reproduced, 9.0, 0.0);
        assert_eq!(shift(&exact, &exact), Some(0.0));
        assert_eq!(
            shift(&exact, &claim("C", Judgement::Reproduced, 10.0, 0.0)),
            Some(f64::INFINITY)
        );
        assert_eq!(
            shift(&a, &claim("C", Judgement::Reproduced, f64::NAN, 0.1)),
            None
        );
    }

    /// The four cases `grainflow diff` distinguishes: a flip is listed whatever its numbers; a
    /// move within errors is not; a 10-sigma move is; a 3.5-sigma move at k = 3 is listed
    /// alone but not among 40 claims once Holm corrects for them.
    #[test]
    fn flips_and_moves_with_holm() {
        let before = file(vec![
            claim("C1", Judgement::Reproduced, 1.0, 0.1),
            claim("C2", Judgement::Reproduced, 1.0, 0.1),
            claim("C3", Judgement::Reproduced, 1.0, 0.1),
            claim("C4", Judgement::Inconclusive, 1.0, 0.1),
        ]);
        let after = file(vec![
            claim("C1", Judgement::Reproduced, 1.1, 0.1),
            claim(
                "C2",
                Judgement::Reproduced,
                1.0 + 10.0 * 0.1 * 2f64.sqrt(),
                0.1,
            ),
            claim("C3", Judgement::NotReproduced, 1.0, 0.1),
            claim("C5", Judgement::Inconclusive, 1.0, 0.1),
        ]);
        let c = compare(&before, &after, "HEAD", 3.0);
        let listed: Vec<(&str, Kind)> = c
            .changes
            .iter()
            .map(|x| (x.record().claim.as_str(), x.kind))
            .collect();
        assert_eq!(
            listed,
            vec![
                ("C2", Kind::Moved),
                ("C3", Kind::Flipped),
                ("C5", Kind::Added),
                ("C4", Kind::Removed)
            ]
        );
        assert_eq!((c.flipped(), c.common, c.tested), (1, 3, 3));
        assert!((c.alpha - 0.0027).abs() < 1e-4);
        let md = c.markdown();
        assert!(md.starts_with("## Changes against `HEAD`"), "{md}");
        assert!(
            md.contains("| C3 | fig2_07 | verdict reproduced → not reproduced |"),
            "{md}"
        );
        assert!(md.contains("**1 verdicts flipped, 1 numbers moved"), "{md}");

        let moved = 3.5 * 0.1 * 2f64.sqrt();
        let one = |n: usize| {
            let mut b = Vec::new();
            let mut a = Vec::new();
            for i in 0..n {
                b.push(claim(&format!("C{i}"), Judgement::Reproduced, 1.0, 0.1));
                let v = if i == 0 { 1.0 + moved } else { 1.0 };
                a.push(claim(&format!("C{i}"), Judgement::Reproduced, v, 0.1));
            }
            compare(&file(b), &file(a), "HEAD", 3.0).changes.len()
        };
        assert_eq!(one(1), 1, "3.5 sigma alone exceeds k = 3");
        assert_eq!(one(40), 0, "but not after correcting for 40 claims");
    }

    /// Unchanged files list nothing.
    #[test]
    fn identical_files_list_nothing() {
        let f = file(vec![claim("C1", Judgement::Reproduced, 1.0, 0.1)]);
        let c = compare(&f, &f, "HEAD", 3.0);
        assert!(c.changes.is_empty());
        assert!(c
            .markdown()
            .contains("**0 verdicts flipped, 0 numbers moved"));
    }
}
