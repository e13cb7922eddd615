//! The record of a run: poses, commands, readings and bumps, serialisable with serde,
//! and a picture of the trajectories over the world.

use crate::error::Error;
use serde::{Deserialize, Serialize};
use sweep_core::{ContactEvent, Point2, Pose, Real, WheelSpeeds};
use sweep_world::{SvgCanvas, SvgOptions, World};

/// One robot at one recorded step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotFrame {
    /// The true pose after the step.
    pub pose: Pose,
    /// The odometry pose after the step.
    pub odometry: Pose,
    /// The wheel speeds the controller commanded for the step (in m/s).
    pub command: WheelSpeeds,
    /// The proximity readings after the step (raw counts).
    pub proximity: Vec<u16>,
    /// The bumps of the step.
    pub contacts: Vec<ContactEvent>,
}

/// Every robot at one recorded step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// The step number (1 for the state after the first step).
    pub step: u64,
    /// Simulated time after the step (in seconds).
    pub time: Real,
    /// One entry per robot, in index order.
    pub robots: Vec<RobotFrame>,
}

/// A run's record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    /// The simulation seed.
    pub seed: u64,
    /// The step length (in seconds).
    pub dt: Real,
    /// Every robot's body radius (in meters).
    pub radii: Vec<Real>,
    /// Every robot's pose before the first step.
    pub start: Vec<Pose>,
    /// The recorded steps.
    pub frames: Vec<Frame>,
}

/// Colours of the trajectories, cycled.
const PALETTE: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
];

impl Trace {
    /// The JSON text of the trace.
    #[must_use]
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    /// A trace from its JSON text.
    ///
    /// # Errors
    ///
    /// [`Error::Json`] with the parser's message when the text is not a trace.
    pub fn from_json(text: &str) -> Result<Self, Error> {
        serde_json::from_str(text).map_err(|e| Error::Json {
            message: e.to_string(),
        })
    }

    /// The true path of robot `robot` (start, then every recorded pose).
    #[must_use]
    pub fn path(&self, robot: usize) -> Vec<Point2> {
        self.start
            .get(robot)
            .map(Pose::position)
            .into_iter()
            .chain(
                self.frames
                    .iter()
                    .filter_map(|f| f.robots.get(robot).map(|r| r.pose.position())),
            )
            .collect()
    }

    /// An SVG picture of `world` with every robot's true path (a line), its start (a
    /// hollow disc) and its end (a filled disc), and its odometry path (dashed, thin).
    #[must_use]
    pub fn to_svg(&self, world: &World, options: SvgOptions) -> String {
        let mut canvas = SvgCanvas::new(world.bounds(), options);
        canvas.draw_world(world);
        let scale = canvas.scale();
        for (i, radius) in self.radii.iter().enumerate() {
            let colour = PALETTE[i % PALETTE.len()];
            let odometry: Vec<Point2> = self
                .frames
                .iter()
                .filter_map(|f| f.robots.get(i).map(|r| r.odometry.position()))
                .collect();
            if odometry.len() > 1 {
                let points: Vec<String> = odometry
                    .iter()
                    .map(|p| {
                        let (x, y) = canvas.to_pixels(*p);
                        format!("{x:.1},{y:.1}")
                    })
                    .collect();
                canvas.raw(&format!(
                    "<polyline points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"{:.2}\" stroke-dasharray=\"4 3\" opacity=\"0.6\"/>",
                    points.join(" "),
                    (0.002 * scale).max(0.5),
                ));
            }
            let path = self.path(i);
            canvas.polyline(&path, colour, (0.004 * scale).max(1.0));
            if let Some(start) = path.first() {
                canvas.circle(*start, *radius, "none", colour);
            }
            if let Some(end) = path.last() {
                canvas.circle(*end, *radius, colour, colour);
            }
        }
        canvas.finish()
    }
}
