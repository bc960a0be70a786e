//! Rendering a full body at 384×288, a person 200 px tall: the cost the tracker pays for
//! every pose it evaluates.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use gaitrs_body::{BodyModel, Camera, Facing, Joint, Outlines, Part, Pose, Projection};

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
    c.bench_function("project and rasterize all 14 parts", |b| {
        b.iter(|| projection.draw(black_box(&model), black_box(&pose), Facing::Right))
    });
    let mut outline = Vec::new();
    c.bench_function("full body: 14 parts and their visible outlines", |b| {
        b.iter(|| {
            projection.draw(black_box(&model), black_box(&pose), Facing::Right);
            let mut pixels = 0;
            for part in Part::ALL {
                projection.visible_outline(part, &mut outline);
                pixels += outline.len();
            }
            black_box(pixels)
        })
    });
    let mut outlines = Outlines::new();
    c.bench_function("full body: 14 parts, all outlines at once over a coverage bitmap", |b| {
        b.iter(|| {
            projection.draw(black_box(&model), black_box(&pose), Facing::Right);
            outlines.extract(&projection);
            black_box(outlines.part(Part::ThighR).len())
        })
    });
    c.bench_function("one part re-projected with its outline (right shank)", |b| {
        b.iter(|| {
            projection.redraw(black_box(&model), black_box(&pose), Part::ShankR.subtree());
            projection.visible_outline(Part::ShankR, &mut outline);
            black_box(outline.len())
        })
    });
    let mut labels = vec![0u8; 384 * 288];
    c.bench_function("label image 384x288", |b| b.iter(|| projection.write_labels(black_box(&mut labels))));
}

criterion_group!(benches, render);
criterion_main!(benches);
