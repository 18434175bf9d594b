//! Mechanics of the folded sheet: does the frame hold the beam's span, do
//! the contact posts stand up to the actuator's pull, do the clamps clamp.
//!
//! Thin-plate and thin-walled-section beam theory on the folded geometry
//! and the film's modulus (see `docs/mechanics.md` for every equation and
//! assumption). The structural description comes from the components
//! ([`FrameStructure`], [`PostStructure`]); the heights and the span come
//! from the folded state; the loads from the model (the clamped beam's
//! Euler load, the actuator's peak force).
//!
//! ```
//! use cutfold::mechanics::section;
//! // A 10 × 0.127 mm strip: I = b t³ / 12.
//! let i = section::rect_mm4(10.0, 0.127);
//! assert!((i - 10.0 * 0.127f64.powi(3) / 12.0).abs() < 1e-15);
//! ```

use crate::finding::{Finding, Rule, Severity};
use serde::Serialize;
use std::f64::consts::PI;

/// Poisson's ratio of polyester film (for the shear modulus).
pub const POISSON: f64 = 0.38;

/// Frame deflection allowed, as a fraction of the precompression.
pub const FRAME_ALLOWED_FRACTION: f64 = 0.10;

/// Post deflection allowed at the peak actuator force, mm.
pub const POST_ALLOWED_MM: f64 = 0.3;

/// Clamp fixity below which a clamp counts as a hinge: the share of the
/// beam's end rotation the clamp holds, k / (k + 4 E I / S).
pub const CLAMP_FIXITY_MIN: f64 = 0.9;

/// Section properties of thin-walled sections (mm, mm⁴).
pub mod section {
    /// Second moment of a solid rectangle b × t about its mid-plane,
    /// b t³ / 12, mm⁴ (a strip bending through its thickness).
    #[must_use]
    pub fn rect_mm4(width_mm: f64, thickness_mm: f64) -> f64 {
        width_mm * thickness_mm.powi(3) / 12.0
    }

    /// `layers` glued film layers act as one plate of `layers · t`:
    /// b (n t)³ / 12, mm⁴.
    #[must_use]
    pub fn laminate_mm4(width_mm: f64, thickness_mm: f64, layers: u32) -> f64 {
        rect_mm4(width_mm, thickness_mm * layers.max(1) as f64)
    }

    /// Folded channel: a web `web_mm` wide (across the bending plane) with
    /// two flanges `flange_mm` deep (in the bending plane), wall `t`,
    /// about its centroidal axis parallel to the web, mm⁴.
    #[must_use]
    pub fn channel_mm4(web_mm: f64, flange_mm: f64, t_mm: f64) -> f64 {
        let a_web = web_mm * t_mm;
        let a_fl = 2.0 * flange_mm * t_mm;
        // Distances from the web's mid-plane.
        let y_c = a_fl * (flange_mm / 2.0) / (a_web + a_fl);
        let i_web = rect_mm4(web_mm, t_mm) + a_web * y_c * y_c;
        let i_fl = 2.0 * t_mm * flange_mm.powi(3) / 12.0 + a_fl * (flange_mm / 2.0 - y_c).powi(2);
        i_web + i_fl
    }

    /// Closed box `width_mm` (across) × `depth_mm` (in the bending plane),
    /// wall `t`, thin-walled: b t d² / 2 + t d³ / 6, mm⁴.
    #[must_use]
    pub fn box_mm4(width_mm: f64, depth_mm: f64, t_mm: f64) -> f64 {
        width_mm * t_mm * depth_mm * depth_mm / 2.0 + t_mm * depth_mm.powi(3) / 6.0
    }

    /// Torsion constant of a closed thin-walled box (Bredt):
    /// J = 4 A² t / perimeter, mm⁴.
    #[must_use]
    pub fn box_torsion_mm4(width_mm: f64, depth_mm: f64, t_mm: f64) -> f64 {
        let a = width_mm * depth_mm;
        4.0 * a * a * t_mm / (2.0 * (width_mm + depth_mm))
    }

    /// Torsion constant of an open thin strip: J = b t³ / 3, mm⁴.
    #[must_use]
    pub fn strip_torsion_mm4(width_mm: f64, t_mm: f64) -> f64 {
        width_mm * t_mm.powi(3) / 3.0
    }
}

