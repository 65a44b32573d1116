//! Hydrodynamic forces (Kerner, part 2): what acts when the hull moves relative to the water.
//!
//! Every term uses the velocity of the hull **relative to the water**. At the centroid `cᵢ`
//! of a submerged triangle (relative to the centre of mass `G`, world orientation):
//!
//! `vᵢ = v_G + ω × cᵢ − u(G + cᵢ)`
//!
//! with `u` the water's velocity there (current plus wave orbital velocity). The solver asks
//! the water for `u` once per vertex of the triangles that touch the water
//! ([`WaterSurface::velocity_at`]) and interpolates it
//! linearly (barycentric weights) over each hull triangle, the same linearisation it makes
//! of the surface; water whose velocity is the same everywhere
//! ([`WaterSurface::uniform_velocity`]: still water, a uniform current) skips the query.
//! For the whole-body terms, `v_rel = v_G − u(G)`.
//!
//! [`WaterSurface::velocity_at`]: crate::water::WaterSurface::velocity_at
//! [`WaterSurface::uniform_velocity`]: crate::water::WaterSurface::uniform_velocity
//!
//! | term | formula | source |
//! | --- | --- | --- |
//! | [`Damping`] | `F = −r (C_L1 + C_L2 ‖v_rel‖) v_rel`, `τ = −r (C_R1 + C_R2 ‖ω‖) ω`, `r` = wetted / hull area | the seed paper's stabiliser, Kerner |
//! | [`ViscousResistance`] | `Fᵢ = −½ ρ C_F Aᵢ ‖vᵢ‖ v_t,ᵢ`, `v_t,ᵢ = vᵢ − (vᵢ·n)n` the tangential velocity (continuous as it goes to zero; `‖vᵢ‖² t̂ᵢ` along a flow tangent to the face); `C_F = 0.075/(log₁₀ Rn − 2)²`, `Rn = ‖v_rel‖ L / ν`, `L` the wetted surface's extent along `v_rel` | ITTC 1957, Kerner |
//! | [`PressureDrag`] | faces moving into the water (`cos θᵢ = v̂ᵢ·n > 0`): `Fᵢ = −(C_PD1 s + C_PD2 s²) Aᵢ (cos θᵢ)^f_P n`, `s = ‖vᵢ‖/v_r` | Kerner |
//! | [`Suction`] | faces moving away (`cos θᵢ < 0`): `Fᵢ = +(C_SD1 s + C_SD2 s²) Aᵢ ‖cos θᵢ‖^f_S n` | Kerner |
//! | [`Slamming`] | per hull triangle entering the water: `F = −clamp(Γ/Γ_max, 0, 1)^p cos θ · F_stop · v̂` | Kerner, units fixed |
//! | [`AirResistance`] | dry faces facing the apparent wind: `Fᵢ = −½ ρ_air C_air ‖wᵢ‖² ŵᵢ · max(0, n·ŵᵢ) A_dry,i = −½ ρ_air C_air max(0, n·wᵢ) A_dry,i wᵢ`, `wᵢ = v_G + ω × rᵢ − wind` at the dry part's centroid `rᵢ` | drag equation |
//!
//! ## Energy
//!
//! Every term is dissipative against the relative velocity: `Fᵢ·vᵢ ≤ 0` for each triangle.
//! Viscous: `Fᵢ·vᵢ = −½ρ C_F Aᵢ |vᵢ| |v_t|²`. Pressure drag: `−(…) Aᵢ cos^{f_P} θ |vᵢ| cos θ`.
//! Suction acts *along* the outward normal of a face that moves away from the water, which is
//! again against that face's normal velocity: `Fᵢ·vᵢ = (…) Aᵢ |cos θ|^{f_S} |vᵢ| cos θ < 0`;
//! its magnitude is bounded by `(C_SD1 s + C_SD2 s²) Aᵢ`. Slamming acts against the
//! velocity it is computed from, and air against each face's apparent wind
//! (`Fᵢ·wᵢ = −½ ρ_air C_air max(0, n·wᵢ) A |wᵢ|² ≤ 0`), so the air's power relative to the
//! air, `F·(v_G − wind) + τ·ω`, is never positive, spins included. In a uniform current the body-level power of each term,
//! `F·v_rel + τ·ω`, is the sum of these and so is never positive.
//!
//! ## Slamming, with the units made right
//!
//! For each hull triangle `i` the solver computes the swept-volume rate of its submerged part,
//! `Qᵢ = Σ A_p (v_p · n)` over its pieces (m³/s, positive when pushing into the water), and
//! keeps its value low-pass filtered over the stopping time `τ_stop`,
//! `Q̄ᵢ ← Q̄ᵢ + β (Qᵢ − Q̄ᵢ)` with `β = 1 − e^(−Δt/τ_stop)`, from one step to the next
//! ([`StepBuffers::previous_flux`](crate::StepBuffers::previous_flux)). Its pseudo-acceleration
//! is the rate of change of `Qᵢ` per unit area, `Γᵢ = β (Qᵢ − Q̄ᵢ) / (Aᵢ Δt)` (m/s², `Aᵢ` the
//! whole triangle's area, `Q̄ᵢ` the filtered value before this step): for a face entering
//! steadily it is `dQᵢ/dt / Aᵢ`; for a flat face wetted at once at speed `v` it is the
//! step's mean of `v/τ_stop · e^(−t/τ_stop)`, so the slam lasts about `τ_stop` whatever the
//! step. (Kerner's per-step difference `ΔQᵢ/(Aᵢ Δt)` made the force grow with the step rate:
//! 12 N at 1/30 s and 194 N at 1/120 s for one flat entry.) Kerner's "stopping force"
//! `F_stop = m |v| (2 A_sub / S)` is a momentum as printed (kg·m/s); hull divides it by
//! `τ_stop`: `F_stop = m |v̄ᵢ| (2 A_sub,i / S) / τ_stop`, the force that stops the triangle's
//! share of the body's momentum in `τ_stop`. The defaults, `τ_stop = 0.05 s`,
//! `Γ_max = 60 m/s²` (the full force for a flat face entering at `Γ_max τ_stop = 3 m/s`) and
//! `p = 2`, take a third of a flat box's momentum at a 3 m/s entry and under 2 % at 0.5 m/s
//! (tests/hydrodynamics.rs). The force acts at the centroid of the triangle's submerged part,
//! against its mean
//! velocity `v̄ᵢ`, only when `Γᵢ > 0` and the face moves into the water (`cos θ > 0`).

use nalgebra::Vector3;

use crate::Real;
use crate::blocks::TriangleBlock;
use crate::error::StepError;
use crate::forces::{ForceKind, Wrench};
use crate::lanes::{CutTriangle, CutTriangles, LANES, LaneEntry, LaneKind, SubmergedLanes, sum_lanes};
use crate::pass::PassVisitor;

/// The seed paper's stabiliser: linear and quadratic damping of the body's translation and
/// rotation, scaled by the submerged-area ratio `r`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damping<T> {
    /// `C_L1`, N·s/m. Raise it if the hull bobs on the water like a spring.
    pub linear: T,
    /// `C_L2`, N·s²/m². Raise it to damp fast motion more than slow.
    pub linear_quadratic: T,
    /// `C_R1`, N·m·s. Raise it if the hull rocks for too long.
    pub angular: T,
    /// `C_R2`, N·m·s². Raise it to stop fast spins.
    pub angular_quadratic: T,
}

impl<T: Real> Damping<T> {
    /// Damping that, fully submerged, would take a body of `mass` (kg) and moment of inertia
    /// `inertia` (kg·m², a representative value) `decay_time` seconds to lose a factor `e`
    /// of a small velocity: `C_L1 = m/τ`, `C_R1 = I/τ`, no quadratic terms.
    pub fn from_decay_time(mass: T, inertia: T, decay_time: T) -> Self {
        Self {
            linear: mass / decay_time,
            linear_quadratic: T::zero(),
            angular: inertia / decay_time,
            angular_quadratic: T::zero(),
        }
    }
}

