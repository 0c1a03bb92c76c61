//! Search algorithms over an occupancy grid, each with its contract on
//! top of its file: A* on flat arrays ([`AStar`]) with its monotone bucket
//! queue and 4-ary heap, jump point search on bit rows ([`Jps`]), either
//! as the offline planner ([`OfflinePlanner`]), D* Lite with exact keys
//! ([`DStarLite`]), and the heuristics with their admissibility
//! ([`Heuristic`]).

mod astar;
mod bit_rows;
mod bucket_queue;
mod dstar_lite;
mod exact_cost;
mod heuristic;
mod jps;
mod offline;
mod open_list;
mod radix_heap;

pub use self::astar::AStar;
pub use self::dstar_lite::DStarLite;
pub use self::heuristic::{Heuristic, HeuristicKind};
pub use self::jps::Jps;
pub use self::offline::OfflinePlanner;
