//! Case alignment of the support models after learning: one mirror case for all.
//!
//! Symmetry elimination (eqns 5–10) decides each period's case against the model
//! mean at that period's speed, so each support model ends up in one of the two
//! mirror cases s1, s2 (docs/method.md §3.2) — but which one is a matter of how its first
//! periods came in. Tri-linear interpolation between two neighbouring support models
//! in opposite cases averages a curve with its mirror image, which is neither: the
//! model between them is flattened and its spread too small, and undisturbed walking
//! there raises false alarms.
//!
//! After learning, [`align_cases`] compares each pair of neighbouring learned models
//! (one grid step apart on one axis) in both relations, as they are and with one of
//! them mirrored (normalised by their spreads), and keeps the relation with the
//! smaller difference. The relations of the pairs may not be consistent around every
//! loop of the grid; the most certain are trusted: a maximum spanning tree over the
//! certainty `|d_mirror − d_same| / (d_mirror + d_same)` fixes, from the model with
//! the most data, which models to mirror. Mirroring a model changes nothing in how it
//! judges a gait period on its own speed (detection decides the case per period);
//! it only makes its neighbours interpolable.

use crate::attitude_model::{Plane, SENSOR_COUNT};
use crate::speed_grid::SpeedGrid;
use crate::symmetry::{mse, mse_mirrored};

/// What [`align_cases`] needs of one learned support model, in phase bins.
#[derive(Clone, Debug)]
pub struct BinnedModel {
    /// Mean per sensor and bin.
    pub mean: [Vec<f64>; SENSOR_COUNT],
    /// Variance per sensor, averaged over the bins (the scale of differences).
    pub variance: [f64; SENSOR_COUNT],
    /// Data weight (whole periods); the heaviest model is the root.
    pub weight: f64,
}

/// Which support models to mirror so that all are in one case: `true` at index `j`
/// for a model to mirror. `models[j]` is `None` for models without data (never
/// mirrored). Models that no learned neighbour connects to the rest are aligned in
/// their own group, from their own heaviest model.
pub fn align_cases(grid: &SpeedGrid, models: &[Option<BinnedModel>]) -> Vec<bool> {
    let n = models.len();
    let mut flip = vec![false; n];
    let mut in_tree = vec![false; n];
    // (certainty, from, to, mirror relation) of the edges leaving the tree.
    let mut frontier: Vec<(f64, usize, usize, bool)> = Vec::new();
    loop {
        // Root of the next group: the heaviest learned model not yet aligned.
        let root = (0..n)
            .filter(|&j| !in_tree[j])
            .filter_map(|j| models[j].as_ref().map(|m| (j, m.weight)))
            .fold(None, |best: Option<(usize, f64)>, (j, w)| match best {
                Some((_, bw)) if bw >= w => best,
                _ => Some((j, w)),
            });
        let Some((root, _)) = root else {
            return flip;
        };
        in_tree[root] = true;
        push_edges(grid, models, root, &in_tree, &mut frontier);
        // Prim: always add the most certain edge to a model outside the tree.
        while let Some(k) = most_certain(&frontier) {
            let (_, from, to, mirror) = frontier.swap_remove(k);
            if in_tree[to] {
                continue;
            }
            in_tree[to] = true;
            flip[to] = flip[from] ^ mirror;
            push_edges(grid, models, to, &in_tree, &mut frontier);
        }
    }
}

fn most_certain(frontier: &[(f64, usize, usize, bool)]) -> Option<usize> {
    (0..frontier.len()).reduce(|a, b| {
        // Ties: the earlier edge, so that the result does not depend on float noise
        // of the order of insertion beyond what is compared.
        if frontier[b].0 > frontier[a].0 { b } else { a }
    })
}

/// Appends the edges from `j` to its learned grid neighbours outside the tree.
fn push_edges(
    grid: &SpeedGrid,
    models: &[Option<BinnedModel>],
    j: usize,
    in_tree: &[bool],
    frontier: &mut Vec<(f64, usize, usize, bool)>,
) {
    let Some(a) = &models[j] else { return };
    let at = grid.unflatten(j);
    let lens = [grid.v_x.len(), grid.v_y.len(), grid.v_theta.len()];
    for axis in 0..3 {
        for step in [-1isize, 1] {
            let i = at[axis] as isize + step;
            if i < 0 || i >= lens[axis] as isize {
                continue;
            }
            let mut idx = at;
            idx[axis] = i as usize;
            let k = grid.index(idx);
            if in_tree[k] {
                continue;
            }
            if let Some(b) = &models[k] {
                let (same, mirrored) = differences(a, b);
                let total = same + mirrored;
                let certainty = if total > 0.0 {
                    (mirrored - same).abs() / total
                } else {
                    0.0
                };
                frontier.push((certainty, j, k, mirrored < same));
            }
        }
    }
}

