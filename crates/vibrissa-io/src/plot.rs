//! Plots as PNG or SVG, chosen by the file extension, written atomically: line and scatter plots of
//! named series ([`LinePlot`]) and heatmaps with a colour bar ([`Heatmap`], NaN cells white), for the
//! spectra, spectrograms and detection maps of the paper (Fig. 8–10).
//!
//! Text is drawn with the DejaVu Sans font shipped by the `dejavu` crate (registered once, so no
//! system font is needed); PNG images are rendered into memory and encoded by the `image` crate.

use crate::atomic::write_bytes_atomic;
use crate::error::IoError;
use crate::table::extension;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use std::path::Path;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Style {
    /// A polyline through the points (broken at non-finite values).
    #[default]
    Line,
    /// A disk at each point.
    Points,
}

/// One named series of (x, y) points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates, as many as `x`.
    pub y: Vec<f64>,
    /// Line or points.
    pub style: Style,
}

impl Series {
    /// A line series.
    pub fn line(name: &str, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            name: name.to_string(),
            x,
            y,
            style: Style::Line,
        }
    }

    /// A scatter series.
    pub fn points(name: &str, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            name: name.to_string(),
            x,
            y,
            style: Style::Points,
        }
    }
}

/// A line/scatter plot. Axis labels should carry units (`time (s)`, `PSD (N² m²/Hz)`).
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    /// Title above the plot (may be empty).
    pub title: String,
    /// Label of the x axis, with its unit.
    pub x_label: String,
    /// Label of the y axis, with its unit.
    pub y_label: String,
    /// The series, drawn in order with the colours of a fixed palette.
    pub series: Vec<Series>,
    /// Logarithmic x axis (non-positive x are then left out).
    pub log_x: bool,
    /// Logarithmic y axis (non-positive y are then left out).
    pub log_y: bool,
    /// Dashed vertical marker lines at these x.
    pub vlines: Vec<f64>,
    /// Dashed horizontal marker lines at these y.
    pub hlines: Vec<f64>,
    /// Image size in pixels (width, height).
    pub size: (u32, u32),
}

impl LinePlot {
    /// An empty 900 × 600 linear plot with these labels.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            series: Vec::new(),
            log_x: false,
            log_y: false,
            vlines: Vec::new(),
            hlines: Vec::new(),
            size: (900, 600),
        }
    }

    /// Adds a series (builder style).
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
}

/// A heatmap of z over a grid of cell centres, with a colour bar. NaN (and, with `log_z`,
/// non-positive) cells are drawn white.
#[derive(Debug, Clone, PartialEq)]
pub struct Heatmap {
    /// Title above the plot (may be empty).
    pub title: String,
    /// Label of the x axis, with its unit.
    pub x_label: String,
    /// Label of the y axis, with its unit.
    pub y_label: String,
    /// Label of the colour bar, with the unit of z (`τ (ms)`, `PSD (N² m²/Hz)`).
    pub z_label: String,
    /// Cell centres along x, increasing (nx values).
    pub x: Vec<f64>,
    /// Cell centres along y, increasing (ny values).
    pub y: Vec<f64>,
    /// Values, row by row: `z[iy * nx + ix]` (ny·nx values); a spectrogram's `sxx[i_f][i_t]`
    /// flattened with y = f and x = t.
    pub z: Vec<f64>,
    /// Colour by log₁₀ z (the colour bar is then labelled log₁₀ of `z_label`).
    pub log_z: bool,
    /// Dashed vertical marker lines at these x (contact instants, say).
    pub vlines: Vec<f64>,
    /// Colour range (low, high) in the units of z (of log₁₀ z with `log_z`), so that several maps
    /// share one colour code; values outside take the end colours. `None`: the range of the finite
    /// values.
    pub z_range: Option<(f64, f64)>,
    /// Series drawn over the map (measured points over a computed map, say), in the palette colours
    /// of [`LinePlot`], with a legend when named.
    pub overlay: Vec<Series>,
    /// Image size in pixels (width, height).
    pub size: (u32, u32),
}

impl Heatmap {
    /// A 900 × 600 heatmap with linear colours.
    pub fn new(
        title: &str,
        x_label: &str,
        y_label: &str,
        z_label: &str,
        x: Vec<f64>,
        y: Vec<f64>,
        z: Vec<f64>,
    ) -> Self {
        Self {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            z_label: z_label.to_string(),
            x,
            y,
            z,
            log_z: false,
            vlines: Vec::new(),
            z_range: None,
            overlay: Vec::new(),
            size: (900, 600),
        }
    }
}

