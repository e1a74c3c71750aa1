//! The `khepera` command.
fn main() {}
