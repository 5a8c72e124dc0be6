//! A deterministic share of the missions, for running one study on many machines.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// A deterministic share of the missions: shard `index` of `count`
/// (1-based) takes the missions whose position in the id-sorted list is
/// ≡ index − 1 (mod count). All shards must be given the same inputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based shard number.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole set.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Validated shard `index`/`count`.
    pub fn new(index: usize, count: usize) -> Result<Self, String> {
        if count == 0 || index == 0 || index > count {
            return Err(format!(
                "shard {index}/{count} is invalid; expected i/n with 1 ≤ i ≤ n, e.g. 1/4"
            ));
        }
        Ok(Self { index, count })
    }

    /// Whether the mission at `position` of the sorted list belongs to this shard.
    pub fn contains(&self, position: usize) -> bool {
        position % self.count == self.index - 1
    }

    /// The missions of this shard (from the id-sorted list).
    pub fn select<T: Clone>(&self, sorted: &[T]) -> Vec<T> {
        sorted
            .iter()
            .enumerate()
            .filter(|(i, _)| self.contains(*i))
            .map(|(_, m)| m.clone())
            .collect()
    }
}

impl FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || format!("shard `{s}` is invalid; expected i/n with 1 ≤ i ≤ n, e.g. 1/4");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let i = i.trim().parse::<usize>().map_err(|_| bad())?;
        let n = n.trim().parse::<usize>().map_err(|_| bad())?;
        Shard::new(i, n)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_parses_validates_and_partitions() {
        assert_eq!(
            "2/3".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 3 }
        );
        for bad in ["0/3", "4/3", "1/0", "x/2", "3", "1/2/3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        let ids: Vec<usize> = (0..10).collect();
        let mut all: Vec<usize> = (1..=3)
            .flat_map(|i| Shard::new(i, 3).unwrap().select(&ids))
            .collect();
        all.sort();
        assert_eq!(all, ids);
        assert_eq!(Shard::new(2, 3).unwrap().select(&ids), vec![1, 4, 7]);
    }
}
