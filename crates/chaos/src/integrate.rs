//! Trajectories through ode_solvers: fixed-step RK4 (the default) or adaptive Dopri5
//! sampled at fixed times, both returning one state every `stride` steps of `h`.
//!
//! Sample `k` is always computed the same way whatever the number of samples asked
//! for, so a reference and a variation from the same initial condition agree bit for
//! bit: RK4 is autonomous and fixed-step, so cutting it into chunks changes nothing;
//! Dopri5 runs in windows of whole sample intervals (about [`DOPRI5_WINDOW_TIME`], at
//! most [`DOPRI5_WINDOW_SAMPLES`]) that always end at the same times, each restarted
//! from the state at the end of the last (a shorter request is cut from full windows).

use crate::error::{require_finite, ChaosError, Result};
use crate::system::{DynamicalSystem, StateAxis};
use ode_solvers::{Dopri5, Rk4, Vector3};
use serde::{Deserialize, Serialize};

/// How to integrate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Integrator {
    /// Classic fourth-order Runge-Kutta with the fixed step `h` (Dabby 1996; the lab's code).
    Rk4,
    /// Dormand-Prince 5(4) with adaptive steps, its dense output sampled every `stride * h`.
    Dopri5 { rtol: f64, atol: f64 },
}

impl Integrator {
    /// The names [`Integrator::from_name`] accepts.
    pub const NAMES: &'static str = "rk4, dopri5";

    /// `rk4`, or `dopri5` with the default tolerances.
    pub fn from_name(name: &str) -> Result<Integrator> {
        match name {
            "rk4" => Ok(Integrator::Rk4),
            "dopri5" => Ok(Integrator::default_dopri5()),
            _ => Err(ChaosError::UnknownName {
                what: "integrator",
                got: name.to_string(),
                expected: Self::NAMES,
            }),
        }
    }

    /// Dopri5 with relative and absolute tolerances of 1e-10.
    pub fn default_dopri5() -> Integrator {
        Integrator::Dopri5 {
            rtol: 1e-10,
            atol: 1e-10,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Integrator::Rk4 => "rk4",
            Integrator::Dopri5 { .. } => "dopri5",
        }
    }
}

impl std::str::FromStr for Integrator {
    type Err = ChaosError;
    fn from_str(name: &str) -> Result<Integrator> {
        Integrator::from_name(name)
    }
}

impl std::fmt::Display for Integrator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The step `h` (default 0.01, Dabby's).
pub const DEFAULT_STEP: f64 = 0.01;
/// A state farther than this from the origin, or not finite, means divergence.
pub const DEFAULT_ESCAPE_RADIUS: f64 = 1e6;
/// At most this many sample intervals per Dopri5 window.
pub const DOPRI5_WINDOW_SAMPLES: usize = 64;
/// Dopri5 steps are at most this many times `h` (its error estimate alone can accept
/// one huge first step over a long window).
pub const DOPRI5_MAX_STEP_IN_H: f64 = 10.0;
/// A Dopri5 window spans about this much time (at least one sample interval).
pub const DOPRI5_WINDOW_TIME: f64 = 10.0;
/// RK4 steps per ode_solvers call (bounds the memory of its stored output).
const RK4_CHUNK_STEPS: usize = 1 << 16;

/// How a trajectory is sampled: the step `h`, one sample every `stride` steps, the
/// integrator, and the escape radius beyond which it counts as diverged.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sampling {
    pub step: f64,
    pub stride: usize,
    pub integrator: Integrator,
    pub escape_radius: f64,
}

impl Default for Sampling {
    fn default() -> Self {
        Sampling {
            step: DEFAULT_STEP,
            stride: 1,
            integrator: Integrator::Rk4,
            escape_radius: DEFAULT_ESCAPE_RADIUS,
        }
    }
}

