//! The slice `K/M` of a campaign that one process runs ([`Shard`]): its
//! parsing, its length and the campaign index of each of its positions.

use std::fmt;

use super::CampaignError;

/// A slice `K/M` of a campaign.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, `0..m`.
    pub k: u64,
    /// Number of shards, at least 1.
    pub m: u64,
}

impl Shard {
    /// The whole campaign.
    pub const ALL: Shard = Shard { k: 0, m: 1 };

    /// Parses `K/M` with `M > 0` and `K < M`.
    pub fn parse(s: &str) -> Result<Shard, CampaignError> {
        let bad = |why: &str| CampaignError::Args(format!("--shard {s}: {why}"));
        let (k, m) = s
            .split_once('/')
            .ok_or_else(|| bad("expected K/M, e.g. 3/8 (shard 3 of 8, numbered from 0)"))?;
        let k: u64 = k
            .trim()
            .parse()
            .map_err(|_| bad("K is not a non-negative integer"))?;
        let m: u64 = m
            .trim()
            .parse()
            .map_err(|_| bad("M is not a non-negative integer"))?;
        if m == 0 {
            return Err(bad("M must be at least 1"));
        }
        if k >= m {
            return Err(bad(&format!(
                "K must be below M (shards are numbered 0 to {})",
                m - 1
            )));
        }
        Ok(Shard { k, m })
    }

    /// Cases of a campaign of `cases` that fall in this shard.
    pub fn len(&self, cases: u64) -> u64 {
        if self.k >= cases {
            0
        } else {
            (cases - self.k).div_ceil(self.m)
        }
    }

    /// True when the shard holds no case of a campaign of `cases`.
    pub fn is_empty(&self, cases: u64) -> bool {
        self.len(cases) == 0
    }

    /// The campaign index of position `pos` of this shard.
    pub fn index(&self, pos: u64) -> u64 {
        self.k + pos * self.m
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.k, self.m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_partition() {
        assert_eq!(Shard::parse("3/8").ok(), Some(Shard { k: 3, m: 8 }));
        for bad in ["8/8", "1/0", "x/2", "3", "-1/4", "1/-4", ""] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
        for cases in [1u64, 7, 8, 9, 100] {
            for m in 1..=9u64 {
                let mut seen = vec![0u32; cases as usize];
                for k in 0..m {
                    let s = Shard { k, m };
                    for pos in 0..s.len(cases) {
                        let i = s.index(pos);
                        assert!(i < cases);
                        seen[i as usize] += 1;
                    }
                }
                assert!(seen.iter().all(|&c| c == 1), "{cases} {m}: {seen:?}");
            }
        }
    }
}
