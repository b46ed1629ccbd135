//! The layered material's random walk between its coat and its base
//! (`material::layered`): one walk's sampling of the coat and the base,
//! and the estimates of f, of sampling and of the pdf that the walks give.

use super::*;

/// A uniform number in [0, 1) from the walk's generator.
#[inline]
fn next(rng: &mut Pcg32) -> f32 {
    rng.gen::<f32>().min(1.0 - f32::EPSILON)
}

/// A generator seeded by two directions (or a direction and three
/// numbers): an evaluation at the same arguments repeats exactly.
fn seeded(a: Vec3, b: Vec4) -> Pcg32 {
    let mix = |h: u64, x: f32| {
        // SplitMix64's finaliser over the bits
        let mut z = h ^ (x.to_bits() as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let h1 = [a.x, a.y, a.z]
        .iter()
        .fold(0x853C_49E6_748F_EA9B, |h, &x| mix(h, x));
    let h2 = b
        .to_array()
        .iter()
        .fold(0xDA3E_39CB_94B9_5BDB, |h, &x| mix(h, x));
    Pcg32::new(h1, h2 | 1)
}

impl Walk<'_> {
    /// exp(−σ_a d / |cos θ|) across the coat along `w`.
    #[inline]
    fn transmittance(&self, w: Vec3) -> SampledSpectrum {
        if self.optical_depth.is_black() {
            return SampledSpectrum::ONE;
        }
        let tau = self.optical_depth.0 / w.z.abs().max(1e-4);
        SampledSpectrum(Vec4::from_array(tau.to_array().map(|t| (-t).exp())))
    }

    /// The coat's index ratio seen from above (n_coat / n_outside), per
    /// wavelength.
    #[inline]
    fn eta(&self) -> SampledSpectrum {
        SampledSpectrum(self.n_coat.0 / self.n_outside.0)
    }

    fn coat_split(&self, from_above: bool, cos: f32) -> Split {
        let (n_outside, n_coat) = (self.n_outside, self.n_coat);
        let point = (self.p_object, self.tex);
        self.layered
            .coat_split(from_above, cos, n_outside, n_coat, point, self.wl)
    }

    /// The coat's microfacets at the walk's point; `None` for a smooth coat.
    #[inline]
    fn coat_microfacets(&self) -> Option<TrowbridgeReitz> {
        self.layered.coat_roughness().map(|r| r.at(self.tex.uv))
    }

    /// The coat as a rough interface seen from `from_above`'s side (the
    /// frame flipped for below), restricted to `only`.
    fn rough_coat<'b>(
        &'b self,
        d: &'b TrowbridgeReitz,
        from_above: bool,
        only: Only,
    ) -> RoughInterface<'b, impl Fn(f32) -> Split + 'b> {
        let eta = self.eta().0.x;
        RoughInterface {
            d,
            eta: if from_above { eta } else { 1.0 / eta },
            split: move |cos_m| {
                let s = self.coat_split(from_above, cos_m);
                match only {
                    Only::Any => s,
                    Only::Reflection => Split {
                        reflect: s.reflect,
                        transmit: SampledSpectrum::ZERO,
                    },
                    Only::Transmission => Split {
                        reflect: SampledSpectrum::ZERO,
                        transmit: s.transmit,
                    },
                }
            },
            transmits: true,
        }
    }

    /// The rough coat's compensation for the light lost between its
    /// microfacets, seen from `wo` (above after flipping).
    fn coat_compensation(
        &self,
        d: &TrowbridgeReitz,
        wo: Vec3,
        from_above: bool,
    ) -> SampledSpectrum {
        let compensate = match &self.layered.coat {
            Coat::Dielectric(c) => c.multiple_scattering,
            Coat::Filmed(c) => c.multiple_scattering,
        };
        if !compensate {
            return SampledSpectrum::ONE;
        }
        let eta = if from_above {
            self.eta()
        } else {
            SampledSpectrum(Vec4::ONE / self.eta().0)
        };
        dielectric_factor(d, wo, eta)
    }

    /// The coat's f(wo, wi), either side (zero for a smooth coat).
    fn coat_f(&self, wo: Vec3, wi: Vec3) -> SampledSpectrum {
        let Some(d) = self.coat_microfacets() else {
            return SampledSpectrum::ZERO;
        };
        let above = wo.z > 0.0;
        let (wo, wi) = if above {
            (wo, wi)
        } else {
            (flip(wo), flip(wi))
        };
        let coat = self.rough_coat(&d, above, Only::Any);
        coat.f(wo, wi) * self.coat_compensation(&d, wo, above)
    }

    /// The density of [`Self::coat_sample`] drawing `wi` under `only`.
    fn coat_pdf(&self, wo: Vec3, wi: Vec3, only: Only) -> f32 {
        let Some(d) = self.coat_microfacets() else {
            return 0.0;
        };
        let above = wo.z > 0.0;
        let (wo, wi) = if above {
            (wo, wi)
        } else {
            (flip(wo), flip(wi))
        };
        let coat = self.rough_coat(&d, above, only);
        coat.pdf(wo, wi)
    }

    /// A direction drawn at the coat from `wo` (either side) under `only`.
    fn coat_sample(&self, wo: Vec3, only: Only, uc: f32, u: Vec2) -> Option<Step> {
        let above = wo.z > 0.0;
        let wo_up = if above { wo } else { flip(wo) };
        let back = |w: Vec3| if above { w } else { flip(w) };
        let Some(d) = self.coat_microfacets() else {
            return self
                .smooth_coat_sample(wo_up, above, only, uc)
                .map(|s| Step {
                    wi: back(s.wi),
                    ..s
                });
        };
        let (wi, _) = self.rough_coat(&d, above, only).sample(wo_up, uc, u)?;
        let f = self.rough_coat(&d, above, Only::Any).f(wo_up, wi)
            * self.coat_compensation(&d, wo_up, above);
        let pdf = self.rough_coat(&d, above, only).pdf(wo_up, wi);
        (pdf > 0.0 && pdf.is_finite()).then_some(Step {
            wi: back(wi),
            f,
            pdf,
        })
    }

    /// The smooth coat's mirror or refracted direction from `wo` (above,
    /// in the flipped frame for below).
    fn smooth_coat_sample(&self, wo: Vec3, above: bool, only: Only, uc: f32) -> Option<Step> {
        let s = self.coat_split(above, wo.z);
        let eta = if above {
            self.eta().0.x
        } else {
            1.0 / self.eta().0.x
        };
        let refracted = refract(wo, Vec3::Z, eta);
        let pr = if only == Only::Transmission {
            0.0
        } else {
            s.reflect.average()
        };
        let pt = match (only, refracted) {
            (Only::Reflection, _) | (_, None) => 0.0,
            _ => s.transmit.average(),
        };
        if pr + pt <= 0.0 {
            return None;
        }
        if uc * (pr + pt) < pr {
            let wi = Vec3::new(-wo.x, -wo.y, wo.z);
            return Some(Step {
                wi,
                f: s.reflect / wo.z,
                pdf: pr / (pr + pt),
            });
        }
        let wi = refracted?;
        Some(Step {
            wi,
            f: s.transmit / wi.z.abs().max(1e-6),
            pdf: pt / (pr + pt),
        })
    }

    /// The base's f(wo, wi), both in the coat above it.
    fn base_f(&self, wo: Vec3, wi: Vec3) -> SampledSpectrum {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return SampledSpectrum::ZERO;
        }
        match &self.layered.base {
            LayeredBase::Diffuse(m) => m.eval(self.tex, self.wl),
            LayeredBase::Conductor(c) => {
                let Some(d) = microfacets_at(&c.roughness, self.tex.uv) else {
                    return SampledSpectrum::ZERO;
                };
                match d.reflection(wo, wi) {
                    Some((f, cos_m)) => self.metal_f(c, &d, wo, cos_m) * f,
                    None => SampledSpectrum::ZERO,
                }
            }
        }
    }

    /// A rough metal base's Fresnel factor at the microfacet's cos, its
    /// compensation included.
    fn metal_f(&self, c: &Conductor, d: &TrowbridgeReitz, wo: Vec3, cos_m: f32) -> SampledSpectrum {
        let r = c.reflectance(cos_m, self.n_coat, self.wl);
        if !c.multiple_scattering {
            return r;
        }
        r * conductor_factor(d, wo, c.reflectance(1.0, self.n_coat, self.wl))
    }

    /// The density of [`Self::base_sample`] drawing `wi`.
    fn base_pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        match &self.layered.base {
            LayeredBase::Diffuse(_) => wi.z * FRAC_1_PI,
            LayeredBase::Conductor(c) => match microfacets_at(&c.roughness, self.tex.uv) {
                Some(d) => d.reflection_pdf(wo, wi),
                None => 0.0,
            },
        }
    }

    /// True if the base reflects as a mirror.
    fn base_specular(&self) -> bool {
        matches!(&self.layered.base, LayeredBase::Conductor(c) if c.roughness.is_none())
    }

    /// A direction drawn at the base from `wo` (in the coat above it).
    fn base_sample(&self, wo: Vec3, u: Vec2) -> Option<Step> {
        if wo.z <= 0.0 {
            return None;
        }
        match &self.layered.base {
            LayeredBase::Diffuse(m) => {
                let wi = cosine_hemisphere(u);
                (wi.z > 0.0).then(|| Step {
                    wi,
                    f: m.eval(self.tex, self.wl),
                    pdf: wi.z * FRAC_1_PI,
                })
            }
            LayeredBase::Conductor(c) => match microfacets_at(&c.roughness, self.tex.uv) {
                None => Some(Step {
                    wi: Vec3::new(-wo.x, -wo.y, wo.z),
                    f: c.reflectance(wo.z, self.n_coat, self.wl) / wo.z,
                    pdf: 1.0,
                }),
                Some(d) => {
                    let (wi, wm) = d.sample_reflection(wo, u)?;
                    let (f, _) = d.reflection(wo, wi)?;
                    let pdf = d.reflection_pdf(wo, wi);
                    (pdf > 0.0).then(|| Step {
                        wi,
                        f: self.metal_f(c, &d, wo, wo.dot(wm)) * f,
                        pdf,
                    })
                }
            },
        }
    }
}

