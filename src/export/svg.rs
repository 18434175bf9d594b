//! SVG writer: 1 unit = 1 mm, one Inkscape layer per operation, hairline
//! strokes, no fill, laser preset colours, the report in `<metadata>`.
//!
//! Path data is written here with a fixed precision, because the svg
//! crate's own path data stores f32 and would round 0.1 mm features.
//! This is the one place where y is flipped (y-up sheet -> y-down SVG).

use super::{num, Options, Page, DOCUMENT_ORDER};
use crate::build::Built;
use crate::geom::Contour;
use crate::sheet::{EdgeKind, Layer, Sheet};
use kurbo::Point;
use svg::node::element::{Element, Group, Path, Text, Title};
use svg::node::Text as TextNode;
use svg::Document;
use svg::Node;

/// Inkscape's namespace, for the layer attributes.
pub const INKSCAPE_NS: &str = "http://www.inkscape.org/namespaces/inkscape";

struct Flip(Page);

impl Flip {
    fn p(&self, p: Point) -> (String, String) {
        let q = self.0.to_page(p);
        (num(q.x), num(self.0.height_mm() - q.y))
    }
}

/// Path data of a closed contour, arcs as SVG arcs.
fn contour_d(c: &Contour, f: &Flip) -> String {
    let mut d = String::new();
    let (x, y) = f.p(c.vertices[0].p);
    d.push_str(&format!("M{x} {y}"));
    for s in c.segments() {
        let (x, y) = f.p(s.b);
        match s.arc_center_radius() {
            None => d.push_str(&format!(" L{x} {y}")),
            Some((_, r)) => {
                let large = u8::from(s.bulge.abs() > 1.0);
                // Counter-clockwise in y-up is clockwise once flipped.
                let sweep = u8::from(s.bulge < 0.0);
                d.push_str(&format!(
                    " A{} {} 0 {large} {sweep} {x} {y}",
                    num(r),
                    num(r)
                ));
            }
        }
    }
    d.push_str(" Z");
    d
}

/// Height of the preview legend strip, mm.
pub const LEGEND_MM: f64 = 12.0;

/// Colour a layer is drawn in: the laser preset, except that previews draw
/// ANNOTATE dark yellow so it reads on white.
fn colour(layer: Layer, opts: &Options) -> &'static str {
    if opts.preview && layer == Layer::Annotate {
        "#9A7B00"
    } else {
        layer.rgb()
    }
}

fn layer_group(layer: Layer, opts: &Options) -> Group {
    let g = Group::new()
        .set("id", layer.name())
        .set("inkscape:groupmode", "layer")
        .set("inkscape:label", layer.name());
    if layer == Layer::Annotate || layer == Layer::Engrave {
        g.set("fill", "none")
            .set("stroke", colour(layer, opts))
            .set("stroke-width", num(opts.stroke_mm))
    } else {
        g.set("fill", "none")
            .set("stroke", layer.rgb())
            .set("stroke-width", num(opts.stroke_mm))
            .set("stroke-linecap", "round")
    }
}

fn text(l: &crate::sheet::Label, f: &Flip, opts: &Options) -> Text {
    let (x, y) = f.p(l.at);
    Text::new(l.text.clone())
        .set("x", x)
        .set("y", y)
        .set("font-family", "sans-serif")
        .set("font-size", num(l.height_mm * 1.4))
        .set("fill", colour(l.layer, opts))
        .set("stroke", "none")
}

/// The sheet of `built` as an SVG document.
pub fn to_string(built: &Built, opts: &Options) -> String {
    let title = format!(
        "{} - cutfold {}",
        built.design.design.name,
        env!("CARGO_PKG_VERSION")
    );
    sheet_to_string(
        &built.sheet,
        &title,
        &super::json::metadata_string(built),
        opts,
    )
}

