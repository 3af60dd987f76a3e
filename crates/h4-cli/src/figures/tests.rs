//! The SVG is text, so most checks read it: which titles, tick labels and legend entries it
//! holds. The PNG is checked by decoding it. `sample_figure_for_inspection` leaves a figure in
//! the temp dir for a human to look at.
#![allow(clippy::unwrap_used)]

use std::collections::HashSet;

use super::*;

fn temp_path(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("h4-figures-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// One `<text>` element of the SVG: its opening tag and its (unescaped) content.
#[derive(Debug)]
struct SvgText {
    tag: String,
    text: String,
}

fn texts(svg: &str) -> Vec<SvgText> {
    svg.split("<text ")
        .skip(1)
        .map(|rest| {
            let (tag, rest) = rest.split_once('>').unwrap();
            let (text, _) = rest.split_once("</text>").unwrap();
            let text = text
                .trim()
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&quot;", "\"")
                .replace("&apos;", "'")
                .replace("&amp;", "&");
            SvgText {
                tag: tag.to_owned(),
                text,
            }
        })
        .collect()
}

fn count_text(svg: &str, wanted: &str) -> usize {
    texts(svg).iter().filter(|t| t.text == wanted).count()
}

/// Tick labels are the texts that read as numbers; y labels are right-aligned to the axis.
fn tick_labels(svg: &str, anchor: &str) -> Vec<String> {
    texts(svg)
        .into_iter()
        .filter(|t| t.tag.contains(&format!("text-anchor=\"{anchor}\"")))
        .map(|t| t.text)
        .filter(|t| t.replace('\u{2212}', "-").parse::<f64>().is_ok())
        .collect()
}

fn value(label: &str) -> f64 {
    label.replace('\u{2212}', "-").parse().unwrap()
}

/// A damped sine sampled at 1 ms for `duration_s`, like a joint error trace.
fn damped_sine(
    amplitude: f64,
    freq_hz: f64,
    decay_s: f64,
    duration_s: f64,
) -> (Vec<f64>, Vec<f64>) {
    let n = (duration_s * 1000.0).round() as usize + 1;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
    let y = t
        .iter()
        .map(|t| amplitude * (-t / decay_s).exp() * (std::f64::consts::TAU * freq_hz * t).sin())
        .collect();
    (t, y)
}

/// Synthetic data in the paper's layout: joint errors in mrad spanning about ±0.6, plate errors
/// in m (labelled in units of 1e-4), an X–Z path, torques with their limits.
struct Sample {
    t: Vec<f64>,
    e1: Vec<f64>,
    e2: Vec<f64>,
    ex: Vec<f64>,
    ez: Vec<f64>,
    path_x: Vec<f64>,
    path_z: Vec<f64>,
    torques: [Vec<f64>; 4],
}

impl Sample {
    fn new() -> Self {
        let (t, e1) = damped_sine(0.6, 2.5, 2.0, 0.84);
        let (_, e2) = damped_sine(-0.45, 3.1, 1.0, 0.84);
        let (_, ex) = damped_sine(1.5e-4, 2.0, 0.5, 0.84);
        let (_, ez) = damped_sine(-0.9e-4, 1.2, 0.6, 0.84);
        // Up 25 mm, across 300 mm, down, as in the paper's cycle.
        let smooth = |u: f64| u * u * (3.0 - 2.0 * u);
        let s = |t: f64| t / 0.84;
        let path_x = t
            .iter()
            .map(|t| -150.0 + 300.0 * smooth(((s(*t) - 0.2) / 0.6).clamp(0.0, 1.0)))
            .collect();
        let path_z = t
            .iter()
            .map(|t| -520.0 + 25.0 * smooth((s(*t) / 0.2).min((1.0 - s(*t)) / 0.2).clamp(0.0, 1.0)))
            .collect();
        let torque = |k: f64| -> Vec<f64> {
            t.iter()
                .map(|t| 4.5 * (std::f64::consts::TAU * (t / 0.84 + 0.25 * k)).sin())
                .collect()
        };
        Sample {
            torques: [torque(0.0), torque(1.0), torque(2.0), torque(3.0)],
            t,
            e1,
            e2,
            ex,
            ez,
            path_x,
            path_z,
        }
    }

    fn figure(&self) -> Figure<'_> {
        let t = &self.t;
        let series = |label, y| Series { label, x: t, y };
        Figure {
            title: "Fig. 11 (synthetic): dynamic control",
            columns: 2,
            panels: vec![
                Panel {
                    title: "(a) motor angle errors",
                    x_label: "t [s]",
                    y_label: "θd − θ [mrad]",
                    series: vec![series("θ1", &self.e1), series("θ2", &self.e2)],
                    ..Panel::default()
                },
                Panel {
                    title: "(b) plate errors",
                    x_label: "t [s]",
                    y_label: "error [m]",
                    series: vec![series("x", &self.ex), series("z", &self.ez)],
                    ..Panel::default()
                },
                Panel {
                    title: "(c) motor torques",
                    x_label: "t [s]",
                    y_label: "τ [N·m]",
                    series: (0..4)
                        .map(|i| series(["τ1", "τ2", "τ3", "τ4"][i], &self.torques[i]))
                        .collect(),
                    hlines: vec![(14.0, "rated ±14 N·m"), (-14.0, "rated ±14 N·m")],
                    equal_aspect: false,
                },
                Panel {
                    title: "(d) plate path at equal scale",
                    x_label: "x [mm]",
                    y_label: "z [mm]",
                    series: vec![Series {
                        label: "desired",
                        x: &self.path_x,
                        y: &self.path_z,
                    }],
                    equal_aspect: true,
                    ..Panel::default()
                },
            ],
        }
    }
}

