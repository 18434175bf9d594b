//! `--set` merging: each input line is one `--set KEY=VALUE` applied to the
//! reference template; it loads or is refused, never panics.
#![no_main]

use cutfold::template::{load, Source};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let sets: Vec<String> = text.lines().take(16).map(String::from).collect();
    if let Ok(design) = load(&Source::reference(), &sets) {
        let _ = cutfold::build::build(&design);
    }
});
