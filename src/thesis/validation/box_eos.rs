//! Validation stage `box_eos` (not in the thesis): the compressibility factor Z = P/(n T) of
//! elastic hard disks and spheres in a periodic box against Henderson (1975) and
//! Carnahan-Starling (1969), the closed forms the issue names, and beside them against the
//! accurate references those approximate: the hard-disk virial series (Clisby & McCoy 2006) and
//! the hard-sphere equation of Kolafa, Labik & Malijevsky (2004).

use anyhow::{Context, Result};

use super::boxes::Params;
use crate::analysis::blocking::z_estimate;
use crate::analysis::curve::matches;
use crate::analysis::{fmt_sig, key, Claim, ClaimSpec, Estimate, Keyed, Row, RunSet};
use crate::pipeline::Run;
use crate::pipeline::{Scene, StageOutput};
use crate::plot::{Figure, Panel, Series};
use crate::theory::eos::{carnahan_starling_z, disk_virial_z, henderson_z, kolafa_z};
use crate::thesis::Stage;

/// Relative agreement demanded of each point: the reference equations are themselves
/// approximations of the exact equation of state at about this level in these ranges.
const TOLERANCE: f64 = 0.01;
/// Width of the interval, in standard errors, that must lie inside (or outside) the band.
const K_SIGMA: f64 = 3.0;

/// The `box_eos` stage.
pub struct BoxEos;

static CLAIMS: [ClaimSpec; 2] = [
    ClaimSpec {
        id: "V1",
        statement: "hard-disk compressibility factor matches Henderson (1975) Z = (1+nu^2/8)/(1-nu)^2 at nu = 0.1..0.4",
    },
    ClaimSpec {
        id: "V2",
        statement: "hard-sphere Z matches Carnahan-Starling Z = (1+nu+nu^2-nu^3)/(1-nu)^3 at nu = 0.1..0.3",
    },
];

/// The accurate reference and its uncertainty: the disk virial series (its uncertainty the
/// extrapolated remainder) or Kolafa's sphere equation (fitted within about 1e-4, taken as 0).
fn accurate(dim: usize, nu: f64) -> Estimate {
    if dim == 2 {
        let (z, remainder) = disk_virial_z(nu);
        Estimate::new(z, remainder)
    } else {
        Estimate::new(kolafa_z(nu), 0.0)
    }
}

fn reference(dim: usize, nu: f64) -> f64 {
    if dim == 2 {
        henderson_z(nu)
    } else {
        carnahan_starling_z(nu)
    }
}

impl Stage for BoxEos {
    type Params = Params;

