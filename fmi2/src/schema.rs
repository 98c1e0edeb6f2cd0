//! The typed description of an FMU: its variable table and the static facts of its
//! `modelDescription.xml`. Each FMU declares every variable once, here; getters, setters, start
//! values, range checks and the XML all come from that one declaration.

/// FMI 2.0 `causality` of a ScalarVariable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the environment before initialization (or, if tunable, between steps).
    Parameter,
    /// Computed by the FMU from parameters during initialization.
    CalculatedParameter,
    /// Set by the environment at communication points.
    Input,
    /// Computed by the FMU, read by the environment.
    Output,
    /// Internal value exposed for inspection.
    Local,
}

impl Causality {
    /// The attribute value in modelDescription.xml.
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

/// FMI 2.0 `variability` of a ScalarVariable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialization.
    Fixed,
    /// May be changed between communication steps.
    Tunable,
    /// Changes continuously in time.
    Continuous,
}

impl Variability {
    /// The attribute value in modelDescription.xml.
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial` of a ScalarVariable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// Start value is the value (parameters).
    Exact,
    /// Computed by the FMU during initialization.
    Calculated,
}

impl Initial {
    /// The attribute value in modelDescription.xml.
    pub fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Calculated => "calculated",
        }
    }
}

/// The admissible values of a settable variable. Every real value must also be finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// Any finite value.
    Finite,
    /// Strictly positive (written as `min="0"` in the XML, since FMI's min is inclusive; zero
    /// itself is refused by the FMU with a message).
    Positive,
    /// Zero or positive.
    NonNegative,
    /// Inclusive range.
    Range(f64, f64),
}

impl Bound {
    /// Whether `value` is admissible.
    pub fn admits(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Bound::Finite => true,
                Bound::Positive => value > 0.0,
                Bound::NonNegative => value >= 0.0,
                Bound::Range(min, max) => (min..=max).contains(&value),
            }
    }

    /// The rule in words, for error messages.
    pub fn describe(self) -> String {
        match self {
            Bound::Finite => "a finite number".to_owned(),
            Bound::Positive => "finite and > 0".to_owned(),
            Bound::NonNegative => "finite and >= 0".to_owned(),
            Bound::Range(min, max) => format!("finite and in [{min}, {max}]"),
        }
    }

    /// `min` and `max` attributes of the XML.
    pub fn xml_limits(self) -> (Option<f64>, Option<f64>) {
        match self {
            Bound::Finite => (None, None),
            Bound::Positive | Bound::NonNegative => (Some(0.0), None),
            Bound::Range(min, max) => (Some(min), Some(max)),
        }
    }
}

/// One Real ScalarVariable of an FMU, with how to read and write it on the model `M`.
pub struct Variable<M: 'static> {
    /// Name as in modelDescription.xml (flat naming convention).
    pub name: &'static str,
    /// Value reference.
    pub value_reference: u32,
    /// Description, with units spelled out where helpful.
    pub description: &'static str,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Initial; `None` for inputs (whose initial is not given in FMI 2.0).
    pub initial: Option<Initial>,
    /// Name of the SimpleType (a [`SimpleType`] of the same FMU) that gives quantity and unit.
    pub declared_type: &'static str,
    /// Start value; present exactly for parameters and inputs.
    pub start: Option<f64>,
    /// Admissible values when set.
    pub bound: Bound,
    /// Reads the variable from the model.
    pub get: fn(&M) -> f64,
    /// Writes it; `None` for variables the environment cannot set.
    pub set: Option<fn(&mut M, f64)>,
}

/// A continuous state of a Model Exchange FMU: the state variable, its derivative variable, and the
/// state's nominal magnitude (fmi2GetNominalsOfContinuousStates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousState {
    /// Value reference of the state variable.
    pub state: u32,
    /// Value reference of its derivative variable (declared with `derivative=` in the XML).
    pub derivative: u32,
    /// Typical magnitude, for integrator error scaling.
    pub nominal: f64,
}

/// A unit of UnitDefinitions, with its SI base-unit exponents and factor (value_SI = factor·value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// Unit name used by `unit` attributes.
    pub name: &'static str,
    /// Exponent of kg.
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of rad.
    pub rad: i32,
    /// Conversion factor to the SI combination.
    pub factor: f64,
}

impl Unit {
    /// A unit from its SI base-unit exponents and factor.
    pub const fn new(name: &'static str, kg: i32, m: i32, s: i32, rad: i32, factor: f64) -> Unit {
        Unit {
            name,
            kg,
            m,
            s,
            rad,
            factor,
        }
    }
}

/// gram-force in newton (the force unit of the oculomotor literature).
pub const GRAM_FORCE: f64 = 0.009_806_65;
/// degree in radian.
pub const DEGREE: f64 = std::f64::consts::PI / 180.0;

/// The units every FMU of this workspace shares (same names and factors everywhere).
pub mod units {
    use super::{DEGREE, GRAM_FORCE, Unit};
    /// Dimensionless.
    pub const ONE: Unit = Unit::new("1", 0, 0, 0, 0, 1.0);
    /// Second.
    pub const SECOND: Unit = Unit::new("s", 0, 0, 1, 0, 1.0);
    /// Degree (also the degree-equivalent of muscle-path lengths).
    pub const DEG: Unit = Unit::new("deg", 0, 0, 0, 1, DEGREE);
    /// Degree per second.
    pub const DEG_PER_S: Unit = Unit::new("deg/s", 0, 0, -1, 1, DEGREE);
    /// Gram-force.
    pub const GF: Unit = Unit::new("gf", 1, 1, -2, 0, GRAM_FORCE);
}

/// A Real SimpleType of TypeDefinitions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimpleType {
    /// Type name, referenced by `declaredType`.
    pub name: &'static str,
    /// Physical quantity.
    pub quantity: &'static str,
    /// Unit (one of the FMU's [`Unit`]s).
    pub unit: &'static str,
}

impl SimpleType {
    /// A type of `quantity` in `unit`.
    pub const fn new(name: &'static str, quantity: &'static str, unit: &'static str) -> Self {
        SimpleType {
            name,
            quantity,
            unit,
        }
    }
}

/// DefaultExperiment of modelDescription.xml.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// s.
    pub start_time: f64,
    /// s.
    pub stop_time: f64,
    /// Communication step, s.
    pub step_size: f64,
}

/// The static facts of one FMU.
pub struct ModelInfo<M: 'static> {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier`: file name of the shared library.
    pub model_identifier: &'static str,
    /// `guid`, checked by fmi2Instantiate.
    pub guid: &'static str,
    /// `description`.
    pub description: &'static str,
    /// `version` of the model.
    pub version: &'static str,
    /// `license`.
    pub license: &'static str,
    /// UnitDefinitions.
    pub units: &'static [Unit],
    /// TypeDefinitions.
    pub types: &'static [SimpleType],
    /// DefaultExperiment.
    pub default_experiment: DefaultExperiment,
    /// ModelVariables, in document order.
    pub variables: &'static [Variable<M>],
}

