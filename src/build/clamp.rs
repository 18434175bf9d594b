//! Where the beam is clamped, read off the folded sheet through the faces
//! the beam's part marks with roles.

use crate::components::BeamRole;
use crate::error::BuildError;
use crate::folded::Folded;
use crate::sheet::{FaceRole, Sheet};
use glam::DVec3;

/// The beam's clamps in the folded state.
pub(super) struct Clamp {
    /// Root clamp point at mid-width of the strip, mm.
    pub root: DVec3,
    /// Unit vector along the beam from the root clamp.
    pub dir: DVec3,
    /// Distance from the root clamp along the beam to wall 2's plane: the
    /// clamp span the walls give the beam, mm.
    pub span_mm: f64,
}

pub(super) fn clamp_geometry(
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
    // Beam axis: across the root fold, into the beam face (whichever way
    // the part was turned on the sheet), folded.
    let mid = fold.a.midpoint(fold.b);
    let along = (fold.b - fold.a).normalize();
    let mut across = kurbo::Vec2::new(-along.y, along.x);
    if !sheet.faces[beam].outline.contains(mid + across * 0.01) {
        across = -across;
    }
    let tip = folded.point(beam, mid + across * params.flat_length_mm);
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
