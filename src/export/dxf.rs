//! DXF writer (dxf crate): R2000 with `$INSUNITS` = 4 (mm) and
//! `$MEASUREMENT` = 1 (metric); one closed LWPOLYLINE per contour with arcs
//! as bulges, or LINE/ARC/CIRCLE entities (see [`super::curves`]); folds as
//! LINEs; ACI colour on each layer *and* each entity (some importers ignore
//! BYLAYER); entity lineweight BYLAYER.
//!
//! Dates and GUIDs are fixed so the same design gives the same bytes.

use super::curves::{primitives, Curves, Primitive};
use super::{Page, DOCUMENT_ORDER};
use crate::build::Built;
use crate::error::Error;
use crate::fab::{FabPath, Plan};
use crate::geom::snap;
use crate::sheet::Layer;
use chrono::TimeZone;
use dxf::entities::{Arc, Circle, Entity, EntityType, Line, LwPolyline, Text};
use dxf::enums::{AcadVersion, DrawingUnits, Units};
use dxf::tables::Layer as DxfLayer;
use dxf::{Color, Drawing, LwPolylineVertex, Point as DxfPoint};
use kurbo::Point;

/// DXF versions cutfold writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    /// AutoCAD 2000 (AC1015): LWPOLYLINE, units in the header.
    R2000,
    /// AutoCAD R12 (AC1009) for old cutter software: POLYLINE/VERTEX.
    R12,
}

impl std::str::FromStr for Version {
    type Err = String;
    fn from_str(s: &str) -> Result<Version, String> {
        match s.to_ascii_lowercase().as_str() {
            "r2000" | "2000" => Ok(Version::R2000),
            "r12" | "12" => Ok(Version::R12),
            _ => Err(format!("expected r2000 or r12, found {s:?}")),
        }
    }
}

fn entity(layer: Layer, specific: EntityType) -> Entity {
    let mut e = Entity::new(specific);
    e.common.layer = layer.name().to_string();
    e.common.color = Color::from_index(layer.aci());
    // BYLAYER; the crate's default writes 0.00 mm.
    e.common.lineweight_enum_value = -1;
    e
}

fn pt(page: &Page, p: Point) -> (f64, f64) {
    let q = page.to_page(p);
    (snap(q.x), snap(q.y))
}

fn polyline(page: &Page, p: &FabPath) -> LwPolyline {
    let mut pl = LwPolyline::default();
    for v in &p.vertices {
        let (x, y) = pt(page, v.p);
        pl.vertices.push(LwPolylineVertex {
            x,
            y,
            bulge: snap(v.bulge),
            ..Default::default()
        });
    }
    if !p.closed {
        if let Some(last) = pl.vertices.last_mut() {
            last.bulge = 0.0;
        }
    }
    pl.set_is_closed(p.closed);
    pl
}

/// A primitive as a dxf crate entity type, in page coordinates.
fn primitive_entity(page: &Page, p: &Primitive) -> EntityType {
    let at = |q: Point| {
        let (x, y) = pt(page, q);
        DxfPoint::new(x, y, 0.0)
    };
    match *p {
        Primitive::Line { a, b } => EntityType::Line(Line::new(at(a), at(b))),
        Primitive::Arc {
            center,
            radius_mm,
            start_deg,
            end_deg,
        } => EntityType::Arc(Arc::new(
            at(center),
            snap(radius_mm),
            snap(start_deg),
            snap(end_deg),
        )),
        Primitive::Circle { center, radius_mm } => {
            EntityType::Circle(Circle::new(at(center), snap(radius_mm)))
        }
    }
}

/// Builds the R2000 drawing of a plan, arcs as bulges.
#[must_use]
pub fn drawing(built: &Built, plan: &Plan) -> Drawing {
    drawing_with(built, plan, Curves::Bulge)
}

/// Builds the R2000 drawing of a plan with arcs drawn as `curves` says.
#[must_use]
pub fn drawing_with(built: &Built, plan: &Plan, curves: Curves) -> Drawing {
    drawing_on(Page::of(built), plan, curves)
}

