//! Axis arithmetic for the figures: ranges, a shared power-of-ten scale, tick marks and their
//! labels. Pure functions, no drawing, so they can be tested on their own.

/// Fraction of the data span added on each side of an auto-ranged value axis.
pub(super) const VALUE_PAD: f64 = 0.05;

/// Magnitudes from 10^MIN_PLAIN_EXP up to (but excluding) 10^(MAX_PLAIN_EXP + 1) are labelled
/// as plain decimals; outside that the axis is labelled in units of 10^k ("×1e-4").
const MIN_PLAIN_EXP: i32 = -2;
const MAX_PLAIN_EXP: i32 = 3;

/// Smallest and largest finite value, or `None` if there is no finite value at all.
pub(super) fn finite_extent(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// The power of ten an axis is labelled in: 0 for "plain numbers", k for "×1e{k}".
pub(super) fn exponent_for(extent: Option<(f64, f64)>) -> i32 {
    let Some((lo, hi)) = extent else {
        return 0;
    };
    let max_abs = lo.abs().max(hi.abs());
    if max_abs == 0.0 || !max_abs.is_finite() {
        return 0;
    }
    // `as` saturates and the value is a small whole number here; clamp keeps 10^-k finite.
    let k = (max_abs.log10().floor() as i32).clamp(-300, 300);
    if (MIN_PLAIN_EXP..=MAX_PLAIN_EXP).contains(&k) {
        0
    } else {
        k
    }
}

/// Multiply by this to go from data units to axis units (the units the ticks are written in).
pub(super) fn scale_for(exponent: i32) -> f64 {
    10f64.powi(-exponent)
}

/// A finite, non-empty interval in axis units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Interval {
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    pub fn span(self) -> f64 {
        self.hi - self.lo
    }

    pub fn mid(self) -> f64 {
        0.5 * (self.lo + self.hi)
    }

    /// The interval to show for an extent already in axis units: `pad` of the span added on each
    /// side; a single value gets a window around it; no data gets `fallback`.
    pub fn around(extent: Option<(f64, f64)>, pad: f64, fallback: Interval) -> Interval {
        let Some((lo, hi)) = extent else {
            return fallback;
        };
        let span = hi - lo;
        let usable = span.is_finite() && span > 0.0;
        if !usable {
            let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
            return Interval {
                lo: lo - half,
                hi: lo + half,
            };
        }
        let margin = pad * span;
        Interval {
            lo: lo - margin,
            hi: hi + margin,
        }
    }

    /// Widened symmetrically about its middle to `span` (never narrowed).
    pub fn widened_to(self, span: f64) -> Interval {
        let wider = span.is_finite() && span > self.span();
        if !wider {
            return self;
        }
        let mid = self.mid();
        Interval {
            lo: mid - 0.5 * span,
            hi: mid + 0.5 * span,
        }
    }
}

/// Tick positions on an interval and the number of decimals that writes them exactly.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Ticks {
    pub values: Vec<f64>,
    pub decimals: usize,
}

/// "Nice" ticks (1, 2 or 5 times a power of ten apart), about `target` of them.
pub(super) fn ticks(range: Interval, target: usize) -> Ticks {
    let span = range.span();
    let target = target.max(2) as f64;
    let usable = span.is_finite() && span > 0.0;
    if !usable {
        return Ticks {
            values: vec![range.lo],
            decimals: 0,
        };
    }
    let raw = span / target;
    let power = raw.log10().floor();
    let normalised = raw / 10f64.powf(power);
    let mantissa = if normalised < 1.5 {
        1.0
    } else if normalised < 3.5 {
        2.0
    } else if normalised < 7.5 {
        5.0
    } else {
        10.0
    };
    // n × mantissa × 10^power, written so that each tick is the double nearest the decimal
    // (0.6, not 0.6000000000000001): divide by an exact power of ten rather than multiply by
    // an inexact one.
    let at = |n: f64| {
        if power < 0.0 {
            n * mantissa / 10f64.powf(-power)
        } else {
            n * mantissa * 10f64.powf(power)
        }
    };
    let step = at(1.0);
    let first = (range.lo / step - 1e-9).ceil();
    let last = (range.hi / step + 1e-9).floor();
    let count = (last - first).clamp(0.0, 1000.0) as usize + 1;
    let values = (0..count)
        .map(|i| {
            let v = at(first + i as f64);
            // -0.0 would print as "-0".
            if v == 0.0 {
                0.0
            } else {
                v
            }
        })
        .collect();
    // The step is mantissa × 10^power with mantissa 1, 2, 5 or 10.
    let step_power = if mantissa >= 10.0 { power + 1.0 } else { power };
    let decimals = (-step_power).clamp(0.0, 340.0) as usize;
    Ticks { values, decimals }
}

