//! The physics truth: a rapier2d world where the robot is a dynamic disk and
//! the obstacle cells are colliders. This is the only file that uses
//! rapier2d.
//!
//! - **Obstacles.** The obstacle cells before inflation (inflation is the
//!   planner's margin for the robot's size), rasterized at the truth
//!   resolution. A world without events gets merged rectangles (greedy:
//!   runs along rows, stacked while the next row has the same run) as
//!   cuboids, or one voxels collider when there would be more than
//!   [`MAX_RECTANGLES`]; a world with events gets a voxels collider whose
//!   cells are switched in place as obstacles appear and vanish (a count per
//!   cell keeps overlapping obstacles right). Obstacles that move are
//!   kinematic bodies of their own shape, following the scene between
//!   control periods, so they push the robot. The world's bounds are walls.
//! - **The robot** is a disk of the world's radius, rotations locked (its
//!   heading is integrated from ω, as a differential drive's is), never
//!   asleep, with continuous collision detection. Each physics step it is
//!   given the velocity `v·(cos θ, sin θ)`, ramped linearly within the
//!   control period from the last command to the new one, so no step
//!   exceeds the acceleration limits; walls stop and deflect it. Contacts
//!   are frictionless (the robot's friction 0, combined by minimum): a wall
//!   takes the normal component of the commanded velocity and the robot
//!   slides along it.
//! - **Collisions** are real contact: a contact point between the robot and
//!   an obstacle or wall at a signed distance ≤ 0 after a step
//!   (`contact_recycling` off, so distances are exact). rapier's speculative
//!   contacts (distance > 0, within its prediction margin) are not
//!   collisions. An episode runs from the first step in contact to the
//!   first step out of it.

use rapier2d::math::{IVector, Vector};
use rapier2d::prelude::{
    ActiveEvents, CoefficientCombineRule, ColliderBuilder, ColliderHandle, PhysicsWorld,
    QueryFilter, Ray, RigidBodyBuilder, RigidBodyHandle,
};

use super::Body;
use crate::control::{Pose, Twist};
use crate::error::{Error, Result};
use crate::grid::{Cell, GridParams, OccupancyGrid};
use crate::world::{Point2, Scene, Shape, World};

/// Above this many merged rectangles, a static world uses a voxels collider.
pub const MAX_RECTANGLES: usize = 4096;

/// How the physics world is built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicsParams {
    /// Physics step, s; it must divide the control period.
    pub dt: f64,
    /// Cell side of the obstacle colliders, m (`None`: the planning grid's).
    pub truth_resolution: Option<f64>,
}

impl Default for PhysicsParams {
    fn default() -> Self {
        PhysicsParams {
            dt: 0.02,
            truth_resolution: None,
        }
    }
}

/// Which colliders hold the obstacle cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Colliders {
    /// This many merged rectangles (cuboids).
    Rectangles(usize),
    /// One voxels collider, with this many filled cells at the start.
    Voxels(usize),
}

impl std::fmt::Display for Colliders {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Colliders::Rectangles(n) => write!(f, "rectangles:{n}"),
            Colliders::Voxels(n) => write!(f, "voxels:{n}"),
        }
    }
}

/// One collision episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Episode {
    /// When contact began, s.
    pub start: f64,
    /// When it ended, s (the run's end if it never did).
    pub end: f64,
    /// Where the robot's centre was when it began, m.
    pub at: Point2,
    /// Deepest penetration in the episode, m.
    pub max_penetration: f64,
}

/// What the physics world measured over a run.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactReport {
    /// Collision episodes, in order.
    pub episodes: Vec<Episode>,
    /// Time in contact, s.
    pub contact_time: f64,
    /// Deepest penetration, m (0 without contact).
    pub max_penetration: f64,
    /// Smallest distance from the robot's disk to an obstacle or wall, m
    /// (negative while penetrating).
    pub min_clearance: f64,
    /// The obstacle representation.
    pub colliders: Colliders,
}

/// The rapier2d world with the robot in it.
pub struct Physics {
    world: PhysicsWorld,
    robot: RigidBodyHandle,
    robot_collider: ColliderHandle,
    radius: f64,
    theta: f64,
    velocity: Twist,
    last_command: Twist,
    h: f64,
    t: f64,
    failed: bool,
    /// The truth grid (for cell geometry) and the cells' obstacle counts.
    cells: OccupancyGrid,
    coverage: Vec<u16>,
    voxels: Option<ColliderHandle>,
    /// Obstacles rasterized into cells, with their presence as applied.
    fixed: Vec<(usize, bool)>,
    /// Moving obstacles: index, body, collider.
    movers: Vec<(usize, RigidBodyHandle, ColliderHandle)>,
    report: ContactReport,
    in_contact: bool,
    clearance: f64,
}

