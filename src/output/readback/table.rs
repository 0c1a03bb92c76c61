//! A CSV file of a figure folder read back without trusting it: the file
//! must be a regular file whose header holds exactly the columns gridnav
//! writes for its rows (each once, in any order), every record must have
//! one field per column, and every field is read through a checked
//! accessor that names the file, the line, the column, the value as read
//! and what was expected when it refuses it.
//!
//! Three liberties of hand-edited files are decided once, here, for every
//! file: a UTF-8 byte order mark at the start is skipped (spreadsheets
//! write one); blank lines are skipped wherever they stand (a record's
//! line is still its own line in the file); a number with a leading `+`
//! (`+0.28`) is refused, as gridnav never writes one, like any other text
//! that is not a number as gridnav writes it.

use std::collections::HashMap;
use std::io::Cursor;
use std::path::Path;

use csv::StringRecord;
use serde::Serialize;

use crate::error::{Error, Result};

/// The column names gridnav writes for rows of type `T`, in order: the
/// header of a CSV file of `T::default()`.
fn columns_of<T: Serialize + Default>() -> Result<Vec<String>> {
    let schema = |e: &dyn std::fmt::Display| Error::Syntax {
        file: "<schema>".into(),
        message: e.to_string(),
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(T::default()).map_err(|e| schema(&e))?;
    let bytes = w.into_inner().map_err(|e| schema(&e))?;
    let mut r = csv::Reader::from_reader(&bytes[..]);
    let head = r.headers().map_err(|e| schema(&e))?;
    Ok(head.iter().map(String::from).collect())
}

/// A CSV file opened for checked reading, its header already checked.
pub struct Table {
    file: String,
    reader: csv::Reader<Cursor<Vec<u8>>>,
    columns: HashMap<String, usize>,
    record: StringRecord,
}

impl Table {
    /// Opens `path`, a file of `T` rows.
    ///
    /// # Errors
    /// [`Error::Io`] when it is missing, unreadable or not a regular file
    /// (a folder, a device, a pipe); [`Error::Line`] for an empty file or a
    /// header that lacks, repeats or adds a column.
    pub fn open<T: Serialize + Default>(path: &Path) -> Result<Table> {
        Table::open_columns(path, &columns_of::<T>()?)
    }

    /// Opens `path`, a file whose header holds exactly the columns
    /// `expected` (in any order).
    ///
    /// # Errors
    /// As [`Table::open`].
    pub fn open_columns(path: &Path, expected: &[String]) -> Result<Table> {
        Table::open_with(path, |file, head| check_header(file, head, expected))
    }

    /// Opens `path`, its header's columns mapped to field indices by
    /// `columns` (given the file's name and the header), which refuses a
    /// header it does not take.
    fn open_with(
        path: &Path,
        columns: impl FnOnce(&str, &StringRecord) -> Result<HashMap<String, usize>>,
    ) -> Result<Table> {
        let file = path.display().to_string();
        let mut reader = reader(path)?;
        let head = match reader.headers() {
            Ok(head) => head.clone(),
            Err(e) => return Err(csv_error(&file, reader.get_ref().get_ref(), &e)),
        };
        let columns = columns(&file, &head)?;
        Ok(Table {
            file,
            reader,
            columns,
            record: StringRecord::new(),
        })
    }

    /// Opens `path`, a file written by hand or by another tool, whose
    /// header must name each of the columns `required` (names trimmed of
    /// spaces, none twice), beside any others.
    ///
    /// # Errors
    /// As [`Table::open`]; [`Error::Line`] at line 1 for a header without
    /// one of `required` or with a name twice.
    pub fn open_requiring(path: &Path, required: &[&str]) -> Result<Table> {
        Table::open_with(path, |file, head| required_columns(file, head, required))
    }

    /// Opens `path` as [`Table::open`] does, or `None` when there is no
    /// such file.
    ///
    /// # Errors
    /// As [`Table::open`].
    pub fn open_optional<T: Serialize + Default>(path: &Path) -> Result<Option<Table>> {
        match std::fs::symlink_metadata(path) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            _ => Table::open::<T>(path).map(Some),
        }
    }

    /// The next record, or `None` at the end.
    ///
    /// # Errors
    /// [`Error::Line`] for a record that is not UTF-8 text or has another
    /// number of fields than the header.
    pub fn next(&mut self) -> Result<Option<Record<'_>>> {
        let more = self
            .reader
            .read_record(&mut self.record)
            .map_err(|e| csv_error(&self.file, self.reader.get_ref().get_ref(), &e))?;
        if !more {
            return Ok(None);
        }
        let line = self.line();
        if self.record.len() != self.columns.len() {
            return Err(Error::Line {
                file: self.file.clone(),
                line,
                message: format!(
                    "{} fields, expected {} (one for each column of the header)",
                    self.record.len(),
                    self.columns.len()
                ),
            });
        }
        Ok(Some(Record {
            file: &self.file,
            line,
            columns: &self.columns,
            fields: &self.record,
        }))
    }

    /// The line the record just read begins on.
    fn line(&self) -> usize {
        line_of(self.reader.get_ref().get_ref(), self.record.position())
    }

    /// Every record made into a row by `row`, in order.
    ///
    /// # Errors
    /// As [`Table::next`] and `row`.
    pub fn rows<T>(&mut self, mut row: impl FnMut(&Record<'_>) -> Result<T>) -> Result<Vec<T>> {
        let mut out = Vec::new();
        while let Some(r) = self.next()? {
            out.push(row(&r)?);
        }
        Ok(out)
    }

    /// The one record under the header, made into a row by `row`.
    ///
    /// # Errors
    /// [`Error::Line`] when there is no row or more than one; as `row`.
    pub fn single<T>(&mut self, row: impl FnOnce(&Record<'_>) -> Result<T>) -> Result<T> {
        let value = match self.next()? {
            Some(r) => row(&r)?,
            None => return Err(self.no_rows("one row")),
        };
        if let Some(line) = self.next()?.map(|r| r.line) {
            return Err(Error::Line {
                file: self.file.clone(),
                line,
                message: "a second row, expected one row under the header".into(),
            });
        }
        Ok(value)
    }

    /// The file's name as errors print it.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The error for a file without the rows it needs (`what`: "one row").
    pub fn no_rows(&self, what: &str) -> Error {
        Error::Line {
            file: self.file.clone(),
            line: 2,
            message: format!("no row under the header, expected {what}"),
        }
    }
}

/// The UTF-8 byte order mark.
const BOM: &[u8] = b"\xEF\xBB\xBF";

/// `raw` parsed as `T` if it is written as gridnav writes numbers: no
/// leading `+` (which Rust's parsers accept).
pub fn parse_plain<T: std::str::FromStr>(raw: &str) -> Option<T> {
    if raw.starts_with('+') {
        None
    } else {
        raw.parse().ok()
    }
}

/// A CSV reader of the bytes of `path`, which must be a regular file.
fn reader(path: &Path) -> Result<csv::Reader<Cursor<Vec<u8>>>> {
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    // Checked before opening: opening a pipe would wait for a writer, and
    // a device such as /dev/zero never ends.
    if !std::fs::metadata(path).map_err(io)?.is_file() {
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file (a folder, a device or a pipe)",
        )));
    }
    let mut bytes = std::fs::read(path).map_err(io)?;
    if bytes.starts_with(BOM) {
        // Skipped, with the line numbers as they were: the mark is no line.
        bytes.drain(..BOM.len());
    }
    Ok(csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(Cursor::new(bytes)))
}

