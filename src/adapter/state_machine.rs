//! The call-state machines of the interfaces, as tables: FMI 2.0 Co-Simulation (standard
//! section 4.2.4), FMI 2.0 Model Exchange (section 3.2.3), and FMI 3.0's two (sections 2.3,
//! 3.2 and 4.2 of that standard) over the same states.
//!
//! Where FMI 3.0 differs from FMI 2.0 (3.0.2, the common states and both machines):
//! - there is no error state and no Step Failed / Step Discarded state: a call returning
//!   fmi3Error puts the instance into Terminated ([`Interface::error_state`]), and a
//!   discarded step leaves it in Step Mode as it was;
//! - getters are allowed in Instantiated too (they return start values or what was set);
//! - fmi3Terminate is allowed in the super state Initialized (Step Mode, Event Mode,
//!   Continuous-Time Mode), not in Terminated;
//! - setup and initialisation are one call (fmi3EnterInitializationMode);
//! - Co-Simulation has an Event Mode (fmi3EnterEventMode from Step Mode, fmi3EnterStepMode
//!   back), only with eventModeUsed, which this FMU refuses at instantiation;
//! - Model Exchange sets the time only in Continuous-Time Mode and enters Event Mode only
//!   from there; the state and derivative getters are allowed in Initialization Mode;
//! - Configuration Mode, clocks, discrete-state updates and variable dependencies are new.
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

    /// True for the FMI 3.0 interfaces.
    pub const fn is_fmi3(self) -> bool {
        matches!(self, Interface::Fmi3CoSimulation | Interface::Fmi3ModelExchange)
    }

    /// The state a call returning an error leaves the instance in: FMI 2.0's error state,
    /// FMI 3.0's Terminated (3.0.2 section 2.3.1: "If any function called in super state
    /// FMU State Settable returns fmi3Error, the FMU enters state Terminated").
    pub const fn error_state(self) -> ModelState {
        if self.is_fmi3() {
            ModelState::Terminated
        } else {
            ModelState::Error
        }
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
/// is not asynchronous. FMI 3.0's Step Mode is `StepComplete`; FMI 3.0 has no
/// `StepFailed`, `StepCanceled` or `Error` (and its Configuration, Reconfiguration,
/// Intermediate Update and Clock Activation modes are never entered by this FMU).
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
    // FMI 3.0 only.
    EnterStepMode,
    UpdateDiscreteStates,
    EvaluateDiscreteStates,
    EnterConfigurationMode,
    ExitConfigurationMode,
    /// Get/set clocks, intervals and shifts.
    Clocks,
    GetVariableDependencies,
    GetNumberOfContinuousStates,
    GetNumberOfEventIndicators,
    ActivateModelPartition,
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
            EnterStepMode | UpdateDiscreteStates | EvaluateDiscreteStates | EnterConfigurationMode
            | ExitConfigurationMode | Clocks | GetVariableDependencies | GetNumberOfContinuousStates
            | GetNumberOfEventIndicators | ActivateModelPartition => 0,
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
            EnterStepMode | UpdateDiscreteStates | EvaluateDiscreteStates | EnterConfigurationMode
            | ExitConfigurationMode | Clocks | GetVariableDependencies | GetNumberOfContinuousStates
            | GetNumberOfEventIndicators | ActivateModelPartition => 0,
        }
    }

    /// The states in which FMI 3.0 Co-Simulation allows the call (3.0.2 sections 2.3 and
    /// 4.2). Step Mode is `C`; Event Mode (`V`) is reachable only with eventModeUsed.
    const fn fmi3_co_simulation(self) -> u16 {
        use Function::*;
        // Super state FMU State Settable, as far as this FMU enters it.
        const SETTABLE: u16 = I | N | C | V | T;
        match self {
            SetDebugLogging | Reset => SETTABLE,
            FreeInstance => SETTABLE | Z,
            GetFmuState | SetFmuState | FreeFmuState => SETTABLE,
            SerializedFmuStateSize | SerializeFmuState | DeSerializeFmuState => SETTABLE,
            EnterInitializationMode => I,
            ExitInitializationMode => N,
            // From the super state Initialized.
            Terminate => C | V,
            GetValues => I | N | C | V | T,
            SetValues => I | N | C | V,
            GetDirectionalDerivative => N | C | V | T,
            // fmi3GetOutputDerivatives (Intermediate Update Mode is never entered).
            GetRealOutputDerivatives => C | T,
            DoStep => C,
            // From Step Mode, and only with eventModeUsed (the call refuses without).
            EnterEventMode => C,
            EnterStepMode | UpdateDiscreteStates | EvaluateDiscreteStates => V,
            // Into Configuration Mode from Instantiated, Reconfiguration Mode from Step and
            // Event Mode; only with structural parameters (the call refuses without).
            EnterConfigurationMode => I | C | V,
            // Only in Configuration and Reconfiguration Mode, never entered here.
            ExitConfigurationMode => 0,
            // The FMU has no clocks: the calls say so in any live state.
            Clocks => SETTABLE,
            GetVariableDependencies => SETTABLE,
            SetupExperiment | SetRealInputDerivatives | CancelStep | GetStatus | NewDiscreteStates => 0,
            EnterContinuousTimeMode | CompletedIntegratorStep | SetTime | SetContinuousStates | GetDerivatives
            | GetEventIndicators | GetContinuousStates | GetNominalsOfContinuousStates | GetNumberOfContinuousStates
            | GetNumberOfEventIndicators => 0,
            ActivateModelPartition => 0,
        }
    }

    /// The states in which FMI 3.0 Model Exchange allows the call (3.0.2 sections 2.3 and
    /// 3.2).
    const fn fmi3_model_exchange(self) -> u16 {
        use Function::*;
        const SETTABLE: u16 = I | N | V | K | T;
        match self {
            SetDebugLogging | Reset => SETTABLE,
            FreeInstance => SETTABLE | Z,
            GetFmuState | SetFmuState | FreeFmuState => SETTABLE,
            SerializedFmuStateSize | SerializeFmuState | DeSerializeFmuState => SETTABLE,
            EnterInitializationMode => I,
            ExitInitializationMode => N,
            Terminate => V | K,
            GetValues => I | N | V | K | T,
            SetValues => I | N | V | K,
            GetDirectionalDerivative => N | V | K | T,
            EnterEventMode => K,
            EnterContinuousTimeMode | UpdateDiscreteStates | EvaluateDiscreteStates => V,
            CompletedIntegratorStep | SetContinuousStates | SetTime => K,
            GetDerivatives | GetEventIndicators | GetContinuousStates | GetNominalsOfContinuousStates => N | V | K | T,
            GetNumberOfContinuousStates | GetNumberOfEventIndicators => SETTABLE,
            EnterConfigurationMode => I | V,
            ExitConfigurationMode => 0,
            Clocks => SETTABLE,
            GetVariableDependencies => SETTABLE,
            SetupExperiment | SetRealInputDerivatives | GetRealOutputDerivatives | DoStep | CancelStep | GetStatus
            | NewDiscreteStates | EnterStepMode | ActivateModelPartition => 0,
        }
    }

    /// The states in which `interface` allows the call.
    pub const fn allowed(self, interface: Interface) -> u16 {
        match interface {
            Interface::Fmi2CoSimulation => self.co_simulation(),
            Interface::Fmi2ModelExchange => self.model_exchange(),
            Interface::Fmi3CoSimulation => self.fmi3_co_simulation(),
            Interface::Fmi3ModelExchange => self.fmi3_model_exchange(),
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
            format!(
                "none: not a function of {interface:?}, or one only for states this FMU never enters \
                 (it never runs a step asynchronously and has no structural parameters)"
            )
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

    const CS3: Interface = Interface::Fmi3CoSimulation;
    const ME3: Interface = Interface::Fmi3ModelExchange;

    #[test]
    fn fmi3_has_no_error_or_step_failed_state() {
        assert_eq!(CS3.error_state(), ModelState::Terminated);
        assert_eq!(ME3.error_state(), ModelState::Terminated);
        assert_eq!(CS.error_state(), ModelState::Error);
        for f in [Function::GetValues, Function::Reset, Function::DoStep, Function::Terminate] {
            for s in [ModelState::StepFailed, ModelState::StepCanceled, ModelState::Error] {
                assert!(!f.is_allowed_in(CS3, s) && !f.is_allowed_in(ME3, s), "{f:?} {s:?}");
            }
        }
    }

    #[test]
    fn fmi3_differences_from_fmi2() {
        use ModelState::*;
        // Terminate from the super state Initialized only.
        assert!(Function::Terminate.is_allowed_in(CS3, StepComplete));
        assert!(!Function::Terminate.is_allowed_in(CS3, Terminated));
        // Getters in Instantiated.
        assert!(Function::GetValues.is_allowed_in(CS3, Instantiated));
        assert!(!Function::GetValues.is_allowed_in(CS, Instantiated));
        // One call for setup and initialisation.
        assert!(!Function::SetupExperiment.is_allowed_in(CS3, Instantiated));
        assert!(Function::EnterInitializationMode.is_allowed_in(CS3, Instantiated));
        // No input derivatives, no status inquiry in FMI 3.0.
        for s in ModelState::ALL {
            assert!(!Function::SetRealInputDerivatives.is_allowed_in(CS3, s));
            assert!(!Function::GetStatus.is_allowed_in(CS3, s));
            assert!(!Function::EnterStepMode.is_allowed_in(CS, s), "FMI 2.0 keeps its table");
        }
        // Model Exchange: time only between events, event mode only from continuous time.
        assert!(!Function::SetTime.is_allowed_in(ME3, EventMode));
        assert!(Function::SetTime.is_allowed_in(ME, EventMode));
        assert!(!Function::EnterEventMode.is_allowed_in(ME3, EventMode));
        assert!(Function::GetDerivatives.is_allowed_in(ME3, InitializationMode));
        assert!(Function::UpdateDiscreteStates.is_allowed_in(ME3, EventMode));
    }

    #[test]
    fn messages_list_states() {
        assert_eq!(Function::ExitInitializationMode.allowed_states(CS), "InitializationMode");
        assert!(Function::CancelStep.allowed_states(CS).starts_with("none"));
        assert_eq!(Function::NewDiscreteStates.allowed_states(ME), "EventMode");
    }
}
