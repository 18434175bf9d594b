//! Benchmarks: the cut plan (one precedence-aware tour) for 50 to 500
//! oscillators on one sheet, with its travel against the nearest-neighbour
//! baseline and the spanning-tree lower bound, and panel placement (by
//! shape and by bounding box) as copies grow.
//!
//!     cargo bench --bench fab
//!     cargo bench --bench fab -- --measurement-time 2   # quicker

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use cutfold::build::build;
use cutfold::fab::{plan_many, Profile};
use cutfold::input::{load, Source};
use cutfold::panel::place;
use cutfold::sheet::Sheet;
use kurbo::{Affine, Vec2};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// `n` copies of `sheet` in a near-square grid, 5 mm apart.
fn grid(sheet: &Sheet, n: usize) -> Vec<Sheet> {
    let bb = sheet.bounding_box();
    let (w, h) = (bb.width() + 5.0, bb.height() + 5.0);
    let cols = ((n as f64 * h / w).sqrt().ceil() as usize).max(1);
    (0..n)
        .map(|k| {
            let (c, r) = (k % cols, k / cols);
            sheet.transformed(Affine::translate(Vec2::new(
                c as f64 * w - bb.x0,
                r as f64 * h - bb.y0,
            )))
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let sheet = build(&load(&Source::reference(), &[]).unwrap())
        .unwrap()
        .sheet;
    let laser = Profile::built_in("laser").unwrap();
    // 50 oscillators placed by the panel command's default (shape) nesting
    // on one 1000 x 1000 sheet.
    let panel =
        cutfold::panel::place_shapes(std::slice::from_ref(&sheet), 50, (1000.0, 1000.0), 3.0)
            .unwrap();
    assert_eq!(panel.stocks.len(), 1);
    let refs: Vec<&Sheet> = panel.stocks[0].sheets.iter().collect();
    let plan = plan_many(&refs, &laser).unwrap();
    let s = &plan.stats;
    eprintln!(
        "50 oscillators (panel), laser: {} paths, travel {:.0} mm (nearest neighbour {:.0} mm, lower bound {:.0} mm, {:.2} x the bound), {} precedence violations",
        plan.items.len(),
        s.travel_length_mm,
        s.travel_greedy_mm,
        s.travel_lower_bound_mm,
        s.travel_length_mm / s.travel_lower_bound_mm,
        s.precedence_violations
    );
    let mut g = c.benchmark_group("cut plan");
    g.sample_size(10);
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(3));
    // Best of three wall-clock plans per size, and the growth exponent
    // between 50 and 500 (the cores are shared: the best is the least noisy).
    let mut best_s: Vec<(usize, f64)> = Vec::new();
    for n in [50usize, 100, 200, 500] {
        let copies = grid(&sheet, n);
        let refs: Vec<&Sheet> = copies.iter().collect();
        let mut secs = f64::INFINITY;
        let mut plan = None;
        for _ in 0..3 {
            let t = Instant::now();
            plan = Some(plan_many(&refs, &laser).unwrap());
            secs = secs.min(t.elapsed().as_secs_f64());
        }
        let plan = plan.expect("planned");
        best_s.push((n, secs));
        let s = &plan.stats;
        eprintln!(
            "{n} oscillators (grid), laser: {} paths in {:.3} s (best of 3), travel {:.0} mm, {:.2} x the lower bound {:.0} mm, {} violations",
            plan.items.len(),
            secs,
            s.travel_length_mm,
            s.travel_length_mm / s.travel_lower_bound_mm,
            s.travel_lower_bound_mm,
            s.precedence_violations
        );
        g.bench_with_input(
            BenchmarkId::new("plan oscillators, laser", n),
            &n,
            |b, _| {
                b.iter(|| {
                    plan_many(black_box(&refs), &laser)
                        .unwrap()
                        .stats
                        .travel_length_mm
                })
            },
        );
    }
    g.finish();
    let (n0, t0) = best_s[0];
    let (n1, t1) = best_s[best_s.len() - 1];
    eprintln!(
        "plan growth exponent {n0} to {n1} copies: {:.2}",
        (t1 / t0).ln() / (n1 as f64 / n0 as f64).ln()
    );
    let mut g = c.benchmark_group("panel");
    g.sample_size(10);
    g.warm_up_time(Duration::from_millis(500));
    g.measurement_time(Duration::from_secs(2));
    for n in [10usize, 20] {
        let t = Instant::now();
        let p = cutfold::panel::place_shapes(std::slice::from_ref(&sheet), n, (300.0, 300.0), 3.0)
            .unwrap();
        eprintln!(
            "{n} oscillators on 300 x 300 by shape: {} sheets, utilisation {:.1} %, in {:.3} s",
            p.stocks.len(),
            100.0 * p.utilisation,
            t.elapsed().as_secs_f64()
        );
    }
    // True-shape placement (the panel default): one 300 x 300 search
    // reused per sheet, and 50 copies on one large sheet.
    for (n, stock) in [(20usize, (300.0, 300.0)), (50, (1000.0, 1000.0))] {
        g.bench_with_input(
            BenchmarkId::new(format!("place by shape on {}x{}", stock.0, stock.1), n),
            &n,
            |b, &n| {
                b.iter(|| {
                    cutfold::panel::place_shapes(std::slice::from_ref(&sheet), n, stock, 3.0)
                        .unwrap()
                        .stocks
                        .len()
                })
            },
        );
    }
    for n in [10usize, 20, 40, 80] {
        g.bench_with_input(
            BenchmarkId::new("place copies on 300x300", n),
            &n,
            |b, &n| {
                b.iter(|| {
                    place(std::slice::from_ref(&sheet), n, (300.0, 300.0), 3.0)
                        .unwrap()
                        .stocks
                        .len()
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
