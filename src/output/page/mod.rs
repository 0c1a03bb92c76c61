//! An HTML page: its frame (navigation, sections, figures, tables and their
//! plain-text form), the drives' players and their one inline script, and
//! means and medians over seeds with their 95 % intervals.

pub mod anim;
mod frame;
mod html;
pub mod spread;

pub use self::frame::{Finding, Section, Summary, Table, html};
pub use self::html::escape;
