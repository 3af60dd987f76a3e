//! Linearised stability of the sampled control loop: will these gains settle, ring, or diverge?
//!
//! # Model
//!
//! The controller samples every ΔT and holds u_k = θ̇_com = −Kp·θ_k − Kd·θ̇_k (eq. 7 for a
//! perturbation about a reference at rest; the feed-forward terms of eqs. 8–10 do not depend
//! on the state and drop out). The driver is continuous, τ = Kv(u − θ̇) (eq. 6, unsaturated),
//! and the arms obey I(θ)·θ̈ = τ − c·θ̇ with I(θ) the inertia matrix of the simplified model
//! (eq. 4, [`SimplifiedModel::mass_matrix`]) and c the viscous friction of the motors.
//! Velocity products vanish at rest, and the θ-derivative of gravity (under 1 N·m/rad) is
//! negligible beside the servo stiffness Kv·Kp (1100 N·m/rad with the paper's gains), so both
//! are left out; so is Coulomb friction, whose smoothed slope only acts below
//! `coulomb_smoothing_rad_s`.
//!
//! # Why the eigenvalues of I(θ), all four
//!
//! Kp, Kd, Kv and c act the same on every motor, so the four coupled axes separate exactly in
//! the eigenvectors of the symmetric I(θ): each is one scalar loop whose inertia is an
//! eigenvalue of I(θ). The largest |eigenvalue| of those four loops' one-sample maps is
//! therefore the spectral radius of the whole linearised 8-state loop, not an estimate of it.
//! The diagonal of I(θ) would not be: the plate couples the motors, and at home every
//! diagonal entry is 0.0554 kg·m² while the modes span 0.0326–0.0718 kg·m², so the diagonal
//! would make the lightest mode, the one a large Kd upsets first, 70 % heavier than it is. All four
//! eigenvalues are used, not only the extreme two, because nothing guarantees the verdict is
//! monotone in the inertia (a light mode suffers most from a large Kd, the motor following the
//! held command fastest; a heavy one from a small Kd), and four closed forms cost nothing.
//!
//! The plant the simulation integrates differs from this model a little (rods' distributed
//! mass, arm gravity); `tests/loop_stability.rs` compares the two.
//!
//! # Discretisation (exact over ΔT)
//!
//! With λ = (Kv + c)/I, g = Kv/(Kv + c), x = λ·ΔT and E = e^(−x), one sample maps the state
//! (θ, ΔT·θ̇) by
//!
//! ```text
//! M = [ 1 − Kp·ΔT·g·x·φ₂   φ₁ − Kd·g·x·φ₂ ]     φ₁ = (1 − E)/x,
//!     [ −Kp·ΔT·g·(1 − E)   E − Kd·g·(1 − E) ]     φ₂ = (x − 1 + E)/x²,
//! ```
//!
//! computed with `expm1` and, for x < 0.5, the series of φ₂ (the closed form loses 2ε/x to
//! cancellation). The eigenvalues are 1 + μ with μ² − 2p·μ + q = 0, where
//! p = −(Kp·ΔT·g·x·φ₂ + (1 − E)(1 + Kd·g))/2 and q = det(M − 1) = Kp·ΔT·g·(1 − E), so the
//! slow root near 1 is found as q/μ without cancellation.
//!
//! Two facts organise the result. With Kp > 0 a real eigenvalue is always below +1 (the Jury
//! condition 1 − tr M + det M = q > 0), so the loop can only go unstable through an eigenvalue
//! that *rings*: real negative (the command flips sign every sample) or complex. And a real
//! eigenvalue close to +1 is harmless: it is the continuous loop's slow pole, about
//! −Kp/(1 + Kd) s⁻¹, sampled (e^(−ΔT·Kp/(1+Kd)) = 0.97 per sample with the paper's gains, 0.997
//! at ΔT = 0.1 ms). A band on the spectral radius alone would call the paper's gains marginal
//! at short ΔT, so the band is on the ringing modes instead:
//!
//! **ringing ratio** R = |z|^(π/|arg z|) over the eigenvalues z off the positive real axis: how
//! much of a swing is left at the next swing the other way. For a real negative z it is |z|
//! itself (one swing per sample); for a complex pair it is the overshoot ratio
//! e^(−πζ/√(1−ζ²)) of its equivalent damping ζ, whatever ΔT. With Kp > 0, R ≥ 1 exactly when
//! ρ ≥ 1.
//!
//! # A command one sample late
//!
//! With a computation delay (`SimConfig::computation_delay`) the driver gets, during a sample,
//! the command computed at the one before: the state grows by w_k = ΔT·u_k, and one sample maps
//! (θ, ΔT·θ̇, w) by [[A, b], [−kᵀ, 0]] where M = A − b·kᵀ above, A = [[1, φ₁], [0, E]],
//! b = g·(x·φ₂, 1 − E) and k = (Kp·ΔT, Kd). With z = 1 + μ its characteristic polynomial is
//! μ³ + (2 − E)·μ² − 2p·μ + q (the same p and q: the constant term is Kp·ΔT·g·(1 − E)·(x·φ₂ + φ₁),
//! and x·φ₂ + φ₁ = 1). Its real root lies in [−B, 0] (every coefficient is ≥ 0; B is Cauchy's
//! bound) and is found by bisection; the other two come from the quadratic left.
//!
//! # Verdict
//!
//! - Unstable ([`LoopVerdict::Unstable`]) when ρ > 1;
//! - Marginal ([`LoopVerdict::Marginal`]) when ρ ≤ 1 but R ≥ [`MARGINAL_RINGING_RATIO`], or
//!   when Kp = 0 (position errors are never corrected);
//! - Stable ([`LoopVerdict::Stable`]) otherwise.
//!
//! # Cause
//!
//! Computed, not guessed: for each single change — lower Kp, lower Kd, raise Kd, shorten ΔT,
//! lower Kv — the gains are stepped by factors of two within their accepted ranges
//! ([`Gains::validate`]) until nothing rings for long (R below the marginal band; with Kp > 0
//! that is Stable). The change that needs the fewest steps names the cause; at equal steps the
//! first in that order (the controller's gains, then ΔT, which cures almost everything when
//! short enough, then the driver's Kv). The crossing is then refined by bisection and
//! reported as the value that would be stable. See [`InstabilityCause`]. The cause describes
//! the linear loop: a run that halts while the verdict is Stable (a large disturbance, the
//! torque limit, a singularity) gets no cause from here.

