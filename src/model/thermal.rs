//! First-order thermal actuator: `C_th dθ/dt = I² R − λ θ`, force
//! `F = c_T θ + k x`. Closed forms for one pull and for the steady state.

/// Constants of one actuator at its actual length.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ActuatorConstants {
    /// Length between anchors, mm.
    pub length_mm: f64,
    /// Resistance R, Ω.
    pub r_ohm: f64,
    /// Spring constant k, N/mm (negative).
    pub k_n_per_mm: f64,
    /// Thermal force coefficient c_T, N/°C.
    pub c_t_n_per_c: f64,
    /// Heat capacity C_th, W·s/°C.
    pub c_th_ws_per_c: f64,
    /// Heat loss coefficient λ while heating, W/°C.
    pub lambda_w_per_c: f64,
    /// Cooling time constant τ_c of the released actuator, s.
    pub tau_cool_s: f64,
}

impl ActuatorConstants {
    /// Heating time constant τ = C_th / λ, s.
    #[must_use]
    pub fn tau_s(&self) -> f64 {
        self.c_th_ws_per_c / self.lambda_w_per_c
    }

    /// Threshold ratio x = λ N / (c_T I² R): the fraction of the steady
    /// temperature rise the pull needs. Oscillation needs x < 1.
    #[must_use]
    pub fn x(&self, n_n: f64, current_a: f64) -> f64 {
        self.lambda_w_per_c * n_n / (self.c_t_n_per_c * current_a * current_a * self.r_ohm)
    }

    /// Threshold current I_min = sqrt(λ N / (c_T R)), A (Eq. 3).
    #[must_use]
    pub fn i_min_a(&self, n_n: f64) -> f64 {
        (self.lambda_w_per_c * n_n / (self.c_t_n_per_c * self.r_ohm)).sqrt()
    }

    /// Pull time from ambient to the threshold, s (half of Eq. 2); `None`
    /// when the current cannot reach it.
    #[must_use]
    pub fn pull_from_ambient_s(&self, n_n: f64, current_a: f64) -> Option<f64> {
        let x = self.x(n_n, current_a);
        (x < 1.0 && x > 0.0).then(|| -self.tau_s() * (1.0 - x).ln())
    }

    /// Steady pull time when each pull starts warm: the released actuator
    /// cooled for `other_half_s` with τ_c from the threshold temperature.
    /// Solves θ* = θ∞ + (θ* e^(−T_o/τ_c) − θ∞) e^(−T/τ) for T, s.
    #[must_use]
    pub fn pull_from_warm_s(&self, n_n: f64, current_a: f64, other_half_s: f64) -> Option<f64> {
        let x = self.x(n_n, current_a);
        if !(x > 0.0 && x < 1.0) {
            return None;
        }
        let start = x * (-other_half_s / self.tau_cool_s).exp();
        // θ/θ∞ rises from `start` to x.
        Some(-self.tau_s() * ((1.0 - x) / (1.0 - start)).ln())
    }

    /// Time for the released actuator's leftover thermal force to fall from
    /// the threshold to `fraction` of it, s: T_cool = τ_c ln(1/f).
    #[must_use]
    pub fn cool_time_s(&self, fraction: f64) -> f64 {
        self.tau_cool_s * (1.0 / fraction).ln()
    }
}

/// Steady-state half-periods of two alternating actuators with leftover
/// heat (each pull starts where the other half's cooling left it).
///
/// For identical halves this is the closed form of BRIEF §2:
/// `(1 − u^(1+r)) / (1 − u) = 1/x`, `u = e^(−T_half/τ)`, `r = τ/τ_c`.
/// In general the steady half-period of switch 1 is the positive fixed
/// point of `T ↦ g_a(g_b(T))`, where `g` maps the other half's length to
/// this half's pull time. `T = 0` is always a fixed point (heat
/// accumulation); the positive one is found by bisection between a tiny
/// time and the pull from ambient (the longest possible). Returns `None`
/// when no positive steady state exists.
#[must_use]
pub fn steady_halves_s(
    a: &ActuatorConstants,
    n_a: f64,
    b: &ActuatorConstants,
    n_b: f64,
    current_a: f64,
) -> Option<(f64, f64)> {
    let t_max = a.pull_from_ambient_s(n_a, current_a)?;
    b.pull_from_ambient_s(n_b, current_a)?;
    let round = |t: f64| -> Option<f64> {
        let tb = b.pull_from_warm_s(n_b, current_a, t)?;
        a.pull_from_warm_s(n_a, current_a, tb)
    };
    let h = |t: f64| round(t).map_or(f64::NAN, |r| r - t);
    let lo = t_max * 1e-9;
    if h(lo).is_nan() || h(lo) <= 0.0 {
        return None;
    }
    let ta = root(lo, t_max, h)?;
    let tb = b.pull_from_warm_s(n_b, current_a, ta)?;
    (ta > 1e-9 && tb > 1e-9).then_some((ta, tb))
}

