//! Validation of the lifting-surface aerodynamics (docs/theory/dlm.md has each source and the
//! measured numbers): Blair's published 3 × 3 example, the steady and 2-D limits, the
//! Prandtl–Glauert rule, convergence with box count, symmetry, and typed bad input.

use dlm::{
    aic, generalized_forces, normalwash_matrix, pressure, Assembly, Complex64 as C, Condition,
    ControlSurface, Division, DlmError, Mesh, Method, Modes, Surface, Symmetry,
};

fn rect(chord: f64, semispan: f64, nc: usize, ns: usize) -> Surface {
    Surface::trapezoid("wing", [0.0; 3], chord, semispan, chord, 0.0, 0.0, nc, ns)
}

fn cond(mach: f64, k: f64, c_ref: f64) -> Condition {
    Condition {
        mach,
        reduced_frequency: k,
        reference_chord: c_ref,
    }
}

/// Blair, "A Compilation of the Mathematics Leading to the Doublet Lattice Method",
/// WL-TR-92-3028 (1992), worked example: square planform, semispan = chord = 12, symmetric
/// image, 3 × 3 equal boxes, M = 0.5, k = ωb/U = 1 on b = 6, w/U = −i in Blair's sign (+i in
/// ours). Values as tabulated there (also in DLM.jl's tests); rows leading → trailing edge,
/// columns root → tip. Blair integrates the full kernel with the parabolic numerator and
/// Laschka's fit: our full-kernel mode.
#[test]
fn blair_full_kernel_example_matches_within_a_tenth_of_a_percent() {
    let blair = [
        [(-0.54900, 6.2682), (-0.59144, 5.8092), (-0.58286, 4.5474)],
        [(-3.8862, 2.4495), (-3.6405, 2.1530), (-2.8983, 1.4663)],
        [(-3.8736, 1.1745), (-3.6234, 1.0281), (-2.8893, 0.71186)],
    ];
    let mesh = Mesh::new(&[rect(12.0, 12.0, 3, 3)], &[], Symmetry::Symmetric).unwrap();
    let w = vec![C::new(0.0, 1.0); 9];
    let cp = pressure(&mesh, &cond(0.5, 1.0, 12.0), Method::FULL_KERNEL, &w).unwrap();
    let mut worst: f64 = 0.0;
    for (i, row) in blair.iter().enumerate() {
        for (j, &(re, im)) in row.iter().enumerate() {
            let want = C::new(re, im);
            let got = cp[j * 3 + i];
            let rel = (got - want).norm() / want.norm();
            worst = worst.max(rel);
            assert!(
                rel < 1e-3,
                "box (chordwise {i}, spanwise {j}): {got} vs Blair {want}"
            );
        }
    }
    eprintln!("Blair 3x3: worst relative difference {worst:.2e}");
}

/// The oscillatory increment vanishes continuously: as k → 0 the doublet-lattice AIC tends to
/// the vortex-lattice AIC (its k = 0 value), the difference falling in proportion to k.
#[test]
fn quartic_aic_tends_to_the_vortex_lattice_as_k_goes_to_zero() {
    let s = Surface::trapezoid("w", [0.0; 3], 1.0, 2.0, 0.5, 30.0, 5.0, 4, 6);
    let mesh = Mesh::new(&[s], &[], Symmetry::Symmetric).unwrap();
    let q0 = aic(&mesh, &cond(0.5, 0.0, 1.0), Method::QUARTIC).unwrap();
    let dist = |k: f64| {
        let q = aic(&mesh, &cond(0.5, k, 1.0), Method::QUARTIC).unwrap();
        (&q - &q0).norm_l2() / q0.norm_l2()
    };
    let (d3, d4) = (dist(1e-3), dist(1e-4));
    assert!(d4 < 1e-3, "k = 1e-4: relative difference {d4:e}");
    let ratio = d3 / d4;
    assert!(
        (5.0..20.0).contains(&ratio),
        "difference not O(k): {d3:e} / {d4:e}"
    );
}

