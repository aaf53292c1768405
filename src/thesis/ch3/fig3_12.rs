//! Fig. 3.12: the dense annulus of Fig. 3.8(c) with the tolerance dr_tol = 1e-8 and without
//! it (dr_tol = 0): (a, b) snapshots, (c) the radial density of both, with the engine's
//! default (no tolerance) beside them. Claim C3.5: overlapping changes the density profile.

use anyhow::{Context, Result};

use super::runs::{tol_name, MmCommon};
use super::states::unsteady;
use super::{Annulus, K_SIGMA};
use crate::analysis::radial::{self, RadialStats};
use crate::analysis::{fmt_sig, key, Claim, ClaimSpec, Keyed, Needs, Outcome, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::curves::{annulus_snapshot, profile_series};
use crate::plot::{Figure, Panel};
use crate::scenes::SceneConfig;

/// Two density profiles are "the same" when every bin agrees within this area fraction: a
/// hundredth, below the profile's own bin-to-bin structure in a dense annulus.
const SAME_PROFILE: f64 = 0.01;

/// The tolerances compared: the thesis's two, then the engine's default.
const TOLERANCES: [Option<f64>; 3] = [Some(1e-8), Some(0.0), None];

/// The tolerance of the null reference's two seeds.
const NULL_TOL: Option<f64> = Some(1e-8);

/// The `fig3_12` stage.
pub struct Fig3_12;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C3.5",
    statement: "overlap changes the density profile",
}];

