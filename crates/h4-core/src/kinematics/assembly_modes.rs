//! Every assembly mode: all plate poses X = (x, y, z, α) that close the four legs for given
//! motor angles θ (paper, eq. 1: |C_i(X) − B_i(θ)| = M), not only the one Newton–Raphson
//! reaches from home ([`Robot::forward_kinematics_cold`]).
//!
//! # Reduction to one angle
//!
//! With C_i = D_k + a_i (a_i = ∓w·y_b, h4-model.md, "Traveling plate"), eq. (1) reads
//! |D_k − P_i| = M with P_i = B_i(θ) − a_i: each joint D_k lies on the two spheres of radius M
//! about the P_i of its two legs (legs 1, 2 for D1; legs 3, 4 for D2), that is on their circle
//! Γ_k, of centre Q_k = (P_a + P_b)/2, axis n_k = (P_b − P_a)/ℓ_k and radius
//! r_k = √(M² − ℓ_k²/4), ℓ_k = |P_b − P_a| (none when ℓ_k > 2M: that bar cannot close).
//! The plate then closes when D1 − D2 = 2d·u(α) for some α, that is when D1 and D2 are at the
//! same height and 2d apart. So the poses X are the pairs (D1, D2) ∈ Γ1 × Γ2 meeting two scalar
//! conditions, with O_t = (D1 + D2)/2 and α = atan2 of D1 − D2 (one pose per pair, α mod 2π).
//!
//! Each circle is written D_k = Q_k + r_k(cos φ e_k + sin φ f_k) with e_k the in-plane direction
//! that rises fastest (e_k·z = s_k = √(1 − n_kz²)) and f_k = n_k × e_k horizontal, so its height
//! is Q_kz + H_k cos φ with H_k = r_k s_k. The circle with the smaller height range H is
//! parametrised by φ (call it Γp); the height condition fixes the other (Γs, angle ψ):
//!
//! cos ψ = c(φ) = (Q_pz − Q_sz + H_p cos φ) / H_s,   sin ψ = ±√(1 − c²),
//!
//! two branches on the arc where |c| ≤ 1 (one arc or the whole circle, because H_p ≤ H_s), which
//! meet at its ends with a square-root branch point. The distance condition on a branch is
//! g(φ) = |D_p − D_s|² − 4d² = P(φ) + S(φ) sin ψ with V = Q_p − Q_s + r_p(cos φ e_p + sin φ f_p),
//!
//! P = |V|² + r_s² − 4d² − 2 r_s c(φ) V·e_s,   S = −2 r_s V·f_s.
//!
//! The product over both branches removes the square root:
//!
//! R(φ) = g₊ g₋ = P² − S²(1 − c²).
//!
//! - R is a trigonometric polynomial of degree ≤ 4 in φ (|V|² and S have degree 1, P and c² have
//!   degree 2), so unless it vanishes identically it has at most 8 zeros a turn: at most
//!   [`MAX_ASSEMBLY_MODES`] = 8 assembly modes (h4-model.md, "Forward kinematics").
//! - Where |c| ≤ 1 its zeros are exactly the φ of the solutions; the sign of sin ψ = −P/S picks
//!   the branch (both when P = S = 0, then R has a double zero).
//! - Where |c| > 1, R = P² + S²(c² − 1) ≥ 0 and a zero needs P = S = 0: such zeros are dropped.
//! - R is analytic through the branch points, so their appearing and disappearing needs no
//!   special sampling, and no zero can hide in a gap between the branches.
//!
//! Its nine Fourier coefficients are exact from 16 equally spaced samples (degree 4 < 16/2: no
//! aliasing).
//!
//! # Finding every zero
//!
//! B_j = Σ_k k^j (|a_k| + |b_k|) bounds |R^(j)| everywhere. An arc of centre m and half-width δ
//! is, from the Taylor expansion at m with that bound on the remainder:
//!
//! 1. free of zeros if |R(m)| − |R'(m)|δ − B₂δ²/2 > η;
//! 2. monotone if |R'(m)| > B₂δ + η₁: at most one zero, bracketed by a sign change of R;
//! 3. of one critical point at most if |R''(m)| > B₃δ + η₂: R' is then monotone, its zero c
//!    (bisection) splits the arc into two monotone parts, each sign-tested; |R(c)| ≤ η with no
//!    sign change is a double zero (a tangency: two assembly modes merging, det A = 0);
//! 4. otherwise halved.
//!
//! Starting from 16 arcs of 22.5°, every arc ends in case 1, 2 or 3, except close to a zero of R,
//! R' and R'' at once (a triple zero), where halving stops at a half-width of 1e-9 rad and the
//! centre is tried as a candidate. So every zero of the computed R is bracketed; the resolution
//! adapts to the zeros' separation instead of being a guess. η is the rounding bound of R
//! (64 ε times the size of its terms) and η_j = 4^j η. The list is complete under these
//! assumptions: (a) R is known to within η, so zeros closer than about √(η/|R''|) are seen as
//! one double zero: for the default robot, the working pose and its twin are told apart down to
//! 1e-5° (2e-7 rad) from the parallel singularity where they merge, and come out as one at 1e-6°
//! (tests/assembly_modes.rs); a merged pair is reported once, or not at all if the full Newton
//! step below cannot close it to 1e-10 m; (b) distinct solutions closer than 1e-7 (m and rad)
//! are reported as one. Both concern θ within a hair of a parallel singularity (det A = 0);
//! elsewhere the list is complete.
//!
//! Each zero is refined by safeguarded Newton steps on R, turned into a pose, and polished by
//! Newton–Raphson on the full closure ([`Robot::forward_configuration`], to 1e-12 m). A candidate
//! is kept when it closes to 1e-10 m and the polish stayed near it (so it is the zero found, not
//! a solution Newton wandered to).

