//! Hardware parameters of paper 1's gripper, each with its source.
//!
//! The values of [`StrainGripperConfig::default`] come from the paper (P), a datasheet (D),
//! typical material data (M), or are a documented design choice (C) where the paper leaves
//! the part open. The single calibrated value (K) is the INA128 gain resistor, see the
//! module docs of [`crate::strain_gripper`].

use serde::{Deserialize, Serialize};
use tactile_core::{Error, JointSpec, JointUnit, PadSpec, SensorSpec, Taxel, TaxelLayout, Unit};

use crate::Result;

/// Stepper motor and drive.
///
/// KHP-11m10 (OKI), 5 V, 1.8° per full step (P). The driver is a Toshiba ULN2803APG (P):
/// eight darlington *sinks* that can only switch the four coil halves of a unipolar motor on
/// or off. A ULN2803 therefore cannot regulate coil current; "micro-steps" here mean what an
/// Arduino can do with it: PWM the darlington inputs so the *average* coil voltages follow a
/// sine/cosine table (voltage-mode PWM micro-stepping). The resulting rotor positions are
/// only nominally uniform; the model uses the nominal positions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MotorSpec {
    /// Full-step angle, degrees (P: 1.8°).
    pub full_step_deg: f64,
    /// Micro-steps per full step (C: 8, PWM micro-stepping through the ULN2803).
    pub microsteps_per_full_step: u32,
    /// Holding torque, newton-metres (C: 0.07 N·m, typical of 5 V unipolar steppers of this
    /// frame size; no KHP-11m10 datasheet was available). Limits the grip force: beyond it
    /// the rotor pulls out and slips one electrical cycle.
    pub holding_torque_nm: f64,
    /// Rotor teeth (D: 50 for every 1.8° hybrid stepper: 360° / (4 × 1.8°)). The static
    /// torque–lag curve is `T = T_hold · sin(teeth · lag)`.
    pub rotor_teeth: u32,
}

/// Motor-to-finger transmission: a pinion between two racks, one per finger (C; the
/// usual parallel-gripper layout: both fingers move symmetrically, each by
/// `pinion_radius_m × motor angle`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransmissionSpec {
    /// Pitch radius of the pinion, metres (C: 6 mm → 23.6 µm of finger travel per
    /// 1/8 micro-step, 0.19 mm per full step).
    pub pinion_radius_m: f64,
    /// Gap between the two (undeformed) foam faces when fully open, metres (C: 110 mm; the
    /// paper's objects are < 10 cm, plus room for instance variation).
    pub opening_gap_m: f64,
}

/// One finger as a PLA cantilever clamped at its root; the gauge sits near the root.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FingerSpec {
    /// Young's modulus of printed PLA, pascals (M: 3.5 GPa; Ingeo 4043D datasheet 3.6 GPa,
    /// printed parts a little lower).
    pub youngs_modulus_pa: f64,
    /// Root to the centre of the pad, where the object force acts, metres (C: 60 mm).
    pub length_m: f64,
    /// Width of the cantilever, metres (C: 20 mm).
    pub width_m: f64,
    /// Thickness in the bending direction, metres (C: 4 mm).
    pub thickness_m: f64,
    /// Root to the centre of the gauge grid, metres (C: 10 mm; strain is linear along the
    /// 3.5 mm grid, so the grid average equals the value at its centre).
    pub gauge_position_m: f64,
}

/// The four foil strain gauges.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaugeSpec {
    /// Nominal resistance, ohms (P: 120 Ω).
    pub resistance_ohm: f64,
    /// Gauge factor (D: ≈ 2.0, typical for constantan foil gauges).
    pub gauge_factor: f64,
    /// Grid length, metres (P: 3.5 mm).
    pub grid_length_m: f64,
    /// Loading/unloading hysteresis as a fraction of the peak strain since the fingers last
    /// opened (C: 3 %, adhesive + PLA creep; foil alloys alone are far below).
    pub hysteresis_fraction: f64,
}

