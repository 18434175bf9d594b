//! Parametric components. Each file holds one component: its parameter
//! struct (defaults = the paper's prototype, units in the names) and a
//! builder that returns a [`Part`] in the component's own frame.
//!
//! A template's `[parts.NAME]` table names the component by `kind`; the rest
//! of the table are that component's parameters. A new component is one
//! file plus one line in the `registry!` list at the bottom of this file:
//! what a part is to the device (the beam it holds, the actuators it ties,
//! the LEDs it carries) it says through [`Component::role`], so the build
//! never asks for a component by name.

use crate::compose::Part;
use crate::error::{BuildError, Invalid};
use crate::input::{check_range, Design};
use serde::de::DeserializeOwned;

/// What a component needs to know about the rest of the design.
#[derive(Clone, Debug)]
pub struct Context {
    /// Actuator lengths of switch 1 (right) and switch 2 (left), mm.
    pub actuator_length_mm: [f64; 2],
    /// Film thickness, mm.
    pub thickness_mm: f64,
    /// Height of the actuators above the base in the assembled state, mm
    /// (set by the part that holds the beam, read by the contacts).
    pub actuator_height_mm: f64,
    /// Arch rise of the beam's rest state, mm (positive): the layout places
    /// the anchors for it (set by the build from the beam frame or a
    /// measured `beam.w_rise_mm`).
    pub rest_rise_mm: f64,
}

/// The bistable beam a part holds (the beam frame does).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeamRole {
    /// Flat length of the beam strip between its clamp folds, mm.
    pub flat_length_mm: f64,
    /// Strip width, mm.
    pub width_mm: f64,
    /// Switches sharing the beam: 2 for an oscillator, 1 for one switch.
    pub switches: u32,
    /// Height of the beam centre (the actuators' common tie point) above
    /// the base once folded, mm.
    pub centre_height_mm: f64,
    /// The part's site at the beam centre C: once folded the strip buckles,
    /// so the build places this site midway between the clamps rather than
    /// on the flat strip.
    pub centre_site: &'static str,
    /// Sites on the beam face at the root clamp and further along the
    /// beam axis: the clamp line.
    pub clamp_sites: [&'static str; 2],
    /// Nominal clamp span the part lays out, mm (the rest-state rise the
    /// anchors are placed for follows from it and the flat length).
    pub span_mm: f64,
}

/// What a part is to the mechanics check of the folded sheet.
#[derive(Clone, Debug, Default)]
pub enum Structure {
    /// Nothing the check needs.
    #[default]
    None,
    /// The frame that holds the beam.
    Frame(crate::mechanics::FrameStructure),
    /// A contact post the actuator pulls on.
    Post(crate::mechanics::PostStructure),
}

/// One actuator a part ties: from one site to another, through tie holes.
#[derive(Clone, Debug, PartialEq)]
pub struct ActuatorTie {
    /// Site at the beam end (`part.site`).
    pub from: String,
    /// Site at the contact end.
    pub to: String,
    /// Tie hole diameter, mm.
    pub hole_diameter_mm: f64,
}

/// What a part is to the device beyond its faces. The build reads it for
/// every part alike.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Role {
    /// The beam, for the one part that holds it.
    pub beam: Option<BeamRole>,
    /// Actuators tied by this part, switch 1 first.
    pub actuators: Vec<ActuatorTie>,
    /// LED sites of array 1 (lit by switch 1) and array 2.
    pub led_sites: [usize; 2],
}

/// A component kind: its name in templates and how to build it.
pub trait Component: Sized + DeserializeOwned + Default + serde::Serialize + 'static {
    /// `kind = "..."` in a template.
    const KIND: &'static str;
    /// Checks every parameter; the error names the key (relative to the
    /// part's table) and the allowed range.
    fn validate(&self, ctx: &Context) -> Result<(), Invalid>;
    /// Builds the part in its own frame.
    fn build(&self, ctx: &Context) -> Part;
    /// What the part is to the device (default: faces only).
    fn role(&self) -> Role {
        Role::default()
    }
    /// What the part is to the mechanics check (default: nothing).
    fn structure(&self, _ctx: &Context) -> Structure {
        Structure::None
    }
}

/// A component read from a template, whatever its kind.
pub trait AnyComponent {
    /// Its kind.
    fn kind(&self) -> &'static str;
    /// See [`Component::validate`].
    fn validate(&self, ctx: &Context) -> Result<(), Invalid>;
    /// See [`Component::build`].
    fn build(&self, ctx: &Context) -> Part;
    /// See [`Component::role`].
    fn role(&self) -> Role;
    /// See [`Component::structure`].
    fn structure(&self, ctx: &Context) -> Structure;
    /// Its parameters with every default filled in, and its `kind`.
    fn params_json(&self) -> serde_json::Value;
}

