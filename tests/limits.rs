//! One limits model: `period` (the closed forms) and `simulate` (the time
//! integration) agree on the verdict, the reason and the period, and the
//! paper's window and measured periods come out of the default model.

mod common;
use common::reference;
use cutfold::model::simulate::simulate;
use cutfold::model::Reason;

#[test]
fn period_and_simulate_agree_from_0_50_to_0_80_a() {
    let mut seen = Vec::new();
    for step in 0..=30 {
        let i = 0.50 + 0.01 * step as f64;
        let b = reference(&[&format!("supply.current_a={i:.2}")]);
        let p = &b.prediction;
        let duration = p.t_osc_eq2_s.map_or(60.0, |t| (15.0 * t).max(60.0));
        let sim = simulate(&b.inputs, duration, 0.05);
        assert_eq!(
            p.limit, sim.reason,
            "{i:.2} A: period says {:?}, simulate says {:?}",
            p.limit, sim.reason
        );
        assert_eq!(p.oscillates, sim.oscillates, "{i:.2} A");
        if p.oscillates {
            let (t, s) = (p.t_osc_s.unwrap(), sim.steady_period_s.unwrap());
            assert!((s - t).abs() < 0.01 * t, "{i:.2} A: {t} vs {s}");
        }
        seen.push((i, p.limit));
    }
    // The verdicts a user would see: below threshold, runs, stalls.
    let code = |i: f64| {
        seen.iter()
            .find(|(x, _)| (x - i).abs() < 1e-9)
            .and_then(|s| s.1)
    };
    assert_eq!(code(0.53), Some(Reason::BelowThreshold));
    assert_eq!(code(0.54), None);
    assert_eq!(code(0.63), None);
    assert_eq!(code(0.64), None);
    assert_eq!(code(0.65), Some(Reason::Stall));
    assert_eq!(code(0.80), Some(Reason::Stall));
}

#[test]
fn the_window_is_the_papers() {
    let b = reference(&[]);
    let (lo, hi) = b.prediction.window_a.unwrap();
    let hi = hi.unwrap();
    assert!((lo - 0.54).abs() <= 0.01, "{lo}");
    assert!((hi - 0.63).abs() <= 0.02, "{hi}");
    assert!((hi - 0.643).abs() < 1e-3, "{hi}");
    // Zero-slack geometry alone would never re-close a contact: the slack
    // h + |w_snap| = 3.01 mm needs 0.843 N of leftover force, more than N.
    let st = b.prediction.stall.as_ref().unwrap();
    assert!((st.geometric_slack_mm - 3.01).abs() < 1e-9);
    assert!((st.geometric_reset_force_n - 0.28 * 3.01).abs() < 1e-9);
    assert!(st.geometric_reset_force_n > b.inputs.halves[0].n_n);
    // The reset fraction is calibrated on the constants fitted to the two
    // measured periods: they stall at 0.635 A.
    let fitted = reference(&[
        "environment.preset=custom",
        "environment.c_th_ws_per_c=2.876866e-2",
        "environment.lambda_w_per_c=2.254099e-2",
    ]);
    let hi = fitted.prediction.window_a.unwrap().1.unwrap();
    assert!((hi - 0.635).abs() < 5e-4, "{hi}");
}

#[test]
fn the_default_model_has_the_measured_ratio() {
    let t = |i: f64| {
        reference(&[&format!("supply.current_a={i}")])
            .prediction
            .t_osc_s
            .unwrap()
    };
    let ratio = t(0.60) / t(0.63);
    assert!((ratio / 1.248 - 1.0).abs() < 0.03, "{ratio}");
    // The paper's cooling-as-fast-as-heating misses it.
    let r1 = |i: f64| {
        reference(&[
            &format!("supply.current_a={i}"),
            "environment.cooling_ratio=1",
            "model.cooling_fraction=0.5",
        ])
        .prediction
        .t_osc_s
        .unwrap()
    };
    assert!(r1(0.60) / r1(0.63) > 1.4);
}

