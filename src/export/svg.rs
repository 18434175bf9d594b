//! SVG writer: 1 unit = 1 mm, one Inkscape layer per operation, hairline
//! strokes, no fill, laser preset colours, the report in `<metadata>`.
//!
//! Path data is written here with a fixed precision, because the svg
//! crate's own path data stores f32 and would round 0.1 mm features.
//! This is the one place where y is flipped (y-up sheet -> y-down SVG).

use super::{num, Options, Page, DOCUMENT_ORDER};
use crate::build::Built;
use crate::fab::{FabPath, Plan};
use crate::sheet::{Layer, Sheet};
use kurbo::Point;
use svg::node::element::{Element, Group, Path, Text, Title};
use svg::node::Text as TextNode;
use svg::Document;
use svg::Node;

/// Inkscape's namespace, for the layer attributes.
pub const INKSCAPE_NS: &str = "http://www.inkscape.org/namespaces/inkscape";

/// A page that flips y (y-up sheet to y-down SVG).
pub(super) struct Flip(pub(super) Page);

impl Flip {
    /// A sheet point as SVG coordinates.
    pub(super) fn p(&self, p: Point) -> (String, String) {
        let q = self.0.to_page(p);
        (num(q.x), num(self.0.height_mm() - q.y))
    }
}

/// Path data of a tool path, arcs as SVG arcs.
pub(super) fn path_d(p: &FabPath, f: &Flip) -> String {
    let mut d = String::new();
    let (x, y) = f.p(p.vertices[0].p);
    d.push_str(&format!("M{x} {y}"));
    let n = p.vertices.len();
    let segs = if p.closed { n } else { n - 1 };
    for i in 0..segs {
        let s = crate::geom::Segment {
            a: p.vertices[i].p,
            b: p.vertices[(i + 1) % n].p,
            bulge: p.vertices[i].bulge,
        };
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
    if p.closed {
        d.push_str(" Z");
    }
    d
}

/// Height of the preview legend strip, mm.
pub const LEGEND_MM: f64 = 12.0;

/// Colour a layer is drawn in: the profile's, except that previews draw
/// ANNOTATE dark yellow so it reads on white.
fn colour(layer: Layer, opts: &Options) -> String {
    if opts.preview && layer == Layer::Annotate && !opts.profile.colors.contains_key("ANNOTATE") {
        "#9A7B00".into()
    } else {
        opts.profile.color(layer).to_string()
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
            .set("stroke-width", num(opts.stroke_mm()))
    } else {
        g.set("fill", "none")
            .set("stroke", colour(layer, opts))
            .set("stroke-width", num(opts.stroke_mm()))
            .set("stroke-linecap", "round")
    }
}

fn text(l: &crate::sheet::Label, f: &Flip, opts: &Options) -> Text {
    let (x, y) = f.p(l.at);
    Text::new(super::text::svg(&l.text))
        .set("x", x)
        .set("y", y)
        .set("font-family", "sans-serif")
        .set("font-size", num(l.height_mm * 1.4))
        .set("fill", colour(l.layer, opts))
        .set("stroke", "none")
}

/// The sheet of `built` as an SVG document, made for `opts.profile`.
///
/// A plan that cannot be made (a hole smaller than the kerf) is a
/// design-rule error the command line reports before writing; here the
/// design is drawn as it is.
#[must_use]
pub fn to_string(built: &Built, opts: &Options) -> String {
    with_plan(
        built,
        &crate::fab::plan_or_plain(&built.sheet, &opts.profile),
        opts,
    )
}

/// The sheet of `built` drawn from a cut plan.
#[must_use]
pub fn with_plan(built: &Built, plan: &Plan, opts: &Options) -> String {
    let title = format!(
        "{} - cutfold {}",
        built.design.design.name,
        env!("CARGO_PKG_VERSION")
    );
    let page = Page::of(built);
    render(
        plan,
        page,
        &title,
        &super::json::metadata_string(built, plan),
        opts,
    )
}

/// Any sheet as an SVG document, with a title and metadata text.
#[must_use]
pub fn sheet_to_string(sheet: &Sheet, title: &str, metadata: &str, opts: &Options) -> String {
    let plan = crate::fab::plan_or_plain(sheet, &opts.profile);
    render(&plan, Page::of_sheet(sheet), title, metadata, opts)
}

/// Draws a plan on a page.
#[must_use]
pub fn render(plan: &Plan, mut page: Page, title: &str, metadata: &str, opts: &Options) -> String {
    if opts.preview {
        page.rect.y0 -= LEGEND_MM;
    }
    let f = Flip(page);
    let (w, h) = (num(page.width_mm()), num(page.height_mm()));
    let mut meta = Element::new("metadata");
    meta.assign("id", "cutfold");
    meta.append(TextNode::new(super::text::svg(metadata)));
    let mut doc = Document::new()
        .set("xmlns:inkscape", INKSCAPE_NS)
        .set("version", "1.1")
        .set("width", format!("{w}mm"))
        .set("height", format!("{h}mm"))
        .set("viewBox", format!("0 0 {w} {h}"))
        .add(Title::new(super::text::svg(title)))
        .add(meta);
    for layer in DOCUMENT_ORDER {
        let mut g = layer_group(layer, opts);
        for it in plan.items.iter().filter(|i| i.layer == layer) {
            let mut path = Path::new().set("d", path_d(&it.path, &f));
            if let Some(a) = it.fold_deg {
                path = path.set("data-fold-deg", num(a));
                if opts.profile.fold_opacity {
                    path = path.set("stroke-opacity", num((a.abs() / 180.0).clamp(0.0, 1.0)));
                }
            }
            if let Some(name) = it.what.name() {
                path = path.set("class", super::text::svg_token(name));
            }
            g = g.add(path);
        }
        for l in plan.labels.iter().filter(|l| l.layer == layer) {
            g = g.add(text(l, &f, opts));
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
        x += 10.0 + name.len() as f64 * 2.2;
    }
    g
}
