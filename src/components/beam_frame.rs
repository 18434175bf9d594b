//! Bistable beam frame: the base plate, the two walls that clamp the beam,
//! and the beam strip with its clamp tabs.
//!
//! Flat layout (y-up, x along the actuators): the base is `span_mm` tall, so
//! the walls folded up from its top and bottom edges stand `span_mm` apart.
//! The beam strip hangs off wall 1's side edge through a root tab; the tab
//! folds back flat onto wall 1 (glue), the beam swings 90° into the span, and
//! its far tab is glued to wall 2. The strip is longer than the span by the
//! precompression, so it buckles into a cosine arch: the bistable beam.
//! Its centre C carries the actuators' common tie point.
//!
//! ```text
//!          wall 1  root  beam (flat_length_mm)   far tab
//!        +-------+----+----------------------+----+
//!        |       |tab |          C           |tab |
//!        +---+---+----+----------------------+----+
//!  +---------+---+--------------------------------------+
//!  |  left   |        base (span_mm tall)               | right
//!  +-----+---+---+--------------------------------------+
//!        | wall 2|
//!        +-------+
//! ```

use super::{check, BeamRole, Component, Context, Role};
use crate::error::Invalid;
use crate::compose::Part;
use crate::geom::Contour;
use crate::sheet::FaceRole;
use kurbo::Point;
use serde::{Deserialize, Serialize};

/// The site at the beam centre C, where the actuators meet.
pub const CENTRE_SITE: &str = "centre";

/// Parameters of the beam frame. Defaults: the reference prototype.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct BeamFrame {
    /// Clamp span: distance between the walls' inner faces, mm.
    pub span_mm: f64,
    /// Flat length of the beam between its two clamp folds, mm. Longer than
    /// the span by the precompression.
    pub flat_length_mm: f64,
    /// Beam strip width (its height once folded), mm.
    pub beam_width_mm: f64,
    /// Clearance between the beam and the base once folded, mm.
    pub beam_gap_mm: f64,
    /// Wall height, mm.
    pub wall_height_mm: f64,
    /// Wall width, mm.
    pub wall_width_mm: f64,
    /// Length of each clamp tab glued to a wall, mm.
    pub clamp_tab_mm: f64,
    /// Wall fold angle, degrees (90 = upright).
    pub wall_fold_deg: f64,
    /// Number of switches: 2 for an oscillator, 1 for a single switch.
    pub switches: u32,
    /// Length of the guide slot cut in the base under the folded beam
    /// centre, for a paddle or agitator hanging from the beam, mm (0: none).
    pub slot_length_mm: f64,
    /// Width of that guide slot, mm.
    pub slot_width_mm: f64,
    /// Width of the notch cut into the base's top edge under the flat beam,
    /// where a part hanging from the beam's bottom edge lies in the flat
    /// sheet, mm (0: none).
    pub notch_width_mm: f64,
    /// Depth of that notch from the top edge, mm.
    pub notch_depth_mm: f64,
}

impl Default for BeamFrame {
    fn default() -> Self {
        BeamFrame {
            span_mm: 40.0,
            flat_length_mm: 40.28,
            beam_width_mm: 10.0,
            beam_gap_mm: 2.0,
            wall_height_mm: 14.0,
            wall_width_mm: 16.0,
            clamp_tab_mm: 6.0,
            wall_fold_deg: 90.0,
            switches: 2,
            slot_length_mm: 0.0,
            slot_width_mm: 1.5,
            notch_width_mm: 0.0,
            notch_depth_mm: 0.0,
        }
    }
}

impl BeamFrame {
    /// Height of the beam centre above the base once folded, mm.
    #[must_use]
    pub fn centre_height_mm(&self) -> f64 {
        self.beam_gap_mm + self.beam_width_mm / 2.0
    }

