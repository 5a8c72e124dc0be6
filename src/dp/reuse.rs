//! Memory kept per thread from one solve for the next.
//!
//! A study solves the staircases and cost-to-go tables of hundreds of
//! weights per mission (8·(N + 1)·n_x bytes of table per weight). Built in
//! fresh memory, each solve grew its vectors by copies and had every page
//! faulted in by the kernel on its first write, then handed back when the
//! allocator trimmed: that took 18 % of a repeated family solve (README
//! "Performance"). Instead, a thread keeps:
//! - the cost-to-go tables its solves return ([`give_back`]), handed to its
//!   next solves ([`take_filled`]), at most [`KEPT`] of them;
//! - any value lent by [`lend`] from a thread-local [`Slot`] (the problems
//!   of [`crate::ocp`]), rebuilt before each use.
//!
//! What a solve gets never depends on what the thread solved before:
//! [`take_filled`] writes every entry, and a lent value is always rebuilt.
//! A buffer more than twice as large as it needs to be (after a longer
//! mission) gives the rest of its memory back ([`fit`]), so a thread keeps
//! about what its current mission needs.

use std::cell::{Cell, RefCell};
use std::thread::LocalKey;

/// Most tables one thread keeps (the largest family of [`crate::ocp`]).
const KEPT: usize = 64;

thread_local! {
    static TABLES: RefCell<Vec<Vec<f64>>> = const { RefCell::new(Vec::new()) };
}

/// Whether a buffer of `capacity` is more than twice what `needed` asks.
fn too_large(capacity: usize, needed: usize) -> bool {
    capacity / 2 > needed
}

/// A table of `len` entries, each `value`, in memory a solve of this thread
/// returned (if any).
pub(super) fn take_filled(len: usize, value: f64) -> Vec<f64> {
    let mut table = TABLES
        .try_with(|t| t.borrow_mut().pop())
        .ok()
        .flatten()
        .unwrap_or_default();
    table.clear();
    if too_large(table.capacity(), len) {
        table.shrink_to(len);
    }
    table.resize(len, value);
    table
}

/// Keeps `table` for this thread's next [`take_filled`].
pub(super) fn give_back(table: Vec<f64>) {
    let _ = TABLES.try_with(|t| {
        let mut kept = t.borrow_mut();
        if kept.len() < KEPT {
            kept.push(table);
        }
    });
}

/// A thread's kept value (none before its first solve, or while lent).
pub(crate) struct Slot<T>(Cell<Option<T>>);

impl<T> Slot<T> {
    pub(crate) const fn new() -> Self {
        Slot(Cell::new(None))
    }
}

/// `use_it(v)` with `v` the value kept in `slot` (or `make()` when there is
/// none, as for a solve nested in another), rebuilt by `rebuild`; `v` is
/// kept again afterwards.
pub(crate) fn lend<T: 'static, R>(
    slot: &'static LocalKey<Slot<T>>,
    make: impl FnOnce() -> T,
    rebuild: impl FnOnce(&mut T),
    use_it: impl FnOnce(&T) -> R,
) -> R {
    let mut value = slot
        .try_with(|s| s.0.take())
        .ok()
        .flatten()
        .unwrap_or_else(make);
    rebuild(&mut value);
    let result = use_it(&value);
    let _ = slot.try_with(|s| s.0.set(Some(value)));
    result
}

/// Hands back the memory of a rebuilt buffer that fills less than half of
/// its capacity.
pub(crate) fn fit<T>(v: &mut Vec<T>) {
    if too_large(v.capacity(), v.len()) {
        v.shrink_to_fit();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_returned_table_is_handed_out_again_and_refilled() {
        let mut t = take_filled(1000, 1.0);
        t[3] = 7.0;
        let ptr = t.as_ptr();
        give_back(t);
        let again = take_filled(600, f64::INFINITY);
        assert_eq!(again.as_ptr(), ptr, "the same memory comes back");
        assert_eq!(again.len(), 600);
        assert!(again.iter().all(|&v| v == f64::INFINITY));
        let bigger = take_filled(2000, 0.5);
        assert!(bigger.iter().all(|&v| v == 0.5));
        give_back(bigger);
        let small = take_filled(100, 2.0);
        assert!(small.capacity() < 200, "capacity {}", small.capacity());
        assert!(small.iter().all(|&v| v == 2.0));
    }

    #[test]
    fn a_thread_keeps_at_most_kept_tables() {
        std::thread::spawn(|| {
            for _ in 0..KEPT + 5 {
                give_back(vec![0.0; 4]);
            }
            let kept = TABLES.with(|t| t.borrow().len());
            assert_eq!(kept, KEPT);
        })
        .join()
        .unwrap();
    }

    thread_local! {
        static LENT: Slot<Vec<u32>> = const { Slot::new() };
    }

    #[test]
    fn the_value_is_kept_rebuilt_and_made_anew_when_nested() {
        let fill = |n: u32| {
            move |v: &mut Vec<u32>| {
                v.clear();
                v.extend(0..n);
            }
        };
        let first = lend(&LENT, Vec::new, fill(100), |v| (v.as_ptr(), v.len()));
        let (ptr, len, inner) = lend(&LENT, Vec::new, fill(10), |v| {
            // A nested lend finds the slot empty and makes its own.
            let inner = lend(&LENT, || vec![7], |_| {}, |w| w.clone());
            (v.as_ptr(), v.len(), inner)
        });
        assert_eq!(first.1, 100);
        assert_eq!((ptr, len), (first.0, 10), "the same buffer, rebuilt");
        assert_eq!(inner, vec![7]);
    }

    #[test]
    fn a_buffer_far_too_large_is_shrunk_and_a_fitting_one_kept() {
        let mut v: Vec<u32> = Vec::with_capacity(1000);
        v.extend(0..600);
        fit(&mut v);
        assert_eq!(v.capacity(), 1000);
        v.truncate(100);
        fit(&mut v);
        assert!(v.capacity() < 200, "capacity {}", v.capacity());
        assert_eq!(v, (0..100).collect::<Vec<_>>());
    }
}
