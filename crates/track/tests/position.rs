//! The position search (Sec. 5.1) by descent finds the offset the exhaustive search of its
//! window finds, on clean frames of a walker, from positions up to the radius away and with
//! joint angles off as a prediction's are.

use gaitrs_body::{BodyModel, Camera, Facing, Joint, Projection};
use gaitrs_pef::{Evaluator, PefConfig};
use gaitrs_track::position::search_position;

#[allow(dead_code)] // the key poses are the tracker tests'
mod common;

use common::{H, W, observe, walk};

#[test]
fn descent_finds_the_exhaustive_searchs_offset() {
    let (model, camera) = (BodyModel::new(200.0, 1.0).unwrap(), Camera::new(W, H).unwrap());
    let mut evaluator = Evaluator::new(PefConfig::default()).unwrap();
    let mut projection = Projection::new(&camera);
    let radius = 3;
    let mut cases = 0;
    for facing in Facing::BOTH {
        for (i, truth) in walk(&model, &camera, facing, 36).iter().enumerate().step_by(5) {
            let observation = observe(&model, truth, &camera, facing);
            for (k, (ox, oy)) in [(0, 0), (2, -1), (-3, 2), (1, 3), (-2, -3)].into_iter().enumerate() {
                let mut start = *truth;
                (start.x, start.y) = (truth.x + f64::from(ox) + 0.3, truth.y + f64::from(oy) - 0.2);
                // Joints a few degrees off, as a constant-velocity prediction leaves them.
                for joint in Joint::ALL {
                    let off = [-4.0, 3.0, -2.0, 5.0, -3.0][(joint.index() + k + i) % 5];
                    start.set(joint, truth.get(joint) + off);
                }
                projection.draw(&model, &start, facing);
                evaluator.load(&projection);
                let r = i64::from(radius);
                let exhaustive = (-r..=r)
                    .flat_map(|dy| (-r..=r).map(move |dx| (dx, dy)))
                    .map(|shift| (shift, evaluator.body(&observation, &projection, shift).score))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .unwrap();
                let found = search_position(
                    &model,
                    &start,
                    facing,
                    radius,
                    &observation,
                    &mut projection,
                    &mut evaluator,
                );
                // The whole-pixel offset, and the sub-pixel V fit within half a pixel of it.
                let ((dx, dy), _) = exhaustive;
                let miss = ((found.x - start.x - dx as f64).abs(), (found.y - start.y - dy as f64).abs());
                assert!(miss.0 <= 0.5 && miss.1 <= 0.5, "{facing:?} frame {i} from ({ox}, {oy}): {miss:?}");
                cases += 1;
            }
        }
    }
    assert_eq!(cases, 2 * 8 * 5);
}