use std::f64::consts::TAU;

use glam::{DVec3, DVec4};

use super::ik::wrap_angle;
use super::{AssemblySide, Configuration, FkSettings, Robot, SingularityError, WorkingMode};
use crate::pose::PlatePose;

/// Most assembly modes the closure can have: R(φ) has degree 4, hence at most 8 zeros a turn.
pub const MAX_ASSEMBLY_MODES: usize = 8;

/// A polished solution must close every leg to this (m).
const ACCEPT_CLOSURE_M: f64 = 1e-10;
/// The full Newton step may move a candidate this far (m, rad) and still be that candidate.
const POLISH_MOVE: f64 = 1e-5;
/// A candidate is polished only when its joints are this close to 2d apart (m).
const CANDIDATE_GAP_M: f64 = 1e-6;
/// The other branch at the same φ is tried too when it closes to this (m).
const SECOND_BRANCH_GAP_M: f64 = 1e-7;
/// Solutions closer than this (m, and rad for α) are one.
const SAME_SOLUTION: f64 = 1e-7;
/// A solution is the cold forward kinematics' pose when this close (m, rad).
const SAME_AS_WORKING: f64 = 1e-6;
/// Lengths below this times M are zero.
const DEGENERATE_REL: f64 = 1e-12;
/// Samples of R for its Fourier coefficients (> 2·4).
const SAMPLES: usize = 16;
/// Arcs the first sweep splits the turn into.
const INITIAL_ARCS: usize = 16;
/// Halving stops at this half-width (rad).
const MIN_HALF_WIDTH: f64 = 1e-9;
/// Arcs examined at most: a bound on the work, never reached unless R is flat to rounding.
const MAX_ARCS: usize = 4096;
/// Depth-first stack: 16 arcs plus one per halving (log2(0.2 / 1e-9) < 28).
const STACK: usize = 64;
/// Zeros of R at most (8, some found twice at a shared arc end, plus tangency candidates).
const MAX_CANDIDATES: usize = 32;
/// Rounding of R, in units of ε times the size of its terms.
const NOISE_ULPS: f64 = 64.0;

/// One plate pose that closes all four legs for the given motor angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AssemblyMode {
    /// The pose, α in (−π, π].
    pub pose: PlatePose,
    /// Largest closure error ||B_iC_i| − M| over the legs (m).
    pub closure_error_m: f64,
    /// det A of the velocity model (h4-model.md, "Velocity model"); its sign tells on which side
    /// of the parallel singularity the pose lies (m⁵: compare signs only).
    pub det_a: f64,
    /// |det A| / Π‖row_i(A)‖: 0 at the parallel singularity ([`Configuration::parallel_ratio`]).
    pub parallel_ratio: f64,
    /// Too close to the parallel singularity to be a sensible target
    /// ([`Configuration::check_well_conditioned`]).
    pub near_parallel_singularity: bool,
    /// The one reached from home, one across the parallel singularity (det A of the other sign),
    /// or another assembly mode on the home side.
    pub side: AssemblySide,
}

