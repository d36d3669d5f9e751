//! Line plots as PNG: drawn as SVG with `plotters`, rasterised with `resvg` using the
//! DejaVu Sans font compiled into the binary (so plots look the same on every machine,
//! with no system fonts or libraries needed).

use std::sync::{Arc, OnceLock};

use plotters::prelude::*;

/// The font of every plot (DejaVu Sans, its licence in `assets/LICENSE-DejaVu.txt`).
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// One curve of a plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Drawn dashed (e.g. a reference curve).
    pub dashed: bool,
}

impl Series {
    /// A solid curve.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            points,
            dashed: false,
        }
    }
}

/// A plot with one or more curves on the same axes.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    /// Title above the plot.
    pub title: String,
    /// Label of the x axis (with its unit).
    pub x_label: String,
    /// Label of the y axis (with its unit).
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
}

/// Why a plot could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Nothing finite to draw.
    #[error("plot \"{0}\": no finite points to draw")]
    Empty(String),
    /// The drawing library failed.
    #[error("plot \"{title}\": {message}")]
    Draw {
        /// The plot's title.
        title: String,
        /// What went wrong.
        message: String,
    },
}

const WIDTH: u32 = 1000;
const HEIGHT: u32 = 560;

/// Colours of the curves, in order (colour-blind friendly, Okabe–Ito).
const COLOURS: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

fn range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo > hi {
        return None;
    }
    if hi - lo <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let pad = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        return Some((lo - pad, hi + pad));
    }
    let pad = 0.04 * (hi - lo);
    Some((lo - pad, hi + pad))
}

/// Ticks asked of the y axis.
const Y_TICKS: usize = 10;

/// How the y axis writes its numbers: scaled by an SI prefix that goes into the unit of
/// the label (`VBM (N·m)` with values of 1e8 reads `VBM (MN·m)`, ticks `150`), with as
/// many decimals as the tick step needs: `1.6` and `0.8`, not `1.600e0` and `8.000e-1`.
#[derive(Debug, Clone, PartialEq)]
struct Axis {
    /// The label with the prefixed unit.
    label: String,
    /// 10^exponent divides every value.
    exponent: i32,
    /// Decimals of a tick.
    decimals: usize,
}

impl Axis {
    /// The axis of values from `lo` to `hi` with the label `label` (its unit in the last
    /// parentheses: `F_z (N)`).
    fn of(lo: f64, hi: f64, label: &str) -> Axis {
        let scale = lo.abs().max(hi.abs());
        let unit = label
            .rfind('(')
            .filter(|_| label.ends_with(')'))
            .map(|i| (i, &label[i + 1..label.len() - 1]));
        // a prefix only on a unit that takes one, and only past 1000 or below 0.01
        let prefixable = unit.is_some_and(|(_, u)| {
            !u.is_empty() && !u.contains(',') && !u.starts_with("deg") && !u.contains('/')
        });
        let raw = if scale > 0.0 && scale.is_finite() {
            scale.log10().floor() as i32
        } else {
            0
        };
        let exponent = if prefixable && !(-2..3).contains(&raw) {
            (raw.div_euclid(3) * 3).clamp(-12, 12)
        } else {
            0
        };
        let label = match (unit, prefix(exponent)) {
            (Some((i, u)), p) if !p.is_empty() => format!("{}({p}{u})", &label[..i]),
            _ => label.to_string(),
        };
        // the tick step plotters takes is about (hi − lo) / Y_TICKS, rounded to 1, 2, 5
        let step = (hi - lo).abs() / Y_TICKS as f64 / 10f64.powi(exponent);
        let decimals = if step > 0.0 && step.is_finite() {
            (-(step.log10().floor()) as i32).clamp(0, 6) as usize
        } else {
            1
        };
        Axis {
            label,
            exponent,
            decimals,
        }
    }

    /// The text of the tick at `v`.
    fn tick(&self, v: f64) -> String {
        let x = v / 10f64.powi(self.exponent);
        let text = format!("{x:.*}", self.decimals);
        // no "-0" for a zero that round-off made negative
        if text
            .trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            text.trim_start_matches('-').to_string()
        } else {
            text
        }
    }
}

/// The SI prefix of 10^exponent (a multiple of 3).
fn prefix(exponent: i32) -> &'static str {
    match exponent {
        12 => "T",
        9 => "G",
        6 => "M",
        3 => "k",
        -3 => "m",
        -6 => "µ",
        -9 => "n",
        -12 => "p",
        _ => "",
    }
}

