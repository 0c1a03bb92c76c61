//! The plain parameters a world file sets for the floors above: how to
//! rasterize it (`[[grids]]`), the controller (`[control]`) and the
//! kinematic reference's noise (`[noise]`). Each struct validates itself;
//! `grid`, `control` and `sim` use them.

use std::fmt;

use super::RobotLimits;
use crate::error::{Error, Result};
use crate::named::named_enum;

/// Default cap on the number of cells of one grid (25 million: 375 MB of
/// A* search buffers at 15 bytes per cell).
pub const DEFAULT_MAX_CELLS: u64 = 25_000_000;

/// The memory a grid and its search buffers may take: 8 GiB.
pub const MEMORY_CAP: u64 = 8 << 30;

/// What one cell costs at the least, bytes: the grid and offline A*'s
/// buffers (g, parent, meta and touched marks; 14 bytes measured). Each
/// planner's own need is checked against [`MEMORY_CAP`] before a query
/// runs (`crate::plan::PlannerKind::bytes_per_cell`).
pub const BYTES_PER_CELL: u64 = 16;

/// The largest grid gridnav builds whatever `max_cells` says: what
/// [`MEMORY_CAP`] holds at [`BYTES_PER_CELL`] (about 537 million cells),
/// checked before anything is allocated.
pub const HARD_MAX_CELLS: u64 = MEMORY_CAP / BYTES_PER_CELL;

named_enum! {
    /// How inflation grows around an occupied cell.
    #[derive(Default)]
    pub enum InflationShape ("inflation shape") {
        /// Every cell whose centre is within the radius in both axes
        /// (Chebyshev distance): the assignment's "±3 cells" square.
        #[default]
        Square = "square",
        /// Every cell whose centre is within the radius (Euclidean distance).
        Disk = "disk",
    }
}

/// How to rasterize a world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridParams {
    /// Cell side, m (> 0; ds1 uses 1.0 and 0.1).
    pub resolution: f64,
    /// Inflation radius around occupied cells, m, measured between cell
    /// centres (>= 0; ds1 fine uses 0.3).
    pub inflation: f64,
    /// Square (Chebyshev) or disk (Euclidean) inflation.
    pub inflation_shape: InflationShape,
    /// Largest number of cells allowed, a guard against typos in the resolution.
    pub max_cells: u64,
    /// Whether the world's bounds (its walls) are inflated too, as a
    /// costmap treats the map's edge: the free cells within the inflation
    /// radius of a wall (measured from their centre to the centre of the
    /// wall cell just outside) become inflated. Off by default, as the
    /// assignment's grids have it.
    pub inflate_bounds: bool,
}

impl GridParams {
    /// Checks the resolution (finite, > 0) and the inflation (finite, ≥ 0);
    /// the cell count is checked against `max_cells` when a grid is built.
    ///
    /// # Errors
    /// [`Error::Argument`] naming `resolution` or `inflation`.
    pub fn validate(&self) -> Result<()> {
        if !(self.resolution.is_finite() && self.resolution > 0.0) {
            return Err(Error::argument(
                "resolution",
                self.resolution,
                "a cell size > 0 m",
            ));
        }
        if !(self.inflation.is_finite() && self.inflation >= 0.0) {
            return Err(Error::argument(
                "inflation",
                self.inflation,
                "a radius >= 0 m",
            ));
        }
        Ok(())
    }
}

impl Default for GridParams {
    fn default() -> Self {
        GridParams {
            resolution: 1.0,
            inflation: 0.0,
            inflation_shape: InflationShape::Square,
            max_cells: DEFAULT_MAX_CELLS,
            inflate_bounds: false,
        }
    }
}

named_enum! {
    /// Which controller.
    pub enum ControllerKind ("controller") {
        /// Proportional only (the integral gains are ignored).
        P = "p",
        /// Proportional-integral, with braking profiles, turning in place
        /// and anti-windup (gridnav's own).
        Pi = "pi",
        /// The course write-up's PI as written: `v = kp_v·d + ki_v·Σd` and
        /// `ω = kp_ω·e + ki_ω·Σe`, plain sums over control periods, no
        /// braking, no turning in place, no anti-windup.
        CoursePi = "course-pi",
    }
}

/// Gains, tolerances and the control period. SI units; defaults drive the
/// ds1 cases.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlParams {
    /// P or PI.
    pub kind: ControllerKind,
    /// Proportional gain on distance, 1/s.
    pub kp_v: f64,
    /// Integral gain on distance, 1/s².
    pub ki_v: f64,
    /// Proportional gain on heading error, 1/s.
    pub kp_omega: f64,
    /// Integral gain on heading error, 1/s².
    pub ki_omega: f64,
    /// Largest |∫d dt|, m·s (anti-windup clamp).
    pub integral_limit_v: f64,
    /// Largest |∫e dt|, rad·s (anti-windup clamp).
    pub integral_limit_omega: f64,
    /// Control period, s.
    pub period: f64,
    /// A waypoint is reached within this distance, m, or once passed.
    pub waypoint_tolerance: f64,
    /// The goal is reached within this distance, m.
    pub goal_tolerance: f64,
    /// Heading error above which the robot turns in place, rad.
    pub turn_in_place: f64,
    /// Speed through a turn of 90° or more, m/s (turns below it blend up to
    /// the speed cap as cos⁴ of the turn angle).
    pub corner_speed: f64,
}

