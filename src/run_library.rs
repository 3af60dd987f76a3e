//! The runs of this session, to compare: one entry per setting tried (controller, gains, cycle,
//! law, payload, …) with the metrics of its last complete cycle. The newest unpinned runs are
//! kept up to a bound; pinned ones stay until unpinned or deleted.

use std::collections::VecDeque;
use std::fmt::Write as _;

use h4_core::{ControllerKind, Gains, Metrics};

use crate::settings::{LawChoice, Settings};

/// Unpinned runs kept (the oldest goes first), and pinned runs allowed.
pub const MAX_UNPINNED: usize = 8;
pub const MAX_PINNED: usize = 8;

/// What defines a run: the settings that change its metrics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSettings {
    pub controller: ControllerKind,
    pub gains: Gains,
    pub cycle_time_s: f64,
    pub rotation_deg: f64,
    pub motion_law: LawChoice,
    pub corner_overlap: f64,
    pub payload_kg: f64,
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
            saturation: s.saturation,
            computation_delay: s.computation_delay,
            model_knows_payload: s.model_knows_payload,
        }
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
        s.saturation = self.saturation;
        s.computation_delay = self.computation_delay;
        s.model_knows_payload = self.model_knows_payload;
    }
}

/// One run and its last complete cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct RunEntry {
    /// Unique within the session (shown as #id).
    pub id: u64,
    pub settings: RunSettings,
    pub metrics: Metrics,
    /// Complete cycles the metrics come after.
    pub cycles: u64,
    pub pinned: bool,
}

/// The session's runs, oldest first.
#[derive(Clone, Debug, Default)]
pub struct RunLibrary {
    entries: VecDeque<RunEntry>,
    next_id: u64,
}

impl RunLibrary {
    pub fn entries(&self) -> impl Iterator<Item = &RunEntry> {
        self.entries.iter()
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// A cycle of a run with `settings` completed: the newest entry is updated if it is that run,
    /// else a new entry is added (and the oldest unpinned dropped past [`MAX_UNPINNED`]).
    pub fn record(&mut self, settings: RunSettings, metrics: &Metrics, cycles: u64) {
        if let Some(last) = self.entries.back_mut().filter(|e| e.settings == settings) {
            last.metrics = *metrics;
            last.cycles = cycles;
            return;
        }
        self.next_id += 1;
        self.entries.push_back(RunEntry {
            id: self.next_id,
            settings,
            metrics: *metrics,
            cycles,
            pinned: false,
        });
        while self.entries.iter().filter(|e| !e.pinned).count() > MAX_UNPINNED {
            if let Some(i) = self.entries.iter().position(|e| !e.pinned) {
                self.entries.remove(i);
            }
        }
    }

    /// Pins or unpins run `id`; refused (false) when [`MAX_PINNED`] are pinned already.
    pub fn toggle_pin(&mut self, id: u64) -> bool {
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
        self.entries.retain(|e| e.id != id);
    }

    pub fn get(&self, id: u64) -> Option<&RunEntry> {
        self.entries.iter().find(|e| e.id == id)
    }

    /// The table as CSV: settings and metrics, one row per run.
    pub fn csv(&self) -> String {
        let mut out = String::from(
            "run,pinned,controller,kp_per_s,kd,kv_nm_per_rad_s,sample_period_s,cycle_time_s,law,corner_overlap,rotation_deg,payload_kg,model_knows_payload,computation_delay,saturation,cycles,max_joint_error_rad,rms_joint_error_rad,max_plate_error_m,peak_torque_nm,saturated_fraction,peak_speed_rad_s\n",
        );
        for e in &self.entries {
            let (s, m) = (&e.settings, &e.metrics);
            let g = &s.gains;
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.6e},{:.6e},{:.6e},{:.4},{:.4},{:.4}",
                e.id,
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
                m.worst_joint_error_rad(),
                m.worst_rms_joint_error_rad(),
                m.worst_plate_error_m(),
                m.worst_torque_nm(),
                m.saturated_fraction,
                m.peak_speed_rad_s,
            );
        }
        out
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
        lib.record(with_kd(2.5), &m, 1);
        lib.record(with_kd(2.5), &m, 2);
        assert_eq!(lib.len(), 1);
        assert_eq!(lib.entries().next().map(|e| e.cycles), Some(2));
        lib.record(with_kd(3.0), &m, 1);
        assert_eq!(lib.len(), 2);
    }

    #[test]
    fn unpinned_runs_are_bounded_and_pinned_ones_stay() {
        let mut lib = RunLibrary::default();
        let m = Metrics::default();
        lib.record(with_kd(0.5), &m, 1);
        let first = lib.entries().next().map_or(0, |e| e.id);
        assert!(lib.toggle_pin(first));
        for k in 0..20 {
            lib.record(with_kd(1.0 + f64::from(k)), &m, 1);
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
    fn pins_are_bounded() {
        let mut lib = RunLibrary::default();
        let m = Metrics::default();
        for k in 0..MAX_PINNED {
            lib.record(with_kd(f64::from(u32::try_from(k).unwrap_or(0))), &m, 1);
            let newest = lib.entries().last().map_or(0, |e| e.id);
            assert!(lib.toggle_pin(newest));
        }
        lib.record(with_kd(99.0), &m, 1);
        let extra = lib.entries().last().map_or(0, |e| e.id);
        assert!(!lib.toggle_pin(extra), "one pin too many is refused");
        let first = lib.entries().next().map_or(0, |e| e.id);
        assert!(lib.toggle_pin(first), "unpinning always works");
        assert!(lib.toggle_pin(extra), "and frees a pin");
    }
}
