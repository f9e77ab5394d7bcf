/// Number of polynomial features of three inputs up to degree 3 (including the constant).
pub const FEATURES: usize = 20;

/// 1, x, y, z, x², xy, xz, y², yz, z², x³, x²y, x²z, xy², xyz, xz², y³, y²z, yz², z³.
/// Real-time safe (no allocation).
pub fn cubic_features(v: [f64; 3]) -> [f64; FEATURES] {
    let [x, y, z] = v;
    [
        1.0,
        x,
        y,
        z,
        x * x,
        x * y,
        x * z,
        y * y,
        y * z,
        z * z,
        x * x * x,
        x * x * y,
        x * x * z,
        x * y * y,
        x * y * z,
        x * z * z,
        y * y * y,
        y * y * z,
        y * z * z,
        z * z * z,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_monomial_up_to_degree_three_once() {
        let f = cubic_features([2.0, 3.0, 5.0]);
        let mut sorted = f.to_vec();
        sorted.sort_by(f64::total_cmp);
        sorted.dedup();
        // 2^a 3^b 5^c are distinct for distinct (a, b, c): all 20 monomials differ.
        assert_eq!(sorted.len(), FEATURES);
        assert_eq!(f[14], 30.0);
    }
}
