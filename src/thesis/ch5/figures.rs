//! The chapter-5 figures that judge no claim of their own: each draws runs that a judging
//! stage also uses (Figs. 5.9-5.11 the elastic reflecting L/d_w = 4 run of C5.5, Fig. 5.13 the
//! periodic inelastic runs of C5.7, Figs. 5.16-5.18 and 5.20-5.24 the reflecting inelastic runs
//! of C5.8-C5.10), so they cost nothing beyond their plots.

use anyhow::Result;

use super::{
    axial_series, band_panels, case, map_panel, profile_panels, radial_at_z, radial_series,
    vortex_panel, with_common, Ch5, Common, NoOwn, Spec, K_SIGMA,
};
use crate::analysis::cylinder::Quantity;
use crate::analysis::{ClaimSpec, Keyed, RunSet};
use crate::pipeline::{Profile, Run, Scene, StageOutput};
use crate::plot::{Figure, Panel};
use crate::scenes::Ends;
use crate::thesis::Stage;

/// What a figure draws.
#[derive(Clone, Copy, Debug)]
pub enum Draw {
    /// Figs. 5.8/5.9's ten profiles of the elastic reflecting run at this L/d_w.
    Profiles(f64),
    /// (r, z) maps of nu and T of the elastic reflecting L/d_w = 4 run.
    Maps,
    /// l(r), omega(r), l(z), omega(z) of the elastic reflecting L/d_w = 4 run.
    Momentum,
    /// The vortex fields of the sec. 5.2 runs with these ends.
    Vortices(Ends),
    /// One radial profile, a panel per e_n (reflecting, L/d_w = 4).
    RadialByEn(&'static [Quantity]),
    /// Radial profiles at several z, a panel per e_n (reflecting, L/d_w = 4).
    RadialAtZ(Quantity),
    /// The axial profile per e_n and its contrast against e_n (reflecting, L/d_w = 4).
    Band(Quantity, &'static str),
}

/// A figure-only chapter-5 stage.
pub struct FigureStage {
    id: &'static str,
    title: &'static str,
    draw: Draw,
}

pub static FIG5_09: FigureStage = FigureStage {
    id: "fig5_09",
    title: "Fig. 5.9: radial and axial profiles, elastic, reflecting ends, L/d_w = 4",
    draw: Draw::Profiles(4.0),
};
pub static FIG5_10: FigureStage = FigureStage {
    id: "fig5_10",
    title: "Fig. 5.10: (r, z) contours of nu and T, elastic, reflecting ends, L/d_w = 4",
    draw: Draw::Maps,
};
pub static FIG5_11: FigureStage = FigureStage {
    id: "fig5_11",
    title: "Fig. 5.11: angular momentum and angular velocity (5.5)-(5.8), elastic, reflecting ends, L/d_w = 4",
    draw: Draw::Momentum,
};
pub static FIG5_13: FigureStage = FigureStage {
    id: "fig5_13",
    title: "Fig. 5.13: vortices at e_n = 0.99 and 0.9, periodic ends, L/d_w = 4",
    draw: Draw::Vortices(Ends::Periodic),
};
pub static FIG5_16: FigureStage = FigureStage {
    id: "fig5_16",
    title: "Fig. 5.16: V_r(r), e_n = 1, 0.99, 0.9, reflecting ends, L/d_w = 4",
    draw: Draw::RadialByEn(&[Quantity::Vr]),
};
pub static FIG5_17: FigureStage = FigureStage {
    id: "fig5_17",
    title: "Fig. 5.17: nu(r) at several z, e_n = 1, 0.99, 0.9",
    draw: Draw::RadialAtZ(Quantity::Nu),
};
pub static FIG5_18: FigureStage = FigureStage {
    id: "fig5_18",
    title: "Fig. 5.18: T(r) at several z, e_n = 1, 0.99, 0.9",
    draw: Draw::RadialAtZ(Quantity::T),
};
pub static FIG5_20: FigureStage = FigureStage {
    id: "fig5_20",
    title: "Fig. 5.20: T(z) and Delta T/T_av against e_n, reflecting ends, L/d_w = 4",
    draw: Draw::Band(Quantity::T, "Delta T/T_av"),
};
pub static FIG5_21: FigureStage = FigureStage {
    id: "fig5_21",
    title: "Fig. 5.21: V_theta(r) at several z, e_n = 1, 0.99, 0.9",
    draw: Draw::RadialAtZ(Quantity::Vt),
};
pub static FIG5_22: FigureStage = FigureStage {
    id: "fig5_22",
    title: "Fig. 5.22: V_r(r) at several z, e_n = 1, 0.99, 0.9",
    draw: Draw::RadialAtZ(Quantity::Vr),
};
pub static FIG5_23: FigureStage = FigureStage {
    id: "fig5_23",
    title: "Fig. 5.23: V_z(r) at several z, e_n = 1, 0.99, 0.9",
    draw: Draw::RadialAtZ(Quantity::Vz),
};
pub static FIG5_24: FigureStage = FigureStage {
    id: "fig5_24",
    title: "Fig. 5.24: l(r) and omega(r), e_n = 1, 0.99, 0.9",
    draw: Draw::RadialByEn(&[Quantity::L, Quantity::Omega]),
};

impl FigureStage {
    fn specs(&self, c: &Common) -> Vec<Spec> {
        match self.draw {
            Draw::Profiles(a) => vec![c.spec(a, Ends::Reflecting, 1.0)],
            Draw::Maps | Draw::Momentum => vec![c.spec(4.0, Ends::Reflecting, 1.0)],
            Draw::Vortices(ends) => c.inelastic_specs(ends).into_iter().skip(1).collect(),
            Draw::RadialByEn(_) | Draw::RadialAtZ(_) | Draw::Band(..) => {
                c.inelastic_specs(Ends::Reflecting)
            }
        }
    }

    /// The cases this figure would draw that this profile does not run.
    fn not_run(&self, c: &Common) -> Vec<Spec> {
        match self.draw {
            Draw::Profiles(_) | Draw::Maps | Draw::Momentum => Vec::new(),
            Draw::Vortices(ends) => c.not_run_specs(ends),
            Draw::RadialByEn(_) | Draw::RadialAtZ(_) | Draw::Band(..) => {
                c.not_run_specs(Ends::Reflecting)
            }
        }
    }

    fn panels(&self, c: &Common, runs: &Keyed<'_, Run>) -> Result<Figure> {
        let cases = self
            .specs(c)
            .iter()
            .map(|s| case(runs, s))
            .collect::<Result<Vec<_>>>()?;
        let tag = |i: usize| (b'a' + i as u8) as char;
        let panels: Vec<Panel> = match self.draw {
            Draw::Profiles(_) => profile_panels(&cases[0]),
            Draw::Maps => vec![
                map_panel("(a) nu (3.27)", &cases[0].field, Quantity::Nu),
                map_panel("(b) T", &cases[0].field, Quantity::T),
            ],
            Draw::Momentum => {
                let f = &cases[0].field;
                vec![
                    Panel::new("(a) l(r) (5.7)", "(r - R_i)/d_w", Quantity::L.label())
                        .with(radial_series("", f, Quantity::L)),
                    Panel::new("(b) l(z) (5.8)", "z / d_w", Quantity::L.label())
                        .with(axial_series("", f, Quantity::L)),
                    Panel::new(
                        "(c) omega(r) (5.5)",
                        "(r - R_i)/d_w",
                        Quantity::Omega.label(),
                    )
                    .with(radial_series("", f, Quantity::Omega)),
                    Panel::new("(d) omega(z) (5.6)", "z / d_w", Quantity::Omega.label())
                        .with(axial_series("", f, Quantity::Omega)),
                ]
            }
            Draw::Vortices(ends) => cases
                .iter()
                .enumerate()
                .map(|(i, x)| {
                    let v = x.field.vortices(ends, K_SIGMA);
                    let title =
                        format!("({}) e_n = {}: {} vortices", tag(i), x.spec.e_n, v.range());
                    vortex_panel(&title, &x.field)
                })
                .collect(),
            Draw::RadialByEn(qs) => {
                let mut out = Vec::new();
                for q in qs {
                    for x in &cases {
                        let title =
                            format!("({}) {} at e_n = {}", tag(out.len()), q.label(), x.spec.e_n);
                        out.push(
                            Panel::new(title, "(r - R_i)/d_w", q.label())
                                .with(radial_series("", &x.field, *q)),
                        );
                    }
                }
                out
            }
            Draw::RadialAtZ(q) => cases
                .iter()
                .enumerate()
                .map(|(i, x)| {
                    radial_at_z(
                        &format!("({}) e_n = {}", tag(i), x.spec.e_n),
                        &x.field,
                        q,
                        4,
                    )
                })
                .collect(),
            Draw::Band(q, name) => band_panels(&cases, q, name, c.nu_av),
        };
        let mut fig = Figure::new(panels);
        if fig.panels.len() == 4 {
            fig.columns = 2;
        }
        Ok(fig)
    }
}

static NO_CLAIMS: [ClaimSpec; 0] = [];

impl Stage for FigureStage {
    type Params = Ch5<NoOwn>;

    fn id(&self) -> &'static str {
        self.id
    }
    fn title(&self) -> &'static str {
        self.title
    }
    fn scene(&self) -> Scene {
        Scene::Cylinder3d
    }
    fn claims(&self) -> &'static [ClaimSpec] {
        &NO_CLAIMS
    }
    fn with_shared(&self, p: Self::Params, profile: &Profile) -> Result<Self::Params> {
        p.load(profile)
    }
    fn runs(&self, p: &Self::Params) -> Result<RunSet> {
        let c = p.common();
        let mut set = RunSet::new();
        for s in self.specs(c) {
            c.push(&mut set, &s)?;
        }
        Ok(set)
    }
    fn analyse(&self, p: &Self::Params, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let c = p.common();
        let mut out = if self.specs(c).is_empty() {
            StageOutput::new(&())?
        } else {
            StageOutput::new(&())?.figure(self.panels(c, runs)?)
        };
        let missing: Vec<String> = self.not_run(c).iter().map(|s| s.label()).collect();
        if !missing.is_empty() {
            out = out.assume(format!(
                "Not drawn: {}. Not run at this profile: inelastic quadrant cases that no Q2 checks (shared.cylinder.periodic_inelastic, shared.cylinder.unchecked_quadrants) run at paper, on the full annulus; here rule 13 would leave every part resting on them inconclusive.",
                missing.join("; ")
            ));
        }
        Ok(with_common(out, c, runs).assume("A figure only: the claims on these runs are judged in fig5_08 (C5.5), fig5_14 (C5.7), fig5_15 (C5.8), fig5_19 (C5.9) and fig5_25 (C5.10)."))
    }
}
