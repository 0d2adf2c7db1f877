//! Line plots to PNG (plotters), used for validation figures.

use anyhow::{anyhow, Result};
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// One data series of a plot.
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Draw as a line (true) or as markers (false).
    pub line: bool,
    /// Colour index (0..10; larger ones repeat).
    pub colour: usize,
}

const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(0, 0, 0),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(23, 190, 207),
];

/// Registers a system TrueType font for text (Debian's fonts-dejavu-core); false if none is found.
pub(crate) fn font_available() -> bool {
    static FONT: OnceLock<bool> = OnceLock::new();
    *FONT.get_or_init(|| {
        let candidates = [
            "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
            "/usr/share/fonts/TTF/DejaVuSans.ttf",
            "/usr/share/fonts/dejavu/DejaVuSans.ttf",
            "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
            "/Library/Fonts/Arial.ttf",
            "C:\\Windows\\Fonts\\arial.ttf",
        ];
        for c in candidates {
            if let Ok(bytes) = std::fs::read(c) {
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok() {
                    return true;
                }
            }
        }
        false
    })
}

/// A tick label for value `v` on an axis spanning `range` with largest magnitude `mag`: enough
/// decimals to tell ticks apart, or scientific notation for very small or large numbers.
fn tick(v: f64, range: f64, mag: f64) -> String {
    if mag > 0.0 && !(1e-2..1e5).contains(&mag) {
        return format!("{v:.2e}");
    }
    let d = (-(range.max(1e-300) / 10.0).log10()).ceil().clamp(0.0, 6.0) as usize;
    format!("{v:.d$}")
}

/// Where the legend goes: the corner of the plot whose legend-sized box holds no data point,
/// tried in the order upper `right` (or left), the other upper, lower right (or left), the other
/// lower; when every corner holds data, the preferred upper corner with the y range raised by
/// the fraction (returned second) that puts the legend above all the data. `frame` is the
/// plotted range (x0, x1, y0, y1); `box_w`, `box_h` the legend's size as fractions of the plot.
fn legend_place(
    series: &[Series],
    frame: (f64, f64, f64, f64),
    box_w: f64,
    box_h: f64,
    right: bool,
) -> (SeriesLabelPosition, f64) {
    let (x0, x1, y0, y1) = frame;
    let (w, h) = ((x1 - x0) * box_w, (y1 - y0) * box_h);
    let empty = |r: bool, up: bool| {
        let (xa, xb) = if r { (x1 - w, x1) } else { (x0, x0 + w) };
        let (ya, yb) = if up { (y1 - h, y1) } else { (y0, y0 + h) };
        !series
            .iter()
            .flat_map(|s| &s.points)
            .any(|&(x, y)| (xa..=xb).contains(&x) && (ya..=yb).contains(&y))
    };
    let pos = |r: bool, up: bool| match (r, up) {
        (true, true) => SeriesLabelPosition::UpperRight,
        (false, true) => SeriesLabelPosition::UpperLeft,
        (true, false) => SeriesLabelPosition::LowerRight,
        (false, false) => SeriesLabelPosition::LowerLeft,
    };
    for (r, up) in [
        (right, true),
        (!right, true),
        (right, false),
        (!right, false),
    ] {
        if empty(r, up) {
            return (pos(r, up), 0.0);
        }
    }
    (pos(right, true), box_h / (1.0 - box_h).max(0.1))
}