impl Physics {
    /// Builds the physics world of `world` as `scene` is now, with the robot
    /// at rest at `start`; `planning_resolution` is the default truth
    /// resolution and `period` the control period.
    ///
    /// # Errors
    /// [`Error::Argument`] for a physics dt that is not > 0 or does not
    /// divide the control period, a truth resolution ≤ 0, or a start pose
    /// whose disk overlaps an obstacle collider or a wall; grid errors as
    /// [`OccupancyGrid::from_shapes`].
    pub fn new(
        world: &World,
        scene: &Scene,
        params: &PhysicsParams,
        planning_resolution: f64,
        period: f64,
        start: Pose,
    ) -> Result<Physics> {
        let dt = params.dt;
        let ratio = period / dt;
        if !(dt.is_finite() && dt > 0.0) || (ratio - ratio.round()).abs() > 1e-6 || ratio < 0.5 {
            return Err(Error::argument(
                "physics dt",
                dt,
                format!("a step > 0 s that divides the control period ({period} s)"),
            ));
        }
        let res = params.truth_resolution.unwrap_or(planning_resolution);
        if !(res.is_finite() && res > 0.0) {
            return Err(Error::argument(
                "truth resolution",
                res,
                "a cell size > 0 m",
            ));
        }
        let grid_params = GridParams {
            resolution: res,
            inflation: 0.0,
            ..GridParams::default()
        };
        let mut world_ = PhysicsWorld::new();
        world_.gravity = Vector::ZERO;
        world_.integration_parameters.dt = dt as f32;
        world_.integration_parameters.contact_recycling = false;
        let ground = world_.insert_body(RigidBodyBuilder::fixed());
        add_walls(&mut world_, world, ground);
        let fixed: Vec<(usize, bool)> = (0..scene.len())
            .filter(|&i| !scene.ever_moves(i))
            .map(|i| (i, scene.is_present(i)))
            .collect();
        let cells = if scene.is_static() {
            OccupancyGrid::from_shapes(&world.bounds, scene.shapes(), &grid_params)?
        } else {
            let shapes = fixed
                .iter()
                .filter(|(_, p)| *p)
                .map(|&(i, _)| scene.shape_at(i, 0.0))
                .collect::<Vec<_>>();
            OccupancyGrid::from_shapes(&world.bounds, shapes.iter(), &grid_params)?
        };
        let (colliders, coverage, voxels) = add_cells(&mut world_, scene, &fixed, &cells, ground);
        let movers = add_movers(&mut world_, scene, res);
        check_start(world, &cells, scene, start)?;
        let (robot, robot_collider) = world_.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(start.x as f32, start.y as f32))
                .lock_rotations()
                .can_sleep(false)
                .ccd_enabled(true),
            ColliderBuilder::ball(world.robot.radius as f32)
                .friction(0.0)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .active_events(ActiveEvents::COLLISION_EVENTS),
        );
        Ok(Physics {
            world: world_,
            robot,
            robot_collider,
            radius: world.robot.radius,
            theta: start.theta,
            velocity: Twist::default(),
            last_command: Twist::default(),
            h: dt,
            t: 0.0,
            failed: false,
            cells,
            coverage,
            voxels,
            fixed,
            movers,
            report: ContactReport {
                episodes: Vec::new(),
                contact_time: 0.0,
                max_penetration: 0.0,
                min_clearance: f64::INFINITY,
                colliders,
            },
            in_contact: false,
            clearance: f64::INFINITY,
        })
    }

    /// What was measured so far.
    pub fn report(&self) -> &ContactReport {
        &self.report
    }

    /// Applies the scene's appearances and vanishings to the cells; returns
    /// how many voxels changed.
    pub fn sync(&mut self, scene: &Scene) -> usize {
        let mut edits = 0;
        for k in 0..self.fixed.len() {
            let (i, was) = self.fixed[k];
            let now = scene.is_present(i);
            if now == was {
                continue;
            }
            self.fixed[k].1 = now;
            let cells = self.cells.shape_cells(&scene.shape_at(i, scene.time()));
            let Some(handle) = self.voxels else { continue };
            let Some(collider) = self.world.colliders.get_mut(handle) else {
                continue;
            };
            let Some(vox) = collider.shape_mut().as_voxels_mut() else {
                continue;
            };
            for c in cells {
                let n = &mut self.coverage[self.cells.index(c)];
                let before = *n > 0;
                *n = if now { *n + 1 } else { n.saturating_sub(1) };
                if before != (*n > 0) {
                    vox.set_voxel(IVector::new(c.ix as i32, c.iy as i32), *n > 0);
                    edits += 1;
                }
            }
        }
        for &(i, _, collider) in &self.movers {
            if let Some(c) = self.world.colliders.get_mut(collider) {
                c.set_enabled(scene.is_present(i));
            }
        }
        edits
    }

    fn position(&self) -> Point2 {
        let p = self.world.bodies[self.robot].translation();
        Point2::new(f64::from(p.x), f64::from(p.y))
    }

    /// One physics step at `command`; movers go to where `scene` has them.
    fn physics_step(&mut self, command: Twist, scene: Option<&Scene>) {
        self.theta = crate::control::wrap_angle(self.theta + command.omega * self.h);
        let dir = Vector::new(self.theta.cos() as f32, self.theta.sin() as f32);
        self.world.bodies[self.robot].set_linvel(dir * command.v as f32, true);
        if let Some(scene) = scene {
            for &(i, body, _) in &self.movers {
                let (centre, _) = shape_collider(&scene.shape_at(i, self.t + self.h), 0.0);
                self.world.bodies[body].set_next_kinematic_translation(to_vec(centre));
            }
        }
        self.world.step();
        self.t += self.h;
        let p = self.world.bodies[self.robot].translation();
        if !(p.x.is_finite() && p.y.is_finite()) {
            self.failed = true;
            return;
        }
        // Real contact: the deepest contact point at a distance <= 0.
        let mut deepest = f64::INFINITY;
        for pair in self
            .world
            .narrow_phase
            .contact_pairs_with(self.robot_collider)
        {
            if let Some((_, c)) = pair.find_deepest_contact() {
                deepest = deepest.min(f64::from(c.dist));
            }
        }
        let touching = deepest <= 0.0;
        if touching {
            let depth = -deepest;
            self.report.contact_time += self.h;
            self.report.max_penetration = self.report.max_penetration.max(depth);
            if !self.in_contact {
                self.report.episodes.push(Episode {
                    start: self.t,
                    end: self.t,
                    at: self.position(),
                    max_penetration: depth,
                });
            }
            if let Some(e) = self.report.episodes.last_mut() {
                e.end = self.t;
                e.max_penetration = e.max_penetration.max(depth);
            }
        }
        self.in_contact = touching;
        self.clearance = self.measure_clearance();
        self.report.min_clearance = self.report.min_clearance.min(self.clearance);
    }

    /// Distance from the robot's disk to the nearest collider, m.
    fn measure_clearance(&self) -> f64 {
        let p = self.world.bodies[self.robot].translation();
        let filter = QueryFilter::default().exclude_rigid_body(self.robot);
        match self.world.project_point(p, f32::MAX, true, filter) {
            Some((_, proj)) if proj.is_inside => -self.radius,
            Some((_, proj)) => f64::from((proj.point - p).length()) - self.radius,
            None => f64::INFINITY,
        }
    }
}

