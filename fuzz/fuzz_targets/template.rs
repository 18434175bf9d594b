//! Template parsing and checks: any text either loads or is refused with
//! an error, never a panic.
#![no_main]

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
    let _ = load(&src, &[]);
});