/// Draws the series to a PNG file of 900 x 600 pixels, the legend in a corner free of data,
/// the upper right or left first, or above the data (a series with an empty label has no legend
/// entry). Without a system font the plot is drawn without text.
pub fn line_plot(
    path: &Path,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
    legend_right: bool,
) -> Result<()> {
    let text = font_available();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in series {
        for &(x, y) in &s.points {
            if x.is_finite() && y.is_finite() {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
    }
    if !x0.is_finite() {
        return Err(anyhow!("nothing to plot"));
    }
    let (dx, dy) = ((x1 - x0).max(1e-12) * 0.05, (y1 - y0).max(1e-12) * 0.05);
    // The legend's size as a fraction of the plot (about 790 x 480 pixels inside the axes): a
    // row of 16-pixel text per labelled series, about 8.5 pixels a character.
    let labels: Vec<&str> = series
        .iter()
        .map(|s| s.label.as_str())
        .filter(|l| !l.is_empty())
        .collect();
    let box_w =
        (labels.iter().map(|l| l.chars().count()).max().unwrap_or(0) as f64 * 8.5 + 60.0) / 790.0;
    let box_h = (labels.len() as f64 * 22.0 + 16.0) / 480.0;
    let frame = (x0 - dx, x1 + dx, y0 - dy, y1 + dy);
    let (corner, raise) = if text && !labels.is_empty() {
        legend_place(series, frame, box_w.min(1.0), box_h.min(0.6), legend_right)
    } else {
        (SeriesLabelPosition::UpperRight, 0.0)
    };
    let top = frame.3 + (frame.3 - frame.2) * raise;
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
    let mut b = ChartBuilder::on(&root);
    b.margin(20);
    if text {
        b.caption(title, ("sans-serif", 24))
            .x_label_area_size(50)
            .y_label_area_size(70);
    } else {
        b.x_label_area_size(10).y_label_area_size(10);
    }
    let mut chart = b
        .build_cartesian_2d(frame.0..frame.1, frame.2..top)
        .map_err(|e| anyhow!("{e}"))?;
    let (rx, ry) = (x1 - x0, y1 - y0);
    let (ax, ay) = (x0.abs().max(x1.abs()), y0.abs().max(y1.abs()));
    let fx = move |v: &f64| tick(*v, rx, ax);
    let fy = move |v: &f64| tick(*v, ry, ay);
    let mut mesh = chart.configure_mesh();
    mesh.x_label_formatter(&fx).y_label_formatter(&fy);
    if text {
        mesh.x_desc(xlabel)
            .y_desc(ylabel)
            .label_style(("sans-serif", 16));
    } else {
        mesh.disable_x_axis().disable_y_axis();
    }
    mesh.draw().map_err(|e| anyhow!("{e}"))?;
    for s in series {
        let c = COLOURS[s.colour % COLOURS.len()];
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let anno = if s.line {
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                .map_err(|e| anyhow!("{e}"))?
        } else {
            chart
                .draw_series(pts.into_iter().map(|p| Circle::new(p, 5, c.filled())))
                .map_err(|e| anyhow!("{e}"))?
        };
        if text && !s.label.is_empty() {
            anno.label(s.label.clone())
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], c.filled()));
        }
    }
    if text {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .position(corner)
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
    }
    root.present().map_err(|e| anyhow!("{e}"))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(points: Vec<(f64, f64)>) -> Series {
        Series {
            label: "a".into(),
            points,
            line: true,
            colour: 0,
        }
    }

    /// A curve low on the right leaves the upper right free; one along the top and one along
    /// the bottom (the gap figure: the limit line over the data) leave no corner free, and the
    /// range is raised by the legend's height, so that it sits above both.
    #[test]
    fn the_legend_goes_where_there_is_no_data() {
        let frame = (0.0, 10.0, 0.0, 1.0);
        let low: Vec<(f64, f64)> = (0..=100).map(|i| (0.1 * i as f64, 0.05)).collect();
        let (p, raise) = legend_place(&[line(low.clone())], frame, 0.4, 0.2, true);
        assert!(matches!(p, SeriesLabelPosition::UpperRight) && raise == 0.0);
        let high: Vec<(f64, f64)> = low.iter().map(|&(x, _)| (x, 0.95)).collect();
        let (p, raise) = legend_place(&[line(high.clone())], frame, 0.4, 0.2, false);
        assert!(matches!(p, SeriesLabelPosition::LowerLeft) && raise == 0.0);
        let (p, raise) = legend_place(&[line(low), line(high)], frame, 0.4, 0.2, true);
        assert!(matches!(p, SeriesLabelPosition::UpperRight));
        // The legend's 20% of the raised range lies above the old top: 0.2 / 0.8 of it.
        assert!((raise - 0.25).abs() < 1e-12, "{raise}");
    }
}
