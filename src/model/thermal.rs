//! First-order thermal actuator: `C_th dθ/dt = P(θ) − λ θ`, force
//! `F = c_T θ + k x`, resistance `R(θ) = R0 (1 + α θ)`. Closed forms for
//! one pull and for the steady state; a quadrature where the supply makes
//! the heating non-linear (a voltage source with α ≠ 0).

/// Constants of one actuator at its actual length.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ActuatorConstants {
    /// Length between anchors, mm.
    pub length_mm: f64,
    /// Resistance R0 at ambient, Ω.
    pub r_ohm: f64,
    /// Temperature coefficient α of the resistance, 1/°C (0: constant R).
    pub alpha_per_c: f64,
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

/// Joule power of one actuator as a function of its temperature rise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PowerLaw {
    /// `P = p0 + p1 θ`: a current source (`p0 = I² R0`, `p1 = I² R0 α`),
    /// or any supply when α = 0.
    Linear {
        /// Power at ambient, W.
        p0_w: f64,
        /// Rise of the power per °C, W/°C.
        p1_w_per_c: f64,
    },
    /// A voltage source behind a series resistance (internal plus
    /// contact): `P = V² R(θ) / (R_s + R(θ))²`.
    Divider {
        /// Source voltage, V.
        voltage_v: f64,
        /// Series resistance, Ω.
        series_ohm: f64,
    },
}

impl ActuatorConstants {
    /// Heating time constant τ = C_th / λ, s.
    #[must_use]
    pub fn tau_s(&self) -> f64 {
        self.c_th_ws_per_c / self.lambda_w_per_c
    }

    /// Resistance at temperature rise `theta_c`, Ω.
    #[must_use]
    pub fn r_at_ohm(&self, theta_c: f64) -> f64 {
        self.r_ohm * (1.0 + self.alpha_per_c * theta_c)
    }

    /// Temperature rise at which the thermal force equals `n_n`, °C.
    #[must_use]
    pub fn theta_for_c(&self, n_n: f64) -> f64 {
        n_n / self.c_t_n_per_c
    }

    /// Power law of a constant current `current_a` through this actuator.
    #[must_use]
    pub fn current_law(&self, current_a: f64) -> PowerLaw {
        let p0 = current_a * current_a * self.r_ohm;
        PowerLaw::Linear {
            p0_w: p0,
            p1_w_per_c: p0 * self.alpha_per_c,
        }
    }

    /// Joule power under `law` at temperature rise `theta_c`, W.
    #[must_use]
    pub fn power_w(&self, law: &PowerLaw, theta_c: f64) -> f64 {
        match *law {
            PowerLaw::Linear { p0_w, p1_w_per_c } => p0_w + p1_w_per_c * theta_c,
            PowerLaw::Divider {
                voltage_v,
                series_ohm,
            } => {
                let r = self.r_at_ohm(theta_c);
                voltage_v * voltage_v * r / ((series_ohm + r) * (series_ohm + r))
            }
        }
    }

    /// Heating rate dθ/dt under `law`, °C/s.
    #[must_use]
    pub fn heating_rate(&self, law: &PowerLaw, theta_c: f64) -> f64 {
        (self.power_w(law, theta_c) - self.lambda_w_per_c * theta_c) / self.c_th_ws_per_c
    }

    /// Threshold ratio x = λ N / (c_T I² R): the fraction of the steady
    /// temperature rise the pull needs at constant R. Oscillation needs
    /// x < 1.
    #[must_use]
    pub fn x(&self, n_n: f64, current_a: f64) -> f64 {
        self.lambda_w_per_c * n_n / (self.c_t_n_per_c * current_a * current_a * self.r_ohm)
    }

    /// Threshold current of a current source, A: Eq. 3,
    /// `sqrt(λ N / (c_T R0 (1 + α θ*)))` with θ* = N / c_T (α = 0 is the
    /// paper's form).
    #[must_use]
    pub fn i_min_a(&self, n_n: f64) -> f64 {
        let grow = 1.0 + self.alpha_per_c * self.theta_for_c(n_n);
        (self.lambda_w_per_c * n_n / (self.c_t_n_per_c * self.r_ohm * grow)).sqrt()
    }