impl Annulus for Fig3_12 {
    type Own = ();
    const ID: &'static str = "fig3_12";
    const TITLE: &'static str =
        "Fig. 3.12: the dense annulus with and without the overlap tolerance";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &MmCommon, _: &()) -> Result<RunSet> {
        let mut set = RunSet::new();
        for tol in TOLERANCES {
            let (k, cfg) = c.profile_run(c.state("c")?, tol);
            set.push(k.with("state", "c").with("seed", 0), cfg);
        }
        // The null reference: an independent seed at the same dr_tol (the seed is a hash of
        // the configuration, so one more batch gives another seed, as chapter 4's seeds do).
        let (k, mut cfg) = c.profile_run(c.state("c")?, NULL_TOL);
        cfg.length.batches += 1;
        set.push(k.with("state", "c").with("seed", 1), cfg);
        Ok(set)
    }

    fn analyse(&self, c: &MmCommon, _: &(), r: &Keyed<'_, Run>) -> Result<StageOutput> {
        let case = c.state("c")?;
        let label = c.label(case);
        let mut runs: Vec<(&Run, RadialStats)> = Vec::new();
        for tol in TOLERANCES {
            let run = r.one(&key!(state = "c", dr_tol = tol_name(tol), seed = 0))?;
            runs.push((run, radial::analyse(&run.config, &run.result)?));
        }
        let name = |tol: Option<f64>| format!("nu(r), dr_tol = {}", tol_name(tol));
        let (with_tol, without) = (&runs[0], &runs[1]);
        let mut gate = unsteady(with_tol.0, &format!("{label}, dr_tol = 1e-8"));
        gate.extend(unsteady(without.0, &format!("{label}, dr_tol = 0")));
        let same = without
            .1
            .curve(&name(Some(0.0)), &without.1.profiles.nu)
            .coincides(
                &with_tol.1.curve(&name(Some(1e-8)), &with_tol.1.profiles.nu),
                SAME_PROFILE,
                K_SIGMA,
            )
            .gated(&gate);
        let null_run = r.one(&key!(state = "c", dr_tol = tol_name(NULL_TOL), seed = 1))?;
        let null_stats = radial::analyse(&null_run.config, &null_run.result)?;
        let mut null_gate = gate.clone();
        null_gate.extend(unsteady(
            null_run,
            &format!("{label}, dr_tol = 1e-8, seed 1"),
        ));
        let null = null_stats
            .curve("nu(r), dr_tol = 1e-8, seed 1", &null_stats.profiles.nu)
            .coincides(
                &with_tol.1.curve(&name(Some(1e-8)), &with_tol.1.profiles.nu),
                SAME_PROFILE,
                K_SIGMA,
            )
            .gated(&null_gate);
        let overlapped = without.0.result.counters.overlapped_particles;
        let mut changes = same.clone().negated(format!(
            "Overlap changes nu(r): the claim holds when the profiles' equality test is refuted, fails when it holds, and needs overlaps in the dr_tol = 0 run to test. {}",
            same.criterion
        ));
        if overlapped == 0 {
            changes.outcome = Outcome::Inconclusive;
            changes.criterion = format!(
                "{} The dr_tol = 0 run had no overlapped particle, so there is no overlap whose effect could be seen: inconclusive whatever the profiles show.",
                changes.criterion
            );
            changes.needs = Some(Needs::Other(
                "a dr_tol = 0 run in which particles overlap (longer runs or denser, more dissipative states)"
                    .to_string(),
            ));
        }
        if null.outcome == Outcome::NotReproduced && changes.outcome == Outcome::Reproduced {
            changes.outcome = Outcome::Inconclusive;
            changes.criterion = format!(
                "{} Null reference (revised 2026-12-23 after review; issue 28): two seeds at dr_tol = 1e-8 also differ beyond the band ({}), so a difference cannot be laid to overlap.",
                changes.criterion,
                null.value.map_or("no number".to_string(), |v| v.to_string())
            );
            changes.needs = Some(Needs::Other(
                "independent seeds at each dr_tol, so the seed-to-seed scatter of nu(r) is the reference".to_string(),
            ));
        }
        let claim = Claim::new(&CLAIMS[0]).part(
            format!("nu(r) with dr_tol = 0 differs from nu(r) with dr_tol = 1e-8 at {label}"),
            changes,
        );
        let SceneConfig::Annulus2d { r_in, r_out, .. } = with_tol.0.config.scene else {
            anyhow::bail!("not an annulus2d run");
        };
        let snap = |run: &Run, title: &str| -> Result<Panel> {
            let f = run
                .result
                .frames
                .as_ref()
                .context("run has no particle frames")?;
            Ok(annulus_snapshot(
                title.to_string(),
                f,
                f.positions.len().saturating_sub(1),
                r_in,
                r_out,
            ))
        };
        let mut profiles = Panel::new("(c) density with and without tolerance", "r / d_w", "nu(r)");
        for ((_, s), tol) in runs.iter().zip(TOLERANCES) {
            profiles = profiles.with(profile_series(
                format!("dr_tol = {}", tol_name(tol)),
                &s.profiles.r,
                &s.profiles.nu,
            ));
        }
        let counts: Vec<String> = runs
            .iter()
            .zip(TOLERANCES)
            .map(|((run, _), tol)| {
                format!(
                    "dr_tol = {}: {} overlapped particles, {} pair collisions",
                    tol_name(tol),
                    run.result.counters.overlapped_particles,
                    run.result.counters.collisions
                )
            })
            .collect();
        let metrics = serde_json::json!({
            "overlapped_particles": runs.iter().zip(TOLERANCES).map(|((run, _), tol)| (tol_name(tol), run.result.counters.overlapped_particles)).collect::<Vec<_>>(),
            "nu_profiles": runs.iter().map(|(_, s)| &s.profiles.nu).collect::<Vec<_>>(),
        });
        Ok(StageOutput::new(&metrics)?
            .verdict(claim.verdict())
            .figure(Figure::new(vec![
                snap(with_tol.0, "(a) dr_tol = 1e-8")?,
                snap(without.0, "(b) dr_tol = 0")?,
                profiles,
            ]))
            .assume(format!(
                "{label}, the configuration of fig3_08(c) apart from dr_tol; the profiles are judged equal when every bin agrees within {} in area fraction. {}.",
                fmt_sig(SAME_PROFILE, 2),
                counts.join("; ")
            ))
            .assume(format!(
                "Null reference (revised 2026-12-23 after review): an independent seed of the dr_tol = 1e-8 run (one more batch, so another seed; about 25 CPU s at quick) against the first, by the same equality test: {} ({}). A difference between dr_tol = 0 and 1e-8 counts for C3.5 only if the two seeds at equal dr_tol do not also differ.",
                null.outcome,
                null.value.map_or("no number".to_string(), |v| format!("{}: {v}", null.quantity))
            )))
    }
}
