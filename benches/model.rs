//! Benchmarks: one period evaluation, the tolerance Monte Carlo, and a
//! 10^6-point current sweep.
//!
//!     cargo bench --bench model

use criterion::{criterion_group, criterion_main, Criterion};
use cutfold::input::Source;
use cutfold::model;
use cutfold::study::{sweep, Study, Vary};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let study = Study::new(Source::reference(), Vec::new(), Vec::new()).unwrap();
    let inp = study.built.inputs.clone();
    c.bench_function("predict (full: words, stall current)", |b| {
        b.iter(|| model::predict(black_box(&inp)))
    });
    c.bench_function("predict (fast, as in sweeps)", |b| {
        b.iter(|| model::predict_with(black_box(&inp), false))
    });
    c.bench_function("evaluate actuator.length_mm (re-resolve)", |b| {
        b.iter(|| {
            study.evaluate(
                black_box(&[("actuator.length_mm".to_string(), 80.0)]),
                false,
            )
        })
    });
    c.bench_function("evaluate parts.frame.span_mm (rebuild sheet)", |b| {
        b.iter(|| {
            study.evaluate(
                black_box(&[("parts.frame.span_mm".to_string(), 41.0)]),
                false,
            )
        })
    });
    let derived = model::DerivedGeometry {
        actuator_length_mm: [inp.actuators[0].length_mm, inp.actuators[1].length_mm],
        preload_n: [0.0, 0.0],
        switches: inp.switches,
        beam: inp.beam,
    };
    assert_eq!(study.design.tolerance.samples, 1000);
    c.bench_function("tolerance: 1000 Monte Carlo samples + sensitivities", |b| {
        b.iter(|| model::tolerance::analyse(black_box(&study.design), &derived))
    });
    let vary = [Vary::parse("supply.current_a=0.5:0.7:0.0000002").unwrap()];
    assert_eq!(vary[0].count(), 1_000_001);
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    g.bench_function("10^6 points of supply.current_a", |b| {
        b.iter(|| sweep(&study, black_box(&vary), &|_| {}).unwrap().len())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
