//! Stabilizer for the swimmer: a vertical fin folded down from a base edge
//! into the water (balance against roll, heading) and a horizontal bumper
//! folded out from the fin's end (keeps the swimmer off side walls).
//!
//! ```text
//!   +--------------+  <- hinge port: joins a base edge (the join's fold)
//!   |     fin      |
//!   +--------------+  <- bumper fold (bumper_fold_deg)
//!   |    bumper    |
//!   +--------------+
//! ```

use super::{check, Component, Context};
use crate::error::Invalid;
use crate::compose::Part;
use crate::geom::Contour;
use kurbo::Point;
use serde::{Deserialize, Serialize};

/// Parameters of a stabilizer. Defaults: sized for the swimmer.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Stabilizer {
    /// Width along the base edge, mm.
    pub width_mm: f64,
    /// Fin depth below the base, mm.
    pub fin_mm: f64,
    /// Bumper width, mm (0: none).
    pub bumper_mm: f64,
    /// Bumper fold angle relative to the fin, degrees.
    pub bumper_fold_deg: f64,
}

impl Default for Stabilizer {
    fn default() -> Self {
        Stabilizer {
            width_mm: 16.0,
            fin_mm: 10.0,
            bumper_mm: 6.0,
            bumper_fold_deg: 90.0,
        }
    }
}

impl Component for Stabilizer {
    const KIND: &'static str = "stabilizer";

    fn validate(&self, _ctx: &Context) -> Result<(), Invalid> {
        check("width_mm", self.width_mm, 4.0, 200.0, "mm")?;
        check("fin_mm", self.fin_mm, 2.0, 100.0, "mm")?;
        check("bumper_mm", self.bumper_mm, 0.0, 100.0, "mm")?;
        super::check_angle("bumper_fold_deg", self.bumper_fold_deg)?;
        Ok(())
    }

    fn build(&self, _ctx: &Context) -> Part {
        let mut p = Part::default();
        let w = self.width_mm;
        let fin = super::hinge_face(&mut p, "fin", w, self.fin_mm);
        if self.bumper_mm > 0.0 {
            let y = -self.fin_mm;
            let b = p.face(
                "bumper",
                Contour::rect(-w / 2.0, y - self.bumper_mm, w, self.bumper_mm),
            );
            p.fold(
                [fin, b],
                Point::new(-w / 2.0, y),
                Point::new(w / 2.0, y),
                self.bumper_fold_deg,
            );
        }
        p
    }
}
