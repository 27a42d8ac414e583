//! Line plots (PNG or SVG, chosen by the file extension) for force–overlap loops and
//! stress–strain curves. Text uses the bundled DejaVu Sans font (see DejaVuSans-LICENSE.txt),
//! so no system font library is needed.

use std::path::Path;
use std::sync::Once;

use plotters::coord::ranged1d::Ranged;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::output::write_via_temporary;

pub mod labels;
pub mod ticks;

static FONT: &[u8] = include_bytes!("DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// One curve of a plot.
#[derive(Clone, Debug)]
pub struct Series {
    /// The curve's name in the legend.
    pub label: String,
    /// The (x, y) points, drawn joined in this order.
    pub points: Vec<(f64, f64)>,
}

/// A plot: axes labels with units, a title, curves.
#[derive(Clone, Debug)]
pub struct Figure {
    /// Title above the plot.
    pub title: String,
    /// Label of the x axis, with its unit.
    pub x_label: String,
    /// Label of the y axis, with its unit.
    pub y_label: String,
    /// The curves, coloured in turn from a six-colour palette.
    pub series: Vec<Series>,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
];

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1e-30)
    };
    // Unpadded where the padding overflows (values near f64::MAX).
    if (lo - pad).is_finite() && (hi + pad).is_finite() {
        (lo - pad, hi + pad)
    } else {
        (lo, hi)
    }
}

/// How [`save_styled`] draws a figure; the default is what [`save`] draws.
#[derive(Clone, Debug, PartialEq)]
pub struct Style {
    /// Logarithmic x axis (points with x ≤ 0 are left out).
    pub log_x: bool,
    /// Logarithmic y axis (points with y ≤ 0 are left out).
    pub log_y: bool,
    /// Palette index of each series (default: the series index).
    pub colors: Option<Vec<usize>>,
    /// Indices of the series drawn dashed.
    pub dashed: Vec<usize>,
    /// Indices of the series drawn as markers (circles) instead of lines.
    pub markers: Vec<usize>,
    /// Image size in pixels.
    pub size: (u32, u32),
    /// Legend in the lower right corner instead of the upper left (for curves that rise
    /// steeply first, such as density against pressure).
    pub legend_lower_right: bool,
}

impl Default for Style {
    fn default() -> Self {
        Style {
            log_x: false,
            log_y: false,
            colors: None,
            dashed: Vec::new(),
            markers: Vec::new(),
            size: (960, 640),
            legend_lower_right: false,
        }
    }
}

