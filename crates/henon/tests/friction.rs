//! Hysteretic switching logic with a linear stick surface (thesis §3.1.2, Fig. 5: freeplay and
//! Coulomb friction; the independent variable becomes the velocity at `u̇ = 0`): a mass on a
//! spring with Coulomb friction `μ`, driven by a second oscillator `y` through `F y`.
//! The friction-free force is `T = −ω² x + F y`, linear in the state, so the stick phase ends on
//! the linear surfaces `T = ±μ`. Regions: 0 forward slip, 1 backward slip, 2 stick.

use faer::Mat;
use henon::{
    ButcherTableau, EventKind, ExactAffine, Integrator, PiecewiseAffine, PiecewiseRhs, RkHenon,
    Settings, Side, StopReason, Surface, Switching,
};

struct Friction {
    w2: f64,
    mu: f64,
    force: f64,
    surfaces: Vec<Surface>,
    a: Vec<Mat<f64>>,
    b: Vec<Vec<f64>>,
}

impl Friction {
    /// State `[x, v, y, z]`, drive `ÿ = −Ω² y`.
    fn new(w2: f64, mu: f64, force: f64, drive_w2: f64) -> Self {
        let a = |stick: bool| {
            Mat::from_fn(4, 4, |i, j| match (i, j) {
                (0, 1) if !stick => 1.0,
                (1, 0) if !stick => -w2,
                (1, 2) if !stick => force,
                (2, 3) => 1.0,
                (3, 2) => -drive_w2,
                _ => 0.0,
            })
        };
        let t_normal = vec![-w2, 0.0, force, 0.0];
        Self {
            w2,
            mu,
            force,
            surfaces: vec![
                Surface::coordinate(1, 0.0).unwrap(),
                Surface::linear(t_normal.clone(), mu).unwrap(),
                Surface::linear(t_normal, -mu).unwrap(),
            ],
            a: vec![a(false), a(false), a(true)],
            b: vec![
                vec![0.0, -mu, 0.0, 0.0],
                vec![0.0, mu, 0.0, 0.0],
                vec![0.0; 4],
            ],
        }
    }

    fn torque(&self, x: &[f64]) -> f64 {
        -self.w2 * x[0] + self.force * x[2]
    }
}

impl Switching for Friction {
    fn n_states(&self) -> usize {
        4
    }
    fn n_regions(&self) -> usize {
        3
    }
    fn surfaces(&self) -> &[Surface] {
        &self.surfaces
    }
    fn is_active(&self, region: usize, surface: usize) -> bool {
        // Slip watches u̇ = 0; stick watches T = ±μ.
        (region == 2) == (surface != 0)
    }
    fn initial_region(&self, _t: f64, x: &[f64], _sides: &[Side]) -> usize {
        let t = self.torque(x);
        match x[1] {
            v if v > 0.0 => 0,
            v if v < 0.0 => 1,
            _ if t > self.mu => 0,
            _ if t < -self.mu => 1,
            _ => 2,
        }
    }
    fn transition(
        &self,
        region: usize,
        crossed: usize,
        sides: &[Side],
        _t: f64,
        x: &[f64],
    ) -> usize {
        let t = self.torque(x);
        match (region, crossed) {
            // Motion reverses at u̇ = 0: stick if the spring cannot overcome friction.
            (0, 0) if t < -self.mu => 1,
            (1, 0) if t > self.mu => 0,
            (0 | 1, 0) => 2,
            (2, 1) if sides[1] == Side::Above => 0,
            (2, 2) if sides[2] == Side::Below => 1,
            (r, _) => r,
        }
    }
    fn entry_side(&self, region: usize, surface: usize, _t: f64, _x: &[f64]) -> Option<Side> {
        // Leaving stick at u̇ = 0 with ü = 0: the slip direction fixes the side of u̇ = 0.
        match (region, surface) {
            (0, 0) => Some(Side::Above),
            (1, 0) => Some(Side::Below),
            _ => None,
        }
    }
}

impl PiecewiseRhs for Friction {
    fn rhs(&self, region: usize, _t: f64, x: &[f64], dxdt: &mut [f64]) {
        let a = &self.a[region];
        for (i, d) in dxdt.iter_mut().enumerate() {
            *d = self.b[region][i] + (0..4).map(|j| a[(i, j)] * x[j]).sum::<f64>();
        }
    }
}

