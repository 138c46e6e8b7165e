//! The BH8-282's sensors as they really behave: the four 24-cell capacitive pads
//! ([`BarrettPad`], a [`tactile_core::Sensor`]) and the three fingertip torque sensors
//! ([`FingertipTorque`]). Seeded: the same seed gives the same numbers.
//!
//! One [`BarrettPad::read`] is one message of the 200 Hz `/bhand_node/tact_array` topic.
//! What the thesis reports, and how it is modelled:
//!
//! | effect | model | source |
//! |---|---|---|
//! | stale frames | a fresh value every [`super::BarrettSpec::tactile_refresh_every`] (8) messages (≈ 25 Hz), the same numbers repeated in between; the phase of the refresh within the 8 is random per pad | T §2.1.4 ("changes approximately every eight messages") |
//! | uncalibrated offsets | per cell, uniform in `offset_range_n_per_cm2` (0.2 … 2.0 N/cm²) | T §3.2 ("they start at different values"); range C |
//! | thermal drift | per cell coefficient N(0, `drift_sd_n_per_cm2_per_k`) (0.03 N/cm²/K) times the hand's warming `ΔT(t) = warmup_k (1 − e^{−t/τ})` (6 K, τ 900 s), `t` counted from the hand's power-on (`start_s`) | T §3.2.1 ("changes in the values as the Barrett Hand's temperature increases"); numbers C |
//! | reversed cell | one cell reads `offset − p` instead of `offset + p` (moves the other way) | T §3.2.1 footnote (the "green taxel" of Figure 3.1, opposite configuration, GV5030); which pad and cell the text does not say: C = cell 9 of the palm pad (a palm line in Figure 3.1's opposite grasp, where every pad is loaded); configurable |
//! | noise | N(0, `noise_sd_n_per_cm2`) (0.04 N/cm²) per fresh value | C: about two palm LSBs ("much noise in the tactile data", T §4.6) |
//! | quantisation, range | per cell, the sheet's force resolution over the cell area; clamped to 0 … 10 N/cm² | T Figure 2.3 |
//!
//! Torque ([`FingertipTorque`]): fresh every message (T §2.1.1), ±1 N·m, 0.04 N·m steps
//! (T Figure 2.3), per-sensor zero offset N(0, 0.03 N·m) and a speed-dependent idle
//! offset `idle_nm_per_rad_s · speed` (0.05 N·m per rad/s: T §3.2.1 "the idle torque values
//! being different for each speed"; the size C), noise N(0, 0.01 N·m) (C, a quarter step;
//! the torques are "less noisy than taxels", T §5). [`joint_state_efforts`] spreads them on
//! `/joint_states`' eight efforts as the driver does (spreads 0, base mimics tip: T §2.1.1).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use tactile_core::{Error, PadReading, PadSpec, Result, Sensor};

use super::spec::{BarrettSpec, CELLS_PER_PAD, PadKind, joint};

/// The imperfections of the pads (module table).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PadImperfections {
    /// Range of the uncalibrated per-cell offsets, N/cm².
    pub offset_range_n_per_cm2: [f64; 2],
    /// Noise of a fresh value (1 σ), N/cm².
    pub noise_sd_n_per_cm2: f64,
    /// Spread of the per-cell thermal coefficients (1 σ), N/cm² per K.
    pub drift_sd_n_per_cm2_per_k: f64,
    /// Warming of the hand after power-on, K.
    pub warmup_k: f64,
    /// Time constant of the warming, s.
    pub warmup_tau_s: f64,
    /// The cell mounted reversed: pad and cell index (`None`: no reversed cell).
    pub reversed_cell: Option<(PadKind, usize)>,
}

impl Default for PadImperfections {
    fn default() -> Self {
        Self {
            offset_range_n_per_cm2: [0.2, 2.0],
            noise_sd_n_per_cm2: 0.04,
            drift_sd_n_per_cm2_per_k: 0.03,
            warmup_k: 6.0,
            warmup_tau_s: 900.0,
            reversed_cell: Some((PadKind::Palm, 9)),
        }
    }
}

