//! Dense products shared by the learners: faer's kernels on contiguous ndarray views.

use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef, Par};
use ndarray::linalg::general_mat_mul;
use ndarray::{ArrayView2, ArrayViewMut2};
use pulp::Simd;

/// A contiguous (row-major, or the transpose of a row-major) view as a faer matrix.
fn faer_view<'a>(a: ArrayView2<'a, f64>) -> Option<MatRef<'a, f64>> {
    let (r, c) = a.dim();
    if let Some(s) = a.to_slice() {
        return Some(MatRef::from_row_major_slice(s, r, c));
    }
    a.reversed_axes()
        .to_slice()
        .map(|s| MatRef::from_row_major_slice(s, c, r).transpose())
}

/// `c ← a·b`.
///
/// faer's kernels (runtime AVX2/FMA dispatch) do the small, thin products of an MLP step
/// (200 × 10 × 100 at paper 1's size) about 1.8x faster than ndarray's matrixmultiply
/// (see the crate README). Operands that are not contiguous (a strided view passed to
/// `predict`) take ndarray's general product instead.
pub(crate) fn gemm(a: ArrayView2<'_, f64>, b: ArrayView2<'_, f64>, c: &mut ArrayViewMut2<'_, f64>) {
    let (r, k) = c.dim();
    if let (Some(fa), Some(fb), Some(s)) = (
        faer_view(a.view()),
        faer_view(b.view()),
        c.view_mut().into_slice(),
    ) {
        matmul(
            MatMut::from_row_major_slice_mut(s, r, k),
            Accum::Replace,
            fa,
            fb,
            1.0,
            Par::Seq,
        );
        clear_upper_state();
        return;
    }
    general_mat_mul(1.0, &a, &b, 0.0, c);
}

/// `c ← c + a·b`: as [`gemm`], accumulating into `c` (the LSTM adds each step's recurrent
/// product to that step's precomputed input projection).
pub(crate) fn gemm_add(
    a: ArrayView2<'_, f64>,
    b: ArrayView2<'_, f64>,
    c: &mut ArrayViewMut2<'_, f64>,
) {
    let (r, k) = c.dim();
    if let (Some(fa), Some(fb), Some(s)) = (
        faer_view(a.view()),
        faer_view(b.view()),
        c.view_mut().into_slice(),
    ) {
        matmul(
            MatMut::from_row_major_slice_mut(s, r, k),
            Accum::Add,
            fa,
            fb,
            1.0,
            Par::Seq,
        );
        clear_upper_state();
        return;
    }
    general_mat_mul(1.0, &a, &b, 1.0, c);
}

/// `g ← xᵀx` (s × s for x of n × s), of which only the lower triangle (diagonal included)
/// is written when x is contiguous: faer's triangular product does half the work of
/// [`gemm`]. Strided inputs take ndarray's full product. Read `g[[i, j]]` for `i ≥ j` only.
pub(crate) fn gram_lower(x: ArrayView2<'_, f64>, g: &mut ArrayViewMut2<'_, f64>) {
    let s = x.ncols();
    if let (Some(fx), Some(out)) = (faer_view(x.view()), g.view_mut().into_slice()) {
        faer::linalg::matmul::triangular::matmul(
            MatMut::from_row_major_slice_mut(out, s, s),
            faer::linalg::matmul::triangular::BlockStructure::TriangularLower,
            Accum::Replace,
            fx.transpose(),
            faer::linalg::matmul::triangular::BlockStructure::Rectangular,
            fx,
            faer::linalg::matmul::triangular::BlockStructure::Rectangular,
            1.0,
            Par::Seq,
        );
        clear_upper_state();
        return;
    }
    general_mat_mul(1.0, &x.t(), &x, 0.0, g);
}

/// Number of `f64` lanes of `S`'s vectors (8 with AVX-512, 4 with AVX2, 1 in scalar code).
#[inline(always)]
pub(crate) fn f64_lanes<S: Simd>() -> usize {
    core::mem::size_of::<S::f64s>() / core::mem::size_of::<f64>()
}

