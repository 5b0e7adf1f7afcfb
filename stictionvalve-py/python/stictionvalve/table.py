"""Columns of a CSV, Parquet or Excel record, read for the commands: every failure is a ValueError
whose one line names the file, and where it can, the column and the row.

Historian exports are read as they come: an Excel workbook's first sheet (.xlsx, the [excel]
extra), a CSV separated by commas, semicolons or tabs, with decimal commas where the separator
is not a comma (a European locale's export), numbers with their thousands grouped ("8,625.61",
or 8.625,61 with decimal commas), day-first dates (18.12.2026 06:00:00), text in
UTF-8, UTF-16 (Excel's "Unicode text") or a Windows code page, units or description lines under
the header (skipped and said), and, for `detect`, a historian's status text in a column of
numbers ("I/O Timeout", "Bad Input", "Shutdown") read as a gap and said."""

import codecs
from collections import Counter
import math
from pathlib import Path
import re

import numpy as np

SEPARATORS = (",", ";", "\t")
EXCEL = (".xlsx", ".xlsm")
# A cell that is a number written with a decimal comma, or with a decimal point.
DECIMAL_COMMA = re.compile(r"^[-+]?\d*,\d+(?:[eE][-+]?\d+)?$")
DECIMAL_POINT = re.compile(r"^[-+]?\d*\.\d+(?:[eE][-+]?\d+)?$")
# A number with its thousands grouped, as a spreadsheet formats one for the screen and its CSV
# export keeps: "8,625.61" in a file whose decimal mark is a point, "8.625,61" (or "8.625") in
# one whose mark is a comma. The other mark is the group's, and groups are of three digits.
GROUPED = {".": re.compile(r"^[-+]?[1-9]\d{0,2}(?:,\d{3})+(?:\.\d*)?$"),
           ",": re.compile(r"^[-+]?[1-9]\d{0,2}(?:\.\d{3})+(?:,\d*)?$")}
# A day-first date as historians of a European locale write it: 18.12.2026 or 18.12.26.
DOTTED_DATE = re.compile(r"^\s*\d{1,2}\.\d{1,2}\.\d{2,4}")
# A column is read as numbers with a few status texts when at least this share of its filled
# cells are numbers; below it, it is text (a wrong column) and refused.
NUMBERS_AT_LEAST = 0.5
# At most this many lines under the header may be units or descriptions ("s", "%", "m3/h").
LINES_UNDER_HEADER_AT_MOST = 3


def read_parquet_without_threads(path):
    """A Parquet file or folder as a DataFrame, read on this thread alone. Arrow's thread pool,
    once started, can abort the interpreter at exit (`terminate called without an active
    exception`, apache/arrow#34314): a command that read a file and then exited 2 on a bad
    column was seen to end in SIGABRT under load. A historian record is small; threads buy
    nothing here."""
    import pyarrow.parquet as pq

    return pq.read_table(str(path), use_threads=False).to_pandas(use_threads=False)


def read_workbook(path):
    """The first sheet of an Excel workbook, its first row the header (openpyxl: the [excel]
    extra), units lines under it skipped. Excel's dates arrive as time stamps, a status text as
    text."""
    import pandas as pd

    return read_past_lines_under_header(
        lambda lines: pd.read_excel(path, sheet_name=0, engine="openpyxl", skiprows=lines),
        header=0, decimal=".")


def read_past_lines_under_header(read, header, decimal):
    """The table `read(lines skipped)` gives, with the units lines under its header (0-based
    file line `header`; `lines_under_header`) read again as skipped: a re-read, not rows
    dropped, so each column's type is inferred from its values alone. attrs: the file's line of
    the first row, and the skipped lines to say."""
    before = list(range(header))
    table = read(before)
    under = lines_under_header(table, decimal)
    if under:
        said = _said_lines(table, under, header + 2)
        table = read(before + list(range(header + 1, header + 1 + under)))
        table.attrs["lines_under_header"] = said
    table.attrs["first_line"] = header + 2 + under
    return table


def csv_encoding(path):
    """The text encoding of a CSV file: the one its byte-order mark names (UTF-8, or UTF-16 as
    Excel's "Unicode text" writes), UTF-8 when it decodes so, else Windows-1252 (the Western
    European Windows code page, in which a German historian writes "Durchflu\u00df" and
    "\u00b0C"), and Latin-1 for the few bytes Windows-1252 leaves undefined."""
    raw = Path(path).read_bytes()
    if raw.startswith(codecs.BOM_UTF8):
        return "utf-8-sig"
    if raw.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        return "utf-16"
    for encoding in ("utf-8", "cp1252"):
        try:
            raw.decode(encoding)
            return encoding
        except UnicodeDecodeError:
            pass
    return "latin-1"