impl PadImperfections {
    /// None of them: exact values (still quantised, clamped and refreshed at 25 Hz).
    pub fn ideal() -> Self {
        Self {
            offset_range_n_per_cm2: [0.0, 0.0],
            noise_sd_n_per_cm2: 0.0,
            drift_sd_n_per_cm2_per_k: 0.0,
            warmup_k: 0.0,
            warmup_tau_s: 900.0,
            reversed_cell: None,
        }
    }

    /// Check the numbers.
    ///
    /// # Errors
    /// [`Error::InvalidParam`] naming the bad field.
    pub fn validate(&self) -> Result<()> {
        let [lo, hi] = self.offset_range_n_per_cm2;
        if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo <= hi) {
            return Err(Error::param(
                "offset_range_n_per_cm2",
                format!("[{lo}, {hi}]"),
                "need 0 <= min <= max, finite",
            ));
        }
        for (n, v) in [
            ("noise_sd_n_per_cm2", self.noise_sd_n_per_cm2),
            ("drift_sd_n_per_cm2_per_k", self.drift_sd_n_per_cm2_per_k),
            ("warmup_k", self.warmup_k),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::param(n, v, "must be finite and >= 0"));
            }
        }
        if !(self.warmup_tau_s.is_finite() && self.warmup_tau_s > 0.0) {
            return Err(Error::param(
                "warmup_tau_s",
                self.warmup_tau_s,
                "must be positive",
            ));
        }
        if let Some((_, c)) = self.reversed_cell
            && c >= CELLS_PER_PAD
        {
            return Err(Error::param("reversed_cell", c, "a pad has cells 0 ..= 23"));
        }
        Ok(())
    }
}

