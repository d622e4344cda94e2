//! `atan2`, bit for bit the `libm` crate's (musl's, after FreeBSD), without
//! its data-dependent branches, and several at once. Not a mechanism of the
//! paper: the steering angles of section 3.2 (food point, map search, the
//! nearest agent's bearing) are each an `atan2`, and there musl's branches
//! and its one long chain of dependent operations were a tenth of the step.
//!
//! musl's `atan` reduces |x| to one of five intervals, then runs one
//! polynomial. The interval changes from call to call, so its branches are
//! mispredicted. Here the interval's index selects the coefficients of the
//! reduction `(a·x − b)/(c + d·x)`, and each formula is musl's one, operation
//! for operation:
//!
//! | interval of \|x\| | musl | a, b, c, d |
//! |---|---|---|
//! | below 0.4375 | x | 1, 0, 1, 0 |
//! | below 0.6875 | (2x − 1)/(2 + x) | 2, 1, 2, 1 |
//! | below 1.1875 | (x − 1)/(x + 1) | 1, 1, 1, 1 |
//! | below 2.4375 | (x − 1.5)/(1 + 1.5x) | 1, 1.5, 1, 1.5 |
//! | beyond | −1/x | 0, 1, 0, 1 |
//!
//! Each product by 1 or 0, each sum with 0, and the division by 1 is exact,
//! so the reduced argument has musl's bits, and the rest follows. Rare
//! arguments (zeros, infinities, NaN, extreme ratios, and |x| below 2⁻²⁷ or
//! from 2⁶⁶) take musl's own code. [`atan2_lanes`] runs up to four in
//! vector lanes ([`crate::index::wide`]), where masks on the interval's
//! edges select the coefficients in place of the table. Tests compare both
//! with musl's on millions of arguments, in every lane width.

// The constants are musl's, digit for digit, so that they can be checked
// against its source.
#![allow(clippy::excessive_precision, clippy::approx_constant)]

/// atan(0.5), atan(1), atan(1.5), atan(∞), high parts, after a 0 for the
/// first interval (musl's constants).
const ATANHI: [f64; 5] = [
    0.0,
    4.63647609000806093515e-01,
    7.85398163397448278999e-01,
    9.82793723247329054082e-01,
    1.57079632679489655800e+00,
];

/// The low parts.
const ATANLO: [f64; 5] = [
    0.0,
    2.26987774529616870924e-17,
    3.06161699786838301793e-17,
    1.39033110312309984516e-17,
    6.12323399573676603587e-17,
];

/// The reductions' coefficients `[a, b, c, d]`, interval by interval.
const REDUCE: [[f64; 4]; 5] = [
    [1.0, 0.0, 1.0, 0.0],
    [2.0, 1.0, 2.0, 1.0],
    [1.0, 1.0, 1.0, 1.0],
    [1.0, 1.5, 1.0, 1.5],
    [0.0, 1.0, 0.0, 1.0],
];

/// The polynomial's coefficients (musl's `aT`).
const AT: [f64; 11] = [
    3.33333333333329318027e-01,
    -1.99999999998764832476e-01,
    1.42857142725034663711e-01,
    -1.11111104054623557880e-01,
    9.09088713343650656196e-02,
    -7.69187620504482999495e-02,
    6.66107313738753120669e-02,
    -5.83357013379057348645e-02,
    4.97687799461593236017e-02,
    -3.65315727442169155270e-02,
    1.62858201153657823623e-02,
];

const PI: f64 = 3.1415926535897931160E+00;
const PI_LO: f64 = 1.2246467991473531772E-16;

/// The high 32 bits of |x|.
#[inline]
fn high(x: f64) -> u32 {
    (x.to_bits() >> 32) as u32 & 0x7fff_ffff
}

/// `libm::atan(t)` for `t ≥ 0` with 2⁻²⁷ ≤ t < 2⁶⁶, without branches.
#[inline]
fn atan_core(t: f64) -> f64 {
    let ix = high(t);
    // The interval: musl's thresholds, on the same high word.
    let id = usize::from(ix >= 0x3fdc_0000)
        + usize::from(ix >= 0x3fe6_0000)
        + usize::from(ix >= 0x3ff3_0000)
        + usize::from(ix >= 0x4003_8000);
    let [a, b, c, d] = REDUCE[id];
    let x = (a * t - b) / (c + d * t);
    let z = x * x;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    // musl: x − x·(s1 + s2) in the first interval, which is this with
    // zeros for the constants (−(p − x) is x − p, to the bit).
    ATANHI[id] - (x * (s1 + s2) - ATANLO[id] - x)
}

