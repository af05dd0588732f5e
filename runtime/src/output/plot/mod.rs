//! Plots of results: time series stacked in panels over a shared time axis
//! ([`plot_time_series`]) and curves on one pair of linear or logarithmic
//! axes ([`plot_xy`]), each as a PNG and an SVG put in place atomically. The
//! axes and their tick labels are in `axis`. Plots read data; they compute
//! nothing about the beam.

mod axis;

use super::files::{replace_atomically, with_suffix};
use super::{OutputError, TIME_COLUMN, read_time_series};
use axis::Axis;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Width of every plot, pixels (PNG) or user units (SVG).
const PLOT_WIDTH: u32 = 1200;
/// Minimum height of every plot; time-series plots with more than two panels
/// grow taller.
const PLOT_HEIGHT: u32 = 800;
/// Font family the embedded font is registered under (plotters' default).
pub(crate) const FONT: &str = "sans-serif";
/// DejaVu Sans 2.37, the font of every plot and diagram, embedded once;
/// license in `runtime/assets/DejaVuSans-LICENSE.txt`.
static FONT_BYTES: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");

/// One subplot of [`plot_time_series`]: curves sharing a vertical axis.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Panel {
    /// Vertical axis label, with unit: `"deflection [m]"`.
    pub y_label: String,
    /// The curves: (column name in the data, legend label).
    pub series: Vec<(String, String)>,
}

impl Panel {
    /// A panel from borrowed strings:
    /// `Panel::new("deflection [m]", &[("tip_v", "v"), ("tip_w", "w")])`.
    #[must_use]
    pub fn new(y_label: &str, series: &[(&str, &str)]) -> Self {
        Self {
            y_label: y_label.to_owned(),
            series: series
                .iter()
                .map(|&(c, l)| (c.to_owned(), l.to_owned()))
                .collect(),
        }
    }
}

/// The two files of one plot.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlotFiles {
    /// The bitmap, `stem.png`.
    pub png: PathBuf,
    /// The vector image, `stem.svg`.
    pub svg: PathBuf,
}

/// Draws `dir/stem.png` and `dir/stem.svg` from a time-series CSV written by
/// [`TimeSeriesWriter`](super::TimeSeriesWriter) (so a plot can be redrawn from an old or interrupted
/// run). See [`plot_time_series_data`].
pub fn plot_time_series(
    dir: &Path,
    stem: &str,
    title: &str,
    csv_path: &Path,
    panels: &[Panel],
) -> Result<PlotFiles, OutputError> {
    let (columns, rows) = read_time_series(csv_path)?;
    plot_time_series_data(dir, stem, title, &columns, &rows, panels)
}

/// Draws `dir/stem.png` and `dir/stem.svg`: the panels stacked vertically
/// over the shared time axis, column [`TIME_COLUMN`] (`t [s]`).
///
/// - A series whose finite values are all zero (`tip_w` of a planar run) is
///   left out, but every panel keeps at least its first series.
/// - Non-finite values are skipped and break the curve there.
/// - A constant series gets a nonzero axis range around its value.
/// - With many more rows than pixels, each curve keeps per pixel column only
///   its first, lowest, highest and last point (the drawn envelope is the
///   same; the SVG stays small).
///
/// Each file is drawn to a temporary name and renamed into place. Every
/// column named by a panel must exist ([`OutputError::MissingColumn`]).
pub fn plot_time_series_data(
    dir: &Path,
    stem: &str,
    title: &str,
    columns: &[String],
    rows: &[Vec<f64>],
    panels: &[Panel],
) -> Result<PlotFiles, OutputError> {
    let stem = dir.join(stem);
    let figure = TimeFigure::new(&stem, title, columns, rows, panels)?;
    render(&stem, &figure)
}

