//! The two loops one LSTM step spends its time in, written so the compiler can
//! vectorise them: a vector–matrix product that keeps a block of outputs in
//! registers while it walks the inputs, and the gate activations over contiguous
//! arrays with a branch-free exponential (libm's `expf`/`tanhf` are calls the
//! compiler cannot vectorise; they were 60 % of a window's time).
//!
//! Each kernel is generic over `FMA`: with fused multiply–add the products and
//! the polynomial use `mul_add` (one rounding, one instruction); without it they
//! use a separate multiply and add, because `mul_add` then falls back to a libm call.

/// Outputs kept in registers at once: eight 8-wide vectors under AVX2, enough
/// independent accumulators to cover the latency of the fused multiply–add.
const BLOCK: usize = 64;

#[inline(always)]
fn madd<const FMA: bool>(a: f32, b: f32, c: f32) -> f32 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

/// y ← y + x W, with W row-major `[x.len()][y.len()]`.
#[inline(always)]
pub fn accumulate<const FMA: bool>(x: &[f32], w: &[f32], y: &mut [f32]) {
    let n = y.len();
    if n == 0 {
        return;
    }
    let mut start = 0;
    while start + BLOCK <= n {
        let mut acc = [0.0f32; BLOCK];
        acc.copy_from_slice(&y[start..start + BLOCK]);
        for (xi, row) in x.iter().zip(w.chunks_exact(n)) {
            for (a, wv) in acc.iter_mut().zip(&row[start..start + BLOCK]) {
                *a = madd::<FMA>(*xi, *wv, *a);
            }
        }
        y[start..start + BLOCK].copy_from_slice(&acc);
        start += BLOCK;
    }
    if start < n {
        let tail = &mut y[start..];
        for (xi, row) in x.iter().zip(w.chunks_exact(n)) {
            for (a, wv) in tail.iter_mut().zip(&row[start..]) {
                *a = madd::<FMA>(*xi, *wv, *a);
            }
        }
    }
}

/// e^x to about 2 ulp for x in [-87, 88], clamped outside (e^-87 ≈ 1.6e-38,
/// e^88 ≈ 1.7e38: the logistic and tanh below saturate long before). Range
/// reduction x = n ln 2 + r with |r| ≤ ln2 / 2 (ln 2 split in two parts so n ln 2
/// is exact), a degree-6 polynomial for e^r (Cephes `expf` coefficients), and
/// 2^n built in the exponent bits. No branches, so it vectorises.
#[inline(always)]
pub fn exp<const FMA: bool>(x: f32) -> f32 {
    // Adding 1.5·2^23 rounds to the nearest integer in the low mantissa bits.
    const ROUND: f32 = 12_582_912.0;
    const LN2_HI: f32 = 0.693_359_4;
    const LN2_LO: f32 = -2.121_944_4e-4;
    let x = x.clamp(-87.0, 88.0);
    let t = madd::<FMA>(x, std::f32::consts::LOG2_E, ROUND);
    let n = t - ROUND;
    let r = madd::<FMA>(-n, LN2_LO, madd::<FMA>(-n, LN2_HI, x));
    let mut p = 1.987_569_1e-4;
    p = madd::<FMA>(p, r, 1.398_199_9e-3);
    p = madd::<FMA>(p, r, 8.333_452e-3);
    p = madd::<FMA>(p, r, 4.166_579_6e-2);
    p = madd::<FMA>(p, r, 1.666_666_5e-1);
    p = madd::<FMA>(p, r, 0.5);
    let er = madd::<FMA>(p, r * r, r) + 1.0;
    // n as an integer: the bits of t minus those of ROUND (both share one exponent).
    let k = (t.to_bits() as i32).wrapping_sub(ROUND.to_bits() as i32);
    er * f32::from_bits(((k + 127) << 23) as u32)
}

/// The logistic 1 / (1 + e^-x), exactly 0 below x = −30 (σ(−30) ≈ 9e-14).
/// Why: otherwise a saturated gate yields subnormal floats (down to 6e-39), and
/// every operation that produces or reads a subnormal takes a slow microcode
/// path on x86 (a saturated network ran 2–7× slower); the clamp keeps even the
/// discarded quotient normal. libm's version reaches 0 through e^x = ∞.
#[inline(always)]
pub fn sigmoid<const FMA: bool>(x: f32) -> f32 {
    let s = 1.0 / (1.0 + exp::<FMA>((-x).min(30.0)));
    if x < -30.0 { 0.0 } else { s }
}