/// Whether `atan2(y, x)` is an ordinary case for [`atan_core`]: finite,
/// non-zero, x ≠ 1, |y/x| below about 2⁶⁴ and, for x < 0, above about 2⁻⁶⁴,
/// and |y/x| within [2⁻²⁷, 2⁶⁶).
#[inline]
fn ordinary(y: f64, x: f64, t: f64) -> bool {
    let (ix, iy, it) = (high(x), high(y), high(t));
    x != 0.0
        && y != 0.0
        && ix < 0x7ff0_0000
        && iy < 0x7ff0_0000
        && x != 1.0
        && iy <= ix + (64 << 20)
        && (x > 0.0 || ix <= iy + (64 << 20))
        && (0x3e40_0000..0x4410_0000).contains(&it)
}

/// The quadrant's turn of [`atan2`]: `z = atan(|y/x|)` moved to y's sign
/// and, for x < 0, to the far side.
#[inline]
fn place(z: f64, y: f64, x: f64) -> f64 {
    // musl's (z − π_lo) − π for y < 0 is −(π − (z − π_lo)), to the bit.
    let r = if x < 0.0 { PI - (z - PI_LO) } else { z };
    r.copysign(y)
}

/// `libm::atan2(y, x)`, to the bit.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    let t = (y / x).abs();
    if ordinary(y, x, t) {
        place(atan_core(t), y, x)
    } else {
        libm::atan2(y, x)
    }
}

/// The most lanes [`atan2_lanes`] takes at once.
pub const LANES: usize = 4;

/// `libm::atan2(y[k], x[k])` for every lane `k` (at most [`LANES`]), to
/// the bit, the lanes' operations side by side in vector lanes
/// ([`crate::index::wide`]); the rare arguments take musl's own code.
/// A lane whose arguments pass plain comparisons in the lanes (normal
/// magnitudes within 2^±200, a ratio within 2⁶³, not x = 1) is ordinary
/// and turned to its quadrant there too; only the others are checked one
/// by one.
#[inline(always)]
pub fn atan2_lanes<const N: usize>(y: [f64; N], x: [f64; N]) -> [f64; N] {
    atan2_lanes_by(y, x, Dispatched)
}

/// [`atan2_lanes`] in the lanes of `simd`, for a caller already dispatched.
#[inline(always)]
pub fn atan2_lanes_in<S: pulp::Simd, const N: usize>(
    simd: S,
    y: [f64; N],
    x: [f64; N],
) -> [f64; N] {
    atan2_lanes_by(y, x, In(simd))
}

/// How [`atan2_lanes_by`] runs its lanes: not a closure, since one shared
/// by several instantiations of its caller is left out of line, and its
/// intrinsics with it.
trait RunLanes {
    fn run(self, lanes: AtanLanes) -> ([[f64; LANES]; 4], f64);
}

/// Dispatched to the widest lanes the CPU has.
struct Dispatched;

impl RunLanes for Dispatched {
    #[inline(always)]
    fn run(self, lanes: AtanLanes) -> ([[f64; LANES]; 4], f64) {
        crate::index::wide::arch().dispatch(lanes)
    }
}

/// In the lanes of a caller already dispatched.
struct In<S>(S);

impl<S: pulp::Simd> RunLanes for In<S> {
    #[inline(always)]
    fn run(self, lanes: AtanLanes) -> ([[f64; LANES]; 4], f64) {
        pulp::WithSimd::with_simd(lanes, self.0)
    }
}

/// [`atan2_lanes`], its lanes run by `lanes`.
#[inline(always)]
fn atan2_lanes_by<const N: usize>(y: [f64; N], x: [f64; N], lanes: impl RunLanes) -> [f64; N] {
    const { assert!(N <= LANES) };
    // Unused lanes take an ordinary stand-in.
    let (mut ys, mut xs) = ([1.0; LANES], [2.0; LANES]);
    ys[..N].copy_from_slice(&y);
    xs[..N].copy_from_slice(&x);
    let ([t, z, placed, plain], plain_lanes) = lanes.run(AtanLanes { y: ys, x: xs });
    // Almost always every lane is plain: the placed results as they stand.
    if plain_lanes == LANES as f64 {
        return std::array::from_fn(|k| placed[k]);
    }
    std::array::from_fn(|k| {
        if plain[k] != 0.0 {
            placed[k]
        } else if ordinary(y[k], x[k], t[k]) {
            place(z[k], y[k], x[k])
        } else {
            libm::atan2(y[k], x[k])
        }
    })
}

