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

use super::{check, Component, Context, Structure};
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
    /// Depth of the post's closed box tube toward the beam, mm (0: a single
    /// film plate on a crease, which fails the mechanics check). The
    /// actuator passes through both the front and the back of the box.
    pub box_depth_mm: f64,
    /// Glued film layers of the post's front face (1 to 3): the flap
    /// presses on it between the box's sides.
    pub front_layers: u32,
    /// Which side edge of the post (seen in the flat, hinge at the bottom)
    /// the laminations and box are laid out from. Default: `right` for
    /// switch 1 and `left` for switch 2, so both boxes lie on the same
    /// side of the sheet and the two contacts mirror each other.
    pub box_side: Option<BoxSide>,
    /// Side of the film the contact's copper goes on: `auto` (the side on
    /// which the two pads meet, found from the folded state), `top` or
    /// `back` (checked against it).
    pub pad_side: PadSide,
}

/// Side of the film a contact's copper goes on.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum PadSide {
    /// The side on which the pads meet once folded.
    #[default]
    Auto,
    /// The top (marked) side.
    Top,
    /// The back side.
    Back,
}

/// A side of a post in the flat.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum BoxSide {
    /// The post's left edge.
    #[default]
    Left,
    /// The post's right edge.
    Right,
}

impl Default for BiasedContact {
    fn default() -> Self {
        BiasedContact {
            post_height_mm: 14.0,
            post_width_mm: 12.0,
            flap_length_mm: 12.0,
            flap_width_mm: 10.0,
            corner_radius_mm: 2.0,
            bias_deg: 30.0,
            pass_hole_mm: 2.0,
            pad_mm: 6.0,
            switch: 1,
            box_depth_mm: 6.0,
            front_layers: 2,
            box_side: None,
            pad_side: PadSide::Auto,
        }
    }
}

impl BiasedContact {
    /// The side the box is laid out from, defaults applied.
    #[must_use]
    pub fn side(&self) -> BoxSide {
        self.box_side.unwrap_or(if self.switch == 1 {
            BoxSide::Right
        } else {
            BoxSide::Left
        })
    }

