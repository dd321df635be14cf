//! k-means clustering of feature vectors (Lloyd's algorithm with k-means++ seeding,
//! Arthur & Vassilvitskii 2007), deterministic for a given seed.
//!
//! The thesis clusters its segments with KMlocal (§3.2.2); a 3-D Lloyd iteration over about
//! a thousand points is a few dozen lines, smaller than any crate that would bring it.

use rand::RngExt;

/// The result of clustering.
#[derive(Clone, Debug, PartialEq)]
pub struct Clustering {
    /// One centroid per cluster.
    pub centroids: Vec<[f64; 3]>,
    /// Cluster of each input point.
    pub assignment: Vec<u32>,
    /// Lloyd iterations run.
    pub iterations: usize,
}

fn dist2(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]) * (a[i] - b[i])).sum()
}

fn nearest(c: &[[f64; 3]], p: &[f64; 3]) -> (usize, f64) {
    let mut best = (0, f64::INFINITY);
    for (i, ci) in c.iter().enumerate() {
        let d = dist2(ci, p);
        if d < best.1 {
            best = (i, d);
        }
    }
    best
}

/// Moves each of the `empty` clusters, in order, onto the point worst served by the
/// centroids so far (the non-empty ones and those already re-seeded); ties go to the lowest
/// index. O(n·k) for the distances once, then O(n) per empty cluster — not O(n·k) per
/// empty cluster, which made k near n take O(k²n).
fn reseed(points: &[[f64; 3]], centroids: &mut [[f64; 3]], empty: &[usize]) {
    if empty.is_empty() {
        return;
    }
    let mut served = vec![true; centroids.len()];
    for &c in empty {
        served[c] = false;
    }
    let live: Vec<[f64; 3]> = centroids
        .iter()
        .zip(&served)
        .filter(|(_, s)| **s)
        .map(|(c, _)| *c)
        .collect();
    let mut d2: Vec<f64> = points.iter().map(|p| nearest(&live, p).1).collect();
    for &c in empty {
        let far = d2
            .iter()
            .enumerate()
            .fold((0, -1.0), |b, (i, &d)| if d > b.1 { (i, d) } else { b })
            .0;
        centroids[c] = points[far];
        for (d, p) in d2.iter_mut().zip(points) {
            *d = d.min(dist2(p, &centroids[c]));
        }
    }
}