#[test]
fn the_svg_has_every_title_and_a_legend_entry_per_labelled_series() {
    let sample = Sample::new();
    let svg = render_svg(&sample.figure(), 1200, 900).unwrap();
    for title in [
        "Fig. 11 (synthetic): dynamic control",
        "(a) motor angle errors",
        "(b) plate errors",
        "(c) motor torques",
        "(d) plate path at equal scale",
        "θd − θ [mrad]",
        "τ [N·m]",
        "x [mm]",
        "z [mm]",
    ] {
        assert_eq!(count_text(&svg, title), 1, "{title}");
    }
    assert_eq!(count_text(&svg, "t [s]"), 3);
    // The plate errors are labelled in units of 1e-4.
    assert_eq!(count_text(&svg, "error [m]  (×1e-4)"), 1);
    for label in ["θ1", "θ2", "x", "z", "τ1", "τ2", "τ3", "τ4", "desired"] {
        assert_eq!(count_text(&svg, label), 1, "legend entry {label}");
    }
    // Two reference lines share one legend entry.
    assert_eq!(count_text(&svg, "rated ±14 N·m"), 1);
}

#[test]
fn small_ranges_get_distinct_tick_labels_and_no_negative_zero() {
    let t: Vec<f64> = (0..=840).map(|i| f64::from(i) * 1e-3).collect();
    let y: Vec<f64> = t.iter().map(|t| 0.6 * (10.0 * t).sin()).collect();
    for (w, h) in [(700, 450), (400, 250), (1400, 1000)] {
        let fig = Figure {
            panels: vec![Panel {
                title: "motor error",
                x_label: "t [s]",
                y_label: "θd − θ [mrad]",
                series: vec![Series {
                    label: "θ1",
                    x: &t,
                    y: &y,
                }],
                ..Panel::default()
            }],
            ..Figure::default()
        };
        let svg = render_svg(&fig, w, h).unwrap();
        for anchor in ["end", "middle"] {
            let labels = tick_labels(&svg, anchor);
            assert!(labels.len() >= 3, "{w}×{h} {anchor}: {labels:?}");
            let distinct: HashSet<_> = labels.iter().collect();
            assert_eq!(distinct.len(), labels.len(), "{w}×{h} {anchor}: {labels:?}");
            for label in &labels {
                assert!(label.contains('.'), "{w}×{h}: {label} in {labels:?}");
                let negative_zero = label.starts_with(['-', '\u{2212}']) && value(label) == 0.0;
                assert!(!negative_zero, "{w}×{h}: {label} in {labels:?}");
                assert!(!label.contains('-'), "a hyphen for a minus sign: {label}");
            }
            let values: Vec<f64> = labels.iter().map(|l| value(l)).collect();
            let step = values[1] - values[0];
            for pair in values.windows(2) {
                assert!((pair[1] - pair[0] - step).abs() < 1e-9, "{labels:?}");
            }
        }
        let y_labels = tick_labels(&svg, "end");
        assert!(
            y_labels.iter().any(|l| l.starts_with('\u{2212}')),
            "{y_labels:?}"
        );
    }
}

