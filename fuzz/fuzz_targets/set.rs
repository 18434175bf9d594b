//! `--set` merging: each input line is one `--set KEY=VALUE` applied to the
//! reference template, then the whole build as in `full_build`; it builds
//! or is refused with an error, never panics.
#![no_main]

use cutfold::export::{self, Options};
use cutfold::input::{load, Source};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let sets: Vec<String> = text.lines().take(16).map(String::from).collect();
    let Ok(design) = load(&Source::reference(), &sets) else {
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
