//! The sweep's results as a table: one row per trial, in trial order,
//! written as Parquet (arrow, the version rerun brings in) and as CSV.
//! Lengths are in the spec's units, each length column named with its
//! unit (`min_clearance_mm`); times in seconds (`_s`) or microseconds (`_us`).

use std::path::Path;
use std::sync::Arc;

use arrow_array::{ArrayRef, BooleanArray, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};

use super::trial::TrialResult;
use crate::geometry::Units;

use crate::planner::PlannerParams;

/// One column's values (a missing value is `None`).
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    Text(Vec<Option<String>>),
    Number(Vec<Option<f64>>),
    Count(Vec<Option<u64>>),
    Flag(Vec<bool>),
}

impl Column {
    pub fn len(&self) -> usize {
        match self {
            Column::Text(v) => v.len(),
            Column::Number(v) => v.len(),
            Column::Count(v) => v.len(),
            Column::Flag(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row `i` as CSV text (empty when missing).
    fn cell(&self, i: usize) -> String {
        match self {
            Column::Text(v) => v[i].as_deref().map_or(String::new(), csv_quoted),
            Column::Number(v) => v[i].map_or(String::new(), |x| x.to_string()),
            Column::Count(v) => v[i].map_or(String::new(), |x| x.to_string()),
            Column::Flag(v) => v[i].to_string(),
        }
    }
}

fn csv_quoted(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Named columns of equal length.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    pub columns: Vec<(String, Column)>,
}

impl Table {
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |(_, c)| c.len())
    }

    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|(n, _)| n == name).map(|(_, c)| c)
    }

    /// The columns whose values do not depend on the machine's speed (all
    /// but wall and plan times).
    pub fn deterministic(&self) -> Table {
        Table {
            columns: self
                .columns
                .iter()
                .filter(|(n, _)| !(n.starts_with("wall") || n.starts_with("plan_time")))
                .cloned()
                .collect(),
        }
    }

    pub fn to_csv(&self) -> String {
        let mut s = self
            .columns
            .iter()
            .map(|(n, _)| n.as_str())
            .collect::<Vec<_>>()
            .join(",");
        s.push('\n');
        for i in 0..self.rows() {
            let cells: Vec<String> = self.columns.iter().map(|(_, c)| c.cell(i)).collect();
            s += &cells.join(",");
            s.push('\n');
        }
        s
    }

    pub fn to_record_batch(&self) -> Result<RecordBatch, String> {
        let mut fields = Vec::new();
        let mut arrays: Vec<ArrayRef> = Vec::new();
        for (name, c) in &self.columns {
            let (ty, array): (DataType, ArrayRef) = match c {
                Column::Text(v) => (DataType::Utf8, Arc::new(StringArray::from(v.clone()))),
                Column::Number(v) => (DataType::Float64, Arc::new(Float64Array::from(v.clone()))),
                Column::Count(v) => (DataType::UInt64, Arc::new(UInt64Array::from(v.clone()))),
                Column::Flag(v) => (DataType::Boolean, Arc::new(BooleanArray::from(v.clone()))),
            };
            fields.push(Field::new(name, ty, !matches!(c, Column::Flag(_))));
            arrays.push(array);
        }
        RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays).map_err(|e| e.to_string())
    }

    /// Write the table as Parquet (Snappy).
    pub fn write_parquet(&self, path: &Path) -> Result<(), String> {
        use parquet::arrow::ArrowWriter;
        use parquet::basic::Compression;
        use parquet::file::properties::WriterProperties;
        let batch = self.to_record_batch()?;
        let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .build();
        let mut writer =
            ArrowWriter::try_new(file, batch.schema(), Some(props)).map_err(|e| e.to_string())?;
        writer.write(&batch).map_err(|e| e.to_string())?;
        writer.close().map_err(|e| e.to_string())?;
        Ok(())
    }
}