/// Clear the upper halves of the vector registers after faer's kernels.
///
/// faer 0.23 runs f64 products through `private-gemm-x86`, whose generated assembly
/// kernels return without `vzeroupper`. On Intel CPUs with AVX-512 (measured on a Sapphire
/// Rapids Xeon) every legacy-SSE instruction executed afterwards (all baseline x86-64 code:
/// libm's `exp`, ndarray's loops) then pays for the dirty upper state: a scalar `exp` took
/// 141 ns instead of 3.9 ns, for the rest of the process. A function compiled for AVX2
/// that touches a 256-bit register ends with the `vzeroupper` LLVM inserts, which is what
/// this is: one four-lane FMA in pulp's safe AVX2 context (nothing on other CPUs).
///
/// Call it after every faer product, factorization or solve, before scalar floating-point
/// work (`crate::emr` does after its sparse Cholesky steps; measured there: building six
/// kNN graphs took 13 ms instead of 5 without it).
pub(crate) fn clear_upper_state() {
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = pulp::x86::V3::try_new() {
        let mut lanes = std::hint::black_box([0.0f64; 4]);
        simd.vectorize(
            #[inline(always)]
            || {
                for v in lanes.iter_mut() {
                    *v = v.mul_add(0.5, 0.5);
                }
            },
        );
        std::hint::black_box(lanes);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::{Array2, Axis, Slice};

    #[test]
    fn gemm_add_accumulates_for_contiguous_and_strided_operands() {
        let a = Array2::from_shape_fn((9, 6), |(i, j)| ((i * 7 + j) % 5) as f64 - 2.0);
        let b = Array2::from_shape_fn((6, 8), |(i, j)| ((i + 3 * j) % 7) as f64 * 0.5);
        let c0 = Array2::from_shape_fn((9, 8), |(i, j)| (i * 8 + j) as f64 * 0.125);
        let want = &c0 + &a.dot(&b);
        let mut got = c0.clone();
        gemm_add(a.view(), b.view(), &mut got.view_mut());
        assert_eq!(got, want);
        let mut got = c0.clone();
        let at = a.t().to_owned();
        gemm_add(at.t(), b.view(), &mut got.view_mut());
        assert_eq!(got, want);
        let wide = Array2::from_shape_fn((9, 12), |(i, j)| (i + j) as f64);
        let strided = wide.slice_axis(Axis(1), Slice::new(0, None, 2));
        let mut got = c0.clone();
        gemm_add(strided.view(), b.view(), &mut got.view_mut());
        assert_eq!(got, &c0 + &strided.dot(&b));
    }

    #[test]
    fn gemm_matches_ndarray_for_contiguous_transposed_and_strided_operands() {
        let a = Array2::from_shape_fn((7, 5), |(i, j)| (i * 5 + j) as f64 * 0.37 - 3.0);
        let b = Array2::from_shape_fn((5, 6), |(i, j)| ((i + 2 * j) % 4) as f64 - 1.5);
        let wide = Array2::from_shape_fn((7, 10), |(i, j)| (i + j) as f64);
        // every other column: neither row- nor column-contiguous, takes the fallback
        let strided = wide.slice_axis(Axis(1), Slice::new(0, None, 2));
        let cases: Vec<(ArrayView2<'_, f64>, ArrayView2<'_, f64>)> = vec![
            (a.view(), b.view()),
            (a.t(), a.view()),
            (b.t(), b.view().reversed_axes().reversed_axes()),
            (strided.view(), b.view()),
            (strided.t(), a.view()),
        ];
        for (x, y) in cases {
            let want = x.dot(&y);
            let mut got = Array2::from_elem(want.dim(), f64::NAN);
            gemm(x.view(), y.view(), &mut got.view_mut());
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() <= 1e-12 * w.abs().max(1.0), "{got} vs {want}");
            }
        }
        // the MLP's shapes and the edges: one row, one column, one inner element
        for (m, k, n) in [
            (200, 10, 100),
            (200, 100, 10),
            (10, 200, 100),
            (1, 7, 5),
            (7, 1, 5),
            (7, 5, 1),
            (1, 1, 1),
        ] {
            let x = Array2::from_shape_fn((m, k), |(i, j)| ((i * 3 + j * 7) % 13) as f64 - 6.0);
            let y = Array2::from_shape_fn((k, n), |(i, j)| ((i * 5 + j) % 11) as f64 * 0.25);
            let mut got = Array2::from_elem((m, n), f64::NAN);
            gemm(x.view(), y.view(), &mut got.view_mut());
            assert_eq!(got, x.dot(&y), "{m}x{k}x{n}");
            let xt = x.t().to_owned();
            gemm(xt.t(), y.view(), &mut got.view_mut());
            assert_eq!(got, x.dot(&y), "{m}x{k}x{n} with a transposed left operand");
        }
        // a strided output also takes the fallback
        let mut out = Array2::from_elem((7, 12), f64::NAN);
        let mut view = out.slice_axis_mut(Axis(1), Slice::new(0, None, 2));
        gemm(a.view(), b.view(), &mut view);
        assert_eq!(view, a.dot(&b));
    }
}