/// Skin friction on the wetted surface (ITTC 1957 friction line).
///
/// The Reynolds length `L` is the extent of the wetted surface along the relative flow at
/// the centre of mass: the largest minus the smallest `d · x` over the submerged pieces'
/// corners, `d = v_rel / ‖v_rel‖`. For a usual hull, whose widest section is at the
/// waterline, that is the waterline length along the motion (the sources' `L_WL`); unlike
/// it, it stays defined, and continuous, as a body goes fully under water.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViscousResistance<T> {
    /// Kinematic viscosity `ν`, m²/s (1.05e-6: sea water near 15 °C; 1.14e-6 fresh).
    /// Raising it lowers `Rn` and so raises `C_F`.
    pub kinematic_viscosity: T,
    /// Form factor `k`: the friction is `(1 + k) C_F` (0 for a flat plate; 0.1–0.3 for hulls).
    pub form_factor: T,
    /// Smallest Reynolds number used, because the ITTC line has a pole at `Rn = 100`
    /// (default 1e3, where `C_F = 0.075`).
    pub min_reynolds: T,
}

/// Pressure on faces moving through the water: drag on faces pushing into it
/// ([`PressureDrag`]), suction on faces pulling away from it ([`Suction`]). The magnitude is
/// `(C₁ s + C₂ s²) A |cos θ|^f` with `s = |v| / v_r`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FacePressure<T> {
    /// `C_PD1` / `C_SD1`, N/m² (pressure at `|v| = v_r`). Raise it for more at low speed.
    pub linear: T,
    /// `C_PD2` / `C_SD2`, N/m². Raise it for more at high speed (planing hulls want less drag).
    pub quadratic: T,
    /// Falloff power `f_P` / `f_S` on `|cos θ|`: lower spreads the force onto oblique faces.
    pub falloff: T,
    /// Reference speed `v_r`, m/s (a constant: the Unity tutorial set it to the current speed,
    /// which removes the speed dependence).
    pub reference_speed: T,
}

impl<T: Real> FacePressure<T> {
    /// `(C₁ s + C₂ s²) A |cos θ|^f`, N, for a face of `area` (m²) moving at `speed` (m/s)
    /// with `abs_cos = |cos θ|`.
    #[inline(always)]
    pub fn magnitude(&self, speed: T, area: T, abs_cos: T) -> T {
        self.magnitude_scaled(speed / self.reference_speed, area, abs_cos)
    }

    /// [`FacePressure::magnitude`] with `s = ‖v‖ / v_r` given.
    #[inline(always)]
    pub(crate) fn magnitude_scaled(&self, s: T, area: T, abs_cos: T) -> T {
        (self.linear * s + self.quadratic * s * s) * area * falloff_pow(abs_cos, self.falloff)
    }
}

/// Pressure drag on faces moving into the water (`cos θ > 0`), along `−n`.
pub type PressureDrag<T> = FacePressure<T>;

/// Suction on faces moving away from the water (`cos θ < 0`), along `+n`.
pub type Suction<T> = FacePressure<T>;

/// The stopping force on faces slamming into the water.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slamming<T> {
    /// `Γ_max`, m/s²: the pseudo-acceleration at which the full stopping force acts. Lower it
    /// for harder slams at lower entry speeds.
    pub max_acceleration: T,
    /// `p ≥ 2`: how sharply the force ramps up with `Γ/Γ_max`. Raise it to keep small
    /// entries soft.
    pub power: T,
    /// `τ_stop`, s: the slam's duration and the time it stops the face's share of momentum
    /// in (see the module docs). Lower it for shorter, harder slams.
    pub stopping_time: T,
}

/// Air drag on the dry part of the hull.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AirResistance<T: nalgebra::Scalar> {
    /// Air density `ρ_air`, kg/m³ (1.225 at sea level, 15 °C).
    pub density: T,
    /// Drag coefficient `C_air` (0.6–1.1 for boats). Raise it for boxy superstructures.
    pub coefficient: T,
    /// Wind velocity, world frame, m/s.
    pub wind: Vector3<T>,
}

/// The radiation term's switch and scales. The added-mass and wave-damping matrices are the
/// body's own ([`RadiationCoefficients`](crate::radiation::RadiationCoefficients), given
/// to the integrator adapter with the body); these scale them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Radiation<T> {
    /// Multiplies the body's added-mass matrix (1 by default; ≥ 0).
    pub added_mass_scale: T,
    /// Multiplies the body's wave-damping matrix (1 by default; ≥ 0).
    pub damping_scale: T,
}

/// Which hydrodynamic forces act, and their coefficients. `None` switches a term off.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydrodynamicParams<T: nalgebra::Scalar> {
    /// Off by default: its coefficients are absolute (N·s/m, N·m·s), so they depend on the
    /// body's mass and size; see [`Damping::from_decay_time`].
    pub damping: Option<Damping<T>>,
    /// Skin friction; default ν = 1.05e-6 m²/s, k = 0, Rn ≥ 1e3.
    pub viscous: Option<ViscousResistance<T>>,
    /// Default `C_PD1 = 0` (Kerner's 100 N/m² stood in for the wave damping that radiation
    /// models), `C_PD2 = 100 N/m²`, `f_P = 0.5`, `v_r = 1 m/s`.
    pub pressure_drag: Option<PressureDrag<T>>,
    /// Default `C_SD1 = 0` (as pressure drag's), `C_SD2 = 100 N/m²`, `f_S = 0.5`, `v_r = 1 m/s`.
    pub suction: Option<Suction<T>>,
    /// Default `Γ_max = 60 m/s²`, `p = 2`, `τ_stop = 0.05 s`.
    pub slamming: Option<Slamming<T>>,
    /// Default `ρ_air = 1.225 kg/m³`, `C_air = 0.8`, no wind.
    pub air: Option<AirResistance<T>>,
    /// On by default, both scales 1: the body's radiation coefficients, where it has them,
    /// act as given (hull-rapier's `FloatingBody::radiation`).
    pub radiation: Option<Radiation<T>>,
}

impl<T: Real> Default for HydrodynamicParams<T> {
    /// Every term on with its documented default, except damping (see its field).
    fn default() -> Self {
        Self {
            damping: None,
            viscous: Some(ViscousResistance {
                kinematic_viscosity: T::lit(1.05e-6),
                form_factor: T::zero(),
                min_reynolds: T::lit(1e3),
            }),
            // The linear parts are zero: at the low speeds where they dominate, they stood
            // in for the wave damping that radiation now models (a double count otherwise:
            // tests/radiation.rs, the Python potential-flow tests).
            pressure_drag: Some(PressureDrag {
                linear: T::zero(),
                quadratic: T::lit(100.0),
                falloff: T::lit(0.5),
                reference_speed: T::one(),
            }),
            suction: Some(Suction {
                linear: T::zero(),
                quadratic: T::lit(100.0),
                falloff: T::lit(0.5),
                reference_speed: T::one(),
            }),
            slamming: Some(Slamming {
                max_acceleration: T::lit(60.0),
                power: T::lit(2.0),
                stopping_time: T::lit(0.05),
            }),
            air: Some(AirResistance { density: T::lit(1.225), coefficient: T::lit(0.8), wind: Vector3::zeros() }),
            radiation: Some(Radiation { added_mass_scale: T::one(), damping_scale: T::one() }),
        }
    }
}

impl<T: Real> HydrodynamicParams<T> {
    /// Every term off: hydrostatics only.
    pub fn none() -> Self {
        Self {
            damping: None,
            viscous: None,
            pressure_drag: None,
            suction: None,
            slamming: None,
            air: None,
            radiation: None,
        }
    }

