//! Measurements of a running simulation: probes on the Eulerian fields, geometry of the
//! immersed walls, wall shear stress, and the cycle statistics that go into `summary.json`.

pub mod cycle;
pub mod probes;
pub mod vessel;
pub mod wss;
pub mod wss_cycle;
