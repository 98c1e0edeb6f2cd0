//! The plant's variable table: the one place where each FMU variable (name, value reference,
//! causality, unit, start value, admissible range, and how it maps onto [`Plant`]) is declared.
//! Getters, setters, start values, range checks and modelDescription.xml all derive from it.

use fmi2::{
    Bound, Causality, ContinuousState, DefaultExperiment, Initial, ModelInfo, SimpleType, Unit,
    Variability, Variable,
};

use crate::model::Parameters;
use crate::{Plant, SolverSettings};

/// GUID of this build of the interface; change it whenever the variable table changes.
pub const GUID: &str = "{8f0c5d2e-4a7b-4e1f-9c36-2b5e7d1a0f45}";

use fmi2::schema::{DEGREE as DEG, GRAM_FORCE as GF, units};

/// UnitDefinitions. Lengths of the muscle–tendon paths are in degree-equivalents (model.md §1),
/// so they share the unit deg.
pub static UNITS: [Unit; 14] = [
    units::ONE,
    units::SECOND,
    units::DEG,
    units::DEG_PER_S,
    Unit::new("deg/s2", 0, 0, -2, 1, DEG),
    Unit::new("gf/s", 1, 1, -3, 0, GF),
    Unit::new("1/deg", 0, 0, 0, -1, 1.0 / DEG),
    Unit::new("s/deg", 0, 0, 1, -1, 1.0 / DEG),
    units::GF,
    Unit::new("gf/deg", 1, 1, -2, -1, GF / DEG),
    Unit::new("gf.s/deg", 1, 1, -1, -1, GF / DEG),
    Unit::new("gf.s2/deg", 1, 1, 0, -1, GF / DEG),
    Unit::new("gf2", 2, 2, -4, 0, GF * GF),
    Unit::new("gf2/deg2", 2, 2, -4, -2, GF * GF / (DEG * DEG)),
];

/// TypeDefinitions: one type per recurring quantity.
pub static TYPES: [SimpleType; 17] = [
    SimpleType::new("Angle", "Angle", "deg"),
    SimpleType::new("AngularVelocity", "AngularVelocity", "deg/s"),
    SimpleType::new("Force", "Force", "gf"),
    SimpleType::new("Time", "Time", "s"),
    SimpleType::new("Inertia", "MomentOfInertia", "gf.s2/deg"),
    SimpleType::new("Damping", "RotationalDampingConstant", "gf.s/deg"),
    SimpleType::new("Stiffness", "RotationalSpringConstant", "gf/deg"),
    SimpleType::new("ForceSquared", "ForceSquared", "gf2"),
    SimpleType::new(
        "ForceSquaredPerAngleSquared",
        "ForceSquaredPerAngleSquared",
        "gf2/deg2",
    ),
    SimpleType::new("PerAngle", "PerAngle", "1/deg"),
    SimpleType::new("Dimensionless", "Dimensionless", "1"),
    SimpleType::new("InverseAngularVelocity", "InverseAngularVelocity", "s/deg"),
    SimpleType::new("NodeDisplacement", "Angle", "deg"),
    SimpleType::new("NodeVelocity", "AngularVelocity", "deg/s"),
    SimpleType::new("AngularAcceleration", "AngularAcceleration", "deg/s2"),
    SimpleType::new("NodeAcceleration", "AngularAcceleration", "deg/s2"),
    SimpleType::new("ForceRate", "ForceRate", "gf/s"),
];

/// An output (initial calculated) read from the plant.
macro_rules! output {
    ($name:literal, $vr:literal, $ty:literal, $desc:literal, |$p:ident| $get:expr) => {
        Variable {
            name: $name,
            value_reference: $vr,
            description: $desc,
            causality: Causality::Output,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            declared_type: $ty,
            start: None,
            bound: Bound::Finite,
            get: |$p: &Plant| $get,
            set: None,
        }
    };
}

/// A local (inspection only) state read from the plant.
macro_rules! local {
    ($name:literal, $vr:literal, $ty:literal, $desc:literal, |$p:ident| $get:expr) => {
        Variable {
            causality: Causality::Local,
            ..output!($name, $vr, $ty, $desc, |$p| $get)
        }
    };
}

/// A neural-drive input.
macro_rules! input {
    ($name:literal, $vr:literal, $desc:literal, $field:ident) => {
        Variable {
            name: $name,
            value_reference: $vr,
            description: $desc,
            causality: Causality::Input,
            variability: Variability::Continuous,
            initial: None,
            declared_type: "Force",
            start: Some(Parameters::ADOPTED.primary_drive),
            bound: Bound::Finite,
            get: |p: &Plant| p.drives.$field,
            set: Some(|p: &mut Plant, v| p.drives.$field = v),
        }
    };
}

