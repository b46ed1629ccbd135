//! Rays in a medium whose index of refraction varies continuously: the ray
//! equation of geometrical optics (Born & Wolf, *Principles of Optics*,
//! 7th ed., §3.2.1, eq. 2),
//!
//! d/ds (n dr/ds) = ∇n,
//!
//! with s the arc length. With the optical direction T = n dr/ds it is the
//! first-order system dr/ds = T/n, dT/ds = ∇n, which [`trace_adaptive`]
//! integrates by the Dormand–Prince 5(4) pair with error control (Hairer,
//! Nørsett & Wanner, *Solving ODEs I*, §II.5, Table 5.2; the step-size rule
//! of §II.4, eq. 4.13). [`trace_layered`] is the lecture's piecewise model
//! for comparison: the medium cut into horizontal layers of constant index,
//! Snell's law (or total internal reflection) at every boundary.
//!
//! Profiles are vertical (n depends on the height y alone, the mirage case):
//! then the horizontal part of T is conserved exactly (the ray equation's
//! x and z components have ∂n/∂x = ∂n/∂z = 0), which is Snell's law
//! n cos(elevation) = const for a stratified medium, and the tests check it.
//! Everything is f64: a kilometre of ray bent by 10⁻⁴ per metre has to
//! keep millimetres.

use glam::DVec3;

/// How the index varies with the height y (metres).
#[derive(Clone, Debug, PartialEq)]
pub enum IndexProfile {
    /// n(y) = n0 + g (y − y0): a linear gradient g (m⁻¹).
    Linear {
        /// Index at `y0`.
        n0: f64,
        /// Reference height, m.
        y0: f64,
        /// dn/dy, m⁻¹.
        gradient: f64,
    },
    /// n²(y) = n0² + k (y − y0): rays are exact parabolas (see
    /// [`parabola_height`]).
    LinearSquared {
        /// Index at `y0`.
        n0: f64,
        /// Reference height, m.
        y0: f64,
        /// d(n²)/dy, m⁻¹.
        k: f64,
    },
    /// n(y) = n∞ + Δn exp(−(y − y0)/H): an exponential layer of scale
    /// height H on top of an index n∞. Δn > 0 is an atmosphere (n∞ = 1,
    /// H ≈ 8 km) or cold air over the sea (a superior mirage); Δn < 0 is
    /// hot air over a road (an inferior mirage).
    Exponential {
        /// Index far above the layer.
        n_inf: f64,
        /// Excess of the index at `y0` over `n_inf`.
        delta: f64,
        /// Reference height, m.
        y0: f64,
        /// Scale height H, m.
        scale_height: f64,
    },
    /// A temperature inversion: n = n_above + (n_below − n_above) ·
    /// (1 − tanh((y − height)/w))/2, cold dense air below a warm layer at
    /// `height`, the change spread over about ±w. Rays that meet the layer
    /// at less than the critical angle (cos θ_c = n_above/n_below) are bent
    /// back down: the duct of a superior mirage (Fata Morgana).
    Inversion {
        /// Index well below the layer.
        n_below: f64,
        /// Index well above it.
        n_above: f64,
        /// Height of the layer's middle, m.
        height: f64,
        /// Half-thickness w of the layer, m.
        width: f64,
    },
    /// n(h) from a table (a sounding), linear between the points and
    /// constant beyond the first and last.
    Tabulated {
        /// Heights, m, strictly increasing (at least two).
        heights: Vec<f64>,
        /// n at each height.
        values: Vec<f64>,
    },
}

/// The table interval [h_i, h_{i+1}] that holds `y` (clamped to the ends)
/// and the fraction of the way through it.
fn table_at(heights: &[f64], y: f64) -> (usize, f64) {
    let last = heights.len() - 2;
    let i = heights
        .partition_point(|&h| h <= y)
        .saturating_sub(1)
        .min(last);
    let f = ((y - heights[i]) / (heights[i + 1] - heights[i])).clamp(0.0, 1.0);
    (i, f)
}

