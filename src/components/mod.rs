//! Parametric components. Each file holds one component: its parameter
//! struct (defaults = the paper's prototype, units in the names) and a
//! builder that returns a [`Part`] in the component's own frame.
//!
//! A template's `[parts.NAME]` table names the component by `kind`; the rest
//! of the table are that component's parameters.

pub mod actuator_anchors;
pub mod agitator;
pub mod beam_frame;
pub mod biased_contact;
pub mod led_panel;
pub mod paddle;
pub mod stabilizer;

use crate::compose::Part;
use crate::error::BuildError;
use serde::de::DeserializeOwned;

/// What a component needs to know about the rest of the design.
#[derive(Clone, Debug)]
pub struct Context {
    /// Actuator lengths of switch 1 (right) and switch 2 (left), mm.
    pub actuator_length_mm: [f64; 2],
    /// Film thickness, mm.
    pub thickness_mm: f64,
    /// Height of the actuators above the base in the assembled state, mm
    /// (set by the beam frame, read by the contacts).
    pub actuator_height_mm: f64,
    /// Arch rise of the beam's rest state, mm (positive): the layout places
    /// the anchors for it (set by the build from the beam frame or a
    /// measured `beam.w_rise_mm`).
    pub rest_rise_mm: f64,
}

/// A component kind: its name in templates and how to build it.
pub trait Component: Sized + DeserializeOwned + Default + serde::Serialize {
    /// `kind = "..."` in a template.
    const KIND: &'static str;
    /// Checks every parameter; the error names the key (relative to the
    /// part's table) and the allowed range.
    fn validate(&self, ctx: &Context) -> Result<(), (String, String)>;
    /// Builds the part in its own frame.
    fn build(&self, ctx: &Context) -> Part;
}

/// Kinds a template may use.
pub const KINDS: &[&str] = &[
    beam_frame::BeamFrame::KIND,
    biased_contact::BiasedContact::KIND,
    actuator_anchors::ActuatorAnchors::KIND,
    paddle::Paddle::KIND,
    stabilizer::Stabilizer::KIND,
    led_panel::LedPanel::KIND,
    agitator::Agitator::KIND,
];

/// Reads a part's parameters from its template table (without `kind`).
///
/// Errors carry the key path relative to the part table.
pub fn params<C: Component>(table: &toml::Table) -> Result<C, (String, String)> {
    let mut t = table.clone();
    t.remove("kind");
    serde_path_to_error::deserialize(toml::Value::Table(t))
        .map_err(|e| (e.path().to_string(), e.inner().message().trim().to_string()))
}

/// Turns a range failure into a build error with the full key path.
pub fn param_error(part: &str, (key, message): (String, String)) -> BuildError {
    BuildError::Parameter {
        key: format!("parts.{part}.{key}"),
        message,
    }
}

/// A fold angle parameter: -180 to 180 degrees.
pub fn check_angle(key: &str, v: f64) -> Result<(), (String, String)> {
    check(key, v, -180.0, 180.0, "degrees")
}

/// `lo <= v <= hi` for a component parameter.
pub fn check(key: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), (String, String)> {
    crate::template::check_range(key, v, lo, hi, unit)
}

/// Adds a `width_mm` × `length_mm` face hanging below y = 0 with the
/// `hinge` port along its top edge: the way parts that join an edge of
/// another part begin. Returns the face index.
pub fn hinge_face(p: &mut Part, name: &str, width_mm: f64, length_mm: f64) -> usize {
    let f = p.face(
        name,
        crate::geom::Contour::rect(-width_mm / 2.0, -length_mm, width_mm, length_mm),
    );
    p.port(
        "hinge",
        f,
        kurbo::Point::new(width_mm / 2.0, 0.0),
        kurbo::Point::new(-width_mm / 2.0, 0.0),
    );
    f
}
