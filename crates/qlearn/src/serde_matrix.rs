//! Serde support for fixed-size weight matrices `[[f32; COLUMNS]; ROWS]`.
//!
//! serde derives arrays only up to 32 elements and only for literal lengths, so a struct
//! generic over its matrix shape cannot derive them. Use with
//! `#[serde(with = "qlearn::serde_matrix")]`: a matrix is written as a tuple of rows, each a
//! tuple of reals (row-major, as it is stored), and read back without a heap. The Kohonen map
//! of the `som` crate uses it too, so every network of the project serialises its weights the
//! same way.

use serde::{Deserializer, Serializer, ser::SerializeTuple};
use serde_big_array::{Array, BigArray};

/// Writes `matrix` as a tuple of `ROWS` tuples of `COLUMNS` reals.
pub fn serialize<S, const COLUMNS: usize, const ROWS: usize>(
    matrix: &[[f32; COLUMNS]; ROWS],
    serializer: S,
) -> Result<S::Ok, S::Error>
where
    S: Serializer,
{
    let mut rows = serializer.serialize_tuple(ROWS)?;
    for row in matrix {
        // `Array` is serde-big-array's array newtype: a row of any length as a tuple.
        rows.serialize_element(&Array(*row))?;
    }
    rows.end()
}

/// Reads back what [`serialize`] wrote; a wrong number of rows or columns is an error.
pub fn deserialize<'de, D, const COLUMNS: usize, const ROWS: usize>(
    deserializer: D,
) -> Result<[[f32; COLUMNS]; ROWS], D::Error>
where
    D: Deserializer<'de>,
{
    let rows: [Array<f32, COLUMNS>; ROWS] = BigArray::deserialize(deserializer)?;
    Ok(rows.map(|row| row.0))
}
