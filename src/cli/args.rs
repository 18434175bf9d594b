//! The command line's arguments. One convention for every command: the
//! template is the optional first positional argument (default: the
//! built-in reference oscillator); `--set` and `--constants` wherever a
//! design is read; `--json` puts the result document on stdout; "wrote …"
//! lines and progress go to stderr.

use clap::{Args, Parser, Subcommand};
use cutfold::export::{dxf::Version as DxfVersion, Format};
use std::path::PathBuf;

/// Turn parametric cut-and-fold robot designs into cutter-ready sheets, and
/// predict how fast they will oscillate before you cut.
///
/// Run with no command to build the reference oscillator into ./out.
#[derive(Parser)]
#[command(
    name = "cutfold",
    version,
    about,
    long_about = None,
    after_help = "Quick start:\n  cutfold                                      build the reference oscillator into ./out\n  cutfold period --set supply.current_a=0.58   predicted period and threshold current\n  cutfold build templates/swimmer.toml -o out/ --profile laser\n  cutfold sweep --vary supply.current_a=0.53:0.66:0.005 -o out/\n\nEvery command has --help. Documentation: docs/README.md"
)]
pub struct Cli {
    /// What to do (default: build the reference oscillator into ./out).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The commands.
#[derive(Subcommand)]
pub enum Command {
    /// Build a template into cutter files (SVG, DXF, FOLD), a JSON report, a
    /// PNG preview, the folded shape (OBJ) and a build sheet.
    ///
    /// Example: cutfold build templates/oscillator.toml -o out/ --set supply.current_a=0.58
    Build(BuildArgs),
    /// Print the predicted period, the threshold current and the constants
    /// used. Exits with status 1 when the design will not oscillate.
    ///
    /// Example: cutfold period templates/oscillator.toml --set actuator.length_mm=80 --json
    Period(PeriodArgs),
    /// Fit the actuator's C_th and λ to measured (current, period) pairs.
    ///
    /// The CSV needs columns current_a and period_s (others are ignored).
    /// Writes DIR/<data>.constants.toml (pass it back with --constants) and
    /// DIR/<data>.fit.svg.
    ///
    /// Example: cutfold fit --data measurements.csv --json
    Fit(FitArgs),
    /// Sweep one or two parameters: CSV, JSON and an SVG plot of T_osc.
    ///
    /// Example: cutfold sweep templates/oscillator.toml --vary supply.current_a=0.53:0.66:0.005 -o out/
    Sweep(SweepArgs),
    /// Inverse design: find the value of a parameter that gives a target
    /// period. Exits with status 1 when no value in the range can.
    ///
    /// Example: cutfold solve templates/oscillator.toml --period 6 --for supply.current_a
    Solve(SolveArgs),
    /// Time-domain simulation of both actuators, the beam and the contacts:
    /// CSV trace, SVG plot, start-up transient and steady period.
    ///
    /// Example: cutfold simulate templates/oscillator.toml --duration 60 -o out/
    Simulate(SimulateArgs),
    /// Period band (seeded Monte Carlo over the template's [tolerance]) and
    /// ranked sensitivities d ln T / d ln x.
    ///
    /// Example: cutfold tolerance templates/oscillator.toml --set tolerance.cut_mm=0.1 --json
    Tolerance(PeriodArgs),
    /// Design-rule check: open or self-crossing contours, overlaps, folds
    /// that cross holes or end inside the sheet, features narrower than the
    /// profile's minimum, holes too small for the kerf, stock size. Exits
    /// with status 1 on any error.
    ///
    /// Example: cutfold check templates/oscillator.toml --profile blade
    Check(CheckArgs),
    /// Place copies of one or more designs on stock sheets.
    ///
    /// Example: cutfold panel templates/oscillator.toml --copies 20 --stock 300x300 -o out/
    Panel(PanelArgs),
    /// A live editor in the browser: pick a template, change values, see
    /// the sheet, the period and the folded device, download the files.
    ///
    /// Example: cutfold serve --port 8080 --open
    Serve(ServeArgs),
}

/// `cutfold serve`.
#[derive(Args)]
pub struct ServeArgs {
    /// A template file to start with (read once; the built-in templates
    /// are always offered too).
    pub template: Option<String>,
    /// Port to listen on (0: any free port).
    #[arg(long, default_value_t = cutfold::serve::DEFAULT_PORT)]
    pub port: u16,
    /// Address to listen on; the default serves this machine only.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: std::net::IpAddr,
    /// Open the page in the default browser.
    #[arg(long)]
    pub open: bool,
}

/// Where the design comes from.
#[derive(Args, Clone, Default)]
pub struct DesignArgs {
    /// Template file (TOML). Without it: the built-in reference oscillator.
    pub template: Option<String>,
    /// Override any template value, e.g. --set supply.current_a=0.58
    /// (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub sets: Vec<String>,
    /// Merge a constants fragment over the template (e.g. the output of
    /// `cutfold fit`); repeatable, applied before --set.
    #[arg(long = "constants", value_name = "FILE")]
    pub constants: Vec<String>,
}

/// How the sheet is made.
#[derive(Args, Clone)]
pub struct FabArgs {
    /// Machine profile: plain (default), laser, blade, print, origami-sim,
    /// or a profile TOML file.
    #[arg(long, default_value = "plain")]
    pub profile: String,
    /// Stroke width of every line, mm (overrides the profile's).
    #[arg(long, allow_hyphen_values = true)]
    pub stroke_mm: Option<f64>,
}

impl Default for FabArgs {
    fn default() -> Self {
        FabArgs {
            profile: "plain".into(),
            stroke_mm: None,
        }
    }
}

/// `cutfold build`.
#[derive(Args)]
pub struct BuildArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub design: DesignArgs,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub fab: FabArgs,
    /// Output folder (created if missing).
    #[arg(short, long, default_value = "out")]
    pub output: PathBuf,
    /// Formats to write, comma-separated: svg,dxf,fold,json,png,obj,md
    /// (default: all).
    #[arg(long, value_delimiter = ',')]
    pub format: Vec<Format>,
    /// DXF version: r2000 (default) or r12 for old cutter software.
    #[arg(long, default_value = "r2000")]
    pub dxf_version: DxfVersion,
    /// How DXF arcs are written: bulge (polylines with bulges, R2000's
    /// default), arcs (LINE/ARC/CIRCLE, R12's default; for OpenSCAD and
    /// older cutter software) or lines:TOL (LINEs within TOL mm of arcs).
    #[arg(long, value_name = "bulge|arcs|lines:TOL")]
    pub dxf_curves: Option<cutfold::export::curves::Curves>,
    /// Stock sheet size WxH in mm; the design-rule check fails if the sheet
    /// does not fit.
    #[arg(long, value_name = "WxH", allow_hyphen_values = true)]
    pub stock: Option<String>,
    /// Print the result (files written, prediction, findings) as JSON.
    #[arg(long)]
    pub json: bool,
}

