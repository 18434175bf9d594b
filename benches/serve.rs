//! Benchmarks of `cutfold serve`, server-side: one build-and-predict
//! request for the reference design (what `POST /api/build` computes:
//! load with the overrides, build, design-rule check, SVG, prediction,
//! folded faces), one `POST /api/predict`, and the answer serialised.
//!
//!     cargo bench --bench serve

use criterion::{criterion_group, criterion_main, Criterion};
use cutfold::serve::api::{self, Settings, State};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let state = State::new(None);
    let settings = Settings {
        template: Some("oscillator".into()),
        set: vec!["supply.current_a=0.6".into()],
        ..Default::default()
    };
    c.bench_function("POST /api/build (reference, server-side)", |b| {
        b.iter(|| {
            let l = api::load(black_box(&state), black_box(&settings)).unwrap();
            serde_json::to_vec(&api::build_answer(&l)).unwrap()
        })
    });
    c.bench_function("of which: load and build the design", |b| {
        b.iter(|| api::load(black_box(&state), black_box(&settings)).unwrap())
    });
    let l = api::load(&state, &settings).unwrap();
    c.bench_function("of which: design-rule check and plan", |b| {
        b.iter(|| {
            cutfold::fab::drc::check_all(black_box(&l.built.sheet), black_box(&l.profile), None)
        })
    });
    c.bench_function("POST /api/predict (reference, server-side)", |b| {
        b.iter(|| {
            let l = api::load(black_box(&state), black_box(&settings)).unwrap();
            serde_json::to_vec(&api::prediction(&l.built)).unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
