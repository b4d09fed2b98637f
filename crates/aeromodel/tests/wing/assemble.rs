//! The Rayleigh–Ritz assembly of the strip-theory wing (src/wing/assemble.rs): orthogonality
//! and the analytic frequencies of the uniform wing, convergence, the typical section, segments
//! and the ailerons' rows against closed forms.

use std::f64::consts::PI;

use aeromodel::wing::{
    cantilever_root, goland_aileron, Aileron, Wing, WingParams, WingSegment, GOLAND_SEGMENT,
};
use aeromodel::{AeroMatrices, HingeGeometry, SectionParams};

use super::{Bending, Torsion};

fn uniform(cg: f64, nb: usize, nt: usize) -> Wing {
    let seg = WingSegment {
        centre_of_gravity: cg,
        ..GOLAND_SEGMENT
    };
    Wing::new(WingParams::uniform(seg, nb, nt)).unwrap()
}

/// Mode-shape orthogonality: on a uniform wing the bending and torsion blocks of M and K
/// are diagonal to quadrature accuracy, the diagonal of M is `m ∫φ²` (= m L/4 for a
/// unit-tip clamped–free mode... computed here against `K_ii / ω_i²` with the analytic
/// ω_i = β_i² √(EI/m) and ω_j = γ_j √(GJ/I_α)), and with CG = EA the blocks decouple.
#[test]
fn modes_are_orthogonal_and_have_the_analytic_frequencies() {
    let (nb, nt) = (20, 20);
    let w = uniform(GOLAND_SEGMENT.elastic_axis, nb, nt);
    let (m, k) = (w.mass(), w.stiffness());
    let s = GOLAND_SEGMENT;
    let l = s.length;
    for i in 0..nb + nt {
        for j in 0..nb + nt {
            if i != j {
                let scale = (m[(i, i)] * m[(j, j)]).sqrt();
                assert!(
                    m[(i, j)].abs() < 1e-10 * scale,
                    "M[{i},{j}] = {}",
                    m[(i, j)]
                );
                let scale = (k[(i, i)] * k[(j, j)]).sqrt();
                assert!(
                    k[(i, j)].abs() < 1e-10 * scale,
                    "K[{i},{j}] = {}",
                    k[(i, j)]
                );
            }
        }
    }
    for i in 0..nb {
        let beta = cantilever_root(i + 1) / l;
        let omega2 = beta.powi(4) * s.ei / s.mass;
        let got = k[(i, i)] / m[(i, i)];
        assert!(
            (got / omega2 - 1.0).abs() < 1e-10,
            "bending {i}: {got} vs {omega2}"
        );
        // A unit-tip clamped–free mode has ∫φ² dy = L/4 exactly.
        assert!((m[(i, i)] / (s.mass * l / 4.0) - 1.0).abs() < 1e-10);
    }
    for j in 0..nt {
        let g = (2 * j + 1) as f64 * PI / (2.0 * l);
        let omega2 = g * g * s.gj / s.i_alpha;
        let got = k[(nb + j, nb + j)] / m[(nb + j, nb + j)];
        assert!(
            (got / omega2 - 1.0).abs() < 1e-10,
            "torsion {j}: {got} vs {omega2}"
        );
    }
    let freqs = w.natural_frequencies();
    let b1 = cantilever_root(1).powi(2) / (l * l) * (s.ei / s.mass).sqrt();
    assert!((freqs[0] / b1 - 1.0).abs() < 1e-10);
    // With the CG off the elastic axis only the bending–torsion block couples.
    let w = uniform(0.43, nb, nt);
    let m = w.mass();
    assert!(m[(0, nb)].abs() > 1e-3 * m[(0, 0)]);
    for i in 0..nb {
        for j in 0..nb {
            if i != j {
                assert!(m[(i, j)].abs() < 1e-10 * m[(i, i)]);
            }
        }
    }
}

