//! A run's record opened for checking: its typed summary (the case as run, its
//! materials), its snapshots, histories and tables, with the accessors the kinds share.

use super::{AcceptanceError, Validation};
use crate::record::{
    RecordError, RunSummary, Snapshot, SnapshotReader, read_summary, read_time_series_csv,
};
use shatter_cases::spec::{
    CaseSpec, DamageSpec, EosSpec, LoadingSpec, MaterialSpec, MieGruneisenSpec, ShapeSpec,
    StrengthSpec,
};
use std::path::Path;

/// A run's record, verified against its manifest.
pub struct Record<'a> {
    /// The run directory.
    pub dir: &'a Path,
    /// Its summary.
    pub summary: RunSummary,
    pub(crate) read_snapshot: SnapshotReader<'a>,
}

/// Parameters of one kind, taken out of the [`super::Reference`] a table names.
pub trait FromReference: Sized {
    /// The kind's parameters, or `None` when the reference is of another kind.
    fn from_reference(reference: super::Reference) -> Option<Self>;
    /// The kind's name, as a table gives it.
    const KIND: &'static str;
}

impl<'a> Record<'a> {
    /// The record of `dir`, verified against its manifest before any file is read.
    pub fn open(dir: &'a Path, read_snapshot: SnapshotReader<'a>) -> Result<Self, RecordError> {
        let summary = read_summary(dir)?;
        crate::manifest::verify_record(dir, &summary)?;
        Ok(Record {
            dir,
            summary,
            read_snapshot,
        })
    }

    /// The case as run.
    pub fn case(&self) -> &CaseSpec {
        &self.summary.case_spec
    }

    /// The case's `[validation]` table, read.
    pub fn validation(&self) -> Result<Validation, AcceptanceError> {
        let table = self
            .summary
            .validation()
            .ok_or_else(|| self.missing("a [validation] table"))?;
        super::read_table(table).map_err(|e| self.missing(format!("validation: {}", e.message)))
    }

    /// The parameters of kind `P` the case's table gives; an error if it names another.
    pub fn params<P: FromReference>(&self) -> Result<P, AcceptanceError> {
        P::from_reference(self.validation()?.reference)
            .ok_or_else(|| self.missing(format!("a {} validation block", P::KIND)))
    }

    /// An error naming what the record lacks.
    pub fn missing(&self, what: impl Into<String>) -> AcceptanceError {
        AcceptanceError::Missing {
            run: self.dir.display().to_string(),
            what: what.into(),
        }
    }

    /// The fragment table of the run's last snapshot.
    pub fn fragments(&self) -> Result<Snapshot, AcceptanceError> {
        let file = self
            .summary
            .fragments
            .as_deref()
            .ok_or_else(|| self.missing("a fragments file in the summary"))?;
        Ok(read_time_series_csv(self.dir.join(file))?)
    }

    /// The run's base lattice spacing (m).
    pub fn spacing(&self) -> f64 {
        self.summary.spacing
    }

    /// Snapshot `index_from_end` (0: the last) with its time.
    pub fn snapshot(&self, index_from_end: usize) -> Result<(f64, Snapshot), AcceptanceError> {
        let n = self.summary.snapshots.len();
        let s = n
            .checked_sub(1 + index_from_end)
            .and_then(|k| self.summary.snapshots.get(k))
            .ok_or_else(|| self.missing("snapshots"))?;
        Ok((s.time, (self.read_snapshot)(self.dir, s)?))
    }

    /// The time of the last snapshot (s).
    pub fn last_snapshot_time(&self) -> Result<f64, AcceptanceError> {
        self.summary
            .snapshots
            .last()
            .map(|s| s.time)
            .ok_or_else(|| self.missing("snapshots"))
    }

    /// The smallest value of each of `columns` over every snapshot (no node through a
    /// wall or across the axis at any time, not only at the end).
    pub fn minima_over_snapshots<const N: usize>(
        &self,
        columns: [&str; N],
    ) -> Result<[f64; N], AcceptanceError> {
        let mut minima = [f64::INFINITY; N];
        for k in 0..self.summary.snapshots.len() {
            let (_, snap) = self.snapshot(k)?;
            for (m, name) in minima.iter_mut().zip(columns) {
                *m = self.column(&snap, name)?.iter().cloned().fold(*m, f64::min);
            }
        }
        Ok(minima)
    }