/// Total lift coefficient of a symmetric half model for w/V = 1 (per radian).
fn lift_slope(mesh: &Mesh, c: &Condition, method: Method) -> f64 {
    let w = vec![C::new(1.0, 0.0); mesh.len()];
    let cp = pressure(mesh, c, method, &w).unwrap();
    let area: f64 = mesh.panels.iter().map(|p| p.area).sum();
    let lift: f64 = mesh
        .panels
        .iter()
        .zip(&cp)
        .map(|(p, d)| d.re * p.area * p.normal[2])
        .sum();
    lift / area
}

/// Span fractions sin(πj/2n), j = 0…n: strips narrowing towards the tip.
fn tip_clustered(n: usize) -> Vec<f64> {
    let mut f: Vec<f64> = (0..=n)
        .map(|j| (std::f64::consts::FRAC_PI_2 * j as f64 / n as f64).sin())
        .collect();
    f[n] = 1.0;
    f
}

/// Helmbold's lift-curve slope of a straight wing with the Prandtl–Glauert factor (DATCOM
/// §4.1.3.2 with zero sweep and κ = 1): 2πA / (2 + √(A²β² + 4)).
fn helmbold(ar: f64, beta: f64) -> f64 {
    2.0 * std::f64::consts::PI * ar / (2.0 + (ar * ar * beta * beta + 4.0).sqrt())
}

/// Lift-curve slopes of flat rectangular wings of aspect ratio 1–20 against Helmbold's
/// formula, within 7 %: Helmbold's formula knows only the aspect ratio, and a rectangular wing
/// lifts less than an elliptic one of the same aspect ratio (Glauert's τ ≈ 0.1–0.2, about 3–6 %
/// at AR 4–8; the vortex lattice here is 4.9–5.3 % below it there, as PanelAero's on the same
/// lattice, and 0.4 % at AR 20).
#[test]
fn rectangular_wing_lift_slopes_follow_helmbold_for_aspect_ratios_1_to_20() {
    let mut report = Vec::new();
    for &ar in &[1.0f64, 2.0, 4.0, 8.0, 20.0] {
        let semispan = ar / 2.0;
        // Strips clustered at the tip (η = sin(πj/2n)): the vortex lattice converges slowly
        // in span with uniform strips (AR 1, 8 × 8 uniform: 1.544; 8 × 32: 1.481).
        let mut s = rect(1.0, semispan, 8, 16);
        s.spanwise = Division::Fractions(tip_clustered(16));
        let mesh = Mesh::new(&[s], &[], Symmetry::Symmetric).unwrap();
        let a = lift_slope(&mesh, &cond(0.0, 0.0, 1.0), Method::QUARTIC);
        let h = helmbold(ar, 1.0);
        report.push((ar, a, h));
        assert!(
            (a - h).abs() / h < 0.07,
            "AR {ar}: C_L_alpha {a:.4} vs Helmbold {h:.4}"
        );
    }
    eprintln!("AR, C_L_alpha, Helmbold: {report:?}");
}

/// The Prandtl–Glauert rule at k = 0: a wing at Mach M has the lift of the incompressible wing
/// stretched streamwise by 1/β, divided by β (an identity of linearised subsonic flow); the
/// vortex lattice and the full kernel must both obey it, and the lift slope follows Helmbold's
/// compressible formula.
#[test]
fn steady_lift_follows_prandtl_glauert() {
    for method in [Method::QUARTIC, Method::FULL_KERNEL] {
        for &m in &[0.5, 0.8] {
            let beta = (1.0f64 - m * m).sqrt();
            let s = Surface::trapezoid("w", [0.0; 3], 1.0, 3.0, 0.6, 20.0, 0.0, 6, 12);
            let mut stretched = s.clone();
            stretched.root_chord /= beta;
            stretched.tip_chord /= beta;
            stretched.tip_leading_edge[0] /= beta;
            let mesh = Mesh::new(&[s], &[], Symmetry::Symmetric).unwrap();
            let mesh_s = Mesh::new(&[stretched], &[], Symmetry::Symmetric).unwrap();
            let a_m = lift_slope(&mesh, &cond(m, 0.0, 1.0), method);
            let a_0 = lift_slope(&mesh_s, &cond(0.0, 0.0, 1.0), method);
            // Δc_p(M) = Δc_p,inc(stretched) / β box by box; each lift coefficient refers to its
            // own wing's area, so C_L(M) = C_L,inc(stretched) / β.
            let want = a_0 / beta;
            assert!(
                (a_m - want).abs() / want < 1e-9,
                "{method:?} M {m}: {a_m} vs {want}"
            );
        }
    }
}

