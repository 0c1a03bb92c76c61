//! gridnav's integration tests: one binary, one module per concept.

mod alloc_count;
mod astar;
mod bounds;
mod browser;
mod catalogue;
mod cli;
mod digest;
mod driving;
mod events;
mod figure_views;
mod figures;
mod fuzz;
mod grids;
mod heuristics;
mod layers;
mod movingai;
mod physics;
mod physics_validation;
mod png;
mod replanning;
mod routes;
mod standalone;
mod support;
pub mod sweep;
mod sweep_figures;
mod worlds;
