//! The runs of this session, to compare: one entry per setting tried (controller, gains, cycle,
//! law, payload, …) with the metrics and the decimated signals of its last complete cycle. The
//! newest unpinned runs are kept up to a bound; pinned ones stay until unpinned or deleted. Any
//! of them can be named and overlaid on the plots; the library persists (bounded) in eframe's
//! storage and exports as CSV or JSON.

use std::collections::VecDeque;
use std::fmt::Write as _;

use h4_core::{ControllerKind, Gains, Metrics};

use crate::settings::{LawChoice, Settings};

/// Unpinned runs kept (the oldest goes first), and pinned runs allowed.
pub const MAX_UNPINNED: usize = 8;
pub const MAX_PINNED: usize = 8;
/// Runs overlaid on the plots at once (one colour each).
pub const MAX_OVERLAID: usize = 8;
/// Longest run name kept (characters).
pub const MAX_NAME_CHARS: usize = 40;
/// Samples kept of each signal over a run's cycle.
pub const SIGNAL_SAMPLES: usize = 200;
/// Key of the library in eframe's storage (localStorage on the web).
const STORAGE_KEY: &str = "h4_runs";
/// Stored text longer than this is not parsed (it cannot come from this app's bounds).
const MAX_STORED_BYTES: usize = 4 << 20;

/// The plotted quantities a run keeps, each a group of signals: motor errors θd − θ (mrad,
/// 4), plate errors Xd − X (mm, 3), torques (N·m, 4), motor speeds (rad/s, 4), and the desired
/// plate path in x and z (mm, 2) for the x–z plot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SignalGroup {
    JointError,
    PlateError,
    Torque,
    Speed,
    DesiredPathXz,
}

impl SignalGroup {
    /// Indices of the group's signals in [`RunSignals::values`].
    pub fn range(self) -> core::ops::Range<usize> {
        match self {
            Self::JointError => 0..4,
            Self::PlateError => 4..7,
            Self::Torque => 7..11,
            Self::Speed => 11..15,
            Self::DesiredPathXz => 15..17,
        }
    }
}

/// Signals in a run: every group's, in order.
pub const SIGNALS: usize = 17;

/// One complete cycle of a run, decimated: [`SIGNAL_SAMPLES`] values per signal, evenly
/// spaced over the cycle (sample k at (k + ½)/n of it).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunSignals {
    /// The cycle's length (s).
    pub cycle_s: f64,
    /// [`SIGNALS`] signals in display units, by [`SignalGroup::range`].
    pub values: Vec<Vec<f32>>,
}

/// `v` to four significant digits: what a plot needs, and a short number in the stored JSON
/// (the f32 nearest a four-digit decimal prints as that decimal).
pub fn four_digits(v: f64) -> f32 {
    if !v.is_finite() || v == 0.0 {
        return if v.is_finite() { 0.0 } else { f32::NAN };
    }
    let scale = 10f64.powi(3 - v.abs().log10().floor() as i32);
    ((v * scale).round() / scale) as f32
}

impl RunSignals {
    /// Whether these signals are within the bounds this app writes (stored data may not be).
    fn is_valid(&self) -> bool {
        self.cycle_s.is_finite()
            && self.cycle_s > 0.0
            && self.values.len() == SIGNALS
            && self
                .values
                .iter()
                .all(|v| v.len() <= SIGNAL_SAMPLES && v.iter().all(|x| x.is_finite()))
    }

    /// The plate error in x and in z over the cycle (mm).
    fn path_error_mm(&self) -> (&[f32], &[f32]) {
        let get = |i: usize| self.values.get(i).map_or(&[][..], Vec::as_slice);
        (get(4), get(6))
    }

    /// The largest plate error in x or z over the cycle (mm), as
    /// [`PathTrace::max_error_mm`](crate::history::PathTrace::max_error_mm) for the live run.
    pub fn max_path_error_mm(&self) -> f64 {
        let (ex, ez) = self.path_error_mm();
        ex.iter()
            .chain(ez)
            .map(|e| f64::from(e.abs()))
            .fold(0.0, f64::max)
    }