    /// Column `name` of `snap`, or an error naming it.
    pub fn column<'s>(&self, snap: &'s Snapshot, name: &str) -> Result<&'s [f64], AcceptanceError> {
        snap.column(name)
            .ok_or_else(|| self.missing(format!("column `{name}`")))
    }

    /// The energy time series.
    pub fn history(&self) -> Result<Snapshot, AcceptanceError> {
        Ok(read_time_series_csv(self.dir.join(&self.summary.history))?)
    }

    /// A VISAR trace `visar_<probe>.csv` of the run: (times, velocities).
    pub fn visar_trace(&self, probe: &str) -> Result<(Vec<f64>, Vec<f64>), AcceptanceError> {
        Ok(crate::record::read_visar(self.dir, probe)?)
    }

    /// Extent along x (m) of body `body`'s shape: a line's [min, max] or a rectangle's x.
    pub fn body_x_extent(&self, body: usize) -> Result<(f64, f64), AcceptanceError> {
        match self.case().bodies.get(body).map(|b| &b.shape) {
            Some(ShapeSpec::Line { min, max }) => Ok((*min, *max)),
            Some(ShapeSpec::Rectangle { min, max }) if !min.is_empty() && !max.is_empty() => {
                Ok((min[0], max[0]))
            }
            _ => Err(self.missing(format!("bodies.{body}.shape.min of a line or rectangle"))),
        }
    }

    /// The material of body `body`.
    pub fn material(&self, body: usize) -> Result<&MaterialSpec, AcceptanceError> {
        self.summary.material_of_body(body).ok_or_else(|| {
            let name = self
                .case()
                .bodies
                .get(body)
                .map_or("?", |b| b.material.as_str());
            self.missing(format!("materials.{name}"))
        })
    }

    /// γ of body `body`'s ideal-gas EOS.
    pub fn gamma(&self, body: usize) -> Result<f64, AcceptanceError> {
        match self.material(body)?.eos {
            EosSpec::IdealGas { gamma } => Ok(gamma),
            _ => Err(self.missing(format!("an ideal-gas γ for body {body}"))),
        }
    }

    /// Body `body`'s Mie-Grüneisen EOS.
    pub fn mie_gruneisen(&self, body: usize) -> Result<crate::MieGruneisen, AcceptanceError> {
        match self.material(body)?.eos {
            EosSpec::MieGruneisen(ref mg) => Ok(crate::MieGruneisen::from(mg)),
            _ => Err(self.missing(format!("a Mie-Grüneisen EOS for body {body}"))),
        }
    }

    /// ρ0 and the bulk modulus of body `body`'s linear EOS.
    pub fn linear_eos(&self, body: usize) -> Result<(f64, f64), AcceptanceError> {
        match self.material(body)?.eos {
            EosSpec::Linear { rho0, bulk_modulus } => Ok((rho0, bulk_modulus)),
            _ => Err(self.missing(format!("bulk_modulus of a linear EOS for body {body}"))),
        }
    }

    /// ρ0 of body `body`'s EOS (linear or Mie-Grüneisen).
    pub fn rho0(&self, body: usize) -> Result<f64, AcceptanceError> {
        match self.material(body)?.eos {
            EosSpec::Linear { rho0, .. } | EosSpec::MieGruneisen(MieGruneisenSpec { rho0, .. }) => {
                Ok(rho0)
            }
            EosSpec::IdealGas { .. } => Err(self.missing(format!("rho0 of body {body}"))),
        }
    }

    /// The shear modulus of an elastic or elastic-plastic body.
    pub fn shear_modulus(&self, body: usize) -> Option<f64> {
        match self.material(body).ok()?.strength {
            StrengthSpec::Elastic { shear_modulus }
            | StrengthSpec::ElasticPlastic { shear_modulus, .. } => Some(shear_modulus),
            _ => None,
        }
    }

    /// The yield stress of an elastic-plastic body.
    pub fn yield_stress(&self, body: usize) -> Option<f64> {
        match self.material(body).ok()?.strength {
            StrengthSpec::ElasticPlastic { yield_stress, .. } => Some(yield_stress),
            _ => None,
        }
    }

    /// G0 and Y0 of a Steinberg-Guinan body.
    pub fn steinberg_guinan(&self, body: usize) -> Option<(f64, f64)> {
        match self.material(body).ok()?.strength {
            StrengthSpec::SteinbergGuinan { g0, y0, .. } => Some((g0, y0)),
            _ => None,
        }
    }

    /// The Steinberg-Guinan G0 of body `body`, or an error naming it.
    pub fn g0(&self, body: usize) -> Result<f64, AcceptanceError> {
        self.steinberg_guinan(body)
            .map(|(g0, _)| g0)
            .ok_or_else(|| self.missing("material /strength/g0"))
    }

    /// The damage model and flaws of the case.
    pub fn damage(&self) -> Result<&DamageSpec, AcceptanceError> {
        self.case()
            .damage
            .as_ref()
            .ok_or_else(|| self.missing("case_spec/damage"))
    }

    /// The speed v0 (m/s) of the case's loading field (a stretch, an expansion or a
    /// uniform velocity).
    pub fn loading_v0(&self) -> Result<f64, AcceptanceError> {
        match &self.case().loading {
            Some(
                LoadingSpec::AxialStretch { v0, .. }
                | LoadingSpec::RadialExpansion { v0, .. }
                | LoadingSpec::Uniform { v0, .. },
            ) => Ok(*v0),
            _ => Err(self.missing("case_spec/loading/v0")),
        }
    }
}
