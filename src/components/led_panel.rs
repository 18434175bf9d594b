//! LED panel for the LED display: two arrays of LED sites, array 1 lit
//! with switch 1 closed and array 2 with switch 2 closed. Each array draws
//! one pose of a figure by itself: the poses come from a small pattern
//! file (`assets/led/walking-figure.toml`, the paper's walking stick figure)
//! or the template, and array 2's grid sits half a pitch right of and below
//! array 1's, so the figures overlap on the panel without sharing a site.
//!
//! Wiring, on both sides of the film: each site's legs (anode left,
//! cathode right) pass through pads; on the back, every anode runs to a
//! channel down the site's column and on to the V_LED bus; on the top,
//! every cathode runs to its column's channel, through the column's
//! series resistor to its array's bus and terminal (`switch 1 out` at the
//! bottom, `switch 2 out` at the top). Between a site's legs there is room
//! for a channel, and the other array's legs are half a pitch away, so no
//! route of one net crosses a leg of another.
//!
//! The resistor of a column of m LEDs is sized for the LED current:
//! R = (V_LED − V_f) / (m · I_f), taken up to the next E24 value.

use super::{check, Component, Context, Role};
use crate::compose::Part;
use crate::error::Invalid;
use crate::geom::Contour;
use crate::sheet::conductor::{pad, route, Load, LoadKind, Side};
use kurbo::Point;
use serde::{Deserialize, Serialize};

/// The built-in pattern file: the two poses of the paper's figure.
pub const WALKING_FIGURE: &str = include_str!("../../assets/led/walking-figure.toml");

/// Width of the yarn or fine tape between the LED legs, mm.
pub const LED_ROUTE_MM: f64 = 0.4;
/// Copper ring round a leg hole, mm (beyond its radius).
pub const LEG_RING_MM: f64 = 0.3;
/// Resistor footprint (1206): pad length along the channel, pad width and
/// gap between the pads, mm.
pub const RESISTOR_PAD_MM: (f64, f64, f64) = (1.0, 1.4, 1.6);

/// The two poses of a pattern file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Poses {
    /// Array 1's rows, top first: `o` an LED, `.` none.
    pub pose_1: Vec<String>,
    /// Array 2's rows.
    pub pose_2: Vec<String>,
}

/// Parameters of the LED panel. Defaults: the paper's 49-LED display.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct LedPanel {
    /// Array 1's figure, rows top first: `o` an LED, `.` none.
    pub pose_1: Vec<String>,
    /// Array 2's figure.
    pub pose_2: Vec<String>,
    /// Distance between neighbouring sites of one array, mm.
    pub pitch_mm: f64,
    /// Border around the sites, mm.
    pub margin_mm: f64,
    /// LED leg hole diameter, mm.
    pub leg_hole_mm: f64,
    /// Distance between an LED's two legs, mm.
    pub leg_spacing_mm: f64,
    /// Height of each resistor and terminal strip (bottom and top), mm.
    pub terminal_strip_mm: f64,
    /// Supply of the LEDs, V (5.1 V in the paper).
    pub v_led_v: f64,
    /// LED forward voltage, V (green 3 mm LED: 2.1 V).
    pub led_forward_v: f64,
    /// LED current, A (10 mA).
    pub led_current_a: f64,
}

impl Default for LedPanel {
    fn default() -> Self {
        let poses: Poses = toml::from_str(WALKING_FIGURE).expect("the built-in pattern file reads");
        LedPanel {
            pose_1: poses.pose_1,
            pose_2: poses.pose_2,
            pitch_mm: 5.08,
            margin_mm: 4.0,
            leg_hole_mm: 0.9,
            leg_spacing_mm: 2.54,
            terminal_strip_mm: 8.0,
            v_led_v: 5.1,
            led_forward_v: 2.1,
            led_current_a: 0.010,
        }
    }
}

/// E24 values of one decade.
const E24: [f64; 24] = [
    1.0, 1.1, 1.2, 1.3, 1.5, 1.6, 1.8, 2.0, 2.2, 2.4, 2.7, 3.0, 3.3, 3.6, 3.9, 4.3, 4.7, 5.1, 5.6,
    6.2, 6.8, 7.5, 8.2, 9.1,
];

