//! Pressure descriptor (paper 1) properties.

use proptest::prelude::*;
use tactile_core::{Action, Descriptor, Frame, PadReading, Recording, Unit};
use tactile_features::{PressureDescriptor, PressureMode};

fn rec(volts: &[f64]) -> Recording {
    Recording {
        device: "strain_gripper".into(),
        object: None,
        action: Action {
            primitive: "palpate_rotations".into(),
            ..Action::default()
        },
        trial: 0,
        frames: volts
            .iter()
            .enumerate()
            .map(|(j, &v)| Frame {
                time_s: j as f64,
                pads: vec![PadReading {
                    pad: "finger".into(),
                    unit: Unit::Volts,
                    values: vec![v, -1.0],
                }],
                ..Frame::default()
            })
            .collect(),
    }
}

fn dims() -> impl Strategy<Value = (usize, usize)> {
    (1usize..6, 1usize..12)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn output_shape_and_names((p, l) in dims(), seed in proptest::collection::vec(0.0..5.0f64, 66)) {
        let d = PressureDescriptor::new(PressureMode::Full { positions: p, levels: l }).unwrap();
        let f = d.fit(&[]).unwrap();
        let v = f.describe(&rec(&seed[..p * l])).unwrap();
        prop_assert_eq!(v.len(), p * l);
        prop_assert_eq!(f.len(), p * l);
        let names = f.feature_names();
        prop_assert_eq!(names.len(), p * l);
        prop_assert_eq!(&names[l * (p - 1)], &format!("p{}_l1", p - 1));
        // one frame too few or too many is an error
        prop_assert!(f.describe(&rec(&seed[..p * l - 1])).is_err());
        prop_assert!(f.describe(&rec(&seed[..p * l + 1])).is_err());
        // the matrix is the output reshaped
        let m = d.matrix(&rec(&seed[..p * l])).unwrap();
        prop_assert_eq!(m.dim(), (p, l));
        prop_assert_eq!(m.iter().copied().collect::<Vec<_>>(), v);
    }

    /// Voltages increasing with the pressure level within each position give rows that
    /// increase along the levels.
    #[test]
    fn monotone_voltages_give_monotone_rows(
        (p, l) in dims(),
        steps in proptest::collection::vec(0.001..0.5f64, 66),
        starts in proptest::collection::vec(0.0..1.0f64, 6),
    ) {
        let mut volts = Vec::new();
        for i in 0..p {
            let mut v = starts[i];
            for j in 0..l {
                v += steps[i * l + j];
                volts.push(v);
            }
        }
        let d = PressureDescriptor::new(PressureMode::Full { positions: p, levels: l }).unwrap();
        let m = d.matrix(&rec(&volts)).unwrap();
        for row in m.rows() {
            prop_assert!(row.iter().zip(row.iter().skip(1)).all(|(a, b)| a < b));
        }
    }

    /// The descriptor is ordered: permuting the frames within one position permutes that
    /// position's features the same way and leaves the other positions alone.
    #[test]
    fn permuting_frames_within_a_position_permutes_its_features(
        (p, l) in dims(),
        volts in proptest::collection::vec(0.0..5.0f64, 66),
        pos in 0usize..6,
        perm in Just(()).prop_perturb(|_, mut rng| {
            let mut v: Vec<usize> = (0..12).collect();
            for i in (1..v.len()).rev() {
                let j = (rng.next_u32() as usize) % (i + 1);
                v.swap(i, j);
            }
            v
        }),
    ) {
        let pos = pos % p;
        let order: Vec<usize> = perm.into_iter().filter(|&j| j < l).collect();
        let volts = &volts[..p * l];
        let mut permuted = volts.to_vec();
        for (j, &from) in order.iter().enumerate() {
            permuted[pos * l + j] = volts[pos * l + from];
        }
        let d = PressureDescriptor::new(PressureMode::Full { positions: p, levels: l }).unwrap();
        let f = d.fit(&[]).unwrap();
        let a = f.describe(&rec(volts)).unwrap();
        let b = f.describe(&rec(&permuted)).unwrap();
        for i in 0..p {
            for j in 0..l {
                let want = if i == pos { a[i * l + order[j]] } else { a[i * l + j] };
                prop_assert_eq!(b[i * l + j], want);
            }
        }
        // and it is not invariant to that permutation unless the values allow it
        if order.iter().enumerate().any(|(j, &o)| volts[pos * l + j] != volts[pos * l + o]) {
            prop_assert_ne!(a, b);
        }
    }

    #[test]
    fn per_position_reads_one_palpation(l in 1usize..12, volts in proptest::collection::vec(0.0..5.0f64, 12)) {
        let d = PressureDescriptor::new(PressureMode::PerPosition { levels: l }).unwrap();
        let f = d.fit(&[]).unwrap();
        prop_assert_eq!(f.describe(&rec(&volts[..l])).unwrap(), volts[..l].to_vec());
    }
}