#[test]
fn tick_labels_have_the_decimals_of_the_step() {
    let axis = |lo, hi, max_ticks| Axis {
        lo,
        hi,
        exponent: 0,
        max_ticks,
    };
    assert_eq!(axis(-0.66, 0.66, 8).decimals(), 1);
    assert_eq!(axis(-0.03, 0.14, 6).decimals(), 2);
    assert_eq!(axis(-15.4, 15.4, 8).decimals(), 0);
    assert_eq!(axis(0.0, 0.84, 10).decimals(), 1);
    assert_eq!(tick_label(-2.7e-17, 1), "0.0");
    assert_eq!(tick_label(-0.4, 1), "\u{2212}0.4");
    assert_eq!(tick_label(0.30000000000000004, 1), "0.3");
}

#[test]
fn ranges_follow_the_panel_docs() {
    let sizes = Sizes::for_cell(700, 500);
    let t = [0.0, 0.5, 1.0];
    let y = [1.0, 3.0, 2.0];
    let series = vec![Series {
        label: "",
        x: &t,
        y: &y,
    }];
    let mut panel = Panel {
        series,
        hlines: vec![(14.0, "limit"), (-14.0, "")],
        ..Panel::default()
    };
    // Time runs edge to edge; y covers data and reference lines with a 5 % margin.
    let (x, y_axis) = fit_axes(&panel, 600, 400, sizes);
    assert_eq!((x.lo, x.hi), (0.0, 1.0));
    assert!((y_axis.lo + 15.4).abs() < 1e-9 && (y_axis.hi - 15.4).abs() < 1e-9);
    // A path (x not increasing) gets the margin on x too; drawn to scale, one unit is as many
    // pixels on x as on y.
    let xs = [0.0, 2.0, 1.0];
    panel.series[0].x = &xs;
    let (x, _) = fit_axes(&panel, 600, 400, sizes);
    assert!((x.lo + 0.1).abs() < 1e-9 && (x.hi - 2.1).abs() < 1e-9);
    panel.equal_aspect = true;
    let (x, y_axis) = fit_axes(&panel, 600, 400, sizes);
    assert!((x.span() / 600.0 - y_axis.span() / 400.0).abs() < 1e-12);
    assert!(x.lo <= -0.1 && x.hi >= 2.1 && y_axis.lo <= -15.4 && y_axis.hi >= 15.4);
}

#[test]
fn writes_svg_and_a_png_of_the_requested_size_in_the_series_colours() {
    let sample = Sample::new();
    let path = temp_path("size.png");
    write_png(&sample.figure(), &path, 900, 700).unwrap();
    let svg = std::fs::read_to_string(path.with_extension("svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("width=\"900\" height=\"700\""));
    let bytes = std::fs::read(&path).unwrap();
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
    let png = tiny_skia::Pixmap::decode_png(&bytes).unwrap();
    assert_eq!((png.width(), png.height()), (900, 700));
    let pixels: Vec<[u8; 3]> = png
        .pixels()
        .iter()
        .map(|p| [p.red(), p.green(), p.blue()])
        .collect();
    let inked = pixels.iter().filter(|p| **p != [255; 3]).count();
    assert!(inked > pixels.len() / 50, "{inked} inked pixels");
    for c in &PALETTE[..4] {
        let rgb = [c.0, c.1, c.2];
        assert!(pixels.contains(&rgb), "colour {rgb:?} missing");
    }
}