    /// Every term on: [`HydrodynamicParams::default`]'s, and damping with zero coefficients
    /// (so it acts only once they are set). The coefficients a term gets when it is switched
    /// on by kind ([`HydrodynamicParams::set_on`]).
    pub fn every_term() -> Self {
        let zero = T::zero();
        let damping = Damping { linear: zero, linear_quadratic: zero, angular: zero, angular_quadratic: zero };
        Self { damping: Some(damping), ..Self::default() }
    }

    /// Whether a term uses the water's velocity at the pieces (all but damping and air).
    pub(crate) fn needs_water_velocity(&self) -> bool {
        self.viscous.is_some() || self.pressure_drag.is_some() || self.suction.is_some() || self.slamming.is_some()
    }

    /// Whether any term needs the per-triangle pass (all but damping do).
    pub(crate) fn needs_pass(&self) -> bool {
        self.viscous.is_some()
            || self.pressure_drag.is_some()
            || self.suction.is_some()
            || self.slamming.is_some()
            || self.air.is_some()
    }

    /// Checks every coefficient: finite and non-negative; positive where it divides.
    pub fn validate(&self) -> Result<(), StepError> {
        fn check(ok: bool, name: &'static str) -> Result<(), StepError> {
            if ok { Ok(()) } else { Err(StepError::InvalidParameter { name }) }
        }
        let nonneg = |v: T| v.is_finite() && v >= T::zero();
        let positive = |v: T| v.is_finite() && v > T::zero();
        if let Some(d) = &self.damping {
            check(nonneg(d.linear) && nonneg(d.linear_quadratic), "damping.linear")?;
            check(nonneg(d.angular) && nonneg(d.angular_quadratic), "damping.angular")?;
        }
        if let Some(v) = &self.viscous {
            check(positive(v.kinematic_viscosity), "viscous.kinematic_viscosity")?;
            check(nonneg(v.form_factor), "viscous.form_factor")?;
            check(v.min_reynolds.is_finite() && v.min_reynolds > T::lit(100.0), "viscous.min_reynolds")?;
        }
        if let Some(p) = &self.pressure_drag {
            check(nonneg(p.linear) && nonneg(p.quadratic), "pressure_drag.coefficients")?;
            check(nonneg(p.falloff), "pressure_drag.falloff")?;
            check(positive(p.reference_speed), "pressure_drag.reference_speed")?;
        }
        if let Some(s) = &self.suction {
            check(nonneg(s.linear) && nonneg(s.quadratic), "suction.coefficients")?;
            check(nonneg(s.falloff), "suction.falloff")?;
            check(positive(s.reference_speed), "suction.reference_speed")?;
        }
        if let Some(s) = &self.slamming {
            check(positive(s.max_acceleration), "slamming.max_acceleration")?;
            check(s.power.is_finite() && s.power >= T::lit(2.0), "slamming.power")?;
            check(positive(s.stopping_time), "slamming.stopping_time")?;
        }
        if let Some(a) = &self.air {
            check(nonneg(a.density) && nonneg(a.coefficient), "air.coefficients")?;
            check(a.wind.iter().all(|w| w.is_finite()), "air.wind")?;
        }
        if let Some(r) = &self.radiation {
            check(nonneg(r.added_mass_scale) && nonneg(r.damping_scale), "radiation.scales")?;
        }
        Ok(())
    }
}

/// The hydrodynamic terms by [`ForceKind`], generated from one list: each kind, its field
/// of [`HydrodynamicParams`], its parameter struct and that struct's scalar coefficients
/// (then, after `;`, its vector ones). Adapters (Python's `Params`, parameter copies between
/// scalars) go through these functions, so a term added to the list reaches them.
macro_rules! hydrodynamic_terms {
    ($($kind:ident => $field:ident: $term:ident { $($coefficient:ident),+ $(; $($vector:ident),+)? })+) => {
        /// ## Terms by kind
        impl<T: Real> HydrodynamicParams<T> {
            /// The names of `kind`'s scalar coefficients (its parameter struct's fields), in
            /// order; none for [`ForceKind::Hydrostatic`], which has no parameters.
            pub fn coefficient_names(kind: ForceKind) -> &'static [&'static str] {
                match kind {
                    $(ForceKind::$kind => &[$(stringify!($coefficient)),+],)+
                    ForceKind::Hydrostatic => &[],
                }
            }

            /// Whether `kind` acts (the hydrostatic pressure always does).
            pub fn is_on(&self, kind: ForceKind) -> bool {
                match kind {
                    $(ForceKind::$kind => self.$field.is_some(),)+
                    ForceKind::Hydrostatic => true,
                }
            }

            /// Switches `kind` on (keeping its coefficients if it is on already, else with
            /// those of [`HydrodynamicParams::every_term`]) or off. The hydrostatic pressure
            /// cannot be switched off: nothing changes for it.
            pub fn set_on(&mut self, kind: ForceKind, on: bool) {
                match kind {
                    $(ForceKind::$kind => {
                        self.$field = if on { self.$field.or(Self::every_term().$field) } else { None }
                    })+
                    ForceKind::Hydrostatic => {}
                }
            }

            /// `kind`'s coefficient `name`, if the term is on and has it.
            pub fn coefficient(&self, kind: ForceKind, name: &str) -> Option<T> {
                match kind {
                    $(ForceKind::$kind => {
                        let term = self.$field.as_ref()?;
                        match name {
                            $(stringify!($coefficient) => Some(term.$coefficient),)+
                            _ => None,
                        }
                    })+
                    ForceKind::Hydrostatic => None,
                }
            }

            /// Sets `kind`'s coefficient `name` to `value`, switching the term on first
            /// ([`HydrodynamicParams::set_on`]) if it is off. Nothing is checked here but the
            /// name: [`HydrodynamicParams::validate`] checks values.
            ///
            /// Errors: [`StepError::UnknownCoefficient`] when `kind` has no such coefficient
            /// (nothing changes).
            pub fn set_coefficient(&mut self, kind: ForceKind, name: &str, value: T) -> Result<(), StepError> {
                let names = Self::coefficient_names(kind);
                if !names.contains(&name) {
                    return Err(StepError::UnknownCoefficient { kind, names });
                }
                self.set_on(kind, true);
                match kind {
                    $(ForceKind::$kind => {
                        if let Some(term) = &mut self.$field {
                            match name {
                                $(stringify!($coefficient) => term.$coefficient = value,)+
                                _ => {}
                            }
                        }
                    })+
                    ForceKind::Hydrostatic => {}
                }
                Ok(())
            }

            /// The same parameters in another scalar (rounded to nearest for `f32`).
            pub fn cast<U: Real>(&self) -> HydrodynamicParams<U> {
                let c = |x: T| U::lit(x.to_f64());
                HydrodynamicParams {
                    $($field: self.$field.map(|t| $term {
                        $($coefficient: c(t.$coefficient),)+
                        $($($vector: t.$vector.map(c),)+)?
                    }),)+
                }
            }
        }
    };
}

hydrodynamic_terms! {
    Radiation => radiation: Radiation { added_mass_scale, damping_scale }
    Damping => damping: Damping { linear, linear_quadratic, angular, angular_quadratic }
    Viscous => viscous: ViscousResistance { kinematic_viscosity, form_factor, min_reynolds }
    PressureDrag => pressure_drag: PressureDrag { linear, quadratic, falloff, reference_speed }
    Suction => suction: Suction { linear, quadratic, falloff, reference_speed }
    Slamming => slamming: Slamming { max_acceleration, power, stopping_time }
    Air => air: AirResistance { density, coefficient; wind }
}

