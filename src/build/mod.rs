//! The pipeline from a [`Design`] to an annotated sheet:
//! template -> components -> net -> folded state -> model.
//!
//! ```
//! let src = cutfold::input::Source::reference();
//! let design = cutfold::input::load(&src, &[]).unwrap();
//! let built = cutfold::build::build(&design).unwrap();
//! let t = built.prediction.t_osc_s.unwrap();
//! assert!((t - 4.240).abs() < 0.001); // leftover heat; Eq. 2 gives 4.255 s
//! ```

mod annotate;
mod clamp;
mod wire;

use crate::components::{self, ActuatorTie, AnyComponent, BeamRole, Context, Structure};
use crate::compose::{Assembly, Part};
use crate::error::BuildError;
use crate::folded::Folded;
use crate::geom::Contour;
use crate::input::Design;
use crate::model::{self, beam::BeamGeometry, DerivedGeometry, Inputs, Prediction};
use crate::sheet::Sheet;
pub use crate::states::BeamPose;
use clamp::clamp_geometry;
use glam::DVec3;
use serde::Serialize;
use std::collections::BTreeMap;

/// One actuator as built.
#[derive(Clone, Debug, Serialize)]
pub struct ActuatorSpan {
    /// Site at the beam end (`part.site`).
    pub from: String,
    /// Site at the contact end.
    pub to: String,
    /// Distance between the anchors in the folded state with the beam in
    /// the rest state that makes this actuator taut, mm.
    pub length_mm: f64,
    /// Length tied between the knots, mm (`actuator.length_mm` unless
    /// `actuator.tie_length_mm` says otherwise).
    pub tie_length_mm: f64,
    /// Anchor distance minus tied length, mm (positive: stretched).
    pub stretch_mm: f64,
    /// Tension at rest from that stretch, −k × stretch, N (0 when the
    /// actuator is tied to the anchor distance).
    pub preload_n: f64,
}

/// Stretches smaller than this are coordinate rounding, mm.
pub const STRETCH_NOISE_MM: f64 = 1e-6;

/// Quantities read off the folded sheet.
#[derive(Clone, Debug, Serialize)]
pub struct FoldedReport {
    /// Clamp span the walls give the beam, mm.
    pub clamp_span_mm: f64,
    /// Actuators between their anchors.
    pub actuators: Vec<ActuatorSpan>,
    /// Beam precompression L0 − S, mm.
    pub precompression_mm: f64,
    /// Arch rise h, mm.
    pub rise_mm: f64,
    /// LED sites on LED panels (0 without a panel).
    pub led_sites: usize,
    /// LED sites of array 1 (switch 1) and array 2 (switch 2).
    pub led_arrays: [usize; 2],
}

/// A built design: sheet, folded state and prediction.
#[derive(Clone, Debug)]
pub struct Built {
    /// The design as loaded.
    pub design: Design,
    /// Part parameters with every default filled in, by part name.
    pub parts: BTreeMap<String, serde_json::Value>,
    /// The flat net, annotated.
    pub sheet: Sheet,
    /// Face transforms of the folded state.
    pub folded: Folded,
    /// What the folded state gives the model.
    pub folded_report: FoldedReport,
    /// Model inputs.
    pub inputs: Inputs,
    /// Model output.
    pub prediction: Prediction,
    /// Period band and sensitivities from the declared tolerances.
    pub tolerance: model::tolerance::Analysis,
    /// Does the folded sheet hold: frame, posts, clamps (the first
    /// oscillator's).
    pub mechanics: crate::mechanics::Mechanics,
    /// Assembly findings: parts through slots, symmetry, faces passing
    /// through each other in either stable state.
    pub assembly: Vec<crate::finding::Finding>,
    /// Where the first oscillator's beam is in the folded state.
    pub beam: BeamPose,
    /// The two stable states in 3-D.
    pub states: Vec<crate::states::StableState>,
    /// Every oscillator of a design made of several (the first is the one
    /// `inputs` and `prediction` describe); empty for a single one.
    pub oscillators: Vec<Oscillator>,
    /// The netlist in both stable states.
    pub circuit: crate::circuit::Circuit,
    /// The circuit's design-rule findings (pads that must meet, shorts,
    /// floating copper, the supply path of each switch).
    pub circuit_findings: Vec<crate::finding::Finding>,
}

