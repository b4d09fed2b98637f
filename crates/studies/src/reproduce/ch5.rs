//! `ch5`: freeplay in two hinges of A3 (thesis chapter 5, §5.3, §5.4; Fig. 37, 44, 48, 49):
//! scenarios *i* (CS only, δ^β = 0.2°), *ii* (tab only, δ^γ = 0.4°), *iii* (both), bifurcation
//! diagrams over 0 < V < V_F in 0.25 m/s steps in both directions, 70 s per point, initial
//! γ⁰ = 0.5° (β⁰ = 0.3° for *i*), each point from the previous one's final state (§3.3).
//!
//! The airspeed grid is V = 0.05 + 0.25 k m/s (shared/SPEC-NOTES.md: the thesis' 52.6 % V_F is
//! 13.05 m/s). Runs use the exact propagator (the thesis used RK + Hénon; the exact solution
//! removes the step size from the comparison). "Simple LCO" means two inversion points per
//! period on every observed hinge (§5.3).
//!
//! Beyond the sweeps (all with [`crate::poincare`], exact event states):
//! - **Fig. 40** (§5.3.1): scenario *ii*, Poincaré sections α̇ = 0 with α > 0 (α̇ crossing 0
//!   downwards, i.e. α at a maximum, and only α > 0 kept) at 4 grid speeds spread over
//!   (V_F2^γ, V_F3^γ) = (5.56, 13.74) m/s, each from the initial condition the increasing
//!   sweep used there, 300 s, last 200 s. Records `A3.ch5.fig40.V{v}.n_distinct_points`.
//! - **Fig. 41** (§5.3.1): scenario *iii* with δ^β = 0.2°, δ^γ = R δ^β, R ∈ {0.25, 2, 4}, at 5
//!   speeds in the same window, 300 s, last 200 s, initial conditions following the
//!   decreasing direction. The caption's section "β̇ = δ^β and β̇ > 0" is read as
//!   **β = δ^β crossed with β̇ > 0** (a rate cannot equal a gap; the freeplay boundary crossed
//!   outwards is the natural section). Records `A3.ch5.fig41.R{R}.V{v}.n_distinct_points`:
//!   section points clustered on (h, α, β, γ) to 1e-6 rad (an LCO gives 1 or a few,
//!   quasi-periodic or chaotic motion many).
//! - **Fig. 43, 45** (§5.3.2): scenario *ii* from each structural mode of the nominal A(V)
//!   at every 4th grid speed and every grid speed in 21–26 % V_F, 200 s per run, in
//!   parallel; distinct LCOs per speed (`A3.ch5.ii.modal_ic.n_distinct_lcos.V{v}`), and
//!   whether an LCO on neither sweep branch exists in 21–26 % V_F
//!   (`A3.ch5.ii.modal_ic.extra_lco_found_21_26`, thesis: yes).

use crate::progress::Progress;
use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroelasticModel, Freeplay, Nonlinearities};

use super::readouts::{claim, fraction, longest_run, monotone};
use super::{flutter_speed, record, Output, ReproError};
use crate::plot::scatter_svg;
use crate::poincare::{
    distinct_points, phase_portrait, project, run_section, Section, SectionEnd, SectionPoint,
    SectionRun, SectionSettings,
};
use crate::sweep::{
    independent_runs, sweep_both, Case, Classification, Parameter, Point, RunSettings,
};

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

/// Both directions reach the same LCO: same sorted inversion points to 1e-6 rad on every hinge.
fn same(a: &Point, b: &Point) -> bool {
    a.class == Classification::Lco
        && b.class == Classification::Lco
        && a.extremes.iter().zip(&b.extremes).all(|(x, y)| {
            let mut x = x.clone();
            let mut y = y.clone();
            x.sort_by(f64::total_cmp);
            y.sort_by(f64::total_cmp);
            x.len() == y.len() && x.iter().zip(&y).all(|(u, v)| (u - v).abs() < 1e-6)
        })
}

/// Per grid speed, whether both directions reach the same LCO.
fn same_flags(up: &[Point], down: &[Point]) -> Vec<bool> {
    up.iter().zip(down).map(|(a, b)| same(a, b)).collect()
}

/// An LCO with more than two inversion points per period on some hinge.
fn not_simple(p: &Point) -> bool {
    p.class == Classification::Lco && !simple(p)
}

fn csv(points: &[Point], vf: f64) -> String {
    let mut s = String::from("speed_m_s,V_over_VF_pct,class,n_extremes_beta_or_first,max_abs_first_deg,n_extremes_second,max_abs_second_deg,f1_hz,t_stop_s,periodicity_residual\n");
    for p in points {
        let n = |j: usize| p.extremes.get(j).map_or(0, |e| e.len());
        let a = |j: usize| amplitude(p, j).unwrap_or(f64::NAN);
        s.push_str(&format!(
            "{},{},{:?},{},{},{},{},{},{},{}\n",
            p.value,
            100.0 * p.value / vf,
            p.class,
            n(0),
            a(0),
            n(1),
            a(1),
            p.f1_hz,
            p.t_stop,
            p.periodicity
                .map_or(String::new(), |q| q.residual.to_string())
        ));
    }
    s
}