/// INA128P instrumentation amplifier on the Arduino's single 5 V supply.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AmplifierSpec {
    /// Gain resistor R_G, ohms; G = 1 + 50 kΩ / R_G (D). (K: calibrated, see module docs.)
    pub gain_resistor_ohm: f64,
    /// Supply and bridge excitation, volts (P: 5 V).
    pub supply_v: f64,
    /// Lowest output, volts. The datasheet guarantees (V−) + 0.8 V typ at R_L = 10 kΩ,
    /// but Table 1 shows 5 mV readings under the ADC's light load, so the model lets the
    /// output reach 0 V (P over D).
    pub output_low_v: f64,
    /// Output headroom below V+, volts (D: (V+) − 0.9 V typical swing).
    pub output_headroom_v: f64,
    /// Input voltage-noise density, V/√Hz (D: 8 nV/√Hz at 1 kHz, G = 1000).
    pub noise_density_v_per_sqrt_hz: f64,
    /// Gain–bandwidth used for the noise bandwidth, hertz (D: 200 kHz at G = 100, 20 kHz at
    /// G = 1000 → ≈ 2·10⁷ Hz / G).
    pub gain_bandwidth_hz: f64,
    /// Residual output offset after the bridge was balanced, volts (C: −20 mV: the paper's
    /// bridge is "in balance"; a small negative residue keeps the idle output at the low rail,
    /// i.e. 0 counts, which is what Table 1's 0.005 V contact readings suggest).
    pub output_offset_v: f64,
}

/// The Arduino Uno's ADC (ATmega328P).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AdcSpec {
    /// Resolution, bits (D: 10).
    pub bits: u32,
    /// Reference, volts (D: AVcc = 5 V). Conversion: `counts = floor(V · 2^bits / V_ref)`
    /// (ATmega328P datasheet, §24.7) and `V = counts · V_ref / 2^bits`: all 40 values of
    /// Table 1 lie on this 5/1024 V grid (none of them on a 5/1023 grid).
    pub reference_v: f64,
}

/// One polyurethane foam layer; stress–strain `σ = E ε / (1 − ε / ε_d)` (linear at small
/// strain, densifying towards `ε_d`), whose inverse `ε = σ ε_d / (E ε_d + σ)` is closed form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FoamLayer {
    /// Thickness, metres.
    pub thickness_m: f64,
    /// Compressive modulus, pascals.
    pub modulus_pa: f64,
    /// Densification strain (0..1).
    pub densification_strain: f64,
}

/// The pad on each finger: an elliptical foam stack, low density facing the object (P: low-
/// and high-density PU foam; thicknesses and moduli M/C).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PadStackSpec {
    /// Semi-axis of the pad in the squeeze plane (horizontal), metres (C: 10 mm).
    pub semi_axis_horizontal_m: f64,
    /// Semi-axis of the pad along the finger (vertical), metres (C: 15 mm).
    pub semi_axis_vertical_m: f64,
    /// Low-density layer (M: 25 kPa, ε_d 0.8; C: 6 mm).
    pub low_density: FoamLayer,
    /// High-density layer (M: 200 kPa, ε_d 0.6; C: 4 mm).
    pub high_density: FoamLayer,
}

/// Variation added by the human who places and turns the object (paper §3.3: "We manually
/// placed each object on the gripper") and mechanical noise (C, all).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlacementSpec {
    /// Std of the rotation actually set by the operator around the requested angle, radians
    /// (C: 3°).
    pub rotation_std_rad: f64,
    /// Std of the height of the contact point along each finger, metres (C: 2 mm); changes
    /// the lever arm at the gauge and the finger compliance.
    pub contact_height_std_m: f64,
    /// Std of the per-reading squeeze jitter (hand tremor, backlash), metres (C: 20 µm).
    pub squeeze_jitter_std_m: f64,
}