    /// Base extent along x, mm: (left edge, right edge). The beam's plane
    /// is at x = -clamp_tab_mm; each contact sits one actuator length away.
    #[must_use]
    pub fn base_extent_mm(&self, ctx: &Context) -> (f64, f64) {
        let xb = -self.clamp_tab_mm;
        let right = xb + ctx.actuator_length_mm[0];
        let left = if self.switches == 2 {
            xb - ctx.actuator_length_mm[1]
        } else {
            xb - self.wall_width_mm / 2.0 - 10.0
        };
        (left, right)
    }
}

impl Component for BeamFrame {
    const KIND: &'static str = "beam-frame";

    fn validate(&self, ctx: &Context) -> Result<(), Invalid> {
        check("span_mm", self.span_mm, 10.0, 200.0, "mm")?;
        check(
            "flat_length_mm",
            self.flat_length_mm,
            self.span_mm,
            self.span_mm * 1.1,
            "mm (at least span_mm, at most 10 % longer)",
        )?;
        check("beam_width_mm", self.beam_width_mm, 2.0, 50.0, "mm")?;
        check("beam_gap_mm", self.beam_gap_mm, 0.5, 20.0, "mm")?;
        check(
            "wall_height_mm",
            self.wall_height_mm,
            self.beam_gap_mm + self.beam_width_mm + 1.0,
            100.0,
            "mm (beam_gap_mm + beam_width_mm + 1 at least)",
        )?;
        check(
            "clamp_tab_mm",
            self.clamp_tab_mm,
            2.0,
            self.wall_width_mm / 2.0,
            "mm (at most half the wall width)",
        )?;
        check("wall_width_mm", self.wall_width_mm, 4.0, 100.0, "mm")?;
        check("wall_fold_deg", self.wall_fold_deg, 45.0, 135.0, "degrees")?;
        if !(1..=2).contains(&self.switches) {
            return Err(Invalid::new("switches",
                format!("expected 1 or 2, found {}", self.switches),
            ));
        }
        check("slot_width_mm", self.slot_width_mm, 0.5, 10.0, "mm")?;
        check(
            "slot_length_mm",
            self.slot_length_mm,
            0.0,
            self.span_mm - 6.0,
            "mm (0 for none; 3 mm of base left at each end)",
        )?;
        if self.notch_width_mm != 0.0 {
            // The notch lies under the flat beam's centre, between wall 1
            // and the base's right edge.
            let cx = self.clamp_tab_mm + self.flat_length_mm / 2.0;
            let room =
                (cx - 2.0).min(self.clamp_tab_mm + ctx.actuator_length_mm[0] - cx - 2.0) * 2.0;
            check(
                "notch_width_mm",
                self.notch_width_mm,
                0.0,
                room.max(0.0),
                "mm (0 for none; clear of wall 1 and the base's right edge)",
            )?;
        }
        check(
            "notch_depth_mm",
            self.notch_depth_mm,
            0.0,
            self.span_mm * 0.8,
            "mm (at most 80 % of the span, so the base holds together)",
        )?;
        let min_len = self.wall_width_mm / 2.0 + 6.0;
        for (i, l) in ctx.actuator_length_mm.iter().enumerate() {
            if i < self.switches as usize && *l < min_len {
                return Err(Invalid::new("actuator",
                    format!(
                        "actuator {} is {l} mm; the frame needs at least {min_len} mm (half the wall width + 6 mm) to reach its contact",
                        i + 1
                    ),
                ));
            }
        }
        Ok(())
    }

    fn role(&self) -> Role {
        Role {
            beam: Some(BeamRole {
                flat_length_mm: self.flat_length_mm,
                width_mm: self.beam_width_mm,
                switches: self.switches,
                centre_height_mm: self.centre_height_mm(),
                centre_site: CENTRE_SITE,
            }),
            ..Role::default()
        }
    }

