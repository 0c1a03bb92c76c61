//! The course's motion model, the reference beside the physics truth: a
//! unicycle integrated as
//!
//! x' = x + v cos(θ + ω dt) dt + εx, y' = y + v sin(θ + ω dt) dt + εy,
//! θ' = θ + ω dt + εθ,
//!
//! with seeded Gaussian noise on the pose (once a control period, a random
//! walk given per 0.1 s) and on the commands (each draw held for 0.1 s),
//! and an optional finer integration step (the period split into
//! `substeps` equal steps of the same formula).

use rand::SeedableRng;
use rand::rngs::StdRng;
use rand_distr::{Distribution, Normal};

use super::{Body, NoiseClock};
use crate::geometry::{Pose, Twist};
use crate::world::{NOISE_PERIOD, Noise, Scene};

/// The noisy unicycle.
#[derive(Debug)]
pub struct Kinematic {
    pose: Pose,
    velocity: Twist,
    noise: Noise,
    substeps: u32,
    rng: StdRng,
    /// The command noise in force (v, ω), each draw held for
    /// [`NOISE_PERIOD`] of the body's time.
    held: (f64, f64),
    /// When the command noise is drawn again.
    clock: NoiseClock,
    /// The body's clock, s.
    t: f64,
}

impl Kinematic {
    /// A unicycle at rest at `pose`, with `noise` drawn from `seed`, each
    /// period integrated in `substeps` (≥ 1) steps.
    pub fn new(pose: Pose, noise: Noise, seed: u64, substeps: u32) -> Self {
        Kinematic {
            pose,
            velocity: Twist::default(),
            noise,
            substeps: substeps.max(1),
            rng: StdRng::seed_from_u64(seed),
            held: (0.0, 0.0),
            clock: NoiseClock::default(),
            t: 0.0,
        }
    }

    /// The command noise for a period of `dt` s starting now: a new draw
    /// when the last has been held for [`NOISE_PERIOD`] (at periods
    /// shorter than it, one every few periods), so that a short period
    /// does not average the noise away; at longer periods one draw a
    /// period, scaled by `√(NOISE_PERIOD / dt)` so that the distance it
    /// moves the body spreads as with a draw every 0.1 s. At the 0.1 s
    /// period: a draw each period, unscaled.
    fn command_noise(&mut self, dt: f64) -> (f64, f64) {
        // Half a period of slack: the clock sums periods in floating point.
        if self.clock.due(self.t, 0.5 * dt) {
            let scale = (NOISE_PERIOD / dt).min(1.0).sqrt();
            self.held = (
                self.gauss(self.noise.v * scale),
                self.gauss(self.noise.omega * scale),
            );
        }
        self.t += dt;
        self.held
    }

    fn gauss(&mut self, sigma: f64) -> f64 {
        if sigma > 0.0 {
            // sigma is finite and > 0 (validated), so Normal::new succeeds.
            Normal::new(0.0, sigma).map_or(0.0, |n| n.sample(&mut self.rng))
        } else {
            0.0
        }
    }
}

impl Body for Kinematic {
    fn pose(&self) -> Pose {
        self.pose
    }

    fn velocity(&self) -> Twist {
        self.velocity
    }

