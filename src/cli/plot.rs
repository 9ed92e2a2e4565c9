//! Line and bar panels drawn to PNG with plotters (bitmap backend, the app's embedded Ubuntu
//! font through ab_glyph, so no system font is needed), encoded with the `png` crate.

use plotters::coord::Shift;
use plotters::prelude::*;

/// Drawing area of one panel.
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// One curve of a panel.
pub struct Series {
    /// Legend entry (empty: none).
    pub label: String,
    /// Points (x, y); non-finite points are left out.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Dashed instead of solid.
    pub dashed: bool,
    /// Mark the points with circles.
    pub markers: bool,
}

/// Colours of successive ages or series (colour-blind safe, Okabe–Ito).
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(213, 94, 0),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
];

const FONT: &str = "sans-serif";

/// Registers the embedded font once (plotters' ab_glyph backend has no system fonts).
pub fn register_font() -> Result<(), String> {
    static DONE: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        for style in [FontStyle::Normal, FontStyle::Bold] {
            plotters::style::register_font(FONT, style, epaint_default_fonts::UBUNTU_LIGHT)
                .map_err(|_| "the embedded font could not be read".to_string())?;
        }
        Ok(())
    })
    .clone()
}

/// The legend of a chart's labelled series at `pos`, in the report's one style.
fn draw_legend<'a, CT>(
    chart: &mut ChartContext<'a, BitMapBackend<'a>, CT>,
    pos: SeriesLabelPosition,
) -> Result<(), String>
where
    CT: plotters::coord::CoordTranslate,
{
    chart
        .configure_series_labels()
        .label_font((FONT, 16))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .position(pos)
        .draw()
        .map_err(|e| e.to_string())
}

/// Renders a figure of `w` × `h` pixels drawn by `draw` into PNG bytes.
pub fn render(
    w: u32,
    h: u32,
    draw: impl FnOnce(&Area) -> Result<(), String>,
) -> Result<Vec<u8>, String> {
    register_font()?;
    let mut rgb = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        draw(&root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(&rgb).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(out)
}

/// Range of the finite values of `v`, padded by 5 % (a flat range gets ±5 % of its value,
/// or ±1 at zero).
pub fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 1e-12 * hi.abs().max(lo.abs()) {
        0.05 * span
    } else if hi != 0.0 {
        0.05 * hi.abs()
    } else {
        1.0
    };
    (lo - pad, hi + pad)
}

/// A tick label: at most four significant digits, no trailing zeros.
fn tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
    let t = format!("{v:.digits$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

/// A panel of curves on linear axes with the legend upper right; `y_from_zero` starts the
/// y axis at 0.
pub fn line_panel(
    area: &Area,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    y_from_zero: bool,
) -> Result<(), String> {
    line_panel_at(
        area,
        title,
        x_label,
        y_label,
        series,
        y_from_zero,
        SeriesLabelPosition::UpperRight,
    )
}

/// [`line_panel`] with the legend at `legend`.
pub fn line_panel_at(
    area: &Area,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    y_from_zero: bool,
    legend: SeriesLabelPosition,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    let (x0, x1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let (mut y0, y1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    if y_from_zero {
        y0 = y0.min(0.0);
    }
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 22))
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(78)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 18))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(210, 210, 210))
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&|x| tick(*x))
        .y_label_formatter(&|y| tick(*y))
        .draw()
        .map_err(err)?;
    let mut labelled = false;
    for s in series {
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let style = ShapeStyle::from(&s.color).stroke_width(2);
        let anno = if s.dashed {
            chart
                .draw_series(DashedLineSeries::new(pts.clone(), 8, 5, style))
                .map_err(err)?
        } else {
            chart
                .draw_series(LineSeries::new(pts.clone(), style))
                .map_err(err)?
        };
        if !s.label.is_empty() {
            labelled = true;
            let c = s.color;
            let dashed = s.dashed;
            anno.label(s.label.as_str()).legend(move |(x, y)| {
                let st = ShapeStyle::from(&c).stroke_width(2);
                if dashed {
                    PathElement::new(vec![(x, y), (x + 8, y)], st)
                } else {
                    PathElement::new(vec![(x, y), (x + 22, y)], st)
                }
            });
        }
        if s.markers {
            chart
                .draw_series(
                    pts.iter()
                        .map(|&p| Circle::new(p, 4, ShapeStyle::from(&s.color).filled())),
                )
                .map_err(err)?;
        }
    }
    if labelled {
        draw_legend(&mut chart, legend)?;
    }
    Ok(())
}

/// A spectrum panel: amplitude on a logarithmic axis over frequency, with dotted vertical
/// marks at `marks` (e.g. mesh harmonics).
pub fn spectrum_panel(
    area: &Area,
    title: &str,
    series: &[Series],
    x_max: f64,
    marks: &[f64],
    peaks: &[(Vec<(f64, f64)>, RGBColor)],
) -> Result<(), String> {
    spectrum_panel_in(
        area,
        title,
        ("frequency [Hz]", "amplitude [m/s²]"),
        series,
        x_max,
        marks,
        peaks,
    )
}

