//! `sin` and `cos` of a heading, bit for bit the `libm` crate's `sincos`
//! (musl's, after FreeBSD), several at once. Not a mechanism of the paper:
//! every step turns every agent to its new heading θ (eq (2)) and works out
//! the direction `(cos θ, sin θ)` it moves and senses along, and there
//! musl's branches were a fortieth of the step.
//!
//! musl reduces |x| ≤ 5π/4 by a multiple n of π/2 in one round, `x − n·π/2`
//! in two parts (π/2's high part then its tail), unless x lies within 2⁻²⁰
//! of π/2 or π, then runs two polynomials and swaps and negates their values
//! by n. Headings are wrapped to (−π, π], so that covers every heading; in
//! lanes, masks on |x| select n's constants (zeros for n = 0, when the
//! reduction is exact and leaves the tail 0, as musl passes it) and the swap,
//! and every formula is musl's, operation for operation. Rare arguments
//! (|x| below 2⁻²⁷·√2, near π/2 or π, beyond 5π/4, infinities and NaN) take
//! musl's own code. Tests compare both with musl's on millions of
//! arguments, in every lane width.

// The constants are musl's, digit for digit, so that they can be checked
// against its source.
#![allow(clippy::excessive_precision)]

/// π/2's first 33 bits, and the rest (musl's `pio2_1`, `pio2_1t`).
const PIO2_1: f64 = 1.57079632673412561417e+00;
const PIO2_1T: f64 = 6.07710050650619224932e-11;

/// `k_sin`'s coefficients (musl's S1…S6).
const S: [f64; 6] = [
    -1.66666666666666324348e-01,
    8.33333333332248946124e-03,
    -1.98412698298579493134e-04,
    2.75573137070700676789e-06,
    -2.50507602534068634195e-08,
    1.58969099521155010221e-10,
];

/// `k_cos`'s coefficients (musl's C1…C6).
const C: [f64; 6] = [
    4.16666666666666019037e-02,
    -1.38888888888741095749e-03,
    2.48015872894767294178e-05,
    -2.75573143513906633035e-07,
    2.08757232129817482790e-09,
    -1.13596475577881948265e-11,
];

/// The smallest |x| whose high word exceeds `high`: musl's thresholds on
/// the high word are thresholds on the non-negative value.
const fn above(high: u64) -> f64 {
    f64::from_bits((high + 1) << 32)
}

/// |x| ~< π/4: no reduction (musl's `ix <= 0x3fe921fb`).
const QUARTER: f64 = above(0x3fe9_21fb);
/// |x| ~<= 3π/4: n = ±1.
const THREE_QUARTERS: f64 = above(0x4002_d97c);
/// |x| ~<= 5π/4: n = ±2, the last the lanes take.
const FIVE_QUARTERS: f64 = above(0x400f_6a7a);
/// The least ordinary |x| (musl's `ix < 0x3e46a09e`, below 2⁻²⁷·√2, is not).
const TINY: f64 = above(0x3e46_a09d);
/// musl's two bands of careful reduction, around π/2 and around π: the
/// |x| whose high word is 0x3ff921fb or 0x400921fb, from the first to
/// the second of each pair.
const BANDS: [(f64, f64); 2] = [
    (above(0x3ff9_21fa), above(0x3ff9_21fb)),
    (above(0x4009_21fa), above(0x4009_21fb)),
];

/// Whether `sincos(x)` is an ordinary case for the lanes: |x| within
/// [2⁻²⁷·√2, 5π/4] and not within musl's band around π/2 or π, where it
/// reduces more carefully.
#[inline]
fn ordinary(x: f64) -> bool {
    let ix = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
    (0x3e46_a09e..=0x400f_6a7a).contains(&ix) && !(ix > 0x3fe9_21fb && ix & 0xfffff == 0x921fb)
}

/// The most lanes [`sincos_lanes`] takes at once.
pub const LANES: usize = 4;

/// `libm::sincos(x[k])` for every lane `k` (at most [`LANES`]), to the bit,
/// the lanes' operations side by side in vector lanes
/// ([`crate::index::wide`]); the rare arguments take musl's own code.
#[inline]
pub fn sincos_lanes<const N: usize>(x: [f64; N]) -> [(f64, f64); N] {
    sincos_lanes_by(x, |lanes| crate::index::wide::arch().dispatch(lanes))
}

/// [`sincos_lanes`] in the lanes of `simd`, for a caller already dispatched.
#[inline(always)]
pub fn sincos_lanes_in<S: pulp::Simd, const N: usize>(simd: S, x: [f64; N]) -> [(f64, f64); N] {
    sincos_lanes_by(x, |lanes| pulp::WithSimd::with_simd(lanes, simd))
}

