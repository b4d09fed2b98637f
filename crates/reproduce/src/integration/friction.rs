//! `integration`, Fig. 8: freeplay with friction — RK, HF (Hénon on the freeplay only) and H
//! against EXACT, with the stick friction model and the thesis' slip-only Eq. 2.

use dynsys::{AeroPiecewise, AeroelasticModel, Freeplay, Friction, FrictionModel, Nonlinearities};
use henon::{ExactAffine, Integrator, Settings, Surface};

use super::methods::henon_err;
use super::missing;
use crate::{record, ReproError};
use studies::report::Record;

/// The stick model reaches an LCO by Eq. 15 (extremes of β, ε = 1e-10); slip-only (once-per-
/// step handling, the only bounded way to integrate Eq. 2 there) chatters at step scale, so
/// its "LCO" is summarised over the last 50 cycles of the β = 0 up-crossing section: mean
/// period, mean peak-to-peak and the cycle-to-cycle scatter, at two steps.
pub(super) fn friction_models(
    model: &AeroelasticModel,
    records: &mut Vec<Record>,
) -> Result<(), ReproError> {
    let k = model
        .displacement_index(2)
        .ok_or_else(|| missing("A1.friction_V20", "beta is not a state"))?;
    let kv = model
        .velocity_index(2)
        .ok_or_else(|| missing("A1.friction_V20", "beta_dot is not a state"))?;
    let mut x0 = vec![0.0; model.n_states()];
    x0[k] = 1f64.to_radians();
    let nl = |fm| Nonlinearities {
        freeplays: vec![Freeplay::symmetric(2, 0.5f64.to_radians())],
        frictions: vec![Friction {
            dof: 2,
            torque: 5e-3,
        }],
        friction_model: fm,
    };
    let src = "§3.2.3 / SPEC-NOTES (A1, 20 m/s, C = 5e-3, δ = 0.5°)";
    let stick = AeroPiecewise::new(model, 20.0, &nl(FrictionModel::Stick))?;
    let obs = [henon::Observer::extremes(k, kv)];
    let st = Settings::new(1e-3, 300.0)
        .map_err(henon_err)?
        .with_lco(henon::LcoSettings::new(0, k))
        .with_event_recording(false);
    let o = ExactAffine::new(&stick)
        .map_err(henon_err)?
        .integrate(0.0, &x0, &st, &obs)
        .map_err(henon_err)?;
    let henon::StopReason::Lco(lco) = &o.stop else {
        return Err(missing(
            "A1.friction_V20.stick.lco_peak_to_peak_deg",
            format!("no LCO in 300 s: {:?}", o.stop),
        ));
    };
    records.push(record(
        "A1.friction_V20.stick.lco_peak_to_peak_deg",
        src,
        None,
        lco.peak_to_peak().to_degrees(),
        "deg",
    )?);
    records.push(record(
        "A1.friction_V20.stick.lco_frequency_hz",
        src,
        None,
        lco.frequency,
        "Hz",
    )?);
    records.push(record(
        "A1.friction_V20.stick.lco_detected_at_s",
        src,
        None,
        o.t,
        "s",
    )?);
    records.push(record(
        "A1.friction_V20.stick.events_per_step",
        src,
        None,
        o.stats.events as f64 / o.stats.steps as f64,
        "-",
    )?);
    // §3.1.2: "for a cycle of motion with only the first harmonic being significant, the
    // computational algorithm needs to perform the Hénon's approach six times" (four freeplay
    // boundaries, two u̇ = 0). Switching events per period over 10 periods of the LCO (no
    // observers, so only switches count); with the stick model a turning point can be two
    // events (slip → stick, stick → slip on f = ±C).
    // The window is 10 whole periods, half-open, shifted by a quarter period so that no
    // event sits on its edges.
    let n_periods = 10.0;
    let (t_a, t_b) = (0.25 * lco.period, (n_periods + 0.25) * lco.period);
    let cont = Settings::new(1e-3, t_b + 0.5 * lco.period).map_err(henon_err)?;
    let c = ExactAffine::new(&stick)
        .map_err(henon_err)?
        .integrate(0.0, &o.x, &cont, &[])
        .map_err(henon_err)?;
    let in_window: Vec<&henon::Event> = c
        .events
        .iter()
        .filter(|e| e.t >= t_a && e.t < t_b)
        .collect();
    let n_events = in_window.len();
    // Surfaces of the piecewise system: the two freeplay boundaries first (dynsys order).
    let n_freeplay = in_window
        .iter()
        .filter(|e| matches!(e.kind, henon::EventKind::Switch { surface, .. } if surface < 2))
        .count();
    records.push(record(
        "A1.friction_V20.stick.freeplay_boundary_events_per_lco_cycle",
        "§3.1.2 (four of the six are freeplay boundaries; ours)",
        Some(4.0),
        n_freeplay as f64 / n_periods,
        "count",
    )?);
    records.push(record(
        "A1.friction_V20.stick.switching_events_per_lco_cycle",
        "§3.1.2 (\"needs to perform the Hénon's approach six times\" per first-harmonic cycle; stick model)",
        Some(6.0),
        n_events as f64 / n_periods,
        "count",
    )?);
    for dt in [1e-3, 1e-4] {
        let slip = AeroPiecewise::new(model, 20.0, &nl(FrictionModel::SlipOnly))?;
        let section = [henon::Observer::section(
            Surface::coordinate(k, 0.0).map_err(henon_err)?,
            henon::Direction::Increasing,
        )];
        let st = Settings::new(dt, 200.0)
            .map_err(henon_err)?
            .with_sampling((1e-3 / dt).round() as usize);
        let o = ExactAffine::new(&slip)
            .map_err(henon_err)?
            .integrate(0.0, &x0, &st, &section)
            .map_err(henon_err)?;
        let tag = if dt == 1e-3 { "dt1e-3" } else { "dt1e-4" };
        let id = format!("A1.friction_V20.slip_only.{tag}");
        if !matches!(o.stop, henon::StopReason::EndTime) {
            return Err(missing(&id, format!("run stopped early: {:?}", o.stop)));
        }
        let times: Vec<f64> = o
            .events
            .iter()
            .filter(|e| matches!(e.kind, henon::EventKind::Observed { .. }))
            .map(|e| e.t)
            .collect();
        if times.len() < 52 {
            return Err(missing(&id, "fewer than 51 cycles"));
        }
        let last = &times[times.len() - 51..];
        let periods: Vec<f64> = last.windows(2).map(|w| w[1] - w[0]).collect();
        let mean = periods.iter().sum::<f64>() / periods.len() as f64;
        let sd =
            (periods.iter().map(|p| (p - mean).powi(2)).sum::<f64>() / periods.len() as f64).sqrt();
        // Peak-to-peak per cycle from the 1e-3 s samples between consecutive section crossings.
        let mut p2p = Vec::new();
        for w in last.windows(2) {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for smp in o.samples.iter().filter(|smp| smp.t >= w[0] && smp.t < w[1]) {
                lo = lo.min(smp.x[k]);
                hi = hi.max(smp.x[k]);
            }
            p2p.push((hi - lo).to_degrees());
        }
        let pm = p2p.iter().sum::<f64>() / p2p.len() as f64;
        let psd = (p2p.iter().map(|p| (p - pm).powi(2)).sum::<f64>() / p2p.len() as f64).sqrt();
        records.push(record(
            &format!("{id}.mean_frequency_hz"),
            src,
            None,
            1.0 / mean,
            "Hz",
        )?);
        records.push(record(
            &format!("{id}.period_scatter_rel"),
            src,
            None,
            sd / mean,
            "-",
        )?);
        records.push(record(
            &format!("{id}.mean_peak_to_peak_deg"),
            src,
            None,
            pm,
            "deg",
        )?);
        records.push(record(
            &format!("{id}.peak_to_peak_scatter_deg"),
            src,
            None,
            psd,
            "deg",
        )?);
        records.push(record(
            &format!("{id}.events_per_step"),
            src,
            None,
            o.stats.events as f64 / o.stats.steps as f64,
            "-",
        )?);
    }
    Ok(())
}
