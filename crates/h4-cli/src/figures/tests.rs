//! Figures are checked by decoding what was written: size, colour variety, ink where the panels
//! are. `sample_figure_for_inspection` leaves a PNG in the temp dir for a human to look at.
#![allow(clippy::unwrap_used)]

use std::collections::HashSet;
use std::path::PathBuf;

use super::*;

fn temp_png(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("h4-figures-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Width, height and RGB pixels of an 8-bit RGB PNG.
fn decode(path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let file = std::io::BufReader::new(File::open(path).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let pixels = buf[..info.buffer_size()]
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    (info.width, info.height, pixels)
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

/// Four panels in the paper's layout, with synthetic data: two joint errors, plate errors,
/// and a desired-versus-actual path in the X–Z plane; then a torque panel with limits.
struct Sample {
    t: Vec<f64>,
    e1: Vec<f64>,
    e2: Vec<f64>,
    ex: Vec<f64>,
    ey: Vec<f64>,
    ez: Vec<f64>,
    path_x: Vec<f64>,
    path_z: Vec<f64>,
    actual_x: Vec<f64>,
    actual_z: Vec<f64>,
    torques: [Vec<f64>; 4],
}

impl Sample {
    fn new() -> Self {
        let (t, e1) = damped_sine(3.2e-4, 2.5, 0.4, 0.84);
        let (_, e2) = damped_sine(-2.1e-4, 3.1, 0.3, 0.84);
        let (_, ex) = damped_sine(1.5e-4, 2.0, 0.5, 0.84);
        let (_, ey) = damped_sine(0.4e-4, 4.0, 0.5, 0.84);
        let (_, ez) = damped_sine(-0.9e-4, 1.2, 0.6, 0.84);
        // An Adept-like path at z = -0.52 m: up 25 mm, across 300 mm, down (the lift and
        // the descent at constant x, as in the paper's cycle).
        let path: Vec<(f64, f64)> = t
            .iter()
            .map(|t| {
                let s = t / 0.84;
                let smooth = |u: f64| u * u * (3.0 - 2.0 * u);
                let x = -0.15 + 0.3 * smooth(((s - 0.2) / 0.6).clamp(0.0, 1.0));
                let rise = (s / 0.2).min((1.0 - s) / 0.2).clamp(0.0, 1.0);
                (x, -0.52 + 0.025 * smooth(rise))
            })
            .collect();
        let path_x: Vec<f64> = path.iter().map(|p| p.0).collect();
        let path_z: Vec<f64> = path.iter().map(|p| p.1).collect();
        let actual_x = path_x.iter().zip(&ex).map(|(x, e)| x - 40.0 * e).collect();
        let actual_z = path_z.iter().zip(&ez).map(|(z, e)| z + 30.0 * e).collect();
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
            ey,
            ez,
            path_x,
            path_z,
            actual_x,
            actual_z,
        }
    }

    fn figure(&self) -> Figure<'_> {
        let t = &self.t;
        fn series<'a>(label: &'a str, x: &'a [f64], y: &'a [f64]) -> Series<'a> {
            Series { label, x, y }
        }
        Figure {
            title: "Fig. 11 (synthetic): dynamic control, cycle time 0.84 s",
            columns: 2,
            panels: vec![
                Panel {
                    title: "(a) motor angle error θ1",
                    x_label: "t [s]",
                    y_label: "θ1 error [rad]",
                    series: vec![series("θd1 − θ1", t, &self.e1)],
                    ..Panel::default()
                },
                Panel {
                    title: "(b) motor angle error θ2",
                    x_label: "t [s]",
                    y_label: "θ2 error [rad]",
                    series: vec![series("θd2 − θ2", t, &self.e2)],
                    ..Panel::default()
                },
                Panel {
                    title: "(c) travelling plate error",
                    x_label: "t [s]",
                    y_label: "error [m]",
                    series: vec![
                        series("x", t, &self.ex),
                        series("y", t, &self.ey),
                        series("z", t, &self.ez),
                    ],
                    ..Panel::default()
                },
                Panel {
                    title: "(d) travelling plate path, X–Z plane",
                    x_label: "X [m]",
                    y_label: "Z [m]",
                    series: vec![
                        Series {
                            label: "desired",
                            x: &self.path_x,
                            y: &self.path_z,
                        },
                        Series {
                            label: "actual",
                            x: &self.actual_x,
                            y: &self.actual_z,
                        },
                    ],
                    ..Panel::default()
                },
                Panel {
                    title: "motor torque",
                    x_label: "t [s]",
                    y_label: "τ [N·m]",
                    series: vec![
                        series("τ1", t, &self.torques[0]),
                        series("τ2", t, &self.torques[1]),
                        series("τ3", t, &self.torques[2]),
                        series("τ4", t, &self.torques[3]),
                    ],
                    hlines: vec![(14.0, "rated ±14 N·m"), (-14.0, "rated ±14 N·m")],
                    equal_aspect: false,
                },
                Panel {
                    title: "path at equal scale",
                    x_label: "X [m]",
                    y_label: "Z [m]",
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
fn writes_a_png_of_the_requested_size_with_many_colours() {
    let sample = Sample::new();
    let path = temp_png("size.png");
    write_png(&sample.figure(), &path, 900, 1000).unwrap();
    let (w, h, pixels) = decode(&path);
    assert_eq!((w, h), (900, 1000));
    let colours: HashSet<_> = pixels.iter().collect();
    assert!(colours.len() > 50, "only {} colours", colours.len());
    // Each series colour is there.
    for c in &PALETTE[..4] {
        let rgb = [c.0, c.1, c.2];
        assert!(pixels.contains(&rgb), "colour {rgb:?} missing");
    }
}

#[test]
fn every_panel_has_ink() {
    let sample = Sample::new();
    let (w, h) = (800, 900);
    let rgb = render_rgb(&sample.figure(), w, h).unwrap();
    let dark = |x: u32, y: u32| {
        let i = 3 * (y * w + x) as usize;
        rgb[i..i + 3].iter().all(|c| *c < 128)
    };
    // Six panels, two columns, three rows (under the figure title).
    for row in 0..3 {
        for col in 0..2 {
            let (x0, x1) = (col * w / 2, (col + 1) * w / 2);
            let (y0, y1) = (60 + row * (h - 60) / 3, 60 + (row + 1) * (h - 60) / 3);
            let inked = (y0..y1)
                .flat_map(|y| (x0..x1).map(move |x| (x, y)))
                .filter(|(x, y)| dark(*x, *y))
                .count();
            assert!(inked > 500, "panel ({row}, {col}) has {inked} dark pixels");
        }
    }
}

#[test]
fn the_embedded_font_draws_text() {
    let fig = Figure {
        title: "θ τ N·m × − ± ° ×10⁻⁴ 10⁵ ż",
        ..Figure::default()
    };
    let rgb = render_rgb(&fig, 800, 200).unwrap();
    write_png(
        &fig,
        &std::env::temp_dir().join("h4-figures-glyphs.png"),
        800,
        200,
    )
    .unwrap();
    let inked = rgb
        .chunks_exact(3)
        .filter(|p| p.iter().all(|c| *c < 160))
        .count();
    assert!(inked > 200, "{inked} inked pixels");
}

#[test]
fn degenerate_data_draws_without_panicking() {
    let t = [0.0, 0.1, 0.2, 0.3, 0.4];
    let nan = [f64::NAN; 5];
    let gaps = [1.0, f64::NAN, 2.0, f64::INFINITY, 3.0];
    let constant = [5.0; 5];
    let zeros = [0.0; 5];
    let huge = [1e300, -1e300, 1e308, f64::MAX, -f64::MAX];
    let tiny = [1e-300, -1e-310, 0.0, 5e-324, 1e-320];
    fn panel<'a>(title: &'a str, x: &'a [f64], y: &'a [f64]) -> Panel<'a> {
        Panel {
            title,
            series: vec![Series { label: title, x, y }],
            ..Panel::default()
        }
    }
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
        panels.push(panel(title, &t, y));
    }
    let fig = Figure {
        title: "",
        panels,
        columns: 0,
    };
    write_png(&fig, &temp_png("degenerate.png"), 600, 1800).unwrap();
    let fig = Figure { columns: 3, ..fig };
    write_png(&fig, &temp_png("degenerate-small.png"), 64, 64).unwrap();
    write_png(&Figure::default(), &temp_png("empty.png"), 200, 100).unwrap();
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
    let err = write_png(&fig, &temp_png("mismatch.png"), 300, 200).unwrap_err();
    assert!(matches!(
        err,
        FigureError::LengthMismatch {
            x_len: 2,
            y_len: 1,
            ..
        }
    ));
    let err = write_png(&Figure::default(), &temp_png("tiny.png"), 10, 200).unwrap_err();
    assert!(matches!(err, FigureError::BadSize { width_px: 10, .. }));
    let missing_dir = temp_png("no-such-dir").join("figure.png");
    let err = write_png(&Figure::default(), &missing_dir, 200, 200).unwrap_err();
    assert!(matches!(err, FigureError::Io { .. }), "{err}");
}

/// Leaves `$TMPDIR/h4-figures-sample.png` (a stable name) to be looked at.
#[test]
fn sample_figure_for_inspection() {
    let sample = Sample::new();
    let path = std::env::temp_dir().join("h4-figures-sample.png");
    write_png(&sample.figure(), &path, 1400, 1500).unwrap();
    let (w, h, _) = decode(&path);
    assert_eq!((w, h), (1400, 1500));
    let mut four = sample.figure();
    four.panels.truncate(4);
    let path = std::env::temp_dir().join("h4-figures-sample-small.png");
    write_png(&four, &path, 900, 700).unwrap();
}