/// Tip deflection of a cantilever of length `a` under an end load:
/// P a³ / (3 E I), mm.
#[must_use]
pub fn cantilever_mm(load_n: f64, length_mm: f64, e_mpa: f64, i_mm4: f64) -> f64 {
    load_n * length_mm.powi(3) / (3.0 * e_mpa * i_mm4)
}

/// Deflection under the load of a simply supported beam of span `L`
/// loaded at `a` from one support: P a² (L − a)² / (3 E I L), mm.
#[must_use]
pub fn simply_supported_mm(load_n: f64, a_mm: f64, span_mm: f64, e_mpa: f64, i_mm4: f64) -> f64 {
    let b = span_mm - a_mm;
    load_n * a_mm * a_mm * b * b / (3.0 * e_mpa * i_mm4 * span_mm)
}

/// Centre deflection of a beam fixed at both ends under a central load:
/// P L³ / (192 E I), mm.
#[must_use]
pub fn fixed_fixed_centre_mm(load_n: f64, span_mm: f64, e_mpa: f64, i_mm4: f64) -> f64 {
    load_n * span_mm.powi(3) / (192.0 * e_mpa * i_mm4)
}

/// Euler load of a strip clamped at both ends: 4 π² E I / S², N.
#[must_use]
pub fn euler_clamped_n(e_mpa: f64, i_mm4: f64, span_mm: f64) -> f64 {
    4.0 * PI * PI * e_mpa * i_mm4 / (span_mm * span_mm)
}

/// Shear modulus from E and [`POISSON`], MPa.
#[must_use]
pub fn shear_modulus_mpa(e_mpa: f64) -> f64 {
    e_mpa / (2.0 * (1.0 + POISSON))
}

/// How a beam end is held.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ClampKind {
    /// The strip leaves the wall at a crease: a hinge (pinned end).
    Crease,
    /// The strip's end is glued flat on a panel of a closed box wall over
    /// `length_mm`: the box's torsion holds the end's slope.
    LaminatedOnBox {
        /// Glued length along the beam, mm.
        length_mm: f64,
    },
}

/// The frame as the beam sees it, from the beam-frame component.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FrameStructure {
    /// Wall width across the beam's axis, mm.
    pub wall_width_mm: f64,
    /// Wall height, mm.
    pub wall_height_mm: f64,
    /// Depth of each wall's closed box section along the beam's axis, mm
    /// (0: the wall is a single film plate).
    pub wall_box_depth_mm: f64,
    /// Width of the tie that joins the wall tops over the span, mm (0: no
    /// tie; the walls are cantilevers on the base).
    pub tie_width_mm: f64,
    /// Width of the base across the beam's axis, mm.
    pub base_width_mm: f64,
    /// How the beam's ends are held.
    pub clamp: ClampKind,
}

/// A contact post, from the biased-contact component.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PostStructure {
    /// Post width, mm.
    pub width_mm: f64,
    /// Depth of the post's closed box section toward the beam, mm (0: a
    /// single film plate on a crease).
    pub box_depth_mm: f64,
    /// Glued film layers of the post's front face.
    pub front_layers: u32,
    /// Side of the pad the flap presses on, mm.
    pub pad_mm: f64,
}

/// One post's result.
#[derive(Clone, Debug, Serialize)]
pub struct PostResult {
    /// Part name.
    pub part: String,
    /// Height of the actuator's pull above the base, mm.
    pub load_height_mm: f64,
    /// Deflection at the pull, mm.
    pub deflection_mm: f64,
}

/// One clamp's result.
#[derive(Clone, Debug, Serialize)]
pub struct ClampResult {
    /// Which end: `root` (wall 1) or `far` (wall 2).
    pub end: String,
    /// Rotational stiffness about the beam's bending axis, N·mm/rad.
    pub rotational_stiffness_n_mm_per_rad: f64,
    /// k / (k + 4 E I / S): 1 for a perfect clamp, 0 for a hinge.
    pub fixity: f64,
}

