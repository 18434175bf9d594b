//! The design schema: what a template may say, with units in every name
//! and the paper's prototype as every default.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A whole design as declared by a template.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Name and description.
    pub design: DesignInfo,
    /// Sheet material.
    #[serde(default)]
    pub material: Material,
    /// Power supply.
    #[serde(default)]
    pub supply: Supply,
    /// Cooling environment.
    #[serde(default)]
    pub environment: Environment,
    /// CSCP actuator.
    #[serde(default)]
    pub actuator: Actuator,
    /// Measured beam characteristics (override the geometry model).
    #[serde(default)]
    pub beam: BeamMeasured,
    /// Period model options.
    #[serde(default)]
    pub model: ModelOptions,
    /// Declared tolerances for the period band.
    #[serde(default)]
    pub tolerance: Tolerances,
    /// Parts by instance name; each table has a `kind` and that component's
    /// parameters.
    #[serde(default)]
    pub parts: BTreeMap<String, toml::Table>,
    /// How parts join, in placement order.
    #[serde(default)]
    pub joins: Vec<JoinSpec>,
    /// Ports this design offers when it is included in another:
    /// `name = "part.port"`.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub ports: BTreeMap<String, String>,
    /// Named numbers that expressions may use by their bare name.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub params: BTreeMap<String, f64>,
    /// Copper the maker adds beyond the parts' own (pads and routes in
    /// sheet coordinates).
    #[serde(default, skip_serializing_if = "ExtraCopper::is_empty")]
    pub circuit: ExtraCopper,
    /// The included templates, with the sections that hold for the parts
    /// under each prefix (empty for a design without includes).
    #[serde(skip)]
    pub units: Vec<Unit>,
}

/// An included template: its prefix and its own sections (supply,
/// actuator, environment, ...) for the parts under that prefix.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    /// The include's part name, e.g. `osc` (nested: `outer.osc`).
    pub prefix: String,
    /// Its design-level sections (no parts or joins).
    pub design: Box<Design>,
    /// The ports it exposes, by name, as flat `part.port` names.
    pub ports: BTreeMap<String, String>,
}

impl Design {
    /// The sections that hold for part `part`: those of the innermost
    /// include whose prefix it carries, else the design's own.
    #[must_use]
    pub fn sections_for(&self, part: &str) -> &Design {
        self.unit_of(part).map_or(self, |u| &u.design)
    }

    /// The include prefix of part `part` (`""` outside any include).
    #[must_use]
    pub fn prefix_of(&self, part: &str) -> &str {
        self.unit_of(part).map_or("", |u| u.prefix.as_str())
    }

    /// The innermost include whose prefix part `part` carries.
    fn unit_of(&self, part: &str) -> Option<&Unit> {
        self.units
            .iter()
            .filter(|u| part.starts_with(&format!("{}.", u.prefix)))
            .max_by_key(|u| u.prefix.len())
    }
}

impl Design {
    /// The built-in reference oscillator, as a value to edit from a design
    /// script.
    #[must_use]
    pub fn reference() -> Design {
        super::load(&super::Source::reference(), &[]).expect("the built-in template is valid")
    }

    /// Appends a join: `child` (`part.port`) on `parent` with a fold. An
    /// included design's exposed port may stand for either end
    /// (`osc.bottom`).
    pub fn join(&mut self, parent: &str, child: &str, fold_deg: f64, offset_mm: f64) {
        let (parent, child) = (self.port(parent), self.port(child));
        self.joins.push(JoinSpec {
            parent,
            child,
            fold_deg,
            offset_mm,
        });
    }
}

/// Design name and description.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DesignInfo {
    /// Output file stem, e.g. `oscillator`.
    pub name: String,
    /// One line for people.
    #[serde(default)]
    pub description: String,
}

/// Sheet material.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Material {
    /// What to buy.
    pub film: String,
    /// Film thickness, mm.
    pub thickness_mm: f64,
    /// Young's modulus, MPa.
    pub youngs_modulus_mpa: f64,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            film: "DuraLar polyester film".into(),
            thickness_mm: 0.127,
            youngs_modulus_mpa: 4000.0,
        }
    }
}