#[test]
fn alpha_zero_gives_eq2_exactly() {
    let b = reference(&["actuator.alpha_per_c=0", "model.heat=eq2"]);
    let a = &b.inputs.actuators[0];
    let n = b.inputs.halves[0].n_n;
    let x = a.lambda_w_per_c * n / (a.c_t_n_per_c * 0.36 * a.r_ohm);
    let eq2 = -2.0 * a.c_th_ws_per_c / a.lambda_w_per_c * (1.0 - x).ln();
    let t = b.prediction.t_osc_s.unwrap();
    assert!((t - eq2).abs() < 1e-9, "{t} vs {eq2}");
    let i_min = (a.lambda_w_per_c * n / (a.c_t_n_per_c * a.r_ohm)).sqrt();
    assert!((b.prediction.i_min_a.unwrap() - i_min).abs() < 1e-12);
    // With the default heat model the report's Eq. 2 period is the same.
    let d = reference(&["actuator.alpha_per_c=0"]).prediction;
    assert!((d.t_osc_eq2_s.unwrap() - eq2).abs() < 1e-9);
    // A resistance that rises with temperature heats faster.
    let hot = reference(&["actuator.alpha_per_c=0.002", "model.heat=eq2"]);
    assert!(hot.prediction.t_osc_s.unwrap() < t - 0.05);
}

#[test]
fn a_voltage_source_matches_the_current_it_drives() {
    // 0.6 A through 3.8 Ω plus 1 Ω internal and 0.2 Ω contact: 3.0 V.
    let v = reference(&[
        "supply.voltage_v=3.0",
        "supply.internal_ohm=1.0",
        "supply.contact_ohm=0.2",
    ]);
    let c = reference(&[]);
    let (tv, tc) = (v.prediction.t_osc_s.unwrap(), c.prediction.t_osc_s.unwrap());
    assert!((tv - tc).abs() < 1e-9, "{tv} vs {tc}");
    let w = &c.prediction.power_w[0];
    assert!((w.at_ambient_w - 0.36 * 3.8).abs() < 1e-12);
    // With α the battery's current falls as R rises: slower than a current
    // source with the same α, and the simulation integrates the same law.
    let vb = reference(&[
        "supply.voltage_v=3.0",
        "supply.internal_ohm=1.0",
        "supply.contact_ohm=0.2",
        "actuator.alpha_per_c=0.002",
    ]);
    let cb = reference(&["actuator.alpha_per_c=0.002"]);
    let (tv, tc) = (
        vb.prediction.t_osc_s.unwrap(),
        cb.prediction.t_osc_s.unwrap(),
    );
    assert!(tv > tc, "{tv} vs {tc}");
    let sim = simulate(&vb.inputs, 60.0, 0.05);
    let s = sim.steady_period_s.unwrap();
    assert!((s - tv).abs() < 0.01 * tv, "{s} vs {tv}");
}

#[test]
fn a_single_switch_reports_a_delay_not_a_period() {
    let b = common::template("templates/switch.toml", &[]);
    let p = &b.prediction;
    assert!(!p.oscillates);
    assert!(p.t_osc_s.is_none());
    let d = p.delay_s.unwrap();
    assert!(d > 1.0 && d < 5.0, "{d}");
    let sim = simulate(&b.inputs, 30.0, 0.05);
    assert!((sim.first_snap_s.unwrap() - d).abs() < 1e-3);
    let json = cutfold::export::json::report(&b);
    assert_eq!(json["period"]["oscillates"], false);
    assert!(json["period"]["delay_s"].as_f64().is_some());
    assert!(!b.sheet.labels.iter().any(|l| l.text.contains("switch 2")));
}