    fn step(&mut self, command: Twist, dt: f64, _scene: Option<&Scene>) {
        let (nv, nomega) = self.command_noise(dt);
        let (v, omega) = (command.v + nv, command.omega + nomega);
        let h = dt / f64::from(self.substeps);
        let mut p = self.pose;
        for _ in 0..self.substeps {
            let heading = p.theta + omega * h;
            p.x += v * heading.cos() * h;
            p.y += v * heading.sin() * h;
            p.theta += omega * h;
        }
        // Pose noise is a random walk given per NOISE_PERIOD: exactly 1 at
        // the 0.1 s period.
        let scale = (dt / NOISE_PERIOD).sqrt();
        p.x += self.gauss(self.noise.xy * scale);
        p.y += self.gauss(self.noise.xy * scale);
        p.theta = crate::geometry::wrap_angle(p.theta + self.gauss(self.noise.theta * scale));
        self.pose = p;
        self.velocity = Twist::new(v, omega);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_and_turning_motion_follow_the_formula() {
        let mut k = Kinematic::new(Pose::new(0.0, 0.0, 0.0), Noise::NONE, 1, 1);
        k.step(Twist::new(0.5, 0.0), 0.1, None);
        assert!((k.pose().x - 0.05).abs() < 1e-12 && k.pose().y.abs() < 1e-12);
        let mut k = Kinematic::new(Pose::new(0.0, 0.0, 0.0), Noise::NONE, 1, 1);
        k.step(Twist::new(1.0, 1.0), 0.1, None);
        // x' = v cos(θ + ω dt) dt.
        assert!((k.pose().x - 0.1 * 0.1f64.cos()).abs() < 1e-12);
        assert!((k.pose().theta - 0.1).abs() < 1e-12);
        // Finer steps approach the arc: radius 1, angle 0.1.
        let mut fine = Kinematic::new(Pose::new(0.0, 0.0, 0.0), Noise::NONE, 1, 100);
        fine.step(Twist::new(1.0, 1.0), 0.1, None);
        // The one-step formula is first order: its error shrinks with the
        // step (about h·v·ω·dt/2 on y).
        let exact = (0.1f64.sin(), 1.0 - 0.1f64.cos());
        let coarse_err = (k.pose().y - exact.1).abs();
        let fine_err = (fine.pose().y - exact.1).abs();
        assert!((fine.pose().x - exact.0).abs() < 1e-5);
        assert!(
            fine_err < 1e-4 && fine_err < coarse_err / 50.0,
            "{fine_err} vs {coarse_err}"
        );
    }

    #[test]
    fn command_noise_spreads_a_drive_alike_at_every_period() {
        // 10 s straight at 0.5 m/s under speed noise alone (0.1 m/s held
        // for 0.1 s: 100 draws moving the body 0.01 m each, a spread of
        // 0.1 m), over 400 seeds. Drawn once a period, 0.02 s gave 0.045 m.
        let noise = Noise {
            v: 0.1,
            ..Noise::NONE
        };
        let spread = |period: f64| {
            let n = (10.0 / period).round() as usize;
            let ends: Vec<f64> = (0..400)
                .map(|seed| {
                    let mut k = Kinematic::new(Pose::new(0.0, 0.0, 0.0), noise, seed, 1);
                    for _ in 0..n {
                        k.step(Twist::new(0.5, 0.0), period, None);
                    }
                    k.pose().x - 5.0
                })
                .collect();
            let mean = ends.iter().sum::<f64>() / 400.0;
            (ends.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 399.0).sqrt()
        };
        for period in [0.1, 0.02, 0.05, 0.3, 1.0] {
            let s = spread(period);
            assert!((0.085..0.115).contains(&s), "{period} s: {s} m");
        }
    }

    #[test]
    fn noise_is_seeded() {
        let run = |seed| {
            let mut k = Kinematic::new(Pose::new(0.0, 0.0, 0.0), Noise::DEFAULT, seed, 1);
            for _ in 0..10 {
                k.step(Twist::new(0.3, 0.2), 0.1, None);
            }
            k.pose()
        };
        assert_eq!(run(7), run(7));
        assert_ne!(run(7), run(8));
    }

    #[test]
    fn noise_parses_and_rejects_bad_sigmas() {
        assert_eq!(Noise::parse("none", "noise").unwrap(), Noise::NONE);
        assert_eq!(Noise::parse("default", "noise").unwrap(), Noise::DEFAULT);
        let n = Noise::parse("0.01,0.02", "noise").unwrap();
        assert!((n.xy - 0.01).abs() < 1e-15 && n.v == 0.0);
        assert!(Noise::parse("0.01,-0.02", "noise").is_err());
        assert!(Noise::parse("NaN,0", "noise").is_err());
        assert!(Noise::parse("1,2,3", "noise").is_err());
        assert!(Noise::parse("loud", "noise").is_err());
    }
}
