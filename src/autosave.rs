//! Writing the app's storage soon after it changes. eframe stores the app every 30 s and on
//! closing the page, but in the browser its close handler listens for "onbeforeunload", an
//! event no browser sends (eframe 0.37 `web/events.rs`), so a reload within 30 s of a change
//! lost it. The app writes settings and runs itself, a few seconds after they change.

use crate::run_library::RunLibrary;
use crate::settings::Settings;

/// Least time between two writes (s): the runs change every cycle while playing.
const MIN_INTERVAL_S: f64 = 2.0;

/// What was last written, and when.
#[derive(Debug, Default)]
pub struct SaveTracker {
    written: Option<(Settings, u64)>,
    last_write_s: f64,
}

impl SaveTracker {
    /// Whether settings or runs changed since the last write and the interval has passed; if
    /// so, they count as written now.
    pub fn due(&mut self, now_s: f64, settings: &Settings, runs: &RunLibrary) -> bool {
        let changed = self
            .written
            .as_ref()
            .is_none_or(|(s, r)| s != settings || *r != runs.revision());
        if !changed || now_s - self.last_write_s < MIN_INTERVAL_S {
            return false;
        }
        self.written = Some((settings.clone(), runs.revision()));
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
}