/// A parameter stored at `$group.$path` of [`Plant`], whose start value is the same path of
/// `$defaults` (the physics' adopted constants, or the solver defaults).
macro_rules! parameter {
    ($name:literal, $vr:literal, $ty:literal, $variability:ident, $bound:expr, $desc:literal,
     $group:ident, $defaults:expr, $($path:ident).+) => {
        Variable {
            name: $name,
            value_reference: $vr,
            description: $desc,
            causality: Causality::Parameter,
            variability: Variability::$variability,
            initial: Some(Initial::Exact),
            declared_type: $ty,
            start: Some($defaults.$($path).+),
            bound: $bound,
            get: |p: &Plant| p.$group.$($path).+,
            set: Some(|p: &mut Plant, v| p.$group.$($path).+ = v),
        }
    };
}

/// A physical parameter of table 4.1 (model.md).
macro_rules! physical {
    ($name:literal, $vr:literal, $ty:literal, $variability:ident, $bound:expr, $desc:literal,
     $($path:ident).+) => {
        parameter!($name, $vr, $ty, $variability, $bound, $desc,
                   parameters, Parameters::ADOPTED, $($path).+)
    };
}

/// The time derivative of a state (Model Exchange), computed from the current states and inputs.
macro_rules! state_derivative {
    ($name:literal, $vr:literal, $ty:literal, $desc:literal, $field:ident) => {
        Variable {
            name: $name,
            value_reference: $vr,
            description: $desc,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            declared_type: $ty,
            start: None,
            bound: Bound::Finite,
            get: |p: &Plant| p.state_derivative().$field,
            set: None,
        }
    };
}

/// Number of variables.
pub const VARIABLE_COUNT: usize = 44;