/// Theodorsen's function C(k) = H₁⁽²⁾ / (H₁⁽²⁾ + i H₀⁽²⁾) from libm's Bessel functions.
fn theodorsen(k: f64) -> C {
    let h0 = C::new(libm::j0(k), -libm::y0(k));
    let h1 = C::new(libm::j1(k), -libm::y1(k));
    h1 / (h1 + C::new(0.0, 1.0) * h0)
}

/// Section lift and mid-chord moment (c_l, c_m) of Theodorsen's thin airfoil, b = 1, h
/// positive down (h̄ = h/b) and α nose up about mid-chord (a = 0), e^{iωt}:
/// c_l = L/(ρV²b), c_m = M/(2ρV²b²).
fn theodorsen_section(k: f64) -> [[C; 2]; 2] {
    let pi = std::f64::consts::PI;
    let c = theodorsen(k);
    let i = C::new(0.0, 1.0);
    let cl_h = -pi * k * k + 2.0 * pi * c * i * k;
    let cl_a = pi * i * k + 2.0 * pi * c * (1.0 + i * k / 2.0);
    let cm_h = pi / 2.0 * c * i * k;
    let cm_a = pi / 2.0 * (-i * k / 2.0 + k * k / 8.0) + pi / 2.0 * c * (1.0 + i * k / 2.0);
    [[cl_h, cl_a], [cm_h, cm_a]]
}

/// The mid-span section of a rectangular wing (chord 2, b = 1) in plunge and pitch about
/// mid-chord, from the generalised forces with the force side of the modes restricted to the
/// root strip of a symmetric half model. Strips widen geometrically from the root up to half a
/// chord.
fn mid_span_section_with(ar: f64, k: f64, nc: usize, wmax: f64) -> [[C; 2]; 2] {
    let semispan = ar; // chord 2
    let mut edges = vec![0.0];
    let mut w = 2.0 / nc as f64;
    while *edges.last().unwrap() < semispan {
        let next = (edges.last().unwrap() + w).min(semispan);
        edges.push(next);
        w = (w * 1.3).min(wmax);
    }
    let fr: Vec<f64> = edges.iter().map(|y| y / semispan).collect();
    let mut s = rect(2.0, semispan, nc, 1);
    s.spanwise = Division::Fractions(fr);
    let mesh = Mesh::new(&[s], &[], Symmetry::Symmetric).unwrap();
    let root_width = edges[1];
    let x_mid = 1.0;
    let mut modes = Modes::from_fn(&mesh, 2, |m, p| match m {
        0 => (1.0, 0.0),
        _ => (p[0] - x_mid, 1.0),
    });
    // Generalised forces of the root strip only (the first chordwise row of boxes).
    for j in nc..mesh.len() {
        for m in 0..2 {
            modes.force_displacement[(j, m)] = 0.0;
        }
    }
    let q = generalized_forces(&mesh, &modes, &cond(0.0, k, 2.0), Method::QUARTIC).unwrap();
    let c = 2.0;
    // Q₀ⱼ = −(strip lift)/q, Q₁ⱼ = −Σ A Δc_p (x − x_mid) = nose-up moment / q.
    // c_l = L/(ρV²b) = L/(q c) per unit span; c_m = M/(2ρV²b²) = M/(q c²) per unit span.
    let mut out = [[C::new(0.0, 0.0); 2]; 2];
    for j in 0..2 {
        out[0][j] = -q[(0, j)] / (c * root_width);
        out[1][j] = q[(1, j)] / (c * c * root_width);
    }
    out
}

