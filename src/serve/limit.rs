//! A token bucket per client address. Written here rather than taken from
//! a rate-limit crate (tower_governor): the server needs one bucket per
//! address and a 429, which is twenty lines, not a dependency tree.

use std::collections::HashMap;
use std::net::IpAddr;
use std::sync::Mutex;
use std::time::Instant;

/// Most client addresses remembered; the oldest are dropped beyond it.
const MAX_CLIENTS: usize = 10_000;

/// Token buckets by client address.
pub(super) struct Limiter {
    rate_per_s: f64,
    burst: f64,
    buckets: Mutex<HashMap<IpAddr, (f64, Instant)>>,
}

impl Limiter {
    pub(super) fn new(rate_per_s: f64, burst: f64) -> Limiter {
        Limiter {
            rate_per_s,
            burst: burst.max(1.0),
            buckets: Mutex::new(HashMap::new()),
        }
    }

    /// Takes one token for `ip`; false when its bucket is empty.
    pub(super) fn allow(&self, ip: IpAddr) -> bool {
        let now = Instant::now();
        let mut b = match self.buckets.lock() {
            Ok(b) => b,
            Err(p) => p.into_inner(),
        };
        if b.len() >= MAX_CLIENTS && !b.contains_key(&ip) {
            if let Some(oldest) = b.iter().min_by_key(|(_, (_, t))| *t).map(|(k, _)| *k) {
                b.remove(&oldest);
            }
        }
        let (tokens, last) = b.entry(ip).or_insert((self.burst, now));
        let refill = now.duration_since(*last).as_secs_f64() * self.rate_per_s;
        *tokens = (*tokens + refill).min(self.burst);
        *last = now;
        if *tokens >= 1.0 {
            *tokens -= 1.0;
            true
        } else {
            false
        }
    }
}
