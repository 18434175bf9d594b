//! The device's two stable states in 3-D: the beam as a buckled
//! first-mode arch bowed to one side or the other, each contact's flap
//! closed (its actuator taut) or sprung open by its bias, and the
//! actuators as straight lines between their anchors.
//!
//! State 1 is the rest state that pulls actuator 1 taut (the beam bowed
//! away from contact 1, switch 1 closed, switch 2 open); state 2 mirrors
//! it. Faces are the folded sheet's rigid plates except the beam strip,
//! whose free length follows w(y) = h/2 (1 − cos 2πy/S) over the span S
//! (its flat length compressed uniformly onto the span). Parts hanging
//! from the beam (paddle, agitator) stay where the folded sheet puts them:
//! their flexible connector takes up the beam's motion.

use crate::folded::Folded;
use crate::sheet::Sheet;
use glam::DVec3;
use kurbo::Point;
use std::collections::BTreeMap;

/// The clamped beam in the folded state.
#[derive(Clone, Debug)]
pub struct BeamPose {
    /// Sheet face index of the beam strip.
    pub face: usize,
    /// Flat point of the root clamp (mid-width), sheet mm.
    pub root_flat: kurbo::Point,
    /// Flat unit direction along the beam from the root clamp.
    pub along_flat: kurbo::Vec2,
    /// Folded root clamp point, mm.
    pub root: DVec3,
    /// Folded unit vector along the beam.
    pub dir: DVec3,
    /// Unit normal of the beam plane (the buckling direction).
    pub normal: DVec3,
    /// Clamp span, mm.
    pub span_mm: f64,
    /// Free flat length between the clamps, mm.
    pub flat_length_mm: f64,
    /// Rise of the rest states the anchors are placed for, mm.
    pub rise_mm: f64,
}

/// Flattening tolerance of arcs in the 3-D faces, mm.
pub const TOLERANCE_MM: f64 = 0.05;

/// Segments along the arched beam.
pub const BEAM_SEGMENTS: usize = 32;

/// One face as a triangle mesh.
#[derive(Clone, Debug)]
pub struct Face3 {
    /// Part instance name.
    pub part: String,
    /// Face name within the part.
    pub face: String,
    /// Vertices, mm.
    pub vertices: Vec<DVec3>,
    /// Triangles (indices into `vertices`, counter-clockwise seen from the
    /// sheet's top side).
    pub triangles: Vec<[u32; 3]>,
}

/// One stable state.
#[derive(Clone, Debug)]
pub struct StableState {
    /// `state_1` or `state_2`.
    pub name: String,
    /// Every face.
    pub faces: Vec<Face3>,
    /// Actuators as (name, beam end, contact end), mm.
    pub actuators: Vec<(String, DVec3, DVec3)>,
    /// Beam centre, mm.
    pub beam_centre: DVec3,
    /// Signed offset of the beam centre from the span line along the beam
    /// plane's normal, mm.
    pub beam_offset_mm: f64,
    /// Rigid transforms of the faces in this state (flaps open or closed;
    /// the beam strip as the folded net holds it straight).
    pub folded: Folded,
}

/// A contact flap: fold index, switch number, bias.
fn flaps(sheet: &Sheet, parts: &BTreeMap<String, serde_json::Value>) -> Vec<(usize, u32, f64)> {
    let mut out = Vec::new();
    for (i, f) in sheet.folds.iter().enumerate() {
        let is_flap = f.faces.iter().any(|&k| sheet.faces[k].name == "flap");
        let Some(p) = parts.get(&f.part) else {
            continue;
        };
        if is_flap && p["kind"] == "biased-contact" {
            let sw = p["switch"].as_u64().unwrap_or(1) as u32;
            let bias = p["bias_deg"].as_f64().unwrap_or(0.0);
            out.push((i, sw, bias));
        }
    }
    out
}

/// Triangulates a flat outline with holes (earcut), returning the flat
/// points and triangles.
fn triangulate(outline: &[Point], holes: &[Vec<Point>]) -> (Vec<Point>, Vec<[u32; 3]>) {
    let mut pts: Vec<Point> = outline.to_vec();
    let mut data: Vec<f64> = outline.iter().flat_map(|p| [p.x, p.y]).collect();
    let mut starts = Vec::new();
    for h in holes {
        starts.push(pts.len());
        pts.extend(h.iter().copied());
        data.extend(h.iter().flat_map(|p| [p.x, p.y]));
    }
    let idx = earcutr::earcut(&data, &starts, 2).unwrap_or_default();
    let mut tris: Vec<[u32; 3]> = idx
        .chunks_exact(3)
        .map(|t| [t[0] as u32, t[1] as u32, t[2] as u32])
        .collect();
    // Counter-clockwise in the flat (earcut's order depends on input).
    for t in &mut tris {
        let (a, b, c) = (pts[t[0] as usize], pts[t[1] as usize], pts[t[2] as usize]);
        if (b - a).cross(c - a) < 0.0 {
            t.swap(1, 2);
        }
    }
    (pts, tris)
}