impl<M> ModelInfo<M> {
    /// The variable with value reference `vr`.
    pub fn variable(&self, vr: u32) -> Option<&'static Variable<M>> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }

    /// The variable named `name`.
    pub fn variable_named(&self, name: &str) -> Option<&'static Variable<M>> {
        self.variables.iter().find(|v| v.name == name)
    }
}

/// A log category of the FMU (LogCategories in the XML, fmi2SetDebugLogging's names).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogCategory {
    /// Life cycle: instantiation, initialization, termination, reset, parameter changes.
    Events,
    /// Every fmi2* call with its arguments (verbose).
    Calls,
    /// Warnings (e.g. a tendon force turning negative).
    StatusWarning,
    /// Steps that were discarded (numerical failure; state kept).
    StatusDiscard,
    /// Errors: bad arguments, illegal calls, rejected values, internal panics caught at the C
    /// boundary.
    StatusError,
}

impl LogCategory {
    /// Every category, in the order of the XML.
    pub const ALL: [LogCategory; 5] = [
        LogCategory::Events,
        LogCategory::Calls,
        LogCategory::StatusWarning,
        LogCategory::StatusDiscard,
        LogCategory::StatusError,
    ];

    /// Name in the XML and in fmi2SetDebugLogging.
    pub fn name(self) -> &'static str {
        match self {
            LogCategory::Events => "logEvents",
            LogCategory::Calls => "logCalls",
            LogCategory::StatusWarning => "logStatusWarning",
            LogCategory::StatusDiscard => "logStatusDiscard",
            LogCategory::StatusError => "logStatusError",
        }
    }

    /// Description in the XML.
    pub fn description(self) -> &'static str {
        match self {
            LogCategory::Events => {
                "Life cycle: initialization, termination, reset, tunable parameter changes"
            }
            LogCategory::Calls => "Every fmi2 function call with its arguments",
            LogCategory::StatusWarning => "Warnings, e.g. a tendon force turning negative",
            LogCategory::StatusDiscard => {
                "Discarded steps: numerical blow-up or non-physiological state; the state before the step is kept"
            }
            LogCategory::StatusError => {
                "Errors: bad arguments, illegal calls, rejected values, internal errors"
            }
        }
    }

    /// Whether the category is on when debug logging is off (status messages are delivered
    /// unless the environment switches them off by name).
    pub fn on_by_default(self) -> bool {
        !matches!(self, LogCategory::Events | LogCategory::Calls)
    }

    /// The category of a name, if declared.
    pub fn from_name(name: &str) -> Option<LogCategory> {
        LogCategory::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// The capability flags shared by every FMU built on this crate (providesDirectionalDerivative
/// and the presence of Model Exchange are per model: see [`crate::Model`]).
pub struct Capabilities;

impl Capabilities {
    /// `canHandleVariableCommunicationStepSize`.
    pub const VARIABLE_STEP: bool = true;
    /// `canInterpolateInputs`: inputs are held constant over a step.
    pub const INTERPOLATE_INPUTS: bool = false;
    /// `maxOutputDerivativeOrder`.
    pub const MAX_OUTPUT_DERIVATIVE_ORDER: u32 = 0;
    /// `canGetAndSetFMUstate`: the whole instance state is one plain struct.
    pub const GET_AND_SET_FMU_STATE: bool = true;
    /// `canSerializeFMUstate`: see [`crate::state`] for the format.
    pub const SERIALIZE_FMU_STATE: bool = true;
    /// `completedIntegratorStepNotNeeded` (Model Exchange): false, the call delivers warnings.
    pub const COMPLETED_INTEGRATOR_STEP_NOT_NEEDED: bool = false;
}

/// The variable table as a Markdown table (for README files), generated so that the README and
/// the FMU cannot disagree: a test compares the README's copy with this.
pub fn markdown_table<M>(info: &ModelInfo<M>) -> String {
    let mut table = String::from(
        "| name | vr | causality | variability | unit | start | range | description |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for v in info.variables {
        let unit = info
            .types
            .iter()
            .find(|t| t.name == v.declared_type)
            .map_or("", |t| t.unit);
        let start = v.start.map(|s| format!("{s:?}")).unwrap_or_default();
        let range = if v.set.is_some() {
            v.bound.describe()
        } else {
            String::new()
        };
        table.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} | {} | {} |\n",
            v.name,
            v.value_reference,
            v.causality.as_str(),
            v.variability.as_str(),
            unit,
            start,
            range,
            v.description.replace('|', "\\|")
        ));
    }
    table
}
