//! The multi-robot loop: a fixed step, one seeded RNG stream per robot and per
//! controller, robots against the world and each other.

use crate::controller::{Command, Controller, Percept};
use crate::error::Error;
use crate::grid::{BodyHash, Grid};
use crate::scene::{Body, Scene, WorldCache};
use crate::trace::{Frame, RobotFrame, Trace};
use core::cell::RefCell;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use sweep_core::error::require_positive;
use sweep_core::{Geometry, Pose, Real, Robot, WheelSpeeds};
use sweep_khepera::{Khepera, KheperaParams};
use sweep_world::{FurnitureSpec, World};

/// How a simulation runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SimConfig {
    /// The fixed step (in seconds); 0.01 is the Khepera's natural control period.
    pub dt: Real,
    /// The seed every RNG stream of the run derives from.
    pub seed: u64,
    /// Record a trace frame every this many steps; 0 records nothing.
    pub record_every: u64,
}

impl Default for SimConfig {
    /// 10 ms steps, seed 0, no trace.
    fn default() -> Self {
        Self {
            dt: 0.01,
            seed: 0,
            record_every: 0,
        }
    }
}

/// The RNG stream of robot `index` under `seed`: ChaCha8 seeded with `seed`, stream
/// 2 × `index` (controllers get the odd streams), so adding a robot never changes the
/// others' noise.
#[must_use]
pub fn robot_rng(seed: u64, index: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(2 * index as u64);
    rng
}

/// The robot factory of a team of Kheperas with `params`: robot `spawn.index` at
/// `spawn.pose` with the noise stream [`robot_rng`]`(spawn.seed, spawn.index)`.
///
/// # Examples
///
/// ```
/// use sweep_khepera::KheperaParams;
/// use sweep_sim::mission::MissionBuilder;
/// let world = sweep_world::World::paper_office();
/// let builder = MissionBuilder::new(world, sweep_planner::OneStepNash::default(),
///     sweep_sim::khepera_factory(KheperaParams::khepera_ii()));
/// # let _ = builder;
/// ```
pub fn khepera_factory(
    params: KheperaParams,
) -> impl FnMut(crate::mission::Spawn) -> Result<Khepera, crate::mission::RobotFactoryError> + Clone
{
    move |spawn| {
        Ok(Khepera::with_rng(
            params.clone(),
            spawn.pose,
            robot_rng(spawn.seed, spawn.index),
        )?)
    }
}

fn controller_rng(seed: u64, index: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(2 * index as u64 + 1);
    rng
}

/// A rectangular arena of `width` × `height` meters with its lower-left corner at the
/// origin, walls of reflectivity 0.9, and `furniture`.
///
/// # Errors
///
/// [`Error::World`] when the sizes or the furniture do not validate.
pub fn arena(width: Real, height: Real, furniture: Vec<FurnitureSpec>) -> Result<World, Error> {
    let name = format!("arena {width} x {height} m");
    let spec = sweep_world::arena::arena_spec(name, "A", width, height, furniture);
    Ok(World::from_spec(&spec)?)
}

/// Many robots in one world, stepped together with a fixed time step.
///
/// Each step, robot by robot in index order, the controller reads the robot's percepts
/// and commands it, and the robot advances against the world and the other robots'
/// bodies (found through a uniform grid, so the cost grows about linearly with the
/// number of robots). Reproducible bit for bit for a seed.
///
/// # Examples
///
/// ```
/// use sweep_core::{Pose, Robot};
/// use sweep_khepera::KheperaParams;
/// use sweep_sim::{BumpAndTurn, SimConfig, Simulation, arena};
///
/// let world = arena(0.4, 0.5, Vec::new()).unwrap();
/// let mut sim = Simulation::new(world, SimConfig { record_every: 10, ..SimConfig::default() }).unwrap();
/// sim.add_khepera(KheperaParams::khepera_ii(), Pose::new(0.2, 0.25, 0.3), BumpAndTurn::default())
///     .unwrap();
/// sim.run_for(5.0).unwrap();
/// assert_eq!(sim.steps(), 500);
/// assert_eq!(sim.trace().unwrap().frames.len(), 50);
/// let p = sim.robots()[0].pose();
/// assert!(p.x > 0.035 && p.x < 0.365 && p.y > 0.035 && p.y < 0.465);
/// ```
pub struct Simulation<G: Geometry> {
    world: G,
    config: SimConfig,
    robots: Vec<Box<dyn Robot>>,
    controllers: Vec<Box<dyn Controller>>,
    controller_rngs: Vec<ChaCha8Rng>,
    commands: Vec<WheelSpeeds>,
    bodies: Vec<Body>,
    caches: Vec<RefCell<WorldCache>>,
    grid: Grid,
    /// The bodies by cell for placing robots (cleared when they move).
    placement: BodyHash,
    cell: Real,
    max_radius: Real,
    steps: u64,
    trace: Option<Trace>,
}