impl AssemblyMode {
    /// Whether this is the pose forward kinematics reaches continuously from home.
    pub fn is_working(&self) -> bool {
        self.side == AssemblySide::Home
    }
}

/// Every assembly mode of one θ, sorted by z (lowest first): a fixed-capacity list.
#[derive(Clone, Copy, PartialEq)]
pub struct AssemblyModes {
    modes: [AssemblyMode; MAX_ASSEMBLY_MODES],
    len: usize,
    working: Option<usize>,
}

impl AssemblyModes {
    /// The solutions, sorted by z.
    pub fn as_slice(&self) -> &[AssemblyMode] {
        &self.modes[..self.len]
    }

    pub fn len(&self) -> usize {
        self.len
    }

    /// Never true for an `Ok` answer of [`Robot::assembly_modes`] (no solution is an error).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    pub fn iter(&self) -> std::slice::Iter<'_, AssemblyMode> {
        self.as_slice().iter()
    }

    /// Index (in [`Self::as_slice`]) of the pose reached continuously from home; None when the
    /// cold forward kinematics fails for these angles.
    pub fn working_index(&self) -> Option<usize> {
        self.working
    }

    /// The pose reached continuously from home.
    pub fn working(&self) -> Option<&AssemblyMode> {
        self.working.map(|i| &self.modes[i])
    }
}

impl std::fmt::Debug for AssemblyModes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AssemblyModes")
            .field("modes", &self.as_slice())
            .field("working", &self.working)
            .finish()
    }
}

impl<'a> IntoIterator for &'a AssemblyModes {
    type Item = &'a AssemblyMode;
    type IntoIter = std::slice::Iter<'a, AssemblyMode>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// Why the assembly modes of θ cannot be listed.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum AssemblyError {
    #[error("the motor angles are not finite")]
    NonFinite,
    /// The two rod spheres of a lateral bar do not meet: the bar cannot hang on both legs.
    #[error("legs {} and {} cannot both reach lateral bar {bar}: each rod is {:.1} mm short", .legs[0], .legs[1], .short_m * 1e3)]
    BarOutOfReach {
        /// Lateral bar 1 (joint D1) or 2 (D2).
        bar: usize,
        /// Its legs, 1..=4.
        legs: [usize; 2],
        /// Half the distance by which the sphere centres are more than 2M apart (m, > 0).
        short_m: f64,
    },
    /// Each bar closes on a circle, but no two points of them are 2d apart at one height.
    #[error("no plate pose closes all four legs: each lateral bar can hang on its two legs, but never with the two joints level and 2d apart")]
    NoClosure,
    /// The motor angles do not determine a finite set of poses, or the reduction cannot tell.
    #[error("the closure is degenerate: {reason}")]
    Degenerate { reason: &'static str },
}

/// The circle Γ_k on which joint D_k closes both of its legs.
#[derive(Clone, Copy, Debug)]
struct BarCircle {
    /// k: 0 for D1, 1 for D2.
    joint: usize,
    centre: DVec3,
    radius: f64,
    /// In-plane unit vector that rises fastest (e·z ≥ 0).
    e: DVec3,
    /// n × e, horizontal.
    f: DVec3,
    /// Half the circle's height range, r·(e·z).
    height_range: f64,
}

impl BarCircle {
    fn point(&self, cos: f64, sin: f64) -> DVec3 {
        self.centre + self.radius * (cos * self.e + sin * self.f)
    }
}

/// P, S and c at one φ.
#[derive(Clone, Copy, Debug)]
struct Parts {
    p: f64,
    s: f64,
    c: f64,
}

/// The closure reduced to φ on Γp.
#[derive(Clone, Copy, Debug)]
struct Reduced {
    /// The circle parametrised by φ (the smaller height range).
    p: BarCircle,
    /// The circle whose angle ψ follows from the height.
    s: BarCircle,
    /// Q_p − Q_s.
    delta: DVec3,
    /// (2d)².
    bar_sq: f64,
}

impl Reduced {
    fn parts(&self, phi: f64) -> Parts {
        let (sin, cos) = phi.sin_cos();
        let v = self.delta + self.p.radius * (cos * self.p.e + sin * self.p.f);
        let c = (self.delta.z + self.p.height_range * cos) / self.s.height_range;
        let rs = self.s.radius;
        Parts {
            p: v.length_squared() + rs * rs - self.bar_sq - 2.0 * rs * c * v.dot(self.s.e),
            s: -2.0 * rs * v.dot(self.s.f),
            c,
        }
    }

