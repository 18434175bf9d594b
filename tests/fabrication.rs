//! Fabrication-grade output: kerf, cut order, perforations, profiles,
//! design-rule check with seeded faults, FOLD, R12, panels.

mod common;
use cutfold::export::{self, dxf::Version, Options};
use cutfold::fab::{self, drc, drc::Severity, Op, Profile};
use cutfold::geom::Contour;
use cutfold::sheet::Layer;
use std::process::Command;

fn tpl(name: &str) -> String {
    format!("{}/templates/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

fn profile(kerf: f64) -> Profile {
    Profile {
        kerf_mm: kerf,
        ..Profile::default()
    }
}

fn closed_area(items: &[fab::Item], layer: Layer) -> (f64, f64) {
    let mut area = 0.0;
    let mut perimeter = 0.0;
    for it in items.iter().filter(|i| i.layer == layer && i.path.closed) {
        let c = Contour {
            vertices: it.path.vertices.clone(),
        };
        area += c.area_mm2();
        perimeter += c.perimeter_mm();
    }
    (area, perimeter)
}

#[test]
fn kerf_grows_outlines_and_shrinks_holes_by_perimeter_times_half_kerf() {
    let b = common::reference(&[]);
    let k = 0.2;
    let p0 = fab::plan(&b.sheet, &profile(0.0)).unwrap();
    let pk = fab::plan(&b.sheet, &profile(k)).unwrap();
    let (a0, per0) = closed_area(&p0.items, Layer::CutOuter);
    let (ak, _) = closed_area(&pk.items, Layer::CutOuter);
    let grow = ak - a0;
    // Mitred corners add about k²/4 each; allow 1 %.
    assert!(
        (grow - per0 * k / 2.0).abs() < 0.01 * per0 * k / 2.0 + 0.5,
        "grew {grow}, expected ~{}",
        per0 * k / 2.0
    );
    let (h0, hper) = closed_area(&p0.items, Layer::CutInner);
    let (hk, _) = closed_area(&pk.items, Layer::CutInner);
    let shrink = h0 - hk;
    // Circles: pi r^2 - pi (r - k/2)^2 = perimeter k/2 - pi k^2/4 each.
    let circles = p0
        .items
        .iter()
        .filter(|i| i.layer == Layer::CutInner)
        .count() as f64;
    let expect = hper * k / 2.0 - circles * std::f64::consts::PI * k * k / 4.0;
    assert!(
        (shrink - expect).abs() < 1e-6,
        "shrank {shrink}, expected {expect}"
    );
    // Arcs stay arcs under the kerf.
    let bulges = pk
        .items
        .iter()
        .flat_map(|i| i.path.vertices.iter())
        .filter(|v| v.bulge != 0.0)
        .count();
    let bulges0 = p0
        .items
        .iter()
        .flat_map(|i| i.path.vertices.iter())
        .filter(|v| v.bulge != 0.0)
        .count();
    assert_eq!(bulges, bulges0);
}

#[test]
fn pierces_equal_closed_contours_and_holes_come_first() {
    for t in common::templates() {
        let b = common::template(&t, &[]);
        let plan = fab::plan(&b.sheet, &Profile::default()).unwrap();
        let s = &plan.stats;
        assert_eq!(s.pierces, s.closed_contours, "{t}");
        let closed = plan
            .items
            .iter()
            .filter(|i| i.op == Op::Cut && i.path.closed)
            .count();
        assert_eq!(s.closed_contours, closed);
        // Every inner cut comes before the outline around it.
        let last_inner = plan
            .items
            .iter()
            .rposition(|i| i.layer == Layer::CutInner)
            .unwrap();
        let first_outer = plan
            .items
            .iter()
            .position(|i| i.layer == Layer::CutOuter)
            .unwrap();
        assert!(last_inner < first_outer, "{t}");
        assert!(
            s.travel_length_mm <= s.travel_greedy_mm + 1e-9,
            "{t}: {} > {}",
            s.travel_length_mm,
            s.travel_greedy_mm
        );
        assert!(s.job_time_s > 0.0 && s.cut_length_mm > 0.0);
    }
}

#[test]
fn perforations_are_real_dashes_short_of_the_ends() {
    let b = common::reference(&[]);
    let laser = Profile::built_in("laser").unwrap();
    let plan = fab::plan(&b.sheet, &laser).unwrap();
    let dashes: Vec<&fab::Item> = plan
        .items
        .iter()
        .filter(|i| i.what == cutfold::fab::What::Perforation)
        .collect();
    assert!(dashes.len() > 20);
    for fold in &b.sheet.folds {
        for d in dashes.iter().filter(|d| d.fold_deg == Some(fold.angle_deg)) {
            let (a, e) = (d.path.start(), d.path.end());
            let on = cutfold::geom::point_segment_distance(a, fold.a, fold.b) < 1e-6;
            if on {
                for p in [a, e] {
                    assert!(p.distance(fold.a) >= laser.perforation_margin_mm - 1e-6);
                    assert!(p.distance(fold.b) >= laser.perforation_margin_mm - 1e-6);
                }
            }
        }
    }
    // Mountains (long-short) read differently from valleys (even).
    let lens = |layer: Layer| {
        let mut v: Vec<i64> = dashes
            .iter()
            .filter(|d| d.layer == layer)
            .map(|d| (d.path.length_mm() * 100.0).round() as i64)
            .collect();
        v.sort();
        v.dedup();
        v
    };
    assert!(lens(Layer::FoldMountain).len() >= 2);
    assert_eq!(lens(Layer::FoldValley).len(), 1);
    let svg = export::svg::to_string(
        &b,
        &Options {
            profile: laser,
            ..Options::default()
        },
    );
    assert!(!svg.contains("dasharray"));
}

#[test]
fn seeded_faults_are_caught_with_the_component() {
    // Two overlapping parts.
    let text = std::fs::read_to_string(tpl("oscillator"))
        .unwrap()
        .replace("parent = \"frame.left\"", "parent = \"frame.right\"");
    let src = cutfold::input::Source {
        name: "t.toml".into(),
        text,
    };
    let d = cutfold::input::load(&src, &[]).unwrap();
    let e = cutfold::build::build(&d).unwrap_err().to_string();
    assert!(
        e.contains("contact_left.post") && e.contains("contact_right.post"),
        "{e}"
    );

    // A slot narrower than the blade's minimum.
    let b = common::template(&tpl("swimmer"), &["parts.osc.frame.slot_width_mm=0.5"]);
    let f = drc::check(&b.sheet, &Profile::built_in("blade").unwrap(), None);
    let hit = f
        .iter()
        .find(|f| f.rule == "narrow-feature")
        .expect("narrow slot found");
    assert_eq!(hit.part, "osc.frame");
    assert_eq!(hit.severity, Severity::Error);
    assert!(
        hit.message.contains("guide_slot") && hit.message.contains("0.8"),
        "{}",
        hit.message
    );

    // A fold that crosses a hole.
    let mut b = common::reference(&[]);
    let fold = b.sheet.folds[0].clone();
    let mid = fold.a.midpoint(fold.b);
    b.sheet.holes.push(cutfold::sheet::Hole {
        part: "frame".into(),
        name: "seeded".into(),
        face: fold.faces[0],
        contour: Contour::circle(mid, 1.0),
    });
    let f = drc::check(&b.sheet, &Profile::default(), None);
    let hit = f
        .iter()
        .find(|f| f.rule == "fold-crosses-hole")
        .expect("fold over hole found");
    assert_eq!(hit.part, fold.part);

    // An open contour: a hole whose path lost its closing segment.
    let b = common::reference(&[]);
    let mut plan = fab::plan(&b.sheet, &Profile::default()).unwrap();
    assert!(drc::check_plan(&plan, &Profile::default()).is_empty());
    let it = plan
        .items
        .iter_mut()
        .find(|i| i.what == cutfold::fab::What::Hole("pass".into()))
        .unwrap();
    it.path.closed = false;
    let f = drc::check_plan(&plan, &Profile::default());
    assert_eq!(f.len(), 1, "{f:?}");
    assert_eq!(f[0].rule, "open-contour");
    assert!(f[0].part.starts_with("contact_"), "{}", f[0].part);
    // A face moved onto its neighbour: overlap, named.
    let mut b = common::reference(&[]);
    b.sheet.faces[1].outline.vertices[2].p.x += 0.5;
    let f = drc::check(&b.sheet, &Profile::default(), None);
    assert!(
        f.iter().any(|f| f.rule == "overlap" && f.part == "frame"),
        "{f:?}"
    );

    // A clean design has no errors.
    let b = common::reference(&[]);
    for p in cutfold::fab::profile::BUILT_IN {
        let f = drc::check(
            &b.sheet,
            &Profile::built_in(p).unwrap(),
            Some((300.0, 300.0)),
        );
        assert!(
            f.iter().all(|f| f.severity != Severity::Error),
            "{p}: {f:?}"
        );
    }
    // Too small a stock.
    let f = drc::check(&b.sheet, &Profile::default(), Some((100.0, 100.0)));
    assert!(f.iter().any(|f| f.rule == "stock"));
}

#[test]
fn hole_smaller_than_the_kerf_is_a_clear_error() {
    let b = common::reference(&["parts.anchors.hole_diameter_mm=0.3"]);
    let e = fab::plan(&b.sheet, &profile(0.4)).unwrap_err();
    assert!(
        e.to_string().contains("too small for a kerf of 0.4 mm"),
        "{e}"
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("k.toml"), "name = \"fat\"\nkerf_mm = 0.4\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_cutfold"))
        .args([
            "build",
            "--set",
            "parts.anchors.hole_diameter_mm=0.3",
            "--profile",
            "k.toml",
            "-o",
            "o",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!dir.path().join("o").exists());
    let o = Command::new(env!("CARGO_BIN_EXE_cutfold"))
        .args([
            "check",
            "--set",
            "parts.frame.slot_length_mm=8",
            "--set",
            "parts.frame.slot_width_mm=0.5",
            "--profile",
            "blade",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stdout).contains("narrow-feature"));
}

#[test]
fn custom_profile_errors_have_positions() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("p.toml"), "name = \"x\"\nkerf_mm = -1\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_cutfold"))
        .args(["build", "--profile", "p.toml", "-o", "o"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("p.toml:2:1") && err.contains("kerf_mm"),
        "{err}"
    );
}

