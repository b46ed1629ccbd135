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
//! Profiles give n as a function of a height: over flat ground the height
//! is y (the mirage case), and the horizontal part of T is conserved
//! exactly (the ray equation's x and z components have ∂n/∂x = ∂n/∂z = 0),
//! which is Snell's law n cos(elevation) = const for a stratified medium;
//! over a planet it is the distance from its centre less its radius, and
//! n |r × dr/ds| is conserved (Bouguer's formula, Born & Wolf §3.2.1,
//! eq. 15). The tests check both. Air's own profile ([`IndexProfile::Air`])
//! depends on the wavelength too: each wavelength follows its own curve.
//! Everything is f64: a kilometre of ray bent by 10⁻⁴ per metre has to
//! keep millimetres.

use super::air::AirColumn;
use glam::DVec3;

/// The wavelength at which [`IndexProfile::n`] and [`IndexProfile::dn_dy`]
/// evaluate a dispersive profile (for checks and reports), nm.
pub const REFERENCE_LAMBDA_NM: f64 = 550.0;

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
    /// Dry air of a temperature profile in hydrostatic equilibrium, n(h, λ)
    /// from Ciddor's standard air scaled by density ([`super::air`]), with
    /// Rayleigh extinction along the ray if `rayleigh`.
    Air {
        /// Temperature and pressure with height.
        column: Box<AirColumn>,
        /// Whether rays lose light to Rayleigh scattering.
        rayleigh: bool,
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
    /// Whether n depends on the wavelength (then each wavelength follows its
    /// own curve).
    pub fn is_dispersive(&self) -> bool {
        matches!(self, IndexProfile::Air { .. })
    }

    /// n at height `h` and wavelength `lambda_nm`.
    pub fn n_at(&self, h: f64, lambda_nm: f64) -> f64 {
        Field::new(self, Stratification::Flat, lambda_nm)
            .n_slope(h)
            .0
    }

    /// For an air profile that scatters, its column, whose number density
    /// N(h) makes the extinction coefficient β = σ(λ) N (m⁻¹, σ from
    /// [`super::air::rayleigh_cross_section_m2`]). `None` for a profile
    /// without extinction.
    pub fn scattering_column(&self) -> Option<&AirColumn> {
        match self {
            IndexProfile::Air {
                column,
                rayleigh: true,
            } => Some(column),
            _ => None,
        }
    }

    /// n at height `y` (a dispersive profile at [`REFERENCE_LAMBDA_NM`]).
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
            IndexProfile::Air { .. } => self.n_at(y, REFERENCE_LAMBDA_NM),
        }
    }

    /// dn/dy at height `y`, m⁻¹ (a dispersive profile at
    /// [`REFERENCE_LAMBDA_NM`]).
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
            IndexProfile::Air { .. } => {
                Field::new(self, Stratification::Flat, REFERENCE_LAMBDA_NM)
                    .n_slope(y)
                    .1
            }
        }
    }
}

/// What a profile's height is measured from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stratification {
    /// Flat ground: the height is y.
    Flat,
    /// A planet: the height is the distance from `center` less `radius`,
    /// and the surface, height 0, is solid.
    Spherical {
        /// The planet's centre, m.
        center: DVec3,
        /// Its radius, m.
        radius: f64,
    },
}

impl Stratification {
    /// The height of `p`, m.
    #[inline]
    pub fn height(&self, p: DVec3) -> f64 {
        match *self {
            Stratification::Flat => p.y,
            Stratification::Spherical { center, radius } => (p - center).length() - radius,
        }
    }

    /// The unit vector up at `p` (the direction in which the height grows).
    #[inline]
    pub fn up(&self, p: DVec3) -> DVec3 {
        match *self {
            Stratification::Flat => DVec3::Y,
            Stratification::Spherical { center, .. } => (p - center).normalize(),
        }
    }
}

/// An index of refraction through space, as the integrators see it.
pub trait IndexField {
    /// n and ∇n (m⁻¹) at `p`.
    fn n_grad(&self, p: DVec3) -> (f64, DVec3);
    /// n at height `h` (for the layered model, whose layers are flat).
    fn n_height(&self, h: f64) -> f64;
}

/// A bare profile is a field over flat ground, the same at every
/// wavelength ([`REFERENCE_LAMBDA_NM`] for a dispersive one).
impl IndexField for IndexProfile {
    #[inline]
    fn n_grad(&self, p: DVec3) -> (f64, DVec3) {
        (self.n(p.y), DVec3::new(0.0, self.dn_dy(p.y), 0.0))
    }

    fn n_height(&self, h: f64) -> f64 {
        self.n(h)
    }
}

