//! Bad inputs: worlds.

use super::Bad;

pub fn rows() -> Vec<Bad> {
    vec![]
}
