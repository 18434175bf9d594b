//! The circuit on the sheet: from the pads, the routes, the loads and the
//! folded stable states, the nets and which conductors touch in each
//! state, checked as design rules.
//!
//! Conductors touch in the flat when their copper shares area on a side
//! of the film they both cover; terminals of one net are joined by the
//! maker's leads; a switch joins its two pads in a state where they lie
//! face to face on the sides that carry them. Loads (actuators, LEDs,
//! resistors) carry current between nets without joining them. A short is
//! any other join of two nets, and V+ joined to GND in any state.

mod contact;
mod report;
pub mod shape;
mod supply;

pub use contact::CONTACT_GAP_MM;
pub use report::*;
pub use supply::add_supply;

use crate::finding::{Finding, Rule, Severity};
use crate::sheet::conductor::{LoadKind, Side};
use crate::sheet::Sheet;
use crate::states::StableState;
use std::collections::BTreeMap;

/// Clearance kept between a pass hole (where an actuator or yarn passes)
/// and copper of another net, mm.
pub const PASS_CLEARANCE_MM: f64 = 0.5;

/// The scope of a net: the oscillator prefix before `/` (`""` for one).
#[must_use]
pub fn scope_of(net: &str) -> &str {
    net.rsplit_once('/').map_or("", |p| p.0)
}

/// Net `name` in the scope of `net`.
#[must_use]
pub fn in_scope(net: &str, name: &str) -> String {
    match scope_of(net) {
        "" => name.to_string(),
        s => format!("{s}/{name}"),
    }
}

struct Uf(Vec<usize>);

impl Uf {
    fn new(n: usize) -> Uf {
        Uf((0..n).collect())
    }
    fn find(&mut self, i: usize) -> usize {
        let mut r = i;
        while self.0[r] != r {
            r = self.0[r];
        }
        let mut k = i;
        while self.0[k] != r {
            let next = self.0[k];
            self.0[k] = r;
            k = next;
        }
        r
    }
    fn join(&mut self, a: usize, b: usize) {
        let (a, b) = (self.find(a), self.find(b));
        if a != b {
            self.0[a.max(b)] = a.min(b);
        }
    }
}

/// The pairs of pads that close each switch: (pad a, pad b, switch).
fn pairs(sheet: &Sheet) -> (Vec<(usize, usize, u32)>, Vec<Finding>) {
    let pads = &sheet.conductors.pads;
    let mut groups: BTreeMap<(String, u32), Vec<usize>> = BTreeMap::new();
    for (i, p) in pads.iter().enumerate() {
        if let Some(k) = p.closes {
            groups
                .entry((scope_of(&p.net).to_string(), k))
                .or_default()
                .push(i);
        }
    }
    let mut out = Vec::new();
    let mut findings = Vec::new();
    for ((_, k), v) in groups {
        if v.len() == 2 {
            out.push((v[0], v[1], k));
        } else {
            let p = &pads[v[0]];
            findings.push(finding(
                Rule::PadsMeet,
                &p.part,
                centre(&p.outline),
                format!(
                    "switch {k} has {} contact pads; it needs exactly two on faces that meet",
                    v.len()
                ),
            ));
        }
    }
    (out, findings)
}

fn centre(c: &crate::geom::Contour) -> (f64, f64) {
    let b = c.bounding_box().center();
    (b.x, b.y)
}

fn finding(rule: Rule, part: &str, at: (f64, f64), message: String) -> Finding {
    Finding {
        severity: Severity::Error,
        rule,
        part: part.to_string(),
        at_mm: at,
        message,
    }
}

/// Pad `i`'s name for the user.
fn pad_id(sheet: &Sheet, i: usize) -> String {
    let p = &sheet.conductors.pads[i];
    format!("{}.{}", p.part, p.name)
}

/// Where each switch's partner pad comes from: the side of each pad's face
/// that the other lies on in a state where they are apart. Conductors
/// marked [`Side::Contact`] take that side (their part's first contact
/// pad's); a pad whose side is set otherwise is checked against it.
pub fn resolve_sides(sheet: &mut Sheet, states: &[StableState]) {
    let (pairs, _) = pairs(sheet);
    let mut part_side: BTreeMap<String, Side> = BTreeMap::new();
    for &(a, b, _) in &pairs {
        let (pa, pb) = (&sheet.conductors.pads[a], &sheet.conductors.pads[b]);
        let apart = states
            .iter()
            .map(|s| contact::meeting(s, pa, pb))
            .find(|m| m.b_side_of_a != 0.0 && m.a_side_of_b != 0.0);
        if let Some(m) = apart {
            for (i, sgn) in [(a, m.b_side_of_a), (b, m.a_side_of_b)] {
                let p = &sheet.conductors.pads[i];
                if let Some(side) = contact::side_of(sgn) {
                    part_side.entry(p.part.clone()).or_insert(side);
                }
            }
        }
    }
    let c = &mut sheet.conductors;
    for p in &mut c.pads {
        if p.side == Side::Contact {
            p.side = part_side.get(&p.part).copied().unwrap_or(Side::Top);
        }
    }
    for r in &mut c.routes {
        if r.side == Side::Contact {
            r.side = part_side.get(&r.part).copied().unwrap_or(Side::Top);
        }
    }
}