/// Settings of the acquisition procedure of §3.2–3.3.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AcquisitionConfig {
    /// Pressure levels recorded per palpation, the first being the contact reading (P: 10).
    pub levels: usize,
    /// Micro-steps between two levels (P: "the stepper motor made ten steps": one full step
    /// = `microsteps_per_full_step`).
    pub microsteps_per_level: u32,
    /// No-load readings taken before the search; their maximum is the baseline (C: 8).
    pub baseline_reads: usize,
    /// Contact = first reading at least this many counts above the baseline maximum
    /// (C: 1 count, one LSB; Table 1's first levels are 1 and 4 counts).
    pub contact_threshold_counts: u16,
    /// Default speed for [`StrainGripperConfig::sensor_spec`]'s frame rate, micro-steps per
    /// second (C: 200).
    pub default_speed_microsteps_per_s: f64,
    /// Largest accepted speed, micro-steps per second (C: 2000; above that a small stepper
    /// driven by a ULN2803 loses steps).
    pub max_speed_microsteps_per_s: f64,
}

/// Everything that defines the simulated (and real) gripper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrainGripperConfig {
    /// Stepper motor.
    pub motor: MotorSpec,
    /// Transmission and opening.
    pub transmission: TransmissionSpec,
    /// Finger cantilever.
    pub finger: FingerSpec,
    /// Strain gauges.
    pub gauge: GaugeSpec,
    /// Amplifier.
    pub amplifier: AmplifierSpec,
    /// ADC.
    pub adc: AdcSpec,
    /// Foam pads.
    pub pads: PadStackSpec,
    /// Operator and mechanical variation.
    pub placement: PlacementSpec,
    /// Acquisition procedure.
    pub acquisition: AcquisitionConfig,
}

/// R_G from the calibration against Table 1 (see the module docs): E96 value.
pub const CALIBRATED_GAIN_RESISTOR_OHM: f64 = 30.9;

impl Default for StrainGripperConfig {
    fn default() -> Self {
        Self {
            motor: MotorSpec {
                full_step_deg: 1.8,
                microsteps_per_full_step: 8,
                holding_torque_nm: 0.07,
                rotor_teeth: 50,
            },
            transmission: TransmissionSpec {
                pinion_radius_m: 0.006,
                opening_gap_m: 0.110,
            },
            finger: FingerSpec {
                youngs_modulus_pa: 3.5e9,
                length_m: 0.060,
                width_m: 0.020,
                thickness_m: 0.004,
                gauge_position_m: 0.010,
            },
            gauge: GaugeSpec {
                resistance_ohm: 120.0,
                gauge_factor: 2.0,
                grid_length_m: 0.0035,
                hysteresis_fraction: 0.03,
            },
            amplifier: AmplifierSpec {
                gain_resistor_ohm: CALIBRATED_GAIN_RESISTOR_OHM,
                supply_v: 5.0,
                output_low_v: 0.0,
                output_headroom_v: 0.9,
                noise_density_v_per_sqrt_hz: 8e-9,
                gain_bandwidth_hz: 2e7,
                output_offset_v: -0.02,
            },
            adc: AdcSpec {
                bits: 10,
                reference_v: 5.0,
            },
            pads: PadStackSpec {
                semi_axis_horizontal_m: 0.010,
                semi_axis_vertical_m: 0.015,
                low_density: FoamLayer {
                    thickness_m: 0.006,
                    modulus_pa: 25e3,
                    densification_strain: 0.8,
                },
                high_density: FoamLayer {
                    thickness_m: 0.004,
                    modulus_pa: 200e3,
                    densification_strain: 0.6,
                },
            },
            placement: PlacementSpec {
                rotation_std_rad: 3f64.to_radians(),
                contact_height_std_m: 0.002,
                squeeze_jitter_std_m: 20e-6,
            },
            acquisition: AcquisitionConfig {
                levels: 10,
                microsteps_per_level: 8,
                baseline_reads: 8,
                contact_threshold_counts: 1,
                default_speed_microsteps_per_s: 200.0,
                max_speed_microsteps_per_s: 2000.0,
            },
        }
    }
}

