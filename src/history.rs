//! Bounded time series for the live plots: one contiguous buffer per series, so plots can
//! borrow their points instead of copying them every frame.

use egui_plot::PlotPoint;
use h4_core::StepRecord;

use crate::run_library::{four_digits, RunSignals};

/// Index of the item nearest in time to `t` (items in time order; the earlier on a tie, the
/// first when `t` is not a number), if there are any.
pub(crate) fn nearest_index<T>(items: &[T], t: f64, time: impl Fn(&T) -> f64) -> Option<usize> {
    let after = items.partition_point(|item| time(item) < t);
    [after.checked_sub(1), Some(after)]
        .into_iter()
        .flatten()
        .filter(|&k| k < items.len())
        .min_by(|&a, &b| {
            (time(&items[a]) - t)
                .abs()
                .total_cmp(&(time(&items[b]) - t).abs())
        })
}

/// Motors, plate axes.
pub const MOTORS: usize = 4;
pub const AXES: usize = 3;

/// Samples apart that [`Series::coincides_with`] compares (8 ms at the plots' 2 ms record).
const COINCIDENCE_STRIDE: usize = 4;

/// A series bounded by length; trimmed in chunks so pushing stays O(1) amortised.
#[derive(Clone, Debug, Default)]
pub struct Series {
    points: Vec<PlotPoint>,
}

impl Series {
    fn push(&mut self, x: f64, y: f64, max_len: usize) {
        self.points.push(PlotPoint::new(x, y));
        if self.points.len() > 2 * max_len {
            let excess = self.points.len() - max_len;
            self.points.drain(..excess);
        }
    }

    /// Points with x ≥ `from_x` (the series is sorted in x).
    pub fn since(&self, from_x: f64) -> &[PlotPoint] {
        let start = self.points.partition_point(|p| p.x < from_x);
        &self.points[start..]
    }

    /// Whether this series and `other`, recorded at the same instants, draw as one curve from
    /// `from_x` on: within 0.1 % of their largest magnitude, and not both zero (a symmetric
    /// cycle moves some legs alike, and one curve then hides the other). Every
    /// [`COINCIDENCE_STRIDE`]th sample is compared: it runs every frame, for every pair.
    pub fn coincides_with(&self, other: &Series, from_x: f64) -> bool {
        let (a, b) = (self.since(from_x), other.since(from_x));
        if a.len() != b.len() || a.is_empty() {
            return false;
        }
        let (mut largest, mut apart) = (0.0_f64, 0.0_f64);
        for (p, q) in a.iter().zip(b).step_by(COINCIDENCE_STRIDE) {
            largest = largest.max(p.y.abs()).max(q.y.abs());
            apart = apart.max((p.y - q.y).abs());
        }
        largest > 0.0 && apart <= 1e-3 * largest
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// The value of the point nearest `x` (0 when empty).
    fn nearest(&self, x: f64) -> f64 {
        nearest_index(&self.points, x, |p| p.x).map_or(0.0, |k| self.points[k].y)
    }

    /// The points in [from_x, to_x] reduced to at most two per column of `columns` equal
    /// columns: the lowest and highest of each, in time order. A line through them looks the
    /// same at that width as one through every point, and its cost no longer grows with the
    /// window or the history.
    pub fn decimated(&self, from_x: f64, to_x: f64, columns: usize) -> Vec<PlotPoint> {
        let points = self.since(from_x);
        let columns = columns.max(1);
        if points.len() <= 2 * columns || to_x <= from_x {
            return points.to_vec();
        }
        let width = (to_x - from_x) / columns as f64;
        let mut out = Vec::with_capacity(2 * columns + 2);
        let mut column = ColumnExtremes::starting_at(points[0], from_x, width);
        for &point in &points[1..] {
            if point.x < column.edge {
                column.add(point);
            } else {
                column.push_into(&mut out);
                column = ColumnExtremes::starting_at(point, from_x, width);
            }
        }
        column.push_into(&mut out);
        out
    }
}

/// The lowest and highest point of one column of [`Series::decimated`] so far (the first of
/// equal lows, the last of equal highs), in one pass over the column's points.
struct ColumnExtremes {
    lowest: PlotPoint,
    highest: PlotPoint,
    /// Where the next column starts (x).
    edge: f64,
}

impl ColumnExtremes {
    /// The column of `first`, among columns of `width` from `from_x`.
    fn starting_at(first: PlotPoint, from_x: f64, width: f64) -> Self {
        let k = ((first.x - from_x) / width).floor();
        Self {
            lowest: first,
            highest: first,
            edge: from_x + (k + 1.0) * width,
        }
    }

