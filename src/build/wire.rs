//! The build's part of the circuit: nets scoped to their oscillator, the
//! supply pad on each beam, the actuators as loads between the pads at
//! their ends, and the template's extra copper.

use super::Oscillator;
use crate::components::BeamRole;
use crate::geom::Contour;
use crate::input::ExtraCopper;
use crate::sheet::conductor::{pad, route, Load, LoadKind, Side};
use crate::sheet::Sheet;
use kurbo::Point;

/// Prefixes every net with its part's oscillator (`osc1/GND`) when
/// `scope` says so, so two oscillators on one sheet keep their circuits
/// apart.
pub(super) fn scope_nets(sheet: &mut Sheet, scope: impl Fn(&str) -> String) {
    let c = &mut sheet.conductors;
    for p in &mut c.pads {
        let s = scope(&p.part);
        if !s.is_empty() {
            p.net = format!("{s}/{}", p.net);
        }
    }
    for r in &mut c.routes {
        let s = scope(&r.part);
        if !s.is_empty() {
            r.net = format!("{s}/{}", r.net);
        }
    }
}

/// The pad an actuator's end at site `site` is tied on.
fn pad_at_site(sheet: &Sheet, site: &str) -> Option<(String, String)> {
    let s = sheet.site(site)?;
    sheet
        .conductors
        .pads
        .iter()
        .filter(|p| p.face == s.face && p.outline.contains(s.at))
        .min_by_key(|p| p.terminal)
        .map(|p| (p.part.clone(), p.name.clone()))
}

/// Adds oscillator `o`'s supply pad at its beam centre and its actuators
/// as loads.
pub(super) fn supply_and_actuators(
    sheet: &mut Sheet,
    o: &Oscillator,
    beam: &BeamRole,
    spans: &[(String, [String; 2])],
    scoped: bool,
) {
    let net = if scoped {
        format!("{}/V+", o.prefix)
    } else {
        "V+".to_string()
    };
    let centre = format!("{}.{}", o.part, beam.centre_site);
    crate::circuit::add_supply(sheet, &o.part, &o.beam, &centre, beam.width_mm, &net);
    for (n, a) in o.folded_report.actuators.iter().enumerate() {
        let part = spans
            .iter()
            .find(|(_, e)| e[0] == a.from && e[1] == a.to)
            .map_or_else(|| o.part.clone(), |s| s.0.clone());
        let end = |site: &str| pad_at_site(sheet, site).unwrap_or_default();
        let ends = [end(&a.from), end(&a.to)];
        sheet.conductors.loads.push(Load {
            part,
            name: format!("actuator_{}", n + 1),
            kind: LoadKind::Actuator,
            ends,
            ohm: 0.0,
        });
    }
}

fn side(word: &str) -> Side {
    match word {
        "back" => Side::Back,
        "both" => Side::Both,
        _ => Side::Top,
    }
}

/// The face a sheet point lies on.
fn face_at(sheet: &Sheet, p: Point) -> Option<usize> {
    sheet.faces.iter().position(|f| f.outline.contains(p))
}

/// The template's `[circuit]` copper, on the faces it lies on.
pub(super) fn extra_copper(sheet: &mut Sheet, extra: &ExtraCopper) {
    for p in &extra.pads {
        let at = Point::new(p.at_mm[0], p.at_mm[1]);
        let face = face_at(sheet, at).unwrap_or(0);
        let h = p.size_mm / 2.0;
        let mut x = pad(
            &p.name,
            &p.net,
            face,
            Contour::rect(at.x - h, at.y - h, p.size_mm, p.size_mm),
            side(&p.side),
        );
        x.part = sheet
            .faces
            .get(face)
            .map_or_else(String::new, |f| f.part.clone());
        x.terminal = p.terminal;
        sheet.conductors.pads.push(x);
    }
    for r in &extra.routes {
        let pts: Vec<Point> = r.points_mm.iter().map(|q| Point::new(q[0], q[1])).collect();
        let mut x = route(&r.net, &pts, side(&r.side), r.width_mm);
        x.part = pts
            .first()
            .and_then(|q| face_at(sheet, *q))
            .map_or_else(String::new, |f| sheet.faces[f].part.clone());
        sheet.conductors.routes.push(x);
    }
}
