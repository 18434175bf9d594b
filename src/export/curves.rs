//! How the DXF writer draws a contour's arcs (`--dxf-curves`).
//!
//! - [`Curves::Bulge`]: one polyline per contour, arcs as bulges (R2000's
//!   default: exact, one entity per cut, but OpenSCAD and many older cutter
//!   programs drop bulges).
//! - [`Curves::Arcs`]: the contour taken apart into LINE and ARC entities,
//!   a full circle as one CIRCLE (R12's default: exact, and read by every
//!   DXF reader).
//! - [`Curves::Lines`]: LINE entities only, arcs cut into chords that stay
//!   within a tolerance of the arc.
//!
//! Coordinates stay in sheet millimetres (y-up, as DXF is); the writer maps
//! them to the page.

use crate::fab::FabPath;
use crate::geom::Segment;
use kurbo::Point;

/// Finest chord tolerance `lines:TOL` takes, mm.
pub const MIN_TOLERANCE_MM: f64 = 0.0001;
/// Coarsest chord tolerance `lines:TOL` takes, mm.
pub const MAX_TOLERANCE_MM: f64 = 1.0;

/// How arcs are written to DXF.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Curves {
    /// Polylines with bulges.
    Bulge,
    /// LINE, ARC and CIRCLE entities.
    Arcs,
    /// LINE entities; arcs as chords within `tolerance_mm` of the arc.
    Lines {
        /// Largest distance between a chord and its arc, mm.
        tolerance_mm: f64,
    },
}

impl Curves {
    /// The default for a DXF version: bulges in R2000, LINE/ARC/CIRCLE in
    /// R12 (whose readers often know no POLYLINE).
    #[must_use]
    pub fn default_for(version: super::dxf::Version) -> Curves {
        match version {
            super::dxf::Version::R2000 => Curves::Bulge,
            super::dxf::Version::R12 => Curves::Arcs,
        }
    }
}

impl std::str::FromStr for Curves {
    type Err = String;
    fn from_str(s: &str) -> Result<Curves, String> {
        let expected = "expected bulge, arcs or lines:TOL (chord tolerance in mm, e.g. lines:0.01)";
        match s.to_ascii_lowercase().as_str() {
            "bulge" => Ok(Curves::Bulge),
            "arcs" => Ok(Curves::Arcs),
            other => {
                let tol = other
                    .strip_prefix("lines:")
                    .ok_or_else(|| format!("{expected}, found {s:?}"))?;
                let t: f64 = tol
                    .parse()
                    .map_err(|_| format!("{expected}, found {s:?}"))?;
                if !(MIN_TOLERANCE_MM..=MAX_TOLERANCE_MM).contains(&t) {
                    return Err(format!(
                        "lines:TOL: expected a tolerance from {MIN_TOLERANCE_MM} to {MAX_TOLERANCE_MM} mm, found {tol}"
                    ));
                }
                Ok(Curves::Lines { tolerance_mm: t })
            }
        }
    }
}

/// One DXF entity of a contour taken apart, in sheet millimetres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Primitive {
    /// A straight line from `a` to `b`.
    Line {
        /// Start, mm.
        a: Point,
        /// End, mm.
        b: Point,
    },
    /// A counter-clockwise arc from `start_deg` to `end_deg` (DXF's ARC).
    Arc {
        /// Centre, mm.
        center: Point,
        /// Radius, mm.
        radius_mm: f64,
        /// Start angle from +x, degrees, in [0, 360).
        start_deg: f64,
        /// End angle from +x, degrees, in [0, 360).
        end_deg: f64,
    },
    /// A full circle.
    Circle {
        /// Centre, mm.
        center: Point,
        /// Radius, mm.
        radius_mm: f64,
    },
}

fn segments(p: &FabPath) -> Vec<Segment> {
    let n = p.vertices.len();
    let count = if p.closed { n } else { n.saturating_sub(1) };
    (0..count)
        .map(|i| Segment {
            a: p.vertices[i].p,
            b: p.vertices[(i + 1) % n].p,
            bulge: p.vertices[i].bulge,
        })
        .collect()
}

fn degrees(v: kurbo::Vec2) -> f64 {
    let d = v.atan2().to_degrees().rem_euclid(360.0);
    // 359.9999999 and 0 are the same direction: keep files stable.
    if (d - 360.0).abs() < 1e-9 {
        0.0
    } else {
        d
    }
}

/// The centre and radius if every segment of a closed path is an arc of
/// one circle (a hole drawn as two half-circle bulges, say).
fn as_circle(segs: &[Segment]) -> Option<(Point, f64)> {
    let first = segs.first()?.arc_center_radius()?;
    let mut sweep = 0.0;
    for s in segs {
        let (c, r) = s.arc_center_radius()?;
        if c.distance(first.0) > 1e-9 || (r - first.1).abs() > 1e-9 {
            return None;
        }
        sweep += 4.0 * s.bulge.atan();
    }
    ((sweep.abs() - std::f64::consts::TAU).abs() < 1e-9).then_some(first)
}

