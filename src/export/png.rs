//! PNG preview: the sheet drawn for people (wide strokes, a legend of the
//! layers) and rasterised by resvg, with text in the embedded DejaVu Sans
//! so the picture is the same on every machine, fonts installed or not.

use super::Options;
use crate::build::Built;
use crate::error::Error;
use resvg::{tiny_skia, usvg};
use std::sync::Arc;

/// Pixels per millimetre of the preview.
pub const PX_PER_MM: f32 = 8.0;

/// The usvg options every preview and read-back uses: only the embedded
/// font, so results do not depend on the machine.
#[must_use]
pub fn usvg_options() -> usvg::Options<'static> {
    let mut db = usvg::fontdb::Database::new();
    db.load_font_data(dejavu::sans::regular().to_vec());
    db.set_sans_serif_family("DejaVu Sans");
    usvg::Options {
        fontdb: Arc::new(db),
        font_family: "DejaVu Sans".into(),
        ..Default::default()
    }
}

/// The preview PNG's bytes.
pub fn to_bytes(built: &Built, opts: &Options) -> Result<Vec<u8>, Error> {
    let plan = crate::fab::plan(&built.sheet, &opts.profile)?;
    with_plan(built, &plan, opts)
}

/// The preview PNG of a plan already made.
pub fn with_plan(built: &Built, plan: &crate::fab::Plan, opts: &Options) -> Result<Vec<u8>, Error> {
    let preview = Options {
        preview: true,
        ..opts.clone()
    };
    let text = super::svg::with_plan(built, plan, &preview);
    rasterise(&text, &format!("{}.png", built.design.design.name))
}

/// An SVG drawn in mm as PNG bytes at [`PX_PER_MM`]; `name` is the file
/// named in an error.
pub fn rasterise(text: &str, name: &str) -> Result<Vec<u8>, Error> {
    let fail = |m: String| Error::Write {
        path: name.to_string(),
        source: std::io::Error::other(m),
    };
    let tree = usvg::Tree::from_str(text, &usvg_options()).map_err(|e| fail(e.to_string()))?;
    let size = tree.size();
    // The SVG is in mm; usvg sizes it at 96 dpi. Scale to PX_PER_MM.
    let mm_per_unit = 25.4 / 96.0;
    let scale = PX_PER_MM * mm_per_unit;
    let (w, h) = (
        (size.width() * scale).ceil() as u32,
        (size.height() * scale).ceil() as u32,
    );
    let mut pixmap =
        tiny_skia::Pixmap::new(w.max(1), h.max(1)).ok_or_else(|| fail("empty preview".into()))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| fail(e.to_string()))
}
