//! DXF writer (dxf crate): R2000 with `$INSUNITS` = 4 (mm) and
//! `$MEASUREMENT` = 1 (metric); one closed LWPOLYLINE per contour with arcs
//! as bulges; folds as LINEs; ACI colour on each layer *and* each entity
//! (some importers ignore BYLAYER); entity lineweight BYLAYER.
//!
//! Dates and GUIDs are fixed so the same design gives the same bytes.

use super::{Page, DOCUMENT_ORDER};
use crate::build::Built;
use crate::error::Error;
use crate::geom::{snap, Contour};
use crate::sheet::{EdgeKind, Layer};
use chrono::TimeZone;
use dxf::entities::{Entity, EntityType, Line, LwPolyline, Text};
use dxf::enums::{AcadVersion, DrawingUnits, Units};
use dxf::tables::Layer as DxfLayer;
use dxf::{Color, Drawing, LwPolylineVertex, Point as DxfPoint};
use kurbo::Point;

/// DXF versions cutfold writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    /// AutoCAD 2000 (AC1015): LWPOLYLINE, units in the header.
    R2000,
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

fn polyline(page: &Page, c: &Contour) -> LwPolyline {
    let mut pl = LwPolyline::default();
    for v in &c.vertices {
        let (x, y) = pt(page, v.p);
        pl.vertices.push(LwPolylineVertex {
            x,
            y,
            bulge: snap(v.bulge),
            ..Default::default()
        });
    }
    pl.set_is_closed(true);
    pl
}

/// Builds the drawing.
pub fn drawing(built: &Built, version: Version) -> Drawing {
    let page = Page::of(built);
    let mut d = Drawing::new();
    d.header.version = match version {
        Version::R2000 => AcadVersion::R2000,
    };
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
    let sheet = &built.sheet;
    let loops = sheet.boundary_loops();
    let edges = sheet.classify_edges();
    for layer in DOCUMENT_ORDER {
        match layer {
            Layer::CutInner => {
                for h in &sheet.holes {
                    d.add_entity(entity(
                        layer,
                        EntityType::LwPolyline(polyline(&page, &h.contour)),
                    ));
                }
                for c in loops.iter().filter(|c| !c.is_ccw()) {
                    d.add_entity(entity(layer, EntityType::LwPolyline(polyline(&page, c))));
                }
            }
            Layer::CutOuter => {
                for c in loops.iter().filter(|c| c.is_ccw()) {
                    d.add_entity(entity(layer, EntityType::LwPolyline(polyline(&page, c))));
                }
            }
            Layer::FoldMountain | Layer::FoldValley => {
                let mountain = layer == Layer::FoldMountain;
                for (i, fold) in sheet.folds.iter().enumerate() {
                    let interior = edges.iter().any(|e| e.2 == EdgeKind::Fold(i));
                    if !interior || (fold.angle_deg < 0.0) != mountain {
                        continue;
                    }
                    let (x1, y1) = pt(&page, fold.a);
                    let (x2, y2) = pt(&page, fold.b);
                    d.add_entity(entity(
                        layer,
                        EntityType::Line(Line::new(
                            DxfPoint::new(x1, y1, 0.0),
                            DxfPoint::new(x2, y2, 0.0),
                        )),
                    ));
                }
            }
            Layer::Engrave | Layer::Annotate => {
                if layer == Layer::Engrave {
                    for m in &sheet.marks {
                        d.add_entity(entity(
                            layer,
                            EntityType::LwPolyline(polyline(&page, &m.contour)),
                        ));
                    }
                }
                for l in sheet.labels.iter().filter(|l| l.layer == layer) {
                    let (x, y) = pt(&page, l.at);
                    let t = Text {
                        location: DxfPoint::new(x, y, 0.0),
                        text_height: l.height_mm,
                        value: l.text.clone(),
                        ..Default::default()
                    };
                    d.add_entity(entity(layer, EntityType::Text(t)));
                }
            }
        }
    }
    d
}

/// The DXF file's bytes.
pub fn to_bytes(built: &Built, version: Version) -> Result<Vec<u8>, Error> {
    let d = drawing(built, version);
    let mut out = Vec::new();
    d.save(&mut out).map_err(|e| Error::Write {
        path: format!("{}.dxf", built.design.design.name),
        source: std::io::Error::other(e.to_string()),
    })?;
    let text = String::from_utf8_lossy(&out).to_string();
    Ok(fix_tables(&text).into_bytes())
}

/// Repairs what the dxf crate (0.6) writes that strict readers fix up on
/// audit or that breaks byte-identical output: table heads without a handle
/// (group 5); layers whose lineweight is 0.00 mm instead of "default" (-3),
/// which the crate's API cannot express; and local creation/update dates,
/// which it converts through the machine's time-zone history. Works on (group code, value) line pairs, so it never
/// touches a value that merely looks like a code.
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