#[test]
fn below_the_threshold_there_is_no_stall_wording() {
    let p = reference(&["supply.current_a=0.50"]).prediction;
    assert_eq!(p.limit, Some(Reason::BelowThreshold));
    assert!(
        p.reasons.iter().all(|r| !r.contains("stall")),
        "{:?}",
        p.reasons
    );
    assert!(p.warnings.iter().all(|r| !r.contains("stall")));
}

#[test]
fn every_template_reports_a_band_and_ranked_sensitivities() {
    for t in common::templates() {
        let b = common::template(&t, &[]);
        let json = cutfold::export::json::report(&b);
        let band = &json["tolerance"]["t_osc_band_s"];
        let (lo, hi) = (band[0].as_f64().unwrap(), band[1].as_f64().unwrap());
        let nominal = b.prediction.t_osc_s.or(b.prediction.delay_s).unwrap();
        assert!(lo < nominal && nominal < hi, "{t}: {lo} {nominal} {hi}");
        let s = json["tolerance"]["sensitivities"].as_array().unwrap();
        assert!(s.len() >= 8, "{t}");
        let mags: Vec<f64> = s
            .iter()
            .map(|x| x["d_ln_t_d_ln_x"].as_f64().unwrap().abs())
            .collect();
        assert!(mags.windows(2).all(|w| w[0] >= w[1]), "{t}: {mags:?}");
        let text = format!("{lo:.2}-{hi:.2} s");
        assert!(
            b.sheet.labels.iter().any(|l| l.text.contains(&text)),
            "{t}: no band {text} on the sheet"
        );
    }
}

#[test]
fn sensitivities_a_user_can_check() {
    let b = reference(&[]);
    let s = |name: &str| {
        b.tolerance
            .sensitivities
            .iter()
            .find(|x| x.input == name)
            .unwrap()
            .d_ln_t_d_ln_x
    };
    // T is proportional to τ = C_th/λ at a fixed threshold ratio.
    assert!((s("environment.c_th_ws_per_c") - 1.0).abs() < 1e-6);
    // R and c_T enter only as their product.
    let (r, ct) = (
        s("actuator.resistance_ohm"),
        s("actuator.thermal_force_n_per_c"),
    );
    assert!((r - ct).abs() < 1e-6 && r < -1.0, "{r} {ct}");
    // The beam's precompression (0.28 mm of 40 mm) dominates.
    assert_eq!(b.tolerance.sensitivities[0].input, "clamp span");
}

#[test]
fn the_band_is_deterministic_for_a_seed() {
    let a = reference(&[]).tolerance;
    let b = reference(&[]).tolerance;
    assert_eq!(a.t_osc_band_s, b.t_osc_band_s);
    let c = reference(&["tolerance.seed=7"]).tolerance;
    assert_ne!(a.t_osc_band_s, c.t_osc_band_s);
    // Tighter folds: more samples run and the band narrows.
    let tight = reference(&["tolerance.fold_deg=0.2"]).tolerance;
    assert!(tight.running_fraction > a.running_fraction + 0.3);
    let w = |x: &cutfold::model::tolerance::Analysis| {
        let [lo, hi] = x.t_osc_band_s.unwrap();
        hi - lo
    };
    assert!(w(&tight) < w(&a));
    let e = cutfold::input::load(
        &cutfold::input::Source::reference(),
        &["tolerance.cut_mm=-1".to_string()],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("tolerance.cut_mm"), "{e}");
}

