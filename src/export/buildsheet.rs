//! A build sheet for people (Markdown): bill of materials, fold order,
//! wiring and the predicted period.

use super::text::markdown as md;
use super::Page;
use crate::build::Built;
use crate::model::amps;
use std::collections::VecDeque;
use std::fmt::Write;

/// Extra actuator length for the two knots, mm.
pub const KNOT_ALLOWANCE_MM: f64 = 10.0;

fn folds_in_order(built: &Built) -> Vec<usize> {
    // Breadth-first from the root face: the order in which the folded
    // state places faces, which is a workable fold order.
    let s = &built.sheet;
    let mut seen = vec![false; s.faces.len()];
    let mut used = vec![false; s.folds.len()];
    let mut order = Vec::new();
    if s.faces.is_empty() {
        return order;
    }
    seen[0] = true;
    let mut q = VecDeque::from([0usize]);
    while let Some(f) = q.pop_front() {
        for (i, fold) in s.folds.iter().enumerate() {
            if used[i] || !fold.faces.contains(&f) {
                continue;
            }
            let other = if fold.faces[0] == f {
                fold.faces[1]
            } else {
                fold.faces[0]
            };
            if seen[other] {
                continue;
            }
            used[i] = true;
            seen[other] = true;
            order.push(i);
            q.push_back(other);
        }
    }
    order
}

/// The build sheet's Markdown text. Every name and sentence from the
/// design passes through [`super::text::markdown`], so it renders as text.
#[must_use]
pub fn to_string(built: &Built) -> String {
    let d = &built.design;
    let p = &built.prediction;
    let s = &built.sheet;
    let page = Page::of(built);
    let mut o = String::new();
    let _ = writeln!(o, "# Build sheet: {}\n", md(&d.design.name));
    if !d.design.description.is_empty() {
        let _ = writeln!(o, "{}\n", md(&d.design.description));
    }
    let _ = writeln!(o, "## Prediction\n");
    let verdict = crate::model::text::verdict(&built.inputs, p, "");
    for (i, line) in verdict.lines().enumerate() {
        let _ = writeln!(o, "{}- {}", if i == 0 { "" } else { "  " }, md(line));
    }
    if let Some([a, b]) = p.half_periods_s {
        let _ = writeln!(
            o,
            "- half-periods: {a:.3} s (switch 1 pulling), {b:.3} s (switch 2)"
        );
    }
    if let Some(b) = crate::model::tolerance::band_text(&built.tolerance) {
        let _ = writeln!(o, "- {b}");
    }
    if built.inputs.switches == 1 {
        let _ = writeln!(o, "- opens above {} A", amps(p.i_min_a));
    } else {
        let _ = writeln!(
            o,
            "- current window: {} A to {} A",
            amps(p.i_min_a),
            amps(p.window_a.and_then(|w| w.1))
        );
    }
    for w in &p.warnings {
        let _ = writeln!(o, "- note: {}", md(w));
    }

    let _ = writeln!(o, "\n## Bill of materials\n");
    let _ = writeln!(o, "| item | quantity |");
    let _ = writeln!(o, "| --- | --- |");
    let _ = writeln!(
        o,
        "| {} {} mm | one sheet, at least {:.1} × {:.1} mm |",
        md(&d.material.film),
        d.material.thickness_mm,
        page.width_mm(),
        page.height_mm()
    );
    for (k, a) in built.folded_report.actuators.iter().enumerate() {
        let _ = writeln!(
            o,
            "| CSCP actuator (conductive yarn) {} | {:.2} mm between knots; cut {:.0} mm ({} to {}) |",
            k + 1,
            a.tie_length_mm,
            a.tie_length_mm + KNOT_ALLOWANCE_MM,
            md(&a.from),
            md(&a.to)
        );
    }
    super::circuit_text::materials(built, &mut o);
    let glue = s.marks.iter().filter(|m| m.name == "glue").count();
    if glue > 0 {
        let _ = writeln!(
            o,
            "| glue or double-sided tape | {glue} zones (marked `glue`) |"
        );
    }
    let r = &built.folded_report;
    if r.led_sites > 0 {
        let _ = writeln!(
            o,
            "| LEDs (3 mm) | {} ({} in array 1, {} in array 2) |",
            r.led_sites, r.led_arrays[0], r.led_arrays[1]
        );
    }

    let _ = writeln!(o, "\n## Fold order\n");
    let _ = writeln!(
        o,
        "Cut the sheet, then fold in this order (valley: top sides come together).\n"
    );
    for (n, i) in folds_in_order(built).iter().enumerate() {
        let f = &s.folds[*i];
        let (a, b) = (&s.faces[f.faces[0]], &s.faces[f.faces[1]]);
        let kind = if f.angle_deg > 0.0 {
            "valley"
        } else if f.angle_deg < 0.0 {
            "mountain"
        } else {
            "crease, leave flat"
        };
        let _ = writeln!(
            o,
            "{}. {}.{} to {}.{}: {kind} {:.0}°",
            n + 1,
            md(&a.part),
            md(&a.name),
            md(&b.part),
            md(&b.name),
            f.angle_deg.abs()
        );
    }
    let _ = writeln!(o, "\nGlue each tab on its `glue` zone. Crease each contact flap to 180° minus its bias so it springs open.");

    let _ = writeln!(o, "\n## Wiring\n");
    for (k, a) in built.folded_report.actuators.iter().enumerate() {
        let _ = writeln!(
            o,
            "- Actuator {}: bow the beam away from its contact (the rest state that pulls it taut) and tie {:.2} mm between the knots; the anchors are then {:.2} mm apart, {}.",
            k + 1,
            a.tie_length_mm,
            a.length_mm,
            if a.preload_n.abs() <= 0.01 {
                "so it is taut with no preload".to_string()
            } else {
                format!(
                    "a {:.2} mm stretch that preloads it by {:.3} N (the prediction includes it)",
                    a.stretch_mm, a.preload_n
                )
            }
        );
    }
    let _ = writeln!(
        o,
        "\nThen, in order (the wiring picture `{}.wiring.png` shows each net in its colour):\n",
        d.design.name
    );
    super::circuit_text::steps(built, &mut o);
    let _ = writeln!(o, "\n![wiring]({}.wiring.png)", d.design.name);
    let _ = writeln!(
        o,
        "\n## Files\n\n- `{0}.svg`, `{0}.dxf`: the sheet to cut\n- `{0}.json`: the full report\n- `{0}.obj`: the folded shape\n- `{0}.png`: preview\n- `{0}.wiring.svg`, `{0}.wiring.png`: the wiring picture",
        // A file-name-safe stem (checked on load) inside code spans, where
        // a backslash would show.
        d.design.name
    );
    o
}