const FONT: &str = "sans-serif";

fn register_font() -> Result<(), String> {
    static ONCE: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    ONCE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
            .map_err(|_| "the DejaVu Sans font could not be loaded".to_string())
    })
    .clone()
}

enum Format {
    Png,
    Svg,
}

fn format_of(path: &Path) -> Result<Format, IoError> {
    match extension(path).as_deref() {
        Some("png") => Ok(Format::Png),
        Some("svg") => Ok(Format::Svg),
        _ => Err(IoError::Extension {
            path: path.to_path_buf(),
            expected: ".png or .svg",
        }),
    }
}

/// The drawing operations of the plots, over either backend (object-safe, so one closure serves both).
trait DrawTarget {
    fn line_plot(&self, p: &LinePlot) -> Result<(), String>;
    fn heatmap(&self, p: &Heatmap) -> Result<(), String>;
}

impl<DB: DrawingBackend> DrawTarget for DrawingArea<DB, Shift> {
    fn line_plot(&self, p: &LinePlot) -> Result<(), String> {
        draw_line_plot(self, p)
    }
    fn heatmap(&self, p: &Heatmap) -> Result<(), String> {
        draw_heatmap(self, p)
    }
}

type Draw<'a> = &'a dyn Fn(&dyn DrawTarget) -> Result<(), String>;

/// Renders with `draw` into a PNG or an SVG (by the extension of `path`) and writes it atomically.
fn render(path: &Path, size: (u32, u32), draw: Draw<'_>) -> Result<(), IoError> {
    let fmt_err = |detail: String| IoError::Format {
        path: path.to_path_buf(),
        detail: format!("cannot draw the plot: {detail}"),
    };
    let format = format_of(path)?;
    register_font().map_err(fmt_err)?;
    let (w, h) = size;
    if !(16..=20_000).contains(&w) || !(16..=20_000).contains(&h) {
        return Err(fmt_err(format!(
            "image size {w}x{h} outside 16..=20000 pixels"
        )));
    }
    match format {
        Format::Png => {
            let mut buf = vec![0u8; w as usize * h as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
                draw(&root).map_err(fmt_err)?;
                root.present().map_err(|e| fmt_err(e.to_string()))?;
            }
            let mut png = Vec::new();
            image::ImageEncoder::write_image(
                image::codecs::png::PngEncoder::new(&mut png),
                &buf,
                w,
                h,
                image::ExtendedColorType::Rgb8,
            )
            .map_err(|e| fmt_err(e.to_string()))?;
            write_bytes_atomic(path, &png)
        }
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                draw(&root).map_err(fmt_err)?;
                root.present().map_err(|e| fmt_err(e.to_string()))?;
            }
            write_bytes_atomic(path, svg.as_bytes())
        }
    }
}

/// Saves a line/scatter plot as PNG or SVG (by the extension of `path`), atomically.
///
/// # Errors
/// [`IoError::Extension`] for another extension; [`IoError::Format`] when a series has x and y of
/// different lengths or the plot cannot be drawn; [`IoError::Os`] when the file cannot be written.
pub fn save_line_plot(path: &Path, plot: &LinePlot) -> Result<(), IoError> {
    if let Some(s) = plot.series.iter().find(|s| s.x.len() != s.y.len()) {
        return Err(IoError::Format {
            path: path.to_path_buf(),
            detail: format!(
                "series '{}' has {} x and {} y values",
                s.name,
                s.x.len(),
                s.y.len()
            ),
        });
    }
    render(path, plot.size, &|t| t.line_plot(plot))
}