/// tanh x = 2 σ(2x) − 1 (absolute error below 3e-7; near 0 the relative error
/// grows, which no later step amplifies: every use multiplies or adds it).
#[inline(always)]
pub fn tanh<const FMA: bool>(x: f32) -> f32 {
    2.0 * sigmoid::<FMA>(2.0 * x) - 1.0
}

/// One LSTM cell update from the gate pre-activations `gates` = [i | f | g | o]
/// (each `c.len()` wide): c ← σ(f) c + σ(i) tanh(g), h ← σ(o) tanh(c).
#[inline(always)]
pub fn cell<const FMA: bool>(gates: &[f32], c: &mut [f32], h: &mut [f32]) {
    let n = c.len();
    let (i, rest) = gates.split_at(n);
    let (f, rest) = rest.split_at(n);
    let (g, o) = rest.split_at(n);
    for ((((c, h), i), f), (g, o)) in c
        .iter_mut()
        .zip(h.iter_mut())
        .zip(i)
        .zip(f)
        .zip(g.iter().zip(o))
    {
        let next = madd::<FMA>(sigmoid::<FMA>(*f), *c, sigmoid::<FMA>(*i) * tanh::<FMA>(*g));
        // A cell that decays towards 0 is flushed there before its products
        // turn subnormal (see `sigmoid`); 1e-20 is far below any effect on h.
        *c = if next.abs() < 1e-20 { 0.0 } else { next };
        *h = sigmoid::<FMA>(*o) * tanh::<FMA>(*c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f32, b: f32) -> f32 {
        (a - b).abs() / (b.abs() * f32::EPSILON)
    }

    #[test]
    fn exp_is_within_a_few_ulp_of_libm() {
        let mut worst = [0.0f32; 2];
        for k in -86_990..=87_990 {
            let x = k as f32 * 1e-3;
            let want = x.exp();
            worst[0] = worst[0].max(ulps(exp::<false>(x), want));
            worst[1] = worst[1].max(ulps(exp::<true>(x), want));
        }
        assert!(worst[0] <= 3.0 && worst[1] <= 3.0, "worst ulp {worst:?}");
    }

    #[test]
    fn exp_saturates_instead_of_overflowing() {
        assert!(exp::<false>(200.0).is_finite() && exp::<false>(200.0) > 1e38);
        assert!(exp::<false>(-200.0) >= 0.0 && exp::<false>(-200.0) < 1e-37);
        assert_eq!(sigmoid::<false>(-200.0), 0.0);
        assert_eq!(sigmoid::<true>(-31.0), 0.0);
        assert!(sigmoid::<false>(-29.0) > 0.0);
        assert_eq!(sigmoid::<false>(200.0), 1.0);
        assert_eq!(tanh::<true>(50.0), 1.0);
        assert_eq!(tanh::<true>(-50.0), -1.0);
    }

    #[test]
    fn tanh_and_sigmoid_match_libm() {
        for k in -20_000..=20_000 {
            let x = k as f32 * 1e-3;
            assert!((tanh::<false>(x) - x.tanh()).abs() < 3e-7, "tanh {x}");
            let s = 1.0 / (1.0 + (-x).exp());
            assert!((sigmoid::<true>(x) - s).abs() < 2.5e-7, "sigmoid {x}");
        }
    }

    #[test]
    fn product_matches_the_plain_loop_for_any_width() {
        for n in [1, 7, 64, 100, 256] {
            let m = 23;
            let x: Vec<f32> = (0..m).map(|i| (i as f32 * 0.37).sin()).collect();
            let w: Vec<f32> = (0..m * n).map(|i| (i as f32 * 0.11).cos()).collect();
            let mut want: Vec<f32> = (0..n).map(|j| j as f32).collect();
            let mut got = [want.clone(), want.clone()];
            for (i, xi) in x.iter().enumerate() {
                for j in 0..n {
                    want[j] += xi * w[i * n + j];
                }
            }
            accumulate::<false>(&x, &w, &mut got[0]);
            accumulate::<true>(&x, &w, &mut got[1]);
            for g in &got {
                for (a, b) in g.iter().zip(&want) {
                    assert!((a - b).abs() < 1e-4, "width {n}: {a} vs {b}");
                }
            }
        }
    }
}
