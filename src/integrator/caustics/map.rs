//! The photon map of one pass: a spatial hash grid (Teschner, Heidelberger,
//! Müller, Pomeranets & Gross 2003, "Optimized spatial hashing for collision
//! detection of deformable objects"), as in pbrt-v4's `SPPMIntegrator` but over
//! the photons instead of the visible points.
//!
//! Cells are cubes of edge 2r for the gather radius r, so the sphere of
//! radius r around a query point overlaps at most 2 × 2 × 2 cells. Cells are
//! hashed into a table of about twice as many buckets as photons; the
//! photons are sorted by bucket (a stable parallel sort, so the order never
//! depends on the thread count) and each bucket is a contiguous slice. Two
//! cells that share a bucket are told apart by the distance test.

use super::Photon;
use glam::{IVec3, Vec3};
use rayon::prelude::*;

/// The photons of one pass, sorted into hash buckets for radius queries.
#[derive(Clone, Debug, Default)]
pub struct PhotonMap {
    photons: Vec<Photon>,
    /// `starts[b]..starts[b + 1]` are bucket b's photons.
    starts: Vec<u32>,
    inv_cell: f32,
    mask: u32,
    radius: f32,
}

/// The three primes of Teschner et al.'s hash.
const PRIMES: [i32; 3] = [73_856_093, 19_349_663, 83_492_791];

#[inline]
fn hash(c: IVec3, mask: u32) -> u32 {
    let h = c.x.wrapping_mul(PRIMES[0]) ^ c.y.wrapping_mul(PRIMES[1]) ^ c.z.wrapping_mul(PRIMES[2]);
    h as u32 & mask
}

impl PhotonMap {
    /// Sorts `photons` into a map for gathers of radius `radius` (m, > 0).
    pub fn build(mut photons: Vec<Photon>, radius: f32) -> PhotonMap {
        let buckets = (2 * photons.len()).clamp(1, 1 << 28).next_power_of_two();
        let mask = buckets as u32 - 1;
        let inv_cell = 0.5 / radius;
        let bucket = |p: Vec3| hash((p * inv_cell).floor().as_ivec3(), mask);
        photons.par_sort_by_key(|ph| bucket(ph.p));
        let mut starts = vec![0u32; buckets + 1];
        for ph in &photons {
            starts[bucket(ph.p) as usize + 1] += 1;
        }
        for b in 0..buckets {
            starts[b + 1] += starts[b];
        }
        PhotonMap {
            photons,
            starts,
            inv_cell,
            mask,
            radius,
        }
    }

    /// The gather radius r, m.
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// The photons stored.
    pub fn photons(&self) -> &[Photon] {
        &self.photons
    }

    /// Gives back the photon buffer, emptied, to be refilled by the next pass
    /// without a new allocation.
    pub fn into_buffer(self) -> Vec<Photon> {
        let mut v = self.photons;
        v.clear();
        v
    }

    /// Calls `f` with every photon within the gather radius of `p` (each
    /// once) and its squared distance, m².
    #[inline]
    pub fn for_each_near(&self, p: Vec3, mut f: impl FnMut(&Photon, f32)) {
        if self.photons.is_empty() {
            return;
        }
        let r = self.radius;
        let lo = ((p - r) * self.inv_cell).floor().as_ivec3();
        // The sphere is one cell across, so two cells per axis at most
        // (rounding could make it three; the third holds only points at
        // distance r to within an ulp)
        let hi = ((p + r) * self.inv_cell).floor().as_ivec3().min(lo + 1);
        // At most 8 cells; a bucket met twice (two cells hashing alike) is
        // visited once.
        let mut seen = [u32::MAX; 8];
        let mut n_seen = 0;
        for z in lo.z..=hi.z {
            for y in lo.y..=hi.y {
                for x in lo.x..=hi.x {
                    let b = hash(IVec3::new(x, y, z), self.mask);
                    if seen[..n_seen].contains(&b) {
                        continue;
                    }
                    seen[n_seen] = b;
                    n_seen += 1;
                    let range =
                        self.starts[b as usize] as usize..self.starts[b as usize + 1] as usize;
                    for ph in &self.photons[range] {
                        let d2 = (ph.p - p).length_squared();
                        if d2 <= r * r {
                            f(ph, d2);
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg32;

    #[test]
    fn a_gather_finds_exactly_the_photons_within_the_radius() {
        // Against a brute-force search, at radii from a tenth of the photon
        // spacing to many times it, and at query points on cell boundaries
        let mut rng = Pcg32::seed_from_u64(7);
        let photons: Vec<Photon> = (0..5000)
            .map(|i| Photon {
                p: Vec3::new(rng.gen(), rng.gen(), rng.gen()) * 2.0 - 1.0,
                wi: Vec3::Y,
                n: Vec3::Y,
                lambda_nm: 400.0 + i as f32 * 0.01,
                power: 1.0,
            })
            .collect();
        for radius in [0.01, 0.05, 0.2, 1.5] {
            let map = PhotonMap::build(photons.clone(), radius);
            let queries = [
                Vec3::ZERO,
                Vec3::splat(2.0 * radius),
                Vec3::new(0.3, -0.7, 0.1),
            ];
            for q in queries {
                let mut found: Vec<f32> = Vec::new();
                map.for_each_near(q, |ph, d2| {
                    assert!((d2 - (ph.p - q).length_squared()).abs() < 1e-6);
                    found.push(ph.lambda_nm);
                });
                let mut expected: Vec<f32> = photons
                    .iter()
                    .filter(|ph| (ph.p - q).length_squared() <= radius * radius)
                    .map(|ph| ph.lambda_nm)
                    .collect();
                found.sort_by(f32::total_cmp);
                expected.sort_by(f32::total_cmp);
                assert_eq!(found, expected, "radius {radius}, query {q}");
            }
        }
    }

    #[test]
    fn an_empty_map_finds_nothing() {
        let map = PhotonMap::build(Vec::new(), 0.1);
        map.for_each_near(Vec3::ZERO, |_, _| panic!("no photons"));
        assert!(map.into_buffer().is_empty());
    }
}
