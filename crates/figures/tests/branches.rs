//! The series of continuation figures (`figures::branches`): one style per bifurcation kind,
//! in a fixed order, and LCO branch lines of one colour, dashed where unstable.

use figures::{bifurcation_series, lco_branch_series, Plot, Series};
use studies::continuation::KindPoints;

use crate::common::{legend_line, legend_marker, legend_text};

fn kind_points(kinds: &[orbits::BifurcationKind]) -> Vec<KindPoints> {
    kinds
        .iter()
        .enumerate()
        .map(|(i, k)| (*k, vec![(i as f64, 1.0 + i as f64)]))
        .collect()
}

/// A figure of `extra` auto-styled line series followed by the bifurcation series of
/// `kinds`.
fn bifurcation_figure(extra: usize, kinds: &[orbits::BifurcationKind]) -> String {
    let mut plot = Plot::new("t", "V [m/s]", "max beta [deg]");
    for i in 0..extra {
        let pts = (0..50).map(|j| (j as f64, (i + j) as f64)).collect();
        plot = plot.with(Series::new(format!("other {i}"), pts));
    }
    for s in bifurcation_series(&kind_points(kinds)) {
        plot = plot.with(s);
    }
    plot.svg().unwrap()
}

#[test]
fn each_bifurcation_kind_has_one_style_whatever_the_figure_holds() {
    use orbits::BifurcationKind as K;
    // Issue 24 item 13: the same kind in figures of other company and order.
    let a = bifurcation_figure(0, &[K::NeimarkSacker, K::Grazing]);
    let b = bifurcation_figure(3, &[K::Grazing, K::Fold, K::NeimarkSacker]);
    let c = bifurcation_figure(1, &[K::SymmetryBreaking, K::BranchPoint, K::Grazing]);
    for (kind, figs) in [
        ("neimark-sacker", vec![&a, &b]),
        ("grazing", vec![&a, &b, &c]),
    ] {
        let first = legend_marker(figs[0], kind);
        for f in &figs[1..] {
            assert_eq!(legend_marker(f, kind), first, "{kind}");
        }
    }
    // Distinct kinds look distinct, and no auto-styled series takes a kind's colour.
    let all = [
        K::Fold,
        K::PeriodDoubling,
        K::NeimarkSacker,
        K::SymmetryBreaking,
        K::BranchPoint,
        K::Grazing,
    ];
    let d = bifurcation_figure(8, &all);
    let looks: Vec<_> = all.iter().map(|k| legend_marker(&d, k.name())).collect();
    for (i, x) in looks.iter().enumerate() {
        for y in &looks[i + 1..] {
            assert_ne!(x, y);
            assert_ne!(x.1, y.1, "two kinds share a colour");
        }
    }
    for i in 0..8 {
        let line = legend_line(&d, &format!("other {i}"));
        assert!(
            looks.iter().all(|l| l.1 != line),
            "other {i} has a bifurcation colour {line}"
        );
    }
}

#[test]
fn bifurcation_kinds_are_listed_in_a_fixed_order() {
    use orbits::BifurcationKind as K;
    let names = |kinds: &[K]| -> Vec<String> {
        bifurcation_series(&kind_points(kinds))
            .into_iter()
            .map(|s| s.label)
            .collect()
    };
    let want = vec![
        "fold".to_string(),
        "neimark-sacker".into(),
        "grazing".into(),
    ];
    assert_eq!(names(&[K::Grazing, K::NeimarkSacker, K::Fold]), want);
    assert_eq!(names(&[K::NeimarkSacker, K::Fold, K::Grazing]), want);
}

#[test]
fn lco_branch_lines_have_one_colour_and_unstable_ones_are_dashed() {
    let branch = |stable: &dyn Fn(usize) -> bool| -> Vec<(f64, f64, bool)> {
        (0..60)
            .map(|i| (i as f64, (i as f64).sqrt(), stable(i)))
            .collect()
    };
    let render = |branches: Vec<Vec<(f64, f64, bool)>>, extra: usize| -> String {
        let mut plot = Plot::new("t", "V [m/s]", "max beta [deg]");
        for i in 0..extra {
            let pts = (0..50).map(|j| (j as f64, (i + j) as f64)).collect();
            plot = plot.with(Series::new(format!("other {i}"), pts));
        }
        for s in lco_branch_series(&branches) {
            plot = plot.with(s);
        }
        plot.svg().unwrap()
    };
    // Only unstable orbits; stable then unstable after other series; two branches.
    let only_unstable = render(vec![branch(&|_| false)], 0);
    let mixed = render(vec![branch(&|i| i < 30)], 2);
    let two = render(vec![branch(&|i| i > 10), branch(&|i| i % 20 < 10)], 5);
    let colour = legend_line(&only_unstable, "unstable LCO");
    for f in [&mixed, &two] {
        assert_eq!(legend_line(f, "unstable LCO"), colour);
        assert_eq!(legend_line(f, "stable LCO"), colour);
    }
    for i in 0..5 {
        assert_ne!(legend_line(&two, &format!("other {i}")), colour);
    }
    // Dashed: the unstable line is many short pieces, the stable one is not.
    let pieces = |svg: &str| svg.matches(&format!(r#"stroke="{colour}""#)).count();
    let stable_only = render(vec![branch(&|_| true)], 0);
    assert!(pieces(&only_unstable) > pieces(&stable_only) + 10);
    // One entry per class, however many branches.
    assert_eq!(two.matches(&legend_text("stable LCO")).count(), 1);
    assert_eq!(two.matches(&legend_text("unstable LCO")).count(), 1);
}
