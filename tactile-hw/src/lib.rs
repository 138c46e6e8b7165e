#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod error;

pub mod barrett;
pub mod dsa;
pub mod dsacon;
pub mod fault;
pub mod frh4;
pub mod health;
pub mod household;
pub mod sdh2;
pub mod strain_gripper;
pub mod takktile;
pub mod transport;
pub mod weiss_wts;
pub mod wrt102;

pub use error::{HwError, Result};

use serde::Deserialize;
use tactile_core::{Error, Registry};

/// Parameters every simulated device of the registry accepts.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct SimParams {
    /// Seed of the simulator's noise and placement.
    seed: u64,
}

fn sim_params(name: &str, v: &serde_json::Value) -> tactile_core::Result<SimParams> {
    serde_json::from_value(v.clone()).map_err(|source| Error::Config {
        kind: "device".into(),
        name: name.into(),
        source,
    })
}

/// Parameters of the paper-5 carrier in the registry: the seed, and optionally an object of
/// paper 5 placed at the workspace centre.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct WtsSimParams {
    /// Seed of the cell noise.
    seed: u64,
    /// Name of a paper-5 object to place (`weiss_wts::ObjectKind::name`).
    object: Option<String>,
}

/// Register the simulated devices of this crate (`{"seed": N}` parameters; real transports
/// are opened with their own constructors, since they need a port).
///
/// ```
/// let mut reg = tactile_core::Registry::new();
/// tactile_hw::register(&mut reg).unwrap();
/// let g = reg.grippers.build(&tactile_core::PluginConfig::named("strain_gripper_sim")).unwrap();
/// assert_eq!(g.pads().len(), 1);
/// assert!(reg.sensors.contains("takktile_fingertip_sim"));
/// let b = reg.grippers.build(&tactile_core::PluginConfig::named("barrett_sim")).unwrap();
/// assert_eq!((b.joints().len(), b.pads().len()), (8, 4));
/// ```
///
/// # Errors
/// [`Error::DuplicatePlugin`] when a name is taken.
pub fn register(reg: &mut Registry) -> tactile_core::Result<()> {
    reg.grippers.register(
        "strain_gripper_sim",
        "paper 1: 3D-printed gripper, 4 strain gauges in a Wheatstone bridge, INA128P, 10-bit ADC (simulated)",
        |v| {
            let p = sim_params("strain_gripper_sim", v)?;
            let g = strain_gripper::StrainGaugeGripperSim::new(strain_gripper::StrainGripperConfig::default(), p.seed)
                .map_err(Error::from)?;
            Ok(Box::new(g))
        },
    )?;
    reg.grippers.register(
        "r12_takktile_sim",
        "paper 4: ST Robotics R-12 arm raster-scanning with a TakkTile 2x3 fingertip (simulated)",
        |v| {
            let p = sim_params("r12_takktile_sim", v)?;
            let g = takktile::R12Scanner::new(
                takktile::TakkTileSpec::paper_units(),
                takktile::TapConfig::default(),
                p.seed,
            )?;
            Ok(Box::new(g))
        },
    )?;
    reg.sensors.register(
        "takktile_fingertip_sim",
        "paper 4: TakkTile 2x3 MPL115A2 barometric taxels under rubber (simulated)",
        |v| {
            let p = sim_params("takktile_fingertip_sim", v)?;
            let s =
                takktile::TakkTileFingertip::new(takktile::TakkTileSpec::paper_units(), p.seed)?;
            Ok(Box::new(s))
        },
    )?;
    reg.grippers.register(
        "omni_wts_sim",
        "paper 5: PHANTOM Omni touching with a Weiss WTS 0614-34 14x6 resistive array under foam (simulated; {\"seed\", \"object\"})",
        |v| {
            let p: WtsSimParams =
                serde_json::from_value(v.clone()).map_err(|source| Error::Config {
                    kind: "device".into(),
                    name: "omni_wts_sim".into(),
                    source,
                })?;
            let mut g = weiss_wts::OmniWtsSim::new(
                weiss_wts::WtsSpec::default(),
                weiss_wts::OmniSpec::default(),
                p.seed,
            )?;
            if let Some(name) = p.object {
                let kind = weiss_wts::ObjectKind::from_name(&name)?;
                g.place(Some(weiss_wts::PlacedObject {
                    object: std::sync::Arc::new(weiss_wts::SimObject::paper(kind)?),
                    centre_mm: [0.0, 0.0],
                    yaw_rad: 0.0,
                }));
            }
            Ok(Box::new(g))
        },
    )?;
    reg.grippers.register(
        "wrt102_sim",
        "paper 2: WRT102 parallel gripper, Schunk PG-70 with two Weiss DSA 9205 14x7 pads (simulated; present an object with HandSim)",
        |v| {
            let p = sim_params("wrt102_sim", v)?;
            Ok(Box::new(wrt102::Wrt102Sim::new(
                wrt102::Wrt102Config::default(),
                p.seed,
            )?))
        },
    )?;
    reg.grippers.register(
        "sdh2_sim",
        "paper 2: Schunk Dexterous Hand 2, 7 joints, 6 DSA pads 14x6 / 13x6 (simulated)",
        |v| {
            let p = sim_params("sdh2_sim", v)?;
            Ok(Box::new(sdh2::Sdh2Sim::new(
                sdh2::Sdh2Spec::default(),
                p.seed,
            )?))
        },
    )?;
    reg.grippers.register(
        "frh4_sim",
        "paper 2: ARMAR-IIIb FRH-4 pneumatic hand, 11 joints, 3 palm 4x6 + 3 fingertip 4x7 DSA pads (simulated)",
        |v| {
            let p = sim_params("frh4_sim", v)?;
            Ok(Box::new(frh4::Frh4Sim::new(frh4::Frh4Spec::default(), p.seed)?))
        },
    )?;
    reg.grippers.register(
        "barrett_sim",
        "paper 3: Barrett Hand BH8-282, 8 joints, 4 x 24-cell capacitive pads, 3 fingertip torques, squeeze primitives (simulated; place a foam or object with BarrettSim::place)",
        |v| {
            let p = sim_params("barrett_sim", v)?;
            Ok(Box::new(barrett::BarrettSim::new(
                barrett::BarrettSpec::default(),
                p.seed,
            )?))
        },
    )?;
    reg.sensors.register(
        "wts0614_sim",
        "paper 5: Weiss WTS 0614-34, 14x6 resistive cells at 3.4 mm under rubber foam, 12-bit (simulated)",
        |v| {
            let p = sim_params("wts0614_sim", v)?;
            let s = weiss_wts::WtsSensor::new(weiss_wts::WtsSpec::default(), p.seed)?;
            Ok(Box::new(s))
        },
    )?;
    Ok(())
}
