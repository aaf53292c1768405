//! Arrow (quiver) layers: a vector field drawn as one arrow per grid point, e.g. the vortex
//! field (V_r, V_z) over (r, z) of the thesis's Figs. 3.14 and 5.4-5.14.

use serde::{Deserialize, Serialize};

/// A vector field `(x, y, u, v)` drawn as arrows from `(x, y)` along `(u, v)`, scaled so the
/// longest arrow spans `longest` data units (arrow lengths stay proportional); the caller
/// states that scale in the panel's title.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Arrows {
    /// Tails and components.
    pub field: Vec<(f64, f64, f64, f64)>,
    /// Length of the longest arrow, in data units.
    pub longest: f64,
}

impl Arrows {
    /// A field whose longest arrow is `longest` data units long.
    pub fn new(field: impl IntoIterator<Item = (f64, f64, f64, f64)>, longest: f64) -> Self {
        Arrows {
            field: field.into_iter().collect(),
            longest,
        }
    }

    /// Largest |(u, v)| of the field (0 when empty or all zero).
    pub fn max_norm(&self) -> f64 {
        self.field
            .iter()
            .map(|&(_, _, u, v)| u.hypot(v))
            .filter(|n| n.is_finite())
            .fold(0.0, f64::max)
    }

    /// Each arrow as (tail, head) in data units; zero and non-finite vectors are left out.
    pub fn segments(&self) -> Vec<((f64, f64), (f64, f64))> {
        let top = self.max_norm();
        if top <= 0.0 {
            return Vec::new();
        }
        let scale = self.longest / top;
        self.field
            .iter()
            .filter(|&&(x, y, u, v)| [x, y, u, v].iter().all(|c| c.is_finite()) && u.hypot(v) > 0.0)
            .map(|&(x, y, u, v)| ((x, y), (x + u * scale, y + v * scale)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Arrows keep their directions and relative lengths: the longest spans `longest`, one
    /// half as long spans half, and a zero vector draws nothing.
    #[test]
    fn arrows_scale_to_the_longest_and_keep_proportions() {
        let a = Arrows::new(
            [
                (0.0, 0.0, 2.0, 0.0),
                (1.0, 1.0, 0.0, -1.0),
                (2.0, 2.0, 0.0, 0.0),
            ],
            0.5,
        );
        let s = a.segments();
        assert_eq!(s.len(), 2);
        assert_eq!(s[0], ((0.0, 0.0), (0.5, 0.0)));
        assert_eq!(s[1], ((1.0, 1.0), (1.0, 0.75)));
    }
}
