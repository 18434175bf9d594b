//! A bounded load test of `cutfold serve`: 50 concurrent clients for 10 s
//! against 127.0.0.1, each asking for its own design (predictions, with a
//! full build every fifth request). No request may fail, and each answer
//! must be the one its client asked for (requests are independent).
//!
//! The rate limit is raised for this test: it measures serving; the limit
//! itself is tested in serve_api.rs.

use cutfold::serve::{self, Options};
use std::net::{Ipv4Addr, SocketAddr};
use std::time::{Duration, Instant};

const CLIENTS: usize = 50;
const DURATION: Duration = Duration::from_secs(10);

#[test]
fn fifty_clients_for_ten_seconds_without_an_error() {
    let url = serve::bind(Options {
        addr: SocketAddr::from((Ipv4Addr::LOCALHOST, 0)),
        rate_per_s: 1e9,
        burst: 1e9,
        ..Default::default()
    })
    .expect("binds")
    .spawn();
    let start = Instant::now();
    let clients: Vec<_> = (0..CLIENTS)
        .map(|c| {
            let url = url.clone();
            std::thread::spawn(move || {
                let agent: ureq::Agent = ureq::Agent::config_builder()
                    .http_status_as_error(false)
                    .build()
                    .into();
                let current = 0.55 + 0.001 * c as f64;
                let body = format!(r#"{{"set":["supply.current_a={current}"]}}"#);
                let (mut ok, mut errors, mut latencies) = (0usize, Vec::new(), Vec::new());
                let mut n = 0usize;
                while start.elapsed() < DURATION {
                    let path = if n % 5 == 4 {
                        "api/build"
                    } else {
                        "api/predict"
                    };
                    n += 1;
                    let t = Instant::now();
                    let r = agent
                        .post(&format!("{url}{path}"))
                        .header("content-type", "application/json")
                        .send(&body);
                    let answer = r.map_err(|e| e.to_string()).and_then(|mut r| {
                        let status = r.status().as_u16();
                        let text = r
                            .body_mut()
                            .with_config()
                            .limit(50 << 20)
                            .read_to_string()
                            .map_err(|e| e.to_string())?;
                        if status != 200 {
                            return Err(format!("{status}: {text}"));
                        }
                        let v: serde_json::Value =
                            serde_json::from_str(&text).map_err(|e| e.to_string())?;
                        let got = v["prediction"]["current_a"].as_f64().unwrap_or(f64::NAN);
                        if (got - current).abs() > 1e-12 {
                            return Err(format!("asked for {current} A, got {got} A"));
                        }
                        Ok(())
                    });
                    latencies.push(t.elapsed());
                    match answer {
                        Ok(()) => ok += 1,
                        Err(e) => errors.push(e),
                    }
                }
                (ok, errors, latencies)
            })
        })
        .collect();
    let (mut ok, mut errors, mut lat) = (0, Vec::new(), Vec::new());
    for c in clients {
        let (o, e, l) = c.join().expect("client thread");
        ok += o;
        errors.extend(e);
        lat.extend(l);
    }
    let secs = start.elapsed().as_secs_f64();
    lat.sort();
    let pct = |p: f64| lat[((lat.len() - 1) as f64 * p) as usize].as_secs_f64() * 1000.0;
    println!(
        "load: {CLIENTS} clients, {secs:.1} s, {ok} requests ok, {} errors, {:.0} requests/s, latency p50 {:.1} ms, p99 {:.1} ms, max {:.1} ms",
        errors.len(),
        ok as f64 / secs,
        pct(0.5),
        pct(0.99),
        pct(1.0)
    );
    assert!(
        errors.is_empty(),
        "{} errors, first: {:?}",
        errors.len(),
        errors.first()
    );
    assert!(ok >= CLIENTS, "only {ok} requests in {secs:.1} s");
}
