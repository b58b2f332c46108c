//! What a variable table is. Each model crate generates its own from its
//! modelDescription source (`landing_gear_md::generate_rust`): an enum with one
//! variant per variable and an `impl Variable` that carries the table, the GUID
//! and the capability flags, so code and XML cannot disagree.

use std::fmt::Debug;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    /// As a modeller reads it in a message: "a parameter", "an output".
    pub fn phrase(self) -> &'static str {
        match self {
            Causality::Parameter => "a parameter",
            Causality::CalculatedParameter => "a calculated parameter",
            Causality::Input => "an input",
            Causality::Output => "an output",
            Causality::Local => "a local variable",
            Causality::Independent => "the independent variable",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

/// A variable's declared `min` and `max` (either may be infinite: not declared) and its
/// unit, for the one message of a value outside them ([`Bounds::admit`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: f64,
    pub max: f64,
    /// The XML's `unit`, empty if none.
    pub unit: &'static str,
}

impl Bounds {
    /// `value` within `[min, max]`, or the one message of the layer naming the bound.
    #[inline(always)]
    pub fn admit(&self, name: &str, value: f64) -> Result<(), String> {
        if value >= self.min && value <= self.max {
            return Ok(());
        }
        Err(self.refusal(name, value))
    }

    #[cold]
    #[inline(never)]
    fn refusal(&self, name: &str, value: f64) -> String {
        let unit = if self.unit.is_empty() { "" } else { " " };
        let (side, bound) = if value < self.min {
            ("below its minimum", self.min)
        } else {
            ("above its maximum", self.max)
        };
        // FMI has no exclusive bound: a "> 0" is declared as the least positive normal.
        let why = if bound == f64::MIN_POSITIVE {
            ": it must be positive"
        } else {
            ""
        };
        format!(
            "{name} = {}{unit}{} is {side} {}{why}",
            crate::model::num(value),
            self.unit,
            crate::model::num(bound)
        )
    }
}

#[derive(Clone, Copy, Debug)]
pub struct VarInfo<V: 'static> {
    pub var: V,
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub start: Start,
    /// The declared `min`/`max` of a Real or Integer, if it declares either: the layer
    /// refuses a value outside them wherever one is set.
    pub bounds: Option<&'static Bounds>,
}

impl<V: Variable> VarInfo<V> {
    /// A Real the host (or a start value, an FMU state, an input's extrapolation) sets:
    /// finite and within the declared bounds, checked before the model's own checks.
    #[inline(always)]
    pub fn admit_real(&self, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(crate::model::refusal(format_args!(
                "{} = {value} is not a finite number",
                self.name
            )));
        }
        match self.bounds {
            None => Ok(()),
            Some(b) => b.admit(self.name, value),
        }
    }

    /// An Integer within the declared bounds.
    #[inline(always)]
    pub fn admit_integer(&self, value: i32) -> Result<(), String> {
        match self.bounds {
            None => Ok(()),
            Some(b) => b.admit(self.name, f64::from(value)),
        }
    }
}

/// The capability flags and counts of a modelDescription.
/// An unknown's dependencies as ModelStructure declares them, by value reference
/// (FMI 3.0's fmi3GetVariableDependencies).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dependencies {
    pub vr: u32,
    /// An InitialUnknown: the dependencies in Initialization Mode.
    pub initial: bool,
    /// (the known's value reference, its fmi3DependencyKind), by value reference;
    /// every known where ModelStructure gives no `dependencies`.
    pub on: &'static [(u32, u32)],
}

#[derive(Clone, Copy, Debug)]
pub struct Capabilities {
    pub provides_model_exchange: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
    pub can_interpolate_inputs: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub max_output_derivative_order: u32,
    pub number_of_event_indicators: usize,
    pub number_of_continuous_states: usize,
}

/// A model's variable table, implemented by the generated code.
pub trait Variable: Copy + Eq + Debug + Send + 'static {
    const GUID: &'static str;
    const MODEL_IDENTIFIER: &'static str;
    const CAPABILITIES: Capabilities;
    const LOG_CATEGORIES: &'static [&'static str];
    /// FMI 3.0 (crate `fmi3`), from the declaration's FMI 3.0 interface: the
    /// instantiation token (empty: no FMI 3.0 interface), the value references of
    /// the event indicators, in order, and those of the Integer variables that
    /// are enumerations (read with fmi3GetInt64).
    const INSTANTIATION_TOKEN: &'static str = "";
    const EVENT_INDICATORS: &'static [u32] = &[];
    const ENUMERATIONS: &'static [u32] = &[];
    const DEPENDENCIES: &'static [Dependencies] = &[];
    /// Every variable, in declaration order: `index()` is its position.
    const TABLE: &'static [VarInfo<Self>];
    /// The continuous states' nominal values, in state order (the XML's `nominal`, 1 if none).
    const NOMINALS: &'static [f64] = &[];

    fn index(self) -> usize;

    /// The variable of type `ty` with value reference `vr`, if there is one.
    fn lookup(ty: VarType, vr: u32) -> Option<Self>;

    #[inline]
    fn info(self) -> &'static VarInfo<Self> {
        &Self::TABLE[self.index()]
    }

    fn name(self) -> &'static str {
        self.info().name
    }

    /// The start value of a Real variable (NaN where there is none).
    fn start_real(self) -> f64 {
        match self.info().start {
            Start::Real(x) => x,
            _ => f64::NAN,
        }
    }

    fn start_integer(self) -> i32 {
        match self.info().start {
            Start::Integer(x) => x,
            _ => 0,
        }
    }

    fn start_boolean(self) -> bool {
        matches!(self.info().start, Start::Boolean(true))
    }
}
