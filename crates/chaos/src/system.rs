//! Dynamical systems: a three-dimensional autonomous flow `d state / dt = f(state)`.

use crate::error::{require_finite, ChaosError, Result};
use serde::{Deserialize, Serialize};

/// One of a state's three variables `[x, y, z]`: the axis a mapping reads, an offset
/// moves, or a figure draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StateAxis {
    X,
    Y,
    Z,
}

impl StateAxis {
    /// The three, in a state's order.
    pub const ALL: [StateAxis; 3] = [StateAxis::X, StateAxis::Y, StateAxis::Z];

    /// The variable's place in a state `[x, y, z]`.
    pub fn index(self) -> usize {
        match self {
            StateAxis::X => 0,
            StateAxis::Y => 1,
            StateAxis::Z => 2,
        }
    }

    /// The variable's name: `"x"`, `"y"` or `"z"`.
    pub fn name(self) -> &'static str {
        ["x", "y", "z"][self.index()]
    }

    /// The variable's value in `state`.
    pub fn of(self, state: &[f64; 3]) -> f64 {
        state[self.index()]
    }
}

/// A three-dimensional autonomous flow whose trajectories carry a variation.
pub trait DynamicalSystem: Send + Sync {
    /// The system's name (`"lorenz"`, `"rossler"`).
    fn name(&self) -> &'static str;
    /// Its three parameters, in the order the command line takes them.
    fn params(&self) -> [f64; 3];
    /// The vector field at `state`.
    fn derivative(&self, state: [f64; 3]) -> [f64; 3];
    /// The reference initial condition used when none is given.
    fn default_initial_condition(&self) -> [f64; 3];
    /// The time span the reference trajectory covers by default: long enough for the
    /// units to spread over many loops of the attractor (see `docs/variation.md`).
    fn default_duration(&self) -> f64;
}

/// The Lorenz system: `x' = sigma (y - x)`, `y' = x (r - z) - y`, `z' = x y - b z`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Lorenz {
    pub sigma: f64,
    pub r: f64,
    pub b: f64,
}

impl Default for Lorenz {
    /// Lorenz's classic parameters, as Dabby (1996) used them: 10, 28, 8/3.
    fn default() -> Self {
        Lorenz {
            sigma: 10.0,
            r: 28.0,
            b: 8.0 / 3.0,
        }
    }
}

impl DynamicalSystem for Lorenz {
    fn name(&self) -> &'static str {
        "lorenz"
    }
    fn params(&self) -> [f64; 3] {
        [self.sigma, self.r, self.b]
    }
    fn derivative(&self, [x, y, z]: [f64; 3]) -> [f64; 3] {
        [
            self.sigma * (y - x),
            x * (self.r - z) - y,
            x * y - self.b * z,
        ]
    }
    /// (10, 10, 10): from Dabby's (1, 1, 1) the trajectory first spirals out slowly on
    /// one wing (on a 1123-unit source, 326 units in one stretch without a change of
    /// wing); from (10, 10, 10) it changes wing within 10 units and never stays on one
    /// wing for more than 73 (see docs/variation.md).
    fn default_initial_condition(&self) -> [f64; 3] {
        [10.0, 10.0, 10.0]
    }
    fn default_duration(&self) -> f64 {
        LORENZ_DEFAULT_DURATION
    }
}

/// The Rossler system: `x' = -y - z`, `y' = x + a y`, `z' = b + z (x - c)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rossler {
    pub a: f64,
    pub b: f64,
    pub c: f64,
}

impl Default for Rossler {
    /// Rossler's chaotic parameters 0.2, 0.2, 5.7.
    fn default() -> Self {
        Rossler {
            a: 0.2,
            b: 0.2,
            c: 5.7,
        }
    }
}

impl DynamicalSystem for Rossler {
    fn name(&self) -> &'static str {
        "rossler"
    }
    fn params(&self) -> [f64; 3] {
        [self.a, self.b, self.c]
    }
    fn derivative(&self, [x, y, z]: [f64; 3]) -> [f64; 3] {
        [-y - z, x + self.a * y, self.b + z * (x - self.c)]
    }
    fn default_initial_condition(&self) -> [f64; 3] {
        [1.0, 1.0, 1.0]
    }
    fn default_duration(&self) -> f64 {
        ROSSLER_DEFAULT_DURATION
    }
}

/// Default reference span of the Lorenz system, in its time units (about 55 loops of
/// about 0.75 each, switching wings about 30 times).
pub const LORENZ_DEFAULT_DURATION: f64 = 40.0;
/// Default reference span of the Rossler system (about 100 loops of about 6 each; its
/// largest Lyapunov exponent is about 0.07, a tenth of Lorenz's, so it needs longer).
pub const ROSSLER_DEFAULT_DURATION: f64 = 600.0;