/// Power supply: a current source (default) or, with `voltage_v`, a
/// voltage source with an internal resistance (a battery).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Supply {
    /// Supply current of the current source, A.
    pub current_a: f64,
    /// Voltage of a voltage source, V (absent: current source).
    pub voltage_v: Option<f64>,
    /// Internal resistance of the voltage source, Ω.
    pub internal_ohm: f64,
    /// Resistance of one closed contact, Ω.
    pub contact_ohm: f64,
}

impl Default for Supply {
    fn default() -> Self {
        Supply {
            current_a: 0.60,
            voltage_v: None,
            internal_ohm: 0.0,
            contact_ohm: 0.0,
        }
    }
}

/// Cooling constants to start from (`environment.preset`).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// Forced air: the paper's fitted C_th and λ.
    ForcedAir,
    /// Under water: λ refitted to the paper's 1.21 s at 1.58 A.
    Water,
    /// The template gives C_th and λ itself.
    Custom,
}

impl Preset {
    /// The name a template uses.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Preset::ForcedAir => "forced-air",
            Preset::Water => "water",
            Preset::Custom => "custom",
        }
    }
}

impl std::fmt::Display for Preset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Heat model of the period prediction (`model.heat`).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum HeatModel {
    /// The paper's Eq. 2: each pull starts at ambient.
    Eq2,
    /// Steady state: each pull starts with the heat left from the last.
    Leftover,
}

impl HeatModel {
    /// The name a template uses.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            HeatModel::Eq2 => "eq2",
            HeatModel::Leftover => "leftover",
        }
    }
}

impl std::fmt::Display for HeatModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Cooling environment of the actuators.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Environment {
    /// Which cooling constants to start from.
    pub preset: Preset,
    /// Heat capacity C_th at the reference actuator length, W·s/°C
    /// (required for `custom`, overrides the preset otherwise).
    pub c_th_ws_per_c: Option<f64>,
    /// Heat loss coefficient λ at the reference actuator length, W/°C.
    pub lambda_w_per_c: Option<f64>,
    /// Cooling time constant of a released actuator, s (default:
    /// C_th/λ divided by `cooling_ratio`).
    pub cooling_time_constant_s: Option<f64>,
    /// Cooling ratio r = τ/τ_c of a released actuator (dimensionless).
    pub cooling_ratio: f64,
}

impl Default for Environment {
    fn default() -> Self {
        Environment {
            preset: Preset::ForcedAir,
            c_th_ws_per_c: None,
            lambda_w_per_c: None,
            cooling_time_constant_s: None,
            // model::paper::COOLING_RATIO (tested equal).
            cooling_ratio: 3.0,
        }
    }
}

/// The CSCP actuator (conductive super-coiled polymer).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Actuator {
    /// Tied length between the knots, mm. The layout places the contacts
    /// so the anchors are this far apart with the beam in the rest state
    /// that makes the actuator taut: tied at this length it has no preload.
    pub length_mm: f64,
    /// Length actually tied when it differs from the layout's `length_mm`,
    /// mm: the stretch (anchor distance minus this) is a preload of
    /// −k × stretch that the model takes into the force balance.
    pub tie_length_mm: Option<f64>,
    /// Same for switch 2 (defaults to `tie_length_mm` when both actuators
    /// share one length), mm.
    pub second_tie_length_mm: Option<f64>,
    /// Length of switch 2's actuator when it differs (asymmetric
    /// oscillator), mm.
    pub second_length_mm: Option<f64>,
    /// Length at which the constants below were measured, mm.
    pub reference_length_mm: f64,
    /// Electrical resistance at the reference length, Ω (scales with length).
    pub resistance_ohm: f64,
    /// Spring constant k at the reference length, N/mm (negative: tension
    /// falls as it shortens; scales with 1/length).
    pub stiffness_n_per_mm: f64,
    /// Thermal force coefficient c_T, N/°C.
    pub thermal_force_n_per_c: f64,
    /// Temperature coefficient α of the resistance, 1/°C
    /// (R = R0 (1 + α ΔT); 0: constant R, the paper's model).
    pub alpha_per_c: f64,
}

impl Default for Actuator {
    fn default() -> Self {
        Actuator {
            length_mm: 69.0,
            tie_length_mm: None,
            second_tie_length_mm: None,
            second_length_mm: None,
            reference_length_mm: 69.0,
            resistance_ohm: 3.8,
            stiffness_n_per_mm: -0.28,
            thermal_force_n_per_c: 1.6e-2,
            alpha_per_c: 0.0,
        }
    }
}