/// Rayleigh–Ritz: with nested bases every coupled natural frequency falls monotonically
/// with more modes and converges (the first two Goland frequencies to 1e-6 relative
/// between 16 and 24 modes of each kind).
#[test]
fn coupled_frequencies_converge_from_above() {
    let mut prev: Option<Vec<f64>> = None;
    let mut last: Vec<f64> = vec![];
    for n in [2, 4, 8, 16, 24] {
        let f = Wing::new(WingParams::goland(n, n))
            .unwrap()
            .natural_frequencies();
        if let Some(p) = &prev {
            for i in 0..4 {
                assert!(
                    f[i] <= p[i] * (1.0 + 1e-12),
                    "mode {i}: {} > {}",
                    f[i],
                    p[i]
                );
            }
        }
        if n == 24 {
            for i in 0..2 {
                assert!((f[i] / last[i] - 1.0f64).abs() < 1e-6, "mode {i}");
            }
        }
        last = f.clone();
        prev = Some(f);
    }
}

/// One uniform section with one bending and one torsion mode and an aileron over the whole
/// unit span: the wing's generalized matrices are the typical section's Eq. 25 mass matrix and
/// Eq. 6 `Q_a(ik)` (thesis Eq. 25–31), entry by entry, each times the same span integral of
/// its two shape functions (`∫φ², ∫φψ, ∫ψ², ∫φ, ∫ψ, ∫1` over `[0, 1]`, in closed form): the
/// assembly is `∫ Nᵀ M_s N dy` and `∫ Nᵀ Q_a N dy` with the section's own matrices.
#[test]
fn one_section_reproduces_the_typical_section() {
    let sp = aeromodel::Preset::A1.params();
    // A1 in wing terms: chord 2b, EA and hinge as chord fractions, CG from S_α.
    let chord = 2.0 * sp.b;
    let ea = (sp.a + 1.0) / 2.0;
    let cg = ea + sp.s_alpha / (sp.m * chord);
    let seg = WingSegment {
        length: 1.0,
        chord,
        elastic_axis: ea,
        centre_of_gravity: cg,
        mass: sp.m,
        i_alpha: sp.i_alpha,
        ei: 1.0,
        gj: 1.0,
    };
    let params = WingParams {
        segments: vec![seg],
        n_bending: 1,
        n_torsion: 1,
        ailerons: vec![Aileron {
            y_start: 0.0,
            y_end: 1.0,
            hinge: (sp.c.unwrap() + 1.0) / 2.0,
            i_beta: sp.i_beta.unwrap(),
            s_beta: sp.s_beta.unwrap(),
            k_beta: sp.k_beta.unwrap(),
            d_beta: 0.0,
        }],
    };
    params.validate().unwrap();
    let wing = Wing::new(params).unwrap();
    let section = SectionParams { ..sp };
    let ms = section.mass_matrix();
    let aero = AeroMatrices::new(&section.geometry());
    // Coordinates w₁, θ₁, β₁ carry the section's h, α, β with the shapes φ₁, ψ₁, 1.
    let (phi, psi) = (Bending::new(1, 1.0), Torsion::new(1, 1.0));
    let (fp, fs) = (phi.integral(0.0, 1.0), psi.integral(0.0, 1.0));
    let cross = phi.integral_times(&psi, 0.0, 1.0);
    // A unit-tip clamped–free bending mode has ∫φ² dy = L/4 exactly.
    let span = [
        [0.25, cross, fp],
        [cross, psi.square_integral(), fs],
        [fp, fs, 1.0],
    ];
    for i in 0..3 {
        for j in 0..3 {
            let want = ms[(i, j)] * span[i][j];
            let e = (wing.mass()[(i, j)] - want).abs();
            assert!(e < 1e-13 * (1.0 + want.abs()), "M[{i},{j}]");
        }
    }
    assert_eq!(wing.stiffness()[(2, 2)], sp.k_beta.unwrap());
    for k in [0.0, 0.05, 0.3, 1.0, 2.0] {
        let (qw, qs) = (wing.gaf(k), aero.qa(k));
        for i in 0..3 {
            for j in 0..3 {
                let want = qs[(i, j)] * span[i][j];
                let e = (qw[(i, j)] - want).norm();
                assert!(e < 1e-12 * (1.0 + want.norm()), "Q[{i},{j}]({k})");
            }
        }
    }
}

