//! The special functions of the deep-water Green function: Bessel `J₀`, `J₁`, `Y₀`, Struve
//! `H₀`, and the wave term `F(X, Y)` (f64; power series below `X = 20`, asymptotic
//! expansions above, both to about 1e-10 against scipy).

use core::f64::consts::{FRAC_2_PI, LN_2, PI};

use nalgebra::{ComplexField, RealField};

// f64 math through nalgebra's traits: `std`'s or `libm`'s, as hull-core is built.
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    ComplexField::sqrt(x)
}
#[inline]
pub(crate) fn ln(x: f64) -> f64 {
    ComplexField::ln(x)
}
#[inline]
pub(crate) fn exp(x: f64) -> f64 {
    ComplexField::exp(x)
}
#[inline]
pub(crate) fn abs(x: f64) -> f64 {
    ComplexField::abs(x)
}
#[inline]
fn sin_cos(x: f64) -> (f64, f64) {
    ComplexField::sin_cos(x)
}
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    RealField::atan2(y, x)
}
#[inline]
fn ceil(x: f64) -> f64 {
    ComplexField::ceil(x)
}

/// Euler's constant γ.
const EULER: f64 = 0.577_215_664_901_532_9;

/// Where the power series give way to the asymptotic expansions.
const SERIES_LIMIT: f64 = 20.0;

/// `J₀(x)`, `J₁(x)` and the regular part of `Y₀`, `Ŷ₀(x) = Y₀(x) − (2/π) ln(x/2) J₀(x)`, by
/// their power series (for `0 ≤ x ≤ 20`).
fn bessel_series(x: f64) -> (f64, f64, f64) {
    let q = 0.25 * x * x;
    let (mut j0, mut j1, mut y0) = (0.0, 0.0, 0.0);
    // Term k of J₀: (−q)^k / (k!)²; of J₁: (x/2) (−q)^k / (k! (k+1)!).
    let mut term = 1.0;
    let mut harmonic = 0.0;
    for k in 0..80 {
        let kf = k as f64;
        if k > 0 {
            term *= -q / (kf * kf);
            harmonic += 1.0 / kf;
        }
        j0 += term;
        j1 += term / (kf + 1.0);
        // Ŷ₀ = (2/π) [γ J₀ − Σ_{k≥1} (−q)^k H_k / (k!)²].
        y0 -= term * harmonic;
        if abs(term) < 1e-17 * abs(j0).max(1e-300) && k > 2 {
            break;
        }
    }
    let j1 = j1 * 0.5 * x;
    (j0, j1, FRAC_2_PI * (EULER * j0 + y0))
}

/// `H₀(x)` by its power series, `(2/π) Σ (−1)^k x^(2k+1) / ((2k+1)!!)²` (for `0 ≤ x ≤ 20`).
fn struve0_series(x: f64) -> f64 {
    let mut term = x;
    let mut sum = x;
    for k in 1..120 {
        let odd = (2 * k + 1) as f64;
        term *= -x * x / (odd * odd);
        sum += term;
        if abs(term) < 1e-17 * abs(sum).max(1e-300) {
            break;
        }
    }
    FRAC_2_PI * sum
}

/// `J₀, Y₀` for `x > 20`: Hankel's asymptotic expansion.
fn bessel_asymptotic(x: f64) -> (f64, f64, f64) {
    // P, Q of order 0 and 1: P ~ Σ (−1)^k a_{2k} / x^{2k}, Q ~ Σ (−1)^k a_{2k+1} / x^{2k+1},
    // a_m = Π_{i=1..m} (4ν² − (2i − 1)²) / (m! 8^m).
    let expansion = |nu: f64| {
        let mu = 4.0 * nu * nu;
        let (mut p, mut q) = (0.0, 0.0);
        let mut a = 1.0;
        for m in 0..16 {
            if m > 0 {
                let odd = (2 * m - 1) as f64;
                a *= (mu - odd * odd) / (m as f64 * 8.0 * x);
            }
            let sign = if (m / 2) % 2 == 0 { 1.0 } else { -1.0 };
            if m % 2 == 0 {
                p += sign * a;
            } else {
                q += sign * a;
            }
        }
        (p, q)
    };
    let scale = sqrt(FRAC_2_PI / x);
    let (p0, q0) = expansion(0.0);
    let (p1, q1) = expansion(1.0);
    let chi0 = x - PI / 4.0;
    let chi1 = x - 3.0 * PI / 4.0;
    let (s0, c0) = sin_cos(chi0);
    let (s1, c1) = sin_cos(chi1);
    let j0 = scale * (p0 * c0 - q0 * s0);
    let y0 = scale * (p0 * s0 + q0 * c0);
    let j1 = scale * (p1 * c1 - q1 * s1);
    (j0, j1, y0)
}

