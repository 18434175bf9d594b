//! What the server sends that is not computed: the page and the built-in
//! templates, embedded in the binary at compile time.

use crate::input::Source;

/// The page.
pub const INDEX_HTML: &str = include_str!("../../assets/serve/index.html");
/// Its style sheet.
pub const STYLE_CSS: &str = include_str!("../../assets/serve/style.css");
/// Its script.
pub const APP_JS: &str = include_str!("../../assets/serve/app.js");

/// The built-in templates: (name in the picker, path as the command line
/// names it from the repository root, TOML text).
pub const TEMPLATES: &[(&str, &str, &str)] = &[
    (
        "oscillator",
        "templates/oscillator.toml",
        include_str!("../../templates/oscillator.toml"),
    ),
    (
        "asymmetric-oscillator",
        "templates/asymmetric-oscillator.toml",
        include_str!("../../templates/asymmetric-oscillator.toml"),
    ),
    (
        "switch",
        "templates/switch.toml",
        include_str!("../../templates/switch.toml"),
    ),
    (
        "swimmer",
        "templates/swimmer.toml",
        include_str!("../../templates/swimmer.toml"),
    ),
    (
        "led-flasher",
        "templates/led-flasher.toml",
        include_str!("../../templates/led-flasher.toml"),
    ),
    (
        "stirrer",
        "templates/stirrer.toml",
        include_str!("../../templates/stirrer.toml"),
    ),
];

/// A built-in template by its picker name. Names are looked up in
/// [`TEMPLATES`], never opened as paths.
#[must_use]
pub fn template(name: &str) -> Option<Source> {
    TEMPLATES
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, path, text)| Source {
            name: (*path).to_string(),
            text: (*text).to_string(),
        })
}
