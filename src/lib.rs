//! # cutfold
//!
//! Parametric designs of origami-inspired, electronics-free robots turned
//! into cutter-ready sheets, annotated with the predicted oscillation period.
//!
//! The data flows one way:
//! [`template`] -> [`components`] -> [`compose`] (the net, [`sheet`]) ->
//! [`folded`] state -> [`model`] -> [`export`].
//!
//! ```
//! use cutfold::{build, template};
//! let design = template::load(&template::Source::reference(), &["supply.current_a=0.58".into()]).unwrap();
//! let built = build::build(&design).unwrap();
//! assert!(built.prediction.oscillates);
//! let svg = cutfold::export::svg::to_string(&built, &Default::default());
//! assert!(svg.contains("inkscape:label=\"CUT_OUTER\""));
//! ```

#![warn(missing_docs)]

pub mod assembly;
pub mod build;
pub mod collide;
pub mod components;
pub mod compose;
pub mod error;
pub mod export;
pub mod fab;
pub mod folded;
pub mod geom;
pub mod mechanics;
pub mod model;
pub mod panel;
pub mod plot;
pub mod sheet;
pub mod states;
pub mod study;
pub mod template;

pub use error::Error;
