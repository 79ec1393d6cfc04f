//! The open vessel (`[vessel] layout = "open"`, docs/boundaries.md), all in one place: which
//! boundary faces are inlet, outlets and open exterior ([`faces`]), the scene resolved into
//! its inlet waveform and outlet models ([`resolve`]), and its run-time driver ([`driver`]).
//! The inlet's faces are the crate's one inlet (`boundary::inlet`, face-averaged), and the
//! outlet models (pressure, traction, resistance, RCR Windkessel, backflow stabilisation) live
//! in `boundary/` too, shared with any scene that uses them; the scene keys are in
//! `scene/open.rs`, with every other scene key.

pub mod driver;
pub mod faces;
pub mod resolve;

pub use driver::OpenDriver;
pub use resolve::{resolve, OpenBoundary, ResolvedOutlet};

use crate::boundary::{InletFaces, Waveform};
use crate::grid::{Grid, Side};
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
    /// Backflow β of each face of the outlet side, then of the inlet side (0: no
    /// stabilisation there).
    pub backflow: [(Side, Vec<f64>); 2],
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
    ) -> Result<Self, crate::boundary::ParameterError> {
        let faces = &boundary.faces;
        let (along0, h_in, _) = faces::side_axis(g, faces.inlet_side);
        let inlet = InletFaces::averaged(
            boundary.inlet.profile.into(),
            &boundary.inlet_waveform,
            faces.inlet.clone(),
            along0,
            h_in,
            boundary.faces.inlet_lumen,
            fluid.density,
            fluid.viscosity,
            boundary.inlet.harmonics,
        )?;
        let (out_side, in_side) = (faces.outlet_side, faces.inlet_side);
        let mut beta_out = vec![0.0; faces::side_axis(g, out_side).2];
        let mut beta_in = vec![0.0; faces::side_axis(g, in_side).2];
        for o in &boundary.outlets {
            beta_out[o.faces.clone()].fill(o.backflow.unwrap_or(0.0));
        }
        let b_ext = boundary.exterior_backflow.unwrap_or(0.0);
        for (betas, ranges) in [
            (&mut beta_out, &faces.exterior_outlet),
            (&mut beta_in, &faces.exterior_inlet),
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
            backflow: [(out_side, beta_out), (in_side, beta_in)],
            wall_index: [n_free, n_free + 1],
        })
    }
}
