//! LCO detection from packages of extremes (thesis §3.3, Eq. 15; Arévalo, García-Fogeda and
//! Climent 2010).
//!
//! Every extreme of the observed coordinate is stored. Eq. (15) compares consecutive packages
//! `E_j`, `E_{j+1}` of consecutive extremes, `D_LCO = Σ_i |E_j^(i) − E_{j+1}^(i)|`, and declares
//! an LCO after `n` identical consecutive packages (`D_LCO < ε_LCO`). As the thesis warns, the
//! package length must be a multiple of the number of extremes per period, or two packages of a
//! perfectly periodic motion never coincide. The detector therefore first finds the period `p`
//! in extremes (the smallest lag with `Σ |e_m − e_{m−p}| < ε_LCO` over the last package), then
//! uses the package length `L = p·⌈L₀/p⌉` (`L₀` the requested length, default 50).

use crate::error::HenonError;

/// Settings of the LCO detector (Eq. 15).
#[derive(Debug, Clone, PartialEq)]
pub struct LcoSettings {
    observer: usize,
    coordinate: usize,
    package_len: usize,
    tol: f64,
    n_identical: usize,
    min_peak_to_peak: f64,
}

/// Default package length `L₀ = 50` (Arévalo et al. 2010, §3.3).
pub const DEFAULT_PACKAGE_LEN: usize = 50;
/// Default `ε_LCO = 1e-10` (Arévalo et al. 2010, footnote of §3.3).
pub const DEFAULT_LCO_TOL: f64 = 1e-10;
/// Default number of identical consecutive packages, 4 (§3.3).
pub const DEFAULT_IDENTICAL_PACKAGES: usize = 4;
/// Default smallest peak-to-peak amplitude accepted as an LCO. Not in the thesis: without it a
/// motion decayed to round-off (all extremes ≈ 0) would pass Eq. (15). `1e-8` is far below LCO
/// amplitudes of interest and far above the `ε_LCO/L₀` differences Eq. (15) resolves.
pub const DEFAULT_MIN_PEAK_TO_PEAK: f64 = 1e-8;

impl LcoSettings {
    /// Detector on the events of observer `observer` (normally an [`crate::Observer::extremes`])
    /// using the value of state `coordinate` at each event; defaults of §3.3 otherwise.
    pub fn new(observer: usize, coordinate: usize) -> Self {
        Self {
            observer,
            coordinate,
            package_len: DEFAULT_PACKAGE_LEN,
            tol: DEFAULT_LCO_TOL,
            n_identical: DEFAULT_IDENTICAL_PACKAGES,
            min_peak_to_peak: DEFAULT_MIN_PEAK_TO_PEAK,
        }
    }

    /// Requested package length `L₀ ≥ 1` (rounded up to a multiple of the detected period).
    pub fn with_package_len(mut self, package_len: usize) -> Result<Self, HenonError> {
        if package_len == 0 {
            return Err(HenonError::IndexOutOfRange {
                field: "package_len",
                value: 0,
                allowed: ">= 1".into(),
            });
        }
        self.package_len = package_len;
        Ok(self)
    }

    /// Tolerance `ε_LCO > 0` of Eq. (15), in units of the observed coordinate.
    pub fn with_tolerance(mut self, tol: f64) -> Result<Self, HenonError> {
        if !(tol > 0.0 && tol.is_finite()) {
            return Err(HenonError::OutOfRange {
                field: "lco tolerance",
                value: tol,
                allowed: "finite and > 0".into(),
            });
        }
        self.tol = tol;
        Ok(self)
    }

    /// Number `n ≥ 2` of identical consecutive packages (`n − 1` comparisons by Eq. 15).
    pub fn with_identical_packages(mut self, n: usize) -> Result<Self, HenonError> {
        if n < 2 {
            return Err(HenonError::IndexOutOfRange {
                field: "n_identical",
                value: n,
                allowed: ">= 2".into(),
            });
        }
        self.n_identical = n;
        Ok(self)
    }

    /// Smallest peak-to-peak amplitude (≥ 0, finite) reported as an LCO.
    pub fn with_min_peak_to_peak(mut self, v: f64) -> Result<Self, HenonError> {
        if !(v >= 0.0 && v.is_finite()) {
            return Err(HenonError::OutOfRange {
                field: "min_peak_to_peak",
                value: v,
                allowed: "finite and >= 0".into(),
            });
        }
        self.min_peak_to_peak = v;
        Ok(self)
    }