#[test]
fn sweep_and_solve_use_the_same_limits() {
    use cutfold::input::Source;
    use cutfold::study::{sweep, Study, Vary};
    let st = Study::new(Source::reference(), Vec::new(), Vec::new()).unwrap();
    let vary = [Vary::parse("supply.current_a=0.50:0.80:0.01").unwrap()];
    let rows = sweep(&st, &vary, &|_| {}).unwrap();
    assert_eq!(rows.len(), 31);
    for r in &rows {
        let i = r.values[0];
        let p = reference(&[&format!("supply.current_a={i}")]).prediction;
        assert_eq!(r.limit, p.limit.map(Reason::code), "{i} A");
        assert_eq!(r.t_osc_s, p.t_osc_s, "{i} A");
    }
    // No current past the stall reaches a period shorter than the window's.
    let sol = st.solve("supply.current_a", 3.0, 0.55, 0.80, 400).unwrap();
    assert!(sol.values.is_empty(), "{:?}", sol.values);
    let sol = st.solve("supply.current_a", 4.0, 0.55, 0.80, 400).unwrap();
    assert_eq!(sol.values.len(), 1);
    assert!(
        sol.values[0] > 0.6 && sol.values[0] < 0.643,
        "{:?}",
        sol.values
    );
}

/// Every number of every part of the templates, pushed to an extreme, is
/// either built and checked or refused with a message: never a panic in
/// the build, the design-rule check, the mechanics or the collision check.
/// (Found the base outline a long tongue turned inside out.)
#[test]
fn every_part_number_at_an_extreme_is_built_or_refused_never_a_panic() {
    let profile = cutfold::fab::Profile::built_in("laser").unwrap();
    let mut panics = Vec::new();
    for (t, _) in cutfold::input::include::BUILT_IN {
        let src = cutfold::input::Source::built_in(t).unwrap();
        let design = cutfold::input::load(&src, &[]).unwrap();
        let built = cutfold::build::build(&design).unwrap();
        for (part, params) in &built.parts {
            // Included parts are the oscillator's: covered by it.
            if part.contains('.') {
                continue;
            }
            let Some(fields) = params.as_object() else {
                continue;
            };
            for (field, value) in fields {
                if !value.is_number() {
                    continue;
                }
                for v in ["1e12", "-1e12", "0", "1e-9"] {
                    let set = vec![format!("parts.{part}.{field}={v}")];
                    let run = std::panic::catch_unwind(|| {
                        let Ok(d) = cutfold::input::load(&src, &set) else {
                            return;
                        };
                        if let Ok(b) = cutfold::build::build(&d) {
                            let _ = cutfold::fab::drc::check_all(&b.sheet, &profile, None);
                        }
                    });
                    if run.is_err() {
                        panics.push(format!("{t}: {}", set[0]));
                    }
                }
            }
        }
    }
    assert!(panics.is_empty(), "panicked on: {panics:#?}");
}

#[test]
fn below_the_threshold_the_reason_gives_the_steady_force_it_reaches() {
    // At 0.50 A the actuator settles where its Joule heat, rising with R,
    // equals its loss: θ = I²R / (λ − I²Rα), a force c_T·θ short of N.
    let b = reference(&["supply.current_a=0.50", "actuator.alpha_per_c=0.002"]);
    let a = &b.inputs.actuators[0];
    let p0_w = 0.25 * a.r_ohm;
    let theta_c = p0_w / (a.lambda_w_per_c - p0_w * a.alpha_per_c);
    assert!(
        (theta_c - 0.95 / (0.0231 - 0.0019)).abs() < 1e-9,
        "{theta_c}"
    );
    let steady_n = a.c_t_n_per_c * theta_c;
    assert!(steady_n < b.inputs.halves[0].n_n, "{steady_n}");
    let r = &b.prediction.reasons;
    assert_eq!(r.len(), 2, "one reason per switch: {r:?}");
    let words = format!("steady thermal force {steady_n:.3} N never reaches the N = ");
    assert!(
        r[0].starts_with("switch 1: supply current 0.500 A"),
        "{r:?}"
    );
    assert!(r[0].contains(&words), "{words} in {r:?}");
}

