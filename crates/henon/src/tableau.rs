//! Explicit Runge–Kutta methods from a Butcher tableau (thesis §3.1, Eq. 12; App. B, Eq. 38–39).
//!
//! One marching formula serves both the regular step in time and the Hénon step in the
//! transformed independent variable (App. B, "Particularities of the iteration in time vs
//! Hénon's iteration"): only the right-hand side `g(v, y)` and the step `s_v` change.

use crate::error::HenonError;

/// Tolerance on the order conditions checked by [`ButcherTableau::new`]: tableaux are usually
/// rational numbers rounded to `f64`, so residuals are a few ulps; `1e-12` leaves room for
/// coefficients typed with 13–14 significant digits.
pub const ORDER_CONDITION_TOL: f64 = 1e-12;

/// An explicit Runge–Kutta method `y_{i+1} = y_i + s_v Σ_j b_j k_j` (Eq. 12) with stages
/// `k_i = g(v_i + c_i s_v, y_i + s_v Σ_{j<i} a_ij k_j)`.
///
/// Built validated: `a` is square and strictly lower triangular (explicit), `b` and `c` have one
/// entry per stage, `c_i = Σ_j a_ij`, and the order conditions up to the declared order (checked
/// up to order 5, the 17 rooted trees) hold to [`ORDER_CONDITION_TOL`].
#[derive(Debug, Clone, PartialEq)]
pub struct ButcherTableau {
    a: Vec<Vec<f64>>,
    b: Vec<f64>,
    c: Vec<f64>,
    order: usize,
}

/// One order condition `b·Φ(A, c) = 1/γ`, tagged with its order.
struct Condition {
    order: usize,
    name: &'static str,
    lhs: f64,
    rhs: f64,
}

