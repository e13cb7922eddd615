//! Reading proximity sensors: how close an obstacle may come before a behaviour slows.
//! Where the sensors point is the robot's [`SensorLayout`](sweep_core::SensorLayout),
//! and their ambient level sweep-core's [`Ambient`](sweep_core::Ambient).

use sweep_core::Real;

/// 1 when `level` is at most `slow`, falling linearly to `floor` at `stop` and beyond:
/// the fraction of its cruise speed a behaviour keeps with an obstacle that close.
pub(crate) fn clearance_factor(level: u16, slow: u16, stop: u16, floor: Real) -> Real {
    if level <= slow || stop <= slow {
        return if level >= stop && stop <= slow {
            floor
        } else {
            1.0
        };
    }
    let t = (Real::from(level - slow) / Real::from(stop - slow)).min(1.0);
    1.0 - t * (1.0 - floor)
}

/// The Khepera II's layout, as the robot publishes it, for the unit tests.
#[cfg(test)]
pub(crate) fn khepera() -> &'static sweep_core::SensorLayout {
    static LAYOUT: std::sync::LazyLock<sweep_core::SensorLayout> = std::sync::LazyLock::new(|| {
        sweep_khepera::IrParams::khepera_ii()
            .layout()
            .expect("the Khepera's layout")
    });
    &LAYOUT
}

/// A percept for the unit tests: the Khepera II's layout, a 0.17 m vacuum at 0.3 m/s,
/// no bump, ticks of 20 ms, at `time`.
#[cfg(test)]
pub(crate) fn test_percept<'a>(
    goal: &'a sweep_core::Goal,
    pose: sweep_core::Pose,
    proximity: &'a [u16],
    time: sweep_core::Real,
) -> sweep_core::BehaviourPercept<'a> {
    sweep_core::BehaviourPercept {
        proximity,
        layout: khepera(),
        pose,
        bumped: false,
        bump_bearing: None,
        time,
        dt: 0.02,
        goal,
        radius: 0.17,
        max_speed: 0.3,
        last_command: sweep_core::VelocitySetPoint::STOP,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clearance_falls_linearly() {
        assert_eq!(clearance_factor(50, 100, 300, 0.25), 1.0);
        assert_eq!(clearance_factor(300, 100, 300, 0.25), 0.25);
        assert_eq!(clearance_factor(900, 100, 300, 0.25), 0.25);
        assert!((clearance_factor(200, 100, 300, 0.25) - 0.625).abs() < 1e-12);
    }

    #[test]
    fn the_khepera_layout_reads_its_sensors_by_bearing() {
        let layout = khepera();
        let mut a = sweep_core::Ambient::new(0);
        a.update(&[0; 8]);
        let r = [500, 0, 0, 0, 0, 0, 0, 300];
        assert_eq!(a.level_toward(&r, layout, 1.2, 0.3), 500);
        assert_eq!(a.level_toward(&r, layout, 0.0, 0.3), 0);
        assert_eq!(a.level_toward(&r, layout, 3.1, 0.3), 300);
    }
}