    /// Time to heat from `from_c` to `to_c` under `law`, s; `None` when the
    /// heating stalls below `to_c` (the steady rise is lower).
    #[must_use]
    pub fn heat_time_s(&self, law: &PowerLaw, from_c: f64, to_c: f64) -> Option<f64> {
        if from_c >= to_c {
            return Some(0.0);
        }
        match *law {
            PowerLaw::Linear { p0_w, p1_w_per_c } => {
                let le = self.lambda_w_per_c - p1_w_per_c;
                if le.abs() <= 1e-12 * self.lambda_w_per_c {
                    return (p0_w > 0.0).then(|| self.c_th_ws_per_c * (to_c - from_c) / p0_w);
                }
                let inf = p0_w / le;
                if le > 0.0 && to_c >= inf {
                    return None;
                }
                let t = self.c_th_ws_per_c / le * ((inf - from_c) / (inf - to_c)).ln();
                (t.is_finite() && t >= 0.0).then_some(t)
            }
            PowerLaw::Divider { .. } => {
                // The rate must stay positive over the whole rise.
                let n = 64;
                let ok = (0..=n).all(|k| {
                    let th = from_c + (to_c - from_c) * k as f64 / n as f64;
                    self.heating_rate(law, th) > 0.0
                });
                if !ok {
                    return None;
                }
                let f = |th: f64| 1.0 / self.heating_rate(law, th);
                Some(simpson(&f, from_c, to_c, 1e-10, 40))
            }
        }
    }

    /// Pull time from ambient to the threshold N at constant current, s
    /// (half of Eq. 2 when α = 0); `None` when the current cannot reach it.
    #[must_use]
    pub fn pull_from_ambient_s(&self, n_n: f64, current_a: f64) -> Option<f64> {
        if !(n_n > 0.0 && current_a > 0.0) {
            return None;
        }
        self.heat_time_s(&self.current_law(current_a), 0.0, self.theta_for_c(n_n))
    }

    /// Steady pull time under `law` when the pull starts warm: the
    /// released actuator cooled for `cooled_s` with τ_c from the threshold
    /// temperature, s.
    #[must_use]
    pub fn pull_from_warm_s(&self, law: &PowerLaw, n_n: f64, cooled_s: f64) -> Option<f64> {
        let th = self.theta_for_c(n_n);
        if th.is_nan() || th <= 0.0 {
            return None;
        }
        self.heat_time_s(law, th * (-cooled_s / self.tau_cool_s).exp(), th)
    }

    /// Time for the released actuator's leftover thermal force to fall from
    /// the threshold to `fraction` of it, s: T_cool = τ_c ln(1/f).
    #[must_use]
    pub fn cool_time_s(&self, fraction: f64) -> f64 {
        self.tau_cool_s * (1.0 / fraction).ln()
    }
}

/// Adaptive Simpson quadrature of `f` on `[a, b]` to absolute tolerance
/// `eps`. Written here (20 lines) because the one integrand is smooth and
/// positive on a known interval; a quadrature crate would add a dependency
/// for this one call.
fn simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, eps: f64, depth: u32) -> f64 {
    /// One panel: its ends `[a, b]`, `f` at a, the middle and b, and its
    /// Simpson estimate.
    fn rec(
        f: &dyn Fn(f64) -> f64,
        ab: [f64; 2],
        fs: [f64; 3],
        whole: f64,
        eps: f64,
        depth: u32,
    ) -> f64 {
        let [a, b] = ab;
        let [fa, fm, fb] = fs;
        let m = 0.5 * (a + b);
        let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
        let (flm, frm) = (f(lm), f(rm));
        let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
        let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
        let d = left + right - whole;
        if depth == 0 || d.abs() <= 15.0 * eps {
            return left + right + d / 15.0;
        }
        rec(f, [a, m], [fa, flm, fm], left, eps / 2.0, depth - 1)
            + rec(f, [m, b], [fm, frm, fb], right, eps / 2.0, depth - 1)
    }
    let (fa, fb, fm) = (f(a), f(b), f(0.5 * (a + b)));
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    rec(f, [a, b], [fa, fm, fb], whole, eps, depth)
}

/// One half of the oscillator for the steady-state solver: the pulling
/// actuator, its power law with its contact closed, and its threshold N.
#[derive(Clone, Copy, Debug)]
pub struct Half<'a> {
    /// The pulling actuator.
    pub actuator: &'a ActuatorConstants,
    /// Its Joule power while its contact is closed.
    pub law: PowerLaw,
    /// Net force its pull must reach, N.
    pub n_n: f64,
}