/// Saves a heatmap with its colour bar as PNG or SVG (by the extension of `path`), atomically.
///
/// # Errors
/// [`IoError::Format`] when `z` does not have `x.len()·y.len()` values, a centre axis is empty or
/// not increasing, or the plot cannot be drawn; as [`save_line_plot`] otherwise.
pub fn save_heatmap(path: &Path, map: &Heatmap) -> Result<(), IoError> {
    let bad = |detail: String| IoError::Format {
        path: path.to_path_buf(),
        detail,
    };
    if map.x.is_empty() || map.y.is_empty() || map.z.len() != map.x.len() * map.y.len() {
        return Err(bad(format!(
            "heatmap needs nx·ny = {}·{} values, got {}",
            map.x.len(),
            map.y.len(),
            map.z.len()
        )));
    }
    for (name, c) in [("x", &map.x), ("y", &map.y)] {
        if c.iter().any(|v| !v.is_finite()) || c.windows(2).any(|w| w[1] <= w[0]) {
            return Err(bad(format!(
                "heatmap {name} centres must be finite and increasing"
            )));
        }
    }
    render(path, map.size, &|t| t.heatmap(map))
}

/// The range of the finite (and, on a log axis, positive) values, widened by 5 % (log: in decades);
/// a degenerate range is widened around its value.
fn axis_range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return if log { (1.0, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        let (a, b) = (lo.log10(), hi.log10());
        let pad = if b > a { 0.05 * (b - a) } else { 0.5 };
        (10f64.powf(a - pad), 10f64.powf(b + pad))
    } else {
        let pad = if hi > lo {
            0.05 * (hi - lo)
        } else {
            0.5 * lo.abs().max(1e-300)
        };
        (lo - pad, hi + pad)
    }
}

/// Tick labels in a compact form: up to 3 significant digits, plain for moderate magnitudes,
/// scientific (`2.5e-15`) otherwise.
fn tick(v: &f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if (1e-2..1e4).contains(&a) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        let s = format!("{v:.2e}");
        match s.split_once('e') {
            Some((m, e)) => {
                let m = if m.contains('.') {
                    m.trim_end_matches('0').trim_end_matches('.')
                } else {
                    m
                };
                format!("{m}e{e}")
            }
            None => s,
        }
    }
}

/// [`tick`] on an axis spanning `span`: a value below 1e-9 of the span is rounding noise of the
/// tick positions (−2.2e-16 for 0) and is labelled 0.
fn tick_on(span: f64) -> impl Fn(&f64) -> String {
    move |v: &f64| {
        if v.abs() < 1e-9 * span.abs() {
            "0".into()
        } else {
            tick(v)
        }
    }
}

fn palette(i: usize) -> RGBColor {
    const C: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(23, 190, 207),
    ];
    C[i % C.len()]
}

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

fn draw_line_plot<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    p: &LinePlot,
) -> Result<(), String> {
    let xs = p.series.iter().flat_map(|s| s.x.iter().copied());
    let ys = p.series.iter().flat_map(|s| s.y.iter().copied());
    let (x0, x1) = axis_range(xs.chain(p.vlines.iter().copied()), p.log_x);
    let (y0, y1) = axis_range(ys.chain(p.hlines.iter().copied()), p.log_y);
    match (p.log_x, p.log_y) {
        (false, false) => line_chart(root, p, x0..x1, y0..y1, (x0, x1, y0, y1)),
        (true, false) => line_chart(root, p, (x0..x1).log_scale(), y0..y1, (x0, x1, y0, y1)),
        (false, true) => line_chart(root, p, x0..x1, (y0..y1).log_scale(), (x0, x1, y0, y1)),
        (true, true) => line_chart(
            root,
            p,
            (x0..x1).log_scale(),
            (y0..y1).log_scale(),
            (x0, x1, y0, y1),
        ),
    }
}

fn line_chart<DB, X, Y>(
    root: &DrawingArea<DB, Shift>,
    p: &LinePlot,
    x: X,
    y: Y,
    bounds: (f64, f64, f64, f64),
) -> Result<(), String>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let (x0, x1, y0, y1) = bounds;
    // On a linear axis a tick within rounding of 0 is 0 (not "−1.11e-16"); a log axis has no 0.
    let x_tick = tick_on(if p.log_x { 0.0 } else { x1 - x0 });
    let y_tick = tick_on(if p.log_y { 0.0 } else { y1 - y0 });
    root.fill(&WHITE).map_err(err)?;
    let mut chart = ChartBuilder::on(root)
        .caption(&p.title, (FONT, 22))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x, y)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .x_label_formatter(&x_tick)
        .y_label_formatter(&y_tick)
        .x_labels(if p.log_x { 6 } else { 10 })
        .y_labels(if p.log_y { 6 } else { 10 })
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .draw()
        .map_err(err)?;
    let keep = |vx: f64, vy: f64| {
        vx.is_finite() && vy.is_finite() && (!p.log_x || vx > 0.0) && (!p.log_y || vy > 0.0)
    };
    draw_all_series(&mut chart, &p.series, &keep)?;
    let marker = BLACK.mix(0.7).stroke_width(1);
    for &v in p.vlines.iter().filter(|v| keep(**v, y0)) {
        chart
            .draw_series(DashedLineSeries::new(vec![(v, y0), (v, y1)], 6, 4, marker))
            .map_err(err)?;
    }
    for &h in p.hlines.iter().filter(|h| keep(x0, **h)) {
        chart
            .draw_series(DashedLineSeries::new(vec![(x0, h), (x1, h)], 6, 4, marker))
            .map_err(err)?;
    }
    draw_legend(&mut chart, &p.series)
}