/// The smallest E24 resistance at or above `ohm`.
#[must_use]
pub fn e24_at_least(ohm: f64) -> f64 {
    if ohm <= 0.0 || !ohm.is_finite() {
        return 0.0;
    }
    let decade = 10f64.powf(ohm.log10().floor());
    for k in 0..2 {
        let d = decade * 10f64.powi(k);
        for v in E24 {
            // Rounded to the decade, so 91 stays 91 and not 91.00000001.
            let r = (v * d * 1e6).round() / 1e6;
            if r >= ohm * (1.0 - 1e-9) {
                return r;
            }
        }
    }
    decade * 10.0
}

/// One site: array, column, row, centre.
#[derive(Clone, Copy, Debug)]
pub struct LedSite {
    /// 1 or 2.
    pub array: u32,
    /// Column in its pose.
    pub col: usize,
    /// Row in its pose.
    pub row: usize,
    /// Centre in the part's frame, mm.
    pub at: Point,
}

impl LedPanel {
    fn pose(&self, k: u32) -> &[String] {
        if k == 1 {
            &self.pose_1
        } else {
            &self.pose_2
        }
    }

    /// Sites of array 1 and array 2.
    #[must_use]
    pub fn counts(&self) -> [usize; 2] {
        let n = |k| {
            self.pose(k)
                .iter()
                .map(|r| r.chars().filter(|&x| x == 'o').count())
                .sum()
        };
        [n(1), n(2)]
    }

    fn cols(&self) -> usize {
        self.pose_1
            .iter()
            .chain(&self.pose_2)
            .map(|r| r.chars().count())
            .max()
            .unwrap_or(0)
    }

    fn rows(&self) -> usize {
        self.pose_1.len().max(self.pose_2.len())
    }

    /// Panel size, mm (width, height).
    #[must_use]
    pub fn size_mm(&self) -> (f64, f64) {
        let p = self.pitch_mm;
        (
            (self.cols() as f64 + 0.5) * p + 2.0 * self.margin_mm,
            (self.rows() as f64 - 0.5) * p + 2.0 * self.margin_mm + 2.0 * self.terminal_strip_mm,
        )
    }

    /// Every site, array 1 first, in reading order.
    #[must_use]
    pub fn sites(&self) -> Vec<LedSite> {
        let (w, _) = self.size_mm();
        let p = self.pitch_mm;
        let x0 = -w / 2.0 + self.margin_mm + p / 2.0;
        let y0 = -self.terminal_strip_mm - self.margin_mm;
        let mut out = Vec::new();
        for k in 1..=2u32 {
            let off = (k - 1) as f64 * p / 2.0;
            for (row, r) in self.pose(k).iter().enumerate() {
                for (col, c) in r.chars().enumerate() {
                    if c == 'o' {
                        out.push(LedSite {
                            array: k,
                            col,
                            row,
                            at: Point::new(x0 + col as f64 * p + off, y0 - row as f64 * p - off),
                        });
                    }
                }
            }
        }
        out
    }

    /// Series resistor of a column of `m` LEDs, ohm (E24).
    #[must_use]
    pub fn resistor_ohm(&self, m: usize) -> f64 {
        e24_at_least((self.v_led_v - self.led_forward_v) / (m.max(1) as f64 * self.led_current_a))
    }
}

/// Most rows of an LED pattern.
pub const MAX_ROWS: usize = 40;
/// Most cells (sites and gaps) of an LED pattern.
pub const MAX_CELLS: usize = 1_600;

impl Component for LedPanel {
    const KIND: &'static str = "led-panel";

