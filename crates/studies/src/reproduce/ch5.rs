//! `ch5`: freeplay in two hinges of A3 (thesis chapter 5, §5.3, §5.4; Fig. 37, 44, 48, 49):
//! scenarios *i* (CS only, δ^β = 0.2°), *ii* (tab only, δ^γ = 0.4°), *iii* (both), bifurcation
//! diagrams over 0 < V < V_F in 0.25 m/s steps in both directions, 70 s per point, initial
//! γ⁰ = 0.5° (β⁰ = 0.3° for *i*), each point from the previous one's final state (§3.3).
//!
//! The airspeed grid is V = 0.05 + 0.25 k m/s (shared/SPEC-NOTES.md: the thesis' 52.6 % V_F is
//! 13.05 m/s). Runs use the exact propagator (the thesis used RK + Hénon; the exact solution
//! removes the step size from the comparison). "Simple LCO" means two inversion points per
//! period on every observed hinge (§5.3).

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroelasticModel, Freeplay, Nonlinearities, SweepSettings};

use super::{Output, ReproError};
use crate::plot::scatter_svg;
use crate::report::Record;
use crate::sweep::{sweep_both, Case, Classification, Parameter, Point, RunSettings};

fn record(
    id: &str,
    source: &str,
    thesis: Option<f64>,
    ours: f64,
    unit: &str,
) -> Result<Record, ReproError> {
    Ok(Record::new(id, source, thesis, ours, unit)?)
}

fn sweep_err(e: crate::sweep::SweepError) -> ReproError {
    ReproError::Integration(e.to_string())
}

/// Largest |inversion point| of observed hinge `j` [deg], if the point has a steady motion.
fn amplitude(p: &Point, j: usize) -> Option<f64> {
    if matches!(p.class, Classification::Divergent | Classification::Decay) {
        return None;
    }
    let e = p.extremes.get(j)?;
    (!e.is_empty()).then(|| e.iter().map(|v| v.abs()).fold(0.0, f64::max).to_degrees())
}

/// A simple LCO: an LCO with two inversion points per period on every observed hinge.
fn simple(p: &Point) -> bool {
    p.class == Classification::Lco && p.extremes.iter().all(|e| e.len() == 2)
}

fn complex(p: &Point) -> bool {
    p.class == Classification::Lco && p.extremes.first().is_some_and(|e| e.len() > 2)
}

fn csv(points: &[Point], vf: f64) -> String {
    let mut s = String::from("speed_m_s,V_over_VF_pct,class,n_extremes_beta_or_first,max_abs_first_deg,n_extremes_second,max_abs_second_deg,f1_hz,t_stop_s\n");
    for p in points {
        let n = |j: usize| p.extremes.get(j).map_or(0, |e| e.len());
        let a = |j: usize| amplitude(p, j).unwrap_or(f64::NAN);
        s.push_str(&format!(
            "{},{},{:?},{},{},{},{},{},{}\n",
            p.value,
            100.0 * p.value / vf,
            p.class,
            n(0),
            a(0),
            n(1),
            a(1),
            p.f1_hz,
            p.t_stop
        ));
    }
    s
}