def _holds_data(value, decimal):
    """Whether a cell is a value rather than a units or description text: a number (or a
    number written as text), a time stamp, or a date written as text (with digits: pandas
    alone reads "May" and "now" as dates)."""
    import warnings

    import pandas as pd

    if not isinstance(value, str) or number_in_text(value, decimal) is not None:
        return True
    text = value.strip()
    if not any(character.isdigit() for character in text):
        return False
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        try:
            pd.Timestamp(text)
            return True
        except (ValueError, TypeError, OverflowError):
            return False


def number_in_text(text, decimal):
    """The number a CSV's text cell writes in the file's decimal mark, its thousands grouped
    or not ("8,625.61" or "8625.61" where the mark is a point), or None for a text that is no
    number ("I/O Timeout", "nan"; "8,625.61" where the mark is a comma). Infinity is a
    number, which the gaps' note counts apart."""
    text = text.strip()
    if "_" in text:  # float() reads "1_000"; no export writes it
        return None
    if GROUPED[decimal].match(text):
        text = text.replace("," if decimal == "." else ".", "")
    try:
        number = float(text.replace(",", ".") if decimal == "," else text)
    except ValueError:
        return None
    return None if math.isnan(number) else number


def _filled(row):
    """The cells of a row that are not empty (NaN)."""
    return [v for v in row if not (isinstance(v, float) and np.isnan(v))]


def lines_under_header(table, decimal):
    """How many of the first rows hold text and not one value (a historian's units or
    description lines: "s", "%", "m3/h"), at most LINES_UNDER_HEADER_AT_MOST, and only when a
    row holding a value follows them."""
    count = 0
    for row in range(min(LINES_UNDER_HEADER_AT_MOST, len(table) - 1)):
        cells = _filled(table.iloc[row])
        if not cells or any(_holds_data(v, decimal) for v in cells):
            break
        count += 1
    if count and not any(_holds_data(v, decimal) for v in _filled(table.iloc[count])):
        return 0
    return count


def _said_lines(table, count, first_line):
    """[(file line, texts)] of the first `count` rows, for the commands to say."""
    return [(first_line + row, [str(v).strip() for v in table.iloc[row] if isinstance(v, str)])
            for row in range(count)]


def lines_under_header_note(table):
    """One sentence on the units or description lines skipped under the header, or None."""
    said = table.attrs.get("lines_under_header")
    if not said:
        return None
    rows = ", ".join(str(line) for line, _ in said)
    texts = ", ".join(repr(t) for _, texts in said for t in texts[:6])
    many = len(said) > 1
    return (f"row{'s' if many else ''} {rows} of the file hold{'' if many else 's'} text and no "
            f"value ({texts}): units or a description under the header, not read as samples")


def csv_format(path, encoding="utf-8"):
    """(separator, decimal mark, lines to skip) of a CSV file from its first lines: the
    separator the header holds most of (a comma on a tie) or the one an Excel "sep=;" line
    names, and a decimal comma when the file is not separated by commas and its numbers are
    written with commas and never with points."""
    with open(path, encoding=encoding, errors="replace") as file:
        lines = [line for _, line in zip(range(50), file) if line.strip()]
    if not lines:
        return ",", ".", 0
    skip = 0
    if lines[0].strip().lower().startswith("sep=") and len(lines[0].strip()) == 5:
        named, skip, lines = lines[0].strip()[4], 1, lines[1:]
        if not lines:
            return named, ".", skip
    if skip:
        separator = named
    else:
        counts = Counter({separator: lines[0].count(separator) for separator in SEPARATORS})
        separator = max(SEPARATORS, key=lambda s: (counts[s], s == ","))
    cells = [cell.strip().strip('"') for line in lines[1:] for cell in line.split(separator)]
    comma = (separator != "," and any(DECIMAL_COMMA.match(cell) for cell in cells)
             and not any(DECIMAL_POINT.match(cell) for cell in cells))
    return separator, "," if comma else ".", skip


def read_csv(path):
    """A CSV file as a DataFrame, in its encoding, separator and decimal mark, names and cells
    stripped of the spaces a "t, OP, PV" header puts before them, units lines under the
    header skipped (`lines_under_header`)."""
    import pandas as pd

    encoding = csv_encoding(path)
    separator, decimal, skip = csv_format(path, encoding)
    table = read_past_lines_under_header(
        lambda lines: pd.read_csv(path, skiprows=lines, sep=separator, decimal=decimal,
                                  encoding=encoding, skipinitialspace=True),
        header=skip, decimal=decimal)
    table.columns = [c.strip() if isinstance(c, str) else c for c in table.columns]
    table.attrs["decimal"] = decimal
    return table