/// Draws `path_stem.png` and `path_stem.svg`: curves `(legend label,
/// points)` on one pair of axes, each optionally logarithmic (work-precision
/// diagrams log-log, Campbell diagrams linear).
///
/// Points with a non-finite coordinate, or a nonpositive one on a log axis,
/// are skipped and break the curve there. Curves with at most 64 points get
/// a marker at each point. Constant data gets a nonzero axis range.
pub fn plot_xy<S: AsRef<str>>(
    path_stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(S, Vec<(f64, f64)>)],
    log_x: bool,
    log_y: bool,
) -> Result<PlotFiles, OutputError> {
    let figure = XyFigure::new(title, x_label, y_label, series, log_x, log_y);
    render(path_stem, &figure)
}

/// Registers the embedded DejaVu Sans as plotters' `sans-serif`, once per
/// process. Returns false if the font data is unusable (cannot happen with
/// the shipped file).
pub(crate) fn register_font() -> bool {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    *REGISTERED
        .get_or_init(|| plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok())
}

/// Something drawable on any plotters backend.
trait Figure {
    /// Size in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws onto a fresh root area.
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>;
}

/// Draws `figure` to `stem.png` and `stem.svg`, each put in place
/// atomically (the temporary names `stem.tmp.png`, `stem.tmp.svg` keep the
/// extension, from which the bitmap encoder picks the format).
fn render(stem: &Path, figure: &impl Figure) -> Result<PlotFiles, OutputError> {
    let files = PlotFiles {
        png: with_suffix(stem, ".png"),
        svg: with_suffix(stem, ".svg"),
    };
    if !register_font() {
        return Err(OutputError::Plot {
            path: files.png,
            message: "the embedded font DejaVuSans.ttf cannot be loaded".into(),
        });
    }
    let size = figure.size();
    replace_atomically(&files.png, &with_suffix(stem, ".tmp.png"), |tmp| {
        draw_file(BitMapBackend::new(tmp, size), figure, &files.png)
    })?;
    replace_atomically(&files.svg, &with_suffix(stem, ".tmp.svg"), |tmp| {
        draw_file(SVGBackend::new(tmp, size), figure, &files.svg)
    })?;
    Ok(files)
}