impl<G: Geometry> core::fmt::Debug for Simulation<G> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Simulation")
            .field("config", &self.config)
            .field("robots", &self.robots.len())
            .field("steps", &self.steps)
            .finish_non_exhaustive()
    }
}

impl<G: Geometry> Simulation<G> {
    /// An empty simulation of `world`.
    ///
    /// # Errors
    ///
    /// [`Error::Core`] for a time step that is not finite and positive.
    pub fn new(world: G, config: SimConfig) -> Result<Self, Error> {
        require_positive("time step", config.dt)?;
        let cell = 0.3;
        let trace = (config.record_every > 0).then(|| Trace {
            seed: config.seed,
            dt: config.dt,
            radii: Vec::new(),
            start: Vec::new(),
            frames: Vec::new(),
        });
        Ok(Self {
            grid: Grid::new(world.bounds(), cell),
            placement: BodyHash::default(),
            world,
            config,
            robots: Vec::new(),
            controllers: Vec::new(),
            controller_rngs: Vec::new(),
            commands: Vec::new(),
            bodies: Vec::new(),
            caches: Vec::new(),
            cell,
            max_radius: 0.0,
            steps: 0,
            trace,
        })
    }

    /// Adds a robot driven by `controller` and returns its index. The robot first
    /// senses its surroundings.
    ///
    /// # Errors
    ///
    /// [`Error::RobotInObstacle`] or [`Error::RobotsOverlap`] when its body is not free.
    pub fn add_robot(
        &mut self,
        mut robot: Box<dyn Robot>,
        controller: Box<dyn Controller>,
    ) -> Result<usize, Error> {
        let index = self.robots.len();
        let pose = robot.pose();
        let (c, r) = (pose.position(), robot.radius());
        if !self.world.disc_is_free(c, r) {
            return Err(Error::RobotInObstacle {
                robot: index,
                x: c.x,
                y: c.y,
            });
        }
        if let Some(other) = self
            .placement
            .first_overlap(&self.bodies, self.max_radius, c, r)
        {
            return Err(Error::RobotsOverlap {
                robot: index,
                other,
            });
        }
        self.bodies.push(Body {
            centre: c,
            radius: r,
            reflectivity: robot.reflectivity(),
        });
        if r > self.max_radius {
            self.max_radius = r;
            let cell = self.cell.max(4.0 * r);
            if cell > self.cell {
                self.cell = cell;
                self.grid = Grid::new(self.world.bounds(), cell);
                for (i, b) in self.bodies[..index].iter().enumerate() {
                    self.grid.insert(i, b.centre);
                }
            }
        }
        self.grid.insert(index, c);
        self.caches.push(RefCell::new(WorldCache::default()));
        {
            let scene = Scene {
                world: &self.world,
                cache: &self.caches[index],
                grid: &self.grid,
                bodies: &self.bodies,
                max_radius: self.max_radius,
                me: index,
            };
            robot.sense(&scene);
        }
        if let Some(t) = &mut self.trace {
            t.radii.push(r);
            t.start.push(pose);
        }
        self.robots.push(robot);
        self.controllers.push(controller);
        self.controller_rngs
            .push(controller_rng(self.config.seed, index));
        self.commands.push(WheelSpeeds::default());
        Ok(index)
    }

    /// Adds a [`Khepera`] of `params` at `pose`, its noise drawn from
    /// [`robot_rng`]`(seed, index)`, and returns its index.
    ///
    /// # Errors
    ///
    /// [`Error::Khepera`] for bad parameters, and as [`Simulation::add_robot`].
    pub fn add_khepera(
        &mut self,
        params: KheperaParams,
        pose: Pose,
        controller: impl Controller + 'static,
    ) -> Result<usize, Error> {
        let rng = robot_rng(self.config.seed, self.robots.len());
        let k = Khepera::with_rng(params, pose, rng)?;
        self.add_robot(Box::new(k), Box::new(controller))
    }

