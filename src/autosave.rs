//! Writing the app's storage soon after it changes. eframe stores the app every 30 s and on
//! closing the page, but in the browser its close handler listens for "onbeforeunload", an
//! event no browser sends (eframe 0.37 `web/events.rs`), so a reload within 30 s of a change
//! lost it. The app writes settings and runs itself, a few seconds after they change.

use crate::run_library::{Revision, RunLibrary};
use crate::settings::Settings;

/// Least time between two writes (s) after the user changed something (a setting, a run's
/// name or pin) or a new run joined the library.
const MIN_INTERVAL_S: f64 = 2.0;
/// Least time between two writes when only a run's metrics were refreshed (s): that happens
/// every cycle while playing, and a full library is about 0.4 MB of JSON.
const REFRESH_INTERVAL_S: f64 = 30.0;

/// What was last written, and when.
#[derive(Debug, Default)]
pub struct SaveTracker {
    written: Option<(Settings, Revision)>,
    last_write_s: f64,
}

impl SaveTracker {
    /// Whether settings or runs changed since the last write and their interval has passed; if
    /// so, they count as written now.
    pub fn due(&mut self, now_s: f64, settings: &Settings, runs: &RunLibrary) -> bool {
        let now = runs.revision();
        let wait = match &self.written {
            None => 0.0,
            Some((s, r)) if s != settings || r.edits != now.edits => MIN_INTERVAL_S,
            Some((_, r)) if r.refreshes != now.refreshes => REFRESH_INTERVAL_S,
            Some(_) => return false,
        };
        if now_s - self.last_write_s < wait {
            return false;
        }
        self.written = Some((settings.clone(), now));
        self.last_write_s = now_s;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_change_is_written_once_after_the_interval() {
        let mut tracker = SaveTracker::default();
        let mut settings = Settings::default();
        let runs = RunLibrary::default();
        assert!(tracker.due(10.0, &settings, &runs), "the first time");
        assert!(!tracker.due(20.0, &settings, &runs), "nothing changed");
        settings.gains.kd = 1.0;
        assert!(
            !tracker.due(11.0, &settings, &runs),
            "too soon after the last write"
        );
        assert!(tracker.due(21.0, &settings, &runs));
        assert!(!tracker.due(30.0, &settings, &runs));
    }

    /// A new run is written within seconds; a run's metrics refreshed at the end of each cycle
    /// wait longer (while playing that is every cycle).
    #[test]
    fn a_new_run_is_written_soon_and_refreshed_metrics_later() {
        use crate::run_library::RunSettings;
        let mut tracker = SaveTracker::default();
        let settings = Settings::default();
        let mut runs = RunLibrary::default();
        assert!(tracker.due(0.0, &settings, &runs));
        let run = RunSettings::of(&settings);
        let m = h4_core::Metrics::default();
        runs.record(run, &m, 1, None);
        assert!(tracker.due(2.5, &settings, &runs), "a new run");
        runs.record(run, &m, 2, None);
        assert!(!tracker.due(5.0, &settings, &runs), "only refreshed");
        assert!(tracker.due(33.0, &settings, &runs));
        runs.rename(1, "fast");
        assert!(
            tracker.due(35.5, &settings, &runs),
            "a rename is the user's"
        );
    }
}
