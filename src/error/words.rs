//! Parser and operating-system messages in the user's words: serde's
//! `invalid type: map, expected f64` becomes `is a table, expected a
//! number of metres`, a CSV reader's `provided string was not true or
//! false` becomes `expected true or false`, and an I/O error loses its
//! `(os error N)`.

use std::fmt::Write as _;

/// `message` (a TOML or CSV parser's, possibly several lines with the
/// source snippet) with serde's and the number parsers' wording replaced:
/// Rust type names become what a file holds (a number, a whole number, a
/// table, an array, text), and an expected number is given the unit of the
/// key on the snippet's line when gridnav knows it.
pub fn plain(message: &str) -> String {
    let key = snippet_key(message);
    let mut out = String::with_capacity(message.len());
    for (i, line) in message.lines().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        out.push_str(&plain_line(line, key.as_deref()));
    }
    out
}

/// The key on the source line a TOML error's snippet shows (`12 | radius =
/// "x"`), if any.
fn snippet_key(message: &str) -> Option<String> {
    message.lines().find_map(|l| {
        let (num, rest) = l.split_once('|')?;
        if num.trim().is_empty() || !num.trim().chars().all(|c| c.is_ascii_digit()) {
            return None;
        }
        let (key, _) = rest.split_once('=')?;
        let key = key.trim().trim_matches('"');
        let last = key
            .rsplit('.')
            .next()
            .unwrap_or(key)
            .trim()
            .trim_matches('"');
        (!last.is_empty()).then(|| last.to_string())
    })
}

/// The phrases of the parsers' messages put in plain words (or removed),
/// each replaced in turn.
const PLAIN_WORDS: [(&str, &str); 15] = [
    ("CSV deserialize error: ", ""),
    ("CSV parse error: ", ""),
    ("deserialize error: ", ""),
    ("invalid digit found in string", "expected a whole number"),
    (
        "cannot parse integer from empty string",
        "expected a whole number, found nothing",
    ),
    (
        "number too large to fit in target type",
        "a whole number too large",
    ),
    (
        "number too small to fit in target type",
        "a whole number too small",
    ),
    ("invalid float literal", "expected a number"),
    (
        "cannot parse float from empty string",
        "expected a number, found nothing",
    ),
    (
        "provided string was not `true` or `false`",
        "expected true or false",
    ),
    ("unknown variant", "unknown value"),
    ("` as i128", "`"),
    ("` as u128", "`"),
    ("` as i64", "`"),
    ("` as u64", "`"),
];

fn plain_line(line: &str, key: Option<&str>) -> String {
    let mut l = line.to_string();
    for (from, to) in PLAIN_WORDS {
        l = l.replace(from, to);
    }
    if let Some(at) = l.find("data did not match any variant of untagged enum") {
        l.truncate(at);
        l.push_str("is none of the forms this key accepts");
    }
    for lead in ["invalid type: ", "invalid value: "] {
        if let Some(at) = l.find(lead) {
            let rest = &l[at + lead.len()..];
            if let Some((found, expected)) = rest.split_once(", expected ") {
                let text = format!(
                    "is {}, expected {}",
                    found_words(found),
                    expected_words(expected, key)
                );
                l = format!("{}{text}", &l[..at]);
            }
        }
    }
    if let Some(at) = l.find("invalid length ") {
        let rest = &l[at + "invalid length ".len()..];
        if let Some((n, expected)) = rest.split_once(", expected ") {
            let values = if n.trim() == "1" { "value" } else { "values" };
            l = format!(
                "{}is an array of {} {values}, expected {}",
                &l[..at],
                n.trim(),
                expected_words(expected, key)
            );
        }
    }
    strip_os_error(&l)
}

/// Serde's description of what it found, in words.
fn found_words(found: &str) -> String {
    let f = found.trim();
    let quoted = |p: &str| f.strip_prefix(p).map(|v| v.trim_matches('`').to_string());
    if let Some(v) = quoted("floating point ") {
        return format!("the number {v}");
    }
    if let Some(v) = quoted("integer ") {
        return format!("the whole number {v}");
    }
    if let Some(v) = quoted("boolean ") {
        return v;
    }
    if let Some(v) = f.strip_prefix("string ") {
        return format!("the text {v}");
    }
    match f {
        "map" | "newtype struct" | "struct" => "a table".into(),
        "sequence" => "an array".into(),
        "unit value" => "nothing".into(),
        other => other.to_string(),
    }
}

/// Serde's description of what it expected, in words (with the unit of
/// `key` for a number, where known).
fn expected_words(expected: &str, key: Option<&str>) -> String {
    let e = expected.trim();
    let number = || match key.and_then(unit_of) {
        Some(Unit::Seconds) => "a number of seconds".to_string(),
        Some(Unit::Metres) => "a number of metres".to_string(),
        Some(Unit::Other(u)) => format!("a number in {u}"),
        None => "a number".to_string(),
    };
    match e {
        "f64" | "f32" | "a float" => number(),
        "u64" | "u32" | "u16" | "u8" | "usize" => "a whole number (0 or more)".into(),
        "i64" | "i32" | "i16" | "i8" | "isize" | "an integer" => "a whole number".into(),
        "a string" | "a borrowed string" | "string" => "text in quotes".into(),
        "a boolean" | "bool" => "true or false".into(),
        "a sequence" => "an array [ ... ]".into(),
        "a map" => "a table".into(),
        "a character" | "char" => "one character".into(),
        other if other.starts_with("struct ") => "a table".into(),
        other if other.starts_with("a sequence of ") => {
            format!("an array of {}", &other["a sequence of ".len()..])
        }
        other => other.to_string(),
    }
}

