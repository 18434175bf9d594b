//! Outputs read back through third-party parsers: the dxf crate's reader,
//! usvg, and (when installed, as in CI) ezdxf's strict audit.

mod common;
use cutfold::export::{self, dxf::Version, Options};
use std::collections::BTreeSet;

fn dxf_of(sets: &[&str]) -> dxf::Drawing {
    let built = common::reference(sets);
    let bytes = export::dxf::to_bytes(&built, Version::R2000).unwrap();
    dxf::Drawing::load(&mut bytes.as_slice()).expect("dxf crate reads it back")
}

#[test]
fn dxf_is_r2000_in_millimetres_with_closed_cut_polylines() {
    let d = dxf_of(&[]);
    assert_eq!(d.header.version, dxf::enums::AcadVersion::R2000);
    assert_eq!(
        d.header.default_drawing_units,
        dxf::enums::Units::Millimeters
    );
    assert_eq!(d.header.drawing_units, dxf::enums::DrawingUnits::Metric);
    let mut cut = 0;
    for e in d.entities() {
        let layer = e.common.layer.as_str();
        // ACI colour on every entity, lineweight BYLAYER (-1).
        assert!(
            e.common.color.index().is_some(),
            "{layer} entity without ACI colour"
        );
        assert_eq!(e.common.lineweight_enum_value, -1);
        if layer.starts_with("CUT_") {
            cut += 1;
            match &e.specific {
                dxf::entities::EntityType::LwPolyline(p) => assert!(p.is_closed()),
                other => panic!("{layer} holds a non-polyline {other:?}"),
            }
        }
    }
    // One outline, three tie holes, two pass holes.
    assert!(cut >= 6, "{cut} cut contours");
    let layers: BTreeSet<String> = d.layers().map(|l| l.name.clone()).collect();
    for l in [
        "CUT_INNER",
        "CUT_OUTER",
        "FOLD_MOUNTAIN",
        "FOLD_VALLEY",
        "ENGRAVE",
        "ANNOTATE",
    ] {
        assert!(layers.contains(l), "missing layer {l}");
    }
    for l in d.layers() {
        let want = match l.name.as_str() {
            "CUT_OUTER" => 1,
            "CUT_INNER" => 6,
            "FOLD_VALLEY" => 5,
            "FOLD_MOUNTAIN" => 3,
            "ENGRAVE" => 7,
            "ANNOTATE" => 2,
            _ => continue,
        };
        assert_eq!(l.color.index(), Some(want), "{}", l.name);
    }
}

#[test]
fn dxf_keeps_arcs_as_bulges() {
    let d = dxf_of(&[]);
    let bulges = d
        .entities()
        .filter_map(|e| match &e.specific {
            dxf::entities::EntityType::LwPolyline(p) => {
                Some(p.vertices.iter().filter(|v| v.bulge != 0.0).count())
            }
            _ => None,
        })
        .sum::<usize>();
    // Tie and pass holes are circles (two half-circle bulges each), the
    // contact flaps have rounded corners.
    assert!(bulges >= 10, "{bulges} bulged vertices");
}

#[test]
fn dxf_header_units_are_written() {
    let built = common::reference(&[]);
    let text = String::from_utf8(export::dxf::to_bytes(&built, Version::R2000).unwrap()).unwrap();
    let find = |var: &str| {
        let lines: Vec<&str> = text.lines().collect();
        let i = lines
            .iter()
            .position(|l| *l == var)
            .unwrap_or_else(|| panic!("{var}"));
        lines[i + 2].trim().to_string()
    };
    assert_eq!(find("$INSUNITS"), "4");
    assert_eq!(find("$MEASUREMENT"), "1");
    assert_eq!(find("$ACADVER"), "AC1015");
}

