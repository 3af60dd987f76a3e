//! A gain map: the current scenario's Adept cycle over a grid of two gains (Kp × Kd by default;
//! any two of Kp, Kd, Kv, ΔT), its max motor error and peak torque per cell, runs that halt
//! marked unstable. Computed a slice at a time within a frame's budget
//! ([`h4_core::CycleRun`]), so the UI never freezes; cancelled at any time.

use h4_core::{CycleRun, Gains, Metrics, ReachCache};

use crate::settings::Settings;

/// Cells per side offered.
pub const GRID_SIZES: [usize; 4] = [6, 10, 14, 20];

/// A gain on one axis of the map.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum GainAxis {
    Kp,
    Kd,
    Kv,
    SamplePeriod,
}

impl GainAxis {
    pub const ALL: [Self; 4] = [Self::Kp, Self::Kd, Self::Kv, Self::SamplePeriod];

    /// The axis label, with its unit.
    pub fn label(self) -> &'static str {
        match self {
            Self::Kp => "Kp (1/s)",
            Self::Kd => "Kd",
            Self::Kv => "Kv (N·m·s/rad)",
            Self::SamplePeriod => "ΔT (ms)",
        }
    }

    /// The value in display units (ΔT in ms).
    pub fn get(self, g: &Gains) -> f64 {
        match self {
            Self::Kp => g.kp_per_s,
            Self::Kd => g.kd,
            Self::Kv => g.kv_nm_per_rad_s,
            Self::SamplePeriod => g.sample_period_s * 1e3,
        }
    }

    /// `g` with this gain set to `value` (display units).
    pub fn set(self, g: Gains, value: f64) -> Gains {
        match self {
            Self::Kp => Gains {
                kp_per_s: value,
                ..g
            },
            Self::Kd => Gains { kd: value, ..g },
            Self::Kv => Gains {
                kv_nm_per_rad_s: value,
                ..g
            },
            Self::SamplePeriod => Gains {
                sample_period_s: value * 1e-3,
                ..g
            },
        }
    }

    /// The accepted values, in display units (the core's ranges).
    pub fn range(self) -> core::ops::RangeInclusive<f64> {
        let ms = |r: &core::ops::RangeInclusive<f64>| r.start() * 1e3..=r.end() * 1e3;
        match self {
            Self::Kp => Gains::KP_RANGE_PER_S,
            Self::Kd => Gains::KD_RANGE,
            Self::Kv => Gains::KV_RANGE_NM_PER_RAD_S,
            Self::SamplePeriod => ms(&Gains::SAMPLE_PERIOD_RANGE_S),
        }
    }

    /// Where a map of this gain starts and ends by default: around the paper's value.
    pub fn default_span(self) -> (f64, f64) {
        match self {
            Self::Kp => (10.0, 400.0),
            Self::Kd => (0.0, 10.0),
            Self::Kv => (2.0, 40.0),
            Self::SamplePeriod => (0.5, 5.0),
        }
    }
}

/// What a map covers: two gains, their spans, the grid's size.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct MapSpec {
    pub x: GainAxis,
    pub x_span: (f64, f64),
    pub y: GainAxis,
    pub y_span: (f64, f64),
    /// Cells per side, one of [`GRID_SIZES`].
    pub size: usize,
}

impl Default for MapSpec {
    fn default() -> Self {
        Self {
            x: GainAxis::Kp,
            x_span: GainAxis::Kp.default_span(),
            y: GainAxis::Kd,
            y_span: GainAxis::Kd.default_span(),
            size: 10,
        }
    }
}

impl MapSpec {
    /// Within the bounds: a grid size offered, two different gains, spans inside their ranges
    /// (ordered, finite).
    #[must_use]
    pub fn sanitized(mut self) -> Self {
        if !GRID_SIZES.contains(&self.size) {
            self.size = Self::default().size;
        }
        if self.x == self.y {
            self.y = GainAxis::ALL
                .into_iter()
                .find(|a| *a != self.x)
                .unwrap_or(GainAxis::Kd);
        }
        let fix = |axis: GainAxis, (a, b): (f64, f64)| {
            let r = axis.range();
            let clamp = |v: f64, d: f64| {
                if v.is_finite() {
                    v.clamp(*r.start(), *r.end())
                } else {
                    d
                }
            };
            let (da, db) = axis.default_span();
            let (a, b) = (clamp(a, da), clamp(b, db));
            if a < b {
                (a, b)
            } else if b < a {
                (b, a)
            } else {
                (da, db)
            }
        };
        self.x_span = fix(self.x, self.x_span);
        self.y_span = fix(self.y, self.y_span);
        self
    }

