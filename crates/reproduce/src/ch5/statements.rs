//! `ch5`: the further statements of §5.2–5.4 read off the three scenarios' sweeps (direction
//! agreement, band edges, onset speeds and frequencies, modal-IC ranges, divergence below V_F).

use super::lco::{amplitude, complex, not_simple, same, same_flags, simple};
use super::{V_F2_GAMMA, V_F3_GAMMA};
use crate::readouts::{claim, fraction, longest_run, monotone};
use crate::{record, Output, ReproError};
use studies::sweep::{Classification, Point};

/// `V_F1^γ` of the inner-of-tab sub-linear system (Table 5: 2.13 m/s; the `linear` target
/// computes 2.131 m/s).
const V_F1_GAMMA: f64 = 2.13;

/// Further §5.2–5.4 statements read off the sweeps (`results`: scenario, increasing and
/// decreasing branches on the ascending grid `speeds`); `hinges` are the (displacement, rate)
/// states of β and γ.
pub(super) fn further_statements(
    results: &[(&str, Vec<Point>, Vec<Point>)],
    speeds: &[f64],
    vf: f64,
    hinges: [(usize, usize); 2],
    out: &mut Output,
) -> Result<(), ReproError> {
    use Classification::{Divergent, Lco, QuasiPeriodicOrChaotic as Qp};
    let r = &mut out.records;
    let pct = |v: f64| 100.0 * v / vf;
    let band = |lo: f64, hi: f64| -> Vec<usize> {
        (0..speeds.len())
            .filter(|&i| lo < speeds[i] && speeds[i] < hi)
            .collect()
    };
    let [(_, up1, down1), (_, up2, down2), (_, up3, down3)] = results else {
        return Err(ReproError::Integration(
            "chapter 5 needs three scenarios".into(),
        ));
    };
    let moving = |p: &Point| matches!(p.class, Lco | Qp);
    let range = |id: &str, flags: &[bool], thesis: [Option<f64>; 2], src: [&str; 2]| {
        longest_run(flags)
            .map(|run| {
                [
                    (format!("{id}_lo"), thesis[0], src[0], run.start),
                    (format!("{id}_hi"), thesis[1], src[1], run.end - 1),
                ]
                .into_iter()
                .map(|(id, t, s, k)| record(&id, s, t, pct(speeds[k]), "%"))
                .collect::<Result<Vec<_>, _>>()
            })
            .transpose()
            .map(Option::unwrap_or_default)
    };

    // Scenario i: no speed where both directions reach the same steady state (§5.3).
    let f1 = same_flags(up1, down1);
    r.push(record(
        "A3.ch5.i.n_speeds_same_lco_both_directions",
        "§5.3 (scenario i: \"there is no airspeed range reaching the same steady state\" in the two directions)",
        Some(0.0),
        f1.iter().filter(|&&b| b).count() as f64,
        "count",
    )?);
    r.extend(range(
        "A3.ch5.i.same_lco_range",
        &f1,
        [None, None],
        ["§5.3 (ours: longest range where both directions reach the same LCO)"; 2],
    )?);
    // Fig. 38 at the grid speed nearest 30 % V_F.
    if let Some(k) = (0..speeds.len()).min_by(|&a, &b| {
        (pct(speeds[a]) - 30.0)
            .abs()
            .total_cmp(&(pct(speeds[b]) - 30.0).abs())
    }) {
        let at = pct(speeds[k]);
        r.push(record(
            "A3.ch5.i.fig38.decreasing.n_inversion_points",
            &format!("Fig. 38 (V/V_F = {at:.1} %, decreasing: a simple LCO with \"only two inversion points\" per period)"),
            Some(2.0),
            down1[k].extremes.first().map_or(0, |e| e.len()) as f64,
            "count",
        )?);
        r.push(claim(
            "A3.ch5.i.fig38.increasing.quasi_periodic",
            &format!("Fig. 38 (V/V_F = {at:.1} %, increasing: \"a quasi-periodic solution\")"),
            up1[k].class == Qp,
        )?);
    }
    // §5.4: the complex LCO of i "from V/V_F ≈ 48 % until V_F" (increasing branch, the first of
    // four consecutive complex LCOs as A3.ch5.i.complex_lco_from_V_over_VF).
    let from = (0..up1.len().saturating_sub(3)).find(|&i| (i..i + 4).all(|j| complex(&up1[j])));
    if let Some(i) = from {
        r.push(record(
            "A3.ch5.i.complex_lco_from_V_over_VF.sec5_4",
            "§5.4 (\"more complex LCO, from V/V_F ≈ 48 %\"; as A3.ch5.i.complex_lco_from_V_over_VF)",
            Some(48.0),
            pct(up1[i].value),
            "%",
        )?);
        let end = (i..up1.len())
            .take_while(|&j| complex(&up1[j]))
            .last()
            .unwrap_or(i);
        r.push(record(
            "A3.ch5.i.complex_lco_up_to_V_over_VF",
            "§5.3–5.4 (the complex LCO is kept \"until V_F\"; last speed of that increasing-branch range)",
            Some(100.0),
            pct(up1[end].value),
            "%",
        )?);
    }
    let n_complex = |up: &[Point], down: &[Point]| {
        up.iter()
            .zip(down)
            .filter(|(a, b)| not_simple(a) || not_simple(b))
            .count()
    };
    let (c1, c3) = (n_complex(up1, down1), n_complex(up3, down3));
    for (id, n) in [("i", c1), ("iii", c3)] {
        r.push(record(
            &format!("A3.ch5.{id}.n_speeds_complex_lco"),
            "§5.4 (ours: grid speeds with an LCO of more than two inversion points per period on a hinge, either direction)",
            None,
            n as f64,
            "count",
        )?);
    }
    r.push(claim(
        "A3.ch5.i_vs_iii.larger_complex_lco_range_in_i",
        "§5.4 (\"scenario i. present a larger range with more complex LCO\" than iii.)",
        c1 > c3,
    )?);

    // Scenario ii (§5.3, §5.3.3).
    let b12 = band(V_F1_GAMMA, V_F2_GAMMA);
    r.push(record(
        "A3.ch5.ii.qp_VF1_VF2.fraction_both_directions",
        "§5.3 (\"quasi-periodic solutions are observed for the range V_F1^γ < V < V_F2^γ\"; share of grid speeds, both directions)",
        Some(1.0),
        fraction(b12.iter().map(|&i| up2[i].class == Qp && down2[i].class == Qp)),
        "-",
    )?);
    r.extend(range(
        "A3.ch5.ii.same_lco_range",
        &same_flags(up2, down2),
        [Some(55.4), None],
        [
            "§5.3 (\"the same LCO is obtained for V > V_F3^γ regardless the direction\"; V_F3^γ = 55.4 % V_F, Table 5)",
            "§5.3 (ours: end of that range)",
        ],
    )?);
    let b23 = band(V_F2_GAMMA, V_F3_GAMMA);
    r.push(record(
        "A3.ch5.ii.VF2_VF3.decreasing_simple_lco_fraction",
        "§5.3 (V_F2^γ < V < V_F3^γ: \"the branch of the simple LCO with two inversion points is kept when the airspeed is decreased\")",
        Some(1.0),
        fraction(b23.iter().map(|&i| simple(&down2[i]))),
        "-",
    )?);
    r.push(record(
        "A3.ch5.ii.VF2_VF3.increasing_complex_lco_fraction",
        "§5.3 (V_F2^γ < V < V_F3^γ: \"a more complex LCO appears when increasing the airspeed\")",
        Some(1.0),
        fraction(b23.iter().map(|&i| not_simple(&up2[i]))),
        "-",
    )?);
    // §5.3.3: the decreasing branch's simple LCO, from its lowest speed upwards.
    if let Some(k0) = down2.iter().position(simple) {
        let run: Vec<&Point> = down2[k0..].iter().take_while(|p| simple(p)).collect();
        let amps: Vec<f64> = run.iter().filter_map(|p| amplitude(p, 0)).collect();
        let f: Vec<f64> = run.iter().map(|p| p.f1_hz).collect();
        r.push(record(
            "A3.ch5.ii.decreasing.simple_lco_from_V_over_VF",
            "§5.3.3 (\"the smallest airspeed at which this simple LCO of scenario ii. appears is around V_F2^γ\"; 22.0 % in Table 5)",
            Some(22.0),
            pct(down2[k0].value),
            "%",
        )?);
        if let Some(&a0) = amps.first() {
            r.push(record(
                "A3.ch5.ii.decreasing.simple_lco_onset_gamma_over_delta",
                "§5.3.3 (\"with amplitude close to the freeplay boundary\"; max |γ| / δ^γ at that speed)",
                Some(1.0),
                a0 / 0.4,
                "-",
            )?);
        }
        r.push(claim(
            "A3.ch5.ii.decreasing.simple_lco_amplitude_grows_with_V",
            "§5.3.3 (\"it keeps growing as the airspeed goes towards V_F\"; max |γ| at every step of the branch)",
            monotone(&amps, false, 0.0),
        )?);
        let mean = f.iter().sum::<f64>() / f.len() as f64;
        let (fmin, fmax) = f
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        for (id, t, v) in [
            ("mean", Some(25.9), mean),
            ("min", None, fmin),
            ("max", None, fmax),
        ] {
            r.push(record(
                &format!("A3.ch5.ii.decreasing.simple_lco_f1_hz.{id}"),
                "§5.3.3 (f₁^γ \"close to the frequency of nominal flutter condition (f_F = 25.9 Hz)\"; over the branch)",
                t,
                v,
                "Hz",
            )?);
        }
        let f_i = up1
            .iter()
            .chain(down1.iter())
            .filter(|p| simple(p))
            .map(|p| p.f1_hz)
            .fold(f64::MIN, f64::max);
        r.push(claim(
            "A3.ch5.ii_vs_i.simple_lco_f1_higher",
            "§5.3.3 (the simple LCO of ii. has f₁ \"higher than the fundamental frequency of the simple LCO for scenario i.\"; lowest ii. vs highest i.)",
            fmin > f_i,
        )?);
    }
    // §5.4: lowest speed with an LCO or quasi-periodic motion, in either direction.
    for (name, up, down, t, src) in [
        (
            "i",
            up1,
            down1,
            0.0,
            "§5.4 (\"any small amount larger than zero for scenario i.\")",
        ),
        (
            "ii",
            up2,
            down2,
            22.0,
            "§5.4 (\"V ≈ V_F2^γ for scenario ii.\"; 22.0 % in Table 5)",
        ),
    ] {
        if let Some((a, _)) = up.iter().zip(down).find(|(a, b)| moving(a) || moving(b)) {
            let id = format!("A3.ch5.{name}.sustained_motion_start_V_over_VF");
            r.push(record(&id, src, Some(t), pct(a.value), "%")?);
        }
    }

    // Scenario iii (§5.3, §5.3.3): the decreasing branch's LCO the increasing one does not reach.
    let hyst: Vec<bool> = up3
        .iter()
        .zip(down3)
        .map(|(a, b)| b.class == Lco && !same(a, b))
        .collect();
    r.extend(range(
        "A3.ch5.iii.decreasing_only_lco",
        &hyst,
        [Some(27.0), Some(47.0)],
        ["§5.3 (\"the decreasing direction reaches a LCO for 27 % < V/V_F < 47 %\"; longest range of decreasing-branch LCOs the increasing branch does not reach)"; 2],
    )?);
    r.push(record(
        "A3.ch5.iii.increasing_qp_27_47.fraction",
        "§5.3 (27 % < V/V_F < 47 %: \"the increasing direction presents quasi-periodic solutions\")",
        Some(1.0),
        fraction(band(0.27 * vf, 0.47 * vf).into_iter().map(|i| up3[i].class == Qp)),
        "-",
    )?);
    let mut types: Vec<Vec<usize>> = up3
        .iter()
        .chain(down3.iter())
        .filter(|p| pct(p.value) > 90.0 && p.class == Lco)
        .map(|p| p.extremes.iter().map(|e| e.len()).collect())
        .collect();
    types.sort();
    types.dedup();
    r.push(record(
        "A3.ch5.iii.above_90.n_lco_types",
        "§5.3.3 (ours: LCOs above 90 % V_F told apart by their inversion points per period, both directions)",
        None,
        types.len() as f64,
        "count",
    )?);
    r.push(claim(
        "A3.ch5.iii.above_90.different_lco_types",
        "§5.3.3 (\"for speeds greater than V/V_F = 90 %, different types of LCO appear\")",
        types.len() >= 2,
    )?);

    // §5.2: divergence only above V_F. A grid point is divergent when any state exceeds 10.
    let mut diverges = false;
    for (name, up, down) in results {
        let Some(p) = up
            .iter()
            .zip(down)
            .find_map(|(a, b)| [a, b].into_iter().find(|p| p.class == Divergent))
        else {
            continue;
        };
        diverges = true;
        let max_abs = |pick: fn(&(usize, usize)) -> usize| {
            hinges
                .iter()
                .filter_map(|h| p.x_end.get(pick(h)))
                .fold(0.0f64, |m, x| m.max(x.abs()))
        };
        let (hinge, rate) = (max_abs(|h| h.0).to_degrees(), max_abs(|h| h.1));
        for (id, src, t, v, unit) in [
            ("divergence_from_V_over_VF", "§5.2 (V_F, \"above which all scenarios experience the oscillating divergence\"; lowest grid speed classified divergent: a state beyond 10)", Some(100.0), pct(p.value), "%"),
            ("divergence.max_abs_hinge_deg_at_stop", "§5.2 (ours: largest |β|, |γ| when that run stopped)", None, hinge, "deg"),
            ("divergence.max_abs_hinge_rate_at_stop", "§5.2 (ours: largest |β'|, |γ'| when that run stopped; the bound is 10 in SI units)", None, rate, "rad/s"),
            ("divergence.t_stop_s", "§5.2 (ours: time at which that run stopped)", None, p.t_stop, "s"),
        ] {
            r.push(record(&format!("A3.ch5.{name}.{id}"), src, t, v, unit)?);
        }
    }
    r.push(claim(
        "A3.ch5.no_divergence_below_VF",
        "§5.2 (divergence only above V_F: no divergent grid speed below V_F in any scenario)",
        !diverges,
    )?);

    // §5.4: fundamental frequencies, at the same speed and direction where both are LCOs.
    let pairs = |a: (&[Point], &[Point]), b: (&[Point], &[Point])| -> Vec<(f64, f64)> {
        a.0.iter()
            .zip(b.0)
            .chain(a.1.iter().zip(b.1))
            .filter(|(p, q)| p.class == Lco && q.class == Lco)
            .map(|(p, q)| (p.f1_hz, q.f1_hz))
            .collect()
    };
    let i_iii = pairs((up1, down1), (up3, down3));
    r.push(record(
        "A3.ch5.iii_vs_i.max_rel_f1_diff",
        "§5.4 (iii. vs i.: \"No significant differences are found in the value of the fundamental frequency\"; largest |f_iii − f_i|/f_i)",
        None,
        i_iii.iter().map(|(a, b)| ((b - a) / a).abs()).fold(0.0, f64::max),
        "-",
    )?);
    r.push(record(
        "A3.ch5.ii_vs_iii.fraction_f1_ii_above_iii",
        "§5.4 (\"the fundamental frequency is larger for scenario ii.\" than iii.; share of same-speed, same-direction LCO pairs)",
        Some(1.0),
        fraction(pairs((up2, down2), (up3, down3)).into_iter().map(|(a, b)| a > b)),
        "-",
    )?);
    Ok(())
}
