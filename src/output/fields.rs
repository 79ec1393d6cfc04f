//! Cell-centred views of the MAC fields for output: velocity averaged from the faces,
//! pressure, vorticity averaged from the cell corners, the discrete divergence and the
//! Eulerian force density. Only the arrays asked for are computed.

use super::vtk::CellArray;
use crate::grid::{Grid, StaggeredVelocity};
use crate::scene::FieldsSpec;
use ndarray::Array2;

/// The fluid state a frame is drawn from. `u`, `v` must have their ghosts filled.
pub struct FluidView<'a> {
    pub u: &'a Array2<f64>,
    pub v: &'a Array2<f64>,
    pub p: &'a Array2<f64>,
    /// Force densities acting on the fluid (dyn/cm³, face-staggered like the velocity), summed
    /// into `force`: e.g. the spread immersed-boundary force and the driving force.
    pub forces: &'a [&'a StaggeredVelocity],
}

/// Velocity (3 components, z = 0), pressure (dyn/cm² and mmHg) and vorticity (1/s) per cell:
/// the default arrays.
pub fn cell_fields(
    grid: &Grid,
    u: &Array2<f64>,
    v: &Array2<f64>,
    p: &Array2<f64>,
) -> Vec<CellArray> {
    let view = FluidView {
        u,
        v,
        p,
        forces: &[],
    };
    selected_fields(grid, &view, &FieldsSpec::All(true))
}

/// The cell arrays `fields` asks for, in the order of [`crate::scene::FIELD_NAMES`].
pub fn selected_fields(grid: &Grid, f: &FluidView, fields: &FieldsSpec) -> Vec<CellArray> {
    let (nx, ny) = (grid.nx, grid.ny);
    let cells = || (0..ny).flat_map(move |j| (0..nx).map(move |i| (i, j)));
    let (u, v, p) = (f.u, f.v, f.p);
    let mut out = Vec::new();
    let mut add = |name: &str, components: u32, values: Vec<f64>| {
        out.push(CellArray {
            name: name.into(),
            components,
            values,
        })
    };
    if fields.wants("velocity") {
        let vel = cells()
            .flat_map(|(i, j)| {
                let uc = 0.5 * (u[[j + 1, i + 1]] + u[[j + 1, i + 2]]);
                let vc = 0.5 * (v[[j + 1, i + 1]] + v[[j + 2, i + 1]]);
                [uc, vc, 0.0]
            })
            .collect();
        add("velocity", 3, vel);
    }
    if fields.wants("pressure") {
        add(
            "pressure",
            1,
            cells().map(|(i, j)| p[[j + 1, i + 1]]).collect(),
        );
    }
    if fields.wants("pressure_mmHg") {
        let mmhg = crate::units::DYN_PER_CM2_PER_MMHG;
        add(
            "pressure_mmHg",
            1,
            cells().map(|(i, j)| p[[j + 1, i + 1]] / mmhg).collect(),
        );
    }
    if fields.wants("vorticity") {
        // ω = ∂v/∂x − ∂u/∂y lives at the cell corners; corner (i, j) lies between cells
        // (i−1, j−1) and (i, j). Average the four corners of each cell.
        let corner = |i: usize, j: usize| -> f64 {
            (v[[j + 1, i + 1]] - v[[j + 1, i]]) / grid.hx
                - (u[[j + 1, i + 1]] - u[[j, i + 1]]) / grid.hy
        };
        let vort = cells()
            .map(|(i, j)| {
                0.25 * (corner(i, j) + corner(i + 1, j) + corner(i, j + 1) + corner(i + 1, j + 1))
            })
            .collect();
        add("vorticity", 1, vort);
    }
    if fields.wants("divergence") {
        // The projection's own discrete divergence (east − west, north − south faces).
        let div = cells()
            .map(|(i, j)| {
                (u[[j + 1, i + 2]] - u[[j + 1, i + 1]]) / grid.hx
                    + (v[[j + 2, i + 1]] - v[[j + 1, i + 1]]) / grid.hy
            })
            .collect();
        add("divergence", 1, div);
    }
    if fields.wants("force") {
        let force = cells()
            .flat_map(|(i, j)| {
                let (mut fx, mut fy) = (0.0, 0.0);
                for s in f.forces {
                    fx += 0.5 * (s.u[[j + 1, i + 1]] + s.u[[j + 1, i + 2]]);
                    fy += 0.5 * (s.v[[j + 1, i + 1]] + s.v[[j + 2, i + 1]]);
                }
                [fx, fy, 0.0]
            })
            .collect();
        add("force", 3, force);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_named_arrays_and_the_divergence_is_the_projections() {
        let grid = Grid::new([0.0, 1.0], [0.0, 0.75], [4, 3], [false, false]);
        let mut vel = StaggeredVelocity::zeros(&grid);
        // u = x on the faces: ∂u/∂x = 1 in every cell.
        for ((_, i), val) in vel.u.indexed_iter_mut() {
            *val = (i as f64 - 1.0) * grid.hx;
        }
        let p = Array2::zeros((grid.ny + 2, grid.nx + 2));
        let mut force = StaggeredVelocity::zeros(&grid);
        force.v.fill(2.0);
        let view = FluidView {
            u: &vel.u,
            v: &vel.v,
            p: &p,
            forces: &[&force, &force],
        };
        let spec = FieldsSpec::Named(vec!["divergence".into(), "force".into()]);
        let arrays = selected_fields(&grid, &view, &spec);
        let names: Vec<&str> = arrays.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(names, ["divergence", "force"]);
        assert!(arrays[0].values.iter().all(|d| (d - 1.0).abs() < 1e-12));
        assert_eq!(arrays[1].values.len(), 3 * 12);
        assert!(arrays[1].values.chunks(3).all(|c| c == [0.0, 4.0, 0.0]));
        let default = selected_fields(&grid, &view, &FieldsSpec::All(true));
        assert_eq!(default.len(), 4);
    }
}
