//! The matrix product the forward spends its time in, y ← y + X W over a
//! block of rows (the tokens), written so the compiler vectorises it: the
//! inner dimension in blocks that keep W's slice in cache, and a tile of
//! 4 rows × 32 outputs held in registers while it walks the block. Compiled
//! for AVX-512, for AVX2 + FMA and portably, chosen at run time ([`Kernel`]):
//! a library cannot assume the `target-cpu` its users build with.

/// Rows of a register tile under AVX2 (4 × 32 floats: 16 of its 16 vector registers)
/// and portably.
const TILE_ROWS: usize = 4;
/// Rows of a register tile under AVX-512 (8 × 32 floats: 16 of its 32
/// registers, written with intrinsics: the compiler's own vectorisation of the
/// generic tile reached about 30 GFLOPS).
const TILE_ROWS_512: usize = 8;
/// Outputs of a register tile.
const TILE_COLS: usize = 32;
/// Inner values per cache block (256 rows of W: 128 KiB at 128 outputs).
const K_BLOCK: usize = 256;

/// The instruction set the product runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Kernel {
    /// Whatever the crate was compiled for (SSE2 on a default x86-64 build).
    Portable,
    /// x86-64 AVX2 with fused multiply–add, 8 lanes.
    Avx2Fma,
    /// x86-64 AVX-512F, 16 lanes.
    Avx512,
}

impl Kernel {
    /// The fastest kernel this CPU supports (checked at run time).
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx512f")
                && std::is_x86_feature_detected!("avx2")
                && std::is_x86_feature_detected!("fma")
            {
                return Kernel::Avx512;
            }
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                return Kernel::Avx2Fma;
            }
        }
        Kernel::Portable
    }
}

#[inline(always)]
fn madd<const FMA: bool>(a: f32, b: f32, c: f32) -> f32 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

