//! The `cutfold` command line: a thin layer over the library.

use clap::{Args, Parser, Subcommand};
use cutfold::build::{build, Built};
use cutfold::error::{BuildError, Error};
use cutfold::export;
use cutfold::model::amps;
use cutfold::template::{self, Source};
use std::path::PathBuf;
use std::process::ExitCode;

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
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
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
    /// DATA.csv needs columns current_a and period_s (others are ignored).
    /// Writes DIR/<data>.constants.toml (pass it back with --constants) and
    /// DIR/<data>.fit.svg.
    ///
    /// Example: cutfold fit measurements.csv --json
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
}

#[derive(Args)]
struct FitArgs {
    /// CSV file with columns current_a,period_s.
    data: String,
    /// Template whose other constants the fit keeps (default: reference).
    #[arg(long)]
    template: Option<String>,
    /// Output folder for the fragment and the plot.
    #[arg(short, long, default_value = "out")]
    output: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct SweepArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// KEY=FROM:TO:STEP; give it twice for a 2-D grid.
    #[arg(long, required = true, value_name = "KEY=FROM:TO:STEP")]
    vary: Vec<String>,
    /// Output folder.
    #[arg(short, long, default_value = "out")]
    output: PathBuf,
}

#[derive(Args)]
struct SolveArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Target period, s.
    #[arg(long)]
    period: f64,
    /// Key to solve for, e.g. supply.current_a, actuator.length_mm,
    /// parts.frame.flat_length_mm.
    #[arg(long = "for", value_name = "KEY")]
    key: String,
    /// Range to search, LO:HI (default: a range suited to the key).
    #[arg(long, value_name = "LO:HI")]
    range: Option<String>,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct SimulateArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Simulated time, s.
    #[arg(long, default_value_t = 60.0)]
    duration: f64,
    /// Sampling interval of the trace, s.
    #[arg(long, default_value_t = 0.01)]
    sample: f64,
    /// Output folder.
    #[arg(short, long, default_value = "out")]
    output: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Args, Clone)]
struct DesignArgs {
    /// Template file (TOML). Without it: the built-in reference oscillator.
    template: Option<String>,
    /// Override any template value, e.g. --set supply.current_a=0.58
    /// (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Merge a constants fragment over the template (e.g. the output of
    /// `cutfold fit`); repeatable, applied before --set.
    #[arg(long = "constants", value_name = "FILE")]
    constants: Vec<String>,
}

#[derive(Args, Clone)]
struct FabArgs {
    /// Machine profile: plain (default), laser, blade, print, origami-sim,
    /// or a profile TOML file.
    #[arg(long, default_value = "plain")]
    profile: String,
    /// Stroke width of every line, mm (overrides the profile's).
    #[arg(long)]
    stroke_mm: Option<f64>,
}

#[derive(Args)]
struct BuildArgs {
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    fab: FabArgs,
    /// Output folder (created if missing).
    #[arg(short, long, default_value = "out")]
    output: PathBuf,
    /// Formats to write, comma-separated: svg,dxf,fold,json,png,obj,md
    /// (default: all).
    #[arg(long, value_delimiter = ',')]
    format: Vec<String>,
    /// DXF version: r2000 (default) or r12 for old cutter software.
    #[arg(long, default_value = "r2000")]
    dxf_version: String,
    /// Stock sheet size WxH in mm; the design-rule check fails if the sheet
    /// does not fit.
    #[arg(long, value_name = "WxH")]
    stock: Option<String>,
}

