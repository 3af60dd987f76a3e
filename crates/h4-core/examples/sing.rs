#![allow(clippy::unwrap_used, clippy::print_stdout)]
use h4_core::*;
fn main() {
    let robot = Robot::new(Params::default()).unwrap();
    for a in [0.0, 60.0, 80.0, 85.0, 88.0, 89.0, 89.5, 90.0, 90.3, 90.5, 90.7, 91.0] {
        let pose = PlatePose::new(DVec3::new(0.0, 0.0, -0.52), f64::to_radians(a));
        match robot.inverse_kinematics(&pose, WorkingMode::ELBOW_OUT) {
            Ok(t) => { let c = robot.configuration(t, &pose); let m = c.singularity_measures();
                let t = c.a.transpose(); let n = t.x_axis.length()*t.y_axis.length()*t.z_axis.length()*t.w_axis.length();
                println!("{a}: cond {:.1} det {:.3e} ratio {:.3e}", m.cond_a, m.det_a, m.det_a.abs()/n); }
            Err(e) => println!("{a}: {e}"),
        }
    }
}
