//! What an LCO is in chapter 5's read-outs (`reproduce::ch5`): its identity up to where its
//! period starts, its mirror image, one orbit whatever the count of its inversion points, and
//! a modal-IC LCO on a sweep branch.

mod lco {
    use reproduce::ch5::same;
    use studies::sweep::{Classification, Point};

    fn point(extremes: Vec<Vec<f64>>, f: f64) -> Point {
        Point {
            value: 10.0,
            class: Classification::Lco,
            extremes,
            f1_hz: f,
            harmonics: vec![],
            mean: 0.0,
            lco_frequency_hz: Some(f),
            t_stop: 1.0,
            periodicity: None,
            spectrum_dt: 1e-3,
            chattered: false,
            still_decaying: false,
            x_end: vec![],
        }
    }

    /// One orbit whose small secondary extreme one run resolves and the other does not is
    /// one LCO (the §5.4 read-out); a different amplitude or frequency is not.
    #[test]
    fn same_lco_ignores_the_count_of_inversion_points() {
        let a = point(vec![vec![0.01, -0.008], vec![0.003, -0.003]], 12.0);
        let b = point(
            vec![vec![0.01, 0.0041, 0.00409, -0.008], vec![0.003, -0.003]],
            12.0 * (1.0 + 1e-7),
        );
        assert!(same(&a, &b) && same(&b, &a));
        let c = point(vec![vec![0.0101, -0.008], vec![0.003, -0.003]], 12.0);
        assert!(!same(&a, &c));
        let d = point(vec![vec![0.01, -0.008], vec![0.003, -0.003]], 12.1);
        assert!(!same(&a, &d));
    }
}

mod modal {
    use reproduce::ch5::{mirror, on_branch, same_signature, signature};
    use studies::sweep::{Classification, Point};

    fn lco(extremes: Vec<f64>, class: Classification, f1_hz: f64) -> Point {
        Point {
            value: 6.0,
            class,
            extremes: vec![extremes, vec![0.1, -0.1]],
            f1_hz,
            harmonics: vec![],
            mean: 0.0,
            lco_frequency_hz: None,
            t_stop: 0.0,
            periodicity: None,
            spectrum_dt: 1e-3,
            chattered: false,
            still_decaying: false,
            x_end: vec![],
        }
    }

    /// LCO identity: order-free, mirror images distinct but recognised, QP branch points
    /// matched by range and frequency.
    #[test]
    fn lcos_are_told_apart_and_mirrors_paired() {
        let a = lco(vec![0.01, -0.008], Classification::Lco, 12.0);
        let shifted = lco(vec![-0.008, 0.01 + 1e-8], Classification::Lco, 12.0);
        let m = lco(vec![-0.01, 0.008], Classification::Lco, 12.0);
        assert!(same_signature(&signature(&a), &signature(&shifted)));
        assert!(!same_signature(&signature(&a), &signature(&m)));
        assert!(same_signature(&mirror(&signature(&a)), &signature(&m)));
        assert!(on_branch(&a, &m) && on_branch(&m, &a));
        let other = lco(vec![0.012, -0.008], Classification::Lco, 12.0);
        assert!(!on_branch(&a, &other));
        let qp = lco(
            vec![0.01, -0.007, 0.009, -0.008],
            Classification::QuasiPeriodicOrChaotic,
            12.05,
        );
        assert!(on_branch(&qp, &a));
        let qp_slow = lco(
            vec![0.01, -0.008],
            Classification::QuasiPeriodicOrChaotic,
            3.0,
        );
        assert!(!on_branch(&qp_slow, &a));
        assert!(!on_branch(&lco(vec![], Classification::Decay, 0.0), &a));
    }
}

mod portraits {
    use reproduce::ch5::{mirror, same_signature, signature};
    use studies::sweep::{Classification, Point};

    fn lco(extremes: Vec<f64>) -> Point {
        Point {
            value: 10.0,
            class: Classification::Lco,
            extremes: vec![extremes],
            f1_hz: 10.0,
            harmonics: vec![],
            mean: 0.0,
            lco_frequency_hz: Some(10.0),
            t_stop: 1.0,
            periodicity: None,
            spectrum_dt: 1e-3,
            chattered: false,
            still_decaying: false,
            x_end: vec![],
        }
    }

    /// The symmetry test of Fig. 46 tells a unique (self-mirror) LCO from one with a mirror
    /// partner.
    #[test]
    fn unique_and_mirror_lcos_are_told_apart() {
        let symmetric = signature(&lco(vec![0.02, -0.02]));
        assert!(same_signature(&symmetric, &mirror(&symmetric)));
        let a = lco(vec![0.01, -0.02]);
        assert!(!same_signature(&signature(&a), &mirror(&signature(&a))));
        let same = lco(vec![-0.02, 0.01]);
        let mirrored = lco(vec![0.02, -0.01]);
        assert!(same_signature(&signature(&a), &signature(&same)));
        assert!(!same_signature(&signature(&a), &signature(&mirrored)));
        assert!(same_signature(
            &signature(&a),
            &mirror(&signature(&mirrored))
        ));
    }
}