/// Builds the R2000 drawing of a plan on a given page (a panel's stock),
/// arcs drawn as `curves` says.
#[must_use]
pub fn drawing_on(page: Page, plan: &Plan, curves: Curves) -> Drawing {
    let mut d = Drawing::new();
    d.header.version = AcadVersion::R2000;
    d.header.default_drawing_units = Units::Millimeters;
    d.header.drawing_units = DrawingUnits::Metric;
    let fixed = chrono::Local
        .with_ymd_and_hms(2000, 1, 1, 0, 0, 0)
        .single()
        .unwrap_or_else(|| chrono::Local.timestamp_opt(946_684_800, 0).unwrap());
    d.header.creation_date = fixed;
    d.header.update_date = fixed;
    let utc = chrono::Utc.timestamp_opt(946_684_800, 0).unwrap();
    d.header.creation_date_universal = utc;
    d.header.update_date_universal = utc;
    d.header.fingerprint_guid = uuid::Uuid::nil();
    d.header.version_guid = uuid::Uuid::nil();
    d.header.minimum_drawing_extents = DxfPoint::new(0.0, 0.0, 0.0);
    d.header.maximum_drawing_extents = DxfPoint::new(page.width_mm(), page.height_mm(), 0.0);
    d.header.minimum_drawing_limits = DxfPoint::new(0.0, 0.0, 0.0);
    d.header.maximum_drawing_limits = DxfPoint::new(page.width_mm(), page.height_mm(), 0.0);
    for layer in DOCUMENT_ORDER {
        d.add_layer(DxfLayer {
            name: layer.name().to_string(),
            color: Color::from_index(layer.aci()),
            // ANNOTATE is information: never plotted (never cut).
            is_layer_plotted: layer != Layer::Annotate,
            ..Default::default()
        });
    }
    for layer in DOCUMENT_ORDER {
        for it in plan.items.iter().filter(|i| i.layer == layer) {
            let p = &it.path;
            if p.is_straight_line() {
                let (x1, y1) = pt(&page, p.vertices[0].p);
                let (x2, y2) = pt(&page, p.vertices[1].p);
                d.add_entity(entity(
                    layer,
                    EntityType::Line(Line::new(
                        DxfPoint::new(x1, y1, 0.0),
                        DxfPoint::new(x2, y2, 0.0),
                    )),
                ));
            } else if curves == Curves::Bulge {
                d.add_entity(entity(layer, EntityType::LwPolyline(polyline(&page, p))));
            } else {
                for prim in primitives(p, curves) {
                    d.add_entity(entity(layer, primitive_entity(&page, &prim)));
                }
            }
        }
        for l in plan.labels.iter().filter(|l| l.layer == layer) {
            let (x, y) = pt(&page, l.at);
            let t = Text {
                location: DxfPoint::new(x, y, 0.0),
                text_height: l.height_mm,
                value: super::text::dxf(&l.text),
                ..Default::default()
            };
            d.add_entity(entity(layer, EntityType::Text(t)));
        }
    }
    d
}

/// The DXF file's bytes for a plan, curves as the version's default
/// ([`Curves::default_for`]).
pub fn plan_to_bytes(built: &Built, plan: &Plan, version: Version) -> Result<Vec<u8>, Error> {
    plan_to_bytes_with(built, plan, version, Curves::default_for(version))
}

/// The DXF file's bytes for a plan, arcs drawn as `curves` says.
pub fn plan_to_bytes_with(
    built: &Built,
    plan: &Plan,
    version: Version,
    curves: Curves,
) -> Result<Vec<u8>, Error> {
    page_to_bytes(
        plan,
        Page::of(built),
        &format!("{}.dxf", built.design.design.name),
        version,
        curves,
    )
}

/// The DXF file's bytes for a plan on a given page; `file` names it in
/// errors.
pub fn page_to_bytes(
    plan: &Plan,
    page: Page,
    file: &str,
    version: Version,
    curves: Curves,
) -> Result<Vec<u8>, Error> {
    if version == Version::R12 {
        return Ok(r12_on(page, plan, curves).into_bytes());
    }
    let d = drawing_on(page, plan, curves);
    let mut out = Vec::new();
    d.save(&mut out).map_err(|e| Error::Write {
        path: file.to_string(),
        source: std::io::Error::other(e.to_string()),
    })?;
    let text = String::from_utf8_lossy(&out).to_string();
    Ok(fix_tables(&text).into_bytes())
}

/// The DXF file's bytes with the plain profile.
pub fn to_bytes(built: &Built, version: Version) -> Result<Vec<u8>, Error> {
    let plan = crate::fab::plan_or_plain(&built.sheet, &crate::fab::Profile::default());
    plan_to_bytes(built, &plan, version)
}

