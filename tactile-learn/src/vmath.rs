//! Elementary functions in arithmetic that vectorizes: plain multiplies, adds, divides and
//! bit operations, no branch and no libm call, so a loop over a slice compiles to SIMD code
//! (inside a `pulp` context, AVX2 where the CPU has it) and every machine computes the same
//! bits. Used by the MLP's softmax and the LSTM's gates.

/// `e^x` for `x ≤ 0` (the softmax's shifted logits) in arithmetic that vectorizes, within
/// 2 ulp of the correctly rounded value; NaN stays NaN, and below `-708` (where `e^x`
/// would be subnormal) it returns `e^-708 ≈ 3.3e-308` instead.
///
/// `n = round(x / ln 2)` by the 1.5·2⁵² shifter, `r = x - n·ln 2` in two parts (fdlibm's
/// split, exact for these `n`), `e^r` by its Taylor series to `r¹³` (truncation error
/// below 2⁻⁶⁰ for `|r| ≤ ln 2 / 2`), times `2^n` built from its exponent bits. Plain
/// multiplies and adds only, so every machine computes the same bits.
#[inline(always)]
pub(crate) fn exp_nonpositive(x: f64) -> f64 {
    let (q, scale) = reduce_nonpositive(x);
    (q + 1.0) * scale
}

/// `e^x - 1` for `x ≤ 0` in arithmetic that vectorizes, accurate to a few ulp relative to
/// the value also where it is tiny (no cancellation near 0: for `|x| < ln 2 / 2` it is the
/// series itself); NaN stays NaN, below `-708` it returns `e^-708 - 1 = -1`.
///
/// With `e^x = 2^n·(1 + q)` from the reduction of [`exp_nonpositive`], `e^x - 1 =
/// 2^n·q + (2^n - 1)`, where `2^n - 1` is exact for the `n` that matter and the sum does
/// not cancel (for `n ≤ -1` both terms are negative or `|2^n·q| < |2^n - 1| / 2`).
#[inline(always)]
pub(crate) fn expm1_nonpositive(x: f64) -> f64 {
    let (q, scale) = reduce_nonpositive(x);
    scale * q + (scale - 1.0)
}

/// The logistic function `1 / (1 + e^-z)` in arithmetic that vectorizes (no branch, no
/// libm call): with `e = e^-|z|`, `1 / (1 + e)` for `z ≥ 0` and `e / (1 + e)` below, so
/// neither side loses relative accuracy; within a few ulp of the libm formula. NaN stays
/// NaN.
#[inline(always)]
pub(crate) fn sigmoid(z: f64) -> f64 {
    let e = exp_nonpositive(-z.abs());
    let s = 1.0 / (1.0 + e);
    if z >= 0.0 { s } else { e * s }
}

/// `tanh(z)` in arithmetic that vectorizes: `sign(z) · (-m) / (2 + m)` with
/// `m = e^(-2|z|) - 1` from [`expm1_nonpositive`], accurate to a few ulp of libm's `tanh`
/// also for tiny `z` (where `1 - e^(-2|z|)` would cancel). NaN stays NaN.
#[inline(always)]
pub(crate) fn tanh(z: f64) -> f64 {
    let m = expm1_nonpositive(-2.0 * z.abs());
    (-m / (2.0 + m)).copysign(z)
}

