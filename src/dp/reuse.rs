//! Cost-to-go tables kept per thread from one solve for the next.
//!
//! A solve with a final-state window fills 8·(N + 1)·n_x bytes per problem
//! and drops them after its forward pass. Freshly allocated, each of those
//! pages is faulted in by the kernel on its first write and returned to it
//! when the allocator trims: a study solves thousands of such tables per
//! thread, and the faults and unmappings took 18 % of the time of a
//! repeated family solve (README "Performance"). The tables a thread
//! returns here are handed to its next solve instead.
//!
//! What a table holds never depends on its history: [`take_filled`] writes
//! every entry, and gives back the memory of a table more than twice as
//! large as needed (from a longer mission). A thread keeps at most [`KEPT`]
//! tables, those of its largest family so far, until it ends.

use std::cell::RefCell;

/// Most tables one thread keeps (the largest family of [`crate::ocp`]).
const KEPT: usize = 64;

thread_local! {
    static TABLES: RefCell<Vec<Vec<f64>>> = const { RefCell::new(Vec::new()) };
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
    if table.capacity() / 2 > len {
        // A table of a longer mission: keep only what this one needs.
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
}
