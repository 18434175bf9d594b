//! The pipeline from a [`Design`] to an annotated sheet:
//! template -> components -> net -> folded state -> model.
//!
//! ```
//! let src = cutfold::input::Source::reference();
//! let design = cutfold::input::load(&src, &[]).unwrap();
//! let built = cutfold::build::build(&design).unwrap();
//! let t = built.prediction.t_osc_s.unwrap();
//! assert!((t - 4.255).abs() < 0.01);
//! ```

use crate::components::{self, ActuatorTie, AnyComponent, BeamRole, Context};
use crate::compose::{Assembly, Part};
use crate::error::BuildError;
use crate::folded::Folded;
use crate::geom::Contour;
use crate::input::Design;
use crate::model::{self, beam::BeamGeometry, DerivedGeometry, Inputs, Prediction};
use crate::sheet::{FaceRole, Label, Layer, Sheet};
use glam::DVec3;
use kurbo::Point;
use serde::Serialize;
use std::collections::BTreeMap;

/// One actuator as built.
#[derive(Clone, Debug, Serialize)]
pub struct ActuatorSpan {
    /// Site at the beam end (`part.site`).
    pub from: String,
    /// Site at the contact end.
    pub to: String,
    /// Distance between the anchors in the folded state, mm.
    pub length_mm: f64,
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

/// Shortest actuator a design may tie, mm (the shortest CSCP the model's
/// constants are known for).
pub const MIN_ACTUATOR_MM: f64 = 10.0;

/// Builds the sheet and its prediction.
pub fn build(design: &Design) -> Result<Built, BuildError> {
    let a = &design.actuator;
    let mut parts: Vec<(String, Box<dyn AnyComponent>)> = Vec::new();
    for (name, table) in &design.parts {
        parts.push((name.clone(), components::read(name, table)?));
    }
    let beams: Vec<(String, BeamRole)> = parts
        .iter()
        .filter_map(|(n, c)| c.role().beam.map(|b| (n.clone(), b)))
        .collect();
    let (frame_name, beam) = match beams.as_slice() {
        [(n, b)] => (n.clone(), *b),
        _ => {
            return Err(BuildError::Parameter {
                key: "parts".into(),
                message: format!(
                "a design needs exactly one part that holds the beam (kind beam-frame), found {}",
                beams.len()
            ),
            })
        }
    };
    let ctx = Context {
        actuator_length_mm: [a.length_mm, a.second_length_mm.unwrap_or(a.length_mm)],
        thickness_mm: design.material.thickness_mm,
        actuator_height_mm: beam.centre_height_mm,
    };
    let mut built_parts: BTreeMap<String, Part> = BTreeMap::new();
    let mut resolved: BTreeMap<String, serde_json::Value> = BTreeMap::new();
    let mut ties: Vec<(String, Vec<ActuatorTie>)> = Vec::new();
    let mut led = [0usize; 2];
    // The beam's part first: the other parts' ranges depend on it.
    parts.sort_by_key(|(n, _)| *n != frame_name);
    for (name, c) in &parts {
        resolved.insert(name.clone(), c.params_json());
        c.validate(&ctx)
            .map_err(|e| components::param_error(name, e))?;
        let role = c.role();
        if !role.actuators.is_empty() {
            ties.push((name.clone(), role.actuators));
        }
        led[0] += role.led_sites[0];
        led[1] += role.led_sites[1];
        built_parts.insert(name.clone(), c.build(&ctx));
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
    let mut spans: Vec<(String, [String; 2])> = Vec::new();
    for (part, part_ties) in &ties {
        let mut done: Vec<&str> = Vec::new();
        for t in part_ties {
            for site in [&t.from, &t.to] {
                if done.contains(&site.as_str()) {
                    continue;
                }
                let r = t.hole_diameter_mm / 2.0;
                asm.add_hole_at_site("tie", site, |p| Contour::circle(p, r))
                    .map_err(|e| at_key(format!("parts.{part}.spans"), e))?;
                done.push(site);
            }
            spans.push((part.clone(), [t.from.clone(), t.to.clone()]));
        }
    }
    let mut sheet = asm.build(&design.design.name).map_err(|e| match e {
        BuildError::FoldNotOnEdge { ref part, .. } => at_key(format!("parts.{part}"), e),
        e => e,
    })?;
    let folded = Folded::fold(&sheet);

    let clamp = clamp_geometry(&sheet, &folded, &frame_name, &beam)?;
    let centre_site = format!("{frame_name}.{}", beam.centre_site);
    let site3 = |name: &str| -> Result<DVec3, BuildError> {
        // The folded net holds the beam straight and unbuckled; once clamped
        // its centre sits midway between the clamps, on the clamp line.
        if name == centre_site {
            return Ok(clamp.root + clamp.dir * (clamp.span_mm / 2.0));
        }
        let s = sheet
            .site(name)
            .ok_or_else(|| BuildError::UnknownSite(name.to_string()))?;
        Ok(folded.point(s.face, s.at))
    };
    let mut actuators = Vec::new();
    for (part, [from, to]) in &spans {
        let d = site3(from)?.distance(site3(to)?);
        if d < MIN_ACTUATOR_MM {
            return Err(BuildError::Parameter {
                key: format!("parts.{part}.spans"),
                message: format!(
                    "the actuator from {from} to {to} is {d:.3} mm long once folded; an actuator needs at least {MIN_ACTUATOR_MM} mm"
                ),
            });
        }
        actuators.push(ActuatorSpan {
            from: from.clone(),
            to: to.clone(),
            length_mm: d,
        });
    }
    if actuators.is_empty() {
        return Err(BuildError::Parameter {
            key: "parts".into(),
            message: "a design needs an actuator-anchors part with at least one span".into(),
        });
    }
    let clamp_span = clamp.span_mm;
    let geometry = BeamGeometry {
        span_mm: clamp_span,
        flat_length_mm: beam.flat_length_mm,
        width_mm: beam.width_mm,
        thickness_mm: design.material.thickness_mm,
        youngs_modulus_mpa: design.material.youngs_modulus_mpa,
    };
    let l1 = actuators[0].length_mm;
    let l2 = actuators.get(1).map_or(l1, |s| s.length_mm);
    let derived = DerivedGeometry {
        actuator_length_mm: [l1, l2],
        switches: beam.switches.min(actuators.len() as u32),
        beam: geometry,
    };
    let inputs = model::resolve(design, &derived);
    let prediction = model::predict(&inputs);
    annotate(&mut sheet, design, &inputs, &prediction);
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
    })
}

