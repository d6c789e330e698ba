//! The call-state machines of the interfaces, as tables: FMI 2.0 Co-Simulation (standard
//! section 4.2.4), FMI 2.0 Model Exchange (section 3.2.3), and FMI 3.0's two (section 4 and
//! 3 of that standard) over the same states.
//!
//! Each function has a bit mask of the states it may be called in, per interface, so every
//! machine reads at a glance below. Conditions that depend on the variable (which
//! variables may be set in which state) live with the variables in `values.rs`.

/// Which standard and which kind of instance the host asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    Fmi2CoSimulation,
    Fmi2ModelExchange,
    Fmi3CoSimulation,
    Fmi3ModelExchange,
}

impl Interface {
    pub const ALL: [Interface; 4] =
        [Interface::Fmi2CoSimulation, Interface::Fmi2ModelExchange, Interface::Fmi3CoSimulation, Interface::Fmi3ModelExchange];

    /// True for the interfaces where the host integrates the states.
    pub const fn is_model_exchange(self) -> bool {
        matches!(self, Interface::Fmi2ModelExchange | Interface::Fmi3ModelExchange)
    }

    /// The state an instance is in once initialisation has ended.
    pub const fn initialised(self) -> ModelState {
        if self.is_model_exchange() {
            ModelState::EventMode
        } else {
            ModelState::StepComplete
        }
    }
}

/// The states of an instance, over all interfaces. `StepInProgress` never occurs: the FMU
/// is not asynchronous. FMI 3.0's Step Mode is `StepComplete`, its Step Discarded
/// `StepFailed`.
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
    EventMode,
    ContinuousTimeMode,
}

impl ModelState {
    pub const fn bit(self) -> u16 {
        1 << self as u16
    }

    pub const ALL: [ModelState; 10] = [
        ModelState::Instantiated,
        ModelState::InitializationMode,
        ModelState::StepComplete,
        ModelState::StepFailed,
        ModelState::StepCanceled,
        ModelState::Terminated,
        ModelState::Error,
        ModelState::Fatal,
        ModelState::EventMode,
        ModelState::ContinuousTimeMode,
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
const V: u16 = ModelState::EventMode.bit();
const K: u16 = ModelState::ContinuousTimeMode.bit();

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
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

impl Function {
    /// The states in which FMI 2.0 Co-Simulation allows the call.
    const fn co_simulation(self) -> u16 {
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
            EnterEventMode | NewDiscreteStates | EnterContinuousTimeMode | CompletedIntegratorStep | SetTime
            | SetContinuousStates | GetDerivatives | GetEventIndicators | GetContinuousStates
            | GetNominalsOfContinuousStates => 0,
        }
    }

    /// The states in which FMI 2.0 Model Exchange allows the call.
    const fn model_exchange(self) -> u16 {
        use Function::*;
        match self {
            SetDebugLogging => I | N | V | K | T | E,
            FreeInstance => I | N | V | K | T | E | Z,
            SetupExperiment | EnterInitializationMode => I,
            ExitInitializationMode => N,
            Terminate => V | K,
            Reset => I | N | V | K | T | E,
            GetValues => N | V | K | T | E,
            SetValues => I | N | V | K,
            GetFmuState | SetFmuState | FreeFmuState => I | N | V | K | T | E,
            SerializedFmuStateSize | SerializeFmuState | DeSerializeFmuState => I | N | V | K | T | E,
            GetDirectionalDerivative => N | V | K | T | E,
            SetRealInputDerivatives | GetRealOutputDerivatives | DoStep | CancelStep | GetStatus => 0,
            EnterEventMode => V | K,
            NewDiscreteStates | EnterContinuousTimeMode => V,
            CompletedIntegratorStep | SetContinuousStates => K,
            SetTime => V | K,
            GetEventIndicators | GetContinuousStates => N | V | K | T | E,
            GetDerivatives => V | K | T | E,
            GetNominalsOfContinuousStates => I | V | K | T | E,
        }
    }

    /// The states in which `interface` allows the call.
    pub const fn allowed(self, interface: Interface) -> u16 {
        match interface {
            Interface::Fmi2CoSimulation | Interface::Fmi3CoSimulation => self.co_simulation(),
            Interface::Fmi2ModelExchange | Interface::Fmi3ModelExchange => self.model_exchange(),
        }
    }

    pub fn is_allowed_in(self, interface: Interface, state: ModelState) -> bool {
        self.allowed(interface) & state.bit() != 0
    }

    /// The states the call is allowed in, for messages.
    pub fn allowed_states(self, interface: Interface) -> String {
        let names: Vec<String> =
            ModelState::ALL.iter().filter(|s| self.is_allowed_in(interface, **s)).map(|s| format!("{s:?}")).collect();
        if names.is_empty() {
            format!("none: not a function of {interface:?}, or one this FMU never needs (it never runs a step asynchronously)")
        } else {
            names.join(", ")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CS: Interface = Interface::Fmi2CoSimulation;
    const ME: Interface = Interface::Fmi2ModelExchange;

    #[test]
    fn step_only_after_initialisation() {
        assert!(Function::DoStep.is_allowed_in(CS, ModelState::StepComplete));
        for s in ModelState::ALL {
            if s != ModelState::StepComplete {
                assert!(!Function::DoStep.is_allowed_in(CS, s), "{s:?}");
            }
        }
    }

    #[test]
    fn nothing_but_free_after_fatal() {
        for interface in Interface::ALL {
            assert!(Function::FreeInstance.is_allowed_in(interface, ModelState::Fatal));
            assert!(!Function::Reset.is_allowed_in(interface, ModelState::Fatal));
            assert!(!Function::GetValues.is_allowed_in(interface, ModelState::Fatal));
        }
    }

    #[test]
    fn each_interface_keeps_to_its_own_functions_and_states() {
        for s in ModelState::ALL {
            assert!(!Function::DoStep.is_allowed_in(ME, s));
            assert!(!Function::GetDerivatives.is_allowed_in(CS, s));
            // Model Exchange never is in a step state, Co-Simulation never in event mode.
            for f in [Function::GetValues, Function::SetValues, Function::Terminate] {
                if matches!(s, ModelState::StepComplete | ModelState::StepFailed | ModelState::StepCanceled) {
                    assert!(!f.is_allowed_in(ME, s), "{f:?} {s:?}");
                }
                if matches!(s, ModelState::EventMode | ModelState::ContinuousTimeMode) {
                    assert!(!f.is_allowed_in(CS, s), "{f:?} {s:?}");
                }
            }
        }
        assert!(Function::SetContinuousStates.is_allowed_in(ME, ModelState::ContinuousTimeMode));
        assert!(!Function::SetContinuousStates.is_allowed_in(ME, ModelState::EventMode));
    }

    #[test]
    fn messages_list_states() {
        assert_eq!(Function::ExitInitializationMode.allowed_states(CS), "InitializationMode");
        assert!(Function::CancelStep.allowed_states(CS).starts_with("none"));
        assert_eq!(Function::NewDiscreteStates.allowed_states(ME), "EventMode");
    }
}
