//! `ch4`, §4.2.2 and §4.3: the iterative ELT with friction against time-domain sweeps with
//! friction (Fig. 33–35).

use dynsys::Direction;
use freqdomain::IterativeElt;

use super::elt::SAME_MODE_REL_F;
use super::td::oscillates;
use super::DELTA_DEG;
use crate::{push_figure as svg, record as rec, Output, ReproError};
use figures::{scatter_svg, Mark, Plot, Series};
use studies::sweep::Point;

/// `(U₁, f)` of the iterative ELT at speed `v` on the mode of frequency `f_ref` (within
/// [`SAME_MODE_REL_F`]): linear interpolation in V between converged points of consecutive p
/// values with the same direction that bracket `v`, or — across a fold in p, where the
/// destabilising and the stabilising crossing of the last p of the mode bracket `v` (the next
/// p has no crossing of that mode) — the U₁ of that p (the tip lies between it and the next
/// p, so this slightly underestimates U₁ there). Of several
/// candidates, the one whose frequency is nearest `f_ref`.
pub(super) fn iterative_at_speed(r: &IterativeElt, v: f64, f_ref: f64) -> Option<(f64, f64)> {
    let close = |a: &freqdomain::IterativePoint, b: &freqdomain::IterativePoint| {
        (a.freq_hz - b.freq_hz).abs() < SAME_MODE_REL_F * a.freq_hz
            && (a.speed - v) * (b.speed - v) <= 0.0
            && a.speed != b.speed
    };
    let mut cands: Vec<(f64, f64)> = Vec::new();
    for (j, pts) in r.per_p.iter().enumerate() {
        for a in pts.iter().filter(|a| a.converged) {
            for b in pts.iter().filter(|b| b.converged) {
                let tip = r.per_p.get(j + 1).is_some_and(|next| {
                    !next.iter().any(|c| {
                        c.converged && (c.freq_hz - a.freq_hz).abs() < SAME_MODE_REL_F * a.freq_hz
                    })
                });
                if tip
                    && a.direction == Direction::Destabilising
                    && b.direction == Direction::Stabilising
                    && close(a, b)
                {
                    let t = (v - a.speed) / (b.speed - a.speed);
                    cands.push((a.u1, a.freq_hz + t * (b.freq_hz - a.freq_hz)));
                }
            }
            let Some(next) = r.per_p.get(j + 1) else {
                continue;
            };
            for b in next.iter().filter(|b| b.converged) {
                if a.direction == b.direction && close(a, b) {
                    let t = (v - a.speed) / (b.speed - a.speed);
                    cands.push((
                        a.u1 + t * (b.u1 - a.u1),
                        a.freq_hz + t * (b.freq_hz - a.freq_hz),
                    ));
                }
            }
        }
    }
    cands
        .into_iter()
        .filter(|c| (c.1 - f_ref).abs() < SAME_MODE_REL_F * f_ref)
        .min_by(|x, y| (x.1 - f_ref).abs().total_cmp(&(y.1 - f_ref).abs()))
}

/// Fig. 35: time-domain runs with freeplay and friction (decreasing sweeps over
/// [`FIG35_SPEEDS`], stick model) against the iterative ELT of the same C.
pub(super) fn fig35(
    out: &mut Output,
    runs: &[(f64, IterativeElt)],
    td: Vec<Vec<Point>>,
) -> Result<(), ReproError> {
    let mut csv = String::from(
        "torque,speed_m_s,td_class,td_u1_deg,td_u3_deg,td_f1_hz,elt_u1_deg,elt_f_hz\n",
    );
    let (mut amp, mut fr) = (Vec::new(), Vec::new());
    let mut f_free: Vec<(f64, f64)> = Vec::new();
    for ((c, r), pts) in runs.iter().zip(td) {
        let label = if *c == 0.0 {
            "C = 0".to_string()
        } else {
            format!("C = {c:e}")
        };
        let (mut ta, mut tf, mut ea, mut ef) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for q in &pts {
            let v = q.value;
            let osc = oscillates(q);
            if *c == 0.0 && osc {
                f_free.push((v, q.f1_hz));
            }
            // The mode: the time-domain LCO's, else the friction-free LCO's at this speed.
            let f_ref = if osc {
                Some(q.f1_hz)
            } else {
                f_free.iter().find(|(w, _)| *w == v).map(|(_, f)| *f)
            };
            let e = f_ref.and_then(|f| iterative_at_speed(r, v, f));
            let u = |i: usize| q.harmonics.get(i).copied().unwrap_or(f64::NAN).to_degrees();
            let (eu, ev) = e.map_or((f64::NAN, f64::NAN), |(a, b)| (a.to_degrees(), b));
            csv.push_str(&format!(
                "{c},{v},{:?},{},{},{},{eu},{ev}\n",
                q.class,
                u(0),
                u(2),
                q.f1_hz
            ));
            let id = format!("A1.fig35.C{c:e}.V{v}.U1_deg");
            let src = "Fig. 35 (time domain: exact propagator, stick friction; ours)";
            if osc {
                out.records
                    .push(rec(&format!("{id}.td"), src, None, u(0), "deg")?);
                ta.push((v, u(0)));
                tf.push((v, q.f1_hz));
            }
            if e.is_some() {
                out.records.push(rec(
                    &format!("{id}.elt"),
                    "Fig. 35 (iterative ELT, interpolated in V; ours)",
                    None,
                    eu,
                    "deg",
                )?);
            }
        }
        for q in r.points().filter(|q| q.converged) {
            ea.push((q.speed, q.u1.to_degrees()));
            ef.push((q.speed, q.freq_hz));
        }
        amp.push((format!("iterative ELT, {label}"), ea));
        amp.push((format!("time domain, {label}"), ta));
        fr.push((format!("iterative ELT, {label}"), ef));
        fr.push((format!("time domain, {label}"), tf));
    }
    out.files.push((
        "data/A1_fig35_td_vs_iterative_elt.csv".into(),
        csv.into_bytes(),
    ));
    svg(
        out,
        "fig35_A1_iterative_vs_td_amplitude.svg",
        // The iterative-ELT points run to U₁ → ∞ near V_F like every DF branch: clipped to
        // the range of the time-domain LCOs.
        amp.iter()
            .fold(
                Plot::new(
                    "Fig. 35: A1 LCO amplitude, iterative ELT and time domain (stick friction)",
                    "V [m/s]",
                    "U1 [deg]",
                )
                .subtitle(format!(
                    "A1 · control-surface freeplay ±{DELTA_DEG} deg + friction C [N m/m]"
                )),
                |p, (l, pts)| {
                    let s = Series::new(l.clone(), pts.clone()).mark(Mark::Markers);
                    p.with(if l.starts_with("iterative") {
                        s.may_diverge().hollow(true)
                    } else {
                        s
                    })
                },
            )
            .svg(),
    )?;
    svg(
        out,
        "fig35_A1_iterative_vs_td_frequency.svg",
        scatter_svg(
            "Fig. 35: A1 LCO frequency, iterative ELT and time domain (stick friction)",
            "V [m/s]",
            "f [Hz]",
            &fr,
        ),
    )
}