    fn validate(&self, _ctx: &Context) -> Result<(), Invalid> {
        for k in 1..=2u32 {
            let key = format!("pose_{k}");
            let pose = self.pose(k);
            let cells: usize = pose.iter().map(|r| r.chars().count()).sum();
            if pose.len() > MAX_ROWS || cells > MAX_CELLS {
                return Err(Invalid::new(
                    key,
                    format!(
                        "{} rows and {cells} cells, more than the {MAX_ROWS} rows and {MAX_CELLS} cells a pose may have",
                        pose.len()
                    ),
                ));
            }
            for (i, row) in pose.iter().enumerate() {
                if let Some(c) = row.chars().find(|c| !matches!(c, 'o' | '.')) {
                    return Err(Invalid::new(
                        format!("{key}[{i}]"),
                        format!("expected only `o` and `.`, found {c:?} in {row:?}"),
                    ));
                }
            }
        }
        let [a, b] = self.counts();
        if a == 0 || b == 0 {
            return Err(Invalid::new(
                "pose_1",
                format!("each array needs at least one site; found {a} in array 1 and {b} in array 2"),
            ));
        }
        check(
            "leg_hole_mm",
            self.leg_hole_mm,
            0.3,
            self.leg_spacing_mm - 2.0 * LEG_RING_MM - LED_ROUTE_MM - 0.3,
            "mm (a channel passes between the legs)",
        )?;
        check("leg_spacing_mm", self.leg_spacing_mm, 1.0, 10.0, "mm")?;
        check(
            "pitch_mm",
            self.pitch_mm,
            self.leg_spacing_mm + self.leg_hole_mm + 2.0 * LEG_RING_MM + LED_ROUTE_MM + 0.3,
            50.0,
            "mm (the other array's channel passes beside the legs)",
        )?;
        // The FOLD export splits the panel into hole-free faces along lines
        // through the legs: array 2's legs must line up with array 1's or
        // stand clear of their lines.
        let off = (self.pitch_mm / 2.0 - self.leg_spacing_mm).abs();
        if off > 1e-9 && off < self.leg_hole_mm + 0.1 {
            return Err(Invalid::new(
                "pitch_mm",
                format!(
                    "array 2's legs, half a pitch over, stand {off:.3} mm from array 1's lines (the FOLD export cannot split the panel); use twice leg_spacing_mm ({:.2} mm) or a pitch that differs from it by {:.2} mm at least",
                    2.0 * self.leg_spacing_mm,
                    2.0 * (self.leg_hole_mm + 0.1)
                ),
            ));
        }
        check("margin_mm", self.margin_mm, 1.0, 50.0, "mm")?;
        check("terminal_strip_mm", self.terminal_strip_mm, 7.0, 50.0, "mm (resistor, bus and terminal)")?;
        check("v_led_v", self.v_led_v, 1.0, 48.0, "V")?;
        check(
            "led_forward_v",
            self.led_forward_v,
            0.5,
            self.v_led_v - 0.1,
            "V (below v_led_v)",
        )?;
        check("led_current_a", self.led_current_a, 0.0001, 0.1, "A")?;
        Ok(())
    }

    fn role(&self) -> Role {
        Role {
            led_sites: self.counts(),
            ..Role::default()
        }
    }

