//! The neighbourhood of a self-organising map: its neurones on a rectangular grid.

use serde::{Deserialize, Serialize};

/// A map's neurones laid out row by row on a `columns × rows` grid; each neurone's neighbours
/// are its (up to) four orthogonal neighbours on the grid.
///
/// On a torus (`torus: true`) the grid wraps around at its edges, so that on a grid of at least
/// 3 × 3 every neurone has exactly four neighbours, as the paper's maps do (section 6.1: "we use
/// four neighbours per neurone"); a bounded grid gives corner neurones two and edge neurones
/// three. On grids narrower than 3 the wrapped neighbours coincide: each neighbour is listed
/// once and a neurone is never its own neighbour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// Neurones per row.
    pub columns: u16,
    /// Rows.
    pub rows: u16,
    /// Whether the edges wrap around.
    pub torus: bool,
}

/// The neighbours of one neurone: at most four indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Neighbours {
    indices: [usize; 4],
    len: usize,
}

impl Neighbours {
    /// The neighbours' indices, in the order left, right, up, down (those that exist).
    pub fn as_slice(&self) -> &[usize] {
        &self.indices[..self.len]
    }

    fn push(&mut self, neuron: usize, candidate: usize) {
        if candidate != neuron && !self.as_slice().contains(&candidate) && self.len < 4 {
            self.indices[self.len] = candidate;
            self.len += 1;
        }
    }
}

impl<'a> IntoIterator for &'a Neighbours {
    type Item = &'a usize;
    type IntoIter = core::slice::Iter<'a, usize>;

    fn into_iter(self) -> Self::IntoIter {
        self.as_slice().iter()
    }
}

impl Grid {
    /// A `columns × rows` torus.
    pub const fn torus(columns: u16, rows: u16) -> Self {
        Self {
            columns,
            rows,
            torus: true,
        }
    }

    /// A `columns × rows` grid without wrap-around.
    pub const fn bounded(columns: u16, rows: u16) -> Self {
        Self {
            columns,
            rows,
            torus: false,
        }
    }

    /// Number of neurones on the grid.
    pub const fn len(&self) -> usize {
        self.columns as usize * self.rows as usize
    }

    /// Whether the grid has no neurone.
    pub const fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The (column, row) of `neuron` (row-major numbering).
    pub const fn position(&self, neuron: usize) -> (usize, usize) {
        let columns = if self.columns == 0 {
            1
        } else {
            self.columns as usize
        };
        (neuron % columns, neuron / columns)
    }

    /// The neurone at (`column`, `row`).
    pub const fn index(&self, column: usize, row: usize) -> usize {
        row * self.columns as usize + column
    }

    /// The neighbours of `neuron`: none if it is not on the grid.
    pub fn neighbours(&self, neuron: usize) -> Neighbours {
        let mut n = Neighbours {
            indices: [0; 4],
            len: 0,
        };
        if neuron >= self.len() {
            return n;
        }
        let (columns, rows) = (usize::from(self.columns), usize::from(self.rows));
        let (c, r) = self.position(neuron);
        // One step along an axis of `size` cells: wrapped on a torus, dropped past an edge.
        let step = |at: usize, size: usize, forward: bool| -> Option<usize> {
            match (forward, self.torus) {
                (false, _) if at > 0 => Some(at - 1),
                (false, true) => Some(size - 1),
                (true, _) if at + 1 < size => Some(at + 1),
                (true, true) => Some(0),
                _ => None,
            }
        };
        for forward in [false, true] {
            if let Some(c2) = step(c, columns, forward) {
                n.push(neuron, self.index(c2, r));
            }
        }
        for forward in [false, true] {
            if let Some(r2) = step(r, rows, forward) {
                n.push(neuron, self.index(c, r2));
            }
        }
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_neurone_of_a_4_by_4_torus_has_four_distinct_neighbours() {
        let g = Grid::torus(4, 4);
        assert_eq!(g.len(), 16);
        for i in 0..16 {
            let n = g.neighbours(i);
            assert_eq!(n.as_slice().len(), 4, "neurone {i}");
            assert!(!n.as_slice().contains(&i));
            // Symmetric: i is a neighbour of each of its neighbours.
            for &j in &n {
                assert!(g.neighbours(j).as_slice().contains(&i));
            }
        }
        // Neurone 0 (top left) wraps to the right end of its row and the bottom of its column.
        assert_eq!(g.neighbours(0).as_slice(), &[3, 1, 12, 4]);
        assert_eq!(g.neighbours(5).as_slice(), &[4, 6, 1, 9]);
        assert_eq!(g.neighbours(15).as_slice(), &[14, 12, 11, 3]);
    }

    #[test]
    fn a_bounded_grid_drops_the_missing_neighbours() {
        let g = Grid::bounded(4, 4);
        assert_eq!(g.neighbours(0).as_slice(), &[1, 4]);
        assert_eq!(g.neighbours(1).as_slice(), &[0, 2, 5]);
        assert_eq!(g.neighbours(5).as_slice(), &[4, 6, 1, 9]);
        assert_eq!(g.neighbours(15).as_slice(), &[14, 11]);
    }

    #[test]
    fn narrow_and_degenerate_grids() {
        // On a 2-wide torus left and right are the same neurone: listed once.
        assert_eq!(Grid::torus(2, 1).neighbours(0).as_slice(), &[1]);
        // A single neurone has no neighbour, not itself.
        assert!(Grid::torus(1, 1).neighbours(0).as_slice().is_empty());
        // A ring.
        assert_eq!(Grid::torus(5, 1).neighbours(0).as_slice(), &[4, 1]);
        // Off the grid.
        assert!(Grid::torus(4, 4).neighbours(16).as_slice().is_empty());
        assert!(Grid::torus(0, 0).neighbours(0).as_slice().is_empty());
    }
}