/// y ← y + X W: X [rows][k], W [k][n], y [rows][n], all row-major.
#[inline(always)]
fn gemm<const FMA: bool, const R: usize>(
    x: &[f32],
    w: &[f32],
    y: &mut [f32],
    rows: usize,
    k: usize,
    n: usize,
) {
    let mut k0 = 0;
    while k0 < k {
        let kb = K_BLOCK.min(k - k0);
        let mut r0 = 0;
        while r0 < rows {
            let rb = R.min(rows - r0);
            let mut c0 = 0;
            while c0 < n {
                let cb = TILE_COLS.min(n - c0);
                if rb == R && cb == TILE_COLS {
                    let mut acc = [[0.0f32; TILE_COLS]; R];
                    for (r, a) in acc.iter_mut().enumerate() {
                        a.copy_from_slice(&y[(r0 + r) * n + c0..][..TILE_COLS]);
                    }
                    for i in k0..k0 + kb {
                        let wrow = &w[i * n + c0..i * n + c0 + TILE_COLS];
                        for (r, a) in acc.iter_mut().enumerate() {
                            let xv = x[(r0 + r) * k + i];
                            for (av, wv) in a.iter_mut().zip(wrow) {
                                *av = madd::<FMA>(xv, *wv, *av);
                            }
                        }
                    }
                    for (r, a) in acc.iter().enumerate() {
                        y[(r0 + r) * n + c0..][..TILE_COLS].copy_from_slice(a);
                    }
                } else {
                    for r in r0..r0 + rb {
                        for i in k0..k0 + kb {
                            let xv = x[r * k + i];
                            let wrow = &w[i * n + c0..][..cb];
                            for (yv, wv) in y[r * n + c0..][..cb].iter_mut().zip(wrow) {
                                *yv = madd::<FMA>(xv, *wv, *yv);
                            }
                        }
                    }
                }
                c0 += cb;
            }
            r0 += rb;
        }
        k0 += kb;
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn gemm_avx2_fma(x: &[f32], w: &[f32], y: &mut [f32], rows: usize, k: usize, n: usize) {
    gemm::<true, TILE_ROWS>(x, w, y, rows, k, n);
}

/// y ← y + X W over the rows `rows` and columns `cols` of y, inner values
/// `ks`: the edges the register tiles leave.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // the three ranges and the matrices' shapes
fn edge<const FMA: bool>(
    x: &[f32],
    w: &[f32],
    y: &mut [f32],
    k: usize,
    n: usize,
    rows: std::ops::Range<usize>,
    cols: std::ops::Range<usize>,
    ks: std::ops::Range<usize>,
) {
    if cols.is_empty() {
        return;
    }
    for r in rows {
        for i in ks.clone() {
            let xv = x[r * k + i];
            let wrow = &w[i * n + cols.start..i * n + cols.end];
            for (yv, wv) in y[r * n + cols.start..r * n + cols.end].iter_mut().zip(wrow) {
                *yv = madd::<FMA>(xv, *wv, *yv);
            }
        }
    }
}

/// One 8 × 32 tile of y (rows r0.., columns c0..) over the inner values
/// `ks`, in sixteen AVX-512 registers.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[allow(clippy::too_many_arguments)] // the matrices, their shapes and the tile's place
fn tile_avx512(
    x: &[f32],
    w: &[f32],
    y: &mut [f32],
    k: usize,
    n: usize,
    r0: usize,
    c0: usize,
    ks: std::ops::Range<usize>,
) {
    use std::arch::x86_64::{_mm512_fmadd_ps, _mm512_loadu_ps, _mm512_set1_ps, _mm512_storeu_ps};
    const R: usize = TILE_ROWS_512;
    let mut acc = [[std::arch::x86_64::_mm512_setzero_ps(); 2]; R];
    for (r, a) in acc.iter_mut().enumerate() {
        let row = &y[(r0 + r) * n + c0..][..TILE_COLS];
        // SAFETY: `row` holds 32 floats: two loads of 16.
        unsafe {
            a[0] = _mm512_loadu_ps(row.as_ptr());
            a[1] = _mm512_loadu_ps(row[16..].as_ptr());
        }
    }
    for i in ks {
        let wrow = &w[i * n + c0..][..TILE_COLS];
        // SAFETY: `wrow` holds 32 floats: two loads of 16.
        let (w0, w1) = unsafe {
            (
                _mm512_loadu_ps(wrow.as_ptr()),
                _mm512_loadu_ps(wrow[16..].as_ptr()),
            )
        };
        for (r, a) in acc.iter_mut().enumerate() {
            let xv = _mm512_set1_ps(x[(r0 + r) * k + i]);
            a[0] = _mm512_fmadd_ps(xv, w0, a[0]);
            a[1] = _mm512_fmadd_ps(xv, w1, a[1]);
        }
    }
    for (r, a) in acc.iter().enumerate() {
        let row = &mut y[(r0 + r) * n + c0..][..TILE_COLS];
        // SAFETY: `row` holds 32 floats: two stores of 16.
        unsafe {
            _mm512_storeu_ps(row.as_mut_ptr(), a[0]);
            _mm512_storeu_ps(row[16..].as_mut_ptr(), a[1]);
        }
    }
}

/// The product with 8 × 32 AVX-512 register tiles and FMA edges.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
fn gemm_avx512(x: &[f32], w: &[f32], y: &mut [f32], rows: usize, k: usize, n: usize) {
    let (full_rows, full_cols) = (
        rows / TILE_ROWS_512 * TILE_ROWS_512,
        n / TILE_COLS * TILE_COLS,
    );
    let mut k0 = 0;
    while k0 < k {
        let ks = k0..k0 + K_BLOCK.min(k - k0);
        for r0 in (0..full_rows).step_by(TILE_ROWS_512) {
            for c0 in (0..full_cols).step_by(TILE_COLS) {
                tile_avx512(x, w, y, k, n, r0, c0, ks.clone());
            }
        }
        edge::<true>(x, w, y, k, n, 0..full_rows, full_cols..n, ks.clone());
        edge::<true>(x, w, y, k, n, full_rows..rows, 0..n, ks.clone());
        k0 = ks.end;
    }
}

/// y ← y + X W on `kernel` (X [rows][k], W [k][n], y [rows][n]); the slices
/// must hold at least those sizes. Real-time safe.
pub fn accumulate(
    kernel: Kernel,
    x: &[f32],
    w: &[f32],
    y: &mut [f32],
    rows: usize,
    k: usize,
    n: usize,
) {
    if x.len() < rows * k || w.len() < k * n || y.len() < rows * n {
        return;
    }
    match kernel {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: run only where this CPU has AVX-512F, AVX2 and FMA (std caches the check).
        Kernel::Avx512 if Kernel::detect() == Kernel::Avx512 => unsafe {
            gemm_avx512(x, w, y, rows, k, n)
        },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: run only where this CPU has AVX2 and FMA.
        Kernel::Avx2Fma | Kernel::Avx512 if Kernel::detect() != Kernel::Portable => unsafe {
            gemm_avx2_fma(x, w, y, rows, k, n)
        },
        _ => gemm::<false, TILE_ROWS>(x, w, y, rows, k, n),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kernel_gives_the_plain_product_with_and_without_tails() {
        for (rows, k, n) in [(1, 3, 5), (4, 256, 32), (9, 300, 70), (50, 513, 128)] {
            let x: Vec<f32> = (0..rows * k)
                .map(|i| ((i * 37) % 17) as f32 / 17.0 - 0.5)
                .collect();
            let w: Vec<f32> = (0..k * n)
                .map(|i| ((i * 11) % 13) as f32 / 13.0 - 0.5)
                .collect();
            let mut want = vec![0.25f32; rows * n];
            for r in 0..rows {
                for c in 0..n {
                    want[r * n + c] += (0..k).map(|i| x[r * k + i] * w[i * n + c]).sum::<f32>();
                }
            }
            for kernel in [Kernel::Portable, Kernel::Avx2Fma, Kernel::Avx512] {
                let mut y = vec![0.25f32; rows * n];
                accumulate(kernel, &x, &w, &mut y, rows, k, n);
                let d = y
                    .iter()
                    .zip(&want)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f32::max);
                assert!(d < 1e-3, "{kernel:?} {rows}×{k}×{n}: {d}");
            }
        }
    }
}
