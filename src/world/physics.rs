//! What the physical truth is made of, as the world file states it: the
//! robot's drive train, the fixed physical world (`[physics]`) and the
//! truth's own noise (`[physics_noise]`). Plain parameters with SI units and
//! documented defaults; `sim` builds the rapier2d world from them.

use std::fmt;

use super::FieldProblem;
use crate::error::{Error, Result};
use crate::named::named_enum;

/// Standard gravity, m/s²: the tyres' normal force is `m g`.
pub const GRAVITY: f64 = 9.81;

/// The robot's mass, inertia, wheels, motors and tyres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveTrain {
    /// Mass, kg (> 0).
    pub mass: f64,
    /// Moment of inertia about the vertical axis, kg m² (> 0; default: a
    /// uniform disk of the robot's radius, `m r² / 2`).
    pub inertia: f64,
    /// Distance between the two drive wheels, m (> 0; default `1.6 r`,
    /// wheels inside the disk).
    pub track_width: f64,
    /// Tyre-floor friction coefficient μ (> 0; rubber on a hard floor
    /// 0.8): each wheel holds at most `μ m g / 2` in any direction.
    pub friction: f64,
    /// Rolling resistance coefficient (≥ 0): a force `c m g` against the
    /// motion while the robot rolls.
    pub rolling_resistance: f64,
    /// Time constant of the wheel-speed loop, s (> 0): a wheel-speed error
    /// `e` asks for an acceleration `e / τ` (within the motor limits).
    pub motor_time_constant: f64,
}

impl DriveTrain {
    /// The defaults for a robot of radius `radius`: 1 kg, a uniform disk's
    /// inertia, a track of `1.6 r`, μ 0.8, rolling resistance 0.01, a
    /// 0.05 s wheel-speed loop.
    pub fn for_radius(radius: f64) -> DriveTrain {
        let mass = 1.0;
        DriveTrain {
            mass,
            inertia: 0.5 * mass * radius * radius,
            track_width: 1.6 * radius,
            friction: 0.8,
            rolling_resistance: 0.01,
            motor_time_constant: 0.05,
        }
    }