/// A high-aspect-ratio wing's mid-span section tends to Theodorsen's lift and moment: at
/// aspect ratio 20, for plunge and pitch at k = 0.2, 0.5, 1, the worst relative difference
/// falls with the chordwise box count at first order (the doublet lattice's lumped loading)
/// towards the lifting-line loss of about 1 % left at this aspect ratio.
#[test]
fn mid_span_section_of_long_wing_tends_to_theodorsen() {
    let worst = |nc: usize| {
        let mut w: f64 = 0.0;
        for &k in &[0.2, 0.5, 1.0] {
            let dlm = mid_span_section_with(20.0, k, nc, 1.0);
            let th = theodorsen_section(k);
            for r in 0..2 {
                for j in 0..2 {
                    w = w.max((dlm[r][j] - th[r][j]).norm() / th[r][j].norm());
                }
            }
        }
        w
    };
    let (w4, w8, w16) = (worst(4), worst(8), worst(16));
    eprintln!("worst relative difference to Theodorsen, nc 4/8/16: {w4:.4} {w8:.4} {w16:.4}");
    assert!(w8 < w4 && w16 < w8, "{w4} {w8} {w16}");
    assert!(w8 / w16 > 1.6, "not first order: {w8} / {w16}");
    assert!(w16 < 0.04, "nc 16: {w16}");
}

/// Total complex lift of a wing in uniform unit normalwash at M = 0.5, k = 1: refining the
/// lattice 4×4 → 8×8 → 16×16 → 32×32 the changes shrink by a factor of at least two each time
/// (convergence with box count; docs/theory/dlm.md has the table and the extrapolated limit).
#[test]
fn total_lift_converges_with_box_count() {
    let lift = |n: usize| {
        let s = Surface::trapezoid("w", [0.0; 3], 1.0, 1.5, 0.5, 25.0, 0.0, n, n);
        let mesh = Mesh::new(&[s], &[], Symmetry::Symmetric).unwrap();
        let w = vec![C::new(1.0, 0.0); mesh.len()];
        let cp = pressure(&mesh, &cond(0.5, 1.0, 1.0), Method::QUARTIC, &w).unwrap();
        mesh.panels
            .iter()
            .zip(&cp)
            .map(|(p, d)| d * p.area)
            .sum::<C>()
    };
    let l: Vec<C> = [4, 8, 16, 32].iter().map(|&n| lift(n)).collect();
    let d: Vec<f64> = l.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let order = (d[1] / d[2]).log2();
    let limit = l[3] + (l[3] - l[2]) / (2f64.powf(order) - 1.0);
    eprintln!("lift 4, 8, 16, 32: {l:?}; changes {d:?}; order {order:.2}; limit {limit}");
    assert!(d[1] < 0.5 * d[0] && d[2] < 0.5 * d[1], "changes {d:?}");
    assert!(d[2] / l[3].norm() < 0.005, "{d:?}");
}

/// The symmetry plane reproduces the full model: a half wing with a symmetric (antisymmetric)
/// image gives the Δc_p of the whole wing under symmetric (antisymmetric) normalwash,
/// including dihedral (so the image's normals and the nonplanar kernel are exercised).
#[test]
fn symmetry_plane_equals_the_full_model() {
    let right = Surface::trapezoid("r", [0.0, 0.0, 0.0], 1.0, 2.0, 0.6, 20.0, 8.0, 4, 5);
    let mut left = right.clone();
    // The left half runs left to right: root at its tip end.
    left.root_leading_edge = [
        right.tip_leading_edge[0],
        -right.tip_leading_edge[1],
        right.tip_leading_edge[2],
    ];
    left.root_chord = right.tip_chord;
    left.tip_leading_edge = right.root_leading_edge;
    left.tip_chord = right.root_chord;
    let full = Mesh::new(&[right.clone(), left], &[], Symmetry::None).unwrap();
    let n = 20;
    for (sym, sign) in [(Symmetry::Symmetric, 1.0), (Symmetry::Antisymmetric, -1.0)] {
        let half = Mesh::new(std::slice::from_ref(&right), &[], sym).unwrap();
        let c = cond(0.7, 0.8, 1.0);
        let w_half: Vec<C> = (0..n).map(|j| C::new(1.0 + 0.1 * j as f64, 0.3)).collect();
        // Left box (strip j from the tip, chordwise i) mirrors right box (strip 4 − j, i).
        let mut w_full = w_half.clone();
        for j in 0..5 {
            for i in 0..4 {
                w_full.push(w_half[(4 - j) * 4 + i] * sign);
            }
        }
        let cp_half = pressure(&half, &c, Method::QUARTIC, &w_half).unwrap();
        let cp_full = pressure(&full, &c, Method::QUARTIC, &w_full).unwrap();
        for j in 0..n {
            let d = (cp_half[j] - cp_full[j]).norm() / cp_full[j].norm();
            assert!(
                d < 1e-10,
                "{sym:?} box {j}: {} vs {}",
                cp_half[j],
                cp_full[j]
            );
        }
    }
}

