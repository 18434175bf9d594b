//! A whole build: template -> sheet -> design-rule check -> every
//! exporter but the PNG (slow, and drawn from the same SVG). Any input is
//! built or refused with an error, never a panic.
#![no_main]

use cutfold::export::{self, Options};
use cutfold::input::{load, Source};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let src = Source {
        name: "fuzz.toml".into(),
        text: text.into(),
    };
    let Ok(design) = load(&src, &[]) else {
        return;
    };
    let Ok(built) = cutfold::build::build(&design) else {
        return;
    };
    let profile = cutfold::fab::Profile::default();
    let (plan, findings) = cutfold::fab::drc::check_all(&built.sheet, &profile, None);
    let Some(plan) = plan else {
        return;
    };
    let opts = Options {
        formats: ["svg", "dxf", "fold", "json", "obj", "md"]
            .map(String::from)
            .to_vec(),
        ..Options::default()
    };
    let _ = export::render(&built, &plan, &findings, &opts);
});
