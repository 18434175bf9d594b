//! Conductors on the film: copper-tape pads, tape or conductive-yarn
//! routes between them, and the loads (actuators, LEDs, resistors) the
//! maker adds between pads. They are marks on the `CONDUCTOR` layer, never
//! cut; `crate::circuit` turns them into a netlist in each stable state.

use crate::geom::Contour;
use kurbo::Point;
use serde::Serialize;

/// Which side of the film a conductor lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// The top side: the side the cutter marks (+z in the flat sheet).
    Top,
    /// The back side.
    Back,
    /// Both sides, joined through a hole (a leg or a tie passes through).
    Both,
    /// The side on which the part's switch contact closes: the circuit check
    /// finds it from the folded state and writes `Top` or `Back` here.
    Contact,
}

impl Side {
    /// Whether conductors on sides `self` and `other` of one face touch.
    #[must_use]
    pub fn meets(self, other: Side) -> bool {
        self == Side::Both || other == Side::Both || self == other
    }

    /// The word a maker reads on the build sheet.
    #[must_use]
    pub fn word(self) -> &'static str {
        match self {
            Side::Top => "top",
            Side::Back => "back",
            Side::Both => "both sides",
            Side::Contact => "contact side",
        }
    }
}

/// A zone of copper tape.
#[derive(Clone, Debug)]
pub struct Pad {
    /// Part instance name (empty inside a part; set when placed).
    pub part: String,
    /// Name within the part (`post pad`, `GND`, ...); a terminal is named
    /// after its net.
    pub name: String,
    /// Net it belongs to (`V+`, `GND`, `switch 1 out`, ...).
    pub net: String,
    /// Face it lies on.
    pub face: usize,
    /// Outline, mm.
    pub outline: Contour,
    /// Areas inside the outline left bare (clearance round a pass hole), mm.
    pub cutouts: Vec<Contour>,
    /// Side of the film.
    pub side: Side,
    /// A terminal: where the maker connects a lead.
    pub terminal: bool,
    /// The switch this pad closes when it meets its partner (the pad of
    /// the same switch on another face).
    pub closes: Option<u32>,
}

/// A strip of copper tape or a run of conductive yarn.
#[derive(Clone, Debug)]
pub struct Route {
    /// Part instance name.
    pub part: String,
    /// Net it carries.
    pub net: String,
    /// Centre line in the flat sheet, mm (it may cross folds of its part).
    pub points: Vec<Point>,
    /// Side of the film.
    pub side: Side,
    /// Width, mm.
    pub width_mm: f64,
}

/// What a maker puts between two pads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LoadKind {
    /// A CSCP actuator (its beam end and its contact end).
    Actuator,
    /// An LED (anode, cathode).
    Led,
    /// A series resistor.
    Resistor,
}

/// A component between two pads: it carries current but does not join
/// their nets.
#[derive(Clone, Debug)]
pub struct Load {
    /// Part instance name.
    pub part: String,
    /// Its name (`R1`, `LED r3c2`, `actuator_1`).
    pub name: String,
    /// What it is.
    pub kind: LoadKind,
    /// Its two ends: (part, pad name). Inside a part the part is empty and
    /// means the part itself.
    pub ends: [(String, String); 2],
    /// Resistance for a resistor, ohm (0 otherwise).
    pub ohm: f64,
}

/// The conductors of a part or a sheet.
#[derive(Clone, Debug, Default)]
pub struct Conductors {
    /// Pads.
    pub pads: Vec<Pad>,
    /// Routes.
    pub routes: Vec<Route>,
    /// Loads.
    pub loads: Vec<Load>,
}

impl Conductors {
    /// Every point moved by `t` (placing a part, or a sheet on a panel).
    #[must_use]
    pub fn moved(&self, t: &dyn Fn(Point) -> Point) -> Conductors {
        let tc = |c: &Contour| {
            let mut c = c.clone();
            for v in &mut c.vertices {
                v.p = t(v.p);
            }
            c
        };
        let mut out = self.clone();
        for p in &mut out.pads {
            p.outline = tc(&p.outline);
            p.cutouts = p.cutouts.iter().map(tc).collect();
        }
        for r in &mut out.routes {
            r.points = r.points.iter().map(|p| t(*p)).collect();
        }
        out
    }

    /// This part's conductors placed in a sheet: faces offset by
    /// `first_face`, names of the part `part`.
    #[must_use]
    pub fn placed(&self, part: &str, first_face: usize) -> Conductors {
        let mut out = self.clone();
        for p in &mut out.pads {
            p.part = part.to_string();
            p.face += first_face;
        }
        for r in &mut out.routes {
            r.part = part.to_string();
        }
        for l in &mut out.loads {
            l.part = part.to_string();
            for e in &mut l.ends {
                if e.0.is_empty() {
                    e.0 = part.to_string();
                }
            }
        }
        out
    }

    /// Appends another set.
    pub fn extend(&mut self, other: Conductors) {
        self.pads.extend(other.pads);
        self.routes.extend(other.routes);
        self.loads.extend(other.loads);
    }

    /// A pad by part and name.
    #[must_use]
    pub fn pad(&self, part: &str, name: &str) -> Option<usize> {
        self.pads
            .iter()
            .position(|p| p.part == part && p.name == name)
    }
}

/// A pad of one net, no cutouts, not a terminal.
#[must_use]
pub fn pad(name: &str, net: &str, face: usize, outline: Contour, side: Side) -> Pad {
    Pad {
        part: String::new(),
        name: name.to_string(),
        net: net.to_string(),
        face,
        outline,
        cutouts: Vec::new(),
        side,
        terminal: false,
        closes: None,
    }
}

/// Bare margin a pad keeps round a pass hole (beyond its radius), mm: more
/// than the circuit check's clearance, so the check passes with room.
pub const PASS_CUTOUT_MM: f64 = 0.7;

/// Width of a copper-tape route, mm.
pub const ROUTE_WIDTH_MM: f64 = 0.8;

/// A route of net `net`.
#[must_use]
pub fn route(net: &str, points: &[Point], side: Side, width_mm: f64) -> Route {
    Route {
        part: String::new(),
        net: net.to_string(),
        points: points.to_vec(),
        side,
        width_mm,
    }
}