impl IndexProfile {
    /// n at height `y`.
    pub fn n(&self, y: f64) -> f64 {
        match *self {
            IndexProfile::Linear { n0, y0, gradient } => n0 + gradient * (y - y0),
            IndexProfile::LinearSquared { n0, y0, k } => (n0 * n0 + k * (y - y0)).sqrt(),
            IndexProfile::Exponential {
                n_inf,
                delta,
                y0,
                scale_height,
            } => n_inf + delta * (-(y - y0) / scale_height).exp(),
            IndexProfile::Inversion {
                n_below,
                n_above,
                height,
                width,
            } => n_above + (n_below - n_above) * 0.5 * (1.0 - ((y - height) / width).tanh()),
            IndexProfile::Tabulated {
                ref heights,
                ref values,
            } => {
                let (i, f) = table_at(heights, y);
                values[i] + f * (values[i + 1] - values[i])
            }
        }
    }

    /// dn/dy at height `y`, m⁻¹.
    pub fn dn_dy(&self, y: f64) -> f64 {
        match *self {
            IndexProfile::Linear { gradient, .. } => gradient,
            IndexProfile::LinearSquared { k, .. } => 0.5 * k / self.n(y),
            IndexProfile::Exponential {
                delta,
                y0,
                scale_height,
                ..
            } => -delta / scale_height * (-(y - y0) / scale_height).exp(),
            IndexProfile::Inversion {
                n_below,
                n_above,
                height,
                width,
            } => {
                // d/dy tanh(x) = sech²(x) = 1 − tanh²(x)
                let t = ((y - height) / width).tanh();
                -(n_below - n_above) * 0.5 * (1.0 - t * t) / width
            }
            IndexProfile::Tabulated {
                ref heights,
                ref values,
            } => {
                if y < heights[0] || y > heights[heights.len() - 1] {
                    return 0.0;
                }
                let (i, _) = table_at(heights, y);
                (values[i + 1] - values[i]) / (heights[i + 1] - heights[i])
            }
        }
    }
}

/// How a scene's curved rays are integrated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Curve {
    /// [`trace_adaptive`] with this tolerance, m.
    Adaptive {
        /// Largest local position error per step, m.
        tolerance: f64,
    },
    /// [`trace_layered`] with layers this thick, m.
    Layered {
        /// Layer thickness, m.
        layer: f64,
    },
}

/// A scene's atmosphere: the index profile of the air around the objects
/// and how rays through it are followed.
#[derive(Clone, Debug, PartialEq)]
pub struct Atmosphere {
    /// n(y).
    pub profile: IndexProfile,
    /// The integrator.
    pub curve: Curve,
    /// Above this height, going up, rays go straight (the index is taken
    /// as constant there), m.
    pub top: f64,
    /// Rays go straight after this much curved path, m.
    pub max_length: f64,
}

impl Atmosphere {
    /// Follows the ray from `start`, calling `visit(from, to)` for every
    /// straight piece, until `visit` returns `false`, the ray climbs above
    /// [`Atmosphere::top`], or it has gone [`Atmosphere::max_length`].
    /// Returns the last state, from which the ray continues straight.
    pub fn trace(
        &self,
        start: RayState,
        mut visit: impl FnMut(&RayState, &RayState) -> bool,
    ) -> RayState {
        let top = self.top;
        let mut go_on =
            |a: &RayState, b: &RayState| visit(a, b) && !(b.p.y > top && b.dir.y >= 0.0);
        if start.p.y > top && start.dir.y >= 0.0 {
            return start;
        }
        match self.curve {
            Curve::Adaptive { tolerance } => {
                trace_adaptive(&self.profile, start, self.max_length, tolerance, &mut go_on).0
            }
            Curve::Layered { layer } => {
                trace_layered(&self.profile, start, self.max_length, layer, &mut go_on)
            }
        }
    }
}

/// A point of a curved ray: position (m) and unit direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayState {
    /// Position, m.
    pub p: DVec3,
    /// Unit tangent dr/ds.
    pub dir: DVec3,
}

/// What [`trace_adaptive`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TraceStats {
    /// Steps accepted.
    pub accepted: u32,
    /// Steps rejected (their error was above the tolerance) and retried
    /// shorter.
    pub rejected: u32,
}

