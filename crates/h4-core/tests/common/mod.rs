//! Shared helpers for the property tests: a seeded generator and workspace sampling.
#![allow(dead_code)]

use h4_core::{DVec3, DVec4, PlatePose, Robot, WorkingMode};

/// xorshift64*: deterministic, dependency-free sampling for property tests.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.max(1))
    }

    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let v = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (v >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

/// A random reachable pose (elbow-out, inside the stops, away from singularities) and its θ.
pub fn sample_pose(robot: &Robot, rng: &mut Rng) -> (PlatePose, DVec4) {
    loop {
        let pose = PlatePose::new(
            DVec3::new(
                rng.uniform(-0.25, 0.25),
                rng.uniform(-0.25, 0.25),
                rng.uniform(-0.70, -0.35),
            ),
            rng.uniform(-1.0, 1.0),
        );
        if let Ok(theta) = robot.inverse_kinematics(&pose, WorkingMode::ELBOW_OUT) {
            let m = robot.configuration(theta, &pose).singularity_measures();
            if m.min_serial_margin() > 0.15 && m.cond_a < 200.0 {
                return (pose, theta);
            }
        }
    }
}

pub fn random_rates(rng: &mut Rng, scale: f64) -> DVec4 {
    DVec4::new(
        rng.uniform(-scale, scale),
        rng.uniform(-scale, scale),
        rng.uniform(-scale, scale),
        rng.uniform(-scale, scale),
    )
}
