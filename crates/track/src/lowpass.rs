//! A zero-lag Butterworth low-pass for the joint-angle curves: the filter gait laboratories run
//! over marker trajectories (Winter, *Biomechanics and Motor Control of Human Movement*, ch. 2),
//! designed and run as scipy's `butter(order, cutoff, fs=fps, output="sos")` and `sosfiltfilt`
//! do, which the tests check it against.
//!
//! The design: the analog prototype's poles `exp(iπ(2k + N + 1) / 2N)`, scaled to the cut-off
//! prewarped for the bilinear transform, `2 fs tan(π fc / fs)`, and mapped to the z-plane by
//! `z = (2 fs + s) / (2 fs − s)`; each pair of conjugate poles makes a second-order section
//! with its two zeros at −1 (a real pole, in an odd order, a first-order one), each section's
//! gain set to 1 at 0 Hz. Filtering: the signal extended at either end by its odd reflection,
//! run through the sections forward from their steady state for its first value, then backward
//! from that of the last, and the extension cut off again, so that the response is squared and
//! its phase cancels.

use nalgebra::Complex;
use thiserror::Error;

/// A low-pass that cannot be designed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LowpassError {
    /// The order is outside 1 to [`MAX_ORDER`].
    #[error("a Butterworth low-pass of order {order}: the order must be 1 to {MAX_ORDER}")]
    Order {
        /// The order asked for.
        order: usize,
    },
    /// The cut-off is not between 0 and half the sampling rate.
    #[error("a low-pass cut-off of {cutoff} Hz at {rate} samples/s: it must lie strictly between 0 and {} Hz", rate / 2.0)]
    Cutoff {
        /// The cut-off asked for, Hz.
        cutoff: f64,
        /// The sampling rate, samples per second.
        rate: f64,
    },
}

/// The highest order designed: beyond it the sections' poles crowd the unit circle and the
/// filter is numerically fragile (and no gait analysis uses one).
pub const MAX_ORDER: usize = 16;

/// One second-order section `(b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Section {
    b: [f64; 3],
    a: [f64; 2],
}

impl Section {
    /// The state (transposed direct form II) this section settles in under a constant input of 1.
    fn steady_state(&self) -> [f64; 2] {
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let (c0, c1) = (b1 - a1 * b0, b2 - a2 * b0);
        let det = 1.0 + a1 + a2;
        [(c0 + c1) / det, ((1.0 + a1) * c1 - a2 * c0) / det]
    }

    /// Its gain at 0 Hz.
    fn dc_gain(&self) -> f64 {
        self.b.iter().sum::<f64>() / (1.0 + self.a[0] + self.a[1])
    }
}

/// A Butterworth low-pass as second-order sections.
#[derive(Debug, Clone, PartialEq)]
pub struct Butterworth {
    sections: Vec<Section>,
}

impl Butterworth {
    /// The low-pass of `order` with its −3 dB point at `cutoff` Hz, for samples taken `rate`
    /// times a second.
    pub fn new(order: usize, cutoff: f64, rate: f64) -> Result<Butterworth, LowpassError> {
        if !(1..=MAX_ORDER).contains(&order) {
            return Err(LowpassError::Order { order });
        }
        if !(cutoff > 0.0 && rate.is_finite() && cutoff < rate / 2.0) {
            return Err(LowpassError::Cutoff { cutoff, rate });
        }
        let warped = 2.0 * rate * (std::f64::consts::PI * cutoff / rate).tan();
        let digital = |k: usize| {
            let angle = std::f64::consts::PI * (2 * k + order + 1) as f64 / (2 * order) as f64;
            let analog = Complex::from_polar(warped, angle);
            (2.0 * rate + analog) / (2.0 * rate - analog)
        };
        let mut sections: Vec<Section> = (0..order / 2)
            .map(|k| {
                let pole = digital(k);
                Section { b: [1.0, 2.0, 1.0], a: [-2.0 * pole.re, pole.norm_sqr()] }
            })
            .collect();
        if order % 2 == 1 {
            sections.push(Section { b: [1.0, 1.0, 0.0], a: [-digital(order / 2).re, 0.0] });
        }
        // as scipy orders them: the poles nearest the unit circle last
        sections.sort_by(|p, q| p.a[1].total_cmp(&q.a[1]));
        for section in &mut sections {
            let gain = section.dc_gain();
            section.b = section.b.map(|b| b / gain);
        }
        Ok(Butterworth { sections })
    }

    /// How many samples the signal is extended by at either end, at most: scipy's default for
    /// `sosfiltfilt`, three times the filter's taps.
    pub fn padding(&self) -> usize {
        3 * (2 * self.sections.len() + 1)
    }

    /// `signal` filtered forward and backward (zero lag), extended at either end by its odd
    /// reflection over [`Butterworth::padding`] samples, or all but one of them in a shorter
    /// signal. An empty signal stays empty.
    pub fn filtfilt(&self, signal: &[f64]) -> Vec<f64> {
        let n = signal.len();
        if n == 0 {
            return Vec::new();
        }
        let pad = self.padding().min(n - 1);
        let (first, last) = (signal[0], signal[n - 1]);
        let mut extended = Vec::with_capacity(n + 2 * pad);
        extended.extend((1..=pad).rev().map(|i| 2.0 * first - signal[i]));
        extended.extend_from_slice(signal);
        extended.extend((1..=pad).map(|i| 2.0 * last - signal[n - 1 - i]));
        self.run(&mut extended);
        extended.reverse();
        self.run(&mut extended);
        extended.reverse();
        extended.drain(..pad);
        extended.truncate(n);
        extended
    }

