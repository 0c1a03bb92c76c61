//! The world's obstacles over time: which exist and where they are, as the
//! world's events fire.
//!
//! A timed event fires once the clock reaches its time; a triggered one the
//! first time the robot's position lies in its rectangle. Events fire in
//! file order. `appear` and `vanish` switch an obstacle on and off; `move`
//! sends the obstacle's anchor (see [`Shape::anchor`]) from where it is
//! through the waypoints at the event's speed, starting when it fires, and
//! leaves it at the last one. Times in s, positions in m.

use super::{EventAction, EventTrigger, Point2, Shape, World};

/// A motion in progress.
#[derive(Debug, Clone, PartialEq)]
struct Motion {
    /// When it started, s.
    start: f64,
    /// The anchor's position then, m.
    from: Point2,
    waypoints: Vec<Point2>,
    speed: f64,
}

impl Motion {
    /// The anchor's position at time `t`.
    fn at(&self, t: f64) -> Point2 {
        let mut left = (t - self.start).max(0.0) * self.speed;
        let mut here = self.from;
        for &next in &self.waypoints {
            let d = here.distance(next);
            if left <= d {
                let f = if d > 0.0 { left / d } else { 0.0 };
                return Point2::new(
                    here.x + f * (next.x - here.x),
                    here.y + f * (next.y - here.y),
                );
            }
            left -= d;
            here = next;
        }
        here
    }
}

/// The state of every obstacle at the current time.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    shapes: Vec<Shape>,
    present: Vec<bool>,
    motion: Vec<Option<Motion>>,
    fired: Vec<bool>,
    events: Vec<(usize, EventTrigger, EventAction)>,
    /// The obstacles some event names, ascending.
    changing: Vec<usize>,
    /// The clock, s.
    time: f64,
}

impl Scene {
    /// The scene at time 0, before any event.
    ///
    /// ```
    /// use gridnav::{Point2, World};
    /// use gridnav::world::Scene;
    /// let mut scene = Scene::new(&World::ds1());
    /// assert_eq!(scene.shapes().count(), 15);
    /// assert!(!scene.advance(1.0, Point2::new(0.0, 0.0)), "ds1 has no events");
    /// ```
    pub fn new(world: &World) -> Self {
        let n = world.obstacles.len();
        let mut changing: Vec<usize> = world.events.iter().map(|e| e.obstacle).collect();
        changing.sort_unstable();
        changing.dedup();
        Scene {
            changing,
            shapes: world.obstacles.iter().map(|o| o.shape).collect(),
            present: world.obstacles.iter().map(|o| o.present).collect(),
            motion: vec![None; n],
            fired: vec![false; world.events.len()],
            events: world
                .events
                .iter()
                .map(|e| (e.obstacle, e.trigger, e.action.clone()))
                .collect(),
            time: 0.0,
        }
    }

    /// Whether the world has any event (else the scene never changes).
    pub fn is_static(&self) -> bool {
        self.events.is_empty()
    }

    /// The clock, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Advances the clock to `t` (s, not before the current time) with the
    /// robot at `robot`: fires the events due, moves the moving obstacles.
    /// Returns whether any obstacle appeared, vanished or moved.
    pub fn advance(&mut self, t: f64, robot: Point2) -> bool {
        let t = t.max(self.time);
        let mut changed = false;
        for (k, (obstacle, trigger, action)) in self.events.iter().enumerate() {
            let due = match *trigger {
                EventTrigger::At(at) => at <= t,
                EventTrigger::RobotEnters(region) => region.contains(robot),
            };
            if self.fired[k] || !due {
                continue;
            }
            self.fired[k] = true;
            let i = *obstacle;
            let start = match *trigger {
                EventTrigger::At(at) => at,
                EventTrigger::RobotEnters(_) => t,
            };
            match action {
                EventAction::Appear => {
                    changed |= !self.present[i];
                    self.present[i] = true;
                }
                EventAction::Vanish => {
                    changed |= self.present[i];
                    self.present[i] = false;
                }
                EventAction::Move { waypoints, speed } => {
                    self.motion[i] = Some(Motion {
                        start,
                        from: self.shapes[i].anchor(),
                        waypoints: waypoints.clone(),
                        speed: *speed,
                    });
                }
            }
        }
        for &i in &self.changing {
            if let Some(m) = &self.motion[i] {
                let (a, b) = (self.shapes[i].anchor(), m.at(t));
                if a != b {
                    self.shapes[i] = self.shapes[i].translated(b.x - a.x, b.y - a.y);
                    changed |= self.present[i];
                }
            }
        }
        self.time = t;
        changed
    }

    /// The obstacles some event names (appears, vanishes or moves),
    /// ascending: the only ones whose shape or presence can change.
    pub fn changing(&self) -> &[usize] {
        &self.changing
    }

    /// Number of obstacles (present or not), in the world's order.
    pub fn len(&self) -> usize {
        self.shapes.len()
    }

    /// Whether the world has no obstacle at all.
    pub fn is_empty(&self) -> bool {
        self.shapes.is_empty()
    }

    /// Obstacle `i`'s shape where it is now, if it exists now.
    pub fn present_shape(&self, i: usize) -> Option<&Shape> {
        self.present[i].then_some(&self.shapes[i])
    }

    /// Whether obstacle `i` exists now.
    pub fn is_present(&self, i: usize) -> bool {
        self.present[i]
    }

    /// Whether any event of the world moves obstacle `i`.
    pub fn ever_moves(&self, i: usize) -> bool {
        self.events
            .iter()
            .any(|(o, _, a)| *o == i && matches!(a, EventAction::Move { .. }))
    }

    /// Obstacle `i`'s shape where it is at time `t` (not before now) on the
    /// motions started so far: the physics steps between control periods.
    pub fn shape_at(&self, i: usize, t: f64) -> Shape {
        match &self.motion[i] {
            Some(m) => {
                let (a, b) = (self.shapes[i].anchor(), m.at(t.max(self.time)));
                self.shapes[i].translated(b.x - a.x, b.y - a.y)
            }
            None => self.shapes[i],
        }
    }

    /// The shapes of the obstacles that exist now, at their positions.
    pub fn shapes(&self) -> impl Iterator<Item = &Shape> + '_ {
        self.shapes
            .iter()
            .zip(&self.present)
            .filter_map(|(s, &p)| p.then_some(s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn motion_follows_waypoints_at_speed_and_stops_at_the_last() {
        let m = Motion {
            start: 1.0,
            from: Point2::new(0.0, 0.0),
            waypoints: vec![Point2::new(2.0, 0.0), Point2::new(2.0, 2.0)],
            speed: 1.0,
        };
        assert_eq!(m.at(0.5), Point2::new(0.0, 0.0));
        assert_eq!(m.at(2.0), Point2::new(1.0, 0.0));
        assert_eq!(m.at(4.0), Point2::new(2.0, 1.0));
        assert_eq!(m.at(100.0), Point2::new(2.0, 2.0));
    }
}