/// [`sincos_lanes`], its lanes run by `run`.
#[inline(always)]
fn sincos_lanes_by<const N: usize>(
    x: [f64; N],
    run: impl FnOnce(SinCosLanes) -> ([[f64; LANES]; 2], f64),
) -> [(f64, f64); N] {
    const { assert!(N <= LANES) };
    // Unused lanes take an ordinary stand-in.
    let mut xs = [1.0; LANES];
    xs[..N].copy_from_slice(&x);
    let ([s, c], ordinary_lanes) = run(SinCosLanes { x: xs });
    // Almost always every lane is ordinary, as the lanes themselves count.
    if ordinary_lanes == LANES as f64 {
        return std::array::from_fn(|k| (s[k], c[k]));
    }
    std::array::from_fn(|k| {
        if ordinary(x[k]) {
            (s[k], c[k])
        } else {
            libm::sincos(x[k])
        }
    })
}

/// [`sincos_lanes`]' argument, for [`pulp::Arch::dispatch`].
struct SinCosLanes {
    x: [f64; LANES],
}

impl pulp::WithSimd for SinCosLanes {
    /// Each lane's sine and cosine, and how many lanes are [`ordinary`].
    type Output = ([[f64; LANES]; 2], f64);

    /// musl's `sincos` for |x| ≤ 5π/4 in lanes. A lane that is not
    /// ordinary computes nonsense that [`sincos_lanes`] throws away.
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> ([[f64; LANES]; 2], f64) {
        let mut out = [[0.0; LANES]; 2];
        let mut ordinary_lanes = simd.splat_f64s(0.0);
        let [s_out, c_out] = &mut out;
        let (xs, odd) = S::as_simd_f64s(&self.x);
        // Every lane width pulp offers divides four.
        debug_assert!(odd.is_empty());
        let (ss, _) = S::as_mut_simd_f64s(s_out);
        let (cs, _) = S::as_mut_simd_f64s(c_out);
        let k = |v: f64| simd.splat_f64s(v);
        for ((s_out, c_out), &x) in ss.iter_mut().zip(cs.iter_mut()).zip(xs) {
            let ax = simd.abs_f64s(x);
            // [`ordinary`] on |x|'s value: musl's thresholds on the high
            // word are thresholds on it (a NaN is in no range).
            let within = |lo: f64, hi: f64| {
                let at_least = simd.greater_than_or_equal_f64s(ax, k(lo));
                simd.and_m64s(at_least, simd.less_than_f64s(ax, k(hi)))
            };
            let banded = simd.or_m64s(
                within(BANDS[0].0, BANDS[0].1),
                within(BANDS[1].0, BANDS[1].1),
            );
            let plain = simd.and_m64s(within(TINY, FIVE_QUARTERS), simd.not_m64s(banded));
            ordinary_lanes = simd.add_f64s(ordinary_lanes, simd.select_f64s(plain, k(1.0), k(0.0)));
            let neg = simd.less_than_f64s(x, k(0.0));
            let one = simd.greater_than_or_equal_f64s(ax, k(QUARTER));
            let two = simd.greater_than_or_equal_f64s(ax, k(THREE_QUARTERS));
            // n·π/2 in two parts, of x's sign: 0 for n = 0, π/2 for ±1,
            // π for ±2 (doubling is exact, as in musl's 2·pio2_1).
            let part = |c: f64| {
                let m = simd.select_f64s(two, k(2.0 * c), simd.select_f64s(one, k(c), k(0.0)));
                simd.select_f64s(neg, simd.neg_f64s(m), m)
            };
            let (hi, lo) = (part(PIO2_1), part(PIO2_1T));
            // musl: z = x − n·pio2_1, y0 = z − n·pio2_1t, y1 = (z − y0) −
            // n·pio2_1t (for x < 0 its x + …, the same operations); with
            // n = 0, y0 = x and y1 = 0, what it passes unreduced.
            let z = simd.sub_f64s(x, hi);
            let y0 = simd.sub_f64s(z, lo);
            let y1 = simd.sub_f64s(simd.sub_f64s(z, y0), lo);
            let [sin, cos] = kernels(simd, y0, y1, one);
            // By n mod 4: 0 (s, c); 1 (c, −s); 2 (−s, −c); 3, that is
            // n = −1, (−c, s).
            // (`two` lies within `one`.)
            let (ns, nc) = (simd.neg_f64s(sin), simd.neg_f64s(cos));
            let s_odd = simd.select_f64s(neg, nc, cos);
            let c_odd = simd.select_f64s(neg, sin, ns);
            let pick =
                |odd, even_n2, n0| simd.select_f64s(two, even_n2, simd.select_f64s(one, odd, n0));
            *s_out = pick(s_odd, ns, sin);
            *c_out = pick(c_odd, nc, cos);
        }
        (out, simd.reduce_sum_f64s(ordinary_lanes))
    }
}