/// Runs the target.
pub fn run(progress: &dyn Fn(&str)) -> Result<Output, ReproError> {
    let mut out = Output::default();
    let model = AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A3.params()).map_err(dynsys::DynError::from)?,
        &AeroConfig::default(),
    )?;
    let vf = model
        .flutter_analysis(&SweepSettings::new(0.1, 40.0, 400), 1e-6)?
        .flutter()
        .map(|c| c.speed)
        .ok_or_else(|| ReproError::Missing {
            id: "A3.V_F".into(),
            why: "no flutter crossing".into(),
        })?;
    let speeds: Vec<f64> = (0..)
        .map(|k| 0.05 + 0.25 * k as f64)
        .take_while(|&v| v < vf)
        .collect();
    let deg = |d: f64| d.to_radians();
    let s = RunSettings {
        t_max: 70.0,
        ..Default::default()
    };
    let quiet = |_: usize, _: usize| {};
    let state = |l: usize| {
        model
            .displacement_index(l)
            .ok_or_else(|| ReproError::Integration("hinge is not a state".into()))
    };
    let (kb, kg) = (state(2)?, state(3)?);

    struct Scenario {
        name: &'static str,
        freeplays: Vec<Freeplay>,
        observe: Vec<usize>,
        x0: Vec<f64>,
    }
    let mut x_i = vec![0.0; model.n_states()];
    x_i[kb] = deg(0.3);
    let mut x_g = vec![0.0; model.n_states()];
    x_g[kg] = deg(0.5);
    let scenarios = [
        Scenario {
            name: "i",
            freeplays: vec![Freeplay::symmetric(2, deg(0.2))],
            observe: vec![2],
            x0: x_i,
        },
        Scenario {
            name: "ii",
            freeplays: vec![Freeplay::symmetric(3, deg(0.4))],
            // γ drives the detector; β (linear here) is observed for the §5.4 comparison.
            observe: vec![3, 2],
            x0: x_g.clone(),
        },
        Scenario {
            name: "iii",
            freeplays: vec![
                Freeplay::symmetric(2, deg(0.2)),
                Freeplay::symmetric(3, deg(0.4)),
            ],
            observe: vec![2, 3],
            x0: x_g,
        },
    ];
    let mut results = Vec::new();
    for sc in &scenarios {
        progress(&format!(
            "scenario {}: {} speeds up and down (parallel), 70 s max",
            sc.name,
            speeds.len()
        ));
        let case = Case {
            model: model.clone(),
            speed: speeds[0],
            nonlinearities: Nonlinearities {
                freeplays: sc.freeplays.clone(),
                ..Default::default()
            },
            observe: sc.observe.clone(),
        };
        let (up, mut down) = sweep_both(&case, Parameter::Airspeed, &speeds, &sc.x0, &s, &quiet)
            .map_err(sweep_err)?;
        down.reverse();
        out.files.push((
            format!("data/ch5_{}_increasing.csv", sc.name),
            csv(&up, vf).into_bytes(),
        ));
        out.files.push((
            format!("data/ch5_{}_decreasing.csv", sc.name),
            csv(&down, vf).into_bytes(),
        ));
        results.push((sc.name, up, down));
    }
    let pct = |v: f64| 100.0 * v / vf;
    let r = &mut out.records;
    r.push(record("A3.ch5.V_F", "Table 5", Some(24.81), vf, "m/s")?);

    // Scenario iii: lowest speed with a detected LCO in either direction (§5.4's "smallest
    // airspeed for which LCO … are found"; Fig. 48 omits the chaotic solutions), and, for
    // reference, the lowest speed with any sustained motion.
    let (_, up3, down3) = &results[2];
    let lco_start = up3
        .iter()
        .zip(down3)
        .find(|(a, b)| a.class == Classification::Lco || b.class == Classification::Lco)
        .map(|(a, _)| a.value);
    if let Some(v) = lco_start {
        r.push(record(
            "A3.ch5.iii.lco_start_V_over_VF",
            "§5.4 (\"V/V_F ≈ 27.4 %\")",
            Some(27.4),
            pct(v),
            "%",
        )?);
    }
    let moving = |p: &Point| {
        matches!(
            p.class,
            Classification::Lco | Classification::QuasiPeriodicOrChaotic
        )
    };
    if let Some((a, _)) = up3.iter().zip(down3).find(|(a, b)| moving(a) || moving(b)) {
        r.push(record(
            "A3.ch5.iii.sustained_motion_start_V_over_VF",
            "§5.3 (ours: any LCO/quasi-periodic/chaotic)",
            None,
            pct(a.value),
            "%",
        )?);
    }
    // Longest run of consecutive speeds where both directions reach the same LCO (same
    // inversion points to 1e-6 rad): §5.3's "reached … regardless the direction".
    let same = |a: &Point, b: &Point| {
        a.class == Classification::Lco
            && b.class == Classification::Lco
            && a.extremes.iter().zip(&b.extremes).all(|(x, y)| {
                let mut x = x.clone();
                let mut y = y.clone();
                x.sort_by(f64::total_cmp);
                y.sort_by(f64::total_cmp);
                x.len() == y.len() && x.iter().zip(&y).all(|(u, v)| (u - v).abs() < 1e-6)
            })
    };
    let flags: Vec<bool> = up3.iter().zip(down3).map(|(a, b)| same(a, b)).collect();
    let (mut best, mut cur) = ((0usize, 0usize), None::<usize>);
    for (i, &b) in flags.iter().chain(std::iter::once(&false)).enumerate() {
        match (b, cur) {
            (true, None) => cur = Some(i),
            (false, Some(s0)) => {
                if i - s0 > best.1 - best.0 {
                    best = (s0, i);
                }
                cur = None;
            }
            _ => {}
        }
    }
    if best.1 > best.0 {
        let range = &up3[best.0..best.1];
        r.push(record(
            "A3.ch5.iii.simple_lco_range_lo",
            "§5.3 (\"47 % < V/V_F\"; same LCO both directions)",
            Some(47.0),
            pct(range[0].value),
            "%",
        )?);
        r.push(record(
            "A3.ch5.iii.simple_lco_range_hi",
            "§5.3 (\"V/V_F < 89 %\"; same LCO both directions)",
            Some(89.0),
            pct(range[range.len() - 1].value),
            "%",
        )?);
        let two = range.iter().filter(|p| simple(p)).count();
        r.push(record(
            "A3.ch5.iii.simple_lco_range.fraction_two_inversion_points",
            "§5.3 (ours: share of that range with 2 inversion points per period)",
            Some(1.0),
            two as f64 / range.len() as f64,
            "-",
        )?);
    }
    // Scenario i, increasing: where the complex LCO (more than two inversion points per
    // period) is established: the first such point followed by three more.
    let (_, up1, _) = &results[0];
    let from = (0..up1.len().saturating_sub(3)).find(|&i| (i..i + 4).all(|j| complex(&up1[j])));
    if let Some(i) = from {
        r.push(record(
            "A3.ch5.i.complex_lco_from_V_over_VF",
            "§5.3 (\"V/V_F ≈ 46.0 %\")",
            Some(46.0),
            pct(up1[i].value),
            "%",
        )?);
    }
    // §5.4: at V/V_F = 52.6 % (13.05 m/s), iii over ii amplitudes (ii on the branch reached by
    // the increasing sweep from γ⁰ = 0.5°, SPEC-NOTES).
    let at = |pts: &[Point], v: f64| pts.iter().find(|p| (p.value - v).abs() < 1e-9).cloned();
    let v526 = 13.05;
    let (_, up2, down2) = &results[1];
    if let (Some(p3), Some(p2)) = (at(up3, v526), at(up2, v526)) {
        // iii observes [β, γ]; ii observes [γ, β].
        if let (Some(t3), Some(t2)) = (amplitude(&p3, 1), amplitude(&p2, 0)) {
            r.push(record(
                "A3.ch5.iii_over_ii.tab_amp_ratio_at_52.6",
                "§5.4 (\"1.6 times\")",
                Some(1.6),
                t3 / t2,
                "-",
            )?);
        }
        if let (Some(c3), Some(c2)) = (amplitude(&p3, 0), amplitude(&p2, 1)) {
            r.push(record(
                "A3.ch5.iii_over_ii.cs_amp_ratio_at_52.6",
                "§5.4 (\"3.5 times\")",
                Some(3.5),
                c3 / c2,
                "-",
            )?);
        }
    }
    if let (Some(a), Some(b)) = (at(down2, v526), at(up2, v526)) {
        for (tag, p) in [("decreasing", &a), ("increasing", &b)] {
            r.push(record(
                &format!("A3.ch5.ii.tab_amp_deg_at_52.6.{tag}"),
                "§5.4 (ours; scenario ii branches, SPEC-NOTES)",
                None,
                amplitude(p, 0).unwrap_or(0.0),
                "deg",
            )?);
        }
        if let (Some(p3), Some(c2)) = (at(up3, v526), amplitude(&a, 1)) {
            if let (Some(t3), Some(t2), Some(c3)) =
                (amplitude(&p3, 1), amplitude(&a, 0), amplitude(&p3, 0))
            {
                r.push(record(
                    "A3.ch5.iii_over_ii.tab_amp_ratio_at_52.6.vs_decreasing_branch",
                    "§5.4 (ours; against the second ii branch)",
                    None,
                    t3 / t2,
                    "-",
                )?);
                r.push(record(
                    "A3.ch5.iii_over_ii.cs_amp_ratio_at_52.6.vs_decreasing_branch",
                    "§5.4 (ours; against the second ii branch)",
                    None,
                    c3 / c2,
                    "-",
                )?);
            }
        }
    }

    progress("figures");
    for (name, up, down) in &results {
        let n_obs = up.first().map_or(0, |p| p.extremes.len());
        for j in 0..n_obs {
            // Observed hinges: i [β], ii [γ, β], iii [β, γ].
            let hinge = match (*name, j) {
                ("ii", 0) | ("iii", 1) => "gamma",
                _ => "beta",
            };
            let pts = |branch: &[Point]| -> Vec<(f64, f64)> {
                branch
                    .iter()
                    .filter(|p| {
                        !matches!(p.class, Classification::Divergent | Classification::Decay)
                    })
                    .flat_map(|p| {
                        p.extremes[j]
                            .iter()
                            .map(move |e| (pct(p.value), e.to_degrees()))
                    })
                    .collect()
            };
            let title = format!("Fig. 37: scenario {name}, {hinge} inversion points");
            let svg = scatter_svg(
                &title,
                "V/V_F [%]",
                &format!("{hinge} [deg]"),
                &[
                    ("increasing".into(), pts(up)),
                    ("decreasing".into(), pts(down)),
                ],
            )
            .map_err(|source| ReproError::Plot {
                name: title.clone(),
                source,
            })?;
            out.files.push((
                format!("figures/ch5_fig37_{name}_{hinge}.svg"),
                svg.into_bytes(),
            ));
        }
        let freq = |branch: &[Point]| -> Vec<(f64, f64)> {
            branch
                .iter()
                .filter(|p| p.f1_hz > 0.0)
                .map(|p| (pct(p.value), p.f1_hz))
                .collect()
        };
        let title = format!("Fig. 44: scenario {name}, fundamental frequency");
        let svg = scatter_svg(
            &title,
            "V/V_F [%]",
            "f1 [Hz]",
            &[
                ("increasing".into(), freq(up)),
                ("decreasing".into(), freq(down)),
            ],
        )
        .map_err(|source| ReproError::Plot {
            name: title.clone(),
            source,
        })?;
        out.files
            .push((format!("figures/ch5_fig44_{name}.svg"), svg.into_bytes()));
    }
    Ok(out)
}
