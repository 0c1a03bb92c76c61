//! The physics truth: a rapier2d world where the robot is a dynamic rigid
//! body driven by wheel forces, among the world's fixed obstacles. This is
//! the only file that uses rapier2d.
//!
//! - **The physical world** belongs to the world file ([`PhysicsParams`]),
//!   never to the planning grid: the obstacle cells before inflation at
//!   the truth resolution ([`TruthGeometry::Cells`]), or the obstacle shapes
//!   themselves ([`TruthGeometry::Shapes`]: balls, cuboids, points as posts).
//!   Cells of a world without events become merged rectangles (greedy: runs
//!   along rows, stacked while the next row has the same run) as cuboids,
//!   or one voxels collider above [`MAX_RECTANGLES`]; a world with events
//!   gets a voxels collider whose cells are switched in place as obstacles
//!   appear and vanish (a count per cell keeps overlapping obstacles
//!   right), or, with shapes, one collider per obstacle, enabled while it
//!   is present. Obstacles that move are kinematic bodies of their own
//!   shape, following the scene between control periods, so they push the
//!   robot. The world's bounds are walls. rapier works in `f32`, so
//!   everything is placed in a frame centred on the world's bounds: a world
//!   at UTM coordinates drives as its translated copy does.
//! - **The robot** is a dynamic disk with the world's mass and moment of
//!   inertia ([`DriveTrain`]), rotations free, never asleep, with
//!   continuous collision detection. Its pose and velocity are read from
//!   the body; nothing sets them. A differential-drive actuator turns the
//!   controller's `(v, ω)` into two wheel forces at `±track/2`: each wheel's
//!   speed setpoint (ramped within the control period from the last
//!   command to the new one) is held by a speed loop of time constant τ
//!   (a first-order lag discretized exactly for the ramp, so that the step
//!   does not change its response), whose common force is limited to
//!   `m·max_accel` and whose differential
//!   force to `2·I·max_alpha/track` (the motor limits: the assignment's
//!   accelerations are what the robot can do), plus a feed-forward of the
//!   rolling resistance `c m g`. Each wheel holds at most `μ m g / 2`
//!   (traction); a lateral force cancels side-slip up to what friction
//!   leaves, and above it the robot slides. Every collider carries the
//!   world's contact material ([`ContactParams`]: by default frictionless
//!   and absorbing, so a wall takes the normal component and traction
//!   decides whether the robot stops or slides).
//! - **Substeps**: a physics step is cut so that neither the robot nor the
//!   robot against the fastest mover present travels more than
//!   [`MAX_TRAVEL`] of the robot's radius in one; speculative contacts
//!   reach beyond that travel, so an approaching robot is stopped at the
//!   surface rather than sunk into it, and a mover up to
//!   [`MAX_MOVER_SPEED`] cannot jump over the robot.
//! - **Noise of its own** ([`PhysicsNoise`], from the run's seed on a stream
//!   apart from the kinematic model's): wheel-speed noise and slip per
//!   control period, and wheel radius, track width and mass errors per run
//!   (the actuator works with the nominal values, the body is the drawn
//!   one).
//! - **Collisions** are real contact: a contact point between the robot and
//!   an obstacle or wall at a signed distance ≤ 0 after a step, or a
//!   speculative contact that pushed the robot in it
//!   (`contact_recycling` off, so distances are exact). A speculative
//!   contact that pushed nothing is no collision. Contacts with one
//!   obstacle (the walls are one) make one [`Episode`] until the robot has
//!   been apart from it for [`ContactParams::episode_gap`] and moved
//!   [`ContactParams::episode_gap_distance`] away from where it touched.
//! - **Odometry**: the wheels' speeds as their encoders read them,
//!   integrated with the nominal track ([`Body::estimate`] under
//!   [`Localization::Odometry`]).
//! - **Executed accelerations** are measured from the body's velocities at
//!   every physics step, leaving out the steps in which a contact impulse
//!   acted (a wall stops the robot faster than its motors can).

use std::collections::HashMap;

use rand::SeedableRng;
use rand::rngs::StdRng;
use rand_distr::{Distribution, StandardNormal};
use rapier2d::math::{IVector, Vector};
use rapier2d::prelude::{
    ActiveEvents, CoefficientCombineRule, ColliderBuilder, ColliderHandle, MassProperties,
    PhysicsWorld, QueryFilter, Ray, RigidBodyBuilder, RigidBodyHandle,
};

use super::Body;
use crate::error::{Error, Result};
use crate::geometry::Point2;
use crate::geometry::{Pose, Twist};
use crate::grid::{Cell, OccupancyGrid};
use crate::world::GridParams;
use crate::world::{
    ContactParams, DriveTrain, EventAction, GRAVITY, Localization, MAX_MOVER_SPEED, PhysicsNoise,
    PhysicsParams, RobotLimits, Scene, Shape, TruthGeometry, World,
};

/// Above this many merged rectangles, a static world uses a voxels collider.
pub const MAX_RECTANGLES: usize = 4096;

/// Which colliders hold the obstacles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Colliders {
    /// This many merged rectangles (cuboids).
    Rectangles(usize),
    /// One voxels collider, with this many filled cells at the start.
    Voxels(usize),
    /// One collider per fixed obstacle shape (this many).
    Shapes(usize),
}

impl std::fmt::Display for Colliders {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Colliders::Rectangles(n) => write!(f, "rectangles:{n}"),
            Colliders::Voxels(n) => write!(f, "voxels:{n}"),
            Colliders::Shapes(n) => write!(f, "shapes:{n}"),
        }
    }
}

/// What the robot touched.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Touched {
    /// One of the world's bounds (the walls count as one obstacle).
    Wall,
    /// The obstacle of this index in the world file.
    Obstacle(usize),
}

/// One collision episode: contacts with one obstacle closer than
/// [`ContactParams::episode_gap`] in time or
/// [`ContactParams::episode_gap_distance`] in separation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Episode {
    /// When contact began, s.
    pub start: f64,
    /// When the last contact of the episode ended, s (the run's end if it
    /// never did).
    pub end: f64,
    /// Where the robot's centre was when it began, m.
    pub at: Point2,
    /// Where the robot's disk first touched the obstacle, m.
    pub point: Point2,
    /// What it touched.
    pub with: Touched,
    /// Deepest penetration in the episode, m.
    pub max_penetration: f64,
    /// Largest normal impulse of a physics step in the episode, N s.
    pub max_impulse: f64,
    /// Largest speed at which the robot and the obstacle approached each
    /// other along the contact normal since they came within rapier's
    /// prediction distance, up to the step of first contact, m/s.
    pub impact_speed: f64,
}

/// What the physics world measured over a run.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactReport {
    /// Collision episodes, in order of their start.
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
    /// Largest executed |dv/dt| of the body over a physics step, outside the
    /// steps with a contact impulse, m/s².
    pub max_dv_dt: f64,
    /// Largest executed |dω/dt|, likewise, rad/s².
    pub max_domega_dt: f64,
    /// Largest speed of the body at the end of a physics step, m/s.
    pub max_speed: f64,
    /// Largest |yaw rate| of the body at the end of a physics step, rad/s.
    pub max_turn_rate: f64,
    /// Physics steps with a contact impulse on the robot.
    pub impact_steps: u64,
    /// The body as drawn for this run (nominal without noise).
    pub body: BodyDraw,
}

/// The robot's physical parameters as drawn for one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyDraw {
    /// Mass, kg.
    pub mass: f64,
    /// Moment of inertia, kg m².
    pub inertia: f64,
    /// Track width, m.
    pub track_width: f64,
    /// Left and right wheel radius against nominal (1 = nominal).
    pub wheel_scale: [f64; 2],
}

