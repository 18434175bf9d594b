//! The pipeline from a [`Design`] to an annotated sheet:
//! template -> components -> net -> folded state -> model.
//!
//! ```
//! let src = cutfold::template::Source::reference();
//! let design = cutfold::template::load(&src, &[]).unwrap();
//! let built = cutfold::build::build(&design).unwrap();
//! let t = built.prediction.t_osc_s.unwrap();
//! assert!((t - 4.255).abs() < 0.01);
//! ```

use crate::components::{
    self, actuator_anchors::ActuatorAnchors, agitator::Agitator, beam_frame::BeamFrame,
    biased_contact::BiasedContact, led_panel::LedPanel, paddle::Paddle, stabilizer::Stabilizer,
    Component, Context,
};
use crate::compose::{Assembly, Part};
use crate::error::BuildError;
use crate::folded::Folded;
use crate::geom::Contour;
use crate::model::{self, amps, beam::BeamGeometry, DerivedGeometry, Inputs, Prediction};
use crate::sheet::{Label, Layer, Sheet};
use crate::template::Design;
use glam::DVec3;
use kurbo::Point;
use serde::Serialize;
use std::collections::BTreeMap;

/// Stretches smaller than this are coordinate rounding, mm.
pub const STRETCH_NOISE_MM: f64 = 1e-6;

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
    /// Does the folded sheet hold: frame, posts, clamps.
    pub mechanics: crate::mechanics::Mechanics,
    /// Assembly findings: parts through slots, symmetry, faces passing
    /// through each other in either stable state.
    pub assembly: Vec<crate::fab::drc::Finding>,
    /// Where the beam is in the folded state, for the stable states.
    pub beam: BeamPose,
    /// The two stable states in 3-D.
    pub states: Vec<crate::states::StableState>,
}

/// The clamped beam in the folded state.
#[derive(Clone, Debug)]
pub struct BeamPose {
    /// Sheet face index of the beam strip.
    pub face: usize,
    /// Flat point of the root clamp (mid-width), sheet mm.
    pub root_flat: Point,
    /// Flat unit direction along the beam from the root clamp.
    pub along_flat: kurbo::Vec2,
    /// Folded root clamp point, mm.
    pub root: DVec3,
    /// Folded unit vector along the beam.
    pub dir: DVec3,
    /// Unit normal of the beam plane (the buckling direction).
    pub normal: DVec3,
    /// Clamp span, mm.
    pub span_mm: f64,
    /// Free flat length between the clamps, mm.
    pub flat_length_mm: f64,
    /// Rise of the rest states the anchors are placed for, mm.
    pub rise_mm: f64,
}

enum Kind {
    Frame(BeamFrame),
    Contact(BiasedContact),
    Anchors(ActuatorAnchors),
    Paddle(Paddle),
    Stabilizer(Stabilizer),
    Led(LedPanel),
    Agitator(Agitator),
}

fn kind_of(name: &str, table: &toml::Table) -> Result<Kind, BuildError> {
    let kind = table.get("kind").and_then(|v| v.as_str()).unwrap_or("");
    let wrap = |e| components::param_error(name, e);
    Ok(match kind {
        BeamFrame::KIND => Kind::Frame(components::params(table).map_err(wrap)?),
        BiasedContact::KIND => Kind::Contact(components::params(table).map_err(wrap)?),
        ActuatorAnchors::KIND => Kind::Anchors(components::params(table).map_err(wrap)?),
        Paddle::KIND => Kind::Paddle(components::params(table).map_err(wrap)?),
        Stabilizer::KIND => Kind::Stabilizer(components::params(table).map_err(wrap)?),
        LedPanel::KIND => Kind::Led(components::params(table).map_err(wrap)?),
        Agitator::KIND => Kind::Agitator(components::params(table).map_err(wrap)?),
        other => {
            return Err(BuildError::Parameter {
                key: format!("parts.{name}.kind"),
                message: format!(
                    "unknown component kind {other:?}; expected one of {}",
                    components::KINDS.join(", ")
                ),
            })
        }
    })
}