impl BuildArgs {
    /// What `cutfold` with no command does: the reference oscillator, all
    /// formats, into ./out.
    pub fn reference() -> BuildArgs {
        BuildArgs {
            design: DesignArgs::default(),
            fab: FabArgs::default(),
            output: PathBuf::from("out"),
            format: Vec::new(),
            dxf_version: DxfVersion::R2000,
            dxf_curves: None,
            stock: None,
            json: false,
        }
    }
}

/// `cutfold period`.
#[derive(Args)]
pub struct PeriodArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub design: DesignArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `cutfold fit`.
#[derive(Args)]
pub struct FitArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub design: DesignArgs,
    /// CSV file with columns current_a,period_s.
    #[arg(long, value_name = "CSV")]
    pub data: String,
    /// Output folder for the fragment and the plot.
    #[arg(short, long, default_value = "out")]
    pub output: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `cutfold sweep`.
#[derive(Args)]
pub struct SweepArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub design: DesignArgs,
    /// KEY=FROM:TO:STEP; give it twice for a 2-D grid.
    #[arg(
        long,
        required = true,
        value_name = "KEY=FROM:TO:STEP",
        allow_hyphen_values = true
    )]
    pub vary: Vec<String>,
    /// Files to write: csv, json, svg (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "csv,json,svg")]
    pub format: Vec<String>,
    /// Output folder.
    #[arg(short, long, default_value = "out")]
    pub output: PathBuf,
    /// Print the result (points, window) as JSON.
    #[arg(long)]
    pub json: bool,
}

/// `cutfold solve`.
#[derive(Args)]
pub struct SolveArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub design: DesignArgs,
    /// Target period, s.
    #[arg(long, allow_hyphen_values = true)]
    pub period: f64,
    /// Key to solve for, e.g. supply.current_a, actuator.length_mm,
    /// parts.frame.flat_length_mm.
    #[arg(long = "for", value_name = "KEY")]
    pub key: String,
    /// Range to search, LO:HI (default: a range suited to the key).
    #[arg(long, value_name = "LO:HI", allow_hyphen_values = true)]
    pub range: Option<String>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `cutfold simulate`.
#[derive(Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub design: DesignArgs,
    /// Simulated time, s.
    #[arg(long, default_value_t = 60.0, allow_hyphen_values = true)]
    pub duration: f64,
    /// Sampling interval of the trace, s.
    #[arg(long, default_value_t = 0.01, allow_hyphen_values = true)]
    pub sample: f64,
    /// Output folder.
    #[arg(short, long, default_value = "out")]
    pub output: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `cutfold check`.
#[derive(Args)]
pub struct CheckArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub design: DesignArgs,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub fab: FabArgs,
    /// Stock sheet size WxH in mm.
    #[arg(long, value_name = "WxH", allow_hyphen_values = true)]
    pub stock: Option<String>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `cutfold panel`.
#[derive(Args)]
pub struct PanelArgs {
    /// Templates to place (default: the built-in reference oscillator).
    pub templates: Vec<String>,
    /// Override any value of every template, e.g. --set
    /// supply.current_a=0.58 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub sets: Vec<String>,
    /// Merge a constants fragment over every template; repeatable.
    #[arg(long = "constants", value_name = "FILE")]
    pub constants: Vec<String>,
    /// Copies of each template.
    #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
    pub copies: usize,
    /// Stock sheet size WxH in mm.
    #[arg(
        long,
        value_name = "WxH",
        default_value = "300x300",
        allow_hyphen_values = true
    )]
    pub stock: String,
    /// Clearance between parts and to the stock edge, mm.
    #[arg(long, default_value_t = 3.0, allow_hyphen_values = true)]
    pub clearance_mm: f64,
    /// Placement: shape (by the outlines, quarter-turn rotations, into
    /// cut-outs) or rect (bounding boxes, bin packing).
    #[arg(long, default_value = "shape")]
    pub nest: String,
    /// Files per stock sheet, comma-separated: svg,dxf.
    #[arg(long, value_delimiter = ',', default_value = "svg,dxf")]
    pub format: Vec<String>,
    /// DXF version: r2000 (default) or r12.
    #[arg(long, default_value = "r2000")]
    pub dxf_version: DxfVersion,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub fab: FabArgs,
    /// Output folder.
    #[arg(short, long, default_value = "out")]
    pub output: PathBuf,
    /// Print the panel report as JSON.
    #[arg(long)]
    pub json: bool,
}
