//! Nondimensional parameters (src/nondim.rs).

use std::f64::consts::PI;

use aeromodel::{LiteratureScale, NondimensionalParams, ParamError};

fn lpw() -> NondimensionalParams {
    NondimensionalParams {
        span: 1.0,
        b: 0.5,
        omega_alpha_rad_s: 50.0,
        mu: 100.0,
        omega_bar: 0.2,
        a_h: -0.5,
        x_alpha: 0.25,
        r_alpha: 0.5,
        zeta_h: 0.01,
        zeta_alpha: 0.02,
        c: None,
        x_beta: None,
        r_beta: None,
        omega_beta_bar: None,
        zeta_beta: None,
    }
}

/// The dimensional section gives back the nondimensional parameters (to round-off).
#[test]
fn dimensional_section_has_the_nondimensional_parameters() {
    let n = lpw();
    let rho = 1.225;
    let p = n.to_section(rho).unwrap();
    assert_eq!(p.n_dof(), 2);
    let close = |a: f64, b: f64| assert!((a - b).abs() <= 1e-14 * b.abs().max(1.0), "{a} {b}");
    close(p.m / (PI * rho * p.b * p.b), n.mu);
    close(p.s_alpha / (p.m * p.b), n.x_alpha);
    close((p.i_alpha / (p.m * p.b * p.b)).sqrt(), n.r_alpha);
    let wa = (p.k_alpha / p.i_alpha).sqrt();
    close(wa, n.omega_alpha_rad_s);
    let wh = (p.k_h / p.m).sqrt();
    close(wh / wa, n.omega_bar);
    close(p.damping.d_h / (2.0 * p.m * wh), n.zeta_h);
    close(p.damping.d_alpha / (2.0 * p.i_alpha * wa), n.zeta_alpha);
    let s = LiteratureScale::of(&p).unwrap();
    close(s.u_star(6.285 * 0.5 * 50.0), 6.285);
}

/// Control-surface terms make a 3-DOF section with Theodorsen's x_β, r_β (over the total
/// mass) and ω_β.
#[test]
fn control_surface_terms_make_a_three_dof_section() {
    let n = NondimensionalParams {
        c: Some(0.6),
        x_beta: Some(0.01),
        r_beta: Some(0.06),
        omega_beta_bar: Some(1.5),
        zeta_beta: Some(0.03),
        ..lpw()
    };
    let p = n.to_section(1.0).unwrap();
    assert_eq!(p.n_dof(), 3);
    let (c, i_beta, s_beta, k_beta) = p.control_surface().unwrap();
    assert_eq!(c, 0.6);
    assert!((s_beta / (p.m * p.b) - 0.01).abs() < 1e-16);
    assert!(((i_beta / (p.m * p.b * p.b)).sqrt() - 0.06).abs() < 1e-15);
    let wb = (k_beta / i_beta).sqrt();
    assert!((wb / 50.0 - 1.5).abs() < 1e-14);
    assert!((p.damping.d_beta / (2.0 * i_beta * wb) - 0.03).abs() < 1e-15);
}

#[test]
fn bad_parameters_name_their_field() {
    let field = |n: NondimensionalParams| match n.to_section(1.225) {
        Err(ParamError::OutOfRange { field, .. } | ParamError::Missing { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(field(NondimensionalParams { mu: 0.0, ..lpw() }), "mu");
    assert_eq!(
        field(NondimensionalParams {
            r_alpha: 0.2,
            ..lpw()
        }),
        "r_alpha"
    );
    assert_eq!(
        field(NondimensionalParams {
            c: Some(0.6),
            ..lpw()
        }),
        "x_beta"
    );
    assert_eq!(field(NondimensionalParams { a_h: 1.0, ..lpw() }), "a_h");
}
