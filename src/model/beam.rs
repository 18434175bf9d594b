//! Beam geometry -> snap characteristics.
//!
//! Precompression: a strip of flat length L0 clamped at span S shortens by
//! dL = L0 − S; for a cosine arch dL ≈ π² h² / (4 S), so the arch rise is
//! h = (2/π) √(S dL). Beam theory scales the snap force as
//! F_snap ∝ E b t³ h / S³ and the snap positions as w ∝ h. Ideal
//! clamped-beam models do not reproduce the measured ratio
//! w_snap / w_rise = 0.42, so the model is *calibrated*: the reference
//! geometry gives exactly the measured values and other geometries scale
//! from it. Measured values in a design override the model.

use serde::Serialize;

/// Geometry of the beam as built (span from the folded state), mm / MPa.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BeamGeometry {
    /// Clamp span S, mm.
    pub span_mm: f64,
    /// Flat length L0 between clamps, mm.
    pub flat_length_mm: f64,
    /// Strip width b, mm.
    pub width_mm: f64,
    /// Film thickness t, mm.
    pub thickness_mm: f64,
    /// Young's modulus E, MPa.
    pub youngs_modulus_mpa: f64,
}

impl BeamGeometry {
    /// The paper's prototype, the model's calibration point.
    pub const REFERENCE: BeamGeometry = BeamGeometry {
        span_mm: 40.0,
        flat_length_mm: 40.28,
        width_mm: 10.0,
        thickness_mm: 0.127,
        youngs_modulus_mpa: 4000.0,
    };

    /// Precompression dL = L0 − S, mm.
    #[must_use]
    pub fn precompression_mm(&self) -> f64 {
        self.flat_length_mm - self.span_mm
    }

    /// Arch rise h = (2/π) √(S dL), mm; 0 when the strip is not compressed.
    #[must_use]
    pub fn rise_mm(&self) -> f64 {
        let dl = self.precompression_mm();
        if dl <= 0.0 {
            0.0
        } else {
            (2.0 / std::f64::consts::PI) * (self.span_mm * dl).sqrt()
        }
    }

    /// Bending stiffness scale E b t³ h / S³ (N/mm scale, relative use only).
    fn force_scale(&self) -> f64 {
        self.youngs_modulus_mpa * self.width_mm * self.thickness_mm.powi(3) * self.rise_mm()
            / self.span_mm.powi(3)
    }
}

/// Measured snap characteristics of the reference prototype (BRIEF §2).
pub mod measured {
    /// Arch apex position before a pull, mm.
    pub const W_RISE_MM: f64 = -2.12;
    /// Snap-through position, mm.
    pub const W_SNAP_MM: f64 = -0.89;
    /// Snap-through force, N.
    pub const F_SNAP_N: f64 = 0.42;
}

/// Snap characteristics derived from geometry, before overrides.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SnapFromGeometry {
    /// Apex position, mm.
    pub w_rise_mm: f64,
    /// Snap-through position, mm.
    pub w_snap_mm: f64,
    /// Snap force, N.
    pub f_snap_n: f64,
}

/// Scales the reference measurements to `g`.
#[must_use]
pub fn snap_from_geometry(g: &BeamGeometry) -> SnapFromGeometry {
    let r = BeamGeometry::REFERENCE;
    let sh = g.rise_mm() / r.rise_mm();
    let sf = g.force_scale() / r.force_scale();
    SnapFromGeometry {
        w_rise_mm: measured::W_RISE_MM * sh,
        w_snap_mm: measured::W_SNAP_MM * sh,
        f_snap_n: measured::F_SNAP_N * sf,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_geometry_gives_the_measured_values() {
        let s = snap_from_geometry(&BeamGeometry::REFERENCE);
        assert!((s.w_rise_mm + 2.12).abs() < 1e-12);
        assert!((s.w_snap_mm + 0.89).abs() < 1e-12);
        assert!((s.f_snap_n - 0.42).abs() < 1e-12);
        // And the reference rise is close to the measured apex.
        assert!((BeamGeometry::REFERENCE.rise_mm() - 2.12).abs() < 0.02);
    }

    #[test]
    fn rise_matches_exact_cosine_arc_length_within_one_percent() {
        // Arc length of w = h/2 (1 - cos(2πy/S)) over [0, S], by Simpson.
        let g = BeamGeometry::REFERENCE;
        let h = g.rise_mm();
        let s = g.span_mm;
        let n = 2000;
        let f = |y: f64| {
            let d = h / 2.0
                * (2.0 * std::f64::consts::PI / s)
                * (2.0 * std::f64::consts::PI * y / s).sin();
            (1.0 + d * d).sqrt()
        };
        let dy = s / n as f64;
        let mut sum = f(0.0) + f(s);
        for i in 1..n {
            sum += f(i as f64 * dy) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        let len = sum * dy / 3.0;
        let dl_exact = len - s;
        assert!((dl_exact - g.precompression_mm()).abs() / g.precompression_mm() < 0.01);
    }

    #[test]
    fn thicker_film_snaps_harder_and_more_rise_moves_further() {
        let mut g = BeamGeometry::REFERENCE;
        g.thickness_mm *= 2.0;
        assert!((snap_from_geometry(&g).f_snap_n - 0.42 * 8.0).abs() < 1e-9);
        let mut g = BeamGeometry::REFERENCE;
        g.flat_length_mm = 40.0 + 4.0 * 0.28;
        assert!((snap_from_geometry(&g).w_rise_mm + 4.24).abs() < 1e-9);
    }
}