/// Parallel assembly gives the same bits as serial assembly.
#[test]
fn parallel_assembly_is_identical_to_serial() {
    let s = Surface::trapezoid("w", [0.0; 3], 1.0, 2.0, 0.5, 30.0, 5.0, 6, 8);
    let t = Surface::trapezoid("t", [3.0, 0.0, 0.4], 0.6, 1.0, 0.4, 35.0, 0.0, 4, 4);
    let mesh = Mesh::new(&[s, t], &[], Symmetry::Symmetric).unwrap();
    let c = cond(0.8, 1.3, 1.0);
    let a = normalwash_matrix(&mesh, &c, Method::QUARTIC, Assembly::Serial).unwrap();
    let b = normalwash_matrix(&mesh, &c, Method::QUARTIC, Assembly::Parallel).unwrap();
    for j in 0..mesh.len() {
        for i in 0..mesh.len() {
            assert_eq!(a[(i, j)].re.to_bits(), b[(i, j)].re.to_bits());
            assert_eq!(a[(i, j)].im.to_bits(), b[(i, j)].im.to_bits());
        }
    }
}

/// A control surface's hinge-rotation mode is the local angle of attack of its boxes: its
/// steady generalised hinge moment on itself is negative (trailing edge down loads the flap
/// upward, nose-up about a hinge ahead of it … i.e. against the rotation) and its lift is
/// upward.
#[test]
fn control_surface_mode_loads_its_boxes() {
    let mut s = rect(1.0, 2.0, 5, 8);
    s.chordwise = Division::Fractions(vec![0.0, 0.2, 0.4, 0.6, 0.75, 1.0]);
    let flap = ControlSurface {
        name: "aileron".into(),
        surface: 0,
        span_start: 0.5,
        span_end: 1.0,
        hinge_inner: 0.75,
        hinge_outer: 0.75,
    };
    let mesh = Mesh::new(&[s], &[flap], Symmetry::None).unwrap();
    assert_eq!(mesh.controls[0].panels.len(), 4);
    let modes = dlm::control_modes(&mesh);
    for &j in &mesh.controls[0].panels {
        assert!((modes.slope[(j, 0)] - 1.0).abs() < 1e-12);
    }
    let q = generalized_forces(&mesh, &modes, &cond(0.0, 0.0, 1.0), Method::QUARTIC).unwrap();
    assert!(q[(0, 0)].re < 0.0, "hinge moment {}", q[(0, 0)]);
}