    /// One step of every robot.
    ///
    /// # Errors
    ///
    /// [`Error::Core`] when a controller commands a NaN speed.
    pub fn step(&mut self) -> Result<(), Error> {
        let dt = self.config.dt;
        let time = self.time();
        for i in 0..self.robots.len() {
            let robot = &mut self.robots[i];
            let command = {
                let percept = Percept {
                    robot: i,
                    time,
                    dt,
                    proximity: robot.proximity(),
                    layout: robot.sensor_layout(),
                    odometry: robot.odometry(),
                    contacts: robot.contacts(),
                    wheel_base: robot.wheel_base(),
                    max_wheel_speed: robot.max_wheel_speed(),
                };
                self.controllers[i].command(&percept, &mut self.controller_rngs[i])
            };
            let wheels = match command {
                Command::Wheels(w) => w,
                Command::Velocity(v) => v.to_wheel_speeds(robot.wheel_base()),
            };
            robot.set_wheel_speeds(wheels)?;
            self.commands[i] = wheels;
            let scene = Scene {
                world: &self.world,
                cache: &self.caches[i],
                grid: &self.grid,
                bodies: &self.bodies,
                max_radius: self.max_radius,
                me: i,
            };
            robot.advance(dt, &scene)?;
            let c = robot.pose().position();
            self.bodies[i].centre = c;
            self.grid.update(i, c);
        }
        self.steps += 1;
        self.placement.clear();
        if let Some(t) = &mut self.trace {
            if self.steps % self.config.record_every == 0 {
                t.frames.push(Frame {
                    step: self.steps,
                    time: self.steps as Real * dt,
                    robots: self
                        .robots
                        .iter()
                        .zip(&self.commands)
                        .map(|(r, c)| RobotFrame {
                            pose: r.pose(),
                            odometry: r.odometry(),
                            command: *c,
                            proximity: r.proximity().to_vec(),
                            contacts: r.contacts().to_vec(),
                        })
                        .collect(),
                });
            }
        }
        Ok(())
    }

    /// Steps until `seconds` of simulated time have passed (rounded to whole steps)
    /// and returns how many steps that took.
    ///
    /// # Errors
    ///
    /// As [`Simulation::step`]; [`Error::Core`] for a NaN or negative duration.
    pub fn run_for(&mut self, seconds: Real) -> Result<u64, Error> {
        sweep_core::error::require_finite("duration", seconds)?;
        if seconds < 0.0 {
            return Err(sweep_core::Error::NonPositive {
                what: "duration",
                value: seconds,
            }
            .into());
        }
        let n = (seconds / self.config.dt).round() as u64;
        for _ in 0..n {
            self.step()?;
        }
        Ok(n)
    }

    /// The world.
    #[must_use]
    pub fn world(&self) -> &G {
        &self.world
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The robots, in index order.
    #[must_use]
    pub fn robots(&self) -> &[Box<dyn Robot>] {
        &self.robots
    }

    /// The wheel speeds each robot was commanded in the last step (in m/s).
    #[must_use]
    pub fn commands(&self) -> &[WheelSpeeds] {
        &self.commands
    }

    /// Steps taken.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Simulated time (in seconds).
    #[must_use]
    pub fn time(&self) -> Real {
        self.steps as Real * self.config.dt
    }

    /// The trace so far, when recording.
    #[must_use]
    pub fn trace(&self) -> Option<&Trace> {
        self.trace.as_ref()
    }

    /// Takes the trace out (recording stops).
    pub fn take_trace(&mut self) -> Option<Trace> {
        self.trace.take()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BumpAndTurn;

    /// Robots on a 10 cm grid of a square arena of `side` m, in row order.
    fn crowd(side: usize) -> Simulation<World> {
        let world = arena(0.1 * side as Real, 0.1 * side as Real, Vec::new()).unwrap();
        let mut sim = Simulation::new(world, SimConfig::default()).unwrap();
        for i in 0..side * side {
            let (x, y) = ((i % side) as Real, (i / side) as Real);
            let pose = Pose::new(0.1 * x + 0.05, 0.1 * y + 0.05, 0.0);
            sim.add_khepera(KheperaParams::khepera_ii(), pose, BumpAndTurn::default())
                .unwrap();
        }
        sim
    }

    #[test]
    fn placing_many_robots_finds_the_one_a_newcomer_overlaps() {
        // 40,000 robots: quadratic placement took seconds here, the hash milliseconds
        let mut sim = crowd(200);
        assert_eq!(sim.robots().len(), 40_000);
        let taken = Pose::new(0.1 * 123.0 + 0.09, 0.1 * 77.0 + 0.05, 0.0);
        let e = sim
            .add_khepera(KheperaParams::khepera_ii(), taken, BumpAndTurn::default())
            .unwrap_err();
        assert!(
            matches!(e, Error::RobotsOverlap { robot: 40_000, other } if other == 77 * 200 + 123),
            "{e}"
        );
        // after a step the bodies moved: the hash is filed anew
        sim.step().unwrap();
        assert!(
            sim.add_khepera(KheperaParams::khepera_ii(), taken, BumpAndTurn::default())
                .is_err()
        );
    }
}
