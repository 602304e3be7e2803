//! The checkpoint of a run: the solver's state with what the recorder carries
//! between steps, written atomically and read back only for the very same run.

use crate::integrity::{CHECKPOINT_FILE, Identity, RefusedCheckpoint};
use crate::io::{WriteError, write_atomic};
use std::path::Path;

/// What the recorder carries between steps (floats as bits: exact).
#[derive(serde::Serialize, serde::Deserialize)]
pub(super) struct RecorderState {
    pub next_snapshot: usize,
    pub next_history: u64,
    pub max_kinetic: u64,
    pub e0: u64,
    pub snapshots: Vec<(u64, String)>,
    pub last_fragments: Option<String>,
    pub wall_before: f64,
    pub history: String,
    pub visar: Vec<String>,
}

/// Writes the checkpoint (header, checksums and the run's identity: see
/// [`crate::integrity`]) atomically, so a kill mid-write leaves the previous one.
pub(super) fn write_checkpoint(
    dir: &Path,
    identity: &Identity,
    state: &RecorderState,
    sim_bytes: &[u8],
) -> Result<(), WriteError> {
    let json = serde_json::to_value(state).expect("recorder state serialises");
    let bytes = crate::integrity::encode(identity, json, sim_bytes);
    write_atomic(&dir.join(CHECKPOINT_FILE), &bytes)
}

/// The checkpoint of `dir`, verified and of this very run; `None` when there is none.
pub(super) fn read_checkpoint(
    dir: &Path,
    identity: &Identity,
) -> Result<Option<(RecorderState, Vec<u8>)>, RefusedCheckpoint> {
    let Some(c) = crate::integrity::read_checkpoint(dir, identity)? else {
        return Ok(None);
    };
    let state = serde_json::from_value(c.loop_state).map_err(|e| RefusedCheckpoint {
        path: dir.join(CHECKPOINT_FILE),
        reason: format!("is corrupt (unreadable run-loop state: {e})"),
        other_case: false,
    })?;
    Ok(Some((state, c.solver)))
}

/// When the next checkpoint is due: every so many steps and/or minutes of wall time
/// since the last one.
pub(super) struct CheckpointClock {
    every_steps: Option<u64>,
    every_minutes: Option<f64>,
    last_step: u64,
    last_time: std::time::Instant,
}

impl CheckpointClock {
    /// The clock of a run at step `step`, with the run's options.
    pub fn new(step: u64, every_steps: Option<u64>, every_minutes: Option<f64>) -> Self {
        CheckpointClock {
            every_steps,
            every_minutes,
            last_step: step,
            last_time: std::time::Instant::now(),
        }
    }

    /// Whether a checkpoint is due at step `step`.
    pub fn due(&self, step: u64) -> bool {
        let due_steps = self.every_steps.is_some_and(|n| step >= self.last_step + n);
        let due_time = self
            .every_minutes
            .is_some_and(|m| self.last_time.elapsed().as_secs_f64() >= 60.0 * m);
        due_steps || due_time
    }

    /// A checkpoint was written at step `step`.
    pub fn reset(&mut self, step: u64) {
        self.last_step = step;
        self.last_time = std::time::Instant::now();
    }
}
