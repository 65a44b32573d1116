//! Radiation: the added mass and wave damping of a body's own motion, as an integrator
//! applies them.
//!
//! A body moving in the water radiates waves: linear potential flow gives a force
//! `−A q̇ − B q` on its generalised velocity `q = (v_rel, ω)` (6 × 6 matrices, about the
//! centre of mass), `A` the added mass and `B` the wave damping, both functions of the
//! frequency. hull takes them frequency-independent, evaluated at the body's natural
//! frequencies (from capytaine in Python, `hull.radiation_from_capytaine`, or given), so the
//! model has no memory effects (no convolution of past motion) and no diffraction.
//!
//! `−A q̇` is not applied from the last step's acceleration: when `A` exceeds the mass (a
//! light float, a submerged body) that explicit term is unstable. Instead it is folded into
//! the body's generalised mass `M`: with `F` every other force on the body, gravity
//! included, the body must move as `(M + A) q̇ = F − B q`, which an integrator of
//! `M q̇ = F_applied` reproduces with
//!
//! `F_applied = M (M + A)⁻¹ (F − B q)`,
//!
//! so the radiation wrench added to the other forces is `M (M + A)⁻¹ (F − B q) − F`
//! ([`RadiationCoefficients::wrench`]). Forces the integrator adds on its own (contacts,
//! joints, forces added to the body by the user) see the bare mass. The velocity-dependent
//! terms of the added mass (the Munk moment, `ω × A q`) are not modelled.
//!
//! Power: the fold changes the mass that the forces accelerate, not the work they do on the
//! motion; `−B q` does `−qᵀ B q ≤ 0` for a positive semi-definite `B` (checked by
//! [`RadiationCoefficients::new`]), so radiation only dissipates. The body's kinetic energy
//! is then `½ qᵀ (M + A) q`.

use nalgebra::{Matrix3, Matrix6, SymmetricEigen, UnitQuaternion, Vector3, Vector6};

use crate::Real;
use crate::error::StepError;
use crate::forces::Wrench;
use crate::hydrodynamics::Radiation;

/// A body's added mass and wave damping, body frame, about its centre of mass. Rows and
/// columns are `(x, y, z, rx, ry, rz)`: translations along and rotations about the body's
/// axes (Y up in the body frame of a hull at rest).
///
/// Units: `A` in kg (translation × translation), kg·m (coupling) and kg·m² (rotation);
/// `B` in N·s/m, N·s and N·m·s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadiationCoefficients<T: nalgebra::Scalar> {
    added_mass: Matrix6<T>,
    damping: Matrix6<T>,
}

impl<T: Real> RadiationCoefficients<T> {
    /// The coefficients, symmetrised (`(A + Aᵀ)/2`: linear potential flow gives symmetric
    /// matrices; a BEM solver's are so up to its discretisation).
    ///
    /// Errors ([`StepError::InvalidParameter`]): a non-finite entry, or a matrix whose
    /// symmetric part has a negative eigenvalue beyond rounding (below `−100 ε` of its
    /// largest, `ε` the scalar's machine epsilon): a negative added mass could make `M + A` singular, and a negative damping
    /// would inject energy.
    pub fn new(added_mass: Matrix6<T>, damping: Matrix6<T>) -> Result<Self, StepError> {
        let half = T::lit(0.5);
        let added_mass = (added_mass + added_mass.transpose()) * half;
        let damping = (damping + damping.transpose()) * half;
        check(&added_mass, "radiation.added_mass")?;
        check(&damping, "radiation.damping")?;
        Ok(Self { added_mass, damping })
    }

    /// No added mass and no damping.
    pub fn zero() -> Self {
        Self { added_mass: Matrix6::zeros(), damping: Matrix6::zeros() }
    }

    /// `A`, body frame, about the centre of mass.
    pub fn added_mass(&self) -> &Matrix6<T> {
        &self.added_mass
    }

    /// `B`, body frame, about the centre of mass.
    pub fn damping(&self) -> &Matrix6<T> {
        &self.damping
    }

    /// The radiation wrench, world frame, about the centre of mass, for a body of `mass`
    /// (kg) and world-frame inertia `inertia` (kg·m², about the centre of mass) turned by
    /// `rotation` (body → world), moving at `relative_velocity` (its centre of mass's
    /// velocity relative to the water there, m/s) and `angular_velocity` (rad/s), when every
    /// other force on it sums to `other` and gravity to `gravity` (N, world frame):
    /// `M (M + sA A)⁻¹ (other + gravity − sB B q) − other − gravity`, with `A` and `B`
    /// turned to the world frame and the scales `sA`, `sB` of `scales`. Add it to `other`
    /// and apply the sum (the integrator adds gravity itself).
    ///
    /// Errors: `M + A` not positive definite (a mass or inertia not positive, or not finite).
    #[allow(clippy::too_many_arguments)]
    pub fn wrench(
        &self,
        scales: &Radiation<T>,
        rotation: &UnitQuaternion<T>,
        mass: T,
        inertia: &Matrix3<T>,
        gravity: &Vector3<T>,
        other: &Wrench<T>,
        relative_velocity: &Vector3<T>,
        angular_velocity: &Vector3<T>,
    ) -> Result<Wrench<T>, StepError> {
        let r = rotation.to_rotation_matrix().into_inner();
        let turned = |m: &Matrix6<T>, scale: T| {
            let mut w = Matrix6::zeros();
            for (i, j) in [(0, 0), (0, 3), (3, 0), (3, 3)] {
                let block: Matrix3<T> = m.fixed_view::<3, 3>(i, j).into_owned();
                w.fixed_view_mut::<3, 3>(i, j).copy_from(&(r * block * r.transpose() * scale));
            }
            w
        };
        let added = turned(&self.added_mass, scales.added_mass_scale);
        let damping = turned(&self.damping, scales.damping_scale);
        let mut generalised = Matrix6::zeros();
        generalised.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * mass));
        generalised.fixed_view_mut::<3, 3>(3, 3).copy_from(inertia);
        let q = Vector6::new(
            relative_velocity.x,
            relative_velocity.y,
            relative_velocity.z,
            angular_velocity.x,
            angular_velocity.y,
            angular_velocity.z,
        );
        let force = other.force + gravity;
        let total = Vector6::new(force.x, force.y, force.z, other.torque.x, other.torque.y, other.torque.z);
        let bad = StepError::InvalidParameter { name: "radiation.added_mass" };
        let Some(cholesky) = (generalised + added).cholesky() else { return Err(bad) };
        let accelerated = generalised * cholesky.solve(&(total - damping * q));
        let f = Vector3::new(accelerated[0], accelerated[1], accelerated[2]) - force;
        let t = Vector3::new(accelerated[3], accelerated[4], accelerated[5]) - other.torque;
        if f.iter().chain(t.iter()).all(|c| c.is_finite()) { Ok(Wrench { force: f, torque: t }) } else { Err(bad) }
    }
}

