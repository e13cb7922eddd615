//! The parameters of the robot model, in SI units (meters, seconds, radians), with the
//! Khepera II and vacuum-robot presets. KHEPERA.md's millimetre figures are converted
//! here and nowhere else.

use crate::error::Error;
use serde::{Deserialize, Serialize};
use sweep_core::{Point2, Real, Sensor, SensorLayout};

/// Millimetres to meters.
const MM: Real = 1e-3;

/// The K-Team manual's calibration of a Khepera II IR sensor against a white sheet:
/// (distance in meters from the sensor, reading in counts).
pub const K_TEAM_TABLE: [(Real, Real); 9] = [
    (8.0 * MM, 1023.0),
    (10.0 * MM, 1000.0),
    (20.0 * MM, 450.0),
    (30.0 * MM, 275.0),
    (40.0 * MM, 190.0),
    (50.0 * MM, 150.0),
    (60.0 * MM, 125.0),
    (80.0 * MM, 100.0),
    (100.0 * MM, 80.0),
];

/// Webots' Khepera II lookup table: linear from 818 counts at 10 mm to 0 at 50 mm
/// (distance in meters, reading in counts).
pub const WEBOTS_TABLE: [(Real, Real); 5] = [
    (10.0 * MM, 818.0),
    (20.0 * MM, 614.0),
    (30.0 * MM, 409.0),
    (40.0 * MM, 205.0),
    (50.0 * MM, 0.0),
];

/// How an IR sensor's reading (counts above background) depends on the distance to a
/// white surface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IrResponse {
    /// Linear interpolation in a table of (distance in meters, counts), distances
    /// strictly increasing; the first row's value below its distance, and beyond the
    /// last row a linear fall to 0 at [`IrParams::range`].
    Table(Vec<(Real, Real)>),
    /// Enki's closed form f(x) = m (c − x0²) / (x² − 2 x0 x + c), 0 beyond
    /// [`IrParams::range`].
    Enki {
        /// Peak scale m (in counts); Enki: 1200.
        m: Real,
        /// Offset x0 (in meters); Enki: −0.009 (−0.9 cm).
        x0: Real,
        /// Constant c (in square meters); Enki: 7e-4 (7 cm²).
        c: Real,
    },
}

impl IrResponse {
    /// The K-Team manual's calibration table ([`K_TEAM_TABLE`]): the default.
    #[must_use]
    pub fn k_team() -> Self {
        Self::Table(K_TEAM_TABLE.to_vec())
    }

    /// Webots' linear table ([`WEBOTS_TABLE`]).
    #[must_use]
    pub fn webots() -> Self {
        Self::Table(WEBOTS_TABLE.to_vec())
    }

    /// Enki's closed form with Enki's constants (m = 1200, x0 = −0.9 cm, c = 7 cm²).
    #[must_use]
    pub fn enki() -> Self {
        Self::Enki {
            m: 1200.0,
            x0: -0.009,
            c: 7e-4,
        }
    }

    /// The reading (counts above background) for a white surface `distance` meters from
    /// the sensor, with the sensor seeing at most `range` meters.
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_khepera::IrResponse;
    /// let table = IrResponse::k_team();
    /// assert_eq!(table.value(0.020, 0.12), 450.0);
    /// assert_eq!(table.value(0.015, 0.12), 725.0); // halfway between 1000 and 450
    /// assert!((IrResponse::enki().value(0.010, 0.10) - 758.0).abs() < 0.5);
    /// ```
    #[must_use]
    pub fn value(&self, distance: Real, range: Real) -> Real {
        if distance >= range {
            return 0.0;
        }
        match self {
            Self::Table(rows) => {
                let Some(&(d0, v0)) = rows.first() else {
                    return 0.0;
                };
                if distance <= d0 {
                    return v0;
                }
                for w in rows.windows(2) {
                    let ((da, va), (db, vb)) = (w[0], w[1]);
                    if distance <= db {
                        return va + (vb - va) * (distance - da) / (db - da);
                    }
                }
                let (dl, vl) = rows[rows.len() - 1];
                if range > dl {
                    vl * (range - distance) / (range - dl)
                } else {
                    0.0
                }
            }
            Self::Enki { m, x0, c } => {
                let x = distance.max(0.0);
                m * (c - x0 * x0) / (x * x - 2.0 * x0 * x + c)
            }
        }
    }

