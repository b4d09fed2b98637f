//! Switching and observation surfaces `w·x = c` (thesis §3.1: switching points `x_k = δ`;
//! §3.1.2: friction switch `ẋ_k = 0`; §3.3: extremes `u̇_l = 0`).
//!
//! The coordinate form `x_k = c` is Hénon's original case (Eq. 13 with `x_k` as the new
//! independent variable). The general linear form uses `s = w·x` as the independent variable:
//! `dx/ds = f/(w·f)`, `dt/ds = 1/(w·f)`, which reduces to Eq. (13) for `w = e_k`.

use crate::error::{check_finite, HenonError};

/// Which side of a surface `s(x) = w·x − c` a state is on. `s = 0` counts as [`Side::Above`]
/// when classifying a raw state; the integrator otherwise tracks sides as discrete state, so a
/// state landed exactly on a surface keeps the side it is moving into.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// `w·x < c`.
    Below,
    /// `w·x ≥ c`.
    Above,
}

impl Side {
    /// Side of a surface value `s = w·x − c`.
    pub fn of(s: f64) -> Self {
        if s < 0.0 {
            Side::Below
        } else {
            Side::Above
        }
    }

    /// The other side.
    pub fn flipped(self) -> Self {
        match self {
            Side::Below => Side::Above,
            Side::Above => Side::Below,
        }
    }

    /// `−1` below, `+1` above.
    pub fn sign(self) -> f64 {
        match self {
            Side::Below => -1.0,
            Side::Above => 1.0,
        }
    }
}

/// Crossing direction an observer reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Direction {
    /// `w·x` crosses `c` upwards (new side [`Side::Above`]).
    Increasing,
    /// `w·x` crosses `c` downwards (new side [`Side::Below`]).
    Decreasing,
    /// Both directions.
    #[default]
    Both,
}

impl Direction {
    /// Whether a crossing onto `new_side` is reported.
    pub fn accepts(self, new_side: Side) -> bool {
        match self {
            Direction::Increasing => new_side == Side::Above,
            Direction::Decreasing => new_side == Side::Below,
            Direction::Both => true,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Normal {
    Coordinate(usize),
    Linear(Vec<f64>),
}

/// A hyperplane `w·x = c` in state space, with the surface function `s(x) = w·x − c`.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    normal: Normal,
    c: f64,
}

impl Surface {
    /// The switching point `x_k = c` of §3.1 (e.g. a freeplay boundary `u_l = δ_R`).
    pub fn coordinate(k: usize, c: f64) -> Result<Self, HenonError> {
        if !c.is_finite() {
            return Err(HenonError::OutOfRange {
                field: "surface offset c",
                value: c,
                allowed: "finite".into(),
            });
        }
        Ok(Self {
            normal: Normal::Coordinate(k),
            c,
        })
    }

    /// The general surface `w·x = c` (e.g. a friction stick phase left when a torque, linear in
    /// the state, reaches `C`). `w` must be finite and not zero; its length fixes the state
    /// dimension it applies to.
    pub fn linear(w: Vec<f64>, c: f64) -> Result<Self, HenonError> {
        check_finite("surface normal w", &w)?;
        if !c.is_finite() {
            return Err(HenonError::OutOfRange {
                field: "surface offset c",
                value: c,
                allowed: "finite".into(),
            });
        }
        let norm2: f64 = w.iter().map(|v| v * v).sum();
        if norm2 == 0.0 {
            return Err(HenonError::OutOfRange {
                field: "surface normal |w|",
                value: 0.0,
                allowed: "> 0".into(),
            });
        }
        Ok(Self {
            normal: Normal::Linear(w),
            c,
        })
    }

    /// `Some(k)` for a coordinate surface `x_k = c`.
    pub fn coordinate_index(&self) -> Option<usize> {
        match self.normal {
            Normal::Coordinate(k) => Some(k),
            Normal::Linear(_) => None,
        }
    }

    /// The offset `c`.
    pub fn offset(&self) -> f64 {
        self.c
    }

    /// The normal `w` as a dense vector of length `n`.
    pub fn normal(&self, n: usize) -> Vec<f64> {
        match &self.normal {
            Normal::Coordinate(k) => {
                let mut w = vec![0.0; n];
                if *k < n {
                    w[*k] = 1.0;
                }
                w
            }
            Normal::Linear(w) => {
                let mut w = w.clone();
                w.resize(n, 0.0);
                w
            }
        }
    }

    /// Checks that the surface applies to states of dimension `n`.
    pub fn check_dimension(&self, field: &'static str, n: usize) -> Result<(), HenonError> {
        match &self.normal {
            Normal::Coordinate(k) if *k >= n => Err(HenonError::IndexOutOfRange {
                field,
                value: *k,
                allowed: format!("state index in 0..{n}"),
            }),
            Normal::Linear(w) if w.len() != n => Err(HenonError::DimensionMismatch {
                field,
                expected: n,
                found: w.len(),
            }),
            _ => Ok(()),
        }
    }

    /// Surface function `s(x) = w·x − c`.
    #[inline]
    pub fn value(&self, x: &[f64]) -> f64 {
        match &self.normal {
            Normal::Coordinate(k) => x[*k] - self.c,
            Normal::Linear(w) => w.iter().zip(x).map(|(a, b)| a * b).sum::<f64>() - self.c,
        }
    }

    /// Rate `ds/dt = w·ẋ` for `ẋ = dxdt`.
    #[inline]
    pub fn rate(&self, dxdt: &[f64]) -> f64 {
        match &self.normal {
            Normal::Coordinate(k) => dxdt[*k],
            Normal::Linear(w) => w.iter().zip(dxdt).map(|(a, b)| a * b).sum(),
        }
    }

    /// Scale of `s` at `x` (`|c| + Σ|w_i x_i|`), against which "on the surface" is judged.
    pub(crate) fn scale(&self, x: &[f64]) -> f64 {
        match &self.normal {
            Normal::Coordinate(k) => self.c.abs() + x[*k].abs(),
            Normal::Linear(w) => {
                self.c.abs() + w.iter().zip(x).map(|(a, b)| (a * b).abs()).sum::<f64>()
            }
        }
    }

    /// Puts a landed state exactly on the surface (the orthogonal projection onto `w·x = c`).
    /// The Hénon step (thesis Eq. 13) already lands to round-off; this removes the round-off so
    /// the next step starts with `s = 0` (coordinate case) or `|s|` of one ulp (linear case).
    /// Both built-in integrators apply it to the state they land on, and an own
    /// [`Integrator::land`](crate::Integrator::land) should too.
    pub fn project(&self, x: &mut [f64]) {
        match &self.normal {
            Normal::Coordinate(k) => x[*k] = self.c,
            Normal::Linear(w) => {
                let s = self.value(x);
                let norm2: f64 = w.iter().map(|v| v * v).sum();
                let f = s / norm2;
                for (xi, wi) in x.iter_mut().zip(w) {
                    *xi -= f * wi;
                }
            }
        }
    }
}
