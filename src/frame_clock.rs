//! The app's own CPU time per frame (logic, UI, plots, scene preparation), measured on the
//! main thread from the start of the frame's logic to the end of its UI; painting and the GPU
//! are not in it.

/// Frames the median is taken over.
const WINDOW: usize = 60;

/// Recent frame CPU times (ms).
#[derive(Debug, Clone)]
pub struct FrameClock {
    started: Option<web_time::Instant>,
    recent_ms: [f64; WINDOW],
    count: usize,
}

impl Default for FrameClock {
    fn default() -> Self {
        Self {
            started: None,
            recent_ms: [0.0; WINDOW],
            count: 0,
        }
    }
}

impl FrameClock {
    pub fn start(&mut self) {
        self.started = Some(web_time::Instant::now());
    }

    /// Ends the frame started by [`Self::start`] (a frame without a start is not counted).
    pub fn stop(&mut self) {
        if let Some(t0) = self.started.take() {
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            self.recent_ms[self.count % WINDOW] = ms;
            self.count += 1;
        }
    }

    /// Median over the last frames (ms), once there is one.
    pub fn median_ms(&self) -> Option<f64> {
        let n = self.count.min(WINDOW);
        if n == 0 {
            return None;
        }
        let mut v = self.recent_ms;
        let v = &mut v[..n];
        v.sort_by(f64::total_cmp);
        Some(v[n / 2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_the_recent_frames() {
        let mut c = FrameClock::default();
        assert_eq!(c.median_ms(), None);
        c.stop();
        assert_eq!(c.median_ms(), None, "a stop without a start is not a frame");
        for ms in [5.0, 1.0, 3.0] {
            c.recent_ms[c.count % WINDOW] = ms;
            c.count += 1;
        }
        assert_eq!(c.median_ms(), Some(3.0));
    }
}
