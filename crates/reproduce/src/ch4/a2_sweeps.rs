//! The time-domain side of chapter 4 for A2 (thesis §4.3, Fig. 30–32): bifurcation sweeps of
//! A2 with δ = 0.5° on β over 0.10 ≤ V/V_F ≤ 0.99 (steps of 0.01 V_F), both directions, 70 s
//! per point, exact propagator; harmonic amplitudes U₁ … U₆ of β in steady state.
//!
//! "LCO starts" (Fig. 30, solid line at V/V_F = 0.35) is read as the lowest speed of the
//! increasing sweep, started from β⁰ = 1° at 0.10 V_F, from which the LCO detector fires at
//! the next five points; "even harmonics appear" (dashed line at 0.77) as the lowest speed
//! where (U₂ + U₄)/U₁ > 1e-3 on an LCO (a symmetric LCO of a symmetric freeplay has no even
//! harmonics at all: they appear when the orbit loses its half-wave symmetry).

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroelasticModel, Freeplay, Nonlinearities};
use studies::progress::Progress;

use crate::{flutter_speed, record, Output, ReproError};
use figures::scatter_svg;
use studies::sweep::{sweep_both, Case, Classification, Parameter, Point};

/// Records, figures and data of the A2 time-domain study (merged into the `ch4` target).
pub(super) fn a2_time_domain(progress: &dyn Progress) -> Result<Output, ReproError> {
    let model = AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A2.params()).map_err(dynsys::DynError::from)?,
        &AeroConfig::default(),
    )?;
    let vf = flutter_speed(&model, "A2.V_F")?;
    let ratios: Vec<f64> = (10..=99).map(|i| i as f64 / 100.0).collect();
    let speeds: Vec<f64> = ratios.iter().map(|r| r * vf).collect();
    let k = model
        .displacement_index(2)
        .ok_or_else(|| ReproError::Integration("beta is not a state".into()))?;
    let mut x0 = vec![0.0; model.n_states()];
    x0[k] = 1f64.to_radians();
    let case = Case {
        model,
        speed: speeds[0],
        nonlinearities: Nonlinearities {
            freeplays: vec![Freeplay::symmetric(2, 0.5f64.to_radians())],
            ..Default::default()
        },
        observe: vec![2],
    };
    progress.start(
        "A2 time domain: 90 speeds up and down (parallel), 70 s max",
        2 * speeds.len() as u64,
    );
    let s = crate::sweep_settings();
    let tick = studies::progress::ticker(progress);
    let (up, mut down) = sweep_both(&case, Parameter::Airspeed, &speeds, &x0, &s, &tick)
        .map_err(|e| ReproError::Integration(e.to_string()))?;
    down.reverse();
    let mut records = Vec::new();
    let src = "Fig. 30/32 (time domain, ours: A2, δ = 0.5°)";
    // LCO onset: the first speed from which the next five points are all LCOs (established,
    // not an isolated detection).
    let lco = |p: &Point| p.class == Classification::Lco;
    let onset = |b: &[Point]| (0..b.len().saturating_sub(4)).find(|&i| b[i..i + 5].iter().all(lco));
    if let Some(i) = onset(&up) {
        records.push(record(
            "A2.ch4.lco_onset_V_over_VF",
            "Fig. 30 (\"V/V_F = 0.35, where time LCO starts\")",
            Some(0.35),
            ratios[i],
            "-",
        )?);
    }
    if let Some(i) = onset(&down) {
        records.push(record(
            "A2.ch4.lco_onset_V_over_VF.decreasing_sweep",
            src,
            None,
            ratios[i],
            "-",
        )?);
    }
    let even = |p: &Point| {
        lco(p)
            && p.harmonics.len() >= 4
            && p.harmonics[0] > 0.0
            && (p.harmonics[1] + p.harmonics[3]) / p.harmonics[0] > 1e-3
    };
    for (tag, branch, thesis) in [("", &up, Some(0.77)), (".decreasing_sweep", &down, None)] {
        if let Some(i) = branch.iter().position(even) {
            records.push(record(
                &format!("A2.ch4.even_harmonics_V_over_VF{tag}"),
                "Fig. 30/32 (\"V/V_F = 0.77, even harmonics appear\")",
                thesis,
                ratios[i],
                "-",
            )?);
        }
    }
    // Fig. 31: at V/V_F = 0.16 "no LCO is identified" (increasing sweep).
    let mut extra_files: Vec<(String, Vec<u8>)> = Vec::new();
    if let Some(i16) = ratios.iter().position(|r| (r - 0.16).abs() < 1e-9) {
        records.push(record(
            "A2.ch4.lco_at_0.16VF",
            "Fig. 31 (\"no LCO identified\")",
            Some(0.0),
            if lco(&up[i16]) { 1.0 } else { 0.0 },
            "bool",
        )?);
        // The point's own run: 70 s from the previous point's final state.
        if i16 > 0 {
            let c16 = case
                .with(Parameter::Airspeed, speeds[i16])
                .map_err(|e| ReproError::Integration(e.to_string()))?;
            let h = crate::beta_history(&c16, &up[i16 - 1].x_end, 70.0, 0.0, 1e-2)?;
            let title = format!(
                "Fig. 31: A2 at V/V_F = 0.16, increasing sweep ({:?})",
                up[i16].class
            );
            let svg = figures::line_plot_svg(
                &title,
                "t [s]",
                "beta [deg]",
                &[(
                    "beta".to_string(),
                    h.iter().map(|q| (q.0, q.1)).collect::<Vec<_>>(),
                )],
                false,
                false,
            )
            .map_err(crate::plot_err(&title))?;
            extra_files.push((
                "figures/ch4_fig31_a2_time_response_0.16VF.svg".into(),
                svg.into_bytes(),
            ));
        }
    }
    // Fig. 26: displacement and restoring-torque spectra of the steady LCO at 0.44 V_F:
    // F_n/U_n is not one constant k̂ (the premise that Eq. 17 relaxes).
    let i44 = ratios
        .iter()
        .position(|r| (r - 0.44).abs() < 1e-9)
        .unwrap_or(34);
    if lco(&up[i44]) {
        let c44 = case
            .with(Parameter::Airspeed, speeds[i44])
            .map_err(|e| ReproError::Integration(e.to_string()))?;
        let h = crate::beta_history(&c44, &up[i44].x_end, 20.0, 0.0, 1e-3)?;
        let beta: Vec<f64> = h.iter().map(|p| p.1.to_radians()).collect();
        let fp = c44.nonlinearities.freeplays[0];
        let kb = c44.model.hinge_stiffness()[2];
        let torque: Vec<f64> = beta.iter().map(|&b| fp.force(b, kb)).collect();
        let f1 = up[i44].f1_hz;
        let mut csv = String::from("n,U_n_rad,F_n_Nm_per_m,F_n_over_U_n\n");
        let (mut un, mut fn_) = (Vec::new(), Vec::new());
        for n in 1..=7usize {
            let u = studies::spectrum::fourier_amplitude(&beta, 1e-3, f1, n);
            let f = studies::spectrum::fourier_amplitude(&torque, 1e-3, f1, n);
            csv.push_str(&format!("{n},{u},{f},{}\n", f / u));
            un.push((n as f64, u));
            fn_.push((n as f64, f));
            if n % 2 == 1 {
                let thesis = (n == 1).then_some(0.097584);
                let src = if n == 1 {
                    "Fig. 26 (F₁/U₁ = k̂ = 0.097584)"
                } else {
                    "Fig. 26 (\"F_n/U_n is not a constant\")"
                };
                records.push(record(
                    &format!("A2.ch4.fig26.F{n}_over_U{n}"),
                    src,
                    thesis,
                    f / u,
                    "Nm/rad/m",
                )?);
            }
        }
        extra_files.push((
            "data/ch4_fig26_a2_spectra.csv".to_string(),
            csv.into_bytes(),
        ));
        // Normalised by the first harmonic: the torque's odd harmonics fall off more slowly
        // than the displacement's (F_n/U_n grows with n).
        let norm = |v: &[(f64, f64)]| -> Vec<(f64, f64)> {
            let a = v.first().map_or(1.0, |q| q.1);
            v.iter().map(|&(n, x)| (n, x / a)).collect()
        };
        let title = format!(
            "Fig. 26: A2 at 0.44 V_F, harmonics of beta and of the hinge torque (f1 = {f1:.3} Hz)"
        );
        let svg = figures::line_plot_svg(
            &title,
            "harmonic n",
            "amplitude / first harmonic",
            &[
                ("U_n / U_1 (displacement)".to_string(), norm(&un)),
                ("F_n / F_1 (freeplay torque)".to_string(), norm(&fn_)),
            ],
            false,
            true,
        )
        .map_err(crate::plot_err(&title))?;
        extra_files.push((
            "figures/ch4_fig26_a2_harmonics_U_F.svg".into(),
            svg.into_bytes(),
        ));
    }
    for (tag, branch) in [("", &up), (".decreasing_sweep", &down)] {
        let p = &branch[i44];
        if lco(p) {
            records.push(record(
                &format!("A2.ch4.f1_at_0.44VF{tag}"),
                "Fig. 26–27 (\"f₁ = 3.50 Hz\", time domain)",
                Some(3.50),
                p.f1_hz,
                "Hz",
            )?);
            records.push(record(
                &format!("A2.ch4.U1_deg_at_0.44VF{tag}"),
                src,
                None,
                p.harmonics[0].to_degrees(),
                "deg",
            )?);
            records.push(record(
                &format!("A2.ch4.U3_deg_at_0.44VF{tag}"),
                src,
                None,
                p.harmonics[2].to_degrees(),
                "deg",
            )?);
        }
    }
    // Files: CSV of both branches, and Fig. 32-like harmonic amplitudes.
    let mut csv =
        String::from("V_over_VF,direction,class,f1_hz,U1_deg,U2_deg,U3_deg,U4_deg,U5_deg,U6_deg\n");
    for (dir, branch) in [("increasing", &up), ("decreasing", &down)] {
        for (r, p) in ratios.iter().zip(branch.iter()) {
            let u: Vec<String> = (0..6)
                .map(|n| {
                    p.harmonics
                        .get(n)
                        .map_or(f64::NAN, |v| v.to_degrees())
                        .to_string()
                })
                .collect();
            csv.push_str(&format!(
                "{r},{dir},{:?},{},{}\n",
                p.class,
                p.f1_hz,
                u.join(",")
            ));
        }
    }
    let mut files = vec![("data/ch4_a2_time_domain.csv".to_string(), csv.into_bytes())];
    files.append(&mut extra_files);
    let series: Vec<(String, Vec<(f64, f64)>)> = (0..6)
        .map(|n| {
            let pts = ratios
                .iter()
                .zip(&up)
                .filter(|(_, p)| lco(p))
                .map(|(r, p)| (*r, p.harmonics[n].to_degrees()))
                .collect();
            (format!("U{} (increasing)", n + 1), pts)
        })
        .collect();
    let svg = scatter_svg(
        "Fig. 32: A2 harmonic amplitudes of beta (time domain)",
        "V/V_F [-]",
        "U_n [deg]",
        &series,
    )
    .map_err(|source| ReproError::Plot {
        name: "ch4_fig32".into(),
        source,
    })?;
    files.push((
        "figures/ch4_fig32_a2_harmonics.svg".into(),
        svg.into_bytes(),
    ));
    Ok(Output { records, files })
}
