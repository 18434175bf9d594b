//! The circuit report (JSON `circuit`): nets, each state's closed
//! switches and what they join, the contacts, the loads and the shorts.

use crate::sheet::conductor::{LoadKind, Side};
use serde::Serialize;

/// One net.
#[derive(Clone, Debug, Serialize)]
pub struct Net {
    /// Its name (`V+`, `GND`, `switch 1 out`, with the oscillator's prefix
    /// in a design of several).
    pub name: String,
    /// Pads on it (`part.pad`).
    pub pads: Vec<String>,
    /// Terminal pads on it, where the maker connects leads.
    pub terminals: Vec<String>,
    /// Number of routes.
    pub routes: usize,
    /// Total route length, mm.
    pub route_length_mm: f64,
}

/// What a closed switch joins.
#[derive(Clone, Debug, Serialize)]
pub struct Connection {
    /// Switch number.
    pub switch: u32,
    /// The two pads that meet.
    pub pads: [String; 2],
    /// Their nets.
    pub nets: [String; 2],
    /// Area over which they meet, mm².
    pub overlap_mm2: f64,
}

/// The circuit in one stable state.
#[derive(Clone, Debug, Serialize)]
pub struct StateCircuit {
    /// `state_1` or `state_2`.
    pub name: String,
    /// Switches closed in it.
    pub closed: Vec<u32>,
    /// What each closed switch connects.
    pub connects: Vec<Connection>,
    /// Actuators the supply drives in it (V+ through it to GND).
    pub powered: Vec<String>,
}

/// One switch's two pads.
#[derive(Clone, Debug, Serialize)]
pub struct Contact {
    /// Switch number.
    pub switch: u32,
    /// Pads (`part.pad`).
    pub pads: [String; 2],
    /// Sides of the film they are on.
    pub sides: [Side; 2],
    /// Sides the partner comes from once folded (where they must be).
    pub facing: [Option<Side>; 2],
    /// State in which they lie on each other.
    pub meets_in: Option<String>,
    /// Area over which they lie on each other in that state, mm².
    pub overlap_mm2: f64,
    /// Where the first pad is, sheet mm.
    pub at_mm: (f64, f64),
}

/// A load between two nets.
#[derive(Clone, Debug, Serialize)]
pub struct LoadReport {
    /// Part and name.
    pub name: String,
    /// What it is.
    pub kind: LoadKind,
    /// Nets of its two ends.
    pub nets: [String; 2],
    /// Resistance (resistors), ohm.
    pub ohm: f64,
}

/// Two nets joined where they must not be.
#[derive(Clone, Debug, Serialize)]
pub struct Short {
    /// State it occurs in (`all` for one in the flat copper).
    pub state: String,
    /// The two nets.
    pub nets: [String; 2],
    /// What joins them.
    pub what: String,
    /// Where, sheet mm.
    pub at_mm: (f64, f64),
}

/// The circuit report (JSON `circuit`).
#[derive(Clone, Debug, Default, Serialize)]
pub struct Circuit {
    /// Every net.
    pub nets: Vec<Net>,
    /// Each stable state.
    pub states: Vec<StateCircuit>,
    /// The switches' pads.
    pub contacts: Vec<Contact>,
    /// Actuators, LEDs and resistors.
    pub loads: Vec<LoadReport>,
    /// Shorts (empty for a sound design).
    pub shorts: Vec<Short>,
}