    /// The first field outside its domain for a robot of radius `radius`:
    /// its name, value and what it accepts. The bounds keep the body a
    /// robot (and its numbers within `f32`): mass 0.01 to 10 000 kg, inertia
    /// 0.01 to 10 `m r²`, a track up to the robot's diameter, friction up
    /// to 10, rolling resistance up to 1, a wheel-speed loop of 1 ms to 10 s.
    pub fn check(&self, radius: f64) -> Option<FieldProblem> {
        let mr2 = self.mass * radius * radius;
        let fields: [(&'static str, f64, f64, f64, &str); 5] = [
            (
                "inertia",
                self.inertia,
                0.01 * mr2,
                10.0 * mr2,
                "kg m^2 (0.01 to 10 m r^2)",
            ),
            (
                "track_width",
                self.track_width,
                1e-3 * radius,
                2.0 * radius,
                "m (up to the robot's diameter)",
            ),
            ("friction", self.friction, 1e-3, 10.0, ""),
            ("rolling_resistance", self.rolling_resistance, 0.0, 1.0, ""),
            (
                "motor_time_constant",
                self.motor_time_constant,
                1e-3,
                10.0,
                "s",
            ),
        ];
        // The mass first: the inertia's bounds are in m r^2.
        if !(self.mass.is_finite() && (0.01..=10_000.0).contains(&self.mass)) {
            return Some(FieldProblem {
                name: "mass",
                value: self.mass,
                expected: "a mass from 0.01 to 10000 kg".into(),
            });
        }
        fields
            .into_iter()
            .find(|&(_, v, lo, hi, _)| !(v.is_finite() && v >= lo && v <= hi))
            .map(|(name, value, lo, hi, unit)| FieldProblem {
                name,
                value,
                expected: format!("a number from {lo} to {hi} {unit}")
                    .trim_end()
                    .to_string(),
            })
    }

    /// [`DriveTrain::check`] as an error.
    ///
    /// # Errors
    /// [`Error::Argument`] naming the field (`robot.mass`, ...).
    pub fn validate(&self, radius: f64) -> Result<()> {
        match self.check(radius) {
            Some(p) => Err(Error::argument(
                format!("robot.{}", p.name),
                p.value,
                p.expected,
            )),
            None => Ok(()),
        }
    }
}

named_enum! {
    /// Where the controller's pose comes from on the physics body.
    pub enum Localization ("localization") {
        /// The body's true pose (a perfect localizer).
        Truth = "truth",
        /// Wheel odometry: the encoders' wheel speeds integrated with the
        /// nominal wheel radii and track, from the start pose; it drifts
        /// from the truth as the wheels slip, differ from nominal, or the
        /// encoders are noisy.
        Odometry = "odometry",
    }
}

named_enum! {
    /// Which geometry the physical world's obstacles have.
    pub enum TruthKind ("truth") {
        /// The obstacle cells at a truth resolution.
        Cells = "cells",
        /// The obstacle shapes themselves.
        Shapes = "shapes",
    }
}

/// The default radius of a point obstacle's post in a world of shapes, m.
pub const DEFAULT_POST_RADIUS: f64 = 0.05;

/// The default physics step, s: the largest step up to it that divides the
/// control period is taken. At it, ds1's six drives are within 2 % of their
/// cross-track RMS and time to goal at 0.001 s (within 0.2 %: docs/models.md's
/// convergence table; `tests/integration/physics_validation.rs` holds it).
pub const DEFAULT_PHYSICS_DT: f64 = 0.02;

/// The largest step up to `dt` that divides `period`, s.
pub fn step_dividing(period: f64, dt: f64) -> f64 {
    let ratio = period / dt;
    if (ratio - ratio.round()).abs() > 1e-6 {
        period / ratio.ceil()
    } else {
        dt
    }
}

/// What a run asks of the physical world instead of the world file's.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhysicsOverrides {
    /// Cells or shapes.
    pub truth: Option<TruthKind>,
    /// The cells' side, m (cells only).
    pub truth_resolution: Option<f64>,
    /// The physics step, s.
    pub dt: Option<f64>,
    /// The truth's noise.
    pub noise: Option<PhysicsNoise>,
    /// Where the controller's pose comes from.
    pub localization: Option<Localization>,
}

/// The geometry of the physical world's obstacles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TruthGeometry {
    /// The obstacle cells (before inflation) at this cell side, m.
    Cells {
        /// Cell side, m (> 0).
        resolution: f64,
    },
    /// The obstacle shapes themselves: circles, rectangles, and points as
    /// posts of this radius, m (> 0).
    Shapes {
        /// Radius of a point obstacle's post, m.
        post_radius: f64,
    },
}

impl fmt::Display for TruthGeometry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TruthGeometry::Cells { resolution } => write!(f, "cells:{resolution}"),
            TruthGeometry::Shapes { post_radius } => write!(f, "shapes:{post_radius}"),
        }
    }
}

/// The truth's noise and model mismatch: standard deviations, drawn from
/// the run's seed. Per-run draws are clipped at ±3 σ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicsNoise {
    /// Noise on each wheel's speed setpoint, m/s, each draw held for
    /// [`super::NOISE_PERIOD`] (0.1 s) of simulated time whatever the
    /// control period, so a short period does not average it away.
    pub wheel_speed: f64,
    /// Longitudinal slip of each wheel (fraction of its rolling speed lost,
    /// `|N(0, σ)|`), drawn with the wheel-speed noise.
    pub slip: f64,
    /// Error of each wheel's radius against the nominal one (fraction),
    /// drawn per run: unequal wheels drive a curve.
    pub wheel_radius: f64,
    /// Error of the track width (fraction), drawn per run.
    pub track_width: f64,
    /// Error of the mass and inertia (fraction), drawn per run.
    pub mass: f64,
    /// Noise of each wheel encoder's speed reading (fraction of the
    /// reading), drawn with the wheel-speed noise: what odometry
    /// integrates on top of the wheels' own errors (optional sixth value,
    /// default 0).
    pub encoder: f64,
}