/// Runs the target.
pub fn run(progress: &Progress) -> Result<Output, ReproError> {
    let mut out = Output::default();
    let model = AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A3.params()).map_err(dynsys::DynError::from)?,
        &AeroConfig::default(),
    )?;
    let vf = flutter_speed(&model, "A3.V_F")?;
    let speeds: Vec<f64> = (0..)
        .map(|k| 0.05 + 0.25 * k as f64)
        .take_while(|&v| v < vf)
        .collect();
    let deg = |d: f64| d.to_radians();
    let s = super::sweep_settings();
    let tick = progress.ticker();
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
        progress.stage_counted(
            &format!(
                "scenario {}: {} speeds up and down (parallel), 70 s max",
                sc.name,
                speeds.len()
            ),
            2 * speeds.len() as u64,
        );
        let case = Case {
            model: model.clone(),
            speed: speeds[0],
            nonlinearities: Nonlinearities {
                freeplays: sc.freeplays.clone(),
                ..Default::default()
            },
            observe: sc.observe.clone(),
        };
        let (up, mut down) = sweep_both(&case, Parameter::Airspeed, &speeds, &sc.x0, &s, &tick)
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
    // The same with the slow LCOs counted: a quasi-periodic/chaotic point whose steady
    // extremes repeat to 1e-3 of their range (`sweep::periodicity`) is an LCO still converging
    // when the 70 s ended (the run-time dependence §5.3.2 and SPEC-NOTES describe).
    let near_periodic = |p: &Point| {
        p.class == Classification::Lco || p.periodicity.is_some_and(|q| q.residual < 1e-3)
    };
    if let Some((a, _)) = up3
        .iter()
        .zip(down3)
        .find(|(a, b)| near_periodic(a) || near_periodic(b))
    {
        r.push(record(
            "A3.ch5.iii.lco_or_near_periodic_start_V_over_VF",
            "§5.4 (\"V/V_F ≈ 27.4 %\"; ours: LCO or periodic to 1e-3 within 70 s)",
            Some(27.4),
            pct(a.value),
            "%",
        )?);
    }
    // §5.3: "the decreasing direction reaches a LCO for 27 % < V/V_F < 47 %, the increasing
    // direction presents quasi-periodic solutions" — with the slow LCOs counted.
    let band: Vec<bool> = up3
        .iter()
        .zip(down3)
        .map(|(a, b)| near_periodic(b) && !near_periodic(a))
        .collect();
    if let Some(run) = longest_run(&band) {
        let src = "§5.3 (\"decreasing … LCO for 27 % < V/V_F < 47 %\"; ours: LCO or periodic to 1e-3, increasing not)";
        for (id, i, thesis) in [("lo", run.start, 27.0), ("hi", run.end - 1, 47.0)] {
            r.push(record(
                &format!("A3.ch5.iii.decreasing_only_near_periodic_{id}"),
                src,
                Some(thesis),
                pct(up3[i].value),
                "%",
            )?);
        }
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
    if let Some(best) = longest_run(&same_flags(up3, down3)) {
        let range = &up3[best];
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

    let rates = [2, 3].map(|l| model.velocity_index(l));
    let [Some(vb), Some(vg)] = rates else {
        return Err(ReproError::Integration("hinge rate is not a state".into()));
    };
    further_statements(&results, &speeds, vf, [(kb, vb), (kg, vg)], &mut out)?;

    // Fig. 48: the three scenarios together (both directions; chaotic/quasi-periodic points
    // omitted as in the thesis): CS and tab inversion points and f₁ against V/V_F.
    {
        let lco_pts = |name: &str, j: usize| -> Vec<(f64, f64)> {
            results
                .iter()
                .filter(|(n, _, _)| *n == name)
                .flat_map(|(_, up, down)| up.iter().chain(down.iter()))
                .filter(|p| p.class == Classification::Lco)
                .flat_map(|p| {
                    p.extremes
                        .get(j)
                        .into_iter()
                        .flatten()
                        .map(move |e| (pct(p.value), e.to_degrees()))
                })
                .collect()
        };
        let lco_f = |name: &str| -> Vec<(f64, f64)> {
            results
                .iter()
                .filter(|(n, _, _)| *n == name)
                .flat_map(|(_, up, down)| up.iter().chain(down.iter()))
                .filter(|p| p.class == Classification::Lco)
                .map(|p| (pct(p.value), p.f1_hz))
                .collect()
        };
        // Observed hinges: i [β], ii [γ, β], iii [β, γ].
        for (fig, title, series) in [
            (
                "ch5_fig48_cs_inversion_points.svg",
                "Fig. 48: CS inversion points, LCOs of scenarios i, ii, iii",
                vec![
                    ("i".to_string(), lco_pts("i", 0)),
                    ("ii".to_string(), lco_pts("ii", 1)),
                    ("iii".to_string(), lco_pts("iii", 0)),
                ],
            ),
            (
                "ch5_fig48_tab_inversion_points.svg",
                "Fig. 48: tab inversion points, LCOs of scenarios ii, iii",
                vec![
                    ("ii".to_string(), lco_pts("ii", 0)),
                    ("iii".to_string(), lco_pts("iii", 1)),
                ],
            ),
            (
                "ch5_fig48_frequency.svg",
                "Fig. 48: fundamental frequency of the LCOs",
                vec![
                    ("i".to_string(), lco_f("i")),
                    ("ii".to_string(), lco_f("ii")),
                    ("iii".to_string(), lco_f("iii")),
                ],
            ),
        ] {
            let ylabel = if fig.contains("frequency") {
                "f1 [Hz]"
            } else {
                "inversion points [deg]"
            };
            let svg = scatter_svg(title, "V/V_F [%]", ylabel, &series).map_err(|source| {
                ReproError::Plot {
                    name: fig.into(),
                    source,
                }
            })?;
            out.files.push((format!("figures/{fig}"), svg.into_bytes()));
        }
    }
    // Fig. 38 / 39: scenario i portraits and spectra from the sweeps' final states —
    // 30 % V_F on both branches (Fig. 38), and the increasing branch at higher speeds (Fig. 39).
    {
        let (_, up1, down1) = &results[0];
        let near = |branch: &[Point], target: f64| -> Option<Point> {
            branch
                .iter()
                .min_by(|a, b| {
                    (pct(a.value) - target)
                        .abs()
                        .total_cmp(&(pct(b.value) - target).abs())
                })
                .cloned()
        };
        let case_i = Case {
            model: model.clone(),
            speed: speeds[0],
            nonlinearities: Nonlinearities {
                freeplays: vec![Freeplay::symmetric(2, deg(0.2))],
                ..Default::default()
            },
            observe: vec![2],
        };
        let mut portraits = Vec::new();
        let mut spectra = Vec::new();
        let picks: Vec<(String, Option<Point>)> = vec![
            ("30% decreasing".into(), near(down1, 30.0)),
            ("30% increasing".into(), near(up1, 30.0)),
            ("46% increasing".into(), near(up1, 46.0)),
            ("70% increasing".into(), near(up1, 70.0)),
            ("95% increasing".into(), near(up1, 95.0)),
        ];
        for (label, p) in picks {
            let Some(p) = p else { continue };
            if matches!(p.class, Classification::Divergent) {
                continue;
            }
            let c = case_i
                .with(Parameter::Airspeed, p.value)
                .map_err(sweep_err)?;
            let h = super::beta_history(&c, &p.x_end, 20.0, 0.0, 1e-3)?;
            let beta: Vec<f64> = h.iter().map(|q| q.1).collect();
            let label = format!("{label} ({:.2} m/s, {:?})", p.value, p.class);
            portraits.push((
                label.clone(),
                h.iter()
                    .filter(|q| q.0 >= 18.0)
                    .map(|q| (q.1, q.2))
                    .collect::<Vec<_>>(),
            ));
            let sp = crate::spectrum::amplitude_spectrum(&beta, 1e-3)
                .map_err(|e| ReproError::Integration(e.to_string()))?;
            spectra.push((
                label,
                sp.into_iter()
                    .skip(1)
                    .filter(|(f, _)| *f <= 60.0)
                    .collect::<Vec<_>>(),
            ));
        }
        for (fig, title, x, y, series) in [
            (
                "ch5_fig38_39_i_portraits.svg",
                "Fig. 38/39: scenario i phase portraits (last 2 s)",
                "beta [deg]",
                "beta_dot [deg/s]",
                &portraits,
            ),
            (
                "ch5_fig38_39_i_spectra.svg",
                "Fig. 38/39: scenario i spectra of beta (20 s)",
                "f [Hz]",
                "amplitude [deg]",
                &spectra,
            ),
        ] {
            let svg = crate::plot::line_plot_svg(title, x, y, series, false, false).map_err(
                |source| ReproError::Plot {
                    name: fig.into(),
                    source,
                },
            )?;
            out.files.push((format!("figures/{fig}"), svg.into_bytes()));
        }
    }
    progress.stage("figures");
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

    let ctx = Ctx {
        model: &model,
        speeds: &speeds,
        vf,
        x_g: &scenarios[1].x0,
    };
    let (_, up2, down2) = &results[1];
    progress.stage("Fig. 40: scenario ii Poincaré sections (300 s, last 200 s)");
    fig40(&ctx, up2, &mut out)?;
    progress
        .stage("Fig. 41: scenario iii Poincaré sections for R = 0.25, 2, 4 (300 s, last 200 s)");
    fig41(&ctx, &mut out)?;
    progress.stage("§5.3.2: scenario ii from modal initial conditions (parallel)");
    modal_ic(&ctx, up2, down2, &s, &mut out)?;
    progress.stage("Fig. 42, 45–47, 49: time solution, portraits, LCO symmetry, zoom");
    let sweeps = super::ch5_portraits::Sweeps {
        speeds: &speeds,
        vf,
        scenarios: scenarios
            .iter()
            .zip(&results)
            .map(|(sc, (name, up, down))| {
                (
                    *name,
                    ctx.case(sc.freeplays.clone(), sc.observe.clone(), speeds[0]),
                    up.as_slice(),
                    down.as_slice(),
                )
            })
            .collect(),
        v_f2_gamma: V_F2_GAMMA,
        v_f3_gamma: V_F3_GAMMA,
    };
    super::ch5_portraits::figures(&sweeps, &mut out)?;
    Ok(out)
}

/// `V_F1^γ` of the inner-of-tab sub-linear system (Table 5: 2.13 m/s; the `linear` target
/// computes 2.131 m/s).
const V_F1_GAMMA: f64 = 2.13;

/// Further §5.2–5.4 statements read off the sweeps (`results`: scenario, increasing and
/// decreasing branches on the ascending grid `speeds`); `hinges` are the (displacement, rate)
/// states of β and γ.
fn further_statements(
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

/// `V_F2^γ` of the inner-of-tab sub-linear system with our RFA grid (k ∈ [0, 2]; Table 5
/// prints 5.47 m/s, shared/SPEC-NOTES.md explains the difference; the `linear` target
/// computes it).
const V_F2_GAMMA: f64 = 5.56;
/// `V_F3^γ` of the inner-of-tab sub-linear system (Table 5: 13.73 m/s; ours 13.74 m/s).
const V_F3_GAMMA: f64 = 13.74;
/// Distinct section points / LCOs are told apart at this distance [rad] (or [m] for h).
const DISTINCT_TOL: f64 = 1e-6;

/// What the §5.3.1–5.3.2 studies share.
struct Ctx<'a> {
    model: &'a AeroelasticModel,
    /// The sweep grid.
    speeds: &'a [f64],
    vf: f64,
    /// `γ⁰ = 0.5°`, the other states zero.
    x_g: &'a [f64],
}

impl Ctx<'_> {
    fn pct(&self, v: f64) -> f64 {
        100.0 * v / self.vf
    }

    /// Index of the grid speed nearest to `v`.
    fn nearest(&self, v: f64) -> usize {
        (0..self.speeds.len())
            .min_by(|&a, &b| {
                (self.speeds[a] - v)
                    .abs()
                    .total_cmp(&(self.speeds[b] - v).abs())
            })
            .unwrap_or(0)
    }

    /// `n` grid speeds spread evenly inside `(V_F2^γ, V_F3^γ)` (midpoints of `n` equal parts,
    /// snapped to the grid), ascending.
    fn window(&self, n: usize) -> Vec<usize> {
        let w = V_F3_GAMMA - V_F2_GAMMA;
        let mut idx: Vec<usize> = (0..n)
            .map(|j| self.nearest(V_F2_GAMMA + w * (j as f64 + 0.5) / n as f64))
            .collect();
        idx.dedup();
        idx
    }

    fn index(&self, l: usize) -> Result<usize, ReproError> {
        self.model
            .displacement_index(l)
            .ok_or_else(|| ReproError::Integration(format!("DOF {l} is not a state")))
    }

    fn rate(&self, l: usize) -> Result<usize, ReproError> {
        self.model
            .velocity_index(l)
            .ok_or_else(|| ReproError::Integration(format!("DOF {l} is not a state")))
    }

    /// The displacement states `(h, α, β, γ)`: section points are clustered on these.
    fn displacements(&self) -> Result<Vec<usize>, ReproError> {
        (0..4).map(|l| self.index(l)).collect()
    }

    fn case(&self, freeplays: Vec<Freeplay>, observe: Vec<usize>, speed: f64) -> Case {
        Case {
            model: self.model.clone(),
            speed,
            nonlinearities: Nonlinearities {
                freeplays,
                ..Default::default()
            },
            observe,
        }
    }
}

