//! The matrix products the forward spends its time in, y ← y + X W over a
//! block of rows (the tokens).
//!
//! W is packed once ([`PackedWeights`]: panels of [`PANEL`] columns, each
//! panel's rows contiguous), so the inner loop reads it as one stream. The
//! register tile is BLIS's for 16-register AVX2 machines: up to 6 rows × 16
//! columns of y in twelve 8-lane registers; per inner value two loads of W,
//! six broadcasts of X (one a row) and twelve fused multiply–adds. The inner dimension goes
//! in blocks of [`K_BLOCK`] values so a panel's block (16 KiB) stays in L1
//! while every row block passes over it. Rows are split into blocks of 5 or 6
//! (50 tokens: 5·6 + 4·5; from about 25 rows up no block is thinner than 5),
//! not a thin remainder block that would leave the FMA units waiting on
//! latency.
//!
//! Chosen at run time ([`Kernel`], the LSTM's: a library cannot assume the
//! `target-cpu` its users build with): AVX2 + FMA with intrinsics, or a
//! portable tile the compiler vectorises for whatever the crate was built for.
//! AVX-512 CPUs run the AVX2 tile: the former 8 × 32 AVX-512 tile over
//! unpacked W reached about 55 GFLOPS, and an AVX-512 tile over packed
//! panels waits for a machine with AVX-512 to be measured and tested on
//! (docs/design-notes.md, paper 002's speed).

pub use gentlegrip_lstm_step::Kernel;

/// Columns of a packed panel (two AVX2 registers).
pub const PANEL: usize = 16;
/// Largest row block of a register tile (12 of the 16 AVX2 registers).
const MAX_ROWS: usize = 6;
/// Inner values per cache block (a panel's block: 256 × 16 floats, 16 KiB).
const K_BLOCK: usize = 256;

/// A k × n matrix packed for the products: `data[(p · k + i) · PANEL + j]` is
/// W[i][p · PANEL + j], zero past column n.
#[derive(Debug, Clone, PartialEq)]
pub struct PackedWeights {
    k: usize,
    n: usize,
    data: Vec<f32>,
}

impl PackedWeights {
    /// A zero k × n matrix, storage for later [`Self::fill`]s. Allocates.
    pub fn zeros(k: usize, n: usize) -> Self {
        PackedWeights {
            k,
            n,
            data: vec![0.0; k * n.div_ceil(PANEL) * PANEL],
        }
    }

    /// Pack a row-major [k][n] matrix (a shorter slice reads as zeros past
    /// its end). Allocates.
    pub fn of(w: &[f32], k: usize, n: usize) -> Self {
        let mut p = Self::zeros(k, n);
        p.fill(|i, j| w.get(i * n + j).copied().unwrap_or(0.0));
        p
    }

    /// Overwrite every element W[i][j] with `value(i, j)`, i < k, j < n.
    /// Real-time safe: no allocation.
    #[inline(always)]
    pub fn fill(&mut self, mut value: impl FnMut(usize, usize) -> f32) {
        let k = self.k;
        if k == 0 {
            return;
        }
        for (p, panel) in self.data.chunks_exact_mut(k * PANEL).enumerate() {
            let c0 = p * PANEL;
            let width = PANEL.min(self.n - c0);
            for (i, row) in panel.chunks_exact_mut(PANEL).enumerate() {
                for (j, v) in row[..width].iter_mut().enumerate() {
                    *v = value(i, c0 + j);
                }
            }
        }
    }

    /// W[i][j] ← `src[i · stride + j]`: W's rows read out of a larger
    /// row-major matrix (the attention's values out of the q, k, v rows).
    /// Rows past `src`'s end read as zeros. Real-time safe.
    pub fn fill_rows(&mut self, src: &[f32], stride: usize) {
        let (k, n) = (self.k, self.n);
        if k == 0 {
            return;
        }
        for (p, panel) in self.data.chunks_exact_mut(k * PANEL).enumerate() {
            let c0 = p * PANEL;
            let width = PANEL.min(n - c0);
            for (i, row) in panel.chunks_exact_mut(PANEL).enumerate() {
                match src.get(i * stride + c0..i * stride + c0 + width) {
                    Some(s) => row[..width].copy_from_slice(s),
                    None => row[..width].fill(0.0),
                }
            }
        }
    }

