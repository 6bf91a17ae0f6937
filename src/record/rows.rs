//! The rows logged at every replan, kept per entity and sent as one chunk
//! per entity.
//!
//! A replan logs some forty entities (the 18 links, the path, the obstacles
//! and GTVP's points in both views). Sent one `log` call each, every row
//! crossed the SDK's channel to its batcher thread with its size measured on
//! the way, and the batcher then gathered the rows back into chunks: in a
//! recorded every-step run that was over a third of the recorder's time. Here
//! a row is serialised when it is logged, as before, but it waits in this
//! buffer, and [`Rows::send`] hands the batcher one finished chunk per
//! entity. Each row keeps the `RowId` it was given when it was logged, so
//! the viewer orders rows (and a `Clear` against the rows it clears) as if
//! they had been sent one by one.
//!
//! Limitation: these rows carry only the recording's own timelines
//! (`sim_time`, `step`), not the SDK's `log_time` and `log_tick`.

use std::collections::{HashMap, HashSet};
use std::sync::mpsc;
use std::thread::JoinHandle;

use rerun::log::{Chunk, RowId};
use rerun::time::{TimeCell, TimePoint};
use rerun::{
    AsComponents, EntityPath, RecordingStream, RecordingStreamResult, SerializedComponentBatch,
};

/// Rows waiting to be sent, by entity, in the order they were logged.
type Batch = HashMap<EntityPath, Vec<Row>>;

/// The rows of the replans logged so far, and the thread that makes them
/// into chunks.
pub struct Rows {
    time: TimePoint,
    waiting: Batch,
    len: usize,
    /// The entities whose constant components have been logged.
    constant_logged: HashSet<EntityPath>,
    to_chunks: Option<mpsc::Sender<Batch>>,
    chunker: Option<JoinHandle<RecordingStreamResult<()>>>,
    rec: RecordingStream,
}

struct Row {
    id: RowId,
    time: TimePoint,
    batches: Vec<SerializedComponentBatch>,
}

impl Rows {
    /// Rows for `rec`. Gathering a batch's rows into chunks (arrow's concat)
    /// costs about what serialising them did, so it runs on a thread of its
    /// own, off the simulation's.
    pub fn new(rec: RecordingStream) -> Self {
        let (to_chunks, batches) = mpsc::channel::<Batch>();
        let stream = rec.clone();
        let chunker = std::thread::Builder::new()
            .name("gtvp_rows".into())
            .spawn(move || {
                for batch in batches {
                    send_chunks(&stream, batch)?;
                }
                Ok(())
            });
        Self {
            time: TimePoint::default(),
            waiting: Batch::new(),
            len: 0,
            constant_logged: HashSet::new(),
            to_chunks: Some(to_chunks),
            // The thread cannot be spawned only when the process is out of
            // threads; the rows are then sent from here.
            chunker: chunker.ok(),
            rec,
        }
    }

    /// Log what follows at simulated time `t` (s), physics step `step`.
    pub fn at(&mut self, t: f64, step: i64) {
        let sim_time = std::time::Duration::try_from_secs_f64(t).unwrap_or_default();
        self.time = TimePoint::from([
            ("sim_time", TimeCell::from(sim_time)),
            ("step", TimeCell::from_sequence(step)),
        ]);
    }

    /// Serialise `what` as a row of `path` at the current time.
    pub fn log(&mut self, path: impl Into<EntityPath>, what: &dyn AsComponents) {
        self.push(path.into(), what.as_serialized_batches());
    }

    /// Serialise `changing` as a row of `path`, with `constant` (colours,
    /// radii, labels: what stays the same from replan to replan) only in the
    /// entity's first row. The viewer reads each component at its latest
    /// row, so every later instant shows the same as if `constant` were in
    /// every row; a replan's rows are half as many components. Not for an
    /// entity that a `Clear` may empty.
    pub fn log_with<C: AsComponents>(
        &mut self,
        path: impl Into<EntityPath>,
        changing: &dyn AsComponents,
        constant: impl FnOnce() -> C,
    ) {
        let path = path.into();
        let mut batches = changing.as_serialized_batches();
        if self.constant_logged.insert(path.clone()) {
            batches.extend(constant().as_serialized_batches());
        }
        self.push(path, batches);
    }

