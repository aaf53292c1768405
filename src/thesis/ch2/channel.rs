//! Everything a chapter-2 stage needs about channel runs, in one place: the run builders
//! ([`super::runs`]), the profile analysis ([`crate::analysis::channel`]), the trend tests
//! ([`crate::analysis::trend`]) and the curve series ([`crate::plot::curves`]).

use anyhow::Result;

pub use super::runs::*;
pub use crate::analysis::channel::*;
pub use crate::analysis::trend::*;
use crate::analysis::{Curve, Needs, Outcome, Test};
use crate::pipeline::Run;
pub use crate::plot::curves::*;

/// [`crate::analysis::channel::analyse`] of a cached run.
pub fn analyse(run: &Run) -> Result<ChannelStats> {
    crate::analysis::channel::analyse(&run.config, &run.result)
}

/// Stats of every run, in order.
pub fn stats_of(runs: &[&Run]) -> Result<Vec<ChannelStats>> {
    runs.iter().map(|r| analyse(r)).collect()
}

/// The restitution of the one run C2.17-C2.19 share that is not steady (its collision rate
/// doubles during sampling at `quick`).
pub const SEEDED_E_N: f64 = 0.2;

/// What C2.17-C2.19 need where their unsteady e_n = 0.2 run decides them.
pub const SEEDS: &str = "independent seeds of the e_n = 0.2 run (its collision rate grows during sampling, so one run's batch errors do not hold, rule 6; the seeds come with a later issue)";

/// A part that uses the e_n = 0.2 run of `run`, tested with it (`with`) and, where the part
/// has other points, without it (`without`). When that run is steady, `with` stands. When it
/// is not, a refutation by the other points alone stands (rule 3: the gate hides no
/// refutation); otherwise the part is inconclusive and needs [`SEEDS`] rather than being
/// judged from one unsteady run (revised 2026-12-23 after review).
pub fn needs_seeds(with: Test, without: Option<Test>, run: &ChannelStats) -> Test {
    if run.plateau_reached {
        return with;
    }
    if let Some(w) = without.as_ref() {
        if w.outcome == Outcome::NotReproduced {
            let criterion = format!(
                "{} (the unsteady e_n = {SEEDED_E_N} run left out: the other points refute without it)",
                w.criterion
            );
            return Test {
                criterion,
                ..w.clone()
            };
        }
    }
    let mut t = with;
    t.outcome = Outcome::Inconclusive;
    t.criterion = format!(
        "{} Needs independent seeds (revised 2026-12-23 after review): the e_n = {SEEDED_E_N} run this part uses is not steady, so it is not judged from that one run{}.",
        t.criterion,
        without.map_or(String::new(), |w| format!(
            "; without it the test gives {}",
            w.outcome
        ))
    );
    t.needs = Some(Needs::Other(SEEDS.to_string()));
    t
}

/// The curve without its e_n = [`SEEDED_E_N`] point.
pub fn without_seeded(c: &Curve) -> Curve {
    Curve {
        pts: c
            .pts
            .iter()
            .filter(|p| (p.x - SEEDED_E_N).abs() > 1e-9)
            .cloned()
            .collect(),
        ..c.clone()
    }
}

/// Rule 9 and rule 7 for a part a curve test left without a headline number or without what
/// would decide it (revised 2026-12-23 after review): an inconclusive part with no deciding
/// number takes its most resolved row as the headline; one with no known cost states why, with
/// the factor its run length would need if the most resolved row kept its value
/// ((k / z)^2, z = |value| / s.e.), or that no row can tell.
pub fn explained(mut test: Test, k: f64) -> Test {
    if test.outcome != Outcome::Inconclusive {
        return test;
    }
    let best = test
        .rows
        .iter()
        .filter(|r| r.value.value.is_finite() && r.value.stderr > 0.0)
        .max_by(|a, b| {
            let z = |r: &crate::analysis::Row| (r.value.value / r.value.stderr).abs();
            z(a).total_cmp(&z(b))
        })
        .cloned();
    if test.value.is_none() {
        if let Some(r) = &best {
            test.quantity = format!("most resolved point, {}", r.at);
            test.value = Some(r.value);
            if test.threshold.is_none() {
                test.threshold = Some(format!("resolved beyond {k} sigma on each side"));
            }
        }
    }
    if test.needs.is_none() {
        test.needs = Some(Needs::Other(match &best {
            Some(r) => {
                let z = (r.value.value / r.value.stderr).abs();
                format!(
                    "cost unknown: no point is resolved; the most resolved ({}) is at {} sigma, and would reach {k} sigma at about {} times this run length if its value held (none if it is zero)",
                    r.at,
                    crate::analysis::fmt_sig(z, 2),
                    crate::analysis::fmt_sig((k / z.max(1e-9)).powi(2), 2)
                )
            }
            None => "cost unknown: no point with an error to scale".to_string(),
        }));
    }
    test
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::Estimate;

    fn stats(steady: bool) -> ChannelStats {
        let m = crate::observe::stats::MeanErr {
            mean: 0.0,
            stderr: 0.0,
            n: 1,
        };
        let p = Profiles {
            y: vec![],
            nu: vec![],
            nu_accessible: vec![],
            u: vec![],
            t: vec![],
            pxx: vec![],
            pyy: vec![],
            pxy: vec![],
            p: vec![],
            n1: vec![],
            kn_flight: vec![],
            kn_pec: vec![],
            kn_enskog: vec![],
        };
        ChannelStats {
            blocking: crate::analysis::blocking::BatchBlocking {
                batches: 10,
                pairs: 1.0,
                fours: 1.0,
            },
            width: 400.0,
            length: 294.5,
            n: 1500,
            beta_w: 0.0,
            e_n: SEEDED_E_N,
            nu_av: 0.01,
            profiles: p,
            q: m,
            u_slip: m,
            u0: m,
            t0: m,
            delta_nu: m,
            n1_mean: m,
            kn_contrast: m,
            kn_flight: m,
            kn_pec: m,
            kn_enskog: m,
            kn_lab: m,
            kn_dilute: 0.0,
            transient_cpp: 0.0,
            plateau_reached: steady,
            sample_cpp: 0.0,
            t_batches: vec![],
            kn_batches: vec![],
        }
    }

    fn t(o: Outcome) -> Test {
        Test::new(o, "rule").deciding("x", Estimate::new(1.0, 0.1))
    }

    /// C2.17-C2.19: a steady e_n = 0.2 run is judged as tested; an unsteady one makes the part
    /// need seeds, whatever it gave, unless the other points refute without it.
    #[test]
    fn an_unsteady_shared_run_needs_seeds_unless_the_rest_refutes() {
        use Outcome::*;
        let steady = needs_seeds(t(Reproduced), None, &stats(true));
        assert_eq!(steady.outcome, Reproduced);
        let seeds = needs_seeds(t(Reproduced), Some(t(Reproduced)), &stats(false));
        assert_eq!(seeds.outcome, Inconclusive);
        assert_eq!(seeds.needs, Some(Needs::Other(SEEDS.to_string())));
        let refuted = needs_seeds(t(Inconclusive), Some(t(NotReproduced)), &stats(false));
        assert_eq!(refuted.outcome, NotReproduced);
        let alone = needs_seeds(t(NotReproduced), None, &stats(false));
        assert_eq!(
            alone.outcome, Inconclusive,
            "one unsteady run refutes nothing"
        );
    }
}