/// Mix a seed with a stream number (SplitMix64 finaliser), so each pad has its own stream.
fn mix(seed: u64, stream: u64) -> u64 {
    let mut z = seed ^ stream.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// One capacitive pad of the BH8-282 as a [`Sensor`]: set the true pressure on its cells
/// with [`BarrettPad::set_pressure`], then [`Sensor::read`] one 200 Hz message.
///
/// ```
/// use tactile_core::Sensor;
/// use tactile_hw::barrett::{BarrettSpec, PadKind, sensors::{BarrettPad, PadImperfections}};
/// let mut pad = BarrettPad::new(&BarrettSpec::default(), PadKind::Finger(1),
///     PadImperfections::default(), 0.0, 7).unwrap();
/// pad.set_pressure(&[1.0; 24]).unwrap();
/// let frames: Vec<Vec<f64>> = (0..16).map(|_| pad.read().unwrap().values).collect();
/// // about 25 Hz behind a 200 Hz topic: at most 2 (usually 2) distinct frames in 16 messages
/// let mut distinct = frames.clone();
/// distinct.dedup();
/// assert!(distinct.len() <= 3 && distinct.len() >= 2);
/// assert!(frames[0].iter().all(|v| (0.0..=10.0).contains(v)));
/// ```
#[derive(Debug, Clone)]
pub struct BarrettPad {
    kind: PadKind,
    pad: PadSpec,
    imperfections: PadImperfections,
    refresh_every: usize,
    publish_hz: f64,
    resolution: [f64; CELLS_PER_PAD],
    offsets: [f64; CELLS_PER_PAD],
    drift: [f64; CELLS_PER_PAD],
    reversed: Option<usize>,
    pressure: [f64; CELLS_PER_PAD],
    held: Option<Vec<f64>>,
    phase: usize,
    tick: u64,
    start_s: f64,
    rng: ChaCha8Rng,
}

impl BarrettPad {
    /// A pad of kind `kind`, `start_s` seconds after the hand's power-on (thermal drift),
    /// seeded.
    ///
    /// # Errors
    /// [`Error::InvalidParam`] for a bad spec, imperfection or start time.
    pub fn new(
        spec: &BarrettSpec,
        kind: PadKind,
        imperfections: PadImperfections,
        start_s: f64,
        seed: u64,
    ) -> Result<Self> {
        spec.validate()?;
        imperfections.validate()?;
        if let PadKind::Finger(k) = kind
            && !(1..=3).contains(&k)
        {
            return Err(Error::param("pad", k, "finger pads are 1, 2 and 3"));
        }
        if !(start_s.is_finite() && start_s >= 0.0) {
            return Err(Error::param("start_s", start_s, "must be finite and >= 0"));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(mix(seed, kind.index() as u64 + 1));
        let [lo, hi] = imperfections.offset_range_n_per_cm2;
        let drift_sd = imperfections.drift_sd_n_per_cm2_per_k;
        let mut offsets = [0.0; CELLS_PER_PAD];
        let mut drift = [0.0; CELLS_PER_PAD];
        let mut resolution = [0.0; CELLS_PER_PAD];
        let unit_normal =
            Normal::new(0.0, 1.0).map_err(|e| Error::param("normal", 1, e.to_string()))?;
        for c in 0..CELLS_PER_PAD {
            offsets[c] = lo + (hi - lo) * rng.random::<f64>();
            drift[c] = drift_sd * unit_normal.sample(&mut rng);
            resolution[c] = spec.cell_resolution_n_per_cm2(kind, c);
        }
        let phase = rng.random_range(0..spec.tactile_refresh_every);
        let reversed = imperfections
            .reversed_cell
            .and_then(|(p, c)| (p == kind).then_some(c));
        Ok(Self {
            kind,
            pad: spec.pad_spec(kind),
            imperfections,
            refresh_every: spec.tactile_refresh_every,
            publish_hz: spec.publish_hz,
            resolution,
            offsets,
            drift,
            reversed,
            pressure: [0.0; CELLS_PER_PAD],
            held: None,
            phase,
            tick: 0,
            start_s,
            rng,
        })
    }

    /// Restart the cell noise from `seed`, keeping this pad's offsets, drift coefficients
    /// and reversed cell (the same physical pad in a new recording session).
    pub fn reseed_noise(&mut self, seed: u64) {
        self.rng = ChaCha8Rng::seed_from_u64(mix(seed, 1000 + self.kind.index() as u64));
    }

    /// Which pad.
    pub fn kind(&self) -> PadKind {
        self.kind
    }

    /// The true per-cell offsets, N/cm² (what a calibration would have to remove).
    pub fn offsets(&self) -> &[f64; CELLS_PER_PAD] {
        &self.offsets
    }

    /// The reversed cell of this pad, if any.
    pub fn reversed_cell(&self) -> Option<usize> {
        self.reversed
    }

    /// Seconds since the hand's power-on at the next message.
    pub fn time_s(&self) -> f64 {
        self.start_s + self.tick as f64 / self.publish_hz
    }

    /// Set the true contact pressure on the 24 cells, N/cm² (held until set again).
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] for a length other than 24, [`Error::NonFinite`].
    pub fn set_pressure(&mut self, p_n_per_cm2: &[f64]) -> Result<()> {
        if p_n_per_cm2.len() != CELLS_PER_PAD {
            return Err(Error::shape(
                format!("pressure of pad {}", self.kind.name()),
                CELLS_PER_PAD,
                p_n_per_cm2.len(),
            ));
        }
        for (i, &v) in p_n_per_cm2.iter().enumerate() {
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    what: format!("pressure of pad {}", self.kind.name()),
                    row: 0,
                    col: i,
                    value: v,
                });
            }
        }
        self.pressure.copy_from_slice(p_n_per_cm2);
        Ok(())
    }

    fn fresh(&mut self) -> Vec<f64> {
        let t = self.time_s();
        let im = &self.imperfections;
        let warm = im.warmup_k * (1.0 - (-t / im.warmup_tau_s).exp());
        let range_max = self.pad.spec.range_max;
        (0..CELLS_PER_PAD)
            .map(|c| {
                let p = self.pressure[c];
                let signal = if self.reversed == Some(c) { -p } else { p };
                let noise = if im.noise_sd_n_per_cm2 > 0.0 {
                    im.noise_sd_n_per_cm2 * self.rng.sample::<f64, _>(rand_distr::StandardNormal)
                } else {
                    0.0
                };
                let v = self.offsets[c] + signal + self.drift[c] * warm + noise;
                let step = self.resolution[c];
                ((v.clamp(0.0, range_max) / step).round() * step).min(range_max)
            })
            .collect()
    }
}