    fn build(&self, ctx: &Context) -> Part {
        let mut p = Part::default();
        let s2 = self.span_mm / 2.0;
        let (left, right) = self.base_extent_mm(ctx);
        let c = self.clamp_tab_mm;
        let ww = self.wall_width_mm;
        let wh = self.wall_height_mm;
        let y0 = s2 + self.beam_gap_mm;
        let y1 = y0 + self.beam_width_mm;
        let l0 = self.flat_length_mm;

        let base_outline = if self.notch_width_mm > 0.0 && self.notch_depth_mm > 0.0 {
            // Under the flat beam's centre, where a hanging part lies flat.
            let cx = c + l0 / 2.0;
            let (n0, n1, nd) = (
                cx - self.notch_width_mm / 2.0,
                cx + self.notch_width_mm / 2.0,
                s2 - self.notch_depth_mm,
            );
            Contour::polygon(&[
                Point::new(left, -s2),
                Point::new(right, -s2),
                Point::new(right, s2),
                Point::new(n1, s2),
                Point::new(n1, nd),
                Point::new(n0, nd),
                Point::new(n0, s2),
                Point::new(left, s2),
            ])
        } else {
            Contour::rect(left, -s2, right - left, self.span_mm)
        };
        let base = p.face("base", base_outline);
        if self.slot_length_mm > 0.0 {
            // Under the folded beam centre: the beam plane is x = -c.
            let h = self.slot_length_mm / 2.0 - self.slot_width_mm / 2.0;
            p.holes.push((
                "guide_slot".into(),
                base,
                Contour::slot(
                    Point::new(-c, -h.max(0.0)),
                    Point::new(-c, h.max(1e-3)),
                    self.slot_width_mm,
                ),
            ));
        }
        p.port("right", base, Point::new(right, -s2), Point::new(right, s2));
        p.port("left", base, Point::new(left, s2), Point::new(left, -s2));
        // Bottom edge either side of wall 2, for stabilizers and paddles.
        p.port(
            "bottom",
            base,
            Point::new(left, -s2),
            Point::new(right, -s2),
        );
        p.port("top", base, Point::new(right, s2), Point::new(left, s2));

        let wall1 = p.face("wall_1", Contour::rect(-ww, s2, ww, wh));
        p.fold(
            [base, wall1],
            Point::new(0.0, s2),
            Point::new(-ww, s2),
            self.wall_fold_deg,
        );
        let xw2 = -c - ww / 2.0;
        let wall2 = p.face("wall_2", Contour::rect(xw2, -s2 - wh, ww, wh));
        p.role(wall2, FaceRole::FarClampWall);
        p.fold(
            [base, wall2],
            Point::new(xw2, -s2),
            Point::new(xw2 + ww, -s2),
            self.wall_fold_deg,
        );

        let root = p.face("root_tab", Contour::rect(0.0, y0, c, y1 - y0));
        p.role(root, FaceRole::BeamRootTab);
        // Folds flat onto wall 1's inner face: glue it there.
        p.fold(
            [wall1, root],
            Point::new(0.0, y1),
            Point::new(0.0, y0),
            180.0,
        );
        let beam = p.face("beam", Contour::rect(c, y0, l0, y1 - y0));
        p.role(beam, FaceRole::Beam);
        // The beam's bottom edge (nearest the base once folded).
        p.port(
            "beam_bottom",
            beam,
            Point::new(c, y0),
            Point::new(c + l0, y0),
        );
        p.fold([root, beam], Point::new(c, y0), Point::new(c, y1), -90.0);
        let far = p.face("far_tab", Contour::rect(c + l0, y0, c, y1 - y0));
        p.fold(
            [beam, far],
            Point::new(c + l0, y0),
            Point::new(c + l0, y1),
            -90.0,
        );

        p.sites.push((
            CENTRE_SITE.into(),
            beam,
            Point::new(c + l0 / 2.0, (y0 + y1) / 2.0),
        ));
        // Glue zones where the tabs land once folded.
        p.marks
            .push(("glue".into(), Contour::rect(-c, y0, c, y1 - y0)));
        let yg = -s2 - self.beam_gap_mm - self.beam_width_mm;
        p.marks
            .push(("glue".into(), Contour::rect(-c, yg, c, self.beam_width_mm)));
        p
    }
}
