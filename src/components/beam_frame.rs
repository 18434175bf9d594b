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

use super::biased_contact::BoxSide;
use super::tube::{box_chain, LOCK_TAB_MM};
use super::{check, check_or_zero, BeamRole, Component, Context, Role, Structure};
use crate::error::Invalid;
use crate::compose::Part;
use crate::geom::Contour;
use crate::sheet::FaceRole;
use kurbo::Point;
use serde::{Deserialize, Serialize};

/// The site at the beam centre C, where the actuators meet.
pub const CENTRE_SITE: &str = "centre";
/// The site at the root clamp, mid-width of the strip.
pub const CLAMP_ROOT_SITE: &str = "clamp_root";
/// A site further along the beam axis from the root clamp.
pub const CLAMP_ALONG_SITE: &str = "clamp_along";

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
    /// Depth of each wall's closed box tube, outside the span, mm. The
    /// beam's ends are glued on the boxes' sides. 0 turns the boxes off:
    /// single-plate walls and creased beam ends (they fail the mechanics
    /// check).
    pub wall_box_depth_mm: f64,
    /// Whether a tie joins the wall tops over the span, closing the frame
    /// so the base carries no bending (false fails the mechanics check).
    pub top_tie: bool,
    /// Width of the tongue at each end of the base that a contact post
    /// folds up from, mm: equal to the post width, so the post's box
    /// stands on the tongue and its panels clear the base in the flat.
    pub tongue_width_mm: f64,
    /// Length of those tongues, mm (0: the contacts join the plain edge).
    pub tongue_length_mm: f64,
    /// Which side of wall 2 (in the flat) its box is laid out from:
    /// `right` leaves the base's bottom edge free left of wall 2, `left`
    /// leaves it free right of wall 2.
    pub wall_2_box_side: BoxSide,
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
            wall_box_depth_mm: 6.0,
            top_tie: true,
            tongue_width_mm: 12.0,
            tongue_length_mm: 8.0,
            wall_2_box_side: BoxSide::Right,
        }
    }
}

impl BeamFrame {
    /// Height of the beam centre above the base once folded, mm.
    #[must_use]
    pub fn centre_height_mm(&self) -> f64 {
        self.beam_gap_mm + self.beam_width_mm / 2.0
    }

    /// Base outline: the rectangle between `left` and `right`, with the
    /// notch under the flat beam centre `cx` and the contact tongues.
    fn base_outline(&self, left: f64, right: f64, cx: f64) -> Contour {
        let s2 = self.span_mm / 2.0;
        let mut pts = Vec::new();
        let (e, tw) = (self.tongue_length_mm, self.tongue_width_mm / 2.0);
        let tongues = e > 0.0;
        let two = self.switches == 2;
        if tongues && two {
            pts.extend([Point::new(left + e, -s2), Point::new(right - e, -s2)]);
        } else if tongues {
            pts.extend([Point::new(left, -s2), Point::new(right - e, -s2)]);
        } else {
            pts.extend([Point::new(left, -s2), Point::new(right, -s2)]);
        }
        if tongues {
            pts.extend([
                Point::new(right - e, -tw),
                Point::new(right, -tw),
                Point::new(right, tw),
                Point::new(right - e, tw),
                Point::new(right - e, s2),
            ]);
        } else {
            pts.push(Point::new(right, s2));
        }
        if self.notch_width_mm > 0.0 && self.notch_depth_mm > 0.0 {
            // Under the flat beam's centre, where a hanging part lies flat.
            let (n0, n1, nd) = (
                cx - self.notch_width_mm / 2.0,
                cx + self.notch_width_mm / 2.0,
                s2 - self.notch_depth_mm,
            );
            pts.extend([
                Point::new(n1, s2),
                Point::new(n1, nd),
                Point::new(n0, nd),
                Point::new(n0, s2),
            ]);
        }
        if tongues && two {
            pts.extend([
                Point::new(left + e, s2),
                Point::new(left + e, tw),
                Point::new(left, tw),
                Point::new(left, -tw),
                Point::new(left + e, -tw),
            ]);
        } else {
            pts.push(Point::new(left, s2));
        }
        Contour::polygon(&pts)
    }