impl Body for Physics {
    fn pose(&self) -> Pose {
        if self.failed {
            return Pose::new(f64::NAN, f64::NAN, f64::NAN);
        }
        let p = self.position();
        Pose::new(p.x, p.y, self.theta)
    }

    fn velocity(&self) -> Twist {
        self.velocity
    }

    fn step(&mut self, command: Twist, dt: f64, scene: Option<&Scene>) {
        if let Some(scene) = scene {
            self.sync(scene);
        }
        let n = (dt / self.h).round().max(1.0) as u32;
        let from = self.last_command;
        for k in 1..=n {
            let f = f64::from(k) / f64::from(n);
            let c = Twist::new(
                from.v + (command.v - from.v) * f,
                from.omega + (command.omega - from.omega) * f,
            );
            self.physics_step(c, scene);
            if self.failed {
                return;
            }
        }
        self.last_command = command;
        let lin = self.world.bodies[self.robot].linvel();
        let v = f64::from(lin.x) * self.theta.cos() + f64::from(lin.y) * self.theta.sin();
        self.velocity = Twist::new(v, command.omega);
    }

    fn in_contact(&self) -> bool {
        self.in_contact
    }

    fn clearance(&self) -> Option<f64> {
        self.clearance.is_finite().then_some(self.clearance)
    }

    fn can_sense(&self) -> bool {
        true
    }