/// Whether the header line of `path` (a regular file) has `column`.
///
/// # Errors
/// As [`Table::open`], for the header line only.
pub fn has_column(path: &Path, column: &str) -> Result<bool> {
    let mut r = reader(path)?;
    match r.headers() {
        Ok(head) => Ok(head.iter().any(|c| c == column)),
        Err(e) => Err(csv_error(
            &path.display().to_string(),
            r.get_ref().get_ref(),
            &e,
        )),
    }
}

/// The line a record of `bytes` begins on, the reader's position of it
/// given. The reader gives the line where it began to look, before the
/// blank lines and the rest of a CRLF line end it skipped: count those too.
fn line_of(bytes: &[u8], at: Option<&csv::Position>) -> usize {
    let (line, byte) = at.map_or((1, 0), |p| (p.line(), p.byte()));
    let skipped = usize::try_from(byte)
        .ok()
        .and_then(|b| bytes.get(b..))
        .unwrap_or_default()
        .iter()
        .take_while(|&&c| c == b'\r' || c == b'\n')
        .filter(|&&c| c == b'\n')
        .count();
    line as usize + skipped
}

/// The error of the CSV reader of `bytes`, at its line.
fn csv_error(file: &str, bytes: &[u8], e: &csv::Error) -> Error {
    Error::Line {
        file: file.to_string(),
        line: line_of(bytes, e.position()),
        message: format!("not a CSV record gridnav wrote: {e}"),
    }
}

