//! Where the beam is clamped, read off the folded sheet through what the
//! beam's part marks: the beam face and the far clamp wall by role, the
//! clamp line by two sites on the beam.

use crate::components::BeamRole;
use crate::error::BuildError;
use crate::folded::Folded;
use crate::sheet::{FaceRole, Sheet};
use glam::DVec3;
use kurbo::Point;

/// The beam's clamps in the folded state.
pub(super) struct Clamp {
    /// Sheet face index of the beam strip.
    pub beam_face: usize,
    /// Flat root clamp point (mid-width), sheet mm.
    pub root_flat: Point,
    /// Flat unit direction along the beam from the root clamp.
    pub along_flat: kurbo::Vec2,
    /// Root clamp point at mid-width of the strip, mm.
    pub root: DVec3,
    /// Unit vector along the beam from the root clamp.
    pub dir: DVec3,
    /// Unit normal of the beam's plane (the direction it buckles in).
    pub normal: DVec3,
    /// Distance from the root clamp along the beam to the far clamp's
    /// plane: the clamp span the walls give the beam, mm.
    pub span_mm: f64,
}

pub(super) fn clamp_geometry(
    sheet: &Sheet,
    folded: &Folded,
    frame: &str,
    params: &BeamRole,
) -> Result<Clamp, BuildError> {
    let missing = |what: String| BuildError::Parameter {
        key: format!("parts.{frame}"),
        message: format!("the part that holds the beam marks no {what}"),
    };
    let face = |role: FaceRole| {
        sheet
            .face_with_role(frame, role)
            .ok_or_else(|| missing(format!("{role:?} face")))
    };
    let beam = face(FaceRole::Beam)?;
    let far = face(FaceRole::FarClampWall)?;
    let site = |name: &str| {
        sheet
            .site(&format!("{frame}.{name}"))
            .map(|s| s.at)
            .ok_or_else(|| missing(format!("{name} site")))
    };
    let (root_flat, along) = (site(params.clamp_sites[0])?, site(params.clamp_sites[1])?);
    let root = folded.point(beam, root_flat);
    let dir = (folded.point(beam, along) - root).normalize();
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
        beam_face: beam,
        root_flat,
        along_flat: (along - root_flat).normalize(),
        root,
        dir,
        normal: folded.normal(beam),
        span_mm: (n2.dot(p2 - root) / denom).abs(),
    })
}