/// [`spectrum_panel`] with its own axis names (x, y), e.g. orders of a shaft and the record's
/// unit.
pub fn spectrum_panel_in(
    area: &Area,
    title: &str,
    (x_desc, y_desc): (&str, &str),
    series: &[Series],
    x_max: f64,
    marks: &[f64],
    peaks: &[(Vec<(f64, f64)>, RGBColor)],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    let ys = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|y| y.is_finite() && *y > 0.0);
    let top = ys.fold(0.0f64, f64::max).max(1e-12);
    let (y0, y1) = (top * 1e-5, top * 3.0);
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 22))
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(78)
        .build_cartesian_2d(0.0..x_max, (y0..y1).log_scale())
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 18))
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(215, 215, 215))
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .x_label_formatter(&|x| format!("{x:.0}"))
        .x_labels(8)
        .draw()
        .map_err(err)?;
    for &m in marks {
        chart
            .draw_series(DashedLineSeries::new(
                vec![(m, y0), (m, y1)],
                3,
                4,
                ShapeStyle::from(&RGBColor(150, 150, 150)).stroke_width(1),
            ))
            .map_err(err)?;
    }
    for s in series {
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .map(|&(x, y)| (x, y.max(y0)))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let c = s.color;
        chart
            .draw_series(LineSeries::new(pts, ShapeStyle::from(&c).stroke_width(1)))
            .map_err(err)?
            .label(s.label.as_str())
            .legend(move |(x, y)| {
                PathElement::new(
                    vec![(x, y), (x + 22, y)],
                    ShapeStyle::from(&c).stroke_width(2),
                )
            });
    }
    for (pts, c) in peaks {
        chart
            .draw_series(
                pts.iter()
                    .filter(|p| p.1 > y0)
                    .map(|&p| Circle::new(p, 5, ShapeStyle::from(c).stroke_width(2))),
            )
            .map_err(err)?;
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    Ok(())
}

/// Grouped bars: `groups` along x (e.g. harmonic orders), one bar per entry of `bars`
/// (label, colour, value per group), and black ticks at `marks[g][b]` (e.g. reference
/// values of each bar).
pub fn bar_panel(
    area: &Area,
    title: &str,
    y_label: &str,
    groups: &[String],
    bars: &[(String, RGBColor, Vec<f64>)],
    marks: Option<(&str, &[Vec<f64>])>,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    let top = bars
        .iter()
        .flat_map(|b| b.2.iter().copied())
        .chain(marks.iter().flat_map(|m| m.1.iter().flatten().copied()))
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max)
        .max(1e-12)
        * 1.25;
    let n = groups.len() as f64;
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 22))
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(78)
        .build_cartesian_2d(0.0..n, 0.0..top)
        .map_err(err)?;
    let names = groups.to_vec();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .y_desc(y_label)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 18))
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(215, 215, 215))
        .x_labels(groups.len() * 2 + 1)
        .x_label_formatter(&move |x| {
            let g = x.floor() as usize;
            if (x - g as f64 - 0.5).abs() < 1e-6 && g < names.len() {
                names[g].clone()
            } else {
                String::new()
            }
        })
        .draw()
        .map_err(err)?;
    let nb = bars.len().max(1) as f64;
    let width = 0.8 / nb;
    for (b, (label, color, values)) in bars.iter().enumerate() {
        let c = *color;
        chart
            .draw_series(values.iter().enumerate().map(|(g, &v)| {
                let x0 = g as f64 + 0.1 + b as f64 * width;
                Rectangle::new(
                    [(x0, 0.0), (x0 + 0.9 * width, v.max(0.0))],
                    ShapeStyle::from(&c).filled(),
                )
            }))
            .map_err(err)?
            .label(label.as_str())
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 6), (x + 16, y + 6)], ShapeStyle::from(&c).filled())
            });
    }
    if let Some((label, m)) = marks {
        let mut first = true;
        for (g, row) in m.iter().enumerate() {
            for (b, &v) in row.iter().enumerate() {
                let x0 = g as f64 + 0.1 + b as f64 * width;
                let a = chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(x0, v), (x0 + 0.9 * width, v)],
                        ShapeStyle::from(&BLACK).stroke_width(3),
                    )))
                    .map_err(err)?;
                if first {
                    first = false;
                    a.label(label).legend(|(x, y)| {
                        PathElement::new(
                            vec![(x, y), (x + 16, y)],
                            ShapeStyle::from(&BLACK).stroke_width(3),
                        )
                    });
                }
            }
        }
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_have_no_float_noise() {
        assert_eq!(tick(0.6000000000000001), "0.6");
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(1000.0), "1000");
        assert_eq!(tick(-0.25), "-0.25");
        assert_eq!(tick(3.5e-5), "0.000035");
    }

    #[test]
    fn a_panel_renders_to_a_png_with_ink_and_the_embedded_font() {
        let bytes = render(400, 300, |root| {
            line_panel(
                root,
                "title",
                "x [m]",
                "y [N]",
                &[Series {
                    label: "curve".into(),
                    points: (0..50)
                        .map(|i| (f64::from(i), f64::from(i).sin()))
                        .collect(),
                    color: PALETTE[0],
                    dashed: false,
                    markers: true,
                }],
                false,
            )
        })
        .unwrap();
        let dec = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = dec.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (400, 300));
        let px = &buf[..info.buffer_size()];
        // the curve's colour is present, and dark text pixels (labels) exist
        let has = |f: &dyn Fn(&[u8]) -> bool| px.chunks(3).filter(|c| f(c)).count();
        assert!(has(&|c| c == [0, 114, 178]) > 50, "curve not drawn");
        assert!(
            has(&|c| c[0] < 80 && c[1] < 80 && c[2] < 80) > 100,
            "no text drawn"
        );
    }

    #[test]
    fn ranges_pad_flat_and_empty_data() {
        assert_eq!(range([].into_iter()), (0.0, 1.0));
        let (a, b) = range([2.0, 2.0].into_iter());
        assert!(a < 2.0 && b > 2.0);
        let (a, b) = range([0.0, f64::NAN, 10.0].into_iter());
        assert!((a + 0.5).abs() < 1e-12 && (b - 10.5).abs() < 1e-12);
    }
}