/// Bounds of |x| and |y| within which a lane's [`ordinary`] follows from
/// plain comparisons: normal and far from overflow, so that scaling by
/// 2⁶³ is exact and adds 63 to the high word's exponent.
const PLAIN_LOW: f64 = 1.0 / (1u128 << 100) as f64 / (1u128 << 100) as f64;
const PLAIN_HIGH: f64 = 1.0 / PLAIN_LOW;
/// 2⁶³: |y| ≤ 2⁶³·|x| gives `iy ≤ ix + (63 << 20)`, within [`ordinary`]'s
/// `iy ≤ ix + (64 << 20)` (and the same with x and y swapped).
const TWO_63: f64 = 9_223_372_036_854_775_808.0;

/// The value of `row` for each lane's interval, from the nested masks
/// `t ≥ edge` of the four edges (the lanes' `REDUCE`, `ATANHI` or `ATANLO`).
#[inline(always)]
fn pick<S: pulp::Simd>(simd: S, m: [S::m64s; 4], row: [f64; 5]) -> S::f64s {
    let k = |v: f64| simd.splat_f64s(v);
    let low = simd.select_f64s(m[0], k(row[1]), k(row[0]));
    let mid = simd.select_f64s(m[1], k(row[2]), low);
    let high = simd.select_f64s(m[2], k(row[3]), mid);
    simd.select_f64s(m[3], k(row[4]), high)
}

/// `c[0] + w·(c[1] + w·(… + w·c[N−1]))`, from the innermost term out, as
/// [`atan_core`] writes its two sums.
#[inline(always)]
fn horner<S: pulp::Simd, const N: usize>(simd: S, w: S::f64s, c: [f64; N]) -> S::f64s {
    let mut acc = simd.splat_f64s(c[N - 1]);
    for &c in c[..N - 1].iter().rev() {
        acc = simd.add_f64s(simd.splat_f64s(c), simd.mul_f64s(w, acc));
    }
    acc
}

/// [`atan2_lanes`]' arguments, for [`pulp::Arch::dispatch`].
struct AtanLanes {
    y: [f64; LANES],
    x: [f64; LANES],
}

impl pulp::WithSimd for AtanLanes {
    /// Each lane's `t = |y/x|` and `atan_core(t)`; then, where 1 follows
    /// in the last, the lane is ordinary by plain comparisons (a stricter
    /// test than [`ordinary`]'s, which decides where it does not), and the
    /// third is the lane's [`place`]d result.
    type Output = ([[f64; LANES]; 4], f64);

