//! The tables a backward pass leaves for its forward pass: the cost-to-go
//! rows ([`CostToGo`]) and, with DPM conventions, the policy ([`Policy`]).

/// Cost-to-go `J_k(x_i)` of every stage `k = 0..=N` on the grid, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct CostToGo {
    pub(super) n_points: usize,
    pub(super) values: Vec<f64>,
}

impl CostToGo {
    /// Number of rows, `N + 1` (row `N` is the terminal cost).
    pub fn num_rows(&self) -> usize {
        self.values.len() / self.n_points
    }

    /// The row `J_k` (one value per grid point).
    #[inline]
    pub fn row(&self, k: usize) -> &[f64] {
        &self.values[k * self.n_points..(k + 1) * self.n_points]
    }

    /// Bytes held by the table.
    pub fn memory_bytes(&self) -> usize {
        self.values.len() * std::mem::size_of::<f64>()
    }
}

#[derive(Clone, Debug, PartialEq)]
enum PolicyIndices {
    U16(Vec<u16>),
    U32(Vec<u32>),
}

/// Optimal candidate `Uo_k(x_i)` of every stage `k = 0..N` on the grid
/// (DPM conventions), stored as compact candidate indices.
#[derive(Clone, Debug, PartialEq)]
pub struct Policy {
    n_points: usize,
    indices: PolicyIndices,
}

impl Policy {
    pub(super) fn new(n_stages: usize, n_points: usize) -> Self {
        Policy {
            n_points,
            indices: PolicyIndices::U16(vec![0; n_stages * n_points]),
        }
    }

    /// Number of stages `N`.
    pub fn num_stages(&self) -> usize {
        let len = match &self.indices {
            PolicyIndices::U16(v) => v.len(),
            PolicyIndices::U32(v) => v.len(),
        };
        len / self.n_points
    }

    /// Index of the optimal candidate at stage `k`, grid point `i`.
    #[inline]
    pub fn candidate(&self, k: usize, i: usize) -> usize {
        let at = k * self.n_points + i;
        match &self.indices {
            PolicyIndices::U16(v) => v[at] as usize,
            PolicyIndices::U32(v) => v[at] as usize,
        }
    }

    /// Bytes held by the table.
    pub fn memory_bytes(&self) -> usize {
        match &self.indices {
            PolicyIndices::U16(v) => v.len() * 2,
            PolicyIndices::U32(v) => v.len() * 4,
        }
    }

    /// Make room for candidate indices up to `num_candidates - 1`.
    pub(super) fn reserve_width(&mut self, num_candidates: usize) {
        if num_candidates > usize::from(u16::MAX) + 1 {
            if let PolicyIndices::U16(v) = &self.indices {
                self.indices = PolicyIndices::U32(v.iter().map(|&c| u32::from(c)).collect());
            }
        }
    }

    #[inline]
    pub(super) fn set(&mut self, k: usize, i: usize, candidate: usize) {
        let at = k * self.n_points + i;
        match &mut self.indices {
            // `reserve_width` guarantees the index fits.
            PolicyIndices::U16(v) => v[at] = candidate as u16,
            PolicyIndices::U32(v) => v[at] = candidate as u32,
        }
    }
}
