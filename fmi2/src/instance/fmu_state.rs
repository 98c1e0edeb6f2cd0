//! The FMU-state functions on the safe side: the state is a copy of the whole instance core.

use super::*;
use crate::functions;
use crate::state::StateError;

impl<M: Model> Instance<M> {
    // ----- FMU state -------------------------------------------------------------------------

    /// fmi2GetFMUstate: a copy of the whole instance state.
    pub fn get_fmu_state(&self) -> CallResult<Snapshot<M>> {
        self.check(&functions::GET_FMU_STATE)?;
        Ok(self.core.clone())
    }

    fn check_snapshot(&self, function: &'static str, snapshot: &Snapshot<M>) -> CallResult<()> {
        if snapshot.interface != self.core.interface {
            return Err(Fmi2Error::BadFmuState {
                function,
                reason: format!(
                    "it was taken from a {:?} instance, this one is {:?}",
                    snapshot.interface, self.core.interface
                ),
            });
        }
        Ok(())
    }

    /// fmi2SetFMUstate: restores a copy taken by [`Instance::get_fmu_state`] (from this or
    /// another instance of the same FMU and interface).
    pub fn set_fmu_state(&mut self, snapshot: &Snapshot<M>) -> CallResult {
        const F: &str = "fmi2SetFMUstate";
        self.check(&functions::SET_FMU_STATE)?;
        self.check_snapshot(F, snapshot)?;
        self.core = snapshot.clone();
        self.logger.event(&format!(
            "FMU state restored: t = {} s, {}",
            self.core.time, self.core.phase
        ));
        Ok(Status::Ok)
    }

    /// Checks a call of an FMU-state function that the C shell implements (fmi2FreeFMUstate,
    /// fmi2SerializedFMUstateSize, fmi2SerializeFMUstate) against the table.
    pub fn require_fmu_state_call(&self, function: &'static Function) -> CallResult<()> {
        self.check(function)
    }

    /// fmi2DeSerializeFMUstate: reads a serialized state and checks it against this instance.
    pub fn deserialize_fmu_state(&self, bytes: &[u8]) -> CallResult<Snapshot<M>> {
        const F: &str = "fmi2DeSerializeFMUstate";
        self.check(&functions::DE_SERIALIZE_FMU_STATE)?;
        let snapshot =
            Snapshot::<M>::deserialize(bytes).map_err(|e: StateError| Fmi2Error::BadFmuState {
                function: F,
                reason: e.to_string(),
            })?;
        self.check_snapshot(F, &snapshot)?;
        Ok(snapshot)
    }
}