    /// [`atan_core`] in lanes: the interval's masks select the reduction's
    /// coefficients and atan's high and low parts in place of the table
    /// look-ups (the thresholds on the high word are thresholds on the
    /// non-negative value), and every formula is the same, operation for
    /// operation. A lane whose `t` is not ordinary computes nonsense that
    /// [`atan2_lanes`] throws away.
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> ([[f64; LANES]; 4], f64) {
        let mut out = [[0.0; LANES]; 4];
        // The plain lanes' count (each flag 0 or 1, so the sum is exact).
        let mut plain_lanes = simd.splat_f64s(0.0);
        let [t_out, z_out, placed_out, plain_out] = &mut out;
        let ((ys, odd), (xs, _)) = (S::as_simd_f64s(&self.y), S::as_simd_f64s(&self.x));
        // Every lane width pulp offers divides four.
        debug_assert!(odd.is_empty());
        let (ts, _) = S::as_mut_simd_f64s(t_out);
        let (zs, _) = S::as_mut_simd_f64s(z_out);
        let (ps, _) = S::as_mut_simd_f64s(placed_out);
        let (ks, _) = S::as_mut_simd_f64s(plain_out);
        let outs = ts
            .iter_mut()
            .zip(zs.iter_mut())
            .zip(ps.iter_mut().zip(ks.iter_mut()));
        for (((t_out, z_out), (placed_out, plain_out)), (&y, &x)) in outs.zip(ys.iter().zip(xs)) {
            // (`x` names the reduced argument below, as in musl.)
            let (y_in, x_in) = (y, x);
            let t = simd.abs_f64s(simd.div_f64s(y, x));
            let edge = |high: u64| simd.splat_f64s(f64::from_bits(high << 32));
            let m = [
                simd.greater_than_or_equal_f64s(t, edge(0x3fdc_0000)),
                simd.greater_than_or_equal_f64s(t, edge(0x3fe6_0000)),
                simd.greater_than_or_equal_f64s(t, edge(0x3ff3_0000)),
                simd.greater_than_or_equal_f64s(t, edge(0x4003_8000)),
            ];
            // REDUCE's columns: a = c and b = d in every interval.
            let a = pick(simd, m, [1.0, 2.0, 1.0, 1.0, 0.0]);
            let b = pick(simd, m, [0.0, 1.0, 1.0, 1.5, 1.0]);
            let num = simd.sub_f64s(simd.mul_f64s(a, t), b);
            let x = simd.div_f64s(num, simd.add_f64s(a, simd.mul_f64s(b, t)));
            let z = simd.mul_f64s(x, x);
            let w = simd.mul_f64s(z, z);
            let s1 = simd.mul_f64s(
                z,
                horner(simd, w, [AT[0], AT[2], AT[4], AT[6], AT[8], AT[10]]),
            );
            let s2 = simd.mul_f64s(w, horner(simd, w, [AT[1], AT[3], AT[5], AT[7], AT[9]]));
            let tail = simd.sub_f64s(
                simd.sub_f64s(
                    simd.mul_f64s(x, simd.add_f64s(s1, s2)),
                    pick(simd, m, ATANLO),
                ),
                x,
            );
            let z = simd.sub_f64s(pick(simd, m, ATANHI), tail);
            *t_out = t;
            *z_out = z;
            // `place`: for x < 0, π − (z − π_lo); then y's sign (z > 0).
            let zero = simd.splat_f64s(0.0);
            let x_neg = simd.less_than_f64s(x_in, zero);
            let far = simd.sub_f64s(
                simd.splat_f64s(PI),
                simd.sub_f64s(z, simd.splat_f64s(PI_LO)),
            );
            let r = simd.select_f64s(x_neg, far, z);
            *placed_out = simd.select_f64s(simd.less_than_f64s(y_in, zero), simd.neg_f64s(r), r);
            // `ordinary`, by comparisons that imply it.
            let (ax, ay) = (simd.abs_f64s(x_in), simd.abs_f64s(y_in));
            let within = |a| {
                simd.and_m64s(
                    simd.greater_than_or_equal_f64s(a, simd.splat_f64s(PLAIN_LOW)),
                    simd.less_than_or_equal_f64s(a, simd.splat_f64s(PLAIN_HIGH)),
                )
            };
            let scaled = |a| simd.mul_f64s(a, simd.splat_f64s(TWO_63));
            let ratio = simd.and_m64s(
                simd.less_than_or_equal_f64s(ay, scaled(ax)),
                simd.or_m64s(
                    simd.greater_than_f64s(x_in, zero),
                    simd.less_than_or_equal_f64s(ax, scaled(ay)),
                ),
            );
            let t_in = simd.and_m64s(
                simd.greater_than_or_equal_f64s(t, edge(0x3e40_0000)),
                simd.less_than_f64s(t, edge(0x4410_0000)),
            );
            let plain = simd.and_m64s(
                simd.and_m64s(within(ax), within(ay)),
                simd.and_m64s(ratio, t_in),
            );
            // x = 1 is musl's own case.
            let one = simd.equal_f64s(x_in, simd.splat_f64s(1.0));
            let flag = simd.select_f64s(plain, simd.splat_f64s(1.0), zero);
            *plain_out = simd.select_f64s(one, zero, flag);
            plain_lanes = simd.add_f64s(plain_lanes, *plain_out);
        }
        (out, simd.reduce_sum_f64s(plain_lanes))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// A float of random sign and bits over a range of binary exponents.
    fn any(rng: &mut impl Rng, exp: std::ops::Range<i32>) -> f64 {
        let m: f64 = rng.random_range(1.0..2.0);
        let e = rng.random_range(exp);
        let s = if rng.random_bool(0.5) { -1.0 } else { 1.0 };
        s * m * 2f64.powi(e)
    }

    #[test]
    fn equals_libm_to_the_bit() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let same = |y: f64, x: f64| {
            let (a, b) = (atan2(y, x), libm::atan2(y, x));
            assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "atan2({y:e}, {x:e}) = {a:e}, libm {b:e}"
            );
        };
        // Ordinary steering vectors: coordinates of a field.
        for _ in 0..1_000_000 {
            let (y, x) = (
                rng.random_range(-300.0..300.0),
                rng.random_range(-300.0..300.0),
            );
            same(y, x);
        }
        // Every interval's edges, and ratios near them.
        for t in [
            0.4375,
            0.6875,
            1.1875,
            2.4375,
            2f64.powi(-27),
            2f64.powi(66),
        ] {
            for k in -3i64..=3 {
                let t = f64::from_bits((t.to_bits() as i64 + k) as u64);
                for (y, x) in [(t, 1.0), (-t, 1.0), (t, -1.0), (-t, -1.0), (1.0, 1.0 / t)] {
                    same(y, x);
                    same(y * 3.0, x * 3.0);
                }
            }
        }
        // Any magnitudes, extreme ratios included.
        for _ in 0..1_000_000 {
            same(any(&mut rng, -80..80), any(&mut rng, -80..80));
        }
        for _ in 0..100_000 {
            same(any(&mut rng, -1074..1024), any(&mut rng, -1074..1024));
        }
        // Zeros, ones, infinities, NaN, subnormals.
        let special = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            f64::MAX,
            f64::MIN,
        ];
        for &y in &special {
            for &x in &special {
                same(y, x);
            }
            same(y, 2.5);
            same(2.5, y);
        }
    }

    #[test]
    fn lanes_equal_libm_to_the_bit_whatever_their_neighbours() {
        // Ordinary and rare arguments mixed across the lanes: each lane
        // must give musl's bits, whichever path its neighbours take.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let rare = [0.0, -0.0, 1.0, f64::INFINITY, f64::NAN, 1e-300, 1e300];
        for _ in 0..200_000 {
            let mut arg = || {
                let u: f64 = rng.random();
                if u < 0.25 {
                    (rare[rng.random_range(0..rare.len())], any(&mut rng, -3..9))
                } else if u < 0.4 {
                    // Extreme ratios and magnitudes: the edges of the
                    // lanes' plain test (2⁶³, 2⁶⁶, 2⁻²⁷, 2^±200).
                    (any(&mut rng, -1074..1024), any(&mut rng, -1074..1024))
                } else if u < 0.55 {
                    let x = any(&mut rng, -210..210);
                    (x * any(&mut rng, -70..70), x)
                } else {
                    (
                        rng.random_range(-300.0..300.0),
                        rng.random_range(-300.0..300.0),
                    )
                }
            };
            let args: [(f64, f64); 4] = std::array::from_fn(|_| arg());
            // The widest lanes this CPU has, and the baseline's one.
            for arch in [pulp::Arch::new(), pulp::Arch::Scalar] {
                let ys = args.map(|a| a.0);
                let ([t, z, placed, plain], plain_lanes) = arch.dispatch(AtanLanes {
                    y: ys,
                    x: args.map(|a| a.1),
                });
                assert_eq!(
                    plain_lanes,
                    plain.iter().sum::<f64>(),
                    "the plain lanes' count"
                );
                for (k, &(y, x)) in args.iter().enumerate() {
                    // A lane plain by comparisons is ordinary, and placed so.
                    if plain[k] != 0.0 {
                        assert!(ordinary(y, x, t[k]), "lane {k}: atan2({y:e}, {x:e})");
                        assert_eq!(placed[k].to_bits(), place(z[k], y, x).to_bits());
                    }
                    let got = if ordinary(y, x, t[k]) {
                        place(z[k], y, x)
                    } else {
                        libm::atan2(y, x)
                    };
                    let want = libm::atan2(y, x);
                    assert!(
                        got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                        "lane {k}: atan2({y:e}, {x:e}) = {got:e}, libm {want:e}"
                    );
                }
            }
            let got = atan2_lanes(args.map(|a| a.0), args.map(|a| a.1));
            for (k, &(y, x)) in args.iter().enumerate() {
                let want = libm::atan2(y, x);
                assert!(got[k].to_bits() == want.to_bits() || (got[k].is_nan() && want.is_nan()));
            }
        }
    }
}