    /// W[i][j] ← `src[j · stride + i]`: the transpose of a block of a
    /// larger row-major matrix (the attention's keys out of the q, k, v
    /// rows), read a source row at a time. Values past `src`'s end read as
    /// zeros. Real-time safe.
    pub fn fill_transposed(&mut self, src: &[f32], stride: usize) {
        let (k, n) = (self.k, self.n);
        for j in 0..n {
            let (panel, col) = (j / PANEL, j % PANEL);
            let column = &mut self.data[panel * k * PANEL..][..k * PANEL];
            let row = src.get(j * stride..j * stride + k);
            for (i, slot) in column.iter_mut().skip(col).step_by(PANEL).enumerate() {
                *slot = row.map_or(0.0, |r| r[i]);
            }
        }
    }

    /// Rows (the inner dimension of a product).
    pub fn k(&self) -> usize {
        self.k
    }

    /// Columns.
    pub fn n(&self) -> usize {
        self.n
    }

    /// W[i][j], zero out of range.
    pub fn get(&self, i: usize, j: usize) -> f32 {
        if i >= self.k || j >= self.n {
            return 0.0;
        }
        self.data[((j / PANEL) * self.k + i) * PANEL + j % PANEL]
    }
}

/// One product's operands: X is `rows` rows of W's k values, row r starting
/// at `x[r · x_stride]`; y is `rows` rows of W's n values, row r starting at
/// `y[r · y_stride]` (strides let a head read q out of the q, k, v rows and
/// write its output into its columns of the attention output).
#[derive(Debug)]
pub struct Operands<'a> {
    /// X.
    pub x: &'a [f32],
    /// Distance between X's rows.
    pub x_stride: usize,
    /// W.
    pub w: &'a PackedWeights,
    /// y, accumulated into.
    pub y: &'a mut [f32],
    /// Distance between y's rows.
    pub y_stride: usize,
    /// Rows of X and y.
    pub rows: usize,
}

impl Operands<'_> {
    /// Whether every row the product reads or writes is inside its slice
    /// (in checked arithmetic: a stride near `usize::MAX` must not wrap
    /// around into a pass).
    fn fits(&self) -> bool {
        let (k, n) = (self.w.k, self.w.n);
        let span = |stride: usize, width: usize| {
            (self.rows - 1)
                .checked_mul(stride)
                .and_then(|v| v.checked_add(width))
        };
        self.rows == 0
            || (self.x_stride >= k
                && self.y_stride >= n
                && span(self.x_stride, k).is_some_and(|e| e <= self.x.len())
                && span(self.y_stride, n).is_some_and(|e| e <= self.y.len()))
    }
}

/// y ← y + X W on `kernel` (a kernel this CPU lacks runs the portable one).
/// Operands whose rows do not fit their slices leave y untouched. Real-time
/// safe: no allocation.
pub fn accumulate(kernel: Kernel, op: Operands<'_>) {
    if !op.fits() || op.rows == 0 || op.w.k == 0 || op.w.n == 0 {
        return;
    }
    match kernel {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: run only where this CPU has AVX2 and FMA (std caches the check).
        Kernel::Avx2Fma if Kernel::detect() == Kernel::Avx2Fma => unsafe { product_avx2(op) },
        _ => product_portable(op),
    }
}