    /// R(φ) and the size of its terms (for the rounding bound).
    fn product(&self, phi: f64) -> (f64, f64) {
        let Parts { p, s, c } = self.parts(phi);
        let s2 = s * s;
        (p * p - s2 * (1.0 - c * c), p * p + s2 * (1.0 + c * c))
    }

    /// The pose with D_p at φ and D_s on the branch sin ψ = `sin_psi`.
    fn pose(&self, phi: f64, cos_psi: f64, sin_psi: f64) -> PlatePose {
        let (sin, cos) = phi.sin_cos();
        let dp = self.p.point(cos, sin);
        let ds = self.s.point(cos_psi, sin_psi);
        let (d1, d2) = if self.p.joint == 0 {
            (dp, ds)
        } else {
            (ds, dp)
        };
        let bar = d1 - d2;
        PlatePose::new(0.5 * (d1 + d2), bar.y.atan2(bar.x))
    }
}

/// R(φ) = a₀ + Σ_{k=1..4} (a_k cos kφ + b_k sin kφ).
#[derive(Clone, Copy, Debug)]
struct Trig4 {
    a: [f64; 5],
    b: [f64; 5],
}

impl Trig4 {
    /// The coefficients from samples at φ_j = 2πj/16 (discrete Fourier transform; exact for
    /// degree ≤ 7).
    fn from_samples(samples: &[f64; SAMPLES]) -> Self {
        let mut a = [0.0; 5];
        let mut b = [0.0; 5];
        for (j, &x) in samples.iter().enumerate() {
            let t = TAU * j as f64 / SAMPLES as f64;
            for k in 0..5 {
                let (s, c) = (k as f64 * t).sin_cos();
                a[k] += x * c;
                b[k] += x * s;
            }
        }
        let n = SAMPLES as f64;
        a[0] /= n;
        b[0] = 0.0;
        for k in 1..5 {
            a[k] *= 2.0 / n;
            b[k] *= 2.0 / n;
        }
        Self { a, b }
    }

    /// R, R', R'', R''' at φ.
    fn taylor(&self, phi: f64) -> [f64; 4] {
        let (s1, c1) = phi.sin_cos();
        let mut out = [self.a[0], 0.0, 0.0, 0.0];
        let (mut sk, mut ck) = (s1, c1);
        for k in 1..5 {
            let kf = k as f64;
            let (a, b) = (self.a[k], self.b[k]);
            // a cos kφ + b sin kφ and, over k, its derivative b cos kφ − a sin kφ.
            let v = a * ck + b * sk;
            let w = b * ck - a * sk;
            out[0] += v;
            out[1] += kf * w;
            out[2] -= kf * kf * v;
            out[3] -= kf * kf * kf * w;
            (sk, ck) = (sk * c1 + ck * s1, ck * c1 - sk * s1);
        }
        out
    }

