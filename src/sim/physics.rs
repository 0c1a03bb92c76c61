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
//!   command to the new one) is held by a speed loop of time constant τ,
//!   whose common force is limited to `m·max_accel` and whose differential
//!   force to `2·I·max_alpha/track` (the motor limits: the assignment's
//!   accelerations are what the robot can do), plus a feed-forward of the
//!   rolling resistance `c m g`. Each wheel holds at most `μ m g / 2`
//!   (traction); a lateral force cancels side-slip up to what friction
//!   leaves, and above it the robot slides. Contacts with obstacles are
//!   frictionless (combined by minimum), so a wall takes the normal
//!   component and traction decides whether the robot stops or slides.
//! - **Noise of its own** ([`PhysicsNoise`], from the run's seed on a stream
//!   apart from the kinematic model's): wheel-speed noise and slip per
//!   control period, and wheel radius, track width and mass errors per run
//!   (the actuator works with the nominal values, the body is the drawn
//!   one).
//! - **Collisions** are real contact: a contact point between the robot and
//!   an obstacle or wall at a signed distance ≤ 0 after a step
//!   (`contact_recycling` off, so distances are exact). rapier's speculative
//!   contacts (distance > 0, within its prediction margin) are not
//!   collisions. An episode runs from the first step in contact to the
//!   first step out of it.
//! - **Executed accelerations** are measured from the body's velocities at
//!   every physics step, leaving out the steps in which a contact impulse
//!   acted (a wall stops the robot faster than its motors can).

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
use crate::geometry::{Pose, Twist};
use crate::grid::{Cell, GridParams, OccupancyGrid};
use crate::world::{
    DriveTrain, GRAVITY, PhysicsNoise, PhysicsParams, Point2, RobotLimits, Scene, Shape,
    TruthGeometry, World,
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
    /// Largest executed |dv/dt| of the body over a physics step, outside the
    /// steps with a contact impulse, m/s².
    pub max_dv_dt: f64,
    /// Largest executed |dω/dt|, likewise, rad/s².
    pub max_domega_dt: f64,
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

/// Obstacle colliders of the physical world.
enum Obstacles {
    /// Cells at the truth resolution; the cells' obstacle counts and the
    /// voxels collider for worlds with events.
    Cells {
        grid: OccupancyGrid,
        coverage: Vec<u16>,
        voxels: Option<ColliderHandle>,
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
    /// Moving obstacles: index, body, collider.
    movers: Vec<(usize, RigidBodyHandle, ColliderHandle)>,
    post_radius: f64,
    report: ContactReport,
    in_contact: bool,
    clearance: f64,
}

/// Checks the physical world's parameters, the robot's limits and drive
/// train, and that the wheel-speed loop is no faster than the step.
fn check_inputs(world: &World, params: &PhysicsParams, period: f64) -> Result<()> {
    params.validate(period)?;
    params.check_truth_cells(&world.bounds)?;
    world.robot.drive.validate(world.robot.radius)?;
    world.robot.limits.validate()?;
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

impl Physics {
    /// Builds the physical world of `world` as `scene` is now, with the
    /// robot at rest at `start`; `period` is the control period and `seed`
    /// draws the truth's noise.
    ///
    /// # Errors
    /// [`Error::Argument`] for bad [`PhysicsParams`] or drive train, or a
    /// start pose whose disk overlaps an obstacle collider or a wall; grid
    /// errors as [`OccupancyGrid::from_shapes`].
    pub fn new(
        world: &World,
        scene: &Scene,
        params: &PhysicsParams,
        period: f64,
        start: Pose,
        seed: u64,
    ) -> Result<Physics> {
        check_inputs(world, params, period)?;
        let dt = params.dt;
        let b = &world.bounds;
        let origin = Point2::new(
            f64::midpoint(b.min.x, b.max.x),
            f64::midpoint(b.min.y, b.max.y),
        );
        let local = Frame { origin };
        let mut world_ = PhysicsWorld::new();
        world_.gravity = Vector::ZERO;
        world_.integration_parameters.dt = dt as f32;
        world_.integration_parameters.contact_recycling = false;
        let ground = world_.insert_body(RigidBodyBuilder::fixed());
        add_walls(&mut world_, world, local, ground);
        let fixed: Vec<(usize, bool)> = (0..scene.len())
            .filter(|&i| !scene.ever_moves(i))
            .map(|i| (i, scene.is_present(i)))
            .collect();
        let (obstacles, colliders, post_radius) = add_obstacles(
            &mut world_,
            world,
            scene,
            &fixed,
            params.truth,
            local,
            ground,
        )?;
        let shapes_truth = matches!(params.truth, TruthGeometry::Shapes { .. });
        let movers = add_movers(&mut world_, scene, post_radius, shapes_truth, local);
        check_start(world, &obstacles, scene, post_radius, shapes_truth, start)?;

        // The body as drawn for this run.
        let nominal = world.robot.drive;
        let noise = params.noise;
        let mut rng = physics_rng(seed);
        let mass_f = 1.0 + noise.mass * clipped_normal(&mut rng);
        let track_f = 1.0 + noise.track_width * clipped_normal(&mut rng);
        let wl = 1.0 + noise.wheel_radius * clipped_normal(&mut rng);
        let wr = 1.0 + noise.wheel_radius * clipped_normal(&mut rng);
        let drawn = BodyDraw {
            mass: nominal.mass * mass_f,
            inertia: nominal.inertia * mass_f,
            track_width: nominal.track_width * track_f,
            wheel_scale: [wl, wr],
        };
        let (robot, robot_collider) = world_.insert(
            RigidBodyBuilder::dynamic()
                .translation(local.vec(start.point()))
                .rotation(start.theta as f32)
                .additional_mass_properties(MassProperties::new(
                    Vector::ZERO,
                    drawn.mass as f32,
                    drawn.inertia as f32,
                ))
                .can_sleep(false)
                .ccd_enabled(true),
            ColliderBuilder::ball(world.robot.radius as f32)
                .density(0.0)
                .friction(0.0)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .active_events(ActiveEvents::COLLISION_EVENTS),
        );
        Ok(Physics {
            world: world_,
            robot,
            robot_collider,
            origin,
            radius: world.robot.radius,
            nominal,
            limits: world.robot.limits,
            drawn,
            noise,
            rng,
            wheel_noise: [0.0; 2],
            slip: [0.0; 2],
            clock: super::NoiseClock::default(),
            last_command: Twist::default(),
            contact_dv: [0.0; 2],
            h: dt,
            t: 0.0,
            failed: false,
            obstacles,
            fixed,
            movers,
            post_radius,
            report: ContactReport {
                episodes: Vec::new(),
                contact_time: 0.0,
                max_penetration: 0.0,
                min_clearance: f64::INFINITY,
                colliders,
                max_dv_dt: 0.0,
                max_domega_dt: 0.0,
                impact_steps: 0,
                body: drawn,
            },
            in_contact: false,
            clearance: f64::INFINITY,
        })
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
        for k in 0..self.fixed.len() {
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

    /// The wheel forces (left, right), N, for the wheel-speed setpoints
    /// `set`: the speed loop of each wheel on its encoder reading, within
    /// the motor and traction limits.
    fn wheel_forces(&self, set: [f64; 2], v: f64, omega: f64) -> [f64; 2] {
        let nom = &self.nominal;
        let body = &self.drawn;
        let half = body.track_width / 2.0;
        // True rolling speeds of the wheels, and what the encoders read
        // (nominal radius, wheel spinning faster than it rolls by the slip).
        let rolling = [v - omega * half, v + omega * half];
        let read = [0, 1].map(|k| rolling[k] / (body.wheel_scale[k] * (1.0 - self.slip[k])));
        let err = [0, 1].map(|k| set[k] - read[k]);
        let tau = nom.motor_time_constant;
        let a = (f64::midpoint(err[0], err[1]) / tau)
            .clamp(-self.limits.max_accel, self.limits.max_accel);
        let alpha = ((err[1] - err[0]) / nom.track_width / tau)
            .clamp(-self.limits.max_alpha, self.limits.max_alpha);
        // The rolling resistance as the body meets it (never more than
        // stops it within the step), with the nominal mass.
        let rolling_ff = -rolling_resistance(nom.mass, nom.rolling_resistance, v, self.h);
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
            + along * self.h / m * dot(forward, left_next);
        let total_grip = 2.0 * self.grip();
        let room = (total_grip * total_grip - wheels_sum * wheels_sum)
            .max(0.0)
            .sqrt();
        let along_left = dot(left_mid, left_next).max(0.5);
        (-m * slip / self.h / along_left).clamp(-room, room)
    }

    /// One physics step toward `command`; movers go to where `scene` has
    /// them.
    fn physics_step(&mut self, command: Twist, scene: Option<&Scene>) {
        let frame = self.frame();
        let (theta, v, _, omega) = self.motion();
        let half_nominal = self.nominal.track_width / 2.0;
        let set = [
            command.v - command.omega * half_nominal + self.wheel_noise[0],
            command.v + command.omega * half_nominal + self.wheel_noise[1],
        ];
        let wheels = self.wheel_forces(set, v, omega);
        let before = self.world.bodies[self.robot].linvel();
        let (s, c) = theta.sin_cos();
        let forward = Vector::new(c as f32, s as f32);
        let left = Vector::new(-s as f32, c as f32);
        let half = self.drawn.track_width / 2.0;
        let rolling =
            rolling_resistance(self.drawn.mass, self.nominal.rolling_resistance, v, self.h);
        // The heading at the end of the step, from the wheels' torque.
        let omega_next = omega + (wheels[1] - wheels[0]) * half / self.drawn.inertia * self.h;
        let (sn, cn) = (theta + omega_next * self.h).sin_cos();
        let (sm, cm) = (theta + omega_next * self.h / 2.0).sin_cos();
        let left_mid = [-sm, cm];
        let lateral_force = self.traction(
            [f64::from(before.x), f64::from(before.y)],
            wheels[0] + wheels[1] + rolling,
            wheels[0] + wheels[1],
            [c, s],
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
                let (centre, _) =
                    shape_collider(&scene.shape_at(i, self.t + self.h), self.post_radius, false);
                self.world.bodies[body].set_next_kinematic_translation(frame.vec(centre));
            }
        }
        self.world.step();
        self.t += self.h;
        let p = self.world.bodies[self.robot].translation();
        if !(p.x.is_finite() && p.y.is_finite()) {
            self.failed = true;
            return;
        }
        let applied =
            forward * (wheels[0] + wheels[1] + rolling) as f32 + side * lateral_force as f32;
        self.after_step(v, omega, before, applied);
    }

    /// Measures the step just taken from (forward speed `v`, yaw rate
    /// `omega`, velocity `before`) under the force `applied`: contacts and
    /// their impulse, executed accelerations, episodes, clearance.
    fn after_step(&mut self, v: f64, omega: f64, before: Vector, applied: Vector) {
        // Real contact: the deepest contact point at a distance <= 0; an
        // impulse: the solver pushed the robot this step.
        let mut deepest = f64::INFINITY;
        let mut impulse = false;
        for pair in self
            .world
            .narrow_phase
            .contact_pairs_with(self.robot_collider)
        {
            if let Some((_, c)) = pair.find_deepest_contact() {
                deepest = deepest.min(f64::from(c.dist));
            }
            impulse |= pair.total_impulse_magnitude() > 0.0;
        }
        let (_, v1, _, omega1) = self.motion();
        // The velocity change that the applied forces do not explain.
        self.contact_dv = if impulse {
            let after = self.world.bodies[self.robot].linvel();
            let m = self.drawn.mass;
            let dv = after - before - applied * (self.h / m) as f32;
            [f64::from(dv.x), f64::from(dv.y)]
        } else {
            [0.0; 2]
        };
        if impulse {
            self.report.impact_steps += 1;
        } else {
            if std::env::var("DBG").is_ok() && (v1 - v).abs() / self.h > 0.3 {
                let (_, _, lat, _) = self.motion();
                let a = self.world.bodies[self.robot].linvel();
                eprintln!(
                    "DBG t {:.2} v {v:.5} v1 {v1:.5} om {omega:.3} lat {lat:.5} applied {applied:?} before {before:?} after {a:?} m {}",
                    self.t, self.drawn.mass
                );
            }
            self.report.max_dv_dt = self.report.max_dv_dt.max((v1 - v).abs() / self.h);
            self.report.max_domega_dt = self
                .report
                .max_domega_dt
                .max((omega1 - omega).abs() / self.h);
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

    fn step(&mut self, command: Twist, dt: f64, scene: Option<&Scene>) {
        if let Some(scene) = scene {
            self.sync(scene);
        }
        let n = (dt / self.h).round().max(1.0) as u32;
        let from = self.last_command;
        for k in 1..=n {
            self.draw_due_noise();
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
            let (colliders, coverage, voxels) =
                add_cells(world_, scene, fixed, &grid, local, ground);
            (
                Obstacles::Cells {
                    grid,
                    coverage,
                    voxels,
                },
                colliders,
                resolution / 2.0,
            )
        }
        TruthGeometry::Shapes { post_radius } => {
            let mut handles = Vec::with_capacity(fixed.len());
            for &(i, present) in fixed {
                let shape = scene.shape_at(i, 0.0);
                let (centre, builder) = shape_collider(&shape, post_radius, true);
                let h = world_.insert_collider(
                    builder.translation(local.vec(centre)).density(0.0),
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
    })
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
fn add_walls(w: &mut PhysicsWorld, world: &World, frame: Frame, ground: RigidBodyHandle) {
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
            ColliderBuilder::cuboid(hx as f32, hy as f32).translation(frame.vec(Point2::new(x, y))),
            Some(ground),
        );
    }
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