/// Row blocks of at most [`MAX_ROWS`], sized as evenly as they can be.
fn row_blocks(rows: usize) -> impl Iterator<Item = (usize, usize)> {
    let blocks = rows.div_ceil(MAX_ROWS).max(1);
    let (base, extra) = (rows / blocks, rows % blocks);
    (0..blocks).scan(0, move |start, b| {
        let len = base + usize::from(b < extra);
        let r0 = *start;
        *start += len;
        Some((r0, len))
    })
}

/// `$tile::<R>($args)` for a row block of `$len` rows, R its const twin.
macro_rules! by_rows {
    ($len:expr, $tile:ident, ($($arg:expr),*)) => {
        match $len {
            6 => $tile::<6>($($arg),*),
            5 => $tile::<5>($($arg),*),
            4 => $tile::<4>($($arg),*),
            3 => $tile::<3>($($arg),*),
            2 => $tile::<2>($($arg),*),
            _ => $tile::<1>($($arg),*),
        }
    };
}

/// The loop nest both kernels share: inner blocks, then panels, then row
/// blocks; `tile(r0, rows, c0, width, k0, kb)` does the tile of rows
/// r0..r0 + rows and columns c0..c0 + width over inner values k0..k0 + kb.
#[inline(always)]
fn product(
    w: &PackedWeights,
    rows: usize,
    mut tile: impl FnMut(usize, usize, usize, usize, usize, usize),
) {
    let (k, n) = (w.k, w.n);
    let mut k0 = 0;
    while k0 < k {
        let kb = K_BLOCK.min(k - k0);
        for c0 in (0..n).step_by(PANEL) {
            for (r0, len) in row_blocks(rows) {
                tile(r0, len, c0, PANEL.min(n - c0), k0, kb);
            }
        }
        k0 += kb;
    }
}

/// The portable tile: R × 16 accumulators in arrays the compiler keeps in
/// vector registers.
#[inline(always)]
fn tile_portable<const R: usize>(
    op: &mut Operands<'_>,
    r0: usize,
    c0: usize,
    width: usize,
    k0: usize,
    kb: usize,
) {
    let k = op.w.k;
    let mut acc = [[0.0f32; PANEL]; R];
    for (r, a) in acc.iter_mut().enumerate() {
        let y = &op.y[(r0 + r) * op.y_stride + c0..][..width];
        a[..width].copy_from_slice(y);
    }
    let panel = &op.w.data[((c0 / PANEL) * k + k0) * PANEL..][..kb * PANEL];
    for (i, wrow) in panel.chunks_exact(PANEL).enumerate() {
        for (r, a) in acc.iter_mut().enumerate() {
            let xv = op.x[(r0 + r) * op.x_stride + k0 + i];
            for (av, wv) in a.iter_mut().zip(wrow) {
                *av += xv * wv;
            }
        }
    }
    for (r, a) in acc.iter().enumerate() {
        op.y[(r0 + r) * op.y_stride + c0..][..width].copy_from_slice(&a[..width]);
    }
}

fn product_portable(mut op: Operands<'_>) {
    let (w, rows) = (op.w, op.rows);
    product(w, rows, |r0, len, c0, width, k0, kb| {
        by_rows!(len, tile_portable, (&mut op, r0, c0, width, k0, kb))
    });
}