/// Differences of two models' means, as they are and with `a` mirrored: the sum over
/// sensors of the mean square difference over the bins divided by the two models'
/// mean variance.
pub fn differences(a: &BinnedModel, b: &BinnedModel) -> (f64, f64) {
    let mut same = 0.0;
    let mut mirrored = 0.0;
    for i in 0..SENSOR_COUNT {
        let scale = 0.5 * (a.variance[i] + b.variance[i]);
        if a.mean[i].is_empty() || scale.is_nan() || scale <= 0.0 {
            continue;
        }
        same += mse(&a.mean[i], &b.mean[i]) / scale;
        mirrored += mse_mirrored(&a.mean[i], Plane::of_sensor(i), &b.mean[i]) / scale;
    }
    (same, mirrored)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use super::*;
    use crate::symmetry::mirror_all;

    fn grid() -> SpeedGrid {
        SpeedGrid {
            v_x: vec![-0.3, 0.0, 0.25, 0.5],
            v_y: vec![-0.25, 0.0, 0.25],
            v_theta: vec![-1.0, 0.0, 1.0],
        }
    }

    /// A model whose shape drifts smoothly with the speed and is clearly asymmetric.
    fn model(v: [f64; 3], bins: usize) -> BinnedModel {
        let mean = std::array::from_fn(|i| {
            (0..bins)
                .map(|j| {
                    let th = TAU * (j as f64 + 0.5) / bins as f64;
                    let k = i as f64 + 1.0;
                    (th + 0.3 * v[0] + k).sin() * (1.0 + v[1])
                        + 0.5 * (2.0 * th + v[2]).cos()
                        + 0.3 * k
                })
                .collect()
        });
        BinnedModel {
            mean,
            variance: [0.04; SENSOR_COUNT],
            weight: 10.0 + v[0] + 0.01 * v[1] + 0.001 * v[2],
        }
    }

    #[test]
    fn randomly_mirrored_models_come_back_into_one_case() {
        let g = grid();
        let bins = 32;
        let mut scratch = vec![0.0; bins];
        let mut mirrored_in = vec![false; g.len()];
        let models: Vec<Option<BinnedModel>> = (0..g.len())
            .map(|j| {
                let mut m = model(g.speed(j), bins);
                // A fixed pseudo-random pattern of mirrored models.
                if (j * 7 + 3) % 5 < 2 {
                    mirror_all(&mut m.mean, &mut scratch);
                    mirrored_in[j] = true;
                }
                // One model without data.
                (j != 5).then_some(m)
            })
            .collect();
        let flip = align_cases(&g, &models);
        assert!(!flip[5], "a model without data is never mirrored");
        // After flipping, every learned model is in the same case: the flips undo the
        // pattern, up to mirroring everything.
        let ref_state = mirrored_in[0] ^ flip[0];
        for j in (0..g.len()).filter(|&j| j != 5) {
            assert_eq!(mirrored_in[j] ^ flip[j], ref_state, "model {j}");
        }
        // The heaviest model (v_x = 0.5) is the root: it is never flipped.
        let heaviest = (0..g.len())
            .filter(|&j| j != 5)
            .max_by(|&a, &b| g.speed(a)[0].total_cmp(&g.speed(b)[0]))
            .expect("learned");
        assert!(!flip[heaviest]);
    }

    #[test]
    fn models_already_in_one_case_stay() {
        let g = grid();
        let models: Vec<Option<BinnedModel>> =
            (0..g.len()).map(|j| Some(model(g.speed(j), 16))).collect();
        assert!(align_cases(&g, &models).iter().all(|f| !f));
    }

    #[test]
    fn differences_see_a_mirror_image() {
        let a = model([0.1, 0.2, 0.3], 16);
        let mut b = a.clone();
        let mut scratch = vec![0.0; 16];
        mirror_all(&mut b.mean, &mut scratch);
        let (same, mirrored) = differences(&a, &b);
        assert!(mirrored < 1e-20 && same > 1.0, "{same} {mirrored}");
        // Zero variance: the sensor is ignored rather than dividing by zero.
        let mut z = a.clone();
        z.variance = [0.0; SENSOR_COUNT];
        assert_eq!(differences(&z, &z), (0.0, 0.0));
    }
}