def read_table(path):
    import pandas as pd

    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{path}: is a folder, not a CSV or Parquet file")
    if not path.exists():
        raise ValueError(f"{path}: no such file")
    suffix = path.suffix.lower()
    if suffix == ".xls":
        raise ValueError(f"{path}: an Excel 97-2003 workbook: save it as .xlsx or CSV")
    if suffix in EXCEL:
        from .extras import require

        require("excel", f"reading {path.name}")
    try:
        if suffix in (".parquet", ".pq"):
            table = read_parquet_without_threads(path)
        elif suffix in EXCEL:
            table = read_workbook(path)
        else:
            table = read_csv(path)
    except pd.errors.EmptyDataError:
        raise ValueError(f"{path}: the file is empty (no columns)") from None
    except (OSError, ValueError, pd.errors.ParserError) as error:
        kind = ("Parquet" if suffix in (".parquet", ".pq") else "Excel" if suffix in EXCEL
                else "CSV")
        first = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise ValueError(f"{path}: not a readable {kind} file ({first})") from None
    except Exception as error:  # pyarrow's and zipfile's own errors are not ValueErrors
        kind = "Excel file" if suffix in EXCEL else "file"
        raise ValueError(f"{path}: not a readable {kind} ({type(error).__name__}: "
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


COLUMNS_LISTED = 20


def _alternatives(name, table):
    """What a missing column's message offers: the names that differ from it in case or spaces
    alone, or the closest ones ("did you mean"), and the columns there (the first
    COLUMNS_LISTED of an export of many tags)."""
    import difflib

    names = [str(c) for c in table.columns]
    same = [n for n in names if n.strip().casefold() == name.strip().casefold()]
    close = same or difflib.get_close_matches(name, names, n=3, cutoff=0.6)
    meant = f"; did you mean {' or '.join(map(repr, close))}?" if close else ""
    listed = ", ".join(names[:COLUMNS_LISTED])
    more = f" and {len(names) - COLUMNS_LISTED} more" if len(names) > COLUMNS_LISTED else ""
    return f"{meant} (columns: {listed}{more})"


def _numbers_written_as_text(table, column):
    """A CSV's column with its text cells that write numbers read as numbers: pandas leaves
    a column as text when a cell in it is a status text, a number with its thousands grouped,
    or (in a file with decimal commas) both, and then every decimal comma with it."""
    decimal = table.attrs.get("decimal")
    if decimal is None or column.dtype != object:
        return column

    def read(value):
        number = number_in_text(value, decimal) if isinstance(value, str) else None
        return value if number is None else number

    return column.map(read)


def numeric_column(table, path, name, role):
    """Column `name` as float64; refuses text, booleans and time stamps by column and row."""
    values, _ = numbers_and_statuses(table, path, name, role, statuses_as_gaps=False)
    return values


def numbers_and_statuses(table, path, name, role, statuses_as_gaps):
    """(column `name` as float64, [(text, count, first file row)] of its text cells). With
    `statuses_as_gaps`, a column mostly of numbers reads its text cells (a historian's status
    such as "I/O Timeout") as NaN, gaps; otherwise, and in a column mostly of text, the first
    text cell is refused by row. Booleans and time stamps are refused."""
    import pandas as pd

    if name not in table.columns:
        raise ValueError(f"{path}: no column {name!r} for {role}{_alternatives(name, table)}")
    column = table[name]
    if pd.api.types.is_bool_dtype(column):
        raise ValueError(f"{path}: column {name!r} ({role}) holds true/false values, not numbers")
    if pd.api.types.is_datetime64_any_dtype(column):
        raise ValueError(f"{path}: column {name!r} ({role}) holds time stamps: give it as the "
                         "time column (--time)")
    first_line = table.attrs.get("first_line", 2)
    values = pd.to_numeric(_numbers_written_as_text(table, column), errors="coerce")
    rows = np.flatnonzero((values.isna() & column.notna()).to_numpy())
    if rows.size == 0:
        return values.to_numpy(dtype=np.float64), []
    read = int(values.notna().sum())
    if not statuses_as_gaps or read < NUMBERS_AT_LEAST * (read + rows.size):
        raise ValueError(f"{path}: column {name!r} ({role}), row {rows[0] + first_line} "
                         f"of the file: {column.iloc[rows[0]]!r} is not a number")
    texts = [str(column.iloc[row]).strip() for row in rows]
    firsts = {}
    for text, row in zip(texts, rows):
        firsts.setdefault(text, int(row) + first_line)
    statuses = [(text, count, firsts[text]) for text, count in Counter(texts).most_common()]
    return values.to_numpy(dtype=np.float64), statuses


# Numbers in a time column are seconds, but for two forms a spreadsheet or a historian's API
# writes: Excel's serial days (1970-2100 is 25569-73051, steps of an hour or less: as seconds,
# stamps 7-20 hours into a day 24 or more times a second) and milliseconds since 1970 (beyond
# 1e11, which as seconds would be after the year 5000).
EXCEL_SERIAL_DAYS = (25569.0, 73051.0)
EXCEL_STEP_AT_MOST = 1 / 24
EPOCH_MILLISECONDS_ABOVE = 1e11


def numeric_times(values):
    """(seconds, None) of a time column of numbers, or (seconds, how they were read) when they
    are Excel's serial days or milliseconds since 1970."""
    finite = values[np.isfinite(values)]
    if finite.size < 2:
        return values, None
    step = float(np.median(np.abs(np.diff(finite))))
    low, high = EXCEL_SERIAL_DAYS
    if low <= finite.min() and finite.max() <= high and 0 < step <= EXCEL_STEP_AT_MOST:
        seconds = (values - low) * 86400.0
        # Excel shows ten digits or so, 46000.12346: under a second's jitter, so stamps whole
        # seconds apart are rounded back to them (unless that would make two the same).
        rounded = np.round(seconds)
        if np.all(np.diff(rounded[np.isfinite(rounded)]) >= 1.0):
            seconds = rounded
        step = float(np.median(np.abs(np.diff(seconds[np.isfinite(seconds)]))))
        return seconds, (f"Excel's serial days (from {low:.0f}, 1 January 1970), read as "
                         f"{step:.4g} s a step")
    if finite.min() > EPOCH_MILLISECONDS_ABOVE:
        return values / 1000.0, (f"milliseconds since 1970, read as {step / 1000.0:.4g} s a "
                                 "step")
    return values, None


def time_column(table, path, name):
    """(column `name` as seconds (numbers) or datetime64 (text or time stamps), how numbers
    that are not seconds were read or None)."""
    import pandas as pd

    if name not in table.columns:
        raise ValueError(f"{path}: no time column {name!r}{_alternatives(name, table)}")
    column = table[name]
    if isinstance(column.dtype, pd.DatetimeTZDtype):
        return column.dt.tz_convert(None).to_numpy(dtype="datetime64[ns]"), None
    if pd.api.types.is_datetime64_any_dtype(column):
        return column.to_numpy(dtype="datetime64[ns]"), None
    if column.dtype == object:
        numbers = pd.to_numeric(_numbers_written_as_text(table, column), errors="coerce")
        if numbers.notna().sum() == column.notna().sum():
            column = numbers  # seconds written with their thousands grouped: "1,234"
    if pd.api.types.is_numeric_dtype(column) and not pd.api.types.is_bool_dtype(column):
        seconds, read = numeric_times(column.to_numpy(dtype=np.float64))
        return seconds, (f"the time column {name!r} holds {read}" if read else None)
    stamps = parsed_times(column)
    bad = stamps.isna()
    if bad.any():
        row = int(np.flatnonzero(bad.to_numpy())[0])
        line = row + table.attrs.get("first_line", 2)
        raise ValueError(f"{path}: time column {name!r}, row {line} of the file: "
                         f"{column.iloc[row]!r} is not a time")
    return stamps.to_numpy(dtype="datetime64[ns]"), None


def parsed_times(column):
    """Text stamps as datetime64: day-first when written with dots (18.12.2026), else as pandas
    reads them, and day-first when that leaves a stamp unread (13/12/2026 is no month-first
    date). pandas alone reads 05.12.2026 as 12 May, and a record over midnight then jumps a
    month."""
    import warnings

    import pandas as pd

    first = next((str(v) for v in column if isinstance(v, str) and v.strip()), "")
    orders = (True, False) if DOTTED_DATE.match(first) else (False, True)
    best = None
    for dayfirst in orders:
        with warnings.catch_warnings():
            # pandas warns when it guesses a format element by element; the result is checked.
            warnings.simplefilter("ignore", UserWarning)
            # In UTC: stamps with offsets (+02:00, then +01:00 after daylight saving ends) are
            # one clock; stamps without are read as they are.
            stamps = pd.to_datetime(column, errors="coerce", dayfirst=dayfirst,
                                    utc=True).dt.tz_localize(None)
        if not stamps.isna().any():
            return stamps
        if best is None or stamps.isna().sum() < best.isna().sum():
            best = stamps
    return best
