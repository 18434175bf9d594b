//! The prediction written under the sheet on the ANNOTATE layer.

use super::Oscillator;
use crate::input::Design;
use crate::model;
use crate::sheet::{Label, Layer, Sheet};
use kurbo::Point;

/// Writes the prediction onto the ANNOTATE layer, below the sheet: the
/// verdict, and with several oscillators one verdict each.
pub(super) fn annotate(sheet: &mut Sheet, design: &Design, oscillators: &[Oscillator]) {
    let bb = sheet.bounding_box();
    let h = 3.0;
    let mut lines = vec![format!(
        "{} - cutfold {} - {}, {} mm",
        design.design.name,
        env!("CARGO_PKG_VERSION"),
        design.material.film,
        design.material.thickness_mm
    )];
    for o in oscillators {
        let verdict = model::text::verdict(&o.inputs, &o.prediction, "");
        for (k, line) in verdict.lines().enumerate() {
            lines.push(if oscillators.len() > 1 && k == 0 {
                format!("{}: {line}", o.prefix)
            } else {
                line.to_string()
            });
            // The band on its own line, so the prediction line keeps its
            // width.
            if k == 0 && o.prediction.delay_s.or(o.prediction.t_osc_s).is_some() {
                if let Some(b) = model::tolerance::band_text(&o.tolerance) {
                    lines.push(b);
                }
            }
        }
    }
    // Wrapped to the cut extent's width, so the text never widens the sheet.
    let chars = ((bb.width() / (h * crate::sheet::CHAR_WIDTH_EM)).floor() as usize).max(24);
    // Control characters (refused in templates, possible from a script)
    // become spaces first, as the writers show them.
    let lines: Vec<String> = lines
        .iter()
        .map(|l| l.replace(|c: char| c.is_control(), " "))
        .flat_map(|l| {
            textwrap::wrap(&l, chars)
                .into_iter()
                .map(|c| c.into_owned())
                .collect::<Vec<_>>()
        })
        .collect();
    for (k, text) in lines.into_iter().enumerate() {
        sheet.labels.push(Label {
            text,
            at: Point::new(bb.x0, bb.y0 - 6.0 - k as f64 * (h * 1.6)),
            height_mm: h,
            layer: Layer::Annotate,
        });
    }
}
