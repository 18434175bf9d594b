//! The folded device in stable state 1 as a Wavefront OBJ (mm, z up):
//! one `o` and one `g` per part with its faces as triangles (holes
//! respected), and each actuator as an `l` line in its own object. No
//! comment follows a record, and names are one token, so trimesh, assimp
//! and other strict readers load it. The `.glb` holds both states.

use crate::build::Built;
use crate::states::StableState;
use std::fmt::Write;

/// Flattening tolerance for arcs in the 3D file, mm.
pub const TOLERANCE_MM: f64 = crate::states::TOLERANCE_MM;

/// A name as one OBJ token: letters, digits and `_` only.
#[must_use]
pub fn token(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if s.is_empty() {
        "unnamed".into()
    } else {
        s
    }
}

fn num(v: f64) -> f64 {
    let v = crate::geom::snap(v);
    (v * 1e4).round() / 1e4 + 0.0
}

/// The OBJ text of one state.
#[must_use]
pub fn state_to_string(built: &Built, state: &StableState) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# {} folded ({}), cutfold {}; units mm, z up (the sheet's top side)",
        token(&built.design.design.name),
        state.name,
        env!("CARGO_PKG_VERSION")
    );
    let mut parts: Vec<&str> = state.faces.iter().map(|f| f.part.as_str()).collect();
    parts.sort();
    parts.dedup();
    let mut next = 1usize;
    for part in parts {
        let t = token(part);
        let _ = writeln!(s, "o {t}\ng {t}");
        for f in state.faces.iter().filter(|f| f.part == part) {
            for v in &f.vertices {
                let _ = writeln!(s, "v {} {} {}", num(v.x), num(v.y), num(v.z));
            }
            for tri in &f.triangles {
                let _ = writeln!(
                    s,
                    "f {} {} {}",
                    next + tri[0] as usize,
                    next + tri[1] as usize,
                    next + tri[2] as usize
                );
            }
            next += f.vertices.len();
        }
    }
    for (name, a, b) in &state.actuators {
        let t = token(name);
        let _ = writeln!(s, "o {t}\ng {t}");
        for v in [a, b] {
            let _ = writeln!(s, "v {} {} {}", num(v.x), num(v.y), num(v.z));
        }
        let _ = writeln!(s, "l {} {}", next, next + 1);
        next += 2;
    }
    s
}

/// The OBJ text (stable state 1).
#[must_use]
pub fn to_string(built: &Built) -> String {
    match built.states.first() {
        Some(st) => state_to_string(built, st),
        None => String::new(),
    }
}
