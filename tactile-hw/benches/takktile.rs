//! One coarse raster scan (34 × 20 = 680 taps) of each of paper 4's four objects.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tactile_hw::takktile::{
    ObjectKind, R12Scanner, ScanConfig, SimObject, TakkTileSpec, TapConfig,
};

fn coarse_scan(c: &mut Criterion) {
    let cfg = ScanConfig::coarse();
    let (lo, hi) = cfg.tap_area_mm();
    let mut group = c.benchmark_group("takktile_coarse_scan");
    for (k, kind) in ObjectKind::ALL.into_iter().enumerate() {
        let object = SimObject::random_placement(kind, lo, hi, 17 + k as u64).unwrap();
        let mut arm =
            R12Scanner::new(TakkTileSpec::paper_units(), TapConfig::default(), 5).unwrap();
        arm.place(Some(object));
        group.bench_with_input(
            BenchmarkId::new(kind.name(), cfg.n_pixels()),
            &cfg,
            |b, cfg| b.iter(|| black_box(arm.scan(cfg).unwrap())),
        );
    }
    group.finish();
}

criterion_group!(benches, coarse_scan);
criterion_main!(benches);