#[test]
fn the_stall_reason_gives_the_leftover_and_reset_forces_and_the_stall_current() {
    let b = reference(&["supply.current_a=0.80"]);
    let p = &b.prediction;
    let s = p.stall.as_ref().unwrap();
    // The reset force is the calibrated fraction of the net force N.
    let n = b.inputs.halves[0].n_n.max(b.inputs.halves[1].n_n);
    assert!((s.reset_force_n - 0.0278 * n).abs() < 1e-12, "{s:?}");
    assert!(s.leftover_force_n > s.reset_force_n && s.margin_n < 0.0);
    assert_eq!(p.reasons.len(), 1, "{:?}", p.reasons);
    let r = &p.reasons[0];
    let want = format!(
        "at 0.800 A the released actuator still pulls {:.4} N as the other snaps (its contact re-closes above {:.4} N)",
        s.leftover_force_n, s.reset_force_n
    );
    assert!(r.starts_with(&want), "{r}");
    assert!(r.ends_with("(stall above 0.643 A)"), "{r}");
}

#[test]
fn a_snap_that_needs_no_force_says_which_switch() {
    // A snap 1.68 mm below the rest apex: the film's pull over that
    // travel (−0.28 N/mm × −1.68 mm = 0.47 N) already exceeds the 0.42 N
    // snap force, so nothing is left for the thermal force to add.
    let b = reference(&["beam.w_snap_mm=-3.8"]);
    let p = &b.prediction;
    assert_eq!(p.limit, Some(Reason::NoForce));
    assert!(p.i_min_a.is_none() && p.window_a.is_none());
    assert_eq!(p.reasons.len(), 2, "{:?}", p.reasons);
    let n = b.inputs.halves[0].n_n;
    assert!((n - (0.42 - 0.28 * 1.68)).abs() < 1e-12, "{n}");
    assert_eq!(
        p.reasons[0],
        format!("switch 1: the snap needs no actuator force (N = {n:.4} N); check the beam values")
    );
}

#[test]
fn eq2_warns_with_the_cooling_time_constant_and_the_steady_period() {
    let b = reference(&["model.heat=eq2"]);
    let p = &b.prediction;
    let tau_c = b.inputs.actuators[0].tau_cool_s;
    // C_th / λ divided by the cooling ratio 3.
    assert!((tau_c - 2.99e-2 / 2.31e-2 / 3.0).abs() < 1e-12, "{tau_c}");
    let want = format!(
        "Eq. 2 assumes each pull starts at ambient; with the released actuator cooling at τ_c = {tau_c:.3} s the steady period is {:.3} s",
        p.t_osc_leftover_s.unwrap()
    );
    assert_eq!(p.warnings, vec![want]);
    // The default (leftover) model, a design that does not run, and a
    // single switch have nothing to warn about.
    assert!(reference(&[]).prediction.warnings.is_empty());
    let stalled = reference(&["model.heat=eq2", "supply.current_a=0.80"]);
    assert!(stalled.prediction.warnings.is_empty());
    let one = common::template("templates/switch.toml", &["model.heat=eq2"]);
    assert!(one.prediction.warnings.is_empty());
}

#[test]
fn each_half_period_outlasts_the_cooling_time_at_the_reset_fraction() {
    // T_cool: from the threshold down to f·N at τ_c, τ_c·ln(1/f).
    let b = reference(&[]);
    let p = &b.prediction;
    let tau_c = 2.99e-2 / 2.31e-2 / 3.0;
    let t_cool = tau_c * (1.0_f64 / 0.0278).ln();
    assert!((p.t_cool_s - t_cool).abs() < 1e-9, "{}", p.t_cool_s);
    let [h1, h2] = p.half_periods_s.unwrap();
    assert!(h1 > p.t_cool_s && h2 > p.t_cool_s, "{h1} {h2}");
    // Alike actuators pull for equal halves; an oscillator has a period,
    // not a delay.
    assert!((p.duty_cycle.unwrap() - 0.5).abs() < 1e-12);
    assert_eq!(p.delay_s, None);
    assert!(p.works());
    let stalled = reference(&["supply.current_a=0.80"]).prediction;
    assert_eq!((stalled.delay_s, stalled.t_osc_s), (None, None));
    assert!(!stalled.works());
}

