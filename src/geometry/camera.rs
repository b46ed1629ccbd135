//! Pinhole perspective and orthographic cameras.
//!
//! Both are placed by `position`, `look_at` and `up` (a "look-at" transform,
//! pbrt-v4 §3.9.5), in the right-handed, y-up world. The camera frame is
//! `forward = normalize(look_at − position)`, `right = normalize(forward ×
//! up)`, `up' = right × forward`; with the default `up = +y` and a camera
//! looking down −z, `right` is +x.
//!
//! Film coordinates are continuous pixel positions: `(0, 0)` is the top-left
//! corner of the image, `x` grows to the right and `y` downwards, and pixel
//! `(i, j)` covers `[i, i+1) × [j, j+1)`, so its centre is `(i + ½, j + ½)`.
//! The vertical extent of the image is fixed (by the field of view or the
//! height) and the horizontal one follows from `aspect = width / height`.

use glam::Vec3;

use super::{GeometryError, Ray};

/// Smallest `sin` of the angle between `up` and the view direction accepted
/// (about 0.006°); closer to parallel, `right = forward × up` is noise.
const MIN_SIN_UP_VIEW: f32 = 1e-4;

/// A camera that turns film positions into primary rays.
#[derive(Debug, Clone, PartialEq)]
pub enum Camera {
    /// A pinhole camera with a vertical field of view.
    Perspective(PerspectiveCamera),
    /// Parallel rays through a rectangle of given height.
    Orthographic(OrthographicCamera),
}

/// A validated pinhole camera (build with [`Camera::perspective`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PerspectiveCamera {
    basis: Basis,
    fov_y_deg: f32,
    /// `tan(fov_y / 2)`: half the image height at unit distance.
    tan_half_fov: f32,
}

/// A validated orthographic camera (build with [`Camera::orthographic`]).
#[derive(Debug, Clone, PartialEq)]
pub struct OrthographicCamera {
    basis: Basis,
    height_m: f32,
}

/// The camera placement and its orthonormal frame.
#[derive(Debug, Clone, PartialEq)]
struct Basis {
    position: Vec3,
    look_at: Vec3,
    up_arg: Vec3,
    forward: Vec3,
    right: Vec3,
    up_cam: Vec3,
}

impl Basis {
    /// Validates the placement and builds the frame.
    fn new(position: Vec3, look_at: Vec3, up: Vec3) -> Result<Basis, GeometryError> {
        if !(position.is_finite() && look_at.is_finite() && up.is_finite()) {
            return Err(GeometryError::CameraNonFinite);
        }
        let forward = (look_at - position).normalize_or_zero();
        if forward == Vec3::ZERO {
            return Err(GeometryError::CameraLookAtIsPosition { look_at });
        }
        let right = forward.cross(up.normalize_or_zero());
        if right.length() < MIN_SIN_UP_VIEW {
            return Err(GeometryError::CameraUpParallel {
                up,
                view_dir: forward,
            });
        }
        let right = right.normalize();
        Ok(Basis {
            position,
            look_at,
            up_arg: up,
            forward,
            right,
            up_cam: right.cross(forward),
        })
    }
}

/// Film position to normalised device coordinates in `[-1, 1]²` (y up) and
/// the aspect ratio; zero image sizes are treated as 1 pixel.
#[inline]
fn ndc(film_x: f32, film_y: f32, width: u32, height: u32) -> (f32, f32, f32) {
    let (w, h) = (width.max(1) as f32, height.max(1) as f32);
    (2.0 * film_x / w - 1.0, 1.0 - 2.0 * film_y / h, w / h)
}

