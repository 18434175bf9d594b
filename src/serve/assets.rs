//! What the server sends that is not computed: the page and the built-in
//! templates, embedded in the binary at compile time.

use crate::input::include::BUILT_IN;
use crate::input::Source;

/// The page.
pub const INDEX_HTML: &str = include_str!("../../assets/serve/index.html");
/// Its style sheet.
pub const STYLE_CSS: &str = include_str!("../../assets/serve/style.css");
/// Its script.
pub const APP_JS: &str = include_str!("../../assets/serve/app.js");

/// The built-in templates' picker names, in the input layer's order (its
/// one list, [`BUILT_IN`], which includes resolve against too).
pub fn names() -> impl Iterator<Item = &'static str> {
    BUILT_IN.iter().map(|(n, _)| *n)
}

/// A built-in template by its picker name. Names are looked up in
/// [`BUILT_IN`], never opened as paths.
#[must_use]
pub fn template(name: &str) -> Option<Source> {
    BUILT_IN
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, text)| Source {
            // As the command line names it from the repository root, so
            // messages read the same as the CLI's.
            name: format!("templates/{n}.toml"),
            text: (*text).to_string(),
        })
}
