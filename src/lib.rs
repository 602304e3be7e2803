//! The `shatter` program: runs cases, records their outputs, checks them against
//! references, and runs the quick suite. The command line is in `main.rs`; this
//! library is what the acceptance tests drive.
//!
//! * [`load`]: a case file → a [`shatter_cases::LoadedCase`] checked whole (its scene
//!   by the cases crate, its `[validation]` table by the verification case it names);
//! * [`runner`]: one case → solver run → the record (snapshots, histories, fragments,
//!   flaws, summary.json, checkpoints and resume);
//! * [`integrity`], [`lock`], [`io`]: checksummed records, the run-folder lock, atomic
//!   writes;
//! * [`analysis`]: a record → its checks (through the validation crate);
//! * [`suite`]: the quick suite (every case at its quick tier, and its variants);
//! * [`ladder`]: a case over its rungs, sweep values and seeds, with per-rung
//!   statistics over the seeds;
//! * [`nightly`]: every case at its full tier, resumable, with the history over nights;
//! * [`snapshot`]: a snapshot's fields as CSV, Parquet and VTK, and the reader of the
//!   recorded ones (Parquet where written, else CSV);
//! * [`report`]: the HTML report and its figures; [`table`]: CSV and Parquet tables;
//! * [`provenance`]: the commit, machine and date a result carries.

pub mod analysis;
pub mod integrity;
pub mod io;
pub mod ladder;
pub mod load;
pub mod lock;
pub mod nightly;
pub mod provenance;
pub mod report;
pub mod runner;
pub mod snapshot;
pub mod suite;
pub mod table;