    /// The cycle's actual plate path in x–z with its error magnified `scale` times
    /// (desired − scale·error, mm), as the x–z plot draws the live run's.
    pub fn path_xz(&self, scale: f64) -> Vec<[f64; 2]> {
        let get = |i: usize| self.values.get(i).map_or(&[][..], Vec::as_slice);
        let (ex, ez) = self.path_error_mm();
        let desired = SignalGroup::DesiredPathXz.range();
        let (dx, dz) = (get(desired.start), get(desired.start + 1));
        (0..dx.len().min(dz.len()).min(ex.len()).min(ez.len()))
            .map(|k| {
                [
                    f64::from(dx[k]) - scale * f64::from(ex[k]),
                    f64::from(dz[k]) - scale * f64::from(ez[k]),
                ]
            })
            .collect()
    }

    /// Signal `index` repeated over every cycle meeting [from, to] (s of simulated time, cycles
    /// starting at 0), at most about `max_points` points.
    pub fn periodic(
        &self,
        index: usize,
        (from, to): (f64, f64),
        max_points: usize,
    ) -> Vec<[f64; 2]> {
        let Some(values) = self.values.get(index).filter(|v| !v.is_empty()) else {
            return Vec::new();
        };
        let tc = self.cycle_s;
        if !(tc > 0.0 && to > from) {
            return Vec::new();
        }
        let n = values.len();
        let first = (from / tc).floor().max(0.0) as u64;
        let last = (to / tc).ceil().max(0.0) as u64;
        let total = (last - first).saturating_mul(n as u64).max(1);
        let stride = total.div_ceil(max_points.max(1) as u64).max(1) as usize;
        let dt = tc / n as f64;
        (first..last)
            .flat_map(|k| (0..n).map(move |i| (k, i)))
            .step_by(stride)
            .map(|(k, i)| [k as f64 * tc + (i as f64 + 0.5) * dt, f64::from(values[i])])
            .filter(|p| p[0] >= from && p[0] <= to)
            .collect()
    }
}

/// What defines a run: the settings that change its metrics.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunSettings {
    pub controller: ControllerKind,
    pub gains: Gains,
    pub cycle_time_s: f64,
    pub rotation_deg: f64,
    pub motion_law: LawChoice,
    pub corner_overlap: f64,
    pub payload_kg: f64,
    #[serde(default)]
    pub payload_inertia_kgm2: f64,
    pub saturation: bool,
    pub computation_delay: bool,
    pub model_knows_payload: bool,
}

impl RunSettings {
    pub fn of(s: &Settings) -> Self {
        Self {
            controller: s.controller,
            gains: s.gains,
            cycle_time_s: s.cycle_time_s,
            rotation_deg: s.rotation_deg,
            motion_law: s.motion_law,
            corner_overlap: s.corner_overlap,
            payload_kg: s.payload_kg,
            payload_inertia_kgm2: s.payload_inertia_kgm2,
            saturation: s.saturation,
            computation_delay: s.computation_delay,
            model_knows_payload: s.model_knows_payload,
        }
    }

    /// Every value inside the ranges the app's controls allow (those [`Settings::sanitized`]
    /// keeps): stored runs are checked with it, since storage can be edited.
    pub fn is_in_range(&self) -> bool {
        let mut settings = Settings::default();
        self.apply(&mut settings);
        Self::of(&settings.sanitized()) == *self
    }

    /// These settings put back into `s` (the rest of `s` stays).
    pub fn apply(&self, s: &mut Settings) {
        s.controller = self.controller;
        s.gains = self.gains;
        s.cycle_time_s = self.cycle_time_s;
        s.rotation_deg = self.rotation_deg;
        s.motion_law = self.motion_law;
        s.corner_overlap = self.corner_overlap;
        s.payload_kg = self.payload_kg;
        s.payload_inertia_kgm2 = self.payload_inertia_kgm2;
        s.saturation = self.saturation;
        s.computation_delay = self.computation_delay;
        s.model_knows_payload = self.model_knows_payload;
    }
}