impl Sensor for BarrettPad {
    fn name(&self) -> &str {
        super::DEVICE_NAME
    }

    fn pad(&self) -> &PadSpec {
        &self.pad
    }

    fn read(&mut self) -> Result<PadReading> {
        let refresh =
            self.held.is_none() || (self.tick as usize) % self.refresh_every == self.phase;
        if refresh {
            let v = self.fresh();
            self.held = Some(v);
        }
        self.tick += 1;
        Ok(PadReading {
            pad: self.pad.name.clone(),
            unit: self.pad.spec.unit,
            values: self.held.clone().unwrap_or_default(),
        })
    }
}

/// The imperfections of the fingertip torque sensors (module docs).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TorqueImperfections {
    /// Per-sensor zero offset (1 σ), N·m.
    pub offset_sd_nm: f64,
    /// Idle offset per unit of closing speed, N·m per rad/s.
    pub idle_nm_per_rad_s: f64,
    /// Noise per message (1 σ), N·m.
    pub noise_sd_nm: f64,
}

impl Default for TorqueImperfections {
    fn default() -> Self {
        Self {
            offset_sd_nm: 0.03,
            idle_nm_per_rad_s: 0.05,
            noise_sd_nm: 0.01,
        }
    }
}

/// The three fingertip torque sensors (strain gauges about the tip joints), fresh at every
/// 200 Hz message, seeded.
///
/// ```
/// use tactile_hw::barrett::{BarrettSpec, sensors::{FingertipTorque, TorqueImperfections}};
/// let mut t = FingertipTorque::new(&BarrettSpec::default(), TorqueImperfections::default(), 3).unwrap();
/// let v = t.read(&[0.5, 2.0, -0.2], 0.6).unwrap();
/// assert_eq!(v[1], 1.0); // saturates at +1 N·m
/// assert!(((v[0] / 0.04).round() * 0.04 - v[0]).abs() < 1e-12); // on the 0.04 N·m grid
/// ```
#[derive(Debug, Clone)]
pub struct FingertipTorque {
    imperfections: TorqueImperfections,
    range_nm: f64,
    step_nm: f64,
    offsets: [f64; 3],
    rng: ChaCha8Rng,
}

impl FingertipTorque {
    /// The three sensors, seeded.
    ///
    /// # Errors
    /// [`Error::InvalidParam`] for a bad spec or imperfection.
    pub fn new(spec: &BarrettSpec, imperfections: TorqueImperfections, seed: u64) -> Result<Self> {
        spec.validate()?;
        for (n, v) in [
            ("offset_sd_nm", imperfections.offset_sd_nm),
            ("idle_nm_per_rad_s", imperfections.idle_nm_per_rad_s),
            ("noise_sd_nm", imperfections.noise_sd_nm),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::param(n, v, "must be finite and >= 0"));
            }
        }
        let mut rng = ChaCha8Rng::seed_from_u64(mix(seed, 100));
        let mut offsets = [0.0; 3];
        for o in &mut offsets {
            *o = imperfections.offset_sd_nm * rng.sample::<f64, _>(rand_distr::StandardNormal);
        }
        Ok(Self {
            imperfections,
            range_nm: spec.torque_range_nm,
            step_nm: spec.torque_resolution_nm,
            offsets,
            rng,
        })
    }

    /// Restart the noise from `seed`, keeping the sensors' offsets (the same sensors in a
    /// new recording session).
    pub fn reseed_noise(&mut self, seed: u64) {
        self.rng = ChaCha8Rng::seed_from_u64(mix(seed, 1100));
    }

    /// One message: the true tip torques (N·m) of F1, F2, F3 while closing at
    /// `speed_rad_s`, as the sensors report them.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN torque or speed.
    pub fn read(&mut self, true_nm: &[f64; 3], speed_rad_s: f64) -> Result<[f64; 3]> {
        for (i, &v) in true_nm
            .iter()
            .chain(std::iter::once(&speed_rad_s))
            .enumerate()
        {
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    what: "fingertip torques and speed".into(),
                    row: 0,
                    col: i,
                    value: v,
                });
            }
        }
        let mut out = [0.0; 3];
        for k in 0..3 {
            let noise = self.imperfections.noise_sd_nm
                * self.rng.sample::<f64, _>(rand_distr::StandardNormal);
            let v = true_nm[k]
                + self.offsets[k]
                + self.imperfections.idle_nm_per_rad_s * speed_rad_s.abs()
                + noise;
            let q = (v.clamp(-self.range_nm, self.range_nm) / self.step_nm).round() * self.step_nm;
            out[k] = q.clamp(-self.range_nm, self.range_nm);
        }
        Ok(out)
    }
}