/// Maps each column of `head` to its field index, checking that it holds
/// every column of `expected` once and no other.
fn check_header(
    file: &str,
    head: &StringRecord,
    expected: &[String],
) -> Result<HashMap<String, usize>> {
    let bad = |message: String| Error::Line {
        file: file.to_string(),
        line: 1,
        message,
    };
    let list = expected.join(",");
    if head.iter().all(str::is_empty) {
        return Err(bad(format!("empty, expected the header line {list}")));
    }
    let mut columns = HashMap::new();
    for (k, name) in head.iter().enumerate() {
        if !expected.iter().any(|e| e == name) {
            return Err(bad(format!(
                "column {} is `{}`, expected one of the columns {list}",
                k + 1,
                shown(name)
            )));
        }
        if let Some(first) = columns.insert(name.to_string(), k) {
            return Err(bad(format!(
                "column {} repeats column {} (`{name}`), expected each of {list} once",
                k + 1,
                first + 1
            )));
        }
    }
    if let Some(missing) = expected.iter().find(|e| !columns.contains_key(*e)) {
        return Err(bad(format!(
            "no column `{missing}`, expected the columns {list}"
        )));
    }
    Ok(columns)
}

/// Maps each column of `head` (its name trimmed of spaces) to its field
/// index, checking that it names each of `required` and no name twice.
fn required_columns(
    file: &str,
    head: &StringRecord,
    required: &[&str],
) -> Result<HashMap<String, usize>> {
    let bad = |message: String| Error::Line {
        file: file.to_string(),
        line: 1,
        message,
    };
    let list = crate::named::one_of(required).replace(" or ", " and ");
    if head.iter().all(|c| c.trim().is_empty()) {
        return Err(bad(format!(
            "empty, expected a header line naming the columns {list}"
        )));
    }
    let mut columns = HashMap::new();
    for (k, name) in head.iter().enumerate() {
        if let Some(first) = columns.insert(name.trim().to_string(), k) {
            return Err(bad(format!(
                "column {} repeats column {} (`{}`), expected each column once",
                k + 1,
                first + 1,
                shown(name.trim())
            )));
        }
    }
    if let Some(missing) = required.iter().find(|c| !columns.contains_key(**c)) {
        let found: Vec<&str> = head.iter().take(8).collect();
        return Err(bad(format!(
            "no column `{missing}` in the header `{}`, expected a header line naming the columns {list}",
            shown(&found.join(","))
        )));
    }
    Ok(columns)
}

/// A value as an error shows it: `empty`, or its text with control
/// characters escaped, cut after 60 characters.
pub fn shown(raw: &str) -> String {
    if raw.is_empty() {
        return "empty".into();
    }
    let mut s = String::new();
    for c in raw.chars().take(60) {
        if c.is_control() {
            s.extend(c.escape_default());
        } else {
            s.push(c);
        }
    }
    if raw.chars().nth(60).is_some() {
        s.push_str("...");
    }
    s
}