fn fold_doc(t: &str) -> serde_json::Value {
    let b = common::template(t, &[]);
    serde_json::from_str(&export::fold::to_string(&b).unwrap()).unwrap()
}

#[test]
fn fold_files_are_well_formed() {
    for t in common::templates() {
        let g = fold_doc(&t);
        for k in [
            "file_spec",
            "file_creator",
            "file_classes",
            "frame_classes",
            "frame_attributes",
            "frame_unit",
        ] {
            assert!(!g[k].is_null(), "{t}: {k}");
        }
        assert_eq!(g["frame_unit"], "mm");
        assert_eq!(g["file_classes"][0], "singleModel");
        assert_eq!(g["frame_classes"][0], "creasePattern");
        // An oscillator has a period; a single switch a delay.
        assert!(
            g["cutfold:period_s"].is_number() != g["cutfold:delay_s"].is_number(),
            "{t}"
        );
        let v = g["vertices_coords"].as_array().unwrap().len();
        let e = g["edges_vertices"].as_array().unwrap();
        let f = g["faces_vertices"].as_array().unwrap();
        // Unique edges.
        let mut seen = std::collections::BTreeSet::new();
        for ed in e {
            let (a, b) = (ed[0].as_u64().unwrap(), ed[1].as_u64().unwrap());
            assert!(seen.insert((a.min(b), a.max(b))), "{t}: duplicate edge");
        }
        // A disc with h holes: V - E + F = 1 - h.
        let b = common::template(&t, &[]);
        let holes = b.sheet.holes.len() as i64
            + b.sheet
                .boundary_loops()
                .iter()
                .filter(|c| !c.is_ccw())
                .count() as i64;
        assert_eq!(
            v as i64 - e.len() as i64 + f.len() as i64,
            1 - holes,
            "{t}: Euler characteristic"
        );
        let asg: Vec<&str> = g["edges_assignment"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_str().unwrap())
            .collect();
        let ang: Vec<f64> = g["edges_foldAngle"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        for (a, x) in asg.iter().zip(&ang) {
            match *a {
                // A crease that rests flat (a flexible connector) is an
                // unfolded valley, as SVG and DXF draw it.
                "V" => assert!(*x >= 0.0),
                "M" => assert!(*x < 0.0),
                "B" | "F" => assert_eq!(*x, 0.0),
                other => panic!("{t}: assignment {other}"),
            }
        }
    }
}

#[test]
fn fold_files_pass_the_reference_libraries_when_available() {
    let modules = std::env::var("CUTFOLD_NODE_MODULES").ok();
    let have = modules
        .as_ref()
        .is_some_and(|m| std::path::Path::new(m).join("rabbit-ear").exists());
    if !common::optional_reader(have, "CUTFOLD_REQUIRE_FOLDJS", "rabbit-ear and fold") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for t in common::templates() {
        let b = common::template(&t, &[]);
        let p = dir.path().join(format!("{}.fold", b.design.design.name));
        std::fs::write(&p, export::fold::to_string(&b).unwrap()).unwrap();
        files.push(p);
    }
    let o = Command::new("node")
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fold_check.js"))
        .args(&files)
        .env("NODE_PATH", modules.unwrap())
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn r12_dxf_reads_back() {
    for t in common::templates() {
        let b = common::template(&t, &[]);
        let plan = fab::plan(&b.sheet, &Profile::default()).unwrap();
        let bytes = export::dxf::plan_to_bytes(&b, &plan, Version::R12).unwrap();
        let text = String::from_utf8(bytes.clone()).unwrap();
        assert!(text.contains("AC1009"));
        assert!(
            !text.contains("AcDb"),
            "{t}: R12 must not carry subclass markers"
        );
        let d = dxf::Drawing::load(&mut bytes.as_slice()).unwrap_or_else(|e| panic!("{t}: {e}"));
        // LINE, ARC and CIRCLE only by default: old cutter software and
        // OpenSCAD read no POLYLINE.
        use dxf::entities::EntityType as E;
        for e in d.entities() {
            assert!(
                matches!(
                    e.specific,
                    E::Line(_) | E::Arc(_) | E::Circle(_) | E::Text(_)
                ),
                "{t}: {:?}",
                e.specific
            );
        }
        let circles = d
            .entities()
            .filter(|e| matches!(e.specific, E::Circle(_)))
            .count();
        let holes = plan
            .items
            .iter()
            .filter(|i| i.path.closed && i.path.vertices.len() == 2)
            .count();
        assert_eq!(circles, holes, "{t}");
        // With bulges, one POLYLINE per closed contour.
        let bytes =
            export::dxf::plan_to_bytes_with(&b, &plan, Version::R12, export::curves::Curves::Bulge)
                .unwrap();
        let d = dxf::Drawing::load(&mut bytes.as_slice()).unwrap_or_else(|e| panic!("{t}: {e}"));
        let polylines = d
            .entities()
            .filter(|e| matches!(e.specific, E::Polyline(_)))
            .count();
        // Closed contours and the open routes of the CONDUCTOR layer that
        // bend (a straight one is a LINE).
        let closed = plan
            .items
            .iter()
            .filter(|i| !i.path.is_straight_line())
            .count();
        assert_eq!(polylines, closed, "{t}");
    }
}

#[test]
fn every_profile_and_format_reads_back() {
    let b = common::template(&tpl("swimmer"), &[]);
    for p in cutfold::fab::profile::BUILT_IN {
        let opts = Options {
            profile: Profile::built_in(p).unwrap(),
            ..Options::default()
        };
        let files = export::render_all(&b, &opts).unwrap();
        for (name, bytes) in &files {
            if name.ends_with(".svg") {
                let svg = String::from_utf8(bytes.clone()).unwrap();
                resvg::usvg::Tree::from_str(&svg, &export::png::usvg_options())
                    .unwrap_or_else(|e| panic!("{p}: {e}"));
            }
            if name.ends_with(".dxf") {
                dxf::Drawing::load(&mut bytes.as_slice()).unwrap_or_else(|e| panic!("{p}: {e}"));
            }
        }
        if *p == "origami-sim" {
            let svg = String::from_utf8(files[0].1.clone()).unwrap();
            assert!(
                svg.contains("stroke-opacity=\"0.5\""),
                "fold angle as opacity"
            );
        }
        if *p == "blade" {
            let plan = fab::plan(&b.sheet, &opts.profile).unwrap();
            assert!(
                plan.items
                    .iter()
                    .any(|i| i.what == cutfold::fab::What::Hatch),
                "blade hatches engrave zones"
            );
        }
    }
}

/// Stroke colour and width of each layer group of an SVG, in file order.
fn layer_strokes(svg: &str) -> Vec<(String, String, String)> {
    let attr = |tag: &str, name: &str| -> String {
        let key = format!(" {name}=\"");
        tag.split(&key)
            .nth(1)
            .and_then(|rest| rest.split('"').next())
            .unwrap_or("")
            .to_string()
    };
    svg.split("<g ")
        .skip(1)
        .map(|g| g.split('>').next().unwrap_or(""))
        .filter(|tag| tag.contains("inkscape:groupmode=\"layer\""))
        .map(|tag| {
            (
                attr(tag, "id"),
                attr(tag, "stroke"),
                attr(tag, "stroke-width"),
            )
        })
        .collect()
}

#[test]
fn each_profile_draws_its_layers_in_its_colours_and_stroke() {
    // What a cutter's or a simulator's import keys on: Origami Simulator
    // reads mountain red, valley blue, outer cut black and inner cut
    // green; the print profile draws 0.2 mm lines, engraving grey and
    // notes black; plain keeps the layer colours at a hairline.
    let b = common::reference(&[]);
    let strokes = |p: &str| {
        let opts = Options {
            profile: Profile::built_in(p).unwrap(),
            ..Options::default()
        };
        let files = export::render_all(&b, &opts).unwrap();
        let (_, svg) = files.iter().find(|(n, _)| n.ends_with(".svg")).unwrap();
        layer_strokes(&String::from_utf8(svg.clone()).unwrap())
    };
    let of = |v: &[(String, String, String)], layer: &str| -> (String, String) {
        let (_, c, w) = v.iter().find(|(id, _, _)| id == layer).unwrap();
        (c.clone(), w.clone())
    };
    let pair = |c: &str, w: &str| (c.to_string(), w.to_string());
    let sim = strokes("origami-sim");
    assert_eq!(of(&sim, "FOLD_MOUNTAIN"), pair("#FF0000", "0.025"));
    assert_eq!(of(&sim, "FOLD_VALLEY"), pair("#0000FF", "0.025"));
    assert_eq!(of(&sim, "CUT_OUTER"), pair("#000000", "0.025"));
    assert_eq!(of(&sim, "CUT_INNER"), pair("#00FF00", "0.025"));
    let print = strokes("print");
    assert!(print.iter().all(|(_, _, w)| w == "0.2"), "{print:?}");
    assert_eq!(of(&print, "ENGRAVE"), pair("#808080", "0.2"));
    assert_eq!(of(&print, "ANNOTATE"), pair("#000000", "0.2"));
    assert_eq!(of(&print, "CUT_OUTER"), pair("#FF0000", "0.2"));
    let plain = strokes("plain");
    assert_eq!(of(&plain, "CUT_OUTER"), pair("#FF0000", "0.025"));
    assert_eq!(of(&plain, "CUT_INNER"), pair("#FF00FF", "0.025"));
    assert_eq!(of(&plain, "ENGRAVE"), pair("#000000", "0.025"));
}

#[test]
fn twenty_oscillators_on_300_mm_stock_do_not_overlap() {
    let b = common::reference(&[]);
    let panel =
        cutfold::panel::place(std::slice::from_ref(&b.sheet), 20, (300.0, 300.0), 3.0).unwrap();
    assert_eq!(panel.placements.len(), 20);
    assert!(
        panel.utilisation > 0.2 && panel.utilisation < 1.0,
        "{}",
        panel.utilisation
    );
    for st in &panel.stocks {
        let faces: Vec<cutfold::sheet::Face> = st
            .sheets
            .iter()
            .enumerate()
            .flat_map(|(k, s)| {
                s.faces.iter().map(move |f| cutfold::sheet::Face {
                    part: format!("copy{k}.{}", f.part),
                    ..f.clone()
                })
            })
            .collect();
        cutfold::compose::check_overlaps(&faces).expect("no overlap between copies");
        for s in &st.sheets {
            let bb = s.bounding_box();
            assert!(
                bb.x0 >= -1e-9 && bb.y0 >= -1e-9 && bb.x1 <= 300.0 + 1e-9 && bb.y1 <= 300.0 + 1e-9
            );
        }
    }
    // A part larger than the stock says so.
    let e = cutfold::panel::place(&[b.sheet], 1, (100.0, 100.0), 3.0).unwrap_err();
    assert!(e.contains("does not fit"), "{e}");
}

#[test]
fn holding_tabs_leave_bridges_in_the_outline() {
    let b = common::reference(&[]);
    let p = Profile {
        tabs: 3,
        tab_mm: 0.5,
        ..Profile::default()
    };
    let plan = fab::plan(&b.sheet, &p).unwrap();
    let pieces: Vec<&fab::Item> = plan
        .items
        .iter()
        .filter(|i| i.layer == Layer::CutOuter)
        .collect();
    assert_eq!(pieces.len(), 3);
    assert!(pieces.iter().all(|i| !i.path.closed));
    let plain = fab::plan(&b.sheet, &Profile::default()).unwrap();
    let full: f64 = plain
        .items
        .iter()
        .filter(|i| i.layer == Layer::CutOuter)
        .map(|i| i.path.length_mm())
        .sum();
    let cut: f64 = pieces.iter().map(|i| i.path.length_mm()).sum();
    assert!((full - cut - 1.5).abs() < 1e-6, "{full} - {cut}");
    assert!(drc::check_plan(&plan, &p).is_empty());
}
