//! The precedence check on a finished order.

use super::{Container, Node};

/// Items run after the closed cut contour (or any piece of it) that holds
/// them, checked on the final order.
pub(super) fn violations(nodes: &[Node], conts: &[Container], seq: &[(usize, usize)]) -> usize {
    let mut at = vec![usize::MAX; nodes.len()];
    for (p, &(n, _)) in seq.iter().enumerate() {
        at[n] = p;
    }
    // The first position of each container's members.
    let first: Vec<usize> = conts
        .iter()
        .map(|c| c.members.iter().map(|&m| at[m]).min().unwrap_or(usize::MAX))
        .collect();
    let mut bad = 0;
    for (k, n) in nodes.iter().enumerate() {
        // Every container above, not just the nearest.
        let mut up = n.parent;
        while let Some(c) = up {
            if at[k] > first[c] {
                bad += 1;
                break;
            }
            up = conts[c].parent;
        }
    }
    bad
}
