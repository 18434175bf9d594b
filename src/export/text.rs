//! User text on its way into a file: one function per output format, so
//! that a name, film or description stays text in every reader.
//!
//! Every string that comes from a template (design name and description,
//! material, part, face and site names, labels) and every sentence that
//! quotes one passes through the function of the format it is written to:
//!
//! - [`dxf()`]: one DXF group value (no line breaks, no control characters,
//!   at most [`DXF_MAX_CHARS`]); [`dxf_r12`] also keeps to ASCII.
//! - [`svg()`]: SVG text content (control characters replaced; the svg
//!   crate's text nodes escape it).
//! - [`svg_token`]: a name used as an SVG attribute token (class, id).
//! - [`markdown`]: inline Markdown text that renders as the same text.
//!
//! JSON and FOLD go through serde_json, which escapes on its own.
//!
//! Hand-written on purpose: the escaping needed is a few characters per
//! format, and the crates that do XML or Markdown escaping either escape
//! more than needed (which would change existing files byte for byte) or
//! leave control characters in.

/// The character that replaces what a format cannot carry.
pub const REPLACEMENT: char = '\u{FFFD}';

/// Longest DXF group value written, characters (R12 readers stop at 255
/// bytes per line; 250 leaves room for the line end).
pub const DXF_MAX_CHARS: usize = 250;

/// Whether `c` is a control character no text format here can carry as
/// text (C0, DEL and C1 controls, line and paragraph separators).
fn is_control(c: char) -> bool {
    c.is_control() || c == '\u{2028}' || c == '\u{2029}'
}

/// A DXF group value (R2000 and later): line breaks, tabs and other
/// control characters become spaces, so a value can never end its line
/// and start a group code of its own; cut to [`DXF_MAX_CHARS`].
#[must_use]
pub fn dxf(s: &str) -> String {
    s.chars()
        .map(|c| if is_control(c) { ' ' } else { c })
        .take(DXF_MAX_CHARS)
        .collect()
}

/// A DXF R12 group value: as [`dxf()`], and plain ASCII (anything else
/// becomes `?`), as R12 readers expect.
#[must_use]
pub fn dxf_r12(s: &str) -> String {
    dxf(s)
        .chars()
        .map(|c| if c.is_ascii() { c } else { '?' })
        .collect()
}

/// The content of an SVG text node (`<text>`, `<title>`, `<metadata>`):
/// control characters that XML 1.0 forbids become U+FFFD (tab, line feed
/// and carriage return are kept). Give the result to the svg crate's text
/// nodes (`Text::new`, `Title::new`, `node::Text::new`), which escape
/// `&`, `<` and `>` when written; never to an attribute (user text in an
/// attribute goes through [`svg_token`]). Quotes need no escaping outside
/// attributes and stay as they are.
#[must_use]
pub fn svg(s: &str) -> String {
    let clean: String = s
        .chars()
        .map(|c| match c {
            '\t' | '\n' | '\r' => c,
            '\u{FFFE}' | '\u{FFFF}' => REPLACEMENT,
            c if is_control(c) => REPLACEMENT,
            c => c,
        })
        .collect();
    clean
}

/// A name as an SVG attribute token (a `class` value): letters, digits,
/// `-` and `_` kept, anything else becomes `_`, so the value can never
/// close its attribute.
#[must_use]
pub fn svg_token(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Inline Markdown (CommonMark and GitHub tables) that renders as the
/// text `s`: one line (control characters become spaces), leading blanks
/// dropped, and every character that could start markup backslash-escaped:
/// emphasis, code, links and images, raw HTML and entities, table cells,
/// and line starts that would make a heading, quote, list or rule.
/// Underscores inside a word (`contact_left`) cannot emphasise and are
/// kept as they are.
#[must_use]
pub fn markdown(s: &str) -> String {
    let line: Vec<char> = s
        .chars()
        .map(|c| if is_control(c) { ' ' } else { c })
        .collect();
    let start = line.iter().position(|c| *c != ' ').unwrap_or(line.len());
    let line = &line[start..];
    let word = |i: Option<usize>| {
        i.and_then(|i| line.get(i))
            .is_some_and(|c| c.is_alphanumeric())
    };
    let mut o = String::with_capacity(s.len() + 8);
    for (i, &c) in line.iter().enumerate() {
        let escape = match c {
            '\\' | '`' | '*' | '[' | ']' | '<' | '>' | '&' | '|' | '~' | '#' => true,
            '_' => !(word(i.checked_sub(1)) && word(Some(i + 1))),
            // Only at the start: list items, rules, setext underlines.
            '-' | '+' | '=' => i == 0,
            // "1." or "1)" at the start is an ordered list.
            '.' | ')' => line[..i].iter().all(|d| d.is_ascii_digit()) && i > 0,
            _ => false,
        };
        if escape {
            o.push('\\');
        }
        o.push(c);
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dxf_values_stay_on_one_line() {
        let v = dxf("x\n  0\nLINE\r\n\u{1}b\u{85}c");
        assert!(!v.contains(['\n', '\r', '\u{1}', '\u{85}']), "{v:?}");
        assert_eq!(v, "x   0 LINE   b c");
        assert_eq!(dxf_r12("polyester µm"), "polyester ?m");
        assert_eq!(dxf(&"a".repeat(1000)).chars().count(), DXF_MAX_CHARS);
        assert_eq!(dxf("DuraLar polyester film"), "DuraLar polyester film");
    }

    #[test]
    fn svg_text_is_escaped_and_well_formed() {
        assert_eq!(svg("a\u{1}b"), "a\u{FFFD}b");
        assert_eq!(
            svg::node::Text::new(svg("<img src=x onerror=alert(1)> & \"q\"")).to_string(),
            "&lt;img src=x onerror=alert(1)&gt; &amp; \"q\""
        );
        assert_eq!(svg_token("tie\" onload=\"x"), "tie__onload__x");
        assert_eq!(svg_token("pass_left-1"), "pass_left-1");
    }

    #[test]
    fn markdown_escapes_what_would_become_markup() {
        assert_eq!(markdown("# Title\n## more"), "\\# Title \\#\\# more");
        assert_eq!(
            markdown("[x](javascript:alert(1))"),
            "\\[x\\](javascript:alert(1))"
        );
        assert_eq!(markdown("<img onerror=x>"), "\\<img onerror=x\\>");
        assert_eq!(markdown("- item"), "\\- item");
        assert_eq!(markdown("12. item"), "12\\. item");
        assert_eq!(markdown("   indented"), "indented");
        assert_eq!(markdown("contact_left.hinge"), "contact_left.hinge");
        assert_eq!(markdown("_em_ *b*"), "\\_em\\_ \\*b\\*");
        assert_eq!(markdown("a|b"), "a\\|b");
        // Ordinary sentences are unchanged.
        let s = "Oscillator + 49-LED panel: a walking stick figure (0.127 mm).";
        assert_eq!(markdown(s), s);
    }
}