/// Draws each series in its palette colour; `keep` says which points can be drawn.
fn draw_all_series<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    series: &[Series],
    keep: &dyn Fn(f64, f64) -> bool,
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for (i, s) in series.iter().enumerate() {
        let color = palette(i);
        let style = s.style;
        let legend = move |(lx, ly): (i32, i32)| match style {
            Style::Line => {
                PathElement::new(vec![(lx, ly), (lx + 20, ly)], color.stroke_width(2)).into_dyn()
            }
            Style::Points => Circle::new((lx + 10, ly), 3, color.filled()).into_dyn(),
        };
        let mut labelled = s.name.is_empty();
        match s.style {
            Style::Line => {
                // One polyline per run of drawable points; the first carries the legend entry.
                let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
                for (&vx, &vy) in s.x.iter().zip(&s.y) {
                    if keep(vx, vy) {
                        runs.last_mut().expect("non-empty").push((vx, vy));
                    } else if !runs.last().expect("non-empty").is_empty() {
                        runs.push(Vec::new());
                    }
                }
                for run in runs.into_iter().filter(|r| !r.is_empty()) {
                    // Segment by segment: plotters strokes a polyline wider than 1 px with
                    // mitred joins, and at a one-sample spike the mitre's tip lies far past the
                    // point, over the title and out of the image (plotters-rs/plotters#549).
                    // Separate segments have no joins.
                    let segments = run.windows(2).map(|pair| {
                        PathElement::new(vec![pair[0], pair[1]], color.stroke_width(2))
                    });
                    let a = chart.draw_series(segments).map_err(err)?;
                    if !labelled {
                        a.label(s.name.as_str()).legend(legend);
                        labelled = true;
                    }
                }
            }
            Style::Points => {
                let pts: Vec<(f64, f64)> =
                    s.x.iter()
                        .zip(&s.y)
                        .map(|(a, b)| (*a, *b))
                        .filter(|(a, b)| keep(*a, *b))
                        .collect();
                let a = chart
                    .draw_series(pts.into_iter().map(|q| Circle::new(q, 3, color.filled())))
                    .map_err(err)?;
                if !labelled {
                    a.label(s.name.as_str()).legend(legend);
                }
            }
        }
    }
    Ok(())
}

