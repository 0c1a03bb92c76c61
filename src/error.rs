//! The library's one error type.
//!
//! Every variant that comes from a file names the file, and where it can the
//! line and the field, the offending value and what was expected, so that the
//! binary can print it as it is and exit with status 2. Outcomes of a run
//! ("no path", "stuck", ...) are never errors: they are values in the results.

use std::path::PathBuf;

mod words;

pub use self::words::{io_words, plain};

/// Errors of gridnav's library.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written (the operating system's reason
    /// is the source, printed after the path in an error chain).
    #[error("{}: {}", path.display(), io_words(source))]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said (shown in words, without its
        /// error number).
        source: std::io::Error,
    },

    /// An output could not be rendered or encoded (rows as CSV, a figure
    /// as SVG or PNG): not a failure of the file system.
    #[error("{what}: {message}")]
    Render {
        /// What was being rendered: `<csv>`, `<svg>`, or the figure's file.
        what: String,
        /// What went wrong.
        message: String,
    },

    /// A file is not valid TOML, or does not fit the world schema (unknown
    /// field, wrong type, missing field). The message carries the line and
    /// column.
    #[error("{file}: {}", plain(message))]
    Syntax {
        /// The file (or `<embedded ds1>`).
        file: String,
        /// The parser's message, with line and column.
        message: String,
    },

    /// A field holds a value outside its domain.
    #[error("{}", field_words(file, *line, field, value, expected))]
    Field {
        /// The file.
        file: String,
        /// 1-based line of the value (0 when the value has no place in a file).
        line: usize,
        /// The field's path, such as `obstacles[3].radius`.
        field: String,
        /// The value as read.
        value: String,
        /// What the field accepts.
        expected: String,
    },

    /// A line of a text format (`.map`, `.scen`) is malformed.
    #[error("{file}:{line}: {}", plain(message))]
    Line {
        /// The file.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong and what was expected.
        message: String,
    },

    /// A name (case, grid preset, ...) that the world does not define.
    #[error("unknown {kind} `{name}`; known: {known}")]
    UnknownName {
        /// What kind of name: `case`, `grid`, ...
        kind: &'static str,
        /// The name asked for.
        name: String,
        /// The names the world defines, comma separated.
        known: String,
    },

    /// A command-line or API argument is outside its domain.
    #[error("{name} is {value}, expected {expected}")]
    Argument {
        /// The argument (flag) name.
        name: String,
        /// The value given.
        value: String,
        /// What it accepts.
        expected: String,
    },

    /// A grid would have more cells than the cap allows.
    #[error(
        "a grid of {} x {} cells at resolution {} m has {} cells, more than the cap of {}; {}",
        count(*width), count(*height), shown(*resolution), count(*cells), count(*cap as f64),
        advice
    )]
    GridTooLarge {
        /// Columns.
        width: f64,
        /// Rows.
        height: f64,
        /// Cell size in metres.
        resolution: f64,
        /// `width * height`.
        cells: f64,
        /// The cap in force.
        cap: u64,
        /// What to do about it.
        advice: String,
    },
}

/// A value as a message shows it: a number printed in full (1e300 as 301
/// digits) is shown in scientific notation, anything else as displayed.
pub fn value_text(value: impl std::fmt::Display) -> String {
    let text = value.to_string();
    if text.len() > 24
        && let Ok(v) = text.parse::<f64>()
    {
        return shown(v);
    }
    text
}

/// A count as a message shows it: exact below 10^15, else in scientific
/// notation (never 20 digits of a saturated integer).
pub fn count(v: f64) -> String {
    if v.is_finite() && v.abs() < 1e15 {
        format!("{}", v.round())
    } else {
        format!("{v:e}")
    }
}

/// A number as a message shows it: as written for everyday magnitudes,
/// in scientific notation beyond them (never 300 digits).
pub fn shown(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-6..1e12).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A number computed from others (a bound such as `1e6 * 0.0001`) as a
/// message shows it: rounded to 12 significant digits, so the float noise
/// of the arithmetic (`100.00000000000001`) is not shown, then as
/// [`shown`]. A number the user typed is shown with [`shown`] itself: its
/// shortest round-trip form is what was typed.
pub fn derived(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return shown(v);
    }
    shown(format!("{v:.11e}").parse().unwrap_or(v))
}

/// `Result` with gridnav's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An [`Error::Argument`] from displayable parts.
    pub fn argument(
        name: impl Into<String>,
        value: impl std::fmt::Display,
        expected: impl Into<String>,
    ) -> Self {
        Error::Argument {
            name: name.into(),
            value: value_text(value),
            expected: expected.into(),
        }
    }
}

/// An [`Error::Field`]'s words: `FILE:LINE: field ... is ..., expected
/// ...`; a field at line 0 (not written in the file) is its default, said
/// so without a line.
fn field_words(file: &str, line: usize, field: &str, value: &str, expected: &str) -> String {
    if line == 0 {
        format!(
            "{file}: field `{field}` (not set in the file: its default) is {value}, expected {expected}"
        )
    } else {
        format!("{file}:{line}: field `{field}` is {value}, expected {expected}")
    }
}