fn positive(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::param(name, v, "must be positive and finite").into())
    }
}

fn fraction(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 && v < 1.0 {
        Ok(())
    } else {
        Err(Error::param(name, v, "must lie strictly between 0 and 1").into())
    }
}

impl StrainGripperConfig {
    /// Validate every parameter.
    ///
    /// # Errors
    /// [`tactile_core::Error::InvalidParam`] (inside [`crate::HwError::Core`]) naming the
    /// first bad setting.
    ///
    /// ```
    /// # use tactile_hw::strain_gripper::StrainGripperConfig;
    /// let mut c = StrainGripperConfig::default();
    /// assert!(c.check().is_ok());
    /// c.finger.thickness_m = -1.0;
    /// assert!(c.check().unwrap_err().to_string().contains("finger.thickness_m"));
    /// ```
    pub fn check(&self) -> Result<()> {
        positive("motor.full_step_deg", self.motor.full_step_deg)?;
        if self.motor.microsteps_per_full_step == 0 {
            return Err(
                Error::param("motor.microsteps_per_full_step", 0, "must be at least 1").into(),
            );
        }
        positive("motor.holding_torque_nm", self.motor.holding_torque_nm)?;
        if self.motor.rotor_teeth == 0 {
            return Err(Error::param("motor.rotor_teeth", 0, "must be at least 1").into());
        }
        positive(
            "transmission.pinion_radius_m",
            self.transmission.pinion_radius_m,
        )?;
        positive(
            "transmission.opening_gap_m",
            self.transmission.opening_gap_m,
        )?;
        positive("finger.youngs_modulus_pa", self.finger.youngs_modulus_pa)?;
        positive("finger.length_m", self.finger.length_m)?;
        positive("finger.width_m", self.finger.width_m)?;
        positive("finger.thickness_m", self.finger.thickness_m)?;
        if !(self.finger.gauge_position_m >= 0.0
            && self.finger.gauge_position_m < self.finger.length_m)
        {
            return Err(Error::param(
                "finger.gauge_position_m",
                self.finger.gauge_position_m,
                "must lie between the root (0) and the pad centre (finger.length_m)",
            )
            .into());
        }
        positive("gauge.resistance_ohm", self.gauge.resistance_ohm)?;
        positive("gauge.gauge_factor", self.gauge.gauge_factor)?;
        positive("gauge.grid_length_m", self.gauge.grid_length_m)?;
        if !(self.gauge.hysteresis_fraction >= 0.0 && self.gauge.hysteresis_fraction < 1.0) {
            return Err(Error::param(
                "gauge.hysteresis_fraction",
                self.gauge.hysteresis_fraction,
                "must lie in [0, 1)",
            )
            .into());
        }
        positive(
            "amplifier.gain_resistor_ohm",
            self.amplifier.gain_resistor_ohm,
        )?;
        positive("amplifier.supply_v", self.amplifier.supply_v)?;
        let a = &self.amplifier;
        if !(a.output_low_v.is_finite()
            && a.output_headroom_v.is_finite()
            && a.output_low_v < a.supply_v - a.output_headroom_v)
        {
            return Err(Error::param(
                "amplifier.output_low_v / output_headroom_v",
                format!("{} / {}", a.output_low_v, a.output_headroom_v),
                "the output range low .. supply − headroom must be non-empty",
            )
            .into());
        }
        if !(a.noise_density_v_per_sqrt_hz.is_finite() && a.noise_density_v_per_sqrt_hz >= 0.0) {
            return Err(Error::param(
                "amplifier.noise_density_v_per_sqrt_hz",
                a.noise_density_v_per_sqrt_hz,
                "must be finite and non-negative",
            )
            .into());
        }
        positive("amplifier.gain_bandwidth_hz", a.gain_bandwidth_hz)?;
        if !a.output_offset_v.is_finite() {
            return Err(Error::param(
                "amplifier.output_offset_v",
                a.output_offset_v,
                "must be finite",
            )
            .into());
        }
        if !(1..=16).contains(&self.adc.bits) {
            return Err(Error::param("adc.bits", self.adc.bits, "must lie in 1..=16").into());
        }
        positive("adc.reference_v", self.adc.reference_v)?;
        positive(
            "pads.semi_axis_horizontal_m",
            self.pads.semi_axis_horizontal_m,
        )?;
        positive("pads.semi_axis_vertical_m", self.pads.semi_axis_vertical_m)?;
        for (n, l) in [
            ("pads.low_density", &self.pads.low_density),
            ("pads.high_density", &self.pads.high_density),
        ] {
            positive(&format!("{n}.thickness_m"), l.thickness_m)?;
            positive(&format!("{n}.modulus_pa"), l.modulus_pa)?;
            fraction(&format!("{n}.densification_strain"), l.densification_strain)?;
        }
        let p = &self.placement;
        for (n, v) in [
            ("placement.rotation_std_rad", p.rotation_std_rad),
            ("placement.contact_height_std_m", p.contact_height_std_m),
            ("placement.squeeze_jitter_std_m", p.squeeze_jitter_std_m),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::param(n, v, "must be finite and non-negative").into());
            }
        }
        let q = &self.acquisition;
        if q.levels == 0 {
            return Err(Error::param("acquisition.levels", 0, "must be at least 1").into());
        }
        if q.microsteps_per_level == 0 {
            return Err(
                Error::param("acquisition.microsteps_per_level", 0, "must be at least 1").into(),
            );
        }
        if q.baseline_reads == 0 {
            return Err(Error::param("acquisition.baseline_reads", 0, "must be at least 1").into());
        }
        if q.contact_threshold_counts == 0 {
            return Err(Error::param(
                "acquisition.contact_threshold_counts",
                0,
                "must be at least 1 (0 would call the baseline itself a contact)",
            )
            .into());
        }
        positive(
            "acquisition.default_speed_microsteps_per_s",
            q.default_speed_microsteps_per_s,
        )?;
        positive(
            "acquisition.max_speed_microsteps_per_s",
            q.max_speed_microsteps_per_s,
        )?;
        Ok(())
    }

    /// Motor angle of one micro-step, radians.
    pub fn microstep_rad(&self) -> f64 {
        self.motor.full_step_deg.to_radians() / f64::from(self.motor.microsteps_per_full_step)
    }

    /// Travel of each finger per micro-step, metres.
    pub fn travel_per_microstep_m(&self) -> f64 {
        self.microstep_rad() * self.transmission.pinion_radius_m
    }

    /// Micro-steps from fully open to fully closed (foam faces touching).
    pub fn full_travel_microsteps(&self) -> u32 {
        let m = (0.5 * self.transmission.opening_gap_m / self.travel_per_microstep_m()).floor();
        m.clamp(0.0, f64::from(u32::MAX)) as u32
    }

    /// Amplifier gain, G = 1 + 50 kΩ / R_G (INA128 datasheet).
    pub fn amplifier_gain(&self) -> f64 {
        1.0 + 50_000.0 / self.amplifier.gain_resistor_ohm
    }

    /// One ADC LSB, volts (`V_ref / 2^bits`: 4.883 mV).
    pub fn lsb_v(&self) -> f64 {
        self.adc.reference_v / f64::from(1u32 << self.adc.bits)
    }

    /// Largest ADC code (`2^bits − 1`).
    pub fn max_counts(&self) -> u16 {
        ((1u32 << self.adc.bits) - 1) as u16
    }

    /// Volts of an ADC code, `counts · V_ref / 2^bits`.
    pub fn counts_to_volts(&self, counts: u16) -> f64 {
        f64::from(counts) * self.lsb_v()
    }

    /// RMS output noise of the amplifier, volts: `e_n · √(π/2 · GBW / G) · G`.
    pub fn amplifier_noise_rms_v(&self) -> f64 {
        let g = self.amplifier_gain();
        let bw = self.amplifier.gain_bandwidth_hz / g;
        self.amplifier.noise_density_v_per_sqrt_hz * (std::f64::consts::FRAC_PI_2 * bw).sqrt() * g
    }

    /// The bridge channel as a pad: one taxel (the whole bridge), volts on the ADC grid.
    pub fn pad_spec(&self) -> PadSpec {
        PadSpec {
            name: BRIDGE_PAD.into(),
            layout: TaxelLayout::irregular(vec![Taxel {
                x_mm: 0.0,
                y_mm: 0.0,
                area_mm2: std::f64::consts::PI
                    * self.pads.semi_axis_horizontal_m
                    * self.pads.semi_axis_vertical_m
                    * 1e6,
            }]),
            spec: self.sensor_spec(),
        }
    }

    /// The bridge channel's measurement spec: 0 V .. (2^bits − 1) · LSB, one LSB resolution,
    /// one frame per pressure level at the default speed, amplifier noise.
    pub fn sensor_spec(&self) -> SensorSpec {
        SensorSpec {
            model: "4 × 120 Ω strain-gauge bridge → INA128P → Arduino Uno 10-bit ADC".into(),
            unit: Unit::Volts,
            range_min: 0.0,
            range_max: self.counts_to_volts(self.max_counts()),
            resolution: self.lsb_v(),
            rate_hz: self.acquisition.default_speed_microsteps_per_s
                / f64::from(self.acquisition.microsteps_per_level),
            noise_std: self.amplifier_noise_rms_v(),
        }
    }

    /// The two joints: commanded travel of each finger (prismatic, metres from open) and
    /// the object's rotation set by the operator (revolute, radians).
    pub fn joint_specs(&self) -> Vec<JointSpec> {
        vec![
            JointSpec {
                name: "finger_travel".into(),
                min: 0.0,
                max: f64::from(self.full_travel_microsteps()) * self.travel_per_microstep_m(),
                unit: JointUnit::Metres,
            },
            JointSpec {
                name: "object_rotation".into(),
                min: 0.0,
                max: std::f64::consts::TAU,
                unit: JointUnit::Radians,
            },
        ]
    }
}

