//! The PEF at 384×288 with a person 200 px tall: the cost of one evaluation, whole body and
//! per part, which the tracker pays hundreds of times per frame.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use gaitrs_body::{BodyModel, Camera, Facing, Joint, Part, Pose, Projection};
use gaitrs_pef::{Evaluator, Observation, PefConfig};

const W: usize = 384;
const H: usize = 288;

fn walking_pose() -> Pose {
    let mut pose = Pose::standing(192.0, 150.0);
    for (joint, angle) in [
        (Joint::HipL, -12.0),
        (Joint::KneeL, 10.0),
        (Joint::AnkleL, 6.0),
        (Joint::HipR, 22.0),
        (Joint::KneeR, 30.0),
        (Joint::AnkleR, -4.0),
        (Joint::ShoulderL, 22.0),
        (Joint::ElbowL, 30.0),
        (Joint::ShoulderR, -18.0),
        (Joint::ElbowR, 15.0),
    ] {
        pose.set(joint, angle);
    }
    pose
}

/// The silhouette of the true pose and its ideal edge map.
fn frame(model: &BodyModel, camera: &Camera) -> (Vec<u8>, Vec<u8>) {
    let projection = Projection::render(model, &walking_pose(), camera, Facing::Right);
    (projection.mask(), projection.edges())
}

fn evaluate(c: &mut Criterion) {
    let (model, camera) = (BodyModel::new(200.0, 1.0).unwrap(), Camera::new(W, H).unwrap());
    let (mask, edges) = frame(&model, &camera);
    let config = PefConfig::default();
    c.bench_function("observation: prefix sums and 8 edge step maps, 384x288", |b| {
        b.iter(|| Observation::new(black_box(&mask), black_box(&edges), W, H, config.mu).unwrap())
    });
    let mut observation = Observation::new(&mask, &edges, W, H, config.mu).unwrap();
    c.bench_function("observation: the same, updated in place (a tracker's frame)", |b| {
        b.iter(|| observation.update(black_box(&mask), black_box(&edges), W, H, config.mu).unwrap())
    });
    let mut evaluator = Evaluator::new(config).unwrap();
    let mut pose = walking_pose();
    pose.x += 2.0;
    pose.set(Joint::KneeR, 36.0);
    let mut projection = Projection::new(&camera);
    c.bench_function("whole body: project, outline and score a pose", |b| {
        b.iter(|| {
            projection.draw(&model, black_box(&pose), Facing::Right);
            evaluator.load(&projection);
            evaluator.body(&observation, &projection, (0, 0))
        })
    });
    projection.draw(&model, &pose, Facing::Right);
    evaluator.load(&projection);
    c.bench_function("whole body: score a projected pose moved by whole pixels", |b| {
        b.iter(|| evaluator.body(&observation, &projection, black_box((1, -1))))
    });
    let mut turned = pose;
    c.bench_function("one part: turn the right knee, re-project the shank and foot, score the shank", |b| {
        b.iter(|| {
            turned.set(Joint::KneeR, black_box(33.0));
            projection.redraw(&model, &turned, Part::ShankR.subtree());
            evaluator.load_parts(&projection, &[Part::ShankR]);
            evaluator.part(&observation, &projection, Part::ShankR, (0, 0))
        })
    });
    c.bench_function("one part: score the projected right thigh", |b| {
        b.iter(|| evaluator.part(&observation, &projection, black_box(Part::ThighR), (0, 0)))
    });
}

criterion_group!(benches, evaluate);
criterion_main!(benches);
