//! Butcher tableaux (thesis Eq. 12, 38, 39): the order conditions, the typed errors of bad
//! tableaux, and one RK4 step against its Taylor polynomial.

use henon::{ButcherTableau, HenonError, RkWork};

#[test]
fn rk4_satisfies_order_4_but_not_5() {
    let t = ButcherTableau::rk4();
    assert_eq!(t.verified_order(1e-14), 4);
    let rebuilt = ButcherTableau::new(t.a().to_vec(), t.b().to_vec(), t.c().to_vec(), 4);
    assert_eq!(rebuilt, Ok(t));
}

#[test]
fn rk5_of_eq_39_satisfies_all_17_conditions_up_to_order_5() {
    let t = ButcherTableau::rk5();
    let res = t.order_residuals(5);
    assert_eq!(res.len(), 17);
    for (order, name, r) in res {
        assert!(r.abs() < 1e-14, "order {order}: {name} residual {r:e}");
    }
    assert_eq!(t.verified_order(1e-14), 5);
    assert!(ButcherTableau::new(t.a().to_vec(), t.b().to_vec(), t.c().to_vec(), 5).is_ok());
}

#[test]
fn perturbed_rk5_weights_fail_the_order_check() {
    // A wrong weight must be caught by the order check, naming the condition.
    let t = ButcherTableau::rk5();
    let mut b = t.b().to_vec();
    b[2] += 1e-6;
    b[3] -= 1e-6;
    let err = ButcherTableau::new(t.a().to_vec(), b, t.c().to_vec(), 5).unwrap_err();
    assert!(
        matches!(err, HenonError::OrderCondition { order: 5, .. }),
        "{err}"
    );
}

#[test]
fn implicit_and_inconsistent_tableaux_are_rejected() {
    let err = ButcherTableau::new(vec![vec![0.5]], vec![1.0], vec![0.5], 1).unwrap_err();
    assert_eq!(
        err,
        HenonError::NotExplicit {
            row: 0,
            col: 0,
            value: 0.5
        }
    );
    let err = ButcherTableau::new(
        vec![vec![0.0, 0.0], vec![1.0, 0.0]],
        vec![0.5, 0.5],
        vec![0.0, 0.9],
        2,
    )
    .unwrap_err();
    assert!(matches!(err, HenonError::RowSum { row: 1, .. }));
    let err =
        ButcherTableau::new(vec![vec![0.0, 0.0]], vec![0.5, 0.5], vec![0.0, 1.0], 2).unwrap_err();
    assert!(matches!(
        err,
        HenonError::DimensionMismatch {
            field: "a (rows)",
            ..
        }
    ));
    let err = ButcherTableau::new(
        vec![vec![0.0, 0.0], vec![1.0, 0.0]],
        vec![0.5, 0.5],
        vec![0.0, 1.0],
        3,
    )
    .unwrap_err();
    assert!(matches!(err, HenonError::OrderCondition { order: 3, .. }));
    // Heun's method is a valid user-built second-order tableau.
    let heun = ButcherTableau::new(
        vec![vec![0.0, 0.0], vec![1.0, 0.0]],
        vec![0.5, 0.5],
        vec![0.0, 1.0],
        2,
    )
    .unwrap();
    assert_eq!(heun.verified_order(1e-14), 2);
}

#[test]
fn one_step_of_rk4_on_exponential_matches_taylor_polynomial() {
    // For y' = y, one RK4 step is exactly the degree-4 Taylor polynomial of e^h.
    let t = ButcherTableau::rk4();
    let mut work = RkWork::default();
    let mut out = [0.0];
    let h = 0.1;
    t.step(
        |_, y, dy| dy[0] = y[0],
        0.0,
        &[1.0],
        h,
        None,
        &mut work,
        &mut out,
    );
    let taylor = 1.0 + h + h * h / 2.0 + h.powi(3) / 6.0 + h.powi(4) / 24.0;
    assert!((out[0] - taylor).abs() < 1e-15);
}
