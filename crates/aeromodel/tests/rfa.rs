//! Roger's rational function approximation (src/rfa.rs, Eq. 7, 32–34).

#![allow(non_snake_case)]

use aeromodel::rfa::basis_rows;
use aeromodel::{
    AeroMatrices, FitReport, HingeGeometry, ParamError, RfaSettings, RogerRfa, DEFAULT_LAGS,
};
use faer::linalg::solvers::Solve;
use faer::Mat;
use num_complex::Complex64;

fn geometry() -> HingeGeometry {
    HingeGeometry {
        b: 0.15,
        a: -0.4,
        c: Some(0.6),
        d: None,
    }
}

/// A target that is itself of Roger form with the same lags must be recovered exactly.
#[test]
fn recovers_an_exactly_representable_target() {
    let lags = DEFAULT_LAGS.to_vec();
    let n = 2;
    let truth: Vec<Mat<f64>> = (0..lags.len() + 3)
        .map(|c| Mat::from_fn(n, n, |i, j| ((c * 7 + i * 3 + j) as f64).sin()))
        .collect();
    let exact = RogerRfa {
        Q: truth.clone(),
        lags: lags.clone(),
        report: FitReport {
            k: vec![],
            rel_max_error: Mat::zeros(n, n),
            rel_rms_error: Mat::zeros(n, n),
        },
    };
    let ks: Vec<f64> = (0..60).map(|u| 2.0 * u as f64 / 59.0).collect();
    let targets: Vec<_> = ks.iter().map(|&k| exact.eval(k)).collect();
    let fit = RogerRfa::fit_samples(&ks, &targets, &lags);
    for (a, b) in fit.Q.iter().zip(&truth) {
        for i in 0..n {
            for j in 0..n {
                // The lag basis functions are nearly collinear (ϱ close together), so
                // the coefficients are recovered to the conditioning, not to 1e-15.
                assert!(
                    (a[(i, j)] - b[(i, j)]).abs() < 1e-6,
                    "{} vs {}",
                    a[(i, j)],
                    b[(i, j)]
                );
            }
        }
    }
    assert!(fit.report.worst() < 1e-12, "{}", fit.report.worst());
}

/// The report is what re-evaluating the approximation on its grid gives, and Theodorsen's
/// aerodynamics is well fitted with the default settings.
#[test]
fn report_matches_reevaluation_on_the_grid() {
    let aero = AeroMatrices::new(&geometry());
    let s = RfaSettings::default();
    let rfa = RogerRfa::fit(&aero, &s).unwrap();
    let ks = s.grid();
    let targets: Vec<_> = ks.iter().map(|&k| aero.qa(k)).collect();
    for (&k, q) in ks.iter().zip(&targets) {
        let ap = rfa.eval(k);
        for i in 0..3 {
            for j in 0..3 {
                let scale = targets
                    .iter()
                    .map(|t| t[(i, j)].norm())
                    .fold(0.0f64, f64::max);
                let e = (ap[(i, j)] - q[(i, j)]).norm();
                assert!(e <= rfa.report.rel_max_error[(i, j)] * scale * (1.0 + 1e-12) + 1e-300);
            }
        }
    }
    assert!(rfa.report.worst() < 1e-2, "worst {}", rfa.report.worst());
}

/// The thesis' printed normal equations (Eq. 33, with the sign of P₂ corrected) give the
/// same coefficients as the QR solve.
#[test]
fn qr_fit_equals_corrected_normal_equations() {
    let aero = AeroMatrices::new(&geometry());
    let s = RfaSettings::default();
    let rfa = RogerRfa::fit(&aero, &s).unwrap();
    let nu = s.lags.len() + 3;
    let mut P1 = Mat::<f64>::zeros(nu, nu);
    let mut P2 = Mat::<f64>::zeros(nu, 9);
    for &k in &s.grid() {
        let (br, bi) = basis_rows(k, &s.lags);
        let q = aero.qa(k);
        for r in 0..nu {
            for c in 0..nu {
                P1[(r, c)] += br[r] * br[c] + bi[r] * bi[c];
            }
            for e in 0..9 {
                let (i, j) = (e / 3, e % 3);
                P2[(r, e)] += br[r] * q[(i, j)].re + bi[r] * q[(i, j)].im;
            }
        }
    }
    let c = P1.partial_piv_lu().solve(&P2);
    // Compare through the fitted function rather than coefficients (normal equations
    // lose digits to the squared condition number).
    for &k in &[0.0, 0.3, 1.0, 2.0] {
        let a = rfa.eval(k);
        let mut b = Mat::<Complex64>::zeros(3, 3);
        let sk = Complex64::new(0.0, k);
        let mut w = vec![Complex64::new(1.0, 0.0), sk, sk * sk];
        w.extend(s.lags.iter().map(|&r| sk / (sk + r)));
        for e in 0..9 {
            let (i, j) = (e / 3, e % 3);
            b[(i, j)] = (0..nu).map(|r| w[r] * c[(r, e)]).sum();
        }
        for i in 0..3 {
            for j in 0..3 {
                let scale = a[(i, j)].norm().max(1e-3);
                assert!((a[(i, j)] - b[(i, j)]).norm() / scale < 1e-5);
            }
        }
    }
}

#[test]
fn each_bad_setting_names_its_field() {
    let mut s = RfaSettings::default();
    s.lags.clear();
    assert!(matches!(s.validate(), Err(ParamError::BadLength { field, .. }) if field == "lags"));
    let mut s = RfaSettings::default();
    s.lags[2] = -0.1;
    assert!(
        matches!(s.validate(), Err(ParamError::OutOfRange { field, .. }) if field == "lags[2]")
    );
    let mut s = RfaSettings::default();
    s.lags[3] = f64::NAN;
    assert!(matches!(s.validate(), Err(ParamError::NotFinite { field, .. }) if field == "lags[3]"));
    let mut s = RfaSettings::default();
    s.lags[4] = s.lags[1];
    assert!(matches!(s.validate(), Err(ParamError::Duplicate { field, .. }) if field == "lags[4]"));
    let s = RfaSettings {
        k_max: 0.0,
        ..Default::default()
    };
    assert!(matches!(s.validate(), Err(ParamError::OutOfRange { field, .. }) if field == "k_max"));
    let s = RfaSettings {
        n_k: 5,
        ..Default::default()
    };
    assert!(matches!(s.validate(), Err(ParamError::BadLength { field, .. }) if field == "n_k"));
}