impl ButcherTableau {
    /// Validates and builds a tableau with `s` stages (`a` is `s × s`, `b` and `c` have `s`
    /// entries) of declared `order ≥ 1`.
    pub fn new(
        a: Vec<Vec<f64>>,
        b: Vec<f64>,
        c: Vec<f64>,
        order: usize,
    ) -> Result<Self, HenonError> {
        let s = b.len();
        if s == 0 {
            return Err(HenonError::IndexOutOfRange {
                field: "b.len() (number of stages)",
                value: 0,
                allowed: ">= 1".into(),
            });
        }
        if a.len() != s {
            return Err(HenonError::DimensionMismatch {
                field: "a (rows)",
                expected: s,
                found: a.len(),
            });
        }
        for row in &a {
            if row.len() != s {
                return Err(HenonError::DimensionMismatch {
                    field: "a (columns)",
                    expected: s,
                    found: row.len(),
                });
            }
        }
        if c.len() != s {
            return Err(HenonError::DimensionMismatch {
                field: "c",
                expected: s,
                found: c.len(),
            });
        }
        if order == 0 {
            return Err(HenonError::IndexOutOfRange {
                field: "order",
                value: 0,
                allowed: ">= 1".into(),
            });
        }
        let flat: Vec<f64> = a.iter().flatten().copied().collect();
        crate::error::check_finite("a", &flat)?;
        crate::error::check_finite("b", &b)?;
        crate::error::check_finite("c", &c)?;
        for (i, row) in a.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                if j >= i && v != 0.0 {
                    return Err(HenonError::NotExplicit {
                        row: i,
                        col: j,
                        value: v,
                    });
                }
            }
            // The nodes must be the row sums, otherwise the method has a lower order on
            // non-autonomous problems than on autonomous ones, and the Hénon step (where `t`
            // becomes a dependent variable) would not have the order of the time step.
            let row_sum: f64 = row.iter().sum();
            if (row_sum - c[i]).abs() > ORDER_CONDITION_TOL * (1.0 + c[i].abs()) {
                return Err(HenonError::RowSum {
                    row: i,
                    c: c[i],
                    row_sum,
                });
            }
        }
        let t = Self { a, b, c, order };
        for cond in t.conditions() {
            if cond.order <= order {
                let residual = cond.lhs - cond.rhs;
                if residual.abs() > ORDER_CONDITION_TOL {
                    return Err(HenonError::OrderCondition {
                        order,
                        condition: cond.name,
                        residual,
                    });
                }
            }
        }
        Ok(t)
    }

    /// Eq. (38): the classical fourth-order Runge–Kutta method.
    pub fn rk4() -> Self {
        Self {
            a: vec![
                vec![0.0, 0.0, 0.0, 0.0],
                vec![0.5, 0.0, 0.0, 0.0],
                vec![0.0, 0.5, 0.0, 0.0],
                vec![0.0, 0.0, 1.0, 0.0],
            ],
            b: vec![1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
            c: vec![0.0, 0.5, 0.5, 1.0],
            order: 4,
        }
    }

    /// Eq. (39): the six-stage fifth-order method of the thesis (Gerald & Wheatley 1994), i.e.
    /// the fifth-order weights of the Runge–Kutta–Fehlberg pair.
    pub fn rk5() -> Self {
        Self {
            a: vec![
                vec![0.0; 6],
                vec![1.0 / 4.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                vec![3.0 / 32.0, 9.0 / 32.0, 0.0, 0.0, 0.0, 0.0],
                vec![
                    1932.0 / 2197.0,
                    -7200.0 / 2197.0,
                    7296.0 / 2197.0,
                    0.0,
                    0.0,
                    0.0,
                ],
                vec![
                    439.0 / 216.0,
                    -8.0,
                    3680.0 / 513.0,
                    -845.0 / 4104.0,
                    0.0,
                    0.0,
                ],
                vec![
                    -8.0 / 27.0,
                    2.0,
                    -3544.0 / 2565.0,
                    1859.0 / 4104.0,
                    -11.0 / 40.0,
                    0.0,
                ],
            ],
            b: vec![
                16.0 / 135.0,
                0.0,
                6656.0 / 12825.0,
                28561.0 / 56430.0,
                -9.0 / 50.0,
                2.0 / 55.0,
            ],
            c: vec![0.0, 1.0 / 4.0, 3.0 / 8.0, 12.0 / 13.0, 1.0, 1.0 / 2.0],
            order: 5,
        }
    }

    /// Coupling coefficients `a_ij` (rows = stages).
    pub fn a(&self) -> &[Vec<f64>] {
        &self.a
    }

    /// Weights `b_j` of Eq. (12)'s `F = Σ_j b_j k_j`.
    pub fn b(&self) -> &[f64] {
        &self.b
    }

    /// Nodes `c_i`.
    pub fn c(&self) -> &[f64] {
        &self.c
    }

    /// Declared (and, up to 5, verified) order.
    pub fn order(&self) -> usize {
        self.order
    }

    /// Number of stages `s`.
    pub fn stages(&self) -> usize {
        self.b.len()
    }

    /// Residuals `b·Φ(A, c) − 1/γ` of the order conditions of orders `1..=max_order`
    /// (`max_order` capped at 5), as `(order, condition, residual)`.
    pub fn order_residuals(&self, max_order: usize) -> Vec<(usize, &'static str, f64)> {
        self.conditions()
            .into_iter()
            .filter(|c| c.order <= max_order)
            .map(|c| (c.order, c.name, c.lhs - c.rhs))
            .collect()
    }

    /// Highest order `p ≤ 5` whose conditions all hold to `tol`.
    pub fn verified_order(&self, tol: f64) -> usize {
        let conds = self.conditions();
        (1..=5)
            .take_while(|&p| {
                conds
                    .iter()
                    .filter(|c| c.order == p)
                    .all(|c| (c.lhs - c.rhs).abs() <= tol)
            })
            .last()
            .unwrap_or(0)
    }

    /// The 17 rooted-tree conditions of orders 1–5 (Butcher), written with the nodes `c`.
    fn conditions(&self) -> Vec<Condition> {
        let s = self.stages();
        let a = &self.a;
        let av = |v: &[f64]| -> Vec<f64> {
            (0..s)
                .map(|i| (0..s).map(|j| a[i][j] * v[j]).sum())
                .collect()
        };
        let had =
            |u: &[f64], v: &[f64]| -> Vec<f64> { u.iter().zip(v).map(|(x, y)| x * y).collect() };
        let dot = |v: &[f64]| -> f64 { self.b.iter().zip(v).map(|(x, y)| x * y).sum() };
        let one = vec![1.0; s];
        let c = self.c.clone();
        let c2 = had(&c, &c);
        let c3 = had(&c2, &c);
        let c4 = had(&c3, &c);
        let ac = av(&c);
        let ac2 = av(&c2);
        let ac3 = av(&c3);
        let aac = av(&ac);
        let aac2 = av(&ac2);
        let aaac = av(&aac);
        let c_ac = had(&c, &ac);
        let a_c_ac = av(&c_ac);
        let cond = |order, name, lhs, rhs| Condition {
            order,
            name,
            lhs,
            rhs,
        };
        vec![
            cond(1, "b·1 = 1", dot(&one), 1.0),
            cond(2, "b·c = 1/2", dot(&c), 0.5),
            cond(3, "b·c² = 1/3", dot(&c2), 1.0 / 3.0),
            cond(3, "b·(A c) = 1/6", dot(&ac), 1.0 / 6.0),
            cond(4, "b·c³ = 1/4", dot(&c3), 0.25),
            cond(4, "b·(c∘A c) = 1/8", dot(&c_ac), 0.125),
            cond(4, "b·(A c²) = 1/12", dot(&ac2), 1.0 / 12.0),
            cond(4, "b·(A A c) = 1/24", dot(&aac), 1.0 / 24.0),
            cond(5, "b·c⁴ = 1/5", dot(&c4), 0.2),
            cond(5, "b·(c²∘A c) = 1/10", dot(&had(&c2, &ac)), 0.1),
            cond(5, "b·(c∘A c²) = 1/15", dot(&had(&c, &ac2)), 1.0 / 15.0),
            cond(5, "b·(c∘A A c) = 1/30", dot(&had(&c, &aac)), 1.0 / 30.0),
            cond(5, "b·((A c)²) = 1/20", dot(&had(&ac, &ac)), 0.05),
            cond(5, "b·(A c³) = 1/20", dot(&ac3), 0.05),
            cond(5, "b·(A (c∘A c)) = 1/40", dot(&a_c_ac), 1.0 / 40.0),
            cond(5, "b·(A A c²) = 1/60", dot(&aac2), 1.0 / 60.0),
            cond(5, "b·(A A A c) = 1/120", dot(&aaac), 1.0 / 120.0),
        ]
    }

    /// Eq. (12): one explicit step `out = y + s_v Σ_j b_j k_j` of `dy/dv = g(v, y)`.
    ///
    /// `k1`, when given, is `g(v, y)` already known by the caller (saves one evaluation per
    /// step, since the integrator needs the rate at every step end anyway). `work` is resized if
    /// needed, so any `RkWork` may be passed.
    pub fn step<G>(
        &self,
        mut g: G,
        v: f64,
        y: &[f64],
        s_v: f64,
        k1: Option<&[f64]>,
        work: &mut RkWork,
        out: &mut [f64],
    ) where
        G: FnMut(f64, &[f64], &mut [f64]),
    {
        let n = y.len();
        let s = self.stages();
        work.ensure(s, n);
        let RkWork { k, stage } = work;
        for i in 0..s {
            let (done, rest) = k.split_at_mut(i * n);
            let ki = &mut rest[..n];
            if i == 0 {
                if let Some(k1) = k1 {
                    ki.copy_from_slice(k1);
                } else {
                    g(v, y, ki);
                }
                continue;
            }
            stage.copy_from_slice(y);
            for (j, &aij) in self.a[i][..i].iter().enumerate() {
                if aij != 0.0 {
                    let f = s_v * aij;
                    for (st, kj) in stage.iter_mut().zip(&done[j * n..(j + 1) * n]) {
                        *st += f * kj;
                    }
                }
            }
            g(v + self.c[i] * s_v, stage, ki);
        }
        out.copy_from_slice(y);
        for (j, &bj) in self.b.iter().enumerate() {
            if bj != 0.0 {
                let f = s_v * bj;
                for (o, kj) in out.iter_mut().zip(&k[j * n..(j + 1) * n]) {
                    *o += f * kj;
                }
            }
        }
    }
}

/// Scratch space of [`ButcherTableau::step`]: the stage derivatives and one stage state.
#[derive(Debug, Clone, Default)]
pub struct RkWork {
    k: Vec<f64>,
    stage: Vec<f64>,
}

impl RkWork {
    /// Scratch space for `stages` stages of an `n`-dimensional system.
    pub fn new(stages: usize, n: usize) -> Self {
        Self {
            k: vec![0.0; stages * n],
            stage: vec![0.0; n],
        }
    }

    fn ensure(&mut self, stages: usize, n: usize) {
        if self.k.len() != stages * n {
            self.k.resize(stages * n, 0.0);
        }
        if self.stage.len() != n {
            self.stage.resize(n, 0.0);
        }
    }
}