use core::fmt;

use glam::DVec4;

use super::Gains;
use crate::dynamics::{MotionKinematics, SimplifiedModel};
use crate::kinematics::{Configuration, Robot, SingularityError, WorkingMode};
use crate::linalg;
use crate::params::{check_in, Params, ParamsError};

/// Lowest ringing ratio called [`LoopVerdict::Marginal`].
///
/// By definition R ≥ 0.9 keeps a swing above 5 % of its size for 28 swings or more ("rings for
/// many samples"). Measured (`tests/loop_stability.rs`, `marginal_band_measurement`, run with
/// `--ignored`; sweeps of Kd at ΔT = 1, 2, 5, 10 and 20 ms, of Kp with Kd = 0, and of Kd with
/// Kv = 1000, each in steps of 0.01 in R from 0.8 to 1.02):
///
/// - after a small step (no torque limit), the number n of swings above 5 % the simulation
///   shows gives 0.05^(1/n) within 3 % of the predicted R for sign-flipping modes and within
///   7 % for the complex modes of a large Kp (R from 0.8 to 0.97);
/// - on the Adept cycle at 0.84 s with the torque limit, the first change from the paper's
///   behaviour in any sweep comes at R ≈ 0.88–0.90 with ΔT = 1 ms (peak torque 5.0 → 5.8 N·m
///   at R = 0.895, at the 14 N·m limit from R = 0.906; 2 ms: from R = 0.92 and 0.94). At 5 ms
///   the limit is reached only at R = 0.98; at 10 and 20 ms, for the complex modes of a large
///   Kp, and with Kv = 1000 the Adept run does not change noticeably below R = 1.
///
/// 0.9 is the earliest onset seen, so the band errs towards warning.
pub const MARGINAL_RINGING_RATIO: f64 = 0.9;

/// When the drivers get the command computed at a sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum CommandTiming {
    /// At once (the paper's loop).
    #[default]
    OnTime,
    /// One sample later: computing it takes ΔT (`SimConfig::computation_delay`).
    OneSampleLate,
}

impl CommandTiming {
    /// The timing a simulation with this `computation_delay` runs.
    pub fn of_delay(computation_delay: bool) -> Self {
        if computation_delay {
            Self::OneSampleLate
        } else {
            Self::OnTime
        }
    }
}

/// How a sampled loop will behave, from its linearisation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum LoopVerdict {
    /// Every mode decays without ringing for long.
    #[default]
    Stable,
    /// Decays, but a mode rings for many samples (ringing ratio at least
    /// [`MARGINAL_RINGING_RATIO`], spectral radius at most 1). At ΔT ≤ 2 ms a sign-flipping
    /// mode then chatters at the torque limit on the Adept cycle; at longer ΔT, or when the
    /// ringing mode is complex (large Kp), it rings after each disturbance without reaching
    /// the limit. Also Kp = 0, which never corrects a position error.
    Marginal,
    /// Some mode grows (ρ > 1): the run diverges and halts, or, with the torque limit on,
    /// spends most of its time at the limit (chatters) or halts.
    Unstable,
}

impl LoopVerdict {
    /// "stable", "marginal", "unstable".
    pub fn label(self) -> &'static str {
        match self {
            Self::Stable => "stable",
            Self::Marginal => "marginal",
            Self::Unstable => "unstable",
        }
    }
}

impl fmt::Display for LoopVerdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.label())
    }
}

/// The single change that would make the loop stable, with the numbers. See the module docs
/// for how it is chosen; `Display` gives a plain sentence for the user.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InstabilityCause {
    /// Lowering Kp alone helps: the sampled position loop corrects too much per sample.
    KpTimesSampleTooLarge {
        kp_per_s: f64,
        sample_period_s: f64,
        /// Kp (s⁻¹) below which the loop is stable, the rest unchanged.
        stable_kp_per_s: f64,
    },
    /// Lowering Kd alone helps: the motor follows much of the held command within the sample,
    /// so the velocity feedback overshoots and changes sign from one sample to the next.
    KdTooLargeForSample {
        kd: f64,
        sample_period_s: f64,
        /// Kd below which the loop is stable.
        stable_kd: f64,
    },
    /// Raising Kd alone helps: the loop is underdamped and rings.
    KdTooSmall {
        kd: f64,
        /// Kd above which the loop is stable.
        stable_kd: f64,
    },
    /// Lowering Kv alone helps: the servo is so fast that the velocity loop overshoots
    /// within one sample.
    ServoTooStiffForSample {
        kv_nm_per_rad_s: f64,
        sample_period_s: f64,
        /// Kv (N·m/(rad/s)) below which the loop is stable.
        stable_kv_nm_per_rad_s: f64,
    },
    /// Only a shorter ΔT helps (no single gain change does as well).
    SamplePeriodTooLong {
        sample_period_s: f64,
        /// ΔT (s) below which the loop is stable.
        stable_sample_period_s: f64,
    },
    /// Kp = 0: a position error is never corrected.
    NoPositionGain,
    /// No single change of Kp, Kd, Kv or ΔT inside their accepted ranges is enough.
    NoSingleChange { kp_times_sample: f64, kd: f64 },
}

