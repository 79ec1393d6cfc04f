//! The VTK time series of a run: field frames `fields/NNNNNN.vtr` listed in `fields.pvd` and
//! wall frames `walls/NNNNNN.vtp` listed in `walls.pvd`, at the times [`FrameClock`] picks.
//!
//! Each frame file is written atomically before the `.pvd` that lists it is rewritten
//! (atomically too), so at any instant the `.pvd` parses and every frame it lists is whole.

use super::curves::{write_curves_at, PointArrays};
use super::fields::{selected_fields, FluidView};
use super::pvd::PvdSeries;
use super::vtk::write_rectilinear;
use super::walls::{curve_data, force_density, FORCE_ARRAYS};
use super::{naming, FrameClock, RunFolder};
use crate::grid::Grid;
use crate::ib::IbSystem;
use crate::scene::FieldsSpec;

/// Where the frames of a run stand, for checkpoints: the clock and both `.pvd` lists.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct FramesState {
    clock: FrameClock,
    fields: Vec<(f64, String)>,
    walls: Vec<(f64, String)>,
}

/// Writes the frames of one run.
pub struct Frames {
    folder: RunFolder,
    fields: FieldsSpec,
    clock: FrameClock,
    field_series: PvdSeries,
    wall_series: PvdSeries,
}

impl Frames {
    /// Frames every `every` s (and at the end) holding `fields`, for steps of `dt`.
    pub fn new(folder: &RunFolder, fields: &FieldsSpec, every: f64, dt: f64) -> Self {
        Frames {
            folder: folder.clone(),
            fields: fields.clone(),
            clock: FrameClock::new(every, dt),
            field_series: PvdSeries::new(folder.fields_pvd()),
            wall_series: PvdSeries::new(folder.walls_pvd()),
        }
    }

    /// Whether the state at `t` is a frame (`last`: the run's final state). Call once per
    /// step; false for every step when the scene asks for no fields.
    pub fn due(&mut self, t: f64, last: bool) -> bool {
        self.fields.any() && self.clock.due(t, last)
    }

    pub fn save_state(&self) -> FramesState {
        FramesState {
            clock: self.clock.clone(),
            fields: self.field_series.entries().to_vec(),
            walls: self.wall_series.entries().to_vec(),
        }
    }

    /// A resumed run: the clock and `.pvd` lists as saved; frame files past them (written
    /// after the checkpoint by the run that stopped) are removed, as the resumed run writes
    /// them again.
    pub fn restore_state(&mut self, s: FramesState) -> std::io::Result<()> {
        self.clock = s.clock;
        let (fields, walls) = (s.fields.len(), s.walls.len());
        self.field_series.restore(s.fields)?;
        self.wall_series.restore(s.walls)?;
        let root = self.folder.root();
        for k in fields.. {
            if std::fs::remove_file(root.join(RunFolder::field_frame(k))).is_err() {
                break;
            }
        }
        for k in walls.. {
            if std::fs::remove_file(root.join(RunFolder::wall_frame(k))).is_err() {
                break;
            }
        }
        Ok(())
    }

    /// Whether the scene asks for frames at all.
    pub fn wants_any(&self) -> bool {
        self.fields.any()
    }

    /// Whether the frames need the Eulerian force (compute nothing nobody asked for).
    pub fn wants_force(&self) -> bool {
        self.fields.wants("force")
    }

    /// Writes the next field frame at time `t`.
    pub fn write_fields(&mut self, t: f64, grid: &Grid, fluid: &FluidView) -> std::io::Result<()> {
        if self.field_series.is_empty() {
            let dir = self.folder.fields_dir();
            std::fs::create_dir_all(&dir).map_err(naming(&dir))?;
        }
        let name = RunFolder::field_frame(self.field_series.len());
        let arrays = selected_fields(grid, fluid, &self.fields);
        let path = self.folder.root().join(&name);
        write_rectilinear(&path, grid, arrays, t).map_err(naming(&path))?;
        self.field_series.push(t, &name)
    }

    /// Writes the next wall frame at time `t`, with `extra` point scalars spanning all curves
    /// (e.g. the wall shear stress).
    pub fn write_walls(
        &mut self,
        t: f64,
        ib: &IbSystem,
        extra: &[(&str, Vec<f64>)],
    ) -> std::io::Result<()> {
        if self.wall_series.is_empty() {
            let dir = self.folder.walls_dir();
            std::fs::create_dir_all(&dir).map_err(naming(&dir))?;
        }
        let name = RunFolder::wall_frame(self.wall_series.len());
        let scalars: Vec<(&str, &[f64])> = extra.iter().map(|(n, v)| (*n, v.as_slice())).collect();
        let densities: Vec<(&str, Vec<[f64; 2]>)> = FORCE_ARRAYS
            .iter()
            .filter(|(array, _)| self.fields.wants(array))
            .map(|(array, force)| (*array, force_density(ib, force)))
            .collect();
        let vectors: Vec<(&str, &[[f64; 2]])> =
            densities.iter().map(|(n, v)| (*n, v.as_slice())).collect();
        let extra = PointArrays {
            scalars: &scalars,
            vectors: &vectors,
        };
        let path = self.folder.root().join(&name);
        write_curves_at(&path, &curve_data(ib), &extra, Some(t)).map_err(naming(&path))?;
        self.wall_series.push(t, &name)
    }
}