impl Walk<'_> {
    /// f(wo, wi), sr⁻¹, both above the surface (local frame), estimated
    /// by the layered walk (pbrt-v4's `LayeredBxDF::f`).
    pub(super) fn f(&self, wo: Vec3, wi: Vec3) -> SampledSpectrum {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return SampledSpectrum::ZERO;
        }
        let n = self.layered.samples.max(1);
        let mut f = self.coat_f(wo, wi) * n as f32;
        let mut rng = seeded(wo, wi.extend(0.0));
        for _ in 0..n {
            f += self.walk_f(wo, wi, &mut rng);
        }
        f / n as f32
    }

    /// One walk's estimate of what enters from wo and leaves towards wi.
    fn walk_f(&self, wo: Vec3, wi: Vec3, rng: &mut Pcg32) -> SampledSpectrum {
        let mut f = SampledSpectrum::ZERO;
        let trans = Only::Transmission;
        let Some(wos) = self.coat_sample(wo, trans, next(rng), Vec2::new(next(rng), next(rng)))
        else {
            return f;
        };
        let Some(mut wis) = self.coat_sample(wi, trans, next(rng), Vec2::new(next(rng), next(rng)))
        else {
            return f;
        };
        let (coat_specular, base_specular) = (
            self.layered.coat_roughness().is_none(),
            self.base_specular(),
        );
        // What the coat passes from wi on along wis, f(wis, wi), as the
        // exit below evaluates it: a rough coat's f from inside, whose
        // compensation (a factor of the inside direction) makes it other
        // than the reverse refraction's; a smooth coat's by generalised
        // reciprocity, f(wi, wis) / η²
        wis.f = if coat_specular {
            let eta = self.eta().0;
            SampledSpectrum(wis.f.0 / (eta * eta))
        } else {
            self.coat_f(wis.wi, wi)
        };
        let mut beta = wos.weight();
        let mut w = wos.wi;
        let mut at_base = false;
        for depth in 0..self.layered.max_depth {
            if !roulette(&mut beta, depth, rng) {
                break;
            }
            // Across the coat to the other interface
            at_base = !at_base;
            beta *= self.transmittance(w);
            if !at_base {
                // Back at the coat: reflect inside it (the exit is counted
                // by next-event estimation from the base)
                let u = Vec2::new(next(rng), next(rng));
                let Some(bs) = self.coat_sample(-w, Only::Reflection, next(rng), u) else {
                    break;
                };
                beta *= bs.weight();
                w = bs.wi;
                continue;
            }
            // At the base: towards the refraction drawn from wi
            if !base_specular {
                let wt = if coat_specular {
                    1.0
                } else {
                    power_heuristic(wis.pdf, self.base_pdf(-w, -wis.wi))
                };
                f += beta
                    * self.base_f(-w, -wis.wi)
                    * self.transmittance(wis.wi)
                    * wis.f
                    * (wis.wi.z.abs() * wt / wis.pdf);
            }
            let Some(bs) = self.base_sample(-w, Vec2::new(next(rng), next(rng))) else {
                break;
            };
            beta *= bs.weight();
            w = bs.wi;
            // and through the coat along the base's own sample
            if !coat_specular {
                let f_exit = self.coat_f(-w, wi);
                if !f_exit.is_black() {
                    let wt = if base_specular {
                        1.0
                    } else {
                        power_heuristic(bs.pdf, self.coat_pdf(wi, -w, Only::Transmission))
                    };
                    f += beta * self.transmittance(w) * f_exit * wt;
                }
            }
        }
        f
    }

    /// A direction drawn by one walk from wo (above): the direction, the
    /// walk's f (sr⁻¹, without the last cos θ) and its density, and
    /// whether every step was specular. A smooth coat's own mirror
    /// reflection is left to the integrators' mirror ray.
    pub(super) fn sample(
        &self,
        wo: Vec3,
        uc: f32,
        u: Vec2,
    ) -> Option<(Vec3, SampledSpectrum, f32)> {
        let entry = if self.layered.coat_roughness().is_some() {
            Only::Any
        } else {
            Only::Transmission
        };
        let first = self.coat_sample(wo, entry, uc, u)?;
        if !first.crossed(wo) {
            return Some((first.wi, first.f, first.pdf));
        }
        let mut rng = seeded(wo, Vec4::new(uc, u.x, u.y, 1.0));
        let mut f = first.f * first.wi.z.abs();
        let mut pdf = first.pdf;
        let mut w = first.wi;
        let mut at_base = false;
        for depth in 0..self.layered.max_depth {
            let rr = f.max_value() / pdf;
            if depth > 3 && rr < 0.25 {
                let q = (1.0 - rr).max(0.0);
                if next(&mut rng) < q {
                    return None;
                }
                pdf *= 1.0 - q;
            }
            at_base = !at_base;
            f *= self.transmittance(w);
            let (uc, u) = (next(&mut rng), Vec2::new(next(&mut rng), next(&mut rng)));
            let bs = if at_base {
                self.base_sample(-w, u)?
            } else {
                self.coat_sample(-w, Only::Any, uc, u)?
            };
            f *= bs.f;
            pdf *= bs.pdf;
            if !at_base && bs.crossed(-w) {
                return Some((bs.wi, f, pdf));
            }
            f *= bs.wi.z.abs();
            w = bs.wi;
        }
        None
    }

    /// pbrt-v4's estimate of the density of [`Self::sample`] drawing `wi`:
    /// the coat's reflection and one transmission–reflection–transmission
    /// term per walk, mixed with the uniform density.
    pub(super) fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let n = self.layered.samples.max(1);
        let mut rng = seeded(wi, wo.extend(2.0));
        let mut sum = n as f32 * self.coat_pdf(wo, wi, Only::Reflection);
        let trans = Only::Transmission;
        for _ in 0..n {
            let wos = self.coat_sample(
                wo,
                trans,
                next(&mut rng),
                Vec2::new(next(&mut rng), next(&mut rng)),
            );
            let wis = self.coat_sample(
                wi,
                trans,
                next(&mut rng),
                Vec2::new(next(&mut rng), next(&mut rng)),
            );
            let (Some(wos), Some(wis)) = (wos, wis) else {
                continue;
            };
            if self.layered.coat_roughness().is_none() {
                sum += self.base_pdf(-wos.wi, -wis.wi);
                continue;
            }
            let Some(rs) = self.base_sample(-wos.wi, Vec2::new(next(&mut rng), next(&mut rng)))
            else {
                continue;
            };
            if self.base_specular() {
                sum += self.coat_pdf(-rs.wi, wi, Only::Any);
            } else {
                let r_pdf = self.base_pdf(-wos.wi, -wis.wi);
                sum += power_heuristic(wis.pdf, r_pdf) * r_pdf;
                let t_pdf = self.coat_pdf(-rs.wi, wi, Only::Any);
                sum += power_heuristic(rs.pdf, t_pdf) * t_pdf;
            }
        }
        0.1 / (4.0 * PI) + 0.9 * sum / n as f32
    }
}

/// Russian roulette on a walk's weight after three bounces (pbrt-v4's):
/// false where the walk ends.
#[inline]
fn roulette(beta: &mut SampledSpectrum, depth: u32, rng: &mut Pcg32) -> bool {
    let m = beta.max_value();
    if depth > 3 && m < 0.25 {
        let q = (1.0 - m).max(0.0);
        if next(rng) < q {
            return false;
        }
        *beta *= 1.0 / (1.0 - q);
    }
    !beta.is_black()
}
