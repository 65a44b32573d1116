//! Forces and torques, and the one list of the kinds of force the solver computes.
//!
//! Every consumer (the rapier adapter, the recorder, the Python package, the fuzz target)
//! iterates [`ForceKind::ALL`] instead of naming the kinds, so a kind added here reaches
//! them all: its wrench is summed, drawn, recorded and returned without an edit there.

use core::ops::{AddAssign, Index, IndexMut};

use nalgebra::Vector3;

use crate::Real;

/// A force and a torque.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wrench<T: nalgebra::Scalar> {
    /// Force, world frame, N.
    pub force: Vector3<T>,
    /// Torque about the centre of mass, world frame, N·m.
    pub torque: Vector3<T>,
}

impl<T: Real> Wrench<T> {
    /// No force, no torque.
    pub fn zero() -> Self {
        Self { force: Vector3::zeros(), torque: Vector3::zeros() }
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.force.iter().chain(self.torque.iter()).all(|c| c.is_finite())
    }
}

impl<T: Real> Default for Wrench<T> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<T: Real> AddAssign for Wrench<T> {
    fn add_assign(&mut self, other: Self) {
        self.force += other.force;
        self.torque += other.torque;
    }
}

/// The kinds of force the solver computes, in a fixed order (the order of
/// [`ForceKind::ALL`], of [`ForceBreakdown`]'s entries and of every consumer's lists).
///
/// The hydrodynamic kinds (all but [`ForceKind::Hydrostatic`]) each have a term in
/// [`HydrodynamicParams`](crate::HydrodynamicParams), switched on and off and read by kind
/// ([`HydrodynamicParams::is_on`](crate::HydrodynamicParams::is_on),
/// [`HydrodynamicParams::set_coefficient`](crate::HydrodynamicParams::set_coefficient)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum ForceKind {
    /// Hydrostatic pressure `ρ g d` (buoyancy and its righting moment).
    Hydrostatic,
    /// The seed paper's stabiliser: linear and quadratic damping of the body's motion.
    Damping,
    /// Skin friction (ITTC 1957).
    Viscous,
    /// Pressure drag on faces moving into the water.
    PressureDrag,
    /// Suction on faces moving away from the water.
    Suction,
    /// Slamming on faces entering the water.
    Slamming,
    /// Air resistance on the dry part.
    Air,
    /// Radiation: the added mass and wave damping of the body's own motion (6 × 6
    /// matrices, [`RadiationCoefficients`](crate::radiation::RadiationCoefficients)). A
    /// body-level term that needs the body's mass: applied by the integrator adapter
    /// (hull-rapier); hull-core's step returns zero for it.
    Radiation,
}

impl ForceKind {
    /// How many kinds there are.
    pub const COUNT: usize = 8;

    /// Every kind, in order.
    pub const ALL: [ForceKind; Self::COUNT] = [
        Self::Hydrostatic,
        Self::Damping,
        Self::Viscous,
        Self::PressureDrag,
        Self::Suction,
        Self::Slamming,
        Self::Air,
        Self::Radiation,
    ];

    /// The kind's position in [`ForceKind::ALL`].
    #[inline]
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The kind's name, `snake_case` (`"pressure_drag"`): the key in the recorder's
    /// statistics and in Python's `Forces.breakdown` and `Params`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Hydrostatic => "hydrostatic",
            Self::Damping => "damping",
            Self::Viscous => "viscous",
            Self::PressureDrag => "pressure_drag",
            Self::Suction => "suction",
            Self::Slamming => "slamming",
            Self::Air => "air",
            Self::Radiation => "radiation",
        }
    }

    /// The kind of that [`name`](ForceKind::name), if there is one.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// Whether the kind is a hydrodynamic term (every kind but the hydrostatic pressure,
    /// which always acts).
    pub const fn is_hydrodynamic(self) -> bool {
        !matches!(self, Self::Hydrostatic)
    }
}

impl core::fmt::Display for ForceKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// The force and torque of each kind; they add up to the total. Indexed by [`ForceKind`]:
/// `breakdown[ForceKind::Hydrostatic].force`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceBreakdown<T: nalgebra::Scalar> {
    wrenches: [Wrench<T>; ForceKind::COUNT],
}

impl<T: Real> ForceBreakdown<T> {
    /// Every kind zero.
    pub fn zero() -> Self {
        Self { wrenches: [Wrench::zero(); ForceKind::COUNT] }
    }

    /// The kinds with their wrenches, in [`ForceKind::ALL`]'s order.
    pub fn iter(&self) -> impl Iterator<Item = (ForceKind, Wrench<T>)> + '_ {
        ForceKind::ALL.into_iter().zip(self.wrenches.iter().copied())
    }

    /// The sum of every kind, added in [`ForceKind::ALL`]'s order.
    pub fn total(&self) -> Wrench<T> {
        let mut total = Wrench::zero();
        for w in &self.wrenches {
            total += *w;
        }
        total
    }

    /// Whether every kind is finite.
    pub fn is_finite(&self) -> bool {
        self.wrenches.iter().all(Wrench::is_finite)
    }
}

impl<T: Real> Default for ForceBreakdown<T> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<T: nalgebra::Scalar> Index<ForceKind> for ForceBreakdown<T> {
    type Output = Wrench<T>;
    #[inline]
    fn index(&self, kind: ForceKind) -> &Wrench<T> {
        &self.wrenches[kind.index()]
    }
}

impl<T: nalgebra::Scalar> IndexMut<ForceKind> for ForceBreakdown<T> {
    #[inline]
    fn index_mut(&mut self, kind: ForceKind) -> &mut Wrench<T> {
        &mut self.wrenches[kind.index()]
    }
}

/// Kind by kind: the breakdown of two hulls of one body, or of two steps.
impl<T: Real> AddAssign for ForceBreakdown<T> {
    fn add_assign(&mut self, other: Self) {
        for (sum, add) in self.wrenches.iter_mut().zip(other.wrenches) {
            *sum += add;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_are_listed_once_in_order_with_unique_names() {
        for (i, kind) in ForceKind::ALL.into_iter().enumerate() {
            assert_eq!(kind.index(), i);
            assert_eq!(ForceKind::from_name(kind.name()), Some(kind));
        }
        assert_eq!(ForceKind::from_name("buoyancy"), None);
        assert!(!ForceKind::Hydrostatic.is_hydrodynamic());
        assert!(ForceKind::ALL[1..].iter().all(|k| k.is_hydrodynamic()));
    }

    #[test]
    fn breakdown_indexes_adds_and_totals() {
        let mut a = ForceBreakdown::<f64>::zero();
        for (i, kind) in ForceKind::ALL.into_iter().enumerate() {
            a[kind].force.x = i as f64;
            a[kind].torque.z = 1.0;
        }
        let mut b = a;
        b += a;
        assert_eq!(b[ForceKind::Air].force.x, 12.0);
        // 0 + 1 + ... + 7 over the eight kinds.
        assert_eq!(a.total().force.x, 28.0);
        assert_eq!(a.total().torque.z, 8.0);
        assert_eq!(a.iter().count(), ForceKind::COUNT);
        assert!(a.is_finite());
        a[ForceKind::Suction].force.y = f64::NAN;
        assert!(!a.is_finite());
    }
}