/// Measured beam characteristics; any given here overrides the value the
/// geometry model derives.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct BeamMeasured {
    /// Centre position of the arch apex before a pull, mm (negative).
    pub w_rise_mm: Option<f64>,
    /// Snap-through position, mm (negative: before flat).
    pub w_snap_mm: Option<f64>,
    /// Snap-back position, mm (positive, mirrored frame of switch 2).
    pub w_snap_back_mm: Option<f64>,
    /// Snap-through force, N.
    pub f_snap_n: Option<f64>,
    /// Snap-back force, N.
    pub f_snap_back_n: Option<f64>,
}

/// Options of the period model.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ModelOptions {
    /// How the heat an actuator keeps between pulls is treated.
    pub heat: HeatModel,
    /// Reset fraction f: a released actuator's contact closes again (the
    /// beam stalls) when its leftover force is f·N or more as the other
    /// snaps; defines T_cool.
    pub cooling_fraction: f64,
    /// Duration of one snap, s, added twice per period.
    pub snap_duration_s: f64,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            heat: HeatModel::Leftover,
            // model::paper::RESET_FRACTION (tested equal).
            cooling_fraction: 0.0278,
            snap_duration_s: 0.0,
        }
    }
}

/// Declared tolerances (± half-widths, drawn uniformly) for the period
/// band; see `docs/model.md`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Tolerances {
    /// Cut position, mm (0.05 laser; use 0.1 for a blade cutter).
    pub cut_mm: f64,
    /// Fold angle of each frame wall, degrees.
    pub fold_deg: f64,
    /// Actuator resistance, relative.
    pub resistance_rel: f64,
    /// Actuator spring constant, relative.
    pub stiffness_rel: f64,
    /// Heat capacity C_th, relative.
    pub c_th_rel: f64,
    /// Heat loss coefficient λ, relative.
    pub lambda_rel: f64,
    /// Monte Carlo samples.
    pub samples: u32,
    /// Seed of the random stream.
    pub seed: u64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            cut_mm: 0.05,
            fold_deg: 2.0,
            resistance_rel: 0.05,
            stiffness_rel: 0.10,
            c_th_rel: 0.04,
            lambda_rel: 0.025,
            samples: 1000,
            seed: 1,
        }
    }
}

/// One join: the child part's port on the parent's port, with a fold.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct JoinSpec {
    /// `part.port` of the placed parent.
    pub parent: String,
    /// `part.port` of the part being placed.
    pub child: String,
    /// Fold angle, degrees; valley positive, mountain negative.
    pub fold_deg: f64,
    /// Shift along the parent port from centred, mm.
    #[serde(default)]
    pub offset_mm: f64,
}

/// Extra copper in a template's `[circuit]`: pads and routes placed in
/// sheet coordinates (mm, y up, as the findings and the report give them).
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ExtraCopper {
    /// Extra pads.
    pub pads: Vec<ExtraPad>,
    /// Extra routes.
    pub routes: Vec<ExtraRoute>,
}

impl ExtraCopper {
    /// Nothing added.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.pads.is_empty() && self.routes.is_empty()
    }
}

/// A square pad of copper tape.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ExtraPad {
    /// Its name.
    pub name: String,
    /// Its net.
    pub net: String,
    /// Centre, sheet mm.
    pub at_mm: [f64; 2],
    /// Side of the square, mm.
    pub size_mm: f64,
    /// `top`, `back` or `both`.
    #[serde(default = "top")]
    pub side: String,
    /// A terminal (where a lead is connected).
    #[serde(default)]
    pub terminal: bool,
}

/// A strip of copper tape or a run of yarn.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ExtraRoute {
    /// Its net.
    pub net: String,
    /// Centre line, sheet mm.
    pub points_mm: Vec<[f64; 2]>,
    /// `top`, `back` or `both`.
    #[serde(default = "top")]
    pub side: String,
    /// Width, mm.
    #[serde(default = "route_width")]
    pub width_mm: f64,
}

fn top() -> String {
    "top".into()
}

fn route_width() -> f64 {
    0.8
}
