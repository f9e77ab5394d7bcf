//! The particle filter: a conjugate-normal posterior, systematic resampling's
//! counts, the effective sample size, quantiles, refusals, no allocation.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_alloc_count::{CountingAllocator, counted};
use gentlegrip_particle_filter::{FilterError, ParticleFilter};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Standard normal draws by Box–Muller from a SplitMix64 stream.
fn normals(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    let mut next = || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let (u, v) = (next().max(1e-300), next());
            (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        })
        .collect()
}

#[test]
fn a_normal_prior_and_normal_measurements_give_the_conjugate_posterior() {
    // θ ~ N(0, 1); y ~ N(θ, 1) with θ = 1.5; after n measurements the
    // posterior is N(Σy/(n + 1), 1/(n + 1)).
    let prior: Vec<[f64; 1]> = normals(20_000, 1).into_iter().map(|v| [v]).collect();
    let ys: Vec<f64> = normals(12, 2).into_iter().map(|e| 1.5 + e).collect();
    let mut filter = ParticleFilter::new(prior, 3).unwrap();
    let mut resampled = 0;
    for y in &ys {
        // No rejuvenation: the posterior stays exact up to Monte Carlo error.
        resampled += usize::from(
            filter
                .step(|t| -0.5 * (y - t[0]).powi(2), 1.0, 0.5, |_, _| {})
                .unwrap(),
        );
    }
    let n = ys.len() as f64;
    let want_mean = ys.iter().sum::<f64>() / (n + 1.0);
    let mean = filter.mean(|t| t[0]);
    let var = filter.mean(|t| (t[0] - mean).powi(2));
    assert!((mean - want_mean).abs() < 0.03, "{mean} vs {want_mean}");
    assert!(
        (var - 1.0 / (n + 1.0)).abs() < 0.02,
        "{var} vs {}",
        1.0 / (n + 1.0)
    );
    assert!(resampled >= 1, "the weights degenerated at least once");
}

#[test]
fn systematic_resampling_keeps_each_particle_about_n_w_times() {
    let particles: Vec<[f64; 1]> = (0..8).map(|i| [i as f64]).collect();
    let mut filter = ParticleFilter::new(particles, 7).unwrap();
    // Weights ∝ 2^(−i) for i < 4, none beyond.
    filter
        .update(
            |t| {
                if t[0] < 4.0 {
                    -(t[0]) * std::f64::consts::LN_2
                } else {
                    f64::NEG_INFINITY
                }
            },
            1.0,
        )
        .unwrap();
    let w: Vec<f64> = (0..8).map(|i| filter.weight(i)).collect();
    assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    assert!(
        (filter.effective_sample_size() - 1.0 / w.iter().map(|x| x * x).sum::<f64>()).abs() < 1e-9
    );
    filter.resample();
    for (i, wi) in w.iter().enumerate() {
        let count = filter
            .particles()
            .iter()
            .filter(|p| p[0] == i as f64)
            .count() as f64;
        let expected = 8.0 * wi;
        assert!(
            count >= expected.floor() && count <= expected.ceil(),
            "particle {i}: {count} vs {expected}"
        );
    }
    assert!((filter.effective_sample_size() - 8.0).abs() < 1e-9);
}

#[test]
fn quantiles_means_and_refusals() {
    let particles: Vec<[f64; 1]> = (1..=10).map(|i| [i as f64]).collect();
    let mut filter = ParticleFilter::new(particles, 1).unwrap();
    assert_eq!(filter.quantile(|t| t[0], 0.5), 5.0);
    assert_eq!(filter.quantile(|t| t[0], 0.0), 1.0);
    assert_eq!(filter.quantile(|t| t[0], 1.0), 10.0);
    // The same from values computed once, in particle order; a wrong count is NaN.
    let values: Vec<f64> = filter.particles().iter().map(|t| t[0]).collect();
    assert_eq!(filter.quantile_of(&values, 0.5), 5.0);
    assert!(filter.quantile_of(&values[1..], 0.5).is_nan());
    // Zero-weight particles are not quantiles: with 1 and 2 ruled out, the
    // smallest value is 3.
    let mut ruled_out = filter.clone();
    ruled_out
        .update(|t| if t[0] < 3.0 { f64::NEG_INFINITY } else { 0.0 }, 1.0)
        .unwrap();
    assert_eq!(ruled_out.quantile(|t| t[0], 0.0), 3.0);
    assert!(
        (ruled_out.mean(|t| if t[0] < 3.0 { f64::INFINITY } else { t[0] }) - 6.5).abs() < 1e-12
    );
    assert!((filter.mean(|t| t[0]) - 5.5).abs() < 1e-12);
    // Nothing explains the measurement: refused, weights untouched.
    let before = filter.weight(3);
    assert_eq!(
        filter.update(|_| f64::NEG_INFINITY, 1.0),
        Err(FilterError::Degenerate)
    );
    assert_eq!(
        filter.update(|_| f64::NAN, 1.0),
        Err(FilterError::Degenerate)
    );
    assert_eq!(filter.weight(3), before);
    assert!(matches!(
        filter.update(|_| 0.0, 0.0),
        Err(FilterError::Setting { .. })
    ));
    assert!(matches!(
        filter.step(|_| 0.0, 1.0, 1.5, |_, _| {}),
        Err(FilterError::Setting { .. })
    ));
    assert_eq!(
        ParticleFilter::<2>::new(Vec::new(), 0).err(),
        Some(FilterError::NoParticles)
    );
    assert_eq!(
        ParticleFilter::new(vec![[0.0, 1.0], [f64::NAN, 0.0]], 0).err(),
        Some(FilterError::NonFinite { index: 1 })
    );
}

#[test]
fn a_step_allocates_nothing() {
    let prior: Vec<[f64; 4]> = normals(4096, 5)
        .chunks(4)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect();
    let mut filter = ParticleFilter::new(prior, 9).unwrap();
    let mut resampled = 0;
    let (allocs, bytes) = counted(|| {
        for k in 0..50 {
            let y = 0.1 * k as f64;
            resampled += filter
                .step(
                    |t| -0.5 * (t[0] - y).powi(2),
                    0.5,
                    0.5,
                    |t, rng| {
                        use rand::RngExt;
                        t[0] += 0.01 * (rng.random::<f64>() - 0.5);
                    },
                )
                .map(usize::from)
                .unwrap();
            std::hint::black_box(filter.mean(|t| t[0]));
            std::hint::black_box(filter.quantile(|t| t[1], 0.9));
        }
    });
    assert_eq!((allocs, bytes), (0, 0));
    assert!(resampled > 0, "resampling ran inside the counted steps");
}
