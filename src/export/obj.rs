//! The folded shape as a Wavefront OBJ: every face as a polygon in 3D (mm),
//! grouped by part, so a viewer shows what the sheet becomes before it is
//! cut. Arcs are flattened to 0.05 mm; holes are left out (OBJ polygons
//! have none).

use crate::build::Built;
use std::fmt::Write;

/// Flattening tolerance for arcs in the 3D file, mm.
pub const TOLERANCE_MM: f64 = 0.05;

/// The OBJ text.
#[must_use]
pub fn to_string(built: &Built) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# {} folded, cutfold {}; units mm, z up (the sheet's top side)",
        built.design.design.name,
        env!("CARGO_PKG_VERSION")
    );
    let mut next = 1usize;
    let mut current_part = String::new();
    for (i, f) in built.sheet.faces.iter().enumerate() {
        if f.part != current_part {
            let _ = writeln!(s, "g {}", f.part);
            current_part = f.part.clone();
        }
        let pts = f.outline.flatten(TOLERANCE_MM);
        for p in &pts {
            let q = built.folded.point(i, *p);
            let r = |v: f64| {
                let v = crate::geom::snap(v);
                (v * 1e4).round() / 1e4
            };
            let _ = writeln!(s, "v {} {} {}", r(q.x) + 0.0, r(q.y) + 0.0, r(q.z) + 0.0);
        }
        let _ = write!(s, "f");
        for k in 0..pts.len() {
            let _ = write!(s, " {}", next + k);
        }
        let _ = writeln!(s, "  # {}.{}", f.part, f.name);
        next += pts.len();
    }
    s
}