/// The `mechanics` section of the report.
#[derive(Clone, Debug, Serialize)]
pub struct Mechanics {
    /// Young's modulus used, MPa.
    pub youngs_modulus_mpa: f64,
    /// Film thickness, mm.
    pub thickness_mm: f64,
    /// Axial load the buckled beam puts on the frame (clamped Euler load
    /// 4 π² E I / S²), N.
    pub beam_axial_load_n: f64,
    /// Height of the beam's centre line above the base, mm.
    pub beam_height_mm: f64,
    /// Axial compliance of the frame as the beam sees it, mm/N.
    pub frame_compliance_mm_per_n: f64,
    /// Change of the clamp span under the beam's load, mm.
    pub frame_deflection_mm: f64,
    /// Allowed: [`FRAME_ALLOWED_FRACTION`] of the precompression, mm.
    pub frame_deflection_allowed_mm: f64,
    /// Peak actuator force the posts carry (N plus any preload), N.
    pub post_load_n: f64,
    /// The larger post deflection, mm.
    pub post_deflection_mm: f64,
    /// Allowed post deflection, mm.
    pub post_deflection_allowed_mm: f64,
    /// Every post.
    pub posts: Vec<PostResult>,
    /// Both clamps.
    pub clamps: Vec<ClampResult>,
    /// Findings when a figure is exceeded (also in the DRC).
    #[serde(skip)]
    pub findings: Vec<Finding>,
}

/// Everything [`analyse`] reads.
#[derive(Clone, Debug)]
pub struct Inputs<'a> {
    /// Young's modulus, MPa.
    pub youngs_modulus_mpa: f64,
    /// Film thickness, mm.
    pub thickness_mm: f64,
    /// Frame part name (for findings).
    pub frame_part: &'a str,
    /// The frame.
    pub frame: FrameStructure,
    /// Clamp span from the folded state, mm.
    pub span_mm: f64,
    /// Beam strip width, mm.
    pub beam_width_mm: f64,
    /// Beam precompression, mm.
    pub precompression_mm: f64,
    /// Beam centre height above the base in the folded state, mm.
    pub beam_height_mm: f64,
    /// Posts: part name, structure, pull height above the base (mm).
    pub posts: Vec<(String, PostStructure, f64)>,
    /// Peak actuator force, N.
    pub post_load_n: f64,
}

/// Compliance of one wall at the beam's height, mm/N.
fn wall_compliance(inp: &Inputs, g: f64) -> f64 {
    let f = &inp.frame;
    let (e, t, a) = (inp.youngs_modulus_mpa, inp.thickness_mm, inp.beam_height_mm);
    let (bending_i, shear_area) = if f.wall_box_depth_mm > 0.0 {
        (
            section::box_mm4(f.wall_width_mm, f.wall_box_depth_mm, t),
            2.0 * f.wall_box_depth_mm * t,
        )
    } else {
        (section::rect_mm4(f.wall_width_mm, t), f.wall_width_mm * t)
    };
    if f.tie_width_mm > 0.0 {
        // Pinned at the base crease, held at the top by the tie.
        let h = f.wall_height_mm;
        let b = simply_supported_mm(1.0, a, h, e, bending_i);
        // Shear: the share of the load each support carries over its arm.
        let s = (a * (h - a) / h) / (g * shear_area);
        b + s
    } else {
        // Cantilever from the base (taken as fixed: the favourable case).
        cantilever_mm(1.0, a, e, bending_i) + a / (g * shear_area)
    }
}

/// Compliance of the base and the tie (or of the base's bending when there
/// is no tie), as the clamp span sees it, mm/N.
fn base_compliance(inp: &Inputs) -> f64 {
    let f = &inp.frame;
    let (e, t, a, s) = (
        inp.youngs_modulus_mpa,
        inp.thickness_mm,
        inp.beam_height_mm,
        inp.span_mm,
    );
    let a_base = f.base_width_mm * t;
    if f.tie_width_mm > 0.0 {
        let h = f.wall_height_mm;
        // Base carries (H − a)/H of the load, the tie a/H; each stretch
        // moves the clamp by the same share.
        let base = ((h - a) / h).powi(2) * s / (e * a_base);
        let tie_len = s + 2.0 * f.wall_box_depth_mm;
        let tie = (a / h).powi(2) * tie_len / (e * f.tie_width_mm * t);
        base + tie
    } else {
        // The base carries the walls' moment P a over the span: end
        // rotation P a S / (E I), opening a · that; plus its stretch.
        let i_base = section::rect_mm4(f.base_width_mm, t);
        a * a * s / (e * i_base) + s / (e * a_base)
    }
}

