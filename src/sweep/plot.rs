//! Heat maps of a sweep, as SVG with plotters (as `gtvp compare` draws):
//! for every pair of swept parameters, the failure rate and the median
//! minimum clearance of the trials at each pair of values, over everything
//! else the sweep varied (scenes, seeds, the other parameters).

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::table::{Column, Table};
use crate::geometry::Units;
use crate::stats::Stats;

const FONT: &str = "sans-serif";

/// The columns a sweep varied, in the order the heat maps pair them: the
/// planner, its parameters, then the scene variants and the controller.
pub fn axis_columns(table: &Table) -> Vec<String> {
    let tunable = crate::planner::PlannerParams::TUNABLE.map(|t| t.range.field);
    let parameter = |f: &str| {
        table.columns.iter().map(|(n, _)| n.clone()).find(|n| {
            // A length is named with its unit: `margin_mm`.
            let unit = n.strip_prefix(f);
            unit == Some("")
                || unit
                    .and_then(|u| u.strip_prefix('_'))
                    .and_then(Units::parse)
                    .is_some()
        })
    };
    let others = [
        "size_scale",
        "speed_scale",
        "replan_period_s",
        "dt_s",
        "adoption",
        "prediction",
    ];
    std::iter::once("planner".to_string())
        .chain(tunable.iter().filter_map(|f| parameter(f)))
        .chain(others.iter().map(|s| s.to_string()))
        .filter(|n| distinct(&labels(table, n)).len() > 1)
        .collect()
}

/// Row labels of a column (its values as text).
pub fn labels(table: &Table, name: &str) -> Vec<String> {
    let Some(c) = table.column(name) else {
        return vec![];
    };
    (0..c.len())
        .map(|i| match c {
            Column::Text(v) => v[i].clone().unwrap_or_default(),
            Column::Number(v) => v[i].map_or(String::new(), |x| format!("{}", round(x))),
            Column::Count(v) => v[i].map_or(String::new(), |x| x.to_string()),
            Column::Flag(v) => v[i].to_string(),
        })
        .collect()
}

/// Six significant digits: a value converted to the table's units prints as written.
fn round(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let scale = 10f64.powi(5 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

/// Distinct labels, numbers in numeric order.
fn distinct(labels: &[String]) -> Vec<String> {
    let mut d: Vec<String> = labels.to_vec();
    d.sort_by(|a, b| match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => x.total_cmp(&y),
        _ => a.cmp(b),
    });
    d.dedup();
    d
}

/// One heat map's cells: per (x, y) label pair, the failure rate and the
/// median minimum clearance (`None` where no trial ran to the end).
pub struct Cells {
    pub x: (String, Vec<String>),
    pub y: (String, Vec<String>),
    /// `[iy][ix]`
    pub failure_rate: Vec<Vec<Option<f64>>>,
    pub median_clearance: Vec<Vec<Option<f64>>>,
}

pub fn cells(table: &Table, x: &str, y: &str, clearance: &str) -> Cells {
    let (lx, ly) = (labels(table, x), labels(table, y));
    let (dx, dy) = (distinct(&lx), distinct(&ly));
    let failed = match table.column("failed") {
        Some(Column::Flag(v)) => v.clone(),
        _ => vec![false; table.rows()],
    };
    let clear = match table.column(clearance) {
        Some(Column::Number(v)) => v.clone(),
        _ => vec![None; table.rows()],
    };
    let mut failure_rate = vec![vec![None; dx.len()]; dy.len()];
    let mut median_clearance = vec![vec![None; dx.len()]; dy.len()];
    for (iy, vy) in dy.iter().enumerate() {
        for (ix, vx) in dx.iter().enumerate() {
            let rows: Vec<usize> = (0..table.rows())
                .filter(|&r| &lx[r] == vx && &ly[r] == vy)
                .collect();
            if rows.is_empty() {
                continue;
            }
            let n_failed = rows.iter().filter(|&&r| failed[r]).count();
            failure_rate[iy][ix] = Some(n_failed as f64 / rows.len() as f64);
            let c: Vec<f64> = rows.iter().filter_map(|&r| clear[r]).collect();
            median_clearance[iy][ix] = (!c.is_empty()).then(|| Stats::of(&c).median);
        }
    }
    Cells {
        x: (x.to_string(), dx),
        y: (y.to_string(), dy),
        failure_rate,
        median_clearance,
    }
}

fn text<E: std::fmt::Debug>(e: E) -> String {
    format!("{e:?}")
}

/// White to red.
fn failure_colour(v: f64) -> RGBColor {
    let v = v.clamp(0.0, 1.0);
    RGBColor(
        255 - (41.0 * v) as u8,
        (255.0 - 216.0 * v) as u8,
        (255.0 - 215.0 * v) as u8,
    )
}

/// Red (at or below `low`) through white to blue (at `high`).
fn clearance_colour(v: f64, low: f64, high: f64) -> RGBColor {
    let f = ((v - low) / (high - low).max(1e-12)).clamp(0.0, 1.0);
    if f < 0.5 {
        let g = f * 2.0;
        RGBColor(
            214 + (41.0 * g) as u8,
            (39.0 + 216.0 * g) as u8,
            (40.0 + 215.0 * g) as u8,
        )
    } else {
        let g = (f - 0.5) * 2.0;
        RGBColor(
            (255.0 - 224.0 * g) as u8,
            (255.0 - 136.0 * g) as u8,
            (255.0 - 75.0 * g) as u8,
        )
    }
}

/// Draw one panel: a grid of coloured cells with their values written in.
fn panel(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    c: &Cells,
    title: &str,
    values: &[Vec<Option<f64>>],
    colour: &dyn Fn(f64) -> RGBColor,
    format: &dyn Fn(f64) -> String,
) -> Result<(), String> {
    let (nx, ny) = (c.x.1.len(), c.y.1.len());
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 18))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(90)
        .build_cartesian_2d(0f64..nx as f64, 0f64..ny as f64)
        .map_err(text)?;
    let (xs, ys) = (c.x.1.clone(), c.y.1.clone());
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(c.x.0.as_str())
        .y_desc(c.y.0.as_str())
        .x_labels(nx * 2 + 1)
        .y_labels(ny * 2 + 1)
        .x_label_formatter(&|v| cell_label(&xs, *v))
        .y_label_formatter(&|v| cell_label(&ys, *v))
        .label_style((FONT, 14))
        .draw()
        .map_err(text)?;
    for (iy, row) in values.iter().enumerate() {
        for (ix, v) in row.iter().enumerate() {
            let (x0, y0) = (ix as f64, iy as f64);
            let fill = v.map_or(RGBColor(200, 200, 200), colour);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x0, y0), (x0 + 1.0, y0 + 1.0)],
                    fill.filled(),
                )))
                .map_err(text)?;
            let label = v.map_or("-".to_string(), format);
            chart
                .draw_series(std::iter::once(Text::new(
                    label,
                    (x0 + 0.38, y0 + 0.55),
                    (FONT, 15).into_font().color(&BLACK),
                )))
                .map_err(text)?;
        }
    }
    Ok(())
}