impl PhysicsNoise {
    /// No noise: the body is the nominal robot.
    pub const NONE: PhysicsNoise = PhysicsNoise {
        wheel_speed: 0.0,
        slip: 0.0,
        wheel_radius: 0.0,
        track_width: 0.0,
        mass: 0.0,
        encoder: 0.0,
    };

    /// The default: 5 mm/s of wheel-speed noise and 1 % slip per period;
    /// 0.5 % wheel radius, 1 % track width and 2 % mass error per run.
    pub const DEFAULT: PhysicsNoise = PhysicsNoise {
        wheel_speed: 0.005,
        slip: 0.01,
        wheel_radius: 0.005,
        track_width: 0.01,
        mass: 0.02,
        encoder: 0.0,
    };

    /// Whether every sigma is zero.
    pub fn is_none(&self) -> bool {
        *self == PhysicsNoise::NONE
    }

    /// Parses `none`, `default`, or `WHEEL_SPEED,SLIP,WHEEL_RADIUS,TRACK,MASS`
    /// with an optional sixth `ENCODER` (m/s, then fractions); `what` names
    /// the source in errors.
    ///
    /// # Errors
    /// [`Error::Argument`] for anything else, a negative sigma, NaN, or a
    /// fraction of 0.3 or more (a robot 3 σ off would not be the robot).
    pub fn parse(s: &str, what: &str) -> Result<PhysicsNoise> {
        match s {
            "none" => return Ok(PhysicsNoise::NONE),
            "default" => return Ok(PhysicsNoise::DEFAULT),
            _ => {}
        }
        let expected = "none, default, or sigmas WHEEL_SPEED,SLIP,WHEEL_RADIUS,TRACK_WIDTH,MASS[,ENCODER] (m/s, then fractions < 0.3), each finite and >= 0";
        let parts: Vec<&str> = s.split(',').map(str::trim).collect();
        if !(5..=6).contains(&parts.len()) {
            return Err(Error::argument(what, s, expected));
        }
        let mut v = [0.0; 6];
        for (slot, p) in v.iter_mut().zip(&parts) {
            *slot = p
                .parse::<f64>()
                .map_err(|_| Error::argument(what, s, expected))?;
        }
        let n = PhysicsNoise {
            wheel_speed: v[0],
            slip: v[1],
            wheel_radius: v[2],
            track_width: v[3],
            mass: v[4],
            encoder: v[5],
        };
        n.validate()
            .map_err(|_| Error::argument(what, s, expected))?;
        Ok(n)
    }

    /// Checks every sigma: finite, ≥ 0, and the fractions below 0.3.
    ///
    /// # Errors
    /// [`Error::Argument`] naming the sigma.
    pub fn validate(&self) -> Result<()> {
        for (name, v, limit) in [
            ("physics_noise.wheel_speed", self.wheel_speed, 10.0),
            ("physics_noise.slip", self.slip, 0.3),
            ("physics_noise.wheel_radius", self.wheel_radius, 0.3),
            ("physics_noise.track_width", self.track_width, 0.3),
            ("physics_noise.mass", self.mass, 0.3),
            ("physics_noise.encoder", self.encoder, 0.3),
        ] {
            if !(v.is_finite() && v >= 0.0 && v < limit) {
                return Err(Error::argument(
                    name,
                    v,
                    format!("a finite sigma >= 0 and < {limit}"),
                ));
            }
        }
        Ok(())
    }
}

impl fmt::Display for PhysicsNoise {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{},{},{},{},{}",
            self.wheel_speed, self.slip, self.wheel_radius, self.track_width, self.mass
        )?;
        // The five-value form of a run without encoder noise prints as it
        // always did.
        if self.encoder != 0.0 {
            write!(f, ",{}", self.encoder)?;
        }
        Ok(())
    }
}