/// The netlist in every state and its design-rule findings.
#[must_use]
pub fn analyse(sheet: &Sheet, states: &[StableState]) -> (Circuit, Vec<Finding>) {
    let c = &sheet.conductors;
    let (pairs, mut findings) = pairs(sheet);
    let np = c.pads.len();
    let shapes: Vec<shape::Shape> = c
        .pads
        .iter()
        .map(shape::pad)
        .chain(c.routes.iter().map(shape::route))
        .collect();
    let side = |i: usize| {
        if i < np {
            c.pads[i].side
        } else {
            c.routes[i - np].side
        }
    };
    let net = |i: usize| -> &str {
        if i < np {
            &c.pads[i].net
        } else {
            &c.routes[i - np].net
        }
    };
    let part = |i: usize| -> &str {
        if i < np {
            &c.pads[i].part
        } else {
            &c.routes[i - np].part
        }
    };
    let n = shapes.len();
    let mut uf = Uf::new(n);
    let mut touched = vec![false; n];
    let mut shorts: Vec<Short> = Vec::new();
    for i in 0..n {
        for j in (i + 1)..n {
            if !side(i).meets(side(j)) || !shape::touch(&shapes[i], &shapes[j]) {
                continue;
            }
            // Copper of one net touching itself is a joint; a pad on a
            // pad is not a route reaching it.
            if i >= np || j >= np {
                touched[i] = true;
                touched[j] = true;
            }
            uf.join(i, j);
            if net(i) != net(j) {
                let at = shape::meeting_point(&shapes[i], &shapes[j]);
                let what = |k: usize| {
                    if k < np {
                        format!("pad {}", pad_id(sheet, k))
                    } else {
                        format!("a route of {} ({})", net(k), part(k))
                    }
                };
                shorts.push(Short {
                    state: "all".into(),
                    nets: [net(i).to_string(), net(j).to_string()],
                    what: format!("{} crosses {}", what(j.max(i)), what(i.min(j))),
                    at_mm: (at.x, at.y),
                });
            }
        }
    }
    // Pass holes: the actuator (or yarn) through them must not touch copper
    // of another net than its own ends'.
    let loads = load_nets(sheet);
    for h in sheet.holes.iter().filter(|h| h.name == "pass") {
        let Some(own) = loads
            .iter()
            .find(|l| l.kind == LoadKind::Actuator && l.parts.contains(&h.part))
        else {
            continue;
        };
        let r = h.contour.bounding_box().width() / 2.0;
        let at = h.contour.bounding_box().center();
        let keep = shape::disc(at, r + PASS_CLEARANCE_MM);
        for (i, sh) in shapes.iter().enumerate() {
            if own.nets.iter().any(|x| x == net(i)) || !shape::touch(&keep, sh) {
                continue;
            }
            shorts.push(Short {
                state: "all".into(),
                nets: [own.nets[1].clone(), net(i).to_string()],
                what: format!(
                    "{} passes through hole `pass` of {} within {PASS_CLEARANCE_MM} mm of {} copper",
                    own.name,
                    h.part,
                    net(i)
                ),
                at_mm: (at.x, at.y),
            });
        }
    }
    // Leads: terminals of one net.
    let mut terminal_of: BTreeMap<&str, usize> = BTreeMap::new();
    for (i, p) in c.pads.iter().enumerate() {
        if p.terminal {
            match terminal_of.get(p.net.as_str()) {
                Some(&k) => uf.join(k, i),
                None => {
                    terminal_of.insert(&p.net, i);
                }
            }
        }
    }
    for (i, _) in touched.iter().enumerate().filter(|t| !*t.1) {
        let (what, at) = if i < np {
            (
                format!("pad {}", pad_id(sheet, i)),
                centre(&c.pads[i].outline),
            )
        } else {
            let b = shape::bbox(&shapes[i]).center();
            (format!("a route of {}", net(i)), (b.x, b.y))
        };
        findings.push(finding(
            Rule::Floating,
            part(i),
            at,
            format!("{what} is joined to nothing: no route reaches it"),
        ));
    }
    // Contacts in each state.
    let mut contacts = Vec::new();
    let mut closes: Vec<Vec<(usize, usize, u32, f64)>> = vec![Vec::new(); states.len()];
    for &(a, b, k) in &pairs {
        let (pa, pb) = (&c.pads[a], &c.pads[b]);
        let meets: Vec<contact::Meeting> =
            states.iter().map(|s| contact::meeting(s, pa, pb)).collect();
        let apart = meets
            .iter()
            .find(|m| m.b_side_of_a != 0.0 && m.a_side_of_b != 0.0);
        let facing = [
            apart.and_then(|m| contact::side_of(m.b_side_of_a)),
            apart.and_then(|m| contact::side_of(m.a_side_of_b)),
        ];
        let met = meets.iter().position(contact::Meeting::coincide);
        let right =
            |p: &crate::sheet::conductor::Pad, f: Option<Side>| f.is_none_or(|f| p.side.meets(f));
        let sides_ok = right(pa, facing[0]) && right(pb, facing[1]);
        let at = centre(&pa.outline);
        match met {
            None => findings.push(finding(
                Rule::PadsMeet,
                &pa.part,
                at,
                format!(
                    "pads {} and {} of switch {k} never lie on each other in either stable state",
                    pad_id(sheet, a),
                    pad_id(sheet, b)
                ),
            )),
            Some(s) if sides_ok => closes[s].push((a, b, k, meets[s].overlap_mm2)),
            Some(s) => {
                for (i, p, f) in [(a, pa, facing[0]), (b, pb, facing[1])] {
                    if right(p, f) {
                        continue;
                    }
                    findings.push(finding(
                        Rule::PadsMeet,
                        &p.part,
                        centre(&p.outline),
                        format!(
                            "pad {} is on the {} side of face {}, but its partner meets the {} side when switch {k} is closed ({}): the copper would face away",
                            pad_id(sheet, i),
                            p.side.word(),
                            sheet.faces[p.face].name,
                            f.map_or("other", Side::word),
                            states[s].name
                        ),
                    ));
                }
            }
        }
        contacts.push(Contact {
            switch: k,
            pads: [pad_id(sheet, a), pad_id(sheet, b)],
            sides: [pa.side, pb.side],
            facing,
            meets_in: met.map(|s| states[s].name.clone()),
            overlap_mm2: met.map_or(0.0, |s| meets[s].overlap_mm2),
            at_mm: at,
        });
    }
    let mut report_states = Vec::new();
    for (s, state) in states.iter().enumerate() {
        let mut u = Uf(uf.0.clone());
        let mut connects = Vec::new();
        for &(a, b, k, area) in &closes[s] {
            u.join(a, b);
            connects.push(Connection {
                switch: k,
                pads: [pad_id(sheet, a), pad_id(sheet, b)],
                nets: [c.pads[a].net.clone(), c.pads[b].net.clone()],
                overlap_mm2: area,
            });
        }
        let mut closed: Vec<u32> = closes[s].iter().map(|x| x.2).collect();
        closed.sort_unstable();
        let mut powered = Vec::new();
        for l in loads.iter().filter(|l| l.kind == LoadKind::Actuator) {
            let vplus = terminal_of
                .get(in_scope(&l.nets[0], "V+").as_str())
                .copied();
            let gnd = terminal_of
                .get(in_scope(&l.nets[0], "GND").as_str())
                .copied();
            if let (Some(v), Some(g), [Some(e0), Some(e1)]) = (vplus, gnd, l.pads) {
                if u.find(v) == u.find(e0) && u.find(e1) == u.find(g) {
                    powered.push(l.name.clone());
                }
            }
        }
        // V+ to GND, through anything but a load.
        for (&name, &t) in &terminal_of {
            if !name.ends_with("V+") {
                continue;
            }
            if let Some(&g) = terminal_of.get(in_scope(name, "GND").as_str()) {
                if u.find(t) == u.find(g) {
                    let at = centre(&c.pads[t].outline);
                    shorts.push(Short {
                        state: state.name.clone(),
                        nets: [name.to_string(), in_scope(name, "GND")],
                        what: "V+ reaches GND without passing an actuator".into(),
                        at_mm: at,
                    });
                }
            }
        }
        report_states.push(StateCircuit {
            name: state.name.clone(),
            closed,
            connects,
            powered,
        });
    }
    for sh in &shorts {
        findings.push(finding(
            Rule::Short,
            &nearest_part(sheet, sh.at_mm),
            sh.at_mm,
            format!(
                "{} joined to {}: {}{}",
                sh.nets[0],
                sh.nets[1],
                sh.what,
                if sh.state == "all" {
                    String::new()
                } else {
                    format!(" ({})", sh.state)
                }
            ),
        ));
    }
    // With switch k closed, the supply reaches actuator k and returns.
    for (k, l) in loads
        .iter()
        .filter(|l| l.kind == LoadKind::Actuator)
        .enumerate()
    {
        let sw = l.switch.unwrap_or(k as u32 + 1);
        let closing = report_states.iter().find(|s| {
            s.connects
                .iter()
                .any(|x| x.switch == sw && scope_of(&x.nets[0]) == scope_of(&l.nets[0]))
        });
        let ok = closing.is_some_and(|s| s.powered.contains(&l.name));
        if !ok {
            let at = l.at_mm;
            findings.push(finding(
                Rule::Supply,
                &l.part,
                at,
                match closing {
                    None => format!(
                        "{}: switch {sw} closes in neither stable state, so the supply never drives it",
                        l.name
                    ),
                    Some(s) => format!(
                        "{}: with switch {sw} closed ({}) the supply does not run from V+ through it to GND",
                        l.name, s.name
                    ),
                },
            ));
        }
    }
    let mut nets: BTreeMap<String, Net> = BTreeMap::new();
    let entry = |nets: &mut BTreeMap<String, Net>, name: &str| {
        if !nets.contains_key(name) {
            nets.insert(
                name.to_string(),
                Net {
                    name: name.to_string(),
                    pads: Vec::new(),
                    terminals: Vec::new(),
                    routes: 0,
                    route_length_mm: 0.0,
                },
            );
        }
    };
    for (i, p) in c.pads.iter().enumerate() {
        entry(&mut nets, &p.net);
        let e = nets.get_mut(&p.net).expect("entered");
        e.pads.push(pad_id(sheet, i));
        if p.terminal {
            e.terminals.push(pad_id(sheet, i));
        }
    }
    for r in &c.routes {
        entry(&mut nets, &r.net);
        let e = nets.get_mut(&r.net).expect("entered");
        e.routes += 1;
        e.route_length_mm += r
            .points
            .windows(2)
            .map(|w| w[0].distance(w[1]))
            .sum::<f64>();
    }
    for e in nets.values() {
        if e.terminals.is_empty()
            && !e.pads.is_empty()
            && loads.iter().all(|l| !l.nets.contains(&e.name))
        {
            findings.push(finding(
                Rule::Floating,
                "",
                (0.0, 0.0),
                format!(
                    "net {} has no terminal and no load: nothing connects to it",
                    e.name
                ),
            ));
        }
    }
    let circuit = Circuit {
        nets: nets.into_values().collect(),
        states: report_states,
        contacts,
        loads: loads
            .iter()
            .map(|l| LoadReport {
                name: l.name.clone(),
                kind: l.kind,
                nets: l.nets.clone(),
                ohm: l.ohm,
            })
            .collect(),
        shorts,
    };
    (circuit, findings)
}

