//! Benchmarks: cut order on a panel of 50 oscillators (against the plain
//! nearest-neighbour baseline), and panel placement as copies grow.
//!
//!     cargo bench --bench fab

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use cutfold::build::build;
use cutfold::fab::{plan_many, Profile};
use cutfold::input::{load, Source};
use cutfold::panel::place;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let sheet = build(&load(&Source::reference(), &[]).unwrap())
        .unwrap()
        .sheet;
    // 50 oscillators on one large stock, so one plan orders them all.
    let panel = place(std::slice::from_ref(&sheet), 50, (1000.0, 1000.0), 3.0).unwrap();
    let refs: Vec<&cutfold::sheet::Sheet> = panel.stocks[0].sheets.iter().collect();
    let laser = Profile::built_in("laser").unwrap();
    let plan = plan_many(&refs, &laser).unwrap();
    eprintln!(
        "50 oscillators, laser: {} paths, travel {:.0} mm (nearest neighbour {:.0} mm, {:.1} % shorter), cut {:.0} mm, {} pierces, job {:.0} s",
        plan.items.len(),
        plan.stats.travel_length_mm,
        plan.stats.travel_greedy_mm,
        100.0 * (1.0 - plan.stats.travel_length_mm / plan.stats.travel_greedy_mm),
        plan.stats.cut_length_mm,
        plan.stats.pierces,
        plan.stats.job_time_s
    );
    let mut g = c.benchmark_group("cut order");
    g.sample_size(10);
    g.bench_function("plan 50 oscillators (laser, perforated folds)", |b| {
        b.iter(|| {
            plan_many(black_box(&refs), &laser)
                .unwrap()
                .stats
                .travel_length_mm
        })
    });
    g.finish();
    let mut g = c.benchmark_group("panel");
    g.sample_size(10);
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
