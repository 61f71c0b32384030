//! The cells of a map: a grid of contacts × phases, one cell, its result.

use crate::error::{Error, Result};

/// Cell indices grouped by contact ε (bitwise), in first-seen order: every engine builds its model
/// once per contact.
pub(crate) fn group_by_contact(cells: &[Cell]) -> Vec<(f64, Vec<usize>)> {
    let mut groups: Vec<(f64, Vec<usize>)> = Vec::new();
    for (k, c) in cells.iter().enumerate() {
        match groups
            .iter_mut()
            .find(|g| g.0.to_bits() == c.contact.to_bits())
        {
            Some(g) => g.1.push(k),
            None => groups.push((c.contact, vec![k])),
        }
    }
    groups
}

/// The results of the groups put back in the order of the `n` cells.
pub(crate) fn in_cell_order(
    done: Vec<Vec<(usize, CellResult)>>,
    n: usize,
    context: &'static str,
) -> Result<Vec<CellResult>> {
    let mut out: Vec<Option<CellResult>> = vec![None; n];
    for (k, r) in done.into_iter().flatten() {
        out[k] = Some(r);
    }
    out.into_iter()
        .map(|r| {
            r.ok_or(Error::Numerical {
                context,
                detail: "a cell was not computed".into(),
            })
        })
        .collect()
}

/// A cell of the map: the contact ε, the phase R = φ_c/φ₀ and the cell's index in the whole grid
/// (which selects its noise stream).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Contact position ε (s at the object), in (s_tip, 1).
    pub contact: f64,
    /// Phase R = φ_c/φ₀, in (−1, 1): −1 at the start of the protraction, 1 at its end.
    pub phase: f64,
    /// Position in the whole grid (row-major over contact then phase, see [`Grid::cells`]).
    pub index: u64,
}

/// The outcome of one cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellResult {
    /// The cell.
    pub cell: Cell,
    /// τ_M (s): delay until M > k·σ_w; `None` when undetected.
    pub tau_total_s: Option<f64>,
    /// τ_M̃ (s): delay until M̃ > k·σ_M̃; `None` when undetected.
    pub tau_filtered_s: Option<f64>,
}

/// A rectangular grid of contacts × phases.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Contact positions ε.
    pub contacts: Vec<f64>,
    /// Phases R = φ_c/φ₀.
    pub phases: Vec<f64>,
}

impl Grid {
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.contacts.len() * self.phases.len()
    }

    /// True when the grid has no cell.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every cell, contact-major: index = i_contact · n_phases + i_phase.
    pub fn cells(&self) -> Vec<Cell> {
        let np = self.phases.len();
        self.contacts
            .iter()
            .enumerate()
            .flat_map(|(i, &contact)| {
                self.phases.iter().enumerate().map(move |(j, &phase)| Cell {
                    contact,
                    phase,
                    index: (i * np + j) as u64,
                })
            })
            .collect()
    }

    /// The `i`-th of `n` contiguous blocks of [`Grid::cells`] (1 ≤ i ≤ n): cells
    /// ⌊(i−1)·len/n⌋ .. ⌊i·len/n⌋, so that the n shards cover the grid once, in order, and differ in
    /// size by at most one cell. Each cell keeps its index in the whole grid (its noise stream), so
    /// the shards of a map, merged, are the map computed at once. The CLI's `--shard i/n` and the
    /// Python package's Dask sweep both split by this rule.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming `shard` unless 1 ≤ i ≤ n.
    pub fn shard(&self, i: usize, n: usize) -> crate::Result<Vec<Cell>> {
        if n == 0 || i == 0 || i > n {
            return Err(crate::Error::invalid(
                "shard",
                format!("{i}/{n}"),
                "i/n with 1 <= i <= n",
            ));
        }
        let all = self.cells();
        let (lo, hi) = ((i - 1) * all.len() / n, i * all.len() / n);
        Ok(all[lo..hi].to_vec())
    }
}