/// The motion of a body: its velocity and mass, as the hydrodynamic terms need them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyMotion<T: nalgebra::Scalar> {
    /// Velocity of the centre of mass, world frame, m/s.
    pub linear_velocity: Vector3<T>,
    /// Angular velocity, world frame, rad/s.
    pub angular_velocity: Vector3<T>,
    /// Mass, kg (for the slamming stopping force).
    pub mass: T,
}

impl<T: Real> BodyMotion<T> {
    /// A body of `mass` (kg) at rest.
    pub fn at_rest(mass: T) -> Self {
        Self { linear_velocity: Vector3::zeros(), angular_velocity: Vector3::zeros(), mass }
    }

    pub(crate) fn is_valid(&self) -> bool {
        self.linear_velocity.iter().chain(self.angular_velocity.iter()).all(|v| v.is_finite())
            && self.mass.is_finite()
            && self.mass >= T::zero()
    }
}

/// `x^f` ([`FalloffKind`]).
#[inline(always)]
fn falloff_pow<T: Real>(x: T, f: T) -> T {
    FalloffKind::of(f).pow(x)
}

/// How `x^f` is computed for a falloff or ramp exponent `f`, chosen once per body: the
/// common exponents as special cases, so that the hot loop calls `powf` only for unusual
/// ones.
#[derive(Clone, Copy, Debug)]
enum FalloffKind<T> {
    One,
    Identity,
    Sqrt,
    Square,
    Power(T),
}

impl<T: Real> FalloffKind<T> {
    fn of(f: T) -> Self {
        if f == T::zero() {
            Self::One
        } else if f == T::one() {
            Self::Identity
        } else if f == T::lit(0.5) {
            Self::Sqrt
        } else if f == T::lit(2.0) {
            Self::Square
        } else {
            Self::Power(f)
        }
    }

    /// `x^f`.
    #[inline(always)]
    fn pow(self, x: T) -> T {
        match self {
            Self::One => T::one(),
            Self::Identity => x,
            Self::Sqrt => x.sqrt(),
            Self::Square => x * x,
            Self::Power(f) => x.powf(f),
        }
    }

    /// `x^f` for every lane, one loop per kind (so each vectorises).
    #[inline(always)]
    fn apply(self, x: &mut [T; LANES]) {
        match self {
            Self::One => *x = [T::one(); LANES],
            Self::Identity => {}
            Self::Sqrt => x.iter_mut().for_each(|v| *v = v.sqrt()),
            Self::Square => x.iter_mut().for_each(|v| *v *= *v),
            Self::Power(f) => x.iter_mut().for_each(|v| *v = v.powf(f)),
        }
    }
}

/// The water's velocity as the pass sees it: one value everywhere, or one per hull vertex
/// (interpolated linearly over each triangle, like the surface itself).
#[derive(Clone, Copy, Debug)]
pub(crate) enum WaterVelocity<'a, T: nalgebra::Scalar> {
    Uniform(Vector3<T>),
    PerVertex(&'a [Vector3<T>]),
}

/// The air as each dry face meets it: at a point `r` (relative to G) the apparent wind is
/// `w(r) = v_G + ω × r − wind`. `translation = v_G − wind`, `rotation = ω`.
#[derive(Clone, Copy, Debug)]
struct ApparentWind<T: nalgebra::Scalar> {
    translation: Vector3<T>,
    rotation: Vector3<T>,
}

/// The sums over the pieces of the cut hull triangle being batched, finished by
/// [`HydrodynamicPass::end_cut_triangle`] at its last piece (which may fall in the next batch).
#[derive(Clone, Copy, Debug)]
struct CutTriangleSums<T: nalgebra::Scalar> {
    /// Swept-volume rate `Σ A_p (v_p·n)`, m³/s.
    flux: T,
    /// Wetted area `Σ A_p`, m².
    area: T,
    /// `Σ A_p g_p`, m³ (the wetted part's centroid times its area).
    moment: Vector3<T>,
    /// `Σ A_p v_p`, m³/s (the mean velocity times the area).
    velocity: Vector3<T>,
}

impl<T: Real> CutTriangleSums<T> {
    fn zero() -> Self {
        Self { flux: T::zero(), area: T::zero(), moment: Vector3::zeros(), velocity: Vector3::zeros() }
    }
}

/// The per-triangle part of the hydrodynamic terms, fed by the solver's single pass.
pub(crate) struct HydrodynamicPass<'a, T: Real> {
    /// The slamming filter's `β = 1 − e^(−Δt/τ_stop)` and `β / Δt` (see the module docs).
    slam_blend: T,
    slam_rate: T,
    motion: BodyMotion<T>,
    params: &'a HydrodynamicParams<T>,
    hull_area: T,
    previous_flux: &'a mut [T],
    /// Per vertex only when a term uses it (the solver builds it so).
    water_velocity: WaterVelocity<'a, T>,
    /// Unit direction of the relative flow at G and its speed, for the Reynolds length.
    flow_direction: Vector3<T>,
    /// The wetted corners' least and greatest projections on `flow_direction`, by lane (m),
    /// reduced in [`HydrodynamicPass::finish`].
    flow_extent: [[T; LANES]; 2],
    /// `1 / v_r` of pressure drag and suction (zero when the term is off).
    inverse_reference_speed: [T; 2],
    wind: Option<ApparentWind<T>>,
    viscous_sum: Wrench<T>,
    pressure_drag: Wrench<T>,
    suction: Wrench<T>,
    slamming: Wrench<T>,
    /// Air resistance with `ρ_air C_air / 4` factored out: `S_F = Σ 2 A_dry max(0, n·wᵢ) wᵢ`
    /// and `S_τ = Σ rᵢ × (2 A_dry max(0, n·wᵢ) wᵢ)`, `wᵢ` the apparent wind at the dry part's
    /// centroid `rᵢ` (for a whole dry face `2 A n = c`: no square root).
    air_force: Vector3<T>,
    air_torque: Vector3<T>,
    /// The dry lanes' part of `air_force` and `air_torque`, by lane (reduced in `finish`).
    air_lanes: [[T; LANES]; 6],
    /// The viscous, pressure-drag and suction sums, by lane (force x, y, z, torque x, y, z
    /// for each), summed as vector code in [`HydrodynamicPass::submerged_batch`] and reduced
    /// in [`HydrodynamicPass::finish`].
    lanes: Box3Lanes<T>,
    triangle: CutTriangleSums<T>,
}

/// Per-lane wrench sums of three terms: `[term][component]`, components `F_x, F_y, F_z,
/// τ_x, τ_y, τ_z`.
type Box3Lanes<T> = [[[T; LANES]; 6]; 3];

/// The water's velocity at `point` (relative to G) on the hull triangle with vertex indices
/// `vertices` and corners `[a, b, c]` (relative to G): the barycentric interpolation of the
/// corners' velocities (their mean for a degenerate triangle).
#[inline(always)]
fn interpolate<T: Real>(
    [a, b, c]: [Vector3<T>; 3],
    velocities: &[Vector3<T>],
    vertices: [usize; 3],
    point: &Vector3<T>,
) -> Vector3<T> {
    let [ua, ub, uc] = [velocities[vertices[0]], velocities[vertices[1]], velocities[vertices[2]]];
    let (e1, e2, q) = (b - a, c - a, point - a);
    let (g11, g12, g22) = (e1.dot(&e1), e1.dot(&e2), e2.dot(&e2));
    // |e₁ × e₂|² = det: a degenerate triangle falls back to the corner mean. One division:
    // they are the slow instructions of this per-piece path.
    let det = g11 * g22 - g12 * g12;
    if det > T::zero() {
        let (q1, q2) = (q.dot(&e1), q.dot(&e2));
        let inverse = T::one() / det;
        let wb = (g22 * q1 - g12 * q2) * inverse;
        let wc = (g11 * q2 - g12 * q1) * inverse;
        ua + (ub - ua) * wb + (uc - ua) * wc
    } else {
        (ua + ub + uc) * T::lit(1.0 / 3.0)
    }
}

