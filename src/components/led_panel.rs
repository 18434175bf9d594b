//! LED panel mount for the LED display: a panel with LED sites in two
//! arrays, wired so that switch 1 closed lights array 1 and switch 2 closed
//! lights array 2 (the two poses of a walking stick figure). Each site has
//! two leg holes (anode left, cathode right) with pad zones; the terminal
//! strip carries pads for a (array 1 cathodes, to switch 1), b (array 2
//! cathodes, to switch 2) and V_LED (all anodes, independent supply).
//!
//! The pattern is data: one string per row, `1` and `2` for sites of each
//! array, `.` for none; draw another figure by editing it.

use super::{check, Component, Context, Role};
use crate::error::Invalid;
use crate::compose::Part;
use crate::geom::Contour;
use kurbo::Point;
use serde::{Deserialize, Serialize};

/// Parameters of the LED panel. Defaults: the paper's 49-LED display.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct LedPanel {
    /// Rows of the pattern, top first: `1`, `2` or `.` per column.
    pub pattern: Vec<String>,
    /// Distance between neighbouring sites, mm.
    pub pitch_mm: f64,
    /// Border around the sites, mm.
    pub margin_mm: f64,
    /// LED leg hole diameter, mm.
    pub leg_hole_mm: f64,
    /// Distance between an LED's two legs, mm.
    pub leg_spacing_mm: f64,
    /// Height of the terminal strip at the bottom, mm.
    pub terminal_strip_mm: f64,
}

impl Default for LedPanel {
    fn default() -> Self {
        LedPanel {
            pattern: [
                "....121....",
                "...2...1...",
                "...2...1...",
                "....212....",
                "..2221222..",
                "....121....",
                "...1.1.1...",
                "..1..2..1..",
                ".....1.....",
                "....1.1....",
                "...1.2.1...",
                "..1..2..1..",
                ".1..2.2..1.",
                "11..2.2..11",
                "...22.22...",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
            pitch_mm: 5.08,
            margin_mm: 4.0,
            leg_hole_mm: 0.9,
            leg_spacing_mm: 2.54,
            terminal_strip_mm: 8.0,
        }
    }
}

impl LedPanel {
    /// Sites of array 1 and array 2.
    #[must_use]
    pub fn counts(&self) -> [usize; 2] {
        let n = |c: char| {
            self.pattern
                .iter()
                .map(|r| r.chars().filter(|&x| x == c).count())
                .sum()
        };
        [n('1'), n('2')]
    }

    fn cols(&self) -> usize {
        self.pattern
            .iter()
            .map(|r| r.chars().count())
            .max()
            .unwrap_or(0)
    }

    /// Panel size, mm (width, height).
    #[must_use]
    pub fn size_mm(&self) -> (f64, f64) {
        (
            self.cols() as f64 * self.pitch_mm + 2.0 * self.margin_mm,
            self.pattern.len() as f64 * self.pitch_mm
                + 2.0 * self.margin_mm
                + self.terminal_strip_mm,
        )
    }
}

/// Most rows of an LED pattern.
pub const MAX_ROWS: usize = 40;
/// Most cells (sites and gaps) of an LED pattern.
pub const MAX_CELLS: usize = 1_600;

impl Component for LedPanel {
    const KIND: &'static str = "led-panel";

    fn validate(&self, _ctx: &Context) -> Result<(), Invalid> {
        let cells: usize = self.pattern.iter().map(|r| r.chars().count()).sum();
        if self.pattern.len() > MAX_ROWS || cells > MAX_CELLS {
            return Err(Invalid::new(
                "pattern",
                format!(
                    "{} rows and {cells} cells, more than the {MAX_ROWS} rows and {MAX_CELLS} cells a panel may have",
                    self.pattern.len()
                ),
            ));
        }
        for (i, row) in self.pattern.iter().enumerate() {
            if let Some(c) = row.chars().find(|c| !matches!(c, '1' | '2' | '.')) {
                return Err(Invalid::new(
                    format!("pattern[{i}]"),
                    format!("expected only `1`, `2` and `.`, found {c:?} in {row:?}"),
                ));
            }
        }
        let [a, b] = self.counts();
        if a == 0 || b == 0 {
            return Err(Invalid::new("pattern",
                format!(
                    "each array needs at least one site; found {a} in array 1 and {b} in array 2"
                ),
            ));
        }
        check(
            "leg_hole_mm",
            self.leg_hole_mm,
            0.3,
            self.leg_spacing_mm - 0.5,
            "mm (0.5 mm of film between the legs)",
        )?;
        check("leg_spacing_mm", self.leg_spacing_mm, 1.0, 10.0, "mm")?;
        check(
            "pitch_mm",
            self.pitch_mm,
            self.leg_spacing_mm + self.leg_hole_mm + 1.0,
            50.0,
            "mm (room for both legs and 1 mm between sites)",
        )?;
        check("margin_mm", self.margin_mm, 1.0, 50.0, "mm")?;
        check("terminal_strip_mm", self.terminal_strip_mm, 4.0, 50.0, "mm")?;
        Ok(())
    }

    fn role(&self) -> Role {
        Role {
            led_sites: self.counts(),
            ..Role::default()
        }
    }

    fn build(&self, _ctx: &Context) -> Part {
        let mut p = Part::default();
        let (w, h) = self.size_mm();
        let panel = super::hinge_face(&mut p, "panel", w, h);
        let x0 = -w / 2.0 + self.margin_mm + self.pitch_mm / 2.0;
        let y0 = -self.margin_mm - self.pitch_mm / 2.0;
        let r = self.leg_hole_mm / 2.0;
        let s = self.leg_spacing_mm / 2.0;
        let pad = (self.leg_hole_mm + 0.8).min(self.pitch_mm - 2.0 * s);
        for (j, row) in self.pattern.iter().enumerate() {
            for (i, c) in row.chars().enumerate() {
                if c == '.' {
                    continue;
                }
                let at = Point::new(x0 + i as f64 * self.pitch_mm, y0 - j as f64 * self.pitch_mm);
                for (leg, dx) in [("anode", -s), ("cathode", s)] {
                    let q = Point::new(at.x + dx, at.y);
                    p.holes
                        .push((format!("led{c}_{leg}"), panel, Contour::circle(q, r)));
                    p.marks.push((
                        format!("pad{c}"),
                        Contour::rect(q.x - pad / 2.0, q.y - pad / 2.0, pad, pad),
                    ));
                }
                p.sites.push((format!("led{c}_r{j}c{i}"), panel, at));
            }
        }
        // Terminal pads along the bottom strip.
        let ty = -h + self.terminal_strip_mm / 2.0;
        let tw = (w - 4.0 * self.margin_mm) / 3.0;
        for (k, name) in ["a", "b", "V_LED"].iter().enumerate() {
            let cx = -w / 2.0 + self.margin_mm + tw / 2.0 + k as f64 * (tw + self.margin_mm);
            let th = self.terminal_strip_mm * 0.6;
            p.marks.push((
                format!("terminal_{name}"),
                Contour::rect(cx - tw / 2.0, ty - th / 2.0, tw, th),
            ));
            p.labels.push((name.to_string(), Point::new(cx, ty), 2.5));
        }
        p
    }
}
