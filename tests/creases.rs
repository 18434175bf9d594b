//! One source of truth for creases: every crease the SVG and DXF draw has
//! the same assignment and angle in the FOLD file, for every template.

mod common;

use cutfold::export::{self, Page};
use kurbo::Point;
use serde_json::Value;

/// Fold lines of one SVG layer as (start, end, angle) in sheet mm.
fn svg_folds(svg: &str, layer: &str, page: &Page) -> Vec<(Point, Point, f64)> {
    let start = svg
        .find(&format!("inkscape:label=\"{layer}\""))
        .unwrap_or_else(|| panic!("no {layer} layer"));
    let body = &svg[start..svg[start..].find("</g>").unwrap() + start];
    let mut out = Vec::new();
    for line in body.lines().filter(|l| l.starts_with("<path")) {
        let d = line
            .split("d=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        let n: Vec<f64> = d
            .split([' ', 'M', 'L'])
            .filter(|t| !t.is_empty())
            .map(|t| t.parse().unwrap())
            .collect();
        assert_eq!(n.len(), 4, "{line}");
        let ang: f64 = line
            .split("data-fold-deg=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        // SVG (y-down page) back to sheet (y-up).
        let (x0, y0, h) = (page.rect.x0, page.rect.y0, page.height_mm());
        let back = |x: f64, y: f64| Point::new(x + x0, h - y + y0);
        out.push((back(n[0], n[1]), back(n[2], n[3]), ang));
    }
    out
}

fn on(p: Point, a: Point, b: Point) -> bool {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.hypot2()).clamp(0.0, 1.0);
    (a + ab * t).distance(p) < 0.02
}

#[test]
fn fold_svg_and_dxf_agree_on_every_crease_of_every_template() {
    for path in common::templates() {
        let b = common::template(&path, &[]);
        let page = Page::of(&b);
        let svg = export::svg::to_string(&b, &Default::default());
        let fold: Value = serde_json::from_str(&export::fold::to_string(&b).unwrap()).unwrap();
        let dxf =
            String::from_utf8(export::dxf::to_bytes(&b, export::dxf::Version::R2000).unwrap())
                .unwrap()
                .replace("\r\n", "\n");
        let coords: Vec<Point> = fold["vertices_coords"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| Point::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap()))
            .collect();
        let mut drawn = Vec::new();
        for (layer, letter) in [("FOLD_MOUNTAIN", "M"), ("FOLD_VALLEY", "V")] {
            let lines = svg_folds(&svg, layer, &page);
            // DXF draws the same creases on the same layer.
            let in_dxf = dxf
                .split("\n  0\n")
                .filter(|e| e.starts_with("LINE") || e.starts_with("LWPOLYLINE"))
                .filter(|e| e.contains(&format!("\n  8\n{layer}\n")))
                .count();
            assert_eq!(in_dxf, lines.len(), "{path}: {layer} in DXF vs SVG");
            for l in lines {
                drawn.push((l, letter));
            }
        }
        let mut creases = 0;
        for (k, e) in fold["edges_vertices"]
            .as_array()
            .unwrap()
            .iter()
            .enumerate()
        {
            let (a, bb) = (
                coords[e[0].as_u64().unwrap() as usize],
                coords[e[1].as_u64().unwrap() as usize],
            );
            let m = a.midpoint(bb);
            let assign = fold["edges_assignment"][k].as_str().unwrap();
            let angle = fold["edges_foldAngle"][k].as_f64().unwrap();
            let hit = drawn.iter().find(|((p, q, _), _)| on(m, *p, *q));
            match (assign, hit) {
                ("B", _) => {}
                ("F", None) => {}
                // A 0° connector: drawn on the valley layer (scored, so it
                // can flex), flat in the folded state, so F in FOLD.
                ("F", Some(((_, _, ang), l))) => {
                    assert!(
                        *ang == 0.0 && *l == "V",
                        "{path}: edge {k} is F in FOLD but drawn {l} ({ang}°) in SVG/DXF"
                    );
                    creases += 1;
                }
                (x, Some(((_, _, ang), l))) => {
                    creases += 1;
                    assert_eq!(x, *l, "{path}: edge {k} at {m:?}");
                    assert!(
                        (ang - angle).abs() < 1e-6,
                        "{path}: edge {k} {ang} vs {angle}"
                    );
                }
                (x, None) => panic!("{path}: FOLD edge {k} ({x}) at {m:?} is not drawn"),
            }
        }
        assert!(
            creases >= drawn.len(),
            "{path}: {creases} creases, {} drawn",
            drawn.len()
        );
    }
}