/// One run and its last complete cycle.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunEntry {
    /// Unique within the library (shown as #id).
    pub id: u64,
    /// The user's name for it (empty: shown as #id).
    #[serde(default)]
    pub name: String,
    pub settings: RunSettings,
    pub metrics: Metrics,
    /// Complete cycles the metrics come after.
    pub cycles: u64,
    pub pinned: bool,
    /// Overlaid on the plots in this colour (index into the overlay palette).
    #[serde(default)]
    pub overlay: Option<u8>,
    /// The last complete cycle's signals.
    #[serde(default)]
    pub signals: Option<RunSignals>,
}

impl RunEntry {
    /// The name shown: the user's, or "#id".
    pub fn title(&self) -> String {
        if self.name.trim().is_empty() {
            format!("#{}", self.id)
        } else {
            format!("#{} {}", self.id, self.name.trim())
        }
    }

    /// The figures the table compares, in SI units: max motor error (rad), worst RMS motor
    /// error (rad), max plate error (m), peak torque (N·m), time saturated (fraction), peak
    /// speed (rad/s). Lower is better for each.
    pub fn figures(&self) -> [f64; 6] {
        let m = &self.metrics;
        [
            m.worst_joint_error_rad(),
            m.worst_rms_joint_error_rad(),
            m.worst_plate_error_m(),
            m.worst_torque_nm(),
            m.saturated_fraction,
            m.peak_speed_rad_s,
        ]
    }

    fn is_valid(&self) -> bool {
        self.figures().iter().all(|v| v.is_finite()) && self.settings.is_in_range()
    }
}

/// The session's runs, oldest first.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct RunLibrary {
    entries: VecDeque<RunEntry>,
    next_id: u64,
    /// Counts the changes, so the app knows when to store the library again.
    #[serde(skip)]
    revision: Revision,
}

/// How often the library changed: by the user or a new run (`edits`), and by a run's metrics
/// being refreshed at the end of another cycle (`refreshes`, every cycle while playing).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Revision {
    pub edits: u64,
    pub refreshes: u64,
}

impl RunLibrary {
    /// Changes so far.
    pub fn revision(&self) -> Revision {
        self.revision
    }

