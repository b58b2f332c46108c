//! What is measured: one entry per FMU (its file, the input set and the outputs read at each
//! step, its input sequences and its targets), and the input sequences themselves.

use landing_gear_test_support::SplitMix64;

/// Steps of one period of the smooth sequences.
pub const PERIOD: usize = 10_000;
/// Communication step, s.
pub const H: f64 = 1e-3;
const SEED: u64 = 0x5eed_0000_0000_0005;
/// Steps per timing round and per in-process replay.
pub const STEPS: usize = 100_000;
pub const ROUNDS: usize = 7;
/// The two step counts of the callgrind runs (multiples of PERIOD, so both runs sweep whole
/// periods and the difference is a whole period).
pub const CALLGRIND_STEPS: (usize, usize) = (PERIOD, 2 * PERIOD);
pub const INSTANTIATIONS: usize = 2000;
/// Steps of the counter check (an allocating sequence).
pub const COUNTER_CHECK_STEPS: usize = 1000;
/// Stroke amplitude of the stroke sweep, m: past the nominal gear's end of travel (0.5543 m).
pub const SWEEP_STROKE: f64 = 0.6;

/// One FMU whose step the benchmark measures: SetReal of `input`, DoStep, GetReal of
/// `outputs`.
pub struct StepBench {
    /// Its name on the command line and in the page's placeholders (`steps load smooth N`).
    pub key: &'static str,
    /// The FMU's file in the folder of the packaged FMUs (`target/fmu/`).
    pub file: &'static str,
    pub input: &'static str,
    pub outputs: &'static [&'static str],
    /// The sequences timed and counted, one column each in the table.
    pub sequences: &'static [Sequence],
    /// A sequence whose steps allocate, to show that the allocation counters see it.
    pub counter_check: Option<Sequence>,
    /// How its outputs are checked beyond the C API.
    pub check: Check,
    pub targets: Targets,
    /// criterion benchmarks of the model core behind it (`crates/model/benches/model.rs`):
    /// id and what one iteration does.
    pub criterion: &'static [(&'static str, &'static str)],
}

pub struct Targets {
    /// At most this many instructions per step on this sequence.
    pub instructions: (Sequence, f64),
    /// Instantiate + initialization below this, us.
    pub initialization_us: Option<f64>,
    /// The .fmu file below this, bytes.
    pub fmu_bytes: Option<u64>,
    /// Largest relative deviation of an output from the model core's reference.
    pub deviation: f64,
    /// No heap allocation in any step of the measured sequences.
    pub no_allocations: bool,
}

/// How the outputs of a step are checked against code run in this process.
#[derive(Clone, Copy)]
pub enum Check {
    /// The identical sequence through the exported C functions of the `gear_load` rlib and
    /// through the model core's warm chain: load-law evaluations, heap allocations,
    /// bit-identical outputs, and the deviation from a cold solve.
    LoadInProcess {
        /// Mean evaluations per step at most this, on this sequence.
        mean_evaluations: (Sequence, f64),
        /// No step with more evaluations than this, on this sequence.
        max_evaluations: (Sequence, u32),
    },
    /// The model core's closed form (`StrokeGear::evaluate`) at the same strokes, with the
    /// parameters read from the FMU.
    StrokeCore,
}

pub const LOAD: StepBench = StepBench {
    key: "load",
    file: "FourBarLandingGear.fmu",
    input: "load",
    outputs: &[
        "deflection",
        "beta",
        "theta3",
        "theta4",
        "springForce",
        "stiffness",
    ],
    sequences: &[Sequence::Smooth, Sequence::Jumps],
    counter_check: Some(Sequence::Overload),
    check: Check::LoadInProcess {
        mean_evaluations: (Sequence::Smooth, 2.0),
        max_evaluations: (Sequence::Jumps, 8),
    },
    // Issue 5's targets, the instructions tightened to 1450 when the FMI layer became
    // generic (issue 10: the load-driven FMU keeps its step cost).
    targets: Targets {
        instructions: (Sequence::Smooth, 1450.0),
        initialization_us: Some(50.0),
        fmu_bytes: Some(300 * 1000),
        deviation: 1e-12,
        no_allocations: true,
    },
    criterion: &[
        (
            "kinematics",
            "one kinematics evaluation (`Gear::kinematics`)",
        ),
        ("load_law", "one load-law evaluation (`Gear::load_at`)"),
        (
            "solve_cold",
            "cold equilibrium solve (`Gear::solve(w, None)`)",
        ),
        (
            "solve_warm",
            "warm solve, previous step of the sweep as start",
        ),
    ],
};

