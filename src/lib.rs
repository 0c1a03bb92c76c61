//! gridnav: a wheeled robot navigating a 2D world, backed by real physics.
//!
//! The data flows one way, up these layers (each imports only those below
//! it; `ARCHITECTURE.md` draws them):
//!
//! - [`geometry`]: points, poses, speeds, angles, segments;
//! - [`world`]: a world file validated into a [`World`] (bounds, obstacles,
//!   the robot and its drive train, grid presets, cases, events, and the
//!   plain parameters of the floors above: grids, controller, noise, the
//!   physical truth); its [`world::Scene`] as events fire;
//! - [`grid`]: the [`OccupancyGrid`] at a resolution, inflation, the true
//!   grid over a run's clock, MovingAI import;
//! - [`plan`]: cost models, A* and D* Lite ([`plan::search`]), the walks
//!   of online and sensing planners ([`plan::walk`]);
//! - [`control`]: the P or PI controller under velocity and acceleration
//!   limits, waypoint following;
//! - [`sim`]: the control loop driving a plan (plan then drive, plan while
//!   driving) on a [`sim::Body`]: the force-driven rapier2d body (the
//!   truth, in a fixed physical world, with noise of its own) or the noisy
//!   kinematic unicycle (the textbook reference);
//! - [`metrics`]: what a drive measured: time, tracking error, executed
//!   accelerations, spatial and temporal divergence;
//! - [`study`]: the jobs: a plan, a run, the comparisons, the main job;
//! - [`output`]: CSV rows, SVG figures, pages, the text printed;
//! - [`report`]: the course assignment's study: the main job's tree and
//!   page.
//!
//! [`prelude`] re-exports the types most programs need, in one place (and
//! at the root: `gridnav::World`).
//!
//! Units are SI (m, s, rad) throughout; the grid frame has its origin at
//! the world's lower-left corner with `iy` growing with `y`.
//!
//! ```
//! use gridnav::{World, study};
//! let world = World::ds1();
//! let q = study::PlanQuery::for_case(&world, "coarse-A", None, gridnav::plan::CostModel::Course).unwrap();
//! let report = study::plan_query(&world, &q).unwrap();
//! assert!(report.path.is_some());
//! ```

pub mod control;
pub mod error;
pub mod geometry;
pub mod grid;
pub mod metrics;
mod named;
#[macro_use]
pub mod output;
pub mod plan;
pub mod prelude;
pub mod report;
pub mod sim;
pub mod study;
pub mod world;

pub use self::prelude::*;