/// Adds the air's terms of the lanes with `dry[l] = 1` (zero elsewhere) to `sums`, by lane:
/// `max(0, c·wᵢ) wᵢ` (force, x, y, z) and `rᵢ × (max(0, c·wᵢ) wᵢ)` (torque), with `rᵢ` the
/// centroid relative to G (`offset` from G to the blocks' origin, which the corners are
/// relative to) and `wᵢ = v_G + ω × rᵢ − wind` the apparent wind there. The lanes are
/// reduced once, in [`HydrodynamicPass::finish`].
///
/// Not inlined: inside the block pass the compiler keeps the loop scalar.
#[inline(never)]
fn dry_air_lanes<T: Real>(
    area_vectors: &[[T; LANES]; 4],
    corners: &[[T; LANES]; 9],
    dry: &[T; LANES],
    offset: &Vector3<T>,
    wind: &ApparentWind<T>,
    sums: &mut [[T; LANES]; 6],
) {
    let zero = T::zero();
    let third = T::lit(1.0 / 3.0);
    let [cx, cy, cz, _] = area_vectors;
    let [ax, ay, az, bx, by, bz, qx, qy, qz] = corners;
    let (v, w) = (wind.translation, wind.rotation);
    for l in 0..LANES {
        let rx = (ax[l] + bx[l] + qx[l]) * third + offset.x;
        let ry = (ay[l] + by[l] + qy[l]) * third + offset.y;
        let rz = (az[l] + bz[l] + qz[l]) * third + offset.z;
        let ux = v.x + (w.y * rz - w.z * ry);
        let uy = v.y + (w.z * rx - w.x * rz);
        let uz = v.z + (w.x * ry - w.y * rx);
        let facing = (cx[l] * ux + cy[l] * uy + cz[l] * uz) * dry[l];
        let k = if facing > zero { facing } else { zero };
        let (fx, fy, fz) = (ux * k, uy * k, uz * k);
        sums[0][l] += fx;
        sums[1][l] += fy;
        sums[2][l] += fz;
        sums[3][l] += ry * fz - rz * fy;
        sums[4][l] += rz * fx - rx * fz;
        sums[5][l] += rx * fy - ry * fx;
    }
}

/// Adds force `f` acting at `at` to lane `l` of `sums`.
#[inline(always)]
fn add_wrench_lane<T: Real>(sums: &mut [[T; LANES]; 6], l: usize, at: [T; 3], f: [T; 3]) {
    sums[0][l] += f[0];
    sums[1][l] += f[1];
    sums[2][l] += f[2];
    sums[3][l] += at[1] * f[2] - at[2] * f[1];
    sums[4][l] += at[2] * f[0] - at[0] * f[2];
    sums[5][l] += at[0] * f[1] - at[1] * f[0];
}

/// What the slamming and the cut triangles' sums read of a batch after its terms, by lane
/// (with the centroids, which the caller keeps).
struct BatchKinematics<T> {
    /// Velocities relative to the water, m/s.
    v: [[T; LANES]; 3],
    /// Areas, m² (zero in the lanes that do not count).
    area: [T; LANES],
    /// `|v|`, m/s.
    speed: [T; LANES],
    /// `cos θ = v̂·n` (zero where the speed or the area is).
    cos: [T; LANES],
    /// Swept-volume rates `A (v·n)`, m³/s.
    flux: [T; LANES],
}

impl<T: Real> BatchKinematics<T> {
    /// Built where a branch needs them (building them for every lane cost as much as the
    /// rest of the loop).
    #[inline(always)]
    fn velocity(&self, l: usize) -> Vector3<T> {
        Vector3::new(self.v[0][l], self.v[1][l], self.v[2][l])
    }
}

/// The lanes' centroids `(a + b + c) / 3 + shift`, relative to G when the corners are
/// relative to a point `shift` from G (`None`: the corners are relative to G; `+ 0` is not
/// an operation the compiler may drop, since `−0 + 0 = +0`).
#[inline(always)]
fn centroids<T: Real>(corners: &[[T; LANES]; 9], shift: Option<&Vector3<T>>) -> [[T; LANES]; 3] {
    let third = T::lit(1.0 / 3.0);
    let mut g = [[T::zero(); LANES]; 3];
    for (axis, out) in g.iter_mut().enumerate() {
        let (a, b, c) = (&corners[axis], &corners[3 + axis], &corners[6 + axis]);
        for l in 0..LANES {
            out[l] = (a[l] + b[l] + c[l]) * third;
        }
        if let Some(shift) = shift {
            out.iter_mut().for_each(|x| *x += shift[axis]);
        }
    }
    g
}

fn reduce_lanes<T: Real>(lanes: &[[T; LANES]; 6]) -> Wrench<T> {
    let sum = sum_lanes::<T>;
    Wrench {
        force: Vector3::new(sum(&lanes[0]), sum(&lanes[1]), sum(&lanes[2])),
        torque: Vector3::new(sum(&lanes[3]), sum(&lanes[4]), sum(&lanes[5])),
    }
}