/// A real number as R12 writes it: at most 6 decimals, always a point.
fn f(v: f64) -> String {
    let s = format!("{:.6}", snap(v));
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" || s.is_empty() {
        "0.0".to_string()
    } else if s.contains('.') {
        s
    } else {
        format!("{s}.0")
    }
}

/// One LINE, ARC or CIRCLE in R12 group codes.
fn r12_primitive(
    pair: &mut impl FnMut(i32, &str),
    page: &Page,
    layer: &str,
    aci: &str,
    p: &Primitive,
) {
    let mut head = |kind: &str, at: Point| {
        let (x, y) = pt(page, at);
        pair(0, kind);
        pair(8, layer);
        pair(62, aci);
        pair(10, &f(x));
        pair(20, &f(y));
        pair(30, "0.0");
    };
    match *p {
        Primitive::Line { a, b } => {
            head("LINE", a);
            let (x, y) = pt(page, b);
            pair(11, &f(x));
            pair(21, &f(y));
            pair(31, "0.0");
        }
        Primitive::Arc {
            center,
            radius_mm,
            start_deg,
            end_deg,
        } => {
            head("ARC", center);
            pair(40, &f(radius_mm));
            pair(50, &f(start_deg));
            pair(51, &f(end_deg));
        }
        Primitive::Circle { center, radius_mm } => {
            head("CIRCLE", center);
            pair(40, &f(radius_mm));
        }
    }
}

/// The R12 file of a plan, contours as LINE/ARC/CIRCLE (R12's default).
#[must_use]
pub fn r12(built: &Built, plan: &Plan) -> String {
    r12_with(built, plan, Curves::Arcs)
}

/// An R12 file written here, not with the dxf crate: its R12 writer emits
/// R2000 subclass markers that strict readers reject and drops
/// LWPOLYLINEs. R12 has no LWPOLYLINE, so with [`Curves::Bulge`] contours
/// are POLYLINE / VERTEX / SEQEND with bulges; otherwise LINE, ARC and
/// CIRCLE entities. No handles (`$HANDLING` 0), as R12 allows.
#[must_use]
pub fn r12_with(built: &Built, plan: &Plan, curves: Curves) -> String {
    r12_on(Page::of(built), plan, curves)
}

/// The R12 text of a plan on a given page.
#[must_use]
pub fn r12_on(page: Page, plan: &Plan, curves: Curves) -> String {
    let mut o = String::new();
    let mut pair = |code: i32, v: &str| {
        o.push_str(&format!("{code:>3}\r\n{v}\r\n"));
    };
    pair(0, "SECTION");
    pair(2, "HEADER");
    pair(9, "$ACADVER");
    pair(1, "AC1009");
    pair(9, "$HANDLING");
    pair(70, "0");
    pair(9, "$MEASUREMENT");
    pair(70, "1");
    pair(9, "$EXTMIN");
    pair(10, "0.0");
    pair(20, "0.0");
    pair(9, "$EXTMAX");
    pair(10, &f(page.width_mm()));
    pair(20, &f(page.height_mm()));
    pair(0, "ENDSEC");
    pair(0, "SECTION");
    pair(2, "TABLES");
    pair(0, "TABLE");
    pair(2, "LTYPE");
    pair(70, "1");
    pair(0, "LTYPE");
    pair(2, "CONTINUOUS");
    pair(70, "0");
    pair(3, "Solid line");
    pair(72, "65");
    pair(73, "0");
    pair(40, "0.0");
    pair(0, "ENDTAB");
    pair(0, "TABLE");
    pair(2, "LAYER");
    pair(70, &format!("{}", DOCUMENT_ORDER.len() + 1));
    pair(0, "LAYER");
    pair(2, "0");
    pair(70, "0");
    pair(62, "7");
    pair(6, "CONTINUOUS");
    for layer in DOCUMENT_ORDER {
        pair(0, "LAYER");
        pair(2, layer.name());
        pair(70, "0");
        pair(62, &format!("{}", layer.aci()));
        pair(6, "CONTINUOUS");
    }
    pair(0, "ENDTAB");
    pair(0, "ENDSEC");
    pair(0, "SECTION");
    pair(2, "ENTITIES");
    for layer in DOCUMENT_ORDER {
        let aci = format!("{}", layer.aci());
        for it in plan.items.iter().filter(|i| i.layer == layer) {
            let p = &it.path;
            if p.is_straight_line() || curves != Curves::Bulge {
                let prims = if p.is_straight_line() {
                    vec![Primitive::Line {
                        a: p.vertices[0].p,
                        b: p.vertices[1].p,
                    }]
                } else {
                    primitives(p, curves)
                };
                for prim in prims {
                    r12_primitive(&mut pair, &page, layer.name(), &aci, &prim);
                }
                continue;
            }
            pair(0, "POLYLINE");
            pair(8, layer.name());
            pair(62, &aci);
            pair(66, "1");
            pair(10, "0.0");
            pair(20, "0.0");
            pair(30, "0.0");
            pair(70, if p.closed { "1" } else { "0" });
            let n = p.vertices.len();
            for (k, v) in p.vertices.iter().enumerate() {
                let (x, y) = pt(&page, v.p);
                pair(0, "VERTEX");
                pair(8, layer.name());
                pair(10, &f(x));
                pair(20, &f(y));
                pair(30, "0.0");
                let bulge = if !p.closed && k + 1 == n {
                    0.0
                } else {
                    snap(v.bulge)
                };
                if bulge != 0.0 {
                    pair(42, &f(bulge));
                }
            }
            pair(0, "SEQEND");
            pair(8, layer.name());
        }
        for l in plan.labels.iter().filter(|l| l.layer == layer) {
            let (x, y) = pt(&page, l.at);
            pair(0, "TEXT");
            pair(8, layer.name());
            pair(62, &aci);
            pair(10, &f(x));
            pair(20, &f(y));
            pair(30, "0.0");
            pair(40, &f(l.height_mm));
            pair(1, &super::text::dxf_r12(&l.text));
        }
    }
    pair(0, "ENDSEC");
    pair(0, "EOF");
    o
}

