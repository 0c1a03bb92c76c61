//! The types most programs that use gridnav need, re-exported in this one
//! place (and at the crate's root): `use gridnav::prelude::*;`. Inside the
//! library every type is imported from the module that defines it.

pub use crate::error::{Error, Result};
pub use crate::geometry::{Point2, Pose, Twist};
pub use crate::grid::{Cell, CellState, OccupancyGrid};
pub use crate::plan::{CostModel, PlannerKind};
pub use crate::sim::{DriveMode, DriveOutcome, Waypoints};
pub use crate::study::{PlanQuery, PlanReport, RunQuery, RunReport};
pub use crate::world::World;
