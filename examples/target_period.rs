//! Design script: pick an actuator length and a supply current that give a
//! target period with the widest safety margin to both ends of the current
//! window, then build the sheet.
//!
//!     cargo run --example target_period -- 5.0 out/
//!
//! Uses the library directly: no template file is edited.

use cutfold::build::build;
use cutfold::export::{self, Options};
use cutfold::input::{load, Source};
use cutfold::study::Study;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let target_s: f64 = args.next().map_or(Ok(5.0), |s| s.parse())?;
    let out = std::path::PathBuf::from(args.next().unwrap_or_else(|| "out".into()));

    let mut best: Option<(f64, f64, f64)> = None; // (margin, length, current)
    for length_mm in (40..=140).step_by(5).map(f64::from) {
        let sets = vec![format!("actuator.length_mm={length_mm}")];
        let study = Study::new(Source::reference(), Vec::new(), sets)?;
        let p = &study.built.prediction;
        let (Some(lo), Some(hi)) = (p.i_min_a, p.stall.as_ref().and_then(|s| s.i_stall_a)) else {
            continue;
        };
        let sol = study.solve("supply.current_a", target_s, lo * 1.0001, hi, 200)?;
        if let Some(&i) = sol.values.first() {
            // Distance to the nearer end of the window, relative to its width.
            let margin = (i - lo).min(hi - i) / (hi - lo);
            println!(
                "{length_mm:5.1} mm: {i:.4} A in [{lo:.4}, {hi:.4}] A, margin {:.0} %",
                margin * 100.0
            );
            if best.is_none_or(|b| margin > b.0) {
                best = Some((margin, length_mm, i));
            }
        }
    }
    let Some((margin, length_mm, current_a)) = best else {
        eprintln!("no actuator length from 40 to 140 mm reaches {target_s} s");
        std::process::exit(1);
    };
    println!(
        "chosen: {length_mm} mm at {current_a:.4} A ({:.0} % margin)",
        margin * 100.0
    );

    let sets = vec![
        format!("actuator.length_mm={length_mm}"),
        format!("supply.current_a={current_a}"),
        "design.name=oscillator-target".to_string(),
    ];
    let built = build(&load(&Source::reference(), &sets)?)?;
    for (name, bytes) in export::render_all(&built, &Options::default())? {
        export::write_atomic(&out.join(&name), &bytes)?;
        println!("wrote {}", out.join(name).display());
    }
    println!(
        "predicted period {:.3} s",
        built.prediction.t_osc_s.unwrap_or(f64::NAN)
    );
    Ok(())
}