/// The right-hand side of the ray equation for the state (r, T).
#[inline]
fn derivative(profile: &IndexProfile, p: DVec3, t: DVec3) -> (DVec3, DVec3) {
    (t / profile.n(p.y), DVec3::new(0.0, profile.dn_dy(p.y), 0.0))
}

// Dormand–Prince 5(4) coefficients (Hairer, Nørsett & Wanner, Table 5.2);
// the nodes c are not needed: the system does not depend on s.
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fourth-order weights, for the error estimate.
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// Integrates the ray from `start` through `profile` with error control:
/// every accepted step's local error in position is below `tol` metres
/// (the difference of the fifth- and fourth-order solutions, Dormand &
/// Prince 1980). After every accepted step `visit(from, to)` is called with
/// the segment's ends (for intersecting the scene along the curve, a
/// straight chord per step); it returns `false` to stop. The ray also stops
/// after `max_length` metres of arc.
///
/// Returns the last state and the step counts.
pub fn trace_adaptive(
    profile: &IndexProfile,
    start: RayState,
    max_length: f64,
    tol: f64,
    mut visit: impl FnMut(&RayState, &RayState) -> bool,
) -> (RayState, TraceStats) {
    let mut stats = TraceStats::default();
    let mut p = start.p;
    let mut t = start.dir.normalize() * profile.n(start.p.y);
    let mut s = 0.0;
    // A first step of a metre, corrected by the controller at once
    let mut h: f64 = 1.0f64.min(max_length);
    while s < max_length && h > 0.0 {
        h = h.min(max_length - s);
        let mut kp = [DVec3::ZERO; 7];
        let mut kt = [DVec3::ZERO; 7];
        for stage in 0..7 {
            let mut dp = DVec3::ZERO;
            let mut dt = DVec3::ZERO;
            for j in 0..stage {
                dp += A[stage][j] * kp[j];
                dt += A[stage][j] * kt[j];
            }
            (kp[stage], kt[stage]) = derivative(profile, p + h * dp, t + h * dt);
        }
        let (mut p5, mut t5, mut p4) = (p, t, p);
        for stage in 0..7 {
            // The fifth-order weights are A's last row (the pair is "first
            // same as last"), with 0 for the seventh stage
            let b5 = if stage < 6 { A[6][stage] } else { 0.0 };
            p5 += h * b5 * kp[stage];
            t5 += h * b5 * kt[stage];
            p4 += h * B4[stage] * kp[stage];
        }
        let error = (p5 - p4).length();
        if error <= tol || h < 1e-9 {
            let from = RayState {
                p,
                dir: t.normalize(),
            };
            // T is not rescaled to |T| = n(r): the drift is within the
            // error control, and rescaling would break the exact
            // conservation of T's horizontal part (∂n/∂x = ∂n/∂z = 0 makes
            // every stage's dT/ds vertical)
            t = t5;
            p = p5;
            s += h;
            stats.accepted += 1;
            let to = RayState {
                p,
                dir: t.normalize(),
            };
            if !visit(&from, &to) {
                break;
            }
        } else {
            stats.rejected += 1;
        }
        // Step-size rule for a fifth-order local error (safety 0.9, the
        // change limited to [0.2, 5])
        let factor = if error == 0.0 {
            5.0
        } else {
            (0.9 * (tol / error).powf(0.2)).clamp(0.2, 5.0)
        };
        h *= factor;
    }
    (
        RayState {
            p,
            dir: t.normalize(),
        },
        stats,
    )
}