    /// Box depth in use, mm (0: no boxes).
    fn box_depth(&self) -> f64 {
        self.wall_box_depth_mm.max(0.0)
    }

    /// Length of the root tab and of the beam's lap over it, mm: the box
    /// depth, or the clamp tab without boxes.
    fn root_lap_mm(&self) -> f64 {
        if self.box_depth() > 0.0 {
            self.box_depth()
        } else {
            self.clamp_tab_mm
        }
    }

    /// Base extent along x, mm: (left edge, right edge). The beam's plane
    /// is x = 0; each contact's tie sits one tied actuator length from the
    /// beam centre in the rest state that pulls it taut (the arch bowed
    /// away from that contact by the rise), so the actuator is tied
    /// without preload.
    #[must_use]
    pub fn base_extent_mm(&self, ctx: &Context) -> (f64, f64) {
        let h = ctx.rest_rise_mm;
        let right = ctx.actuator_length_mm[0] - h;
        let left = if self.switches == 2 {
            -(ctx.actuator_length_mm[1] - h)
        } else {
            -self.wall_width_mm - self.box_depth().max(4.0) - 6.0
        };
        (left, right)
    }

    /// The clamp line on the beam face (flat, part frame, mm): the root
    /// clamp point at mid-width and a point one flat length along it. The
    /// build reads them back as sites, wherever the part lies.
    fn clamp_points(&self) -> (Point, Point) {
        let y = self.span_mm / 2.0 + self.beam_gap_mm + self.beam_width_mm / 2.0;
        let x = 2.0 * self.root_lap_mm();
        (Point::new(x, y), Point::new(x + self.flat_length_mm, y))
    }

