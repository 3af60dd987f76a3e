//! Shared helpers for the tests: a seeded generator, workspace sampling, and the H4 geometry
//! written out again from the specification.
#![allow(dead_code)]

use h4_core::{DVec3, DVec4, Params, PlatePose, Robot, WorkingMode};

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

/// The H4's points written out again from `h4-model.md` (Frames; Traveling plate), so that tests
/// check the core's geometry, forward kinematics and dynamics against the specification instead
/// of against the core's own formulas.
pub struct SpecGeometry {
    motor_radius: f64,
    arm: f64,
    rod: f64,
    joint_offset: f64,
    attachment_offset: f64,
}

/// Motor azimuths φ_i (h4-model.md, Frames).
const AZIMUTHS_DEG: [f64; 4] = [-45.0, 45.0, 135.0, 225.0];

impl SpecGeometry {
    pub fn new(params: &Params) -> Self {
        let g = &params.geometry;
        Self {
            motor_radius: g.motor_radius_m,
            arm: g.arm_length_m,
            rod: g.rod_length_m,
            joint_offset: g.joint_offset_m,
            attachment_offset: g.attachment_offset_m,
        }
    }

    pub fn rod_length(&self) -> f64 {
        self.rod
    }

    /// x_ai = (cos φ_i, sin φ_i, 0).
    fn radial(i: usize) -> DVec3 {
        let (s, c) = AZIMUTHS_DEG[i].to_radians().sin_cos();
        DVec3::new(c, s, 0.0)
    }

    /// A_i = R·x_ai.
    pub fn motor(&self, i: usize) -> DVec3 {
        self.motor_radius * Self::radial(i)
    }

    /// B_i = A_i + L cos θ_i x_ai − L sin θ_i z_b.
    pub fn elbow(&self, i: usize, theta_i: f64) -> DVec3 {
        let (s, c) = theta_i.sin_cos();
        self.motor(i) + self.arm * c * Self::radial(i) - DVec3::new(0.0, 0.0, self.arm * s)
    }

    /// D1 = O_t + d·u(α), D2 = O_t − d·u(α) (k = 0, 1).
    pub fn joint(&self, k: usize, pose: &PlatePose) -> DVec3 {
        let (s, c) = pose.alpha_rad.sin_cos();
        let sign = if k == 0 { 1.0 } else { -1.0 };
        pose.position + sign * self.joint_offset * DVec3::new(c, s, 0.0)
    }

    /// Which joint leg i hangs on: legs 1, 2 on D1, legs 3, 4 on D2.
    pub fn joint_of_leg(i: usize) -> usize {
        usize::from(i >= 2)
    }

    /// C1 = D1 − w·y_b, C2 = D1 + w·y_b, C3 = D2 + w·y_b, C4 = D2 − w·y_b.
    pub fn attachment(&self, i: usize, pose: &PlatePose) -> DVec3 {
        let sign = [-1.0, 1.0, 1.0, -1.0][i];
        self.joint(Self::joint_of_leg(i), pose)
            + DVec3::new(0.0, sign * self.attachment_offset, 0.0)
    }

    /// |C_i − B_i| − M per leg (m): eq. (1) evaluated from the specification's geometry.
    pub fn closure_errors(&self, theta: DVec4, pose: &PlatePose) -> [f64; 4] {
        std::array::from_fn(|i| {
            (self.attachment(i, pose) - self.elbow(i, theta[i])).length() - self.rod
        })
    }
}
