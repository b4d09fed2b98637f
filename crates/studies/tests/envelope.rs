//! The branch queries of `studies::envelope` (issue 28) on branches whose answer is known by
//! construction: the onset at the located bifurcation that begins the lowest stable segment,
//! at the range bound, between points; the trigger as the largest unstable amplitude below the
//! stable one.

use studies::envelope::{onset, stable_amplitude, trigger, BranchOrbit, Located, Trigger};

fn o(speed: f64, amplitude: f64, stable: bool) -> BranchOrbit {
    BranchOrbit {
        speed,
        amplitude,
        stable,
    }
}

fn located(kind: &str, speed: f64, branch: usize) -> Located {
    Located {
        kind: kind.into(),
        speed,
        branch,
        uncertainty: 1e-10,
        step: None,
        step_fraction: None,
    }
}

#[test]
fn the_onset_is_the_bifurcation_that_begins_the_lowest_stable_segment() {
    // Branch 0: unstable below 12, stable 12–30 (a fold at 11.5 between the points);
    // branch 1: stable from 20 only.
    let b0 = vec![o(10.0, 1.0, false), o(12.0, 1.2, true), o(30.0, 2.0, true)];
    let b1 = vec![o(20.0, 0.5, true), o(25.0, 0.6, true)];
    let loc = vec![located("fold", 11.5, 0), located("grazing", 13.0, 0)];
    let on = onset(&[b0.clone(), b1], &loc, 10.0).unwrap();
    assert_eq!((on.speed, on.kind.as_str(), on.branch), (11.5, "fold", 0));
    // Without the located fold: half-way between the two points, with that uncertainty.
    let on = onset(&[b0], &[], 10.0).unwrap();
    assert_eq!(
        (on.speed, on.kind.as_str(), on.uncertainty),
        (11.0, "between-points", 1.0)
    );
    // Stable down to the range's lower end: the onset is at or below it.
    let on = onset(&[vec![o(5.0, 1.0, true), o(6.0, 1.1, true)]], &[], 5.0).unwrap();
    assert_eq!((on.speed, on.kind.as_str()), (5.0, "range-bound"));
    // A stable branch that stops above the bound for another reason.
    let on = onset(&[vec![o(6.0, 1.0, true), o(7.0, 1.1, true)]], &[], 5.0).unwrap();
    assert_eq!(on.kind, "branch-end");
    assert!(onset(&[vec![o(6.0, 1.0, false)]], &[], 5.0).is_none());
}

#[test]
fn with_two_bifurcations_in_one_step_the_onset_is_the_one_next_to_the_stable_point() {
    // Unstable at 9.27, stable from 10.02: a Neimark–Sacker point (9.404) and a period
    // doubling (9.547) both lie between them. The orbit is unstable until the last crossing,
    // the period doubling; a fold below the unstable point is not between them.
    let b0 = vec![o(9.27, 1.0, false), o(10.02, 1.2, true), o(12.0, 1.4, true)];
    let loc = vec![
        located("fold", 9.0, 0),
        located("neimark-sacker", 9.404, 0),
        located("period-doubling", 9.547, 0),
    ];
    let on = onset(&[b0], &loc, 5.0).unwrap();
    assert_eq!((on.speed, on.kind.as_str()), (9.547, "period-doubling"));
    // The same walked downwards (stable first): the same answer.
    let b1 = vec![o(12.0, 1.4, true), o(10.02, 1.2, true), o(9.27, 1.0, false)];
    let on = onset(&[b1], &loc, 5.0).unwrap();
    assert_eq!((on.speed, on.kind.as_str()), (9.547, "period-doubling"));
}

#[test]
fn several_crossings_in_one_step_are_ordered_by_their_place_in_it() {
    // Unstable at 16.42, stable at 16.67, and in the step between them a grazing at 15.96
    // (the branch dips and turns back) and then, along the path, a period doubling at 16.60:
    // the period doubling is the last crossing.
    let b0 = vec![
        o(16.42, 1.0, false),
        o(16.67, 1.2, true),
        o(18.0, 1.4, true),
    ];
    let at = |kind: &str, speed: f64, step: usize, f: f64| Located {
        step: Some(step),
        step_fraction: Some(f),
        ..located(kind, speed, 0)
    };
    let loc = vec![
        at("period-doubling", 16.60, 0, 0.9),
        at("grazing", 15.96, 0, 0.5),
    ];
    let on = onset(std::slice::from_ref(&b0), &loc, 5.0).unwrap();
    assert_eq!((on.speed, on.kind.as_str()), (16.60, "period-doubling"));
    // A fold near the stable point in speed but first along the path: not the onset.
    let loc = vec![at("fold", 16.65, 0, 0.2), at("grazing", 16.5, 0, 0.8)];
    let on = onset(&[b0], &loc, 5.0).unwrap();
    assert_eq!((on.speed, on.kind.as_str()), (16.5, "grazing"));
    // Walked the other way: stable point first, the step's fractions from it.
    let b2 = vec![
        o(18.0, 1.4, true),
        o(16.67, 1.2, true),
        o(16.42, 1.0, false),
    ];
    let loc = vec![at("fold", 16.65, 1, 0.8), at("grazing", 16.5, 1, 0.2)];
    let on = onset(&[b2], &loc, 5.0).unwrap();
    assert_eq!((on.speed, on.kind.as_str()), (16.5, "grazing"));
}

#[test]
fn a_bifurcation_of_another_passage_of_the_branch_is_not_the_onset() {
    // Up to 8 m/s, a fold, down to 6.5 m/s, a fold, and up again: stable from 7.41 m/s on the
    // third passage. Its step 7.03 -> 7.41 (step 5) holds the period doubling at 7.053; the
    // one at 7.290 lies between the same speeds but on the passage down (step 2).
    let b0 = vec![
        o(7.0, 1.0, false),
        o(7.5, 1.1, false),
        o(8.0, 1.2, false),
        o(7.0, 1.3, false),
        o(6.5, 1.4, false),
        o(7.03, 1.5, false),
        o(7.41, 1.6, true),
        o(8.0, 1.7, true),
    ];
    let mut pd_down = located("period-doubling", 7.290, 0);
    pd_down.step = Some(2);
    let mut pd_up = located("period-doubling", 7.053, 0);
    pd_up.step = Some(5);
    let on = onset(std::slice::from_ref(&b0), &[pd_down.clone(), pd_up], 5.0).unwrap();
    assert_eq!((on.speed, on.kind.as_str()), (7.053, "period-doubling"));
    // Located by speed alone (no steps), the nearer one of the other passage would be taken.
    pd_down.step = None;
    let on = onset(&[b0], &[pd_down, located("period-doubling", 7.053, 0)], 5.0).unwrap();
    assert_eq!(on.speed, 7.290);
}

#[test]
fn the_trigger_is_the_unstable_lco_below_the_stable_one_or_any_disturbance() {
    let at = [
        o(20.0, 0.4, false),
        o(20.0, 0.7, false),
        o(20.0, 1.5, true),
        o(20.0, 2.0, false),
    ];
    assert_eq!(stable_amplitude(&at), Some(1.5));
    assert_eq!(trigger(&at, Some(true)), Trigger::Amplitude(0.7));
    assert_eq!(trigger(&at, Some(false)), Trigger::AnyDisturbance);
    assert_eq!(trigger(&at, None), Trigger::Unknown);
    assert_eq!(trigger(&at[2..3], Some(true)), Trigger::NotFound);
    assert_eq!(trigger(&at[..2], Some(true)), Trigger::NoStableLco);
}