/// Finite, and positive semi-definite up to rounding.
fn check<T: Real>(m: &Matrix6<T>, name: &'static str) -> Result<(), StepError> {
    let bad = StepError::InvalidParameter { name };
    if !m.iter().all(|x| x.is_finite()) {
        return Err(bad);
    }
    let eigen = SymmetricEigen::new(*m).eigenvalues;
    let largest = eigen.iter().fold(T::zero(), |a, &e| a.max(e.abs()));
    // A semi-definite matrix rounded to `T` (a singular block, say) has eigenvalues a few
    // ε below zero.
    let tolerance = largest * T::default_epsilon() * T::lit(100.0);
    if eigen.iter().any(|&e| e < -tolerance) { Err(bad) } else { Ok(()) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn heave_only(a: f64, b: f64) -> RadiationCoefficients<f64> {
        let mut added = Matrix6::zeros();
        added[(1, 1)] = a;
        let mut damping = Matrix6::zeros();
        damping[(1, 1)] = b;
        RadiationCoefficients::new(added, damping).unwrap()
    }

    const ONES: Radiation<f64> = Radiation { added_mass_scale: 1.0, damping_scale: 1.0 };

    #[test]
    fn heave_added_mass_divides_the_acceleration() {
        // m = 2, A = 6: a net 8 N up accelerates the body at 8/(2 + 6) = 1 m/s², not 4.
        let coefficients = heave_only(6.0, 0.0);
        let gravity = Vector3::new(0.0, -2.0 * 9.81, 0.0);
        let other = Wrench { force: Vector3::new(0.0, 8.0 + 2.0 * 9.81, 0.0), torque: Vector3::zeros() };
        let w = coefficients
            .wrench(
                &ONES,
                &UnitQuaternion::identity(),
                2.0,
                &Matrix3::identity(),
                &gravity,
                &other,
                &Vector3::zeros(),
                &Vector3::zeros(),
            )
            .unwrap();
        let applied = other.force + w.force + gravity;
        assert!((applied.y / 2.0 - 1.0).abs() < 1e-12, "{applied}");
        assert_eq!(w.torque, Vector3::zeros());
    }

    #[test]
    fn damping_opposes_the_relative_velocity_and_turns_with_the_body() {
        // B along the body's y; the body turned 90° about z, so body y is world −x.
        let coefficients = heave_only(0.0, 10.0);
        let rotation = UnitQuaternion::from_euler_angles(0.0, 0.0, core::f64::consts::FRAC_PI_2);
        let w = coefficients
            .wrench(
                &ONES,
                &rotation,
                1.0,
                &Matrix3::identity(),
                &Vector3::zeros(),
                &Wrench::zero(),
                &Vector3::new(2.0, 0.0, 0.0),
                &Vector3::zeros(),
            )
            .unwrap();
        assert!((w.force - Vector3::new(-20.0, 0.0, 0.0)).norm() < 1e-12, "{}", w.force);
    }

    #[test]
    fn negative_or_non_finite_coefficients_are_refused() {
        let mut added = Matrix6::zeros();
        added[(2, 2)] = -1.0;
        assert_eq!(
            RadiationCoefficients::new(added, Matrix6::zeros()),
            Err(StepError::InvalidParameter { name: "radiation.added_mass" })
        );
        let mut damping = Matrix6::<f64>::zeros();
        damping[(0, 0)] = f64::NAN;
        assert_eq!(
            RadiationCoefficients::new(Matrix6::zeros(), damping),
            Err(StepError::InvalidParameter { name: "radiation.damping" })
        );
        // A body of zero mass and no added mass: M + A is singular.
        let w = RadiationCoefficients::<f64>::zero().wrench(
            &ONES,
            &UnitQuaternion::identity(),
            0.0,
            &Matrix3::identity(),
            &Vector3::zeros(),
            &Wrench::zero(),
            &Vector3::zeros(),
            &Vector3::zeros(),
        );
        assert_eq!(w, Err(StepError::InvalidParameter { name: "radiation.added_mass" }));
    }
}
