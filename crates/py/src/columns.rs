//! Rows to Python: a slice of `Serialize` rows ([`khepera_lab::rows`]) as a dict of numpy
//! columns, one per field, by a serde serializer that collects each field into a typed column.
//!
//! A column's dtype follows its field's type: float64 for `f32` and `f64` (an `f32` as the
//! shortest decimal that reads back to it, [`shortest_f64`]: `0.472`, not
//! `0.47200000286102295`), int64 for integers (uint64 when a `u64` value does not fit, so a
//! seed of 2^64 - 1 is shown as it is), bool, and numpy `U` strings for `&str`, `String` and
//! unit enum variants. An `Option` of a number is a float64 column, NaN where `None`.

use std::fmt;

use numpy::IntoPyArray;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::Serialize;
use serde::ser::{self, Impossible, SerializeStruct};

use crate::convert::shortest_f64;

/// `rows` as `{field: numpy column}`, in field order. With no row, the columns are empty,
/// with the dtypes `T::default()`'s fields give.
pub fn table<'py, T: Serialize + Default>(
    py: Python<'py>,
    rows: &[T],
) -> PyResult<Bound<'py, PyDict>> {
    let mut columns = Vec::new();
    match rows.is_empty() {
        true => collect(&mut columns, &T::default())?,
        false => rows.iter().try_for_each(|row| collect(&mut columns, row))?,
    }
    let table = PyDict::new(py);
    for column in columns {
        let len = if rows.is_empty() {
            0
        } else {
            column.values.len()
        };
        let array = column.array(py, len)?;
        table.set_item(column.name, array)?;
    }
    Ok(table)
}

/// `row` as `{field: Python scalar}`: a float, an int, a bool, a str, or `None` for a
/// missing option.
pub fn record<'py, T: Serialize>(py: Python<'py>, row: &T) -> PyResult<Bound<'py, PyDict>> {
    let mut columns = Vec::new();
    collect(&mut columns, row)?;
    dict(
        py,
        columns
            .into_iter()
            .map(|c| {
                let value = match &c.values[0] {
                    Value::Float(v) => v.into_pyobject(py)?.into_any(),
                    Value::Int(v) => match i64::try_from(*v) {
                        Ok(n) => n.into_pyobject(py)?.into_any(),
                        Err(_) => u64::try_from(*v)
                            .map_err(|_| {
                                PyTypeError::new_err(format!("{}: {v} is out of range", c.name))
                            })?
                            .into_pyobject(py)?
                            .into_any(),
                    },
                    Value::Bool(v) => pyo3::types::PyBool::new(py, *v).to_owned().into_any(),
                    Value::Str(v) => v.into_pyobject(py)?.into_any(),
                    Value::Missing => py.None().into_bound(py),
                };
                Ok((c.name, value))
            })
            .collect::<PyResult<Vec<_>>>()?,
    )
}

/// A dict of already built values (tables, arrays, scalars), in `entries`' order.
pub fn dict<'py>(
    py: Python<'py>,
    entries: impl IntoIterator<Item = (&'static str, Bound<'py, PyAny>)>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (key, value) in entries {
        d.set_item(key, value)?;
    }
    Ok(d)
}

/// Adds `row`'s fields to `columns` (the first row names them).
fn collect<T: Serialize + ?Sized>(columns: &mut Vec<Column>, row: &T) -> PyResult<()> {
    let first = columns.is_empty();
    row.serialize(RowSerializer {
        columns,
        first,
        field: 0,
    })
    .map_err(|e| PyTypeError::new_err(format!("a result row cannot be a table row: {e}")))
}

/// One field's values over the rows.
struct Column {
    name: &'static str,
    /// The field is an `Option`: its column is float64, NaN where `None`.
    optional: bool,
    values: Vec<Value>,
}

#[derive(Debug, Clone, PartialEq)]
enum Value {
    Float(f64),
    Int(i128),
    Bool(bool),
    Str(String),
    Missing,
}