    /// Value of cell column `i` (row `j`): the spans' ends are the first and last cells'.
    pub fn value(span: (f64, f64), i: usize, size: usize) -> f64 {
        if size < 2 {
            return span.0;
        }
        span.0 + (span.1 - span.0) * i as f64 / (size - 1) as f64
    }

    /// The gains of cell (i, j): `base` with the two gains set.
    pub fn gains(&self, base: Gains, i: usize, j: usize) -> Gains {
        let g = self.x.set(base, Self::value(self.x_span, i, self.size));
        self.y.set(g, Self::value(self.y_span, j, self.size))
    }
}

/// Share of the cycle at the torque limit above which a run counts as chattering: the sampled
/// loop is unstable and only the limit bounds it (the paper's gains: 0; Kd ≥ 6 with ΔT = 1 ms:
/// 64–94 %, measured with `h4 sweep --saturation on`).
pub const CHATTER_FRACTION: f64 = 0.25;

/// What one cell's run gave.
#[derive(Clone, Debug, PartialEq)]
pub enum CellResult {
    /// The cycle ran to its end: max motor error (mrad), peak torque (N·m), and the share of
    /// the cycle any motor spent at the torque limit.
    Done {
        max_error_mrad: f64,
        peak_torque_nm: f64,
        saturated_fraction: f64,
    },
    /// The run halted (the loop diverged, a limit was hit): unstable, with the reason.
    Halted(String),
    /// The run could not start (these gains are refused, the path is unreachable).
    Refused(String),
}

impl CellResult {
    fn of(metrics: &Metrics, halt: Option<&h4_core::SimError>) -> Self {
        match halt {
            Some(e) => Self::Halted(crate::error::describe(e)),
            None => Self::Done {
                max_error_mrad: metrics.worst_joint_error_rad() * 1e3,
                peak_torque_nm: metrics.worst_torque_nm(),
                saturated_fraction: metrics.saturated_fraction,
            },
        }
    }

    /// Whether the loop is unstable here: the run halted, or it chattered at the torque limit
    /// for more than [`CHATTER_FRACTION`] of the cycle.
    pub fn is_unstable(&self) -> bool {
        match self {
            Self::Halted(_) => true,
            Self::Done {
                saturated_fraction, ..
            } => *saturated_fraction > CHATTER_FRACTION,
            Self::Refused(_) => false,
        }
    }
}

/// A map being computed or done.
#[derive(Debug)]
pub struct GainMap {
    pub spec: MapSpec,
    /// The scenario every cell runs: the settings when the map was started.
    base: Settings,
    /// Row-major from (x 0, y 0); `None` until computed.
    cells: Vec<Option<CellResult>>,
    /// The cell being run, and its run.
    running: Option<(usize, CycleRun)>,
    /// Every cell runs the same cycle on the same robot: its reach is checked once.
    reach: ReachCache,
    next: usize,
    /// Wall time spent computing (s).
    pub busy_s: f64,
    /// When it started, and how long it took from then until the last cell (wall s).
    started: web_time::Instant,
    pub elapsed_s: Option<f64>,
    cancelled: bool,
}

/// Plant steps run between two looks at the clock.
const STEPS_PER_CHECK: usize = 32;

impl GainMap {
    /// A map of `spec` for the scenario of `settings` (its controller, cycle, payload, …).
    pub fn new(spec: MapSpec, settings: &Settings) -> Self {
        let spec = spec.sanitized();
        Self {
            cells: vec![None; spec.size * spec.size],
            spec,
            base: settings.clone(),
            running: None,
            reach: ReachCache::default(),
            next: 0,
            busy_s: 0.0,
            started: web_time::Instant::now(),
            elapsed_s: None,
            cancelled: false,
        }
    }

    /// The gains the map's cells start from (the scenario's, when it was started).
    pub fn base_gains(&self) -> Gains {
        self.base.gains
    }

    /// Cell (i, j), if computed.
    pub fn cell(&self, i: usize, j: usize) -> Option<&CellResult> {
        self.cells.get(j * self.spec.size + i)?.as_ref()
    }

    /// Cells computed, of all.
    pub fn progress(&self) -> (usize, usize) {
        (
            self.cells.iter().filter(|c| c.is_some()).count(),
            self.cells.len(),
        )
    }

    pub fn is_complete(&self) -> bool {
        self.next >= self.cells.len() && self.running.is_none()
    }

    /// Stops computing; the cells done so far stay.
    pub fn cancel(&mut self) {
        self.running = None;
        self.next = self.cells.len();
        self.cancelled = true;
    }

