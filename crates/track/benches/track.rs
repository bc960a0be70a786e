//! The tracker alone, on one core: a walker 200 px tall at 384×288 followed over 36 clean
//! frames (the observations built beforehand; building one is the PEF benchmark's), per frame.
//! Issue 7's target is 1,000 frames/s, 1 ms a frame.

use std::hint::black_box;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use gaitrs_body::{BodyModel, Camera, Facing};
use gaitrs_track::{TrackConfig, Tracker};

#[path = "../tests/common/mod.rs"]
mod common;

use common::{H, W, key_poses, observe, walk};

const FRAMES: usize = 36;

fn track(c: &mut Criterion) {
    let (model, camera) = (BodyModel::new(200.0, 1.0).unwrap(), Camera::new(W, H).unwrap());
    let facing = Facing::Right;
    let truth = walk(&model, &camera, facing, FRAMES);
    let observations: Vec<_> = truth.iter().map(|pose| observe(&model, pose, &camera, facing)).collect();
    let mut group = c.benchmark_group("tracker");
    group.throughput(Throughput::Elements(FRAMES as u64));
    group.bench_function("36 frames, started from the truth", |b| {
        b.iter_batched(
            || Tracker::new(model.clone(), &camera, TrackConfig::default(), key_poses()).unwrap(),
            |mut tracker| {
                tracker.start(truth[0], facing, &observations[0]);
                for observation in &observations[1..] {
                    black_box(tracker.step(observation));
                }
            },
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

criterion_group!(benches, track);
criterion_main!(benches);