impl Column {
    /// The numpy array of the first `len` values.
    fn array<'py>(&self, py: Python<'py>, len: usize) -> PyResult<Bound<'py, PyAny>> {
        let values = &self.values[..len];
        let kind = self.values.first().cloned().unwrap_or(Value::Missing);
        let wrong = |v: &Value| {
            PyTypeError::new_err(format!(
                "column {}: {v:?} among values of another type",
                self.name
            ))
        };
        if self.optional || matches!(kind, Value::Float(_) | Value::Missing) {
            let floats = values
                .iter()
                .map(|v| match v {
                    Value::Float(x) => Ok(*x),
                    Value::Int(n) => Ok(*n as f64),
                    Value::Missing => Ok(f64::NAN),
                    other => Err(wrong(other)),
                })
                .collect::<PyResult<Vec<f64>>>()?;
            return Ok(floats.into_pyarray(py).into_any());
        }
        match kind {
            Value::Int(_) => {
                let ints = values
                    .iter()
                    .map(|v| match v {
                        Value::Int(n) => Ok(*n),
                        other => Err(wrong(other)),
                    })
                    .collect::<PyResult<Vec<i128>>>()?;
                let signed: Option<Vec<i64>> =
                    ints.iter().map(|&n| i64::try_from(n).ok()).collect();
                let unsigned: Option<Vec<u64>> =
                    ints.iter().map(|&n| u64::try_from(n).ok()).collect();
                match (signed, unsigned) {
                    (Some(s), _) => Ok(s.into_pyarray(py).into_any()),
                    (None, Some(u)) => Ok(u.into_pyarray(py).into_any()),
                    (None, None) => Err(PyTypeError::new_err(format!(
                        "column {}: integers beyond both int64 and uint64",
                        self.name
                    ))),
                }
            }
            Value::Bool(_) => {
                let flags = values
                    .iter()
                    .map(|v| match v {
                        Value::Bool(b) => Ok(*b),
                        other => Err(wrong(other)),
                    })
                    .collect::<PyResult<Vec<bool>>>()?;
                Ok(flags.into_pyarray(py).into_any())
            }
            _ => {
                let strings = values
                    .iter()
                    .map(|v| match v {
                        Value::Str(s) => Ok(s.as_str()),
                        other => Err(wrong(other)),
                    })
                    .collect::<PyResult<Vec<&str>>>()?;
                py.import("numpy")?.getattr("array")?.call1((strings, "U"))
            }
        }
    }
}

/// Why a row could not be collected: it is not a struct of scalars.
#[derive(Debug)]
struct Error(String);

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Error {}

impl ser::Error for Error {
    fn custom<M: fmt::Display>(msg: M) -> Self {
        Self(msg.to_string())
    }
}

fn not_a(what: &str) -> Error {
    Error(format!(
        "{what} is not a column value (a number, bool or string)"
    ))
}

/// Serializes one row (a struct) into the columns.
struct RowSerializer<'a> {
    columns: &'a mut Vec<Column>,
    /// The first row: its fields add the columns.
    first: bool,
    field: usize,
}

impl SerializeStruct for RowSerializer<'_> {
    type Ok = ();
    type Error = Error;

    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Error> {
        let (value, optional) = value.serialize(ValueSerializer)?;
        if self.first {
            self.columns.push(Column {
                name: key,
                optional,
                values: Vec::new(),
            });
        }
        let column = self
            .columns
            .get_mut(self.field)
            .filter(|c| c.name == key)
            .ok_or_else(|| Error(format!("field {key} is not where the first row had it")))?;
        column.values.push(value);
        self.field += 1;
        Ok(())
    }

    fn end(self) -> Result<(), Error> {
        Ok(())
    }
}

/// Only structs are rows.
macro_rules! not_a_row {
    ($($method:ident($($arg:ty),*)),* $(,)?) => {
        $(fn $method(self, $(_: $arg),*) -> Result<Self::Ok, Error> {
            Err(Error("a row is a struct".into()))
        })*
    };
}

impl<'a> ser::Serializer for RowSerializer<'a> {
    type Ok = ();
    type Error = Error;
    type SerializeSeq = Impossible<(), Error>;
    type SerializeTuple = Impossible<(), Error>;
    type SerializeTupleStruct = Impossible<(), Error>;
    type SerializeTupleVariant = Impossible<(), Error>;
    type SerializeMap = Impossible<(), Error>;
    type SerializeStruct = Self;
    type SerializeStructVariant = Impossible<(), Error>;

    fn is_human_readable(&self) -> bool {
        false
    }

    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, Error> {
        Ok(self)
    }

