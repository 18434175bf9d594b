//! The build sheet's circuit: copper and parts in the bill of materials,
//! and the wiring steps in order (tape, leads, parts, what each state
//! closes).

use super::text::markdown as md;
use crate::build::Built;
use crate::sheet::conductor::{LoadKind, Side};
use std::collections::BTreeMap;
use std::fmt::Write;

/// Rows of the bill of materials: copper tape, resistors, leads.
pub fn materials(built: &Built, o: &mut String) {
    let c = &built.sheet.conductors;
    if !c.pads.is_empty() {
        let area: f64 = c.pads.iter().map(|p| p.outline.area_mm2()).sum();
        let len: f64 = c
            .routes
            .iter()
            .flat_map(|r| r.points.windows(2).map(|w| w[0].distance(w[1])))
            .sum();
        let _ = writeln!(
            o,
            "| copper tape (conductive adhesive) or conductive yarn | {} pads, {area:.0} mm²; {} routes, {len:.0} mm (`CONDUCTOR` layer) |",
            c.pads.len(),
            c.routes.len()
        );
    }
    let mut values: BTreeMap<u64, usize> = BTreeMap::new();
    for l in c.loads.iter().filter(|l| l.kind == LoadKind::Resistor) {
        *values.entry(l.ohm.round() as u64).or_default() += 1;
    }
    if !values.is_empty() {
        let list: Vec<String> = values.iter().map(|(r, n)| format!("{n} × {r} Ω")).collect();
        let _ = writeln!(
            o,
            "| series resistors (1206, 1/8 W) | {} |",
            list.join(", ")
        );
    }
    let terminals = c.pads.iter().filter(|p| p.terminal).count();
    let _ = writeln!(o, "| lead wires | {terminals} (one per terminal pad) |");
}

/// The wiring steps.
pub fn steps(built: &Built, o: &mut String) {
    let c = &built.sheet.conductors;
    let mut n = 0;
    let mut step = |o: &mut String, text: String| {
        n += 1;
        let _ = writeln!(o, "{n}. {text}");
    };
    let mut by_part: BTreeMap<(&str, Side), Vec<String>> = BTreeMap::new();
    let mut bare: Vec<&str> = Vec::new();
    for p in &c.pads {
        by_part
            .entry((p.part.as_str(), p.side))
            .or_default()
            .push(format!("`{}` ({})", md(&p.name), md(&p.net)));
        if !p.cutouts.is_empty() {
            bare.push(&p.part);
        }
    }
    for ((part, side), pads) in &by_part {
        let shown: Vec<&String> = pads.iter().take(6).collect();
        let more = pads.len().saturating_sub(6);
        step(
            o,
            format!(
                "Copper on {}, {}: {}{} and the routes between them, as the `CONDUCTOR` layer draws them.{}",
                md(part),
                match side {
                    Side::Back => "on the back (unmarked) side",
                    Side::Both => "on both sides, wrapped through the hole",
                    _ => "on the top (marked) side",
                },
                shown.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(", "),
                if more > 0 { format!(" and {more} more") } else { String::new() },
                if bare.contains(part) && *side != Side::Both {
                    " Keep tape off the bare ring round the pass hole: the actuator passes there."
                } else {
                    ""
                }
            ),
        );
    }
    for l in c.loads.iter().filter(|l| l.kind == LoadKind::Actuator) {
        step(
            o,
            format!(
                "{} {}: knot its beam end on pad `{}` ({}) and its contact end on pad `{}` ({}); the yarn passes the post's pass hole without touching its copper.",
                md(&l.part),
                md(&l.name),
                md(&l.ends[0].1),
                md(&l.ends[0].0),
                md(&l.ends[1].1),
                md(&l.ends[1].0)
            ),
        );
    }
    let mut leds = 0;
    let mut resistors = Vec::new();
    for l in &c.loads {
        match l.kind {
            LoadKind::Led => leds += 1,
            LoadKind::Resistor => resistors.push(format!("{} {:.0} Ω", md(&l.name), l.ohm)),
            LoadKind::Actuator => {}
        }
    }
    if leds > 0 {
        step(o, format!("LEDs: {leds}, each anode (long leg) in the left hole of its site, legs bent flat onto their pads (anodes on the back, cathodes on the top)."));
        step(
            o,
            format!(
                "Resistors, one per column of an array, on their pad pairs: {}.",
                resistors.join(", ")
            ),
        );
    }
    for net in &built.circuit.nets {
        if net.terminals.is_empty() {
            continue;
        }
        let terms: Vec<String> = net
            .terminals
            .iter()
            .map(|t| format!("`{}`", md(t)))
            .collect();
        let bare = net.name.rsplit_once('/').map_or(net.name.as_str(), |p| p.1);
        let to = match bare {
            "V+" => format!(
                " to supply + ({:.3} A constant current)",
                built.inputs.current_a
            ),
            "GND" => " to supply −".to_string(),
            "V_LED" => " to the LED supply + (its − to supply −)".to_string(),
            _ => String::new(),
        };
        step(
            o,
            format!(
                "Leads for {}: {}{}{to}.",
                md(&net.name),
                terms.join(", "),
                if terms.len() > 1 { " joined" } else { "" }
            ),
        );
    }
    for s in &built.circuit.states {
        let what: Vec<String> = s
            .connects
            .iter()
            .map(|x| {
                format!(
                    "switch {} joins {} to {} over {:.1} mm²",
                    x.switch,
                    md(&x.nets[1]),
                    md(&x.nets[0]),
                    x.overlap_mm2
                )
            })
            .collect();
        step(
            o,
            format!(
                "Check in {}: {}; the supply drives {}.",
                s.name,
                if what.is_empty() {
                    "no switch closes".to_string()
                } else {
                    what.join(", ")
                },
                if s.powered.is_empty() {
                    "nothing".to_string()
                } else {
                    md(&s.powered.join(", "))
                }
            ),
        );
    }
}