    /// Whether [`Self::cancel`] stopped it.
    pub fn was_cancelled(&self) -> bool {
        self.cancelled
    }

    /// Computes cells until about `budget` of wall time has gone (at least a few steps).
    pub fn advance(&mut self, budget: web_time::Duration) {
        let start = web_time::Instant::now();
        while !self.is_complete() && start.elapsed() < budget {
            self.advance_steps(STEPS_PER_CHECK);
        }
        self.busy_s += start.elapsed().as_secs_f64();
        if self.is_complete() && self.elapsed_s.is_none() {
            self.elapsed_s = Some(self.started.elapsed().as_secs_f64());
        }
    }

    /// Runs up to `steps` plant steps of the current cell (starting the next cell if none).
    fn advance_steps(&mut self, steps: usize) {
        let Some((index, run)) = self.running.as_mut() else {
            self.start_next();
            return;
        };
        if let Some(outcome) = run.advance(steps, |_| {}) {
            self.cells[*index] = Some(CellResult::of(&outcome.metrics, outcome.halt.as_ref()));
            self.running = None;
        }
    }

    /// Starts the next cell's run, or records why it cannot start.
    fn start_next(&mut self) {
        let index = self.next;
        if index >= self.cells.len() {
            return;
        }
        self.next += 1;
        let n = self.spec.size;
        let mut settings = self.base.clone();
        settings.gains = self.spec.gains(self.base.gains, index % n, index / n);
        let started = settings
            .gains
            .validate()
            .map_err(|e| crate::error::describe(&e))
            .and_then(|()| {
                settings
                    .adept_cycle()
                    .map_err(|e| crate::error::describe(&e))
            })
            .and_then(|cycle| {
                let (params, config) = crate::runner::params_and_config(&settings);
                CycleRun::new_cached(params, config, cycle, &mut self.reach)
                    .map_err(|e| crate::error::describe(&e))
            });
        match started {
            Ok(run) => self.running = Some((index, run)),
            Err(why) => self.cells[index] = Some(CellResult::Refused(why)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use h4_core::run_cycle_outcome;

    /// Every cell equals the single run of its gains, computed on its own; unstable gains are
    /// marked halted.
    #[test]
    fn cells_equal_single_runs_and_unstable_ones_are_marked() {
        let settings = Settings::default();
        let spec = MapSpec {
            x: GainAxis::Kp,
            x_span: (100.0, 1500.0),
            y: GainAxis::SamplePeriod,
            y_span: (1.0, 20.0),
            size: 6,
        };
        let mut map = GainMap::new(spec, &settings);
        let mut frames = 0;
        while !map.is_complete() {
            map.advance(web_time::Duration::from_millis(5));
            frames += 1;
            assert!(frames < 100_000);
        }
        assert_eq!(map.progress(), (36, 36));
        for (i, j) in [(0, 0), (5, 0), (0, 5), (5, 5), (2, 3)] {
            let mut s = settings.clone();
            s.gains = spec.gains(settings.gains, i, j);
            let (params, config) = crate::runner::params_and_config(&s);
            let single = run_cycle_outcome(params, config, s.adept_cycle().unwrap(), |_| {});
            let expected = match single {
                Ok(o) => CellResult::of(&o.metrics, o.halt.as_ref()),
                Err(e) => CellResult::Refused(crate::error::describe(&e)),
            };
            assert_eq!(map.cell(i, j), Some(&expected), "cell ({i}, {j})");
        }
        // The paper's corner runs; Kp 1500 with ΔT 20 ms is unstable (with the torque limit
        // on, it halts or chatters at the limit).
        assert!(map.cell(0, 0).is_some_and(|c| !c.is_unstable()));
        assert!(map.cell(5, 5).is_some_and(CellResult::is_unstable));
    }

    #[test]
    fn bad_specs_are_pulled_into_bounds() {
        let spec = MapSpec {
            x: GainAxis::Kd,
            x_span: (f64::NAN, 1e9),
            y: GainAxis::Kd,
            y_span: (3.0, 3.0),
            size: 1_000_000,
        }
        .sanitized();
        assert_eq!(
            spec.size,
            MapSpec::default().size,
            "no allocation sized by input"
        );
        assert_ne!(spec.x, spec.y);
        assert_eq!(spec.x_span, (0.0, 100.0));
        assert!(spec.y_span.0 < spec.y_span.1);
        let map = GainMap::new(spec, &Settings::default());
        assert_eq!(map.progress().1, spec.size * spec.size);
    }
}