/// A profile over its ground at one wavelength.
#[derive(Clone, Copy, Debug)]
pub struct Field<'a> {
    /// n(h, λ).
    pub profile: &'a IndexProfile,
    /// How the height is measured.
    pub shape: Stratification,
    /// The wavelength, nm.
    pub lambda_nm: f64,
    /// For an air profile, n_s − 1 of standard air at `lambda_nm` (worked
    /// out once per ray, not per step).
    standard_refractivity: f64,
}

impl<'a> Field<'a> {
    /// `profile` over `shape` at `lambda_nm`.
    pub fn new(profile: &'a IndexProfile, shape: Stratification, lambda_nm: f64) -> Self {
        let standard_refractivity = match profile {
            IndexProfile::Air { .. } => super::air::standard_refractivity(lambda_nm),
            _ => 0.0,
        };
        Self {
            profile,
            shape,
            lambda_nm,
            standard_refractivity,
        }
    }

    /// n and dn/dh (m⁻¹) at height `h`: for air, Ciddor's n_s − 1 at the
    /// field's wavelength times the column's density ratio and its slope.
    #[inline]
    fn n_slope(&self, h: f64) -> (f64, f64) {
        match self.profile {
            IndexProfile::Air { column, .. } => {
                let (ratio, slope) = column.density_ratio(h);
                (
                    1.0 + self.standard_refractivity * ratio,
                    self.standard_refractivity * slope,
                )
            }
            profile => (profile.n(h), profile.dn_dy(h)),
        }
    }
}

impl IndexField for Field<'_> {
    #[inline]
    fn n_grad(&self, p: DVec3) -> (f64, DVec3) {
        let (n, dn_dh) = self.n_slope(self.shape.height(p));
        (n, dn_dh * self.shape.up(p))
    }

    fn n_height(&self, h: f64) -> f64 {
        self.n_slope(h).0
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
    /// n(h, λ).
    pub profile: IndexProfile,
    /// Flat ground or a planet.
    pub shape: Stratification,
    /// The integrator.
    pub curve: Curve,
    /// Above this height, going up, rays go straight (the index is taken
    /// as constant there), m.
    pub top: f64,
    /// Rays go straight after this much curved path, m.
    pub max_length: f64,
    /// Radiance of the planet's surface where a ray meets it (with
    /// [`Stratification::Spherical`]).
    pub ground: crate::spectrum::Spectrum,
}

impl Atmosphere {
    /// Follows the ray from `start` at wavelength `lambda_nm`, calling
    /// `visit(from, to)` for every straight piece, until `visit` returns
    /// `false`, the ray climbs above [`Atmosphere::top`], or it has gone
    /// [`Atmosphere::max_length`]. Returns the last state, from which the
    /// ray continues straight.
    pub fn trace(
        &self,
        start: RayState,
        lambda_nm: f64,
        mut visit: impl FnMut(&RayState, &RayState) -> bool,
    ) -> RayState {
        let (top, shape) = (self.top, self.shape);
        let leaving =
            move |s: &RayState| shape.height(s.p) > top && s.dir.dot(shape.up(s.p)) >= 0.0;
        let mut go_on = |a: &RayState, b: &RayState| visit(a, b) && !leaving(b);
        if leaving(&start) {
            return start;
        }
        let field = Field::new(&self.profile, shape, lambda_nm);
        match self.curve {
            Curve::Adaptive { tolerance } => {
                trace_adaptive(&field, start, self.max_length, tolerance, &mut go_on).0
            }
            Curve::Layered { layer } => {
                trace_layered(&field, start, self.max_length, layer, &mut go_on)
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
fn derivative(field: &impl IndexField, p: DVec3, t: DVec3) -> (DVec3, DVec3) {
    let (n, grad) = field.n_grad(p);
    (t / n, grad)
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
    field: &impl IndexField,
    start: RayState,
    max_length: f64,
    tol: f64,
    mut visit: impl FnMut(&RayState, &RayState) -> bool,
) -> (RayState, TraceStats) {
    let mut stats = TraceStats::default();
    let mut p = start.p;
    let mut t = start.dir.normalize() * field.n_grad(start.p).0;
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
            (kp[stage], kt[stage]) = derivative(field, p + h * dp, t + h * dt);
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
        // The error estimate cannot fall below the rounding of the position
        // itself: a tolerance under a few dozen ulps of |p| (1.5e-14 m at
        // 1 m, 1.5e-8 m at 1000 km) is met at that floor instead, or the
        // steps would shrink to nothing chasing rounding noise
        let tol = tol.max(64.0 * f64::EPSILON * p.abs().max_element());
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
    field: &impl IndexField,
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
    let n_of = |k: f64| field.n_height((k + 0.5) * layer);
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
mod tests;
