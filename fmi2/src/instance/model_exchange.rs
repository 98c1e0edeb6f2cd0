//! The Model Exchange functions: time, continuous states, derivatives, nominals, event mode.

use super::*;
use crate::functions;

impl<M: Model> Instance<M> {
    // ----- Model Exchange ----------------------------------------------------------------------

    fn check_state_count(&self, function: &'static str, n: usize) -> CallResult<()> {
        let expected = M::CONTINUOUS_STATES.len();
        if n == expected {
            Ok(())
        } else {
            Err(Fmi2Error::InvalidArgument {
                function,
                reason: format!("nx = {n}, but the FMU has {expected} continuous states"),
            })
        }
    }

    /// fmi2SetTime.
    pub fn set_time(&mut self, time: f64) -> CallResult {
        const F: &str = "fmi2SetTime";
        self.check(&functions::SET_TIME)?;
        if !time.is_finite() {
            return Err(Fmi2Error::InvalidArgument {
                function: F,
                reason: format!("time = {time} is not finite"),
            });
        }
        self.core.time = time;
        Ok(Status::Ok)
    }

    /// fmi2SetContinuousStates: all-or-nothing, every value must be finite (else fmi2Error) and
    /// the states in the model's domain (else fmi2Discard).
    pub fn set_continuous_states(&mut self, x: &[f64]) -> CallResult {
        const F: &str = "fmi2SetContinuousStates";
        self.check(&functions::SET_CONTINUOUS_STATES)?;
        self.check_state_count(F, x.len())?;
        if let Some((i, value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            let name = M::info()
                .variable_named(M::CONTINUOUS_STATES[i].state)
                .map_or("?", |v| v.name);
            return Err(Fmi2Error::ValueRejected {
                name,
                value: value.to_string(),
                rule: "a finite number (the integrator diverged?)".to_owned(),
            });
        }
        self.core
            .model
            .check_continuous_states(x)
            .map_err(|reason| Fmi2Error::StatesDiscarded {
                function: F,
                reason,
            })?;
        self.core.model.set_continuous_states(x);
        Ok(Status::Ok)
    }

    /// fmi2GetContinuousStates.
    pub fn get_continuous_states(&self, x: &mut [f64]) -> CallResult {
        const F: &str = "fmi2GetContinuousStates";
        self.check(&functions::GET_CONTINUOUS_STATES)?;
        self.check_state_count(F, x.len())?;
        self.core.model.continuous_states(x);
        Ok(Status::Ok)
    }

    /// fmi2GetDerivatives.
    pub fn get_derivatives(&self, dx: &mut [f64]) -> CallResult {
        const F: &str = "fmi2GetDerivatives";
        self.check(&functions::GET_DERIVATIVES)?;
        self.check_state_count(F, dx.len())?;
        self.core.model.derivatives(dx);
        Ok(Status::Ok)
    }

    /// fmi2GetNominalsOfContinuousStates.
    pub fn get_nominals(&self, nominals: &mut [f64]) -> CallResult {
        const F: &str = "fmi2GetNominalsOfContinuousStates";
        self.check(&functions::GET_NOMINALS_OF_CONTINUOUS_STATES)?;
        self.check_state_count(F, nominals.len())?;
        for (out, state) in nominals.iter_mut().zip(M::CONTINUOUS_STATES) {
            *out = state.nominal;
        }
        Ok(Status::Ok)
    }

    /// fmi2GetEventIndicators: the model has none (it is continuous; its kinks need no events).
    pub fn get_event_indicators(&self, n: usize) -> CallResult {
        const F: &str = "fmi2GetEventIndicators";
        self.check(&functions::GET_EVENT_INDICATORS)?;
        if n != 0 {
            return Err(Fmi2Error::InvalidArgument {
                function: F,
                reason: format!("ni = {n}, but numberOfEventIndicators is 0"),
            });
        }
        Ok(Status::Ok)
    }

    /// fmi2EnterEventMode.
    pub fn enter_event_mode(&mut self) -> CallResult {
        self.check(&functions::ENTER_EVENT_MODE)?;
        self.core.phase = EventMode;
        Ok(Status::Ok)
    }

    /// fmi2NewDiscreteStates: no discrete states, no time events.
    pub fn new_discrete_states(&mut self) -> CallResult<EventInfo> {
        self.check(&functions::NEW_DISCRETE_STATES)?;
        Ok(EventInfo::default())
    }

    /// fmi2EnterContinuousTimeMode.
    pub fn enter_continuous_time_mode(&mut self) -> CallResult {
        self.check(&functions::ENTER_CONTINUOUS_TIME_MODE)?;
        self.core.phase = ContinuousTimeMode;
        Ok(Status::Ok)
    }

    /// fmi2CompletedIntegratorStep: never asks for event mode or termination.
    pub fn completed_integrator_step(&mut self) -> CallResult {
        self.check(&functions::COMPLETED_INTEGRATOR_STEP)?;
        let time = self.core.time;
        Ok(outcome_status(
            self.core
                .model
                .completed_integrator_step(time, &self.logger),
        ))
    }
}