/// `H₀(x) − Y₀(x)` for `x > 20`: `(2/π) Σ (−1)^k ((2k − 1)!!)² / x^(2k+1)`.
fn struve0_minus_y0_asymptotic(x: f64) -> f64 {
    let mut term = 1.0 / x;
    let mut sum = term;
    for k in 1..12 {
        let odd = (2 * k - 1) as f64;
        term *= -odd * odd / (x * x);
        sum += term;
    }
    FRAC_2_PI * sum
}

/// Where the Bessel series give way to Hankel's expansion (the series lose digits to
/// cancellation above, the expansion below).
const BESSEL_SERIES_LIMIT: f64 = 15.0;

/// `J₀(x)`, `J₁(x)` and `Ŷ₀(x) = Y₀(x) − (2/π) ln(x/2) J₀(x)`, `x > 0` (`x = 0` for the
/// series).
fn bessel(x: f64) -> (f64, f64, f64) {
    if x <= BESSEL_SERIES_LIMIT {
        bessel_series(x)
    } else {
        let (j0, j1, y0) = bessel_asymptotic(x);
        (j0, j1, y0 - FRAC_2_PI * ln(0.5 * x) * j0)
    }
}

/// `J₀(x)` and `J₁(x)`, `x ≥ 0`.
pub(crate) fn bessel_j(x: f64) -> (f64, f64) {
    let (j0, j1, _) = bessel(x);
    (j0, j1)
}

/// Gauss–Legendre nodes and weights on [−1, 1], 8 points.
const GAUSS8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_2, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_2, 0.101_228_536_290_376_26),
];

/// `∫_a^b f`, Gauss–Legendre on `panels` equal panels.
fn integrate(a: f64, b: f64, panels: usize, f: impl Fn(f64) -> f64) -> f64 {
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let mid = a + (p as f64 + 0.5) * h;
        for &(x, w) in &GAUSS8 {
            sum += w * f(mid + 0.5 * h * x);
        }
    }
    0.5 * h * sum
}

