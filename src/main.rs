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
#[command(name = "cutfold", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Build a template into SVG, DXF and a JSON report.
    ///
    /// Example: cutfold build templates/oscillator.toml -o out/ --set supply.current_a=0.58
    Build(BuildArgs),
    /// Print the predicted period, the threshold current and the constants
    /// used. Exits with status 1 when the design will not oscillate.
    ///
    /// Example: cutfold period templates/oscillator.toml --set actuator.length_mm=80 --json
    Period(PeriodArgs),
}

#[derive(Args, Clone)]
struct DesignArgs {
    /// Template file (TOML). Without it: the built-in reference oscillator.
    template: Option<String>,
    /// Override any template value, e.g. --set supply.current_a=0.58
    /// (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

#[derive(Args)]
struct BuildArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Output folder (created if missing).
    #[arg(short, long, default_value = "out")]
    output: PathBuf,
    /// Stroke width of every line, mm.
    #[arg(long, default_value_t = 0.025)]
    stroke_mm: f64,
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

fn load(args: &DesignArgs) -> Result<(Source, Built), Fail> {
    let source = match &args.template {
        Some(path) => Source::from_file(path).map_err(|e| Fail::input(e.to_string()))?,
        None => Source::reference(),
    };
    let design = template::load(&source, &args.sets).map_err(|e| Fail::input(e.to_string()))?;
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

fn run_build(args: &BuildArgs) -> Result<(), Fail> {
    if !(args.stroke_mm.is_finite() && args.stroke_mm > 0.0 && args.stroke_mm <= 2.0) {
        return Err(Fail::input(format!(
            "--stroke-mm: expected a width from 0 to 2 mm, found {}",
            args.stroke_mm
        )));
    }
    let (_, built) = load(&args.design)?;
    let opts = export::Options {
        stroke_mm: args.stroke_mm,
        preview: false,
    };
    let files = export::render_all(&built, &opts).map_err(write_fail)?;
    for (name, bytes) in &files {
        let path = args.output.join(name);
        export::write_atomic(&path, bytes).map_err(write_fail)?;
        println!("wrote {}", path.display());
    }
    println!("{}", summary(&built));
    for w in &built.prediction.warnings {
        println!("  note: {w}");
    }
    Ok(())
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
            },
            output: PathBuf::from("out"),
            stroke_mm: 0.025,
        })
        .map(|_| ExitCode::SUCCESS),
        Some(Command::Build(a)) => run_build(&a).map(|_| ExitCode::SUCCESS),
        Some(Command::Period(a)) => run_period(&a),
    };
    match result {
        Ok(code) => code,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