/// The results of a sweep, one row per trial, lengths in `units`.
pub fn results_table(results: &[TrialResult], units: Units) -> Table {
    let u = units.symbol();
    let k = units.from_si();
    let mut t = Table::default();
    let mut text = |name: &str, f: &dyn Fn(&TrialResult) -> Option<String>| {
        t.columns.push((
            name.to_string(),
            Column::Text(results.iter().map(f).collect()),
        ));
    };
    text("trial_id", &|r| Some(r.trial.id()));
    text("scene", &|r| Some(r.trial.scene_name()));
    text("family", &|r| {
        r.trial.family().map(|f| f.name().to_string())
    });
    text("planner", &|r| Some(r.trial.planner.name().to_string()));
    text("adoption", &|r| Some(r.trial.adoption.name().to_string()));
    text("prediction", &|r| {
        Some(r.trial.prediction.name().to_string())
    });
    text("error", &|r| r.summary.as_ref().err().cloned());
    text("min_clearance_link", &|r| {
        r.summary.as_ref().ok()?.min_clearance_link.clone()
    });
    text("min_clearance_obstacle", &|r| {
        r.summary.as_ref().ok()?.min_clearance_obstacle.clone()
    });
    let mut count = |name: &str, f: &dyn Fn(&TrialResult) -> Option<u64>| {
        t.columns.push((
            name.to_string(),
            Column::Count(results.iter().map(f).collect()),
        ));
    };
    count("trial", &|r| Some(r.trial.index as u64));
    count("seed", &|r| Some(r.trial.seed));
    let ok = |r: &TrialResult, f: &dyn Fn(&crate::sim::run::RunSummary) -> usize| {
        r.summary.as_ref().ok().map(|s| f(s) as u64)
    };
    count("steps", &|r| ok(r, &|s| s.steps));
    count("contact_steps", &|r| ok(r, &|s| s.contact_steps));
    count("below_safety_steps", &|r| ok(r, &|s| s.below_safety_steps));
    count("holds", &|r| ok(r, &|s| s.holds));
    count("retreats", &|r| ok(r, &|s| s.retreats));
    count("infeasible_ticks", &|r| ok(r, &|s| s.infeasible_ticks));
    count("rejected_ticks", &|r| ok(r, &|s| s.rejected_ticks));
    count("unavoidable_events", &|r| {
        ok(r, &|s| {
            s.unavoidable.iter().filter(|e| e.unavoidable).count()
        })
    });
    t.columns.push((
        "failed".into(),
        Column::Flag(results.iter().map(TrialResult::failed).collect()),
    ));
    let mut number = |name: String, f: &dyn Fn(&TrialResult) -> Option<f64>| {
        t.columns
            .push((name, Column::Number(results.iter().map(f).collect())));
    };
    number("size_scale".into(), &|r| Some(r.trial.size_scale));
    number("speed_scale".into(), &|r| Some(r.trial.speed_scale));
    for tunable in PlannerParams::TUNABLE {
        let field = tunable.range.field;
        let (name, per) = if tunable.length {
            (format!("{field}_{u}"), k)
        } else {
            (field.to_string(), 1.0)
        };
        number(name, &|r| r.params.get(field).map(|v| v * per));
    }
    let summary = |r: &TrialResult, f: &dyn Fn(&crate::sim::run::RunSummary) -> f64| {
        r.summary.as_ref().ok().map(f)
    };
    number("duration_s".into(), &|r| summary(r, &|s| s.duration));
    number("dt_s".into(), &|r| summary(r, &|s| s.dt));
    number("replan_period_s".into(), &|r| {
        summary(r, &|s| s.replan_period)
    });
    number(format!("safety_distance_{u}"), &|r| {
        summary(r, &|s| s.safety_distance * k)
    });
    number(format!("min_clearance_{u}"), &|r| {
        summary(r, &|s| s.min_clearance.value * k).filter(|v| v.is_finite())
    });
    number("min_clearance_t_s".into(), &|r| {
        summary(r, &|s| s.min_clearance.t)
    });
    number("tip_at_end_fraction".into(), &|r| {
        r.summary.as_ref().ok()?.tip_at_end_fraction
    });
    number("deployed_at_s".into(), &|r| {
        r.summary.as_ref().ok()?.deployed_at
    });
    number("diverged_at_s".into(), &|r| {
        r.summary.as_ref().ok()?.diverged_at
    });
    number("plan_time_median_us".into(), &|r| {
        summary(r, &|s| s.plan_time_us.median)
    });
    number("plan_time_p99_us".into(), &|r| {
        summary(r, &|s| s.plan_time_us.p99)
    });
    number("wall_seconds".into(), &|r| Some(r.wall_seconds));
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_quotes_what_needs_it_and_leaves_missing_cells_empty() {
        let t = Table {
            columns: vec![
                (
                    "a".into(),
                    Column::Text(vec![Some("x, \"y\"".into()), None]),
                ),
                ("b".into(), Column::Number(vec![Some(1.5), None])),
                (
                    "wall_seconds".into(),
                    Column::Number(vec![Some(0.1), Some(0.2)]),
                ),
            ],
        };
        assert_eq!(
            t.to_csv(),
            "a,b,wall_seconds\n\"x, \"\"y\"\"\",1.5,0.1\n,,0.2\n"
        );
        assert_eq!(t.deterministic().columns.len(), 2);
        let batch = t.to_record_batch().expect("batch");
        assert_eq!((batch.num_rows(), batch.num_columns()), (2, 3));
    }
}
