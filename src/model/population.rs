//! A sampled population of subjects (docs/model.md §2.1.1, Decision D63).
//!
//! In: a sex, a count, a seed and a strength rule. Out: that many [`Subject`]s whose stature and
//! body mass are drawn **jointly**, from the NHANES 2021–2023 distributions the percentile presets
//! come from ([`NHANES_2021_2023_PERCENTILES`]), with the stature–mass dependence of adults; τS by
//! the model's rule ([`StrengthRule`], D13).
//!
//! The distribution, per sex:
//!
//! ```text
//! (z_S, z_M) ~ bivariate standard normal with correlation ρ
//! S = S_50 · exp(σ_S± · z_S)          σ_S− = ln(S_50/S_5)/1.645 for z < 0, σ_S+ = ln(S_95/S_50)/1.645 above
//! M = M_50 · exp(σ_M± · z_M)          the same for mass
//! ρ = b · σ_S / σ_M                   σ = ln(P_95/P_5)/(2 · 1.645); b the slope of ln M on ln S
//! ```
//!
//! Each marginal is a two-piece log-normal through the survey's 5th, 50th and 95th percentiles
//! (so a large sample reproduces the presets' numbers there; NHANES mass is more skewed than one
//! log-normal allows). The dependence is the Gaussian copula of the bivariate log-normal that
//! fits adult height and weight (Silverman 2025, *Maximum entropy distribution of correlated
//! variables: application to human height and weight*, Open J Stat 15:371–389,
//! DOI 10.4236/ojs.2025.154020), with its log-log slope `b` (the Benn index) from the Diverse
//! Populations Collaboration: 1.92 for men and 1.45 for women, summary estimates over 385 232
//! adults aged 25 and older in 25 samples from the US, Europe and Asia (Diverse Populations
//! Collaborative Group 2005, Am J Phys Anthropol 128(1):220–229, DOI 10.1002/ajpa.20107).
//! That gives ρ ≈ 0.36 (men) and 0.24 (women) with the NHANES spreads.
//!
//! Reproducible on every platform: subject `i` of a seed is drawn from its own SplitMix64 stream
//! (so `sample(sex, 10, seed)` is the first ten of `sample(sex, 200, seed)`, and a shard can draw
//! subjects `i..j` alone), and the normal deviates and the exponential use only IEEE-754 basic
//! operations and `sqrt` (correctly rounded everywhere), not the platform's `ln`/`exp`/`cos`.
//! A drawn subject outside what [`Subject::validate`] accepts is drawn again from the same stream
//! (about one in a million for the heaviest tail).

use crate::model::subject::{
    Percentile, Sex, StrengthRule, Subject, FEMALE_DEFAULT_STRENGTH_NM, MALE_DEFAULT_STRENGTH_NM,
    NHANES_2021_2023_PERCENTILES,
};

/// The standard normal's 95th percentile, z₀.₉₅ (the 5th is −z₀.₉₅).
pub const Z95: f64 = 1.644_853_626_951_472_2;

/// Slope of ln(mass) on ln(stature) (the Benn index) of adult men: 1.92 (95 % CI 1.87–1.97),
/// Diverse Populations Collaborative Group 2005, Am J Phys Anthropol 128(1):220–229.
pub const BENN_SLOPE_MALE: f64 = 1.92;
/// Slope of ln(mass) on ln(stature) of adult women: 1.45 (95 % CI 1.39–1.51), same source.
pub const BENN_SLOPE_FEMALE: f64 = 1.45;

/// Mean body mass of the Table 2.1 subjects by sex \[kg\], the reference of
/// [`StrengthRule::MassRatio`].
fn table_2_1_mean_mass(sex: Sex) -> f64 {
    match sex {
        Sex::Male => Subject::male_mean().mass_kg,
        Sex::Female => Subject::female_mean().mass_kg,
    }
}

/// One marginal: a two-piece log-normal through the 5th, 50th and 95th percentiles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marginal {
    /// 50th percentile (median), in the variable's unit.
    pub median: f64,
    /// Log-spread below the median, ln(P50/P5)/z₀.₉₅.
    pub sigma_low: f64,
    /// Log-spread above the median, ln(P95/P50)/z₀.₉₅.
    pub sigma_high: f64,
}

impl Marginal {
    /// Through three percentiles (5th < 50th < 95th, all > 0).
    pub fn from_percentiles(p5: f64, p50: f64, p95: f64) -> Self {
        Self {
            median: p50,
            // ln_det, not the platform's ln: the same spreads, so the same sample, everywhere.
            sigma_low: ln_det(p50 / p5) / Z95,
            sigma_high: ln_det(p95 / p50) / Z95,
        }
    }