/// The lecture's piecewise model: the medium is cut into horizontal layers
/// `layer` metres thick, each of the index at its middle height; the ray
/// goes straight inside a layer and at every boundary is refracted by
/// Snell's law, or reflected where it meets the boundary beyond the
/// critical angle (that is how the layered model turns a mirage ray).
/// `visit` gets every straight segment, as in [`trace_adaptive`]. Stops
/// after `max_length` metres.
pub fn trace_layered(
    profile: &IndexProfile,
    start: RayState,
    max_length: f64,
    layer: f64,
    mut visit: impl FnMut(&RayState, &RayState) -> bool,
) -> RayState {
    let mut state = RayState {
        p: start.p,
        dir: start.dir.normalize(),
    };
    let layer_of = |y: f64| (y / layer).floor();
    let n_of = |k: f64| profile.n((k + 0.5) * layer);
    let mut k = layer_of(state.p.y);
    let mut s = 0.0;
    while s < max_length {
        let d = state.dir;
        // Distance to the layer's top or bottom boundary
        let to_boundary = if d.y > 0.0 {
            ((k + 1.0) * layer - state.p.y) / d.y
        } else if d.y < 0.0 {
            (k * layer - state.p.y) / d.y
        } else {
            f64::INFINITY
        };
        let step = to_boundary.max(0.0).min(max_length - s);
        let next = RayState {
            p: state.p + d * step,
            dir: d,
        };
        s += step;
        if !visit(&state, &next) || s >= max_length {
            return next;
        }
        // Cross into the next layer, or reflect back
        let k_next = if d.y > 0.0 { k + 1.0 } else { k - 1.0 };
        let (n1, n2) = (n_of(k), n_of(k_next));
        // Snell for a horizontal boundary: the horizontal part of n·d is kept
        let horizontal = DVec3::new(d.x, 0.0, d.z) * n1;
        let h2 = horizontal.length_squared();
        if h2 < n2 * n2 {
            let vertical = (n2 * n2 - h2).sqrt().copysign(d.y);
            state = RayState {
                p: next.p,
                dir: (horizontal + DVec3::new(0.0, vertical, 0.0)) / n2,
            };
            k = k_next;
        } else {
            // Total internal reflection at the boundary
            state = RayState {
                p: next.p,
                dir: DVec3::new(d.x, -d.y, d.z),
            };
        }
    }
    state
}

