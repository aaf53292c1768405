//! Rule 7 of the verdict rules: an inconclusive part says which verdict its estimate points
//! to, how far (in standard errors) it lies from each threshold, and what would decide it.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::multiplicity::Significance;
use super::Outcome;

/// Which way an inconclusive part leans, and how far it is from each threshold.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lean {
    /// The verdict the estimate points to (`Inconclusive`: exactly on the line).
    pub towards: Outcome,
    /// Standard errors the estimate must still move to be reproduced (None: no single
    /// estimate reproduces it).
    pub to_reproduced: Option<f64>,
    /// Standard errors it must still move to be refuted (after the part's own correction).
    pub to_refuted: Option<f64>,
}

impl Lean {
    /// The lean of a test whose refutation lies `s.z` standard errors beyond the line between
    /// holding and not: it points to "not reproduced" for z > 0 and "reproduced" for z < 0; it
    /// is refuted at z = k_m (k corrected for the family) and reproduced at z = -k.
    pub fn of(s: &Significance) -> Lean {
        let towards = if s.z > 0.0 {
            Outcome::NotReproduced
        } else if s.z < 0.0 {
            Outcome::Reproduced
        } else {
            Outcome::Inconclusive
        };
        let finite = |d: f64| d.is_finite().then_some(d.max(0.0));
        Lean {
            towards,
            to_reproduced: finite(s.z + s.k),
            to_refuted: finite(s.k_refute() - s.z),
        }
    }

    /// A count bound (e.g. the number of vortices between a lower and an upper bound) against
    /// the thesis's count: the side a bound has already decided. A lower bound at or above the
    /// thesis's count with an upper bound beyond it leans reproduced for "at least" claims;
    /// here the claim is "equals `thesis`": a bound on the far side refutes, and a bound equal
    /// to the thesis's count leans reproduced.
    pub fn count_bound(lower: u64, upper: u64, thesis: u64) -> (Lean, String) {
        let towards = if lower == thesis || upper == thesis {
            Outcome::Reproduced
        } else if lower > thesis || upper < thesis {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        };
        let text = if lower == thesis {
            format!("lower bound equals the thesis's {thesis}, upper bound {upper} open")
        } else if upper == thesis {
            format!("upper bound equals the thesis's {thesis}, lower bound {lower} open")
        } else {
            format!("bounds {lower}-{upper} around the thesis's {thesis}")
        };
        (
            Lean {
                towards,
                to_reproduced: None,
                to_refuted: None,
            },
            text,
        )
    }
}

impl fmt::Display for Lean {
    /// `leans reproduced (0.4 s.e. short of reproduced, 3.1 s.e. short of not reproduced)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.towards {
            Outcome::Inconclusive => f.write_str("leans neither way")?,
            o => write!(f, "leans {o}")?,
        }
        let mut far = Vec::new();
        if let Some(d) = self.to_reproduced {
            far.push(format!("{d:.1} s.e. short of reproduced"));
        }
        if let Some(d) = self.to_refuted {
            far.push(format!("{d:.1} s.e. short of not reproduced"));
        }
        if !far.is_empty() {
            write!(f, " ({})", far.join(", "))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sign test at k = 2 whose estimate is 1.5 sigma on the claimed side is 0.5 s.e. short
    /// of reproduced and 3.5 s.e. short of refuted; one 1 sigma against is 1 s.e. short of
    /// refuted.
    #[test]
    fn a_lean_gives_the_distance_to_each_threshold() {
        let l = Lean::of(&Significance::new(-1.5, 2.0, 1));
        assert_eq!(l.towards, Outcome::Reproduced);
        assert!((l.to_reproduced.unwrap() - 0.5).abs() < 1e-12);
        assert!((l.to_refuted.unwrap() - 3.5).abs() < 1e-12);
        let l = Lean::of(&Significance::new(1.0, 2.0, 1));
        assert_eq!(l.towards, Outcome::NotReproduced);
        assert!((l.to_refuted.unwrap() - 1.0).abs() < 1e-12);
        assert!(l.to_string().starts_with("leans not reproduced"));
        let (l, why) = Lean::count_bound(4, 6, 4);
        assert_eq!(l.towards, Outcome::Reproduced);
        assert!(why.contains("lower bound equals the thesis's 4"));
    }
}