    pub fn entries(&self) -> impl Iterator<Item = &RunEntry> {
        self.entries.iter()
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// A cycle of a run with `settings` completed: the newest entry is updated if it is that run,
    /// else a new entry is added (and the oldest unpinned dropped past [`MAX_UNPINNED`]).
    pub fn record(
        &mut self,
        settings: RunSettings,
        metrics: &Metrics,
        cycles: u64,
        signals: Option<RunSignals>,
    ) {
        if let Some(last) = self.entries.back_mut().filter(|e| e.settings == settings) {
            self.revision.refreshes += 1;
            last.metrics = *metrics;
            last.cycles = cycles;
            last.signals = signals.or(last.signals.take());
            return;
        }
        self.revision.edits += 1;
        self.next_id += 1;
        self.entries.push_back(RunEntry {
            id: self.next_id,
            name: String::new(),
            settings,
            metrics: *metrics,
            cycles,
            pinned: false,
            overlay: None,
            signals,
        });
        while self.entries.iter().filter(|e| !e.pinned).count() > MAX_UNPINNED {
            if let Some(i) = self.entries.iter().position(|e| !e.pinned) {
                self.entries.remove(i);
            }
        }
    }

    /// Pins or unpins run `id`; refused (false) when [`MAX_PINNED`] are pinned already.
    pub fn toggle_pin(&mut self, id: u64) -> bool {
        self.revision.edits += 1;
        let pinned = self.entries.iter().filter(|e| e.pinned).count();
        match self.entries.iter_mut().find(|e| e.id == id) {
            Some(e) if e.pinned || pinned < MAX_PINNED => {
                e.pinned = !e.pinned;
                true
            }
            _ => false,
        }
    }

    pub fn remove(&mut self, id: u64) {
        self.revision.edits += 1;
        self.entries.retain(|e| e.id != id);
    }

    /// Names run `id` (cut to [`MAX_NAME_CHARS`]).
    pub fn rename(&mut self, id: u64, name: &str) {
        self.revision.edits += 1;
        if let Some(e) = self.entries.iter_mut().find(|e| e.id == id) {
            e.name = name.chars().take(MAX_NAME_CHARS).collect();
        }
    }

    /// Overlays run `id` on the plots in a colour no other overlaid run has, or takes it off.
    /// Refused (false) when [`MAX_OVERLAID`] are overlaid already or the run kept no signals.
    pub fn toggle_overlay(&mut self, id: u64) -> bool {
        self.revision.edits += 1;
        let used: Vec<u8> = self.entries.iter().filter_map(|e| e.overlay).collect();
        let free = (0..MAX_OVERLAID as u8).find(|c| !used.contains(c));
        match self.entries.iter_mut().find(|e| e.id == id) {
            Some(e) if e.overlay.is_some() => {
                e.overlay = None;
                true
            }
            Some(e) if e.signals.is_some() => {
                e.overlay = free;
                free.is_some()
            }
            _ => false,
        }
    }

    /// The runs overlaid on the plots, with their colour index.
    pub fn overlaid(&self) -> impl Iterator<Item = (&RunEntry, &RunSignals, u8)> {
        self.entries
            .iter()
            .filter_map(|e| Some((e, e.signals.as_ref()?, e.overlay?)))
    }

    /// The library as JSON (every run: name, settings, metrics, signals).
    pub fn json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string_pretty(&self.entries)
    }

    /// The library kept in eframe's storage, if any parses; entries beyond this app's bounds
    /// are dropped, so stored data cannot make it grow.
    pub fn load(storage: &dyn eframe::Storage) -> Option<Self> {
        let text = storage.get_string(STORAGE_KEY)?;
        if text.len() > MAX_STORED_BYTES {
            log::warn!("stored runs ignored: {} bytes", text.len());
            return None;
        }
        match serde_json::from_str::<Self>(&text) {
            Ok(library) => Some(library.sanitized()),
            Err(err) => {
                log::warn!("stored runs ignored: {err}");
                None
            }
        }
    }

    /// Writes the library to eframe's storage.
    pub fn store(&self, storage: &mut dyn eframe::Storage) {
        match serde_json::to_string(self) {
            Ok(text) => storage.set_string(STORAGE_KEY, text),
            Err(err) => log::warn!("runs not stored: {err}"),
        }
    }

    /// Within the bounds: at most [`MAX_PINNED`] pinned and [`MAX_UNPINNED`] others (the
    /// newest), valid metrics and signals, short names, distinct overlay colours.
    fn sanitized(self) -> Self {
        let mut pinned = 0;
        let mut unpinned = 0;
        let mut colours = Vec::new();
        let mut kept: Vec<RunEntry> = Vec::new();
        for mut e in self.entries.into_iter().rev().filter(RunEntry::is_valid) {
            let limit = if e.pinned { MAX_PINNED } else { MAX_UNPINNED };
            let room = if e.pinned { &mut pinned } else { &mut unpinned };
            if *room >= limit || kept.iter().any(|k| k.id == e.id) {
                continue;
            }
            *room += 1;
            e.name = e.name.chars().take(MAX_NAME_CHARS).collect();
            e.signals = e.signals.filter(RunSignals::is_valid);
            e.overlay = e
                .overlay
                .filter(|c| usize::from(*c) < MAX_OVERLAID && !colours.contains(c))
                .filter(|_| e.signals.is_some());
            colours.extend(e.overlay);
            kept.push(e);
        }
        kept.reverse();
        let next_id = kept
            .iter()
            .map(|e| e.id)
            .max()
            .unwrap_or(0)
            .max(self.next_id);
        Self {
            entries: kept.into(),
            next_id,
            revision: Revision::default(),
        }
    }