/// Builds the sheet and its prediction.
pub fn build(design: &Design) -> Result<Built, BuildError> {
    let a = &design.actuator;
    let mut kinds: Vec<(String, Kind)> = Vec::new();
    for (name, table) in &design.parts {
        kinds.push((name.clone(), kind_of(name, table)?));
    }
    let frames: Vec<&(String, Kind)> = kinds
        .iter()
        .filter(|(_, k)| matches!(k, Kind::Frame(_)))
        .collect();
    let (frame_name, frame) = match frames.as_slice() {
        [(n, Kind::Frame(f))] => (n.clone(), f.clone()),
        _ => {
            return Err(BuildError::Parameter {
                key: "parts".into(),
                message: format!(
                    "a design needs exactly one part of kind beam-frame, found {}",
                    frames.len()
                ),
            })
        }
    };
    let ctx = Context {
        actuator_length_mm: [a.length_mm, a.second_length_mm.unwrap_or(a.length_mm)],
        thickness_mm: design.material.thickness_mm,
        actuator_height_mm: frame.centre_height_mm(),
        rest_rise_mm: design
            .beam
            .w_rise_mm
            .map(|w| -w)
            .unwrap_or_else(|| frame.rest_rise_mm()),
    };
    let mut built_parts: BTreeMap<String, Part> = BTreeMap::new();
    let mut resolved: BTreeMap<String, serde_json::Value> = BTreeMap::new();
    let mut anchors: Vec<(String, ActuatorAnchors)> = Vec::new();
    let mut led = [0usize; 2];
    let mut posts: Vec<(String, crate::mechanics::PostStructure)> = Vec::new();
    // The frame first: the other parts' ranges depend on it.
    kinds.sort_by_key(|(n, _)| *n != frame_name);
    for (name, kind) in &kinds {
        let (json, checked) = match kind {
            Kind::Frame(p) => make(p, &ctx),
            Kind::Contact(p) => {
                posts.push((name.clone(), p.structure()));
                make(p, &ctx)
            }
            Kind::Anchors(p) => {
                anchors.push((name.clone(), p.clone()));
                make(p, &ctx)
            }
            Kind::Paddle(p) => make(p, &ctx),
            Kind::Stabilizer(p) => make(p, &ctx),
            Kind::Led(p) => {
                let [a, b] = p.counts();
                led[0] += a;
                led[1] += b;
                make(p, &ctx)
            }
            Kind::Agitator(p) => make(p, &ctx),
        };
        resolved.insert(name.clone(), json);
        let part = checked.map_err(|e| components::param_error(name, e))?;
        built_parts.insert(name.clone(), part);
    }

    let root = built_parts.remove(&frame_name).expect("frame built");
    let mut asm = Assembly::new(&frame_name, root);
    for (i, j) in design.joins.iter().enumerate() {
        let (pp, pport) = j.parent.split_once('.').unwrap_or((&j.parent, ""));
        let (cp, cport) = j.child.split_once('.').unwrap_or((&j.child, ""));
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
        asm.attach(pp, pport, cp, child, cport, j.fold_deg, j.offset_mm)?;
    }
    for (name, part) in &built_parts {
        if !part.faces.is_empty() {
            return Err(BuildError::Parameter {
                key: format!("parts.{name}"),
                message: format!("part `{name}` is not joined to the sheet: add a [[joins]] entry"),
            });
        }
    }
    let mut spans: Vec<[String; 2]> = Vec::new();
    for (_, an) in &anchors {
        let mut done: Vec<String> = Vec::new();
        for span in &an.spans {
            for site in span {
                if done.contains(site) {
                    continue;
                }
                let r = an.hole_diameter_mm / 2.0;
                asm.add_hole_at_site("tie", site, |p| Contour::circle(p, r))?;
                done.push(site.clone());
            }
            spans.push(span.clone());
        }
    }
    let mut sheet = asm.build(&design.design.name)?;
    let folded = Folded::fold(&sheet);

    let clamp = clamp_geometry(&sheet, &folded, &frame_name, &frame)?;
    let centre_site = format!("{frame_name}.centre");
    let site3 = |name: &str| -> Result<DVec3, BuildError> {
        let s = sheet
            .site(name)
            .ok_or_else(|| BuildError::UnknownSite(name.to_string()))?;
        Ok(folded.point(s.face, s.at))
    };
    // The folded net holds the beam straight; once clamped and buckled its
    // centre sits midway between the clamps, off the clamp line by the
    // rise. An actuator is tied in the rest state that makes it taut: the
    // arch bowed away from its contact.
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
    for (k, [from, to]) in spans.iter().enumerate() {
        let (p, q) = (site3(from)?, site3(to)?);
        let (p, q) = match (from == &centre_site, to == &centre_site) {
            (true, _) => (at_rest(q), q),
            (_, true) => (p, at_rest(p)),
            _ => (p, q),
        };
        let d = p.distance(q);
        let tie = tie_lengths[k.min(1)];
        // The layout snaps coordinates to a fine grid; a stretch below that
        // is the grid, not the tie (it would make the period jitter).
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
    let clamp_span = clamp.span_mm;
    let geometry = BeamGeometry {
        span_mm: clamp_span,
        flat_length_mm: frame.flat_length_mm,
        width_mm: frame.beam_width_mm,
        thickness_mm: design.material.thickness_mm,
        youngs_modulus_mpa: design.material.youngs_modulus_mpa,
    };
    let a1 = &actuators[0];
    let a2 = actuators.get(1).unwrap_or(a1);
    let derived = DerivedGeometry {
        actuator_length_mm: [a1.tie_length_mm, a2.tie_length_mm],
        preload_n: [a1.preload_n, a2.preload_n],
        switches: frame.switches.min(actuators.len() as u32),
        beam: geometry,
    };
    let inputs = model::resolve(design, &derived);
    let prediction = model::predict(&inputs);
    let (left, right) = frame.base_extent_mm(&ctx);
    let mut post_inputs = Vec::new();
    for (name, st) in &posts {
        let h = site3(&format!("{name}.tie"))
            .map(|p| p.z)
            .unwrap_or(ctx.actuator_height_mm);
        post_inputs.push((name.clone(), *st, h));
    }
    let mut mechanics = crate::mechanics::analyse(&crate::mechanics::Inputs {
        youngs_modulus_mpa: design.material.youngs_modulus_mpa,
        thickness_mm: design.material.thickness_mm,
        frame_part: &frame_name,
        frame: frame.structure(right - left),
        span_mm: clamp_span,
        beam_width_mm: frame.beam_width_mm,
        precompression_mm: geometry.precompression_mm(),
        beam_height_mm: clamp.root.z,
        posts: post_inputs,
        post_load_n: inputs
            .halves
            .iter()
            .map(|h| h.n_n + h.preload_n)
            .fold(0.0, f64::max),
    });
    annotate(&mut sheet, design, &prediction, derived.switches);
    let q = frame.clamp_query();
    let beam = BeamPose {
        face: sheet
            .face_index(&frame_name, q.beam_face)
            .ok_or_else(|| BuildError::UnknownSite(format!("{frame_name}.{}", q.beam_face)))?,
        root_flat: q.root_at,
        along_flat: (q.along - q.root_at).normalize(),
        root: clamp.root,
        dir: clamp.dir,
        normal: clamp.normal,
        span_mm: clamp.span_mm,
        flat_length_mm: frame.flat_length_mm,
        rise_mm: ctx.rest_rise_mm,
    };
    // Findings point at their part's first face in the flat sheet.
    for f in &mut mechanics.findings {
        if let Some(face) = sheet.faces.iter().find(|x| x.part == f.part) {
            let c = face.outline.bounding_box().center();
            f.at_mm = (c.x, c.y);
        }
    }
    let mut assembly = crate::assembly::check(&sheet, &folded, &resolved);
    let span_names: Vec<(String, String)> =
        spans.iter().map(|[a, b]| (a.clone(), b.clone())).collect();
    let states = crate::states::stable_states(&sheet, &beam, &resolved, &span_names);
    assembly.extend(crate::collide::check(
        &sheet,
        &states,
        design.material.thickness_mm,
    ));
    Ok(Built {
        design: design.clone(),
        parts: resolved,
        folded_report: FoldedReport {
            clamp_span_mm: clamp_span,
            actuators,
            precompression_mm: geometry.precompression_mm(),
            rise_mm: geometry.rise_mm(),
            led_sites: led[0] + led[1],
            led_arrays: led,
        },
        sheet,
        folded,
        inputs,
        prediction,
        mechanics,
        assembly,
        beam,
        states,
    })
}

/// A component's parameters as JSON (with its kind) and its validated part.
fn make<C: Component>(p: &C, ctx: &Context) -> (serde_json::Value, Result<Part, (String, String)>) {
    (to_json(C::KIND, p), p.validate(ctx).map(|_| p.build(ctx)))
}

fn to_json<T: Serialize>(kind: &str, p: &T) -> serde_json::Value {
    let mut v = serde_json::to_value(p).unwrap_or(serde_json::Value::Null);
    if let serde_json::Value::Object(m) = &mut v {
        m.insert("kind".into(), serde_json::Value::String(kind.into()));
    }
    v
}

/// The beam's clamps in the folded state.
struct Clamp {
    /// Root clamp point at mid-width of the strip, mm.
    root: DVec3,
    /// Unit vector along the beam from the root clamp.
    dir: DVec3,
    /// Unit normal of the beam's plane (the direction it buckles in).
    normal: DVec3,
    /// Distance from the root clamp along the beam to the far clamp's
    /// plane: the clamp span the walls give the beam, mm.
    span_mm: f64,
}

fn clamp_geometry(
    sheet: &Sheet,
    folded: &Folded,
    frame: &str,
    params: &BeamFrame,
) -> Result<Clamp, BuildError> {
    let q = params.clamp_query();
    let face = |n: &str| {
        sheet
            .face_index(frame, n)
            .ok_or_else(|| BuildError::UnknownSite(format!("{frame}.{n}")))
    };
    let (beam, far) = (face(q.beam_face)?, face(q.far_face)?);
    // The frame is the assembly's root part: its frame is the sheet's.
    let root = folded.point(beam, q.root_at);
    let dir = (folded.point(beam, q.along) - root).normalize();
    let n2 = folded.normal(far);
    let p2 = folded.point(far, sheet.faces[far].outline.vertices[0].p);
    let denom = n2.dot(dir);
    if denom.abs() < 1e-9 {
        return Err(BuildError::Parameter {
            key: format!("parts.{frame}.wall_fold_deg"),
            message: "the beam runs parallel to wall 2 once folded; it cannot be clamped".into(),
        });
    }
    Ok(Clamp {
        root,
        dir,
        normal: folded.normal(beam),
        span_mm: (n2.dot(p2 - root) / denom).abs(),
    })
}

/// Writes the prediction onto the ANNOTATE layer, below the sheet.
fn annotate(sheet: &mut Sheet, design: &Design, p: &Prediction, switches: u32) {
    let bb = sheet.bounding_box();
    let h = 3.0;
    let mut lines = vec![format!(
        "{} - cutfold {} - {}, {} mm",
        design.design.name,
        env!("CARGO_PKG_VERSION"),
        design.material.film,
        design.material.thickness_mm
    )];
    match p.t_osc_s {
        Some(t) if switches == 1 => lines.push(format!(
            "predicted delay {:.3} s at {:.3} A ({} model, {}); opens above {} A",
            t,
            p.current_a,
            p.model,
            design.environment.preset,
            amps(p.i_min_a)
        )),
        Some(t) => lines.push(format!(
            "predicted period {:.3} s at {:.3} A ({} model, {}); oscillates above {} A",
            t,
            p.current_a,
            p.model,
            design.environment.preset,
            amps(p.i_min_a)
        )),
        None => {
            lines.push(format!(
                "WILL NOT OSCILLATE at {:.3} A (threshold {} A):",
                p.current_a,
                amps(p.i_min_a)
            ));
            lines.extend(p.reasons.iter().cloned());
        }
    }
    for (k, text) in lines.into_iter().enumerate() {
        sheet.labels.push(Label {
            text,
            at: Point::new(bb.x0, bb.y0 - 6.0 - k as f64 * (h * 1.6)),
            height_mm: h,
            layer: Layer::Annotate,
        });
    }
}