#[test]
fn each_snap_adds_its_duration_to_the_period() {
    let s = 0.05;
    let snap = format!("model.snap_duration_s={s}");
    let b = reference(&[&snap, "model.heat=eq2"]);
    let p = &b.prediction;
    let plain = reference(&["model.heat=eq2"]).prediction;
    // Pulls from ambient do not depend on the snap: two snaps per period.
    let t = p.t_osc_s.unwrap();
    assert!((t - plain.t_osc_s.unwrap() - 2.0 * s).abs() < 1e-12, "{t}");
    // Leftover heat: the two steady halves and two snaps.
    let l = reference(&[&snap]).prediction;
    let [h1, h2] = l.half_periods_s.unwrap();
    assert!((l.t_osc_s.unwrap() - (h1 + h2 + 2.0 * s)).abs() < 1e-12);
    // A single switch snaps once, after its pull.
    let one = common::template("templates/switch.toml", &[&snap]);
    let plain_one = common::template("templates/switch.toml", &[]);
    let d = one.prediction.delay_s.unwrap() - plain_one.prediction.delay_s.unwrap();
    assert!((d - s).abs() < 1e-12, "{d}");
}

#[test]
fn a_sweep_writes_each_verdict_as_its_code() {
    use cutfold::input::Source;
    use cutfold::study::{sweep, Study, Vary};
    let st = Study::new(Source::reference(), Vec::new(), Vec::new()).unwrap();
    let vary = [Vary::parse("supply.current_a=0.50:0.80:0.10").unwrap()];
    let rows = sweep(&st, &vary, &|_| {}).unwrap();
    let codes: Vec<Option<&str>> = rows.iter().map(|r| r.limit).collect();
    let (bt, stall) = (Some("below-threshold"), Some("stall"));
    assert_eq!(codes, [bt, None, stall, stall]);
    // The codes of the two verdicts that need no heating.
    assert_eq!(Reason::NotBistable.code(), "not-bistable");
    assert_eq!(Reason::NoForce.code(), "no-force");
}

#[test]
fn with_both_contacts_closed_the_current_splits_by_the_branch_resistances() {
    use cutfold::model::limits::powers_both_w;
    // Actuator 2 is 50 °C warmer: 3.8 Ω × (1 + 0.002 × 50) = 4.18 Ω, each
    // in series with a 0.2 Ω contact. A current source's 0.6 A divides
    // 4.38 : 4.0 between the branches.
    let sets = ["actuator.alpha_per_c=0.002", "supply.contact_ohm=0.2"];
    let b = reference(&sets);
    let [p1, p2] = powers_both_w(&b.inputs, [0.0, 50.0]);
    assert!((p1 - 0.373_719_949_191_449_1).abs() < 1e-12, "{p1}");
    assert!((p2 - 0.342_855_189_933_983_06).abs() < 1e-12, "{p2}");
    // A 3 V source behind 1 Ω drives 0.97066 A into the two branches in
    // parallel (2.0907 Ω).
    let v = reference(
        &[
            &sets[..],
            &["supply.voltage_v=3.0", "supply.internal_ohm=1.0"],
        ]
        .concat(),
    );
    let [p1, p2] = powers_both_w(&v.inputs, [0.0, 50.0]);
    assert!((p1 - 0.978_080_946_914_923_4).abs() < 1e-12, "{p1}");
    assert!((p2 - 0.897_303_260_237_623_2).abs() < 1e-12, "{p2}");
}