    fn add(&mut self, point: PlotPoint) {
        if point.y.total_cmp(&self.lowest.y).is_lt() {
            self.lowest = point;
        }
        if point.y.total_cmp(&self.highest.y).is_ge() {
            self.highest = point;
        }
    }

    /// The two extremes in time order (one when they are the same point).
    fn push_into(&self, out: &mut Vec<PlotPoint>) {
        let (lo, hi) = (self.lowest, self.highest);
        let (first, second) = if lo.x <= hi.x { (lo, hi) } else { (hi, lo) };
        out.push(first);
        if second.x != first.x {
            out.push(second);
        }
    }
}

/// The largest magnified error the x–z path plot draws (mm): beyond it the magnified path spans
/// metres and the desired one (305 × 25 mm for the Adept cycle) shrinks to a dot.
pub const PATH_MAGNIFIED_ERROR_MAX_MM: f64 = 50.0;

/// The magnification the x–z path plot draws with: the largest of
/// [`PATH_ERROR_SCALES`](crate::settings::PATH_ERROR_SCALES) up to `requested` that keeps
/// an error of `max_error_mm` within [`PATH_MAGNIFIED_ERROR_MAX_MM`] (1 at least).
pub fn readable_path_scale(requested: u16, max_error_mm: f64) -> u16 {
    crate::settings::PATH_ERROR_SCALES
        .into_iter()
        .filter(|&k| k <= requested)
        .filter(|&k| k == 1 || f64::from(k) * max_error_mm <= PATH_MAGNIFIED_ERROR_MAX_MM)
        .max()
        .unwrap_or(1)
}

/// The plate's path in the x–z plane (the paper's panel d): desired points and the error,
/// in mm, with their times; bounded like [`Series`].
#[derive(Clone, Debug, Default)]
pub struct PathTrace {
    t_s: Vec<f64>,
    desired_mm: Vec<PlotPoint>,
    /// Desired minus actual (x, z).
    error_mm: Vec<[f64; 2]>,
}

impl PathTrace {
    fn push(&mut self, t_s: f64, desired_mm: [f64; 2], error_mm: [f64; 2], max_len: usize) {
        self.t_s.push(t_s);
        self.desired_mm
            .push(PlotPoint::new(desired_mm[0], desired_mm[1]));
        self.error_mm.push(error_mm);
        if self.t_s.len() > 2 * max_len {
            let excess = self.t_s.len() - max_len;
            self.t_s.drain(..excess);
            self.desired_mm.drain(..excess);
            self.error_mm.drain(..excess);
        }
    }

    /// The desired path and the actual one with its error magnified `scale` times
    /// (desired − scale·error), over [`from_t_s`, `to_t_s`], thinned to at most `max_points`
    /// each.
    pub fn between(
        &self,
        from_t_s: f64,
        to_t_s: f64,
        scale: f64,
        max_points: usize,
    ) -> (Vec<PlotPoint>, Vec<PlotPoint>) {
        let window = self.window(from_t_s, to_t_s);
        let (start, end) = (window.start, window.end);
        let stride = (end - start).div_ceil(max_points.max(1)).max(1);
        let picked = (start..end).step_by(stride);
        let desired: Vec<PlotPoint> = picked.clone().map(|k| self.desired_mm[k]).collect();
        let actual = picked.map(|k| self.magnified(k, scale)).collect();
        (desired, actual)
    }

    /// The samples within [`from_t_s`, `to_t_s`].
    fn window(&self, from_t_s: f64, to_t_s: f64) -> core::ops::Range<usize> {
        let start = self.t_s.partition_point(|t| *t < from_t_s);
        start..self.t_s.partition_point(|t| *t <= to_t_s).max(start)
    }

    fn magnified(&self, k: usize, scale: f64) -> PlotPoint {
        let (d, e) = (self.desired_mm[k], self.error_mm[k]);
        PlotPoint::new(d.x - scale * e[0], d.y - scale * e[1])
    }

    /// The desired point (x, z, mm) of the sample nearest `t_s` (0 when empty).
    fn desired_at(&self, t_s: f64) -> [f64; 2] {
        self.nearest(t_s)
            .map_or([0.0; 2], |k| [self.desired_mm[k].x, self.desired_mm[k].y])
    }

    /// Index of the sample nearest `t_s`.
    fn nearest(&self, t_s: f64) -> Option<usize> {
        nearest_index(&self.t_s, t_s, |t| *t)
    }