/// The systems the command offers, by name.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", tag = "system")]
pub enum System {
    Lorenz(Lorenz),
    Rossler(Rossler),
}

/// Which system, without its parameters: the choice `--system` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SystemKind {
    #[default]
    Lorenz,
    Rossler,
}

impl SystemKind {
    /// Every kind.
    pub const ALL: [SystemKind; 2] = [SystemKind::Lorenz, SystemKind::Rossler];

    /// The kind's name, as `--system` and the variation map spell it.
    pub fn name(self) -> &'static str {
        match self {
            SystemKind::Lorenz => "lorenz",
            SystemKind::Rossler => "rossler",
        }
    }

    /// The kind named `name` (one of [`System::NAMES`]).
    pub fn from_name(name: &str) -> Result<SystemKind> {
        SystemKind::ALL
            .into_iter()
            .find(|kind| kind.name() == name)
            .ok_or_else(|| ChaosError::UnknownName {
                what: "system",
                got: name.to_string(),
                expected: System::NAMES,
            })
    }
}

impl std::str::FromStr for SystemKind {
    type Err = ChaosError;
    fn from_str(name: &str) -> Result<SystemKind> {
        SystemKind::from_name(name)
    }
}

impl std::fmt::Display for SystemKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl System {
    /// The names [`System::from_name`] accepts.
    pub const NAMES: &'static str = "lorenz, rossler";

    /// The named system with its default parameters, or with `params` when given.
    /// Parameters must be finite.
    pub fn from_name(name: &str, params: Option<[f64; 3]>) -> Result<System> {
        check_params(params)?;
        System::of_kind(SystemKind::from_name(name)?, params)
    }

    /// A system of `kind` with its default parameters, or with `params` when given.
    /// Parameters must be finite.
    pub fn of_kind(kind: SystemKind, params: Option<[f64; 3]>) -> Result<System> {
        check_params(params)?;
        Ok(match kind {
            SystemKind::Lorenz => System::Lorenz(match params {
                Some([sigma, r, b]) => Lorenz { sigma, r, b },
                None => Lorenz::default(),
            }),
            SystemKind::Rossler => System::Rossler(match params {
                Some([a, b, c]) => Rossler { a, b, c },
                None => Rossler::default(),
            }),
        })
    }

    /// The system as a trait object.
    pub fn as_dynamical(&self) -> &dyn DynamicalSystem {
        match self {
            System::Lorenz(system) => system,
            System::Rossler(system) => system,
        }
    }
}

/// Refuses a non-finite system parameter, naming its place.
fn check_params(params: Option<[f64; 3]>) -> Result<()> {
    for (index, value) in params.iter().flatten().enumerate() {
        require_finite(&format!("system parameter {}", index + 1), *value)?;
    }
    Ok(())
}

impl Default for System {
    fn default() -> Self {
        System::Lorenz(Lorenz::default())
    }
}

impl DynamicalSystem for System {
    fn name(&self) -> &'static str {
        self.as_dynamical().name()
    }
    fn params(&self) -> [f64; 3] {
        self.as_dynamical().params()
    }
    fn derivative(&self, state: [f64; 3]) -> [f64; 3] {
        self.as_dynamical().derivative(state)
    }
    fn default_initial_condition(&self) -> [f64; 3] {
        self.as_dynamical().default_initial_condition()
    }
    fn default_duration(&self) -> f64 {
        self.as_dynamical().default_duration()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lorenz_fixed_points_are_stationary() {
        let lorenz = Lorenz::default();
        let c = (lorenz.b * (lorenz.r - 1.0)).sqrt();
        for state in [
            [0.0, 0.0, 0.0],
            [c, c, lorenz.r - 1.0],
            [-c, -c, lorenz.r - 1.0],
        ] {
            let d = lorenz.derivative(state);
            assert!(d.iter().all(|v| v.abs() < 1e-12), "{d:?}");
        }
    }

    #[test]
    fn names_and_parameters() {
        let system = System::from_name("rossler", Some([0.1, 0.1, 14.0])).unwrap();
        assert_eq!(system.name(), "rossler");
        assert_eq!(system.params(), [0.1, 0.1, 14.0]);
        assert!(matches!(
            System::from_name("duffing", None),
            Err(ChaosError::UnknownName { .. })
        ));
        assert!(matches!(
            System::from_name("lorenz", Some([10.0, f64::NAN, 1.0])),
            Err(ChaosError::NotFinite { .. })
        ));
    }
}
