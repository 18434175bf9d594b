//! Exporters: SVG, DXF and the JSON report. They read a built design and
//! write bytes; nothing flows back into the model.
//!
//! Coordinates: the core is y-up in sheet millimetres. [`Page`] maps them to
//! the output frame (origin at the page's lower-left corner); the SVG writer
//! is the one place where y is flipped.

pub mod buildsheet;
mod circuit_text;
pub mod curves;
pub mod dxf;
pub mod fold;
pub mod glb;
pub mod json;
pub mod obj;
pub mod png;
pub mod svg;
pub mod text;
pub mod wiring;
pub mod write;

pub use write::{write_atomic, OutputDir};

use crate::build::Built;
use crate::error::Error;
use kurbo::{Point, Rect};

pub use crate::sheet::{label_box, PAGE_MARGIN_MM};

/// The page a sheet is drawn on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Page {
    /// Page rectangle in sheet coordinates, mm.
    pub rect: Rect,
}

impl Page {
    /// The page that holds every face, hole, mark and label of `built`.
    #[must_use]
    pub fn of(built: &Built) -> Page {
        Page::of_sheet(&built.sheet)
    }

    /// The page that holds every face, hole, mark and label of `s`.
    #[must_use]
    pub fn of_sheet(s: &crate::sheet::Sheet) -> Page {
        Page { rect: s.page() }
    }

    /// Page width, mm.
    #[must_use]
    pub fn width_mm(&self) -> f64 {
        self.rect.width()
    }

    /// Page height, mm.
    #[must_use]
    pub fn height_mm(&self) -> f64 {
        self.rect.height()
    }

    /// A sheet point in page coordinates, y-up (DXF), mm.
    #[must_use]
    pub fn to_page(&self, p: Point) -> Point {
        Point::new(p.x - self.rect.x0, p.y - self.rect.y0)
    }
}

/// Formats a length for text formats: at most 4 decimals, no trailing
/// zeros, never `-0`.
#[must_use]
pub fn num(v: f64) -> String {
    let s = format!("{:.4}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" || s.is_empty() {
        "0".into()
    } else {
        s
    }
}

/// Output options shared by the exporters.
#[derive(Clone, Debug)]
pub struct Options {
    /// The machine profile (colours, stroke, kerf, fold style, speeds).
    pub profile: crate::fab::Profile,
    /// Draw for people, not cutters: wide strokes, readable annotation
    /// colour and a legend of the layers (used by the PNG preview).
    pub preview: bool,
    /// DXF version to write.
    pub dxf_version: dxf::Version,
    /// How DXF arcs are written; `None` for the version's default
    /// ([`curves::Curves::default_for`]).
    pub dxf_curves: Option<curves::Curves>,
    /// Formats to write; empty for all.
    pub formats: Vec<Format>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            profile: crate::fab::Profile::default(),
            preview: false,
            dxf_version: dxf::Version::R2000,
            dxf_curves: None,
            formats: Vec::new(),
        }
    }
}

impl Options {
    /// Stroke width, mm: the profile's, at least 0.25 mm in previews.
    #[must_use]
    pub fn stroke_mm(&self) -> f64 {
        if self.preview {
            self.profile.stroke_mm.max(0.25)
        } else {
            self.profile.stroke_mm
        }
    }
}

/// Layers in document order (the cut plan's [`crate::fab::LAYER_ORDER`]).
pub use crate::fab::LAYER_ORDER as DOCUMENT_ORDER;

/// An output format of a build.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// SVG for laser and blade cutters and Inkscape.
    Svg,
    /// DXF for CAD and cutter software.
    Dxf,
    /// FOLD crease pattern (Origami Simulator, Rabbit Ear).
    Fold,
    /// JSON report.
    Json,
    /// PNG preview.
    Png,
    /// The folded shape (OBJ).
    Obj,
    /// Both stable states in 3-D (glTF binary).
    Glb,
    /// Markdown build sheet.
    Md,
}

impl Format {
    /// Every format, in the order they are written.
    pub const ALL: [Format; 8] = [
        Format::Svg,
        Format::Dxf,
        Format::Fold,
        Format::Json,
        Format::Png,
        Format::Obj,
        Format::Glb,
        Format::Md,
    ];

    /// The file extension.
    #[must_use]
    pub fn extension(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Dxf => "dxf",
            Format::Fold => "fold",
            Format::Json => "json",
            Format::Png => "png",
            Format::Obj => "obj",
            Format::Glb => "glb",
            Format::Md => "md",
        }
    }
}

impl std::str::FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Format, String> {
        Format::ALL
            .into_iter()
            .find(|f| f.extension() == s.to_ascii_lowercase())
            .ok_or_else(|| {
                let all: Vec<&str> = Format::ALL.iter().map(|f| f.extension()).collect();
                format!("expected one of {}, found {s:?}", all.join(", "))
            })
    }
}

/// Every output file of a build, as (file name, bytes): the cut plan for
/// the profile, then each requested format (all when `formats` is empty).
/// Design-rule errors are not checked here: see [`crate::fab::drc`].
pub fn render_all(built: &Built, opts: &Options) -> Result<Vec<(String, Vec<u8>)>, Error> {
    let plan = crate::fab::plan(&built.sheet, &opts.profile)?;
    let findings = crate::fab::drc::check_design(built, &opts.profile, None);
    render(built, &plan, &findings, opts)
}

/// Every requested output file for a plan already made and its findings.
pub fn render(
    built: &Built,
    plan: &crate::fab::Plan,
    findings: &[crate::fab::drc::Finding],
    opts: &Options,
) -> Result<Vec<(String, Vec<u8>)>, Error> {
    let stem = &built.design.design.name;
    let mut out = Vec::new();
    for f in Format::ALL {
        if !(opts.formats.is_empty() || opts.formats.contains(&f)) {
            continue;
        }
        let bytes = match f {
            Format::Svg => svg::with_plan(built, plan, opts).into_bytes(),
            Format::Dxf => dxf::plan_to_bytes_with(
                built,
                plan,
                opts.dxf_version,
                opts.dxf_curves
                    .unwrap_or(curves::Curves::default_for(opts.dxf_version)),
            )?,
            Format::Fold => fold::to_string(built)?.into_bytes(),
            Format::Json => json::to_string_with(built, plan, findings).into_bytes(),
            Format::Png => png::with_plan(built, plan, opts)?,
            Format::Obj => obj::to_string(built).into_bytes(),
            Format::Glb => glb::to_bytes(built)?,
            Format::Md => buildsheet::to_string(built).into_bytes(),
        };
        out.push((format!("{stem}.{}", f.extension()), bytes));
        // The build sheet links the wiring picture: it comes with it.
        if f == Format::Md {
            out.push((
                format!("{stem}.wiring.svg"),
                wiring::to_string(built).into_bytes(),
            ));
            out.push((format!("{stem}.wiring.png"), wiring::to_png(built)?));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn numbers_are_short_and_stable() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(-0.00001), "0");
        assert_eq!(num(40.28), "40.28");
        assert_eq!(num(2.123456), "2.1235");
    }
}