#[test]
fn no_segment_is_cut_twice() {
    let built = common::reference(&[]);
    let mut seen = BTreeSet::new();
    let mut segments = 0;
    for c in built.sheet.boundary_loops() {
        for s in c.segments() {
            let (a, b) = (cutfold::geom::point_key(s.a), cutfold::geom::point_key(s.b));
            let key = if a < b { (a, b) } else { (b, a) };
            assert!(seen.insert(key), "segment {:?} cut twice", s);
            segments += 1;
        }
    }
    assert!(segments > 20);
}

#[test]
fn svg_parses_and_renders_at_true_scale() {
    let built = common::reference(&[]);
    let text = export::svg::to_string(&built, &Options::default());
    let opt = export::png::usvg_options();
    let tree = resvg::usvg::Tree::from_str(&text, &opt).expect("usvg parses it");
    let page = export::Page::of(&built);
    // usvg sizes documents at 96 dpi: width in px = mm / 25.4 * 96.
    let px_per_mm = 96.0 / 25.4;
    assert!((tree.size().width() as f64 - page.width_mm() * px_per_mm).abs() < 0.01);
    assert!((tree.size().height() as f64 - page.height_mm() * px_per_mm).abs() < 0.01);
    // The viewBox is the page in mm, so one user unit is one millimetre.
    assert!(text.contains(&format!(
        "viewBox=\"0 0 {} {}\"",
        export::num(page.width_mm()),
        export::num(page.height_mm())
    )));
    assert!(text.contains(&format!("width=\"{}mm\"", export::num(page.width_mm()))));
    // The rendered outline spans exactly the faces' extent in mm.
    let sheet_box = built.sheet.bounding_box();
    let r = tree
        .node_by_id("CUT_OUTER")
        .expect("CUT_OUTER layer")
        .abs_bounding_box();
    // Rendered size in px at 96 dpi, back to mm.
    let (w_mm, h_mm) = (r.width() as f64 / px_per_mm, r.height() as f64 / px_per_mm);
    assert!(
        (w_mm - sheet_box.width()).abs() < 0.01,
        "{w_mm} vs {}",
        sheet_box.width()
    );
    assert!(
        (h_mm - sheet_box.height()).abs() < 0.01,
        "{h_mm} vs {}",
        sheet_box.height()
    );
}

#[test]
fn svg_layers_follow_the_conventions() {
    let built = common::reference(&[]);
    let text = export::svg::to_string(&built, &Options::default());
    assert!(text.contains("xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\""));
    assert!(!text.contains("stroke-dasharray"));
    assert!(text.contains("<metadata"));
    assert!(text.contains("\"t_osc_s\":4.2395"));
    let order: Vec<usize> = [
        "ENGRAVE",
        "FOLD_MOUNTAIN",
        "FOLD_VALLEY",
        "CUT_INNER",
        "CUT_OUTER",
        "ANNOTATE",
    ]
    .iter()
    .map(|l| {
        text.find(&format!("inkscape:label=\"{l}\""))
            .unwrap_or_else(|| panic!("{l}"))
    })
    .collect();
    assert!(
        order.windows(2).all(|w| w[0] < w[1]),
        "layer order {order:?}"
    );
    for (layer, colour) in [
        ("CUT_OUTER", "#FF0000"),
        ("CUT_INNER", "#FF00FF"),
        ("FOLD_VALLEY", "#0000FF"),
        ("FOLD_MOUNTAIN", "#00FF00"),
    ] {
        let at = text.find(&format!("inkscape:label=\"{layer}\"")).unwrap();
        let tag_start = text[..at].rfind("<g").unwrap();
        let tag = &text[tag_start..at + text[at..].find('>').unwrap()];
        assert!(
            tag.contains(&format!("stroke=\"{colour}\"")),
            "{layer}: {tag}"
        );
        assert!(tag.contains("fill=\"none\""));
        assert!(tag.contains("stroke-width=\"0.025\""));
    }
}

