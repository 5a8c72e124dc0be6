//! Vector loops without a scalar tail: a loop over n elements runs over
//! the n − n mod [`LANES`] first, then over the last [`LANES`], a window
//! that overlaps the one before it.
//!
//! The compiler vectorises a loop over a slice into a loop over chunks of
//! the vector width and a scalar loop over the n mod width elements left.
//! On the grids of the backward pass (151 SoC points by default: 7 left
//! with AVX-512) scalar instructions took 15 % of the family loop's
//! samples in perf, and 5 % with the [`windows`], where every element runs
//! in a full chunk (README "Performance"). The loop must also be free of
//! bounds checks (zipped slices, not indices): a check that may fail keeps
//! a whole last chunk scalar.
//!
//! An element of the overlap is done twice, with the same inputs. Only loops
//! whose result is unchanged when an element is done again may run this
//! way: element-wise functions of the inputs, and running minima.

use std::ops::Range;

/// The f64 lanes of the widest vector unit (AVX-512: 8 × 64 bits); a
/// multiple of every narrower one.
const LANES: usize = 8;

/// The windows that cover 0..n: 0..n − n mod 8, then n − 8..n if
/// elements are left (n < [`LANES`]: 0..n). The caller runs the same loop
/// over each window; the vector loop takes the first in chunks of the
/// vector width and the second as one chunk. Doing an element twice must
/// give the bits of doing it once (see the module docs).
#[inline(always)]
pub(crate) fn windows(n: usize) -> impl Iterator<Item = Range<usize>> {
    let full = if n < LANES { n } else { n - n % LANES };
    std::iter::once(0..full).chain((full < n).then(|| n - LANES..n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_element_is_covered_and_only_the_last_window_overlaps() {
        for n in 0..100 {
            let mut count = vec![0; n];
            let ws: Vec<_> = windows(n).collect();
            for w in &ws {
                count[w.clone()].iter_mut().for_each(|c| *c += 1);
            }
            assert!(count.iter().all(|&c| c == 1 || c == 2), "n = {n}: {ws:?}");
            let twice = count.iter().filter(|&&c| c == 2).count();
            let left = n % LANES;
            let overlap = if n < LANES || left == 0 {
                0
            } else {
                LANES - left
            };
            assert_eq!(twice, overlap, "n = {n}: {ws:?}");
            // Every window but a short grid's one is whole chunks.
            if n >= LANES {
                assert!(ws.iter().all(|w| w.len() % LANES == 0), "n = {n}: {ws:?}");
            }
        }
    }
}
