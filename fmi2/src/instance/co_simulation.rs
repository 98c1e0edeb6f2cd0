//! The co-simulation functions: fmi2DoStep, fmi2CancelStep, the status queries, input and output derivatives.

use super::*;
use crate::errors::Readable;
use crate::functions;

impl<M: Model> Instance<M> {
    /// fmi2DoStep: integrates one communication step on a copy of the model and keeps it only if
    /// the model succeeds.
    pub fn do_step(&mut self, current_time: f64, step: f64) -> CallResult {
        const F: &str = "fmi2DoStep";
        self.check(&functions::DO_STEP)?;
        let invalid = |reason: String| Fmi2Error::InvalidArgument {
            function: F,
            reason,
        };
        if !(step.is_finite() && step > 0.0) {
            return Err(invalid(format!(
                "communicationStepSize = {} must be finite and > 0",
                Readable(step)
            )));
        }
        if !current_time.is_finite() || !times_match(current_time, self.core.time) {
            return Err(invalid(format!(
                "currentCommunicationPoint = {} s is not the FMU's time {} s \
                 (steps must be contiguous; tolerance {:e} s)",
                Readable(current_time),
                Readable(self.core.time),
                time_tolerance(current_time, self.core.time)
            )));
        }
        let end = current_time + step;
        if let Some(stop) = self.core.stop_time
            && end > stop
            && !times_match(end, stop)
        {
            return Err(invalid(format!(
                "the step would end at {} s, beyond the stopTime {} s of fmi2SetupExperiment",
                Readable(end),
                Readable(stop)
            )));
        }
        let mut model = self.core.model.clone();
        match model.do_step(current_time, step, &self.logger) {
            Ok(outcome) => {
                self.core.model = model;
                self.core.time = end;
                self.core.last_step_status = outcome_status(outcome);
                Ok(self.core.last_step_status)
            }
            Err(e) => {
                self.core.last_step_status = Status::Discard;
                Err(Fmi2Error::StepDiscarded {
                    time: current_time,
                    step,
                    reason: e.to_string(),
                })
            }
        }
    }

    /// fmi2CancelStep: legal only while a step is pending, which never happens here.
    pub fn cancel_step(&self) -> CallResult {
        self.check(&functions::CANCEL_STEP)?;
        Ok(Status::Ok)
    }

    fn no_such_status(function: &'static str, kind: StatusKind) -> Fmi2Error {
        Fmi2Error::InvalidArgument {
            function,
            reason: format!(
                "{kind:?} is not available: it is defined only after fmi2DoStep returned \
                 fmi2Pending, and this FMU's steps are synchronous"
            ),
        }
    }

    /// fmi2GetStatus: no status kind applies (no asynchronous steps).
    pub fn get_status(&self, kind: StatusKind) -> CallResult<Status> {
        const F: &str = "fmi2GetStatus";
        self.check(&functions::GET_STATUS)?;
        Err(Self::no_such_status(F, kind))
    }

    /// fmi2GetRealStatus: fmi2LastSuccessfulTime is the FMU's time (a discarded step leaves it at
    /// the communication point where the step started).
    pub fn get_real_status(&self, kind: StatusKind) -> CallResult<f64> {
        const F: &str = "fmi2GetRealStatus";
        self.check(&functions::GET_REAL_STATUS)?;
        match kind {
            StatusKind::LastSuccessfulTime => Ok(self.core.time),
            _ => Err(Self::no_such_status(F, kind)),
        }
    }

    /// fmi2GetIntegerStatus: no integer status kinds exist in FMI 2.0.
    pub fn get_integer_status(&self, kind: StatusKind) -> CallResult<i32> {
        const F: &str = "fmi2GetIntegerStatus";
        self.check(&functions::GET_INTEGER_STATUS)?;
        Err(Self::no_such_status(F, kind))
    }

    /// fmi2GetBooleanStatus: fmi2Terminated is false (the FMU never asks to stop).
    pub fn get_boolean_status(&self, kind: StatusKind) -> CallResult<bool> {
        const F: &str = "fmi2GetBooleanStatus";
        self.check(&functions::GET_BOOLEAN_STATUS)?;
        match kind {
            StatusKind::Terminated => Ok(false),
            _ => Err(Self::no_such_status(F, kind)),
        }
    }

    /// fmi2GetStringStatus: fmi2PendingStatus only exists while a step is pending.
    pub fn get_string_status(&self, kind: StatusKind) -> CallResult<()> {
        const F: &str = "fmi2GetStringStatus";
        self.check(&functions::GET_STRING_STATUS)?;
        Err(Self::no_such_status(F, kind))
    }

    /// fmi2SetRealInputDerivatives: canInterpolateInputs is false.
    pub fn set_real_input_derivatives(&self) -> CallResult {
        const F: &str = "fmi2SetRealInputDerivatives";
        self.check(&functions::SET_REAL_INPUT_DERIVATIVES)?;
        Err(Fmi2Error::Unsupported {
            function: F,
            reason: "canInterpolateInputs=\"false\": inputs are held constant over each step",
        })
    }

    /// fmi2GetRealOutputDerivatives: maxOutputDerivativeOrder is 0.
    pub fn get_real_output_derivatives(&self) -> CallResult {
        const F: &str = "fmi2GetRealOutputDerivatives";
        self.check(&functions::GET_REAL_OUTPUT_DERIVATIVES)?;
        Err(Fmi2Error::Unsupported {
            function: F,
            reason: "maxOutputDerivativeOrder=\"0\"",
        })
    }
}