    fn validate(&self) -> Result<(), Error> {
        match self {
            Self::Table(rows) => {
                if rows.is_empty() {
                    return Err(Error::EmptyTable);
                }
                for (i, &(d, v)) in rows.iter().enumerate() {
                    finite("IR table distance", d)?;
                    finite("IR table value", v)?;
                    if i > 0 && d <= rows[i - 1].0 {
                        return Err(Error::UnsortedTable { row: i });
                    }
                }
                Ok(())
            }
            Self::Enki { m, x0, c } => {
                finite("Enki m", *m)?;
                finite("Enki x0", *x0)?;
                positive("Enki c", *c)?;
                if *c <= x0 * x0 {
                    return Err(Error::OutOfRange {
                        what: "Enki c - x0^2",
                        value: c - x0 * x0,
                        min: f64::MIN_POSITIVE,
                        max: f64::INFINITY,
                    });
                }
                Ok(())
            }
        }
    }
}

/// Where an IR sensor sits on the robot and where it points (robot frame: x forward,
/// y left).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IrMount {
    /// Position of the sensor (in meters, robot frame).
    pub position: Point2,
    /// Pointing direction (in radians, counter-clockwise from forward).
    pub angle: Real,
}

impl IrMount {
    /// A sensor at (`x_mm`, `y_mm`) millimetres pointing at `degrees`.
    #[must_use]
    pub fn from_mm_degrees(x_mm: Real, y_mm: Real, degrees: Real) -> Self {
        Self {
            position: Point2::new(x_mm * MM, y_mm * MM),
            angle: degrees.to_radians(),
        }
    }

    /// The Khepera II's 8 sensors (KHEPERA.md, from the Webots model): 0 left, 1
    /// front-left 45°, 2–3 front, 4 front-right 45°, 5 right, 6–7 rear.
    #[must_use]
    pub fn khepera_ii() -> Vec<Self> {
        [
            (15.0, 27.0, 63.0),
            (22.0, 21.0, 34.0),
            (29.0, 7.0, 0.0),
            (29.0, -7.0, 0.0),
            (22.0, -21.0, -36.0),
            (15.0, -27.0, -69.0),
            (-29.0, -7.0, 180.0),
            (-29.0, 7.0, 180.0),
        ]
        .into_iter()
        .map(|(x, y, a)| Self::from_mm_degrees(x, y, a))
        .collect()
    }

    /// The `KiKS` simulator's layout: sensors on a circle of `radius` meters at position angles 68, 43,
    /// 13, −13, −43, −68, −158, 158°, pointing 90, 45, 10, −10, −45, −90, 180, 180°.
    #[must_use]
    pub fn kiks(radius: Real) -> Vec<Self> {
        [
            (68.0, 90.0),
            (43.0, 45.0),
            (13.0, 10.0),
            (-13.0, -10.0),
            (-43.0, -45.0),
            (-68.0, -90.0),
            (-158.0, 180.0),
            (158.0, 180.0),
        ]
        .into_iter()
        .map(|(at, point): (Real, Real)| {
            let (s, c) = at.to_radians().sin_cos();
            Self {
                position: Point2::new(radius * c, radius * s),
                angle: point.to_radians(),
            }
        })
        .collect()
    }
}

/// Where each sensor's background (ambient) offset comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Background {
    /// One offset per sensor (in counts).
    Fixed(Vec<Real>),
    /// Each sensor's offset drawn once, when the robot is made, uniformly in
    /// [`min`, `max`] counts from the robot's seeded RNG: every unit differs, as real
    /// ones do.
    Uniform {
        /// Smallest offset (in counts).
        min: Real,
        /// Largest offset (in counts).
        max: Real,
    },
}