/// The fastest a moving obstacle may go, m/s: the robot's own speed cap
/// ([`crate::world::LIMIT_CAPS`]). At or below it the physics substeps so
/// that no mover travels more than a quarter of the robot's radius in a
/// step, and catches every crossing.
pub const MAX_MOVER_SPEED: f64 = 20.0;

/// Most physics steps in one control period.
pub const MAX_SUBSTEPS_PER_PERIOD: f64 = 10_000.0;

/// How the robot meets obstacles: the contact's material, and when two
/// contacts are one collision episode. `[physics]` in a world file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactParams {
    /// Coulomb friction between the robot's bumper and an obstacle or wall
    /// (≥ 0, at most 10; default 0: a smooth bumper, so a wall takes only
    /// the normal push and the tyres' traction decides whether the robot
    /// stops or slides along it).
    pub friction: f64,
    /// Restitution of that contact, from 0 (default: the bumper absorbs
    /// the impact) to 1 (elastic): the normal speed after an impact over
    /// the normal speed before it. The world is top-down: there is no
    /// bounce height, only a rebound speed.
    pub restitution: f64,
    /// Contacts with one obstacle (the walls count as one) closer in time
    /// than this are one episode, s (default 0.25, ≥ 0).
    pub episode_gap: f64,
    /// ... or whose robot did not move away from the place touched by this
    /// much in between, m (default 0.02, ≥ 0).
    pub episode_gap_distance: f64,
}

impl ContactParams {
    /// A smooth, absorbing bumper; episodes 0.25 s or 2 cm apart.
    pub const DEFAULT: ContactParams = ContactParams {
        friction: 0.0,
        restitution: 0.0,
        episode_gap: 0.25,
        episode_gap_distance: 0.02,
    };

    /// The first field outside its domain: its name (in `[physics]`), value
    /// and what it accepts.
    pub fn check(&self) -> Option<FieldProblem> {
        [
            ("obstacle_friction", self.friction, 10.0, ""),
            ("obstacle_restitution", self.restitution, 1.0, ""),
            ("episode_gap", self.episode_gap, 3600.0, " s"),
            (
                "episode_gap_distance",
                self.episode_gap_distance,
                1000.0,
                " m",
            ),
        ]
        .into_iter()
        .find(|&(_, v, hi, _)| !(v.is_finite() && (0.0..=hi).contains(&v)))
        .map(|(name, value, hi, unit)| FieldProblem {
            name,
            value,
            expected: format!("a number from 0 to {hi}{unit}"),
        })
    }
}

impl Default for ContactParams {
    fn default() -> Self {
        ContactParams::DEFAULT
    }
}

/// The physical world of a run: its step, its obstacles' geometry, its
/// contacts and the truth's noise. A world file's `[physics]` and
/// `[physics_noise]` give the defaults; the planning grid never changes
/// them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicsParams {
    /// Physics step, s; it must divide the control period. Faster motion
    /// takes substeps of it (see [`crate::sim::Physics`]).
    pub dt: f64,
    /// The obstacles' geometry.
    pub truth: TruthGeometry,
    /// The truth's noise.
    pub noise: PhysicsNoise,
    /// The contact's material and episodes.
    pub contact: ContactParams,
    /// Where the body's controller takes its pose from (`[robot]
    /// localization` in a world file).
    pub localization: Localization,
}

impl Default for PhysicsParams {
    /// A 0.02 s step, cells of 0.1 m, default noise and contacts.
    fn default() -> Self {
        PhysicsParams {
            dt: DEFAULT_PHYSICS_DT,
            truth: TruthGeometry::Cells { resolution: 0.1 },
            noise: PhysicsNoise::DEFAULT,
            contact: ContactParams::DEFAULT,
            localization: Localization::Truth,
        }
    }
}