    /// Index of the observer whose events are the extremes.
    pub fn observer(&self) -> usize {
        self.observer
    }
    /// State index whose values form the packages.
    pub fn coordinate(&self) -> usize {
        self.coordinate
    }
    /// Requested package length `L₀`.
    pub fn package_len(&self) -> usize {
        self.package_len
    }
    /// `ε_LCO`.
    pub fn tolerance(&self) -> f64 {
        self.tol
    }
    /// Number of identical consecutive packages.
    pub fn identical_packages(&self) -> usize {
        self.n_identical
    }
    /// Smallest accepted peak-to-peak amplitude.
    pub fn min_peak_to_peak(&self) -> f64 {
        self.min_peak_to_peak
    }
}

/// A detected LCO.
#[derive(Debug, Clone, PartialEq)]
pub struct LcoReport {
    /// The extremes of one period, in time order (the last `extremes_per_period` extremes).
    pub extremes: Vec<f64>,
    /// Times of those extremes.
    pub extreme_times: Vec<f64>,
    /// Number of extremes per period `p` (the detected period in extremes).
    pub extremes_per_period: usize,
    /// Package length `L` used in Eq. (15) (a multiple of `p`).
    pub package_len: usize,
    /// Period, averaged over the compared packages.
    pub period: f64,
    /// Fundamental frequency `1/period` (cycles per unit time).
    pub frequency: f64,
    /// Largest extreme of the period.
    pub max: f64,
    /// Smallest extreme of the period.
    pub min: f64,
    /// Largest `D_LCO` of Eq. (15) over the compared package pairs.
    pub detector: f64,
    /// Time of the extreme that completed the detection.
    pub t: f64,
}

impl LcoReport {
    /// Peak-to-peak amplitude `max − min`.
    pub fn peak_to_peak(&self) -> f64 {
        self.max - self.min
    }
}

/// Eq. (15): `D_LCO = Σ_i sqrt((E_j^(i) − E_{j+1}^(i))²) = Σ_i |E_j^(i) − E_{j+1}^(i)|`.
pub fn package_distance(e_j: &[f64], e_j1: &[f64]) -> f64 {
    e_j.iter().zip(e_j1).map(|(a, b)| (a - b).abs()).sum()
}

/// Streaming LCO detector: push every extreme, get a report once Eq. (15) holds.
#[derive(Debug, Clone)]
pub struct LcoDetector {
    settings: LcoSettings,
    values: Vec<f64>,
    times: Vec<f64>,
}

impl LcoDetector {
    /// A detector with the given settings.
    pub fn new(settings: LcoSettings) -> Self {
        Self {
            settings,
            values: Vec::new(),
            times: Vec::new(),
        }
    }

    /// The settings.
    pub fn settings(&self) -> &LcoSettings {
        &self.settings
    }

    /// Number of extremes currently stored.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Whether no extreme is stored.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Adds the extreme `value` reached at time `t`; returns the LCO once detected.
    pub fn push(&mut self, t: f64, value: f64) -> Option<LcoReport> {
        self.values.push(value);
        self.times.push(t);
        let l0 = self.settings.package_len;
        let n_pk = self.settings.n_identical;
        let tol = self.settings.tol;
        // Only the last n·L ≤ n·(2 L₀) extremes are ever compared; trim amortised.
        let keep = n_pk * 2 * l0;
        if self.values.len() > 2 * keep {
            let cut = self.values.len() - keep;
            self.values.drain(..cut);
            self.times.drain(..cut);
        }
        let e = &self.values;
        let len = e.len();
        let last = len - 1;
        for p in 1..=l0 {
            let l = p * l0.div_ceil(p);
            let window = n_pk * l;
            if len < window {
                continue;
            }
            // Period in extremes: lag-p differences over the last package.
            if (e[last] - e[last - p]).abs() >= tol {
                continue;
            }
            let lag: f64 = (len - l..len).map(|m| (e[m] - e[m - p]).abs()).sum();
            if lag >= tol {
                continue;
            }
            // Eq. (15) on the n consecutive packages ending at the newest extreme.
            let start = len - window;
            let mut worst: f64 = 0.0;
            let identical = (0..n_pk - 1).all(|j| {
                let a = &e[start + j * l..start + (j + 1) * l];
                let b = &e[start + (j + 1) * l..start + (j + 2) * l];
                let d = package_distance(a, b);
                worst = worst.max(d);
                d < tol
            });
            if !identical {
                continue;
            }
            let extremes = e[len - p..].to_vec();
            let max = extremes.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let min = extremes.iter().copied().fold(f64::INFINITY, f64::min);
            if max - min < self.settings.min_peak_to_peak {
                return None;
            }
            let span = (n_pk - 1) * l;
            let periods = (span / p) as f64;
            let period = (self.times[last] - self.times[last - span]) / periods;
            return Some(LcoReport {
                extremes,
                extreme_times: self.times[len - p..].to_vec(),
                extremes_per_period: p,
                package_len: l,
                period,
                frequency: 1.0 / period,
                max,
                min,
                detector: worst,
                t: self.times[last],
            });
        }
        None
    }
}
