//! The Rayleigh–Ritz assembly of the strip-theory wing: `M = ∫ Nᵀ M_s N dy` (Eq. 25 per
//! station), `K = ∫ (EI φᵢ'' φⱼ'' + GJ ψᵢ' ψⱼ') dy + Σ_l k_β,l e_l e_lᵀ`, the structural damping
//! and the strip pieces from which `Q(ik) = ∫ Nᵀ Q_a N dy` (Eq. 6/31) is summed. Separate from
//! the modes (closed forms) and from the wing's parameters because it is the one numerical
//! integration over the span, tested against the typical section and closed-form rows.

use faer::Mat;

use crate::matrices::{AeroMatrices, HingeGeometry};

use super::modes::{gauss_legendre, Shapes, GAUSS_POINTS};
use super::{Piece, Wing, WingParams};

impl Wing {
    pub(super) fn assemble(
        params: WingParams,
        shapes: &dyn Shapes,
        panels_per_length: f64,
    ) -> Self {
        let n = shapes.n();
        // Aileron l's rotation is coordinate n − n_a + l.
        let first_hinge = n - params.ailerons.len();
        // Breakpoints: segment ends and aileron edges.
        let mut cuts = vec![0.0];
        let mut y = 0.0;
        for s in &params.segments {
            y += s.length;
            cuts.push(y);
        }
        for a in &params.ailerons {
            cuts.push(a.y_start);
            cuts.push(a.y_end.min(y));
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * y);
        let seg_at = |ym: f64| {
            let mut acc = 0.0;
            for (i, s) in params.segments.iter().enumerate() {
                acc += s.length;
                if ym < acc {
                    return i;
                }
            }
            params.segments.len() - 1
        };
        let (gx, gw) = gauss_legendre(GAUSS_POINTS);
        let b_ref = params.segments[0].chord / 2.0;
        let mut M = Mat::<f64>::zeros(n, n);
        let mut K = Mat::<f64>::zeros(n, n);
        let mut D = Mat::<f64>::zeros(n, n);
        let mut pieces = Vec::new();
        let (mut n_h, mut n_a, mut d_h, mut d_a) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for w in cuts.windows(2) {
            let (y0, y1) = (w[0], w[1]);
            if y1 - y0 <= 0.0 {
                continue;
            }
            let ym = 0.5 * (y0 + y1);
            let seg = params.segments[seg_at(ym)];
            // At most one aileron covers a piece (validated: no span-wise overlap).
            let on_aileron = params
                .ailerons
                .iter()
                .position(|a| ym > a.y_start && ym < a.y_end)
                .map(|l| (l, params.ailerons[l]));
            let b = seg.chord / 2.0;
            let a = 2.0 * seg.elastic_axis - 1.0;
            let c = on_aileron.map(|(_, ail)| 2.0 * ail.hinge - 1.0);
            let nd = if c.is_some() { 3 } else { 2 };
            let aero = AeroMatrices::new(&HingeGeometry {
                b,
                a,
                // Off the aileron the h, α block (2-DOF), which does not depend on c.
                c,
                d: None,
            });
            // Eq. 25 per unit span: S_α = m (x_cg − x_ea), positive with the CG aft.
            let s_alpha = seg.mass * (seg.centre_of_gravity - seg.elastic_axis) * seg.chord;
            let mut ms = Mat::<f64>::zeros(nd, nd);
            ms[(0, 0)] = seg.mass;
            ms[(0, 1)] = s_alpha;
            ms[(1, 1)] = seg.i_alpha;
            if let (Some((_, ail)), Some(c)) = (on_aileron, c) {
                ms[(0, 2)] = ail.s_beta;
                ms[(1, 2)] = ail.i_beta + b * (c - a) * ail.s_beta;
                ms[(2, 2)] = ail.i_beta;
            }
            for i in 0..nd {
                for j in 0..i {
                    ms[(i, j)] = ms[(j, i)];
                }
            }
            let mut G: Vec<Vec<Mat<f64>>> = (0..nd)
                .map(|_| (0..nd).map(|_| Mat::zeros(n, n)).collect())
                .collect();
            let panels = ((y1 - y0) * panels_per_length).ceil().max(4.0) as usize;
            let h = (y1 - y0) / panels as f64;
            let mut rows: Vec<Vec<f64>> = vec![vec![0.0; n]; nd];
            for p in 0..panels {
                let pa = y0 + p as f64 * h;
                for (xi, wi) in gx.iter().zip(&gw) {
                    let yq = pa + 0.5 * h * (xi + 1.0);
                    let wq = 0.5 * h * wi;
                    shapes.eval(yq, &mut n_h, &mut n_a, &mut d_h, &mut d_a);
                    rows[0].copy_from_slice(&n_h);
                    rows[1].copy_from_slice(&n_a);
                    if let Some((l, _)) = on_aileron {
                        rows[2].fill(0.0);
                        rows[2][first_hinge + l] = 1.0;
                    }
                    for r in 0..nd {
                        for s in 0..nd {
                            let g = &mut G[r][s];
                            for (i, &ri) in rows[r].iter().enumerate() {
                                if ri == 0.0 {
                                    continue;
                                }
                                for (j, &sj) in rows[s].iter().enumerate() {
                                    g[(i, j)] += wq * ri * sj;
                                }
                            }
                        }
                    }
                    for i in 0..n {
                        for j in 0..n {
                            K[(i, j)] += wq * (seg.ei * d_h[i] * d_h[j] + seg.gj * d_a[i] * d_a[j]);
                        }
                    }
                }
            }
            for r in 0..nd {
                for s in 0..nd {
                    let c = ms[(r, s)];
                    if c != 0.0 {
                        for i in 0..n {
                            for j in 0..n {
                                M[(i, j)] += c * G[r][s][(i, j)];
                            }
                        }
                    }
                }
            }
            pieces.push(Piece {
                b,
                aero,
                mass: ms,
                G,
            });
        }
        // Eq. 3's hinge springs and dampers: k_β,l e_l e_lᵀ, d_β,l e_l e_lᵀ.
        for (l, ail) in params.ailerons.iter().enumerate() {
            let j = first_hinge + l;
            K[(j, j)] += ail.k_beta;
            D[(j, j)] += ail.d_beta;
        }
        // Quadrature round-off leaves M and K symmetric to ~1e-16 relative; make it exact.
        for i in 0..n {
            for j in 0..i {
                let m = 0.5 * (M[(i, j)] + M[(j, i)]);
                M[(i, j)] = m;
                M[(j, i)] = m;
                let k = 0.5 * (K[(i, j)] + K[(j, i)]);
                K[(i, j)] = k;
                K[(j, i)] = k;
            }
        }
        Self {
            params,
            b_ref,
            M,
            D,
            K,
            pieces,
        }
    }
}
