//! Arrow (quiver) layers: a vector field drawn as one arrow per grid point, e.g. the vortex
//! field (V_r, V_z) over (r, z) of the thesis's Figs. 3.14 and 5.4-5.14. The renderer colours
//! the cell under each arrow by the vector's x component (V_r for a (r, z) field) and draws a
//! scale arrow of the longest arrow's length below the plot.

use std::ops::Range;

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
    /// Colour-bar label of the x component the cells are coloured by (default: "arrow
    /// component along" the panel's x label).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub colour_label: Option<String>,
}

impl Arrows {
    /// A field whose longest arrow is `longest` data units long.
    pub fn new(field: impl IntoIterator<Item = (f64, f64, f64, f64)>, longest: f64) -> Self {
        Arrows {
            field: field.into_iter().collect(),
            longest,
            colour_label: None,
        }
    }

    /// Name the x component the cells under the arrows are coloured by, e.g. "V_r".
    pub fn coloured(mut self, label: impl Into<String>) -> Self {
        self.colour_label = Some(label.into());
        self
    }

    /// The cell of each arrow with a finite x component: centred on its tail, as wide and
    /// tall as the smallest spacing of the tails along each axis (the field's grid), with
    /// that component `u`.
    pub fn cells(&self) -> Vec<(Range<f64>, Range<f64>, f64)> {
        let finite: Vec<&(f64, f64, f64, f64)> = self
            .field
            .iter()
            .filter(|(x, y, u, _)| x.is_finite() && y.is_finite() && u.is_finite())
            .collect();
        let spacing = |coord: fn(&(f64, f64, f64, f64)) -> f64| {
            let mut c: Vec<f64> = finite.iter().map(|p| coord(p)).collect();
            c.sort_by(f64::total_cmp);
            c.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs().max(1.0));
            c.windows(2)
                .map(|w| w[1] - w[0])
                .fold(f64::INFINITY, f64::min)
        };
        let (dx, dy) = (spacing(|p| p.0), spacing(|p| p.1));
        let (dx, dy) = match (dx.is_finite(), dy.is_finite()) {
            (true, true) => (dx, dy),
            (true, false) => (dx, dx),
            (false, true) => (dy, dy),
            (false, false) => (self.longest.max(1e-9), self.longest.max(1e-9)),
        };
        finite
            .iter()
            .map(|&&(x, y, u, _)| (x - dx / 2.0..x + dx / 2.0, y - dy / 2.0..y + dy / 2.0, u))
            .collect()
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

    /// Cells tile the grid of tails: on a grid of spacing 0.5 along x and 2 along y each cell
    /// is 0.5 x 2 around its tail and carries the x component.
    #[test]
    fn cells_tile_the_grid_of_tails() {
        let field = (0..3)
            .flat_map(|i| (0..2).map(move |j| (0.5 * i as f64, 2.0 * j as f64, i as f64, 1.0)));
        let cells = Arrows::new(field, 0.1).cells();
        assert_eq!(cells.len(), 6);
        let (x, y, u) = &cells[3];
        assert_eq!((x.clone(), y.clone(), *u), (0.25..0.75, 1.0..3.0, 1.0));
    }
}
