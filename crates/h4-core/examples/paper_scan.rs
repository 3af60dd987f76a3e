#![allow(clippy::unwrap_used, clippy::print_stdout)]
use h4_core::*;
fn main() {
    for (kind, tc) in [(ControllerKind::Pd, 0.84), (ControllerKind::PdFeedForward, 0.84), (ControllerKind::Dynamic, 0.84), (ControllerKind::Dynamic, 0.49)] {
        let config = SimConfig { controller: kind, saturation: false, ..SimConfig::default() };
        let t0 = std::time::Instant::now();
        let r = run_cycle(Params::default(), config, AdeptCycle::new(tc).unwrap(), 10).unwrap();
        let m = r.metrics;
        println!("{:?} {tc}: maxerr {:.3e} {:.3e} rad, plate {:?}, peak τ {:?}, speed {:.2}, closure {:.1e}, wall {:?}", kind, m.max_joint_error_rad[0], m.max_joint_error_rad[1], m.max_plate_error_m, m.peak_torque_nm, m.peak_speed_rad_s, m.max_closure_error_m, t0.elapsed());
    }
}
