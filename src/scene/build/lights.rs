//! `[background]` and `[[lights]]` checked and built.

use super::*;

/// The Sun's angular radius from 1 au, degrees: asin(R☉/au) with the IAU
/// 2015 nominal R☉ = 695 700 km (Resolution B3) and au = 149 597 870.7 km.
pub(super) const SUN_RADIUS_DEG: f64 = 0.26645;

pub(super) fn background(b: &BackgroundDef, ctx: &Context, path: &KeyPath) -> Result<Background> {
    let only = |allowed: &[&str]| -> Result<()> {
        let given = [
            ("spectrum", b.spectrum.is_some()),
            ("zenith", b.zenith.is_some()),
            ("horizon", b.horizon.is_some()),
            ("ground", b.ground.is_some()),
            ("sun", b.sun.is_some()),
            ("count", b.count.is_some()),
            ("radius_deg", b.radius_deg.is_some()),
            ("brightness", b.brightness.is_some()),
            ("seed", b.seed.is_some()),
            ("path", b.path.is_some()),
            ("scale", b.scale.is_some()),
            ("rotate", b.rotate.is_some()),
            ("sun_elevation_deg", b.sun_elevation_deg.is_some()),
            ("sun_azimuth_deg", b.sun_azimuth_deg.is_some()),
            ("turbidity", b.turbidity.is_some()),
            ("ground_albedo", b.ground_albedo.is_some()),
            ("sun_radius_deg", b.sun_radius_deg.is_some()),
        ];
        for (key, present) in given {
            if present && !allowed.contains(&key) {
                return Err(BuildError::new(
                    &path.key(key),
                    format!(
                        "not a key of a background of type \"{}\"; valid: {}",
                        b.kind.name(),
                        allowed.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    };
    let e = Role::Emission;
    match b.kind {
        BackgroundKind::Constant => {
            only(&["spectrum"])?;
            Ok(Background::Constant(opt_spectrum(
                &b.spectrum,
                0.0,
                e,
                ctx,
                &path.key("spectrum"),
            )?))
        }
        BackgroundKind::Sky => {
            only(&["zenith", "horizon", "ground", "sun"])?;
            let sun = match &b.sun {
                None => None,
                Some(s) => {
                    let at = path.key("sun");
                    let radius_deg = positive_f64(
                        s.radius_deg.unwrap_or(SUN_RADIUS_DEG),
                        &at.key("radius_deg"),
                    )?;
                    if radius_deg >= 90.0 {
                        return Err(BuildError::new(
                            &at.key("radius_deg"),
                            format!("must be below 90°, got {radius_deg}"),
                        ));
                    }
                    Some(Sun {
                        direction: unit(&s.direction, &at.key("direction"))?
                            .as_dvec3()
                            .normalize(),
                        cos_radius: radius_deg.to_radians().cos(),
                        radiance: spectrum(&s.spectrum, e, ctx, &at.key("spectrum"))?,
                    })
                }
            };
            Ok(Background::Sky {
                zenith: opt_spectrum(&b.zenith, 0.0, e, ctx, &path.key("zenith"))?,
                horizon: opt_spectrum(&b.horizon, 0.0, e, ctx, &path.key("horizon"))?,
                ground: opt_spectrum(&b.ground, 0.0, e, ctx, &path.key("ground"))?,
                sun,
            })
        }
        BackgroundKind::Envmap => {
            only(&["path", "scale", "rotate"])?;
            super::envmap::envmap(b, ctx, path)
        }
        BackgroundKind::SkyModel => {
            only(&[
                "sun_elevation_deg",
                "sun_azimuth_deg",
                "turbidity",
                "ground_albedo",
                "sun_radius_deg",
            ])?;
            super::envmap::sky_model(b, path)
        }
        BackgroundKind::Stars => {
            only(&["count", "radius_deg", "brightness", "seed"])?;
            let count = b.count.unwrap_or(20_000);
            if !(1..=100_000_000).contains(&count) {
                return Err(BuildError::new(
                    &path.key("count"),
                    format!("must be from 1 to 100000000 stars, got {count}"),
                ));
            }
            let radius_deg = positive_f64(b.radius_deg.unwrap_or(0.05), &path.key("radius_deg"))?;
            let field = StarField::new(
                count as u32,
                radius_deg.to_radians(),
                positive_f64(b.brightness.unwrap_or(1.0), &path.key("brightness"))?,
                b.seed.unwrap_or(0) as u64,
            );
            let peak = field.peak_radiance();
            if peak.is_nan() || peak > MAX_EMISSION as f64 {
                let most = MAX_EMISSION as f64 / (peak / b.brightness.unwrap_or(1.0));
                return Err(BuildError::new(
                    &path.key("brightness"),
                    too_bright(&format!(
                        "the brightest stars (100 × brightness at 555 nm, up to 3.02 times \
                         more at 360 nm) reach {peak:.3e}, so brightness must be at most {most:.3e}"
                    )),
                ));
            }
            // Each star must fit in its cell (see scene/stars.rs)
            let cell_deg = (4.0 * std::f64::consts::PI / field.count() as f64)
                .sqrt()
                .to_degrees();
            if radius_deg > 0.25 * cell_deg {
                return Err(BuildError::new(
                    &path.key("radius_deg"),
                    format!(
                        "{radius_deg}° is too wide for {} stars: at most a quarter of their \
                         spacing, {:.4}°",
                        field.count(),
                        0.25 * cell_deg
                    ),
                ));
            }
            Ok(Background::Stars(field))
        }
    }
}

pub(super) fn light(l: &LightDef, ctx: &Context, path: &KeyPath) -> Result<Light> {
    let e = Role::Emission;
    Ok(match l {
        LightDef::Point {
            position,
            spectrum: s,
        } => Light::Point {
            position: vec3(position, &path.key("position"))?,
            intensity: spectrum(s, e, ctx, &path.key("spectrum"))?,
        },
        LightDef::Spot {
            position,
            direction,
            cone_angle_deg,
            falloff_deg,
            spectrum: s,
        } => {
            let axis = unit(direction, &path.key("direction"))?;
            let cone = match cone_angle_deg {
                Some(v) => finite(*v, &path.key("cone_angle_deg"))?,
                None => 30.0,
            };
            if !(cone > 0.0 && cone < 180.0) {
                return Err(BuildError::new(
                    &path.key("cone_angle_deg"),
                    format!(
                        "must be a half-angle in (0, 180) degrees, got {}",
                        shown(cone_angle_deg.unwrap_or(30.0))
                    ),
                ));
            }
            let falloff = match falloff_deg {
                Some(v) => finite(*v, &path.key("falloff_deg"))?,
                None => 5f32.min(cone),
            };
            if !(0.0..=cone).contains(&falloff) {
                return Err(BuildError::new(
                    &path.key("falloff_deg"),
                    format!("must be from 0 to cone_angle_deg = {cone} degrees, got {falloff}"),
                ));
            }
            Light::Spot {
                position: vec3(position, &path.key("position"))?,
                axis,
                cos_total: cone.to_radians().cos(),
                cos_falloff_start: (cone - falloff).to_radians().cos(),
                intensity: spectrum(s, e, ctx, &path.key("spectrum"))?,
            }
        }
        LightDef::Beam {
            center,
            direction,
            radius,
            spectrum: s,
        } => Light::Beam {
            center: vec3(center, &path.key("center"))?,
            direction: unit(direction, &path.key("direction"))?,
            radius: positive(*radius, &path.key("radius"))?,
            irradiance: spectrum(s, e, ctx, &path.key("spectrum"))?,
        },
        LightDef::Directional {
            direction,
            spectrum: s,
        } => {
            let d = vec3(direction, &path.key("direction"))?;
            if d.length_squared() == 0.0 {
                return Err(BuildError::new(&path.key("direction"), "must not be zero"));
            }
            Light::Directional {
                to_light: -d.normalize(),
                irradiance: spectrum(s, e, ctx, &path.key("spectrum"))?,
            }
        }
        LightDef::Sphere {
            center,
            radius,
            spectrum: s,
        } => Light::Sphere {
            center: vec3(center, &path.key("center"))?,
            radius: sphere_radius(*radius, &Transform::IDENTITY, &path.key("radius"))?,
            radiance: spectrum(s, e, ctx, &path.key("spectrum"))?,
        },
        LightDef::Ambient { spectrum: s } => Light::Ambient {
            radiance: spectrum(s, e, ctx, &path.key("spectrum"))?,
        },
    })
}
