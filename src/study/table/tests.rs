//! Unit tests of the sweep tables.

use super::number::num;
use super::*;
use crate::input::Source;
use crate::study::Vary;
use crate::study::{sweep, Study};

#[test]
fn numbers_read_as_the_standard_formatter_writes_them() {
    let mut x: u64 = 0x2545_F491_4F6C_DD1D;
    let check = |v: f64| {
        let mut s = String::new();
        num(&mut s, v);
        assert_eq!(s, format!("{v}"), "{v:e}");
    };
    for v in [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        1e-7,
        1.5e-7,
        123456.0,
        1e15,
        1e16,
        1.25e17,
        1e21,
        1e-300,
        5e-324,
        f64::MAX,
        f64::MIN_POSITIVE,
        0.1 + 0.2,
        -2.5e-5,
        0.538907886,
    ] {
        check(v);
    }
    for _ in 0..200_000 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let v = f64::from_bits(x);
        if v.is_finite() {
            check(v);
        }
        // Sweep-sized values too, and values with short expansions
        // (where two shortest forms can tie).
        check((x >> 11) as f64 / (1u64 << 53) as f64 * 20.0 - 1.0);
        check((x >> 40) as f64 / (1u64 << (x % 40)) as f64);
        check(-((x >> 20) as f64) * 0.25);
    }
}

#[test]
fn streamed_tables_are_the_same_bytes_as_the_whole_ones() {
    let st = Study::new(Source::reference(), Vec::new(), Vec::new()).unwrap();
    let vary = vec![
        Vary::parse("supply.current_a=0.5:0.7:0.02").unwrap(),
        Vary::parse("actuator.length_mm=60:70:5").unwrap(),
    ];
    let rows = sweep(&st, &vary, &|_| {}).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let s = write_sweep(
        &st,
        &vary,
        dir.path(),
        "t",
        &SweepFormat::ALL,
        &|_| {},
        &crate::plot::sweep_svg,
    )
    .unwrap();
    assert_eq!(s.points, 11 * 3);
    assert_eq!(s.oscillating, rows.iter().filter(|r| r.oscillates).count());
    assert!(s.oscillating > 0 && s.oscillating < s.points);
    let read = |e: &str| std::fs::read_to_string(dir.path().join(format!("t.{e}"))).unwrap();
    assert_eq!(read("csv"), csv(&vary, &rows));
    assert_eq!(read("json"), json(&vary, &rows));
    assert_eq!(read("svg"), crate::plot::sweep_svg(&vary, &rows));
    // Only the three files are left.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 3);
}

#[test]
fn every_csv_line_reads_as_the_standard_formatter_writes_it() {
    // A current sweep from below the threshold past the stall repeats the
    // threshold on every line and the reset margin on many: each line is
    // still the row written field by field with `{}`.
    let st = Study::new(Source::reference(), Vec::new(), Vec::new()).unwrap();
    let vary = vec![Vary::parse("supply.current_a=0.4:1.6:0.001").unwrap()];
    let rows = sweep(&st, &vary, &|_| {}).unwrap();
    let o = |v: Option<f64>| v.map(|x| format!("{x}")).unwrap_or_default();
    let mut want = String::from(
        "supply.current_a,t_osc_s,oscillates,i_min_a,limit,t_osc_eq2_s,t_osc_leftover_s,stall_margin_n\n",
    );
    for r in &rows {
        want.push_str(&format!(
            "{},{},{},{},{},{},{},{}\n",
            r.values[0],
            o(r.t_osc_s),
            r.oscillates,
            o(r.i_min_a),
            r.limit.unwrap_or(""),
            o(r.t_osc_eq2_s),
            o(r.t_osc_leftover_s),
            o(r.stall_margin_n)
        ));
    }
    let limits: std::collections::BTreeSet<&str> =
        rows.iter().map(|r| r.limit.unwrap_or("runs")).collect();
    assert_eq!(limits.len(), 3, "{limits:?}");
    assert_eq!(csv(&vary, &rows), want);
    let mut streamed = Vec::new();
    let mut c = CsvStream::new(&mut streamed, &vary).unwrap();
    c.rows(&rows).unwrap();
    c.finish().unwrap();
    assert_eq!(String::from_utf8(streamed).unwrap(), want);
}

/// Chunks reach the sink whole, in point order, one at a time while the
/// next is computed; a sink error ends the sweep at once.
#[test]
fn chunks_arrive_in_order_and_a_sink_error_stops_the_sweep() {
    use crate::study::{sweep_chunks, SWEEP_CHUNK};
    let st = Study::new(Source::reference(), Vec::new(), Vec::new()).unwrap();
    // Two full chunks and a part one.
    let n = 2 * SWEEP_CHUNK + 100;
    let step = 0.5 / (n - 1) as f64;
    let vary = vec![Vary::parse(&format!("supply.current_a=0.5:1:{step}")).unwrap()];
    let total = vary[0].count();
    assert!(
        total > 2 * SWEEP_CHUNK && total <= 3 * SWEEP_CHUNK,
        "{total}"
    );
    let progress = std::sync::Mutex::new(Vec::new());
    let mut sizes = Vec::new();
    let mut seen = 0usize;
    sweep_chunks(
        &st,
        &vary,
        &|d| progress.lock().unwrap().push(d),
        &mut |rows| {
            sizes.push(rows.len());
            for (k, r) in rows.iter().enumerate() {
                assert_eq!(r.values[0], vary[0].value(seen + k));
            }
            seen += rows.len();
            Ok(())
        },
    )
    .unwrap();
    assert_eq!(sizes, [SWEEP_CHUNK, SWEEP_CHUNK, total - 2 * SWEEP_CHUNK]);
    assert_eq!(
        progress.into_inner().unwrap(),
        [SWEEP_CHUNK, 2 * SWEEP_CHUNK, total, total]
    );
    // The sink refuses the first chunk: it is not called again.
    let mut calls = 0;
    let err = sweep_chunks(&st, &vary, &|_| {}, &mut |_| {
        calls += 1;
        Err(crate::error::Error::Write {
            path: "t.csv".into(),
            source: std::io::Error::other("disk full"),
        })
    })
    .unwrap_err();
    assert_eq!(calls, 1);
    assert!(err.to_string().contains("disk full"), "{err}");
}