    /// The largest tracking error in x or z (mm) over [`from_t_s`, `to_t_s`] (0 when empty).
    pub fn max_error_mm(&self, from_t_s: f64, to_t_s: f64) -> f64 {
        self.error_mm[self.window(from_t_s, to_t_s)]
            .iter()
            .flat_map(|e| e.map(f64::abs))
            .fold(0.0, f64::max)
    }

    /// The desired and magnified actual points of the sample nearest `t_s`.
    pub fn at(&self, t_s: f64, scale: f64) -> Option<(PlotPoint, PlotPoint)> {
        let k = self.nearest(t_s)?;
        Some((self.desired_mm[k], self.magnified(k, scale)))
    }
}

/// Plot data of one run, in display units: mrad, mm, N·m, rad/s; x is simulated time (s).
#[derive(Clone, Debug)]
pub struct History {
    pub joint_error_mrad: [Series; MOTORS],
    pub plate_error_mm: [Series; AXES],
    pub torque_nm: [Series; MOTORS],
    pub speed_rad_s: [Series; MOTORS],
    pub path: PathTrace,
    /// Simulated time between kept samples (s).
    sample_period_s: f64,
    last_t_s: f64,
    max_len: usize,
}

impl History {
    /// Keeps a sample every `sample_period_s`, at most `max_age_s` worth of them.
    pub fn new(sample_period_s: f64, max_age_s: f64) -> Self {
        let max_len = (max_age_s / sample_period_s).ceil().max(16.0) as usize;
        Self {
            joint_error_mrad: Default::default(),
            plate_error_mm: Default::default(),
            torque_nm: Default::default(),
            speed_rad_s: Default::default(),
            path: PathTrace::default(),
            sample_period_s,
            last_t_s: f64::NEG_INFINITY,
            max_len,
        }
    }

    /// Adds a step if a sample period has passed since the last kept one. Non-finite values
    /// are not kept (plots never show NaN).
    pub fn record(&mut self, r: &StepRecord) {
        if r.t_s < self.last_t_s + self.sample_period_s * 0.999 {
            return;
        }
        let e = r.joint_error();
        let p = r.plate_error();
        if !(e.is_finite() && p.is_finite() && r.torque.is_finite() && r.theta_dot.is_finite()) {
            return;
        }
        self.last_t_s = r.t_s;
        let (t, n) = (r.t_s, self.max_len);
        for i in 0..MOTORS {
            self.joint_error_mrad[i].push(t, e[i] * 1e3, n);
            self.torque_nm[i].push(t, r.torque[i], n);
            self.speed_rad_s[i].push(t, r.theta_dot[i], n);
        }
        for i in 0..AXES {
            self.plate_error_mm[i].push(t, p[i] * 1e3, n);
        }
        let d = r.pose_d.position * 1e3;
        self.path.push(t, [d.x, d.z], [p.x * 1e3, p.z * 1e3], n);
    }