fn clamp_result(inp: &Inputs, end: &str, g: f64) -> ClampResult {
    let (e, t) = (inp.youngs_modulus_mpa, inp.thickness_mm);
    let f = &inp.frame;
    let beam_end = 4.0 * e * section::rect_mm4(inp.beam_width_mm, t) / inp.span_mm;
    let k = match f.clamp {
        ClampKind::Crease => 0.0,
        ClampKind::LaminatedOnBox { length_mm } => {
            // The glued end (two layers) bends over its length in series
            // with the box twisting between the base and the tie (or the
            // base alone).
            let j = if f.wall_box_depth_mm > 0.0 {
                section::box_torsion_mm4(f.wall_width_mm, f.wall_box_depth_mm, t)
            } else {
                section::strip_torsion_mm4(f.wall_width_mm, t)
            };
            let a = inp.beam_height_mm;
            let h = f.wall_height_mm;
            let twist = if f.tie_width_mm > 0.0 {
                g * j * (1.0 / a + 1.0 / (h - a))
            } else {
                g * j / a
            };
            let glued = e * section::laminate_mm4(inp.beam_width_mm, t, 2) / length_mm.max(1e-3);
            1.0 / (1.0 / twist + 1.0 / glued)
        }
    };
    ClampResult {
        end: end.into(),
        rotational_stiffness_n_mm_per_rad: k,
        fixity: k / (k + beam_end),
    }
}

/// Deflection of one post at the pull, mm.
#[must_use]
pub fn post_deflection_mm(
    p: &PostStructure,
    load_n: f64,
    height_mm: f64,
    e_mpa: f64,
    t_mm: f64,
) -> f64 {
    let g = shear_modulus_mpa(e_mpa);
    if p.box_depth_mm > 0.0 {
        // The box stands on its crease and bears on its inner edge: a
        // cantilever from the base; plus the front face spanning between
        // the side panels under the flap's pressure.
        let i = section::box_mm4(p.width_mm, p.box_depth_mm, t_mm);
        let bend = cantilever_mm(load_n, height_mm, e_mpa, i);
        let shear = load_n * height_mm / (g * 2.0 * p.box_depth_mm * t_mm);
        let face_i = section::laminate_mm4(p.pad_mm, t_mm, p.front_layers);
        let face = fixed_fixed_centre_mm(load_n, p.width_mm, e_mpa, face_i);
        bend + shear + face
    } else {
        let i = section::laminate_mm4(p.width_mm, t_mm, p.front_layers);
        cantilever_mm(load_n, height_mm, e_mpa, i)
    }
}