/// Draws `figure` on `backend` and finishes the file; errors name `path`,
/// the plot the file becomes.
fn draw_file<DB: DrawingBackend>(
    backend: DB,
    figure: &impl Figure,
    path: &Path,
) -> Result<(), OutputError> {
    let root = backend.into_drawing_area();
    figure
        .draw(&root)
        .and_then(|()| root.present())
        .map_err(|e| OutputError::Plot {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
}

/// Series colours (matplotlib's tab10).
const COLORS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Font sizes (plotters draws them at 1/1.24 of this in pixels).
const TITLE_SIZE: u32 = 32;
const DESC_SIZE: u32 = 24;
const LABEL_SIZE: u32 = 20;

/// One curve ready to draw: a legend label, a colour and the pieces between
/// skipped (non-finite) points.
struct Curve {
    label: String,
    color: RGBColor,
    segments: Vec<Vec<(f64, f64)>>,
}

impl Curve {
    fn points(&self) -> impl Iterator<Item = &(f64, f64)> {
        self.segments.iter().flatten()
    }
}

/// Splits `points` into runs of points accepted by `keep`.
fn segments(
    points: impl IntoIterator<Item = (f64, f64)>,
    keep: impl Fn(f64, f64) -> bool,
) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut current = Vec::new();
    for (x, y) in points {
        if keep(x, y) {
            current.push((x, y));
        } else if !current.is_empty() {
            out.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// Min-max decimation of a curve with nondecreasing x over `buckets` equal
/// x-intervals of `x_range`: keeps per interval the first, lowest, highest
/// and last point, in order. Returns `points` unchanged when it has at most
/// four points per interval.
fn decimate(points: Vec<(f64, f64)>, x_range: (f64, f64), buckets: usize) -> Vec<(f64, f64)> {
    if points.len() <= 4 * buckets {
        return points;
    }
    let scale = buckets as f64 / (x_range.1 - x_range.0);
    let bucket = |x: f64| ((x - x_range.0) * scale).floor() as i64;
    let mut out = Vec::with_capacity(4 * buckets);
    let mut i = 0;
    while i < points.len() {
        let b = bucket(points[i].0);
        let (first, mut lo, mut hi) = (i, i, i);
        while i < points.len() && bucket(points[i].0) == b {
            if points[i].1 < points[lo].1 {
                lo = i;
            }
            if points[i].1 > points[hi].1 {
                hi = i;
            }
            i += 1;
        }
        let mut keep = [first, lo, hi, i - 1];
        keep.sort_unstable();
        let mut last = None;
        for k in keep {
            if last != Some(k) {
                out.push(points[k]);
                last = Some(k);
            }
        }
    }
    out
}

/// Smallest and largest of `values`, or `None` if empty.
fn extent(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values.into_iter().fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// The legend corner covering the fewest data points (upper right on ties).
fn legend_position(curves: &[Curve], x: &Axis, y: &Axis) -> SeriesLabelPosition {
    // Approximate legend box, as fractions of the plot area.
    let width = 0.3;
    let height = (0.05 + 0.07 * curves.len() as f64).min(0.6);
    let mut counts = [0usize; 4];
    for &(px, py) in curves.iter().flat_map(Curve::points) {
        let (fx, fy) = (x.fraction(px), y.fraction(py));
        let right = fx > 1.0 - width;
        let left = fx < width;
        let top = fy > 1.0 - height;
        let bottom = fy < height;
        counts[0] += usize::from(top && right);
        counts[1] += usize::from(top && left);
        counts[2] += usize::from(bottom && right);
        counts[3] += usize::from(bottom && left);
    }
    let positions = [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::LowerLeft,
    ];
    let best = (0..4).min_by_key(|&k| counts[k]).unwrap_or(0);
    positions[best].clone()
}

/// Draws axes with labels `x_desc` (if any) and `y_desc`, `curves` and their
/// legend into `area`.
fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    x: &Axis,
    y: &Axis,
    x_desc: Option<&str>,
    y_desc: &str,
    curves: &[Curve],
    markers: bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .margin_right(30)
        .x_label_area_size(if x_desc.is_some() { 60 } else { 35 })
        .y_label_area_size(110)
        .build_cartesian_2d(x.clone(), y.clone())?;
    let mut mesh = chart.configure_mesh();
    mesh.y_desc(y_desc)
        .label_style((FONT, LABEL_SIZE))
        .axis_desc_style((FONT, DESC_SIZE))
        .bold_line_style(BLACK.mix(0.2))
        .light_line_style(BLACK.mix(0.05));
    if let Some(x_desc) = x_desc {
        mesh.x_desc(x_desc);
    }
    mesh.draw()?;

    for curve in curves {
        let color = curve.color;
        let style = color.stroke_width(2);
        let legend = move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + 24, y)], style);
        let mut labelled = false;
        for segment in &curve.segments {
            let drawn = chart.draw_series(LineSeries::new(segment.iter().copied(), style))?;
            if !labelled {
                drawn.label(curve.label.as_str()).legend(legend);
                labelled = true;
            }
            if markers {
                chart.draw_series(segment.iter().map(|&p| Circle::new(p, 4, color.filled())))?;
            }
        }
        if !labelled {
            // No finite data: still name the curve in the legend.
            chart
                .draw_series(LineSeries::new(std::iter::empty(), style))?
                .label(curve.label.as_str())
                .legend(legend);
        }
    }
    chart
        .configure_series_labels()
        .position(legend_position(curves, x, y))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.5))
        .label_font((FONT, LABEL_SIZE))
        .draw()
}

/// A stack of panels over a shared time axis.
struct TimeFigure {
    title: String,
    /// Said across the figure when there is no curve to draw (fewer than
    /// two rows: a run stopped before its first output interval).
    note: Option<String>,
    height: u32,
    t: Axis,
    /// Per panel: vertical axis label, vertical axis, curves.
    panels: Vec<(String, Axis, Vec<Curve>)>,
}