impl<'a, T: Real> HydrodynamicPass<'a, T> {
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        dt: T,
        motion: BodyMotion<T>,
        params: &'a HydrodynamicParams<T>,
        hull_area: T,
        previous_flux: &'a mut [T],
        water_velocity: WaterVelocity<'a, T>,
        relative_velocity: Vector3<T>,
    ) -> Self {
        let zero = T::zero();
        let speed = relative_velocity.norm();
        let flow_direction = if speed > zero { relative_velocity / speed } else { Vector3::zeros() };
        let inverse_speed = |p: &Option<FacePressure<T>>| p.as_ref().map_or(zero, |p| T::one() / p.reference_speed);
        let wind = params.air.as_ref().map(|air| ApparentWind {
            translation: motion.linear_velocity - air.wind,
            rotation: motion.angular_velocity,
        });
        let slam_blend = params.slamming.as_ref().map_or(T::one(), |s| T::one() - (-dt / s.stopping_time).exp());
        Self {
            slam_blend,
            slam_rate: slam_blend / dt,
            motion,
            params,
            hull_area,
            previous_flux,
            water_velocity,
            flow_direction,
            flow_extent: [[T::max_value().unwrap_or(zero); LANES], [T::min_value().unwrap_or(zero); LANES]],
            inverse_reference_speed: [inverse_speed(&params.pressure_drag), inverse_speed(&params.suction)],
            wind,
            viscous_sum: Wrench::zero(),
            pressure_drag: Wrench::zero(),
            suction: Wrench::zero(),
            slamming: Wrench::zero(),
            air_force: Vector3::zeros(),
            air_torque: Vector3::zeros(),
            air_lanes: [[zero; LANES]; 6],
            lanes: [[[zero; LANES]; 6]; 3],
            triangle: CutTriangleSums::zero(),
        }
    }

    /// A batch of pieces cut from the hull triangles the surface crosses, [`LANES`] at a
    /// time, as the pass gathered and summed them (`lanes`: their corners and area vectors;
    /// `entries`: what each lane is, the first `count` valid; the other lanes are zero and
    /// add nothing), with their hull triangles (`cut_triangles`).
    ///
    /// The per-piece terms are [`Self::batch_terms`]'s. The water's velocity at a piece's
    /// centroid is the barycentric interpolation of the hull triangle's corners. Then the
    /// pieces of a cut triangle are summed until its last one ([`Self::end_cut_triangle`]:
    /// its slamming and the air on its dry part).
    ///
    /// Not inlined: inside the pass the compiler vectorises less of it. A call per eight
    /// pieces.
    #[inline(never)]
    pub(crate) fn submerged_batch(
        &mut self,
        lanes: &SubmergedLanes<T>,
        entries: &[LaneEntry; LANES],
        count: usize,
        cut_triangles: &CutTriangles<T>,
    ) {
        let (corners, area_vectors) = (lanes.corners(), &lanes.area_vectors);
        let (zero, one) = (T::zero(), T::one());
        let g = centroids(corners, None);
        let mut water = [[zero; LANES]; 3];
        match self.water_velocity {
            WaterVelocity::Uniform(u) => {
                for (lanes, component) in water.iter_mut().zip(u.iter()) {
                    *lanes = [*component; LANES];
                }
            }
            WaterVelocity::PerVertex(velocities) => {
                for (l, entry) in entries.iter().enumerate().take(count) {
                    let at = Vector3::new(g[0][l], g[1][l], g[2][l]);
                    let u = interpolate(cut_triangles[l].corners, velocities, entry.vertices, &at);
                    (water[0][l], water[1][l], water[2][l]) = (u.x, u.y, u.z);
                }
            }
        }
        let mask: [T; LANES] = core::array::from_fn(|l| if l < count { one } else { zero });
        let k = self.batch_terms::<false>(corners, area_vectors, None, &mask, &g, &water);
        if self.params.slamming.is_none() && self.wind.is_none() {
            return;
        }
        // The pieces of cut triangles: summed until the triangle's last one.
        for (l, entry) in entries.iter().enumerate().take(count) {
            let sums = &mut self.triangle;
            sums.flux += k.flux[l];
            sums.area += k.area[l];
            sums.moment += Vector3::new(g[0][l], g[1][l], g[2][l]) * k.area[l];
            sums.velocity += k.velocity(l) * k.area[l];
            if entry.kind == LaneKind::LastPiece {
                self.end_cut_triangle(entry.triangle, &cut_triangles[l]);
            }
        }
    }

    /// The triangles of a body-frame block submerged whole (`whole[l]` one, zero in the
    /// other lanes), read from the block itself (`offset = O − G`, from the centre of mass
    /// to the blocks' origin): [`Self::submerged_batch`]'s terms without first copying the
    /// corners into a batch and writing an entry per lane. Each is its own single piece, the
    /// water's velocity at its centroid the mean of its corners'; its slamming history is
    /// swapped here.
    ///
    /// Not inlined, as [`Self::submerged_batch`]. A call per block with a triangle under
    /// water whole.
    #[inline(never)]
    pub(crate) fn whole_lanes(&mut self, block: &TriangleBlock<T>, offset: &Vector3<T>, whole: &[T; LANES]) {
        let zero = T::zero();
        let g = centroids(&block.corners, Some(offset));
        let mut water = [[zero; LANES]; 3];
        match self.water_velocity {
            WaterVelocity::Uniform(u) => {
                for (lanes, component) in water.iter_mut().zip(u.iter()) {
                    *lanes = [*component; LANES];
                }
            }
            WaterVelocity::PerVertex(velocities) => {
                for l in (0..LANES).filter(|&l| whole[l] != zero) {
                    let corner = |c: usize| velocities[block.vertices[c][l] as usize];
                    // The corners' mean by a product: a division per lane and component would
                    // be this loop's slowest instruction.
                    let u = (corner(0) + corner(1) + corner(2)) * T::lit(1.0 / 3.0);
                    (water[0][l], water[1][l], water[2][l]) = (u.x, u.y, u.z);
                }
            }
        }
        let k = self.batch_terms::<true>(&block.corners, &block.area_vectors, Some(offset), whole, &g, &water);
        if self.params.slamming.is_some() {
            let mut previous = [T::lit(f64::NAN); LANES];
            for l in (0..LANES).filter(|&l| whole[l] != zero) {
                let t = block.triangles[l] as usize;
                previous[l] = self.previous_flux[t];
                self.previous_flux[t] = self.filtered(previous[l], k.flux[l]);
            }
            self.slam_lanes(&k, &g, &previous);
        }
    }

    /// The per-lane terms of a batch, added to the lane sums: unit normal, relative velocity,
    /// viscous resistance and the wetted extent along the flow, pressure drag and suction;
    /// returns what the slamming reads. Written lane by lane so that the compiler vectorises
    /// it.
    ///
    /// `corners` and `area_vectors` are the lanes' geometry relative to a point `shift` from
    /// G (`None`: relative to G), `g` their centroids relative to G, `water` the water's
    /// velocity there; `mask[l]` is one for a lane that counts and zero for one that does
    /// not: its corners are left out of the extent, and with `MASK_AREA` its area is taken
    /// as zero, so that it adds nothing (a batch of pieces has zero area vectors in those
    /// lanes already).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn batch_terms<const MASK_AREA: bool>(
        &mut self,
        corners: &[[T; LANES]; 9],
        area_vectors: &[[T; LANES]; 4],
        shift: Option<&Vector3<T>>,
        mask: &[T; LANES],
        g: &[[T; LANES]; 3],
        water: &[[T; LANES]; 3],
    ) -> BatchKinematics<T> {
        let zero = T::zero();
        let one = T::one();
        let half = T::lit(0.5);
        let [px, py, pz, norm] = area_vectors;
        let (vg, w) = (self.motion.linear_velocity, self.motion.angular_velocity);
        // Kinematics per lane: unit normal n, area A, relative velocity v, speed |v| and
        // normal speed v·n.
        let mut n = [[zero; LANES]; 3];
        let mut v = [[zero; LANES]; 3];
        let (mut area, mut speed, mut v_normal) = ([zero; LANES], [zero; LANES], [zero; LANES]);
        // cos θ = v̂·n (pressure drag where it is positive, suction where negative) and g × n,
        // in the same loop.
        let mut cos = [zero; LANES];
        let mut g_cross_n = [[zero; LANES]; 3];
        for l in 0..LANES {
            let (gx, gy, gz) = (g[0][l], g[1][l], g[2][l]);
            let norm_l = if MASK_AREA { norm[l] * mask[l] } else { norm[l] };
            let inverse = if norm_l > zero { one / norm_l } else { zero };
            let (nx, ny, nz) = (px[l] * inverse, py[l] * inverse, pz[l] * inverse);
            let vx = vg.x + (w.y * gz - w.z * gy) - water[0][l];
            let vy = vg.y + (w.z * gx - w.x * gz) - water[1][l];
            let vz = vg.z + (w.x * gy - w.y * gx) - water[2][l];
            let s2 = vx * vx + vy * vy + vz * vz;
            (n[0][l], n[1][l], n[2][l]) = (nx, ny, nz);
            (v[0][l], v[1][l], v[2][l]) = (vx, vy, vz);
            area[l] = norm_l * half;
            speed[l] = s2.sqrt();
            v_normal[l] = vx * nx + vy * ny + vz * nz;
            g_cross_n[0][l] = gy * nz - gz * ny;
            g_cross_n[1][l] = gz * nx - gx * nz;
            g_cross_n[2][l] = gx * ny - gy * nx;
            cos[l] = if (speed[l] > zero) & (norm_l > zero) { v_normal[l] / speed[l] } else { zero };
        }
        // The loops below read only the locals above; the sums are borrowed from `self` field
        // by field (a copy out and back cost a 192-byte copy each way per batch).
        let params = self.params;
        if params.viscous.is_some() {
            let sums = &mut self.lanes[0];
            for l in 0..LANES {
                let tx = v[0][l] - n[0][l] * v_normal[l];
                let ty = v[1][l] - n[1][l] * v_normal[l];
                let tz = v[2][l] - n[2][l] * v_normal[l];
                // |v| v_t: continuous as the tangential speed goes to zero (|v|² t̂ is not).
                let k = area[l] * speed[l];
                let (fx, fy, fz) = (tx * k, ty * k, tz * k);
                add_wrench_lane(sums, l, [g[0][l], g[1][l], g[2][l]], [fx, fy, fz]);
            }
            // The wetted surface's extent along the flow, over the live lanes' corners.
            let d = self.flow_direction;
            let (mut lo, mut hi) = ([T::max_value().unwrap_or(zero); LANES], [T::min_value().unwrap_or(zero); LANES]);
            for l in 0..LANES {
                for corner in 0..3 {
                    let s = corners[3 * corner][l] * d.x
                        + corners[3 * corner + 1][l] * d.y
                        + corners[3 * corner + 2][l] * d.z;
                    // Plain comparisons: the projections are finite, so NaN rules need no code.
                    let live = mask[l] > zero;
                    lo[l] = if live & (s < lo[l]) { s } else { lo[l] };
                    hi[l] = if live & (s > hi[l]) { s } else { hi[l] };
                }
            }
            // The shift moves every projection by the same `shift · d`: added to the lanes'
            // extremes, not to each corner's.
            if let Some(shift) = shift {
                let along = shift.dot(&d);
                lo.iter_mut().chain(hi.iter_mut()).for_each(|x| *x += along);
            }
            let [least, greatest] = &mut self.flow_extent;
            for l in 0..LANES {
                least[l] = if lo[l] < least[l] { lo[l] } else { least[l] };
                greatest[l] = if hi[l] > greatest[l] { hi[l] } else { greatest[l] };
            }
        }
        for (term, (face, inverse_reference_speed)) in [
            (&params.pressure_drag, self.inverse_reference_speed[0]),
            (&params.suction, self.inverse_reference_speed[1]),
        ]
        .into_iter()
        .enumerate()
        {
            let Some(p) = face else { continue };
            let (linear, quadratic) = (p.linear, p.quadratic);
            let drag = term == 0;
            let mut falloff = [zero; LANES];
            for l in 0..LANES {
                falloff[l] = cos[l].abs();
            }
            FalloffKind::of(p.falloff).apply(&mut falloff);
            let sums = &mut self.lanes[term + 1];
            for l in 0..LANES {
                let acts = if drag { cos[l] > zero } else { cos[l] < zero };
                let s = speed[l] * inverse_reference_speed;
                let magnitude = (linear * s + quadratic * s * s) * area[l] * falloff[l];
                // Drag pushes against the outward normal, suction along it.
                let signed = if !acts {
                    zero
                } else if drag {
                    -magnitude
                } else {
                    magnitude
                };
                // F = k n and τ = g × F = k (g × n), with g × n computed once for both terms.
                sums[0][l] += n[0][l] * signed;
                sums[1][l] += n[1][l] * signed;
                sums[2][l] += n[2][l] * signed;
                sums[3][l] += g_cross_n[0][l] * signed;
                sums[4][l] += g_cross_n[1][l] * signed;
                sums[5][l] += g_cross_n[2][l] * signed;
            }
        }
        let mut flux = [zero; LANES];
        for l in 0..LANES {
            flux[l] = area[l] * v_normal[l];
        }
        BatchKinematics { v, area, speed, cos, flux }
    }

    /// The slamming of the lanes that are whole triangles (centroids `g` relative to G),
    /// given their previous fluxes (NaN for the others, and where there is no history):
    /// found in lanes, since few slam, then each through [`Self::slam`].
    #[inline(always)]
    fn slam_lanes(&mut self, k: &BatchKinematics<T>, g: &[[T; LANES]; 3], previous: &[T; LANES]) {
        let zero = T::zero();
        // A word per lane, not a bit: packing the bits took a shift and an or per lane.
        let mut hits = [0u32; LANES];
        for (l, &previous) in previous.iter().enumerate() {
            hits[l] = ((k.flux[l] > previous) & (k.area[l] > zero) & (k.speed[l] > zero) & (k.cos[l] > zero)) as u32;
        }
        if hits.iter().fold(0, |a, &h| a | h) == 0 {
            return;
        }
        for l in (0..LANES).filter(|&l| hits[l] != 0) {
            let at = Vector3::new(g[0][l], g[1][l], g[2][l]);
            self.slam(k.flux[l], previous[l], k.area[l], k.area[l], k.speed[l], k.cos[l], &k.velocity(l), &at);
        }
    }

    /// The slamming history's next value: the filtered flux `Q̄ + β (Q − Q̄)`, or `Q` itself
    /// where there is no history yet (`Q̄` NaN).
    #[inline(always)]
    fn filtered(&self, history: T, flux: T) -> T {
        if history.is_finite() { history + (flux - history) * self.slam_blend } else { flux }
    }

    /// The slamming force on a hull triangle whose wetted part (area `wet_area`, centroid
    /// `at`) moves at `velocity` (speed `speed`, `cos θ` to the outward normal), from its
    /// swept-volume rate `flux` and the previous step's `previous` (NaN: no history yet, record
    /// only). `full_area` is the whole triangle's area.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn slam(
        &mut self,
        flux: T,
        previous: T,
        wet_area: T,
        full_area: T,
        speed: T,
        cos_theta: T,
        velocity: &Vector3<T>,
        at: &Vector3<T>,
    ) {
        let Some(s) = &self.params.slamming else { return };
        let zero = T::zero();
        if !previous.is_finite() {
            return;
        }
        let gamma = (flux - previous) * self.slam_rate / full_area;
        if gamma > zero {
            let ramp = falloff_pow((gamma / s.max_acceleration).min(T::one()), s.power);
            let stopping = self.motion.mass * speed * (T::lit(2.0) * wet_area / self.hull_area) / s.stopping_time;
            let f = velocity * (-(ramp * cos_theta * stopping) / speed);
            self.slamming.force += f;
            self.slamming.torque += at.cross(&f);
        }
    }

    /// The end of a cut hull triangle `t`, after its last piece:
    /// its slamming from the pieces' sums, and the air on its dry part.
    #[inline(always)]
    fn end_cut_triangle(&mut self, t: usize, triangle: &CutTriangle<T>) {
        let zero = T::zero();
        let CutTriangle { corners: [a, b, c], doubled_area, doubled_area_norm } = *triangle;
        let full_area = doubled_area_norm * T::lit(0.5);
        let sums = self.triangle;
        self.triangle = CutTriangleSums::zero();
        if self.params.slamming.is_some() {
            let previous = self.previous_flux[t];
            self.previous_flux[t] = self.filtered(previous, sums.flux);
            if sums.area > zero && full_area > zero {
                let mean_velocity = sums.velocity / sums.area;
                let speed = mean_velocity.norm();
                let cos_theta =
                    if speed > zero { mean_velocity.dot(&doubled_area) / (speed * doubled_area_norm) } else { zero };
                if cos_theta > zero {
                    let at = sums.moment / sums.area;
                    self.slam(sums.flux, previous, sums.area, full_area, speed, cos_theta, &mean_velocity, &at);
                }
            }
        }
        if let Some(wind) = &self.wind {
            let dry_area = full_area - sums.area;
            if dry_area > full_area * T::lit(1e-9) && doubled_area_norm > zero {
                // The dry part's centroid, from the whole triangle's and the wet part's.
                let centroid = (a + b + c) / T::lit(3.0);
                let at = (centroid * full_area - sums.moment) / dry_area;
                let w = wind.translation + wind.rotation.cross(&at);
                // 2 A_dry (n·w) = (c·w) A_dry / A.
                let facing = doubled_area.dot(&w) * (dry_area / full_area);
                if facing > zero {
                    let f = w * facing;
                    self.air_force += f;
                    self.air_torque += at.cross(&f);
                }
            }
        }
    }

    /// The lanes of a block with no vertex under water where `dry[l]` is one (zero
    /// elsewhere): their slamming history is zero flux, and all of each meets the wind, from
    /// their stored doubled area vectors `c` (`(n·ŵ) A = (c·ŵ)/2`: no square root) and
    /// corners (relative to the blocks' origin, `offset` from G to that origin).
    #[inline(always)]
    pub(crate) fn dry_lanes(&mut self, block: &TriangleBlock<T>, offset: &Vector3<T>, dry: &[T; LANES]) {
        if self.params.slamming.is_some() {
            for (t, d) in block.triangles.iter().zip(dry) {
                if *d != T::zero() {
                    let t = *t as usize;
                    self.previous_flux[t] = self.filtered(self.previous_flux[t], T::zero());
                }
            }
        }
        let Some(wind) = &self.wind else { return };
        dry_air_lanes(&block.area_vectors, &block.corners, dry, offset, wind, &mut self.air_lanes);
    }

    /// The per-triangle terms' wrenches by kind, with the per-body friction coefficient
    /// applied; `relative_speed` is `|v_rel|`.
    pub(crate) fn finish(mut self, density: T, relative_speed: T) -> [(ForceKind, Wrench<T>); 5] {
        for (sum, lanes) in
            [&mut self.viscous_sum, &mut self.pressure_drag, &mut self.suction].into_iter().zip(&self.lanes)
        {
            let whole = reduce_lanes(lanes);
            sum.force += whole.force;
            sum.torque += whole.torque;
        }
        let mut viscous = Wrench::zero();
        if let Some(v) = &self.params.viscous {
            let [least, greatest] = &self.flow_extent;
            let lo = least.iter().fold(least[0], |a, &b| if b < a { b } else { a });
            let hi = greatest.iter().fold(greatest[0], |a, &b| if b > a { b } else { a });
            let length = if hi >= lo { hi - lo } else { T::zero() };
            let cf = friction_coefficient(relative_speed * length / v.kinematic_viscosity, v.min_reynolds)
                * (T::one() + v.form_factor);
            let scale = -(T::lit(0.5) * density * cf);
            viscous = Wrench { force: self.viscous_sum.force * scale, torque: self.viscous_sum.torque * scale };
        }
        let air = match &self.params.air {
            Some(air) => {
                let scale = -(T::lit(0.25) * air.density * air.coefficient);
                let lanes = reduce_lanes(&self.air_lanes);
                let (force, torque) = (self.air_force + lanes.force, self.air_torque + lanes.torque);
                Wrench { force: force * scale, torque: torque * scale }
            }
            None => Wrench::zero(),
        };
        [
            (ForceKind::Viscous, viscous),
            (ForceKind::PressureDrag, self.pressure_drag),
            (ForceKind::Suction, self.suction),
            (ForceKind::Slamming, self.slamming),
            (ForceKind::Air, air),
        ]
    }
}