/// Steady-state half-periods of two alternating actuators with leftover
/// heat: each pull starts where its cooling (the other half plus two snaps
/// of `snap_s`, both contacts open) left it.
///
/// For identical halves and no snap time this is the closed form of BRIEF
/// §2: `(1 − u^(1+r)) / (1 − u) = 1/x`, `u = e^(−T_half/τ)`, `r = τ/τ_c`.
/// In general the steady half-period of half `a` is the positive fixed
/// point of `T ↦ g_a(g_b(T))`, where `g` maps the other half's length to
/// this half's pull time. With no snap time `T = 0` is always a fixed point
/// (heat accumulation); the positive one is found by Brent's method
/// between a tiny time and the pull from ambient (the longest possible).
/// Returns `None` when no positive steady state exists.
#[must_use]
pub fn steady_halves_s(a: &Half, b: &Half, snap_s: f64) -> Option<(f64, f64)> {
    let from_ambient = |h: &Half| {
        h.actuator
            .heat_time_s(&h.law, 0.0, h.actuator.theta_for_c(h.n_n))
    };
    from_ambient(b)?;
    steady_halves_after_s(a, b, snap_s, from_ambient(a)?)
}

/// [`steady_halves_s`] when both pulls from ambient are known to exist and
/// `a`'s is `t_max` s (the verdict has them already: a sweep saves two
/// logarithms a point).
#[must_use]
pub fn steady_halves_after_s(a: &Half, b: &Half, snap_s: f64, t_max: f64) -> Option<(f64, f64)> {
    let (wa, wb) = (WarmPull::of(a), WarmPull::of(b));
    // This half's pull time after the other half's `other_s`.
    let g = |w: &WarmPull, other_s: f64| w.time_s(other_s + 2.0 * snap_s);
    let round = |t: f64| -> Option<f64> { g(&wa, g(&wb, t)?) };
    let h = |t: f64| round(t).map_or(f64::NAN, |r| r - t);
    let lo = t_max * 1e-9;
    let h_lo = h(lo);
    if h_lo.is_nan() || h_lo <= 0.0 {
        return None;
    }
    let h_hi = h(t_max);
    if h_hi >= 0.0 {
        // Fully cooled: each pull is a pull from ambient.
        return Some((t_max, g(&wb, t_max)?));
    }
    let ta = root_known(lo, h_lo, t_max, h_hi, h)?;
    let tb = g(&wb, ta)?;
    (ta > 1e-9 && tb > 1e-9).then_some((ta, tb))
}

/// [`ActuatorConstants::pull_from_warm_s`] of one half with what does not
/// depend on the cooling time worked out once: the steady search calls it
/// some twenty times a point, a million points a sweep. Each time is the
/// same operations in the same order as `pull_from_warm_s`, so the same
/// number to the bit (tested).
enum WarmPull<'a> {
    /// A linear law with a net loss: the pull from `from` is
    /// `k ln((inf − from) / (inf − th))`. When the steady rise `inf` is
    /// not above the threshold `th` the ratio is negative, infinite or
    /// below 1, and the time is refused as `pull_from_warm_s` refuses it.
    Linear {
        tau_cool_s: f64,
        th: f64,
        inf: f64,
        k: f64,
        d_to: f64,
    },
    /// Anything else: the general path.
    General(&'a Half<'a>),
}

impl<'a> WarmPull<'a> {
    fn of(h: &'a Half<'a>) -> WarmPull<'a> {
        let a = h.actuator;
        let th = a.theta_for_c(h.n_n);
        if let PowerLaw::Linear { p0_w, p1_w_per_c } = h.law {
            let le = a.lambda_w_per_c - p1_w_per_c;
            if th > 0.0 && le.abs() > 1e-12 * a.lambda_w_per_c {
                let inf = p0_w / le;
                return WarmPull::Linear {
                    tau_cool_s: a.tau_cool_s,
                    th,
                    inf,
                    k: a.c_th_ws_per_c / le,
                    d_to: inf - th,
                };
            }
        }
        WarmPull::General(h)
    }

    fn time_s(&self, cooled_s: f64) -> Option<f64> {
        match *self {
            WarmPull::Linear {
                tau_cool_s,
                th,
                inf,
                k,
                d_to,
            } => {
                let from = th * (-cooled_s / tau_cool_s).exp();
                if from >= th {
                    return Some(0.0);
                }
                let t = k * ((inf - from) / d_to).ln();
                (t.is_finite() && t >= 0.0).then_some(t)
            }
            WarmPull::General(h) => h.actuator.pull_from_warm_s(&h.law, h.n_n, cooled_s),
        }
    }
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

