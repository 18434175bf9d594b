//! Findings of the checks: design rules of the sheet, mechanics and
//! assembly of the folded device. Every check reports in this one type;
//! the check's users (the CLI, the report, the web page) read it alike.

use crate::error::Overlap;
use serde::Serialize;

/// How bad a finding is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The sheet cannot be made as drawn.
    Error,
    /// It can, but check this.
    Warning,
}

/// The rule a finding breaks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Rule {
    /// A beam clamp that lets the beam's end turn.
    Clamp,
    /// Faces that pass through each other once folded.
    Collision,
    /// A frame too compliant to hold the beam's load.
    FrameStiffness,
    /// A contact post that bends too far under the actuator's pull.
    PostStiffness,
    /// A part too wide for the slot it must pass.
    SlotFit,
    /// Parts placed as mirror images that are not.
    Symmetry,
    /// A fold that runs through a hole.
    FoldCrossesHole,
    /// A fold that ends inside the sheet.
    FoldEnd,
    /// A hole that is not inside its face.
    HoleOutsideFace,
    /// A hole too small for the kerf, or a contour the kerf cannot offset.
    Kerf,
    /// Contact pads that do not meet, face-to-face, when their switch is
    /// closed.
    PadsMeet,
    /// Contact pads that meet over less than the profile's minimum area.
    PadOverlap,
    /// Two nets joined where they must not be (a route across another
    /// net's pad, a conductor at a pass hole, V+ to GND).
    Short,
    /// A pad or route joined to nothing, or a net no terminal reaches.
    Floating,
    /// A switch whose closing does not carry the supply through its
    /// actuator and back.
    Supply,
    /// A feature narrower than the profile's minimum.
    NarrowFeature,
    /// A cut contour that does not close.
    OpenContour,
    /// Two faces overlap in the flat layout.
    Overlap,
    /// A contour that crosses itself.
    SelfIntersection,
    /// The sheet does not fit the stock.
    Stock,
    /// Too little film between a hole and its face's edge.
    ThinBridge,
}

impl Rule {
    /// The rule's name in reports (`open-contour`, `narrow-feature`, ...).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Rule::Clamp => "clamp",
            Rule::Collision => "collision",
            Rule::FrameStiffness => "frame-stiffness",
            Rule::PostStiffness => "post-stiffness",
            Rule::SlotFit => "slot-fit",
            Rule::Symmetry => "symmetry",
            Rule::FoldCrossesHole => "fold-crosses-hole",
            Rule::FoldEnd => "fold-end",
            Rule::HoleOutsideFace => "hole-outside-face",
            Rule::Kerf => "kerf",
            Rule::PadsMeet => "pads-meet",
            Rule::PadOverlap => "pad-overlap",
            Rule::Short => "short",
            Rule::Floating => "floating",
            Rule::Supply => "supply",
            Rule::NarrowFeature => "narrow-feature",
            Rule::OpenContour => "open-contour",
            Rule::Overlap => "overlap",
            Rule::SelfIntersection => "self-intersection",
            Rule::Stock => "stock",
            Rule::ThinBridge => "thin-bridge",
        }
    }
}

impl std::fmt::Display for Rule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl PartialEq<&str> for Rule {
    fn eq(&self, other: &&str) -> bool {
        self.name() == *other
    }
}

/// One finding.
#[derive(Clone, Debug, Serialize)]
pub struct Finding {
    /// Error or warning.
    pub severity: Severity,
    /// The rule it breaks.
    pub rule: Rule,
    /// Component (part instance) it concerns.
    pub part: String,
    /// Where, in sheet mm.
    pub at_mm: (f64, f64),
    /// What is wrong, with numbers.
    pub message: String,
}

impl Finding {
    /// The finding for two faces that overlap in the flat layout.
    #[must_use]
    pub fn overlap(o: &Overlap) -> Finding {
        Finding {
            severity: Severity::Error,
            rule: Rule::Overlap,
            part: o.part().to_string(),
            at_mm: o.at_mm,
            message: o.to_string(),
        }
    }
}

impl std::fmt::Display for Finding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let sev = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        write!(
            f,
            "{sev} [{}] {} at ({:.2}, {:.2}) mm: {}",
            self.rule, self.part, self.at_mm.0, self.at_mm.1, self.message
        )
    }
}
