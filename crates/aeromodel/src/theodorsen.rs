//! Theodorsen's constants (thesis App. A.5, Eq. 35–36; Theodorsen 1935, Theodorsen & Garrick 1942).
//!
//! `T_i` carry the effect of the control-surface hinge at `c`, `T_i^d` the same expressions with
//! the tab hinge `d` in place of `c`, and `Y_i` the coupling of both trailing-edge surfaces.
//! `T_6` and `T_14` are never needed by Eq. 31 and are not computed.

/// The constants of Eq. 35 for one hinge position `c` (all positions in semi-chords from mid-chord).
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(missing_docs)]
pub struct TConstants {
    pub t1: f64,
    pub t2: f64,
    pub t3: f64,
    pub t4: f64,
    pub t5: f64,
    pub t7: f64,
    pub t8: f64,
    pub t9: f64,
    pub t10: f64,
    pub t11: f64,
    pub t12: f64,
    pub t13: f64,
    pub t15: f64,
    pub t16: f64,
    pub t17: f64,
    pub t18: f64,
    pub t19: f64,
}

impl TConstants {
    /// Eq. 35 with `s_c = sqrt(1 − c²)`, `o_c = arccos c`, elastic axis at `a`.
    ///
    /// Used with `c` for the control surface (`T_i`) and with `d` for the tab (`T_i^d`).
    pub fn new(a: f64, c: f64) -> Self {
        let s = (1.0 - c * c).sqrt();
        let o = c.acos();
        let c2 = c * c;
        let t1 = -(2.0 + c2) / 3.0 * s + c * o;
        let t2 = c * (1.0 - c2) - (1.0 + c2) * s * o + c * o * o;
        let t3 = -(1.0 - c2) / 8.0 * (5.0 * c2 + 4.0) + 0.25 * c * (7.0 + 2.0 * c2) * s * o
            - (0.125 + c2) * o * o;
        let t4 = c * s - o;
        let t5 = -(1.0 - c2) - o * o + 2.0 * c * s * o;
        let t7 = c / 8.0 * (7.0 + 2.0 * c2) * s - (0.125 + c2) * o;
        let t8 = -(1.0 + 2.0 * c2) * s / 3.0 + c * o;
        let t9 = 0.5 * (s / 3.0 * (1.0 - c2) + a * t4);
        let t10 = s + o;
        let t11 = (2.0 - c) * s + (1.0 - 2.0 * c) * o;
        let t12 = (2.0 + c) * s - (1.0 + 2.0 * c) * o;
        let t13 = -0.5 * (t7 + (c - a) * t1);
        let t15 = t4 + t10;
        let t16 = t1 - t8 - (c - a) * t4 + t11 / 2.0;
        let t17 = -2.0 * t9 - t1 + (a - 0.5) * t4;
        let t18 = t5 - t4 * t10;
        let t19 = -0.5 * t4 * t11;
        Self {
            t1,
            t2,
            t3,
            t4,
            t5,
            t7,
            t8,
            t9,
            t10,
            t11,
            t12,
            t13,
            t15,
            t16,
            t17,
            t18,
            t19,
        }
    }
}

/// The cross constants of Eq. 36 coupling a control surface hinged at `c` and a tab at `d`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(missing_docs)]
pub struct YConstants {
    pub y1: f64,
    pub y3: f64,
    pub y4: f64,
    pub y6: f64,
    pub y9: f64,
    pub y10: f64,
    pub y17: f64,
    pub y18: f64,
}

impl YConstants {
    /// Eq. 36, with `N_T = |(1 − cd − s_c s_d)/(d − c)|` and the natural logarithm.
    ///
    /// At `d = c` the `(d − c)ⁿ log N_T` terms are evaluated by their limit 0, so that the
    /// reduction `Y₆ → T₃`, `Y₉, Y₁₇ → T₁₈`, `Y₁₀, Y₁₈ → T₁₉` holds exactly.
    pub fn new(a: f64, c: f64, d: f64) -> Self {
        let tc = TConstants::new(a, c);
        let td = TConstants::new(a, d);
        let sc = (1.0 - c * c).sqrt();
        let sd = (1.0 - d * d).sqrt();
        let oc = c.acos();
        let od = d.acos();
        let dc = d - c;
        // (d − c)ⁿ log N_T → 0 as d → c for n ≥ 1 (N_T ~ |d − c|/const), so drop it there.
        let log_nt = if dc == 0.0 {
            0.0
        } else {
            ((1.0 - c * d - sc * sd) / dc).abs().ln()
        };
        let y1 = -sc * sd - oc * od + d * sd * oc + c * sc * od - dc * dc * log_nt;
        let y3 = (c + 2.0 * d) / 3.0 * sc * sd + d * oc * od
            - (2.0 + d * d) / 3.0 * sd * oc
            - (1.0 + 3.0 * c * d - c * c) / 3.0 * sc * od
            + dc.powi(3) / 3.0 * log_nt;
        let y4 = (d + 2.0 * c) / 3.0 * sd * sc + c * od * oc
            - (2.0 + c * c) / 3.0 * sc * od
            - (1.0 + 3.0 * d * c - d * d) / 3.0 * sd * oc
            + (c - d).powi(3) / 3.0 * log_nt;
        let y6 = -sc * sd / 2.0 * (1.0 + c * c / 6.0 + d * d / 6.0 + c * d * 11.0 / 12.0)
            - (0.125 + c * d) * oc * od
            + (d / 4.0 * (2.5 - d * d) + c * (2.0 + d * d)) / 3.0 * sd * oc
            + (c / 4.0 * (2.5 - c * c) + d * (2.0 + c * c)) / 3.0 * sc * od
            + dc.powi(4) / 12.0 * log_nt;
        let y9 = y1 - tc.t4 * td.t10;
        let y17 = y1 - td.t4 * tc.t10;
        let y10 = y3 - y4 - tc.t4 * td.t11 / 2.0;
        let y18 = y4 - y3 - td.t4 * tc.t11 / 2.0;
        Self {
            y1,
            y3,
            y4,
            y6,
            y9,
            y10,
            y17,
            y18,
        }
    }
}