impl Camera {
    /// A pinhole camera at `position` (metres) looking at `look_at`, with
    /// `up` fixing the roll and `fov_y_deg` the full vertical field of view.
    ///
    /// Errors: [`GeometryError::CameraNonFinite`],
    /// [`GeometryError::CameraLookAtIsPosition`],
    /// [`GeometryError::CameraUpParallel`] (also for a zero `up`), and
    /// [`GeometryError::CameraFov`] unless `0 < fov_y_deg < 180`.
    pub fn perspective(
        position: Vec3,
        look_at: Vec3,
        up: Vec3,
        fov_y_deg: f32,
    ) -> Result<Camera, GeometryError> {
        if !(fov_y_deg > 0.0 && fov_y_deg < 180.0) {
            return Err(GeometryError::CameraFov { fov_y_deg });
        }
        Ok(Camera::Perspective(PerspectiveCamera {
            basis: Basis::new(position, look_at, up)?,
            fov_y_deg,
            tan_half_fov: (0.5 * fov_y_deg).to_radians().tan(),
        }))
    }

    /// An orthographic camera at `position` looking at `look_at`, whose view
    /// is `height_m` metres tall (and `height_m · aspect` wide), centred on
    /// the view axis.
    ///
    /// Errors: as [`Camera::perspective`] for the placement, and
    /// [`GeometryError::CameraHeight`] unless `height_m` is finite and > 0.
    pub fn orthographic(
        position: Vec3,
        look_at: Vec3,
        up: Vec3,
        height_m: f32,
    ) -> Result<Camera, GeometryError> {
        if !(height_m.is_finite() && height_m > 0.0) {
            return Err(GeometryError::CameraHeight { height_m });
        }
        Ok(Camera::Orthographic(OrthographicCamera {
            basis: Basis::new(position, look_at, up)?,
            height_m,
        }))
    }

    /// The primary ray through film position `(film_x, film_y)` (pixels,
    /// from the top-left corner, y down) of a `width × height` image. The
    /// direction is unit length. Perspective rays start at the camera
    /// position; orthographic rays start on the plane through the position
    /// perpendicular to the view direction, all with the view direction.
    pub fn generate_ray(&self, film_x: f32, film_y: f32, width: u32, height: u32) -> Ray {
        let (x, y, aspect) = ndc(film_x, film_y, width, height);
        match self {
            Camera::Perspective(cam) => {
                let b = &cam.basis;
                let s = cam.tan_half_fov;
                let dir = b.forward + (x * aspect * s) * b.right + (y * s) * b.up_cam;
                Ray::new(b.position, dir.normalize())
            }
            Camera::Orthographic(cam) => {
                let b = &cam.basis;
                let half = 0.5 * cam.height_m;
                let origin = b.position + (x * aspect * half) * b.right + (y * half) * b.up_cam;
                Ray::new(origin, b.forward)
            }
        }
    }

    /// ∂p/∂x and ∂p/∂y (m per pixel, x right and y down) at a surface
    /// point `p` of unit normal `n` seen by this camera in an image
    /// `height` pixels tall (the width follows by the square pixels): where the rays through the neighbouring pixels meet
    /// the tangent plane at `p`, to first order (Igehy 1999, "Tracing Ray
    /// Differentials"). For a camera ray it is the ray's own differential;
    /// newton uses it at every hit, as pbrt-v4's
    /// `Camera::Approximate_dp_dxy` does for rays without differentials
    /// (§10.1.1), which takes reflection and refraction for straight sight.
    /// With d = p − o the sight line and o_x the offset between
    /// neighbouring pixels' rays where they reach p's depth,
    /// ∂p/∂x = o_x − d (n·o_x)/(n·d). Zero behind a pinhole; at grazing
    /// sight (|n·d| < 10⁻⁶ |d|) as at 10⁻⁶.
    pub fn dp_dxy(&self, p: Vec3, n: Vec3, height: u32) -> (Vec3, Vec3) {
        let h = height.max(1) as f32;
        let (b, d, pitch) = match self {
            Camera::Perspective(cam) => {
                let b = &cam.basis;
                let d = p - b.position;
                // One pixel is 2 tan(fov/2)/H of the depth along the view
                (b, d, 2.0 * cam.tan_half_fov / h * d.dot(b.forward))
            }
            Camera::Orthographic(cam) => (&cam.basis, cam.basis.forward, cam.height_m / h),
        };
        if pitch.is_nan() || pitch <= 0.0 {
            return (Vec3::ZERO, Vec3::ZERO);
        }
        let floor = 1e-6 * d.length();
        let nd = n.dot(d);
        let nd = if nd.abs() < floor { floor } else { nd };
        let onto_plane = |o: Vec3| o - d * (n.dot(o) / nd);
        (onto_plane(b.right * pitch), onto_plane(-b.up_cam * pitch))
    }