impl<T: Real> PassVisitor<T> for HydrodynamicPass<'_, T> {
    // Slamming records every triangle's flux (zero when dry) and air acts on dry faces.
    const VISITS_DRY: bool = true;
    const SUMS_PIECES: bool = true;
    #[inline(always)]
    fn submerged_batch(
        &mut self,
        lanes: &SubmergedLanes<T>,
        entries: &[LaneEntry; LANES],
        count: usize,
        cut_triangles: &CutTriangles<T>,
    ) {
        HydrodynamicPass::submerged_batch(self, lanes, entries, count, cut_triangles);
    }
    #[inline(always)]
    fn dry_lanes(&mut self, block: &TriangleBlock<T>, offset: &Vector3<T>, dry: &[T; LANES]) {
        HydrodynamicPass::dry_lanes(self, block, offset, dry);
    }
    #[inline(always)]
    fn whole_lanes(&mut self, block: &TriangleBlock<T>, offset: &Vector3<T>, whole: &[T; LANES]) {
        HydrodynamicPass::whole_lanes(self, block, offset, whole);
    }
}

/// The ITTC 1957 friction line `C_F = 0.075 / (log₁₀ Rn − 2)²`, with `Rn` clamped to at least
/// `min_reynolds` (the line has a pole at `Rn = 100`).
pub fn friction_coefficient<T: Real>(reynolds: T, min_reynolds: T) -> T {
    let rn = if reynolds.is_finite() { reynolds.max(min_reynolds) } else { min_reynolds };
    let x = rn.log10() - T::lit(2.0);
    T::lit(0.075) / (x * x)
}