impl TimeFigure {
    fn new(
        stem: &Path,
        title: &str,
        columns: &[String],
        rows: &[Vec<f64>],
        panels: &[Panel],
    ) -> Result<Self, OutputError> {
        let index = |name: &str| {
            columns
                .iter()
                .position(|c| c == name)
                .ok_or_else(|| OutputError::MissingColumn {
                    path: with_suffix(stem, ".png"),
                    column: name.to_owned(),
                })
        };
        let it = index(TIME_COLUMN)?;
        let value = |row: &Vec<f64>, k: usize| row.get(k).copied().unwrap_or(f64::NAN);
        let t = Axis::linear(
            extent(rows.iter().map(|r| value(r, it)).filter(|t| t.is_finite())),
            false,
        );
        let buckets = PLOT_WIDTH as usize;
        let mut prepared = Vec::with_capacity(panels.len());
        for panel in panels {
            let mut curves = Vec::new();
            let mut first = None;
            for (n, (column, label)) in panel.series.iter().enumerate() {
                let ic = index(column)?;
                let finite = |t: f64, y: f64| t.is_finite() && y.is_finite();
                let curve = Curve {
                    label: label.clone(),
                    color: COLORS[n % COLORS.len()],
                    segments: segments(rows.iter().map(|r| (value(r, it), value(r, ic))), finite)
                        .into_iter()
                        .map(|s| decimate(s, (t.lo, t.hi), buckets))
                        .collect(),
                };
                if curve.points().any(|&(_, y)| y != 0.0) {
                    curves.push(curve);
                } else if first.is_none() {
                    first = Some(curve);
                }
            }
            if curves.is_empty() {
                curves.extend(first);
            }
            let y = Axis::linear(
                extent(curves.iter().flat_map(Curve::points).map(|p| p.1)),
                true,
            );
            prepared.push((panel.y_label.clone(), y, curves));
        }
        let n = prepared.len() as u32;
        let times: Vec<f64> = rows
            .iter()
            .map(|r| value(r, it))
            .filter(|t| t.is_finite())
            .collect();
        let note = (times.len() < 2).then(|| match times.first() {
            Some(t) => format!(
                "only the state at t = {t} s was recorded: the run stopped before its first \
                 output interval (see summary.json)"
            ),
            None => "nothing was recorded: the run stopped before its first record (see \
                     summary.json)"
                .to_owned(),
        });
        Ok(Self {
            title: title.to_owned(),
            note,
            height: PLOT_HEIGHT.max(60 + 280 * n),
            t,
            panels: prepared,
        })
    }
}

impl Figure for TimeFigure {
    fn size(&self) -> (u32, u32) {
        (PLOT_WIDTH, self.height)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let body = root.titled(&self.title, (FONT, TITLE_SIZE))?;
        let areas = body.split_evenly((self.panels.len().max(1), 1));
        for (k, ((y_label, y, curves), area)) in self.panels.iter().zip(&areas).enumerate() {
            let x_desc = (k + 1 == self.panels.len()).then_some("t [s]");
            draw_chart(area, &self.t, y, x_desc, y_label, curves, false)?;
        }
        if let (Some(note), Some(area)) = (&self.note, areas.first()) {
            let (w, h) = area.dim_in_pixel();
            let style = TextStyle::from((FONT, DESC_SIZE).into_font())
                .color(&RED)
                .pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Center,
                ));
            area.draw(&Text::new(
                note.clone(),
                (w as i32 / 2, h as i32 / 2),
                style,
            ))?;
        }
        Ok(())
    }
}

/// One pair of axes, each linear or logarithmic.
struct XyFigure {
    title: String,
    x_label: String,
    y_label: String,
    x: Axis,
    y: Axis,
    markers: bool,
    curves: Vec<Curve>,
}