/// musl's `k_sin(x, y, iy)` and `k_cos(x, y)`, with `reduced` as `iy`
/// (the lanes not reduced take `k_sin`'s `iy = 0` formula, which ignores
/// the tail). Both kernels square x alike, so the squares are shared.
#[inline(always)]
fn kernels<S: pulp::Simd>(simd: S, x: S::f64s, y: S::f64s, reduced: S::m64s) -> [S::f64s; 2] {
    let k = |v: f64| simd.splat_f64s(v);
    let (add, mul, sub) = (
        |a, b| simd.add_f64s(a, b),
        |a, b| simd.mul_f64s(a, b),
        |a, b| simd.sub_f64s(a, b),
    );
    let z = mul(x, x);
    let w = mul(z, z);
    // k_sin: r = S2 + z·(S3 + z·S4) + z·w·(S5 + z·S6), v = z·x.
    let r = add(
        add(k(S[1]), mul(z, add(k(S[2]), mul(z, k(S[3]))))),
        mul(mul(z, w), add(k(S[4]), mul(z, k(S[5])))),
    );
    let v = mul(z, x);
    // iy = 0: x + v·(S1 + z·r)
    let plain = add(x, mul(v, add(k(S[0]), mul(z, r))));
    // iy = 1: x − ((z·(0.5·y − v·r) − y) − v·S1)
    let tailed = sub(
        x,
        sub(
            sub(mul(z, sub(mul(k(0.5), y), mul(v, r))), y),
            mul(v, k(S[0])),
        ),
    );
    let sin = simd.select_f64s(reduced, tailed, plain);
    // k_cos: r = z·(C1 + z·(C2 + z·C3)) + w·w·(C4 + z·(C5 + z·C6)).
    let r = add(
        mul(z, add(k(C[0]), mul(z, add(k(C[1]), mul(z, k(C[2])))))),
        mul(
            mul(w, w),
            add(k(C[3]), mul(z, add(k(C[4]), mul(z, k(C[5]))))),
        ),
    );
    let hz = mul(k(0.5), z);
    let w = sub(k(1.0), hz);
    // w + (((1 − w) − hz) + (z·r − x·y))
    let cos = add(w, add(sub(sub(k(1.0), w), hz), sub(mul(z, r), mul(x, y))));
    [sin, cos]
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn same(x: f64, got: (f64, f64)) {
        let want = libm::sincos(x);
        let eq = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        assert!(
            eq(got.0, want.0) && eq(got.1, want.1),
            "sincos({x:e}) = {got:?}, libm {want:?}"
        );
    }

    /// Every lane, in the widest lanes this CPU has and in the baseline's
    /// one, whatever path its neighbours take.
    fn check(xs: [f64; LANES]) {
        for arch in [pulp::Arch::new(), pulp::Arch::Scalar] {
            let ([s, c], counted) = arch.dispatch(SinCosLanes { x: xs });
            let plain = xs.iter().filter(|&&x| ordinary(x)).count();
            assert_eq!(
                counted, plain as f64,
                "the lanes' count of ordinary ones in {xs:?}"
            );
            for (k, &x) in xs.iter().enumerate() {
                let got = if ordinary(x) {
                    (s[k], c[k])
                } else {
                    libm::sincos(x)
                };
                same(x, got);
            }
        }
        for (x, got) in xs.iter().zip(sincos_lanes(xs)) {
            same(*x, got);
        }
    }

    #[test]
    fn lanes_equal_libm_to_the_bit() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let pi = std::f64::consts::PI;
        // Headings, and a little beyond 5π/4 on either side.
        for _ in 0..500_000 {
            check(std::array::from_fn(|_| rng.random_range(-4.5..4.5)));
        }
        // Every threshold's neighbourhood, and the bands around π/2 and π,
        // both signs, a few ulps and a few bands of the high word away.
        let edges = [
            QUARTER,
            THREE_QUARTERS,
            FIVE_QUARTERS,
            pi / 2.0,
            pi,
            2f64.powi(-27),
            // The lanes' own thresholds for `ordinary`.
            TINY,
            BANDS[0].0,
            BANDS[0].1,
            BANDS[1].0,
            BANDS[1].1,
        ];
        for &e in &edges {
            for ulps in [
                -3i64,
                -2,
                -1,
                0,
                1,
                2,
                3,
                1 << 32,
                -(1 << 32),
                1 << 33,
                -(1 << 33),
            ] {
                let x = f64::from_bits((e.to_bits() as i64 + ulps) as u64);
                check([x, -x, x * 0.5, -x * 1.5]);
            }
        }
        // Rare arguments among ordinary ones.
        let rare = [
            0.0,
            -0.0,
            1e-300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1e6,
            -7.0,
        ];
        for &r in &rare {
            check([r, 0.3, -2.0, r]);
            check([1.0, r, 3.0, -0.7]);
        }
    }
}
