//! Rasterizing the ds1 world: the assignment's coarse and fine grids, the
//! floating-point edges, other resolutions, and the cell cap.

use gridnav::grid::{Cell, CellState};
use gridnav::world::{GridParams, InflationShape};
use gridnav::{OccupancyGrid, World};

use crate::support::data;

/// The landmarks from the reference CSV: (subject, x, y).
fn landmarks() -> Vec<(u32, f64, f64)> {
    let text = std::fs::read_to_string(data().join("ds1/ds1_landmarks.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].parse().unwrap(),
                f[1].parse().unwrap(),
                f[2].parse().unwrap(),
            )
        })
        .collect()
}

fn ds1_grid(name: &str) -> OccupancyGrid {
    let w = World::ds1();
    OccupancyGrid::from_world(&w, &w.grid(name).unwrap().params).unwrap()
}

#[test]
fn ds1_embedded_world_has_the_reference_landmarks() {
    let w = World::ds1();
    let lm = landmarks();
    assert_eq!(w.obstacles.len(), lm.len());
    for (o, (subject, x, y)) in w.obstacles.iter().zip(&lm) {
        assert_eq!(o.id.as_deref(), Some(format!("L{subject}").as_str()));
        match o.shape {
            gridnav::world::Shape::Point { at } => assert_eq!((at.x, at.y), (*x, *y)),
            other => panic!("landmark {subject} is {other:?}"),
        }
    }
}

#[test]
fn ds1_coarse_grid_marks_fifteen_landmark_cells_by_the_assignment_formula() {
    let g = ds1_grid("coarse");
    assert_eq!((g.width(), g.height()), (7, 12));
    assert_eq!(g.count(CellState::Occupied), 15);
    assert_eq!(g.count(CellState::Inflated), 0);
    for (_, x, y) in landmarks() {
        let c = Cell::new(
            ((x + 2.0) / 1.0).floor() as u32,
            ((y + 6.0) / 1.0).floor() as u32,
        );
        assert_eq!(g.state(c), CellState::Occupied, "landmark at ({x}, {y})");
    }
}

#[test]
fn ds1_fine_grid_inflates_each_landmark_to_seven_by_seven_735_cells() {
    let g = ds1_grid("fine");
    assert_eq!((g.width(), g.height()), (70, 120));
    assert_eq!(g.count(CellState::Occupied), 15);
    assert_eq!(g.count(CellState::Inflated), 720);
    for (_, x, y) in landmarks() {
        let (ix, iy) = (
            ((x + 2.0) / 0.1).floor() as i64,
            ((y + 6.0) / 0.1).floor() as i64,
        );
        for dy in -3..=3 {
            for dx in -3..=3 {
                let c = Cell::new((ix + dx) as u32, (iy + dy) as u32);
                assert_ne!(
                    g.state(c),
                    CellState::Free,
                    "({x}, {y}) offset ({dx}, {dy})"
                );
            }
        }
    }
}

#[test]
fn ds1_landmarks_just_left_of_a_boundary_stay_in_their_cell() {
    let coarse = ds1_grid("coarse");
    let fine = ds1_grid("fine");
    // Landmark 15 at x = -1.00015496: column 0 coarse, column 9 fine.
    assert_eq!(coarse.state(Cell::new(0, 6)), CellState::Occupied);
    assert_eq!(coarse.state(Cell::new(1, 6)), CellState::Free);
    assert_eq!(fine.state(Cell::new(9, 61)), CellState::Occupied);
    // Landmark 16 at x = 0.99953879: column 2 coarse, column 29 fine.
    assert_eq!(coarse.state(Cell::new(2, 8)), CellState::Occupied);
    assert_eq!(fine.state(Cell::new(29, 87)), CellState::Occupied);
    assert_eq!(fine.state(Cell::new(30, 87)), CellState::Inflated);
}