pub const STROKE: StepBench = StepBench {
    key: "stroke",
    file: "FourBarLandingGearStroke.fmu",
    input: "stroke",
    outputs: &[
        "force",
        "stiffness",
        "damping",
        "springForce",
        "beta",
        "theta3",
    ],
    sequences: &[Sequence::StrokeSweep],
    counter_check: None,
    check: Check::StrokeCore,
    // Issue 10: closed form, no iteration.
    targets: Targets {
        instructions: (Sequence::StrokeSweep, 700.0),
        initialization_us: None,
        fmu_bytes: None,
        deviation: 1e-12,
        // Not asked for: the sweep starts and ends episodes (past the peak, beyond the
        // travel), each with a log message.
        no_allocations: false,
    },
    criterion: &[
        (
            "stroke_evaluate",
            "one closed-form evaluation (`StrokeGear::evaluate`)",
        ),
        (
            "stroke_partials",
            "all partial derivatives (`StrokeGear::partials`)",
        ),
    ],
};

/// Every FMU the benchmark knows, in the order of the page.
pub const BENCHES: [&StepBench; 2] = [&LOAD, &STROKE];

pub fn bench_named(key: &str) -> Option<&'static StepBench> {
    BENCHES.into_iter().find(|b| b.key == key)
}

impl StepBench {
    /// `fmi2SetReal(load) -> fmi2DoStep -> fmi2GetReal(deflection, ...)`, as the page shows it.
    pub fn step_text(&self) -> String {
        format!(
            "`fmi2SetReal({}) -> fmi2DoStep -> fmi2GetReal({})`",
            self.input,
            self.outputs.join(", ")
        )
    }
}

/// An input sequence, built from values the FMU reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sequence {
    /// Total load W: a slow cosine from 0 to 0.9 x capacity and back, one period per
    /// [`PERIOD`] steps.
    Smooth,
    /// Total load W uniform in [0, 0.99 x capacity], independent at every step (fixed-seed
    /// splitmix64).
    Jumps,
    /// Every other load above the capacity: the overload warning allocates its message, so
    /// the allocation counters must see it (a check of the counters, not a benchmark).
    Overload,
    /// Stroke: a slow cosine from 0 to [`SWEEP_STROKE`] and back, one period per [`PERIOD`]
    /// steps.
    StrokeSweep,
}

impl Sequence {
    pub const ALL: [Sequence; 4] = [
        Sequence::Smooth,
        Sequence::Jumps,
        Sequence::Overload,
        Sequence::StrokeSweep,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Sequence::Smooth => "smooth",
            Sequence::Jumps => "jumps",
            Sequence::Overload => "overload",
            Sequence::StrokeSweep => "sweep",
        }
    }

    /// Its column heading.
    pub fn title(self) -> &'static str {
        match self {
            Sequence::Smooth => "smooth sweep",
            Sequence::Jumps => "random jumps",
            Sequence::Overload => "overload",
            Sequence::StrokeSweep => "stroke sweep",
        }
    }

    /// What the sequence is, for a sentence about it.
    pub fn description(self) -> &'static str {
        match self {
            Sequence::Smooth => "W from 0 to 0.9 x capacity and back",
            Sequence::Jumps => "W uniform in [0, 0.99 x capacity]",
            Sequence::Overload => {
                "every other load 1.05 x capacity, whose warning allocates its message"
            }
            Sequence::StrokeSweep => "the stroke from 0 past the end of travel and back",
        }
    }

    pub fn parse(s: &str) -> Option<Sequence> {
        Sequence::ALL.into_iter().find(|c| c.name() == s)
    }

    /// The input of each of `n` steps. `real` reads a variable of the FMU by name.
    pub fn inputs(
        self,
        real: &dyn Fn(&str) -> Result<f64, String>,
        n: usize,
    ) -> Result<Vec<f64>, String> {
        let cosine = |i: usize, amplitude: f64| {
            let phase = 2.0 * std::f64::consts::PI * (i % PERIOD) as f64 / PERIOD as f64;
            0.5 * amplitude * (1.0 - phase.cos())
        };
        match self {
            Sequence::Smooth | Sequence::Jumps | Sequence::Overload => {
                // The `load` input with the default mass on the gear: load = W - mass g.
                let capacity = real("capacity")?;
                let weight = real("mass")? * real("g")?;
                let mut rng = SplitMix64::new(SEED);
                Ok((1..=n)
                    .map(|i| {
                        let w = match self {
                            Sequence::Smooth => cosine(i, 0.9 * capacity),
                            Sequence::Jumps => 0.99 * capacity * rng.unit(),
                            _ => capacity * if i % 2 == 0 { 0.5 } else { 1.05 },
                        };
                        w - weight
                    })
                    .collect())
            }
            Sequence::StrokeSweep => Ok((1..=n).map(|i| cosine(i, SWEEP_STROKE)).collect()),
        }
    }
}

/// FNV-1a over the bit patterns of the outputs, one 64-bit word at a time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Checksum(pub u64);

impl Checksum {
    pub fn new() -> Checksum {
        Checksum(0xcbf2_9ce4_8422_2325)
    }
    pub fn add(&mut self, values: &[f64]) {
        for v in values {
            self.0 = (self.0 ^ v.to_bits()).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}