#[derive(Args)]
struct CheckArgs {
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    fab: FabArgs,
    /// Stock sheet size WxH in mm.
    #[arg(long, value_name = "WxH")]
    stock: Option<String>,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct PanelArgs {
    /// Templates to place (at least one).
    #[arg(required = true)]
    templates: Vec<String>,
    /// Copies of each template.
    #[arg(long, default_value_t = 1)]
    copies: usize,
    /// Stock sheet size WxH in mm.
    #[arg(long, value_name = "WxH", default_value = "300x300")]
    stock: String,
    /// Clearance between parts and to the stock edge, mm.
    #[arg(long, default_value_t = 3.0)]
    clearance_mm: f64,
    #[command(flatten)]
    fab: FabArgs,
    /// Output folder.
    #[arg(short, long, default_value = "out")]
    output: PathBuf,
}

#[derive(Args)]
struct PeriodArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// A failure with the exit status it maps to.
struct Fail {
    code: u8,
    message: String,
}

impl Fail {
    fn input(message: String) -> Fail {
        Fail { code: 2, message }
    }
}

fn sources(args: &DesignArgs) -> Result<(Source, Vec<Source>), Fail> {
    let source = match &args.template {
        Some(path) => Source::from_file(path).map_err(|e| Fail::input(e.to_string()))?,
        None => Source::reference(),
    };
    let mut frags = Vec::new();
    for c in &args.constants {
        frags.push(Source::from_file(c).map_err(|e| Fail::input(e.to_string()))?);
    }
    Ok((source, frags))
}

fn load(args: &DesignArgs) -> Result<(Source, Built), Fail> {
    let (source, frags) = sources(args)?;
    let design =
        template::load_with(&source, &frags, &args.sets).map_err(|e| Fail::input(e.to_string()))?;
    let built = build(&design).map_err(|e| build_fail(&source, &args.sets, e))?;
    Ok((source, built))
}

fn build_fail(source: &Source, sets: &[String], e: BuildError) -> Fail {
    match &e {
        BuildError::Parameter { key, message } => {
            let at = template::locate_key(source, sets, key);
            Fail::input(format!("{at}: key `{key}`: {message}"))
        }
        BuildError::Overlap { .. } => Fail {
            code: 1,
            message: format!("{}: {e}", source.name),
        },
        _ => Fail::input(format!("{}: {e}", source.name)),
    }
}

fn summary(built: &Built) -> String {
    let p = &built.prediction;
    let name = &built.design.design.name;
    match p.t_osc_s {
        Some(t) if built.inputs.switches == 1 => format!(
            "{name}: opens {t:.3} s after power-on at {:.3} A ({} model, {}); needs more than I_min = {} A",
            p.current_a,
            p.model,
            built.inputs.environment,
            amps(p.i_min_a)
        ),
        Some(t) => format!(
            "{name}: T_osc = {t:.3} s at {:.3} A ({} model, {}); oscillates above I_min = {} A",
            p.current_a,
            p.model,
            built.inputs.environment,
            amps(p.i_min_a)
        ),
        None => {
            let mut s = format!(
                "{name}: will NOT oscillate at {:.3} A (I_min = {} A)",
                p.current_a,
                amps(p.i_min_a)
            );
            for r in &p.reasons {
                s.push_str(&format!("\n  - {r}"));
            }
            s
        }
    }
}

fn profile(args: &FabArgs) -> Result<cutfold::fab::Profile, Fail> {
    let mut p =
        cutfold::fab::Profile::load(&args.profile).map_err(|e| Fail::input(e.to_string()))?;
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

fn stock(arg: &Option<String>) -> Result<Option<(f64, f64)>, Fail> {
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

/// The cut plan and design-rule findings: errors fail (exit 1), warnings
/// are returned to print.
fn drc_gate(
    built: &Built,
    p: &cutfold::fab::Profile,
    stock_mm: Option<(f64, f64)>,
) -> Result<(cutfold::fab::Plan, Vec<cutfold::fab::drc::Finding>), Fail> {
    use cutfold::fab::drc::Severity;
    let (plan, findings) = cutfold::fab::drc::check_built(built, p, stock_mm);
    let errors: Vec<String> = findings
        .iter()
        .filter(|f| f.severity == Severity::Error)
        .map(|f| f.to_string())
        .collect();
    if !errors.is_empty() {
        return Err(Fail {
            code: 1,
            message: format!(
                "{}: the design-rule check found {} error(s) for the {} profile:\n  {}",
                built.design.design.name,
                errors.len(),
                p.name,
                errors.join("\n  ")
            ),
        });
    }
    // A plan that cannot be made is an error finding, so it exists here.
    let plan = plan.ok_or_else(|| Fail {
        code: 1,
        message: format!(
            "{}: no cut plan for the {} profile",
            built.design.design.name, p.name
        ),
    })?;
    Ok((plan, findings))
}

fn run_build(args: &BuildArgs) -> Result<(), Fail> {
    let prof = profile(&args.fab)?;
    let stock_mm = stock(&args.stock)?;
    let dxf_version: export::dxf::Version = args
        .dxf_version
        .parse()
        .map_err(|e: String| Fail::input(format!("--dxf-version: {e}")))?;
    for f in &args.format {
        if !export::FORMATS.contains(&f.as_str()) {
            return Err(Fail::input(format!(
                "--format {f}: expected one of {}",
                export::FORMATS.join(", ")
            )));
        }
    }
    let (_, built) = load(&args.design)?;
    let (plan, findings) = drc_gate(&built, &prof, stock_mm)?;
    let opts = export::Options {
        profile: prof,
        preview: false,
        dxf_version,
        formats: args.format.clone(),
    };
    let files = export::render(&built, &plan, &findings, &opts).map_err(write_fail)?;
    for (name, bytes) in &files {
        let path = args.output.join(name);
        export::write_atomic(&path, bytes).map_err(write_fail)?;
        println!("wrote {}", path.display());
    }
    println!("{}", summary(&built));
    for w in &built.prediction.warnings {
        println!("  note: {w}");
    }
    for f in &findings {
        println!("  {f}");
    }
    Ok(())
}

fn run_check(args: &CheckArgs) -> Result<ExitCode, Fail> {
    use cutfold::fab::drc::{Finding, Severity};
    let prof = profile(&args.fab)?;
    let stock_mm = stock(&args.stock)?;
    let (source, frags) = sources(&args.design)?;
    let design = template::load_with(&source, &frags, &args.design.sets)
        .map_err(|e| Fail::input(e.to_string()))?;
    let findings: Vec<Finding> = match build(&design) {
        Ok(built) => cutfold::fab::drc::check_built(&built, &prof, stock_mm).1,
        Err(BuildError::Overlap { a, b, area_mm2, at }) => vec![Finding {
            severity: Severity::Error,
            rule: "overlap",
            part: a.split('.').next().unwrap_or("").to_string(),
            at_mm: at,
            message: format!("{a} and {b} overlap by {area_mm2:.2} mm² in the flat layout"),
        }],
        Err(e) => return Err(build_fail(&source, &args.design.sets, e)),
    };
    let errors = findings
        .iter()
        .filter(|f| f.severity == Severity::Error)
        .count();
    if args.json {
        let v = serde_json::json!({"profile": prof.name, "errors": errors, "findings": findings});
        println!(
            "{}",
            serde_json::to_string_pretty(&export::json::round(v)).unwrap_or_default()
        );
    } else {
        for f in &findings {
            println!("{f}");
        }
        println!(
            "{}: {errors} error(s), {} warning(s) for the {} profile",
            design.design.name,
            findings.len() - errors,
            prof.name
        );
    }
    Ok(if errors > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

fn run_panel(args: &PanelArgs) -> Result<ExitCode, Fail> {
    let prof = profile(&args.fab)?;
    let stock_mm = stock(&Some(args.stock.clone()))?.expect("given");
    if args.copies == 0 || args.copies > 10_000 {
        return Err(Fail::input(format!(
            "--copies: expected 1 to 10000, found {}",
            args.copies
        )));
    }
    if !(args.clearance_mm.is_finite() && (0.0..=100.0).contains(&args.clearance_mm)) {
        return Err(Fail::input(format!(
            "--clearance-mm: expected 0 to 100 mm, found {}",
            args.clearance_mm
        )));
    }
    let mut sheets = Vec::new();
    for t in &args.templates {
        let (_, built) = load(&DesignArgs {
            template: Some(t.clone()),
            sets: Vec::new(),
            constants: Vec::new(),
        })?;
        sheets.push(built.sheet);
    }
    let panel =
        cutfold::panel::place(&sheets, args.copies, stock_mm, args.clearance_mm).map_err(|m| {
            Fail {
                code: 1,
                message: m,
            }
        })?;
    let page = export::Page {
        rect: kurbo::Rect::new(0.0, 0.0, stock_mm.0, stock_mm.1),
    };
    let opts = export::Options {
        profile: prof.clone(),
        ..Default::default()
    };
    let mut total = cutfold::fab::JobStats::default();
    for (k, st) in panel.stocks.iter().enumerate() {
        let refs: Vec<&cutfold::sheet::Sheet> = st.sheets.iter().collect();
        let plan = cutfold::fab::plan_many(&refs, &prof).map_err(|e| Fail {
            code: 1,
            message: e.to_string(),
        })?;
        let title = format!(
            "panel {} of {} - cutfold {}",
            k + 1,
            panel.stocks.len(),
            env!("CARGO_PKG_VERSION")
        );
        let meta = serde_json::json!({"stock": k + 1, "job": plan.stats}).to_string();
        let svg = export::svg::render(&plan, page, &title, &meta, &opts);
        write(
            &args.output,
            &format!("panel-{}.svg", k + 1),
            svg.as_bytes(),
        )?;
        total.cut_length_mm += plan.stats.cut_length_mm;
        total.travel_length_mm += plan.stats.travel_length_mm;
        total.travel_greedy_mm += plan.stats.travel_greedy_mm;
        total.pierces += plan.stats.pierces;
        total.job_time_s += plan.stats.job_time_s;
    }
    let report = serde_json::json!({
        "stock_mm": [stock_mm.0, stock_mm.1],
        "stocks": panel.stocks.len(),
        "copies": panel.placements.len(),
        "utilisation": panel.utilisation,
        "clearance_mm": args.clearance_mm,
        "job": total,
        "placements": panel.placements,
    });
    let text =
        serde_json::to_string_pretty(&export::json::round(report)).unwrap_or_default() + "\n";
    write(&args.output, "panel.json", text.as_bytes())?;
    println!(
        "{} copies on {} stock sheet(s) of {} × {} mm, utilisation {:.1} %, cut {:.0} mm, travel {:.0} mm, {} pierces, about {:.0} s",
        panel.placements.len(),
        panel.stocks.len(),
        stock_mm.0,
        stock_mm.1,
        panel.utilisation * 100.0,
        total.cut_length_mm,
        total.travel_length_mm,
        total.pierces,
        total.job_time_s
    );
    Ok(ExitCode::SUCCESS)
}

fn write_fail(e: Error) -> Fail {
    Fail {
        code: 1,
        message: e.to_string(),
    }
}

fn run_period(args: &PeriodArgs) -> Result<ExitCode, Fail> {
    let (_, built) = load(&args.design)?;
    let p = &built.prediction;
    if args.json {
        let r = export::json::report(&built);
        let out = serde_json::json!({
            "design": r["design"],
            "period": r["period"],
            "model_inputs": r["model_inputs"],
            "folded": r["folded"],
        });
        println!("{}", serde_json::to_string_pretty(&out).unwrap_or_default());
    } else {
        println!("{}", summary(&built));
        print!("{}", constants_text(&built));
    }
    Ok(if p.oscillates {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn constants_text(built: &Built) -> String {
    let p = &built.prediction;
    let i = &built.inputs;
    let mut s = String::new();
    if let Some([a, b]) = p.half_periods_s {
        s.push_str(&format!("  half-periods: {a:.3} s + {b:.3} s\n"));
    }
    let opt = |v: Option<f64>| v.map_or("none".to_string(), |t| format!("{t:.3} s"));
    s.push_str(&format!(
        "  Eq. 2 (pulls from ambient): {}; leftover heat (steady state): {}\n",
        opt(p.t_osc_eq2_s),
        opt(p.t_osc_leftover_s)
    ));
    s.push_str(&format!(
        "  T_cool (to {:.0} % of threshold): {:.3} s{}\n",
        i.cooling_fraction * 100.0,
        p.t_cool_s,
        if p.cooling_ok {
            ""
        } else {
            " (longer than a half-period)"
        }
    ));
    if let Some(st) = &p.stall {
        s.push_str(&format!(
            "  stall margin: {:.4} N/mm (beam falling stiffness {:.4} - actuators {:.4}); stalls above {}\n",
            st.margin_n_per_mm,
            st.falling_stiffness_n_per_mm,
            st.centring_stiffness_n_per_mm,
            st.i_stall_a.map_or("20 A or more".to_string(), |v| format!("{v:.4} A"))
        ));
    }
    for w in &p.warnings {
        s.push_str(&format!("  note: {w}\n"));
    }
    s.push_str("constants used:\n");
    let src = |k: &str| i.sources.get(k).cloned().unwrap_or_default();
    for (n, a) in i.actuators.iter().enumerate().take(i.switches as usize) {
        s.push_str(&format!(
            "  actuator {}: L = {:.3} mm [{}], R = {:.4} Ω, k = {:.4} N/mm, c_T = {} N/°C [{}]\n",
            n + 1,
            a.length_mm,
            src("actuator_length"),
            a.r_ohm,
            a.k_n_per_mm,
            a.c_t_n_per_c,
            src("r"),
        ));
        s.push_str(&format!(
            "              C_th = {:.5} W·s/°C [{}], λ = {:.5} W/°C [{}], τ = {:.4} s, τ_cool = {:.4} s [{}]\n",
            a.c_th_ws_per_c,
            src("c_th"),
            a.lambda_w_per_c,
            src("lambda"),
            a.tau_s(),
            a.tau_cool_s,
            src("tau_cool")
        ));
    }
    for (n, h) in i.halves.iter().enumerate().take(i.switches as usize) {
        s.push_str(&format!(
            "  half {}: w_rise = {:.4} mm [{}], w_snap = {:.4} mm [{}], F_snap = {:.4} N [{}], N = {:.4} N\n",
            n + 1,
            h.w_rise_mm,
            src("w_rise"),
            h.w_snap_mm,
            src(if n == 0 { "w_snap" } else { "w_snap_back" }),
            h.f_snap_n,
            src(if n == 0 { "f_snap" } else { "f_snap_back" }),
            h.n_n
        ));
    }
    let b = &i.beam;
    s.push_str(&format!(
        "  beam: span {:.3} mm [folded sheet], flat length {:.3} mm, precompression {:.4} mm, rise {:.4} mm\n",
        b.span_mm,
        b.flat_length_mm,
        b.precompression_mm(),
        b.rise_mm()
    ));
    s
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        None => run_build(&BuildArgs {
            design: DesignArgs {
                template: None,
                sets: Vec::new(),
                constants: Vec::new(),
            },
            fab: FabArgs {
                profile: "plain".into(),
                stroke_mm: None,
            },
            output: PathBuf::from("out"),
            format: Vec::new(),
            dxf_version: "r2000".into(),
            stock: None,
        })
        .map(|_| ExitCode::SUCCESS),
        Some(Command::Build(a)) => run_build(&a).map(|_| ExitCode::SUCCESS),
        Some(Command::Period(a)) => run_period(&a),
        Some(Command::Fit(a)) => run_fit(&a),
        Some(Command::Sweep(a)) => run_sweep(&a),
        Some(Command::Solve(a)) => run_solve(&a),
        Some(Command::Simulate(a)) => run_simulate(&a),
        Some(Command::Check(a)) => run_check(&a),
        Some(Command::Panel(a)) => run_panel(&a),
    };
    match result {
        Ok(code) => code,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}

fn lib_fail(source: &Source, sets: &[String], e: Error) -> Fail {
    match e {
        Error::Input(i) => Fail::input(i.to_string()),
        Error::Build(b) => build_fail(source, sets, b),
        Error::Fab(f) => Fail {
            code: 1,
            message: f.to_string(),
        },
        w @ Error::Write { .. } => write_fail(w),
    }
}

fn write(dir: &std::path::Path, name: &str, bytes: &[u8]) -> Result<(), Fail> {
    let path = dir.join(name);
    export::write_atomic(&path, bytes).map_err(write_fail)?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

fn run_fit(args: &FitArgs) -> Result<ExitCode, Fail> {
    let text = std::fs::read_to_string(&args.data)
        .map_err(|e| Fail::input(format!("{}: cannot read the data: {e}", args.data)))?;
    let points =
        cutfold::model::fit::read_csv(&args.data, &text).map_err(|e| Fail::input(e.to_string()))?;
    let (_, built) = load(&DesignArgs {
        template: args.template.clone(),
        sets: Vec::new(),
        constants: Vec::new(),
    })?;
    let inp = &built.inputs;
    // Points the design cannot reach at all make the fit meaningless.
    let f = cutfold::model::fit::fit(inp, &points)
        .map_err(|e| Fail::input(format!("{}: {e}", args.data)))?;
    let stem = std::path::Path::new(&args.data)
        .file_stem()
        .map_or("data".to_string(), |s| s.to_string_lossy().to_string());
    write(
        &args.output,
        &format!("{stem}.constants.toml"),
        cutfold::model::fit::fragment(&f).as_bytes(),
    )?;
    let mut fitted = inp.clone();
    let scale = fitted.actuators[0].length_mm / fitted.reference_length_mm;
    for a in &mut fitted.actuators {
        a.c_th_ws_per_c = f.c_th * scale;
        a.lambda_w_per_c = f.lambda * scale;
        a.tau_cool_s = f.tau_s;
    }
    let curve = |i: f64| {
        let mut x = fitted.clone();
        x.current_a = i;
        cutfold::model::predict_with(&x, false).t_osc_eq2_s
    };
    write(
        &args.output,
        &format!("{stem}.fit.svg"),
        cutfold::plot::fit_svg(&points, &curve).as_bytes(),
    )?;
    if args.json {
        let v = export::json::round(serde_json::to_value(&f).unwrap_or_default());
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        let pm = |u: Option<f64>| {
            u.map_or(" (no degrees of freedom)".to_string(), |u| {
                format!(" ± {u:.3e}")
            })
        };
        println!(
            "fit of {} points (Eq. 2, other constants from the template):",
            f.points
        );
        println!("  C_th   = {:.4e} W·s/°C{}", f.c_th, pm(f.c_th_uncertainty));
        println!(
            "  lambda = {:.4e} W/°C{}",
            f.lambda,
            pm(f.lambda_uncertainty)
        );
        println!("  tau    = {:.4} s", f.tau_s);
        println!(
            "  R²     = {}; RMS residual {:.4} s",
            f.r2.map_or("n/a".to_string(), |r| format!("{r:.6}")),
            f.rms_residual_s
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn study(args: &DesignArgs) -> Result<(Source, cutfold::study::Study), Fail> {
    let (source, frags) = sources(args)?;
    let st = cutfold::study::Study::new(source.clone(), frags, args.sets.clone())
        .map_err(|e| lib_fail(&source, &args.sets, e))?;
    Ok((source, st))
}

fn run_sweep(args: &SweepArgs) -> Result<ExitCode, Fail> {
    use cutfold::study::{sweep, Vary};
    if args.vary.len() > 2 {
        return Err(Fail::input("--vary: at most two (a 2-D grid)".into()));
    }
    let vary: Vec<Vary> = args
        .vary
        .iter()
        .map(|v| Vary::parse(v).map_err(|e| Fail::input(e.to_string())))
        .collect::<Result<_, _>>()?;
    let (source, st) = study(&args.design)?;
    let total: usize = vary.iter().map(Vary::count).product();
    let bar = indicatif::ProgressBar::new(total as u64);
    if total < 20_000 {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let rows = sweep(&st, &vary, &|n| bar.set_position(n as u64))
        .map_err(|e| lib_fail(&source, &args.design.sets, e))?;
    bar.finish_and_clear();
    let stem = format!("{}.sweep", st.design.design.name);
    write(
        &args.output,
        &format!("{stem}.csv"),
        export::table::csv(&vary, &rows).as_bytes(),
    )?;
    write(
        &args.output,
        &format!("{stem}.json"),
        export::table::json(&vary, &rows).as_bytes(),
    )?;
    write(
        &args.output,
        &format!("{stem}.svg"),
        cutfold::plot::sweep_svg(&vary, &rows).as_bytes(),
    )?;
    let osc: Vec<&cutfold::study::Row> = rows.iter().filter(|r| r.oscillates).collect();
    println!("{} points, {} oscillate", rows.len(), osc.len());
    if vary.len() == 1 && !osc.is_empty() {
        let lo = osc.first().map(|r| r.values[0]).unwrap_or_default();
        let hi = osc.last().map(|r| r.values[0]).unwrap_or_default();
        println!("  oscillates for {} from {lo} to {hi}", vary[0].key);
    }
    Ok(ExitCode::SUCCESS)
}

fn run_solve(args: &SolveArgs) -> Result<ExitCode, Fail> {
    if !(args.period.is_finite() && args.period > 0.0) {
        return Err(Fail::input(format!(
            "--period: expected a positive number of seconds, found {}",
            args.period
        )));
    }
    let (source, st) = study(&args.design)?;
    let p = &st.built.prediction;
    let (lo, hi) = match &args.range {
        Some(r) => {
            let bad = || Fail::input(format!("--range {r}: expected LO:HI with LO < HI"));
            let (a, b) = r.split_once(':').ok_or_else(bad)?;
            let (a, b): (f64, f64) = (
                a.trim().parse().map_err(|_| bad())?,
                b.trim().parse().map_err(|_| bad())?,
            );
            if !(a.is_finite() && b.is_finite() && a < b) {
                return Err(bad());
            }
            (a, b)
        }
        None => default_range(&st, &args.key, p)?,
    };
    let sol = st
        .solve(&args.key, args.period, lo, hi, 400)
        .map_err(|e| lib_fail(&source, &args.design.sets, e))?;
    if args.json {
        let v = export::json::round(serde_json::to_value(&sol).unwrap_or_default());
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else if sol.values.is_empty() {
        println!("{}", sol.explain().unwrap_or_default());
    } else {
        for v in &sol.values {
            println!("{} = {v:.6} gives T_osc = {:.3} s", args.key, args.period);
        }
    }
    Ok(if sol.values.is_empty() {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// A sensible search range for a key when the user gives none.
fn default_range(
    st: &cutfold::study::Study,
    key: &str,
    p: &cutfold::model::Prediction,
) -> Result<(f64, f64), Fail> {
    Ok(match key {
        "supply.current_a" => {
            let lo = p.i_min_a.unwrap_or(0.01) * (1.0 + 1e-6);
            let hi = p
                .stall
                .as_ref()
                .and_then(|s| s.i_stall_a)
                .unwrap_or(lo * 3.0);
            (lo, hi.max(lo * 1.01))
        }
        "actuator.length_mm" | "actuator.second_length_mm" => (20.0, 500.0),
        _ => {
            let base = lookup(&st.built, key).ok_or_else(|| {
                Fail::input(format!(
                    "--for {key}: not a numeric key of this design; give --range LO:HI"
                ))
            })?;
            if base == 0.0 {
                return Err(Fail::input(format!(
                    "--for {key}: its value is 0; give --range LO:HI"
                )));
            }
            let (a, b) = (base * 0.5, base * 2.0);
            (a.min(b), a.max(b))
        }
    })
}

/// The numeric value of a dotted key in the built design's parameters.
fn lookup(built: &Built, key: &str) -> Option<f64> {
    let params = export::json::parameters(built);
    let mut v = &params;
    for seg in key.split('.') {
        v = v.get(seg)?;
    }
    v.as_f64()
}

fn run_simulate(args: &SimulateArgs) -> Result<ExitCode, Fail> {
    if !(args.duration.is_finite() && args.duration > 0.0 && args.duration <= 36_000.0) {
        return Err(Fail::input(format!(
            "--duration: expected 0 to 36000 s, found {}",
            args.duration
        )));
    }
    if !(args.sample.is_finite() && args.sample >= 1e-4 && args.sample <= args.duration) {
        return Err(Fail::input(format!(
            "--sample: expected 0.0001 s to the duration, found {}",
            args.sample
        )));
    }
    let (_, built) = load(&args.design)?;
    let sim = cutfold::model::simulate::simulate(&built.inputs, args.duration, args.sample);
    let closed = built.prediction.t_osc_leftover_s;
    let stem = format!("{}.sim", built.design.design.name);
    write(
        &args.output,
        &format!("{stem}.csv"),
        export::table::trace_csv(&sim).as_bytes(),
    )?;
    write(
        &args.output,
        &format!("{stem}.svg"),
        cutfold::plot::trace_svg(&sim).as_bytes(),
    )?;
    let rel = match (sim.steady_period_s, closed) {
        (Some(s), Some(c)) => Some((s - c) / c),
        _ => None,
    };
    if args.json {
        let v = serde_json::json!({
            "design": built.design.design.name,
            "current_a": built.inputs.current_a,
            "steady_period_s": sim.steady_period_s,
            "closed_form_period_s": closed,
            "relative_difference": rel,
            "eq2_period_s": built.prediction.t_osc_eq2_s,
            "first_period_s": sim.first_period_s,
            "transient_s": sim.transient_s,
            "snaps": sim.snaps.len(),
            "periods_s": sim.periods_s,
            "dt_s": sim.dt_s,
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&export::json::round(v)).unwrap_or_default()
        );
    } else {
        let s = |v: Option<f64>| v.map_or("none".to_string(), |t| format!("{t:.4} s"));
        println!("{} snaps in {} s", sim.snaps.len(), args.duration);
        println!("  steady period (simulated): {}", s(sim.steady_period_s));
        println!("  closed form, leftover heat: {}", s(closed));
        println!(
            "  Eq. 2 (pulls from ambient): {}",
            s(built.prediction.t_osc_eq2_s)
        );
        println!(
            "  first period {}; settled after {}",
            s(sim.first_period_s),
            s(sim.transient_s)
        );
    }
    Ok(if sim.steady_period_s.is_some() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