/// The beam's clamps in the folded state.
struct Clamp {
    /// Root clamp point at mid-width of the strip, mm.
    root: DVec3,
    /// Unit vector along the beam from the root clamp.
    dir: DVec3,
    /// Distance from the root clamp along the beam to wall 2's plane: the
    /// clamp span the walls give the beam, mm.
    span_mm: f64,
}

fn clamp_geometry(
    sheet: &Sheet,
    folded: &Folded,
    frame: &str,
    params: &BeamRole,
) -> Result<Clamp, BuildError> {
    let face = |role: FaceRole| {
        sheet
            .face_with_role(frame, role)
            .ok_or_else(|| BuildError::Parameter {
                key: format!("parts.{frame}"),
                message: format!("the part that holds the beam marks no {role:?} face"),
            })
    };
    let beam = face(FaceRole::Beam)?;
    let root_tab = face(FaceRole::BeamRootTab)?;
    let wall2 = face(FaceRole::FarClampWall)?;
    let fold = sheet
        .folds
        .iter()
        .find(|f| f.faces.contains(&beam) && f.faces.contains(&root_tab))
        .ok_or_else(|| BuildError::Parameter {
            key: format!("parts.{frame}"),
            message: "the beam has no fold with its root tab to clamp it".into(),
        })?;
    let root = folded.point(beam, fold.a.midpoint(fold.b));
    // Beam axis: from the root fold toward the far end in the flat, folded.
    let tip = folded.point(
        beam,
        fold.a.midpoint(fold.b) + kurbo::Vec2::new(params.flat_length_mm, 0.0),
    );
    let dir = (tip - root).normalize();
    let n2 = folded.normal(wall2);
    let p2 = folded.point(wall2, sheet.faces[wall2].outline.vertices[0].p);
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
        span_mm: (n2.dot(p2 - root) / denom).abs(),
    })
}

