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
//! Beyond the sweeps (all with [`studies::poincare`], exact event states):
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

//!
//! Modules, along the thesis' sections: `lco` (what an LCO is here: amplitude, simple or
//! complex, its identity up to the start of its period and its mirror image), `statements`
//! (§5.2–5.4 statements read off the sweeps), `sections` (§5.3.1, Fig. 40–41), `modal`
//! (§5.3.2, Fig. 43 and 45), `portraits` (Fig. 42, 45–47, 49).

mod lco;
mod modal;
mod portraits;
mod sections;
mod statements;

pub use lco::{mirror, same, same_signature, signature, FREQ_TOL};
pub use modal::on_branch;

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroelasticModel, Freeplay, Nonlinearities};
use studies::progress::Progress;

use crate::readouts::longest_run;
use crate::{flutter_speed, record, Output, ReproError};
use figures::scatter_svg;
use studies::sweep::{sweep_both, Case, Classification, Parameter, Point};

use lco::{amplitude, complex, same_flags, simple, sweep_err};
use modal::modal_ic;
use sections::{fig40, fig41};
use statements::further_statements;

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
pub fn run(progress: &dyn Progress) -> Result<Output, ReproError> {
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
    let tick = studies::progress::ticker(progress);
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
        progress.start(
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
            let sp = studies::spectrum::amplitude_spectrum(&beta, 1e-3)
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
            let svg =
                figures::line_plot_svg(title, x, y, series, false, false).map_err(|source| {
                    ReproError::Plot {
                        name: fig.into(),
                        source,
                    }
                })?;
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
    let sweeps = portraits::Sweeps {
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
    portraits::figures(&sweeps, &mut out)?;
    Ok(out)
}

/// `V_F2^γ` of the inner-of-tab sub-linear system with our RFA grid (k ∈ [0, 2]; Table 5
/// prints 5.47 m/s, shared/SPEC-NOTES.md explains the difference; the `linear` target
/// computes it).
const V_F2_GAMMA: f64 = 5.56;
/// `V_F3^γ` of the inner-of-tab sub-linear system (Table 5: 13.73 m/s; ours 13.74 m/s).
const V_F3_GAMMA: f64 = 13.74;
/// Distinct section points / LCOs are told apart at this distance \[rad\] (or \[m\] for h).
pub const DISTINCT_TOL: f64 = 1e-6;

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
