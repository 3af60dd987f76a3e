//! The recorded θd (Hermite-interpolated between controller samples) equals the exact joint
//! reference from IK at every plant step.

use h4_core::{AdeptCycle, Params, PlateTrajectory, SimConfig, Simulation, WorkingMode};

#[test]
fn recorded_reference_matches_the_exact_one() {
    for tc in [0.84, 0.49] {
        let trajectory = PlateTrajectory::Adept(AdeptCycle::new(tc).unwrap());
        let mut sim = Simulation::new(Params::default(), SimConfig::default(), trajectory).unwrap();
        let robot = sim.robot().clone();
        let (mut worst_theta, mut worst_rate) = (0.0_f64, 0.0_f64);
        sim.advance(tc, |r| {
            let exact = robot
                .joint_reference(&trajectory.sample(r.t_s), WorkingMode::ELBOW_OUT)
                .unwrap();
            worst_theta = worst_theta.max((r.theta_d - exact.theta).abs().max_element());
            worst_rate = worst_rate.max((r.theta_dot_d - exact.theta_dot).abs().max_element());
        })
        .unwrap();
        assert!(worst_theta < 1e-7, "Tc {tc}: θd off by {worst_theta:e} rad");
        assert!(worst_rate < 1e-4, "Tc {tc}: θ̇d off by {worst_rate:e} rad/s");
    }
}