/// Runs every check.
pub fn analyse(inp: &Inputs) -> Mechanics {
    let (e, t) = (inp.youngs_modulus_mpa, inp.thickness_mm);
    let g = shear_modulus_mpa(e);
    let load = euler_clamped_n(e, section::rect_mm4(inp.beam_width_mm, t), inp.span_mm);
    // Both walls in series with the base (and tie).
    let compliance = 2.0 * wall_compliance(inp, g) + base_compliance(inp);
    let frame_mm = compliance * load;
    let frame_allowed = FRAME_ALLOWED_FRACTION * inp.precompression_mm;
    let mut findings = Vec::new();
    if inp.precompression_mm <= 0.0 {
        findings.push(Finding {
            severity: Severity::Error,
            rule: Rule::FrameStiffness,
            part: inp.frame_part.to_string(),
            at_mm: (0.0, 0.0),
            message: format!(
                "the beam is not compressed: the folded clamp span {:.3} mm is not shorter than the strip (precompression {:.3} mm)",
                inp.span_mm, inp.precompression_mm
            ),
        });
    } else if frame_mm > frame_allowed {
        findings.push(Finding {
            severity: Severity::Error,
            rule: Rule::FrameStiffness,
            part: inp.frame_part.to_string(),
            at_mm: (0.0, 0.0),
            message: format!(
                "frame too compliant: {frame_mm:.3} mm under {load:.2} N, allowed {frame_allowed:.3} mm{}",
                if inp.frame.wall_box_depth_mm <= 0.0 || inp.frame.tie_width_mm <= 0.0 {
                    " (single-plate walls or no top tie)"
                } else {
                    ""
                }
            ),
        });
    }
    let posts: Vec<PostResult> = inp
        .posts
        .iter()
        .map(|(name, p, h)| PostResult {
            part: name.clone(),
            load_height_mm: *h,
            deflection_mm: post_deflection_mm(p, inp.post_load_n, *h, e, t),
        })
        .collect();
    for p in &posts {
        if p.deflection_mm > POST_ALLOWED_MM {
            findings.push(Finding {
                severity: Severity::Error,
                rule: Rule::PostStiffness,
                part: p.part.clone(),
                at_mm: (0.0, 0.0),
                message: format!(
                    "post too compliant: {:.3} mm under {:.2} N, allowed {POST_ALLOWED_MM} mm",
                    p.deflection_mm, inp.post_load_n
                ),
            });
        }
    }
    let clamps: Vec<ClampResult> = ["root", "far"]
        .iter()
        .map(|end| clamp_result(inp, end, g))
        .collect();
    for c in &clamps {
        if c.fixity < CLAMP_FIXITY_MIN {
            findings.push(Finding {
                severity: Severity::Error,
                rule: Rule::Clamp,
                part: inp.frame_part.to_string(),
                at_mm: (0.0, 0.0),
                message: format!(
                    "the beam's {} end is not clamped: fixity {:.2} ({:.3} N·mm/rad), needs {CLAMP_FIXITY_MIN}",
                    c.end, c.fixity, c.rotational_stiffness_n_mm_per_rad
                ),
            });
        }
    }
    Mechanics {
        youngs_modulus_mpa: e,
        thickness_mm: t,
        beam_axial_load_n: load,
        beam_height_mm: inp.beam_height_mm,
        frame_compliance_mm_per_n: compliance,
        frame_deflection_mm: frame_mm,
        frame_deflection_allowed_mm: frame_allowed,
        post_load_n: inp.post_load_n,
        post_deflection_mm: posts.iter().map(|p| p.deflection_mm).fold(0.0, f64::max),
        post_deflection_allowed_mm: POST_ALLOWED_MM,
        posts,
        clamps,
        findings,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const E: f64 = 4000.0;
    const T: f64 = 0.127;

    /// A cantilever strip loaded at its tip, against the closed form and
    /// against the issue's hand figure (16 mm wall, 7 mm arm, 0.17 N).
    #[test]
    fn cantilever_strip_matches_the_closed_form() {
        let i = section::rect_mm4(16.0, T);
        let d = cantilever_mm(0.17, 7.0, E, i);
        let closed = 0.17 * 343.0 / (3.0 * E * 16.0 * T * T * T / 12.0);
        assert!((d - closed).abs() < 1e-12);
        assert!((d - 1.78).abs() < 0.01, "{d}");
    }

    /// A folded channel: the thin-walled formula against the section
    /// summed from thin strips numerically.
    #[test]
    fn folded_channel_matches_a_numerical_section() {
        let (b, d) = (16.0, 6.0);
        let i = section::channel_mm4(b, d, T);
        // Slice the section into 0.001 mm² cells.
        let mut cells: Vec<(f64, f64)> = Vec::new(); // (area, y)
        let n = 2000;
        for k in 0..n {
            // web: y in [-t/2, t/2]
            let y = -T / 2.0 + (k as f64 + 0.5) * T / n as f64;
            cells.push((b * T / n as f64, y));
            // flanges: y in [t/2, d]
            let y = T / 2.0 + (k as f64 + 0.5) * (d - T / 2.0) / n as f64;
            cells.push((2.0 * T * (d - T / 2.0) / n as f64, y));
        }
        let a: f64 = cells.iter().map(|c| c.0).sum();
        let yc: f64 = cells.iter().map(|c| c.0 * c.1).sum::<f64>() / a;
        let num: f64 = cells.iter().map(|c| c.0 * (c.1 - yc).powi(2)).sum::<f64>()
            + 2.0 * (d - T / 2.0) * T.powi(3) / 12.0;
        // Thin-walled theory measures flanges from the web's mid-plane:
        // agree within 3 %.
        assert!((i - num).abs() / num < 0.03, "{i} vs {num}");
        // And a channel is hundreds of times stiffer than its web alone.
        assert!(i / section::rect_mm4(b, T) > 1000.0);
    }

    #[test]
    fn box_and_torsion_closed_forms() {
        // Thin box: two flanges b t at ±d/2 plus two webs t d³ / 12.
        let i = section::box_mm4(16.0, 6.0, T);
        let by_parts = 2.0 * 16.0 * T * 9.0 + 2.0 * T * 216.0 / 12.0;
        assert!((i - by_parts).abs() < 1e-9);
        let j = section::box_torsion_mm4(16.0, 6.0, T);
        assert!((j - 4.0 * 96.0f64.powi(2) * T / 44.0).abs() < 1e-9);
        assert!(j / section::strip_torsion_mm4(16.0, T) > 1000.0);
    }

    #[test]
    fn simply_supported_is_a_sixteenth_of_the_cantilever_at_midspan() {
        // P L³/48EI at midspan of span L versus P (L/2)³ / 3EI.
        let i = 1.0;
        let ss = simply_supported_mm(1.0, 7.0, 14.0, E, i);
        assert!((ss - 14f64.powi(3) / (48.0 * E)).abs() < 1e-12);
        assert!((fixed_fixed_centre_mm(1.0, 14.0, E, i) * 4.0 - ss).abs() < 1e-12);
    }

    #[test]
    fn reference_beam_euler_load_is_0_17_n() {
        let p = euler_clamped_n(E, section::rect_mm4(10.0, T), 40.0);
        assert!((p - 0.1685).abs() < 0.001, "{p}");
    }

    fn frame(box_mm: f64, tie: f64, clamp: ClampKind) -> Inputs<'static> {
        Inputs {
            youngs_modulus_mpa: E,
            thickness_mm: T,
            frame_part: "frame",
            frame: FrameStructure {
                wall_width_mm: 16.0,
                wall_height_mm: 14.0,
                wall_box_depth_mm: box_mm,
                tie_width_mm: tie,
                base_width_mm: 130.0,
                clamp,
            },
            span_mm: 40.0,
            beam_width_mm: 10.0,
            precompression_mm: 0.28,
            beam_height_mm: 7.0,
            posts: vec![(
                "contact_right".into(),
                PostStructure {
                    width_mm: 12.0,
                    box_depth_mm: 6.0,
                    front_layers: 2,
                    pad_mm: 6.0,
                },
                7.0,
            )],
            post_load_n: 0.7644,
        }
    }

    #[test]
    fn single_plate_walls_fail_and_boxes_with_a_tie_pass() {
        let m = analyse(&frame(0.0, 0.0, ClampKind::Crease));
        assert!(m.frame_deflection_mm > 3.0, "{}", m.frame_deflection_mm);
        assert!(m
            .findings
            .iter()
            .any(|f| f.rule == "frame-stiffness" && f.message.starts_with("frame too compliant")));
        assert!(m.findings.iter().any(|f| f.rule == "clamp"));
        let m = analyse(&frame(
            6.0,
            16.0,
            ClampKind::LaminatedOnBox { length_mm: 6.0 },
        ));
        assert!(m.frame_deflection_mm < m.frame_deflection_allowed_mm);
        assert!((m.frame_deflection_allowed_mm - 0.028).abs() < 1e-12);
        assert!(m.post_deflection_mm < 0.3, "{}", m.post_deflection_mm);
        assert!(m.clamps.iter().all(|c| c.fixity > 0.9));
        assert!(m.findings.is_empty(), "{:?}", m.findings);
    }

    #[test]
    fn a_single_plate_post_bends_millimetres() {
        let p = PostStructure {
            width_mm: 14.0,
            box_depth_mm: 0.0,
            front_layers: 1,
            pad_mm: 6.0,
        };
        let d = post_deflection_mm(&p, 0.42, 7.0, E, T);
        assert!(d > 4.0 && d < 6.0, "{d}");
    }
}
