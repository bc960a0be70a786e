//! The alternative the paper argues against: a particle filter over the whole pose, as
//! CONDENSATION (Isard & Blake 1998) does and, with several layers, the annealed particle filter
//! of Deutscher et al. (2000). The paper's claim (Sec. 1, 5.2, 6.5) is that force-driven
//! refinement reaches comparable accuracy at a far smaller cost; `benchmarks/refiner_cost.py`
//! runs both behind the same [`crate::Tracker`] and PEF to measure it.
//!
//! Each frame the particles, carried from the last one (or all at the pose to start from),
//! are moved by the motion of the last two frames (Eq. 8–9) and spread by Gaussian noise:
//! `spread` degrees on every joint angle, a third of that in pixels on the position. Each layer
//! weighs every particle by `exp(−β S)` with the whole-body S, β chosen so that half the
//! particles survive (the effective sample size is N / 2, Deutscher's survival rate α = 0.5,
//! which needs no scale for S), resamples them systematically and, but for the last layer,
//! spreads them again by half as much as before. The pose is the weighted mean of the last.

use gaitrs_body::{BodyModel, Facing, JOINT_COUNT, Joint, Pose, Projection};
use gaitrs_pef::{Evaluator, Observation};
use rand::SeedableRng;
use rand::rngs::SmallRng;
use rand_distr::{Distribution, StandardNormal};

/// How the particle filter samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampling {
    /// Particles, N.
    pub particles: usize,
    /// Layers per frame: 1 is CONDENSATION, more anneal.
    pub layers: u32,
    /// The noise on each joint angle, degrees; a third of it in pixels on the position.
    pub spread: f64,
}

/// A particle filter's cloud of poses, carried from frame to frame.
#[derive(Debug, Clone)]
pub struct ParticleFilter {
    particles: Vec<Pose>,
    drawn: Vec<Pose>,
    weights: Vec<f64>,
    scores: Vec<f64>,
    rng: SmallRng,
}

impl ParticleFilter {
    /// An empty filter, its random numbers seeded with `seed` (the same seed, the same run).
    pub fn new(seed: u64) -> ParticleFilter {
        ParticleFilter {
            particles: Vec::new(),
            drawn: Vec::new(),
            weights: Vec::new(),
            scores: Vec::new(),
            rng: SmallRng::seed_from_u64(seed),
        }
    }

    /// Forgets the cloud: the next frame starts from the pose it is given.
    pub fn clear(&mut self) {
        self.particles.clear();
    }

    /// One frame: the cloud (or, without one, `start`) moved by `motion` (per-frame change of
    /// the pose, position and angles), then the layers. Returns the weighted mean pose.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        start: &Pose,
        motion: &Pose,
        sampling: Sampling,
        model: &BodyModel,
        facing: Facing,
        observation: &Observation,
        (projection, evaluator): (&mut Projection, &mut Evaluator),
    ) -> Pose {
        let n = sampling.particles.max(1);
        if self.particles.len() != n {
            self.particles = vec![*start; n];
        } else {
            for particle in &mut self.particles {
                particle.x += motion.x;
                particle.y += motion.y;
                for joint in Joint::ALL {
                    particle.set(joint, particle.get(joint) + motion.get(joint));
                }
            }
        }
        let mut spread = sampling.spread;
        for layer in 0..sampling.layers.max(1) {
            self.diffuse(spread);
            self.scores.clear();
            for particle in &self.particles {
                projection.draw(model, particle, facing);
                evaluator.load(projection);
                self.scores.push(evaluator.body(observation, projection, (0, 0)).score);
            }
            self.weigh();
            if layer + 1 < sampling.layers.max(1) {
                self.resample();
                spread /= 2.0;
            }
        }
        let estimate = self.mean();
        self.resample();
        estimate
    }

    /// Spreads every particle by Gaussian noise, within the joints' ranges of motion.
    fn diffuse(&mut self, spread: f64) {
        let rng = &mut self.rng;
        let mut noise = || -> f64 { StandardNormal.sample(rng) };
        for particle in &mut self.particles {
            particle.x += noise() * spread / 3.0;
            particle.y += noise() * spread / 3.0;
            for joint in Joint::ALL {
                let (min, max) = joint.motion_range();
                particle.set(joint, (particle.get(joint) + noise() * spread).clamp(min, max));
            }
        }
    }

    /// Weights `exp(−β (S − S_min))`, normalized, with β found by bisection so that the
    /// effective sample size `1 / Σ w²` is half the particles.
    fn weigh(&mut self) {
        let least = self.scores.iter().copied().fold(f64::INFINITY, f64::min);
        let n = self.scores.len() as f64;
        let weights = |beta: f64, weights: &mut Vec<f64>| {
            weights.clear();
            weights.extend(self.scores.iter().map(|s| (-beta * (s - least)).exp()));
            let sum: f64 = weights.iter().sum();
            weights.iter_mut().for_each(|w| *w /= sum);
            1.0 / weights.iter().map(|w| w * w).sum::<f64>()
        };
        let (mut low, mut high) = (0.0, 1.0e7);
        for _ in 0..60 {
            let beta = 0.5 * (low + high);
            if weights(beta, &mut self.weights) > n / 2.0 {
                low = beta;
            } else {
                high = beta;
            }
        }
        weights(low, &mut self.weights);
    }

    /// Systematic resampling: N particles drawn in proportion to their weights with one
    /// random offset, then weighted equally.
    fn resample(&mut self) {
        let n = self.particles.len();
        let offset: f64 = rand::Rng::random::<f64>(&mut self.rng) / n as f64;
        self.drawn.clear();
        let (mut i, mut cumulative) = (0, self.weights[0]);
        for k in 0..n {
            let target = offset + k as f64 / n as f64;
            while cumulative < target && i + 1 < n {
                i += 1;
                cumulative += self.weights[i];
            }
            self.drawn.push(self.particles[i]);
        }
        std::mem::swap(&mut self.particles, &mut self.drawn);
        self.weights.iter_mut().for_each(|w| *w = 1.0 / n as f64);
    }

    /// The weighted mean pose.
    fn mean(&self) -> Pose {
        let mut mean = Pose { x: 0.0, y: 0.0, angles: [0.0; JOINT_COUNT] };
        for (particle, &w) in self.particles.iter().zip(&self.weights) {
            mean.x += w * particle.x;
            mean.y += w * particle.y;
            for (angle, &a) in mean.angles.iter_mut().zip(&particle.angles) {
                *angle += w * a;
            }
        }
        mean
    }
}