/// Any sheet as an SVG document, with a title and metadata text.
pub fn sheet_to_string(sheet: &Sheet, title: &str, metadata: &str, opts: &Options) -> String {
    let mut page = Page::of_sheet(sheet);
    if opts.preview {
        page.rect.y0 -= LEGEND_MM;
    }
    let f = Flip(page);
    let (w, h) = (num(page.width_mm()), num(page.height_mm()));
    let mut meta = Element::new("metadata");
    meta.assign("id", "cutfold");
    meta.append(TextNode::new(metadata));
    let mut doc = Document::new()
        .set("xmlns:inkscape", INKSCAPE_NS)
        .set("version", "1.1")
        .set("width", format!("{w}mm"))
        .set("height", format!("{h}mm"))
        .set("viewBox", format!("0 0 {w} {h}"))
        .add(Title::new(title))
        .add(meta);
    let loops = sheet.boundary_loops();
    let edges = sheet.classify_edges();
    for layer in DOCUMENT_ORDER {
        let mut g = layer_group(layer, opts);
        match layer {
            Layer::CutInner => {
                for hole in &sheet.holes {
                    g = g.add(
                        Path::new()
                            .set("id", format!("{}-{}", hole.part, hole.name))
                            .set("d", contour_d(&hole.contour, &f)),
                    );
                }
                for c in loops.iter().filter(|c| !c.is_ccw()) {
                    g = g.add(Path::new().set("d", contour_d(c, &f)));
                }
            }
            Layer::CutOuter => {
                for c in loops.iter().filter(|c| c.is_ccw()) {
                    g = g.add(Path::new().set("d", contour_d(c, &f)));
                }
            }
            Layer::FoldMountain | Layer::FoldValley => {
                let mountain = layer == Layer::FoldMountain;
                for (i, fold) in sheet.folds.iter().enumerate() {
                    // Only folds that really are interior edges are drawn.
                    let interior = edges.iter().any(|e| e.2 == EdgeKind::Fold(i));
                    if !interior || (fold.angle_deg < 0.0) != mountain {
                        continue;
                    }
                    let (x1, y1) = f.p(fold.a);
                    let (x2, y2) = f.p(fold.b);
                    g = g.add(
                        Path::new()
                            .set("d", format!("M{x1} {y1} L{x2} {y2}"))
                            .set("data-fold-deg", num(fold.angle_deg)),
                    );
                }
            }
            Layer::Engrave => {
                for m in &sheet.marks {
                    g = g.add(
                        Path::new()
                            .set("class", m.name.clone())
                            .set("d", contour_d(&m.contour, &f)),
                    );
                }
                for l in sheet.labels.iter().filter(|l| l.layer == Layer::Engrave) {
                    g = g.add(text(l, &f, opts));
                }
            }
            Layer::Annotate => {
                for l in sheet.labels.iter().filter(|l| l.layer == Layer::Annotate) {
                    g = g.add(text(l, &f, opts));
                }
            }
        }
        doc = doc.add(g);
    }
    if opts.preview {
        doc = doc.add(legend(&page, opts));
    }
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{doc}\n")
}

/// Swatches and names of the layers along the bottom of a preview.
fn legend(page: &Page, opts: &Options) -> Group {
    let mut g = Group::new().set("id", "legend");
    let y = page.height_mm() - LEGEND_MM / 2.0;
    let mut x = super::PAGE_MARGIN_MM;
    for layer in DOCUMENT_ORDER {
        g = g.add(
            Path::new()
                .set(
                    "d",
                    format!(
                        "M{} {} L{} {}",
                        num(x),
                        num(y - 1.0),
                        num(x + 6.0),
                        num(y - 1.0)
                    ),
                )
                .set("stroke", colour(layer, opts))
                .set("stroke-width", "0.8"),
        );
        let name = layer.name();
        g = g.add(
            Text::new(name)
                .set("x", num(x + 8.0))
                .set("y", num(y))
                .set("font-family", "sans-serif")
                .set("font-size", "3")
                .set("fill", "#000000"),
        );
        x += 10.0 + name.len() as f64 * 1.9;
    }
    g
}