/// The beam strip in one state: a quad strip along its length.
fn beam_face(sheet: &Sheet, folded: &Folded, beam: &BeamPose, side: f64) -> Face3 {
    let f = &sheet.faces[beam.face];
    let pts = f.outline.flatten(TOLERANCE_MM);
    let along = beam.along_flat;
    let across = kurbo::Vec2::new(-along.y, along.x);
    let u = |p: Point| (p - beam.root_flat).dot(along);
    let v = |p: Point| (p - beam.root_flat).dot(across);
    let (u0, u1) = pts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(u(*p)), b.max(u(*p)))
        });
    let (v0, v1) = pts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(v(*p)), b.max(v(*p)))
        });
    let (l0, s, h) = (beam.flat_length_mm, beam.span_mm, beam.rise_mm);
    // Stations: the strip's ends, the clamps, and even steps between.
    let mut us = vec![u0];
    for k in 0..=BEAM_SEGMENTS {
        us.push(l0 * k as f64 / BEAM_SEGMENTS as f64);
    }
    us.push(u1);
    us.retain(|x| *x >= u0 && *x <= u1);
    us.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let place = |uu: f64, vv: f64| -> DVec3 {
        let flat = beam.root_flat + along * uu + across * vv;
        let rigid = folded.point(beam.face, flat);
        let (y, w) = if uu <= 0.0 {
            (uu, 0.0)
        } else if uu >= l0 {
            (s + (uu - l0), 0.0)
        } else {
            let y = uu * s / l0;
            (
                y,
                h / 2.0 * (1.0 - (2.0 * std::f64::consts::PI * y / s).cos()),
            )
        };
        rigid + beam.dir * (y - uu) + beam.normal * (side * w)
    };
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for (k, uu) in us.iter().enumerate() {
        vertices.push(place(*uu, v0));
        vertices.push(place(*uu, v1));
        if k > 0 {
            let (a, b, c, d) = (
                2 * k as u32 - 2,
                2 * k as u32 - 1,
                2 * k as u32,
                2 * k as u32 + 1,
            );
            triangles.push([a, c, d]);
            triangles.push([a, d, b]);
        }
    }
    Face3 {
        part: f.part.clone(),
        face: f.name.clone(),
        vertices,
        triangles,
    }
}

/// Arch offset of the beam centre away from switch `k`'s contact.
fn side_away_from(beam: &BeamPose, tie: DVec3) -> f64 {
    let mid = beam.root + beam.dir * (beam.span_mm / 2.0);
    -beam.normal.dot(tie - mid).signum()
}

/// Both stable states. `spans`: the actuators as (from, to) site names,
/// switch 1 first.
#[must_use]
pub fn stable_states(
    sheet: &Sheet,
    beam: &BeamPose,
    parts: &BTreeMap<String, serde_json::Value>,
    spans: &[(String, String)],
) -> Vec<StableState> {
    let flap_folds = flaps(sheet, parts);
    let site = |f: &Folded, name: &str| -> Option<DVec3> {
        sheet.site(name).map(|s| f.point(s.face, s.at))
    };
    let centre_site = spans.first().map(|s| s.0.clone()).unwrap_or_default();
    let mut out = Vec::new();
    for k in 1..=2u32 {
        // Switch k closed, the other open by its bias.
        let mut sh = sheet.clone();
        for &(i, sw, bias) in &flap_folds {
            if sw != k {
                let a = sh.folds[i].angle_deg;
                sh.folds[i].angle_deg = a - a.signum() * bias;
            }
        }
        let f = Folded::fold(&sh);
        // Bowed away from contact k's tie (contact 1's for a one-switch
        // device in state 2: away from nothing, so toward it).
        let tie_k = spans
            .get(k as usize - 1)
            .or(spans.first())
            .and_then(|s| site(&f, &s.1));
        let side = tie_k.map_or(1.0, |t| side_away_from(beam, t))
            * if spans.len() < k as usize { -1.0 } else { 1.0 };
        let mut faces = Vec::new();
        for (i, face) in sh.faces.iter().enumerate() {
            if i == beam.face {
                faces.push(beam_face(&sh, &f, beam, side));
                continue;
            }
            let outline = face.outline.flatten(TOLERANCE_MM);
            let holes: Vec<Vec<Point>> = sh
                .holes
                .iter()
                .filter(|h| h.face == i)
                .map(|h| h.contour.flatten(TOLERANCE_MM))
                .collect();
            let (pts, triangles) = triangulate(&outline, &holes);
            faces.push(Face3 {
                part: face.part.clone(),
                face: face.name.clone(),
                vertices: pts.iter().map(|p| f.point(i, *p)).collect(),
                triangles,
            });
        }
        let mid = beam.root + beam.dir * (beam.span_mm / 2.0);
        let centre = mid + beam.normal * (side * beam.rise_mm);
        let mut actuators = Vec::new();
        for (n, (from, to)) in spans.iter().enumerate() {
            let end = |name: &str| {
                if *name == centre_site {
                    Some(centre)
                } else {
                    site(&f, name)
                }
            };
            if let (Some(a), Some(b)) = (end(from), end(to)) {
                actuators.push((format!("actuator_{}", n + 1), a, b));
            }
        }
        out.push(StableState {
            name: format!("state_{k}"),
            faces,
            actuators,
            beam_centre: centre,
            beam_offset_mm: side * beam.rise_mm,
            folded: f,
        });
    }
    out
}