impl InstabilityCause {
    /// What goes wrong, with the numbers.
    pub fn explanation(&self) -> String {
        let ms = |s: f64| s * 1e3;
        match *self {
            Self::KpTimesSampleTooLarge {
                kp_per_s,
                sample_period_s,
                ..
            } => format!(
                "Kp·ΔT = {:.2} is too large (Kp = {kp_per_s:.0} s⁻¹, ΔT = {:.1} ms): the position \
                 loop over-corrects between samples",
                kp_per_s * sample_period_s,
                ms(sample_period_s),
            ),
            Self::KdTooLargeForSample {
                kd,
                sample_period_s,
                ..
            } => format!(
                "Kd = {kd:.2} is too large for ΔT = {:.1} ms: the velocity feedback overshoots \
                 within one sample, so the command flips sign from sample to sample",
                ms(sample_period_s),
            ),
            Self::KdTooSmall { kd, .. } => {
                format!("Kd = {kd:.2} is too small: the sampled loop is underdamped and rings")
            }
            Self::ServoTooStiffForSample {
                kv_nm_per_rad_s,
                sample_period_s,
                ..
            } => format!(
                "Kv = {kv_nm_per_rad_s:.1} N·m/(rad/s) is too stiff for ΔT = {:.1} ms: the servo \
                 overshoots the held command within one sample",
                ms(sample_period_s),
            ),
            Self::SamplePeriodTooLong {
                sample_period_s, ..
            } => format!(
                "ΔT = {:.1} ms is too long for these gains",
                ms(sample_period_s)
            ),
            Self::NoPositionGain => {
                "Kp = 0: a position error is never corrected and the arms drift".to_owned()
            }
            Self::NoSingleChange {
                kp_times_sample,
                kd,
            } => format!(
                "no single change of Kp, Kd, Kv or ΔT within range is enough (Kp·ΔT = \
                 {kp_times_sample:.2}, Kd = {kd:.2})"
            ),
        }
    }

    /// What to change, in a few words: "lower Kd below about 3.20 or shorten ΔT".
    pub fn remedy(&self) -> String {
        match *self {
            Self::KpTimesSampleTooLarge {
                sample_period_s,
                stable_kp_per_s,
                ..
            } => format!(
                "lower Kp below about {stable_kp_per_s:.0} s⁻¹ (Kp·ΔT {:.2}) or shorten ΔT",
                stable_kp_per_s * sample_period_s,
            ),
            Self::KdTooLargeForSample { stable_kd, .. } => {
                format!("lower Kd below about {stable_kd:.2} or shorten ΔT")
            }
            Self::KdTooSmall { stable_kd, .. } => format!("raise Kd above about {stable_kd:.2}"),
            Self::ServoTooStiffForSample {
                stable_kv_nm_per_rad_s,
                ..
            } => format!(
                "lower Kv below about {stable_kv_nm_per_rad_s:.1} N·m/(rad/s) or shorten ΔT"
            ),
            Self::SamplePeriodTooLong {
                stable_sample_period_s,
                ..
            } => format!(
                "shorten ΔT below about {:.2} ms",
                stable_sample_period_s * 1e3
            ),
            Self::NoPositionGain => "raise Kp".to_owned(),
            Self::NoSingleChange { .. } => {
                "lower Kp·ΔT and bring Kd towards 1 together, or shorten ΔT".to_owned()
            }
        }
    }
}

impl fmt::Display for InstabilityCause {
    /// The explanation and the remedy: "Kd = 4.00 is too large …; lower Kd below about …".
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}; {}", self.explanation(), self.remedy())
    }
}

/// The linearised sampled loop's verdict, with its numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopStability {
    /// ρ: the largest |z| over the eigenvalues z of every mode's one-sample map.
    pub spectral_radius: f64,
    /// The largest ringing ratio |z|^(π/|arg z|) over eigenvalues off the positive real axis
    /// (0 when none rings): what is left of a swing at the next swing the other way.
    pub ringing_ratio: f64,
    pub verdict: LoopVerdict,
    /// Why, when the verdict is not [`LoopVerdict::Stable`].
    pub cause: Option<InstabilityCause>,
    /// Modal inertias (kg·m²): the eigenvalues of I(θ), ascending.
    pub modal_inertias_kgm2: [f64; 4],
    /// The modal inertia (kg·m²) with the largest ringing ratio.
    pub critical_inertia_kgm2: f64,
    /// When the drivers get the command, as analysed.
    pub timing: CommandTiming,
}

impl fmt::Display for LoopStability {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} (spectral radius {:.3}, ringing ratio {:.3})",
            self.verdict, self.spectral_radius, self.ringing_ratio
        )?;
        match &self.cause {
            Some(cause) => write!(f, ": {cause}"),
            None => Ok(()),
        }
    }
}