/// Clusters `points` into `min(k, points.len())` clusters (at least one when there are
/// points; none when there are none). k-means++ seeding from `seed`, then Lloyd iterations
/// until no assignment changes or `max_iterations` pass. An emptied cluster is re-seeded
/// with the point farthest from every centroid, so the cost stays
/// O(n·k) per iteration however many clusters empty.
pub fn kmeans(points: &[[f64; 3]], k: usize, seed: u64, max_iterations: usize) -> Clustering {
    let n = points.len();
    let k = k.min(n);
    if k == 0 {
        return Clustering {
            centroids: Vec::new(),
            assignment: vec![0; n],
            iterations: 0,
        };
    }
    let mut rng = freefall_core::seeded_rng(seed);
    // k-means++: first centre uniform, each next one with probability ∝ D(x)².
    let mut centroids = vec![points[rng.random_range(0..n)]];
    let mut d2: Vec<f64> = points.iter().map(|p| dist2(p, &centroids[0])).collect();
    while centroids.len() < k {
        let total: f64 = d2.iter().sum();
        let next = if total > 0.0 {
            let mut target = rng.random::<f64>() * total;
            let mut pick = n - 1;
            for (i, d) in d2.iter().enumerate() {
                if target < *d {
                    pick = i;
                    break;
                }
                target -= d;
            }
            pick
        } else {
            // All remaining points coincide with a centre: any choice is as good.
            rng.random_range(0..n)
        };
        centroids.push(points[next]);
        for (d, p) in d2.iter_mut().zip(points) {
            *d = d.min(dist2(p, &points[next]));
        }
    }
    let mut assignment = vec![u32::MAX; n];
    let mut iterations = 0;
    while iterations < max_iterations {
        iterations += 1;
        let mut changed = false;
        for (a, p) in assignment.iter_mut().zip(points) {
            let c = nearest(&centroids, p).0 as u32;
            if *a != c {
                *a = c;
                changed = true;
            }
        }
        if !changed {
            break;
        }
        let mut sums = vec![[0.0f64; 3]; k];
        let mut counts = vec![0usize; k];
        for (a, p) in assignment.iter().zip(points) {
            let s = &mut sums[*a as usize];
            for i in 0..3 {
                s[i] += p[i];
            }
            counts[*a as usize] += 1;
        }
        let mut empty = Vec::new();
        for c in 0..k {
            if counts[c] > 0 {
                centroids[c] = sums[c].map(|s| s / counts[c] as f64);
            } else {
                empty.push(c);
            }
        }
        reseed(points, &mut centroids, &empty);
    }
    Clustering {
        centroids,
        assignment,
        iterations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use freefall_core::test_support::assert_close;

    /// Three well-separated blobs are recovered exactly, whatever the seed.
    #[test]
    fn separated_blobs_are_found() {
        let centres = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [0.0, -10.0, 5.0]];
        let mut pts = Vec::new();
        for (ci, c) in centres.iter().enumerate() {
            for j in 0..20 {
                let e = (j as f64 * 0.37 + ci as f64).sin() * 0.3;
                pts.push([c[0] + e, c[1] - e, c[2] + 0.5 * e]);
            }
        }
        for seed in 0..5 {
            let r = kmeans(&pts, 3, seed, 100);
            for (b, centre) in centres.iter().enumerate() {
                let first = r.assignment[b * 20];
                assert!(r.assignment[b * 20..b * 20 + 20]
                    .iter()
                    .all(|&a| a == first));
                let c = r.centroids[first as usize];
                assert!(dist2(&c, centre) < 0.1, "{c:?} vs {centre:?}");
            }
        }
    }

    #[test]
    fn same_seed_same_result_and_k_is_capped() {
        let pts: Vec<[f64; 3]> = (0..50)
            .map(|i| [(i as f64).sin(), (i as f64 * 0.7).cos(), 0.0])
            .collect();
        assert_eq!(kmeans(&pts, 7, 42, 100), kmeans(&pts, 7, 42, 100));
        let few = kmeans(&pts[..2], 7, 1, 100);
        assert_eq!(few.centroids.len(), 2);
        let none = kmeans(&[], 3, 1, 100);
        assert!(none.centroids.is_empty());
    }

    /// At convergence every point is assigned to its nearest centroid (Lloyd's fixed point).
    #[test]
    fn every_point_is_assigned_to_its_nearest_centroid() {
        let pts: Vec<[f64; 3]> = (0..200)
            .map(|i| {
                [
                    (i as f64 * 1.3).sin() * 5.0,
                    (i as f64 * 0.3).cos(),
                    (i % 7) as f64,
                ]
            })
            .collect();
        let r = kmeans(&pts, 8, 3, 200);
        for (p, a) in pts.iter().zip(&r.assignment) {
            let (best, d) = nearest(&r.centroids, p);
            if best as u32 != *a {
                // A tie: the assigned centroid is as near as the nearest one.
                assert_close!(dist2(&r.centroids[*a as usize], p), d, abs = 1e-12);
            }
        }
    }

    /// Empty clusters are re-seeded in order onto the worst-served points,
    /// each seeding counting for the next (two empties never land on one point while
    /// another point is farther).
    #[test]
    fn reseeding_picks_the_farthest_points_in_turn() {
        let points = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [10.0, 0.0, 0.0],
            [-6.0, 0.0, 0.0],
        ];
        let mut centroids = [[0.0, 0.0, 0.0], [99.0, 0.0, 0.0], [99.0, 0.0, 0.0]];
        reseed(&points, &mut centroids, &[1, 2]);
        assert_eq!(centroids[1], [10.0, 0.0, 0.0]);
        assert_eq!(centroids[2], [-6.0, 0.0, 0.0]);
    }

    /// Many more clusters than distinct points: most clusters empty on every iteration,
    /// which used to cost O(k²n) per iteration; the result is still a Lloyd fixed point.
    #[test]
    fn many_empty_clusters_are_handled() {
        let pts: Vec<[f64; 3]> = (0..3000).map(|i| [(i % 10) as f64, 0.0, 0.0]).collect();
        let r = kmeans(&pts, 900, 1, 100);
        assert_eq!(r.centroids.len(), 900);
        for (p, a) in pts.iter().zip(&r.assignment) {
            assert_eq!(dist2(&r.centroids[*a as usize], p), 0.0);
        }
    }
}