/// The wave term of the deep-water Green function,
/// `F(X, Y) = PV ∫₀^∞ e^(−tY) J₀(tX) / (t − 1) dt` (`X = K R ≥ 0`, `Y = −K (y + η) ≥ 0`),
/// by Havelock's form `−(π/2) e^(−Y) [H₀(X) + Y₀(X)] − ∫₀^Y e^(s−Y) / √(X² + s²) ds`.
///
/// Below `X = 20` the logarithms of `Y₀` and of the integral cancel analytically, so the
/// function stays accurate as `X → 0` (a vertical line of panels): with
/// `∫₀^Y ds/√(X² + s²) = ln((Y + ρ)/X)`, `ρ = √(X² + Y²)`,
/// `F = −½ e^(−Y) [π H₀ + π Ŷ₀ + 2 ln X (J₀ − 1) − 2 ln 2 J₀ + 2 ln(Y + ρ)]
///      − e^(−Y) ∫₀^Y (e^s − 1)/√(X² + s²) ds`. It is singular only at `X = Y = 0`.
pub(crate) fn wave_term(x: f64, y: f64) -> f64 {
    let rho = sqrt(x * x + y * y);
    let decay = exp(-y);
    // The smooth integrals, over at most the last 40 (their integrands decay as e^(s−Y)).
    let start = (y - 40.0).max(0.0);
    let panels = ceil((y - start) / 2.0).max(1.0) as usize;
    if x <= SERIES_LIMIT {
        let (j0, _, y0_regular) = bessel(x);
        let h0 = struve0_series(x);
        let log_x = if x > 0.0 { ln(x) * (j0 - 1.0) } else { 0.0 };
        let near = PI * h0 + PI * y0_regular + 2.0 * log_x - 2.0 * LN_2 * j0 + 2.0 * ln(y + rho);
        // e^(−Y) ∫₀^Y (e^s − 1)/√(X² + s²) ds = ∫₀^Y (e^(s−Y) − e^(−Y))/√(X² + s²) ds, whose
        // integrand is bounded (by e^(s−Y)/s... and e^(−Y) near s = 0); below `start` both
        // parts are under e^(−40) ln(Y/X), dropped.
        let tail = integrate(start, y, panels, |s| (exp(s - y) - decay) / sqrt(x * x + s * s));
        -0.5 * decay * near - tail
    } else {
        let (_, _, y0) = bessel_asymptotic(x);
        let h0_plus_y0 = struve0_minus_y0_asymptotic(x) + 2.0 * y0;
        let tail = integrate(start, y, panels, |s| exp(s - y) / sqrt(x * x + s * s));
        -0.5 * PI * decay * h0_plus_y0 - tail
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bessel_and_struve_match_scipy() {
        // scipy.special.j0, y0, struve(0, x).
        let cases = [
            (0.001, 0.999_999_750_000_015_5, -4.471_416_611_375_923, 0.000_636_619_701_632_053_8),
            (0.5, 0.938_469_807_240_813, -0.444_518_733_506_706_6, 0.309_555_914_583_754_7),
            (3.0, -0.260_051_954_901_933_5, 0.376_850_010_012_790_6, 0.574_306_148_814_398_3),
            (12.0, 0.047_689_310_796_833_35, -0.225_237_312_634_361_5, -0.172_534_135_119_988_7),
            (19.0, 0.146_629_439_659_651_1, -0.109_519_691_385_341_61, -0.076_104_031_097_940_88),
            (21.0, 0.036_579_071_000_862_89, 0.170_201_758_422_155_74, 0.200_449_574_577_307_17),
            (35.0, -0.126_845_682_756_312_72, 0.045_797_987_195_155_3, 0.063_972_382_220_669_17),
        ];
        for (x, j0, y0, h0) in cases {
            let (jj0, _) = bessel_j(x);
            let (yy0, hh0) = if x <= SERIES_LIMIT {
                let (j, _, yr) = bessel_series(x);
                (yr + FRAC_2_PI * ln(0.5 * x) * j, struve0_series(x))
            } else {
                let (_, _, y) = bessel_asymptotic(x);
                (y, struve0_minus_y0_asymptotic(x) + y)
            };
            assert!(abs(jj0 - j0) < 1e-9, "J0({x}) = {jj0} vs {j0}");
            assert!(abs(yy0 - y0) < 1e-9, "Y0({x}) = {yy0} vs {y0}");
            assert!(abs(hh0 - h0) < 1e-9, "H0({x}) = {hh0} vs {h0}");
        }
    }

    #[test]
    fn the_wave_term_matches_a_direct_principal_value_quadrature() {
        // scipy: PV ∫₀^∞ e^(−tY) J₀(tX)/(t − 1) dt by quad, the pole subtracted.
        let cases = [
            (0.5, 0.3, -0.332_439_879_968_626_3),
            (2.0, 1.0, -1.053_219_922_424_566_2),
            (0.0, 0.7, -0.528_817_262_752_373_1),
            (5.0, 0.1, 0.682_721_095_341_621_8),
            (1.0, 4.0, -0.347_694_718_978_860_5),
            (0.01, 0.02, 3.190_435_485_683_32),
            (10.0, 2.0, -0.122_697_019_963_983_87),
            // Past the series (scipy's Havelock form and the quadrature agree to 1e-9).
            (17.0, 0.2, 0.179_612_427_011_779_24),
            (30.0, 0.5, 0.190_193_359_512_446_42),
            (25.0, 3.0, -0.019_938_082_805_881_62),
            (3.0, 60.0, -0.016_932_292_101_509_355),
            (0.0, 45.0, -0.022_739_607_254_528_275),
        ];
        for (x, y, expected) in cases {
            let f = wave_term(x, y);
            assert!(abs(f - expected) < 1e-7 * abs(expected).max(1.0), "F({x}, {y}) = {f} vs {expected}");
        }
    }
}
