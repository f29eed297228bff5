//! Deterministic slices of a sweep or of a multi-start's starts, for running
//! one study on many machines (`--shard K/N`, then `lgnc merge`).

use std::ops::Range;
use std::str::FromStr;

/// The K-th (1-based) of N slices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub k: usize,
    pub n: usize,
}

impl Shard {
    /// The whole run as one shard.
    pub const ALL: Shard = Shard { k: 1, n: 1 };

    /// The contiguous block of `0..total` this shard owns; the N blocks
    /// partition the range and differ in length by at most one.
    pub fn slice(self, total: usize) -> Range<usize> {
        (total * (self.k - 1) / self.n)..(total * self.k / self.n)
    }
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || format!("`{s}` is not a shard: write K/N with 1 <= K <= N, e.g. 3/8");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_range() {
        for total in [0, 1, 7, 625] {
            for n in 1..=9 {
                let mut covered = Vec::new();
                for k in 1..=n {
                    covered.extend(Shard { k, n }.slice(total));
                }
                assert_eq!(covered, (0..total).collect::<Vec<_>>(), "{total} in {n}");
            }
        }
    }

    #[test]
    fn shard_syntax() {
        assert_eq!("3/8".parse::<Shard>(), Ok(Shard { k: 3, n: 8 }));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
