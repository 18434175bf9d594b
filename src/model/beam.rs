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

/// Snap force scale E I h / S³ of a strip, N (I = b t³ / 12).
fn eih_over_s3_n(g: &BeamGeometry) -> f64 {
    let i = g.width_mm * g.thickness_mm.powi(3) / 12.0;
    g.youngs_modulus_mpa * i * g.rise_mm() / g.span_mm.powi(3)
}

/// What ideal clamped-clamped beam theory predicts from the geometry alone,
/// beside the calibrated values the model uses, with their ratios.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SnapPrediction {
    /// Apex position −h from the arc length (cosine arch), mm.
    pub w_rise_mm: f64,
    /// Snap position of the inextensible asymmetric (mode 1 + 2) path, mm:
    /// its force is largest at the apex, so it snaps there.
    pub w_snap_mm: f64,
    /// Snap force of the inextensible precompressed beam snapping through
    /// its antisymmetric mode: (P2 − P1) π²/(2S) h = 203.7 E I h / S³, N.
    pub f_snap_inextensible_n: f64,
    /// Snap force with the antisymmetric mode held (Qiu, Lang & Slocum
    /// 2004, J. MEMS 13(2)): 740 E I h / S³, N.
    pub f_snap_mode2_held_n: f64,
    /// Calibrated w_rise the model uses (before template overrides), mm.
    pub calibrated_w_rise_mm: f64,
    /// Calibrated w_snap, mm.
    pub calibrated_w_snap_mm: f64,
    /// Calibrated F_snap, N.
    pub calibrated_f_snap_n: f64,
    /// Predicted over calibrated w_rise.
    pub w_rise_ratio: f64,
    /// Inextensible prediction over calibrated F_snap.
    pub f_snap_inextensible_ratio: f64,
    /// Mode-2-held prediction over calibrated F_snap.
    pub f_snap_mode2_held_ratio: f64,
}

/// Ideal-beam predictions for `g` next to the calibrated scaling.
#[must_use]
pub fn predict_snap(g: &BeamGeometry) -> SnapPrediction {
    use std::f64::consts::PI;
    let cal = snap_from_geometry(g);
    let s = eih_over_s3_n(g);
    // Clamped-clamped buckling loads: P1 = 4π² EI/S², P2 = 8.183π² EI/S²
    // (the antisymmetric mode, tan(x) = x); the mode-1 arch stores
    // ∫ w'² = π² h² / (2 S).
    let f_inext = (8.183 - 4.0) * PI.powi(4) / 2.0 * s;
    let f_held = 740.0 * s;
    let ratio = |a: f64, b: f64| if b != 0.0 { a / b } else { f64::NAN };
    SnapPrediction {
        w_rise_mm: -g.rise_mm(),
        w_snap_mm: -g.rise_mm(),
        f_snap_inextensible_n: f_inext,
        f_snap_mode2_held_n: f_held,
        calibrated_w_rise_mm: cal.w_rise_mm,
        calibrated_w_snap_mm: cal.w_snap_mm,
        calibrated_f_snap_n: cal.f_snap_n,
        w_rise_ratio: ratio(-g.rise_mm(), cal.w_rise_mm),
        f_snap_inextensible_ratio: ratio(f_inext, cal.f_snap_n),
        f_snap_mode2_held_ratio: ratio(f_held, cal.f_snap_n),
    }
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
    fn ideal_beam_theory_falls_short_of_the_measured_snap_force() {
        let p = predict_snap(&BeamGeometry::REFERENCE);
        assert!((p.f_snap_inextensible_n - 0.046).abs() < 0.001, "{p:?}");
        assert!((p.f_snap_mode2_held_n - 0.167).abs() < 0.002, "{p:?}");
        assert!((p.f_snap_inextensible_ratio - 0.110).abs() < 0.002);
        assert!((p.f_snap_mode2_held_ratio - 0.398).abs() < 0.005);
        assert!((p.w_rise_ratio - 1.005).abs() < 0.002, "{}", p.w_rise_ratio);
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

    #[test]
    fn the_snap_force_scales_with_width_modulus_and_span() {
        // F ∝ E b t³ h / S³ (the measured 0.42 N at the reference).
        let r = BeamGeometry::REFERENCE;
        let f = |g: BeamGeometry| snap_from_geometry(&g).f_snap_n;
        let wide = BeamGeometry {
            width_mm: 20.0,
            ..r
        };
        assert!((f(wide) - 0.84).abs() < 1e-9);
        let soft = BeamGeometry {
            youngs_modulus_mpa: 2000.0,
            ..r
        };
        assert!((f(soft) - 0.21).abs() < 1e-9);
        // Twice the span at the same strain: the rise doubles, S³ grows
        // eightfold, so a quarter of the force; the snap positions double.
        let long = BeamGeometry {
            span_mm: 80.0,
            flat_length_mm: 80.56,
            ..r
        };
        assert!((f(long) - 0.42 / 4.0).abs() < 1e-9, "{}", f(long));
        let s = snap_from_geometry(&long);
        assert!((s.w_rise_mm + 4.24).abs() < 1e-9 && (s.w_snap_mm + 1.78).abs() < 1e-9);
        // Beam theory sees the same quarter.
        let (p, q) = (predict_snap(&r), predict_snap(&long));
        assert!((q.f_snap_inextensible_n / p.f_snap_inextensible_n - 0.25).abs() < 1e-9);
    }

    #[test]
    fn the_ideal_beam_rises_and_snaps_at_its_apex() {
        let g = BeamGeometry::REFERENCE;
        let p = predict_snap(&g);
        assert!((p.w_rise_mm + 2.1305).abs() < 1e-4, "{}", p.w_rise_mm);
        assert_eq!(p.w_snap_mm, p.w_rise_mm);
        assert_eq!(
            (p.calibrated_w_rise_mm, p.calibrated_w_snap_mm),
            (-2.12, -0.89)
        );
        assert!((p.calibrated_f_snap_n - 0.42).abs() < 1e-12);
    }

    #[test]
    fn a_strip_not_longer_than_its_span_has_no_rise_and_no_snap() {
        for flat in [40.0, 39.5] {
            let g = BeamGeometry {
                flat_length_mm: flat,
                ..BeamGeometry::REFERENCE
            };
            assert_eq!(g.rise_mm(), 0.0, "{flat}");
            let s = snap_from_geometry(&g);
            assert_eq!((s.w_rise_mm, s.f_snap_n), (0.0, 0.0), "{flat}");
            // No calibrated force to compare with: the ratios are undefined.
            let p = predict_snap(&g);
            assert!(p.f_snap_inextensible_ratio.is_nan() && p.w_rise_ratio.is_nan());
        }
        let g = BeamGeometry {
            flat_length_mm: 41.0,
            ..BeamGeometry::REFERENCE
        };
        assert!((g.precompression_mm() - 1.0).abs() < 1e-12);
    }
}