    /// Samples held per series.
    pub fn len(&self) -> usize {
        self.joint_error_mrad[0].len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Time of the newest sample, if any.
    pub fn latest_t_s(&self) -> Option<f64> {
        self.last_t_s.is_finite().then_some(self.last_t_s)
    }

    /// Every series over [from, to] (s), `n` samples each at the middle of `n` equal parts
    /// (the nearest kept sample to each), as a run library entry keeps them. None when the
    /// history does not cover the span.
    pub fn resampled(&self, (from, to): (f64, f64), n: usize) -> Option<RunSignals> {
        let first = self.joint_error_mrad[0].points.first()?.x;
        let span_ok = to > from && first <= from + self.sample_period_s && n > 0;
        if !span_ok || self.last_t_s < to - self.sample_period_s {
            return None;
        }
        let series = self
            .joint_error_mrad
            .iter()
            .chain(&self.plate_error_mm)
            .chain(&self.torque_nm)
            .chain(&self.speed_rad_s);
        let dt = (to - from) / n as f64;
        let at = |k: usize| from + (k as f64 + 0.5) * dt;
        let mut values: Vec<Vec<f32>> = series
            .map(|s| (0..n).map(|k| four_digits(s.nearest(at(k)))).collect())
            .collect();
        for axis in 0..2 {
            values.push(
                (0..n)
                    .map(|k| four_digits(self.path.desired_at(at(k))[axis]))
                    .collect(),
            );
        }
        Some(RunSignals {
            cycle_s: to - from,
            values,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Equal curves coincide, a 1 % difference does not, nor do two zero curves (nothing to
    /// hide) or series of different lengths; only the window counts.
    #[test]
    fn curves_that_draw_as_one_are_found() {
        let series = |f: &dyn Fn(f64) -> f64| {
            let mut s = Series::default();
            for k in 0..100 {
                let x = f64::from(k) * 0.01;
                s.push(x, f(x), 1000);
            }
            s
        };
        let sine = series(&|x| x.sin());
        assert!(sine.coincides_with(&series(&|x| x.sin()), 0.0));
        assert!(!sine.coincides_with(&series(&|x| 1.01 * x.sin()), 0.0));
        assert!(!series(&|_| 0.0).coincides_with(&series(&|_| 0.0), 0.0));
        let mut shorter = series(&|x| x.sin());
        shorter.points.pop();
        assert!(!sine.coincides_with(&shorter, 0.0));
        let late = series(&|x| if x < 0.5 { 0.0 } else { x.sin() });
        assert!(late.coincides_with(&sine, 0.5));
        assert!(!late.coincides_with(&sine, 0.0));
    }

    /// The decimation as first written, column by column (a binary search for each column's
    /// end, then its lowest and highest point): the one-pass version must give the same points.
    fn decimated_by_columns(s: &Series, from_x: f64, to_x: f64, columns: usize) -> Vec<PlotPoint> {
        let points = s.since(from_x);
        if points.len() <= 2 * columns || to_x <= from_x {
            return points.to_vec();
        }
        let width = (to_x - from_x) / columns as f64;
        let mut out = Vec::new();
        let mut start = 0;
        while start < points.len() {
            let k = ((points[start].x - from_x) / width).floor();
            let edge = from_x + (k + 1.0) * width;
            let len = points[start..].partition_point(|p| p.x < edge).max(1);
            let chunk = &points[start..start + len];
            let lo = chunk.iter().min_by(|a, b| a.y.total_cmp(&b.y)).unwrap();
            let hi = chunk.iter().max_by(|a, b| a.y.total_cmp(&b.y)).unwrap();
            let (first, second) = if lo.x <= hi.x { (lo, hi) } else { (hi, lo) };
            out.push(*first);
            if second.x != first.x {
                out.push(*second);
            }
            start += len;
        }
        out
    }

    /// Noisy, stepped and flat stretches (ties for the extremes), over windows that start
    /// between samples and columns that split samples unevenly.
    #[test]
    fn one_pass_decimation_is_the_column_by_column_one() {
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut s = Series::default();
        for k in 0..5000 {
            let t = f64::from(k) * 2e-3;
            let y = match k / 1000 {
                0 => next() - 0.5,
                1 => (next() * 4.0).floor(),
                2 => 0.25,
                _ => (t * 7.0).sin() + 0.01 * next(),
            };
            s.push(t, y, 10_000);
        }
        for (from, to, columns) in [
            (0.0, 10.0, 600),
            (0.0013, 10.0, 337),
            (3.1, 9.7, 1000),
            (7.5, 10.0, 97),
        ] {
            let one_pass = s.decimated(from, to, columns);
            assert!(
                one_pass.len() < s.since(from).len(),
                "{from} {columns}: not decimated"
            );
            assert_eq!(
                one_pass,
                decimated_by_columns(&s, from, to, columns),
                "{from} {to} {columns}"
            );
        }
    }

    #[test]
    fn decimation_keeps_each_columns_extremes() {
        let mut s = Series::default();
        // A 50 Hz sine over 2 s at 1 ms: 2000 points, 100 periods.
        for k in 0..2000 {
            let t = f64::from(k) * 1e-3;
            s.push(t, (t * 50.0 * std::f64::consts::TAU).sin(), 10_000);
        }
        let d = s.decimated(0.0, 2.0, 250);
        assert!(d.len() <= 500, "{}", d.len());
        assert!(d.windows(2).all(|w| w[0].x < w[1].x), "in time order");
        // The envelope survives: the peaks are still there.
        let max = d.iter().map(|p| p.y).fold(f64::MIN, f64::max);
        let min = d.iter().map(|p| p.y).fold(f64::MAX, f64::min);
        assert!(max > 0.99 && min < -0.99, "{min} {max}");
        // Few points are passed through untouched.
        assert_eq!(s.decimated(0.0, 2.0, 5000).len(), 2000);
    }

    #[test]
    fn path_magnifies_the_error_about_the_desired_path() {
        let mut path = PathTrace::default();
        for k in 0..100 {
            let t = f64::from(k);
            path.push(t, [t, -520.0], [0.01, -0.02], 1000);
        }
        let (desired, actual) = path.between(50.0, f64::INFINITY, 100.0, 1000);
        assert_eq!(desired.len(), 50);
        assert_eq!(desired[0].x, 50.0);
        assert!((actual[0].x - 49.0).abs() < 1e-12, "{:?}", actual[0]);
        assert!((actual[0].y - (-518.0)).abs() < 1e-12, "{:?}", actual[0]);
        // Thinned to the points asked for, still spanning the window.
        let (thin, _) = path.between(0.0, f64::INFINITY, 1.0, 10);
        assert!(thin.len() <= 10, "{}", thin.len());
        assert!(thin.last().is_some_and(|p| p.x >= 90.0));
        // A window ending early stops there; the cursor's sample is the nearest one.
        let (early, _) = path.between(10.0, 20.0, 1.0, 1000);
        assert_eq!((early.len(), early.last().map(|p| p.x)), (11, Some(20.0)));
        let (d, a) = path.at(30.4, 100.0).unwrap();
        assert_eq!(d.x, 30.0);
        assert!((a.y - (-518.0)).abs() < 1e-12, "{a:?}");
        assert!(PathTrace::default().at(1.0, 1.0).is_none());
    }

    /// A large error is drawn less magnified, so the path stays readable; the window decides.
    #[test]
    fn a_large_error_is_magnified_less() {
        let mut path = PathTrace::default();
        for (k, error_mm) in [0.3, 0.3, 4.0, 0.3].into_iter().enumerate() {
            path.push(k as f64, [0.0, -520.0], [0.0, -error_mm], 1000);
        }
        assert_eq!(path.max_error_mm(0.0, 1.0), 0.3);
        assert_eq!(path.max_error_mm(0.0, 3.0), 4.0);
        assert_eq!(path.max_error_mm(5.0, 9.0), 0.0);
        for (requested, error_mm, drawn) in [
            (100, 0.3, 100),
            (100, 4.0, 10),
            (1000, 0.04, 1000),
            (1000, 0.3, 100),
            (10, 0.3, 10),
            (100, 40.0, 1),
            (100, 400.0, 1),
            (1, 0.0, 1),
        ] {
            assert_eq!(
                readable_path_scale(requested, error_mm),
                drawn,
                "×{requested} of {error_mm} mm"
            );
        }
    }

    #[test]
    fn series_stays_bounded_and_sorted() {
        let mut s = Series::default();
        for k in 0..10_000 {
            s.push(f64::from(k), 0.0, 100);
        }
        assert!(s.len() <= 200);
        assert_eq!(s.since(9_950.0).len(), 50);
    }

    /// A run's cycle resampled as the run library keeps it: every signal, the desired path
    /// from S (x = −150 mm) to E (+150 mm), and the x–z path rebuilt from it.
    #[test]
    fn a_cycle_resamples_into_the_librarys_signals() {
        use crate::run_library::{SignalGroup, SIGNALS, SIGNAL_SAMPLES};
        let mut history = History::new(0.002, 30.0);
        let cycle = h4_core::AdeptCycle::new(0.84).unwrap();
        h4_core::run_cycle(
            h4_core::Params::default(),
            h4_core::SimConfig::default(),
            cycle,
            |r| history.record(r),
        )
        .unwrap();
        assert!(
            history.resampled((0.0, 0.9), 10).is_none(),
            "past the history"
        );
        let s = history.resampled((0.0, 0.84), SIGNAL_SAMPLES).unwrap();
        assert_eq!(s.values.len(), SIGNALS);
        assert!(s.values.iter().all(|v| v.len() == SIGNAL_SAMPLES));
        let dx = &s.values[SignalGroup::DesiredPathXz.range().start];
        let (lo, hi) = dx
            .iter()
            .fold((f32::MAX, f32::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
        assert!(
            (lo + 150.0).abs() < 0.5 && (hi - 150.0).abs() < 0.5,
            "{lo} {hi}"
        );
        // Sample 100 sits at 0.423 s: the joint error there is the history's nearest one.
        let t = 0.84 * 100.5 / SIGNAL_SAMPLES as f64;
        let e1 = four_digits(history.joint_error_mrad[0].nearest(t));
        assert_eq!(s.values[0][100], e1);
        // Unmagnified, the rebuilt path is the actual one: desired minus the plate error.
        let path = s.path_xz(1.0);
        let ex = s.values[4][100];
        assert!((path[100][0] - (f64::from(dx[100]) - f64::from(ex))).abs() < 1e-9);
        // Its largest error is the live path's over the cycle, to the resampling.
        let (kept, live) = (s.max_path_error_mm(), history.path.max_error_mm(0.0, 0.84));
        assert!(
            live > 0.0 && kept <= live * 1.001 && kept >= live * 0.95,
            "{kept} {live}"
        );
    }
}