    /// B_j = Σ k^j (|a_k| + |b_k|) ≥ max |R^(j)|.
    fn bound(&self, j: i32) -> f64 {
        let head = if j == 0 { self.a[0].abs() } else { 0.0 };
        head + (1..5)
            .map(|k| (k as f64).powi(j) * (self.a[k].abs() + self.b[k].abs()))
            .sum::<f64>()
    }
}

/// The zeros of R (and tangency candidates), at most [`MAX_CANDIDATES`].
#[derive(Clone, Copy, Debug)]
struct Zeros {
    phi: [f64; MAX_CANDIDATES],
    len: usize,
}

impl Zeros {
    fn push(&mut self, phi: f64) -> Result<(), AssemblyError> {
        let phi = phi.rem_euclid(TAU);
        // The same zero found from both arcs that share an end.
        let near = |q: f64| {
            let d = (q - phi).abs();
            d.min(TAU - d) < 1e-12
        };
        if self.phi[..self.len].iter().any(|&q| near(q)) {
            return Ok(());
        }
        if self.len == MAX_CANDIDATES {
            return Err(AssemblyError::Degenerate {
                reason: "the reduced closure has more zeros than its degree allows",
            });
        }
        self.phi[self.len] = phi;
        self.len += 1;
        Ok(())
    }
}

/// The sweep of §"Finding every zero" over one turn of φ.
#[derive(Debug)]
struct Isolator {
    r: Trig4,
    /// B₀..B₃.
    bounds: [f64; 4],
    /// η₀..η₃.
    noise: [f64; 4],
    zeros: Zeros,
    arcs: usize,
}

impl Isolator {
    fn new(r: Trig4, term_size: f64) -> Self {
        let bounds = [r.bound(0), r.bound(1), r.bound(2), r.bound(3)];
        let eta = NOISE_ULPS * f64::EPSILON * (term_size + bounds[0]);
        Self {
            r,
            bounds,
            noise: [eta, 4.0 * eta, 16.0 * eta, 64.0 * eta],
            zeros: Zeros {
                phi: [0.0; MAX_CANDIDATES],
                len: 0,
            },
            arcs: 0,
        }
    }

    fn run(&mut self) -> Result<(), AssemblyError> {
        let mut stack = [(0.0, 0.0); STACK];
        let width = TAU / INITIAL_ARCS as f64;
        for i in 0..INITIAL_ARCS {
            stack[0] = (i as f64 * width, (i + 1) as f64 * width);
            let mut len = 1;
            while len > 0 {
                len -= 1;
                let (a, b) = stack[len];
                if let Some(mid) = self.arc(a, b)? {
                    if len + 2 > STACK {
                        // Cannot happen: the depth is bounded by MIN_HALF_WIDTH.
                        self.zeros.push(mid)?;
                        continue;
                    }
                    stack[len] = (mid, b);
                    stack[len + 1] = (a, mid);
                    len += 2;
                }
            }
        }
        Ok(())
    }

    /// Classifies one arc; `Some(mid)` asks for its halves.
    fn arc(&mut self, a: f64, b: f64) -> Result<Option<f64>, AssemblyError> {
        self.arcs += 1;
        if self.arcs > MAX_ARCS {
            return Err(AssemblyError::Degenerate {
                reason: "the reduced closure is too flat to separate its zeros",
            });
        }
        let m = 0.5 * (a + b);
        let h = 0.5 * (b - a);
        let t = self.r.taylor(m);
        let [_, _, b2, b3] = self.bounds;
        let [n0, n1, n2, _] = self.noise;
        // 1. No zero.
        if t[0].abs() - t[1].abs() * h - 0.5 * b2 * h * h > n0 {
            return Ok(None);
        }
        // 2. Monotone.
        if t[1].abs() - b2 * h > n1 {
            self.monotone(a, b)?;
            return Ok(None);
        }
        // 3. R' monotone: one critical point at most.
        if t[2].abs() - b3 * h > n2 {
            let (da, db) = (self.r.taylor(a)[1], self.r.taylor(b)[1]);
            if da * db > 0.0 {
                self.monotone(a, b)?;
                return Ok(None);
            }
            let c = refine(&self.r, 1, a, b, da, db);
            let left = self.monotone(a, c)?;
            let right = self.monotone(c, b)?;
            if !left && !right && self.r.taylor(c)[0].abs() <= n0 {
                self.zeros.push(c)?;
            }
            return Ok(None);
        }
        // 4. A triple zero, to rounding: try the centre.
        if h < MIN_HALF_WIDTH {
            self.zeros.push(m)?;
            return Ok(None);
        }
        Ok(Some(m))
    }