/// One record of a [`Table`], with checked accessors by column name.
pub struct Record<'a> {
    file: &'a str,
    line: usize,
    columns: &'a HashMap<String, usize>,
    fields: &'a StringRecord,
}

impl Record<'_> {
    /// The file's name as errors print it.
    pub fn file(&self) -> &str {
        self.file
    }

    /// The record's 1-based line in its file.
    pub fn line(&self) -> usize {
        self.line
    }

    /// The field of `column` as read (empty for a column the schema does
    /// not have, which the header check rules out).
    pub fn raw(&self, column: &str) -> &str {
        self.columns
            .get(column)
            .and_then(|&k| self.fields.get(k))
            .unwrap_or("")
    }

    /// Whether the field of `column` is empty ("none").
    pub fn is_empty(&self, column: &str) -> bool {
        self.raw(column).is_empty()
    }

    /// `scanned`, the cells a planner looked at: any whole number for jump
    /// point search (`jps`), the count of `expanded_column`, `expanded`,
    /// for every other planner (which looks at the cells it expands).
    ///
    /// # Errors
    /// [`Error::Field`] for another value.
    pub fn scanned(&self, jps: bool, (expanded_column, expanded): (&str, u64)) -> Result<u64> {
        let scanned: u64 = self.whole("scanned")?;
        if !jps && scanned != expanded {
            return Err(self.bad(
                "scanned",
                format!(
                    "{expanded}, the row's `{expanded_column}`: a planner other than jps looks at the cells it expands"
                ),
            ));
        }
        Ok(scanned)
    }

    /// The refusal of the field of `column`: file, line, column, the value
    /// as read and what was `expected`.
    pub fn bad(&self, column: &str, expected: impl Into<String>) -> Error {
        Error::Field {
            file: self.file.to_string(),
            line: self.line,
            field: column.to_string(),
            value: shown(self.raw(column)),
            expected: expected.into(),
        }
    }

    /// A text field (a name, a title part): no control characters.
    ///
    /// # Errors
    /// [`Error::Field`] for a control character.
    pub fn text(&self, column: &str) -> Result<String> {
        let raw = self.raw(column);
        if raw.chars().any(char::is_control) {
            return Err(self.bad(column, "text without control characters"));
        }
        Ok(raw.to_string())
    }

    /// A field `parse` accepts (an enum name, a noise spec), kept as read;
    /// the refusal says what `parse`'s error expects.
    ///
    /// # Errors
    /// [`Error::Field`] when `parse` refuses it.
    pub fn parsed<T>(&self, column: &str, parse: impl FnOnce(&str) -> Result<T>) -> Result<String> {
        let raw = self.raw(column);
        match parse(raw) {
            Ok(_) => Ok(raw.to_string()),
            Err(Error::Argument { expected, .. }) => Err(self.bad(column, expected)),
            Err(e) => Err(self.bad(column, e.to_string())),
        }
    }

    /// A field that is one of `names`.
    ///
    /// # Errors
    /// [`Error::Field`] for any other text.
    pub fn one_of(&self, column: &str, names: &[&str]) -> Result<String> {
        let raw = self.raw(column);
        if names.contains(&raw) {
            Ok(raw.to_string())
        } else {
            Err(self.bad(column, crate::named::one_of(names)))
        }
    }

    /// `true` or `false`.
    ///
    /// # Errors
    /// [`Error::Field`] for anything else.
    pub fn flag(&self, column: &str) -> Result<bool> {
        self.raw(column)
            .parse()
            .map_err(|_| self.bad(column, "true or false"))
    }

    /// A whole number >= 0.
    ///
    /// # Errors
    /// [`Error::Field`] for anything else, or one too large for `T`.
    pub fn whole<T: TryFrom<u64>>(&self, column: &str) -> Result<T> {
        parse_plain::<u64>(self.raw(column))
            .and_then(|v| T::try_from(v).ok())
            .ok_or_else(|| self.bad(column, "a whole number >= 0"))
    }

    /// A finite number.
    ///
    /// # Errors
    /// [`Error::Field`] for text that is not a number, NaN or an infinity.
    pub fn number(&self, column: &str) -> Result<f64> {
        parse_plain::<f64>(self.raw(column))
            .filter(|v| v.is_finite())
            .ok_or_else(|| self.bad(column, "a finite number"))
    }

    /// A finite number for which `ok` holds (`expected` says what that is).
    ///
    /// # Errors
    /// [`Error::Field`] for anything else.
    pub fn number_where(
        &self,
        column: &str,
        ok: impl FnOnce(f64) -> bool,
        expected: &str,
    ) -> Result<f64> {
        match parse_plain::<f64>(self.raw(column)) {
            Some(v) if v.is_finite() && ok(v) => Ok(v),
            _ => Err(self.bad(column, expected)),
        }
    }

    /// A finite number >= 0 (a time, a length, a cost).
    ///
    /// # Errors
    /// [`Error::Field`] for anything else.
    pub fn non_negative(&self, column: &str) -> Result<f64> {
        self.number_where(column, |v| v >= 0.0, "a finite number >= 0")
    }

    /// A finite number > 0.
    ///
    /// # Errors
    /// [`Error::Field`] for anything else.
    pub fn positive(&self, column: &str) -> Result<f64> {
        self.number_where(column, |v| v > 0.0, "a finite number > 0")
    }

    /// `None` for an empty field, else `read`'s value of it.
    ///
    /// # Errors
    /// As `read`.
    pub fn optional<T>(
        &self,
        column: &str,
        read: impl FnOnce(&Self, &str) -> Result<T>,
    ) -> Result<Option<T>> {
        if self.is_empty(column) {
            Ok(None)
        } else {
            read(self, column).map(Some)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Table;

    #[derive(serde::Serialize, Default)]
    struct Two {
        a: u32,
        b: String,
    }

    /// The lines `text`'s records begin on, as [`Table`] reports them.
    fn lines(name: &str, text: &str) -> Vec<usize> {
        let path =
            std::env::temp_dir().join(format!("gridnav-table-{}-{name}.csv", std::process::id()));
        std::fs::write(&path, text).unwrap();
        let mut t = Table::open::<Two>(&path).unwrap();
        let out = t.rows(|r| Ok(r.line())).unwrap();
        std::fs::remove_file(&path).unwrap();
        out
    }

    #[test]
    fn record_lines_count_blank_lines_quoted_newlines_and_line_ends() {
        assert_eq!(lines("plain", "a,b\n1,x\n2,y\n"), [2, 3]);
        assert_eq!(lines("unended", "a,b\n1,x\n2,y"), [2, 3]);
        assert_eq!(lines("blank", "a,b\n1,x\n\n\n2,y\n"), [2, 5]);
        assert_eq!(lines("blank-unended", "a,b\n\n1,x\n\n2,y"), [3, 5]);
        assert_eq!(lines("quoted", "a,b\n1,\"x\ny\"\n2,y\n"), [2, 4]);
        assert_eq!(lines("quoted-unended", "a,b\n1,x\n2,\"y\n\nz\""), [2, 3]);
        assert_eq!(lines("crlf", "a,b\r\n1,x\r\n\r\n2,y\r\n"), [2, 4]);
    }

    #[test]
    fn a_header_without_a_column_or_with_another_is_refused_at_line_1() {
        let dir = std::env::temp_dir();
        for (name, text, says) in [
            ("empty", "", "empty"),
            ("missing", "a\n1\n", "no column `b`"),
            ("unknown", "a,b,c\n", "column 3 is `c`"),
            ("repeated", "a,b,a\n", "column 3 repeats column 1"),
        ] {
            let path = dir.join(format!("gridnav-head-{}-{name}.csv", std::process::id()));
            std::fs::write(&path, text).unwrap();
            let e = Table::open::<Two>(&path).err().unwrap().to_string();
            std::fs::remove_file(&path).unwrap();
            assert!(e.contains(":1: ") && e.contains(says), "{name}: {e}");
        }
    }
}
