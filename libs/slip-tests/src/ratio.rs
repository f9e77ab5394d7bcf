//! The force ratio |f_T| / |f_N| and the friction-cone test (paper 001 §III-B,
//! Algorithm 1 lines 14 and 25).

use gentlegrip_core::{BeliefValue, ContactEstimate};

/// |f_T| / |f_N| when the finger presses (f_N above `threshold_n`, newtons); `None`
/// otherwise. Never divides by zero or by a negative reading.
pub fn force_ratio(tangential_n: f64, normal_n: f64, threshold_n: f64) -> Option<f64> {
    (normal_n.is_finite() && tangential_n.is_finite() && normal_n > threshold_n.max(0.0))
        .then(|| tangential_n.abs() / normal_n)
}

/// |f_T| / |f_N| of a contact estimate written this tick, when it presses (see
/// [`force_ratio`]); `None` for an invalid estimate or no contact.
pub fn contact_ratio(c: &ContactEstimate, threshold_n: f64) -> Option<f64> {
    c.valid
        .then(|| force_ratio(c.tangential_n(), c.normal_n(), threshold_n))
        .flatten()
}

/// The friction-cone slip test (Algorithm 1 line 25): |f_T|/|f_N| ≥ μ_i, once μ_i is
/// known. False while μ_i is unknown or the finger forms no ratio.
pub fn outside_cone(c: &ContactEstimate, mu: Option<&BeliefValue>, threshold_n: f64) -> bool {
    matches!(
        (contact_ratio(c, threshold_n), mu.and_then(BeliefValue::get)),
        (Some(r), Some(m)) if r >= m
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use gentlegrip_core::Time;
    use nalgebra::Vector3;

    fn contact(ft: f64, fn_: f64) -> ContactEstimate {
        let mut c = ContactEstimate::default();
        c.set_force(Vector3::new(0.0, ft, fn_), 0.05);
        c
    }

    #[test]
    fn zero_or_negative_normal_force_forms_no_ratio() {
        assert_eq!(force_ratio(1.0, 0.0, 0.05), None);
        assert_eq!(force_ratio(1.0, -2.0, 0.05), None);
        assert_eq!(force_ratio(1.0, f64::NAN, 0.05), None);
        assert_eq!(force_ratio(1.0, 0.04, 0.05), None);
        assert_eq!(force_ratio(1.0, 2.0, 0.05), Some(0.5));
    }

    #[test]
    fn the_cone_needs_a_known_mu_and_a_ratio_at_or_above_it() {
        let mut mu = BeliefValue::default();
        assert!(
            !outside_cone(&contact(0.9, 1.0), Some(&mu), 0.05),
            "μ unknown"
        );
        mu.set(0.5, 0.0, Time::ZERO);
        assert!(
            outside_cone(&contact(0.5, 1.0), Some(&mu), 0.05),
            "on the cone"
        );
        assert!(!outside_cone(&contact(0.4, 1.0), Some(&mu), 0.05));
        assert!(
            !outside_cone(&contact(0.9, 0.0), Some(&mu), 0.05),
            "no contact"
        );
        assert!(
            !outside_cone(&ContactEstimate::default(), Some(&mu), 0.05),
            "invalid"
        );
        assert!(
            !outside_cone(&contact(0.9, 1.0), None, 0.05),
            "no finger entry"
        );
    }
}
