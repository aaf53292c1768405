//! Rule 12 of the verdict rules: where the thesis is ambiguous or contradicts itself, each
//! reading is judged, and where the readings disagree the part is "inconclusive: thesis
//! ambiguous", with each reading's verdict shown.

use super::{Needs, Outcome, Row, Test};

/// Combine one [`Test`] per reading of an ambiguous thesis statement. When every reading gives
/// the same outcome, that outcome stands (and the first reading's number is the headline);
/// otherwise the part is inconclusive and needs the thesis's meaning, not more data. The
/// criterion names each reading with its verdict, and the rows carry the reading's name.
pub fn judged_under(readings: Vec<(String, Test)>) -> Test {
    let outcomes: Vec<Outcome> = readings.iter().map(|(_, t)| t.outcome).collect();
    let agree = outcomes.windows(2).all(|w| w[0] == w[1]);
    let summary = readings
        .iter()
        .map(|(name, t)| format!("reading {name}: {} ({})", t.outcome, t.criterion))
        .collect::<Vec<_>>()
        .join("; ");
    let rows: Vec<Row> = readings
        .iter()
        .flat_map(|(name, t)| {
            t.rows.iter().map(move |r| Row {
                at: format!("[{name}] {}", r.at),
                ..r.clone()
            })
        })
        .collect();
    let Some((first_name, first)) = readings.first() else {
        return Test::new(Outcome::Inconclusive, "no reading judged");
    };
    let mut test = Test::new(
        if agree {
            first.outcome
        } else {
            Outcome::Inconclusive
        },
        format!("Each reading of the thesis judged (rule 12): {summary}."),
    )
    .rows(rows);
    if let Some(v) = first.value {
        test = test.deciding(format!("[{first_name}] {}", first.quantity), v);
    }
    test.threshold = first.threshold.clone();
    test.specs = readings
        .iter()
        .flat_map(|(_, t)| t.specs.iter().cloned())
        .collect();
    test.join = super::spec::Join::of(super::spec::Join::Readings, readings.iter().map(|(_, t)| t));
    test.needs = if agree {
        first.needs.clone()
    } else {
        Some(Needs::Other(format!(
            "thesis ambiguous: the readings disagree ({})",
            readings
                .iter()
                .map(|(n, t)| format!("{n}: {}", t.outcome))
                .collect::<Vec<_>>()
                .join(", ")
        )))
    };
    test
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::Estimate;

    fn t(o: Outcome) -> Test {
        Test::new(o, "rule").deciding("x", Estimate::new(1.0, 0.1))
    }

    /// Readings that agree decide the part; readings that disagree make it inconclusive
    /// ("thesis ambiguous"), whichever way each leans, and name both verdicts.
    #[test]
    fn readings_decide_only_when_they_agree() {
        use Outcome::*;
        let both = judged_under(vec![
            ("A".into(), t(Reproduced)),
            ("B".into(), t(Reproduced)),
        ]);
        assert_eq!(both.outcome, Reproduced);
        let no = judged_under(vec![
            ("A".into(), t(NotReproduced)),
            ("B".into(), t(NotReproduced)),
        ]);
        assert_eq!(no.outcome, NotReproduced);
        let split = judged_under(vec![
            ("A".into(), t(Reproduced)),
            ("B".into(), t(NotReproduced)),
        ]);
        assert_eq!(split.outcome, Inconclusive);
        assert!(matches!(split.needs, Some(Needs::Other(ref s)) if s.contains("thesis ambiguous")));
        assert!(split.criterion.contains("reading A: reproduced"));
        assert!(split.criterion.contains("reading B: not reproduced"));
        assert_eq!(judged_under(vec![]).outcome, Inconclusive);
    }
}