impl Default for ControlParams {
    fn default() -> Self {
        ControlParams {
            kind: ControllerKind::Pi,
            kp_v: 1.5,
            ki_v: 0.2,
            kp_omega: 4.0,
            ki_omega: 0.2,
            integral_limit_v: 0.2,
            integral_limit_omega: 0.2,
            period: 0.1,
            waypoint_tolerance: 0.05,
            goal_tolerance: 0.02,
            turn_in_place: 1.0,
            corner_speed: 0.1,
        }
    }
}

/// The shortest control period, s: a loop at 1 kHz.
pub const MIN_PERIOD: f64 = 0.001;

/// The longest control period, s.
pub const MAX_PERIOD: f64 = 1.0;

/// The period the pose noise sigmas are given for, s: over a control
/// period `T` the pose noise added is `σ·√(T / NOISE_PERIOD)`, a random walk
/// whose spread over a drive does not depend on the period.
pub const NOISE_PERIOD: f64 = 0.1;

/// The largest controller gain accepted, 1/s or 1/s²: beyond it the command
/// is saturated at every step, whatever the error.
pub const MAX_GAIN: f64 = 1000.0;

impl ControlParams {
    /// Checks every field: gains, limits and tolerances finite and ≥ 0, the
    /// proportional gains > 0, every gain ≤ [`MAX_GAIN`], the period from
    /// [`MIN_PERIOD`] to [`MAX_PERIOD`], the tolerances > 0.
    ///
    /// # Errors
    /// [`Error::Argument`] naming the field, its value and what was expected.
    pub fn validate(&self) -> Result<()> {
        self.check_proportional_gains()?;
        let fields = self.fields();
        for (name, v, strict) in fields {
            let ok = v.is_finite() && if strict { v > 0.0 } else { v >= 0.0 };
            if !ok {
                return Err(Error::argument(
                    format!("control {name}"),
                    v,
                    if strict {
                        "a finite number > 0"
                    } else {
                        "a finite number >= 0"
                    },
                ));
            }
        }
        if self.turn_in_place > std::f64::consts::PI {
            return Err(Error::argument(
                "control turn_in_place",
                self.turn_in_place,
                "an angle of at most pi rad (a heading error is never larger: the robot would never turn in place)",
            ));
        }
        for (name, v) in [
            ("integral_limit_v", self.integral_limit_v),
            ("integral_limit_omega", self.integral_limit_omega),
        ] {
            if v > MAX_GAIN {
                return Err(Error::argument(
                    format!("control {name}"),
                    v,
                    format!("at most {MAX_GAIN}"),
                ));
            }
        }
        if !(MIN_PERIOD..=MAX_PERIOD).contains(&self.period) {
            return Err(Error::argument(
                "control period",
                crate::error::shown(self.period),
                format!("a period from {MIN_PERIOD} to {MAX_PERIOD} s"),
            ));
        }
        for (name, v, _) in &fields[..4] {
            if *v > MAX_GAIN {
                return Err(Error::argument(
                    format!("control {name}"),
                    v,
                    format!("at most {MAX_GAIN} (a gain that large only saturates the command)"),
                ));
            }
        }
        Ok(())
    }

    /// A proportional gain of 0 refused, with what it would mean (checked
    /// first).
    fn check_proportional_gains(&self) -> Result<()> {
        for (name, v, zero) in [
            ("kp_v", self.kp_v, "the robot never moves"),
            ("kp_omega", self.kp_omega, "the robot never turns"),
        ] {
            if v == 0.0 {
                return Err(Error::argument(
                    format!("control {name}"),
                    "0",
                    format!("a number > 0 (with {name} = 0 {zero})"),
                ));
            }
        }
        Ok(())
    }

