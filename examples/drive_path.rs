//! Drives two given routes across the `TurtleBot3` world (a ROS map) on the
//! rapier2d body and prints their collisions: straight through a pillar,
//! then around it. `cargo run --release --example drive_path`

use gridnav::prelude::*;
use gridnav::study::{Bodies, run_query};
use std::path::Path;

fn main() -> Result<()> {
    let yaml = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ros/turtlebot3_world.yaml");
    let world = World::load(&yaml)?;
    let grid = world.grid("map")?;
    // Waypoints in metres, the map's frame: the start first, the goal last.
    let straight = vec![(-1.8, -0.5), (1.8, 0.5)];
    let around = vec![
        (-1.8, -0.5),
        (-0.55, -0.55),
        (0.55, -0.55),
        (0.55, 0.55),
        (1.8, 0.5),
    ];
    for (name, points) in [("straight", straight), ("around", around)] {
        let points = points.into_iter().map(|(x, y)| Point2::new(x, y)).collect();
        let route = Waypoints::new(points, &world.bounds)?;
        let mut query = RunQuery::along(&world, route, (&grid.name, grid.params));
        query.model = Bodies::Physics;
        let run = run_query(&world, &query)?;
        let episodes = run.contacts.map(|c| c.episodes).unwrap_or_default();
        let (outcome, n) = (run.drive.outcome, episodes.len());
        println!("{name}: {outcome}, {n} collisions");
        for e in &episodes {
            let (t, p, v) = (e.start, e.at, e.impact_speed);
            println!("  at t {t:.2} s at ({:.2}, {:.2}) m, {v:.2} m/s", p.x, p.y);
        }
    }
    Ok(())
}
