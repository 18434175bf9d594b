//! Design script: two oscillators on one sheet, composed in Rust from the
//! built-in oscillator template, as `templates/twin-oscillator.toml` does
//! in TOML.
//!
//!     cargo run --example twin_oscillator -- out/
//!
//! The second oscillator runs at 0.58 A; each reports its own period.

use cutfold::components::bridge::Bridge;
use cutfold::export::{self, Options};
use cutfold::input::{load, Source};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "out".into()));
    let oscillator = Source::built_in("oscillator").ok_or("no built-in oscillator")?;
    let osc = load(&oscillator, &[])?;
    let slower = load(&oscillator, &["supply.current_a=0.58".into()])?;

    // The composite: the oscillator's sections, no parts of its own yet.
    let mut d = osc.clone();
    d.parts.clear();
    d.joins.clear();
    d.ports.clear();
    d.design.name = "twin-oscillator-script".into();
    d.design.description = "Two oscillators composed in Rust".into();
    d.include("osc1", &osc);
    d.include("osc2", &slower);

    // A bridge long enough to clear both frames' walls and posts, left
    // of wall 2's box.
    let wall_height_mm = 14.0;
    d.set_part(
        "bridge",
        &Bridge {
            length_mm: 2.0 * wall_height_mm + 20.0,
            ..Bridge::default()
        },
    );
    d.join("osc1.bottom", "bridge.hinge", 0.0, -30.0);
    d.join("bridge.end", "osc2.frame.bottom", 0.0, -30.0);
    cutfold::input::check(&d).map_err(|e| e.to_string())?;

    let built = cutfold::build(&d)?;
    for (name, bytes) in export::render_all(&built, &Options::default())? {
        export::write_atomic(&out.join(&name), &bytes)?;
        println!("wrote {}", out.join(name).display());
    }
    for o in &built.oscillators {
        println!(
            "{}: {}",
            o.prefix,
            cutfold::model::text::headline(&o.inputs, &o.prediction)
        );
    }
    Ok(())
}