/// The eight `/joint_states` efforts from the three tip torques: spreads 0, each finger's
/// base and tip the tip's torque (the driver mimics it; T §2.1.1).
pub fn joint_state_efforts(tip_nm: &[f64; 3]) -> [f64; 8] {
    let mut e = [0.0; 8];
    for (k, (b, t)) in joint::FINGER.iter().enumerate() {
        e[*b] = tip_nm[k];
        e[*t] = tip_nm[k];
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pad(kind: PadKind, im: PadImperfections, seed: u64) -> BarrettPad {
        BarrettPad::new(&BarrettSpec::default(), kind, im, 0.0, seed).unwrap()
    }

    #[test]
    fn bad_inputs_are_typed_errors() {
        let s = BarrettSpec::default();
        assert!(
            BarrettPad::new(&s, PadKind::Finger(4), PadImperfections::default(), 0.0, 1).is_err()
        );
        assert!(
            BarrettPad::new(&s, PadKind::Palm, PadImperfections::default(), f64::NAN, 1).is_err()
        );
        let im = PadImperfections {
            reversed_cell: Some((PadKind::Palm, 24)),
            ..Default::default()
        };
        assert!(BarrettPad::new(&s, PadKind::Palm, im, 0.0, 1).is_err());
        let mut p = pad(PadKind::Palm, PadImperfections::default(), 1);
        assert!(matches!(
            p.set_pressure(&[0.0; 23]),
            Err(Error::ShapeMismatch { .. })
        ));
        let mut bad = [0.0; 24];
        bad[5] = f64::INFINITY;
        assert!(matches!(
            p.set_pressure(&bad),
            Err(Error::NonFinite { col: 5, .. })
        ));
        let mut t = FingertipTorque::new(&s, TorqueImperfections::default(), 1).unwrap();
        assert!(t.read(&[0.0, f64::NAN, 0.0], 0.3).is_err());
    }

    #[test]
    fn stale_frames_repeat_for_eight_messages() {
        let mut p = pad(PadKind::Finger(2), PadImperfections::default(), 5);
        p.set_pressure(&[2.0; 24]).unwrap();
        let f: Vec<Vec<f64>> = (0..200).map(|_| p.read().unwrap().values).collect();
        let changes = f.windows(2).filter(|w| w[0] != w[1]).count();
        // one fresh value per 8 messages: 24 or 25 refreshes in 200 messages (noise makes
        // every refresh differ)
        assert!((23..=25).contains(&changes), "{changes}");
        // between refreshes the values are exactly repeated
        let runs: Vec<usize> = f.chunk_by(|a, b| a == b).map(<[Vec<f64>]>::len).collect();
        assert!(runs[1..runs.len() - 1].iter().all(|&r| r == 8), "{runs:?}");
    }

    #[test]
    fn ideal_pad_quantises_per_cell_and_clamps() {
        let mut p = pad(PadKind::Finger(1), PadImperfections::ideal(), 1);
        let mut pr = [1.0; 24];
        pr[0] = 12.0; // beyond the 10 N/cm² range
        p.set_pressure(&pr).unwrap();
        let v = p.read().unwrap().values;
        assert_eq!(v[0], 10.0);
        // 1.0 on a 0.0333 grid (0.3 cm² cell): 30 × 0.01/0.3 = 1.0; on the fingertip cells'
        // 0.0667 grid: 15 × 0.01/0.15 = 1.0
        assert!((v[1] - 1.0).abs() < 1e-9 && (v[23] - 1.0).abs() < 1e-9);
        p.set_pressure(&[0.05; 24]).unwrap();
        let v: Vec<f64> = (0..8).map(|_| p.read().unwrap().values).last().unwrap();
        // 0.05 / 0.0333 = 1.5 → 2 steps = 0.0667; 0.05 / 0.0667 = 0.75 → 1 step = 0.0667
        assert!((v[1] - 2.0 * 0.01 / 0.3).abs() < 1e-9, "{}", v[1]);
        assert!((v[23] - 0.01 / 0.15).abs() < 1e-9, "{}", v[23]);
    }

    #[test]
    fn reversed_cell_moves_the_other_way_and_offsets_differ() {
        let mut p = pad(PadKind::Palm, PadImperfections::default(), 9);
        assert_eq!(p.reversed_cell(), Some(9));
        let rest: Vec<f64> = (0..8).map(|_| p.read().unwrap().values).last().unwrap();
        p.set_pressure(&[0.8; 24]).unwrap();
        let loaded: Vec<f64> = (0..8).map(|_| p.read().unwrap().values).last().unwrap();
        for c in 0..24 {
            if c == 9 {
                assert!(loaded[c] < rest[c] - 0.4, "{} {}", loaded[c], rest[c]);
            } else {
                assert!(
                    loaded[c] > rest[c] + 0.4,
                    "cell {c}: {} {}",
                    loaded[c],
                    rest[c]
                );
            }
        }
        let o = p.offsets();
        assert!(o.iter().all(|v| (0.2..=2.0).contains(v)));
        assert!(o.iter().any(|v| (v - o[0]).abs() > 0.1));
        let f1 = pad(PadKind::Finger(1), PadImperfections::default(), 9);
        assert_eq!(f1.reversed_cell(), None);
    }

    #[test]
    fn thermal_drift_grows_with_time_since_power_on() {
        let im = PadImperfections {
            noise_sd_n_per_cm2: 0.0,
            ..Default::default()
        };
        let s = BarrettSpec::default();
        let mut cold = BarrettPad::new(&s, PadKind::Palm, im.clone(), 0.0, 4).unwrap();
        let mut warm = BarrettPad::new(&s, PadKind::Palm, im, 3600.0, 4).unwrap();
        let a = cold.read().unwrap().values;
        let b = warm.read().unwrap().values;
        let moved = a
            .iter()
            .zip(&b)
            .filter(|(x, y)| (*x - *y).abs() > 0.03)
            .count();
        assert!(moved >= 6, "{moved} cells drifted");
    }

    #[test]
    fn same_seed_same_numbers() {
        let run = |seed| {
            let mut p = pad(PadKind::Finger(3), PadImperfections::default(), seed);
            p.set_pressure(&[0.5; 24]).unwrap();
            (0..40)
                .map(|_| p.read().unwrap().values)
                .collect::<Vec<_>>()
        };
        assert_eq!(run(11), run(11));
        assert_ne!(run(11), run(12));
    }

    #[test]
    fn torque_idle_offset_depends_on_speed_and_efforts_mimic() {
        let s = BarrettSpec::default();
        let im = TorqueImperfections {
            noise_sd_nm: 0.0,
            offset_sd_nm: 0.0,
            ..Default::default()
        };
        let mut t = FingertipTorque::new(&s, im, 2).unwrap();
        let slow = t.read(&[0.0; 3], 0.3).unwrap();
        let fast = t.read(&[0.0; 3], 1.2).unwrap();
        // 0.05 × 0.3 = 0.015 → 0 steps; 0.05 × 1.2 = 0.06 → 2 steps (0.08) after rounding 1.5
        assert_eq!(slow, [0.0; 3]);
        assert!((fast[0] - 0.08).abs() < 1e-12, "{fast:?}");
        let e = joint_state_efforts(&[0.1, 0.2, 0.3]);
        assert_eq!(e, [0.0, 0.1, 0.1, 0.0, 0.2, 0.2, 0.3, 0.3]);
    }
}