#[test]
fn bad_input_is_a_typed_error_naming_the_field() {
    let mesh = Mesh::new(&[rect(1.0, 1.0, 2, 2)], &[], Symmetry::None).unwrap();
    let field = |e: DlmError| match e {
        DlmError::OutOfRange { field, .. }
        | DlmError::NotFinite { field }
        | DlmError::ZeroArea { field, .. }
        | DlmError::EmptyControlSurface { field }
        | DlmError::BadShape { field, .. }
        | DlmError::Intersecting { field, .. } => field,
        DlmError::Singular { what } => what.into(),
    };
    // Every message names its field.
    let e = aic(&mesh, &cond(1.0, 0.5, 1.0), Method::QUARTIC).unwrap_err();
    assert!(e.to_string().starts_with("mach = 1 is out of range"), "{e}");
    let e = aic(&mesh, &cond(-0.1, 0.5, 1.0), Method::QUARTIC).unwrap_err();
    assert_eq!(field(e), "mach");
    let e = aic(&mesh, &cond(0.5, 0.5, 0.0), Method::QUARTIC).unwrap_err();
    assert_eq!(field(e), "reference_chord");
    let e = aic(&mesh, &cond(1.0, 0.5, 1.0), Method::QUARTIC).unwrap_err();
    assert_eq!(field(e.clone()), "mach", "{e}");
    let e = aic(&mesh, &cond(0.5, -0.1, 1.0), Method::QUARTIC).unwrap_err();
    assert_eq!(field(e), "reduced_frequency");
    let e = aic(&mesh, &cond(0.5, f64::NAN, 1.0), Method::QUARTIC).unwrap_err();
    assert_eq!(field(e), "reduced_frequency");
    let mut s = rect(1.0, 1.0, 2, 2);
    s.tip_chord = 0.0;
    let e = Mesh::new(&[s], &[], Symmetry::None).unwrap_err();
    assert_eq!(field(e), "surfaces[0].tip_chord");
    let mut s = rect(1.0, 1.0, 2, 2);
    s.tip_leading_edge = [0.5, 0.0, 0.0];
    let e = Mesh::new(&[s], &[], Symmetry::None).unwrap_err();
    assert!(matches!(e, DlmError::ZeroArea { .. }), "{e}");
    assert_eq!(field(e), "surfaces[0]");
    let flap = |h: f64, start: f64| ControlSurface {
        name: "f".into(),
        surface: 0,
        span_start: start,
        span_end: 1.0,
        hinge_inner: h,
        hinge_outer: h,
    };
    let e = Mesh::new(&[rect(1.0, 1.0, 4, 4)], &[flap(1.2, 0.0)], Symmetry::None).unwrap_err();
    assert_eq!(field(e), "control_surfaces[0].hinge_inner");
    let e = Mesh::new(&[rect(1.0, 1.0, 4, 4)], &[flap(0.7, -0.5)], Symmetry::None).unwrap_err();
    assert_eq!(field(e), "control_surfaces[0].span_start");
    // Behind the last box centre (7/8 of the chord): no box.
    let e = Mesh::new(&[rect(1.0, 1.0, 4, 4)], &[flap(0.9, 0.0)], Symmetry::None).unwrap_err();
    assert!(matches!(e, DlmError::EmptyControlSurface { .. }), "{e}");
    let zero = [
        [0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0],
    ];
    let e = Mesh::from_corners(&[zero], Symmetry::None).unwrap_err();
    assert_eq!(field(e), "corners[0]");
    let e = Mesh::new(
        &[Surface {
            spanwise: Division::Fractions(vec![0.0, 0.6, 0.5, 1.0]),
            ..rect(1.0, 1.0, 2, 2)
        }],
        &[],
        Symmetry::None,
    )
    .unwrap_err();
    assert_eq!(field(e), "surfaces[0].spanwise");
}

