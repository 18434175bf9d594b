use cutfold::build::build;
use cutfold::fab::{plan_many, Profile};
use cutfold::input::{load, Source};
use cutfold::sheet::Sheet;
use kurbo::{Affine, Vec2};
fn grid(sheet: &Sheet, n: usize) -> Vec<Sheet> {
    let bb = sheet.bounding_box();
    let (w, h) = (bb.width() + 5.0, bb.height() + 5.0);
    let cols = ((n as f64 * h / w).sqrt().ceil() as usize).max(1);
    (0..n)
        .map(|k| {
            let (c, r) = (k % cols, k / cols);
            sheet.transformed(Affine::translate(Vec2::new(
                c as f64 * w - bb.x0,
                r as f64 * h - bb.y0,
            )))
        })
        .collect()
}
fn main() {
    let sheet = build(&load(&Source::reference(), &[]).unwrap())
        .unwrap()
        .sheet;
    let laser = Profile::built_in("laser").unwrap();
    let n: usize = std::env::args()
        .nth(1)
        .map(|v| v.parse().unwrap())
        .unwrap_or(500);
    let reps: usize = std::env::args()
        .nth(2)
        .map(|v| v.parse().unwrap())
        .unwrap_or(3);
    let copies = grid(&sheet, n);
    let refs: Vec<&Sheet> = copies.iter().collect();
    for _ in 0..reps {
        let t = std::time::Instant::now();
        let p = plan_many(&refs, &laser).unwrap();
        eprintln!(
            "{n}: {:.3} s travel {:.0}",
            t.elapsed().as_secs_f64(),
            p.stats.travel_length_mm
        );
    }
}
