//! Machine profiles: how a sheet is made on one kind of cutter.
//!
//! Built in: `plain` (the default: the design as drawn, folds as lines),
//! `laser`, `blade`, `print` and `origami-sim`. A custom profile is a TOML
//! file with the same keys (`--profile my-laser.toml`); keys it leaves out
//! take the `plain` values.

use crate::error::{InputError, Invalid, Location};
use crate::sheet::Layer;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// How a fold is made.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum FoldStyle {
    /// One line on its fold layer (for drawings and simulators).
    Line,
    /// One line on its fold layer, run at the scoring speed (a partial cut).
    Score,
    /// Real dashes cut through the film (perforation).
    Perforate,
}

/// What a machine does with the `CONDUCTOR` layer (where copper tape and
/// conductive yarn go).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum ConductorMode {
    /// Engraved at the engraving speed: the routes are marked on the film.
    Engrave,
    /// Drawn as lines for a pen tool (or by hand from the print); not part
    /// of the cutting job.
    Pen,
    /// Left out of the job and the files.
    Omit,
}

/// A machine profile.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Profile {
    /// Profile name, reported in the outputs.
    pub name: String,
    /// Stroke width of every line, mm.
    pub stroke_mm: f64,
    /// Layer colours (`#RRGGBB`) that differ from the laser presets.
    pub colors: BTreeMap<String, String>,
    /// Encode fold angles as stroke opacity (|angle| / 180), as Origami
    /// Simulator reads them.
    pub fold_opacity: bool,
    /// Cut width of the tool, mm: outlines grow and holes shrink by half.
    pub kerf_mm: f64,
    /// Narrowest feature the tool cuts cleanly, mm (design-rule check).
    pub min_feature_mm: f64,
    /// How mountain folds are made.
    pub mountain: FoldStyle,
    /// How valley folds (and flat creases) are made.
    pub valley: FoldStyle,
    /// Length of each perforation cut, mm.
    pub perforation_cut_mm: f64,
    /// Gap between perforation cuts, mm.
    pub perforation_gap_mm: f64,
    /// Uncut length kept at each end of a perforated fold, mm.
    pub perforation_margin_mm: f64,
    /// Hatch engrave zones with lines this far apart, mm (0: outline only,
    /// for cutters that can raster).
    pub hatch_mm: f64,
    /// Holding tabs per outline (0: none).
    pub tabs: u32,
    /// Width of each holding tab, mm.
    pub tab_mm: f64,
    /// Cutting speed, mm/s.
    pub cut_mm_per_s: f64,
    /// Scoring speed, mm/s.
    pub score_mm_per_s: f64,
    /// Engraving (vector) speed, mm/s.
    pub engrave_mm_per_s: f64,
    /// Travel speed with the tool up, mm/s.
    pub travel_mm_per_s: f64,
    /// Time per pierce (tool down), s.
    pub pierce_s: f64,
    /// Run every engrave and score path before the first cut (otherwise
    /// one tour over all paths, each item still before the closed cut
    /// around it).
    pub marks_first: bool,
    /// What is done with the `CONDUCTOR` layer.
    pub conductor: ConductorMode,
    /// Smallest overlap of two contact pads that must meet when their
    /// switch is closed, mm² (design-rule check).
    pub pad_overlap_min_mm2: f64,
}

impl Default for Profile {
    fn default() -> Self {
        Profile {
            name: "plain".into(),
            stroke_mm: 0.025,
            colors: BTreeMap::new(),
            fold_opacity: false,
            kerf_mm: 0.0,
            min_feature_mm: 0.3,
            mountain: FoldStyle::Line,
            valley: FoldStyle::Line,
            perforation_cut_mm: 2.0,
            perforation_gap_mm: 1.0,
            perforation_margin_mm: 1.0,
            hatch_mm: 0.0,
            tabs: 0,
            tab_mm: 0.5,
            cut_mm_per_s: 20.0,
            score_mm_per_s: 40.0,
            engrave_mm_per_s: 60.0,
            travel_mm_per_s: 200.0,
            pierce_s: 0.05,
            marks_first: false,
            conductor: ConductorMode::Pen,
            pad_overlap_min_mm2: 10.0,
        }
    }
}

/// Names of the built-in profiles.
pub const BUILT_IN: &[&str] = &["plain", "laser", "blade", "print", "origami-sim"];