fn section_settings() -> SectionSettings {
    // §5.3.1: "a time equal to 300 s … the last 200 s of data".
    SectionSettings {
        t_end: 300.0,
        t_from: 100.0,
        ..Default::default()
    }
}

fn plot_err(name: &str) -> impl FnOnce(crate::plot::PlotError) -> ReproError + '_ {
    move |source| ReproError::Plot {
        name: name.to_string(),
        source,
    }
}

/// Fig. 40: scenario *ii*, Poincaré sections α̇ = 0 with α > 0 (α at a maximum: α̇ crosses 0
/// downwards) at 4 speeds between V_F2^γ and V_F3^γ, each started from the initial condition
/// the increasing sweep used at that speed (the previous speed's final state), 300 s, last
/// 200 s. Plotted on (γ, γ̇), the freeplay hinge (the thesis' axes are not in its text).
fn fig40(ctx: &Ctx, up2: &[Point], out: &mut Output) -> Result<(), ReproError> {
    use rayon::prelude::*;
    let deg = |d: f64| d.to_radians();
    let (ka, kg, vg) = (ctx.index(1)?, ctx.index(3)?, ctx.rate(3)?);
    let section = Section {
        surface: henon::Surface::coordinate(ctx.rate(1)?, 0.0)
            .map_err(|e| ReproError::Integration(e.to_string()))?,
        direction: henon::Direction::Decreasing,
    };
    let idx = ctx.window(4);
    let runs: Vec<(usize, SectionRun)> = idx
        .par_iter()
        .map(|&i| {
            let x0 = if i == 0 {
                ctx.x_g.to_vec()
            } else {
                up2[i - 1].x_end.clone()
            };
            let case = ctx.case(
                vec![Freeplay::symmetric(3, deg(0.4))],
                vec![3],
                ctx.speeds[i],
            );
            run_section(&case, &x0, &section, &section_settings()).map(|r| (i, r))
        })
        .collect::<Result<_, _>>()
        .map_err(sweep_err)?;
    let disp = ctx.displacements()?;
    let mut series = Vec::new();
    let mut data =
        String::from("speed_m_s,V_over_VF_pct,t_s,alpha_deg,gamma_deg,gamma_dot_deg_s\n");
    for (i, run) in &runs {
        let v = ctx.speeds[*i];
        let pts: Vec<SectionPoint> = run
            .points
            .iter()
            .filter(|p| p.x[ka] > 0.0)
            .cloned()
            .collect();
        out.records.push(record(
            &format!("A3.ch5.fig40.V{v:.2}.n_distinct_points"),
            "§5.3.1 Fig. 40 (ours: section points clustered to 1e-6 rad; LCO = 1)",
            None,
            distinct_points(&pts, &disp, DISTINCT_TOL) as f64,
            "-",
        )?);
        for p in &pts {
            data.push_str(&format!(
                "{v},{},{},{},{},{}\n",
                ctx.pct(v),
                p.t,
                p.x[ka].to_degrees(),
                p.x[kg].to_degrees(),
                p.x[vg].to_degrees()
            ));
        }
        series.push((
            format!("V/V_F = {:.1} %", ctx.pct(v)),
            project(&pts, kg, vg, 180.0 / std::f64::consts::PI),
        ));
    }
    let title =
        "Fig. 40: scenario ii, Poincaré sections (alpha' = 0, alpha > 0), increasing-sweep ICs";
    let svg =
        scatter_svg(title, "gamma [deg]", "gamma' [deg/s]", &series).map_err(plot_err(title))?;
    out.files
        .push(("figures/ch5_fig40_ii_poincare.svg".into(), svg.into_bytes()));
    out.files
        .push(("data/ch5_fig40_ii_poincare.csv".into(), data.into_bytes()));
    Ok(())
}