/// The legend box, when any series is named.
fn draw_legend<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    series: &[Series],
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    if series.iter().any(|s| !s.name.is_empty()) {
        chart
            .configure_series_labels()
            .label_font((FONT, 14))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

/// Cell edges from increasing centres: midpoints inside, half a step beyond the ends.
fn edges(c: &[f64]) -> Vec<f64> {
    if c.len() == 1 {
        return vec![c[0] - 0.5, c[0] + 0.5];
    }
    let n = c.len();
    let mut e = Vec::with_capacity(n + 1);
    e.push(c[0] - (c[1] - c[0]) / 2.0);
    for w in c.windows(2) {
        e.push((w[0] + w[1]) / 2.0);
    }
    e.push(c[n - 1] + (c[n - 1] - c[n - 2]) / 2.0);
    e
}

fn draw_heatmap<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    m: &Heatmap,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let value = |v: f64| {
        if m.log_z {
            if v > 0.0 { v.log10() } else { f64::NAN }
        } else {
            v
        }
    };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in m.z.iter().map(|&v| value(v)).filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if let Some((a, b)) = m.z_range {
        (lo, hi) = (a, b);
    }
    if !(lo.is_finite() && hi.is_finite()) || lo > hi {
        (lo, hi) = (0.0, 1.0);
    } else if lo == hi {
        (lo, hi) = (lo - 0.5, hi + 0.5);
    }
    let bar_width = 130.min(root.dim_in_pixel().0 / 3);
    let (main, bar) = root.split_horizontally(root.dim_in_pixel().0 - bar_width);
    let ex = edges(&m.x);
    let ey = edges(&m.y);
    let (x0, x1) = (ex[0], ex[ex.len() - 1]);
    let (y0, y1) = (ey[0], ey[ey.len() - 1]);
    let mut chart = ChartBuilder::on(&main)
        .caption(&m.title, (FONT, 22))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(m.x_label.as_str())
        .y_desc(m.y_label.as_str())
        .x_label_formatter(&tick_on(x1 - x0))
        .y_label_formatter(&tick_on(y1 - y0))
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .draw()
        .map_err(err)?;
    let nx = m.x.len();
    let color = |v: f64| -> RGBColor {
        if v.is_finite() {
            ViridisRGB::get_color_normalized(v, lo, hi)
        } else {
            WHITE
        }
    };
    chart
        .draw_series((0..m.y.len()).flat_map(|iy| {
            let (ex, ey) = (&ex, &ey);
            (0..nx).map(move |ix| {
                let v = value(m.z[iy * nx + ix]);
                Rectangle::new(
                    [(ex[ix], ey[iy]), (ex[ix + 1], ey[iy + 1])],
                    color(v).filled(),
                )
            })
        }))
        .map_err(err)?;
    let marker = BLACK.stroke_width(1);
    for &v in m.vlines.iter().filter(|v| v.is_finite()) {
        chart
            .draw_series(DashedLineSeries::new(vec![(v, y0), (v, y1)], 6, 4, marker))
            .map_err(err)?;
    }
    let inside = |a: f64, b: f64| (x0..=x1).contains(&a) && (y0..=y1).contains(&b);
    draw_all_series(&mut chart, &m.overlay, &inside)?;
    draw_legend(&mut chart, &m.overlay)?;
    // The colour bar: 256 bands from lo to hi.
    let label = if m.log_z {
        format!("log10 {}", m.z_label)
    } else {
        m.z_label.clone()
    };
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(15 + 30)
        .margin_bottom(15 + 50)
        .margin_left(5)
        .margin_right(5)
        .right_y_label_area_size(100)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(err)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(label.as_str())
        .y_label_formatter(&tick_on(hi - lo))
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .draw()
        .map_err(err)?;
    let n = 256;
    let step = (hi - lo) / n as f64;
    cb.draw_series((0..n).map(|k| {
        let a = lo + k as f64 * step;
        Rectangle::new([(0.0, a), (1.0, a + step)], color(a + step / 2.0).filled())
    }))
    .map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_round_noise_to_zero_on_the_axis_scale() {
        // The Fig. 10 phase axis (−1 to 1) put a tick at −2.22e-16 instead of 0.
        assert_eq!(tick(&-2.220446049250313e-16), "-2.22e-16");
        assert_eq!(tick_on(2.0)(&-2.220446049250313e-16), "0");
        assert_eq!(tick_on(1.8)(&0.2), "0.2");
        // A small value on a small axis keeps its digits, and a log axis (span 0 here) keeps all.
        assert_eq!(tick_on(1e-7)(&2.5e-8), "2.5e-8");
        assert_eq!(tick_on(0.0)(&1e-20), "1e-20");
    }

    fn dir(test: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("vibrissa-plot-{test}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn sample_plot(log: bool) -> LinePlot {
        let x: Vec<f64> = (1..200).map(|i| i as f64 * 5.0).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|f| 1e-14 / (1.0 + (f / 300.0f64).powi(2)))
            .collect();
        let mut p = LinePlot::new("PSD", "frequency (Hz)", "PSD (N² m²/Hz)")
            .with(Series::line("contact", x.clone(), y.clone()))
            .with(Series::points(
                "free",
                x.iter().step_by(10).copied().collect(),
                y.iter().step_by(10).map(|v| v / 2.0).collect(),
            ));
        p.log_x = log;
        p.log_y = log;
        p.vlines = vec![80.0, 1000.0];
        p.hlines = vec![1e-15];
        // A NaN and a non-positive value must be skipped, not break the plot.
        p.series[0].y[5] = f64::NAN;
        p.series[0].y[6] = 0.0;
        p
    }

    #[test]
    fn line_plots_are_valid_png_and_svg() {
        let d = dir("line");
        for log in [false, true] {
            let png = d.join(format!("line{log}.png"));
            save_line_plot(&png, &sample_plot(log)).unwrap();
            let bytes = std::fs::read(&png).unwrap();
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
            let img = image::load_from_memory(&bytes).unwrap();
            assert_eq!((img.width(), img.height()), (900, 600));
            let svg = d.join(format!("line{log}.svg"));
            save_line_plot(&svg, &sample_plot(log)).unwrap();
            let text = std::fs::read_to_string(&svg).unwrap();
            assert!(text.starts_with("<svg") || text.starts_with("<?xml"));
            assert!(text.contains("frequency (Hz)"));
        }
        assert!(save_line_plot(&d.join("x.jpg"), &sample_plot(false)).is_err());
        let mut bad = sample_plot(false);
        bad.series[1].y.pop();
        assert!(save_line_plot(&d.join("bad.png"), &bad).is_err());
        // An empty plot still draws.
        save_line_plot(&d.join("empty.svg"), &LinePlot::new("", "x (s)", "y (m)")).unwrap();
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn sharp_spikes_stay_inside_the_plot() {
        // A traced base angle with one-frame spikes (frames 515 and 990 of a real recording):
        // plotters strokes a polyline wider than 1 px with mitred joins, whose tip at a turn this
        // sharp lies far past the point (plotters-rs/plotters#549) and ran over the title and out
        // of the image. The margins (15 px above the title, 15 px at the bottom) stay white.
        let x: Vec<f64> = (0..1800).map(|i| i as f64).collect();
        let mut y: Vec<f64> = x.iter().map(|f| 5.0 * (f / 40.0).sin()).collect();
        y[515] = -40.3;
        y[990] = 26.5;
        let p = LinePlot::new("Base angle", "frame", "base angle (deg)").with(Series::line(
            "whisker 0",
            x,
            y,
        ));
        let d = dir("spike");
        let png = d.join("spike.png");
        save_line_plot(&png, &p).unwrap();
        let img = image::open(&png).unwrap().to_rgb8();
        let (w, h) = img.dimensions();
        for row in (0..12).chain(h - 12..h) {
            for col in 0..w {
                assert_eq!(img.get_pixel(col, row).0, [255, 255, 255], "({col}, {row})");
            }
        }
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn heatmaps_draw_nan_cells_white() {
        let d = dir("map");
        let x: Vec<f64> = (0..20).map(|i| i as f64 * 0.01).collect();
        let y: Vec<f64> = (0..10).map(|i| 0.1 + i as f64 * 0.1).collect();
        let mut z: Vec<f64> = (0..200).map(|k| 1e-3 * (1 + k % 17) as f64).collect();
        // The whole upper-left quarter undetected.
        for iy in 5..10 {
            for ix in 0..10 {
                z[iy * 20 + ix] = f64::NAN;
            }
        }
        let mut m = Heatmap::new("τ", "ε", "φ_c/φ0", "τ (ms)", x, y, z);
        m.vlines = vec![0.05];
        m.overlay = vec![Series::points("measured", vec![0.05, 0.12], vec![0.3, 0.9])];
        m.z_range = Some((0.0, 0.02));
        let png = d.join("map.png");
        save_heatmap(&png, &m).unwrap();
        let img = image::open(&png).unwrap().to_rgb8();
        // The NaN quarter (a quarter of the plot area, ~60 000 pixels) is white, on top of the
        // margins.
        let white = img.pixels().filter(|p| p.0 == [255, 255, 255]).count();
        assert!(white > 40_000, "{white} white pixels");
        // Coloured cells exist too (viridis has no white).
        let coloured = img
            .pixels()
            .filter(|p| p.0[0] != p.0[1] || p.0[1] != p.0[2])
            .count();
        assert!(coloured > 40_000, "{coloured} coloured pixels");
        m.log_z = true;
        let svg = d.join("map.svg");
        save_heatmap(&svg, &m).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.starts_with("<svg") || text.starts_with("<?xml"));
        assert!(text.contains("log10 τ (ms)"));
        m.z.pop();
        assert!(save_heatmap(&d.join("bad.png"), &m).is_err());
        std::fs::remove_dir_all(&d).unwrap();
    }
}