    /// The zero of R on [a, b] where R is monotone, if R changes sign there.
    fn monotone(&mut self, a: f64, b: f64) -> Result<bool, AssemblyError> {
        let (fa, fb) = (self.r.taylor(a)[0], self.r.taylor(b)[0]);
        let zero = if fa == 0.0 {
            a
        } else if fb == 0.0 {
            b
        } else if (fa < 0.0) != (fb < 0.0) {
            refine(&self.r, 0, a, b, fa, fb)
        } else {
            return Ok(false);
        };
        self.zeros.push(zero)?;
        Ok(true)
    }
}

/// The zero of R^(j) (j = 0 or 1) on [a, b], given its values of opposite signs at the ends:
/// Newton steps kept inside a shrinking bracket, bisection when they leave it.
fn refine(r: &Trig4, j: usize, a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    // lo: where R^(j) < 0.
    let (mut lo, mut hi) = if fa < 0.0 { (a, b) } else { (b, a) };
    let mut x = 0.5 * (a + b);
    for _ in 0..200 {
        let t = r.taylor(x);
        let (f, df) = (t[j], t[j + 1]);
        if f == 0.0 {
            return x;
        }
        if f < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        if (hi - lo).abs() <= 4.0 * f64::EPSILON * x.abs().max(1.0) {
            break;
        }
        let newton = x - f / df;
        let inside = newton.is_finite() && (newton - lo) * (newton - hi) < 0.0;
        let next = if inside { newton } else { 0.5 * (lo + hi) };
        if inside && (next - x).abs() <= 2.0 * f64::EPSILON * x.abs().max(1.0) {
            return next;
        }
        x = next;
    }
    x
}

impl Robot {
    /// Every plate pose that closes the four legs for motor angles θ (eq. 1), sorted by z, each
    /// with its closure error, det A and side of the parallel singularity, and which one the
    /// robot reaches continuously from home. See the module documentation for the method and
    /// the assumptions under which the list is complete.
    pub fn assembly_modes(&self, theta: DVec4) -> Result<AssemblyModes, AssemblyError> {
        if !theta.is_finite() {
            return Err(AssemblyError::NonFinite);
        }
        let g = &self.params().geometry;
        let m = g.rod_length_m;
        let d = g.joint_offset_m;
        if d <= DEGENERATE_REL * m {
            return Err(AssemblyError::Degenerate {
                reason: "the central bar has no length, so α is not determined",
            });
        }
        let elbows = self.elbows(theta);
        let circles = [self.bar_circle(0, &elbows)?, self.bar_circle(1, &elbows)?];
        let (p, s) = if circles[0].height_range <= circles[1].height_range {
            (circles[0], circles[1])
        } else {
            (circles[1], circles[0])
        };
        let delta = p.centre - s.centre;
        if s.height_range <= DEGENERATE_REL * m {
            // Both circles horizontal.
            return Err(if delta.z.abs() > DEGENERATE_REL * m {
                AssemblyError::NoClosure
            } else {
                AssemblyError::Degenerate {
                    reason: "both lateral bars close on horizontal circles at one height",
                }
            });
        }
        let reduced = Reduced {
            p,
            s,
            delta,
            bar_sq: 4.0 * d * d,
        };
        let mut samples = [0.0; SAMPLES];
        let mut term_size: f64 = 0.0;
        for (j, x) in samples.iter_mut().enumerate() {
            let (value, size) = reduced.product(TAU * j as f64 / SAMPLES as f64);
            *x = value;
            term_size = term_size.max(size);
        }
        let mut isolator = Isolator::new(Trig4::from_samples(&samples), term_size);
        if isolator.bounds[0] <= isolator.noise[0] {
            return Err(AssemblyError::Degenerate {
                reason: "every pose along a whole arc closes the legs",
            });
        }
        isolator.run()?;
        let zeros = isolator.zeros;

        let mut modes = [AssemblyMode {
            pose: PlatePose::default(),
            closure_error_m: 0.0,
            det_a: 0.0,
            parallel_ratio: 0.0,
            near_parallel_singularity: false,
            side: AssemblySide::OtherAssemblyMode,
        }; MAX_ASSEMBLY_MODES];
        let mut len = 0;
        for &phi in &zeros.phi[..zeros.len] {
            for guess in candidates(&reduced, phi, d).into_iter().flatten() {
                let Some(cfg) = self.polish(theta, &guess) else {
                    continue;
                };
                let duplicate = modes[..len]
                    .iter()
                    .any(|q| same_pose(&q.pose, &cfg.pose, SAME_SOLUTION));
                // More than eight distinct solutions contradict the degree bound: rounding.
                if duplicate || len == MAX_ASSEMBLY_MODES {
                    continue;
                }
                modes[len] = AssemblyMode {
                    pose: cfg.pose,
                    closure_error_m: cfg.closure_errors_m().abs().max_element(),
                    det_a: cfg.a.determinant(),
                    parallel_ratio: cfg.parallel_ratio(),
                    near_parallel_singularity: matches!(
                        cfg.check_well_conditioned(),
                        Err(SingularityError::Parallel { .. })
                    ),
                    side: AssemblySide::OtherAssemblyMode,
                };
                len += 1;
            }
        }
        if len == 0 {
            return Err(AssemblyError::NoClosure);
        }
        let found = &mut modes[..len];
        found.sort_unstable_by(|a, b| {
            (a.pose.position.z)
                .total_cmp(&b.pose.position.z)
                .then(a.pose.alpha_rad.total_cmp(&b.pose.alpha_rad))
        });
        let working = self
            .forward_kinematics_cold(theta, &FkSettings::default())
            .ok()
            .and_then(|w| {
                found
                    .iter()
                    .position(|q| same_pose(&q.pose, &w, SAME_AS_WORKING))
            });
        let home = g.home;
        let det_home = self
            .inverse_kinematics(&home, WorkingMode::ELBOW_OUT)
            .ok()
            .map(|t| self.configuration(t, &home).a.determinant());
        for (i, q) in found.iter_mut().enumerate() {
            q.side = if Some(i) == working {
                AssemblySide::Home
            } else {
                match det_home {
                    Some(h) if h.signum() != q.det_a.signum() => {
                        AssemblySide::AcrossParallelSingularity
                    }
                    _ => AssemblySide::OtherAssemblyMode,
                }
            };
        }
        Ok(AssemblyModes {
            modes,
            len,
            working,
        })
    }

