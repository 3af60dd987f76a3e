//! Shared helpers for the tests: a seeded generator, workspace sampling, and the H4 geometry
//! written out again from the specification.
#![allow(dead_code)]

use h4_core::{DVec3, DVec4, FkSettings, Params, PlatePose, Robot, WorkingMode};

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
            if m.min_serial_margin() > 0.15 && m.cond_a < 20.0 {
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

    /// Every point the energies need, at (θ, X).
    pub fn points(&self, theta: DVec4, pose: &PlatePose) -> SpecPoints {
        SpecPoints {
            centre: pose.position,
            alpha: pose.alpha_rad,
            joints: std::array::from_fn(|k| self.joint(k, pose)),
            elbows: std::array::from_fn(|i| self.elbow(i, theta[i])),
            attachments: std::array::from_fn(|i| self.attachment(i, pose)),
        }
    }
}

/// O_t, α, D_k, B_i and C_i of one configuration, or (from [`point_velocities`]) their rates.
#[derive(Clone, Copy, Debug)]
pub struct SpecPoints {
    pub centre: DVec3,
    pub alpha: f64,
    pub joints: [DVec3; 2],
    pub elbows: [DVec3; 4],
    pub attachments: [DVec3; 4],
}

impl SpecPoints {
    fn combine(parts: &[(f64, &SpecPoints)]) -> SpecPoints {
        let sum3 =
            |f: &dyn Fn(&SpecPoints) -> DVec3| parts.iter().map(|(w, p)| *w * f(p)).sum::<DVec3>();
        SpecPoints {
            centre: sum3(&|p| p.centre),
            alpha: parts.iter().map(|(w, p)| w * p.alpha).sum(),
            joints: std::array::from_fn(|k| sum3(&|p| p.joints[k])),
            elbows: std::array::from_fn(|i| sum3(&|p| p.elbows[i])),
            attachments: std::array::from_fn(|i| sum3(&|p| p.attachments[i])),
        }
    }
}

/// Velocities of the spec's points along θ(t) = θ + t·θ̇, the plate following by forward
/// kinematics: a sixth-order central difference in t over six closed configurations. Uses
/// neither the core's Jacobian nor its points; only its forward kinematics, whose poses the
/// closure tests check against [`SpecGeometry`]. Accurate to ~1e-11 relative over the sampled
/// workspace.
pub fn point_velocities(
    robot: &Robot,
    spec: &SpecGeometry,
    theta: DVec4,
    pose: &PlatePose,
    theta_dot: DVec4,
) -> SpecPoints {
    // A step of 1e-4 rad on the fastest motor. Truncation goes as h⁶ (2e-8 relative at 1e-3 rad,
    // 3e-10 at 5e-4 rad near the workspace edge), rounding as 1e-16/h: 1e-4 rad gives ~1e-11.
    let h = 1e-4 / theta_dot.abs().max_element().max(1e-12);
    // FK's default 1e-12 m would leave ~1e-9 m/s of noise in the differences.
    let settings = FkSettings {
        tolerance_m: 1e-15,
        ..FkSettings::default()
    };
    let at = |k: f64| {
        let th = theta + theta_dot * (k * h);
        let p = robot
            .forward_kinematics(th, pose, &settings)
            .expect("FK near a well-conditioned pose");
        spec.points(th, &p)
    };
    let w = 1.0 / (60.0 * h);
    let samples = [
        (-3.0, -w),
        (-2.0, 9.0 * w),
        (-1.0, -45.0 * w),
        (1.0, 45.0 * w),
        (2.0, -9.0 * w),
        (3.0, w),
    ]
    .map(|(k, weight)| (weight, at(k)));
    let parts: Vec<(f64, &SpecPoints)> = samples.iter().map(|(w, p)| (*w, p)).collect();
    SpecPoints::combine(&parts)
}

/// Composite Simpson rule of `f` over [a, b] with `n` (even) intervals.
pub fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    assert!(n >= 2 && n % 2 == 0);
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n)
        .map(|k| {
            let weight = if k % 2 == 1 { 4.0 } else { 2.0 };
            weight * f(a + k as f64 * h)
        })
        .sum();
    (f(a) + f(b) + inner) * h / 3.0
}