impl BodyDraw {
    /// The body of drive train `nominal` drawn from `rng` with `noise`'s
    /// per-run errors (mass and inertia, track, each wheel's radius).
    fn drawn(nominal: &DriveTrain, noise: &PhysicsNoise, rng: &mut StdRng) -> BodyDraw {
        let mass_f = 1.0 + noise.mass * clipped_normal(rng);
        let track_f = 1.0 + noise.track_width * clipped_normal(rng);
        let wl = 1.0 + noise.wheel_radius * clipped_normal(rng);
        let wr = 1.0 + noise.wheel_radius * clipped_normal(rng);
        BodyDraw {
            mass: nominal.mass * mass_f,
            inertia: nominal.inertia * mass_f,
            track_width: nominal.track_width * track_f,
            wheel_scale: [wl, wr],
        }
    }
}

/// Obstacle colliders of the physical world.
enum Obstacles {
    /// Cells at the truth resolution; the cells' obstacle counts and the
    /// voxels collider for worlds with events, and the obstacle each
    /// occupied cell belongs to (the first in the world file that covers
    /// it, among the fixed ones).
    Cells {
        grid: OccupancyGrid,
        coverage: Vec<u16>,
        voxels: Option<ColliderHandle>,
        owners: HashMap<usize, usize>,
    },
    /// One collider per fixed obstacle (index in the scene).
    Shapes {
        colliders: Vec<(usize, ColliderHandle)>,
    },
}

/// The rapier2d world with the robot in it.
pub struct Physics {
    world: PhysicsWorld,
    robot: RigidBodyHandle,
    robot_collider: ColliderHandle,
    /// Where the simulation frame's origin is in the world, m.
    origin: Point2,
    radius: f64,
    nominal: DriveTrain,
    limits: RobotLimits,
    drawn: BodyDraw,
    noise: PhysicsNoise,
    rng: StdRng,
    /// The wheel-speed offsets and slips (left, right) in force: each
    /// draw held for [`crate::world::NOISE_PERIOD`] of simulated time.
    wheel_noise: [f64; 2],
    slip: [f64; 2],
    /// When the wheel noise is drawn again.
    clock: super::NoiseClock,
    last_command: Twist,
    /// The velocity change contacts gave the body in the last step, m/s
    /// (world frame): traction holds against it in the next step.
    contact_dv: [f64; 2],
    h: f64,
    t: f64,
    failed: bool,
    obstacles: Obstacles,
    /// Fixed obstacles, with their presence as applied.
    fixed: Vec<(usize, bool)>,
    /// The entries of `fixed` whose obstacle an event switches.
    toggled: Vec<usize>,
    /// Moving obstacles: index, body, collider.
    movers: Vec<(usize, RigidBodyHandle, ColliderHandle)>,
    post_radius: f64,
    /// The four walls' colliders.
    walls: Vec<ColliderHandle>,
    contact: ContactParams,
    /// Episodes that a contact may still continue.
    open: Vec<OpenEpisode>,
    /// Colliders within the prediction distance of the robot, with the
    /// largest approach speed along the contact normal since they came
    /// within it, m/s.
    approaching: Vec<(ColliderHandle, f64)>,
    /// How the body is run: stopped at contact, coasting.
    modes: Modes,
    /// Where the controller's pose comes from.
    localization: Localization,
    /// The wheel odometry's pose, in the world frame.
    odometry: Pose,
    /// Each encoder's reading error in force (fraction), drawn with the
    /// wheel noise.
    encoder_noise: [f64; 2],
    /// The step of the current substep, s.
    dh: f64,
    /// A bound on how fast the robot nears any obstacle in this step, m/s.
    travel: f64,
    /// A lower bound on the robot's clearance now, m.
    clear_bound: f64,
    /// Measure the clearance after this substep (the last of a period).
    measure_now: bool,
    report: ContactReport,
    in_contact: bool,
    clearance: f64,
}

/// How the body is run.
#[derive(Default)]
struct Modes {
    /// End a step at the first contact (the `stop` collision policy).
    stop_at_contact: bool,
    /// Motors off: the wheels roll free (the tyres still hold sideways).
    coasting: bool,
}

/// An episode a contact may still continue: its index in the report, when
/// and where the robot last touched its obstacle (the place, on the
/// obstacle's body when it moves), and how far it has moved away since.
struct OpenEpisode {
    episode: usize,
    with: Touched,
    last_touch: f64,
    place: Place,
    separated: f64,
}

/// A point on an obstacle: fixed in the world, or on a mover's body.
#[derive(Clone, Copy)]
enum Place {
    Fixed(Vector),
    OnBody(RigidBodyHandle, Vector),
}

/// A contact of one physics step: what, where, how deep, how hard.
struct Touch {
    with: Touched,
    point: Vector,
    place: Place,
    depth: f64,
    impulse: f64,
    approach: f64,
}

/// No moving thing travels more than this fraction of the robot's radius
/// in a physics step: a faster robot or mover takes substeps (a mover
/// would have to travel four times this, the robot's diameter, to pass it
/// unseen).
pub const MAX_TRAVEL: f64 = 0.5;

/// Where in a step the solver's substeps weigh the velocity on average,
/// from its start (0) to its end (1): with the velocity changing evenly
/// over `n` substeps, each moving the body with the velocity at its end,
/// `(n + 1) / (2 n)`; rapier's default is `n` = 4.
const SUBSTEP_WEIGHT: f64 = 5.0 / 8.0;

/// Most substeps of one physics step.
pub const MAX_SUBSTEPS: u32 = 1024;

/// Checks the physical world's parameters, the robot's limits and drive
/// train, and that the wheel-speed loop is no faster than the step.
fn check_inputs(world: &World, params: &PhysicsParams, period: f64) -> Result<()> {
    params.validate(period)?;
    params.check_truth_cells(&world.bounds)?;
    world.robot.drive.validate(world.robot.radius)?;
    world.robot.limits.validate()?;
    for (k, e) in world.events.iter().enumerate() {
        if let EventAction::Move { speed, .. } = e.action
            && !(speed > 0.0 && speed <= MAX_MOVER_SPEED)
        {
            return Err(Error::argument(
                format!("events[{k}].speed"),
                speed,
                format!(
                    "a speed > 0 and at most {MAX_MOVER_SPEED} m/s (the physics catches every crossing up to it)"
                ),
            ));
        }
    }
    if world.robot.drive.motor_time_constant < params.dt {
        return Err(Error::argument(
            "robot.motor_time_constant",
            world.robot.drive.motor_time_constant,
            format!(
                "a time constant of at least the physics step ({} s): a faster speed loop overshoots",
                params.dt
            ),
        ));
    }
    Ok(())
}

/// The rolling resistance on a body of mass `m` rolling forward at `v`,
/// N along its heading: `c m g` against the motion, never more than stops
/// it within a step of `h` s.
fn rolling_resistance(m: f64, c: f64, v: f64, h: f64) -> f64 {
    if v.abs() > 1e-6 {
        -v.signum() * (c * m * GRAVITY).min(m * v.abs() / h)
    } else {
        0.0
    }
}

/// What a physics body is built from: the world and its scene now, the
/// truth's parameters, the control period, the start and the noise's seed.
#[derive(Debug, Clone, Copy)]
pub struct PhysicsSetup<'a> {
    /// The world (bounds, robot, obstacles).
    pub world: &'a World,
    /// Its obstacles as events have left them.
    pub scene: &'a Scene,
    /// The truth's parameters (step, geometry, contact, noise).
    pub params: &'a PhysicsParams,
    /// The control period, s.
    pub period: f64,
    /// Where the robot starts, at rest.
    pub start: Pose,
    /// The seed of the truth's noise.
    pub seed: u64,
}