/// The IR proximity sensors: where they are, how many rays each casts, their response,
/// noise and saturation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IrParams {
    /// The sensors, in index order.
    pub mounts: Vec<IrMount>,
    /// Rays per sensor (≥ 1), spread evenly over ±[`IrParams::half_aperture`].
    pub rays: u32,
    /// Half the opening angle of a sensor's fan of rays (in radians).
    pub half_aperture: Real,
    /// The longest distance a sensor sees (in meters); readings are background beyond.
    pub range: Real,
    /// The response to a white surface.
    pub response: IrResponse,
    /// Reflectivity rule: a surface of reflectivity ρ at distance d reads as a white one
    /// at d / (floor + (1 − floor) ρ). Webots: 0.2 (black looks 5× farther away).
    pub reflectivity_floor: Real,
    /// Per-sensor ambient offsets added to every reading.
    pub background: Background,
    /// Standard deviation of the additive Gaussian noise (in counts). Khepera II preset:
    /// 10, after KHEPERA.md's note that a real sensor's range estimates are off by about
    /// 10 counts; Enki draws σ = 20, Webots 1 % of the value, and the paper gives no
    /// figure.
    pub noise_counts: Real,
    /// Standard deviation of the multiplicative Gaussian noise (fraction of the value;
    /// Webots: 0.01).
    pub noise_relative: Real,
    /// The largest reading (10-bit converter: 1023).
    pub saturation: u16,
}

impl IrParams {
    /// The Khepera II's sensors: KHEPERA.md's mounts, 3 rays over ±15° (Enki), the
    /// K-Team table to 120 mm, the Webots reflectivity rule, offsets of 20–150 counts,
    /// Gaussian noise of σ = 10 counts (see [`IrParams::noise_counts`] for the source;
    /// Enki uses 20), saturation at 1023.
    #[must_use]
    pub fn khepera_ii() -> Self {
        Self {
            mounts: IrMount::khepera_ii(),
            rays: 3,
            half_aperture: 15f64.to_radians(),
            range: 0.12,
            response: IrResponse::k_team(),
            reflectivity_floor: 0.2,
            background: Background::Uniform {
                min: 20.0,
                max: 150.0,
            },
            noise_counts: 10.0,
            noise_relative: 0.0,
            saturation: 1023,
        }
    }

    /// The sensors as the robot publishes them
    /// ([`Robot::sensor_layout`](sweep_core::Robot::sensor_layout)): each mount's
    /// position and angle, [`IrParams::range`], grouped by angle (within 20° of ahead
    /// front, beyond 135° rear, the others left or right). For the Khepera II: front 2
    /// and 3, left 0 and 1, right 4 and 5, rear 6 and 7.
    ///
    /// # Errors
    ///
    /// [`Error::Core`] for a non-finite mount or a non-positive range.
    ///
    /// # Examples
    ///
    /// ```
    /// use sweep_khepera::IrParams;
    /// let layout = IrParams::khepera_ii().layout().unwrap();
    /// assert_eq!((layout.front(), layout.left(), layout.right(), layout.rear()),
    ///            (&[2, 3][..], &[0, 1][..], &[4, 5][..], &[6, 7][..]));
    /// ```
    pub fn layout(&self) -> Result<SensorLayout, Error> {
        let sensors = self
            .mounts
            .iter()
            .map(|m| Sensor::new(m.position, m.angle, self.range))
            .collect();
        Ok(SensorLayout::from_sensors(sensors)?)
    }

    /// The same sensors without noise and with zero background offsets.
    #[must_use]
    pub fn noise_free(mut self) -> Self {
        self.background = Background::Fixed(vec![0.0; self.mounts.len()]);
        self.noise_counts = 0.0;
        self.noise_relative = 0.0;
        self
    }

    /// Checks every number.
    ///
    /// # Errors
    ///
    /// The first bad parameter.
    pub fn validate(&self, body_radius: Real) -> Result<(), Error> {
        for (index, m) in self.mounts.iter().enumerate() {
            finite("IR mount x", m.position.x)?;
            finite("IR mount y", m.position.y)?;
            finite("IR mount angle", m.angle)?;
            let distance = m.position.coords.norm();
            if distance > body_radius {
                return Err(Error::SensorOutsideBody {
                    index,
                    distance,
                    radius: body_radius,
                });
            }
        }
        if self.rays == 0 || self.rays > 64 {
            return Err(Error::OutOfRange {
                what: "IR rays per sensor",
                value: f64::from(self.rays),
                min: 1.0,
                max: 64.0,
            });
        }
        within(
            "IR half aperture",
            self.half_aperture,
            0.0,
            std::f64::consts::FRAC_PI_2,
        )?;
        positive("IR range", self.range)?;
        self.response.validate()?;
        within(
            "IR reflectivity floor",
            self.reflectivity_floor,
            f64::MIN_POSITIVE,
            1.0,
        )?;
        match &self.background {
            Background::Fixed(v) => {
                if v.len() != self.mounts.len() {
                    return Err(Error::BackgroundCount {
                        got: v.len(),
                        expected: self.mounts.len(),
                    });
                }
                for &b in v {
                    within("IR background", b, 0.0, f64::from(self.saturation))?;
                }
            }
            Background::Uniform { min, max } => {
                within("IR background min", *min, 0.0, f64::from(self.saturation))?;
                within("IR background max", *max, *min, f64::from(self.saturation))?;
            }
        }
        within("IR noise (counts)", self.noise_counts, 0.0, f64::MAX)?;
        within("IR noise (relative)", self.noise_relative, 0.0, f64::MAX)?;
        Ok(())
    }
}