/// Writes the prediction onto the ANNOTATE layer, below the sheet.
fn annotate(sheet: &mut Sheet, design: &Design, inputs: &Inputs, p: &Prediction) {
    let bb = sheet.bounding_box();
    let h = 3.0;
    let mut lines = vec![format!(
        "{} - cutfold {} - {}, {} mm",
        design.design.name,
        env!("CARGO_PKG_VERSION"),
        design.material.film,
        design.material.thickness_mm
    )];
    lines.extend(
        model::text::verdict(inputs, p, "")
            .lines()
            .map(str::to_string),
    );
    for (k, text) in lines.into_iter().enumerate() {
        sheet.labels.push(Label {
            text,
            at: Point::new(bb.x0, bb.y0 - 6.0 - k as f64 * (h * 1.6)),
            height_mm: h,
            layer: Layer::Annotate,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{load, Source};

    fn design(sets: &[&str]) -> Design {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        load(&Source::reference(), &sets).unwrap()
    }

    fn key_of(e: BuildError) -> (String, String) {
        match e {
            BuildError::Parameter { key, message } => (key, message),
            other => panic!("expected a parameter error, got {other}"),
        }
    }

    #[test]
    fn the_reference_folds_to_its_clamp_span_and_actuator_lengths() {
        let b = build(&design(&[])).unwrap();
        assert!((b.folded_report.clamp_span_mm - 40.0).abs() < 1e-9);
        assert_eq!(b.folded_report.actuators.len(), 2);
        for a in &b.folded_report.actuators {
            assert!((a.length_mm - 69.0).abs() < 0.01, "{}", a.length_mm);
        }
        assert!((b.folded_report.precompression_mm - 0.28).abs() < 1e-9);
        assert_eq!(b.inputs.switches, 2);
        assert!((b.prediction.t_osc_s.unwrap() - 4.255).abs() < 0.001);
        // Two tie holes per actuator end site, shared at the beam centre.
        let ties = b.sheet.holes.iter().filter(|h| h.name == "tie").count();
        assert_eq!(ties, 3);
        // The annotation carries the verdict.
        assert!(b
            .sheet
            .labels
            .iter()
            .any(|l| l.text.starts_with("predicted period 4.255 s")));
    }

    #[test]
    fn a_design_needs_exactly_one_part_that_holds_the_beam() {
        let mut d = design(&[]);
        d.parts.remove("frame");
        let (key, message) = key_of(build(&d).unwrap_err());
        assert_eq!(key, "parts");
        assert!(message.contains("found 0"), "{message}");
        let mut d = design(&[]);
        let frame = d.parts["frame"].clone();
        d.parts.insert("frame2".into(), frame);
        let (_, message) = key_of(build(&d).unwrap_err());
        assert!(message.contains("found 2"), "{message}");
    }

    #[test]
    fn an_unknown_kind_lists_the_registry() {
        let d = design(&["parts.frame.kind=\"bridge\""]);
        let (key, message) = key_of(build(&d).unwrap_err());
        assert_eq!(key, "parts.frame.kind");
        for k in crate::components::kinds() {
            assert!(message.contains(k), "{message} lacks {k}");
        }
    }

    #[test]
    fn composition_errors_name_the_join_or_part() {
        let mut d = design(&[]);
        d.joins[0].parent = "frame.nowhere".into();
        let (key, message) = key_of(build(&d).unwrap_err());
        assert_eq!(key, "joins[0]");
        assert!(message.contains("no port `nowhere`"), "{message}");
        let mut d = design(&[]);
        d.joins[0].offset_mm = 500.0;
        let (key, message) = key_of(build(&d).unwrap_err());
        assert_eq!(key, "joins[0]");
        assert!(message.contains("do not meet"), "{message}");
    }

    #[test]
    fn an_actuator_too_short_to_tie_is_refused() {
        let d = design(&["parts.anchors.spans=[[\"frame.centre\", \"frame.centre\"]]"]);
        let (key, message) = key_of(build(&d).unwrap_err());
        assert_eq!(key, "parts.anchors.spans");
        assert!(message.contains("0.000 mm long"), "{message}");
    }
}
