//! Plots as SVG (plotters), with the embedded DejaVu Sans registered as the
//! plot font so text measures the same on every machine.

use crate::model::fit::Point as FitPoint;
use crate::model::simulate::Simulation;
use crate::study::{Row, Vary};
use plotters::prelude::*;
use std::sync::Once;

const W: u32 = 900;
const H: u32 = 560;

fn fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let bytes: &'static [u8] = dejavu::sans::regular();
        for name in ["sans-serif", "DejaVu Sans"] {
            let _ = plotters::style::register_font(name, FontStyle::Normal, bytes);
        }
    });
}

fn finite_range(v: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if lo > hi {
        return None;
    }
    Some(if hi - lo < 1e-12 {
        (lo - 0.5, hi + 0.5)
    } else {
        (lo, hi)
    })
}

/// T_osc against the varied parameter, oscillating window shaded (one curve
/// per value of a second key, at most eight of them).
pub fn sweep_svg(vary: &[Vary], rows: &[Row]) -> String {
    fonts();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (W, H)).into_drawing_area();
        let _ = root.fill(&WHITE);
        let x_range = (
            vary[0].from,
            vary[0].value(vary[0].count() - 1).max(vary[0].from + 1e-9),
        );
        let y_max = rows
            .iter()
            .filter_map(|r| r.t_osc_s)
            .fold(0.0, f64::max)
            .max(1.0)
            * 1.08;
        let mut chart = match ChartBuilder::on(&root)
            .caption("Predicted oscillation period", ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d(x_range.0..x_range.1, 0.0..y_max)
        {
            Ok(c) => c,
            Err(_) => return out_fallback(),
        };
        let _ = chart
            .configure_mesh()
            .x_desc(vary[0].key.as_str())
            .y_desc("T_osc (s)")
            .label_style(("sans-serif", 14))
            .draw();
        let second = vary.get(1);
        let groups: Vec<f64> = match second {
            None => vec![f64::NAN],
            Some(v) => {
                let n = v.count();
                let stride = n.div_ceil(8).max(1);
                (0..n).step_by(stride).map(|k| v.value(k)).collect()
            }
        };
        // Oscillating window (of the first curve): shaded band.
        let first: Vec<&Row> = rows
            .iter()
            .filter(|r| second.is_none() || (r.values[1] - groups[0]).abs() < 1e-12)
            .collect();
        if let Some((lo, hi)) =
            finite_range(first.iter().filter(|r| r.oscillates).map(|r| r.values[0]))
        {
            let _ = chart.draw_series(std::iter::once(Rectangle::new(
                [(lo, 0.0), (hi, y_max)],
                RGBColor(220, 235, 255).filled(),
            )));
        }
        for (gi, g) in groups.iter().enumerate() {
            let colour = Palette99::pick(gi).to_rgba();
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| second.is_none() || (r.values[1] - g).abs() < 1e-12)
                .filter_map(|r| r.t_osc_s.map(|t| (r.values[0], t)))
                .collect();
            let pts = thin(pts, 2000);
            let label = match second {
                None => "T_osc".to_string(),
                Some(v) => crate::export::text::svg(&format!("{} = {g}", v.key)),
            };
            if let Ok(s) = chart.draw_series(LineSeries::new(pts, colour.stroke_width(2))) {
                s.label(label).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                });
            }
        }
        let _ = chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw();
        let _ = root.present();
    }
    out
}

/// Keeps at most about `max` points of a curve, evenly spaced, always with
/// the last one (a plot of a million points is no clearer than of 2000).
fn thin(pts: Vec<(f64, f64)>, max: usize) -> Vec<(f64, f64)> {
    if pts.len() <= max {
        return pts;
    }
    let stride = pts.len().div_ceil(max);
    let last = *pts.last().unwrap_or(&(0.0, 0.0));
    let mut out: Vec<(f64, f64)> = pts.into_iter().step_by(stride).collect();
    if out.last() != Some(&last) {
        out.push(last);
    }
    out
}

fn out_fallback() -> String {
    String::from("<svg xmlns=\"http://www.w3.org/2000/svg\"/>")
}

/// Measured points and the fitted curve.
pub fn fit_svg(points: &[FitPoint], curve: &dyn Fn(f64) -> Option<f64>) -> String {
    fonts();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (W, H)).into_drawing_area();
        let _ = root.fill(&WHITE);
        let (x0, x1) = finite_range(points.iter().map(|p| p.current_a)).unwrap_or((0.0, 1.0));
        let pad = (x1 - x0) * 0.1 + 1e-3;
        let (x0, x1) = (x0 - pad, x1 + pad);
        let n = 400;
        let line: Vec<(f64, f64)> = (0..=n)
            .map(|k| x0 + (x1 - x0) * k as f64 / n as f64)
            .filter_map(|x| curve(x).filter(|t| t.is_finite()).map(|t| (x, t)))
            .collect();
        let y_hi = points.iter().map(|p| p.period_s).fold(0.0, f64::max) * 1.5;
        let mut chart = match ChartBuilder::on(&root)
            .caption("Fitted period model", ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, 0.0..y_hi.max(1.0))
        {
            Ok(c) => c,
            Err(_) => return out_fallback(),
        };
        let _ = chart
            .configure_mesh()
            .x_desc("supply current (A)")
            .y_desc("period (s)")
            .label_style(("sans-serif", 14))
            .draw();
        let clipped: Vec<(f64, f64)> = line.into_iter().filter(|p| p.1 <= y_hi.max(1.0)).collect();
        let _ = chart.draw_series(LineSeries::new(clipped, BLUE.stroke_width(2)));
        let _ = chart.draw_series(
            points
                .iter()
                .map(|p| Circle::new((p.current_a, p.period_s), 5, RED.filled())),
        );
        let _ = root.present();
    }
    out
}

/// Beam centre position over time.
#[must_use]
pub fn trace_svg(sim: &Simulation) -> String {
    fonts();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (W, H)).into_drawing_area();
        let _ = root.fill(&WHITE);
        let t1 = sim.trace.last().map_or(1.0, |s| s.t_s).max(1e-3);
        let (w0, w1) = finite_range(sim.trace.iter().map(|s| s.w_mm)).unwrap_or((-1.0, 1.0));
        let pad = (w1 - w0) * 0.1;
        let mut chart = match ChartBuilder::on(&root)
            .caption("Beam centre position", ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..t1, (w0 - pad)..(w1 + pad))
        {
            Ok(c) => c,
            Err(_) => return out_fallback(),
        };
        let _ = chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc("w (mm)")
            .label_style(("sans-serif", 14))
            .draw();
        let _ = chart.draw_series(LineSeries::new(
            sim.trace.iter().map(|s| (s.t_s, s.w_mm)),
            BLUE.stroke_width(2),
        ));
        let _ = root.present();
    }
    out
}