    fn ray_hit(&self, from: Point2, to: Point2) -> Option<Point2> {
        let (o, t) = (to_vec(from), to_vec(to));
        let ray = Ray::new(o, t - o);
        let filter = QueryFilter::default().exclude_rigid_body(self.robot);
        let (_, toi) = self.world.cast_ray(&ray, 1.0, true, filter)?;
        let p = ray.point_at(toi);
        (toi < 1.0).then(|| Point2::new(f64::from(p.x), f64::from(p.y)))
    }
}

/// The obstacle cells' colliders: merged rectangles or voxels (see the
/// module's documentation); returns the representation, the cells' obstacle
/// counts (for worlds with events) and the voxels collider.
fn add_cells(
    world_: &mut PhysicsWorld,
    scene: &Scene,
    fixed: &[(usize, bool)],
    cells: &OccupancyGrid,
    ground: RigidBodyHandle,
) -> (Colliders, Vec<u16>, Option<ColliderHandle>) {
    let mut coverage = Vec::new();
    let mut voxels = None;
    let colliders = if scene.is_static() {
        if let Some(rects) = merged_rectangles_up_to(cells, MAX_RECTANGLES) {
            for &(a, b) in &rects {
                let (lo, hi) = (
                    cells.cell_min(a),
                    cells.cell_min(Cell::new(b.ix + 1, b.iy + 1)),
                );
                let half = Vector::new(((hi.x - lo.x) / 2.0) as f32, ((hi.y - lo.y) / 2.0) as f32);
                let centre = Vector::new(
                    f64::midpoint(lo.x, hi.x) as f32,
                    f64::midpoint(lo.y, hi.y) as f32,
                );
                world_.insert_collider(
                    ColliderBuilder::cuboid(half.x, half.y)
                        .translation(centre)
                        .density(0.0),
                    Some(ground),
                );
            }
            Colliders::Rectangles(rects.len())
        } else {
            let (h, n) = add_voxels(world_, cells, ground);
            voxels = Some(h);
            Colliders::Voxels(n)
        }
    } else {
        coverage = vec![0u16; cells.len()];
        for &(i, present) in fixed {
            if present {
                for c in cells.shape_cells(&scene.shape_at(i, 0.0)) {
                    coverage[cells.index(c)] += 1;
                }
            }
        }
        let (h, n) = add_voxels(world_, cells, ground);
        voxels = Some(h);
        Colliders::Voxels(n)
    };
    (colliders, coverage, voxels)
}

/// A kinematic body for each obstacle that ever moves, enabled while present.
fn add_movers(
    world_: &mut PhysicsWorld,
    scene: &Scene,
    res: f64,
) -> Vec<(usize, RigidBodyHandle, ColliderHandle)> {
    let mut movers = Vec::new();
    for i in (0..scene.len()).filter(|&i| scene.ever_moves(i)) {
        let shape = scene.shape_at(i, 0.0);
        let (centre, builder) = shape_collider(&shape, res);
        let body = world_
            .insert_body(RigidBodyBuilder::kinematic_position_based().translation(to_vec(centre)));
        let collider = world_.insert_collider(builder, Some(body));
        if let Some(c) = world_.colliders.get_mut(collider) {
            c.set_enabled(scene.is_present(i));
        }
        movers.push((i, body, collider));
    }
    movers
}

/// The world's bounds as four walls 1 m thick, outside the bounds.
fn add_walls(w: &mut PhysicsWorld, world: &World, ground: RigidBodyHandle) {
    let b = &world.bounds;
    let t = 1.0;
    let (cx, cy) = (
        f64::midpoint(b.min.x, b.max.x),
        f64::midpoint(b.min.y, b.max.y),
    );
    let (hw, hh) = (b.width() / 2.0 + t, b.height() / 2.0 + t);
    for (x, y, hx, hy) in [
        (b.min.x - t / 2.0, cy, t / 2.0, hh),
        (b.max.x + t / 2.0, cy, t / 2.0, hh),
        (cx, b.min.y - t / 2.0, hw, t / 2.0),
        (cx, b.max.y + t / 2.0, hw, t / 2.0),
    ] {
        w.insert_collider(
            ColliderBuilder::cuboid(hx as f32, hy as f32)
                .translation(Vector::new(x as f32, y as f32)),
            Some(ground),
        );
    }
}

