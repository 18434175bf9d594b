//! Template text and where things are in it: TOML parsed with positions,
//! byte offsets turned into line:column, dotted key paths found in the text.

use super::Invalid;
use crate::error::{InputError, Location};

/// The reference oscillator template, built in so `cutfold build` works with
/// no file at all.
pub const REFERENCE_TEMPLATE: &str = include_str!("../../templates/oscillator.toml");
/// The name the built-in template reports in messages.
pub const REFERENCE_NAME: &str = "<built-in templates/oscillator.toml>";

/// Largest template, profile or constants file read, bytes.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// A template's text and the name to report it by.
#[derive(Clone, Debug)]
pub struct Source {
    /// File path as given, or [`REFERENCE_NAME`].
    pub name: String,
    /// TOML text.
    pub text: String,
}

impl Source {
    /// Reads a template file.
    pub fn from_file(path: &str) -> Result<Source, InputError> {
        let read_error = |source| InputError::Read {
            file: path.to_string(),
            source,
        };
        let meta = std::fs::metadata(path).map_err(read_error)?;
        if meta.len() > MAX_FILE_BYTES {
            return Err(InputError::Syntax {
                at: Location {
                    file: path.to_string(),
                    line: None,
                    column: None,
                },
                message: format!(
                    "the file is {} bytes, more than the {MAX_FILE_BYTES} a template or profile may have",
                    meta.len()
                ),
            });
        }
        let bytes = std::fs::read(path).map_err(read_error)?;
        Source::from_bytes(path, bytes)
    }

    /// A template from raw bytes, named `name`: invalid UTF-8 is an error
    /// at its line and column, naming the byte.
    pub fn from_bytes(name: &str, bytes: Vec<u8>) -> Result<Source, InputError> {
        match String::from_utf8(bytes) {
            Ok(text) => Ok(Source {
                name: name.to_string(),
                text,
            }),
            Err(e) => {
                let good = e.utf8_error().valid_up_to();
                let bytes = e.as_bytes();
                let before = String::from_utf8_lossy(&bytes[..good]);
                let line = before.matches('\n').count() + 1;
                let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
                Err(InputError::Syntax {
                    at: Location {
                        file: name.to_string(),
                        line: Some(line),
                        column: Some(column),
                    },
                    message: format!(
                        "not UTF-8 text: byte 0x{:02X} (byte {} of the file)",
                        bytes[good],
                        good + 1
                    ),
                })
            }
        }
    }

    /// A template shipped with cutfold, by name (`oscillator`, `swimmer`,
    /// ...; see [`super::include::BUILT_IN`]).
    #[must_use]
    pub fn built_in(name: &str) -> Option<Source> {
        super::include::BUILT_IN
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(n, text)| Source {
                name: format!("<built-in templates/{n}.toml>"),
                text: (*text).to_string(),
            })
    }

    /// The built-in reference oscillator.
    #[must_use]
    pub fn reference() -> Source {
        Source {
            name: REFERENCE_NAME.to_string(),
            text: REFERENCE_TEMPLATE.to_string(),
        }
    }
}

fn syntax_error(source: &Source, e: &toml::de::Error) -> InputError {
    InputError::Syntax {
        at: locate(source, e.span().map(|s| s.start)),
        message: e.message().trim().to_string(),
    }
}

/// Parses TOML twice: with positions (for messages) and as a table.
pub fn parse(
    source: &Source,
) -> Result<(toml::Spanned<toml::de::DeTable<'_>>, toml::Table), InputError> {
    let spans = toml::de::DeTable::parse(&source.text).map_err(|e| syntax_error(source, &e))?;
    let table = toml::from_str(&source.text).map_err(|e| syntax_error(source, &e))?;
    Ok((spans, table))
}

