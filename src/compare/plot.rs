//! The comparison's figures as SVG, with plotters (no system libraries:
//! the SVG backend writes text as text, the viewer picks the font).

use std::ops::Range;
use std::path::Path;

use plotters::prelude::*;

use super::{CompareResults, MethodResults};
use crate::geometry::WorldShape;
use crate::planner::PlannerKind;
use crate::scene::Scene;

fn colour(kind: PlannerKind) -> RGBColor {
    match kind {
        // The paper draws GTVP's path red.
        PlannerKind::Gtvp => RGBColor(214, 39, 40),
        PlannerKind::Rrt => RGBColor(31, 119, 180),
        PlannerKind::RrtConnect => RGBColor(44, 160, 44),
        PlannerKind::RrtStar => RGBColor(148, 103, 189),
    }
}

fn text<E: std::fmt::Debug>(e: E) -> String {
    format!("{e:?}")
}

const FONT: &str = "sans-serif";

/// Figure 14: box plots of plan time per method, log scale (the methods
/// differ by orders of magnitude). `window`: over the window's ticks instead
/// of the runs at its end.
pub fn plan_times(r: &CompareResults, path: &Path, window: bool) -> Result<(), String> {
    let samples: Vec<(PlannerKind, Vec<f64>)> = r
        .methods
        .iter()
        .map(|m| {
            let v = if window {
                m.ticks.iter().map(|t| t.plan_time_us).collect()
            } else {
                m.end_plan_times_us.clone()
            };
            (m.method, v)
        })
        .collect();
    let all = samples.iter().flat_map(|(_, v)| v.iter().copied());
    let (lo, hi) = all.fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
    let lo = 10f64.powf(lo.max(1e-3).log10().floor());
    let hi = 10f64
        .powf(hi.max(lo * 10.0).log10().ceil())
        .max(r.replan_period * 1e6 * 2.0);
    let title = if window {
        format!(
            "Plan time per method over t = {}..{} s, every {} s ({} plans each)",
            r.window[0],
            r.window[1],
            r.replan_period,
            samples.first().map_or(0, |s| s.1.len())
        )
    } else {
        format!(
            "Figure 14: plan time per method at t = {} s ({} runs each)",
            r.window[1], r.runs
        )
    };
    let root = SVGBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(text)?;
    let n = samples.len();
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FONT, 20))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(-0.5f64..(n as f64 - 0.2), (lo..hi).log_scale())
        .map_err(text)?;
    let labels: Vec<&str> = samples.iter().map(|(k, _)| k.label()).collect();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(n)
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < labels.len() {
                labels[i as usize].to_string()
            } else {
                String::new()
            }
        })
        .y_desc("plan time (µs, log scale)")
        .x_desc("method")
        .y_label_formatter(&|y| format!("{y:.0}"))
        .draw()
        .map_err(text)?;
    let period = r.replan_period * 1e6;
    chart
        .draw_series(DashedLineSeries::new(
            [(-0.5, period), (n as f64 - 0.2, period)],
            8,
            5,
            BLACK.stroke_width(1),
        ))
        .map_err(text)?
        .label(format!("replan period {} s", r.replan_period))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    for (i, (kind, v)) in samples.iter().enumerate() {
        if !v.is_empty() {
            draw_box(&mut chart, i as f64, v, colour(*kind))?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()
        .map_err(text)?;
    root.present().map_err(text)
}

type LogChart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, LogCoord<f64>>,
>;

/// One method's box plot at `x`: box from the quartiles, whiskers to the
/// extremes within 1.5 IQR, the rest as points, the median labelled.
fn draw_box(chart: &mut LogChart<'_, '_>, x: f64, v: &[f64], c: RGBColor) -> Result<(), String> {
    let s = super::Stats::of(v);
    let iqr = s.q3 - s.q1;
    let low = v
        .iter()
        .copied()
        .filter(|&t| t >= s.q1 - 1.5 * iqr)
        .fold(f64::INFINITY, f64::min);
    let high = v
        .iter()
        .copied()
        .filter(|&t| t <= s.q3 + 1.5 * iqr)
        .fold(0.0, f64::max);
    chart
        .draw_series([
            Rectangle::new([(x - 0.25, s.q1), (x + 0.25, s.q3)], c.mix(0.25).filled()),
            Rectangle::new([(x - 0.25, s.q1), (x + 0.25, s.q3)], c.stroke_width(2)),
        ])
        .map_err(text)?;
    chart
        .draw_series([
            PathElement::new(
                vec![(x - 0.25, s.median), (x + 0.25, s.median)],
                c.stroke_width(3),
            ),
            PathElement::new(vec![(x, s.q3), (x, high)], c.stroke_width(1)),
            PathElement::new(vec![(x, s.q1), (x, low)], c.stroke_width(1)),
            PathElement::new(vec![(x - 0.1, high), (x + 0.1, high)], c.stroke_width(1)),
            PathElement::new(vec![(x - 0.1, low), (x + 0.1, low)], c.stroke_width(1)),
        ])
        .map_err(text)?;
    chart
        .draw_series(
            v.iter()
                .filter(|&&t| t < low || t > high)
                .map(|&t| Circle::new((x, t), 3, c.stroke_width(1))),
        )
        .map_err(text)?;
    chart
        .draw_series(std::iter::once(Text::new(
            super::report::time(s.median),
            (x + 0.28, s.median),
            (FONT, 13),
        )))
        .map_err(text)?;
    Ok(())
}

/// An obstacle's outline in mm (a circle as a 72-gon).
fn outline(shape: &WorldShape) -> Vec<(f64, f64)> {
    shape
        .outline(72)
        .iter()
        .map(|p| (p.x * 1e3, p.y * 1e3))
        .collect()
}

/// Figure 13 (all methods) or Figures 10-12 (`only` one baseline): the
/// obstacles and the paths at six instants, on one scale with equal axes.
pub fn paths(
    scene: &Scene,
    r: &CompareResults,
    only: Option<PlannerKind>,
    path: &Path,
) -> Result<(), String> {
    let methods: Vec<_> = r
        .methods
        .iter()
        .filter(|m| only.is_none_or(|k| k == m.method))
        .collect();
    let Some(first) = methods.first() else {
        return Err("no method to draw".into());
    };
    let instants: Vec<f64> = first.snapshots.iter().map(|s| s.t).collect();
    let (cols, rows) = (3usize, instants.len().div_ceil(3).max(1));
    let (panel_w, panel_h) = (560u32, 420u32);
    let (xr, yr) = view(scene, &methods, &instants, (panel_w, panel_h));
    let title = match only {
        None => "Figure 13: obstacles and each method's path (GTVP's feature points as black dots)"
            .to_string(),
        Some(k) => format!(
            "{}'s paths among the obstacles (as the paper's Figures 10-12)",
            k.label()
        ),
    };
    let root = SVGBackend::new(path, (panel_w * cols as u32, panel_h * rows as u32 + 50))
        .into_drawing_area();
    root.fill(&WHITE).map_err(text)?;
    let root = root.titled(&title, (FONT, 22)).map_err(text)?;
    let panels = root.split_evenly((rows, cols));
    for (i, (panel, &t)) in panels.iter().zip(&instants).enumerate() {
        let letter = (b'a' + i as u8) as char;
        draw_panel(panel, scene, &methods, (t, letter), only, (&xr, &yr))?;
    }
    root.present().map_err(text)
}

/// One view (mm) for every panel: obstacles, paths, start and end, with
/// equal scales on both axes filling a panel's plot area.
fn view(
    scene: &Scene,
    methods: &[&MethodResults],
    instants: &[f64],
    (panel_w, panel_h): (u32, u32),
) -> (Range<f64>, Range<f64>) {
    // One view for all panels: obstacles, paths, start and end.
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    let mut take = |x: f64, y: f64| {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    };
    for &t in instants {
        for o in scene.obstacles_at(t) {
            for (x, y) in outline(&o.shape) {
                take(x, y);
            }
        }
    }
    for m in methods {
        for s in &m.snapshots {
            for p in &s.path_mm {
                take(p[0], p[1]);
            }
        }
    }
    // Equal scales on both axes, filling the panel's plot area.
    let (plot_w, plot_h) = (panel_w as f64 - 70.0, panel_h as f64 - 80.0);
    let pad = 80.0;
    let (mut w, mut h) = (x1 - x0 + 2.0 * pad, y1 - y0 + 2.0 * pad);
    if w / h > plot_w / plot_h {
        h = w * plot_h / plot_w;
    } else {
        w = h * plot_w / plot_h;
    }
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    (
        (cx - w / 2.0)..(cx + w / 2.0),
        (cy - h / 2.0)..(cy + h / 2.0),
    )
}

/// The panel of instant `t` (lettered `letter`): obstacles filled, each
/// method's path, GTVP's feature points or the baselines' nodes, x_start
/// and x_end; the first panel carries the legend.
fn draw_panel(
    panel: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    scene: &Scene,
    methods: &[&MethodResults],
    (t, letter): (f64, char),
    only: Option<PlannerKind>,
    (xr, yr): (&Range<f64>, &Range<f64>),
) -> Result<(), String> {
    let first = letter == 'a';
    let mut chart = ChartBuilder::on(panel)
        .caption(format!("({}) t = {t} s", letter), (FONT, 16))
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(50)
        .build_cartesian_2d(xr.clone(), yr.clone())
        .map_err(text)?;
    chart
        .configure_mesh()
        .x_desc("x (mm)")
        .y_desc("y (mm)")
        .x_labels(6)
        .y_labels(5)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(text)?;
    let obstacles = scene.obstacles_at(t);
    chart
        .draw_series(
            obstacles
                .iter()
                .map(|o| Polygon::new(outline(&o.shape), RGBColor(40, 40, 40).filled())),
        )
        .map_err(text)?;
    for m in methods {
        let Some(s) = m.snapshots.iter().find(|s| s.t == t) else {
            continue;
        };
        let c = colour(m.method);
        let style = if only.is_some() {
            RED.stroke_width(2)
        } else {
            c.stroke_width(2)
        };
        let series = chart
            .draw_series(LineSeries::new(
                s.path_mm.iter().map(|p| (p[0], p[1])),
                style,
            ))
            .map_err(text)?;
        if first {
            let label = if s.path_mm.is_empty() {
                format!("{} (no path)", m.label)
            } else {
                m.label.clone()
            };
            series
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        if m.method.is_sampling() {
            chart
                .draw_series(
                    s.path_mm
                        .iter()
                        .map(|p| Circle::new((p[0], p[1]), 2, style.color.filled())),
                )
                .map_err(text)?;
        } else {
            chart
                .draw_series(
                    s.feature_points_mm
                        .iter()
                        .map(|p| Circle::new((p[0], p[1]), 3, BLACK.filled())),
                )
                .map_err(text)?;
        }
    }
    let ends = [scene.task.start, scene.task.end];
    chart
        .draw_series(
            ends.iter()
                .map(|p| Cross::new((p.x * 1e3, p.y * 1e3), 6, BLACK.stroke_width(2))),
        )
        .map_err(text)?;
    if first {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()
            .map_err(text)?;
    }
    Ok(())
}

/// Figure 9: clearance of every key node of the simulated robot over the window (GTVP).
pub fn node_clearance(r: &CompareResults, path: &Path) -> Result<(), String> {
    let f = &r.fig9;
    let (w0, w1) = (r.window[0], r.window[1]);
    // The nodes near obstacles are what the figure is for: nodes farther
    // than CUT leave the plot at its top.
    const CUT: f64 = 400.0;
    let top = f
        .nodes
        .iter()
        .flatten()
        .copied()
        .filter(|d| d.is_finite())
        .fold(r.safety_distance_mm * 2.0, f64::max)
        .min(CUT);
    let root = SVGBackend::new(path, (1000, 620)).into_drawing_area();
    root.fill(&WHITE).map_err(text)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "Figure 9: clearance of each key node of the simulated snake (GTVP), t = {w0}..{w1} s"
            ),
            (FONT, 20),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(w0..w1, 0.0..top)
        .map_err(text)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc(if top >= CUT {
            format!("clearance of the body's surface at the node (mm, axis cut at {CUT:.0})")
        } else {
            "clearance of the body's surface at the node (mm)".into()
        })
        .y_label_formatter(&|v| format!("{v:.0}"))
        .draw()
        .map_err(text)?;
    let n = f.nodes.len().max(1);
    for (k, series) in f.nodes.iter().enumerate() {
        let c = HSLColor(k as f64 / n as f64 * 0.85, 0.75, 0.45);
        // Only the stretches below the cut: plotters would draw the rest along the top edge.
        let mut runs: Vec<Vec<(f64, f64)>> = vec![vec![]];
        for (t, d) in f.t.iter().zip(series) {
            if *d <= top {
                if let Some(r) = runs.last_mut() {
                    r.push((*t, *d));
                }
            } else if runs.last().is_some_and(|r| !r.is_empty()) {
                runs.push(vec![]);
            }
        }
        let s = chart
            .draw_series(
                runs.into_iter()
                    .filter(|r| !r.is_empty())
                    .map(|r| PathElement::new(r, c.stroke_width(1))),
            )
            .map_err(text)?;
        s.label(format!("d{}", k + 1))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2)));
    }
    chart
        .draw_series(DashedLineSeries::new(
            [(w0, r.safety_distance_mm), (w1, r.safety_distance_mm)],
            10,
            6,
            BLACK.stroke_width(2),
        ))
        .map_err(text)?
        .label(format!("safety distance {} mm", r.safety_distance_mm))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLACK.stroke_width(2)));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font((FONT, 11))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(text)?;
    root.present().map_err(text)
}