#[test]
fn the_embedded_font_draws_text() {
    let fig = Figure {
        title: "θ τ N·m × − ± ° ×1e-4 ż",
        ..Figure::default()
    };
    let png = rasterise(&render_svg(&fig, 800, 100).unwrap()).unwrap();
    // Without a font resvg draws no text at all.
    let dark = png.pixels().iter().filter(|p| p.red() < 200).count();
    assert!(dark > 200, "{dark} dark pixels");
}

#[test]
fn degenerate_data_draws_and_writes_no_nan() {
    let t = [0.0, 0.1, 0.2, 0.3, 0.4];
    let nan = [f64::NAN; 5];
    let gaps = [1.0, f64::NAN, 2.0, f64::INFINITY, 3.0];
    let constant = [5.0; 5];
    let zeros = [0.0; 5];
    let huge = [1e300, -1e300, 1e308, f64::MAX, -f64::MAX];
    let tiny = [1e-300, -1e-310, 0.0, 5e-324, 1e-320];
    let mut panels = vec![
        Panel::default(),
        Panel {
            series: vec![Series {
                label: "empty",
                x: &[],
                y: &[],
            }],
            hlines: vec![(f64::NAN, "nan line"), (f64::INFINITY, "")],
            equal_aspect: true,
            ..Panel::default()
        },
        Panel {
            series: vec![Series {
                label: "one point",
                x: &[1.0],
                y: &[2.0],
            }],
            equal_aspect: true,
            ..Panel::default()
        },
    ];
    let cases: [(&str, &[f64]); 6] = [
        ("nan", &nan),
        ("gaps", &gaps),
        ("constant", &constant),
        ("zeros", &zeros),
        ("huge", &huge),
        ("tiny", &tiny),
    ];
    for (title, y) in cases {
        panels.push(Panel {
            title,
            series: vec![Series {
                label: title,
                x: &t,
                y,
            }],
            ..Panel::default()
        });
    }
    let fig = Figure {
        title: "",
        panels,
        columns: 0,
    };
    for (columns, w, h) in [(1, 500, 1800), (3, 64, 64)] {
        let fig = Figure {
            columns,
            ..fig.clone()
        };
        let svg = render_svg(&fig, w, h).unwrap();
        assert!(!svg.contains("NaN") && !svg.to_lowercase().contains("inf"));
        rasterise(&svg).unwrap();
    }
    let svg = render_svg(&fig, 500, 1800).unwrap();
    assert_eq!(
        count_text(&svg, "nan line"),
        0,
        "a line that is not drawn is not listed"
    );
    assert_eq!(
        count_text(&svg, "nan"),
        2,
        "title and legend entry of the all-NaN series"
    );
    write_png(&Figure::default(), &temp_path("empty.png"), 200, 100).unwrap();
}

#[test]
fn bad_input_is_a_typed_error() {
    let fig = Figure {
        panels: vec![Panel {
            title: "p",
            series: vec![Series {
                label: "s",
                x: &[0.0, 1.0],
                y: &[0.0],
            }],
            ..Panel::default()
        }],
        ..Figure::default()
    };
    let err = write_png(&fig, &temp_path("mismatch.png"), 300, 200).unwrap_err();
    assert!(matches!(
        err,
        FigureError::LengthMismatch {
            x_len: 2,
            y_len: 1,
            ..
        }
    ));
    let err = write_png(&Figure::default(), &temp_path("tiny.png"), 10, 200).unwrap_err();
    assert!(matches!(err, FigureError::BadSize { width_px: 10, .. }));
    let missing_dir = temp_path("no-such-dir").join("figure.png");
    let err = write_png(&Figure::default(), &missing_dir, 200, 200).unwrap_err();
    assert!(matches!(err, FigureError::Io { .. }), "{err}");
}

/// Leaves `$TMPDIR/h4-figures-sample.{svg,png}` (a stable name) to be looked at.
#[test]
fn sample_figure_for_inspection() {
    let sample = Sample::new();
    let path = std::env::temp_dir().join("h4-figures-sample.png");
    write_png(&sample.figure(), &path, 1400, 1000).unwrap();
}
