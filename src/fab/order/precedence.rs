//! The precedence check on a finished order.

use super::{Container, Node};

/// Items run after a closed cut contour (or any piece of it) that holds
/// them, checked on the final order: against every container above in the
/// tree and every container that holds any of the item's probe points (an
/// item that straddles two contours counts against both).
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
        let mut late = n.holders.iter().any(|&c| at[k] > first[c]);
        let mut up = n.parent;
        while let (false, Some(c)) = (late, up) {
            late = at[k] > first[c];
            up = conts[c].parent;
        }
        if late {
            bad += 1;
        }
    }
    bad
}