    /// The central log-spread, ln(P95/P5)/(2 z₀.₉₅).
    pub fn sigma(&self) -> f64 {
        0.5 * (self.sigma_low + self.sigma_high)
    }

    /// The value at standard normal deviate `z` (platform-independent: [`exp_det`]).
    pub fn at(&self, z: f64) -> f64 {
        let s = if z < 0.0 {
            self.sigma_low
        } else {
            self.sigma_high
        };
        self.median * exp_det(s * z)
    }
}

/// The joint stature–mass distribution of one sex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StatureMass {
    /// Stature \[m\].
    pub stature_m: Marginal,
    /// Body mass \[kg\].
    pub mass_kg: Marginal,
    /// Correlation of the two normal deviates (≈ of ln S and ln M).
    pub rho: f64,
}

impl StatureMass {
    /// The NHANES 2021–2023 distribution of `sex` (module docs).
    pub fn nhanes_2021_2023(sex: Sex) -> Self {
        let row = |p: Percentile| {
            NHANES_2021_2023_PERCENTILES
                .iter()
                .find(|r| r.0 == sex && r.1 == p)
                .map(|r| (r.2, r.3))
                // The table has every (sex, percentile) row (checked in subject.rs's tests).
                .unwrap_or((f64::NAN, f64::NAN))
        };
        let (s5, m5) = row(Percentile::P5);
        let (s50, m50) = row(Percentile::P50);
        let (s95, m95) = row(Percentile::P95);
        let stature_m = Marginal::from_percentiles(s5, s50, s95);
        let mass_kg = Marginal::from_percentiles(m5, m50, m95);
        let slope = match sex {
            Sex::Male => BENN_SLOPE_MALE,
            Sex::Female => BENN_SLOPE_FEMALE,
        };
        let rho = (slope * stature_m.sigma() / mass_kg.sigma()).clamp(-0.99, 0.99);
        Self {
            stature_m,
            mass_kg,
            rho,
        }
    }
}

/// `n` subjects of `sex` drawn with `seed`, τS the sex default ([`StrengthRule::SexDefault`],
/// D13). Named `female-pop-0`, `female-pop-1`, …; the same on every platform.
pub fn sample(sex: Sex, n: usize, seed: u64) -> Vec<Subject> {
    sample_with(sex, n, seed, StrengthRule::SexDefault)
}

/// `n` subjects of `sex` drawn with `seed`, τS by `rule`.
pub fn sample_with(sex: Sex, n: usize, seed: u64, rule: StrengthRule) -> Vec<Subject> {
    let dist = StatureMass::nhanes_2021_2023(sex);
    (0..n)
        .map(|i| draw(&dist, sex, seed, i as u64, rule))
        .collect()
}

/// Subject `index` of the sample of `sex` and `seed` alone (what `sample` puts at `index`).
pub fn subject(sex: Sex, seed: u64, index: u64, rule: StrengthRule) -> Subject {
    draw(&StatureMass::nhanes_2021_2023(sex), sex, seed, index, rule)
}