    /// Γ_k: where joint D_k closes both of its legs (|D_k − (B_i − a_i)| = M for each).
    fn bar_circle(&self, joint: usize, elbows: &[DVec3; 4]) -> Result<BarCircle, AssemblyError> {
        let legs = self.legs();
        let mut pair = [0; 2];
        let mut count = 0;
        for (i, leg) in legs.iter().enumerate() {
            if leg.joint == joint {
                if count < 2 {
                    pair[count] = i;
                }
                count += 1;
            }
        }
        if count != 2 {
            return Err(AssemblyError::Degenerate {
                reason: "a lateral bar does not hang on exactly two legs",
            });
        }
        let m = self.params().geometry.rod_length_m;
        let [a, b] = pair;
        let pa = elbows[a] - legs[a].attachment_from_joint;
        let pb = elbows[b] - legs[b].attachment_from_joint;
        let axis = pb - pa;
        let half = 0.5 * axis.length();
        if half > m {
            return Err(AssemblyError::BarOutOfReach {
                bar: joint + 1,
                legs: [a + 1, b + 1],
                short_m: half - m,
            });
        }
        if half <= DEGENERATE_REL * m {
            return Err(AssemblyError::Degenerate {
                reason: "the rod spheres of a lateral bar coincide",
            });
        }
        let n = axis / (2.0 * half);
        let radius = ((m - half) * (m + half)).sqrt();
        let rise = n.x.hypot(n.y);
        let e = if rise > 0.0 {
            // z − n_z n, normalised: its length is `rise`.
            DVec3::new(-n.z * n.x / rise, -n.z * n.y / rise, rise)
        } else {
            DVec3::X
        };
        Ok(BarCircle {
            joint,
            centre: 0.5 * (pa + pb),
            radius,
            e,
            f: n.cross(e),
            height_range: radius * e.z,
        })
    }