impl Sampling {
    /// Checks every number: a finite positive step and radius, a stride of at least 1,
    /// finite positive tolerances.
    pub fn validate(&self) -> Result<()> {
        let positive = |what: &str, value: f64| -> Result<()> {
            require_finite(what, value)?;
            if value > 0.0 {
                Ok(())
            } else {
                Err(ChaosError::OutOfRange {
                    what: what.to_string(),
                    expected: "a positive number".into(),
                    got: value.to_string(),
                })
            }
        };
        positive("the step h", self.step)?;
        positive("the escape radius", self.escape_radius)?;
        if self.stride == 0 {
            return Err(ChaosError::OutOfRange {
                what: "the stride".into(),
                expected: "at least 1 step".into(),
                got: "0".into(),
            });
        }
        if let Integrator::Dopri5 { rtol, atol } = self.integrator {
            positive("the Dopri5 relative tolerance", rtol)?;
            positive("the Dopri5 absolute tolerance", atol)?;
        }
        Ok(())
    }

    /// The time between two samples.
    pub fn sample_interval(&self) -> f64 {
        self.step * self.stride as f64
    }
}

/// The flow as ode_solvers sees it; stops the integration when the state escapes.
struct Flow<'a> {
    system: &'a dyn DynamicalSystem,
    escape_radius: f64,
}

impl Flow<'_> {
    fn escaped(&self, y: &Vector3<f64>) -> bool {
        !(y.iter().all(|v| v.is_finite()) && y.norm() <= self.escape_radius)
    }
}

impl ode_solvers::System<f64, Vector3<f64>> for Flow<'_> {
    fn system(&self, _t: f64, y: &Vector3<f64>, dy: &mut Vector3<f64>) {
        let d = self.system.derivative([y[0], y[1], y[2]]);
        dy.copy_from_slice(&d);
    }

    fn solout(&mut self, _t: f64, y: &Vector3<f64>, _dy: &Vector3<f64>) -> bool {
        self.escaped(y)
    }
}