#[test]
fn the_reset_margin_is_the_smaller_of_the_two_halves() {
    // The released actuator o cools from its threshold force N_o for the
    // other's pull and one snap: N_o e^(−(T_k + s)/τ_c); its contact stays
    // open while that is below f·N_o. Asymmetric halves, each way round.
    let s = 0.05;
    let snap = format!("model.snap_duration_s={s}");
    let mut first_smaller = Vec::new();
    for second in ["60", "80"] {
        let len = format!("actuator.second_length_mm={second}");
        let b = reference(&[&snap, &len]);
        let p = &b.prediction;
        assert_eq!(p.limit, None, "{second} mm");
        let [t1, t2] = p.half_periods_s.unwrap();
        let left = |o: usize, t: f64| {
            let a = &b.inputs.actuators[o];
            b.inputs.halves[o].n_n * (-(t + s) / a.tau_cool_s).exp()
        };
        let (l1, l2) = (left(0, t2), left(1, t1));
        let f = b.inputs.cooling_fraction;
        let m1 = f * b.inputs.halves[0].n_n - l1;
        let m2 = f * b.inputs.halves[1].n_n - l2;
        assert!((m1 - m2).abs() > 1e-6, "{second} mm: {m1} {m2}");
        let st = p.stall.as_ref().unwrap();
        assert!((st.margin_n - m1.min(m2)).abs() < 1e-12, "{st:?}");
        assert!((st.leftover_force_n - l1.max(l2)).abs() < 1e-12, "{st:?}");
        assert!(st.margin_n > 0.0 && st.i_stall_a.unwrap() > 0.6);
        first_smaller.push(m1 < m2);
    }
    assert_eq!(first_smaller, [false, true], "each half the smaller once");
}

#[test]
fn a_design_that_stalls_at_its_threshold_has_an_empty_window() {
    // Cooling a hundred times slower than heating: just above the
    // threshold the released actuator still pulls most of N when the other
    // snaps, so the window closes where it opens.
    let b = reference(&["environment.cooling_ratio=0.01"]);
    let p = &b.prediction;
    let (lo, hi) = p.window_a.unwrap();
    let hi = hi.unwrap();
    assert!((lo - p.i_min_a.unwrap()).abs() < 1e-15, "{lo}");
    assert!(hi > lo && hi < lo * (1.0 + 1e-6), "{lo} {hi}");
    assert_eq!(p.limit, Some(Reason::Stall));
    let just_above = reference(&[
        "environment.cooling_ratio=0.01",
        &format!("supply.current_a={}", lo * 1.001),
    ]);
    assert_eq!(just_above.prediction.limit, Some(Reason::Stall));
}

#[test]
fn a_resistance_that_vanishes_below_the_threshold_leaves_no_window() {
    // R = R0 (1 + α θ) with α = −0.005 /°C falls to nothing at 200 °C,
    // while a 1 mN/°C actuator needs θ* = N / c_T = 764 °C to pull: no
    // current reaches the threshold.
    let b = reference(&[
        "actuator.alpha_per_c=-0.005",
        "actuator.thermal_force_n_per_c=1e-3",
    ]);
    let p = &b.prediction;
    let theta = b.inputs.halves[0].n_n / b.inputs.actuators[0].c_t_n_per_c;
    assert!((theta - 764.4).abs() < 0.1, "{theta}");
    assert_eq!(p.limit, Some(Reason::BelowThreshold));
    assert_eq!((p.i_min_a, p.window_a), (None, None));
}

#[test]
fn when_heat_accumulates_the_released_actuator_never_cools_below_n() {
    // At 1.2 A the threshold ratio x = (0.5389 / 1.2)² = 0.20 is below
    // 1 / (1 + τ/τ_c) = 1/4: no steady state, the leftover force is N.
    let b = reference(&["supply.current_a=1.2"]);
    let p = &b.prediction;
    assert_eq!(p.limit, Some(Reason::Stall));
    assert_eq!(p.half_periods_s, None);
    let n = b.inputs.halves[0].n_n;
    let st = p.stall.as_ref().unwrap();
    assert!((st.leftover_force_n - n).abs() < 1e-12, "{st:?}");
    assert!((st.margin_n + (1.0 - 0.0278) * n).abs() < 1e-12, "{st:?}");
    assert!((st.reset_force_n - 0.0278 * n).abs() < 1e-12, "{st:?}");
}
