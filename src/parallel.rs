//! Parallel work whose outcome does not depend on the threads.

use rayon::prelude::*;

/// `f` of every item, in parallel: the results in input order, or the error
/// of the first item, in input order, that fails.
///
/// rayon's own `collect::<Result<_, _>>()` keeps whichever error a thread
/// meets first, so with several failures the error named would depend on the
/// scheduling; here every item runs and the first failure by position wins.
pub fn try_map<T, U, E>(
    items: &[T],
    f: impl Fn(&T) -> Result<U, E> + Sync + Send,
) -> Result<Vec<U>, E>
where
    T: Sync,
    U: Send,
    E: Send,
{
    let results: Vec<Result<U, E>> = items.par_iter().map(f).collect();
    results.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn the_error_is_the_first_failing_item_whatever_fails_first_in_time() {
        let items: Vec<u64> = (0..64).collect();
        for _ in 0..5 {
            // Items from 10 on fail; the later ones fail sooner.
            let r = try_map(&items, |&i| {
                std::thread::sleep(Duration::from_micros(200 * (64 - i)));
                if i >= 10 {
                    Err(i)
                } else {
                    Ok(i * 2)
                }
            });
            assert_eq!(r, Err(10));
        }
        let ok = try_map(&items, |&i| Ok::<_, ()>(i + 1)).unwrap();
        assert_eq!(ok, (1..65).collect::<Vec<_>>());
    }
}
