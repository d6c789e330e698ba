//! The call-state machine of FMI 2.0 Co-Simulation (standard section 4.2.4), as a table.
//!
//! Each function has a bit mask of the states it may be called in, so the whole machine
//! reads at a glance below. Conditions that depend on the variable (which variables may be
//! set in which state) live with the variables in `values.rs`.

/// The states of an instance. `StepInProgress` never occurs: the FMU is not asynchronous.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl ModelState {
    pub const fn bit(self) -> u16 {
        1 << self as u16
    }

    pub const ALL: [ModelState; 8] = [
        ModelState::Instantiated,
        ModelState::InitializationMode,
        ModelState::StepComplete,
        ModelState::StepFailed,
        ModelState::StepCanceled,
        ModelState::Terminated,
        ModelState::Error,
        ModelState::Fatal,
    ];
}

const I: u16 = ModelState::Instantiated.bit();
const N: u16 = ModelState::InitializationMode.bit();
const C: u16 = ModelState::StepComplete.bit();
const F: u16 = ModelState::StepFailed.bit();
const X: u16 = ModelState::StepCanceled.bit();
const T: u16 = ModelState::Terminated.bit();
const E: u16 = ModelState::Error.bit();
const Z: u16 = ModelState::Fatal.bit();

/// Every function that takes an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetValues,
    SetValues,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

impl Function {
    /// The states in which the standard allows the call.
    pub const fn allowed(self) -> u16 {
        use Function::*;
        match self {
            SetDebugLogging => I | N | C | F | X | T | E,
            FreeInstance => I | N | C | F | X | T | E | Z,
            SetupExperiment | EnterInitializationMode => I,
            ExitInitializationMode => N,
            Terminate => C | F,
            Reset => I | N | C | F | X | T | E,
            GetValues => N | C | F | X | T | E,
            SetValues => I | N | C,
            GetFmuState => I | N | C | F | X | T | E,
            SetFmuState | FreeFmuState => I | N | C | F | X | T | E,
            SerializedFmuStateSize | SerializeFmuState | DeSerializeFmuState => I | N | C | F | X | T | E,
            GetDirectionalDerivative => N | C | F | X | T | E,
            SetRealInputDerivatives => I | N | C,
            GetRealOutputDerivatives => C | F | X | T | E,
            DoStep => C,
            // Only while an asynchronous step is in progress, which never happens here.
            CancelStep => 0,
            GetStatus => C | F | T,
        }
    }

    pub fn is_allowed_in(self, state: ModelState) -> bool {
        self.allowed() & state.bit() != 0
    }

    /// The states the call is allowed in, for messages.
    pub fn allowed_states(self) -> String {
        let names: Vec<String> =
            ModelState::ALL.iter().filter(|s| self.is_allowed_in(**s)).map(|s| format!("{s:?}")).collect();
        if names.is_empty() {
            "none (the FMU never runs a step asynchronously)".into()
        } else {
            names.join(", ")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_only_after_initialisation() {
        assert!(Function::DoStep.is_allowed_in(ModelState::StepComplete));
        for s in ModelState::ALL {
            if s != ModelState::StepComplete {
                assert!(!Function::DoStep.is_allowed_in(s), "{s:?}");
            }
        }
    }

    #[test]
    fn nothing_but_free_after_fatal() {
        assert!(Function::FreeInstance.is_allowed_in(ModelState::Fatal));
        assert!(!Function::Reset.is_allowed_in(ModelState::Fatal));
        assert!(!Function::GetValues.is_allowed_in(ModelState::Fatal));
    }

    #[test]
    fn messages_list_states() {
        assert_eq!(Function::ExitInitializationMode.allowed_states(), "InitializationMode");
        assert!(Function::CancelStep.allowed_states().starts_with("none"));
    }
}