/// A path as LINE, ARC and CIRCLE entities ([`Curves::Arcs`]) or as LINEs
/// ([`Curves::Lines`]). [`Curves::Bulge`] gives the same as `Arcs`: the
/// writer draws bulge polylines itself.
#[must_use]
pub fn primitives(p: &FabPath, curves: Curves) -> Vec<Primitive> {
    let segs = segments(p);
    if p.closed && !matches!(curves, Curves::Lines { .. }) {
        if let Some((center, radius_mm)) = as_circle(&segs) {
            return vec![Primitive::Circle { center, radius_mm }];
        }
    }
    let mut out = Vec::with_capacity(segs.len());
    for s in &segs {
        let Some((center, radius_mm)) = s.arc_center_radius() else {
            out.push(Primitive::Line { a: s.a, b: s.b });
            continue;
        };
        match curves {
            Curves::Lines { tolerance_mm } => {
                chords(s, center, radius_mm, tolerance_mm, &mut out);
            }
            _ => {
                let (from, to) = if s.bulge > 0.0 {
                    (s.a, s.b)
                } else {
                    (s.b, s.a)
                };
                out.push(Primitive::Arc {
                    center,
                    radius_mm,
                    start_deg: degrees(from - center),
                    end_deg: degrees(to - center),
                });
            }
        }
    }
    out
}

/// Chords of an arc segment, each within `tol` mm of the arc, ending
/// exactly on the segment's end points.
fn chords(s: &Segment, center: Point, r: f64, tol: f64, out: &mut Vec<Primitive>) {
    let sweep = 4.0 * s.bulge.atan();
    // A chord of angle φ lies r (1 − cos(φ/2)) from its arc.
    let max_step = 2.0 * (1.0 - (tol / r).min(1.0)).acos();
    let n = ((sweep.abs() / max_step).ceil() as usize).clamp(1, 100_000);
    let start = (s.a - center).atan2();
    let mut prev = s.a;
    for k in 1..=n {
        let next = if k == n {
            s.b
        } else {
            let t = start + sweep * k as f64 / n as f64;
            center + kurbo::Vec2::new(r * t.cos(), r * t.sin())
        };
        out.push(Primitive::Line { a: prev, b: next });
        prev = next;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Contour;

    #[test]
    fn curves_parse_with_range_checked_tolerance() {
        assert_eq!("bulge".parse::<Curves>(), Ok(Curves::Bulge));
        assert_eq!("ARCS".parse::<Curves>(), Ok(Curves::Arcs));
        assert_eq!(
            "lines:0.01".parse::<Curves>(),
            Ok(Curves::Lines { tolerance_mm: 0.01 })
        );
        for bad in [
            "lines",
            "lines:0",
            "lines:nan",
            "lines:-1",
            "lines:5",
            "spline",
        ] {
            assert!(bad.parse::<Curves>().is_err(), "{bad}");
        }
    }

    #[test]
    fn a_hole_is_one_circle_and_a_rounded_slot_lines_and_arcs() {
        let hole = FabPath::closed(Contour::circle(Point::new(10.0, 5.0), 1.5));
        assert_eq!(
            primitives(&hole, Curves::Arcs),
            vec![Primitive::Circle {
                center: Point::new(10.0, 5.0),
                radius_mm: 1.5
            }]
        );
        let slot = FabPath::closed(Contour::slot(
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            2.0,
        ));
        let p = primitives(&slot, Curves::Arcs);
        let arcs = p
            .iter()
            .filter(|x| matches!(x, Primitive::Arc { .. }))
            .count();
        let lines = p
            .iter()
            .filter(|x| matches!(x, Primitive::Line { .. }))
            .count();
        assert_eq!((arcs, lines), (2, 2), "{p:?}");
    }

    #[test]
    fn chords_stay_within_the_tolerance_and_meet_end_to_end() {
        let hole = FabPath::closed(Contour::circle(Point::new(0.0, 0.0), 2.0));
        let tol = 0.01;
        let p = primitives(&hole, Curves::Lines { tolerance_mm: tol });
        // 2 mm radius, 0.01 mm: chords of at most 2 acos(0.995) = 0.2 rad,
        // 16 per half circle.
        assert_eq!(p.len(), 32, "{}", p.len());
        let mut area = 0.0;
        for w in p.windows(2) {
            let (Primitive::Line { b, .. }, Primitive::Line { a, .. }) = (w[0], w[1]) else {
                panic!("not lines");
            };
            assert!(a.distance(b) < 1e-12);
        }
        for x in &p {
            let Primitive::Line { a, b } = *x else {
                unreachable!()
            };
            let mid = a.midpoint(b);
            assert!(2.0 - mid.distance(Point::ORIGIN) <= tol + 1e-12);
            area += 0.5 * (a.x * b.y - b.x * a.y);
        }
        let exact = std::f64::consts::PI * 4.0;
        // Chords lose about (4/3) tol / r of the area: 0.67 %.
        let loss = (exact - area) / exact;
        assert!(loss > 0.0 && loss < 0.007, "{loss}");
    }
}
