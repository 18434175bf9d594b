//! Exporters: SVG, DXF and the JSON report. They read a built design and
//! write bytes; nothing flows back into the model.
//!
//! Coordinates: the core is y-up in sheet millimetres. [`Page`] maps them to
//! the output frame (origin at the page's lower-left corner); the SVG writer
//! is the one place where y is flipped.

pub mod buildsheet;
pub mod dxf;
pub mod fold;
pub mod glb;
pub mod json;
pub mod obj;
pub mod png;
pub mod svg;
pub mod table;

use crate::build::Built;
use crate::error::Error;
use crate::sheet::Layer;
use kurbo::{Point, Rect};
use std::path::{Path, PathBuf};

/// Margin around the sheet on the page, mm.
pub const PAGE_MARGIN_MM: f64 = 5.0;

/// The page a sheet is drawn on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Page {
    /// Page rectangle in sheet coordinates, mm.
    pub rect: Rect,
}

impl Page {
    /// The page that holds every face, hole, mark and label of `built`.
    pub fn of(built: &Built) -> Page {
        Page::of_sheet(&built.sheet)
    }

    /// The page that holds every face, hole, mark and label of `s`.
    pub fn of_sheet(s: &crate::sheet::Sheet) -> Page {
        let mut r = s.bounding_box();
        for l in &s.labels {
            r = r.union(label_box(l));
        }
        let r = r.inflate(PAGE_MARGIN_MM, PAGE_MARGIN_MM);
        // Whole hundredths of a millimetre keep the page size stable.
        let q = |v: f64, up: bool| {
            let s = v * 100.0;
            (if up { s.ceil() } else { s.floor() }) / 100.0
        };
        Page {
            rect: Rect::new(q(r.x0, false), q(r.y0, false), q(r.x1, true), q(r.y1, true)),
        }
    }

    /// Page width, mm.
    pub fn width_mm(&self) -> f64 {
        self.rect.width()
    }

    /// Page height, mm.
    pub fn height_mm(&self) -> f64 {
        self.rect.height()
    }

    /// A sheet point in page coordinates, y-up (DXF), mm.
    pub fn to_page(&self, p: Point) -> Point {
        Point::new(p.x - self.rect.x0, p.y - self.rect.y0)
    }
}

/// Rough extent of a label (0.6 em per character), mm.
pub fn label_box(l: &crate::sheet::Label) -> Rect {
    let w = l.text.chars().count() as f64 * l.height_mm * 0.6;
    Rect::new(
        l.at.x,
        l.at.y - 0.3 * l.height_mm,
        l.at.x + w,
        l.at.y + l.height_mm,
    )
}

/// Formats a length for text formats: at most 4 decimals, no trailing
/// zeros, never `-0`.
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
    /// Formats to write (see [`FORMATS`]); empty for all.
    pub formats: Vec<String>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            profile: crate::fab::Profile::default(),
            preview: false,
            dxf_version: dxf::Version::R2000,
            formats: Vec::new(),
        }
    }
}

impl Options {
    /// Stroke width, mm: the profile's, at least 0.25 mm in previews.
    pub fn stroke_mm(&self) -> f64 {
        if self.preview {
            self.profile.stroke_mm.max(0.25)
        } else {
            self.profile.stroke_mm
        }
    }
}

/// Layers in document order: everything that marks the part (engrave,
/// folds) before anything that frees it, inner cuts before the outline,
/// information last.
pub const DOCUMENT_ORDER: [Layer; 6] = [
    Layer::Engrave,
    Layer::FoldMountain,
    Layer::FoldValley,
    Layer::CutInner,
    Layer::CutOuter,
    Layer::Annotate,
];

/// Writes `bytes` to `path` through a temporary file in the same folder
/// and a rename, so a failed run never leaves a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let err = |source| Error::Write {
        path: path.display().to_string(),
        source,
    };
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(err)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp: PathBuf = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(err)
}

/// Output formats, in the order they are written.
pub const FORMATS: [&str; 8] = ["svg", "dxf", "fold", "json", "png", "obj", "glb", "md"];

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
    let want = |f: &str| opts.formats.is_empty() || opts.formats.iter().any(|x| x == f);
    let mut out = Vec::new();
    for f in FORMATS {
        if !want(f) {
            continue;
        }
        let bytes = match f {
            "svg" => svg::with_plan(built, plan, opts).into_bytes(),
            "dxf" => dxf::plan_to_bytes(built, plan, opts.dxf_version)?,
            "fold" => fold::to_string(built)?.into_bytes(),
            "json" => json::to_string_with(built, plan, findings).into_bytes(),
            "png" => png::with_plan(built, plan, opts)?,
            "obj" => obj::to_string(built).into_bytes(),
            "glb" => glb::to_bytes(built)?,
            _ => buildsheet::to_string(built).into_bytes(),
        };
        out.push((format!("{stem}.{f}"), bytes));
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