    /// Filters `samples` in place, each section started in its steady state for the first one.
    fn run(&self, samples: &mut [f64]) {
        let Some(&start) = samples.first() else { return };
        let mut level = start;
        for section in &self.sections {
            let [b0, b1, b2] = section.b;
            let [a1, a2] = section.a;
            let [mut z0, mut z1] = section.steady_state().map(|z| z * level);
            for x in samples.iter_mut() {
                let y = b0 * *x + z0;
                z0 = b1 * *x - a1 * y + z1;
                z1 = b2 * *x - a2 * y;
                *x = y;
            }
            level *= section.dc_gain();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIGNAL: [f64; 20] =
        [0.0, 1.0, 4.0, 9.0, 3.0, -2.0, 5.0, 5.0, 7.0, 1.0, 0.0, 2.0, 8.0, 3.0, 3.0, 1.0, 0.5, 2.5, 4.0, 6.0];

    fn close(got: &[f64], want: &[f64], tolerance: f64) {
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < tolerance, "{got:?}\nagainst scipy's\n{want:?}");
        }
    }

    #[test]
    fn the_design_is_scipys() {
        // scipy 1.17.1: butter(4, 6, fs=25, output="sos")
        let filter = Butterworth::new(4, 6.0, 25.0).unwrap();
        let want = [
            (
                [0.08267262046299348, 0.16534524092598696, 0.08267262046299348],
                [-0.06533681044003006, 0.04055215548149342],
            ),
            ([1.0, 2.0, 1.0], [-0.09087377369825422, 0.4472530945667702]),
        ];
        // scipy puts the whole gain in the first section; the product of the sections is the filter
        let gain: f64 = filter.sections.iter().map(|s| s.b[0]).product();
        assert!((gain - want[0].0[0]).abs() < 1e-15);
        for (section, (_, a)) in filter.sections.iter().zip(want) {
            close(&section.a, &a, 1e-15);
        }
    }

    #[test]
    fn filtering_forward_and_backward_is_scipys_sosfiltfilt() {
        // scipy 1.17.1: sosfiltfilt(butter(4, 6, fs=25, output="sos"), SIGNAL)
        let want = [
            0.00045377027094856137,
            2.1576354629809233,
            5.167675212606925,
            6.078678054638865,
            3.258074253348684,
            0.8169105397733976,
            2.6950964459365068,
            6.058422513393035,
            5.631730662786649,
            1.92188652585257,
            0.2373148962248851,
            2.6612181137646287,
            5.519526263638348,
            5.174586729801884,
            2.526389703237715,
            0.6367622217730051,
            0.802015879290138,
            2.297078028646065,
            4.154222436847484,
            5.997438433828457,
        ];
        close(&Butterworth::new(4, 6.0, 25.0).unwrap().filtfilt(&SIGNAL), &want, 1e-12);
        // a signal shorter than the padding: sosfiltfilt(..., SIGNAL[:5], padlen=4)
        let short = [
            -0.16184101599498396,
            2.2512423353734965,
            5.149485993000761,
            5.767077176693835,
            3.2735462077149107,
        ];
        close(&Butterworth::new(4, 6.0, 25.0).unwrap().filtfilt(&SIGNAL[..5]), &short, 1e-12);
    }

    #[test]
    fn an_odd_order_is_scipys_too() {
        // scipy 1.17.1: sosfiltfilt(butter(3, 2, fs=30, output="sos"), SIGNAL, padlen=15); scipy
        // splits the zeros between its sections otherwise, the filter being the same
        let filter = Butterworth::new(3, 2.0, 30.0).unwrap();
        assert_eq!(filter.padding(), 15);
        let want = [
            0.05688559429232259,
            1.1115990287872957,
            2.072495387479881,
            2.864678596642267,
            3.4439081025448837,
            3.7987912270295565,
            3.9427848482379177,
            3.9048080208703055,
            3.725221228704495,
            3.4544565057668786,
            3.14853296254732,
            2.8621839030902922,
            2.645616283991283,
            2.5467480278074097,
            2.6127537546568016,
            2.8842281790869913,
            3.3826466331696006,
            4.097950040295029,
            4.983287690886522,
            5.960178526385946,
        ];
        close(&filter.filtfilt(&SIGNAL), &want, 1e-12);
    }

    #[test]
    fn a_constant_passes_unchanged_and_short_signals_are_kept() {
        let filter = Butterworth::new(4, 6.0, 25.0).unwrap();
        for n in [1, 2, 3, 40] {
            close(&filter.filtfilt(&vec![17.5; n]), &vec![17.5; n], 1e-12);
        }
        assert!(filter.filtfilt(&[]).is_empty());
    }

    #[test]
    fn impossible_designs_are_refused() {
        assert_eq!(Butterworth::new(0, 6.0, 25.0), Err(LowpassError::Order { order: 0 }));
        assert_eq!(Butterworth::new(17, 6.0, 25.0), Err(LowpassError::Order { order: 17 }));
        for (cutoff, rate) in
            [(0.0, 25.0), (12.5, 25.0), (-1.0, 25.0), (f64::NAN, 25.0), (6.0, f64::INFINITY)]
        {
            assert!(Butterworth::new(4, cutoff, rate).is_err(), "{cutoff} Hz at {rate}");
        }
    }
}
