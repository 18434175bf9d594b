//! Agitator for the stirrer: a blade hanging from the beam's bottom edge
//! through a connector and the base's guide slot, dragged back and forth by
//! the beam. Rows of holes in the blade shear the fluid as it moves.
//!
//! ```text
//!      +----+      <- hinge port: the beam's bottom edge
//!      |conn|
//!   +--+----+--+
//!   | o  o  o  |   blade with mixing holes
//!   | o  o  o  |
//!   +----------+
//! ```

use super::{check, check_or_zero, Component, Context};
use crate::error::Invalid;
use crate::compose::Part;
use crate::geom::Contour;
use kurbo::Point;
use serde::{Deserialize, Serialize};

/// Parameters of the agitator. Defaults: sized for the stirrer.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Agitator {
    /// Connector width (passes through the guide slot), mm.
    pub connector_width_mm: f64,
    /// Connector length, mm.
    pub connector_mm: f64,
    /// Blade width, mm.
    pub blade_width_mm: f64,
    /// Blade length, mm.
    pub blade_length_mm: f64,
    /// Mixing hole diameter, mm (0: no holes).
    pub hole_mm: f64,
    /// Hole pitch, mm.
    pub hole_pitch_mm: f64,
}

impl Default for Agitator {
    fn default() -> Self {
        Agitator {
            connector_width_mm: 6.0,
            connector_mm: 6.0,
            blade_width_mm: 18.0,
            blade_length_mm: 16.0,
            hole_mm: 2.5,
            hole_pitch_mm: 5.0,
        }
    }
}

impl Component for Agitator {
    const KIND: &'static str = "agitator";

    fn validate(&self, _ctx: &Context) -> Result<(), Invalid> {
        check(
            "connector_width_mm",
            self.connector_width_mm,
            2.0,
            50.0,
            "mm",
        )?;
        check("connector_mm", self.connector_mm, 2.0, 50.0, "mm")?;
        check(
            "blade_width_mm",
            self.blade_width_mm,
            self.connector_width_mm,
            100.0,
            "mm (at least the connector width)",
        )?;
        check("blade_length_mm", self.blade_length_mm, 4.0, 100.0, "mm")?;
        check("hole_pitch_mm", self.hole_pitch_mm, 1.0, 50.0, "mm")?;
        check_or_zero(
            "hole_mm",
            self.hole_mm,
            0.5,
            self.hole_pitch_mm - 1.0,
            "mm (1 mm of film between holes)",
        )?;
        Ok(())
    }

    fn build(&self, _ctx: &Context) -> Part {
        let mut p = Part::default();
        let (cw, cl) = (self.connector_width_mm, self.connector_mm);
        let conn = super::hinge_face(&mut p, "connector", cw, cl);
        let (bw, bl) = (self.blade_width_mm, self.blade_length_mm);
        let blade = p.face("blade", Contour::rect(-bw / 2.0, -cl - bl, bw, bl));
        p.fold(
            [conn, blade],
            Point::new(-cw / 2.0, -cl),
            Point::new(cw / 2.0, -cl),
            0.0,
        );
        if self.hole_mm > 0.0 {
            let pitch = self.hole_pitch_mm;
            let margin = self.hole_mm / 2.0 + 1.0;
            let nx = ((bw - 2.0 * margin) / pitch).floor() as i32 + 1;
            let ny = ((bl - 2.0 * margin) / pitch).floor() as i32 + 1;
            let x0 = -(nx - 1) as f64 * pitch / 2.0;
            let y0 = -cl - bl / 2.0 - (ny - 1) as f64 * pitch / 2.0;
            for j in 0..ny.max(0) {
                for i in 0..nx.max(0) {
                    let c = Point::new(x0 + i as f64 * pitch, y0 + j as f64 * pitch);
                    p.holes.push((
                        "mixing".into(),
                        blade,
                        Contour::circle(c, self.hole_mm / 2.0),
                    ));
                }
            }
        }
        p
    }
}