/// Fig. 41: scenario *iii* with δ^β = 0.2° and δ^γ = R δ^β, R ∈ {0.25, 2, 4}, Poincaré sections
/// at ~5 speeds between V_F2^γ and V_F3^γ, 300 s, last 200 s.
///
/// The thesis' caption reads "β̇ = δ^β and β̇ > 0"; a rate equal to a gap size is not
/// dimensionally meaningful, so, as shared/SPEC-NOTES.md does for other typos, we read it as
/// the CS freeplay boundary **β = δ^β crossed with β̇ > 0** (β increasing through δ^β).
///
/// Initial conditions follow the decreasing direction: each R's chain starts at the first grid
/// speed above V_F3^γ from γ⁰ = 0.5° (a 300 s seed run, not plotted) and goes down through the
/// window speeds, each from the previous run's final state. Plotted on (γ, γ̇).
fn fig41(ctx: &Ctx, out: &mut Output) -> Result<(), ReproError> {
    use rayon::prelude::*;
    let d_beta = 0.2f64.to_radians();
    let (kb, kg, vg) = (ctx.index(2)?, ctx.index(3)?, ctx.rate(3)?);
    let section = Section {
        surface: henon::Surface::coordinate(kb, d_beta)
            .map_err(|e| ReproError::Integration(e.to_string()))?,
        direction: henon::Direction::Increasing,
    };
    let mut chain: Vec<usize> = ctx.window(5);
    let seed = ctx
        .speeds
        .iter()
        .position(|&v| v > V_F3_GAMMA)
        .unwrap_or(ctx.speeds.len() - 1);
    chain.push(seed);
    chain.reverse();
    let ratios = [0.25, 2.0, 4.0];
    let runs: Vec<Vec<(usize, SectionRun)>> = ratios
        .par_iter()
        .map(|&r| {
            let case0 = ctx.case(
                vec![
                    Freeplay::symmetric(2, d_beta),
                    Freeplay::symmetric(3, r * d_beta),
                ],
                vec![2, 3],
                0.0,
            );
            let mut x = ctx.x_g.to_vec();
            let mut res = Vec::new();
            for &i in &chain {
                let case = Case {
                    speed: ctx.speeds[i],
                    ..case0.clone()
                };
                let run = run_section(&case, &x, &section, &section_settings())?;
                x = if run.end == SectionEnd::Diverged {
                    ctx.x_g.to_vec()
                } else {
                    run.x_end.clone()
                };
                res.push((i, run));
            }
            Ok(res)
        })
        .collect::<Result<_, crate::sweep::SweepError>>()
        .map_err(sweep_err)?;
    let disp = ctx.displacements()?;
    let mut data =
        String::from("R,speed_m_s,V_over_VF_pct,t_s,beta_dot_deg_s,gamma_deg,gamma_dot_deg_s\n");
    let vb = ctx.rate(2)?;
    for (r, runs) in ratios.iter().zip(&runs) {
        let mut series = Vec::new();
        // The seed run (first of the chain) is not part of the figure.
        for (i, run) in runs.iter().skip(1) {
            let v = ctx.speeds[*i];
            out.records.push(record(
                &format!("A3.ch5.fig41.R{r}.V{v:.2}.n_distinct_points"),
                "§5.3.1 Fig. 41 (ours: section beta = delta^beta, beta' > 0; points clustered to 1e-6 rad; LCO = 1 or a few)",
                None,
                distinct_points(&run.points, &disp, DISTINCT_TOL) as f64,
                "-",
            )?);
            for p in &run.points {
                data.push_str(&format!(
                    "{r},{v},{},{},{},{},{}\n",
                    ctx.pct(v),
                    p.t,
                    p.x[vb].to_degrees(),
                    p.x[kg].to_degrees(),
                    p.x[vg].to_degrees()
                ));
            }
            series.push((
                format!("V/V_F = {:.1} %", ctx.pct(v)),
                project(&run.points, kg, vg, 180.0 / std::f64::consts::PI),
            ));
        }
        let title = format!(
            "Fig. 41: scenario iii, R = {r}, Poincaré sections (beta = delta^beta, beta' > 0), decreasing ICs"
        );
        let svg = scatter_svg(&title, "gamma [deg]", "gamma' [deg/s]", &series)
            .map_err(plot_err(&title))?;
        out.files.push((
            format!("figures/ch5_fig41_iii_poincare_R{r}.svg"),
            svg.into_bytes(),
        ));
    }
    out.files
        .push(("data/ch5_fig41_iii_poincare.csv".into(), data.into_bytes()));
    Ok(())
}

