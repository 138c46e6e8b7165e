//! Acquiring paper 1's whole dataset on the simulator: 100 objects × 4 palpations.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tactile_hw::strain_gripper::{StrainGripperConfig, acquire_dataset, paper1_catalog};

fn bench_acquire(c: &mut Criterion) {
    let config = StrainGripperConfig::default();
    let catalog = paper1_catalog(1);
    let mut group = c.benchmark_group("strain_gripper");
    group.sample_size(10);
    group.bench_with_input(
        BenchmarkId::new("acquire_dataset_palpations", catalog.len() * 4),
        &catalog,
        |b, catalog| {
            b.iter(|| acquire_dataset(&config, black_box(catalog), 200.0, 7).unwrap());
        },
    );
    group.finish();
}

criterion_group!(benches, bench_acquire);
criterion_main!(benches);
