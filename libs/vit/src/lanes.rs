//! Reductions in eight independent lanes: a sum or maximum carried in one
//! chain through every value makes the loop wait on each operation's
//! latency and keeps it scalar (floating-point addition is not associative,
//! so the compiler may not split the chain itself).

/// `op` folded over `values` in eight lanes, then across them.
#[inline(always)]
pub(crate) fn fold(values: &[f32], init: f32, op: impl Fn(f32, f32) -> f32) -> f32 {
    fold_map(values, init, |v| v, op)
}

/// `op` folded over `map(v)` for each of `values`, in eight lanes.
#[inline(always)]
pub(crate) fn fold_map(
    values: &[f32],
    init: f32,
    map: impl Fn(f32) -> f32,
    op: impl Fn(f32, f32) -> f32,
) -> f32 {
    let mut acc = [init; 8];
    let chunks = values.chunks_exact(8);
    let rest = chunks.remainder();
    for c in chunks {
        for (a, v) in acc.iter_mut().zip(c) {
            *a = op(*a, map(*v));
        }
    }
    for (a, v) in acc.iter_mut().zip(rest) {
        *a = op(*a, map(*v));
    }
    acc.into_iter().fold(init, op)
}

/// Σ map(a_i, b_i) in eight lanes; `a` and `b` as long as each other.
#[inline(always)]
pub(crate) fn dot(a: &[f32], b: &[f32], map: impl Fn(f32, f32) -> f32) -> f32 {
    debug_assert_eq!(a.len(), b.len());
    let mut acc = [0.0f32; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for ((s, u), v) in acc.iter_mut().zip(x).zip(y) {
            *s += map(*u, *v);
        }
    }
    for ((s, u), v) in acc.iter_mut().zip(ra).zip(rb) {
        *s += map(*u, *v);
    }
    acc.into_iter().sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folds_equal_the_plain_ones_at_every_length() {
        for n in 0..20 {
            let v: Vec<f32> = (0..n).map(|i| (i as f32 * 0.37).sin()).collect();
            let w: Vec<f32> = (0..n).map(|i| i as f32 * 0.5).collect();
            let sum: f32 = v.iter().sum();
            assert!((fold(&v, 0.0, |a, b| a + b) - sum).abs() < 1e-5);
            let max = v.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            assert_eq!(fold(&v, f32::NEG_INFINITY, f32::max), max);
            let sq: f32 = v.iter().map(|x| x * x).sum();
            assert!((fold_map(&v, 0.0, |x| x * x, |a, b| a + b) - sq).abs() < 1e-5);
            let d: f32 = v.iter().zip(&w).map(|(a, b)| a * b).sum();
            assert!((dot(&v, &w, |a, b| a * b) - d).abs() < 1e-4);
        }
    }
}