    fn id(&self) -> &'static str {
        "box_eos"
    }

    fn title(&self) -> &'static str {
        "Equation of state of elastic hard disks and spheres (engine validation)"
    }

    fn scene(&self) -> Scene {
        Scene::Box
    }

    fn claims(&self) -> &'static [ClaimSpec] {
        &CLAIMS
    }

    fn runs(&self, p: &Params) -> Result<RunSet> {
        let mut set = RunSet::new();
        for (dim, n, nu) in p.points() {
            let cfg = p.run(dim, n, nu);
            set.push(key!(dim = dim, nu = nu), cfg);
        }
        Ok(set)
    }

    fn analyse(&self, p: &Params, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut measured = Vec::new();
        for (dim, _, nu) in p.points() {
            let run = runs.one(&key!(dim = dim, nu = nu))?;
            let z = run
                .result
                .pressure_z
                .as_ref()
                .with_context(|| format!("box run at dim {dim}, nu {nu} has no pressure_z"))?;
            measured.push((dim, nu, z_estimate(z), reference(dim, nu)));
        }
        let mut out = StageOutput::new(&())?;
        for (spec, dim, name, exact) in [
            (&CLAIMS[0], 2, "Henderson", "the virial series through B_10"),
            (&CLAIMS[1], 3, "Carnahan-Starling", "Kolafa et al. (2004)"),
        ] {
            let claim = Claim::new(spec).each(
                measured.iter().filter(|m| m.0 == dim),
                |&(_, nu, z, z_ref)| {
                    let dev = z.minus(Estimate::new(z_ref, 0.0)).scale(100.0 / z_ref);
                    let off = z.minus(accurate(dim, nu));
                    let mut test = matches(
                        &format!("(Z - Z_{name})/Z_{name} in %"),
                        dev,
                        0.0,
                        TOLERANCE * 100.0,
                        K_SIGMA,
                    );
                    test.rows = vec![Row {
                        at: format!("nu = {nu}"),
                        value: z,
                        thesis: Some(format!(
                            "{name} {}; {:+.1} sigma from {exact}",
                            fmt_sig(z_ref, 5),
                            off.value / off.stderr
                        )),
                        outcome: test.outcome,
                    }];
                    (format!("Z matches {name} at nu = {nu}"), test)
                },
            );
            out = out.verdict(claim.verdict());
        }
        let top = |dim: usize| {
            measured
                .iter()
                .filter(|m| m.0 == dim)
                .map(|m| m.1)
                .fold(0.0, f64::max)
        };
        let grid = |dim: usize| (0..=50).map(move |i| top(dim) * 1.05 * i as f64 / 50.0);
        let panel = |title: &str, dim: usize, name: &str, exact: &str| {
            let sim = measured
                .iter()
                .filter(|m| m.0 == dim)
                .map(|m| (m.1, m.2.value, Some(m.2.stderr)));
            Panel::new(title, "packing fraction nu", "Z = P/(n T)")
                .with(Series::line(
                    name,
                    grid(dim).map(|nu| (nu, reference(dim, nu))),
                ))
                .with(Series::line(
                    exact,
                    grid(dim).map(|nu| (nu, accurate(dim, nu).value)),
                ))
                .with(Series::points("simulation (± s.e.)", sim))
        };
        // The deviations from the closed form, where the two references and the points part.
        let deviation = |title: &str, dim: usize, name: &str, exact: &str| {
            let sim = measured.iter().filter(|m| m.0 == dim).map(|m| {
                let scale = 100.0 / m.3;
                (m.1, (m.2.value - m.3) * scale, Some(m.2.stderr * scale))
            });
            let gap = |nu: f64| 100.0 * (accurate(dim, nu).value / reference(dim, nu) - 1.0);
            Panel::new(
                title,
                "packing fraction nu",
                format!("(Z - Z_{name})/Z_{name}, %"),
            )
            .with(Series::line(name, grid(dim).map(|nu| (nu, 0.0))))
            .with(Series::line(exact, grid(dim).map(|nu| (nu, gap(nu)))))
            .with(Series::points("simulation (± s.e.)", sim))
        };
        let (disk, disk_exact) = ("Henderson", "virial series, Clisby & McCoy (2006)");
        let (sphere, sphere_exact) = ("Carnahan-Starling", "Kolafa et al. (2004)");
        let mut figure = Figure::new(vec![
            panel("(a) hard disks", 2, disk, disk_exact),
            panel("(b) hard spheres", 3, sphere, sphere_exact),
            deviation("(c) hard disks: deviation", 2, disk, disk_exact),
            deviation("(d) hard spheres: deviation", 3, sphere, sphere_exact),
        ]);
        figure.columns = 2;
        Ok(out
            .figure(figure)
            .assume(format!(
                "A point agrees when Z and its {K_SIGMA}-sigma interval lie within {}% of the reference equation \
                 (the references are approximations at about that level); it disagrees when the interval lies \
                 wholly outside that band; otherwise inconclusive.",
                TOLERANCE * 100.0
            ))
            .assume("Finite-size corrections (O(1/N)) are neglected; Z is the collisional virial over the sampling window.")
            .assume("Beside each point, its distance in combined standard errors from the accurate reference the closed form approximates: \
                     for disks the virial series through B_10 (Clisby & McCoy 2006) plus its remainder continued linearly, the remainder \
                     taken as the reference's uncertainty; for spheres Kolafa, Labik & Malijevsky (2004). Carnahan-Starling lies 0.26 % \
                     below the latter at nu = 0.3, Henderson 0.14 % above the series at nu = 0.4.")
            .assume("Lattice start for nu >= 0.35 (disks) and nu >= 0.25 (spheres), random start below."))
    }
}