impl XyFigure {
    fn new<S: AsRef<str>>(
        title: &str,
        x_label: &str,
        y_label: &str,
        series: &[(S, Vec<(f64, f64)>)],
        log_x: bool,
        log_y: bool,
    ) -> Self {
        let ok = |v: f64, log: bool| v.is_finite() && (!log || v > 0.0);
        let curves: Vec<Curve> = series
            .iter()
            .enumerate()
            .map(|(n, (label, points))| Curve {
                label: label.as_ref().to_owned(),
                color: COLORS[n % COLORS.len()],
                segments: segments(points.iter().copied(), |x, y| ok(x, log_x) && ok(y, log_y)),
            })
            .collect();
        let points = || curves.iter().flat_map(Curve::points);
        let axis = |e, log| {
            if log {
                Axis::logarithmic(e)
            } else {
                Axis::linear(e, true)
            }
        };
        Self {
            title: title.to_owned(),
            x_label: x_label.to_owned(),
            y_label: y_label.to_owned(),
            x: axis(extent(points().map(|p| p.0)), log_x),
            y: axis(extent(points().map(|p| p.1)), log_y),
            markers: series.iter().all(|(_, p)| p.len() <= 64),
            curves,
        }
    }
}

impl Figure for XyFigure {
    fn size(&self) -> (u32, u32) {
        (PLOT_WIDTH, PLOT_HEIGHT)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let body = root.titled(&self.title, (FONT, TITLE_SIZE))?;
        draw_chart(
            &body,
            &self.x,
            &self.y,
            Some(&self.x_label),
            &self.y_label,
            &self.curves,
            self.markers,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::testing::{COLUMNS, TempDir};
    use crate::output::{TIMESERIES_FILE, TimeSeriesWriter};
    use std::fs;

    fn tip_panels() -> Vec<Panel> {
        vec![
            Panel::new("deflection [m]", &[("tip_v", "tip v"), ("tip_w", "tip w")]),
            Panel::new("axial displacement [m]", &[("tip_u", "tip u")]),
        ]
    }

    fn write_tip_csv(dir: &Path, rows: usize) -> PathBuf {
        let mut w = TimeSeriesWriter::create(dir, &COLUMNS).unwrap();
        for k in 0..rows {
            let t = k as f64 * 1e-3;
            w.write_row(&[
                t,
                -1e-7 * (1.0 - (40.0 * t).cos()),
                2e-3 * (20.0 * t).sin(),
                0.0,
                1.0,
                2.0,
                3.0,
                4.0,
            ])
            .unwrap();
        }
        w.finish().unwrap();
        dir.join(TIMESERIES_FILE)
    }

    /// The contents of the `<text>` elements of an SVG file.
    fn svg_texts(path: &Path) -> Vec<String> {
        let svg = fs::read_to_string(path).unwrap();
        svg.split("<text")
            .skip(1)
            .map(|piece| {
                let body = &piece[piece.find('>').unwrap() + 1..piece.find("</text>").unwrap()];
                body.trim().to_owned()
            })
            .collect()
    }

    /// Checks the PNG signature and IHDR size; returns the file size.
    fn check_png(path: &Path, width: u32, height: u32) -> usize {
        let bytes = fs::read(path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(&bytes[12..16], b"IHDR");
        let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
        assert_eq!((be(16), be(20)), (width, height));
        bytes.len()
    }

    #[test]
    fn time_series_plot_writes_png_and_svg_with_text() {
        let dir = TempDir::new("plot");
        let csv = write_tip_csv(&dir.0, 500);
        let files = plot_time_series(&dir.0, "tip", "Tip motion", &csv, &tip_panels()).unwrap();
        assert_eq!(files.png, dir.0.join("tip.png"));
        assert_eq!(files.svg, dir.0.join("tip.svg"));
        assert!(!dir.0.join("tip.tmp.png").exists() && !dir.0.join("tip.tmp.svg").exists());

        let size = check_png(&files.png, PLOT_WIDTH, PLOT_HEIGHT);
        let blank = dir.0.join("blank.png");
        {
            let root = BitMapBackend::new(&blank, (PLOT_WIDTH, PLOT_HEIGHT)).into_drawing_area();
            root.fill(&WHITE).unwrap();
            root.present().unwrap();
        }
        let blank_size = check_png(&blank, PLOT_WIDTH, PLOT_HEIGHT);
        assert!(size > 5 * blank_size, "{size} vs blank {blank_size}");

        let texts = svg_texts(&files.svg);
        for text in [
            "Tip motion",
            "t [s]",
            "deflection [m]",
            "axial displacement [m]",
            "tip v",
            "tip u",
        ] {
            assert!(
                texts.iter().any(|t| t == text),
                "SVG lacks `{text}`: {texts:?}"
            );
        }
        // tip_w is zero throughout (planar run) and left out.
        assert!(!texts.iter().any(|t| t == "tip w"));
        // The 1e-7 m axial axis is labelled in scientific notation, not zeros.
        assert!(texts.iter().any(|t| t == "-1e-7"), "{texts:?}");
    }

    /// A run that stopped before its first output interval has one row:
    /// the figure says so instead of showing empty axes; with two rows it
    /// says nothing.
    #[test]
    fn a_plot_of_one_record_says_the_run_stopped_before_its_first_interval() {
        let dir = TempDir::new("one-row");
        let csv = write_tip_csv(&dir.0, 1);
        let files = plot_time_series(&dir.0, "tip", "Tip motion", &csv, &tip_panels()).unwrap();
        let texts = svg_texts(&files.svg);
        assert!(
            texts
                .iter()
                .any(|t| t.contains("only the state at t = 0 s was recorded")
                    && t.contains("before its first output interval")),
            "{texts:?}"
        );
        let csv = write_tip_csv(&dir.0, 2);
        let files = plot_time_series(&dir.0, "tip", "Tip motion", &csv, &tip_panels()).unwrap();
        assert!(
            !svg_texts(&files.svg)
                .iter()
                .any(|t| t.contains("was recorded")),
        );
    }

    #[test]
    fn text_renders_into_the_bitmap() {
        assert!(register_font());
        let (columns, rows) = {
            let dir = TempDir::new("bitmap");
            read_time_series(&write_tip_csv(&dir.0, 50)).unwrap()
        };
        let stem = Path::new("unused");
        let figure = TimeFigure::new(stem, "Tip motion", &columns, &rows, &tip_panels()).unwrap();
        let (w, h) = figure.size();
        let mut buf = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            figure.draw(&root).unwrap();
            root.present().unwrap();
        }
        // The title strip holds only the title text: it must have dark pixels.
        let dark = (0..35 * w as usize)
            .filter(|&p| buf[3 * p..3 * p + 3].iter().all(|&c| c < 128))
            .count();
        assert!(dark > 200, "title not rendered: {dark} dark pixels");
    }

    #[test]
    fn plot_survives_nan_rows_and_constant_columns() {
        let dir = TempDir::new("nan");
        let mut w = TimeSeriesWriter::create(&dir.0, &["t", "a", "c", "z"]).unwrap();
        for k in 0..100 {
            let t = k as f64 * 0.01;
            let a = if k == 40 {
                f64::NAN
            } else if k == 41 {
                f64::INFINITY
            } else {
                t * t
            };
            w.write_row(&[t, a, 7.5, 0.0]).unwrap();
        }
        w.write_row(&[f64::NAN; 4]).unwrap();
        w.finish().unwrap();
        let panels = [
            Panel::new("a [m]", &[("a", "a")]),
            Panel::new("constant [N]", &[("c", "c")]),
            Panel::new("zero [m]", &[("z", "z")]),
        ];
        let csv = dir.0.join(TIMESERIES_FILE);
        let files = plot_time_series(&dir.0, "nan", "NaN and constants", &csv, &panels).unwrap();
        check_png(&files.png, PLOT_WIDTH, 60 + 280 * 3);
        let texts = svg_texts(&files.svg);
        for text in ["a", "c", "z", "constant [N]", "zero [m]"] {
            assert!(texts.iter().any(|t| t == text), "SVG lacks `{text}`");
        }
        // The constant 7.5 and the all-zero column get nonzero axis ranges.
        let (columns, rows) = read_time_series(&csv).unwrap();
        assert_eq!(rows.len(), 101);
        let figure = TimeFigure::new(&dir.0, "", &columns, &rows, &panels).unwrap();
        let Axis { lo, hi, .. } = figure.panels[1].1;
        assert!(lo < 7.5 && 7.5 < hi && hi - lo < 3.0, "{lo}..{hi}");
        let Axis { lo, hi, .. } = figure.panels[2].1;
        assert!(lo < 0.0 && 0.0 < hi, "{lo}..{hi}");
        // The NaN and infinite values break curve `a` into two pieces.
        assert_eq!(figure.panels[0].2[0].segments.len(), 2);

        let err = plot_time_series(
            &dir.0,
            "bad",
            "x",
            &csv,
            &[Panel::new("m", &[("nope", "n")])],
        )
        .unwrap_err();
        assert!(matches!(err, OutputError::MissingColumn { ref column, .. } if column == "nope"));
    }

    #[test]
    fn empty_and_header_only_series_still_plot() {
        let dir = TempDir::new("empty");
        let w = TimeSeriesWriter::create(&dir.0, &COLUMNS).unwrap();
        drop(w);
        let csv = dir.0.join(TIMESERIES_FILE);
        let files = plot_time_series(&dir.0, "tip", "No rows yet", &csv, &tip_panels()).unwrap();
        assert!(files.png.exists() && files.svg.exists());
    }

    #[test]
    fn long_series_are_decimated_to_the_pixel_envelope() {
        let points: Vec<(f64, f64)> = (0..100_000)
            .map(|k| (k as f64, if k == 55_555 { 9.0 } else { (k as f64).sin() }))
            .collect();
        let kept = decimate(points.clone(), (0.0, 99_999.0), 1000);
        assert!(kept.len() <= 4000);
        assert!(kept.contains(&(55_555.0, 9.0)));
        assert_eq!(kept.first(), points.first());
        assert_eq!(kept.last(), points.last());
        assert!(kept.windows(2).all(|p| p[0].0 < p[1].0));
    }

    #[test]
    fn xy_plots_on_linear_and_log_axes() {
        let dir = TempDir::new("xy");
        let dt: Vec<f64> = (0..6).map(|k| 1e-2 * 0.5f64.powi(k)).collect();
        let series = vec![
            (
                "order 2",
                dt.iter().map(|&h| (h, 3.0 * h * h)).collect::<Vec<_>>(),
            ),
            (
                "order 1",
                dt.iter()
                    .map(|&h| (h, h))
                    .chain([(1e-4, 0.0), (f64::NAN, 1.0)])
                    .collect(),
            ),
        ];
        let stem = dir.0.join("work_precision");
        let files = plot_xy(
            &stem,
            "Work precision",
            "dt [s]",
            "error [m]",
            &series,
            true,
            true,
        )
        .unwrap();
        check_png(&files.png, PLOT_WIDTH, PLOT_HEIGHT);
        let texts = svg_texts(&files.svg);
        for text in [
            "Work precision",
            "dt [s]",
            "error [m]",
            "order 1",
            "order 2",
        ] {
            assert!(texts.iter().any(|t| t == text), "SVG lacks `{text}`");
        }
        assert!(texts.iter().any(|t| t == "1e-3"), "log ticks: {texts:?}");

        let campbell = [("mode 1".to_string(), vec![(0.0, 1.0), (10.0, 1.0)])];
        let stem = dir.0.join("campbell.v1");
        let files = plot_xy(
            &stem,
            "Campbell",
            "speed [rad/s]",
            "f [Hz]",
            &campbell,
            false,
            false,
        )
        .unwrap();
        assert_eq!(files.png, dir.0.join("campbell.v1.png"));
        for (lx, ly) in [(true, false), (false, true)] {
            plot_xy(&stem, "mixed", "x", "y", &campbell, lx, ly).unwrap();
        }
    }
}