/// Reads a TOML file into `T` (unknown keys are errors when `T` denies
/// them), then runs `check`; every error carries its line:column and key.
pub fn read<T: serde::de::DeserializeOwned>(
    source: &Source,
    check: impl Fn(&T) -> Result<(), Invalid>,
) -> Result<T, InputError> {
    let (spans, table) = parse(source)?;
    let v: T = serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
        let key = e.path().to_string();
        super::value_error(source, &spans, &key, e.inner().message().trim().to_string())
    })?;
    check(&v).map_err(|e| super::value_error(source, &spans, &e.key, e.message))?;
    Ok(v)
}

/// Line and column (1-based) of a byte offset.
#[must_use]
pub fn locate(source: &Source, offset: Option<usize>) -> Location {
    let (line, column) = match offset {
        Some(off) => {
            let off = off.min(source.text.len());
            let before = &source.text[..off];
            let line = before.matches('\n').count() + 1;
            let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            (Some(line), Some(col))
        }
        None => (None, None),
    };
    Location {
        file: source.name.clone(),
        line,
        column,
    }
}

/// Byte offset of the deepest existing key along a dotted path like
/// `parts.frame.span_mm` or `joins[1].fold_deg`.
#[must_use]
pub fn find_span(spans: &toml::Spanned<toml::de::DeTable<'_>>, key: &str) -> Option<usize> {
    let mut best = None;
    let mut table = Some(spans.get_ref());
    let mut value: Option<&toml::Spanned<toml::de::DeValue<'_>>> = None;
    for seg in split_path(key) {
        match seg {
            PathSeg::Key(k) => {
                let t = match (table, value) {
                    (Some(t), None) => t,
                    (_, Some(v)) => match v.get_ref() {
                        toml::de::DeValue::Table(t) => t,
                        _ => return best,
                    },
                    _ => return best,
                };
                let hit = t.iter().find(|(name, _)| name.get_ref().as_ref() == k);
                match hit {
                    Some((name, v)) => {
                        best = Some(name.span().start);
                        value = Some(v);
                        table = None;
                    }
                    None => return best,
                }
            }
            PathSeg::Index(i) => {
                let Some(v) = value else { return best };
                match v.get_ref() {
                    toml::de::DeValue::Array(a) => match a.get(i) {
                        Some(item) => {
                            best = Some(item.span().start);
                            value = Some(item);
                        }
                        None => return best,
                    },
                    _ => return best,
                }
            }
        }
    }
    best
}

pub(super) enum PathSeg<'a> {
    Key(&'a str),
    Index(usize),
}

pub(super) fn split_path(key: &str) -> Vec<PathSeg<'_>> {
    let mut out = Vec::new();
    for part in key.split('.') {
        let mut rest = part;
        if let Some(i) = rest.find('[') {
            if i > 0 {
                out.push(PathSeg::Key(&rest[..i]));
            }
            rest = &rest[i..];
            while let Some(stripped) = rest.strip_prefix('[') {
                let end = stripped.find(']').unwrap_or(stripped.len());
                if let Ok(n) = stripped[..end].parse() {
                    out.push(PathSeg::Index(n));
                }
                rest = stripped.get(end + 1..).unwrap_or("");
            }
        } else if !rest.is_empty() {
            out.push(PathSeg::Key(rest));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn src(text: &str) -> Source {
        Source {
            name: "t.toml".into(),
            text: text.into(),
        }
    }

    #[test]
    fn invalid_utf8_names_its_line_column_and_byte() {
        let e = Source::from_bytes("t.toml", b"a = 1\nb = \"x\xFFy\"\n".to_vec()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.toml:2:7: TOML syntax error: not UTF-8 text: byte 0xFF (byte 13 of the file)"
        );
    }

    #[test]
    fn locate_counts_lines_and_columns() {
        let s = src("a = 1\nbb = 2\n");
        let at = locate(&s, Some(7));
        assert_eq!((at.line, at.column), (Some(2), Some(2)));
    }

    #[test]
    pub(super) fn split_path_handles_indices() {
        let segs = split_path("joins[2].fold_deg");
        assert!(matches!(segs[0], PathSeg::Key("joins")));
        assert!(matches!(segs[1], PathSeg::Index(2)));
        assert!(matches!(segs[2], PathSeg::Key("fold_deg")));
    }
}
