//! Replaying the recorded run: a time cursor over the runner's step records (one per
//! millisecond of simulated time), moved by the timeline or played back at its own speed, and
//! the robot drawn at that instant, optionally with its tracking error magnified against a
//! ghost of the desired robot.

use glam::DVec4;
use h4_core::{PlatePose, Robot, StepRecord, WorkingMode};

/// The cursor into the recording, while the user looks back at it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Replay {
    /// Simulated time shown (s).
    pub t_s: f64,
    /// The recording plays back from the cursor.
    pub playing: bool,
}

impl Replay {
    /// Moves the cursor by `wall_dt_s × speed` while playing, within `span`; stops at its end.
    pub fn advance(&mut self, wall_dt_s: f64, speed: f64, span: (f64, f64)) {
        if self.playing && wall_dt_s.is_finite() && speed.is_finite() {
            self.t_s += wall_dt_s.clamp(0.0, 0.25) * speed.max(0.0);
        }
        if self.t_s >= span.1 {
            self.playing = false;
        }
        self.t_s = clamp_to(self.t_s, span);
    }
}

/// `t` within `span` (its start when `t` is not finite).
fn clamp_to(t: f64, (first, last): (f64, f64)) -> f64 {
    if t.is_finite() {
        t.clamp(first, last.max(first))
    } else {
        first
    }
}

/// First and last recorded times, when anything is recorded.
pub fn span(records: &[StepRecord]) -> Option<(f64, f64)> {
    Some((records.first()?.t_s, records.last()?.t_s))
}

/// The record nearest `t_s` (records are in time order).
pub fn record_at(records: &[StepRecord], t_s: f64) -> Option<&StepRecord> {
    crate::history::nearest_index(records, t_s, |r| r.t_s).map(|k| &records[k])
}

/// The robot to draw for a record: the actual one with its error magnified `scale` times
/// (plate at Xd + k·(X − Xd), arms from eq. 2 at that pose), and the desired one (θd, Xd).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drawn {
    pub theta: DVec4,
    pub pose: PlatePose,
    pub desired: (DVec4, PlatePose),
    /// The magnified pose could not be reached: `theta` and `pose` are the unmagnified ones.
    pub magnification_refused: bool,
}

/// What to draw for `record` with the error magnified `scale` times (1: as recorded).
pub fn drawn(robot: &Robot, record: &StepRecord, scale: f64, mode: WorkingMode) -> Drawn {
    let desired = (record.theta_d, record.pose_d);
    let as_recorded = Drawn {
        theta: record.theta,
        pose: record.pose,
        desired,
        magnification_refused: false,
    };
    if scale == 1.0 {
        return as_recorded;
    }
    let (d, a) = (record.pose_d.to_vec4(), record.pose.to_vec4());
    let pose = PlatePose::from_vec4(d + (a - d) * scale);
    match robot.inverse_kinematics(&pose, mode) {
        Ok(theta) if theta.is_finite() => Drawn {
            theta,
            pose,
            desired,
            magnification_refused: false,
        },
        _ => Drawn {
            magnification_refused: true,
            ..as_recorded
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use h4_core::{run_cycle, AdeptCycle, Params, SimConfig};

    fn recorded() -> Vec<StepRecord> {
        let mut records = Vec::new();
        let cycle = AdeptCycle::new(0.84).ok();
        let run = cycle.map(|c| {
            run_cycle(Params::default(), SimConfig::default(), c, |r| {
                records.push(*r);
            })
        });
        assert!(matches!(run, Some(Ok(_))), "the paper's run completes");
        records
    }

    #[test]
    fn the_cursor_finds_the_nearest_record_and_playback_stops_at_the_end() {
        let records = recorded();
        let span = span(&records).unwrap();
        let r = record_at(&records, 0.4003).map(|r| r.t_s);
        assert!(r.is_some_and(|t| (t - 0.400).abs() < 1e-9), "{r:?}");
        assert_eq!(record_at(&records, -5.0).map(|r| r.t_s), Some(span.0));
        assert!(record_at(&records, f64::NAN).is_some());
        assert!(record_at(&[], 0.1).is_none());
        let mut replay = Replay {
            t_s: 0.8,
            playing: true,
        };
        replay.advance(0.1, 0.5, span);
        assert!(
            (replay.t_s - 0.84).abs() < 1e-9 && !replay.playing,
            "{replay:?}"
        );
        replay.t_s = f64::NAN;
        replay.advance(0.1, 1.0, span);
        assert_eq!(replay.t_s, span.0);
    }

    /// The magnified robot's plate sits k times the error away from the desired plate, and its
    /// arms close on that plate (eq. 2), so the lag shows in the arms as well.
    #[test]
    fn magnifying_the_error_moves_plate_and_arms_away_from_the_desired_ones() {
        let records = recorded();
        let robot = Robot::new(Params::default()).unwrap();
        // Where the error peaks: mid-transfer.
        let r = records
            .iter()
            .max_by(|a, b| {
                let e = |r: &StepRecord| r.joint_error().abs().max_element();
                e(a).total_cmp(&e(b))
            })
            .copied()
            .unwrap();
        let mode = WorkingMode::ELBOW_OUT;
        let one = drawn(&robot, &r, 1.0, mode);
        assert_eq!((one.theta, one.pose), (r.theta, r.pose));
        let k = 100.0;
        let big = drawn(&robot, &r, k, mode);
        assert!(!big.magnification_refused);
        let plate_error = (r.pose.position - r.pose_d.position).length();
        let drawn_error = (big.pose.position - r.pose_d.position).length();
        assert!(
            (drawn_error / plate_error - k).abs() < 1e-6 * k,
            "{drawn_error} vs {plate_error}"
        );
        // The arms' error grows about k times too (eq. 2 is smooth there).
        let joint = (r.theta - r.theta_d).abs().max_element();
        let drawn_joint = (big.theta - r.theta_d).abs().max_element();
        assert!(
            drawn_joint > 0.5 * k * joint && drawn_joint < 2.0 * k * joint,
            "{drawn_joint} vs {joint}"
        );
        // Far too much magnification leaves the workspace: drawn as recorded, and said so.
        let huge = drawn(&robot, &r, 1e9, mode);
        assert!(huge.magnification_refused);
        assert_eq!(huge.theta, r.theta);
    }
}