    fn push(&mut self, path: EntityPath, batches: Vec<SerializedComponentBatch>) {
        let row = Row {
            id: RowId::new(),
            time: self.time.clone(),
            batches,
        };
        self.waiting.entry(path).or_default().push(row);
        self.len += 1;
    }

    /// How many rows wait.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Send every waiting row, one chunk per entity.
    pub fn send(&mut self) -> RecordingStreamResult<()> {
        let batch = std::mem::take(&mut self.waiting);
        self.len = 0;
        let batch = match (&self.chunker, &self.to_chunks) {
            (Some(_), Some(to_chunks)) => match to_chunks.send(batch) {
                Ok(()) => return Ok(()),
                // The thread has stopped on an error, which `finish` returns.
                Err(mpsc::SendError(batch)) => batch,
            },
            _ => batch,
        };
        send_chunks(&self.rec, batch)
    }

    /// Send what waits and wait for the chunks to be handed to the stream.
    pub fn finish(&mut self) -> RecordingStreamResult<()> {
        self.send()?;
        self.to_chunks = None;
        match self.chunker.take().map(JoinHandle::join) {
            Some(Ok(sent)) => sent,
            Some(Err(_)) => Err(rerun::RecordingStreamError::Chunk(
                rerun::log::ChunkError::Malformed {
                    reason: "the thread making chunks of the rows panicked".into(),
                },
            )),
            None => Ok(()),
        }
    }
}

impl Drop for Rows {
    /// A run that ends on an error drops the recorder unfinished: its rows
    /// still reach the stream (and the file), as rows logged directly do.
    fn drop(&mut self) {
        if self.chunker.is_some() {
            // The error, if any, has nowhere to go: the run's own is reported.
            let _ = self.finish();
        }
    }
}

/// Each entity's rows of `batch` as one chunk, handed to `rec`.
fn send_chunks(rec: &RecordingStream, batch: Batch) -> RecordingStreamResult<()> {
    for (path, rows) in batch {
        let chunk = rows
            .into_iter()
            .fold(Chunk::builder(path), |chunk, r| {
                chunk.with_serialized_batches(r.id, r.time, r.batches)
            })
            .build()?;
        rec.send_chunk(chunk);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The entity paths of the data chunks in `msgs`.
    fn entities(msgs: &[rerun::log::LogMsg]) -> Vec<String> {
        msgs.iter()
            .filter_map(|m| match m {
                rerun::log::LogMsg::ArrowMsg(_, arrow) => Chunk::from_arrow_msg(arrow).ok(),
                _ => None,
            })
            .map(|c| c.entity_path().to_string())
            .collect()
    }

    #[test]
    fn rows_reach_the_stream_finished_or_dropped() {
        for finished in [true, false] {
            let (rec, storage) = rerun::RecordingStreamBuilder::new("rows_test")
                .memory()
                .expect("a memory recording");
            let mut rows = Rows::new(rec.clone());
            for step in 0..3 {
                rows.at(step as f64 * 0.1, step);
                rows.log("a", &rerun::Points3D::new([[0.0, 0.0, step as f32]]));
                rows.log_with("b", &rerun::Points3D::new([[1.0, 0.0, 0.0]]), || {
                    rerun::Points3D::update_fields().with_radii([0.1])
                });
            }
            if finished {
                rows.finish().expect("sent");
            }
            drop(rows);
            rec.flush_blocking().expect("flushed");
            let mut sent = entities(&storage.take());
            sent.retain(|e| !e.starts_with("/__"));
            sent.sort();
            assert_eq!(sent, ["/a", "/b"], "finished: {finished}");
        }
    }
}
