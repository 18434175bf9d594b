//! The supply pad at the beam centre, where both actuators are tied, and
//! its route along the beam to the V+ terminal beside the root clamp. Laid
//! out from the beam's pose (its face, clamp and direction), so every part
//! that holds a beam gets one alike.

use crate::sheet::conductor::{pad, route, Side, ROUTE_WIDTH_MM};
use crate::sheet::Sheet;
use crate::states::BeamPose;
use kurbo::{Point, Vec2};

/// Side of the square supply pad, mm (at most the beam width less 2 mm).
pub const SUPPLY_PAD_MM: f64 = 5.0;
/// Side of the square V+ terminal, mm.
pub const TERMINAL_MM: f64 = 4.0;
/// Distance of the V+ terminal from the root clamp line, mm.
pub const TERMINAL_FROM_CLAMP_MM: f64 = 1.0;

/// Adds the supply pad (net `V+` in `scope`) round the beam's centre site
/// `centre`, the V+ terminal near the root clamp and the route between
/// them, all on part `part`'s beam face.
pub fn add_supply(
    sheet: &mut Sheet,
    part: &str,
    pose: &BeamPose,
    centre: &str,
    beam_width_mm: f64,
    net: &str,
) {
    let Some(site) = sheet.site(centre).cloned() else {
        return;
    };
    let along = pose.along_flat;
    let across = Vec2::new(-along.y, along.x);
    let u = (site.at - pose.root_flat).dot(along);
    let v = (site.at - pose.root_flat).dot(across);
    let at = |uu: f64, vv: f64| pose.root_flat + along * uu + across * vv;
    let square = |c: Point, side: f64| {
        let h = side / 2.0;
        let pts = [
            c + along * -h + across * -h,
            c + along * h + across * -h,
            c + along * h + across * h,
            c + along * -h + across * h,
        ];
        let mut c = crate::geom::Contour::polygon(&pts.map(snap));
        if !c.is_ccw() {
            c = c.reversed();
        }
        c
    };
    // A narrow beam still gets pads: 1 mm at least, inside the strip.
    let s = SUPPLY_PAD_MM.min(beam_width_mm - 2.0).max(1.0);
    let t = TERMINAL_MM.min(beam_width_mm - 2.0).max(1.0);
    let c = &mut sheet.conductors;
    // Tape wrapped through the tie hole onto both faces: the two
    // actuators' knots sit on opposite sides of the beam.
    let mut supply = pad("supply", net, pose.face, square(site.at, s), Side::Both);
    supply.part = part.to_string();
    c.pads.push(supply);
    let tc = at(TERMINAL_FROM_CLAMP_MM + t / 2.0, v);
    let mut term = pad("V+", net, pose.face, square(tc, t), Side::Top);
    term.part = part.to_string();
    term.terminal = true;
    c.pads.push(term);
    let mut r = route(
        net,
        &[
            snap(at(TERMINAL_FROM_CLAMP_MM + t - 0.5, v)),
            snap(at(u - s / 2.0 + 0.5, v)),
        ],
        Side::Top,
        ROUTE_WIDTH_MM,
    );
    r.part = part.to_string();
    c.routes.push(r);
}

fn snap(p: Point) -> Point {
    Point::new(crate::geom::snap(p.x), crate::geom::snap(p.y))
}