    fn build(&self, _ctx: &Context) -> Part {
        let mut p = Part::default();
        let (w, h) = self.size_mm();
        let panel = super::hinge_face(&mut p, "panel", w, h);
        let r = self.leg_hole_mm / 2.0;
        let s = self.leg_spacing_mm / 2.0;
        let sites = self.sites();
        let c = &mut p.conductors;
        let ring = |q: Point| Contour::circle(q, r + LEG_RING_MM);
        for site in &sites {
            let (k, at) = (site.array, site.at);
            let name = format!("array {k} r{}c{}", site.row, site.col);
            let column = format!("array {k} column {}", site.col);
            let (a, ca) = (Point::new(at.x - s, at.y), Point::new(at.x + s, at.y));
            p.holes
                .push((format!("led{k}_anode"), panel, Contour::circle(a, r)));
            p.holes
                .push((format!("led{k}_cathode"), panel, Contour::circle(ca, r)));
            c.pads.push(pad(&format!("{name} anode"), "V_LED", panel, ring(a), Side::Both));
            c.pads
                .push(pad(&format!("{name} cathode"), &column, panel, ring(ca), Side::Both));
            c.routes.push(route("V_LED", &[a, at], Side::Back, LED_ROUTE_MM));
            c.routes.push(route(&column, &[ca, at], Side::Top, LED_ROUTE_MM));
            c.loads.push(Load {
                part: String::new(),
                name: format!("LED {name}"),
                kind: LoadKind::Led,
                ends: [
                    (String::new(), format!("{name} anode")),
                    (String::new(), format!("{name} cathode")),
                ],
                ohm: 0.0,
            });
            p.sites
                .push((format!("led{k}_r{}c{}", site.row, site.col), panel, at));
        }
        let t = self.terminal_strip_mm;
        let (pl, pw, gap) = RESISTOR_PAD_MM;
        // Strips: array 1's at the bottom (resistors, then the bus), array
        // 2's at the top under the hinge; the V_LED bus runs on the back
        // along the bottom strip.
        let bottom = -h + t;
        let ys1 = [bottom - 1.0 - pl / 2.0, bottom - 1.0 - pl * 1.5 - gap];
        let bus1 = ys1[1] - pl / 2.0 - 1.2;
        let ys2 = [-t + 1.0 + pl / 2.0, -t + 1.0 + pl * 1.5 + gap];
        let bus2 = ys2[1] + pl / 2.0 + 1.2;
        let term = 3.0;
        let (xl, xr) = (
            -w / 2.0 + self.margin_mm + term / 2.0,
            w / 2.0 - self.margin_mm - term / 2.0,
        );
        let mut vled_x = vec![xl];
        for k in 1..=2u32 {
            let out = format!("switch {k} out");
            let (ys, bus) = if k == 1 { (ys1, bus1) } else { (ys2, bus2) };
            let mut bus_x = vec![xr];
            let mut cols: Vec<usize> = sites.iter().filter(|x| x.array == k).map(|x| x.col).collect();
            cols.sort_unstable();
            cols.dedup();
            for col in cols {
                let in_col: Vec<&LedSite> =
                    sites.iter().filter(|x| x.array == k && x.col == col).collect();
                let x = in_col[0].at.x;
                let (top, low) = in_col.iter().fold((f64::NEG_INFINITY, f64::INFINITY), |(a, b), q| {
                    (a.max(q.at.y), b.min(q.at.y))
                });
                let column = format!("array {k} column {col}");
                let rname = format!("R{k}.{col}");
                // Cathodes: to the resistor at this array's strip.
                let far = if k == 1 { low } else { top };
                let near_end = if k == 1 { top } else { low };
                c.routes.push(route(
                    &column,
                    &[Point::new(x, near_end), Point::new(x, far), Point::new(x, ys[0])],
                    Side::Top,
                    LED_ROUTE_MM,
                ));
                let rect = |y: f64| Contour::rect(x - pw / 2.0, y - pl / 2.0, pw, pl);
                c.pads
                    .push(pad(&format!("{rname} a"), &column, panel, rect(ys[0]), Side::Top));
                c.pads
                    .push(pad(&format!("{rname} b"), &out, panel, rect(ys[1]), Side::Top));
                c.routes.push(route(
                    &out,
                    &[Point::new(x, ys[1]), Point::new(x, bus)],
                    Side::Top,
                    LED_ROUTE_MM,
                ));
                c.loads.push(Load {
                    part: String::new(),
                    name: rname.clone(),
                    kind: LoadKind::Resistor,
                    ends: [
                        (String::new(), format!("{rname} a")),
                        (String::new(), format!("{rname} b")),
                    ],
                    ohm: self.resistor_ohm(in_col.len()),
                });
                // Anodes: down the back to the V_LED bus.
                c.routes.push(route(
                    "V_LED",
                    &[Point::new(x, top), Point::new(x, bus1)],
                    Side::Back,
                    LED_ROUTE_MM,
                ));
                bus_x.push(x);
                vled_x.push(x);
            }
            let (x0, x1) = bus_x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
            c.routes.push(route(
                &out,
                &[Point::new(x0, bus), Point::new(x1, bus)],
                Side::Top,
                LED_ROUTE_MM,
            ));
            let sq = Contour::rect(xr - term / 2.0, bus - term / 2.0, term, term);
            let mut tp = pad(&out, &out, panel, sq, Side::Top);
            tp.terminal = true;
            c.pads.push(tp);
        }
        let (x0, x1) = vled_x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
        c.routes.push(route(
            "V_LED",
            &[Point::new(x0, bus1), Point::new(x1, bus1)],
            Side::Back,
            LED_ROUTE_MM,
        ));
        let sq = Contour::rect(xl - term / 2.0, bus1 - term / 2.0, term, term);
        let mut tp = pad("V_LED", "V_LED", panel, sq, Side::Back);
        tp.terminal = true;
        c.pads.push(tp);
        p
    }
}