/// Name of the single pad of the gripper: the whole bridge.
pub const BRIDGE_PAD: &str = "bridge";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_checks_and_derived_numbers() {
        let c = StrainGripperConfig::default();
        c.check().unwrap();
        assert!((c.lsb_v() - 0.004_882_812_5).abs() < 1e-12);
        assert_eq!(c.max_counts(), 1023);
        assert!((c.microstep_rad() - 0.225f64.to_radians()).abs() < 1e-12);
        assert!((c.amplifier_gain() - (1.0 + 50_000.0 / 30.9)).abs() < 1e-9);
        let noise = c.amplifier_noise_rms_v();
        assert!(noise > 1e-4 && noise < 5e-3, "{noise}");
        assert_eq!(c.joint_specs().len(), 2);
        assert_eq!(c.pad_spec().layout.len(), 1);
    }

    #[test]
    fn check_names_bad_settings() {
        let mut c = StrainGripperConfig::default();
        c.pads.low_density.densification_strain = 1.2;
        assert!(c.check().unwrap_err().to_string().contains("densification"));
        let mut c = StrainGripperConfig::default();
        c.acquisition.levels = 0;
        assert!(c.check().unwrap_err().to_string().contains("levels"));
        let mut c = StrainGripperConfig::default();
        c.amplifier.gain_resistor_ohm = f64::NAN;
        assert!(c.check().is_err());
        let mut c = StrainGripperConfig::default();
        c.finger.gauge_position_m = 0.07;
        assert!(c.check().is_err());
    }

    #[test]
    fn config_round_trips_through_json() {
        let c = StrainGripperConfig::default();
        let s = serde_json::to_string(&c).unwrap();
        assert_eq!(serde_json::from_str::<StrainGripperConfig>(&s).unwrap(), c);
    }
}
