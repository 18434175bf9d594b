//! The circuit on the sheet: every template's netlist in both states, the
//! seeded faults `cutfold check` must catch, the LED panel's arrays and
//! resistors, the wiring picture and the CONDUCTOR layer in the files.

mod common;

use cutfold::components::led_panel::{e24_at_least, LedPanel};
use cutfold::export::{self, Options};
use std::path::{Path, PathBuf};
use std::process::Command;

fn tpl(name: &str) -> String {
    format!("{}/templates/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

fn check(template: &str, sets: &[&str]) -> (i32, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_cutfold"));
    cmd.arg("check").arg(template);
    for s in sets {
        cmd.arg("--set").arg(s);
    }
    let o = cmd.output().unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    (o.status.code().unwrap_or(-1), text)
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cutfold-circuit-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The oscillator template with `extra` TOML appended, in a scratch folder.
fn oscillator_with(name: &str, extra: &str) -> String {
    let text = std::fs::read_to_string(tpl("oscillator")).unwrap();
    let path = scratch(name).join("oscillator.toml");
    std::fs::write(&path, format!("{text}\n{extra}\n")).unwrap();
    path.display().to_string()
}

#[test]
fn every_template_reports_both_states_without_shorts() {
    for t in common::templates() {
        let b = common::template(&t, &[]);
        let json = export::json::report(&b);
        let c = &json["circuit"];
        let states = c["states"].as_array().unwrap();
        assert_eq!(states.len(), 2, "{t}");
        assert_eq!(
            c["shorts"].as_array().unwrap().len(),
            0,
            "{t}: {}",
            c["shorts"]
        );
        assert!(
            b.circuit_findings.is_empty(),
            "{t}: {:?}",
            b.circuit_findings
        );
        let oscillators = b.oscillators.len().max(1);
        for (k, s) in states.iter().enumerate() {
            let closed: Vec<u64> = s["closed"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_u64().unwrap())
                .collect();
            if b.inputs.switches == 2 {
                // Each oscillator closes exactly one switch per state: the
                // one whose actuator the state pulls taut.
                assert_eq!(closed, vec![k as u64 + 1; oscillators], "{t} {}", s["name"]);
                assert_eq!(s["powered"].as_array().unwrap().len(), oscillators, "{t}");
            } else {
                assert_eq!(closed.len(), usize::from(k == 0), "{t}: {closed:?}");
            }
            for x in s["connects"].as_array().unwrap() {
                assert!(x["overlap_mm2"].as_f64().unwrap() > 10.0, "{t}: {x}");
            }
        }
    }
}

#[test]
fn a_pad_on_the_side_that_does_not_touch_fails_the_check() {
    let (code, text) = check(&tpl("oscillator"), &["parts.contact_right.pad_side=top"]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("[pads-meet]") && text.contains("contact_right.post_pad"),
        "{text}"
    );
    // The side the fold brings together passes.
    let (code, text) = check(&tpl("oscillator"), &["parts.contact_right.pad_side=back"]);
    assert_eq!(code, 0, "{text}");
}

#[test]
fn a_route_across_the_ground_pad_is_a_short() {
    let b = common::reference(&[]);
    let c = &b.sheet.conductors;
    let gnd = &c.pads[c.pad("contact_right", "post_pad").unwrap()];
    let r = gnd.outline.bounding_box();
    let y = r.y0 + 1.0;
    let extra = format!(
        "[[circuit.routes]]\nnet = \"V+\"\nside = \"back\"\npoints_mm = [[{}, {y}], [{}, {y}]]\n",
        r.x0 - 2.0,
        r.x1 + 2.0
    );
    let (code, text) = check(&oscillator_with("short", &extra), &[]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("[short]") && text.contains("GND") && text.contains("contact_right.post_pad"),
        "{text}"
    );
}

#[test]
fn a_pad_with_no_route_is_floating() {
    let b = common::reference(&[]);
    let base = b.sheet.faces.iter().find(|f| f.name == "base").unwrap();
    let at = base.outline.bounding_box().center();
    let extra = format!(
        "[[circuit.pads]]\nname = \"spare\"\nnet = \"GND\"\nsize_mm = 3.0\nat_mm = [{}, {}]\n",
        at.x, at.y
    );
    let (code, text) = check(&oscillator_with("floating", &extra), &[]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("[floating]") && text.contains("spare"),
        "{text}"
    );
}

#[test]
fn resistors_follow_from_v_led_and_the_led_data() {
    for sets in [
        vec![],
        vec![
            "parts.panel.v_led_v=9.0",
            "parts.panel.led_forward_v=3.0",
            "parts.panel.led_current_a=0.02",
        ],
    ] {
        let b = common::template(&tpl("led-flasher"), &sets);
        let p = &b.parts["panel"];
        let (v, vf, i) = (
            p["v_led_v"].as_f64().unwrap(),
            p["led_forward_v"].as_f64().unwrap(),
            p["led_current_a"].as_f64().unwrap(),
        );
        let loads = &b.sheet.conductors.loads;
        let md = export::buildsheet::to_string(&b);
        let mut n = 0;
        for r in loads.iter().filter(|l| l.name.starts_with('R')) {
            let (array, col) = r.name[1..].split_once('.').unwrap();
            let m = loads
                .iter()
                .filter(|l| {
                    l.name.starts_with(&format!("LED array {array} "))
                        && l.name.ends_with(&format!("c{col}"))
                })
                .count();
            let want = e24_at_least((v - vf) / (m as f64 * i));
            assert_eq!(r.ohm, want, "{}: {m} LEDs", r.name);
            assert!(
                md.contains(&format!("{} {:.0} Ω", r.name, want)),
                "{}",
                r.name
            );
            n += 1;
        }
        assert!(n > 0);
    }
    // The paper's 5.1 V, 2.1 V and 10 mA: two LEDs share 150 Ω.
    assert_eq!(e24_at_least(3.0 / 0.02), 150.0);
    assert_eq!(e24_at_least(3.0 / 0.07), 43.0);
}

/// Lit dots of an array picture, as (x, y) in SVG units.
fn dots(svg: &str) -> Vec<(f64, f64)> {
    svg.lines()
        .filter(|l| l.starts_with("<circle"))
        .map(|l| {
            let attr = |k: &str| -> f64 {
                let i = l.find(&format!("{k}=\"")).unwrap() + k.len() + 2;
                l[i..].split('"').next().unwrap().parse().unwrap()
            };
            (attr("cx"), attr("cy"))
        })
        .collect()
}

#[test]
fn each_led_array_alone_draws_one_pose() {
    let b = common::template(&tpl("led-flasher"), &[]);
    let panel = LedPanel::default();
    let pitch = b.parts["panel"]["pitch_mm"].as_f64().unwrap();
    for (k, pose) in [(1u32, &panel.pose_1), (2, &panel.pose_2)] {
        let svg = export::wiring::led_array_svg(&b, k).unwrap();
        let d = dots(&svg);
        let (x0, y0) = d.iter().fold((f64::INFINITY, f64::INFINITY), |(a, c), p| {
            (a.min(p.0), c.min(p.1))
        });
        // Back onto the pose's grid: every lit dot is an `o`, every `o` lit.
        let cells: std::collections::BTreeSet<(i64, i64)> = d
            .iter()
            .map(|p| {
                (
                    ((p.1 - y0) / pitch).round() as i64,
                    ((p.0 - x0) / pitch).round() as i64,
                )
            })
            .collect();
        let mut want = std::collections::BTreeSet::new();
        let c0 = pose.iter().filter_map(|r| r.find('o')).min().unwrap() as i64;
        for (j, row) in pose.iter().enumerate() {
            for (i, ch) in row.chars().enumerate() {
                if ch == 'o' {
                    want.insert((j as i64, i as i64 - c0));
                }
            }
        }
        assert_eq!(cells, want, "array {k}");
        let png = cutfold::export::png::rasterise(&svg, "led-array.png").unwrap();
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("docs/img/led-array-{k}.png"));
        if std::env::var_os("CUTFOLD_BLESS").is_some() {
            std::fs::write(&path, &png).unwrap();
        } else {
            let have = std::fs::read(&path).unwrap_or_default();
            assert!(
                have == png,
                "{} is stale: CUTFOLD_BLESS=1 cargo test --test circuit",
                path.display()
            );
        }
    }
}

#[test]
fn every_template_has_a_wiring_picture_linked_from_its_build_sheet() {
    for t in common::templates() {
        let b = common::template(&t, &[]);
        let stem = &b.design.design.name;
        let files = export::render_all(&b, &Options::default()).unwrap();
        let get = |n: &str| files.iter().find(|f| f.0 == n).map(|f| f.1.clone());
        let svg = String::from_utf8(get(&format!("{stem}.wiring.svg")).unwrap()).unwrap();
        assert!(svg.contains("id=\"copper\"") && svg.contains("V+"), "{t}");
        let png = get(&format!("{stem}.wiring.png")).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{t}");
        let md = String::from_utf8(get(&format!("{stem}.md")).unwrap()).unwrap();
        assert!(md.contains(&format!("]({stem}.wiring.png)")), "{t}");
        assert!(md.contains("V+: `") || md.contains("V+`"), "{t}");
        assert!(
            md.contains("Leads for") && md.contains("Check in state_1"),
            "{t}"
        );
    }
}

#[test]
fn svg_dxf_and_png_carry_the_conductor_layer_and_fold_does_not() {
    let b = common::reference(&[]);
    let files = export::render_all(&b, &Options::default()).unwrap();
    let text =
        |n: &str| String::from_utf8_lossy(&files.iter().find(|f| f.0 == n).unwrap().1).into_owned();
    let svg = text("oscillator.svg");
    let g = svg.split("inkscape:label=\"CONDUCTOR\"").nth(1).unwrap();
    let g = &g[..g.find("</g>").unwrap()];
    assert!(
        g.contains("stroke=\"#FF8000\"") && g.matches("<path").count() > 10,
        "{g}"
    );
    let dxf = text("oscillator.dxf");
    assert!(dxf.contains("\nCONDUCTOR\r\n") || dxf.contains("\nCONDUCTOR\n"));
    assert!(!text("oscillator.fold").contains("CONDUCTOR"));
    // The preview PNG is drawn from the same plan, legend included.
    assert!(files.iter().any(|f| f.0 == "oscillator.png"));
    // A profile that omits the layer leaves it empty.
    let opts = Options {
        profile: cutfold::fab::Profile::built_in("origami-sim").unwrap(),
        ..Options::default()
    };
    let svg = export::svg::to_string(&b, &opts);
    let g = svg.split("inkscape:label=\"CONDUCTOR\"").nth(1).unwrap();
    let g = &g[..g.find("inkscape:label").unwrap_or(g.len())];
    assert_eq!(g.matches("<path").count(), 0, "{g}");
}