    /// Newton–Raphson on the full closure from a candidate; the configuration when it closes to
    /// [`ACCEPT_CLOSURE_M`] without leaving the candidate.
    fn polish(&self, theta: DVec4, guess: &PlatePose) -> Option<Configuration> {
        let settings = FkSettings::default();
        let pose = match self.forward_configuration(theta, guess, &settings) {
            Ok(cfg) => cfg.pose,
            Err(_) => *guess,
        };
        let pose = PlatePose::new(pose.position, wrap_angle(pose.alpha_rad));
        if !same_pose(&pose, guess, POLISH_MOVE) {
            return None;
        }
        let cfg = self.configuration(theta, &pose);
        let closure = cfg.closure_errors_m().abs().max_element();
        (closure <= ACCEPT_CLOSURE_M).then_some(cfg)
    }
}

/// The poses at a zero φ of R: the branch that closes, and the other one when it closes too.
fn candidates(reduced: &Reduced, phi: f64, d: f64) -> [Option<PlatePose>; 2] {
    let Parts { p, s, c } = reduced.parts(phi);
    // |c| > 1: no real ψ (a zero of R with P = S = 0 off the admissible arc).
    if c.is_nan() || c.abs() > 1.0 + 1e-9 {
        return [None, None];
    }
    let c = c.clamp(-1.0, 1.0);
    let sin = ((1.0 - c) * (1.0 + c)).sqrt();
    // g = |D_p − D_s|² − 4d² ≈ 4d·(|D_p − D_s| − 2d).
    let gap = |sign: f64| (p + sign * s * sin).abs() / (4.0 * d);
    let (best, other) = if gap(1.0) <= gap(-1.0) {
        (1.0, -1.0)
    } else {
        (-1.0, 1.0)
    };
    let pose = |sign: f64| reduced.pose(phi, c, sign * sin);
    [
        (gap(best) <= CANDIDATE_GAP_M).then(|| pose(best)),
        (gap(other) <= SECOND_BRANCH_GAP_M).then(|| pose(other)),
    ]
}

/// Same position to `tol` (m) and α to `tol` (rad) modulo 2π.
fn same_pose(a: &PlatePose, b: &PlatePose, tol: f64) -> bool {
    (a.position - b.position).length() < tol && wrap_angle(a.alpha_rad - b.alpha_rad).abs() < tol
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    fn reduced_at(theta: DVec4) -> (Robot, Reduced) {
        let robot = Robot::new(Params::default()).unwrap();
        let elbows = robot.elbows(theta);
        let c = [
            robot.bar_circle(0, &elbows).unwrap(),
            robot.bar_circle(1, &elbows).unwrap(),
        ];
        let (p, s) = if c[0].height_range <= c[1].height_range {
            (c[0], c[1])
        } else {
            (c[1], c[0])
        };
        let d = robot.params().geometry.joint_offset_m;
        let reduced = Reduced {
            p,
            s,
            delta: p.centre - s.centre,
            bar_sq: 4.0 * d * d,
        };
        (robot, reduced)
    }

    /// The claim the completeness rests on: R is a trigonometric polynomial of degree 4, so its
    /// 16-sample Fourier series reproduces it everywhere (a degree-5 or higher term would alias
    /// and show here as a mismatch between samples).
    #[test]
    fn the_reduced_closure_is_a_trigonometric_polynomial_of_degree_four() {
        for theta in [
            DVec4::new(0.6, 0.2, -0.3, 1.1),
            DVec4::splat(0.63),
            DVec4::new(1.4, -0.6, 0.1, 0.9),
        ] {
            let (_, reduced) = reduced_at(theta);
            let mut samples = [0.0; SAMPLES];
            let mut size: f64 = 0.0;
            for (j, x) in samples.iter_mut().enumerate() {
                let (v, s) = reduced.product(TAU * j as f64 / SAMPLES as f64);
                *x = v;
                size = size.max(s);
            }
            let r = Trig4::from_samples(&samples);
            for i in 0..200 {
                let phi = 0.0314 * i as f64 + 0.001;
                let direct = reduced.product(phi).0;
                let series = r.taylor(phi)[0];
                assert!(
                    (direct - series).abs() < 1e-13 * size,
                    "θ = {theta}, φ = {phi}: {direct} vs {series}"
                );
            }
        }
    }

    /// The Taylor values R', R'', R''' agree with central differences of R.
    #[test]
    fn trig_derivatives_match_differences() {
        let (_, reduced) = reduced_at(DVec4::new(0.6, 0.2, -0.3, 1.1));
        let mut samples = [0.0; SAMPLES];
        for (j, x) in samples.iter_mut().enumerate() {
            *x = reduced.product(TAU * j as f64 / SAMPLES as f64).0;
        }
        let r = Trig4::from_samples(&samples);
        let h = 1e-4;
        for phi in [0.3, 2.0, 4.4] {
            let t = r.taylor(phi);
            let (tm, tp) = (r.taylor(phi - h), r.taylor(phi + h));
            for j in 0..3 {
                let diff = (tp[j] - tm[j]) / (2.0 * h);
                assert!(
                    (diff - t[j + 1]).abs() < 1e-6 * r.bound(j as i32 + 1),
                    "φ = {phi}, j = {j}"
                );
            }
        }
    }
}
