//! Bad inputs: movingai.

use super::Bad;

pub fn rows() -> Vec<Bad> {
    vec![]
}