/// The whole-body damping wrench: `F = −r (C_L1 + C_L2 |v|) v`, `τ = −r (C_R1 + C_R2 |ω|) ω`.
pub fn damping_wrench<T: Real>(
    damping: &Damping<T>,
    ratio: T,
    relative_velocity: Vector3<T>,
    angular_velocity: Vector3<T>,
) -> Wrench<T> {
    Wrench {
        force: relative_velocity * (-ratio * (damping.linear + damping.linear_quadratic * relative_velocity.norm())),
        torque: angular_velocity * (-ratio * (damping.angular + damping.angular_quadratic * angular_velocity.norm())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[cfg(feature = "alloc")]
    fn every_hydrodynamic_kind_is_reachable_by_name() {
        let mut p = HydrodynamicParams::<f64>::none();
        for kind in ForceKind::ALL {
            let names = HydrodynamicParams::<f64>::coefficient_names(kind);
            assert_eq!(names.is_empty(), !kind.is_hydrodynamic(), "{kind}");
            if !kind.is_hydrodynamic() {
                assert!(p.is_on(kind));
                continue;
            }
            assert!(!p.is_on(kind));
            for (i, name) in names.iter().enumerate() {
                p.set_coefficient(kind, name, 2.0 + i as f64).unwrap();
                assert_eq!(p.coefficient(kind, name), Some(2.0 + i as f64), "{kind}.{name}");
            }
            assert!(p.is_on(kind));
            let e = p.set_coefficient(kind, "nope", 1.0).unwrap_err();
            assert_eq!(e, StepError::UnknownCoefficient { kind, names });
            // The error names the coefficients there are.
            let message = alloc::format!("{e}");
            assert!(names.iter().all(|n| message.contains(n)), "{message}");
        }
        // Off and on again keeps nothing of the old values but the defaults.
        p.set_on(ForceKind::Viscous, false);
        assert!(!p.is_on(ForceKind::Viscous));
        p.set_on(ForceKind::Viscous, true);
        assert_eq!(p.viscous, HydrodynamicParams::every_term().viscous);
        // The cast keeps every coefficient, the wind too.
        p.air.as_mut().unwrap().wind = Vector3::new(1.0, 2.0, 3.0);
        let q: HydrodynamicParams<f32> = p.cast();
        for kind in ForceKind::ALL {
            for name in HydrodynamicParams::<f64>::coefficient_names(kind) {
                assert_eq!(q.coefficient(kind, name), p.coefficient(kind, name).map(|x| x as f32), "{kind}.{name}");
            }
        }
        assert_eq!(q.air.unwrap().wind, Vector3::new(1.0f32, 2.0, 3.0));
    }

    #[test]
    fn ittc_line_values() {
        // C_F(1e7) = 0.075/25 = 0.003; the clamp holds it at 0.075 below Rn = 1e3.
        assert!((friction_coefficient(1e7f64, 1e3) - 0.003).abs() < 1e-15);
        assert!((friction_coefficient(10.0f64, 1e3) - 0.075).abs() < 1e-15);
        assert!((friction_coefficient(f64::NAN, 1e3) - 0.075).abs() < 1e-15);
    }

    #[test]
    fn falloff_special_cases_match_powf() {
        for f in [0.0, 0.4, 0.5, 1.0, 2.0, 3.3] {
            for x in [0.0, 0.1, 0.5, 1.0] {
                let expected: f64 = if f == 0.0 { 1.0 } else { f64::powf(x, f) };
                assert!((falloff_pow(x, f) - expected).abs() < 1e-15, "{x}^{f}");
                // The lane form gives the scalar form's bits.
                let mut lanes = [x; LANES];
                FalloffKind::of(f).apply(&mut lanes);
                assert!(lanes.iter().all(|&v| v == falloff_pow(x, f)), "{x}^{f} in lanes");
            }
        }
    }
}