impl PiecewiseAffine for Friction {
    fn matrix(&self, region: usize) -> faer::MatRef<'_, f64> {
        self.a[region].as_ref()
    }
    fn offset(&self, region: usize) -> &[f64] {
        &self.b[region]
    }
}

#[test]
fn coulomb_free_decay_sticks_where_the_analytic_solution_does() {
    // ω = 1, μ = 0.1 (x_c = μ/ω² = 0.1), released at rest from x = 1.03: each half-period π
    // loses 2 x_c of amplitude, 1.03 → −0.83 → 0.63 → −0.43 → 0.23 → −0.03, then sticks.
    let sys = Friction::new(1.0, 0.1, 0.0, 1.0);
    let x0 = [1.03, 0.0, 0.0, 0.0];
    let settings = |dt| Settings::new(dt, 30.0).unwrap();
    let rk = RkHenon::new(&sys, ButcherTableau::rk4())
        .integrate(0.0, &x0, &settings(0.01), &[])
        .unwrap();
    let ex = ExactAffine::new(&sys)
        .unwrap()
        .integrate(0.0, &x0, &settings(0.1), &[])
        .unwrap();
    let amplitudes = [-0.83, 0.63, -0.43, 0.23, -0.03];
    for (out, tol) in [(&rk, 1e-7), (&ex, 1e-12)] {
        assert_eq!(out.stop, StopReason::EndTime);
        assert_eq!(out.events.len(), 5, "{:?}", out.events);
        for (k, (e, a)) in out.events.iter().zip(amplitudes).enumerate() {
            assert!(
                (e.t - (k + 1) as f64 * std::f64::consts::PI).abs() < tol,
                "{}",
                e.t
            );
            assert!((e.x[0] - a).abs() < tol, "{} vs {a}", e.x[0]);
        }
        assert_eq!(out.region, 2);
        assert!((out.x[0] + 0.03).abs() < tol && out.x[1] == 0.0);
    }
}

#[test]
fn driven_stick_slip_agrees_between_rk4_henon_and_exact_and_leaves_stick_on_t_equal_mu() {
    let sys = Friction::new(1.0, 0.3, 0.5, 0.09);
    let x0 = [0.0, 0.0, 1.0, 0.0];
    let t_end = 60.0;
    let rk = RkHenon::new(&sys, ButcherTableau::rk4())
        .integrate(
            0.0,
            &x0,
            &Settings::new(1e-3, t_end).unwrap().with_sampling(1),
            &[],
        )
        .unwrap();
    let ex = ExactAffine::new(&sys)
        .unwrap()
        .integrate(0.0, &x0, &Settings::new(1e-2, t_end).unwrap(), &[])
        .unwrap();
    assert_eq!(rk.stop, StopReason::EndTime);
    assert_eq!(ex.stop, StopReason::EndTime);
    assert_eq!(rk.events.len(), ex.events.len());
    let (mut exits_forward, mut exits_backward) = (0, 0);
    for (r, e) in rk.events.iter().zip(&ex.events) {
        assert_eq!(r.kind, e.kind);
        assert!((r.t - e.t).abs() < 1e-6, "{} vs {}", r.t, e.t);
        if let EventKind::Switch {
            from: 2,
            to,
            surface,
            ..
        } = e.kind
        {
            // Stick ends exactly on T = ±μ (the linear surface), for both integrators.
            let target = if surface == 1 { 0.3 } else { -0.3 };
            assert!((sys.torque(&e.x) - target).abs() < 1e-12);
            assert!((sys.torque(&r.x) - target).abs() < 1e-12);
            if to == 0 {
                exits_forward += 1;
            } else {
                exits_backward += 1;
            }
        }
    }
    assert!(
        exits_forward >= 3 && exits_backward >= 3,
        "{exits_forward} {exits_backward}"
    );
    // While sticking the velocity is exactly zero.
    assert!(rk
        .samples
        .iter()
        .filter(|s| s.region == 2)
        .all(|s| s.x[1] == 0.0));
}