    /// Every field by name with its value and whether it must be > 0 (else
    /// >= 0); the four gains first.
    fn fields(&self) -> [(&'static str, f64, bool); 11] {
        [
            ("kp_v", self.kp_v, true),
            ("ki_v", self.ki_v, false),
            ("kp_omega", self.kp_omega, true),
            ("ki_omega", self.ki_omega, false),
            ("integral_limit_v", self.integral_limit_v, false),
            ("integral_limit_omega", self.integral_limit_omega, false),
            ("period", self.period, true),
            ("waypoint_tolerance", self.waypoint_tolerance, true),
            ("goal_tolerance", self.goal_tolerance, true),
            ("turn_in_place", self.turn_in_place, true),
            ("corner_speed", self.corner_speed, false),
        ]
    }

    /// Checks the tolerances against a world whose smaller side is `side`
    /// m: each at most a tenth of it (a tolerance as wide as the world makes
    /// "reached" meaningless).
    ///
    /// # Errors
    /// [`Error::Argument`] naming the tolerance.
    pub fn check_tolerances(&self, side: f64) -> Result<()> {
        for (name, v) in [
            ("goal_tolerance", self.goal_tolerance),
            ("waypoint_tolerance", self.waypoint_tolerance),
        ] {
            if v > side / 10.0 {
                return Err(Error::argument(
                    format!("control {name}"),
                    crate::error::shown(v),
                    format!(
                        "at most a tenth of the world's smaller side ({} m)",
                        crate::error::derived(side / 10.0)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The speed through a turn of `angle` rad at a waypoint, under `limits`.
    pub fn corner_speed_for(&self, angle: f64, limits: &RobotLimits) -> f64 {
        let angle = angle.abs();
        if angle >= self.turn_in_place {
            return 0.0;
        }
        let c = angle.cos().max(0.0).powi(4);
        let corner = self.corner_speed.min(limits.max_speed);
        corner + (limits.max_speed - corner) * c
    }
}

/// Noise standard deviations. Pose noise is added once per control period,
/// its sigmas given per [`NOISE_PERIOD`] (0.1 s) and scaled by
/// `√(period / 0.1 s)`, so a shorter period does not make it a larger
/// random walk; command noise perturbs the speeds executed, each draw held
/// for 0.1 s (over several periods when they are shorter; one draw a
/// period scaled by `√(0.1 s / period)` when they are longer), so that the
/// spread it gives a drive does not depend on the period either.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Position noise per 0.1 s, m (on x and on y).
    pub xy: f64,
    /// Heading noise per 0.1 s, rad.
    pub theta: f64,
    /// Linear speed noise, m/s.
    pub v: f64,
    /// Angular speed noise, rad/s.
    pub omega: f64,
}

impl Default for Noise {
    /// [`Noise::DEFAULT`] (not zero: that is [`Noise::NONE`]).
    fn default() -> Self {
        Noise::DEFAULT
    }
}

impl Noise {
    /// No noise.
    pub const NONE: Noise = Noise {
        xy: 0.0,
        theta: 0.0,
        v: 0.0,
        omega: 0.0,
    };

    /// The default: 2 mm and 0.005 rad of pose noise per 0.1 s period, no
    /// command noise.
    pub const DEFAULT: Noise = Noise {
        xy: 0.002,
        theta: 0.005,
        v: 0.0,
        omega: 0.0,
    };

    /// Whether every sigma is zero.
    pub fn is_none(&self) -> bool {
        *self == Noise::NONE
    }

    /// Parses `none`, `default`, or `XY,THETA[,V,OMEGA]` (sigmas in m, rad,
    /// m/s, rad/s); `what` names the source (a flag, a field) in errors.
    ///
    /// # Errors
    /// [`Error::Argument`] for anything else, a negative sigma or NaN.
    pub fn parse(s: &str, what: &str) -> Result<Noise> {
        match s {
            "none" => return Ok(Noise::NONE),
            "default" => return Ok(Noise::DEFAULT),
            _ => {}
        }
        let expected = "none, default, or sigmas XY,THETA[,V,OMEGA] (m, rad, m/s, rad/s), each finite and >= 0";
        let parts: Vec<&str> = s.split(',').map(str::trim).collect();
        if parts.len() != 2 && parts.len() != 4 {
            return Err(Error::argument(what, s, expected));
        }
        let mut v = [0.0; 4];
        for (slot, p) in v.iter_mut().zip(&parts) {
            *slot = p
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x >= 0.0)
                .ok_or_else(|| Error::argument(what, s, expected))?;
        }
        let noise = Noise {
            xy: v[0],
            theta: v[1],
            v: v[2],
            omega: v[3],
        };
        noise.validate()?;
        Ok(noise)
    }

    /// Checks that every sigma is finite, ≥ 0 and at most its cap: 1 m
    /// and π rad per 0.1 s on the pose, 20 m/s and 100 rad/s on the
    /// commands (the speed caps' own limits).
    ///
    /// # Errors
    /// [`Error::Argument`] naming the sigma.
    pub fn validate(&self) -> Result<()> {
        for (name, v, cap, unit) in [
            ("xy", self.xy, 1.0, "m"),
            ("theta", self.theta, std::f64::consts::PI, "rad"),
            ("v", self.v, 20.0, "m/s"),
            ("omega", self.omega, 100.0, "rad/s"),
        ] {
            if !(v.is_finite() && (0.0..=cap).contains(&v)) {
                return Err(Error::argument(
                    format!("noise {name}"),
                    v,
                    format!("a sigma from 0 to {cap} {unit}"),
                ));
            }
        }
        Ok(())
    }
}

impl fmt::Display for Noise {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{},{},{},{}", self.xy, self.theta, self.v, self.omega)
    }
}
