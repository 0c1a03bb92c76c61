//! Bad inputs: plot.

use super::Bad;

pub fn rows() -> Vec<Bad> {
    vec![]
}