    fn basis(&self) -> &Basis {
        match self {
            Camera::Perspective(cam) => &cam.basis,
            Camera::Orthographic(cam) => &cam.basis,
        }
    }

    /// Camera position, metres.
    pub fn position(&self) -> Vec3 {
        self.basis().position
    }

    /// The point looked at, metres.
    pub fn look_at(&self) -> Vec3 {
        self.basis().look_at
    }

    /// The up vector as given.
    pub fn up(&self) -> Vec3 {
        self.basis().up_arg
    }

    /// Unit view direction, `normalize(look_at − position)`.
    pub fn forward(&self) -> Vec3 {
        self.basis().forward
    }
}

impl PerspectiveCamera {
    /// Full vertical field of view, degrees.
    pub fn fov_y_deg(&self) -> f32 {
        self.fov_y_deg
    }
}

impl OrthographicCamera {
    /// Height of the view, metres.
    pub fn height_m(&self) -> f32 {
        self.height_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn angle_deg(a: Vec3, b: Vec3) -> f32 {
        a.normalize()
            .dot(b.normalize())
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees()
    }

    #[test]
    fn centre_ray_points_at_look_at() {
        let pos = Vec3::new(0.0, 1.0, -5.0);
        let look = Vec3::new(0.3, 0.8, 0.0);
        let cam = Camera::perspective(pos, look, Vec3::Y, 40.0).unwrap();
        let ray = cam.generate_ray(320.0, 200.0, 640, 400);
        assert_eq!(ray.origin, pos);
        assert!((ray.dir - (look - pos).normalize()).length() < 1e-6);
    }

    #[test]
    fn edges_are_at_the_field_of_view() {
        let cam = Camera::perspective(Vec3::ZERO, -Vec3::Z, Vec3::Y, 40.0).unwrap();
        let (w, h) = (640, 400);
        // Top edge: fov/2 above the axis
        let top = cam.generate_ray(320.0, 0.0, w, h);
        assert!((angle_deg(top.dir, -Vec3::Z) - 20.0).abs() < 1e-3);
        assert!(top.dir.y > 0.0);
        // Left edge: atan(aspect · tan(fov/2)) to the left (−x)
        let left = cam.generate_ray(0.0, 200.0, w, h);
        let expected = (1.6 * 20f32.to_radians().tan()).atan().to_degrees();
        assert!((angle_deg(left.dir, -Vec3::Z) - expected).abs() < 1e-3);
        assert!(left.dir.x < 0.0);
        // Bottom-right pixel centre: right and down
        let br = cam.generate_ray(639.5, 399.5, w, h);
        assert!(br.dir.x > 0.0 && br.dir.y < 0.0);
        assert!((br.dir.length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn orthographic_rays_are_parallel_and_span_the_height() {
        let cam = Camera::orthographic(
            Vec3::new(0.0, 2.0, 10.0),
            Vec3::new(0.0, 2.0, 0.0),
            Vec3::Y,
            3.0,
        )
        .unwrap();
        let (w, h) = (300, 200);
        let centre = cam.generate_ray(150.0, 100.0, w, h);
        assert!((centre.origin - Vec3::new(0.0, 2.0, 10.0)).length() < 1e-6);
        for (x, y) in [(0.0, 0.0), (299.0, 13.0), (77.0, 200.0)] {
            assert_eq!(cam.generate_ray(x, y, w, h).dir, -Vec3::Z);
        }
        // Top-left corner: half the height up, half the width (aspect 1.5) left
        let corner = cam.generate_ray(0.0, 0.0, w, h);
        assert!((corner.origin - Vec3::new(-2.25, 3.5, 10.0)).length() < 1e-5);
    }

    /// Where the rays through `(x, y)` and its neighbours one pixel right
    /// and down meet the plane through `p` of normal `n`.
    fn neighbours_on_plane(cam: &Camera, (x, y): (f32, f32), p: Vec3, n: Vec3) -> [Vec3; 3] {
        let meet = |fx: f32, fy: f32| {
            let r = cam.generate_ray(fx, fy, 640, 400);
            r.origin + r.dir * ((p - r.origin).dot(n) / r.dir.dot(n))
        };
        [meet(x, y), meet(x + 1.0, y), meet(x, y + 1.0)]
    }

    #[test]
    fn the_footprint_is_where_the_neighbouring_pixels_rays_land() {
        // On an oblique plane, ∂p/∂x and ∂p/∂y are the steps between the
        // points where the rays through neighbouring pixels meet it, to
        // first order: the rays change little over one pixel of 640, so
        // the second-order term is under 1 % of a step
        let n = Vec3::new(0.3, 1.0, 0.2).normalize();
        let perspective =
            Camera::perspective(Vec3::new(0.0, 2.0, 6.0), Vec3::ZERO, Vec3::Y, 40.0).unwrap();
        let orthographic =
            Camera::orthographic(Vec3::new(0.0, 2.0, 6.0), Vec3::ZERO, Vec3::Y, 3.0).unwrap();
        for cam in [perspective, orthographic] {
            for pixel in [(320.0, 200.0), (50.5, 350.5), (600.0, 150.0)] {
                let [p, px, py] = neighbours_on_plane(&cam, pixel, Vec3::ZERO, n);
                let (dpdx, dpdy) = cam.dp_dxy(p, n, 400);
                for (step, d) in [(px - p, dpdx), (py - p, dpdy)] {
                    assert!((step - d).length() < 0.01 * step.length(), "{step} {d}");
                }
            }
        }
        // Behind a pinhole there is no footprint
        let behind = Vec3::new(0.0, 2.0, 9.0);
        let cam = Camera::perspective(Vec3::new(0.0, 2.0, 6.0), Vec3::ZERO, Vec3::Y, 40.0);
        assert_eq!(
            cam.unwrap().dp_dxy(behind, n, 400),
            (Vec3::ZERO, Vec3::ZERO)
        );
    }

    #[test]
    fn invalid_cameras_are_errors() {
        let p = Vec3::new(1.0, 2.0, 3.0);
        assert!(matches!(
            Camera::perspective(p, p, Vec3::Y, 40.0),
            Err(GeometryError::CameraLookAtIsPosition { .. })
        ));
        assert!(matches!(
            Camera::perspective(Vec3::ZERO, Vec3::new(0.0, 5.0, 0.0), Vec3::Y, 40.0),
            Err(GeometryError::CameraUpParallel { .. })
        ));
        assert!(matches!(
            Camera::orthographic(Vec3::ZERO, Vec3::Z, Vec3::ZERO, 1.0),
            Err(GeometryError::CameraUpParallel { .. })
        ));
        for fov in [0.0, 180.0, -10.0, f32::NAN] {
            assert!(matches!(
                Camera::perspective(Vec3::ZERO, Vec3::Z, Vec3::Y, fov),
                Err(GeometryError::CameraFov { .. })
            ));
        }
        for height in [0.0, -1.0, f32::INFINITY] {
            assert!(matches!(
                Camera::orthographic(Vec3::ZERO, Vec3::Z, Vec3::Y, height),
                Err(GeometryError::CameraHeight { .. })
            ));
        }
        assert_eq!(
            Camera::perspective(Vec3::NAN, Vec3::Z, Vec3::Y, 40.0),
            Err(GeometryError::CameraNonFinite)
        );
        // Zero-sized images do not panic
        let cam = Camera::perspective(Vec3::ZERO, Vec3::Z, Vec3::Y, 40.0).unwrap();
        assert!(cam.generate_ray(0.0, 0.0, 0, 0).dir.is_finite());
    }
}
