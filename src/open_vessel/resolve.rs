//! Scene → the open vessel's boundary: the face kinds of the sides its ends meet (upstream
//! north and downstream south for the built-in vessel, any two sides for a centerline), the inlet waveform, and each outlet's model with its parameters resolved
//! (Windkessel fitted if asked) and its state initialised (docs/boundaries.md).

use super::faces::{open_faces, side_axis, OpenFaces};
use crate::boundary::waveform::Quantity;
use crate::boundary::{fit_to_waveform, OutletModel, ResistanceOutlet, Waveform, Windkessel};
use crate::grid::{BoundaryConditions, FaceBc, Grid, Side, SideBc};
use crate::ib::stability::DtLimit;
use crate::scene::{OpenInletSpec, OutletKind, OutletModelSpec, Scene, SideSpec};
use crate::units::mmhg_to_dyn;
use crate::vessel::VesselLayout;
use std::ops::Range;

/// Harmonics used to initialise a Windkessel on its periodic solution.
const INIT_HARMONICS: usize = 40;

/// One outlet, ready to run.
#[derive(Clone, Debug)]
pub struct ResolvedOutlet {
    pub name: String,
    pub kind: OutletKind,
    /// Faces of the outlet side (`OpenFaces::outlet_side`).
    pub faces: Range<usize>,
    /// The pressure law, initialised at t = 0.
    pub model: OutletModel,
    /// p̃(t) in dyn/cm², when the outlet has a target.
    pub target: Option<Waveform>,
    pub backflow: Option<f64>,
    /// One line for `check`.
    pub detail: String,
    /// Explicit-coupling limit of a resistive outlet.
    pub limit: Option<DtLimit>,
}

/// Everything the open-vessel driver needs at run time.
#[derive(Clone, Debug)]
pub struct OpenBoundary {
    pub faces: OpenFaces,
    pub inlet: OpenInletSpec,
    /// Centre velocity at the inlet (cm/s, positive downstream), scaled.
    pub inlet_waveform: Waveform,
    pub outlets: Vec<ResolvedOutlet>,
    pub exterior_backflow: Option<f64>,
}

impl OpenBoundary {
    /// The inflow Q(t) = (4/3) R_up v_c(t) [cm²/s] of the parabolic (and Womersley) inlet.
    pub fn inflow_waveform(&self) -> Waveform {
        self.inlet_waveform
            .scaled(4.0 / 3.0 * self.faces.inlet_lumen[1])
    }

    /// Sets the face kinds of the sides the open vessel owns: the inlet's and the outlets'
    /// sides, and south and north (no-slip) where no end meets them. West and east keep the
    /// scene's conditions unless an end meets them.
    pub fn apply_sides(&self, grid: &Grid, bc: &mut BoundaryConditions) {
        let open = FaceBc::Pressure { traction: true };
        let f = &self.faces;
        let wall = |side: Side| SideBc::uniform(FaceBc::Velocity, side_axis(grid, side).2);
        let mut inlet = wall(f.inlet_side);
        let mut outlet = wall(f.outlet_side);
        for r in &f.exterior_inlet {
            inlet.kinds[r.clone()].fill(open);
        }
        for r in &f.exterior_outlet {
            outlet.kinds[r.clone()].fill(open);
        }
        for o in &self.outlets {
            outlet.kinds[o.faces.clone()].fill(FaceBc::Pressure {
                traction: o.model.is_traction(),
            });
        }
        for side in [Side::South, Side::North] {
            if side != f.inlet_side && side != f.outlet_side {
                *bc.side_mut(side) = wall(side);
            }
        }
        *bc.side_mut(f.inlet_side) = inlet;
        *bc.side_mut(f.outlet_side) = outlet;
    }
}