impl PhysicsParams {
    /// These parameters with `o` applied, for a control period of `period`
    /// (a step `o` does not set becomes the largest one up to this one that
    /// divides the period); `finest` is the world's finest grid
    /// resolution, the cells' side when `o` asks for cells of a world of
    /// shapes.
    ///
    /// # Errors
    /// [`Error::Argument`] for a truth resolution asked of shapes.
    pub fn overridden(
        &self,
        o: &PhysicsOverrides,
        period: f64,
        finest: Option<f64>,
    ) -> Result<PhysicsParams> {
        let mut p = *self;
        p.dt = o.dt.unwrap_or_else(|| step_dividing(period, p.dt));
        match (o.truth, o.truth_resolution) {
            (Some(TruthKind::Shapes), Some(r)) => {
                return Err(Error::argument(
                    "physics truth_resolution",
                    r,
                    "none with truth shapes: the shapes have no resolution",
                ));
            }
            (Some(TruthKind::Shapes), None) => {
                if !matches!(p.truth, TruthGeometry::Shapes { .. }) {
                    p.truth = TruthGeometry::Shapes {
                        post_radius: DEFAULT_POST_RADIUS,
                    };
                }
            }
            (Some(TruthKind::Cells) | None, Some(resolution)) => {
                p.truth = TruthGeometry::Cells { resolution };
            }
            (Some(TruthKind::Cells), None) => {
                if !matches!(p.truth, TruthGeometry::Cells { .. }) {
                    p.truth = TruthGeometry::Cells {
                        resolution: finest.unwrap_or(0.1),
                    };
                }
            }
            (None, None) => {}
        }
        if let Some(n) = o.noise {
            p.noise = n;
        }
        if let Some(l) = o.localization {
            p.localization = l;
        }
        Ok(p)
    }

    /// Checks that the truth's cells over `bounds` stay within
    /// [`crate::world::DEFAULT_MAX_CELLS`].
    ///
    /// # Errors
    /// [`Error::Argument`] naming the truth resolution and the smallest one
    /// the world allows.
    pub fn check_truth_cells(&self, bounds: &crate::world::Bounds) -> Result<()> {
        let TruthGeometry::Cells { resolution } = self.truth else {
            return Ok(());
        };
        let cap = crate::world::DEFAULT_MAX_CELLS as f64;
        let cells = (bounds.width() / resolution).ceil() * (bounds.height() / resolution).ceil();
        if cells <= cap {
            return Ok(());
        }
        let smallest = (bounds.width() * bounds.height() / cap).sqrt();
        Err(Error::argument(
            "physics truth_resolution",
            resolution,
            format!(
                "a cell side of at least about {smallest:.3e} m: at most {cap} cells over the world's {} x {} m",
                bounds.width(),
                bounds.height()
            ),
        ))
    }

    /// Checks the step against the control period `period`, the geometry
    /// and the noise.
    ///
    /// # Errors
    /// [`Error::Argument`] naming the parameter.
    pub fn validate(&self, period: f64) -> Result<()> {
        let dt = self.dt;
        let ratio = period / dt;
        if !(dt.is_finite() && dt > 0.0)
            || (ratio - ratio.round()).abs() > 1e-6
            || !(0.5..=MAX_SUBSTEPS_PER_PERIOD).contains(&ratio)
        {
            return Err(Error::argument(
                "physics dt",
                dt,
                format!(
                    "a step > 0 s that divides the control period ({period} s) into at most {MAX_SUBSTEPS_PER_PERIOD} steps"
                ),
            ));
        }
        match self.truth {
            TruthGeometry::Cells { resolution }
                if !(resolution.is_finite() && resolution > 0.0) =>
            {
                Err(Error::argument(
                    "physics truth_resolution",
                    resolution,
                    "a cell size > 0 m",
                ))
            }
            TruthGeometry::Shapes { post_radius }
                if !(post_radius.is_finite() && post_radius > 0.0) =>
            {
                Err(Error::argument(
                    "physics.post_radius",
                    post_radius,
                    "a radius > 0 m",
                ))
            }
            _ => {
                if let Some(p) = self.contact.check() {
                    return Err(Error::argument(
                        format!("physics.{}", p.name),
                        p.value,
                        p.expected,
                    ));
                }
                self.noise.validate()
            }
        }
    }
}