/// ModelVariables, in document order.
pub static VARIABLES: [Variable<Plant>; VARIABLE_COUNT] = [
    output!(
        "theta",
        1,
        "Angle",
        "Eye angle (z1), positive towards muscle 1",
        |p| p.state.theta
    ),
    output!(
        "theta_dot",
        2,
        "AngularVelocity",
        "Eye angular velocity (z2)",
        |p| p.state.theta_dot
    ),
    output!("F_t1", 3, "Force", "Tendon tension of muscle 1 (z7)", |p| p
        .state
        .tendon_force1),
    output!("F_t2", 4, "Force", "Tendon tension of muscle 2 (z8)", |p| p
        .state
        .tendon_force2),
    output!(
        "a1",
        5,
        "Force",
        "Activation of muscle 1 (z9), in force units",
        |p| p.state.activation1
    ),
    output!(
        "a2",
        6,
        "Force",
        "Activation of muscle 2 (z10), in force units",
        |p| p.state.activation2
    ),
    input!(
        "N1",
        10,
        "Neural drive of muscle 1 (agonist of a positive saccade); negative values act as 0",
        muscle1
    ),
    input!(
        "N2",
        11,
        "Neural drive of muscle 2 (antagonist of a positive saccade); negative values act as 0",
        muscle2
    ),
    local!(
        "s1",
        20,
        "NodeDisplacement",
        "Muscle-tendon node 1 displacement in the +theta direction (z3), deg-equivalent",
        |p| p.state.node1
    ),
    local!("s1_dot", 21, "NodeVelocity", "Node 1 velocity (z4)", |p| p
        .state
        .node1_dot),
    local!(
        "s2",
        22,
        "NodeDisplacement",
        "Muscle-tendon node 2 displacement in the +theta direction (z5), deg-equivalent",
        |p| p.state.node2
    ),
    local!("s2_dot", 23, "NodeVelocity", "Node 2 velocity (z6)", |p| p
        .state
        .node2_dot),
    Variable {
        name: "T0",
        value_reference: 30,
        description: "Tendon tension at the primary position, N0*F_l(-s0) + F_pe(-s0)",
        causality: Causality::CalculatedParameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Calculated),
        declared_type: "Force",
        start: None,
        bound: Bound::Finite,
        get: |p: &Plant| p.parameters.primary_tendon_force(),
        set: None,
    },
    state_derivative!(
        "der(theta)",
        40,
        "AngularVelocity",
        "S1: d(theta)/dt",
        theta
    ),
    state_derivative!(
        "der(theta_dot)",
        41,
        "AngularAcceleration",
        "S2: d(theta_dot)/dt",
        theta_dot
    ),
    state_derivative!("der(s1)", 42, "NodeVelocity", "S3: d(s1)/dt", node1),
    state_derivative!(
        "der(s1_dot)",
        43,
        "NodeAcceleration",
        "S4: d(s1_dot)/dt",
        node1_dot
    ),
    state_derivative!("der(s2)", 44, "NodeVelocity", "S5: d(s2)/dt", node2),
    state_derivative!(
        "der(s2_dot)",
        45,
        "NodeAcceleration",
        "S6: d(s2_dot)/dt",
        node2_dot
    ),
    state_derivative!(
        "der(F_t1)",
        46,
        "ForceRate",
        "S7: d(F_t1)/dt",
        tendon_force1
    ),
    state_derivative!(
        "der(F_t2)",
        47,
        "ForceRate",
        "S8: d(F_t2)/dt",
        tendon_force2
    ),
    state_derivative!("der(a1)", 48, "ForceRate", "S9: d(a1)/dt", activation1),
    state_derivative!("der(a2)", 49, "ForceRate", "S10: d(a2)/dt", activation2),
    physical!(
        "J",
        100,
        "Inertia",
        Fixed,
        Bound::Positive,
        "Globe inertia J_g",
        globe_inertia
    ),
    physical!(
        "B",
        101,
        "Damping",
        Fixed,
        Bound::NonNegative,
        "Globe viscosity B_g",
        globe_damping
    ),
    physical!(
        "K",
        102,
        "Stiffness",
        Fixed,
        Bound::NonNegative,
        "Globe stiffness K_g",
        globe_stiffness
    ),
    physical!(
        "Kt",
        103,
        "Stiffness",
        Fixed,
        Bound::Positive,
        "Tendon (series elastic) stiffness K_t",
        tendon_stiffness
    ),
    physical!(
        "M",
        104,
        "Inertia",
        Fixed,
        Bound::Positive,
        "Muscle mass lumped at the node M_m",
        node_mass
    ),
    physical!(
        "Bm",
        105,
        "Damping",
        Fixed,
        Bound::NonNegative,
        "Passive muscle viscosity B_m",
        muscle_viscosity
    ),
    physical!(
        "pe_a",
        106,
        "Stiffness",
        Fixed,
        Bound::Finite,
        "F_pe(l) = pe_a*l + sqrt(pe_b*l^2 + pe_c): linear coefficient",
        passive_linear
    ),
    physical!(
        "pe_b",
        107,
        "ForceSquaredPerAngleSquared",
        Fixed,
        Bound::NonNegative,
        "F_pe: quadratic coefficient under the root",
        passive_quadratic
    ),
    physical!(
        "pe_c",
        108,
        "ForceSquared",
        Fixed,
        Bound::Positive,
        "F_pe: constant under the root (passive tension at reference length squared)",
        passive_constant
    ),
    physical!(
        "fl_k",
        109,
        "PerAngle",
        Fixed,
        Bound::Finite,
        "Active force-length slope: F_l(l) = 1 + fl_k*l",
        force_length_slope
    ),
    physical!(
        "hill_A",
        110,
        "Dimensionless",
        Fixed,
        Bound::NonNegative,
        "Hill constant A_H: F_v(v) = max(0, 1 - A_H*v/(b_H + v)) for shortening v >= 0",
        hill_a
    ),
    physical!(
        "hill_b",
        111,
        "AngularVelocity",
        Fixed,
        Bound::Positive,
        "Hill constant b_H",
        hill_b
    ),
    physical!(
        "ecc_k",
        112,
        "InverseAngularVelocity",
        Fixed,
        Bound::NonNegative,
        "Eccentric slope: F_v(v) = 1 + ecc_k*|v| for lengthening v < 0",
        eccentric_slope
    ),
    physical!(
        "N0",
        113,
        "Force",
        Fixed,
        Bound::NonNegative,
        "Drive and activation of both muscles at the primary position",
        primary_drive
    ),
    physical!(
        "s0",
        114,
        "NodeDisplacement",
        Fixed,
        Bound::Finite,
        "Shortening of both muscles at the primary position, deg-equivalent",
        primary_shortening
    ),
    physical!(
        "tau1_act",
        115,
        "Time",
        Tunable,
        Bound::Positive,
        "Muscle 1 activation time constant (drive above activation); seed: (11.7 - 0.2*A) ms for an A-degree saccade",
        muscle1_time_constants.activation
    ),
    physical!(
        "tau1_deact",
        116,
        "Time",
        Tunable,
        Bound::Positive,
        "Muscle 1 deactivation time constant (drive at or below activation)",
        muscle1_time_constants.deactivation
    ),
    physical!(
        "tau2_act",
        117,
        "Time",
        Tunable,
        Bound::Positive,
        "Muscle 2 activation time constant",
        muscle2_time_constants.activation
    ),
    physical!(
        "tau2_deact",
        118,
        "Time",
        Tunable,
        Bound::Positive,
        "Muscle 2 deactivation time constant",
        muscle2_time_constants.deactivation
    ),
    parameter!(
        "theta_max",
        119,
        "Angle",
        Fixed,
        Bound::Positive,
        "A step ending with |theta| above this is discarded (state kept)",
        solver,
        SolverSettings::DEFAULT,
        theta_max
    ),
    parameter!(
        "rk4_substep",
        120,
        "Time",
        Fixed,
        Bound::Range(1e-8, 1e-2),
        "Largest RK4 substep; each communication step uses ceil(h/rk4_substep) equal substeps",
        solver,
        SolverSettings::DEFAULT,
        rk4_substep
    ),
];

