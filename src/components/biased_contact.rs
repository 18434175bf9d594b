//! Biased contact: a post folded up from the base edge and a flap hinged on
//! the post's top edge (the living hinge). Creased to `180 - bias_deg`, the
//! flap springs open by `bias_deg`; the taut actuator, which runs from the
//! beam centre through the post's pass hole to the flap's tie hole, pulls it
//! shut against the post. Conductive tape on the two pad zones closes the
//! circuit; the terminal zone takes the ground lead.
//!
//! ```text
//!        .--------.   flap (tie hole at the actuator height, mirrored)
//!        |   o    |
//!     +--+--------+--+  <- living hinge (mountain, 180 - bias)
//!     |   [  o  ]    |  post with pass hole and pad zone
//!     |            [T]  terminal zone
//!     +--------------+  <- hinge port: joins the base edge (valley 90)
//! ```

use super::{check, Component, Context};
use crate::error::Invalid;
use crate::compose::Part;
use crate::geom::{Contour, Vertex};
use kurbo::Point;
use serde::{Deserialize, Serialize};

/// Parameters of a biased contact. Defaults: the reference prototype.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct BiasedContact {
    /// Post height above the base, mm.
    pub post_height_mm: f64,
    /// Post width, mm.
    pub post_width_mm: f64,
    /// Flap length from the hinge, mm.
    pub flap_length_mm: f64,
    /// Flap width, mm.
    pub flap_width_mm: f64,
    /// Radius of the flap's free corners, mm.
    pub corner_radius_mm: f64,
    /// Opening angle of the unloaded flap (its spring bias), degrees.
    pub bias_deg: f64,
    /// Diameter of the post's pass hole for the actuator, mm.
    pub pass_hole_mm: f64,
    /// Side of the square conductive pad zones, mm.
    pub pad_mm: f64,
    /// Switch number engraved on the post (1 or 2).
    pub switch: u32,
}

impl Default for BiasedContact {
    fn default() -> Self {
        BiasedContact {
            post_height_mm: 14.0,
            post_width_mm: 14.0,
            flap_length_mm: 12.0,
            flap_width_mm: 10.0,
            corner_radius_mm: 2.0,
            bias_deg: 30.0,
            pass_hole_mm: 2.0,
            pad_mm: 6.0,
            switch: 1,
        }
    }
}

impl Component for BiasedContact {
    const KIND: &'static str = "biased-contact";

    fn validate(&self, ctx: &Context) -> Result<(), Invalid> {
        let z = ctx.actuator_height_mm;
        let h = self.pad_mm / 2.0;
        check("pad_mm", self.pad_mm, 2.0, 50.0, "mm")?;
        check(
            "pass_hole_mm",
            self.pass_hole_mm,
            0.5,
            self.pad_mm - 1.0,
            "mm (below pad_mm - 1)",
        )?;
        check(
            "post_width_mm",
            self.post_width_mm,
            self.pad_mm + 2.0,
            100.0,
            "mm (pad_mm + 2 at least)",
        )?;
        check(
            "flap_width_mm",
            self.flap_width_mm,
            self.pad_mm,
            self.post_width_mm,
            "mm (from pad_mm to post_width_mm)",
        )?;
        check(
            "flap_length_mm",
            self.flap_length_mm,
            self.pad_mm + 1.0,
            100.0,
            "mm (pad_mm + 1 at least)",
        )?;
        // The flap, folded down over the post, must reach the actuator
        // height with room for its pad; the post must clear the pad.
        check(
            "post_height_mm",
            self.post_height_mm,
            z + h + 1.0,
            z + self.flap_length_mm - h,
            "mm (clears the pad above the actuator height; the flap must reach back down to it)",
        )?;
        check(
            "flap_length_mm",
            self.flap_length_mm,
            self.post_height_mm - z + h,
            self.post_height_mm,
            "mm (no longer than the post, so it does not touch the base)",
        )?;
        check(
            "corner_radius_mm",
            self.corner_radius_mm,
            0.0,
            self.flap_width_mm / 2.0 - 0.5,
            "mm",
        )?;
        // A corner arc shorter than the output grid cannot be drawn: 0 (square)
        // or at least 0.05 mm.
        if self.corner_radius_mm > 0.0 && self.corner_radius_mm < 0.05 {
            return Err(Invalid::new(
                "corner_radius_mm",
                format!(
                    "expected 0 (square) or at least 0.05 mm, found {}",
                    self.corner_radius_mm
                ),
            ));
        }
        check("bias_deg", self.bias_deg, 5.0, 90.0, "degrees")?;
        if !(1..=2).contains(&self.switch) {
            return Err(Invalid::new("switch",
                format!("expected 1 or 2, found {}", self.switch),
            ));
        }
        Ok(())
    }

    fn build(&self, ctx: &Context) -> Part {
        let mut p = Part::default();
        let (pw, ph) = (self.post_width_mm, self.post_height_mm);
        let (fw, fl) = (self.flap_width_mm, self.flap_length_mm);
        let z = ctx.actuator_height_mm;
        let post = p.face("post", Contour::rect(-pw / 2.0, 0.0, pw, ph));
        p.port(
            "hinge",
            post,
            Point::new(-pw / 2.0, 0.0),
            Point::new(pw / 2.0, 0.0),
        );
        let flap = p.face("flap", rounded_flap(fw, ph, fl, self.corner_radius_mm));
        p.fold(
            [post, flap],
            Point::new(fw / 2.0, ph),
            Point::new(-fw / 2.0, ph),
            -180.0,
        );

        let pass = Point::new(0.0, z);
        p.holes.push((
            "pass".into(),
            post,
            Contour::circle(pass, self.pass_hole_mm / 2.0),
        ));
        // Mirror of the pass hole about the hinge: where the flap meets it.
        let tie = Point::new(0.0, 2.0 * ph - z);
        p.sites.push(("tie".into(), flap, tie));
        let h = self.pad_mm / 2.0;
        p.marks
            .push(("pad".into(), Contour::rect(-h, z - h, 2.0 * h, 2.0 * h)));
        p.marks
            .push(("pad".into(), Contour::rect(-h, tie.y - h, 2.0 * h, 2.0 * h)));
        let t = (pw - self.pad_mm) / 2.0 - 1.0;
        if t >= 1.5 {
            p.marks.push((
                "terminal".into(),
                Contour::rect(pw / 2.0 - 0.5 - t, 1.0, t, t),
            ));
        }
        // Switch number in the free corner above the pad (centre of its box).
        let corner = (pw - self.pad_mm) / 4.0;
        p.labels.push((
            format!("{}", self.switch),
            Point::new(-pw / 2.0 + corner, (z + h + ph) / 2.0),
            2.0,
        ));
        p
    }
}

/// Flap outline above the hinge line y = `y0`, with rounded free corners.
fn rounded_flap(w: f64, y0: f64, len: f64, r: f64) -> Contour {
    let (x0, x1, y1) = (-w / 2.0, w / 2.0, y0 + len);
    if r <= 0.0 {
        return Contour::rect(x0, y0, w, len);
    }
    // A quarter circle has bulge tan(90°/4).
    let q = (std::f64::consts::PI / 8.0).tan();
    let v = |x, y, bulge| Vertex {
        p: Point::new(x, y),
        bulge,
    };
    Contour {
        vertices: vec![
            v(x0, y0, 0.0),
            v(x1, y0, 0.0),
            v(x1, y1 - r, q),
            v(x1 - r, y1, 0.0),
            v(x0 + r, y1, q),
            v(x0, y1 - r, 0.0),
        ],
    }
}
