//! # cutfold
//!
//! Parametric designs of origami-inspired, electronics-free robots turned
//! into cutter-ready sheets, annotated with the predicted oscillation period.
//!
//! The data flows one way, one layer on the next (a test holds every
//! module to it): [`input`] (templates, `--set`, range checks, the design
//! schema) -> [`components`] (a registry of parametric parts) ->
//! [`compose`] (the net, a [`sheet::Sheet`]) -> [`folded`] state ->
//! [`model`] (the period) -> [`build`](mod@build) -> [`fab`] (kerf, folds, cut order,
//! design-rule check) -> [`export`] (SVG, DXF, FOLD, PNG, OBJ, JSON, build
//! sheet) -> [`panel`], [`study`] (sweep, solve), [`plot`] and [`serve`] (the editor in the
//! browser). The library
//! never prints; the `cutfold` command line does.
//!
//! ```
//! use cutfold::{build, Design};
//! let mut design = Design::reference();
//! design.supply.current_a = 0.58;
//! let built = build(&design).unwrap();
//! assert!(built.prediction.oscillates);
//! let svg = cutfold::export::svg::to_string(&built, &Default::default());
//! assert!(svg.contains("inkscape:label=\"CUT_OUTER\""));
//! ```

#![warn(missing_docs)]
#![warn(clippy::print_stdout, clippy::print_stderr)]

pub mod assembly;
pub mod build;
pub mod circuit;
pub mod collide;
pub mod components;
pub mod compose;
pub mod error;
pub mod export;
pub mod fab;
pub mod finding;
pub mod folded;
pub mod geom;
pub mod input;
pub mod mechanics;
pub mod model;
pub mod panel;
pub mod plot;
pub mod serve;
pub mod sheet;
pub mod states;
pub mod study;

pub use build::{build, Built};
pub use components::{Component, Context, Role};
pub use error::{BuildError, Error, FabError, InputError, Invalid};
pub use export::Options;
pub use fab::drc::Finding;
pub use fab::{Plan, Profile};
pub use input::{load, load_with, Design, Source};
pub use model::{Inputs, Prediction};
pub use sheet::Sheet;