#[test]
fn dxf_passes_ezdxf_audit_when_available() {
    if !common::optional_reader(
        common::python_has("ezdxf"),
        "CUTFOLD_REQUIRE_EZDXF",
        "ezdxf",
    ) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let laser = cutfold::fab::Profile::built_in("laser").unwrap();
    let mut files = Vec::new();
    for t in common::templates() {
        let built = common::template(&t, &[]);
        let name = &built.design.design.name;
        let plan = cutfold::fab::plan(&built.sheet, &laser).unwrap();
        for (suffix, bytes) in [
            (
                "r2000",
                export::dxf::to_bytes(&built, Version::R2000).unwrap(),
            ),
            ("r12", export::dxf::to_bytes(&built, Version::R12).unwrap()),
            (
                "r12-bulge",
                export::dxf::plan_to_bytes_with(
                    &built,
                    &plan,
                    Version::R12,
                    export::curves::Curves::Bulge,
                )
                .unwrap(),
            ),
            (
                "r2000-arcs",
                export::dxf::plan_to_bytes_with(
                    &built,
                    &plan,
                    Version::R2000,
                    export::curves::Curves::Arcs,
                )
                .unwrap(),
            ),
            (
                "laser",
                export::dxf::plan_to_bytes(&built, &plan, Version::R2000).unwrap(),
            ),
        ] {
            let path = dir.path().join(format!("{name}-{suffix}.dxf"));
            std::fs::write(&path, bytes).unwrap();
            files.push((t.clone(), path, suffix));
        }
    }
    for (t, path, suffix) in files {
        let script = r#"
import sys, ezdxf
doc = ezdxf.readfile(sys.argv[1])
a = doc.audit()
bad = [(e.code, e.message) for e in a.errors] + [(f.code, f.message) for f in a.fixes]
kind = sys.argv[2]
if kind.startswith("r12"):
    assert doc.dxfversion == "AC1009", doc.dxfversion
else:
    assert doc.header["$INSUNITS"] == 4, doc.header["$INSUNITS"]
    assert doc.dxfversion == "AC1015", doc.dxfversion
for e in doc.modelspace():
    if e.dxf.layer.startswith("CUT_"):
        if kind in ("r12", "r2000-arcs"):
            assert e.dxftype() in ("LINE", "ARC", "CIRCLE"), (e.dxftype(), e.dxf.layer)
        else:
            want = "POLYLINE" if kind == "r12-bulge" else "LWPOLYLINE"
            assert e.dxftype() == want and e.is_closed, (e.dxftype(), e.dxf.layer)
if bad:
    print(bad); sys.exit(1)
"#;
        let out = std::process::Command::new("python3")
            .args(["-c", script, path.to_str().unwrap(), suffix])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{t}: ezdxf audit: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn svg_reads_back_at_true_scale_in_a_second_parser_when_available() {
    if !common::optional_reader(
        common::python_has("svgelements"),
        "CUTFOLD_REQUIRE_SVGELEMENTS",
        "svgelements",
    ) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for t in common::templates() {
        let built = common::template(&t, &[]);
        let path = dir.path().join("s.svg");
        std::fs::write(&path, export::svg::to_string(&built, &Options::default())).unwrap();
        let page = export::Page::of(&built);
        let bb = built.sheet.bounding_box();
        let script = r#"
import sys, svgelements as se
px = 96 / 25.4
svg = se.SVG.parse(sys.argv[1])
w, h, bw, bh = map(float, sys.argv[2:6])
assert abs(svg.width / px - w) < 0.01 and abs(svg.height / px - h) < 0.01, (svg.width / px, svg.height / px)
outer = [e for e in svg.elements() if isinstance(e, se.Group) and e.id == "CUT_OUTER"][0]
x0, y0, x1, y1 = outer.bbox()
assert abs((x1 - x0) / px - bw) < 0.05 and abs((y1 - y0) / px - bh) < 0.05, ((x1 - x0) / px, (y1 - y0) / px)
"#;
        let args =
            [page.width_mm(), page.height_mm(), bb.width(), bb.height()].map(|v| v.to_string());
        let out = std::process::Command::new("python3")
            .arg("-c")
            .arg(script)
            .arg(&path)
            .args(&args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{t}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
