//! The wiring picture: the sheet in grey with its copper coloured by net
//! (routes on the back drawn dashed), each terminal named, and a legend of
//! the nets; and the LED arrays drawn one at a time, each lit site a dot,
//! to see that each array alone draws its figure. For people, not cutters.

use super::svg::{path_d, Flip};
use super::{num, Page};
use crate::build::Built;
use crate::fab::FabPath;
use crate::geom::Vertex;
use crate::sheet::conductor::{LoadKind, Side};
use kurbo::{Point, Rect};
use std::fmt::Write;

/// Net colours, in the order nets are first named: V+, GND and the
/// switches' outputs get the first ones by name.
const PALETTE: [&str; 10] = [
    "#D62728", "#1F1F1F", "#1F77B4", "#2CA02C", "#9467BD", "#FF7F0E", "#8C564B", "#E377C2",
    "#17BECF", "#BCBD22",
];

/// Height of one legend line, mm.
const LINE_MM: f64 = 4.0;

fn colour_of(net: &str, order: &[String]) -> &'static str {
    let bare = net.rsplit_once('/').map_or(net, |p| p.1);
    let fixed = ["V+", "GND", "switch 1 out", "switch 2 out", "V_LED"];
    if let Some(k) = fixed.iter().position(|f| *f == bare) {
        return PALETTE[k];
    }
    let k = order.iter().position(|n| n == net).unwrap_or(0);
    PALETTE[5 + k % (PALETTE.len() - 5)]
}

fn open_path(points: &[Point]) -> FabPath {
    FabPath {
        vertices: points.iter().map(|&p| Vertex { p, bulge: 0.0 }).collect(),
        closed: false,
    }
}

fn header(page: &Page, title: &str) -> String {
    let (w, h) = (num(page.width_mm()), num(page.height_mm()));
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{w}mm\" height=\"{h}mm\" viewBox=\"0 0 {w} {h}\">\n<title>{}</title>\n<rect x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"#FFFFFF\"/>\n",
        super::text::svg(title)
    )
}

/// The sheet's cut lines and folds in grey.
fn sheet_lines(built: &Built, f: &Flip, out: &mut String) {
    let s = &built.sheet;
    let _ = writeln!(
        out,
        "<g id=\"sheet\" fill=\"none\" stroke=\"#A0A0A0\" stroke-width=\"0.2\">"
    );
    for c in s.boundary_loops() {
        let _ = writeln!(out, "<path d=\"{}\"/>", path_d(&FabPath::closed(c), f));
    }
    for h in &s.holes {
        let _ = writeln!(
            out,
            "<path d=\"{}\"/>",
            path_d(&FabPath::closed(h.contour.clone()), f)
        );
    }
    for fold in &s.folds {
        let _ = writeln!(
            out,
            "<path d=\"{}\" stroke=\"#D0D0D0\"/>",
            path_d(&FabPath::line(fold.a, fold.b), f)
        );
    }
    let _ = writeln!(out, "</g>");
}