    not_a_row!(
        serialize_bool(bool),
        serialize_i8(i8),
        serialize_i16(i16),
        serialize_i32(i32),
        serialize_i64(i64),
        serialize_u8(u8),
        serialize_u16(u16),
        serialize_u32(u32),
        serialize_u64(u64),
        serialize_f32(f32),
        serialize_f64(f64),
        serialize_char(char),
        serialize_str(&str),
        serialize_bytes(&[u8]),
        serialize_none(),
        serialize_unit(),
        serialize_unit_struct(&'static str),
        serialize_unit_variant(&'static str, u32, &'static str),
    );

    fn serialize_some<T: Serialize + ?Sized>(self, _: &T) -> Result<(), Error> {
        Err(Error("a row is a struct".into()))
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: &T,
    ) -> Result<(), Error> {
        Err(Error("a row is a struct".into()))
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<(), Error> {
        Err(Error("a row is a struct".into()))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, Error> {
        Err(Error("a row is a struct".into()))
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, Error> {
        Err(Error("a row is a struct".into()))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, Error> {
        Err(Error("a row is a struct".into()))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, Error> {
        Err(Error("a row is a struct".into()))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, Error> {
        Err(Error("a row is a struct (flatten makes a map)".into()))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, Error> {
        Err(Error("a row is a struct".into()))
    }
}

/// Serializes one field's value: the value, and whether the field is an `Option`.
struct ValueSerializer;

type Field = (Value, bool);

impl ser::Serializer for ValueSerializer {
    type Ok = Field;
    type Error = Error;
    type SerializeSeq = Impossible<Field, Error>;
    type SerializeTuple = Impossible<Field, Error>;
    type SerializeTupleStruct = Impossible<Field, Error>;
    type SerializeTupleVariant = Impossible<Field, Error>;
    type SerializeMap = Impossible<Field, Error>;
    type SerializeStruct = Impossible<Field, Error>;
    type SerializeStructVariant = Impossible<Field, Error>;

    fn is_human_readable(&self) -> bool {
        false
    }

    fn serialize_bool(self, v: bool) -> Result<Field, Error> {
        Ok((Value::Bool(v), false))
    }
    fn serialize_i8(self, v: i8) -> Result<Field, Error> {
        Ok((Value::Int(v.into()), false))
    }
    fn serialize_i16(self, v: i16) -> Result<Field, Error> {
        Ok((Value::Int(v.into()), false))
    }
    fn serialize_i32(self, v: i32) -> Result<Field, Error> {
        Ok((Value::Int(v.into()), false))
    }
    fn serialize_i64(self, v: i64) -> Result<Field, Error> {
        Ok((Value::Int(v.into()), false))
    }
    fn serialize_u8(self, v: u8) -> Result<Field, Error> {
        Ok((Value::Int(v.into()), false))
    }
    fn serialize_u16(self, v: u16) -> Result<Field, Error> {
        Ok((Value::Int(v.into()), false))
    }
    fn serialize_u32(self, v: u32) -> Result<Field, Error> {
        Ok((Value::Int(v.into()), false))
    }
    fn serialize_u64(self, v: u64) -> Result<Field, Error> {
        Ok((Value::Int(v.into()), false))
    }
    fn serialize_f32(self, v: f32) -> Result<Field, Error> {
        Ok((Value::Float(shortest_f64(v)), false))
    }
    fn serialize_f64(self, v: f64) -> Result<Field, Error> {
        Ok((Value::Float(v), false))
    }
    fn serialize_char(self, v: char) -> Result<Field, Error> {
        Ok((Value::Str(v.to_string()), false))
    }
    fn serialize_str(self, v: &str) -> Result<Field, Error> {
        Ok((Value::Str(v.to_owned()), false))
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<Field, Error> {
        Ok((Value::Str(variant.to_owned()), false))
    }
    fn serialize_none(self) -> Result<Field, Error> {
        Ok((Value::Missing, true))
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<Field, Error> {
        match value.serialize(self)? {
            (Value::Str(_) | Value::Bool(_), _) => Err(not_a("an optional string or bool")),
            (v, _) => Ok((v, true)),
        }
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<Field, Error> {
        value.serialize(self)
    }

    fn serialize_bytes(self, _: &[u8]) -> Result<Field, Error> {
        Err(not_a("bytes"))
    }
    fn serialize_unit(self) -> Result<Field, Error> {
        Err(not_a("()"))
    }
    fn serialize_unit_struct(self, name: &'static str) -> Result<Field, Error> {
        Err(not_a(name))
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        name: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<Field, Error> {
        Err(not_a(name))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, Error> {
        Err(not_a("a sequence"))
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, Error> {
        Err(not_a("a tuple"))
    }
    fn serialize_tuple_struct(
        self,
        name: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, Error> {
        Err(not_a(name))
    }
    fn serialize_tuple_variant(
        self,
        name: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, Error> {
        Err(not_a(name))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, Error> {
        Err(not_a("a map"))
    }
    fn serialize_struct(
        self,
        name: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStruct, Error> {
        Err(not_a(name))
    }
    fn serialize_struct_variant(
        self,
        name: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, Error> {
        Err(not_a(name))
    }
}