/// Inversion points of every observed DOF, each sorted: an LCO's identity, independent of
/// where its period starts.
pub(super) fn signature(p: &Point) -> Vec<Vec<f64>> {
    p.extremes
        .iter()
        .map(|e| {
            let mut e = e.clone();
            e.sort_by(f64::total_cmp);
            e
        })
        .collect()
}

/// The mirror image of an LCO (every extreme negated).
pub(super) fn mirror(sig: &[Vec<f64>]) -> Vec<Vec<f64>> {
    sig.iter()
        .map(|e| {
            let mut e: Vec<f64> = e.iter().map(|v| -v).collect();
            e.sort_by(f64::total_cmp);
            e
        })
        .collect()
}

pub(super) fn same_signature(a: &[Vec<f64>], b: &[Vec<f64>]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            x.len() == y.len() && x.iter().zip(y).all(|(u, v)| (u - v).abs() < DISTINCT_TOL)
        })
}

/// The initial states of §5.3.2 at `v`: one per structural mode, γ = 0.5°
/// ([`crate::sweep::modal_initial_states`]).
fn modal_states(ctx: &Ctx, v: f64) -> Result<Vec<(f64, Vec<f64>)>, ReproError> {
    crate::sweep::modal_initial_states(ctx.model, v, 3, 0.5f64.to_radians()).map_err(sweep_err)
}