/// The wiring picture of `built` as SVG.
#[must_use]
pub fn to_string(built: &Built) -> String {
    let s = &built.sheet;
    let c = &s.conductors;
    let mut nets: Vec<String> = Vec::new();
    for n in c
        .pads
        .iter()
        .map(|p| &p.net)
        .chain(c.routes.iter().map(|r| &r.net))
    {
        if !nets.contains(n) {
            nets.push(n.clone());
        }
    }
    let mut page = Page::of(built);
    page.rect.y0 -= LINE_MM * (nets.len() as f64 + 2.5);
    let f = Flip(page);
    let mut out = header(&page, &format!("{} - wiring", built.design.design.name));
    sheet_lines(built, &f, &mut out);
    let dash = |side: Side| {
        if side == Side::Back {
            " stroke-dasharray=\"1 0.6\""
        } else {
            ""
        }
    };
    let _ = writeln!(out, "<g id=\"copper\">");
    for p in &c.pads {
        let col = colour_of(&p.net, &nets);
        for contour in std::iter::once(&p.outline).chain(&p.cutouts) {
            let _ = writeln!(
                out,
                "<path d=\"{}\" fill=\"{col}\" fill-opacity=\"0.3\" stroke=\"{col}\" stroke-width=\"0.25\"{}/>",
                path_d(&FabPath::closed(contour.clone()), &f),
                dash(p.side)
            );
        }
    }
    for r in &c.routes {
        let col = colour_of(&r.net, &nets);
        let _ = writeln!(
            out,
            "<path d=\"{}\" fill=\"none\" stroke=\"{col}\" stroke-width=\"{}\" stroke-linecap=\"round\" stroke-linejoin=\"round\" stroke-opacity=\"0.85\"{}/>",
            path_d(&open_path(&r.points), &f),
            num(r.width_mm),
            dash(r.side)
        );
    }
    let _ = writeln!(
        out,
        "</g>\n<g id=\"terminals\" font-family=\"sans-serif\" font-size=\"2.2\">"
    );
    for p in c.pads.iter().filter(|p| p.terminal) {
        let b = p.outline.bounding_box();
        let (x, y) = f.p(Point::new(b.x1 + 0.6, b.center().y - 0.8));
        let _ = writeln!(
            out,
            "<text x=\"{x}\" y=\"{y}\" fill=\"{}\">{}</text>",
            colour_of(&p.net, &nets),
            super::text::svg(&p.name)
        );
    }
    let _ = writeln!(
        out,
        "</g>\n<g id=\"legend\" font-family=\"sans-serif\" font-size=\"2.8\">"
    );
    let circuit = &built.circuit;
    let (nx, ny) = f.p(Point::new(
        page.rect.x0 + super::PAGE_MARGIN_MM,
        page.rect.y0 + LINE_MM * (nets.len() as f64 + 1.5),
    ));
    let _ = writeln!(
        out,
        "<text x=\"{nx}\" y=\"{ny}\" fill=\"#000000\">Nets (dashed: copper on the back of the film)</text>"
    );
    for (k, n) in nets.iter().enumerate() {
        let y = page.rect.y0 + LINE_MM * (nets.len() as f64 - k as f64 + 0.5);
        let x0 = page.rect.x0 + super::PAGE_MARGIN_MM;
        let col = colour_of(n, &nets);
        let (a, b) = (
            f.p(Point::new(x0, y + 1.0)),
            f.p(Point::new(x0 + 6.0, y + 1.0)),
        );
        let info = circuit.nets.iter().find(|x| &x.name == n);
        let terms = info.map_or(0, |i| i.terminals.len());
        let len = info.map_or(0.0, |i| i.route_length_mm);
        let _ = writeln!(
            out,
            "<path d=\"M{} {} L{} {}\" stroke=\"{col}\" stroke-width=\"1\"/>",
            a.0, a.1, b.0, b.1
        );
        let (tx, ty) = f.p(Point::new(x0 + 8.0, y));
        let _ = writeln!(
            out,
            "<text x=\"{tx}\" y=\"{ty}\" fill=\"#000000\">{} - {terms} terminal(s), {len:.0} mm of route</text>",
            super::text::svg(n)
        );
    }
    let _ = writeln!(out, "</g>\n</svg>");
    out
}

/// The wiring picture as PNG.
pub fn to_png(built: &Built) -> Result<Vec<u8>, crate::error::Error> {
    super::png::rasterise(
        &to_string(built),
        &format!("{}.wiring.png", built.design.design.name),
    )
}

/// LED array `k` (1 or 2) alone: the panels' outlines and each of its LEDs
/// as a lit dot, `None` without LEDs.
#[must_use]
pub fn led_array_svg(built: &Built, k: u32) -> Option<String> {
    let c = &built.sheet.conductors;
    let prefix = format!("LED array {k} ");
    let mut lit = Vec::new();
    let mut parts: Vec<&str> = Vec::new();
    for l in c.loads.iter().filter(|l| l.kind == LoadKind::Led) {
        if !parts.contains(&l.part.as_str()) {
            parts.push(&l.part);
        }
        if !l.name.starts_with(&prefix) {
            continue;
        }
        let centre = |e: &(String, String)| {
            c.pad(&e.0, &e.1)
                .map(|i| c.pads[i].outline.bounding_box().center())
        };
        if let (Some(a), Some(b)) = (centre(&l.ends[0]), centre(&l.ends[1])) {
            lit.push(a.midpoint(b));
        }
    }
    if lit.is_empty() {
        return None;
    }
    let faces: Vec<_> = built
        .sheet
        .faces
        .iter()
        .filter(|f| parts.contains(&f.part.as_str()))
        .collect();
    let bb = faces
        .iter()
        .map(|f| f.outline.bounding_box())
        .reduce(|a, b| a.union(b))?;
    let page = Page {
        rect: Rect::new(bb.x0 - 3.0, bb.y0 - 3.0, bb.x1 + 3.0, bb.y1 + 3.0),
    };
    let f = Flip(page);
    let mut out = header(
        &page,
        &format!("{} - LED array {k}", built.design.design.name),
    );
    let _ = writeln!(
        out,
        "<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"#101010\"/>",
        num(page.width_mm()),
        num(page.height_mm())
    );
    for face in faces {
        let _ = writeln!(
            out,
            "<path d=\"{}\" fill=\"#202020\" stroke=\"#606060\" stroke-width=\"0.3\"/>",
            path_d(&FabPath::closed(face.outline.clone()), &f)
        );
    }
    for p in lit {
        let (x, y) = f.p(p);
        let _ = writeln!(
            out,
            "<circle cx=\"{x}\" cy=\"{y}\" r=\"1.5\" fill=\"#40FF60\"/>"
        );
    }
    let _ = writeln!(out, "</svg>");
    Some(out)
}