/// Units gridnav's files give a key's numbers in.
enum Unit {
    Seconds,
    Metres,
    Other(&'static str),
}

/// The unit of a world, spec or CSV key's numbers.
fn unit_of(key: &str) -> Option<Unit> {
    Some(match key {
        "at"
        | "dt"
        | "period"
        | "motor_time_constant"
        | "episode_gap"
        | "time_limit"
        | "t"
        | "time"
        | "time_to_goal" => Unit::Seconds,
        "radius"
        | "x_min"
        | "x_max"
        | "y_min"
        | "y_max"
        | "resolution"
        | "resolutions"
        | "inflation"
        | "inflations"
        | "track_width"
        | "waypoint_tolerance"
        | "goal_tolerance"
        | "post_radius"
        | "truth_resolution"
        | "episode_gap_distance"
        | "xy"
        | "sensor_range"
        | "x"
        | "y"
        | "robot_radius" => Unit::Metres,
        "max_speed" | "speed" | "corner_speed" | "wheel_speed" | "v" => Unit::Other("m/s"),
        "max_omega" | "omega" => Unit::Other("rad/s"),
        "max_accel" => Unit::Other("m/s^2"),
        "max_alpha" => Unit::Other("rad/s^2"),
        "mass" => Unit::Other("kg"),
        "inertia" => Unit::Other("kg m^2"),
        "start_heading" | "turn_in_place" | "theta" => Unit::Other("rad"),
        _ => return None,
    })
}

/// `text` without a trailing ` (os error N)`.
fn strip_os_error(text: &str) -> String {
    let mut s = text.to_string();
    while let Some(at) = s.find(" (os error ") {
        let Some(end) = s[at..].find(')') else { break };
        let inner = &s[at + " (os error ".len()..at + end];
        if !inner.chars().all(|c| c.is_ascii_digit() || c == '-') {
            break;
        }
        s.replace_range(at..=at + end, "");
    }
    s
}

/// What the operating system said, in words: the error kind's own
/// sentence where it is a common one, else its message without the
/// `(os error N)`.
pub fn io_words(e: &std::io::Error) -> String {
    use std::io::ErrorKind as K;
    let words = match e.kind() {
        K::NotFound => "does not exist",
        K::PermissionDenied => "permission denied",
        K::AlreadyExists => "already exists (a file, folder or link of that name is in the way)",
        K::IsADirectory => "is a folder, expected a file",
        K::NotADirectory => "a part of the path is a file, expected a folder",
        K::DirectoryNotEmpty => "is a folder that is not empty",
        K::StorageFull => "the disk is full",
        K::ReadOnlyFilesystem => "is on a read-only file system",
        K::InvalidData => "is not UTF-8 text",
        K::FileTooLarge => "is too large for the file system",
        _ => "",
    };
    if !words.is_empty() {
        return words.to_string();
    }
    let mut s = strip_os_error(&e.to_string());
    if let Some(inner) = e.get_ref() {
        // An error of gridnav's own wrapped in io::Error::other: its text.
        s.clear();
        let _ = write!(s, "{}", plain(&inner.to_string()));
    }
    lower_first(&s)
}

fn lower_first(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) if f.is_uppercase() && c.clone().next().is_some_and(char::is_lowercase) => {
            f.to_lowercase().chain(c).collect()
        }
        _ => s.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serde_and_parser_wording_becomes_words() {
        let toml = "TOML parse error at line 3, column 10\n  |\n3 | radius = \"a\"\n  |          ^^^\ninvalid type: string \"a\", expected f64";
        let p = plain(toml);
        assert!(
            p.ends_with("is the text \"a\", expected a number of metres"),
            "{p}"
        );
        assert_eq!(
            plain("invalid type: sequence, expected a string"),
            "is an array, expected text in quotes"
        );
        assert_eq!(
            plain("invalid type: floating point `1.5`, expected u64"),
            "is the number 1.5, expected a whole number (0 or more)"
        );
        assert_eq!(
            plain(
                "CSV deserialize error: record 2 (line: 3, byte: 40): field 4: provided string was not `true` or `false`"
            ),
            "record 2 (line: 3, byte: 40): field 4: expected true or false"
        );
        assert_eq!(plain("x: File exists (os error 17)"), "x: File exists");
        for bad in [
            "invalid type: map, expected f64",
            "invalid digit found in string",
            "data did not match any variant of untagged enum Seeds",
        ] {
            let p = plain(bad);
            for word in ["invalid type", "f64", "invalid digit", "untagged"] {
                assert!(!p.contains(word), "{bad} -> {p}");
            }
        }
    }

    #[test]
    fn io_errors_lose_their_os_error_number() {
        let e = std::io::Error::from_raw_os_error(17);
        assert!(!io_words(&e).contains("os error"), "{}", io_words(&e));
        let e = std::io::Error::from_raw_os_error(2);
        assert_eq!(io_words(&e), "does not exist");
    }
}