impl ContactReport {
    /// Nothing touched yet, on a body drawn as `body` among `colliders`.
    fn empty(colliders: Colliders, body: BodyDraw) -> ContactReport {
        ContactReport {
            episodes: Vec::new(),
            contact_time: 0.0,
            max_penetration: 0.0,
            min_clearance: f64::INFINITY,
            colliders,
            max_dv_dt: 0.0,
            max_domega_dt: 0.0,
            max_speed: 0.0,
            max_turn_rate: 0.0,
            impact_steps: 0,
            body,
        }
    }
}

/// A standard normal draw clipped at ±3.
fn clipped_normal(rng: &mut StdRng) -> f64 {
    let z: f64 = StandardNormal.sample(rng);
    z.clamp(-3.0, 3.0)
}

/// The physics noise stream of seed `seed`, apart from the kinematic
/// model's.
fn physics_rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed ^ 0x5048_5953_4943_5321)
}

/// The centre of the world's `bounds`, m: the origin of the frame the
/// physics runs in (its f32 positions are most precise near it).
fn bounds_centre(b: &crate::world::Bounds) -> Point2 {
    Point2::new(
        f64::midpoint(b.min.x, b.max.x),
        f64::midpoint(b.min.y, b.max.y),
    )
}

/// The obstacles and walls of a physical world as built.
struct Scenery {
    /// The four walls' colliders.
    walls: Vec<ColliderHandle>,
    /// Fixed obstacles, with their presence as applied.
    fixed: Vec<(usize, bool)>,
    /// The entries of `fixed` whose obstacle an event switches.
    toggled: Vec<usize>,
    /// The fixed obstacles' colliders.
    obstacles: Obstacles,
    /// Their representation.
    colliders: Colliders,
    /// The size of a point obstacle, m (post radius, or half a truth cell).
    post_radius: f64,
    /// Moving obstacles: index, body, collider.
    movers: Vec<(usize, RigidBodyHandle, ColliderHandle)>,
}

/// Builds the walls, the fixed obstacles of `scene` (as `params.truth`
/// says) and its moving ones into `world_`, in the frame `local`, and
/// checks that the robot's disk at `start` is clear of them.
fn add_scenery(
    world_: &mut PhysicsWorld,
    world: &World,
    scene: &Scene,
    params: &PhysicsParams,
    local: Frame,
    start: Pose,
) -> Result<Scenery> {
    let ground = world_.insert_body(RigidBodyBuilder::fixed());
    let walls = add_walls(world_, world, local, ground);
    let fixed: Vec<(usize, bool)> = (0..scene.len())
        .filter(|&i| !scene.ever_moves(i))
        .map(|i| (i, scene.is_present(i)))
        .collect();
    let toggled: Vec<usize> = (0..fixed.len())
        .filter(|&k| scene.changing().binary_search(&fixed[k].0).is_ok())
        .collect();
    let (obstacles, colliders, post_radius) =
        add_obstacles(world_, world, scene, &fixed, params.truth, local, ground)?;
    let shapes_truth = matches!(params.truth, TruthGeometry::Shapes { .. });
    let movers = add_movers(world_, scene, post_radius, shapes_truth, local);
    check_start(world, &obstacles, scene, post_radius, shapes_truth, start)?;
    Ok(Scenery {
        walls,
        fixed,
        toggled,
        obstacles,
        colliders,
        post_radius,
        movers,
    })
}

/// The robot as drawn for a run, and the RNG that drew it.
struct DrawnRobot {
    /// The body as drawn.
    drawn: BodyDraw,
    /// The physics RNG after the draw.
    rng: StdRng,
    /// The robot's body.
    robot: RigidBodyHandle,
    /// Its collider.
    robot_collider: ColliderHandle,
}

/// Draws the body for this run from the physics RNG of `seed`, gives every
/// collider so far (obstacles and walls) and the robot the contact's
/// material (whatever the combine rule, the pair has these values), and
/// adds the robot at rest at `start`.
fn add_drawn_robot(
    world_: &mut PhysicsWorld,
    world: &World,
    params: &PhysicsParams,
    seed: u64,
    local: Frame,
    start: Pose,
) -> DrawnRobot {
    let mut rng = physics_rng(seed);
    let drawn = BodyDraw::drawn(&world.robot.drive, &params.noise, &mut rng);
    let contact = params.contact;
    for (_, c) in world_.colliders.iter_mut() {
        c.set_friction(contact.friction as f32);
        c.set_restitution(contact.restitution as f32);
    }
    let (robot, robot_collider) = add_robot(
        world_,
        world,
        local.vec(start.point()),
        start.theta,
        &drawn,
        contact,
    );
    DrawnRobot {
        drawn,
        rng,
        robot,
        robot_collider,
    }
}

impl Physics {
    /// Builds the physical world of `setup.world` as `setup.scene` is now,
    /// with the robot at rest at `setup.start` (see [`PhysicsSetup`]).
    ///
    /// # Errors
    /// [`Error::Argument`] for bad [`PhysicsParams`] or drive train, or a
    /// start pose whose disk overlaps an obstacle collider or a wall; grid
    /// errors as [`OccupancyGrid::from_shapes`].
    pub fn new(setup: &PhysicsSetup) -> Result<Physics> {
        let &PhysicsSetup {
            world,
            scene,
            params,
            period,
            start,
            seed,
        } = setup;
        check_inputs(world, params, period)?;
        let dt = params.dt;
        let origin = bounds_centre(&world.bounds);
        let local = Frame { origin };
        let mut world_ = new_world(dt, world.robot.radius);
        let s = add_scenery(&mut world_, world, scene, params, local, start)?;
        let r = add_drawn_robot(&mut world_, world, params, seed, local, start);
        Ok(Physics {
            world: world_,
            robot: r.robot,
            robot_collider: r.robot_collider,
            origin,
            radius: world.robot.radius,
            nominal: world.robot.drive,
            limits: world.robot.limits,
            drawn: r.drawn,
            noise: params.noise,
            rng: r.rng,
            wheel_noise: [0.0; 2],
            slip: [0.0; 2],
            clock: super::NoiseClock::default(),
            last_command: Twist::default(),
            contact_dv: [0.0; 2],
            h: dt,
            t: 0.0,
            failed: false,
            obstacles: s.obstacles,
            toggled: s.toggled,
            fixed: s.fixed,
            movers: s.movers,
            post_radius: s.post_radius,
            walls: s.walls,
            contact: params.contact,
            open: Vec::new(),
            approaching: Vec::new(),
            modes: Modes::default(),
            localization: params.localization,
            odometry: start,
            encoder_noise: [0.0; 2],
            dh: dt,
            travel: 0.0,
            clear_bound: f64::NEG_INFINITY,
            measure_now: true,
            report: ContactReport::empty(s.colliders, r.drawn),
            in_contact: false,
            clearance: f64::INFINITY,
        })
    }

    /// Switches the motors off (`true`: the wheels roll free, slowed by
    /// the rolling resistance alone; the tyres still hold sideways) or on.
    pub fn set_coasting(&mut self, on: bool) {
        self.modes.coasting = on;
    }

    /// What was measured so far.
    pub fn report(&self) -> &ContactReport {
        &self.report
    }

    /// The truth's obstacle cells (`None` when the truth is the shapes).
    pub fn truth_cells(&self) -> Option<&OccupancyGrid> {
        match &self.obstacles {
            Obstacles::Cells { grid, .. } => Some(grid),
            Obstacles::Shapes { .. } => None,
        }
    }