    /// The frame as the mechanics check sees it. `base_width_mm` is the
    /// base's extent across the beam axis.
    #[must_use]
    pub fn frame_structure(&self, base_width_mm: f64) -> crate::mechanics::FrameStructure {
        let d = self.box_depth();
        crate::mechanics::FrameStructure {
            wall_width_mm: self.wall_width_mm,
            wall_height_mm: self.wall_height_mm,
            wall_box_depth_mm: d,
            tie_width_mm: if self.top_tie {
                self.wall_width_mm
            } else {
                0.0
            },
            base_width_mm,
            clamp: if d > 0.0 {
                crate::mechanics::ClampKind::LaminatedOnBox {
                    length_mm: self.clamp_tab_mm.min(d),
                }
            } else {
                crate::mechanics::ClampKind::Crease
            },
        }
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
            "wall_box_depth_mm",
            self.wall_box_depth_mm,
            0.0,
            30.0,
            "mm (0 for single-plate walls)",
        )?;
        if self.wall_box_depth_mm > 0.0 {
            check(
                "wall_box_depth_mm",
                self.wall_box_depth_mm,
                2.0,
                30.0,
                "mm (0 for single-plate walls, else at least 2)",
            )?;
            check(
                "clamp_tab_mm",
                self.clamp_tab_mm,
                2.0,
                self.wall_box_depth_mm,
                "mm (glued on the wall box's side: at most wall_box_depth_mm)",
            )?;
        } else {
            check(
                "clamp_tab_mm",
                self.clamp_tab_mm,
                2.0,
                self.wall_width_mm / 2.0,
                "mm (at most half the wall width)",
            )?;
        }
        check("wall_width_mm", self.wall_width_mm, 4.0, 100.0, "mm")?;
        check("wall_fold_deg", self.wall_fold_deg, 45.0, 135.0, "degrees")?;
        if !(1..=2).contains(&self.switches) {
            return Err(Invalid::new("switches",
                format!("expected 1 or 2, found {}", self.switches),
            ));
        }
        check(
            "tongue_width_mm",
            self.tongue_width_mm,
            2.0,
            self.span_mm - 2.0,
            "mm (at least 2, and 1 mm of base left beside it on each side)",
        )?;
        check_or_zero("tongue_length_mm", self.tongue_length_mm, 1.0, 50.0, "mm")?;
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
            let cx = 2.0 * self.root_lap_mm() + self.flat_length_mm / 2.0;
            let (_, right) = self.base_extent_mm(ctx);
            let room = (cx - 2.0).min(right - cx - 2.0) * 2.0;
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
        // Each contact's tie must sit beyond what lies along its end of
        // the base: its tongue, wall 2's box on that side, wall 1 (left).
        let h = ctx.rest_rise_mm;
        let e = self.tongue_length_mm.max(0.0);
        let d = self.box_depth();
        let chain = if d > 0.0 {
            2.0 * d + self.wall_width_mm + LOCK_TAB_MM
        } else {
            0.0
        };
        let right_min = (e + 1.0).max(match self.wall_2_box_side {
            BoxSide::Right => chain + 1.0,
            BoxSide::Left => 0.0,
        }) + h;
        let left_min = (self.wall_width_mm + e + 1.0).max(match self.wall_2_box_side {
            BoxSide::Left => self.wall_width_mm + chain + 1.0,
            BoxSide::Right => 0.0,
        }) + h;
        for (i, l) in ctx.actuator_length_mm.iter().enumerate() {
            let min_len = if i == 0 { right_min } else { left_min };
            if i < self.switches as usize && *l < min_len {
                return Err(Invalid::new("actuator",
                    format!(
                        "actuator {} is {l} mm; the frame needs at least {min_len:.2} mm (its tongue, wall and wall box on that side plus the arch rise) to reach its contact",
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
                clamp_sites: [CLAMP_ROOT_SITE, CLAMP_ALONG_SITE],
                span_mm: self.span_mm,
            }),
            ..Role::default()
        }
    }

    fn structure(&self, ctx: &Context) -> Structure {
        let (left, right) = self.base_extent_mm(ctx);
        Structure::Frame(self.frame_structure(right - left))
    }

    fn build(&self, ctx: &Context) -> Part {
        let mut p = Part::default();
        let s2 = self.span_mm / 2.0;
        let (left, right) = self.base_extent_mm(ctx);
        let c = self.clamp_tab_mm;
        let d = self.box_depth();
        let ww = self.wall_width_mm;
        let wh = self.wall_height_mm;
        let y0 = s2 + self.beam_gap_mm;
        let y1 = y0 + self.beam_width_mm;
        let l0 = self.flat_length_mm;
        let r = self.root_lap_mm();
        // Flat x of the root clamp (where the free beam begins).
        let xc = r + r;

        let base_outline = self.base_outline(left, right, xc + l0 / 2.0);
        let base = p.face("base", base_outline);
        if self.slot_length_mm > 0.0 {
            // Under the folded beam centre: the beam plane is x = 0.
            let h = self.slot_length_mm / 2.0 - self.slot_width_mm / 2.0;
            p.holes.push((
                "guide_slot".into(),
                base,
                Contour::slot(
                    Point::new(0.0, -h.max(0.0)),
                    Point::new(0.0, h.max(1e-3)),
                    self.slot_width_mm,
                ),
            ));
        }
        // The contacts join at the tongues' ends (the whole edge without
        // tongues).
        let tw = if self.tongue_length_mm > 0.0 {
            self.tongue_width_mm / 2.0
        } else {
            s2
        };
        p.port("right", base, Point::new(right, -tw), Point::new(right, tw));
        p.port("left", base, Point::new(left, tw), Point::new(left, -tw));
        if self.tongue_length_mm > 0.0 {
            // The end edges beside the tongues, for stabilizers.
            let e = self.tongue_length_mm;
            let (xr, xl) = (right - e, if self.switches == 2 { left + e } else { left });
            p.port("right_upper", base, Point::new(xr, tw), Point::new(xr, s2));
            p.port(
                "right_lower",
                base,
                Point::new(xr, -s2),
                Point::new(xr, -tw),
            );
            if self.switches == 2 {
                p.port("left_upper", base, Point::new(xl, s2), Point::new(xl, tw));
                p.port("left_lower", base, Point::new(xl, -tw), Point::new(xl, -s2));
            }
        }
        p.port(
            "bottom",
            base,
            Point::new(left, -s2),
            Point::new(right, -s2),
        );
        p.port("top", base, Point::new(right, s2), Point::new(left, s2));

        // Walls: both span x in [-ww, 0]; their right edges meet the beam
        // plane x = 0.
        let wall1 = p.face("wall_1", Contour::rect(-ww, s2, ww, wh));
        p.fold(
            [base, wall1],
            Point::new(0.0, s2),
            Point::new(-ww, s2),
            self.wall_fold_deg,
        );
        let wall2 = p.face("wall_2", Contour::rect(-ww, -s2 - wh, ww, wh));
        p.role(wall2, FaceRole::FarClampWall);
        p.fold(
            [base, wall2],
            Point::new(-ww, -s2),
            Point::new(0.0, -s2),
            self.wall_fold_deg,
        );
        if d > 0.0 {
            // Each wall closes into a box tube outside the span: side,
            // back, side (the one in the beam plane), locking tab. Wall 1's
            // box hangs off its left edge, wall 2's off its right edge, so
            // the beam plane side comes last for wall 1 and first for
            // wall 2.
            box_chain(&mut p, "wall_1", wall1, -ww, s2, s2 + wh, -1.0, ww, d);
            match self.wall_2_box_side {
                BoxSide::Right => {
                    box_chain(&mut p, "wall_2", wall2, 0.0, -s2 - wh, -s2, 1.0, ww, d)
                }
                BoxSide::Left => {
                    box_chain(&mut p, "wall_2", wall2, -ww, -s2 - wh, -s2, -1.0, ww, d)
                }
            }
        }
        if self.top_tie {
            // Tie over the span from wall 1's top to wall 2's outer face.
            let yt = s2 + wh;
            let len = self.span_mm + d;
            let tie = p.face("tie", Contour::rect(-ww, yt, ww, len));
            p.fold([wall1, tie], Point::new(-ww, yt), Point::new(0.0, yt), 90.0);
            let tt = p.face("tie_tab", Contour::rect(-ww, yt + len, ww, LOCK_TAB_MM));
            p.fold(
                [tie, tt],
                Point::new(0.0, yt + len),
                Point::new(-ww, yt + len),
                90.0,
            );
            p.marks
                .push(("glue".into(), Contour::rect(-ww, yt + len, ww, LOCK_TAB_MM)));
        }

        // Root tab on wall 1's right edge: folds out against the box's
        // beam-plane side; the beam folds back over it (laminated over
        // `r`), runs across the span and its far end is glued flat on
        // wall 2's box side over `c`.
        let root = p.face("root_tab", Contour::rect(0.0, y0, r, y1 - y0));
        p.role(root, FaceRole::BeamRootTab);
        p.fold(
            [wall1, root],
            Point::new(0.0, y1),
            Point::new(0.0, y0),
            ROOT_TAB_FOLD_DEG,
        );
        let beam = p.face("beam", Contour::rect(r, y0, r + l0 + c, y1 - y0));
        p.role(beam, FaceRole::Beam);
        // The clamp line as sites on the beam, so the build finds it
        // wherever the part lies on the sheet.
        let (root_at, along) = self.clamp_points();
        p.sites.push((CLAMP_ROOT_SITE.into(), beam, root_at));
        p.sites.push((CLAMP_ALONG_SITE.into(), beam, along));
        p.port(
            "beam_bottom",
            beam,
            Point::new(xc, y0),
            Point::new(xc + l0, y0),
        );
        p.fold([root, beam], Point::new(r, y0), Point::new(r, y1), 180.0);

        p.sites.push((
            CENTRE_SITE.into(),
            beam,
            Point::new(xc + l0 / 2.0, (y0 + y1) / 2.0),
        ));
        // Glue zones: the root lap and the far tab.
        p.marks
            .push(("glue".into(), Contour::rect(r, y0, r, y1 - y0)));
        p.marks
            .push(("glue".into(), Contour::rect(xc + l0, y0, c, y1 - y0)));
        p
    }
}

/// Root tab fold against the box side (mountain: away from the span).
const ROOT_TAB_FOLD_DEG: f64 = -90.0;