/// A composition error tied to the key that caused it, so the user is
/// pointed at the join or part in the template. Overlaps stay what they are
/// (a finding about the layout, not about one key).
fn at_key(key: String, e: BuildError) -> BuildError {
    match e {
        BuildError::Overlap(_) | BuildError::Parameter { .. } => e,
        e => BuildError::Parameter {
            key,
            message: e.to_string(),
        },
    }
}

/// Arch rise the layout places the anchors for, mm: the model's apex
/// |w_rise| for the beam's nominal geometry (see [`crate::model::beam`]).
fn rest_rise_mm(beam: &BeamRole) -> f64 {
    let g = BeamGeometry {
        span_mm: beam.span_mm,
        flat_length_mm: beam.flat_length_mm,
        ..BeamGeometry::REFERENCE
    };
    -model::beam::snap_from_geometry(&g).w_rise_mm
}

/// Shortest actuator a design may tie, mm (the shortest CSCP the model's
/// constants are known for).
pub const MIN_ACTUATOR_MM: f64 = 10.0;

/// One oscillator (or switch) of a design: the part that holds its beam,
/// what its folded sheet gives the model, and its prediction. A design made
/// of several oscillators has one each.
#[derive(Clone, Debug)]
pub struct Oscillator {
    /// The part that holds the beam (e.g. `osc1.frame`).
    pub part: String,
    /// The include it belongs to (`""` for the design's own).
    pub prefix: String,
    /// What the folded state gives its model.
    pub folded_report: FoldedReport,
    /// Its model inputs.
    pub inputs: Inputs,
    /// Its prediction.
    pub prediction: Prediction,
    /// Its period band and sensitivities.
    pub tolerance: model::tolerance::Analysis,
    /// Does its folded sheet hold.
    pub mechanics: crate::mechanics::Mechanics,
    /// Where its beam is.
    pub beam: BeamPose,
}