/// The exact ray of an [`IndexProfile::LinearSquared`] medium, launched from
/// `start` in the x–y plane: with dτ = ds/n the ray equation becomes
/// d²r/dτ² = ½∇(n²) = (0, k/2, 0) (Born & Wolf §3.2.1 with n² linear), so
/// x = x0 + Tx τ and y = y0 + Ty τ + (k/4) τ², T = n0 dir at the start:
/// the height at horizontal position `x` is a parabola in x.
pub fn parabola_height(n_start: f64, k: f64, start: RayState, x: f64) -> f64 {
    let t = start.dir.normalize() * n_start;
    let tau = (x - start.p.x) / t.x;
    start.p.y + t.y * tau + 0.25 * k * tau * tau
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hot road: n² grows with height (the air is coolest on top), so a
    /// ray launched slightly downwards turns up again: the inferior mirage.
    /// n ≈ 1.000 27 at ground level, dn/dy ≈ 1.5e-5 m⁻¹ over the hot layer
    /// (a few kelvin per metre; Edlén's dn/dT ≈ −1e-6 K⁻¹).
    fn road() -> (IndexProfile, f64, f64) {
        let n0: f64 = 1.000_27;
        let k = 2.0 * n0 * 1.5e-5;
        (IndexProfile::LinearSquared { n0, y0: 0.0, k }, n0, k)
    }

    fn launch(elevation_deg: f64) -> RayState {
        let e = elevation_deg.to_radians();
        RayState {
            p: DVec3::new(0.0, 1.5, 0.0),
            dir: DVec3::new(e.cos(), e.sin(), 0.0),
        }
    }

    #[test]
    fn an_adaptive_ray_follows_the_exact_parabola() {
        // 1 km through the road's air at a tolerance of 1e-6 m per step: the
        // ray dips, turns at the parabola's vertex and climbs, on the closed
        // form to 1e-6 m at every step's end
        let (profile, _, k) = road();
        let start = launch(-0.25);
        let n_start = profile.n(start.p.y);
        let t = start.dir * n_start;
        // The vertex: dy/dτ = Ty + (k/2)τ = 0 at τ* = −2Ty/k, y* = y0 − Ty²/k
        let tau = -2.0 * t.y / k;
        let (x_vertex, y_vertex) = (t.x * tau, 1.5 - t.y * t.y / k);
        assert!(y_vertex > 0.0 && x_vertex < 1000.0);
        let (mut worst, mut turned_at) = (0.0f64, None);
        let (end, stats) = trace_adaptive(&profile, start, 1000.0, 1e-6, |from, to| {
            let exact = parabola_height(n_start, k, start, to.p.x);
            worst = worst.max((to.p.y - exact).abs());
            if from.dir.y < 0.0 && to.dir.y >= 0.0 {
                turned_at = Some((from.p.x, to.p.x));
            }
            true
        });
        assert!(worst < 1e-6, "{worst} m after {stats:?}");
        let (a, b) = turned_at.expect("the ray turns up");
        assert!(
            a <= x_vertex && x_vertex <= b,
            "vertex at {x_vertex} m, turned in [{a}, {b}]"
        );
        assert!(end.dir.y > 0.0 && end.p.y > 1.5);
    }

    #[test]
    fn the_adaptive_ray_converges_as_its_tolerance_shrinks() {
        // A thin layer of steep gradient (no closed form): n falls with
        // height by 1.9e-4 per metre at the ground, decaying over 1.5 m; a
        // ray launched 1° up from 1.5 m, its end point after 300 m of arc
        // against a run at 1e-12 m per step (measured: 5e-4, 1e-5, 2e-8,
        // 1e-9 m at the four tolerances)
        let profile = IndexProfile::Exponential {
            n_inf: 1.0,
            delta: 2.9e-4,
            y0: 0.0,
            scale_height: 1.5,
        };
        let start = launch(1.0);
        let end = |tol| trace_adaptive(&profile, start, 300.0, tol, |_, _| true).0.p;
        let reference = end(1e-12);
        let errors: Vec<f64> = [1e-2, 1e-4, 1e-6, 1e-8]
            .iter()
            .map(|&tol| (end(tol) - reference).length())
            .collect();
        for w in errors.windows(2) {
            assert!(w[1] < w[0], "{errors:?}");
        }
        assert!(errors[3] < 1e-6, "{errors:?}");
    }

    #[test]
    fn dn_dy_is_the_derivative_of_n() {
        let profiles = [
            IndexProfile::Linear {
                n0: 1.0003,
                y0: 1.0,
                gradient: -4e-6,
            },
            IndexProfile::LinearSquared {
                n0: 1.0003,
                y0: 0.0,
                k: 3e-5,
            },
            IndexProfile::Exponential {
                n_inf: 1.0,
                delta: 2.9e-4,
                y0: 0.0,
                scale_height: 8000.0,
            },
            IndexProfile::Inversion {
                n_below: 1.00029,
                n_above: 1.00028,
                height: 30.0,
                width: 3.0,
            },
        ];
        for p in &profiles {
            for y in [0.0, 1.0, 25.0, 30.0, 33.0, 500.0] {
                let h = 1e-3;
                let numeric = (p.n(y + h) - p.n(y - h)) / (2.0 * h);
                assert!(
                    (p.dn_dy(y) - numeric).abs() < 1e-12,
                    "{p:?} at {y}: {}",
                    p.dn_dy(y)
                );
            }
        }
    }

    #[test]
    fn a_tabulated_profile_is_linear_between_its_points() {
        let table = IndexProfile::Tabulated {
            heights: vec![0.0, 10.0, 30.0],
            values: vec![1.0003, 1.0002, 1.0001],
        };
        assert!((table.n(5.0) - 1.00025).abs() < 1e-15);
        assert!((table.n(20.0) - 1.00015).abs() < 1e-15);
        // Constant beyond the ends, where n is flat
        assert_eq!((table.n(-3.0), table.n(99.0)), (1.0003, 1.0001));
        assert_eq!((table.dn_dy(-3.0), table.dn_dy(99.0)), (0.0, 0.0));
        assert!((table.dn_dy(25.0) + 5e-6).abs() < 1e-18);
        // A table of a linear profile traces the linear profile's ray
        let linear = IndexProfile::Linear {
            n0: 1.0003,
            y0: 0.0,
            gradient: -1e-5,
        };
        let sampled = IndexProfile::Tabulated {
            heights: vec![-100.0, 0.0, 100.0],
            values: vec![linear.n(-100.0), linear.n(0.0), linear.n(100.0)],
        };
        let start = launch(0.3);
        let a = trace_adaptive(&linear, start, 3000.0, 1e-9, |_, _| true).0;
        let b = trace_adaptive(&sampled, start, 3000.0, 1e-9, |_, _| true).0;
        assert!((a.p - b.p).length() < 1e-6, "{:?} {:?}", a.p, b.p);
    }

    #[test]
    fn an_inversion_layer_ducts_rays_under_its_critical_angle() {
        // Cold air below 30 m, warmer above (Δn = 1e-5, about 11 K): a ray
        // from 2 m climbing at less than θ_c, cos θ_c = n_above/n(2 m),
        // turns under the layer and comes back down; a steeper one escapes
        let profile = IndexProfile::Inversion {
            n_below: 1.000_29,
            n_above: 1.000_28,
            height: 30.0,
            width: 3.0,
        };
        let critical = (1.000_28 / profile.n(2.0)).acos().to_degrees();
        for (factor, ducted) in [(0.9, true), (0.98, true), (1.02, false), (1.2, false)] {
            let mut start = launch(critical * factor);
            start.p.y = 2.0;
            let (end, _) = trace_adaptive(&profile, start, 40_000.0, 1e-6, |_, to| to.p.y > 0.0);
            if ducted {
                assert!(end.p.y <= 0.0 && end.dir.y < 0.0, "{factor}: {end:?}");
            } else {
                assert!(end.p.y > 40.0 && end.dir.y > 0.0, "{factor}: {end:?}");
            }
        }
    }

    #[test]
    fn snells_invariant_is_kept_in_a_stratified_medium() {
        // n cos(elevation) = n · dir_x is the same all along the ray, for
        // the integrated path and for the layered model
        let profile = IndexProfile::Linear {
            n0: 1.000_29,
            y0: 0.0,
            gradient: -4e-6,
        };
        let start = launch(3.0);
        let invariant = profile.n(start.p.y) * start.dir.x;
        let mut worst: f64 = 0.0;
        trace_adaptive(&profile, start, 2000.0, 1e-8, |_, to| {
            worst = worst.max((profile.n(to.p.y) * to.dir.x - invariant).abs());
            true
        });
        assert!(worst < 1e-12, "adaptive: {worst}");
        let mut worst_layered: f64 = 0.0;
        let layer = 0.5;
        trace_layered(&profile, start, 2000.0, layer, |from, _| {
            let k = (from.p.y / layer).floor();
            let n = profile.n((k + 0.5) * layer);
            // At the start the ray is inside its first layer with its own
            // direction; the invariant there uses that layer's index
            worst_layered = worst_layered.max((n * from.dir.x - invariant).abs());
            true
        });
        // The layered model uses each layer's mid-height index, so its
        // invariant is the first layer's: off by at most half a layer's
        // change in n (|g| · layer / 2 = 1e-6)
        assert!(worst_layered < 1.1e-6, "layered: {worst_layered}");
    }

    #[test]
    fn thinner_layers_approach_the_integrated_ray() {
        let (profile, ..) = road();
        let start = launch(-0.25);
        let (end, _) = trace_adaptive(&profile, start, 800.0, 1e-10, |_, _| true);
        let errors: Vec<f64> = [0.2, 0.02, 0.002]
            .iter()
            .map(|&layer| {
                // Compare heights where the exact ray ends
                let mut y_at = f64::NAN;
                trace_layered(&profile, start, 900.0, layer, |from, to| {
                    if from.p.x <= end.p.x && to.p.x >= end.p.x {
                        let f = (end.p.x - from.p.x) / (to.p.x - from.p.x);
                        y_at = from.p.y + f * (to.p.y - from.p.y);
                    }
                    true
                });
                (y_at - end.p.y).abs()
            })
            .collect();
        for w in errors.windows(2) {
            assert!(w[1] < w[0], "{errors:?}");
        }
        // Measured 0.79, 0.48, 0.048 m: the layered ray turns by total
        // reflection at a boundary up to a layer away from the smooth
        // turning height, which converges slowly
        assert!(errors[2] < errors[0] / 4.0, "{errors:?}");
    }
}