/// Run time of each modal-IC run [s]. Longer than the sweeps' 70 s: the LCO that neither
/// sweep finds (12 Hz, γ ≈ 0.65–0.7°, 21–26 % V_F) converges to Eq. 15's ε_LCO = 1e-10 only
/// after ~100 s; with 70 s every run there is classified quasi-periodic.
const MODAL_T_MAX: f64 = 200.0;

/// Whether the modal-IC LCO `lco` is the motion of sweep point `branch` (or its mirror image):
/// same sorted inversion points to 1e-6 rad when the branch point is an LCO; when it is
/// quasi-periodic (not converged within the sweep's 70 s), the same extreme γ values to
/// 1e-4 rad and the same f₁ to 1 %.
fn on_branch(branch: &Point, lco: &Point) -> bool {
    let sg = signature(lco);
    match branch.class {
        Classification::Lco => {
            let b = signature(branch);
            same_signature(&b, &sg) || same_signature(&mirror(&b), &sg)
        }
        Classification::QuasiPeriodicOrChaotic => {
            let range = crate::sweep::min_max;
            let (Some(be), Some(le)) = (branch.extremes.first(), lco.extremes.first()) else {
                return false;
            };
            let ((b0, b1), (l0, l1)) = (range(be), range(le));
            let close = |a: f64, b: f64| (a - b).abs() < 1e-4;
            (close(b0, l0) && close(b1, l1) || close(b0, -l1) && close(b1, -l0))
                && (branch.f1_hz - lco.f1_hz).abs() < 0.01 * lco.f1_hz
        }
        _ => false,
    }
}

