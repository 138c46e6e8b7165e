//! Paper 1's strain-gauge gripper: hardware spec, physics simulator, acquisition
//! procedure, and the serial client for the real Arduino.
//!
//! Paper: *Object recognition using tactile sensing in a robotic gripper* (§3.2, §3.3,
//! §4.1, §4.2, Table 1).
//!
//! # Device chain
//!
//! KHP-11m10 stepper (5 V, 1.8°) driven through a ULN2803APG by an Arduino Uno → pinion and
//! two racks → two PLA fingers (cantilevers) each with a 120 Ω foil gauge near the root →
//! low- and high-density PU foam pads → object. The gauges R1, R2 (opposite fingers) and
//! R3, R4 (static body) form a Wheatstone bridge excited at 5 V → INA128P (G = 1 + 50 kΩ/R_G)
//! → the Uno's 10-bit ADC. Every number, its source and the formulas are in [`spec`]
//! and [`physics`]; the objects in [`objects`].
//!
//! # Acquisition (§3.2–3.3)
//!
//! Open, the operator turns the object to the requested rotation, take 8 no-load readings
//! (baseline = their maximum), close one micro-step at a time until a reading is ≥ 1 count
//! above the baseline — that reading is level 1 — then close one full step (8 micro-steps)
//! and read, nine times: ten levels `f_1 … f_10`. Four rotations (0°/180°, 45°/225°,
//! 90°/270°, 135°/315°; random non-coinciding angles for irregular objects) give the
//! 4 × 10 `F_ct` of equation (1). The procedure ([`acquisition::palpate`]) is written once
//! over [`StrainDevice`] and shared by the simulator and the serial client.
//!
//! # Frame contract (the interface to the descriptor)
//!
//! - `execute(&Action { primitive: "palpate", configuration: vec![rotation_rad], speed })`
//!   returns a [`tactile_core::Recording`] whose `frames` are **exactly the `levels` (10)
//!   recorded pressure levels**, in order (no baseline or search samples).
//! - `frames[j].pads[0] == PadReading { pad: "bridge", unit: Unit::Volts, values: vec![v] }`,
//!   `v = counts · 5 / 1024` V, on the 10-bit grid, in `0 ..= 1023 · 5/1024`.
//! - `frames[j].joint_positions == vec![finger_travel_m, rotation_rad]`: the *commanded*
//!   travel of each finger from fully open, metres (open loop: micro-steps × 23.56 µm; what
//!   the Arduino knows, slipped steps included), and the requested rotation (not the
//!   operator's actual, jittered one). `joint_torques` is empty.
//! - `frames[j].time_s`: seconds since the start of the action, from the step rate
//!   (`speed` = micro-steps per second; moves take `microsteps / speed`, readings no time).
//! - `"palpate_rotations"` with `configuration` = the rotations (the paper's four) returns
//!   one recording of `rotations × 10` frames, rotation-major: frames `10 i .. 10 i + 10`
//!   are rotation `i`; time keeps running across rotations.
//! - `Recording.object` is the placed object (simulator) or `None` (serial);
//!   `Recording.trial` counts the actions executed since the object was placed.
//!
//! # Calibration (the only part chosen to match the paper's numbers)
//!
//! Table 1 is one measurement of an apple, 0.005 V … 3.740 V (10th-level mean 3.617 V).
//! The paper does not give R_G. With every other part fixed from datasheets and plausible
//! design choices (see [`spec`]), R_G was chosen as the E96 resistor for which the
//! *nominal* apple, noise-free, at 0°, reaches Table 1's 10th-level mean: the bridge then
//! gives 2.26 mV, so G ≈ 1611 and R_G = 50 kΩ / (G − 1) = 31.05 Ω → E96 **30.9 Ω**
//! (G = 1619). At this gain stiff objects (the soda can) reach the amplifier's 4.1 V swing
//! limit within the ten levels, and the ideal noise-free simulated curves are convex
//! (foam densification, growing contact area) where Table 1's is rather concave: a known
//! difference of the model (creep, slip and the operator's hand are not modelled beyond
//! the documented jitter). The test `calibration_apple_lands_in_table_1_range` checks that simulated
//! apples stay within loose bounds of Table 1's range. Nothing was tuned to any
//! classification result.
//!
//! # Real device
//!
//! [`serial`] implements the same primitives over the line protocol of
//! [`crate::transport`]; [`serial::StrainGripperEmulator`] serves the protocol from the
//! simulator for tests.

pub mod acquisition;
pub mod objects;
pub mod physics;
pub mod serial;
mod sim;
pub mod spec;

pub use acquisition::{
    PALPATE, PALPATE_ROTATIONS, Palpation, Progress, RotationOutcome, StrainDevice, palpate,
    palpate_into,
};
pub use objects::{
    ContactLaw, PAPER1_CLASSES, Shape, SimObject, nominal_object, palpation_angles, paper1_catalog,
};
pub use sim::{StrainGaugeGripperSim, StrainGripperPhysics, acquire_dataset};
pub use spec::{
    AcquisitionConfig, AdcSpec, AmplifierSpec, BRIDGE_PAD, CALIBRATED_GAIN_RESISTOR_OHM,
    FingerSpec, FoamLayer, GaugeSpec, MotorSpec, PadStackSpec, PlacementSpec, StrainGripperConfig,
    TransmissionSpec,
};