/// Lifting surfaces may meet along an edge but not cross or overlap: each case is one
/// `DlmError::Intersecting` naming the surface (or box) and what it meets; edges shared at a
/// kink, a fin standing on a wing and a tail on a fin's tip are accepted.
#[test]
fn crossing_or_overlapping_surfaces_are_a_typed_error_naming_both() {
    let wing = rect(1.0, 2.0, 4, 4);
    let meet = |surfaces: &[Surface], sym: Symmetry| match Mesh::new(surfaces, &[], sym) {
        Err(DlmError::Intersecting { field, other, how }) => Some((field, other, how)),
        Err(e) => panic!("another error: {e}"),
        Ok(_) => None,
    };
    let fin =
        |le: [f64; 3], span: f64| Surface::trapezoid("fin", le, 0.5, span, 0.5, 0.0, 90.0, 2, 2);
    // A fin through the wing (z from -0.5 to 0.5 at y = 1): crossing.
    let through = fin([0.2, 1.0, -0.5], 1.0);
    let (f, o, how) = meet(&[wing.clone(), through.clone()], Symmetry::None).unwrap();
    assert_eq!(
        (f.as_str(), o.as_str(), how),
        ("surfaces[1]", "surfaces[0]", "crosses")
    );
    let e = Mesh::new(&[wing.clone(), through], &[], Symmetry::None).unwrap_err();
    assert!(
        e.to_string().starts_with("surfaces[1] crosses surfaces[0]"),
        "{e}"
    );
    // A second wing in the same plane over part of the first: overlapping.
    let mut over = rect(1.0, 2.0, 4, 4);
    over.root_leading_edge = [0.5, 1.0, 0.0];
    over.tip_leading_edge = [0.5, 3.0, 0.0];
    let (f, o, how) = meet(&[wing.clone(), over], Symmetry::None).unwrap();
    assert_eq!(
        (f.as_str(), o.as_str(), how),
        ("surfaces[1]", "surfaces[0]", "overlaps")
    );
    // A wing reaching across the symmetry plane overlaps its own image.
    let mut across = wing.clone();
    across.root_leading_edge = [0.0, -1.0, 0.0];
    let (f, o, how) = meet(&[across], Symmetry::Symmetric).unwrap();
    assert_eq!(f, "surfaces[0]");
    assert!(o.starts_with("the mirror image of surfaces[0]"), "{o}");
    assert_eq!(how, "overlaps");
    // A fin in the symmetry plane coincides with its image.
    let (f, _, how) = meet(
        &[wing.clone(), fin([0.2, 0.0, 0.0], 1.0)],
        Symmetry::Antisymmetric,
    )
    .unwrap();
    assert_eq!((f.as_str(), how), ("surfaces[1]", "overlaps"));
    // Touching only: an outer panel with dihedral from the wing's tip chord, a fin standing on
    // the wing, a tail on the fin's tip; the half wing's root on the symmetry plane.
    let outer = Surface::trapezoid("outer", [0.0, 2.0, 0.0], 1.0, 1.0, 0.6, 10.0, 20.0, 3, 3);
    let on_top = fin([0.2, 1.0, 0.0], 0.8);
    let mut tail = rect(0.5, 0.6, 2, 2);
    tail.root_leading_edge = [0.2, 1.0, 0.8];
    tail.tip_leading_edge = [0.2, 1.6, 0.8];
    assert_eq!(
        meet(&[wing.clone(), outer, on_top, tail], Symmetry::Symmetric),
        None
    );
    // Boxes given by corners: the same checks, named by box.
    let boxes = [
        [
            [0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
        ],
        [
            [0.0, 1.0, 0.0],
            [0.0, 2.0, 0.0],
            [1.0, 2.0, 0.0],
            [1.0, 1.0, 0.0],
        ],
        [
            [0.5, 1.5, 0.0],
            [0.5, 2.5, 0.0],
            [1.5, 2.5, 0.0],
            [1.5, 1.5, 0.0],
        ],
    ];
    assert!(Mesh::from_corners(&boxes[..2], Symmetry::None).is_ok());
    match Mesh::from_corners(&boxes, Symmetry::None) {
        Err(DlmError::Intersecting { field, other, how }) => {
            assert_eq!(
                (field.as_str(), other.as_str(), how),
                ("corners[2]", "corners[1]", "overlaps")
            )
        }
        other => panic!("{other:?}"),
    }
}

/// Prandtl's lifting line for a flat rectangular wing (Glauert's method, as in Anderson,
/// *Fundamentals of Aerodynamics*, §5.3.2, and Katz & Plotkin §8.1): Γ(θ) = 2bV Σ Aₙ sin nθ
/// over odd n (symmetric loading), collocated at N stations θᵢ = iπ/(2N) of the half span,
/// section lift slope 2π; C_L/α = πA·A₁/α.
fn lifting_line_slope(ar: f64) -> f64 {
    let n = 40;
    let mu = 2.0 * std::f64::consts::PI / (4.0 * ar); // a₀ c/(4b), c = 1, b = A
    let m = faer::Mat::<f64>::from_fn(n, n, |i, j| {
        let th = (i + 1) as f64 * std::f64::consts::FRAC_PI_2 / n as f64;
        let k = (2 * j + 1) as f64;
        (k * th).sin() * (th.sin() + k * mu)
    });
    let rhs = faer::Mat::<f64>::from_fn(n, 1, |i, _| {
        let th = (i + 1) as f64 * std::f64::consts::FRAC_PI_2 / n as f64;
        mu * th.sin()
    });
    use faer::linalg::solvers::Solve;
    let a = m.partial_piv_lu().solve(&rhs);
    std::f64::consts::PI * ar * a[(0, 0)]
}

/// The vortex-lattice lift slope of a flat rectangular half wing with nc chordwise boxes and
/// ns tip-clustered strips.
fn rect_slope(ar: f64, nc: usize, ns: usize) -> f64 {
    let mut s = rect(1.0, ar / 2.0, nc, ns);
    s.spanwise = Division::Fractions(tip_clustered(ns));
    let mesh = Mesh::new(&[s], &[], Symmetry::Symmetric).unwrap();
    lift_slope(&mesh, &cond(0.0, 0.0, 1.0), Method::QUARTIC)
}

/// Lift-curve slopes of flat rectangular wings of aspect ratio 1–20 against a converged
/// lifting-surface reference: the vortex lattice refined 4 × 8 → 8 × 16 → 16 × 32 → 32 × 64
/// (chordwise × tip-clustered strips) converges monotonically at first order (the side
/// edges' square-root loading), and its Richardson limit from the three finest lattices is
/// the reference (AR 1: 1.460, AR 2: 2.474). The limit obeys the theories that bound it: it
/// lies below slender-wing theory's πA/2 and below Prandtl's lifting line (computed here),
/// which a rectangular wing's tips (a region of about a chord, where the flow is not
/// two-dimensional) make an overestimate by O(1/A): 29 % at AR 1 falling to 2 % at AR 20. The
/// production lattice 8 × 16 is within 4 % of the limit (3.5 % at AR 1, 1 % at AR 20).
#[test]
fn rectangular_wing_lift_slopes_converge_to_a_lifting_surface_limit() {
    let mut rows = Vec::new();
    for &ar in &[1.0f64, 2.0, 4.0, 8.0, 20.0] {
        let a: Vec<f64> = [(4, 8), (8, 16), (16, 32), (32, 64)]
            .iter()
            .map(|&(nc, ns)| rect_slope(ar, nc, ns))
            .collect();
        let d: Vec<f64> = a.windows(2).map(|w| w[1] - w[0]).collect();
        let order = (d[1] / d[2]).log2();
        let limit = a[3] + d[2] / (2f64.powf(order) - 1.0);
        let ll = lifting_line_slope(ar);
        rows.push((ar, a.clone(), order, limit, ll));
    }
    for (ar, a, order, limit, ll) in &rows {
        eprintln!(
            "AR {ar}: {:.4} {:.4} {:.4} {:.4}, order {order:.2}, limit {limit:.4}, lifting line {ll:.4}",
            a[0], a[1], a[2], a[3]
        );
    }
    for &(ar, ref a, _, limit, ll) in &rows {
        let d: Vec<f64> = a.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(
            d.windows(2)
                .all(|w| w[1].abs() < w[0].abs() && w[1] * w[0] > 0.0),
            "AR {ar}: not monotone {a:?}"
        );
        let order = (d[1] / d[2]).log2();
        assert!((0.7..1.3).contains(&order), "AR {ar}: order {order}");
        assert!(
            (a[1] - limit).abs() / limit < 0.04,
            "AR {ar}: 8 x 16 {} vs {limit}",
            a[1]
        );
        let slender = std::f64::consts::PI * ar / 2.0;
        assert!(
            limit < slender.min(ll),
            "AR {ar}: {limit} vs {slender}, {ll}"
        );
    }
    // The gap to the lifting line closes as the aspect ratio grows, to 2 % at AR 20.
    let gap: Vec<f64> = rows.iter().map(|r| (r.4 - r.3) / r.4).collect();
    assert!(gap.windows(2).all(|w| w[1] < w[0]), "{gap:?}");
    assert!(gap[4] < 0.03, "{gap:?}");
}
