//! Problems kept per thread from one solve for the next, so that their
//! buffers are rebuilt in place instead of allocated afresh.
//!
//! A study solves the staircases of hundreds of weights per mission. Built
//! in fresh memory, each solve grew its vectors by copies and had every
//! page faulted in by the kernel, then handed back when the allocator
//! trimmed: that took 18 % of a repeated family solve (README
//! "Performance"). A value lent by [`lend`] is always rebuilt before use,
//! so what it holds never depends on what the thread solved before; a
//! rebuilt buffer that fills less than half of its memory gives the rest
//! back ([`fit`]).

use std::cell::Cell;
use std::thread::LocalKey;

/// A thread's kept value (none before its first solve, or while lent).
pub(super) struct Slot<T>(Cell<Option<T>>);

impl<T> Slot<T> {
    pub(super) const fn new() -> Self {
        Slot(Cell::new(None))
    }
}

/// `use_it(v)` with `v` the value kept in `slot` (or `make()` when there is
/// none, as for a solve nested in another), rebuilt by `rebuild`; `v` is
/// kept again afterwards.
pub(super) fn lend<T: 'static, R>(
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
/// its capacity (as after a longer mission), so that a thread keeps about
/// what its current solves need, not what its largest one needed.
pub(super) fn fit<T>(v: &mut Vec<T>) {
    if v.capacity() / 2 > v.len() {
        v.shrink_to_fit();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    thread_local! {
        static KEPT: Slot<Vec<u32>> = const { Slot::new() };
    }

    #[test]
    fn the_value_is_kept_rebuilt_and_made_anew_when_nested() {
        let fill = |n: u32| {
            move |v: &mut Vec<u32>| {
                v.clear();
                v.extend(0..n);
            }
        };
        let first = lend(&KEPT, Vec::new, fill(100), |v| (v.as_ptr(), v.len()));
        let (ptr, len, inner) = lend(&KEPT, Vec::new, fill(10), |v| {
            // A nested lend finds the slot empty and makes its own.
            let inner = lend(&KEPT, || vec![7], |_| {}, |w| w.clone());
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
