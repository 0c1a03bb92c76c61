//! Bad inputs: command-line flags.

use super::Bad;

pub fn rows() -> Vec<Bad> {
    vec![Bad::new(
        "an unknown case",
        &["plan", "--case", "fine-Z"],
        &["fine-Z"],
    )]
}