impl Profile {
    /// A built-in profile by name.
    #[must_use]
    pub fn built_in(name: &str) -> Option<Profile> {
        let p = Profile::default();
        Some(match name {
            "plain" => p,
            // CO2 or diode laser on 0.1-0.2 mm polyester film.
            // The minimum feature, the perforation dashes and the cutting
            // speed are plain's (0.3 mm, 2 mm cut by 1 mm gap, 20 mm/s).
            "laser" => Profile {
                name: "laser".into(),
                kerf_mm: 0.1,
                mountain: FoldStyle::Perforate,
                valley: FoldStyle::Perforate,
                score_mm_per_s: 60.0,
                engrave_mm_per_s: 100.0,
                travel_mm_per_s: 300.0,
                pierce_s: 0.02,
                conductor: ConductorMode::Engrave,
                ..p
            },
            // Drag-knife cutters (Silhouette, Cricut): no kerf and 1 mm
            // perforation gaps (plain's), cannot raster, scores valleys and
            // perforates mountains from above.
            "blade" => Profile {
                name: "blade".into(),
                min_feature_mm: 0.8,
                mountain: FoldStyle::Perforate,
                valley: FoldStyle::Score,
                perforation_cut_mm: 1.5,
                hatch_mm: 0.8,
                cut_mm_per_s: 10.0,
                score_mm_per_s: 10.0,
                engrave_mm_per_s: 10.0,
                travel_mm_per_s: 100.0,
                pierce_s: 0.2,
                // A drag knife presses hard when it scores: do it while
                // the film is still whole.
                marks_first: true,
                ..p
            },
            // A paper template to cut by hand: visible lines, dashed folds.
            "print" => Profile {
                name: "print".into(),
                stroke_mm: 0.2,
                mountain: FoldStyle::Perforate,
                valley: FoldStyle::Perforate,
                perforation_cut_mm: 3.0,
                perforation_gap_mm: 1.5,
                perforation_margin_mm: 0.0,
                colors: [("ENGRAVE", "#808080"), ("ANNOTATE", "#000000")]
                    .iter()
                    .map(|(k, v)| (k.to_string(), v.to_string()))
                    .collect(),
                ..p
            },
            // Origami Simulator's SVG import: mountain red, valley blue,
            // boundary black, cut green; opacity is the fold angle.
            "origami-sim" => Profile {
                name: "origami-sim".into(),
                fold_opacity: true,
                // Origami Simulator reads folds and cuts; marks confuse it.
                conductor: ConductorMode::Omit,
                colors: [
                    ("CUT_OUTER", "#000000"),
                    ("CUT_INNER", "#00FF00"),
                    ("FOLD_MOUNTAIN", "#FF0000"),
                    ("FOLD_VALLEY", "#0000FF"),
                ]
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect(),
                ..p
            },
            _ => return None,
        })
    }

    /// A built-in name or a TOML file.
    pub fn load(name_or_path: &str) -> Result<Profile, InputError> {
        if let Some(p) = Profile::built_in(name_or_path) {
            return Ok(p);
        }
        if !std::path::Path::new(name_or_path).is_file() {
            return Err(InputError::Value {
                at: Location {
                    file: "--profile".into(),
                    line: None,
                    column: None,
                },
                key: "profile".into(),
                message: format!(
                    "{name_or_path:?} is neither a built-in profile ({}) nor a readable TOML file",
                    BUILT_IN.join(", ")
                ),
            });
        }
        let src = crate::input::Source::from_file(name_or_path)?;
        crate::input::read(&src, Profile::check)
    }

    /// Checks every value; the error names the key.
    pub fn check(&self) -> Result<(), Invalid> {
        use crate::input::check_range as r;
        r("stroke_mm", self.stroke_mm, 0.001, 2.0, "mm")?;
        r("kerf_mm", self.kerf_mm, 0.0, 2.0, "mm")?;
        r("min_feature_mm", self.min_feature_mm, 0.0, 20.0, "mm")?;
        r(
            "perforation_cut_mm",
            self.perforation_cut_mm,
            0.1,
            50.0,
            "mm",
        )?;
        r(
            "perforation_gap_mm",
            self.perforation_gap_mm,
            0.1,
            50.0,
            "mm",
        )?;
        r(
            "perforation_margin_mm",
            self.perforation_margin_mm,
            0.0,
            50.0,
            "mm",
        )?;
        r("hatch_mm", self.hatch_mm, 0.0, 50.0, "mm")?;
        if self.hatch_mm > 0.0 && self.hatch_mm < 0.05 {
            return Err(Invalid::new(
                "hatch_mm",
                "expected 0 (off) or at least 0.05 mm",
            ));
        }
        r("tab_mm", self.tab_mm, 0.05, 20.0, "mm")?;
        if self.tabs > 16 {
            return Err(Invalid::new(
                "tabs",
                format!("expected 0 to 16, found {}", self.tabs),
            ));
        }
        for (k, v) in [
            ("cut_mm_per_s", self.cut_mm_per_s),
            ("score_mm_per_s", self.score_mm_per_s),
            ("engrave_mm_per_s", self.engrave_mm_per_s),
            ("travel_mm_per_s", self.travel_mm_per_s),
        ] {
            r(k, v, 0.01, 10_000.0, "mm/s")?;
        }
        r("pierce_s", self.pierce_s, 0.0, 60.0, "s")?;
        r(
            "pad_overlap_min_mm2",
            self.pad_overlap_min_mm2,
            0.0,
            2_500.0,
            "mm²",
        )?;
        for (k, v) in &self.colors {
            if !Layer::ALL.iter().any(|l| l.name() == k) {
                return Err(Invalid::new(format!("colors.{k}"), "not a layer name"));
            }
            let ok =
                v.len() == 7 && v.starts_with('#') && v[1..].chars().all(|c| c.is_ascii_hexdigit());
            if !ok {
                return Err(Invalid::new(
                    format!("colors.{k}"),
                    format!("expected #RRGGBB, found {v:?}"),
                ));
            }
        }
        Ok(())
    }

    /// Colour of a layer under this profile.
    #[must_use]
    pub fn color(&self, layer: Layer) -> &str {
        self.colors
            .get(layer.name())
            .map_or(layer.rgb(), |s| s.as_str())
    }

    /// Fold style for a fold of `angle_deg`.
    #[must_use]
    pub fn style(&self, angle_deg: f64) -> FoldStyle {
        if angle_deg < 0.0 {
            self.mountain
        } else {
            self.valley
        }
    }
}