/// `(q, 2^n)` with `e^x = 2^n·(1 + q)`, `q = e^r - 1`, `|r| ≤ ln 2 / 2`, for `x ≤ 0`
/// (clamped at `-708`; NaN stays NaN).
#[inline(always)]
fn reduce_nonpositive(x: f64) -> (f64, f64) {
    const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5 · 2^52
    const SHIFT_BITS: u64 = 0x4338_0000_0000_0000;
    // fdlibm's ln 2 = LN2_HI + LN2_LO; LN2_HI has 21 trailing zero bits, so n · LN2_HI is
    // exact for |n| ≤ 1024
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    // 1/k! for k = 13 down to 2
    const C: [f64; 12] = [
        1.0 / 6_227_020_800.0,
        1.0 / 479_001_600.0,
        1.0 / 39_916_800.0,
        1.0 / 3_628_800.0,
        1.0 / 362_880.0,
        1.0 / 40_320.0,
        1.0 / 5_040.0,
        1.0 / 720.0,
        1.0 / 120.0,
        1.0 / 24.0,
        1.0 / 6.0,
        0.5,
    ];
    // a comparison, not max(): NaN must stay NaN
    let x = if x < -708.0 { -708.0 } else { x };
    let t = x * std::f64::consts::LOG2_E + SHIFT;
    let n = t - SHIFT;
    let r = (x - n * LN2_HI) - n * LN2_LO;
    let mut p = C[0];
    for c in &C[1..] {
        p = p * r + c;
    }
    let q = (p * r + 1.0) * r;
    // t's low mantissa bits hold n; 2^n has the biased exponent n + 1023
    let scale = f64::from_bits(
        t.to_bits()
            .wrapping_sub(SHIFT_BITS)
            .wrapping_add(1023)
            .wrapping_shl(52),
    );
    (q, scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vectorizable_exp_is_within_two_ulp_of_libm() {
        assert_eq!(exp_nonpositive(0.0), 1.0);
        assert_eq!(exp_nonpositive(-0.0), 1.0);
        assert!(exp_nonpositive(f64::NAN).is_nan());
        let floor = exp_nonpositive(-708.0);
        assert!((floor - (-708.0f64).exp()).abs() <= 2.0 * f64::EPSILON * floor);
        assert_eq!(exp_nonpositive(f64::NEG_INFINITY), floor);
        assert_eq!(exp_nonpositive(-1e300), floor);
        let mut worst = 0.0f64;
        // dense near 0 (where softmax values matter), then the whole range, and the
        // points next to every multiple of ln 2 / 2 where the reduction switches n
        let xs = (0..200_000)
            .map(|i| -(i as f64) * 1e-5)
            .chain((0..200_000).map(|i| -(i as f64) * 708.0 / 200_000.0))
            .chain((0..2_000).flat_map(|i| {
                let c = -(i as f64) * std::f64::consts::LN_2 / 2.0;
                [c, c.next_up(), c.next_down()]
            }));
        for x in xs.filter(|x| *x <= 0.0 && *x >= -708.0) {
            let want = x.exp();
            let ulps = (exp_nonpositive(x) - want).abs() / (want * f64::EPSILON / 2.0);
            worst = worst.max(ulps);
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
    }

    /// Distance in units of `|want| · ε / 2` (between a half and one ulp of `want`).
    fn ulps(got: f64, want: f64) -> f64 {
        if got == want {
            return 0.0;
        }
        (got - want).abs() / (want.abs().max(f64::MIN_POSITIVE) * f64::EPSILON / 2.0)
    }

    /// Points over the whole useful range, dense near 0, and tiny magnitudes.
    fn points() -> impl Iterator<Item = f64> {
        (0..200_000)
            .map(|i| i as f64 * 1e-5)
            .chain((0..200_000).map(|i| i as f64 * 40.0 / 200_000.0))
            .chain((0..300).map(|i| 10f64.powf(-(i as f64) / 10.0)))
            .flat_map(|x| [x, -x])
    }

    #[test]
    fn expm1_is_within_a_few_ulp_of_libm_also_near_zero() {
        assert_eq!(expm1_nonpositive(0.0), 0.0);
        assert!(expm1_nonpositive(f64::NAN).is_nan());
        assert_eq!(expm1_nonpositive(f64::NEG_INFINITY), -1.0);
        assert_eq!(expm1_nonpositive(-1e-300), -1e-300);
        let worst = points()
            .filter(|x| *x <= 0.0 && *x >= -708.0)
            .map(|x| ulps(expm1_nonpositive(x), x.exp_m1()))
            .fold(0.0, f64::max);
        assert!(worst <= 4.0, "worst error {worst} ulp");
    }

    #[test]
    fn tanh_and_sigmoid_are_within_a_few_ulp_of_libm() {
        assert_eq!(tanh(0.0), 0.0);
        assert!(tanh(-0.0).is_sign_negative());
        assert_eq!(tanh(1e3), 1.0);
        assert_eq!(tanh(-f64::INFINITY), -1.0);
        assert!(tanh(f64::NAN).is_nan());
        assert_eq!(sigmoid(0.0), 0.5);
        assert_eq!(sigmoid(f64::INFINITY), 1.0);
        assert!(sigmoid(f64::NEG_INFINITY) < 1e-300);
        assert!(sigmoid(f64::NAN).is_nan());
        let libm_sigmoid = |z: f64| {
            if z >= 0.0 {
                1.0 / (1.0 + (-z).exp())
            } else {
                let e = z.exp();
                e / (1.0 + e)
            }
        };
        let (mut worst_t, mut worst_s) = (0.0f64, 0.0f64);
        for z in points() {
            worst_t = worst_t.max(ulps(tanh(z), z.tanh()));
            worst_s = worst_s.max(ulps(sigmoid(z), libm_sigmoid(z)));
        }
        assert!(worst_t <= 6.0, "tanh: worst error {worst_t} ulp");
        assert!(worst_s <= 5.0, "sigmoid: worst error {worst_s} ulp");
    }
}
