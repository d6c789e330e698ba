//! The FMI 3.0 call-state tables of Co-Simulation and Model Exchange (FMI 3.0.2 sections
//! 2.3, 3.2 and 4.2), written out here from the standard, apart from the FMU's own tables
//! in src/adapter/state_machine.rs: for every function that takes an instance, the states
//! of each kind in which the standard allows it.
//!
//! Only the states this FMU can be in are columns: Co-Simulation never enters Event Mode
//! (the FMU refuses eventModeUsed), no instance enters Configuration, Reconfiguration,
//! Intermediate Update or Clock Activation Mode (no structural parameters, no
//! intermediate update, no clocks). FMI 3.0 has no error state: a call returning fmi3Error
//! leaves the instance Terminated.

#![allow(dead_code)]

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum State3 {
    Instantiated,
    InitializationMode,
    /// Co-Simulation's Step Mode.
    StepMode,
    /// Model Exchange's Event Mode.
    EventMode,
    ContinuousTimeMode,
    Terminated,
}

pub const CS_STATES3: [State3; 4] = [State3::Instantiated, State3::InitializationMode, State3::StepMode, State3::Terminated];
pub const ME_STATES3: [State3; 5] =
    [State3::Instantiated, State3::InitializationMode, State3::EventMode, State3::ContinuousTimeMode, State3::Terminated];

/// May the function be called in a state?
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Allow {
    Yes,
    No,
    /// A pure inquiry the standard lists in fewer states than this FMU answers it in
    /// (the number of states and event indicators, which never change here): either
    /// answer is accepted.
    Either,
}

const Y: Allow = Allow::Yes;
const N: Allow = Allow::No;
const A: Allow = Allow::Either;

