//! Design script: an oscillator with two paddles, composed from the
//! components through the library API (no template file).
//!
//!     cargo run --example two_paddles -- out/
//!
//! Both paddles hang from the beam's bottom edge, 10 mm either side of its
//! centre, through one long guide slot; in the flat sheet they lie side by
//! side in a wide notch under the beam.

use cutfold::build::build;
use cutfold::components::{beam_frame::BeamFrame, paddle::Paddle, stabilizer::Stabilizer};
use cutfold::export::{self, Options};
use cutfold::input::Design;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "out".into()));
    let mut d = Design::reference();
    d.design.name = "two-paddles".into();
    d.design.description = "Oscillator with two paddles, composed in Rust".into();

    let paddle = Paddle {
        blade_width_mm: 10.0,
        fence_mm: 2.0,
        ..Paddle::default()
    };
    let frame = BeamFrame {
        slot_length_mm: 30.0,
        notch_width_mm: 2.0 * 10.0 + paddle.flat_width_mm() + 4.0,
        notch_depth_mm: paddle.flat_length_mm() + 2.0,
        ..BeamFrame::default()
    };
    d.set_part("frame", &frame);
    for (name, offset_mm) in [("paddle_a", -10.0), ("paddle_b", 10.0)] {
        d.set_part(name, &paddle);
        d.join(
            "frame.beam_bottom",
            &format!("{name}.hinge"),
            0.0,
            offset_mm,
        );
    }
    // Two fins keep it upright.
    for (name, offset_mm) in [("fin_left", -44.0), ("fin_right", 46.0)] {
        d.set_part(name, &Stabilizer::default());
        d.join("frame.bottom", &format!("{name}.hinge"), -90.0, offset_mm);
    }
    // Check every value as a template would be checked.
    cutfold::input::check(&d).map_err(|e| e.to_string())?;

    let built = build(&d)?;
    for (name, bytes) in export::render_all(&built, &Options::default())? {
        export::write_atomic(&out.join(&name), &bytes)?;
        println!("wrote {}", out.join(name).display());
    }
    match built.prediction.t_osc_s {
        Some(t) => println!(
            "predicted period {t:.3} s at {:.2} A",
            built.prediction.current_a
        ),
        None => println!("will not oscillate: {:?}", built.prediction.reasons),
    }
    Ok(())
}
