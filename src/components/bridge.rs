//! Bridge: a plain strip of film that joins two parts at a distance, for
//! designs made of several devices on one sheet (two oscillators, say). It
//! hangs from one part's edge by its `hinge` port and offers its far edge
//! as the `end` port for the next.
//!
//! ```text
//!   +--------+  <- hinge port
//!   |        |
//!   | bridge |  length_mm
//!   |        |
//!   +--------+  <- end port
//! ```

use super::{check, hinge_face, Component, Context};
use crate::compose::Part;
use crate::error::Invalid;
use kurbo::Point;
use serde::{Deserialize, Serialize};

/// Parameters of a bridge.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Bridge {
    /// Width along the edges it joins, mm.
    pub width_mm: f64,
    /// Distance between the two edges, mm.
    pub length_mm: f64,
}

impl Default for Bridge {
    fn default() -> Self {
        Bridge {
            width_mm: 12.0,
            length_mm: 40.0,
        }
    }
}

impl Component for Bridge {
    const KIND: &'static str = "bridge";

    fn validate(&self, _ctx: &Context) -> Result<(), Invalid> {
        check("width_mm", self.width_mm, 2.0, 500.0, "mm")?;
        check("length_mm", self.length_mm, 2.0, 1000.0, "mm")
    }

    fn build(&self, _ctx: &Context) -> Part {
        let mut p = Part::default();
        let (w, l) = (self.width_mm, self.length_mm);
        let f = hinge_face(&mut p, "bridge", w, l);
        // Runs left to right along the far edge, opposite to the hinge.
        p.port("end", f, Point::new(-w / 2.0, -l), Point::new(w / 2.0, -l));
        p
    }
}