/// Splitting a uniform wing into segments changes nothing; an aileron over part of the
/// span adds one coordinate whose row only sees that part.
#[test]
fn segments_and_aileron_are_consistent() {
    let one = Wing::new(WingParams::goland(4, 3)).unwrap();
    let mut halves = WingParams::goland(4, 3);
    let mut s = GOLAND_SEGMENT;
    s.length = 2.0;
    let mut t = GOLAND_SEGMENT;
    t.length = GOLAND_SEGMENT.length - 2.0;
    halves.segments = vec![s, t];
    let two = Wing::new(halves).unwrap();
    let (qa, qb) = (one.gaf(0.4), two.gaf(0.4));
    for i in 0..one.n() {
        for j in 0..one.n() {
            let sc = 1.0 + one.mass()[(i, i)].abs();
            assert!((one.mass()[(i, j)] - two.mass()[(i, j)]).abs() < 1e-10 * sc);
            assert!((qa[(i, j)] - qb[(i, j)]).norm() < 1e-10 * (1.0 + qa[(i, i)].norm()));
        }
    }
    let wa = Wing::new(WingParams::goland_with_aileron(4, 3)).unwrap();
    assert_eq!(wa.n(), 8);
    assert_eq!(wa.hinge_index(), Some(7));
    assert_eq!(wa.coordinate_units()[7], "rad");
    assert_eq!(wa.coordinate_names()[4], "torsion_1");
    let ail = goland_aileron();
    let span = ail.y_end - ail.y_start;
    assert!((wa.mass()[(7, 7)] - ail.i_beta * span).abs() < 1e-12);
    assert_eq!(wa.stiffness()[(7, 7)], ail.k_beta);
}

/// Each aileron's row of `M`, `K`, `D` and its diagonal GAF against closed forms (Eq. 25
/// per station integrated over the aileron's span; Eq. 6 `Q_a,ββ` times its span): with
/// one aileron (the preset; its matrices were checked bit for bit against the
/// one-aileron code when `ailerons` replaced `aileron`) and with three touching ones,
/// whose rows see only their own span and whose hinge springs do not couple.
#[test]
fn aileron_rows_match_closed_forms() {
    for count in [1, 3] {
        let (nb, nt) = (4, 3);
        let p = WingParams::goland_with_ailerons(nb, nt, count);
        if count == 1 {
            assert_eq!(p, WingParams::goland_with_aileron(nb, nt));
        }
        let w = Wing::new(p.clone()).unwrap();
        assert_eq!(w.n(), nb + nt + count);
        assert_eq!(
            w.hinge_indices(),
            (nb + nt..nb + nt + count).collect::<Vec<_>>()
        );
        let names = w.coordinate_names();
        assert_eq!(names[nb + nt..].to_vec(), Wing::aileron_names(count));
        let s = GOLAND_SEGMENT;
        let (b, a) = (s.chord / 2.0, 2.0 * s.elastic_axis - 1.0);
        let (m, k, d) = (w.mass(), w.stiffness(), w.damping());
        for (l, ail) in p.ailerons.iter().enumerate() {
            let j = nb + nt + l;
            let span = ail.y_end - ail.y_start;
            let c = 2.0 * ail.hinge - 1.0;
            let close = |got: f64, want: f64, what: &str| {
                assert!(
                    (got - want).abs() < 1e-11 * (1.0 + want.abs()),
                    "{count} ailerons, {what}: {got} vs {want}"
                )
            };
            close(m[(j, j)], ail.i_beta * span, "M_bb");
            for i in 0..nb {
                let want =
                    ail.s_beta * Bending::new(i + 1, s.length).integral(ail.y_start, ail.y_end);
                close(m[(i, j)], want, "M_wb");
            }
            for t in 0..nt {
                let want = (ail.i_beta + b * (c - a) * ail.s_beta)
                    * Torsion::new(t + 1, s.length).integral(ail.y_start, ail.y_end);
                close(m[(nb + t, j)], want, "M_tb");
            }
            assert_eq!(k[(j, j)], ail.k_beta);
            assert_eq!(d[(j, j)], ail.d_beta);
            for other in 0..w.n() {
                if other != j {
                    assert_eq!(k[(j, other)], 0.0);
                    if other >= nb + nt {
                        // Distinct ailerons share no station: no inertial coupling.
                        assert_eq!(m[(j, other)], 0.0);
                    }
                }
            }
            let aero = AeroMatrices::new(&HingeGeometry {
                b,
                a,
                c: Some(c),
                d: None,
            });
            for kk in [0.0, 0.3, 1.5] {
                let want = aero.qa(kk)[(2, 2)] * span;
                let got = w.gaf(kk)[(j, j)];
                assert!(
                    (got - want).norm() < 1e-11 * (1.0 + want.norm()),
                    "Q_bb({kk})"
                );
            }
        }
    }
}
