//! The PEF's constants, in one place.

use gaitrs_body::LimbClass;

use crate::error::PefError;

/// The constants of the pose evaluation function (method.md §4; the paper's Eq. 2–7).
///
/// Lengths are in pixels. The paper gives α for arms and legs and no value for μ and ρ; ours
/// are stated with each field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PefConfig {
    /// μ, Eq. (2): a boundary pixel's matching error is `min(‖F_i‖, μ)`, and μ where no edge
    /// lies within μ along its normal. Ours: 10 px, a tenth of a leg at 200 px stature.
    pub mu: f64,
    /// ρ, Eq. (4): each spring's pull is clipped to this length. Ours: 4 px.
    pub rho: f64,
    /// α for the arms, Eq. (6)–(7): the paper's 0.6.
    pub alpha_arm: f64,
    /// α for the legs: the paper's 0.8.
    pub alpha_leg: f64,
    /// α for the torso, neck and head, which the paper does not give. Ours: 0.8, as the legs:
    /// a large region the silhouette covers reliably.
    pub alpha_trunk: f64,
    /// α for the whole body, used by the global position search. Ours: 0.7, between the arms'
    /// and the legs' values, the legs weighing most in a walker's silhouette.
    pub alpha_body: f64,
}

impl Default for PefConfig {
    fn default() -> Self {
        PefConfig { mu: 10.0, rho: 4.0, alpha_arm: 0.6, alpha_leg: 0.8, alpha_trunk: 0.8, alpha_body: 0.7 }
    }
}

/// The largest μ the observation's step maps can hold.
pub const MAX_MU: f64 = 120.0;

impl PefConfig {
    /// Checks every field lies in its valid range.
    pub fn validate(&self) -> Result<(), PefError> {
        let check = |name, value: f64, min, max| {
            if value.is_finite() && (min..=max).contains(&value) {
                Ok(())
            } else {
                Err(PefError::BadConfig { name, value, min, max })
            }
        };
        check("mu", self.mu, 1.0, MAX_MU)?;
        check("rho", self.rho, 0.0, MAX_MU)?;
        for (name, alpha) in [
            ("alpha_arm", self.alpha_arm),
            ("alpha_leg", self.alpha_leg),
            ("alpha_trunk", self.alpha_trunk),
            ("alpha_body", self.alpha_body),
        ] {
            check(name, alpha, 0.0, 1.0)?;
        }
        Ok(())
    }

    /// α for a part of the given limb class.
    pub fn alpha(&self, class: LimbClass) -> f64 {
        match class {
            LimbClass::Arm => self.alpha_arm,
            LimbClass::Leg => self.alpha_leg,
            LimbClass::Trunk => self.alpha_trunk,
        }
    }
}
