//! Rendering a full body at 384×288, a person 200 px tall: the cost the tracker pays for
//! every pose it evaluates.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use gaitrs_body::{BodyModel, Camera, Facing, Joint, Pose, Projection};

/// A mid-swing pose: right leg swinging forward, left leg in stance, arms counter-swinging.
fn mid_swing() -> Pose {
    let mut pose = Pose::standing(192.0, 150.0);
    for (joint, angle) in [
        (Joint::HipR, 20.0),
        (Joint::KneeR, 55.0),
        (Joint::AnkleR, 5.0),
        (Joint::HipL, -10.0),
        (Joint::KneeL, 5.0),
        (Joint::AnkleL, 8.0),
        (Joint::ShoulderL, 15.0),
        (Joint::ElbowL, 25.0),
        (Joint::ShoulderR, -12.0),
        (Joint::ElbowR, 15.0),
    ] {
        pose.set(joint, angle);
    }
    pose
}

fn render(c: &mut Criterion) {
    let camera = Camera::new(384, 288).unwrap();
    let model = BodyModel::new(200.0, 1.0).unwrap();
    let pose = mid_swing();
    let mut projection = Projection::new(&camera);
    c.bench_function("render full body 384x288, 200 px, reused buffers", |b| {
        b.iter(|| {
            projection.draw(black_box(&model), black_box(&pose), Facing::Right);
            black_box(projection.part(gaitrs_body::Part::ThighR).boundary().len())
        })
    });
    c.bench_function("render full body 384x288, 200 px, new projection", |b| {
        b.iter(|| Projection::render(black_box(&model), black_box(&pose), &camera, Facing::Right))
    });
}

criterion_group!(benches, render);
criterion_main!(benches);