/// Inputs the loop analysis cannot use.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StabilityError {
    /// A gain or parameter not finite or out of its accepted range.
    #[error(transparent)]
    Input(#[from] ParamsError),
    #[error("the effective inertia must be finite and positive (kg·m²), got {value:?}")]
    Inertia { value: f64 },
    #[error("the inertia matrix cannot be formed at this configuration")]
    Singular(#[source] SingularityError),
}

/// Accepted inertias (kg·m²) for [`axis_loop_stability`]: what a motor, arm and plate can add
/// up to within [`Params::validate`]'s ranges, with room.
const INERTIA_RANGE_KGM2: core::ops::RangeInclusive<f64> = 1e-9..=1e4;
/// Accepted viscous friction (N·m/(rad/s)), as in [`Params::validate`].
const VISCOUS_RANGE: core::ops::RangeInclusive<f64> = 0.0..=100.0;

/// Stability at the home pose of `params` (elbow-out), with its viscous motor friction. Pass
/// parameters with zero viscous friction when the plant runs without friction.
pub fn sampled_loop_stability(
    gains: &Gains,
    params: &Params,
    timing: CommandTiming,
) -> Result<LoopStability, StabilityError> {
    gains.validate()?;
    let robot = Robot::new(params.clone())?;
    let home = params.geometry.home;
    let theta = robot
        .inverse_kinematics(&home, WorkingMode::ELBOW_OUT)
        .map_err(ParamsError::UnreachableHome)?;
    sampled_loop_stability_at(gains, params, &robot.configuration(theta, &home), timing)
}

/// Stability about a configuration (θ, X) of the robot described by `params`.
pub fn sampled_loop_stability_at(
    gains: &Gains,
    params: &Params,
    configuration: &Configuration,
    timing: CommandTiming,
) -> Result<LoopStability, StabilityError> {
    gains.validate()?;
    let motion =
        MotionKinematics::new(configuration, DVec4::ZERO).map_err(StabilityError::Singular)?;
    let inertia = SimplifiedModel::new(params).mass_matrix(&motion);
    let modes = linalg::symmetric_eigenvalues(&inertia);
    for value in modes {
        check_inertia(value)?;
    }
    let viscous = params.friction.viscous_nm_per_rad_s;
    check_in("friction.viscous_nm_per_rad_s", viscous, &VISCOUS_RANGE)?;
    Ok(analyse(gains, modes, viscous, timing))
}

/// Stability of one axis of inertia `inertia_kgm2` (kg·m²) with viscous friction
/// `viscous_nm_per_rad_s` (N·m/(rad/s)).
pub fn axis_loop_stability(
    gains: &Gains,
    inertia_kgm2: f64,
    viscous_nm_per_rad_s: f64,
    timing: CommandTiming,
) -> Result<LoopStability, StabilityError> {
    gains.validate()?;
    check_inertia(inertia_kgm2)?;
    check_in(
        "friction.viscous_nm_per_rad_s",
        viscous_nm_per_rad_s,
        &VISCOUS_RANGE,
    )?;
    Ok(analyse(
        gains,
        [inertia_kgm2; 4],
        viscous_nm_per_rad_s,
        timing,
    ))
}

fn check_inertia(value: f64) -> Result<(), StabilityError> {
    if value.is_finite() && INERTIA_RANGE_KGM2.contains(&value) {
        Ok(())
    } else {
        Err(StabilityError::Inertia { value })
    }
}

/// Validated gains, modal inertias and friction: the verdict and its cause.
fn analyse(gains: &Gains, modes: [f64; 4], viscous: f64, timing: CommandTiming) -> LoopStability {
    let summary = summarise(gains, &modes, viscous, timing);
    let verdict = verdict_of(gains, &summary);
    let cause = if verdict == LoopVerdict::Stable {
        None
    } else if summary.ringing_ratio < MARGINAL_RINGING_RATIO {
        // Nothing rings: only Kp = 0 makes this not Stable.
        Some(InstabilityCause::NoPositionGain)
    } else {
        Some(find_cause(gains, &modes, viscous, timing))
    };
    LoopStability {
        spectral_radius: summary.spectral_radius,
        ringing_ratio: summary.ringing_ratio,
        verdict,
        cause,
        modal_inertias_kgm2: modes,
        critical_inertia_kgm2: summary.critical_inertia_kgm2,
        timing,
    }
}

fn verdict_of(gains: &Gains, summary: &Summary) -> LoopVerdict {
    if summary.spectral_radius > 1.0 {
        LoopVerdict::Unstable
    } else if summary.ringing_ratio >= MARGINAL_RINGING_RATIO || gains.kp_per_s <= 0.0 {
        LoopVerdict::Marginal
    } else {
        LoopVerdict::Stable
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Summary {
    spectral_radius: f64,
    ringing_ratio: f64,
    critical_inertia_kgm2: f64,
}

fn summarise(gains: &Gains, modes: &[f64; 4], viscous: f64, timing: CommandTiming) -> Summary {
    let mut out = Summary {
        spectral_radius: 0.0,
        ringing_ratio: 0.0,
        critical_inertia_kgm2: modes[0],
    };
    for &inertia in modes {
        let map = axis_map(gains, inertia, viscous);
        let e = match timing {
            CommandTiming::OnTime => mode_eigen(&map),
            CommandTiming::OneSampleLate => late_mode_eigen(&map),
        };
        out.spectral_radius = out.spectral_radius.max(e.spectral_radius);
        if e.ringing_ratio > out.ringing_ratio {
            out.ringing_ratio = e.ringing_ratio;
            out.critical_inertia_kgm2 = inertia;
        }
    }
    out
}

/// One mode's one-sample map M on (θ, ΔT·θ̇), in the form its eigenvalues need.
#[derive(Clone, Copy, Debug, PartialEq)]
struct AxisMap {
    /// M itself, rows.
    matrix: [[f64; 2]; 2],
    /// tr(M − 1)/2 (≤ 0).
    p: f64,
    /// det(M − 1) = Kp·ΔT·g·(1 − E) (≥ 0).
    q: f64,
    /// 1 − E.
    one_minus_e: f64,
    /// M = A − b·kᵀ: the held command's effect b and the feedback k (module docs).
    input: [f64; 2],
    feedback: [f64; 2],
}

/// φ₂(x) = (x − 1 + e^(−x))/x², by its series Σ (−x)ⁿ/(n + 2)! below 0.5.
fn phi2(x: f64) -> f64 {
    if x < 0.5 {
        // 18 terms: the next is below 0.5¹⁸/20! ≈ 1.6e-24.
        let mut term = 0.5;
        let mut sum = 0.0;
        for n in 0..18 {
            sum += term;
            term *= -x / f64::from(n + 3);
        }
        sum
    } else {
        (x + (-x).exp_m1()) / (x * x)
    }
}

fn axis_map(gains: &Gains, inertia: f64, viscous: f64) -> AxisMap {
    let kv = gains.kv_nm_per_rad_s;
    let t = gains.sample_period_s;
    let damping = kv + viscous;
    let g = kv / damping;
    let x = damping / inertia * t;
    let one_minus_e = -(-x).exp_m1();
    let x_phi2 = x * phi2(x);
    let phi1 = one_minus_e / x;
    let kp_t = gains.kp_per_s * t;
    let kd = gains.kd;
    AxisMap {
        matrix: [
            [1.0 - kp_t * g * x_phi2, phi1 - kd * g * x_phi2],
            [-kp_t * g * one_minus_e, 1.0 - one_minus_e * (1.0 + kd * g)],
        ],
        p: -0.5 * (kp_t * g * x_phi2 + one_minus_e * (1.0 + kd * g)),
        q: kp_t * g * one_minus_e,
        one_minus_e,
        input: [g * x_phi2, g * one_minus_e],
        feedback: [kp_t, kd],
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct ModeEigen {
    spectral_radius: f64,
    ringing_ratio: f64,
}

/// Eigenvalues 1 + μ of M, μ² − 2pμ + q = 0.
fn mode_eigen(map: &AxisMap) -> ModeEigen {
    let (p, q) = (map.p, map.q);
    let disc = p * p - q;
    if disc >= 0.0 {
        // p ≤ 0, so p − √disc is the root of larger magnitude; the other is q over it.
        let big = p - disc.sqrt();
        let small = if big == 0.0 { 0.0 } else { q / big };
        let roots = [1.0 + big, 1.0 + small];
        let ringing = roots
            .iter()
            .filter(|z| **z < 0.0)
            .fold(0.0_f64, |r, z| r.max(z.abs()));
        ModeEigen {
            spectral_radius: roots[0].abs().max(roots[1].abs()),
            ringing_ratio: ringing,
        }
    } else {
        // z = 1 + p ± i√(q − p²): |z|² = 1 + 2p + q.
        let log_radius = 0.5 * (2.0 * p + q).ln_1p();
        let angle = (-disc).sqrt().atan2(1.0 + p);
        ModeEigen {
            spectral_radius: log_radius.exp(),
            ringing_ratio: (std::f64::consts::PI * log_radius / angle).min(700.0).exp(),
        }
    }
}

/// [`mode_eigen`] for the loop with the command one sample late.
fn late_mode_eigen(map: &AxisMap) -> ModeEigen {
    let roots = late_eigenvalues(map);
    ModeEigen {
        spectral_radius: roots.iter().fold(0.0, |r, z| r.max(z.modulus())),
        ringing_ratio: roots.iter().fold(0.0, |r, z| r.max(z.ringing_ratio())),
    }
}

/// The three eigenvalues 1 + μ of the loop with the command one sample late:
/// μ³ + c₂μ² − 2pμ + q = 0, c₂ = 1 + (1 − E) (module docs).
fn late_eigenvalues(map: &AxisMap) -> [Eigenvalue; 3] {
    let (c2, c1, c0) = (1.0 + map.one_minus_e, -2.0 * map.p, map.q);
    let cubic = |mu: f64| ((mu + c2) * mu + c1) * mu + c0;
    // Every coefficient is ≥ 0, so the cubic is ≥ 0 at 0 and negative at −B: bisect.
    let (mut lo, mut hi) = (-(1.0 + c2.max(c1).max(c0)), 0.0_f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if cubic(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let real = if c0 == 0.0 { 0.0 } else { 0.5 * (lo + hi) };
    // μ² + aμ + b is what is left of the cubic once μ − real is divided out.
    let a = c2 + real;
    let b = c1 + real * a;
    cubic_eigenvalues(real, a, b)
}

/// An eigenvalue z = 1 + μ, μ = re + i·im.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Eigenvalue {
    mu_re: f64,
    mu_im: f64,
}

impl Eigenvalue {
    fn modulus(&self) -> f64 {
        (1.0 + self.mu_re).hypot(self.mu_im)
    }

    /// |z| itself for z real and negative, |z|^(π/|arg z|) for z complex, 0 for z ≥ 0.
    fn ringing_ratio(&self) -> f64 {
        let re = 1.0 + self.mu_re;
        if self.mu_im == 0.0 {
            if re < 0.0 {
                -re
            } else {
                0.0
            }
        } else {
            let angle = self.mu_im.abs().atan2(re);
            (std::f64::consts::PI * self.modulus().ln() / angle)
                .min(700.0)
                .exp()
        }
    }
}

/// The cubic's real root μ = `real` and the two roots of μ² + aμ + b, as eigenvalues.
fn cubic_eigenvalues(real: f64, a: f64, b: f64) -> [Eigenvalue; 3] {
    let on_axis = |mu_re| Eigenvalue { mu_re, mu_im: 0.0 };
    let half = -0.5 * a;
    let disc = half * half - b;
    if disc >= 0.0 {
        // The root of larger magnitude first; the other is b over it, without cancellation.
        let big = half + disc.sqrt().copysign(half);
        let small = if big == 0.0 { 0.0 } else { b / big };
        [on_axis(real), on_axis(big), on_axis(small)]
    } else {
        let im = (-disc).sqrt();
        [
            on_axis(real),
            Eigenvalue {
                mu_re: half,
                mu_im: im,
            },
            Eigenvalue {
                mu_re: half,
                mu_im: -im,
            },
        ]
    }
}

/// The single changes tried, in the order that breaks ties.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Change {
    LowerKp,
    LowerKd,
    RaiseKd,
    ShortenPeriod,
    LowerKv,
}

impl Change {
    const ALL: [Self; 5] = [
        Self::LowerKp,
        Self::LowerKd,
        Self::RaiseKd,
        Self::ShortenPeriod,
        Self::LowerKv,
    ];

    fn value(self, gains: &Gains) -> f64 {
        match self {
            Self::LowerKp => gains.kp_per_s,
            Self::LowerKd | Self::RaiseKd => gains.kd,
            Self::LowerKv => gains.kv_nm_per_rad_s,
            Self::ShortenPeriod => gains.sample_period_s,
        }
    }

    fn with(self, gains: &Gains, value: f64) -> Gains {
        let mut out = *gains;
        match self {
            Self::LowerKp => out.kp_per_s = value,
            Self::LowerKd | Self::RaiseKd => out.kd = value,
            Self::LowerKv => out.kv_nm_per_rad_s = value,
            Self::ShortenPeriod => out.sample_period_s = value,
        }
        out
    }

    /// The value after `step` steps (1, 2, …) of a factor of two, or None once it leaves the
    /// accepted range. Kd is raised from at least 0.25 so that Kd = 0 can be raised.
    fn stepped(self, gains: &Gains, step: i32) -> Option<f64> {
        let v = self.value(gains);
        let factor = 2.0_f64.powi(step);
        let (value, range) = match self {
            Self::LowerKp => (v / factor, Gains::KP_RANGE_PER_S),
            Self::LowerKd => (v / factor, Gains::KD_RANGE),
            Self::RaiseKd => (v.max(0.25) * factor, Gains::KD_RANGE),
            Self::LowerKv => (v / factor, Gains::KV_RANGE_NM_PER_RAD_S),
            Self::ShortenPeriod => (v / factor, Gains::SAMPLE_PERIOD_RANGE_S),
        };
        // Lowering a zero gain changes nothing.
        (range.contains(&value) && value != v).then_some(value)
    }

    fn cause(self, gains: &Gains, boundary: f64) -> InstabilityCause {
        match self {
            Self::LowerKp => InstabilityCause::KpTimesSampleTooLarge {
                kp_per_s: gains.kp_per_s,
                sample_period_s: gains.sample_period_s,
                stable_kp_per_s: boundary,
            },
            Self::LowerKd => InstabilityCause::KdTooLargeForSample {
                kd: gains.kd,
                sample_period_s: gains.sample_period_s,
                stable_kd: boundary,
            },
            Self::RaiseKd => InstabilityCause::KdTooSmall {
                kd: gains.kd,
                stable_kd: boundary,
            },
            Self::LowerKv => InstabilityCause::ServoTooStiffForSample {
                kv_nm_per_rad_s: gains.kv_nm_per_rad_s,
                sample_period_s: gains.sample_period_s,
                stable_kv_nm_per_rad_s: boundary,
            },
            Self::ShortenPeriod => InstabilityCause::SamplePeriodTooLong {
                sample_period_s: gains.sample_period_s,
                stable_sample_period_s: boundary,
            },
        }
    }
}

/// Most factor-of-two steps tried per change (Kp 10⁴ s⁻¹ down to 0.15 s⁻¹).
const MAX_STEPS: i32 = 16;
/// Bisection steps refining where the loop turns stable.
const BISECTION_STEPS: u32 = 40;

/// The change needing the fewest steps to make the loop stable, with its stable value.
fn find_cause(
    gains: &Gains,
    modes: &[f64; 4],
    viscous: f64,
    timing: CommandTiming,
) -> InstabilityCause {
    let ringing = |g: &Gains| summarise(g, modes, viscous, timing).ringing_ratio;
    // (steps, change, last unstable value, first stable value).
    let mut best: Option<(i32, Change, f64, f64)> = None;
    for change in Change::ALL {
        let mut unstable_value = change.value(gains);
        for step in 1..=MAX_STEPS {
            // Only fewer steps than the best so far can win: ties go to the earlier change.
            if best.is_some_and(|(s, ..)| s <= step) {
                break;
            }
            let Some(value) = change.stepped(gains, step) else {
                break;
            };
            if ringing(&change.with(gains, value)) < MARGINAL_RINGING_RATIO {
                best = Some((step, change, unstable_value, value));
                break;
            }
            unstable_value = value;
        }
    }
    let Some((_, change, mut bad, mut good)) = best else {
        return InstabilityCause::NoSingleChange {
            kp_times_sample: gains.kp_per_s * gains.sample_period_s,
            kd: gains.kd,
        };
    };
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (bad + good);
        if ringing(&change.with(gains, mid)) < MARGINAL_RINGING_RATIO {
            good = mid;
        } else {
            bad = mid;
        }
    }
    change.cause(gains, good)
}

#[cfg(test)]
mod tests {
    use super::*;

    const ON_TIME: CommandTiming = CommandTiming::OnTime;

    fn gains(kp: f64, kd: f64, kv: f64, dt: f64) -> Gains {
        Gains {
            kp_per_s: kp,
            kd,
            kv_nm_per_rad_s: kv,
            sample_period_s: dt,
        }
    }

    /// One sample of the scalar loop integrated by RK4 with many sub-steps.
    fn integrate_sample(g: &Gains, inertia: f64, viscous: f64, theta: f64, omega: f64) -> [f64; 2] {
        let u = -g.kp_per_s * theta - g.kd * omega;
        let n = 20_000;
        let h = g.sample_period_s / f64::from(n);
        let f = |w: f64| (g.kv_nm_per_rad_s * (u - w) - viscous * w) / inertia;
        let (mut th, mut w) = (theta, omega);
        for _ in 0..n {
            let k1 = (w, f(w));
            let k2 = (w + 0.5 * h * k1.1, f(w + 0.5 * h * k1.1));
            let k3 = (w + 0.5 * h * k2.1, f(w + 0.5 * h * k2.1));
            let k4 = (w + h * k3.1, f(w + h * k3.1));
            th += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            w += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        }
        [th, w]
    }

    #[test]
    fn exact_discretisation_matches_integration() {
        for (g, inertia, viscous) in [
            (Gains::PAPER, 0.015, 0.0),
            (gains(100.0, 2.5, 11.0, 0.01), 0.015, 0.3),
            (gains(3000.0, 0.0, 11.0, 1e-3), 0.02, 0.0),
            (gains(100.0, 2.5, 0.1, 1e-4), 0.05, 0.0),
            (gains(500.0, 0.5, 1000.0, 1e-3), 0.0073, 1.0),
        ] {
            let m = axis_map(&g, inertia, viscous).matrix;
            let t = g.sample_period_s;
            for (theta, omega) in [(1.0, 0.0), (0.0, 1.0)] {
                let [th, w] = integrate_sample(&g, inertia, viscous, theta, omega);
                // M acts on (θ, ΔT·θ̇).
                let want_th = m[0][0] * theta + m[0][1] * t * omega;
                let want_w = (m[1][0] * theta + m[1][1] * t * omega) / t;
                assert!((th - want_th).abs() < 1e-10, "{g:?}: θ {th} vs {want_th}");
                let scale = (g.kp_per_s * theta).abs().max(omega.abs()).max(1.0);
                assert!(
                    (w - want_w).abs() < 1e-9 * scale,
                    "{g:?}: ω {w} vs {want_w}"
                );
            }
        }
    }

    /// One sample of the loop with the command one sample late, on (θ, ΔT·θ̇, w): the 3×3 map
    /// [[A, b], [−kᵀ, 0]] with A = M + b·kᵀ, built from the map's parts, not from the cubic.
    fn late_step(map: &AxisMap, s: [f64; 3]) -> [f64; 3] {
        let (m, b, k) = (map.matrix, map.input, map.feedback);
        let a = |r: usize, c: usize| m[r][c] + b[r] * k[c];
        [
            a(0, 0) * s[0] + a(0, 1) * s[1] + b[0] * s[2],
            a(1, 0) * s[0] + a(1, 1) * s[1] + b[1] * s[2],
            -(k[0] * s[0] + k[1] * s[1]),
        ]
    }

    /// The delayed loop's spectral radius is the growth per sample of its state, found by
    /// iterating the 3×3 map (power iteration), and its eigenvalues are roots of
    /// det(z·I − N). Also: the delay turns loops unstable that are stable on time.
    #[test]
    fn late_command_eigenvalues_match_the_three_state_map() {
        for (g, inertia) in [
            (Gains::PAPER, 0.015),
            (gains(100.0, 4.0, 11.0, 1e-3), 0.033),
            (gains(100.0, 2.5, 11.0, 0.01), 0.015),
            (gains(3000.0, 0.0, 11.0, 1e-3), 0.02),
            (gains(100.0, 2.5, 1000.0, 1e-3), 0.015),
        ] {
            let map = axis_map(&g, inertia, 0.0);
            let rho = late_mode_eigen(&map).spectral_radius;
            let (mut s, mut log_growth, n) = ([1.0, 0.3, -0.2], 0.0, 4000);
            for _ in 0..n {
                s = late_step(&map, s);
                let norm = s.iter().map(|v| v * v).sum::<f64>().sqrt();
                log_growth += norm.ln();
                s = s.map(|v| v / norm);
            }
            let iterated = (log_growth / f64::from(n)).exp();
            assert!(
                (iterated - rho).abs() < 2e-3 * rho,
                "{g:?}: ρ {rho} vs {iterated}"
            );
            // det(z·I − N) = 0 at each root, with N's entries.
            let (m, b, k) = (map.matrix, map.input, map.feedback);
            let n3 = [
                [m[0][0] + b[0] * k[0], m[0][1] + b[0] * k[1], b[0]],
                [m[1][0] + b[1] * k[0], m[1][1] + b[1] * k[1], b[1]],
                [-k[0], -k[1], 0.0],
            ];
            for z in late_eigenvalues(&map) {
                let zc = (1.0 + z.mu_re, z.mu_im);
                let mul =
                    |x: (f64, f64), y: (f64, f64)| (x.0 * y.0 - x.1 * y.1, x.0 * y.1 + x.1 * y.0);
                let sub = |x: (f64, f64), y: (f64, f64)| (x.0 - y.0, x.1 - y.1);
                let e = |r: usize, c: usize| {
                    let v = (-n3[r][c], 0.0);
                    if r == c {
                        (v.0 + zc.0, zc.1)
                    } else {
                        v
                    }
                };
                let minor = |r0: usize, r1: usize, c0: usize, c1: usize| {
                    sub(mul(e(r0, c0), e(r1, c1)), mul(e(r0, c1), e(r1, c0)))
                };
                let det = sub(
                    sub(
                        mul(e(0, 0), minor(1, 2, 1, 2)),
                        mul(e(0, 1), minor(1, 2, 0, 2)),
                    ),
                    (
                        -mul(e(0, 2), minor(1, 2, 0, 1)).0,
                        -mul(e(0, 2), minor(1, 2, 0, 1)).1,
                    ),
                );
                assert!(
                    det.0.hypot(det.1) < 1e-12,
                    "{g:?}: det(zI − N) = {det:?} at {z:?}"
                );
            }
        }
        // Kd = 4 at ΔT = 1 ms: stable on time, unstable one sample late (the simulation agrees,
        // tests/loop_stability.rs).
        let g = gains(100.0, 4.0, 11.0, 1e-3);
        let params = Params::default();
        let on_time = sampled_loop_stability(&g, &params, ON_TIME).unwrap();
        let late = sampled_loop_stability(&g, &params, CommandTiming::OneSampleLate).unwrap();
        assert_eq!(on_time.verdict, LoopVerdict::Stable, "{on_time}");
        assert_eq!(late.verdict, LoopVerdict::Unstable, "{late}");
    }

    #[test]
    fn phi2_series_meets_closed_form() {
        for x in [0.45_f64, 0.5, 0.55] {
            let closed = (x + (-x).exp_m1()) / (x * x);
            assert!((phi2(x) - closed).abs() < 1e-15, "{x}");
        }
        // 1/2 − x/6 + x²/24 where the closed form has lost every digit.
        let x = 1e-6;
        assert!((phi2(x) - (0.5 - x / 6.0 + x * x / 24.0)).abs() < 1e-17);
    }

    #[test]
    fn eigenvalues_match_the_matrix() {
        for g in [
            Gains::PAPER,
            gains(100.0, 2.5, 11.0, 0.01),
            gains(3000.0, 0.0, 11.0, 1e-3),
            gains(2000.0, 0.0, 1.0, 0.01),
            gains(100.0, 2.5, 1000.0, 1e-3),
        ] {
            let map = axis_map(&g, 0.015, 0.0);
            let m = map.matrix;
            let tr = m[0][0] + m[1][1];
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            assert!((tr - (2.0 + 2.0 * map.p)).abs() < 1e-12, "{g:?}");
            assert!((det - (1.0 + 2.0 * map.p + map.q)).abs() < 1e-12, "{g:?}");
            // ρ from the characteristic polynomial z² − tr·z + det directly.
            let disc = tr * tr / 4.0 - det;
            let rho = if disc >= 0.0 {
                (tr / 2.0).abs() + disc.sqrt()
            } else {
                det.sqrt()
            };
            let e = mode_eigen(&map);
            assert!((e.spectral_radius - rho).abs() < 1e-12, "{g:?}");
        }
    }

    #[test]
    fn stiff_servo_needs_kd_below_one() {
        // The motor follows the held command at once: θ̇_{k+1} ≈ −Kd·θ̇_k.
        let at =
            |kd| axis_loop_stability(&gains(100.0, kd, 1000.0, 1e-3), 0.01, 0.0, ON_TIME).unwrap();
        let unstable = at(1.1);
        assert_eq!(unstable.verdict, LoopVerdict::Unstable);
        assert!(unstable.spectral_radius > 1.0 && unstable.spectral_radius < 1.25);
        assert_eq!(at(0.5).verdict, LoopVerdict::Stable);
        match at(2.5).cause {
            Some(InstabilityCause::KdTooLargeForSample { stable_kd, .. }) => {
                assert!(stable_kd < 1.0, "{stable_kd}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn no_position_gain_is_marginal() {
        let s = axis_loop_stability(&gains(0.0, 2.5, 11.0, 1e-3), 0.015, 0.0, ON_TIME).unwrap();
        assert_eq!(s.verdict, LoopVerdict::Marginal);
        assert_eq!(s.cause, Some(InstabilityCause::NoPositionGain));
        assert!((s.spectral_radius - 1.0).abs() < 1e-15);
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let nan = gains(f64::NAN, 2.5, 11.0, 1e-3);
        assert!(matches!(
            axis_loop_stability(&nan, 0.01, 0.0, ON_TIME),
            Err(StabilityError::Input(ParamsError::NotFinite { .. }))
        ));
        assert!(matches!(
            axis_loop_stability(&Gains::PAPER, f64::INFINITY, 0.0, ON_TIME),
            Err(StabilityError::Inertia { .. })
        ));
        assert!(matches!(
            axis_loop_stability(&Gains::PAPER, 0.0, 0.0, ON_TIME),
            Err(StabilityError::Inertia { .. })
        ));
        assert!(matches!(
            axis_loop_stability(&Gains::PAPER, 0.01, -1.0, ON_TIME),
            Err(StabilityError::Input(ParamsError::OutOfRange { .. }))
        ));
        let mut params = Params::default();
        params.inertia.motor_inertia_kgm2 = f64::NAN;
        assert!(matches!(
            sampled_loop_stability(&Gains::PAPER, &params, ON_TIME),
            Err(StabilityError::Input(ParamsError::NotFinite { .. }))
        ));
    }

    /// The modal inertias bracket the diagonal of I(θ) (Cauchy interlacing) and the analysis
    /// about home uses them.
    #[test]
    fn modal_inertias_come_from_the_simplified_model() {
        let params = Params::default();
        let s = sampled_loop_stability(&Gains::PAPER, &params, ON_TIME).unwrap();
        let robot = Robot::new(params.clone()).unwrap();
        let home = params.geometry.home;
        let theta = robot
            .inverse_kinematics(&home, WorkingMode::ELBOW_OUT)
            .unwrap();
        let configuration = robot.configuration(theta, &home);
        let motion = MotionKinematics::new(&configuration, DVec4::ZERO).unwrap();
        let m = SimplifiedModel::new(&params).mass_matrix(&motion);
        let [lo, .., hi] = s.modal_inertias_kgm2;
        for i in 0..4 {
            let d = linalg::at(&m, i, i);
            assert!(
                lo <= d + 1e-15 && d <= hi + 1e-15,
                "{d} outside [{lo}, {hi}]"
            );
        }
        let trace: f64 = (0..4).map(|i| linalg::at(&m, i, i)).sum();
        let sum: f64 = s.modal_inertias_kgm2.iter().sum();
        assert!((trace - sum).abs() < 1e-12);
        // At home every diagonal entry is 0.0554 kg·m², the modes span 0.0326 to 0.0718: the
        // diagonal would put the lightest mode, the one a large Kd upsets first, 70 % heavier.
        let diagonal = linalg::at(&m, 0, 0);
        assert!(
            lo < 0.6 * diagonal && hi > 1.25 * diagonal,
            "{diagonal} vs [{lo}, {hi}]"
        );
        assert_eq!(s.critical_inertia_kgm2, lo);
        assert_eq!(s.verdict, LoopVerdict::Stable);
    }
}
