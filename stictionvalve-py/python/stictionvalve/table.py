"""Columns of a CSV or Parquet record, read for the commands: every failure is a ValueError
whose one line names the file, and where it can, the column and the row."""

from pathlib import Path

import numpy as np


def read_parquet_without_threads(path):
    """A Parquet file or folder as a DataFrame, read on this thread alone. Arrow's thread pool,
    once started, can abort the interpreter at exit (`terminate called without an active
    exception`, apache/arrow#34314): a command that read a file and then exited 2 on a bad
    column was seen to end in SIGABRT under load. A historian record is small; threads buy
    nothing here."""
    import pyarrow.parquet as pq

    return pq.read_table(str(path), use_threads=False).to_pandas(use_threads=False)


def read_table(path):
    import pandas as pd

    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{path}: is a folder, not a CSV or Parquet file")
    if not path.exists():
        raise ValueError(f"{path}: no such file")
    try:
        if path.suffix.lower() in (".parquet", ".pq"):
            table = read_parquet_without_threads(path)
        else:
            table = pd.read_csv(path)
    except pd.errors.EmptyDataError:
        raise ValueError(f"{path}: the file is empty (no columns)") from None
    except (OSError, ValueError, pd.errors.ParserError) as error:
        kind = "Parquet" if path.suffix.lower() in (".parquet", ".pq") else "CSV"
        first = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise ValueError(f"{path}: not a readable {kind} file ({first})") from None
    except Exception as error:  # pyarrow's own errors are not ValueErrors
        raise ValueError(f"{path}: not a readable file ({type(error).__name__}: "
                         f"{str(error).splitlines()[0] if str(error) else ''})") from None
    names = [str(c) for c in table.columns]
    duplicated = sorted({n for n in names if names.count(n) > 1})
    # pandas renames a repeated CSV header "x" to "x.1": that is a duplicate too.
    renamed = sorted({n.rsplit(".", 1)[0] for n in names
                      if "." in n and n.rsplit(".", 1)[1].isdigit()
                      and n.rsplit(".", 1)[0] in names})
    if duplicated or renamed:
        raise ValueError(f"{path}: the column name {', '.join(map(repr, duplicated + renamed))}"
                         " appears more than once: which one is meant cannot be told")
    if len(table) == 0:
        raise ValueError(f"{path}: the file has a header but no rows")
    return table


def numeric_column(table, path, name, role):
    """Column `name` as float64; refuses text, booleans and time stamps by column and row."""
    import pandas as pd

    if name not in table.columns:
        raise ValueError(f"{path}: no column {name!r} for {role} (columns: "
                         f"{', '.join(map(str, table.columns))})")
    column = table[name]
    if pd.api.types.is_bool_dtype(column):
        raise ValueError(f"{path}: column {name!r} ({role}) holds true/false values, not numbers")
    if pd.api.types.is_datetime64_any_dtype(column):
        raise ValueError(f"{path}: column {name!r} ({role}) holds time stamps: give it as the "
                         "time column (--time)")
    values = pd.to_numeric(column, errors="coerce")
    bad = values.isna() & column.notna()
    if bad.any():
        row = int(np.flatnonzero(bad.to_numpy())[0])
        raise ValueError(f"{path}: column {name!r} ({role}), row {row + 2} of the file: "
                         f"{column.iloc[row]!r} is not a number")
    return values.to_numpy(dtype=np.float64)


def time_column(table, path, name):
    """Column `name` as seconds (numbers) or datetime64 (text or time stamps)."""
    import pandas as pd

    if name not in table.columns:
        raise ValueError(f"{path}: no time column {name!r} (columns: "
                         f"{', '.join(map(str, table.columns))})")
    column = table[name]
    if pd.api.types.is_datetime64_any_dtype(column):
        return column.to_numpy(dtype="datetime64[ns]")
    if pd.api.types.is_numeric_dtype(column) and not pd.api.types.is_bool_dtype(column):
        return column.to_numpy(dtype=np.float64)
    stamps = pd.to_datetime(column, errors="coerce")
    bad = stamps.isna()
    if bad.any():
        row = int(np.flatnonzero(bad.to_numpy())[0])
        raise ValueError(f"{path}: time column {name!r}, row {row + 2} of the file: "
                         f"{column.iloc[row]!r} is not a time")
    return stamps.to_numpy(dtype="datetime64[ns]")