    fn frame(&self) -> Frame {
        Frame {
            origin: self.origin,
        }
    }

    /// Applies the scene's appearances and vanishings to the colliders;
    /// returns how many voxels (or shape colliders) changed.
    pub fn sync(&mut self, scene: &Scene) -> usize {
        let mut edits = 0;
        // Only the obstacles some event switches: not a scan of them all.
        for &k in &self.toggled {
            let (i, was) = self.fixed[k];
            let now = scene.is_present(i);
            if now == was {
                continue;
            }
            self.fixed[k].1 = now;
            match &mut self.obstacles {
                Obstacles::Shapes { colliders } => {
                    if let Some(c) = colliders
                        .get(k)
                        .and_then(|&(_, h)| self.world.colliders.get_mut(h))
                    {
                        c.set_enabled(now);
                        edits += 1;
                    }
                }
                Obstacles::Cells {
                    grid,
                    coverage,
                    voxels,
                    ..
                } => {
                    let cells = grid.shape_cells(&scene.shape_at(i, scene.time()));
                    let Some(collider) = voxels.and_then(|h| self.world.colliders.get_mut(h))
                    else {
                        continue;
                    };
                    let Some(vox) = collider.shape_mut().as_voxels_mut() else {
                        continue;
                    };
                    for c in cells {
                        let n = &mut coverage[grid.index(c)];
                        let before = *n > 0;
                        *n = if now { *n + 1 } else { n.saturating_sub(1) };
                        if before != (*n > 0) {
                            vox.set_voxel(IVector::new(c.ix as i32, c.iy as i32), *n > 0);
                            edits += 1;
                        }
                    }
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
        self.frame()
            .point(self.world.bodies[self.robot].translation())
    }

    /// The body's heading, forward speed, lateral speed and yaw rate.
    fn motion(&self) -> (f64, f64, f64, f64) {
        let b = &self.world.bodies[self.robot];
        let theta = f64::from(b.rotation().angle());
        let (s, c) = theta.sin_cos();
        let v = b.linvel();
        let (vx, vy) = (f64::from(v.x), f64::from(v.y));
        (
            theta,
            vx * c + vy * s,
            -vx * s + vy * c,
            f64::from(b.angvel()),
        )
    }

    /// The wheel forces (left, right), N, for wheel-speed setpoints that
    /// ramp from `set0` to `set1` over the step: the speed loop of each
    /// wheel on its encoder reading, within the motor and traction limits.
    ///
    /// The loop is a first-order lag of time constant τ, discretized
    /// exactly for a setpoint ramping linearly through the step (a
    /// first-order hold): over a step `h` a wheel at `r` under the ramp
    /// `u0 → u1` (slope `s`) reaches `u1 − sτ + (r − u0 + sτ) e^{−h/τ}`, so
    /// the step's velocity change does not depend on `h` as Euler's
    /// `h (u − r) / τ` does.
    fn wheel_forces(&self, set0: [f64; 2], set1: [f64; 2], v: f64, omega: f64) -> [f64; 2] {
        if self.modes.coasting {
            return [0.0; 2];
        }
        let nom = &self.nominal;
        let body = &self.drawn;
        let half = body.track_width / 2.0;
        // True rolling speeds of the wheels, and what the encoders read
        // (nominal radius, wheel spinning faster than it rolls by the slip).
        let rolling = [v - omega * half, v + omega * half];
        let read = [0, 1].map(|k| rolling[k] / (body.wheel_scale[k] * (1.0 - self.slip[k])));
        let tau = nom.motor_time_constant;
        let h = self.dh;
        let decay = (-h / tau).exp();
        let change = [0, 1].map(|k| {
            let slope_tau = (set1[k] - set0[k]) / h * tau;
            set1[k] - slope_tau + (read[k] - set0[k] + slope_tau) * decay - read[k]
        });
        let a = (f64::midpoint(change[0], change[1]) / h)
            .clamp(-self.limits.max_accel, self.limits.max_accel);
        let alpha = ((change[1] - change[0]) / nom.track_width / h)
            .clamp(-self.limits.max_alpha, self.limits.max_alpha);
        // The rolling resistance as the body meets it (never more than
        // stops it within the step), with the nominal mass.
        let rolling_ff = -rolling_resistance(nom.mass, nom.rolling_resistance, v, self.dh);
        let common = nom.mass * a + rolling_ff;
        let diff = nom.inertia * alpha / (nom.track_width / 2.0);
        // Traction: each wheel holds at most mu m g / 2.
        let grip = self.grip();
        [
            ((common - diff) / 2.0).clamp(-grip, grip),
            f64::midpoint(common, diff).clamp(-grip, grip),
        ]
    }

    /// What one wheel's tyre holds, N.
    fn grip(&self) -> f64 {
        self.nominal.friction * self.drawn.mass * GRAVITY / 2.0
    }

    /// The lateral tyre force, N, along `left_mid` (the body's left half
    /// way through the step), that makes the body's velocity at the end of
    /// the step point along its heading then (`left_next` is its left then),
    /// within what the friction circle leaves the tyres; `along` is the
    /// force along the heading now, `forward`. A force at mid-step turns the
    /// velocity without changing its length, as the tyres' continuous
    /// constraint does; one square to the final heading would brake the
    /// robot by `v ω² h / 2` in every turn.
    fn traction(
        &self,
        velocity: [f64; 2],
        along: f64,
        wheels_sum: f64,
        forward: [f64; 2],
        left_mid: [f64; 2],
        left_next: [f64; 2],
    ) -> f64 {
        let m = self.drawn.mass;
        // The side-slip at the end of the step without traction: the
        // body's velocity, what a contact that persists will give it again
        // (static friction holds a robot pressed against a wall; a
        // step-late correction would let it creep), and the drive force
        // turned by the rotation.
        let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
        let slip = dot(velocity, left_next)
            + dot(self.contact_dv, left_next)
            + along * self.dh / m * dot(forward, left_next);
        let total_grip = 2.0 * self.grip();
        let room = (total_grip * total_grip - wheels_sum * wheels_sum)
            .max(0.0)
            .sqrt();
        let along_left = dot(left_mid, left_next).max(0.5);
        (-m * slip / self.dh / along_left).clamp(-room, room)
    }

    /// One physics step toward `command`; movers go to where `scene` has
    /// them.
    fn physics_step(&mut self, from: Twist, command: Twist, scene: Option<&Scene>) {
        let frame = self.frame();
        let (theta, v, _, omega) = self.motion();
        let half_nominal = self.nominal.track_width / 2.0;
        let set = |c: Twist| {
            [
                c.v - c.omega * half_nominal + self.wheel_noise[0],
                c.v + c.omega * half_nominal + self.wheel_noise[1],
            ]
        };
        let wheels = self.wheel_forces(set(from), set(command), v, omega);
        let before = self.world.bodies[self.robot].linvel();
        let half = self.drawn.track_width / 2.0;
        let rolling =
            rolling_resistance(self.drawn.mass, self.nominal.rolling_resistance, v, self.dh);
        // The heading at the end of the step, from the wheels' torque; the
        // forces act in the body's frame half way through the step (the
        // wheels turn with the body while they push: a force along the
        // step's first heading is an error of order ω h).
        let omega_next = omega + (wheels[1] - wheels[0]) * half / self.drawn.inertia * self.dh;
        let (sn, cn) = (theta + omega_next * self.dh).sin_cos();
        let (sm, cm) = (theta + omega_next * self.dh / 2.0).sin_cos();
        let forward = Vector::new(cm as f32, sm as f32);
        let left = Vector::new(-sm as f32, cm as f32);
        let left_mid = [-sm, cm];
        let lateral_force = self.traction(
            [f64::from(before.x), f64::from(before.y)],
            wheels[0] + wheels[1] + rolling,
            wheels[0] + wheels[1],
            [cm, sm],
            left_mid,
            [-sn, cn],
        );
        let side = Vector::new(left_mid[0] as f32, left_mid[1] as f32);
        {
            let body = &mut self.world.bodies[self.robot];
            let centre = body.translation();
            body.reset_forces(false);
            body.reset_torques(false);
            // The left wheel is on the body's left (+y in its frame).
            body.add_force_at_point(
                forward * wheels[0] as f32,
                centre + left * half as f32,
                true,
            );
            body.add_force_at_point(
                forward * wheels[1] as f32,
                centre - left * half as f32,
                true,
            );
            body.add_force(side * lateral_force as f32 + forward * rolling as f32, true);
        }
        if let Some(scene) = scene {
            for &(i, body, _) in &self.movers {
                let (centre, _) = shape_collider(
                    &scene.shape_at(i, self.t + self.dh),
                    self.post_radius,
                    false,
                );
                self.world.bodies[body].set_next_kinematic_translation(frame.vec(centre));
            }
        }
        self.world.integration_parameters.dt = self.dh as f32;
        self.world.step();
        self.t += self.dh;
        let p = self.world.bodies[self.robot].translation();
        if !(p.x.is_finite() && p.y.is_finite()) {
            self.failed = true;
            return;
        }
        let applied =
            forward * (wheels[0] + wheels[1] + rolling) as f32 + side * lateral_force as f32;
        let touches = self.touches(before);
        // A pair that pushed the robot is a touch (see `touches`).
        let pushed = touches.iter().any(|t| t.impulse > 0.0);
        if !pushed {
            self.correct_integration(before, omega);
        }
        self.after_step(v, omega, before, applied, &touches, pushed);
    }

    /// Removes the first-order bias of the solver's integration from a step
    /// in free space: its substeps move the body with the velocity at the
    /// end of each, `SUBSTEP_WEIGHT` of the way from the step's first
    /// velocity to its last, where a velocity changing evenly through the
    /// step moves it half way; the body is set back by the difference
    /// (`(SUBSTEP_WEIGHT - 1/2) h Δv`, and likewise its heading). Not for
    /// a step in which a contact pushed the robot: that is left as the
    /// solver made it.
    fn correct_integration(&mut self, before: Vector, omega0: f64) {
        let k = (SUBSTEP_WEIGHT - 0.5) * self.dh;
        let body = &mut self.world.bodies[self.robot];
        let dv = body.linvel() - before;
        let dw = f64::from(body.angvel()) - omega0;
        let p = body.translation() - dv * k as f32;
        let theta = f64::from(body.rotation().angle()) - dw * k;
        body.set_translation(p, false);
        body.set_rotation(rapier2d::math::Rotation::new(theta as f32), false);
    }

    /// Measures the step just taken from (forward speed `v`, yaw rate
    /// `omega`, velocity `before`) under the force `applied`, with its
    /// `touches` and whether a contact `impulse` pushed the robot: executed
    /// speeds and accelerations, episodes, odometry, clearance.
    fn after_step(
        &mut self,
        v: f64,
        omega: f64,
        before: Vector,
        applied: Vector,
        touches: &[Touch],
        impulse: bool,
    ) {
        let (_, v1, _, omega1) = self.motion();
        let h = self.dh;
        // The velocity change that the applied forces do not explain.
        self.contact_dv = if impulse {
            let after = self.world.bodies[self.robot].linvel();
            let m = self.drawn.mass;
            let dv = after - before - applied * (h / m) as f32;
            [f64::from(dv.x), f64::from(dv.y)]
        } else {
            [0.0; 2]
        };
        if impulse {
            self.report.impact_steps += 1;
        } else {
            self.report.max_dv_dt = self.report.max_dv_dt.max((v1 - v).abs() / h);
            self.report.max_domega_dt = self.report.max_domega_dt.max((omega1 - omega).abs() / h);
        }
        let speed = f64::from(self.world.bodies[self.robot].linvel().length());
        self.report.max_speed = self.report.max_speed.max(speed);
        self.report.max_turn_rate = self.report.max_turn_rate.max(omega1.abs());
        let depth = touches
            .iter()
            .map(|t| t.depth)
            .fold(f64::NEG_INFINITY, f64::max);
        self.in_contact = !touches.is_empty();
        if self.in_contact {
            self.report.contact_time += h;
            self.report.max_penetration = self.report.max_penetration.max(depth);
        }
        self.update_episodes(touches);
        if self.localization == Localization::Odometry {
            self.integrate_odometry((v, omega), (v1, omega1));
        }
        // The clearance changes by at most the step's travel: a step that
        // cannot reach below the least clearance so far needs no query,
        // but the last of a control period does (its sample reads it).
        self.clear_bound -= self.travel * h;
        if self.measure_now || self.in_contact || self.clear_bound <= self.report.min_clearance {
            self.clearance = self.measure_clearance();
            self.clear_bound = self.clearance;
            self.report.min_clearance = self.report.min_clearance.min(self.clearance);
        }
    }

    /// Advances the wheel odometry over the step just taken, from the
    /// forward speed and yaw rate before it (`v0`, `omega0`) to those after
    /// it (`v1`, `omega1`): each wheel's speed is the body's velocity at the
    /// wheel's point along the heading (`v ∓ ω track/2` with the drawn
    /// track), read by its encoder through the drawn wheel radius and the
    /// slip (as the speed loop reads it), with the encoder's noise; the
    /// odometry integrates the two readings of each step with the nominal
    /// track, by the trapezoid rule (heading first, then position along
    /// the headings at the step's two ends).
    fn integrate_odometry(&mut self, (v0, omega0): (f64, f64), (v1, omega1): (f64, f64)) {
        let half = self.drawn.track_width / 2.0;
        let read = |v: f64, omega: f64| {
            let ground = [v - omega * half, v + omega * half];
            let r = [0, 1].map(|k| {
                ground[k] / (self.drawn.wheel_scale[k] * (1.0 - self.slip[k]))
                    * (1.0 + self.encoder_noise[k])
            });
            (
                f64::midpoint(r[0], r[1]),
                (r[1] - r[0]) / self.nominal.track_width,
            )
        };
        let (a, b) = (read(v0, omega0), read(v1, omega1));
        let h = self.dh;
        // Half way, as the body moves once its integration is corrected
        // (`correct_integration`).
        let w = 0.5;
        let o = &mut self.odometry;
        let theta0 = o.theta;
        o.theta += (a.1 + w * (b.1 - a.1)) * h;
        let (s0, c0) = theta0.sin_cos();
        let (s1, c1) = o.theta.sin_cos();
        o.x += (a.0 * c0 + w * (b.0 * c1 - a.0 * c0)) * h;
        o.y += (a.0 * s0 + w * (b.0 * s1 - a.0 * s0)) * h;
    }

    /// The robot's real contacts after a step (a contact point at a signed
    /// distance <= 0, or a speculative one that pushed the robot), one per
    /// obstacle touched, at its deepest point; `before` is the robot's
    /// velocity before the step.
    fn touches(&mut self, before: Vector) -> Vec<Touch> {
        let mut touches: Vec<Touch> = Vec::new();
        let centre = self.world.bodies[self.robot].translation();
        let mut approaching = Vec::new();
        for pair in self
            .world
            .narrow_phase
            .contact_pairs_with(self.robot_collider)
        {
            let Some((manifold, deepest)) = pair.find_deepest_contact() else {
                continue;
            };
            let robot_first = pair.collider1 == self.robot_collider;
            let other = if robot_first {
                pair.collider2
            } else {
                pair.collider1
            };
            // From the robot toward the obstacle.
            let normal = if robot_first {
                manifold.data.normal
            } else {
                -manifold.data.normal
            };
            let dist = f64::from(deepest.dist);
            // The approach speed since the pair came within the prediction
            // distance: the speculative contact slows the robot before it
            // touches, so the step of touching alone would understate it.
            let other_velocity = self
                .world
                .colliders
                .get(other)
                .and_then(rapier2d::prelude::Collider::parent)
                .map_or(Vector::ZERO, |b| self.world.bodies[b].linvel());
            let approach = f64::from((before - other_velocity).dot(normal)).max(0.0);
            let approach = self
                .approaching
                .iter()
                .find(|a| a.0 == other)
                .map_or(approach, |a| a.1.max(approach));
            approaching.push((other, approach));
            // Touching: at a distance <= 0, or stopped short of it by the
            // speculative contact's impulse within this step (a robot that
            // rebounds at restitution > 0 turns before it reaches the
            // surface, yet it hit).
            let impulse = f64::from(pair.total_impulse_magnitude());
            if dist > 0.0 && impulse <= 0.0 {
                continue;
            }
            // The touched point on the robot's disk, and a point just
            // inside the obstacle (to find its cell).
            let point = centre + normal * self.radius as f32;
            let inside = centre + normal * (self.radius + dist / 2.0 + 1e-5) as f32;
            let Some((with, body)) = self.identify(other, inside) else {
                continue;
            };
            let place = match body {
                Some(b) => Place::OnBody(b, point - self.world.bodies[b].translation()),
                None => Place::Fixed(point),
            };
            let touch = Touch {
                with,
                point,
                place,
                depth: (-dist).max(0.0),
                impulse,
                approach,
            };
            match touches.iter_mut().find(|t| t.with == with) {
                Some(t) => {
                    t.impulse += touch.impulse;
                    if touch.depth > t.depth {
                        t.depth = touch.depth;
                        t.point = touch.point;
                        t.place = touch.place;
                    }
                    t.approach = t.approach.max(touch.approach);
                }
                None => touches.push(touch),
            }
        }
        touches.sort_by_key(|t| t.with);
        self.approaching = approaching;
        touches
    }

    /// What collider `other` is (a wall, a fixed obstacle, a mover with its
    /// body), `inside` a point just inside it in the simulation frame.
    fn identify(
        &self,
        other: ColliderHandle,
        inside: Vector,
    ) -> Option<(Touched, Option<RigidBodyHandle>)> {
        if self.walls.contains(&other) {
            return Some((Touched::Wall, None));
        }
        if let Some(&(i, body, _)) = self.movers.iter().find(|m| m.2 == other) {
            return Some((Touched::Obstacle(i), Some(body)));
        }
        match &self.obstacles {
            // Each shape's collider carries its obstacle's index + 1.
            Obstacles::Shapes { .. } => self
                .world
                .colliders
                .get(other)
                .and_then(|c| c.user_data.checked_sub(1))
                .and_then(|i| usize::try_from(i).ok())
                .map(|i| (Touched::Obstacle(i), None)),
            Obstacles::Cells { grid, owners, .. } => {
                let p = self.frame().point(inside);
                let c = grid.cell_of(p)?;
                // The point may land a rounding outside the cell touched:
                // the nearest owned cell around it.
                let near = (-1i64..=1)
                    .flat_map(|dy| (-1i64..=1).map(move |dx| (dx, dy)))
                    .filter_map(|(dx, dy)| {
                        let ix = u32::try_from(i64::from(c.ix) + dx).ok()?;
                        let iy = u32::try_from(i64::from(c.iy) + dy).ok()?;
                        let n = Cell::new(ix, iy);
                        grid.get(n)?;
                        let owner = *owners.get(&grid.index(n))?;
                        Some((dx.abs() + dy.abs(), owner))
                    })
                    .min();
                near.map(|(_, i)| (Touched::Obstacle(i), None))
            }
        }
    }

    /// Opens, continues and closes episodes with this step's `touches`: a
    /// touch continues its obstacle's open episode; an episode closes once
    /// the robot has been apart from its obstacle for the episode gap and
    /// moved the gap distance away from the place last touched.
    fn update_episodes(&mut self, touches: &[Touch]) {
        let t = self.t;
        let centre = self.world.bodies[self.robot].translation();
        let (gap, gap_distance) = (self.contact.episode_gap, self.contact.episode_gap_distance);
        let radius = self.radius;
        let bodies = &self.world.bodies;
        self.open.retain_mut(|o| {
            if touches.iter().any(|x| x.with == o.with) {
                return true;
            }
            let place = match o.place {
                Place::Fixed(p) => p,
                Place::OnBody(b, offset) => bodies[b].translation() + offset,
            };
            let apart = f64::from((centre - place).length()) - radius;
            o.separated = o.separated.max(apart);
            !(t - o.last_touch >= gap - 1e-9 && o.separated >= gap_distance)
        });
        for x in touches {
            if let Some(o) = self.open.iter_mut().find(|o| o.with == x.with) {
                o.last_touch = t;
                o.place = x.place;
                o.separated = 0.0;
                let e = &mut self.report.episodes[o.episode];
                e.end = t;
                e.max_penetration = e.max_penetration.max(x.depth);
                e.max_impulse = e.max_impulse.max(x.impulse);
                continue;
            }
            self.open.push(OpenEpisode {
                episode: self.report.episodes.len(),
                with: x.with,
                last_touch: t,
                place: x.place,
                separated: 0.0,
            });
            let frame = self.frame();
            self.report.episodes.push(Episode {
                start: t,
                end: t,
                at: frame.point(centre),
                point: frame.point(x.point),
                with: x.with,
                max_penetration: x.depth,
                max_impulse: x.impulse,
                impact_speed: x.approach,
            });
        }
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

    /// The substeps of the next physics step: enough that neither the
    /// robot (at its speed now plus what traction can add in the step) nor
    /// the robot against the fastest mover present travels more than
    /// [`MAX_TRAVEL`] of the robot's radius in one, at most
    /// [`MAX_SUBSTEPS`].
    fn substeps(&mut self, scene: Option<&Scene>) -> u32 {
        let h = self.h;
        let v = f64::from(self.world.bodies[self.robot].linvel().length());
        let mut speed = v + self.nominal.friction * GRAVITY * h;
        if let Some(scene) = scene {
            let fastest = self
                .movers
                .iter()
                .filter(|&&(i, ..)| scene.is_present(i))
                .map(|&(i, ..)| {
                    let a = scene.shape_at(i, self.t).anchor();
                    a.distance(scene.shape_at(i, self.t + h).anchor()) / h
                })
                .fold(0.0, f64::max);
            speed += fastest;
        }
        self.travel = speed;
        let n = (speed * h / (MAX_TRAVEL * self.radius)).ceil();
        if n.is_finite() && n > 1.0 {
            n.min(f64::from(MAX_SUBSTEPS)) as u32
        } else {
            1
        }
    }

    /// Draws the wheel-speed noise and slip when the last draw has been
    /// held for [`crate::world::NOISE_PERIOD`] (checked before each physics step, so
    /// that the noise a drive feels does not depend on its control period:
    /// at a 0.1 s period this is one draw at the start of each period, at
    /// 0.01 s one every ten periods, at 0.3 s three a period).
    fn draw_due_noise(&mut self) {
        // Half a step of slack: the clock sums steps in floating point.
        if !self.clock.due(self.t, 0.5 * self.h) {
            return;
        }
        let n = self.noise;
        for k in 0..2 {
            self.wheel_noise[k] = n.wheel_speed * clipped_normal(&mut self.rng);
            self.slip[k] = (n.slip * clipped_normal(&mut self.rng)).abs().min(0.5);
        }
        // Drawn only when asked for: runs without encoder noise keep the
        // random stream they always had.
        if n.encoder > 0.0 {
            for k in 0..2 {
                self.encoder_noise[k] = n.encoder * clipped_normal(&mut self.rng);
            }
        }
    }
}

/// The simulation frame: world points less `origin`, in `f32`.
#[derive(Clone, Copy)]
struct Frame {
    origin: Point2,
}

impl Frame {
    fn vec(self, p: Point2) -> Vector {
        Vector::new((p.x - self.origin.x) as f32, (p.y - self.origin.y) as f32)
    }

    fn point(self, v: Vector) -> Point2 {
        Point2::new(
            f64::from(v.x) + self.origin.x,
            f64::from(v.y) + self.origin.y,
        )
    }
}

impl Body for Physics {
    fn pose(&self) -> Pose {
        if self.failed {
            return Pose::new(f64::NAN, f64::NAN, f64::NAN);
        }
        let p = self.position();
        let (theta, ..) = self.motion();
        Pose::new(p.x, p.y, theta)
    }

    fn velocity(&self) -> Twist {
        let (_, v, _, omega) = self.motion();
        Twist::new(v, omega)
    }

    fn estimate(&self) -> Pose {
        match self.localization {
            Localization::Truth => self.pose(),
            Localization::Odometry if self.failed => Pose::new(f64::NAN, f64::NAN, f64::NAN),
            Localization::Odometry => self.odometry,
        }
    }

    fn step(&mut self, command: Twist, dt: f64, scene: Option<&Scene>) {
        if let Some(scene) = scene {
            self.sync(scene);
        }
        let n = (dt / self.h).round().max(1.0) as u32;
        let from = self.last_command;
        let at = |f: f64| {
            Twist::new(
                from.v + (command.v - from.v) * f,
                from.omega + (command.omega - from.omega) * f,
            )
        };
        for k in 0..n {
            self.draw_due_noise();
            let m = self.substeps(scene);
            let last_step = k + 1 == n;
            self.dh = self.h / f64::from(m);
            for j in 0..m {
                let f = |j: u32| (f64::from(k) + f64::from(j) / f64::from(m)) / f64::from(n);
                self.measure_now = last_step && j + 1 == m;
                self.physics_step(at(f(j)), at(f(j + 1)), scene);
                if self.failed {
                    return;
                }
                if self.modes.stop_at_contact && self.in_contact {
                    self.last_command = command;
                    return;
                }
            }
        }
        self.last_command = command;
    }

    fn stop_at_contact(&mut self) {
        self.modes.stop_at_contact = true;
    }

    fn touched(&self) -> bool {
        !self.report.episodes.is_empty()
    }

    fn executed_speeds(&self) -> Option<(f64, f64)> {
        Some((self.report.max_speed, self.report.max_turn_rate))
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

    fn executed_accelerations(&self) -> Option<(f64, f64)> {
        Some((self.report.max_dv_dt, self.report.max_domega_dt))
    }

    fn ray_hit(&self, from: Point2, to: Point2) -> Option<Point2> {
        let frame = self.frame();
        let (o, t) = (frame.vec(from), frame.vec(to));
        let ray = Ray::new(o, t - o);
        let filter = QueryFilter::default().exclude_rigid_body(self.robot);
        let (_, toi) = self.world.cast_ray(&ray, 1.0, true, filter)?;
        (toi < 1.0).then(|| frame.point(ray.point_at(toi)))
    }
}

/// An empty top-down rapier world stepping `dt` for a robot of `radius`.
fn new_world(dt: f64, radius: f64) -> PhysicsWorld {
    let mut w = PhysicsWorld::new();
    w.gravity = Vector::ZERO;
    let p = &mut w.integration_parameters;
    p.dt = dt as f32;
    p.contact_recycling = false;
    // Speculative contacts out to more than a substep's travel (half a
    // radius): the solver stops an approaching robot at the surface
    // instead of the CCD clamp's standoff inside it.
    p.normalized_prediction_distance = (0.6 * radius).max(0.02) as f32;
    p.normalized_allowed_linear_error = (0.01 * radius).min(0.001) as f32;
    w
}

/// The robot's body (`drawn`, at rest at `at` heading `theta` in the
/// simulation frame) and its disk, of the contact material `contact`.
fn add_robot(
    world_: &mut PhysicsWorld,
    world: &World,
    at: Vector,
    theta: f64,
    drawn: &BodyDraw,
    contact: ContactParams,
) -> (RigidBodyHandle, ColliderHandle) {
    world_.insert(
        RigidBodyBuilder::dynamic()
            .translation(at)
            .rotation(theta as f32)
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                drawn.mass as f32,
                drawn.inertia as f32,
            ))
            .can_sleep(false)
            .ccd_enabled(true),
        ColliderBuilder::ball(world.robot.radius as f32)
            .density(0.0)
            .friction(contact.friction as f32)
            .restitution(contact.restitution as f32)
            .friction_combine_rule(CoefficientCombineRule::Average)
            .restitution_combine_rule(CoefficientCombineRule::Average)
            .active_events(ActiveEvents::COLLISION_EVENTS),
    )
}

/// The fixed obstacles' colliders as `truth` says (see the module's
/// documentation); returns them, their representation and the size of a
/// point obstacle (post radius, or half a truth cell).
fn add_obstacles(
    world_: &mut PhysicsWorld,
    world: &World,
    scene: &Scene,
    fixed: &[(usize, bool)],
    truth: TruthGeometry,
    local: Frame,
    ground: RigidBodyHandle,
) -> Result<(Obstacles, Colliders, f64)> {
    Ok(match truth {
        TruthGeometry::Cells { resolution } => {
            add_cell_obstacles(world_, world, scene, fixed, resolution, local, ground)?
        }
        TruthGeometry::Shapes { post_radius } => {
            add_shape_obstacles(world_, scene, fixed, post_radius, local, ground)
        }
    })
}

/// The fixed obstacles as truth cells of `resolution` m (the present ones
/// rasterized, uninflated), with each cell's first obstacle as its owner;
/// as [`add_obstacles`].
fn add_cell_obstacles(
    world_: &mut PhysicsWorld,
    world: &World,
    scene: &Scene,
    fixed: &[(usize, bool)],
    resolution: f64,
    local: Frame,
    ground: RigidBodyHandle,
) -> Result<(Obstacles, Colliders, f64)> {
    let grid_params = GridParams {
        resolution,
        inflation: 0.0,
        ..GridParams::default()
    };
    let grid = if scene.is_static() {
        OccupancyGrid::from_shapes(&world.bounds, scene.shapes(), &grid_params)?
    } else {
        let shapes = fixed
            .iter()
            .filter(|(_, p)| *p)
            .map(|&(i, _)| scene.shape_at(i, 0.0))
            .collect::<Vec<_>>();
        OccupancyGrid::from_shapes(&world.bounds, shapes.iter(), &grid_params)?
    };
    let (colliders, coverage, voxels) = add_cells(world_, scene, fixed, &grid, local, ground);
    let mut owners = HashMap::new();
    for &(i, _) in fixed {
        for c in grid.shape_cells(&scene.shape_at(i, 0.0)) {
            owners.entry(grid.index(c)).or_insert(i);
        }
    }
    Ok((
        Obstacles::Cells {
            grid,
            coverage,
            voxels,
            owners,
        },
        colliders,
        resolution / 2.0,
    ))
}

/// The fixed obstacles as their own shapes (a point as a post of
/// `post_radius` m), each enabled when present; as [`add_obstacles`].
fn add_shape_obstacles(
    world_: &mut PhysicsWorld,
    scene: &Scene,
    fixed: &[(usize, bool)],
    post_radius: f64,
    local: Frame,
    ground: RigidBodyHandle,
) -> (Obstacles, Colliders, f64) {
    let mut handles = Vec::with_capacity(fixed.len());
    for &(i, present) in fixed {
        let shape = scene.shape_at(i, 0.0);
        let (centre, builder) = shape_collider(&shape, post_radius, true);
        let h = world_.insert_collider(
            builder
                .translation(local.vec(centre))
                .density(0.0)
                .user_data(i as u128 + 1),
            Some(ground),
        );
        if let Some(c) = world_.colliders.get_mut(h) {
            c.set_enabled(present);
        }
        handles.push((i, h));
    }
    let n = handles.len();
    (
        Obstacles::Shapes { colliders: handles },
        Colliders::Shapes(n),
        post_radius,
    )
}

/// The obstacle cells' colliders: merged rectangles or voxels (see the
/// module's documentation); returns the representation, the cells' obstacle
/// counts (for worlds with events) and the voxels collider.
fn add_cells(
    world_: &mut PhysicsWorld,
    scene: &Scene,
    fixed: &[(usize, bool)],
    cells: &OccupancyGrid,
    frame: Frame,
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
                let centre = Point2::new(f64::midpoint(lo.x, hi.x), f64::midpoint(lo.y, hi.y));
                world_.insert_collider(
                    ColliderBuilder::cuboid(half.x, half.y)
                        .translation(frame.vec(centre))
                        .density(0.0),
                    Some(ground),
                );
            }
            Colliders::Rectangles(rects.len())
        } else {
            let (h, n) = add_voxels(world_, cells, frame, ground);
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
        let (h, n) = add_voxels(world_, cells, frame, ground);
        voxels = Some(h);
        Colliders::Voxels(n)
    };
    (colliders, coverage, voxels)
}

/// A kinematic body for each obstacle that ever moves, enabled while
/// present; a point is a post of `size` (radius, or half side of a square
/// cell when `round` is false).
fn add_movers(
    world_: &mut PhysicsWorld,
    scene: &Scene,
    size: f64,
    round: bool,
    frame: Frame,
) -> Vec<(usize, RigidBodyHandle, ColliderHandle)> {
    let mut movers = Vec::new();
    for i in (0..scene.len()).filter(|&i| scene.ever_moves(i)) {
        let shape = scene.shape_at(i, 0.0);
        let (centre, builder) = shape_collider(&shape, size, round);
        let body = world_.insert_body(
            RigidBodyBuilder::kinematic_position_based().translation(frame.vec(centre)),
        );
        let collider = world_.insert_collider(builder, Some(body));
        if let Some(c) = world_.colliders.get_mut(collider) {
            c.set_enabled(scene.is_present(i));
        }
        movers.push((i, body, collider));
    }
    movers
}

/// The world's bounds as four walls 1 m thick, outside the bounds.
fn add_walls(
    w: &mut PhysicsWorld,
    world: &World,
    frame: Frame,
    ground: RigidBodyHandle,
) -> Vec<ColliderHandle> {
    let b = &world.bounds;
    let t = 1.0;
    let (cx, cy) = (
        f64::midpoint(b.min.x, b.max.x),
        f64::midpoint(b.min.y, b.max.y),
    );
    let (hw, hh) = (b.width() / 2.0 + t, b.height() / 2.0 + t);
    [
        (b.min.x - t / 2.0, cy, t / 2.0, hh),
        (b.max.x + t / 2.0, cy, t / 2.0, hh),
        (cx, b.min.y - t / 2.0, hw, t / 2.0),
        (cx, b.max.y + t / 2.0, hw, t / 2.0),
    ]
    .into_iter()
    .map(|(x, y, hx, hy)| {
        w.insert_collider(
            ColliderBuilder::cuboid(hx as f32, hy as f32).translation(frame.vec(Point2::new(x, y))),
            Some(ground),
        )
    })
    .collect()
}

/// One voxels collider with the occupied cells of `cells`; returns it and
/// the number of cells.
fn add_voxels(
    world: &mut PhysicsWorld,
    cells: &OccupancyGrid,
    frame: Frame,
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
            .translation(frame.vec(origin))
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

/// An obstacle's collider, centred on its body, and the centre; a point is
/// a post of `size` (a ball of that radius when `round`, else a square of
/// that half side).
fn shape_collider(shape: &Shape, size: f64, round: bool) -> (Point2, ColliderBuilder) {
    match *shape {
        Shape::Point { at } => (
            at,
            if round {
                ColliderBuilder::ball(size as f32)
            } else {
                ColliderBuilder::cuboid(size as f32, size as f32)
            },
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

/// Distance from `p` to the shape's solid (negative inside a circle or
/// post), m.
fn shape_distance(shape: &Shape, p: Point2, size: f64, round: bool) -> f64 {
    let rect = |lo: Point2, hi: Point2| {
        let qx = p.x.clamp(lo.x, hi.x);
        let qy = p.y.clamp(lo.y, hi.y);
        (p.x - qx).hypot(p.y - qy)
    };
    match *shape {
        Shape::Point { at } if round => at.distance(p) - size,
        Shape::Point { at } => rect(
            Point2::new(at.x - size, at.y - size),
            Point2::new(at.x + size, at.y + size),
        ),
        Shape::Circle { center, radius } => center.distance(p) - radius,
        Shape::Rect { min, max } => rect(min, max),
    }
}

/// The first occupied cell of `cells` (row by row from below the disk's
/// cell) that the disk of radius `r` m at `p` overlaps by more than
/// `margin` m, if any.
fn overlapped_cell(cells: &OccupancyGrid, p: Point2, r: f64, margin: f64) -> Option<Cell> {
    let res = cells.resolution();
    let reach = (r / res).ceil() as i64 + 1;
    let c = cells.cell_of(p)?;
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
                return Some(n);
            }
        }
    }
    None
}

/// Rejects a start pose whose disk overlaps an obstacle collider (cells or
/// shapes), a moving obstacle present at the start, or a wall.
fn check_start(
    world: &World,
    obstacles: &Obstacles,
    scene: &Scene,
    size: f64,
    round: bool,
    start: Pose,
) -> Result<()> {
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
    match obstacles {
        Obstacles::Cells { grid: cells, .. } => {
            if let Some(n) = overlapped_cell(cells, p, r, margin) {
                return Err(fail(format!("it overlaps obstacle cell {n}")));
            }
        }
        Obstacles::Shapes { colliders } => {
            for &(i, _) in colliders {
                if scene.is_present(i)
                    && shape_distance(&scene.shape_at(i, 0.0), p, size, round) < r - margin
                {
                    return Err(fail(format!("it overlaps obstacle {i}")));
                }
            }
        }
    }
    for i in (0..scene.len()).filter(|&i| scene.ever_moves(i) && scene.is_present(i)) {
        if shape_distance(&scene.shape_at(i, 0.0), p, size, round) < r - margin {
            return Err(fail(format!("it overlaps moving obstacle {i}")));
        }
    }
    Ok(())
}