/// The label of a tick value written with `decimals` places, with a true minus sign; never "−0".
pub(super) fn format_tick(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    match text.strip_prefix('-') {
        Some(magnitude) if magnitude.chars().all(|c| c == '0' || c == '.') => magnitude.to_owned(),
        Some(magnitude) => format!("\u{2212}{magnitude}"),
        None => text,
    }
}

/// An axis title with the scale appended when there is one: `"θ1 error [rad]  (×1e-4)"`.
pub(super) fn titled_with_exponent(title: &str, exponent: i32) -> String {
    if exponent == 0 {
        title.to_owned()
    } else if title.is_empty() {
        format!("×1e{exponent}")
    } else {
        format!("{title}  (×1e{exponent})")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const UNIT: Interval = Interval { lo: 0.0, hi: 1.0 };

    #[test]
    fn extent_skips_non_finite_values() {
        let values = [f64::NAN, 2.0, f64::INFINITY, -1.0, f64::NEG_INFINITY];
        assert_eq!(finite_extent(values), Some((-1.0, 2.0)));
        assert_eq!(finite_extent([f64::NAN]), None);
        assert_eq!(finite_extent(std::iter::empty()), None);
    }

    #[test]
    fn exponent_is_zero_for_ordinary_magnitudes() {
        assert_eq!(exponent_for(Some((-14.0, 14.0))), 0);
        assert_eq!(exponent_for(Some((0.0, 0.03))), 0);
        assert_eq!(exponent_for(Some((-3.2e-4, 1.0e-4))), -4);
        assert_eq!(exponent_for(Some((0.0, 52_000.0))), 4);
        assert_eq!(exponent_for(Some((0.0, 0.0))), 0);
        assert_eq!(exponent_for(None), 0);
        assert_eq!(exponent_for(Some((0.0, 1e-320))), -300);
    }

    #[test]
    fn constant_and_empty_data_get_a_usable_window() {
        assert_eq!(
            Interval::around(Some((0.0, 0.0)), VALUE_PAD, UNIT),
            Interval { lo: -1.0, hi: 1.0 }
        );
        let around_five = Interval::around(Some((5.0, 5.0)), VALUE_PAD, UNIT);
        assert!(around_five.lo < 5.0 && around_five.hi > 5.0);
        assert_eq!(Interval::around(None, VALUE_PAD, UNIT), UNIT);
    }

    #[test]
    fn ticks_are_round_and_inside_the_range() {
        let t = ticks(
            Interval {
                lo: -0.07,
                hi: 0.93,
            },
            5,
        );
        assert_eq!(t.values, vec![0.0, 0.2, 0.4, 0.6, 0.8]);
        assert_eq!(t.decimals, 1);
        let labels: Vec<_> = t.values.iter().map(|v| format_tick(*v, 1)).collect();
        assert_eq!(labels, ["0.0", "0.2", "0.4", "0.6", "0.8"]);

        let t = ticks(
            Interval {
                lo: -15.0,
                hi: 15.0,
            },
            6,
        );
        assert_eq!(t.values, vec![-15.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0]);
        assert_eq!(t.decimals, 0);
    }

    #[test]
    fn degenerate_ticks_do_not_loop_or_panic() {
        let t = ticks(Interval { lo: 1.0, hi: 1.0 }, 5);
        assert_eq!(t.values, vec![1.0]);
        let t = ticks(
            Interval {
                lo: 0.0,
                hi: f64::INFINITY,
            },
            5,
        );
        assert_eq!(t.values.len(), 1);
    }

    #[test]
    fn negative_zero_is_written_as_zero() {
        assert_eq!(format_tick(-0.0001, 2), "0.00");
        assert_eq!(format_tick(-0.5, 1), "\u{2212}0.5");
    }
}