impl<C: Component> AnyComponent for C {
    fn kind(&self) -> &'static str {
        C::KIND
    }
    fn validate(&self, ctx: &Context) -> Result<(), Invalid> {
        Component::validate(self, ctx)
    }
    fn build(&self, ctx: &Context) -> Part {
        Component::build(self, ctx)
    }
    fn role(&self) -> Role {
        Component::role(self)
    }
    fn structure(&self, ctx: &Context) -> Structure {
        Component::structure(self, ctx)
    }
    fn params_json(&self) -> serde_json::Value {
        let mut v = serde_json::to_value(self).unwrap_or(serde_json::Value::Null);
        if let serde_json::Value::Object(m) = &mut v {
            m.insert("kind".into(), serde_json::Value::String(C::KIND.into()));
        }
        v
    }
}

/// One registered component kind.
#[derive(Clone, Copy)]
pub struct Entry {
    /// `kind = "..."` in a template.
    pub kind: &'static str,
    read: fn(&toml::Table) -> Result<Box<dyn AnyComponent>, Invalid>,
}

impl Entry {
    /// The entry of component `C`.
    #[must_use]
    pub const fn of<C: Component>() -> Entry {
        Entry {
            kind: C::KIND,
            read: read_as::<C>,
        }
    }
}

fn read_as<C: Component>(table: &toml::Table) -> Result<Box<dyn AnyComponent>, Invalid> {
    Ok(Box::new(params::<C>(table)?))
}

/// Reads part `name` from its template table: finds its kind in the
/// registry and reads its parameters. Errors name the full key.
pub fn read(name: &str, table: &toml::Table) -> Result<Box<dyn AnyComponent>, BuildError> {
    let kind = table.get("kind").and_then(|v| v.as_str()).unwrap_or("");
    let entry = REGISTRY
        .iter()
        .find(|e| e.kind == kind)
        .ok_or_else(|| BuildError::Parameter {
            key: format!("parts.{name}.kind"),
            message: format!(
                "unknown component kind {kind:?}; expected one of {}",
                kinds().join(", ")
            ),
        })?;
    (entry.read)(table).map_err(|e| param_error(name, e))
}

/// Kinds a template may use, in registry order.
#[must_use]
pub fn kinds() -> Vec<&'static str> {
    REGISTRY.iter().map(|e| e.kind).collect()
}

/// Reads a part's parameters from its template table (without `kind`).
///
/// Errors carry the key path relative to the part table.
pub fn params<C: Component>(table: &toml::Table) -> Result<C, Invalid> {
    let mut t = table.clone();
    t.remove("kind");
    serde_path_to_error::deserialize(toml::Value::Table(t))
        .map_err(|e| Invalid::new(e.path().to_string(), e.inner().message().trim()))
}

/// Turns a range failure into a build error with the full key path.
#[must_use]
pub fn param_error(part: &str, e: Invalid) -> BuildError {
    let e = e.within(&format!("parts.{part}"));
    BuildError::Parameter {
        key: e.key,
        message: e.message,
    }
}

/// A fold angle parameter: -180 to 180 degrees.
pub fn check_angle(key: &str, v: f64) -> Result<(), Invalid> {
    check(key, v, -180.0, 180.0, "degrees")
}

/// `lo <= v <= hi` for a component parameter.
pub fn check(key: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), Invalid> {
    check_range(key, v, lo, hi, unit)
}

/// Checks an optional length: 0 leaves the feature out, anything else
/// must lie in `lo..=hi` (a sliver thinner than `lo` cannot be cut or
/// folded, and would leave faces of no area).
pub fn check_or_zero(key: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), Invalid> {
    if v == 0.0 {
        return Ok(());
    }
    check_range(key, v, lo, hi, &format!("{unit} (or 0 for none)"))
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

impl Design {
    /// Adds (or replaces) part `name` with a component's parameters.
    pub fn set_part<C: Component>(&mut self, name: &str, params: &C) {
        let mut t = toml::Table::try_from(params).unwrap_or_default();
        t.insert("kind".into(), toml::Value::String(C::KIND.into()));
        self.parts.insert(name.to_string(), t);
    }
}

/// Declares each component module and registers its type: one line per
/// component. (A macro only so that adding a component is one line, not a
/// `mod` line and a registry line that can drift apart.)
macro_rules! registry {
    ($($module:ident :: $ty:ident),* $(,)?) => {
        $(pub mod $module;)*
        /// Every component kind a template may use.
        pub const REGISTRY: &[Entry] = &[$(Entry::of::<$module::$ty>()),*];
    };
}

pub mod tube;

registry! {
    beam_frame::BeamFrame,
    biased_contact::BiasedContact,
    actuator_anchors::ActuatorAnchors,
    paddle::Paddle,
    stabilizer::Stabilizer,
    led_panel::LedPanel,
    agitator::Agitator,
    bridge::Bridge,
}