/// The whole robot model. Lengths in meters, speeds in m/s, angles in radians.
///
/// # Examples
///
/// ```
/// use sweep_khepera::KheperaParams;
/// let k = KheperaParams::khepera_ii();
/// assert_eq!(k.radius, 0.035);
/// assert!((k.max_speed - 1.016).abs() < 1e-12); // 127 units of 8 mm/s
/// let vacuum = KheperaParams { radius: 0.2, ..KheperaParams::vacuum() };
/// assert!(vacuum.validate().is_ok());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KheperaParams {
    /// Body radius (in meters); Khepera II: 0.035 (70 mm diameter).
    pub radius: Real,
    /// Distance between the wheels (in meters); Khepera II: 0.052.
    pub wheel_base: Real,
    /// The speed unit commands are rounded to (in m/s); Khepera II: 0.008 (one encoder
    /// pulse per 10 ms). 0 turns quantisation off.
    pub speed_unit: Real,
    /// The largest wheel speed (in m/s); Khepera II: 127 units = 1.016.
    pub max_speed: Real,
    /// Wheel acceleration limit (in m/s²); 0 = speeds change at once (the Khepera's
    /// speed mode). Applied as a zero-order hold: the speed of a step is the previous
    /// one moved toward the command by at most acceleration × dt.
    pub acceleration: Real,
    /// Motor noise: each step each wheel's speed is multiplied by U(1 − a, 1 + a);
    /// Enki: 0.05. The encoders see this noise (it is real wheel motion).
    pub motor_noise: Real,
    /// Distance a wheel travels per encoder pulse (in meters); Khepera II: 8e-5
    /// (0.08 mm).
    pub encoder_pulse: Real,
    /// Wheel slip: the ground travel of a wheel is its encoder travel s plus Gaussian
    /// noise of standard deviation `slip` · √|s| (in meters, s in meters), so that the
    /// odometry drifts by an amount growing with the distance driven.
    pub slip: Real,
    /// How well the body reflects other robots' IR light, in [0, 1].
    pub body_reflectivity: Real,
    /// The IR sensors.
    pub ir: IrParams,
}

impl KheperaParams {
    /// The Khepera II of KHEPERA.md: 70 mm body, 52 mm wheel base, 8 mm/s speed unit,
    /// ±127 units, no acceleration limit, Enki's ±5 % motor noise, 0.08 mm pulses, slip
    /// 2 mm per √m, and [`IrParams::khepera_ii`].
    #[must_use]
    pub fn khepera_ii() -> Self {
        Self {
            radius: 35.0 * MM,
            wheel_base: 52.0 * MM,
            speed_unit: 8.0 * MM,
            max_speed: 127.0 * 8.0 * MM,
            acceleration: 0.0,
            motor_noise: 0.05,
            encoder_pulse: 0.08 * MM,
            slip: 0.002,
            body_reflectivity: 0.5,
            ir: IrParams::khepera_ii(),
        }
    }

    /// A household vacuum robot for office-scale runs: 340 mm body, 235 mm wheel base,
    /// 1 mm/s speed unit up to 300 mm/s, 1 m/s² acceleration, ±2 % motor noise, 0.5 mm
    /// pulses, slip 3 mm per √m, dark body (0.3), and the Khepera's 8 IR sensors on the
    /// same bearings 6 mm inside the rim (same pointing angles and response).
    #[must_use]
    pub fn vacuum() -> Self {
        let radius = 0.17;
        let mut ir = IrParams::khepera_ii();
        for m in &mut ir.mounts {
            // same bearing, 6 mm inside the rim (as the Khepera's front sensors)
            let bearing = m.position.coords.normalize();
            m.position = Point2::from(bearing * (radius - 6.0 * MM));
        }
        Self {
            radius,
            wheel_base: 0.235,
            speed_unit: 0.001,
            max_speed: 0.3,
            acceleration: 1.0,
            motor_noise: 0.02,
            encoder_pulse: 0.0005,
            slip: 0.003,
            body_reflectivity: 0.3,
            ir,
        }
    }

