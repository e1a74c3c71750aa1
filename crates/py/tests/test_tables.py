"""The result tables are float64 and int64 columns (bool and str where they are flags and
names), each indicator the shortest decimal of the 32-bit value the core computed."""

from __future__ import annotations

import numpy as np

import khepera_rl as k


def assert_columns(table: dict[str, np.ndarray], shortest: bool = True) -> None:
    for name, column in table.items():
        assert column.dtype.kind in "fiUb", (name, column.dtype)
        if column.dtype.kind == "f" and not shortest:
            assert column.dtype == np.float64, name
        elif column.dtype.kind == "f":
            assert column.dtype == np.float64, name
            # Shortest decimals: each value prints as the float32 it was computed as.
            for v in column[:50]:
                if np.isfinite(v):
                    assert repr(float(v)) == repr(float(str(np.float32(v)))), (name, v)
        if column.dtype.kind == "i":
            assert column.dtype == np.int64, name


def test_run_and_train_tables_are_float64_and_int64() -> None:
    results = k.run("qtable", seeds=[1, 2], iterations=100, test_moves=50, record_trace=True)
    for table in (results, results.curves, results.traces):
        assert_columns(table)
    assert results["seed"].dtype == np.int64
    assert float(results["l_plus"][0]) == float(str(np.float32(results["l_plus"][0])))
    trained = k.Learner("som", seed=1).train(iterations=50, test_moves=20)
    assert_columns(trained)
    assert_columns(k.run("braitenberg", seeds=[3], steps=100))


def test_comparison_tables_are_float64_and_int64() -> None:
    c = k.compare(["qtable"], runs=2, budget=100, every=50, test_moves=10)
    assert_columns(c.cells)
    # The rows and curves hold statistics computed in float64 (means, spreads, quartiles).
    assert_columns(c, shortest=False)
    assert_columns(c.curves, shortest=False)
    verdict = k.judge("braitenberg", test_moves=10)
    assert repr(verdict["l_plus"]) == repr(float(str(np.float32(verdict["l_plus"]))))


def test_a_seed_beyond_int64_stays_unsigned() -> None:
    results = k.run("braitenberg", seeds=[2**64 - 1], steps=10)
    assert results["seed"].dtype == np.uint64 and int(results["seed"][0]) == 2**64 - 1


def test_the_cells_have_the_columns_and_values_of_the_cli_csv(tmp_path) -> None:  # type: ignore[no-untyped-def]
    import csv

    from cli import khepera

    settings = ["--runs", "2", "--budget", "100", "--every", "50", "--test-moves", "10",
                "--seed", "3"]
    khepera("compare", "--learners", "qtable,som", *settings, "--csv", str(tmp_path / "c.csv"))
    with open(tmp_path / "c.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    cells = k.compare(["qtable", "som"], runs=2, budget=100, every=50, test_moves=10, seed=3,
                      curves=False).cells
    header = list(rows[0])
    assert [c for c in cells if c in header] == header  # every CSV column, in its order
    assert len(rows) == cells.num_rows
    for i, row in enumerate(rows):
        for name, text in row.items():
            value = cells[name][i]
            if name == "moves_to_learn" and text == "never":
                assert np.isnan(value), (i, name)
            elif text == "" or cells[name].dtype.kind in "Ub":
                assert str(value).lower() == text.lower() or (text == "" and np.isnan(value)), (
                    i, name, value, text)
            else:
                assert float(text) == value, (i, name, value, text)


def test_the_default_comparison_is_the_golden_csv() -> None:
    """`compare()` with its defaults has the numbers of the CLI's golden `compare --csv`
    (crates/cli/tests/golden/compare.csv: 30 seeds of every learner and reference in a4)."""
    import csv
    from pathlib import Path

    fixture = Path(__file__).parents[2] / "cli" / "tests" / "golden" / "compare.csv"
    with open(fixture, newline="") as f:
        rows = list(csv.DictReader(f))
    cells = k.compare(curves=False).cells
    assert len(rows) == cells.num_rows == 330
    for i, row in enumerate(rows):
        for name, text in row.items():
            value = cells[name][i]
            if text == "never" or (text == "" and cells[name].dtype.kind == "f"):
                assert np.isnan(value), (i, name, value, text)
            elif cells[name].dtype.kind in "Ub":
                assert str(value).lower() == text, (i, name, value, text)
            else:
                assert float(text) == value, (i, name, value, text)