/// Columns: Co-Simulation I, N, S (Step Mode), T; Model Exchange I, N, V (Event Mode), K
/// (Continuous-Time Mode), T.
pub const TABLE3: &[(&str, [Allow; 4], [Allow; 5])] = &[
    // Super state FMU State Setable: every live state.
    ("fmi3SetDebugLogging", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3Reset", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetFMUState", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3SetFMUState", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3FreeFMUState", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3SerializedFMUStateSize", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3SerializeFMUState", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3DeserializeFMUState", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3EnterInitializationMode", [Y, N, N, N], [Y, N, N, N, N]),
    ("fmi3ExitInitializationMode", [N, Y, N, N], [N, Y, N, N, N]),
    // Co-Simulation: from Step Mode with eventModeUsed; Model Exchange: from
    // Continuous-Time Mode only (Initialization Mode exits into Event Mode).
    ("fmi3EnterEventMode", [N, N, Y, N], [N, N, N, Y, N]),
    // From the super state Initialized.
    ("fmi3Terminate", [N, N, Y, N], [N, N, Y, Y, N]),
    // Getters: start values in Instantiated, final values in Terminated.
    ("fmi3GetFloat32", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetFloat64", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetInt8", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetUInt8", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetInt16", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetUInt16", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetInt32", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetUInt32", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetInt64", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetUInt64", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetBoolean", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetString", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetBinary", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    // Setters: not in Terminated (which variables, in which state, is the variable's
    // business: a wrong one is an error the table cannot show).
    ("fmi3SetFloat32", [Y, Y, Y, N], [Y, Y, Y, Y, N]),
    ("fmi3SetFloat64", [Y, Y, Y, N], [Y, Y, Y, Y, N]),
    ("fmi3SetInt8", [Y, Y, Y, N], [Y, Y, Y, Y, N]),
    ("fmi3SetUInt8", [Y, Y, Y, N], [Y, Y, Y, Y, N]),
    ("fmi3SetInt16", [Y, Y, Y, N], [Y, Y, Y, Y, N]),
    ("fmi3SetUInt16", [Y, Y, Y, N], [Y, Y, Y, Y, N]),
    ("fmi3SetInt32", [Y, Y, Y, N], [Y, Y, Y, Y, N]),
    ("fmi3SetUInt32", [Y, Y, Y, N], [Y, Y, Y, Y, N]),
    ("fmi3SetInt64", [Y, Y, Y, N], [Y, Y, Y, Y, N]),
    ("fmi3SetUInt64", [Y, Y, Y, N], [Y, Y, Y, Y, N]),
    ("fmi3SetBoolean", [Y, Y, Y, N], [Y, Y, Y, Y, N]),
    ("fmi3SetString", [Y, Y, Y, N], [Y, Y, Y, Y, N]),
    ("fmi3SetBinary", [Y, Y, Y, N], [Y, Y, Y, Y, N]),
    // Not tied to a state by the standard; this FMU answers them in any live state.
    ("fmi3GetNumberOfVariableDependencies", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetVariableDependencies", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetDirectionalDerivative", [N, Y, Y, Y], [N, Y, Y, Y, Y]),
    ("fmi3GetAdjointDerivative", [N, Y, Y, Y], [N, Y, Y, Y, Y]),
    // Into Configuration Mode from Instantiated, Reconfiguration Mode from Step/Event
    // Mode; out only from there (never entered).
    ("fmi3EnterConfigurationMode", [Y, N, Y, N], [Y, N, Y, N, N]),
    ("fmi3ExitConfigurationMode", [N, N, N, N], [N, N, N, N, N]),
    // The FMU has no clocks: the calls say so in any live state.
    ("fmi3GetClock", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3SetClock", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetIntervalDecimal", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetIntervalFraction", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetShiftDecimal", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3GetShiftFraction", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3SetIntervalDecimal", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3SetIntervalFraction", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3SetShiftDecimal", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    ("fmi3SetShiftFraction", [Y, Y, Y, Y], [Y, Y, Y, Y, Y]),
    // Event Mode only (Co-Simulation's Event Mode is never entered).
    ("fmi3EvaluateDiscreteStates", [N, N, N, N], [N, N, Y, N, N]),
    ("fmi3UpdateDiscreteStates", [N, N, N, N], [N, N, Y, N, N]),
    ("fmi3EnterStepMode", [N, N, N, N], [N, N, N, N, N]),
    // Model Exchange.
    ("fmi3EnterContinuousTimeMode", [N, N, N, N], [N, N, Y, N, N]),
    ("fmi3CompletedIntegratorStep", [N, N, N, N], [N, N, N, Y, N]),
    ("fmi3SetTime", [N, N, N, N], [N, N, N, Y, N]),
    ("fmi3SetContinuousStates", [N, N, N, N], [N, N, N, Y, N]),
    ("fmi3GetContinuousStateDerivatives", [N, N, N, N], [N, Y, Y, Y, Y]),
    ("fmi3GetEventIndicators", [N, N, N, N], [N, Y, Y, Y, Y]),
    ("fmi3GetContinuousStates", [N, N, N, N], [N, Y, Y, Y, Y]),
    // Initialization Mode, the super state Initialized, Terminated.
    ("fmi3GetNominalsOfContinuousStates", [N, N, N, N], [N, Y, Y, Y, Y]),
    // Listed in Instantiated and Event Mode (and the configuration modes).
    ("fmi3GetNumberOfEventIndicators", [N, N, N, N], [Y, A, Y, A, A]),
    ("fmi3GetNumberOfContinuousStates", [N, N, N, N], [Y, A, Y, A, A]),
    // Co-Simulation.
    ("fmi3GetOutputDerivatives", [N, N, Y, Y], [N, N, N, N, N]),
    ("fmi3DoStep", [N, N, Y, N], [N, N, N, N, N]),
    // Scheduled Execution.
    ("fmi3ActivateModelPartition", [N, N, N, N], [N, N, N, N, N]),
];

/// May `function` be called in `state` of an instance of the kind (`me`: Model
/// Exchange), by the standard? fmi3FreeInstance is allowed everywhere and not listed.
pub fn allowed3(function: &str, me: bool, state: State3) -> Allow {
    let (_, cs, me_row) = TABLE3.iter().find(|(f, _, _)| *f == function).unwrap_or_else(|| panic!("{function} is not in the table"));
    if me {
        ME_STATES3.iter().position(|s| *s == state).map_or(N, |k| me_row[k])
    } else {
        CS_STATES3.iter().position(|s| *s == state).map_or(N, |k| cs[k])
    }
}
