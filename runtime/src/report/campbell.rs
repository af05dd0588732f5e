//! `campbell.csv`, `campbell.json` and the Campbell diagram: the
//! frequencies against spin, as `flexbeam campbell` writes them. The
//! diagram is drawn here rather than by [`output::plot_xy`]: its many
//! branches fill every corner of the chart, so its legend is a column of
//! its own to the right of the chart, where it hides no curve.

use super::modes::kind_name;
use crate::modal::{self, ModalResult, ModeKind};
use crate::output::{self, FONT, OutputError, format_number, register_font};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde_json::json;
use std::path::{Path, PathBuf};

/// The name of a branch of modes of one kind in the Campbell diagram: for
/// a rotor, in-plane bending is lag and out-of-plane bending flap.
fn branch_name(kind: ModeKind) -> &'static str {
    match kind {
        ModeKind::Axial => "axial",
        ModeKind::InPlane => "lag (in-plane)",
        ModeKind::OutOfPlane => "flap (out-of-plane)",
        ModeKind::Torsion => "torsion",
        ModeKind::Coupled => "coupled",
    }
}

/// Writes `campbell.csv`, `campbell.json` and the Campbell diagram
/// `campbell.png`/`.svg` (frequencies against spin, one branch per kind of
/// mode and rank within it, with the 1× spin line);
/// returns the spins where an in-plane frequency reaches zero.
///
/// # Errors
/// If a file cannot be written.
pub fn write_campbell(
    out_dir: &Path,
    title: &str,
    results: &[ModalResult],
) -> Result<Vec<f64>, OutputError> {
    let count = results.iter().map(|r| r.modes.len()).max().unwrap_or(0);
    let mut header = vec!["spin".to_owned()];
    for k in 1..=count {
        header.extend([format!("omega_{k}"), format!("kind_{k}")]);
    }
    let mut rows = vec![header];
    // The diagram's branches: each kind's modes in order of frequency at
    // every spin (lag 1, lag 2, flap 1, torsion 1, …), so that a branch
    // follows one kind of motion where the modes' order changes.
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for r in results {
        let mut row = vec![format_number(r.omega)];
        let mut seen: Vec<(ModeKind, usize)> = Vec::new();
        for k in 0..count {
            match r.modes.get(k) {
                Some(m) => {
                    row.extend([format_number(m.omega), kind_name(m.kind)]);
                    let ordinal = match seen.iter_mut().find(|(kind, _)| *kind == m.kind) {
                        Some((_, n)) => {
                            *n += 1;
                            *n
                        }
                        None => {
                            seen.push((m.kind, 1));
                            1
                        }
                    };
                    let name = format!("{} {ordinal}", branch_name(m.kind));
                    match series.iter_mut().find(|(n, _)| *n == name) {
                        Some((_, points)) => points.push((r.omega, m.omega)),
                        None => series.push((name, vec![(r.omega, m.omega)])),
                    }
                }
                // Fewer modes at this spin: empty fields keep the columns.
                None => row.extend([String::new(), String::new()]),
            }
        }
        rows.push(row);
    }
    let zeros = modal::in_plane_zero_crossings(results);
    let spins: Vec<f64> = results.iter().map(|r| r.omega).collect();
    let (lo, hi) = (
        spins.iter().copied().fold(f64::INFINITY, f64::min),
        spins.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    series.push(("1× spin".into(), vec![(lo, lo), (hi, hi)]));
    output::write_csv_atomic(&out_dir.join("campbell.csv"), rows)?;
    output::write_json_atomic(
        &out_dir.join("campbell.json"),
        &json!({"spins": spins, "in_plane_zero_frequency_spins": zeros, "results": results}),
    )?;
    let diagram = Diagram {
        title: format!("{title}: Campbell diagram"),
        x_label: format!(
            "spin Ω about {} [rad/s]",
            results.first().map_or("z", |r| r.axis)
        ),
        y_label: "frequency ω [rad/s]".to_owned(),
        series,
    };
    diagram.render(&out_dir.join("campbell"))?;
    Ok(zeros)
}

/// Width and height of the diagram, pixels (PNG) or user units (SVG).
const SIZE: (u32, u32) = (1400, 800);
/// Font sizes (plotters draws them at 1/1.24 of this in pixels).
const TITLE_SIZE: u32 = 32;
const DESC_SIZE: u32 = 24;
const LABEL_SIZE: u32 = 20;
/// Height of one legend row, pixels.
const LEGEND_ROW: i32 = 26;
/// Branch colours (matplotlib's tab10, as the other plots), the spin line
/// black.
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

/// The Campbell diagram: the branches `(label, (spin, frequency))` on
/// linear axes, the last series the 1× spin line, and the legend in a
/// column right of the chart.
struct Diagram {
    title: String,
    x_label: String,
    y_label: String,
    series: Vec<(String, Vec<(f64, f64)>)>,
}

impl Diagram {
    /// Writes `stem.png` and `stem.svg`, each drawn to a temporary file
    /// (`stem.tmp.png`, whose extension picks the encoder) and renamed into
    /// place.
    fn render(&self, stem: &Path) -> Result<(), OutputError> {
        let with = |suffix: &str| PathBuf::from(format!("{}{suffix}", stem.display()));
        let (png, svg) = (with(".png"), with(".svg"));
        let plot_error = |path: &Path, message: String| OutputError::Plot {
            path: path.to_owned(),
            message,
        };
        if !register_font() {
            return Err(plot_error(
                &png,
                "the embedded font DejaVuSans.ttf cannot be loaded".into(),
            ));
        }
        if let Some(dir) = stem.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| OutputError::Io {
                path: dir.to_owned(),
                source,
            })?;
        }
        let tmp = with(".tmp.png");
        {
            let root = BitMapBackend::new(&tmp, SIZE).into_drawing_area();
            self.draw(&root)
                .and_then(|()| root.present())
                .map_err(|e| plot_error(&png, e.to_string()))?;
        }
        std::fs::rename(&tmp, &png).map_err(|source| OutputError::Io {
            path: png.clone(),
            source,
        })?;
        let mut text = String::new();
        {
            let root = SVGBackend::with_string(&mut text, SIZE).into_drawing_area();
            self.draw(&root)
                .and_then(|()| root.present())
                .map_err(|e| plot_error(&svg, e.to_string()))?;
        }
        output::write_atomic(&svg, text.as_bytes())
    }

    /// The colour of series `k`: the branches cycle through [`COLORS`], the
    /// spin line (the last series) is black.
    fn color(&self, k: usize) -> RGBColor {
        if k + 1 == self.series.len() {
            RGBColor(0, 0, 0)
        } else {
            COLORS[k % COLORS.len()]
        }
    }

    /// The legend column's width, pixels: its longest label and the
    /// sample line.
    fn legend_width(&self) -> u32 {
        let longest = self
            .series
            .iter()
            .map(|(label, _)| label.chars().count())
            .max()
            .unwrap_or(0);
        (60 + 10 * longest as u32).clamp(160, 420)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let body = root.titled(&self.title, (FONT, TITLE_SIZE))?;
        let (width, _) = body.dim_in_pixel();
        let (chart_area, legend_area) =
            body.split_horizontally(width.saturating_sub(self.legend_width()));
        let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
        let points = || {
            self.series
                .iter()
                .flat_map(|(_, p)| p.iter().filter(finite))
        };
        let range = |values: Vec<f64>, floor: Option<f64>| {
            let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
            let lo = floor.map_or(lo, |f| lo.min(f));
            let pad = if hi > lo {
                0.03 * (hi - lo)
            } else {
                0.5 * hi.abs().max(1.0)
            };
            (lo - if floor.is_some() { 0.0 } else { pad })..(hi + pad)
        };
        let x = range(points().map(|p| p.0).collect(), None);
        let y = range(points().map(|p| p.1).collect(), Some(0.0));
        let mut chart = ChartBuilder::on(&chart_area)
            .margin(10)
            .margin_right(20)
            .x_label_area_size(60)
            .y_label_area_size(110)
            .build_cartesian_2d(x, y)?;
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .label_style((FONT, LABEL_SIZE))
            .axis_desc_style((FONT, DESC_SIZE))
            .bold_line_style(BLACK.mix(0.2))
            .light_line_style(BLACK.mix(0.05))
            .draw()?;
        let markers = self.series.iter().all(|(_, p)| p.len() <= 64);
        for (k, (_, points)) in self.series.iter().enumerate() {
            let color = self.color(k);
            let style = color.stroke_width(2);
            let points: Vec<(f64, f64)> = points.iter().filter(finite).copied().collect();
            chart.draw_series(LineSeries::new(points.iter().copied(), style))?;
            if markers && k + 1 < self.series.len() {
                chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, color.filled())))?;
            }
        }
        // The legend: one row per series, a short bar of its colour and its
        // label, from the top of the chart down.
        for (k, (label, _)) in self.series.iter().enumerate() {
            let top = 14 + LEGEND_ROW * k as i32;
            let middle = top + LEGEND_ROW / 2;
            legend_area.draw(&Rectangle::new(
                [(4, middle - 2), (30, middle + 2)],
                self.color(k).filled(),
            ))?;
            legend_area.draw(&Text::new(
                label.clone(),
                (38, middle),
                (FONT, LABEL_SIZE)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Left, VPos::Center)),
            ))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modal::Mode;

    /// The `(x, text)` of each `<text>` element of an SVG, and the largest x
    /// of any polyline point (the curves, the mesh).
    fn svg_layout(svg: &str) -> (Vec<(f64, String)>, f64) {
        let attribute = |tag: &str, name: &str| -> Option<String> {
            let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
            Some(tag[start..start + tag[start..].find('"')?].to_owned())
        };
        let texts = svg
            .split("<text")
            .skip(1)
            .filter_map(|piece| {
                let open = &piece[..piece.find('>')?];
                let body = &piece[piece.find('>')? + 1..piece.find("</text>")?];
                Some((attribute(open, "x")?.parse().ok()?, body.trim().to_owned()))
            })
            .collect();
        let right = svg
            .split("<polyline")
            .skip(1)
            .filter_map(|piece| attribute(&piece[..piece.find("/>")?], "points"))
            .flat_map(|points| {
                points
                    .split_whitespace()
                    .filter_map(|p| p.split(',').next()?.parse::<f64>().ok())
                    .collect::<Vec<_>>()
            })
            .fold(f64::NEG_INFINITY, f64::max);
        (texts, right)
    }

    fn mode(omega: f64, kind: ModeKind) -> Mode {
        Mode {
            index: 0,
            omega,
            hz: omega / std::f64::consts::TAU,
            nondimensional: omega,
            kind,
            omega_damped: omega,
            damping_ratio: 0.0,
            growth_rate: 0.0,
            hub_angle: None,
            shape: vec![0.0],
            amplitudes: Default::default(),
        }
    }

    /// Branches that fill the whole chart, up to its right edge at every
    /// height: a legend inside the chart would hide some; the legend's
    /// labels are all right of every curve.
    #[test]
    fn the_legend_is_right_of_every_curve() {
        let dir = flexbeam_tests::support::temp_dir("campbell-legend");
        let spins: Vec<f64> = (0..=20).map(|k| 0.5 * f64::from(k)).collect();
        let results: Vec<ModalResult> = spins
            .iter()
            .map(|&w| ModalResult {
                omega: w,
                axis: "z",
                nodes: vec![0.0],
                modes: (1..=6)
                    .map(|k| {
                        let kind = if k % 2 == 0 {
                            ModeKind::OutOfPlane
                        } else {
                            ModeKind::InPlane
                        };
                        mode(f64::from(k) * 1.8 + 0.1 * w * f64::from(k), kind)
                    })
                    .collect(),
                steady_tip: [0.0; 3],
            })
            .collect();
        write_campbell(&dir, "Test", &results).unwrap();
        let svg = std::fs::read_to_string(dir.join("campbell.svg")).unwrap();
        let (texts, right) = svg_layout(&svg);
        let labels = [
            "lag (in-plane) 1",
            "lag (in-plane) 3",
            "flap (out-of-plane) 1",
            "flap (out-of-plane) 3",
            "1× spin",
        ];
        for label in labels {
            let (x, _) = texts
                .iter()
                .find(|(_, t)| t == label)
                .unwrap_or_else(|| panic!("no legend entry `{label}`: {texts:?}"));
            assert!(
                *x > right,
                "`{label}` at x = {x}, a curve reaches x = {right}"
            );
        }
        assert!(
            right > 0.6 * f64::from(SIZE.0),
            "the chart is wide: {right}"
        );
        let png = std::fs::metadata(dir.join("campbell.png")).unwrap().len();
        assert!(png > 10_000, "{png} bytes");
        assert!(!dir.join("campbell.tmp.png").exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