/// Symmetric closed form: solves `(1 − u^(1+r)) / (1 − u) = 1/x` for
/// `T_half = −τ ln u` by bisection on u (the left side rises monotonically
/// from 1 at u = 0 to 1 + r at u = 1). `None` when `1/x >= 1 + r`.
#[must_use]
pub fn symmetric_leftover_half_s(x: f64, tau_s: f64, tau_cool_s: f64) -> Option<f64> {
    if !(x > 0.0 && x < 1.0) {
        return None;
    }
    let r = tau_s / tau_cool_s;
    let target = 1.0 / x;
    let f = |u: f64| (1.0 - u.powf(1.0 + r)) / (1.0 - u) - target;
    if f(1.0 - 1e-15) <= 0.0 {
        return None;
    }
    let u = root(0.0, 1.0 - 1e-15, f)?;
    Some(-tau_s * u.ln())
}

/// Convergence test for [`root`]: the bracket narrower than 1e-14 of its
/// scale, or an exact zero.
struct Tol {
    scale: f64,
}

impl roots::Convergency<f64> for Tol {
    fn is_root_found(&mut self, y: f64) -> bool {
        y == 0.0
    }
    fn is_converged(&mut self, a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-14 * self.scale
    }
    fn is_iteration_limit_reached(&mut self, iter: usize) -> bool {
        iter >= 200
    }
}

/// Brent's method (the roots crate) on a bracket `[lo, hi]` whose ends
/// have opposite signs.
pub fn root(lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> Option<f64> {
    let mut tol = Tol {
        scale: lo.abs().max(hi.abs()).max(1e-300),
    };
    roots::find_root_brent(lo, hi, f, &mut tol)
        .ok()
        .filter(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference() -> ActuatorConstants {
        ActuatorConstants {
            length_mm: 69.0,
            r_ohm: 3.8,
            k_n_per_mm: -0.28,
            c_t_n_per_c: 1.6e-2,
            c_th_ws_per_c: 2.99e-2,
            lambda_w_per_c: 2.31e-2,
            tau_cool_s: 2.99e-2 / 2.31e-2,
        }
    }

    #[test]
    fn eq2_reference_numbers() {
        let a = reference();
        let n = 0.7644;
        assert!((a.i_min_a(n) - 0.5389).abs() < 1e-4);
        let t = 2.0 * a.pull_from_ambient_s(n, 0.60).unwrap();
        assert!((t - 4.255).abs() < 2e-3, "{t}");
        assert!(a.pull_from_ambient_s(n, 0.53).is_none());
    }

    #[test]
    fn leftover_fixed_point_matches_closed_form() {
        let a = reference();
        let n = 0.7644;
        for i in [0.56, 0.60, 0.63, 0.70] {
            let (h1, h2) = steady_halves_s(&a, n, &a, n, i).unwrap();
            let closed = symmetric_leftover_half_s(a.x(n, i), a.tau_s(), a.tau_cool_s).unwrap();
            assert!((h1 - closed).abs() < 1e-9 * closed, "{i}: {h1} vs {closed}");
            assert!((h1 - h2).abs() < 1e-9 * closed);
        }
    }

    #[test]
    fn leftover_tends_to_eq2_for_instant_cooling() {
        let mut a = reference();
        a.tau_cool_s = 1e-6;
        let n = 0.7644;
        let eq2 = a.pull_from_ambient_s(n, 0.6).unwrap();
        let closed = symmetric_leftover_half_s(a.x(n, 0.6), a.tau_s(), a.tau_cool_s).unwrap();
        assert!((eq2 - closed).abs() < 1e-9, "{eq2} {closed}");
    }

    #[test]
    fn leftover_with_equal_constants_has_a_closed_form() {
        // r = 1: 1 + u = 1/x.
        let a = reference();
        let x = a.x(0.7644, 0.6);
        let u = 1.0 / x - 1.0;
        let expect = -a.tau_s() * u.ln();
        let got = symmetric_leftover_half_s(x, a.tau_s(), a.tau_cool_s).unwrap();
        assert!((got - expect).abs() < 1e-9);
        // No steady state when 1/x >= 2.
        assert!(symmetric_leftover_half_s(0.4, a.tau_s(), a.tau_cool_s).is_none());
    }
}
