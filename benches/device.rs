//! Benchmarks: what the device checks (stable states, assembly, collision
//! and mechanics) add to a build of the reference design, against the
//! whole build.
//!
//!     cargo bench --bench device

use criterion::{criterion_group, criterion_main, Criterion};
use cutfold::build::build;
use cutfold::input::{load, Source};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let design = load(&Source::reference(), &[]).unwrap();
    let b = build(&design).unwrap();
    let spans: Vec<(String, String)> = b
        .folded_report
        .actuators
        .iter()
        .map(|a| (a.from.clone(), a.to.clone()))
        .collect();
    let mut g = c.benchmark_group("device checks");
    g.sample_size(20);
    g.bench_function("stable states + assembly + collision (reference)", |bb| {
        bb.iter(|| {
            let st = cutfold::states::stable_states(&b.sheet, &b.beam, &b.parts, &spans);
            let mut f = cutfold::assembly::check(&b.sheet, &b.folded, &b.parts);
            f.extend(cutfold::collide::check(&b.sheet, black_box(&st), 0.127));
            f.len()
        })
    });
    g.bench_function("whole build (reference)", |bb| {
        bb.iter(|| build(black_box(&design)).unwrap().prediction.t_osc_s)
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