/// §5.3.2, Fig. 43 and 45: scenario *ii* from modal initial conditions at every 4th grid speed
/// and at every grid speed with 21 % ≤ V/V_F ≤ 26 % (where the thesis reports an LCO that
/// neither sweep finds), [`MODAL_T_MAX`] per run, all runs in parallel
/// ([`independent_runs`]).
///
/// Distinct LCOs: the runs classified LCO, told apart by their sorted inversion points
/// (γ and β) to 1e-6 rad; an LCO and its mirror image are counted as two (the number of such
/// mirror pairs is in the summary file). An LCO is *new* when it is on neither sweep branch
/// at that speed nor on their mirror images ([`on_branch`]).
fn modal_ic(
    ctx: &Ctx,
    up2: &[Point],
    down2: &[Point],
    s: &RunSettings,
    out: &mut Output,
) -> Result<(), ReproError> {
    let deg = |d: f64| d.to_radians();
    let band = |i: usize| (21.0..=26.0).contains(&ctx.pct(ctx.speeds[i]));
    let idx: Vec<usize> = (0..ctx.speeds.len())
        .filter(|&i| i % 4 == 0 || band(i))
        .collect();
    let mut jobs = Vec::new();
    let mut meta = Vec::new();
    for &i in &idx {
        for (mode, (f, x0)) in modal_states(ctx, ctx.speeds[i])?.into_iter().enumerate() {
            jobs.push((ctx.speeds[i], x0));
            meta.push((i, mode, f));
        }
    }
    // γ drives the detector, β is observed too (as in the scenario ii sweeps).
    let fp = vec![Freeplay::symmetric(3, deg(0.4))];
    let case = ctx.case(fp.clone(), vec![3, 2], ctx.speeds[0]);
    let rs = RunSettings {
        t_max: MODAL_T_MAX,
        ..s.clone()
    };
    let pts = independent_runs(&case, Parameter::Airspeed, &jobs, &rs).map_err(sweep_err)?;
    let mut data = String::from(
        "speed_m_s,V_over_VF_pct,mode,mode_freq_hz,class,n_extremes_gamma,max_abs_gamma_deg,f1_hz,new_lco\n",
    );
    let mut summary =
        String::from("speed_m_s,V_over_VF_pct,n_runs,n_distinct_lcos,n_mirror_pairs,n_new_lcos\n");
    let mut new_lcos: Vec<(usize, &Point)> = Vec::new();
    let mut mirrored: Vec<f64> = Vec::new();
    for &i in &idx {
        let v = ctx.speeds[i];
        let mut distinct: Vec<Vec<Vec<f64>>> = Vec::new();
        let mut n_new = 0usize;
        for (p, &(_, mode, f)) in pts.iter().zip(&meta).filter(|(_, m)| m.0 == i) {
            let is_lco = p.class == Classification::Lco;
            let new = is_lco && !on_branch(&up2[i], p) && !on_branch(&down2[i], p);
            let sg = signature(p);
            if is_lco && !distinct.iter().any(|d| same_signature(d, &sg)) {
                distinct.push(sg);
                if new {
                    n_new += 1;
                    new_lcos.push((i, p));
                }
            }
            data.push_str(&format!(
                "{v},{},{mode},{f},{:?},{},{},{},{}\n",
                ctx.pct(v),
                p.class,
                p.extremes.first().map_or(0, |e| e.len()),
                amplitude(p, 0).unwrap_or(f64::NAN),
                p.f1_hz,
                u8::from(new)
            ));
        }
        let pairs = distinct
            .iter()
            .enumerate()
            .filter(|(k, d)| {
                distinct[k + 1..]
                    .iter()
                    .any(|e| same_signature(e, &mirror(d)))
            })
            .count();
        if pairs > 0 {
            mirrored.push(ctx.pct(v));
        }
        summary.push_str(&format!(
            "{v},{},{},{},{pairs},{n_new}\n",
            ctx.pct(v),
            meta.iter().filter(|m| m.0 == i).count(),
            distinct.len()
        ));
        out.records.push(record(
            &format!("A3.ch5.ii.modal_ic.n_distinct_lcos.V{v:.2}"),
            "§5.3.2 (ours: LCOs from the modal ICs, 200 s runs, distinct to 1e-6 rad, mirror images counted separately)",
            None,
            distinct.len() as f64,
            "-",
        )?);
    }
    let extra_21_26 = new_lcos.iter().any(|&(i, _)| band(i));
    out.records.push(record(
        "A3.ch5.ii.modal_ic.extra_lco_found_21_26",
        "§5.3.2 (\"a different LCO present in 21 % < V/V_F < 26 % not identified in any of those branches\"; 1 = found)",
        Some(1.0),
        f64::from(u8::from(extra_21_26)),
        "-",
    )?);
    let mut speeds_new: Vec<usize> = new_lcos.iter().map(|&(i, _)| i).collect();
    speeds_new.dedup();
    out.records.push(record(
        "A3.ch5.ii.modal_ic.n_speeds_with_new_lco",
        "§5.3.2 (ours: modal-IC speeds with an LCO on neither sweep branch nor its mirror)",
        None,
        speeds_new.len() as f64,
        "-",
    )?);
    if let Some(&(i, p)) = new_lcos.iter().find(|&&(i, _)| band(i)) {
        out.records.push(record(
            "A3.ch5.ii.modal_ic.extra_lco_21_26.V_over_VF",
            "§5.3.2 (ours: lowest speed of the band with a new LCO)",
            None,
            ctx.pct(ctx.speeds[i]),
            "%",
        )?);
        out.records.push(record(
            "A3.ch5.ii.modal_ic.extra_lco_21_26.f1_hz",
            "§5.3.2 (ours: its fundamental frequency)",
            None,
            p.f1_hz,
            "Hz",
        )?);
        out.records.push(record(
            "A3.ch5.ii.modal_ic.extra_lco_21_26.gamma_amp_deg",
            "§5.3.2 (ours: its largest |gamma| inversion point)",
            None,
            amplitude(p, 0).unwrap_or(f64::NAN),
            "deg",
        )?);
    }

    // §5.3.2–5.3.3 read-outs: the band's upper edge, a second missed range (Fig. 43b, ~70 %),
    // and where mirror-image LCO pairs occur.
    if let Some(hi) = new_lcos
        .iter()
        .filter(|&&(i, _)| band(i))
        .map(|&(i, _)| ctx.pct(ctx.speeds[i]))
        .reduce(f64::max)
    {
        out.records.push(record(
            "A3.ch5.ii.modal_ic.extra_lco_21_26.V_over_VF_hi",
            "§5.3.2 (\"a different LCO present in 21 % < V/V_F < 26 %\"; highest band speed with a new LCO, every grid speed of the band searched)",
            Some(26.0),
            hi,
            "%",
        )?);
    }
    out.records.push(claim(
        "A3.ch5.ii.modal_ic.new_lco_outside_21_26_found",
        "§5.3.2 (Fig. 43: missed LCOs in \"two different ranges for scenario ii.\", the second near 70 %; a new LCO at a modal-IC speed outside 21–26 %)",
        new_lcos.iter().any(|&(i, _)| !band(i)),
    )?);
    for (id, t, v, what) in [
        ("from", 27.6, mirrored.first(), "lowest"),
        ("up_to", 55.4, mirrored.last(), "highest"),
    ] {
        if let Some(&v) = v {
            out.records.push(record(
                &format!("A3.ch5.ii.modal_ic.mirror_lco_pairs_{id}_V_over_VF"),
                &format!("§5.3.3 (mirror-image LCOs \"particularly for phase portraits from V/V_F = 27.6 % to V = V_F3^γ\" = 55.4 %; {what} modal-IC speed with a mirror pair)"),
                Some(t),
                v,
                "%",
            )?);
        }
    }

    let branch = |b: &[Point]| -> Vec<(f64, f64)> {
        b.iter()
            .filter(|p| !matches!(p.class, Classification::Divergent | Classification::Decay))
            .flat_map(|p| {
                p.extremes[0]
                    .iter()
                    .map(move |e| (ctx.pct(p.value), e.to_degrees()))
            })
            .collect()
    };
    let new_pts: Vec<(f64, f64)> = new_lcos
        .iter()
        .flat_map(|&(i, p)| {
            p.extremes[0]
                .iter()
                .map(move |e| (ctx.pct(ctx.speeds[i]), e.to_degrees()))
        })
        .collect();
    let title = "Fig. 43/45: scenario ii, gamma inversion points with new LCOs from modal ICs";
    let svg = scatter_svg(
        title,
        "V/V_F [%]",
        "gamma [deg]",
        &[
            ("increasing".into(), branch(up2)),
            ("decreasing".into(), branch(down2)),
            ("modal IC, new LCO".into(), new_pts),
        ],
    )
    .map_err(plot_err(title))?;
    out.files
        .push(("figures/ch5_fig43_ii_modal_ic.svg".into(), svg.into_bytes()));

    // Fig. 43a: phase portraits (γ, γ̇) at the band speed with a new LCO nearest 25 % V_F:
    // both sweep branches and the new LCOs, 1 s from each run's final state.
    let near25 = new_lcos
        .iter()
        .filter(|&&(i, _)| band(i))
        .map(|&(i, _)| i)
        .min_by(|&a, &b| {
            (ctx.pct(ctx.speeds[a]) - 25.0)
                .abs()
                .total_cmp(&(ctx.pct(ctx.speeds[b]) - 25.0).abs())
        });
    if let Some(i) = near25 {
        let v = ctx.speeds[i];
        let (kg, vg) = (ctx.index(3)?, ctx.rate(3)?);
        let section = Section {
            surface: henon::Surface::coordinate(vg, 0.0)
                .map_err(|e| ReproError::Integration(e.to_string()))?,
            direction: henon::Direction::Both,
        };
        let ss = SectionSettings {
            t_end: 1.0,
            t_from: 0.0,
            sample_dt: Some(1e-3),
            ..Default::default()
        };
        let case = ctx.case(fp, vec![3, 2], v);
        let mut curves = Vec::new();
        let mut starts: Vec<(String, &Point)> = vec![
            (format!("increasing ({:?})", up2[i].class), &up2[i]),
            (format!("decreasing ({:?})", down2[i].class), &down2[i]),
        ];
        for (k, &(_, p)) in new_lcos.iter().filter(|&&(j, _)| j == i).enumerate() {
            starts.push((format!("modal IC, new LCO {}", k + 1), p));
        }
        for (label, p) in starts {
            let run = run_section(&case, &p.x_end, &section, &ss).map_err(sweep_err)?;
            curves.push((
                label,
                phase_portrait(&run, kg, vg, 180.0 / std::f64::consts::PI),
            ));
        }
        let title = format!(
            "Fig. 43a: scenario ii, phase portraits at V/V_F = {:.1} %",
            ctx.pct(v)
        );
        let svg = crate::plot::line_plot_svg(
            &title,
            "gamma [deg]",
            "gamma' [deg/s]",
            &curves,
            false,
            false,
        )
        .map_err(plot_err(&title))?;
        out.files.push((
            "figures/ch5_fig43a_ii_phase_portraits.svg".into(),
            svg.into_bytes(),
        ));
    }
    out.files
        .push(("data/ch5_ii_modal_ic_runs.csv".into(), data.into_bytes()));
    out.files.push((
        "data/ch5_ii_modal_ic_summary.csv".into(),
        summary.into_bytes(),
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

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
