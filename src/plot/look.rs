//! How each layer of a panel is drawn: a palette colour, a marker shape and a dash pattern.
//! The palette has seven colours; each time it wraps, the marker and the dash pattern both
//! change, so no two layers of a panel share a colour and marker, nor a colour and dash (up to
//! 7 x 4 = 28 layers; the full look repeats only after 7 x 16 = 112).

use plotters::style::RGBColor;

/// Fixed palette (colour-blind friendly, Okabe-Ito order).
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// Marker shape of a point series.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Marker {
    /// Filled circle.
    Circle,
    /// Filled upward triangle.
    Triangle,
    /// Filled square.
    Square,
    /// Filled diamond.
    Diamond,
}

/// Dash pattern of a line series.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dash {
    /// Unbroken line.
    Solid,
    /// Medium dashes.
    Dashed,
    /// Dots.
    Dotted,
    /// Long dashes.
    LongDash,
}

impl Dash {
    /// Dash length and gap in pixels; None for a solid line.
    pub fn pattern(self) -> Option<(u32, u32)> {
        match self {
            Dash::Solid => None,
            Dash::Dashed => Some((8, 5)),
            Dash::Dotted => Some((2, 4)),
            Dash::LongDash => Some((16, 6)),
        }
    }
}

const MARKERS: [Marker; 4] = [
    Marker::Circle,
    Marker::Triangle,
    Marker::Square,
    Marker::Diamond,
];
const DASHES: [Dash; 4] = [Dash::Solid, Dash::Dashed, Dash::Dotted, Dash::LongDash];

/// The look of one layer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Look {
    /// Index into [`PALETTE`].
    pub colour: usize,
    /// Marker, used where the layer draws markers.
    pub marker: Marker,
    /// Dash pattern, used where the layer draws a line.
    pub dash: Dash,
}

impl Look {
    /// The layer's colour.
    pub fn rgb(self) -> RGBColor {
        PALETTE[self.colour]
    }
}

/// The look of layer `i` of a panel. Layer `i` takes colour `i mod 7`; its wrap count `w =
/// i / 7` picks marker `w mod 4` and dash `(w + w / 4) mod 4`, a pairing that is distinct for
/// `w` below 16 (given the marker, the dash determines `w / 4`), and that changes both the
/// marker and the dash at every wrap, so line-only and marker-only series are told apart too.
pub fn look(i: usize) -> Look {
    let wrap = i / PALETTE.len();
    Look {
        colour: i % PALETTE.len(),
        marker: MARKERS[wrap % MARKERS.len()],
        dash: DASHES[(wrap + wrap / MARKERS.len()) % DASHES.len()],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    /// A 12-series panel wraps the palette once: every (colour, marker) and every (colour,
    /// dash) pair must still be unique, so a line-only and a marker-only series both differ.
    #[test]
    fn twelve_series_share_no_style() {
        let looks: Vec<Look> = (0..12).map(look).collect();
        let by_marker: HashSet<_> = looks.iter().map(|l| (l.colour, l.marker)).collect();
        let by_dash: HashSet<_> = looks.iter().map(|l| (l.colour, l.dash)).collect();
        assert_eq!(by_marker.len(), 12, "{looks:?}");
        assert_eq!(by_dash.len(), 12, "{looks:?}");
        // fig2_07(a): beta_w = -0.95 (layer 0) and 0.95 (layer 7) share a colour only.
        assert_eq!(looks[0].colour, looks[7].colour);
        assert_ne!(looks[0].marker, looks[7].marker);
        assert_ne!(looks[0].dash, looks[7].dash);
    }

    /// Beyond 28 layers a marker (or a dash) alone repeats, but the whole look stays unique up
    /// to the documented 112 layers.
    #[test]
    fn unique_up_to_112_layers() {
        let all: HashSet<Look> = (0..112).map(look).collect();
        assert_eq!(all.len(), 112);
        assert_eq!(look(0), look(112), "wraps after 112");
    }
}