    /// The same robot with every noise source off: motor noise, slip, IR noise and
    /// background offsets.
    #[must_use]
    pub fn noise_free(mut self) -> Self {
        self.motor_noise = 0.0;
        self.slip = 0.0;
        self.ir = self.ir.noise_free();
        self
    }

    /// Checks every number: finite, positive where a size, in range where a fraction.
    ///
    /// # Errors
    ///
    /// The first bad parameter.
    pub fn validate(&self) -> Result<(), Error> {
        positive("radius", self.radius)?;
        positive("wheel base", self.wheel_base)?;
        within("speed unit", self.speed_unit, 0.0, f64::MAX)?;
        positive("max speed", self.max_speed)?;
        within("acceleration", self.acceleration, 0.0, f64::MAX)?;
        within("motor noise", self.motor_noise, 0.0, 1.0)?;
        positive("encoder pulse", self.encoder_pulse)?;
        within("slip", self.slip, 0.0, f64::MAX)?;
        within("body reflectivity", self.body_reflectivity, 0.0, 1.0)?;
        self.ir.validate(self.radius)
    }
}

impl Default for KheperaParams {
    fn default() -> Self {
        Self::khepera_ii()
    }
}

fn finite(what: &'static str, value: Real) -> Result<Real, Error> {
    Ok(sweep_core::error::require_finite(what, value)?)
}

fn positive(what: &'static str, value: Real) -> Result<Real, Error> {
    Ok(sweep_core::error::require_positive(what, value)?)
}

fn within(what: &'static str, value: Real, min: Real, max: Real) -> Result<Real, Error> {
    finite(what, value)?;
    if value < min || value > max {
        return Err(Error::OutOfRange {
            what,
            value,
            min,
            max,
        });
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_valid() {
        KheperaParams::khepera_ii().validate().unwrap();
        KheperaParams::vacuum().validate().unwrap();
        KheperaParams::khepera_ii().noise_free().validate().unwrap();
    }

    #[test]
    fn bad_numbers_are_errors() {
        let mut p = KheperaParams::khepera_ii();
        p.radius = f64::NAN;
        assert!(matches!(p.validate(), Err(Error::Core(_))));
        let mut p = KheperaParams::khepera_ii();
        p.motor_noise = 2.0;
        assert!(matches!(p.validate(), Err(Error::OutOfRange { .. })));
        let mut p = KheperaParams::khepera_ii();
        p.ir.response = IrResponse::Table(vec![(0.02, 1.0), (0.01, 0.5)]);
        assert_eq!(p.validate(), Err(Error::UnsortedTable { row: 1 }));
        let mut p = KheperaParams::khepera_ii();
        p.ir.mounts[0].position.x = 1.0;
        assert!(matches!(
            p.validate(),
            Err(Error::SensorOutsideBody { index: 0, .. })
        ));
        let mut p = KheperaParams::khepera_ii();
        p.ir.background = Background::Fixed(vec![0.0; 3]);
        assert!(matches!(
            p.validate(),
            Err(Error::BackgroundCount { got: 3, .. })
        ));
        let mut p = KheperaParams::khepera_ii();
        p.ir.range = f64::INFINITY;
        assert!(p.validate().is_err());
    }

    #[test]
    fn table_interpolates_and_tapers() {
        let t = IrResponse::k_team();
        assert_eq!(t.value(0.001, 0.12), 1023.0);
        assert_eq!(t.value(0.1, 0.12), 80.0);
        assert!((t.value(0.11, 0.12) - 40.0).abs() < 1e-9);
        assert_eq!(t.value(0.2, 0.12), 0.0);
        let mut last = f64::INFINITY;
        for i in 0..130 {
            let v = t.value(f64::from(i) * 0.001, 0.12);
            assert!(v <= last);
            last = v;
        }
        let e = IrResponse::enki();
        for (d, v) in [(0.02, 509.0), (0.03, 347.0), (0.05, 181.0), (0.08, 87.0)] {
            assert!(
                (e.value(d, 0.1) - v).abs() < 1.0,
                "{d}: {}",
                e.value(d, 0.1)
            );
        }
    }
}