fn draw(dist: &StatureMass, sex: Sex, seed: u64, index: u64, rule: StrengthRule) -> Subject {
    let sex_tag: u64 = match sex {
        Sex::Male => 0x6d61_6c65,
        Sex::Female => 0x6665_6d61,
    };
    let mut rng = SplitMix64::new(
        SplitMix64::new(seed ^ sex_tag.rotate_left(32))
            .next_u64()
            .wrapping_add(index.wrapping_mul(0xd134_2543_de82_ef95)),
    );
    let (default_nm, sex_name) = match sex {
        Sex::Male => (MALE_DEFAULT_STRENGTH_NM, "male"),
        Sex::Female => (FEMALE_DEFAULT_STRENGTH_NM, "female"),
    };
    let name = format!("{sex_name}-pop-{index}");
    loop {
        let (z1, z2) = rng.normal_pair();
        let z_s = z1;
        let z_m = dist.rho * z1 + (1.0 - dist.rho * dist.rho).sqrt() * z2;
        let stature_m = dist.stature_m.at(z_s);
        let mass_kg = dist.mass_kg.at(z_m);
        let strength_nm = match rule {
            StrengthRule::SexDefault => default_nm,
            StrengthRule::MassRatio => default_nm * mass_kg / table_2_1_mean_mass(sex),
        };
        let s = Subject {
            name: name.clone(),
            sex,
            stature_m,
            mass_kg,
            strength_nm,
        };
        if s.validate().is_ok() {
            return s;
        }
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a small, fast, seedable generator; integer arithmetic
/// only, so every platform draws the same numbers.
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A stream from `seed`.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Two independent standard normal deviates (Marsaglia's polar method, with [`ln_det`]).
    pub fn normal_pair(&mut self) -> (f64, f64) {
        loop {
            let u = 2.0 * self.next_f64() - 1.0;
            let v = 2.0 * self.next_f64() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let k = (-2.0 * ln_det(s) / s).sqrt();
                return (u * k, v * k);
            }
        }
    }
}

const LN2: f64 = std::f64::consts::LN_2;

/// Natural logarithm of a positive finite `x` from basic operations only (so the same bits on
/// every platform): x = m · 2^e with m in [√½, √2), ln m = 2 atanh((m−1)/(m+1)) by its series.
/// Accurate to a few ulp; `x ≤ 0` or non-finite gives NaN.
pub fn ln_det(x: f64) -> f64 {
    if !(x > 0.0 && x.is_finite()) {
        return f64::NAN;
    }
    let mut x = x;
    let mut e: i64 = 0;
    if x < f64::MIN_POSITIVE {
        x *= (1u64 << 54) as f64;
        e -= 54;
    }
    let bits = x.to_bits();
    e += ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    // |t| ≤ 0.172: the series' terms fall by t² ≈ 0.03 each; 12 terms reach below 1e-18.
    let mut sum = 0.0;
    let mut k = 23.0;
    while k >= 1.0 {
        sum = sum * t2 + 1.0 / k;
        k -= 2.0;
    }
    2.0 * t * sum + e as f64 * LN2
}

/// e^x from basic operations only (the same bits on every platform): x = k ln2 + r with
/// |r| ≤ ln2/2, e^r by its Taylor series, times 2^k. Accurate to a few ulp for |x| < 700.
pub fn exp_det(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x > 709.0 {
        return f64::INFINITY;
    }
    if x < -708.0 {
        return 0.0;
    }
    let k = (x / LN2).round();
    // Cody–Waite: ln 2 in two parts, the first with trailing zero bits so that k · LN2_HI is
    // exact for |k| < 2^20 (fdlibm's constants).
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000); // 6.93147180369123816490e-1
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76); // 1.90821492927058770002e-10
    let r = (x - k * LN2_HI) - k * LN2_LO;
    // |r| ≤ 0.347: 18 terms of the series reach below 1e-19 relative.
    let mut sum = 1.0;
    let mut n = 18.0;
    while n >= 1.0 {
        sum = 1.0 + sum * r / n;
        n -= 1.0;
    }
    let k = k as i64;
    f64::from_bits(((k + 1023) as u64) << 52) * sum
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quantile(mut v: Vec<f64>, p: f64) -> f64 {
        v.sort_by(|a, b| a.total_cmp(b));
        v[((v.len() - 1) as f64 * p).round() as usize]
    }

    #[test]
    fn deterministic_ln_and_exp_match_the_platform_closely() {
        for &x in &[
            1e-300, 1e-9, 0.01, 0.5, 0.999, 1.0, 1.5, 2.0, 10.0, 1234.5, 1e300,
        ] {
            let l = ln_det(x);
            assert!(
                (l - x.ln()).abs() <= 4.0 * f64::EPSILON * x.ln().abs().max(1.0),
                "{x}"
            );
        }
        for &x in &[-700.0, -20.0, -1.0, -0.3, 0.0, 0.3, 1.0, 5.5, 100.0, 700.0] {
            let e = exp_det(x);
            assert!((e - x.exp()).abs() <= 4.0 * f64::EPSILON * x.exp(), "{x}");
        }
        assert_eq!(exp_det(0.0), 1.0);
        assert_eq!(ln_det(1.0), 0.0);
        assert!(ln_det(0.0).is_nan() && ln_det(-1.0).is_nan());
    }

    #[test]
    fn the_same_seed_gives_the_same_sample_and_a_longer_sample_extends_it() {
        let a = sample(Sex::Female, 50, 7);
        let b = sample(Sex::Female, 200, 7);
        assert_eq!(a[..], b[..50]);
        assert_eq!(subject(Sex::Female, 7, 33, StrengthRule::SexDefault), b[33]);
        assert_ne!(sample(Sex::Female, 50, 8), a);
        // Men and women of one seed are not the same deviates.
        let m = sample(Sex::Male, 50, 7);
        let f_z: Vec<f64> = a.iter().map(|s| s.stature_m / 1.612).collect();
        let m_z: Vec<f64> = m.iter().map(|s| s.stature_m / 1.752).collect();
        assert_ne!(f_z, m_z);
        assert!(a
            .iter()
            .all(|s| s.validate().is_ok() && s.sex == Sex::Female));
        assert_eq!(a[3].name, "female-pop-3");
    }

    /// The first subject's bits, pinned: a platform or a change that draws other numbers fails.
    #[test]
    fn the_sample_is_pinned_bit_for_bit() {
        let s = subject(Sex::Male, 1, 0, StrengthRule::SexDefault);
        let got = (s.stature_m.to_bits(), s.mass_kg.to_bits());
        // The same draw recomputed with the platform's ln/exp agrees to rounding; the pinned
        // bits are those of the deterministic functions, the same on every platform.
        let dist = StatureMass::nhanes_2021_2023(Sex::Male);
        let seed_state = SplitMix64::new(1 ^ 0x6d61_6c65u64.rotate_left(32)).next_u64();
        let mut rng = SplitMix64::new(seed_state);
        let (z1, z2) = rng.normal_pair();
        let zm = dist.rho * z1 + (1.0 - dist.rho * dist.rho).sqrt() * z2;
        let s_ref = 1.752
            * (if z1 < 0.0 {
                dist.stature_m.sigma_low
            } else {
                dist.stature_m.sigma_high
            } * z1)
                .exp();
        let m_ref = 86.6
            * (if zm < 0.0 {
                dist.mass_kg.sigma_low
            } else {
                dist.mass_kg.sigma_high
            } * zm)
                .exp();
        assert!((s.stature_m - s_ref).abs() < 1e-12 && (s.mass_kg - m_ref).abs() < 1e-10);
        assert_eq!(
            got, PINNED_MALE_1_0,
            "stature {} m, mass {} kg",
            s.stature_m, s.mass_kg
        );
    }

    const PINNED_MALE_1_0: (u64, u64) = (4_609_760_911_656_991_268, 4_634_329_151_954_691_882);

    #[test]
    fn a_large_sample_has_the_survey_percentiles_and_the_log_log_slope() {
        for sex in [Sex::Female, Sex::Male] {
            let pop = sample(sex, 40_000, 2026);
            let dist = StatureMass::nhanes_2021_2023(sex);
            for (row_sex, p, s_ref, m_ref) in NHANES_2021_2023_PERCENTILES {
                if row_sex != sex {
                    continue;
                }
                let q = match p {
                    Percentile::P5 => 0.05,
                    Percentile::P50 => 0.5,
                    Percentile::P95 => 0.95,
                };
                let s = quantile(pop.iter().map(|x| x.stature_m).collect(), q);
                let m = quantile(pop.iter().map(|x| x.mass_kg).collect(), q);
                assert!(
                    (s - s_ref).abs() < 0.004,
                    "{sex:?} {p:?} stature {s} vs {s_ref}"
                );
                assert!(
                    (m / m_ref - 1.0).abs() < 0.02,
                    "{sex:?} {p:?} mass {m} vs {m_ref}"
                );
            }
            // The slope of ln M on ln S: cov / var.
            let ls: Vec<f64> = pop.iter().map(|x| x.stature_m.ln()).collect();
            let lm: Vec<f64> = pop.iter().map(|x| x.mass_kg.ln()).collect();
            let n = ls.len() as f64;
            let (ms, mm) = (ls.iter().sum::<f64>() / n, lm.iter().sum::<f64>() / n);
            let cov = ls
                .iter()
                .zip(&lm)
                .map(|(a, b)| (a - ms) * (b - mm))
                .sum::<f64>()
                / n;
            let var = ls.iter().map(|a| (a - ms) * (a - ms)).sum::<f64>() / n;
            let slope = cov / var;
            let want = match sex {
                Sex::Male => BENN_SLOPE_MALE,
                Sex::Female => BENN_SLOPE_FEMALE,
            };
            // The two-piece marginals bend the line a little; within the source's 95 % CI ± 0.1.
            assert!(
                (slope - want).abs() < 0.15,
                "{sex:?} slope {slope} vs {want}"
            );
            assert!(
                dist.rho > 0.15 && dist.rho < 0.5,
                "{sex:?} rho {}",
                dist.rho
            );
        }
    }

    #[test]
    fn strength_follows_the_rule() {
        let d = sample(Sex::Male, 20, 3);
        assert!(d.iter().all(|s| s.strength_nm == MALE_DEFAULT_STRENGTH_NM));
        let r = sample_with(Sex::Male, 20, 3, StrengthRule::MassRatio);
        for (a, b) in d.iter().zip(&r) {
            assert_eq!((a.stature_m, a.mass_kg), (b.stature_m, b.mass_kg));
            assert!((b.strength_nm - 52.3 * b.mass_kg / 78.2).abs() < 1e-12);
        }
    }
}