    pub fn get(&self, id: u64) -> Option<&RunEntry> {
        self.entries.iter().find(|e| e.id == id)
    }

    /// The table as CSV: settings and metrics, one row per run.
    pub fn csv(&self) -> String {
        let mut out = String::from(
            "run,name,pinned,controller,kp_per_s,kd,kv_nm_per_rad_s,sample_period_s,cycle_time_s,law,corner_overlap,rotation_deg,payload_kg,model_knows_payload,computation_delay,saturation,cycles,max_joint_error_rad,rms_joint_error_rad,max_plate_error_m,peak_torque_nm,saturated_fraction,peak_speed_rad_s\n",
        );
        for e in &self.entries {
            let s = &e.settings;
            let g = &s.gains;
            let [max_e, rms_e, plate, torque, saturated, speed] = e.figures();
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.6e},{:.6e},{:.6e},{:.4},{:.4},{:.4}",
                e.id,
                csv_field(&e.name),
                u8::from(e.pinned),
                s.controller.name(),
                g.kp_per_s,
                g.kd,
                g.kv_nm_per_rad_s,
                g.sample_period_s,
                s.cycle_time_s,
                s.motion_law.name(),
                s.corner_overlap,
                s.rotation_deg,
                s.payload_kg,
                u8::from(s.model_knows_payload),
                u8::from(s.computation_delay),
                u8::from(s.saturation),
                e.cycles,
                max_e,
                rms_e,
                plate,
                torque,
                saturated,
                speed,
            );
        }
        out
    }
}