/// The label of the cell whose centre is at `v` (labels sit at centres only).
fn cell_label(labels: &[String], v: f64) -> String {
    let i = v - 0.5;
    if (i - i.round()).abs() < 1e-6 && i >= 0.0 {
        labels.get(i.round() as usize).cloned().unwrap_or_default()
    } else {
        String::new()
    }
}

/// Write one SVG per pair of swept parameters next to `stem` and return
/// their paths. `clearance` is the clearance column and the units it is in,
/// `safety` the safety distance in those units (the clearance scale's red end).
pub fn heat_maps(
    table: &Table,
    stem: &Path,
    (clearance, units): (&str, Units),
    safety: f64,
) -> Result<Vec<PathBuf>, String> {
    let axes = axis_columns(table);
    let unit = units.symbol();
    let decimals = units.decimals();
    let mut written = Vec::new();
    for (i, x) in axes.iter().enumerate() {
        for y in &axes[i + 1..] {
            let c = cells(table, x, y, clearance);
            let all: Vec<f64> = c
                .median_clearance
                .iter()
                .flatten()
                .flatten()
                .copied()
                .collect();
            let high = all.iter().copied().fold(safety * 2.0, f64::max);
            let path = PathBuf::from(format!("{}_{x}_{y}.svg", stem.display()));
            let root = SVGBackend::new(&path, (1200, 520)).into_drawing_area();
            root.fill(&WHITE).map_err(text)?;
            let panels = root.split_evenly((1, 2));
            let trials = table.rows();
            panel(
                &panels[0],
                &c,
                &format!("failure rate ({trials} trials)"),
                &c.failure_rate,
                &failure_colour,
                &|v| format!("{:.0} %", v * 100.0),
            )?;
            panel(
                &panels[1],
                &c,
                &format!("median min clearance ({unit}; red at the safety {safety:.decimals$})"),
                &c.median_clearance,
                &|v| clearance_colour(v, safety, high),
                &|v| format!("{v:.decimals$}"),
            )?;
            root.present().map_err(text)?;
            written.push(path.clone());
        }
    }
    Ok(written)
}