/// A load with its ends resolved to pads and nets.
struct ResolvedLoad {
    name: String,
    part: String,
    parts: [String; 2],
    kind: LoadKind,
    pads: [Option<usize>; 2],
    nets: [String; 2],
    ohm: f64,
    switch: Option<u32>,
    at_mm: (f64, f64),
}

fn load_nets(sheet: &Sheet) -> Vec<ResolvedLoad> {
    let c = &sheet.conductors;
    c.loads
        .iter()
        .map(|l| {
            let pads = [
                c.pad(&l.ends[0].0, &l.ends[0].1),
                c.pad(&l.ends[1].0, &l.ends[1].1),
            ];
            let net = |p: Option<usize>| p.map_or_else(String::new, |i| c.pads[i].net.clone());
            let at = pads[1]
                .or(pads[0])
                .map_or((0.0, 0.0), |i| centre(&c.pads[i].outline));
            ResolvedLoad {
                name: format!("{}.{}", l.part, l.name),
                part: l.part.clone(),
                parts: [l.ends[0].0.clone(), l.ends[1].0.clone()],
                kind: l.kind,
                pads,
                nets: [net(pads[0]), net(pads[1])],
                ohm: l.ohm,
                switch: pads[1].and_then(|i| c.pads[i].closes),
                at_mm: at,
            }
        })
        .collect()
}

fn nearest_part(sheet: &Sheet, at: (f64, f64)) -> String {
    let p = kurbo::Point::new(at.0, at.1);
    sheet
        .faces
        .iter()
        .find(|f| f.outline.contains(p))
        .or_else(|| sheet.faces.first())
        .map_or_else(String::new, |f| f.part.clone())
}

#[cfg(test)]
mod tests;