/// Builds the sheet and its prediction.
pub fn build(design: &Design) -> Result<Built, BuildError> {
    let mut parts: Vec<(String, Box<dyn AnyComponent>)> = Vec::new();
    for (name, table) in &design.parts {
        parts.push((name.clone(), components::read(name, table)?));
    }
    // Every part that holds a beam is an oscillator; one per include.
    let beams: Vec<(String, BeamRole)> = parts
        .iter()
        .filter_map(|(n, c)| c.role().beam.map(|b| (n.clone(), b)))
        .collect();
    if beams.is_empty() {
        return Err(BuildError::Parameter {
            key: "parts".into(),
            message: "a design needs a part that holds the beam (kind beam-frame), found 0".into(),
        });
    }
    for (i, (n, _)) in beams.iter().enumerate() {
        let prefix = design.prefix_of(n);
        if let Some((m, _)) = beams[..i]
            .iter()
            .find(|(m, _)| design.prefix_of(m) == prefix)
        {
            return Err(BuildError::Parameter {
                key: format!("parts.{n}"),
                message: format!(
                    "a design needs exactly one part that holds the beam, found 2 ({m} and {n}); a design of several oscillators includes each as a template"
                ),
            });
        }
    }
    let primary = beams[0].clone();
    // The beam a part works with: its own include's, else the first.
    let beam_of = |part: &str| -> &(String, BeamRole) {
        let prefix = design.prefix_of(part);
        beams
            .iter()
            .find(|(n, _)| design.prefix_of(n) == prefix)
            .unwrap_or(&beams[0])
    };
    let ctx_of = |part: &str| {
        let d = design.sections_for(part);
        let a = &d.actuator;
        let beam = &beam_of(part).1;
        Context {
            actuator_length_mm: [a.length_mm, a.second_length_mm.unwrap_or(a.length_mm)],
            thickness_mm: d.material.thickness_mm,
            actuator_height_mm: beam.centre_height_mm,
            rest_rise_mm: d.beam.w_rise_mm.map_or_else(|| rest_rise_mm(beam), |w| -w),
        }
    };
    let mut built_parts: BTreeMap<String, Part> = BTreeMap::new();
    let mut resolved: BTreeMap<String, serde_json::Value> = BTreeMap::new();
    let mut ties: Vec<(String, Vec<ActuatorTie>)> = Vec::new();
    let mut led = [0usize; 2];
    let mut structures: Vec<(String, Structure)> = Vec::new();
    // The first beam's part first: it is the root of the sheet.
    parts.sort_by_key(|(n, _)| *n != primary.0);
    for (name, c) in &parts {
        let ctx = ctx_of(name);
        resolved.insert(name.clone(), c.params_json());
        c.validate(&ctx)
            .map_err(|e| components::param_error(name, e))?;
        let role = c.role();
        if !role.actuators.is_empty() {
            ties.push((name.clone(), role.actuators));
        }
        led[0] += role.led_sites[0];
        led[1] += role.led_sites[1];
        structures.push((name.clone(), c.structure(&ctx)));
        let part = c.build(&ctx);
        if let Some(face) = part.inside_out_face() {
            return Err(BuildError::Parameter {
                key: format!("parts.{name}"),
                message: format!(
                    "with these values its face `{face}` comes out inside out or of zero area; bring the part's lengths back towards their defaults"
                ),
            });
        }
        built_parts.insert(name.clone(), part);
    }

    let root = built_parts
        .remove(&primary.0)
        .expect("the beam's part is built");
    let mut asm = Assembly::new(&primary.0, root);
    // Joins in the order written, except that one waits until its parent
    // is placed: an included design's own joins may come before the join
    // that places its root.
    let mut pending: Vec<usize> = (0..design.joins.len()).collect();
    while !pending.is_empty() {
        let placed = asm.part_names();
        let parent_of = |i: usize| {
            let j = &design.joins[i];
            j.parent.rsplit_once('.').map_or(j.parent.as_str(), |p| p.0)
        };
        let k = pending
            .iter()
            .position(|&i| placed.contains(&parent_of(i)))
            .unwrap_or(0);
        let i = pending.remove(k);
        let j = &design.joins[i];
        // Part names of included templates hold dots; ports never do.
        let (pp, pport) = j.parent.rsplit_once('.').unwrap_or((&j.parent, ""));
        let (cp, cport) = j.child.rsplit_once('.').unwrap_or((&j.child, ""));
        let child = built_parts
            .remove(cp)
            .ok_or_else(|| BuildError::Parameter {
                key: format!("joins[{i}].child"),
                message: if asm.part_names().contains(&cp) {
                    format!("part `{cp}` is already placed; each part joins once")
                } else {
                    format!("no part named `{cp}` in [parts]")
                },
            })?;
        asm.attach(pp, pport, cp, child, cport, j.fold_deg, j.offset_mm)
            .map_err(|e| at_key(format!("joins[{i}]"), e))?;
    }
    for (name, part) in &built_parts {
        if !part.faces.is_empty() {
            return Err(BuildError::Parameter {
                key: format!("parts.{name}"),
                message: format!("part `{name}` is not joined to the sheet: add a [[joins]] entry"),
            });
        }
    }
    // Sites a part names resolve inside its own include first, so an
    // included template's `frame.centre` is its own frame's.
    let known: Vec<String> = asm.sites().into_iter().map(|s| s.name).collect();
    let site_of = |part: &str, site: &str| -> String {
        let prefix = design.prefix_of(part);
        let local = format!("{prefix}.{site}");
        if !prefix.is_empty() && known.contains(&local) {
            local
        } else {
            site.to_string()
        }
    };
    let mut spans: Vec<(String, [String; 2])> = Vec::new();
    for (part, part_ties) in &ties {
        let mut done: Vec<String> = Vec::new();
        for t in part_ties {
            let ends = [site_of(part, &t.from), site_of(part, &t.to)];
            for site in &ends {
                if done.contains(site) {
                    continue;
                }
                let r = t.hole_diameter_mm / 2.0;
                asm.add_hole_at_site("tie", site, |p| Contour::circle(p, r))
                    .map_err(|e| at_key(format!("parts.{part}.spans"), e))?;
                done.push(site.clone());
            }
            spans.push((part.clone(), ends));
        }
    }
    let mut sheet = asm.build(&design.design.name).map_err(|e| match e {
        BuildError::FoldNotOnEdge { ref part, .. } => at_key(format!("parts.{part}"), e),
        e => e,
    })?;
    wire::scope_nets(&mut sheet, |part| {
        if beams.len() > 1 {
            design.prefix_of(&beam_of(part).0).to_string()
        } else {
            String::new()
        }
    });
    let folded = Folded::fold(&sheet);

    // The folded net holds each beam straight; once clamped and buckled its
    // centre sits midway between the clamps, off the clamp line by the
    // rise. An actuator is tied in the rest state that makes it taut: the
    // arch bowed away from its contact.
    let mut clamps = BTreeMap::new();
    for (name, beam) in &beams {
        clamps.insert(name.clone(), clamp_geometry(&sheet, &folded, name, beam)?);
    }
    let site3 = |name: &str| -> Result<DVec3, BuildError> {
        let s = sheet
            .site(name)
            .ok_or_else(|| BuildError::UnknownSite(name.to_string()))?;
        Ok(folded.point(s.face, s.at))
    };
    let mut oscillators = Vec::new();
    for (name, beam) in &beams {
        let clamp = &clamps[name];
        let sections = design.sections_for(name);
        let ctx = ctx_of(name);
        let a = &sections.actuator;
        let centre_site = format!("{name}.{}", beam.centre_site);
        let mid = clamp.root + clamp.dir * (clamp.span_mm / 2.0);
        let at_rest = |other: DVec3| -> DVec3 {
            let side = clamp.normal.dot(other - mid).signum();
            mid - clamp.normal * (side * ctx.rest_rise_mm)
        };
        let tie_lengths = [
            a.tie_length_mm.unwrap_or(ctx.actuator_length_mm[0]),
            a.second_tie_length_mm
                .or(a.tie_length_mm.filter(|_| a.second_length_mm.is_none()))
                .unwrap_or(ctx.actuator_length_mm[1]),
        ];
        let mut actuators = Vec::new();
        for (part, [from, to]) in &spans {
            if beam_of(part).0 != *name {
                continue;
            }
            let (p, q) = (site3(from)?, site3(to)?);
            let (p, q) = match (from == &centre_site, to == &centre_site) {
                (true, _) => (at_rest(q), q),
                (_, true) => (p, at_rest(p)),
                _ => (p, q),
            };
            let d = p.distance(q);
            if d < MIN_ACTUATOR_MM {
                return Err(BuildError::Parameter {
                    key: format!("parts.{part}.spans"),
                    message: format!(
                        "the actuator from {from} to {to} is {d:.3} mm long once folded; an actuator needs at least {MIN_ACTUATOR_MM} mm"
                    ),
                });
            }
            let tie = tie_lengths[actuators.len().min(1)];
            // The layout snaps coordinates to a fine grid; a stretch below
            // that is the grid, not the tie (it would make the period jitter).
            let stretch = if (d - tie).abs() < STRETCH_NOISE_MM {
                0.0
            } else {
                d - tie
            };
            let k_n_per_mm = a.stiffness_n_per_mm * a.reference_length_mm / tie;
            actuators.push(ActuatorSpan {
                from: from.clone(),
                to: to.clone(),
                length_mm: d,
                tie_length_mm: tie,
                stretch_mm: stretch,
                preload_n: -k_n_per_mm * stretch,
            });
        }
        if actuators.is_empty() {
            return Err(BuildError::Parameter {
                key: "parts".into(),
                message: format!(
                    "the beam of {name} needs an actuator-anchors part with at least one span"
                ),
            });
        }
        let clamp_span = clamp.span_mm;
        let geometry = BeamGeometry {
            span_mm: clamp_span,
            flat_length_mm: beam.flat_length_mm,
            width_mm: beam.width_mm,
            thickness_mm: sections.material.thickness_mm,
            youngs_modulus_mpa: sections.material.youngs_modulus_mpa,
        };
        let a1 = &actuators[0];
        let a2 = actuators.get(1).unwrap_or(a1);
        let derived = DerivedGeometry {
            actuator_length_mm: [a1.tie_length_mm, a2.tie_length_mm],
            preload_n: [a1.preload_n, a2.preload_n],
            switches: beam.switches.min(actuators.len() as u32),
            beam: geometry,
        };
        let inputs = model::resolve(sections, &derived);
        let prediction = model::predict(&inputs);
        let tolerance = model::tolerance::analyse(sections, &derived);
        // The mechanics of this oscillator: its frame and its posts.
        let prefix = design.prefix_of(name);
        let frame = structures.iter().find_map(|(n, s)| match s {
            Structure::Frame(f) if n == name => Some(*f),
            _ => None,
        });
        let posts: Vec<(String, crate::mechanics::PostStructure, f64)> = structures
            .iter()
            .filter(|(n, _)| design.prefix_of(n) == prefix)
            .filter_map(|(n, s)| match s {
                Structure::Post(st) => {
                    let h = site3(&format!("{n}.tie")).map_or(ctx.actuator_height_mm, |p| p.z);
                    Some((n.clone(), *st, h))
                }
                _ => None,
            })
            .collect();
        let mut mechanics = match frame {
            Some(frame) => crate::mechanics::analyse(&crate::mechanics::Inputs {
                youngs_modulus_mpa: sections.material.youngs_modulus_mpa,
                thickness_mm: sections.material.thickness_mm,
                frame_part: name,
                frame,
                span_mm: clamp_span,
                beam_width_mm: beam.width_mm,
                precompression_mm: geometry.precompression_mm(),
                beam_height_mm: clamp.root.z,
                posts,
                post_load_n: inputs
                    .halves
                    .iter()
                    .map(|h| h.n_n + h.preload_n)
                    .fold(0.0, f64::max),
            }),
            None => {
                return Err(BuildError::Parameter {
                    key: format!("parts.{name}"),
                    message: "the part that holds the beam says nothing of its frame's structure, so the frame cannot be checked".into(),
                })
            }
        };
        // Findings point at their part's first face in the flat sheet.
        for f in &mut mechanics.findings {
            if let Some(face) = sheet.faces.iter().find(|x| x.part == f.part) {
                let c = face.outline.bounding_box().center();
                f.at_mm = (c.x, c.y);
            }
        }
        let pose = BeamPose {
            face: clamp.beam_face,
            root_flat: clamp.root_flat,
            along_flat: clamp.along_flat,
            root: clamp.root,
            dir: clamp.dir,
            normal: clamp.normal,
            span_mm: clamp.span_mm,
            flat_length_mm: beam.flat_length_mm,
            rise_mm: ctx.rest_rise_mm,
        };
        oscillators.push(Oscillator {
            part: name.clone(),
            prefix: prefix.to_string(),
            folded_report: FoldedReport {
                clamp_span_mm: clamp_span,
                actuators,
                precompression_mm: geometry.precompression_mm(),
                rise_mm: geometry.rise_mm(),
                led_sites: 0,
                led_arrays: [0, 0],
            },
            inputs,
            prediction,
            tolerance,
            mechanics,
            beam: pose,
        });
    }
    let first = oscillators[0].clone();
    for (o, (_, beam)) in oscillators.iter().zip(&beams) {
        wire::supply_and_actuators(&mut sheet, o, beam, &spans, beams.len() > 1);
    }
    wire::extra_copper(&mut sheet, &design.circuit);
    annotate::annotate(&mut sheet, design, &oscillators);
    let mut assembly = crate::assembly::check(&sheet, &folded, &resolved);
    let span_names: Vec<(String, String)> = first
        .folded_report
        .actuators
        .iter()
        .map(|a| (a.from.clone(), a.to.clone()))
        .collect();
    let states = crate::states::stable_states(&sheet, &first.beam, &resolved, &span_names);
    assembly.extend(crate::collide::check(
        &sheet,
        &states,
        design.material.thickness_mm,
    ));
    crate::circuit::resolve_sides(&mut sheet, &states);
    let (circuit, circuit_findings) = crate::circuit::analyse(&sheet, &states);
    let mut folded_report = first.folded_report;
    folded_report.led_sites = led[0] + led[1];
    folded_report.led_arrays = led;
    Ok(Built {
        design: design.clone(),
        parts: resolved,
        folded_report,
        sheet,
        folded,
        inputs: first.inputs,
        prediction: first.prediction,
        tolerance: first.tolerance,
        mechanics: first.mechanics,
        assembly,
        beam: first.beam,
        states,
        oscillators: if oscillators.len() > 1 {
            oscillators
        } else {
            Vec::new()
        },
        circuit,
        circuit_findings,
    })
}

#[cfg(test)]
mod tests;
