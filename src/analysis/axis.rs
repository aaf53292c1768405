//! The thesis's own axis (rule 1 of the verdict rules). Where the thesis leaves the axis
//! undefined (its lambda, so its Kn in chapter 2), features are located on its control
//! parameter (W/d) and mapped to the thesis's axis through its own table (Table 2.1), so a
//! feature at W/d = 62.83 is at the thesis's Kn = 2.19 whatever our lambda gives.

use super::channel::TABLE2_1;

/// A map from the control parameter to the thesis's axis value, read off one of its tables.
#[derive(Clone, Debug, PartialEq)]
pub struct ThesisAxis {
    /// Name of the thesis's axis (e.g. `Kn`).
    pub name: &'static str,
    /// Where the map comes from (e.g. `Table 2.1, beta_w = -0.95`).
    pub source: String,
    /// (control value, thesis value) pairs.
    pub points: Vec<(f64, f64)>,
}

impl ThesisAxis {
    /// The Kn column of Table 2.1 for a wall roughness and restitution, keyed by W/d: the
    /// columns beta_w = -0.95, 0.95 and 0 at e_n = 0.9999 (the thesis's e_n = 1 sweeps use
    /// them too), and beta_w = 0 at e_n = 0.99. None for any other (beta_w, e_n): the thesis
    /// gives no Kn there, so features are located on our own Kn and the report says so.
    pub fn table_2_1(beta_w: f64, e_n: f64) -> Option<ThesisAxis> {
        let near = |a: f64, b: f64| (a - b).abs() < 1e-9;
        let column: fn(&super::channel::Table21Row) -> Option<f64> = if near(beta_w, -0.95) {
            |r| Some(r.kn_smooth)
        } else if near(beta_w, 0.95) {
            |r| Some(r.kn_rough)
        } else if near(beta_w, 0.0) && near(e_n, 0.99) {
            |r| r.kn_mixed_099
        } else if near(beta_w, 0.0) && e_n > 0.995 {
            |r| r.kn_mixed
        } else {
            return None;
        };
        Some(ThesisAxis {
            name: "Kn",
            source: format!("Table 2.1, beta_w = {beta_w}"),
            points: TABLE2_1
                .iter()
                .filter_map(|r| column(r).map(|kn| (r.width, kn)))
                .collect(),
        })
    }

    /// The thesis's value at a control value (to 0.01 d), if the table lists it.
    pub fn at(&self, control: f64) -> Option<f64> {
        self.points
            .iter()
            .find(|(c, _)| (c - control).abs() < 0.01)
            .map(|&(_, v)| v)
    }

    /// The control value the table gives for a thesis value, by log interpolation between the
    /// two bracketing rows (None outside the table).
    pub fn control_for(&self, value: f64) -> Option<f64> {
        let mut p = self.points.clone();
        p.sort_by(|a, b| a.1.total_cmp(&b.1));
        let w = p.windows(2).find(|w| w[0].1 <= value && value <= w[1].1)?;
        let f = (value.ln() - w[0].1.ln()) / (w[1].1.ln() - w[0].1.ln());
        Some((w[0].0.ln() + f * (w[1].0.ln() - w[0].0.ln())).exp())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rule 1: our Q maximum at W/d = 62.83 is at the thesis's Kn = 2.19 (Table 2.1), near its
    /// stated ~2.5, whatever our own lambda gives there.
    #[test]
    fn table_2_1_maps_widths_to_the_thesis_kn() {
        let smooth = ThesisAxis::table_2_1(-0.95, 0.9999).unwrap();
        assert_eq!(smooth.at(62.83), Some(2.19));
        assert_eq!(smooth.at(1413.71), Some(0.012));
        assert_eq!(smooth.at(100.0), None);
        let mixed = ThesisAxis::table_2_1(0.0, 1.0).unwrap();
        assert_eq!(mixed.at(1413.71), Some(0.0085));
        assert_eq!(
            mixed.at(5497.78),
            None,
            "the widest row has no beta_w = 0 entry"
        );
        assert!(ThesisAxis::table_2_1(-0.9, 0.9999).is_none());
        let w = smooth.control_for(0.012).unwrap();
        assert!((w - 1413.71).abs() < 1e-6);
    }
}
