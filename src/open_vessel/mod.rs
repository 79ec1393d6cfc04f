//! The open vessel (`[vessel] layout = "open"`, docs/boundaries.md), all in one place: which
//! boundary faces are inlet, outlets and open exterior ([`faces`]), the scene resolved into
//! its inlet waveform and outlet models ([`resolve`]), the inlet's face profile ([`inlet`]),
//! and its run-time driver ([`driver`]). The outlet models themselves (pressure, traction,
//! resistance, RCR Windkessel, backflow stabilisation) live in `boundary/`, shared with any
//! scene that uses them; the scene keys in `scene/open.rs`, with every other scene key.

pub mod driver;
pub mod faces;
pub mod inlet;
pub mod resolve;

pub use driver::OpenDriver;
pub use inlet::InletFaces;
pub use resolve::{resolve, OpenBoundary, ResolvedOutlet};

use crate::boundary::Waveform;
use crate::grid::Grid;
use crate::scene::FluidSpec;
use crate::vessel::Vessel;

/// The open vessel resolved once: its boundary, its inlet faces, the vessel geometry.
#[derive(Clone, Debug)]
pub struct OpenVessel {
    pub boundary: OpenBoundary,
    pub inlet: InletFaces,
    pub vessel: Vessel,
    pub density: f64,
    pub viscosity: f64,
    /// Target transmural pressure (the first outlet's), for the `p_target` column.
    pub pressure: Option<Waveform>,
    /// Backflow β of each face of the south and north sides (0: no stabilisation there).
    pub beta_south: Vec<f64>,
    pub beta_north: Vec<f64>,
    /// Index of the left and right wall curves among the IB structures.
    pub wall_index: [usize; 2],
}

impl OpenVessel {
    /// `n_free`: the free structures listed before the vessel's two walls.
    pub fn new(
        boundary: OpenBoundary,
        vessel: Vessel,
        g: &Grid,
        fluid: &FluidSpec,
        n_free: usize,
        pressure: Option<Waveform>,
    ) -> Result<Self, String> {
        let inlet = InletFaces::new(
            boundary.inlet.profile,
            &boundary.inlet_waveform,
            boundary.faces.inlet.clone(),
            g.x0,
            g.hx,
            boundary.faces.inlet_lumen,
            fluid.density,
            fluid.viscosity,
            boundary.inlet.harmonics,
        )?;
        let (mut beta_south, mut beta_north) = (vec![0.0; g.nx], vec![0.0; g.nx]);
        for o in &boundary.outlets {
            beta_south[o.faces.clone()].fill(o.backflow.unwrap_or(0.0));
        }
        let b_ext = boundary.exterior_backflow.unwrap_or(0.0);
        for (betas, ranges) in [
            (&mut beta_south, &boundary.faces.exterior_south),
            (&mut beta_north, &boundary.faces.exterior_north),
        ] {
            for r in ranges {
                betas[r.clone()].fill(b_ext);
            }
        }
        Ok(OpenVessel {
            boundary,
            inlet,
            vessel,
            density: fluid.density,
            viscosity: fluid.viscosity,
            pressure,
            beta_south,
            beta_north,
            wall_index: [n_free, n_free + 1],
        })
    }
}