/// An end on the west or east side needs the scene's other x side not periodic (the pair would
/// no longer wrap); `(key, message)` naming it.
fn check_x_sides(scene: &Scene, faces: &OpenFaces) -> Result<(), (String, String)> {
    for end in [faces.inlet_side, faces.outlet_side] {
        if !end.normal_is_x() {
            continue;
        }
        let b = &scene.boundary;
        for (name, spec) in [("west", &b.west), ("east", &b.east)] {
            if matches!(spec, SideSpec::Periodic {}) {
                return Err((
                    format!("boundary.{name}"),
                    format!(
                        "is periodic, but the vessel's end meets the {} side, which the open layout takes: set [boundary.west] and [boundary.east] to kind = \"wall\"",
                        end.name()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Length ℓ of the fluid column an outlet on `side` accelerates, for its explicit-coupling
/// limit 2ρℓ/(R w): the domain's extent along the side's normal (y for south and north, x for
/// west and east).
fn column_length(spec: &crate::vessel::VesselSpec, side: Side) -> f64 {
    if side.normal_is_x() {
        2.0 * spec.domain_half_width
    } else {
        spec.domain_length
    }
}

/// `Ok(None)` unless the scene is an open vessel; errors are `(scene key, message)`.
pub fn resolve(
    scene: &Scene,
    grid: &Grid,
    origin: &str,
) -> Result<Option<OpenBoundary>, (String, String)> {
    let Some(spec) = scene
        .vessel
        .as_ref()
        .filter(|v| v.layout == VesselLayout::Open)
    else {
        return Ok(None);
    };
    let inlet = scene.inlet.clone().ok_or_else(|| {
        (
            "inlet".to_string(),
            "an open vessel needs [inlet]".to_string(),
        )
    })?;
    let exterior = scene.exterior.clone().unwrap_or_default();
    let ranges: Vec<Option<(f64, f64)>> = scene.outlets.iter().map(|o| o.from.zip(o.to)).collect();
    let kernel = scene.ib.clone().unwrap_or_default().kernel.kernel();
    let reach_cells = 0.5 * kernel.support() as f64;
    let faces = open_faces(spec, grid, &ranges, exterior.gap_cells, reach_cells)?;
    check_x_sides(scene, &faces)?;
    let inlet_waveform = load_waveform(
        origin,
        "inlet.waveform".into(),
        (&inlet.waveform, Quantity::Velocity),
        inlet.velocity_scale,
    )?;
    let site = OutletSite {
        origin,
        inflow: inlet_waveform.scaled(4.0 / 3.0 * faces.inlet_lumen[1]),
        rho: scene.fluid.density,
        column: column_length(spec, faces.outlet_side),
        outlet_h: side_axis(grid, faces.outlet_side).1,
    };
    let outlets = scene
        .outlets
        .iter()
        .zip(&faces.outlets)
        .enumerate()
        .map(|(k, (o, range))| resolve_outlet(&site, k, o, range))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Some(OpenBoundary {
        faces,
        inlet,
        inlet_waveform,
        outlets,
        exterior_backflow: exterior.backflow,
    }))
}

/// A waveform file (relative to the scene's `origin`) read as a quantity, scaled; an error
/// names `key`.
fn load_waveform(
    origin: &str,
    key: String,
    (name, quantity): (&str, Quantity),
    factor: f64,
) -> Result<Waveform, (String, String)> {
    crate::waveforms::load(name, origin, quantity)
        .map(|w| w.scaled(factor))
        .map_err(|e| (key, e))
}

/// What every outlet of a scene shares: where its files are, the inflow it carries, and the
/// fluid column and face width its explicit-coupling limit depends on.
struct OutletSite<'a> {
    origin: &'a str,
    /// Q(t) = (4/3) R_up v_c(t), cm²/s.
    inflow: Waveform,
    rho: f64,
    /// Length of the fluid column between inlet and outlet (cm).
    column: f64,
    /// Face width along the outlet side (cm).
    outlet_h: f64,
}

/// The model, target and `check` line of `outlets.<k>` on the faces `range`.
fn resolve_outlet(
    site: &OutletSite,
    k: usize,
    o: &OutletModelSpec,
    range: &Range<usize>,
) -> Result<ResolvedOutlet, (String, String)> {
    let key = |f: &str| format!("outlets.{k}.{f}");
    let target = match o.target() {
        Some((w, scale)) => Some(load_waveform(
            site.origin,
            key("pressure_waveform"),
            (&w, Quantity::Pressure),
            scale * crate::units::DYN_PER_CM2_PER_MMHG,
        )?),
        None => None,
    };
    let width = range.len() as f64 * site.outlet_h;
    // Explicit coupling of a resistance R: dt < 2ρℓ/(R w) (module docs of boundary::outlet).
    let limit = |r: f64, what: &str| {
        (r > 0.0).then(|| DtLimit {
            dt: 2.0 * site.rho * site.column / (r * width),
            reason: format!(
                "explicit {what} coupling 2ρℓ/(R w), ℓ = {} cm, w = {width} cm",
                site.column
            ),
        })
    };
    let p_ref = mmhg_to_dyn(o.p_ref_mmhg);
    let need_target = || {
        target.clone().ok_or_else(|| {
            (
                key("pressure_waveform"),
                "this outlet needs a pressure waveform".to_string(),
            )
        })
    };
    let (model, detail, limit) = match o.kind {
        OutletKind::Pressure => (
            OutletModel::Pressure(need_target()?),
            "p = p̃(t)".to_string(),
            None,
        ),
        OutletKind::Traction => (
            OutletModel::Traction(need_target()?),
            "p − μ∂u_n/∂n = p̃(t), time-centred".to_string(),
            None,
        ),
        OutletKind::Resistance => {
            let r = o.resistance.unwrap_or(0.0);
            let law =
                ResistanceOutlet::new(r, p_ref).map_err(|e| (key("resistance"), e.to_string()))?;
            (
                OutletModel::Resistance {
                    law,
                    q: site.inflow.value(0.0),
                },
                format!("p = p_ref + R Q, R = {r:.4e} dyn·s/cm⁴"),
                limit(r, "resistance"),
            )
        }
        OutletKind::Windkessel => {
            let target = if o.fit { Some(need_target()?) } else { None };
            let (wk, r_p, detail) = windkessel(o, target.as_ref(), &site.inflow, p_ref, &key)?;
            (
                OutletModel::Windkessel(wk),
                detail,
                limit(r_p, "Windkessel (R_p)"),
            )
        }
    };
    let detail = match o.backflow {
        Some(b) => format!("{detail}, backflow β = {b}"),
        None => detail,
    };
    Ok(ResolvedOutlet {
        name: o.name.clone(),
        kind: o.kind,
        faces: range.clone(),
        model,
        target,
        backflow: o.backflow,
        detail,
        limit,
    })
}

/// A Windkessel outlet's RCR law, fitted to `target` (given with `fit = true`) or as given,
/// started on its periodic solution for `inflow`; with its R_p (for the coupling limit) and its
/// `check` line.
fn windkessel(
    o: &OutletModelSpec,
    target: Option<&Waveform>,
    inflow: &Waveform,
    p_ref: f64,
    key: &dyn Fn(&str) -> String,
) -> Result<(Windkessel, f64, String), (String, String)> {
    let (r_p, c, r_d, how) = match target {
        Some(target) => {
            let fit =
                fit_to_waveform(target, inflow, p_ref).map_err(|e| (key("fit"), e.to_string()))?;
            (
                fit.r_p,
                fit.c,
                fit.r_d,
                format!(
                    "fitted to the target: {:.1}/{:.1} mmHg",
                    crate::units::dyn_to_mmhg(fit.systolic),
                    crate::units::dyn_to_mmhg(fit.diastolic)
                ),
            )
        }
        None => (
            o.r_proximal.unwrap_or(0.0),
            o.compliance.unwrap_or(0.0),
            o.r_distal.unwrap_or(0.0),
            "given".to_string(),
        ),
    };
    let mut wk = Windkessel::new(r_p, c, r_d, p_ref).map_err(|e| (key("kind"), e.to_string()))?;
    // Start on the periodic solution for the inflow (the outlet carries it up to the ≈ 5% the
    // artery stores): no start-up transient to wait out.
    wk.initialise_periodic(inflow, 0.0, INIT_HARMONICS);
    let detail =
        format!("RCR R_p = {r_p:.4e}, C = {c:.4e}, R_d = {r_d:.4e} ({how}), initialised periodic");
    Ok((wk, r_p, detail))
}