/// A CSV field: quoted, with quotes doubled, when it holds a comma, quote or line break.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_kd(kd: f64) -> RunSettings {
        let mut s = RunSettings::of(&Settings::default());
        s.gains.kd = kd;
        s
    }

    #[test]
    fn the_same_run_updates_its_entry_and_a_new_one_is_added() {
        let mut lib = RunLibrary::default();
        let m = Metrics::default();
        lib.record(with_kd(2.5), &m, 1, None);
        lib.record(with_kd(2.5), &m, 2, None);
        assert_eq!(lib.len(), 1);
        assert_eq!(lib.entries().next().map(|e| e.cycles), Some(2));
        lib.record(with_kd(3.0), &m, 1, None);
        assert_eq!(lib.len(), 2);
    }

    #[test]
    fn unpinned_runs_are_bounded_and_pinned_ones_stay() {
        let mut lib = RunLibrary::default();
        let m = Metrics::default();
        lib.record(with_kd(0.5), &m, 1, None);
        let first = lib.entries().next().map_or(0, |e| e.id);
        assert!(lib.toggle_pin(first));
        for k in 0..20 {
            lib.record(with_kd(1.0 + f64::from(k)), &m, 1, None);
        }
        assert_eq!(lib.len(), MAX_UNPINNED + 1);
        assert!(
            lib.get(first).is_some_and(|e| e.pinned),
            "the pinned run stays"
        );
        // The newest unpinned are the ones kept.
        let kds: Vec<f64> = lib.entries().skip(1).map(|e| e.settings.gains.kd).collect();
        assert_eq!(kds.first().copied(), Some(13.0));
        assert_eq!(kds.last().copied(), Some(20.0));
        lib.remove(first);
        assert!(lib.get(first).is_none());
        assert_eq!(lib.csv().lines().count(), 1 + MAX_UNPINNED);
    }

    #[test]
    fn signals_keep_four_digits_and_print_short() {
        assert_eq!(four_digits(0.512_345_6), 0.5123);
        assert_eq!(four_digits(-1234.567), -1235.0);
        assert_eq!(four_digits(3.0e-7), 3.0e-7);
        assert_eq!(four_digits(0.0), 0.0);
        assert!(four_digits(f64::NAN).is_nan());
        let json = serde_json::to_string(&[four_digits(0.123_456_789), four_digits(14.98765)]);
        assert_eq!(json.ok().as_deref(), Some("[0.1235,14.99]"));
    }

    #[test]
    fn pins_are_bounded() {
        let mut lib = RunLibrary::default();
        let m = Metrics::default();
        for k in 0..MAX_PINNED {
            lib.record(
                with_kd(f64::from(u32::try_from(k).unwrap_or(0))),
                &m,
                1,
                None,
            );
            let newest = lib.entries().last().map_or(0, |e| e.id);
            assert!(lib.toggle_pin(newest));
        }
        lib.record(with_kd(99.0), &m, 1, None);
        let extra = lib.entries().last().map_or(0, |e| e.id);
        assert!(!lib.toggle_pin(extra), "one pin too many is refused");
        let first = lib.entries().next().map_or(0, |e| e.id);
        assert!(lib.toggle_pin(first), "unpinning always works");
        assert!(lib.toggle_pin(extra), "and frees a pin");
    }

    fn signals(value: f32) -> RunSignals {
        RunSignals {
            cycle_s: 0.84,
            values: vec![vec![value; SIGNAL_SAMPLES]; SIGNALS],
        }
    }

    #[test]
    fn overlays_get_distinct_colours_and_are_bounded() {
        let mut lib = RunLibrary::default();
        let m = Metrics::default();
        lib.record(with_kd(0.1), &m, 1, None);
        let without = lib.entries().next().map_or(0, |e| e.id);
        assert!(!lib.toggle_overlay(without), "no signals, nothing to draw");
        lib.remove(without);
        // Pinned, so that all nine stay.
        for k in 0..=MAX_OVERLAID {
            lib.record(with_kd(1.0 + k as f64), &m, 1, Some(signals(1.0)));
            let newest = lib.entries().last().map_or(0, |e| e.id);
            lib.toggle_pin(newest);
        }
        let ids: Vec<u64> = lib.entries().map(|e| e.id).collect();
        assert_eq!(ids.len(), MAX_OVERLAID + 1);
        for id in &ids[..MAX_OVERLAID] {
            assert!(lib.toggle_overlay(*id));
        }
        assert!(!lib.toggle_overlay(ids[MAX_OVERLAID]), "one too many");
        let mut colours: Vec<u8> = lib.overlaid().map(|(_, _, c)| c).collect();
        colours.sort_unstable();
        colours.dedup();
        assert_eq!(colours.len(), MAX_OVERLAID);
        // Taking one off frees its colour for the next.
        assert!(lib.toggle_overlay(ids[2]));
        assert!(lib.toggle_overlay(ids[MAX_OVERLAID]));
        let freed = lib.get(ids[MAX_OVERLAID]).and_then(|e| e.overlay);
        assert_eq!(freed, Some(2));
    }

    #[test]
    fn a_cycle_repeats_over_the_window() {
        let mut s = signals(0.0);
        s.values[0] = (0..SIGNAL_SAMPLES).map(|k| k as f32).collect();
        // Window 1.0 to 2.0 s: the tail of cycle 1, cycle 2 (1.68–2.52 s) begun.
        let points = s.periodic(0, (1.0, 2.0), 10_000);
        assert!(points.iter().all(|p| p[0] >= 1.0 && p[0] <= 2.0));
        let dt = 0.84 / SIGNAL_SAMPLES as f64;
        let restart = points.iter().find(|p| p[0] > 1.68).copied();
        assert_eq!(
            restart.map(|p| p[1]),
            Some(0.0),
            "the cycle starts again at 2 Tc"
        );
        assert!(restart.is_some_and(|p| (p[0] - (1.68 + 0.5 * dt)).abs() < 1e-9));
        // Long windows are thinned.
        assert!(s.periodic(0, (0.0, 20.0), 500).len() <= 501);
        assert!(s.periodic(99, (0.0, 1.0), 500).is_empty());
    }

    #[test]
    fn the_library_survives_storage_and_stored_data_cannot_break_its_bounds() {
        use crate::memory_storage::MemoryStorage;
        use eframe::Storage as _;
        let mut lib = RunLibrary::default();
        let m = Metrics::default();
        lib.record(with_kd(2.0), &m, 3, Some(signals(0.5)));
        let id = lib.entries().next().map_or(0, |e| e.id);
        lib.rename(id, &"long name, with a comma ".repeat(5));
        assert_eq!(
            lib.get(id).map(|e| e.name.chars().count()),
            Some(MAX_NAME_CHARS)
        );
        assert!(lib.toggle_overlay(id) && lib.toggle_pin(id));
        let mut storage = MemoryStorage::default();
        lib.store(&mut storage);
        let back = RunLibrary::load(&storage).unwrap();
        assert_eq!(
            back.entries().collect::<Vec<_>>(),
            lib.entries().collect::<Vec<_>>()
        );
        // The CSV quotes the name with its commas.
        assert!(back
            .csv()
            .lines()
            .nth(1)
            .is_some_and(|l| l.starts_with(&format!("{id},\"long name, with"))));
        // New runs after a reload get new numbers.
        let mut back = back;
        back.record(with_kd(3.0), &m, 1, None);
        assert!(back.entries().last().is_some_and(|e| e.id > id));

        // Stored data from elsewhere: too many runs, bad signals, a reused colour, a bad name.
        let mut json: serde_json::Value = serde_json::from_str(&storage.0[STORAGE_KEY]).unwrap();
        let entry = json["entries"][0].clone();
        let mut many = Vec::new();
        for k in 0..50_u64 {
            let mut e = entry.clone();
            e["id"] = k.into();
            e["pinned"] = (k % 2 == 0).into();
            e["name"] = "x".repeat(1000).into();
            if k == 7 {
                e["signals"]["values"] = serde_json::json!([[1.0]]);
            }
            many.push(e);
        }
        json["entries"] = many.into();
        storage.set_string(STORAGE_KEY, json.to_string());
        let loaded = RunLibrary::load(&storage).unwrap();
        assert_eq!(loaded.entries().filter(|e| e.pinned).count(), MAX_PINNED);
        assert_eq!(loaded.entries().filter(|e| !e.pinned).count(), MAX_UNPINNED);
        assert!(loaded
            .entries()
            .all(|e| e.name.chars().count() <= MAX_NAME_CHARS));
        assert_eq!(loaded.overlaid().count(), 1, "one colour, one overlay");
        assert!(loaded
            .entries()
            .all(|e| e.signals.as_ref().is_none_or(RunSignals::is_valid)));
        // Settings no control allows (an edited store) drop the run, each on its own.
        let edits = [
            ("cycle_time_s", serde_json::json!(9.5)),
            ("payload_kg", serde_json::json!(90.0)),
            ("rotation_deg", serde_json::json!(85.0)),
            ("corner_overlap", serde_json::json!(0.45)),
            ("payload_inertia_kgm2", serde_json::json!(-1.0)),
        ];
        for (field, value) in edits {
            let mut e = entry.clone();
            e["settings"][field] = value;
            json["entries"] = serde_json::json!([entry.clone(), e]);
            storage.set_string(STORAGE_KEY, json.to_string());
            let loaded = RunLibrary::load(&storage).unwrap();
            assert_eq!(loaded.entries().count(), 1, "{field}");
        }
        // Garbage is ignored, not a panic.
        storage.set_string(STORAGE_KEY, "{not json".to_owned());
        assert!(RunLibrary::load(&storage).is_none());
    }
}