impl LinePlot {
    /// The plot as an SVG document.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        let err = |e: &dyn std::fmt::Display| PlotError::Draw {
            title: self.title.clone(),
            message: e.to_string(),
        };
        let all = || self.series.iter().flat_map(|s| s.points.iter());
        let (x0, x1) = range(all().map(|p| p.0)).ok_or(PlotError::Empty(self.title.clone()))?;
        let (y0, y1) = range(all().map(|p| p.1)).ok_or(PlotError::Empty(self.title.clone()))?;
        let axis = Axis::of(y0, y1, &self.y_label);
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| err(&e))?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&self.title, ("sans-serif", 22))
                .margin(14)
                .x_label_area_size(48)
                .y_label_area_size(90)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .x_desc(self.x_label.as_str())
                .y_desc(axis.label.as_str())
                .label_style(("sans-serif", 15))
                .axis_desc_style(("sans-serif", 17))
                .light_line_style(RGBColor(235, 235, 235))
                .y_labels(Y_TICKS)
                .y_label_formatter(&|v| axis.tick(*v))
                .draw()
                .map_err(|e| err(&e))?;
            for (k, s) in self.series.iter().enumerate() {
                let colour = COLOURS[k % COLOURS.len()];
                let style = ShapeStyle {
                    color: colour.to_rgba(),
                    filled: false,
                    stroke_width: 2,
                };
                let points: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .collect();
                let drawn = if s.dashed {
                    chart.draw_series(DashedLineSeries::new(points, 8, 5, style))
                } else {
                    chart.draw_series(LineSeries::new(points, style))
                };
                drawn
                    .map_err(|e| err(&e))?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 22, y)], colour.stroke_width(2))
                    });
            }
            if self.series.len() > 1 || self.series.iter().any(|s| !s.name.is_empty()) {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperRight)
                    .background_style(WHITE.mix(0.85))
                    .border_style(RGBColor(160, 160, 160))
                    .label_font(("sans-serif", 15))
                    .draw()
                    .map_err(|e| err(&e))?;
            }
            root.present().map_err(|e| err(&e))?;
        }
        Ok(svg)
    }

    /// The plot as PNG bytes.
    pub fn to_png(&self) -> Result<Vec<u8>, PlotError> {
        let svg = self.to_svg()?;
        let err = |message: String| PlotError::Draw {
            title: self.title.clone(),
            message,
        };
        let mut options = resvg::usvg::Options {
            fontdb: font_database(),
            font_family: "DejaVu Sans".to_string(),
            ..resvg::usvg::Options::default()
        };
        options.font_family = "DejaVu Sans".to_string();
        let tree = resvg::usvg::Tree::from_str(&svg, &options).map_err(|e| err(e.to_string()))?;
        let mut pixmap = resvg::tiny_skia::Pixmap::new(WIDTH, HEIGHT)
            .ok_or_else(|| err("cannot allocate the image".to_string()))?;
        resvg::render(
            &tree,
            resvg::tiny_skia::Transform::identity(),
            &mut pixmap.as_mut(),
        );
        pixmap.encode_png().map_err(|e| err(e.to_string()))
    }
}

fn font_database() -> Arc<resvg::usvg::fontdb::Database> {
    static DB: OnceLock<Arc<resvg::usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_font_data(FONT.to_vec());
        db.set_sans_serif_family("DejaVu Sans");
        db.set_serif_family("DejaVu Sans");
        Arc::new(db)
    })
    .clone()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_plain_numbers_with_the_prefix_in_the_unit() {
        let a = Axis::of(0.0, 1.8, "|heave| (m/m), |pitch| (deg/m)");
        assert_eq!(a.label, "|heave| (m/m), |pitch| (deg/m)");
        assert_eq!((a.tick(1.6), a.tick(0.8)), ("1.6".into(), "0.8".into()));
        let a = Axis::of(-2.0e8, 1.5e8, "VBM (N·m)");
        assert_eq!(a.label, "VBM (MN·m)");
        assert_eq!(a.tick(1.5e8), "150");
        assert_eq!(a.tick(-5.0e7), "-50");
        let a = Axis::of(-3.0e5, 2.0e5, "F_z (N)");
        assert_eq!(a.label, "F_z (kN)");
        assert_eq!(a.tick(1.5e5), "150");
        let a = Axis::of(-0.004, 0.003, "roll (rad)");
        assert_eq!(a.label, "roll (mrad)");
        assert_eq!(a.tick(0.0025), "2.5");
        let a = Axis::of(-3.0, 2.0, "pitch (deg)");
        assert_eq!(
            (a.label.as_str(), a.tick(1.5)),
            ("pitch (deg)", "1.5".into())
        );
        assert_eq!(a.tick(-1e-17), "0.0");
    }

    #[test]
    fn png_has_the_size_and_is_not_blank() {
        let plot = LinePlot {
            title: "heave".into(),
            x_label: "t (s)".into(),
            y_label: "z (m)".into(),
            series: vec![
                Series::new(
                    "a",
                    (0..100)
                        .map(|i| (i as f64, (i as f64 / 10.0).sin()))
                        .collect(),
                ),
                Series::new("b", vec![(0.0, 0.0), (99.0, 0.5)]),
            ],
        };
        let png = plot.to_png().unwrap();
        assert_eq!(&png[1..4], b"PNG");
        // IHDR width and height
        assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), WIDTH);
        assert_eq!(u32::from_be_bytes(png[20..24].try_into().unwrap()), HEIGHT);
        let svg = plot.to_svg().unwrap();
        assert!(svg.contains("<text") && svg.contains("heave"));
    }

    #[test]
    fn empty_plot_is_an_error() {
        let plot = LinePlot {
            title: "nothing".into(),
            x_label: String::new(),
            y_label: String::new(),
            series: vec![Series::new("nan", vec![(f64::NAN, 1.0)])],
        };
        assert!(matches!(plot.to_png(), Err(PlotError::Empty(_))));
    }
}