/// Brent's method on a bracket `[lo, hi]` whose ends have opposite
/// signs: the bracket narrower than 1e-14 of its scale, or an exact zero;
/// at most 200 steps.
pub fn root(lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> Option<f64> {
    root_known(lo, f(lo), hi, f(hi), f)
}

/// [`root`] when `f(lo) = f_lo` and `f(hi) = f_hi` are already known (the
/// caller tested the bracket): those are not evaluated again.
pub fn root_known(lo: f64, f_lo: f64, hi: f64, f_hi: f64, f: impl Fn(f64) -> f64) -> Option<f64> {
    brent(lo, f_lo, hi, f_hi, f, lo.abs().max(hi.abs()).max(1e-300)).filter(|x| x.is_finite())
}

/// The roots crate's `find_root_brent` (0.0.8), step for step and
/// operation for operation, so the same bits (tested against it), for
/// `f64` alone with the tolerance inline. Written out because the crate's
/// step evaluates the kept end of the bracket again every step (cutfold
/// answered those from a memo) and calls the tolerance through a trait
/// object; in a sweep, where half the time is this root, those were 14 %
/// of the sweep's instructions.
fn brent(
    lo: f64,
    f_lo: f64,
    hi: f64,
    f_hi: f64,
    f: impl Fn(f64) -> f64,
    scale: f64,
) -> Option<f64> {
    // The point with the larger |f| first.
    let arrange = |a: f64, ya: f64, b: f64, yb: f64| {
        if ya.abs() > yb.abs() {
            (a, ya, b, yb)
        } else {
            (b, yb, a, ya)
        }
    };
    let converged = |a: f64, b: f64| (a - b).abs() <= 1e-14 * scale;
    let (mut a, mut ya, mut b, mut yb) = arrange(lo, f_lo, hi, f_hi);
    if ya * yb > 0.0 {
        return None;
    }
    let (mut c, mut yc, mut d) = (a, ya, a);
    let mut flag = true;
    for _ in 0..200 {
        if ya == 0.0 {
            return Some(a);
        }
        if yb == 0.0 {
            return Some(b);
        }
        if converged(a, b) {
            // The crate answers with `c` (the end `b` held a step ago),
            // not `b`: kept, for the same bits.
            return Some(c);
        }
        // Inverse quadratic interpolation, or the secant.
        let mut s = if ya != yc && yb != yc {
            a * yb * yc / ((ya - yb) * (ya - yc))
                + b * ya * yc / ((yb - ya) * (yb - yc))
                + c * ya * yb / ((yc - ya) * (yc - yb))
        } else {
            b - yb * (b - a) / (yb - ya)
        };
        let cond1 = (s - b) * (s - (3.0 * a + b) / 4.0) > 0.0;
        let cond2 = flag && (s - b).abs() >= (b - c).abs() / 2.0;
        let cond3 = !flag && (s - b).abs() >= (c - d).abs() / 2.0;
        let cond4 = flag && converged(b, c);
        let cond5 = !flag && converged(c, d);
        if cond1 || cond2 || cond3 || cond4 || cond5 {
            s = (a + b) / 2.0;
            flag = true;
        } else {
            flag = false;
        }
        let ys = f(s);
        d = c;
        c = b;
        yc = yb;
        (a, ya, b, yb) = if ya * ys < 0.0 {
            arrange(a, ya, s, ys)
        } else {
            arrange(s, ys, b, yb)
        };
    }
    None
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
            alpha_per_c: 0.0,
            tau_cool_s: 2.99e-2 / 2.31e-2,
        }
    }

    /// The roots crate's Brent step with the tolerance cutfold used with
    /// it before writing the step out.
    fn crate_root(lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> Option<f64> {
        struct Tol(f64);
        impl roots::Convergency<f64> for Tol {
            fn is_root_found(&mut self, y: f64) -> bool {
                y == 0.0
            }
            fn is_converged(&mut self, a: f64, b: f64) -> bool {
                (a - b).abs() <= 1e-14 * self.0
            }
            fn is_iteration_limit_reached(&mut self, iter: usize) -> bool {
                iter >= 200
            }
        }
        let mut tol = Tol(lo.abs().max(hi.abs()).max(1e-300));
        roots::find_root_brent(lo, hi, f, &mut tol)
            .ok()
            .filter(|x| x.is_finite())
    }

    #[test]
    fn the_written_out_brent_step_gives_the_crate_s_bits() {
        let mut rng = fastrand::Rng::with_seed(13);
        let mut found = 0;
        for _ in 0..2000 {
            let r = rng.f64() * 2.0 - 0.5;
            let (lo, hi) = (-rng.f64(), 1.0 + rng.f64() * 3.0);
            let k = 1.0 + rng.f64() * 20.0;
            let fs: [&dyn Fn(f64) -> f64; 5] = [
                &|x| (x - r) * (x * x + 1.0),
                &|x| (x * k).cos() - x + r,
                &|x| (x - r).powi(3),
                &|x| if x < r { -1.0 } else { 2.0 },
                // As the model's: a pull after a cooling, and back.
                &|x| {
                    let g = |c: f64| k * ((3.0 - 2.0 * (-c / 7.0).exp()) / 1.5).ln();
                    g(g(x.abs()) + r) - x
                },
            ];
            for f in fs {
                let want = crate_root(lo, hi, f);
                let got = root(lo, hi, f);
                assert_eq!(
                    got.map(f64::to_bits),
                    want.map(f64::to_bits),
                    "[{lo}, {hi}], r {r}, k {k}: {got:?} against {want:?}"
                );
                found += usize::from(got.is_some());
            }
        }
        // Most brackets hold a root, so the steps themselves were compared.
        assert!(found > 6000, "{found} roots");
        // Ends of equal |f| (f(±1) = ±1) are taken in the crate's order:
        // the steps after depend on it.
        for _ in 0..2000 {
            let (r, q) = (rng.f64() * 1.8 - 0.9, rng.f64() * 3.0);
            let f = |x: f64| x * x * x + r * (x * x - 1.0) + q * (x.sin() - x * 1f64.sin());
            assert_eq!(
                root(-1.0, 1.0, f).map(f64::to_bits),
                crate_root(-1.0, 1.0, f).map(f64::to_bits),
                "r {r}, q {q}"
            );
        }
        // A root exactly at an end of the bracket is that end.
        let at_an_end = |lo: f64, hi: f64, f: &dyn Fn(f64) -> f64| {
            let want = crate_root(lo, hi, f);
            assert!(want.is_some());
            assert_eq!(root(lo, hi, f).map(f64::to_bits), want.map(f64::to_bits));
        };
        at_an_end(0.0, 1.0, &|x| x);
        at_an_end(0.0, 1.0, &|x| x - 1.0);
        at_an_end(-2.0, 0.0, &|x| x * x * x);
        // The model's own root, over the reference design's currents.
        let a = reference();
        let mut steady = 0;
        for i in 0..400 {
            let current_a = 0.5 + i as f64 * 0.0025;
            let law = a.current_law(current_a);
            let th = a.theta_for_c(1.0);
            let h = |t: f64| {
                let pull = |c: f64| a.pull_from_warm_s(&law, 1.0, c).unwrap_or(f64::NAN);
                pull(pull(t)) - t
            };
            let t_max = a.heat_time_s(&law, 0.0, th).unwrap_or(1.0);
            let (lo, hi) = (t_max * 1e-9, t_max);
            let got = root(lo, hi, h);
            assert_eq!(
                got.map(f64::to_bits),
                crate_root(lo, hi, h).map(f64::to_bits),
                "{current_a} A"
            );
            steady += usize::from(got.is_some());
        }
        // About a quarter of these currents (102) have a steady state to
        // find, so the model's steps themselves were compared.
        assert!(steady > 80, "{steady} steady states");
    }

    #[test]
    fn a_root_search_that_cannot_converge_stops_at_its_iteration_limit() {
        // A function undefined inside its bracket never narrows it: the
        // search gives up after its 200 iterations, with no root, instead
        // of hanging the build.
        let calls = std::cell::Cell::new(0_usize);
        let f = |x: f64| {
            calls.set(calls.get() + 1);
            match x {
                0.0 => -1.0,
                1.0 => 1.0,
                _ => f64::NAN,
            }
        };
        assert_eq!(root(0.0, 1.0, f), None);
        // At most one new evaluation per iteration (the bracket's kept end
        // is remembered), and the bracket's ends.
        assert!((1..=202).contains(&calls.get()), "{} calls", calls.get());
        // A step inside the bracket is found by halving, well within it.
        calls.set(0);
        let step = |x: f64| {
            calls.set(calls.get() + 1);
            if x < 0.3 {
                -1.0
            } else {
                1.0
            }
        };
        let x = root(0.0, 1.0, step).unwrap();
        assert!((x - 0.3).abs() < 1e-13, "{x}");
        assert!(calls.get() < 200, "{} calls", calls.get());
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
            let half = Half {
                actuator: &a,
                law: a.current_law(i),
                n_n: n,
            };
            let (h1, h2) = steady_halves_s(&half, &half, 0.0).unwrap();
            let closed = symmetric_leftover_half_s(a.x(n, i), a.tau_s(), a.tau_cool_s).unwrap();
            assert!((h1 - closed).abs() < 1e-9 * closed, "{i}: {h1} vs {closed}");
            assert!((h1 - h2).abs() < 1e-9 * closed);
        }
    }

    #[test]
    fn alpha_zero_is_eq2_and_alpha_matches_a_numeric_integral() {
        let mut a = reference();
        let n = 0.7644;
        let eq2 = -a.tau_s() * (1.0 - a.x(n, 0.6)).ln();
        assert!((a.pull_from_ambient_s(n, 0.6).unwrap() - eq2).abs() < 1e-12);
        a.alpha_per_c = 2e-3;
        let closed = a.pull_from_ambient_s(n, 0.6).unwrap();
        // Same ODE through the quadrature path: a voltage source with no
        // series resistance is V²/R, so integrate the current law directly.
        let law = a.current_law(0.6);
        let f = |th: f64| 1.0 / a.heating_rate(&law, th);
        let numeric = simpson(&f, 0.0, a.theta_for_c(n), 1e-12, 40);
        assert!((closed - numeric).abs() < 1e-8, "{closed} vs {numeric}");
        assert!(closed < eq2, "a rising R heats faster: {closed} vs {eq2}");
        // Threshold with α: the steady rise equals θ* exactly there.
        let i = a.i_min_a(n);
        assert!(a.pull_from_ambient_s(n, i * 1.0001).is_some());
        assert!(a.pull_from_ambient_s(n, i * 0.9999).is_none());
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

    #[test]
    fn the_quadrature_is_exact_for_a_quartic_and_meets_its_tolerance() {
        // Simpson's panels with the Richardson step are Boole's rule: exact
        // for a polynomial of degree 4, already at the first panel.
        let quartic = simpson(&|x: f64| x.powi(4), 0.0, 1.0, 1e-6, 40);
        assert!((quartic - 0.2).abs() < 1e-15, "{quartic}");
        // √x has no bounded derivative at 0: the panels halve there until
        // the tolerance holds over the whole interval.
        let root_x = simpson(&f64::sqrt, 0.0, 1.0, 1e-6, 40);
        assert!((root_x - 2.0 / 3.0).abs() < 1e-6, "{root_x}");
        let mirrored = simpson(&|x: f64| (1.0 - x).sqrt(), 0.0, 1.0, 1e-6, 40);
        assert!((mirrored - 2.0 / 3.0).abs() < 1e-6, "{mirrored}");
        // With no tolerance the depth stops it: 10 halvings near 0.
        let deep = simpson(&f64::sqrt, 0.0, 1.0, 0.0, 10);
        assert!((deep - 2.0 / 3.0).abs() < 1e-6, "{deep}");
    }

    /// Time to heat from `from` to `to` by the midpoint rule on dt = dθ /
    /// rate, 200 000 steps.
    fn midpoint_time_s(a: &ActuatorConstants, law: &PowerLaw, from: f64, to: f64) -> f64 {
        let n = 200_000;
        let h = (to - from) / f64::from(n);
        (0..n)
            .map(|k| h / a.heating_rate(law, from + (f64::from(k) + 0.5) * h))
            .sum()
    }

    #[test]
    fn a_voltage_source_heats_with_the_power_of_its_divider() {
        // 3 V behind 1.2 Ω into 3.8 Ω: 0.6 A, 1.368 W at constant R, the
        // same pull as a 0.6 A current source.
        let mut a = reference();
        let n = 0.7644;
        let law = PowerLaw::Divider {
            voltage_v: 3.0,
            series_ohm: 1.2,
        };
        assert!((a.power_w(&law, 0.0) - 1.368).abs() < 1e-12);
        let divider = a.heat_time_s(&law, 0.0, a.theta_for_c(n)).unwrap();
        let current = a.pull_from_ambient_s(n, 0.6).unwrap();
        assert!((divider - current).abs() < 1e-9, "{divider} vs {current}");
        // With α the current falls as R rises. The steady rise θs is where
        // the heating rate crosses zero.
        a.alpha_per_c = 2e-3;
        let (mut lo, mut hi) = (0.0, 200.0);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if a.heating_rate(&law, mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let steady = lo;
        assert!(steady > 50.0 && steady < 60.0, "{steady}");
        let t = a.heat_time_s(&law, 0.5 * steady, 0.999 * steady).unwrap();
        let m = midpoint_time_s(&a, &law, 0.5 * steady, 0.999 * steady);
        assert!((t - m).abs() < 1e-6 * m, "{t} vs {m}");
        // Just past the steady rise the pull never ends, from ambient or
        // from warm.
        assert_eq!(a.heat_time_s(&law, 0.0, 1.001 * steady), None);
        assert_eq!(a.heat_time_s(&law, 0.5 * steady, 1.001 * steady), None);
    }

    #[test]
    fn a_linear_law_at_and_past_the_loss_rate() {
        let a = reference();
        let lambda = a.lambda_w_per_c;
        // Joule heat rising exactly as fast as the loss: the temperature
        // rises linearly, C_th Δθ / P0.
        let even = PowerLaw::Linear {
            p0_w: 1.368,
            p1_w_per_c: lambda,
        };
        let t = a.heat_time_s(&even, 10.0, 40.0).unwrap();
        assert!((t - a.c_th_ws_per_c * 30.0 / 1.368).abs() < 1e-12, "{t}");
        // With no power at ambient it never starts.
        let none = PowerLaw::Linear {
            p0_w: 0.0,
            p1_w_per_c: lambda,
        };
        assert_eq!(a.heat_time_s(&none, 10.0, 40.0), None);
        // Rising twice as fast as the loss it runs away: no steady rise,
        // t = τ ln((P0/λ + to) / (P0/λ + from)).
        let runaway = PowerLaw::Linear {
            p0_w: 1.368,
            p1_w_per_c: 2.0 * lambda,
        };
        let t = a.heat_time_s(&runaway, 10.0, 40.0).unwrap();
        let q = 1.368 / lambda;
        let want = a.tau_s() * ((q + 40.0) / (q + 10.0)).ln();
        assert!((t - want).abs() < 1e-12, "{t} vs {want}");
        // No time to heat from a temperature to itself.
        assert_eq!(a.heat_time_s(&even, 40.0, 40.0), Some(0.0));
    }

    #[test]
    fn no_pull_is_timed_for_a_snap_that_needs_no_force() {
        let a = reference();
        let law = a.current_law(0.6);
        for n in [0.0, -0.1] {
            assert_eq!(a.pull_from_ambient_s(n, 0.6), None, "{n}");
            assert_eq!(a.pull_from_warm_s(&law, n, 1.0), None, "{n}");
        }
        assert_eq!(a.pull_from_ambient_s(0.7644, 0.0), None);
        // Cooling to e⁻² of the threshold force takes two τ_c.
        let two = a.cool_time_s((-2.0_f64).exp());
        assert!((two - 2.0 * a.tau_cool_s).abs() < 1e-12, "{two}");
        assert_eq!(a.cool_time_s(1.0), 0.0);
    }

    #[test]
    fn with_snap_time_each_pull_starts_from_the_cooling_of_a_half_and_two_snaps() {
        // Identical halves: heating from θ0 = θ* e^(−(T + 2s)/τ_c) to θ*
        // takes T = τ ln((1/x − θ0/θ*) / (1/x − 1)).
        let a = reference();
        let (n, i, s) = (0.7644, 0.6, 0.05);
        let half = Half {
            actuator: &a,
            law: a.current_law(i),
            n_n: n,
        };
        let (t1, t2) = steady_halves_s(&half, &half, s).unwrap();
        let inv_x = 1.0 / a.x(n, i);
        let start = (-(t1 + 2.0 * s) / a.tau_cool_s).exp();
        let want = a.tau_s() * ((inv_x - start) / (inv_x - 1.0)).ln();
        assert!((t1 - want).abs() < 1e-9, "{t1} vs {want}");
        assert!((t1 - t2).abs() < 1e-9);
        let plain = steady_halves_s(&half, &half, 0.0).unwrap().0;
        assert!(t1 > plain + 1e-3, "more cooling, longer pull: {t1} {plain}");
        // Cooling a million times faster: every pull starts at ambient.
        let mut fast = a;
        fast.tau_cool_s = 1e-6;
        let half = Half {
            actuator: &fast,
            law: fast.current_law(i),
            n_n: n,
        };
        let eq2 = fast.pull_from_ambient_s(n, i).unwrap();
        assert_eq!(steady_halves_s(&half, &half, 0.0), Some((eq2, eq2)));
    }

    #[test]
    fn the_closed_form_has_no_steady_state_at_or_past_the_threshold() {
        let a = reference();
        for x in [0.0, 1.0, 1.5] {
            assert_eq!(
                symmetric_leftover_half_s(x, a.tau_s(), a.tau_cool_s),
                None,
                "{x}"
            );
        }
    }

    #[test]
    fn the_quadrature_samples_only_what_its_tolerance_and_depth_need() {
        let calls = std::cell::Cell::new(0_usize);
        // A cubic is exact on the first panel: its ends, middle and the
        // two quarter points (on [1, 3], where neither end is 0 nor the
        // middle's value 1, so a wrong first estimate would split it).
        let cubic = |x: f64| {
            calls.set(calls.get() + 1);
            x * x * x
        };
        assert!((simpson(&cubic, 1.0, 3.0, 1e-9, 40) - 20.0).abs() < 1e-12);
        assert_eq!(calls.get(), 5);
        // With no tolerance, depth 10 halves every panel ten times: the
        // 4097 points of 4096 equal panels.
        calls.set(0);
        let root_x = |x: f64| {
            calls.set(calls.get() + 1);
            x.sqrt()
        };
        let deep = simpson(&root_x, 0.0, 1.0, 0.0, 10);
        assert!((deep - 2.0 / 3.0).abs() < 1e-6, "{deep}");
        assert_eq!(calls.get(), 4097);
    }

    #[test]
    fn the_prepared_warm_pull_is_the_warm_pull_to_the_bit() {
        // The steady search's prepared pull against pull_from_warm_s over
        // currents below and above the threshold, a heating rate that
        // grows with temperature (α > 0, up to runaway), α giving no net
        // loss at all, a zero and a negative force, and cooling times
        // from none to long enough that nothing is left.
        let base = reference();
        let mut checked = 0;
        for alpha in [0.0, 2e-3, 5e-3] {
            for i in [0.3, 0.56, 0.6, 0.63, 1.2, 3.0] {
                for n in [-0.1, 0.0, 0.3, 0.7644, 2.0] {
                    let mut a = base;
                    a.alpha_per_c = alpha;
                    let law = a.current_law(i);
                    let half = Half {
                        actuator: &a,
                        law,
                        n_n: n,
                    };
                    let w = WarmPull::of(&half);
                    for cooled in [0.0, 1e-17, 1e-3, 0.5, 1.3, 4.0, 60.0, 1e4] {
                        assert_eq!(
                            w.time_s(cooled).map(f64::to_bits),
                            a.pull_from_warm_s(&law, n, cooled).map(f64::to_bits),
                            "α {alpha} I {i} N {n} cooled {cooled}"
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert_eq!(checked, 3 * 6 * 5 * 8);
        // No net loss (λ = α P0): the general path, here too.
        let mut a = base;
        let i = 0.6;
        a.alpha_per_c = a.lambda_w_per_c / (i * i * a.r_ohm);
        let law = a.current_law(i);
        let half = Half {
            actuator: &a,
            law,
            n_n: 0.7644,
        };
        assert!(matches!(WarmPull::of(&half), WarmPull::General(_)));
        assert_eq!(
            WarmPull::of(&half).time_s(1.0),
            a.pull_from_warm_s(&law, 0.7644, 1.0)
        );
    }

    #[test]
    fn just_above_the_threshold_the_long_steady_halves_are_still_found() {
        // At 0.5391 A, 0.03 % above the 0.5389 A threshold, a pull from
        // ambient takes 9.38 s; the steady halves are a little shorter,
        // and the search finds them as it finds short ones.
        let a = reference();
        let (n, i) = (0.7644, 0.5391);
        let half = Half {
            actuator: &a,
            law: a.current_law(i),
            n_n: n,
        };
        let t_max = a.pull_from_ambient_s(n, i).unwrap();
        let (t1, t2) = steady_halves_s(&half, &half, 0.0).unwrap();
        assert_eq!(t1, t2);
        assert!(t1 > 0.5 * t_max && t1 < t_max, "{t1} of {t_max}");
        // The fixed point: a pull after the other's half is that half.
        let again = a.pull_from_warm_s(&half.law, n, t1).unwrap();
        assert!((again - t1).abs() < 1e-12 * t1, "{again} vs {t1}");
    }
}