/// The continuous states z1..z10 (Model Exchange), with their derivative variables and nominal
/// magnitudes (a 10-20 deg saccade: angles ~10 deg, velocities ~400 deg/s, forces ~20-100 gf).
pub static CONTINUOUS_STATES: [ContinuousState; crate::model::STATE_COUNT] = [
    ContinuousState {
        state: 1,
        derivative: 40,
        nominal: 10.0,
    },
    ContinuousState {
        state: 2,
        derivative: 41,
        nominal: 400.0,
    },
    ContinuousState {
        state: 20,
        derivative: 42,
        nominal: 10.0,
    },
    ContinuousState {
        state: 21,
        derivative: 43,
        nominal: 400.0,
    },
    ContinuousState {
        state: 22,
        derivative: 44,
        nominal: 10.0,
    },
    ContinuousState {
        state: 23,
        derivative: 45,
        nominal: 400.0,
    },
    ContinuousState {
        state: 3,
        derivative: 46,
        nominal: 20.0,
    },
    ContinuousState {
        state: 4,
        derivative: 47,
        nominal: 20.0,
    },
    ContinuousState {
        state: 5,
        derivative: 48,
        nominal: 100.0,
    },
    ContinuousState {
        state: 6,
        derivative: 49,
        nominal: 100.0,
    },
];

/// Everything modelDescription.xml says about the plant.
pub static INFO: ModelInfo<Plant> = ModelInfo {
    model_name: "eye",
    model_identifier: "eye",
    guid: GUID,
    description: "Nonlinear horizontal eye plant (Martin & Schovanec 1998, corrected): two Hill-type \
                  recti with tendons and activation dynamics, globe with inertia, damping and \
                  stiffness; 10 states, fixed-step RK4",
    version: env!("CARGO_PKG_VERSION"),
    license: "MIT OR Apache-2.0",
    units: &UNITS,
    types: &TYPES,
    // stop: the saccade and its drift (as the generator and saccade.ssp). step: 1/64 ms, a step
    // that explicit fixed-step ME solvers (forward Euler) survive for every amplitude (the 50 deg
    // saccade diverges above about 1e-4 s, the 10 deg one at 2.5e-4 s) and that divides 1 ms.
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 0.5,
        step_size: 1.5625e-5,
    },
    variables: &VARIABLES,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_variable_table_is_consistent() {
        let problems = fmi2::table_problems::<Plant>();
        assert!(problems.is_empty(), "{problems:#?}");
    }

    #[test]
    fn the_table_names_every_parameter_of_model_md_table_4_1() {
        for name in [
            "J",
            "B",
            "K",
            "Kt",
            "M",
            "Bm",
            "pe_a",
            "pe_b",
            "pe_c",
            "fl_k",
            "hill_A",
            "hill_b",
            "ecc_k",
            "N0",
            "s0",
            "tau1_act",
            "tau1_deact",
            "tau2_act",
            "tau2_deact",
            "theta_max",
            "rk4_substep",
            "N1",
            "N2",
            "theta",
            "theta_dot",
            "F_t1",
            "F_t2",
            "a1",
            "a2",
        ] {
            assert!(INFO.variable_named(name).is_some(), "{name} missing");
        }
    }
}