/// A linear axis with the tick positions of [`ticks`] (plotters would choose its own).
struct TickedAxis {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl Ranged for TickedAxis {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        // Halved so that the span of values near f64::MAX does not overflow.
        let t = if self.hi > self.lo {
            (v / 2.0 - self.lo / 2.0) / (self.hi / 2.0 - self.lo / 2.0)
        } else {
            0.5
        };
        limit.0 + ((limit.1 - limit.0) as f64 * t).round() as i32
    }

    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.max_num_points() == 0 {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// About this many ticks per axis.
const TICKS: usize = 8;

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    fig: &Figure,
    style: &Style,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    // A logarithmic y axis is drawn as log10(y) with 10^v tick labels; a linear axis whose values
    // are large or small is drawn in units of 10^n, written once in its label.
    let raw: Vec<Vec<(f64, f64)>> = fig
        .series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .filter(|p| !style.log_y || p.1 > 0.0)
                .filter(|p| !style.log_x || p.0 > 0.0)
                .map(|&(x, y)| {
                    (
                        if style.log_x { x.log10() } else { x },
                        if style.log_y { y.log10() } else { y },
                    )
                })
                .collect()
        })
        .collect();
    let xs = range(raw.iter().flat_map(|s| s.iter().map(|p| p.0)));
    let ys = range(raw.iter().flat_map(|s| s.iter().map(|p| p.1)));
    let x_axis = (!style.log_x).then(|| ticks::LinearAxis::new(xs.0, xs.1, TICKS));
    let y_axis = (!style.log_y).then(|| ticks::LinearAxis::new(ys.0, ys.1, TICKS));
    let fx = x_axis.as_ref().map_or(1.0, |a| 10f64.powi(-a.exponent));
    let fy = y_axis.as_ref().map_or(1.0, |a| 10f64.powi(-a.exponent));
    let series: Vec<Vec<(f64, f64)>> = raw
        .iter()
        .map(|s| s.iter().map(|&(x, y)| (x * fx, y * fy)).collect())
        .collect();
    let y_ticks = match &y_axis {
        Some(a) => a.ticks.clone(),
        None => ticks::log_ticks(ys.0, ys.1),
    };
    let x_ticks = match &x_axis {
        Some(a) => a.ticks.clone(),
        None => ticks::log_ticks(xs.0, xs.1),
    };
    let x_tick = |v: &f64| match &x_axis {
        Some(a) => a.label(*v),
        None => ticks::log_label(*v),
    };
    let y_tick = |v: &f64| match &y_axis {
        Some(a) => a.label(*v),
        None => ticks::log_label(*v),
    };
    let x_desc = x_axis
        .as_ref()
        .map_or(fig.x_label.clone(), |a| a.describe(&fig.x_label));
    let y_desc = y_axis
        .as_ref()
        .map_or(fig.y_label.clone(), |a| a.describe(&fig.y_label));
    let mut chart = ChartBuilder::on(&root)
        .caption(&fig.title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(52)
        .y_label_area_size(72)
        .build_cartesian_2d(
            TickedAxis {
                lo: xs.0 * fx,
                hi: xs.1 * fx,
                ticks: x_ticks,
            },
            TickedAxis {
                lo: ys.0 * fy,
                hi: ys.1 * fy,
                ticks: y_ticks,
            },
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(&x_desc)
        .y_desc(&y_desc)
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .x_label_formatter(&x_tick)
        .y_label_formatter(&y_tick)
        .draw()
        .map_err(err)?;
    for (k, s) in fig.series.iter().enumerate() {
        let c = style
            .colors
            .as_ref()
            .and_then(|c| c.get(k).copied())
            .unwrap_or(k);
        let color = PALETTE[c % PALETTE.len()];
        let points = series[k].iter().copied();
        let drawn = if style.markers.contains(&k) {
            chart
                .draw_series(points.map(|p| Circle::new(p, 4, color.filled())))
                .map_err(err)?
        } else if style.dashed.contains(&k) {
            chart
                .draw_series(DashedLineSeries::new(points, 8, 5, color.stroke_width(2)))
                .map_err(err)?
        } else {
            chart
                .draw_series(LineSeries::new(points, color.stroke_width(2)))
                .map_err(err)?
        };
        let dashed = style.dashed.contains(&k);
        if style.markers.contains(&k) {
            drawn
                .label(s.label.clone())
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
        } else {
            drawn.label(s.label.clone()).legend(move |(x, y)| {
                let width = if dashed { 8 } else { 20 };
                PathElement::new(vec![(x, y), (x + width, y)], color.stroke_width(2))
            });
        }
    }
    if fig.series.len() > 1 || fig.series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(if style.legend_lower_right {
                SeriesLabelPosition::LowerRight
            } else {
                SeriesLabelPosition::UpperLeft
            })
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Write `fig` to `path` (`.png` or `.svg`), whole or not at all.
pub fn save(fig: &Figure, path: &Path) -> Result<(), String> {
    save_styled(fig, path, &Style::default())
}

/// [`save`] with a [`Style`].
pub fn save_styled(fig: &Figure, path: &Path, style: &Style) -> Result<(), String> {
    register_font();
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let size = style.size;
    write_via_temporary(path, |tmp| match ext.as_str() {
        "png" => draw(
            BitMapBackend::new(tmp, size).into_drawing_area(),
            fig,
            style,
        ),
        "svg" => draw(SVGBackend::new(tmp, size).into_drawing_area(), fig, style),
        other => Err(format!(
            "unsupported plot format '.{other}' (supported: .png, .svg)"
        )),
    })
}
