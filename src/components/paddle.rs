//! Paddle for the swimmer: an L-shaped blade hanging from the beam's bottom
//! edge through a flexible origami connector (two creased segments), guided
//! through a narrow slot in the base. Folded fences along the blade's edges
//! raise thrust.
//!
//! ```text
//!      +------+        <- hinge port: the beam's bottom edge
//!      | conn |  crease (hinge_deg)
//!      | conn |
//!   +--+------+--+
//!   |f |blade |f |    f: edge fences (fence_fold_deg)
//!   +--+------+--+  <- L fold (foot_fold_deg)
//!      | foot |
//!      +------+
//! ```

use super::{check, check_or_zero, Component, Context};
use crate::error::Invalid;
use crate::compose::Part;
use crate::geom::Contour;
use kurbo::Point;
use serde::{Deserialize, Serialize};

/// Parameters of the paddle. Defaults: sized for the swimmer.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Paddle {
    /// Connector width (passes through the guide slot), mm.
    pub connector_width_mm: f64,
    /// Length of each of the two connector segments, mm.
    pub connector_segment_mm: f64,
    /// Crease angle between the connector segments, degrees (its
    /// flexibility; 0 = flat living hinge).
    pub hinge_deg: f64,
    /// Blade width, mm.
    pub blade_width_mm: f64,
    /// Blade length (the vertical leg of the L), mm.
    pub blade_length_mm: f64,
    /// Foot length (the horizontal leg of the L), mm.
    pub foot_length_mm: f64,
    /// Fold angle of the L, degrees.
    pub foot_fold_deg: f64,
    /// Width of the fences along the blade's edges, mm (0: none).
    pub fence_mm: f64,
    /// Fence fold angle, degrees.
    pub fence_fold_deg: f64,
}

impl Default for Paddle {
    fn default() -> Self {
        Paddle {
            connector_width_mm: 6.0,
            connector_segment_mm: 4.0,
            hinge_deg: 0.0,
            blade_width_mm: 12.0,
            blade_length_mm: 12.0,
            foot_length_mm: 6.0,
            foot_fold_deg: 90.0,
            fence_mm: 3.0,
            fence_fold_deg: -90.0,
        }
    }
}

impl Paddle {
    /// Flat length from the hinge to the foot's end, mm.
    #[must_use]
    pub fn flat_length_mm(&self) -> f64 {
        2.0 * self.connector_segment_mm + self.blade_length_mm + self.foot_length_mm
    }

    /// Flat width including fences, mm.
    #[must_use]
    pub fn flat_width_mm(&self) -> f64 {
        self.blade_width_mm + 2.0 * self.fence_mm
    }
}

impl Component for Paddle {
    const KIND: &'static str = "paddle";

    fn validate(&self, _ctx: &Context) -> Result<(), Invalid> {
        check(
            "connector_width_mm",
            self.connector_width_mm,
            2.0,
            50.0,
            "mm",
        )?;
        check(
            "connector_segment_mm",
            self.connector_segment_mm,
            2.0,
            50.0,
            "mm",
        )?;
        check("hinge_deg", self.hinge_deg, -90.0, 90.0, "degrees")?;
        check(
            "blade_width_mm",
            self.blade_width_mm,
            self.connector_width_mm,
            100.0,
            "mm (at least the connector width)",
        )?;
        check("blade_length_mm", self.blade_length_mm, 3.0, 100.0, "mm")?;
        check_or_zero("foot_length_mm", self.foot_length_mm, 0.5, 100.0, "mm")?;
        super::check_angle("foot_fold_deg", self.foot_fold_deg)?;
        check_or_zero("fence_mm", self.fence_mm, 0.5, 20.0, "mm")?;
        super::check_angle("fence_fold_deg", self.fence_fold_deg)?;
        Ok(())
    }

    fn build(&self, _ctx: &Context) -> Part {
        let mut p = Part::default();
        let (cw, cs) = (self.connector_width_mm, self.connector_segment_mm);
        let c1 = super::hinge_face(&mut p, "connector_1", cw, cs);
        let c2 = p.face("connector_2", Contour::rect(-cw / 2.0, -2.0 * cs, cw, cs));
        p.fold(
            [c1, c2],
            Point::new(-cw / 2.0, -cs),
            Point::new(cw / 2.0, -cs),
            self.hinge_deg,
        );
        let bw = self.blade_width_mm;
        let y_top = -2.0 * cs;
        let y_bot = y_top - self.blade_length_mm;
        let blade = p.face(
            "blade",
            Contour::rect(-bw / 2.0, y_bot, bw, self.blade_length_mm),
        );
        p.fold(
            [c2, blade],
            Point::new(-cw / 2.0, y_top),
            Point::new(cw / 2.0, y_top),
            0.0,
        );
        if self.foot_length_mm > 0.0 {
            let foot = p.face(
                "foot",
                Contour::rect(
                    -bw / 2.0,
                    y_bot - self.foot_length_mm,
                    bw,
                    self.foot_length_mm,
                ),
            );
            p.fold(
                [blade, foot],
                Point::new(-bw / 2.0, y_bot),
                Point::new(bw / 2.0, y_bot),
                self.foot_fold_deg,
            );
        }
        if self.fence_mm > 0.0 {
            let f = self.fence_mm;
            let l = p.face(
                "fence_left",
                Contour::rect(-bw / 2.0 - f, y_bot, f, self.blade_length_mm),
            );
            p.fold(
                [blade, l],
                Point::new(-bw / 2.0, y_top),
                Point::new(-bw / 2.0, y_bot),
                self.fence_fold_deg,
            );
            let r = p.face(
                "fence_right",
                Contour::rect(bw / 2.0, y_bot, f, self.blade_length_mm),
            );
            p.fold(
                [blade, r],
                Point::new(bw / 2.0, y_bot),
                Point::new(bw / 2.0, y_top),
                self.fence_fold_deg,
            );
        }
        p
    }
}