#[test]
fn ds1_grid_at_other_resolutions_keeps_one_cell_per_landmark() {
    let w = World::ds1();
    for &res in &[0.5, 0.3, 0.25, 0.2, 0.05, 0.02] {
        let params = GridParams {
            resolution: res,
            ..GridParams::default()
        };
        let g = OccupancyGrid::from_world(&w, &params).unwrap();
        assert_eq!(g.width(), (7.0 / res - 1e-9).ceil() as u32, "res {res}");
        assert_eq!(g.count(CellState::Occupied), 15, "res {res}");
        for o in &w.obstacles {
            if let gridnav::world::Shape::Point { at } = o.shape {
                let c = g.cell_of(at).unwrap();
                assert_eq!(g.state(c), CellState::Occupied);
            }
        }
    }
}

#[test]
fn ds1_fine_disk_inflation_is_a_45_cell_disk_per_landmark() {
    // Cells whose centre is within 0.3 m of the landmark's cell: the 7 x 7
    // square less its 4 corners (their centres are 0.354 m away).
    let w = World::ds1();
    let params = GridParams {
        inflation_shape: InflationShape::Disk,
        ..w.grid("fine").unwrap().params
    };
    let g = OccupancyGrid::from_world(&w, &params).unwrap();
    assert_eq!(
        g.count(CellState::Occupied) + g.count(CellState::Inflated),
        15 * 45
    );
}

#[test]
fn grid_larger_than_the_cap_is_an_error_not_an_allocation() {
    let w = World::ds1();
    let params = GridParams {
        resolution: 1e-6,
        ..GridParams::default()
    };
    let e = OccupancyGrid::from_world(&w, &params)
        .unwrap_err()
        .to_string();
    assert!(e.contains("more than the cap"), "{e}");
    let params = GridParams {
        resolution: 0.0,
        ..GridParams::default()
    };
    assert!(OccupancyGrid::from_world(&w, &params).is_err());
}

#[test]
fn rooms_world_walls_leave_door_gaps() {
    let w = World::load(&crate::support::root().join("worlds/rooms.toml")).unwrap();
    let g = OccupancyGrid::from_world(&w, &w.grid("coarse").unwrap().params).unwrap();
    // The vertical wall at x = 10 occupies columns 19 and 20 (9.9..10.1 m)
    // except in the doors (y 2.4..3.6 and 8.4..9.6 m).
    let door_row = g.cell_of(gridnav::Point2::new(10.0, 3.0)).unwrap().iy;
    let wall_row = g.cell_of(gridnav::Point2::new(10.0, 1.0)).unwrap().iy;
    assert_eq!(g.state(Cell::new(19, door_row)), CellState::Free);
    assert_eq!(g.state(Cell::new(19, wall_row)), CellState::Occupied);
    assert_eq!(g.state(Cell::new(20, wall_row)), CellState::Occupied);
    assert_eq!(g.state(Cell::new(21, wall_row)), CellState::Free);
}

#[test]
fn inflate_bounds_gives_the_walls_the_inflation_margin() {
    let w = gridnav::World::from_toml_str(
        "name = \"box\"\n[bounds]\nx_min = 0.0\nx_max = 5.0\ny_min = 0.0\ny_max = 5.0\n",
        "box.toml",
    )
    .unwrap();
    let walls = |inflation: f64, inflate_bounds: bool| {
        let params = GridParams {
            resolution: 0.5,
            inflation,
            inflate_bounds,
            ..GridParams::default()
        };
        OccupancyGrid::from_world(&w, &params).unwrap()
    };
    // 10 x 10 cells: a one-cell margin is the 36 cells of the outer ring.
    assert_eq!(walls(0.5, true).count(CellState::Inflated), 36);
    assert_eq!(walls(1.0, true).count(CellState::Inflated), 100 - 36);
    // A cell's centre is 0.25 m in from the wall: 0.4 m reaches it, 0.2 m
    // does not.
    assert_eq!(walls(0.4, true).count(CellState::Inflated), 36);
    assert_eq!(
        walls(0.2, true).count(CellState::Inflated),
        0,
        "less than half a cell"
    );
    assert_eq!(
        walls(1.0, false).count(CellState::Inflated),
        0,
        "off by default"
    );
}