    /// The post as the mechanics check sees it.
    #[must_use]
    pub fn post_structure(&self) -> crate::mechanics::PostStructure {
        crate::mechanics::PostStructure {
            width_mm: self.post_width_mm,
            box_depth_mm: self.box_depth_mm.max(0.0),
            front_layers: self.front_layers,
            pad_mm: self.pad_mm,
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
        if self.box_depth_mm != 0.0 {
            check(
                "box_depth_mm",
                self.box_depth_mm,
                2.0,
                30.0,
                "mm (0 for a single plate, else at least 2)",
            )?;
        }
        if !(1..=3).contains(&self.front_layers) {
            return Err(Invalid::new("front_layers",
                format!("expected 1, 2 or 3, found {}", self.front_layers),
            ));
        }
        if !(1..=2).contains(&self.switch) {
            return Err(Invalid::new("switch",
                format!("expected 1 or 2, found {}", self.switch),
            ));
        }
        Ok(())
    }

    fn structure(&self, _ctx: &Context) -> Structure {
        Structure::Post(self.post_structure())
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
        let rp = self.pass_hole_mm / 2.0;
        p.holes
            .push(("pass".into(), post, Contour::circle(pass, rp)));
        // Laminations fold one under the other from the post's side edge
        // (toward the beam side), then the box: side, back, side, lock.
        let dir = match self.side() {
            BoxSide::Left => -1.0,
            BoxSide::Right => 1.0,
        };
        let mut prev = post;
        let mut x = dir * pw / 2.0;
        let panel = |p: &mut Part, prev: usize, x: f64, name: &str, w: f64, ang: f64| {
            let x1 = x + dir * w;
            let f = p.face(name, Contour::rect(x.min(x1), 0.0, w, ph));
            p.fold([prev, f], Point::new(x, 0.0), Point::new(x, ph), ang);
            (f, x1)
        };
        for k in 1..self.front_layers {
            let (f, x1) = panel(&mut p, prev, x, &format!("front_{k}"), pw, 180.0);
            p.holes.push((
                "pass".into(),
                f,
                Contour::circle(Point::new((x + x1) / 2.0, z), rp),
            ));
            prev = f;
            x = x1;
        }
        if self.box_depth_mm > 0.0 {
            let d = self.box_depth_mm;
            let lock = crate::components::tube::LOCK_TAB_MM;
            // Toward the beam: away from the flap, which folds over the
            // post's outer side; each lamination turns the film over.
            let ang = if (self.front_layers - 1).is_multiple_of(2) {
                90.0
            } else {
                -90.0
            };
            for (name, w) in [("side_a", d), ("back", pw), ("side_b", d), ("lock", lock)] {
                let (f, x1) = panel(&mut p, prev, x, name, w, ang);
                if name == "back" {
                    p.holes.push((
                        "pass".into(),
                        f,
                        Contour::circle(Point::new((x + x1) / 2.0, z), rp),
                    ));
                }
                prev = f;
                x = x1;
            }
        }
        // Mirror of the pass hole about the hinge: where the flap meets it.
        let tie = Point::new(0.0, 2.0 * ph - z);
        p.sites.push(("tie".into(), flap, tie));
        self.conductors(&mut p, [post, flap], z, tie.y);
        // Switch number in the free corner above the pad (centre of its box).
        let h = self.pad_mm / 2.0;
        let corner = (pw - self.pad_mm) / 4.0;
        p.labels.push((
            format!("{}", self.switch),
            Point::new(pw / 2.0 - corner, (z + h + ph) / 2.0),
            2.0,
        ));
        p
    }
}

impl BiasedContact {
    /// The contact's copper: the post's pad (GND, bare round the pass hole
    /// so the actuator through it never touches ground), the flap's pad
    /// round the tie (the actuator's end: `switch N out`), a terminal for
    /// each at the post's foot and the routes to them. The flap's route
    /// crosses the living hinge beside the pad; the post's runs down the
    /// other side strip.
    fn conductors(&self, p: &mut Part, [post, flap]: [usize; 2], z: f64, tie_y: f64) {
        use crate::sheet::conductor::{pad, route, Side, ROUTE_WIDTH_MM};
        let side = match self.pad_side {
            PadSide::Auto => Side::Contact,
            PadSide::Top => Side::Top,
            PadSide::Back => Side::Back,
        };
        let (pw, ph, h) = (self.post_width_mm, self.post_height_mm, self.pad_mm / 2.0);
        let out = format!("switch {} out", self.switch);
        let c = &mut p.conductors;
        let sq = |x: f64, y: f64, s: f64| Contour::rect(x - s / 2.0, y - s / 2.0, s, s);
        let mut gnd = pad("post_pad", "GND", post, sq(0.0, z, self.pad_mm), side);
        let keep = self.pass_hole_mm / 2.0 + crate::sheet::conductor::PASS_CUTOUT_MM;
        gnd.cutouts.push(Contour::circle(Point::new(0.0, z), keep));
        gnd.closes = Some(self.switch);
        c.pads.push(gnd);
        let mut fp = pad("flap_pad", &out, flap, sq(0.0, tie_y, self.pad_mm), side);
        fp.closes = Some(self.switch);
        c.pads.push(fp);
        // Terminals in the side strips at the post's foot.
        let t = (pw / 2.0 - h - 0.75).min(2.5);
        let (xl, xr) = (-(pw / 2.0 + h) / 2.0, (pw / 2.0 + h) / 2.0);
        let ty = 0.5 + t / 2.0;
        for (net, x) in [(out.as_str(), xl), ("GND", xr)] {
            let mut term = pad(net, net, post, sq(x, ty, t), side);
            term.terminal = true;
            c.pads.push(term);
        }
        let ym = (z + h + ph) / 2.0;
        let w = ROUTE_WIDTH_MM;
        let pt = Point::new;
        c.routes.push(route(
            &out,
            &[pt(-h / 2.0, tie_y - h + 0.5), pt(-h / 2.0, ym), pt(xl, ym), pt(xl, ty)],
            side,
            w,
        ));
        let y0 = z - h + 0.4;
        c.routes.push(route(
            "GND",
            &[pt(h - 0.4, y0), pt(xr, y0), pt(xr, ty)],
            side,
            w,
        ));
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