/// One R × 16 tile on AVX2 + FMA over the inner values k0..k0 + kb.
///
/// # Safety
/// The CPU has AVX2 and FMA; `op` fits ([`Operands::fits`]), r0 + R ≤ rows,
/// c0 < n, k0 + kb ≤ k.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn tile_avx2<const R: usize>(
    op: &mut Operands<'_>,
    r0: usize,
    c0: usize,
    width: usize,
    k0: usize,
    kb: usize,
) {
    use std::arch::x86_64::{
        __m256, _mm256_broadcast_ss, _mm256_fmadd_ps, _mm256_loadu_ps, _mm256_setzero_ps,
        _mm256_storeu_ps,
    };
    let k = op.w.k;
    // A partial panel (the last, when n is not a multiple of 16) goes through
    // a full-width copy so the loads and stores stay 16 wide.
    let mut edge = [[0.0f32; PANEL]; R];
    let mut acc: [[__m256; 2]; R] = [[_mm256_setzero_ps(); 2]; R];
    for (r, a) in acc.iter_mut().enumerate() {
        let y = &op.y[(r0 + r) * op.y_stride + c0..][..width];
        let src = if width == PANEL {
            y.as_ptr()
        } else {
            edge[r][..width].copy_from_slice(y);
            edge[r].as_ptr()
        };
        // SAFETY: `src` holds 16 floats: two loads of 8.
        unsafe {
            a[0] = _mm256_loadu_ps(src);
            a[1] = _mm256_loadu_ps(src.add(8));
        }
    }
    let panel = &op.w.data[((c0 / PANEL) * k + k0) * PANEL..][..kb * PANEL];
    let (x0, stride) = (r0 * op.x_stride + k0, op.x_stride);
    // X's R rows, checked once so the loop needs no bounds checks.
    let x = &op.x[x0..x0 + (R - 1) * stride + kb];
    let xp = x.as_ptr();
    for (i, wrow) in panel.chunks_exact(PANEL).enumerate() {
        // SAFETY: `wrow` holds 16 floats; row r's value i is at r · stride + i
        // < (R − 1) · stride + kb = x.len().
        unsafe {
            let w0 = _mm256_loadu_ps(wrow.as_ptr());
            let w1 = _mm256_loadu_ps(wrow.as_ptr().add(8));
            for (r, a) in acc.iter_mut().enumerate() {
                let xv = _mm256_broadcast_ss(&*xp.add(r * stride + i));
                a[0] = _mm256_fmadd_ps(xv, w0, a[0]);
                a[1] = _mm256_fmadd_ps(xv, w1, a[1]);
            }
        }
    }
    for (r, a) in acc.iter().enumerate() {
        let y = &mut op.y[(r0 + r) * op.y_stride + c0..][..width];
        let full = width == PANEL;
        let dst = if full {
            y.as_mut_ptr()
        } else {
            edge[r].as_mut_ptr()
        };
        // SAFETY: `dst` holds 16 floats: two stores of 8.
        unsafe {
            _mm256_storeu_ps(dst, a[0]);
            _mm256_storeu_ps(dst.add(8), a[1]);
        }
        if !full {
            y.copy_from_slice(&edge[r][..width]);
        }
    }
}

