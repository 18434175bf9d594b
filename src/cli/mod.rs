//! The `cutfold` command line: a thin layer over the library. Each command
//! has its own file; this one holds what they share: how a design is read,
//! how files are written, and the exit codes.

pub mod args;
mod build;
mod check;
mod fit;
mod panel;
mod period;
mod serve;
mod simulate;
mod solve;
mod sweep;
mod tolerance;

use args::{Command, DesignArgs, FabArgs};
use cutfold::build::Built;
use cutfold::error::{BuildError, Error};
use cutfold::input::{self, Origins, Source};
use std::path::Path;
use std::process::ExitCode;

/// Exit codes, in one place.
pub mod exit {
    /// Done; the design works.
    pub const OK: u8 = 0;
    /// Done, but the design will not work as asked (will not oscillate,
    /// design-rule errors, overlapping parts, no solution), or an output
    /// file could not be written.
    pub const DESIGN: u8 = 1;
    /// The input is wrong: an argument, a template, a profile or a data
    /// file. Nothing is written.
    pub const INPUT: u8 = 2;
}

/// A failure with the exit status it maps to.
pub struct Fail {
    /// Exit status (see [`exit`]).
    pub code: u8,
    /// What to tell the user.
    pub message: String,
}

impl Fail {
    /// Bad input (exit 2).
    pub fn input(message: impl std::fmt::Display) -> Fail {
        Fail {
            code: exit::INPUT,
            message: message.to_string(),
        }
    }

    /// The design does not work or cannot be written (exit 1).
    pub fn design(message: impl std::fmt::Display) -> Fail {
        Fail {
            code: exit::DESIGN,
            message: message.to_string(),
        }
    }

    /// An output that cannot be written: exit 2 when the output folder
    /// named is a file (bad input), 1 otherwise.
    pub fn output(e: Error) -> Fail {
        if matches!(e, Error::OutputNotFolder { .. }) {
            Fail::input(e)
        } else {
            Fail::design(e)
        }
    }

    /// A library error, its key located where its value came from.
    pub fn from_error(origins: &Origins<'_>, e: Error) -> Fail {
        match e {
            Error::Input(i) => Fail::input(i),
            Error::Build(b) => Fail::from_build(origins, b),
            Error::Fab(f) => Fail::design(f),
            e => Fail::output(e),
        }
    }

    /// A build error: parameters are input errors at their origin, an
    /// overlap is a design failure.
    pub fn from_build(origins: &Origins<'_>, e: BuildError) -> Fail {
        let message = origins.build_message(&e);
        match &e {
            BuildError::Overlap(_) => Fail::design(message),
            _ => Fail::input(message),
        }
    }
}

/// The template (or the built-in reference) and the constants fragments.
pub fn sources(args: &DesignArgs) -> Result<(Source, Vec<Source>), Fail> {
    let source = match &args.template {
        Some(path) => Source::from_file(path).map_err(Fail::input)?,
        None => Source::reference(),
    };
    let mut frags = Vec::new();
    for c in &args.constants {
        frags.push(Source::from_file(c).map_err(Fail::input)?);
    }
    Ok((source, frags))
}

/// Reads and builds the design.
pub fn load(args: &DesignArgs) -> Result<Built, Fail> {
    let (source, frags) = sources(args)?;
    let design = input::load_with(&source, &frags, &args.sets).map_err(Fail::input)?;
    let origins = Origins::new(&source, &frags, &args.sets).map_err(Fail::input)?;
    cutfold::build::build(&design).map_err(|e| Fail::from_build(&origins, e))
}

/// The inputs of a design as given, kept to locate messages later.
pub struct Given {
    source: Source,
    fragments: Vec<Source>,
    sets: Vec<String>,
}

impl Given {
    /// Where each value came from.
    pub fn origins(&self) -> Origins<'_> {
        // The same arguments were parsed once already by the loader.
        Origins::new(&self.source, &self.fragments, &self.sets)
            .unwrap_or_else(|_| Origins::template_only(&self.source))
    }
}

/// Reads the design for a study (sweep, solve): the study and what was
/// given.
pub fn study(args: &DesignArgs) -> Result<(Given, cutfold::study::Study), Fail> {
    let (source, frags) = sources(args)?;
    let given = Given {
        source: source.clone(),
        fragments: frags.clone(),
        sets: args.sets.clone(),
    };
    let st = cutfold::study::Study::new(source, frags, args.sets.clone())
        .map_err(|e| Fail::from_error(&given.origins(), e))?;
    Ok((given, st))
}

/// The machine profile, with the stroke override.
pub fn profile(args: &FabArgs) -> Result<cutfold::fab::Profile, Fail> {
    let mut p = cutfold::fab::Profile::load(&args.profile).map_err(Fail::input)?;
    if let Some(w) = args.stroke_mm {
        if !(w.is_finite() && w > 0.0 && w <= 2.0) {
            return Err(Fail::input(format!(
                "--stroke-mm: expected a width from 0 to 2 mm, found {w}"
            )));
        }
        p.stroke_mm = w;
    }
    Ok(p)
}

/// A stock size `WxH` in mm.
pub fn stock(arg: Option<&str>) -> Result<Option<(f64, f64)>, Fail> {
    let Some(s) = arg else { return Ok(None) };
    let bad = || Fail::input(format!("--stock {s}: expected WxH in mm, e.g. 300x300"));
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (f64, f64) = (
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    );
    if !(w.is_finite() && h.is_finite() && w > 0.0 && h > 0.0 && w <= 10_000.0 && h <= 10_000.0) {
        return Err(bad());
    }
    Ok(Some((w, h)))
}

/// Writes one output file (atomically) and says so on stderr.
pub fn write(dir: &Path, name: &str, bytes: &[u8]) -> Result<(), Fail> {
    let path = cutfold::export::OutputDir::open(dir)
        .and_then(|d| d.write(name, bytes))
        .map_err(Fail::output)?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// Prints a JSON document on stdout, numbers rounded as in every report.
pub fn print_json(v: serde_json::Value) {
    println!(
        "{}",
        serde_json::to_string_pretty(&cutfold::export::json::round(v)).unwrap_or_default()
    );
}

/// Runs a command; `None` builds the reference oscillator into ./out.
pub fn run(command: Option<Command>) -> ExitCode {
    let result = match command {
        None => build::run(&args::BuildArgs::reference()),
        Some(Command::Build(a)) => build::run(&a),
        Some(Command::Period(a)) => period::run(&a),
        Some(Command::Fit(a)) => fit::run(&a),
        Some(Command::Sweep(a)) => sweep::run(&a),
        Some(Command::Solve(a)) => solve::run(&a),
        Some(Command::Simulate(a)) => simulate::run(&a),
        Some(Command::Tolerance(a)) => tolerance::run(&a),
        Some(Command::Check(a)) => check::run(&a),
        Some(Command::Panel(a)) => panel::run(&a),
        Some(Command::Serve(a)) => serve::run(&a),
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}

/// An exit code from a verdict: OK when it holds, DESIGN when not.
pub fn verdict(ok: bool) -> u8 {
    if ok {
        exit::OK
    } else {
        exit::DESIGN
    }
}
