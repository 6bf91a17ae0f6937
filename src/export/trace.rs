//! `gtvp scene ... --trace FILE.jsonl`: one JSON object per physics step, in
//! scene units (format in the README), so that scripts outside the project
//! can check clearance independently.

use std::io::Write;

use serde_json::{Value, json};

use crate::sim::run::{Observer, StepView};

/// Writes one line per step; the first write error is kept and reported at the end.
pub struct TraceWriter<W: Write> {
    out: W,
    error: Option<std::io::Error>,
}

impl<W: Write> TraceWriter<W> {
    pub fn new(out: W) -> Self {
        Self { out, error: None }
    }

    /// Flush, and return the first error met.
    pub fn finish(mut self) -> std::io::Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.out.flush()
    }
}

pub fn step_json(v: &StepView<'_>) -> Value {
    let k = v.scene.units.from_si();
    let obstacles: Vec<Value> = v
        .scene
        .obstacles
        .iter()
        .map(|o| {
            let p = v.scene.pose_at(o, v.t);
            json!({"name": o.name, "x": p.translation.x * k, "y": p.translation.y * k, "theta": p.angle})
        })
        .collect();
    let links: Vec<Value> = v
        .world
        .links
        .iter()
        .zip(&v.measurement.link_axes)
        .map(|(l, (a, b))| json!({"name": l.name, "a": [a.x * k, a.y * k], "b": [b.x * k, b.y * k], "radius": l.radius * k}))
        .collect();
    let segments: Vec<Value> = v
        .controller
        .pieces()
        .iter()
        .map(|b| json!({"control_points": b.points.iter().map(|p| [p.x * k, p.y * k]).collect::<Vec<_>>()}))
        .collect();
    let m = v.measurement;
    json!({
        "t": v.t,
        "obstacles": obstacles,
        "links": links,
        "path": {"segments": segments},
        "clearance": {"min": m.min_clearance * k, "per_node": m.node_clearance.iter().map(|d| d * k).collect::<Vec<_>>()},
        "contacts": m.contacts,
        "status": v.status.name(),
        "mode": v.controller.mode(),
        "plan_time_us": v.replan.map(|r| r.plan_time_us),
    })
}

impl<W: Write> Observer for TraceWriter<W> {
    fn on_step(&mut self, v: &StepView<'_>) {
        if self.error.is_some() {
            return;
        }
        let line = step_json(v);
        if let Err(e) = serde_json::to_writer(&mut self.out, &line)
            .map_err(std::io::Error::from)
            .and_then(|_| self.out.write_all(b"\n"))
        {
            self.error = Some(e);
        }
    }
}