/// `samples` states of `system` from `initial`, sample `k` at time `k * stride * h`
/// (sample 0 is `initial` itself: no transient is thrown away).
pub fn sample_trajectory(
    system: &dyn DynamicalSystem,
    initial: [f64; 3],
    sampling: &Sampling,
    samples: usize,
) -> Result<Vec<[f64; 3]>> {
    sampling.validate()?;
    for axis in StateAxis::ALL {
        require_finite(
            &format!("the initial condition's {}", axis.name()),
            axis.of(&initial),
        )?;
    }
    for (index, value) in system.params().iter().enumerate() {
        require_finite(
            &format!("{} parameter {}", system.name(), index + 1),
            *value,
        )?;
    }
    samples
        .checked_mul(sampling.stride)
        .filter(|steps| *steps <= 1usize << 40)
        .ok_or_else(|| ChaosError::OutOfRange {
            what: "the trajectory's length".into(),
            expected: "at most 2^40 steps".into(),
            got: format!("{samples} samples of {} steps", sampling.stride),
        })?;
    let flow = Flow {
        system,
        escape_radius: sampling.escape_radius,
    };
    let diverged = |sample: usize| ChaosError::Diverged {
        system: system.name().to_string(),
        x: initial[0],
        y: initial[1],
        z: initial[2],
        bound: sampling.escape_radius,
        time: sample as f64 * sampling.sample_interval(),
        sample,
    };
    if flow.escaped(&Vector3::from(initial)) {
        return Err(diverged(0));
    }
    let mut out: Vec<[f64; 3]> = Vec::with_capacity(samples);
    if samples == 0 {
        return Ok(out);
    }
    out.push(initial);
    let mut state = Vector3::from(initial);
    match sampling.integrator {
        Integrator::Rk4 => {
            let stride = sampling.stride;
            let chunk_samples = (RK4_CHUNK_STEPS / stride).max(1);
            while out.len() < samples {
                let wanted = chunk_samples.min(samples - out.len());
                let steps = wanted * stride;
                // ode_solvers takes ceil((x_end - x) / h) steps: aim half a step short.
                let x_end = (steps as f64 - 0.5) * sampling.step;
                let mut solver = Rk4::new(
                    Flow {
                        system,
                        escape_radius: sampling.escape_radius,
                    },
                    0.0,
                    state,
                    x_end,
                    sampling.step,
                );
                solver
                    .integrate()
                    .map_err(|e| ChaosError::Integration(e.to_string()))?;
                let states = solver.y_out();
                for k in 1..=wanted {
                    match states.get(k * stride) {
                        Some(y) if !flow.escaped(y) => out.push([y[0], y[1], y[2]]),
                        _ => return Err(diverged(out.len())),
                    }
                }
                state = states[wanted * stride];
            }
        }
        Integrator::Dopri5 { rtol, atol } => {
            let interval = sampling.sample_interval();
            // Windows of about DOPRI5_WINDOW_TIME time units, whole sample intervals,
            // with a step budget that grows with the window.
            let window_samples =
                ((DOPRI5_WINDOW_TIME / interval).floor() as usize).clamp(1, DOPRI5_WINDOW_SAMPLES);
            // The window runs half an interval past its last sample: ode_solvers' dense
            // output extrapolates a sample that falls exactly on the window's end.
            let window_end = interval * (window_samples as f64 + 0.5);
            let step_budget =
                (window_end / DOPRI5_WINDOW_TIME).ceil().clamp(1.0, 4e4) as u32 * 100_000;
            while out.len() < samples {
                let mut solver = Dopri5::from_param(
                    Flow {
                        system,
                        escape_radius: sampling.escape_radius,
                    },
                    0.0,
                    window_end,
                    interval,
                    state,
                    rtol,
                    atol,
                    0.9,
                    0.04,
                    0.2,
                    10.0,
                    window_end.min(DOPRI5_MAX_STEP_IN_H * sampling.step),
                    0.0,
                    step_budget,
                    1000,
                    ode_solvers::OutputType::Dense,
                );
                if let Err(error) = solver.integrate() {
                    // An escaping state makes the step size collapse before solout sees it.
                    let escaped = solver.y_out().iter().any(|y| flow.escaped(y));
                    return if escaped
                        || matches!(
                            error,
                            ode_solvers::dop_shared::IntegrationError::StepSizeUnderflow { .. }
                        ) {
                        Err(diverged(out.len()))
                    } else {
                        Err(ChaosError::Integration(error.to_string()))
                    };
                }
                let states = solver.y_out();
                // Dense output at 0, dt, ..., W dt; the next window starts from W dt.
                for k in 1..=window_samples {
                    let sample = match states.get(k) {
                        Some(y) if !flow.escaped(y) => [y[0], y[1], y[2]],
                        _ => return Err(diverged(out.len())),
                    };
                    if out.len() < samples {
                        out.push(sample);
                    }
                }
                state = states[window_samples];
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::{Lorenz, Rossler};

    fn rk4(stride: usize) -> Sampling {
        Sampling {
            stride,
            ..Sampling::default()
        }
    }

    #[test]
    fn a_prefix_of_a_longer_trajectory_is_bit_identical() {
        let lorenz = Lorenz::default();
        for sampling in [
            rk4(3),
            Sampling {
                integrator: Integrator::default_dopri5(),
                ..rk4(3)
            },
        ] {
            let short = sample_trajectory(&lorenz, [1.0, 1.0, 1.0], &sampling, 100).unwrap();
            let long = sample_trajectory(&lorenz, [1.0, 1.0, 1.0], &sampling, 1000).unwrap();
            assert_eq!(short.len(), 100);
            assert_eq!(long.len(), 1000);
            assert_eq!(short[..], long[..100]);
        }
    }

    #[test]
    fn stride_samples_every_stride_th_step() {
        let lorenz = Lorenz::default();
        let every = sample_trajectory(&lorenz, [1.0, 1.0, 1.0], &rk4(1), 301).unwrap();
        let strided = sample_trajectory(&lorenz, [1.0, 1.0, 1.0], &rk4(3), 101).unwrap();
        for (k, state) in strided.iter().enumerate() {
            assert_eq!(*state, every[3 * k]);
        }
    }

    #[test]
    fn rk4_and_dopri5_agree_over_a_short_span() {
        // Sample intervals of 0.01 (several per Dopri5 step) and of 0.5 (many steps per
        // interval, one sample per window), and Rossler over one interval of 54.55.
        let cases: [(&dyn DynamicalSystem, usize, usize); 3] = [
            (&Lorenz::default(), 10, 200),
            (&Lorenz::default(), 500, 5),
            (&Rossler::default(), 54_550, 3),
        ];
        for (system, stride, samples) in cases {
            let sampling = Sampling {
                step: 0.001,
                stride,
                ..Sampling::default()
            };
            let a = sample_trajectory(system, [-1.0, 0.5, 0.2], &sampling, samples).unwrap();
            let dopri = Sampling {
                integrator: Integrator::default_dopri5(),
                ..sampling
            };
            let b = sample_trajectory(system, [-1.0, 0.5, 0.2], &dopri, samples).unwrap();
            assert_eq!(b.len(), samples);
            // A couple of Lorenz time units, or Rossler's slower chaos: both integrators
            // are accurate to far better than 1e-4 here.
            for (p, q) in a.iter().zip(&b) {
                for axis in 0..3 {
                    assert!(
                        (p[axis] - q[axis]).abs() < 1e-4,
                        "stride {stride}: {p:?} vs {q:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn lorenz_stays_on_its_attractor() {
        let states =
            sample_trajectory(&Lorenz::default(), [1.0, 1.0, 1.0], &rk4(1), 10_000).unwrap();
        assert!(states
            .iter()
            .all(|s| s[0].abs() < 30.0 && s[2] > -1.0 && s[2] < 60.0));
        // Both wings are visited.
        assert!(states.iter().any(|s| s[0] > 10.0) && states.iter().any(|s| s[0] < -10.0));
    }

    #[test]
    fn divergence_and_bad_numbers_are_errors() {
        let unstable = Lorenz {
            sigma: 10.0,
            r: 28.0,
            b: -1.0,
        };
        for integrator in [Integrator::Rk4, Integrator::default_dopri5()] {
            let sampling = Sampling {
                integrator,
                ..rk4(1)
            };
            let error =
                sample_trajectory(&unstable, [1.0, 1.0, 1.0], &sampling, 10_000).unwrap_err();
            assert!(matches!(error, ChaosError::Diverged { .. }), "{error}");
        }
        let lorenz = Lorenz::default();
        let nan_ic = sample_trajectory(&lorenz, [f64::NAN, 1.0, 1.0], &rk4(1), 10);
        assert!(matches!(nan_ic, Err(ChaosError::NotFinite { .. })));
        let bad_step = Sampling {
            step: f64::NAN,
            ..rk4(1)
        };
        assert!(matches!(
            sample_trajectory(&lorenz, [1.0, 1.0, 1.0], &bad_step, 10),
            Err(ChaosError::NotFinite { .. })
        ));
        let zero_step = Sampling {
            step: 0.0,
            ..rk4(1)
        };
        assert!(matches!(
            sample_trajectory(&lorenz, [1.0, 1.0, 1.0], &zero_step, 10),
            Err(ChaosError::OutOfRange { .. })
        ));
        assert!(matches!(
            sample_trajectory(&lorenz, [1.0, 1.0, 1.0], &rk4(0), 10),
            Err(ChaosError::OutOfRange { .. })
        ));
        let nan_params = Rossler {
            a: f64::NAN,
            b: 0.2,
            c: 5.7,
        };
        assert!(matches!(
            sample_trajectory(&nan_params, [1.0, 1.0, 1.0], &rk4(1), 10),
            Err(ChaosError::NotFinite { .. })
        ));
    }
}
