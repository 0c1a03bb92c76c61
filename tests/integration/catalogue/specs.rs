//! Bad inputs: specs.

use super::Bad;

pub fn rows() -> Vec<Bad> {
    vec![]
}
