//! How each run's transient ended, from the E(t) plateau test its driver recorded
//! ([`crate::observe::result::PlateauCheck`]): by its trend, by the equivalence margin only,
//! or not at all. The runs that pass only by the margin (issue 29) have a resolved trend in
//! E; the verdict layer's drift rule (rule 3b, [`super::drift`]) judges whether it matters to
//! a claim, and a report lists them with [`margin_only`].

use super::{fmt_sig, Key};
use crate::observe::result::{PlateauBy, Transient};

/// How a run's transient ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Steadiness {
    /// The trend of E across the transient's last half is within 3 standard errors of zero.
    ByTrend,
    /// The trend is resolved, but its 2-sigma interval lies within +-1 % of E.
    ByMarginOnly,
    /// No plateau by either test, or a sampling window cut short by a growing collision rate.
    Unsteady,
    /// Plateau detection was off (or the result predates the recorded test): steady by
    /// assumption when `plateau_reached`.
    Untested,
}

impl Steadiness {
    /// The steadiness a transient record states. A window cut short after a passed test is
    /// unsteady, whatever the test said.
    pub fn of(t: &Transient) -> Steadiness {
        match (t.plateau_reached, t.plateau.map(|p| p.by)) {
            (false, _) | (true, Some(PlateauBy::NotReached)) => Steadiness::Unsteady,
            (true, Some(PlateauBy::Trend)) => Steadiness::ByTrend,
            (true, Some(PlateauBy::Margin)) => Steadiness::ByMarginOnly,
            (true, None) => Steadiness::Untested,
        }
    }
}

/// A run that passed its plateau test only by the equivalence margin.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MarginPass {
    /// The run's key, as text.
    pub key: String,
    /// Change of E across the transient's last half, relative to E.
    pub change: f64,
    /// That change in its own standard errors.
    pub z: f64,
    /// Collisions per particle of the transient.
    pub cpp: f64,
}

impl MarginPass {
    /// One line for a report: key, relative change and its significance.
    pub fn describe(&self) -> String {
        format!(
            "{}: E changes by {} % across the transient's last half ({} se), after {} collisions per particle",
            self.key,
            fmt_sig(100.0 * self.change, 2),
            fmt_sig(self.z, 2),
            fmt_sig(self.cpp, 3)
        )
    }
}

/// The runs among `runs` that passed the plateau test only by the margin, in order.
pub fn margin_only<'a>(
    runs: impl IntoIterator<Item = (&'a Key, &'a Transient)>,
) -> Vec<MarginPass> {
    runs.into_iter()
        .filter(|(_, t)| Steadiness::of(t) == Steadiness::ByMarginOnly)
        .filter_map(|(key, t)| {
            let p = t.plateau?;
            Some(MarginPass {
                key: key.to_string(),
                change: p.change / p.mean,
                z: p.change / p.stderr,
                cpp: t.cpp,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observe::result::PlateauCheck;

    fn transient(reached: bool, by: Option<PlateauBy>) -> Transient {
        Transient {
            cpp: 1200.0,
            time: 5.0,
            plateau_reached: reached,
            plateau: by.map(|by| PlateauCheck {
                by,
                change: 0.003,
                stderr: 0.0005,
                mean: 1.5,
                snapshots: 120,
                block: 10,
                blocks: 12,
            }),
        }
    }

    #[test]
    fn steadiness_follows_the_record_and_a_cut_window_overrides_it() {
        // The four outcomes, and a window cut short (plateau_reached false) after a passed
        // test, which is unsteady whatever the test said.
        use PlateauBy::*;
        assert_eq!(
            Steadiness::of(&transient(true, Some(Trend))),
            Steadiness::ByTrend
        );
        assert_eq!(
            Steadiness::of(&transient(true, Some(Margin))),
            Steadiness::ByMarginOnly
        );
        assert_eq!(
            Steadiness::of(&transient(false, Some(NotReached))),
            Steadiness::Unsteady
        );
        assert_eq!(
            Steadiness::of(&transient(false, Some(Margin))),
            Steadiness::Unsteady
        );
        assert_eq!(Steadiness::of(&transient(true, None)), Steadiness::Untested);
    }

    #[test]
    fn margin_only_lists_exactly_the_margin_passes() {
        // Of three runs only the margin pass is listed, with its change relative to E
        // (0.003 / 1.5 = 0.2 %) and in standard errors (0.003 / 0.0005 = 6).
        let keys = [
            Key::new(vec![("e_n", 0.9.into())]),
            Key::new(vec![("e_n", 0.6.into())]),
            Key::new(vec![("e_n", 1.0.into())]),
        ];
        let ts = [
            transient(true, Some(PlateauBy::Trend)),
            transient(true, Some(PlateauBy::Margin)),
            transient(false, Some(PlateauBy::NotReached)),
        ];
        let listed = margin_only(keys.iter().zip(&ts));
        assert_eq!(listed.len(), 1);
        assert_eq!(listed[0].key, keys[1].to_string());
        assert!((listed[0].change - 0.002).abs() < 1e-12);
        assert!((listed[0].z - 6.0).abs() < 1e-9);
        assert!(
            listed[0].describe().contains("0.20 %"),
            "{}",
            listed[0].describe()
        );
    }
}
