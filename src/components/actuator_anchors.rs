//! Actuator anchors: the tie holes where each CSCP actuator is knotted, and
//! which sites each actuator spans. The actuator length in the assembled
//! state (the distance between its two anchors once folded) is derived from
//! the folded net and read by the period model.

use super::{check, ActuatorTie, Component, Context, Role};
use crate::error::Invalid;
use crate::compose::Part;
use serde::{Deserialize, Serialize};

/// Parameters of the actuator anchors.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ActuatorAnchors {
    /// Tie hole diameter, mm (the conductive yarn passes through it).
    pub hole_diameter_mm: f64,
    /// Actuators as `[from, to]` site pairs, switch 1 first.
    pub spans: Vec<[String; 2]>,
}

impl Default for ActuatorAnchors {
    fn default() -> Self {
        ActuatorAnchors {
            hole_diameter_mm: 1.2,
            spans: vec![
                ["frame.centre".into(), "contact_right.tie".into()],
                ["frame.centre".into(), "contact_left.tie".into()],
            ],
        }
    }
}

impl Component for ActuatorAnchors {
    const KIND: &'static str = "actuator-anchors";

    fn validate(&self, _ctx: &Context) -> Result<(), Invalid> {
        check("hole_diameter_mm", self.hole_diameter_mm, 0.3, 5.0, "mm")?;
        if self.spans.is_empty() || self.spans.len() > 2 {
            return Err(Invalid::new("spans",
                format!("expected one or two actuators, found {}", self.spans.len()),
            ));
        }
        Ok(())
    }

    fn role(&self) -> Role {
        Role {
            actuators: self
                .spans
                .iter()
                .map(|[from, to]| ActuatorTie {
                    from: from.clone(),
                    to: to.clone(),
                    hole_diameter_mm: self.hole_diameter_mm,
                })
                .collect(),
            ..Role::default()
        }
    }

    /// Anchors add holes to other parts' faces; they have no faces of their
    /// own.
    fn build(&self, _ctx: &Context) -> Part {
        Part::default()
    }
}