/// One voxels collider with the occupied cells of `cells`; returns it and
/// the number of cells.
fn add_voxels(
    world: &mut PhysicsWorld,
    cells: &OccupancyGrid,
    ground: RigidBodyHandle,
) -> (ColliderHandle, usize) {
    let w = cells.width() as usize;
    let keys: Vec<IVector> = cells
        .states()
        .iter()
        .enumerate()
        .filter(|(_, s)| **s == crate::grid::CellState::Occupied)
        .map(|(i, _)| IVector::new((i % w) as i32, (i / w) as i32))
        .collect();
    let res = cells.resolution() as f32;
    let origin = cells.cell_min(Cell::new(0, 0));
    // Density 0: a fixed body's colliders need no mass properties, and
    // computing them over every voxel is a quarter of the build.
    let h = world.insert_collider(
        ColliderBuilder::voxels(Vector::new(res, res), &keys)
            .translation(Vector::new(origin.x as f32, origin.y as f32))
            .density(0.0),
        Some(ground),
    );
    (h, keys.len())
}

/// Occupied cells merged into rectangles, each as (lower-left cell,
/// upper-right cell): runs along each row, stacked upward while the next
/// row has exactly the same run. Sorted by lower-left row, then column.
pub fn merged_rectangles(grid: &OccupancyGrid) -> Vec<(Cell, Cell)> {
    merged_rectangles_up_to(grid, usize::MAX).unwrap_or_default()
}

/// [`merged_rectangles`], or `None` as soon as there are more than `limit`.
fn merged_rectangles_up_to(grid: &OccupancyGrid, limit: usize) -> Option<Vec<(Cell, Cell)>> {
    crate::grid::merged_runs(
        grid.width(),
        grid.height(),
        |ix, iy| grid.state(Cell::new(ix, iy)) == crate::grid::CellState::Occupied,
        limit,
    )
}

/// A moving obstacle's collider, centred on its body, and the centre.
fn shape_collider(shape: &Shape, res: f64) -> (Point2, ColliderBuilder) {
    match *shape {
        Shape::Point { at } => (
            at,
            ColliderBuilder::cuboid((res / 2.0) as f32, (res / 2.0) as f32),
        ),
        Shape::Circle { center, radius } => (center, ColliderBuilder::ball(radius as f32)),
        Shape::Rect { min, max } => (
            Point2::new(f64::midpoint(min.x, max.x), f64::midpoint(min.y, max.y)),
            ColliderBuilder::cuboid(
                ((max.x - min.x) / 2.0) as f32,
                ((max.y - min.y) / 2.0) as f32,
            ),
        ),
    }
}

fn to_vec(p: Point2) -> Vector {
    Vector::new(p.x as f32, p.y as f32)
}

/// Rejects a start pose whose disk overlaps an obstacle cell, a moving
/// obstacle present at the start, or a wall.
fn check_start(world: &World, cells: &OccupancyGrid, scene: &Scene, start: Pose) -> Result<()> {
    let r = world.robot.radius;
    let p = start.point();
    let b = &world.bounds;
    let fail = |what: String| {
        Error::argument(
            "start pose",
            format!("({}, {}) with robot.radius {r} m", start.x, start.y),
            format!("a pose whose disk is clear of every obstacle collider and wall ({what})"),
        )
    };
    let margin = 1e-6;
    if p.x - r < b.min.x - margin
        || p.x + r > b.max.x + margin
        || p.y - r < b.min.y - margin
        || p.y + r > b.max.y + margin
    {
        return Err(fail("it crosses the world's bounds".into()));
    }
    let res = cells.resolution();
    let reach = (r / res).ceil() as i64 + 1;
    if let Some(c) = cells.cell_of(p) {
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let (ix, iy) = (i64::from(c.ix) + dx, i64::from(c.iy) + dy);
                let Ok(ix) = u32::try_from(ix) else { continue };
                let Ok(iy) = u32::try_from(iy) else { continue };
                let n = Cell::new(ix, iy);
                if cells.get(n) != Some(crate::grid::CellState::Occupied) {
                    continue;
                }
                let lo = cells.cell_min(n);
                let qx = p.x.clamp(lo.x, lo.x + res);
                let qy = p.y.clamp(lo.y, lo.y + res);
                if (p.x - qx).hypot(p.y - qy) < r - margin {
                    return Err(fail(format!("it overlaps obstacle cell {n}")));
                }
            }
        }
    }
    for i in (0..scene.len()).filter(|&i| scene.ever_moves(i) && scene.is_present(i)) {
        let (centre, _) = shape_collider(&scene.shape_at(i, 0.0), res);
        if centre.distance(p) < r {
            return Err(fail(format!(
                "a moving obstacle's centre is under it (obstacle {i})"
            )));
        }
    }
    Ok(())
}