/// # Safety
/// The CPU has AVX2 and FMA; `op` fits.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn product_avx2(mut op: Operands<'_>) {
    let (w, rows) = (op.w, op.rows);
    // SAFETY (every arm): the caller's CPU and fit; `product` keeps each tile
    // inside rows, n and k.
    product(w, rows, |r0, len, c0, width, k0, kb| unsafe {
        by_rows!(len, tile_avx2, (&mut op, r0, c0, width, k0, kb))
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(i: usize, m: usize) -> f32 {
        ((i * m) % 17) as f32 / 17.0 - 0.5
    }

    /// Every kernel gives the plain product, over shapes with partial
    /// panels, remainder rows, several inner blocks, and strided rows.
    #[test]
    fn every_kernel_gives_the_plain_product_with_tails_and_strides() {
        for (rows, k, n, pad) in [
            (1, 3, 5, 0),
            (4, 256, 32, 0),
            (9, 300, 70, 3),
            (50, 513, 128, 0),
            (50, 64, 50, 7),
            (13, 1, 16, 1),
        ] {
            let (xs, ys) = (k + pad, n + pad);
            let x: Vec<f32> = (0..rows * xs).map(|i| value(i, 37)).collect();
            let w: Vec<f32> = (0..k * n).map(|i| value(i, 11)).collect();
            let packed = PackedWeights::of(&w, k, n);
            let start: Vec<f32> = (0..rows * ys).map(|i| value(i, 5)).collect();
            let mut want = start.clone();
            for r in 0..rows {
                for c in 0..n {
                    want[r * ys + c] += (0..k).map(|i| x[r * xs + i] * w[i * n + c]).sum::<f32>();
                }
            }
            for kernel in [Kernel::Portable, Kernel::Avx2Fma] {
                let mut y = start.clone();
                accumulate(
                    kernel,
                    Operands {
                        x: &x,
                        x_stride: xs,
                        w: &packed,
                        y: &mut y,
                        y_stride: ys,
                        rows,
                    },
                );
                let d = y
                    .iter()
                    .zip(&want)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f32::max);
                assert!(d < 1e-3, "{kernel:?} {rows}×{k}×{n} (+{pad}): {d}");
            }
        }
    }

    /// Row blocks cover every row once, each of at most six rows, and none
    /// is thinner than the others by more than one.
    #[test]
    fn row_blocks_are_even_and_cover_every_row() {
        for rows in 1..40 {
            let blocks: Vec<_> = row_blocks(rows).collect();
            assert_eq!(blocks.iter().map(|b| b.1).sum::<usize>(), rows);
            assert!(blocks.windows(2).all(|w| w[0].0 + w[0].1 == w[1].0));
            let (lo, hi) = blocks
                .iter()
                .fold((usize::MAX, 0), |(lo, hi), b| (lo.min(b.1), hi.max(b.1)));
            assert!(hi <= MAX_ROWS && hi - lo <= 1, "{rows}: {blocks:?}");
        }
        assert_eq!(
            row_blocks(50).map(|b| b.1).collect::<Vec<_>>(),
            [6, 6, 6, 6, 6, 5, 5, 5, 5]
        );
    }

    #[test]
    fn packing_by_rows_and_by_transpose_reads_the_source_matrix() {
        // A 5 × 20 matrix read out of a source of 40 rows × 9 columns.
        let (k, n, stride) = (5, 20, 9);
        let src: Vec<f32> = (0..40 * stride).map(|i| i as f32).collect();
        let mut rows = PackedWeights::zeros(k, n);
        rows.fill_rows(&src, stride);
        let mut t = PackedWeights::zeros(k, n);
        t.fill_transposed(&src, stride);
        for i in 0..k {
            for j in 0..n {
                assert_eq!(rows.get(i, j), src[i * stride + j]);
                assert_eq!(t.get(i, j), src[j * stride + i]);
            }
        }
        // A source too short reads as zeros, and nothing past n is written.
        let mut short = PackedWeights::zeros(k, n);
        short.fill_transposed(&src[..3 * stride], stride);
        assert_eq!(short.get(0, 2), src[2 * stride]);
        assert_eq!(short.get(0, 3), 0.0);
        assert_eq!(t.get(0, n), 0.0);
    }

    #[test]
    fn a_stride_that_would_wrap_around_does_not_fit() {
        let w = PackedWeights::of(&[1.0; 2], 1, 2);
        let mut y = vec![7.0f32; 2];
        accumulate(
            Kernel::detect(),
            Operands {
                x: &[1.0],
                x_stride: 1 << 63,
                w: &w,
                y: &mut y,
                y_stride: 2,
                rows: 3,
            },
        );
        assert_eq!(y, [7.0; 2]);
        // k = 0 packs and multiplies nothing, and does not panic.
        let mut empty = PackedWeights::zeros(0, 4);
        empty.fill(|_, _| 1.0);
        empty.fill_rows(&[], 4);
        empty.fill_transposed(&[], 4);
    }

    #[test]
    fn operands_that_do_not_fit_leave_y_untouched() {
        let w = PackedWeights::of(&[1.0; 6], 2, 3);
        let mut y = vec![7.0f32; 6];
        accumulate(
            Kernel::detect(),
            Operands {
                x: &[1.0; 3],
                x_stride: 2,
                w: &w,
                y: &mut y,
                y_stride: 3,
                rows: 2,
            },
        );
        assert_eq!(y, [7.0; 6]);
    }
}