/// Repairs what the dxf crate (0.6) writes that strict readers fix up on
/// audit or that breaks byte-identical output: table heads without a handle
/// (group 5); layers whose lineweight is 0.00 mm instead of "default" (-3),
/// which the crate's API cannot express; and local creation/update dates,
/// which it converts through the machine's time-zone history. Works on (group code, value) line pairs, so it never
/// touches a value that merely looks like a code.
#[must_use]
pub fn fix_tables(text: &str) -> String {
    let nl = if text.contains("\r\n") { "\r\n" } else { "\n" };
    let lines: Vec<&str> = text.split(nl).collect();
    let pairs: Vec<(String, String)> = lines
        .chunks(2)
        .filter(|c| c.len() == 2)
        .map(|c| (c[0].to_string(), c[1].to_string()))
        .collect();
    let seed_at = pairs
        .iter()
        .position(|(c, v)| c.trim() == "9" && v == "$HANDSEED")
        .map(|i| i + 1);
    let mut next = seed_at
        .and_then(|i| u64::from_str_radix(pairs[i].1.trim(), 16).ok())
        .unwrap_or(1);
    let mut out: Vec<(String, String)> = Vec::with_capacity(pairs.len() + 16);
    let mut in_layer = false;
    let mut i = 0;
    while i < pairs.len() {
        let (c, v) = pairs[i].clone();
        let code = c.trim().to_string();
        if code == "0" {
            in_layer = v == "LAYER";
        }
        let prev = out
            .last()
            .map(|p: &(String, String)| p.1.as_str())
            .unwrap_or("");
        if code == "40" && (prev == "$TDCREATE" || prev == "$TDUPDATE") {
            // 2000-01-01 00:00 as a Julian date, like the UTC variants.
            out.push((c, "2451545.0".into()));
            i += 1;
            continue;
        }
        if in_layer && code == "370" && v.trim() == "0" {
            out.push((c, format!("{:>6}", -3)));
            i += 1;
            continue;
        }
        out.push((c, v.clone()));
        if code == "0" && v == "TABLE" && i + 1 < pairs.len() && pairs[i + 1].0.trim() == "2" {
            out.push(pairs[i + 1].clone());
            let has_handle = pairs.get(i + 2).is_some_and(|p| p.0.trim() == "5");
            if !has_handle {
                out.push(("  5".into(), format!("{next:X}")));
                next += 1;
            }
            i += 2;
            continue;
        }
        i += 1;
    }
    // Table heads come after the header, so the `$HANDSEED` value kept its
    // index.
    if let Some(at) = seed_at {
        out[at].1 = format!("{next:X}");
    }
    let mut s = String::with_capacity(text.len() + 256);
    for (c, v) in out {
        s.push_str(&c);
        s.push_str(nl);
        s.push_str(&v);
        s.push_str(nl);
    }
    s
}
